"""Equation-error identification: least squares with standard errors for colored residuals.

The model is z = X theta + v, with X the regressors (alpha, qhat, elevator, ...) and, by
default, a column of ones for a bias term. This is SIDPAC's ``lesq`` (ordinary least squares
through an SVD inverse of X'X) and ``r_colores`` (the covariance of theta when the residuals
are correlated in time, as they are whenever the model is not perfect): Klein & Morelli,
*Aircraft System Identification* (AIAA 2006), ch. 5.

- White-residual covariance: s^2 (X'X)^-1, s^2 = v'v / (N - p) (``lesq``).
- Colored-residual covariance: (X'X)^-1 X' R X (X'X)^-1 with R(i, j) = r(|i - j|), the biased
  residual autocorrelation r(k) = (1/N) sum_m v(m) v(m + k) over every lag k = 0..N-1
  (``r_colores``). Up to 2000 samples R is formed as a Toeplitz matrix; above that
  X' R X is summed in the frequency domain (zero-padded FFTs, exact to rounding), so 10^6
  samples take a fraction of a second.
- Complex data (frequency-domain regression) use Re(X^H X) and Re(X^H z); the colored
  correction does not apply to them (the standard errors are the white ones).

Pure numpy/scipy; no file formats, no plotting.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError, shown
from gffsim.identification.estimates import Estimate

__all__ = [
    "BIAS",
    "PredictionCheck",
    "RegressionResult",
    "colored_covariance",
    "least_squares",
    "prediction_check",
    "smoothed_first_sample",
    "svd_inverse",
]

BIAS = "bias"
"""The name of the constant term among the parameters."""

# Above this many samples X' R X is summed by FFT instead of forming the N x N Toeplitz R.
_TOEPLITZ_MAX_SAMPLES = 2000


def svd_inverse(
    matrix: ArrayLike, *, cutoff: float | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    """Inverse of a symmetric matrix through its SVD, dropping tiny singular values.

    Each singular value below ``cutoff`` times the largest is zeroed (SIDPAC ``misvd``), so
    an unidentifiable direction gives a finite pseudo-inverse instead of a blow-up.

    Parameters
    ----------
    matrix
        Square matrix, shape ``(p, p)`` (X'X or an information matrix).
    cutoff
        Smallest singular-value ratio kept [-]; default machine epsilon times ``p``.

    Returns
    -------
    inverse : ndarray
        Shape ``(p, p)``.
    singular_values : ndarray
        Shape ``(p,)``, largest first.
    dropped : int
        How many singular values were zeroed.
    """
    a = np.asarray(matrix, dtype=np.float64)
    u, s, vt = np.linalg.svd(a)
    limit = np.finfo(np.float64).eps * a.shape[0] if cutoff is None else float(cutoff)
    keep = s > limit * s[0] if s.size and s[0] > 0 else np.zeros(s.shape, dtype=bool)
    inverse_s = np.zeros_like(s)
    inverse_s[keep] = 1.0 / s[keep]
    return (vt.T * inverse_s) @ u.T, s, int(np.count_nonzero(~keep))


def colored_covariance(
    X: ArrayLike,
    residuals: ArrayLike,
    *,
    xtx_inverse: ArrayLike | None = None,
    method: str = "auto",
) -> NDArray[np.float64]:
    """Parameter covariance of least squares for colored residuals (SIDPAC ``r_colores``).

    Cov = (X'X)^-1 X' R X (X'X)^-1, R(i, j) = r(|i - j|), with r the biased residual
    autocorrelation r(k) = (1/N) sum_{m} v(m) v(m + k) over all lags (K&M ch. 5). The biased
    estimate keeps R positive semidefinite; with white residuals the result is close to
    s^2 (X'X)^-1.

    Parameters
    ----------
    X
        Regressors, shape ``(N, p)``, real, including the column of ones when there is a bias.
    residuals
        v = z - X theta, shape ``(N,)``.
    xtx_inverse
        (X'X)^-1 when already known, shape ``(p, p)``; otherwise the SVD inverse with the
        cut-off machine epsilon times N.
    method
        ``"toeplitz"`` (form the N x N matrix R), ``"fft"`` (sum X' R X in the frequency
        domain, for large N) or ``"auto"`` (Toeplitz up to 2000 samples).

    Returns
    -------
    ndarray
        Shape ``(p, p)``, in the parameters' units squared.
    """
    x = np.asarray(X, dtype=np.float64)
    v = np.asarray(residuals, dtype=np.float64)
    if x.ndim != 2 or v.shape != (x.shape[0],):
        raise InputError(
            f"colored_covariance: X must be (N, p) and residuals (N,); got {x.shape} and {v.shape}"
        )
    if method not in ("auto", "toeplitz", "fft"):
        raise InputError(
            f"colored_covariance: method must be auto, toeplitz or fft, not {method!r}"
        )
    rows = np.ascontiguousarray(x.T)
    if xtx_inverse is None:
        inverse = svd_inverse(rows @ rows.T, cutoff=np.finfo(np.float64).eps * x.shape[0])[0]
    else:
        inverse = np.asarray(xtx_inverse, dtype=np.float64)
    return _sandwich(rows, v, inverse, method)


def _sandwich(
    rows: NDArray[np.float64], v: NDArray[np.float64], inverse: NDArray[np.float64], method: str
) -> NDArray[np.float64]:
    """(X'X)^-1 X' R X (X'X)^-1 for the regressors as rows, shape (p, N)."""
    if method == "auto":
        method = "toeplitz" if v.size <= _TOEPLITZ_MAX_SAMPLES else "fft"
    middle = _xrx_toeplitz(rows, v) if method == "toeplitz" else _xrx_fft(rows, v)
    covariance = inverse @ middle @ inverse.T
    return 0.5 * (covariance + covariance.T)


def _xrx_toeplitz(rows: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
    """X' R X with R formed as the symmetric Toeplitz matrix of r(0..N-1) (r_colores)."""
    from scipy.linalg import toeplitz
    from scipy.signal import correlate

    n = v.size
    r = correlate(v, v, mode="full", method="direct")[n - 1 :] / n  # biased, lags 0..N-1
    return rows @ (toeplitz(r) @ rows.T)


def _xrx_fft(rows: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
    """X' R X summed over frequency.

    Zero-padded to L >= 2N - 1 samples, a circular correlation is the linear one, so the
    biased autocorrelation has the spectrum |V(f)|^2 / N and, by Parseval,
    X_a' R X_b = (1/L) sum_f conj(X_a(f)) |V(f)|^2 / N X_b(f). The one-sided spectrum counts
    every frequency but 0 (and L/2) twice.
    """
    from scipy import fft

    n = v.size
    p = rows.shape[0]
    length = fft.next_fast_len(2 * n - 1, real=True)
    # the residual and every regressor, zero-padded in one buffer, transformed in one call on
    # every core (as numpy's products are)
    padded = np.zeros((p + 1, length))
    padded[:p, :n] = rows
    padded[p, :n] = v
    spectra = fft.rfft(padded, axis=1, workers=-1, overwrite_x=True)
    del padded
    parts = spectra.view(np.float64).reshape(p + 1, -1, 2)
    power = np.einsum("ij,ij->i", parts[p], parts[p]) / n  # |V(f)|^2 / N
    weights = np.full(power.size, 2.0)
    weights[0] = 1.0
    if length % 2 == 0:
        weights[-1] = 1.0
    # Re(A A^H) = Re A Re A' + Im A Im A': one real product over the interleaved parts
    scaled = parts[:p]
    scaled *= np.sqrt(weights * power / length)[None, :, None]
    flat = scaled.reshape(p, -1)
    return flat @ flat.T


@dataclass(frozen=True, eq=False)
class RegressionResult:
    """A least-squares fit z = X theta + v with its standard errors.

    Attributes
    ----------
    names
        Parameter names in theta's order: the regressors', then ``"bias"`` when fitted.
    theta
        Estimates, shape ``(p,)``.
    covariance
        Covariance of theta, shape ``(p, p)``: corrected for colored residuals when
        ``colored`` (SIDPAC r_colores), else the white one.
    covariance_white
        s^2 (X'X)^-1, shape ``(p, p)`` (with a prior: the inverse of the combined information).
    residuals
        v = z - X theta, shape ``(N,)`` (complex for complex data).
    fitted
        X theta, shape ``(N,)``.
    fit_error_variance
        s^2 = v'v / (N - p), in the response's unit squared.
    r_squared
        Coefficient of determination, 0 to 1 (SIDPAC prints it in percent):
        (theta' X'z - N zbar^2) / (z'z - N zbar^2).
    colored
        Whether ``covariance`` is the colored-residual one.
    bias
        Whether a bias (constant) term was fitted; it is the last parameter.
    singular_values
        Singular values of X'X, largest first.
    warnings
        What an engineer should know (collinear regressors dropped by the SVD inverse).
    """

    names: tuple[str, ...]
    theta: NDArray[np.float64]
    covariance: NDArray[np.float64]
    covariance_white: NDArray[np.float64]
    residuals: NDArray[np.float64] | NDArray[np.complex128]
    fitted: NDArray[np.float64] | NDArray[np.complex128]
    fit_error_variance: float
    r_squared: float
    colored: bool
    bias: bool
    singular_values: NDArray[np.float64]
    warnings: tuple[str, ...] = ()

    @property
    def n_samples(self) -> int:
        """Number of samples N."""
        return int(self.residuals.size)

    @property
    def fit_error(self) -> float:
        """The fit error s = sqrt(v'v / (N - p)), in the response's unit."""
        return math.sqrt(self.fit_error_variance)

    @property
    def std_error(self) -> NDArray[np.float64]:
        """Standard errors of theta (colored when ``colored``), shape ``(p,)``."""
        return np.sqrt(np.clip(np.diag(self.covariance), 0.0, None))

    @property
    def std_error_white(self) -> NDArray[np.float64]:
        """White-residual standard errors, shape ``(p,)``."""
        return np.sqrt(np.clip(np.diag(self.covariance_white), 0.0, None))

    @property
    def correlation(self) -> NDArray[np.float64]:
        """Correlation matrix of theta from ``covariance``, shape ``(p, p)``; a parameter with
        zero variance (a dropped direction) has 0 off the diagonal."""
        sigma = self.std_error
        scale = np.where(sigma > 0, sigma, 1.0)
        correlation = self.covariance / np.outer(scale, scale)
        correlation[np.outer(sigma, sigma) == 0] = 0.0
        np.fill_diagonal(correlation, 1.0)
        return np.clip(correlation, -1.0, 1.0)

    @property
    def parameters(self) -> Mapping[str, Estimate]:
        """Name -> :class:`Estimate` (value, std_error, std_error_white), ``"bias"`` last."""
        return MappingProxyType(
            {
                name: Estimate(float(value), float(colored), float(white))
                for name, value, colored, white in zip(
                    self.names, self.theta, self.std_error, self.std_error_white, strict=True
                )
            }
        )

    @property
    def slopes(self) -> NDArray[np.float64]:
        """The regressors' coefficients (theta without the bias), shape ``(p - 1,)`` or ``(p,)``."""
        return self.theta[:-1] if self.bias else self.theta

    @property
    def bias_value(self) -> float:
        """The bias term (0 when none was fitted)."""
        return float(self.theta[-1]) if self.bias else 0.0

    def predict(self, X: ArrayLike) -> NDArray[np.float64] | NDArray[np.complex128]:
        """The model's response for other regressors.

        Parameters
        ----------
        X
            Regressors without the column of ones, shape ``(M, p - 1)`` with a bias (else
            ``(M, p)``), in the fitted order.

        Returns
        -------
        ndarray
            X theta (+ bias), shape ``(M,)``.
        """
        x = _as_matrix(X, "X")
        if x.shape[1] != self.slopes.size:
            raise InputError(
                f"predict: X has {x.shape[1]} regressors, the fit has {self.slopes.size}"
            )
        return x @ self.slopes + self.bias_value


def least_squares(
    X: ArrayLike,
    z: ArrayLike,
    *,
    names: Sequence[str],
    bias: bool = True,
    colored: bool = True,
    prior_values: ArrayLike | None = None,
    prior_covariance: ArrayLike | None = None,
    cutoff: float | None = None,
) -> RegressionResult:
    """Least-squares regression with white and colored-residual standard errors.

    SIDPAC ``lesq`` and ``r_colores`` (K&M ch. 5): theta = (X'X)^-1 X'z through an SVD inverse
    that zeroes singular values below ``cutoff`` times the largest, s^2 = v'v/(N - p),
    white covariance s^2 (X'X)^-1, colored covariance (X'X)^-1 X' R X (X'X)^-1.

    Parameters
    ----------
    X
        Regressors, shape ``(N, k)`` (or ``(N,)`` for one), without the column of ones. Real,
        or complex for frequency-domain data (then Re(X^H X) and Re(X^H z) are used).
    z
        Response, shape ``(N,)``, the same kind as X.
    names
        The k regressors' names, unique; ``"bias"`` is reserved for the constant term.
    bias
        Fit a constant term too (the last parameter, named ``"bias"``).
    colored
        Correct the covariance for colored residuals (real data only; complex data always
        get the white covariance).
    prior_values
        Prior estimates theta0, shape ``(p,)`` in the order of the result's names (bias last);
        with ``prior_covariance``. theta = (X'X/s^2 + P0^-1)^-1 (X'z/s^2 + P0^-1 theta0), s^2
        from the fit without the prior (SIDPAC ``lesq``).
    prior_covariance
        Their covariance P0, shape ``(p, p)``, symmetric positive definite.
    cutoff
        Smallest singular-value ratio of X'X kept [-]; default machine epsilon times N.

    Returns
    -------
    RegressionResult

    Raises
    ------
    InputError
        Mismatched shapes, non-finite values, too few samples, or bad names.
    """
    x = _as_matrix(X, "X")
    n, k = x.shape
    zz = np.asarray(z)
    if zz.ndim != 1 or zz.size != n:
        raise InputError(f"least_squares: z must have shape ({n},), not {zz.shape}")
    names = tuple(str(name) for name in names)
    if len(names) != k:
        raise InputError(f"least_squares: {k} regressors but {len(names)} names")
    if len(set(names)) != len(names):
        duplicate = next(name for name in names if names.count(name) > 1)
        raise InputError(f"least_squares: the regressor '{shown(duplicate)}' is given twice")
    if bias and BIAS in names:
        raise InputError(
            f"least_squares: '{BIAS}' is the constant term's name; rename the regressor"
        )
    complex_data = np.iscomplexobj(x) or np.iscomplexobj(zz)
    dtype = np.complex128 if complex_data else np.float64
    x_data = np.asarray(x, dtype=dtype)
    zz = zz.astype(dtype, copy=False)
    for label, values in (("X", x_data), ("z", zz)):
        if not np.all(np.isfinite(values)):
            raise InputError(f"least_squares: {label} has NaN or infinite values")
    # the regressors as rows (p, N), contiguous: every product and transform below runs on them
    p = k + 1 if bias else k
    rows = np.empty((p, n), dtype=dtype)
    rows[:k] = x_data.T
    if bias:
        rows[k] = 1.0
        names = (*names, BIAS)
    if n <= p:
        raise InputError(
            f"least_squares: {n} samples cannot fit {p} parameters; need more than {p}"
        )

    # lesq: real information matrix, SVD inverse, theta, s^2 (K&M ch. 5)
    xtx = np.real(rows.conj() @ rows.T) if complex_data else rows @ rows.T
    xtz = np.real(rows.conj() @ zz) if complex_data else rows @ zz
    limit = np.finfo(np.float64).eps * n if cutoff is None else float(cutoff)
    inverse, singular_values, dropped = svd_inverse(xtx, cutoff=limit)
    theta = inverse @ xtz
    fitted = theta @ rows
    residuals = zz - fitted
    s2 = float(np.real(np.vdot(residuals, residuals))) / (n - p)
    covariance_white = s2 * inverse

    warnings: list[str] = []
    if dropped:
        warnings.append(
            f"{dropped} of {p} directions of the regressors are (nearly) collinear and were "
            "dropped by the SVD inverse: those parameters cannot be told apart by these data"
        )
    if (prior_values is None) != (prior_covariance is None):
        raise InputError("least_squares: give prior_values and prior_covariance together")
    information_prior = None
    if prior_values is not None and prior_covariance is not None:
        theta0 = np.asarray(prior_values, dtype=np.float64)
        p0 = np.asarray(prior_covariance, dtype=np.float64)
        if theta0.shape != (p,) or p0.shape != (p, p):
            raise InputError(
                f"least_squares: the prior must have shapes ({p},) and ({p}, {p}) for {names}"
            )
        if not (np.all(np.isfinite(theta0)) and np.all(np.isfinite(p0))):
            raise InputError("least_squares: the prior has NaN or infinite values")
        information_prior = svd_inverse(p0)[0]
        if s2 <= 0:
            raise InputError("least_squares: the data fit exactly (s^2 = 0); a prior adds nothing")
        # lesq with a priori information: combined information X'X/s^2 + M0 (K&M ch. 5)
        combined = svd_inverse(xtx / s2 + information_prior, cutoff=limit)[0]
        theta = combined @ (xtz / s2 + information_prior @ theta0)
        fitted = theta @ rows
        residuals = zz - fitted
        covariance_white = combined
        inverse = combined / s2  # the data part's sandwich below then carries 1/s^2 twice

    correct = colored and not complex_data
    if correct:
        covariance = _sandwich(rows, residuals, inverse, "auto")
        if information_prior is not None:
            # A^-1 (X'RX/s^4 + M0) A^-1: reduces to A^-1 for white residuals (R = s^2 I)
            covariance = covariance + covariance_white @ information_prior @ covariance_white
    else:
        covariance = covariance_white

    # R^2 as SIDPAC swr computes it: (theta' X'z - N zbar^2) / (z'z - N zbar^2)
    zbar = zz.mean()
    denominator = float(np.real(np.vdot(zz, zz))) - n * abs(zbar) ** 2
    numerator = float(theta @ xtz) - n * abs(zbar) ** 2
    r_squared = numerator / denominator if denominator > 0 else 0.0
    return RegressionResult(
        names=names,
        theta=theta,
        covariance=covariance,
        covariance_white=covariance_white,
        residuals=residuals,
        fitted=fitted,
        fit_error_variance=s2,
        r_squared=float(r_squared),
        colored=correct,
        bias=bias,
        singular_values=singular_values,
        warnings=tuple(warnings),
    )


@dataclass(frozen=True, eq=False)
class PredictionCheck:
    """A fitted model run on a second manoeuvre.

    Attributes
    ----------
    predicted
        The model's response on the second manoeuvre, shape ``(M,)``.
    residuals
        Measured minus predicted, shape ``(M,)``.
    bias
        The bias used: re-estimated on the second manoeuvre, or the fit's own.
    bias_reestimated
        Whether the bias was re-estimated (the slopes never are).
    fit_error
        rms of the residuals, sqrt(v'v / (M - 1)) with a re-estimated bias, else
        sqrt(v'v / M), in the response's unit.
    r_squared
        1 - v'v / sum (z - zbar)^2 of the prediction, at most 1 (negative when the prediction
        is worse than the mean).
    """

    predicted: NDArray[np.float64]
    residuals: NDArray[np.float64]
    bias: float
    bias_reestimated: bool
    fit_error: float
    r_squared: float

    @property
    def n_samples(self) -> int:
        """Number of samples M of the second manoeuvre."""
        return int(self.residuals.size)


def prediction_check(
    result: RegressionResult, X2: ArrayLike, z2: ArrayLike, *, reestimate_bias: bool = True
) -> PredictionCheck:
    """Predict a second manoeuvre with a fitted model.

    The slopes are those of ``result``. By default the bias is re-estimated on the second
    manoeuvre, as SIDPAC's ``totter_demo`` removes the measurement biases before its
    prediction: each manoeuvre starts from its own trim, so the constant term (the response
    at the reference point) differs between manoeuvres while the derivatives do not
    (K&M ch. 5, model validation).

    Parameters
    ----------
    result
        A fit from :func:`least_squares` (real data).
    X2
        Regressors of the second manoeuvre, shape ``(M, k)``, in the fit's order, without the
        column of ones; referenced the same way as the fitted ones.
    z2
        Measured response of the second manoeuvre, shape ``(M,)``.
    reestimate_bias
        Re-estimate the bias on the second manoeuvre (mean of z2 - X2 slopes); otherwise use
        the fit's bias. Without a bias term in the fit there is none to re-estimate.

    Returns
    -------
    PredictionCheck
    """
    x = _as_matrix(X2, "X2").astype(np.float64)
    z = np.asarray(z2, dtype=np.float64)
    if x.shape[1] != result.slopes.size:
        raise InputError(
            f"prediction_check: X2 has {x.shape[1]} regressors, the fit has {result.slopes.size}"
        )
    if z.shape != (x.shape[0],):
        raise InputError(f"prediction_check: z2 must have shape ({x.shape[0]},), not {z.shape}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
        raise InputError("prediction_check: X2 or z2 has NaN or infinite values")
    m = z.size
    slope_part = x @ np.real(result.slopes)
    again = reestimate_bias and result.bias
    if again and m < 2:
        raise InputError("prediction_check: re-estimating the bias needs at least 2 samples")
    bias = float(np.mean(z - slope_part)) if again else result.bias_value
    predicted = slope_part + bias
    residuals = z - predicted
    squares = float(residuals @ residuals)
    fit_error = math.sqrt(squares / (m - 1 if again else m))
    spread = float(np.sum((z - z.mean()) ** 2))
    r_squared = 1.0 - squares / spread if spread > 0 else 0.0
    return PredictionCheck(predicted, residuals, bias, bool(again), fit_error, r_squared)


def smoothed_first_sample(
    values: ArrayLike, dt_s: float, *, cutoff_hz: float = 1.0
) -> NDArray[np.float64]:
    """The first sample estimated from its neighbours (SIDPAC ``xsmep``; K&M ch. 11).

    Samples 2-4 are low-pass filtered with a one-sided windowed-sinc filter of cut-off
    ``cutoff_hz`` (each from itself and the next half-record), a straight line is fitted
    through them and extrapolated back to sample 1; the noisy first sample itself is not
    used. ``totter_demo`` removes this value (1 Hz) from each regressor, so the bias term is
    the response at the start of the manoeuvre.

    Parameters
    ----------
    values
        Time series, shape ``(N,)`` or ``(N, k)`` (one column per channel), N >= 10.
    dt_s
        Sample interval [s], positive.
    cutoff_hz
        Filter cut-off [Hz], positive (SIDPAC's demo uses 1 Hz for regressors, 2 Hz for
        initial states).

    Returns
    -------
    ndarray
        The smoothed first value, shape ``()`` or ``(k,)``.
    """
    z = np.asarray(values, dtype=np.float64)
    if z.ndim not in (1, 2) or z.shape[0] < 10:
        raise InputError("smoothed_first_sample: needs at least 10 samples of 1 or k channels")
    if not np.all(np.isfinite(z)):
        raise InputError("smoothed_first_sample: the values have NaN or infinite samples")
    if not (math.isfinite(dt_s) and dt_s > 0 and math.isfinite(cutoff_hz) and cutoff_hz > 0):
        raise InputError("smoothed_first_sample: dt_s and cutoff_hz must be positive and finite")
    n = z.shape[0]
    n_mid = math.floor(n / 2.0 - 0.1 + 0.5)  # MATLAB round(npts/2 - 0.1)
    f_t = cutoff_hz + math.pi / (n_mid * dt_s)  # the window's upper edge (xsmep)
    w, w_t = 2.0 * math.pi * cutoff_hz, 2.0 * math.pi * f_t
    dw = w_t - w
    i = np.arange(1, n_mid + 1) * dt_s
    with np.errstate(divide="ignore", invalid="ignore"):
        h = (math.pi / (2.0 * i)) * (np.sin(w_t * i) + np.sin(w * i)) / (math.pi**2 - (dw * i) ** 2)
    # the removable 0/0 where dw t = pi: the limit of the expression there
    singular = ~np.isfinite(h)
    if np.any(singular):
        t = i[singular]
        h[singular] = (
            (math.pi / (2.0 * t)) * (w_t * np.cos(w_t * t) + w * np.cos(w * t)) / (-2.0 * dw**2 * t)
        )
    h0 = cutoff_hz + f_t
    norm = h0 + 2.0 * h.sum()
    h0, h = h0 / norm, h / norm
    columns = z.reshape(n, -1)
    smoothed = np.array(
        [h0 * columns[j] + 2.0 * (h @ columns[j + 1 : j + 1 + n_mid]) for j in (1, 2, 3)]
    )
    # least-squares line through the three smoothed samples at t = dt, 2 dt, 3 dt, at t = 0
    t = dt_s * np.array([1.0, 2.0, 3.0])
    line = np.linalg.lstsq(np.column_stack([np.ones(3), t]), smoothed, rcond=None)[0]
    first = line[0]
    return first.reshape(z.shape[1:]) if z.ndim == 2 else np.asarray(first[0])


def _as_matrix(X: ArrayLike, label: str) -> NDArray[np.float64] | NDArray[np.complex128]:
    x = np.asarray(X)
    if x.ndim == 1:
        x = x[:, None]
    if x.ndim != 2 or x.shape[0] == 0:
        raise InputError(f"{label} must be a matrix of shape (N, k), not {x.shape}")
    if not (np.issubdtype(x.dtype, np.number) or x.dtype == np.bool_):
        raise InputError(f"{label} must be numeric")
    return x
