"""Analysis of an aircraft with aerodynamic tables: trim, envelope, linearisation, modes,
handling, similarity, the batch step and the parameters.

Independent sources:
- the linear model itself: tables sampled from C_L0 + C_L_alpha alpha and C_m0 + C_m_alpha
  alpha (+ C_m_delta_e delta_e) are straight lines, which PCHIP reproduces exactly, so every
  analysis of the tabulated aircraft must give the linear aircraft's numbers to 1e-9;
- hand calculations: a C_m table shifted by 0.01 shifts the trim elevator by -0.01 / C_m_delta_e
  (eq 12) and nothing else; the stall table's C_L,max and alpha are its knot; the 1-g stall speed
  is sqrt(2 W / (rho S C_L,max)) and the trimmed low end sqrt(2 W / (rho S (C_L + C_D tan a)));
  n/alpha is q S C_L_alpha / W with the table's straight-segment slope;
- scipy.interpolate.PchipInterpolator as a second implementation of the interpolant, and the
  sign of the data's differences for monotonicity.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gffsim
from gffsim.aero import aero_coefficients, max_lift
from gffsim.aircraft import AeroTables
from gffsim.analysis.envelope import trim_envelope
from gffsim.analysis.handling import handling_qualities
from gffsim.analysis.linearize import linearize
from gffsim.analysis.modes import modal_analysis
from gffsim.atmosphere import GRAVITY_MPS2, isa
from gffsim.batch import _airframe_step_limit, simulate_batch
from gffsim.dynamics.kernel import kernel_parameters
from gffsim.errors import InputError, TrimError
from gffsim.parameters import ParameterSet
from gffsim.similarity import minimum_drag_airspeed_mps
from gffsim.trim import trim_batch

ALPHA_DEG = np.arange(-10.0, 30.01, 2.0)
ALPHA_RAD = np.radians(ALPHA_DEG)
ELEVATOR_RAD = np.radians(np.linspace(-25.0, 25.0, 11))
SPEEDS_MPS = (25.0, 32.0, 45.0, 60.0)
STALL_ALPHA_RAD = math.radians(18.0)
CL_MAX = 1.2
POST_STALL_SLOPE_PER_RAD = 0.1 * 180.0 / math.pi  # C_L falls 0.1 per degree past the stall


@pytest.fixture(scope="module")
def linear() -> gffsim.Aircraft:
    return gffsim.load_aircraft("gff14")


def sampled(aircraft: gffsim.Aircraft, *, shift: float = 0.0, surface: bool = False) -> AeroTables:
    """C_L and C_m (or C_m(alpha, delta_e)) sampled from the linear derivatives (eqs 18-19)."""
    d = aircraft.aero
    lift = tuple(d.cl0 + d.cl_alpha_per_rad * ALPHA_RAD)
    if not surface:
        moment = tuple(d.cm0 + shift + d.cm_alpha_per_rad * ALPHA_RAD)
        return AeroTables(alpha_rad=tuple(ALPHA_RAD), lift=lift, pitching_moment=moment)
    grid = tuple(
        tuple(
            d.cm0 + shift + d.cm_alpha_per_rad * a + d.cm_delta_e_per_rad * e for e in ELEVATOR_RAD
        )
        for a in ALPHA_RAD
    )
    return AeroTables(
        alpha_rad=tuple(ALPHA_RAD),
        lift=lift,
        elevator_rad=tuple(ELEVATOR_RAD),
        pitching_moment_elevator=grid,
    )


def with_tables(aircraft: gffsim.Aircraft, tables: AeroTables) -> gffsim.Aircraft:
    """The aircraft with tables, keeping its own alpha range (so the limits are the same)."""
    return aircraft.replace(
        aero_tables=tables,
        alpha_min_rad=aircraft.alpha_min_rad,
        alpha_max_rad=aircraft.alpha_max_rad,
    )


def stall_lift(alpha_rad):
    """C_L rising linearly from 0 at -2 deg to 1.2 at 18 deg, then falling 0.1 per degree."""
    rising = CL_MAX * (alpha_rad - math.radians(-2.0)) / (STALL_ALPHA_RAD - math.radians(-2.0))
    falling = CL_MAX - POST_STALL_SLOPE_PER_RAD * (alpha_rad - STALL_ALPHA_RAD)
    return np.where(alpha_rad <= STALL_ALPHA_RAD, rising, falling)


@pytest.fixture(scope="module")
def stalling(linear) -> gffsim.Aircraft:
    """gff14 with the stall table: its validity range is the table's, -10 to 30 deg."""
    return linear.replace(
        aero_tables=AeroTables(tuple(ALPHA_RAD), lift=tuple(stall_lift(ALPHA_RAD)))
    )


