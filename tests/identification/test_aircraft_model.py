"""Output-error on gffsim's aircraft: the model against independent runs, and recovery.

Independent sources: gffsim.simulate (the one-aircraft loop, not the batch) for the outputs and
for finite-difference sensitivities; closed forms for the initial-state and bias columns and
for the bias a wrong CL_alpha causes; the known truth of synthetic flights for the coverage of
the Cramer-Rao bounds (each estimate within 2 sigma in about 95 % of 20 noise seeds).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gffsim
from gffsim.errors import InputError
from gffsim.flightdata import FlightData
from gffsim.identification.aircraft_model import AircraftModel, identify_aircraft
from gffsim.identification.output_error import ModelDivergedError
from gffsim.identification.synthetic import DEFAULT_NOISE, synthetic_flight
from gffsim.inputs import Sampled, three_two_one_one
from gffsim.parameters import ParameterSet

NAMES = [
    "CD0",
    "CL0",
    "CL_alpha_per_rad",
    "Cm0",
    "Cm_alpha_per_rad",
    "Cm_q_per_rad",
    "Cm_delta_e_per_rad",
]
RATE_HZ = 50.0
DURATION_S = 10.0
OUTPUTS = ("airspeed_mps", "alpha_rad", "theta_rad", "pitch_rate_radps")


@pytest.fixture(scope="module")
def base() -> gffsim.Aircraft:
    return gffsim.load_aircraft("gff14")


@pytest.fixture(scope="module")
def truth_theta(base: gffsim.Aircraft) -> np.ndarray:
    # derivatives that differ from Table 2 of the paper (COB-2021-1010)
    scale = np.array([1.2, 1.0, 1.05, 0.9, 1.5, 1.3, 1.15])
    return ParameterSet(NAMES).vector(base) * scale + np.array([0, 0.01, 0, 0, 0, 0, 0])


@pytest.fixture(scope="module")
def truth(base: gffsim.Aircraft, truth_theta: np.ndarray) -> gffsim.Aircraft:
    return ParameterSet(NAMES).aircraft(base, truth_theta)


@pytest.fixture(scope="module")
def elevator() -> np.ndarray:
    t = np.arange(int(DURATION_S * RATE_HZ) + 1) / RATE_HZ
    return three_two_one_one(math.radians(0.5), 1.0, 0.3)(t)


@pytest.fixture(scope="module")
def clean(truth: gffsim.Aircraft, elevator: np.ndarray) -> FlightData:
    """The truth flown by gffsim.simulate, without noise."""
    return synthetic_flight(truth, elevator, RATE_HZ, noise={})


def noisy(clean: FlightData, seed: int) -> FlightData:
    """The clean flight with the default sensor noise of one seed (the same as
    synthetic_flight's, drawn here once the flight is flown)."""
    rng = np.random.default_rng(seed)
    channels = {
        name: clean[name] + rng.normal(0.0, DEFAULT_NOISE[name], clean.n_samples)
        for name in OUTPUTS
    }
    return clean.with_channels(channels)


def true_start(truth: gffsim.Aircraft) -> np.ndarray:
    return gffsim.trim(truth, 40.0, 100.0).state[:4]


def test_outputs_at_the_truth_are_the_simulate_run(clean, truth_theta, truth, base):
    """The batch model at the true theta and start reproduces gffsim.simulate's flight."""
    model = AircraftModel(base, clean, NAMES, estimate_initial_state=True)
    y = model.outputs(np.r_[truth_theta, true_start(truth)])
    for j, name in enumerate(OUTPUTS):
        np.testing.assert_allclose(y[:, j], clean[name], rtol=0, atol=1e-9)
    assert model.measured.shape == (clean.n_samples, 4)
    assert model.segments == ((0, clean.n_samples),)


@pytest.mark.parametrize("scheme", ["forward", "central"])
def test_sensitivities_against_differences_of_simulate(clean, truth_theta, base, scheme):
    """dy/dtheta against central differences of separate gffsim.simulate runs (h = 1e-5)."""
    model = AircraftModel(base, clean, NAMES, scheme=scheme)
    theta = truth_theta
    _y, s = model.sensitivities(theta)
    assert s.shape == (clean.n_samples, 4, 7)
    ps = ParameterSet(NAMES)
    start = model._manoeuvres[0].start
    elevator = Sampled(clean.time_s, clean["elevator_rad"], "zoh")
    thrust = Sampled(clean.time_s, clean["thrust_N"], "zoh")
    for name in ("CD0", "Cm_q_per_rad", "Cm_alpha_per_rad"):
        j = NAMES.index(name)
        h = 1e-5 * max(abs(theta[j]), 1.0)
        runs = []
        for sign in (1.0, -1.0):
            moved = theta.copy()
            moved[j] += sign * h
            run = gffsim.simulate(
                ps.aircraft(base, moved),
                start,
                DURATION_S,
                base_inputs=[0.0, 0.0],
                elevator=elevator,
                thrust=thrust,
                rate_hz=RATE_HZ,
            )
            runs.append(run.states[:, :4])
        reference = (runs[0] - runs[1]) / (2 * h)
        scale = np.abs(reference).max(axis=0)
        error = np.abs(s[:, :, j] - reference).max(axis=0)
        assert np.all(error <= 2e-5 * scale + 1e-12), (name, error / scale)


def test_initial_state_and_bias_columns_by_hand(clean, truth_theta, base):
    """At t = 0, dy/dx0 is the identity; a bias column is 1 on its output, 0 elsewhere."""
    model = AircraftModel(
        base, clean, ["Cm0"], estimate_initial_state=True, output_biases=["alpha_rad"]
    )
    assert model.parameter_names == (
        "Cm0",
        "initial_airspeed_mps",
        "initial_alpha_rad",
        "initial_theta_rad",
        "initial_pitch_rate_radps",
        "bias_alpha_rad",
    )
    y, s = model.sensitivities(model.theta0)
    np.testing.assert_allclose(s[0, :, 1:5], np.eye(4), atol=1e-8)
    np.testing.assert_array_equal(s[:, 1, 5], 1.0)
    np.testing.assert_array_equal(s[:, [0, 2, 3], 5], 0.0)
    theta = model.theta0.copy()
    theta[5] = 0.01
    np.testing.assert_allclose(model.outputs(theta)[:, 1] - y[:, 1], 0.01, atol=1e-15)


def test_the_start_balances_the_first_sample(clean, truth):
    """Cm0 and CL0 start where the first sample is steady flight: with every other value the
    truth's, that is the truth's own CL0 and Cm0 (the clean flight starts in trim), not the
    model file's."""
    prior = truth.replace(cl0=0.05, cm0=0.0)
    model = AircraftModel(prior, clean, ["CL0", "Cm0"])
    cl0, cm0 = model.theta0
    assert cl0 == pytest.approx(truth.aero.cl0, abs=1e-6)
    assert cm0 == pytest.approx(truth.aero.cm0, abs=1e-6)
    assert model.prior() == {"CL0": 0.05, "Cm0": 0.0}


def test_coverage_of_the_cramer_rao_bounds_over_20_seeds(clean, truth_theta, base):
    """Each derivative within 2 sigma of the truth in about 95 % of 20 noisy flights."""
    within = np.zeros(7)
    pooled = []
    for seed in range(20):
        fit = identify_aircraft(base, noisy(clean, seed), NAMES, estimate_initial_state=True)
        result = fit.result
        assert result.converged, result.reason
        z = (result.theta[:7] - truth_theta) / result.std_error_white[:7]
        within += np.abs(z) < 2
        pooled.extend(z)
    # 95.4 % of 20 is 19.1; P(16 or fewer | 0.954) = 1.6 %: a real miss of the bounds fails
    assert np.all(within >= 17), within
    # the normalised errors have unit spread (a bound too small or too large by 30 % fails)
    assert 0.75 < np.std(pooled) < 1.3


def test_a_wrong_cl_alpha_held_fixed_biases_cl0(clean, truth_theta, base):
    """CL_alpha held 20 % low: CL0 absorbs it, CL0 + CL_alpha alpha_trim stays the trim CL.

    Hand calculation: with the lift matched at the mean alpha of the flight, the estimated CL0
    moves by (CL_alpha,true - CL_alpha,held) x alpha_mean; right CL_alpha: no bias.
    """
    free = [n for n in NAMES if n != "CL_alpha_per_rad"]
    data = noisy(clean, 3)
    ps = ParameterSet(NAMES)
    cl_true = truth_theta[2]
    results = {}
    for label, held in (("right", cl_true), ("wrong", 0.8 * cl_true)):
        fixed = ps.aircraft(base, np.r_[truth_theta[:2], held, truth_theta[3:]])
        fixed = fixed.replace(cl0=base.aero.cl0)
        results[label] = identify_aircraft(fixed, data, free, estimate_initial_state=True)
    right, wrong = results["right"].result, results["wrong"].result
    cl0_true = truth_theta[1]
    k = free.index("CL0")
    assert abs(right.theta[k] - cl0_true) < 3 * right.std_error_white[k]
    shift = (cl_true - 0.8 * cl_true) * float(np.mean(clean["alpha_rad"]))
    assert wrong.theta[k] - cl0_true == pytest.approx(shift, rel=0.1)
    assert abs(wrong.theta[k] - cl0_true) > 10 * wrong.std_error_white[k]


def test_two_manoeuvres_each_with_its_own_start(clean, truth_theta, truth, base):
    """Two windows of one flight fitted together: names, segments, and the truth recovered."""
    first, second = clean.window(0.0, 5.0), clean.window(5.0, 10.0)
    model = AircraftModel(
        base, [first, second], ["Cm0", "Cm_q_per_rad"], estimate_initial_state=True
    )
    assert "initial_alpha_rad[2]" in model.parameter_names
    assert model.segments == ((0, first.n_samples), (first.n_samples, clean.n_samples + 1))
    fit = identify_aircraft(
        truth,
        [noisy(first, 1), noisy(second, 2)],
        ["Cm0", "Cm_q_per_rad"],
        estimate_initial_state=True,
    )
    estimates = fit.result.parameters
    for name in ("Cm0", "Cm_q_per_rad"):
        j = NAMES.index(name)
        assert abs(estimates[name].value - truth_theta[j]) < 3 * estimates[name].std_error_white


def test_a_constant_thrust_estimated_when_the_log_has_none(clean, truth, base):
    """thrust_N as a constant: the trim thrust comes back within 3 sigma."""
    channels = {name: clean[name] for name in clean.names if name != "thrust_N"}
    data = FlightData(clean.time_s, channels, {n: clean.units[n] for n in channels}, source="log")
    fit = identify_aircraft(truth, noisy(data, 4), ["CD0", "thrust_N"], estimate_initial_state=True)
    thrust = fit.result.parameters["thrust_N"]
    assert abs(thrust.value - clean["thrust_N"][0]) < 3 * thrust.std_error_white


def test_the_throttle_drives_the_engine_as_simulate_flies_it(base):
    """inputs elevator_rad, throttle: the spool starts in equilibrium at the first throttle and
    follows the logged throttle; the model reproduces simulate with its engine to 1e-9."""
    from gffsim.vehicle import FlightTestSetup

    trimmed = gffsim.trim(base, 40.0, 100.0)
    t = np.arange(501) / RATE_HZ
    elevator = three_two_one_one(math.radians(0.5), 1.0, 0.3)(t)
    opened = np.where(t >= 4.0, 0.1, 0.0)  # the throttle opened by a tenth at 4 s
    run = gffsim.simulate(
        base,
        trimmed,
        10.0,
        elevator=Sampled(t, elevator, "zoh"),
        throttle_increment=Sampled(t, opened, "zoh"),
        setup=FlightTestSetup(engine=True),
        rate_hz=RATE_HZ,
    )
    channels = {name: run.states[:, k] for k, name in enumerate([*OUTPUTS, "altitude_m"])}
    channels["elevator_rad"] = run.inputs[:, 0]
    channels["throttle"] = trimmed.throttle + opened
    data = FlightData(
        run.time_s, channels, {n: gffsim.flightdata.CHANNEL_UNITS[n] for n in channels}
    )
    model = AircraftModel(
        base, data, ["Cm0"], inputs=["elevator_rad", "throttle"], balance_start=False
    )
    y = model.outputs([base.aero.cm0])
    np.testing.assert_allclose(y, run.states[:, :4], rtol=0, atol=1e-9)
    assert run.inputs[-1, 1] > run.inputs[0, 1] + 10.0  # the spool did move the thrust


def test_a_run_that_leaves_the_alpha_range_raises_model_diverged(clean, base):
    model = AircraftModel(base, clean, ["Cm0"], balance_start=False)
    with pytest.raises(ModelDivergedError, match="alpha"):
        model.outputs([0.06])


def test_bad_names_and_channels_are_one_line_errors(clean, base):
    with pytest.raises(InputError, match=r"unknown parameter 'Cmq'.*Cm_q_per_rad"):
        AircraftModel(base, clean, ["Cmq"])
    with pytest.raises(InputError, match="unknown output 'q'"):
        AircraftModel(base, clean, ["Cm0"], outputs=["q"])
    without = FlightData(
        clean.time_s,
        {n: clean[n] for n in clean.names if n != "thrust_N"},
        {n: clean.units[n] for n in clean.names if n != "thrust_N"},
        source="f.csv",
    )
    with pytest.raises(InputError, match=r"f.csv: no channel 'thrust_N'.*--thrust-N"):
        AircraftModel(base, without, ["Cm0"])
    elevator = np.array(clean["elevator_rad"])
    elevator[100:110] = np.nan
    gappy = clean.with_channels({"elevator_rad": elevator})
    with pytest.raises(InputError, match="'elevator_rad' has a gap"):
        AircraftModel(base, gappy, ["Cm0"])
    with pytest.raises(InputError, match="no \\[engine\\]"):
        AircraftModel(
            base.replace(engine=None), clean, ["Cm0"], inputs=["elevator_rad", "throttle"]
        )


def _wind_tunnel_lift(base: gffsim.Aircraft) -> gffsim.aircraft.AeroTables:
    """A curved, monotone C_L(alpha) table over -10 to 30 deg: the lift bends over above 0 deg
    (at the flights' 4 to 5 deg, C_L is 0.012 below the model file's line), with no stall in the
    table."""
    alpha = np.radians(np.arange(-10.0, 30.01, 2.5))
    bend = np.clip(alpha, 0.0, None)
    lift = base.aero.cl0 + base.aero.cl_alpha_per_rad * alpha - 2.0 * bend**2
    return gffsim.aircraft.AeroTables(tuple(alpha), lift=tuple(lift))


def test_with_a_lift_table_held_fixed_the_fit_recovers_cm_q_and_cm_delta_e(base, elevator):
    """The paper's step with a wind-tunnel C_L table: the table fixed, output-error recovers the
    truth's C_m_q and C_m_delta_e (30 % and 15 % off the model file's) from its clean flight
    (C_m0 estimated too: it balances the start, whose trim elevator is the truth's)."""
    tabulated = base.replace(aero_tables=_wind_tunnel_lift(base))
    truth = tabulated.replace(
        cm_q_per_rad=1.3 * base.aero.cm_q_per_rad,
        cm_delta_e_per_rad=1.15 * base.aero.cm_delta_e_per_rad,
    )
    flight = synthetic_flight(truth, elevator, RATE_HZ, noise={})
    fit = identify_aircraft(tabulated, flight, ["Cm0", "Cm_q_per_rad", "Cm_delta_e_per_rad"])
    estimates = fit.result.parameters
    assert fit.result.converged
    assert estimates["Cm_q_per_rad"].value == pytest.approx(truth.aero.cm_q_per_rad, rel=1e-4)
    assert estimates["Cm_delta_e_per_rad"].value == pytest.approx(
        truth.aero.cm_delta_e_per_rad, rel=1e-4
    )
    assert estimates["Cm0"].value == pytest.approx(truth.aero.cm0, abs=1e-6)
    assert fit.aircraft.aero_tables == tabulated.aero_tables
    with pytest.raises(InputError, match=r"\[aerodynamics.tables\] CL, which replaces it"):
        identify_aircraft(tabulated, flight, ["CL_alpha_per_rad", "Cm_q_per_rad"])


def test_the_start_with_a_lift_table_balances_the_first_sample(base, elevator):
    """With a C_L table, C_m0 starts where the first sample's moment balances (the truth's),
    from the linear C_m terms the table leaves (eq 19)."""
    truth = base.replace(aero_tables=_wind_tunnel_lift(base), cm0=0.03)
    flight = synthetic_flight(truth, elevator, RATE_HZ, noise={})
    model = AircraftModel(truth.replace(cm0=0.0), flight, ["Cm0", "Cm_q_per_rad"])
    assert model.theta0[0] == pytest.approx(0.03, abs=1e-6)
