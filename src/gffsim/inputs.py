"""Input signals that know their own breakpoints: doublet, 3-2-1-1, step and pulse.

Every manoeuvre here is piecewise constant. A :class:`PiecewiseConstant` holds the switch times
and the level after each, so a simulation can restart its integrator exactly at each switch
instead of stepping blindly over a discontinuity. Signals add: ``doublet(...) + step(...)``.
Intervals are half-open: a doublet of amplitude A, start t0 and half-period w is +A over
[t0, t0 + w) and -A over [t0 + w, t0 + 2w).

Signs follow the aircraft's convention: a positive elevator increment is trailing-edge down,
which pitches the nose down when Cm_delta_e < 0.

Each signal made by the functions here remembers what it is (:class:`InputPart`: a doublet of
amplitude A from t0 with half-period w ...), so a figure title or a report can name the
manoeuvre with :meth:`PiecewiseConstant.describe`. Sums and scalings keep that description.

A logged or computed input is a :class:`Sampled` time series (T, U), held between samples
(zero-order hold, the default: a logged command holds until its next sample) or interpolated
linearly, as python-control's ``input_output_response`` does. :func:`gffsim.simulate.simulate`
flies it with a fixed-step integrator whose steps end on every sample time.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError, shown

__all__ = [
    "SAMPLED_INTERPOLATIONS",
    "InputPart",
    "PiecewiseConstant",
    "Sampled",
    "doublet",
    "pulse",
    "step",
    "three_two_one_one",
    "zero",
]

# kind -> (what the width is called, or None for a step)
_WIDTH_NAMES: dict[str, str | None] = {
    "doublet": "half-period",
    "3-2-1-1": "unit pulse",
    "pulse": "width",
    "step": None,
}


@dataclass(frozen=True)
class InputPart:
    """What one named manoeuvre is, for labels: a doublet, 3-2-1-1, pulse or step.

    Attributes
    ----------
    kind
        ``"doublet"``, ``"3-2-1-1"``, ``"pulse"`` or ``"step"``.
    amplitude
        Its amplitude, in the unit of the signal (e.g. [rad] for the elevator).
    start_s
        Start time [s].
    width_s
        Half-period, unit pulse or pulse length [s]; None for a step.
    """

    kind: str
    amplitude: float
    start_s: float
    width_s: float | None = None

    def describe(self, unit: str = "", factor: float = 1.0) -> str:
        """One phrase, e.g. ``"doublet +1 deg, start 1 s, half-period 0.5 s"``.

        Parameters
        ----------
        unit
            Unit to print after the amplitude (e.g. ``"deg"``).
        factor
            Factor from the signal's unit to ``unit`` (e.g. 180/pi from rad to deg).
        """
        amplitude = f"{factor * self.amplitude:+.3g}" + (f" {unit}" if unit else "")
        width_name = _WIDTH_NAMES.get(self.kind)
        if width_name is None or self.width_s is None:
            return f"{self.kind} {amplitude} at {self.start_s:g} s"
        return f"{self.kind} {amplitude}, start {self.start_s:g} s, {width_name} {self.width_s:g} s"


@dataclass(frozen=True)
class PiecewiseConstant:
    """A signal that is 0 before its first breakpoint and ``levels[i]`` from ``breakpoints_s[i]``.

    Attributes
    ----------
    breakpoints_s
        Strictly increasing switch times [s].
    levels
        Value from each switch time until the next (in the unit of the signal, e.g. [rad]).
        The last level holds for ever.
    parts
        The named manoeuvres it is the sum of (for labels only; not part of equality). Empty
        for zero, and for a signal built from breakpoints and levels directly.
    """

    breakpoints_s: tuple[float, ...] = ()
    levels: tuple[float, ...] = ()
    parts: tuple[InputPart, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        if len(self.breakpoints_s) != len(self.levels):
            raise InputError("a signal needs one level per breakpoint")
        if not all(np.isfinite(self.breakpoints_s)) or not all(np.isfinite(self.levels)):
            raise InputError("signal times and levels must be finite")
        if any(b <= a for a, b in zip(self.breakpoints_s, self.breakpoints_s[1:], strict=False)):
            raise InputError("signal breakpoints must be strictly increasing")

    def __call__(self, time_s: ArrayLike) -> NDArray[np.float64]:
        """The signal at ``time_s`` [s] (any shape)."""
        values = np.concatenate(([0.0], self.levels))
        index = np.searchsorted(self.breakpoints_s, np.asarray(time_s, dtype=float), side="right")
        return values[index]

    def __add__(self, other: PiecewiseConstant) -> PiecewiseConstant:
        if not isinstance(other, PiecewiseConstant):
            return NotImplemented
        times = np.union1d(self.breakpoints_s, other.breakpoints_s)
        named = self._named and other._named
        return PiecewiseConstant(
            tuple(float(t) for t in times),
            tuple(float(v) for v in self(times) + other(times)),
            (*self.parts, *other.parts) if named else (),
        )

    def __mul__(self, factor: float) -> PiecewiseConstant:
        parts = tuple(replace(p, amplitude=factor * p.amplitude) for p in self.parts)
        return PiecewiseConstant(
            self.breakpoints_s, tuple(factor * v for v in self.levels), parts if self._named else ()
        )

    __rmul__ = __mul__

    @property
    def held(self) -> bool:
        """Always True: the signal holds each level until the next breakpoint."""
        return True

    @property
    def _named(self) -> bool:
        """True when ``parts`` describes the whole signal (zero counts as described)."""
        return bool(self.parts) or not self.levels

    @property
    def is_zero(self) -> bool:
        """True when the signal is zero at every time."""
        return not any(self.levels)

    def describe(self, unit: str = "", factor: float = 1.0) -> str:
        """The manoeuvre in words, e.g. ``"doublet +1 deg, start 1 s, half-period 0.5 s"``.

        Parameters
        ----------
        unit
            Unit to print after each amplitude (e.g. ``"deg"``).
        factor
            Factor from the signal's unit to ``unit`` (e.g. 180/pi from rad to deg).

        Returns
        -------
        str
            ``"none"`` for the zero signal; the named parts joined by ``" + "``; or, for a
            signal given by breakpoints and levels, its number of switches and its range.
        """
        if self.is_zero:
            return "none"
        if self._named:
            return " + ".join(p.describe(unit, factor) for p in self.parts)
        low, high = (factor * v for v in self.value_range)
        suffix = f" {unit}" if unit else ""
        count = len(self.breakpoints_s)
        switches = f"{count} switch{'es' if count > 1 else ''}"
        return f"{switches} between {low:+.3g} and {high:+.3g}{suffix}"

    @property
    def value_range(self) -> tuple[float, float]:
        """The lowest and highest value the signal ever takes, zero included."""
        values = (0.0, *self.levels)
        return min(values), max(values)


def _pattern(
    start_s: float, width_s: float, units: Sequence[int], amplitude: float, kind: str
) -> PiecewiseConstant:
    """Consecutive pulses of ``units[i]`` widths with alternating sign, then zero."""
    if not np.isfinite(start_s) or start_s < 0:
        raise InputError(f"start_s = {start_s:g} must be a non-negative number of seconds")
    if not np.isfinite(width_s) or width_s <= 0:
        raise InputError(f"width_s = {width_s:g} must be a positive number of seconds")
    if not np.isfinite(amplitude):
        raise InputError(f"amplitude = {amplitude:g} must be finite")
    edges = start_s + width_s * np.cumsum((0, *units))
    if not (np.all(np.isfinite(edges)) and np.all(np.diff(edges) > 0)):
        raise InputError(
            f"start_s = {start_s:g} and width_s = {width_s:g} do not give distinct finite "
            "switch times"
        )
    signs = [(-1.0) ** i for i in range(len(units))]
    return PiecewiseConstant(
        tuple(float(t) for t in edges),
        (*tuple(amplitude * s for s in signs), 0.0),
        (InputPart(kind, float(amplitude), float(start_s), float(width_s)),),
    )


def doublet(amplitude: float, start_s: float, width_s: float) -> PiecewiseConstant:
    """A doublet: +amplitude over [start, start + w), -amplitude over [start + w, start + 2w).

    Parameters
    ----------
    amplitude
        Height of each half (signal unit, e.g. [rad] for the elevator).
    start_s
        Start time t0 [s].
    width_s
        Half-period w [s].

    Returns
    -------
    PiecewiseConstant
    """
    return _pattern(start_s, width_s, (1, 1), amplitude, "doublet")


def three_two_one_one(amplitude: float, start_s: float, width_s: float) -> PiecewiseConstant:
    """A 3-2-1-1: +A for 3w, -A for 2w, +A for w, -A for w, then zero.

    Parameters
    ----------
    amplitude
        Pulse height (signal unit).
    start_s
        Start time [s].
    width_s
        The unit pulse width w [s].

    Returns
    -------
    PiecewiseConstant
    """
    return _pattern(start_s, width_s, (3, 2, 1, 1), amplitude, "3-2-1-1")


def pulse(amplitude: float, start_s: float, width_s: float) -> PiecewiseConstant:
    """A single pulse of ``amplitude`` over [start, start + width).

    Parameters
    ----------
    amplitude
        Pulse height (signal unit).
    start_s
        Start time [s].
    width_s
        Pulse length [s].

    Returns
    -------
    PiecewiseConstant
    """
    return _pattern(start_s, width_s, (1,), amplitude, "pulse")


def step(amplitude: float, start_s: float) -> PiecewiseConstant:
    """A step to ``amplitude`` at ``start_s`` [s], held for ever.

    Parameters
    ----------
    amplitude
        Step height (signal unit).
    start_s
        Step time [s].

    Returns
    -------
    PiecewiseConstant
    """
    if not np.isfinite(start_s) or start_s < 0:
        raise InputError(f"start_s = {start_s:g} must be a non-negative number of seconds")
    if not np.isfinite(amplitude):
        raise InputError(f"amplitude = {amplitude:g} must be finite")
    return PiecewiseConstant(
        (float(start_s),),
        (float(amplitude),),
        (InputPart("step", float(amplitude), float(start_s)),),
    )


def zero() -> PiecewiseConstant:
    """The signal that is zero for ever (hold the trim value)."""
    return PiecewiseConstant()


SAMPLED_INTERPOLATIONS: tuple[str, ...] = ("zoh", "linear")


@dataclass(frozen=True, eq=False)
class Sampled:
    """An input given as samples (T, U): zero before the first sample, then held or interpolated.

    With ``interpolation="zoh"`` (zero-order hold) the value from ``time_s[i]`` until
    ``time_s[i + 1]`` is ``values[i]``: intervals are half-open, as for
    :class:`PiecewiseConstant`. With ``"linear"`` it goes linearly from ``values[i]`` to
    ``values[i + 1]`` over that interval. Before ``time_s[0]`` the signal is 0 (the trim
    value, since every input is an increment over it); after the last sample it holds the
    last value.

    Attributes
    ----------
    time_s
        Strictly increasing, non-negative sample times [s], shape ``(n,)``, n >= 1.
    values
        The signal at each sample time, shape ``(n,)`` (its unit, e.g. [rad] for the elevator).
    interpolation
        ``"zoh"`` or ``"linear"``.
    source
        Where the samples come from, for labels (e.g. a file name); empty if unknown.
    """

    time_s: NDArray[np.float64]
    values: NDArray[np.float64]
    interpolation: str = "zoh"
    source: str = ""
    # made once in __post_init__ from the above, not given (see there)
    _held: NDArray[np.float64] = field(init=False, repr=False, compare=False)
    _after: NDArray[np.float64] = field(init=False, repr=False, compare=False)
    _ranks: NDArray[np.float64] = field(init=False, repr=False, compare=False)
    _range: tuple[float, float] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        time_s = np.array(self.time_s, dtype=float).reshape(-1)
        values = np.array(self.values, dtype=float).reshape(-1)
        if time_s.size == 0 or time_s.shape != values.shape:
            raise InputError(
                f"a sampled input needs as many values as times, at least one (got "
                f"{time_s.size} times and {values.size} values)"
            )
        if self.interpolation not in SAMPLED_INTERPOLATIONS:
            raise InputError(
                f"interpolation '{shown(str(self.interpolation))}' is not one of "
                f"{', '.join(SAMPLED_INTERPOLATIONS)}"
            )
        if not (np.all(np.isfinite(time_s)) and np.all(np.isfinite(values))):
            raise InputError("sampled input times and values must be finite")
        if time_s[0] < 0:
            raise InputError(f"sampled input times must be 0 or more (the first is {time_s[0]:g})")
        if np.any(np.diff(time_s) <= 0):
            raise InputError("sampled input times must be strictly increasing")
        time_s.flags.writeable = False
        values.flags.writeable = False
        object.__setattr__(self, "time_s", time_s)
        object.__setattr__(self, "values", values)
        # made once, not per call: the held values (0 before the first sample), the times
        # after a -inf (see __call__), the rank of each sample, and the value range
        object.__setattr__(self, "_held", np.concatenate(([0.0], values)))
        object.__setattr__(self, "_after", np.concatenate(([-np.inf], time_s)))
        object.__setattr__(self, "_ranks", np.arange(1.0, time_s.size + 1.0))
        object.__setattr__(
            self, "_range", (min(0.0, float(values.min())), max(0.0, float(values.max())))
        )

    def __call__(self, time_s: ArrayLike) -> NDArray[np.float64]:
        """The signal at ``time_s`` [s] (any shape)."""
        t = np.asarray(time_s, dtype=float)
        if self.interpolation == "linear":
            # np.interp holds the end values outside the samples; before the first it is 0
            inside = np.interp(t, self.time_s, self.values)
            return np.where(t < self.time_s[0], 0.0, inside)
        return self._held[self._samples_until(t)]

    def _samples_until(self, t: NDArray[np.float64]) -> NDArray[np.intp]:
        """How many sample times are at or before each ``t``: ``np.searchsorted(time_s, t,
        side="right")``, exactly, found by :func:`numpy.interp` of the ranks 1..n.

        numpy's interp starts each search where the previous one ended, so a sorted ``t`` (a
        simulation's step times) costs a constant per time instead of a binary search's
        log2(n) cache misses: 6000 times on 6000 samples in about half the time. Between
        samples i and i + 1 the interpolated rank is i + 1 plus a fraction in [0, 1] that
        rounding can carry to i + 2, never below i + 1; one comparison with the time before
        takes that back. A NaN time counts as before the first sample.
        """
        run = self._run_of_samples(t)
        if run is not None:
            return run
        n = self.time_s.size
        rank = np.asarray(np.interp(t, self.time_s, self._ranks, left=0.0)).astype(np.intp)
        np.clip(rank, 0, n, out=rank)  # a NaN's rank is undefined
        return rank - (self._after[rank] > t)

    def _run_of_samples(self, t: NDArray[np.float64]) -> NDArray[np.intp] | None:
        """The ranks of :meth:`_samples_until` without a search when the times after the first
        are consecutive sample times (a grid's step starts when its steps are the sample
        intervals: a log replayed at its own rate); None for any other times."""
        if t.ndim != 1 or t.size < 3:
            return None
        first = int(np.searchsorted(self.time_s, t[1], side="left"))  # t[1] is this sample
        last = first + t.size - 2  # and t[-1] this one
        if last >= self.time_s.size or self.time_s[first] != t[1] or self.time_s[last] != t[-1]:
            return None
        if not np.array_equal(t[1:], self.time_s[first : last + 1]):
            return None
        rank = np.arange(first, last + 2)  # t[k] = time_s[first + k - 1]: first + k at or before
        rank[0] = np.searchsorted(self.time_s, t[0], side="right")
        return rank

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sampled):
            return NotImplemented
        return (
            self.interpolation == other.interpolation
            and np.array_equal(self.time_s, other.time_s)
            and np.array_equal(self.values, other.values)
        )

    __hash__ = None  # type: ignore[assignment]

    def __mul__(self, factor: float) -> Sampled:
        return Sampled(self.time_s, factor * self.values, self.interpolation, self.source)

    __rmul__ = __mul__

    @property
    def held(self) -> bool:
        """True for zero-order hold: the value holds from each sample until the next."""
        return self.interpolation == "zoh"

    @property
    def breakpoints_s(self) -> NDArray[np.float64]:
        """The sample times [s]: where the signal (or its slope) may change (read-only)."""
        return self.time_s

    @property
    def is_zero(self) -> bool:
        """True when the signal is zero at every time."""
        return self._range == (0.0, 0.0)

    @property
    def value_range(self) -> tuple[float, float]:
        """The lowest and highest value the signal ever takes, zero included.

        Linear interpolation never leaves the range of the samples, so this is exact for both.
        """
        return self._range

    def describe(self, unit: str = "", factor: float = 1.0) -> str:
        """The input in words, e.g. ``"6001 samples (zero-order hold) from in.csv, 0 to 60 s,
        between -1 and +1 deg"``.

        Parameters
        ----------
        unit
            Unit to print after the range (e.g. ``"deg"``).
        factor
            Factor from the signal's unit to ``unit`` (e.g. 180/pi from rad to deg).
        """
        if self.is_zero:
            return "none"
        how = "zero-order hold" if self.interpolation == "zoh" else "linear interpolation"
        count = self.time_s.size
        source = f" from {self.source}" if self.source else ""
        low, high = (factor * v for v in self.value_range)
        suffix = f" {unit}" if unit else ""
        return (
            f"{count} sample{'s' if count > 1 else ''} ({how}){source}, "
            f"{self.time_s[0]:g} to {self.time_s[-1]:g} s, between {low:+.3g} and "
            f"{high:+.3g}{suffix}"
        )
