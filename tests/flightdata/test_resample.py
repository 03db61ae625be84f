"""resample_series and find_gaps: checked against closed forms and hand-counted gaps.

The evidence asked for: resampling never interpolates across a gap. The log-like series
below have the timing of an ArduPilot ATT message (10 Hz with a few ms of jitter) and a 1.5 s
dropout; every grid time inside the dropout must be NaN, and every grid time outside it must be
the straight line between the two samples around it.
"""

from __future__ import annotations

import numpy as np
import pytest

from gffsim.errors import InputError
from gffsim.flightdata.data import Gap
from gffsim.flightdata.resample import DEFAULT_GAP_FACTOR, find_gaps, nice_rate, resample_series


def att_like_times(rng: np.random.Generator, *, start_s: float, end_s: float, rate_hz: float):
    """Logger times: nominal rate, +-3 ms jitter (uniform), strictly increasing."""
    nominal = np.arange(start_s, end_s, 1.0 / rate_hz)
    return nominal + rng.uniform(-0.003, 0.003, nominal.size)


def test_find_gaps_by_hand() -> None:
    times = [0.0, 0.1, 0.2, 0.9, 1.0, 1.05, 3.0]
    # steps 0.1 0.1 0.7 0.1 0.05 1.95: two exceed 0.5 s
    assert find_gaps(times, 0.5, channel="x") == (Gap("x", 0.2, 0.9), Gap("x", 1.05, 3.0))
    assert find_gaps(times, 2.0) == ()
    # a step equal to the limit is not a gap
    assert find_gaps([0.0, 0.5, 1.0], 0.5) == ()
    assert find_gaps([1.0], 0.5) == ()


@pytest.mark.parametrize(
    ("times", "limit", "message"),
    [
        ([0.0, 0.2, 0.1], 1.0, "time goes backwards at sample 2"),
        ([0.0, np.nan], 1.0, "sample time 1 is not finite"),
        ([[0.0, 1.0]], 1.0, "one-dimensional"),
        ([0.0, 1.0], 0.0, "max_gap_s must be > 0"),
        ([0.0, 1.0], np.inf, "max_gap_s must be finite"),
    ],
)
def test_find_gaps_rejects(times, limit, message) -> None:
    with pytest.raises(InputError, match=message):
        find_gaps(times, limit)


def test_linear_signal_is_reproduced_exactly_on_the_grid() -> None:
    """Linear interpolation of a straight line is the line (closed form), at any jitter."""
    rng = np.random.default_rng(1)
    t_a = att_like_times(rng, start_s=0.0, end_s=20.0, rate_hz=50.0)
    t_b = att_like_times(rng, start_s=0.0, end_s=20.0, rate_hz=10.0)
    data = resample_series(
        {"alpha_rad": (t_a, 0.01 + 0.002 * t_a), "airspeed_mps": (t_b, 30.0 - 0.5 * t_b)},
        {"alpha_rad": "rad", "airspeed_mps": "m/s"},
        source="synthetic",
    )
    # default rate: the fastest channel's median (50 Hz with jitter) rounded
    assert data.dt_s == pytest.approx(0.02, rel=1e-12)
    np.testing.assert_allclose(np.diff(data.time_s), 0.02, atol=1e-9)
    # the common span: the latest first sample to the earliest last sample, on multiples of 0.02
    first = max(t_a[0], t_b[0])
    last = min(t_a[-1], t_b[-1])
    assert data.time_s[0] >= first and data.time_s[0] - first < 0.02 + 1e-9
    assert data.time_s[-1] <= last and last - data.time_s[-1] < 0.02 + 1e-9
    np.testing.assert_allclose(data["alpha_rad"], 0.01 + 0.002 * data.time_s, rtol=0, atol=1e-14)
    np.testing.assert_allclose(data["airspeed_mps"], 30.0 - 0.5 * data.time_s, rtol=0, atol=1e-12)
    assert data.gaps == ()
    assert data.units["airspeed_mps"] == "m/s"
    assert data.source == "synthetic"


