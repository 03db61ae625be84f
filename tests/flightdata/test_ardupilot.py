"""The ArduPilot DataFlash reader on the shared real log, against pymavlink read directly.

Evidence (issue 10): theta agrees with pymavlink's own ATT.Pitch at the log's own times; the
gaps of the real log (ATT silent for up to 1.5 s) are listed and left NaN, not interpolated;
the channels the log lacks (ARSP, IMU, RCOU, BARO, AOA) are named with the message that would
carry them; a truncated or corrupt log is one error line. The servo mapping is checked by hand
against ArduPilot's SRV_Channel::pwm_from_angle formula.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from gffsim.aircraft import load_aircraft
from gffsim.aircraft.model import ElevatorCalibration
from gffsim.errors import InputError
from gffsim.flightdata.ardupilot import (
    _channels,
    _elevator_servos,
    _Log,
    _scan,
    extract_dataflash,
    log_summary,
    pwm_from_scaled,
    read_dataflash,
    scaled_from_pwm,
)
from gffsim.flightdata.resample import DEFAULT_GAP_FACTOR

pytest.importorskip("pymavlink")
from pymavlink import DFReader

SHARED_LOG = "ardupilot/center_0003.bin"


@pytest.fixture(scope="module")
def shared_log(validation_file) -> Path:
    return validation_file(SHARED_LOG)


@pytest.fixture(scope="module")
def pymavlink_att(shared_log):
    """ATT TimeUS and Pitch [deg], read with pymavlink alone."""
    reader = DFReader.DFReader_binary(str(shared_log), zero_time_base=False)
    rows = []
    while True:
        message = reader.recv_match(type="ATT")
        if message is None:
            break
        rows.append((message.TimeUS, message.Pitch))
    return np.array(rows, dtype=np.float64)


@pytest.fixture(scope="module")
def data(shared_log):
    return read_dataflash(shared_log)


@pytest.fixture(scope="module")
def summary(shared_log):
    return log_summary(shared_log)


def test_theta_is_pymavlinks_att_pitch_at_the_logs_own_times(shared_log, pymavlink_att):
    series, units, origins = extract_dataflash(shared_log)
    t, theta = series["theta_rad"]
    assert origins["theta_rad"] == "ATT.Pitch" and units["theta_rad"] == "rad"
    assert t.size == pymavlink_att.shape[0] == 1037  # every ATT message, none lost
    np.testing.assert_array_equal(t, pymavlink_att[:, 0] * 1e-6)  # TimeUS, seconds since boot
    np.testing.assert_allclose(theta, np.radians(pymavlink_att[:, 1]), rtol=0, atol=1e-15)


def test_on_the_time_base_theta_is_the_line_between_the_att_samples(data, pymavlink_att):
    t_att, pitch = pymavlink_att[:, 0] * 1e-6, np.radians(pymavlink_att[:, 1])
    theta = data["theta_rad"]
    good = np.isfinite(theta)
    assert good.sum() > 0.9 * data.n_samples
    # numpy's interpolation of pymavlink's samples, a second way to the same numbers
    np.testing.assert_allclose(theta[good], np.interp(data.time_s[good], t_att, pitch), atol=1e-12)
    # the log's clock, not a clock from zero: the common span starts with POS (10.02 s)
    assert 10.0 < data.time_s[0] < 10.1 and 52.5 < data.time_s[-1] <= 52.65
    assert data.aircraft is None and data.source.endswith("center_0003.bin")


def test_the_att_gaps_are_listed_and_left_empty_not_interpolated(data, summary, pymavlink_att):
    t_att = pymavlink_att[:, 0] * 1e-6
    steps = np.diff(t_att)
    # README: gaps up to 1.5 s; the longest step between two ATT messages
    assert 1.4 < steps.max() < 1.5
    assert summary.message("ATT").largest_gap_s == pytest.approx(steps.max(), abs=1e-9)
    assert summary.message("ATT").rate_hz == pytest.approx(25.0, rel=0.02)  # README: 25 Hz median
    assert summary.message("ATT").count == 1037

    limit = DEFAULT_GAP_FACTOR * np.median(steps)
    span = (t_att >= data.time_s[0] - 2) & (t_att <= data.time_s[-1])
    expected = [
        (t_att[i], t_att[i + 1])
        for i in np.flatnonzero(steps > limit)
        if span[i] and t_att[i + 1] > data.time_s[0]
    ]
    gaps = data.gaps_of("theta_rad")
    assert len(expected) >= 2
    assert len(gaps) == len(expected)
    np.testing.assert_allclose([(g.start_s, g.end_s) for g in gaps], expected, rtol=0, atol=1e-12)
    theta = data["theta_rad"]
    for gap in gaps:
        inside = (data.time_s > gap.start_s) & (data.time_s < gap.end_s)
        assert inside.any() and np.all(np.isnan(theta[inside]))
        outside = (data.time_s < gap.start_s) | (data.time_s > gap.end_s)
        near = outside & (np.abs(data.time_s - gap.start_s) < 0.2)
        assert np.all(np.isfinite(theta[near]))


def test_the_missing_channels_are_named_with_the_message_that_would_carry_them(shared_log, summary):
    assert summary.found == {"theta_rad": "ATT.Pitch", "altitude_m": "POS.Alt (above sea level)"}
    carriers = {
        "airspeed_mps": "ARSP.Airspeed",
        "pitch_rate_radps": "IMU.GyrY",
        "elevator_rad": "RCOU.Cn",
        "pressure_Pa": "BARO.Press",
        "alpha_rad": "AOA.AOA",
    }
    for channel, carrier in carriers.items():
        assert carrier in summary.missing[channel]
    with pytest.raises(InputError) as caught:
        read_dataflash(shared_log, require=["theta_rad", "airspeed_mps"])
    message = str(caught.value)
    assert message == (
        f"{shared_log}: no airspeed_mps in the log (it would come from ARSP.Airspeed)"
    )
    # README: 1,081 PARM values; SERVO1-4_FUNCTION = 4/19/70/21, so servo 2 is the elevator
    assert summary.parameters == 1081
    assert _elevator_servos(_scan(shared_log).params, None) == (2,)


def test_thrust_is_held_at_the_given_value_or_named_as_missing(shared_log):
    data = read_dataflash(shared_log, thrust_N=55.0, start_s=20.0, end_s=30.0)
    assert np.all(data["thrust_N"] == 55.0) and "55 N" in data.origins["thrust_N"]
    assert data.time_s[0] >= 20.0 and data.time_s[-1] <= 30.0
    with pytest.raises(InputError, match=r"thrust_N .*--thrust-N"):
        read_dataflash(shared_log, require=["thrust_N"])


def test_a_truncated_corrupt_or_foreign_file_is_one_line(shared_log, tmp_path):
    raw = shared_log.read_bytes()
    truncated = tmp_path / "cut.bin"
    truncated.write_bytes(raw[:400_001])  # ends inside a message
    corrupt = tmp_path / "corrupt.bin"
    corrupt.write_bytes(raw[:300_000] + bytes(50) + raw[300_050:])
    text = tmp_path / "notes.bin"
    text.write_text("not a log\n" * 100)
    empty = tmp_path / "empty.bin"
    empty.write_bytes(b"")
    for path, words in [
        (truncated, "truncated"),
        (corrupt, "corrupt"),
        (text, "not an ArduPilot DataFlash log"),
        (empty, "not an ArduPilot DataFlash log"),
        (tmp_path / "absent.bin", "no such file"),
    ]:
        with pytest.raises(InputError) as caught:
            read_dataflash(path)
        assert words in str(caught.value) and "\n" not in str(caught.value)


def test_without_pymavlink_the_error_names_the_extra(shared_log, monkeypatch):
    monkeypatch.setitem(sys.modules, "pymavlink", None)
    with pytest.raises(InputError, match=r'pip install "gffsim\[logs\]"'):
        read_dataflash(shared_log)


@pytest.mark.parametrize(
    ("scaled", "servo", "expected_us"),
    [
        # by hand: trim + s (max - trim) / 4500 above, trim + s (trim - min) / 4500 below
        (2250.0, (1100, 1500, 1900, False), 1700.0),
        (-4500.0, (1100, 1500, 1900, False), 1100.0),
        (2250.0, (1100, 1500, 1900, True), 1300.0),
        (2250.0, (1000, 1450, 2000, False), 1725.0),
        (-1500.0, (1000, 1450, 2000, False), 1300.0),
        (9000.0, (1100, 1500, 1900, False), 1900.0),  # held at the range
    ],
)
def test_pwm_from_scaled_is_ardupilots_angle_output_mapping(scaled, servo, expected_us):
    low, trim, high, reverse = servo
    pwm = pwm_from_scaled(scaled, min_us=low, trim_us=trim, max_us=high, reversed_=reverse)
    assert float(pwm) == pytest.approx(expected_us, abs=1e-9)
    back = scaled_from_pwm(pwm, min_us=low, trim_us=trim, max_us=high, reversed_=reverse)
    assert float(back) == pytest.approx(float(np.clip(scaled, -4500, 4500)), abs=1e-9)


def _log_with_servos(params, rcou):
    log = _Log(source="test.bin", params=params)
    t = [1.0, 1.1, 1.2]
    log.stamps_s["RCOU"] = t
    log.times_s["RCOU"] = t
    log.fields["RCOU"] = {name: list(values) for name, values in rcou.items()}
    return log


def test_elevons_are_unreversed_about_their_trims_and_averaged():
    params = {
        "SERVO1_FUNCTION": 77.0,
        "SERVO4_FUNCTION": 78.0,
        "SERVO4_REVERSED": 1.0,  # the right elevon's servo is mounted the other way
    }
    # both elevons 100 us "up" in the pitch sense: C1 at 1600, C4 reversed at 1400
    log = _log_with_servos(params, {"C1": [1600, 1600, 1500], "C4": [1400, 1500, 1500]})
    calibration = ElevatorCalibration((1100.0, 1900.0), (math.radians(-20), math.radians(20)))
    plane = load_aircraft("gff14").replace(elevator_calibration=calibration)
    found = _channels(log, aircraft=plane, thrust_N=None, strict=True)
    _, elevator = found.series["elevator_rad"]
    # pitch pulse widths 1600, 1550, 1500 us -> 5, 2.5, 0 deg on a 40 deg / 800 us table
    np.testing.assert_allclose(np.degrees(elevator), [5.0, 2.5, 0.0], atol=1e-12)
    assert "elevons" in found.origins["elevator_rad"]


def test_the_calibration_channel_overrides_servo_function_and_a_missing_table_is_named():
    params = {"SERVO2_FUNCTION": 19.0}
    log = _log_with_servos(params, {"C2": [1500, 1700, 1900], "C5": [1100, 1300, 1500]})
    gff14 = load_aircraft("gff14")  # 1100/1500/1900 us -> -25/0/25 deg
    found = _channels(log, aircraft=gff14, thrust_N=None, strict=True)
    np.testing.assert_allclose(np.degrees(found.series["elevator_rad"][1]), [0, 12.5, 25])
    assert found.origins["elevator_rad"].startswith("RCOU.C2")
    named = gff14.replace(
        elevator_calibration=ElevatorCalibration(
            gff14.elevator_calibration.pwm_us,
            gff14.elevator_calibration.deflection_rad,
            channel="RCOU.C5",
        )
    )
    found = _channels(log, aircraft=named, thrust_N=None, strict=True)
    np.testing.assert_allclose(np.degrees(found.series["elevator_rad"][1]), [-25, -12.5, 0])
    # no aircraft: the pulse width is kept and the deflection reported missing
    found = _channels(log, aircraft=None, thrust_N=None, strict=True)
    assert "elevator_rad" not in found.series and "elevator_pwm_us" in found.series
    assert "[calibration.elevator]" in found.missing["elevator_rad"]
    # an aircraft without the table: an error naming it
    bare = gff14.replace(elevator_calibration=None)
    with pytest.raises(InputError, match=r"no \[calibration.elevator\] table"):
        _channels(log, aircraft=bare, thrust_N=None, strict=True)


def test_a_servo_output_without_pulses_is_left_out_not_read_as_full_throw():
    # ArduPilot logs 0 us while the output is off (before arming): not -25 deg
    log = _log_with_servos({"SERVO2_FUNCTION": 19.0}, {"C2": [0, 1500, 1700]})
    found = _channels(log, aircraft=load_aircraft("gff14"), thrust_N=None, strict=True)
    t, elevator = found.series["elevator_rad"]
    np.testing.assert_array_equal(t, [1.1, 1.2])
    np.testing.assert_allclose(np.degrees(elevator), [0.0, 12.5])
    assert any("no servo pulse" in note for note in found.notes)


def test_without_att_the_pitch_comes_from_the_ekf(tmp_path, trim_40mps):
    # a log whose attitude message is named NKF1 (EKF2, older ArduPilot) or XKF1 (EKF3): the
    # same field Pitch, so theta must be the ATT log's to the last bit
    from gffsim.flightdata.dataflash import write_dataflash
    from gffsim.inputs import doublet
    from gffsim.simulate import simulate

    run = simulate(trim_40mps.aircraft, trim_40mps, 2.0, elevator=doublet(0.02, 0.5, 0.3))
    original = write_dataflash(run, tmp_path / "att.bin")
    with_att = read_dataflash(original)
    data = original.read_bytes()
    for name in (b"NKF1", b"XKF1"):
        renamed = tmp_path / f"{name.decode()}.bin"
        renamed.write_bytes(data.replace(b"ATT\x00", name, 1))  # in the FMT record only
        found = read_dataflash(renamed)
        assert found.origins["theta_rad"] == f"{name.decode()}.Pitch"
        np.testing.assert_array_equal(found["theta_rad"], with_att["theta_rad"])
