"""Parameter vectors: model-file fields to theta and back, batches, bounds and provenance.

Independent sources: the model file's own text (read as TOML, converted by hand from degrees),
the model-file reader's verdict on the same value (a second check of the ranges), a hand-solved
level trim (eqs 9-10 with gamma = 0, sea-level density 1.2250 kg/m^3 of USSA 1976), and the
single-aircraft equations of motion for each row of a batch.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import brentq

from gffsim.aircraft import aircraft_to_data, load_aircraft, parse_aircraft
from gffsim.aircraft.files import AircraftFile, read_aircraft_file
from gffsim.dynamics import longitudinal_derivatives
from gffsim.errors import InputError, ModelFileError
from gffsim.inputs import step
from gffsim.parameters import MAX_BATCH, PARAMETER_FIELDS, ParameterSet
from gffsim.simulate import simulate
from gffsim.tomlfiles import schema_fields
from gffsim.trim import trim
from gffsim.vehicle import FlightTestSetup

NAMES = ["CD0", "aerodynamics.Cm_q_per_rad", "mass_kg", "inertia_yy_kgm2", "alpha_max_deg"]


@pytest.fixture(scope="module")
def gff14():
    return load_aircraft("gff14")


def test_theta_holds_the_model_file_values_in_si_and_radians(gff14):
    _, data = read_aircraft_file("gff14")  # the file's text, not the Aircraft
    ps = ParameterSet(NAMES)
    assert ps.names == ("CD0", "Cm_q_per_rad", "mass_kg", "inertia_yy_kgm2", "alpha_max_rad")
    assert ps.units == ("", "1/rad", "kg", "kg m^2", "rad")
    assert ps.fields[-1] == "aerodynamics.alpha_max_deg"
    expected = [
        data["aerodynamics"]["CD0"],
        data["aerodynamics"]["Cm_q_per_rad"],
        data["mass"]["mass_kg"],
        data["mass"]["inertia_yy_kgm2"],
        data["aerodynamics"]["alpha_max_deg"] * math.pi / 180.0,
    ]
    np.testing.assert_allclose(ps.vector(gff14), expected, rtol=1e-15, atol=0)


def test_every_field_of_the_aircraft_own_tables_maps_back_to_the_file():
    """All 20 parameters: theta -> aircraft -> model-file tables gives theta (degrees by hand)."""
    base = load_aircraft("gff14")  # with its engine and servo: the limits are the aircraft's
    ps = ParameterSet(PARAMETER_FIELDS)
    theta = ps.vector(base) * (1.0 + 0.01 * np.arange(1, len(ps) + 1) / len(ps))
    data = aircraft_to_data(ps.aircraft(base, theta))
    for k, field in enumerate(ps.fields):
        table, name = field.split(".")
        value = data[table][name]
        if name.endswith("_deg"):
            value = value * math.pi / 180.0
        assert value == pytest.approx(theta[k], rel=1e-14), field
    # and the parameters cover every numeric field of those tables of the schema
    tables = {"mass", "geometry", "aerodynamics", "propulsion", "controls"}
    numeric = [f.name for f in schema_fields(AircraftFile) if f.numeric]
    assert sorted(PARAMETER_FIELDS) == sorted(n for n in numeric if n.split(".")[0] in tables)


def test_round_trips_are_exact(gff14):
    ps = ParameterSet(NAMES)
    theta = np.array([0.031, -2.1, 21.5, 4.3, 0.3])
    assert np.array_equal(ps.vector(ps.aircraft(gff14, theta)), theta)
    assert ps.aircraft(gff14, ps.vector(gff14)) == gff14  # every field, sources too
    rows = theta * np.linspace(0.9, 1.1, 7)[:, None]
    assert np.array_equal(ps.vector(ps.batch(gff14, rows)), rows)


def test_the_batch_rows_are_the_single_aircraft_and_fly_the_same(gff14):
    ps = ParameterSet(NAMES)
    rng = np.random.default_rng(4)
    n = 9
    rows = ps.vector(gff14) * rng.uniform(0.8, 1.2, (n, len(ps)))
    batch = ps.batch(gff14, rows)
    x = np.column_stack(
        [
            rng.uniform(25, 60, n),  # V [m/s]
            rng.uniform(-0.05, 0.2, n),  # alpha [rad]
            rng.uniform(-0.1, 0.3, n),  # theta [rad]
            rng.uniform(-0.5, 0.5, n),  # q [rad/s]
            rng.uniform(0, 2000, n),  # h [m]
            np.zeros(n),
        ]
    )
    u = np.column_stack([rng.uniform(-0.1, 0.1, n), rng.uniform(5, 150, n)])
    together = longitudinal_derivatives(0.0, x, u, batch)
    assert together.shape == (n, 6)
    for i in range(n):
        one = ps.aircraft(gff14, rows[i])
        assert ps.vector(one).tolist() == rows[i].tolist()
        assert one.mass_kg == batch.mass_kg[i] and one.aero.cd0 == batch.aero.cd0[i]
        alone = longitudinal_derivatives(0.0, x[i], u[i], one)
        np.testing.assert_allclose(together[i], alone, rtol=1e-12, atol=1e-12)


def _hand_level_trim_thrust_N(aircraft, airspeed_mps):
    """Level trim at sea level solved by hand: T sin a + L = m g and T cos a = D (eqs 9-10)."""
    rho, g = 1.2250, 9.80665  # USSA 1976 sea level; standard gravity
    qs = 0.5 * rho * airspeed_mps**2 * aircraft.wing_area_m2
    d = aircraft.aero
    k = 1.0 / (math.pi * d.oswald_efficiency * aircraft.span_m**2 / aircraft.wing_area_m2)

    def lift(a):
        return qs * (d.cl0 + d.cl_alpha_per_rad * a)

    def drag(a):
        return qs * (d.cd0 + k * (d.cl0 + d.cl_alpha_per_rad * a) ** 2)

    alpha = brentq(lambda a: lift(a) + drag(a) * math.tan(a) - aircraft.mass_kg * g, -0.2, 0.4)
    return drag(alpha) / math.cos(alpha), qs


def test_a_changed_cd0_changes_the_trim_drag_as_the_hand_formula_says(gff14):
    ps = ParameterSet(["CD0"])
    base_cd0 = ps.vector(gff14)[0]
    thrusts = []
    for cd0 in (base_cd0, base_cd0 + 0.01):
        aircraft = ps.aircraft(gff14, [cd0])
        flown = trim(aircraft, airspeed_mps=40.0, altitude_m=0.0).thrust_N
        hand, qs = _hand_level_trim_thrust_N(aircraft, 40.0)
        assert flown == pytest.approx(hand, rel=1e-4)  # 1.2250 is given to 5 digits
        thrusts.append(flown)
    # to first order the extra drag is q S dCD0, 9.016 N; the extra thrust's T sin(alpha) carries
    # a little weight, so C_L and the induced drag fall slightly (0.26 % here)
    assert thrusts[1] - thrusts[0] == pytest.approx(qs * 0.01, rel=5e-3)


def test_bounds_are_the_model_file_ranges_and_agree_with_the_reader(gff14):
    ps = ParameterSet(PARAMETER_FIELDS)
    ranges = {f.name: f.range for f in schema_fields(AircraftFile)}
    for k, p in enumerate(ps.parameters):
        factor = math.pi / 180.0 if p.field.endswith("_deg") else 1.0
        assert (ps.lower[k], ps.upper[k]) == (
            ranges[p.field].low * factor,
            ranges[p.field].high * factor,
        )
    # the same value is refused by the parameter set and by the model-file reader
    single = ParameterSet(["aerodynamics.CD0"])
    with pytest.raises(
        InputError, match=r"^parameter CD0 = 1\.5 is outside the plausible range 0 to 1$"
    ):
        single.aircraft(gff14, [1.5])
    data = aircraft_to_data(gff14)
    data["aerodynamics"]["CD0"] = 1.5
    with pytest.raises(ModelFileError, match="CD0"):
        parse_aircraft(data)
    # degrees in the file, radians in theta: the message gives both
    alpha = ParameterSet(["alpha_max_deg"])
    with pytest.raises(
        InputError, match=r"alpha_max_rad = 1\.6 .*-1\.5708 to 1\.5708 rad \(-90 to 90 deg"
    ):
        alpha.aircraft(gff14, [1.6])
    alpha.aircraft(gff14, [math.radians(89.0)])  # inside: accepted


def test_bad_theta_is_one_line_naming_the_parameter_and_row(gff14):
    ps = ParameterSet(NAMES)
    rows = np.tile(ps.vector(gff14), (4, 1))
    rows[2, 2] = 0.0  # mass below 0.01 kg
    with pytest.raises(InputError, match=r"^parameter mass_kg in row 2 = 0 is outside .*0\.01 to"):
        ps.batch(gff14, rows)
    rows[2, 2] = np.nan
    with pytest.raises(InputError, match="mass_kg in row 2 = nan"):
        ps.batch(gff14, rows)
    with pytest.raises(InputError, match=r"shape \(4,\)"):
        ps.aircraft(gff14, [1.0, 2.0, 3.0, 4.0])
    with pytest.raises(InputError, match="a batch needs"):
        ps.batch(gff14, ps.vector(gff14))
    with pytest.raises(InputError, match="N from 1 to"):
        ps.batch(gff14, np.zeros((MAX_BATCH + 1, len(ps))))
    with pytest.raises(InputError, match="single aircraft, not a batch"):
        ps.aircraft(ps.batch(gff14, rows[:2]), rows[0])


def test_unknown_or_repeated_names_are_refused():
    with pytest.raises(InputError, match=r"^unknown parameter 'CDO' \(did you mean 'CD0'\?\)"):
        ParameterSet(["CDO"])
    for provenance in ("name", "aircraft.name", "sources", "description"):
        with pytest.raises(InputError, match="unknown parameter"):
            ParameterSet([provenance])
    with pytest.raises(InputError, match="engine"):  # a subsystem's field is not a parameter
        ParameterSet(["engine.fuel_capacity_kg"])
    with pytest.raises(InputError, match="named twice"):
        ParameterSet(["CD0", "aerodynamics.CD0"])
    with pytest.raises(InputError, match="at least one"):
        ParameterSet([])


def test_provenance_stays_with_the_aircraft_and_out_of_theta(gff14):
    ps = ParameterSet(NAMES)
    theta = ps.vector(gff14) * 1.05
    changed = ps.aircraft(gff14, theta)
    assert changed.name == gff14.name and changed.description == gff14.description
    assert dict(changed.sources) == dict(gff14.sources) and gff14.sources
    assert changed.engine is gff14.engine and changed.actuator is gff14.actuator
    assert changed.sensors == gff14.sensors
    assert theta.dtype == np.float64 and theta.shape == (len(NAMES),)
    assert not {"name", "sources", "description"} & set(ps.names)
    assert gff14.aero.cd0 == 0.025  # the base is untouched (the file's value)


def test_thrust_max_from_theta_drives_the_engine_of_the_aircraft(gff14):
    """The aircraft owns the thrust limits: theta's thrust_max_N = 200 N is what its engine does.

    By hand: full throttle commands T_max = 200 N, reached by the first-order spool
    T(t) = 200 - (200 - T0) exp(-(t - 1) / 1.2) after a step at 1 s (tau_up = 1.2 s); the trim
    throttle is (T0 - 7) / (200 - 7), T0 being the trim thrust (which T_max does not change).
    """
    thrust = ParameterSet(["thrust_max_N"])
    strong = thrust.aircraft(gff14, [200.0])
    assert strong.engine == gff14.engine  # the same engine, now under the new limit
    start = trim(strong, 40.0, 100.0)
    t0 = start.thrust_N
    assert start.throttle == pytest.approx((t0 - 7.0) / (200.0 - 7.0), rel=1e-12)
    engine = strong.engine
    assert engine.thrust_command_N(1.0, strong.thrust_idle_N, strong.thrust_max_N) == 200.0
    # steady at full throttle: 200 N is a fixed point of the spool, 160 N is not
    assert engine.thrust_rate_Nps(200.0, 1.0, strong.thrust_idle_N, strong.thrust_max_N) == 0.0
    assert engine.thrust_rate_Nps(160.0, 1.0, strong.thrust_idle_N, strong.thrust_max_N) > 0.0
    run = simulate(
        strong, start, 12.0, throttle_increment=step(1.0, 1.0), setup=FlightTestSetup(engine=True)
    )
    assert run.completed, run.stop_reason
    t = run.time_s
    expected = np.where(t < 1.0, t0, 200.0 - (200.0 - t0) * np.exp(-(t - 1.0) / 1.2))
    np.testing.assert_allclose(run.thrust_N, expected, atol=1e-6)
    assert run.thrust_N[-1] == pytest.approx(200.0, abs=200 * math.exp(-11 / 1.2))
    assert run.thrust_N.max() > 199.0  # well past the engine file's 160 N


def test_elevator_limits_from_theta_stop_the_servo(gff14):
    """The servo's position limits are the aircraft's: elevator_min_deg = -10 stops it there."""
    agile = gff14.replace(alpha_min_rad=-1.5, alpha_max_rad=1.5)  # violent input, no alpha stop
    limits = ParameterSet(["elevator_min_deg", "elevator_max_deg"])
    narrow = limits.aircraft(agile, [math.radians(-10.0), math.radians(10.0)])
    start = trim(narrow, 40.0, 100.0)
    run = simulate(
        narrow,
        start,
        1.0,
        elevator=step(math.radians(-40.0), 0.2),
        rate_hz=1000.0,
        setup=FlightTestSetup(actuator=True),
    )
    # the command goes to 7.9 - 40 deg; the surface stops at -10 deg (not the file's -25 deg)
    assert run.extra["elevator_cmd_rad"].min() < math.radians(-30.0)
    assert run.elevator_rad.min() >= math.radians(-10.0) - 1e-9
    # 0.8 s after the step, 16 lags of 0.05 s: within 15 deg e^-15 of the limit by hand
    assert run.elevator_rad[-1] == pytest.approx(math.radians(-10.0), abs=math.radians(15) * 1e-6)


def test_a_batch_of_thrust_limits_keeps_the_engine_and_gives_each_row_its_own_limit(gff14):
    batch = ParameterSet(["thrust_max_N"]).batch(gff14, [[160.0], [200.0], [120.0]])
    assert batch.engine == gff14.engine
    # full-throttle command, row by row: T_max of each row
    command = batch.engine.thrust_command_N(1.0, batch.thrust_idle_N, batch.thrust_max_N)
    np.testing.assert_array_equal(command, [160.0, 200.0, 120.0])
    # half throttle: 7 + 0.5 (T_max - 7) by hand
    half = batch.engine.thrust_command_N(0.5, batch.thrust_idle_N, batch.thrust_max_N)
    np.testing.assert_allclose(half, [83.5, 103.5, 63.5], rtol=1e-15)


def test_importing_the_module_loads_no_pydantic():
    code = (
        "import json, sys\n"
        "import gffsim.parameters\n"
        "print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] == 'pydantic')))\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout) == []


def test_acting_leaves_out_the_terms_a_table_replaces(gff14):
    from gffsim.aircraft import AeroTables
    from gffsim.parameters import acting

    names = ("CD0", "oswald_efficiency", "CL0", "CL_alpha_per_rad", "Cm0", "Cm_q_per_rad",
             "Cm_delta_e_per_rad", "mass.mass_kg")  # fmt: skip
    assert acting(names, gff14) == names
    alpha = tuple(np.radians([-10.0, 0.0, 10.0, 20.0]))
    grid = tuple((0.0, 0.0) for _ in alpha)
    surface = AeroTables(alpha_rad=alpha, elevator_rad=(-0.5, 0.5), pitching_moment_elevator=grid)
    assert acting(names, gff14.replace(aero_tables=surface)) == (
        "CD0", "oswald_efficiency", "CL0", "CL_alpha_per_rad", "Cm_q_per_rad", "mass.mass_kg"
    )  # fmt: skip
    lift_drag = AeroTables(alpha_rad=alpha, lift=(0.0,) * 4, drag=(0.1,) * 4)
    assert acting(names, gff14.replace(aero_tables=lift_drag)) == (
        "Cm0", "Cm_q_per_rad", "Cm_delta_e_per_rad", "mass.mass_kg"
    )  # fmt: skip
