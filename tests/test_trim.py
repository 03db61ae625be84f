"""Trim against a hand calculation of the lift, drag and moment balances, and its failures."""

from __future__ import annotations

import dataclasses
import importlib
import math
import re

import numpy as np
import pytest

from gffsim.atmosphere import isa
from gffsim.dynamics import longitudinal_derivatives
from gffsim.errors import InputError, NoSolutionError, TrimError
from gffsim.trim import TRIM_TOLERANCE, trim

G = 9.80665


def balances(aircraft, result):
    """Force and moment balances written out by hand (COB-2021-1010 eqs 9, 10, 12, 15-19)."""
    rho = float(isa(result.altitude_m).density_kgpm3)
    qs = 0.5 * rho * result.airspeed_mps**2 * aircraft.wing_area_m2
    a, t, de, gam = result.alpha_rad, result.thrust_N, result.elevator_rad, result.gamma_rad
    d = aircraft.aero
    cl = d.cl0 + d.cl_alpha_per_rad * a
    cd = d.cd0 + cl**2 / (math.pi * d.oswald_efficiency * aircraft.aspect_ratio)
    cm = d.cm0 + d.cm_alpha_per_rad * a + d.cm_delta_e_per_rad * de
    weight = aircraft.mass_kg * G
    along_path = t * math.cos(a) - qs * cd - weight * math.sin(gam)  # [N]
    normal_to_path = t * math.sin(a) + qs * cl - weight * math.cos(gam)  # [N]
    pitching = qs * aircraft.mean_chord_m * cm + t * aircraft.thrust_offset_z_m  # [N m]
    return along_path, normal_to_path, pitching


def test_reference_trim_matches_the_issue_guide(trim_40mps):
    # issue 2: alpha ~ 4.54 deg, elevator ~ +7.9 deg, thrust ~ 29.5 N at 40 m/s and 100 m
    assert math.degrees(trim_40mps.alpha_rad) == pytest.approx(4.54, abs=0.005)
    assert math.degrees(trim_40mps.elevator_rad) == pytest.approx(7.9, abs=0.05)
    assert trim_40mps.thrust_N == pytest.approx(29.5, abs=0.05)
    assert trim_40mps.theta_rad == trim_40mps.alpha_rad  # level: gamma = 0


def test_reference_trim_closed_form(gff14, trim_40mps):
    # With thrust and lift: L + T sin(a) = W and T cos(a) = D. Solve them by fixed-point
    # iteration by hand, independently of the library's root finder.
    rho = float(isa(100.0).density_kgpm3)  # tested against the USSA 1976 table elsewhere
    qs = 0.5 * rho * 40.0**2 * 0.92
    k = 1 / (math.pi * 0.8 * 1.47**2 / 0.92)
    alpha, thrust = 0.08, 30.0
    for _ in range(60):
        cl = (20.0 * G - thrust * math.sin(alpha)) / qs
        alpha = (cl + 0.0100) / 2.8648
        thrust = qs * (0.0250 + k * cl**2) / math.cos(alpha)
    elevator = (0.0424 - 0.0121 * alpha) / 0.3000  # Cm = 0 with Z_E = 0
    assert trim_40mps.alpha_rad == pytest.approx(alpha, abs=1e-8)
    assert trim_40mps.thrust_N == pytest.approx(thrust, rel=1e-6)
    assert trim_40mps.elevator_rad == pytest.approx(elevator, abs=1e-8)


@pytest.mark.parametrize(
    ("airspeed", "altitude", "gamma_deg"),
    [(40.0, 100.0, 0.0), (25.0, 0.0, 0.0), (60.0, 3000.0, 5.0), (50.0, 500.0, -3.0)],
)
def test_trim_balances_forces_and_moment(gff14, airspeed, altitude, gamma_deg):
    result = trim(gff14, airspeed, altitude, math.radians(gamma_deg))
    along, normal, pitching = balances(gff14, result)
    assert abs(along) < 1e-9 and abs(normal) < 1e-9 and abs(pitching) < 1e-9
    assert np.max(np.abs(result.residuals)) < TRIM_TOLERANCE
    xdot = longitudinal_derivatives(0.0, result.state, result.inputs, gff14)
    assert np.max(np.abs(xdot[:4])) < TRIM_TOLERANCE
    assert result.theta_rad == pytest.approx(result.alpha_rad + math.radians(gamma_deg), abs=1e-15)


