"""Aircraft model files (TOML), validated with pydantic, and the built-in aircraft library.

The format is documented in ``docs/model-file.md``; ``library/gff14.toml`` is the reference file.
Angles are degrees in the file (fields end in ``_deg``) and radians in :class:`Aircraft`. Every
numeric field has a plausible range (:class:`gffsim.tomlfiles.Range`), listed in the docs by
:func:`fields_markdown`; a value outside it is one error line naming the file, field and range.
"""

from __future__ import annotations

import itertools
import math
import os
import warnings
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, NewType, Self, get_args

import tomli_w
from pydantic import (
    AfterValidator,
    BaseModel,
    Field,
    ValidationError,
    create_model,
    model_validator,
)

from gffsim.actuators import Actuator
from gffsim.aircraft.model import AeroDerivatives, AeroTables, Aircraft, ElevatorCalibration
from gffsim.atmosphere import MAX_ALTITUDE_M, MIN_ALTITUDE_M
from gffsim.errors import GffsimWarning, InputError, ModelFileError, shown
from gffsim.fileio import atomic_text_writer
from gffsim.propulsion import Engine
from gffsim.sensors import Sensor
from gffsim.tomlfiles import (
    Range,
    StrictSection,
    first_error,
    library_names,
    one_line,
    read_toml,
    schema_fields,
)

__all__ = [
    "BUILTIN_AIRCRAFT",
    "DEFAULT_AIRCRAFT",
    "AircraftFile",
    "aircraft_to_data",
    "builtin_text",
    "fields_markdown",
    "load_aircraft",
    "parse_aircraft",
    "read_aircraft_file",
    "unusual_design",
    "write_aircraft",
]

DEFAULT_AIRCRAFT = "gff14"
_LIBRARY = resources.files("gffsim.aircraft") / "library"
BUILTIN_AIRCRAFT: tuple[str, ...] = library_names(_LIBRARY)

# Plausible ranges: generous enough for anything from a 1 kg model to a full-size fighter or a
# large transport, tight enough that no value can overflow the equations of motion or make the
# integrator take forever. They are listed in docs/model-file.md (generated from this schema).

_Section = StrictSection
_NAME_LENGTH = 80


_Name = Annotated[str, Field(min_length=1, max_length=_NAME_LENGTH), AfterValidator(one_line)]


class _AircraftSection(_Section):
    name: _Name = Field(description="short identifier, one line")
    description: str = Field(default="", max_length=2000, description="free text")


class _MassSection(_Section):
    mass_kg: Annotated[float, Range(0.01, 1e6, "kg")] = Field(description="mass")
    inertia_yy_kgm2: Annotated[float, Range(1e-6, 1e9, "kg m^2")] = Field(
        description="pitch moment of inertia I_yy"
    )


GYRATION_SPAN_RANGE = Range(0.02, 5.0)
"""Plausible pitch radius of gyration sqrt(I_yy / m) over the span [-]: 0.17 for a 1 kg park
flyer, 0.21 for a Boeing 747, 0.30 for gff14 and an F-16; a slender missile-like design reaches
about 1."""

ASPECT_RATIO_RANGE = Range(0.2, 60.0)
"""Plausible aspect ratio b^2/S [-]: a disc-like flying wing to a high-performance sailplane."""


class _GeometrySection(_Section):
    mean_chord_m: Annotated[float, Range(0.01, 100.0, "m")] = Field(
        description="mean aerodynamic chord c"
    )
    span_m: Annotated[float, Range(0.05, 150.0, "m")] = Field(description="wing span b")
    wing_area_m2: Annotated[float, Range(1e-4, 5000.0, "m^2")] = Field(
        description="reference wing area S (AR = b^2/S)"
    )

    @model_validator(mode="after")
    def _check(self) -> Self:
        aspect_ratio = self.span_m**2 / self.wing_area_m2
        if not ASPECT_RATIO_RANGE.contains(aspect_ratio):
            raise ValueError(
                f"the aspect ratio span_m^2 / wing_area_m2 = {aspect_ratio:.4g} is outside the "
                f"plausible range {ASPECT_RATIO_RANGE.text()}; check span_m and wing_area_m2"
            )
        return self


ELEVATOR_POWER_MIN_PER_RAD = 1e-3
"""Smallest |Cm_delta_e| accepted [1/rad]: below it no elevator deflection could trim."""


_DEFLECTION_RANGE = Range(-90.0, 90.0, "deg")


def _each_in(limits: Range) -> AfterValidator:
    def check(values: list[float]) -> list[float]:
        for value in values:
            limits._check(value)
        return values

    return AfterValidator(check)


def _each_row_in(limits: Range) -> AfterValidator:
    def check(rows: list[list[float]]) -> list[list[float]]:
        for row in rows:
            for value in row:
                limits._check(value)
        return rows

    return AfterValidator(check)


# [aerodynamics.tables]: coefficients against alpha (wind-tunnel curves), valid through the stall
TABLE_ALPHA_RANGE = Range(-90.0, 90.0, "deg")
TABLE_COEFFICIENT_RANGE = Range(-10.0, 10.0)
"""Tabulated C_L, C_D and C_m accepted [-] (a flat plate normal to the flow has C_D near 2)."""
TABLE_POINTS = (4, 200)
"""Alpha knots of a table: at least 4 (a cubic per interval needs neighbours), at most 200."""
ELEVATOR_TABLE_POINTS = (2, 41)
_TableAlpha = NewType("_TableAlpha", float)
_TableValue = NewType("_TableValue", float)
_TableElevator = NewType("_TableElevator", float)
_TABLE_COEFFICIENTS = ("CL", "CD", "Cm")


