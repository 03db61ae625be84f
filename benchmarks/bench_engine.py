"""Benchmark: the simulation engine against JSBSim 1.3, every figure a ratio measured in one run.

Run on demand (never in CI timing assertions):

    python benchmarks/bench_engine.py [--parts jsbsim,montecarlo,...] [--aircraft 10000]

Parts (all by default; ``--parts`` picks some, the JSBSim baseline runs whenever a ratio needs
it):

- ``jsbsim``: JSBSim flying the 20 s elevator doublet (+1 deg from 1 s, half-period 0.5 s) of
  the gffsim aircraft (benchmarks/jsbsim_model.py) serially at a 1 ms step, in simulated
  aircraft-seconds per wall second, with its default integrators and with Adams-Bashforth 4
  (the one that agrees with gffsim to 1.3e-7 rad). The baseline of every ratio is the faster.
- ``montecarlo``: ``gffsim.batch.simulate_batch`` flying 10^4 dispersed aircraft (mass, C_mq,
  C_D0 and I_yy; ``ParameterSet.batch``, trimmed by ``trim_batch``) through the same doublet at
  10, 25 and 50 ms steps (``--batch-steps``), in aircraft-s/s and as a ratio to JSBSim flown in
  turns with the batch (goal >= 250, target 1000), each with the alpha error of the first
  aircraft and of those at both ends of every dispersion against ``gffsim.simulate`` at
  rtol 1e-12 (goal <= 1e-6 rad; a ratio counts only when it is met); then the same batch in
  moderate turbulence (a seed per aircraft) at the first step, as a ratio to the still-air one.
- ``single``: one 20 s doublet by ``gffsim.simulate`` (goal <= 3 ms), and its ratio to JSBSim's.
- ``turbulence``: a 60 s rehearsal in moderate Dryden turbulence (seed 1) against the same 60 s
  in still air (goal <= 2).
- ``replay``: 60 s of a 100 Hz input file (a CSV read by ``gffsim.inputfile``, zero-order hold)
  against the 20 s doublet (goal <= 2), with its alpha error against DOP853 restarted at every
  sample at rtol 1e-12 over the first 10 s.
- ``startup``: ``python -c "import gffsim"`` and ``gffsim --help`` (console script), median of
  5 fresh interpreters, against ``python -c pass`` (goal <= 0.3 s each).
- ``memory``: peak resident memory (``getrusage`` maxrss of a child process) of 10^5 aircraft
  flown in chunks of 4096 in moderate turbulence through ``trim_batch`` and ``simulate_batch``,
  keeping every chunk's summary (goal < 2 GB); with ``--montecarlo-cli``, also of
  ``gffsim montecarlo`` itself (the same flights, chunks and dispersions, no plots).

Times are medians of repeats (``--repeats`` scales them). The machine (cores, threads), the
versions and the load average (other work on the machine slows every figure; JSBSim's rate is
also given by CPU time, which load disturbs less) are printed first.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import gffsim
from gffsim.aircraft.model import Aircraft
from gffsim.inputs import PiecewiseConstant
from gffsim.trim import TrimResult

sys.path.insert(0, str(Path(__file__).resolve().parent))
import jsbsim_model  # benchmarks/ is not a package: imported from this folder

PARTS = ("jsbsim", "montecarlo", "single", "turbulence", "replay", "startup", "memory")
DURATION_S = 20.0  # the doublet flight
REHEARSAL_S = 60.0  # turbulent and still-air rehearsals, replay
AIRSPEED_MPS, ALTITUDE_M = 40.0, 100.0
JSBSIM_STEP_S = 1e-3
BATCH_STEP_S = 0.01
ALPHA_GOAL_RAD = 1e-6
MEMORY_GOAL_BYTES = 2 * 2**30
# dispersions of the Monte Carlo: ParameterSet name -> (kind, a, b)
DISPERSIONS: dict[str, tuple[str, float, float]] = {
    "mass_kg": ("uniform", 19.0, 21.0),
    "Cm_q_per_rad": ("normal", -1.56, 0.3),
    "CD0": ("uniform", 0.0225, 0.0275),
    "inertia_yy_kgm2": ("uniform", 3.6, 4.4),
}


@dataclass
class Row:
    """One line of the final table."""

    case: str
    value: str
    baseline: str = ""
    ratio: float | None = None
    goal: str = ""
    verdict: str = ""


def median_time(function: Callable[[], Any], repeats: int) -> float:
    """Median wall time of ``repeats`` calls [s]."""
    times = []
    for _ in range(max(repeats, 1)):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def verdict(ok: bool) -> str:
    return "met" if ok else "NOT MET"


def load_average() -> str:
    """The 1, 5 and 15 min load averages (other work on the machine slows every figure)."""
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())


def machine_lines() -> list[str]:
    """Machine and versions."""
    lines = [
        f"machine: {platform.machine()} {platform.processor() or ''} "
        f"{os.cpu_count()} logical cores, {len(os.sched_getaffinity(0))} usable; "
        f"{platform.system()} {platform.release()}",
        f"python {platform.python_version()}, numpy {np.__version__}, gffsim {gffsim.__version__}",
    ]
    try:
        import numba

        lines.append(f"numba {numba.__version__}, {numba.get_num_threads()} threads")
    except ImportError:
        lines.append("numba not installed (the batch runs on numpy)")
    try:
        import jsbsim

        lines.append(f"jsbsim {jsbsim.__version__}")
    except ImportError:
        lines.append("jsbsim not installed")
    return lines


# ---------------------------------------------------------------------------------------------
# JSBSim baseline


class JSBSimBaseline:
    """JSBSim flying the 20 s doublet serially at 1 ms, ready to be timed between other runs.

    Parameters
    ----------
    aircraft, trimmed, manoeuvre
        The aircraft, its gffsim trim and the elevator increment [rad].
    """

    CONFIGURATIONS = ("default", "ab4")

    def __init__(
        self, aircraft: Aircraft, trimmed: TrimResult, manoeuvre: PiecewiseConstant
    ) -> None:
        self._folder = jsbsim_model.jsbsim_folder(aircraft, trim_altitude_m=ALTITUDE_M)
        root = self._folder.__enter__()
        self.flights = {
            name: jsbsim_model.JSBSimAircraft(
                root, step_s=JSBSIM_STEP_S, integrators=name, timing="split"
            )
            for name in self.CONFIGURATIONS
        }
        self.trimmed, self.manoeuvre = trimmed, manoeuvre
        self.times: dict[str, list[float]] = {name: [] for name in self.CONFIGURATIONS}
        self.cpu_times: dict[str, list[float]] = {name: [] for name in self.CONFIGURATIONS}
        for name in self.CONFIGURATIONS:
            self.flight_s(name)  # warm up
            self.times[name].clear()
            self.cpu_times[name].clear()

    def close(self) -> None:
        self._folder.__exit__(None, None, None)

    def flight_s(self, name: str) -> float:
        """Fly once with the named integrators; the wall time [s] (also kept in ``times``)."""
        start, cpu = time.perf_counter(), time.process_time()
        self.flights[name].fly(self.trimmed, DURATION_S, self.manoeuvre, record=False)
        elapsed = time.perf_counter() - start
        self.times[name].append(elapsed)
        self.cpu_times[name].append(time.process_time() - cpu)
        return elapsed

    def rate(self, name: str) -> float:
        """Aircraft-s/s of the named configuration: the median of every flight so far."""
        return DURATION_S / statistics.median(self.times[name])

    def cpu_rate(self, name: str) -> float:
        """Aircraft-s/s by the process's CPU time (less sensitive to other work on the machine)."""
        return DURATION_S / statistics.median(self.cpu_times[name])

    def fastest(self) -> str:
        return max(self.CONFIGURATIONS, key=self.rate)


