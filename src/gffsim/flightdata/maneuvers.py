"""Find the manoeuvres in a flight record: where the elevator (or another input) is excited.

A manoeuvre is a stretch where the input departs from its trim by more than the record's noise
allows. The method, in four steps:

1. **Noise.** The sample-to-sample noise sigma of the input is estimated robustly from its first
   differences (1.4826 x their median absolute deviation, / sqrt 2), which the few large steps
   of a doublet do not disturb.
2. **Trim.** The trim is a running median (``trim_window_s``): first of every sample, which
   keeps the step of a retrim and ignores a manoeuvre shorter than half the window, then of
   the quiet samples only, interpolated across each manoeuvre.
3. **Stretches.** Samples further from the trim than ``threshold`` (default: 5 sigma, at least
   ``min_amplitude``) are excited; stretches closer together than ``merge_s`` are one
   manoeuvre (a multisine crosses its trim many times), and each is widened to where the input
   is back within 3 sigma of the trim. Stretches shorter than ``min_duration_s`` are spikes.
4. **Kind.** The signs of the excited samples, in order, name it: one sign a ``"pulse"``, two
   equal runs of opposite sign a ``"doublet"``, four alternating runs in the ratio 3:2:1:1 a
   ``"3211"``, five runs or more a ``"multisine"`` (or any other sweep), anything else
   ``"other"``.

A gap in the channel ends a manoeuvre: nothing is joined across it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import median_filter

from gffsim.errors import InputError
from gffsim.flightdata.data import FlightData

__all__ = ["KINDS", "Maneuver", "find_maneuvers"]

KINDS = ("doublet", "3211", "multisine", "pulse", "other")
"""The kinds of manoeuvre :func:`find_maneuvers` names."""

_NOISE_SIGMAS = 5.0  # excited: further from trim than this many noise sigmas
_QUIET_SIGMAS = 3.0  # back at trim: within this many
_MAD_TO_SIGMA = 1.4826  # sigma of a normal distribution per median absolute deviation
_CARRIED_BY = {
    "elevator_rad": (
        "AETR.Elev or the RCOU output of SERVOn_FUNCTION 19 in an ArduPilot log, "
        "actuator_outputs in a PX4 log"
    ),
}


@dataclass(frozen=True)
class Maneuver:
    """One manoeuvre found in a record.

    Attributes
    ----------
    start_s
        First sample where the input has left its trim [s, on the data's clock].
    end_s
        First sample where it is back at trim [s] (the record's last sample if it never is).
    kind
        One of :data:`KINDS`.
    channel
        The input examined (``"elevator_rad"``).
    peak
        Largest departure from trim [the channel's unit].
    """

    start_s: float
    end_s: float
    kind: str
    channel: str = "elevator_rad"
    peak: float = math.nan

    @property
    def duration_s(self) -> float:
        """Length of the manoeuvre [s]."""
        return self.end_s - self.start_s


def find_maneuvers(
    data: FlightData,
    *,
    channel: str = "elevator_rad",
    threshold: float | None = None,
    min_amplitude: float = math.radians(0.1),
    min_duration_s: float = 0.1,
    merge_s: float = 1.0,
    trim_window_s: float = 10.0,
) -> list[Maneuver]:
    """The stretches of a record where an input is excited, in time order.

    Parameters
    ----------
    data
        The flight data.
    channel
        The input to examine [its unit, e.g. rad].
    threshold
        Departure from trim that counts as excited [the channel's unit], > 0; default 5 times
        the record's noise sigma, and at least ``min_amplitude``.
    min_amplitude
        Smallest default threshold [the channel's unit], >= 0; 0.1 deg for an elevator in rad.
    min_duration_s
        Shortest manoeuvre [s], >= 0; shorter stretches are spikes.
    merge_s
        Stretches closer than this [s], >= 0, are one manoeuvre.
    trim_window_s
        Length of the running median that follows the trim [s], > 0.

    Returns
    -------
    list of Maneuver
        Empty for a quiet record.

    Raises
    ------
    InputError
        If the data has no such channel (naming it) or an argument is out of range.
    """
    carried_by = _CARRIED_BY.get(channel)
    values = np.asarray(data.channel(channel, carried_by=carried_by), dtype=np.float64)
    for name, value, low in (
        ("min_amplitude", min_amplitude, 0.0),
        ("min_duration_s", min_duration_s, 0.0),
        ("merge_s", merge_s, 0.0),
    ):
        if not (math.isfinite(value) and value >= low):
            raise InputError(f"{name} must be a finite number >= {low:g}, got {value}")
    if not (math.isfinite(trim_window_s) and trim_window_s > 0):
        raise InputError(f"trim_window_s must be a positive time [s], got {trim_window_s}")
    if threshold is not None and not (math.isfinite(threshold) and threshold > 0):
        raise InputError(f"threshold must be a positive number, got {threshold}")
    finite = np.isfinite(values)
    if np.count_nonzero(finite) < 3:
        return []
    dt = data.dt_s
    t = data.time_s

    sigma = _noise_sigma(values)
    default_limit = max(_NOISE_SIGMAS * sigma, min_amplitude)
    limit = threshold if threshold is not None else default_limit
    # back at trim: within 3 sigma, or half the default threshold for a record without noise
    # (a servo's pulse-width steps); never below rounding
    scale = float(np.nanmax(np.abs(values)))
    quiet_band = max(_QUIET_SIGMAS * sigma, 0.5 * default_limit, 1e-9 * max(scale, 1.0))

    # the running median of every sample follows a retrim (a median keeps the step) and
    # ignores a manoeuvre shorter than half its window; then again from the quiet samples only
    trim = _running_trim(t, values, finite, trim_window_s, dt)
    excited = finite & (np.abs(values - trim) > limit)
    for _ in range(2):
        trim = _running_trim(t, values, finite & ~_widen(excited, merge_s, dt), trim_window_s, dt)
        excited = finite & (np.abs(values - trim) > limit)
    deviation = values - trim

    found: list[Maneuver] = []
    for first, last in _stretches(excited, finite, merge_s, dt):
        start = first
        while start > 0 and finite[start - 1] and abs(deviation[start - 1]) > quiet_band:
            start -= 1
        end = last
        while end + 1 < values.size and finite[end + 1] and abs(deviation[end + 1]) > quiet_band:
            end += 1
        back = min(end + 1, values.size - 1)  # first sample at trim again
        if t[back] - t[start] < max(min_duration_s, 2.5 * dt):
            continue
        segment = deviation[start : end + 1]
        kind = _kind(segment, limit, reached_end=back == end)
        found.append(
            Maneuver(
                float(t[start]),
                float(t[back]),
                kind,
                channel=channel,
                peak=float(np.max(np.abs(segment))),
            )
        )
    # widening may make neighbours touch: keep them apart, in order
    merged: list[Maneuver] = []
    for m in found:
        if merged and m.start_s < merged[-1].end_s:
            continue
        merged.append(m)
    return merged


def _noise_sigma(values: NDArray[np.float64]) -> float:
    """Robust sample-noise sigma from the first differences (white noise: var(diff) = 2 s^2)."""
    steps = np.diff(values)
    steps = steps[np.isfinite(steps)]
    if steps.size == 0:
        return 0.0
    mad = float(np.median(np.abs(steps - np.median(steps))))
    return _MAD_TO_SIGMA * mad / math.sqrt(2.0)


def _widen(mask: NDArray[np.bool_], merge_s: float, dt: float) -> NDArray[np.bool_]:
    """The mask grown by merge_s / 2 on each side (so that the trim ignores the edges too)."""
    reach = math.ceil(0.5 * merge_s / dt) + 1
    if not mask.any():
        return mask
    kernel = np.ones(2 * reach + 1)
    return np.convolve(mask.astype(float), kernel, mode="same") > 0


def _running_trim(
    t: NDArray[np.float64],
    values: NDArray[np.float64],
    quiet: NDArray[np.bool_],
    window_s: float,
    dt: float,
) -> NDArray[np.float64]:
    """Running median of the quiet samples, interpolated in time across the rest."""
    if np.count_nonzero(quiet) < 3:
        return np.full_like(values, np.nanmedian(values))
    size = max(1, min(round(window_s / dt), int(np.count_nonzero(quiet))))
    smoothed = median_filter(values[quiet], size=size, mode="nearest")
    return np.interp(t, t[quiet], smoothed)


def _stretches(
    excited: NDArray[np.bool_], finite: NDArray[np.bool_], merge_s: float, dt: float
) -> list[tuple[int, int]]:
    """(first, last) excited sample of each stretch, joining those closer than merge_s but
    never across a NaN sample."""
    index = np.flatnonzero(excited)
    if index.size == 0:
        return []
    gap_limit = merge_s / dt
    runs: list[tuple[int, int]] = []
    first = prev = int(index[0])
    for i in index[1:]:
        k = int(i)
        if k - prev > gap_limit or not np.all(finite[prev : k + 1]):
            runs.append((first, prev))
            first = k
        prev = k
    runs.append((first, prev))
    return runs


def _kind(deviation: NDArray[np.float64], limit: float, *, reached_end: bool) -> str:
    """Name a manoeuvre from the signs and lengths of its excited levels (beyond ``limit``,
    where noise cannot flip a sign)."""
    signs = np.sign(deviation) * (np.abs(deviation) > limit)
    signs = signs[signs != 0]
    if signs.size == 0:
        return "other"
    change = np.flatnonzero(np.diff(signs) != 0)
    lengths = np.diff(np.concatenate([[0], change + 1, [signs.size]])).astype(float)
    runs = lengths.size
    if runs == 1:
        return "other" if reached_end else "pulse"  # a step that never comes back is not a pulse
    if runs == 2 and _ratios(lengths, (1, 1)):
        return "doublet"
    if runs == 4 and _ratios(lengths, (3, 2, 1, 1)):
        return "3211"
    if runs >= 5:
        return "multisine"
    return "other"


def _ratios(lengths: NDArray[np.float64], pattern: tuple[int, ...]) -> bool:
    """Run lengths in the given ratio, each within 25 % (and a sample) of it."""
    unit = lengths.sum() / sum(pattern)
    return all(
        abs(n - p * unit) <= 0.25 * p * unit + 1.0 for n, p in zip(lengths, pattern, strict=True)
    )