def _strictly_increasing(name: str, values: Sequence[float]) -> None:
    for k, (a, b) in enumerate(itertools.pairwise(values)):
        if b <= a:
            raise ValueError(
                f"{name} must be strictly increasing: value {k + 2} ({b:g}) does not exceed "
                f"value {k + 1} ({a:g})"
            )


class _TablesSection(_Section):
    alpha_deg: Annotated[
        list[_TableAlpha],
        Field(min_length=TABLE_POINTS[0], max_length=TABLE_POINTS[1]),
        _each_in(TABLE_ALPHA_RANGE),
    ] = Field(description="angle-of-attack knots of the tables, strictly increasing")
    CL: Annotated[list[_TableValue], _each_in(TABLE_COEFFICIENT_RANGE)] | None = Field(
        default=None, description="lift coefficient at each alpha; replaces CL0 + CL_alpha alpha"
    )
    CD: Annotated[list[_TableValue], _each_in(TABLE_COEFFICIENT_RANGE)] | None = Field(
        default=None,
        description="drag coefficient at each alpha; replaces CD0 + CL^2/(pi e AR) "
        "(without it the polar uses the tabulated CL)",
    )
    Cm: Annotated[list[_TableValue], _each_in(TABLE_COEFFICIENT_RANGE)] | None = Field(
        default=None,
        description="pitching moment at each alpha, elevator neutral; replaces Cm0 + "
        "Cm_alpha alpha (the elevator and Cm_q terms stay)",
    )
    elevator_deg: (
        Annotated[
            list[_TableElevator],
            Field(min_length=ELEVATOR_TABLE_POINTS[0], max_length=ELEVATOR_TABLE_POINTS[1]),
            _each_in(_DEFLECTION_RANGE),
        ]
        | None
    ) = Field(
        default=None,
        description="elevator knots of Cm_elevator, strictly increasing, covering the "
        "elevator limits",
    )
    Cm_elevator: (
        Annotated[list[list[_TableValue]], _each_row_in(TABLE_COEFFICIENT_RANGE)] | None
    ) = Field(
        default=None,
        description="pitching moment C_m(alpha, elevator): one row per alpha, one value per "
        "elevator_deg; replaces Cm0 + Cm_alpha alpha + Cm_delta_e elevator (not with Cm)",
    )

    @model_validator(mode="after")
    def _check(self) -> Self:
        _strictly_increasing("alpha_deg", self.alpha_deg)
        count = len(self.alpha_deg)
        for name in _TABLE_COEFFICIENTS:
            values = getattr(self, name)
            if values is not None and len(values) != count:
                raise ValueError(
                    f"{name} has {len(values)} values, alpha_deg has {count}; give one per alpha"
                )
        if self.CD is not None and min(self.CD) < 0:
            raise ValueError(f"CD must not be negative (lowest {min(self.CD):g})")
        if (self.elevator_deg is None) != (self.Cm_elevator is None):
            raise ValueError("elevator_deg and Cm_elevator go together: give both or neither")
        if self.Cm_elevator is not None and self.elevator_deg is not None:
            if self.Cm is not None:
                raise ValueError("give Cm or Cm_elevator, not both (Cm_elevator includes Cm)")
            _strictly_increasing("elevator_deg", self.elevator_deg)
            if len(self.Cm_elevator) != count:
                raise ValueError(
                    f"Cm_elevator has {len(self.Cm_elevator)} rows, alpha_deg has {count}; "
                    "give one row per alpha"
                )
            for k, row in enumerate(self.Cm_elevator, start=1):
                if len(row) != len(self.elevator_deg):
                    raise ValueError(
                        f"Cm_elevator row {k} has {len(row)} values, elevator_deg has "
                        f"{len(self.elevator_deg)}; give one per elevator"
                    )
            span_rad = math.radians(self.elevator_deg[-1] - self.elevator_deg[0])
            for k, row in enumerate(self.Cm_elevator, start=1):  # as Cm_delta_e_per_rad's rule
                power = (row[-1] - row[0]) / span_rad
                if abs(power) < ELEVATOR_POWER_MIN_PER_RAD:
                    raise ValueError(
                        f"Cm_elevator row {k} (alpha {self.alpha_deg[k - 1]:g} deg) changes C_m "
                        f"by {power:.3g} per rad over the elevator range: the elevator must act "
                        f"(at least {ELEVATOR_POWER_MIN_PER_RAD:g} 1/rad)"
                    )
        if all(getattr(self, n) is None for n in (*_TABLE_COEFFICIENTS, "Cm_elevator")):
            raise ValueError("give at least one of CL, CD, Cm and Cm_elevator")
        return self

    def to_tables(self) -> AeroTables:
        def rad(values: Sequence[float] | None) -> tuple[float, ...] | None:
            return None if values is None else tuple(math.radians(v) for v in values)

        def numbers(values: Sequence[float] | None) -> tuple[float, ...] | None:
            return None if values is None else tuple(float(v) for v in values)

        return AeroTables(
            alpha_rad=tuple(math.radians(v) for v in self.alpha_deg),
            lift=numbers(self.CL),
            drag=numbers(self.CD),
            pitching_moment=numbers(self.Cm),
            elevator_rad=rad(self.elevator_deg),
            pitching_moment_elevator=(
                None
                if self.Cm_elevator is None
                else tuple(tuple(float(v) for v in row) for row in self.Cm_elevator)
            ),
        )