@pytest.mark.parametrize("surface", [False, True], ids=["Cm(alpha)", "Cm(alpha,elevator)"])
def test_tables_of_the_linear_model_trim_as_the_linear_model(linear, surface):
    tabulated = with_tables(linear, sampled(linear, surface=surface))
    for v in SPEEDS_MPS:
        a, b = gffsim.trim(linear, v, 100.0), gffsim.trim(tabulated, v, 100.0)
        assert b.alpha_rad == pytest.approx(a.alpha_rad, abs=1e-9)
        assert b.elevator_rad == pytest.approx(a.elevator_rad, abs=1e-9)
        assert b.thrust_N == pytest.approx(a.thrust_N, abs=1e-9)
    batch_a = trim_batch(linear, SPEEDS_MPS, 100.0)
    batch_b = trim_batch(tabulated, SPEEDS_MPS, 100.0)
    assert batch_b.ok.all()
    np.testing.assert_allclose(batch_b.inputs, batch_a.inputs, rtol=0, atol=1e-9)
    np.testing.assert_allclose(batch_b.alpha_rad, batch_a.alpha_rad, rtol=0, atol=1e-9)


def test_tables_of_the_linear_model_fly_and_linearise_as_the_linear_model(linear):
    tabulated = with_tables(linear, sampled(linear))
    doublet = gffsim.doublet(math.radians(1.0), 1.0, 0.5)
    runs = []
    for aircraft in (linear, tabulated):
        t = gffsim.trim(aircraft, 30.0, 100.0)
        runs.append(gffsim.simulate(aircraft, t, 20.0, elevator=doublet, method="rk4"))
        model = linearize(aircraft, t)
        runs.append(np.sort_complex(model.eigenvalues))
        runs.append(handling_qualities(modal_analysis(model)).subscale.n_alpha_g_per_rad)
    assert runs[0].completed and runs[3].completed
    np.testing.assert_allclose(runs[3].states, runs[0].states, rtol=0, atol=1e-9)
    np.testing.assert_allclose(runs[4], runs[1], rtol=0, atol=1e-9)
    assert runs[5] == pytest.approx(runs[2], rel=1e-9)
    # the doublet is felt: the run is not the trim held
    assert np.ptp(runs[0].states[:, 1]) > 1e-3
    # the batch path (its own step cap from the tables' slopes) flies them the same
    batches = [
        simulate_batch(aircraft, gffsim.trim(aircraft, 30.0, 100.0), 20.0, elevator=doublet)
        for aircraft in (linear, tabulated)
    ]
    np.testing.assert_allclose(batches[1].grid_s, batches[0].grid_s, rtol=0, atol=1e-12)
    np.testing.assert_allclose(batches[1].final_states, batches[0].final_states, rtol=0, atol=1e-9)
    assert minimum_drag_airspeed_mps(tabulated, 100.0) == pytest.approx(
        minimum_drag_airspeed_mps(linear, 100.0), rel=1e-9
    )


