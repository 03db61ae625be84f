"""The trim envelope: trims and modes over airspeed, and where and why trim stops existing.

At each altitude the speeds that trim inside every limit (alpha range, idle to maximum thrust,
elevator range) form an interval. Its ends are found by bisection on feasibility to 1e-9
relative, starting from a coarse logarithmic scan, and each end records the limit that binds
there. A sweep between the ends records alpha, elevator, thrust and the short-period and
phugoid frequency and damping at each speed.

With a lift table that stalls (:func:`gffsim.aero.max_lift`), trim stays on the front side of
the lift curve, so the low-speed end is set by C_L,max at its alpha (reason
``"lift_above_max"``) unless another limit binds first. Each altitude then also carries the
1-g stall speed V_s = sqrt(2 W / (rho S C_L,max)) of the lift alone; the trimmed low end lies a
little below it, since the thrust's component normal to the path carries part of the weight.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from gffsim.aero import max_lift
from gffsim.aircraft.model import Aircraft
from gffsim.analysis.linearize import linearize
from gffsim.analysis.modes import modal_analysis, mode_from_roots
from gffsim.atmosphere import GRAVITY_MPS2, isa
from gffsim.errors import GffsimError, InputError, NoSolutionError, TrimError
from gffsim.markdown import markdown_table
from gffsim.trim import TrimResult, trim

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "LIMIT_WORDS",
    "AltitudeEnvelope",
    "EnvelopeEnd",
    "TrimEnvelope",
    "guarded_trim",
    "limit_words",
    "trim_envelope",
]

SCAN_SPEEDS_MPS = np.geomspace(1.0, 400.0, 160)
MAX_POINTS = 2001  # speeds per altitude: a trim and an eigen-analysis each, about 5 ms apiece
CSV_COLUMNS = (
    "altitude_m",
    "airspeed_mps",
    "trimmed",
    "alpha_rad",
    "elevator_rad",
    "thrust_N",
    "short_period_wn_radps",
    "short_period_zeta",
    "phugoid_wn_radps",
    "phugoid_zeta",
    "short_period_time_to_double_s",
    "note",
)
# The limit that ends the trimmable speed range, in words, for each TrimError reason tag: the
# one vocabulary of the envelope's tables, CSV notes and summaries.
LIMIT_WORDS: dict[str, str] = {
    "alpha_above_range": "alpha at max",
    "alpha_below_range": "alpha at min",
    "thrust_above_max": "thrust at max",
    "thrust_below_idle": "thrust at idle",
    "elevator_above_max": "elevator at max",
    "elevator_below_min": "elevator at min",
    "mach_above_model": "Mach 1",
    "lift_above_max": "lift at max (stall)",
    "not_converged": "trim did not converge",
}
SPEED_DIGITS = 12  # significant digits of a boundary speed: the ends are 1e-9 relative apart


def limit_words(reason: str) -> str:
    """The limit a :class:`~gffsim.errors.TrimError` reason tag names, in words.

    Parameters
    ----------
    reason
        A reason tag such as ``"alpha_above_range"``.

    Returns
    -------
    str
        E.g. ``"alpha at max"``; an unknown tag is returned as it is.
    """
    return LIMIT_WORDS.get(reason, reason)


@dataclass(frozen=True)
class EnvelopeEnd:
    """One end of the trimmable speed range.

    Attributes
    ----------
    airspeed_mps
        Last speed that trims [m/s].
    failing_airspeed_mps
        The nearest speed beyond it that was tried and does not trim [m/s] (1e-9 relative away).
    reason
        The limit that binds just beyond it (a :class:`~gffsim.errors.TrimError` reason tag).
    message
        The trim error just beyond the end, in words.
    """

    airspeed_mps: float
    failing_airspeed_mps: float
    reason: str
    message: str


@dataclass(frozen=True)
class AltitudeEnvelope:
    """Trims and modes over the trimmable speed range at one altitude.

    Attributes
    ----------
    altitude_m
        Altitude [m].
    trims
        The trims, in increasing airspeed; empty if none exists.
    short_period_roots, phugoid_roots
        Roots of each mode at each speed, shape (n, 2) [1/s].
    short_period_wn_radps, short_period_zeta, phugoid_wn_radps, phugoid_zeta
        Frequency [rad/s] and damping [-] of each mode at each speed.
    low_end, high_end
        The ends of the range and why trim fails beyond them (None when nothing trims).
    failure
        Why nothing trims at this altitude, or "" when something does.
    stall_speed_mps
        The 1-g stall speed V_s = sqrt(2 W / (rho S C_L,max)) [m/s] where the lift table has a
        maximum (:attr:`TrimEnvelope.max_lift`); None otherwise.
    """

    altitude_m: float
    trims: tuple[TrimResult, ...]
    short_period_roots: NDArray[np.complex128]
    phugoid_roots: NDArray[np.complex128]
    short_period_wn_radps: NDArray[np.float64]
    short_period_zeta: NDArray[np.float64]
    phugoid_wn_radps: NDArray[np.float64]
    phugoid_zeta: NDArray[np.float64]
    low_end: EnvelopeEnd | None
    high_end: EnvelopeEnd | None
    failure: str = ""
    stall_speed_mps: float | None = None

    def summary(self) -> str:
        """One line: the trimmable speed range and what binds at each end, or why none trims;
        with a stalling lift table, the 1-g stall speed too."""
        stall = (
            ""
            if self.stall_speed_mps is None
            else f"; 1-g stall speed V_s = {self.stall_speed_mps:.4g} m/s"
        )
        if not self.trims or self.low_end is None or self.high_end is None:
            return f"{self.altitude_m:g} m: no trim ({self.failure}){stall}"
        return (
            f"{self.altitude_m:g} m: {self.low_end.airspeed_mps:.4g} to "
            f"{self.high_end.airspeed_mps:.4g} m/s ({limit_words(self.low_end.reason)} below, "
            f"{limit_words(self.high_end.reason)} above), {len(self.trims)} trims{stall}"
        )

    def __repr__(self) -> str:
        """:meth:`summary`, not the trims and root arrays."""
        return f"AltitudeEnvelope({self.summary()})"

    def column(self, name: str) -> NDArray[np.float64]:
        """A trim quantity over speed: ``airspeed_mps``, ``alpha_rad``, ``elevator_rad``, ...

        Parameters
        ----------
        name
            An attribute of :class:`~gffsim.trim.TrimResult`.
        """
        return np.array([getattr(t, name) for t in self.trims], dtype=float)


@dataclass(frozen=True)
class TrimEnvelope:
    """Envelopes at one or more altitudes.

    Attributes
    ----------
    aircraft
        The aircraft.
    gamma_rad
        Flight-path angle of every trim [rad].
    altitudes
        One :class:`AltitudeEnvelope` per altitude, in the order asked.
    """

    aircraft: Aircraft
    gamma_rad: float
    altitudes: tuple[AltitudeEnvelope, ...]

    @property
    def max_lift(self) -> tuple[float, float] | None:
        """(C_L,max [-], its alpha [rad]) of the aircraft's lift table where it stalls, the
        low-speed end of the front side of the lift curve; None for linear lift."""
        return max_lift(self.aircraft)

    def stall_text(self) -> str:
        """C_L,max and its alpha in words, or "" without a stall in the lift table."""
        stall = self.max_lift
        if stall is None:
            return ""
        return (
            f"lift table: C_L,max = {stall[0]:.4g} at alpha = {math.degrees(stall[1]):.2f} deg "
            "(trims on the front side of the lift curve)"
        )

    def __repr__(self) -> str:
        """One line per altitude (:meth:`AltitudeEnvelope.summary`), not the trims."""
        head = (
            f"TrimEnvelope of {self.aircraft.name}, flight-path angle "
            f"{math.degrees(self.gamma_rad):g} deg:"
        )
        if self.max_lift is not None:
            head += f"\n  {self.stall_text()}"
        return "\n".join([head, *(f"  {env.summary()}" for env in self.altitudes)])

    def _repr_markdown_(self) -> str:
        """The speed range, its limits and the mode ranges per altitude, as Markdown (Jupyter)."""
        headers = (
            "altitude [m]",
            "low end [m/s]",
            "limit below",
            "high end [m/s]",
            "limit above",
            "short-period wn [rad/s]",
            "phugoid zeta",
        )
        rows = []
        for env in self.altitudes:
            if not env.trims or env.low_end is None or env.high_end is None:
                rows.append((f"{env.altitude_m:g}", "-", env.failure, "-", "", "", ""))
                continue
            rows.append(
                (
                    f"{env.altitude_m:g}",
                    f"{env.low_end.airspeed_mps:.4g}",
                    limit_words(env.low_end.reason),
                    f"{env.high_end.airspeed_mps:.4g}",
                    limit_words(env.high_end.reason),
                    _span(env.short_period_wn_radps),
                    _span(env.phugoid_zeta),
                )
            )
        stall = self.stall_text()
        title = f"Trim envelope of {self.aircraft.name}" + (f" ({stall})" if stall else "")
        return markdown_table(headers, rows, title=title)

    def rows(self) -> list[dict[str, object]]:
        """One row per trim, plus one failed row just beyond each end saying why."""
        rows: list[dict[str, object]] = []
        for env in self.altitudes:
            if not env.trims:
                rows.append({"altitude_m": env.altitude_m, "trimmed": False, "note": env.failure})
                continue
            assert env.low_end is not None and env.high_end is not None
            rows.append(_failed_row(env, env.low_end, below=True))
            doubling = [  # the modes' own time to double (inf where no root grows)
                mode_from_roots("short period", tuple(roots)).time_to_double_s
                for roots in env.short_period_roots
            ]
            for i, t in enumerate(env.trims):
                note = ""
                if i == 0:
                    note = f"low end (lowest trimmable speed): {limit_words(env.low_end.reason)}"
                    if env.stall_speed_mps is not None:
                        note += (
                            f"; {self.stall_text()}; 1-g stall speed V_s = "
                            f"{env.stall_speed_mps:.{SPEED_DIGITS}g} m/s"
                        )
                elif i == len(env.trims) - 1:
                    note = f"high end (highest trimmable speed): {limit_words(env.high_end.reason)}"
                rows.append(
                    {
                        "altitude_m": env.altitude_m,
                        "airspeed_mps": t.airspeed_mps,
                        "trimmed": True,
                        "alpha_rad": t.alpha_rad,
                        "elevator_rad": t.elevator_rad,
                        "thrust_N": t.thrust_N,
                        "short_period_wn_radps": env.short_period_wn_radps[i],
                        "short_period_zeta": env.short_period_zeta[i],
                        "phugoid_wn_radps": env.phugoid_wn_radps[i],
                        "phugoid_zeta": env.phugoid_zeta[i],
                        "short_period_time_to_double_s": doubling[i],
                        "note": note,
                    }
                )
            rows.append(_failed_row(env, env.high_end, below=False))
        return rows

    def to_csv(self, path: str | Path) -> Path:
        """Write :meth:`rows` as CSV, atomically.

        A field is empty where no value exists: no trim, an undefined frequency or damping (a
        divergent short period of two real roots has neither), or a mode that does not diverge
        (``short_period_time_to_double_s``). No field is ever NaN or inf.

        Parameters
        ----------
        path
            Destination file.

        Returns
        -------
        pathlib.Path
        """
        import csv

        from gffsim.fileio import atomic_text_writer

        with atomic_text_writer(path) as stream:
            writer = csv.DictWriter(stream, fieldnames=CSV_COLUMNS, lineterminator="\n")
            writer.writeheader()
            for row in self.rows():
                writer.writerow({k: _csv_value(v) for k, v in row.items()})
        return Path(path)

    def plot(self, path: str | Path | None = None) -> Figure:
        """Trim curves against airspeed and the root loci of both modes over speed.

        Parameters
        ----------
        path
            If given, save the figure there too.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from gffsim.plotting import plot_envelope

        return plot_envelope(self, path=path)