class _AerodynamicsSection(_Section):
    CD0: Annotated[float, Range(0.0, 1.0)] = Field(description="zero-lift drag coefficient")
    oswald_efficiency: Annotated[float, Range(0.1, 1.5)] = Field(
        description="Oswald efficiency e in C_L^2/(pi e AR) (eq 17)"
    )
    CL0: Annotated[float, Range(-1.5, 2.0)] = Field(description="lift coefficient at zero alpha")
    CL_alpha_per_rad: Annotated[float, Range(0.1, 10.0, "1/rad")] = Field(
        description="lift-curve slope (eq 18)"
    )
    Cm0: Annotated[float, Range(-1.0, 1.0)] = Field(
        description="pitching moment at zero alpha and elevator (eq 19)"
    )
    Cm_alpha_per_rad: Annotated[float, Range(-10.0, 10.0, "1/rad")] = Field(
        description="static stability; > 0 (unstable) loads with a warning"
    )
    Cm_q_per_rad: Annotated[float, Range(-100.0, 100.0, "1/rad")] = Field(
        description="pitch damping w.r.t. q c/(2V) (eq 16); > 0 loads with a warning"
    )
    Cm_delta_e_per_rad: Annotated[float, Range(-10.0, 10.0, "1/rad")] = Field(
        description="elevator power, |value| >= 0.001; > 0 (reversed) loads with a warning"
    )
    alpha_min_deg: Annotated[float, Range(-90.0, 90.0, "deg")] = Field(
        description="lowest alpha of the model's validity"
    )
    alpha_max_deg: Annotated[float, Range(-90.0, 90.0, "deg")] = Field(
        description="highest alpha of the model's validity"
    )
    tables: _TablesSection | None = None

    @model_validator(mode="after")
    def _check(self) -> Self:
        if self.alpha_min_deg >= self.alpha_max_deg:
            raise ValueError(
                f"alpha_min_deg = {self.alpha_min_deg:g} must be below "
                f"alpha_max_deg = {self.alpha_max_deg:g}"
            )
        if abs(self.Cm_delta_e_per_rad) < ELEVATOR_POWER_MIN_PER_RAD:
            raise ValueError(
                f"Cm_delta_e_per_rad = {self.Cm_delta_e_per_rad:.6g} is too small: its size must "
                f"be at least {ELEVATOR_POWER_MIN_PER_RAD:g} 1/rad (the elevator must act)"
            )
        return self


class _PropulsionSection(_Section):
    thrust_max_N: Annotated[float, Range(0.01, 5e6, "N")] = Field(description="maximum thrust")
    thrust_idle_N: Annotated[float, Range(0.0, 5e6, "N")] = Field(
        description="idle thrust, at most thrust_max_N"
    )
    thrust_offset_z_m: Annotated[float, Range(-100.0, 100.0, "m")] = Field(
        description="thrust line below the centre of gravity Z_E (eq 12)"
    )

    @model_validator(mode="after")
    def _check(self) -> Self:
        if self.thrust_idle_N > self.thrust_max_N:
            raise ValueError(
                f"thrust_idle_N = {self.thrust_idle_N:g} must not exceed "
                f"thrust_max_N = {self.thrust_max_N:g}"
            )
        return self


class _ControlsSection(_Section):
    elevator_min_deg: Annotated[float, Range(-90.0, 0.0, "deg")] = Field(
        description="elevator limit, most trailing-edge up"
    )
    elevator_max_deg: Annotated[float, Range(0.0, 90.0, "deg")] = Field(
        description="elevator limit, most trailing-edge down"
    )

    @model_validator(mode="after")
    def _check(self) -> Self:
        if self.elevator_min_deg >= self.elevator_max_deg:
            raise ValueError(
                f"elevator_min_deg = {self.elevator_min_deg:g} must be below "
                f"elevator_max_deg = {self.elevator_max_deg:g}"
            )
        return self


class _EngineSection(_Section):
    name: _Name = Field(description="engine, used by simulate --engine")
    spool_up_time_constant_s: Annotated[float, Range(0.01, 100.0, "s")] = Field(
        description="first-order spool lag, rising"
    )
    spool_down_time_constant_s: Annotated[float, Range(0.01, 100.0, "s")] = Field(
        description="first-order spool lag, falling"
    )
    thrust_rate_limit_Nps: Annotated[float, Range(0.01, 1e8, "N/s")] = Field(
        description="largest |dT/dt|"
    )
    fuel_flow_idle_kgpmin: Annotated[float, Range(1e-4, 2000.0, "kg/min")] = Field(
        description="fuel flow at idle"
    )
    fuel_flow_max_kgpmin: Annotated[float, Range(1e-4, 2000.0, "kg/min")] = Field(
        description="fuel flow at maximum thrust, at least the idle flow"
    )
    fuel_capacity_kg: Annotated[float, Range(1e-3, 5e5, "kg")] = Field(
        description="usable fuel at the start; --burn-fuel stops when it is gone"
    )

    @model_validator(mode="after")
    def _check(self) -> Self:
        if self.fuel_flow_idle_kgpmin > self.fuel_flow_max_kgpmin:
            raise ValueError(
                f"fuel_flow_idle_kgpmin = {self.fuel_flow_idle_kgpmin:g} must not exceed "
                f"fuel_flow_max_kgpmin = {self.fuel_flow_max_kgpmin:g}"
            )
        return self


class _ActuatorSection(_Section):
    time_constant_s: Annotated[float, Range(0.005, 10.0, "s")] = Field(
        description="first-order lag of the elevator servo"
    )
    rate_limit_degps: Annotated[float, Range(1.0, 10000.0, "deg/s")] = Field(
        description="largest elevator rate"
    )


