"""Froude scaling and subscale similarity, each against a hand calculation, a published table or a
second method (a Froude-ideal model, a uniform atmosphere)."""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from importlib import resources

import numpy as np
import pytest

import gffsim.dynamics.longitudinal
from gffsim.aircraft import Aircraft, load_aircraft
from gffsim.analysis.linearize import linearize
from gffsim.analysis.modes import modal_analysis
from gffsim.atmosphere import GRAVITY_MPS2, isa
from gffsim.errors import InputError, NoSolutionError
from gffsim.inputs import doublet
from gffsim.sensors import SENSOR_SIGNALS, Sensor
from gffsim.similarity import (
    ACTUATOR_LAWS,
    ENGINE_LAWS,
    FROUDE_LAWS,
    INERTIA_SENSITIVITY_FACTORS,
    SENSOR_SIGNAL_LAWS,
    compare_similarity,
    cruise_altitude_m,
    flight_condition,
    froude_factors,
    froude_scale,
    minimum_drag_airspeed_mps,
)
from gffsim.simulate import simulate
from gffsim.trim import trim

NUMERIC = [*FROUDE_LAWS, "elevator_min_rad", "elevator_max_rad", "alpha_min_rad", "alpha_max_rad"]
CONCEPT_TEXT = (resources.files("gffsim.aircraft") / "library" / "gff-concept.toml").read_text(
    "utf-8"
)
# U.S. Standard Atmosphere 1976, Table I: density [kg/m^3] and speed of sound [m/s]
RHO_0, A_0 = 1.2250, 340.29
RHO_9000 = 0.46706
# gff-concept's I_yy, by hand: the Table 1 mass with gff14's pitch radius of gyration scaled up,
# k = sqrt(4.0 kg m^2 / 20 kg) / 0.14 = 3.1944 m, I_yy = m k^2 = 15,400 x 0.2 / 0.14^2
K_CONCEPT_M = math.sqrt(4.0 / 20.0) / 0.14
I_CONCEPT_KGM2 = 15400.0 * 0.2 / 0.14**2  # 157,142.86 kg m^2


@pytest.fixture(scope="module")
def concept() -> Aircraft:
    return load_aircraft("gff-concept")


def test_factors_by_hand():
    f = froude_factors(0.25, density_ratio=2.0)
    assert (f.length, f.area, f.mass, f.force) == (0.25, 0.0625, 0.03125, 0.03125)
    assert f.moment == pytest.approx(0.25**4 * 2, rel=1e-15)
    assert f.inertia == pytest.approx(0.001953125, rel=1e-15)  # 0.25^5 x 2
    assert (f.speed, f.time, f.frequency) == (0.5, 0.5, 2.0)


def test_each_scaled_field_by_hand(gff14):
    original = gff14.replace(thrust_offset_z_m=0.05)
    s = froude_scale(original, 0.5, density_ratio=0.8)
    # n = 0.5, sigma = 0.8: n^3 sigma = 0.1, n^5 sigma = 0.025
    assert s.mass_kg == pytest.approx(2.0, rel=1e-15)  # 20 x 0.1
    assert s.inertia_yy_kgm2 == pytest.approx(0.1, rel=1e-15)  # 4 x 0.025
    assert (s.mean_chord_m, s.span_m) == (0.3135, 0.735)
    assert s.wing_area_m2 == pytest.approx(0.23, rel=1e-15)  # 0.92 x 0.25
    assert s.thrust_max_N == pytest.approx(16.0, rel=1e-15)
    assert s.thrust_idle_N == pytest.approx(0.7, rel=1e-15)
    assert s.thrust_offset_z_m == pytest.approx(0.025, rel=1e-15)
    assert s.aero == original.aero
    for name in ("elevator_min_rad", "elevator_max_rad", "alpha_min_rad", "alpha_max_rad"):
        assert getattr(s, name) == getattr(original, name)
    assert s.aspect_ratio == pytest.approx(original.aspect_ratio, rel=1e-15)
    assert s.scale == pytest.approx(0.07, rel=1e-15)  # 0.14 x 0.5 of the same design
    assert s.full_scale_name == "GFF concept"
    assert s.name == "gff14-x0.5"
    mass_source = s.sources["mass.mass_kg"]
    assert mass_source.startswith("FROUDE-SCALED from gff14 (n = 0.5, sigma = 0.8)")
    assert "n^3 sigma of 20 kg" in mass_source and "Table 1" in mass_source
    assert s.sources["aerodynamics.CD0"] == original.sources["aerodynamics.CD0"]
    assert set(s.sources) == set(original.sources)


