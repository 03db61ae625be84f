"""Frequency-domain equation error: recovers gffsim's linear model (gffsim.analysis.linearize)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from gffsim.aircraft import load_aircraft
from gffsim.analysis.linearize import linearize
from gffsim.errors import InputError
from gffsim.flightdata.data import FlightData
from gffsim.identification.frequency_regression import fit_short_period, fit_state_equations
from gffsim.inputs import Sampled
from gffsim.simulate import simulate
from gffsim.trim import trim

DT_S, T_S = 0.01, 20.0
FULL = ("airspeed_mps", "alpha_rad", "theta_rad", "pitch_rate_radps", "elevator_rad")


@pytest.fixture(scope="module")
def model():
    aircraft = load_aircraft("gff14")
    start = trim(aircraft, 40.0, 100.0)
    return aircraft, start, linearize(aircraft, start)


def _sum_of_sines(amplitude_rad: float) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(round(T_S / DT_S)) * DT_S
    rng = np.random.default_rng(1)
    u = sum(np.cos(2 * np.pi * k / T_S * t + rng.uniform(0, 2 * np.pi)) for k in range(2, 40))
    u = u * np.sin(np.pi * t / T_S) ** 2
    return t, amplitude_rad * u / np.max(np.abs(u))


def _expected(lin, state: str, regressors: tuple[str, ...]) -> np.ndarray:
    i = lin.index(state)
    return np.array(
        [lin.A[i, lin.index(r)] if r in lin.state_names else lin.B[i, 0] for r in regressors]
    )


def test_recovers_linearize_from_the_nonlinear_simulation(model) -> None:
    """gffsim's nonlinear flight (0.1 deg multisine) against the Jacobian of linearize."""
    aircraft, start, lin = model
    t, u = _sum_of_sines(np.radians(0.1))
    run = simulate(aircraft, start, T_S, elevator=Sampled(t, u, "linear"), rate_hz=1 / DT_S)
    signals = {name: run.states[:, lin.index(name)] for name in FULL[:-1]}
    signals["elevator_rad"] = run.inputs[:, 0]
    fit = fit_state_equations(signals, DT_S, regressors=FULL, band_hz=(0.1, 2.0))
    for state in ("alpha_rad", "pitch_rate_radps"):
        expected = _expected(lin, state, FULL)
        got = np.array([fit.equations[state].parameters[r].value for r in FULL])
        big = np.abs(expected) > 1e-3
        # every sizeable derivative within 1.5 % (the airspeed term: 1 %), those of alpha,
        # q and the elevator within 0.5 %; the rest (0 in A) near 0
        assert np.allclose(got[big], expected[big], rtol=1.5e-2), (state, got, expected)
        assert np.allclose(got[1:][big[1:]], expected[1:][big[1:]], rtol=5e-3)
        assert np.all(np.abs(got[~big]) < 5e-3)
    assert fit.B.shape == (2, 1) and fit.A.shape == (2, 4)
    assert fit.B[1, 0] == pytest.approx(lin.B[lin.index("pitch_rate_radps"), 0], rel=5e-3)


def test_short_period_of_a_linear_model_from_flight_data(model) -> None:
    """The 2-state short period flown by scipy's lsim: the coefficients to 0.4 %.

    lsim holds the input linear between samples, the transform interpolates it as a cubic: at
    2 Hz and 100 Hz that differs by about (omega dt)^2 / 12 = 1.3e-3, the size of the error.
    """
    _, _, lin = model
    short = lin.truncate(("alpha_rad", "pitch_rate_radps"))
    a, b = short.A, short.B[:, :1]
    t, u = _sum_of_sines(np.radians(1.0))
    _, _, x = signal.lsim((a, b, np.eye(2), np.zeros((2, 1))), u, t)
    data = FlightData(
        time_s=t,
        channels={"alpha_rad": x[:, 0], "pitch_rate_radps": x[:, 1], "elevator_rad": u},
        units={"alpha_rad": "rad", "pitch_rate_radps": "rad/s", "elevator_rad": "rad"},
    )
    fit = fit_short_period(data, band_hz=(0.1, 2.5))
    assert np.allclose(fit.A, a, rtol=4e-3, atol=1e-4)
    assert np.allclose(fit.B, b, rtol=4e-3, atol=1e-4)
    assert np.all(fit.A_std_error > 0)
    # a record that starts off trim: the bias term takes the constant, the slopes stay
    offset = {k: v + 0.01 for k, v in data.channels.items()}
    again = fit_state_equations(offset, DT_S, band_hz=(0.1, 2.5))
    assert np.allclose(again.A, fit.A, rtol=1e-9, atol=1e-12)
    summary = fit.summary()
    assert set(summary) == {"alpha_rad", "pitch_rate_radps"}


def test_missing_channel_and_gaps_are_named() -> None:
    _, u = _sum_of_sines(0.01)
    with pytest.raises(InputError, match="pitch_rate_radps"):
        fit_state_equations({"alpha_rad": u, "elevator_rad": u}, DT_S)
    bad = u.copy()
    bad[10] = np.nan
    with pytest.raises(InputError, match="not finite"):
        fit_state_equations({"alpha_rad": bad, "pitch_rate_radps": u, "elevator_rad": u}, DT_S)
    with pytest.raises(InputError, match="Nyquist"):
        fit_state_equations(
            {"alpha_rad": u, "pitch_rate_radps": u, "elevator_rad": u}, DT_S, band_hz=(1, 80)
        )
