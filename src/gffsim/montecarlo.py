"""Monte Carlo rehearsal: dispersed aircraft and start conditions, flown in chunks of runs.

The pure core of ``gffsim montecarlo``: no files, no plots, no command line. It parses the
dispersions, draws each run's values from the run's own random stream, trims each run and flies
a chunk of runs through one call of the batched engine (:func:`gffsim.batch.simulate_batch`),
and returns the chunk as plain columns. The command (:mod:`gffsim.cli_montecarlo`) writes them.

What may be dispersed
    Any parameter of :class:`gffsim.parameters.ParameterSet` (``Cm_q_per_rad``, ``mass_kg``,
    ``CD0``, ``alpha_max_rad``...; in SI units and radians) and three start conditions of the
    trim each run starts from: ``airspeed_mps``, ``altitude_m`` and ``gamma_rad``.

Distributions
    ``NAME=normal:MEAN:STD`` (STD 0 or more) and ``NAME=uniform:LOW:HIGH`` (LOW below HIGH), or
    a multivariate normal over several names from a covariance (:func:`covariance_from_data`).

Reproducibility
    Run i's random stream is child i of ``numpy.random.SeedSequence(master_seed)``, that is
    ``SeedSequence(master_seed).spawn(runs)[i]``, built directly as
    ``SeedSequence(master_seed, spawn_key=(i,))``. Its first child draws the run's dispersed
    values (the covariance block first, then each single dispersion in the order given); its
    second child gives the run's turbulence seed (the ``seed`` column). So run i's values never
    depend on the chunk size, on the number of workers, or on which runs were flown before it.

Draws outside the plausible range
    A spec whose centre (the normal's mean, or a uniform's ends) lies outside the parameter's
    plausible range is refused (:class:`~gffsim.errors.InputError`). A normal draw that falls
    outside it (a far tail) is not flown: the run is recorded with status ``outside range``,
    naming the parameter, the value and the range.

Runs that are not flown
    Each row has a ``status``: ``flown``; ``no trim`` (the trim does not exist; ``stop_reason``
    is ``"no trim: <reason>"``, a :class:`~gffsim.errors.TrimError` reason such as
    ``thrust_above_max``); ``elevator limit`` or ``throttle limit`` (below); or ``outside
    range``. A run that is not flown has no reductions: they are
    missing (null), never NaN.

The aircraft flown is the rigid aircraft of the paper (COB-2021-1010 eqs 9-14), with its
engine spool, elevator servo and fuel burn when asked for (``engine``, ``actuator``,
``burn_fuel``): the model file's ``[engine]`` and ``[actuator]``, shared by every run. Without
a servo, a run whose trim elevator plus the input would pass an elevator limit is not flown
(status ``elevator limit``), as :func:`gffsim.simulate.simulate` refuses it; with one, the servo
stops at the limits. With the engine, a run whose trim throttle plus the throttle input leaves
0 (idle) to 1 (maximum) is not flown (status ``throttle limit``), as ``gffsim simulate`` refuses
it.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gffsim.aircraft.model import Aircraft
from gffsim.dynamics.kernel import OUTPUT_NAMES
from gffsim.errors import InputError, shown
from gffsim.inputs import PiecewiseConstant, Sampled

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "MAX_AIRCRAFT_STEPS",
    "MAX_CHUNK_SIZE",
    "MAX_COVARIANCE_PARAMETERS",
    "MAX_HISTORY_SAMPLES",
    "MAX_RUNS",
    "START_CONDITIONS",
    "STATUSES",
    "ChunkResult",
    "Covariance",
    "Dispersion",
    "Dispersions",
    "MonteCarloPlan",
    "chunk_bounds",
    "covariance_from_data",
    "draw_values",
    "fly_chunk",
    "history_sample_count",
    "parse_dispersion",
    "reduction_column",
    "run_seeds",
]

MAX_RUNS = 1_000_000
"""Most runs of one Monte Carlo [-] (about 30 min here at 20 s per run)."""
DEFAULT_CHUNK_SIZE = 512
"""Runs flown in one call of the batched engine [-]."""
MAX_CHUNK_SIZE = 20_000
"""Most runs in one chunk [-]: its aircraft objects and reductions stay within a few MB."""
MAX_COVARIANCE_PARAMETERS = 64
"""Most parameters in one covariance [-]."""
MAX_AIRCRAFT_STEPS = 1e11
"""Most integration steps over all runs (runs x duration / step) [-]: about 2 to 3 hours on
the 2 cores here, at 1e7 aircraft-steps per second."""
MAX_HISTORY_SAMPLES = 2_500_000
"""Most samples over all saved histories [-]: runs x samples per run (about 250 MB as a table
of 13 columns); 1,000 histories of a 20 s run at every 0.01 s step fit (2,002 samples each, at
most, with the steps that end on input switches)."""

# the start conditions a dispersion may name: name -> (lower, upper, unit, range in words);
# the ranges are those of the trim (gffsim.trim.trim) and of the ISA model (0 to 20,000 m)
START_CONDITIONS: dict[str, tuple[float, float, str]] = {
    "airspeed_mps": (0.0, 350.0, "m/s"),
    "altitude_m": (0.0, 20_000.0, "m"),
    "gamma_rad": (-math.pi / 3, math.pi / 3, "rad"),
}
_OPEN_BELOW = {"airspeed_mps"}  # a positive airspeed: 0 itself is outside

STATUSES = ("flown", "no trim", "elevator limit", "throttle limit", "outside range")
"""The ``status`` of a run: flown, or why it was not."""


def _number(value: float) -> str:
    return f"{value:.6g}"


def reduction_column(output: str, which: str) -> str:
    """The summary column of an output's peak or minimum, the unit kept last.

    Parameters
    ----------
    output
        An output name of the batched engine (``"alpha_rad"``, ``"nz_g"``, ``"ax_mps2"``).
    which
        ``"max"`` or ``"min"``.

    Returns
    -------
    str
        ``"alpha_max_rad"``, ``"nz_min_g"``, ``"pitch_rate_max_radps"``.
    """
    stem, _, unit = output.rpartition("_")
    return f"{stem}_{which}_{unit}"


# ----------------------------------------------------------------------------- dispersions


@dataclass(frozen=True)
class _Target:
    """What a dispersed name means: a parameter of theta or a start condition."""

    name: str  # theta name or start-condition name
    lower: float
    upper: float
    unit: str
    low_open: bool
    high_open: bool
    range_text: str
    parameter: bool  # True: a ParameterSet entry; False: a start condition

    def contains(self, values: NDArray[np.float64]) -> NDArray[np.bool_]:
        above = values > self.lower if self.low_open else values >= self.lower
        below = values < self.upper if self.high_open else values <= self.upper
        return np.asarray(above & below)


def _all_parameter_names() -> list[str]:
    from gffsim.parameters import PARAMETER_FIELDS, ParameterSet

    return list(ParameterSet(list(PARAMETER_FIELDS)).names)


def _target(name: str) -> _Target:
    """The parameter or start condition ``name`` names; an unknown name gets a hint."""
    from gffsim.parameters import ParameterSet

    if name in START_CONDITIONS:
        low, high, unit = START_CONDITIONS[name]
        degrees = f" ({math.degrees(low):g} to {math.degrees(high):g} deg)" if unit == "rad" else ""
        low_text = f"above {_number(low)}" if name in _OPEN_BELOW else _number(low)
        return _Target(
            name,
            low,
            high,
            unit,
            name in _OPEN_BELOW,
            False,
            f"{low_text} to {_number(high)} {unit}{degrees}",
            False,
        )
    if name.endswith("_deg"):  # the numbers are radians: a _deg name would mislead
        raise InputError(
            f"'{shown(name)}': give {name.removesuffix('_deg')}_rad, with the numbers in radians"
        )
    try:
        parameter = ParameterSet([name]).parameters[0]
    except InputError:
        known = [*_all_parameter_names(), *START_CONDITIONS]
        close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise InputError(
            f"unknown parameter '{shown(name)}'{hint}; give one of {', '.join(known)}"
        ) from None
    r = parameter.file_range
    return _Target(
        parameter.name,
        parameter.lower,
        parameter.upper,
        parameter.unit,
        r.low_open,
        r.high_open,
        parameter.range_text(),
        True,
    )


@dataclass(frozen=True)
class Dispersion:
    """One dispersed quantity and its distribution.

    Attributes
    ----------
    name
        A theta name of :class:`~gffsim.parameters.ParameterSet` (``"Cm_q_per_rad"``) or a
        start condition (``"airspeed_mps"``, ``"altitude_m"``, ``"gamma_rad"``).
    distribution
        ``"normal"`` or ``"uniform"``.
    first, second
        Mean and standard deviation of a normal, or the low and high ends of a uniform
        [the quantity's unit: SI, rad].
    """

    name: str
    distribution: str
    first: float
    second: float

    @property
    def mean(self) -> float:
        """Mean of the distribution [the quantity's unit]."""
        return self.first if self.distribution == "normal" else 0.5 * (self.first + self.second)

    @property
    def std(self) -> float:
        """Standard deviation [the quantity's unit]; (HIGH - LOW) / sqrt(12) for a uniform."""
        if self.distribution == "normal":
            return self.second
        return (self.second - self.first) / math.sqrt(12.0)

    @property
    def text(self) -> str:
        """The spec as written on the command line, numbers in full precision."""
        return f"{self.name}={self.distribution}:{self.first!r}:{self.second!r}"

    def sample(self, generator: np.random.Generator) -> float:
        """One draw from ``generator`` (one standard normal, or one uniform on [0, 1)).

        Parameters
        ----------
        generator
            The run's own generator.

        Returns
        -------
        float
            The value [the quantity's unit].
        """
        if self.distribution == "normal":
            return self.first + self.second * float(generator.standard_normal())
        return self.first + (self.second - self.first) * float(generator.random())


_DISTRIBUTIONS = {"normal": ("MEAN", "STD"), "uniform": ("LOW", "HIGH")}


def parse_dispersion(text: str) -> Dispersion:
    """A ``NAME=normal:MEAN:STD`` or ``NAME=uniform:LOW:HIGH`` spec.

    Parameters
    ----------
    text
        The spec; numbers in SI units and radians (``Cm_q_per_rad=normal:-1.56:0.3``,
        ``mass_kg=uniform:19:21``, ``gamma_rad=normal:0:0.02``).

    Returns
    -------
    Dispersion
        With the name as theta names it (``alpha_max_deg`` becomes ``alpha_max_rad``).

    Raises
    ------
    InputError
        One line naming the spec: its form, an unknown name (with the closest known one), a
        number that is not finite, a negative STD, LOW not below HIGH, or a centre (MEAN, or
        LOW and HIGH) outside the quantity's plausible range.
    """
    where = f"--disperse '{shown(text)}'"
    name, equals, rest = text.partition("=")
    kind, _, numbers = rest.partition(":")
    kind = kind.strip().lower()
    if not equals or not name.strip() or kind not in _DISTRIBUTIONS:
        raise InputError(
            f"{where}: expected NAME=normal:MEAN:STD or NAME=uniform:LOW:HIGH "
            "(e.g. Cm_q_per_rad=normal:-1.56:0.3)"
        )
    labels = _DISTRIBUTIONS[kind]
    parts = numbers.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        first, second = (float(p) for p in parts)
    except ValueError:
        raise InputError(
            f"{where}: expected {kind}:{labels[0]}:{labels[1]}, two numbers after '{kind}:'"
        ) from None
    for label, value in zip(labels, (first, second), strict=True):
        if not math.isfinite(value):
            raise InputError(f"{where}: {label} {value:g} is not a finite number")
    if kind == "normal" and second < 0:
        raise InputError(f"{where}: STD {second:g} is negative; give 0 or more")
    if kind == "uniform" and not first < second:
        raise InputError(f"{where}: LOW {first:g} must be below HIGH {second:g}")
    try:
        target = _target(name.strip())
    except InputError as error:
        raise InputError(f"{where}: {error}") from None
    ends = [first] if kind == "normal" else [first, second]
    for label, value in zip(labels, ends, strict=False):
        if not target.contains(np.array([value]))[0]:
            raise InputError(
                f"{where}: {label} {value:g} is outside the plausible range of {target.name}, "
                f"{target.range_text}"
            )
    return Dispersion(target.name, kind, first, second)


@dataclass(frozen=True)
class Covariance:
    """A multivariate normal over named quantities (an identification's estimate).

    Attributes
    ----------
    names
        The quantities, as for :class:`Dispersion` (theta names or start conditions).
    mean
        Shape ``(p,)`` [each quantity's unit].
    covariance
        Shape ``(p, p)``, symmetric positive semi-definite [products of the units].
    factor
        ``L`` with ``L L^T = covariance`` (from the eigen-decomposition, so a singular
        covariance is accepted): a draw is ``mean + L z`` with z standard normal.
    """

    names: tuple[str, ...]
    mean: NDArray[np.float64]
    covariance: NDArray[np.float64]
    factor: NDArray[np.float64] = field(repr=False)

    @property
    def std(self) -> NDArray[np.float64]:
        """Standard deviations, the square roots of the diagonal, shape ``(p,)``."""
        return np.sqrt(np.diag(self.covariance))

    def as_data(self) -> dict[str, Any]:
        """The JSON form read by :func:`covariance_from_data`."""
        return {
            "parameters": list(self.names),
            "mean": self.mean.tolist(),
            "covariance": self.covariance.tolist(),
        }


def covariance_from_data(data: object, *, where: str = "covariance") -> Covariance:
    """A covariance from its JSON form.

    The form is ``{"parameters": [NAME, ...], "mean": [p numbers], "covariance": [[p x p
    numbers]]}``, in SI units and radians: NAME as for ``--disperse``, the mean vector and the
    covariance matrix in the order of the names.

    Parameters
    ----------
    data
        The parsed JSON.
    where
        The file, for the messages.

    Returns
    -------
    Covariance

    Raises
    ------
    InputError
        One line naming the file and the key: missing or extra keys, an unknown or repeated
        name, shapes that do not match, a number that is not finite, a matrix that is not
        symmetric (relative 1e-9) or not positive semi-definite (an eigenvalue below -1e-10 of
        the largest), or a mean outside a quantity's plausible range.
    """
    if not isinstance(data, Mapping):
        raise InputError(f"{where}: expected a JSON object with parameters, mean and covariance")
    keys = {"parameters", "mean", "covariance"}
    missing, extra = keys - set(data), set(data) - keys
    if missing or extra:
        words = [f"missing {', '.join(sorted(missing))}"] if missing else []
        words += [f"unknown key {', '.join(shown(k) for k in sorted(extra))}"] if extra else []
        raise InputError(f"{where}: {'; '.join(words)} (keys: parameters, mean, covariance)")
    names = data["parameters"]
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        raise InputError(f"{where}: parameters must be a non-empty list of names")
    if len(names) > MAX_COVARIANCE_PARAMETERS:
        raise InputError(f"{where}: {len(names)} parameters; at most {MAX_COVARIANCE_PARAMETERS}")
    targets = []
    for name in names:
        try:
            targets.append(_target(name))
        except InputError as error:
            raise InputError(f"{where}: parameters: {error}") from None
    resolved = [t.name for t in targets]
    for name in resolved:
        if resolved.count(name) > 1:
            raise InputError(f"{where}: parameters: {name} is named twice")
    p = len(names)

    def numbers(key: str, shape: tuple[int, ...]) -> NDArray[np.float64]:
        value = data[key]
        try:
            array = np.array(value, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"{where}: {key} must hold numbers only") from None
        if array.shape != shape:
            raise InputError(f"{where}: {key} has shape {array.shape}; {p} parameters need {shape}")
        if not np.all(np.isfinite(array)):
            raise InputError(f"{where}: {key} holds a number that is not finite")
        return array

    mean = numbers("mean", (p,))
    cov = numbers("covariance", (p, p))
    scale = float(np.max(np.abs(cov))) if cov.size else 0.0
    if np.any(np.abs(cov - cov.T) > 1e-9 * scale):
        i, j = np.unravel_index(np.argmax(np.abs(cov - cov.T)), cov.shape)
        raise InputError(
            f"{where}: covariance is not symmetric: [{i}][{j}] = {cov[i, j]:g} but "
            f"[{j}][{i}] = {cov[j, i]:g}"
        )
    cov = 0.5 * (cov + cov.T)
    eigenvalues, vectors = np.linalg.eigh(cov)
    if eigenvalues[0] < -1e-10 * max(float(eigenvalues[-1]), 0.0) or eigenvalues[-1] < 0:
        raise InputError(
            f"{where}: covariance is not positive semi-definite (eigenvalue "
            f"{eigenvalues[0]:.3g}); a covariance has no negative eigenvalue"
        )
    for target, value in zip(targets, mean, strict=True):
        if not target.contains(np.array([value]))[0]:
            raise InputError(
                f"{where}: mean of {target.name} = {value:g} is outside its plausible range, "
                f"{target.range_text}"
            )
    factor = vectors * np.sqrt(np.clip(eigenvalues, 0.0, None))  # V diag(sqrt(w)): L L^T = C
    return Covariance(tuple(resolved), mean, cov, factor)


@dataclass(frozen=True)
class Dispersions:
    """Everything dispersed: an optional covariance block, then single dispersions.

    Parameters
    ----------
    singles
        Single dispersions, drawn in this order after the covariance block.
    covariance
        A multivariate normal, or None.

    Raises
    ------
    InputError
        If a quantity is dispersed twice.
    """

    singles: tuple[Dispersion, ...] = ()
    covariance: Covariance | None = None

    def __post_init__(self) -> None:
        covariance = self._covariance_names
        seen: list[str] = list(covariance)
        for single in self.singles:
            if single.name in seen:
                by = "--from-covariance" if single.name in covariance else "an earlier --disperse"
                raise InputError(f"--disperse {single.name}: it is dispersed by {by} already")
            seen.append(single.name)

    @property
    def _covariance_names(self) -> tuple[str, ...]:
        return self.covariance.names if self.covariance is not None else ()

    @property
    def names(self) -> tuple[str, ...]:
        """The dispersed quantities, in the order of the drawn values."""
        return (*self._covariance_names, *(s.name for s in self.singles))

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """The dispersed parameters of theta (not the start conditions), in draw order."""
        return tuple(n for n in self.names if n not in START_CONDITIONS)

    def draw(self, generator: np.random.Generator) -> NDArray[np.float64]:
        """One run's values: p standard normals for the covariance block, then one draw each.

        Parameters
        ----------
        generator
            The run's own generator.

        Returns
        -------
        numpy.ndarray
            Shape ``(len(names),)`` [each quantity's unit].
        """
        values: list[float] = []
        if self.covariance is not None:
            z = generator.standard_normal(len(self.covariance.names))
            values.extend(self.covariance.mean + self.covariance.factor @ z)
        values.extend(single.sample(generator) for single in self.singles)
        return np.array(values, dtype=np.float64)


def _run_streams(master_seed: int, run: int) -> tuple[np.random.Generator, int]:
    """Run ``run``'s generator of dispersed values and its turbulence seed (module docstring)."""
    values, turbulence = np.random.SeedSequence(master_seed, spawn_key=(run,)).spawn(2)
    seed = int(turbulence.generate_state(1, np.uint64)[0] >> np.uint64(1))  # fits an int64
    return np.random.Generator(np.random.PCG64(values)), seed


def run_seeds(master_seed: int, first: int, stop: int) -> NDArray[np.int64]:
    """The turbulence seeds of runs ``first`` to ``stop - 1``.

    Parameters
    ----------
    master_seed
        The Monte Carlo's seed, 0 or more.
    first, stop
        The runs, ``first <= run < stop``.

    Returns
    -------
    numpy.ndarray
        Shape ``(stop - first,)``, each from 0 to 2^63 - 1.
    """
    return np.array([_run_streams(master_seed, i)[1] for i in range(first, stop)], dtype=np.int64)


def _draws(
    dispersions: Dispersions, master_seed: int, first: int, stop: int
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """:func:`draw_values` and :func:`run_seeds` together, each run's streams made once."""
    streams = [_run_streams(master_seed, i) for i in range(first, stop)]
    values = [dispersions.draw(generator) for generator, _ in streams]
    seeds = np.array([seed for _, seed in streams], dtype=np.int64)
    return np.array(values, dtype=np.float64).reshape(stop - first, len(dispersions.names)), seeds


def draw_values(
    dispersions: Dispersions, master_seed: int, first: int, stop: int
) -> NDArray[np.float64]:
    """The dispersed values of runs ``first`` to ``stop - 1``, each from its own stream.

    Parameters
    ----------
    dispersions
        What is dispersed.
    master_seed
        The Monte Carlo's seed, 0 or more.
    first, stop
        The runs, ``first <= run < stop``.

    Returns
    -------
    numpy.ndarray
        Shape ``(stop - first, len(dispersions.names))`` [each quantity's unit]. Row k is the
        same whatever ``first`` and ``stop`` are, for run ``first + k``.
    """
    return _draws(dispersions, master_seed, first, stop)[0]


def chunk_bounds(runs: int, chunk_size: int) -> list[tuple[int, int]]:
    """The runs of each chunk, ``[(first, stop), ...]``, in order.

    Parameters
    ----------
    runs
        Number of runs, 1 to :data:`MAX_RUNS`.
    chunk_size
        Runs per chunk (the last may be shorter), 1 to :data:`MAX_CHUNK_SIZE`.

    Returns
    -------
    list of tuple of int
    """
    return [(first, min(first + chunk_size, runs)) for first in range(0, runs, chunk_size)]


# ------------------------------------------------------------------------------------ runs


@dataclass(frozen=True)
class MonteCarloPlan:
    """One Monte Carlo: the aircraft, what is dispersed, the flight and the seeds.

    Attributes
    ----------
    aircraft
        The nominal aircraft (a single one). Its engine, servo and sensors are not flown.
    dispersions
        What is dispersed.
    airspeed_mps, altitude_m, gamma_rad
        The nominal trim condition: true airspeed [m/s], altitude [m], flight-path angle [rad].
    duration_s
        Length of each run [s].
    elevator
        Elevator increment over each run's trim [rad], or None.
    throttle
        Throttle increment over each run's trim throttle [-] (with ``engine``), or None.
    engine, actuator, burn_fuel
        Fly the aircraft's engine spool, its elevator servo, and fuel burn (with ``engine``).
    turbulence
        ``None``, ``"light"``, ``"moderate"`` or ``"severe"`` (Dryden, MIL-F-8785C).
    turbulence_ramp_s
        Time over which the turbulence grows to full strength [s].
    master_seed
        The Monte Carlo's seed, 0 or more.
    runs
        Number of runs.
    histories
        Full time histories are kept for runs 0 to ``histories - 1``.
    history_every
        Keep every k-th integration step in the histories [-].
    step_s
        Fixed Runge-Kutta step of the batched engine [s]; with the servo the engine takes at
        most 1/50 of its lag (give that step here, so that the bounds count it).
    pilot
        A pilot in the loop (:class:`gffsim.pilot.Pilot`), designed at each run's own trim,
        or None for fixed controls. The runs are flown together in the parallel pilot loop
        (:func:`gffsim.pilot.batch.fly_batch_piloted`), through the same gusts of their seeds
        as without the pilot.
    """

    aircraft: Aircraft
    dispersions: Dispersions
    airspeed_mps: float
    altitude_m: float
    gamma_rad: float
    duration_s: float
    elevator: PiecewiseConstant | Sampled | None = None
    throttle: PiecewiseConstant | Sampled | None = None
    engine: bool = False
    actuator: bool = False
    burn_fuel: bool = False
    turbulence: str | None = None
    turbulence_ramp_s: float = 5.0
    master_seed: int = 0
    runs: int = 1
    histories: int = 0
    history_every: int = 1
    step_s: float = 0.01
    pilot: Any = None

    def __post_init__(self) -> None:
        if not 1 <= self.runs <= MAX_RUNS:
            raise InputError(f"runs = {self.runs} must be from 1 to {MAX_RUNS:,}")
        if not 0 <= self.histories <= self.runs:
            raise InputError(f"histories = {self.histories} must be from 0 to runs ({self.runs})")
        if self.history_every < 1:
            raise InputError(f"history_every = {self.history_every} must be 1 or more")
        if self.master_seed < 0:
            raise InputError(f"master_seed = {self.master_seed} must be 0 or more")
        steps = self.runs * math.ceil(self.duration_s / self.step_s)
        if steps > MAX_AIRCRAFT_STEPS:
            raise InputError(
                f"--runs {self.runs:,} x --duration {self.duration_s:g} s at "
                f"{self.step_s:g} s steps is {steps:.3g} aircraft-steps, above the "
                f"{MAX_AIRCRAFT_STEPS:.3g} bound (hours of computing); fly fewer or shorter runs"
            )
        if self.throttle is not None and not self.engine:
            raise InputError("a throttle input needs the engine (engine=True)")
        if self.burn_fuel and not self.engine:
            raise InputError("burning fuel needs the engine (engine=True)")

    @property
    def columns(self) -> tuple[str, ...]:
        """The summary's columns, in order (:class:`ChunkResult`)."""
        reductions = [reduction_column(y, which) for y in OUTPUT_NAMES for which in ("max", "min")]
        return (
            "run",
            "seed",
            *self.dispersions.names,
            "status",
            "stop_reason",
            "stop_time_s",
            "trim_alpha_rad",
            "trim_elevator_rad",
            "trim_thrust_N",
            *reductions,
        )


@dataclass(frozen=True)
class ChunkResult:
    """The rows of one chunk of runs, as columns (no file format).

    Attributes
    ----------
    first, stop
        The runs, ``first <= run < stop``.
    columns
        Name -> array of shape ``(stop - first,)``, in :attr:`MonteCarloPlan.columns` order:
        ``run`` and ``seed`` (int64), the dispersed values, ``status`` and ``stop_reason``
        (str), ``stop_time_s`` [s], the trim's alpha [rad], elevator [rad] and thrust [N], and
        the peak and minimum of each output (``alpha_max_rad``, ``nz_max_g``,
        ``altitude_min_m``...).
    valid
        Name -> bool array for the columns that a run not flown leaves missing (the trim and
        the reductions; stop_time_s): False where the value is missing (it is 0.0 there in
        ``columns``, never NaN).
    history_runs
        The runs whose full histories were kept, shape ``(K,)``.
    history_time_s
        Times of the history samples [s], shape ``(n_h,)``.
    histories
        Shape ``(K, n_h, len(history_outputs))`` [SI, rad]; samples after a run's stop are
        not meaningful (see ``history_length``).
    history_length
        Samples of each kept history up to its run's stop, shape ``(K,)``.
    history_outputs
        The output names of the histories' last axis.
    """

    first: int
    stop: int
    columns: dict[str, NDArray[Any]]
    valid: dict[str, NDArray[np.bool_]]
    history_runs: NDArray[np.int64]
    history_time_s: NDArray[np.float64]
    histories: NDArray[np.float64]
    history_length: NDArray[np.int64]
    history_outputs: tuple[str, ...] = OUTPUT_NAMES


def history_sample_count(duration_s: float, step_s: float, history_every: int) -> int:
    """Samples in one saved history: the integration grid kept every ``history_every`` points.

    Parameters
    ----------
    duration_s
        Length of the run [s].
    step_s
        Integration step [s].
    history_every
        Keep every k-th grid point [-].

    Returns
    -------
    int
        An upper bound (the grid also ends a step on each input breakpoint).
    """
    return math.ceil(duration_s / step_s) // history_every + 2


def _outside_message(target: _Target, value: float) -> str:
    return (
        f"{target.name} = {_number(value)} drawn outside its plausible range, {target.range_text}"
    )


def fly_chunk(plan: MonteCarloPlan, first: int, stop: int) -> ChunkResult:
    """Draw, trim and fly runs ``first`` to ``stop - 1`` (one call of the batched engine).

    Parameters
    ----------
    plan
        The Monte Carlo.
    first, stop
        The runs, ``0 <= first < stop <= plan.runs``.

    Returns
    -------
    ChunkResult
        One row per run, flown or not (see the module documentation); the histories of the
        runs below ``plan.histories`` that were flown.
    """
    if not 0 <= first < stop <= plan.runs:
        raise InputError(f"runs {first} to {stop} are not within 0 to {plan.runs}")
    from gffsim.batch import simulate_batch
    from gffsim.trim import trim_batch

    n = stop - first
    dispersions = plan.dispersions
    values, seeds = _draws(dispersions, plan.master_seed, first, stop)
    status = np.full(n, "flown", dtype=object)
    reason = np.full(n, "", dtype=object)

    # draws outside the plausible range are not flown (the first such value names the run)
    for k, name in enumerate(dispersions.names):
        target = _target(name)
        outside = ~target.contains(values[:, k]) & (status == "flown")
        for i in np.flatnonzero(outside):
            status[i], reason[i] = "outside range", _outside_message(target, values[i, k])

    condition = {
        "airspeed_mps": np.full(n, plan.airspeed_mps),
        "altitude_m": np.full(n, plan.altitude_m),
        "gamma_rad": np.full(n, plan.gamma_rad),
    }
    for k, name in enumerate(dispersions.names):
        if name in condition:
            condition[name] = values[:, k].copy()

    candidates = np.flatnonzero(status == "flown")
    aircraft = _aircraft_rows(plan, values, candidates) if candidates.size else plan.aircraft
    trim_alpha, trim_elevator, trim_thrust = np.zeros(n), np.zeros(n), np.zeros(n)
    trimmed = np.zeros(n, dtype=bool)
    states, inputs = np.zeros((n, 6)), np.zeros((n, 2))
    if candidates.size:
        bt = trim_batch(
            aircraft,
            condition["airspeed_mps"][candidates],
            condition["altitude_m"][candidates],
            condition["gamma_rad"][candidates],
        )
        ok = np.asarray(bt.ok, dtype=bool)
        for j, i in enumerate(candidates):
            if not ok[j]:
                status[i], reason[i] = "no trim", f"no trim: {bt.reason[j]}"
        states[candidates], inputs[candidates] = bt.states, bt.inputs
        trim_alpha[candidates] = bt.alpha_rad
        trim_elevator[candidates] = bt.elevator_rad
        trim_thrust[candidates] = bt.thrust_N
        trimmed[candidates] = ok

    # without a servo the elevator input must stay within each run's limits (simulate refuses
    # it otherwise; a servo stops at them)
    if plan.elevator is not None and not plan.actuator:
        low, high = plan.elevator.value_range
        e_min = _attribute(plan, values, "elevator_min_rad")
        e_max = _attribute(plan, values, "elevator_max_rad")
        beyond = trimmed & ((trim_elevator + high > e_max) | (trim_elevator + low < e_min))
        for i in np.flatnonzero(beyond):
            status[i] = "elevator limit"
            peak = trim_elevator[i] + (high if trim_elevator[i] + high > e_max[i] else low)
            reason[i] = (
                f"elevator limit: trim {math.degrees(trim_elevator[i]):+.2f} deg plus the input "
                f"reaches {math.degrees(peak):+.2f} deg, beyond "
                f"{math.degrees(e_min[i]):+.2f} to {math.degrees(e_max[i]):+.2f} deg"
            )

    # the throttle input must keep each run's trim throttle plus it within idle to maximum
    if plan.throttle is not None:
        low, high = plan.throttle.value_range
        idle = _attribute(plan, values, "thrust_idle_N")
        most = _attribute(plan, values, "thrust_max_N")
        base = np.where(trimmed, (trim_thrust - idle) / np.where(most > idle, most - idle, 1.0), 0)
        beyond = (status == "flown") & ((base + high > 1.0) | (base + low < 0.0))
        for i in np.flatnonzero(beyond):
            status[i] = "throttle limit"
            peak = base[i] + (high if base[i] + high > 1.0 else low)
            reason[i] = (
                f"throttle limit: trim throttle {base[i]:.3f} plus the input reaches "
                f"{peak:.3f}, outside 0 (idle) to 1 (maximum)"
            )

    flown = np.flatnonzero(status == "flown")
    columns: dict[str, NDArray[Any]] = {
        "run": np.arange(first, stop, dtype=np.int64),
        "seed": seeds,
    }
    for k, name in enumerate(dispersions.names):
        columns[name] = values[:, k].copy()
    stop_time = np.zeros(n)
    reductions = {reduction_column(y, w): np.zeros(n) for y in OUTPUT_NAMES for w in ("max", "min")}
    history_runs = np.zeros(0, dtype=np.int64)
    history_time = np.zeros(0)
    histories = np.zeros((0, 0, len(OUTPUT_NAMES)))
    history_length = np.zeros(0, dtype=np.int64)
    if flown.size:
        same = flown.size == candidates.size  # then every candidate flies: reuse its batch
        flown_aircraft = aircraft if same else _aircraft_rows(plan, values, flown)
        keep = [j for j, i in enumerate(flown) if first + i < plan.histories]
        fly = simulate_batch if plan.pilot is None else _piloted_batch(plan, condition, flown)
        result = fly(
            flown_aircraft,
            states[flown],
            plan.duration_s,
            base_inputs=inputs[flown],
            elevator=plan.elevator,
            throttle=plan.throttle,
            engine=plan.engine,
            actuator=plan.actuator,
            burn_fuel=plan.burn_fuel,
            turbulence=plan.turbulence,
            seeds=seeds[flown] if plan.turbulence is not None else None,
            turbulence_ramp_s=plan.turbulence_ramp_s,
            step_s=plan.step_s,
            histories=keep,
            history_every=plan.history_every,
        )
        for y in OUTPUT_NAMES:
            for w in ("max", "min"):
                reductions[reduction_column(y, w)][flown] = result.reductions[f"{y}_{w}"]
        reason[flown] = np.asarray(result.stop_reason, dtype=object)
        stop_time[flown] = result.stop_time_s
        if keep:
            history_runs = first + flown[np.asarray(result.history_index, dtype=int)]
            history_time = np.asarray(result.history_time_s, dtype=float)
            histories = np.asarray(result.histories, dtype=float)
            # up to the stop: the engine fills the rest with NaN; a diverged run's last
            # non-finite rows are cut too, so a saved history never holds a NaN
            finite = np.all(np.isfinite(histories), axis=2)
            history_length = np.where(
                finite.all(axis=1), finite.shape[1], np.argmin(finite, axis=1)
            ).astype(np.int64)
    columns["status"] = status.astype(str)
    columns["stop_reason"] = reason.astype(str)
    columns["stop_time_s"] = stop_time
    columns["trim_alpha_rad"] = np.where(trimmed, trim_alpha, 0.0)
    columns["trim_elevator_rad"] = np.where(trimmed, trim_elevator, 0.0)
    columns["trim_thrust_N"] = np.where(trimmed, trim_thrust, 0.0)
    is_flown = status == "flown"
    valid: dict[str, NDArray[np.bool_]] = {
        "stop_time_s": is_flown.copy(),
        "trim_alpha_rad": trimmed.copy(),
        "trim_elevator_rad": trimmed.copy(),
        "trim_thrust_N": trimmed.copy(),
    }
    for name, column in reductions.items():
        good = is_flown & np.isfinite(column)
        columns[name] = np.where(good, column, 0.0)
        valid[name] = good
    return ChunkResult(
        first=first,
        stop=stop,
        columns={name: columns[name] for name in plan.columns},
        valid=valid,
        history_runs=np.asarray(history_runs, dtype=np.int64),
        history_time_s=history_time,
        histories=histories,
        history_length=history_length,
    )


def _piloted_batch(
    plan: MonteCarloPlan, condition: dict[str, NDArray[np.float64]], flown: NDArray[np.intp]
) -> Any:
    """simulate_batch with the plan's pilot: each run's pilot designed at its own trim
    (condition), all flown in one parallel loop (:func:`gffsim.pilot.batch.fly_batch_piloted`)
    through the gusts of their seeds, as the fixed-controls batch meets them."""

    def fly(
        aircraft: Aircraft, states: NDArray[np.float64], duration_s: float, **given: Any
    ) -> Any:
        from gffsim.batch import _row
        from gffsim.dynamics.kernel import kernel_parameters
        from gffsim.pilot import design_pilot
        from gffsim.pilot.batch import fly_batch_piloted
        from gffsim.trim import trim

        count = states.shape[0]
        designs = []
        for j in range(count):
            one = _row(aircraft, j)
            i = int(flown[j])
            trimmed = trim(
                one,
                float(condition["airspeed_mps"][i]),
                float(condition["altitude_m"][i]),
                float(condition["gamma_rad"][i]),
            )
            designs.append(
                design_pilot(one, trimmed, plan.pilot, engine=plan.engine, servo=plan.actuator)
            )
        params = kernel_parameters(aircraft)
        params = np.ascontiguousarray(np.broadcast_to(params, (count, params.shape[1])))
        return fly_batch_piloted(
            params,
            states,
            np.asarray(given["base_inputs"], dtype=float),
            duration_s,
            designs,
            elevator=plan.elevator,
            throttle=plan.throttle,
            vehicle=(plan.actuator, plan.engine, plan.burn_fuel),
            turbulence=plan.turbulence,
            seeds=given["seeds"],
            turbulence_ramp_s=plan.turbulence_ramp_s,
            step_s=plan.step_s,
            histories=list(given["histories"]),
            history_every=int(given["history_every"]),
        )

    return fly


def _attribute(plan: MonteCarloPlan, values: NDArray[np.float64], name: str) -> NDArray[Any]:
    """A theta entry for every run: its dispersed value, or the nominal aircraft's."""
    names = plan.dispersions.names
    if name in names:
        return values[:, names.index(name)]
    return np.full(values.shape[0], getattr(plan.aircraft, name))


def _aircraft_rows(
    plan: MonteCarloPlan, values: NDArray[np.float64], rows: NDArray[np.intp]
) -> Aircraft:
    """The aircraft of the given runs: a stacked batch, or the nominal one when no parameter
    is dispersed (then it flies every run)."""
    names = plan.dispersions.parameter_names
    if not names:
        return plan.aircraft
    from gffsim.parameters import ParameterSet

    columns = [plan.dispersions.names.index(n) for n in names]
    return ParameterSet(list(names)).batch(plan.aircraft, values[rows][:, columns])
