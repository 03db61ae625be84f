"""Benchmark: output-error on the aircraft model against scipy least_squares over solve_ivp.

Run on demand (never in CI timing assertions):

    python benchmarks/bench_output_error.py [--parts aircraft,twin-otter] [--duration 60]
        [--rate 100] [--repeats 3]

Part ``aircraft``. The data: 60 s at 100 Hz of the GFF (gff14) with seven coefficients moved
off Table 2 of the paper (COB-2021-1010), flown by ``gffsim.simulate`` through a 0.5 deg
3-2-1-1 at 1 s and a doublet at 30 s, measured with the default white sensor noise (seed 1).
Both methods fit the same seven coefficients (CD0, CL0, CL_alpha, Cm0, Cm_alpha, Cm_q,
Cm_delta_e) from the model file's values, with the same start state (the truth's trim, as
known from a trim) and the same measured inputs:

- gffsim: :func:`gffsim.identification.identify_aircraft` (Gauss-Newton, R by relaxation,
  sensitivities from one batch of the 2p + 1 perturbed models per iteration; goal <= 1 s);
- the straightforward baseline: ``scipy.optimize.least_squares`` (trust-region reflective,
  2-point Jacobian with a relative step of 1e-4, above the integrator's noise; at the default
  1.5e-8 it stops near the start) on the residuals weighted by the known noise, each residual a
  ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-8, atol 1e-10) of gffsim's own equations
  (``longitudinal_derivatives``, elevator held between samples), outputs at the samples.

Printed: the wall time of each (the median of the repeats for gffsim; the baseline once), the
ratio (goal >= 10), and both answers against the truth, so that a fast wrong answer shows.

Part ``twin-otter``: output error on the Twin Otter (maneuver 018) with SIDPAC nldyn's
longitudinal short period as tests/identification/test_state_space.py builds it
(``totter_short_period``): 7 coefficients and an a_z bias, outputs alpha, q and a_z, 401 samples
at 50 Hz, SIDPAC's Adams-Bashforth 3 integration, best of N:

- ``fit_output_error`` from the equation-error start: relaxation for R, Gauss-Newton steps with
  the sensitivities of the 17 perturbed parameter sets in one vectorised run, and the
  colored-residual standard errors;
- for scale, scipy.optimize.least_squares (trust-region, two-point Jacobian, one run per
  perturbed set) on the same residuals weighted by the final R, that is one fixed-R minimisation
  only, without the relaxation and without the standard errors.

It needs the shared validation data (GFFSIM_SHARED, default ../shared).
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import os
import platform
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def main(argv: list[str] | None = None) -> None:
    """Run the parts asked for and print their figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--parts", default="aircraft,twin-otter", help="parts to run")
    parser.add_argument("--duration", type=float, default=60.0, help="data length [s]")
    parser.add_argument("--rate", type=float, default=100.0, help="sample rate [Hz]")
    parser.add_argument("--repeats", type=int, default=3, help="fits to time")
    args = parser.parse_args(argv)
    parts = args.parts.split(",")
    if "aircraft" in parts:
        aircraft(args)
    if "twin-otter" in parts:
        twin_otter(max(1, args.repeats))