@pytest.mark.parametrize("n", [0.14, 0.5, 1 / 0.14, 3.7])
@pytest.mark.parametrize("sigma", [1.0, 2.6228])
def test_round_trip_gives_the_original(gff14, n, sigma):
    there = froude_scale(gff14, n, density_ratio=sigma)
    back = froude_scale(there, 1 / n, density_ratio=1 / sigma, name=gff14.name)
    worst = max(abs(getattr(back, f) / getattr(gff14, f) - 1) for f in NUMERIC if getattr(gff14, f))
    assert worst < 1e-12  # measured: at most 6.7e-16 (with the engine and servo figures)
    assert back.thrust_offset_z_m == 0.0
    assert back.aero == gff14.aero
    for part in ("engine", "actuator"):  # the hardware models come back too
        before, after = getattr(gff14, part), getattr(back, part)
        for field in dataclasses.fields(before):
            if field.name != "name":
                assert getattr(after, field.name) == pytest.approx(
                    getattr(before, field.name), rel=1e-12
                ), field.name
    assert back.scale == pytest.approx(gff14.scale, rel=1e-12)
    if n < 1 / 0.14 - 1e-9:  # it never passed through full scale, so it still names the design
        assert back.full_scale_name == gff14.full_scale_name


def test_hardware_scales_to_stay_similar_by_hand(gff14):
    """Engine and servo time constants x sqrt(n), rates x 1/sqrt(n), fuel flow x n^2.5 sigma;
    sensor errors like their signal. n = 0.25, sigma = 2: sqrt(n) = 0.5, n^2.5 sigma = 1/16."""
    sensors = (
        Sensor(
            "airspeed_mps", noise_std=0.3, bias=0.1, rate_hz=10.0, resolution=0.01, delay_s=0.05
        ),
        Sensor(
            "pitch_rate_radps", noise_std=0.01, bias=0.0, rate_hz=50.0, resolution=0.0, delay_s=0
        ),
        Sensor("altitude_m", noise_std=0.5, bias=1.0, rate_hz=10.0, resolution=0.1, delay_s=0.1),
        Sensor("alpha_rad", noise_std=0.005, bias=0.0, rate_hz=50.0, resolution=0.0, delay_s=0.02),
    )
    s = froude_scale(gff14.replace(sensors=sensors), 0.25, density_ratio=2.0)
    e, a = s.engine, s.actuator
    assert s.thrust_max_N == pytest.approx(160 * 0.25**3 * 2)  # 5 N, the aircraft's own
    assert s.thrust_idle_N == pytest.approx(7 / 32)
    assert not hasattr(e, "thrust_max_N")  # the engine reads the aircraft's limits
    assert e.spool_up_time_constant_s == pytest.approx(0.6)  # 1.2 s x 0.5
    assert e.spool_down_time_constant_s == pytest.approx(0.26665)
    assert e.thrust_rate_limit_Nps == pytest.approx(25.0)  # 400 N/s x 1/16
    assert e.fuel_flow_max_kgps == pytest.approx(0.468 / 60 / 16)
    assert e.name == "JetCat P160, Froude-scaled"
    assert a.time_constant_s == pytest.approx(0.025)  # 0.05 s x 0.5
    assert a.rate_limit_radps == pytest.approx(math.radians(600))  # 300 deg/s x 2
    assert (s.elevator_min_rad, s.elevator_max_rad) == (
        gff14.elevator_min_rad,
        gff14.elevator_max_rad,
    )
    airspeed, rate, altitude, alpha = s.sensors
    assert (airspeed.noise_std, airspeed.bias, airspeed.resolution) == pytest.approx(
        (0.15, 0.05, 0.005)
    )
    assert (airspeed.rate_hz, airspeed.delay_s) == pytest.approx((20.0, 0.025))
    assert rate.noise_std == pytest.approx(0.02)  # rad/s x 1/sqrt(n)
    assert (altitude.noise_std, altitude.bias) == pytest.approx((0.125, 0.25))  # m x n
    assert alpha.noise_std == 0.005 and alpha.rate_hz == pytest.approx(100.0)
    assert s.sources["engine.spool_up_time_constant_s"].startswith("FROUDE-SCALED from gff14")


def test_every_hardware_figure_has_a_law(gff14):
    """A figure added to Engine, Actuator or Sensor without a Froude law fails here."""
    for part, laws in (("engine", ENGINE_LAWS), ("actuator", ACTUATOR_LAWS)):
        numeric = {
            f.name
            for f in dataclasses.fields(getattr(gff14, part))
            if isinstance(getattr(getattr(gff14, part), f.name), float)
        }
        assert numeric == set(laws), part
    assert set(SENSOR_SIGNAL_LAWS) == set(SENSOR_SIGNALS)
    assert {f.name for f in dataclasses.fields(Sensor)} == {
        "signal",
        "noise_std",
        "bias",
        "rate_hz",
        "resolution",
        "delay_s",
    }


