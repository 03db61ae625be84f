"""ArduPilot DataFlash logs (``.bin``), read through pymavlink's DFReader.

The log's clock is kept: every message's ``TimeUS`` (microseconds since boot) times 1e-6 is its
time in seconds, so the rows of the flight data match the log. Where each channel comes from
(ArduPilot's log message documentation, ``ardupilot.org/plane/docs/logmessages.html``):

- ``theta_rad``: ATT.Pitch [deg]; without ATT, the EKF's XKF1.Pitch (EKF3, core 0), then
  NKF1.Pitch (EKF2, older logs), then AHR2.Pitch.
- ``pitch_rate_radps``: IMU.GyrY [rad/s] (instance 0). No other message carries the body pitch
  rate: XKF1 and AHR2 log attitude, not rates.
- ``a_x_mps2``, ``a_z_mps2``: IMU.AccX, IMU.AccZ [m/s^2], body axes, z down (about -9.8 in
  level flight); ``nz_g = -AccZ / g0``.
- ``airspeed_mps``: ARSP.Airspeed [m/s] is ArduPilot's raw pitot airspeed,
  ``sqrt(ARSPD_RATIO dp)`` (AP_Airspeed::Log_Airspeed logs ``get_raw_airspeed``): an
  equivalent airspeed, sea-level density being in the ratio, unfiltered. It is made true
  with the density of BARO (``V = V_e sqrt(rho0 / rho)``), else with the standard-atmosphere
  density at the log's altitude; a note says which.
- ``alpha_rad``: AOA.AOA [deg].
- ``altitude_m`` above sea level: POS.Alt, else GPS.Alt (instance 0), else AHR2.Alt. BARO.Alt
  is relative to the ground at boot and is not used for it.
- ``pressure_Pa``, ``temperature_K``, ``density_kgpm3``: BARO.Press, BARO.Temp (the sensor's
  own temperature, often warmer than the outside air), rho = p / (R T).
- ``elevator_rad``: AETR.Elev, ArduPlane's elevator demand as a servo output scaled to
  +-4500 (Plane::Log_Write_AETR logs ``SRV_Channels::get_output_scaled(k_elevator)``, an
  angle-type output), turned into the elevator servo's pulse width with its
  SERVOn_MIN/TRIM/MAX/REVERSED as ArduPilot's SRV_Channel::pwm_from_angle does; else the pulse
  width RCOU.Cn [us] itself, of the servo that ``[calibration.elevator] channel`` names or
  SERVOn_FUNCTION finds (19 elevator; 77/78 elevons, un-reversed about their trims and
  averaged). The pulse width becomes a deflection through the aircraft's
  ``[calibration.elevator]`` table. Without an aircraft the pulse width is kept as
  ``elevator_pwm_us``.
- ``throttle``: AETR.Thr [%] / 100.
- ``thrust_N``: no ArduPilot message carries thrust. It is a constant given by the caller
  (``thrust_N=``, which replaces any thrust channel), else left out (identification can
  estimate it). A log written by gffsim (:mod:`gffsim.flightdata.dataflash`) carries the
  simulated thrust and distance in its own message GFFS.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import sys
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.atmosphere import (
    GAS_CONSTANT_JPKGK,
    GRAVITY_MPS2,
    SEA_LEVEL_PRESSURE_PA,
    SEA_LEVEL_TEMPERATURE_K,
    density_kgpm3,
)
from gffsim.errors import InputError, shown
from gffsim.flightdata.data import CHANNEL_UNITS, FlightData
from gffsim.flightdata.logsummary import LogSummary, summarize_messages

if TYPE_CHECKING:
    from gffsim.aircraft.model import Aircraft, ElevatorCalibration

__all__ = [
    "ANGLE_OUTPUT_RANGE",
    "DATAFLASH_CARRIERS",
    "LOGS_EXTRA",
    "extract_dataflash",
    "log_summary",
    "pwm_from_scaled",
    "read_dataflash",
    "scaled_from_pwm",
]

LOGS_EXTRA = 'pip install "gffsim[logs]"'
ANGLE_OUTPUT_RANGE = 4500.0
"""ArduPilot's angle-type servo outputs (elevator, aileron) run over +-4500 (SRV_Channel)."""
SERVO_FUNCTION_ELEVATOR = 19
SERVO_FUNCTIONS_ELEVONS = (77, 78)  # elevon left, elevon right
# ArduPilot's defaults of SERVOn_MIN/TRIM/MAX [us] and SERVOn_REVERSED
_SERVO_DEFAULTS = (1100.0, 1500.0, 1900.0, 0.0)
_KELVIN = 273.15
_NO_PULSE_US = 500.0  # a pulse width below this is no pulse (every servo protocol is above)
SEA_LEVEL_DENSITY_KGPM3 = SEA_LEVEL_PRESSURE_PA / (GAS_CONSTANT_JPKGK * SEA_LEVEL_TEMPERATURE_K)

