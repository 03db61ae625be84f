"""`gffsim identify transfer-function`: a simulated multisine's short period, the Twin Otter's TF.

The second method is gffsim's own modal analysis (the short period of the linearised model);
the published values are SIDPAC tfest's on the Twin Otter (validation README).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from gffsim.cli import main


def run(capsys, *args):
    code = main([*args])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def flight(tmp_path_factory) -> Path:
    """A 0.05 deg multisine over 0.3-2 Hz (20 s), flown for 24 s so the response settles."""
    from gffsim.cli import main as gffsim

    folder = tmp_path_factory.mktemp("tf")
    design, flown = folder / "in.csv", folder / "flight.csv"
    assert gffsim(["design-input", "--band", "0.3:2", "--amplitude-deg", "0.05",
                   "--out", str(design), "--json"]) == 0  # fmt: skip
    assert gffsim(["simulate", "--airspeed", "40", "--altitude", "100", "--duration", "24",
                   "--maneuver", f"file:{design}", "--interpolation", "linear",
                   "--out", str(flown)]) == 0  # fmt: skip
    return flown


def test_short_period_of_a_simulated_multisine(capsys, flight: Path) -> None:
    from gffsim.aircraft import load_aircraft
    from gffsim.analysis.linearize import linearize
    from gffsim.analysis.modes import modal_analysis
    from gffsim.trim import trim

    capsys.readouterr()
    code, out, err = run(
        capsys, "identify", "transfer-function", str(flight), "--input", "elevator_rad",
        "--output", "pitch_rate_radps", "--band", "0.3:2", "--numerator-order", "1",
        "--denominator-order", "2", "--json",
    )  # fmt: skip
    assert code == 0, err
    result = json.loads(out)
    aircraft = load_aircraft("gff14")
    mode = modal_analysis(linearize(aircraft, trim(aircraft, 40.0, 100.0))).short_period
    assert result["denominator"][0] == 1.0 and len(result["numerator"]) == 2
    assert result["wn_radps"] == pytest.approx(mode.wn_radps, rel=0.02)  # 0.8 % measured
    assert result["zeta"] == pytest.approx(mode.zeta, rel=0.02)  # 0.2 %
    assert set(result) >= {"numerator", "denominator", "wn_radps", "zeta"}


def test_text_and_bode_plot(capsys, flight: Path, tmp_path: Path) -> None:
    plot = tmp_path / "bode.png"
    code, out, err = run(
        capsys, "identify", "transfer-function", str(flight), "--band", "0.3:2", "--plot", str(plot)
    )  # fmt: skip
    assert code == 0, err
    assert "wn =" in out and "denominator" in out
    from matplotlib.image import imread

    image = imread(plot)  # a real figure, not an empty canvas
    assert image.shape[0] > 300 and np.ptp(image[..., :3]) > 0.5


def test_twin_otter_from_a_csv(
    capsys, tmp_path: Path, validation_file: Callable[[str], Path]
) -> None:
    """The Twin Otter's q/elevator through the command (a CSV with --map, degrees)."""
    from scipy.io import loadmat

    data = loadmat(validation_file("twin-otter/totter_lon_020213f1_018.mat"))
    fdata, t = data["fdata"], data["t"].reshape(-1)
    csv = tmp_path / "totter.csv"
    rows = np.column_stack((t, fdata[:, 13], fdata[:, 5]))
    np.savetxt(csv, rows, delimiter=",", header="time_s,DE,Q", comments="", fmt="%.10g")
    code, out, err = run(
        capsys, "identify", "transfer-function", str(csv), "--map", "elevator_rad=DE:deg",
        "--map", "pitch_rate_radps=Q:deg/s", "--band", "0.3:1.3", "--json",
    )  # fmt: skip
    assert code == 0, err
    result = json.loads(out)
    assert np.allclose(result["numerator"], [-11.496, -24.989], rtol=0.03)
    assert np.allclose(result["denominator"], [1.0, 4.9059, 16.705], rtol=0.03)


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--band", "1.3:0.3"], "--band"),
        (["--band", "0.3:80"], "Nyquist"),
        (["--numerator-order", "3"], "--numerator-order"),
        (["--output", "no_such_channel"], "no_such_channel"),
        (["--from", "10", "--to", "5"], "--to"),
        (["--from", "5", "--to", "5.5"], "shorter than one period"),
        (["--output", "elevator_rad"], "is the --input itself"),
    ],
)
def test_bad_input_is_one_line(capsys, flight: Path, args, words) -> None:
    code, _, err = run(capsys, "identify", "transfer-function", str(flight), *args)
    assert code == 2
    assert words in err and len(err.strip().splitlines()) == 1


def test_missing_file(capsys, tmp_path: Path) -> None:
    code, _, err = run(capsys, "identify", "transfer-function", str(tmp_path / "none.csv"))
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_a_log_without_the_elevator_is_named(
    capsys, validation_file: Callable[[str], Path]
) -> None:
    """The shared ArduPilot log has no RCOU or AETR: one line naming the missing channel."""
    log = validation_file("ardupilot/center_0003.bin")
    code, _, err = run(capsys, "identify", "transfer-function", str(log))
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "elevator_rad" in err
