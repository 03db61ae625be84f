"""`gffsim export jsbsim`: the folder it writes loads and holds trim in JSBSim; one-line errors.

Every command goes through ``gffsim.cli.main``, as the console script does. The written
reset00 is compared with ``gffsim.trim`` at the same condition (an independent call); the
written model is loaded in JSBSim 1.3.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

import gffsim
from gffsim.cli import main
from gffsim.export.jsbsim import FT_M

pytest.importorskip("jsbsim", reason="jsbsim is not installed (pip install 'gffsim[jsbsim]')")


def run(capsys: Any, *args: str) -> tuple[int, str, str]:
    code = main([*args])
    out, err = capsys.readouterr()
    return code, out, err


def _jsbsim_at_reset(root: Path, name: str) -> Any:
    import jsbsim

    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(str(root), None)
    fdm.set_debug_level(0)
    assert fdm.load_model(name)
    fdm.set_dt(1e-3)
    assert fdm.load_ic("reset00", True)
    fdm["fcs/throttle-cmd-norm"] = fdm["fcs/gffsim/trim-throttle-norm"]
    assert fdm.run_ic()
    return fdm


def test_the_export_folder_loads_in_jsbsim_at_the_trim(capsys: Any, tmp_path: Path) -> None:
    folder = tmp_path / "sim"
    code, out, err = run(
        capsys, "export", "jsbsim", "--to", str(folder), "--airspeed", "45", "--altitude",
        "250", "--name", "gff14_test",
    )  # fmt: skip
    assert code == 0, err
    model = folder / "aircraft" / "gff14_test"
    assert sorted(p.relative_to(model).as_posix() for p in model.rglob("*.xml")) == [
        "Engines/direct.xml",
        "Engines/gff14_test_engine.xml",
        "gff14_test-set.xml",
        "gff14_test.xml",
        "reset00.xml",
    ]
    assert "<aero>gff14_test</aero>" in (model / "gff14_test-set.xml").read_text()
    trimmed = gffsim.trim(gffsim.load_aircraft("gff14"), 45.0, 250.0)
    assert (
        f"throttle {gffsim.load_aircraft('gff14').throttle_for_thrust(trimmed.thrust_N):.4f}" in out
    )
    fdm = _jsbsim_at_reset(folder, "gff14_test")
    assert fdm["aero/alpha-rad"] == pytest.approx(trimmed.alpha_rad, abs=1e-12)
    assert fdm["velocities/vt-fps"] * FT_M == pytest.approx(45.0, rel=1e-12)
    assert fdm["position/h-sl-ft"] * FT_M == pytest.approx(250.0, abs=1e-6)
    assert fdm["fcs/elevator-pos-rad"] == pytest.approx(trimmed.elevator_rad, abs=1e-15)
    for _ in range(10_000):  # 10 s hands off on JSBSim's Earth
        fdm.run()
    assert abs(fdm["aero/alpha-rad"] - trimmed.alpha_rad) < 1e-3
    assert abs(fdm["velocities/vt-fps"] * FT_M - 45.0) < 0.05


def test_the_flat_earth_option_writes_the_planet(capsys: Any, tmp_path: Path) -> None:
    code, _, err = run(capsys, "export", "jsbsim", "--to", str(tmp_path / "f"), "--flat-earth")
    assert code == 0, err
    assert "<planet" in (tmp_path / "f" / "aircraft" / "gff14" / "gff14.xml").read_text()


def test_an_empty_folder_is_taken(capsys: Any, tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    code, _, err = run(capsys, "export", "jsbsim", "--to", str(tmp_path / "empty"))
    assert code == 0, err
    assert (tmp_path / "empty" / "aircraft" / "gff14" / "gff14.xml").is_file()


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--aircraft", "nope"], "unknown aircraft 'nope'"),
        (["--airspeed", "-3"], "--airspeed"),
        (["--airspeed", "nan"], "not a finite number"),
        (["--altitude", "30000"], "--altitude"),
        (["--name", "../evil"], "JSBSim model name"),
        (["--latitude", "91"], "--latitude"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    capsys: Any, tmp_path: Path, arguments: list[str], message: str
) -> None:
    target = tmp_path / "out"
    code, _, err = run(capsys, "export", "jsbsim", "--to", str(target), *arguments)
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1
    assert "Traceback" not in err and not target.exists()


def test_an_existing_folder_or_file_is_refused(capsys: Any, tmp_path: Path) -> None:
    full = tmp_path / "full"
    full.mkdir()
    (full / "keep.txt").write_text("mine")
    code, _, err = run(capsys, "export", "jsbsim", "--to", str(full))
    assert code == 2 and "exists and is not empty" in err and len(err.splitlines()) == 1
    assert [p.name for p in full.iterdir()] == ["keep.txt"]
    a_file = tmp_path / "file.xml"
    a_file.write_text("x")
    code, _, err = run(capsys, "export", "jsbsim", "--to", str(a_file))
    assert code == 2 and "not a folder" in err
    code, _, err = run(capsys, "export", "jsbsim", "--to", str(tmp_path / "no" / "such"))
    assert code == 2 and "does not exist" in err


def test_an_untrimmable_condition_is_exit_1_and_writes_nothing(capsys: Any, tmp_path: Path) -> None:
    code, _, err = run(capsys, "export", "jsbsim", "--to", str(tmp_path / "o"), "--airspeed", "8")
    assert code == 1 and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_a_failed_write_leaves_nothing(tmp_path: Path) -> None:
    from gffsim.export.folder import write_export_folder

    with pytest.raises(ValueError, match="not inside"):
        write_export_folder({"a.xml": "x", "../b.xml": "y"}, tmp_path / "o")
    assert list(tmp_path.iterdir()) == []  # neither the folder nor its staging copy


@pytest.mark.parametrize("words", [["export", "--help"], ["export", "jsbsim", "--help"]])
def test_export_help_loads_no_heavy_module(words: list[str]) -> None:
    # `gffsim export [jsbsim] --help` must not import jsbsim, scipy, numba or the trim
    code = (
        f"import sys\nfrom gffsim.cli import main\ntry:\n    main({words!r})\n"
        "except SystemExit:\n    pass\nimport json\n"
        "sys.stderr.write('MODULES ' + json.dumps(sorted(sys.modules)))"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False
    )
    loaded = set(json.loads(done.stderr[done.stderr.rfind("MODULES ") + 8 :]))
    assert ("--flat-earth" if "jsbsim" in words else "jsbsim") in done.stdout
    # (the model-file reader is loaded, as by every command's help: it lists the built-in names)
    heavy = {"jsbsim", "scipy", "numba", "matplotlib", "gffsim.trim", "gffsim.export"}
    assert not {m for m in loaded if m.split(".")[0] in heavy or m in heavy}


def test_the_readme_recipe_flies(tmp_path: Path, monkeypatch: Any) -> None:
    # the README's Python lines, run as written there, in a folder holding `sim`
    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    start = readme.find("# fly the export in JSBSim")
    if start < 0:
        pytest.skip("the README has no JSBSim recipe yet")
    block = readme[start : readme.find("```", start)]
    monkeypatch.chdir(tmp_path)
    assert main(["export", "jsbsim", "--to", "sim"]) == 0
    namespace: dict[str, Any] = {}
    exec(compile(block, "README.md", "exec"), namespace)
    # 1 deg of elevator, trailing edge down, for 1 s: the nose goes down (alpha falls)
    trimmed = gffsim.trim(gffsim.load_aircraft("gff14"), 40.0, 100.0)
    assert namespace["alpha_rad"] < trimmed.alpha_rad - 0.05  # measured 0.0011 rad


def test_a_model_file_with_a_lift_table_exports_it(capsys: Any, tmp_path: Path) -> None:
    from scipy.interpolate import PchipInterpolator

    model = tmp_path / "tabled.toml"
    assert main(["aircraft", "export", "gff14", "--to", str(model), "--name", "tabled"]) == 0
    text = model.read_text(encoding="utf-8")
    alpha_deg = [-10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 25.0]
    lift = [-0.52, -0.26, -0.01, 0.24, 0.49, 0.80, 1.05, 0.90]
    table = f"[aerodynamics.tables]\nalpha_deg = {alpha_deg}\nCL = {lift}\n\n"
    at = text.index("[propulsion]")
    model.write_text(text[:at] + table + text[at:], encoding="utf-8")
    capsys.readouterr()
    code, _, err = run(
        capsys, "export", "jsbsim", "--aircraft", str(model), "--to", str(tmp_path / "s")
    )
    assert code == 0, err
    fdm = _jsbsim_at_reset(tmp_path / "s", "tabled")
    # JSBSim's C_L at the trim alpha is the PCHIP of the file's table (to the 1e-6 resampling)
    expected = PchipInterpolator([math.radians(a) for a in alpha_deg], lift)(fdm["aero/alpha-rad"])
    assert fdm["aero/gffsim/CL"] == pytest.approx(float(expected), abs=1e-6)
    trimmed = gffsim.trim(gffsim.load_aircraft(str(model)), 40.0, 100.0)
    assert fdm["aero/alpha-rad"] == pytest.approx(trimmed.alpha_rad, abs=1e-12)


def test_a_folder_under_a_file_is_refused(capsys: Any, tmp_path: Path) -> None:
    (tmp_path / "plain").write_text("x")
    code, _, err = run(capsys, "export", "jsbsim", "--to", str(tmp_path / "plain" / "sim"))
    assert code == 2 and "is not a folder" in err and len(err.strip().splitlines()) == 1
