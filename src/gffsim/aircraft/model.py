"""The aircraft as the numeric core sees it: frozen dataclasses in SI units and radians.

Fields may hold floats (one aircraft) or NumPy arrays of one common shape (a batch of aircraft,
see :func:`stack_aircraft`); the equations of motion broadcast over them.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from gffsim.errors import InputError, shown

if TYPE_CHECKING:  # annotations only: the core imports no more than it uses
    from gffsim.actuators import Actuator
    from gffsim.propulsion import Engine
    from gffsim.sensors import Sensor

__all__ = ["AeroDerivatives", "AeroTables", "Aircraft", "ElevatorCalibration", "stack_aircraft"]


@dataclass(frozen=True)
class AeroDerivatives:
    """Longitudinal aerodynamic model of COB-2021-1010 eqs 16-19, derivatives per radian.

    Attributes
    ----------
    cd0
        Zero-lift drag coefficient C_D0 [-].
    oswald_efficiency
        Oswald span efficiency e of the induced-drag term C_L^2 / (pi e AR) [-] (eq 17).
    cl0
        Lift coefficient at zero alpha, C_L0 [-].
    cl_alpha_per_rad
        Lift-curve slope C_L_alpha [1/rad].
    cm0
        Pitching moment coefficient at zero alpha and elevator, C_m0 [-].
    cm_alpha_per_rad
        Static stability derivative C_m_alpha [1/rad].
    cm_q_per_rad
        Pitch damping C_m_q with respect to q c / (2 V) [1/rad] (eq 16).
    cm_delta_e_per_rad
        Elevator power C_m_delta_e [1/rad]; negative when trailing-edge down pitches nose down.
    """

    cd0: float
    oswald_efficiency: float
    cl0: float
    cl_alpha_per_rad: float
    cm0: float
    cm_alpha_per_rad: float
    cm_q_per_rad: float
    cm_delta_e_per_rad: float


@dataclass(frozen=True)
class AeroTables:
    """Aerodynamic coefficients tabulated against alpha, valid through the stall.

    ``[aerodynamics.tables]`` of the model file (wind-tunnel curves, for instance). Each table
    given replaces its linear expression of COB-2021-1010 eqs 17-19; the pitch damping C_m_q
    stays linear. Between the alpha knots the tables are interpolated by monotone piecewise
    cubic Hermite polynomials (PCHIP, Fritsch & Carlson 1980), between elevator columns
    linearly. Outside the alpha knots the model is not valid.

    Attributes
    ----------
    alpha_rad
        Angle-of-attack knots [rad], strictly increasing, at least 4.
    lift
        C_L at the knots [-]; replaces C_L0 + C_L_alpha alpha (eq 18). None: linear.
    drag
        C_D at the knots [-]; replaces C_D0 + C_L^2 / (pi e AR) (eq 17). None: the polar,
        with the tabulated C_L when there is one.
    pitching_moment
        C_m at the knots [-], without the elevator and damping terms; replaces
        C_m0 + C_m_alpha alpha (eq 19). None: linear (or :attr:`pitching_moment_elevator`).
    elevator_rad
        Elevator knots of :attr:`pitching_moment_elevator` [rad], strictly increasing.
    pitching_moment_elevator
        C_m(alpha, delta_e) [-], one row per alpha knot and one column per elevator knot;
        replaces C_m0 + C_m_alpha alpha + C_m_delta_e delta_e.
    """

    alpha_rad: tuple[float, ...]
    lift: tuple[float, ...] | None = None
    drag: tuple[float, ...] | None = None
    pitching_moment: tuple[float, ...] | None = None
    elevator_rad: tuple[float, ...] | None = None
    pitching_moment_elevator: tuple[tuple[float, ...], ...] | None = None

    @property
    def axes(self) -> tuple[str, ...]:
        """The names of the tables given, from ``lift``, ``drag``, ``pitching_moment`` and
        ``pitching_moment_elevator``."""
        names = ("lift", "drag", "pitching_moment", "pitching_moment_elevator")
        return tuple(n for n in names if getattr(self, n) is not None)


@dataclass(frozen=True)
class ElevatorCalibration:
    """The elevator servo's throw: the deflection for each servo pulse width, measured.

    ``[calibration.elevator]`` of the model file. A log records the servo output as a pulse
    width (ArduPilot RCOU.Cn) or as a normalised demand (AETR.Elev) that the servo parameters
    turn into one; this table turns it into the elevator angle, by linear interpolation between
    its points (held at the end values outside them).

    Attributes
    ----------
    pwm_us
        Pulse widths [us], strictly increasing, at least 2.
    deflection_rad
        Elevator deflection at each pulse width [rad], positive trailing-edge down; strictly
        monotonic, so that a deflection also gives one pulse width.
    channel
        The log field of the elevator servo, ``"RCOU.C2"``; None to find it from the log's
        SERVOn_FUNCTION parameters.
    """

    pwm_us: tuple[float, ...]
    deflection_rad: tuple[float, ...]
    channel: str | None = None

    def deflection(self, pwm_us: Any) -> Any:
        """Elevator deflection [rad] for pulse widths ``pwm_us`` [us] (np.interp on the table)."""
        return np.interp(pwm_us, self.pwm_us, self.deflection_rad)

    def pulse_width(self, deflection_rad: Any) -> Any:
        """Pulse width [us] for elevator deflections ``deflection_rad`` [rad] (the inverse)."""
        deflection = np.asarray(self.deflection_rad, dtype=float)
        pwm = np.asarray(self.pwm_us, dtype=float)
        if deflection[0] > deflection[-1]:
            deflection, pwm = deflection[::-1], pwm[::-1]
        return np.interp(deflection_rad, deflection, pwm)


@dataclass(frozen=True)
class Aircraft:
    """A rigid aircraft in longitudinal flight (COB-2021-1010 §4).

    Attributes
    ----------
    name
        Short identifier, e.g. ``"gff14"``.
    mass_kg
        Mass m [kg].
    inertia_yy_kgm2
        Pitch moment of inertia I_yy [kg m^2].
    mean_chord_m
        Mean aerodynamic chord c [m].
    span_m
        Wing span b [m].
    wing_area_m2
        Reference wing area S [m^2].
    aero
        Aerodynamic derivatives.
    thrust_max_N
        Maximum thrust [N]; the engine model, if any, reads it from here (throttle 1).
    thrust_idle_N
        Idle thrust [N]; the engine model, if any, reads it from here (throttle 0).
    thrust_offset_z_m
        Thrust line offset Z_E along body z (positive down) from the centre of gravity [m];
        thrust F_T along body x then gives a pitching moment F_T * Z_E (eq 12).
    elevator_min_rad, elevator_max_rad
        Elevator deflection limits [rad], positive trailing-edge down; the servo model, if
        any, reads them from here.
    alpha_min_rad, alpha_max_rad
        Range of alpha over which the aerodynamic model is valid [rad].
    description
        Free text.
    scale
        Length scale of this aircraft relative to the full-scale design it represents (0.14 for
        the 14 % GFF) [-]; None for a full-scale aircraft.
    full_scale_name
        Name of that full-scale design.
    cruise_altitude_m
        Cruise altitude of a full-scale design [m] (``[similarity] cruise_altitude_m`` of its
        model file); None when the file gives none, as for a subscale model.
    engine
        Engine spool and fuel model, or None. The aircraft owns it; a run uses it when its
        :class:`~gffsim.vehicle.FlightTestSetup` switches it on (otherwise thrust acts as
        commanded).
    actuator
        Elevator servo model (lag and rate limit), or None. Used when the setup switches it
        on (otherwise the elevator moves as commanded).
    sensors
        The aircraft's sensors, used when the setup switches sensors on; empty for the
        default suite.
    sources
        Where each value comes from, keyed by model-file field (``"mass.mass_kg"``).
    elevator_calibration
        The elevator servo's pulse width to deflection table (``[calibration.elevator]``),
        used to read the elevator from a flight log; None when the file has none.
    aero_tables
        Tabulated coefficients (``[aerodynamics.tables]``) flown in place of the linear
        expressions they replace; None for a linear-derivative aircraft. With tables, the
        alpha range of validity is the tables' alpha range.
    """

    name: str
    mass_kg: float
    inertia_yy_kgm2: float
    mean_chord_m: float
    span_m: float
    wing_area_m2: float
    aero: AeroDerivatives
    thrust_max_N: float
    thrust_idle_N: float
    thrust_offset_z_m: float
    elevator_min_rad: float
    elevator_max_rad: float
    alpha_min_rad: float
    alpha_max_rad: float
    description: str = ""
    scale: float | None = None
    full_scale_name: str = ""
    cruise_altitude_m: float | None = None
    engine: Engine | None = None
    actuator: Actuator | None = None
    sensors: tuple[Sensor, ...] = ()
    sources: Mapping[str, str] = field(default_factory=dict, repr=False)
    elevator_calibration: ElevatorCalibration | None = field(default=None, repr=False)
    aero_tables: AeroTables | None = field(default=None, repr=False)

    @property
    def aspect_ratio(self) -> float:
        """Aspect ratio AR = b^2 / S [-]."""
        return self.span_m**2 / self.wing_area_m2

    @property
    def induced_drag_factor(self) -> float:
        """Induced-drag factor k = 1 / (pi e AR) of C_D = C_D0 + k C_L^2 [-] (eq 17)."""
        return 1.0 / (np.pi * self.aero.oswald_efficiency * self.aspect_ratio)

    def replace(self, **changes: Any) -> Aircraft:
        """A copy with some fields changed.

        Keys that name an :class:`AeroDerivatives` field (``cd0``, ``cm_q_per_rad``, ...) change
        the derivative; the others change the aircraft itself. New ``aero_tables`` bring their
        alpha range as the range of validity, unless ``alpha_min_rad`` or ``alpha_max_rad`` is
        given too.

        Parameters
        ----------
        **changes
            New field values, in the units of the field names.

        Returns
        -------
        Aircraft
            The changed copy; the original is untouched.
        """
        aero_names = {f.name for f in dataclasses.fields(AeroDerivatives)}
        aero_changes = {k: v for k, v in changes.items() if k in aero_names}
        own_changes = {k: v for k, v in changes.items() if k not in aero_names}
        if aero_changes:
            own_changes["aero"] = dataclasses.replace(self.aero, **aero_changes)
        tables = changes.get("aero_tables")
        if tables is not None:
            own_changes.setdefault("alpha_min_rad", tables.alpha_rad[0])
            own_changes.setdefault("alpha_max_rad", tables.alpha_rad[-1])
        return dataclasses.replace(self, **own_changes)

    def throttle_for_thrust(self, thrust_N: float) -> float:
        """The throttle of the aircraft's engine whose steady thrust is ``thrust_N`` [-].

        The inverse of T = T_idle + tau (T_max - T_idle), with this aircraft's thrust limits.

        Parameters
        ----------
        thrust_N
            Thrust between :attr:`thrust_idle_N` and :attr:`thrust_max_N` [N].

        Returns
        -------
        float
            Throttle, 0 (idle) to 1 (maximum).

        Raises
        ------
        InputError
            If the aircraft has no engine model or is a batch, or the thrust is outside its
            limits.
        """
        if self.engine is None:
            raise InputError(f"aircraft '{shown(self.name)}' has no engine model, so no throttle")
        if np.ndim(self.thrust_max_N) != 0 or np.ndim(self.thrust_idle_N) != 0:
            raise InputError(
                "throttle_for_thrust takes one aircraft, not a batch: use "
                "engine.throttle_for_thrust(thrust_N, thrust_idle_N, thrust_max_N) per row"
            )
        return self.engine.throttle_for_thrust(
            thrust_N, float(self.thrust_idle_N), float(self.thrust_max_N)
        )


# hardware a batch shares: stack_aircraft refuses aircraft whose hardware differs
_SHARED_SUBSYSTEMS = ("engine", "actuator", "sensors", "aero_tables")


def _stack_numeric(objects: Sequence[Any]) -> dict[str, Any]:
    first = objects[0]
    stacked: dict[str, Any] = {}
    for f in dataclasses.fields(first):
        values = [getattr(obj, f.name) for obj in objects]
        numbers = [isinstance(v, float | int) and not isinstance(v, bool) for v in values]
        if any(numbers) and not all(numbers):  # an optional figure given for only some
            raise ValueError(f"stack_aircraft: {f.name} is given for some aircraft, not all")
        if isinstance(values[0], AeroDerivatives):
            stacked[f.name] = dataclasses.replace(values[0], **_stack_numeric(values))
        elif isinstance(values[0], float | int) and not isinstance(values[0], bool):
            stacked[f.name] = np.asarray(values, dtype=float)
        else:
            stacked[f.name] = values[0]
    return stacked


def _check_shared(aircraft: Sequence[Aircraft]) -> None:
    """Refuse to stack aircraft whose engine, servo or sensors differ (a batch has one of each)."""
    first = aircraft[0]
    for name in _SHARED_SUBSYSTEMS:
        reference = getattr(first, name)
        for k, other in enumerate(aircraft[1:], start=1):
            if getattr(other, name) != reference:
                raise InputError(
                    f"stack_aircraft: {name} of aircraft {k} ('{shown(other.name)}') differs "
                    f"from that of aircraft 0 ('{shown(first.name)}'); a batch shares one "
                    f"{name}, so stack aircraft with the same {name} (or none)"
                )


def stack_aircraft(aircraft: Sequence[Aircraft]) -> Aircraft:
    """Combine aircraft into one whose numeric fields are arrays of shape ``(len(aircraft),)``.

    The result evaluates all of them at once in the equations of motion: pass states of shape
    ``(len(aircraft), 6)``. Text fields are taken from the first aircraft. The engine, servo
    and sensors must be the same for every aircraft (or absent from all): the batch keeps them,
    shared; the thrust and elevator limits they use are the stacked aircraft's, one per row.

    Parameters
    ----------
    aircraft
        One or more aircraft.

    Returns
    -------
    Aircraft
        A batch aircraft; its fields are arrays rather than floats.

    Raises
    ------
    InputError
        If the aircraft's engines, servos or sensors differ, naming the field and the first
        aircraft that differs.
    """
    if not aircraft:
        raise ValueError("stack_aircraft needs at least one aircraft")
    _check_shared(list(aircraft))
    return Aircraft(**_stack_numeric(list(aircraft)))
