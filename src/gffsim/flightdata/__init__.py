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
    "find_gaps": "gffsim.flightdata.resample",
    "parse_column_map": "gffsim.flightdata.csvfile",
    "read_csv": "gffsim.flightdata.csvfile",
    "read_flight_data": "gffsim.flightdata.read",
    "read_parquet": "gffsim.flightdata.csvfile",
    "write_csv": "gffsim.flightdata.csvfile",
    "write_parquet": "gffsim.flightdata.csvfile",
    "resample_series": "gffsim.flightdata.resample",
}

__all__ = [
    "CHANNEL_UNITS",
    "FlightData",
    "Gap",
    "find_gaps",
    "parse_column_map",
    "read_csv",
    "read_flight_data",
    "read_parquet",
    "resample_series",
    "write_csv",
    "write_parquet",
]

if TYPE_CHECKING:
    from gffsim.flightdata.csvfile import (
        parse_column_map,
        read_csv,
        read_parquet,
        write_csv,
        write_parquet,
    )
    from gffsim.flightdata.data import CHANNEL_UNITS, FlightData, Gap
    from gffsim.flightdata.read import read_flight_data
    from gffsim.flightdata.resample import find_gaps, resample_series

install(__name__, _SOURCES)
