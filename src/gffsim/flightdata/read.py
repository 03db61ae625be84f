"""Read flight data from any supported file, chosen by its suffix.

``.csv`` (a simulate CSV, or any CSV with a column map) and ``.parquet`` are read by
:mod:`gffsim.flightdata.csvfile`; an ArduPilot DataFlash log ``.bin`` by
:mod:`gffsim.flightdata.ardupilot` (pymavlink) and a PX4 ULog ``.ulg`` by
:mod:`gffsim.flightdata.px4` (pyulog). The log readers are imported only when such a file is read.
"""

from __future__ import annotations

import importlib
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from gffsim.errors import InputError, shown
from gffsim.flightdata.data import FlightData

if TYPE_CHECKING:
    from gffsim.aircraft import Aircraft

__all__ = ["SUFFIXES", "read_flight_data"]

SUFFIXES: Mapping[str, str] = {
    ".csv": "CSV",
    ".parquet": "Parquet",
    ".pq": "Parquet",
    ".bin": "ArduPilot DataFlash log",
    ".ulg": "PX4 ULog",
}
"""File suffix (lower case) -> the format read."""

_LOG_READERS: Mapping[str, tuple[str, str]] = {
    ".bin": ("gffsim.flightdata.ardupilot", "read_dataflash"),
    ".ulg": ("gffsim.flightdata.px4", "read_ulog"),
}


def read_flight_data(
    path: str | os.PathLike[str],
    *,
    column_map: Mapping[str, tuple[str, str | None]] | None = None,
    aircraft: Aircraft | str | None = None,
    rate_hz: float | None = None,
    start_s: float | None = None,
    end_s: float | None = None,
    thrust_N: float | None = None,
    measured: bool = True,
) -> FlightData:
    """Read a flight-data file of any supported kind (by its suffix, see :data:`SUFFIXES`).

    Parameters
    ----------
    path
        The file: ``.csv``, ``.parquet`` (or ``.pq``), ``.bin`` or ``.ulg``.
    column_map
        Channel -> (column, unit or None) for a CSV or Parquet file whose columns are not
        named as gffsim's (:func:`~gffsim.flightdata.csvfile.parse_column_map`); not for logs.
    aircraft
        The aircraft flown: an :class:`~gffsim.aircraft.Aircraft` (a log reader takes the
        elevator calibration from it) or a name; stored in the result.
    rate_hz
        Rate of the common time base [Hz], > 0; None for the file's own (a log: its fastest
        message, rounded).
    start_s, end_s
        Keep only samples with ``start_s <= t <= end_s`` [s, on the file's clock]; None for
        no limit.
    thrust_N
        Hold the thrust at this value [N], >= 0, in place of any thrust channel (a log of an
        electric model rarely has one).
    measured
        For a simulate CSV or Parquet file: use its ``*_meas_*`` sensor columns.

    Returns
    -------
    FlightData

    Raises
    ------
    InputError
        One line: an unknown suffix, a column map given for a log, a bad window or thrust, and
        whatever the format's reader finds wrong.
    """
    suffix = Path(os.fsdecode(path)).suffix.lower()
    label = shown(os.fsdecode(path))
    if suffix not in SUFFIXES:
        known = ", ".join(f"{s} ({kind})" for s, kind in SUFFIXES.items())
        raise InputError(
            f"{label}: unknown flight-data file type '{shown(suffix) or 'no suffix'}'; "
            f"gffsim reads {known}"
        )
    for name, value in (("start_s", start_s), ("end_s", end_s)):
        if value is not None and not math.isfinite(value):
            raise InputError(f"{name} must be a finite time [s], got {value}")
    if start_s is not None and end_s is not None and end_s <= start_s:
        raise InputError(f"the window ends ({end_s:g} s) before it starts ({start_s:g} s)")
    if thrust_N is not None and not (math.isfinite(thrust_N) and thrust_N >= 0.0):
        raise InputError(f"thrust_N must be a finite thrust >= 0 N, got {thrust_N}")
    aircraft_name = aircraft if isinstance(aircraft, str) or aircraft is None else aircraft.name

    if suffix in (".bin", ".ulg"):
        if column_map:
            raise InputError(
                f"{label}: a column map applies to CSV and Parquet files, not to a "
                f"{SUFFIXES[suffix]}"
            )
        # imported here, by name: reading a CSV never loads pymavlink or pyulog
        module, function = _LOG_READERS[suffix]
        read_log = getattr(importlib.import_module(module), function)
        data: FlightData = read_log(
            path,
            aircraft=aircraft,
            rate_hz=rate_hz,
            start_s=start_s,
            end_s=end_s,
            thrust_N=thrust_N,
        )
        return data

    from gffsim.flightdata.csvfile import read_csv, read_parquet

    reader = read_csv if suffix == ".csv" else read_parquet
    data = reader(
        path, column_map=column_map, measured=measured, aircraft=aircraft_name, rate_hz=rate_hz
    )
    if start_s is not None or end_s is not None:
        data = data.window(start_s, end_s)
    if thrust_N is not None:
        data = _held_thrust(data, thrust_N)
    return data


def _held_thrust(data: FlightData, thrust_N: float) -> FlightData:
    held = data.with_channels(
        {"thrust_N": np.full(data.n_samples, float(thrust_N))},
        origins={"thrust_N": f"held at {thrust_N:g} N"},
    )
    return FlightData(
        held.time_s,
        held.channels,
        held.units,
        source=held.source,
        aircraft=held.aircraft,
        gaps=tuple(g for g in held.gaps if g.channel != "thrust_N"),
        notes=(*held.notes, f"thrust held at {thrust_N:g} N (given, not measured)"),
        origins=held.origins,
    )