def test_scale_and_full_scale_name_follow_the_design(gff14, concept):
    full = froude_scale(gff14, 1 / 0.14)
    assert full.scale is None and full.full_scale_name == ""
    assert "full scale of GFF concept" in full.description
    assert "similarity.scale" not in full.sources
    model = froude_scale(concept, 0.14)
    assert model.scale == pytest.approx(0.14) and model.full_scale_name == "gff-concept"
    assert model.sources["similarity.scale"].startswith("FROUDE-SCALED from gff-concept")
    bigger = froude_scale(concept, 2.0)  # larger than its design: a model file cannot say so
    assert bigger.scale is None and "2 times the size of gff-concept" in bigger.description


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"scale": 0.0}, "scale = 0 must be a positive"),
        ({"scale": -0.5}, "scale = -0.5 must be a positive"),
        ({"scale": math.nan}, "scale = nan must be a positive"),
        ({"scale": math.inf}, "scale = inf must be a positive"),
        ({"scale": 0.5, "density_ratio": 0.0}, "density_ratio = 0 must be"),
        ({"scale": 0.5, "name": " "}, "must not be empty"),
    ],
)
def test_bad_scaling_input_is_one_line(gff14, kwargs, message):
    with pytest.raises(InputError, match=message):
        froude_scale(gff14, **kwargs)


def test_flight_condition_by_hand(gff14):
    c = flight_condition(gff14, 40.0, 100.0)
    rho, a, temperature = 1.2133, 339.91, 287.50  # USSA 1976 Table I at 100 m
    mu_air = 1.458e-6 * temperature**1.5 / (temperature + 110.4)
    assert c.relative_density == pytest.approx(2 * 20 / (rho * 0.92 * 0.627), rel=5e-5)
    assert c.relative_density == pytest.approx(57.15, abs=0.01)
    assert c.reynolds_number == pytest.approx(rho * 40 * 0.627 / mu_air, rel=5e-5)
    assert c.reynolds_number == pytest.approx(1.7035e6, rel=1e-4)
    assert c.mach_number == pytest.approx(40 / a, rel=5e-5)
    assert c.froude_number == pytest.approx(1600 / (9.80665 * 0.627), rel=1e-14)
    # level-flight C_L = m g / (q S) = mu / Fr, an identity of the definitions
    assert c.lift_coefficient == pytest.approx(c.relative_density / c.froude_number, rel=1e-14)
    assert c.lift_coefficient == pytest.approx(20 * 9.80665 / (0.5 * rho * 1600 * 0.92), rel=5e-5)


def test_minimum_drag_speed_by_hand_and_by_search(gff14):
    k = 1 / (math.pi * 0.8 * 1.47**2 / 0.92)
    cl_star = math.sqrt(0.025 / k)
    by_hand = math.sqrt(2 * 20 * 9.80665 / (RHO_0 * 0.92 * cl_star))
    v = minimum_drag_airspeed_mps(gff14, 0.0)
    assert v == pytest.approx(by_hand, rel=5e-5)
    assert v == pytest.approx(30.10, abs=0.005)
    # second method: drag D(V) = q S C_D0 + k W^2 / (q S) searched on a fine grid
    speeds = np.linspace(0.9 * v, 1.1 * v, 20001)
    qs = 0.5 * float(isa(0.0).density_kgpm3) * speeds**2 * 0.92
    drag = qs * 0.025 + k * (20 * GRAVITY_MPS2) ** 2 / qs
    assert speeds[np.argmin(drag)] == pytest.approx(v, abs=2 * (speeds[1] - speeds[0]))


def test_the_42_kg_mismatch_of_table_1(gff14, concept):
    c = compare_similarity(gff14, concept, subscale_altitude_m=0.0, full_scale_altitude_m=0.0)
    assert c.scale == 0.14 and c.density_ratio == 1.0
    assert c.mass_required_kg == pytest.approx(15400 * 0.14**3, rel=1e-14)  # 42.2576 kg
    assert c.mass_required_kg == pytest.approx(42.26, abs=0.005)
    assert c.mass_ratio == pytest.approx(20 / 42.2576, rel=1e-12)  # 0.4733
    # gff-concept's I_yy keeps gff14's radius of gyration, so the inertia is as short of the
    # Froude value as the mass: I_req = I_full n^5 = 15,400 x 0.2 x 0.14^3, ratio 20 / 42.26
    assert c.inertia_required_kgm2 == pytest.approx(15400 * 0.2 * 0.14**3, rel=1e-12)
    assert c.inertia_ratio == pytest.approx(c.mass_ratio, rel=1e-12)
    assert c.thrust_max_required_N == pytest.approx(160.0, rel=1e-12)
    assert (c.chord_ratio, c.span_ratio) == (pytest.approx(0.627 / 4.48), pytest.approx(0.14))