# ---------------------------------------------------------------------------------------------
# Monte Carlo (the batch API)


def dispersed_theta(count: int, seed: int) -> np.ndarray:
    """theta (count, p) drawn from :data:`DISPERSIONS` [SI, rad]."""
    rng = np.random.default_rng(seed)
    columns = []
    for kind, a, b in DISPERSIONS.values():
        columns.append(rng.uniform(a, b, count) if kind == "uniform" else rng.normal(a, b, count))
    return np.column_stack(columns)


def batch_starts(batch: Aircraft) -> tuple[np.ndarray, np.ndarray]:
    """Start states (N, 6) and base inputs (N, 2) of every aircraft of a batch, trimmed."""
    from gffsim.trim import trim_batch

    trims = trim_batch(batch, AIRSPEED_MPS, ALTITUDE_M)
    if not np.all(trims.ok):
        bad = int(np.flatnonzero(~trims.ok)[0])
        raise RuntimeError(f"aircraft {bad} of the batch does not trim: {trims.message[bad]}")
    return trims.states, trims.inputs


def montecarlo(
    base: Aircraft,
    manoeuvre: PiecewiseConstant,
    count: int,
    repeats: int,
    steps_s: list[float],
    between: Callable[[], float] | None = None,
) -> dict[str, Any]:
    """Throughput and accuracy of simulate_batch on ``count`` dispersed aircraft.

    For each step of ``steps_s``: the median wall time of the still-air batch and the alpha
    error of a few aircraft against ``simulate`` at rtol 1e-12; at the first step, also the
    batch in moderate turbulence. ``between`` (a JSBSim flight) runs before every timed
    still-air batch, so that both see the same load of the machine; its times come back too.
    """
    from gffsim.batch import OUTPUT_NAMES, simulate_batch
    from gffsim.parameters import ParameterSet

    parameters = ParameterSet(list(DISPERSIONS))
    theta = dispersed_theta(count, seed=2026)
    start = time.perf_counter()
    batch = parameters.batch(base, theta)
    stack_s = time.perf_counter() - start
    start = time.perf_counter()
    states, inputs = batch_starts(batch)
    trim_s = time.perf_counter() - start
    # the first aircraft and those at both ends of every dispersion
    checked = sorted({0, *theta.argmin(axis=0).tolist(), *theta.argmax(axis=0).tolist()})
    alpha_column = OUTPUT_NAMES.index("alpha_rad")
    references = {}

    def run(step_s: float, **options: Any) -> Any:
        return simulate_batch(
            batch,
            states,
            DURATION_S,
            base_inputs=inputs,
            elevator=manoeuvre,
            step_s=step_s,
            histories=checked,
            **options,
        )

    def alpha_errors(result: Any, step_s: float) -> list[float]:
        errors = []
        for row, i in enumerate(result.history_index.tolist()):
            if (i, step_s) not in references:
                references[i, step_s] = gffsim.simulate(
                    parameters.aircraft(base, theta[i]),
                    states[i],
                    DURATION_S,
                    base_inputs=inputs[i],
                    elevator=manoeuvre,
                    rtol=1e-12,
                    atol=1e-14,
                    rate_hz=1.0 / step_s,
                )
            reference = references[i, step_s]
            if not np.allclose(result.history_time_s, reference.time_s, rtol=0.0, atol=1e-9):
                raise RuntimeError("the batch history is not on the reference's samples")
            alpha = result.histories[row, :, alpha_column]
            errors.append(float(np.abs(alpha - reference.alpha_rad).max()))
        return errors

    found: dict[str, Any] = {
        "count": count,
        "stack_s": stack_s,
        "trim_s": trim_s,
        "checked": checked,
        "steps": {},
    }
    start = time.perf_counter()
    run(steps_s[0])  # the first call compiles the kernel, or loads it from numba's cache
    found["first_s"] = time.perf_counter() - start
    for step_s in steps_s:
        still_times, between_times = [], []
        for _ in range(max(repeats, 1)):
            if between is not None:
                between_times.append(between())
            start = time.perf_counter()
            result = run(step_s)
            still_times.append(time.perf_counter() - start)
        found["steps"][step_s] = {
            "still_s": statistics.median(still_times),
            "between_s": between_times,
            "alpha_errors": alpha_errors(result, step_s),
            "completed": int(np.count_nonzero(result.stop_code == 0)),
        }
    seeds = np.arange(count, dtype=np.int64) + 1
    start = time.perf_counter()
    run(steps_s[0], turbulence="moderate", seeds=seeds)
    found["turbulent_first_s"] = time.perf_counter() - start
    found["turbulent_s"] = median_time(
        lambda: run(steps_s[0], turbulence="moderate", seeds=seeds), repeats
    )
    return found


