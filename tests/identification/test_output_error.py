"""fit_output_error against closed forms and a second method.

- A linear model: output error is ordinary least squares exactly (numpy lstsq), and its
  Cramér-Rao covariance is σ̂²(XᵀX)⁻¹ with σ̂² = vᵀv/N (SIDPAC estrr's maximum-likelihood R).
- The colored-residual covariance (m_colores) against the formula written out in full: the
  stacked N·n_o residual covariance built sample by sample with Python loops.
- A nonlinear exponential decay: the optimum against the root of the cost's gradient (scipy
  brentq) and its Cramér-Rao bound against scipy.optimize.least_squares' Jacobian; a model that
  diverges on the full step; no convergence; no step that lowers the cost.
- Coverage: ±2 Cramér-Rao σ hold the truth in 95 % of 200 noisy records (the normal law).
- Warnings: two nearly collinear parameters (the correlation against (XᵀX)⁻¹), a parameter the
  outputs do not depend on, a parameter held on its bound (against the constrained lstsq).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq, least_squares

from gffsim.errors import InputError
from gffsim.identification.estimates import Estimate
from gffsim.identification.output_error import (
    ModelDivergedError,
    colored_output_covariance,
    fit_output_error,
)


class Linear:
    """y_a = X_a θ for each output a (X (n_o, N, p)), with exact sensitivities."""

    def __init__(self, x, names=None):
        self.x = np.asarray(x, dtype=float)
        if self.x.ndim == 2:
            self.x = self.x[None]
        p = self.x.shape[2]
        self.parameter_names = tuple(names or (f"t{j}" for j in range(p)))
        self.output_names = tuple(f"y{a}" for a in range(self.x.shape[0]))

    def outputs(self, theta):
        return np.einsum("anp,p->na", self.x, theta)

    def sensitivities(self, theta):
        return self.outputs(theta), np.transpose(self.x, (1, 0, 2))


class Decay:
    """y = exp(−θ t); diverges (raises) for θ < 0, counting the calls that did."""

    parameter_names = ("rate_per_s",)
    output_names = ("y",)

    def __init__(self, t):
        self.t = t
        self.diverged = 0

    def outputs(self, theta):
        if theta[0] < 0.0:
            self.diverged += 1
            raise ModelDivergedError("growing exponential")
        return np.exp(-theta[0] * self.t)[:, None]

    def sensitivities(self, theta):
        y = self.outputs(theta)
        return y, (-self.t[:, None] * y)[:, :, None]


def regressors(n=400, seed=1):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 0.02
    x = np.column_stack([np.ones(n), np.sin(1.3 * t), rng.normal(size=n)])
    return rng, x


def test_linear_model_is_ordinary_least_squares_with_the_ml_cramer_rao_bound():
    rng, x = regressors()
    n, p = x.shape
    z = x @ [1.0, -2.0, 0.5] + 0.1 * rng.normal(size=n)
    result = fit_output_error(Linear(x), z[:, None], np.zeros(p))
    ols, _, _, _ = np.linalg.lstsq(x, z, rcond=None)
    assert result.converged, result.reason
    np.testing.assert_allclose(result.theta, ols, rtol=0, atol=1e-12)
    residual = z - x @ ols
    sigma2 = residual @ residual / n  # the maximum-likelihood R, not s² = vᵀv/(N − p)
    crb = sigma2 * np.linalg.inv(x.T @ x)
    np.testing.assert_allclose(result.std_error_white, np.sqrt(np.diag(crb)), rtol=1e-9)
    np.testing.assert_allclose(result.noise_covariance, [[sigma2]], rtol=1e-12)
    np.testing.assert_allclose(result.residuals[:, 0], residual, atol=1e-12)
    estimates = result.parameters
    assert list(estimates) == ["t0", "t1", "t2"]
    assert isinstance(estimates["t1"], Estimate)
    assert estimates["t1"].value == pytest.approx(ols[1], abs=1e-12)
    assert result.fit_error["y0"] == pytest.approx(np.sqrt(sigma2), rel=1e-12)


def test_missing_samples_are_left_out_of_the_cost():
    rng, x = regressors()
    z = x @ [0.3, 1.0, -0.7] + 0.05 * rng.normal(size=x.shape[0])
    gaps = np.zeros(z.size, dtype=bool)
    gaps[50:80] = gaps[200] = True
    measured = np.where(gaps, np.nan, z)
    result = fit_output_error(Linear(x), measured[:, None], np.zeros(3), colored=False)
    ols, _, _, _ = np.linalg.lstsq(x[~gaps], z[~gaps], rcond=None)
    np.testing.assert_allclose(result.theta, ols, atol=1e-12)
    assert np.all(result.residuals[gaps] == 0.0)
    assert np.isfinite(result.std_error).all()


def test_fixed_weights_give_weighted_least_squares_and_the_sandwich():
    rng, x = regressors()
    n = x.shape[0]
    x2 = np.column_stack([x[:, 1], x[:, 2] ** 2, np.cos(np.arange(n) * 0.05)])
    theta_true = np.array([0.4, -1.1, 2.0])
    z = np.column_stack(
        [x @ theta_true + 0.1 * rng.normal(size=n), x2 @ theta_true + 0.3 * rng.normal(size=n)]
    )
    weights = np.array([4.0, 0.25])
    result = fit_output_error(
        Linear(np.stack([x, x2])), z, np.zeros(3), weights=weights, colored=False
    )
    normal = weights[0] * x.T @ x + weights[1] * x2.T @ x2
    wls = np.linalg.solve(normal, weights[0] * x.T @ z[:, 0] + weights[1] * x2.T @ z[:, 1])
    np.testing.assert_allclose(result.theta, wls, atol=1e-12)
    v = z - np.column_stack([x @ wls, x2 @ wls])
    r_hat = (v**2).mean(axis=0)
    meat = weights[0] ** 2 * r_hat[0] * x.T @ x + weights[1] ** 2 * r_hat[1] * x2.T @ x2
    sandwich = np.linalg.inv(normal) @ meat @ np.linalg.inv(normal)
    np.testing.assert_allclose(result.covariance_white, sandwich, rtol=1e-9)
    assert result.noise_updates == 0


def full_colored_covariance(s, v, w):
    """m_colores written out: the N·n_o × N·n_o residual covariance, sample by sample."""
    n, n_o, p = s.shape
    r = np.zeros((n, n_o, n_o))
    for k in range(n):
        for a in range(n_o):
            for b in range(n_o):
                r[k, a, b] = sum(v[m + k, a] * v[m, b] for m in range(n - k)) / (n - k)
    big = np.zeros((n * n_o, n * n_o))
    for i in range(n):
        for j in range(n):
            big[i * n_o : (i + 1) * n_o, j * n_o : (j + 1) * n_o] = r[abs(i - j)]  # ±k alike
    a = (s * w[None, :, None]).reshape(n * n_o, p)
    info = np.einsum("iap,iaq->pq", s * w[None, :, None], s)
    m_inv = np.linalg.inv(info)
    # SIDPAC's sum is not symmetric off the diagonal (Ř_ab(k) ≠ Ř_ba(k)); its symmetric part,
    # which has the same diagonal, is the covariance
    covariance = m_inv @ (a.T @ big @ a) @ m_inv
    return m_inv, 0.5 * (covariance + covariance.T)


@pytest.mark.parametrize("n", [40, 100])  # the direct Toeplitz product, and the FFT one
def test_colored_covariance_is_the_m_colores_sandwich(n):
    rng = np.random.default_rng(7)
    s = rng.normal(size=(n, 2, 3))
    # colored, cross-correlated residuals: filtered noise shared between the outputs
    e = np.convolve(rng.normal(size=n + 5), np.ones(6) / 6, mode="valid")[:n]
    v = np.column_stack([e + 0.1 * rng.normal(size=n), np.roll(e, 2) + 0.2 * rng.normal(size=n)])
    w = np.array([2.0, 0.5])
    m_inv, expected = full_colored_covariance(s, v, w)
    np.testing.assert_allclose(colored_output_covariance(s, v, w, m_inv), expected, rtol=1e-9)
    # the textbook covariance of the stacked residuals (Ř(k)ᵀ for negative lags) differs
    _, white = full_colored_covariance(s, 0.0 * v + rng.normal(size=v.shape), w)
    assert not np.allclose(np.diag(expected), np.diag(white), rtol=0.05)


def test_colored_errors_of_several_manoeuvres_add_their_brackets():
    rng, x = regressors(n=160)
    e = np.convolve(rng.normal(size=170), np.ones(11) / 11, mode="valid")[:160]
    z = x @ [1.0, 0.5, -0.2] + e
    segments = [(0, 70), (70, 160)]
    result = fit_output_error(Linear(x), z[:, None], np.zeros(3), segments=segments)
    w = 1.0 / result.noise_covariance.diagonal()
    s = x[:, None, :]
    v = result.residuals
    total = np.zeros((3, 3))
    for begin, end in segments:
        m_inv, part = full_colored_covariance(s[begin:end], v[begin:end], w)
        info_part = np.linalg.inv(m_inv)
        total += info_part @ part @ info_part  # this manoeuvre's bracket
    m_inv_all = np.linalg.inv(np.einsum("iap,iaq->pq", s * w[None, :, None], s))
    np.testing.assert_allclose(result.covariance, m_inv_all @ total @ m_inv_all, rtol=1e-8)
    one = fit_output_error(Linear(x), z[:, None], np.zeros(3))
    assert not np.allclose(one.std_error, result.std_error, rtol=1e-3)


def decay_data():
    t = np.linspace(0.0, 5.0, 101)
    z = np.exp(-t) + 0.01 * np.random.default_rng(3).normal(size=t.size)
    return t, z


def decay_optimum(t, z):
    """The least-squares θ as the root of the cost's derivative (scipy brentq)."""
    return brentq(
        lambda th: np.sum(t * np.exp(-th * t) * (z - np.exp(-th * t))), 0.5, 1.5, xtol=1e-15
    )


