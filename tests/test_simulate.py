"""Simulation: steady flight, energy conservation, the doublet response, sample-rate
independence, accuracy against a second integrator, stop events and outputs."""

from __future__ import annotations

import dataclasses
import itertools
import math
import sys
import time
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from gffsim.atmosphere import isa
from gffsim.dynamics import State, longitudinal_derivatives
from gffsim.errors import InputError, NoSolutionError
from gffsim.inputs import doublet, step, three_two_one_one
from gffsim.simulate import CSV_COLUMNS, simulate
from gffsim.trim import trim

G = 9.80665
DOUBLET = doublet(math.radians(1.0), start_s=1.0, width_s=0.5)


@pytest.fixture(scope="module")
def doublet_run(gff14, trim_40mps):
    return simulate(gff14, trim_40mps, 200.0, elevator=DOUBLET)


def test_steady_run_stays_at_trim(gff14, trim_40mps):
    run = simulate(gff14, trim_40mps, 60.0)
    assert run.completed and run.time_s[-1] == 60.0
    drift = np.abs(run.states - trim_40mps.state)
    drift[:, State.DISTANCE] = np.abs(run.distance_m - 40.0 * run.time_s)  # x = V t when level
    assert drift.max() < 1e-8


def test_energy_is_conserved_without_drag_and_thrust(gff14):
    # Lift is normal to the flight path and does no work: V^2/2 + g h stays constant.
    glider = gff14.replace(cd0=0.0, oswald_efficiency=math.inf)  # k = 1/(pi e AR) = 0
    alpha = 0.0792  # about 1 g of lift at 40 m/s; climbing at 0.15 rad to start a phugoid
    elevator = (0.0424 - 0.0121 * alpha) / 0.3000  # C_m = 0 at that alpha
    start = np.array([40.0, alpha, alpha + 0.15, 0.0, 500.0, 0.0])
    run = simulate(
        glider,
        start,
        40.0,
        base_inputs=[elevator, 0.0],
        elevator=doublet(math.radians(0.2), 1.0, 0.5),
    )
    assert run.completed
    energy = 0.5 * run.airspeed_mps**2 + G * run.altitude_m
    assert np.ptp(run.altitude_m) > 10.0  # it really trades height for speed
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-9


def test_doublet_short_period_settles_by_5_s(doublet_run):
    q = np.abs(doublet_run.pitch_rate_radps)
    assert q.max() > math.radians(1.0)
    assert q[doublet_run.time_s >= 5.0].max() < 0.02 * q.max()


def test_doublet_returns_to_trim_as_the_phugoid_damps(doublet_run, trim_40mps):
    deviation = np.abs(doublet_run.states - trim_40mps.state)
    late = doublet_run.time_s >= 150.0
    for state in (State.AIRSPEED, State.ALPHA, State.THETA, State.PITCH_RATE):
        assert deviation[late, state].max() < 0.05 * deviation[:, state].max(), state.name
    # Altitude has a neutral mode (see the next test): it settles, at a small offset.
    altitude = doublet_run.altitude_m
    offset = altitude[late] - altitude[-1]
    assert np.abs(offset).max() < 0.05 * np.abs(altitude - 100.0).max()
    # Distance is the integral of V cos(gamma); that speed returns to trim.
    ground_speed = doublet_run.airspeed_mps * np.cos(doublet_run.theta_rad - doublet_run.alpha_rad)
    speed_deviation = np.abs(ground_speed - 40.0)
    assert speed_deviation[late].max() < 0.05 * speed_deviation.max()


def test_altitude_offset_is_a_neighbouring_trim(gff14, doublet_run, trim_40mps):
    # With elevator and thrust fixed, every altitude has a level trim at the same rho V^2 with
    # the same alpha, elevator and thrust (the balances depend on rho V^2 only): a family of
    # equilibria, so the height mode is neutral. The run must end on that family.
    h_end = float(doublet_run.altitude_m[-1])
    rho_ratio = float(isa(100.0).density_kgpm3 / isa(h_end).density_kgpm3)
    neighbour = trim(gff14, 40.0 * math.sqrt(rho_ratio), h_end)
    assert neighbour.thrust_N == pytest.approx(trim_40mps.thrust_N, rel=1e-12)
    assert neighbour.elevator_rad == pytest.approx(trim_40mps.elevator_rad, rel=1e-12)
    assert doublet_run.airspeed_mps[-1] == pytest.approx(neighbour.airspeed_mps, abs=2e-3)
    assert doublet_run.alpha_rad[-1] == pytest.approx(neighbour.alpha_rad, abs=1e-5)


def test_output_does_not_depend_on_the_sample_rate(gff14, trim_40mps):
    slow = simulate(gff14, trim_40mps, 20.0, elevator=DOUBLET, rate_hz=50.0)
    fast = simulate(gff14, trim_40mps, 20.0, elevator=DOUBLET, rate_hz=200.0)
    assert slow.time_s.size == 1001 and fast.time_s.size == 4001
    np.testing.assert_allclose(fast.time_s[::4], slow.time_s, atol=1e-12)
    np.testing.assert_allclose(fast.states[::4], slow.states, rtol=0, atol=1e-8)