def test_trim_with_thrust_offset_balances_the_thrust_moment(gff14):
    low_engine = gff14.replace(thrust_offset_z_m=0.04)
    result = trim(low_engine, 40.0, 100.0)
    _, _, pitching = balances(low_engine, result)
    assert abs(pitching) < 1e-9
    # thrust below the cg pitches the nose up, so trim needs more trailing-edge-down elevator
    assert result.elevator_rad > trim(gff14, 40.0, 100.0).elevator_rad


def test_too_slow_names_alpha_and_the_needed_value(gff14):
    with pytest.raises(TrimError, match=r"alpha = 16\.9\d deg, above .* 16\.00 deg") as caught:
        trim(gff14, 20.0, 100.0)
    assert caught.value.reason == "alpha_above_range"
    assert caught.value.limit == pytest.approx(math.radians(16.0))


def test_too_fast_names_thrust(gff14):
    with pytest.raises(TrimError, match=r"thrust = \d+\.\d N, above the maximum 160 N") as caught:
        trim(gff14, 120.0, 100.0)
    assert caught.value.reason == "thrust_above_max"
    assert caught.value.value > 160.0


def test_alpha_below_range_when_thrust_is_plentiful(gff14):
    # a high-camber wing (C_L0 = 0.6) at 100 m/s needs C_L ~ 0.035, so alpha ~ -11 deg
    cambered = gff14.replace(cl0=0.6, thrust_max_N=5000.0)
    with pytest.raises(TrimError, match=r"alpha = -1\d\.\d\d deg, below the model's") as caught:
        trim(cambered, 100.0, 100.0)
    assert caught.value.reason == "alpha_below_range"
    assert caught.value.value < math.radians(-5.0)


def test_steep_descent_needs_less_than_idle(gff14):
    with pytest.raises(TrimError, match="below idle 7 N") as caught:
        trim(gff14, 40.0, 1000.0, math.radians(-10.0))
    assert caught.value.reason == "thrust_below_idle"


def test_elevator_beyond_its_limit(gff14):
    nose_heavy = gff14.replace(cm0=-0.2)  # needs a large trailing-edge-up elevator
    with pytest.raises(TrimError, match=r"elevator = -\d+\.\d\d deg, beyond the limit -25\.00"):
        trim(nose_heavy, 40.0, 100.0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"airspeed_mps": 0.0, "altitude_m": 100.0}, "airspeed_mps"),
        ({"airspeed_mps": float("nan"), "altitude_m": 100.0}, "airspeed_mps"),
        ({"airspeed_mps": 40.0, "altitude_m": -10.0}, "altitude_m"),
        ({"airspeed_mps": 40.0, "altitude_m": 100.0, "gamma_rad": 2.0}, "gamma_rad"),
    ],
)
def test_bad_arguments_are_input_errors(gff14, kwargs, message):
    with pytest.raises(InputError, match=message):
        trim(gff14, **kwargs)


def hand_trim_40mps():
    """Alpha [rad], thrust [N] at 40 m/s, 100 m by fixed-point iteration (see the closed form)."""
    rho = float(isa(100.0).density_kgpm3)
    qs = 0.5 * rho * 40.0**2 * 0.92
    k = 1 / (math.pi * 0.8 * 1.47**2 / 0.92)
    alpha, thrust = 0.08, 30.0
    for _ in range(60):
        cl = (20.0 * G - thrust * math.sin(alpha)) / qs
        alpha = (cl + 0.0100) / 2.8648
        thrust = qs * (0.0250 + k * cl**2) / math.cos(alpha)
    return alpha, thrust


