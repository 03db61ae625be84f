"""Longitudinal rigid-body equations of motion, COB-2021-1010 eqs 9-14 (with eq 10 corrected).

State layout (:class:`State`), shape ``(..., 6)``:
airspeed V [m/s], alpha [rad], theta [rad], pitch rate q [rad/s], altitude h [m],
horizontal distance x [m].
Input layout (:class:`Input`), shape ``(..., 2)``: elevator [rad], thrust [N].

The paper (COB-2021-1010) prints eq 10 with ``+ F_T sin(alpha)``. Thrust along body x has a
component ``F_T sin(alpha)`` along the lift direction, so it *adds* to lift and reduces the
alpha rate; the correct sign is ``- F_T sin(alpha)`` (Stevens, Lewis & Johnson, *Aircraft
Control and Simulation*, 3rd ed., eq 2.5-5 reduced to the vertical plane).
"""

from __future__ import annotations

from enum import IntEnum
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.aircraft.model import Aircraft
from gffsim.atmosphere import _density
from gffsim.dynamics.kernel import (
    OUTPUT_NAMES,
    P_MASS,
    flow,
    observe,
    parameter_values,
    rigid_rates,
)

__all__ = [
    "INPUT_NAMES",
    "INPUT_UNITS",
    "STATE_NAMES",
    "STATE_UNITS",
    "Input",
    "State",
    "flight_path_angle_rad",
    "kernel_row",
    "longitudinal_derivatives",
    "normal_load_factor",
    "observations",
]


class State(IntEnum):
    """Index of each state in the last axis of a state array."""

    AIRSPEED = 0
    ALPHA = 1
    THETA = 2
    PITCH_RATE = 3
    ALTITUDE = 4
    DISTANCE = 5


class Input(IntEnum):
    """Index of each input in the last axis of an input array."""

    ELEVATOR = 0
    THRUST = 1


STATE_NAMES: tuple[str, ...] = (
    "airspeed_mps",
    "alpha_rad",
    "theta_rad",
    "pitch_rate_radps",
    "altitude_m",
    "distance_m",
)
STATE_UNITS: tuple[str, ...] = ("m/s", "rad", "rad", "rad/s", "m", "m")
INPUT_NAMES: tuple[str, ...] = ("elevator_rad", "thrust_N")
INPUT_UNITS: tuple[str, ...] = ("rad", "N")


def flight_path_angle_rad(state: ArrayLike) -> NDArray[np.float64]:
    """Flight-path angle gamma = theta - alpha [rad] (COB-2021-1010 §4).

    Parameters
    ----------
    state
        States shaped ``(..., 6)`` in the :class:`State` layout [SI, rad].

    Returns
    -------
    numpy.ndarray
        gamma [rad], shaped ``(...)``.
    """
    x = np.asarray(state, dtype=float)
    return x[..., State.THETA] - x[..., State.ALPHA]


def _kernel_inputs(
    x: ArrayLike,
    u: ArrayLike,
    aircraft: Aircraft,
    gust_u_mps: ArrayLike | None,
    gust_w_mps: ArrayLike | None,
    mass_kg: ArrayLike | None,
) -> tuple[Any, Any, Any, Any, Any, Any]:
    """State, air-relative flow, elevator, thrust, mass and parameters in kernel form."""
    x = np.asarray(x, dtype=float)
    u = np.asarray(u, dtype=float)
    # [()] turns the 0-d arrays of a single state into floats (much quicker arithmetic)
    z = tuple(x[..., j][()] for j in range(len(State)))
    p = kernel_row(aircraft)
    windy = gust_u_mps is not None or gust_w_mps is not None
    gust_u = _numeric(0.0 if gust_u_mps is None else gust_u_mps)
    gust_w = _numeric(0.0 if gust_w_mps is None else gust_w_mps)
    air = flow(z, gust_u, gust_w, windy)
    mass = p[P_MASS] if mass_kg is None else _numeric(mass_kg)
    return z, air, u[..., Input.ELEVATOR][()], u[..., Input.THRUST][()], mass, p


def longitudinal_derivatives(
    t: float,
    x: ArrayLike,
    u: ArrayLike,
    aircraft: Aircraft,
    *,
    gust_u_mps: ArrayLike | None = None,
    gust_w_mps: ArrayLike | None = None,
    mass_kg: ArrayLike | None = None,
) -> NDArray[np.float64]:
    """State derivatives xdot = f(t, x, u, aircraft), COB-2021-1010 eqs 9-14.

    The equations are those the compiled integrator runs
    (:func:`gffsim.dynamics.kernel.rigid_rates`), evaluated here with NumPy.

    Parameters
    ----------
    t
        Time [s]; the equations are autonomous, it is accepted for the python-control shape.
    x
        States, shape ``(..., 6)`` in the :class:`State` layout [SI, rad].
    u
        Inputs, shape ``(..., 2)`` in the :class:`Input` layout: elevator [rad], thrust [N].
    aircraft
        The aircraft, or a batch of aircraft whose fields broadcast against ``x[..., 0]``.
    gust_u_mps, gust_w_mps
        Velocity of the air mass along body x and body z (down) [m/s], or None for still air.
        Aerodynamic forces then act on the air-relative velocity (u - u_g, w - w_g) and are
        projected on the axes of the inertial velocity; V and alpha stay inertial.
    mass_kg
        Mass [kg] in place of ``aircraft.mass_kg`` (for fuel burn), or None.

    Returns
    -------
    numpy.ndarray
        xdot, shape ``(..., 6)``: [m/s^2, rad/s, rad/s, rad/s^2, m/s, m/s].
    """
    z, air, elevator, thrust, mass, p = _kernel_inputs(
        x, u, aircraft, gust_u_mps, gust_w_mps, mass_kg
    )
    density = _density(z[State.ALTITUDE])
    return _stack_last(*rigid_rates(z, air, elevator, thrust, mass, density, p))