def test_default_tolerances_give_alpha_to_1e_6_rad(gff14, trim_40mps):
    # Second method: an implicit Radau integration at far tighter tolerance, restarted at the
    # same input switch times, written here independently of gffsim.simulate.
    run = simulate(gff14, trim_40mps, 20.0, elevator=DOUBLET)
    edges = [0.0, *DOUBLET.breakpoints_s, 20.0]
    x = trim_40mps.state
    reference = []
    for t_a, t_b in itertools.pairwise(edges):
        u = trim_40mps.inputs + np.array([float(DOUBLET(t_a)), 0.0])
        times = run.time_s[(run.time_s >= t_a) & (run.time_s < t_b)]
        sol = solve_ivp(
            lambda t, y, u=u: longitudinal_derivatives(t, y, u, gff14),
            (t_a, t_b),
            x,
            method="Radau",
            rtol=1e-12,
            atol=1e-13,
            dense_output=True,
        )
        reference.append(sol.sol(times).T)
        x = sol.y[:, -1]
    reference.append(x[None, :])  # the sample at t = 20 s
    reference = np.vstack(reference)
    assert np.abs(run.alpha_rad - reference[:, State.ALPHA]).max() < 1e-6
    assert run.elevator_rad[100] == pytest.approx(trim_40mps.elevator_rad + math.radians(1.0))


def test_summed_inputs_equal_their_explicit_sum(gff14, trim_40mps):
    extra = step(math.radians(0.5), 1.25)
    summed = simulate(gff14, trim_40mps, 5.0, elevator=DOUBLET + extra)
    np.testing.assert_allclose(
        summed.elevator_rad, trim_40mps.elevator_rad + DOUBLET(summed.time_s) + extra(summed.time_s)
    )


def test_thrust_input_adds_to_trim_thrust(gff14, trim_40mps):
    run = simulate(gff14, trim_40mps, 10.0, thrust=step(20.0, 1.0))
    assert run.thrust_N[0] == trim_40mps.thrust_N
    assert run.thrust_N[-1] == pytest.approx(trim_40mps.thrust_N + 20.0)
    assert run.airspeed_mps[200] > 40.0  # more thrust accelerates


def test_ground_contact_stops_the_run(gff14):
    low = trim(gff14, 40.0, 5.0)
    run = simulate(gff14, low, 30.0, elevator=step(math.radians(0.2), 0.5))  # nose down
    assert not run.completed and "ground contact" in run.stop_reason
    assert run.stop_time_s < 30.0 and run.time_s[-1] <= run.stop_time_s
    assert run.altitude_m.min() >= -1e-9


def test_alpha_leaving_the_validity_range_stops_the_run(gff14, trim_40mps):
    run = simulate(gff14, trim_40mps, 30.0, elevator=step(math.radians(-5.0), 0.5))  # nose up
    assert "alpha above" in run.stop_reason
    assert run.alpha_rad.max() <= gff14.alpha_max_rad + 1e-9


def test_airspeed_collapse_stops_the_run(gff14):
    wide = gff14.replace(alpha_min_rad=-1.5, alpha_max_rad=1.5)
    zoom = np.array([12.0, 0.0, math.radians(70.0), 0.0, 300.0, 0.0])  # near-vertical climb
    run = simulate(wide, zoom, 10.0, base_inputs=[0.14, 7.0])
    assert "airspeed collapsed below 5 m/s" in run.stop_reason
    assert run.airspeed_mps.min() >= 5.0 - 1e-9


def test_csv_has_the_required_columns_and_round_trips(tmp_path, gff14, trim_40mps):
    run = simulate(gff14, trim_40mps, 3.0, elevator=DOUBLET)
    path = run.to_csv(tmp_path / "run.csv")
    header = path.read_text().splitlines()[0]
    assert header == ",".join((*CSV_COLUMNS, "nz_g"))  # the required columns first
    assert CSV_COLUMNS == (
        "time_s",
        "airspeed_mps",
        "alpha_rad",
        "theta_rad",
        "pitch_rate_radps",
        "altitude_m",
        "distance_m",
        "elevator_rad",
        "thrust_N",
    )
    np.testing.assert_array_equal(np.loadtxt(path, delimiter=",", skiprows=1), run.table())
    assert [p.name for p in tmp_path.iterdir()] == ["run.csv"]  # no temporary left behind


