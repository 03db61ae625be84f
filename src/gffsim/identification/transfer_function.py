"""Transfer-function fit in the frequency domain (SIDPAC tfest, tfregr; K&M ch. 7).

For a single input u(t) (elevator) and output z(t) (pitch rate) the model is

    Z(s) / U(s) = (b_m s^m + ... + b_0) / (s^n + a_{n-1} s^(n-1) + ... + a_0)

with numerator order m and denominator order n. As SIDPAC ``tfest`` does:

1. both records lose the straight line through their end samples (``zep``,
   :func:`gffsim.identification.fourier.remove_endpoint_line`);
2. their finite Fourier transforms U(omega), Z(omega) are taken on a uniform grid over the band
   (chirp-z with the cubic endpoint correction, :mod:`gffsim.identification.fourier`);
3. the equation error of the frequency domain (``tfregr``),

       (j omega)^n Z = sum_k b_k (j omega)^k U - sum_{k<n} a_k (j omega)^k Z + error,

   both sides divided by (j omega)^(n-1) so that the high frequencies do not dominate, is solved
   by complex least squares with the real normal equations Re(X^H X) theta = Re(X^H z)
   (note §1; the real and imaginary parts stacked as one real problem, the same equations);
4. the standard errors are s^2 [Re(X^H X)]^-1 with s^2 = sum |error|^2 / (n_f - p) (``lesq``).

SIDPAC's tfest stops at this equation-error estimate (it has no output-error refinement), so
gffsim does too. The grid is usually much finer than the record's resolution 1 / T, so
neighbouring frequencies are correlated and the standard errors are optimistic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError, NoSolutionError
from gffsim.identification.fourier import (
    finite_fourier_transform,
    frequency_grid_hz,
    remove_endpoint_line,
)

__all__ = ["DEFAULT_FREQUENCY_STEP_HZ", "TransferFunctionFit", "fit_transfer_function"]

DEFAULT_FREQUENCY_STEP_HZ = 0.01  # SIDPAC's Twin Otter demo grid, 0.30:0.01:1.30 Hz
MAX_ORDER = 6


@dataclass(frozen=True)
class TransferFunctionFit:
    """A fitted transfer function and its frequency-domain data.

    Attributes
    ----------
    numerator
        b_m .. b_0, highest power of s first [output unit per input unit, times s^k].
    denominator
        1, a_{n-1} .. a_0, highest power first (monic) [1/s^k].
    numerator_std_error, denominator_std_error
        Standard errors of the same coefficients (0 for the leading 1 of the denominator).
    frequencies_hz
        The frequencies of the fit [Hz].
    measured
        Z(omega) / U(omega) of the data at those frequencies (complex) [output per input].
    fitted
        The model's frequency response there (complex).
    fit_error_variance
        s^2 of the scaled equation error [(output unit x s)^2].
    input_name, output_name
        What u and z were (names of the flight-data channels), for labels.
    """

    numerator: NDArray[np.float64]
    denominator: NDArray[np.float64]
    numerator_std_error: NDArray[np.float64]
    denominator_std_error: NDArray[np.float64]
    frequencies_hz: NDArray[np.float64]
    measured: NDArray[np.complex128]
    fitted: NDArray[np.complex128]
    fit_error_variance: float
    input_name: str = "input"
    output_name: str = "output"

    @property
    def poles(self) -> NDArray[np.complex128]:
        """Roots of the denominator [1/s]."""
        return np.roots(self.denominator).astype(complex)

    @property
    def wn_radps(self) -> float:
        """Natural frequency sqrt(a_0) of a second-order denominator [rad/s]; NaN otherwise."""
        if self.denominator.size != 3 or self.denominator[2] <= 0:
            return math.nan
        return math.sqrt(float(self.denominator[2]))

    @property
    def zeta(self) -> float:
        """Damping ratio a_1 / (2 omega_n) of a second-order denominator [-]; NaN otherwise."""
        wn = self.wn_radps
        return float(self.denominator[1]) / (2.0 * wn) if math.isfinite(wn) else math.nan

    def response(self, frequencies_hz: ArrayLike) -> NDArray[np.complex128]:
        """The model's frequency response at some frequencies (complex) [output per input].

        Parameters
        ----------
        frequencies_hz
            Frequencies [Hz].
        """
        s = 2j * np.pi * np.asarray(frequencies_hz, dtype=float)
        return np.asarray(np.polyval(self.numerator, s) / np.polyval(self.denominator, s))

    def summary(self) -> dict[str, object]:
        """The fit as plain data (the ``--json`` of ``gffsim identify transfer-function``)."""
        return {
            "input": self.input_name,
            "output": self.output_name,
            "numerator": [float(v) for v in self.numerator],
            "denominator": [float(v) for v in self.denominator],
            "numerator_std_error": [float(v) for v in self.numerator_std_error],
            "denominator_std_error": [float(v) for v in self.denominator_std_error],
            "wn_radps": _finite_or_none(self.wn_radps),
            "zeta": _finite_or_none(self.zeta),
            "band_hz": [float(self.frequencies_hz[0]), float(self.frequencies_hz[-1])],
            "frequencies": int(self.frequencies_hz.size),
        }


def _finite_or_none(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def _order(value: int, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InputError(f"{name} must be a whole number")
    if not 0 <= int(value) <= MAX_ORDER:
        raise InputError(f"{name} = {value} must be from 0 to {MAX_ORDER}")
    return int(value)


def fit_transfer_function(
    u: ArrayLike,
    z: ArrayLike,
    dt_s: float,
    *,
    numerator_order: int = 1,
    denominator_order: int = 2,
    band_hz: tuple[float, float] = (0.3, 1.3),
    frequency_step_hz: float = DEFAULT_FREQUENCY_STEP_HZ,
    detrend: bool = True,
    endpoint_correction: bool = True,
    input_name: str = "input",
    output_name: str = "output",
) -> TransferFunctionFit:
    """Fit Z(s)/U(s) by equation error in the frequency domain (SIDPAC ``tfest``).

    See the module documentation for the method.

    Parameters
    ----------
    u, z
        Input and output samples on one uniform grid, shape ``(N,)`` each [their units; the
        coefficients are in output unit per input unit, so deg/s per deg equals rad/s per rad].
    dt_s
        Sample interval [s], positive.
    numerator_order, denominator_order
        m and n, from 0 to 6, with m <= n and n >= 1 (q/elevator: 1 and 2).
    band_hz
        The band of the fit (low, high) [Hz], 0 < low < high < Nyquist.
    frequency_step_hz
        Spacing of the frequency grid [Hz], positive.
    detrend
        Remove the line through the end samples first (``zep``).
    endpoint_correction
        Use the cubic endpoint correction of the transform (``ficor``).
    input_name, output_name
        Channel names, for labels.

    Returns
    -------
    TransferFunctionFit

    Raises
    ------
    InputError
        For bad orders, a band outside (0, Nyquist), records of different lengths, too few
        samples or frequencies for the number of coefficients, or values that are not finite.
    NoSolutionError
        If the input has no power in the band (the regression is singular).
    """
    m = _order(numerator_order, "numerator_order")
    n = _order(denominator_order, "denominator_order")
    if n < 1 or m > n:
        raise InputError(
            f"orders numerator {m}, denominator {n}: the denominator must be 1 or more and "
            "at least the numerator's"
        )
    uu = np.asarray(u, dtype=float).reshape(-1)
    zz = np.asarray(z, dtype=float).reshape(-1)
    if uu.shape != zz.shape:
        raise InputError(f"input and output differ in length ({uu.size} and {zz.size} samples)")
    for name, values in ((input_name, uu), (output_name, zz)):
        if not np.all(np.isfinite(values)):
            raise InputError(
                f"{name} has a value that is not finite (a gap?); take a window without it"
            )
    if uu.size < 8:
        raise InputError(f"a transfer-function fit needs 8 samples or more (got {uu.size})")
    low, high = (float(b) for b in band_hz)
    if not (np.isfinite(dt_s) and dt_s > 0):
        raise InputError(f"dt_s = {dt_s:g} s must be positive")
    if not (math.isfinite(low) and math.isfinite(high) and 0 < low < high < 0.5 / dt_s):
        raise InputError(
            f"band {low:g} to {high:g} Hz must satisfy 0 < low < high < the Nyquist "
            f"frequency {0.5 / dt_s:g} Hz"
        )
    f = frequency_grid_hz(low, high, frequency_step_hz)
    p = m + 1 + n
    if f.size < p + 1:
        raise InputError(
            f"{f.size} frequencies in the band are too few for {p} coefficients; widen the "
            "band or use a finer --frequency-step"
        )
    records = np.column_stack((uu, zz))
    if detrend:
        records = remove_endpoint_line(records)
    transforms = finite_fourier_transform(records, dt_s, f, endpoint_correction=endpoint_correction)
    big_u, big_z = transforms[:, 0], transforms[:, 1]
    s = 2j * np.pi * f
    scale = s ** (n - 1)  # tfregr divides by (j omega)^(n-1)
    columns = [s**k * big_u / scale for k in range(m, -1, -1)]  # b_m .. b_0
    columns += [-(s**k) * big_z / scale for k in range(n - 1, -1, -1)]  # a_{n-1} .. a_0
    x = np.column_stack(columns)
    target = s**n * big_z / scale
    # complex least squares through the real normal equations Re(X^H X), Re(X^H z) (note §1)
    x_real = np.vstack((x.real, x.imag))
    z_real = np.concatenate((target.real, target.imag))
    information = x_real.T @ x_real  # = Re(X^H X)
    singular = np.linalg.svd(information, compute_uv=False)
    if singular[-1] <= np.finfo(float).eps * f.size * singular[0]:
        raise NoSolutionError(
            f"the {input_name} has too little power in {low:g}-{high:g} Hz to fit the "
            "transfer function (the regression is singular)"
        )
    theta, *_ = np.linalg.lstsq(x_real, z_real, rcond=None)
    error = target - x @ theta
    s2 = float(np.sum(np.abs(error) ** 2) / (f.size - p))  # lesq, complex data
    std = np.sqrt(np.diag(s2 * np.linalg.inv(information)))
    numerator = theta[: m + 1]
    denominator = np.concatenate(([1.0], theta[m + 1 :]))
    fit = TransferFunctionFit(
        numerator=numerator,
        denominator=denominator,
        numerator_std_error=std[: m + 1],
        denominator_std_error=np.concatenate(([0.0], std[m + 1 :])),
        frequencies_hz=f,
        measured=big_z / big_u,
        fitted=np.polyval(numerator, s) / np.polyval(denominator, s),
        fit_error_variance=s2,
        input_name=input_name,
        output_name=output_name,
    )
    if not (np.all(np.isfinite(fit.numerator)) and np.all(np.isfinite(fit.denominator))):
        raise NoSolutionError("the transfer-function fit gave a coefficient that is not finite")
    return fit
