"""Steady straight flight: solve for alpha, elevator and thrust at a given speed, height and path.

Trim sets q = 0 and theta = alpha + gamma, and solves the three remaining balances of
COB-2021-1010 eqs 9, 10 and 12 (Vdot = alphadot = qdot = 0). The solution is found in two steps:

1. A bracketed scalar root in alpha. Eliminating thrust between the drag balance (eq 9) and the
   lift balance (eq 10) leaves
   ``g(alpha) = (qS C_D + m g sin(gamma)) tan(alpha) + qS C_L - m g cos(gamma) = 0``,
   which :func:`scipy.optimize.brentq` solves inside the model's alpha range. Thrust then follows
   from eq 9 and the elevator from eq 12, whose static C_m is the aircraft's: C_m0 + C_m_alpha
   alpha or its C_m(alpha) table (then a closed form), or its C_m(alpha, delta_e) table (then
   exact in the elevator segment that brackets the moment needed, the table being linear in
   delta_e between its columns). With a lift table that stalls (:func:`gffsim.aero.max_lift`)
   alpha is searched only up to C_L,max: the trim is on the front side of the lift curve.
2. A Newton polish of the full three-equation residual (:func:`scipy.optimize.root`), so that the
   residuals of the equations of motion themselves are below 1e-10.

A trim that cannot exist raises :class:`~gffsim.errors.TrimError` naming the limit and the value.

:func:`trim_batch` trims N aircraft (or N conditions) at once with the same two steps in array
form: a bisection of ``g(alpha)`` for all N together, thrust and elevator in closed form, then a
Newton polish of every 3x3 residual (finite-difference Jacobians, solved as a stack). It raises
nothing for an aircraft that cannot trim: each gets the reason and message its
:class:`~gffsim.errors.TrimError` from :func:`trim` would carry.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.aero import aero_coefficients, max_lift
from gffsim.aircraft.model import Aircraft, stack_aircraft
from gffsim.atmosphere import GRAVITY_MPS2, MAX_ALTITUDE_M, MIN_ALTITUDE_M, isa
from gffsim.dynamics.longitudinal import Input, State, longitudinal_derivatives
from gffsim.errors import InputError, NoSolutionError, TrimError
from gffsim.markdown import markdown_table

__all__ = ["MAX_TRIM_BATCH", "TRIM_TOLERANCE", "BatchTrim", "TrimResult", "trim", "trim_batch"]

MAX_MACH = 1.0  # the derivative model has no compressibility: no trim at or above Mach 1
TRIM_TOLERANCE = 1e-10  # largest accepted |Vdot| [m/s^2], |alphadot| [rad/s], |qdot| [rad/s^2]
_ALPHA_SEARCH_RAD = (-np.pi / 3, np.pi / 3)  # where an out-of-range trim alpha is still located
_BALANCED = (State.AIRSPEED, State.ALPHA, State.PITCH_RATE)
_Values = NDArray[np.float64] | float  # one aircraft's float or a batch's array
MAX_TRIM_BATCH = 100_000
"""Most trims in one :func:`trim_batch` call [-], the batch bound of gffsim.parameters.MAX_BATCH
(about 2 ms of arithmetic per thousand trims here; the memory is a few kB per trim)."""


@dataclass(frozen=True)
class TrimResult:
    """A trimmed flight condition.

    Attributes
    ----------
    aircraft
        The aircraft that was trimmed.
    airspeed_mps
        True airspeed V [m/s].
    altitude_m
        Geometric altitude h [m].
    gamma_rad
        Flight-path angle gamma [rad], positive climbing.
    alpha_rad
        Angle of attack [rad].
    theta_rad
        Pitch attitude theta = alpha + gamma [rad].
    elevator_rad
        Elevator deflection [rad], positive trailing-edge down.
    thrust_N
        Thrust [N].
    residuals
        The trimmed (Vdot [m/s^2], alphadot [rad/s], qdot [rad/s^2]); each below
        :data:`TRIM_TOLERANCE` in magnitude.
    """

    aircraft: Aircraft
    airspeed_mps: float
    altitude_m: float
    gamma_rad: float
    alpha_rad: float
    theta_rad: float
    elevator_rad: float
    thrust_N: float
    residuals: NDArray[np.float64]

    @property
    def state(self) -> NDArray[np.float64]:
        """The trim state, shape ``(6,)`` in the :class:`~gffsim.dynamics.State` layout."""
        x = np.zeros(len(State))
        x[State.AIRSPEED] = self.airspeed_mps
        x[State.ALPHA] = self.alpha_rad
        x[State.THETA] = self.theta_rad
        x[State.ALTITUDE] = self.altitude_m
        return x

    @property
    def inputs(self) -> NDArray[np.float64]:
        """The trim inputs, shape ``(2,)`` in the :class:`~gffsim.dynamics.Input` layout."""
        u = np.zeros(len(Input))
        u[Input.ELEVATOR] = self.elevator_rad
        u[Input.THRUST] = self.thrust_N
        return u

    @property
    def throttle(self) -> float | None:
        """Throttle [-] whose steady thrust is the trim thrust, or None without an engine model.

        The throttle map is monotonic, so solving the balances for thrust and inverting the map
        is the same as solving them for the throttle.
        """
        engine = self.aircraft.engine
        return None if engine is None else self.aircraft.throttle_for_thrust(self.thrust_N)

    @property
    def largest_residual(self) -> float:
        """Largest magnitude among the trimmed residuals (mixed SI units, see ``residuals``)."""
        return float(np.max(np.abs(self.residuals)))

    def as_dict(self) -> dict[str, float]:
        """The trim in SI units and radians, keyed by unit-suffixed names.

        The keys are those of the trim table: ``airspeed_mps``, ``altitude_m``, ``gamma_rad``,
        ``alpha_rad``, ``theta_rad``, ``elevator_rad``, ``thrust_N``, ``throttle`` (fraction
        0 to 1, only when the aircraft has an engine model) and ``largest_residual`` (the
        largest of |Vdot| [m/s^2], |alphadot| [rad/s] and |qdot| [rad/s^2]).
        """
        values = {
            "airspeed_mps": self.airspeed_mps,
            "altitude_m": self.altitude_m,
            "gamma_rad": self.gamma_rad,
            "alpha_rad": self.alpha_rad,
            "theta_rad": self.theta_rad,
            "elevator_rad": self.elevator_rad,
            "thrust_N": self.thrust_N,
        }
        throttle = self.throttle
        if throttle is not None:
            values["throttle"] = throttle
        values["largest_residual"] = self.largest_residual
        return values

    def summary_rows(self) -> list[tuple[str, str, str]]:
        """The trim as display rows ``(quantity, value, unit)``, angles in degrees.

        The command line's trim table, :meth:`__repr__` and the Jupyter table all show these
        rows, so they always agree with each other and with :meth:`as_dict`.

        Returns
        -------
        list of tuple of str
            One row per quantity: its name, its formatted value and its unit.
        """
        throttle = self.throttle
        return [
            ("airspeed", f"{self.airspeed_mps:.3f}", "m/s"),
            ("altitude", f"{self.altitude_m:.1f}", "m"),
            ("flight-path angle", f"{np.degrees(self.gamma_rad):.3f}", "deg"),
            ("alpha", f"{np.degrees(self.alpha_rad):.4f}", "deg"),
            ("theta", f"{np.degrees(self.theta_rad):.4f}", "deg"),
            ("elevator (+ TE down)", f"{np.degrees(self.elevator_rad):+.4f}", "deg"),
            ("thrust", f"{self.thrust_N:.3f}", "N"),
            *([("throttle", f"{throttle:.4f}", "-")] if throttle is not None else []),
            ("largest residual", f"{self.largest_residual:.1e}", "SI"),
        ]

    def __repr__(self) -> str:
        """A one-screen summary: the aircraft's name and the rows of :meth:`summary_rows`."""
        rows = self.summary_rows()
        width = max(len(label) for label, _, _ in rows)
        lines = [f"TrimResult of {self.aircraft.name!r}:"]
        lines += [f"  {label:<{width}}  {value} {unit}" for label, value, unit in rows]
        return "\n".join(lines)

    def _repr_markdown_(self) -> str:
        """A Markdown table of :meth:`summary_rows`, which Jupyter shows instead of the repr."""
        return markdown_table(
            ("quantity", "value", "unit"),
            self.summary_rows(),
            title=f"Trim of {self.aircraft.name}",
            align="lrl",
        )


