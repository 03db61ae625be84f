"""Tabulated aerodynamics in the kernel: the interpolation, the two paths, what is flown."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from gffsim import doublet, pulse, simulate, simulate_batch, trim
from gffsim.aero import aero_coefficients, coefficient_slopes, max_lift
from gffsim.aircraft import AeroTables
from gffsim.dynamics.kernel import coefficients, kernel_parameters
from gffsim.dynamics.tables import pack, tabulated
from gffsim.errors import InputError

ALPHA_DEG = np.array([-10.0, -6.0, -2.0, 0.0, 3.0, 7.0, 12.0, 16.0, 18.0, 21.0, 26.0, 35.0])
# a lift curve with a stall at 18 deg and a flat post-stall shelf (monotone pieces, one turn)
LIFT = np.array([-0.52, -0.31, -0.11, -0.01, 0.14, 0.34, 0.59, 0.78, 0.84, 0.70, 0.62, 0.62])
DRAG = np.array([0.060, 0.035, 0.026, 0.025, 0.030, 0.045, 0.080, 0.120, 0.150, 0.260, 0.380, 0.60])
MOMENT = np.array([0.06, 0.05, 0.045, 0.0424, 0.04, 0.035, 0.02, -0.01, -0.03, -0.08, -0.12, -0.2])


@pytest.fixture(scope="module")
def stall_tables():
    return AeroTables(
        alpha_rad=tuple(np.radians(ALPHA_DEG)),
        lift=tuple(LIFT),
        drag=tuple(DRAG),
        pitching_moment=tuple(MOMENT),
    )


def test_the_interpolant_is_scipys_pchip(stall_tables):
    # a second implementation: scipy's PchipInterpolator in its own power-basis form
    alpha = np.radians(ALPHA_DEG)
    block = pack(stall_tables)
    query = np.linspace(alpha[0], alpha[-1], 2001)
    _, cl, _, cd, _, cm = tabulated(block, query, 0.0)
    for values, want in ((cl, LIFT), (cd, DRAG), (cm, MOMENT)):
        np.testing.assert_allclose(values, PchipInterpolator(alpha, want)(query), atol=2e-15)


def test_the_interpolant_is_monotone_where_the_data_are(stall_tables):
    # C_L rises to 18 deg, falls to 26 deg and is flat after; C_D rises from 0 deg: PCHIP keeps
    # each stretch monotone (no overshoot of the stall peak, none of the shelf)
    fine = np.radians(np.linspace(-10.0, 35.0, 9001))
    _, cl, _, cd, _, _ = tabulated(pack(stall_tables), fine, 0.0)
    rising, falling = (
        fine <= math.radians(18.0),
        (fine >= math.radians(18.0)) & (fine <= math.radians(26.0)),
    )
    assert np.all(np.diff(cl[rising]) >= 0) and np.all(np.diff(cl[falling]) <= 0)
    shelf = fine >= math.radians(26.0)
    np.testing.assert_allclose(cl[shelf], 0.62, atol=1e-15)
    assert np.all(np.diff(cd[fine >= 0.0]) >= 0)
    assert cl.max() == pytest.approx(0.84, abs=1e-15)  # the peak is the data's


def test_one_point_evaluation_equals_the_vectorised_one(stall_tables):
    # the compiled path evaluates one point at a time, NumPy many at once: the same numbers
    block = pack(stall_tables)
    rng = np.random.default_rng(5)
    points = rng.uniform(-0.2, 0.65, 200)  # past both ends too: the end cubics continue
    many = tabulated(block, points, 0.0)
    for n, alpha in enumerate(points):
        one = tabulated(block, float(alpha), 0.0)
        assert [float(v) for v in one[1::2]] == pytest.approx(
            [float(v[n]) for v in many[1::2]], abs=1e-15
        )


def test_elevator_surface_is_linear_between_columns_by_hand(gff14):
    # C_m(alpha, de) = Cm0 + Cma alpha + Cmde de sampled on knots: linear in both, so the
    # interpolant (PCHIP along alpha of straight lines, linear across columns) is exact
    d = gff14.aero
    alpha = np.radians(np.arange(-10.0, 31.0, 5.0))
    elevator = np.radians([-30.0, -10.0, 0.0, 12.0, 30.0])
    grid = d.cm0 + d.cm_alpha_per_rad * alpha[:, None] + 1.7 * d.cm_delta_e_per_rad * elevator
    tables = AeroTables(
        alpha_rad=tuple(alpha),
        elevator_rad=tuple(elevator),
        pitching_moment_elevator=tuple(map(tuple, grid)),
    )
    a = gff14.replace(aero_tables=tables)
    query_alpha, query_elevator = np.radians([2.3, -7.1, 19.9]), np.radians([4.0, -25.0, 11.0])
    got = aero_coefficients(query_alpha, 0.0, 30.0, query_elevator, a).pitching_moment
    by_hand = d.cm0 + d.cm_alpha_per_rad * query_alpha + 1.7 * d.cm_delta_e_per_rad * query_elevator
    np.testing.assert_allclose(got, by_hand, atol=1e-15)
    slopes = coefficient_slopes(query_alpha, query_elevator, a)
    np.testing.assert_allclose(
        slopes.moment_elevator_per_rad, 1.7 * d.cm_delta_e_per_rad, rtol=1e-8
    )
    # lift and drag stay linear: the polar of eq 17 by hand
    lift = d.cl0 + d.cl_alpha_per_rad * query_alpha
    c = aero_coefficients(query_alpha, 0.0, 30.0, query_elevator, a)
    np.testing.assert_allclose(c.lift, lift, atol=1e-15)
    np.testing.assert_allclose(c.drag, d.cd0 + gff14.induced_drag_factor * lift**2, atol=1e-15)


def test_without_a_drag_table_the_polar_uses_the_tabulated_lift(gff14, stall_tables):
    only_lift = AeroTables(alpha_rad=stall_tables.alpha_rad, lift=stall_tables.lift)
    a = gff14.replace(aero_tables=only_lift)
    alpha = math.radians(21.0)  # a knot past the stall: C_L = 0.70 there
    c = aero_coefficients(alpha, 0.0, 30.0, 0.05, a)
    d = gff14.aero
    assert c.lift == pytest.approx(0.70, abs=1e-15)
    assert c.drag == pytest.approx(d.cd0 + gff14.induced_drag_factor * 0.70**2, abs=1e-15)
    # C_m stays linear, elevator and all
    assert c.pitching_moment == pytest.approx(
        d.cm0 + d.cm_alpha_per_rad * alpha + d.cm_delta_e_per_rad * 0.05, abs=1e-15
    )


def test_a_moment_table_keeps_the_elevator_term(gff14, stall_tables):
    a = gff14.replace(aero_tables=stall_tables)
    c = aero_coefficients(math.radians(12.0), 0.0, 30.0, -0.1, a)
    assert c.pitching_moment == pytest.approx(
        0.02 + gff14.aero.cm_delta_e_per_rad * -0.1, abs=1e-15
    )


def test_max_lift_is_the_tables_peak(gff14, stall_tables):
    a = gff14.replace(aero_tables=stall_tables)
    assert max_lift(a) == (0.84, pytest.approx(math.radians(18.0), abs=1e-15))
    assert max_lift(gff14) is None  # linear lift has no stall
    rising = AeroTables(alpha_rad=stall_tables.alpha_rad[:8], lift=stall_tables.lift[:8])
    assert max_lift(gff14.replace(aero_tables=rising)) is None  # the peak is the table's end


def test_new_tables_bring_their_alpha_range(gff14, stall_tables):
    a = gff14.replace(aero_tables=stall_tables)
    assert (a.alpha_min_rad, a.alpha_max_rad) == (
        pytest.approx(math.radians(-10.0)),
        pytest.approx(math.radians(35.0)),
    )


def _linear_tables(aircraft):
    d = aircraft.aero
    alpha = np.radians(np.arange(-10.0, 30.01, 1.0))
    return AeroTables(
        alpha_rad=tuple(alpha),
        lift=tuple(d.cl0 + d.cl_alpha_per_rad * alpha),
        pitching_moment=tuple(d.cm0 + d.cm_alpha_per_rad * alpha),
    )


def test_tables_of_the_linear_derivatives_fly_the_linear_doublet(gff14):
    # PCHIP reproduces straight lines exactly (the harmonic-mean slopes of equal secants are
    # the secant), so the tabulated aircraft is the linear one, to rounding
    tabulated_gff = gff14.replace(
        aero_tables=_linear_tables(gff14),
        alpha_min_rad=gff14.alpha_min_rad,
        alpha_max_rad=gff14.alpha_max_rad,
    )
    elevator = doublet(math.radians(1.0), 1.0, 0.5)
    runs = [
        simulate(a, trim(a, 30.0, 100.0), 20.0, elevator=elevator) for a in (gff14, tabulated_gff)
    ]
    scale = np.array([30.0, 1.0, 1.0, 1.0, 100.0, 600.0])
    assert np.max(np.abs(runs[0].states - runs[1].states) / scale) < 1e-9


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_a_batch_flies_the_tables_as_one_aircraft_does(gff14, stall_tables, backend):
    pytest.importorskip("numba") if backend == "numba" else None
    a = gff14.replace(aero_tables=stall_tables)
    t = trim(a, 30.0, 100.0)
    elevator = doublet(math.radians(2.0), 1.0, 0.5)
    alone = simulate(a, t, 6.0, elevator=elevator, method="rk4", rate_hz=100.0)
    batch = simulate_batch([a, a], [t, t], 6.0, elevator=elevator, histories=1, backend=backend)
    np.testing.assert_allclose(batch.final_states[1][:6], alone.states[-1], rtol=1e-9, atol=1e-9)


def test_kernel_paths_agree_on_the_coefficients(gff14, stall_tables):
    a = gff14.replace(aero_tables=stall_tables)
    rows = kernel_parameters(a)
    alpha = np.radians([-9.0, 0.5, 17.9, 18.0, 30.0])
    numpy_path = coefficients(alpha, 0.02, rows.T.repeat(5, axis=1))
    for k, alpha_k in enumerate(alpha):
        row_path = coefficients(float(alpha_k), 0.02, rows[0])
        assert [float(v[k]) for v in numpy_path] == pytest.approx(
            [float(v) for v in row_path], abs=1e-15
        )


def test_stall_and_beyond_fly_to_the_tables_end(gff14, stall_tables):
    # a 10 deg nose-up pulse: the linear gff14 stops at its alpha_max of 16 deg within a
    # second; with the stall table the run goes on through the stall (18 deg), inside the
    # table's -10 to 35 deg, to the end
    a = gff14.replace(aero_tables=stall_tables)
    pull = pulse(math.radians(-10.0), 0.5, 1.0)
    linear = simulate(gff14, trim(gff14, 30.0, 300.0), 6.0, elevator=pull)
    stalled = simulate(a, trim(a, 30.0, 300.0), 6.0, elevator=pull)
    assert "alpha above" in linear.stop_reason and linear.time_s[-1] < 1.0
    assert stalled.completed
    assert np.max(stalled.states[:, 1]) > math.radians(19.0)


def test_a_batch_flies_one_set_of_tables(gff14, stall_tables):
    t = trim(gff14, 30.0, 100.0)
    with pytest.raises(InputError, match=r"aircraft 1 \('gff14'\) differ from those of aircraft 0"):
        simulate_batch([gff14, gff14.replace(aero_tables=stall_tables)], [t, t], 1.0)


def test_the_memory_of_a_tabulated_batch_is_bounded_before_it_is_allocated(
    gff14, stall_tables, monkeypatch
):
    import gffsim.batch as batch_module

    a = gff14.replace(aero_tables=stall_tables)
    width = len(kernel_parameters(a)[0])  # 27 + 6 + 7 x 12 knots = 117
    assert width == 27 + 6 + 7 * 12
    monkeypatch.setattr(batch_module, "MAX_PARAMETER_BYTES", 100 * width * 8)
    t = trim(a, 30.0, 100.0)
    with pytest.raises(InputError, match=r"101 aircraft with 117 parameters .* at most 100 per"):
        simulate_batch(a, [t] * 101, 1.0)
