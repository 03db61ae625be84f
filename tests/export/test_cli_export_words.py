"""What `gffsim export jsbsim` tells its user: a failed trim at the default speed, the throttle's
order against ``run_ic()`` (as the README and docs/export.md recipes have it, and checked in
JSBSim 1.3 to fly the same either way), and a recipe that prints nothing.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from gffsim.cli import main

ROOT = Path(__file__).resolve().parents[2]
RECIPES = {"README.md": "# fly the export in JSBSim", "docs/export.md": "```python\nimport jsbsim"}


def run(capsys: Any, *args: str) -> tuple[int, str, str]:
    code = main([*args])
    out, err = capsys.readouterr()
    return code, out, err


def _recipe(document: str) -> str:
    text = (ROOT / document).read_text(encoding="utf-8")
    start = text.index(RECIPES[document])
    return text[start : text.index("```", start + 10)].removeprefix("```python\n")


def test_a_failed_trim_at_the_default_airspeed_says_it_was_the_default(
    capsys: Any, tmp_path: Path
) -> None:
    # gff-concept (15,400 kg on 46.94 m^2) at 40 m/s and 100 m, by hand: ISA density
    # 1.225 (1 - 0.0065 * 100 / 288.15)^4.2559 = 1.2133 kg/m^3, q = 970.6 Pa, so the lift
    # coefficient needed is 15400 * 9.80665 / (970.6 * 46.94) = 3.31, four times the 0.79 of
    # C_L0 + C_L_alpha alpha_max (-0.01 + 2.8648 * 16 deg): no trim at 40 m/s
    rho = 1.225 * (1 - 0.0065 * 100 / 288.15) ** 4.2559
    needed = 15400 * 9.80665 / (0.5 * rho * 40.0**2 * 46.938775510204074)
    assert needed == pytest.approx(3.315, abs=1e-3)
    assert needed > 4 * (-0.01 + 2.8648 * math.radians(16.0))
    folder = tmp_path / "sim"
    code, out, err = run(
        capsys, "export", "jsbsim", "--aircraft", "gff-concept", "--to", str(folder)
    )
    assert code == 1 and out == "" and len(err.splitlines()) == 1
    assert err.startswith(
        "gffsim: error: no trim at 40 m/s (the --airspeed default; give the aircraft's own "
        "speed): it needs alpha = "
    )
    assert not folder.exists()
    # given on the command line, the same speed is the user's own: no note
    code, out, err = run(
        capsys, "export", "jsbsim", "--aircraft", "gff-concept", "--to", str(folder),
        "--airspeed", "40",
    )  # fmt: skip
    assert code == 1 and err.startswith("gffsim: error: no trim at 40 m/s: it needs alpha = ")
    assert "default" not in err and not folder.exists()


def test_the_export_and_both_recipes_set_the_throttle_before_run_ic(
    capsys: Any, tmp_path: Path
) -> None:
    code, out, err = run(capsys, "export", "jsbsim", "--to", str(tmp_path / "sim"))
    assert code == 0, err
    said = [line for line in out.splitlines() if "fcs/throttle-cmd-norm" in line]
    assert len(said) == 1 and said[0].endswith(") before run_ic()")
    for document in RECIPES:
        lines = _recipe(document).splitlines()
        throttle = [i for i, x in enumerate(lines) if x.startswith('fdm["fcs/throttle-cmd-norm"]')]
        start = [i for i, x in enumerate(lines) if x.startswith("fdm.run_ic()")]
        assert len(throttle) == len(start) == 1 and throttle[0] < start[0], document
        assert lines.index("fdm.set_debug_level(0)                         # no loading report")


def _flown(root: Path, throttle_first: bool) -> list[float]:
    """The export flown 2 s in JSBSim with +1 deg of elevator, the throttle set before or after
    ``run_ic()``: airspeed, alpha, pitch, altitude and thrust at the end."""
    import jsbsim

    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(str(root), None)
    fdm.set_debug_level(0)
    assert fdm.load_model("gff14")
    fdm.set_dt(1e-3)
    assert fdm.load_ic("reset00", True)
    if throttle_first:
        fdm["fcs/throttle-cmd-norm"] = fdm["fcs/gffsim/trim-throttle-norm"]
    assert fdm.run_ic()
    thrust_at_start = fdm["fcs/gffsim/thrust-lbf"]
    if not throttle_first:
        fdm["fcs/throttle-cmd-norm"] = fdm["fcs/gffsim/trim-throttle-norm"]
    fdm["fcs/elevator-cmd-rad"] = math.radians(1.0)
    for _ in range(2000):
        fdm.run()
    names = ("velocities/vt-fps", "aero/alpha-rad", "attitude/theta-rad", "position/h-sl-ft")
    return [thrust_at_start, *(fdm[n] for n in names), fdm["fcs/gffsim/thrust-lbf"]]


def test_the_throttle_before_or_after_run_ic_flies_the_same(capsys: Any, tmp_path: Path) -> None:
    pytest.importorskip("jsbsim", reason="jsbsim is not installed (pip install 'gffsim[jsbsim]')")
    code, out, err = run(capsys, "export", "jsbsim", "--to", str(tmp_path / "sim"))
    assert code == 0, err
    trim_thrust_N = float(re.search(r"thrust ([\d.]+) N", out).group(1))
    before, after = _flown(tmp_path / "sim", True), _flown(tmp_path / "sim", False)
    assert before == after  # to the last bit
    # both start at the trim thrust printed by the export (29.54 N at 40 m/s), 1 lbf = 4.448 N
    assert before[0] * 4.4482216152605 == pytest.approx(trim_thrust_N, abs=0.005)
    # and fly: 2 s of +1 deg elevator have moved the model off the trim (alpha below it)
    assert before[2] < 0.0792 - 0.01


def test_the_readme_recipe_prints_nothing(tmp_path: Path) -> None:
    pytest.importorskip("jsbsim", reason="jsbsim is not installed (pip install 'gffsim[jsbsim]')")
    assert main(["export", "jsbsim", "--to", str(tmp_path / "sim")]) == 0
    done = subprocess.run(
        [sys.executable, "-c", _recipe("README.md")],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
        env={"PATH": "/usr/bin:/bin"},  # no JSBSIM_DEBUG
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout == "" and done.stderr == ""
