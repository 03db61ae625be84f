"""read_flight_data: the suffix picks the reader; window, rate and held thrust apply to all."""

from __future__ import annotations

import importlib.util
import math

import numpy as np
import pytest

from gffsim.errors import InputError
from gffsim.flightdata.csvfile import read_csv, write_csv, write_parquet
from gffsim.flightdata.data import FlightData
from gffsim.flightdata.read import read_flight_data


@pytest.fixture
def data() -> FlightData:
    t = 50.0 + np.arange(101) * 0.1  # 50 s to 60 s on a log's clock
    return FlightData(
        t,
        {"alpha_rad": 0.01 * (t - 50.0), "elevator_rad": np.zeros_like(t)},
        {"alpha_rad": "rad", "elevator_rad": "rad"},
        source="x",
    )


def test_csv_and_parquet_read_the_same(tmp_path, data) -> None:
    csv_path = write_csv(data, tmp_path / "f.csv")
    from_csv = read_flight_data(csv_path, aircraft="gff14")
    np.testing.assert_array_equal(from_csv.time_s, data.time_s)
    np.testing.assert_array_equal(from_csv["alpha_rad"], data["alpha_rad"])
    assert from_csv.aircraft == "gff14"
    if importlib.util.find_spec("pyarrow") is not None:
        pq_path = write_parquet(data, tmp_path / "F.PARQUET")  # the suffix in any case
        from_pq = read_flight_data(pq_path)
        np.testing.assert_array_equal(from_pq["alpha_rad"], data["alpha_rad"])


def test_window_rate_and_held_thrust(tmp_path, data, gff14) -> None:
    path = write_csv(data, tmp_path / "f.csv")
    cut = read_flight_data(path, start_s=52.0, end_s=55.0, thrust_N=12.5, aircraft=gff14)
    assert cut.time_s[0] == pytest.approx(52.0) and cut.time_s[-1] == pytest.approx(55.0)
    assert cut.n_samples == 31
    np.testing.assert_array_equal(cut["thrust_N"], np.full(31, 12.5))
    assert cut.aircraft == "gff14"  # an Aircraft gives its name
    assert cut.origins["thrust_N"] == "held at 12.5 N"
    assert any("thrust held at 12.5 N" in note for note in cut.notes)
    fast = read_flight_data(path, rate_hz=20.0)
    assert fast.dt_s == pytest.approx(0.05)
    np.testing.assert_allclose(fast["alpha_rad"], 0.01 * (fast.time_s - 50.0), atol=1e-15)


def test_column_map_reaches_the_csv_reader(tmp_path) -> None:
    path = tmp_path / "log.csv"
    path.write_text("t,AOA\n0,10\n1,20\n")
    data = read_flight_data(path, column_map={"time_s": ("t", "s"), "alpha_rad": ("AOA", "deg")})
    np.testing.assert_allclose(data["alpha_rad"], np.radians([10.0, 20.0]))


@pytest.mark.parametrize(
    ("name", "kwargs", "message"),
    [
        ("f.txt", {}, r"f\.txt: unknown flight-data file type '\.txt'; gffsim reads \.csv \(CSV\)"),
        ("flight", {}, "unknown flight-data file type 'no suffix'"),
        ("f.csv", {"start_s": 5.0, "end_s": 1.0}, r"the window ends \(1 s\) before it starts"),
        ("f.csv", {"start_s": math.nan}, "start_s must be a finite time"),
        ("f.csv", {"thrust_N": -1.0}, "thrust_N must be a finite thrust >= 0 N"),
        ("f.csv", {"start_s": 100.0}, "holds fewer than 2 samples; the data runs from 50 s"),
        ("f.bin", {"column_map": {"alpha_rad": ("A", None)}}, "column map applies to CSV"),
    ],
)
def test_bad_input_is_one_line(tmp_path, data, name, kwargs, message) -> None:
    path = tmp_path / name
    write_csv(data, path)
    with pytest.raises(InputError, match=message):
        read_flight_data(path, **kwargs)


def test_reading_a_csv_loads_no_log_library(tmp_path, data) -> None:
    import subprocess
    import sys

    path = write_csv(data, tmp_path / "f.csv")
    code = (
        "import sys; from gffsim.flightdata.read import read_flight_data; "
        f"read_flight_data({str(path)!r}); "
        "print(sorted(m for m in ('pymavlink', 'pyulog', 'pyarrow') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize(
    ("relative", "module"),
    [("ardupilot/center_0003.bin", "ardupilot"), ("px4/sample_log_small.ulg", "px4")],
)
def test_logs_dispatch_to_their_readers(validation_file, relative, module) -> None:
    path = validation_file(relative)
    reader = importlib.import_module(f"gffsim.flightdata.{module}")
    direct = getattr(reader, "read_dataflash" if module == "ardupilot" else "read_ulog")(path)
    via = read_flight_data(path)
    assert via.names == direct.names
    np.testing.assert_array_equal(via.time_s, direct.time_s)
    for name in via.names:
        np.testing.assert_array_equal(via[name], direct[name])


def test_write_then_read_keeps_the_log_clock(tmp_path, data) -> None:
    path = write_csv(data, tmp_path / "f.csv")
    assert read_csv(path).time_s[0] == 50.0
