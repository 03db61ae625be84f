"""The PX4 ULog reader on the shared real log, against pyulog read directly in the test.

Evidence (issue 10): theta agrees with pyulog's attitude quaternion, converted here by scipy's
rotation code (not gffsim's formula), at the log's own times; the pitch rate is pyulog's
vehicle_angular_velocity; the missing channels are named with the topic that would carry them;
the log's clock (20.3 to 26.8 s, README) is kept.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from gffsim.aircraft import load_aircraft
from gffsim.aircraft.model import ElevatorCalibration
from gffsim.errors import InputError
from gffsim.flightdata.px4 import read_ulog, theta_from_quaternion, ulog_summary

pytest.importorskip("pyulog")
from pyulog import ULog

SHARED_LOG = "px4/sample_log_small.ulg"


@pytest.fixture(scope="module")
def shared_log(validation_file) -> Path:
    return validation_file(SHARED_LOG)


@pytest.fixture(scope="module")
def pyulog_topics(shared_log):
    ulog = ULog(str(shared_log))
    return {(d.name, d.multi_id): d.data for d in ulog.data_list}


@pytest.fixture(scope="module")
def data(shared_log):
    return read_ulog(shared_log)


def scipy_pitch(q_wxyz: np.ndarray) -> np.ndarray:
    """The 3-2-1 Euler pitch of PX4 quaternions (w, x, y, z) by scipy (scalar-last input)."""
    rotation = Rotation.from_quat(q_wxyz[:, [1, 2, 3, 0]])
    return rotation.as_euler("ZYX")[:, 1]


def test_theta_is_pyulogs_quaternion_converted_independently(data, pyulog_topics):
    attitude = pyulog_topics[("vehicle_attitude", 0)]
    t = attitude["timestamp"] * 1e-6
    q = np.column_stack([attitude[f"q[{k}]"] for k in range(4)]).astype(np.float64)
    pitch = scipy_pitch(q)
    assert np.ptp(pitch) > 5e-4  # the hover moves: the comparison is not of constants
    # at the quaternion's own times, gffsim's formula and scipy's rotation agree
    np.testing.assert_allclose(theta_from_quaternion(q), pitch, atol=1e-12)
    # on the time base, the line between those samples (where no gap intervenes)
    theta = data["theta_rad"]
    good = np.isfinite(theta)
    assert good.mean() > 0.9
    np.testing.assert_allclose(theta[good], np.interp(data.time_s[good], t, pitch), atol=1e-9)
    assert data.origins["theta_rad"].startswith("vehicle_attitude.q")


def test_pitch_rate_and_accelerations_are_pyulogs_fields(data, pyulog_topics):
    rates = pyulog_topics[("vehicle_angular_velocity", 0)]
    t = rates["timestamp"] * 1e-6
    q = data["pitch_rate_radps"]
    good = np.isfinite(q)
    np.testing.assert_allclose(
        q[good], np.interp(data.time_s[good], t, rates["xyz[1]"].astype(float)), atol=1e-9
    )
    combined = pyulog_topics[("sensor_combined", 0)]
    t = combined["timestamp"] * 1e-6
    a_z = data["a_z_mps2"]
    good = np.isfinite(a_z)
    expected = np.interp(data.time_s[good], t, combined["accelerometer_m_s2[2]"].astype(float))
    np.testing.assert_allclose(a_z[good], expected, atol=1e-9)
    # hovering: the accelerometer reads about -g along body z (FRD, z down)
    assert np.nanmedian(a_z) == pytest.approx(-9.8, abs=0.5)
    np.testing.assert_allclose(data["nz_g"][good], -a_z[good] / 9.80665, rtol=1e-12)


def test_the_logs_clock_is_kept(data):
    # README: real data about 20.3-26.8 s since boot (the last timestamp is misleading)
    assert 20.3 <= data.time_s[0] < 20.6 and 26.0 < data.time_s[-1] <= 26.9
    assert data.dt_s == pytest.approx(1 / 400, rel=1e-9)  # the angular velocity's median rate


def test_missing_channels_are_named_with_their_topic(shared_log):
    summary = ulog_summary(shared_log)
    assert "airflow_aoa.aoa_rad" in summary.missing["alpha_rad"]
    assert "[calibration.elevator]" in summary.missing["elevator_rad"]
    assert summary.found["airspeed_mps"] == "airspeed_validated.true_airspeed_m_s"
    with pytest.raises(InputError) as caught:
        read_ulog(shared_log, require=["alpha_rad"])
    assert "airflow_aoa.aoa_rad" in str(caught.value) and "\n" not in str(caught.value)
    # README: vehicle_attitude at 200 Hz, actuator_outputs at 10 Hz
    assert summary.message("vehicle_attitude").rate_hz == pytest.approx(200, rel=0.05)
    assert summary.message("actuator_outputs").rate_hz == pytest.approx(10, rel=0.1)
    assert summary.message("actuator_outputs[1]").count == 65
    assert any("dropped" in note for note in summary.notes)


def test_an_elevator_output_named_by_the_calibration_goes_through_its_table(
    shared_log, pyulog_topics
):
    gff14 = load_aircraft("gff14")
    calibration = ElevatorCalibration(
        (1100.0, 1900.0), (math.radians(-20.0), math.radians(20.0)), "actuator_outputs.output[1]"
    )
    data = read_ulog(shared_log, aircraft=gff14.replace(elevator_calibration=calibration))
    outputs = pyulog_topics[("actuator_outputs", 0)]
    t, pwm = outputs["timestamp"] * 1e-6, outputs["output[1]"].astype(float)
    # by hand on a 40 deg / 800 us table: 1491 us (the first sample) is -0.45 deg
    assert pwm[0] == 1491.0 and (pwm[0] - 1500.0) * 40.0 / 800.0 == -0.45
    elevator = data["elevator_rad"]
    good = np.isfinite(elevator)
    expected = np.radians((np.interp(data.time_s[good], t, pwm) - 1500.0) * 40.0 / 800.0)
    np.testing.assert_allclose(elevator[good], expected, atol=1e-12)
    # without the channel, the normalised pitch command is all there is
    plain = read_ulog(shared_log, aircraft=gff14)
    assert "elevator_rad" not in plain and "pitch_command" in plain


def test_a_damaged_or_foreign_file_is_one_line(shared_log, tmp_path):
    raw = bytearray(shared_log.read_bytes())
    raw[400_000:400_100] = b"\xff" * 100
    corrupt = tmp_path / "corrupt.ulg"
    corrupt.write_bytes(bytes(raw))
    foreign = tmp_path / "foreign.ulg"
    foreign.write_text("not a log\n")
    for path, words in [(corrupt, "corrupt"), (foreign, "not a PX4 ULog")]:
        with pytest.raises(InputError) as caught:
            read_ulog(path)
        assert words in str(caught.value) and "\n" not in str(caught.value)


def test_without_pyulog_the_error_names_the_extra(shared_log, monkeypatch):
    monkeypatch.setitem(sys.modules, "pyulog", None)
    with pytest.raises(InputError, match=r'pip install "gffsim\[logs\]"'):
        read_ulog(shared_log)
