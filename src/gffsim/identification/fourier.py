"""Finite Fourier transforms of flight data at chosen frequencies (SIDPAC fint, czts, ficor, zep).

The finite Fourier transform of a record x(t) over [t_0, t_0 + T] is

    X(omega) = integral of x(t) exp(-j omega t) dt                     (K&M ch. 7 and 11)

evaluated on an arbitrary, uniformly spaced grid omega_k = omega_0 + k d_omega, not only the
FFT's multiples of 2 pi / T. Its basis is the sum S(omega) = sum_n x_n exp(-j omega n dt),
computed either by the chirp-z transform (:func:`scipy.signal.czt`, as SIDPAC ``czts``) or by a
direct sum at each frequency (any frequencies, also non-uniform). Both give the same numbers to
rounding. Multiplied by dt (and the phase factor exp(-j omega t_0) of the record's start) the
sum is the rectangle (Euler) rule for the integral.

``endpoint_correction=True`` replaces it by the integral of the cubic interpolant through the
samples (SIDPAC ``ficor``; Press et al., *Numerical Recipes*, 2nd ed., ``dftcor``):

    X(omega) = dt exp(-j omega t_0) [ W(theta) S(omega) + sum_{k<4} conj(a_k) x_k
                                     + exp(-j omega T) sum_{k<4} a_k x_{N-1-k} ],  theta = omega dt

with W and a_k of Numerical Recipes' ``dftcor`` (their exp(+j omega t) convention, hence the
conjugates), and their series for small theta. For a smooth record the error is then O(dt^4),
where the rectangle rule's is O(dt) when the record's ends differ.

:func:`remove_endpoint_line` is SIDPAC ``zep``: it subtracts the straight line through the first
and the last sample, so the record starts and ends at 0 and the transform sees no jump at its
ends.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError

__all__ = [
    "FOURIER_METHODS",
    "finite_fourier_transform",
    "frequency_grid_hz",
    "remove_endpoint_line",
]

FOURIER_METHODS = ("chirp-z", "direct")
_SERIES_BELOW = 0.1  # theta = omega dt under which the endpoint weights use their series [rad]


def remove_endpoint_line(x: ArrayLike) -> NDArray[np.float64]:
    """The record less the straight line through its first and last samples (SIDPAC ``zep``).

    Parameters
    ----------
    x
        Samples on a uniform grid, shape ``(N,)`` or ``(N, n_channels)`` [any unit], N >= 2.

    Returns
    -------
    numpy.ndarray
        Same shape and unit; the first and last samples are 0.

    Raises
    ------
    InputError
        For fewer than 2 samples or a value that is not finite.
    """
    values = _samples(x, "x")
    ramp = np.linspace(0.0, 1.0, values.shape[0])
    if values.ndim == 2:
        ramp = ramp[:, None]
    return values - (values[0] + ramp * (values[-1] - values[0]))


def frequency_grid_hz(low_hz: float, high_hz: float, step_hz: float) -> NDArray[np.float64]:
    """A uniform frequency grid from ``low_hz`` to ``high_hz`` inclusive, ``step_hz`` apart.

    Parameters
    ----------
    low_hz, high_hz
        The band [Hz], 0 <= low < high.
    step_hz
        The spacing [Hz], positive (SIDPAC's Twin Otter demo: 0.01 Hz).

    Returns
    -------
    numpy.ndarray
        The frequencies [Hz]; the last is ``high_hz`` when the band is a whole number of steps.

    Raises
    ------
    InputError
        For a band or step that is not finite, not increasing or not positive.
    """
    if not (np.isfinite(low_hz) and np.isfinite(high_hz) and 0 <= low_hz < high_hz):
        raise InputError(f"band {low_hz:g} to {high_hz:g} Hz must satisfy 0 <= low < high")
    if not (np.isfinite(step_hz) and step_hz > 0):
        raise InputError(f"frequency step {step_hz:g} Hz must be positive")
    count = int(np.floor((high_hz - low_hz) / step_hz + 1e-9)) + 1
    return np.asarray(low_hz + step_hz * np.arange(count), dtype=np.float64)


def _samples(x: ArrayLike, name: str) -> NDArray[np.float64]:
    values = np.asarray(x, dtype=float)
    if values.ndim not in (1, 2) or values.shape[0] < 2:
        raise InputError(f"{name} must be samples of shape (N,) or (N, channels), N >= 2")
    if not np.all(np.isfinite(values)):
        raise InputError(f"{name} has a value that is not finite (NaN or inf)")
    return values


def _uniform(omega: NDArray[np.float64]) -> bool:
    if omega.size < 2:
        return True
    steps = np.diff(omega)
    return bool(np.all(np.abs(steps - steps[0]) <= 1e-9 * max(abs(steps[0]), 1e-300)))


def _sums(
    values: NDArray[np.float64], omega: NDArray[np.float64], dt_s: float, method: str
) -> NDArray[np.complex128]:
    """S(omega_k) = sum_n x_n exp(-j omega_k n dt), shape (n_f, n_channels)."""
    n = values.shape[0]
    if method == "direct" or omega.size < 2:
        phases = np.exp(-1j * np.outer(omega * dt_s, np.arange(n)))  # (n_f, N)
        return phases @ values
    from scipy.signal import czt

    # czt gives sum_n x_n A^-n W^(n k): A = exp(j omega_0 dt), W = exp(-j d_omega dt)
    d_omega = (omega[-1] - omega[0]) / (omega.size - 1)
    a = np.exp(1j * omega[0] * dt_s)
    w = np.exp(-1j * d_omega * dt_s)
    return np.asarray(czt(values, m=omega.size, w=w, a=a, axis=0), dtype=complex)


def _endpoint_weights(
    theta: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.complex128]]:
    """W(theta) and a_0..a_3(theta) of Numerical Recipes dftcor (exp(+j omega t) convention)."""
    w = np.empty_like(theta)
    a = np.empty((4, theta.size), dtype=complex)
    small = np.abs(theta) < _SERIES_BELOW
    t = theta[small]
    t2, t4, t6 = t**2, t**4, t**6
    w[small] = 1.0 - (11.0 / 720.0) * t4 + (23.0 / 15120.0) * t6
    a[0, small] = (
        -2.0 / 3.0 + t2 / 45.0 + (103.0 / 15120.0) * t4 - (169.0 / 226800.0) * t6
    ) + 1j * t * (2.0 / 45.0 + (2.0 / 105.0) * t2 - (8.0 / 2835.0) * t4 + (86.0 / 467775.0) * t6)
    a[1, small] = (
        7.0 / 24.0 - (7.0 / 180.0) * t2 + (5.0 / 3456.0) * t4 - (7.0 / 259200.0) * t6
    ) + 1j * t * (7.0 / 72.0 - t2 / 168.0 + (11.0 / 72576.0) * t4 - (13.0 / 5987520.0) * t6)
    a[2, small] = (-1.0 / 6.0 + t2 / 45.0 - (5.0 / 6048.0) * t4 + t6 / 64800.0) + 1j * t * (
        -7.0 / 90.0 + t2 / 210.0 - (11.0 / 90720.0) * t4 + (13.0 / 7484400.0) * t6
    )
    a[3, small] = (1.0 / 24.0 - t2 / 180.0 + (5.0 / 24192.0) * t4 - t6 / 259200.0) + 1j * t * (
        7.0 / 360.0 - t2 / 840.0 + (11.0 / 362880.0) * t4 - (13.0 / 29937600.0) * t6
    )
    big = ~small
    t = theta[big]
    t2, t4 = t**2, t**4
    c, s, c2, s2 = np.cos(t), np.sin(t), np.cos(2 * t), np.sin(2 * t)
    w[big] = (6.0 + t2) / (3.0 * t4) * (3.0 - 4.0 * c + c2)
    a[0, big] = ((-42.0 + 5.0 * t2) + (6.0 + t2) * (8.0 * c - c2)) / (6.0 * t4) + 1j * (
        (-12.0 * t + 6.0 * t * t2) + (6.0 + t2) * s2
    ) / (6.0 * t4)
    a[1, big] = (14.0 * (3.0 - t2) - 7.0 * (6.0 + t2) * c) / (6.0 * t4) + 1j * (
        30.0 * t - 5.0 * (6.0 + t2) * s
    ) / (6.0 * t4)
    a[2, big] = (-4.0 * (3.0 - t2) + 2.0 * (6.0 + t2) * c) / (3.0 * t4) + 1j * (
        -12.0 * t + 2.0 * (6.0 + t2) * s
    ) / (3.0 * t4)
    a[3, big] = (2.0 * (3.0 - t2) - (6.0 + t2) * c) / (6.0 * t4) + 1j * (
        6.0 * t - (6.0 + t2) * s
    ) / (6.0 * t4)
    return w, a


def finite_fourier_transform(
    x: ArrayLike,
    dt_s: float,
    frequencies_hz: ArrayLike,
    *,
    method: str = "chirp-z",
    endpoint_correction: bool = True,
    start_s: float = 0.0,
) -> NDArray[np.complex128]:
    """The finite Fourier transform of a uniformly sampled record at chosen frequencies.

    See the module documentation for the formulas (SIDPAC ``fint``/``czts``/``ficor``).

    Parameters
    ----------
    x
        The samples x_n = x(t_0 + n dt), shape ``(N,)`` or ``(N, n_channels)`` [any unit],
        N >= 8 with ``endpoint_correction`` (four samples at each end), else N >= 2.
    dt_s
        Sample interval [s], positive.
    frequencies_hz
        The frequencies f_k [Hz], 0 or more, below the Nyquist frequency 1 / (2 dt).
        ``"chirp-z"`` needs them uniformly spaced; ``"direct"`` takes any.
    method
        ``"chirp-z"`` (:func:`scipy.signal.czt`) or ``"direct"`` (the sum at each frequency).
    endpoint_correction
        Integrate the cubic interpolant of the samples (``ficor``); False gives dt times the
        plain sum (Euler's rule).
    start_s
        The time t_0 of the first sample [s]; it only turns the phase, exp(-j omega t_0).

    Returns
    -------
    numpy.ndarray
        Complex X(omega_k) [x's unit times s], shape ``(n_f,)`` or ``(n_f, n_channels)``.

    Raises
    ------
    InputError
        For too few samples, a value that is not finite, a non-positive dt, frequencies that
        are negative, at or above Nyquist, or (for chirp-z) not uniformly spaced, or an
        unknown method.
    """
    values = _samples(x, "x")
    one = values.ndim == 1
    if one:
        values = values[:, None]
    if not (np.isfinite(dt_s) and dt_s > 0):
        raise InputError(f"dt_s = {dt_s:g} s must be positive")
    if not np.isfinite(start_s):
        raise InputError("start_s must be finite")
    if method not in FOURIER_METHODS:
        raise InputError(f"method '{method}' must be one of {', '.join(FOURIER_METHODS)}")
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    if f.ndim != 1 or f.size == 0 or not np.all(np.isfinite(f)):
        raise InputError("frequencies_hz must be one or more finite frequencies")
    nyquist = 0.5 / dt_s
    if np.any(f < 0) or np.any(f >= nyquist):
        raise InputError(
            f"frequencies must be from 0 to below the Nyquist frequency {nyquist:g} Hz "
            f"(got {f.min():g} to {f.max():g} Hz)"
        )
    omega = 2.0 * np.pi * f
    if method == "chirp-z" and not _uniform(omega):
        raise InputError("the chirp-z transform needs uniformly spaced frequencies; use 'direct'")
    n = values.shape[0]
    sums = _sums(values, omega, dt_s, method)
    if endpoint_correction:
        if n < 8:
            raise InputError(f"the endpoint correction needs 8 samples or more (got {n})")
        weight, a = _endpoint_weights(omega * dt_s)
        length_s = (n - 1) * dt_s
        head = np.conj(a).T @ values[:4]  # (n_f, n_ch): a_k conjugated for exp(-j omega t)
        tail = a.T @ values[::-1][:4]
        sums = weight[:, None] * sums + head + np.exp(-1j * omega * length_s)[:, None] * tail
    result = dt_s * np.exp(-1j * omega * start_s)[:, None] * sums
    return result[:, 0] if one else result
