"""The JSBSim export: units, the servo and spool laws, and each export loaded in JSBSim 1.3.

Independent sources: the published unit conversions (NIST SP 811), scipy's solve_ivp on
gffsim's own servo and spool laws (gffsim.actuators.servo_rate, gffsim.propulsion.spool_rate),
hand calculations of the stick mapping, and JSBSim 1.3 itself (its own units, tables, force
and moment sums): the exported model must be in force and moment balance at the gffsim trim.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import PchipInterpolator

import gffsim
from gffsim.actuators import Actuator, servo_rate
from gffsim.aircraft import AeroTables, Aircraft
from gffsim.errors import InputError
from gffsim.export.jsbsim import (
    FT_M,
    LBF_N,
    SLUG_FT2_KGM2,
    SLUG_KG,
    TABLE_TOLERANCE,
    aircraft_xml,
    check_model_name,
    export_jsbsim,
    rate_limited_lag_step,
    resampled_table,
)
from gffsim.propulsion import spool_rate

pytest.importorskip("jsbsim", reason="jsbsim is not installed (pip install 'gffsim[jsbsim]')")


def test_unit_conversions_are_the_published_ones() -> None:
    # NIST SP 811 (2008), appendix B.8: 1 lbf = 4.448 222 N, 1 slug = 1.459 390 E+01 kg,
    # 1 slug ft^2 = 1.355 818 kg m^2 (from B.8's lbf ft s^2), 1 ft = 0.3048 m exactly
    assert LBF_N == pytest.approx(4.448222, abs=5e-7)
    assert SLUG_KG == pytest.approx(14.59390, abs=5e-6)
    assert SLUG_FT2_KGM2 == pytest.approx(1.355818, abs=5e-7)
    assert FT_M == 0.3048


@pytest.mark.parametrize(
    ("state", "command", "rate"),
    [
        (0.0, 0.01, 5.0),  # lag only: |e| = 0.01 < R T = 0.25
        (0.0, 1.0, 2.0),  # the rate limit binds over the whole step
        (0.0, 0.2, 2.0),  # the limit binds for part of the step, then the lag
        (0.3, -0.2, 2.0),  # the same, falling
    ],
)
def test_the_exact_step_solves_the_servo_law(state: float, command: float, rate: float) -> None:
    # the formula the exported FCS evaluates, against scipy integrating gffsim's servo law
    tau, step = 0.05, 0.02
    exact = solve_ivp(
        lambda _t, x: [servo_rate(x[0], command, -1.0, 1.0, tau, rate)],
        (0.0, step),
        [state],
        rtol=1e-12,
        atol=1e-14,
        method="DOP853",
        max_step=step / 200,
    )
    assert rate_limited_lag_step(state, command, tau, rate, step) == pytest.approx(
        exact.y[0, -1], abs=1e-9
    )


def _written(export: Any, path: str) -> str:
    return export.files[f"aircraft/{export.name}/{path}"]


@pytest.mark.parametrize(
    ("name", "airspeed_mps", "altitude_m"), [("gff14", 40.0, 100.0), ("gff-concept", 180.0, 3000.0)]
)
def test_every_builtin_export_loads_and_is_in_trim_in_jsbsim(
    jsbsim_of: Callable[..., Any], name: str, airspeed_mps: float, altitude_m: float
) -> None:
    aircraft = gffsim.load_aircraft(name)
    trimmed = gffsim.trim(aircraft, airspeed_mps, altitude_m)
    export = export_jsbsim(aircraft, trimmed, planet="flat")
    fdm = jsbsim_of(export, match_density=True)
    # JSBSim's own units give back gffsim's figures
    assert fdm["inertia/mass-slugs"] * SLUG_KG == pytest.approx(aircraft.mass_kg, rel=1e-12)
    assert fdm["inertia/iyy-slugs_ft2"] * SLUG_FT2_KGM2 == pytest.approx(
        aircraft.inertia_yy_kgm2, rel=1e-12
    )
    assert fdm["metrics/Sw-sqft"] * FT_M**2 == pytest.approx(aircraft.wing_area_m2, rel=1e-12)
    assert fdm["metrics/cbarw-ft"] * FT_M == pytest.approx(aircraft.mean_chord_m, rel=1e-12)
    # reset00 is the trim, and the servo and spool start there
    assert fdm["aero/alpha-rad"] == pytest.approx(trimmed.alpha_rad, abs=1e-13)
    assert fdm["attitude/theta-rad"] == pytest.approx(trimmed.theta_rad, abs=1e-12)
    assert fdm["velocities/vt-fps"] * FT_M == pytest.approx(airspeed_mps, rel=1e-13)
    assert fdm["position/h-sl-ft"] * FT_M == pytest.approx(altitude_m, abs=1e-6)
    assert fdm["fcs/elevator-pos-rad"] == pytest.approx(trimmed.elevator_rad, abs=1e-15)
    fdm.run()
    assert fdm["propulsion/engine/thrust-lbs"] * LBF_N == pytest.approx(trimmed.thrust_N, 1e-12)
    # JSBSim's forces and moment at the gffsim trim balance: the same model, summed by JSBSim
    # (a wrong axis, unit or sign leaves m/s^2, not 1e-10; measured below 1e-10)
    assert abs(fdm["accelerations/udot-ft_sec2"] * FT_M) < 1e-9
    assert abs(fdm["accelerations/wdot-ft_sec2"] * FT_M) < 1e-9
    assert abs(fdm["accelerations/qdot-rad_sec2"]) < 1e-9


def test_the_stick_maps_onto_the_elevator_limits(
    jsbsim_of: Callable[..., Any], gff14: Aircraft
) -> None:
    # asymmetric limits: -20 deg up, +10 deg down; by hand: trim + stick * limit, clipped
    aircraft = gff14.replace(elevator_min_rad=math.radians(-20.0), elevator_max_rad=0.2)
    trimmed = gffsim.trim(aircraft, 40.0, 100.0)
    fdm = jsbsim_of(export_jsbsim(aircraft, trimmed, planet="flat"))
    trim = trimmed.elevator_rad
    for stick, trim_wheel, increment, expected in (
        (0.0, 0.0, 0.0, trim),
        (-0.5, 0.0, 0.0, trim - 0.5 * math.radians(20.0)),
        (0.25, 0.0, 0.0, trim + 0.25 * 0.2),
        (0.1, 0.1, 0.01, trim + 0.2 * 0.2 + 0.01),
        (1.0, 0.0, 0.0, 0.2),  # trim + full down is beyond the limit: clipped
        (-1.0, -0.5, 0.0, trim - math.radians(20.0)),  # stick + wheel held to -1
        (-1.0, -0.5, -0.2, math.radians(-20.0)),
        (0.0, 0.0, -1.0, math.radians(-20.0)),
    ):
        fdm["fcs/elevator-cmd-norm"] = stick
        fdm["fcs/pitch-trim-cmd-norm"] = trim_wheel
        fdm["fcs/elevator-cmd-rad"] = increment
        fdm.run()
        assert fdm["fcs/gffsim/elevator-command-rad"] == pytest.approx(expected, abs=1e-15)
        position = fdm["fcs/elevator-pos-rad"]  # FlightGear's display: over the limit, +-1
        limit = 0.2 if position >= 0 else math.radians(20.0)
        assert fdm["fcs/elevator-pos-norm"] == pytest.approx(position / limit, abs=1e-15)


def _jsbsim_history(fdm: Any, prop: str, frames: int) -> np.ndarray:
    values = []
    for _ in range(frames):
        fdm.run()
        values.append(fdm[prop])
    return np.array(values)


def test_the_servo_in_jsbsim_is_gffsim_s(jsbsim_of: Callable[..., Any], gff14: Aircraft) -> None:
    # a slow servo (1 rad/s) so that a 0.08 rad step meets the rate limit for 30 ms
    servo = Actuator(time_constant_s=0.05, rate_limit_radps=1.0)
    aircraft = gff14.replace(actuator=servo)
    trimmed = gffsim.trim(aircraft, 40.0, 100.0)
    fdm = jsbsim_of(export_jsbsim(aircraft, trimmed, planet="flat"))
    step_s, frames, low, high = 1e-3, 400, aircraft.elevator_min_rad, aircraft.elevator_max_rad
    target = trimmed.elevator_rad + 0.08
    fdm["fcs/elevator-cmd-rad"] = 0.08  # held from t = 0: over every step that follows
    flown = _jsbsim_history(fdm, "fcs/elevator-pos-rad", frames)
    times = step_s * np.arange(1, frames + 1)
    exact = solve_ivp(
        lambda _t, x: [servo_rate(x[0], target, low, high, 0.05, 1.0)],
        (0.0, times[-1]),
        [trimmed.elevator_rad],
        t_eval=times,
        rtol=1e-12,
        atol=1e-14,
        method="DOP853",
        max_step=1e-4,
    )
    assert np.max(np.diff(flown[:40])) == pytest.approx(1.0 * step_s, rel=1e-9)  # rate-limited
    assert np.max(np.abs(flown - exact.y[0])) < 1e-10


def test_the_spool_in_jsbsim_is_gffsim_s(jsbsim_of: Callable[..., Any], gff14: Aircraft) -> None:
    # full throttle for 3 s, then idle: spool-up 1.2 s, spool-down 0.533 s, and a 60 N/s rate
    # limit so that both transients start rate-limited
    engine = gff14.engine
    assert engine is not None
    import dataclasses

    slow = dataclasses.replace(engine, thrust_rate_limit_Nps=60.0)
    aircraft = gff14.replace(engine=slow)
    trimmed = gffsim.trim(aircraft, 40.0, 100.0)
    fdm = jsbsim_of(export_jsbsim(aircraft, trimmed, planet="flat"))
    step_s = 1e-3
    fdm["fcs/throttle-cmd-norm"] = 1.0
    up = _jsbsim_history(fdm, "propulsion/engine/thrust-lbs", 3000) * LBF_N
    fdm["fcs/throttle-cmd-norm"] = 0.0
    down = _jsbsim_history(fdm, "propulsion/engine/thrust-lbs", 3000) * LBF_N
    flown = np.concatenate([up, down])
    times = step_s * np.arange(1, 6001)

    def law(t: float, x: np.ndarray) -> list[float]:
        throttle = 1.0 if t <= 3.0 else 0.0
        return [
            spool_rate(
                x[0],
                throttle,
                aircraft.thrust_idle_N,
                aircraft.thrust_max_N,
                slow.spool_up_time_constant_s,
                slow.spool_down_time_constant_s,
                slow.thrust_rate_limit_Nps,
            )
        ]

    first = solve_ivp(
        law,
        (0, 3.0),
        [trimmed.thrust_N],
        t_eval=times[:3000],
        rtol=1e-12,
        atol=1e-10,
        method="DOP853",
        max_step=1e-3,
    )
    second = solve_ivp(
        law,
        (3.0, 6.0),
        [first.y[0, -1]],
        t_eval=times[3000:],
        rtol=1e-12,
        atol=1e-10,
        method="DOP853",
        max_step=1e-3,
    )
    exact = np.concatenate([first.y[0], second.y[0]])
    assert np.max(np.diff(up[:100])) == pytest.approx(60.0 * step_s, rel=1e-9)
    assert up[-1] - trimmed.thrust_N > 100.0 and down[-1] < 15.0  # both transients flown
    assert np.max(np.abs(flown - exact)) < 1e-8  # [N]; measured 1e-11


def test_a_linear_table_is_the_linear_model_in_jsbsim(
    jsbsim_of: Callable[..., Any], gff14: Aircraft
) -> None:
    # C_L and C_m tables built from the linear derivatives (C_D from the polar of the tabulated
    # C_L): JSBSim's trim balance is the linear model's, to rounding
    d = gff14.aero
    alpha = np.radians(np.arange(-10.0, 26.0, 5.0))
    tables = AeroTables(
        alpha_rad=tuple(alpha),
        lift=tuple(d.cl0 + d.cl_alpha_per_rad * alpha),
        pitching_moment=tuple(d.cm0 + d.cm_alpha_per_rad * alpha),
    )
    trimmed = gffsim.trim(gff14, 40.0, 100.0)  # the linear model's trim
    tabulated = gff14.replace(aero_tables=tables)
    fdm = jsbsim_of(export_jsbsim(tabulated, trimmed, planet="flat"), match_density=True)
    assert fdm["aero/gffsim/CL"] == pytest.approx(
        d.cl0 + d.cl_alpha_per_rad * trimmed.alpha_rad, abs=1e-14
    )
    fdm.run()
    assert abs(fdm["accelerations/wdot-ft_sec2"] * FT_M) < 1e-9
    assert abs(fdm["accelerations/qdot-rad_sec2"]) < 1e-9
    assert abs(fdm["accelerations/udot-ft_sec2"] * FT_M) < 1e-9


def test_a_stall_table_in_jsbsim_is_gffsim_s_pchip(
    jsbsim_of: Callable[..., Any], gff14: Aircraft
) -> None:
    # a lift curve through the stall (maximum 1.05 at 20 deg), its drag, C_m(alpha, delta_e)
    alpha_deg = np.array([-10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0])
    lift = np.array([-0.52, -0.26, -0.01, 0.24, 0.49, 0.80, 1.05, 0.90, 0.80])
    drag = np.array([0.05, 0.03, 0.025, 0.03, 0.05, 0.09, 0.15, 0.30, 0.45])
    elevator = np.radians([-25.0, 0.0, 25.0])
    moment = np.stack([0.04 - 0.2 * np.radians(alpha_deg) - 0.3 * e for e in elevator], axis=1)
    tables = AeroTables(
        alpha_rad=tuple(np.radians(alpha_deg)),
        lift=tuple(lift),
        drag=tuple(drag),
        elevator_rad=tuple(elevator),
        pitching_moment_elevator=tuple(tuple(row) for row in moment),
    )
    aircraft = gff14.replace(aero_tables=tables)
    trimmed = gffsim.trim(gff14, 40.0, 100.0)
    export = export_jsbsim(aircraft, trimmed, planet="flat")
    fdm = jsbsim_of(export)
    pchip = PchipInterpolator(np.radians(alpha_deg), lift)
    pchip_drag = PchipInterpolator(np.radians(alpha_deg), drag)
    for probe in np.radians([-7.3, 2.1, 17.5, 19.9, 21.2, 27.7]):
        fdm["ic/alpha-rad"] = probe
        assert fdm.run_ic()
        assert fdm["aero/alpha-rad"] == pytest.approx(probe, abs=1e-12)
        assert fdm["aero/gffsim/CL"] == pytest.approx(float(pchip(probe)), abs=TABLE_TOLERANCE)
        assert fdm["aero/gffsim/CD"] == pytest.approx(float(pchip_drag(probe)), abs=TABLE_TOLERANCE)
        # C_m(alpha, delta_e) of linear data is linear: exact at any elevator column mix
        expected = 0.04 - 0.2 * probe - 0.3 * fdm["fcs/elevator-pos-rad"]
        assert fdm["aero/gffsim/Cm-static"] == pytest.approx(expected, abs=1e-12)


def test_the_resampled_table_is_within_tolerance_of_pchip() -> None:
    knots = np.radians([-10.0, 0.0, 10.0, 15.0, 20.0, 25.0])
    values = np.array([-0.5, 0.0, 0.5, 0.78, 0.95, 0.7])
    alpha, resampled = resampled_table(tuple(knots), values)
    fine = np.linspace(knots[0], knots[-1], 200_001)
    error = np.abs(np.interp(fine, alpha, resampled) - PchipInterpolator(knots, values)(fine))
    assert error.max() <= TABLE_TOLERANCE
    assert set(knots) <= set(alpha)  # the measured knots are kept
    assert alpha.size < 4001


def test_model_names_and_planets_are_checked(gff14: Aircraft, trim_40mps: Any) -> None:
    for bad in ("", "../x", "a b", "x" * 65, "-x"):
        with pytest.raises(InputError, match="JSBSim model name"):
            check_model_name(bad)
    with pytest.raises(InputError, match="planet"):
        aircraft_xml(gff14, trim_40mps, name="gff14", planet="moon")


def test_the_flat_planet_is_only_written_when_asked(gff14: Aircraft, trim_40mps: Any) -> None:
    earth = aircraft_xml(gff14, trim_40mps, name="gff14")
    flat = aircraft_xml(gff14, trim_40mps, name="gff14", planet="flat")
    assert "<planet" not in earth and "<planet" in flat
    assert '<axis name="X"' not in earth and '<axis name="LIFT"' in earth  # one axis system


def test_the_aircraft_sits_on_its_gear(jsbsim_of: Callable[..., Any], gff14: Aircraft) -> None:
    # as ArduPilot SITL starts it: on the runway, at rest; JSBSim's ground trim then succeeds
    trimmed = gffsim.trim(gff14, 40.0, 100.0)
    fdm = jsbsim_of(export_jsbsim(gff14, trimmed), throttle=False)
    fdm["ic/h-agl-ft"] = 1.3 / FT_M
    fdm["ic/vt-fps"] = 0.0
    fdm["ic/theta-deg"] = 13.0
    assert fdm.run_ic()
    for _ in range(4000):
        fdm.run()
    assert [fdm[f"gear/unit[{k}]/WOW"] for k in range(3)] == [1.0, 1.0, 1.0]
    # the centre of gravity a tenth of the span up, less the 2 % static compression
    assert fdm["position/h-agl-ft"] * FT_M == pytest.approx(0.1 * gff14.span_m * 0.98, rel=0.01)
    assert abs(fdm["velocities/v-down-fps"]) < 1e-3
    fdm["simulation/do_simple_trim"] = 2  # raises if JSBSim's ground trim fails


@pytest.mark.parametrize(
    ("name", "export_at", "trim_at"),
    [("gff14", (40.0, 100.0), (60.0, 100.0)), ("gff-concept", (180.0, 3000.0), (220.0, 3000.0))],
)
def test_jsbsim_s_own_trim_finds_gffsim_s(
    jsbsim_of: Callable[..., Any], name: str, export_at: Any, trim_at: Any
) -> None:
    # JSBSim's trimmer (FGTrim, longitudinal: alpha, pitch trim, throttle) through the export's
    # stick, servo, throttle law and spool, from off-trim at another speed, against gffsim's
    # trim there: a second solver. Measured for gff14: 1.8e-7 rad, 6e-7 rad, 5e-6 N.
    aircraft = gffsim.load_aircraft(name)
    exported = gffsim.trim(aircraft, *export_at)
    target = gffsim.trim(aircraft, *trim_at)
    fdm = jsbsim_of(export_jsbsim(aircraft, exported, planet="flat"), match_density=True)
    fdm["ic/vt-fps"] = trim_at[0] / FT_M
    fdm["ic/alpha-rad"] = target.alpha_rad + 0.01
    fdm["ic/gamma-rad"] = 0.0
    assert fdm.run_ic()
    fdm["simulation/do_simple_trim"] = 1  # raises if JSBSim's trim fails
    assert fdm["aero/alpha-rad"] == pytest.approx(target.alpha_rad, abs=2e-6)
    assert fdm["fcs/elevator-pos-rad"] == pytest.approx(target.elevator_rad, abs=5e-6)
    assert fdm["propulsion/engine/thrust-lbs"] * LBF_N == pytest.approx(target.thrust_N, rel=1e-5)


def test_after_run_ic_the_engine_runs_at_the_trim_thrust(
    jsbsim_of: Callable[..., Any], gff14: Aircraft
) -> None:
    # the throttle lever untouched (JSBSim loads it at 0): the spool starts at the trim thrust
    # and, hands off, the lever at 0 spools it down toward idle as gffsim's law does
    trimmed = gffsim.trim(gff14, 40.0, 100.0)
    fdm = jsbsim_of(export_jsbsim(gff14, trimmed), throttle=False)
    assert fdm["fcs/throttle-cmd-norm"] == 0.0
    assert fdm["fcs/gffsim/thrust-lbf"] * LBF_N == pytest.approx(trimmed.thrust_N, rel=1e-14)
    assert fdm["fcs/elevator-pos-rad"] == pytest.approx(trimmed.elevator_rad, abs=1e-15)
    state = trimmed.thrust_N
    engine = gff14.engine
    assert engine is not None
    for _ in range(3):  # each step: the exact solution of the spool toward idle
        fdm.run()
        state = rate_limited_lag_step(
            state,
            gff14.thrust_idle_N,
            engine.spool_down_time_constant_s,
            engine.thrust_rate_limit_Nps,
            1e-3,
        )
        assert fdm["propulsion/engine/thrust-lbs"] * LBF_N == pytest.approx(state, rel=1e-12)


@pytest.mark.parametrize("offset_m", [0.05, -0.05])
def test_the_thrust_line_offset_is_in_balance_in_jsbsim(
    jsbsim_of: Callable[..., Any], gff14: Aircraft, offset_m: float
) -> None:
    # eq 12's thrust moment F_T Z_E (Z_E down; JSBSim's z up): the wrong sign would leave
    # JSBSim's qdot at 2 F_T Z_E / I_yy = 0.7 rad/s^2 at the gffsim trim, not 1e-9
    aircraft = gff14.replace(thrust_offset_z_m=offset_m)
    trimmed = gffsim.trim(aircraft, 40.0, 100.0)
    fdm = jsbsim_of(export_jsbsim(aircraft, trimmed, planet="flat"), match_density=True)
    fdm.run()
    assert abs(fdm["accelerations/qdot-rad_sec2"]) < 1e-9
    assert abs(fdm["accelerations/wdot-ft_sec2"] * FT_M) < 1e-9


def test_the_flightgear_file_points_at_the_model(gff14: Aircraft, trim_40mps: Any) -> None:
    import xml.etree.ElementTree as ET

    export = export_jsbsim(gff14, trim_40mps, name="gff14_fg")
    root = ET.fromstring(_written(export, "gff14_fg-set.xml"))
    assert root.tag == "PropertyList"
    assert root.findtext("sim/flight-model") == "jsb"
    assert root.findtext("sim/aero") == "gff14_fg"  # aircraft/gff14_fg/gff14_fg.xml beside it
    assert f"aircraft/{export.name}/{export.name}.xml" in export.files


def test_an_aircraft_name_that_is_no_file_name_asks_for_name(
    gff14: Aircraft, trim_40mps: Any
) -> None:
    with pytest.raises(InputError, match="give --name"):
        export_jsbsim(gff14.replace(name="GFF 14 %"), trim_40mps)
    assert export_jsbsim(gff14.replace(name="GFF 14 %"), trim_40mps, name="gff").name == "gff"