def _state(alpha: float, gamma: float, airspeed: float, altitude: float) -> NDArray[np.float64]:
    x = np.zeros(len(State))
    x[State.AIRSPEED] = airspeed
    x[State.ALPHA] = alpha
    x[State.THETA] = alpha + gamma
    x[State.ALTITUDE] = altitude
    return x


def _lift_balance(
    alpha: _Values, aircraft: Aircraft, airspeed: _Values, gamma: _Values, qs: _Values
) -> NDArray[np.float64]:
    """g(alpha) of the module docstring [N]: eq 9 solved for thrust, put into eq 10.

    ``(qS C_D + m g sin(gamma)) tan(alpha) + qS C_L - m g cos(gamma)``; zero at the trim alpha.
    Every argument broadcasts (one aircraft or a batch).
    """
    weight = aircraft.mass_kg * GRAVITY_MPS2
    c = aero_coefficients(alpha, 0.0, airspeed, 0.0, aircraft)
    return np.asarray(
        (qs * c.drag + weight * np.sin(gamma)) * np.tan(alpha)
        + qs * c.lift
        - weight * np.cos(gamma)
    )


def _thrust_and_elevator(
    alpha: _Values, aircraft: Aircraft, airspeed: _Values, gamma: _Values, qs: _Values
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Thrust [N] from eq 9 and elevator [rad] from eq 12 (q = 0, qdot = 0) at a trim alpha."""
    coeff = aero_coefficients(alpha, 0.0, airspeed, 0.0, aircraft)
    weight = aircraft.mass_kg * GRAVITY_MPS2
    thrust = (qs * coeff.drag + weight * np.sin(gamma)) / np.cos(alpha)  # eq 9
    thrust_moment = thrust * aircraft.thrust_offset_z_m / (qs * aircraft.mean_chord_m)  # eq 12
    tables = aircraft.aero_tables
    if tables is not None and tables.pitching_moment_elevator is not None:
        elevator = _tabulated_elevator(alpha, aircraft, airspeed, -thrust_moment)
    else:
        # eq 12 with qdot = 0 and q = 0: C_m(alpha, 0) + C_m_delta_e delta_e + F_T Z_E / (q S c)
        # = 0, the static C_m(alpha, 0) the aircraft's (C_m0 + C_m_alpha alpha, or its table)
        elevator = -(coeff.pitching_moment + thrust_moment) / aircraft.aero.cm_delta_e_per_rad
    return np.asarray(thrust), np.asarray(elevator)


def _tabulated_elevator(
    alpha: _Values, aircraft: Aircraft, airspeed: _Values, moment: _Values
) -> NDArray[np.float64]:
    """The elevator [rad] whose tabulated C_m(alpha, delta_e) is ``moment`` at ``alpha``.

    C_m(alpha, delta_e) is linear in delta_e between the table's elevator knots (and along the
    end segments beyond them), so in the segment that brackets ``moment`` the elevator is exact:
    delta_e = e_i + (C_m* - C_i) / (C_i+1 - C_i) (e_i+1 - e_i). Of several such segments the
    one nearest zero deflection is taken; with none (a flat table) the linear C_m_delta_e of
    the model file gives the start that the Newton polish of the trim then corrects.
    """
    tables = aircraft.aero_tables
    assert tables is not None and tables.elevator_rad is not None
    knots = np.asarray(tables.elevator_rad, dtype=float)
    alpha_array = np.asarray(alpha, dtype=float)
    columns = [
        np.broadcast_to(
            aero_coefficients(alpha_array, 0.0, airspeed, float(e), aircraft).pitching_moment,
            np.broadcast_shapes(alpha_array.shape, np.shape(moment)),
        )
        for e in knots
    ]
    target = np.asarray(moment, dtype=float)
    best = np.full(columns[0].shape, np.nan)
    last = knots.size - 2
    for i in range(last + 1):
        c0, c1 = columns[i], columns[i + 1]
        with np.errstate(all="ignore"):
            t = (target - c0) / (c1 - c0)
        inside = np.isfinite(t)
        if i > 0:  # the first segment extends below the lowest knot
            inside &= t >= 0.0
        if i < last:  # the last extends above the highest
            inside &= t <= 1.0
        candidate = knots[i] + t * (knots[i + 1] - knots[i])
        nearer = inside & ~(np.abs(best) <= np.abs(candidate))  # NaN best: any root is nearer
        best = np.where(nearer, candidate, best)
    if np.any(np.isnan(best)):
        cm_at_zero = aero_coefficients(alpha_array, 0.0, airspeed, 0.0, aircraft).pitching_moment
        guess = (target - cm_at_zero) / aircraft.aero.cm_delta_e_per_rad
        best = np.where(np.isnan(best), guess, best)
    return np.asarray(best)


# --- the words of every trim failure, shared by trim and trim_batch ----------------------------


def _mach_error(airspeed: float, mach: float) -> TrimError:
    return TrimError(
        f"no trim at {airspeed:g} m/s: Mach {mach:.3g} is beyond the model, whose "
        f"aerodynamics are incompressible (Mach < {MAX_MACH:g})",
        reason="mach_above_model",
        value=mach,
        limit=MAX_MACH,
    )


def _not_finite_message(name: str, airspeed: float, weight: float, qs: float) -> str:
    return (
        f"{name}: no finite trim at {airspeed:g} m/s: the lift and weight balance "
        f"is not finite at the alpha limits (weight {weight:.3g} N, q S {qs:.3g} N); check "
        "that the aircraft values are within the plausible ranges of a model file "
        "(gffsim aircraft show NAME lists them)"
    )


def _range_error(airspeed: float, needed: float, limit: float, *, too_slow: bool) -> TrimError:
    """The trim lies outside the alpha range: at ``needed`` [rad] (NaN if not located)."""
    needed_text = f"alpha = {np.degrees(needed):.2f} deg" if np.isfinite(needed) else "an alpha"
    if too_slow:
        return TrimError(
            f"no trim at {airspeed:g} m/s: it needs {needed_text}, above the model's "
            f"validity limit alpha_max = {np.degrees(limit):.2f} deg (too slow)",
            reason="alpha_above_range",
            value=float(needed),
            limit=limit,
        )
    return TrimError(
        f"no trim at {airspeed:g} m/s: it needs {needed_text}, below the model's "
        f"validity limit alpha_min = {np.degrees(limit):.2f} deg (too fast)",
        reason="alpha_below_range",
        value=float(needed),
        limit=limit,
    )


def _stall_error(airspeed: float, needed_lift: float, max_lift: tuple[float, float]) -> TrimError:
    """The trim needs more lift than the table's C_L,max (``max_lift``: C_L,max, its alpha)."""
    cl_max, alpha_stall = max_lift
    digits = 4  # enough to tell the two apart just below the stall speed
    while digits < 12 and f"{needed_lift:.{digits}g}" == f"{cl_max:.{digits}g}":
        digits += 1
    needed_text = f"C_L = {needed_lift:.{digits}g}" if np.isfinite(needed_lift) else "more lift"
    return TrimError(
        f"no trim at {airspeed:g} m/s: it needs {needed_text} at the stall, above the lift "
        f"table's maximum C_L,max = {cl_max:.{digits}g} at alpha = "
        f"{np.degrees(alpha_stall):.2f} deg (too slow)",
        reason="lift_above_max",
        value=float(needed_lift),
        limit=cl_max,
    )


