"""Benchmark: a 20 s elevator doublet of the default GFF, simulated in-process.

Run on demand (never in CI timing assertions):

    python benchmarks/bench_simulate.py

It prints the best and median wall time of the default simulation, the alpha error against a
converged reference (rtol 1e-13), and, measured in the same run so that machine noise cancels,
the ratio to one evaluation of the equations of motion and to a trim.

It then replays 60 s of a 100 Hz logged elevator (a 0.5 Hz sine of 1 deg plus 0.2 deg of white
noise per sample, held between samples; the samples made once, as the doublet is) and prints its
time as a ratio to the 20 s doublet (goal <= 2), both timed in interleaved rounds (the machine
is shared: a load that comes and goes falls on both), in wall and in CPU time, by the medians
and by the best times; its alpha error against the same hold integrated by DOP853 restarted at
every sample at rtol 1e-12 (goal <= 1e-6 rad, over the first 10 s); and the time that
restarting at every sample takes at the default tolerances.
"""

from __future__ import annotations

import math
import resource
import statistics
import time

import numpy as np

import gffsim
from gffsim.inputs import PiecewiseConstant, Sampled
from gffsim.simulate import simulate


def timed(function, repeats: int, clock=time.perf_counter) -> list[float]:
    times = []
    for _ in range(repeats):
        start = clock()
        function()
        times.append(clock() - start)
    return times


def best_and_median(function, repeats: int) -> tuple[float, float]:
    times = timed(function, repeats)
    return min(times), statistics.median(times)


ROUNDS = 40  # interleaved rounds of the replay and the doublet
PER_ROUND = 5


def interleaved(run, replay, rounds: int) -> dict[str, float]:
    """Replays and doublets in interleaved rounds, so that the load of the shared machine falls
    on both; in wall time and in CPU time (which leaves out the time other processes take the
    core); with the minor page faults per run (fresh memory the kernel hands out)."""
    found: dict[str, float] = {}
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for clock, what in ((time.perf_counter, "wall"), (time.process_time, "cpu")):
        doublets, replays = [], []
        for _ in range(rounds):
            doublets += timed(run, PER_ROUND, clock)
            replays += timed(replay, PER_ROUND, clock)
        found[f"{what}_replay_best"], found[f"{what}_replay_median"] = (
            min(replays),
            statistics.median(replays),
        )
        found[f"{what}_doublet_best"], found[f"{what}_doublet_median"] = (
            min(doublets),
            statistics.median(doublets),
        )
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - faults
    found["faults_per_run"] = faults / (4 * rounds * PER_ROUND)
    return found


def print_interleaved(found: dict[str, float]) -> None:
    wall = {key[5:]: value * 1e3 for key, value in found.items() if key.startswith("wall_")}
    for case in ("replay", "doublet"):
        best, median = wall[f"{case}_best"], wall[f"{case}_median"]
        print(f"  {case:7s} best {best:8.2f} ms   median {median:8.2f} ms")
    for what, name in (("wall", "wall"), ("cpu", "CPU")):
        by_median = found[f"{what}_replay_median"] / found[f"{what}_doublet_median"]
        by_best = found[f"{what}_replay_best"] / found[f"{what}_doublet_best"]
        print(
            f"  ratio to the 20 s doublet in {name} time: {by_median:.2f} by the medians, "
            f"{by_best:.2f} by the best times (goal <= 2)"
        )
    print(f"  minor page faults per run: {found['faults_per_run']:.0f}")


def main() -> None:
    aircraft = gffsim.load_aircraft()
    trimmed = gffsim.trim(aircraft, 40.0, 100.0)
    manoeuvre = gffsim.doublet(math.radians(1.0), start_s=1.0, width_s=0.5)

    def run() -> gffsim.SimulationResult:
        return simulate(aircraft, trimmed, 20.0, elevator=manoeuvre)

    # replay of a 100 Hz input file
    t = np.arange(0.0, 60.0, 0.01)
    rng = np.random.default_rng(9)
    logged = np.radians(1.0) * np.sin(np.pi * t) + np.radians(0.2) * rng.standard_normal(t.size)
    samples = Sampled(t, logged)  # made once, as the doublet is (and as a file read once is)

    def replay() -> gffsim.SimulationResult:
        return simulate(aircraft, trimmed, 60.0, elevator=samples)

    run()  # warm up imports and caches
    replay()
    first_rounds = interleaved(run, replay, ROUNDS)  # before anything else runs here

    best, median = best_and_median(run, 30)
    reference = simulate(aircraft, trimmed, 20.0, elevator=manoeuvre, rtol=1e-13, atol=1e-14)
    alpha_error = float(np.abs(run().alpha_rad - reference.alpha_rad).max())

    x, u = trimmed.state, trimmed.inputs
    rhs_best, _ = best_and_median(
        lambda: gffsim.longitudinal_derivatives(0.0, x, u, aircraft), 2000
    )
    trim_best, _ = best_and_median(lambda: gffsim.trim(aircraft, 40.0, 100.0), 50)

    print("20 s doublet simulation, 100 Hz output, default tolerances")
    print(f"  best   {best * 1e3:8.2f} ms   (goal <= 20 ms)")
    print(f"  median {median * 1e3:8.2f} ms")
    print(f"  alpha error vs rtol=1e-13 reference: {alpha_error:.2e} rad (goal <= 1e-6)")
    print(
        f"  one equations-of-motion call: {rhs_best * 1e6:6.2f} us "
        f"(simulation = {best / rhs_best:.0f} calls' worth)"
    )
    print(f"  one trim: {trim_best * 1e3:6.2f} ms (simulation / trim = {best / trim_best:.1f})")

    first = t < 10.0
    hold = PiecewiseConstant(tuple(t[first]), tuple(logged[first]))
    tight = simulate(aircraft, trimmed, 10.0, elevator=hold, rtol=1e-12, atol=1e-14)
    replay_error = float(np.abs(replay().alpha_rad[:1001] - tight.alpha_rad).max())
    restart_start = time.perf_counter()
    simulate(
        aircraft,
        trimmed,
        60.0,
        elevator=PiecewiseConstant(tuple(t), tuple(logged)),
        method="adaptive",
    )
    restart = time.perf_counter() - restart_start
    # the same after the adaptive runs: glibc may now give the freed heap back to the system
    # after each run, and the replay's large arrays are then fresh pages every time
    after_rounds = interleaved(run, replay, ROUNDS // 4)

    print(
        "replay of 60 s of a 100 Hz elevator (6000 samples, zero-order hold), "
        f"{ROUNDS} rounds of {PER_ROUND} replays and {PER_ROUND} 20 s doublets, first thing"
    )
    print_interleaved(first_rounds)
    print(f"  alpha error vs the same hold at rtol 1e-12: {replay_error:.2e} rad (goal <= 1e-6)")
    print(
        f"  restarting DOP853 at every sample instead: {restart * 1e3:8.0f} ms "
        f"({restart / first_rounds['wall_replay_best']:.1f} x the fixed-step replay)"
    )
    print(f"the same, {ROUNDS // 4} rounds after the adaptive runs of this process")
    print_interleaved(after_rounds)


if __name__ == "__main__":
    main()