def test_tables_of_the_linear_model_have_the_linear_envelope(linear):
    tabulated = with_tables(linear, sampled(linear))
    a = trim_envelope(linear, [100.0], n_points=5).altitudes[0]
    b = trim_envelope(tabulated, [100.0], n_points=5).altitudes[0]
    assert (b.low_end.reason, b.high_end.reason) == (a.low_end.reason, a.high_end.reason)
    assert b.low_end.airspeed_mps == pytest.approx(a.low_end.airspeed_mps, rel=1e-9)
    assert b.high_end.airspeed_mps == pytest.approx(a.high_end.airspeed_mps, rel=1e-9)
    for name in ("airspeed_mps", "alpha_rad", "elevator_rad", "thrust_N"):
        np.testing.assert_allclose(b.column(name), a.column(name), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(b.short_period_wn_radps, a.short_period_wn_radps, rtol=1e-9)
    np.testing.assert_allclose(b.phugoid_zeta, a.phugoid_zeta, rtol=1e-8)
    assert b.stall_speed_mps is None  # no stall in a straight lift line


@pytest.mark.parametrize("surface", [False, True], ids=["Cm(alpha)", "Cm(alpha,elevator)"])
def test_a_shifted_moment_table_shifts_the_trim_elevator_by_hand(linear, surface):
    """C_m + 0.01 needs -0.01 / C_m_delta_e more elevator (eq 12); alpha and thrust stay."""
    plain = with_tables(linear, sampled(linear, surface=surface))
    shifted = with_tables(linear, sampled(linear, shift=0.01, surface=surface))
    expected = -0.01 / linear.aero.cm_delta_e_per_rad
    for v in SPEEDS_MPS:
        a, b = gffsim.trim(plain, v, 100.0), gffsim.trim(shifted, v, 100.0)
        assert b.elevator_rad - a.elevator_rad == pytest.approx(expected, abs=1e-10)
        assert b.alpha_rad == pytest.approx(a.alpha_rad, abs=1e-12)
        assert b.thrust_N == pytest.approx(a.thrust_N, abs=1e-9)
    batch = trim_batch(shifted, SPEEDS_MPS, 100.0).elevator_rad
    plain_batch = trim_batch(plain, SPEEDS_MPS, 100.0).elevator_rad
    np.testing.assert_allclose(batch - plain_batch, expected, rtol=0, atol=1e-10)


def test_a_stall_table_gives_its_cl_max_and_trims_on_the_front_side(stalling):
    cl_max, alpha = max_lift(stalling)
    assert cl_max == pytest.approx(CL_MAX, abs=1e-15)
    assert alpha == pytest.approx(STALL_ALPHA_RAD, abs=1e-15)
    # at 20 m/s the front-side trim needs C_L = 0.81 or so; the back side (C_L falling past
    # 18 deg) would balance too, near 24 deg, and must not be chosen
    t = gffsim.trim(stalling, 20.0, 100.0)
    assert t.alpha_rad < STALL_ALPHA_RAD
    c = aero_coefficients(t.alpha_rad, 0.0, 20.0, t.elevator_rad, stalling)
    assert float(c.lift) == pytest.approx(float(stall_lift(np.array(t.alpha_rad))), abs=1e-12)
    batch = trim_batch(stalling, [20.0, 10.0], 100.0)
    assert batch.alpha_rad[0] == pytest.approx(t.alpha_rad, abs=1e-12)
    assert batch.reason[1] == "lift_above_max"
    with pytest.raises(TrimError) as error:
        gffsim.trim(stalling, 10.0, 100.0)
    assert error.value.reason == "lift_above_max"
    assert error.value.limit == pytest.approx(CL_MAX)
    message = str(error.value)
    assert "C_L,max = 1.2" in message and "18.00 deg" in message and "too slow" in message
    assert "\n" not in message
    assert str(batch.error(1)) == message


def test_the_envelope_of_a_stall_table_ends_at_cl_max(stalling):
    env = trim_envelope(stalling, [0.0, 1000.0], n_points=3)
    w = stalling.mass_kg * GRAVITY_MPS2
    s = stalling.wing_area_m2
    for one in env.altitudes:
        rho = float(isa(one.altitude_m).density_kgpm3)
        assert one.stall_speed_mps == pytest.approx(
            math.sqrt(2 * w / (rho * s * CL_MAX)), rel=1e-12
        )
        assert one.low_end.reason == "lift_above_max"
        # level flight at the stall alpha: L + D tan(alpha) = W (eqs 9-10, T cos a = D)
        a = STALL_ALPHA_RAD
        cd = stalling.aero.cd0 + stalling.induced_drag_factor * CL_MAX**2  # eq 17 on C_L,max
        v_low = math.sqrt(2 * w / (rho * s * (CL_MAX + cd * math.tan(a))))
        assert one.low_end.airspeed_mps == pytest.approx(v_low, rel=1e-8)
        assert one.trims[0].alpha_rad == pytest.approx(a, abs=1e-6)
    text = repr(env) + env._repr_markdown_()
    assert "C_L,max = 1.2 at alpha = 18.00 deg" in text and "stall speed" in text
    assert "lift at max (stall)" in text


def test_n_alpha_uses_the_tables_local_slope(stalling):
    """On the straight rising part, dC_L/dalpha = 1.2 / 20 deg; n/alpha = q S C_La / W."""
    t = gffsim.trim(stalling, 30.0, 100.0)
    assert math.radians(2.0) < t.alpha_rad < math.radians(14.0)  # inside a straight stretch
    slope = CL_MAX / math.radians(20.0)
    rho = float(isa(100.0).density_kgpm3)
    expected = (
        0.5 * rho * 30.0**2 * stalling.wing_area_m2 * slope / (stalling.mass_kg * GRAVITY_MPS2)
    )
    hq = handling_qualities(modal_analysis(linearize(stalling, t)))
    assert hq.subscale.n_alpha_g_per_rad == pytest.approx(expected, rel=1e-8)


def test_the_interpolation_is_monotone_where_the_data_are(linear):
    """Finely between unevenly spaced knots, the flown C_L never turns where the data do not,
    never leaves the range of its two knots, and is scipy's PCHIP."""
    from scipy.interpolate import PchipInterpolator

    alpha = np.radians([-10.0, -7.0, -1.0, 0.0, 4.0, 11.0, 13.0, 14.5, 16.0, 22.0, 30.0])
    lift = np.array([-0.5, -0.45, -0.1, 0.0, 0.6, 1.0, 1.18, 1.25, 1.1, 0.8, 0.75])
    aircraft = linear.replace(aero_tables=AeroTables(tuple(alpha), lift=tuple(lift)))
    for k in range(alpha.size - 1):
        fine = np.linspace(alpha[k], alpha[k + 1], 201)
        flown = aero_coefficients(fine, 0.0, 30.0, 0.0, aircraft).lift
        steps = np.diff(flown)
        if lift[k + 1] > lift[k]:
            assert np.all(steps >= -1e-15), k
        else:
            assert np.all(steps <= 1e-15), k
        assert flown.min() >= min(lift[k], lift[k + 1]) - 1e-15
        assert flown.max() <= max(lift[k], lift[k + 1]) + 1e-15
        np.testing.assert_allclose(flown, PchipInterpolator(alpha, lift)(fine), rtol=0, atol=1e-13)
    assert max_lift(aircraft) == (1.25, pytest.approx(math.radians(14.5)))


def test_the_batch_step_cap_sees_the_steepest_table_slope(linear, stalling):
    """A linear aircraft's cap is the hand one of its derivatives, as before. The stall table's
    steepest slope is just past the peak: there PCHIP's cubic has slope 0 at 18 deg and the
    secant d = -0.1/deg at 20 deg, so its derivative d (4 t - 3 t^2) peaks at 4/3 d (t = 2/3);
    sampled at eighths of the interval the cap sees 85/64 d (t = 5/8). A light aircraft makes
    Z_alpha / V = q S C_La / (m V) the fastest rate."""
    states = np.array([[30.0, 0.05, 0.05, 0.0, 100.0, 0.0]])
    rho = float(isa(100.0).density_kgpm3)
    qs = 0.5 * rho * 30.0**2 * linear.wing_area_m2

    def cap(aircraft: gffsim.Aircraft, cl_alpha: float) -> float:
        d = aircraft.aero
        rates = (  # Etkin & Reid ch. 7: M_q, sqrt(M_alpha), Z_alpha / V, X_V
            qs
            * aircraft.mean_chord_m**2
            * abs(d.cm_q_per_rad)
            / (2 * 30.0 * aircraft.inertia_yy_kgm2),
            math.sqrt(
                qs * aircraft.mean_chord_m * abs(d.cm_alpha_per_rad) / aircraft.inertia_yy_kgm2
            ),
            qs * abs(cl_alpha) / (aircraft.mass_kg * 30.0),
            2 * qs * d.cd0 / (aircraft.mass_kg * 30.0),
        )
        return 0.25 / max(rates)

    assert _airframe_step_limit(kernel_parameters(linear), states) == pytest.approx(
        cap(linear, linear.aero.cl_alpha_per_rad), rel=1e-12
    )
    light = stalling.replace(mass_kg=1.0)
    got = _airframe_step_limit(kernel_parameters(light), states)
    d = POST_STALL_SLOPE_PER_RAD
    assert cap(light, 4 / 3 * d) < cap(light, CL_MAX / math.radians(20.0))  # Z_alpha binds
    assert cap(light, 4 / 3 * d) <= got <= cap(light, 85 / 64 * d) * (1 + 1e-9)
    assert got == pytest.approx(cap(light, 85 / 64 * d), rel=1e-6)


def test_parameters_a_table_replaces_are_refused(linear):
    lift_only = linear.replace(
        aero_tables=AeroTables(tuple(ALPHA_RAD), lift=tuple(stall_lift(ALPHA_RAD)))
    )
    moment = with_tables(linear, sampled(linear))
    surface = with_tables(linear, sampled(linear, surface=True))
    for aircraft, name, table in (
        (lift_only, "CL_alpha_per_rad", "CL"),
        (lift_only, "CL0", "CL"),
        (moment, "Cm_alpha_per_rad", "Cm"),
        (moment, "Cm0", "Cm"),
        (surface, "Cm_delta_e_per_rad", "Cm_elevator"),
    ):
        ps = ParameterSet([name])
        with pytest.raises(InputError) as error:
            ps.vector(aircraft)
        message = str(error.value)
        assert name in message and f"[aerodynamics.tables] {table}," in message
        assert "\n" not in message
        with pytest.raises(InputError):
            ps.aircraft(aircraft, ps.vector(linear))
    # the terms the tables leave alone still vary
    ps = ParameterSet(["Cm_q_per_rad", "Cm_delta_e_per_rad", "CD0", "oswald_efficiency"])
    theta = ps.vector(moment) * 1.1
    changed = ps.aircraft(moment, theta)
    np.testing.assert_allclose(ps.vector(changed), theta, rtol=1e-15)
    assert changed.aero_tables is moment.aero_tables


def test_the_papers_loop_estimates_what_the_tables_leave(linear):
    from gffsim.identification.paper_loop import LOOP_ESTIMATE, _estimable, _held_text

    assert _estimable(linear) == list(LOOP_ESTIMATE)
    tabulated = with_tables(linear, sampled(linear))
    assert _estimable(tabulated) == ["CD0", "Cm_q_per_rad", "Cm_delta_e_per_rad"]
    assert "C_L, C_m against alpha" in _held_text(tabulated)
    assert "2.8648 /rad" in _held_text(linear)


def test_a_nonlinear_trim_balances_the_tables_by_hand(linear):
    """Curved C_L, C_D and C_m(alpha, delta_e) tables whose elevator power halves beyond
    +-10 deg: the trim's forces and moment, rebuilt with scipy's PCHIP along alpha and np.interp
    between elevator columns, balance (eqs 9, 10, 12); and the elevator of the closed form
    (before the Newton polish) is already the trim's, the table being linear in delta_e."""
    from scipy.interpolate import PchipInterpolator

    from gffsim.trim import _thrust_and_elevator

    lift = 0.05 + 4.0 * ALPHA_RAD - 3.0 * np.clip(ALPHA_RAD, 0, None) ** 2
    drag = 0.03 + 0.9 * ALPHA_RAD**2
    power = np.where(
        np.abs(ELEVATOR_RAD) <= math.radians(10.0),
        ELEVATOR_RAD,
        np.sign(ELEVATOR_RAD)
        * (math.radians(10.0) + 0.5 * (np.abs(ELEVATOR_RAD) - math.radians(10.0))),
    )
    grid = 0.15 - 0.4 * ALPHA_RAD[:, None] - 0.8 * ALPHA_RAD[:, None] ** 2 - 0.5 * power[None, :]
    tables = AeroTables(
        tuple(ALPHA_RAD),
        lift=tuple(lift),
        drag=tuple(drag),
        elevator_rad=tuple(ELEVATOR_RAD),
        pitching_moment_elevator=tuple(tuple(row) for row in grid),
    )
    aircraft = linear.replace(aero_tables=tables, thrust_offset_z_m=0.02)
    checked = 0
    for v in (24.0, 30.0, 40.0):
        t = gffsim.trim(aircraft, v, 100.0, math.radians(2.0))
        a, e, thrust, gamma = t.alpha_rad, t.elevator_rad, t.thrust_N, t.gamma_rad
        qs = 0.5 * float(isa(100.0).density_kgpm3) * v**2 * aircraft.wing_area_m2
        w = aircraft.mass_kg * GRAVITY_MPS2
        cl, cd = PchipInterpolator(ALPHA_RAD, lift)(a), PchipInterpolator(ALPHA_RAD, drag)(a)
        columns = PchipInterpolator(ALPHA_RAD, grid, axis=0)(a)
        cm = np.interp(e, ELEVATOR_RAD, columns)
        assert thrust * math.cos(a) - qs * cd - w * math.sin(gamma) == pytest.approx(0, abs=1e-8)
        assert qs * cl + thrust * math.sin(a) - w * math.cos(gamma) == pytest.approx(0, abs=1e-8)
        assert cm + thrust * 0.02 / (qs * aircraft.mean_chord_m) == pytest.approx(0, abs=1e-12)
        guess = _thrust_and_elevator(a, aircraft, v, gamma, qs)[1]
        assert float(guess) == pytest.approx(e, abs=1e-12)
        checked += abs(e) > math.radians(10.0)  # some trims need the weaker outer segment
    assert checked == 2  # 15 and 20 deg at 30 and 40 m/s


def test_the_minimum_drag_speed_of_tables_against_scipy(linear):
    """With C_L and C_D tables (the polar of eq 17 sampled at 2 deg), the speed of the largest
    C_L / C_D, found independently by scipy's bounded minimiser on scipy's PCHIP of the same
    knots; near the polar's own C_L* = sqrt(C_D0 / k) (30.00 against 30.25 m/s)."""
    from scipy.interpolate import PchipInterpolator
    from scipy.optimize import minimize_scalar

    d, k = linear.aero, linear.induced_drag_factor
    lift = d.cl0 + d.cl_alpha_per_rad * ALPHA_RAD
    drag = d.cd0 + k * lift**2
    aircraft = linear.replace(
        aero_tables=AeroTables(tuple(ALPHA_RAD), lift=tuple(lift), drag=tuple(drag))
    )
    cl, cd = PchipInterpolator(ALPHA_RAD, lift), PchipInterpolator(ALPHA_RAD, drag)
    best = minimize_scalar(
        lambda a: -cl(a) / cd(a),
        bounds=(0.0, math.radians(20.0)),
        method="bounded",
        options={"xatol": 1e-12},
    )
    rho = float(isa(100.0).density_kgpm3)
    w = linear.mass_kg * GRAVITY_MPS2
    by_scipy = math.sqrt(2 * w / (rho * linear.wing_area_m2 * float(cl(best.x))))
    assert minimum_drag_airspeed_mps(aircraft, 100.0) == pytest.approx(by_scipy, rel=1e-6)
    # within 1 % of the polar's: PCHIP of the sampled parabola is not the parabola (its knot
    # slopes are harmonic means of the secants, not the parabola's slopes)
    polar = minimum_drag_airspeed_mps(linear, 100.0)
    assert minimum_drag_airspeed_mps(aircraft, 100.0) == pytest.approx(polar, rel=1e-2)


def test_linearisation_sees_the_tables_local_slope(linear, stalling):
    """Below 16 deg the stall table is the straight line C_L = 1.2 (alpha + 2 deg) / 20 deg,
    steeper than the model file's C_L_alpha: the tabulated aircraft's A and B are those of a
    linear aircraft with that line (eq 18), not of its own linear fields."""
    slope = CL_MAX / math.radians(20.0)
    line = linear.replace(cl_alpha_per_rad=slope, cl0=slope * math.radians(2.0))
    t_table, t_line = gffsim.trim(stalling, 30.0, 100.0), gffsim.trim(line, 30.0, 100.0)
    assert t_table.alpha_rad == pytest.approx(t_line.alpha_rad, abs=1e-12)
    a, b = linearize(stalling, t_table), linearize(line, t_line)
    np.testing.assert_allclose(a.A, b.A, rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(a.B, b.B, rtol=1e-8, atol=1e-9)
    own = linearize(linear, gffsim.trim(linear, 30.0, 100.0))
    z_alpha = a.index("alpha_rad")
    # the slopes differ: Z_alpha / V is -2.92 /s with the table, -2.44 /s with C_L_alpha = 2.86
    assert a.A[z_alpha, z_alpha] < own.A[z_alpha, z_alpha] - 0.4


def test_simulates_step_cap_sees_a_steeper_lift_table(linear):
    # a straight C_L table of slope 6 /rad (PCHIP reproduces it, so its steepest slope is 6):
    # simulate's fastest rate must be that of the linear aircraft whose C_L_alpha is 6, not
    # the file's 2.86 (which would step the table's aircraft too coarsely)
    from gffsim.simulate import _fastest_time_constant
    from gffsim.vehicle import FlightTestSetup

    steep = AeroTables(tuple(ALPHA_RAD), lift=tuple(-0.01 + 6.0 * ALPHA_RAD))
    x0 = np.array([12.0, 0.1, 0.1, 0.0, 100.0, 0.0])  # slow: Z_alpha / V is the fastest rate
    setup = FlightTestSetup()
    got = _fastest_time_constant(with_tables(linear, steep), setup, x0)[0]
    want = _fastest_time_constant(linear.replace(cl_alpha_per_rad=6.0), setup, x0)[0]
    assert got == pytest.approx(want, rel=1e-8)
    assert got < 0.9 * _fastest_time_constant(linear, setup, x0)[0]


def test_the_envelope_command_prints_the_stall_speed_by_hand(stalling, tmp_path, capsys):
    from gffsim.aircraft import write_aircraft
    from gffsim.cli import main

    path = write_aircraft(stalling, tmp_path / "stall.toml")
    assert main(["envelope", "--aircraft", str(path), "--altitude", "0"]) == 0
    out = capsys.readouterr().out
    rho = isa(0.0).density_kgpm3
    v_s = math.sqrt(2 * stalling.mass_kg * GRAVITY_MPS2 / (rho * stalling.wing_area_m2 * CL_MAX))
    assert f"C_L,max = {CL_MAX:.4g} at alpha = 18.00 deg" in out
    assert f"0 m: 1-g stall speed V_s = {v_s:.2f} m/s" in out