def _front_side(
    aircraft: Aircraft, bracket: tuple[Any, Any]
) -> tuple[tuple[Any, Any], tuple[float, float] | None]:
    """The alpha bracket cut at the lift table's C_L,max: trim on the front of the lift curve.

    Returns the bracket and, where the cut binds, (C_L,max, its alpha [rad]) of
    :func:`gffsim.aero.max_lift` (None otherwise).
    """
    stall = max_lift(aircraft)
    if stall is None or not np.any(np.less(stall[1], bracket[1])):
        return bracket, None
    return (bracket[0], np.minimum(bracket[1], stall[1])), stall


def _lift_needed(
    alpha: _Values, aircraft: Aircraft, airspeed: _Values, gamma: _Values, qs: _Values
) -> NDArray[np.float64]:
    """The C_L that g(alpha) = 0 needs at ``alpha`` with the drag there [-] (module docstring)."""
    weight = aircraft.mass_kg * GRAVITY_MPS2
    c = aero_coefficients(alpha, 0.0, airspeed, 0.0, aircraft)
    return np.asarray(
        (weight * np.cos(gamma) - (qs * c.drag + weight * np.sin(gamma)) * np.tan(alpha)) / qs
    )


def _not_converged_message(airspeed: float, altitude: float, worst: float) -> str:
    return (
        f"trim did not converge at {airspeed:g} m/s, {altitude:g} m: largest residual "
        f"{worst:.3g} exceeds {TRIM_TOLERANCE:g}"
    )


def _limit_checks(
    aircraft: Aircraft, alpha: _Values, elevator: _Values, thrust: _Values
) -> tuple[tuple[str, NDArray[np.bool_], _Values, _Values], ...]:
    """(reason, broken, value, limit) of every limit, in the order they are reported.

    Works on one aircraft (floats) or a batch (arrays that broadcast).
    """
    return (
        (
            "thrust_above_max",
            np.greater(thrust, aircraft.thrust_max_N),
            thrust,
            aircraft.thrust_max_N,
        ),
        (
            "thrust_below_idle",
            np.less(thrust, aircraft.thrust_idle_N),
            thrust,
            aircraft.thrust_idle_N,
        ),
        (
            "elevator_above_max",
            np.greater(elevator, aircraft.elevator_max_rad),
            elevator,
            aircraft.elevator_max_rad,
        ),
        (
            "elevator_below_min",
            np.less(elevator, aircraft.elevator_min_rad),
            elevator,
            aircraft.elevator_min_rad,
        ),
        # the alpha bracket already guarantees these two; kept so no path returns out of range
        (
            "alpha_above_range",
            np.greater(alpha, aircraft.alpha_max_rad),
            alpha,
            aircraft.alpha_max_rad,
        ),
        (
            "alpha_below_range",
            np.less(alpha, aircraft.alpha_min_rad),
            alpha,
            aircraft.alpha_min_rad,
        ),
    )


