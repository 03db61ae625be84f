"""`gffsim design-input`: its CSV flies with `gffsim simulate --maneuver file:`; one-line errors.

Every command goes through ``gffsim.cli.main``, as the console script does. The flown elevator
is checked against the file (the simulate CSV's own column), the limits against the flight.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from gffsim.cli import main
from gffsim.inputfile import read_input_file


def run(capsys, *args):
    code = main([*args])
    out, err = capsys.readouterr()
    return code, out, err


def test_multisine_csv_flies_with_simulate(capsys, tmp_path) -> None:
    designed = tmp_path
    csv = designed / "in.csv"
    code, out, err = run(
        capsys, "design-input", "--type", "multisine", "--band", "0.1:2", "--duration", "20",
        "--amplitude-deg", "2", "--out", str(csv), "--plot", str(designed / "in.png"), "--json",
    )  # fmt: skip
    assert code == 0, err
    summary = json.loads(out)
    assert csv.read_text().splitlines()[0] == "time_s,elevator_rad"
    from matplotlib.image import imread

    image = imread(designed / "in.png")  # a real figure, not an empty canvas
    assert image.shape[0] > 300 and np.ptp(image[..., :3]) > 0.5
    signal = read_input_file(csv)
    u = signal.elevator.values
    assert np.max(np.abs(u)) == pytest.approx(math.radians(summary["amplitude_deg"]), rel=1e-6)
    # 2 deg at 40 m/s pulls more than the 2 g of the default n_z range: it is cut by n_z
    assert summary["amplitude_deg"] < 2.0 and summary["limited_by"] == "n_z"
    assert set(summary["predicted_standard_errors"]) == {
        "CD0", "CL0", "CL_alpha_per_rad", "Cm0", "Cm_alpha_per_rad", "Cm_q_per_rad",
        "Cm_delta_e_per_rad",
    }  # fmt: skip
    assert all(v["std_error"] > 0 for v in summary["predicted_standard_errors"].values())
    rpf = summary["design"]["inputs"][0]["relative_peak_factor"]
    assert 0.9 < rpf < 1.05
    # it flies: simulate's elevator column is the trim plus the file's samples (held)
    flown = designed / "flown.csv"
    code, _, err = run(
        capsys, "simulate", "--airspeed", "40", "--altitude", "100", "--duration", "20",
        "--maneuver", f"file:{csv}", "--out", str(flown),
    )  # fmt: skip
    assert code == 0, err
    data = np.genfromtxt(flown, delimiter=",", names=True)
    trim_elevator = data["elevator_rad"][0] - u[0]
    held = np.interp(data["time_s"], signal.elevator.time_s, u)  # samples on the same grid
    assert np.allclose(data["elevator_rad"] - trim_elevator, held, atol=1e-9)
    nz = data["nz_g"]
    low, high = summary["nz_range_g"]
    assert nz.min() == pytest.approx(low, abs=1e-6) and nz.max() == pytest.approx(high, abs=1e-6)
    assert 0.0 <= nz.min() and nz.max() <= 2.0  # the default n_z limits


def test_3211_and_doublet_are_sized_from_the_short_period(capsys, tmp_path) -> None:
    from gffsim.aircraft import load_aircraft
    from gffsim.analysis.linearize import linearize
    from gffsim.analysis.modes import modal_analysis
    from gffsim.trim import trim

    aircraft = load_aircraft("gff14")
    wn = modal_analysis(linearize(aircraft, trim(aircraft, 40.0, 100.0))).short_period.wn_radps
    for kind, factor, pulses in (("doublet", 2.3311, 2), ("3211", 1.5207, 7)):
        csv = tmp_path / f"{kind}.csv"
        code, out, err = run(
            capsys, "design-input", "--type", kind, "--duration", "10", "--amplitude-deg", "0.3",
            "--out", str(csv), "--json",
        )  # fmt: skip
        assert code == 0, err
        summary = json.loads(out)
        assert summary["design"]["width_s"] == pytest.approx(factor / wn, rel=1e-4)
        times = read_input_file(csv).elevator.time_s
        assert times[-1] - times[1] == pytest.approx(pulses * factor / wn, rel=1e-4)
        assert summary["limited_by"] == "none"


def test_text_output_names_the_limit(capsys, tmp_path) -> None:
    code, out, err = run(
        capsys, "design-input", "--type", "doublet", "--amplitude-deg", "5", "--nz-min", "0.5",
        "--nz-max", "1.5", "--duration", "8", "--out", str(tmp_path / "d.csv"),
    )  # fmt: skip
    assert code == 0, err
    assert "by the n_z limit" in out and "predicted standard errors" in out


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--band", "2:1"], "--band"),
        (["--band", "x"], "--band"),
        (["--amplitude-deg", "nan"], "amplitude"),
        (["--duration", "1"], "duration"),
        (["--type", "doublet", "--inputs", "2"], "--inputs"),
        (["--type", "doublet", "--start", "30"], "--start"),
        (["--rate", "30", "--duration", "10.01"], "whole number"),
    ],
)
def test_bad_input_is_one_line(capsys, tmp_path, args, words) -> None:
    out = tmp_path / "in.csv"
    code, _, err = run(capsys, "design-input", "--out", str(out), *args)
    assert code == 2
    assert words in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_compare_prints_the_three_designs(capsys, tmp_path) -> None:
    """--compare: each design's entry is what that --type alone predicts (same numbers)."""
    code, out, err = run(
        capsys, "design-input", "--type", "doublet", "--duration", "8", "--amplitude-deg", "0.5",
        "--out", str(tmp_path / "d.csv"), "--compare", "--json",
    )  # fmt: skip
    assert code == 0, err
    both = json.loads(out)
    assert set(both["compare"]) == {"multisine", "3211", "doublet"}
    code, out, err = run(
        capsys, "design-input", "--type", "3211", "--duration", "8", "--amplitude-deg", "0.5",
        "--out", str(tmp_path / "e.csv"), "--json",
    )  # fmt: skip
    alone = json.loads(out)
    assert (
        both["compare"]["3211"]["predicted_standard_errors"] == alone["predicted_standard_errors"]
    )
    assert both["compare"]["doublet"]["amplitude_deg"] == both["amplitude_deg"]
    code, out, _ = run(
        capsys, "design-input", "--type", "doublet", "--duration", "8", "--amplitude-deg", "0.5",
        "--out", str(tmp_path / "f.csv"), "--compare",
    )  # fmt: skip
    assert code == 0 and "compared" in out and "multisine" in out
