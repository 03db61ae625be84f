"""Atmospheric disturbances: Dryden turbulence (low altitude) and the discrete 1-cosine gust.

Dryden model, MIL-F-8785C §3.7.2-3.7.3 (and MIL-HDBK-1797 Appendix A, the same forms), low
altitude (10 ft < h < 1000 ft), with h in feet:

- scales L_w = h and L_u = h / (0.177 + 0.000823 h)^1.2;
- intensities sigma_w = 0.1 W20 and sigma_u = sigma_w / (0.177 + 0.000823 h)^0.4, where W20, the
  wind speed at 20 ft, is 15 kt (light), 30 kt (moderate) or 45 kt (severe);
- spectra in spatial frequency Omega [rad/m], one-sided:
  Phi_u = sigma_u^2 (2 L_u / pi) / (1 + (L_u Omega)^2),
  Phi_w = sigma_w^2 (L_w / pi) (1 + 3 (L_w Omega)^2) / (1 + (L_w Omega)^2)^2.

Turbulence is frozen in space and flown through at the trim airspeed V (Taylor's hypothesis), so
temporal frequency is omega = V Omega and Phi(omega) = Phi(Omega) / V. The time series are the
outputs of the shaping filters

    H_u(s) = sigma_u sqrt(2 T_u) / (1 + T_u s),
    H_w(s) = sigma_w sqrt(T_w) (1 + sqrt(3) T_w s) / (1 + T_w s)^2,   T = L / V,

driven by unit-intensity white noise, discretised **exactly** (zero-order hold of the state
transition and the Van Loan integral of the noise covariance, in closed form), so the samples
have the continuous process's covariance at every lag, on a uniform grid or any other. The
first state is drawn from the filters' stationary covariance, so the series is stationary from
its first sample (no burn-in).

One generator serves a single run and a batch. :func:`dryden_samples` samples one aircraft's
gusts at a fixed rate, and :func:`make_wind` puts a cubic spline through them, a smooth wind for
the adaptive integrator (:class:`WindField`, evaluated at any array of times at once).
:func:`dryden_gusts` gives N aircraft their gusts on the integration grid of the batched
engine, each from its own seed, so aircraft i meets the same gusts alone or in any batch.

A run that starts from a still-air trim can ramp the turbulence in: the field is multiplied by
the raised cosine r(t) = (1 - cos(pi t / T_r)) / 2 for t < T_r and by 1 after, so it starts at 0
with zero slope (no jolt) and equals the unramped field exactly from T_r on. Discrete gusts are
never ramped: each has its own start time.

The 1-cosine gust (MIL-F-8785C §3.7.4): v(t) = (v_m / 2)(1 - cos(2 pi (t - t0) / d)) for
t0 <= t <= t0 + d, zero elsewhere.

Signs: u_g is along body x (a tailwind is positive), w_g along body z (a downdraft is positive).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError

if TYPE_CHECKING:  # scipy is imported where it is used: `gffsim simulate --help` needs none
    from scipy.interpolate import CubicSpline

__all__ = [
    "INTENSITY_W20_MPS",
    "MAX_TURBULENCE_SAMPLES",
    "SAMPLE_RATE_RANGE_HZ",
    "DiscreteGust",
    "DrydenParameters",
    "WindField",
    "dryden_gusts",
    "dryden_parameters",
    "dryden_psd",
    "dryden_samples",
    "make_wind",
    "turbulence_ramp",
    "turbulence_sample_count",
]

FOOT_M = 0.3048
KNOT_MPS = 1852.0 / 3600.0
INTENSITY_W20_MPS = {"light": 15 * KNOT_MPS, "moderate": 30 * KNOT_MPS, "severe": 45 * KNOT_MPS}
LOW_ALTITUDE_RANGE_M = (10 * FOOT_M, 1000 * FOOT_M)
# Samples per component of one call (for a batch: aircraft times grid points). A single run's
# sample costs about 130 bytes at the peak (noise, the filter outputs and the spline's
# coefficients), a batch's about 48 (dryden_gusts), so the limit bounds the work near 650 MB.
MAX_TURBULENCE_SAMPLES = 5_000_000
SAMPLE_RATE_RANGE_HZ = (0.1, 1000.0)  # of the samples a spline is put through [Hz]


@dataclass(frozen=True)
class DrydenParameters:
    """Scales and intensities of low-altitude Dryden turbulence.

    Attributes
    ----------
    altitude_m
        Altitude [m].
    intensity
        ``"light"``, ``"moderate"`` or ``"severe"``.
    length_u_m, length_w_m
        Scale lengths L_u and L_w [m].
    sigma_u_mps, sigma_w_mps
        Standard deviations of u_g and w_g [m/s].
    """

    altitude_m: float
    intensity: str
    length_u_m: float
    length_w_m: float
    sigma_u_mps: float
    sigma_w_mps: float


def dryden_parameters(altitude_m: float, intensity: str) -> DrydenParameters:
    """Low-altitude Dryden scales and intensities, MIL-F-8785C §3.7.3.

    Parameters
    ----------
    altitude_m
        Altitude above ground [m], 3.05 to 304.8 m (10 to 1000 ft).
    intensity
        ``"light"``, ``"moderate"`` or ``"severe"``.

    Returns
    -------
    DrydenParameters
    """
    if intensity not in INTENSITY_W20_MPS:
        raise InputError(f"turbulence intensity {intensity!r} must be light, moderate or severe")
    low, high = LOW_ALTITUDE_RANGE_M
    if not (math.isfinite(altitude_m) and low <= altitude_m <= high):
        raise InputError(
            f"altitude {altitude_m:g} m is outside the low-altitude Dryden model's range "
            f"{low:.2f} to {high:.1f} m (10 to 1000 ft)"
        )
    length_u, length_w, sigma_u, sigma_w = _dryden_scales(np.array(altitude_m), intensity)
    return DrydenParameters(
        altitude_m=altitude_m,
        intensity=intensity,
        length_u_m=float(length_u),
        length_w_m=float(length_w),
        sigma_u_mps=float(sigma_u),
        sigma_w_mps=float(sigma_w),
    )


def dryden_psd(
    parameters: DrydenParameters, airspeed_mps: float, frequency_hz: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """One-sided Dryden spectra of u_g and w_g over temporal frequency [(m/s)^2 / Hz].

    Parameters
    ----------
    parameters
        From :func:`dryden_parameters`.
    airspeed_mps
        Speed through the frozen field [m/s].
    frequency_hz
        Frequencies [Hz].

    Returns
    -------
    tuple of numpy.ndarray
        Phi_u and Phi_w per Hz: 2 pi Phi(Omega) / V with Omega = 2 pi f / V; each integrates
        to sigma^2 over f from 0 to infinity.
    """
    omega_spatial = 2 * np.pi * np.asarray(frequency_hz, dtype=float) / airspeed_mps
    lu, lw = parameters.length_u_m, parameters.length_w_m
    phi_u = parameters.sigma_u_mps**2 * (2 * lu / np.pi) / (1 + (lu * omega_spatial) ** 2)
    phi_w = (
        parameters.sigma_w_mps**2
        * (lw / np.pi)
        * (1 + 3 * (lw * omega_spatial) ** 2)
        / (1 + (lw * omega_spatial) ** 2) ** 2
    )
    per_hz = 2 * np.pi / airspeed_mps  # d(Omega)/df
    return phi_u * per_hz, phi_w * per_hz


# --- the shaping filters, nondimensional ------------------------------------------------------
# In the time s = t / T each filter is the same for every aircraft, altitude and speed; only
# its step r = dt / T and its output gain sigma differ. With unit white noise eta(s) (unit
# white noise xi(t) in t is T^(-1/2) eta(s)) the states are
#   u:  a' = -a + eta,                          u_g = sigma_u sqrt(2) a   (H_u, x = T^(1/2) a)
#   w:  a1' = a2,  a2' = -a1 - 2 a2 + eta,      w_g = sigma_w (a1 + sqrt(3) a2)
# (H_w in controllable form, x1 = T^(3/2) a1, x2 = T^(1/2) a2), so that
#   sigma_u sqrt(2) / (1 + p) and sigma_w (1 + sqrt(3) p) / (1 + p)^2, p = T s,
# are the forms of the module docstring. Over a step r the exact discretisation (zero-order hold
# of the state transition and the Van Loan integral of the noise; Van Loan, IEEE TAC 23, 1978)
# is, with I_k(r) = int_0^r s^k e^(-2 s) ds = k! 2^-(k+1) P(k+1, 2 r) (P the regularised lower
# incomplete gamma function, which keeps its relative accuracy for small r):
#   u:  Phi = e^-r,  Q = I_0;
#   w:  Phi = e^-r [[1 + r, r], [-r, 1 - r]]  (A + 1 is nilpotent),
#       Q = [[I_2, I_1 - I_2], [I_1 - I_2, I_0 - 2 I_1 + I_2]]  (e^(A s) B = e^-s [s, 1 - s]).
# An infinitely long step from rest gives the stationary covariances, 1/2 and diag(1/4, 1/4):
# the first sample is drawn from them, so the series is stationary from its first sample.


# A uniform grid goes through scipy's lfilter, any other through a loop over the steps,
# vectorised over aircraft (measured here, noise included: 1024 aircraft on 4001 times 0.37 s
# either way; one aircraft's 60 s at 20 Hz 0.3 ms by lfilter, 8 ms by the loop). Uniform grids
# of at most this many points take the loop too (none; the tests compare the two with it).
_STEP_LOOP_MAX_POINTS = 0


def _dryden_scales(
    altitude_m: NDArray[np.float64], intensity: str
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """L_u, L_w [m], sigma_u, sigma_w [m/s] at each altitude (MIL-F-8785C §3.7.3; unchecked)."""
    h_ft = np.asarray(altitude_m, dtype=float) / FOOT_M
    factor = 0.177 + 0.000823 * h_ft
    sigma_w = np.full_like(h_ft, 0.1 * INTENSITY_W20_MPS[intensity])
    return h_ft / factor**1.2 * FOOT_M, h_ft * FOOT_M, sigma_w / factor**0.4, sigma_w


def _output_gains() -> tuple[float, NDArray[np.float64]]:
    """C of the nondimensional u and w filters, per unit sigma: sqrt(2) and (1, sqrt(3))."""
    return math.sqrt(2.0), np.array([1.0, math.sqrt(3.0)])


def _transitions(
    r_u: NDArray[np.float64], r_w: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """State transitions over steps r = dt / T: Phi_u (...) and Phi_w (..., 2, 2)."""
    decay = np.exp(-r_w)
    phi_w = np.empty((*np.shape(r_w), 2, 2))
    phi_w[..., 0, 0] = decay * (1.0 + r_w)
    phi_w[..., 0, 1] = decay * r_w
    phi_w[..., 1, 0] = -decay * r_w
    phi_w[..., 1, 1] = decay * (1.0 - r_w)
    return np.exp(-r_u), phi_w


def _noise_factors(
    r_u: NDArray[np.float64], r_w: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Square roots of the step noise covariances: sqrt(Q_u) (...) and the Cholesky factor of
    Q_w (..., 2, 2), lower triangular (r = inf: the stationary covariances)."""
    from scipy.special import gammainc

    def integral(k: int, r: NDArray[np.float64]) -> NDArray[np.float64]:  # I_k(r), see above
        return np.asarray(math.factorial(k) / 2.0 ** (k + 1) * gammainc(k + 1, 2.0 * r))

    i0, i1, i2 = (integral(k, np.asarray(r_w, dtype=float)) for k in range(3))
    q_w = np.empty((*np.shape(r_w), 2, 2))
    q_w[..., 0, 0] = i2
    q_w[..., 0, 1] = q_w[..., 1, 0] = i1 - i2
    q_w[..., 1, 1] = i0 - 2.0 * i1 + i2
    return np.sqrt(integral(0, np.asarray(r_u, dtype=float))), np.linalg.cholesky(q_w)