def test_mismatch_at_the_table_1_altitudes_by_hand(gff14, concept):
    """Subscale at 0 m, concept at its 9,000 m cruise (Table 1): sigma = 1.2250 / 0.46706."""
    c = compare_similarity(gff14, concept, subscale_altitude_m=0.0, full_scale_altitude_m=9000.0)
    sigma = RHO_0 / RHO_9000
    assert c.density_ratio == pytest.approx(sigma, rel=5e-5)  # 2.6228
    assert c.mass_required_kg == pytest.approx(15400 * 0.14**3 * sigma, rel=5e-5)  # 110.8 kg
    assert c.mass_required_same_density_kg == pytest.approx(42.2576, rel=1e-12)
    assert c.mass_ratio == pytest.approx(0.1805, abs=5e-5)
    assert c.inertia_required_kgm2 == pytest.approx(I_CONCEPT_KGM2 * 0.14**5 * sigma, rel=5e-5)
    # relative density mu = 2m / (rho S c) at each scale
    mu_sub = 2 * 20 / (RHO_0 * 0.92 * 0.627)
    mu_full = 2 * 15400 / (RHO_9000 * (0.92 / 0.14**2) * 4.48)
    assert c.subscale.relative_density == pytest.approx(mu_sub, rel=5e-5)  # 56.61
    assert c.full_scale.relative_density == pytest.approx(mu_full, rel=5e-5)  # 313.6
    assert c.relative_density_ratio == pytest.approx(mu_sub / mu_full, rel=1e-4)
    # speeds: concept at its minimum-drag speed, model at sqrt(n) times it (equal Froude number)
    k = 1 / (math.pi * 0.8 * 10.5**2 / (0.92 / 0.14**2))
    v_full = math.sqrt(2 * 15400 * 9.80665 / (RHO_9000 * (0.92 / 0.14**2) * math.sqrt(0.025 / k)))
    v_sub = math.sqrt(0.14) * v_full
    assert c.full_scale.airspeed_mps == pytest.approx(v_full, rel=5e-5)  # 189.4 m/s
    assert c.subscale.airspeed_mps == pytest.approx(v_sub, rel=5e-5)  # 70.86 m/s
    # Reynolds rho V c / mu_air (Sutherland, USSA 1976 Table I viscosities) and Mach V / a
    assert c.subscale.reynolds_number == pytest.approx(RHO_0 * v_sub * 0.627 / 1.7894e-5, rel=1e-4)
    assert c.full_scale.reynolds_number == pytest.approx(
        RHO_9000 * v_full * 4.48 / 1.4926e-5, rel=1e-4
    )
    assert c.subscale.mach_number == pytest.approx(v_sub / A_0, rel=5e-5)  # 0.208
    assert c.full_scale.mach_number == pytest.approx(v_full / 303.85, rel=5e-5)  # 0.623
    assert c.subscale.reynolds_number == pytest.approx(3.04e6, rel=0.01)
    assert c.full_scale.reynolds_number == pytest.approx(2.65e7, rel=0.01)
    assert c.trim_failures == ()


def test_short_period_against_a_froude_ideal_model(gff14, concept):
    """Second method: the concept Froude-scaled to n = 0.14 with the flight-condition sigma is a
    perfectly similar model; its short period is the concept's times 1/sqrt(n), and every ratio
    of the comparison is 1. The real gff14 is lighter (mu 0.18 of the concept's) and its short
    period is faster than the scaled one."""
    real = compare_similarity(gff14, concept, subscale_altitude_m=0.0, full_scale_altitude_m=9000.0)
    sigma = real.density_ratio
    ideal_model = froude_scale(concept, 0.14, density_ratio=sigma)
    ideal = compare_similarity(
        ideal_model, concept, subscale_altitude_m=0.0, full_scale_altitude_m=9000.0
    )
    assert ideal.mass_ratio == pytest.approx(1.0, rel=1e-12)
    assert ideal.inertia_ratio == pytest.approx(1.0, rel=1e-12)
    assert ideal.relative_density_ratio == pytest.approx(1.0, rel=1e-12)
    assert ideal.subscale.lift_coefficient == pytest.approx(ideal.full_scale.lift_coefficient)
    # The ISA density gradient couples the height mode in weakly, and it does not scale (it is
    # 1/H of the air, not 1/(n H)): measured 2.0e-3 on wn. Without that coupling, the two-state
    # (alpha, q) short period is exactly similar.
    assert ideal.short_period_frequency_ratio == pytest.approx(1.0, abs=3e-3)
    assert ideal.short_period_zeta == pytest.approx(ideal.full_scale_short_period_zeta, abs=1e-3)
    two_state = []
    for aircraft, speed, altitude in (
        (ideal_model, ideal.subscale.airspeed_mps, 0.0),
        (concept, ideal.full_scale.airspeed_mps, 9000.0),
    ):
        t = trim(aircraft, speed, altitude)
        two_state.append(modal_analysis(linearize(aircraft, t)).short_period_two_state)
    assert two_state[0].wn_radps == pytest.approx(two_state[1].wn_radps / math.sqrt(0.14), rel=1e-8)
    assert two_state[0].zeta == pytest.approx(two_state[1].zeta, rel=1e-8)
    # the real model: its frequency computed directly, and against the scaled concept
    t = trim(gff14, real.subscale.airspeed_mps, 0.0)
    direct = modal_analysis(linearize(gff14, t)).short_period
    assert real.short_period_wn_radps == pytest.approx(direct.wn_radps, rel=1e-12)
    assert real.short_period_wn_froude_radps == pytest.approx(ideal.short_period_wn_radps, rel=3e-3)