def test_nonlinear_optimum_matches_the_root_of_the_gradient():
    t, z = decay_data()
    result = fit_output_error(Decay(t), z[:, None], [0.2], tolerance=1e-10)
    assert result.converged, result.reason
    # converged: within 1e-4 of its own standard error of the optimum
    assert abs(result.theta[0] - decay_optimum(t, z)) < 1e-4 * result.std_error_white[0]
    reference = least_squares(lambda th: z - np.exp(-th[0] * t), [0.2], xtol=1e-14, ftol=1e-14)
    # Cramér-Rao for one output: R (JᵀJ)⁻¹ at the optimum
    jac = reference.jac
    r_hat = np.mean(reference.fun**2)
    assert result.std_error_white[0] == pytest.approx(
        np.sqrt(r_hat / (jac.T @ jac)[0, 0]), rel=1e-6
    )


def test_cramer_rao_bounds_cover_the_truth_as_a_normal_law_says():
    """Over 200 noisy records, ±2 white Cramér-Rao σ hold the truth in about 95.4 % of them."""
    t = np.linspace(0.0, 4.0, 100)

    class Exponential:
        parameter_names = ("amplitude", "rate_per_s")
        output_names = ("y",)

        def outputs(self, theta):
            return (theta[0] * np.exp(-theta[1] * t))[:, None]

        def sensitivities(self, theta):
            e = np.exp(-theta[1] * t)
            return self.outputs(theta), np.stack([e, -theta[0] * t * e], axis=-1)[:, None, :]

    truth = np.array([1.0, 0.8])
    rng = np.random.default_rng(5)
    inside = np.zeros(2)
    records = 200
    for _ in range(records):
        z = Exponential().outputs(truth) + 0.02 * rng.normal(size=(t.size, 1))
        result = fit_output_error(Exponential(), z, [0.8, 1.0], colored=False)
        inside += np.abs(result.theta - truth) < 2.0 * result.std_error_white
    # binomial: 0.954 ± 0.015 for 200 records
    assert np.all((0.91 < inside / records) & (inside / records < 0.99)), inside / records


