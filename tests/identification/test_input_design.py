"""Input design: square-wave widths, orthogonal multisines, limits, and the Fisher prediction.

Independent sources: the energy spectra of sampled inputs by numpy's FFT, the closed form
tan x = 2 x, numpy's FFT for the frequency content, the closed-form covariance
sigma^2 (X'X)^-1 of linear least squares, Monte Carlo fits (of a linear toy and of noisy
gffsim flights fitted by Gauss-Newton), and the flights of gffsim.simulate.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from gffsim.aircraft import load_aircraft
from gffsim.errors import InputError, NoSolutionError
from gffsim.identification import input_design as design
from gffsim.simulate import simulate
from gffsim.trim import trim


def _energy_peak(units: tuple[int, ...], near: float, width: float) -> float:
    """omega * w at the largest |U|^2 near ``near``, by numpy's FFT of a sampled input."""
    dt, pad = width / 200, 2**20
    signs = [(-1) ** i for i in range(len(units))]
    u = np.concatenate(
        [np.full(200 * n, s, dtype=float) for n, s in zip(units, signs, strict=True)]
    )
    spectrum = np.abs(np.fft.rfft(u, pad)) ** 2
    omega_w = 2 * np.pi * np.fft.rfftfreq(pad, dt) * width
    window = (omega_w > near - 0.3) & (omega_w < near + 0.3)
    return float(omega_w[window][np.argmax(spectrum[window])])


def test_doublet_width_puts_the_energy_peak_on_wn() -> None:
    assert design.PEAK_WIDTH_DOUBLET == pytest.approx(
        2 * brentq(lambda x: math.tan(x) - 2 * x, 1.0, 1.5), rel=1e-12
    )
    assert _energy_peak((1, 1), 2.33, 1.0) == pytest.approx(design.PEAK_WIDTH_DOUBLET, abs=2e-3)
    assert design.doublet_width_s(2.0) == pytest.approx(design.PEAK_WIDTH_DOUBLET / 2.0)


def test_3211_width_is_its_mid_band_energy_maximum() -> None:
    assert _energy_peak((3, 2, 1, 1), 1.52, 1.0) == pytest.approx(design.PEAK_WIDTH_3211, abs=2e-3)
    shape = design.square_wave_input("3211", 0.01, 3.0, start_s=0.5)
    assert shape.breakpoints_s[-1] - shape.breakpoints_s[0] == pytest.approx(
        7 * design.PEAK_WIDTH_3211 / 3.0
    )
    with pytest.raises(InputError, match="positive"):
        design.doublet_width_s(0.0)


def test_relative_peak_factor_closed_forms() -> None:
    t = np.arange(1000) / 1000
    assert design.relative_peak_factor(np.sin(2 * np.pi * 3 * t)) == pytest.approx(1.0, abs=1e-4)
    square = np.sign(np.sin(2 * np.pi * 3 * t + 0.1))
    assert design.relative_peak_factor(square) == pytest.approx(1 / math.sqrt(2), rel=1e-12)


@pytest.fixture(scope="module")
def three() -> design.Multisine:
    return design.orthogonal_multisines(3, 20.0, 0.02, (0.1, 2.0), amplitudes=(0.02, 0.03, 0.04))


def test_three_multisines_are_orthogonal_and_share_the_band(three: design.Multisine) -> None:
    s = three.signals
    norms = np.linalg.norm(s, axis=0)
    dots = s.T @ s
    for i in range(3):
        for j in range(3):
            if i != j:
                assert abs(dots[i, j]) <= 1e-10 * norms[i] * norms[j]
    # harmonics 2..40 of 1/20 s (0.1 to 2 Hz), interleaved, none shared
    assert sorted(np.concatenate(three.harmonics).tolist()) == list(range(2, 41))
    assert three.harmonics[0][:3].tolist() == [2, 5, 8]
    # numpy's FFT of each input has power at its own harmonics only
    for j, k in enumerate(three.harmonics):
        power = np.abs(np.fft.rfft(s[:, j])) ** 2
        assert np.all(power[k] > 1e-6 * power.max())
        others = np.setdiff1d(np.arange(power.size), k)
        assert power[others].max() < 1e-20 * power.max()
    assert np.allclose(np.max(np.abs(s), axis=0), (0.02, 0.03, 0.04), rtol=1e-12)
    # each starts at an upward zero crossing (from trim)
    assert np.all(np.abs(s[0]) < 0.05 * np.max(np.abs(s), axis=0))
    assert np.allclose(three.evaluate(three.time_s), s, atol=1e-12)


def test_peak_factors(three: design.Multisine) -> None:
    """3 inputs over 0.1-2 Hz in 20 s (13 harmonics each): RPF <= 1.1 (the evidence asked for),
    below the Schroeder phases the optimisation starts from, and recomputed from the signals."""
    rpf = three.relative_peak_factors
    assert np.all(rpf <= 1.1)
    assert rpf[1] <= 1.0  # the input on the multiples of 3, periodic in T/3
    for j, k in enumerate(three.harmonics):
        t = three.time_s
        schroeder = design._schroeder_phases(k, 20.0)
        start = np.cos(2 * np.pi * np.outer(t, k / 20.0) + schroeder).sum(axis=1)
        assert rpf[j] < design.relative_peak_factor(start) - 0.05
        ours = design.relative_peak_factor(three.signals[:, j])
        assert ours == pytest.approx(rpf[j], rel=1e-12)


