"""``gffsim tunnel``: blockage and reduce, through the main command line (exit codes, files).

Everything goes through :func:`gffsim.cli.main`, as the console script does: a broken
registration of the ``tunnel`` group fails these tests.
"""

from __future__ import annotations

import contextlib
import csv
import hashlib
import io
import json
import math
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from gffsim.aircraft.files import load_aircraft
from gffsim.cli import main
from gffsim.windtunnel import paper_section

ROOT = Path(__file__).resolve().parents[2]
SAMPLE = ROOT / "src/gffsim/windtunnel/data/gff38_sample.csv"


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def test_the_tunnel_group_is_registered_in_the_main_command_line(capsys):
    code, out, _ = run(capsys, "tunnel", "--help")
    assert code == 0 and "blockage" in out and "reduce" in out
    code, out, _ = run(capsys, "--help")
    assert code == 0 and "tunnel" in out


def test_blockage_json_prints_the_papers_four_numbers(capsys):
    code, out, err = run(capsys, "tunnel", "blockage", "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert set(data) == {
        "wing_solid_blockage",
        "body_solid_blockage",
        "total_blockage",
        "dynamic_pressure_factor",
    }
    # COB-2021-1010 eqs 4, 6, 7, 8
    assert f"{data['wing_solid_blockage']:.2e}" == "7.91e-05"
    assert f"{data['body_solid_blockage']:.2e}" == "7.47e-04"
    assert f"{data['total_blockage']:.2e}" == "8.26e-04"
    assert f"{data['dynamic_pressure_factor']:.6f}" == "1.001652"


def test_blockage_table_and_a_model_file(capsys, tmp_path):
    text = (ROOT / "src/gffsim/windtunnel/library/gff38.toml").read_text()
    model = tmp_path / "m.toml"
    model.write_text(text.replace("body_volume_m3 = 0.00137", "body_volume_m3 = 0.00274"))
    code, out, _ = run(capsys, "tunnel", "blockage", "--model", model, "--json")
    assert code == 0
    assert json.loads(out)["body_solid_blockage"] == pytest.approx(2 * 7.4699e-4, rel=1e-4)
    code, out, _ = run(capsys, "tunnel", "blockage")
    assert code == 0 and "1.001652" in out and "7.906e-05" in out


def _png_pixels(path):
    from matplotlib.image import imread

    return imread(path)


def test_reduce_the_shipped_example(capsys, tmp_path):
    out_csv, png = tmp_path / "c.csv", tmp_path / "f.png"
    code, out, err = run(capsys, "tunnel", "reduce", "--json", "--out", out_csv, "--plot", png)
    assert code == 0, err
    data = json.loads(out)
    assert data["runs"] == ["1", "2", "3"] and data["points"] == 51
    # no repeatability is stated (ITA's is not published): three runs are pooled
    assert data["repeatability"]["offset_runs"] == [] and data["fit"]["runs"] == ["1", "2", "3"]
    assert "estimated from the runs" in data["repeatability_source"]
    low, high = data["fit"]["CL_alpha_ci95_per_rad"]
    assert low < 2.8648 < high  # the generator's free-air slope
    assert data["solid_blockage"]["total_blockage"] == pytest.approx(8.2605e-4, rel=1e-4)
    assert data["files"] == {"coefficients": str(out_csv), "plot": str(png)}
    assert data["warnings"] == []
    # the CSV holds the corrected points: a second fit of its columns, run by run, gives the
    # per-run slopes the summary prints
    rows = list(csv.DictReader(out_csv.open()))
    assert len(rows) == 51 and {"CL", "CD", "Cm", "wake_buoyancy_CD"} <= set(rows[0])
    for name, summary in data["per_run"].items():
        own = [r for r in rows if r["run"] == name]
        alpha = np.radians([float(r["alpha_deg"]) for r in own])
        cl = np.array([float(r["CL"]) for r in own])
        linear = np.degrees(alpha) <= summary["alpha_linear_max_deg"] + 1e-9
        slope = np.polyfit(alpha[linear], cl[linear], 1)[0]
        assert slope == pytest.approx(summary["CL_alpha_per_rad"], rel=1e-6)
    # the PNG is the two-panel figure (7 x 6.4 in at 120 dpi), not an empty canvas
    pixels = _png_pixels(png)
    assert pixels.shape[:2] == (768, 840)
    assert float(np.std(pixels[..., :3])) > 0.05


def test_the_same_data_give_the_same_answer_whichever_way_they_are_named(capsys, tmp_path):
    # without RAW.csv the shipped sample is used; given by name (a copy) it must not differ
    copy = tmp_path / "sample.csv"
    copy.write_bytes(SAMPLE.read_bytes())
    code, out, _ = run(capsys, "tunnel", "reduce", "--json")
    shipped = json.loads(out)
    code_named, out, _ = run(capsys, "tunnel", "reduce", copy, "--json")
    named = json.loads(out)
    assert code == code_named == 0
    for key in ("fit", "pooled_fit", "per_run", "repeatability", "polar", "pitch"):
        assert shipped[key] == named[key], key
    assert shipped["fit"]["CL0"] == named["fit"]["CL0"]
    # the text output too, apart from the file name on its first line
    _, text_shipped, _ = run(capsys, "tunnel", "reduce")
    _, text_named, _ = run(capsys, "tunnel", "reduce", copy)
    assert text_shipped.splitlines()[1:] == text_named.splitlines()[1:]
    assert "repeatability used: run-to-run scatter estimated from the runs" in text_named