def test_as_dict_gives_the_throttle_and_the_largest_residual(gff14, trim_40mps):
    data = trim_40mps.as_dict()
    # the JetCat P160's linear map in gff14.toml: idle 7 N at 0, maximum 160 N at 1
    _, thrust = hand_trim_40mps()
    assert data["throttle"] == pytest.approx((thrust - 7.0) / (160.0 - 7.0), rel=1e-6)
    assert data["throttle"] == pytest.approx(0.147, abs=5e-4)  # the value issue 8 quotes
    # the largest residual is that of the hand-written balances, divided by what they drive
    along, normal, pitching = balances(gff14, trim_40mps)
    assert 0.0 <= data["largest_residual"] < TRIM_TOLERANCE
    assert data["largest_residual"] == pytest.approx(
        max(abs(along) / 20.0, abs(normal) / (20.0 * 40.0), abs(pitching) / gff14.inertia_yy_kgm2),
        abs=1e-13,
    )


def test_as_dict_has_no_throttle_without_an_engine(gff14):
    result = trim(gff14.replace(engine=None), 40.0, 100.0)
    assert result.throttle is None
    assert "throttle" not in result.as_dict() and "largest_residual" in result.as_dict()
    assert "throttle" not in repr(result)


def test_repr_is_one_screen_and_in_degrees(trim_40mps):
    text = repr(trim_40mps)
    lines = text.splitlines()
    assert len(text) < 500 and len(lines) <= 12 and max(map(len, lines)) <= 80
    assert "array" not in text and "Aircraft(" not in text  # no arrays, no nested dataclass
    alpha, thrust = hand_trim_40mps()
    assert lines[0] == "TrimResult of 'gff14':"
    row = {line.split("  ")[1].strip(): line.split() for line in lines[1:]}
    assert float(row["alpha"][1]) == pytest.approx(math.degrees(alpha), abs=1e-4)
    assert float(row["thrust"][1]) == pytest.approx(thrust, abs=1e-3)
    assert float(row["elevator (+ TE down)"][-2]) == pytest.approx(
        math.degrees((0.0424 - 0.0121 * alpha) / 0.3000), abs=1e-4
    )


def test_markdown_table_agrees_with_as_dict(trim_40mps):
    text = trim_40mps._repr_markdown_()
    lines = text.splitlines()
    assert lines[0] == "**Trim of gff14**" and lines[2] == "| quantity | value | unit |"
    cells = {
        parts[0]: (float(parts[1]), parts[2])
        for parts in ([c.strip() for c in line.strip("|").split("|")] for line in lines[4:])
    }
    data = trim_40mps.as_dict()
    assert cells["alpha"] == (pytest.approx(math.degrees(data["alpha_rad"]), abs=1e-4), "deg")
    assert cells["thrust"] == (pytest.approx(data["thrust_N"], abs=1e-3), "N")
    assert cells["throttle"] == (pytest.approx(data["throttle"], abs=1e-4), "-")
    assert len(cells) == len(data)  # every quantity of the JSON, none more


def test_markdown_escapes_the_aircraft_name(gff14):
    # the pipe would end a table cell, the outer underscores would open emphasis; an
    # underscore between letters (CommonMark: no intraword emphasis) is safe as it is
    result = trim(gff14.replace(name="_my_gff|v2_"), 40.0, 100.0)
    assert result._repr_markdown_().splitlines()[0] == r"**Trim of \_my_gff\|v2\_**"


def test_an_overflowing_model_is_a_trim_error_not_a_nan_in_the_root_finder(gff14):
    # W = 1e308 kg * 9.80665 m/s^2 overflows to inf, so the lift balance is inf - inf = NaN at
    # both alpha limits; scipy's brentq would raise a bare ValueError on it
    heavy = dataclasses.replace(gff14, mass_kg=1e308)
    with pytest.raises(NoSolutionError, match="not finite at the alpha limits") as caught:
        trim(heavy, 40.0, 100.0)
    # not a TrimError, which would read as "this speed is outside the envelope"
    assert not isinstance(caught.value, TrimError) and "plausible ranges" in str(caught.value)


