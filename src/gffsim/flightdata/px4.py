"""PX4 ULog files (``.ulg``), read through pyulog.

The log's clock is kept: each topic's ``timestamp`` (microseconds since boot) times 1e-6 is its
time in seconds. Where each channel comes from (PX4's uORB message definitions):

- ``theta_rad``: ``vehicle_attitude`` ``q`` (w, x, y, z; body FRD to earth NED, Hamilton),
  theta = asin(2 (q0 q2 - q3 q1)).
- ``pitch_rate_radps``: ``vehicle_angular_velocity`` ``xyz[1]``, else ``sensor_combined``
  ``gyro_rad[1]``.
- ``a_x_mps2``, ``a_z_mps2``: ``sensor_combined`` ``accelerometer_m_s2[0]``, ``[2]`` (body FRD,
  z down: about -9.8 in level flight); ``nz_g = -a_z / g0``.
- ``airspeed_mps``: ``airspeed_validated`` ``true_airspeed_m_s``, else ``airspeed``
  ``true_airspeed_m_s``.
- ``alpha_rad``: ``airflow_aoa`` ``aoa_rad`` (an angle-of-attack vane, PX4 1.13 and later).
- ``altitude_m`` above sea level: ``vehicle_global_position`` ``alt``, else
  ``vehicle_gps_position`` ``alt`` [mm], else ``sensor_gps`` ``altitude_msl_m``.
- ``pressure_Pa``, ``temperature_K``, ``density_kgpm3``: ``vehicle_air_data``
  ``baro_pressure_pa``, ``baro_temp_celcius`` (the barometer's own temperature) and ``rho``.
- ``elevator_rad``: the servo output that ``[calibration.elevator] channel`` names
  (``"actuator_outputs.output[5]"``, or ``"actuator_outputs[1].output[2]"`` for the second
  instance) through the calibration table: PX4's mixers do not say which output is the
  elevator. Without it the normalised pitch command is kept as ``pitch_command``
  (``actuator_controls_0`` ``control[1]``, or ``vehicle_torque_setpoint`` ``xyz[1]`` from PX4
  1.14, -1 to 1).
- ``throttle``: ``actuator_controls_0`` ``control[3]``, else ``vehicle_thrust_setpoint``
  ``xyz[0]``.
- ``thrust_N``: no topic carries it; a constant given by the caller, else left out.

A ULog cut off by a power loss cannot be told from a complete one: pyulog stops at the last
whole message, and the data up to there are read. Bytes that are not part of any message
(pyulog's ``file_corruption``) are refused.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from gffsim.atmosphere import GRAVITY_MPS2
from gffsim.errors import InputError, shown
from gffsim.flightdata.data import CHANNEL_UNITS, FlightData
from gffsim.flightdata.logsummary import LogSummary, summarize_messages

if TYPE_CHECKING:
    from gffsim.aircraft.model import Aircraft

__all__ = ["ULOG_CARRIERS", "read_ulog", "theta_from_quaternion", "ulog_summary"]

LOGS_EXTRA = 'pip install "gffsim[logs]"'
MAX_LOG_BYTES = 4 * 1024**3
"""Largest log read [bytes]."""
_KELVIN = 273.15
_ULOG_MAGIC = b"ULog\x01\x12\x35"

ULOG_CARRIERS: Mapping[str, str] = {
    "airspeed_mps": "airspeed_validated.true_airspeed_m_s or airspeed.true_airspeed_m_s",
    "alpha_rad": "airflow_aoa.aoa_rad",
    "theta_rad": "vehicle_attitude.q",
    "pitch_rate_radps": "vehicle_angular_velocity.xyz[1] or sensor_combined.gyro_rad[1]",
    "altitude_m": "vehicle_global_position.alt, vehicle_gps_position.alt or sensor_gps",
    "elevator_rad": "actuator_outputs.output[n] named by [calibration.elevator] channel",
    "thrust_N": "--thrust-N: no PX4 topic carries thrust",
    "throttle": "actuator_controls_0.control[3] or vehicle_thrust_setpoint.xyz[0]",
    "nz_g": "sensor_combined.accelerometer_m_s2[2]",
    "a_x_mps2": "sensor_combined.accelerometer_m_s2[0]",
    "a_z_mps2": "sensor_combined.accelerometer_m_s2[2]",
    "pressure_Pa": "vehicle_air_data.baro_pressure_pa",
    "temperature_K": "vehicle_air_data.baro_temp_celcius",
    "density_kgpm3": "vehicle_air_data.rho",
}
_OUTPUT_CHANNEL = re.compile(r"^actuator_outputs(?:\[(\d)\])?\.output\[(\d{1,2})\]$")

Series = tuple[NDArray[np.float64], NDArray[np.float64]]


def theta_from_quaternion(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Pitch angle of attitude quaternions (w, x, y, z), body to earth, Hamilton [rad].

    theta = asin(2 (w y - z x)) of the normalised quaternion, the 3-2-1 Euler pitch (clipped
    to +-pi/2 against rounding).

    Parameters
    ----------
    q
        Quaternions, shape ``(N, 4)``, w first.

    Returns
    -------
    ndarray
        theta [rad], shape ``(N,)``.
    """
    unit = q / np.linalg.norm(q, axis=1, keepdims=True)  # float32 in the log: |q| = 1 +- 1e-7
    w, x, y, z = (unit[:, k] for k in range(4))
    return np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))


