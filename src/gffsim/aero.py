"""Aerodynamic coefficients: the linear-derivative model of COB-2021-1010 eqs 16-19, or the
tables that replace parts of it (:class:`gffsim.aircraft.model.AeroTables`).

Pure and vectorised: every argument broadcasts, and the aircraft may be a batch
(:func:`gffsim.aircraft.stack_aircraft`). The coefficients are the kernel's
(:func:`gffsim.dynamics.kernel.coefficients`), so what is analysed is what is flown.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:  # annotation only: aero needs nothing but numpy at run time
    from gffsim.aircraft.model import Aircraft

__all__ = ["AeroCoefficients", "AeroSlopes", "aero_coefficients", "coefficient_slopes", "max_lift"]

SLOPE_STEP_RAD = 1e-6
"""Half-step of the central differences of :func:`coefficient_slopes` [rad]: the error of a
cubic piece is h^2 / 6 times its third derivative, below 1e-11 here."""


class AeroCoefficients(NamedTuple):
    """Lift, drag and pitching-moment coefficients [-] (wind axes for lift and drag)."""

    lift: NDArray[np.float64]
    drag: NDArray[np.float64]
    pitching_moment: NDArray[np.float64]


def aero_coefficients(
    alpha_rad: ArrayLike,
    pitch_rate_radps: ArrayLike,
    airspeed_mps: ArrayLike,
    elevator_rad: ArrayLike,
    aircraft: Aircraft,
) -> AeroCoefficients:
    """Coefficients C_L, C_D and C_m of COB-2021-1010 eqs 16-19, or of the aircraft's tables.

    C_L = C_L0 + C_La alpha (eq 18); C_D = C_D0 + C_L^2 / (pi e AR) (eq 17);
    C_m = C_m0 + C_ma alpha + C_md delta_e + C_mq q c / (2 V) (eqs 19 and 16, the pitch-damping
    term D of eq 12 folded into C_m). A tabulated coefficient replaces its linear expression
    (:class:`gffsim.aircraft.model.AeroTables`); C_m_q stays.

    Parameters
    ----------
    alpha_rad
        Angle of attack [rad].
    pitch_rate_radps
        Pitch rate q [rad/s].
    airspeed_mps
        True airspeed V [m/s], positive.
    elevator_rad
        Elevator deflection [rad], positive trailing-edge down.
    aircraft
        The aircraft (or a batch of aircraft).

    Returns
    -------
    AeroCoefficients
        ``lift``, ``drag`` and ``pitching_moment`` [-].
    """
    d = aircraft.aero
    alpha, pitch_rate = _numeric(alpha_rad), _numeric(pitch_rate_radps)
    airspeed, elevator = _numeric(airspeed_mps), _numeric(elevator_rad)
    if aircraft.aero_tables is None:
        lift = d.cl0 + d.cl_alpha_per_rad * alpha  # eq 18
        drag = d.cd0 + aircraft.induced_drag_factor * lift**2  # eq 17
        static = d.cm0 + d.cm_alpha_per_rad * alpha + d.cm_delta_e_per_rad * elevator  # eq 19
    else:
        lift, drag, static = _tabulated(alpha, elevator, aircraft)
    pitch_damping = 0.5 * aircraft.mean_chord_m * d.cm_q_per_rad * pitch_rate / airspeed  # eq 16
    return AeroCoefficients(lift, drag, static + pitch_damping)


class AeroSlopes(NamedTuple):
    """Local derivatives of the coefficients at a point [1/rad]."""

    lift_per_rad: NDArray[np.float64]
    drag_per_rad: NDArray[np.float64]
    moment_per_rad: NDArray[np.float64]
    moment_elevator_per_rad: NDArray[np.float64]


def coefficient_slopes(
    alpha_rad: ArrayLike, elevator_rad: ArrayLike, aircraft: Aircraft
) -> AeroSlopes:
    """dC_L/dalpha, dC_D/dalpha, dC_m/dalpha and dC_m/ddelta_e at a point.

    For a linear aircraft these are C_L_alpha, 2 k C_L C_L_alpha, C_m_alpha and C_m_delta_e
    (eqs 17-19); with tables, the slopes of the interpolants there (central differences of
    :data:`SLOPE_STEP_RAD`). The pitch damping is not included.

    Parameters
    ----------
    alpha_rad
        Angle of attack [rad].
    elevator_rad
        Elevator deflection [rad].
    aircraft
        The aircraft (or a batch).

    Returns
    -------
    AeroSlopes
        The four derivatives [1/rad].
    """
    alpha, elevator = np.asarray(alpha_rad, dtype=float), np.asarray(elevator_rad, dtype=float)
    h = SLOPE_STEP_RAD
    up = aero_coefficients(alpha + h, 0.0, 1.0, elevator, aircraft)
    down = aero_coefficients(alpha - h, 0.0, 1.0, elevator, aircraft)
    up_e = aero_coefficients(alpha, 0.0, 1.0, elevator + h, aircraft)
    down_e = aero_coefficients(alpha, 0.0, 1.0, elevator - h, aircraft)
    return AeroSlopes(
        (up.lift - down.lift) / (2 * h),
        (up.drag - down.drag) / (2 * h),
        (up.pitching_moment - down.pitching_moment) / (2 * h),
        (up_e.pitching_moment - down_e.pitching_moment) / (2 * h),
    )


def max_lift(aircraft: Aircraft) -> tuple[float, float] | None:
    """C_L,max and its alpha, where the lift table has an interior maximum (a stall).

    The monotone interpolant (PCHIP) has zero slope at a knot where the data turn and is
    monotone between knots, so its maximum is the largest tabulated C_L, at its knot.

    Parameters
    ----------
    aircraft
        One aircraft.

    Returns
    -------
    tuple of float or None
        (C_L,max [-], alpha [rad]); None for linear lift, or a table whose largest C_L is at
        one of its ends (no stall inside the table).
    """
    tables = aircraft.aero_tables
    if tables is None or tables.lift is None:
        return None
    lift = np.asarray(tables.lift, dtype=float)
    k = int(np.argmax(lift))
    if k in (0, lift.size - 1):
        return None
    return float(lift[k]), float(tables.alpha_rad[k])


def _tabulated(alpha: Any, elevator: Any, aircraft: Aircraft) -> Any:
    """C_L, C_D and C_m without damping of a tabulated aircraft: the kernel's own."""
    from gffsim.dynamics.kernel import coefficients, parameter_values

    return coefficients(alpha, elevator, parameter_values(aircraft))


def _numeric(value: ArrayLike) -> NDArray[np.float64]:
    """An array for array-likes; a float stays a float (scalar arithmetic is several times
    quicker than 0-d arrays in the integrator's one-aircraft calls)."""
    if isinstance(value, float):
        return value
    return np.asarray(value, dtype=float)
