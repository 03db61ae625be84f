"""Flight data in CSV and Parquet files: gffsim's simulate CSV, or any table with a column map.

**A simulate CSV** (``gffsim simulate --out run.csv``) has a header of channel names
(``time_s, airspeed_mps, alpha_rad, ...``) in SI. With ``--sensors`` it also has measured
signals, ``alpha_meas_rad`` beside ``alpha_rad``. Identification must see what the sensors saw,
so by default (``measured=True``) each ``<stem>_meas_<unit>`` column becomes the channel
``<stem>_<unit>``, and the true value it replaces is kept as ``<stem>_true_<unit>``; with
``measured=False`` the columns keep their names.

**Any other table** is read through a column map: gffsim channel -> (column, unit), for example
``{"alpha_rad": ("AOA", "deg"), "time_s": ("TimeUS", "us")}``, written on the command line as
``alpha_rad=AOA:deg``. Values are converted to the channel's SI unit with
:data:`UNIT_CONVERSIONS`. Columns whose header already is a gffsim channel name are read too.

Time is kept as the file gives it (a log's clock). When it is not uniform, or a channel has empty
cells, the channels are put on one grid by :func:`~gffsim.flightdata.resample.resample_series`,
which never interpolates across a gap. :func:`write_csv` writes a :class:`FlightData` back with
empty cells where a channel is in a gap.
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gffsim.errors import InputError, shown
from gffsim.fileio import atomic_path, atomic_text_writer, check_regular_input, read_text_input
from gffsim.flightdata.data import CHANNEL_UNITS, FlightData
from gffsim.flightdata.resample import missing_gaps, resample_series

__all__ = [
    "MIN_SAMPLES",
    "UNIT_CONVERSIONS",
    "channel_unit",
    "parse_column_map",
    "read_csv",
    "read_parquet",
    "write_csv",
    "write_parquet",
]

MIN_SAMPLES = 2
"""Fewest data rows a flight-data table may have."""

STANDARD_GRAVITY_MPS2 = 9.80665  # m/s^2 per g (ISO 80000-3)
_FT = 0.3048  # m per ft (international foot)

# unit text -> (SI unit, factor, offset): value_SI = factor * value + offset
UNIT_CONVERSIONS: Mapping[str, tuple[str, float, float]] = {
    "1": ("1", 1.0, 0.0),
    "%": ("1", 0.01, 0.0),
    "s": ("s", 1.0, 0.0),
    "ms": ("s", 1e-3, 0.0),
    "us": ("s", 1e-6, 0.0),
    "rad": ("rad", 1.0, 0.0),
    "deg": ("rad", math.pi / 180.0, 0.0),
    "rad/s": ("rad/s", 1.0, 0.0),
    "deg/s": ("rad/s", math.pi / 180.0, 0.0),
    "rad/s^2": ("rad/s^2", 1.0, 0.0),
    "deg/s^2": ("rad/s^2", math.pi / 180.0, 0.0),
    "m/s": ("m/s", 1.0, 0.0),
    "km/h": ("m/s", 1.0 / 3.6, 0.0),
    "kt": ("m/s", 1852.0 / 3600.0, 0.0),  # international knot
    "ft/s": ("m/s", _FT, 0.0),
    "m": ("m", 1.0, 0.0),
    "km": ("m", 1000.0, 0.0),
    "ft": ("m", _FT, 0.0),
    "m/s^2": ("m/s^2", 1.0, 0.0),
    "ft/s^2": ("m/s^2", _FT, 0.0),
    "g": ("m/s^2", STANDARD_GRAVITY_MPS2, 0.0),
    "N": ("N", 1.0, 0.0),
    "lbf": ("N", 4.4482216152605, 0.0),  # = 0.45359237 kg x 9.80665 m/s^2
    "kg": ("kg", 1.0, 0.0),
    "kg/m^3": ("kg/m^3", 1.0, 0.0),
    "Pa": ("Pa", 1.0, 0.0),
    "hPa": ("Pa", 100.0, 0.0),
    "mbar": ("Pa", 100.0, 0.0),
    "kPa": ("Pa", 1000.0, 0.0),
    "K": ("K", 1.0, 0.0),
    "degC": ("K", 1.0, 273.15),
}

# a channel name's last part -> its unit, for names outside CHANNEL_UNITS (gust_u_mps, ...)
_SUFFIX_UNITS: Mapping[str, str] = {
    "s": "s",
    "rad": "rad",
    "radps": "rad/s",
    "radps2": "rad/s^2",
    "mps": "m/s",
    "mps2": "m/s^2",
    "m": "m",
    "N": "N",
    "g": "g",
    "kg": "kg",
    "kgpm3": "kg/m^3",
    "Pa": "Pa",
    "K": "K",
}

_TIME = "time_s"
_MEAS = "_meas_"
# what every simulate CSV has; a run with the servo adds elevator_cmd_rad
_SIMULATE_COLUMNS = frozenset({"time_s", "elevator_rad", "pitch_rate_radps", "distance_m", "nz_g"})
HELD_ELEVATOR_NOTE = (
    "elevator_rad comes from a run without the servo, so it may change in steps (a doublet, "
    "or a file input held between its samples): a regression on the differentiated pitch "
    "rate, or a transfer function, sees each step half a sample late, which biases Cm_q and "
    "the short period; for these methods fly the rehearsal with the servo (gffsim simulate "
    "--actuator) or an input interpolated linearly, or use output-error, which holds the "
    "input as the run did"
)
"""The note of a simulate CSV whose elevator is the command itself (no servo between)."""


def channel_unit(name: str) -> str:
    """The unit of a channel, from :data:`CHANNEL_UNITS` or its name's unit suffix.

    Parameters
    ----------
    name
        A channel name such as ``"alpha_rad"``, ``"gust_u_mps"`` or ``"throttle_cmd"``.

    Returns
    -------
    str
        The unit text (``"rad"``, ``"m/s"``), ``"1"`` when the name carries no unit.
    """
    if name in CHANNEL_UNITS:
        return CHANNEL_UNITS[name]
    _, sep, suffix = name.rpartition("_")
    return _SUFFIX_UNITS.get(suffix, "1") if sep else "1"


def parse_column_map(texts: Iterable[str]) -> dict[str, tuple[str, str | None]]:
    """Column-map entries ``CHANNEL=COLUMN[:UNIT]`` as a mapping.

    Parameters
    ----------
    texts
        Entries such as ``"alpha_rad=AOA:deg"`` or ``"time_s=TimeUS:us"``; without ``:UNIT``
        the column is already in the channel's unit. The column is what follows the first
        ``=`` up to the last ``:``.

    Returns
    -------
    dict
        Channel -> (column, unit or None).

    Raises
    ------
    InputError
        One line naming the entry: no ``=``, an empty channel or column, an unknown unit, or a
        channel given twice.
    """
    mapping: dict[str, tuple[str, str | None]] = {}
    for text in texts:
        channel, equals, rest = text.partition("=")
        channel = channel.strip()
        if not equals or not channel or not rest.strip():
            raise InputError(
                f"column map entry '{shown(text)}': write CHANNEL=COLUMN[:UNIT], "
                "for example alpha_rad=AOA:deg"
            )
        column, colon, unit = rest.rpartition(":")
        if not colon:
            column, unit = rest, ""
        column, unit = column.strip(), unit.strip()
        if not column:
            raise InputError(f"column map entry '{shown(text)}': no column name before ':'")
        if unit and unit not in UNIT_CONVERSIONS:
            raise InputError(
                f"column map entry '{shown(text)}': unknown unit '{shown(unit)}'; "
                f"known units: {', '.join(UNIT_CONVERSIONS)}"
            )
        if channel in mapping:
            raise InputError(f"column map entry '{shown(text)}': channel {channel} given twice")
        near = _near_channel(channel)
        if near is not None:
            raise InputError(
                f"column map entry '{shown(text)}': '{shown(channel)}' is not a channel gffsim "
                f"reads; did you mean {near}? (a name of your own is kept as it is only when it "
                "is not that close to one of gffsim's)"
            )
        mapping[channel] = (column, unit or None)
    return mapping


def _near_channel(name: str) -> str | None:
    """The channel gffsim knows that ``name`` looks like a misspelling of, or None."""
    import difflib

    known = ["time_s", *CHANNEL_UNITS]
    if name in known:
        return None
    close = difflib.get_close_matches(name, known, n=1, cutoff=0.85)
    return close[0] if close else None


def read_csv(
    path: str | os.PathLike[str],
    *,
    column_map: Mapping[str, tuple[str, str | None]] | None = None,
    measured: bool = True,
    aircraft: str | None = None,
    rate_hz: float | None = None,
) -> FlightData:
    """Read flight data from a CSV file with a header row.

    Parameters
    ----------
    path
        The CSV file: comma-separated, one header row of column names, then one row per sample;
        an empty cell is a missing sample.
    column_map
        Channel -> (column, unit or None), as :func:`parse_column_map` gives; None for a
        simulate CSV, whose header names are channel names. The time column is ``time_s`` unless
        the map names one for ``time_s``.
    measured
        Use each ``*_meas_*`` column in place of its channel (and keep the true value as
        ``*_true_*``).
    aircraft
        The aircraft flown, stored in the result.
    rate_hz
        Put the data on a grid of this rate [Hz], > 0; None keeps the file's own uniform time
        base (or, when it is not uniform, resamples at its median rate).

    Returns
    -------
    FlightData

    Raises
    ------
    InputError
        One line naming the file, and the row and column where it applies: a missing file or
        column, a non-numeric cell, fewer than :data:`MIN_SAMPLES` rows, a time that does not
        increase.
    """
    label = f"CSV file {shown(os.fsdecode(path))}"
    text = read_text_input(path, what="CSV file")
    reader = csv.reader(io.StringIO(text))
    try:
        header = next(reader)
    except StopIteration:
        raise InputError(f"{label}: is empty; expected a header row of column names") from None
    header = [name.strip() for name in header]
    columns = _quick_columns(text, len(header))
    if columns is None:  # empty cells, quotes or a bad cell: the careful way names it
        numbered = [(reader.line_num, row) for row in reader if any(c.strip() for c in row)]
        lines = [line for line, _ in numbered]
        columns = _parse_cells(header, [row for _, row in numbered], lines, label)
    else:
        _check_header(header, label)
        # the line of each data row (numpy skipped the blank ones)
        lines = [n for n, line in enumerate(text.splitlines(), start=1) if line.strip()][1:]
    return _flight_data(
        header,
        columns,
        label=label,
        source=os.fsdecode(path),
        column_map=column_map,
        measured=measured,
        aircraft=aircraft,
        rate_hz=rate_hz,
        row_lines=lines,
    )


def write_csv(data: FlightData, path: str | os.PathLike[str]) -> Path:
    """Write flight data as CSV, atomically: ``time_s`` then every channel.

    Parameters
    ----------
    data
        The flight data; ``time_s`` is written as it is (a log keeps its own clock).
    path
        Destination file; its folder must exist.

    Returns
    -------
    pathlib.Path
        The path written. A sample inside a gap is an empty cell; values are written with 17
        significant digits, so reading the file back gives the same numbers.
    """
    names = list(data.names)
    with atomic_text_writer(path) as stream:
        stream.write(",".join([_TIME, *names]) + "\n")
        table = np.column_stack([data.time_s, *(data.channels[n] for n in names)])
        line = ",".join(["%.17g"] * table.shape[1])
        gappy = set(np.flatnonzero(np.isnan(table).any(axis=1)).tolist())
        for k, row in enumerate(table.tolist()):
            if k in gappy:
                stream.write(",".join("" if math.isnan(v) else f"{v:.17g}" for v in row) + "\n")
            else:
                stream.write(line % tuple(row) + "\n")
    return Path(path)


def read_parquet(
    path: str | os.PathLike[str],
    *,
    column_map: Mapping[str, tuple[str, str | None]] | None = None,
    measured: bool = True,
    aircraft: str | None = None,
    rate_hz: float | None = None,
) -> FlightData:
    """Read flight data from a Parquet file (needs pyarrow, the ``scale`` extra).

    Parameters
    ----------
    path
        The Parquet file: one numeric column per channel and a time column; a null is a
        missing sample.
    column_map
        As for :func:`read_csv`.
    measured
        As for :func:`read_csv`.
    aircraft
        The aircraft flown, stored in the result.
    rate_hz
        As for :func:`read_csv` [Hz].

    Returns
    -------
    FlightData

    Raises
    ------
    InputError
        If pyarrow is missing, the file is not Parquet, or as for :func:`read_csv`.
    """
    parquet = _pyarrow_parquet()
    label = f"Parquet file {shown(os.fsdecode(path))}"
    target = check_regular_input(path, what="Parquet file")
    try:
        table = parquet.read_table(target)
    except Exception as error:  # pyarrow raises ArrowInvalid, OSError, ...
        first = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise InputError(f"{label}: cannot be read as Parquet ({shown(first)})") from None
    header = [str(name) for name in table.column_names]
    columns: list[NDArray[np.float64]] = []
    for name, column in zip(header, table.columns, strict=True):
        try:
            values = column.to_numpy(zero_copy_only=False)
            array = np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError):
            raise InputError(
                f"{label}: column {shown(name)} is {column.type}, not numbers"
            ) from None
        if np.any(np.isinf(array)):
            row = int(np.flatnonzero(np.isinf(array))[0])
            raise InputError(f"{label}: row {row + 1}, column '{shown(name)}' is infinite")
        columns.append(array)
    return _flight_data(
        header,
        columns,
        label=label,
        source=os.fsdecode(path),
        column_map=column_map,
        measured=measured,
        aircraft=aircraft,
        rate_hz=rate_hz,
        row_lines=list(range(1, len(columns[0]) + 1 if columns else 1)),
    )


def write_parquet(data: FlightData, path: str | os.PathLike[str]) -> Path:
    """Write flight data as Parquet, atomically (needs pyarrow, the ``scale`` extra).

    Parameters
    ----------
    data
        The flight data.
    path
        Destination file; its folder must exist.

    Returns
    -------
    pathlib.Path
        The path written: a float64 column ``time_s`` then one per channel, null inside gaps,
        with each channel's unit in the column's metadata (key ``unit``).
    """
    parquet = _pyarrow_parquet()
    import pyarrow as pa

    fields = [pa.field(_TIME, pa.float64(), metadata={"unit": "s"})]
    arrays = [pa.array(data.time_s)]
    for name in data.names:
        values = data.channels[name]
        fields.append(pa.field(name, pa.float64(), metadata={"unit": data.units[name]}))
        arrays.append(pa.array(values, mask=np.isnan(values)))
    table = pa.Table.from_arrays(arrays, schema=pa.schema(fields))
    with atomic_path(path) as temporary:
        parquet.write_table(table, temporary)
    return Path(path)


# -- the shared work --------------------------------------------------------------------------
def _pyarrow_parquet() -> Any:
    try:
        import pyarrow.parquet as parquet
    except ImportError:
        raise InputError(
            'reading or writing Parquet needs pyarrow: pip install "gffsim[scale]"'
        ) from None
    return parquet


def _quick_columns(text: str, width: int) -> list[NDArray[np.float64]] | None:
    """The columns by numpy's CSV parser when every cell is a finite number, else None."""
    if text.count("\n") < 3 or '"' in text:
        return None
    try:
        table = np.loadtxt(
            io.StringIO(text), delimiter=",", skiprows=1, ndmin=2, comments=None, dtype=np.float64
        )
    except ValueError:
        return None
    if table.shape[1] != width or table.shape[0] < MIN_SAMPLES or not np.all(np.isfinite(table)):
        return None
    return [table[:, c] for c in range(width)]


