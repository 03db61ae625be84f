"""Benchmark: ten minutes of moderate turbulence held by the pilot, and the design alone.

Run on demand (never in CI timing assertions):

    python benchmarks/bench_pilot.py

It prints the best and median wall time of the design (linearize, ZOH sampling, pole
placement), of a 600 s held flight of gff14 with engine and servo in moderate turbulence
(compiled, 1 ms steps, 50 Hz pilot), of the same flight with fixed controls, and of a
20-run piloted Monte Carlo chunk (each run designed and flown in turn).
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable

import gffsim
from gffsim.inputs import three_two_one_one
from gffsim.montecarlo import Dispersions, MonteCarloPlan, fly_chunk, parse_dispersion
from gffsim.pilot import Pilot, design_pilot
from gffsim.simulate import simulate
from gffsim.vehicle import FlightTestSetup


def best_and_median(function: Callable[[], object], repeats: int) -> tuple[float, float]:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times)


def main() -> None:
    aircraft = gffsim.load_aircraft("gff14")
    trim = gffsim.trim(aircraft, 40.0, 100.0)
    setup = FlightTestSetup(engine=True, actuator=True, turbulence="moderate", seed=1)
    manoeuvre = three_two_one_one(math.radians(1.0), 1.0, 0.5)

    def held() -> object:
        return simulate(aircraft, trim, 600.0, elevator=manoeuvre, setup=setup, rate_hz=10.0,
                        pilot=Pilot())  # fmt: skip

    def fixed() -> object:
        return simulate(aircraft, trim, 600.0, elevator=manoeuvre, setup=setup, rate_hz=10.0)

    def design() -> object:
        return design_pilot(aircraft, trim, Pilot(), engine=True, servo=True)

    plan = MonteCarloPlan(
        aircraft=aircraft,
        dispersions=Dispersions((parse_dispersion("Cm_q_per_rad=normal:-1.56:0.3"),), None),
        airspeed_mps=40.0,
        altitude_m=100.0,
        gamma_rad=0.0,
        duration_s=20.0,
        elevator=manoeuvre,
        turbulence="moderate",
        runs=20,
        pilot=Pilot(),
    )
    held()  # compile (or load the cache) first
    for label, function, repeats in (
        ("design (linearize, expm, place_poles)", design, 20),
        ("600 s held, engine + servo, moderate", held, 3),
        ("600 s fixed controls, same flight", fixed, 3),
        ("montecarlo --pilot hold, 20 runs of 20 s", lambda: fly_chunk(plan, 0, 20), 2),
    ):
        best, median = best_and_median(function, repeats)
        print(f"{label:45s} best {best * 1e3:9.1f} ms   median {median * 1e3:9.1f} ms")


if __name__ == "__main__":
    main()