def test_peak_cost_gradient_is_its_derivative() -> None:
    """The gradient of the p-norm stand-in against scipy's finite differences."""
    from scipy.optimize import check_grad

    k = np.arange(2, 41, 3)
    t = np.arange(1000) * 0.02
    waves = np.exp(2j * np.pi * np.outer(t, k / 20.0))
    phi = np.random.default_rng(0).uniform(-3, 3, k.size)
    for power in (4.0, 32.0):
        error = check_grad(
            lambda p, q=power: design._peak_cost(p, waves, q)[0],
            lambda p, q=power: design._peak_cost(p, waves, q)[1],
            phi,
        )
        assert error < 1e-5 * np.linalg.norm(design._peak_cost(phi, waves, power)[1])


def test_one_multisine_over_the_band() -> None:
    one = design.orthogonal_multisines(1, 20.0, 0.02, (0.1, 2.0), starts=1)
    assert one.relative_peak_factors[0] <= 1.02
    assert one.harmonics[0].tolist() == list(range(2, 41))


def test_multisine_bad_arguments() -> None:
    with pytest.raises(InputError, match="fewer than 2 per input"):
        design.orthogonal_multisines(3, 10.0, 0.02, (0.2, 0.4))
    with pytest.raises(InputError, match="whole number"):
        design.orthogonal_multisines(1, 10.01, 0.02, (0.2, 2.0))
    with pytest.raises(InputError, match="from 1 to 6"):
        design.orthogonal_multisines(7, 10.0, 0.02, (0.2, 2.0))


def test_fisher_matches_linear_least_squares() -> None:
    """y = X theta + noise: M^-1 = sigma^2 (X'X)^-1 and the spread of fitted estimates."""
    rng = np.random.default_rng(5)
    t = np.linspace(0, 10, 400)
    x = np.column_stack((np.sin(t), t / 10, np.ones_like(t)))
    sigma = 0.3
    _, covariance = design.fisher_covariance(x[:, None, :], [sigma])
    assert np.allclose(covariance, sigma**2 * np.linalg.inv(x.T @ x), rtol=1e-10)
    # two outputs with the same regressors and weights 0.5 and 2: M adds them up
    _, both = design.fisher_covariance(np.stack((x, x), axis=1), [sigma, 2 * sigma], [0.5, 2.0])
    expected = np.linalg.inv(x.T @ x * (0.5 / sigma**2 + 2.0 / (2 * sigma) ** 2))
    assert np.allclose(both, expected, rtol=1e-10)
    theta = np.array([1.0, -2.0, 0.5])
    fits = [
        np.linalg.lstsq(x, x @ theta + sigma * rng.standard_normal(t.size), rcond=None)[0]
        for _ in range(400)
    ]
    spread = np.std(fits, axis=0, ddof=1)
    assert np.allclose(spread, np.sqrt(np.diag(covariance)), rtol=0.12)  # 400 fits: ~3.5 % each


def test_fisher_refuses_a_parameter_the_outputs_miss() -> None:
    x = np.column_stack((np.ones(50), np.zeros(50)))
    with pytest.raises(NoSolutionError, match="not identifiable"):
        design.fisher_covariance(x[:, None, :], [1.0])
    collinear = np.column_stack((np.arange(50.0), 2 * np.arange(50.0)))
    with pytest.raises(NoSolutionError, match="singular"):
        design.fisher_covariance(collinear[:, None, :], [1.0])


@pytest.fixture(scope="module")
def gff() -> tuple:
    aircraft = load_aircraft("gff14")
    return aircraft, trim(aircraft, 40.0, 100.0)


def test_limits_hold_in_flight_and_are_used(gff: tuple) -> None:
    aircraft, start = gff
    wn = design.short_period_mode(aircraft, start).wn_radps
    shape = design.square_wave_input("doublet", 1.0, wn)
    limited = design.fit_to_limits(
        aircraft, start, shape, math.radians(5.0), 8.0, nz_limits_g=(0.5, 1.5)
    )
    assert limited.limiting == "n_z" and limited.scale < 1
    run = simulate(aircraft, start, 8.0, elevator=design._scaled(shape, limited.amplitude_rad))
    nz = run.extra["nz_g"]
    assert 0.5 <= nz.min() and nz.max() <= 1.5
    assert (
        nz.max() - 1 >= 0.5 * 0.9 or 1 - nz.min() >= 0.5 * 0.9
    )  # the limit is reached, not wasted
    bigger = simulate(
        aircraft, start, 8.0, elevator=design._scaled(shape, 1.2 * limited.amplitude_rad)
    )
    assert bigger.extra["nz_g"].max() > 1.5 or bigger.extra["nz_g"].min() < 0.5
    small = design.fit_to_limits(aircraft, start, shape, math.radians(0.1), 8.0)
    assert small.limiting == "none" and small.scale == 1.0