def _check_header(header: Sequence[str], label: str) -> None:
    for index, name in enumerate(header):
        if not name:
            raise InputError(f"{label}: column {index + 1} of the header has no name")
        if name in header[:index]:
            raise InputError(f"{label}: column '{shown(name)}' appears twice in the header")


def _parse_cells(
    header: Sequence[str], rows: Sequence[Sequence[str]], lines: Sequence[int], label: str
) -> list[NDArray[np.float64]]:
    """The columns of a CSV as float arrays, empty cells NaN; one line per bad cell."""
    width = len(header)
    _check_header(header, label)
    try:  # the quick way, for a table of numbers in every cell
        quick = np.array(rows, dtype=np.float64).reshape(len(rows), width)
    except ValueError:
        pass
    else:
        if np.all(np.isfinite(quick)):
            return [quick[:, c] for c in range(width)]
    # the careful way: empty cells are missing samples, anything else not a number is named
    table = np.full((len(rows), width), np.nan)
    for r, row in enumerate(rows):
        if len(row) != width:
            raise InputError(
                f"{label}: row {lines[r]} has {len(row)} cells, the header has {width} columns"
            )
        for c, cell in enumerate(row):
            cell = cell.strip()
            if not cell:
                continue
            try:
                value = float(cell)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise InputError(
                    f"{label}: row {lines[r]}, column '{shown(header[c])}': '{shown(cell)}' "
                    "is not a finite number"
                )
            table[r, c] = value
    return [table[:, c] for c in range(width)]