# sensor tables: [sensors.<name>] with figures in the file unit of that signal
_SENSOR_FILE_UNITS = {  # name: (signal, unit suffix in the file, factor to SI)
    "airspeed": ("airspeed_mps", "mps", 1.0),
    "alpha": ("alpha_rad", "deg", math.pi / 180),
    "theta": ("theta_rad", "deg", math.pi / 180),
    "pitch_rate": ("pitch_rate_radps", "degps", math.pi / 180),
    "altitude": ("altitude_m", "m", 1.0),
    "nz": ("nz_g", "g", 1.0),
}
# largest noise, bias and quantisation step per file unit: far beyond any real sensor
_SENSOR_ERROR_LIMITS = {"mps": 100.0, "deg": 90.0, "degps": 1000.0, "m": 10000.0, "g": 20.0}
_SENSOR_UNIT_TEXT = {"mps": "m/s", "deg": "deg", "degps": "deg/s", "m": "m", "g": "g"}
SENSOR_RATE_RANGE = Range(0.1, 1000.0, "Hz")
"""Sample rates accepted [Hz]: a flight-test logger rarely exceeds 1 kHz."""


def _sensor_section(unit: str) -> type[_Section]:
    limit, text = _SENSOR_ERROR_LIMITS[unit], _SENSOR_UNIT_TEXT[unit]
    fields: dict[str, Any] = {
        f"noise_std_{unit}": (
            Annotated[float, Range(0.0, limit, text)],
            Field(description="white-noise standard deviation"),
        ),
        f"bias_{unit}": (
            Annotated[float, Range(-limit, limit, text)],
            Field(description="constant bias"),
        ),
        f"resolution_{unit}": (
            Annotated[float, Range(0.0, limit, text)],
            Field(description="quantisation step, 0 for none"),
        ),
        "rate_hz": (Annotated[float, SENSOR_RATE_RANGE], Field(description="sample rate")),
        "delay_s": (Annotated[float, Range(0.0, 10.0, "s")], Field(description="transport delay")),
    }
    return create_model(f"_Sensor_{unit}", __base__=_Section, **fields)


_SENSOR_SECTIONS = {
    name: _sensor_section(unit) for name, (_, unit, _) in _SENSOR_FILE_UNITS.items()
}


class _SensorsBase(_Section):
    """[sensors] with one optional sub-table per signal (fields made by create_model)."""

    def to_sensors(self) -> tuple[Sensor, ...]:
        sensors = []
        for name, (signal, unit, factor) in _SENSOR_FILE_UNITS.items():
            table = getattr(self, name)
            if table is None:
                continue
            values = table.model_dump()
            sensors.append(
                Sensor(
                    signal=signal,
                    noise_std=values[f"noise_std_{unit}"] * factor,
                    bias=values[f"bias_{unit}"] * factor,
                    rate_hz=values["rate_hz"],
                    resolution=values[f"resolution_{unit}"] * factor,
                    delay_s=values["delay_s"],
                )
            )
        return tuple(sensors)


_SensorsSection = create_model(
    "_SensorsSection",
    __base__=_SensorsBase,
    **{name: (section | None, None) for name, section in _SENSOR_SECTIONS.items()},  # type: ignore[call-overload]
)


# [calibration.elevator]: the servo pulse width to elevator deflection table of a flight log
PWM_RANGE = Range(500.0, 2500.0, "us")
"""Servo pulse widths accepted [us]: every RC servo protocol lies inside 500-2500 us."""
_CALIBRATION_POINTS = (2, 64)
_LIST_BOUNDS = {  # what fields_markdown says of the list fields
    "pwm_us": f"{_CALIBRATION_POINTS[0]} to {_CALIBRATION_POINTS[1]} values, each "
    f"{PWM_RANGE.text(unit=False)}",
    "deflection_deg": f"as many values as pwm_us, each {_DEFLECTION_RANGE.text(unit=False)}",
    "alpha_deg": f"{TABLE_POINTS[0]} to {TABLE_POINTS[1]} values, each "
    f"{TABLE_ALPHA_RANGE.text(unit=False)}",
    "CL": f"one per alpha_deg, each {TABLE_COEFFICIENT_RANGE.text(unit=False)}",
    "CD": f"one per alpha_deg, each 0 to {TABLE_COEFFICIENT_RANGE.high:g}",
    "Cm": f"one per alpha_deg, each {TABLE_COEFFICIENT_RANGE.text(unit=False)}",
    "elevator_deg": f"{ELEVATOR_TABLE_POINTS[0]} to {ELEVATOR_TABLE_POINTS[1]} values, each "
    f"{_DEFLECTION_RANGE.text(unit=False)}",
    "Cm_elevator": f"one row per alpha_deg, one value per elevator_deg, each "
    f"{TABLE_COEFFICIENT_RANGE.text(unit=False)}",
}
_LIST_UNITS = {"pwm_us": "us", "deflection_deg": "deg", "alpha_deg": "deg", "elevator_deg": "deg"}
_RCOU_CHANNEL = (
    r"^(RCOU\.C([1-9]|[12][0-9]|3[0-2])"  # ArduPilot servo output n
    r"|actuator_outputs(\[[0-3]\])?\.output\[([0-9]|1[0-5])\])$"  # PX4 output (instance)
)
# list elements as their own type, so that the schema walk (and its range tests) treat the list
# as one field; each element is checked against its range by _each_in
_PulseWidth = NewType("_PulseWidth", float)
_Deflection = NewType("_Deflection", float)