def _limit_error(reason: str, airspeed: float, value: float, limit: float) -> TrimError:
    """The error of a trim that needs more than the aircraft has (a reason of _limit_checks)."""
    if reason.startswith("thrust"):
        side = "above the maximum" if reason == "thrust_above_max" else "below idle"
        needs = f"thrust = {value:.1f} N, {side} {limit:g} N"
    elif reason.startswith("elevator"):
        needs = (
            f"elevator = {np.degrees(value):+.2f} deg, beyond the limit "
            f"{np.degrees(limit):+.2f} deg"
        )
    else:
        side = "above" if reason == "alpha_above_range" else "below"
        needs = f"alpha = {np.degrees(value):.2f} deg, {side} the validity range"
    return TrimError(
        f"no trim at {airspeed:g} m/s: it needs {needs}", reason=reason, value=value, limit=limit
    )


def _first_guess(
    aircraft: Aircraft,
    airspeed: float,
    gamma: float,
    density: float,
    alpha_bracket_rad: tuple[float, float],
    stall: tuple[float, float] | None = None,
) -> tuple[float, float, float]:
    """Alpha [rad], elevator [rad], thrust [N] from the bracketed reduction (module docstring).

    ``stall`` is (C_L,max, its alpha) when the bracket ends there (:func:`_front_side`).
    """
    from scipy.optimize import brentq  # on first use: importing scipy.optimize takes 0.5 s

    qs = 0.5 * density * airspeed**2 * aircraft.wing_area_m2  # eq 15 times S
    weight = aircraft.mass_kg * GRAVITY_MPS2

    def lift_balance(alpha: float) -> float:
        return float(_lift_balance(alpha, aircraft, airspeed, gamma, qs))

    lo, hi = alpha_bracket_rad
    with np.errstate(all="ignore"):
        g_lo, g_hi = lift_balance(lo), lift_balance(hi)
    if not (np.isfinite(g_lo) and np.isfinite(g_hi)):
        # the root finder must never meet NaN: say which magnitudes overflowed instead
        # not a TrimError: no speed would trim this aircraft, its numbers are broken
        raise NoSolutionError(_not_finite_message(aircraft.name, airspeed, weight, qs))
    if g_lo * g_hi > 0:
        # No trim inside the validity range: locate the one outside it, if any, to report it.
        too_slow = g_hi < 0  # even the highest valid alpha gives too little lift
        if too_slow and stall is not None:  # past C_L,max the lift falls: no trim beyond it
            needed_lift = float(_lift_needed(hi, aircraft, airspeed, gamma, qs))
            raise _stall_error(airspeed, needed_lift, stall)
        search = (hi, _ALPHA_SEARCH_RAD[1]) if too_slow else (_ALPHA_SEARCH_RAD[0], lo)
        needed = np.nan
        if search[0] < search[1] and lift_balance(search[0]) * lift_balance(search[1]) < 0:
            needed = brentq(lift_balance, *search, xtol=1e-12)
        raise _range_error(airspeed, needed, hi if too_slow else lo, too_slow=too_slow)
    alpha = brentq(lift_balance, lo, hi, xtol=1e-14, rtol=4 * np.finfo(float).eps)
    thrust, elevator = _thrust_and_elevator(alpha, aircraft, airspeed, gamma, qs)
    return float(alpha), float(elevator), float(thrust)


def trim(
    aircraft: Aircraft,
    airspeed_mps: float,
    altitude_m: float,
    gamma_rad: float = 0.0,
    *,
    enforce_limits: bool = True,
) -> TrimResult:
    """Trim the aircraft in steady straight flight.

    Parameters
    ----------
    aircraft
        The aircraft (a single one, not a batch; :func:`trim_batch` trims a batch).
    airspeed_mps
        True airspeed [m/s], positive.
    altitude_m
        Geometric altitude [m], within the ISA range 0 to 20,000 m.
    gamma_rad
        Flight-path angle [rad], positive climbing; within +-60 deg.
    enforce_limits
        Check the alpha range, thrust range and elevator range (the default). With False the
        balance is solved for any alpha within +-60 deg and no limit is checked: for locating
        where and why a trim stops existing, never for flying.

    Returns
    -------
    TrimResult
        Alpha, theta, elevator and thrust, with residuals below :data:`TRIM_TOLERANCE`.

    Raises
    ------
    InputError
        For a non-positive or non-finite airspeed, an altitude outside the ISA range, or a
        flight-path angle beyond +-60 deg.
    TrimError
        When no trim exists inside the aircraft's limits (alpha range, C_L,max of a lift table
        that stalls, thrust idle to maximum, elevator range, Mach below 1), naming the limit
        and the value needed; or if the solver fails.
    """
    from scipy.optimize import root  # on first use: importing scipy.optimize takes 0.5 s

    if not np.isfinite(airspeed_mps) or airspeed_mps <= 0:
        raise InputError(f"airspeed_mps = {airspeed_mps:g} must be a positive number")
    if not np.isfinite(gamma_rad) or abs(gamma_rad) > np.pi / 3:
        raise InputError(f"gamma_rad = {gamma_rad:g} must be within +-60 deg")
    air = isa(altitude_m)
    density = float(air.density_kgpm3)
    airspeed, altitude, gamma = float(airspeed_mps), float(altitude_m), float(gamma_rad)
    mach = airspeed / float(air.speed_of_sound_mps)
    if mach >= MAX_MACH:
        raise _mach_error(airspeed, mach)

    bracket, stall = _front_side(
        aircraft,
        (aircraft.alpha_min_rad, aircraft.alpha_max_rad) if enforce_limits else _ALPHA_SEARCH_RAD,
    )
    alpha0, elevator0, thrust0 = _first_guess(aircraft, airspeed, gamma, density, bracket, stall)

    def residual(z: NDArray[np.float64]) -> NDArray[np.float64]:
        x = _state(z[0], gamma, airspeed, altitude)
        xdot = longitudinal_derivatives(0.0, x, z[1:], aircraft)
        return xdot[list(_BALANCED)]

    solution = root(residual, np.array([alpha0, elevator0, thrust0]), method="hybr", tol=1e-15)
    alpha, elevator, thrust = (float(v) for v in solution.x)
    residuals = residual(solution.x)
    worst = float(np.max(np.abs(residuals)))
    if not np.isfinite(worst) or worst > TRIM_TOLERANCE:
        raise TrimError(
            f"{_not_converged_message(airspeed, altitude, worst)} ({solution.message})",
            reason="not_converged",
            value=worst,
            limit=TRIM_TOLERANCE,
        )
    if enforce_limits:
        for reason, broken, value, limit in _limit_checks(aircraft, alpha, elevator, thrust):
            if broken:
                raise _limit_error(reason, airspeed, float(value), float(limit))
    return TrimResult(
        aircraft=aircraft,
        airspeed_mps=airspeed,
        altitude_m=altitude,
        gamma_rad=gamma,
        alpha_rad=alpha,
        theta_rad=alpha + gamma,
        elevator_rad=elevator,
        thrust_N=thrust,
        residuals=residuals,
    )


