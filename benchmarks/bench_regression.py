"""Benchmark: equation-error regression of 10^6 samples with colored-residual errors.

Run on demand (``python benchmarks/bench_regression.py``); it prints figures and asserts
nothing. :func:`gffsim.identification.regression.least_squares` on 10^6 samples and 4
regressors plus a bias, with the r_colores covariance summed by FFT, is timed against plain
``numpy.linalg.lstsq`` (estimates only, no standard errors) on the same data in the same run.
The covariance is also checked against the Toeplitz sum on the first 3000 samples. The goal
of the project: the whole regression in at most 0.5 s.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from gffsim.identification.regression import colored_covariance, least_squares


def best_of(function, repeats: int) -> float:
    """The shortest of ``repeats`` wall-clock times of ``function()`` [s]."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    n = args.samples
    rng = np.random.default_rng(1)
    t = np.arange(n) * 0.01
    x = np.column_stack(
        [np.sin(2 * np.pi * f * t + k) for k, f in enumerate((0.1, 0.37, 0.9, 2.1))]
    ) + 0.1 * rng.normal(size=(n, 4))
    # colored residuals: white noise through a 20-sample moving average
    noise = np.convolve(rng.normal(size=n + 19), np.ones(20) / 20, mode="valid")
    z = x @ [1.0, -2.0, 0.5, 3.0] + 0.2 + noise
    names = ["a", "b", "c", "d"]

    least_squares(x[:1000], z[:1000], names=names)  # imports and first-call set-up
    design = np.column_stack([x, np.ones(n)])
    ours = best_of(lambda: least_squares(x, z, names=names), args.repeats)
    white = best_of(lambda: least_squares(x, z, names=names, colored=False), args.repeats)
    lstsq = best_of(lambda: np.linalg.lstsq(design, z, rcond=None), args.repeats)
    fit = least_squares(x, z, names=names)
    reference = np.linalg.lstsq(design, z, rcond=None)[0]
    part = least_squares(x[:3000], z[:3000], names=names)
    toeplitz = colored_covariance(design[:3000], part.residuals, method="toeplitz")
    fft = colored_covariance(design[:3000], part.residuals, method="fft")

    theta_error = np.max(np.abs(fit.theta - reference) / np.abs(reference))
    fft_error = np.max(np.abs(fft - toeplitz)) / np.abs(toeplitz).max()
    ratios = np.round(fit.std_error / fit.std_error_white, 2)
    print(f"least squares, {n:,} samples, {len(names)} regressors and a bias")
    print(f"(best of {args.repeats})")
    print(f"  gffsim least_squares, colored errors (FFT)   {ours:8.3f} s   (goal <= 0.5 s)")
    print(f"  gffsim least_squares, white errors only      {white:8.3f} s")
    print(f"  numpy.linalg.lstsq, estimates only           {lstsq:8.3f} s")
    print(f"  ratio colored / lstsq                        {ours / lstsq:8.2f}")
    print(f"  max |theta - lstsq theta| / |theta|          {theta_error:8.1e}")
    print(f"  colored / white std errors                   {ratios}")
    print(f"  FFT vs Toeplitz covariance, 3000 samples     {fft_error:8.1e} (relative)")


if __name__ == "__main__":
    main()
