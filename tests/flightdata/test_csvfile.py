"""CSV and Parquet flight data: simulate's own CSV, column maps with unit conversion, bad input.

Independent sources: numpy's own CSV parser (np.loadtxt) reading the same simulate CSV, unit
factors by their definitions (1 kt = 1852 m / 3600 s, 1 ft = 0.3048 m, 1 deg = pi/180 rad,
1 g = 9.80665 m/s^2), pyarrow reading the Parquet file back by itself, and closed forms.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from gffsim.errors import InputError
from gffsim.flightdata.csvfile import (
    channel_unit,
    parse_column_map,
    read_csv,
    read_parquet,
    write_csv,
    write_parquet,
)
from gffsim.flightdata.data import FlightData, Gap
from gffsim.inputs import doublet
from gffsim.simulate import simulate
from gffsim.vehicle import FlightTestSetup


@pytest.fixture(scope="module")
def simulate_csv(gff14, trim_40mps, tmp_path_factory) -> Path:
    """A 3 s doublet at 50 Hz with the default sensors, written by SimulationResult.to_csv."""
    result = simulate(
        gff14,
        trim_40mps,
        3.0,
        elevator=doublet(math.radians(1.0), 0.5, 0.5),
        setup=FlightTestSetup(sensors=True, seed=3),
        rate_hz=50.0,
    )
    return result.to_csv(tmp_path_factory.mktemp("sim") / "run.csv")


def loadtxt_columns(path: Path) -> dict[str, np.ndarray]:
    header = path.read_text().splitlines()[0].split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    return {name: table[:, i] for i, name in enumerate(header)}


def write(tmp_path: Path, text: str, name: str = "f.csv") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_simulate_csv_uses_the_measured_columns(simulate_csv) -> None:
    raw = loadtxt_columns(simulate_csv)
    assert "alpha_meas_rad" in raw  # the sensors are on
    data = read_csv(simulate_csv, aircraft="gff14")
    np.testing.assert_array_equal(data.time_s, raw["time_s"])
    for stem, unit in [("alpha", "rad"), ("airspeed", "mps"), ("pitch_rate", "radps")]:
        np.testing.assert_array_equal(data[f"{stem}_{unit}"], raw[f"{stem}_meas_{unit}"])
        np.testing.assert_array_equal(data[f"{stem}_true_{unit}"], raw[f"{stem}_{unit}"])
        assert data.origins[f"{stem}_{unit}"] == f"{stem}_meas_{unit}"
        assert f"{stem}_meas_{unit}" not in data
    np.testing.assert_array_equal(data["elevator_rad"], raw["elevator_rad"])
    assert data.units["pitch_rate_radps"] == "rad/s"
    assert data.units["gust_w_mps"] == "m/s" if "gust_w_mps" in data else True
    assert data.dt_s == pytest.approx(0.02)
    assert data.aircraft == "gff14" and data.gaps == ()
    assert any("_meas_" in note for note in data.notes)
    # without measured the columns keep their names: the truth is alpha_rad
    truth = read_csv(simulate_csv, measured=False)
    np.testing.assert_array_equal(truth["alpha_rad"], raw["alpha_rad"])
    np.testing.assert_array_equal(truth["alpha_meas_rad"], raw["alpha_meas_rad"])


def test_column_map_converts_units_by_their_definitions(tmp_path) -> None:
    path = write(
        tmp_path,
        "TimeUS,AOA,Spd,Alt,AccZ,Q,Baro\n"
        "1000000,90,100,1000,-1,180,1013.25\n"
        "1020000,45,50,0,-2,-90,900\n"
        "1040000,0,0,-10,0.5,0,1000\n",
    )
    column_map = parse_column_map(
        [
            "time_s=TimeUS:us",
            "alpha_rad=AOA:deg",
            "airspeed_mps=Spd:kt",
            "altitude_m=Alt:ft",
            "a_z_mps2=AccZ:g",
            "nz_g = AccZ : g",
            "pitch_rate_radps=Q:deg/s",
            "pressure_Pa=Baro:hPa",
        ]
    )
    data = read_csv(path, column_map=column_map)
    np.testing.assert_allclose(data.time_s, [1.0, 1.02, 1.04], rtol=1e-15)
    np.testing.assert_allclose(data["alpha_rad"], [math.pi / 2, math.pi / 4, 0.0], rtol=1e-15)
    np.testing.assert_allclose(data["airspeed_mps"], [100 * 1852 / 3600, 50 * 1852 / 3600, 0])
    np.testing.assert_allclose(data["altitude_m"], [304.8, 0.0, -3.048])
    np.testing.assert_allclose(data["a_z_mps2"], [-9.80665, -19.6133, 4.903325])
    np.testing.assert_allclose(data["nz_g"], [-1.0, -2.0, 0.5])
    np.testing.assert_allclose(data["pitch_rate_radps"], [math.pi, -math.pi / 2, 0.0])
    np.testing.assert_allclose(data["pressure_Pa"], [101325.0, 90000.0, 100000.0])
    assert data.origins["alpha_rad"] == "AOA"
    assert data.units["a_z_mps2"] == "m/s^2" and data.units["nz_g"] == "g"
    assert set(data.names) == set(column_map) - {"time_s"}


def test_column_map_keeps_gffsim_named_columns_and_takes_si_for_free_names(tmp_path) -> None:
    path = write(tmp_path, "time_s,elevator_rad,Other,T\n0,0.1,5,20\n0.5,0.2,6,25\n")
    data = read_csv(path, column_map=parse_column_map(["temp=T:degC"]))
    assert set(data.names) == {"elevator_rad", "temp"}  # 'Other' is neither mapped nor a channel
    np.testing.assert_allclose(data["temp"], [293.15, 298.15])
    assert data.units["temp"] == "K"


def test_parse_column_map() -> None:
    assert parse_column_map(["alpha_rad=AOA:deg", "theta_rad=ATT:Pitch:deg", "x=y"]) == {
        "alpha_rad": ("AOA", "deg"),
        "theta_rad": ("ATT:Pitch", "deg"),  # the unit follows the last ':'
        "x": ("y", None),
    }


@pytest.mark.parametrize(
    ("texts", "message"),
    [
        (["alpha_rad"], "write CHANNEL=COLUMN"),
        (["=AOA:deg"], "write CHANNEL=COLUMN"),
        (["alpha_rad="], "write CHANNEL=COLUMN"),
        (["alpha_rad=:deg"], "no column name"),
        (["alpha_rad=AOA:furlong"], "unknown unit 'furlong'; known units: 1, %"),
        (["a=X", "a=Y"], "channel a given twice"),
        (["alpah_rad=AOA:deg"], "did you mean alpha_rad?"),
        (["pitch_rate_rad=Q"], "did you mean pitch_rate_radps?"),
    ],
)
def test_parse_column_map_rejects(texts, message) -> None:
    with pytest.raises(InputError, match=message):
        parse_column_map(texts)


def test_units_of_names() -> None:
    assert channel_unit("alpha_rad") == "rad"
    assert channel_unit("gust_u_mps") == "m/s"
    assert channel_unit("a_x_mps2") == "m/s^2"
    assert channel_unit("throttle_cmd") == "1"
    assert channel_unit("CZ") == "1"


@pytest.mark.parametrize(
    ("text", "kwargs", "message"),
    [
        ("", {}, r"f.csv: is empty"),
        ("time_s,alpha_rad\n0,0.1\n", {}, r"f.csv: has 1 data row\(s\); at least 2"),
        ("time_s,alpha_rad\n0,0.1\n0.1,abc\n", {}, r"row 3, column 'alpha_rad': 'abc' is not a"),
        ("time_s,alpha_rad\n0,0.1\n0.1,nan\n", {}, r"row 3, column 'alpha_rad': 'nan' is not a"),
        ("time_s,alpha_rad\n0,0.1\n0.1,0.2,3\n", {}, "row 3 has 3 cells, the header has 2"),
        ("time_s,alpha_rad\n0,0.1\n0,0.2\n", {}, "row 3, column 'time_s': time 0 does not"),
        ("time_s,alpha_rad\n0,0.1\n,0.2\n", {}, "row 3, column 'time_s': the time is empty"),
        ("t,alpha_rad\n0,0.1\n1,0.2\n", {}, "no time column 'time_s'; name the time column"),
        ("time_s,a,a\n0,1,1\n1,2,2\n", {}, "column 'a' appears twice"),
        ("time_s\n0\n1\n", {}, "no channels besides the time column"),
        ("time_s,x\n0,\n1,\n", {}, "column x has no values"),
        (
            "time_s,AOA\n0,1\n1,2\n",
            {"column_map": {"alpha_rad": ("AoA", "deg")}},
            "no column 'AoA' \\(mapped to alpha_rad\\); the file has: time_s, AOA",
        ),
        (
            "time_s,AOA\n0,1\n1,2\n",
            {"column_map": {"alpha_rad": ("AOA", "m/s")}},
            "column AOA \\(mapped to alpha_rad\\): unit m/s \\(m/s\\) cannot be converted to rad",
        ),
        (
            "time_s,E\n0,1500\n1,1600\n",
            {"column_map": {"elevator_rad": ("E", "us")}},
            "unit us \\(s\\) cannot be converted to rad",
        ),
    ],
)
def test_bad_csv_is_one_line_naming_file_row_and_column(tmp_path, text, kwargs, message) -> None:
    path = write(tmp_path, text)
    with pytest.raises(InputError, match=message) as caught:
        read_csv(path, **kwargs)
    assert "\n" not in str(caught.value)
    assert "f.csv" in str(caught.value)


def test_missing_file(tmp_path) -> None:
    with pytest.raises(InputError, match="no such file"):
        read_csv(tmp_path / "absent.csv")


def test_non_uniform_time_is_resampled(tmp_path) -> None:
    rng = np.random.default_rng(2)
    t = np.arange(0.0, 4.0, 0.01) + rng.uniform(-0.002, 0.002, 400)
    lines = ["time_s,theta_rad"] + [f"{a!r},{0.1 + 0.05 * a!r}" for a in t.tolist()]
    data = read_csv(write(tmp_path, "\n".join(lines) + "\n"))
    assert data.dt_s == pytest.approx(0.01)
    np.testing.assert_allclose(data["theta_rad"], 0.1 + 0.05 * data.time_s, atol=1e-14)
    assert any("not uniform" in note for note in data.notes)


def test_empty_cells_are_gaps_and_survive_a_round_trip(tmp_path) -> None:
    t = 100.0 + np.arange(50) * 0.04  # a log's clock, seconds since boot
    theta = np.sin(t)
    theta[10:20] = np.nan  # a gap from t[9] to t[20]
    data = FlightData(
        t,
        {"theta_rad": theta, "elevator_rad": np.cos(t)},
        {"theta_rad": "rad", "elevator_rad": "rad"},
        source="x",
        gaps=(Gap("theta_rad", t[9], t[20]),),
    )
    path = write_csv(data, tmp_path / "out.csv")
    lines = path.read_text().splitlines()
    assert lines[0] == "time_s,theta_rad,elevator_rad"
    assert lines[11].split(",")[1] == ""  # row of sample 10: an empty cell
    back = read_csv(path)
    np.testing.assert_array_equal(back.time_s, t)  # 17 digits: the same numbers, log clock kept
    np.testing.assert_array_equal(back["theta_rad"], theta)
    np.testing.assert_array_equal(back["elevator_rad"], np.cos(t))
    assert back.gaps == (Gap("theta_rad", float(t[9]), float(t[20])),)


def test_parquet_round_trip_read_back_by_pyarrow(tmp_path) -> None:
    pq = pytest.importorskip("pyarrow.parquet")
    t = np.arange(20) * 0.1
    alpha = 0.05 * t
    alpha[5:9] = np.nan
    data = FlightData(
        t,
        {"alpha_rad": alpha, "airspeed_mps": 30 + t},
        {"alpha_rad": "rad", "airspeed_mps": "m/s"},
        gaps=(Gap("alpha_rad", t[4], t[9]),),
    )
    path = write_parquet(data, tmp_path / "f.parquet")
    table = pq.read_table(path)
    assert table.column_names == ["time_s", "alpha_rad", "airspeed_mps"]
    assert table.column("alpha_rad").null_count == 4
    assert table.schema.field("airspeed_mps").metadata == {b"unit": b"m/s"}
    np.testing.assert_array_equal(table.column("airspeed_mps").to_numpy(), 30 + t)
    back = read_parquet(path)
    np.testing.assert_array_equal(back["alpha_rad"], alpha)
    assert back.gaps == data.gaps
    mapped = read_parquet(path, column_map={"speed_kt_as_mps": ("airspeed_mps", "m/s")})
    np.testing.assert_array_equal(mapped["speed_kt_as_mps"], 30 + t)


def test_bad_parquet_is_one_line(tmp_path) -> None:
    pytest.importorskip("pyarrow.parquet")
    path = write(tmp_path, "not parquet", "bad.parquet")
    with pytest.raises(InputError, match=r"bad\.parquet: cannot be read as Parquet"):
        read_parquet(path)


def test_parquet_without_pyarrow_names_the_extra(tmp_path, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    with pytest.raises(InputError, match=r'needs pyarrow: pip install "gffsim\[scale\]"'):
        read_parquet(tmp_path / "f.parquet")


def test_bad_parquet_columns_are_one_line(tmp_path) -> None:
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    path = tmp_path / "text.parquet"
    pq.write_table(pa.table({"time_s": [0.0, 1.0], "alpha_rad": ["a", "b"]}), path)
    with pytest.raises(InputError, match=r"text\.parquet: column alpha_rad is string, not numbers"):
        read_parquet(path)
    pq.write_table(pa.table({"time_s": [0.0], "alpha_rad": [0.1]}), path)
    with pytest.raises(InputError, match=r"has 1 data row\(s\); at least 2 are needed"):
        read_parquet(path)
    pq.write_table(pa.table({"time_s": [0.0, 1.0], "alpha_rad": [0.1, float("inf")]}), path)
    with pytest.raises(InputError, match="row 2, column 'alpha_rad' is infinite"):
        read_parquet(path)


def test_rows_are_counted_as_the_lines_of_the_file(tmp_path) -> None:
    """Row numbers are the file's line numbers (header line 1), blank lines included."""
    bad_cell = write(tmp_path, "time_s,alpha_rad\n0,0.1\n\n0.1,0.2\n0.2,x\n")
    with pytest.raises(InputError, match="row 5, column 'alpha_rad': 'x'"):
        read_csv(bad_cell)
    bad_time = write(tmp_path, "time_s,alpha_rad\n0,0.1\n\n0.1,0.2\n0.1,0.3\n", "t.csv")
    with pytest.raises(InputError, match=r"row 5, column 'time_s': time 0\.1 does not increase"):
        read_csv(bad_time)