# --- N trims at once ---------------------------------------------------------------------------

_BISECTION_XTOL_RAD = 1e-14  # the bisection's final bracket width [rad]; Newton then polishes
_POLISH_STEPS = 6  # Newton steps of the 3x3 polish (two or three suffice from the bisection)
_JACOBIAN_STEP = 1e-7  # relative finite-difference step of the polish's Jacobian [-]


@dataclass(frozen=True)
class BatchTrim:
    """N trims, one per aircraft or condition, each with its own outcome.

    Every array has N rows. Where a trim failed (``ok`` False) the trim values are NaN and
    ``reason``, ``message``, ``value`` and ``limit`` say why, as the
    :class:`~gffsim.errors.TrimError` of :func:`trim` would.

    Attributes
    ----------
    aircraft
        The aircraft as given: one aircraft, or a batch (:func:`~gffsim.aircraft.stack_aircraft`).
    airspeed_mps, altitude_m, gamma_rad
        The trim conditions, shape ``(N,)`` [m/s, m, rad].
    ok
        Whether each trim exists within the limits, shape ``(N,)``.
    reason
        ``""`` where ok, else the TrimError reason (``"thrust_above_max"``,
        ``"alpha_above_range"``, ..., see :class:`~gffsim.errors.TrimError`) or ``"not_finite"``
        where the balance overflows at the alpha limits (:func:`trim` raises
        :class:`~gffsim.errors.NoSolutionError` there), shape ``(N,)``.
    message
        ``""`` where ok, else the one-line message of that error, shape ``(N,)`` (an object
        array of str: a fixed-width one would take 600 bytes a row).
    value, limit
        The value a failed trim would need and the limit it breaks [SI, rad], NaN where ok or
        unknown, shape ``(N,)``.
    alpha_rad, theta_rad, elevator_rad, thrust_N
        The trims [rad, rad, rad, N], shape ``(N,)``; NaN where not ok.
    residuals
        The trimmed (Vdot [m/s^2], alphadot [rad/s], qdot [rad/s^2]), shape ``(N, 3)``; each
        below :data:`TRIM_TOLERANCE` where ok, NaN where no trim was solved.
    """

    aircraft: Aircraft | tuple[Aircraft, ...]
    airspeed_mps: NDArray[np.float64]
    altitude_m: NDArray[np.float64]
    gamma_rad: NDArray[np.float64]
    ok: NDArray[np.bool_]
    reason: NDArray[np.str_]
    message: NDArray[np.object_]
    value: NDArray[np.float64]
    limit: NDArray[np.float64]
    alpha_rad: NDArray[np.float64]
    theta_rad: NDArray[np.float64]
    elevator_rad: NDArray[np.float64]
    thrust_N: NDArray[np.float64]
    residuals: NDArray[np.float64]

    @property
    def count(self) -> int:
        """N, the number of trims."""
        return int(self.ok.shape[0])

    def __len__(self) -> int:
        return self.count

    @property
    def states(self) -> NDArray[np.float64]:
        """The trim states, shape ``(N, 6)`` in the :class:`~gffsim.dynamics.State` layout."""
        x = np.zeros((self.count, len(State)))
        x[:, State.AIRSPEED] = np.where(self.ok, self.airspeed_mps, np.nan)
        x[:, State.ALPHA] = self.alpha_rad
        x[:, State.THETA] = self.theta_rad
        x[:, State.PITCH_RATE] = np.where(self.ok, 0.0, np.nan)
        x[:, State.ALTITUDE] = np.where(self.ok, self.altitude_m, np.nan)
        x[:, State.DISTANCE] = np.where(self.ok, 0.0, np.nan)
        return x

    @property
    def inputs(self) -> NDArray[np.float64]:
        """The trim inputs, shape ``(N, 2)`` in the :class:`~gffsim.dynamics.Input` layout."""
        return np.stack([self.elevator_rad, self.thrust_N], axis=-1)

    @property
    def largest_residual(self) -> NDArray[np.float64]:
        """Largest magnitude of each trim's residuals, shape ``(N,)`` (mixed SI units)."""
        return np.max(np.abs(self.residuals), axis=-1)

    def error(self, index: int) -> TrimError | None:
        """The error that :func:`trim` gives for trim ``index``, or None where it is ok.

        Parameters
        ----------
        index
            Row of the batch, 0 to N - 1.

        Returns
        -------
        TrimError or None
            With the row's reason, message, value and limit.
        """
        if self.ok[index]:
            return None
        return TrimError(
            str(self.message[index]),
            reason=str(self.reason[index]),
            value=float(self.value[index]),
            limit=float(self.limit[index]),
        )

    def result(self, index: int) -> TrimResult:
        """Trim ``index`` as a :class:`TrimResult` (with its own single aircraft).

        Parameters
        ----------
        index
            Row of the batch, 0 to N - 1.

        Returns
        -------
        TrimResult
            The same numbers as the row of this batch.

        Raises
        ------
        TrimError
            The row's error, where the trim failed.
        """
        error = self.error(index)
        if error is not None:
            raise error
        return TrimResult(
            aircraft=_aircraft_row(self.aircraft, index),
            airspeed_mps=float(self.airspeed_mps[index]),
            altitude_m=float(self.altitude_m[index]),
            gamma_rad=float(self.gamma_rad[index]),
            alpha_rad=float(self.alpha_rad[index]),
            theta_rad=float(self.theta_rad[index]),
            elevator_rad=float(self.elevator_rad[index]),
            thrust_N=float(self.thrust_N[index]),
            residuals=self.residuals[index].copy(),
        )

    def summary(self) -> dict[str, NDArray[np.generic]]:
        """The batch as columns of N rows, for a table.

        Returns
        -------
        dict of str to numpy.ndarray
            ``airspeed_mps``, ``altitude_m``, ``gamma_rad``, ``alpha_rad``, ``theta_rad``,
            ``elevator_rad``, ``thrust_N``, ``largest_residual`` (NaN where not ok), ``ok``
            and ``reason`` (``""`` where ok).
        """
        return {
            "airspeed_mps": self.airspeed_mps,
            "altitude_m": self.altitude_m,
            "gamma_rad": self.gamma_rad,
            "alpha_rad": self.alpha_rad,
            "theta_rad": self.theta_rad,
            "elevator_rad": self.elevator_rad,
            "thrust_N": self.thrust_N,
            "largest_residual": np.where(self.ok, self.largest_residual, np.nan),
            "ok": self.ok,
            "reason": self.reason,
        }

    def __repr__(self) -> str:
        reasons, counts = np.unique(self.reason[~self.ok], return_counts=True)
        failed = ", ".join(f"{c} {r}" for r, c in zip(reasons, counts, strict=True))
        return f"BatchTrim of {self.count} trims: {int(np.sum(self.ok))} ok" + (
            f"; failed: {failed}" if failed else ""
        )


