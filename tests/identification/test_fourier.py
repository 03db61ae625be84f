"""Finite Fourier transform: chirp-z against the direct sum, both against a closed form."""

from __future__ import annotations

import numpy as np
import pytest

from gffsim.errors import InputError
from gffsim.identification.fourier import (
    finite_fourier_transform,
    frequency_grid_hz,
    remove_endpoint_line,
)

T_S = 8.0
OMEGA1 = 2 * np.pi * 0.7  # the sinusoid: not a harmonic of 1/T, so its ends do not match
PHASE = 0.3


def _exact(omega: np.ndarray) -> np.ndarray:
    """Integral over [0, T] of cos(w1 t + phi) exp(-j w t) dt, by hand."""

    def part(k: np.ndarray) -> np.ndarray:  # integral of exp(j k t) over [0, T]
        return (np.exp(1j * k * T_S) - 1) / (1j * k)

    return 0.5 * (
        np.exp(1j * PHASE) * part(OMEGA1 - omega) + np.exp(-1j * PHASE) * part(-(OMEGA1 + omega))
    )


def _record(dt_s: float) -> np.ndarray:
    t = np.arange(round(T_S / dt_s) + 1) * dt_s
    return np.cos(OMEGA1 * t + PHASE)


FREQUENCIES_HZ = 0.05 + 0.049 * np.arange(60)  # uniform, 0.05 to 2.94 Hz, not on 0.7 Hz


def test_chirp_z_equals_the_direct_sum() -> None:
    x = np.column_stack((_record(0.02), np.sin(np.arange(401) * 0.05)))
    for correction in (True, False):
        fast = finite_fourier_transform(x, 0.02, FREQUENCIES_HZ, endpoint_correction=correction)
        slow = finite_fourier_transform(
            x, 0.02, FREQUENCIES_HZ, method="direct", endpoint_correction=correction
        )
        assert fast.shape == (60, 2)
        assert np.max(np.abs(fast - slow)) < 1e-11 * np.max(np.abs(slow))


def test_direct_sum_is_numpys_fft_on_the_harmonics() -> None:
    """At the harmonics k / (N dt) the plain sum is numpy's FFT (a second method)."""
    x = _record(0.02)[:-1]  # 400 samples
    k = np.arange(1, 40)
    f = k / (400 * 0.02)
    ours = finite_fourier_transform(x, 0.02, f, method="direct", endpoint_correction=False)
    assert np.allclose(ours, 0.02 * np.fft.fft(x)[k], rtol=0, atol=1e-12)


def test_against_the_closed_form_of_a_sinusoid() -> None:
    exact = _exact(2 * np.pi * FREQUENCIES_HZ)
    peak = np.max(np.abs(exact))
    errors = {}
    for dt in (0.02, 0.01):
        for method in ("chirp-z", "direct"):
            got = finite_fourier_transform(_record(dt), dt, FREQUENCIES_HZ, method=method)
            errors[dt, method] = np.max(np.abs(got - exact)) / peak
        euler = finite_fourier_transform(_record(dt), dt, FREQUENCIES_HZ, endpoint_correction=False)
        errors[dt, "euler"] = np.max(np.abs(euler - exact)) / peak
    # cubic endpoint correction: 1e-6 at 50 Hz, fourth order (16x per halving)
    assert errors[0.02, "chirp-z"] < 2e-6 and errors[0.02, "direct"] < 2e-6
    assert 12 < errors[0.02, "chirp-z"] / errors[0.01, "chirp-z"] < 20
    # the plain sum is the rectangle rule on a record with unmatched ends: first order
    assert errors[0.02, "euler"] > 1e-3
    assert 1.8 < errors[0.02, "euler"] / errors[0.01, "euler"] < 2.2


def test_small_theta_series_join_the_closed_form_weights() -> None:
    """Below omega dt = 0.1 the weights come from their series: no jump across the switch."""
    dt = 0.02
    f_switch = 0.1 / (2 * np.pi * dt)
    f = f_switch * np.array([0.999999, 1.000001])
    x = _record(dt)
    got = finite_fourier_transform(x, dt, f, method="direct")
    exact = _exact(2 * np.pi * f)
    assert np.max(np.abs(got - exact)) < 2e-6 * np.max(np.abs(exact))


def test_start_time_turns_the_phase() -> None:
    x = _record(0.02)
    a = finite_fourier_transform(x, 0.02, [0.5], start_s=0.0)
    b = finite_fourier_transform(x, 0.02, [0.5], start_s=2.0)
    assert b[0] == pytest.approx(a[0] * np.exp(-1j * 2 * np.pi * 0.5 * 2.0), rel=1e-12)


def test_remove_endpoint_line() -> None:
    x = np.array([1.0, 5.0, 2.0, 7.0])
    assert np.allclose(remove_endpoint_line(x), [0.0, 2.0, -3.0, 0.0])
    two = remove_endpoint_line(np.column_stack((x, 2 * x)))
    assert np.allclose(two[:, 1], 2 * two[:, 0])


def test_frequency_grid() -> None:
    f = frequency_grid_hz(0.3, 1.3, 0.01)
    assert f.size == 101 and f[0] == 0.3 and f[-1] == pytest.approx(1.3, abs=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"frequencies_hz": [30.0]}, "Nyquist"),
        ({"frequencies_hz": [-1.0]}, "Nyquist"),
        ({"frequencies_hz": [0.1, 0.2, 0.4]}, "uniformly spaced"),
        ({"method": "fft"}, "one of"),
        ({"dt_s": 0.0}, "positive"),
    ],
)
def test_bad_arguments_are_named(kwargs: dict, words: str) -> None:
    args = {"x": _record(0.02), "dt_s": 0.02, "frequencies_hz": [0.5]} | kwargs
    with pytest.raises(InputError, match=words):
        finite_fourier_transform(**args)


def test_non_finite_samples_are_refused() -> None:
    x = _record(0.02)
    x[3] = np.nan
    with pytest.raises(InputError, match="not finite"):
        finite_fourier_transform(x, 0.02, [0.5])
