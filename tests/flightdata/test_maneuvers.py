"""find_maneuvers on records whose manoeuvre times are known by construction.

The inputs are gffsim.inputs' doublet, 3-2-1-1 and pulse (switch times exact) and a multisine
summed here (Schroeder phases, harmonics of 1/T, shifted to start on a zero crossing as SIDPAC
mkmsswp does), on a trim with sensor-like noise. Found start and end times must be within two
samples of the construction; a record of noise alone has none.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gffsim.errors import InputError
from gffsim.flightdata.data import FlightData
from gffsim.flightdata.maneuvers import Maneuver, find_maneuvers
from gffsim.inputs import doublet, pulse, three_two_one_one

DT = 0.02  # 50 Hz
TRIM = -0.05  # rad
NOISE = math.radians(0.02)


def multisine(t: np.ndarray, start_s: float, period_s: float, amplitude: float) -> np.ndarray:
    """Sum of cosines at harmonics 2..20 of 1/T (0.2-2 Hz for T = 10 s), Schroeder phases
    phi_k = -pi k^2 / M, time-shifted to begin on an upward zero crossing; zero outside."""
    k = np.arange(2, 21)
    phases = -np.pi * k**2 / k.size
    fine = np.linspace(0.0, period_s, 200_001)
    u_fine = np.cos(2 * np.pi * np.outer(fine, k) / period_s + phases).sum(axis=1)
    crossing = fine[np.flatnonzero((u_fine[:-1] < 0) & (u_fine[1:] >= 0))[0]]
    tau = t - start_s
    inside = (tau >= 0) & (tau < period_s)
    u = np.cos(2 * np.pi * np.outer(tau[inside] + crossing, k) / period_s + phases).sum(axis=1)
    out = np.zeros_like(t)
    out[inside] = amplitude * u / np.sqrt(k.size)
    return out


def record(elevator: np.ndarray, t: np.ndarray) -> FlightData:
    return FlightData(t, {"elevator_rad": elevator}, {"elevator_rad": "rad"}, source="test")


@pytest.fixture(scope="module")
def flight():
    t = np.arange(0.0, 70.0, DT)
    rng = np.random.default_rng(11)
    inputs = (
        doublet(math.radians(2.0), 5.0, 0.5)
        + three_two_one_one(math.radians(1.5), 12.0, 0.4)
        + pulse(math.radians(-1.0), 40.0, 0.6)
    )
    elevator = TRIM + inputs(t) + multisine(t, 22.0, 10.0, math.radians(1.0))
    elevator = elevator + rng.normal(0.0, NOISE, t.size)
    truth = [
        (5.0, 6.0, "doublet"),
        (12.0, 12.0 + 7 * 0.4, "3211"),
        (22.0, 32.0, "multisine"),
        (40.0, 40.6, "pulse"),
    ]
    return record(elevator, t), truth


def test_finds_each_manoeuvre_within_two_samples(flight) -> None:
    data, truth = flight
    found = find_maneuvers(data)
    assert [m.kind for m in found] == [kind for _, _, kind in truth]
    for m, (start, end, _) in zip(found, truth, strict=True):
        assert abs(m.start_s - start) <= 2 * DT + 1e-9, (m, start)
        assert abs(m.end_s - end) <= 2 * DT + 1e-9, (m, end)
        assert m.channel == "elevator_rad"
    assert found[0].peak == pytest.approx(math.radians(2.0), abs=5 * NOISE)
    assert found[3].peak == pytest.approx(math.radians(1.0), abs=5 * NOISE)


def test_a_quiet_record_has_none(flight) -> None:
    data, _ = flight
    rng = np.random.default_rng(5)
    t = data.time_s
    quiet = TRIM + rng.normal(0.0, NOISE, t.size)
    assert find_maneuvers(record(quiet, t)) == []
    # a retrim (a held step of the trim) is not a manoeuvre either
    retrimmed = quiet + np.where(t > 35.0, math.radians(1.0), 0.0)
    assert find_maneuvers(record(retrimmed, t)) == []


def test_noise_free_record(flight) -> None:
    t = flight[0].time_s
    exact = TRIM + doublet(math.radians(1.0), 3.0, 1.0)(t)
    (m,) = find_maneuvers(record(exact, t))
    assert m == Maneuver(3.0, 5.0, "doublet", "elevator_rad", pytest.approx(math.radians(1.0)))


def test_a_gap_is_never_joined(flight) -> None:
    data, _ = flight
    values = data["elevator_rad"].copy()
    t = data.time_s
    values[(t > 5.4) & (t < 5.7)] = np.nan  # inside the doublet
    found = find_maneuvers(record(values, t))
    for m in found:
        assert not (m.start_s < 5.5 < m.end_s), m
    assert found[0].start_s == pytest.approx(5.0, abs=2 * DT)


def test_threshold_and_other_channels(flight) -> None:
    data, _ = flight
    # a threshold above the 3-2-1-1 and the pulse leaves the doublet and the multisine peaks
    big = find_maneuvers(data, threshold=math.radians(1.7))
    assert big[0].kind == "doublet"
    assert all(m.peak > math.radians(1.7) for m in big)
    with pytest.raises(InputError, match="no channel 'throttle'"):
        find_maneuvers(data, channel="throttle")
    no_elevator = FlightData(data.time_s, {"theta_rad": data["elevator_rad"]}, {"theta_rad": "rad"})
    with pytest.raises(InputError, match="no channel 'elevator_rad' \\(it comes from AETR"):
        find_maneuvers(no_elevator)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"threshold": 0.0}, "threshold must be a positive number"),
        ({"min_duration_s": -1.0}, "min_duration_s must be a finite number >= 0"),
        ({"merge_s": math.nan}, "merge_s must be a finite number"),
        ({"trim_window_s": 0.0}, "trim_window_s must be a positive time"),
    ],
)
def test_bad_arguments(flight, kwargs, message) -> None:
    with pytest.raises(InputError, match=message):
        find_maneuvers(flight[0], **kwargs)


def test_quantised_servo_output(flight) -> None:
    """An elevator read from servo pulse widths: 1 us steps of 0.0625 deg, flickering by one
    step around trim in 10 % of the samples, no other noise."""
    t = flight[0].time_s
    rng = np.random.default_rng(8)
    lsb = math.radians(0.0625)
    flicker = lsb * (rng.random(t.size) < 0.1)
    exact = TRIM + doublet(math.radians(2.0), 20.0, 0.5)(t) + flicker
    values = np.round(exact / lsb) * lsb
    (m,) = find_maneuvers(record(values, t))
    assert m.kind == "doublet"
    assert abs(m.start_s - 20.0) <= 2 * DT + 1e-9 and abs(m.end_s - 21.0) <= 2 * DT + 1e-9
