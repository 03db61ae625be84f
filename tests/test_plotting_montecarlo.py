"""The Monte Carlo figures show the data given: counts, probabilities, percentiles.

Sources: the Wilson score intervals of Newcombe (1998, Statistics in Medicine 17, 857, Table I:
81/263 gives 0.2553 to 0.3662, 0/20 gives 0 to 0.1611); counts, medians and percentiles of
small hand-made data sets, read back from the drawn artists.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gffsim.dynamics.kernel import STOP_REASONS
from gffsim.plotting_montecarlo import (
    plot_exceedance,
    plot_fan,
    plot_histograms,
    wilson_interval,
)


def test_wilson_intervals_match_newcombes_table():
    assert wilson_interval(81, 263) == pytest.approx((0.2553, 0.3662), abs=5e-5)
    assert wilson_interval(0, 20) == pytest.approx((0.0, 0.1611), abs=5e-5)
    assert wilson_interval(20, 20)[1] == 1.0


def columns(n_flown=30, n_no_trim=5):
    rng = np.random.default_rng(1)
    n = n_flown + n_no_trim
    alpha = np.concatenate([rng.normal(0.1, 0.01, n_flown), np.full(n_no_trim, np.nan)])
    reasons = ["completed"] * (n_flown - 3) + ["ground contact"] * 2
    reasons += ["alpha above the model's validity range"]
    reasons += ["no trim: thrust_above_max"] * n_no_trim
    data = {name: alpha.copy() for name in ("alpha_min_rad", "theta_max_rad")}
    data.update(
        alpha_max_rad=alpha,
        nz_max_g=np.linspace(1.0, 2.0, n),
        nz_min_g=np.linspace(0.0, 1.0, n),
        airspeed_min_mps=np.linspace(30, 40, n),
        altitude_min_m=np.linspace(-5.0, 95.0, n),
        pitch_rate_max_radps=alpha.copy(),
        status=np.array(["flown"] * n_flown + ["no trim"] * n_no_trim, dtype=object),
        stop_reason=np.array(reasons, dtype=object),
    )
    return data


def test_the_histograms_count_every_run_flown_and_mark_the_median():
    data = columns()
    figure = plot_histograms(data, title="t")
    ax = figure.axes[0]  # peak alpha, in degrees
    heights = [patch.get_height() for patch in ax.patches]
    assert sum(heights) == 30  # the 5 runs without a trim are not drawn
    median_line = ax.lines[0].get_xdata()[0]
    assert median_line == pytest.approx(math.degrees(np.nanmedian(data["alpha_max_rad"])))
    assert figure.get_suptitle() == "t: 30 runs flown"


def test_the_exceedance_bars_are_the_fractions_of_all_runs():
    data = columns()
    figure = plot_exceedance(data, alpha_limits_rad=(-0.1, 0.28), title="t")
    bars = figure.axes[0]
    heights = [patch.get_height() for patch in bars.patches]
    # in the engine's order of its limits (STOP_REASONS), then no trim: ground contact 2 and
    # alpha above the range 1 of 35 runs, the other limits 0, no trim 5
    expected = {"ground contact": 2, "alpha above the model's validity range": 1}
    assert heights == pytest.approx([expected.get(r, 0) / 35 for r in STOP_REASONS[1:]] + [5 / 35])
    labels = [label.get_text() for label in bars.get_xticklabels()]
    assert labels[:4] == ["ground contact", "alpha above range", "alpha below range",
                          "airspeed collapsed"]  # fmt: skip
    assert labels[-1] == "no trim" and len(labels) == len(STOP_REASONS)
    nz = figure.axes[2].lines[0]
    # P(peak n_z > x) at the sorted values: 1 - k/n
    x, p = nz.get_xdata(), nz.get_ydata()
    assert x[0] == 1.0 and p[0] == pytest.approx(1 - 1 / 35)
    height = figure.axes[3]
    assert height.lines[0].get_ydata()[0] == pytest.approx(1 / 35)  # P(lower than -5 m)
    limit = next(line for line in height.lines if line.get_linestyle() == "--")
    assert limit.get_xdata()[0] == 0.0  # the ground


def test_the_fan_chart_draws_the_percentiles_of_the_runs_still_flying():
    times = np.array([0.0, 0.5, 1.0])
    # run 0: 0, 1, 2 deg; run 1: 0, 2, 4; run 2 stopped after 0.5 s: 0, 3
    rows = [(0, t, v) for t, v in zip(times, (0, 1, 2), strict=True)]
    rows += [(1, t, v) for t, v in zip(times, (0, 2, 4), strict=True)]
    rows += [(2, 0.0, 0), (2, 0.5, 3)]
    run, time_s, alpha_deg = (np.array(c, dtype=float) for c in zip(*rows, strict=True))
    histories = {"run": run.astype(int), "time_s": time_s, "alpha_rad": np.radians(alpha_deg)}
    for name in ("airspeed_mps", "pitch_rate_radps", "nz_g", "theta_rad", "altitude_m"):
        histories[name] = np.ones(run.size)
    figure = plot_fan(histories)
    median = figure.axes[1].lines[0]  # alpha [deg]
    # drawn while all three fly (fewer than 5 saved): at 0 and 0.5 s, not at 1 s
    assert median.get_xdata().tolist() == [0.0, 0.5]
    assert median.get_ydata() == pytest.approx([0.0, 2.0])
    # the three four times over: at 1 s eight of twelve fly, so the median there is drawn,
    # over the survivors (2 and 4 deg, four each)
    twelve = {
        k: np.concatenate([v + 3 * copy if k == "run" else v for copy in range(4)])
        for k, v in histories.items()
    }
    median = plot_fan(twelve).axes[1].lines[0]
    assert median.get_xdata().tolist() == times.tolist()
    assert median.get_ydata() == pytest.approx([0.0, 2.0, 3.0])


def test_the_wilson_interval_is_exact_at_its_ends_for_every_count():
    # 0 of n and n of n: the bounds are exactly 0 and 1, so no error bar is ever negative
    # (rounding gave a lower bound of +2e-19 at 0 of 11, and matplotlib refused the plot)
    from gffsim.plotting_montecarlo import wilson_interval

    for n in range(1, 3001):
        low, high = wilson_interval(0, n)
        assert low == 0.0 and 0.0 < high < 1.0
        low, high = wilson_interval(n, n)
        assert high == 1.0 and 0.0 < low < 1.0
