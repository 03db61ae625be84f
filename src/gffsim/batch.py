"""Many aircraft at once: fixed-step RK4 over a batch, with streaming reductions.

:func:`simulate_batch` flies N aircraft, each with its own parameters, start state, base inputs
and turbulence, through the same manoeuvre, in one compiled kernel parallel over aircraft
(:mod:`gffsim.integrator`, compiled by numba; NumPy when numba is absent, with the same
numbers). It keeps per aircraft only what a Monte Carlo needs: the peak and minimum of every
output of the observation model (:data:`OUTPUT_NAMES`), the final state, why and when the flight
stopped, and full time histories for the aircraft that ask for them. Memory so stays bounded:
about 1 kB per aircraft (its parameters, start, reductions and final state), plus the
histories, plus the turbulence of one chunk of aircraft.

The grid is shared: fixed steps of at most ``step_s`` that end on every switch of the
manoeuvre, as in :func:`gffsim.simulate.simulate` for a sampled input. At 10 ms steps the
20 s doublet of the GFF stays within 1e-9 rad in alpha of the adaptive reference.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim import _numba
from gffsim.aircraft.model import Aircraft, aircraft_row
from gffsim.atmosphere import _density
from gffsim.dynamics.kernel import (
    OUTPUT_NAMES,
    OUTPUT_UNITS,
    P_AREA,
    P_CD0,
    P_CHORD,
    P_CL_ALPHA,
    P_CM_ALPHA,
    P_CM_Q,
    P_INERTIA,
    P_MASS,
    P_SERVO_TAU,
    P_SPOOL_DOWN,
    P_SPOOL_UP,
    P_TABLES,
    P_THRUST_IDLE,
    P_THRUST_MAX,
    STOP_REASONS,
    VEHICLE_STATES,
    kernel_parameters,
    limit_margins,
    still_air,
)
from gffsim.dynamics.longitudinal import STATE_NAMES
from gffsim.dynamics.tables import steepest as tables_steepest
from gffsim.errors import InputError, shown
from gffsim.inputs import PiecewiseConstant, Sampled, zero
from gffsim.integrator import (
    SERVO_STEP_LAGS,
    batch_loop_numpy,
    stage_commands,
    step_grid,
)
from gffsim.trim import TrimResult

__all__ = [
    "BACKENDS",
    "MAX_AIRCRAFT",
    "MAX_GRID_STEPS",
    "OUTPUT_NAMES",
    "OUTPUT_UNITS",
    "STEP_RANGE_S",
    "STOP_REASONS",
    "BatchResult",
    "fly_on_grid",
    "simulate_batch",
    "turbulence_seeds",
]

BACKENDS = ("auto", "numba", "numpy")
STEP_RANGE_S = (1e-4, 0.05)  # fixed step [s]: 0.1 ms to 50 ms
MAX_AIRCRAFT = 1_000_000  # per call; memory is about 300 B each plus histories
MAX_GRID_STEPS = 10_000_000  # steps of one flight
MAX_HISTORY_BYTES = 2 * 2**30
MAX_PARAMETER_BYTES = 2**30
"""Largest parameter array of one call [bytes]: 1 GiB (a table of 40 knots puts some 300
numbers in each aircraft's row)."""
_CHUNK = 1024  # aircraft per call of the loop (bounds the turbulence arrays)
_REASONS = (*STOP_REASONS, "diverged (a state became infinite or NaN)")


@dataclass(frozen=True)
class BatchResult:
    """What :func:`simulate_batch` keeps of N flights.

    Attributes
    ----------
    grid_s
        The integration grid [s], shape ``(n + 1,)``.
    reductions
        ``"<output>_max"`` and ``"<output>_min"`` for every output of :data:`OUTPUT_NAMES`
        (units of :data:`OUTPUT_UNITS`), each of shape ``(N,)``: the peak and minimum at the
        step ends up to the stop.
    final_states
        The state at the stop (or the end), shape ``(N, 6)`` [SI, rad].
    stop_code
        0 for a completed flight, else the index in :attr:`STOP_REASONS`-like ``stop_reason``.
    stop_time_s
        When each flight ended [s], shape ``(N,)``.
    history_index
        Which aircraft have a history, shape ``(K,)``.
    history_time_s
        Times of the history samples [s], shape ``(n_h,)``.
    histories
        Outputs of :data:`OUTPUT_NAMES` at those times, shape ``(K, n_h, 12)``; after a stop
        the rows are NaN (see :attr:`history_length`).
    """

    grid_s: NDArray[np.float64]
    reductions: dict[str, NDArray[np.float64]]
    final_states: NDArray[np.float64]
    stop_code: NDArray[np.int64]
    stop_time_s: NDArray[np.float64]
    history_index: NDArray[np.int64]
    history_time_s: NDArray[np.float64]
    histories: NDArray[np.float64]

    @property
    def count(self) -> int:
        """Number of aircraft N."""
        return int(self.stop_code.size)

    @property
    def stop_reason(self) -> NDArray[np.str_]:
        """Why each flight ended: ``"completed"`` or the limit, shape ``(N,)``."""
        return np.asarray(_REASONS, dtype=str)[self.stop_code]

    @property
    def completed(self) -> NDArray[np.bool_]:
        """True for the flights that reached the end, shape ``(N,)``."""
        return self.stop_code == 0

    @property
    def history_length(self) -> NDArray[np.int64]:
        """How many history samples of each saved history are flown (the rest are NaN)."""
        return np.sum(np.isfinite(self.histories[:, :, 0]), axis=1)

    def history(self, name: str) -> NDArray[np.float64]:
        """One output of the saved histories, shape ``(K, n_h)``.

        Parameters
        ----------
        name
            An output of :data:`OUTPUT_NAMES`, e.g. ``"alpha_rad"``.
        """
        if name not in OUTPUT_NAMES:
            raise InputError(f"unknown output {name!r}; the outputs are {', '.join(OUTPUT_NAMES)}")
        return self.histories[:, :, OUTPUT_NAMES.index(name)]

    def summary(self) -> dict[str, NDArray[Any]]:
        """One column per quantity, one row per aircraft: the reductions, stop and final state."""
        columns: dict[str, NDArray[Any]] = dict(self.reductions)
        columns["stop_reason"] = self.stop_reason
        columns["stop_time_s"] = self.stop_time_s
        for j, name in enumerate(STATE_NAMES):
            columns[f"final_{name}"] = self.final_states[:, j]
        return columns

    def __repr__(self) -> str:
        done = int(self.completed.sum())
        return (
            f"BatchResult({self.count} aircraft, {self.grid_s.size - 1} steps to "
            f"{self.grid_s[-1]:g} s: {done} completed, {self.count - done} stopped early; "
            f"{self.history_index.size} histories)"
        )


def _parameters(aircraft: Aircraft | Sequence[Aircraft]) -> NDArray[np.float64]:
    if isinstance(aircraft, Aircraft):
        return kernel_parameters(aircraft)
    rows = [kernel_parameters(a) for a in aircraft]
    if not rows:
        raise InputError("simulate_batch needs at least one aircraft")
    first = rows[0][:, P_TABLES:]
    for k, row in enumerate(rows[1:], start=1):  # a batch flies one set of tables
        if row.shape != rows[0].shape or not np.array_equal(row[:, P_TABLES:], first):
            name = shown(aircraft[k].name)
            raise InputError(
                f"simulate_batch: the aerodynamic tables of aircraft {k} ('{name}') differ from "
                "those of aircraft 0; a batch shares one set of tables (or none)"
            )
    return np.vstack(rows)


def _start_count(start: TrimResult | Sequence[TrimResult] | ArrayLike) -> int:
    """How many starts: one trim, a sequence of trims, or rows of states (a flat 6 is one)."""
    if isinstance(start, TrimResult):
        return 1
    if isinstance(start, Sequence) and start and isinstance(start[0], TrimResult):
        return len(start)
    try:
        return int(np.atleast_2d(np.asarray(start, dtype=float)).shape[0])
    except (TypeError, ValueError):
        raise InputError(
            "start must be a TrimResult, a sequence of them, or states of shape (N, 6)"
        ) from None


def _check_limits_at_start(
    params: NDArray[np.float64],
    states: NDArray[np.float64],
    ground_m: float,
    min_airspeed_mps: float,
) -> None:
    """Refuse a start outside a stop limit (as simulate does), naming the aircraft."""
    z = tuple(states[:, j] for j in range(6))
    margins = limit_margins(z, still_air(z[0], z[1]), ground_m, min_airspeed_mps, False, params.T)
    for j, margin in enumerate(margins[:4]):
        outside = np.flatnonzero(np.asarray(margin) <= 0)
        if outside.size:
            raise InputError(
                f"aircraft {int(outside[0])} starts outside its limits: {STOP_REASONS[j + 1]} "
                f"({outside.size} of {states.shape[0]} aircraft)"
            )


def _starts(
    start: TrimResult | Sequence[TrimResult] | ArrayLike,
    base_inputs: ArrayLike | None,
    count: int,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Start states (N, 6) and base inputs (N, 2)."""
    if isinstance(start, TrimResult):
        states, base = start.state[None, :], start.inputs[None, :]
    elif isinstance(start, Sequence) and start and isinstance(start[0], TrimResult):
        states = np.array([t.state for t in start])  # type: ignore[union-attr]
        base = np.array([t.inputs for t in start])  # type: ignore[union-attr]
    else:
        states = np.atleast_2d(np.asarray(start, dtype=float))
        if base_inputs is None:
            raise InputError("base_inputs (elevator_rad, thrust_N) are required with start states")
        base = np.atleast_2d(np.asarray(base_inputs, dtype=float))
    if base_inputs is not None:
        base = np.atleast_2d(np.asarray(base_inputs, dtype=float))
    if states.shape[-1] != 6 or states.shape[0] not in (1, count):
        raise InputError(f"start states must have shape (6,) or ({count}, 6), got {states.shape}")
    if base.shape[-1] != 2 or base.shape[0] not in (1, count):
        raise InputError(f"base_inputs must have shape (2,) or ({count}, 2), got {base.shape}")
    states = np.ascontiguousarray(np.broadcast_to(states, (count, 6)))
    base = np.ascontiguousarray(np.broadcast_to(base, (count, 2)))
    if not (np.all(np.isfinite(states)) and np.all(np.isfinite(base))):
        raise InputError("start states and base inputs must be finite")
    if np.any(states[:, 0] <= 0):
        raise InputError("every start state needs a positive airspeed")
    return states, base


def _history_rows(histories: int | Sequence[int], count: int) -> NDArray[np.int64]:
    if isinstance(histories, bool) or isinstance(histories, float | np.floating):
        raise InputError(f"histories = {histories!r} must be a count or a sequence of indices")
    if isinstance(histories, int | np.integer):
        if not 0 <= histories <= count:
            raise InputError(f"histories = {histories} must be 0 to the number of aircraft {count}")
        return np.arange(int(histories), dtype=np.int64)
    given = np.asarray(histories).reshape(-1)
    if given.size and not np.issubdtype(given.dtype, np.integer):
        raise InputError("histories must be a count or a sequence of whole aircraft indices")
    rows = given.astype(np.int64)
    if rows.size and (rows.min() < 0 or rows.max() >= count or np.unique(rows).size != rows.size):
        raise InputError(f"histories must be distinct aircraft indices 0 to {count - 1}")
    return rows


def _backend(name: str) -> str:
    if name not in BACKENDS:
        raise InputError(f"backend = {name!r} must be one of {', '.join(BACKENDS)}")
    if name == "numba" and not _numba.available():
        raise InputError("backend 'numba' needs numba: pip install numba")
    if name == "auto":
        return "numba" if _numba.available() else "numpy"
    return name


def simulate_batch(
    aircraft: Aircraft | Sequence[Aircraft],
    start: TrimResult | Sequence[TrimResult] | ArrayLike,
    duration_s: float,
    *,
    base_inputs: ArrayLike | None = None,
    elevator: PiecewiseConstant | Sampled | None = None,
    thrust: PiecewiseConstant | Sampled | None = None,
    turbulence: str | None = None,
    seeds: ArrayLike | None = None,
    turbulence_ramp_s: float = 5.0,
    throttle: PiecewiseConstant | Sampled | None = None,
    engine: bool = False,
    actuator: bool = False,
    burn_fuel: bool = False,
    step_s: float = 0.01,
    histories: int | Sequence[int] = 0,
    history_every: int = 1,
    backend: str = "auto",
    method: str = "rk4",
    min_airspeed_mps: float = 5.0,
    ground_altitude_m: float = 0.0,
) -> BatchResult:
    """Fly N aircraft through one manoeuvre with fixed-step RK4; keep reductions per aircraft.

    Parameters
    ----------
    aircraft
        One aircraft (N set by ``start``), a sequence of N aircraft, or a stacked batch
        (:meth:`gffsim.parameters.ParameterSet.batch`).
    start
        A :class:`~gffsim.trim.TrimResult` for all, a sequence of N of them, or start states of
        shape ``(N, 6)`` (then ``base_inputs`` is required).
    duration_s
        Length of every flight [s], positive.
    base_inputs
        Elevator [rad] and thrust [N] held, shape ``(2,)`` or ``(N, 2)``; default the trims'.
    elevator, thrust
        Increments over the base inputs [rad] and [N], the same for every aircraft: a manoeuvre
        or samples (held or linear); None holds the base.
    turbulence
        Dryden intensity ``"light"``, ``"moderate"`` or ``"severe"``, or None for still air.
    seeds
        Turbulence seed of each aircraft, shape ``(N,)`` (with turbulence): aircraft i meets
        the same gusts in any batch, alone or in any chunk.
    turbulence_ramp_s
        Raised-cosine ramp-in of the turbulence [s].
    throttle
        Throttle increment over each aircraft's trim throttle [-] (with ``engine``); the
        engine clips the sum to 0-1.
    engine, actuator, burn_fuel
        Fly the aircraft's engine spool (the power input is then the throttle), its elevator
        servo, and fuel burn (with ``engine``; a flight stops when the fuel is gone). The
        aircraft must have them (``[engine]`` and ``[actuator]`` of its model file); every
        aircraft of a batch shares one engine and one servo model, with its own limits.
    step_s
        Longest step [s], 1e-4 to 0.05; steps also end on every switch of the inputs. With the
        servo, at most 1/50 of its lag (as :func:`gffsim.simulate.simulate`): its rate and
        position limits are corners that a longer step rounds.
    histories
        How many aircraft (the first K) keep full histories, or their indices.
    history_every
        Keep every k-th grid point in the histories, 1 or more.
    backend
        ``"numba"``, ``"numpy"``, or ``"auto"`` (numba when installed).
    method
        ``"rk4"`` (the compiled kernel), or ``"adaptive"``: each aircraft in turn by
        :func:`gffsim.simulate.simulate` with DOP853 at rtol 1e-12, sampled every ``step_s``
        (a slow reference; still air only).
    min_airspeed_mps
        Airspeed below which a flight stops [m/s].
    ground_altitude_m
        Ground altitude [m]; descending through it stops a flight.

    Returns
    -------
    BatchResult
        Reductions, final states, stop reasons and times, and the histories asked for.

    Raises
    ------
    InputError
        For a duration, step or count outside its range, inputs of the wrong shape, or
        histories that would need more than 2 GiB.
    """
    if not (isinstance(duration_s, int | float) and math.isfinite(duration_s) and duration_s > 0):
        raise InputError(f"duration_s = {duration_s!r} must be a positive number [s]")
    for name, signal in (("elevator", elevator), ("thrust", thrust), ("throttle", throttle)):
        if signal is not None and not isinstance(signal, PiecewiseConstant | Sampled):
            raise InputError(
                f"{name} must be a manoeuvre (gffsim.doublet, step, ...) or gffsim.Sampled, "
                f"not {type(signal).__name__}"
            )
    if seeds is not None and turbulence is None:
        raise InputError("seeds are the turbulence's: give turbulence too, or no seeds")
    low, high = STEP_RANGE_S
    if not (math.isfinite(step_s) and low <= step_s <= high):
        raise InputError(f"step_s = {step_s:g} is outside {low:g} to {high:g} s")
    if int(history_every) != history_every or history_every < 1:
        raise InputError(f"history_every = {history_every} must be a whole number, 1 or more")
    if not (math.isfinite(min_airspeed_mps) and min_airspeed_mps >= 0):
        raise InputError(f"min_airspeed_mps = {min_airspeed_mps:g} must be 0 or more")
    if not math.isfinite(ground_altitude_m):
        raise InputError(f"ground_altitude_m = {ground_altitude_m:g} must be finite")
    chosen = _backend(backend)
    if method not in ("rk4", "adaptive"):
        raise InputError(f"method = {method!r} must be 'rk4' or 'adaptive'")
    if method == "adaptive" and turbulence is not None:
        raise InputError("method 'adaptive' flies still air only (simulate flies turbulence)")
    params = _parameters(aircraft)
    count = params.shape[0]
    if count == 1:
        count = _start_count(start)
    if count > MAX_AIRCRAFT:
        raise InputError(f"{count} aircraft: the limit per call is {MAX_AIRCRAFT}")
    if params.shape[0] not in (1, count):
        raise InputError(f"{params.shape[0]} aircraft but {count} starts")
    if count * params.shape[1] * 8 > MAX_PARAMETER_BYTES:  # the tables ride in every row
        most = MAX_PARAMETER_BYTES // (params.shape[1] * 8)
        raise InputError(
            f"{count} aircraft with {params.shape[1]} parameters each (their tables included) "
            f"need {count * params.shape[1] * 8 / 2**20:.0f} MiB; fly at most {most} per call"
        )
    params = np.ascontiguousarray(np.broadcast_to(params, (count, params.shape[1])))
    states, base = _starts(start, base_inputs, count)
    _check_limits_at_start(params, states, float(ground_altitude_m), float(min_airspeed_mps))

    if burn_fuel and not engine:
        raise InputError("burn_fuel needs engine=True")
    if engine and thrust is not None:
        raise InputError("with engine=True, drive the engine with throttle, not thrust")
    if throttle is not None and not engine:
        raise InputError("throttle needs engine=True (the throttle drives the engine)")
    for flag, first, name in ((engine, P_SPOOL_UP, "engine"), (actuator, P_SERVO_TAU, "actuator")):
        if flag and not np.all(np.isfinite(params[:, first])):
            raise InputError(f"{name}=True: the aircraft has no [{name}] table")
    step_s = min(step_s, _airframe_step_limit(params, states))
    if actuator:  # the servo's limits are kinks: steps of at most 1/50 of its lag (simulate's)
        step_s = min(step_s, SERVO_STEP_LAGS * float(np.min(params[:, P_SERVO_TAU])))
    if engine:  # and a quarter of the spool's time constants, as simulate
        spool = np.minimum(params[:, P_SPOOL_UP], params[:, P_SPOOL_DOWN])
        step_s = min(step_s, AIRFRAME_STEP_TIME_CONSTANTS * float(np.min(spool)))
    elevator_signal = elevator if elevator is not None else zero()
    power = throttle if engine else thrust
    thrust_signal = power if power is not None else zero()
    switches = np.union1d(elevator_signal.breakpoints_s, thrust_signal.breakpoints_s)
    inner = switches[(switches > 0) & (switches < duration_s)]
    if duration_s / step_s + inner.size > MAX_GRID_STEPS:
        raise InputError(
            f"duration_s / step_s = {duration_s / step_s:.3g} steps; the limit is "
            f"{MAX_GRID_STEPS:.3g}"
        )
    rows = _history_rows(histories, count)
    most_points = (math.ceil(duration_s / step_s) + inner.size) // int(history_every) + 1
    if rows.size * most_points * len(OUTPUT_NAMES) * 8.0 > MAX_HISTORY_BYTES:
        raise InputError(
            f"{rows.size} histories of {most_points} samples need more than "
            f"{MAX_HISTORY_BYTES / 2**30:g} GiB: save fewer or raise history_every"
        )
    if method == "adaptive":
        return _adaptive(
            aircraft,
            states,
            base,
            duration_s,
            (elevator_signal, thrust_signal),
            (engine, actuator, burn_fuel),
            step_s,
            rows,
            int(history_every),
            (min_airspeed_mps, ground_altitude_m),
        )
    # the kernel's vehicle state: rigid body, servo position, spool thrust, fuel burned
    states = np.column_stack((states, base, np.zeros(count)))
    if engine:
        idle, most = params[:, P_THRUST_IDLE], params[:, P_THRUST_MAX]
        outside = (base[:, 1] < idle) | (base[:, 1] > most) | ~(idle < most)
        if outside.any():
            row = int(np.flatnonzero(outside)[0])
            raise InputError(
                f"aircraft {row}: thrust {base[row, 1]:.1f} N is outside its engine's range "
                f"{idle[row]:g} to {most[row]:g} N"
            )
        base = np.column_stack((base[:, 0], (base[:, 1] - idle) / (most - idle)))
    grid = step_grid(np.concatenate(([0.0], inner, [float(duration_s)])), step_s)
    steps = grid.size - 1
    commands = np.empty((1, steps, 3, 2))
    commands[0, :, :, 0] = stage_commands(elevator_signal, grid)
    commands[0, :, :, 1] = stage_commands(thrust_signal, grid)

    windy = turbulence is not None
    seed_array = turbulence_seeds(seeds, count) if windy else None
    loop = _numba.for_parameters(params).batch_loop if chosen == "numba" else batch_loop_numpy
    return fly_on_grid(
        loop,
        params,
        states,
        base,
        grid,
        commands,
        (bool(actuator), bool(engine), bool(burn_fuel)),
        (float(min_airspeed_mps), float(ground_altitude_m)),
        rows,
        int(history_every),
        (turbulence, seed_array, turbulence_ramp_s),
    )


def turbulence_seeds(seeds: ArrayLike | None, count: int) -> NDArray[np.int64]:
    """The turbulence seeds of a batch, checked: one whole number of 0 or more per aircraft.

    Parameters
    ----------
    seeds
        The seeds given, or None.
    count
        The number of aircraft.

    Returns
    -------
    numpy.ndarray
        The seeds as int64, shape ``(count,)``.

    Raises
    ------
    InputError
        For no seeds, seeds that are not whole numbers or are negative, or not one per
        aircraft.
    """
    if seeds is None:
        raise InputError("turbulence needs a seed per aircraft (seeds)")
    given = np.asarray(seeds).reshape(-1)
    if given.size and not np.issubdtype(given.dtype, np.integer):
        raise InputError("seeds must be whole numbers, one per aircraft")
    seed_array = given.astype(np.int64)
    if seed_array.size != count:
        raise InputError(f"seeds has {seed_array.size} entries for {count} aircraft")
    if np.any(seed_array < 0):
        raise InputError("seeds must be 0 or more")
    return seed_array


def fly_on_grid(
    loop: Any,
    params: NDArray[np.float64],
    z0: NDArray[np.float64],
    base: NDArray[np.float64],
    grid: NDArray[np.float64],
    commands: NDArray[np.float64],
    vehicle: tuple[bool, bool, bool],
    limits: tuple[float, float],
    rows: NDArray[np.int64],
    every: int,
    turbulence: tuple[str | None, NDArray[np.int64] | None, float],
    pilot: tuple[Any, ...] | None = None,
) -> BatchResult:
    """Fly N aircraft over a grid with the engine's batch loop, in chunks, and summarise them.

    Each chunk's gusts are drawn from its aircraft's seeds (:func:`gffsim.turbulence.
    dryden_gusts`, bounded by its sample limit), so a chunk's size never changes a number.

    Parameters
    ----------
    loop
        :func:`gffsim.integrator.batch_loop` (its compiled copy) or
        :func:`gffsim.integrator.batch_loop_numpy`.
    params, z0, base, grid, commands
        As for :func:`gffsim.integrator.batch_loop`: kernel parameters ``(N, P)``, start
        vehicle states ``(N, 9)``, base elevator [rad] and thrust [N] or throttle ``(N, 2)``,
        step ends [s] and the inputs on the grid.
    vehicle
        ``(servo, engine, burn_fuel)``.
    limits
        Airspeed floor [m/s] and ground altitude [m].
    rows
        The aircraft whose histories are kept.
    every
        Keep every ``every``-th grid point in the histories.
    turbulence
        ``(intensity or None, seeds (N,) or None, ramp [s])``.
    pilot
        None, or the pilots of :func:`gffsim.integrator.batch_loop` with the per-aircraft
        entries (gains, outer, references, work) of all N aircraft.

    Returns
    -------
    BatchResult
    """
    count = z0.shape[0]
    steps = grid.size - 1
    history_points = steps // every + 1
    slot = np.full(count, -1, dtype=np.int64)
    slot[rows] = np.arange(rows.size)
    history_store = np.full((rows.size, history_points, len(OUTPUT_NAMES)), np.nan)
    reductions = np.empty((count, 2 * len(OUTPUT_NAMES)))
    final = np.empty((count, VEHICLE_STATES))
    stop_code = np.empty(count, dtype=np.int64)
    stop_time = np.empty(count)
    intensity, seed_array, ramp_s = turbulence
    windy = intensity is not None
    chunk = _CHUNK
    if windy:  # the gusts of a chunk stay within the turbulence generator's bound
        from gffsim.turbulence import MAX_TURBULENCE_SAMPLES

        chunk = max(1, min(_CHUNK, int(MAX_TURBULENCE_SAMPLES // (2 * grid.size - 1))))
    for first in range(0, count, chunk):
        part = slice(first, min(first + chunk, count))
        if intensity is not None and seed_array is not None:
            wind = _gusts_on_grid(grid, z0[part], intensity, seed_array[part], ramp_s)
        else:
            wind = np.empty((1, 0, 2))
        pilots = None
        if pilot is not None:  # the per-aircraft entries of this chunk
            sample_step, frozen, crossover, gains, outer, references, delay, work = pilot
            pilots = (
                sample_step, frozen, crossover, gains[part], outer[part], references[part],
                delay, work[part],
            )  # fmt: skip
        with np.errstate(all="ignore"):  # a run that diverges is a stop code, not a warning
            loop(
                np.ascontiguousarray(params[part]),
                np.ascontiguousarray(z0[part]),
                np.ascontiguousarray(base[part]),
                grid,
                commands,
                wind,
                windy,
                vehicle,
                limits[1],
                limits[0],
                np.ascontiguousarray(slot[part]),
                every,
                reductions[part],
                final[part],
                stop_code[part],
                stop_time[part],
                history_store,
                pilots,
            )
    names = [f"{name}_max" for name in OUTPUT_NAMES] + [f"{name}_min" for name in OUTPUT_NAMES]
    return BatchResult(
        grid_s=grid,
        reductions={name: reductions[:, j].copy() for j, name in enumerate(names)},
        final_states=final[:, :6].copy(),
        stop_code=stop_code,
        stop_time_s=stop_time,
        history_index=rows,
        history_time_s=grid[::every][:history_points],
        histories=history_store,
    )


def _gusts_on_grid(
    grid: NDArray[np.float64],
    states: NDArray[np.float64],
    intensity: str,
    seeds: NDArray[np.int64],
    ramp_s: float,
) -> NDArray[np.float64]:
    """Dryden gusts of each aircraft at every step end and middle, shape ``(N, 2 n + 1, 2)``."""
    from gffsim.turbulence import dryden_gusts

    times = np.empty(2 * grid.size - 1)
    times[0::2] = grid
    times[1::2] = 0.5 * (grid[:-1] + grid[1:])
    return np.ascontiguousarray(
        dryden_gusts(
            times,
            airspeed_mps=states[:, 0],
            altitude_m=states[:, 4],
            intensity=intensity,
            seeds=seeds,
            ramp_s=ramp_s,
        )
    )


def _adaptive(
    aircraft: Aircraft | Sequence[Aircraft],
    states: NDArray[np.float64],
    base: NDArray[np.float64],
    duration_s: float,
    signals: tuple[PiecewiseConstant | Sampled, PiecewiseConstant | Sampled],
    vehicle: tuple[bool, bool, bool],
    step_s: float,
    rows: NDArray[np.int64],
    every: int,
    limits: tuple[float, float],
) -> BatchResult:
    """The batch by the adaptive method, one :func:`~gffsim.simulate.simulate` per aircraft."""
    from gffsim.dynamics.longitudinal import observations
    from gffsim.simulate import simulate
    from gffsim.vehicle import FlightTestSetup

    engine, actuator, burn_fuel = vehicle
    setup = FlightTestSetup(engine=engine, actuator=actuator, burn_fuel=burn_fuel)
    count = states.shape[0]
    sample_count = int(np.floor(duration_s / step_s * (1 + 1e-12))) + 1
    history_time = np.asarray(np.arange(sample_count) * step_s, dtype=float)[::every]
    histories = np.full((rows.size, history_time.size, len(OUTPUT_NAMES)), np.nan)
    slot = {int(r): k for k, r in enumerate(rows)}
    reductions = np.empty((count, 2 * len(OUTPUT_NAMES)))
    final = np.empty((count, 6))
    stop_code = np.zeros(count, dtype=np.int64)
    stop_time = np.empty(count)
    power = {"throttle_increment" if engine else "thrust": signals[1]}
    for i in range(count):
        one = aircraft_row(aircraft, i)
        run = simulate(
            one,
            states[i],
            duration_s,
            base_inputs=base[i],
            elevator=signals[0],
            setup=setup,
            rate_hz=1.0 / step_s,
            method="adaptive",
            rtol=1e-12,
            atol=1e-14,
            min_airspeed_mps=limits[0],
            ground_altitude_m=limits[1],
            **power,
        )
        mass = run.extra.get("mass_kg")
        y = observations(run.states, run.inputs, one, mass_kg=mass)
        table = np.column_stack([y[name] for name in OUTPUT_NAMES])
        reductions[i, : len(OUTPUT_NAMES)] = table.max(axis=0)
        reductions[i, len(OUTPUT_NAMES) :] = table.min(axis=0)
        final[i] = run.states[-1]
        stop_time[i] = run.stop_time_s
        if not run.completed:
            stop_code[i] = next(
                (j for j, reason in enumerate(_REASONS) if run.stop_reason.startswith(reason)),
                len(STOP_REASONS),
            )
        if i in slot:
            kept = table[::every]
            histories[slot[i], : kept.shape[0]] = kept
    names = [f"{name}_max" for name in OUTPUT_NAMES] + [f"{name}_min" for name in OUTPUT_NAMES]
    return BatchResult(
        grid_s=np.asarray(np.arange(sample_count) * step_s, dtype=float),
        reductions={name: reductions[:, j].copy() for j, name in enumerate(names)},
        final_states=final,
        stop_code=stop_code,
        stop_time_s=stop_time,
        history_index=rows,
        history_time_s=history_time,
        histories=histories,
    )


AIRFRAME_STEP_TIME_CONSTANTS = 0.25
"""Fixed steps of at most this many of the fastest time constant (as simulate's)."""


def _airframe_step_limit(params: NDArray[np.float64], states: NDArray[np.float64]) -> float:
    """A quarter of the fastest airframe time constant over the batch, at the starts [s].

    The rates are those of the linear model's dimensional derivatives (Etkin & Reid, Dynamics
    of Flight, ch. 7): pitch damping M_q, pitch stiffness sqrt(M_alpha), Z_alpha / V and X_V,
    the same as :func:`gffsim.simulate.simulate` caps its step with. A tabulated coefficient
    enters with its steepest slope over the table (:func:`gffsim.dynamics.tables.steepest`),
    the drag table with its largest C_D, so that no part of the table's alpha range is stepped
    too coarsely.
    """
    p = params.T
    speed = states[:, 0]
    cm_alpha, cl_alpha, cd = np.abs(p[P_CM_ALPHA]), np.abs(p[P_CL_ALPHA]), p[P_CD0]
    if params.shape[1] > P_TABLES and params[0, P_TABLES] > 0:  # the batch shares its tables
        steepest = tables_steepest(params[0, P_TABLES:])
        cl_alpha = cl_alpha if steepest[0] is None else np.full_like(cl_alpha, steepest[0])
        cd = cd if steepest[1] is None else np.full_like(cd, steepest[1])
        cm_alpha = cm_alpha if steepest[2] is None else np.full_like(cm_alpha, steepest[2])
    with np.errstate(all="ignore"):
        q_bar_s = 0.5 * _density(states[:, 4]) * speed**2 * p[P_AREA]
        rates = np.stack(
            (
                q_bar_s * p[P_CHORD] ** 2 * np.abs(p[P_CM_Q]) / (2 * speed * p[P_INERTIA]),
                np.sqrt(q_bar_s * p[P_CHORD] * cm_alpha / p[P_INERTIA]),
                q_bar_s * cl_alpha / (p[P_MASS] * speed),
                2 * q_bar_s * cd / (p[P_MASS] * speed),
            )
        )
    fastest = float(np.nanmax(rates))
    return AIRFRAME_STEP_TIME_CONSTANTS / fastest if fastest > 0 else math.inf
