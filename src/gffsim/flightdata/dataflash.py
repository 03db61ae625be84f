"""Write a rehearsal (a simulate run, or flight data) as an ArduPilot DataFlash log (``.bin``).

The log is what an ArduPlane would record, so the same pipeline reads a rehearsal and a real
flight: pymavlink, MAVExplorer and UAV Log Viewer read it, and
:func:`gffsim.flightdata.ardupilot.read_dataflash` reads it back. The format is DataFlash's:
each message is the header bytes 0xA3 0x95, a type id, then its fields packed little-endian as
its FMT message declares; FMTU, UNIT and MULT give the units (ArduPilot's AP_Logger).

Messages written, one of each per sample (``TimeUS`` is the run's time in whole microseconds,
uint64, so a time is exact whenever the sample interval is a whole number of microseconds):

- FMT, UNIT, MULT, FMTU: the formats and units; MSG: "gffsim rehearsal of <aircraft>: <inputs>"
  (64 characters at most).
- PARM: the model file's main values (``GFF_MASS_KG``, ``GFF_CMQ``, ...), SERVO2_FUNCTION = 19
  (elevator) with SERVO2_MIN/TRIM/MAX/REVERSED from ``[calibration.elevator]``, SERVO3_FUNCTION
  = 70 (throttle), and any parameters the caller adds. Values as float64 ('d').
- ATT: Roll, Pitch, Yaw [deg], float64 (Roll and Yaw 0: a longitudinal run).
- IMU: GyrX/Y/Z [rad/s], AccX/Y/Z [m/s^2] (body specific force, z down), float64.
- ARSP: Airspeed, the equivalent airspeed [m/s] (as ArduPilot logs it), DiffPress [Pa], Temp
  [degC], float64.
- BARO: Alt [m] relative to the first sample (as ArduPilot's is to the ground at boot), Press
  [Pa], Temp [degC] of the standard atmosphere at the altitude, float64.
- POS: Lat, Lng [deg] (flying north from 0 N 0 E along the run's distance), Alt above sea level
  [m], float64.
- AOA: AOA, SSA [deg], float64.
- RCOU: C1..C14, pulse widths [us] as uint16, as ArduPilot logs them: whole microseconds
  (0.0625 deg of elevator on gff14's table). C2 is the elevator, C3 the throttle.
- AETR: Ail, Elev, Thr, Rudd, Flap: ArduPilot's scaled outputs (Elev -4500 to 4500 through
  SERVO2's range, Thr 0 to 100 %), float64, so the elevator reads back exactly.
- GFFS (gffsim's own, absent from real logs): Thr, the thrust [N], and Dist, the distance flown
  [m], float64.

Where the run has measured signals (``alpha_meas_rad`` beside ``alpha_rad``), the log carries
the measured ones, as a real log would.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from gffsim.atmosphere import GAS_CONSTANT_JPKGK, GRAVITY_MPS2, isa
from gffsim.errors import InputError, shown
from gffsim.flightdata.ardupilot import (
    SEA_LEVEL_DENSITY_KGPM3,
    SERVO_FUNCTION_ELEVATOR,
    scaled_from_pwm,
)
from gffsim.flightdata.data import FlightData

if TYPE_CHECKING:
    from gffsim.aircraft.model import Aircraft

__all__ = ["HEADER", "PARAMETER_NAMES", "write_dataflash"]

HEADER = b"\xa3\x95"
"""The two bytes that start every DataFlash message."""
_FMT_ID = 128
_KELVIN = 273.15
_EARTH_RADIUS_M = 6_378_137.0  # WGS 84 equatorial radius, for the latitude of the distance
_SERVO_THROTTLE = 70
_THROTTLE_PWM = (1100.0, 1900.0)
_RCOU_CHANNELS = 14
# DataFlash format characters -> numpy types (AP_Logger's LogStructure.h)
_TYPES = {
    "Q": "<u8",
    "d": "<f8",
    "f": "<f4",
    "H": "<u2",
    "B": "u1",
    "b": "i1",
    "n": "S4",
    "N": "S16",
    "Z": "S64",
}
# the aircraft's values written as PARM (16 characters at most, ArduPilot's limit)
PARAMETER_NAMES: Mapping[str, str] = {
    "GFF_MASS_KG": "mass_kg",
    "GFF_IYY_KGM2": "inertia_yy_kgm2",
    "GFF_CHORD_M": "mean_chord_m",
    "GFF_SPAN_M": "span_m",
    "GFF_AREA_M2": "wing_area_m2",
    "GFF_CD0": "aero.cd0",
    "GFF_OSWALD": "aero.oswald_efficiency",
    "GFF_CL0": "aero.cl0",
    "GFF_CLA": "aero.cl_alpha_per_rad",
    "GFF_CM0": "aero.cm0",
    "GFF_CMA": "aero.cm_alpha_per_rad",
    "GFF_CMQ": "aero.cm_q_per_rad",
    "GFF_CMDE": "aero.cm_delta_e_per_rad",
    "GFF_THR_MAX_N": "thrust_max_N",
    "GFF_THR_IDLE_N": "thrust_idle_N",
}


class _Format:
    """One message type: id, name, fields with their format characters, units, multipliers."""

    def __init__(self, type_id: int, name: str, fields: str, columns: str, units: str, mults: str):
        self.type_id, self.name, self.fields = type_id, name, fields
        self.columns = columns.split(",")
        self.units, self.mults = units, mults
        if not (len(self.columns) == len(fields) == len(units) == len(mults)):
            raise ValueError(f"format {name}: fields, columns, units and multipliers differ")
        self.dtype = np.dtype(
            [("head", "S2"), ("type", "u1")]
            + [(c, _TYPES[f]) for c, f in zip(self.columns, fields, strict=True)]
        )

    def fmt_record(self) -> tuple[Any, ...]:
        return (
            self.type_id,
            self.dtype.itemsize,
            self.name.encode("ascii"),
            self.fields.encode("ascii"),
            ",".join(self.columns).encode("ascii"),
        )

    def records(self, n: int, values: Mapping[str, Any]) -> NDArray[Any]:
        out = np.zeros(n, dtype=self.dtype)
        out["head"], out["type"] = HEADER, self.type_id
        for name, value in values.items():
            out[name] = value
        return out


_FMT = _Format(_FMT_ID, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns", "-----", "-----")
_FORMATS = (
    _Format(129, "UNIT", "QbZ", "TimeUS,Id,Label", "s--", "F--"),
    _Format(130, "MULT", "Qbd", "TimeUS,Id,Mult", "s--", "F--"),
    _Format(131, "FMTU", "QBNN", "TimeUS,FmtType,UnitIds,MultIds", "s---", "F---"),
    _Format(132, "PARM", "QNd", "TimeUS,Name,Value", "s--", "F--"),
    _Format(133, "ATT", "Qddd", "TimeUS,Roll,Pitch,Yaw", "sddh", "F000"),
    _Format(
        134, "IMU", "QBdddddd", "TimeUS,I,GyrX,GyrY,GyrZ,AccX,AccY,AccZ", "s#EEEooo", "F-000000"
    ),
    _Format(135, "ARSP", "QBddd", "TimeUS,I,Airspeed,DiffPress,Temp", "s#nPO", "F-000"),
    _Format(136, "BARO", "QBddd", "TimeUS,I,Alt,Press,Temp", "s#mPO", "F-000"),
    _Format(137, "POS", "Qddd", "TimeUS,Lat,Lng,Alt", "sDUm", "F000"),
    _Format(138, "AOA", "Qdd", "TimeUS,AOA,SSA", "sdd", "F00"),
    _Format(
        139,
        "RCOU",
        "Q" + "H" * _RCOU_CHANNELS,
        "TimeUS," + ",".join(f"C{n}" for n in range(1, _RCOU_CHANNELS + 1)),
        "s" + "Y" * _RCOU_CHANNELS,
        "F" + "-" * _RCOU_CHANNELS,
    ),
    _Format(140, "AETR", "Qddddd", "TimeUS,Ail,Elev,Thr,Rudd,Flap", "s-----", "F-----"),
    _Format(141, "GFFS", "Qdd", "TimeUS,Thr,Dist", "sNm", "F00"),
    _Format(142, "MSG", "QZ", "TimeUS,Message", "s-", "F-"),
)
_BY_NAME = {f.name: f for f in _FORMATS}
# ArduPilot's unit and multiplier letters (AP_Logger LogStructure.h), plus N for newtons
_UNITS = {
    "-": "",
    "#": "instance",
    "s": "s",
    "d": "deg",
    "h": "degheading",
    "D": "deglatitude",
    "U": "deglongitude",
    "E": "rad/s",
    "o": "m/s/s",
    "n": "m/s",
    "m": "m",
    "P": "Pa",
    "O": "degC",
    "Y": "us",
    "N": "N",
}
_MULTS = {"-": 0.0, "0": 1.0, "F": 1e-6}


def _channels(source: Any) -> tuple[NDArray[np.float64], dict[str, NDArray[np.float64]], Any]:
    """Time and channels of a SimulationResult or FlightData, measured ones in place of truth."""
    if isinstance(source, FlightData):
        return np.asarray(source.time_s), dict(source.channels), None
    columns = getattr(source, "columns", None)
    if columns is None or not hasattr(source, "table"):
        raise InputError(
            f"write_dataflash takes a simulate result or flight data, not {type(source).__name__}"
        )
    table = source.table()
    values = {name: table[:, k] for k, name in enumerate(columns)}
    time_s = values.pop("time_s")
    for name in list(values):
        if "_meas_" in name:  # alpha_meas_rad -> alpha_rad: what the sensor recorded
            values[name.replace("_meas_", "_", 1)] = values.pop(name)
    return time_s, values, source


def _accelerations(
    channels: dict[str, NDArray[np.float64]], result: Any, aircraft: Aircraft
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Body specific force a_x, a_z [m/s^2]: the data's; else a_z = -n_z g0 from the run's
    (perhaps measured) load factor and a_x from the observation model."""
    if "a_x_mps2" in channels and "a_z_mps2" in channels:
        return channels["a_x_mps2"], channels["a_z_mps2"]
    if result is None:
        raise InputError(
            "write_dataflash: the flight data has no a_x_mps2 and a_z_mps2 for IMU.AccX/AccZ"
        )
    from gffsim.dynamics.longitudinal import observations

    extra = getattr(result, "extra", {})
    y = observations(
        result.states,
        result.inputs,
        aircraft,
        gust_u_mps=extra.get("gust_u_mps"),
        gust_w_mps=extra.get("gust_w_mps"),
        mass_kg=extra.get("mass_kg"),
    )
    a_z = -channels["nz_g"] * GRAVITY_MPS2 if "nz_g" in channels else y["az_mps2"]
    return y["ax_mps2"], a_z