def _csv_value(value: object) -> object:
    if isinstance(value, float | np.floating):
        return repr(float(value)) if math.isfinite(value) else ""  # undefined: empty, never nan
    return value


def _span(values: NDArray[np.float64]) -> str:
    """``"min to max"`` of the defined values, or "-" when none is defined."""
    defined = values[np.isfinite(values)]
    if defined.size == 0:
        return "-"
    return f"{defined.min():.3g} to {defined.max():.3g}"


def _failed_row(env: AltitudeEnvelope, end: EnvelopeEnd, *, below: bool) -> dict[str, object]:
    # the failing speed is 1e-9 relative beyond the last trimmable one: print both with enough
    # digits to tell them apart, and say which boundary the row is
    side = "just below the lowest" if below else "just above the highest"
    where = (
        f"no trim at {end.failing_airspeed_mps:.{SPEED_DIGITS}g} m/s, {side} trimmable speed "
        f"{end.airspeed_mps:.{SPEED_DIGITS}g} m/s"
    )
    prefix = f"no trim at {end.failing_airspeed_mps:g} m/s"  # as the trim error words it
    if end.message.startswith(prefix):
        note = where + end.message.removeprefix(prefix)
    else:
        note = f"{where} ({limit_words(end.reason)}): {end.message}"
    return {
        "altitude_m": env.altitude_m,
        "airspeed_mps": end.failing_airspeed_mps,
        "trimmed": False,
        "note": note,
    }