# ---------------------------------------------------------------------------------------------
# single flights


def single_flights(
    aircraft: Aircraft,
    trimmed: TrimResult,
    manoeuvre: PiecewiseConstant,
    repeats: int,
    parts: set[str],
) -> dict[str, float]:
    """Times [s] of the doublet, the rehearsals and the replay, and the replay's alpha error."""
    from gffsim.inputfile import read_input_file
    from gffsim.vehicle import FlightTestSetup

    found: dict[str, float] = {}

    def doublet() -> None:
        gffsim.simulate(aircraft, trimmed, DURATION_S, elevator=manoeuvre)

    doublet()
    found["doublet_s"] = median_time(doublet, 10 * repeats)
    if "turbulence" in parts:
        turbulent = FlightTestSetup(turbulence="moderate", seed=1)

        def rough() -> None:
            gffsim.simulate(aircraft, trimmed, REHEARSAL_S, setup=turbulent)

        def calm() -> None:
            gffsim.simulate(aircraft, trimmed, REHEARSAL_S)

        rough()
        calm()
        found["turbulent_s"] = median_time(rough, repeats)
        found["still_s"] = median_time(calm, 3 * repeats)
    if "replay" in parts:
        t = np.arange(0.0, REHEARSAL_S, 0.01)
        rng = np.random.default_rng(9)
        logged = np.radians(1.0) * np.sin(np.pi * t) + np.radians(0.2) * rng.standard_normal(t.size)
        with tempfile.TemporaryDirectory(prefix="gffsim-bench-") as folder:
            path = Path(folder) / "elevator_100hz.csv"
            lines = [
                "time_s,elevator_rad",
                *(f"{a:.2f},{b!r}" for a, b in zip(t.tolist(), logged.tolist(), strict=True)),
            ]
            path.write_text("\n".join(lines) + "\n", encoding="utf-8")
            start = time.perf_counter()
            signal = read_input_file(path).elevator
            found["read_s"] = time.perf_counter() - start

        def replay() -> gffsim.SimulationResult:
            return gffsim.simulate(aircraft, trimmed, REHEARSAL_S, elevator=signal)

        replay()
        found["replay_s"] = median_time(replay, 2 * repeats)
        found["doublet_again_s"] = median_time(doublet, 10 * repeats)  # around the replay
        first = t < 10.0
        hold = PiecewiseConstant(tuple(t[first]), tuple(logged[first]))
        tight = gffsim.simulate(aircraft, trimmed, 10.0, elevator=hold, rtol=1e-12, atol=1e-14)
        found["replay_alpha_error_rad"] = float(
            np.abs(replay().alpha_rad[: tight.time_s.size] - tight.alpha_rad).max()
        )
    return found