def _need(channels: Mapping[str, NDArray[np.float64]], name: str) -> NDArray[np.float64]:
    if name not in channels:
        raise InputError(f"write_dataflash: the data has no {name}, which the log needs")
    values = np.asarray(channels[name], dtype=np.float64)
    if not np.all(np.isfinite(values)):
        raise InputError(
            f"write_dataflash: {name} has values that are not finite; a log cannot hold them"
        )
    return values


def _servo_parameters(aircraft: Aircraft) -> dict[str, float]:
    calibration = aircraft.elevator_calibration
    if calibration is None:
        raise InputError(
            f"aircraft '{shown(aircraft.name)}' has no [calibration.elevator] table (pwm_us, "
            "deflection_deg): a DataFlash log records the elevator as a servo pulse width"
        )
    low, high = float(calibration.pwm_us[0]), float(calibration.pwm_us[-1])
    deflection = np.asarray(calibration.deflection_rad)
    zero = deflection.min() <= 0.0 <= deflection.max()
    trim = float(calibration.pulse_width(0.0)) if zero else 0.5 * (low + high)
    return {
        "SERVO2_FUNCTION": float(SERVO_FUNCTION_ELEVATOR),
        "SERVO2_MIN": low,
        "SERVO2_TRIM": trim,
        "SERVO2_MAX": high,
        "SERVO2_REVERSED": 0.0,
        "SERVO3_FUNCTION": float(_SERVO_THROTTLE),
        "SERVO3_MIN": _THROTTLE_PWM[0],
        "SERVO3_TRIM": _THROTTLE_PWM[0],
        "SERVO3_MAX": _THROTTLE_PWM[1],
        "SERVO3_REVERSED": 0.0,
    }