@pytest.mark.parametrize(
    ("measured", "nice"),
    [
        (49.8, 50.0),
        (99.0, 100.0),
        (101.0, 100.0),
        (24.6, 25.0),
        (12.4, 12.5),
        (0.98, 1.0),
        (396.0, 400.0),
        (33.3, 33.0),
        (70.0, 70.0),
        (1.0 / 0.02, 50.0),
    ],
)
def test_nice_rate(measured, nice) -> None:
    assert nice_rate(measured) == nice


def test_default_rate_is_the_fastest_median_rounded() -> None:
    t = np.arange(0.0, 10.0, 1.0 / 49.8)  # a message logged at 49.8 Hz
    data = resample_series({"x": (t, np.sin(t))}, {"x": "1"}, source="s")
    assert data.dt_s == pytest.approx(1.0 / 50.0)
    data = resample_series({"x": (t, np.sin(t))}, {"x": "1"}, source="s", rate_hz=7.0)
    assert data.dt_s == pytest.approx(1.0 / 7.0)
    assert data.time_s[0] == 0.0


def test_never_interpolates_across_a_gap() -> None:
    """A 10 Hz ATT-like pitch with a 1.5 s dropout, resampled at 50 Hz."""
    rng = np.random.default_rng(7)
    t = att_like_times(rng, start_s=100.0, end_s=130.0, rate_hz=10.0)
    hole = (t > 112.0) & (t < 113.5)
    t = t[~hole]
    before, after = t[t < 112.0][-1], t[t > 113.5][0]  # the samples around the hole
    pitch = 0.1 * np.sin(0.7 * t)
    # a second channel without a gap shows the grid keeps running through the hole
    t_q = att_like_times(rng, start_s=100.0, end_s=130.0, rate_hz=25.0)
    data = resample_series(
        {"theta_rad": (t, pitch), "pitch_rate_radps": (t_q, 0.07 * np.cos(0.7 * t_q))},
        {"theta_rad": "rad", "pitch_rate_radps": "rad/s"},
        rate_hz=50.0,
        source="ATT-like log",
    )
    assert data.gaps == (Gap("theta_rad", float(before), float(after)),)
    assert data.gaps_of("pitch_rate_radps") == ()
    grid = data.time_s
    theta = data["theta_rad"]
    inside = (grid > before) & (grid < after)
    # the silence (about 1.6 s: the hole plus one sample interval) holds its length x 50 Hz
    # grid times, +-1, and at least the 75 of the 1.5 s removed
    assert abs(np.count_nonzero(inside) - (after - before) * 50.0) <= 1.0
    assert np.count_nonzero(inside) >= 75
    assert np.all(np.isnan(theta[inside]))
    assert np.all(np.isfinite(theta[~inside]))
    assert np.all(np.isfinite(data["pitch_rate_radps"]))
    # outside the hole each value lies on the chord between its two neighbouring samples
    # (computed here by searching the raw samples, not with np.interp)
    for k in np.flatnonzero(~inside):
        j = int(np.searchsorted(t, grid[k], side="right")) - 1
        j = min(j, t.size - 2)
        fraction = (grid[k] - t[j]) / (t[j + 1] - t[j])
        assert 0.0 <= fraction <= 1.0 + 1e-9
        chord = pitch[j] + fraction * (pitch[j + 1] - pitch[j])
        assert theta[k] == pytest.approx(chord, abs=1e-14)
    # FlightData.complete sees the hole
    assert np.array_equal(data.complete(["theta_rad", "pitch_rate_radps"]), ~inside)


