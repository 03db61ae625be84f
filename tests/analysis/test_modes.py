"""Modes against the time response (damped-sinusoid fits), closed forms, and classification
by eigenvector content."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from gffsim.analysis.linearize import linearize
from gffsim.analysis.modes import modal_analysis, mode_from_roots
from gffsim.analysis.response import fit_damped_sinusoid
from gffsim.inputs import doublet
from gffsim.simulate import simulate
from gffsim.trim import trim

G = 9.80665


@pytest.fixture(scope="module")
def analysis(gff14, trim_40mps):
    return modal_analysis(linearize(gff14, trim_40mps))


@pytest.fixture(scope="module")
def response(gff14, trim_40mps):
    """A 0.1 deg doublet, small enough to stay linear, flown for 400 s."""
    return simulate(gff14, trim_40mps, 400.0, elevator=doublet(math.radians(0.1), 1.0, 0.5))


def test_phugoid_matches_a_fit_to_the_speed_response(analysis, response):
    t = response.time_s
    late = t >= 15.0  # the short period is long gone
    fit = fit_damped_sinusoid(t[late], response.airspeed_mps[late])
    assert fit.natural_frequency_radps == pytest.approx(analysis.phugoid.wn_radps, rel=0.02)
    assert fit.damping_ratio == pytest.approx(analysis.phugoid.zeta, rel=0.02)


def test_short_period_matches_a_fit_to_the_pitch_rate_response(analysis, response):
    t, q = response.time_s, response.pitch_rate_radps
    # peel the phugoid off first (fitted where only it remains), then fit the short period on
    # the 8 s after the doublet ends
    late = t >= 15.0
    phugoid = fit_damped_sinusoid(t[late], q[late])
    window = (t >= 2.0) & (t <= 10.0)
    fit = fit_damped_sinusoid(t[window], q[window] - phugoid(t[window]))
    assert fit.natural_frequency_radps == pytest.approx(analysis.short_period.wn_radps, rel=0.02)
    assert fit.damping_ratio == pytest.approx(analysis.short_period.zeta, rel=0.02)
    assert phugoid.natural_frequency_radps == pytest.approx(analysis.phugoid.wn_radps, rel=0.02)


def test_mode_quantities_from_roots_by_hand():
    sigma, omega = 0.5, 2.0
    mode = mode_from_roots("x", (complex(-sigma, omega), complex(-sigma, -omega)))
    wn = math.hypot(sigma, omega)
    assert mode.wn_radps == pytest.approx(wn) and mode.zeta == pytest.approx(sigma / wn)
    assert mode.period_s == pytest.approx(math.pi) and mode.oscillatory
    assert mode.time_to_half_s == pytest.approx(math.log(2) / sigma)
    assert mode.time_to_double_s == math.inf
    overdamped = mode_from_roots("y", (-1.0 + 0j, -4.0 + 0j))
    assert overdamped.wn_radps == pytest.approx(2.0) and overdamped.zeta == pytest.approx(1.25)
    assert overdamped.period_s == math.inf
    assert overdamped.time_to_half_s == pytest.approx(math.log(2))
    unstable = mode_from_roots("z", (complex(0.1, 0.3), complex(0.1, -0.3)))
    assert unstable.time_to_double_s == pytest.approx(math.log(2) / 0.1)
    assert unstable.zeta < 0 and unstable.time_to_half_s == math.inf


def test_modes_are_classified_by_content_not_order(analysis):
    sp, ph = analysis.short_period, analysis.phugoid
    assert sp.participation["alpha_rad"] + sp.participation["pitch_rate_radps"] > 0.9
    assert ph.participation["airspeed_mps"] + ph.participation["theta_rad"] > 0.9
    # the same model with its states listed in reverse order gives the same modes
    model = analysis.model
    order = list(reversed(range(len(model.state_names))))
    shuffled = dataclasses.replace(
        model,
        A=model.A[np.ix_(order, order)],
        B=model.B[order],
        C=np.eye(len(order)),
        D=np.zeros_like(model.B),
        state_names=tuple(model.state_names[i] for i in order),
        state_units=tuple(model.state_units[i] for i in order),
        output_names=tuple(model.state_names[i] for i in order),
        output_units=tuple(model.state_units[i] for i in order),
    )
    again = modal_analysis(shuffled)
    assert again.short_period.wn_radps == pytest.approx(sp.wn_radps, rel=1e-12)
    assert again.phugoid.zeta == pytest.approx(ph.zeta, rel=1e-9)


def test_overdamped_phugoid_at_high_speed_is_still_found(gff14):
    # at 100 m/s this airframe's phugoid splits into two real roots; the fast real roots of
    # neither mode get mixed up, because classification uses participation
    fast = modal_analysis(linearize(gff14, trim(gff14, 100.0, 100.0)))
    assert not fast.phugoid.oscillatory and fast.phugoid.zeta > 1.0
    assert all(abs(r.imag) < 1e-12 for r in fast.phugoid.roots)
    assert fast.short_period.oscillatory
    assert abs(fast.short_period.roots[0].real) > 10 * abs(fast.phugoid.roots[0].real)


def test_height_mode_is_neutral(analysis):
    (height,) = analysis.others
    assert abs(height.roots[0]) < 1e-9 and height.participation["altitude_m"] > 0.9


def test_lanchester_phugoid_closed_form(analysis, trim_40mps):
    cl = -0.0100 + 2.8648 * trim_40mps.alpha_rad
    cd = 0.0250 + cl**2 / (math.pi * 0.8 * 1.47**2 / 0.92)
    lanchester = analysis.phugoid_lanchester
    assert lanchester.wn_radps == pytest.approx(math.sqrt(2) * G / 40.0, rel=1e-12)
    assert lanchester.zeta == pytest.approx(cd / (math.sqrt(2) * cl), rel=1e-12)
    labels = [row[0] for row in analysis.comparison()]
    assert labels == [
        "short period, two-state (alpha, q)",
        "phugoid, alpha and q quasi-steady",
        "phugoid, Lanchester",
    ]


def test_modes_are_found_fast_and_high(gff14):
    # at 250 m/s and 19 km the height root's altitude participation falls below one half; it is
    # still the root that moves altitude most
    fast = modal_analysis(linearize(gff14, trim(gff14, 250.0, 19000.0)))
    assert fast.others[0].participation["altitude_m"] == max(
        fast.participation[fast.model.index("altitude_m")]
    )
    assert fast.short_period.oscillatory
    assert fast.short_period.wn_radps > 5 * fast.phugoid.wn_radps


def test_repr_is_one_screen_with_the_mode_numbers(analysis):
    """The repr was 6.6 k characters of eigenvectors; now the table of modes, which a reader can
    check against the modes themselves (not against a pasted output)."""
    text = repr(analysis)
    assert len(text) < 1000 and len(text.splitlines()) <= 8
    assert "array(" not in text and "participation" not in text
    sp = analysis.short_period
    assert f"{sp.wn_radps:.4f}" in text and f"{sp.zeta:.4f}" in text
    assert f"{analysis.phugoid.period_s:.2f}" in text
    table = analysis._repr_markdown_()
    assert table.count("\n| ") == 6  # the header and five modes
    assert f"| phugoid, Lanchester | {analysis.phugoid_lanchester.wn_radps:.4f} |" in table
    assert len(repr(sp)) < 150 and f"wn {sp.wn_radps:.4f} rad/s" in repr(sp)


def test_two_real_roots_of_opposite_sign_have_no_natural_frequency():
    """omega_n^2 = lambda1 lambda2 (the constant term of s^2 + 2 zeta omega_n s + omega_n^2) is
    negative for real roots of opposite sign, so omega_n is not real. Before, it was printed as
    0.0000 and written as 0.0 in JSON, a frequency the mode does not have."""
    grow = 5.9
    mode = mode_from_roots("short period", (complex(-10.9), complex(grow)))
    assert math.isnan(mode.wn_radps) and math.isnan(mode.zeta)
    assert mode.divergent and not mode.oscillatory
    assert mode.time_to_double_s == pytest.approx(math.log(2) / grow, rel=1e-12)
    assert mode.time_to_half_s == math.inf
    _, wn, zeta, period, settle = mode.summary_row()
    assert (wn, zeta, period) == ("-", "-", "-")
    assert settle == f"doubles in {math.log(2) / grow:.2f}"  # 0.12 s
    summary = mode.as_dict()
    assert summary["wn_radps"] is None and summary["zeta"] is None
    assert summary["divergent"] is True and "time to double 0.12" in repr(mode)
    # a root exactly at 0 still has omega_n = 0 (and is neutral, not divergent)
    neutral = mode_from_roots("phugoid", (complex(-0.075), complex(0.0)))
    assert neutral.wn_radps == 0.0 and not neutral.divergent


def test_statically_unstable_aircraft_short_period_diverges(gff14):
    """Cm_alpha = +0.5 /rad at 40 m/s, 100 m: the exact short period is two real roots of
    opposite sign (about -10.9 and +5.9 1/s). By Vieta, the product of the two-state roots is
    det(A_sp), negative here, so no natural frequency exists; the table and JSON say so."""
    unstable = gff14.replace(aero=dataclasses.replace(gff14.aero, cm_alpha_per_rad=0.5))
    analysis = modal_analysis(linearize(unstable, trim(unstable, 40.0, 100.0)))
    sp = analysis.short_period
    roots = sorted(r.real for r in sp.roots)
    assert all(abs(r.imag) < 1e-12 for r in sp.roots)
    assert roots[0] < 0 < roots[1]
    assert roots == pytest.approx([-10.9, 5.9], abs=0.1)
    a_sp = analysis.model.short_period().A
    two_state = analysis.short_period_two_state.roots
    assert (two_state[0] * two_state[1]).real == pytest.approx(np.linalg.det(a_sp), rel=1e-9)
    assert np.linalg.det(a_sp) < 0
    for mode in (sp, analysis.short_period_two_state):
        assert math.isnan(mode.wn_radps) and mode.as_dict()["wn_radps"] is None
    assert sp.time_to_double_s == pytest.approx(math.log(2) / roots[1], rel=1e-12)
    _, rows = analysis.summary_rows()
    assert rows[0][1:] == ("-", "-", "-", f"doubles in {math.log(2) / roots[1]:.2f}")
    assert "nan" not in repr(analysis) and "0.0000" not in repr(analysis)


def test_a_statically_unstable_table_splits_into_real_short_period_roots_and_a_phugoid_pair():
    # a C_m table of slope +0.012 /rad (statically unstable) at 25 m/s: A has two real roots
    # (one divergent) and a complex pair; a complex root goes with its conjugate, so the short
    # period is the real pair (it leans to alpha and q) and the phugoid the complex pair
    import gffsim
    from gffsim.aircraft import AeroTables
    from gffsim.analysis.linearize import linearize

    base = gffsim.load_aircraft("gff14")
    alpha = np.radians(np.arange(-10.0, 31.0, 2.0))
    unstable = base.replace(
        aero_tables=AeroTables(tuple(alpha), pitching_moment=tuple(base.aero.cm0 + 0.012 * alpha)),
        alpha_min_rad=base.alpha_min_rad,
        alpha_max_rad=base.alpha_max_rad,
    )
    model = linearize(unstable, gffsim.trim(unstable, 25.0, 0.0))
    result = modal_analysis(model)
    roots = np.linalg.eigvals(result.model.A)
    short, slow = np.array(result.short_period.roots), np.array(result.phugoid.roots)
    assert np.all(short.imag == 0) and short.real.max() > 0  # aperiodic, one root divergent
    assert slow[0] == pytest.approx(np.conj(slow[1]), abs=1e-12) and slow[0].imag != 0
    height = np.array([r.roots[0] for r in result.others])
    found = np.sort_complex(np.concatenate([short, slow, height]))
    np.testing.assert_allclose(found, np.sort_complex(roots), atol=1e-9)