class _Ulog:
    """The topics of one ULog, by name and instance."""

    def __init__(self, path: str | os.PathLike[str], *, every_topic: bool) -> None:
        from gffsim.fileio import check_regular_input

        target = check_regular_input(path, what="ULog file", max_bytes=MAX_LOG_BYTES)
        self.source = shown(target)
        try:
            from pyulog import ULog
        except ImportError:
            raise InputError(f"reading a PX4 ULog needs pyulog: {LOGS_EXTRA}") from None
        with open(target, "rb") as stream:
            head = stream.read(len(_ULOG_MAGIC))
        if head != _ULOG_MAGIC:
            raise InputError(f"{self.source}: not a PX4 ULog file (it does not start with ULog)")
        names = None if every_topic else list(_TOPICS)
        try:
            with contextlib.redirect_stdout(io.StringIO()):  # pyulog prints its warnings
                self.ulog = ULog(str(target), names)
        except Exception as error:  # a damaged file raises what its parser meets
            raise InputError(
                f"{self.source}: not a readable PX4 ULog ({type(error).__name__}: "
                f"{shown(str(error))[:120]})"
            ) from None
        if getattr(self.ulog, "file_corruption", False):
            raise InputError(
                f"{self.source}: the ULog is corrupt (pyulog found bytes that are not part of "
                "any message)"
            )
        self.topics: dict[tuple[str, int], dict[str, NDArray[Any]]] = {
            (d.name, int(d.multi_id)): d.data for d in self.ulog.data_list
        }
        if not any(data["timestamp"].size for data in self.topics.values()):
            raise InputError(
                f"{self.source}: the ULog holds no logged data (an empty log, or one cut off "
                "before its first data message)"
            )

    def field(self, topic: str, name: str, instance: int = 0) -> Series | None:
        data = self.topics.get((topic, instance))
        if data is None or name not in data or data["timestamp"].size == 0:
            return None
        t = data["timestamp"].astype(np.float64) * 1e-6
        v = data[name].astype(np.float64)
        keep = np.isfinite(v) & (data["timestamp"] > 0)
        return t[keep], v[keep]


# the topics read (every_topic=False keeps pyulog to these)
_TOPICS = (
    "vehicle_attitude",
    "vehicle_angular_velocity",
    "sensor_combined",
    "airspeed",
    "airspeed_validated",
    "airflow_aoa",
    "vehicle_global_position",
    "vehicle_gps_position",
    "sensor_gps",
    "vehicle_air_data",
    "actuator_outputs",
    "actuator_controls_0",
    "actuator_servos",
    "vehicle_torque_setpoint",
    "vehicle_thrust_setpoint",
)