def test_default_gap_length_is_a_few_median_intervals() -> None:
    t = np.arange(0.0, 10.0, 0.1)
    short = np.delete(t, [30, 31, 32])  # a 0.4 s step: 4 intervals, not a gap at the default
    long_ = np.delete(t, np.arange(50, 56))  # a 0.7 s step: 7 intervals, a gap
    assert DEFAULT_GAP_FACTOR == 5.0
    data = resample_series(
        {"a": (short, short), "b": (long_, long_)}, {"a": "1", "b": "1"}, source="s", rate_hz=10.0
    )
    assert data.gaps_of("a") == ()
    (gap,) = data.gaps_of("b")
    assert gap.start_s == pytest.approx(4.9) and gap.end_s == pytest.approx(5.6)
    assert np.count_nonzero(np.isnan(data["b"])) == 6  # 5.0 ... 5.5
    # an explicit max_gap_s applies to every channel
    data = resample_series(
        {"a": (short, short), "b": (long_, long_)},
        {"a": "1", "b": "1"},
        source="s",
        rate_hz=10.0,
        max_gap_s=0.3,
    )
    assert len(data.gaps_of("a")) == 1 and len(data.gaps_of("b")) == 1


def test_nan_samples_are_missing_and_repeated_times_keep_the_first() -> None:
    t = np.arange(0.0, 5.0, 0.1)
    values = t.copy()
    values[20:30] = np.nan  # 1 s of NaN: the samples at 1.9 and 3.0 bound a gap
    data = resample_series({"x": (t, values)}, {"x": "1"}, source="s", rate_hz=10.0)
    (gap,) = data.gaps
    assert gap.start_s == pytest.approx(1.9) and gap.end_s == pytest.approx(3.0)
    t2 = np.array([0.0, 1.0, 1.0, 2.0])
    data = resample_series({"x": (t2, [0.0, 1.0, 99.0, 2.0])}, {"x": "1"}, source="s", rate_hz=2.0)
    np.testing.assert_allclose(data["x"], [0.0, 0.5, 1.0, 1.5, 2.0])


def test_window_and_clipping() -> None:
    t = np.arange(0.0, 10.0 + 1e-9, 0.01)
    data = resample_series(
        {"x": (t, 2.0 * t)}, {"x": "1"}, source="s", start_s=2.5, end_s=4.0, rate_hz=10.0
    )
    np.testing.assert_allclose(data.time_s, np.arange(25, 41) / 10.0, atol=1e-12)
    np.testing.assert_allclose(data["x"], 2.0 * data.time_s, atol=1e-12)
    # a window wider than the data is clipped to it, never extrapolated
    data = resample_series({"x": (t, 2.0 * t)}, {"x": "1"}, source="s", start_s=-5.0, end_s=50.0)
    assert data.time_s[0] == 0.0 and data.time_s[-1] == pytest.approx(10.0)


def test_gaps_outside_the_span_are_not_listed() -> None:
    t_gap = np.concatenate([np.arange(0.0, 1.0, 0.1), np.arange(5.0, 10.0, 0.1)])
    t_late = np.arange(6.0, 10.0, 0.1)
    data = resample_series(
        {"x": (t_gap, t_gap), "y": (t_late, t_late)}, {"x": "1", "y": "1"}, source="s"
    )
    assert data.gaps == ()
    assert data.time_s[0] == pytest.approx(6.0)