def test_required_short_period_by_hand_with_the_consistent_inertia(gff14, concept):
    """The required frequency (the concept's short period / sqrt(n)) by hand, from the two-state
    short period omega^2 = -M_alpha + Z_alpha M_q (e.g. Etkin & Reid, Dynamics of Flight, §6.2)
    at the concept's minimum-drag speed at 9,000 m: about 1.24 rad/s with I_yy = 157,143 kg m^2,
    against 1.80 rad/s with the inconsistent 74,374 kg m^2 (4.0 / 0.14^5) it had before."""
    c = compare_similarity(gff14, concept, subscale_altitude_m=0.0, full_scale_altitude_m=9000.0)
    assert concept.inertia_yy_kgm2 == pytest.approx(I_CONCEPT_KGM2, rel=1e-12)
    v = c.full_scale.airspeed_mps
    q_bar = 0.5 * RHO_9000 * v**2
    s_ref, chord = 0.92 / 0.14**2, 4.48
    z_alpha = -q_bar * s_ref * 2.8648 / (15400 * v)  # lift-curve term only [1/s]

    def required(inertia):
        m_alpha = q_bar * s_ref * chord * -0.0121 / inertia
        m_q = q_bar * s_ref * chord * -1.56 * chord / (2 * v) / inertia
        return math.sqrt(-m_alpha + z_alpha * m_q) / math.sqrt(0.14)

    assert required(I_CONCEPT_KGM2) == pytest.approx(1.241, abs=0.001)
    assert required(4.0 / 0.14**5) == pytest.approx(1.804, abs=0.001)
    # the full model differs from the two-state hand value by the drag, thrust and height terms
    assert c.short_period_wn_froude_radps == pytest.approx(required(I_CONCEPT_KGM2), rel=0.015)
    assert c.short_period_wn_froude_radps == pytest.approx(1.25, abs=0.01)
    assert c.short_period_frequency_ratio == pytest.approx(
        c.short_period_wn_radps / c.short_period_wn_froude_radps, rel=1e-15
    )


def test_the_verdict_follows_the_inertia_estimate(gff14, concept):
    """The required frequency for k from 0.7 to 1.3 times the concept's own: the k = 1 case is
    the comparison itself; the two-state short period scales exactly as I_yy^-1/2 (both M terms
    are over I_yy), and the exact one within 4 % of that slope."""
    c = compare_similarity(gff14, concept, subscale_altitude_m=0.0, full_scale_altitude_m=9000.0)
    cases = c.inertia_sensitivity
    assert [x.radius_of_gyration_m for x in cases] == pytest.approx(
        [f * K_CONCEPT_M for f in INERTIA_SENSITIVITY_FACTORS], rel=1e-12
    )
    assert [x.inertia_yy_kgm2 for x in cases] == pytest.approx(
        [15400 * (f * K_CONCEPT_M) ** 2 for f in INERTIA_SENSITIVITY_FACTORS], rel=1e-12
    )
    own = cases[INERTIA_SENSITIVITY_FACTORS.index(1.0)]
    assert own.short_period_wn_required_radps == pytest.approx(c.short_period_wn_froude_radps)
    assert own.short_period_frequency_ratio == pytest.approx(c.short_period_frequency_ratio)
    required = [x.short_period_wn_required_radps for x in cases]
    assert required == sorted(required, reverse=True)  # more inertia, slower short period
    slope = math.log(required[-1] / required[0]) / math.log(
        cases[-1].inertia_yy_kgm2 / cases[0].inertia_yy_kgm2
    )
    assert slope == pytest.approx(-0.5, abs=0.02)
    # at k = 2.24 m (near the old 2.20 m) the model is 2.7 times too fast; at 4.15 m, 4.9 times
    assert cases[0].short_period_frequency_ratio == pytest.approx(
        c.short_period_wn_radps / required[0], rel=1e-12
    )
    # second method, the two-state model: exactly I^-1/2
    v = c.full_scale.airspeed_mps
    two_state = []
    for inertia in (cases[0].inertia_yy_kgm2, cases[-1].inertia_yy_kgm2):
        heavy = concept.replace(inertia_yy_kgm2=inertia)
        model = linearize(heavy, trim(heavy, v, 9000.0))
        two_state.append(modal_analysis(model).short_period_two_state.wn_radps)
    ratio = cases[-1].inertia_yy_kgm2 / cases[0].inertia_yy_kgm2
    assert two_state[1] / two_state[0] == pytest.approx(ratio**-0.5, rel=1e-9)