class _ElevatorCalibrationSection(_Section):
    pwm_us: Annotated[
        list[_PulseWidth],
        Field(min_length=_CALIBRATION_POINTS[0], max_length=_CALIBRATION_POINTS[1]),
        _each_in(PWM_RANGE),
    ] = Field(description="servo pulse widths of the measured points, strictly increasing")
    deflection_deg: Annotated[
        list[_Deflection],
        Field(min_length=_CALIBRATION_POINTS[0], max_length=_CALIBRATION_POINTS[1]),
        _each_in(_DEFLECTION_RANGE),
    ] = Field(
        description="elevator deflection at each pulse width, positive trailing-edge down, "
        "strictly increasing or strictly decreasing"
    )
    channel: Annotated[str, Field(pattern=_RCOU_CHANNEL)] | None = Field(
        default=None,
        description='the servo output of the elevator: "RCOU.C2" in an ArduPilot log '
        '(absent: found from its SERVOn_FUNCTION), "actuator_outputs.output[5]" in a PX4 log',
    )

    @model_validator(mode="after")
    def _check(self) -> Self:
        pwm, deflection = self.pwm_us, self.deflection_deg
        if len(deflection) != len(pwm):
            raise ValueError(
                f"deflection_deg has {len(deflection)} values, pwm_us has {len(pwm)}; "
                "give one deflection per pulse width"
            )
        if any(b <= a for a, b in itertools.pairwise(pwm)):
            raise ValueError("pwm_us must be strictly increasing")
        steps = [b - a for a, b in itertools.pairwise(deflection)]
        if not (all(d > 0 for d in steps) or all(d < 0 for d in steps)):
            raise ValueError(
                "deflection_deg must be strictly increasing or strictly decreasing "
                "(one pulse width per deflection)"
            )
        return self

    def to_calibration(self) -> ElevatorCalibration:
        return ElevatorCalibration(
            pwm_us=tuple(float(v) for v in self.pwm_us),
            deflection_rad=tuple(math.radians(v) for v in self.deflection_deg),
            channel=self.channel,
        )


class _CalibrationSection(_Section):
    elevator: _ElevatorCalibrationSection | None = None


_Scale = Annotated[float, Range(0.001, 1.0)]
_Altitude = Annotated[float, Range(MIN_ALTITUDE_M, MAX_ALTITUDE_M, "m")]  # the ISA range of gffsim


class _SimilaritySection(_Section):
    scale: _Scale | None = Field(
        default=None, description="length scale of a subscale model; absent for full scale"
    )
    full_scale_name: Annotated[str, Field(max_length=_NAME_LENGTH), AfterValidator(one_line)] = (
        Field(default="", description="the full-scale design it represents")
    )
    cruise_altitude_m: _Altitude | None = Field(
        default=None, description="cruise altitude of a full-scale design (optional)"
    )


_TABLES = ("aircraft", "mass", "geometry", "aerodynamics", "propulsion", "controls")
_OPTIONAL_TABLES = ("similarity", "engine", "actuator", "calibration")


def _field_names(model: type[BaseModel], prefix: str) -> set[str]:
    names = set()
    for name, info in model.model_fields.items():
        tables = [
            c
            for c in (info.annotation, *get_args(info.annotation))
            if isinstance(c, type) and issubclass(c, BaseModel)
        ]
        if tables:
            names |= {f"{prefix}{name}"} | _field_names(tables[0], f"{prefix}{name}.")
        else:
            names.add(f"{prefix}{name}")
    return names


