"""``gffsim montecarlo``: many dispersed runs on the batched engine, in-process or on Dask.

No physics here: :mod:`gffsim.montecarlo` draws, trims and flies each chunk of runs. This module
checks the options, hands the chunks to the workers (or flies them itself), writes each chunk as
it finishes, and at the end assembles ``summary.parquet`` (and ``histories.parquet``) and the
plots. Registered on the ``gffsim`` group lazily (``cli._LAZY_COMMANDS``).

The output folder::

    DIR/run.json                 the settings; --resume refuses other settings
    DIR/chunks/chunk-000012.parquet    runs 12 x chunk size onwards, written as each finishes
    DIR/chunks/history-000012.parquet  the saved histories among them (with --histories)
    DIR/summary.parquet          one row per run, sorted by run
    DIR/histories.parquet        long format: run, time_s, the outputs (with --histories)
    DIR/plots/*.png              histograms, exceedance probabilities, fan chart

Dask (``distributed``) and pyarrow come with ``pip install 'gffsim[scale]'``.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from gffsim.cli import (
    _FILE_PREFIX,
    _MANOEUVRES,
    INTERPOLATION_OPTION,
    MAX_DURATION_S,
    MAX_ELEVATOR_AMPLITUDE_DEG,
    PILOT_OPTIONS,
    _check_start,
    _flight_condition,
    _flight_test_setup,
    _input_options,
    _read_maneuver_file,
    _with_options,
    load_aircraft,
    pilot_from_options,
    vehicle_options,
)
from gffsim.cli_common import FiniteFloat, OutputPlan
from gffsim.errors import InputError, NoSolutionError, shown
from gffsim.fileio import atomic_path, atomic_text_writer, check_name_length, read_text_input
from gffsim.montecarlo import (
    DEFAULT_CHUNK_SIZE,
    MAX_CHUNK_SIZE,
    MAX_HISTORY_SAMPLES,
    MAX_RUNS,
    ChunkResult,
    Covariance,
    Dispersions,
    MonteCarloPlan,
    chunk_bounds,
    covariance_from_data,
    history_sample_count,
    parse_dispersion,
)

if TYPE_CHECKING:
    import pyarrow as pa

__all__ = ["montecarlo"]

RUN_FILE = "run.json"
SUMMARY_FILE = "summary.parquet"
HISTORY_FILE = "histories.parquet"
CHUNKS = "chunks"
PLOTS = "plots"
FORMAT = "gffsim montecarlo 1"  # the layout of run.json and the chunk files
MAX_WORKERS = 256
MAX_COVARIANCE_BYTES = 1024**2  # a covariance file of 64 parameters is about 100 kB
STEP_S = 0.01  # the batched engine's fixed RK4 step [s]: alpha within 1e-6 rad on a doublet
CONNECT_TIMEOUT = "10s"  # to reach an existing scheduler
SCALE_HINT = "pip install 'gffsim[scale]'"


def _require(module: str, what: str) -> Any:
    """Import an optional library of the ``scale`` extra, or one line naming the extra."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise InputError(f"{what} needs {module}, which is not installed: {SCALE_HINT}") from None


def _chunk_name(index: int, kind: str = "chunk") -> str:
    return f"{kind}-{index:06d}.parquet"


# ------------------------------------------------------------------------------- the folder