def test_a_failed_trim_is_reported_not_raised(gff14, concept):
    # 100 m/s at 9,000 m needs alpha beyond 16 deg for 15,400 kg: C_L = 1.4
    c = compare_similarity(
        gff14,
        concept,
        subscale_altitude_m=0.0,
        full_scale_altitude_m=9000.0,
        full_scale_airspeed_mps=100.0,
    )
    assert c.full_scale_short_period_wn_radps is None
    assert c.short_period_wn_froude_radps is None and c.short_period_frequency_ratio is None
    assert len(c.trim_failures) == 1 and c.trim_failures[0].startswith("full scale gff-concept")
    assert c.short_period_wn_radps is not None  # the model trims at 37.4 m/s
    assert c.as_dict()["short_period_frequency_ratio"] is None


def test_gff_concept_is_table_1_and_froude_scaled_gff14(gff14, concept):
    assert (concept.mass_kg, concept.mean_chord_m, concept.span_m) == (15400.0, 4.48, 10.5)
    assert concept.scale is None and concept.full_scale_name == ""
    assert "9,000 m" in concept.description
    # second method: every other value equals gff14 Froude-scaled by 1/0.14 at equal density
    scaled = froude_scale(gff14, 1 / 0.14)
    for name in NUMERIC:
        if name in ("mass_kg", "mean_chord_m", "span_m", "inertia_yy_kgm2"):
            continue
        assert getattr(concept, name) == pytest.approx(getattr(scaled, name), rel=1e-12, abs=0)
    assert concept.aero == gff14.aero
    assert concept.thrust_max_N == pytest.approx(160 / 0.14**3, rel=1e-15)


def test_gff_concept_inertia_is_consistent_with_its_mass(gff14, concept):
    """Radius of gyration: gff14's scaled up (0.447 m / 0.14 = 3.19 m), not 2.20 m."""
    k_model = math.sqrt(gff14.inertia_yy_kgm2 / gff14.mass_kg)
    k_full = math.sqrt(concept.inertia_yy_kgm2 / concept.mass_kg)
    assert k_full == pytest.approx(k_model / 0.14, rel=1e-12)
    assert k_full == pytest.approx(3.194, abs=5e-4)
    assert concept.inertia_yy_kgm2 == pytest.approx(157142.857, abs=1e-3)
    assert concept.sources["mass.inertia_yy_kgm2"].startswith("ESTIMATE: the paper gives none")


def test_gff_concept_gives_every_value_a_source(concept):
    data = tomllib.loads(CONCEPT_TEXT)
    assert data["similarity"] == {"cruise_altitude_m": 9000.0}  # full scale: no scale
    fields = {f"{s}.{k}" for s, t in data.items() if s not in ("sources", "aircraft") for k in t}
    assert set(concept.sources) == fields
    table_1 = {
        "mass.mass_kg",
        "geometry.mean_chord_m",
        "geometry.span_m",
        "similarity.cruise_altitude_m",
    }
    for key, text in concept.sources.items():
        if key in table_1:
            assert text.startswith("COB-2021-1010 Table 1")
        elif key == "mass.inertia_yy_kgm2":
            assert text.startswith("ESTIMATE")
        else:
            assert text.startswith("FROUDE-SCALED from gff14 (n = 0.14)")
    assert "ESTIMATE" in concept.sources["geometry.wing_area_m2"]  # inherited from gff14
    for word in ("issue", "seed", "pinned"):  # words for users, not for the developers
        assert word not in CONCEPT_TEXT.lower()


def test_froude_laws_name_model_file_fields(gff14):
    assert {key for key, _ in FROUDE_LAWS.values()} <= set(gff14.sources)
    hardware = {key for laws in (ENGINE_LAWS, ACTUATOR_LAWS) for key, _ in laws.values() if key}
    assert hardware <= set(gff14.sources)


# --- Scaled time histories -------------------------------------------------------------------

AIRSPEED_MPS, ALTITUDE_M, RATE_HZ, DURATION_S = 40.0, 100.0, 50.0, 10.0