def _scaled_noise(
    noise: NDArray[np.float64],
    l_u: NDArray[np.float64] | None = None,
    l_w: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]] | None = None,
) -> None:
    """Turn unit normal draws e (3, N, n) into the state noise v = L e, in place: the first
    sample into the stationary first state (L of an infinite step), samples k >= 1 (when the
    factors are given) into the noise of step k, with sqrt(Q_u) ``l_u`` and the Cholesky
    factor's entries (0, 0), (1, 0) and (1, 1) ``l_w`` of the step (broadcast over the rest)."""

    def scale(rows: slice, l_u: Any, l_00: Any, l_10: Any, l_11: Any) -> None:
        noise[0, :, rows] *= l_u
        noise[2, :, rows] = l_10 * noise[1, :, rows] + l_11 * noise[2, :, rows]
        noise[1, :, rows] *= l_00

    first_u, first_w = _noise_factors(np.array(np.inf), np.array(np.inf))
    scale(slice(0, 1), first_u, *_cholesky_entries(first_w))
    if noise.shape[2] > 1 and l_u is not None and l_w is not None:
        scale(slice(1, None), l_u, *l_w)


def _cholesky_entries(
    l_w: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Entries (0, 0), (1, 0) and (1, 1) of lower-triangular factors (..., 2, 2)."""
    return l_w[..., 0, 0], l_w[..., 1, 0], l_w[..., 1, 1]


def _filtered(
    grid_s: NDArray[np.float64],
    time_u_s: NDArray[np.float64],
    time_w_s: NDArray[np.float64],
    noise: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Unit-sigma u_g and w_g (N, n) on ``grid_s`` from unit normal draws ``noise`` (3, N, n),
    for filters of time constants T_u, T_w (N,) [s]. Overwrites ``noise``.

    The recursion z_0 = v_0, z_k = Phi_k z_(k-1) + v_k (each v_k = L_k e_k) is run on a uniform
    grid by ``scipy.signal.lfilter``, once for each set of aircraft sharing T_u and T_w, and on
    any other by a loop over the steps, vectorised over the aircraft. The choice depends on the
    grid alone, so an aircraft's gusts do not depend on the batch it is in.
    """
    steps = np.diff(grid_s)
    c_u, c_w = _output_gains()
    uniform = steps.size > 0 and np.ptp(steps) <= 1e-9 * steps.mean()  # one time: the loop's
    if uniform and grid_s.size > _STEP_LOOP_MAX_POINTS:
        from scipy.signal import lfilter

        step = (grid_s[-1] - grid_s[0]) / steps.size
        pairs, group = np.unique(np.column_stack((time_u_s, time_w_s)), axis=0, return_inverse=True)
        group = group.ravel()
        r_u, r_w = step / pairs[:, 0], step / pairs[:, 1]
        phi_u, _ = _transitions(r_u, r_w)
        for g in range(pairs.shape[0]):
            mine = np.flatnonzero(group == g)
            every = mine.size == noise.shape[1]
            part = noise if every else noise[:, mine]
            l_u, l_w = _noise_factors(r_u[g], r_w[g])
            _scaled_noise(part, l_u, _cholesky_entries(l_w))
            # Phi_w = lam P [[1, r], [0, 1]] P^-1 with lam = e^-r, P = [[1, 1], [-1, 0]] (its
            # Jordan form): two first-order recursions of pole lam, zeta_2 driven by the noise,
            # zeta_1 by the noise and lam r zeta_2 of the step before; z = P zeta. (A second-
            # order lfilter of the same recursion has a double pole near 1 and loses 5 digits.)
            # Each result takes the place of its input: about 8 bytes a sample more at the peak.
            lam, r = np.exp(-r_w[g]), r_w[g]  # the decay of _transitions
            pole = [1.0, -lam]
            part[1] += part[2]  # s = P^-1 v: s_2 = v_1 + v_2, s_1 = -v_2
            part[2] *= -1.0
            part[1] = lfilter([1.0], pole, part[1], axis=-1)  # zeta_2
            part[2, :, 1:] += (lam * r) * part[1, :, :-1]
            part[2] = lfilter([1.0], pole, part[2], axis=-1)  # zeta_1
            part[2] *= c_w[0] - c_w[1]  # w = c . P zeta = (c_0 - c_1) zeta_1 + c_0 zeta_2
            part[1] *= c_w[0]
            part[1] += part[2]
            part[0] = lfilter([1.0], [1.0, -phi_u[g]], part[0], axis=-1)
            part[0] *= c_u
            if not every:
                noise[:2, mine] = part[:2]
        return noise[0], noise[1]
    # any grid: exact for each step length (the grid's few distinct steps share the work)
    distinct, which = np.unique(steps, return_inverse=True)
    r_u = distinct[:, None] / time_u_s[None, :]
    r_w = distinct[:, None] / time_w_s[None, :]
    phi_u, phi_w = _transitions(r_u, r_w)
    l_u, l_w = _noise_factors(r_u, r_w)
    p_00, p_01, p_10, p_11 = (phi_w[..., i, j].copy() for i, j in ((0, 0), (0, 1), (1, 0), (1, 1)))
    l_00, l_10, l_11 = (e.copy() for e in _cholesky_entries(l_w))
    _scaled_noise(noise[:, :, :1])  # the first state; the steps' noise is scaled in the loop
    z_u, z_1, z_2 = z = np.empty((3, grid_s.size, noise.shape[1]))  # time first: a row a step
    for source, target in zip(noise, z, strict=True):
        _transpose_into(source, target)
    for k, j in enumerate(which.tolist(), start=1):
        e_1 = z_1[k].copy()  # z_k = Phi z_(k-1) + L e_k, e_k in the row it overwrites
        z_u[k] = phi_u[j] * z_u[k - 1] + l_u[j] * z_u[k]
        z_1[k] = p_00[j] * z_1[k - 1] + p_01[j] * z_2[k - 1] + l_00[j] * e_1
        z_2[k] = p_10[j] * z_1[k - 1] + p_11[j] * z_2[k - 1] + l_10[j] * e_1 + l_11[j] * z_2[k]
    z_u *= c_u
    z_1 *= c_w[0]
    z_2 *= c_w[1]
    z_1 += z_2
    _transpose_into(z_u, noise[0])  # the outputs into the noise's place (N, n)
    _transpose_into(z_1, noise[1])
    return noise[0], noise[1]


def _transpose_into(source: NDArray[np.float64], target: NDArray[np.float64]) -> None:
    """``target[...] = source`` with its first two axes swapped, in blocks of 256 along the
    target's second axis (a plain transposed copy of a (1024, 8000) array strides across
    memory pages and takes 6 times as long)."""
    for start in range(0, target.shape[1], 256):
        target[:, start : start + 256] = source[start : start + 256].swapaxes(0, 1)


def turbulence_sample_count(
    parameters: DrydenParameters, airspeed_mps: float, duration_s: float, rate_hz: float
) -> float:
    """Samples :func:`dryden_samples` draws per component (a float, to compare with a limit
    before anything is allocated).

    Parameters
    ----------
    parameters
        From :func:`dryden_parameters` (the count does not depend on it: there is no burn-in).
    airspeed_mps
        Speed through the frozen field [m/s], positive (nor on it).
    duration_s
        Length [s].
    rate_hz
        Sample rate [Hz].

    Returns
    -------
    float
        ``duration * rate + 2``, at least the ``ceil(duration * rate) + 1`` samples drawn.
    """
    if not (math.isfinite(rate_hz) and rate_hz > 0 and math.isfinite(duration_s)):
        raise InputError(f"turbulence sample rate {rate_hz:g} Hz must be a positive number")
    return duration_s * rate_hz + 2.0


def dryden_samples(
    parameters: DrydenParameters,
    airspeed_mps: float,
    duration_s: float,
    rate_hz: float,
    rng: np.random.Generator,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Stationary samples of u_g and w_g at ``rate_hz`` over [0, duration_s].

    The same generator as :func:`dryden_gusts`: with ``rng = np.random.default_rng(seed)`` the
    samples equal ``dryden_gusts`` of that seed on the grid ``k / rate_hz`` without a ramp.

    Parameters
    ----------
    parameters
        From :func:`dryden_parameters`.
    airspeed_mps
        Speed through the frozen field [m/s].
    duration_s
        Length [s].
    rate_hz
        Sample rate [Hz].
    rng
        Random generator (seeded for reproducible turbulence); one draw of shape (n, 3).

    Returns
    -------
    tuple of numpy.ndarray
        Times [s], u_g [m/s] and w_g [m/s].
    """
    if not (math.isfinite(airspeed_mps) and airspeed_mps > 0):
        raise InputError("turbulence needs a positive airspeed")
    count = turbulence_sample_count(parameters, airspeed_mps, duration_s, rate_hz)
    if count > MAX_TURBULENCE_SAMPLES:
        raise InputError(
            f"turbulence over {duration_s:g} s at {rate_hz:g} Hz needs {count:.3g} samples; "
            f"the limit is {MAX_TURBULENCE_SAMPLES:.3g}: shorten the run or lower the "
            "turbulence sample rate"
        )
    n = math.ceil(duration_s * rate_hz) + 1
    times = np.arange(n, dtype=np.float64) / rate_hz
    noise = np.ascontiguousarray(rng.standard_normal((n, 3)).T)[:, None, :]
    u, w = _filtered(
        times,
        np.array([parameters.length_u_m / airspeed_mps]),
        np.array([parameters.length_w_m / airspeed_mps]),
        noise,
    )
    return times, parameters.sigma_u_mps * u[0], parameters.sigma_w_mps * w[0]


def dryden_gusts(
    grid_s: ArrayLike,
    airspeed_mps: ArrayLike,
    altitude_m: ArrayLike,
    intensity: str,
    seeds: ArrayLike,
    ramp_s: float = 5.0,
    rate_hz: float | None = None,
) -> NDArray[np.float64]:
    """Dryden gusts of N aircraft on a time grid, each from its own seed.

    The generator of :func:`dryden_samples` (the exact discretisation of MIL-F-8785C's shaping
    filters, stationary from the first sample), run for N aircraft at once. Aircraft i's gusts
    depend only on its own airspeed, altitude and seed (``np.random.default_rng(seed)``, i.e. a
    Generator on ``SeedSequence(seed)``, one draw of shape ``(n, 3)``): it meets the same gusts
    alone, in any batch and in any chunk of one. On any grid, uniform or not, the samples have
    the continuous process's covariance at every pair of grid times.

    Memory is the caller's: about 48 bytes per aircraft per grid point at the peak (the three
    noise streams, filtered in place, and the two outputs), plus 72 bytes per aircraft per
    distinct step length on a non-uniform grid; with ``rate_hz``, 32 bytes per aircraft per
    grid point and 80 per sample. At most :data:`MAX_TURBULENCE_SAMPLES` aircraft times grid
    points (or samples, if more) per call: split a larger batch into chunks.

    Parameters
    ----------
    grid_s
        Times [s], shape ``(n,)``, strictly increasing; the ramp-in is counted from t = 0.
    airspeed_mps
        Speed of each aircraft through its frozen field [m/s], shape ``(N,)`` or a scalar;
        positive.
    altitude_m
        Altitude of each aircraft's turbulence model [m], ``(N,)`` or a scalar; 3.05 to
        304.8 m (10 to 1000 ft).
    intensity
        ``"light"``, ``"moderate"`` or ``"severe"``, for every aircraft.
    seeds
        Turbulence seed of each aircraft, shape ``(N,)``, integers 0 or more.
    ramp_s
        Raised-cosine ramp-in T_r [s], 0 (none) or more: the gusts are multiplied by
        :func:`turbulence_ramp` of the grid times.
    rate_hz
        None (the default): the gusts exactly at the grid times. A sample rate [Hz], 0.1 to
        1000: the gusts are drawn at ``k / rate_hz`` over [0, last grid time + 1 s], and a
        cubic spline through them is read at the grid times (which must then be 0 or more),
        as :func:`make_wind` does for a single run: aircraft i then meets the very wind of
        ``make_wind`` with its seed, and the generator draws far fewer samples than on a fine
        grid (20 Hz against the 200 Hz of the ends and middles of 10 ms RK4 steps).

    Returns
    -------
    numpy.ndarray
        Shape ``(N, n, 2)``: u_g (body x, a tailwind positive) and w_g (body z, a downdraft
        positive) [m/s].
    """
    grid = np.asarray(grid_s, dtype=float)
    seed_list = np.asarray(seeds)
    if seed_list.ndim != 1 or seed_list.size == 0:
        raise InputError("seeds must be a list of one integer seed per aircraft")
    if seed_list.dtype.kind not in "iu" or (seed_list.dtype.kind == "i" and seed_list.min() < 0):
        raise InputError("seeds must be integers, 0 or more")
    count = seed_list.size
    if grid.ndim != 1 or grid.size == 0 or not np.all(np.isfinite(grid)):
        raise InputError("the turbulence time grid must be a non-empty list of finite times [s]")
    if np.any(np.diff(grid) <= 0):
        raise InputError("the turbulence time grid must be strictly increasing")
    if not (math.isfinite(ramp_s) and ramp_s >= 0):
        raise InputError(f"turbulence ramp-in {ramp_s:g} s must be 0 or a positive number")
    if intensity not in INTENSITY_W20_MPS:
        raise InputError(f"turbulence intensity {intensity!r} must be light, moderate or severe")
    try:
        speed = np.broadcast_to(np.asarray(airspeed_mps, dtype=float), (count,))
        height = np.broadcast_to(np.asarray(altitude_m, dtype=float), (count,))
    except ValueError:
        raise InputError(
            f"airspeed_mps and altitude_m must be one value or one per aircraft ({count})"
        ) from None
    bad = np.flatnonzero(~(np.isfinite(speed) & (speed > 0)))
    if bad.size:
        raise InputError(
            f"turbulence needs a positive airspeed: aircraft {bad[0]} has {speed[bad[0]]:g} m/s"
        )
    low, high = LOW_ALTITUDE_RANGE_M
    bad = np.flatnonzero(~((height >= low) & (height <= high)))
    if bad.size:
        raise InputError(
            f"altitude {height[bad[0]]:g} m of aircraft {bad[0]} is outside the low-altitude "
            f"Dryden model's range {low:.2f} to {high:.1f} m (10 to 1000 ft)"
        )
    samples = grid
    if rate_hz is not None:
        low, high = SAMPLE_RATE_RANGE_HZ
        if not (math.isfinite(rate_hz) and low <= rate_hz <= high):
            raise InputError(f"turbulence rate_hz = {rate_hz:g} is outside {low:g} to {high:g} Hz")
        if grid[0] < 0:
            raise InputError("with a turbulence rate_hz the time grid must start at 0 s or later")
        # the samples of make_wind for a run of grid[-1] s: 1 s more, for the spline's end
        samples = np.arange(math.ceil((grid[-1] + 1.0) * rate_hz) + 1, dtype=np.float64) / rate_hz
    points = max(grid.size, samples.size)
    if float(count) * points > MAX_TURBULENCE_SAMPLES:
        raise InputError(
            f"turbulence for {count} aircraft on {points} grid times needs "
            f"{float(count) * points:.3g} samples; the limit is "
            f"{MAX_TURBULENCE_SAMPLES:.3g} per call: split the aircraft into chunks"
        )
    noise = np.empty((3, count, samples.size))
    for i, seed in enumerate(seed_list.tolist()):
        noise[:, i, :] = np.random.default_rng(seed).standard_normal((samples.size, 3)).T
    length_u, length_w, sigma_u, sigma_w = _dryden_scales(height, intensity)
    u, w = _filtered(samples, length_u / speed, length_w / speed, noise)
    gusts = np.empty((count, samples.size, 2))
    np.multiply(u, sigma_u[:, None], out=gusts[:, :, 0])
    np.multiply(w, sigma_w[:, None], out=gusts[:, :, 1])
    del noise, u, w
    if rate_hz is not None:
        from scipy.interpolate import CubicSpline

        spline = CubicSpline(samples, gusts.transpose(1, 0, 2))  # as make_wind's, per aircraft
        del gusts
        gusts = np.empty((count, grid.size, 2))
        _transpose_into(spline(grid), gusts)
    gusts *= turbulence_ramp(grid, ramp_s)[None, :, None]
    return gusts


def turbulence_ramp(time_s: ArrayLike, ramp_s: float) -> NDArray[np.float64]:
    """The ramp-in factor r(t) = (1 - cos(pi t / T_r)) / 2 before T_r, exactly 1 after [-].

    Parameters
    ----------
    time_s
        Times [s].
    ramp_s
        Ramp length T_r [s]; 0 or less for none (r = 1).

    Returns
    -------
    numpy.ndarray
        r(t), 0 at t <= 0 and 1 from T_r on [-].
    """
    t = np.asarray(time_s, dtype=float)
    factor = np.ones_like(t)
    if ramp_s > 0:
        early = t < ramp_s  # the cosine only there: simulate reads the wind at every stage
        factor[early] = 0.5 * (1.0 - np.cos(np.pi * np.clip(t[early], 0.0, ramp_s) / ramp_s))
    return factor


@dataclass(frozen=True)
class DiscreteGust:
    """A 1-cosine gust of the air mass.

    Attributes
    ----------
    component
        ``"u"`` (along body x) or ``"w"`` (along body z, down).
    amplitude_mps
        Peak velocity v_m [m/s].
    start_s
        When it starts [s].
    duration_s
        How long it lasts [s].
    """

    component: str
    amplitude_mps: float
    start_s: float
    duration_s: float

    def __post_init__(self) -> None:
        if self.component not in ("u", "w"):
            raise InputError(f"gust component {self.component!r} must be u or w")
        if not (
            math.isfinite(self.amplitude_mps)
            and math.isfinite(self.start_s)
            and self.start_s >= 0
            and math.isfinite(self.duration_s)
            and self.duration_s > 0
        ):
            raise InputError("a gust needs a finite amplitude, start >= 0 and duration > 0")

    def __call__(self, time_s: ArrayLike) -> NDArray[np.float64]:
        """Gust velocity at ``time_s`` [m/s]."""
        tau = (np.asarray(time_s, dtype=float) - self.start_s) / self.duration_s
        inside = (tau >= 0) & (tau <= 1)
        return np.where(inside, 0.5 * self.amplitude_mps * (1 - np.cos(2 * np.pi * tau)), 0.0)

    @property
    def breakpoints_s(self) -> tuple[float, float]:
        """Start and end [s], where its second derivative jumps."""
        return self.start_s, self.start_s + self.duration_s


@dataclass(frozen=True)
class WindField:
    """Air-mass velocity over time: Dryden turbulence plus discrete gusts.

    Attributes
    ----------
    turbulence
        Dryden parameters, or None.
    gusts
        Discrete gusts.
    seed
        Seed of the turbulence.
    ramp_s
        Length T_r of the raised-cosine ramp-in of the turbulence [s]; 0 for none. Gusts are
        not ramped.
    """

    turbulence: DrydenParameters | None = None
    gusts: tuple[DiscreteGust, ...] = ()
    seed: int | None = None
    ramp_s: float = 0.0
    _spline: CubicSpline | None = field(default=None, repr=False)  # (u_g, w_g) over time

    def __call__(self, time_s: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(u_g, w_g) at ``time_s`` [m/s]."""
        t = np.asarray(time_s, dtype=float)
        if self._spline is not None:
            both = self._spline(t)
            u, w = both[..., 0], both[..., 1]
            if self.ramp_s > 0:
                factor = self.ramp_factor(t)
                u, w = u * factor, w * factor
        else:
            u, w = np.zeros_like(t), np.zeros_like(t)
        for gust in self.gusts:
            if gust.component == "u":
                u = u + gust(t)
            else:
                w = w + gust(t)
        return u, w

    def ramp_factor(self, time_s: ArrayLike) -> NDArray[np.float64]:
        """The ramp-in factor :func:`turbulence_ramp` of ``time_s`` [s], T_r = ``ramp_s`` [-]."""
        return turbulence_ramp(time_s, self.ramp_s)

    @property
    def breakpoints_s(self) -> tuple[float, ...]:
        """Times where the wind is not smooth [s]: gust starts and ends, the ramp's end."""
        times = {b for g in self.gusts for b in g.breakpoints_s}
        if self.ramp_s > 0 and self._spline is not None:
            times.add(self.ramp_s)  # r'' jumps from -pi^2 / (2 T_r^2) to 0 there
        return tuple(sorted(times))


def make_wind(
    *,
    duration_s: float,
    airspeed_mps: float,
    altitude_m: float,
    turbulence: str | None = None,
    gusts: Sequence[DiscreteGust] = (),
    seed: int | None = None,
    rate_hz: float = 20.0,
    ramp_s: float = 0.0,
) -> WindField:
    """Build the wind for a run: optional Dryden turbulence and discrete gusts.

    Parameters
    ----------
    duration_s
        Length of the run [s].
    airspeed_mps
        Trim airspeed, the speed through the frozen turbulence [m/s].
    altitude_m
        Altitude of the turbulence model [m].
    turbulence
        ``"light"``, ``"moderate"``, ``"severe"`` or None.
    gusts
        Discrete gusts.
    seed
        Random seed; the same seed gives the same turbulence.
    rate_hz
        Sample rate of the turbulence before spline interpolation [Hz]. 20 Hz resolves the
        spectrum far beyond the airframe's modes (the GFF short period is near 0.4 Hz); a
        finer grid only makes the integrator take more steps through the rough signal.
    ramp_s
        Raised-cosine ramp-in of the turbulence [s], 0 or more; 0 for none (the field is then
        at full strength from t = 0). Gusts are never ramped.

    Returns
    -------
    WindField
    """
    if not (math.isfinite(ramp_s) and ramp_s >= 0):
        raise InputError(f"turbulence ramp-in {ramp_s:g} s must be 0 or a positive number")
    if turbulence is None:
        return WindField(gusts=tuple(gusts), seed=seed)
    parameters = dryden_parameters(altitude_m, turbulence)
    rng = np.random.default_rng(seed)
    times, u, w = dryden_samples(parameters, airspeed_mps, duration_s + 1.0, rate_hz, rng)
    from scipy.interpolate import CubicSpline

    spline = CubicSpline(times, np.column_stack((u, w)))
    return WindField(
        turbulence=parameters, gusts=tuple(gusts), seed=seed, ramp_s=float(ramp_s), _spline=spline
    )