def guarded_trim(
    aircraft: Aircraft, airspeed_mps: float, altitude_m: float, gamma_rad: float = 0.0
) -> TrimResult:
    """:func:`~gffsim.trim.trim`, with a numeric breakdown turned into one clear error.

    Aircraft values far outside the model file's plausible ranges (a mass of 1e308 kg, a span
    of 1e-300 m) make the equations of motion overflow or divide by zero, and the root finder
    then meets NaN. Model files refuse such values; an aircraft built in Python may not.

    Parameters
    ----------
    aircraft
        The aircraft.
    airspeed_mps
        True airspeed [m/s].
    altitude_m
        Altitude [m], ISA range.
    gamma_rad
        Flight-path angle [rad].

    Returns
    -------
    TrimResult

    Raises
    ------
    TrimError
        When no trim exists within the limits (as :func:`~gffsim.trim.trim`).
    NoSolutionError
        When the equations give no finite numbers, naming the aircraft and the condition.
    """
    try:
        with np.errstate(all="ignore"):
            return trim(aircraft, airspeed_mps, altitude_m, gamma_rad)
    except GffsimError:
        raise
    except (ArithmeticError, ValueError, np.linalg.LinAlgError) as error:
        raise NoSolutionError(
            f"{aircraft.name}: no finite trim at {airspeed_mps:g} m/s, {altitude_m:g} m: the "
            f"equations of motion broke down ({type(error).__name__}); check that the aircraft "
            "values are within the plausible ranges of a model file (gffsim aircraft show NAME "
            "lists them)"
        ) from None