def _aircraft_row(aircraft: Aircraft | tuple[Aircraft, ...], index: int) -> Aircraft:
    """Aircraft ``index`` of a batch, with float fields (a single aircraft is every row)."""
    if isinstance(aircraft, tuple):
        return aircraft[index]
    if np.ndim(aircraft.mass_kg) == 0:
        return aircraft

    def row(obj: object) -> dict[str, Any]:
        return {
            f.name: float(value[index])
            for f in dataclasses.fields(obj)  # type: ignore[arg-type]
            if isinstance(value := getattr(obj, f.name), np.ndarray)
        }

    return dataclasses.replace(
        aircraft, aero=dataclasses.replace(aircraft.aero, **row(aircraft.aero)), **row(aircraft)
    )


def _take(aircraft: Aircraft, index: NDArray[np.intp]) -> Aircraft:
    """The rows ``index`` of a batch (a single aircraft stays as it is)."""
    if np.ndim(aircraft.mass_kg) == 0:
        return aircraft

    def rows(obj: object) -> dict[str, Any]:
        return {
            f.name: value[index]
            for f in dataclasses.fields(obj)  # type: ignore[arg-type]
            if isinstance(value := getattr(obj, f.name), np.ndarray)
        }

    return dataclasses.replace(
        aircraft, aero=dataclasses.replace(aircraft.aero, **rows(aircraft.aero)), **rows(aircraft)
    )


def _batch_size(aircraft: Aircraft) -> int | None:
    """N of a stacked batch, None for one aircraft."""
    shape = np.shape(aircraft.mass_kg)
    if shape == ():
        return None
    if len(shape) != 1:
        raise InputError(f"a batch of aircraft needs fields of shape (N,), not {shape}")
    return shape[0]


def _condition(name: str, value: ArrayLike, size: int | None) -> NDArray[np.float64]:
    """A trim condition as an (N,) array, or its scalar as a 0-d one; checked for shape."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number or an array of N numbers") from None
    if array.ndim > 1 or (array.ndim == 1 and size is not None and array.shape[0] != size):
        raise InputError(
            f"{name} has shape {array.shape}; it must be a number or shape ({size or 'N'},)"
            + (f" for the {size} aircraft" if size is not None else "")
        )
    return array


def _first_bad(name: str, values: NDArray[np.float64], bad: NDArray[np.bool_], need: str) -> None:
    if np.any(bad):
        where = int(np.flatnonzero(bad)[0]) if values.ndim else None
        shown_name = name if where is None else f"{name}[{where}]"
        number = float(values if where is None else values[where])
        raise InputError(f"{shown_name} = {number:g} {need}")


def _bisect(
    function: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
    g_lo: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Roots of ``function`` in [lo, hi], each holding a sign change (``g_lo`` at ``lo``).

    Vectorised bisection down to :data:`_BISECTION_XTOL_RAD`: robust, and at about 50
    evaluations of ``function`` for the whole batch, as cheap as anything per root.
    """
    a, b = lo.copy(), hi.copy()
    negative_at_a = g_lo < 0
    width = float(np.max(b - a, initial=0.0))
    steps = int(np.ceil(np.log2(width / _BISECTION_XTOL_RAD))) + 1 if width > 0 else 0
    for _ in range(steps):
        middle = 0.5 * (a + b)
        move_a = (function(middle) < 0) == negative_at_a  # the sign change is in [middle, b]
        a = np.where(move_a, middle, a)
        b = np.where(move_a, b, middle)
    return 0.5 * (a + b)