# gffsim channel -> the log messages that would carry it, first choice first
DATAFLASH_CARRIERS: Mapping[str, str] = {
    "airspeed_mps": "ARSP.Airspeed",
    "alpha_rad": "AOA.AOA",
    "theta_rad": "ATT.Pitch, XKF1.Pitch, NKF1.Pitch or AHR2.Pitch",
    "pitch_rate_radps": "IMU.GyrY",
    "altitude_m": "POS.Alt, GPS.Alt or AHR2.Alt",
    "elevator_rad": "AETR.Elev or RCOU.Cn",
    "thrust_N": "--thrust-N: no ArduPilot message carries thrust",
    "throttle": "AETR.Thr",
    "nz_g": "IMU.AccZ",
    "a_x_mps2": "IMU.AccX",
    "a_z_mps2": "IMU.AccZ",
    "pressure_Pa": "BARO.Press",
    "temperature_K": "BARO.Temp",
    "density_kgpm3": "BARO.Press and BARO.Temp",
}
# messages and fields read; the instance field (if any) selects instance 0
_FIELDS: Mapping[str, tuple[str, ...]] = {
    "ATT": ("Pitch",),
    "XKF1": ("Pitch",),
    "NKF1": ("Pitch",),
    "AHR2": ("Pitch", "Alt"),
    "IMU": ("GyrY", "AccX", "AccZ"),
    "ARSP": ("Airspeed",),
    "AOA": ("AOA",),
    "POS": ("Alt",),
    "GPS": ("Alt",),
    "BARO": ("Press", "Temp", "Alt"),
    "AETR": ("Elev", "Thr"),
    "RCOU": tuple(f"C{n}" for n in range(1, 33)),
    "GFFS": ("Thr", "Dist"),
}
_INSTANCE_FIELDS = ("I", "C")