# --- trim_batch: N trims at once, each equal to the scalar trim ---------------------------------


def dispersed_batch(gff14, count=200, seed=7):
    """A dispersed batch and its conditions, chosen so that every trim failure occurs.

    Without the engine model the thrust limit is the aircraft's own, so it can vary too.
    """
    from gffsim.parameters import ParameterSet

    base = gff14.replace(engine=None)
    names = ["CD0", "CL0", "Cm0", "Cm_alpha_per_rad", "mass_kg", "thrust_max_N"]
    ps = ParameterSet(names)
    rng = np.random.default_rng(seed)
    theta = ps.vector(base) * (1 + rng.normal(0, 0.1, (count, len(names))))
    theta[:, 1] = rng.uniform(-0.1, 0.7, count)  # C_L0: high camber needs alpha below range
    theta[:, 2] = rng.normal(0.04, 0.09, count)  # C_m0: elevator beyond both limits
    airspeed = rng.uniform(12.0, 140.0, count)
    airspeed[:4] = 380.0  # Mach above 1 at altitude
    altitude = rng.uniform(0.0, 5000.0, count)
    gamma = np.radians(rng.uniform(-12.0, 12.0, count))  # steep descents need less than idle
    rows = [ps.aircraft(base, t) for t in theta]
    return ps.batch(base, theta), rows, airspeed, altitude, gamma


def scalar_outcome(aircraft, airspeed, altitude, gamma, **kwargs):
    try:
        return trim(aircraft, airspeed, altitude, gamma, **kwargs)
    except TrimError as error:
        return error


def test_trim_batch_equals_the_scalar_trim_of_every_aircraft(gff14):
    from gffsim.trim import trim_batch

    batch, rows, airspeed, altitude, gamma = dispersed_batch(gff14)
    result = trim_batch(batch, airspeed, altitude, gamma)
    reasons = set()
    for i, aircraft in enumerate(rows):
        single = scalar_outcome(aircraft, airspeed[i], altitude[i], gamma[i])
        if isinstance(single, TrimError):
            reasons.add(single.reason)
            assert not result.ok[i] and result.reason[i] == single.reason, i
            assert result.message[i] == str(single), i
            np.testing.assert_allclose(
                [result.value[i], result.limit[i]],
                [single.value, single.limit],
                rtol=1e-12,
                atol=1e-12,
                equal_nan=True,
            )
            assert np.isnan(result.alpha_rad[i]) and np.isnan(result.states[i]).all()
            with pytest.raises(TrimError, match=re.escape(str(single))):
                result.result(i)
            continue
        assert result.ok[i] and result.reason[i] == "" and result.message[i] == "", i
        assert abs(result.alpha_rad[i] - single.alpha_rad) < 1e-10
        assert abs(result.elevator_rad[i] - single.elevator_rad) < 1e-10
        assert abs(result.thrust_N[i] - single.thrust_N) < 1e-8
        # and the hand-written balances hold for the batch's own numbers
        row = result.result(i)
        assert row.aircraft == aircraft
        assert max(abs(b) for b in balances(aircraft, row)) < 1e-9
    # the batch met every failure of a trim within its limits (the test of the test)
    assert reasons == {
        "alpha_above_range",
        "alpha_below_range",
        "thrust_above_max",
        "thrust_below_idle",
        "elevator_above_max",
        "elevator_below_min",
        "mach_above_model",
    }
    assert 40 <= int(np.sum(result.ok)) <= 160


