"""``[aerodynamics.tables]`` in a model file: what loads, what is refused, the round trip."""

from __future__ import annotations

import math
import tomllib
from importlib import resources
from pathlib import Path

import pytest

from gffsim.aircraft import load_aircraft, parse_aircraft, write_aircraft
from gffsim.cli import main
from gffsim.errors import ModelFileError

GFF14_TEXT = (resources.files("gffsim.aircraft") / "library" / "gff14.toml").read_text("utf-8")
ALPHA = [-10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 18.0, 22.0, 30.0]
LIFT = [-0.51, -0.26, -0.01, 0.24, 0.49, 0.74, 0.86, 0.74, 0.65]

TABLE_TEXT = f"""
[aerodynamics.tables]
alpha_deg = {ALPHA}
CL = {LIFT}
"""


def _with_tables(**tables) -> dict:
    data = tomllib.loads(GFF14_TEXT)
    data["aerodynamics"]["tables"] = {"alpha_deg": list(ALPHA), "CL": list(LIFT), **tables}
    return data


def test_a_lift_table_loads_in_radians_with_its_alpha_range(tmp_path: Path):
    path = tmp_path / "stall.toml"
    # the table goes right after the [aerodynamics] fields (TOML keeps sub-tables anywhere)
    path.write_text(GFF14_TEXT + TABLE_TEXT, encoding="utf-8")
    a = load_aircraft(path)
    assert a.aero_tables is not None
    assert a.aero_tables.alpha_rad == pytest.approx([math.radians(v) for v in ALPHA], abs=1e-15)
    assert a.aero_tables.lift == tuple(LIFT)
    assert a.aero_tables.axes == ("lift",)
    assert (a.alpha_min_rad, a.alpha_max_rad) == (math.radians(-10.0), math.radians(30.0))
    assert a.aero.cl_alpha_per_rad == 2.8648  # the linear fields stay, for the linear range


def test_tables_round_trip_through_a_written_file(tmp_path: Path):
    grid = [[0.05 - 0.3 * math.radians(e) - 0.01 * k for e in (-25.0, 0.0, 25.0)] for k in range(9)]
    a = parse_aircraft(
        _with_tables(CD=[0.03] * 9, elevator_deg=[-25.0, 0.0, 25.0], Cm_elevator=grid)
    )
    path = write_aircraft(a, tmp_path / "copy.toml")
    b = load_aircraft(path)
    assert b.aero_tables == a.aero_tables
    assert b.aero_tables.axes == ("lift", "drag", "pitching_moment_elevator")


@pytest.mark.parametrize(
    ("tables", "message"),
    [
        (
            {"alpha_deg": [-10.0, -5.0, -5.0, 5.0, 10.0, 15.0, 18.0, 22.0, 30.0]},
            r"alpha_deg must be strictly increasing: value 3 \(-5\) does not exceed value 2",
        ),
        (
            {"alpha_deg": [0.0, 5.0, 10.0], "CL": [0.0, 0.2, 0.4]},
            r"alpha_deg: List should have at least 4",
        ),
        ({"CL": LIFT[:-1]}, r"CL has 8 values, alpha_deg has 9; give one per alpha"),
        ({"CL": [*LIFT[:-1], math.nan]}, r"aerodynamics\.tables\.CL\.8: .*finite"),
        ({"CY": [0.0] * 9}, r"aerodynamics\.tables\.CY: unknown field"),
        ({"CD": [-0.01] + [0.03] * 8}, r"CD must not be negative"),
        ({"CL": [0.0] * 8 + [12.0]}, r"12 is outside the plausible range -10 to 10"),
        ({"elevator_deg": [-25.0, 25.0]}, r"elevator_deg and Cm_elevator go together"),
        (
            {"elevator_deg": [-10.0, 10.0], "Cm_elevator": [[0.1, -0.1]] * 9},
            r"elevator_deg \(-10 to 10 deg\) must cover the elevator limits \(-25 to 25 deg\)",
        ),
        (
            {"Cm": [0.0] * 9, "elevator_deg": [-25.0, 25.0], "Cm_elevator": [[0.0, 0.0]] * 9},
            r"give Cm or Cm_elevator, not both",
        ),
        (
            {"elevator_deg": [-25.0, 25.0], "Cm_elevator": [[0.0, 0.0]] * 8 + [[0.0]]},
            r"Cm_elevator row 9 has 1 values, elevator_deg has 2",
        ),
        (  # an elevator without effect, as Cm_delta_e_per_rad = 0 is refused
            {"elevator_deg": [-25.0, 25.0], "Cm_elevator": [[0.01, 0.01]] * 9},
            r"Cm_elevator row 1 \(alpha -10 deg\) changes C_m by 0 per rad over the elevator "
            r"range: the elevator must act \(at least 0\.001 1/rad\)",
        ),
        (
            {"alpha_deg": [-2.0, 0.0, 5.0, 10.0, 15.0, 18.0, 22.0, 25.0, 30.0]},
            r"alpha_min_deg to alpha_max_deg \(-5 to 16 deg\) must lie inside the tables' "
            r"alpha_deg range \(-2 to 30 deg\)",
        ),
    ],
    ids=[
        "not-increasing",
        "too-few",
        "length",
        "nan",
        "unknown-axis",
        "negative-drag",
        "out-of-range",
        "half-a-surface",
        "elevator-range",
        "both-moments",
        "ragged",
        "no-elevator-power",
        "alpha-range",
    ],
)
def test_bad_tables_are_one_line_naming_the_field(tables, message):
    with pytest.raises(ModelFileError, match=message) as caught:
        parse_aircraft(_with_tables(**tables), origin="stall.toml")
    assert str(caught.value).startswith("stall.toml: ") and "\n" not in str(caught.value)


def test_a_bad_table_is_exit_2_on_the_command_line(tmp_path: Path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(GFF14_TEXT + TABLE_TEXT.replace("-5.0, 0.0", "0.0, -5.0"), encoding="utf-8")
    code = main(["trim", "--aircraft", str(path), "--airspeed", "30", "--altitude", "100"])
    err = capsys.readouterr().err
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err
    assert "bad.toml" in lines[0] and "alpha_deg must be strictly increasing" in lines[0]


def test_a_table_file_nan_is_refused_on_load(tmp_path: Path):
    path = tmp_path / "nan.toml"
    path.write_text(GFF14_TEXT + TABLE_TEXT.replace("0.86", "nan"), encoding="utf-8")
    with pytest.raises(ModelFileError, match=r"nan\.toml: aerodynamics\.tables\.CL\.6: .*finite"):
        load_aircraft(path)
