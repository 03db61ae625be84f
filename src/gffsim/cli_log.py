"""``gffsim log``: flight logs (ArduPilot DataFlash ``.bin``, PX4 ULog ``.ulg``).

``log info FILE`` lists what a log holds: its messages with counts, median rates and largest
gaps, the gffsim channels found (with the log field each comes from) and those missing (with the
message that would carry them). ``log convert FILE --out flight.csv`` writes the channels on one
time base as CSV; ``time_s`` keeps the log's own clock (seconds since boot), so rows match the
log. The readers (pymavlink, pyulog) are imported when a command runs, never at start-up.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import click

from gffsim.cli_common import FiniteFloat, OutputPlan, json_text
from gffsim.errors import InputError, shown

__all__ = ["log"]

_SUFFIXES = {".bin": "ArduPilot DataFlash", ".ulg": "PX4 ULog"}
RATE_RANGE_HZ = (0.1, 1000.0)
"""--rate range [Hz]: a flight-test logger rarely exceeds 1 kHz."""
TIME_RANGE_S = (0.0, 1e7)
"""--from/--to range [s since boot]: about 115 days."""
THRUST_RANGE_N = (0.0, 1e7)
"""--thrust-N range [N]."""
GAP_RANGE_S = (1e-4, 3600.0)
"""--max-gap range [s]."""


def _kind(path: str) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in _SUFFIXES:
        raise InputError(
            f"{shown(path)}: not a flight log gffsim reads: the name must end in .bin "
            "(ArduPilot DataFlash) or .ulg (PX4 ULog)"
        )
    return suffix


def _aircraft(name: str | None) -> Any:
    if name is None:
        return None
    from gffsim.aircraft import load_aircraft

    return load_aircraft(name)


@click.group()
def log() -> None:
    """Flight logs (ArduPilot .bin, PX4 .ulg): info and convert.

    log info lists what a log holds; log convert writes its channels as CSV. The channels are
    gffsim's (theta_rad, pitch_rate_radps, airspeed_mps, ...) in SI units, on the log's own
    clock (seconds since boot). Reading logs needs the logs extra: pip install "gffsim[logs]".
    """


_AIRCRAFT_HELP = (
    "The aircraft flown (built-in name or model file), for its [calibration.elevator] table "
    "(servo pulse width to elevator deflection); without it the elevator is kept as a pulse "
    "width."
)


@log.command("info")
@click.argument("log_file", metavar="FILE")
@click.option("--aircraft", default=None, metavar="NAME|PATH", help=_AIRCRAFT_HELP)
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
def info(log_file: str, aircraft: str | None, as_json: bool) -> None:
    """List a log's messages, rates, gaps, and the channels found and missing.

    FILE is an ArduPilot DataFlash log (.bin) or a PX4 ULog (.ulg). Times are the log's own
    (seconds since boot); a rate is the median over the message's intervals, a gap the
    longest interval between two of its messages.
    """
    suffix = _kind(log_file)
    plane = _aircraft(aircraft)
    if suffix == ".bin":
        from gffsim.flightdata.ardupilot import log_summary

        summary = log_summary(log_file, aircraft=plane)
    else:
        from gffsim.flightdata.px4 import ulog_summary

        summary = ulog_summary(log_file, aircraft=plane)
    found = _maneuvers(log_file, suffix, plane) if "elevator_rad" in summary.found else []
    if as_json:
        record = summary.as_dict()
        record["maneuvers"] = [
            {"start_s": m.start_s, "end_s": m.end_s, "kind": m.kind, "peak_rad": m.peak}
            for m in found
        ]
        click.echo(json_text(record, what="the log summary"))
    else:
        click.echo(summary.text())
        if "elevator_rad" in summary.found:
            click.echo("")
            click.echo("\n".join(_maneuver_lines(found)))


def _maneuvers(log_file: str, suffix: str, plane: Any) -> list[Any]:
    """The elevator manoeuvres of a log (:func:`gffsim.flightdata.maneuvers.find_maneuvers`)."""
    from gffsim.flightdata.maneuvers import find_maneuvers

    if suffix == ".bin":
        from gffsim.flightdata.ardupilot import read_dataflash

        data = read_dataflash(log_file, aircraft=plane)
    else:
        from gffsim.flightdata.px4 import read_ulog

        data = read_ulog(log_file, aircraft=plane)
    return find_maneuvers(data)


def _maneuver_lines(found: list[Any]) -> list[str]:
    """The manoeuvres found, one line each, for the terminal."""
    if not found:
        return ["elevator manoeuvres: none found (no input above the noise)"]
    lines = [f"elevator manoeuvres ({len(found)}), on the log's clock:"]
    for m in found:
        lines.append(
            f"  {m.kind:<9s} {m.start_s:9.2f} to {m.end_s:9.2f} s  "
            f"({m.duration_s:.2f} s, peak {math.degrees(m.peak):+.2f} deg)"
        )
    return lines


@log.command("convert")
@click.argument("log_file", metavar="FILE")
@click.option(
    "--out", "out_path", required=True, metavar="FILE.csv", help="CSV of the flight data."
)
@click.option(
    "--rate",
    "rate_hz",
    default=None,
    type=FiniteFloat(*RATE_RANGE_HZ),
    metavar="HZ",
    help=f"Sample rate of the time base, {RATE_RANGE_HZ[0]:g} to {RATE_RANGE_HZ[1]:g} Hz "
    "[default: the fastest channel's median rate].",
)
@click.option(
    "--from",
    "start_s",
    default=None,
    type=FiniteFloat(*TIME_RANGE_S),
    metavar="S",
    help="Start of the window [s since boot, as in the log].",
)
@click.option(
    "--to",
    "end_s",
    default=None,
    type=FiniteFloat(*TIME_RANGE_S),
    metavar="S",
    help="End of the window [s since boot].",
)
@click.option("--aircraft", default=None, metavar="NAME|PATH", help=_AIRCRAFT_HELP)
@click.option(
    "--thrust-N",
    "thrust_N",
    default=None,
    type=FiniteFloat(*THRUST_RANGE_N),
    metavar="N",
    help="Thrust held constant over the log [N] (no log message carries thrust); "
    f"{THRUST_RANGE_N[0]:g} to {THRUST_RANGE_N[1]:g} N.",
)
@click.option(
    "--max-gap",
    "max_gap_s",
    default=None,
    type=FiniteFloat(*GAP_RANGE_S),
    metavar="S",
    help="Longest silence of a channel that is interpolated over [s], "
    f"{GAP_RANGE_S[0]:g} to {GAP_RANGE_S[1]:g} s [default: a few of its own intervals]. "
    "Longer silences are empty cells.",
)
def convert(
    log_file: str,
    out_path: str,
    rate_hz: float | None,
    start_s: float | None,
    end_s: float | None,
    aircraft: str | None,
    thrust_N: float | None,
    max_gap_s: float | None,
) -> None:
    """Write a log's channels on one time base as CSV.

    time_s keeps the log's clock (seconds since boot: TimeUS or timestamp times 1e-6), so the
    rows match the log. A channel silent for longer than --max-gap is left empty there, never
    interpolated across; the gaps are listed on the terminal.
    """
    suffix = _kind(log_file)
    if start_s is not None and end_s is not None and end_s <= start_s:
        raise InputError(f"--to {end_s:g} s must be after --from {start_s:g} s")
    plan = OutputPlan(inputs=[log_file] if aircraft is None else [log_file, aircraft])
    csv_out = plan.file("--out", out_path)
    plane = _aircraft(aircraft)
    options = {
        "aircraft": plane,
        "rate_hz": rate_hz,
        "start_s": start_s,
        "end_s": end_s,
        "thrust_N": thrust_N,
        "max_gap_s": max_gap_s,
    }
    if suffix == ".bin":
        from gffsim.flightdata.ardupilot import read_dataflash

        data = read_dataflash(log_file, **options)
    else:
        from gffsim.flightdata.px4 import read_ulog

        data = read_ulog(log_file, **options)
    from gffsim.flightdata.csvfile import write_csv

    with plan.writing() as staged:
        if csv_out is not None:
            write_csv(data, staged(csv_out))
    rate = 1.0 / data.dt_s
    click.echo(
        f"wrote {csv_out} ({data.n_samples} samples at {rate:.6g} Hz, "
        f"{data.time_s[0]:.6g} to {data.time_s[-1]:.6g} s; channels {', '.join(data.names)})"
    )
    for gap in data.gaps:
        click.echo(
            f"  gap: {gap.channel} silent from {gap.start_s:.6g} s to {gap.end_s:.6g} s "
            f"({gap.length_s:.3g} s), left empty"
        )
    for note in data.notes:
        click.echo(f"  note: {note}")
    if "elevator_rad" in data:
        from gffsim.flightdata.maneuvers import find_maneuvers

        click.echo("\n".join(_maneuver_lines(find_maneuvers(data))))