# ---------------------------------------------------------------------------------------------
# start-up


def startup(repeats: int) -> dict[str, float]:
    """Median wall time [s] of fresh interpreters, run in turns."""
    script = shutil.which("gffsim", path=str(Path(sys.executable).parent)) or shutil.which("gffsim")
    commands = {
        "python -c pass": [sys.executable, "-c", "pass"],
        "import gffsim": [sys.executable, "-c", "import gffsim"],
        "gffsim --help": [script, "--help"]
        if script
        else [sys.executable, "-m", "gffsim", "--help"],
    }
    times: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(repeats):
        for name, command in commands.items():
            start = time.perf_counter()
            subprocess.run(command, check=True, capture_output=True)
            times[name].append(time.perf_counter() - start)
    return {name: statistics.median(values) for name, values in times.items()}


# ---------------------------------------------------------------------------------------------
# peak memory


def memory_child(count: int, chunk: int) -> None:
    """In a fresh process: fly ``count`` dispersed aircraft in chunks; print JSON of the peak."""
    from gffsim.batch import simulate_batch
    from gffsim.parameters import ParameterSet

    base = gffsim.load_aircraft()
    parameters = ParameterSet(list(DISPERSIONS))
    manoeuvre = jsbsim_model.default_doublet()
    theta = dispersed_theta(count, seed=7)
    kept: list[dict[str, np.ndarray]] = []
    start = time.perf_counter()
    completed = 0
    for first in range(0, count, chunk):
        rows = theta[first : first + chunk]
        batch = parameters.batch(base, rows)
        states, inputs = batch_starts(batch)
        result = simulate_batch(
            batch,
            states,
            DURATION_S,
            base_inputs=inputs,
            elevator=manoeuvre,
            step_s=BATCH_STEP_S,
            turbulence="moderate",
            seeds=np.arange(first, first + rows.shape[0], dtype=np.int64),
        )
        kept.append(result.summary())
        completed += int(np.count_nonzero(result.stop_code == 0))
    wall = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # kB on Linux
    print(json.dumps({"peak_bytes": peak, "wall_s": wall, "completed": completed, "count": count}))