def _attempt(
    aircraft: Aircraft, airspeed: float, altitude: float, gamma: float
) -> TrimError | TrimResult:
    try:
        return guarded_trim(aircraft, airspeed, altitude, gamma)
    except TrimError as error:
        return error


def _boundary(
    aircraft: Aircraft, inside: float, outside: float, altitude: float, gamma: float
) -> EnvelopeEnd:
    """Bisect between a trimmable and an untrimmable speed down to 1e-9 relative."""
    while abs(outside - inside) > 1e-9 * inside:
        middle = 0.5 * (inside + outside)
        if isinstance(_attempt(aircraft, middle, altitude, gamma), TrimResult):
            inside = middle
        else:
            outside = middle
    failure = _attempt(aircraft, outside, altitude, gamma)
    assert isinstance(failure, TrimError)
    return EnvelopeEnd(
        airspeed_mps=inside,
        failing_airspeed_mps=outside,
        reason=failure.reason,
        message=str(failure),
    )


def _one_altitude(
    aircraft: Aircraft, altitude: float, gamma: float, n_points: int
) -> AltitudeEnvelope:
    attempts = [_attempt(aircraft, float(v), altitude, gamma) for v in SCAN_SPEEDS_MPS]
    feasible = [isinstance(a, TrimResult) for a in attempts]
    empty = np.zeros((0, 2), dtype=complex)
    stall_speed = _stall_speed(aircraft, altitude)
    if not any(feasible):
        reasons = {a.reason for a in attempts if isinstance(a, TrimError)}
        none = np.zeros(0)
        return AltitudeEnvelope(
            altitude_m=altitude,
            trims=(),
            short_period_roots=empty,
            phugoid_roots=empty,
            short_period_wn_radps=none,
            short_period_zeta=none,
            phugoid_wn_radps=none,
            phugoid_zeta=none,
            low_end=None,
            high_end=None,
            failure=f"no trim at any speed from {SCAN_SPEEDS_MPS[0]:g} to "
            f"{SCAN_SPEEDS_MPS[-1]:g} m/s (limits met: "
            f"{', '.join(sorted(limit_words(r) for r in reasons))})",
            stall_speed_mps=stall_speed,
        )
    first = feasible.index(True)
    last = len(feasible) - 1 - feasible[::-1].index(True)
    if first == 0 or last == len(feasible) - 1:
        raise InputError(
            f"the trimmable speeds at {altitude:g} m reach the scan limit "
            f"({SCAN_SPEEDS_MPS[0]:g} to {SCAN_SPEEDS_MPS[-1]:g} m/s); check the aircraft limits"
        )
    low = _boundary(
        aircraft, float(SCAN_SPEEDS_MPS[first]), float(SCAN_SPEEDS_MPS[first - 1]), altitude, gamma
    )
    high = _boundary(
        aircraft, float(SCAN_SPEEDS_MPS[last]), float(SCAN_SPEEDS_MPS[last + 1]), altitude, gamma
    )
    speeds = np.linspace(low.airspeed_mps, high.airspeed_mps, n_points)
    trims = tuple(guarded_trim(aircraft, float(v), altitude, gamma) for v in speeds)
    analyses = [modal_analysis(linearize(aircraft, t)) for t in trims]
    return AltitudeEnvelope(
        altitude_m=altitude,
        trims=trims,
        short_period_roots=np.array([a.short_period.roots for a in analyses]),
        phugoid_roots=np.array([a.phugoid.roots for a in analyses]),
        short_period_wn_radps=np.array([a.short_period.wn_radps for a in analyses]),
        short_period_zeta=np.array([a.short_period.zeta for a in analyses]),
        phugoid_wn_radps=np.array([a.phugoid.wn_radps for a in analyses]),
        phugoid_zeta=np.array([a.phugoid.zeta for a in analyses]),
        low_end=low,
        high_end=high,
        stall_speed_mps=stall_speed,
    )