def _prepare_folder(out_dir: str, *, resume: bool, settings: dict[str, Any]) -> Path:
    """Check (and make) the output folder before any run is flown."""
    where = f"--out {shown(out_dir)}"
    if not out_dir or "\0" in out_dir:
        raise InputError(f"{where}: give a folder name")
    folder = Path(out_dir)
    run_file = folder / RUN_FILE
    if resume:
        if not folder.is_dir():
            raise InputError(
                f"{where}: --resume needs the folder of an earlier run; it does not exist"
            )
        if not run_file.is_file():
            raise InputError(f"{where}: --resume: no {RUN_FILE} there, so no run to complete")
        stored = _read_settings(run_file)
        differ = sorted(
            key for key in set(stored) | set(settings) if stored.get(key) != settings.get(key)
        )
        if differ:
            details = "; ".join(
                f"{key}: stored {_short(stored.get(key))}, now {_short(settings.get(key))}"
                for key in differ[:4]
            )
            raise InputError(
                f"{where}: --resume: the settings differ from those stored in {RUN_FILE} "
                f"({details}); give the same options, or a new folder without --resume"
            )
    else:
        if folder.exists() and not folder.is_dir():
            raise InputError(f"{where}: is a file, not a folder")
        if folder.is_dir() and any(folder.iterdir()):
            hint = (
                "; --resume completes it" if run_file.is_file() else "; give a new or empty folder"
            )
            raise InputError(f"{where}: the folder is not empty{hint}")
        parent = folder.resolve().parent
        if parent.exists() and not parent.is_dir():
            raise InputError(f"{where}: {shown(parent)} is not a folder")
        if not parent.is_dir():
            raise InputError(f"{where}: the folder {shown(parent)} does not exist")
        check_name_length(folder, label="--out")
        try:
            folder.mkdir(exist_ok=True)
        except OSError as error:
            raise InputError(f"{where}: cannot be made ({error.strerror})") from None
        with atomic_text_writer(run_file) as stream:
            stream.write(json.dumps(settings, indent=2, sort_keys=True) + "\n")
    for sub in (CHUNKS, PLOTS):
        try:
            (folder / sub).mkdir(exist_ok=True)
        except OSError as error:
            raise InputError(f"{where}: cannot make {sub}/ ({error.strerror})") from None
    return folder


def _short(value: Any) -> str:
    return shown(json.dumps(value, sort_keys=True), limit=60)


def _read_settings(path: Path) -> dict[str, Any]:
    text = read_text_input(path, what="run file", max_bytes=MAX_COVARIANCE_BYTES * 4)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise InputError(
            f"run file {shown(path)}: not JSON ({error.msg}, line {error.lineno})"
        ) from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise InputError(f"run file {shown(path)}: not a {FORMAT!r} run file")
    return data


def _file_digest(path: str) -> str:
    from gffsim.fileio import check_regular_input

    target = check_regular_input(path)
    return hashlib.sha256(target.read_bytes()).hexdigest()


# --------------------------------------------------------------------------- chunk tables


def _table(result: ChunkResult) -> pa.Table:
    """One chunk's rows as an arrow table: missing values are nulls, never NaN."""
    import numpy as np
    import pyarrow as pa

    arrays, names = [], []
    for name, column in result.columns.items():
        mask = ~result.valid[name] if name in result.valid else None
        if column.dtype.kind in "US" or column.dtype == object:
            arrays.append(pa.array(column.tolist(), type=pa.string()))
        elif column.dtype.kind == "i":
            arrays.append(pa.array(column, type=pa.int64()))
        else:
            values = np.asarray(column, dtype=float)
            if mask is None and not np.all(np.isfinite(values)):  # pragma: no cover - a guard
                raise InputError(f"internal: column {name} holds a value that is not finite")
            arrays.append(pa.array(values, type=pa.float64(), mask=mask))
        names.append(name)
    return pa.Table.from_arrays(arrays, names=names)


def _history_table(result: ChunkResult) -> pa.Table:
    """The saved histories of a chunk, long format: run, time_s, then the outputs."""
    import numpy as np
    import pyarrow as pa

    runs, times, blocks = [], [], []
    for k, run in enumerate(result.history_runs):
        n = int(result.history_length[k])
        runs.append(np.full(n, run, dtype=np.int64))
        times.append(result.history_time_s[:n])
        blocks.append(result.histories[k, :n])
    outputs = result.history_outputs
    columns: dict[str, Any] = {
        "run": np.concatenate(runs) if runs else np.zeros(0, np.int64),
        "time_s": np.concatenate(times) if times else np.zeros(0),
    }
    stacked = np.concatenate(blocks) if blocks else np.zeros((0, len(outputs)))
    if not np.all(np.isfinite(stacked)):  # pragma: no cover - a guard: never write NaN
        raise InputError("internal: a saved history holds a value that is not finite")
    for j, name in enumerate(outputs):
        columns[name] = stacked[:, j]
    return pa.table(columns)