def test_offset_scores_agree_with_the_flags_in_the_output(capsys):
    code, out, _ = run(capsys, "tunnel", "reduce", "--json", "--run-to-run-std", "0")
    assert code == 0
    rep = json.loads(out)["repeatability"]
    assert rep["offset_runs"] == ["3"]
    for name, score in rep["offset_score"].items():
        above = score > rep["offset_limit_of_run"][name]
        assert above == (name in rep["offset_runs"]), name
    _, text, _ = run(capsys, "tunnel", "reduce", "--run-to-run-std", "0")
    assert "repeatability used: run-to-run standard deviation 0 in C_L, stated" in text
    line = next(x for x in text.splitlines() if "offset scores" in x)
    assert "run 3 18.8 (limit 2.75, offset)" in line and "run 1 1.56 (limit 2.75)" in line


def test_a_synthetic_test_with_a_known_offset_run(capsys, tmp_path):
    # five runs of a straight lift curve C_L = 0.05 + 0.08 alpha_deg (wind axes, no tare, no
    # walls), run 4 shifted by +0.03 in C_L, small noise: found from the runs' own scatter
    rng = np.random.default_rng(7)
    lines = ["run,alpha_deg,dynamic_pressure_Pa,density_kgpm3,lift_N,drag_N"]
    q_s = 800.0 * 0.06834
    for run_id in "12345":
        for a in range(0, 9):
            cl = 0.05 + 0.08 * a + (0.03 if run_id == "4" else 0.0) + rng.normal(0, 0.002)
            lines.append(f"{run_id},{a},800,1.2,{cl * q_s:.5f},{0.03 * q_s:.5f}")
    raw = tmp_path / "five.csv"
    raw.write_text("\n".join(lines) + "\n")
    walls = ["--no-solid-blockage", "--no-wake-blockage", "--no-upwash", "--no-buoyancy"]
    code, out, err = run(
        capsys, "tunnel", "reduce", raw, "--json", "--no-streamline-curvature", *walls
    )
    assert code == 0, err
    data = json.loads(out)
    assert data["repeatability"]["offset_runs"] == ["4"]
    assert data["repeatability"]["offset_of_run"]["4"] == pytest.approx(0.03, abs=0.004)
    assert data["fit"]["runs"] == ["1", "2", "3", "5"]
    assert data["fit"]["CL_alpha_per_rad"] == pytest.approx(0.08 * 180 / np.pi, rel=0.01)


def test_switching_a_correction_off(capsys, tmp_path):
    code, out, _ = run(capsys, "tunnel", "reduce", "--json", "--no-wake-blockage", "--no-upwash")
    assert code == 0
    data = json.loads(out)
    assert data["corrections"]["wake-blockage"] is False and data["corrections"]["upwash"] is False
    assert "upwash" not in data["correction_sizes"]
    assert "wake-blockage" not in data["correction_sizes"]


def test_update_aircraft_writes_a_new_file_and_never_overwrites(capsys, tmp_path):
    target = tmp_path / "gff14_tunnel.toml"
    code, out, err = run(
        capsys, "tunnel", "reduce", "--json", "--update-aircraft", "gff14", "--to", target
    )
    assert code == 0, err
    fit = json.loads(out)["fit"]
    new, old = load_aircraft(target), load_aircraft("gff14")
    assert new.aero.cl0 == pytest.approx(fit["CL0"], rel=1e-12)
    assert new.aero.cl_alpha_per_rad == pytest.approx(fit["CL_alpha_per_rad"], rel=1e-12)
    assert new.aero.cm_q_per_rad == old.aero.cm_q_per_rad  # everything else is kept
    # its own name (the file's stem), not the built-in's
    assert new.name == "gff14_tunnel" != old.name
    text = target.read_text()
    assert text.startswith(
        "# gff14_tunnel: gff14 with C_L, C_D, C_m tables and CL0, CL_alpha, CD0, e, Cm0, "
        "Cm_alpha from wind-tunnel data"
    )
    assert "Reynolds number on the mean chord: test 4.1e+05" in text and "flight 1.7e+06" in text
    # the raw data by name and SHA-256, never by an absolute (site-packages) path
    digest = hashlib.sha256(SAMPLE.read_bytes()).hexdigest()
    assert f"gff38_sample.csv (the SYNTHETIC sample shipped with gffsim), SHA-256 {digest}" in text
    assert str(SAMPLE.parent) not in text and str(ROOT) not in text
    sources = tomllib.loads(text)["sources"]
    assert "wind tunnel" in sources["aerodynamics.CL_alpha_per_rad"]
    assert digest in sources["aerodynamics.CL0"]
    before = text
    code, _, err = run(capsys, "tunnel", "reduce", "--update-aircraft", "gff14", "--to", target)
    assert code == 2 and "never overwrites" in err and target.read_text() == before


