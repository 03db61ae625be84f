"""The equations of motion, the observation model and the RK4 step in kernel form.

Everything the compiled integrator runs lives here, written once in a form that both numba and
NumPy execute: every function takes floats *or* arrays of aircraft, uses only arithmetic and
NumPy ufuncs, and returns tuples. numba compiles these functions unchanged for one aircraft at a
time (:mod:`gffsim._numba`); NumPy runs the same source over a whole batch at once, with states
as tuples of arrays. The two paths so give the same numbers, to rounding.

Layouts
-------
- A state ``z`` is indexable as ``z[0] .. z[5]``: airspeed V [m/s], alpha [rad], theta [rad],
  pitch rate q [rad/s], altitude h [m], distance x [m] (the :class:`~gffsim.dynamics.State`
  order).
- The parameters ``p`` are indexable as ``p[P_MASS] ..`` (:data:`PARAMETER_LAYOUT`): one row of
  :func:`kernel_parameters` for one aircraft, or its transpose (``p[k]`` an array over aircraft).
- The air-relative flow ``air`` is ``(V_air [m/s], alpha_air [rad], cos alpha_air,
  sin alpha_air, cos alpha, sin alpha)`` (the last two of the inertial alpha), from
  :func:`air_relative`, or ``(V, alpha, cos alpha, sin alpha, cos alpha, sin alpha)`` in still
  air. It is computed once per evaluation and shared by the forces, the observations and the
  stop events.

Sources: COB-2021-1010 eqs 9-19, with eq 10's thrust term of the corrected sign
``-F_T sin(alpha)`` (Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed.,
eq 2.5-5); the forces are resolved in body axes and projected on the axes of the inertial
velocity, which gives eqs 9 and 10 exactly in still air and the air-relative forces in wind.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from gffsim.actuators import servo_rate
from gffsim.atmosphere import GRAVITY_MPS2, _density_expansion
from gffsim.dynamics.tables import pack, tabulated
from gffsim.propulsion import fuel_flow, spool_rate

if TYPE_CHECKING:
    from gffsim.aircraft.model import Aircraft

__all__ = [
    "OUTPUT_NAMES",
    "OUTPUT_UNITS",
    "PARAMETER_LAYOUT",
    "STOP_REASONS",
    "VEHICLE_STATES",
    "air_relative",
    "applied",
    "coefficients",
    "kernel_parameters",
    "limit_margins",
    "local_density",
    "observe",
    "observe_from_loads",
    "parameter_values",
    "rigid_rates",
    "rigid_rates_from_loads",
    "rk4_step",
    "rk4_step_from",
    "vehicle_rates",
    "vehicle_rates_loads",
]

# the kernel's parameter vector: Aircraft attribute (or property) of each entry
PARAMETER_LAYOUT: tuple[str, ...] = (
    "mass_kg",
    "inertia_yy_kgm2",
    "mean_chord_m",
    "wing_area_m2",
    "induced_drag_factor",
    "cd0",
    "cl0",
    "cl_alpha_per_rad",
    "cm0",
    "cm_alpha_per_rad",
    "cm_q_per_rad",
    "cm_delta_e_per_rad",
    "thrust_offset_z_m",
    "alpha_min_rad",
    "alpha_max_rad",
    "elevator_min_rad",
    "elevator_max_rad",
    "thrust_idle_N",
    "thrust_max_N",
    "actuator.time_constant_s",
    "actuator.rate_limit_radps",
    "engine.spool_up_time_constant_s",
    "engine.spool_down_time_constant_s",
    "engine.thrust_rate_limit_Nps",
    "engine.fuel_flow_idle_kgps",
    "engine.fuel_flow_max_kgps",
    "engine.fuel_capacity_kg",
)
(
    P_MASS,
    P_INERTIA,
    P_CHORD,
    P_AREA,
    P_INDUCED,
    P_CD0,
    P_CL0,
    P_CL_ALPHA,
    P_CM0,
    P_CM_ALPHA,
    P_CM_Q,
    P_CM_DE,
    P_THRUST_Z,
    P_ALPHA_MIN,
    P_ALPHA_MAX,
    P_ELEVATOR_MIN,
    P_ELEVATOR_MAX,
    P_THRUST_IDLE,
    P_THRUST_MAX,
    P_SERVO_TAU,
    P_SERVO_RATE,
    P_SPOOL_UP,
    P_SPOOL_DOWN,
    P_SPOOL_RATE,
    P_FUEL_IDLE,
    P_FUEL_MAX,
    P_FUEL_CAPACITY,
) = range(len(PARAMETER_LAYOUT))
P_TABLES = len(PARAMETER_LAYOUT)
"""Where the block of tabulated coefficients starts (:mod:`gffsim.dynamics.tables`): its
first entry is the number of alpha knots, 0 for a linear-derivative aircraft."""
VEHICLE_STATES = 9
"""The vehicle state: the six rigid-body states, the servo's elevator position [rad], the
spool's thrust [N] and the fuel burned [kg]. Without a servo, an engine or fuel burn, those
three have zero rate and the commands act directly."""

OUTPUT_NAMES: tuple[str, ...] = (
    "airspeed_mps",
    "alpha_rad",
    "theta_rad",
    "pitch_rate_radps",
    "altitude_m",
    "nz_g",
    "ax_mps2",
    "az_mps2",
    "pitch_accel_radps2",
    "gamma_rad",
    "air_airspeed_mps",
    "air_alpha_rad",
)
"""The outputs y = h(t, x, u, theta) of :func:`observe`, in order."""
OUTPUT_UNITS: tuple[str, ...] = (
    "m/s",
    "rad",
    "rad",
    "rad/s",
    "m",
    "g",
    "m/s^2",
    "m/s^2",
    "rad/s^2",
    "rad",
    "m/s",
    "rad",
)

STOP_REASONS: tuple[str, ...] = (
    "completed",
    "ground contact",
    "alpha above the model's validity range",
    "alpha below the model's validity range",
    "airspeed collapsed",
    "fuel exhausted",
)
"""Stop codes of the integrator: index 0 is a completed run, 1-4 the limits of
:func:`limit_margins` in its order."""

GROUND_TOLERANCE_M = 1e-6  # a run may start exactly on the ground (trim at 0 m)
ALPHA_TOLERANCE_RAD = 1e-9  # or exactly on an alpha limit


def kernel_parameters(aircraft: Aircraft) -> NDArray[np.float64]:
    """The kernel's parameter rows of an aircraft or a stacked batch, shape ``(N, P)``.

    The first 27 columns are :data:`PARAMETER_LAYOUT`; the rest, from :data:`P_TABLES`, is the
    block of tabulated coefficients (:func:`gffsim.dynamics.tables.pack`; 6 entries for an
    aircraft without tables), the same in every row.

    Parameters
    ----------
    aircraft
        One aircraft (N = 1) or a batch from :func:`gffsim.aircraft.stack_aircraft`.

    Returns
    -------
    numpy.ndarray
        One row per aircraft in :data:`PARAMETER_LAYOUT` order, SI units and radians.
    """
    columns = [
        np.atleast_1d(np.asarray(value, dtype=float)) for value in parameter_values(aircraft)
    ]
    count = max(c.size for c in columns)
    return np.column_stack([np.broadcast_to(c, (count,)) for c in columns])


def parameter_values(aircraft: Aircraft) -> list[Any]:
    """The values of :data:`PARAMETER_LAYOUT` for an aircraft (floats or arrays), then the
    block of tabulated coefficients from :data:`P_TABLES` (floats).

    The servo's and engine's figures are NaN for an aircraft without them (never read then).

    Parameters
    ----------
    aircraft
        One aircraft or a stacked batch.

    Returns
    -------
    list
        One value per entry of the layout, SI units and radians.
    """
    values = []
    for name in PARAMETER_LAYOUT:
        owner, _, field = name.rpartition(".")
        if owner:
            part = getattr(aircraft, owner)
            values.append(math.nan if part is None else getattr(part, field))
        elif hasattr(aircraft.aero, name):
            values.append(getattr(aircraft.aero, name))
        else:
            values.append(getattr(aircraft, name))
    values.extend(float(v) for v in pack(aircraft.aero_tables))
    return values


def air_relative(airspeed_mps: Any, alpha_rad: Any, gust_u_mps: Any, gust_w_mps: Any) -> Any:
    """The air-relative flow ``(V_air, alpha_air, cos alpha_air, sin alpha_air)``.

    The air mass moves at (u_g, w_g) along body x and z (down); the aircraft's velocity in body
    axes is (V cos alpha, V sin alpha), so the flow the wing meets is (u - u_g, w - w_g).

    Parameters
    ----------
    airspeed_mps, alpha_rad
        Inertial speed V [m/s] and angle of attack alpha [rad] (the states).
    gust_u_mps, gust_w_mps
        Air-mass velocity along body x and z [m/s].

    Returns
    -------
    tuple
        V_air [m/s], alpha_air [rad], cos and sin of alpha_air [-], cos and sin of alpha [-].
    """
    return _air_relative_from(
        airspeed_mps, np.cos(alpha_rad), np.sin(alpha_rad), gust_u_mps, gust_w_mps
    )


def _air_relative_from(
    airspeed_mps: Any, cos_alpha: Any, sin_alpha: Any, gust_u_mps: Any, gust_w_mps: Any
) -> Any:
    """:func:`air_relative` from the cosine and sine of the inertial alpha."""
    u_air = airspeed_mps * cos_alpha - gust_u_mps
    w_air = airspeed_mps * sin_alpha - gust_w_mps
    speed = np.sqrt(u_air * u_air + w_air * w_air)
    return speed, np.arctan2(w_air, u_air), u_air / speed, w_air / speed, cos_alpha, sin_alpha


def still_air(airspeed_mps: Any, alpha_rad: Any) -> Any:
    """The air-relative flow in still air: ``(V, alpha, cos alpha, sin alpha, cos alpha,
    sin alpha)``."""
    cos_alpha, sin_alpha = np.cos(alpha_rad), np.sin(alpha_rad)
    return airspeed_mps, alpha_rad, cos_alpha, sin_alpha, cos_alpha, sin_alpha


def body_loads(
    z: Any, air: Any, elevator_rad: Any, thrust_N: Any, density_kgpm3: Any, p: Any
) -> Any:
    """Force along body x and z [N] (aerodynamic plus thrust) and pitching moment [N m].

    C_L = C_L0 + C_La alpha_air (eq 18); C_D = C_D0 + k C_L^2 (eq 17);
    C_m = C_m0 + C_ma alpha_air + C_mde delta_e + C_mq q c / (2 V_air) (eqs 19 and 16);
    q_bar = rho V_air^2 / 2 (eq 15); the moment adds F_T Z_E (eq 12). Lift and drag act normal
    and opposite to the air-relative velocity.
    """
    air_speed, air_alpha, cos_air, sin_air = air[0], air[1], air[2], air[3]
    qs = 0.5 * density_kgpm3 * air_speed * air_speed * p[P_AREA]  # eq 15
    cl, cd, cm_static = coefficients(air_alpha, elevator_rad, p)
    cm = cm_static + 0.5 * p[P_CHORD] * p[P_CM_Q] * z[3] / air_speed  # D of eq 16 folded in
    lift, drag = qs * cl, qs * cd
    force_x = thrust_N + lift * sin_air - drag * cos_air
    force_z = -lift * cos_air - drag * sin_air
    moment = qs * p[P_CHORD] * cm + thrust_N * p[P_THRUST_Z]  # eq 12
    return force_x, force_z, moment


def _linear_coefficients(alpha_rad: Any, elevator_rad: Any, p: Any) -> Any:
    """C_L (eq 18), C_D (eq 17) and C_m without pitch damping (eq 19) of the derivatives."""
    cl = p[P_CL0] + p[P_CL_ALPHA] * alpha_rad  # eq 18
    cd = p[P_CD0] + p[P_INDUCED] * cl * cl  # eq 17
    cm = p[P_CM0] + p[P_CM_ALPHA] * alpha_rad + p[P_CM_DE] * elevator_rad  # eq 19
    return cl, cd, cm


def coefficients(alpha_rad: Any, elevator_rad: Any, p: Any) -> Any:
    """C_L, C_D and C_m without the pitch damping, from the derivatives or the tables.

    A tabulated coefficient replaces its linear expression: C_L that of eq 18, C_D the polar of
    eq 17 (which otherwise uses the tabulated C_L), C_m(alpha) C_m0 + C_m_alpha alpha (the
    elevator term stays), C_m(alpha, delta_e) the whole of eq 19 but the damping. This is the
    NumPy form; numba compiles :func:`_coefficients_one` in its place.

    Parameters
    ----------
    alpha_rad
        Air-relative angle of attack [rad].
    elevator_rad
        Elevator deflection [rad].
    p
        Parameters with the table block (:func:`kernel_parameters`), in any layout the NumPy
        path uses (a row, its transpose over aircraft, or a tuple).

    Returns
    -------
    tuple
        C_L, C_D, C_m [-].
    """
    cl, cd, cm = _linear_coefficients(alpha_rad, elevator_rad, p)
    if float(np.ravel(p[P_TABLES])[0]) == 0.0:
        return cl, cd, cm
    block = np.asarray(p[P_TABLES:], dtype=float)
    if block.ndim == 2:  # the transposed rows of a batch: the block is the same in each
        block = block[:, 0]
    return _tabulated_coefficients(cl, cm, block, alpha_rad, elevator_rad, p)


def _coefficients_one(alpha_rad: Any, elevator_rad: Any, p: Any) -> Any:
    """:func:`coefficients` for one aircraft (a parameter row), as numba compiles it."""
    cl, cd, cm = _linear_coefficients(alpha_rad, elevator_rad, p)
    if p[P_TABLES] == 0.0:
        return cl, cd, cm
    return _tabulated_coefficients(cl, cm, p[P_TABLES:], alpha_rad, elevator_rad, p)


def _tabulated_coefficients(
    cl: Any, cm: Any, block: Any, alpha_rad: Any, elevator_rad: Any, p: Any
) -> Any:
    """C_L, C_D and C_m with the tables' in place of the linear ``cl`` and ``cm`` they replace
    (both paths: ``block`` is the table block, 1-D)."""
    has_lift, cl_table, has_drag, cd_table, has_moment, cm_table = tabulated(
        block, alpha_rad, elevator_rad
    )
    if has_lift > 0.0:
        cl = cl_table
    cd = cd_table if has_drag > 0.0 else p[P_CD0] + p[P_INDUCED] * cl * cl  # eq 17, table's C_L
    if has_moment == 1.0:
        cm = cm_table + p[P_CM_DE] * elevator_rad
    elif has_moment == 2.0:
        cm = cm_table
    return cl, cd, cm


def rigid_rates(
    z: Any, air: Any, elevator_rad: Any, thrust_N: Any, mass_kg: Any, density_kgpm3: Any, p: Any
) -> Any:
    """State derivatives of COB-2021-1010 eqs 9-14, as a tuple of six.

    The body-axis force is projected on the axes of the inertial velocity: along it for eq 9,
    normal to it for eq 10, whose thrust term so has the corrected sign -F_T sin(alpha).

    Parameters
    ----------
    z
        State (see the module documentation).
    air
        Air-relative flow from :func:`air_relative` or :func:`still_air`.
    elevator_rad, thrust_N
        Elevator deflection [rad] and thrust [N] acting on the airframe.
    mass_kg
        Mass [kg].
    density_kgpm3
        Air density at the state's altitude [kg/m^3].
    p
        Parameters in :data:`PARAMETER_LAYOUT`.

    Returns
    -------
    tuple
        dV/dt [m/s^2], dalpha/dt [rad/s], dtheta/dt [rad/s], dq/dt [rad/s^2], dh/dt [m/s],
        dx/dt [m/s].
    """
    loads = body_loads(z, air, elevator_rad, thrust_N, density_kgpm3, p)
    return rigid_rates_from_loads(z, air, loads, mass_kg, p)


def rigid_rates_from_loads(z: Any, air: Any, loads: Any, mass_kg: Any, p: Any) -> Any:
    """:func:`rigid_rates` from the loads of :func:`body_loads` ``(F_x, F_z, M)`` [N, N m].

    Parameters
    ----------
    z, air, mass_kg, p
        As for :func:`rigid_rates`.
    loads
        Force along body x and z [N] and pitching moment [N m].

    Returns
    -------
    tuple
        The six derivatives of :func:`rigid_rates`.
    """
    gamma = z[2] - z[1]
    return _rigid_rates_with(z, air, loads, mass_kg, p, np.cos(gamma), np.sin(gamma))


def _rigid_rates_with(
    z: Any, air: Any, loads: Any, mass_kg: Any, p: Any, cos_gamma: Any, sin_gamma: Any
) -> Any:
    """:func:`rigid_rates_from_loads` given the cosine and sine of gamma = theta - alpha."""
    airspeed, pitch_rate = z[0], z[3]
    force_x, force_z, moment = loads[0], loads[1], loads[2]
    cos_alpha, sin_alpha = air[4], air[5]  # of the inertial alpha, from flow()
    along = force_x * cos_alpha + force_z * sin_alpha  # thrust cos(alpha) - drag, still air
    normal = force_z * cos_alpha - force_x * sin_alpha  # -thrust sin(alpha) - lift, still air
    return (
        along / mass_kg - GRAVITY_MPS2 * sin_gamma,  # eq 9
        pitch_rate + (normal / mass_kg + GRAVITY_MPS2 * cos_gamma) / airspeed,  # eq 10
        pitch_rate,  # eq 11
        moment / p[P_INERTIA],  # eq 12
        airspeed * sin_gamma,  # eq 13
        airspeed * cos_gamma,  # eq 14
    )


def observe(
    z: Any, air: Any, elevator_rad: Any, thrust_N: Any, mass_kg: Any, density_kgpm3: Any, p: Any
) -> Any:
    """The outputs y = h(t, x, u, theta) of :data:`OUTPUT_NAMES`, as a tuple of twelve.

    a_x and a_z are the specific force along body x and z (what body-axis accelerometers at the
    centre of gravity read) [m/s^2]; n_z = -a_z / g [g]; the pitch acceleration is eq 12.

    Parameters
    ----------
    z, air, elevator_rad, thrust_N, mass_kg, density_kgpm3, p
        As for :func:`rigid_rates`.

    Returns
    -------
    tuple
        V, alpha, theta, q, h, n_z, a_x, a_z, qdot, gamma, V_air, alpha_air (units of
        :data:`OUTPUT_UNITS`).
    """
    loads = body_loads(z, air, elevator_rad, thrust_N, density_kgpm3, p)
    return observe_from_loads(z, air, loads, mass_kg, p)


def observe_from_loads(z: Any, air: Any, loads: Any, mass_kg: Any, p: Any) -> Any:
    """:func:`observe` from the loads of :func:`body_loads` ``(F_x, F_z, M)`` [N, N m].

    Parameters
    ----------
    z, air, mass_kg, p
        As for :func:`rigid_rates`.
    loads
        Force along body x and z [N] and pitching moment [N m].

    Returns
    -------
    tuple
        The twelve outputs of :func:`observe`.
    """
    force_x, force_z, moment = loads[0], loads[1], loads[2]
    accel_z = force_z / mass_kg
    return (
        z[0],
        z[1],
        z[2],
        z[3],
        z[4],
        -accel_z / GRAVITY_MPS2,
        force_x / mass_kg,
        accel_z,
        moment / p[P_INERTIA],
        z[2] - z[1],
        air[0],
        air[1],
    )


def limit_margins(
    z: Any, air: Any, ground_m: Any, min_airspeed_mps: Any, burn_fuel: bool, p: Any
) -> Any:
    """Distance to each stop limit, positive while the flight may go on (order of STOP_REASONS).

    Ground contact (altitude), alpha above and below the model's validity range and the
    airspeed floor; alpha and airspeed are the air-relative values the aerodynamics see. A run
    may start exactly on a limit (small tolerances).

    Parameters
    ----------
    z
        State (see the module documentation).
    air
        Air-relative flow from :func:`flow`.
    ground_m
        Ground altitude [m].
    min_airspeed_mps
        Airspeed floor [m/s].
    burn_fuel
        True when fuel burns (the fifth margin is then the fuel left; else it is 1).
    p
        Parameters in :data:`PARAMETER_LAYOUT`.

    Returns
    -------
    tuple
        Altitude above the ground [m], alpha below its maximum and above its minimum [rad],
        airspeed above the floor [m/s], fuel left [kg].
    """
    fuel_left = 1.0
    if burn_fuel:
        fuel_left = p[P_FUEL_CAPACITY] - z[8]
    return (
        z[4] - ground_m + GROUND_TOLERANCE_M,
        p[P_ALPHA_MAX] + ALPHA_TOLERANCE_RAD - air[1],
        air[1] - (p[P_ALPHA_MIN] - ALPHA_TOLERANCE_RAD),
        air[0] - min_airspeed_mps,
        fuel_left,
    )


def flow(z: Any, gust_u_mps: Any, gust_w_mps: Any, windy: bool) -> Any:
    """The air-relative flow at a state: :func:`air_relative`, or :func:`still_air` if calm."""
    if windy:
        return air_relative(z[0], z[1], gust_u_mps, gust_w_mps)
    return still_air(z[0], z[1])


# reciprocal factorials of the series in _turned
_INV_6, _INV_24, _INV_120, _INV_720 = 1.0 / 6.0, 1.0 / 24.0, 1.0 / 120.0, 1.0 / 720.0
_INV_5040, _INV_40320, _INV_362880 = 1.0 / 5040.0, 1.0 / 40320.0, 1.0 / 362880.0


def angles(z: Any) -> Any:
    """``(cos alpha, sin alpha, cos gamma, sin gamma)`` of a state, gamma = theta - alpha."""
    gamma = z[2] - z[1]
    return np.cos(z[1]), np.sin(z[1]), np.cos(gamma), np.sin(gamma)


def _turned(cos_a: Any, sin_a: Any, delta: Any) -> Any:
    """cos and sin of a + delta from those of a, by the angle-addition formulas with the Taylor
    series of cos(delta) to delta^8 and sin(delta) to delta^9 (Horner form, multiplications
    only). The first terms left out, delta^10/10! and delta^11/11!, are below 1e-16 for
    |delta| < 0.06 rad (3e-14 at 0.2 rad); an RK4 stage of 10 ms turns alpha or gamma by a few
    milliradians."""
    d2 = delta * delta
    cos_d = 1.0 - d2 * (0.5 - d2 * (_INV_24 - d2 * (_INV_720 - d2 * _INV_40320)))
    sin_d = delta * (1.0 - d2 * (_INV_6 - d2 * (_INV_120 - d2 * (_INV_5040 - d2 * _INV_362880))))
    return cos_a * cos_d - sin_a * sin_d, sin_a * cos_d + cos_a * sin_d


def angles_near(z: Any, z_ref: Any, trig_ref: Any) -> Any:
    """:func:`angles` of ``z`` from those of a nearby state ``z_ref`` (``trig_ref``), without
    evaluating a trigonometric function: the RK4 stages turn alpha and gamma by small angles
    from the step's start (:func:`_turned`). Agrees with :func:`angles` to a few units in the
    last place."""
    cos_alpha, sin_alpha = _turned(trig_ref[0], trig_ref[1], z[1] - z_ref[1])
    cos_gamma, sin_gamma = _turned(trig_ref[2], trig_ref[3], (z[2] - z[1]) - (z_ref[2] - z_ref[1]))
    return cos_alpha, sin_alpha, cos_gamma, sin_gamma


def _flow_with(z: Any, trig: Any, gust_u_mps: Any, gust_w_mps: Any, windy: bool) -> Any:
    """:func:`flow` given the state's :func:`angles`."""
    if windy:
        return _air_relative_from(z[0], trig[0], trig[1], gust_u_mps, gust_w_mps)
    return z[0], z[1], trig[0], trig[1], trig[0], trig[1]


