"""``gffsim aircraft list | show | export``, through the real command line (``gffsim.cli.main``).

The expected contents come from the shipped TOML files read here with :mod:`tomllib`, not from
the code under test.
"""

from __future__ import annotations

import os
import re
import stat
import tomllib
from importlib import resources
from pathlib import Path

import pytest

from gffsim.aircraft import load_aircraft
from gffsim.cli import cli, main

LIBRARY = resources.files("gffsim.aircraft") / "library"
SHIPPED = {p.name.removesuffix(".toml"): p for p in LIBRARY.iterdir() if p.name.endswith(".toml")}


def run(capsys, *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(autouse=True)
def wide_terminal(monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")  # rich wraps at 80 otherwise


def test_the_group_is_registered_on_gffsim():
    assert "aircraft" in cli.commands
    assert set(cli.commands["aircraft"].commands) == {"list", "show", "export"}  # type: ignore[attr-defined]


def test_list_gives_every_shipped_file_with_its_description(capsys):
    code, out, err = run(capsys, "aircraft", "list")
    assert code == 0 and err == ""
    lines = out.splitlines()
    assert len(lines) == len(SHIPPED) >= 2
    for line, name in zip(lines, sorted(SHIPPED), strict=True):
        description = tomllib.loads(SHIPPED[name].read_text("utf-8"))["aircraft"]["description"]
        assert re.fullmatch(rf"{re.escape(name)} +{re.escape(description)}", line)


def _file_values(data: dict) -> dict[str, object]:
    """``{"mass.mass_kg": 20.0, "calibration.elevator.pwm_us": [...], ...}``: nested tables
    (``[calibration.elevator]``) flattened to dotted names."""
    values = {}

    def walk(prefix: str, content: dict) -> None:
        for key, value in content.items():
            if isinstance(value, dict):
                walk(f"{prefix}.{key}", value)
            else:
                values[f"{prefix}.{key}"] = value

    for table, content in data.items():
        if table not in ("sources", "aircraft"):
            walk(table, content)
    return values


def _source(data: dict, dotted: str) -> str:
    """A field's source, or that of the nested table it is in (``calibration.elevator``)."""
    sources = data["sources"]
    table = dotted.rpartition(".")[0]
    return sources.get(dotted, sources.get(table, "(no source given)"))


def _shown_rows(out: str) -> dict[str, tuple[list[str], str]]:
    """``{"mass.mass_kg": (cells of its line, the source under it)}`` from show's table.

    The columns are read at the header's positions: a line under a field holds its source in
    the first column and, when a narrow console folds a range, the rest of the range in the
    last (rich versions fold at different widths).
    """
    rows: dict[str, tuple[list[str], str]] = {}
    table = key = None
    lines = out.splitlines()
    header = next(line for line in lines if line.startswith("field and its source"))
    value_at, range_at = header.index("value"), header.index("plausible range")
    for line in lines:
        section = re.fullmatch(r"\[([\w.]+)\]\s*", line)
        if section:
            table = section.group(1)
        elif table and (not line.strip() or line.startswith("aspect ratio")):
            break  # the end of the table
        elif table and not line.startswith(" "):
            cells = re.split(r"\s{2,}", line.strip())
            key = f"{table}.{cells[0]}"
            rows[key] = (cells, "")
        elif key:  # the source, indented under its field, perhaps over several lines
            cells, source = rows[key]
            more_range = line[range_at:].strip()
            if more_range and len(cells) > 2:
                cells = [*cells[:2], f"{cells[2]} {more_range}"]
            rows[key] = (cells, f"{source} {line[:value_at].strip()}".strip())
    return rows


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_show_lists_every_value_with_unit_range_and_source(capsys, name):
    data = tomllib.loads(SHIPPED[name].read_text("utf-8"))
    code, out, err = run(capsys, "aircraft", "show", name)
    assert code == 0 and err == ""
    assert out.splitlines()[0] == f"{name}: {data['aircraft']['description']}"
    rows = _shown_rows(out)
    values = _file_values(data)
    assert set(rows) == set(values)  # every value of the file, and nothing else
    for dotted, value in values.items():
        cells, source = rows[dotted]
        text = f"{value:.6g}" if isinstance(value, float) else str(value)
        if isinstance(value, list) and len(text) > 20:  # a long list: its size and extent
            low, high = min(value), max(value)
            text = f"{len(value)} values, {low:.0f} to {high:.0f}"
        assert cells[1] == text or cells[1].startswith(f"{text} "), (dotted, cells)
        assert source == _source(data, dotted)
    if name == "gff14":  # whole rows against the file and the documented ranges
        assert rows["mass.mass_kg"][0] == ["mass_kg", "20 kg", "0.01 to 1,000,000"]
        assert rows["aerodynamics.alpha_max_deg"][0] == ["alpha_max_deg", "16 deg", "-90 to 90"]
        assert rows["engine.name"][0] == ["name", "JetCat P160"]
        # derived by hand: AR = 1.47^2 / 0.92 = 2.349, m/S = 20 / 0.92 = 21.74 kg/m^2
        assert "aspect ratio b^2/S = 2.349, wing loading m/S = 21.74 kg/m^2" in out


def test_show_reads_a_model_file_and_warns_about_an_unusual_design(capsys, tmp_path):
    text = (
        SHIPPED["gff14"]
        .read_text("utf-8")
        .replace("Cm_alpha_per_rad = -0.0121", "Cm_alpha_per_rad = 0.05")
    )
    path = tmp_path / "unstable.toml"
    path.write_text(text, "utf-8")
    code, out, err = run(capsys, "aircraft", "show", str(path))
    assert code == 0
    assert err.splitlines() == [
        f"gffsim: warning: {path}: aerodynamics.Cm_alpha_per_rad = 0.05 > 0: statically "
        "unstable in pitch (legitimate for a relaxed-stability fighter; without a control "
        "system it diverges)"
    ]
    cells = _shown_rows(out)["aerodynamics.Cm_alpha_per_rad"][0]
    assert cells == ["Cm_alpha_per_rad", "0.05 1/rad", "-10 to 10"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["show", "f16"], "unknown aircraft 'f16'"),
        (["show", "{bad}"], "bad.toml: mass.mass_kg: 1e+308 is outside the plausible range"),
        (["export", "f16", "--to", "{dir}/x.toml"], "unknown aircraft 'f16': the built-in"),
        (["export", "gff14"], "Missing option '--to'"),
        (["export", "gff14", "--to", "{dir}/x.txt"], "x.txt: a model file must end in .toml"),
        (["export", "gff14", "--to", "{dir}/no/x.toml"], "does not exist"),
        (["export", "gff14", "--to", "/dev/null"], "/dev/null: is not a regular file"),
        (["export", "gff14", "--to", "/dev/null", "--force"], "/dev/null: is not a regular"),
        (["export", "gff14", "--to", "{dir}"], "is a folder"),
        (["export", "gff14", "--to", "/proc/x.toml"], "--to /proc/x.toml: cannot write in /proc"),
        (["export", "gff14", "--to", "{bad}/x.toml"], "bad.toml is not a folder"),
        (["export", "gff14", "--to", "{dir}/" + "x" * 300 + ".toml"], "longer than the 255"),
        (["export", "gff14", "--to", "{dir}/x.toml", "--name", "a\nb"], "--name a\\nb: must be"),
        (["export", "gff14", "--to", "{dir}/x.toml", "--name", ""], "--name : String should"),
    ],
)
def test_bad_requests_are_one_line_exit_2_and_write_nothing(capsys, tmp_path, args, message):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        SHIPPED["gff14"].read_text("utf-8").replace("mass_kg = 20.0", "mass_kg = 1e308"), "utf-8"
    )
    before = sorted(tmp_path.iterdir())
    filled = [a.format(dir=tmp_path, bad=bad) for a in args]
    code, out, err = run(capsys, "aircraft", *filled)
    assert code == 2 and out == ""
    assert len(err.splitlines()) == 1 and message in err, err
    assert sorted(tmp_path.iterdir()) == before