@dataclass
class _Log:
    """What one pass over a DataFlash file found."""

    source: str
    times_s: dict[str, list[float]] = field(default_factory=dict)
    fields: dict[str, dict[str, list[float]]] = field(default_factory=dict)
    stamps_s: dict[str, list[float]] = field(default_factory=dict)
    params: dict[str, float] = field(default_factory=dict)

    def has(self, message: str) -> bool:
        return bool(self.stamps_s.get(message))

    def series(self, message: str, name: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Time [s] and values of one field, in time order, NaN values dropped (empty when
        this log's format of the message has no such field)."""
        if name not in self.fields.get(message, {}):
            return np.empty(0), np.empty(0)
        t = np.asarray(self.stamps_s[message], dtype=np.float64)
        v = np.asarray(self.fields[message][name], dtype=np.float64)
        keep = np.isfinite(t) & np.isfinite(v)
        t, v = t[keep], v[keep]
        order = np.argsort(t, kind="stable")
        return t[order], v[order]


def _import_dfreader() -> Any:
    try:
        from pymavlink import DFReader
    except ImportError as error:
        import importlib.util

        if importlib.util.find_spec("pymavlink") is not None:  # installed, but broken
            raise InputError(
                f"pymavlink is installed but does not import ({shown(error)}); reinstall it: "
                f"{LOGS_EXTRA}"
            ) from None
        raise InputError(
            f"reading an ArduPilot DataFlash log needs pymavlink: {LOGS_EXTRA}"
        ) from None
    return DFReader


MAX_LOG_BYTES = 4 * 1024**3
"""Largest log read [bytes] (pymavlink maps the whole file into memory)."""


def _scan(path: str | os.PathLike[str], *, every_message: bool = False) -> _Log:
    """One pass over the file: the fields of :data:`_FIELDS` and PARM; with ``every_message``
    also every other message's time stamps (for :func:`log_summary`)."""
    from gffsim.fileio import check_regular_input

    target = check_regular_input(path, what="DataFlash log", max_bytes=MAX_LOG_BYTES)
    reader_module = _import_dfreader()
    log = _Log(source=shown(target))
    if target.stat().st_size == 0:
        raise InputError(f"{log.source}: not an ArduPilot DataFlash log (the file is empty)")
    wanted = None if every_message else [*_FIELDS, "PARM"]
    try:
        with _quiet_stderr():  # pymavlink prints each bad byte it skips
            reader = reader_module.DFReader_binary(str(target), zero_time_base=False)
            _check_complete(log.source, reader)  # on the index, before any message is parsed
            while True:
                message = reader.recv_msg() if wanted is None else reader.recv_match(type=wanted)
                if message is None:
                    break
                _collect(log, message)
    except InputError:
        raise
    except Exception as error:  # a damaged file raises whatever the struct module raises
        raise InputError(
            f"{log.source}: not a readable ArduPilot DataFlash log ({type(error).__name__}: "
            f"{shown(str(error))[:120]})"
        ) from None
    if not log.times_s and not reader.params:
        raise InputError(f"{log.source}: not an ArduPilot DataFlash log (no messages found)")
    log.params = {str(k): float(v) for k, v in reader.params.items()}
    return log


def _check_complete(source: str, reader: Any) -> None:
    """Refuse a log whose messages do not add up to its size: bytes were skipped (corrupt)
    or the last message is cut off (truncated). Uses the reader's index (counts, formats)."""
    counts, formats = getattr(reader, "counts", None), getattr(reader, "formats", None)
    if not isinstance(counts, list) or not isinstance(formats, dict):
        return  # another pymavlink layout: nothing to check against
    size = int(reader.data_len)
    parsed = sum(n * int(formats[i].len) for i, n in enumerate(counts) if n and i in formats)
    if parsed == 0:
        raise InputError(f"{source}: not an ArduPilot DataFlash log (no messages found)")
    if parsed > size:
        raise InputError(
            f"{source}: the DataFlash log is truncated: its last message is cut off at the "
            f"end of the file ({size} bytes)"
        )
    if parsed < size:
        raise InputError(
            f"{source}: the DataFlash log is corrupt: {size - parsed} of its {size} bytes are "
            "not part of any message"
        )


@contextlib.contextmanager
def _quiet_stderr() -> Iterator[None]:
    """Send file descriptor 2 to nowhere for the duration (C code writes to it directly)."""
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError, AttributeError):
        yield
        return
    try:
        with open(os.devnull, "wb") as sink:
            os.dup2(sink.fileno(), 2)
            with contextlib.redirect_stderr(io.StringIO()):
                yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def _collect(log: _Log, message: Any) -> None:
    kind = message.get_type()
    stamp = getattr(message, "TimeUS", None)
    t = float(stamp) * 1e-6 if stamp is not None else math.nan
    log.times_s.setdefault(kind, []).append(t)
    wanted = _FIELDS.get(kind)
    if wanted is None:
        return
    for name in _INSTANCE_FIELDS:
        instance = getattr(message, name, None)
        if instance is not None:
            if int(instance) != 0:
                return
            break
    columns = log.fields.setdefault(kind, {})
    present = message.get_fieldnames()
    log.stamps_s.setdefault(kind, []).append(t)
    for name in wanted:
        if name in present:
            value = getattr(message, name)
            columns.setdefault(name, []).append(float(value) if value is not None else math.nan)
    # a field missing from this format (RCOU has 14 or 16 or 32 channels): keep columns aligned
    count = len(log.stamps_s[kind])
    for values in columns.values():
        while len(values) < count:
            values.append(math.nan)


# -- the servo mapping ------------------------------------------------------------------------
def _servo(params: Mapping[str, float], n: int) -> tuple[float, float, float, bool]:
    low, trim, high, rev = (
        params.get(f"SERVO{n}_{key}", default)
        for key, default in zip(("MIN", "TRIM", "MAX", "REVERSED"), _SERVO_DEFAULTS, strict=True)
    )
    return float(low), float(trim), float(high), bool(rev)


def pwm_from_scaled(
    scaled: ArrayLike, *, min_us: float, trim_us: float, max_us: float, reversed_: bool = False
) -> NDArray[np.float64]:
    """The servo pulse width of an angle-type output, as ArduPilot's SRV_Channel computes it.

    ``pwm = trim + s (max - trim) / 4500`` for ``s > 0`` and ``trim + s (trim - min) / 4500``
    otherwise, with ``s`` negated when the servo is reversed (SRV_Channel::pwm_from_angle;
    ArduPilot truncates the offset from trim to whole microseconds, gffsim keeps the fraction).

    Parameters
    ----------
    scaled
        The output as logged in AETR (``-4500`` to ``4500``).
    min_us, trim_us, max_us
        SERVOn_MIN, SERVOn_TRIM, SERVOn_MAX [us].
    reversed_
        SERVOn_REVERSED.

    Returns
    -------
    ndarray
        Pulse widths [us].
    """
    s = np.clip(np.asarray(scaled, dtype=np.float64), -ANGLE_OUTPUT_RANGE, ANGLE_OUTPUT_RANGE)
    if reversed_:
        s = -s
    above = trim_us + s * (max_us - trim_us) / ANGLE_OUTPUT_RANGE
    below = trim_us + s * (trim_us - min_us) / ANGLE_OUTPUT_RANGE
    return np.where(s > 0, above, below)


def scaled_from_pwm(
    pwm_us: ArrayLike, *, min_us: float, trim_us: float, max_us: float, reversed_: bool = False
) -> NDArray[np.float64]:
    """The inverse of :func:`pwm_from_scaled`: the angle output (+-4500) of a pulse width.

    Parameters
    ----------
    pwm_us
        Pulse widths [us].
    min_us, trim_us, max_us
        SERVOn_MIN, SERVOn_TRIM, SERVOn_MAX [us].
    reversed_
        SERVOn_REVERSED.

    Returns
    -------
    ndarray
        The scaled output, ``-4500`` to ``4500``.
    """
    pwm = np.asarray(pwm_us, dtype=np.float64)
    s = np.where(
        pwm > trim_us,
        (pwm - trim_us) * ANGLE_OUTPUT_RANGE / (max_us - trim_us),
        (pwm - trim_us) * ANGLE_OUTPUT_RANGE / (trim_us - min_us),
    )
    return -s if reversed_ else s


def _elevator_servos(
    params: Mapping[str, float], calibration: ElevatorCalibration | None
) -> tuple[int, ...] | None:
    """The servo number(s) of the elevator: the calibration's channel, else SERVOn_FUNCTION."""
    if calibration is not None and (calibration.channel or "").startswith("RCOU.C"):
        return (int(str(calibration.channel)[len("RCOU.C") :]),)
    functions = {
        int(name[5:].split("_", 1)[0]): int(value)
        for name, value in params.items()
        if name.startswith("SERVO") and name.endswith("_FUNCTION") and name[5:-9].isdigit()
    }
    elevator = sorted(n for n, f in functions.items() if f == SERVO_FUNCTION_ELEVATOR)
    if elevator:
        return (elevator[0],)
    elevons = tuple(
        next(iter(sorted(n for n, f in functions.items() if f == code)), 0)
        for code in SERVO_FUNCTIONS_ELEVONS
    )
    if all(elevons):
        return elevons
    return None


def _elevator_pwm(
    log: _Log, calibration: ElevatorCalibration | None
) -> tuple[tuple[NDArray[np.float64], NDArray[np.float64]], str] | None:
    """The elevator servo's pulse width (time, us) and where it came from, or None."""
    servos = _elevator_servos(log.params, calibration)
    if log.has("AETR") and servos is not None:
        t, scaled = log.series("AETR", "Elev")
        low, trim, high, rev = _servo(log.params, servos[0])
        if len(servos) == 2:  # elevons: the mixer reverses each; the pitch demand is not
            rev = False
        pwm = pwm_from_scaled(scaled, min_us=low, trim_us=trim, max_us=high, reversed_=rev)
        return (t, pwm), f"AETR.Elev through SERVO{servos[0]}_MIN/TRIM/MAX/REVERSED"
    if log.has("RCOU") and servos is not None:
        fields = log.fields["RCOU"]
        if any(f"C{n}" not in fields for n in servos):
            return None
        if len(servos) == 1:
            t, pwm = log.series("RCOU", f"C{servos[0]}")
            return (t, pwm), f"RCOU.C{servos[0]}"
        # elevons: each un-reversed about its trim, then the two averaged (the pitch part)
        parts = []
        for n in servos:
            t, raw = log.series("RCOU", f"C{n}")
            low, trim, high, rev = _servo(log.params, n)
            s = scaled_from_pwm(raw, min_us=low, trim_us=trim, max_us=high, reversed_=rev)
            parts.append(pwm_from_scaled(s, min_us=low, trim_us=trim, max_us=high))
        a, b = servos
        return (t, 0.5 * (parts[0] + parts[1])), f"RCOU.C{a} and RCOU.C{b} (elevons, averaged)"
    return None


# -- the channels -----------------------------------------------------------------------------
@dataclass
class _Channels:
    series: dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)
    origins: dict[str, str] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    missing: dict[str, str] = field(default_factory=dict)

    def add(
        self, name: str, pair: tuple[NDArray[np.float64], NDArray[np.float64]], origin: str
    ) -> None:
        if pair[0].size == 0:
            self.missing[name] = f"{origin} (logged, but with no finite value)"
            return
        self.series[name] = pair
        self.units[name] = CHANNEL_UNITS.get(name, "us" if name.endswith("_us") else "1")
        self.origins[name] = origin