def _shifted(z: Any, scale: Any, k: Any) -> Any:
    """z + scale * k, element by element, for nine-element tuples."""
    return (
        z[0] + scale * k[0],
        z[1] + scale * k[1],
        z[2] + scale * k[2],
        z[3] + scale * k[3],
        z[4] + scale * k[4],
        z[5] + scale * k[5],
        z[6] + scale * k[6],
        z[7] + scale * k[7],
        z[8] + scale * k[8],
    )


def applied(z: Any, elevator_command: Any, power_command: Any, servo: bool, engine: bool) -> Any:
    """Elevator [rad] and thrust [N] acting on the airframe: the servo's position and the
    spool's thrust when they are flown, else the commands themselves.

    Parameters
    ----------
    z
        Vehicle state (:data:`VEHICLE_STATES` entries).
    elevator_command
        Elevator command [rad].
    power_command
        Thrust [N] without an engine, throttle [-] with one.
    servo, engine
        Which subsystems are flown.

    Returns
    -------
    tuple
        Elevator [rad], thrust [N].
    """
    elevator = z[6] if servo else elevator_command
    thrust = z[7] if engine else power_command
    return elevator, thrust


def vehicle_rates(
    z: Any,
    air: Any,
    elevator_command: Any,
    power_command: Any,
    density_kgpm3: Any,
    servo: bool,
    engine: bool,
    burn_fuel: bool,
    p: Any,
) -> Any:
    """Derivatives of the vehicle state: the rigid body, the servo, the spool and the fuel.

    The servo is a first-order lag to the command clipped to the elevator limits, its rate
    clipped to the rate limit; the spool a first-order lag (spool-up or spool-down time
    constant by the sign of the error) to T_idle + clip(throttle, 0, 1) (T_max - T_idle), its
    rate clipped; fuel flows linearly in thrust between the idle and maximum figures, and the
    mass falls by the fuel burned.

    Parameters
    ----------
    z
        Vehicle state (:data:`VEHICLE_STATES` entries).
    air
        Air-relative flow from :func:`flow`.
    elevator_command, power_command
        Elevator command [rad]; thrust [N], or throttle [-] with an engine.
    density_kgpm3
        Air density at the altitude [kg/m^3].
    servo, engine, burn_fuel
        Which subsystems are flown.
    p
        Parameters in :data:`PARAMETER_LAYOUT`.

    Returns
    -------
    tuple
        Nine derivatives: the six of :func:`rigid_rates`, then [rad/s], [N/s], [kg/s].
    """
    return vehicle_rates_loads(
        z, air, elevator_command, power_command, density_kgpm3, servo, engine, burn_fuel, p
    )[0]