def test_a_step_into_divergence_is_shortened_not_fatal():
    t, z = decay_data()
    model = Decay(t)
    # from 2.5 the full Gauss-Newton step lands at θ ≈ −0.1, where the model diverges
    result = fit_output_error(model, z[:, None], [2.5], tolerance=1e-10)
    assert model.diverged >= 1
    assert result.converged, result.reason
    assert abs(result.theta[0] - decay_optimum(t, z)) < 1e-4 * result.std_error_white[0]


def test_divergence_at_the_start_is_an_input_error():
    t, z = decay_data()
    with pytest.raises(InputError, match="diverges"):
        fit_output_error(Decay(t), z[:, None], [-1.0])


def test_no_convergence_is_reported_with_its_reason():
    t, z = decay_data()
    result = fit_output_error(Decay(t), z[:, None], [2.5], max_iterations=2)
    assert not result.converged
    assert result.iterations == 2
    assert result.reason == "no convergence in 2 iterations"
    assert np.isfinite(result.theta).all() and np.isfinite(result.std_error).all()


def test_no_step_that_lowers_the_cost_stops_with_its_reason():
    t, z = decay_data()

    class WrongSign(Decay):
        def sensitivities(self, theta):
            y, s = super().sensitivities(theta)
            return y, -s  # every step then goes uphill

    result = fit_output_error(WrongSign(t), z[:, None], [0.5])
    assert not result.converged
    assert result.reason.startswith("no step lowered the cost")
    assert result.theta[0] == 0.5  # nothing accepted