def observations(
    x: ArrayLike,
    u: ArrayLike,
    aircraft: Aircraft,
    *,
    gust_u_mps: ArrayLike | None = None,
    gust_w_mps: ArrayLike | None = None,
    mass_kg: ArrayLike | None = None,
) -> dict[str, NDArray[np.float64]]:
    """The observation model y = h(t, x, u, theta): every named output, by name.

    The outputs are :data:`gffsim.dynamics.kernel.OUTPUT_NAMES`: V, alpha, theta, q, h, n_z,
    a_x and a_z (specific force in body axes, what accelerometers at the centre of gravity
    read), the pitch acceleration, gamma, and the air-relative V and alpha. The same function
    gives the compiled integrator's reductions, so simulate, the sensors, the batch and
    identification all see one model. Sensors act on these true outputs afterwards.

    Parameters
    ----------
    x
        States, shape ``(..., 6)`` [SI, rad].
    u
        Inputs, shape ``(..., 2)``: elevator [rad], thrust [N] acting on the airframe.
    aircraft
        The aircraft (or a batch).
    gust_u_mps, gust_w_mps
        Air-mass velocity along body x and z [m/s], or None for still air.
    mass_kg
        Mass [kg] in place of ``aircraft.mass_kg``, or None.

    Returns
    -------
    dict
        Arrays of shape ``x.shape[:-1]``, keyed by output name (units in the name).
    """
    z, air, elevator, thrust, mass, p = _kernel_inputs(
        x, u, aircraft, gust_u_mps, gust_w_mps, mass_kg
    )
    density = _density(z[State.ALTITUDE])
    values = np.broadcast_arrays(*observe(z, air, elevator, thrust, mass, density, p))
    return {name: np.asarray(v, dtype=float) for name, v in zip(OUTPUT_NAMES, values, strict=True)}


def normal_load_factor(
    x: ArrayLike,
    u: ArrayLike,
    aircraft: Aircraft,
    *,
    gust_u_mps: ArrayLike | None = None,
    gust_w_mps: ArrayLike | None = None,
    mass_kg: ArrayLike | None = None,
) -> NDArray[np.float64]:
    """Normal load factor n_z = -a_z / g, what a body-z accelerometer reads, in g [-].

    The specific force along body z (down) is a_z = -(L cos a_air + D sin a_air) / m in still
    or moving air (thrust acts along body x); in steady level flight n_z = cos(theta).
    The ``nz_g`` output of :func:`observations`.

    Parameters
    ----------
    x
        States, shape ``(..., 6)`` [SI, rad].
    u
        Inputs, shape ``(..., 2)``: elevator [rad], thrust [N].
    aircraft
        The aircraft.
    gust_u_mps, gust_w_mps
        Air-mass velocity along body x and z [m/s], or None.
    mass_kg
        Mass [kg] in place of ``aircraft.mass_kg``, or None.

    Returns
    -------
    numpy.ndarray
        n_z [g], shape ``x.shape[:-1]``.
    """
    return observations(
        x, u, aircraft, gust_u_mps=gust_u_mps, gust_w_mps=gust_w_mps, mass_kg=mass_kg
    )["nz_g"]


def kernel_row(aircraft: Aircraft) -> tuple[Any, ...]:
    """The kernel's parameters of an aircraft as a tuple (floats, or arrays for a batch).

    Parameters
    ----------
    aircraft
        One aircraft or a stacked batch.

    Returns
    -------
    tuple
        The values of :data:`gffsim.dynamics.kernel.PARAMETER_LAYOUT`, in order.
    """
    return tuple(_numeric(value) for value in parameter_values(aircraft))


def _numeric(value: Any) -> Any:
    """A float stays a float (quick scalar arithmetic); anything else becomes an array."""
    if isinstance(value, float):
        return value
    if isinstance(value, int | np.floating | np.integer):
        return float(value)
    return np.asarray(value, dtype=float)


def _stack_last(*values: ArrayLike) -> NDArray[np.float64]:
    """Broadcast the values and stack them along a new last axis (quick for scalars)."""
    # one aircraft, one state (the integrator's case): every value is a float or np.float64
    if all(isinstance(v, float) for v in values):
        return np.array(values, dtype=float)
    return np.stack(np.broadcast_arrays(*values), axis=-1).astype(float, copy=False)
