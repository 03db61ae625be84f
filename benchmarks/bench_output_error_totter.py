"""Benchmark: output error on the Twin Otter (maneuver 018) with a short-period state-space model.

Run on demand (never in CI timing assertions):

    python benchmarks/bench_output_error_totter.py [--repeats N]

The model is SIDPAC nldyn's longitudinal short period as the tests build it
(tests/identification/test_state_space.py, ``totter_short_period``): 7 coefficients and an a_z
bias, outputs α, q and a_z, 401 samples at 50 Hz, SIDPAC's Adams-Bashforth 3 integration. Cases,
best of N:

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
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from gffsim.identification import fit_output_error

ROOT = Path(__file__).resolve().parent.parent


def best_time(function: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """Best wall time [s] of ``repeats`` calls, and the last result."""
    times = []
    result = None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def main(argv: list[str] | None = None) -> None:
    """Print the time of each case."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="runs of each case (default 5)")
    repeats = parser.parse_args(argv).repeats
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