@pytest.mark.parametrize(
    ("series", "units", "kwargs", "message"),
    [
        ({}, {}, {}, "log.bin: no channels to resample"),
        ({"x": ([0, 1], [0, 1])}, {}, {}, "log.bin: channel 'x' has no unit"),
        ({"x": ([0.0], [1.0])}, {"x": "1"}, {}, r"channel 'x': has 1 usable sample\(s\)"),
        ({"x": ([0, 1, 2], [np.nan, 1, np.nan])}, {"x": "1"}, {}, "has 1 usable"),
        ({"x": ([0, 1, 2], [0, 1])}, {"x": "1"}, {}, "2 values for 3 sample times"),
        ({"x": ([0, 1], [0, np.inf])}, {"x": "1"}, {}, r"value 1 \(at 1 s\) is infinite"),
        ({"x": ([0, 2, 1], [0, 1, 2])}, {"x": "1"}, {}, "time goes backwards at sample 2"),
        ({"x": ([0, 1], ["a", "b"])}, {"x": "1"}, {}, "values must be numbers"),
        (
            {"x": ([0, 1], [0, 1]), "y": ([2, 3], [0, 1])},
            {"x": "1", "y": "1"},
            {},
            "channel 'y' starts at 2 s, after channel 'x' ends at 1 s",
        ),
        ({"x": ([0, 1], [0, 1])}, {"x": "1"}, {"rate_hz": -1.0}, "rate_hz must be > 0"),
        ({"x": ([0, 1], [0, 1])}, {"x": "1"}, {"rate_hz": np.nan}, "rate_hz must be finite"),
        ({"x": ([0, 1], [0, 1])}, {"x": "1"}, {"max_gap_s": 0}, "max_gap_s must be > 0"),
        ({"x": ([0, 1], [0, 1])}, {"x": "1"}, {"rate_hz": 1e9}, "more than 50000000"),
        (
            {"x": ([0, 10], [0, 1])},
            {"x": "1"},
            {"start_s": 20.0},
            "window from 20 s to the end.*fewer than 2 samples",
        ),
    ],
)
def test_bad_input_is_one_line(series, units, kwargs, message) -> None:
    with pytest.raises(InputError, match=message) as caught:
        resample_series(series, units, source="log.bin", **kwargs)
    assert "\n" not in str(caught.value)


def test_metadata_is_passed_through() -> None:
    t = np.arange(0.0, 1.0, 0.1)
    data = resample_series(
        {"alpha_rad": (t, t)},
        {"alpha_rad": "rad"},
        source="f.csv",
        aircraft="gff14",
        notes=["altitude is relative to the ground at boot"],
        origins={"alpha_rad": "AOA"},
    )
    assert data.aircraft == "gff14"
    assert data.notes == ("altitude is relative to the ground at boot",)
    assert data.origins["alpha_rad"] == "AOA"


def test_real_ardupilot_att_timing(validation_file) -> None:
    """ATT of the shared ArduPlane log, read with pymavlink itself: 25 Hz median, dropouts of
    0.48, 0.60 and 1.47 s (and steps up to 0.13 s, within five intervals)."""
    mavutil = pytest.importorskip("pymavlink.mavutil")
    log = mavutil.mavlink_connection(str(validation_file("ardupilot/center_0003.bin")))
    times, pitch = [], []
    while (message := log.recv_match(type="ATT")) is not None:
        times.append(message.TimeUS * 1e-6)
        pitch.append(np.radians(message.Pitch))
    t, theta = np.array(times), np.array(pitch)
    steps = np.diff(t)
    holes = np.flatnonzero(steps > 5 * np.median(steps))
    assert np.sort(steps[holes]).round(2).tolist() == [0.48, 0.6, 1.47]
    data = resample_series({"theta_rad": (t, theta)}, {"theta_rad": "rad"}, source="center_0003")
    assert data.dt_s == pytest.approx(0.04)  # 24.8 Hz median -> 25 Hz
    assert data.gaps == tuple(Gap("theta_rad", float(t[i]), float(t[i + 1])) for i in holes)
    grid, values = data.time_s, data["theta_rad"]
    inside = np.zeros(grid.size, dtype=bool)
    for i in holes:
        inside |= (grid > t[i]) & (grid < t[i + 1])
    assert np.all(np.isnan(values[inside])) and np.all(np.isfinite(values[~inside]))
    j = np.clip(np.searchsorted(t, grid[~inside], side="right") - 1, 0, t.size - 2)
    chord = theta[j] + (grid[~inside] - t[j]) / (t[j + 1] - t[j]) * (theta[j + 1] - theta[j])
    np.testing.assert_allclose(values[~inside], chord, rtol=0, atol=1e-12)