def _write_parquet(table: pa.Table, destination: Path) -> None:
    """Write atomically, with fixed options, so the same rows give the same bytes."""
    import pyarrow.parquet as pq

    with atomic_path(destination) as temporary:
        pq.write_table(table.combine_chunks(), temporary, compression="zstd", row_group_size=65536)


def _chunk_done(folder: Path, index: int, first: int, stop: int, with_history: bool) -> bool:
    """Whether chunk ``index`` was written completely by an earlier (interrupted) run."""
    import pyarrow.parquet as pq

    path = folder / CHUNKS / _chunk_name(index)
    if not path.is_file() or (
        with_history and not (folder / CHUNKS / _chunk_name(index, "history")).is_file()
    ):
        return False
    try:
        runs = pq.read_table(path, columns=["run"]).column("run").to_pylist()
    except Exception:  # an unreadable file is flown again
        return False
    return runs == list(range(first, stop))


# ------------------------------------------------------------------------------ the runner


@contextmanager
def _progress(total: int) -> Iterator[Callable[[int], None]]:
    """A progress bar with runs per second and ETA on a terminal (stderr); quiet otherwise."""
    if not sys.stderr.isatty():
        yield lambda n: None
        return
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    started = time.monotonic()
    done = [0]
    with Progress(
        TextColumn("runs"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[rate]} runs/s"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=False,
    ) as progress:
        task = progress.add_task("runs", total=total, rate="-")

        def advance(n: int) -> None:
            done[0] += n
            rate = done[0] / max(time.monotonic() - started, 1e-9)
            progress.update(task, advance=n, rate=f"{rate:,.0f}")

        yield advance