def test_to_pandas_and_plot(tmp_path, gff14, trim_40mps):
    run = simulate(gff14, trim_40mps, 3.0, elevator=DOUBLET)
    frame = run.to_pandas()
    assert frame.index.name == "time_s"
    assert list(frame.columns) == [*CSV_COLUMNS[1:], "nz_g"]
    np.testing.assert_array_equal(frame["alpha_rad"].to_numpy(), run.alpha_rad)
    figure = run.plot(tmp_path / "run.png", title="doublet")
    assert len(figure.axes) == 6
    assert (tmp_path / "run.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"duration_s": 0.0}, "duration_s"),
        ({"duration_s": 5.0, "rate_hz": -1.0}, "rate_hz"),
        ({"duration_s": 5.0, "elevator": doublet(math.radians(20.0), 1.0, 0.5)}, r"\+27\.9\d deg"),
        ({"duration_s": 5.0, "rtol": 1e-300}, r"rtol = 1e-300 is outside 1e-13 to 0\.01"),
        ({"duration_s": 5.0, "rtol": math.nan}, "rtol = nan"),
        ({"duration_s": 5.0, "atol": -1.0}, "atol must be one positive number"),
        ({"duration_s": 5.0, "atol": (1e-8, 1e-8)}, "atol must be one positive number or 6"),
        ({"duration_s": 5.0, "min_airspeed_mps": math.nan}, "min_airspeed_mps = nan"),
        ({"duration_s": 5.0, "ground_altitude_m": -math.inf}, "ground_altitude_m = -inf"),
        ({"duration_s": math.nan}, "duration_s = nan"),
        ({"duration_s": 5.0, "rate_hz": math.inf}, "rate_hz = inf"),
    ],
)
def test_bad_simulation_requests_are_input_errors(gff14, trim_40mps, kwargs, message):
    with pytest.raises(InputError, match=message):
        simulate(gff14, trim_40mps, **kwargs)


def test_a_start_state_needs_base_inputs(gff14, trim_40mps):
    with pytest.raises(InputError, match="base_inputs"):
        simulate(gff14, trim_40mps.state, 5.0)


def test_a_run_from_a_trim_at_0_m_has_its_ground_event(gff14):
    on_ground = trim(gff14, 40.0, 0.0)
    steady = simulate(gff14, on_ground, 20.0)
    assert steady.completed  # level flight exactly at 0 m does not count as ground contact
    dive = simulate(gff14, on_ground, 30.0, elevator=step(math.radians(0.2), 0.5))
    assert "ground contact" in dive.stop_reason
    assert dive.altitude_m.min() >= -1e-5  # stopped within the 1e-6 m tolerance, not underground


def test_alpha_stops_use_the_air_relative_alpha_with_wind(gff14, trim_40mps):
    from gffsim.turbulence import DiscreteGust
    from gffsim.vehicle import FlightTestSetup

    # a 10 m/s updraft: the inertial alpha falls to -6 deg, below the model's -5 deg, while the
    # alpha the aerodynamics see rises to about 12 deg; the flight stays valid and goes on
    up = simulate(
        gff14, trim_40mps, 4.0, setup=FlightTestSetup(gusts=(DiscreteGust("w", -10.0, 1.0, 1.0),))
    )
    assert up.completed
    assert up.alpha_rad.min() < gff14.alpha_min_rad
    assert gff14.alpha_min_rad < up.extra["air_alpha_rad"].min()
    assert up.extra["air_alpha_rad"].max() < gff14.alpha_max_rad
    # a 15 m/s downdraft pushes the aerodynamic alpha below -5 deg: the run stops there
    down = simulate(
        gff14, trim_40mps, 4.0, setup=FlightTestSetup(gusts=(DiscreteGust("w", 15.0, 1.0, 1.0),))
    )
    assert "alpha below" in down.stop_reason
    assert down.extra["air_alpha_rad"].min() >= gff14.alpha_min_rad - 1e-6
    assert down.alpha_rad.min() > gff14.alpha_min_rad  # the inertial alpha never got there


def test_a_start_outside_the_limits_is_refused(gff14):
    slow = np.array([3.0, 0.0, 0.0, 0.0, 100.0, 0.0])
    with pytest.raises(InputError, match="airspeed collapsed"):
        simulate(gff14, slow, 1.0, base_inputs=[0.1, 10.0])
    with pytest.raises(InputError, match="samples"):
        simulate(gff14, trim(gff14, 40.0, 100.0), 10.0, rate_hz=1e12)


# --- bounded work: refused up front, before any allocation, naming the argument -------------


def _refused_quickly(match, *args, **kwargs):
    """The call raises InputError matching ``match`` within a second (no work was done)."""
    start = time.perf_counter()
    with pytest.raises(InputError, match=match) as caught:
        simulate(*args, **kwargs)
    assert time.perf_counter() - start < 1.0
    assert "\n" not in str(caught.value)
    return str(caught.value)


def test_a_run_of_1e9_s_is_refused_before_any_work(gff14, trim_40mps):
    from gffsim.vehicle import FlightTestSetup

    # with turbulence this allocated 149 GiB; with a doublet at a low rate it integrated for
    # ever (1e9 s of phugoid at ~8 evaluations per second)
    _refused_quickly(
        r"duration_s = 1e\+09 s.*limit of 100000 s",
        gff14,
        trim_40mps,
        1e9,
        rate_hz=0.01,
        setup=FlightTestSetup(turbulence="light"),
    )
    _refused_quickly(
        r"duration_s = 1e\+09 s", gff14, trim_40mps, 1e9, elevator=DOUBLET, rate_hz=1e-3
    )


def test_a_sensor_at_1e9_hz_is_refused_naming_its_rate(gff14, trim_40mps):
    from gffsim.sensors import Sensor
    from gffsim.vehicle import FlightTestSetup

    fast = Sensor("alpha_rad", noise_std=0.0, bias=0.0, rate_hz=1e9, resolution=0.0, delay_s=0.0)
    message = _refused_quickly(
        "sensor alpha_rad: rate_hz = 1e\\+09 Hz",
        gff14.replace(sensors=(fast,)),
        trim_40mps,
        2.0,
        setup=FlightTestSetup(sensors=True),
    )
    assert "2e+09 samples" in message and "limit is 2e+07" in message  # 2 s x 1e9 Hz, by hand


