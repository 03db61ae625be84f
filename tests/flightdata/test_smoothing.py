"""smoothed_derivative against SIDPAC deriv.m's published weights and closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from gffsim.errors import InputError
from gffsim.flightdata.smoothing import smoothed_derivative


def sidpac_deriv(z: np.ndarray, dt: float) -> np.ndarray:
    """SIDPAC deriv.m (E. A. Morelli, 1996): the weights of its local quadratic fit over five
    points, written out as that file gives them (interior and the two samples at each end)."""
    n = z.size
    zd = np.empty(n)
    zd[0] = (-54 * z[0] + 13 * z[1] + 40 * z[2] + 27 * z[3] - 26 * z[4]) / (70 * dt)
    zd[1] = (-34 * z[0] + 3 * z[1] + 20 * z[2] + 17 * z[3] - 6 * z[4]) / (70 * dt)
    zd[2 : n - 2] = (-2 * z[: n - 4] - z[1 : n - 3] + z[3 : n - 1] + 2 * z[4:]) / (10 * dt)
    zd[n - 2] = (34 * z[n - 1] - 3 * z[n - 2] - 20 * z[n - 3] - 17 * z[n - 4] + 6 * z[n - 5]) / (
        70 * dt
    )
    zd[n - 1] = (54 * z[n - 1] - 13 * z[n - 2] - 40 * z[n - 3] - 27 * z[n - 4] + 26 * z[n - 5]) / (
        70 * dt
    )
    return zd


def test_defaults_are_sidpac_deriv_including_the_ends() -> None:
    rng = np.random.default_rng(4)
    z = np.cumsum(rng.normal(size=200))
    np.testing.assert_allclose(smoothed_derivative(z, 0.02), sidpac_deriv(z, 0.02), atol=1e-10)


def test_quadratic_is_differentiated_exactly() -> None:
    t = np.arange(0.0, 2.0, 0.01)
    x = 3.0 - 2.0 * t + 0.7 * t**2
    for window, order in [(5, 2), (21, 2), (31, 3)]:
        d = smoothed_derivative(x, 0.01, window=window, polyorder=order)
        np.testing.assert_allclose(d, -2.0 + 1.4 * t, atol=1e-10)


def test_sine_error_matches_the_five_point_closed_form() -> None:
    """The interior weights (-2,-1,0,1,2)/(10 dt) applied to sin(w t) give exactly
    cos(w t) (2 sin(2 w dt) + sin(w dt)) / (5 dt)."""
    dt, w = 0.01, 2 * np.pi * 3.0
    t = np.arange(0.0, 3.0, dt)
    d = smoothed_derivative(np.sin(w * t), dt)
    gain = (2 * np.sin(2 * w * dt) + np.sin(w * dt)) / (5 * dt)
    np.testing.assert_allclose(d[2:-2], gain * np.cos(w * t[2:-2]), atol=1e-9)
    # the low-pass it is: 1 - (17/30) x^2 + (13/120) x^4, x = w dt (Taylor series of the gain)
    x = w * dt
    assert gain / w == pytest.approx(1 - 17 / 30 * x**2 + 13 / 120 * x**4, rel=1e-5)


def test_gaps_are_not_bridged() -> None:
    dt = 0.1
    x = np.arange(30, dtype=float) ** 2 * dt**2  # x = t^2, dx/dt = 2 t
    x[10:14] = np.nan
    x[20] = np.nan  # a one-sample gap
    d = smoothed_derivative(x, dt)
    t = np.arange(30) * dt
    good = np.isfinite(x)
    np.testing.assert_allclose(d[good], 2 * t[good], atol=1e-12)  # exact on each stretch
    assert np.all(np.isnan(d[~good]))
    # a stretch shorter than the window, and one of two samples
    y = np.array([0.0, 1.0, np.nan, 2.0, 4.0, 6.0, np.nan, 5.0])
    d = smoothed_derivative(y, 1.0)
    np.testing.assert_allclose(d[[0, 1, 3, 4, 5]], [1.0, 1.0, 2.0, 2.0, 2.0])
    assert np.isnan(d[7]) and np.isnan(d[2])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"dt_s": 0.0}, "dt_s must be a positive time"),
        ({"dt_s": 0.1, "window": 4}, "window must be an odd count"),
        ({"dt_s": 0.1, "window": 1}, "window must be an odd count"),
        ({"dt_s": 0.1, "polyorder": 5}, "polyorder must be 1-5 and below the window"),
        ({"dt_s": 0.1, "polyorder": 0}, "polyorder must be"),
    ],
)
def test_bad_arguments(kwargs, message) -> None:
    with pytest.raises(InputError, match=message):
        smoothed_derivative(np.zeros(10), **kwargs)
    with pytest.raises(InputError, match="one-dimensional"):
        smoothed_derivative(np.zeros((3, 3)), 0.1)
