"""Sensors: noise mean and standard deviation, delay, rate, quantisation and reproducibility
match their settings."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gffsim.errors import InputError
from gffsim.inputs import doublet
from gffsim.sensors import DEFAULT_SENSORS, Sensor, measured_name
from gffsim.simulate import simulate
from gffsim.vehicle import FlightTestSetup


def test_measured_names():
    assert measured_name("alpha_rad") == "alpha_meas_rad"
    assert measured_name("pitch_rate_radps") == "pitch_rate_meas_radps"
    assert measured_name("nz_g") == "nz_meas_g"
    assert {s.signal for s in DEFAULT_SENSORS} == {
        "airspeed_mps",
        "alpha_rad",
        "theta_rad",
        "pitch_rate_radps",
        "altitude_m",
        "nz_g",
    }


def test_noise_mean_and_standard_deviation(gff14, trim_40mps):
    sensor = Sensor(
        "theta_rad", noise_std=0.002, bias=0.01, rate_hz=50.0, resolution=0.0, delay_s=0.0
    )
    run = simulate(
        gff14.replace(sensors=(sensor,)),
        trim_40mps,
        600.0,
        rate_hz=50.0,
        setup=FlightTestSetup(sensors=True, seed=1),
    )
    error = run.extra["theta_meas_rad"] - run.theta_rad  # steady flight: theta is constant
    n = error.size  # 30,001 independent samples
    assert np.mean(error) == pytest.approx(0.01, abs=4 * 0.002 / math.sqrt(n))
    assert np.std(error) == pytest.approx(0.002, rel=4 / math.sqrt(2 * n))


def test_delay_rate_and_quantisation(gff14, trim_40mps):
    sensor = Sensor(
        "pitch_rate_radps", noise_std=0.0, bias=0.0, rate_hz=25.0, resolution=1e-3, delay_s=0.06
    )
    run = simulate(
        gff14.replace(sensors=(sensor,)),
        trim_40mps,
        6.0,
        elevator=doublet(math.radians(1.0), 1.0, 0.5),
        rate_hz=1000.0,
        setup=FlightTestSetup(sensors=True),
    )
    t, q, measured = run.time_s, run.pitch_rate_radps, run.extra["pitch_rate_meas_radps"]
    # each output time sees the sample taken at floor(25 t) / 25, of the signal 60 ms earlier,
    # rounded to 1e-3 rad/s
    sample_time = np.floor(t * 25.0 + 1e-9) / 25.0
    seen = np.interp(np.maximum(sample_time - 0.06, 0.0), t, q)
    np.testing.assert_allclose(measured, 1e-3 * np.round(seen / 1e-3), atol=1e-12)
    assert np.unique(measured[t < 1.0]).size == 1  # steady before the input
    changes = t[1:][np.diff(measured) != 0]
    assert np.allclose(np.round(changes * 25.0), changes * 25.0, atol=1e-6)  # on the 25 Hz grid
    assert changes[0] >= 1.0 + 0.06  # nothing moves before input + delay


def test_pitot_and_vane_see_the_air_relative_flow(gff14, trim_40mps):
    perfect = tuple(Sensor(s, 0.0, 0.0, 100.0, 0.0, 0.0) for s in ("airspeed_mps", "alpha_rad"))
    run = simulate(
        gff14.replace(sensors=perfect),
        trim_40mps,
        5.0,
        setup=FlightTestSetup(turbulence="light", sensors=True, seed=3),
    )
    np.testing.assert_allclose(run.extra["alpha_meas_rad"], run.extra["air_alpha_rad"], atol=0)
    np.testing.assert_allclose(
        run.extra["airspeed_meas_mps"], run.extra["air_airspeed_mps"], atol=0
    )


def test_same_seed_same_noise(gff14, trim_40mps):
    def run(seed):
        setup = FlightTestSetup(sensors=True, seed=seed)  # gff14 has none: the default suite
        return simulate(gff14, trim_40mps, 5.0, setup=setup).extra["alpha_meas_rad"]

    np.testing.assert_array_equal(run(11), run(11))
    assert np.any(run(11) != run(12))


def test_bad_sensor():
    with pytest.raises(InputError, match="rate > 0"):
        Sensor("alpha_rad", 0.1, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(InputError, match="must be one of"):
        Sensor("beta_rad", 0.1, 0.0, 10.0, 0.0, 0.0)


def test_a_sensor_refuses_an_unbounded_sample_count():
    from gffsim.sensors import MAX_SENSOR_SAMPLES

    fast = Sensor("nz_g", noise_std=0.0, bias=0.0, rate_hz=1e9, resolution=0.0, delay_s=0.0)
    # 2 s at 1e9 Hz is 2e9 samples (this allocated 15 GiB); refused before any allocation
    with pytest.raises(InputError, match=r"sensor nz_g: rate_hz = 1e\+09 Hz over 2 s gives 2e\+09"):
        fast.measure(np.zeros_like, np.array([0.0, 2.0]), np.random.default_rng(0))
    assert MAX_SENSOR_SAMPLES == 20_000_000