def _flight_data(
    header: Sequence[str],
    columns: Sequence[NDArray[np.float64]],
    *,
    label: str,
    source: str,
    column_map: Mapping[str, tuple[str, str | None]] | None,
    measured: bool,
    aircraft: str | None,
    rate_hz: float | None,
    row_lines: Sequence[int],
) -> FlightData:
    """Pick, rename and convert the columns; resample when the time is not uniform."""
    by_name = dict(zip(header, columns, strict=True))
    mapping = dict(column_map or {})
    time_column, time_unit = mapping.pop(_TIME, (_TIME, None))
    if time_column not in by_name:
        hint = "" if column_map else "; name the time column with a map entry time_s=COLUMN:UNIT"
        raise InputError(f"{label}: no time column '{shown(time_column)}'{hint}")
    time_s = _converted(by_name[time_column], time_unit, "s", f"{label}: column {time_column}")
    if time_s.size < MIN_SAMPLES:
        raise InputError(
            f"{label}: has {time_s.size} data row(s); at least {MIN_SAMPLES} are needed"
        )
    empty = np.flatnonzero(np.isnan(time_s))
    if empty.size:
        raise InputError(
            f"{label}: row {row_lines[int(empty[0])]}, column '{shown(time_column)}': "
            "the time is empty"
        )
    steps = np.diff(time_s)
    back = np.flatnonzero(steps <= 0)
    if back.size:
        i = int(back[0])
        raise InputError(
            f"{label}: row {row_lines[i + 1]}, column '{shown(time_column)}': time "
            f"{time_s[i + 1]:.9g} does not increase (the row before has {time_s[i]:.9g})"
        )

    channels: dict[str, NDArray[np.float64]] = {}
    units: dict[str, str] = {}
    origins: dict[str, str] = {}
    mapped_columns = {column for column, _ in mapping.values()} | {time_column}
    for channel, (column, unit) in mapping.items():
        if column not in by_name:
            raise InputError(
                f"{label}: no column '{shown(column)}' (mapped to {channel}); "
                f"the file has: {', '.join(shown(h, limit=40) for h in header)}"
            )
        target = channel_unit(channel)
        if unit is not None and target == "1" and channel not in CHANNEL_UNITS:
            target = UNIT_CONVERSIONS[unit][0]  # a name without a unit suffix takes SI
        channels[channel] = _converted(
            by_name[column], unit, target, f"{label}: column {column} (mapped to {channel})"
        )
        units[channel] = target
        origins[channel] = column
    for name in header:
        if name in mapped_columns or name in channels:
            continue
        if column_map and name not in CHANNEL_UNITS:
            continue  # with a map, only the mapped columns and gffsim channel names
        channels[name] = by_name[name]
        units[name] = channel_unit(name)
        origins[name] = name
    if measured:
        _use_measured(channels, units, origins)
    if not channels:
        raise InputError(f"{label}: no channels besides the time column")
    notes: tuple[str, ...] = ()
    if measured and any(_MEAS in origin for origin in origins.values()):
        notes = ("the *_meas_* columns (sensor outputs) replace their channels",)
    if not column_map and _SIMULATE_COLUMNS <= set(header) and "elevator_cmd_rad" not in header:
        notes = (*notes, HELD_ELEVATOR_NOTE)
    return _on_one_grid(time_s, channels, units, origins, label, source, aircraft, rate_hz, notes)