def aircraft(args: argparse.Namespace) -> None:
    """The aircraft case: gffsim's fit against least_squares over solve_ivp."""
    import scipy
    from scipy.integrate import solve_ivp
    from scipy.optimize import least_squares

    import gffsim
    from gffsim.dynamics.longitudinal import longitudinal_derivatives
    from gffsim.identification import identify_aircraft
    from gffsim.identification.aircraft_model import AircraftModel
    from gffsim.identification.synthetic import DEFAULT_NOISE, synthetic_flight
    from gffsim.inputs import doublet, three_two_one_one
    from gffsim.parameters import ParameterSet

    print(
        f"python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
        f"{os.cpu_count()} logical cores, load average {os.getloadavg()[0]:.2f}"
    )
    names = [
        "CD0",
        "CL0",
        "CL_alpha_per_rad",
        "Cm0",
        "Cm_alpha_per_rad",
        "Cm_q_per_rad",
        "Cm_delta_e_per_rad",
    ]
    ps = ParameterSet(names)
    base = gffsim.load_aircraft("gff14")
    truth_theta = ps.vector(base) * np.array([1.2, 1.0, 1.05, 0.9, 1.5, 1.3, 1.15])
    truth = ps.aircraft(base, truth_theta)
    t = np.arange(round(args.duration * args.rate) + 1) / args.rate
    amplitude = math.radians(0.5)
    u = three_two_one_one(amplitude, 1.0, 0.3)(t) + doublet(amplitude, 30.0, 0.5)(t)
    data = synthetic_flight(truth, u, args.rate, seed=1)
    print(f"data: {data.n_samples} samples, {t[-1]:g} s at {args.rate:g} Hz, 7 parameters")

    known = gffsim.trim(truth, 40.0, 100.0).state[:4]  # the start, as known from a trim
    identify_aircraft(base, data, names, initial_state=known)  # compile and warm the caches
    times = []
    for _ in range(max(1, args.repeats)):
        start = time.perf_counter()
        fit = identify_aircraft(base, data, names, initial_state=known)
        times.append(time.perf_counter() - start)
    ours = float(np.median(times))
    result = fit.result

    model = AircraftModel(base, data, names, initial_state=known)
    x0 = model._manoeuvres[0].start
    z = model.measured
    sigma = np.array([DEFAULT_NOISE[n] for n in model.output_names])
    elevator, thrust = data["elevator_rad"], data["thrust_N"]

    def rates(time_s: float, x: np.ndarray, aircraft: gffsim.Aircraft) -> np.ndarray:
        k = min(max(int(np.searchsorted(t, time_s, side="right")) - 1, 0), t.size - 1)
        return longitudinal_derivatives(time_s, x, [elevator[k], thrust[k]], aircraft)

    calls = 0

    def residuals(theta: np.ndarray) -> np.ndarray:
        nonlocal calls
        calls += 1
        aircraft = ps.aircraft(base, theta)
        solution = solve_ivp(
            rates, (0.0, t[-1]), x0, t_eval=t, rtol=1e-8, atol=1e-10, args=(aircraft,)
        )
        if not solution.success or solution.y.shape[1] != t.size:
            return np.full(z.size, 1e3)
        return ((z - solution.y[:4].T) / sigma).ravel()

    start = time.perf_counter()
    baseline = least_squares(
        residuals,
        model.theta0,
        bounds=(ps.lower, ps.upper),
        x_scale="jac",
        method="trf",
        diff_step=1e-4,  # above the integrator's noise (the default 1.5e-8 stalls at the prior)
    )
    theirs = time.perf_counter() - start

    print(
        f"gffsim identify_aircraft: {ours:.3f} s (median of {len(times)}: "
        + ", ".join(f"{x:.3f}" for x in times)
        + f"), {result.iterations} iterations, converged {result.converged} (goal <= 1 s)"
    )
    print(
        f"scipy least_squares over solve_ivp: {theirs:.1f} s, {calls} integrations, "
        f"{baseline.nfev} evaluations, status {baseline.status} ({baseline.message})"
    )
    print(f"ratio: {theirs / ours:.0f}x (goal >= 10x)")
    print(f"{'parameter':<20} {'truth':>10} {'gffsim':>10} {'sigma':>9} {'scipy':>10}")
    for j, name in enumerate(names):
        print(
            f"{name:<20} {truth_theta[j]:>10.5f} {result.theta[j]:>10.5f} "
            f"{result.std_error_white[j]:>9.2g} {baseline.x[j]:>10.5f}"
        )


def best_time(function: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """Best wall time [s] of ``repeats`` calls, and the last result."""
    times = []
    result = None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def twin_otter(repeats: int) -> None:
    """The Twin Otter case: print the time of each fit."""
    from scipy.optimize import least_squares

    from gffsim.identification import fit_output_error

    shared = Path(os.environ.get("GFFSIM_SHARED", ROOT.parent / "shared"))
    path = shared / "validation" / "twin-otter" / "totter_lon_020213f1_018.mat"
    if not path.is_file():
        raise SystemExit(f"validation data not found: {path} (set GFFSIM_SHARED)")
    spec = importlib.util.spec_from_file_location(
        "test_state_space", ROOT / "tests" / "identification" / "test_state_space.py"
    )
    assert spec is not None and spec.loader is not None
    tests = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tests)
    model, measured = tests.totter_short_period(path)
    model.x0 = [tests.smoothed_first_sample(measured[:, :2], 2.0, 0.02)]

    seconds, result = best_time(lambda: fit_output_error(model, measured, model.theta0), repeats)
    sigmas = (result.theta[:7] - tests.PUBLISHED) / tests.PUBLISHED_STD
    print(
        f"fit_output_error: {seconds:.3f} s, {result.iterations} iterations, "
        f"{result.noise_updates} updates of R; max |estimate - published| = "
        f"{np.max(np.abs(sigmas)):.2f} published sigma"
    )
    scale = np.sqrt(result.noise_covariance.diagonal())

    def scipy_fit():
        return least_squares(
            lambda theta: ((measured - model.outputs(theta)) / scale).ravel(), model.theta0
        )

    seconds_scipy, reference = best_time(scipy_fit, max(1, repeats // 2))
    print(
        f"scipy least_squares, R fixed at the final one: {seconds_scipy:.3f} s, "
        f"{reference.nfev} function and {reference.njev} Jacobian evaluations; "
        f"max |difference| = {np.max(np.abs(reference.x - result.theta) / result.std_error):.3f} "
        "standard errors"
    )


if __name__ == "__main__":
    main()
