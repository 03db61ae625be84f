"""The JetCat-class engine: throttle map, spool step responses against the first-order closed
form, the rate limit, and fuel flow; in isolation and inside the simulation."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from gffsim.errors import InputError
from gffsim.inputs import step
from gffsim.propulsion import Engine
from gffsim.simulate import simulate
from gffsim.vehicle import FlightTestSetup


@pytest.fixture(scope="module")
def p160(gff14):
    return gff14.engine


def spool(engine, thrust0, throttle, times, idle_N=7.0, max_N=160.0):
    sol = solve_ivp(
        lambda t, y: engine.thrust_rate_Nps(y, throttle, idle_N, max_N),
        (0, times[-1]),
        [thrust0],
        rtol=1e-11,
        atol=1e-11,
        dense_output=True,
    )
    return sol.sol(times)[0]


def test_the_gff14_engine_is_the_documented_jetcat(gff14, p160):
    # the thrust limits are the aircraft's ([propulsion]); the engine holds none of its own
    assert (gff14.thrust_idle_N, gff14.thrust_max_N) == (7.0, 160.0)
    assert not hasattr(p160, "thrust_max_N") and not hasattr(p160, "thrust_idle_N")
    assert p160.fuel_flow_idle_kgps == pytest.approx(0.096 / 60)
    assert p160.fuel_flow_max_kgps == pytest.approx(0.468 / 60)
    # 7 + 0.5 (160 - 7) = 83.5 N by hand
    assert p160.thrust_command_N(0.5, 7.0, 160.0) == pytest.approx(83.5)
    assert p160.throttle_for_thrust(83.5, 7.0, 160.0) == pytest.approx(0.5)
    assert gff14.throttle_for_thrust(83.5) == pytest.approx(0.5)
    # the throttle is clipped to [0, 1]
    assert p160.thrust_command_N(np.array([-0.5, 1.5]), 7.0, 160.0) == pytest.approx([7.0, 160.0])


def test_idle_to_95_percent_in_about_3_6_s_and_max_to_5_percent_in_about_1_6_s(p160):
    # first-order lag: a step reaches a fraction f of the way after -tau ln(1 - f)
    t = np.linspace(0, 8, 8001)
    up = spool(p160, 7.0, 1.0, t)
    np.testing.assert_allclose(up, 160 - 153 * np.exp(-t / 1.2), atol=1e-7)
    t95 = t[np.argmax(up >= 7 + 0.95 * 153)]
    assert t95 == pytest.approx(-1.2 * math.log(0.05), abs=2e-3)
    assert t95 == pytest.approx(3.6, abs=0.01)
    down = spool(p160, 160.0, 0.0, t)
    np.testing.assert_allclose(down, 7 + 153 * np.exp(-t / 0.5333), atol=1e-7)
    t5 = t[np.argmax(down <= 7 + 0.05 * 153)]
    assert t5 == pytest.approx(1.6, abs=0.01)
    # the 400 N/s rate limit never binds on these two transients
    assert 153 / 0.5333 < p160.thrust_rate_limit_Nps


def test_the_rate_limit_is_exact(p160):
    slow = dataclasses.replace(p160, thrust_rate_limit_Nps=20.0)
    t = np.linspace(0, 10, 1001)
    thrust = spool(slow, 7.0, 1.0, t)
    # ramp at exactly 20 N/s until the lag asks for less: (160 - T)/1.2 = 20 at T = 136 N
    ramp = t <= (136 - 7) / 20
    np.testing.assert_allclose(thrust[ramp], 7 + 20 * t[ramp], atol=1e-7)
    assert np.max(np.diff(thrust) / np.diff(t)) <= 20 * (1 + 1e-6)  # to integration accuracy


def test_fuel_flow_is_linear_in_thrust(p160):
    assert p160.fuel_flow_kgps(7.0, 7.0, 160.0) == pytest.approx(0.0016)
    assert p160.fuel_flow_kgps(160.0, 7.0, 160.0) == pytest.approx(0.0078)
    assert p160.fuel_flow_kgps(83.5, 7.0, 160.0) == pytest.approx(0.0047)
    # with the aircraft's maximum at 200 N, 200 N is the maximum flow and 103.5 N the middle
    assert p160.fuel_flow_kgps(200.0, 7.0, 200.0) == pytest.approx(0.0078)
    assert p160.fuel_flow_kgps(103.5, 7.0, 200.0) == pytest.approx(0.0047)


def test_throttle_step_in_the_simulation_follows_the_closed_form(gff14, trim_40mps, p160):
    setup = FlightTestSetup(engine=True)
    run = simulate(gff14, trim_40mps, 6.0, throttle_increment=step(1.0, 1.0), setup=setup)
    t = run.time_s
    t0 = trim_40mps.thrust_N
    expected = np.where(t < 1.0, t0, 160 - (160 - t0) * np.exp(-(t - 1.0) / 1.2))
    np.testing.assert_allclose(run.thrust_N, expected, atol=1e-6)
    command = run.extra["throttle_cmd"]
    assert command[0] == pytest.approx(trim_40mps.throttle)
    # the command goes past full throttle; the engine clips it to 1 (thrust ends at 160 N)
    assert np.all(command[t >= 1.0] == 1.0 + trim_40mps.throttle)
    assert run.thrust_N.max() <= 160.0


def test_fuel_burn_lowers_the_mass_by_the_integral_of_fuel_flow(gff14, trim_40mps, p160):
    run = simulate(gff14, trim_40mps, 60.0, setup=FlightTestSetup(engine=True, burn_fuel=True))
    burned = run.extra["fuel_burned_kg"]
    flow = p160.fuel_flow_kgps(run.thrust_N, 7.0, 160.0)
    assert burned[-1] == pytest.approx(np.trapezoid(flow, run.time_s), rel=1e-6)
    assert run.extra["mass_kg"][-1] == pytest.approx(20.0 - burned[-1])
    steady = p160.fuel_flow_kgps(trim_40mps.thrust_N, 7.0, 160.0)
    assert burned[-1] == pytest.approx(60 * steady, rel=1e-3)


def test_engine_errors(p160, gff14, trim_40mps):
    with pytest.raises(InputError, match="outside JetCat P160's range"):
        p160.throttle_for_thrust(200.0, 7.0, 160.0)
    with pytest.raises(InputError, match="outside JetCat P160's range"):
        gff14.throttle_for_thrust(200.0)
    with pytest.raises(InputError, match="thrust_idle_N < thrust_max_N"):
        p160.throttle_for_thrust(50.0, 160.0, 7.0)
    with pytest.raises(InputError, match="no engine model"):
        gff14.replace(engine=None).throttle_for_thrust(50.0)
    with pytest.raises(InputError, match="throttle_increment, not a thrust input"):
        simulate(gff14, trim_40mps, 1.0, thrust=step(1.0, 0.5), setup=FlightTestSetup(engine=True))
    with pytest.raises(InputError, match="needs an engine"):
        simulate(gff14, trim_40mps, 1.0, throttle_increment=step(0.1, 0.5))
    with pytest.raises(InputError, match="positive"):
        dataclasses.replace(p160, spool_up_time_constant_s=0.0)
    with pytest.raises(TypeError, match="thrust_max_N"):  # the limits are the aircraft's now
        Engine("x", 1.2, 0.5, 400.0, 0.001, 0.008, 2.5, thrust_max_N=160.0)  # type: ignore[call-arg]


def test_a_run_that_burns_its_fuel_stops_when_the_tank_is_empty(gff14, trim_40mps, p160):
    small_tank = gff14.replace(engine=dataclasses.replace(p160, fuel_capacity_kg=0.05))
    run = simulate(
        small_tank, trim_40mps, 120.0, setup=FlightTestSetup(engine=True, burn_fuel=True)
    )
    # at trim thrust the flow is constant: 0.05 kg lasts 0.05 / flow seconds
    flow = p160.fuel_flow_kgps(trim_40mps.thrust_N, 7.0, 160.0)
    assert "fuel exhausted" in run.stop_reason
    assert run.stop_time_s == pytest.approx(0.05 / flow, rel=1e-3)
    assert run.extra["fuel_burned_kg"][-1] <= 0.05 + 1e-9


def test_the_throttle_input_is_an_increment_over_the_trim_throttle(gff14, trim_40mps, p160):
    # the trim throttle by hand from the linear map: (T - T_idle) / (T_max - T_idle)
    trim_throttle = (trim_40mps.thrust_N - 7.0) / (160.0 - 7.0)
    assert trim_throttle == pytest.approx(0.147, abs=5e-4)
    run = simulate(
        gff14,
        trim_40mps,
        2.0,
        throttle_increment=step(0.2, 1.0),
        setup=FlightTestSetup(engine=True),
    )
    command = run.extra["throttle_cmd"]
    assert command[0] == pytest.approx(trim_throttle, rel=1e-12)
    assert command[-1] == pytest.approx(trim_throttle + 0.2, rel=1e-12)  # 0.147 -> 0.347
    assert run.maneuver == "throttle step +0.2 at 1 s"
    with pytest.raises(TypeError, match="throttle"):  # the old name is gone, not ignored
        simulate(
            gff14, trim_40mps, 1.0, throttle=step(0.2, 0.5), setup=FlightTestSetup(engine=True)
        )
