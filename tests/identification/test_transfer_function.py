"""Transfer-function fit: the Twin Otter's published q/elevator, and a known linear system."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from gffsim.errors import InputError, NoSolutionError
from gffsim.identification.transfer_function import fit_transfer_function

# SIDPAC tfest on maneuver 018, 0.3-1.3 Hz (validation README): deg/s per deg
PUBLISHED_NUMERATOR = np.array([-11.496, -24.989])
PUBLISHED_DENOMINATOR = np.array([1.0, 4.9059, 16.705])


def test_twin_otter_q_over_elevator(validation_file: Callable[[str], Path]) -> None:
    from scipy.io import loadmat

    data = loadmat(validation_file("twin-otter/totter_lon_020213f1_018.mat"))
    fdata, dt = data["fdata"], float(data["dt"][0, 0])
    elevator_deg, q_degps = fdata[:, 13], fdata[:, 5]  # MATLAB columns 14 and 6
    fit = fit_transfer_function(elevator_deg, q_degps, dt, band_hz=(0.3, 1.3))
    assert fit.frequencies_hz.size == 101  # SIDPAC's grid 0.30:0.01:1.30 Hz
    # within 3 % in every coefficient (the evidence asked for); in fact to the printed digits
    assert np.allclose(fit.numerator, PUBLISHED_NUMERATOR, rtol=0.03, atol=0)
    assert np.allclose(fit.denominator, PUBLISHED_DENOMINATOR, rtol=0.03, atol=0)
    assert np.allclose(fit.numerator, PUBLISHED_NUMERATOR, rtol=2e-4, atol=0)
    assert np.allclose(fit.denominator, PUBLISHED_DENOMINATOR, rtol=2e-4, atol=0)
    assert fit.wn_radps == pytest.approx(4.087, abs=1e-3)  # README: 4.09 rad/s
    assert fit.zeta == pytest.approx(0.600, abs=1e-3)
    # the same ratio in rad/s per rad
    radians = fit_transfer_function(np.radians(elevator_deg), np.radians(q_degps), dt)
    assert np.allclose(radians.denominator, fit.denominator, rtol=1e-12)
    summary = fit.summary()
    assert summary["denominator"][0] == 1.0 and len(summary["numerator"]) == 2


def _second_order_response(dt: float = 0.01, duration_s: float = 20.0) -> tuple:
    """q/de = (b1 s + b0) / (s^2 + a1 s + a0) flown by scipy's lsim on a frequency sweep."""
    num, den = [-8.0, -20.0], [1.0, 3.0, 25.0]
    t = np.arange(round(duration_s / dt) + 1) * dt
    rng = np.random.default_rng(7)
    u = sum(np.sin(2 * np.pi * f * t + rng.uniform(0, 2 * np.pi)) for f in np.arange(0.1, 3.0, 0.1))
    u *= np.sin(np.pi * t / duration_s) ** 2  # zero at both ends
    _, y, _ = signal.lsim((num, den), u, t)
    return u, y, dt, num, den


def test_recovers_a_known_second_order_system() -> None:
    """A linear system simulated by scipy (a second method): coefficients to 0.5 %."""
    u, y, dt, num, den = _second_order_response()
    fit = fit_transfer_function(u, y, dt, band_hz=(0.1, 2.5), frequency_step_hz=0.02)
    assert np.allclose(fit.numerator, num, rtol=5e-3)
    assert np.allclose(fit.denominator, den, rtol=5e-3)
    assert fit.wn_radps == pytest.approx(5.0, rel=2e-3)
    assert fit.zeta == pytest.approx(0.3, rel=5e-3)
    model = fit.response(fit.frequencies_hz)
    assert np.max(np.abs(model - fit.fitted)) < 1e-12
    assert np.median(np.abs(fit.measured / model - 1)) < 0.01


def test_standard_errors_cover_noise() -> None:
    """With noise on z, the errors are a fraction of the coefficients and grow with the noise."""
    u, y, dt, _, den = _second_order_response()
    rng = np.random.default_rng(3)
    errs = []
    for level in (0.01, 0.04):
        noisy = y + level * np.std(y) * rng.standard_normal(y.size)
        fit = fit_transfer_function(u, noisy, dt, band_hz=(0.1, 2.5), frequency_step_hz=0.05)
        errs.append(fit.denominator_std_error[2])
        assert abs(fit.denominator[2] - den[2]) < 10 * fit.denominator_std_error[2] + 0.05
    assert errs[1] > 2 * errs[0]


def test_bad_arguments() -> None:
    u, y, dt, *_ = _second_order_response()
    with pytest.raises(InputError, match="Nyquist"):
        fit_transfer_function(u, y, dt, band_hz=(0.3, 60.0))
    with pytest.raises(InputError, match="denominator"):
        fit_transfer_function(u, y, dt, numerator_order=3, denominator_order=2)
    with pytest.raises(InputError, match="too few"):
        fit_transfer_function(u, y, dt, band_hz=(0.3, 0.32))
    with pytest.raises(InputError, match="differ in length"):
        fit_transfer_function(u[:-1], y, dt)
    with pytest.raises(NoSolutionError, match="power"):
        fit_transfer_function(np.zeros_like(u), y, dt)