def trim_batch(
    aircraft: Aircraft | Sequence[Aircraft],
    airspeed_mps: ArrayLike,
    altitude_m: ArrayLike,
    gamma_rad: ArrayLike = 0.0,
    *,
    enforce_limits: bool = True,
) -> BatchTrim:
    """Trim N aircraft, or one aircraft at N conditions, at once, in steady straight flight.

    The same balances and the same failures as :func:`trim`, solved for every row together
    in numpy (module docstring); no exception for a row that cannot trim: its ``reason`` and
    ``message`` say why.

    Parameters
    ----------
    aircraft
        One aircraft, a batch of N (:func:`~gffsim.aircraft.stack_aircraft`,
        :meth:`gffsim.parameters.ParameterSet.batch`) or a list of N single aircraft.
    airspeed_mps
        True airspeed [m/s], positive: one for all, or shape ``(N,)``.
    altitude_m
        Geometric altitude [m], 0 to 20,000 m (ISA): one for all, or shape ``(N,)``.
    gamma_rad
        Flight-path angle [rad], positive climbing, within +-60 deg: one for all, or ``(N,)``.
    enforce_limits
        As for :func:`trim`: False solves within +-60 deg of alpha and checks no limit.

    Returns
    -------
    BatchTrim
        N trims; each row equals what :func:`trim` gives for it (alpha and elevator to about
        1e-14 rad, thrust to about 1e-12 N here), or carries the reason it raises.

    Raises
    ------
    InputError
        For more than :data:`MAX_TRIM_BATCH` rows, conditions whose shapes do not match the
        batch, or a bad airspeed, altitude or flight-path angle (naming its row).
    """
    rows: tuple[Aircraft, ...] | None = None
    if isinstance(aircraft, Aircraft):
        batch = aircraft
    else:
        rows = tuple(aircraft)
        if not rows or not all(isinstance(a, Aircraft) for a in rows):
            raise InputError("trim_batch needs an aircraft, a batch or a list of aircraft")
        if len(rows) > MAX_TRIM_BATCH:
            raise InputError(f"{len(rows):,} aircraft; a batch holds at most {MAX_TRIM_BATCH:,}")
        if any(_batch_size(a) is not None for a in rows):
            raise InputError("a list of aircraft for trim_batch must hold single aircraft")
        try:
            batch = stack_aircraft(rows)
        except ValueError as error:
            raise InputError(str(error)) from None
    size = _batch_size(batch)
    speed = _condition("airspeed_mps", airspeed_mps, size)
    height = _condition("altitude_m", altitude_m, size)
    path = _condition("gamma_rad", gamma_rad, size)
    lengths = {a.shape[0] for a in (speed, height, path) if a.ndim == 1}
    if size is not None:
        lengths.add(size)
    if len(lengths) > 1:
        raise InputError(
            f"airspeed_mps, altitude_m and gamma_rad have lengths {sorted(lengths)}; give one "
            "number or N numbers each"
        )
    n = lengths.pop() if lengths else 1
    if not 1 <= n <= MAX_TRIM_BATCH:
        raise InputError(f"{n:,} trims; a batch holds 1 to {MAX_TRIM_BATCH:,}")
    _first_bad("airspeed_mps", speed, ~(np.isfinite(speed) & (speed > 0)), "must be positive")
    _first_bad(
        "gamma_rad",
        path,
        ~(np.isfinite(path) & (np.abs(path) <= np.pi / 3)),
        "must be within +-60 deg",
    )
    _first_bad(
        "altitude_m",
        height,
        ~(np.isfinite(height) & (height >= MIN_ALTITUDE_M) & (height <= MAX_ALTITUDE_M)),
        f"m is outside the ISA range {MIN_ALTITUDE_M:g} to {MAX_ALTITUDE_M:g} m",
    )
    airspeed, altitude, gamma = (
        np.broadcast_to(a, (n,)).astype(float) for a in (speed, height, path)
    )
    with np.errstate(all="ignore"):  # overflowing rows are reported by name, never as warnings
        return _solve_batch(batch, rows, airspeed, altitude, gamma, enforce_limits)