def _channels(
    log: _Log, *, aircraft: Aircraft | None, thrust_N: float | None, strict: bool
) -> _Channels:
    out = _Channels()
    first = _first_of

    name = first(log, (("ATT", "Pitch"), ("XKF1", "Pitch"), ("NKF1", "Pitch"), ("AHR2", "Pitch")))
    if name:
        t, v = log.series(*name)
        out.add("theta_rad", (t, np.radians(v)), ".".join(name))
    if log.has("IMU"):
        t, gy = log.series("IMU", "GyrY")
        out.add("pitch_rate_radps", (t, gy), "IMU.GyrY (instance 0)")
        t, ax = log.series("IMU", "AccX")
        out.add("a_x_mps2", (t, ax), "IMU.AccX (instance 0)")
        t, az = log.series("IMU", "AccZ")
        out.add("a_z_mps2", (t, az), "IMU.AccZ (instance 0)")
        out.add("nz_g", (t, -az / GRAVITY_MPS2), "-IMU.AccZ / g0")
    if log.has("AOA"):
        t, a = log.series("AOA", "AOA")
        out.add("alpha_rad", (t, np.radians(a)), "AOA.AOA")
    name = first(log, (("POS", "Alt"), ("GPS", "Alt"), ("AHR2", "Alt")))
    if name:
        out.add("altitude_m", log.series(*name), ".".join(name) + " (above sea level)")
    if log.has("BARO"):
        t, p = log.series("BARO", "Press")
        tp, temperature_c = log.series("BARO", "Temp")
        out.add("pressure_Pa", (t, p), "BARO.Press")
        out.add("temperature_K", (tp, temperature_c + _KELVIN), "BARO.Temp + 273.15")
        if t.size and tp.size:
            rho = p / (GAS_CONSTANT_JPKGK * np.interp(t, tp, temperature_c + _KELVIN))
            out.add("density_kgpm3", (t, rho), "BARO.Press / (R BARO.Temp)")
        out.notes.append(
            "BARO.Alt is relative to the ground at boot, so altitude_m comes from "
            "POS/GPS/AHR2; BARO.Temp is the barometer's own temperature, often warmer than "
            "the outside air (density 1 % low per 3 K)"
        )
    if log.has("ARSP"):
        t, eas = log.series("ARSP", "Airspeed")
        if "density_kgpm3" in out.series:
            tr, rho = out.series["density_kgpm3"]
            how = "the density of BARO"
        elif "altitude_m" in out.series:
            tr, h = out.series["altitude_m"]
            rho = density_kgpm3(h)
            how = "the standard-atmosphere density at altitude_m (the log has no BARO)"
        else:
            tr, rho = t, np.full_like(t, SEA_LEVEL_DENSITY_KGPM3)
            how = "the sea-level density (the log has no BARO and no altitude: V is EAS)"
        tas = eas * np.sqrt(SEA_LEVEL_DENSITY_KGPM3 / np.interp(t, tr, rho))
        out.add("airspeed_mps", (t, tas), "ARSP.Airspeed (equivalent) made true")
        out.notes.append(
            f"airspeed_mps: ARSP.Airspeed is equivalent airspeed, made true with {how}"
        )
    calibration = aircraft.elevator_calibration if aircraft is not None else None
    elevator = _elevator_pwm(log, calibration)
    if elevator is not None:
        (t, pwm), origin = elevator
        silent = pwm < _NO_PULSE_US  # ArduPilot logs 0 while an output sends no pulse
        if silent.any():
            out.notes.append(
                f"elevator: {int(silent.sum())} samples of {origin} carry no servo pulse "
                f"(below {_NO_PULSE_US:g} us) and are left out"
            )
            t, pwm = t[~silent], pwm[~silent]
        if calibration is not None:
            out.add(
                "elevator_rad",
                (t, calibration.deflection(pwm)),
                f"{origin}, [calibration.elevator]",
            )
            low, high = calibration.pwm_us[0], calibration.pwm_us[-1]
            outside = int(np.count_nonzero((pwm < low) | (pwm > high)))
            if outside:
                out.notes.append(
                    f"elevator_rad: {outside} pulse widths lie outside [calibration.elevator] "
                    f"({low:g} to {high:g} us) and are held at its end values"
                )
        elif aircraft is not None and strict:
            raise InputError(
                f"{log.source}: the elevator is logged as a servo pulse width ({origin}); "
                f"aircraft '{shown(aircraft.name)}' has no [calibration.elevator] table "
                "(pwm_us, deflection_deg) to turn it into a deflection"
            )
        else:
            out.add("elevator_pwm_us", (t, pwm), origin)
            out.missing["elevator_rad"] = f"{origin} and the aircraft's [calibration.elevator]"
    elif log.has("AETR") or log.has("RCOU"):
        out.missing["elevator_rad"] = (
            "AETR.Elev or RCOU.Cn of the elevator servo: no SERVOn_FUNCTION is 19 (or 77/78 "
            'elevons); name it with channel = "RCOU.Cn" in [calibration.elevator]'
        )
    if log.has("AETR"):
        t, thr = log.series("AETR", "Thr")
        out.add("throttle", (t, thr / 100.0), "AETR.Thr / 100")
    if log.has("GFFS"):
        t, thrust = log.series("GFFS", "Thr")
        out.add("thrust_N", (t, thrust), "GFFS.Thr (written by gffsim)")
        t, dist = log.series("GFFS", "Dist")
        out.add("distance_m", (t, dist), "GFFS.Dist (written by gffsim)")
    for channel, carrier in DATAFLASH_CARRIERS.items():
        if channel not in out.series and channel not in out.missing and channel != "thrust_N":
            out.missing[channel] = carrier
    if thrust_N is not None:  # the given value replaces any thrust channel
        out.series.pop("thrust_N", None)
        out.origins["thrust_N"] = f"held at {thrust_N:g} N (given)"
        out.units["thrust_N"] = "N"
    elif "thrust_N" not in out.series:
        out.missing["thrust_N"] = DATAFLASH_CARRIERS["thrust_N"]
    return out


