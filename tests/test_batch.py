"""The batched engine against independent sources: the adaptive integrator, single runs, the
numpy path, and the observation model's own identities."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

import gffsim.batch as batch_module
from gffsim import _numba
from gffsim.aircraft.files import load_aircraft
from gffsim.aircraft.model import stack_aircraft
from gffsim.batch import OUTPUT_NAMES, simulate_batch
from gffsim.errors import InputError
from gffsim.inputs import Sampled, doublet, step
from gffsim.parameters import ParameterSet
from gffsim.simulate import simulate
from gffsim.trim import trim

needs_numba = pytest.mark.skipif(not _numba.available(), reason="numba is not installed")
DOUBLET = doublet(math.radians(1.0), 1.0, 0.5)


@pytest.fixture(scope="module")
def gff():
    return load_aircraft()


@pytest.fixture(scope="module")
def dispersed(gff):
    """Six GFFs with Cm_alpha, Cm_q, mass and I_yy dispersed, each trimmed at 40 m/s, 100 m."""
    ps = ParameterSet(["Cm_alpha_per_rad", "Cm_q_per_rad", "mass_kg", "inertia_yy_kgm2"])
    rng = np.random.default_rng(7)
    base = ps.vector(gff)
    theta = base * (1 + 0.15 * rng.standard_normal((6, 4)))
    theta[:, 0] = base[0] * rng.uniform(0.5, 3.0, 6)  # Cm_alpha from weak to stiff
    aircraft = [ps.aircraft(gff, row) for row in theta]
    trims = [trim(a, 40.0, 100.0) for a in aircraft]
    return aircraft, trims


def test_batch_alpha_matches_adaptive_reference_for_every_dispersed_aircraft(dispersed):
    # evidence of the engine: RK4 at 10 ms within 1e-6 rad of DOP853 at rtol 1e-12
    aircraft, trims = dispersed
    result = simulate_batch(aircraft, trims, 20.0, elevator=DOUBLET, step_s=0.01, histories=6)
    assert result.completed.all()
    np.testing.assert_allclose(result.history_time_s, np.arange(2001) * 0.01, atol=1e-12)
    for i, (a, t) in enumerate(zip(aircraft, trims, strict=True)):
        reference = simulate(a, t, 20.0, elevator=DOUBLET, rtol=1e-12, atol=1e-14)
        error = np.abs(result.history("alpha_rad")[i] - reference.alpha_rad).max()
        assert error < 1e-6, (i, error)
        # and the doublet really moved alpha (so the comparison is not of two flat lines)
        assert np.ptp(reference.alpha_rad) > 1e-3


def test_aircraft_in_a_batch_equals_the_aircraft_alone(dispersed, monkeypatch):
    aircraft, trims = dispersed
    monkeypatch.setattr(batch_module, "_CHUNK", 4)  # rows 4 and 5 fly in a second chunk
    together = simulate_batch(aircraft, trims, 8.0, elevator=DOUBLET, histories=[1, 5])
    for i in range(6):
        alone = simulate_batch(aircraft[i], trims[i], 8.0, elevator=DOUBLET, histories=1)
        for name, values in together.reductions.items():
            assert abs(values[i] - alone.reductions[name][0]) <= 1e-12 * max(1, abs(values[i]))
        np.testing.assert_allclose(together.final_states[i], alone.final_states[0], rtol=1e-12)
        if i in (1, 5):
            row = list(together.history_index).index(i)
            np.testing.assert_allclose(together.histories[row], alone.histories[0], rtol=1e-12)


@needs_numba
def test_numba_and_numpy_paths_agree(dispersed):
    aircraft, trims = dispersed
    runs = [
        simulate_batch(aircraft, trims, 6.0, elevator=DOUBLET, histories=3, backend=backend)
        for backend in ("numba", "numpy")
    ]
    for name in runs[0].reductions:
        np.testing.assert_allclose(
            runs[0].reductions[name], runs[1].reductions[name], rtol=1e-12, atol=1e-12
        )
    np.testing.assert_allclose(runs[0].histories, runs[1].histories, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(runs[0].stop_code, runs[1].stop_code)


def test_reductions_are_the_extremes_of_the_history(gff):
    t = trim(gff, 40.0, 100.0)
    result = simulate_batch(gff, t, 10.0, elevator=DOUBLET, histories=1)
    for j, name in enumerate(OUTPUT_NAMES):
        assert result.reductions[f"{name}_max"][0] == np.max(result.histories[0, :, j])
        assert result.reductions[f"{name}_min"][0] == np.min(result.histories[0, :, j])


def test_observations_in_steady_level_flight_by_hand(gff):
    # unaccelerated flight: the accelerometers read minus gravity in body axes
    # (a_x = g sin theta, a_z = -g cos theta), nothing pitches, gamma is 0
    t = trim(gff, 40.0, 100.0)
    result = simulate_batch(gff, t, 2.0, histories=1)
    y = {name: result.history(name)[0] for name in OUTPUT_NAMES}
    g = 9.80665
    np.testing.assert_allclose(y["ax_mps2"], g * math.sin(t.theta_rad), atol=1e-8)
    np.testing.assert_allclose(y["az_mps2"], -g * math.cos(t.theta_rad), atol=1e-8)
    np.testing.assert_allclose(y["nz_g"], math.cos(t.theta_rad), atol=1e-9)
    np.testing.assert_allclose(y["pitch_accel_radps2"], 0.0, atol=1e-9)
    np.testing.assert_allclose(y["gamma_rad"], 0.0, atol=1e-9)
    np.testing.assert_allclose(y["air_alpha_rad"], y["alpha_rad"], atol=1e-15)


def test_pitch_acceleration_is_the_derivative_of_the_pitch_rate(gff):
    # a second method: central differences of the q history
    t = trim(gff, 40.0, 100.0)
    result = simulate_batch(gff, t, 6.0, elevator=DOUBLET, step_s=0.001, histories=1)
    q, qdot = result.history("pitch_rate_radps")[0], result.history("pitch_accel_radps2")[0]
    time_s = result.history_time_s
    smooth = (time_s > 2.1) & (time_s < 5.9)  # away from the elevator switches
    numeric = np.gradient(q, time_s)
    np.testing.assert_allclose(numeric[smooth], qdot[smooth], atol=2e-5)


def test_stop_time_matches_simulate(gff):
    t = trim(gff, 40.0, 100.0)
    elevator = step(math.radians(-4.0), 1.0)  # nose up, alpha leaves the model's range
    single = simulate(gff, t, 30.0, elevator=elevator)
    assert single.stopped_early and "alpha above" in single.stop_reason
    result = simulate_batch(gff, t, 30.0, elevator=elevator, step_s=0.005)
    assert result.stop_reason[0].startswith("alpha above")
    # found on the continuous extension: within 1e-6 s (measured 1e-9) of simulate's
    assert abs(result.stop_time_s[0] - single.stop_time_s) < 1e-6
    assert result.reductions["alpha_rad_max"][0] >= gff.alpha_max_rad - 1e-9


def test_ground_contact_stops_a_descent(gff):
    t = trim(gff, 40.0, 20.0, gamma_rad=math.radians(-2.0))
    single = simulate(gff, t, 30.0)
    result = simulate_batch(gff, t, 30.0)
    assert result.stop_reason[0] == "ground contact"
    assert abs(result.stop_time_s[0] - single.stop_time_s) < 1e-6
    # by hand, about: a straight path at -2 deg and 40 m/s from 20 m (the denser air near the
    # ground bends it slightly: 0.5 %)
    assert abs(result.stop_time_s[0] / (20.0 / (40.0 * math.sin(math.radians(2.0)))) - 1) < 0.01


def test_sampled_input_and_shared_grid(gff):
    t = trim(gff, 40.0, 100.0)
    times = np.arange(0.0, 5.0, 0.01)
    sampled = Sampled(times, DOUBLET(times))
    a = simulate_batch(gff, t, 5.0, elevator=sampled, histories=1)
    b = simulate_batch(gff, t, 5.0, elevator=DOUBLET, histories=1)
    np.testing.assert_allclose(a.histories, b.histories, rtol=0, atol=1e-13)


def test_history_decimation(gff):
    t = trim(gff, 40.0, 100.0)
    full = simulate_batch(gff, t, 4.0, elevator=DOUBLET, histories=1)
    every = simulate_batch(gff, t, 4.0, elevator=DOUBLET, histories=1, history_every=10)
    np.testing.assert_array_equal(every.history_time_s, full.history_time_s[::10])
    np.testing.assert_array_equal(every.histories[0], full.histories[0, ::10])


@pytest.mark.parametrize(
    ("keywords", "words"),
    [
        ({"step_s": 0.5}, "step_s"),
        ({"step_s": float("nan")}, "step_s"),
        ({"histories": 9}, "histories"),
        ({"history_every": 0}, "history_every"),
        ({"backend": "cuda"}, "backend"),
        ({"turbulence": "moderate"}, "seed"),
    ],
)
def test_bad_arguments_are_named(gff, keywords, words):
    t = trim(gff, 40.0, 100.0)
    with pytest.raises(InputError, match=words):
        simulate_batch(gff, [t, t], 2.0, **keywords)


def test_importing_the_engine_does_not_import_numba():
    code = "import sys, gffsim.batch; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_the_vehicle_in_a_batch_equals_simulate(gff):
    # engine spool, servo and fuel burn: the batch's row and simulate fly the same kernel
    from gffsim.vehicle import FlightTestSetup

    t = trim(gff, 40.0, 100.0)
    throttle = step(0.3, 3.0)
    run = simulate(
        gff,
        t,
        10.0,
        elevator=DOUBLET,
        throttle_increment=throttle,
        setup=FlightTestSetup(engine=True, actuator=True, burn_fuel=True),
    )
    result = simulate_batch(
        gff,
        [t, t],
        10.0,
        elevator=DOUBLET,
        throttle=throttle,
        engine=True,
        actuator=True,
        burn_fuel=True,
        histories=1,
        history_every=10,  # the servo makes 1 ms steps: every tenth is simulate's 100 Hz
    )
    np.testing.assert_allclose(result.history_time_s, run.time_s, atol=1e-12)
    np.testing.assert_allclose(result.history("alpha_rad")[0], run.alpha_rad, atol=1e-12)
    np.testing.assert_allclose(result.history("nz_g")[0], run.extra["nz_g"], atol=1e-10)
    # the peak over every 1 ms step: at or above the peak of the 100 Hz samples, and close
    peak = result.reductions["alpha_rad_max"][1]
    assert run.alpha_rad.max() - 1e-12 <= peak < run.alpha_rad.max() + 1e-5
    # and the engine did something: more throttle, more speed than the rigid aircraft
    rigid = simulate_batch(gff, t, 10.0, elevator=DOUBLET)
    assert result.final_states[0, 0] > rigid.final_states[0, 0] + 1.0


def test_subsystems_the_aircraft_lacks_are_refused(gff):
    t = trim(gff, 40.0, 100.0)
    bare = gff.replace(engine=None, actuator=None)
    with pytest.raises(InputError, match=r"engine=True: the aircraft has no \[engine\] table"):
        simulate_batch(bare, t, 1.0, engine=True)
    with pytest.raises(InputError, match="burn_fuel needs engine=True"):
        simulate_batch(gff, t, 1.0, burn_fuel=True)


def test_the_adaptive_option_agrees_with_the_compiled_batch(dispersed):
    aircraft, trims = dispersed
    kwargs = {"elevator": DOUBLET, "histories": 2}
    compiled = simulate_batch(aircraft[:3], trims[:3], 8.0, **kwargs)
    adaptive = simulate_batch(aircraft[:3], trims[:3], 8.0, method="adaptive", **kwargs)
    np.testing.assert_allclose(adaptive.history_time_s, compiled.history_time_s, atol=1e-12)
    assert np.abs(adaptive.histories - compiled.histories)[:, :, 1].max() < 1e-6  # alpha
    for name in ("alpha_rad_max", "nz_g_max", "altitude_m_min"):
        np.testing.assert_allclose(adaptive.reductions[name], compiled.reductions[name], atol=1e-5)
    # a stacked batch is flown row by row the same way
    stacked = simulate_batch(
        stack_aircraft(aircraft[:3]), trims[:3], 8.0, method="adaptive", **kwargs
    )
    np.testing.assert_array_equal(
        stacked.reductions["alpha_rad_max"], adaptive.reductions["alpha_rad_max"]
    )


def test_turbulent_chunks_stay_within_the_generator_bound(gff, monkeypatch):
    # a long turbulent flight is cut into chunks small enough for the gust generator, and the
    # chunking changes nothing: each aircraft's gusts come from its own seed
    import gffsim.turbulence as turbulence

    t = trim(gff, 40.0, 100.0)
    seeds = np.arange(5) + 11
    whole = simulate_batch(gff, [t] * 5, 2.0, turbulence="moderate", seeds=seeds, histories=5)
    monkeypatch.setattr(turbulence, "MAX_TURBULENCE_SAMPLES", 2 * 401)  # two aircraft a chunk
    cut = simulate_batch(gff, [t] * 5, 2.0, turbulence="moderate", seeds=seeds, histories=5)
    np.testing.assert_array_equal(cut.histories, whole.histories)
    assert np.ptp(whole.history("air_alpha_rad")[0]) > 1e-4  # there is turbulence


def test_a_start_outside_the_limits_is_refused_naming_the_aircraft(gff):
    t = trim(gff, 40.0, 100.0)
    with pytest.raises(InputError, match=r"aircraft 0 starts outside its limits: ground contact"):
        simulate_batch(gff, [t, t], 2.0, ground_altitude_m=150.0)
    slow = np.array([t.state, t.state])
    slow[1, 0] = 4.0
    with pytest.raises(InputError, match=r"aircraft 1 starts outside its limits: airspeed"):
        simulate_batch(gff, slow, 2.0, base_inputs=t.inputs)


def test_one_state_as_a_list_is_one_aircraft(gff):
    t = trim(gff, 40.0, 100.0)
    result = simulate_batch(gff, list(t.state), 1.0, base_inputs=list(t.inputs))
    assert result.count == 1


def test_outputs_at_a_switch_take_the_input_after_it_as_simulate_does(gff):
    # the pitch acceleration jumps with the elevator: at t = 1.0, 1.5 and 2.0 s the sample is
    # the one after the switch, as simulate's (and the adaptive batch's) samples are
    from gffsim.dynamics.longitudinal import observations

    t = trim(gff, 40.0, 100.0)
    doublet2 = doublet(math.radians(2.0), 1.0, 0.5)
    run = simulate(gff, t, 4.0, elevator=doublet2)
    expected = observations(run.states, run.inputs, gff)["pitch_accel_radps2"]
    result = simulate_batch(gff, t, 4.0, elevator=doublet2, histories=1)
    np.testing.assert_allclose(result.history("pitch_accel_radps2")[0], expected, atol=1e-9)
    assert result.reductions["pitch_accel_radps2_max"][0] == pytest.approx(expected.max(), abs=1e-9)


def test_a_stopped_flight_reports_its_state_at_the_stop(gff):
    t = trim(gff, 40.0, 100.0)
    nose_up = step(math.radians(-4.0), 1.0)
    for backend in ("numpy", *(("numba",) if _numba.available() else ())):
        result = simulate_batch(gff, t, 30.0, elevator=nose_up, histories=1, backend=backend)
        stop = result.stop_time_s[0]
        # the peak alpha is the limit's (not a step beyond it), and so is the final state's
        assert abs(result.reductions["air_alpha_rad_max"][0] - gff.alpha_max_rad) < 1e-8
        assert abs(result.final_states[0, 1] - gff.alpha_max_rad) < 1e-8
        flown = result.history_time_s[np.isfinite(result.histories[0, :, 0])]
        assert flown[-1] <= stop < flown[-1] + 0.01


def test_the_step_is_capped_by_the_airframe_time_constants(gff):
    # at 80 m/s the pitch damping is twice as fast: a 50 ms step would cost 1e-5 rad in alpha
    t = trim(gff, 80.0, 100.0)
    result = simulate_batch(gff, t, 2.0, step_s=0.05)
    assert np.diff(result.grid_s).max() < 0.05


@pytest.mark.parametrize(
    ("keywords", "words"),
    [
        ({"turbulence": "light", "seeds": [1.5, 2.5]}, "seeds must be whole numbers"),
        ({"seeds": [1, 2]}, "seeds are the turbulence's"),
        ({"elevator": np.zeros(3)}, "elevator must be a manoeuvre"),
        ({"histories": 2.0}, "histories"),
    ],
)
def test_more_bad_arguments_are_named(gff, keywords, words):
    t = trim(gff, 40.0, 100.0)
    with pytest.raises(InputError, match=words):
        simulate_batch(gff, [t, t], 2.0, **keywords)


def test_the_adaptive_option_bounds_its_histories_before_the_work(gff):
    # 9e6 samples of 12 outputs for 3 aircraft: 2.6 GB, refused before anything is flown
    t = trim(gff, 40.0, 100.0)
    with pytest.raises(InputError, match="GiB"):
        simulate_batch([gff] * 3, [t] * 3, 900.0, step_s=1e-4, histories=3, method="adaptive")