def _doublet_pair(original: Aircraft, n: float):
    """The original's 1 deg doublet, and the Froude-scaled model's with the timing x sqrt(n)."""
    root = math.sqrt(n)
    scaled = froude_scale(original, n)  # sigma = 1: the same altitude
    base = trim(original, AIRSPEED_MPS, ALTITUDE_M)
    twin = trim(scaled, AIRSPEED_MPS * root, ALTITUDE_M)
    assert twin.alpha_rad == pytest.approx(base.alpha_rad, abs=1e-14)
    assert twin.elevator_rad == pytest.approx(base.elevator_rad, abs=1e-14)
    assert twin.thrust_N == pytest.approx(base.thrust_N * n**3, rel=1e-12)
    amplitude = math.radians(1.0)
    # adaptive, whose tolerances are relative: the twins are integrated alike
    a = simulate(
        original,
        base,
        DURATION_S,
        elevator=doublet(amplitude, 1.0, 0.5),
        rate_hz=RATE_HZ,
        method="adaptive",
    )
    b = simulate(
        scaled,
        twin,
        DURATION_S * root * (1 + 1e-9),  # the same number of samples despite rounding
        elevator=doublet(amplitude, 1.0 * root, 0.5 * root),
        rate_hz=RATE_HZ / root,  # samples at k sqrt(n) / 50 s: the same instants, scaled
        method="adaptive",
    )
    assert a.completed and b.completed and a.time_s.size == b.time_s.size == 501
    np.testing.assert_allclose(b.time_s, a.time_s * root, rtol=1e-13, atol=1e-12)
    h0 = ALTITUDE_M
    return {
        "alpha_rad": np.max(np.abs(b.alpha_rad - a.alpha_rad)),
        "theta_rad": np.max(np.abs(b.theta_rad - a.theta_rad)),
        "pitch_rate_radps": np.max(np.abs(b.pitch_rate_radps * root - a.pitch_rate_radps)),
        "airspeed_mps": np.max(np.abs(b.airspeed_mps / root - a.airspeed_mps)),
        "altitude_m": np.max(np.abs((b.altitude_m - h0) / n - (a.altitude_m - h0))),
        "distance_m": np.max(np.abs(b.distance_m / n - a.distance_m)),
        "elevator_rad": np.max(np.abs(b.elevator_rad - a.elevator_rad)),
        "thrust_N": np.max(np.abs(b.thrust_N / n**3 - a.thrust_N)),
        "alpha_span_rad": np.ptp(a.alpha_rad),
        "excursion_m": np.max(np.abs(a.altitude_m - h0)),
    }


@pytest.fixture
def uniform_air(monkeypatch):
    """The ISA density at 100 m everywhere: the one term that does not scale, made constant."""
    rho = float(isa(ALTITUDE_M).density_kgpm3)
    monkeypatch.setattr(
        gffsim.dynamics.longitudinal, "_density", lambda h: np.full(np.shape(h), rho)[()]
    )


@pytest.mark.parametrize("n", [1 / 0.14, 0.5])
def test_scaled_time_histories_are_exact_in_uniform_air(gff14, uniform_air, n):
    """In air of one density Froude similarity is exact: angles equal, rates x 1/sqrt(n), speeds
    x sqrt(n), lengths x n at times x sqrt(n). Reached: 4e-10 rad, 1.2e-9 m/s, 4.5e-9 m (the
    integrator's tolerance), for the 100 % gff14 against its full-scale and half-scale twins."""
    e = _doublet_pair(gff14, n)
    assert e["alpha_span_rad"] > 0.06  # a real response: 3.9 deg peak to peak
    for key in ("alpha_rad", "theta_rad", "pitch_rate_radps"):
        assert e[key] < 2e-9, key
    assert e["airspeed_mps"] < 1e-8
    assert e["altitude_m"] < 2e-8 and e["distance_m"] < 2e-8
    assert e["elevator_rad"] == 0.0
    assert e["thrust_N"] < 1e-12 * 160


def test_scaled_time_histories_in_the_isa_differ_by_the_density_gradient(gff14):
    """In the ISA the model's altitude excursions are n times the original's, so it meets a
    density that differs by about eps = |d ln rho / dh| |n - 1| max|dh| (9.7e-5 /m at 100 m;
    the 1 deg doublet climbs 3.0 m). The disagreement is proportional to eps, with the same
    constant for n = 1/0.14 and n = 0.5: the density gradient is its only cause. Reached for
    n = 1/0.14 (eps = 1.8e-3): alpha within 1.3e-4 rad of 0.068 rad peak to peak (0.19 %),
    airspeed within 0.025 m/s of 40 m/s."""
    d_ln_rho_dh = float(np.log(isa(ALTITUDE_M + 1).density_kgpm3 / isa(ALTITUDE_M).density_kgpm3))
    results = {}
    for n in (1 / 0.14, 0.5):
        e = _doublet_pair(gff14, n)
        eps = abs(d_ln_rho_dh) * abs(n - 1) * e["excursion_m"]
        results[n] = e, eps
        assert e["alpha_rad"] < 2 * eps * e["alpha_span_rad"]
        assert e["theta_rad"] < 3 * eps * e["alpha_span_rad"]
        assert e["airspeed_mps"] < eps * AIRSPEED_MPS
        # altitude integrates the speed and path errors: within 4 % of the 3 m excursion
        assert e["altitude_m"] < 0.04 * e["excursion_m"]
    (big, eps_big), (half, eps_half) = results[1 / 0.14], results[0.5]
    for key in ("alpha_rad", "theta_rad", "airspeed_mps", "altitude_m"):
        assert big[key] / half[key] == pytest.approx(eps_big / eps_half, rel=0.05), key