def test_update_aircraft_name_option_and_a_users_model_file(capsys, tmp_path):
    base = tmp_path / "my_gff.toml"
    code, _, err = run(capsys, "aircraft", "export", "gff14", "--to", base)
    assert code == 0, err
    raw = tmp_path / "runs.csv"
    raw.write_bytes(SAMPLE.read_bytes())
    target = tmp_path / "out.toml"
    code, _, err = run(
        capsys,
        "tunnel",
        "reduce",
        raw,
        "--update-aircraft",
        base,
        "--to",
        target,
        "--name",
        "gff14-ita-2021",
    )
    assert code == 0, err
    text = target.read_text()
    assert load_aircraft(target).name == "gff14-ita-2021"
    assert "Base aircraft: model file my_gff.toml." in text
    assert f"runs.csv, SHA-256 {hashlib.sha256(raw.read_bytes()).hexdigest()}" in text
    assert str(tmp_path) not in text
    # the base aircraft's own name is refused, before any work
    code, _, err = run(
        capsys, "tunnel", "reduce", "--update-aircraft", "gff14", "--to", tmp_path / "gff14.toml"
    )
    assert code == 2 and "the base aircraft's own name" in err
    assert not (tmp_path / "gff14.toml").exists()
    # a name the model file cannot hold is refused up front, by the option that gave it
    long_stem = tmp_path / ("x" * 100 + ".toml")
    code, _, err = run(capsys, "tunnel", "reduce", "--update-aircraft", "gff14", "--to", long_stem)
    assert code == 2 and "--to (its file name)" in err and "at most 80 characters" in err
    code, _, err = run(
        capsys,
        "tunnel",
        "reduce",
        "--update-aircraft",
        "gff14",
        "--to",
        tmp_path / "n.toml",
        "--name",
        "a\nb",
    )
    assert code == 2 and "--name 'a\\nb': aircraft.name: must be one line" in err
    assert err.count("\n") == 1


def test_a_bad_model_file_for_update_aircraft_is_blamed_by_name(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[aircraft]\nname = "x"\n')
    out_csv = tmp_path / "c.csv"
    code, out, err = run(
        capsys,
        "tunnel",
        "reduce",
        "--out",
        out_csv,
        "--update-aircraft",
        bad,
        "--to",
        tmp_path / "new.toml",
    )
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "bad.toml" in err and "gff38_sample" not in err
    assert not out_csv.exists() and not (tmp_path / "new.toml").exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--update-aircraft", "gff14"], "--update-aircraft and --to go together"),
        (["--tunnel", "nowhere"], "unknown tunnel 'nowhere'"),
        (["--wake-model", "panel"], "Invalid value for '--wake-model'"),
        (["--run-to-run-std", "nan"], "'--run-to-run-std': nan is not a finite number"),
        (["--run-to-run-std", "1e308"], "'--run-to-run-std': 1e+308 is not in the range"),
        (["--run-to-run-std", "-1e-300"], "'--run-to-run-std'"),
        (["--linear-tolerance", "inf"], "'--linear-tolerance': inf is not a finite number"),
        (["--linear-false-alarm", "nan"], "'--linear-false-alarm': nan is not a finite number"),
        (["--flight-airspeed", "1e308"], "'--flight-airspeed'"),
        (["--name", "x"], "--name names the new aircraft of --to"),
    ],
)
def test_bad_options_give_one_line_and_exit_2(capsys, args, message):
    code, out, err = run(capsys, "tunnel", "reduce", *args)
    assert code == 2 and out == ""
    assert message in err and err.count("\n") == 1


def test_bad_raw_file_and_output_over_the_input(capsys, tmp_path):
    raw = tmp_path / "raw.csv"
    raw.write_text("run,alpha_deg,airspeed_mps,lift_N,drag_N\n1,0,30,1,x\n")
    code, _, err = run(capsys, "tunnel", "reduce", raw)
    assert code == 2 and "row 2, column drag_N: 'x' is not a number" in err
    code, _, err = run(capsys, "tunnel", "reduce", raw, "--out", raw)
    assert code == 2 and "would overwrite an input file" in err


def test_paper_section_writes_fig6_and_the_blockage_table(tmp_path):
    text, files = paper_section(tmp_path)
    assert files == {"fig6": tmp_path / "fig6_lift_curve.png"}
    pixels = _png_pixels(files["fig6"])
    assert pixels.shape[:2] == (768, 840) and float(np.std(pixels[..., :3])) > 0.05
    assert text.startswith("## Wind tunnel")
    # the exact table rows: the paper's column and gffsim's, eqs 4, 6, 7 and 8
    assert "| eq | quantity | paper | gffsim |" in text
    assert "| 4 | wing solid blockage eps_sb,W | 7.91e-5 | 7.91e-5 |" in text
    assert "| 6 | body solid blockage eps_sb,B | 7.47e-4 | 7.47e-4 |" in text
    assert "| 7 | total solid blockage eps_t | 8.26e-4 | 8.26e-4 |" in text
    assert "| 8 | q_c / q_u | 1.001652 | 1.001652 |" in text
    assert "](fig6_lift_curve.png)" in text and "SYNTHETIC" in text
    # one lift curve: the fit reported is the one `gffsim tunnel reduce` gives, once
    assert text.count("CL0 = ") == 2  # the fit, and the paper's Table 2
    assert "runs 1, 2, 3: CL0 = -0.0028" in text and "so no run is left out" in text
    assert "Repeatability used: run-to-run scatter estimated from the runs" in text
    # the F-test and the offset test are reconciled in words, with what a stated value does
    assert "The runs do differ significantly (p = 2.3e-17): with no stated repeatability" in text
    assert text.count("left out") == 1  # said once, not twice in one paragraph
    assert "`--run-to-run-std`" in text and "leaves out run 3" in text
    # no command that fails for an installed user, and the generator is said to be in the
    # source repository (pip does not install scripts/)
    assert "gives the same numbers whatever the copy is called or where it lies" in text
    assert f"gffsim tunnel reduce {SAMPLE.name}" not in text
    assert "scripts/make_tunnel_sample.py in the gffsim source repository" in text
    for word in ("seed", "reading notes", "issue guide", "pinned"):
        assert word not in text.lower()