def memory(count: int, chunk: int) -> dict[str, Any]:
    """Run :func:`memory_child` in a fresh interpreter and read its JSON line."""
    command = [sys.executable, __file__, "--memory-child", str(count), str(chunk)]
    done = subprocess.run(command, check=True, capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def memory_cli(count: int, chunk: int) -> dict[str, Any]:
    """Peak memory of ``gffsim montecarlo`` with ``count`` runs (its child's maxrss)."""
    script = shutil.which("gffsim", path=str(Path(sys.executable).parent)) or "gffsim"
    with tempfile.TemporaryDirectory(prefix="gffsim-bench-mc-") as folder:
        out = Path(folder) / "mc"
        command = [
            script,
            "montecarlo",
            "--airspeed",
            str(AIRSPEED_MPS),
            "--altitude",
            str(ALTITUDE_M),
            "--duration",
            str(DURATION_S),
            "--maneuver",
            "doublet",
            "--turbulence",
            "moderate",
            "--runs",
            str(count),
            "--chunk-size",
            str(chunk),
            "--no-plots",
            *(
                word
                for name, (kind, a, b) in DISPERSIONS.items()
                for word in ("--disperse", f"{name}={kind}:{a!r}:{b!r}")
            ),
            "--out",
            str(out),
        ]
        wrapper = (
            "import json, resource, subprocess, sys, time; t = time.perf_counter(); "
            f"p = subprocess.run({command!r}, capture_output=True, text=True); "
            "print(json.dumps({'rc': p.returncode, 'err': p.stderr[-400:], "
            "'wall_s': time.perf_counter() - t, "
            "'peak_bytes': resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024}))"
        )
        done = subprocess.run([sys.executable, "-c", wrapper], capture_output=True, text=True)
        found = json.loads(done.stdout.strip().splitlines()[-1])
        found["rows"] = 0
        if found["rc"] == 0:
            import pyarrow.parquet

            found["rows"] = pyarrow.parquet.read_metadata(out / "summary.parquet").num_rows
        return found


# ---------------------------------------------------------------------------------------------


def print_table(rows: list[Row]) -> None:
    widths = [
        max(len(r.case) for r in rows),
        max(len(r.value) for r in rows),
        max(len(r.baseline) for r in rows),
    ]
    print()
    print(
        f"{'case':{widths[0]}s}  {'measured':>{widths[1]}s}  {'baseline':{widths[2]}s}  "
        f"{'ratio':>8s}  goal"
    )
    for r in rows:
        ratio = f"{r.ratio:8.2f}" if r.ratio is not None else " " * 8
        goal = f"{r.goal} ({r.verdict})" if r.goal else ""
        print(
            f"{r.case:{widths[0]}s}  {r.value:>{widths[1]}s}  {r.baseline:{widths[2]}s}  "
            f"{ratio}  {goal}"
        )


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--parts", default=",".join(PARTS), help=f"comma list of {', '.join(PARTS)}"
    )
    parser.add_argument("--aircraft", type=int, default=10_000, help="Monte Carlo batch (10^4)")
    parser.add_argument("--memory-aircraft", type=int, default=100_000, help="memory run (10^5)")
    parser.add_argument(
        "--batch-steps", default="0.01,0.025,0.05", help="Monte Carlo steps [s], comma list"
    )
    parser.add_argument("--chunk", type=int, default=4096, help="aircraft per chunk, memory run")
    parser.add_argument("--repeats", type=int, default=3, help="repeats of each timing (scaled)")
    parser.add_argument("--montecarlo-cli", action="store_true", help="also time gffsim montecarlo")
    parser.add_argument("--memory-child", nargs=2, type=int, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.memory_child:
        memory_child(*args.memory_child)
        return
    parts = {p.strip() for p in args.parts.split(",") if p.strip()}
    unknown = parts - set(PARTS)
    if unknown:
        parser.error(
            f"--parts: unknown {', '.join(sorted(unknown))}; choose from {', '.join(PARTS)}"
        )
    for line in machine_lines():
        print(line)
    print(f"load average (1, 5, 15 min) at the start: {load_average()}")
    aircraft = gffsim.load_aircraft()
    trimmed = gffsim.trim(aircraft, AIRSPEED_MPS, ALTITUDE_M)
    manoeuvre = jsbsim_model.default_doublet()
    rows: list[Row] = []
    repeats = args.repeats

    baseline = None
    jsbsim_rate = None
    if parts & {"jsbsim", "montecarlo", "single"}:
        baseline = JSBSimBaseline(aircraft, trimmed, manoeuvre)
        for _ in range(2 * repeats + 1):  # in turns
            for name in baseline.CONFIGURATIONS:
                baseline.flight_s(name)
        fastest = baseline.fastest()
        jsbsim_rate = baseline.rate(fastest)
        print(f"JSBSim baseline: {jsbsim_rate:,.0f} aircraft-s/s ({fastest} integrators)")

    if "montecarlo" in parts:
        assert baseline is not None
        steps_s = [float(x) for x in args.batch_steps.split(",")]
        mc = montecarlo(
            aircraft,
            manoeuvre,
            args.aircraft,
            repeats,
            steps_s,
            between=lambda: baseline.flight_s(fastest),
        )
        print(
            f"Monte Carlo: {mc['count']:,} aircraft; stacking {mc['stack_s']:.2f} s, trim_batch "
            f"{mc['trim_s']:.2f} s, first call {mc['first_s']:.2f} s; alpha checked on aircraft "
            f"{mc['checked']}"
        )
        for step_s, at in mc["steps"].items():
            rate = mc["count"] * DURATION_S / at["still_s"]
            # JSBSim timed in turns with the batch (the machine's load changes between runs)
            jsbsim_between = DURATION_S / statistics.median(at["between_s"])
            ratio = rate / jsbsim_between
            worst = max(at["alpha_errors"])
            accurate = worst <= ALPHA_GOAL_RAD
            print(
                f"  step {step_s * 1e3:g} ms: {at['still_s']:.2f} s, {at['completed']:,} "
                "completed; alpha error vs simulate at rtol 1e-12: "
                + ", ".join(f"{e:.1e}" for e in at["alpha_errors"])
                + " rad"
            )
            rows.append(
                Row(
                    f"Monte Carlo {mc['count']:,} aircraft, 20 s doublet, {step_s * 1e3:g} ms",
                    f"{rate:,.0f} ac-s/s",
                    f"JSBSim in turns {jsbsim_between:,.0f} ac-s/s",
                    ratio,
                    ">= 250 (target 1000)",
                    verdict(ratio >= 250 and accurate)
                    + (", target met" if ratio >= 1000 and accurate else ""),
                )
            )
            rows.append(
                Row(
                    "  its alpha error (worst checked)",
                    f"{worst:.1e} rad",
                    goal="<= 1e-6 rad",
                    verdict=verdict(accurate),
                )
            )
        first = mc["steps"][steps_s[0]]
        rows.append(
            Row(
                f"  in moderate turbulence, {steps_s[0] * 1e3:g} ms",
                f"{mc['count'] * DURATION_S / mc['turbulent_s']:,.0f} ac-s/s",
                "still-air batch",
                mc["turbulent_s"] / first["still_s"],
            )
        )
        print(
            f"  in moderate turbulence: {mc['turbulent_s']:.2f} s "
            f"(first {mc['turbulent_first_s']:.2f} s)"
        )

    if parts & {"single", "turbulence", "replay"}:
        found = single_flights(aircraft, trimmed, manoeuvre, repeats, parts)
        # the doublet is timed before and (with the replay) after the other flights: the lower
        # median is the one less disturbed by other work on the machine
        doublet_s = min(found["doublet_s"], found.get("doublet_again_s", math.inf))
        if jsbsim_rate is not None:
            jsbsim_flight_s = DURATION_S / jsbsim_rate
            rows.append(
                Row(
                    "single 20 s doublet, simulate",
                    f"{doublet_s * 1e3:.2f} ms",
                    f"JSBSim {jsbsim_flight_s * 1e3:.0f} ms",
                    jsbsim_flight_s / doublet_s,
                    "<= 3 ms",
                    verdict(doublet_s <= 3e-3),
                )
            )
        else:
            rows.append(
                Row(
                    "single 20 s doublet, simulate",
                    f"{doublet_s * 1e3:.2f} ms",
                    goal="<= 3 ms",
                    verdict=verdict(doublet_s <= 3e-3),
                )
            )
        if "turbulence" in parts:
            ratio = found["turbulent_s"] / found["still_s"]
            rows.append(
                Row(
                    "60 s rehearsal, moderate turbulence",
                    f"{found['turbulent_s'] * 1e3:.1f} ms",
                    f"still air {found['still_s'] * 1e3:.1f} ms",
                    ratio,
                    "<= 2",
                    verdict(ratio <= 2),
                )
            )
        if "replay" in parts:
            doublet_best = doublet_s
            ratio = found["replay_s"] / doublet_best
            rows.append(
                Row(
                    "replay 60 s of a 100 Hz file (zoh)",
                    f"{found['replay_s'] * 1e3:.1f} ms",
                    f"20 s doublet {doublet_best * 1e3:.2f} ms",
                    ratio,
                    "<= 2",
                    verdict(ratio <= 2),
                )
            )
            error = found["replay_alpha_error_rad"]
            rows.append(
                Row(
                    "  its alpha error (first 10 s)",
                    f"{error:.1e} rad",
                    goal="<= 1e-6 rad",
                    verdict=verdict(error <= ALPHA_GOAL_RAD),
                )
            )
            print(f"reading the 6000-sample input file: {found['read_s'] * 1e3:.1f} ms")

    if "startup" in parts:
        times = startup(5)
        reference = times["python -c pass"]
        for name in ("import gffsim", "gffsim --help"):
            rows.append(
                Row(
                    name,
                    f"{times[name] * 1e3:.0f} ms",
                    f"python -c pass {reference * 1e3:.0f} ms",
                    times[name] / reference,
                    "<= 0.3 s",
                    verdict(times[name] <= 0.3),
                )
            )

    if "memory" in parts:
        found_memory = memory(args.memory_aircraft, args.chunk)
        peak = found_memory["peak_bytes"]
        rows.append(
            Row(
                f"peak memory, {found_memory['count']:,} aircraft in chunks of {args.chunk}",
                f"{peak / 2**20:,.0f} MiB",
                f"({found_memory['wall_s']:.0f} s, turbulent)",
                goal="< 2 GB",
                verdict=verdict(peak < MEMORY_GOAL_BYTES),
            )
        )
        if args.montecarlo_cli:
            cli = memory_cli(args.memory_aircraft, args.chunk)
            if cli["rc"] == 0 and cli["rows"] != args.memory_aircraft:
                print(f"gffsim montecarlo wrote {cli['rows']} rows, not {args.memory_aircraft}")
            if cli["rc"] == 0:
                rows.append(
                    Row(
                        f"peak memory, gffsim montecarlo {args.memory_aircraft:,} runs",
                        f"{cli['peak_bytes'] / 2**20:,.0f} MiB",
                        f"({cli['wall_s']:.0f} s)",
                        goal="< 2 GB",
                        verdict=verdict(cli["peak_bytes"] < MEMORY_GOAL_BYTES),
                    )
                )
            else:
                print(f"gffsim montecarlo failed (exit {cli['rc']}): {cli['err'].strip()}")

    if baseline is not None:
        rows[:0] = [
            Row(
                f"JSBSim 20 s doublet, 1 ms, serial ({name} integrators)",
                f"{baseline.rate(name):,.0f} ac-s/s",
                f"{len(baseline.times[name])} flights; by CPU time {baseline.cpu_rate(name):,.0f}",
            )
            for name in baseline.CONFIGURATIONS
        ]
        baseline.close()
    print(f"load average (1, 5, 15 min) at the end: {load_average()}")
    print_table(rows)


if __name__ == "__main__":
    main()
