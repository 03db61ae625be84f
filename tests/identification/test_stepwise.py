"""Stepwise regression: the Twin Otter Cm model SIDPAC's demo chooses, and the statistics
against their textbook identities (extra sum of squares, leave-one-out refits)."""

from __future__ import annotations

import numpy as np
import pytest

from gffsim.errors import InputError
from gffsim.identification.regression import least_squares
from gffsim.identification.stepwise import (
    partial_f,
    predicted_squared_error,
    press,
    squared_partial_correlation,
    stepwise_regression,
)

from .test_regression import PUBLISHED, twin_otter


def _sse(x, z):
    design = np.column_stack([x, np.ones(len(z))]) if x.size else np.ones((len(z), 1))
    theta = np.linalg.lstsq(design, z, rcond=None)[0]
    v = z - design @ theta
    return float(v @ v)


@pytest.fixture(scope="module")
def cm_candidates(validation_file):
    regressors, responses = twin_otter(validation_file("twin-otter/totter_lon_020213f1_018.mat"))
    alpha, qhat, elevator = regressors.T
    candidates = {
        "alpha_rad": alpha,
        "qhat": qhat,
        "elevator_rad": elevator,
        "alpha_rad*elevator_rad": alpha * elevator,
    }
    return candidates, responses


def test_twin_otter_cm_gets_the_model_of_sidpacs_demo(cm_candidates):
    candidates, responses = cm_candidates
    result = stepwise_regression(candidates, responses["Cm"])
    # SIDPAC totter_demo's swr session adds alpha, elevator, qhat, alpha*elevator,
    # then removes alpha*elevator, leaving [alpha, qhat, elevator, bias]
    assert result.selected == ("alpha_rad", "qhat", "elevator_rad")
    added = [step.name for step in result.steps if step.action == "add"]
    assert added[:3] == ["alpha_rad", "elevator_rad", "qhat"]
    # alpha*elevator does not earn its place: its partial F in the full model, by numpy, is
    # far below SIDPAC's cut-off of 20
    z = responses["Cm"]
    x4 = np.column_stack(list(candidates.values()))
    f_cross = (_sse(x4[:, :3], z) - _sse(x4, z)) / (_sse(x4, z) / (len(z) - 5))
    assert f_cross < 20.0
    assert result.chosen.partial_correlation_squared["alpha_rad*elevator_rad"] < 0.05
    for name, (value, std_error) in PUBLISHED["Cm"].items():
        got = result.parameters[name]
        assert abs(got.value - value) <= 0.2 * std_error
        assert got.std_error == pytest.approx(std_error, rel=0.05)


def test_twin_otter_cz_stepwise_also_reaches_the_readme_model(cm_candidates):
    # on the way, alpha*elevator enters and leaves again: the backward step at work
    candidates, responses = cm_candidates
    result = stepwise_regression(candidates, responses["CZ"])
    assert result.selected == ("alpha_rad", "qhat", "elevator_rad")
    assert [s.action for s in result.steps].count("remove") == 1
    assert min(step.pse for step in result.steps) == result.chosen.pse


def test_partial_f_and_partial_correlation_are_the_extra_sum_of_squares():
    rng = np.random.default_rng(9)
    n = 120
    x = rng.normal(size=(n, 3))
    z = x @ [1.0, 0.3, 0.0] + rng.normal(scale=0.5, size=n)
    fit = least_squares(x, z, names=["a", "b", "c"], colored=False)
    f = partial_f(fit)
    sse_full = _sse(x, z)
    for j, name in enumerate("abc"):
        without = np.delete(x, j, axis=1)
        extra = _sse(without, z) - sse_full
        assert f[name] == pytest.approx(extra / (sse_full / (n - 4)), rel=1e-9)
        # squared partial correlation of the left-out one given the others: the fraction of
        # what the others leave that it explains
        reduced = least_squares(without, z, names=["u", "v"], colored=False)
        design = np.column_stack([without, np.ones(n)])
        r2 = squared_partial_correlation(x[:, j], design, reduced.residuals)
        assert r2 == pytest.approx(extra / _sse(without, z), rel=1e-9)


def test_press_is_the_sum_of_leave_one_out_errors():
    rng = np.random.default_rng(1)
    n = 40
    x = rng.normal(size=(n, 2))
    z = x @ [2.0, -1.0] + 0.5 + rng.normal(scale=0.2, size=n)
    fit = least_squares(x, z, names=["a", "b"], colored=False)
    design = np.column_stack([x, np.ones(n)])
    brute = 0.0
    for i in range(n):  # SIDPAC press.m: refit without sample i, predict it
        keep = np.arange(n) != i
        theta = np.linalg.lstsq(design[keep], z[keep], rcond=None)[0]
        brute += float((z[i] - design[i] @ theta) ** 2)
    assert press(fit, design) == pytest.approx(brute, rel=1e-10)


def test_pse_by_hand_and_irrelevant_candidates_stay_out():
    rng = np.random.default_rng(21)
    n = 400
    a, b, c = rng.normal(size=(3, n))
    z = 2.0 * a - 1.0 * b + 0.3 + rng.normal(scale=0.2, size=n)
    result = stepwise_regression({"a": a, "b": b, "c": c, "a^2": a**2}, z)
    assert result.selected == ("a", "b")
    v = result.fit.residuals
    sigma2 = np.var(z, ddof=1) / 2
    assert result.sigma_max_squared == pytest.approx(sigma2)
    by_hand = v @ v / n + 2 * sigma2 * 3 / n
    assert result.chosen.pse == pytest.approx(by_hand, rel=1e-12)
    assert predicted_squared_error(v, 3, sigma2) == pytest.approx(by_hand, rel=1e-12)
    np.testing.assert_allclose(result.fit.slopes, [2.0, -1.0], atol=0.05)


@pytest.mark.parametrize(
    ("candidates", "kwargs", "words"),
    [
        ({}, {}, "at least one candidate"),
        ({"a": np.ones(5)}, {}, "shape"),
        ({"a": np.arange(20.0)}, {"f_in": 4.0, "f_out": 10.0}, "f_out <= f_in"),
        ({"a": np.r_[np.nan, np.arange(19.0)]}, {}, "NaN"),
    ],
)
def test_bad_input(candidates, kwargs, words):
    with pytest.raises(InputError, match=words):
        stepwise_regression(candidates, np.arange(20.0), **kwargs)
