"""Put channels sampled at their own times onto one uniform time base, without bridging gaps.

A log records each message at its own rate and with its own jitter and dropouts. Identification
wants every channel on one grid. :func:`resample_series` builds that grid over the span that every
channel covers and interpolates linearly between a channel's neighbouring samples, but only where
those samples are close: where a channel was silent for longer than ``max_gap_s`` its grid values
are NaN and the hole is listed as a :class:`~gffsim.flightdata.data.Gap`. :func:`find_gaps` finds
those holes in one channel's sample times.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError, shown
from gffsim.flightdata.data import FlightData, Gap

__all__ = [
    "DEFAULT_GAP_FACTOR",
    "MAX_SAMPLES",
    "find_gaps",
    "missing_gaps",
    "nice_rate",
    "resample_series",
]

# A channel is in a gap where it has no sample for longer than this many times its own median
# sample interval (when max_gap_s is not given). Five intervals tolerate the jitter and the
# occasional dropped message of a logger; a real dropout (a second of a 10 Hz message) is a gap.
DEFAULT_GAP_FACTOR = 5.0
# The largest grid resample_series builds (ten hours at 1 kHz is 3.6e7 samples).
MAX_SAMPLES = 50_000_000


def find_gaps(
    t_s: ArrayLike, max_gap_s: float, *, channel: str = "", what: str = "time"
) -> tuple[Gap, ...]:
    """The stretches where consecutive sample times are further apart than ``max_gap_s``.

    Parameters
    ----------
    t_s
        Sample times [s], shape ``(M,)``, non-decreasing.
    max_gap_s
        Longest silence that is not a gap [s], > 0. A step longer than this is a gap.
    channel
        Channel name put in each :class:`Gap`.
    what
        What ``t_s`` is, for the error message (a file and column, a log message).

    Returns
    -------
    tuple of Gap
        One per step longer than ``max_gap_s``, in time order; ``start_s`` is the last sample
        before the silence and ``end_s`` the first after it.

    Raises
    ------
    InputError
        If ``t_s`` is not a finite, non-decreasing 1-D array or ``max_gap_s`` is not a positive
        finite number.
    """
    times = _times(t_s, what)
    limit = _positive(max_gap_s, "max_gap_s")
    if times.size < 2:
        return ()
    steps = np.diff(times)
    where = np.flatnonzero(steps > limit)
    return tuple(Gap(channel, float(times[i]), float(times[i + 1])) for i in where)


def missing_gaps(channel: str, time_s: ArrayLike, values: ArrayLike) -> tuple[Gap, ...]:
    """The gaps of a channel already on a time base: its runs of NaN samples.

    Parameters
    ----------
    channel
        The channel's name, put in each :class:`Gap`.
    time_s
        Sample times [s], shape ``(N,)``.
    values
        The channel's samples, shape ``(N,)``; NaN where it has none.

    Returns
    -------
    tuple of Gap
        One per run of NaN, from the last finite sample before it to the first after it (the
        first or last sample time when the run touches an end of the record).
    """
    times = np.asarray(time_s, dtype=np.float64)
    missing = np.isnan(np.asarray(values, dtype=np.float64)).astype(np.int8)
    edges = np.diff(np.concatenate([[0], missing, [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)  # [start, end)
    last = times.size - 1
    return tuple(
        Gap(channel, float(times[max(int(i) - 1, 0)]), float(times[min(int(j), last)]))
        for i, j in zip(starts, ends, strict=True)
    )


def resample_series(
    series: Mapping[str, tuple[ArrayLike, ArrayLike]],
    units: Mapping[str, str],
    *,
    rate_hz: float | None = None,
    max_gap_s: float | None = None,
    start_s: float | None = None,
    end_s: float | None = None,
    source: str,
    aircraft: str | None = None,
    notes: Iterable[str] = (),
    origins: Mapping[str, str] | None = None,
) -> FlightData:
    """Channels sampled at their own times, on one uniform time base.

    The grid runs over the span every channel covers (from the latest first sample to the
    earliest last sample), cut to ``start_s``/``end_s``, and starts on a whole multiple of the
    step ``1/rate_hz`` so that logs of one clock share grid times. Each channel is interpolated
    linearly between its two neighbouring samples. Where a channel has no sample for longer
    than ``max_gap_s`` its grid values strictly between the samples on either side are NaN and
    the stretch is listed in :attr:`FlightData.gaps`: nothing is interpolated across a gap.
    A NaN value in a series counts as a missing sample; a repeated time keeps its first value.

    Parameters
    ----------
    series
        Channel name -> ``(t_s, values)``: sample times [s], shape ``(M,)``, non-decreasing,
        and the values at those times [the channel's unit], shape ``(M,)``. At least 2 samples
        each.
    units
        Channel name -> unit text, one for every channel of ``series``.
    rate_hz
        Rate of the grid [Hz], > 0. Default: the fastest channel's median sample rate, rounded
        by :func:`nice_rate` (a 49.8 Hz message gives 50 Hz).
    max_gap_s
        Longest silence of a channel that is still interpolated [s], > 0. Default: for each
        channel, :data:`DEFAULT_GAP_FACTOR` times its own median sample interval.
    start_s, end_s
        Keep only grid times in ``[start_s, end_s]`` [s, on the series' clock]; None keeps the
        whole common span.
    source
        Where the data came from (a file path), used in every error message.
    aircraft
        The aircraft flown, stored in the result.
    notes
        Notes stored in the result.
    origins
        Channel name -> what it was read from, stored in the result.

    Returns
    -------
    FlightData
        The channels on the grid, with the gaps found.

    Raises
    ------
    InputError
        One line naming ``source`` and the channel or argument: no channels, a channel without
        a unit, fewer than 2 samples, times not finite or decreasing, infinite values, channels
        whose time spans do not overlap, a window outside the data, a bad rate or gap length,
        or a grid longer than :data:`MAX_SAMPLES`.
    """
    if not series:
        raise InputError(f"{source}: no channels to resample")
    cleaned: dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]] = {}
    for name, pair in series.items():
        if name not in units:
            raise InputError(f"{source}: channel '{shown(name)}' has no unit")
        cleaned[name] = _clean(pair, f"{source}: channel '{shown(name)}'")
    rate = _default_rate(cleaned) if rate_hz is None else _positive(rate_hz, "rate_hz")
    limit = None if max_gap_s is None else _positive(max_gap_s, "max_gap_s")

    first = max(times[0] for times, _ in cleaned.values())
    last = min(times[-1] for times, _ in cleaned.values())
    if first > last:
        late = max(cleaned, key=lambda n: cleaned[n][0][0])
        early = min(cleaned, key=lambda n: cleaned[n][0][-1])
        raise InputError(
            f"{source}: channel '{shown(late)}' starts at {first:.6g} s, after channel "
            f"'{shown(early)}' ends at {last:.6g} s: they share no time"
        )
    lo = first if start_s is None else max(first, _finite(start_s, "start_s"))
    hi = last if end_s is None else min(last, _finite(end_s, "end_s"))
    step = 1.0 / rate
    # grid index k <-> time k*step; a tolerance of 1e-9 steps keeps a sample that sits on the
    # grid from being lost to rounding
    k0 = math.ceil(lo / step - 1e-9)
    k1 = math.floor(hi / step + 1e-9)
    count = k1 - k0 + 1
    if count < 2:
        raise InputError(
            f"{source}: the time {_span(start_s, end_s)} common to every channel "
            f"({first:.6g} s to {last:.6g} s) holds fewer than 2 samples at {rate:.6g} Hz"
        )
    if count > MAX_SAMPLES:
        raise InputError(
            f"{source}: {count} samples at rate_hz={rate:.6g} is more than {MAX_SAMPLES}; "
            f"choose a lower rate or a shorter window"
        )
    grid = np.arange(k0, k1 + 1, dtype=np.float64) * step
    # keep the ends inside the data despite rounding (np.interp would clamp, not extrapolate)
    grid[0] = max(grid[0], first)
    grid[-1] = min(grid[-1], last)

    channels: dict[str, NDArray[np.float64]] = {}
    gaps: list[Gap] = []
    for name, (times, values) in cleaned.items():
        allowed = limit if limit is not None else DEFAULT_GAP_FACTOR * _median_step(times)
        resampled = np.interp(grid, times, values)
        for gap in find_gaps(times, allowed, channel=name):
            if gap.end_s <= grid[0] or gap.start_s >= grid[-1]:
                continue
            resampled[(grid > gap.start_s) & (grid < gap.end_s)] = np.nan
            gaps.append(gap)
        channels[name] = resampled
    return FlightData(
        grid,
        channels,
        {name: units[name] for name in channels},
        source=source,
        aircraft=aircraft,
        gaps=tuple(sorted(gaps, key=lambda g: (g.start_s, g.channel))),
        notes=tuple(notes),
        origins=dict(origins or {}),
    )


# -- checks ------------------------------------------------------------------------------------
def _times(t_s: ArrayLike, what: str) -> NDArray[np.float64]:
    try:
        times = np.asarray(t_s, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{what}: sample times must be numbers") from None
    if times.ndim != 1:
        raise InputError(f"{what}: sample times must be one-dimensional")
    if not np.all(np.isfinite(times)):
        bad = int(np.flatnonzero(~np.isfinite(times))[0])
        raise InputError(f"{what}: sample time {bad} is not finite")
    back = np.flatnonzero(np.diff(times) < 0)
    if back.size:
        i = int(back[0])
        raise InputError(
            f"{what}: time goes backwards at sample {i + 1} "
            f"({times[i]:.6g} s then {times[i + 1]:.6g} s)"
        )
    return times


def _clean(
    pair: tuple[ArrayLike, ArrayLike], what: str
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Validated (times, values) with NaN samples and repeated times dropped."""
    try:
        t_raw, v_raw = pair
    except (TypeError, ValueError):
        raise InputError(f"{what}: expected a pair (t_s, values)") from None
    times = _times(t_raw, what)
    try:
        values = np.asarray(v_raw, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{what}: values must be numbers") from None
    if values.shape != times.shape:
        raise InputError(f"{what}: {values.size} values for {times.size} sample times")
    if np.any(np.isinf(values)):
        bad = int(np.flatnonzero(np.isinf(values))[0])
        raise InputError(f"{what}: value {bad} (at {times[bad]:.6g} s) is infinite")
    keep = np.isfinite(values)
    keep[1:] &= np.diff(times) > 0  # a repeated time keeps its first sample
    times, values = times[keep], values[keep]
    if times.size < 2:
        raise InputError(f"{what}: has {times.size} usable sample(s); at least 2 are needed")
    return times, values


def _median_step(times: NDArray[np.float64]) -> float:
    return float(np.median(np.diff(times)))


def _default_rate(cleaned: Mapping[str, tuple[NDArray[np.float64], NDArray[np.float64]]]) -> float:
    fastest = max(1.0 / _median_step(times) for times, _ in cleaned.values())
    return nice_rate(fastest)


# loggers run at round rates (ArduPilot 10/25/50/400 Hz, PX4 50/100/200/250 Hz)
_NICE_MANTISSAS = (1.0, 1.2, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)


def nice_rate(rate_hz: float) -> float:
    """A measured sample rate rounded to the round rate a logger runs at.

    Parameters
    ----------
    rate_hz
        A measured rate [Hz], > 0, such as the inverse of a median sample interval.

    Returns
    -------
    float
        The nearest of 1, 1.2, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten when
        one is within 5 % (99.0 Hz -> 100 Hz, 24.6 Hz -> 25 Hz), otherwise the rate to two
        significant figures (33.3 Hz -> 33 Hz) [Hz].
    """
    rate = _positive(rate_hz, "rate_hz")
    decade = 10.0 ** math.floor(math.log10(rate))
    nearest = min((m * decade for m in _NICE_MANTISSAS), key=lambda r: abs(r - rate))
    if abs(nearest - rate) <= 0.05 * rate:
        return float(nearest)
    return float(f"{rate:.2g}")


def _positive(value: float, name: str) -> float:
    number = _finite(value, name)
    if number <= 0:
        raise InputError(f"{name} must be > 0, got {number:.6g}")
    return number


def _finite(value: float, name: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got '{shown(value)}'") from None
    if not math.isfinite(number):
        raise InputError(f"{name} must be finite, got {number}")
    return number


def _span(start_s: float | None, end_s: float | None) -> str:
    if start_s is None and end_s is None:
        return "span"
    start = "the start" if start_s is None else f"{start_s:.6g} s"
    end = "the end" if end_s is None else f"{end_s:.6g} s"
    return f"window from {start} to {end}"
