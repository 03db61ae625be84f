"""Equation-error regression against SIDPAC's published Twin Otter results and closed forms.

Independent sources: the Twin Otter table of the validation README (SIDPAC lesq + r_colores on
maneuver 018), numpy's lstsq and scipy's Toeplitz matrix doing the same sums another way, and the
exact covariance of least squares under AR(1) noise.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.io import loadmat
from scipy.linalg import toeplitz

from gffsim.errors import InputError
from gffsim.identification.regression import (
    colored_covariance,
    least_squares,
    prediction_check,
    smoothed_first_sample,
)

G_FTPS2 = 32.174  # SIDPAC's g [ft/s^2]
DEG = math.pi / 180.0

# validation README: SIDPAC lesq + r_colores, maneuver 018, regressors [alpha, qhat, elevator]
# each less its xsmep (1 Hz) first value, plus a bias
PUBLISHED = {
    "CZ": {
        "alpha_rad": (-6.3489, 0.01999),
        "qhat": (-18.406, 0.5524),
        "elevator_rad": (-0.62606, 0.01527),
        "bias": (-0.44796, 1.088e-4),
    },
    "Cm": {
        "alpha_rad": (-1.47617, 0.02242),
        "qhat": (-36.3533, 0.6890),
        "elevator_rad": (-1.86877, 0.02037),
        "bias": (0.002309, 1.406e-4),
    },
}
NAMES = ["alpha_rad", "qhat", "elevator_rad"]


def twin_otter(path):
    """Regressors (first smoothed sample removed, as totter_demo does), CZ (compfc) and Cm.

    The file's columns (1-based, validation README): 4 alpha deg, 13 az g, 14 elevator deg,
    27 qbar, 48 mass, 65 Cm, 72 qhat. CZ is recomputed as SIDPAC compfc does,
    CZ = g m a_z / (qbar S): the stored column 63 predates the bias corrections.
    """
    data = loadmat(path)
    f = data["fdata"]
    dt_s = float(data["dt"][0, 0])
    regressors = np.column_stack([f[:, 3] * DEG, f[:, 71], f[:, 13] * DEG])
    regressors = regressors - smoothed_first_sample(regressors, dt_s, cutoff_hz=1.0)
    cz = G_FTPS2 * f[:, 47] * f[:, 12] / (f[:, 26] * float(data["sarea"][0, 0]))
    return regressors, {"CZ": cz, "Cm": f[:, 64]}


@pytest.fixture(scope="module")
def maneuver_018(validation_file):
    return twin_otter(validation_file("twin-otter/totter_lon_020213f1_018.mat"))


@pytest.fixture(scope="module")
def maneuver_017(validation_file):
    return twin_otter(validation_file("twin-otter/totter_lon_020213f1_017.mat"))


@pytest.mark.parametrize("response", ["CZ", "Cm"])
def test_twin_otter_018_matches_the_published_table(maneuver_018, response):
    regressors, responses = maneuver_018
    fit = least_squares(regressors, responses[response], names=NAMES)
    for name, (value, std_error) in PUBLISHED[response].items():
        got = fit.parameters[name]
        assert abs(got.value - value) <= 0.2 * std_error, (name, got.value, value)
        assert got.std_error == pytest.approx(std_error, rel=0.05), name
        # the published point: the white-residual errors are about 1.6-2.9x smaller
        # (measured here: 1.50 to 2.97, the extremes on the Cm bias and the CZ alpha)
        assert 1.5 <= got.std_error / got.std_error_white <= 3.0, name


def test_twin_otter_017_prediction(maneuver_018, maneuver_017):
    x18, z18 = maneuver_018
    x17, z17 = maneuver_017
    for response in ("CZ", "Cm"):
        fit = least_squares(x18, z18[response], names=NAMES)
        check = prediction_check(fit, x17, z17[response])
        # by hand: 018's slopes on 017's regressors, 017's own bias (the mean of what is left)
        slopes = np.array([PUBLISHED[response][n][0] for n in NAMES])
        hand_bias = np.mean(z17[response] - x17 @ fit.slopes)
        np.testing.assert_allclose(check.predicted, x17 @ fit.slopes + hand_bias, atol=1e-12)
        assert check.bias == pytest.approx(hand_bias, abs=1e-12)
        # 018's published slopes predict 017 about as well as the fitted ones
        published = x17 @ slopes + np.mean(z17[response] - x17 @ slopes)
        assert np.sqrt(np.mean((z17[response] - published) ** 2)) < 1.1 * check.fit_error
        # a second manoeuvre is predicted within a sane factor of the fit's own error
        # (measured: 1.96x for CZ, 0.86x for Cm) and explains nearly all its variation
        assert 0.5 < check.fit_error / fit.fit_error < 3.0
        assert check.r_squared > 0.98
        # keeping 018's bias instead is much worse: the trim differs between manoeuvres
        kept = prediction_check(fit, x17, z17[response], reestimate_bias=False)
        assert kept.bias == fit.bias_value
        assert kept.fit_error > 2.0 * check.fit_error


def test_estimates_and_white_errors_match_numpy_lstsq():
    rng = np.random.default_rng(3)
    x = rng.normal(size=(500, 3))
    z = x @ [1.5, -2.0, 0.3] + 0.7 + rng.normal(scale=0.1, size=500)
    fit = least_squares(x, z, names=["a", "b", "c"], colored=False)
    design = np.column_stack([x, np.ones(500)])
    theta, sse, *_ = np.linalg.lstsq(design, z, rcond=None)
    np.testing.assert_allclose(fit.theta, theta, rtol=1e-12)
    s2 = sse[0] / (500 - 4)
    assert fit.fit_error_variance == pytest.approx(s2, rel=1e-12)
    np.testing.assert_allclose(
        fit.std_error_white, np.sqrt(np.diag(s2 * np.linalg.inv(design.T @ design))), rtol=1e-10
    )
    np.testing.assert_allclose(fit.std_error, fit.std_error_white)  # colored=False
    assert fit.r_squared == pytest.approx(1 - sse[0] / np.sum((z - z.mean()) ** 2), rel=1e-12)
    assert fit.r_squared == pytest.approx(np.corrcoef(fit.fitted, z)[0, 1] ** 2, rel=1e-12)
    np.testing.assert_allclose(fit.predict(x[:7]), design[:7] @ theta, rtol=1e-12)
    corr = fit.correlation
    cov = fit.covariance
    assert corr[0, 1] == pytest.approx(cov[0, 1] / math.sqrt(cov[0, 0] * cov[1, 1]))
    assert list(fit.parameters) == ["a", "b", "c", "bias"]


def _ar1(rng, n, rho, sigma=1.0):
    e = rng.normal(scale=sigma, size=n)
    v = np.empty(n)
    v[0] = e[0] / math.sqrt(1 - rho**2)
    for i in range(1, n):
        v[i] = rho * v[i - 1] + e[i]
    return v


def test_colored_covariance_is_the_toeplitz_sum_by_either_method():
    rng = np.random.default_rng(5)
    n = 700
    x = np.column_stack([np.sin(np.arange(n) / 30.0), rng.normal(size=n), np.ones(n)])
    v = _ar1(rng, n, 0.8)
    # r_colores by its definition: biased autocorrelation, every lag, the N x N matrix
    r = np.array([v[: n - k] @ v[k:] for k in range(n)]) / n
    inverse = np.linalg.inv(x.T @ x)
    expected = inverse @ x.T @ toeplitz(r) @ x @ inverse
    for method in ("toeplitz", "fft"):
        got = colored_covariance(x, v, method=method)
        np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-14 * np.abs(expected).max())


def test_colored_errors_follow_the_exact_covariance_of_ar1_noise():
    # Least squares under noise of covariance S has Cov = (X'X)^-1 X'S X (X'X)^-1 exactly; for
    # AR(1) noise S(i, j) = sigma^2 rho^|i-j| / (1 - rho^2). Slow regressors see the full
    # low-frequency noise power, so the white formula is about 4x too small here.
    rng = np.random.default_rng(11)
    n, rho = 2000, 0.9
    t = np.arange(n) * 0.02
    x = np.column_stack([np.sin(2 * np.pi * 0.2 * t), np.sin(2 * np.pi * 0.53 * t + 1.0)])
    design = np.column_stack([x, np.ones(n)])
    inverse = np.linalg.inv(design.T @ design)
    lags = rho ** np.arange(n) / (1 - rho**2)
    exact = np.sqrt(np.diag(inverse @ design.T @ toeplitz(lags) @ design @ inverse))[:2]
    colored, white = [], []
    for _ in range(20):
        z = x @ [2.0, -1.0] + 0.5 + _ar1(rng, n, rho)
        fit = least_squares(x, z, names=["a", "b"])
        colored.append(fit.std_error[:2] / exact)
        white.append(fit.std_error_white[:2] / exact)
    # r_colores recovers most of it (its all-lags biased autocorrelation runs somewhat low:
    # 0.74 and 0.64 of the exact errors here); the white errors are 0.23 and 0.27 of them
    mean_colored, mean_white = np.mean(colored, axis=0), np.mean(white, axis=0)
    assert np.all((mean_colored > 0.55) & (mean_colored < 1.1)), mean_colored
    assert np.all(mean_white < 0.3), mean_white
    assert np.all(mean_colored > 2.4 * mean_white)


def test_fft_path_for_large_records_equals_the_toeplitz_path():
    rng = np.random.default_rng(2)
    n = 2500  # above the Toeplitz limit: least_squares sums by FFT
    x = rng.normal(size=(n, 2)).cumsum(axis=0) / 50
    z = x @ [1.0, 2.0] + _ar1(rng, n, 0.95, 0.01)
    fit = least_squares(x, z, names=["a", "b"])
    design = np.column_stack([x, np.ones(n)])
    reference = colored_covariance(design, fit.residuals, method="toeplitz")
    np.testing.assert_allclose(fit.covariance, reference, rtol=1e-9)


def test_complex_data_use_the_real_part_of_the_normal_equations():
    # complex least squares with Re(X^H X) equals the real regression of the stacked real and
    # imaginary parts (a second way to the same estimate)
    rng = np.random.default_rng(8)
    x = rng.normal(size=(80, 2)) + 1j * rng.normal(size=(80, 2))
    z = x @ [0.5, -1.5] + 0.05 * (rng.normal(size=80) + 1j * rng.normal(size=80))
    fit = least_squares(x, z, names=["a", "b"], bias=False)
    stacked = np.linalg.lstsq(np.vstack([x.real, x.imag]), np.concatenate([z.real, z.imag]))[0]
    np.testing.assert_allclose(fit.theta, stacked, rtol=1e-12)
    assert not fit.colored
    np.testing.assert_allclose(fit.std_error, fit.std_error_white)
    s2 = np.sum(np.abs(z - x @ stacked) ** 2) / (80 - 2)
    np.testing.assert_allclose(
        fit.covariance_white, s2 * np.linalg.inv(np.real(x.conj().T @ x)), rtol=1e-10
    )


def test_prior_is_weighted_least_squares_with_pseudo_observations():
    rng = np.random.default_rng(4)
    n = 60
    x = rng.normal(size=(n, 2))
    z = x @ [1.0, 3.0] + 0.2 + rng.normal(scale=0.3, size=n)
    theta0 = np.array([1.2, 2.5, 0.0])
    p0 = np.diag([0.01, 0.04, 1.0])
    plain = least_squares(x, z, names=["a", "b"], colored=False)
    fit = least_squares(
        x, z, names=["a", "b"], colored=False, prior_values=theta0, prior_covariance=p0
    )
    # the same estimate as stacking the data (weight 1/s) on the prior (weight P0^-1/2)
    s = plain.fit_error
    design = np.column_stack([x, np.ones(n)])
    root = np.linalg.cholesky(np.linalg.inv(p0)).T
    stacked = np.linalg.lstsq(
        np.vstack([design / s, root]), np.concatenate([z / s, root @ theta0]), rcond=None
    )[0]
    np.testing.assert_allclose(fit.theta, stacked, rtol=1e-10)
    expected = np.linalg.inv(design.T @ design / s**2 + np.linalg.inv(p0))
    np.testing.assert_allclose(fit.covariance_white, expected, rtol=1e-10)
    # a vague prior changes nothing
    vague = least_squares(
        x, z, names=["a", "b"], prior_values=theta0, prior_covariance=np.eye(3) * 1e12
    )
    np.testing.assert_allclose(vague.theta, plain.theta, rtol=1e-8)


def test_collinear_regressors_are_reported_not_a_crash():
    x = np.linspace(0.0, 1.0, 50)
    fit = least_squares(np.column_stack([x, 2 * x]), 3 * x + 1, names=["a", "b"])
    assert fit.warnings and "collinear" in fit.warnings[0]
    assert np.all(np.isfinite(fit.theta)) and np.all(np.isfinite(fit.std_error))
    np.testing.assert_allclose(fit.fitted, 3 * x + 1, atol=1e-9)


def test_smoothed_first_sample_is_exact_on_a_constant_and_ignores_a_wild_first_sample():
    dt = 0.02
    flat = np.full(200, 0.37)
    assert smoothed_first_sample(flat, dt) == pytest.approx(0.37, abs=1e-12)
    spiked = flat.copy()
    spiked[0] = 5.0  # the first sample itself is not used
    assert smoothed_first_sample(spiked, dt) == pytest.approx(0.37, abs=1e-12)
    both = smoothed_first_sample(np.column_stack([flat, 2 * flat]), dt)
    np.testing.assert_allclose(both, [0.37, 0.74], atol=1e-12)
    # on noise it is closer to the truth than the raw first sample (over many records)
    rng = np.random.default_rng(0)
    noisy = 1.0 + rng.normal(scale=0.1, size=(200, 400))
    errors = smoothed_first_sample(noisy, dt) - 1.0
    assert np.sqrt(np.mean(errors**2)) < 0.5 * 0.1


@pytest.mark.parametrize(
    ("x", "z", "names", "words"),
    [
        (np.ones((5, 2)), np.ones(4), ["a", "b"], "z must have shape"),
        (np.ones((5, 2)), np.ones(5), ["a"], "2 regressors but 1 names"),
        (np.ones((5, 2)), np.ones(5), ["a", "a"], "given twice"),
        (np.ones((5, 1)), np.ones(5), ["bias"], "constant term"),
        (np.ones((2, 1)), np.ones(2), ["a"], "2 samples cannot fit 2"),
        (np.array([[1.0], [np.nan], [2.0]]), np.ones(3), ["a"], "NaN"),
    ],
)
def test_bad_input_is_one_clear_line(x, z, names, words):
    with pytest.raises(InputError, match=words):
        least_squares(x, z, names=names)