class AircraftFile(_Section):
    """Schema of an aircraft model file; each table is one section of the file."""

    aircraft: _AircraftSection
    mass: _MassSection
    geometry: _GeometrySection
    aerodynamics: _AerodynamicsSection
    propulsion: _PropulsionSection
    controls: _ControlsSection
    similarity: _SimilaritySection | None = None
    engine: _EngineSection | None = None
    actuator: _ActuatorSection | None = None
    sensors: _SensorsSection | None = None  # type: ignore[valid-type]
    calibration: _CalibrationSection | None = None
    sources: dict[Annotated[str, Field(max_length=200)], Annotated[str, Field(max_length=2000)]] = (
        Field(default_factory=dict)
    )

    @model_validator(mode="after")
    def _check(self) -> Self:
        tables = {"sources", "sensors", *_TABLES, *_OPTIONAL_TABLES}
        known = _field_names(type(self), "") - tables
        unknown = sorted(set(self.sources) - known)
        if unknown:
            raise ValueError(f"sources names unknown field '{shown(unknown[0])}'")
        # sqrt(I_yy / m) against the span: a tiny inertia makes the pitch dynamics so stiff that
        # a 2 s run takes minutes (I_yy = 4e-6 kg m^2 on gff14: 170 s)
        gyration_m = math.sqrt(self.mass.inertia_yy_kgm2 / self.mass.mass_kg)
        ratio = gyration_m / self.geometry.span_m
        if not GYRATION_SPAN_RANGE.contains(ratio):
            raise ValueError(
                f"mass.inertia_yy_kgm2 = {self.mass.inertia_yy_kgm2:.6g} kg m^2 gives a pitch "
                f"radius of gyration sqrt(I_yy / m) = {gyration_m:.4g} m, {ratio:.3g} times "
                f"geometry.span_m; the plausible range is {GYRATION_SPAN_RANGE.text()} times "
                "the span"
            )
        aero_tables = self.aerodynamics.tables
        if aero_tables is not None:
            self._check_tables(aero_tables)
        thrust = self.propulsion
        if self.engine is not None and thrust.thrust_idle_N >= thrust.thrust_max_N:
            raise ValueError(
                "propulsion.thrust_idle_N must be below propulsion.thrust_max_N when the file "
                "has an [engine] table"
            )
        return self

    def _check_tables(self, tables: _TablesSection) -> None:
        a = self.aerodynamics
        low, high = tables.alpha_deg[0], tables.alpha_deg[-1]
        if a.alpha_min_deg < low or a.alpha_max_deg > high:
            raise ValueError(
                f"aerodynamics.alpha_min_deg to alpha_max_deg ({a.alpha_min_deg:g} to "
                f"{a.alpha_max_deg:g} deg) must lie inside the tables' alpha_deg range ({low:g} "
                f"to {high:g} deg), which is the range flown"
            )
        if tables.elevator_deg is not None:
            c = self.controls
            if c.elevator_min_deg < tables.elevator_deg[0] or (
                c.elevator_max_deg > tables.elevator_deg[-1]
            ):
                raise ValueError(
                    f"aerodynamics.tables.elevator_deg ({tables.elevator_deg[0]:g} to "
                    f"{tables.elevator_deg[-1]:g} deg) must cover the elevator limits "
                    f"({c.elevator_min_deg:g} to {c.elevator_max_deg:g} deg)"
                )

    def to_aircraft(self) -> Aircraft:
        """The validated file as an :class:`Aircraft` in SI units and radians."""
        a = self.aerodynamics
        # with tables, the range flown is the tables' (the linear fields keep their own)
        alpha_range_deg = (
            (a.alpha_min_deg, a.alpha_max_deg)
            if a.tables is None
            else (a.tables.alpha_deg[0], a.tables.alpha_deg[-1])
        )
        return Aircraft(
            name=self.aircraft.name,
            description=self.aircraft.description,
            mass_kg=self.mass.mass_kg,
            inertia_yy_kgm2=self.mass.inertia_yy_kgm2,
            mean_chord_m=self.geometry.mean_chord_m,
            span_m=self.geometry.span_m,
            wing_area_m2=self.geometry.wing_area_m2,
            aero=AeroDerivatives(
                cd0=a.CD0,
                oswald_efficiency=a.oswald_efficiency,
                cl0=a.CL0,
                cl_alpha_per_rad=a.CL_alpha_per_rad,
                cm0=a.Cm0,
                cm_alpha_per_rad=a.Cm_alpha_per_rad,
                cm_q_per_rad=a.Cm_q_per_rad,
                cm_delta_e_per_rad=a.Cm_delta_e_per_rad,
            ),
            thrust_max_N=self.propulsion.thrust_max_N,
            thrust_idle_N=self.propulsion.thrust_idle_N,
            thrust_offset_z_m=self.propulsion.thrust_offset_z_m,
            elevator_min_rad=math.radians(self.controls.elevator_min_deg),
            elevator_max_rad=math.radians(self.controls.elevator_max_deg),
            alpha_min_rad=math.radians(alpha_range_deg[0]),
            alpha_max_rad=math.radians(alpha_range_deg[1]),
            scale=self.similarity.scale if self.similarity else None,
            full_scale_name=self.similarity.full_scale_name if self.similarity else "",
            cruise_altitude_m=self.similarity.cruise_altitude_m if self.similarity else None,
            engine=self._engine(),
            actuator=self._actuator(),
            sensors=self.sensors.to_sensors() if self.sensors else (),
            sources=dict(self.sources),
            elevator_calibration=self._elevator_calibration(),
            aero_tables=None if a.tables is None else a.tables.to_tables(),
        )

    def _elevator_calibration(self) -> ElevatorCalibration | None:
        if self.calibration is None or self.calibration.elevator is None:
            return None
        return self.calibration.elevator.to_calibration()

    def _engine(self) -> Engine | None:
        if self.engine is None:
            return None
        e = self.engine
        return Engine(
            name=e.name,  # its thrust limits are the aircraft's ([propulsion])
            spool_up_time_constant_s=e.spool_up_time_constant_s,
            spool_down_time_constant_s=e.spool_down_time_constant_s,
            thrust_rate_limit_Nps=e.thrust_rate_limit_Nps,
            fuel_flow_idle_kgps=e.fuel_flow_idle_kgpmin / 60.0,
            fuel_flow_max_kgps=e.fuel_flow_max_kgpmin / 60.0,
            fuel_capacity_kg=e.fuel_capacity_kg,
        )

    def _actuator(self) -> Actuator | None:
        if self.actuator is None:
            return None
        return Actuator(
            time_constant_s=self.actuator.time_constant_s,
            rate_limit_radps=math.radians(self.actuator.rate_limit_degps),
        )  # its position limits are the aircraft's ([controls])


def fields_markdown() -> str:
    """The table of every model-file field, its unit, meaning and plausible range, in Markdown.

    docs/model-file.md carries this table; a test checks that it is up to date, so the
    documented ranges are the ones checked on load.

    Returns
    -------
    str
        A Markdown table, one row per field, in file order.
    """
    lines = [
        "| table | field | unit | meaning | plausible range |",
        "|---|---|---|---|---|",
    ]
    shown_table = ""
    for item in schema_fields(AircraftFile):
        if item.name == "sources":
            continue
        table, name = item.name.rsplit(".", 1)
        top = table.split(".")[0]
        label = ""
        if table != shown_table:
            optional = not AircraftFile.model_fields[top].is_required()
            label = f"`{table}`" + (" (optional)" if optional else "")
            shown_table = table
        unit = item.range.unit.replace("^2", "²") if item.range else ""
        bounds = item.range.text(unit=False) if item.range else "text, one line"
        if item.range is None and name == "description":
            bounds = "text"
        if item.range is None and name in _LIST_BOUNDS:
            bounds = _LIST_BOUNDS[name]
            unit = _LIST_UNITS.get(name, "")
        meaning = item.description.replace("|", "\\|")  # a bar would end the cell
        lines.append(f"| {label} | `{name}` | {unit} | {meaning} | {bounds} |")
    lines.append(
        '| `sources` | `"table.field" = "text"` | | where each value comes from | '
        "keys must name fields |"
    )
    return "\n".join(lines) + "\n"


