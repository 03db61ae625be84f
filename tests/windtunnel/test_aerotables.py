"""The corrected tunnel curves as model-file tables, and the linear-range fits beside them.

Independent sources: averages and least squares done by hand with numpy (numpy.polyfit) and
scipy.stats.linregress on points selected here, the sample generator's documented lift curve
(scripts/make_tunnel_sample.py) for the stall, and PCHIP's shape rule for the maximum.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy import stats
from scipy.interpolate import PchipInterpolator

from gffsim.windtunnel import reduce_file
from gffsim.windtunnel.aerotables import (
    DEFAULT_ALPHA_BIN_RAD,
    average_by_alpha,
    linear_range_mask,
    tunnel_aero_model,
)

ASPECT_RATIO_GFF14 = 1.47**2 / 0.92  # gff14's b^2 / S (its model file)


@pytest.fixture(scope="module")
def sample():
    result = reduce_file()
    return result, tunnel_aero_model(result.reduced, result.analysis, ASPECT_RATIO_GFF14)


def test_points_within_a_bin_are_averaged_and_the_knots_increase():
    # out of order, two runs at ~0 and ~1 deg, a lone point at 3 deg, a repeat at 1 deg
    alpha_deg = np.array([1.02, 0.0, 3.0, 0.05, 0.98, 1.01])
    cl = np.array([0.10, 0.00, 0.30, 0.02, 0.08, 0.12])
    knots, means, counts = average_by_alpha(np.radians(alpha_deg), {"CL": cl}, math.radians(0.25))
    # by hand: {0.0, 0.05}, {0.98, 1.01, 1.02}, {3.0}
    assert np.degrees(knots) == pytest.approx([0.025, (0.98 + 1.01 + 1.02) / 3, 3.0], abs=1e-12)
    assert means["CL"] == pytest.approx([0.01, 0.10, 0.30], abs=1e-15)
    assert counts.tolist() == [2, 3, 1]
    # a bin is measured from its lowest point: 0, 0.2, 0.4 deg with bins of 0.25 deg are two
    knots, _, counts = average_by_alpha(np.radians([0.0, 0.2, 0.4]), {}, math.radians(0.25))
    assert counts.tolist() == [2, 1] and np.degrees(knots) == pytest.approx([0.1, 0.4])
    with pytest.raises(ValueError, match="above 0"):
        average_by_alpha([0.0, 1.0], {}, 0.0)


def test_the_sample_table_is_the_hand_average_of_the_runs_at_each_setting(sample):
    result, model = sample
    reduced = result.reduced
    # group by the tunnel's alpha setting (the raw file's alpha_deg), not by the bins
    setting = np.round(np.degrees(reduced.uncorrected["alpha_rad"]), 6)
    assert model.alpha_rad.size == np.unique(setting).size == 17  # 0 to 16 deg
    assert np.all(np.diff(model.alpha_rad) > 0.0) and model.points_per_alpha.tolist() == [3] * 17
    for k, alpha_set in enumerate(np.unique(setting)):
        rows = setting == alpha_set
        assert rows.sum() == 3  # runs 1, 2 and 3
        assert model.alpha_rad[k] == pytest.approx(np.mean(reduced.alpha_rad[rows]), abs=1e-15)
        for name, table in (("CL", model.lift), ("CD", model.drag), ("Cm", model.pitching_moment)):
            assert table[k] == pytest.approx(np.mean(reduced.coefficients[name][rows]), abs=1e-15)


def test_the_sample_gives_a_stall_table_with_the_generators_peak(sample):
    _, model = sample
    assert model.stall_reached and model.lift[-1] < model.cl_max  # a post-stall point
    # the generator (scripts/make_tunnel_sample.py): C_L = C_L0 + a alpha - a (alpha -
    # alpha_1)^2 / (2 (alpha_s - alpha_1)), peak at alpha_s = 15 deg; run 3 is +0.02, so the
    # mean of three runs is +0.02/3
    a, alpha_1, alpha_s = 2.8648, math.radians(10.0), math.radians(15.0)
    x = model.alpha_cl_max_rad
    expected = -0.0100 + a * x - a * (x - alpha_1) ** 2 / (2.0 * (alpha_s - alpha_1)) + 0.02 / 3
    assert abs(math.degrees(x) - 15.0) < 0.5  # the knot nearest the generator's peak
    assert model.cl_max == pytest.approx(expected, abs=0.003)  # noise of a mean of 3: 0.0015
    # PCHIP (scipy's) never overshoots a local maximum of the data: C_L,max is the knot's
    fine = np.linspace(model.alpha_rad[0], model.alpha_rad[-1], 20_001)
    curve = PchipInterpolator(model.alpha_rad, model.lift)(np.append(fine, x))
    assert float(np.max(curve)) == pytest.approx(model.cl_max, abs=1e-15)


def test_the_drag_polar_is_a_least_squares_line_in_cl_squared(sample):
    result, model = sample
    reduced, analysis = result.reduced, result.analysis
    # the points of the lift-curve fit, selected here: every run (none is offset), alpha up to
    # the linear range's end
    assert analysis.runs_in_recommended == ("1", "2", "3")
    chosen = reduced.alpha_rad <= analysis.alpha_linear_max_rad + 1e-12
    assert np.array_equal(chosen, linear_range_mask(reduced, analysis)) and chosen.sum() == 34
    cl, cd = reduced.coefficients["CL"][chosen], reduced.coefficients["CD"][chosen]
    k, cd0 = np.polyfit(cl**2, cd, 1)
    assert model.cd0.value == pytest.approx(cd0, rel=1e-10)
    assert model.induced_drag_factor.value == pytest.approx(k, rel=1e-10)
    assert model.oswald_efficiency.value == pytest.approx(1 / (np.pi * ASPECT_RATIO_GFF14 * k))
    # the analysis' own polar (the test model's aspect ratio) has the same k
    assert analysis.polar.k == pytest.approx(k, rel=1e-10)
    # intervals: scipy's standard errors and Student's t on n - 2 degrees of freedom
    fit = stats.linregress(cl**2, cd)
    t = stats.t.ppf(0.975, chosen.sum() - 2)
    assert model.cd0.low == pytest.approx(cd0 - t * fit.intercept_stderr, rel=1e-9)
    assert model.induced_drag_factor.high == pytest.approx(k + t * fit.stderr, rel=1e-9)
    # e falls as k rises: its upper bound is that of the lowest k
    e_high = 1 / (np.pi * ASPECT_RATIO_GFF14 * (k - t * fit.stderr))
    assert model.oswald_efficiency.high == pytest.approx(e_high, rel=1e-9)
    # the generator's polar: C_D0 = 0.025, e = 0.8 on the test model's A (the run-3 offset
    # in C_L and the separated drag from 10 deg bias e by a few per cent)
    assert cd0 == pytest.approx(0.025, abs=0.001)
    assert 1 / (np.pi * result.model.aspect_ratio * k) == pytest.approx(0.8, rel=0.04)


def test_the_moment_line_is_numpy_polyfit_of_the_same_points(sample):
    result, model = sample
    reduced, analysis = result.reduced, result.analysis
    chosen = reduced.alpha_rad <= analysis.alpha_linear_max_rad + 1e-12
    alpha, cm = reduced.alpha_rad[chosen], reduced.coefficients["Cm"][chosen]
    slope, intercept = np.polyfit(alpha, cm, 1)
    assert model.cm_alpha_per_rad.value == pytest.approx(slope, rel=1e-10)
    assert model.cm0.value == pytest.approx(intercept, rel=1e-10)
    fit = stats.linregress(alpha, cm)
    half = stats.t.ppf(0.975, alpha.size - 2) * fit.stderr
    assert model.cm_alpha_per_rad.low == pytest.approx(slope - half, rel=1e-9)
    assert model.cm_alpha_per_rad.high == pytest.approx(slope + half, rel=1e-9)
    # the generator's C_m = 0.0424 - 0.0121 alpha lies inside the intervals
    assert model.cm0.low < 0.0424 < model.cm0.high
    assert model.cm_alpha_per_rad.low < -0.0121 < model.cm_alpha_per_rad.high


def test_offset_runs_stay_out_of_the_tables_and_fits():
    # with the generator's repeatability stated, run 3 (+0.02 in C_L) is left out
    result = reduce_file(run_to_run_std=0.0)
    assert result.analysis.runs_in_recommended == ("1", "2")
    model = tunnel_aero_model(result.reduced, result.analysis, ASPECT_RATIO_GFF14)
    assert model.runs == ("1", "2") and model.points_per_alpha.tolist() == [2] * 17
    reduced = result.reduced
    kept = reduced.run.astype(str) != "3"
    at_16 = kept & np.isclose(reduced.uncorrected["alpha_rad"], math.radians(16.0))
    assert at_16.sum() == 2  # runs 1 and 2
    assert model.lift[-1] == pytest.approx(np.mean(reduced.coefficients["CL"][at_16]), abs=1e-15)
    chosen = kept & (reduced.alpha_rad <= result.analysis.alpha_linear_max_rad + 1e-12)
    k, _ = np.polyfit(
        reduced.coefficients["CL"][chosen] ** 2, reduced.coefficients["CD"][chosen], 1
    )
    assert model.induced_drag_factor.value == pytest.approx(k, rel=1e-10)


def test_without_a_measured_moment_there_is_no_moment_table():
    result = reduce_file()
    reduced = dataclasses.replace(result.reduced, measured=frozenset({"CL", "CD"}))
    model = tunnel_aero_model(reduced, result.analysis, ASPECT_RATIO_GFF14)
    assert model.pitching_moment is None and model.cm0 is None and model.cm_alpha_per_rad is None
    assert model.drag is not None
    with pytest.raises(ValueError, match="aspect ratio"):
        tunnel_aero_model(reduced, result.analysis, 0.0)
    assert DEFAULT_ALPHA_BIN_RAD == pytest.approx(math.radians(0.25))