def test_correlated_pair_is_warned_and_the_correlation_is_the_closed_form():
    rng = np.random.default_rng(11)
    n = 300
    a = rng.normal(size=n)
    x = np.column_stack([a, a + 0.05 * rng.normal(size=n), rng.normal(size=n)])
    z = x @ [1.0, 1.0, 0.3] + 0.1 * rng.normal(size=n)
    result = fit_output_error(Linear(x, ["CZ_alpha", "CZ_q", "bias"]), z[:, None], np.zeros(3))
    inverse = np.linalg.inv(x.T @ x)
    expected = inverse[0, 1] / np.sqrt(inverse[0, 0] * inverse[1, 1])
    assert result.correlation[0, 1] == pytest.approx(expected, rel=1e-9)
    assert abs(expected) > 0.9
    correlated = [line for line in result.warnings if "correlated" in line]
    assert len(correlated) == 1
    assert "CZ_alpha and CZ_q" in correlated[0]
    assert not any("bias" in line and "correlated" in line for line in result.warnings)


def test_a_parameter_the_outputs_ignore_is_unidentifiable():
    rng, x = regressors()
    x = np.column_stack([x, np.zeros(x.shape[0])])  # the fourth does not affect the output
    z = x[:, :3] @ [1.0, 2.0, 3.0] + 0.1 * rng.normal(size=x.shape[0])
    result = fit_output_error(Linear(x, ["a", "b", "c", "Cm_dead"]), z[:, None], np.zeros(4))
    lines = [line for line in result.warnings if "cannot be identified" in line]
    assert len(lines) == 1 and lines[0].startswith("Cm_dead ")
    np.testing.assert_allclose(result.theta[:3], np.linalg.lstsq(x[:, :3], z, rcond=None)[0])


def test_an_exactly_collinear_pair_is_unidentifiable_whatever_the_units():
    rng, x = regressors()
    # the second is the first in other units (×1e4): only their combination is determined
    x = np.column_stack([x, 1e4 * x[:, 1]])
    z = x[:, :3] @ [1.0, 2.0, 3.0] + 0.1 * rng.normal(size=x.shape[0])
    result = fit_output_error(Linear(x, ["a", "b", "c", "b_scaled"]), z[:, None], np.zeros(4))
    lines = [line for line in result.warnings if "cannot be identified" in line]
    assert [line.split()[0] for line in lines] == ["b", "b_scaled"]
    # the combination is still fitted: the outputs equal the three-parameter fit's
    ols, _, _, _ = np.linalg.lstsq(x[:, :3], z, rcond=None)
    np.testing.assert_allclose(result.outputs[:, 0], x[:, :3] @ ols, atol=1e-6)