def _channels(
    log: _Ulog, aircraft: Aircraft | None
) -> tuple[dict[str, Series], dict[str, str], dict[str, str], list[str]]:
    series: dict[str, Series] = {}
    origins: dict[str, str] = {}
    notes: list[str] = []

    def add(name: str, pair: Series | None, origin: str, scale: float = 1.0, shift: float = 0.0):
        if pair is None or name in series or pair[0].size == 0:
            return
        series[name] = (pair[0], pair[1] * scale + shift)
        origins[name] = origin

    quaternion = [log.field("vehicle_attitude", f"q[{k}]") for k in range(4)]
    if all(q is not None for q in quaternion):
        t = quaternion[0][0]  # type: ignore[index]
        q = np.column_stack([part[1] for part in quaternion])  # type: ignore[index]
        series["theta_rad"] = (t, theta_from_quaternion(q))
        origins["theta_rad"] = "vehicle_attitude.q (asin 2(q0 q2 - q3 q1))"
    add(
        "pitch_rate_radps",
        log.field("vehicle_angular_velocity", "xyz[1]"),
        "vehicle_angular_velocity.xyz[1]",
    )
    add(
        "pitch_rate_radps",
        log.field("sensor_combined", "gyro_rad[1]"),
        "sensor_combined.gyro_rad[1]",
    )
    ax = log.field("sensor_combined", "accelerometer_m_s2[0]")
    az = log.field("sensor_combined", "accelerometer_m_s2[2]")
    add("a_x_mps2", ax, "sensor_combined.accelerometer_m_s2[0]")
    add("a_z_mps2", az, "sensor_combined.accelerometer_m_s2[2]")
    add("nz_g", az, "-sensor_combined.accelerometer_m_s2[2] / g0", scale=-1.0 / GRAVITY_MPS2)
    for topic in ("airspeed_validated", "airspeed"):
        add("airspeed_mps", log.field(topic, "true_airspeed_m_s"), f"{topic}.true_airspeed_m_s")
    add("alpha_rad", log.field("airflow_aoa", "aoa_rad"), "airflow_aoa.aoa_rad")
    add(
        "altitude_m",
        log.field("vehicle_global_position", "alt"),
        "vehicle_global_position.alt (above sea level)",
    )
    add(
        "altitude_m",
        log.field("vehicle_gps_position", "alt"),
        "vehicle_gps_position.alt / 1000 (above sea level)",
        scale=1e-3,
    )
    add("altitude_m", log.field("sensor_gps", "altitude_msl_m"), "sensor_gps.altitude_msl_m")
    add(
        "pressure_Pa",
        log.field("vehicle_air_data", "baro_pressure_pa"),
        "vehicle_air_data.baro_pressure_pa",
    )
    add(
        "temperature_K",
        log.field("vehicle_air_data", "baro_temp_celcius"),
        "vehicle_air_data.baro_temp_celcius + 273.15",
        shift=_KELVIN,
    )
    add("density_kgpm3", log.field("vehicle_air_data", "rho"), "vehicle_air_data.rho")
    if "temperature_K" in series:
        notes.append(
            "temperature_K is the barometer's own temperature (vehicle_air_data), often "
            "warmer than the outside air"
        )
    add(
        "throttle", log.field("actuator_controls_0", "control[3]"), "actuator_controls_0.control[3]"
    )
    add(
        "throttle", log.field("vehicle_thrust_setpoint", "xyz[0]"), "vehicle_thrust_setpoint.xyz[0]"
    )
    calibration = aircraft.elevator_calibration if aircraft is not None else None
    channel = calibration.channel if calibration is not None else None
    match = _OUTPUT_CHANNEL.match(channel) if channel else None
    if calibration is not None and match:
        instance, index = int(match.group(1) or 0), int(match.group(2))
        pwm = log.field("actuator_outputs", f"output[{index}]", instance)
        if pwm is not None:
            pulse = pwm[1] >= 500.0  # 0 while the output sends no pulse: left out
            if not pulse.all():
                notes.append(f"elevator: {int((~pulse).sum())} samples of {channel} carry no pulse")
            pwm = (pwm[0][pulse], pwm[1][pulse])
        if pwm is not None and pwm[0].size:
            series["elevator_rad"] = (pwm[0], calibration.deflection(pwm[1]))
            origins["elevator_rad"] = f"{channel}, [calibration.elevator]"
    if "elevator_rad" not in series:
        add(
            "pitch_command",
            log.field("actuator_controls_0", "control[1]"),
            "actuator_controls_0.control[1]",
        )
        add(
            "pitch_command",
            log.field("vehicle_torque_setpoint", "xyz[1]"),
            "vehicle_torque_setpoint.xyz[1]",
        )
    units = {name: CHANNEL_UNITS.get(name, "1") for name in series}
    return series, units, origins, notes