def test_export_copies_the_shipped_text_with_its_comments(capsys, tmp_path):
    target = tmp_path / "my.toml"
    code, out, err = run(capsys, "aircraft", "export", "gff14", "--to", str(target))
    assert code == 0 and err == ""
    assert out.splitlines()[0] == f"wrote {target}"
    shipped = SHIPPED["gff14"].read_text("utf-8")
    written = target.read_text("utf-8")
    first, rest = written.split("\n", 1)
    assert first.startswith("# Exported by `gffsim aircraft export gff14` (gffsim ")
    # the text itself, comments and [sources], not a re-dump; only the name is the copy's own
    # (the file's stem), so that the copy never passes for the built-in
    changed = [
        (a, b) for a, b in zip(shipped.splitlines(), rest.splitlines(), strict=True) if a != b
    ]
    assert changed == [('name = "gff14"', 'name = "my"')]
    assert "# Every value is traced in [sources]." in written
    assert load_aircraft(target) == load_aircraft("gff14").replace(name="my")
    assert stat.S_IMODE(target.stat().st_mode) == 0o644


def test_export_name_renames_only_the_aircraft(capsys, tmp_path):
    target = tmp_path / "mine.toml"
    code, _, _ = run(
        capsys, "aircraft", "export", "gff14", "--to", str(target), "--name", 'my "GFF"'
    )
    assert code == 0
    shipped = SHIPPED["gff14"].read_text("utf-8").splitlines()
    written = target.read_text("utf-8").splitlines()[1:]
    changed = [(a, b) for a, b in zip(shipped, written, strict=True) if a != b]
    assert changed == [('name = "gff14"', 'name = "my \\"GFF\\""')]
    mine = load_aircraft(target)
    assert mine.name == 'my "GFF"'
    assert mine.replace(name="gff14") == load_aircraft("gff14")
    code, out, _ = run(capsys, "aircraft", "show", str(target))
    assert code == 0 and out.startswith('my "GFF": ')


