"""The DataFlash writer: pymavlink reads what it writes, and the log reads back as the CSV does.

Evidence (issue 10): a simulate run (with sensors, so the measured signals are the ones logged)
written as CSV and read by read_csv, and written as .bin and read by read_dataflash, gives the
same channels to 1e-9. pymavlink, read directly, finds every message, the units and the PARM
values; the fields written as float64 are exact, RCOU is whole microseconds as ArduPilot logs it
(checked by hand on gff14's table).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from gffsim.aircraft import load_aircraft
from gffsim.errors import InputError
from gffsim.flightdata.ardupilot import read_dataflash
from gffsim.flightdata.csvfile import read_csv
from gffsim.flightdata.dataflash import PARAMETER_NAMES, write_dataflash
from gffsim.inputs import three_two_one_one
from gffsim.simulate import simulate
from gffsim.vehicle import FlightTestSetup

pytest.importorskip("pymavlink")
from pymavlink import DFReader

MESSAGES = ("ATT", "IMU", "ARSP", "BARO", "POS", "AOA", "RCOU", "AETR", "GFFS")


@pytest.fixture(scope="module")
def run(trim_40mps):
    """8 s at 100 Hz: a 3-2-1-1 of 2 deg with the default sensors (noise, bias, quantisation)."""
    setup = FlightTestSetup(sensors=True, seed=7)
    elevator = three_two_one_one(math.radians(2.0), 1.0, 0.3)
    return simulate(trim_40mps.aircraft, trim_40mps, 8.0, elevator=elevator, setup=setup)


@pytest.fixture(scope="module")
def written(run, tmp_path_factory) -> tuple[Path, Path]:
    folder = tmp_path_factory.mktemp("rehearsal")
    csv, log = folder / "flight.csv", folder / "flight.bin"
    run.to_csv(csv)
    write_dataflash(run, log)
    return csv, log


def pymavlink_messages(path: Path) -> tuple[dict[str, list[dict]], dict[str, float], object]:
    reader = DFReader.DFReader_binary(str(path), zero_time_base=False)
    found: dict[str, list[dict]] = {}
    while True:
        message = reader.recv_msg()
        if message is None:
            break
        found.setdefault(message.get_type(), []).append(message.to_dict())
    return found, dict(reader.params), reader


def _unit(messages: dict[str, list[dict]], name: str, column: str) -> str:
    """A column's unit label, from the log's FMT (type and columns), FMTU (a unit id per
    column) and UNIT (id -> label) messages."""

    def char(value: object) -> str:
        return chr(value) if isinstance(value, int) else str(value)

    (fmt,) = [m for m in messages["FMT"] if m["Name"] == name]
    (fmtu,) = [m for m in messages["FMTU"] if m["FmtType"] == fmt["Type"]]
    labels = {char(m["Id"]): m["Label"] for m in messages["UNIT"]}
    unit_id = fmtu["UnitIds"][fmt["Columns"].split(",").index(column)]
    return labels[char(unit_id)]


@pytest.fixture(scope="module")
def mavlink(written):
    return pymavlink_messages(written[1])


def test_the_log_reads_back_as_the_csv_path_to_1e9(run, written, gff14):
    csv, log = written
    assert any("_meas_" in name for name in run.columns)  # measured signals are in the run
    from_csv = read_csv(csv)
    from_log = read_dataflash(log, aircraft=gff14)
    assert from_log.n_samples == from_csv.n_samples == run.time_s.size
    np.testing.assert_allclose(from_log.time_s, from_csv.time_s, rtol=0, atol=1e-9)
    shared = [
        "airspeed_mps",
        "alpha_rad",
        "theta_rad",
        "pitch_rate_radps",
        "altitude_m",
        "distance_m",
        "elevator_rad",
        "thrust_N",
        "nz_g",
    ]
    for name in shared:
        assert name in from_csv and name in from_log, name
        np.testing.assert_allclose(from_log[name], from_csv[name], rtol=1e-9, atol=1e-9)
    # the log carries the sensor's alpha, not the truth (they differ by the sensor's error)
    assert np.max(np.abs(from_log["alpha_rad"] - run.states[:, 1])) > 1e-5
    assert from_log.gaps == ()


def test_pymavlink_finds_every_message_unit_and_parameter(run, mavlink, gff14):
    messages, params, _reader = mavlink
    n = run.time_s.size
    for name in MESSAGES:
        assert len(messages[name]) == n, name
    (text,) = messages["MSG"]
    assert text["Message"].startswith("gffsim rehearsal of gff14: elevator 3-2-1-1")
    # the units, decoded from the FMT, FMTU and UNIT messages as pymavlink hands them over
    # (newer pymavlink also attaches them to its formats; 2.4.41 does not)
    assert _unit(messages, "ATT", "Pitch") == "deg"
    assert _unit(messages, "IMU", "GyrY") == "rad/s"
    assert _unit(messages, "IMU", "AccZ") == "m/s/s"
    # TimeUS is the run's clock in whole microseconds (100 Hz: 10,000 us apart)
    stamps = np.array([m["TimeUS"] for m in messages["ATT"]])
    np.testing.assert_array_equal(stamps, np.arange(n) * 10_000)
    # PARM: the aircraft and the elevator servo, read by pymavlink
    assert params["SERVO2_FUNCTION"] == 19 and params["SERVO3_FUNCTION"] == 70
    assert (params["SERVO2_MIN"], params["SERVO2_TRIM"], params["SERVO2_MAX"]) == (
        1100.0,
        1500.0,
        1900.0,
    )  # gff14's [calibration.elevator]: 1100, 1500, 1900 us for -25, 0, 25 deg
    assert params["GFF_CMQ"] == gff14.aero.cm_q_per_rad
    assert params["GFF_MASS_KG"] == gff14.mass_kg
    assert set(PARAMETER_NAMES) <= set(params)
    assert all(len(name) <= 16 for name in params)


def test_field_precision_float64_exact_pwm_whole_microseconds(run, mavlink):
    messages, _, _ = mavlink
    columns = dict(zip(run.columns, run.table().T, strict=True))
    pitch = np.array([m["Pitch"] for m in messages["ATT"]])
    np.testing.assert_array_equal(pitch, np.degrees(columns["theta_meas_rad"]))
    gyro = np.array([m["GyrY"] for m in messages["IMU"]])
    np.testing.assert_array_equal(gyro, columns["pitch_rate_meas_radps"])
    # RCOU.C2 by hand on gff14's table: 400 us per 25 deg about 1500 us
    c2 = np.array([m["C2"] for m in messages["RCOU"]])
    hand = np.rint(1500.0 + np.degrees(columns["elevator_rad"]) * 400.0 / 25.0)
    np.testing.assert_array_equal(c2, hand)
    assert c2.min() < c2[0] < c2.max()  # the 3-2-1-1 moves the servo both ways from trim
    # AETR.Elev: ArduPilot's scale, +-4500 over the servo range, float64
    elev = np.array([m["Elev"] for m in messages["AETR"]])
    np.testing.assert_allclose(elev, np.degrees(columns["elevator_rad"]) / 25.0 * 4500.0, atol=1e-9)
    # BARO.Alt is relative to the first sample; POS.Alt is above sea level
    baro = np.array([m["Alt"] for m in messages["BARO"]])
    pos = np.array([m["Alt"] for m in messages["POS"]])
    assert baro[0] == 0.0 and pos[0] == pytest.approx(100.0, abs=1.0)
    np.testing.assert_allclose(pos - baro, pos[0], atol=1e-9)


def test_the_airspeed_is_logged_as_equivalent_airspeed(run, mavlink):
    messages, _, _ = mavlink
    columns = dict(zip(run.columns, run.table().T, strict=True))
    eas = np.array([m["Airspeed"] for m in messages["ARSP"]])
    altitude = np.array([m["Alt"] for m in messages["POS"]])
    # the troposphere in closed form (USSA 1976): sigma = (1 + L h / T0)^(-g0 / (R L) - 1)
    lapse, t0, g0, r = -0.0065, 288.15, 9.80665, 287.05287
    sigma = (1 + lapse * altitude / t0) ** (-g0 / (r * lapse) - 1)
    assert sigma[0] == pytest.approx(0.99043, abs=2e-4)  # 100 m by hand, +- the altimeter error
    np.testing.assert_allclose(eas / columns["airspeed_meas_mps"], np.sqrt(sigma), rtol=1e-6)


def test_bad_inputs_are_one_line(run, tmp_path, gff14):
    bare = gff14.replace(elevator_calibration=None)
    with pytest.raises(InputError, match=r"\[calibration.elevator\]"):
        write_dataflash(run, tmp_path / "a.bin", aircraft=bare)
    with pytest.raises(InputError, match="does not exist"):
        write_dataflash(run, tmp_path / "absent" / "a.bin")
    with pytest.raises(InputError, match="16 letters"):
        write_dataflash(run, tmp_path / "a.bin", parameters={"A_NAME_FAR_TOO_LONG": 1.0})
    with pytest.raises(InputError, match="not finite"):
        write_dataflash(run, tmp_path / "a.bin", parameters={"GOOD": float("nan")})
    with pytest.raises(InputError, match="simulate result or flight data"):
        write_dataflash([1, 2, 3], tmp_path / "a.bin")
    assert not (tmp_path / "a.bin").exists()  # nothing half-written


def test_flight_data_is_written_too(written, gff14, tmp_path):
    csv, _ = written
    data = read_csv(csv)
    if "a_x_mps2" not in data:
        data = data.with_channels(
            {"a_x_mps2": np.zeros(data.n_samples), "a_z_mps2": -9.80665 * data["nz_g"]}
        )
    path = write_dataflash(data, tmp_path / "again.bin", aircraft=load_aircraft("gff14"))
    again = read_dataflash(path, aircraft=gff14)
    np.testing.assert_allclose(again["theta_rad"], data["theta_rad"], atol=1e-12)


def test_a_given_thrust_replaces_the_logged_one(written, gff14):
    _, log = written
    held = read_dataflash(log, aircraft=gff14, thrust_N=12.5)
    assert np.all(held["thrust_N"] == 12.5) and "given" in held.origins["thrust_N"]


def test_equation_error_on_the_log_equals_the_csv_path(written, gff14):
    """simulate -> .bin -> read -> regress gives the CSV path's estimates to 1e-9."""
    from gffsim.identification.regression import least_squares

    csv, log = written
    estimates = []
    for data in (read_csv(csv), read_dataflash(log, aircraft=gff14)):
        names = ("alpha_rad", "pitch_rate_radps", "elevator_rad")
        X = np.column_stack([data[n] for n in names])
        result = least_squares(X, data["nz_g"], names=names)
        estimates.append({k: (e.value, e.std_error) for k, e in result.parameters.items()})
    assert estimates[0].keys() == estimates[1].keys() and "bias" in estimates[0]
    for name, (value, error) in estimates[0].items():
        again, again_error = estimates[1][name]
        assert again == pytest.approx(value, rel=1e-9, abs=1e-12)
        assert again_error == pytest.approx(error, rel=1e-9)