def test_predicted_errors_against_a_monte_carlo_of_fitted_flights(gff: tuple) -> None:
    """24 noisy flights of a 3-2-1-1, each fitted by Gauss-Newton (3 derivatives): the spread
    of the estimates is the predicted Cramer-Rao standard error within 35 % (24 fits: about
    15 % sampling error)."""
    from gffsim.parameters import ParameterSet
    from gffsim.sensitivity import output_sensitivities

    aircraft, start = gff
    names = ("Cm_alpha_per_rad", "Cm_q_per_rad", "Cm_delta_e_per_rad")
    outputs = ("alpha_rad", "pitch_rate_radps")
    noise = np.radians([0.2, 0.5])
    wn = design.short_period_mode(aircraft, start).wn_radps
    elevator = design.square_wave_input("3211", math.radians(0.5), wn)
    duration = 6.0
    prediction = design.predicted_standard_errors(
        aircraft, start, elevator, duration, parameters=names, outputs=outputs,
        noise_std=noise, rates_hz=[100.0, 100.0],
    )  # fmt: skip
    parameters = ParameterSet(names)
    truth = parameters.vector(aircraft)

    def flown(theta: np.ndarray):
        return output_sensitivities(
            parameters, aircraft, theta, start, duration, elevator=elevator, outputs=outputs
        )

    clean = flown(truth).nominal[1:]
    rng = np.random.default_rng(11)
    estimates = []
    for _ in range(24):
        measured = clean + noise * rng.standard_normal(clean.shape)
        theta = truth.copy()
        for _ in range(2):  # Gauss-Newton, weighted by R^-1
            s = flown(theta)
            jac = (s.dy_dtheta[1:] / noise[None, :, None]).reshape(-1, len(names))
            residual = ((measured - s.nominal[1:]) / noise).reshape(-1)
            theta = theta + np.linalg.lstsq(jac, residual, rcond=None)[0]
        estimates.append(theta)
    estimates = np.array(estimates)
    spread = np.std(estimates, axis=0, ddof=1)
    assert np.allclose(spread, prediction.std_error, rtol=0.35)
    assert np.all(
        np.abs(estimates.mean(axis=0) - truth) < 3 * prediction.std_error / math.sqrt(24) + 1e-12
    )


def test_prediction_uses_the_sensor_rates(gff: tuple) -> None:
    """An output sampled at 25 Hz counts a quarter of the 100 Hz grid: errors x 2 on its own."""
    aircraft, start = gff
    elevator = design.square_wave_input("doublet", math.radians(0.5), 2.7)
    common = {
        "parameters": ("Cm_q_per_rad",),
        "outputs": ("pitch_rate_radps",),
        "noise_std": [0.01],
    }
    fast = design.predicted_standard_errors(
        aircraft, start, elevator, 4.0, rates_hz=[100.0], **common
    )
    slow = design.predicted_standard_errors(
        aircraft, start, elevator, 4.0, rates_hz=[25.0], **common
    )
    assert slow.std_error[0] == pytest.approx(2 * fast.std_error[0], rel=1e-12)
    default = design.predicted_standard_errors(aircraft, start, elevator, 4.0)
    assert default.outputs == design.DEFAULT_OUTPUTS and default.std_error.size == 7
    assert np.all(default.std_error > 0)
    with pytest.raises(InputError, match="no sensor"):
        design.predicted_standard_errors(aircraft, start, elevator, 4.0, outputs=("gamma_rad",))


def test_the_default_design_leaves_out_what_the_tables_replace() -> None:
    # a C_L table (here the straight line of the file's own derivatives) replaces CL0 and
    # CL_alpha: the default prediction is of the five that still act, with the same numbers
    from gffsim.aircraft import AeroTables

    aircraft = load_aircraft("gff14")
    d = aircraft.aero
    alpha = np.radians(np.arange(-10.0, 31.0, 2.0))
    tabulated = aircraft.replace(
        aero_tables=AeroTables(
            alpha_rad=tuple(alpha), lift=tuple(d.cl0 + d.cl_alpha_per_rad * alpha)
        ),
        alpha_min_rad=aircraft.alpha_min_rad,
        alpha_max_rad=aircraft.alpha_max_rad,
    )
    start = trim(aircraft, 40.0, 100.0)
    elevator = design.square_wave_input("3211", math.radians(0.5), 3.0)
    got = design.predicted_standard_errors(tabulated, start, elevator, 4.0)
    names = [n for n in design.DEFAULT_PARAMETERS if n not in ("CL0", "CL_alpha_per_rad")]
    assert list(got.parameter_names) == names
    want = design.predicted_standard_errors(aircraft, start, elevator, 4.0, parameters=names)
    np.testing.assert_allclose(got.std_error, want.std_error, rtol=1e-9)
