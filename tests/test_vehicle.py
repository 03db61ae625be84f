"""The composed flight-test vehicle: with everything off it is the core simulator exactly; the
load factor against a hand calculation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gffsim.dynamics import normal_load_factor
from gffsim.inputs import doublet, step
from gffsim.simulate import simulate
from gffsim.vehicle import FlightTestSetup, VehicleLayout

DOUBLET = doublet(math.radians(1.0), 1.0, 0.5)


def test_all_options_off_equal_the_core_simulator(gff14, trim_40mps):
    core = simulate(gff14, trim_40mps, 30.0, elevator=DOUBLET)
    off = simulate(gff14, trim_40mps, 30.0, elevator=DOUBLET, setup=FlightTestSetup(seed=5))
    np.testing.assert_allclose(off.table(), core.table(), rtol=0, atol=1e-12)
    assert off.columns == core.columns


def test_servo_and_engine_at_trim_change_nothing_in_steady_flight(gff14, trim_40mps):
    # starting in trim with the servo at the trim elevator and the spool at the trim thrust,
    # and no input, the composed vehicle stays at trim; the throttle map's round-off (one ulp of
    # thrust) leaves only integrator-level noise, well inside rtol = 1e-9 of each state
    setup = FlightTestSetup(engine=True, actuator=True)
    run = simulate(gff14, trim_40mps, 20.0, setup=setup)
    drift = np.abs(run.states - trim_40mps.state)
    drift[:, 5] = np.abs(run.distance_m - 40.0 * run.time_s)
    assert drift.max() < 1e-6
    assert np.abs(run.thrust_N - trim_40mps.thrust_N).max() < 1e-8
    assert VehicleLayout.of(setup).names[-2:] == ("elevator_rad", "thrust_N")


def test_a_servo_lags_the_core_response(gff14, trim_40mps):
    core = simulate(gff14, trim_40mps, 5.0, elevator=DOUBLET)
    servo = simulate(gff14, trim_40mps, 5.0, elevator=DOUBLET, setup=FlightTestSetup(actuator=True))
    # the pitch-rate peak comes later and lower behind a 0.05 s lag
    k_core, k_servo = np.argmin(core.pitch_rate_radps), np.argmin(servo.pitch_rate_radps)
    assert servo.time_s[k_servo] > core.time_s[k_core]
    assert abs(servo.pitch_rate_radps[k_servo]) < abs(core.pitch_rate_radps[k_core])


def test_load_factor_in_level_trim_is_cos_alpha(gff14, trim_40mps):
    # body-z specific force in level trim: (L cos a + D sin a)/W = cos a (force balance)
    nz = normal_load_factor(trim_40mps.state, trim_40mps.inputs, gff14)
    assert float(nz) == pytest.approx(math.cos(trim_40mps.alpha_rad), rel=1e-12)
    run = simulate(gff14, trim_40mps, 3.0, elevator=step(math.radians(-0.5), 0.5))
    assert run.extra["nz_g"][0] == pytest.approx(math.cos(trim_40mps.alpha_rad), rel=1e-12)
    assert run.extra["nz_g"].max() > 1.2  # a pull-up loads the aircraft


def test_the_setup_switches_the_aircraft_hardware_on_and_refuses_hardware_of_its_own(gff14):
    from gffsim.errors import InputError
    from gffsim.sensors import DEFAULT_SENSORS

    for keyword, value in (
        ("engine", gff14.engine),
        ("actuator", gff14.actuator),
        ("sensors", DEFAULT_SENSORS),
    ):
        with pytest.raises(InputError, match=rf"^FlightTestSetup: {keyword} takes True or False"):
            FlightTestSetup(**{keyword: value})
        with pytest.raises(InputError, match=rf"aircraft\.replace\({keyword}=\.\.\.\)"):
            FlightTestSetup(**{keyword: value})
    with pytest.raises(InputError, match="burn_fuel needs engine=True"):
        FlightTestSetup(burn_fuel=True)
    everything = FlightTestSetup(engine=True, actuator=True, sensors=True)
    parts = everything.subsystems(gff14)
    assert parts.engine == gff14.engine and parts.actuator is gff14.actuator
    # gff14's model file has no [sensors.*] tables: the default suite measures
    assert gff14.sensors == () and parts.sensors == DEFAULT_SENSORS
    own = gff14.replace(sensors=DEFAULT_SENSORS[:1])
    assert everything.subsystems(own).sensors == DEFAULT_SENSORS[:1]
    assert FlightTestSetup().subsystems(gff14) == type(parts)(None, None, ())
    with pytest.raises(InputError, match=r"^engine: aircraft 'bare' has no engine model"):
        FlightTestSetup(engine=True).subsystems(gff14.replace(name="bare", engine=None))
    with pytest.raises(InputError, match=r"^actuator: aircraft 'bare' has no elevator servo"):
        FlightTestSetup(actuator=True).subsystems(gff14.replace(name="bare", actuator=None))


def test_the_engine_flown_is_the_aircraft_own(gff14, trim_40mps):
    # a slower spool on the aircraft (tau_up 2.4 s, not the file's 1.2 s) is the one that flies:
    # T(t) = 160 - (160 - T0) exp(-(t - 1) / 2.4) after a full-throttle step at 1 s, by hand
    import dataclasses

    slow = gff14.replace(engine=dataclasses.replace(gff14.engine, spool_up_time_constant_s=2.4))
    run = simulate(
        slow, trim_40mps, 4.0, throttle_increment=step(1.0, 1.0), setup=FlightTestSetup(engine=True)
    )
    t, t0 = run.time_s, trim_40mps.thrust_N
    expected = np.where(t < 1.0, t0, 160.0 - (160.0 - t0) * np.exp(-(t - 1.0) / 2.4))
    np.testing.assert_allclose(run.thrust_N, expected, atol=1e-6)
