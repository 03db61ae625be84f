"""What a flight log holds: its messages, their rates and gaps, the channels found and missing.

:class:`LogSummary` is what ``gffsim log info`` prints, for an ArduPilot DataFlash log
(:func:`gffsim.flightdata.ardupilot.log_summary`) and a PX4 ULog
(:func:`gffsim.flightdata.px4.ulog_summary`). It is built from the sample times of each message
by :func:`summarize_messages`, so it reads no file itself.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["LogSummary", "MessageSummary", "summarize_messages"]


@dataclass(frozen=True)
class MessageSummary:
    """One message type (DataFlash) or topic (ULog) of a log.

    Attributes
    ----------
    name
        The message name (``"ATT"``, ``"vehicle_attitude"``).
    count
        How many times it was logged.
    start_s, end_s
        First and last time stamp [s], on the log's clock (seconds since boot); NaN when the
        message carries no time stamp (FMT, PARM written before the clock started).
    rate_hz
        Median rate [Hz]: 1 / the median interval between its time stamps; NaN below 2 samples.
    largest_gap_s
        The longest interval between two consecutive time stamps [s]; NaN below 2 samples.
    """

    name: str
    count: int
    start_s: float
    end_s: float
    rate_hz: float
    largest_gap_s: float

    def as_dict(self) -> dict[str, Any]:
        """The summary as JSON-ready numbers (NaN as None)."""
        return {
            "count": self.count,
            "start_s": _number(self.start_s),
            "end_s": _number(self.end_s),
            "rate_hz": _number(self.rate_hz),
            "largest_gap_s": _number(self.largest_gap_s),
        }


@dataclass(frozen=True)
class LogSummary:
    """The contents of a flight log, as ``gffsim log info`` shows them.

    Attributes
    ----------
    source
        The log file.
    kind
        ``"ArduPilot DataFlash"`` or ``"PX4 ULog"``.
    messages
        One :class:`MessageSummary` per message type, by name.
    found
        gffsim channel -> the log field it is read from (``"theta_rad"`` -> ``"ATT.Pitch"``).
    missing
        gffsim channel -> the log message that would carry it (``"airspeed_mps"`` ->
        ``"ARSP.Airspeed"``).
    parameters
        How many parameters the log stores (PARM values, ULog parameters).
    notes
        What an engineer should know (for example that BARO.Alt is relative to the ground at
        boot).
    """

    source: str
    kind: str
    messages: tuple[MessageSummary, ...]
    found: Mapping[str, str] = field(default_factory=dict)
    missing: Mapping[str, str] = field(default_factory=dict)
    parameters: int = 0
    notes: tuple[str, ...] = ()

    def message(self, name: str) -> MessageSummary:
        """The summary of one message type.

        Parameters
        ----------
        name
            The message name.

        Raises
        ------
        KeyError
            If the log has no such message.
        """
        for item in self.messages:
            if item.name == name:
                return item
        raise KeyError(name)

    def as_dict(self) -> dict[str, Any]:
        """The summary as JSON-ready data (what ``gffsim log info --json`` prints)."""
        return {
            "source": self.source,
            "kind": self.kind,
            "messages": {m.name: m.as_dict() for m in self.messages},
            "channels_found": dict(self.found),
            "channels_missing": dict(self.missing),
            "parameters": self.parameters,
            "notes": list(self.notes),
        }

    def text(self) -> str:
        """The summary as a plain-text table for a terminal."""
        width = max([len(m.name) for m in self.messages] + [7])
        lines = [
            f"{self.source}: {self.kind}, {len(self.messages)} message types, "
            f"{self.parameters} parameters",
            "",
            f"{'message':<{width}}  {'count':>7}  {'from [s]':>9}  {'to [s]':>9}  "
            f"{'rate [Hz]':>9}  {'largest gap [s]':>15}",
        ]
        for m in self.messages:
            lines.append(
                f"{m.name:<{width}}  {m.count:>7d}  {_cell(m.start_s, '9.3f')}  "
                f"{_cell(m.end_s, '9.3f')}  {_cell(m.rate_hz, '9.3g')}  "
                f"{_cell(m.largest_gap_s, '15.3g')}"
            )
        lines += ["", "channels found:"]
        lines += [f"  {name:<26} {origin}" for name, origin in self.found.items()] or ["  none"]
        lines += ["channels missing:"]
        lines += [
            f"  {name:<26} (would come from {carrier})" for name, carrier in self.missing.items()
        ] or ["  none"]
        if self.notes:
            lines += ["notes:", *(f"  {note}" for note in self.notes)]
        return "\n".join(lines)


def summarize_messages(times_s: Mapping[str, ArrayLike]) -> tuple[MessageSummary, ...]:
    """Count, span, median rate and largest gap of each message, from its time stamps.

    Parameters
    ----------
    times_s
        Message name -> its time stamps [s], in log order; an empty array for a message
        without a time stamp (counted by ``len``). NaN stamps are counted but not timed.

    Returns
    -------
    tuple of MessageSummary
        Sorted by name.
    """
    result = []
    for name in sorted(times_s):
        stamps = np.asarray(times_s[name], dtype=np.float64).ravel()
        count = int(stamps.size)
        timed = stamps[np.isfinite(stamps)]
        start = float(timed.min()) if timed.size else float("nan")
        end = float(timed.max()) if timed.size else float("nan")
        rate = gap = float("nan")
        if timed.size >= 2:
            steps = np.diff(np.sort(timed))
            positive = steps[steps > 0]
            if positive.size:
                rate = 1.0 / float(np.median(positive))
            gap = float(steps.max())
        result.append(MessageSummary(name, count, start, end, rate, gap))
    return tuple(result)


def _number(value: float) -> float | None:
    return None if not np.isfinite(value) else float(value)


def _cell(value: float, spec: str) -> str:
    width = int(spec.split(".")[0])
    return f"{'-':>{width}}" if not np.isfinite(value) else format(value, spec)