def vehicle_rates_loads(
    z: Any,
    air: Any,
    elevator_command: Any,
    power_command: Any,
    density_kgpm3: Any,
    servo: bool,
    engine: bool,
    burn_fuel: bool,
    p: Any,
) -> Any:
    """:func:`vehicle_rates` and the loads behind them, ``(rates, (F_x, F_z, M))``.

    The loads give the outputs at the same state without evaluating them again
    (:func:`observe_from_loads`): the batch observes each step end from the next step's first
    stage.

    Parameters
    ----------
    z, air, elevator_command, power_command, density_kgpm3, servo, engine, burn_fuel, p
        As for :func:`vehicle_rates`.

    Returns
    -------
    tuple
        The nine derivatives of :func:`vehicle_rates`, and the loads [N, N, N m].
    """
    gamma = z[2] - z[1]
    return _vehicle_rates_with(
        z,
        air,
        np.cos(gamma),
        np.sin(gamma),
        elevator_command,
        power_command,
        density_kgpm3,
        servo,
        engine,
        burn_fuel,
        p,
    )


def _vehicle_rates_with(
    z: Any,
    air: Any,
    cos_gamma: Any,
    sin_gamma: Any,
    elevator_command: Any,
    power_command: Any,
    density_kgpm3: Any,
    servo: bool,
    engine: bool,
    burn_fuel: bool,
    p: Any,
) -> Any:
    """:func:`vehicle_rates_loads` given the cosine and sine of gamma = theta - alpha."""
    elevator, thrust = applied(z, elevator_command, power_command, servo, engine)
    loads = body_loads(z, air, elevator, thrust, density_kgpm3, p)
    rigid = _rigid_rates_with(z, air, loads, p[P_MASS] - z[8], p, cos_gamma, sin_gamma)
    surface_rate = 0.0 * z[6]
    if servo:
        surface_rate = servo_rate(
            z[6],
            elevator_command,
            p[P_ELEVATOR_MIN],
            p[P_ELEVATOR_MAX],
            p[P_SERVO_TAU],
            p[P_SERVO_RATE],
        )
    thrust_rate = 0.0 * z[7]
    fuel_rate = 0.0 * z[8]
    if engine:
        thrust_rate = spool_rate(
            z[7],
            power_command,
            p[P_THRUST_IDLE],
            p[P_THRUST_MAX],
            p[P_SPOOL_UP],
            p[P_SPOOL_DOWN],
            p[P_SPOOL_RATE],
        )
        if burn_fuel:
            fuel_rate = fuel_flow(
                z[7], p[P_THRUST_IDLE], p[P_THRUST_MAX], p[P_FUEL_IDLE], p[P_FUEL_MAX]
            )
    return (
        rigid[0],
        rigid[1],
        rigid[2],
        rigid[3],
        rigid[4],
        rigid[5],
        surface_rate,
        thrust_rate,
        fuel_rate,
    ), loads


