"""Input design: doublets and 3-2-1-1s sized from the short period, orthogonal optimised multisines,
amplitudes held within the alpha and load limits in simulation, and the standard errors each
design predicts (K&M ch. 9; SIDPAC mkmsswp, pf_cost, peakfactor).

**Doublet and 3-2-1-1.** A square-wave input puts its energy in a band set by its pulse width
w. The rule of thumb used here (K&M ch. 9; also Jategaonkar, *Flight Vehicle System
Identification*, 2006, ch. 2) is to place the peak of the input's energy spectrum |U(omega)|^2 on
the short period's natural frequency omega_n. For a doublet |U|^2 is proportional to
sin^4(omega w / 2) / omega^2, whose peak solves tan x = 2 x with x = omega w / 2, so
w = 2.331 / omega_n (the "2.3 / omega_n" of the textbooks). The 3-2-1-1's spectrum is broad:
it stays above half its peak from omega w = 0.28 to 2.65. Its unit width is set so that omega_n
falls on the local maximum in the middle of that band, omega w = 1.521 (the tests find it),
so w = 1.52 / omega_n, close to the 1.6 / omega_n rule quoted for Koehler's 3-2-1-1.

**Orthogonal multisines** (SIDPAC ``mkmsswp``; Morelli, IFAC SYSID 2003). On t = 0, dt, ...,
T - dt only harmonics k / T of the record length are used, so every component is periodic on the
record. The band is clipped to [max(f_min, 2 / T), min(f_max, 1 / (2 dt))] and widened to whole
harmonics (f_min down, f_max up). Input j of m takes harmonics j, j + m, j + 2m, ...: the inputs
share no frequency, so they are mutually orthogonal over the record, in time and in frequency.
Each input starts from Schroeder phases, phi_k = phi_(k-1) - 2 pi (f_k - f_(k-1)) T sum_(i<k) P_i
with flat power P_k = 1 / M, then its relative peak factor RPF = (max u - min u) / (2 sqrt(2)
rms(u)) (1 for a single sinusoid) is minimised over the phases, and the signal is shifted in
time to start at an upward zero crossing (every phase moves by omega_k tau), so it starts from
trim. Here gffsim departs from mkmsswp, which runs Nelder-Mead on the RPF itself from the
Schroeder phases. The peak max u - min u is replaced by the p-norms of u's positive and
negative parts, smooth in the phases, and minimised with their gradient (BFGS):

1. a broad search from the Schroeder phases and ``starts`` - 1 random ones (from a fixed
   generator, so a design repeats), p = 4 then 32, on a grid of 16 points per period of the
   highest harmonic;
2. the :data:`REFINED` best refined on the record's grid, p = 128, 512 then 2048 (the p-norm
   of N samples overestimates the peak by up to N^(1/p)), and the lowest RPF kept.

On three inputs over 0.1-2 Hz in 20 s (13 harmonics each) this gives RPF 1.093, 0.966 and
1.095 in under 2 s; Nelder-Mead from the Schroeder phases stops at 1.26-1.29. An input whose
harmonics are not all multiples of m is a complex envelope of period T / m turned by a
carrier, and it does not go much below 1.09; the input on the multiples of m is periodic in
T / m and reaches 1 or less.

**Limits.** :func:`fit_to_limits` flies the design from trim (:func:`gffsim.simulate.simulate`)
and scales its amplitude down until alpha stays within the aircraft's aerodynamic range and the
load factor n_z within the limits given, and the elevator within its travel.

**Predicted standard errors.** The Fisher information of a design is M = sum over samples of
S^T R^-1 S, with S the output sensitivities dy/dtheta
(:func:`gffsim.sensitivity.output_sensitivities`, one batched flight) and R the sensors' noise
variances from the model file's ``[sensors]`` (gffsim's default suite when it has none). An
output whose sensor samples at r Hz counts r T independent samples, so each output's sum is
weighted by r / (the grid's rate). The Cramer-Rao bound Cov = M^-1 is what an output-error fit
of that flight would reach with white sensor noise and a correct model: a lower bound, to
compare designs before flying them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError, NoSolutionError, shown
from gffsim.inputs import PiecewiseConstant, Sampled, doublet, three_two_one_one

if TYPE_CHECKING:  # annotations only
    from gffsim.aircraft.model import Aircraft
    from gffsim.analysis.modes import Mode
    from gffsim.trim import TrimResult

__all__ = [
    "DEFAULT_NZ_LIMITS_G",
    "DEFAULT_OUTPUTS",
    "DEFAULT_PARAMETERS",
    "DESIGN_TYPES",
    "PEAK_WIDTH_3211",
    "PEAK_WIDTH_DOUBLET",
    "DesignPrediction",
    "LimitedAmplitude",
    "Multisine",
    "doublet_width_s",
    "fisher_covariance",
    "fit_to_limits",
    "orthogonal_multisines",
    "predicted_standard_errors",
    "relative_peak_factor",
    "short_period_mode",
    "square_wave_input",
    "three_two_one_one_width_s",
]

DESIGN_TYPES = ("multisine", "3211", "doublet")
PEAK_WIDTH_DOUBLET = 2.3311223704144226  # 2 x, tan x = 2 x: the doublet's energy peak, omega w
PEAK_WIDTH_3211 = 1.5207467894731224  # omega w of the 3-2-1-1's mid-band energy maximum
TARGET_RPF = 1.01  # mkmsswp stops its rounds here
DEFAULT_STARTS = 32  # starting points of the phase search per input
MAX_STARTS = 500
REFINED = 4  # the best starts refined
SEARCH_POWERS = (4.0, 32.0)  # p of the broad search
REFINE_POWERS = (128.0, 512.0, 2048.0)  # p of the refinement
MAX_LIMIT_FLIGHTS = 8  # flights of fit_to_limits
DEFAULT_NZ_LIMITS_G = (0.0, 2.0)  # n_z within 1 +- 1 g of level flight
DEFAULT_PARAMETERS = (
    "CD0",
    "CL0",
    "CL_alpha_per_rad",
    "Cm0",
    "Cm_alpha_per_rad",
    "Cm_q_per_rad",
    "Cm_delta_e_per_rad",
)
DEFAULT_OUTPUTS = ("airspeed_mps", "alpha_rad", "theta_rad", "pitch_rate_radps")


def short_period_mode(aircraft: Aircraft, start: TrimResult) -> Mode:
    """The short-period mode of the aircraft linearised about a trim.

    Parameters
    ----------
    aircraft
        The aircraft.
    start
        Its trim (:func:`gffsim.trim.trim`).

    Returns
    -------
    Mode
        ``wn_radps`` and ``zeta`` of :func:`gffsim.analysis.modes.modal_analysis`.
    """
    from gffsim.analysis.linearize import linearize
    from gffsim.analysis.modes import modal_analysis

    return modal_analysis(linearize(aircraft, start)).short_period


def _check_wn(wn_radps: float) -> None:
    if not (math.isfinite(wn_radps) and wn_radps > 0):
        raise InputError(
            f"the short-period frequency {wn_radps:g} rad/s must be positive to size the input"
        )


def doublet_width_s(wn_radps: float) -> float:
    """The doublet's half-period w = 2.331 / omega_n [s] (energy peak on omega_n).

    Parameters
    ----------
    wn_radps
        The short-period natural frequency omega_n [rad/s], positive.
    """
    _check_wn(wn_radps)
    return PEAK_WIDTH_DOUBLET / wn_radps


def three_two_one_one_width_s(wn_radps: float) -> float:
    """The 3-2-1-1's unit width w = :data:`PEAK_WIDTH_3211` / omega_n [s] (energy peak on omega_n).

    Parameters
    ----------
    wn_radps
        The short-period natural frequency omega_n [rad/s], positive.
    """
    _check_wn(wn_radps)
    return PEAK_WIDTH_3211 / wn_radps


def square_wave_input(
    kind: str, amplitude_rad: float, wn_radps: float, *, start_s: float = 1.0
) -> PiecewiseConstant:
    """A doublet or 3-2-1-1 sized from the short period.

    Parameters
    ----------
    kind
        ``"doublet"`` or ``"3211"``.
    amplitude_rad
        Pulse height [rad] (elevator increment over trim).
    wn_radps
        Short-period natural frequency [rad/s].
    start_s
        When the first pulse starts [s].

    Returns
    -------
    PiecewiseConstant
    """
    if kind == "doublet":
        return doublet(amplitude_rad, start_s, doublet_width_s(wn_radps))
    if kind == "3211":
        return three_two_one_one(amplitude_rad, start_s, three_two_one_one_width_s(wn_radps))
    raise InputError(f"kind '{shown(kind)}' must be doublet or 3211")


def relative_peak_factor(u: ArrayLike) -> float:
    """RPF = (max u - min u) / (2 sqrt(2) rms(u)) [-]: 1 for a sinusoid (SIDPAC ``peakfactor``).

    Parameters
    ----------
    u
        Samples of a signal with zero mean over the record [any unit].
    """
    values = np.asarray(u, dtype=float)
    rms = math.sqrt(float(np.mean(values**2)))
    if rms == 0:
        raise InputError("the relative peak factor of a zero signal is undefined")
    return float(np.ptp(values)) / (2.0 * math.sqrt(2.0) * rms)


@dataclass(frozen=True)
class Multisine:
    """Mutually orthogonal multisines, one per input (SIDPAC ``mkmsswp``).

    Attributes
    ----------
    time_s
        Sample times 0, dt, ..., T - dt [s], shape ``(N,)``.
    signals
        The inputs, shape ``(N, m)`` [rad, or the amplitude's unit].
    harmonics
        Per input, its harmonic numbers k (frequencies k / T).
    phases_rad
        Per input, the phase of each harmonic [rad], wrapped to [-pi, pi].
    amplitudes
        Per input, the amplitude A_j: u_j = A_j sum_k sqrt(P_k) cos(2 pi k t / T + phi_k),
        scaled so that max |u_j| is the amplitude asked for.
    duration_s
        The record length T [s].
    relative_peak_factors
        Per input, its RPF [-].
    """

    time_s: NDArray[np.float64]
    signals: NDArray[np.float64]
    harmonics: tuple[NDArray[np.int64], ...]
    phases_rad: tuple[NDArray[np.float64], ...]
    amplitudes: NDArray[np.float64]
    duration_s: float
    relative_peak_factors: NDArray[np.float64]

    @property
    def frequencies_hz(self) -> tuple[NDArray[np.float64], ...]:
        """Per input, its frequencies k / T [Hz]."""
        return tuple(k / self.duration_s for k in self.harmonics)

    def evaluate(self, time_s: ArrayLike) -> NDArray[np.float64]:
        """The inputs at any times [s] (the sum of their cosines), shape ``(n, m)``.

        Parameters
        ----------
        time_s
            Times [s].
        """
        t = np.atleast_1d(np.asarray(time_s, dtype=float))
        columns = [
            _sum_of_cosines(t, k, phi, self.duration_s) * a
            for k, phi, a in zip(self.harmonics, self.phases_rad, self.amplitudes, strict=True)
        ]
        return np.column_stack(columns)

    def sampled(self, index: int = 0) -> Sampled:
        """One input as a :class:`~gffsim.inputs.Sampled` signal, back to 0 at T.

        Parameters
        ----------
        index
            Which input (0 for the first).
        """
        t = np.append(self.time_s, self.duration_s)
        u = np.append(self.signals[:, index], 0.0)
        return Sampled(t, u, "linear", source="orthogonal multisine")


def _sum_of_cosines(
    t: NDArray[np.float64], k: NDArray[np.int64], phi: NDArray[np.float64], duration_s: float
) -> NDArray[np.float64]:
    """sum_k sqrt(1 / M) cos(2 pi k t / T + phi_k) (flat power)."""
    omega = 2.0 * np.pi * k / duration_s
    return np.asarray(np.cos(np.outer(t, omega) + phi).sum(axis=1) / math.sqrt(k.size))


def _schroeder_phases(k: NDArray[np.int64], duration_s: float) -> NDArray[np.float64]:
    """phi_1 = 0, phi_k = phi_(k-1) - 2 pi (f_k - f_(k-1)) T sum_(i<k) P_i, flat P (mkmsswp)."""
    m = k.size
    f = k / duration_s
    phases = np.zeros(m)
    for i in range(1, m):
        phases[i] = phases[i - 1] - 2.0 * np.pi * (f[i] - f[i - 1]) * duration_s * i / m
    return phases


def _zero_crossing_shift(
    k: NDArray[np.int64], phi: NDArray[np.float64], duration_s: float, dt_s: float
) -> NDArray[np.float64]:
    """Phases of the signal moved in time to start at its first upward zero crossing."""
    from scipy.optimize import brentq

    omega = 2.0 * np.pi * k / duration_s
    t = np.arange(round(duration_s / dt_s), dtype=np.float64) * dt_s
    u = _sum_of_cosines(t, k, phi, duration_s)
    up = np.flatnonzero((u[:-1] < 0) & (u[1:] >= 0))
    if up.size == 0:
        return phi
    i = int(up[0])

    def value(time: float) -> float:
        return float(_sum_of_cosines(np.array([time]), k, phi, duration_s)[0])

    tau = brentq(value, t[i], t[i + 1]) if u[i + 1] != 0 else t[i + 1]
    return np.asarray(phi + omega * tau)


def _peak_cost(
    phi: NDArray[np.float64], waves: NDArray[np.complex128], power: float
) -> tuple[float, NDArray[np.float64]]:
    """A smooth stand-in for max u - min u: log of the p-norms of u's positive and negative
    parts (each tends to the peak as p grows), and its gradient in the phases.

    ``waves`` holds exp(j omega_k t_n), shape (N, M): u = Re(waves @ exp(j phi)) and
    du_n/dphi_k = -Im(waves_nk exp(j phi_k)), so a call is two complex matrix products.
    """
    rotation = np.exp(1j * phi)
    u = (waves @ rotation).real
    value, weights = 0.0, np.zeros(u.size)
    for sign in (1.0, -1.0):
        part = np.maximum(sign * u, 0.0)
        peak = float(part.max())
        ratio = (part / peak) ** power
        value += math.log(peak) + math.log(float(ratio.mean())) / power
        weights += sign * ratio / np.where(part > 0, part, 1.0) / float(ratio.sum())
    gradient = -((weights @ waves) * rotation).imag
    return value, np.asarray(gradient)


def _minimised(
    phi: NDArray[np.float64],
    waves: NDArray[np.complex128],
    powers: tuple[float, ...],
    iterations: int,
) -> NDArray[np.float64]:
    """The p-norm stand-in minimised for each p in turn (BFGS with its gradient)."""
    from scipy.optimize import minimize

    for power in powers:
        found = minimize(
            _peak_cost,
            phi,
            args=(waves, power),
            jac=True,
            method="BFGS",
            options={"maxiter": iterations},
        )
        phi = np.asarray(found.x)
    return phi


def _optimise_phases(
    k: NDArray[np.int64], duration_s: float, dt_s: float, starts: int
) -> NDArray[np.float64]:
    """Phases of least relative peak factor (see the module documentation): a broad search
    from Schroeder's and random phases on a coarse grid, the best few refined on the record's
    own grid, then the zero-crossing shift."""
    t = np.arange(round(duration_s / dt_s), dtype=np.float64) * dt_s
    basis = 2.0 * np.pi * np.outer(t, k / duration_s)
    # the search's grid: 16 points per period of the highest harmonic (or the record's own)
    step = max(1, math.floor(duration_s / (16 * int(k.max())) / dt_s))
    waves = np.exp(1j * basis)
    coarse = waves[::step]
    rng = np.random.default_rng(20030101)  # reproducible designs
    found = []
    for start in range(starts):
        phi = _schroeder_phases(k, duration_s) if start == 0 else rng.uniform(-np.pi, np.pi, k.size)
        phi = _minimised(phi, coarse, SEARCH_POWERS, 100)
        found.append((relative_peak_factor(np.cos(basis + phi).sum(axis=1)), start, phi))
    found.sort(key=lambda item: (item[0], item[1]))
    best_phi, best = found[0][2], found[0][0]
    for _, _, phi in found[:REFINED]:
        phi = _zero_crossing_shift(k, _minimised(phi, waves, REFINE_POWERS, 200), duration_s, dt_s)
        value = relative_peak_factor(np.cos(basis + phi).sum(axis=1))
        if value < best:
            best_phi, best = phi, value
    return np.asarray(np.angle(np.exp(1j * best_phi)))  # wrapped to [-pi, pi]


def orthogonal_multisines(
    n_inputs: int,
    duration_s: float,
    dt_s: float,
    band_hz: tuple[float, float],
    *,
    amplitudes: ArrayLike = 1.0,
    starts: int = DEFAULT_STARTS,
) -> Multisine:
    """Mutually orthogonal multisines with minimised relative peak factors (SIDPAC mkmsswp).

    See the module documentation for the method.

    Parameters
    ----------
    n_inputs
        The number m of inputs, 1 to 6.
    duration_s
        The record length T [s], 2 to 600 s.
    dt_s
        Sample interval [s], positive, with T / dt a whole number of samples.
    band_hz
        (f_min, f_max) [Hz]; clipped to [2 / T, Nyquist] and widened to whole harmonics.
    amplitudes
        The largest |u_j| of each input (one value for all) [rad or the signal's unit].
    starts
        Starting points of the phase optimisation per input, 1 to :data:`MAX_STARTS`: the
        Schroeder phases, then random phases from a fixed generator (a design repeats); the
        best is kept. More are slower and can get closer to RPF 1.

    Returns
    -------
    Multisine

    Raises
    ------
    InputError
        For a bad count, duration, step, band or amplitude, or a band with fewer than two
        harmonics per input.
    """
    if isinstance(n_inputs, bool) or not isinstance(n_inputs, (int, np.integer)):
        raise InputError("n_inputs must be a whole number")
    if not 1 <= n_inputs <= 6:
        raise InputError(f"n_inputs = {n_inputs} must be from 1 to 6")
    if not (math.isfinite(duration_s) and 2.0 <= duration_s <= 600.0):
        raise InputError(f"duration {duration_s:g} s must be from 2 to 600 s")
    if not (math.isfinite(dt_s) and 0 < dt_s <= duration_s / 20):
        raise InputError(f"dt_s = {dt_s:g} s must be positive and at most T / 20")
    n = round(duration_s / dt_s)
    if abs(n * dt_s - duration_s) > 1e-9 * duration_s:
        raise InputError(f"duration {duration_s:g} s is not a whole number of {dt_s:g} s steps")
    if not 1 <= starts <= MAX_STARTS:
        raise InputError(f"starts = {starts} must be from 1 to {MAX_STARTS}")
    low, high = (float(b) for b in band_hz)
    if not (math.isfinite(low) and math.isfinite(high) and 0 <= low < high):
        raise InputError(f"band {low:g} to {high:g} Hz must satisfy 0 <= low < high")
    a = np.broadcast_to(np.asarray(amplitudes, dtype=float), (n_inputs,)).copy()
    if not np.all(np.isfinite(a) & (a > 0)):
        raise InputError("every amplitude must be a positive number")
    # mkmsswp: clip to [2/T, Nyquist], widen to whole harmonics (f_min down, f_max up)
    asked = f"{low:g}-{high:g} Hz"
    low, high = max(low, 2.0 / duration_s), min(high, 0.5 / dt_s)
    if low >= high:
        raise InputError(
            f"the band {asked} is outside what a {duration_s:g} s record sampled at "
            f"{1 / dt_s:g} Hz holds ({2 / duration_s:g} Hz, two cycles, to the Nyquist "
            f"frequency {0.5 / dt_s:g} Hz); lengthen the record or move the band"
        )
    first = max(2, math.floor(low * duration_s + 1e-9))
    last = min(math.ceil(high * duration_s - 1e-9), (n - 1) // 2)
    harmonics = np.arange(first, last + 1)
    if harmonics.size < 2 * n_inputs:
        raise InputError(
            f"the band {asked} holds {harmonics.size} harmonics of 1/T = "
            f"{1 / duration_s:g} Hz, fewer than 2 per input; widen the band or lengthen the record"
        )
    t = np.arange(n, dtype=np.float64) * dt_s
    ks, phases, signals, rpfs = [], [], [], []
    for j in range(n_inputs):
        k = harmonics[j::n_inputs]  # interleaved: input j takes harmonics j, j + m, ...
        phi = _optimise_phases(k, duration_s, dt_s, starts)
        u = _sum_of_cosines(t, k, phi, duration_s)
        scale = a[j] / float(np.max(np.abs(u)))
        ks.append(k.astype(np.int64))
        phases.append(phi)
        signals.append(u * scale)
        rpfs.append(relative_peak_factor(u))
        a[j] = scale
    return Multisine(
        time_s=t,
        signals=np.column_stack(signals),
        harmonics=tuple(ks),
        phases_rad=tuple(phases),
        amplitudes=a,
        duration_s=float(duration_s),
        relative_peak_factors=np.array(rpfs),
    )


@dataclass(frozen=True)
class LimitedAmplitude:
    """A design's amplitude after the limits were flown.

    Attributes
    ----------
    amplitude_rad
        The amplitude kept [rad] (the largest elevator increment).
    requested_rad
        The amplitude asked for [rad].
    scale
        kept / requested, 1 when no limit was reached [-].
    alpha_range_rad
        The lowest and highest alpha of the flight at the kept amplitude [rad].
    nz_range_g
        The lowest and highest n_z [g].
    limiting
        What set the scale: ``"none"``, ``"alpha"``, ``"n_z"``, ``"elevator travel"`` or
        ``"flight (...)"`` (a larger amplitude stopped the flight, for the reason given).
    """

    amplitude_rad: float
    requested_rad: float
    scale: float
    alpha_range_rad: tuple[float, float]
    nz_range_g: tuple[float, float]
    limiting: str


def fit_to_limits(
    aircraft: Aircraft,
    start: TrimResult,
    shape: Sampled | PiecewiseConstant,
    amplitude_rad: float,
    duration_s: float,
    *,
    nz_limits_g: tuple[float, float] = DEFAULT_NZ_LIMITS_G,
    alpha_limits_rad: tuple[float, float] | None = None,
    margin: float = 0.95,
) -> LimitedAmplitude:
    """Scale an input down until its flight from trim stays within alpha, n_z and elevator limits.

    The input is ``shape`` times amplitude / max |shape|. Each flight
    (:func:`gffsim.simulate.simulate`) measures the excursions from trim as the share of each
    allowance used (the room from trim to the limit); the next amplitude scales the last by
    ``margin`` over the worst share (excursions are nearly linear in the amplitude), kept
    between the largest amplitude that held and the smallest that did not. It stops at the
    amplitude asked for, or once a flight holds with the worst share at ``margin`` or more,
    after at most :data:`MAX_LIMIT_FLIGHTS` flights; the largest that held is kept.

    Parameters
    ----------
    aircraft
        The aircraft.
    start
        The trim it starts from.
    shape
        The input's shape (elevator increment), any scale.
    amplitude_rad
        The amplitude asked for [rad], positive.
    duration_s
        How long to fly [s].
    nz_limits_g
        Lowest and highest load factor n_z allowed [g]; they must hold the trim's 1 g.
    alpha_limits_rad
        Lowest and highest alpha [rad]; default the aircraft's aerodynamic range.
    margin
        The fraction of the allowance an excursion may use when the amplitude is cut, 0.5
        to 1.

    Returns
    -------
    LimitedAmplitude

    Raises
    ------
    InputError
        For limits that do not hold the trim, or a bad amplitude or margin.
    NoSolutionError
        If no amplitude tried keeps the limits.
    """
    from gffsim.simulate import simulate

    if not (math.isfinite(amplitude_rad) and amplitude_rad > 0):
        raise InputError(f"amplitude {amplitude_rad:g} rad must be positive")
    if not 0.5 <= margin <= 1.0:
        raise InputError(f"margin {margin:g} must be from 0.5 to 1")
    alpha_low, alpha_high = (
        (aircraft.alpha_min_rad, aircraft.alpha_max_rad)
        if alpha_limits_rad is None
        else alpha_limits_rad
    )
    nz_low, nz_high = nz_limits_g
    if not nz_low < 1.0 < nz_high:
        raise InputError(f"n_z limits {nz_low:g} to {nz_high:g} g must hold level flight's 1 g")
    if not alpha_low < start.alpha_rad < alpha_high:
        raise InputError(
            f"the trim alpha {math.degrees(start.alpha_rad):.3g} deg is outside the alpha limits "
            f"{math.degrees(alpha_low):.3g} to {math.degrees(alpha_high):.3g} deg"
        )
    grid = np.linspace(0.0, duration_s, 4001)
    peak = float(np.max(np.abs(shape(grid))))
    if peak == 0:
        raise InputError("the input is zero throughout")
    # elevator travel, before flying: trim + increment within the aircraft's limits
    room = min(
        aircraft.elevator_max_rad - start.elevator_rad,
        start.elevator_rad - aircraft.elevator_min_rad,
    )
    cap, capped_by = amplitude_rad, "none"
    if cap > margin * room:
        cap, capped_by = margin * room, "elevator travel"
    amplitude, limiting = cap, capped_by
    kept: LimitedAmplitude | None = None
    too_big: float | None = None
    for _ in range(MAX_LIMIT_FLIGHTS):
        run = simulate(aircraft, start, duration_s, elevator=_scaled(shape, amplitude / peak))
        if run.stopped_early:  # beyond the model (alpha out of range, ground): far too big
            too_big, limiting = amplitude, f"flight ({run.stop_reason})"
            amplitude = amplitude / 3 if kept is None else math.sqrt(kept.amplitude_rad * too_big)
            continue
        alpha = run.states[:, 1]
        nz = run.extra["nz_g"]
        # the share of each allowance used, the excursion from trim over the room to the limit
        used = {
            "alpha": max(
                (alpha.max() - start.alpha_rad) / (alpha_high - start.alpha_rad),
                (start.alpha_rad - alpha.min()) / (start.alpha_rad - alpha_low),
            ),
            "n_z": max((nz.max() - 1.0) / (nz_high - 1.0), (1.0 - nz.min()) / (1.0 - nz_low)),
        }
        worst = max(used, key=lambda name: used[name])
        guess = amplitude * margin / max(used[worst], 1e-12)  # excursions nearly linear
        if used[worst] <= 1.0:
            kept = LimitedAmplitude(
                amplitude_rad=amplitude,
                requested_rad=amplitude_rad,
                scale=amplitude / amplitude_rad,
                alpha_range_rad=(float(alpha.min()), float(alpha.max())),
                nz_range_g=(float(nz.min()), float(nz.max())),
                limiting=capped_by
                if amplitude >= cap
                else (worst if used[worst] >= margin else limiting),
            )
            if amplitude >= cap or used[worst] >= margin:
                break
            if too_big is not None:  # between the largest that held and the smallest that did not
                guess = min(guess, math.sqrt(amplitude * too_big))
            amplitude = min(guess, cap)
        else:
            too_big, limiting = amplitude, worst
            if kept is not None:
                guess = max(guess, math.sqrt(kept.amplitude_rad * too_big))
            amplitude = guess
            if amplitude < 1e-6 * amplitude_rad:
                break
    if kept is None:
        raise NoSolutionError(
            f"no amplitude of the design keeps {limiting} within its limits (tried down to "
            f"{math.degrees(amplitude):.3g} deg)"
        )
    return kept


def _scaled(shape: Sampled | PiecewiseConstant, factor: float) -> Sampled | PiecewiseConstant:
    if isinstance(shape, Sampled):
        return Sampled(shape.time_s, shape.values * factor, shape.interpolation, shape.source)
    return PiecewiseConstant(
        shape.breakpoints_s, tuple(v * factor for v in shape.levels), shape.parts
    )


def fisher_covariance(
    sensitivities: ArrayLike, noise_std: ArrayLike, weights: ArrayLike | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The Fisher information M = sum_i S(i)^T R^-1 S(i) and its inverse, the Cramer-Rao bound.

    Parameters
    ----------
    sensitivities
        S = dy/dtheta, shape ``(N, n_outputs, p)`` [output unit per theta unit].
    noise_std
        Each output's noise standard deviation, shape ``(n_outputs,)`` [output unit], positive
        (R = diag(noise_std^2)).
    weights
        Each output's number of independent samples per grid sample (its sensor rate over the
        grid's), shape ``(n_outputs,)``; default 1.

    Returns
    -------
    tuple of numpy.ndarray
        M, shape ``(p, p)`` [1 / theta unit^2], and Cov = M^-1 [theta unit^2].

    Raises
    ------
    InputError
        For mismatched shapes or a noise that is not positive.
    NoSolutionError
        If M is singular: the design cannot identify some parameter (named by index).
    """
    s = np.asarray(sensitivities, dtype=float)
    sigma = np.asarray(noise_std, dtype=float).reshape(-1)
    if s.ndim != 3 or s.shape[1] != sigma.size:
        raise InputError(
            f"sensitivities of shape {s.shape} and {sigma.size} noise values do not match"
        )
    if not np.all(np.isfinite(sigma) & (sigma > 0)):
        raise InputError("every output's noise standard deviation must be positive")
    w = np.ones(sigma.size) if weights is None else np.asarray(weights, dtype=float).reshape(-1)
    if w.shape != sigma.shape or not np.all(np.isfinite(w) & (w > 0)):
        raise InputError("weights must be one positive number per output")
    scaled = s * (np.sqrt(w) / sigma)[None, :, None]  # R^-1/2 S, rate-weighted
    flat = scaled.reshape(-1, s.shape[2])
    information = flat.T @ flat
    diagonal = np.diag(information)
    if not np.all(diagonal > 0):
        raise NoSolutionError(
            f"the design's outputs do not change with parameter {int(np.argmin(diagonal))} "
            "(numbered from 0): it is not identifiable from this input"
        )
    # the information scaled to a unit diagonal: its conditioning does not depend on units
    scale = 1.0 / np.sqrt(diagonal)
    eigenvalues = np.linalg.eigvalsh(information * np.outer(scale, scale))
    if eigenvalues[0] <= 1e-10:
        raise NoSolutionError(
            "the design's Fisher information is singular: some parameter combination does "
            "not change the outputs (not identifiable from this input)"
        )
    return information, np.linalg.inv(information)


@dataclass(frozen=True)
class DesignPrediction:
    """Predicted (Cramer-Rao) standard errors of a design.

    Attributes
    ----------
    parameter_names
        The parameters (model-file names).
    values
        Their values in the aircraft [SI, rad].
    std_error
        Predicted standard errors sqrt(diag(M^-1)) [parameter units].
    correlation
        Their correlation matrix [-].
    outputs
        The outputs measured.
    noise_std
        Each output's noise standard deviation [output unit].
    rates_hz
        Each output's sample rate [Hz].
    """

    parameter_names: tuple[str, ...]
    values: NDArray[np.float64]
    std_error: NDArray[np.float64]
    correlation: NDArray[np.float64]
    outputs: tuple[str, ...]
    noise_std: NDArray[np.float64]
    rates_hz: NDArray[np.float64]

    def summary(self) -> dict[str, dict[str, float]]:
        """Name -> value, predicted standard error and its ratio to |value| (plain data)."""
        return {
            name: {
                "value": float(v),
                "std_error": float(e),
                "relative": float(e / abs(v)) if v != 0 else math.inf,
            }
            for name, v, e in zip(self.parameter_names, self.values, self.std_error, strict=True)
        }


def _sensor_figures(
    aircraft: Aircraft, outputs: Sequence[str]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    from gffsim.sensors import DEFAULT_SENSORS

    sensors = {s.signal: s for s in (aircraft.sensors or DEFAULT_SENSORS)}
    missing = [o for o in outputs if o not in sensors]
    if missing:
        raise InputError(
            f"output '{shown(missing[0])}' has no sensor; the sensors measure {', '.join(sensors)}"
        )
    return (
        np.array([sensors[o].noise_std for o in outputs]),
        np.array([sensors[o].rate_hz for o in outputs]),
    )


def predicted_standard_errors(
    aircraft: Aircraft,
    start: TrimResult,
    elevator: Sampled | PiecewiseConstant,
    duration_s: float,
    *,
    parameters: Sequence[str] | None = None,
    outputs: Sequence[str] = DEFAULT_OUTPUTS,
    noise_std: ArrayLike | None = None,
    rates_hz: ArrayLike | None = None,
    step_s: float = 0.01,
) -> DesignPrediction:
    """The Cramer-Rao standard errors a flight of this input would give (see the module doc).

    Parameters
    ----------
    aircraft
        The aircraft (its parameter values are the point of the prediction).
    start
        The trim the flight starts from.
    elevator
        The elevator increment over trim [rad].
    duration_s
        The record length [s].
    parameters
        Model-file names of the parameters estimated (default: those of
        :data:`DEFAULT_PARAMETERS` that no table of the aircraft replaces).
    outputs
        The measured outputs (names of :data:`gffsim.batch.OUTPUT_NAMES` with a sensor).
    noise_std
        Each output's noise standard deviation [output unit]; default the model file's
        sensors, or gffsim's default suite when the file has none.
    rates_hz
        Each output's sample rate [Hz]; default the same sensors'.
    step_s
        The integration step and sample grid of the sensitivities [s].

    Returns
    -------
    DesignPrediction

    Raises
    ------
    InputError
        For an unknown parameter or output, or bad noise figures.
    NoSolutionError
        If the flight stops early or the design cannot identify the parameters.
    """
    from gffsim.parameters import ParameterSet, acting
    from gffsim.sensitivity import output_sensitivities

    if parameters is None:
        parameters = acting(DEFAULT_PARAMETERS, aircraft)

    outputs = tuple(outputs)
    default_noise, default_rates = _sensor_figures(aircraft, outputs)
    sigma = default_noise if noise_std is None else np.asarray(noise_std, dtype=float)
    rates = default_rates if rates_hz is None else np.asarray(rates_hz, dtype=float)
    if rates.shape != (len(outputs),) or not np.all(np.isfinite(rates) & (rates > 0)):
        raise InputError("rates_hz must be one positive rate per output")
    parameter_set = ParameterSet(parameters)
    theta = parameter_set.vector(aircraft)
    sens = output_sensitivities(
        parameter_set,
        aircraft,
        theta,
        start,
        duration_s,
        elevator=elevator,
        outputs=outputs,
        step_s=step_s,
    )
    # an output sampled at r Hz gives r dt independent samples per grid point (at most 1)
    weights = np.minimum(rates * step_s, 1.0)
    _, covariance = fisher_covariance(sens.dy_dtheta[1:], sigma, weights)
    std = np.sqrt(np.diag(covariance))
    return DesignPrediction(
        parameter_names=tuple(parameter_set.names),
        values=theta,
        std_error=std,
        correlation=covariance / np.outer(std, std),
        outputs=outputs,
        noise_std=sigma,
        rates_hz=rates,
    )
