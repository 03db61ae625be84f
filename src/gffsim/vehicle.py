"""The aircraft as flown in a flight-test rehearsal: rigid body plus optional engine spool,
elevator servo, fuel burn and wind, composed into one state vector.

State layout: the six rigid-body states of :class:`gffsim.dynamics.State`, then, when present,
the elevator position [rad] (servo), the thrust [N] (engine spool) and the fuel burned [kg].
Commands: the elevator command [rad], and thrust [N] (no engine) or throttle [-] (engine).
With nothing switched on the composition is exactly the rigid body of COB-2021-1010 eqs 9-14.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gffsim.actuators import Actuator
from gffsim.aircraft.model import Aircraft
from gffsim.dynamics.longitudinal import (
    STATE_NAMES,
    longitudinal_derivatives,
    observations,
)
from gffsim.errors import InputError, shown
from gffsim.propulsion import Engine
from gffsim.sensors import DEFAULT_SENSORS, Sensor
from gffsim.turbulence import SAMPLE_RATE_RANGE_HZ, DiscreteGust, WindField

__all__ = [
    "DEFAULT_TURBULENCE_RAMP_S",
    "TURBULENCE_RAMP_RANGE_S",
    "TURBULENCE_RATE_RANGE_HZ",
    "FlightTestSetup",
    "Subsystems",
    "VehicleLayout",
    "vehicle_rates",
    "vehicle_signals",
]

DEFAULT_TURBULENCE_RAMP_S = 5.0  # see FlightTestSetup.turbulence_ramp_s
TURBULENCE_RAMP_RANGE_S = (0.0, 600.0)
TURBULENCE_RATE_RANGE_HZ = SAMPLE_RATE_RANGE_HZ  # the turbulence generator's own range


# the hardware a setup switches on, and the model-file table the aircraft reads it from
_SWITCHES = {
    "engine": ("engine model is", "[engine]"),
    "actuator": ("elevator servo is", "[actuator]"),
    "sensors": ("sensors are", "[sensors.*]"),
}


@dataclass(frozen=True)
class Subsystems:
    """The hardware switched on for one run: the aircraft's own engine, servo and sensors.

    Made by :meth:`FlightTestSetup.subsystems`; the aircraft owns the hardware, the setup only
    switches it on.

    Attributes
    ----------
    engine
        The aircraft's engine model, or None when it is off.
    actuator
        The aircraft's elevator servo, or None when it is off.
    sensors
        The sensors that measure (empty when they are off).
    """

    engine: Engine | None
    actuator: Actuator | None
    sensors: tuple[Sensor, ...]


@dataclass(frozen=True)
class FlightTestSetup:
    """What to switch on for a realistic flight test, and the test conditions. All optional.

    The hardware itself (engine, servo, sensors) belongs to the aircraft, which reads it from its
    model file; the setup only says which of it is switched on for the run. To fly different
    hardware, change the aircraft: ``aircraft.replace(actuator=Actuator(...))``.

    Attributes
    ----------
    engine
        Switch on the aircraft's engine model (spool dynamics and fuel flow); the thrust command
        becomes a throttle command. The aircraft must have one (``[engine]`` table).
    actuator
        Switch on the aircraft's elevator servo (lag and rate limit; the position limits are
        the aircraft's ``elevator_min_rad`` and ``elevator_max_rad``). The aircraft must have
        one (``[actuator]`` table).
    burn_fuel
        Reduce the mass as fuel burns (needs ``engine``).
    turbulence
        Dryden intensity ``"light"``, ``"moderate"`` or ``"severe"``, or None.
    gusts
        Discrete 1-cosine gusts.
    sensors
        Switch on the sensors: the aircraft's own (``[sensors.*]`` tables of its model file),
        or :data:`gffsim.sensors.DEFAULT_SENSORS` when it has none. Their measured signals are
        added to the output.
    seed
        Seed of the random turbulence and sensor noise (None: a fresh random seed).
    turbulence_rate_hz
        Sample rate of the turbulence before spline interpolation [Hz], 0.1 to 1000.
    turbulence_ramp_s
        Length of the raised-cosine ramp-in of the turbulence [s], 0 (none) to 600. A run
        starts from a still-air trim; without a ramp it meets full-strength turbulence at
        t = 0, a jolt no aircraft in real turbulence feels. The default, 5 s, is about
        twice the GFF's undamped short-period period 2 pi/omega_n (2.3 s at 40 m/s; the damped
        period is longer, 5.9 s, since zeta = 0.92) and two transit times of the
        vertical scale length at 100 m and 40 m/s (L_w / V = 2.5 s): slow enough to excite
        nothing by itself, short enough for the turbulence to be fully on early in a run.
        From ``turbulence_ramp_s`` on, the turbulence equals the unramped field of the same
        seed exactly. Discrete gusts are not ramped: each has its own start time.

    Raises
    ------
    InputError
        For a switch that is not True or False (an engine, servo or sensor object: those belong
        to the aircraft), or a turbulence rate or ramp outside its range.
    """

    engine: bool = False
    actuator: bool = False
    burn_fuel: bool = False
    turbulence: str | None = None
    gusts: tuple[DiscreteGust, ...] = ()
    sensors: bool = False
    seed: int | None = None
    turbulence_rate_hz: float = 20.0
    turbulence_ramp_s: float = DEFAULT_TURBULENCE_RAMP_S

    def __post_init__(self) -> None:
        for name in (*_SWITCHES, "burn_fuel"):
            value = getattr(self, name)
            if not isinstance(value, bool | np.bool_):
                hint = ""
                if name in _SWITCHES:
                    what, table = _SWITCHES[name]
                    hint = (
                        f": the {what} the aircraft's (its model file's {table}); to fly "
                        f"others, use aircraft.replace({name}=...)"
                    )
                raise InputError(
                    f"FlightTestSetup: {name} takes True or False, not {type(value).__name__}"
                    + hint
                )
            object.__setattr__(self, name, bool(value))
        if self.burn_fuel and not self.engine:
            raise InputError("FlightTestSetup: burn_fuel needs engine=True")
        low, high = TURBULENCE_RATE_RANGE_HZ
        rate = self.turbulence_rate_hz
        if not (math.isfinite(rate) and low <= rate <= high):
            raise InputError(f"turbulence_rate_hz = {rate:g} is outside {low:g} to {high:g} Hz")
        low, high = TURBULENCE_RAMP_RANGE_S
        if not (math.isfinite(self.turbulence_ramp_s) and low <= self.turbulence_ramp_s <= high):
            raise InputError(
                f"turbulence_ramp_s = {self.turbulence_ramp_s:g} is outside {low:g} to {high:g} s"
            )

    @property
    def has_wind(self) -> bool:
        """True when turbulence or a gust is switched on."""
        return self.turbulence is not None or bool(self.gusts)

    def subsystems(self, aircraft: Aircraft) -> Subsystems:
        """The aircraft's hardware that this setup switches on.

        Parameters
        ----------
        aircraft
            The aircraft flown; it owns the engine, servo and sensors.

        Returns
        -------
        Subsystems
            Its engine and servo (None where switched off) and the sensors that measure.

        Raises
        ------
        InputError
            If the setup switches on an engine or servo the aircraft does not have, or an
            engine on an aircraft whose idle thrust is not below its maximum thrust.
        """
        name = shown(str(aircraft.name))
        if self.engine and aircraft.engine is None:
            raise InputError(f"engine: aircraft '{name}' has no engine model ([engine] table)")
        if self.actuator and aircraft.actuator is None:
            raise InputError(
                f"actuator: aircraft '{name}' has no elevator servo model ([actuator] table)"
            )
        if self.engine and not np.all(
            np.asarray(aircraft.thrust_idle_N) < np.asarray(aircraft.thrust_max_N)
        ):
            raise InputError(
                f"engine: aircraft '{name}' has thrust_idle_N at or above thrust_max_N; the "
                "throttle maps idle to maximum thrust"
            )
        sensors: tuple[Sensor, ...] = ()
        if self.sensors:
            sensors = tuple(aircraft.sensors) or DEFAULT_SENSORS
        return Subsystems(
            engine=aircraft.engine if self.engine else None,
            actuator=aircraft.actuator if self.actuator else None,
            sensors=sensors,
        )


@dataclass(frozen=True)
class VehicleLayout:
    """Where each state sits in the composed state vector.

    Attributes
    ----------
    names
        State names, rigid body first.
    elevator
        Index of the servo position, or None without a servo.
    thrust
        Index of the spool thrust, or None without an engine.
    fuel
        Index of the fuel burned, or None.
    """

    names: tuple[str, ...]
    elevator: int | None
    thrust: int | None
    fuel: int | None

    @classmethod
    def of(cls, setup: FlightTestSetup) -> VehicleLayout:
        """The layout for a setup.

        Parameters
        ----------
        setup
            The flight-test setup.
        """
        names = list(STATE_NAMES)
        index: dict[str, int | None] = {"elevator": None, "thrust": None, "fuel": None}
        for key, present, name in (
            ("elevator", setup.actuator, "elevator_rad"),
            ("thrust", setup.engine, "thrust_N"),
            ("fuel", setup.burn_fuel and setup.engine, "fuel_burned_kg"),
        ):
            if present:
                index[key] = len(names)
                names.append(name)
        return cls(tuple(names), index["elevator"], index["thrust"], index["fuel"])


def _applied(
    z: NDArray[np.float64],
    elevator_command: NDArray[np.float64] | float,
    thrust_command: NDArray[np.float64] | float,
    layout: VehicleLayout,
) -> tuple[object, object]:
    """Elevator [rad] and thrust [N] acting on the airframe (servo and spool outputs if any)."""
    elevator = z[..., layout.elevator] if layout.elevator is not None else elevator_command
    thrust = z[..., layout.thrust] if layout.thrust is not None else thrust_command
    return elevator, thrust


def vehicle_rates(
    aircraft: Aircraft,
    setup: FlightTestSetup,
    layout: VehicleLayout,
    wind: WindField | None,
    elevator_command_rad: float,
    thrust_command: float,
) -> Callable[[float, NDArray[np.float64]], NDArray[np.float64]]:
    """The right-hand side dz/dt = f(t, z) for constant commands over one input interval.

    Parameters
    ----------
    aircraft
        The aircraft.
    setup
        The flight-test setup.
    layout
        Its state layout.
    wind
        The wind, or None for still air.
    elevator_command_rad
        Elevator command [rad].
    thrust_command
        Thrust [N] without an engine, throttle [-] with one.

    Returns
    -------
    callable
        ``f(t, z)`` for :func:`scipy.integrate.solve_ivp`.
    """
    if len(layout.names) == len(STATE_NAMES) and wind is None:
        u = np.array([elevator_command_rad, thrust_command])  # the rigid body alone

        def rigid(t: float, z: NDArray[np.float64]) -> NDArray[np.float64]:
            return longitudinal_derivatives(t, z, u, aircraft)

        return rigid

    parts = setup.subsystems(aircraft)
    engine, actuator = parts.engine, parts.actuator
    # the aircraft owns the limits; its engine and servo read them from it
    idle_N, max_N = aircraft.thrust_idle_N, aircraft.thrust_max_N
    low_rad, high_rad = aircraft.elevator_min_rad, aircraft.elevator_max_rad
    rigid_count = len(STATE_NAMES)

    def composed(t: float, z: NDArray[np.float64]) -> NDArray[np.float64]:
        elevator, thrust = _applied(z, elevator_command_rad, thrust_command, layout)
        mass = aircraft.mass_kg - z[layout.fuel] if layout.fuel is not None else None
        gust_u, gust_w = wind(t) if wind is not None else (None, None)
        rates = np.empty(len(layout.names))
        rates[:rigid_count] = longitudinal_derivatives(
            t,
            z[:rigid_count],
            np.array([elevator, thrust], dtype=float),
            aircraft,
            gust_u_mps=gust_u,
            gust_w_mps=gust_w,
            mass_kg=mass,
        )
        if layout.elevator is not None and actuator is not None:
            rates[layout.elevator] = actuator.rate_radps(
                z[layout.elevator], elevator_command_rad, low_rad, high_rad
            )
        if layout.thrust is not None and engine is not None:
            rates[layout.thrust] = engine.thrust_rate_Nps(
                z[layout.thrust], thrust_command, idle_N, max_N
            )
            if layout.fuel is not None:
                rates[layout.fuel] = engine.fuel_flow_kgps(z[layout.thrust], idle_N, max_N)
        return rates

    return composed


def vehicle_signals(
    aircraft: Aircraft,
    layout: VehicleLayout,
    wind: WindField | None,
    time_s: NDArray[np.float64],
    z: NDArray[np.float64],
    elevator_command_rad: NDArray[np.float64],
    thrust_command: NDArray[np.float64],
) -> dict[str, NDArray[np.float64]]:
    """Every output signal at some times, from the states and commands there.

    Parameters
    ----------
    aircraft
        The aircraft.
    layout
        The state layout.
    wind
        The wind, or None.
    time_s
        Times [s], shape (n,).
    z
        States at those times, shape (n, len(layout.names)).
    elevator_command_rad
        Elevator commands [rad], shape (n,).
    thrust_command
        Thrust [N] or throttle [-] commands, shape (n,).

    Returns
    -------
    dict
        Arrays of shape (n,), keyed by output column name: the rigid-body states, the applied
        ``elevator_rad`` and ``thrust_N``, ``nz_g``, and, when present, ``elevator_cmd_rad``,
        ``throttle_cmd``, ``fuel_burned_kg``, ``mass_kg``, the gusts and the air-relative airspeed
        and alpha.
    """
    elevator, thrust = _applied(z, elevator_command_rad, thrust_command, layout)
    elevator = np.broadcast_to(np.asarray(elevator, dtype=float), time_s.shape)
    thrust = np.broadcast_to(np.asarray(thrust, dtype=float), time_s.shape)
    mass = aircraft.mass_kg - z[:, layout.fuel] if layout.fuel is not None else None
    gust_u, gust_w = wind(time_s) if wind is not None else (None, None)
    rigid = z[:, : len(STATE_NAMES)]
    u = np.column_stack((elevator, thrust))
    signals = {name: rigid[:, i] for i, name in enumerate(STATE_NAMES)}
    signals["elevator_rad"], signals["thrust_N"] = elevator, thrust
    # the observation model y = h(x, u, theta): the air-relative flow computed once, there
    outputs = observations(rigid, u, aircraft, gust_u_mps=gust_u, gust_w_mps=gust_w, mass_kg=mass)
    signals["nz_g"] = outputs["nz_g"]
    if layout.elevator is not None:
        signals["elevator_cmd_rad"] = np.asarray(elevator_command_rad, dtype=float)
    if layout.thrust is not None:
        signals["throttle_cmd"] = np.asarray(thrust_command, dtype=float)  # before the 0-1 clip
    if layout.fuel is not None and mass is not None:
        signals["fuel_burned_kg"] = z[:, layout.fuel]
        signals["mass_kg"] = mass
    if gust_u is not None and gust_w is not None:
        signals["gust_u_mps"], signals["gust_w_mps"] = gust_u, gust_w
        signals["air_airspeed_mps"] = outputs["air_airspeed_mps"]
        signals["air_alpha_rad"] = outputs["air_alpha_rad"]
    return signals