def test_a_bound_holds_the_parameter_and_the_rest_fit_around_it():
    rng, x = regressors()
    z = x @ [1.0, -2.0, 0.5] + 0.1 * rng.normal(size=x.shape[0])
    result = fit_output_error(Linear(x), z[:, None], np.zeros(3), upper=[np.inf, -2.5, np.inf])
    rest, _, _, _ = np.linalg.lstsq(x[:, [0, 2]], z - x[:, 1] * -2.5, rcond=None)
    assert result.converged, result.reason
    assert result.theta[1] == -2.5
    np.testing.assert_allclose(result.theta[[0, 2]], rest, atol=1e-10)
    assert any(line.startswith("t1 ended on its bound") for line in result.warnings)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"theta0": [0.0]}, "theta0 has 1 values for 3"),
        ({"measured": np.zeros((400, 2))}, "measured has shape"),
        ({"max_iterations": 0}, "max_iterations"),
        ({"tolerance": 1.0}, "tolerance"),
        ({"lower": [1.0, 0.0, 0.0], "upper": [0.0, 1.0, 1.0]}, "lower bound is above"),
        ({"segments": [(0, 300), (200, 400)]}, "segments overlap"),
        ({"segments": [(0, 401)]}, r"segments\[0\]"),
        ({"weights": [-1.0]}, "weights"),
        ({"measured": np.full((400, 1), np.nan)}, "no finite measured sample"),
    ],
)
def test_bad_arguments_are_named(kwargs, match):
    _, x = regressors()
    arguments = {"measured": (x @ [1.0, 2.0, 3.0])[:, None], "theta0": np.zeros(3)}
    arguments.update(kwargs)
    with pytest.raises(InputError, match=match):
        fit_output_error(Linear(x), arguments.pop("measured"), arguments.pop("theta0"), **arguments)


class _Bowl:
    """y = theta + 100 (theta - 1)^2 at every sample. From theta = 1 (y = 1) toward data
    averaging 1.9, the Gauss-Newton step (+0.9, to y = 82.9) and its halves (y = 21.7 and 6.3)
    all raise the cost; a Levenberg-Marquardt damped step (lambda = 10: +0.082, y = 1.75)
    lowers it. The least-squares answer is the root of y = 1.9 on that side:
    100 theta^2 - 199 theta + 98.1 = 0, theta = (199 + 19) / 200 = 1.09 (by hand)."""

    parameter_names = ("theta",)
    output_names = ("y",)

    def outputs(self, theta):
        t = float(theta[0])
        return np.full((50, 1), t + 100.0 * (t - 1.0) ** 2)

    def sensitivities(self, theta):
        t = float(theta[0])
        return self.outputs(theta), np.full((50, 1, 1), 1.0 + 200.0 * (t - 1.0))


def test_a_step_that_only_damping_makes_good_is_found(monkeypatch):
    measured = 1.9 + 0.01 * np.where(np.arange(50) % 2, 1.0, -1.0)[:, None]  # mean 1.9
    result = fit_output_error(_Bowl(), measured, [1.0], tolerance=1e-10)
    assert result.converged, result.reason
    assert result.theta[0] == pytest.approx(1.09, abs=1e-7)
    # without the damped steps (the full step and its halves only) the first step fails
    import gffsim.identification.output_error as oe

    undamped = oe._trial_steps
    monkeypatch.setattr(oe, "_trial_steps", lambda *args: undamped(*args)[:3])
    stuck = fit_output_error(_Bowl(), measured, [1.0], tolerance=1e-10)
    assert not stuck.converged and "no step lowered the cost" in stuck.reason