def rk4_step(
    z: Any,
    step_s: Any,
    elevator: Any,
    power: Any,
    gust_u: Any,
    gust_w: Any,
    windy: bool,
    vehicle: Any,
    density: Any,
    p: Any,
) -> Any:
    """One classical fourth-order Runge-Kutta step of the vehicle.

    Parameters
    ----------
    z
        Vehicle state at the step's start (:data:`VEHICLE_STATES` entries).
    step_s
        Step length h [s].
    elevator, power
        Elevator command [rad] and thrust [N] (or throttle [-] with an engine) at the step's
        start, middle, and just before its end (three equal values for a held input).
    gust_u, gust_w
        Air-mass velocity along body x and z [m/s] at the step's start, middle and end.
    windy
        False for still air (the gusts are then not read).
    vehicle
        ``(servo, engine, burn_fuel)``: which subsystems are flown.
    density
        ``gffsim.atmosphere._density_expansion`` at the step's start altitude: the density
        [kg/m^3] and the derivatives of its logarithm [1/m, 1/m^2], from which each stage's
        density follows (to 4e-16 over a 10 ms step) without evaluating the atmosphere again.
    p
        Parameters in :data:`PARAMETER_LAYOUT`.

    Returns
    -------
    tuple
        The new state and the four stage derivatives ``(z_new, k1, k2, k3, k4)``.
    """
    servo, engine, burn = vehicle[0], vehicle[1], vehicle[2]
    k1 = vehicle_rates(
        z,
        flow(z, gust_u[0], gust_w[0], windy),
        elevator[0],
        power[0],
        density[0],
        servo,
        engine,
        burn,
        p,
    )
    return rk4_step_from(z, k1, step_s, elevator, power, gust_u, gust_w, windy, vehicle, density, p)