def _use_measured(
    channels: dict[str, NDArray[np.float64]], units: dict[str, str], origins: dict[str, str]
) -> None:
    """``alpha_meas_rad`` becomes ``alpha_rad``; the truth it replaces, ``alpha_true_rad``."""
    for name in [n for n in channels if _MEAS in n]:
        stem, _, unit = name.rpartition(_MEAS)
        channel = f"{stem}_{unit}"
        if channel in channels:
            truth = f"{stem}_true_{unit}"
            channels[truth] = channels.pop(channel)
            units[truth] = units.pop(channel)
            origins[truth] = origins.pop(channel)
        channels[channel] = channels.pop(name)
        units[channel] = units.pop(name)
        origins[channel] = origins.pop(name)


def _converted(
    values: NDArray[np.float64], unit: str | None, target: str, what: str
) -> NDArray[np.float64]:
    """Values in ``unit`` converted to ``target`` (both SI-table units)."""
    if unit is None:
        return np.asarray(values, dtype=np.float64)
    si, factor, offset = UNIT_CONVERSIONS[unit]
    if si == target:
        return factor * values + offset
    if target == "g" and si == "m/s^2":
        return (factor * values + offset) / STANDARD_GRAVITY_MPS2
    raise InputError(f"{what}: unit {unit} ({si}) cannot be converted to {target}")


