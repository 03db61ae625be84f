"""``gffsim log info`` and ``gffsim log convert`` on the shared real logs.

The table and JSON of ``log info`` are checked against pymavlink's and pyulog's own counts; the
CSV of ``log convert`` keeps the log's clock (its first time is the log's, not 0) and its gaps as
empty cells; bad input is one line with exit 2.
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from gffsim.cli import main

pytest.importorskip("pymavlink")
pytest.importorskip("pyulog")

BIN = "ardupilot/center_0003.bin"
ULG = "px4/sample_log_small.ulg"


def run(capsys, *args):
    code = main(["log", *args])
    out, err = capsys.readouterr()
    return code, out, err


def read_table(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open(newline="") as stream:
        rows = list(csv.reader(stream))
    header = rows[0]
    values = np.array([[float(c) if c else np.nan for c in row] for row in rows[1:]])
    return header, values


def test_info_lists_messages_rates_gaps_and_channels(capsys, validation_file):
    from pymavlink import DFReader

    path = validation_file(BIN)
    code, out, err = run(capsys, "info", str(path))
    assert code == 0 and err == ""
    reader = DFReader.DFReader_binary(str(path), zero_time_base=False)
    count = 0
    while reader.recv_match(type="XKF1") is not None:
        count += 1
    row = next(line for line in out.splitlines() if line.startswith("XKF1 "))
    assert row.split()[1] == str(count) == "1034"
    assert "theta_rad" in out and "ATT.Pitch" in out
    assert "(would come from ARSP.Airspeed)" in out and "(would come from IMU.GyrY)" in out
    assert "BARO.Alt is relative" not in out  # the log has no BARO: no note about it


def test_info_json_of_a_ulog(capsys, validation_file):
    from pyulog import ULog

    path = validation_file(ULG)
    code, out, err = run(capsys, "info", str(path), "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    ulog = ULog(str(path))
    attitude = ulog.get_dataset("vehicle_attitude").data["timestamp"]
    entry = data["messages"]["vehicle_attitude"]
    assert entry["count"] == attitude.size
    assert entry["start_s"] == pytest.approx(attitude[0] * 1e-6, abs=1e-12)
    assert entry["largest_gap_s"] == pytest.approx(np.diff(attitude).max() * 1e-6, abs=1e-12)
    assert data["kind"] == "PX4 ULog" and data["parameters"] == len(ulog.initial_parameters)
    assert "alpha_rad" in data["channels_missing"] and "theta_rad" in data["channels_found"]


def test_convert_keeps_the_logs_clock_and_leaves_gaps_empty(capsys, validation_file, tmp_path):
    path = validation_file(BIN)
    out_csv = tmp_path / "flight.csv"
    code, out, err = run(
        capsys, "convert", str(path), "--out", str(out_csv), "--rate", "100", "--from", "15",
        "--to", "45",
    )  # fmt: skip
    assert code == 0 and err == ""
    header, values = read_table(out_csv)
    assert header == ["time_s", "theta_rad", "altitude_m"]
    time_s = values[:, 0]
    assert time_s[0] == pytest.approx(15.0, abs=1e-9) and time_s[-1] <= 45.0
    np.testing.assert_allclose(np.diff(time_s), 0.01, atol=1e-9)
    # ATT is silent from 20.22 to 20.82 s (the log's own gap): those rows are empty cells
    inside = (time_s > 20.23) & (time_s < 20.82)
    assert inside.sum() > 50 and np.all(np.isnan(values[inside, 1]))
    assert np.all(np.isfinite(values[(time_s > 21) & (time_s < 38), 1]))
    assert "gap: theta_rad silent from 20.2217 s to 20.8217 s" in out
    assert "airspeed_mps not in the log (it would come from ARSP.Airspeed)" in out


def test_convert_of_a_ulog_with_thrust(capsys, validation_file, tmp_path):
    out_csv = tmp_path / "px4.csv"
    code, _, err = run(
        capsys, "convert", str(validation_file(ULG)), "--out", str(out_csv), "--thrust-N", "40"
    )
    assert code == 0 and err == ""
    header, values = read_table(out_csv)
    assert values[0, 0] > 20.0  # seconds since boot
    assert np.all(values[:, header.index("thrust_N")] == 40.0)


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["info", "flight.txt"], "must end in .bin"),
        (["info", "absent.bin"], "no such file"),
        (["convert", "absent.bin", "--out", "x.csv", "--rate", "nan"], "not a finite number"),
        (["convert", "absent.ulg", "--out", "x.csv", "--rate", "5000"], "--rate"),
        (["convert", "absent.bin", "--out", "no/such/x.csv"], "does not exist"),
        (["convert", "absent.bin", "--out", "x.csv", "--from", "5", "--to", "4"], "after --from"),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, tmp_path, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *args)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and words in err


def test_a_truncated_log_is_one_line_exit_2(capsys, validation_file, tmp_path):
    cut = tmp_path / "cut.bin"
    cut.write_bytes(validation_file(BIN).read_bytes()[:200_001])
    code, out, err = run(capsys, "convert", str(cut), "--out", str(tmp_path / "x.csv"))
    assert out == ""
    assert code == 2 and "truncated" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.csv").exists()


def test_without_the_logs_extra_the_command_says_what_to_install(
    capsys, validation_file, monkeypatch
):
    monkeypatch.setitem(sys.modules, "pymavlink", None)
    code, _, err = run(capsys, "info", str(validation_file(BIN)))
    assert code == 2 and 'pip install "gffsim[logs]"' in err


def simulate(capsys, *args):
    code = main(["simulate", "--airspeed", "40", "--altitude", "100", *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_simulate_log_writes_the_run_beside_the_csv(capsys, tmp_path, gff14):
    from gffsim.flightdata.ardupilot import read_dataflash
    from gffsim.flightdata.csvfile import read_csv

    out_csv, out_bin = tmp_path / "flight.csv", tmp_path / "flight.bin"
    code, out, err = simulate(
        capsys, "--duration", "4", "--maneuver", "3211", "--sensors", "--seed", "3",
        "--out", str(out_csv), "--log", str(out_bin),
    )  # fmt: skip
    assert code == 0 and err == "" and f"wrote {out_bin}" in out
    from_csv, from_log = read_csv(out_csv), read_dataflash(out_bin, aircraft=gff14)
    for name in ("airspeed_mps", "alpha_rad", "theta_rad", "pitch_rate_radps", "elevator_rad"):
        np.testing.assert_allclose(from_log[name], from_csv[name], rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize(
    ("log", "words"),
    [("no/such/flight.bin", "does not exist"), ("flight.csv", "must end in .bin")],
)
def test_simulate_log_is_checked_before_the_work(capsys, tmp_path, monkeypatch, log, words):
    monkeypatch.chdir(tmp_path)
    code, out, err = simulate(capsys, "--duration", "2", "--out", "run.csv", "--log", log)
    assert code == 2 and out == "" and words in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "run.csv").exists()


def test_a_corrupt_log_gives_one_line_and_none_of_pymavlinks_chatter(
    capfd, validation_file, tmp_path
):
    raw = validation_file(BIN).read_bytes()
    bad = tmp_path / "bad.bin"
    bad.write_bytes(raw[:300_000] + bytes(50) + raw[300_050:])  # 42 bytes belong to no message
    code = main(["log", "info", str(bad)])
    out, err = capfd.readouterr()  # what reached the file descriptors, C code's writes too
    assert code == 2 and out == ""
    assert err.strip().splitlines() == [
        f"gffsim: error: {bad}: the DataFlash log is corrupt: 42 of its {len(raw)} bytes are "
        "not part of any message"
    ]


def test_info_and_convert_list_the_manoeuvres_flown(capsys, tmp_path):
    # a 1 deg doublet flown from 2 s with 0.5 s half-periods: it leaves trim at 2 s and is
    # back at 3 s, the times of the command itself (gffsim.inputs.doublet)
    out_bin = tmp_path / "flight.bin"
    code, _, err = simulate(
        capsys, "--duration", "6", "--maneuver", "doublet", "--start", "2", "--width", "0.5",
        "--out", str(tmp_path / "flight.csv"), "--log", str(out_bin),
    )  # fmt: skip
    assert code == 0, err
    code, out, err = run(capsys, "info", str(out_bin), "--aircraft", "gff14", "--json")
    assert code == 0, err
    (found,) = json.loads(out)["maneuvers"]
    assert found["kind"] == "doublet"
    assert found["start_s"] == pytest.approx(2.0, abs=0.011)
    assert found["end_s"] == pytest.approx(3.0, abs=0.011)
    assert found["peak_rad"] == pytest.approx(np.radians(1.0), rel=0.01)
    code, out, err = run(
        capsys, "convert", str(out_bin), "--aircraft", "gff14", "--out", str(tmp_path / "c.csv")
    )
    assert code == 0, err
    assert "elevator manoeuvres (1)" in out and "doublet" in out
    # without the calibration the elevator stays a pulse width: no manoeuvre is claimed
    code, out, _ = run(capsys, "info", str(out_bin))
    assert code == 0 and "manoeuvres" not in out


def test_a_ulog_cut_before_its_data_is_one_line_exit_2(capsys, validation_file, tmp_path):
    cut = tmp_path / "cut.ulg"
    cut.write_bytes(validation_file("px4/sample_log_small.ulg").read_bytes()[:5000])
    code, _, err = run(capsys, "info", str(cut))
    assert code == 2 and err.count("\n") == 1 and "holds no logged data" in err
