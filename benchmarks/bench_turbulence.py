"""Benchmark: the Dryden generator for a batch (:func:`gffsim.turbulence.dryden_gusts`) and the
single run's wind read at many times at once (:class:`gffsim.turbulence.WindField`).

Run on demand (never in CI timing assertions):

    python benchmarks/bench_turbulence.py [--repeats N]

Cases, best of N: 1024 aircraft (the batched engine's chunk) through a 20 s run at a 10 ms
RK4 step, their gusts at every step end and middle (4001 times): on the uniform grid and with a
switch off the grid (then the grid is irregular), with all aircraft at one trim speed and with
1024 different ones. The figure of merit is aircraft-samples per second, to compare with the
integrator's aircraft-steps per second. Then one WindField (60 s, moderate, ramp and a gust) at
10^5 sorted and unsorted times, as simulate evaluates it at every RK4 stage.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from gffsim.turbulence import DiscreteGust, dryden_gusts, make_wind


def best_time(function, repeats: int) -> float:
    """Best wall time [s] of ``repeats`` calls."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main(argv: list[str] | None = None) -> None:
    """Print the time of each case."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="runs of each case (default 5)")
    repeats = parser.parse_args(argv).repeats
    count, step_s = 1024, 0.01
    ends = np.arange(2001) * step_s
    uniform = np.sort(np.r_[ends, ends[:-1] + step_s / 2])
    irregular = np.sort(np.r_[uniform, 1.2345])
    seeds = np.arange(count)
    dryden_gusts(uniform[:10], 40.0, 100.0, "moderate", seeds[:2])  # scipy loaded first
    print(f"dryden_gusts, {count} aircraft x {uniform.size} times, best of {repeats}")
    for grid_name, grid in (("uniform", uniform), ("irregular", irregular)):
        for speed_name, speed in (
            ("one speed", np.full(count, 40.0)),
            ("1024 speeds", np.linspace(30.0, 50.0, count)),
        ):
            seconds = best_time(
                lambda g=grid, v=speed: dryden_gusts(g, v, 100.0, "moderate", seeds), repeats
            )
            rate = count * grid.size / seconds
            print(f"  {grid_name:9s} {speed_name:11s} {seconds:6.3f} s  {rate:.3g} samples/s")
    noise_s = best_time(
        lambda: [np.random.default_rng(s).standard_normal((uniform.size, 3)) for s in seeds],
        repeats,
    )
    print(f"  of which the noise alone (numpy's Generator): {noise_s:.3f} s")
    wind = make_wind(
        duration_s=60.0,
        airspeed_mps=40.0,
        altitude_m=100.0,
        turbulence="moderate",
        seed=3,
        ramp_s=5.0,
        gusts=(DiscreteGust("w", 2.0, 1.0, 1.0),),
    )
    times = np.random.default_rng(0).uniform(0.0, 60.0, 100_000)
    ordered = np.sort(times)
    for name, at in (("sorted", ordered), ("unsorted", times)):
        seconds = best_time(lambda t=at: wind(t), repeats)
        print(f"WindField at 1e5 {name} times: {1e3 * seconds:.1f} ms")
    seconds = best_time(lambda: [wind(float(t)) for t in ordered[:2000]], repeats) / 2000
    print(f"WindField at one time: {1e6 * seconds:.0f} us a call")


if __name__ == "__main__":
    main()