def _missing(found: Mapping[str, str], thrust_N: float | None) -> dict[str, str]:
    missing = {}
    for name, carrier in ULOG_CARRIERS.items():
        if name in found or (name == "thrust_N" and thrust_N is not None):
            continue
        missing[name] = carrier
    return missing


def read_ulog(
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
    """A PX4 ULog as flight data on one time base (the log's own clock).

    Parameters
    ----------
    path
        The ``.ulg`` file.
    aircraft
        The aircraft flown (an :class:`~gffsim.aircraft.Aircraft`, a built-in name or a model
        file), for its ``[calibration.elevator]`` table; None keeps the pitch command only.
    rate_hz
        Sample rate of the time base [Hz]; None: the fastest channel's median rate.
    start_s, end_s
        The window to keep [s since boot]; None for the log's start or end.
    thrust_N
        Thrust held constant over the log [N]; None leaves thrust out.
    max_gap_s
        Longest silence of a channel interpolated over [s]; None: a few times its own median
        interval. Longer silences are NaN and listed in :attr:`FlightData.gaps`.
    require
        Channels the caller needs; a missing one is an error naming the topic that would
        carry it.

    Returns
    -------
    FlightData
        Channels in SI (see the module docstring for where each comes from).

    Raises
    ------
    InputError
        If pyulog is missing, the file is not a readable ULog, a required channel is missing,
        or the log has no channel gffsim reads.
    """
    from gffsim.flightdata.ardupilot import _aircraft, _check_thrust
    from gffsim.flightdata.resample import resample_series

    plane = _aircraft(aircraft)
    log = _Ulog(path, every_topic=False)
    series, units, origins, notes = _channels(log, plane)
    missing = _missing(origins, thrust_N)
    for name in require:
        if name not in series and not (name == "thrust_N" and thrust_N is not None):
            carrier = missing.get(name, ULOG_CARRIERS.get(name, "no PX4 topic"))
            raise InputError(f"{log.source}: no {name} in the log (it would come from {carrier})")
    if not series:
        raise InputError(f"{log.source}: the log has none of the topics gffsim reads")
    if thrust_N is not None:
        _check_thrust(thrust_N)
    notes += [f"{name} not in the log (it would come from {c})" for name, c in missing.items()]
    data = resample_series(
        series,
        units,
        rate_hz=rate_hz,
        max_gap_s=max_gap_s,
        start_s=start_s,
        end_s=end_s,
        source=log.source,
        aircraft=plane.name if plane is not None else None,
        notes=notes,
        origins=origins,
    )
    if thrust_N is not None:
        data = data.with_channels(
            {"thrust_N": np.full(data.n_samples, float(thrust_N))},
            origins={"thrust_N": f"held at {thrust_N:g} N (given)"},
        )
    return data


def ulog_summary(
    path: str | os.PathLike[str], *, aircraft: Aircraft | str | None = None
) -> LogSummary:
    """What a ULog holds: topics, counts, rates, gaps, channels found and missing.

    Parameters
    ----------
    path
        The ``.ulg`` file.
    aircraft
        The aircraft flown, for its ``[calibration.elevator]``.

    Returns
    -------
    LogSummary
        Per topic (``name`` or ``name[instance]`` beyond the first instance): count, first and
        last time [s since boot], median rate, largest gap; the channels found and missing;
        the logger's dropouts in the notes.

    Raises
    ------
    InputError
        If pyulog is missing, or the file is not a readable ULog.
    """
    from gffsim.flightdata.ardupilot import _aircraft

    log = _Ulog(path, every_topic=True)
    times = {
        (name if instance == 0 else f"{name}[{instance}]"): data["timestamp"].astype(np.float64)
        * 1e-6
        for (name, instance), data in log.topics.items()
    }
    _, _, origins, notes = _channels(log, _aircraft(aircraft))
    dropouts = list(getattr(log.ulog, "dropouts", []))
    if dropouts:
        total_ms = sum(int(d.duration) for d in dropouts)
        notes.append(f"the logger dropped data {len(dropouts)} times, {total_ms} ms in all")
    return LogSummary(
        source=log.source,
        kind="PX4 ULog",
        messages=summarize_messages(times),
        found=origins,
        missing=_missing(origins, None),
        parameters=len(log.ulog.initial_parameters),
        notes=tuple(notes),
    )