def test_trim_batch_residuals_are_those_of_the_equations_of_motion(gff14):
    from gffsim.trim import trim_batch

    batch, _, airspeed, altitude, gamma = dispersed_batch(gff14, count=60, seed=3)
    result = trim_batch(batch, airspeed, altitude, gamma)
    ok = result.ok
    xdot = longitudinal_derivatives(0.0, result.states, result.inputs, batch)
    assert np.all(np.abs(xdot[ok][:, :4]) < TRIM_TOLERANCE)
    np.testing.assert_array_equal(xdot[ok][:, [0, 1, 3]], result.residuals[ok])
    assert np.all(result.largest_residual[ok] < TRIM_TOLERANCE)
    np.testing.assert_allclose(result.theta_rad[ok], result.alpha_rad[ok] + gamma[ok], atol=0)
    # gamma = theta - alpha of the trimmed state is the condition asked for
    np.testing.assert_allclose(
        result.states[ok][:, 2] - result.states[ok][:, 1], gamma[ok], atol=1e-15
    )


def test_one_aircraft_at_many_speeds_and_a_list_of_aircraft(gff14):
    from gffsim.aircraft import stack_aircraft
    from gffsim.trim import trim_batch

    speeds = np.array([18.0, 25.0, 40.0, 80.0, 125.0])
    over_speed = trim_batch(gff14, speeds, 100.0)
    assert list(over_speed.reason) == ["alpha_above_range", "", "", "", "thrust_above_max"]
    level = trim(gff14, 40.0, 100.0)
    assert over_speed.result(2).aircraft is gff14
    assert abs(over_speed.alpha_rad[2] - level.alpha_rad) < 1e-12
    assert over_speed.result(2).throttle == pytest.approx(level.throttle, abs=1e-12)
    heavier = [gff14.replace(mass_kg=m) for m in (18.0, 20.0, 22.0)]
    from_list = trim_batch(heavier, 40.0, 100.0)
    stacked = trim_batch(stack_aircraft(heavier), 40.0, 100.0)
    np.testing.assert_array_equal(from_list.alpha_rad, stacked.alpha_rad)
    assert from_list.result(1).aircraft is heavier[1]
    assert stacked.result(1).aircraft == heavier[1]  # unstacked: float fields again
    assert isinstance(stacked.result(1).aircraft.aero.cd0, float)
    assert abs(from_list.alpha_rad[1] - level.alpha_rad) < 1e-12
    # heavier needs more lift: alpha rises with mass (lift balance, by hand: dCL = dW / qS)
    assert np.all(np.diff(from_list.alpha_rad) > 0)
    summary = from_list.summary()
    assert set(summary) >= {"alpha_rad", "thrust_N", "ok", "reason"} and summary["ok"].all()
    assert repr(over_speed) == (
        "BatchTrim of 5 trims: 3 ok; failed: 1 alpha_above_range, 1 thrust_above_max"
    )


def test_trim_batch_without_limits_matches_trim_without_limits(gff14):
    from gffsim.trim import trim_batch

    speeds = np.array([17.0, 30.0, 125.0])  # beyond alpha_max, inside, beyond maximum thrust
    result = trim_batch(gff14, speeds, 100.0, enforce_limits=False)
    assert result.ok.all()
    for i, v in enumerate(speeds):
        single = trim(gff14, v, 100.0, enforce_limits=False)
        assert abs(result.alpha_rad[i] - single.alpha_rad) < 1e-10
        assert abs(result.thrust_N[i] - single.thrust_N) < 1e-8
    assert result.alpha_rad[0] > gff14.alpha_max_rad and result.thrust_N[2] > gff14.thrust_max_N


def test_trim_batch_reports_an_overflowing_model_per_aircraft(gff14):
    from gffsim.trim import trim_batch

    heavy = dataclasses.replace(gff14, mass_kg=1e308)
    result = trim_batch([gff14, heavy], 40.0, 100.0)
    assert result.ok.tolist() == [True, False] and result.reason[1] == "not_finite"
    with pytest.raises(NoSolutionError) as caught:
        trim(heavy, 40.0, 100.0)
    assert result.message[1] == str(caught.value)