def _first_of(log: _Log, options: Sequence[tuple[str, str]]) -> tuple[str, str] | None:
    for message, name in options:
        if log.has(message) and name in log.fields.get(message, {}):
            return message, name
    return None


def extract_dataflash(
    path: str | os.PathLike[str],
    *,
    aircraft: Aircraft | None = None,
) -> tuple[
    dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]], dict[str, str], dict[str, str]
]:
    """The channels of a DataFlash log at their own message times, before resampling.

    Parameters
    ----------
    path
        The ``.bin`` file.
    aircraft
        The aircraft flown, for its ``[calibration.elevator]``; None keeps the elevator's pulse
        width (``elevator_pwm_us``).

    Returns
    -------
    series
        Channel -> (time [s since boot], values in SI), each in time order.
    units
        Channel -> unit.
    origins
        Channel -> the log field it came from.

    Raises
    ------
    InputError
        If pymavlink is missing, or the file is not a DataFlash log, is corrupt or truncated.
    """
    found = _channels(_scan(path), aircraft=aircraft, thrust_N=None, strict=True)
    return found.series, found.units, found.origins


def read_dataflash(
    path: str | os.PathLike[str],
    *,
    aircraft: Aircraft | str | None = None,
    rate_hz: float | None = None,
    start_s: float | None = None,
    end_s: float | None = None,
    thrust_N: float | None = None,
    max_gap_s: float | None = None,
    require: Sequence[str] = (),
) -> FlightData:
    """An ArduPilot DataFlash log as flight data on one time base (the log's own clock).

    Parameters
    ----------
    path
        The ``.bin`` file.
    aircraft
        The aircraft flown (an :class:`~gffsim.aircraft.Aircraft`, a built-in name or a model
        file), for its ``[calibration.elevator]`` table; None keeps the elevator as its pulse
        width ``elevator_pwm_us``.
    rate_hz
        Sample rate of the time base [Hz]; None: the fastest channel's median rate.
    start_s, end_s
        The window to keep [s since boot]; None for the log's start or end.
    thrust_N
        Thrust held constant over the log [N], for a log without a thrust channel; None
        leaves thrust out (identification can estimate it).
    max_gap_s
        Longest silence of a channel that is interpolated over [s]; None: a few times its own
        median interval. Longer silences are NaN and listed in :attr:`FlightData.gaps`.
    require
        Channels the caller needs; a missing one is an error naming the log message that
        would carry it.

    Returns
    -------
    FlightData
        Channels in SI (see the module docstring for where each comes from), ``source`` the
        file, ``notes`` what was converted and how.

    Raises
    ------
    InputError
        If pymavlink is missing; the file is not a readable DataFlash log (corrupt, truncated);
        a required channel is missing (the message names the log message that would carry
        it); the aircraft has no ``[calibration.elevator]`` while the log has the elevator as
        a pulse width; or the log has no channel gffsim reads.
    """
    from gffsim.flightdata.resample import resample_series

    plane = _aircraft(aircraft)
    log = _scan(path)
    found = _channels(log, aircraft=plane, thrust_N=thrust_N, strict=True)
    _check_required(log.source, found, require)
    if not found.series:
        raise InputError(
            f"{log.source}: the log has none of the channels gffsim reads "
            f"({', '.join(sorted(DATAFLASH_CARRIERS))})"
        )
    if thrust_N is not None:
        _check_thrust(thrust_N)
    notes = list(found.notes)
    notes += [
        f"{name} not in the log (it would come from {c})" for name, c in found.missing.items()
    ]
    data = resample_series(
        found.series,
        found.units,
        rate_hz=rate_hz,
        max_gap_s=max_gap_s,
        start_s=start_s,
        end_s=end_s,
        source=log.source,
        aircraft=plane.name if plane is not None else None,
        notes=notes,
        origins=found.origins,
    )
    if thrust_N is not None:
        data = data.with_channels(
            {"thrust_N": np.full(data.n_samples, float(thrust_N))},
            origins={"thrust_N": found.origins["thrust_N"]},
        )
    return data