def _probe_scheduler(scheduler: str) -> None:
    """Refuse, in one line, a --scheduler that cannot be reached."""
    distributed = _require("distributed", "--workers and --scheduler")
    try:
        client = distributed.Client(scheduler, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as error:
        raise InputError(f"--scheduler {shown(scheduler)}: cannot connect ({error})") from None
    client.close()


def _fly_chunks(
    plan: MonteCarloPlan,
    todo: list[tuple[int, int, int]],
    store: Callable[[int, ChunkResult], None],
    *,
    workers: int | None,
    scheduler: str | None,
    advance: Callable[[int], None],
) -> None:
    """Fly the chunks ``(index, first, stop)`` in-process or on Dask; store each as it ends."""
    from gffsim.montecarlo import fly_chunk

    if workers is None and scheduler is None:
        for index, first, stop in todo:
            store(index, fly_chunk(plan, first, stop))
            advance(stop - first)
        return
    distributed = _require("distributed", "--workers and --scheduler")
    import logging

    if scheduler is not None:
        try:
            client = distributed.Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as error:
            raise InputError(f"--scheduler {shown(scheduler)}: cannot connect ({error})") from None
        cluster = None
    else:
        try:
            cluster = distributed.LocalCluster(
                n_workers=workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=logging.CRITICAL,  # a failed chunk is raised here, once
            )
        except (OSError, RuntimeError, TimeoutError) as error:
            raise NoSolutionError(
                f"--workers {workers}: the local Dask cluster did not start ({error}); from a "
                "script, start it under `if __name__ == '__main__':`"
            ) from None
        client = distributed.Client(cluster)
    try:
        shared = client.scatter(plan, broadcast=True)
        capacity = 2 * max(len(client.scheduler_info().get("workers", {})), 1) + 2
        pending = iter(todo)
        running = distributed.as_completed()
        where: dict[str, tuple[int, int, int]] = {}

        def submit_next() -> bool:
            item = next(pending, None)
            if item is None:
                return False
            index, first, stop = item
            future = client.submit(
                fly_chunk, shared, first, stop, key=f"gffsim-montecarlo-chunk-{index}-{os.getpid()}"
            )
            where[future.key] = item
            running.add(future)
            return True

        for _ in range(capacity):
            if not submit_next():
                break
        for future in running:
            index, first, stop = where.pop(future.key)
            result = future.result()
            future.release()
            store(index, result)
            advance(stop - first)
            submit_next()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


# ----------------------------------------------------------------------------- the command


def _elevator_amplitude() -> Callable[[Any], Any]:
    return click.option(
        "--amplitude-deg",
        default=1.0,
        show_default=True,
        metavar="DEG",
        type=FiniteFloat(-MAX_ELEVATOR_AMPLITUDE_DEG, MAX_ELEVATOR_AMPLITUDE_DEG),
        help="Elevator input amplitude [deg], an increment over each run's trim elevator; "
        "positive is trailing-edge down. A run whose trim plus input passes an elevator limit "
        "is not flown (status 'elevator limit').",
    )


@click.command("montecarlo")
@_flight_condition
@click.option(
    "--duration",
    "duration_s",
    required=True,
    metavar="S",
    type=FiniteFloat(0, MAX_DURATION_S, min_open=True),
    help=f"Length of each run [s], up to {MAX_DURATION_S:g}.",
)
@_with_options(_input_options("", "Elevator", _elevator_amplitude(), 0.5))
@_with_options(
    _input_options(
        "throttle-",
        "Throttle",
        click.option(
            "--throttle-amplitude",
            "throttle_amplitude",
            default=0.1,
            show_default=True,
            metavar="FRACTION",
            type=FiniteFloat(-1, 1),
            help="Throttle input amplitude, an increment over each run's trim throttle as a "
            "fraction of the full range (0 idle, 1 maximum). A run whose trim plus input "
            "leaves 0 to 1 is not flown (status 'throttle limit').",
        ),
        2.0,
    )
)
@INTERPOLATION_OPTION
@_with_options(
    vehicle_options("Dryden turbulence (MIL-F-8785C, low altitude), each run with its own seed.")
)
@_with_options(PILOT_OPTIONS)
@click.option(
    "--runs",
    "runs",
    required=True,
    metavar="N",
    type=click.IntRange(1, MAX_RUNS),
    help=f"Number of runs, 1 to {MAX_RUNS:,}.",
)
@click.option(
    "--disperse",
    "dispersions",
    multiple=True,
    metavar="NAME=DIST",
    help="Disperse a parameter or start condition: NAME=normal:MEAN:STD or "
    "NAME=uniform:LOW:HIGH, in SI units and radians, e.g. Cm_q_per_rad=normal:-1.56:0.3 or "
    "mass_kg=uniform:19:21. NAME is a model parameter (CD0, Cm_alpha_per_rad, mass_kg, "
    "inertia_yy_kgm2, ...; `gffsim aircraft show` lists them) or airspeed_mps, altitude_m, "
    "gamma_rad (the trim each run starts from). Repeatable.",
)
@click.option(
    "--from-covariance",
    "covariance_path",
    default=None,
    metavar="FILE.json",
    help='A multivariate normal: {"parameters": [NAME, ...], "mean": [...], "covariance": '
    "[[...]]} in SI units and radians (e.g. from an identification).",
)
@click.option(
    "--seed",
    "seed",
    default=0,
    show_default=True,
    type=click.IntRange(0, 2**63 - 1),
    metavar="N",
    help="Master seed: run i's draws and turbulence seed come from it and i alone.",
)
@click.option(
    "--out",
    "out_dir",
    required=True,
    metavar="DIR",
    help="Output folder (made if missing; its parent must exist): summary.parquet, plots/, "
    "chunks/, run.json.",
)
@click.option(
    "--histories",
    "histories",
    default=0,
    show_default=True,
    metavar="K",
    type=click.IntRange(0, MAX_RUNS),
    help="Save the full time histories of runs 0 to K-1 (histories.parquet, and a fan chart).",
)
@click.option(
    "--history-every",
    "history_every",
    default=1,
    show_default=True,
    metavar="N",
    type=click.IntRange(1, 100_000),
    help=f"Keep every N-th integration step ({STEP_S:g} s each) in the histories.",
)
@click.option(
    "--workers",
    "workers",
    default=None,
    metavar="N",
    type=click.IntRange(1, MAX_WORKERS),
    help="Fly the chunks on a Dask LocalCluster of N processes (1 thread each).",
)
@click.option(
    "--scheduler",
    "scheduler",
    default=None,
    metavar="tcp://HOST:PORT",
    help="Fly the chunks on an existing Dask cluster (its workers need gffsim installed).",
)
@click.option(
    "--chunk-size",
    "chunk_size",
    default=DEFAULT_CHUNK_SIZE,
    show_default=True,
    metavar="N",
    type=click.IntRange(1, MAX_CHUNK_SIZE),
    help="Runs per chunk: one call of the batched engine, one file in chunks/.",
)
@click.option(
    "--plots/--no-plots",
    "plots",
    default=True,
    show_default=True,
    help="Draw the figures in DIR/plots (histograms, exceedance, fan chart).",
)
@click.option(
    "--resume",
    is_flag=True,
    help="Complete an interrupted run in --out: fly only its missing chunks (the options must "
    "be the same).",
)
def montecarlo(
    aircraft: str,
    airspeed_mps: float,
    altitude_m: float,
    gamma_deg: float,
    duration_s: float,
    maneuver: str,
    amplitude_deg: float,
    start_s: float,
    width_s: float,
    throttle_maneuver: str,
    throttle_amplitude: float,
    throttle_start_s: float,
    throttle_width_s: float,
    interpolation: str | None,
    engine: bool,
    burn_fuel: bool,
    actuator: bool,
    turbulence: str | None,
    turbulence_ramp_s: float | None,
    pilot: str | None,
    pilot_bandwidth_radps: float | None,
    pilot_delay_s: float | None,
    runs: int,
    dispersions: tuple[str, ...],
    covariance_path: str | None,
    seed: int,
    out_dir: str,
    histories: int,
    history_every: int,
    workers: int | None,
    scheduler: str | None,
    chunk_size: int,
    plots: bool,
    resume: bool,
) -> None:
    """Monte Carlo of dispersed runs: parquet and plots.

    Many runs from trim, with dispersed parameters and start conditions. Each run draws its
    dispersed values from its own random stream (from --seed and the run's number alone, so the
    results do not depend on the chunking or the workers), trims, and flies the manoeuvre with
    the batched engine (the aircraft of the paper, COB-2021-1010, with its engine, servo and
    fuel burn if --engine, --actuator, --burn-fuel; fixed 0.01 s Runge-Kutta steps).
    summary.parquet has one row per run: run, seed, the dispersed values, status, stop_reason,
    stop_time_s, the trim, and the peak and minimum of each output (alpha_max_rad, nz_max_g,
    altitude_min_m, ...). A run not flown (no trim, an elevator or throttle limit, a draw
    outside the plausible range) says why in status and stop_reason and has no reductions
    (null).

    With --pilot hold (or crossover) each run is flown with the pilot in the loop, designed at
    the run's own trim (docs/pilot.md), all in one parallel loop, through the same gusts of
    their seeds as without the pilot.

    Chunks are written as they finish; after an interruption, --resume flies the rest.
    """
    started = time.monotonic()
    _require("pyarrow", "gffsim montecarlo")
    if workers is not None and scheduler is not None:
        raise InputError("--workers and --scheduler: give one (a local cluster or an existing one)")
    if scheduler is not None and "://" not in scheduler:
        raise InputError(f"--scheduler {shown(scheduler)}: give an address such as tcp://HOST:8786")
    if workers is not None or scheduler is not None:
        _require("distributed", "--workers and --scheduler")
    if histories > runs:
        raise InputError(f"--histories {histories}: more than --runs {runs}")
    if turbulence_ramp_s is not None and turbulence is None:
        raise InputError("--turbulence-ramp needs --turbulence")
    pilot_spec = pilot_from_options(pilot, pilot_bandwidth_radps, pilot_delay_s)
    input_file = maneuver[len(_FILE_PREFIX) :] if maneuver.startswith(_FILE_PREFIX) else None
    if input_file is None:
        _check_start("--start", start_s, maneuver, "--maneuver", duration_s)
        if interpolation is not None:
            raise InputError("--interpolation applies to --maneuver file:CSV only")
    _check_start(
        "--throttle-start", throttle_start_s, throttle_maneuver, "--throttle-maneuver", duration_s
    )
    if throttle_maneuver != "none" and not engine:
        raise InputError("--throttle-maneuver needs --engine (the throttle drives the engine)")

    singles = tuple(parse_dispersion(text) for text in dispersions)
    covariance = _read_covariance(covariance_path) if covariance_path is not None else None
    spread = Dispersions(singles, covariance)
    model = load_aircraft(aircraft)
    setup = _flight_test_setup(  # checks the aircraft has what is switched on
        model,
        engine=engine,
        burn_fuel=burn_fuel,
        actuator=actuator,
        turbulence=turbulence,
        turbulence_ramp_s=turbulence_ramp_s,
        gusts=(),
        sensors=False,
        seed=None,
    )
    elevator: Any
    throttle: Any = None
    if input_file is not None:
        signals = _read_maneuver_file(
            input_file, interpolation or "zoh", duration_s, engine=engine, other=throttle_maneuver
        )
        elevator, throttle = signals.elevator, signals.throttle
    else:
        factory = _MANOEUVRES[maneuver]
        elevator = factory(math.radians(amplitude_deg), start_s, width_s) if factory else None
    throttle_factory = _MANOEUVRES[throttle_maneuver]
    if throttle_factory is not None:
        throttle = throttle_factory(throttle_amplitude, throttle_start_s, throttle_width_s)
    step_s = STEP_S
    if actuator and model.actuator is not None:  # the engine's own rule (batch, simulate)
        from gffsim.integrator import SERVO_STEP_LAGS

        step_s = min(STEP_S, SERVO_STEP_LAGS * model.actuator.time_constant_s)

    plan = MonteCarloPlan(
        aircraft=model,
        dispersions=spread,
        airspeed_mps=airspeed_mps,
        altitude_m=altitude_m,
        gamma_rad=math.radians(gamma_deg),
        duration_s=duration_s,
        elevator=elevator,
        throttle=throttle,
        engine=engine,
        actuator=actuator,
        burn_fuel=burn_fuel,
        turbulence=turbulence,
        turbulence_ramp_s=setup.turbulence_ramp_s,
        master_seed=seed,
        runs=runs,
        histories=histories,
        history_every=history_every,
        step_s=step_s,
        pilot=pilot_spec,
    )
    samples = history_sample_count(duration_s, step_s, history_every)
    if histories * samples > MAX_HISTORY_SAMPLES:
        raise InputError(
            f"--histories {histories} x {samples:,} samples per run is above "
            f"{MAX_HISTORY_SAMPLES:,} samples; save fewer histories or raise --history-every"
        )
    settings = _settings(
        plan,
        aircraft=aircraft,
        maneuver=maneuver,
        amplitude_deg=amplitude_deg,
        start_s=start_s,
        width_s=width_s,
        throttle_maneuver=throttle_maneuver,
        throttle_amplitude=throttle_amplitude,
        throttle_start_s=throttle_start_s,
        throttle_width_s=throttle_width_s,
        interpolation=interpolation,
        input_file=input_file,
        chunk_size=chunk_size,
    )
    inputs = [p for p in (aircraft, covariance_path, input_file) if p is not None]
    if scheduler is not None:  # reach the cluster before anything is written
        _probe_scheduler(scheduler)
    folder = _prepare_folder(out_dir, resume=resume, settings=settings)
    plan_out = OutputPlan(inputs=inputs)
    summary_out = plan_out.file("--out", folder / SUMMARY_FILE)
    history_out = plan_out.file("--out", folder / HISTORY_FILE) if histories else None
    figures: dict[str, Path] = {}
    names = ("histograms", "exceedance", *(("fan",) if histories else ())) if plots else ()
    for name in names:
        target = plan_out.figure("--out", folder / PLOTS / f"{name}.png")
        if target is not None:
            figures[name] = target

    chunks = chunk_bounds(runs, chunk_size)
    with_history = [first < histories for first, _ in chunks]
    todo = [
        (index, first, stop)
        for index, (first, stop) in enumerate(chunks)
        if not (resume and _chunk_done(folder, index, first, stop, with_history[index]))
    ]

    def store(index: int, result: ChunkResult) -> None:
        if with_history[index]:  # the histories first: the chunk file marks the chunk done
            _write_parquet(_history_table(result), folder / CHUNKS / _chunk_name(index, "history"))
        _write_parquet(_table(result), folder / CHUNKS / _chunk_name(index))

    flown_now = sum(stop - first for _, first, stop in todo)
    try:
        with _progress(flown_now) as advance:
            _fly_chunks(plan, todo, store, workers=workers, scheduler=scheduler, advance=advance)
    except KeyboardInterrupt:
        kept = len(chunks) - len(todo) + _count_written(folder, todo)
        raise click.exceptions.Abort(
            f"interrupted: {kept} of {len(chunks)} chunks are in {shown(folder / CHUNKS)}; "
            f"the same command with --resume flies the rest"
        ) from None

    import pyarrow as pa
    import pyarrow.parquet as pq

    summary = pa.concat_tables(
        [pq.read_table(folder / CHUNKS / _chunk_name(i)) for i in range(len(chunks))]
    )
    history_table = None
    if histories:
        history_table = pa.concat_tables(
            [
                pq.read_table(folder / CHUNKS / _chunk_name(i, "history"))
                for i in range(len(chunks))
                if with_history[i]
            ]
        )
    from gffsim.plotting_montecarlo import plot_exceedance, plot_fan, plot_histograms

    with plan_out.writing() as staged:
        if summary_out is not None:
            _write_parquet(summary, staged(summary_out))
        if history_out is not None and history_table is not None:
            _write_parquet(history_table, staged(history_out))
        columns = _numpy_columns(summary)
        spread_names = [shown(text.split("=", 1)[0]) for text in dispersions]
        if covariance_path is not None:
            spread_names.append("a covariance")
        dispersed = f", dispersed: {', '.join(spread_names)}" if spread_names else ""
        flown_by = "" if pilot_spec is None else f"\nflown by the {pilot_spec.describe()}"
        title = (
            f"{shown(model.name)}, {runs:,} runs from {airspeed_mps:g} m/s, {altitude_m:g} m "
            f"(nominal){dispersed}{flown_by}"
        )
        if "histograms" in figures:
            plot_histograms(columns, path=staged(figures["histograms"]), title=title)
        if "exceedance" in figures:
            plot_exceedance(
                columns,
                alpha_limits_rad=(model.alpha_min_rad, model.alpha_max_rad),
                ground_altitude_m=0.0,
                path=staged(figures["exceedance"]),
                title=title,
            )
        if history_table is not None and "fan" in figures:
            plot_fan(_numpy_columns(history_table), path=staged(figures["fan"]), title=title)
    elapsed = time.monotonic() - started
    _report(columns, flown_now, elapsed, resume=resume)
    for path in plan_out.written:
        click.echo(f"wrote {path}")


def _read_covariance(path: str) -> Covariance:
    where = f"--from-covariance {shown(path)}"
    text = read_text_input(path, what="--from-covariance file", max_bytes=MAX_COVARIANCE_BYTES)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise InputError(f"{where}: not JSON ({error.msg} at line {error.lineno})") from None
    return covariance_from_data(data, where=where)


def _settings(plan: MonteCarloPlan, **given: Any) -> dict[str, Any]:
    """What decides the results, for run.json: the same settings give the same summary."""
    from gffsim import __version__

    aircraft_name = given["aircraft"]
    input_file = given["input_file"]
    covariance = plan.dispersions.covariance
    return {
        "format": FORMAT,
        "gffsim_version": __version__,
        "aircraft": aircraft_name,
        # the numbers flown (a model file edited in between, or another version's built-in)
        "aircraft_sha256": hashlib.sha256(repr(plan.aircraft).encode()).hexdigest(),
        "airspeed_mps": plan.airspeed_mps,
        "altitude_m": plan.altitude_m,
        "gamma_rad": plan.gamma_rad,
        "duration_s": plan.duration_s,
        "maneuver": given["maneuver"],
        "amplitude_deg": given["amplitude_deg"],
        "start_s": given["start_s"],
        "width_s": given["width_s"],
        "interpolation": given["interpolation"],
        "maneuver_file_sha256": None if input_file is None else _file_digest(input_file),
        "throttle_maneuver": given["throttle_maneuver"],
        "throttle_amplitude": given["throttle_amplitude"],
        "throttle_start_s": given["throttle_start_s"],
        "throttle_width_s": given["throttle_width_s"],
        "engine": plan.engine,
        "actuator": plan.actuator,
        "burn_fuel": plan.burn_fuel,
        "turbulence": plan.turbulence,
        "turbulence_ramp_s": plan.turbulence_ramp_s,
        "dispersions": [d.text for d in plan.dispersions.singles],
        "covariance": None if covariance is None else covariance.as_data(),
        "seed": plan.master_seed,
        "runs": plan.runs,
        "chunk_size": given["chunk_size"],
        "histories": plan.histories,
        "history_every": plan.history_every,
        "step_s": plan.step_s,
        **(
            {}
            if plan.pilot is None
            else {
                "pilot": plan.pilot.kind,
                "pilot_bandwidth_radps": plan.pilot.bandwidth,
                "pilot_delay_s": plan.pilot.delay_s if plan.pilot.kind == "crossover" else None,
            }
        ),
    }


def _count_written(folder: Path, todo: Sequence[tuple[int, int, int]]) -> int:
    return sum((folder / CHUNKS / _chunk_name(index)).is_file() for index, _, _ in todo)


def _numpy_columns(table: pa.Table) -> dict[str, Any]:
    """Columns as numpy arrays, a null float as NaN (for the plots only, never written)."""
    import numpy as np

    out: dict[str, Any] = {}
    for name in table.column_names:
        column = table.column(name)
        if column.type == "string":
            out[name] = np.array(column.to_pylist(), dtype=object)
        else:
            out[name] = column.to_numpy(zero_copy_only=False).astype(float)
    return out


def _report(columns: dict[str, Any], flown_now: int, elapsed_s: float, *, resume: bool) -> None:
    """One line of counts: how many runs ended each way."""
    from collections import Counter

    # a run that was flown counts by how it ended; one that was not, by its status alone (the
    # reason of a draw outside a range names the value drawn: one count per run otherwise)
    reasons = [str(r) for r in columns["stop_reason"]]
    statuses = [str(v) for v in columns.get("status", ["flown"] * len(reasons))]
    kinds = [
        r if st in ("flown", "no trim") else st  # the trim's reasons are a short list
        for r, st in zip(reasons, statuses, strict=True)
    ]
    counts = Counter(kinds)
    parts = ", ".join(f"{kind} {count:,}" for kind, count in sorted(counts.items()))
    flown = statuses.count("flown")
    rate = flown_now / elapsed_s if elapsed_s > 0 else 0.0
    resumed = " (resumed)" if resume else ""
    click.echo(
        f"{len(reasons):,} runs{resumed}: {parts}; {flown:,} flown; this call took "
        f"{elapsed_s:.1f} s for {flown_now:,} runs ({rate:,.0f} runs/s)"
    )