def test_trim_batch_not_converged_when_the_tolerance_cannot_be_met(gff14, monkeypatch):
    module = importlib.import_module("gffsim.trim")  # gffsim.trim as an attribute is trim()
    monkeypatch.setattr(module, "TRIM_TOLERANCE", -1.0)  # no residual, not even 0, meets it
    result = module.trim_batch(gff14, [30.0, 40.0], 100.0)
    assert list(result.reason) == ["not_converged", "not_converged"]
    with pytest.raises(TrimError) as caught:
        trim(gff14, 40.0, 100.0)
    assert caught.value.reason == "not_converged"
    # the same words; the residual itself is rounding (1e-16), so not the same digits
    words = r"trim did not converge at 40 m/s, 100 m: largest residual \S+ exceeds -1"
    assert re.fullmatch(words, result.message[1])
    assert re.fullmatch(words + r" \(.+\)", str(caught.value))
    assert result.value[1] == pytest.approx(np.max(np.abs(result.residuals[1])), rel=0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"airspeed_mps": [40.0, -1.0], "altitude_m": 100.0}, r"airspeed_mps\[1\] = -1 must"),
        ({"airspeed_mps": [40.0, np.nan], "altitude_m": 100.0}, r"airspeed_mps\[1\] = nan"),
        ({"airspeed_mps": 40.0, "altitude_m": [0.0, 2e4 + 1]}, r"altitude_m\[1\] = 20001 m"),
        ({"airspeed_mps": 40.0, "altitude_m": -5.0}, r"altitude_m = -5 m is outside"),
        ({"airspeed_mps": 40.0, "altitude_m": 0.0, "gamma_rad": [0, 2]}, r"gamma_rad\[1\] = 2"),
        ({"airspeed_mps": [40.0, 50.0], "altitude_m": [1.0, 2.0, 3.0]}, "lengths"),
        ({"airspeed_mps": [[40.0]], "altitude_m": 0.0}, r"airspeed_mps has shape \(1, 1\)"),
        ({"airspeed_mps": "fast", "altitude_m": 0.0}, "airspeed_mps must be a number"),
    ],
)
def test_trim_batch_bad_arguments_are_input_errors(gff14, kwargs, message):
    from gffsim.trim import trim_batch

    with pytest.raises(InputError, match=message):
        trim_batch(gff14, **kwargs)


def test_trim_batch_is_bounded_and_refuses_what_is_not_a_batch(gff14):
    from gffsim.aircraft import stack_aircraft
    from gffsim.parameters import MAX_BATCH
    from gffsim.trim import MAX_TRIM_BATCH, trim_batch

    assert MAX_TRIM_BATCH == MAX_BATCH  # one bound for every batch
    with pytest.raises(InputError, match="1 to 100,000"):
        trim_batch(gff14, np.full(MAX_TRIM_BATCH + 1, 40.0), 100.0)
    with pytest.raises(InputError, match="shape"):
        trim_batch(stack_aircraft([gff14, gff14]), [40.0, 41.0, 42.0], 100.0)
    with pytest.raises(InputError, match="list of aircraft"):
        trim_batch([], 40.0, 100.0)
    with pytest.raises(InputError, match="single aircraft"):
        trim_batch([stack_aircraft([gff14, gff14])], 40.0, 100.0)


def test_trim_batch_speed_against_a_loop_of_trim(gff14):
    """Prints the time of 10^4 trims at once against a loop of trim (no timed assert)."""
    import time

    from gffsim.trim import trim_batch

    count, looped = 10_000, 200
    rng = np.random.default_rng(11)
    speeds = rng.uniform(25.0, 90.0, count)
    start = time.perf_counter()
    result = trim_batch(gff14, speeds, 100.0)
    batch_s = time.perf_counter() - start
    start = time.perf_counter()
    for v in speeds[:looped]:
        trim(gff14, v, 100.0)
    loop_s = (time.perf_counter() - start) * count / looped
    assert result.ok.all()
    print(
        f"\n{count} trims: trim_batch {batch_s * 1e3:.0f} ms, a loop of trim about "
        f"{loop_s:.1f} s ({loop_s / batch_s:.0f}x)"
    )