def test_a_servo_time_constant_of_1e_300_s_is_refused_as_stiff(gff14, trim_40mps):
    from gffsim.actuators import Actuator
    from gffsim.vehicle import FlightTestSetup

    servo = Actuator(time_constant_s=1e-300, rate_limit_radps=5.0)
    _refused_quickly(
        "servo's time_constant_s is 1e-300 s, which makes the equations stiff",
        gff14.replace(actuator=servo),
        trim_40mps,
        2.0,
        elevator=DOUBLET,
        setup=FlightTestSetup(actuator=True),
        method="adaptive",
    )
    # fixed steps of 1/50 of that lag: 1e302 of them
    _refused_quickly(
        r"steps of at most 2e-302 s \(the servo's time_constant_s is 1e-300 s\)",
        gff14.replace(actuator=servo),
        trim_40mps,
        2.0,
        elevator=DOUBLET,
        setup=FlightTestSetup(actuator=True),
    )
    # an airframe with a vanishing inertia is as stiff (pitch damping M_q ~ 1 / I_yy)
    _refused_quickly(
        "airframe's fastest rate",
        gff14.replace(inertia_yy_kgm2=1e-300),
        trim_40mps.state,
        2.0,
        base_inputs=trim_40mps.inputs,
    )


def test_a_fast_but_real_servo_still_runs(gff14, trim_40mps):
    from gffsim.actuators import Actuator
    from gffsim.vehicle import FlightTestSetup

    servo = Actuator(time_constant_s=1e-3, rate_limit_radps=10.0)
    run = simulate(
        gff14.replace(actuator=servo),
        trim_40mps,
        3.0,
        elevator=DOUBLET,
        setup=FlightTestSetup(actuator=True),
    )
    # a 1 ms lag follows the 1 deg command to within a few percent 0.25 s into the pulse
    assert run.elevator_rad[125] == pytest.approx(trim_40mps.elevator_rad + math.radians(1.0))


def test_too_much_turbulence_or_memory_is_refused(gff14, trim_40mps):
    from gffsim.vehicle import FlightTestSetup

    # adaptive: 5000 s of turbulence at 20 Hz, about 60 evaluations per sample, 6e6 > 5e6
    message = _refused_quickly(
        "duration_s = 5000 s of turbulence at turbulence_rate_hz = 20 Hz",
        gff14,
        trim_40mps,
        5000.0,
        rate_hz=1.0,
        method="adaptive",
        setup=FlightTestSetup(turbulence="light"),
    )
    assert "limit is 5e+06" in message
    # fixed steps of 10 ms: 20,000 s is 2e6 steps, beyond 5e6 evaluations / 4 per step
    message = _refused_quickly(
        "method 'rk4' integrates in fixed steps of at most 0.01 s",
        gff14,
        trim_40mps,
        20_000.0,
        rate_hz=1.0,
        setup=FlightTestSetup(turbulence="light"),
    )
    assert "needs 2e+06 steps, and the limit is 1.25e+06" in message
    # 1.5e7 output samples are below the sample limit but not below the memory limit:
    # 10 columns of float64 alone are 1.2 GB, and the states and signals are copied
    message = _refused_quickly("GiB", gff14, trim_40mps, 1e5, rate_hz=150.0, method="adaptive")
    assert "1.5e+07 output samples x 10 columns" in message


def test_a_run_that_needs_far_more_work_than_estimated_gives_up_in_one_line(
    gff14, trim_40mps, monkeypatch
):
    simulate_module = sys.modules["gffsim.simulate"]
    monkeypatch.setattr(simulate_module, "MAX_RHS_EVALUATIONS", 100)
    monkeypatch.setattr(simulate_module, "_EVALUATIONS_PER_S", 1.0)
    monkeypatch.setattr(simulate_module, "_EVALUATIONS_PER_SEGMENT", 1.0)
    monkeypatch.setattr(simulate_module, "_EVALUATIONS_PER_TIME_CONSTANT", 0.0)
    # estimate: 10 + 4 evaluations; the budget is twice the limit, 200; a doublet needs ~800
    with pytest.raises(NoSolutionError, match="gave up after 200 evaluations") as caught:
        simulate(gff14, trim_40mps, 10.0, elevator=DOUBLET, method="adaptive")
    assert "\n" not in str(caught.value) and "duration_s = 10 s" in str(caught.value)


