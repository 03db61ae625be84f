"""The Monte Carlo core: dispersion specs, per-run seed streams, chunks, and a closed form.

Sources: the sampler's mean and standard deviation against the spec within a statistical bound
(4 standard errors: sigma / sqrt(N) for a mean, sigma / sqrt(2 (N - 1)) for a standard
deviation of a normal); the seed streams against numpy's own ``SeedSequence.spawn``; the spread
of the short-period frequency against the linearised prediction d(omega_sp)/d(Cm_alpha) x std,
the derivative by a central difference of the modal analysis and by hand from the two-state
short-period approximation (McRuer, Ashkenas & Graham 1973, omega^2 = Z_alpha M_q / V -
M_alpha); the nominal run against the adaptive simulation :func:`gffsim.simulate.simulate`.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gffsim.analysis.linearize import linearize
from gffsim.analysis.modes import modal_analysis
from gffsim.atmosphere import isa
from gffsim.dynamics.kernel import OUTPUT_NAMES
from gffsim.errors import InputError
from gffsim.inputs import doublet
from gffsim.montecarlo import (
    STATUSES,
    Dispersions,
    MonteCarloPlan,
    chunk_bounds,
    covariance_from_data,
    draw_values,
    fly_chunk,
    parse_dispersion,
    reduction_column,
    run_seeds,
)
from gffsim.simulate import simulate
from gffsim.trim import TrimResult, trim

CONDITION = {"airspeed_mps": 40.0, "altitude_m": 100.0, "gamma_rad": 0.0}


def plan(aircraft, *specs, covariance=None, **changes):
    settings = {**CONDITION, "duration_s": 2.0, "runs": 50}
    settings.update(changes)
    spread = Dispersions(tuple(parse_dispersion(s) for s in specs), covariance)
    return MonteCarloPlan(aircraft, spread, **settings)


# ------------------------------------------------------------------------------- the specs


def test_a_spec_is_read_with_the_theta_name_and_its_moments():
    d = parse_dispersion("Cm_q_per_rad=normal:-1.56:0.3")
    assert (d.name, d.distribution, d.first, d.second) == ("Cm_q_per_rad", "normal", -1.56, 0.3)
    assert (d.mean, d.std) == (-1.56, 0.3)
    u = parse_dispersion("mass_kg=uniform:19:21")
    assert u.mean == 20.0 and u.std == pytest.approx(2 / math.sqrt(12), rel=1e-15)
    assert parse_dispersion("aerodynamics.CD0=uniform:0.02:0.03").name == "CD0"
    assert parse_dispersion("airspeed_mps=normal:40:1").name == "airspeed_mps"
    assert parse_dispersion(u.text) == u  # the text of run.json reads back


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("Cm_q_per_rd=normal:-1.56:0.3", "did you mean 'Cm_q_per_rad'"),
        ("airspeed=normal:40:1", "did you mean 'airspeed_mps'"),
        ("mass_kg=gauss:20:1", "expected NAME=normal:MEAN:STD or NAME=uniform:LOW:HIGH"),
        ("mass_kg", "expected NAME=normal:MEAN:STD"),
        ("mass_kg=normal:20", "two numbers after 'normal:'"),
        ("mass_kg=normal:20:x", "two numbers after 'normal:'"),
        ("mass_kg=normal:20:-1", "STD -1 is negative"),
        ("mass_kg=normal:nan:1", "MEAN nan is not a finite number"),
        ("mass_kg=uniform:21:19", "LOW 21 must be below HIGH 19"),
        ("mass_kg=normal:-5:1", "MEAN -5 is outside the plausible range of mass_kg"),
        ("CD0=uniform:-0.1:0.03", "LOW -0.1 is outside the plausible range of CD0"),
        ("airspeed_mps=uniform:0:40", "LOW 0 is outside the plausible range of airspeed_mps"),
        ("alpha_max_deg=normal:16:1", "give alpha_max_rad, with the numbers in radians"),
    ],
)
def test_a_bad_spec_is_one_line_naming_it(text, words):
    with pytest.raises(InputError) as caught:
        parse_dispersion(text)
    message = str(caught.value)
    assert words in message and "\n" not in message
    assert message.startswith(f"--disperse '{text}'")


def test_a_quantity_dispersed_twice_is_refused():
    with pytest.raises(InputError, match="dispersed by an earlier --disperse"):
        Dispersions((parse_dispersion("CD0=normal:0.025:0.001"),) * 2)
    cov = covariance_from_data(
        {"parameters": ["CD0"], "mean": [0.025], "covariance": [[1e-6]]}, where="c.json"
    )
    with pytest.raises(InputError, match="by --from-covariance already"):
        Dispersions((parse_dispersion("CD0=normal:0.025:0.001"),), cov)


# ----------------------------------------------------------------------------- the sampler

N_DRAWS = 4000


def test_normal_and_uniform_draws_match_their_spec_within_four_standard_errors():
    spread = Dispersions(
        (
            parse_dispersion("Cm_q_per_rad=normal:-1.56:0.3"),
            parse_dispersion("mass_kg=uniform:19:21"),
        )
    )
    values = draw_values(spread, 7, 0, N_DRAWS)
    assert values.shape == (N_DRAWS, 2)
    q, m = values.T
    se_mean, se_std = 1 / math.sqrt(N_DRAWS), 1 / math.sqrt(2 * (N_DRAWS - 1))
    assert abs(q.mean() - -1.56) < 4 * 0.3 * se_mean
    assert abs(q.std(ddof=1) / 0.3 - 1) < 4 * se_std
    sigma_u = 2 / math.sqrt(12)
    assert abs(m.mean() - 20) < 4 * sigma_u * se_mean
    assert 19 <= m.min() and m.max() < 21
    # the standard deviation of a uniform's sample std: kurtosis -1.2, so sqrt(0.8 / (4 N))
    assert abs(m.std(ddof=1) / sigma_u - 1) < 4 * math.sqrt(0.8 / (4 * N_DRAWS))
    assert abs(np.corrcoef(q, m)[0, 1]) < 4 * se_mean  # independent draws


def test_covariance_draws_match_mean_and_covariance_even_when_singular():
    # a correlated pair and a third entry that is an exact combination (rank 2 of 3)
    a = np.array([[0.3, 0.0], [0.12, 0.05], [0.3, 0.05]])
    cov = a @ a.T
    mean = [-1.56, -0.3, 20.0]
    data = {
        "parameters": ["Cm_q_per_rad", "Cm_delta_e_per_rad", "mass_kg"],
        "mean": mean,
        "covariance": cov.tolist(),
    }
    c = covariance_from_data(data, where="id.json")
    assert np.allclose(c.factor @ c.factor.T, cov, rtol=0, atol=1e-15)
    values = draw_values(Dispersions((), c), 3, 0, N_DRAWS)
    sample = np.cov(values.T)
    std = np.sqrt(np.diag(cov))
    for i in range(3):
        assert abs(values[:, i].mean() - mean[i]) < 4 * std[i] / math.sqrt(N_DRAWS)
        for j in range(3):
            # a normal's sample covariance has standard error sqrt((s_ij^2 + s_ii s_jj) / N)
            se = math.sqrt((cov[i, j] ** 2 + cov[i, i] * cov[j, j]) / N_DRAWS)
            assert abs(sample[i, j] - cov[i, j]) < 4 * se, (i, j)


@pytest.mark.parametrize(
    ("change", "words"),
    [
        ({"covariance": [[1.0, 0.5], [0.4, 1.0]]}, "not symmetric"),
        ({"covariance": [[1.0, 2.0], [2.0, 1.0]]}, "not positive semi-definite"),
        ({"covariance": [[1.0, 0.0]]}, "covariance has shape (1, 2); 2 parameters need (2, 2)"),
        ({"mean": [-1.56]}, "mean has shape (1,)"),
        ({"parameters": ["Cm_q_per_rad", "Cm_q_per_rad"]}, "Cm_q_per_rad is named twice"),
        ({"parameters": ["Cm_q_per_rad", "mass"]}, "did you mean 'mass_kg'"),
        ({"mean": [-1.56, -20.0]}, "mean of mass_kg = -20 is outside its plausible range"),
        ({"extra": 1}, "unknown key extra"),
        ({"mean": [-1.56, "x"]}, "mean must hold numbers only"),
    ],
)
def test_a_bad_covariance_is_one_line_naming_the_file(change, words):
    data = {
        "parameters": ["Cm_q_per_rad", "mass_kg"],
        "mean": [-1.56, 20.0],
        "covariance": [[0.09, 0.0], [0.0, 0.25]],
    }
    data.update(change)
    with pytest.raises(InputError) as caught:
        covariance_from_data(data, where="--from-covariance id.json")
    assert words in str(caught.value) and str(caught.value).startswith("--from-covariance id.json")


# --------------------------------------------------------------------------------- seeds


def test_run_seeds_are_numpy_spawned_children_and_independent_of_chunking():
    master, runs = 2024, 40
    children = np.random.SeedSequence(master).spawn(runs)  # numpy's own spawn, run by run
    expected = [
        int(c.spawn(2)[1].generate_state(1, np.uint64)[0] >> np.uint64(1)) for c in children
    ]
    assert run_seeds(master, 0, runs).tolist() == expected
    spread = Dispersions((parse_dispersion("CD0=normal:0.025:0.002"),))
    whole = draw_values(spread, master, 0, runs)
    first_child = [
        np.random.default_rng(c.spawn(2)[0]) for c in np.random.SeedSequence(master).spawn(runs)
    ]
    assert whole[:, 0].tolist() == [0.025 + 0.002 * g.standard_normal() for g in first_child]
    pieces = [draw_values(spread, master, a, b) for a, b in chunk_bounds(runs, 7)]
    assert np.array_equal(np.vstack(pieces), whole)  # bit for bit, whatever the chunks
    assert not np.array_equal(draw_values(spread, master + 1, 0, runs), whole)
    assert len(set(expected)) == runs


def test_chunk_bounds_cover_every_run_once():
    assert chunk_bounds(10, 4) == [(0, 4), (4, 8), (8, 10)]
    assert chunk_bounds(3, 512) == [(0, 3)]


# -------------------------------------------------------------------------------- chunks


def test_a_chunks_rows_do_not_depend_on_the_chunking(gff14):
    p = plan(
        gff14,
        "Cm_q_per_rad=normal:-1.56:0.3",
        "mass_kg=uniform:19:21",
        "airspeed_mps=normal:40:2",
        elevator=doublet(math.radians(1.0), 0.5, 0.3),
        runs=9,
        histories=4,
    )
    whole = fly_chunk(p, 0, 9)
    parts = [fly_chunk(p, a, b) for a, b in ((0, 2), (2, 7), (7, 9))]
    for name, column in whole.columns.items():
        joined = np.concatenate([part.columns[name] for part in parts])
        assert np.array_equal(column, joined), name
    assert tuple(whole.columns) == p.columns
    assert whole.history_runs.tolist() == [0, 1, 2, 3]
    assert np.concatenate([part.history_runs for part in parts]).tolist() == [0, 1, 2, 3]
    assert np.array_equal(whole.histories[2], parts[1].histories[0])


def test_the_nominal_run_matches_the_adaptive_simulation(gff14, trim_40mps):
    """Zero spread: every run is the nominal GFF, whose peaks the adaptive DOP853 run gives."""
    elevator = doublet(math.radians(1.0), 1.0, 0.5)
    p = plan(gff14, "CD0=normal:0.025:0", elevator=elevator, duration_s=6.0, runs=3)
    chunk = fly_chunk(p, 0, 3)
    reference = simulate(gff14, trim_40mps, 6.0, elevator=elevator, rate_hz=1000.0)
    assert chunk.columns["status"].tolist() == ["flown"] * 3
    assert chunk.columns["stop_reason"].tolist() == ["completed"] * 3
    alpha, q = reference.alpha_rad, reference.pitch_rate_radps
    # 1 ms samples of the reference against the 10 ms step ends of the batch: within the
    # peak's curvature over half a sample (q: about 3e-4 rad/s here)
    assert chunk.columns["alpha_max_rad"] == pytest.approx(alpha.max(), abs=2e-5)
    assert chunk.columns["alpha_min_rad"] == pytest.approx(alpha.min(), abs=2e-5)
    assert chunk.columns["pitch_rate_min_radps"] == pytest.approx(q.min(), abs=1e-3)
    assert chunk.columns["altitude_min_m"] == pytest.approx(reference.altitude_m.min(), abs=1e-3)
    assert chunk.columns["trim_elevator_rad"] == pytest.approx(trim_40mps.elevator_rad, abs=1e-12)
    assert chunk.columns["trim_thrust_N"] == pytest.approx(trim_40mps.thrust_N, rel=1e-10)


def test_runs_not_flown_say_why_and_hold_no_value(gff14):
    # airspeeds from 30 to 120 m/s: the fast end needs more than the 160 N of the GFF
    p = plan(gff14, "airspeed_mps=uniform:30:120", "mass_kg=normal:1:2", runs=40)
    chunk = fly_chunk(p, 0, 40)
    status, reason = chunk.columns["status"], chunk.columns["stop_reason"]
    assert set(status) <= set(STATUSES)
    mass, speed = chunk.columns["mass_kg"], chunk.columns["airspeed_mps"]
    outside = mass < 0.01  # the model file's range of mass_kg: 0.01 to 1,000,000 kg
    assert outside.any() and np.array_equal(status == "outside range", outside)
    for i in np.flatnonzero(outside):
        assert reason[i].startswith(f"mass_kg = {mass[i]:.6g} drawn outside its plausible range")
    no_trim = status == "no trim"
    assert no_trim.any()
    assert set(reason[no_trim]) <= {"no trim: thrust_above_max", "no trim: alpha_above_range"}
    # by hand: a 1 kg GFF at 120 m/s needs C_L ~ 0.001, and its drag C_D0 q S alone is
    # 0.025 x 0.5 x 1.213 x 120^2 x 0.92 = 201 N, above the maximum thrust of 160 N
    drag_120 = 0.025 * 0.5 * float(isa(100.0).density_kgpm3) * 120.0**2 * gff14.wing_area_m2
    assert drag_120 > gff14.thrust_max_N
    assert np.all(status[(speed > 115) & ~outside] == "no trim")
    flown = status == "flown"
    assert flown.any()
    for name in (reduction_column(y, w) for y in OUTPUT_NAMES for w in ("max", "min")):
        assert np.array_equal(chunk.valid[name], flown), name
        assert np.all(np.isfinite(chunk.columns[name]))  # never NaN, even where missing
    assert np.array_equal(chunk.valid["trim_alpha_rad"], flown)


def test_an_elevator_input_beyond_a_runs_limit_is_not_flown(gff14):
    # trim elevator of the GFF at 40 m/s is +7.9 deg; +-20 deg of doublet reaches +27.9 deg
    p = plan(gff14, "CD0=normal:0.025:0", elevator=doublet(math.radians(20.0), 0.5, 0.3), runs=2)
    chunk = fly_chunk(p, 0, 2)
    assert chunk.columns["status"].tolist() == ["elevator limit"] * 2
    assert "plus the input reaches +27.9" in chunk.columns["stop_reason"][0]


# ------------------------------------------------------------------------ the closed form


def short_period_wn(aircraft, trimmed):
    return modal_analysis(linearize(aircraft, trimmed)).short_period.wn_radps


def test_the_spread_of_the_short_period_frequency_matches_the_linearised_prediction(gff14):
    """Cm_alpha ~ N(-0.0121, 0.002^2) over 400 runs: std(omega_sp) = |d omega_sp / d Cm_alpha|
    x std(Cm_alpha). Each run's omega_sp comes from the modal analysis about the run's own trim
    (the alpha, elevator and thrust that the Monte Carlo solved)."""
    mean, sigma, runs = -0.0121, 0.002, 400
    p = plan(gff14, f"Cm_alpha_per_rad=normal:{mean}:{sigma}", duration_s=0.2, runs=runs)
    chunk = fly_chunk(p, 0, runs)
    c = chunk.columns
    assert set(c["status"]) == {"flown"}
    base = p.aircraft
    omegas = []
    for i in range(runs):
        aircraft = base.replace(cm_alpha_per_rad=float(c["Cm_alpha_per_rad"][i]))
        alpha = float(c["trim_alpha_rad"][i])
        trimmed = TrimResult(
            aircraft,
            40.0,
            100.0,
            0.0,
            alpha,
            alpha,
            float(c["trim_elevator_rad"][i]),
            float(c["trim_thrust_N"][i]),
            np.zeros(3),
        )
        omegas.append(short_period_wn(aircraft, trimmed))
    omegas = np.array(omegas)

    def wn(cm_alpha):
        aircraft = base.replace(cm_alpha_per_rad=cm_alpha)
        return short_period_wn(aircraft, trim(aircraft, 40.0, 100.0))

    h = 1e-4
    slope = (wn(mean + h) - wn(mean - h)) / (2 * h)  # central difference of the modal analysis
    # by hand, two-state short period: d(omega^2)/d(Cm_alpha) = -q S c / I_yy, so
    # d(omega)/d(Cm_alpha) = -q S c / (2 I_yy omega) with the two-state omega
    two_state = modal_analysis(linearize(base, trim(base, 40.0, 100.0))).short_period_two_state
    dynamic_pressure = 0.5 * float(isa(100.0).density_kgpm3) * 40.0**2
    hand = (
        -dynamic_pressure
        * base.wing_area_m2
        * base.mean_chord_m
        / (2 * base.inertia_yy_kgm2 * two_state.wn_radps)
    )
    assert slope == pytest.approx(hand, rel=0.02)  # measured 1.3 %: the phugoid coupling
    drawn = c["Cm_alpha_per_rad"].std(ddof=1)
    # the drawn spread against the spec (statistics), then omega's against the drawn (the
    # linearisation alone, measured 0.05 %)
    assert abs(drawn / sigma - 1) < 4 / math.sqrt(2 * (runs - 1))
    assert omegas.std(ddof=1) == pytest.approx(abs(slope) * drawn, rel=0.005)
    assert abs(omegas.std(ddof=1) / (abs(slope) * sigma) - 1) < 4 / math.sqrt(2 * (runs - 1))


def test_turbulence_differs_run_by_run_and_not_with_the_chunking(gff14):
    """No dispersion but turbulence: identical aircraft, so every difference between runs is
    their own gusts, from their own seeds; a run meets the same gusts in any chunk."""
    p = plan(gff14, "CD0=normal:0.025:0", turbulence="moderate", duration_s=3.0, runs=6)
    whole = fly_chunk(p, 0, 6)
    parts = [fly_chunk(p, 0, 1), fly_chunk(p, 1, 6)]
    alpha = whole.columns["alpha_max_rad"]
    assert np.array_equal(alpha, np.concatenate([part.columns["alpha_max_rad"] for part in parts]))
    assert np.unique(alpha).size == 6  # six seeds, six flights
    still = fly_chunk(plan(gff14, "CD0=normal:0.025:0", duration_s=3.0, runs=6), 0, 6)
    assert np.unique(still.columns["alpha_max_rad"]).size == 1
    # the ramp-in starts each run in still air at its trim: the peaks lie above it
    assert np.all(alpha > still.columns["alpha_max_rad"][0])


def test_a_run_that_meets_the_ground_keeps_its_history_up_to_the_stop(gff14):
    # 1 m up, +2 deg of elevator (nose down) from 0.2 s: the GFF descends into the ground
    p = plan(gff14, "CD0=normal:0.025:0", altitude_m=1.0, duration_s=6.0, runs=2, histories=1,
             elevator=doublet(math.radians(2.0), 0.2, 2.0))  # fmt: skip
    chunk = fly_chunk(p, 0, 2)
    assert chunk.columns["stop_reason"].tolist() == ["ground contact"] * 2
    stop = chunk.columns["stop_time_s"][0]
    assert 0.2 < stop < 6.0
    n = int(chunk.history_length[0])
    kept = chunk.histories[0, :n]
    assert np.all(np.isfinite(kept))
    # the last kept sample is the last step end before the ground (the stop is inside the
    # next step), and the summary's extremes include the state at the stop: on the ground
    assert chunk.history_time_s[n - 1] <= stop < chunk.history_time_s[n - 1] + 0.01
    altitude = kept[:, OUTPUT_NAMES.index("altitude_m")]
    assert altitude[-1] > 0.0
    assert abs(chunk.columns["altitude_min_m"][0]) < 1e-3
    assert chunk.columns["alpha_max_rad"][0] >= kept[:, OUTPUT_NAMES.index("alpha_rad")].max()


def test_the_engine_servo_and_fuel_fly_as_in_simulate(gff14, trim_40mps):
    """With no spread, each run is the GFF with its spool, servo and fuel burn, which
    :func:`gffsim.simulate.simulate` flies adaptively (DOP853) through the same inputs."""
    from gffsim.inputs import step
    from gffsim.vehicle import FlightTestSetup

    elevator, throttle = doublet(math.radians(2.0), 1.0, 0.5), step(0.3, 2.0)
    p = plan(gff14, "CD0=normal:0.025:0", elevator=elevator, throttle=throttle, engine=True,
             actuator=True, burn_fuel=True, duration_s=6.0, runs=2,
             step_s=0.02 * gff14.actuator.time_constant_s)  # fmt: skip
    chunk = fly_chunk(p, 0, 2)
    setup = FlightTestSetup(engine=True, actuator=True, burn_fuel=True)
    reference = simulate(gff14, trim_40mps, 6.0, elevator=elevator, throttle_increment=throttle,
                         setup=setup, rate_hz=2000.0, method="adaptive")  # fmt: skip
    assert chunk.columns["status"].tolist() == ["flown"] * 2
    assert chunk.columns["alpha_max_rad"] == pytest.approx(reference.alpha_rad.max(), abs=2e-6)
    assert chunk.columns["alpha_min_rad"] == pytest.approx(reference.alpha_rad.min(), abs=2e-6)
    speed = reference.airspeed_mps
    assert chunk.columns["airspeed_max_mps"] == pytest.approx(speed.max(), abs=1e-4)
    # the servo's lag and the spool change the answer: the rigid aircraft peaks elsewhere
    rigid = fly_chunk(plan(gff14, "CD0=normal:0.025:0", elevator=elevator, duration_s=6.0,
                           runs=1), 0, 1)  # fmt: skip
    assert abs(rigid.columns["alpha_max_rad"][0] - reference.alpha_rad.max()) > 1e-4


def test_a_throttle_input_beyond_idle_or_maximum_is_not_flown(gff14, trim_40mps):
    from gffsim.inputs import step

    # the GFF's trim throttle at 40 m/s is 0.147 (the trim's own, TrimResult.throttle): +0.9
    # passes 1, and -0.2 passes 0
    base = trim_40mps.throttle
    assert base == pytest.approx(0.147, abs=5e-4)
    for amplitude in (0.9, -0.2):
        p = plan(gff14, "CD0=normal:0.025:0", throttle=step(amplitude, 1.0), engine=True, runs=2)
        chunk = fly_chunk(p, 0, 2)
        assert chunk.columns["status"].tolist() == ["throttle limit"] * 2
        words = f"trim throttle {base:.3f} plus the input reaches {base + amplitude:.3f}"
        assert words in chunk.columns["stop_reason"][0]
    p = plan(gff14, "CD0=normal:0.025:0", throttle=step(0.5, 1.0), engine=True, runs=1)
    assert fly_chunk(p, 0, 1).columns["status"].tolist() == ["flown"]
    with pytest.raises(InputError, match="needs the engine"):
        plan(gff14, "CD0=normal:0.025:0", throttle=step(0.1, 1.0))


def test_turbulent_runs_beyond_the_gust_limit_are_flown_and_unchanged(gff14, monkeypatch):
    """The engine reads each run's gusts at 2 n + 1 times, at most MAX_TURBULENCE_SAMPLES per
    call of the gust generator: with that limit lowered to 1,000, 3 s runs (601 times each) are
    cut into calls of one run, and every row is the one a single call gives."""
    import gffsim.turbulence

    p = plan(gff14, "Cm_q_per_rad=normal:-1.56:0.3", turbulence="light", duration_s=3.0,
             runs=4, histories=3)  # fmt: skip
    together = fly_chunk(p, 0, 4)
    monkeypatch.setattr(gffsim.turbulence, "MAX_TURBULENCE_SAMPLES", 1000)
    split = fly_chunk(p, 0, 4)
    for name, column in together.columns.items():
        assert np.array_equal(column, split.columns[name]), name
    assert np.array_equal(together.histories, split.histories)
    assert split.history_runs.tolist() == [0, 1, 2]


# ------------------------------------------------------------------------------- the pilot


def test_a_piloted_run_is_simulate_with_the_pilot_at_its_own_trim(gff14):
    """Run 2 of a piloted Monte Carlo (still air) is gffsim simulate of its own aircraft (mass
    drawn), from its own trim, with the pilot designed there; in turbulence the piloted runs
    meet the gusts of the fixed-controls ones (the same seeds, the same generator)."""
    from gffsim.pilot import Pilot

    elevator = doublet(math.radians(1.0), 1.0, 0.5)
    p = plan(
        gff14,
        "mass_kg=uniform:18:22",
        elevator=elevator,
        duration_s=20.0,
        runs=3,
        histories=3,
        pilot=Pilot(),
    )
    chunk = fly_chunk(p, 0, 3)
    assert chunk.columns["status"].tolist() == ["flown"] * 3
    mass = float(chunk.columns["mass_kg"][2])
    aircraft = gff14.replace(mass_kg=mass)
    alone = simulate(
        aircraft, trim(aircraft, 40.0, 100.0), 20.0, elevator=elevator, rate_hz=100.0, pilot=Pilot()
    )
    assert chunk.columns["altitude_min_m"][2] == pytest.approx(alone.altitude_m.min(), abs=1e-9)
    assert chunk.columns["airspeed_max_mps"][2] == pytest.approx(alone.airspeed_mps.max(), abs=1e-9)
    height = chunk.histories[2, :, OUTPUT_NAMES.index("altitude_m")]
    np.testing.assert_allclose(height, alone.altitude_m, atol=1e-9)
    assert np.ptp(chunk.columns["altitude_min_m"]) > 1e-4  # the masses differ
    # the same turbulence as without the pilot: before the first sample's command moves the
    # elevator the runs are the same (the pilot starts at the trim)
    rough = {"turbulence": "moderate", "duration_s": 0.01, "runs": 3, "elevator": elevator}
    held = fly_chunk(plan(gff14, "mass_kg=uniform:18:22", **rough, pilot=Pilot()), 0, 3)
    fixed = fly_chunk(plan(gff14, "mass_kg=uniform:18:22", **rough), 0, 3)
    np.testing.assert_allclose(
        held.columns["air_alpha_max_rad"], fixed.columns["air_alpha_max_rad"], rtol=0, atol=1e-12
    )