def _aircraft_parameters(aircraft: Aircraft) -> dict[str, float]:
    values = {}
    for name, path in PARAMETER_NAMES.items():
        obj: Any = aircraft
        for part in path.split("."):
            obj = getattr(obj, part)
        values[name] = float(obj)
    return values


def _check_parameters(parameters: Mapping[str, float]) -> dict[str, float]:
    checked = {}
    for name, value in parameters.items():
        if not (0 < len(name) <= 16 and name.isascii() and name.replace("_", "").isalnum()):
            raise InputError(
                f"write_dataflash: parameter name '{shown(name)}' must be 1 to 16 letters, "
                "digits or underscores"
            )
        number = float(value)
        if not math.isfinite(number):
            raise InputError(f"write_dataflash: parameter {name} = {value!r} is not finite")
        checked[name] = number
    return checked


def write_dataflash(
    source: Any,
    path: str | os.PathLike[str],
    *,
    aircraft: Aircraft | str | None = None,
    parameters: Mapping[str, float] | None = None,
) -> Path:
    """Write a simulate run (or flight data) as an ArduPilot DataFlash log, atomically.

    Parameters
    ----------
    source
        A :class:`gffsim.simulate.SimulationResult`, or :class:`FlightData` with the channels
        of a simulate CSV (``airspeed_mps``, ``alpha_rad``, ``theta_rad``, ``pitch_rate_radps``,
        ``altitude_m``, ``elevator_rad``, ``thrust_N``; ``distance_m``, ``a_x_mps2`` and
        ``a_z_mps2`` when the data has them). Sample times must be at least 0 and at least a
        microsecond apart.
    path
        The ``.bin`` file to write; its folder must exist.
    aircraft
        The aircraft (an :class:`~gffsim.aircraft.Aircraft`, a built-in name or a model file)
        for its ``[calibration.elevator]`` and the PARM values; None: the run's own aircraft.
    parameters
        Further PARM values (name of at most 16 characters -> value).

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    InputError
        If a channel the log needs is missing or not finite, the times are negative or closer
        than a microsecond, the aircraft has no ``[calibration.elevator]``, or a parameter is
        not a valid DataFlash name and finite value.
    """
    from gffsim.fileio import atomic_path, check_regular_target

    target = check_regular_target(path, label="DataFlash log")
    if not target.parent.is_dir():
        raise InputError(
            f"DataFlash log {shown(target)}: the folder {shown(target.parent)} does not exist"
        )
    time_s, channels, result = _channels(source)
    plane = _aircraft_of(aircraft, result)
    servo = _servo_parameters(plane)
    params = {**_aircraft_parameters(plane), **servo, **_check_parameters(parameters or {})}
    time_us = np.rint(np.asarray(time_s, dtype=np.float64) * 1e6)
    if time_us.size < 1 or not np.all(np.isfinite(time_us)) or time_us[0] < 0:
        raise InputError("write_dataflash: sample times must be finite and at least 0 s")
    if np.any(np.diff(time_us) < 1):
        raise InputError("write_dataflash: samples must be at least 1 microsecond apart")
    n = time_us.size
    stamp = time_us.astype(np.uint64)

    airspeed = _need(channels, "airspeed_mps")
    alpha = _need(channels, "alpha_rad")
    theta = _need(channels, "theta_rad")
    q = _need(channels, "pitch_rate_radps")
    altitude = _need(channels, "altitude_m")
    elevator = _need(channels, "elevator_rad")
    thrust = _need(channels, "thrust_N")
    distance = channels.get("distance_m", np.zeros(n))
    a_x, a_z = _accelerations(channels, result, plane)
    air = isa(altitude)
    pressure, temperature = np.asarray(air.pressure_Pa), np.asarray(air.temperature_K)
    density = pressure / (GAS_CONSTANT_JPKGK * temperature)  # as the reader computes it
    eas = airspeed * np.sqrt(density / SEA_LEVEL_DENSITY_KGPM3)
    calibration = plane.elevator_calibration
    assert calibration is not None  # _servo_parameters refused it otherwise
    pwm = np.asarray(calibration.pulse_width(elevator), dtype=np.float64)
    scaled = scaled_from_pwm(
        pwm, min_us=servo["SERVO2_MIN"], trim_us=servo["SERVO2_TRIM"], max_us=servo["SERVO2_MAX"]
    )
    span = plane.thrust_max_N - plane.thrust_idle_N
    throttle = np.clip((thrust - plane.thrust_idle_N) / span, 0.0, 1.0) if span > 0 else 0 * thrust
    rcou: dict[str, Any] = {f"C{k}": 0 for k in range(1, _RCOU_CHANNELS + 1)}
    rcou["C2"] = np.clip(np.rint(pwm), 0, 65535).astype(np.uint16)
    low, high = _THROTTLE_PWM
    rcou["C3"] = np.rint(low + throttle * (high - low)).astype(np.uint16)

    data = [
        _BY_NAME["ATT"].records(
            n, {"TimeUS": stamp, "Roll": 0.0, "Pitch": np.degrees(theta), "Yaw": 0.0}
        ),
        _BY_NAME["IMU"].records(n, {"TimeUS": stamp, "I": 0, "GyrY": q, "AccX": a_x, "AccZ": a_z}),
        _BY_NAME["ARSP"].records(
            n,
            {
                "TimeUS": stamp,
                "Airspeed": eas,
                "DiffPress": 0.5 * SEA_LEVEL_DENSITY_KGPM3 * eas**2,
                "Temp": temperature - _KELVIN,
            },
        ),
        _BY_NAME["BARO"].records(
            n,
            {
                "TimeUS": stamp,
                "Alt": altitude - altitude[0],
                "Press": pressure,
                "Temp": temperature - _KELVIN,
            },
        ),
        _BY_NAME["POS"].records(
            n,
            {
                "TimeUS": stamp,
                "Lat": np.degrees(distance / _EARTH_RADIUS_M),
                "Lng": 0.0,
                "Alt": altitude,
            },
        ),
        _BY_NAME["AOA"].records(n, {"TimeUS": stamp, "AOA": np.degrees(alpha), "SSA": 0.0}),
        _BY_NAME["RCOU"].records(n, {"TimeUS": stamp, **rcou}),
        _BY_NAME["AETR"].records(n, {"TimeUS": stamp, "Elev": scaled, "Thr": 100.0 * throttle}),
        _BY_NAME["GFFS"].records(n, {"TimeUS": stamp, "Thr": thrust, "Dist": distance}),
    ]
    body = _interleave(data)
    start = int(stamp[0])
    what = getattr(result, "maneuver", "none") if result is not None else "flight data"
    head = _head(start, params, f"gffsim rehearsal of {plane.name}: {what}")
    with atomic_path(target) as staged, open(staged, "wb") as stream:
        stream.write(head)
        stream.write(body)
    return target