def test_a_diverging_model_fails_with_one_line_of_ours_and_no_warnings(gff14, trim_40mps):
    # a negative drag coefficient (no model file accepts it) makes V' grow like V^2: the speed
    # blows up in finite time, and the integrator's step size collapses
    thrusting = gff14.replace(cd0=-10.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpy's overflow warnings must not reach the user
        with pytest.raises(NoSolutionError) as caught:
            simulate(
                thrusting,
                trim_40mps.state,
                10.0,
                base_inputs=trim_40mps.inputs,
                method="adaptive",
            )
    message = str(caught.value)
    assert message.startswith("the integrator could not continue at t = 0.0")
    assert "\n" not in message and "Required step size" not in message  # not scipy's words


def test_a_diverging_model_in_fixed_steps_fails_with_one_line(gff14, trim_40mps):
    # C_D0 = -1e300: the drag force overflows to infinity in the first stage
    thrusting = gff14.replace(cd0=-1e300)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(NoSolutionError) as caught:
            simulate(thrusting, trim_40mps.state, 10.0, base_inputs=trim_40mps.inputs)
    message = str(caught.value)
    assert message.startswith("the simulation diverged near t = ")
    assert "\n" not in message


# --- how a run reports itself ------------------------------------------------------------------


def test_an_early_stop_is_exposed_cleanly(gff14, trim_40mps):
    # a 2 deg nose-down step drives alpha below the model's -5 deg within about a second
    run = simulate(gff14, trim_40mps, 60.0, elevator=step(math.radians(2.0), 1.0))
    assert run.stopped_early and not run.completed
    assert "alpha below the model's validity range (-5 deg)" in run.stop_reason
    assert 1.0 < run.stop_time_s < 3.0 and run.duration_s == 60.0
    assert run.time_s[-1] <= run.stop_time_s < run.time_s[-1] + 0.01  # samples up to the stop
    assert run.alpha_rad[-1] == pytest.approx(gff14.alpha_min_rad, abs=math.radians(0.1))
    assert f"STOPPED EARLY at {run.stop_time_s:.4g} s" in repr(run)
    full = simulate(gff14, trim_40mps, 2.0)
    assert not full.stopped_early and full.stop_time_s == 2.0


def test_repr_is_one_screen_with_the_real_ranges(doublet_run):
    text = repr(doublet_run)
    lines = text.splitlines()
    assert len(text) < 1200 and len(lines) <= 13 and max(map(len, lines)) <= 100
    assert " ".join(line.strip() for line in lines[:2]) == (
        "SimulationResult(gff14, 40 m/s at 100 m, level: "
        "elevator doublet +1 deg, start 1 s, half-period 0.5 s)"
    )
    assert "completed 200 s; 20001 samples at 100 Hz, 10 columns" in lines[2]
    alpha = next(line for line in lines if line.split()[0] == "alpha").split()
    assert float(alpha[1]) == pytest.approx(math.degrees(doublet_run.alpha_rad.min()), rel=1e-4)
    assert float(alpha[3]) == pytest.approx(math.degrees(doublet_run.alpha_rad.max()), rel=1e-4)
    # the doublet is +1 deg over trim: the elevator ranges over trim -1 deg to trim +1 deg
    elevator = next(line for line in lines if line.split()[0] == "elevator").split()
    trim_deg = math.degrees(doublet_run.trim.elevator_rad)
    assert float(elevator[1]) == pytest.approx(trim_deg - 1.0, abs=1e-3)
    assert float(elevator[3]) == pytest.approx(trim_deg + 1.0, abs=1e-3)


def test_markdown_summary_is_a_table(doublet_run):
    text = doublet_run._repr_markdown_()
    assert text.startswith("**gff14, 40 m/s at 100 m, level: elevator doublet +1 deg")
    rows = [line for line in text.splitlines() if line.startswith("| ")]
    assert rows[0] == "| signal | unit | start | minimum | maximum |"
    cells = {r.split("|")[1].strip(): [c.strip() for c in r.split("|")[2:-1]] for r in rows[1:]}
    assert set(cells) == {
        "airspeed", "alpha", "theta", "pitch rate", "altitude", "elevator", "thrust", "n_z"
    }  # fmt: skip
    assert cells["airspeed"][0] == "m/s" and float(cells["airspeed"][1]) == 40.0
    assert float(cells["n_z"][1]) == pytest.approx(math.cos(doublet_run.trim.alpha_rad), rel=1e-5)


def test_title_names_speed_altitude_manoeuvre_and_additions(gff14, trim_40mps):
    from gffsim.turbulence import DiscreteGust
    from gffsim.vehicle import FlightTestSetup

    climb = trim(gff14, 35.0, 150.0, gamma_rad=math.radians(3.0))
    run = simulate(gff14, climb, 1.0, elevator=three_two_one_one(math.radians(-2.0), 0.2, 0.1))
    assert run.title == (
        "gff14, 35 m/s at 150 m, gamma +3 deg: "
        "elevator 3-2-1-1 -2 deg, start 0.2 s, unit pulse 0.1 s"
    )
    setup = FlightTestSetup(
        engine=True,
        turbulence="light",
        gusts=(DiscreteGust("w", 3.0, 0.5, 0.2),),
        seed=4,
    )
    windy = simulate(gff14, trim_40mps, 1.0, throttle_increment=step(0.2, 0.5), setup=setup)
    first, second = windy.title.split("\n")
    assert first == "gff14, 40 m/s at 100 m, level: throttle step +0.2 at 0.5 s"
    assert second == (
        "light turbulence, ramp-in 5 s, gust w 3 m/s at 0.5 s for 0.2 s, engine JetCat P160, seed 4"
    )
    still = simulate(gff14, trim_40mps.state, 1.0, base_inputs=trim_40mps.inputs)
    assert still.title == "gff14, from a given state, 40 m/s at 100 m: no input"


# --- sampled inputs ---------------------------------------------------------------------------


def _logged_elevator(duration_s: float, rate_hz: float = 100.0):
    """A 'logged' elevator: a 0.5 Hz sine of 1 deg plus 0.2 deg of white noise per sample."""
    t = np.arange(0.0, duration_s, 1.0 / rate_hz)
    rng = np.random.default_rng(9)
    return t, math.radians(1.0) * np.sin(math.pi * t) + math.radians(0.2) * rng.standard_normal(
        t.size
    )


def test_a_sampled_doublet_replays_the_analytic_doublet(gff14, trim_40mps):
    from gffsim.inputs import Sampled

    # the doublet sampled at 100 Hz, its edges (1, 1.5, 2 s) on sample times, held between
    t = np.arange(0.0, 20.0, 0.01)
    sampled = Sampled(t, DOUBLET(t))
    replay = simulate(gff14, trim_40mps, 20.0, elevator=sampled)
    analytic = simulate(gff14, trim_40mps, 20.0, elevator=DOUBLET)
    assert np.abs(replay.alpha_rad - analytic.alpha_rad).max() < 1e-8
    assert np.abs(replay.pitch_rate_radps - analytic.pitch_rate_radps).max() < 1e-8
    np.testing.assert_array_equal(replay.elevator_rad, analytic.elevator_rad)
    assert "2000 samples (zero-order hold)" in replay.maneuver


def test_a_held_input_matches_a_tight_reference_of_the_same_hold(gff14, trim_40mps):
    from gffsim.inputs import PiecewiseConstant, Sampled

    # the reference: the adaptive integrator restarted at every sample, at rtol 1e-12
    t, u = _logged_elevator(5.0)
    reference = simulate(
        gff14,
        trim_40mps,
        5.0,
        elevator=PiecewiseConstant(tuple(t), tuple(u)),
        rtol=1e-12,
        atol=1e-14,
    )
    for rate_hz in (100.0, 37.0):  # on the step ends, and between them (continuous extension)
        fixed = simulate(gff14, trim_40mps, 5.0, elevator=Sampled(t, u), rate_hz=rate_hz)
        ref = (
            reference
            if rate_hz == 100.0
            else simulate(
                gff14,
                trim_40mps,
                5.0,
                elevator=PiecewiseConstant(tuple(t), tuple(u)),
                rtol=1e-12,
                atol=1e-14,
                rate_hz=rate_hz,
            )
        )
        assert np.abs(fixed.alpha_rad - ref.alpha_rad).max() < 1e-6
    assert np.abs(fixed.alpha_rad - ref.alpha_rad).max() > 0  # really a second method


def test_a_linear_input_matches_python_control(gff14, trim_40mps):
    control = pytest.importorskip("control")
    from gffsim.inputs import Sampled

    # an independent second method: python-control's input_output_response interpolates the
    # input linearly between samples and integrates it in one solve_ivp (here at rtol 1e-12)
    t, u = _logged_elevator(3.0, rate_hz=20.0)
    base = trim_40mps.inputs

    def rates(_t, x, v, _params):
        return longitudinal_derivatives(0.0, x, base + np.array([v[0], 0.0]), gff14)

    system = control.nlsys(rates, None, inputs=1, states=6, outputs=6)
    grid = np.arange(0.0, 2.95 + 1e-9, 0.05)
    response = control.input_output_response(
        system,
        grid,
        np.interp(grid, t, u)[None, :],
        trim_40mps.state,
        solve_ivp_method="DOP853",
        solve_ivp_kwargs={"rtol": 1e-12, "atol": 1e-12, "max_step": 0.01},
    )
    ours = simulate(
        gff14, trim_40mps, 2.95, elevator=Sampled(t, u, interpolation="linear"), rate_hz=20.0
    )
    assert np.abs(ours.alpha_rad - response.states[State.ALPHA]).max() < 1e-6
    held = simulate(gff14, trim_40mps, 2.95, elevator=Sampled(t, u), rate_hz=20.0)
    assert np.abs(held.alpha_rad - response.states[State.ALPHA]).max() > 1e-5  # not a hold


def test_a_sampled_input_is_not_restarted_at_every_sample(gff14, trim_40mps, monkeypatch):
    from gffsim import simulate as _  # noqa: F401  (the module, not the function)
    from gffsim.inputs import Sampled

    module = sys.modules["gffsim.simulate"]
    calls = []
    real = module.vehicle_rates

    def counted(*args, **kwargs):
        rates = real(*args, **kwargs)

        def wrapped(t, z):
            calls.append(t)
            return rates(t, z)

        return wrapped

    monkeypatch.setattr(module, "vehicle_rates", counted)
    t, u = _logged_elevator(60.0)
    # the compiled kernel flies the whole vehicle: no Python right-hand side is called, with
    # or without the servo and engine
    simulate(gff14, trim_40mps, 60.0, elevator=Sampled(t, u))
    setup = module.FlightTestSetup(actuator=True, engine=True)
    simulate(gff14, trim_40mps, 60.0, elevator=Sampled(t, u), setup=setup)
    assert calls == []
    # the adaptive method restarts DOP853 at every sample: its start-up and a step of 12
    # evaluations, at least 14 per sample
    simulate(gff14, trim_40mps, 0.5, elevator=Sampled(t, u), method="adaptive")
    assert len(calls) >= 14 * 50


def test_a_sampled_input_stops_on_the_same_event_as_its_manoeuvre(gff14, trim_40mps):
    from gffsim.inputs import Sampled

    t = np.arange(0.0, 30.0, 0.01)
    nose_up = math.radians(-8.0)
    replay = simulate(gff14, trim_40mps, 30.0, elevator=Sampled(t, np.full(t.size, nose_up)))
    analytic = simulate(gff14, trim_40mps, 30.0, elevator=step(nose_up, 0.0))
    assert analytic.stopped_early and replay.stop_reason == analytic.stop_reason
    assert replay.stop_time_s == pytest.approx(analytic.stop_time_s, abs=1e-6)


def test_a_sampled_throttle_increment_equals_its_step(gff14, trim_40mps):
    from gffsim.inputs import Sampled
    from gffsim.vehicle import FlightTestSetup

    setup = FlightTestSetup(engine=True)
    t = np.arange(0.0, 10.0, 0.01)
    replay = simulate(
        gff14, trim_40mps, 10.0, setup=setup, throttle_increment=Sampled(t, 0.2 * (t >= 2.0))
    )
    analytic = simulate(gff14, trim_40mps, 10.0, setup=setup, throttle_increment=step(0.2, 2.0))
    assert np.abs(replay.thrust_N - analytic.thrust_N).max() < 1e-6 * analytic.thrust_N.max()
    assert np.abs(replay.alpha_rad - analytic.alpha_rad).max() < 1e-8


def test_a_sampled_input_with_a_stiff_servo_is_refused_before_the_work(gff14, trim_40mps):
    from gffsim.actuators import Actuator
    from gffsim.inputs import Sampled
    from gffsim.vehicle import FlightTestSetup

    # 1e-7 s: steps of tau / 50 = 2e-9 s, 5e9 of them for 10 s, beyond the bound of the work
    servo = Actuator(time_constant_s=1e-7, rate_limit_radps=5.0)
    t, u = _logged_elevator(10.0)
    start = time.perf_counter()
    with pytest.raises(InputError, match=r"fixed steps of at most 2e-09 s \(the servo's"):
        simulate(
            gff14.replace(actuator=servo),
            trim_40mps,
            10.0,
            elevator=Sampled(t, u),
            setup=FlightTestSetup(actuator=True),
        )
    assert time.perf_counter() - start < 1.0  # refused before the work


def test_a_held_input_through_servo_and_engine_matches_the_tight_reference(gff14, trim_40mps):
    from gffsim.inputs import PiecewiseConstant, Sampled
    from gffsim.vehicle import FlightTestSetup

    # the servo lag (50 ms) and the spool are integrated by the same fixed steps
    setup = FlightTestSetup(engine=True, actuator=True, burn_fuel=True)
    t, u = _logged_elevator(5.0)
    fixed = simulate(gff14, trim_40mps, 5.0, elevator=Sampled(t, u), setup=setup)
    reference = simulate(
        gff14,
        trim_40mps,
        5.0,
        elevator=PiecewiseConstant(tuple(t), tuple(u)),
        setup=setup,
        rtol=1e-12,
        atol=1e-14,
    )
    assert np.abs(fixed.alpha_rad - reference.alpha_rad).max() < 1e-6
    assert np.abs(fixed.elevator_rad - reference.elevator_rad).max() < 1e-6


def test_a_sampled_elevator_beyond_the_limits_is_refused(gff14, trim_40mps):
    from gffsim.inputs import Sampled

    # the largest sample decides, not the first: 7.9 deg of trim plus 20 deg passes +25 deg
    samples = Sampled([0.0, 1.0, 2.0], [0.0, math.radians(20.0), 0.0])
    with pytest.raises(InputError, match="beyond the limit"):
        simulate(gff14, trim_40mps, 3.0, elevator=samples)


def test_the_compiled_vehicle_matches_the_adaptive_composition(gff14, trim_40mps):
    # two implementations of the servo, the spool and the fuel: the kernel's (RK4, compiled)
    # and vehicle.py's over Actuator and Engine (DOP853 at rtol 1e-12)
    from gffsim.vehicle import FlightTestSetup

    setup = FlightTestSetup(engine=True, actuator=True, burn_fuel=True)
    kwargs = {
        "elevator": DOUBLET,
        "throttle_increment": step(0.3, 3.0) + step(-0.4, 8.0),
        "setup": setup,
    }
    fixed = simulate(gff14, trim_40mps, 15.0, **kwargs)
    reference = simulate(gff14, trim_40mps, 15.0, rtol=1e-12, atol=1e-14, **kwargs)
    assert fixed.columns == reference.columns
    assert np.abs(fixed.alpha_rad - reference.alpha_rad).max() < 1e-6
    assert np.abs(fixed.thrust_N - reference.thrust_N).max() < 1e-4
    assert np.abs(fixed.extra["fuel_burned_kg"] - reference.extra["fuel_burned_kg"]).max() < 1e-8
    assert np.ptp(fixed.thrust_N) > 30.0  # the spool really moved
    assert np.ptp(fixed.extra["elevator_cmd_rad"] - fixed.elevator_rad) > 1e-3  # the servo lags


def test_fuel_exhaustion_stops_the_compiled_run_where_the_adaptive_one_stops(gff14, trim_40mps):
    from gffsim.vehicle import FlightTestSetup

    thirsty = gff14.replace(engine=dataclasses.replace(gff14.engine, fuel_capacity_kg=0.01))
    setup = FlightTestSetup(engine=True, burn_fuel=True)
    fixed = simulate(thirsty, trim_40mps, 30.0, setup=setup)
    reference = simulate(thirsty, trim_40mps, 30.0, setup=setup, rtol=1e-12, atol=1e-14)
    assert fixed.stop_reason.startswith("fuel exhausted")
    assert fixed.stop_reason == reference.stop_reason
    assert abs(fixed.stop_time_s - reference.stop_time_s) < 1e-6
    # by hand: at the trim thrust the flow is constant, so the 10 g last capacity / flow
    engine = gff14.engine
    fraction = (trim_40mps.thrust_N - gff14.thrust_idle_N) / (
        gff14.thrust_max_N - gff14.thrust_idle_N
    )
    flow = engine.fuel_flow_idle_kgps + fraction * (
        engine.fuel_flow_max_kgps - engine.fuel_flow_idle_kgps
    )
    assert fixed.stop_time_s == pytest.approx(0.01 / flow, rel=1e-9)


def test_samples_on_the_step_ends_equal_those_of_the_continuous_extension(gff14, trim_40mps):
    # at 100 Hz every sample is a step end (only the last step's stages are kept); at 300 Hz
    # two samples in three come from the continuous extension of every step: the shared ones
    # agree, and so does an early stop found inside the last step
    on_ends = simulate(gff14, trim_40mps, 10.0, elevator=DOUBLET, rate_hz=100.0)
    between = simulate(gff14, trim_40mps, 10.0, elevator=DOUBLET, rate_hz=300.0)
    np.testing.assert_allclose(on_ends.states, between.states[::3], rtol=1e-13, atol=1e-13)
    nose_up = step(math.radians(-4.0), 1.0)
    a = simulate(gff14, trim_40mps, 30.0, elevator=nose_up, rate_hz=100.0)
    b = simulate(gff14, trim_40mps, 30.0, elevator=nose_up, rate_hz=300.0)
    assert a.stopped_early and a.stop_time_s == pytest.approx(b.stop_time_s, abs=1e-12)


def test_a_replay_reports_at_each_output_time_the_input_held_there(gff14, trim_40mps):
    from gffsim.dynamics import observations
    from gffsim.inputs import PiecewiseConstant, Sampled

    # samples at k * 0.01 s (np.arange) fall a float after some output times k / 100 Hz: the
    # input held at such a time is the previous sample's, as the signal itself says (read here
    # by PiecewiseConstant's own search), and n_z is the observation model's at those inputs
    t, u = _logged_elevator(6.0)
    replay = simulate(gff14, trim_40mps, 6.0, elevator=Sampled(t, u))
    assert np.count_nonzero(t > replay.time_s[:-1]) > 50
    held = trim_40mps.inputs[0] + PiecewiseConstant(tuple(t), tuple(u))(replay.time_s)
    np.testing.assert_array_equal(replay.elevator_rad, held)
    np.testing.assert_array_equal(replay.thrust_N, trim_40mps.inputs[1])
    expected = observations(replay.states, replay.inputs, gff14)["nz_g"]
    np.testing.assert_allclose(replay.extra["nz_g"], expected, rtol=1e-15, atol=0)


# --- a pilot in the loop ----------------------------------------------------------------------


def test_a_designed_pilot_is_flown_as_given_and_a_mismatched_one_refused(gff14, trim_40mps):
    """A PilotDesign passed in is the one flown (the same run as designing it in simulate);
    one designed without the servo and spool is refused for a run that flies them."""
    from gffsim.errors import InputError
    from gffsim.inputs import doublet
    from gffsim.pilot import Pilot, design_pilot
    from gffsim.vehicle import FlightTestSetup

    setup = FlightTestSetup(engine=True, actuator=True)
    design = design_pilot(gff14, trim_40mps, Pilot(), engine=True, servo=True)
    elevator = doublet(0.01, 1.0, 0.5)
    given = simulate(gff14, trim_40mps, 12.0, elevator=elevator, setup=setup, pilot=design)
    designed = simulate(gff14, trim_40mps, 12.0, elevator=elevator, setup=setup, pilot=Pilot())
    assert given.pilot is design
    np.testing.assert_array_equal(given.table(), designed.table())
    assert "attitude hold 2.5 rad/s" in given.title
    assert given.columns[-2:] == ("pilot_elevator_rad", "pilot_throttle")
    rigid = design_pilot(gff14, trim_40mps, Pilot())
    with pytest.raises(InputError, match="designed with servo False and engine False"):
        simulate(gff14, trim_40mps, 5.0, setup=setup, pilot=rigid)
    with pytest.raises(InputError, match="pilot must be a Pilot or a PilotDesign"):
        simulate(gff14, trim_40mps, 5.0, pilot="hold")