def test_export_keeps_an_existing_file_unless_forced(capsys, tmp_path):
    target = tmp_path / "mine.toml"
    target.write_text("# my own work\n", "utf-8")
    code, out, err = run(capsys, "aircraft", "export", "gff14", "--to", str(target))
    assert code == 2 and out == ""
    assert (
        err.strip() == f"gffsim: error: --to {target}: exists already; give --force to replace it"
    )
    assert target.read_text("utf-8") == "# my own work\n"
    code, _, _ = run(capsys, "aircraft", "export", "gff-concept", "--to", str(target), "--force")
    assert code == 0
    assert load_aircraft(target) == load_aircraft("gff-concept").replace(name="mine")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.toml"]  # no temporary left


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes in a read-only folder")
def test_export_into_a_read_only_folder_fails_before_writing(capsys, tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        code, _, err = run(capsys, "aircraft", "export", "gff14", "--to", str(folder / "x.toml"))
    finally:
        folder.chmod(0o755)
    assert code == 2 and "cannot write" in err and len(err.splitlines()) == 1
    assert list(folder.iterdir()) == []


def test_export_never_writes_over_the_shipped_file(capsys):
    shipped = Path(str(SHIPPED["gff14"]))
    before = shipped.read_bytes()
    code, _, err = run(capsys, "aircraft", "export", "gff14", "--to", str(shipped), "--force")
    assert code == 2 and "would overwrite an input file" in err
    assert shipped.read_bytes() == before


def test_the_exported_file_is_a_starting_point_for_trim(capsys, tmp_path):
    target = tmp_path / "heavy.toml"
    assert (
        run(capsys, "aircraft", "export", "gff14", "--to", str(target), "--name", "heavy")[0] == 0
    )
    target.write_text(
        target.read_text("utf-8").replace("mass_kg = 20.0", "mass_kg = 25.0"), "utf-8"
    )
    code, _, err = run(
        capsys, "trim", "--aircraft", str(target), "--airspeed", "40", "--altitude", "100", "--json"
    )
    assert code == 0 and err == ""
    assert load_aircraft(target).mass_kg == 25.0


def test_show_lists_sensor_tables_and_a_whole_table_source(capsys, tmp_path):
    text = (
        SHIPPED["gff14"]
        .read_text("utf-8")
        .replace(
            "[sources]\n",
            "[sensors.nz]\nnoise_std_g = 0.02\nbias_g = 0.0\nresolution_g = 0.0005\n"
            "rate_hz = 100.0\ndelay_s = 0.005\n\n"
            '[sources]\n"sensors.nz" = "logger data sheet"\n',
        )
    )
    path = tmp_path / "sensed.toml"
    path.write_text(text, "utf-8")
    code, out, err = run(capsys, "aircraft", "show", str(path))
    assert code == 0 and err == ""
    rows = _shown_rows(out)
    assert rows["sensors.nz.rate_hz"] == (
        ["rate_hz", "100 Hz", "0.1 to 1,000"],
        "logger data sheet",
    )
    assert rows["sensors.nz.resolution_g"][0] == ["resolution_g", "0.0005 g", "0 to 20"]


def test_export_without_name_takes_the_file_stem_or_asks_for_one(capsys, tmp_path):
    code, _, _ = run(capsys, "aircraft", "export", "gff14", "--to", str(tmp_path / "club-jet.toml"))
    assert code == 0 and load_aircraft(tmp_path / "club-jet.toml").name == "club-jet"
    long_stem = "x" * 100  # names are at most 80 characters
    code, out, err = run(
        capsys, "aircraft", "export", "gff14", "--to", str(tmp_path / f"{long_stem}.toml")
    )
    assert code == 2 and out == "" and len(err.splitlines()) == 1
    assert "its name cannot be the aircraft's name" in err and "give --name" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["club-jet.toml"]


def _tables_file(path: Path) -> dict:
    """gff14 with a 17-alpha C_L table, a 17 x 5 C_m(alpha, elevator) table and a 9-point
    elevator calibration, written to ``path``; returns the file's TOML tables."""
    alpha_deg = [-5.0 + 1.5 * k for k in range(17)]  # -5 to 19 deg
    lift = [round(-0.01 + 0.05 * a - 0.0012 * a * a, 6) for a in alpha_deg]
    elevator_deg = [-25.0, -12.5, 0.0, 12.5, 25.0]
    moment = [[round(0.0424 - 0.0002 * a - 0.005 * e, 6) for e in elevator_deg] for a in alpha_deg]
    pwm = [1100.0 + 100.0 * k for k in range(9)]
    deflection = [-25.0 + 6.25 * k for k in range(9)]
    text = (
        SHIPPED["gff14"]
        .read_text("utf-8")
        .replace("pwm_us = [1100.0, 1500.0, 1900.0]", f"pwm_us = {pwm}")
        .replace("deflection_deg = [-25.0, 0.0, 25.0]", f"deflection_deg = {deflection}")
        .replace(
            "[sources]\n",
            f"[aerodynamics.tables]\nalpha_deg = {alpha_deg}\nCL = {lift}\n"
            f"elevator_deg = {elevator_deg}\nCm_elevator = {moment}\n\n[sources]\n",
        )
    )
    path.write_text(text, "utf-8")
    return tomllib.loads(text)


def test_show_keeps_every_field_name_of_a_tables_file_readable_at_80_columns(
    capsys, tmp_path, monkeypatch
):
    monkeypatch.setenv("COLUMNS", "80")
    data = _tables_file(tmp_path / "tabled.toml")
    code, out, err = run(capsys, "aircraft", "show", str(tmp_path / "tabled.toml"))
    assert code == 0 and err == ""
    lines = out.splitlines()
    assert max(len(line.rstrip()) for line in lines) <= 80
    names = {line.split()[0] for line in lines if line and not line.startswith(" ")}
    for dotted in _file_values(data):  # every field name whole, at the start of its line
        table, key = dotted.rsplit(".", 1)
        assert key in names and f"[{table}]" in names, dotted
    rows = {}
    for line in lines:
        cells = re.split(r"\s{2,}", line.strip())
        if not line.startswith(" ") and len(cells) >= 2:
            rows.setdefault(cells[0], cells[1])
    # the summaries, read off the lists written above: count, lowest and highest, unit
    assert rows["alpha_deg"] == "17 values, -5 to 19 deg"
    # C_L = -0.01 + 0.05 a - 0.0012 a^2 rises up to a = 20.8 deg: -0.29 at -5, 0.5068 at 19
    assert rows["CL"] == "17 values, -0.29 to 0.507"
    assert rows["elevator_deg"] == "5 values, -25 to 25 deg"  # over 20 characters
    # C_m falls with alpha and elevator: (-5, -25 deg) 0.0424 + 0.001 + 0.125 = 0.1684,
    # (19, +25 deg) 0.0424 - 0.0038 - 0.125 = -0.0864
    assert rows["Cm_elevator"] == "17 rows x 5, -0.0864 to 0.168"
    assert rows["pwm_us"] == "9 values, 1100 to 1900 us"
    assert rows["deflection_deg"] == "9 values, -25 to 25 deg"