def test_sample_generator_reproduces_the_shipped_file(tmp_path):
    out = tmp_path / "sample.csv"
    subprocess.run(
        [sys.executable, str(ROOT / "scripts/make_tunnel_sample.py"), str(out)],
        check=True,
        capture_output=True,
    )
    shipped = ROOT / "src/gffsim/windtunnel/data/gff38_sample.csv"
    assert out.read_text() == shipped.read_text()
    assert out.read_text().startswith("# SYNTHETIC DATA - NOT MEASURED")


EMPTY_P = """run,kind,tare,alpha_deg,airspeed_mps,static_pressure_Pa,temperature_K,normal_N,axial_N
t,tare,,-2,0,94500,298,-14.7,-0.5
t,tare,,18,0,94500,298,-14.0,4.5
1,run,t,0,40,94500,298,-14.0,1.9
1,run,t,2,40,94500,298,-7.0,1.5
1,run,t,4,40,,298,0.4,2.0
1,run,t,6,40,94500,298,7.0,2.6
1,run,t,8,40,94500,298,14.0,3.4
"""


@pytest.mark.parametrize(
    "extra",
    [
        ["--json"],
        ["--json", "--wake-model", "attached", "--no-streamline-curvature"],
        ["--update-aircraft", "gff14", "--to", "NEW"],
    ],
)
def test_an_empty_air_cell_is_one_line_exit_2_and_writes_nothing(capsys, tmp_path, extra):
    raw = tmp_path / "empty_p.csv"
    raw.write_text(EMPTY_P)
    extra = [str(tmp_path / "new.toml") if a == "NEW" else a for a in extra]
    code, out, err = run(capsys, "tunnel", "reduce", raw, "--out", tmp_path / "o.csv", *extra)
    assert code == 2 and out == ""
    assert err == f"gffsim: error: {raw}: row 6, column static_pressure_Pa: empty\n"  # line 6
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty_p.csv"]


def test_outputs_are_checked_before_any_file_is_written(capsys, tmp_path):
    exists = tmp_path / "exists.toml"
    exists.write_text("")
    out_csv = tmp_path / "o.csv"
    args = ("tunnel", "reduce", "--out", out_csv, "--update-aircraft", "gff14", "--to", exists)
    code, _, err = run(capsys, *args)
    assert code == 2 and "exists already" in err and not out_csv.exists()
    code, _, err = run(capsys, "tunnel", "reduce", "--out", out_csv, "--plot", tmp_path / "f.xyz")
    assert code == 2 and err.count("\n") == 1
    assert "--plot" in err and "unknown figure format '.xyz'" in err and ".png" in err
    assert not out_csv.exists() and exists.read_text() == ""


def test_json_output_is_strict_and_the_run_to_run_option_changes_the_fit(capsys, tmp_path):
    code, out, _ = run(capsys, "tunnel", "reduce", "--json", "--run-to-run-std", "0.02")
    assert code == 0
    data = json.loads(out, parse_constant=lambda name: pytest.fail(f"{name} in the JSON"))
    # a stated repeatability as large as run 3's offset: nothing is flagged, all runs pooled
    assert data["repeatability"]["offset_runs"] == [] and data["fit"]["runs"] == ["1", "2", "3"]
    assert data["fit"]["interval_basis"] == "stated run-to-run standard deviation 0.02 in C_L"
    code, out, _ = run(capsys, "tunnel", "reduce", SAMPLE, "--json")
    data = json.loads(out)
    assert data["repeatability"]["offset_runs"] == []  # three runs cannot single one out
    # t(0.995, 1) = 63.657 (tables): each run against the scatter of the two others
    assert data["repeatability"]["offset_limit"] == pytest.approx(63.657, abs=1e-3)
    assert data["fit"]["CL0_dof"] == 2


def test_runs_that_differ_with_none_left_out_are_explained(capsys):
    # the sample's run 3 sits +0.02 higher (its header says so); with no stated repeatability
    # the F-test says the runs differ while the offset test (limit 63.7) leaves none out
    code, out, err = run(capsys, "tunnel", "reduce")
    assert code == 0, err
    assert "(runs differ: p = 2.3e-17); offset runs left out: none" in out
    notes = [line for line in out.splitlines() if line.startswith("  note: ")]
    assert len(notes) == 1
    note = notes[0]
    assert "The runs differ significantly (p = 2.3e-17), yet none is left out" in note
    assert "estimated from these same 3 runs, so no single run can stand out" in note
    assert "--run-to-run-std" in note and "run_to_run_std_CL" in note
    # and what a stated value would do: the threshold is checked against the decision itself
    code, out, _ = run(capsys, "tunnel", "reduce", "--json")
    rep = json.loads(out)["repeatability"]
    assert rep["note"] == note.removeprefix("  note: ")
    threshold = rep["offset_threshold_std"]
    assert rep["offset_threshold_run"] == "3" and 0.003 < threshold < 0.02
    assert f"any value below {threshold:.2g} in C_L leaves out run 3" in note
    code, out, _ = run(
        capsys, "tunnel", "reduce", "--json", "--run-to-run-std", f"{threshold * 0.99:.6f}"
    )
    assert json.loads(out)["repeatability"]["offset_runs"] == ["3"]
    assert json.loads(out)["repeatability"]["note"] == ""
    code, out, _ = run(
        capsys, "tunnel", "reduce", "--json", "--run-to-run-std", f"{threshold * 1.01:.6f}"
    )
    assert json.loads(out)["repeatability"]["offset_runs"] == []