def _on_one_grid(
    time_s: NDArray[np.float64],
    channels: dict[str, NDArray[np.float64]],
    units: dict[str, str],
    origins: dict[str, str],
    label: str,
    source: str,
    aircraft: str | None,
    rate_hz: float | None,
    notes: tuple[str, ...],
) -> FlightData:
    steps = np.diff(time_s)
    median = float(np.median(steps))
    uniform = bool(np.all(np.abs(steps - median) <= 1e-6 * median))
    if uniform and rate_hz is None:
        # keep the file's samples; each run of empty cells is a gap between its neighbours
        gaps = [g for name, values in channels.items() for g in missing_gaps(name, time_s, values)]
        for name, values in channels.items():
            if np.all(np.isnan(values)):
                raise InputError(f"{label}: column {origins[name]} has no values")
        return FlightData(
            time_s,
            channels,
            units,
            source=source,
            aircraft=aircraft,
            gaps=tuple(sorted(gaps, key=lambda g: (g.start_s, g.channel))),
            notes=notes,
            origins=origins,
        )
    series = {name: (time_s, values) for name, values in channels.items()}
    extra = () if uniform else ("the time steps were not uniform: resampled onto one grid",)
    return resample_series(
        series,
        units,
        rate_hz=rate_hz,
        source=source,
        aircraft=aircraft,
        notes=(*notes, *extra),
        origins=origins,
    )