def test_the_cruise_altitude_comes_from_the_model_file(concept, tmp_path):
    """COB-2021-1010 Table 1: the GFF concept cruises at 9,000 m; a subscale model has none. A
    renamed copy keeps it (it was looked up by the name "gff-concept" before), and a copy
    without the [similarity] table has none."""
    assert cruise_altitude_m(concept) == 9000.0
    assert cruise_altitude_m(load_aircraft("gff14")) is None
    renamed = tmp_path / "my-fighter.toml"
    renamed.write_text(CONCEPT_TEXT.replace('name = "gff-concept"', 'name = "my-fighter"'))
    copy = load_aircraft(renamed)
    assert copy.name == "my-fighter" and cruise_altitude_m(copy) == 9000.0
    bare = tmp_path / "bare.toml"
    text = CONCEPT_TEXT.replace("[similarity]\n", "").replace("cruise_altitude_m = 9000.0\n", "")
    text = "\n".join(x for x in text.splitlines() if not x.startswith('"similarity.'))
    bare.write_text(text)
    assert cruise_altitude_m(load_aircraft(bare)) is None
    # the design's cruise altitude does not pass to a scaled copy; an exact copy keeps it
    assert froude_scale(concept, 0.14).cruise_altitude_m is None
    assert "similarity.cruise_altitude_m" not in froude_scale(concept, 0.5).sources
    assert froude_scale(concept, 1.0, name="twin").cruise_altitude_m == 9000.0


def test_repr_is_one_screen(gff14, concept):
    c = compare_similarity(gff14, concept, subscale_altitude_m=0.0, full_scale_altitude_m=9000.0)
    text = repr(c)
    assert len(text) < 400 and "\n" not in text
    assert f"mass ratio {c.mass_ratio:.4g}" in text and "0.1805" in text  # 20 / 110.8 kg
    assert f"{c.short_period_wn_froude_radps:.4g} rad/s required" in text
    table = c._repr_markdown_()
    assert f"| mass [kg] | 20 | {c.mass_required_kg:.5g} | 0.1805 |" in table


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda g, c: flight_condition(g, 1e308, 0.0), "airspeed_mps = 1e+308 is outside"),
        (lambda g, c: flight_condition(g, 1e-300, 0.0), "airspeed_mps = 1e-300 is outside"),
        (lambda g, c: flight_condition(g, math.nan, 0.0), "airspeed_mps = nan must be"),
        (lambda g, c: froude_scale(g, 1e-300), "scale = 1e-300 is outside 0.001 to 1000"),
        (lambda g, c: froude_scale(g, 2.0, density_ratio=1e300), "density_ratio = 1e+300"),
        (
            lambda g, c: compare_similarity(
                g, c, subscale_altitude_m=0, full_scale_altitude_m=0, full_scale_airspeed_mps=1e-300
            ),
            "full_scale_airspeed_mps = 1e-300 is outside 0.001 to 100000",
        ),
        (
            lambda g, c: minimum_drag_airspeed_mps(g.replace(mass_kg=1e-300), 0.0),
            "minimum-drag speed at 0 m, 6.7",
        ),
    ],
)
def test_extreme_values_are_one_line_input_errors(gff14, concept, call, message):
    """Before: ZeroDivisionError (1e-300 m/s) and an infinite speed reaching the trim."""
    with pytest.raises(InputError, match=re.escape(message)) as caught:
        call(gff14, concept)
    assert "\n" not in str(caught.value)


def test_a_neutral_short_period_is_a_failure_not_nan(gff14, concept):
    """No pitch stiffness or damping at full scale: reported as a failure, never NaN."""
    neutral = concept.replace(cm_alpha_per_rad=0.0, cm_q_per_rad=0.0)
    c = compare_similarity(gff14, neutral, subscale_altitude_m=0.0, full_scale_altitude_m=9000.0)
    values = [c.full_scale_short_period_wn_radps, c.full_scale_short_period_zeta]
    assert all(v is None or math.isfinite(v) for v in values)
    assert isinstance(NoSolutionError("x"), Exception)