def _stall_speed(aircraft: Aircraft, altitude_m: float) -> float | None:
    """V_s = sqrt(2 W / (rho S C_L,max)) [m/s], the 1-g stall speed of the lift alone (L = W at
    C_L,max, eq 15); None without a stall in the lift table."""
    stall = max_lift(aircraft)
    if stall is None or not stall[0] > 0:
        return None
    density = float(isa(altitude_m).density_kgpm3)
    weight = aircraft.mass_kg * GRAVITY_MPS2
    return math.sqrt(2.0 * weight / (density * aircraft.wing_area_m2 * stall[0]))


def trim_envelope(
    aircraft: Aircraft,
    altitudes_m: Sequence[float],
    *,
    gamma_rad: float = 0.0,
    n_points: int = 41,
) -> TrimEnvelope:
    """Sweep airspeed across the trimmable range at each altitude.

    Parameters
    ----------
    aircraft
        The aircraft.
    altitudes_m
        One or more altitudes [m], each within the ISA range.
    gamma_rad
        Flight-path angle of every trim [rad].
    n_points
        Speeds per altitude, from the low end to the high end inclusive.

    Returns
    -------
    TrimEnvelope

    Raises
    ------
    InputError
        For no altitude, an altitude outside the ISA range, fewer than 2 or more than 2,001
        points, a non-finite flight-path angle, or trimmable speeds that reach the scan limits.
    NoSolutionError
        When the equations of motion give no finite numbers for this aircraft.
    """
    if not altitudes_m:
        raise InputError("trim_envelope needs at least one altitude")
    if not 2 <= n_points <= MAX_POINTS:
        raise InputError(f"n_points = {n_points} must be 2 to {MAX_POINTS}")
    if not math.isfinite(gamma_rad):
        raise InputError("gamma_rad must be finite")
    for h in altitudes_m:
        isa(h)  # an altitude outside the ISA range is an input error, raised here
    envelopes = tuple(_one_altitude(aircraft, float(h), gamma_rad, n_points) for h in altitudes_m)
    return TrimEnvelope(aircraft=aircraft, gamma_rad=gamma_rad, altitudes=envelopes)
