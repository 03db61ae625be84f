"""Flight data: readers of simulate CSVs, column-mapped CSVs, Parquet, ArduPilot and PX4 logs.

Every reader gives a :class:`FlightData` (named SI channels on one uniform time base). The
names below are loaded on first use (PEP 562): reading a CSV never imports pymavlink or pyulog.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from gffsim._lazy import install

# public name -> the module that owns it
_SOURCES: dict[str, str] = {
    "CHANNEL_UNITS": "gffsim.flightdata.data",
    "FlightData": "gffsim.flightdata.data",
    "Gap": "gffsim.flightdata.data",
    "Maneuver": "gffsim.flightdata.maneuvers",
    "find_gaps": "gffsim.flightdata.resample",
    "find_maneuvers": "gffsim.flightdata.maneuvers",
    "nondimensional_pitch_rate": "gffsim.flightdata.derived",
    "parse_column_map": "gffsim.flightdata.csvfile",
    "read_csv": "gffsim.flightdata.csvfile",
    "read_flight_data": "gffsim.flightdata.read",
    "read_parquet": "gffsim.flightdata.csvfile",
    "write_csv": "gffsim.flightdata.csvfile",
    "write_parquet": "gffsim.flightdata.csvfile",
    "resample_series": "gffsim.flightdata.resample",
    "smoothed_derivative": "gffsim.flightdata.smoothing",
    "with_derived": "gffsim.flightdata.derived",
    "LogSummary": "gffsim.flightdata.logsummary",
    "log_summary": "gffsim.flightdata.ardupilot",
    "read_dataflash": "gffsim.flightdata.ardupilot",
    "read_ulog": "gffsim.flightdata.px4",
    "ulog_summary": "gffsim.flightdata.px4",
    "write_dataflash": "gffsim.flightdata.dataflash",
}

__all__ = [
    "CHANNEL_UNITS",
    "FlightData",
    "Gap",
    "LogSummary",
    "Maneuver",
    "find_gaps",
    "find_maneuvers",
    "log_summary",
    "nondimensional_pitch_rate",
    "parse_column_map",
    "read_csv",
    "read_dataflash",
    "read_flight_data",
    "read_parquet",
    "read_ulog",
    "resample_series",
    "smoothed_derivative",
    "ulog_summary",
    "with_derived",
    "write_csv",
    "write_dataflash",
    "write_parquet",
]

if TYPE_CHECKING:
    from gffsim.flightdata.ardupilot import log_summary, read_dataflash
    from gffsim.flightdata.csvfile import (
        parse_column_map,
        read_csv,
        read_parquet,
        write_csv,
        write_parquet,
    )
    from gffsim.flightdata.data import CHANNEL_UNITS, FlightData, Gap
    from gffsim.flightdata.dataflash import write_dataflash
    from gffsim.flightdata.derived import nondimensional_pitch_rate, with_derived
    from gffsim.flightdata.logsummary import LogSummary
    from gffsim.flightdata.maneuvers import Maneuver, find_maneuvers
    from gffsim.flightdata.px4 import read_ulog, ulog_summary
    from gffsim.flightdata.read import read_flight_data
    from gffsim.flightdata.resample import find_gaps, resample_series
    from gffsim.flightdata.smoothing import smoothed_derivative

install(__name__, _SOURCES)