def test_a_tunnel_file_states_the_facility_repeatability(capsys, tmp_path):
    text = (ROOT / "src/gffsim/windtunnel/library/ita-tunnel.toml").read_text()
    tunnel = tmp_path / "ita-known.toml"
    tunnel.write_text(
        text.replace('circuit = "open"\n', 'circuit = "open"\nrun_to_run_std_CL = 0.003\n')
        + '"tunnel.run_to_run_std_CL" = "check-standard model, 2020 campaign"\n'
    )
    code, out, err = run(capsys, "tunnel", "reduce", "--tunnel", tunnel, "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["repeatability"]["run_to_run_std"] == 0.003
    assert data["repeatability_source"] == (
        "run-to-run standard deviation 0.003 in C_L, from tunnel 'ita-tunnel' "
        "(check-standard model, 2020 campaign)"
    )
    # 0.019 / sqrt(0.003^2 (1 + 1/2) + within) ~ 4.8 > t(0.995, 45) = 2.69: run 3 is offset
    assert data["repeatability"]["offset_runs"] == ["3"]
    # --run-to-run-std overrides the tunnel's value
    code, out, _ = run(
        capsys, "tunnel", "reduce", "--tunnel", tunnel, "--json", "--run-to-run-std", "0.02"
    )
    assert json.loads(out)["repeatability"]["offset_runs"] == []


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("width_m = 1.28", "width_m = 1e308", "tunnel.width_m: 1e+308 is outside the plausible"),
        ("width_m = 1.28", "width_m = 1e-300", "tunnel.width_m: 1e-300 is outside the plausible"),
        ("height_m = 1.0", "height_m = 1e308", "tunnel.height_m: 1e+308 is outside the plaus"),
    ],
)
def test_extreme_tunnel_fields_give_one_line_naming_file_field_and_range(
    capsys, tmp_path, field, value, message
):
    text = (ROOT / "src/gffsim/windtunnel/library/ita-tunnel.toml").read_text()
    tunnel = tmp_path / "t.toml"
    tunnel.write_text(text.replace(field, value))
    for command in (["reduce"], ["blockage"]):
        code, out, err = run(capsys, "tunnel", *command, "--tunnel", tunnel)
        assert code == 2 and out == "" and err.count("\n") == 1
        assert str(tunnel) in err and message in err and "0.05 to 50 m" in err


def test_hostile_raw_files_are_one_line_exit_2(capsys, tmp_path):
    latin = tmp_path / "latin.csv"
    latin.write_bytes(b"run,alpha_deg,airspeed_mps,lift_N,drag_N\n1,0,40,1,\xe9\n")
    code, _, err = run(capsys, "tunnel", "reduce", latin)
    assert code == 2 and "latin.csv: line 2: byte 0xe9 is not UTF-8" in err
    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    code, _, err = run(capsys, "tunnel", "reduce", fifo)  # refused, not read: no hang
    assert code == 2 and "fifo.csv: is not a regular file" in err and err.count("\n") == 1


def test_outputs_go_all_or_none_and_never_over_a_device(capsys, tmp_path):
    out_csv, png = tmp_path / "c.csv", tmp_path / "f.png"
    code, _, err = run(capsys, "tunnel", "reduce", "--out", out_csv, "--plot", "/dev/full")
    assert code == 2 and "not a regular file" in err and not out_csv.exists()
    # a parent that is a file, a name longer than the file system takes: refused up front
    parent_file = tmp_path / "a_file"
    parent_file.write_text("")
    for bad in (parent_file / "f.png", tmp_path / ("x" * 300 + ".png")):
        code, _, err = run(capsys, "tunnel", "reduce", "--out", out_csv, "--plot", bad)
        assert code == 2 and "--plot" in err and err.count("\n") == 1 and not out_csv.exists()
    code, out, err = run(
        capsys,
        "tunnel",
        "reduce",
        "--out",
        out_csv,
        "--plot",
        png,
        "--update-aircraft",
        "gff14",
        "--to",
        tmp_path / "n.toml",
    )
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file", "c.csv", "f.png", "n.toml"]
    assert out.rstrip().splitlines()[-3:] == [
        f"wrote {out_csv}  (coefficients)",
        f"wrote {png}  (plot)",
        f"wrote {tmp_path / 'n.toml'}  (aircraft)",
    ]


def test_a_model_without_a_moment_reference_warns_in_one_line(capsys, tmp_path):
    text = (ROOT / "src/gffsim/windtunnel/library/gff38.toml").read_text()
    lines = [x for x in text.splitlines() if "reference_x_over_chord" not in x]
    model = tmp_path / "m.toml"
    model.write_text("\n".join(lines) + "\n")
    code, _, err = run(capsys, "tunnel", "reduce", "--model", model)
    assert code == 0
    assert err == (
        "gffsim: warning: model 'gff38' gives no balance.reference_x_over_chord: the "
        "streamline-curvature moment is taken about the quarter chord\n"
    )


def _rows(path):
    with open(path, newline="") as handle:
        return [
            {k: float(v) if k != "run" else v for k, v in r.items()} for r in csv.DictReader(handle)
        ]


@pytest.fixture(scope="module")
def tunnel_gff14(tmp_path_factory):
    """`reduce --out --json --update-aircraft gff14 --to`: CSV rows, the JSON, the model file."""
    folder = tmp_path_factory.mktemp("tables")
    coefficients, target = folder / "c.csv", folder / "gff14_tunnel.toml"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        code = main(
            [
                "tunnel", "reduce", "--json", "--out", str(coefficients),
                "--update-aircraft", "gff14", "--to", str(target),
            ]
        )  # fmt: skip
    assert code == 0
    return _rows(coefficients), json.loads(printed.getvalue()), target