def rk4_step_from(
    z: Any,
    k1: Any,
    step_s: Any,
    elevator: Any,
    power: Any,
    gust_u: Any,
    gust_w: Any,
    windy: bool,
    vehicle: Any,
    density: Any,
    p: Any,
) -> Any:
    """:func:`rk4_step` with its first stage ``k1`` already evaluated (at ``z``, with the
    step's first inputs), so a loop that evaluated it at the previous step's end does not do
    it twice.

    Parameters
    ----------
    z, step_s, elevator, power, gust_u, gust_w, windy, vehicle, density, p
        As for :func:`rk4_step`.
    k1
        :func:`vehicle_rates` at ``z`` with ``elevator[0]``, ``power[0]`` and the gusts there.

    Returns
    -------
    tuple
        As :func:`rk4_step`.
    """
    servo, engine, burn = vehicle[0], vehicle[1], vehicle[2]
    half = 0.5 * step_s
    rho, first, second = density[0], density[1], density[2]
    curve = 0.5 * (first * first + second)
    # the three stages are written out: a shared stage function, called three times, made the
    # compiled batch 20-50 % slower per step (measured; numba passes the tuples through a call)
    # stages 2-4 turn alpha and gamma by small angles from the start: their cosines and sines
    # follow by angle addition (angles_near), 12 of a step's 16 trigonometric calls saved
    trig = angles(z)
    z2 = _shifted(z, half, k1)
    rise = z2[4] - z[4]
    trig2 = angles_near(z2, z, trig)
    k2 = _vehicle_rates_with(
        z2,
        _flow_with(z2, trig2, gust_u[1], gust_w[1], windy),
        trig2[2],
        trig2[3],
        elevator[1],
        power[1],
        rho * (1.0 + rise * (first + curve * rise)),
        servo,
        engine,
        burn,
        p,
    )[0]
    z3 = _shifted(z, half, k2)
    rise = z3[4] - z[4]
    trig3 = angles_near(z3, z, trig)
    k3 = _vehicle_rates_with(
        z3,
        _flow_with(z3, trig3, gust_u[1], gust_w[1], windy),
        trig3[2],
        trig3[3],
        elevator[1],
        power[1],
        rho * (1.0 + rise * (first + curve * rise)),
        servo,
        engine,
        burn,
        p,
    )[0]
    z4 = _shifted(z, step_s, k3)
    rise = z4[4] - z[4]
    trig4 = angles_near(z4, z, trig)
    k4 = _vehicle_rates_with(
        z4,
        _flow_with(z4, trig4, gust_u[2], gust_w[2], windy),
        trig4[2],
        trig4[3],
        elevator[2],
        power[2],
        rho * (1.0 + rise * (first + curve * rise)),
        servo,
        engine,
        burn,
        p,
    )[0]
    sixth = step_s / 6.0
    z_new = (
        z[0] + sixth * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0]),
        z[1] + sixth * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1]),
        z[2] + sixth * (k1[2] + 2.0 * (k2[2] + k3[2]) + k4[2]),
        z[3] + sixth * (k1[3] + 2.0 * (k2[3] + k3[3]) + k4[3]),
        z[4] + sixth * (k1[4] + 2.0 * (k2[4] + k3[4]) + k4[4]),
        z[5] + sixth * (k1[5] + 2.0 * (k2[5] + k3[5]) + k4[5]),
        z[6] + sixth * (k1[6] + 2.0 * (k2[6] + k3[6]) + k4[6]),
        z[7] + sixth * (k1[7] + 2.0 * (k2[7] + k3[7]) + k4[7]),
        z[8] + sixth * (k1[8] + 2.0 * (k2[8] + k3[8]) + k4[8]),
    )
    return z_new, k1, k2, k3, k4


def local_density(altitude_m: Any) -> Any:
    """The atmosphere at an altitude as the RK4 step needs it (see :func:`rk4_step`).

    Parameters
    ----------
    altitude_m
        Geometric altitude [m], a float or an array.

    Returns
    -------
    tuple
        Density [kg/m^3], d ln(rho)/dh [1/m], d2 ln(rho)/dh2 [1/m^2].
    """
    return _density_expansion(altitude_m)
