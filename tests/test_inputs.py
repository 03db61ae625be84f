"""Input signals: shapes, half-open intervals, breakpoints and sums, by hand."""

from __future__ import annotations

import numpy as np
import pytest

from gffsim.errors import InputError
from gffsim.inputs import PiecewiseConstant, doublet, pulse, step, three_two_one_one, zero


def test_doublet_is_plus_then_minus_on_half_open_intervals():
    d = doublet(2.0, start_s=1.0, width_s=0.5)
    t = np.array([0.0, 0.999, 1.0, 1.499, 1.5, 1.999, 2.0, 10.0])
    np.testing.assert_array_equal(d(t), [0, 0, 2, 2, -2, -2, 0, 0])
    assert d.breakpoints_s == (1.0, 1.5, 2.0)


def test_3211_has_widths_3_2_1_1():
    s = three_two_one_one(1.0, start_s=2.0, width_s=0.5)
    assert s.breakpoints_s == (2.0, 3.5, 4.5, 5.0, 5.5)
    np.testing.assert_array_equal(s([2.0, 3.4, 3.5, 4.4, 4.5, 5.0, 5.5]), [1, 1, -1, -1, 1, -1, 0])
    # a 3-2-1-1 has zero mean: 3 - 2 + 1 - 1 = 1 unit, so its integral is A * w
    t = np.linspace(0, 10, 100001)
    assert np.trapezoid(s(t), t) == pytest.approx(0.5, abs=1e-3)


def test_step_and_pulse():
    assert step(3.0, 1.0)([0.5, 1.0, 100.0]).tolist() == [0.0, 3.0, 3.0]
    assert pulse(3.0, 1.0, 2.0)([0.5, 1.0, 2.9, 3.0]).tolist() == [0.0, 3.0, 3.0, 0.0]
    assert zero()(5.0) == 0.0


def test_signals_add_pointwise_with_merged_breakpoints():
    a, b = doublet(1.0, 1.0, 0.5), step(0.25, 1.25)
    total = a + b
    assert total.breakpoints_s == (1.0, 1.25, 1.5, 2.0)
    t = np.linspace(0, 3, 301)
    np.testing.assert_allclose(total(t), a(t) + b(t), atol=0)
    np.testing.assert_array_equal((2 * a)(t), 2 * a(t))
    assert total.value_range == (-0.75, 1.25)


@pytest.mark.parametrize(
    "make",
    [
        lambda: doublet(1.0, -1.0, 0.5),
        lambda: doublet(1.0, 1.0, 0.0),
        lambda: pulse(float("nan"), 1.0, 1.0),
        lambda: step(1.0, float("inf")),
        lambda: PiecewiseConstant((2.0, 1.0), (1.0, 0.0)),
        lambda: PiecewiseConstant((1.0,), ()),
    ],
)
def test_bad_signals_are_rejected(make):
    with pytest.raises(InputError):
        make()


def test_switch_times_that_collapse_are_refused():
    with pytest.raises(InputError, match="distinct finite switch times"):
        doublet(1.0, start_s=1e300, width_s=0.5)


def test_signals_describe_themselves_in_the_unit_asked_for():
    deg = 180 / np.pi
    d = doublet(np.radians(1.0), start_s=1.0, width_s=0.5)
    assert d.describe("deg", deg) == "doublet +1 deg, start 1 s, half-period 0.5 s"
    assert three_two_one_one(-2.0, 0.2, 0.1).describe("N") == (
        "3-2-1-1 -2 N, start 0.2 s, unit pulse 0.1 s"
    )
    assert pulse(0.5, 3.0, 2.0).describe() == "pulse +0.5, start 3 s, width 2 s"
    assert step(0.2, 30.0).describe() == "step +0.2 at 30 s"
    assert zero().describe() == "none" and (0.0 * step(1.0, 1.0)).describe() == "none"
    # sums and scalings keep the description; the values stay the same as before
    total = 2 * d + step(np.radians(0.5), 3.0)
    assert total.describe("deg", deg) == (
        "doublet +2 deg, start 1 s, half-period 0.5 s + step +0.5 deg at 3 s"
    )
    # a signal given by its breakpoints has no name: its switches and range describe it
    raw = PiecewiseConstant((1.0, 2.0), (3.0, -1.0))
    assert raw.describe("N") == "2 switches between -1 and +3 N"
    assert (raw + d).describe() == "3 switches between -1 and +3.02"  # 3 + 0.01745 at 1 s
    # the description is not part of equality: the same signal compares equal
    assert d == PiecewiseConstant(d.breakpoints_s, d.levels)


