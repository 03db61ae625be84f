"""The elevator servo meets its position and rate limits exactly; its step response follows the
closed form of a rate-limited first-order lag."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gffsim.actuators import Actuator
from gffsim.errors import InputError
from gffsim.inputs import doublet, step
from gffsim.simulate import simulate
from gffsim.vehicle import FlightTestSetup

DEG = math.pi / 180


@pytest.fixture(scope="module")
def servo(gff14):
    return gff14.actuator


@pytest.fixture(scope="module")
def agile(gff14):
    """The GFF with its alpha stop events out of the way: these inputs are violent."""
    return gff14.replace(alpha_min_rad=-1.5, alpha_max_rad=1.5)


def test_gff14_servo_values(gff14, servo):
    assert servo.time_constant_s == 0.05
    assert servo.rate_limit_radps == pytest.approx(300 * DEG)
    # the position limits are the aircraft's ([controls]); the servo holds none of its own
    assert (gff14.elevator_min_rad, gff14.elevator_max_rad) == pytest.approx((-25 * DEG, 25 * DEG))
    assert not hasattr(servo, "min_rad") and not hasattr(servo, "max_rad")
    # by hand: a command of 1 rad from 0 with limits +-0.1 rad targets 0.1 rad: 0.1 / 0.05 = 2
    # rad/s, inside the 5.24 rad/s rate limit; -1 rad targets -0.1 rad
    assert servo.rate_radps(0.0, 1.0, -0.1, 0.1) == pytest.approx(2.0)
    assert servo.rate_radps(0.0, -1.0, -0.1, 0.1) == pytest.approx(-2.0)
    # 0.5 rad away with limits +-1 rad asks 10 rad/s: clipped to 300 deg/s
    assert servo.rate_radps(0.0, 0.5, -1.0, 1.0) == pytest.approx(300 * DEG)


def test_large_doublet_stays_inside_position_and_rate_limits(agile, trim_40mps, servo):
    # +-40 deg about a +7.9 deg trim: the command goes far beyond both limits
    command = doublet(40 * DEG, 1.0, 0.5)
    flight = {"elevator": command, "rate_hz": 2000.0, "setup": FlightTestSetup(actuator=True)}
    run = simulate(agile, trim_40mps, 2.5, **flight)
    assert run.completed
    surface = run.elevator_rad
    assert surface.max() <= 25 * DEG + 1e-9 and surface.min() >= -25 * DEG - 1e-9
    assert surface.max() > 24.9 * DEG and surface.min() < -24.9 * DEG  # it does get there
    rate = np.diff(surface) / np.diff(run.time_s)
    # samples between the 1 ms steps come from RK4's third-order continuous extension, which
    # rounds the rate limit's corners: up to 6e-4 over it there (the adaptive method: 3e-14)
    assert np.abs(rate).max() <= 300 * DEG * (1 + 1e-3)
    assert np.abs(rate).max() >= 299.9 * DEG  # and moves at the limit
    assert run.extra["elevator_cmd_rad"].max() == pytest.approx(trim_40mps.elevator_rad + 40 * DEG)
    # the fixed step resolves the kinks: alpha within 1e-6 rad of the adaptive method
    reference = simulate(agile, trim_40mps, 2.5, **flight, rtol=1e-12, atol=1e-14)
    assert np.abs(run.alpha_rad - reference.alpha_rad).max() < 1e-6


def test_step_response_is_a_ramp_then_a_lag(agile, trim_40mps, servo):
    # step of -5 deg: rate-limited while (target - delta)/tau > rate, i.e. until 15 deg from the
    # target, which a 5 deg step never is, so it is a pure lag: delta = target + 5 deg e^(-t/tau)
    small = simulate(
        agile,
        trim_40mps,
        1.0,
        elevator=step(-5 * DEG, 0.2),
        rate_hz=1000.0,
        setup=FlightTestSetup(actuator=True),
    )
    t = small.time_s
    target = trim_40mps.elevator_rad - 5 * DEG
    lag = target + 5 * DEG * np.exp(-(t - 0.2) / 0.05)
    after = t >= 0.2
    np.testing.assert_allclose(small.elevator_rad[after], lag[after], atol=1e-8)
    # step of -40 deg, saturated at the -25 deg limit 32.9 deg away: ramp at 300 deg/s for
    # (32.91 - 15) / 300 s, then the lag over the last 15 deg
    start = trim_40mps.elevator_rad
    run = simulate(
        agile,
        trim_40mps,
        1.0,
        elevator=step(-40 * DEG, 0.2),
        rate_hz=1000.0,
        setup=FlightTestSetup(actuator=True),
    )
    t = run.time_s
    distance = start + 25 * DEG
    t_ramp = (distance - 300 * DEG * 0.05) / (300 * DEG)
    ramp = (t >= 0.2) & (t <= 0.2 + t_ramp)
    np.testing.assert_allclose(
        run.elevator_rad[ramp], start - 300 * DEG * (t[ramp] - 0.2), atol=1e-8
    )
    tail = t > 0.2 + t_ramp
    expected = -25 * DEG + 15 * DEG * np.exp(-(t[tail] - 0.2 - t_ramp) / 0.05)
    # the ramp ends between two fixed steps: RK4 steps over that corner to within 7e-7 rad
    # (the adaptive method, which finds it, to 1e-8)
    np.testing.assert_allclose(run.elevator_rad[tail], expected, atol=1e-6)


def test_the_servo_stops_at_the_aircraft_limits_when_they_change(agile, trim_40mps):
    # the aircraft owns the limits: narrowed to +-10 deg, a -40 deg step stops at -10 deg
    narrow = agile.replace(elevator_min_rad=-10 * DEG, elevator_max_rad=10 * DEG)
    run = simulate(
        narrow,
        trim_40mps,
        1.0,
        elevator=step(-40 * DEG, 0.2),
        rate_hz=1000.0,
        setup=FlightTestSetup(actuator=True),
    )
    # the target is the -10 deg limit, not the -25 deg of the servo's model file: ramp at
    # 300 deg/s until 15 deg from it, then the lag, as in the closed form above
    start = trim_40mps.elevator_rad
    t = run.time_s
    t_ramp = (start + 10 * DEG - 300 * DEG * 0.05) / (300 * DEG)
    assert t_ramp > 0  # the step does ramp first
    ramp = (t >= 0.2) & (t <= 0.2 + t_ramp)
    np.testing.assert_allclose(
        run.elevator_rad[ramp], start - 300 * DEG * (t[ramp] - 0.2), atol=1e-8
    )
    tail = t > 0.2 + t_ramp
    expected = -10 * DEG + 15 * DEG * np.exp(-(t[tail] - 0.2 - t_ramp) / 0.05)
    np.testing.assert_allclose(run.elevator_rad[tail], expected, atol=1e-6)  # as above
    assert run.elevator_rad.min() >= -10 * DEG - 1e-9


def test_bad_servo():
    with pytest.raises(InputError, match="positive"):
        Actuator(0.0, 1.0)
    with pytest.raises(InputError, match="finite"):
        Actuator(math.nan, 1.0)
    with pytest.raises(TypeError):  # the position limits are the aircraft's now
        Actuator(0.05, 1.0, -0.4, 0.4)  # type: ignore[call-arg]
