"""The closed-loop flight: hands-off manoeuvres, a 1-cosine gust, ten minutes of turbulence.

Sources: the open-loop run (fixed controls) is the reference for the hands-off window, which
must be it exactly; the design's own settling time (4 / |Re s| of its slowest pole) is the
stated bound for the gust; the fixed-controls flight through the same turbulence is the
contrast for the ten minutes. The compiled loop and the plain-Python loop must agree.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gffsim.aircraft import Aircraft
from gffsim.dynamics.longitudinal import kernel_row
from gffsim.errors import InputError
from gffsim.inputs import doublet, three_two_one_one
from gffsim.pilot import CROSSOVER, Pilot, design_pilot
from gffsim.pilot.loop import fly_piloted
from gffsim.simulate import simulate
from gffsim.trim import TrimResult
from gffsim.turbulence import DiscreteGust
from gffsim.vehicle import FlightTestSetup

HARDWARE = FlightTestSetup(engine=True, actuator=True)


def deviations(result, trim: TrimResult) -> dict[str, np.ndarray]:  # type: ignore[no-untyped-def]
    return {
        "theta_rad": result.theta_rad - trim.theta_rad,
        "altitude_m": result.altitude_m - trim.altitude_m,
        "airspeed_mps": result.airspeed_mps - trim.airspeed_mps,
    }


def test_hands_off_the_doublet_is_the_fixed_controls_flight(
    gff14: Aircraft, trim_40mps: TrimResult
) -> None:
    """From trim in still air the pilot's commands are the trim's: over the window (the
    doublet's first switch at 1 s to 3 s after its last at 2 s) the flight is the open-loop
    one; after it the pilot takes the aircraft back."""
    manoeuvre = doublet(math.radians(1.0), 1.0, 0.5)
    held = simulate(gff14, trim_40mps, 30.0, elevator=manoeuvre, setup=HARDWARE, pilot=Pilot())
    fixed = simulate(gff14, trim_40mps, 30.0, elevator=manoeuvre, setup=HARDWARE)
    window = held.time_s <= 5.0
    assert np.max(np.abs(held.states[window] - fixed.states[window])) < 1e-9
    assert np.all(held.extra["pilot_elevator_rad"][held.time_s < 5.0] == 0.0)
    after = held.time_s >= 5.0 + held.pilot.settling_time_s  # type: ignore[union-attr]
    # fixed controls leave the phugoid going; the pilot brings altitude and speed back
    assert np.max(np.abs(fixed.altitude_m[after] - 100.0)) > 1.0
    assert np.max(np.abs(held.altitude_m[after] - 100.0)) < 0.1
    assert np.max(np.abs(held.airspeed_mps[after] - 40.0)) < 0.05


def test_hold_rejects_a_one_minus_cosine_gust_within_its_settling_time(
    gff14: Aircraft, trim_40mps: TrimResult
) -> None:
    gust = DiscreteGust("w", 5.0, 2.0, 1.0)  # 5 m/s down-gust (nose-up), 1 s long
    setup = FlightTestSetup(engine=True, actuator=True, gusts=(gust,))
    held = simulate(gff14, trim_40mps, 35.0, setup=setup, pilot=Pilot())
    fixed = simulate(gff14, trim_40mps, 35.0, setup=setup)
    settling_s = held.pilot.settling_time_s  # type: ignore[union-attr]
    assert settling_s == pytest.approx(13.71, abs=0.01)  # the altitude pair, 4 / (0.7 x 2.5 / 6)
    after = held.time_s >= 3.0 + settling_s  # the gust ends at 3 s
    twice = held.time_s >= 3.0 + 2 * settling_s
    for name, error in deviations(held, trim_40mps).items():
        peak = np.max(np.abs(error))
        assert peak > 0  # the gust moved it
        # the slowest pole's envelope is e^-4 of its start at the settling time, e^-8 at
        # twice it (measured: theta 0.8 % and 0.03 %, altitude 2.1 % and 0.02 %, airspeed
        # 5.1 % and 0.16 % of their peaks)
        assert np.max(np.abs(error[after])) < 0.1 * peak, name
        assert np.max(np.abs(error[twice])) < 0.01 * peak, name
    # with fixed controls the aircraft keeps the altitude the gust gave it
    lost = deviations(fixed, trim_40mps)["altitude_m"]
    assert np.min(np.abs(lost[after])) > 0.8 * np.max(np.abs(lost))


def test_ten_minutes_of_moderate_turbulence_held_within_the_stated_bounds(
    gff14: Aircraft, trim_40mps: TrimResult
) -> None:
    """The 3-2-1-1 (1 deg, 0.5 s) in moderate turbulence: with fixed controls the aircraft
    dives and is still far below after a minute; held, the pilot takes it back after the
    window and keeps it within 12 m and 1.5 m/s for the rest of ten minutes (measured over
    seeds 1-6: 9.6 m and 1.04 m/s at most, docs/pilot.md)."""
    setup = FlightTestSetup(engine=True, actuator=True, turbulence="moderate", seed=1)
    manoeuvre = three_two_one_one(math.radians(1.0), 1.0, 0.5)
    fixed = simulate(gff14, trim_40mps, 60.0, elevator=manoeuvre, setup=setup, rate_hz=10.0)
    assert fixed.completed
    assert 100.0 - fixed.altitude_m.min() > 50.0  # 69.8 m lost at worst
    assert 100.0 - fixed.altitude_m[-1] > 25.0  # 33.2 m still lost at 60 s
    held = simulate(
        gff14, trim_40mps, 600.0, elevator=manoeuvre, setup=setup, rate_hz=10.0, pilot=Pilot()
    )
    assert held.completed
    late = held.time_s >= 30.0
    assert np.max(np.abs(held.altitude_m[late] - 100.0)) < 12.0
    assert np.max(np.abs(held.airspeed_mps[late] - 40.0)) < 1.5
    assert abs(np.mean(held.altitude_m[late]) - 100.0) < 2.0  # the integrator: no standing error


def test_compiled_loop_gives_the_numbers_of_the_python_loop(
    gff14: Aircraft, trim_40mps: TrimResult
) -> None:
    design = design_pilot(gff14, trim_40mps, Pilot(kind=CROSSOVER), engine=True, servo=True)
    steps, per_sample = 2000, 20
    grid = np.arange(steps + 1) * (design.period_s / per_sample)
    commands = np.zeros((steps, 3, 2))
    commands[200:400, :, 0] = math.radians(1.0)  # a pulse, hands-off
    sample_step = np.arange(0, steps, per_sample)
    frozen = ((sample_step >= 200) & (sample_step < 600)).astype(np.int64)
    z0 = np.concatenate((trim_40mps.state, trim_40mps.inputs, [0.0]))
    arguments = (
        np.array(kernel_row(gff14), dtype=float),
        z0,
        np.array(design.references[3:5]),
        grid,
        commands,
        None,
        (0.0, 5.0),
        (sample_step, frozen),
        design,
    )
    fast = fly_piloted(*arguments, compiled=True, vehicle=(True, True, False))
    slow = fly_piloted(*arguments, compiled=False, vehicle=(True, True, False))
    assert fast[2] == slow[2] == steps
    np.testing.assert_allclose(fast[0], slow[0], rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(fast[4], slow[4], rtol=1e-13, atol=1e-15)
    assert np.ptp(fast[4][:, 0]) > 1e-3  # the pilot moved the stick


def test_crossover_pilot_flies_the_gust_back(gff14: Aircraft, trim_40mps: TrimResult) -> None:
    setup = FlightTestSetup(engine=True, actuator=True, gusts=(DiscreteGust("w", 5.0, 2.0, 1.0),))
    held = simulate(gff14, trim_40mps, 60.0, setup=setup, pilot=Pilot(kind=CROSSOVER))
    assert held.completed
    late = held.time_s >= 50.0
    assert np.max(np.abs(held.altitude_m[late] - 100.0)) < 0.1
    assert "crossover pilot omega_c 3 rad/s, tau 0.2 s" in held.additions


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"method": "adaptive"}, "a pilot flies with method 'rk4'"),
        ({"base_inputs": [0.1, 30.0]}, "give no base_inputs"),
    ],
)
def test_simulate_refuses_a_pilot_it_cannot_fly(
    gff14: Aircraft, trim_40mps: TrimResult, kwargs: dict[str, object], words: str
) -> None:
    with pytest.raises(InputError, match=words):
        simulate(gff14, trim_40mps, 5.0, pilot=Pilot(), **kwargs)  # type: ignore[arg-type]


def test_simulate_refuses_a_pilot_from_a_given_state(
    gff14: Aircraft, trim_40mps: TrimResult
) -> None:
    with pytest.raises(InputError, match="a pilot needs a trim"):
        simulate(gff14, trim_40mps.state, 5.0, base_inputs=trim_40mps.inputs, pilot=Pilot())


def test_a_table_of_the_linear_derivatives_is_held_as_the_linear_aircraft(
    gff14: Aircraft, trim_40mps: TrimResult
) -> None:
    """The tables are transparent to the pilot: C_L tabulated from C_L0 + C_L_alpha alpha
    (PCHIP of a straight line is the line) designs the same gains and flies the same held
    doublet, to 1e-9."""
    from gffsim.aircraft import AeroTables
    from gffsim.trim import trim

    alpha = np.radians(np.arange(-10.0, 26.0, 1.0))
    lift = gff14.aero.cl0 + gff14.aero.cl_alpha_per_rad * alpha
    tabulated = gff14.replace(aero_tables=AeroTables(alpha_rad=tuple(alpha), lift=tuple(lift)))
    manoeuvre = doublet(math.radians(1.0), 1.0, 0.5)
    table_run = simulate(
        tabulated,
        trim(tabulated, 40.0, 100.0),
        30.0,
        elevator=manoeuvre,
        setup=HARDWARE,
        pilot=Pilot(),
    )
    linear_run = simulate(
        gff14, trim_40mps, 30.0, elevator=manoeuvre, setup=HARDWARE, pilot=Pilot()
    )
    np.testing.assert_allclose(
        table_run.pilot.gains,  # type: ignore[union-attr]
        linear_run.pilot.gains,  # type: ignore[union-attr]
        rtol=1e-6,
        atol=1e-9,
    )
    assert np.max(np.abs(table_run.states - linear_run.states)) < 1e-9


def test_a_climbing_trim_is_held_on_its_path(gff14: Aircraft) -> None:
    """From a 3 deg climb the altitude reference rises at V sin(gamma) = 2.093 m/s: after a
    gust the held aircraft is back on that path, where fixed controls stay 1.7 m off it."""
    from gffsim.trim import trim

    climb = trim(gff14, 40.0, 100.0, math.radians(3.0))
    setup = FlightTestSetup(engine=True, actuator=True, gusts=(DiscreteGust("w", 3.0, 5.0, 1.0),))
    held = simulate(gff14, climb, 40.0, setup=setup, pilot=Pilot())
    fixed = simulate(gff14, climb, 40.0, setup=setup)
    assert held.pilot.climb_rate_mps == pytest.approx(40.0 * math.sin(math.radians(3.0)))  # type: ignore[union-attr]
    path = 100.0 + 40.0 * math.sin(math.radians(3.0)) * held.time_s
    late = held.time_s >= 35.0
    assert np.max(np.abs(held.altitude_m[late] - path[late])) < 0.02
    assert np.max(np.abs(held.airspeed_mps[late] - 40.0)) < 0.01
    assert np.min(np.abs(fixed.altitude_m[late] - path[late])) > 1.0