def test_update_aircraft_tables_are_the_hand_averages_of_the_coefficient_rows(capsys, tunnel_gff14):
    rows, summary, target = tunnel_gff14
    tables = load_aircraft(target).aero_tables
    assert tables is not None and tables.elevator_rad is None
    alpha = np.degrees(tables.alpha_rad)
    assert alpha.size == 17 and np.all(np.diff(alpha) > 0)
    # by hand: the rows of runs 1, 2 and 3 at one tunnel setting, averaged
    for setting, knot in ((0.0, 0), (8.0, 8), (15.0, 15), (16.0, 16)):
        same = [r for r in rows if r["uncorrected_alpha_deg"] == setting]
        assert sorted(r["run"] for r in same) == ["1", "2", "3"]
        # (the CSV holds 10 significant digits)
        assert alpha[knot] == pytest.approx(sum(r["alpha_deg"] for r in same) / 3, abs=1e-8)
        for name, table in (
            ("CL", tables.lift),
            ("CD", tables.drag),
            ("Cm", tables.pitching_moment),
        ):
            assert table[knot] == pytest.approx(sum(r[name] for r in same) / 3, abs=1e-10)
    # post-stall: the lift falls after its maximum at 15 deg, which is the model's C_L,max
    assert int(np.argmax(tables.lift)) == 15 and tables.lift[16] < tables.lift[15]
    from gffsim.aero import max_lift

    same = [r for r in rows if r["uncorrected_alpha_deg"] == 15.0]
    cl_max, alpha_max = max_lift(load_aircraft(target))
    assert cl_max == pytest.approx(sum(r["CL"] for r in same) / 3, abs=1e-10)
    assert math.degrees(alpha_max) == pytest.approx(sum(r["alpha_deg"] for r in same) / 3, abs=1e-8)
    # the JSON summary says the same
    aircraft = summary["aircraft"]
    assert aircraft["tables"] == ["CL", "CD", "Cm"] and aircraft["table_points"] == 17
    assert (aircraft["CL_max"], aircraft["alpha_CL_max_deg"]) == (cl_max, math.degrees(alpha_max))
    # the range flown is the tables'
    new = load_aircraft(target)
    assert (new.alpha_min_rad, new.alpha_max_rad) == (tables.alpha_rad[0], tables.alpha_rad[-1])


def test_update_aircraft_tables_equal_the_reduced_curves(tunnel_gff14):
    from gffsim.windtunnel.aerotables import tunnel_aero_model
    from gffsim.windtunnel.pipeline import reduce_file

    _, _, target = tunnel_gff14
    new = load_aircraft(target)
    result = reduce_file()
    model = tunnel_aero_model(result.reduced, result.analysis, new.aspect_ratio)
    t = new.aero_tables
    np.testing.assert_allclose(t.alpha_rad, model.alpha_rad, rtol=1e-13, atol=1e-16)
    for written, reduced in ((t.lift, model.lift), (t.drag, model.drag)):
        np.testing.assert_array_equal(written, reduced)
    np.testing.assert_array_equal(t.pitching_moment, model.pitching_moment)
    assert new.aero.cd0 == model.cd0.value and new.aero.cm0 == model.cm0.value


def test_update_aircraft_polar_and_moment_are_hand_least_squares(tunnel_gff14):
    rows, summary, target = tunnel_gff14
    new, text = load_aircraft(target), target.read_text()
    # the points of the lift-curve fit: every run (none is offset) up to the linear range's end
    # (the lowest of the runs' ends in corrected alpha, which leaves out runs 2 and 3 at 11 deg)
    assert summary["fit"]["runs"] == ["1", "2", "3"]
    linear_deg = summary["alpha_linear_max_deg"]
    chosen = [r for r in rows if r["alpha_deg"] <= linear_deg + 1e-7]
    assert len(chosen) == 34
    cl = np.array([r["CL"] for r in chosen])
    k, cd0 = np.polyfit(cl**2, [r["CD"] for r in chosen], 1)
    assert new.aero.cd0 == pytest.approx(cd0, rel=1e-6)
    aspect_ratio = 1.47**2 / 0.92  # gff14's b^2 / S
    assert new.aero.oswald_efficiency == pytest.approx(1 / (np.pi * aspect_ratio * k), rel=1e-6)
    # the aircraft flies the tunnel's induced drag: k = 1 / (pi e A) is kept
    assert new.induced_drag_factor == pytest.approx(k, rel=1e-6)
    slope, intercept = np.polyfit(
        np.radians([r["alpha_deg"] for r in chosen]), [r["Cm"] for r in chosen], 1
    )
    assert new.aero.cm_alpha_per_rad == pytest.approx(slope, rel=1e-6)
    assert new.aero.cm0 == pytest.approx(intercept, rel=1e-6)
    sources = tomllib.loads(text)["sources"]
    for field in ("CD0", "oswald_efficiency", "Cm0", "Cm_alpha_per_rad"):
        assert "wind tunnel: gff38_sample.csv" in sources[f"aerodynamics.{field}"]
        assert "95 % CI" in sources[f"aerodynamics.{field}"]
    for field in ("alpha_deg", "CL", "CD", "Cm"):
        assert "averaged" in sources[f"aerodynamics.tables.{field}"]
    cg = "taken as the aircraft's centre of gravity"
    assert cg in sources["aerodynamics.tables.Cm"] and cg in text.split("\n\n")[0]
    assert "0.25 of the mean chord" in sources["aerodynamics.Cm_alpha_per_rad"]
    assert "C_L,max 0.6220 at 15.25 deg" in sources["aerodynamics.tables.CL"]