def parse_aircraft(data: dict[str, Any], *, origin: str = "<data>") -> Aircraft:
    """Validate the contents of a model file and build the :class:`Aircraft`.

    Unusual but legitimate designs load with a :class:`~gffsim.errors.GffsimWarning` naming the
    field: a statically unstable ``Cm_alpha_per_rad > 0``, a reversed elevator
    ``Cm_delta_e_per_rad > 0``, and a destabilising ``Cm_q_per_rad > 0``.

    Parameters
    ----------
    data
        The parsed TOML tables.
    origin
        File name or label used in error messages.

    Returns
    -------
    Aircraft
        The aircraft, in SI units and radians.

    Raises
    ------
    ModelFileError
        Naming the origin and the first failing field, with its plausible range where the
        value lies outside it (the ranges are listed in docs/model-file.md).
    """
    try:
        validated = AircraftFile.model_validate(data)
        aircraft = validated.to_aircraft()
    except ValidationError as error:
        raise ModelFileError(f"{origin}: {first_error(error)}") from None
    except InputError as error:  # a component's own check; the schema should have caught it
        raise ModelFileError(f"{origin}: {error}") from None
    for message in unusual_design(validated):
        warnings.warn(f"{origin}: {message}", GffsimWarning, stacklevel=2)
    return aircraft


def unusual_design(validated: AircraftFile) -> list[str]:
    """Why a validated model file describes an unusual (but legitimate) aircraft, if it does.

    Parameters
    ----------
    validated
        A validated model file.

    Returns
    -------
    list of str
        One sentence per unusual derivative, naming the field; empty for a conventional design.
    """
    a = validated.aerodynamics
    notes = []
    if a.Cm_alpha_per_rad > 0:
        notes.append(
            f"aerodynamics.Cm_alpha_per_rad = {a.Cm_alpha_per_rad:g} > 0: statically unstable in "
            "pitch (legitimate for a relaxed-stability fighter; without a control system it "
            "diverges)"
        )
    if a.Cm_delta_e_per_rad > 0:
        notes.append(
            f"aerodynamics.Cm_delta_e_per_rad = {a.Cm_delta_e_per_rad:g} > 0: a reversed "
            "elevator (trailing edge down pitches nose up, as on a canard); check the sign"
        )
    if a.Cm_q_per_rad > 0:
        notes.append(
            f"aerodynamics.Cm_q_per_rad = {a.Cm_q_per_rad:g} > 0: pitch damping destabilises; "
            "check the sign"
        )
    return notes


def load_aircraft(name_or_path: str | Path = DEFAULT_AIRCRAFT) -> Aircraft:
    """Load a built-in aircraft by name, or a model file by path.

    Parameters
    ----------
    name_or_path
        A built-in name (see :data:`BUILTIN_AIRCRAFT`), or the path of a TOML model file. A string
        that ends in ``.toml`` or names an existing file is taken as a path.

    Returns
    -------
    Aircraft
        The validated aircraft.

    Raises
    ------
    ModelFileError
        For an unknown name; a file that is missing, not a regular file, not UTF-8 or not TOML;
        or a field that fails validation (outside its plausible range, say).
    """
    origin, data = read_aircraft_file(name_or_path)
    return parse_aircraft(data, origin=origin)


def read_aircraft_file(name_or_path: str | Path = DEFAULT_AIRCRAFT) -> tuple[str, dict[str, Any]]:
    """The TOML tables of a built-in aircraft or a model file, not yet validated.

    Parameters
    ----------
    name_or_path
        As for :func:`load_aircraft`.

    Returns
    -------
    tuple
        A label for messages (the path, or ``built-in aircraft 'gff14'``) and the tables.

    Raises
    ------
    ModelFileError
        For an unknown name, a file that is missing, not a regular file, not UTF-8 or not TOML.
    """
    return read_toml(
        name_or_path,
        library=_LIBRARY,
        builtins=BUILTIN_AIRCRAFT,
        kind="aircraft",
        error=ModelFileError,
        what="model file",
    )


def builtin_text(name: str) -> str:
    """The shipped model file of a built-in aircraft, comments and all.

    Parameters
    ----------
    name
        One of :data:`BUILTIN_AIRCRAFT`.

    Returns
    -------
    str
        The TOML text.

    Raises
    ------
    ModelFileError
        If ``name`` is not a built-in aircraft.
    """
    if name not in BUILTIN_AIRCRAFT:
        raise ModelFileError(
            f"unknown aircraft '{shown(name)}': the built-in aircraft are "
            f"{', '.join(BUILTIN_AIRCRAFT)}"
        )
    return (_LIBRARY / f"{name}.toml").read_text(encoding="utf-8")