def _solve_batch(
    batch: Aircraft,
    rows: tuple[Aircraft, ...] | None,
    airspeed: NDArray[np.float64],
    altitude: NDArray[np.float64],
    gamma: NDArray[np.float64],
    enforce_limits: bool,
) -> BatchTrim:
    """The vectorised solution of :func:`trim_batch` for checked (N,) conditions."""
    n = airspeed.shape[0]
    air = isa(altitude)
    qs = 0.5 * air.density_kgpm3 * airspeed**2 * batch.wing_area_m2  # eq 15 times S
    weight = np.broadcast_to(batch.mass_kg * GRAVITY_MPS2, (n,))
    reason = np.full(n, "", dtype=object)
    value, limit = np.full(n, np.nan), np.full(n, np.nan)
    message = np.full(n, "", dtype=object)

    def fail(
        rows_failed: NDArray[np.bool_], tag: str, values: ArrayLike, limits: ArrayLike
    ) -> None:
        reason[rows_failed] = tag
        value[rows_failed] = np.broadcast_to(values, (n,))[rows_failed]
        limit[rows_failed] = np.broadcast_to(limits, (n,))[rows_failed]

    # 1. Mach below 1
    mach = airspeed / air.speed_of_sound_mps
    too_fast = mach >= MAX_MACH
    fail(too_fast, "mach_above_model", mach, MAX_MACH)
    for i in np.flatnonzero(too_fast).tolist():
        message[i] = str(_mach_error(float(airspeed[i]), float(mach[i])))

    # 2. a sign change of g(alpha) inside the alpha range (the reduction of the module docstring)
    if enforce_limits:
        lo = np.broadcast_to(batch.alpha_min_rad, (n,)).astype(float)
        hi = np.broadcast_to(batch.alpha_max_rad, (n,)).astype(float)
    else:
        lo, hi = np.full(n, _ALPHA_SEARCH_RAD[0]), np.full(n, _ALPHA_SEARCH_RAD[1])
    (lo, hi), stall = _front_side(batch, (lo, hi))  # the batch shares its tables
    stalled = np.zeros(n, dtype=bool) if stall is None else hi == stall[1]

    def balance(index: NDArray[np.intp]) -> Callable[[NDArray[np.float64]], NDArray[np.float64]]:
        """g(alpha) of the rows ``index`` (module docstring)."""
        part = _take(batch, index)
        v, path, q = airspeed[index], gamma[index], qs[index]
        return lambda alpha: np.broadcast_to(_lift_balance(alpha, part, v, path, q), alpha.shape)

    everyone = np.arange(n)
    g_lo, g_hi = balance(everyone)(lo), balance(everyone)(hi)
    pending = reason == ""
    broken = pending & ~(np.isfinite(g_lo) & np.isfinite(g_hi))
    reason[broken] = "not_finite"
    for i in np.flatnonzero(broken).tolist():
        name = rows[i].name if rows is not None else batch.name
        message[i] = _not_finite_message(name, float(airspeed[i]), float(weight[i]), float(qs[i]))
    pending = reason == ""
    outside = np.flatnonzero(pending & (g_lo * g_hi > 0))
    stall_rows = outside[(g_hi[outside] < 0) & stalled[outside]]
    if stall_rows.size:  # past C_L,max the lift falls: no trim beyond it
        assert stall is not None
        needed_lift = _lift_needed(
            hi[stall_rows],
            _take(batch, stall_rows),
            airspeed[stall_rows],
            gamma[stall_rows],
            qs[stall_rows],
        )
        for k, i in enumerate(stall_rows.tolist()):
            error = _stall_error(float(airspeed[i]), float(np.ravel(needed_lift)[k]), stall)
            reason[i], value[i], limit[i], message[i] = (
                error.reason,
                error.value,
                error.limit,
                str(error),
            )
        outside = np.setdiff1d(outside, stall_rows)
    if outside.size:  # locate the trim outside the range, if any, to report it
        too_slow = g_hi[outside] < 0  # even the highest valid alpha gives too little lift
        s_lo = np.where(too_slow, hi[outside], _ALPHA_SEARCH_RAD[0])
        s_hi = np.where(too_slow, _ALPHA_SEARCH_RAD[1], lo[outside])
        g_out = balance(outside)
        gs_lo, gs_hi = g_out(s_lo), g_out(s_hi)
        searchable = (s_lo < s_hi) & (gs_lo * gs_hi < 0)
        needed = np.full(outside.size, np.nan)
        if np.any(searchable):
            found = np.flatnonzero(searchable)
            needed[found] = _bisect(balance(outside[found]), s_lo[found], s_hi[found], gs_lo[found])
        for k, i in enumerate(outside.tolist()):
            error = _range_error(
                float(airspeed[i]),
                float(needed[k]),
                float(hi[i] if too_slow[k] else lo[i]),
                too_slow=bool(too_slow[k]),
            )
            reason[i], value[i], limit[i], message[i] = (
                error.reason,
                error.value,
                error.limit,
                str(error),
            )
    solvable = reason == ""
    solved = np.flatnonzero(solvable)

    # 3. alpha by bisection, thrust and elevator in closed form (eqs 9 and 12)
    part = _take(batch, solved)
    alpha = _bisect(balance(solved), lo[solved], hi[solved], g_lo[solved])
    thrust, elevator = _thrust_and_elevator(
        alpha, part, airspeed[solved], gamma[solved], qs[solved]
    )
    shape = alpha.shape
    z_solved = np.stack(
        [alpha, np.broadcast_to(elevator, shape), np.broadcast_to(thrust, shape)], axis=-1
    )

    # 4. Newton polish of the residuals of the equations of motion themselves
    z, residuals = np.full((n, 3), np.nan), np.full((n, 3), np.nan)
    z[solved], residuals[solved] = _polish(
        part, z_solved, airspeed[solved], altitude[solved], gamma[solved]
    )
    worst = np.max(np.abs(residuals), axis=-1)
    unconverged = solvable & ~(worst <= TRIM_TOLERANCE)  # NaN is not converged
    fail(unconverged, "not_converged", worst, TRIM_TOLERANCE)
    for i in np.flatnonzero(unconverged).tolist():
        message[i] = _not_converged_message(float(airspeed[i]), float(altitude[i]), float(worst[i]))

    # 5. the limits, in the order trim reports them
    if enforce_limits:
        for tag, over, needs, bound in _limit_checks(batch, z[:, 0], z[:, 1], z[:, 2]):
            hit = (reason == "") & np.broadcast_to(over, (n,))  # NaN rows never compare
            fail(hit, tag, needs, bound)
            for i in np.flatnonzero(hit).tolist():
                message[i] = str(
                    _limit_error(tag, float(airspeed[i]), float(value[i]), float(limit[i]))
                )

    ok = reason == ""
    trimmed = np.where(ok[:, None], z, np.nan)
    return BatchTrim(
        aircraft=rows if rows is not None else batch,
        airspeed_mps=airspeed,
        altitude_m=altitude,
        gamma_rad=gamma,
        ok=ok,
        reason=reason.astype(str),
        message=message,
        value=value,
        limit=limit,
        alpha_rad=trimmed[:, 0],
        theta_rad=trimmed[:, 0] + gamma,
        elevator_rad=trimmed[:, 1],
        thrust_N=trimmed[:, 2],
        residuals=residuals,
    )


def _polish(
    batch: Aircraft,
    z: NDArray[np.float64],
    airspeed: NDArray[np.float64],
    altitude: NDArray[np.float64],
    gamma: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Newton steps on (alpha, elevator, thrust) of shape (N, 3) until each residual stops
    falling; the Jacobians by forward differences, solved as one stack. Returns the best z
    of each row and its residuals (Vdot, alphadot, qdot)."""
    n = z.shape[0]
    balanced = list(_BALANCED)

    def residual(zz: NDArray[np.float64]) -> NDArray[np.float64]:
        x = np.zeros((n, len(State)))
        x[:, State.AIRSPEED] = airspeed
        x[:, State.ALPHA] = zz[:, 0]
        x[:, State.THETA] = zz[:, 0] + gamma
        x[:, State.ALTITUDE] = altitude
        return longitudinal_derivatives(0.0, x, zz[:, 1:], batch)[:, balanced]

    active = np.ones(n, dtype=bool)
    r = residual(z)
    size = np.max(np.abs(r), axis=-1, initial=0.0)
    for _ in range(_POLISH_STEPS):
        if not np.any(active):
            break
        steps = _JACOBIAN_STEP * np.maximum(1.0, np.abs(z))
        jacobian = np.empty((n, 3, 3))
        for j in range(3):
            shifted = z.copy()
            shifted[:, j] += steps[:, j]
            jacobian[:, :, j] = (residual(shifted) - r) / steps[:, j, None]
        usable = active & np.isfinite(jacobian).all(axis=(1, 2))
        usable[usable] &= np.abs(np.linalg.det(jacobian[usable])) > 0
        delta = np.zeros_like(z)
        delta[usable] = np.linalg.solve(jacobian[usable], -r[usable, :, None])[:, :, 0]
        candidate = z + delta
        r_new = residual(candidate)
        size_new = np.max(np.abs(r_new), axis=-1, initial=0.0)
        better = usable & (size_new < size)
        z = np.where(better[:, None], candidate, z)
        r = np.where(better[:, None], r_new, r)
        size = np.where(better, size_new, size)
        # a row is done when its step stops helping or falls to rounding (a few ulp)
        rounding = 8 * np.finfo(float).eps * np.maximum(1.0, np.abs(z))
        active = better & np.any(np.abs(delta) > rounding, axis=-1)
    return z, r