def test_update_aircraft_round_trip_through_trim(capsys, tunnel_gff14):
    from scipy.interpolate import PchipInterpolator

    _, _, target = tunnel_gff14
    new = load_aircraft(target)
    t = new.aero_tables
    lift = PchipInterpolator(t.alpha_rad, t.lift)
    moment = PchipInterpolator(t.alpha_rad, t.pitching_moment)
    altitude = 100.0
    # ISA troposphere by hand: rho = 1.225 (1 - 0.0065 h / 288.15)^4.2559 (4 digits: 2e-7)
    rho = 1.225 * (1.0 - 0.0065 * altitude / 288.15) ** 4.2559
    weight = 20.0 * 9.80665
    for airspeed in (40.0, 30.0):
        code, out, err = run(
            capsys, "trim", "--aircraft", target, "--airspeed", airspeed, "--altitude", altitude,
            "--json",
        )  # fmt: skip
        assert code == 0, err
        trim = json.loads(out)
        a, thrust = trim["alpha_rad"], trim["thrust_N"]
        # level flight: L + T sin(alpha) = W (eq 10 with the erratum's sign), on the table's C_L
        q_s = 0.5 * rho * airspeed**2 * 0.92
        assert float(lift(a)) * q_s + thrust * math.sin(a) == pytest.approx(weight, rel=1e-6)
        # pitch: the table's C_m plus the linear elevator term is zero (thrust on the c.g.)
        elevator = -float(moment(a)) / -0.3
        assert trim["elevator_rad"] == pytest.approx(elevator, abs=1e-12)
    # the slow end is the table's C_L,max: 1 / V^2 scales the C_L needed
    cl_max = float(np.max(t.lift))
    slowest = math.sqrt(weight / (0.5 * rho * 0.92 * cl_max))
    code, out, err = run(
        capsys, "trim", "--aircraft", target, "--airspeed", 1.05 * slowest, "--altitude", altitude,
        "--json",
    )  # fmt: skip
    assert code == 0, err
    assert json.loads(out)["alpha_rad"] < float(t.alpha_rad[int(np.argmax(t.lift))])
    code, _, err = run(
        capsys, "trim", "--aircraft", target, "--airspeed", 0.95 * slowest, "--altitude", altitude
    )
    assert code == 1 and f"above the lift table's maximum C_L,max = {cl_max:.3g}" in err


def test_update_aircraft_too_few_alphas_or_an_unphysical_polar_is_one_line(capsys, tmp_path):
    import dataclasses

    from gffsim.cli_tunnel import _checked_tunnel_model
    from gffsim.errors import InputError
    from gffsim.windtunnel.pipeline import reduce_file

    # 0 to 12 deg in bins of 5 deg: three table points, one short of the four a table needs
    lines = SAMPLE.read_text().splitlines(keepends=True)
    keep = [x for x in lines if x.startswith(("#", "run,")) or ",tare," in x]
    keep += [x for x in lines if ",run," in x and float(x.split(",")[3]) <= 12.0]
    short = tmp_path / "to12.csv"
    short.write_text("".join(keep))
    target = tmp_path / "n.toml"
    args = ("tunnel", "reduce", short, "--update-aircraft", "gff14", "--to", target)
    code, _, err = run(capsys, *args, "--alpha-bin", 5)
    assert code == 2 and err.count("\n") == 1 and not target.exists()
    assert "to12.csv: runs 1, 2, 3 give 3 distinct alphas (within --alpha-bin 5 deg)" in err
    code, _, err = run(capsys, *args)  # the default bins: 13 alphas
    assert code == 0, err
    assert load_aircraft(target).aero_tables.alpha_rad.__len__() == 13
    code, _, err = run(capsys, *args[:-1], tmp_path / "m.toml", "--alpha-bin", 0)
    assert code == 2 and "--alpha-bin" in err
    # drag that falls with C_L^2, and a negative drag: refused before a file is written
    result = reduce_file()
    c = dict(result.reduced.coefficients)
    for drag, message in (
        (0.05 - 0.05 * c["CL"] ** 2, "gives k = -0.05 <= 0"),
        (c["CD"] - 0.03, "the averaged C_D is negative at alpha -0.00 deg"),
    ):
        reduced = dataclasses.replace(result.reduced, coefficients={**c, "CD": drag})
        with pytest.raises(InputError, match=message):
            _checked_tunnel_model(dataclasses.replace(result, reduced=reduced), 2.35, 0.005)