# --- sampled inputs (T, U): zero-order hold and linear interpolation, by hand ---------------


def test_zero_order_hold_holds_each_sample_until_the_next():
    from gffsim.inputs import Sampled

    s = Sampled([0.5, 1.0, 2.0], [1.0, -2.0, 3.0])
    t = [0.0, 0.499, 0.5, 0.99, 1.0, 1.999, 2.0, 50.0]
    # zero (the trim) before the first sample, half-open intervals, the last value held
    np.testing.assert_array_equal(s(t), [0, 0, 1, 1, -2, -2, 3, 3])
    assert s.breakpoints_s.tolist() == [0.5, 1.0, 2.0]
    assert s.value_range == (-2.0, 3.0)
    np.testing.assert_array_equal((2 * s)(t), [0, 0, 2, 2, -4, -4, 6, 6])


def test_linear_interpolation_between_samples_by_hand():
    from gffsim.inputs import Sampled

    s = Sampled([0.5, 1.0, 2.0], [1.0, -2.0, 3.0], interpolation="linear")
    # 1 + (-2 - 1) * 0.5 = -0.5 at 0.75 s; -2 + 5 * 0.25 = -0.75 at 1.25 s
    np.testing.assert_allclose(
        s([0.25, 0.5, 0.75, 1.0, 1.25, 2.0, 9.0]), [0, 1, -0.5, -2, -0.75, 3, 3]
    )
    assert s.value_range == (-2.0, 3.0)  # linear never leaves the samples' range
    assert Sampled([0.0], [0.0]).is_zero and Sampled([0.0], [0.0]).describe() == "none"
    words = s.describe("deg", 10.0)
    assert "3 samples (linear interpolation)" in words and "-20 and +30 deg" in words


@pytest.mark.parametrize(
    ("times", "values", "interpolation", "fragment"),
    [
        ([0.0, 1.0, 1.0], [0, 0, 0], "zoh", "strictly increasing"),
        ([0.0, 2.0, 1.0], [0, 0, 0], "zoh", "strictly increasing"),
        ([0.0, 1.0], [0.0, np.nan], "zoh", "finite"),
        ([-1.0, 1.0], [0.0, 0.0], "zoh", "0 or more"),
        ([0.0, 1.0], [0.0], "zoh", "as many values as times"),
        ([], [], "zoh", "at least one"),
        ([0.0], [0.0], "cubic", "not one of zoh, linear"),
    ],
)
def test_bad_samples_are_refused(times, values, interpolation, fragment):
    from gffsim.inputs import Sampled

    with pytest.raises(InputError, match=fragment):
        Sampled(times, values, interpolation)


def test_a_held_sampled_input_is_the_piecewise_constant_of_its_samples():
    from gffsim.inputs import Sampled

    # two searches for the same hold: Sampled's (np.interp of the sample ranks, corrected by
    # one comparison) and PiecewiseConstant's (np.searchsorted), at every sample, a float
    # either side of it (where interpolated ranks round up) and at random times, sorted as a
    # simulation asks and not, over sample spacings from 1 us to 1000 s
    rng = np.random.default_rng(3)
    for _ in range(60):
        n = int(rng.integers(1, 400))
        t = np.cumsum(rng.uniform(1e-3, 1.0, n)) * 10.0 ** rng.uniform(-3, 3)
        u = rng.standard_normal(n)
        held, same = Sampled(t, u), PiecewiseConstant(tuple(t), tuple(u))
        probe = np.concatenate(
            (
                t,
                np.nextafter(t, -np.inf),
                np.nextafter(t, np.inf),
                rng.uniform(-1.0, 1.1 * t[-1], 300),
                [0.0, np.inf],
            )
        )
        # and runs of consecutive samples after one time (a grid's step starts when its steps
        # are the sample intervals), which are found without a search
        start = int(rng.integers(0, n))
        run = np.concatenate(([rng.uniform(0.0, t[start])], t[start:]))
        for times in (probe, np.sort(probe), run, run[: max(3, run.size // 2)], t):
            np.testing.assert_array_equal(held(times), same(times))
    assert held(float(t[0])) == u[0] and held(np.nextafter(t[0], 0.0)) == 0.0