def aircraft_to_data(aircraft: Aircraft) -> dict[str, Any]:
    """The model-file tables of an aircraft (the inverse of :func:`parse_aircraft`).

    Parameters
    ----------
    aircraft
        A single aircraft (not a batch).

    Returns
    -------
    dict
        Tables as in a model file: angles in degrees, everything else SI.
    """
    d = aircraft.aero
    data: dict[str, Any] = {
        "aircraft": {"name": aircraft.name, "description": aircraft.description},
        "mass": {"mass_kg": aircraft.mass_kg, "inertia_yy_kgm2": aircraft.inertia_yy_kgm2},
        "geometry": {
            "mean_chord_m": aircraft.mean_chord_m,
            "span_m": aircraft.span_m,
            "wing_area_m2": aircraft.wing_area_m2,
        },
        "aerodynamics": {
            "CD0": d.cd0,
            "oswald_efficiency": d.oswald_efficiency,
            "CL0": d.cl0,
            "CL_alpha_per_rad": d.cl_alpha_per_rad,
            "Cm0": d.cm0,
            "Cm_alpha_per_rad": d.cm_alpha_per_rad,
            "Cm_q_per_rad": d.cm_q_per_rad,
            "Cm_delta_e_per_rad": d.cm_delta_e_per_rad,
            "alpha_min_deg": math.degrees(aircraft.alpha_min_rad),
            "alpha_max_deg": math.degrees(aircraft.alpha_max_rad),
        },
        "propulsion": {
            "thrust_max_N": aircraft.thrust_max_N,
            "thrust_idle_N": aircraft.thrust_idle_N,
            "thrust_offset_z_m": aircraft.thrust_offset_z_m,
        },
        "controls": {
            "elevator_min_deg": math.degrees(aircraft.elevator_min_rad),
            "elevator_max_deg": math.degrees(aircraft.elevator_max_rad),
        },
        "sources": dict(aircraft.sources),
    }
    similarity: dict[str, Any] = {}
    if aircraft.scale is not None:
        similarity = {"scale": aircraft.scale, "full_scale_name": aircraft.full_scale_name}
    if aircraft.cruise_altitude_m is not None:
        similarity["cruise_altitude_m"] = aircraft.cruise_altitude_m
    if similarity:
        data["similarity"] = similarity
    if aircraft.engine is not None:
        e = aircraft.engine
        data["engine"] = {
            "name": e.name,
            "spool_up_time_constant_s": e.spool_up_time_constant_s,
            "spool_down_time_constant_s": e.spool_down_time_constant_s,
            "thrust_rate_limit_Nps": e.thrust_rate_limit_Nps,
            "fuel_flow_idle_kgpmin": e.fuel_flow_idle_kgps * 60.0,
            "fuel_flow_max_kgpmin": e.fuel_flow_max_kgps * 60.0,
            "fuel_capacity_kg": e.fuel_capacity_kg,
        }
    if aircraft.actuator is not None:
        data["actuator"] = {
            "time_constant_s": aircraft.actuator.time_constant_s,
            "rate_limit_degps": math.degrees(aircraft.actuator.rate_limit_radps),
        }
    if aircraft.sensors:
        by_signal = {
            signal: (name, unit, factor)
            for name, (signal, unit, factor) in _SENSOR_FILE_UNITS.items()
        }
        data["sensors"] = {}
        for sensor in aircraft.sensors:
            name, unit, factor = by_signal[sensor.signal]
            data["sensors"][name] = {
                f"noise_std_{unit}": sensor.noise_std / factor,
                f"bias_{unit}": sensor.bias / factor,
                f"resolution_{unit}": sensor.resolution / factor,
                "rate_hz": sensor.rate_hz,
                "delay_s": sensor.delay_s,
            }
    tables = {
        k: {n: float(v) if isinstance(v, int | float) else v for n, v in t.items()}
        for k, t in data.items()
    }
    if aircraft.elevator_calibration is not None:
        calibration = aircraft.elevator_calibration
        elevator: dict[str, Any] = {
            "pwm_us": [float(v) for v in calibration.pwm_us],
            "deflection_deg": [math.degrees(v) for v in calibration.deflection_rad],
        }
        if calibration.channel is not None:
            elevator["channel"] = calibration.channel
        tables["calibration"] = {"elevator": elevator}
    if aircraft.aero_tables is not None:
        aero = tables["aerodynamics"]
        table_data = _tables_to_data(aircraft.aero_tables)
        aero["tables"] = table_data
        # the file's rule: the linear fields' alpha range lies inside the tables'
        low, high = table_data["alpha_deg"][0], table_data["alpha_deg"][-1]
        aero["alpha_min_deg"] = max(low, min(aero["alpha_min_deg"], high))
        aero["alpha_max_deg"] = min(high, max(aero["alpha_max_deg"], low))
    return tables


def _tables_to_data(t: AeroTables) -> dict[str, Any]:
    """``[aerodynamics.tables]`` of a model file from :class:`AeroTables` (degrees)."""
    data: dict[str, Any] = {"alpha_deg": [math.degrees(v) for v in t.alpha_rad]}
    for name, values in (("CL", t.lift), ("CD", t.drag), ("Cm", t.pitching_moment)):
        if values is not None:
            data[name] = [float(v) for v in values]
    if t.elevator_rad is not None and t.pitching_moment_elevator is not None:
        data["elevator_deg"] = [math.degrees(v) for v in t.elevator_rad]
        data["Cm_elevator"] = [[float(v) for v in row] for row in t.pitching_moment_elevator]
    return data


def write_aircraft(
    aircraft: Aircraft,
    path: str | os.PathLike[str],
    *,
    header: str = "",
    overwrite: bool = False,
) -> Path:
    """Write an aircraft as a model file, atomically, after checking that it reads back.

    Parameters
    ----------
    aircraft
        The aircraft; its ``sources`` should say where changed values came from.
    path
        Destination ``.toml`` file; its folder must exist.
    header
        Comment text put at the top of the file (each line is prefixed with ``# ``): say where
        the values came from.
    overwrite
        Replace an existing file. Off by default, so an input is never overwritten by accident.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    ModelFileError
        If the file exists (and ``overwrite`` is off), its folder is missing, or the aircraft
        does not validate as a model file.
    """
    target = Path(path)
    if target.exists() and not overwrite:
        raise ModelFileError(
            f"{shown(target)}: exists already; gffsim never overwrites a model file"
        )
    if not target.parent.is_dir():
        raise ModelFileError(f"{shown(target)}: the folder {shown(target.parent)} does not exist")
    data = aircraft_to_data(aircraft)
    parse_aircraft(data, origin=shown(target))  # it must read back before it is written
    comment = "".join(f"# {line}".rstrip() + "\n" for line in header.splitlines())
    with atomic_text_writer(target) as stream:
        stream.write(comment + ("\n" if comment else "") + tomli_w.dumps(data))
    return target