def test_update_aircraft_without_a_moment_balance_keeps_the_base_moment(capsys, tmp_path):
    # the sample without its pitching_moment_Nm column: lift and drag only
    lines = [x for x in SAMPLE.read_text().splitlines() if not x.startswith("#")]
    raw = tmp_path / "no_moment.csv"
    raw.write_text("\n".join(",".join(x.split(",")[:10]) for x in lines) + "\n")
    assert "pitching_moment_Nm" not in raw.read_text()
    target = tmp_path / "lift_drag.toml"
    code, _, err = run(
        capsys, "tunnel", "reduce", raw, "--update-aircraft", "gff14", "--to", target
    )
    assert code == 0, err
    new, old = load_aircraft(target), load_aircraft("gff14")
    assert new.aero_tables.pitching_moment is None and new.aero_tables.drag is not None
    assert (new.aero.cm0, new.aero.cm_alpha_per_rad) == (old.aero.cm0, old.aero.cm_alpha_per_rad)
    assert new.aero.cd0 != old.aero.cd0
    text = target.read_text()
    assert "the base aircraft's Cm0 and Cm_alpha, no C_m table" in text
    sources = tomllib.loads(text)["sources"]
    assert sources["aerodynamics.Cm0"] == old.sources["aerodynamics.Cm0"]
    assert "aerodynamics.tables.Cm" not in sources and "aerodynamics.tables.CD" in sources
    # a tunnel-updated file (with a C_m table) updated again from the test without a moment:
    # its C_m table and that table's source go, its tunnel Cm0 stays
    full, again = tmp_path / "full.toml", tmp_path / "again.toml"
    assert run(capsys, "tunnel", "reduce", "--update-aircraft", "gff14", "--to", full)[0] == 0
    assert "aerodynamics.tables.Cm" in tomllib.loads(full.read_text())["sources"]
    code, _, err = run(capsys, "tunnel", "reduce", raw, "--update-aircraft", full, "--to", again)
    assert code == 0, err
    assert "aerodynamics.tables.Cm" not in tomllib.loads(again.read_text())["sources"]
    assert load_aircraft(again).aero_tables.pitching_moment is None
    assert load_aircraft(again).aero.cm0 == load_aircraft(full).aero.cm0


def _hand_moment_table(rows):
    """The C_m table by hand from the coefficient rows: runs 1-3 averaged per tunnel setting."""
    settings = sorted({r["uncorrected_alpha_deg"] for r in rows})
    alpha, moment = [], []
    for setting in settings:
        same = [r for r in rows if r["uncorrected_alpha_deg"] == setting]
        alpha.append(sum(r["alpha_deg"] for r in same) / len(same))
        moment.append(sum(r["Cm"] for r in same) / len(same))
    return np.array(alpha), np.array(moment)


def test_update_aircraft_says_the_range_flown_and_warns_where_the_moment_rises(capsys, tmp_path):
    coefficients, target = tmp_path / "c.csv", tmp_path / "t.toml"
    code, out, err = run(
        capsys, "tunnel", "reduce", "--out", coefficients, "--update-aircraft", "gff14",
        "--to", target,
    )  # fmt: skip
    assert code == 0
    alpha, moment = _hand_moment_table(_rows(coefficients))
    assert alpha.size == 17
    # gff14 flies -5 to 16 deg (its model file); the tables the hand-averaged alphas' ends
    shipped = tomllib.loads((ROOT / "src/gffsim/aircraft/library/gff14.toml").read_text())
    base = (shipped["aerodynamics"]["alpha_min_deg"], shipped["aerodynamics"]["alpha_max_deg"])
    assert base == (-5.0, 16.0)
    assert f"{alpha[0]:.3f}" == "-0.002" and f"{alpha[-1]:.3f}" == "16.243"
    assert (
        "  the model flies alpha -0.002 to 16.243 deg (the tables' range; gff14 flew -5 to "
        "16 deg)\n" in out
    )
    assert "(the range flown; gff14 flew -5 to 16 deg)" in target.read_text()
    # the noisy binned C_m of the sample rises over four knot intervals: 8 sign changes
    steps = np.diff(moment)
    rising = np.flatnonzero(steps > 0)
    assert rising.tolist() == [2, 7, 10, 14]
    assert int(np.sum(np.diff(np.sign(steps)) != 0)) == 8
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(
        f"gffsim: warning: --to {target}: the C_m table rises with alpha from "
    )
    intervals = re.findall(r"(-?[\d.]+) to (-?[\d.]+)", lines[0].split(" deg, so")[0])
    assert len(intervals) == 4
    for (low, high), k in zip(intervals, rising, strict=True):
        assert float(low) == pytest.approx(alpha[k], abs=0.005)
        assert float(high) == pytest.approx(alpha[k + 1], abs=0.005)
    assert "changes sign 8 times" in lines[0] and "statically unstable there" in lines[0]
    # the file is written all the same (a warning, not an error), with the table warned about
    np.testing.assert_allclose(
        load_aircraft(target).aero_tables.pitching_moment, moment, atol=1e-10
    )
    # a 1.5 deg bin takes two neighbouring settings (1.02 deg apart) a bin: by hand, their
    # averages fall steadily, and no warning is given
    rows = _rows(coefficients)
    pairs = [[r for r in rows if r["uncorrected_alpha_deg"] in (s, s + 1)] for s in range(0, 17, 2)]
    averaged = [sum(r["Cm"] for r in pair) / len(pair) for pair in pairs]
    assert np.all(np.diff(averaged) < 0)
    code, out, err = run(
        capsys, "tunnel", "reduce", "--json", "--update-aircraft", target, "--to",
        tmp_path / "wide.toml", "--alpha-bin", 1.5,
    )  # fmt: skip
    assert code == 0 and err == ""
    summary = json.loads(out)["aircraft"]
    assert summary["table_points"] == 9
    assert summary["pitching_moment_table"] == {"sign_changes": 0, "rising_alpha_deg": []}
    np.testing.assert_allclose(summary["base_alpha_range_deg"], alpha[[0, -1]], atol=1e-8)
    np.testing.assert_allclose(
        load_aircraft(tmp_path / "wide.toml").aero_tables.pitching_moment, averaged, atol=1e-10
    )
    # updated again from a tunnel file with the same bins: the range flown is unchanged, said so
    code, out, err = run(
        capsys, "tunnel", "reduce", "--update-aircraft", target, "--to", tmp_path / "again.toml"
    )
    assert code == 0 and err.count("gffsim: warning: ") == 1
    assert (
        "  the model flies alpha -0.002 to 16.243 deg (the tables' range; the same as t)\n" in out
    )