def _aircraft(aircraft: Aircraft | str | None) -> Aircraft | None:
    if aircraft is None or not isinstance(aircraft, str | os.PathLike):
        return aircraft
    from gffsim.aircraft import load_aircraft

    return load_aircraft(aircraft)


def _check_thrust(thrust_N: float) -> None:
    if not (math.isfinite(thrust_N) and 0.0 <= thrust_N <= 1e7):
        raise InputError(f"thrust_N = {thrust_N!r} must be between 0 and 1e7 N")


def _check_required(source: str, found: _Channels, require: Sequence[str]) -> None:
    for name in require:
        if name in found.series or name in found.origins:
            continue
        carrier = found.missing.get(name, DATAFLASH_CARRIERS.get(name, "no ArduPilot message"))
        raise InputError(f"{source}: no {name} in the log (it would come from {carrier})")


def log_summary(
    path: str | os.PathLike[str], *, aircraft: Aircraft | str | None = None
) -> LogSummary:
    """What a DataFlash log holds: messages, counts, rates, gaps, channels found and missing.

    Parameters
    ----------
    path
        The ``.bin`` file.
    aircraft
        The aircraft flown, for its ``[calibration.elevator]``; None reports the elevator's
        pulse width without turning it into a deflection.

    Returns
    -------
    LogSummary
        Per message type: count, first and last time [s since boot], median rate, largest
        gap; the gffsim channels found (with their log fields) and those missing (with the
        messages that would carry them).

    Raises
    ------
    InputError
        If pymavlink is missing, or the file is not a readable DataFlash log.
    """
    log = _scan(path, every_message=True)
    found = _channels(log, aircraft=_aircraft(aircraft), thrust_N=None, strict=False)
    return LogSummary(
        source=log.source,
        kind="ArduPilot DataFlash",
        messages=summarize_messages(log.times_s),
        found=dict(found.origins),
        missing=dict(found.missing),
        parameters=len(log.params),
        notes=tuple(found.notes),
    )