def _aircraft_of(aircraft: Aircraft | str | None, result: Any) -> Aircraft:
    if aircraft is None:
        if result is None:
            raise InputError("write_dataflash: give the aircraft of the flight data")
        plane: Aircraft = result.aircraft
        return plane
    if isinstance(aircraft, str | os.PathLike):
        from gffsim.aircraft import load_aircraft

        return load_aircraft(aircraft)
    return aircraft


def _head(start_us: int, params: Mapping[str, float], text: str) -> bytes:
    """FMT of every message, then UNIT, MULT, FMTU, PARM and a MSG saying what the log is,
    stamped at the first sample."""
    formats = (_FMT, *_FORMATS)
    described = [f.fmt_record() for f in formats]
    fmt = _FMT.records(
        len(formats),
        {name: [row[k] for row in described] for k, name in enumerate(_FMT.columns)},
    )
    unit = _BY_NAME["UNIT"].records(
        len(_UNITS),
        {
            "TimeUS": start_us,
            "Id": [ord(c) for c in _UNITS],
            "Label": [v.encode("ascii") for v in _UNITS.values()],
        },
    )
    mult = _BY_NAME["MULT"].records(
        len(_MULTS),
        {"TimeUS": start_us, "Id": [ord(c) for c in _MULTS], "Mult": list(_MULTS.values())},
    )
    fmtu = _BY_NAME["FMTU"].records(
        len(formats) - 1,
        {
            "TimeUS": start_us,
            "FmtType": [f.type_id for f in _FORMATS],
            "UnitIds": [f.units.encode("ascii") for f in _FORMATS],
            "MultIds": [f.mults.encode("ascii") for f in _FORMATS],
        },
    )
    parm = _BY_NAME["PARM"].records(
        len(params),
        {
            "TimeUS": start_us,
            "Name": [k.encode("ascii") for k in params],
            "Value": list(params.values()),
        },
    )
    message = _BY_NAME["MSG"].records(
        1, {"TimeUS": start_us, "Message": text.encode("ascii", "replace")[:64]}
    )
    return b"".join(a.tobytes() for a in (fmt, unit, mult, fmtu, parm, message))


def _interleave(records: list[NDArray[Any]]) -> bytes:
    """One message of each type per sample, in sample order (row k: every type at sample k)."""
    rows = [np.frombuffer(r.tobytes(), dtype=np.uint8).reshape(r.size, -1) for r in records]
    return np.hstack(rows).tobytes()
