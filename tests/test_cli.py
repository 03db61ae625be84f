"""The command line: every command on the default aircraft, exit codes and one-line errors.

Numbers are checked against hand calculations written out here (the balances of the paper's
eqs 9-19 and the USSA 1976 atmosphere), not against the code's own output.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from importlib import resources

import click
import numpy as np
import pytest

from gffsim import cli as cli_module
from gffsim.cli import main
from gffsim.cli_common import FiniteFloat
from gffsim.simulate import CSV_COLUMNS, SimulationResult

SIMULATE = "simulate --airspeed 40 --altitude 100 --duration 5"
GFF14_TEXT = (resources.files("gffsim.aircraft") / "library" / "gff14.toml").read_text("utf-8")
G = 9.80665
# gff14.toml: mass, geometry and derivatives (the paper, COB-2021-1010, Table 1 and eqs 16-19)
MASS_KG, AREA_M2, SPAN_M, CHORD_M, IYY_KGM2 = 20.0, 0.92, 1.47, 0.627, 4.0
CL0, CL_A, CD0, OSWALD = -0.0100, 2.8648, 0.0250, 0.8
CM0, CM_A, CM_Q, CM_DE = 0.0424, -0.0121, -1.5600, -0.3000
K_INDUCED = 1 / (math.pi * OSWALD * SPAN_M**2 / AREA_M2)
THRUST_IDLE_N, THRUST_MAX_N = 7.0, 160.0


def isa_density(altitude_m: float) -> float:
    """USSA 1976 troposphere by hand: geopotential height, lapse -6.5 K/km [kg/m^3]."""
    geopotential = altitude_m * 6356766.0 / (6356766.0 + altitude_m)
    temperature = 288.15 - 0.0065 * geopotential
    pressure = 101325.0 * (temperature / 288.15) ** (G / (0.0065 * 287.05287))
    return pressure / (287.05287 * temperature)


def hand_trim(airspeed_mps: float, altitude_m: float) -> tuple[float, float, float]:
    """Level trim by fixed-point iteration of L + T sin(a) = W, T cos(a) = D, Cm = 0.

    Returns alpha [rad], thrust [N], elevator [rad].
    """
    qs = 0.5 * isa_density(altitude_m) * airspeed_mps**2 * AREA_M2
    alpha, thrust = 0.05, 30.0
    for _ in range(200):
        cl = (MASS_KG * G - thrust * math.sin(alpha)) / qs
        alpha = (cl - CL0) / CL_A
        thrust = qs * (CD0 + K_INDUCED * cl**2) / math.cos(alpha)
    return alpha, thrust, -(CM0 + CM_A * alpha) / CM_DE


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("gffsim: error: ")
    return lines[0]


def read_csv(path):
    header = path.read_text().splitlines()[0].split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


# --- trim -----------------------------------------------------------------------------------


def test_trim_json_gives_every_quantity_of_the_table(capsys):
    code, out, err = run(capsys, "trim", "--airspeed", "40", "--altitude", "100", "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert set(data) == {
        "alpha_rad",
        "theta_rad",
        "elevator_rad",
        "thrust_N",
        "airspeed_mps",
        "altitude_m",
        "gamma_rad",
        "throttle",
        "largest_residual",
    }
    alpha, thrust, elevator = hand_trim(40.0, 100.0)
    assert data["alpha_rad"] == pytest.approx(alpha, abs=1e-8)
    assert data["thrust_N"] == pytest.approx(thrust, rel=1e-6)
    assert data["elevator_rad"] == pytest.approx(elevator, abs=1e-8)
    # the JetCat P160 map of gff14.toml is linear from idle (0) to maximum (1)
    throttle = (thrust - THRUST_IDLE_N) / (THRUST_MAX_N - THRUST_IDLE_N)
    assert data["throttle"] == pytest.approx(throttle, rel=1e-6)
    assert 0.0 <= data["largest_residual"] < 1e-10
    # the table shows the same throttle
    _, table, _ = run(capsys, "trim", "--airspeed", "40", "--altitude", "100")
    row = next(line for line in table.splitlines() if "throttle" in line)
    assert f"{throttle:.4f}" in row


def test_trim_table_is_in_degrees(capsys):
    code, out, _ = run(capsys, "trim", "--airspeed", "40", "--altitude", "100", "--gamma-deg", "2")
    assert code == 0
    assert "alpha" in out and "deg" in out and "+7.9" in out


def test_trim_json_refuses_a_non_finite_value_naming_the_key(capsys, monkeypatch):
    from gffsim.trim import TrimResult

    monkeypatch.setattr(TrimResult, "as_dict", lambda self: {"thrust_N": math.inf})
    code, out, err = run(capsys, "trim", "--airspeed", "40", "--altitude", "100", "--json")
    assert code == 1 and out == ""
    assert "trim --json: thrust_N is inf, which JSON cannot hold" in one_error_line(err)


def test_simulate_writes_csv_and_plot(capsys, tmp_path, monkeypatch):
    from matplotlib.image import imread

    figures = []
    plot = SimulationResult.plot

    def keep(self, path=None, *, title=None):
        figures.append(plot(self, path, title=title))
        return figures[-1]

    monkeypatch.setattr(SimulationResult, "plot", keep)
    csv, png = tmp_path / "d.csv", tmp_path / "d.png"
    command = f"{SIMULATE} --rate 50 --maneuver doublet --amplitude-deg 1 --start 1 --width 0.5"
    code, out, err = run(capsys, *command.split(), "--out", str(csv), "--plot", str(png))
    assert code == 0, err
    assert f"wrote {csv} (251 samples, completed)" in out and f"wrote {png}" in out
    header, table = read_csv(csv)
    assert header[: len(CSV_COLUMNS)] == list(CSV_COLUMNS) and header[len(CSV_COLUMNS)] == "nz_g"
    assert table.shape == (251, 10)  # 5 s at 50 Hz, both ends; the 9 columns and nz_g
    np.testing.assert_allclose(table[:, 0], np.arange(251) / 50.0, atol=1e-12)
    alpha, thrust, elevator = hand_trim(40.0, 100.0)
    first = dict(zip(header, table[0], strict=True))
    assert first["alpha_rad"] == pytest.approx(alpha, abs=1e-8)
    assert first["theta_rad"] == pytest.approx(alpha, abs=1e-8)  # level: theta = alpha
    assert first["thrust_N"] == pytest.approx(thrust, rel=1e-6)
    # body-axis load factor: in level trim the normal aerodynamic force is W cos(theta) and
    # the thrust lies along the body x axis, so n_z = cos(alpha)
    assert first["nz_g"] == pytest.approx(math.cos(alpha), abs=1e-9)
    elevator_deg = np.degrees(table[:, header.index("elevator_rad")] - elevator)
    t = table[:, 0]
    # the doublet: +1 deg for 0.5 s from 1 s, then -1 deg for 0.5 s, then trim
    np.testing.assert_allclose(elevator_deg[(t >= 1.0) & (t < 1.5)], 1.0, atol=1e-6)
    np.testing.assert_allclose(elevator_deg[(t >= 1.5) & (t < 2.0)], -1.0, atol=1e-6)
    np.testing.assert_allclose(elevator_deg[(t < 1.0) | (t >= 2.0)], 0.0, atol=1e-6)
    # the picture: 10 x 7.5 in at 120 dpi, not blank; the figure names the run
    pixels = imread(png)
    assert pixels.shape[:2] == (900, 1200)
    assert np.mean(np.any(pixels[..., :3] < 0.9, axis=-1)) > 0.02  # drawn, not a white page
    (figure,) = figures
    title = figure.get_suptitle()
    for words in ("gff14", "40 m/s", "100 m", "doublet", "+1 deg"):
        assert words in title
    alpha_axis = next(a for a in figure.axes if "alpha" in a.get_ylabel().lower())
    line = alpha_axis.get_lines()[0]
    np.testing.assert_allclose(line.get_ydata(), np.degrees(table[:, 2]), rtol=1e-9)


@pytest.mark.parametrize(
    ("maneuver", "pattern"),
    [
        # (start, end, level in units of the amplitude), after 1 s start and 0.5 s width
        ("none", []),
        ("3211", [(1.0, 2.5, 1), (2.5, 3.5, -1), (3.5, 4.0, 1), (4.0, 4.5, -1)]),
        ("step", [(1.0, 99.0, 1)]),
        ("pulse", [(1.0, 1.5, 1)]),
    ],
)
def test_every_maneuver_gives_its_shape(capsys, tmp_path, maneuver, pattern):
    csv = tmp_path / "m.csv"
    command = f"{SIMULATE} --maneuver {maneuver} --amplitude-deg 0.2"
    code, _, err = run(capsys, *command.split(), "--out", str(csv))
    assert code == 0, err
    header, table = read_csv(csv)
    t = table[:, 0]
    expected = np.zeros_like(t)
    for start, end, level in pattern:
        expected[(t >= start) & (t < end)] = 0.2 * level
    increment_deg = np.degrees(table[:, header.index("elevator_rad")]) - np.degrees(
        hand_trim(40.0, 100.0)[2]
    )
    np.testing.assert_allclose(increment_deg, expected, atol=1e-6)


def test_a_run_that_stops_early_exits_1_and_keeps_its_output(capsys, tmp_path):
    csv, png = tmp_path / "s.csv", tmp_path / "s.png"
    command = (
        "simulate --airspeed 40 --altitude 100 --maneuver step --amplitude-deg 2 --duration 60"
    )
    code, out, err = run(capsys, *command.split(), "--out", str(csv), "--plot", str(png))
    assert code == 1
    line = one_error_line(err)
    assert "the run stopped early at t = 2.0" in line and "of 60 s" in line
    assert "alpha below the model's validity range (-5 deg)" in line
    assert "--allow-early-stop" in line
    header, table = read_csv(csv)
    stop_s = float(line.split("t = ")[1].split(" s")[0])
    assert 1.5 < stop_s < 3.0 and table[-1, 0] <= stop_s < table[-1, 0] + 0.01  # up to the stop
    # the CSV's own alpha is on its way through -5 deg at the stop
    alpha_deg = np.degrees(table[:, header.index("alpha_rad")])
    assert alpha_deg[-1] == pytest.approx(-5.0, abs=0.1) and alpha_deg[-1] < alpha_deg[-2]
    assert png.stat().st_size > 0 and f"wrote {png}" in out
    # --allow-early-stop: the same files, exit 0, and still the reason on stdout
    again = tmp_path / "again.csv"
    code, out, err = run(capsys, *command.split(), "--out", str(again), "--allow-early-stop")
    assert code == 0 and err == ""
    assert "stopped early at t = 2.0" in out
    assert again.read_text() == csv.read_text()


def test_a_completed_run_exits_0(capsys, tmp_path):
    code, out, err = run(capsys, *SIMULATE.split(), "--out", str(tmp_path / "c.csv"))
    assert code == 0 and err == "" and "completed" in out


def test_throttle_step_is_an_increment_over_the_trim_throttle(capsys, tmp_path):
    csv = tmp_path / "t.csv"
    command = (
        f"{SIMULATE} --engine --throttle-maneuver step --throttle-amplitude 0.2 --throttle-start 1"
    )
    code, _, err = run(capsys, *command.split(), "--out", str(csv))
    assert code == 0, err
    header, table = read_csv(csv)
    t = table[:, 0]
    _, thrust_trim, _ = hand_trim(40.0, 100.0)
    base = (thrust_trim - THRUST_IDLE_N) / (THRUST_MAX_N - THRUST_IDLE_N)  # 0.147
    command_col = table[:, header.index("throttle_cmd")]
    np.testing.assert_allclose(command_col[t < 1.0], base, rtol=1e-9)
    np.testing.assert_allclose(command_col[t >= 1.0], base + 0.2, rtol=1e-9)
    # spool-up lag of gff14.toml, tau = 1.2 s, towards the steady thrust of base + 0.2
    target = THRUST_IDLE_N + (base + 0.2) * (THRUST_MAX_N - THRUST_IDLE_N)
    thrust = table[:, header.index("thrust_N")]
    expected = target - (target - thrust_trim) * np.exp(-(t - 1.0) / 1.2)
    after = t >= 1.0
    np.testing.assert_allclose(thrust[after], expected[after], rtol=1e-6)
    np.testing.assert_allclose(thrust[~after], thrust_trim, rtol=1e-9)


@pytest.mark.parametrize(
    ("options", "fragment"),
    [
        ("--throttle-maneuver step", "--throttle-maneuver needs --engine"),
        (
            "--engine --throttle-maneuver doublet --throttle-amplitude 0.2",
            "--throttle-amplitude 0.2: the trim throttle 0.147 plus the input reaches -0.053",
        ),
        ("--engine --throttle-maneuver step --throttle-amplitude 0.9", "reaches 1.047"),
        ("--engine --throttle-maneuver step --throttle-amplitude 1.5", "'--throttle-amplitude'"),
        ("--maneuver step --start 5", "--start 5 s: the --maneuver step input would start"),
        ("--engine --throttle-maneuver pulse --throttle-start 7", "--throttle-start 7 s"),
    ],
)
def test_bad_input_options(capsys, tmp_path, options, fragment):
    command = f"{SIMULATE} {options} --out {tmp_path / 'x.csv'}"
    code, _, err = run(capsys, *command.split())
    assert code == 2 and fragment in one_error_line(err)
    assert list(tmp_path.iterdir()) == []


def test_turbulence_ramp_grows_as_a_raised_cosine(capsys, tmp_path):
    command = f"{SIMULATE} --turbulence moderate --seed 3"
    tables = {}
    for name, extra in (
        ("full", ["--turbulence-ramp", "0"]),
        ("ramp", ["--turbulence-ramp", "2"]),
        ("default", []),
    ):
        csv = tmp_path / f"{name}.csv"
        code, _, err = run(capsys, *command.split(), *extra, "--out", str(csv))
        assert code == 0, err
        header, tables[name] = read_csv(csv)
    t = tables["full"][:, 0]
    for column in ("gust_u_mps", "gust_w_mps"):
        full, ramped = (tables[k][:, header.index(column)] for k in ("full", "ramp"))
        weight = 0.5 * (1 - np.cos(np.pi * np.minimum(t, 2.0) / 2.0))  # 0 at t = 0, 1 from 2 s
        np.testing.assert_allclose(ramped, weight * full, rtol=0, atol=1e-12)
    # no jolt at t = 0: the ramped run starts at the trim load factor, n_z = cos(alpha)
    alpha, _, _ = hand_trim(40.0, 100.0)
    nz = header.index("nz_g")
    assert tables["ramp"][0, nz] == pytest.approx(math.cos(alpha), abs=1e-9)
    assert abs(tables["full"][0, nz] - math.cos(alpha)) > 0.1  # moderate turbulence at once
    # the default is the documented 5 s: the same gusts as --turbulence-ramp 5 would give
    weight5 = 0.5 * (1 - np.cos(np.pi * np.minimum(t, 5.0) / 5.0))
    full_w = tables["full"][:, header.index("gust_w_mps")]
    np.testing.assert_allclose(
        tables["default"][:, header.index("gust_w_mps")], weight5 * full_w, atol=1e-12
    )


def test_help_documents_the_throttle_input_as_an_increment(capsys):
    _, out, _ = run(capsys, "simulate", "--help")
    flat = " ".join(out.split())
    assert "--throttle-maneuver" in flat and "--throttle-start" in flat
    assert "an increment over the trim throttle" in flat
    assert "--allow-early-stop" in flat and "--turbulence-ramp" in flat and "Default 5 s" in flat


def test_paper_writes_its_report(capsys, tmp_path):
    code, out, _ = run(capsys, "paper", "--out", str(tmp_path / "p"))
    assert code == 0
    alpha, thrust, elevator = hand_trim(40.0, 100.0)
    assert (
        f"alpha {math.degrees(alpha):.2f} deg, elevator {math.degrees(elevator):+.2f} deg, "
        f"thrust {thrust:.1f} N" in out
    )
    assert "stable" in out
    written = [line.split()[1] for line in out.splitlines() if line.startswith("wrote ")]
    assert str(tmp_path / "p" / "report.md") in written
    for path in written:
        assert os.path.getsize(path) > 0
    assert f"{math.degrees(alpha):.2f}" in (tmp_path / "p" / "report.md").read_text("utf-8")


def test_paper_checks_its_folder_before_the_work(capsys, tmp_path):
    (tmp_path / "afile").write_text("x")
    for folder, reason in (
        (tmp_path / "afile", "exists and is not a folder"),
        (tmp_path / "no" / "such", "does not exist"),
        ("/proc/paper", "cannot write"),
        ("/dev/full", "is not a folder"),
    ):
        code, out, err = run(capsys, "paper", "--out", str(folder))
        assert code == 2 and reason in one_error_line(err) and out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


@pytest.mark.parametrize(
    ("command", "code", "fragment"),
    [
        ("trim --airspeed 15 --altitude 100", 1, "above the model's validity limit"),
        ("trim --airspeed 130 --altitude 100", 1, "above the maximum 160 N"),
        ("trim --airspeed abc --altitude 100", 2, "'--airspeed'"),
        ("trim --airspeed -4 --altitude 100", 2, "'--airspeed'"),
        ("trim --airspeed 40", 2, "Missing option '--altitude'"),
        ("trim --airspeed 40 --altitude 30000", 2, "'--altitude'"),
        ("trim --airspeed 40 --altitude 100 --aircraft f16", 2, "unknown aircraft"),
        (f"{SIMULATE} --out /no/such/dir/x.csv", 2, "--out"),
        (f"{SIMULATE} --maneuver wiggle --out x.csv", 2, "'--maneuver'"),
        (f"{SIMULATE} --maneuver doublet --amplitude-deg 30 --out x.csv", 2, "beyond the limit"),
        ("fly", 2, "No such command"),
    ],
)
def test_errors_are_one_line_with_the_right_exit_code(
    capsys, tmp_path, monkeypatch, command, code, fragment
):
    monkeypatch.chdir(tmp_path)
    got, _, err = run(capsys, *command.split())
    assert got == code
    assert fragment in one_error_line(err)
    assert not (tmp_path / "x.csv").exists()


def test_a_bad_model_file_names_file_and_field(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(GFF14_TEXT.replace("mass_kg = 20.0", "mass_kg = -1.0"), encoding="utf-8")
    code, _, err = run(
        capsys, "trim", "--aircraft", str(bad), "--airspeed", "40", "--altitude", "0"
    )
    assert code == 2
    assert str(bad) in err and "mass.mass_kg" in err


def test_an_unusual_design_is_accepted_with_one_warning_line(capsys, tmp_path):
    model = tmp_path / "unstable.toml"
    model.write_text(
        GFF14_TEXT.replace("Cm_alpha_per_rad = -0.0121", "Cm_alpha_per_rad = 0.0121"), "utf-8"
    )
    code, out, err = run(
        capsys, "trim", "--aircraft", str(model), *"--airspeed 40 --altitude 100 --json".split()
    )
    assert code == 0 and json.loads(out)["alpha_rad"] > 0
    (line,) = err.strip().splitlines()
    assert line.startswith("gffsim: warning: ") and "Cm_alpha_per_rad" in line
    # Cm = 0 by hand with the reversed slope: Cm0 + Cm_a alpha + Cm_de de = 0
    data = json.loads(out)
    assert data["elevator_rad"] == pytest.approx(
        -(CM0 + 0.0121 * data["alpha_rad"]) / CM_DE, abs=1e-9
    )


def test_simulate_never_overwrites_the_aircraft_file(capsys, tmp_path):
    model = tmp_path / "mine.toml"
    model.write_text(GFF14_TEXT, encoding="utf-8")
    code, _, err = run(
        capsys,
        *f"{SIMULATE} --aircraft {model}".split(),
        "--out",
        str(model),
    )
    assert code == 2 and "overwrite an input" in err
    assert model.read_text(encoding="utf-8") == GFF14_TEXT


def test_help_explains_every_command(capsys):
    for command in ([], ["trim"], ["simulate"], ["paper"], ["modes"], ["envelope"], ["aircraft"]):
        code, out, _ = run(capsys, *command, "--help")
        assert code == 0 and "Usage: gffsim" in out
    _, out, _ = run(capsys, "simulate", "--help")
    for option in ("--maneuver", "--amplitude-deg", "--start", "--width", "--rate", "--plot"):
        assert option in out


def test_help_speaks_of_the_paper_not_of_a_seed(capsys):
    for command in ([], ["trim"], ["simulate"], ["paper"], ["modes"], ["envelope"]):
        _, out, _ = run(capsys, *command, "--help")
        words = " ".join(out.split()).lower()
        assert "seed eq" not in words and "the seed" not in words and "pinned" not in words
        assert "issue" not in words
    _, out, _ = run(capsys, "paper", "--help")
    assert "the paper (COB-2021-1010)" in " ".join(out.split())


def test_the_aircraft_group_is_registered(capsys):
    assert "aircraft" in cli_module.cli.commands
    code, out, err = run(capsys, "aircraft", "list")
    assert code == 0, err
    assert {line.split()[0] for line in out.splitlines() if line.strip()} >= {"gff14"}
    _, out, _ = run(capsys, "--help")
    assert "aircraft" in out


def test_a_fresh_process_gets_one_line_and_the_exit_code(tmp_path):
    # python -m gffsim in a fresh process: exit code and stderr exactly as a user sees them
    done = subprocess.run(
        [sys.executable, "-m", "gffsim", "trim", "--airspeed", "15", "--altitude", "100"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert done.returncode == 1
    assert done.stderr.startswith("gffsim: error: no trim at 15 m/s") and done.stdout == ""


# --- modes ----------------------------------------------------------------------------------


def hand_short_period(alpha: float, thrust: float, elevator: float, altitude_m: float = 100.0):
    """The short-period root of a 4-state (V, alpha, theta, q) model written out by hand.

    The equations of motion of the paper (eqs 9-12, 16-19) at constant density; the Jacobian by
    central differences; the short period is the pair of roots of largest modulus.
    """
    rho = isa_density(altitude_m)

    def rates(x):
        airspeed, a, theta, q = x
        qs = 0.5 * rho * airspeed**2 * AREA_M2
        cl = CL0 + CL_A * a
        cd = CD0 + K_INDUCED * cl**2
        cm = CM0 + CM_A * a + CM_DE * elevator + CM_Q * q * CHORD_M / (2 * airspeed)
        gamma = theta - a
        return np.array(
            [
                (thrust * math.cos(a) - qs * cd) / MASS_KG - G * math.sin(gamma),
                q
                - (thrust * math.sin(a) + qs * cl) / (MASS_KG * airspeed)
                + G * math.cos(gamma) / airspeed,
                q,
                qs * CHORD_M * cm / IYY_KGM2,
            ]
        )

    x0 = np.array([40.0, alpha, alpha, 0.0])
    steps = np.diag([1e-4, 1e-6, 1e-6, 1e-6])
    jacobian = np.column_stack([(rates(x0 + h) - rates(x0 - h)) / (2 * h.max()) for h in steps])
    roots = np.linalg.eigvals(jacobian)
    return roots[np.argmax(np.abs(roots))]


def test_modes_json_short_period_matches_a_hand_built_model(capsys):
    code, out, err = run(capsys, *"modes --airspeed 40 --altitude 100 --json".split())
    assert code == 0, err
    data = json.loads(out)
    for mode in ("short_period", "phugoid"):
        assert {"wn_radps", "zeta", "period_s", "time_to_half_s"} <= set(data[mode])
    root = hand_short_period(*hand_trim(40.0, 100.0))
    # the 6-state model adds altitude and distance; they move the short period by < 1e-4
    assert data["short_period"]["zeta"] == pytest.approx(-root.real / abs(root), abs=2e-4)
    assert data["short_period"]["wn_radps"] == pytest.approx(abs(root), rel=2e-4)
    assert data["short_period"]["zeta"] == pytest.approx(0.919, abs=1e-3)
    assert len(data["A"]) == 6 and len(data["A"][0]) == 6
    assert data["state_names"][1] == "alpha_rad"
    eigenvalues = np.array(data["eigenvalues"])
    assert eigenvalues.shape == (6, 2)
    np.testing.assert_allclose(
        np.sort_complex(eigenvalues[:, 0] + 1j * eigenvalues[:, 1]),
        np.sort_complex(np.linalg.eigvals(np.array(data["A"]))),
        atol=1e-12,
    )
    hq = data["handling_qualities"]
    assert hq["scale"] == 0.14 and "Froude" in hq["similarity"]
    assert hq["subscale_levels"]["A"]["short_period"] == 1


def test_modes_table_and_scale_option(capsys):
    code, out, _ = run(capsys, *"modes --airspeed 60 --altitude 0 --scale 0.5".split())
    assert code == 0
    assert "short period" in out and "Lanchester" in out and "n=0.5" in out
    assert "wn [rad/s]" in out  # units in brackets are printed, not eaten as rich markup


# --- envelope -------------------------------------------------------------------------------


def hand_low_end(altitude_m: float) -> float:
    """Lowest trim speed [m/s]: alpha at 16 deg; L + T sin(a) = W and T cos(a) = D there."""
    a = math.radians(16.0)
    cl = CL0 + CL_A * a
    cd = CD0 + K_INDUCED * cl**2
    qs = MASS_KG * G / (cl + cd * math.tan(a))
    return math.sqrt(2 * qs / (AREA_M2 * isa_density(altitude_m)))


def hand_high_end(altitude_m: float) -> float:
    """Highest trim speed [m/s]: the hand trim needs the 160 N maximum (bisection)."""
    low, high = 60.0, 200.0
    for _ in range(60):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if hand_trim(middle, altitude_m)[1] < 160.0 else (low, middle)
    return 0.5 * (low + high)


def test_envelope_writes_csv_and_plot(capsys, tmp_path):
    from matplotlib.image import imread

    csv_path, png = tmp_path / "e.csv", tmp_path / "e.png"
    command = "envelope --altitude 0 --altitude 3000 --points 5"
    code, out, err = run(capsys, *command.split(), "--csv", str(csv_path), "--plot", str(png))
    assert code == 0, err
    assert "alpha at max" in out and "thrust at max" in out
    for altitude in (0.0, 3000.0):
        row = next(
            line
            for line in out.splitlines()
            if line.split("│")[1:2] == [f" {altitude:g}" + " " * (13 - len(f"{altitude:g}"))]
        )
        cells = [c.strip() for c in row.split("│")]
        assert float(cells[2]) == pytest.approx(hand_low_end(altitude), abs=0.01)
        assert float(cells[4]) == pytest.approx(hand_high_end(altitude), abs=0.01)
    lines = csv_path.read_text().splitlines()
    assert len(lines) == 1 + 2 * (5 + 2)
    header = lines[0].split(",")
    assert header[:6] == [
        "altitude_m",
        "airspeed_mps",
        "trimmed",
        "alpha_rad",
        "elevator_rad",
        "thrust_N",
    ]
    for line in lines[1:]:
        cells = line.split(",")
        if cells[2] != "True":
            continue
        altitude, airspeed = float(cells[0]), float(cells[1])
        alpha, thrust, elevator = hand_trim(airspeed, altitude)
        assert float(cells[3]) == pytest.approx(alpha, abs=1e-7)
        assert float(cells[4]) == pytest.approx(elevator, abs=1e-7)
        assert float(cells[5]) == pytest.approx(thrust, rel=1e-6)
    pixels = imread(png)
    assert min(pixels.shape[:2]) > 300
    assert np.mean(np.any(pixels[..., :3] < 0.9, axis=-1)) > 0.02


def test_envelope_needs_an_altitude(capsys):
    code, _, err = run(capsys, "envelope")
    assert code == 2 and "--altitude" in err


def test_envelope_bounds_the_number_of_altitudes(capsys):
    args = [item for _ in range(51) for item in ("--altitude", "0")]
    code, _, err = run(capsys, "envelope", *args)
    assert code == 2 and "at most 50" in one_error_line(err)


# --- the flight-test options ----------------------------------------------------------------


def test_simulate_with_every_option_off_equals_the_api(capsys, tmp_path):
    from gffsim import doublet, load_aircraft, simulate, trim

    csv_path = tmp_path / "core.csv"
    command = f"{SIMULATE} --maneuver doublet --amplitude-deg 1 --start 1 --width 0.5"
    assert run(capsys, *command.split(), "--out", str(csv_path))[0] == 0
    aircraft = load_aircraft()
    reference = simulate(
        aircraft, trim(aircraft, 40.0, 100.0), 5.0, elevator=doublet(math.radians(1.0), 1.0, 0.5)
    )
    np.testing.assert_allclose(
        np.loadtxt(csv_path, delimiter=",", skiprows=1), reference.table(), rtol=0, atol=1e-12
    )


def test_simulate_with_every_option_on(capsys, tmp_path):
    csv_path = tmp_path / "rehearsal.csv"
    command = (
        f"{SIMULATE} --maneuver doublet --engine --burn-fuel --actuator "
        "--turbulence light --gust w:2:2:1 --sensors --seed 4"
    )
    code, _, err = run(capsys, *command.split(), "--out", str(csv_path))
    assert code == 0, err
    header = csv_path.read_text().splitlines()[0].split(",")
    assert header[:9] == list(CSV_COLUMNS)
    for column in (
        "nz_g",
        "elevator_cmd_rad",
        "throttle_cmd",
        "fuel_burned_kg",
        "gust_w_mps",
        "alpha_meas_rad",
        "airspeed_meas_mps",
        "nz_meas_g",
    ):
        assert column in header
    again = tmp_path / "again.csv"
    assert run(capsys, *command.split(), "--out", str(again))[0] == 0
    assert again.read_text() == csv_path.read_text()  # the same seed repeats the run


@pytest.mark.parametrize(
    ("options", "fragment"),
    [
        ("--gust w:2:x:1", "COMPONENT:AMPLITUDE_MPS:START_S:DURATION_S"),
        ("--gust q:2:1:1", "component 'q'"),
        ("--gust w:1e300:1:1", "amplitude 1e+300 m/s is outside -30 to 30"),
        ("--gust w:nan:1:1", "amplitude nan m/s is outside"),
        ("--gust w:2:1:1e-300", "duration 1e-300 s is outside 0.01 to 600"),
        ("--gust w:2:inf:1", "start inf s is outside 0 to 1800"),
        ("--burn-fuel", "--burn-fuel needs --engine"),
        ("--turbulence gale", "'--turbulence'"),
        ("--turbulence-ramp 2", "--turbulence-ramp needs --turbulence"),
        ("--seed -3", "'--seed'"),
    ],
)
def test_bad_flight_test_options(capsys, tmp_path, options, fragment):
    code, _, err = run(capsys, *f"{SIMULATE} {options}".split(), "--out", str(tmp_path / "x.csv"))
    assert code == 2 and fragment in one_error_line(err)


def test_echoed_user_text_stays_on_one_line(capsys, tmp_path):
    code, _, err = run(
        capsys, *SIMULATE.split(), "--out", str(tmp_path / "x.csv"), "--gust", "w\n:1:1:1"
    )
    assert code == 2 and r"--gust 'w\n:1:1:1'" in one_error_line(err)
    # a name with square brackets is printed as written, not eaten as terminal markup
    model = tmp_path / "named.toml"
    model.write_text(GFF14_TEXT.replace('name = "gff14"', 'name = "gff[bold]14"'), "utf-8")
    code, out, err = run(
        capsys, "trim", "--aircraft", str(model), *"--airspeed 40 --altitude 0".split()
    )
    assert code == 0, err
    assert "Trim of gff[bold]14" in out


# --- hostile input: every float option, every output ----------------------------------------

# every float option of the commands in cli.py: a value inside its range, and one outside
FLOAT_OPTIONS = [
    ("trim --altitude 100", "--airspeed", "40", "400"),
    ("trim --airspeed 40", "--altitude", "100", "-1"),
    ("trim --airspeed 40 --altitude 100", "--gamma-deg", "1", "61"),
    ("simulate --airspeed 40 --altitude 100", "--duration", "1", "1e9"),
    (SIMULATE, "--rate", "50", "1e12"),
    (SIMULATE, "--amplitude-deg", "1", "1e300"),
    (f"{SIMULATE} --maneuver pulse", "--start", "1", "1e300"),
    (f"{SIMULATE} --maneuver pulse", "--width", "0.5", "1e-300"),
    (f"{SIMULATE} --engine --throttle-maneuver pulse", "--throttle-amplitude", "0.1", "2"),
    (f"{SIMULATE} --engine --throttle-maneuver pulse", "--throttle-start", "1", "-1"),
    (f"{SIMULATE} --engine --throttle-maneuver pulse", "--throttle-width", "1", "1e9"),
    (f"{SIMULATE} --turbulence light", "--turbulence-ramp", "1", "1e9"),
    ("modes --airspeed 40 --altitude 100", "--scale", "0.5", "2"),
    ("envelope --points 3", "--altitude", "0", "1e308"),
    ("envelope --altitude 0 --points 3", "--gamma-deg", "0", "-90"),
    (f"{SIMULATE} --pilot hold", "--pilot-bandwidth", "2.5", "9"),
    (f"{SIMULATE} --pilot crossover", "--pilot-delay", "0.2", "1"),
]


def test_every_float_option_is_finite_and_bounded():
    checked = set()
    for name in ("trim", "simulate", "paper", "modes", "envelope"):
        for param in cli_module.cli.commands[name].params:
            if isinstance(param.type, click.types.FloatParamType):
                assert isinstance(param.type, FiniteFloat), (name, param.name)
                assert param.type.min is not None and param.type.max is not None, param.name
                checked.add((name, param.opts[0]))
    # each is refused below through at least one command (the shared ones through trim)
    assert {option for _, option in checked} == {option for _, option, _, _ in FLOAT_OPTIONS}


@pytest.mark.parametrize(("command", "option", "good", "outside"), FLOAT_OPTIONS)
@pytest.mark.parametrize("kind", ["nan", "inf", "-inf", "outside"])
def test_float_options_refuse_nan_inf_and_out_of_range(
    capsys, tmp_path, monkeypatch, command, option, good, outside, kind
):
    monkeypatch.chdir(tmp_path)
    value = outside if kind == "outside" else kind
    out = ["--out", "x.csv"] if command.startswith("simulate") else []
    code, _, err = run(capsys, *command.split(), option, value, *out)
    line = one_error_line(err)
    assert code == 2 and f"'{option}'" in line
    assert ("not a finite number" if kind != "outside" else "not in the range") in line
    assert list(tmp_path.iterdir()) == []


def test_the_longest_run_is_documented_and_a_longer_one_refused(capsys, tmp_path):
    _, out, _ = run(capsys, "simulate", "--help")
    assert "0<x<=1800" in " ".join(out.split())
    code, _, err = run(
        capsys, *f"{SIMULATE} --duration 1800 --rate 1000".split(), "--out", str(tmp_path / "x.csv")
    )
    assert code == 2 and "1,800,001 samples; at most 1,000,000" in one_error_line(err)


def bad_output_paths(tmp_path, suffix):
    """Output paths that must be refused before the work, with the reason given."""
    (tmp_path / "afile").write_text("x")
    cases = {
        f"/proc/out{suffix}": "cannot write",
        str(tmp_path / ("n" * 300 + suffix)): "longer than",
        str(tmp_path / "afile" / f"out{suffix}"): "is not a folder",
        str(tmp_path / "missing" / f"out{suffix}"): "does not exist",
        str(tmp_path): "is a folder",
    }
    if suffix == ".csv":
        cases["/dev/full"] = "not a regular file"
    if os.geteuid() != 0:  # root may write in a read-only folder
        readonly = tmp_path / "ro"
        readonly.mkdir(exist_ok=True)
        readonly.chmod(0o500)
        cases[str(readonly / f"out{suffix}")] = "cannot write"
    return cases


@pytest.mark.parametrize(
    ("command", "option", "other"),
    [
        (SIMULATE, "--out", ("--plot", "ok.png")),
        (SIMULATE, "--plot", ("--out", "ok.csv")),
        ("envelope --altitude 0 --points 3", "--csv", ("--plot", "ok.png")),
        ("envelope --altitude 0 --points 3", "--plot", ("--csv", "ok.csv")),
    ],
)
def test_bad_output_paths_are_refused_before_the_work(
    capsys, tmp_path, monkeypatch, command, option, other
):
    monkeypatch.setattr(cli_module, "load_aircraft", lambda *_: pytest.fail("work started"))
    suffix = ".png" if option == "--plot" else ".csv"
    cases = bad_output_paths(tmp_path, suffix)
    before = sorted(tmp_path.iterdir())
    for path, reason in cases.items():
        code, _, err = run(
            capsys, *command.split(), option, path, other[0], str(tmp_path / other[1])
        )
        line = one_error_line(err)
        assert code == 2 and f"{option} " in line and reason in line, line
    assert sorted(tmp_path.iterdir()) == before  # nothing written, no temporary files


@pytest.mark.parametrize(
    ("command", "first", "second", "result_type"),
    [
        (SIMULATE, "--out", "--plot", SimulationResult),
        ("envelope --altitude 0 --points 3", "--csv", "--plot", None),
    ],
)
def test_when_the_second_output_fails_the_first_is_not_left_behind(
    capsys, tmp_path, monkeypatch, command, first, second, result_type
):
    if result_type is None:
        from gffsim.analysis.envelope import TrimEnvelope as result_type
    existing = tmp_path / "old.csv"
    existing.write_text("an older result\n")

    def full_disk(self, path, **_):
        path.write_bytes(b"half a pic")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(result_type, "plot", full_disk)
    code, _, err = run(
        capsys, *command.split(), first, str(existing), second, str(tmp_path / "p.png")
    )
    line = one_error_line(err)
    assert code == 2 and "No space left on device" in line and "nothing was written" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.csv"]  # no temporary file left
    assert existing.read_text() == "an older result\n"  # and the old file untouched


@pytest.mark.parametrize(
    ("command", "code", "fragment"),
    [
        ("trim --airspeed 1e300 --altitude 100", 2, "'--airspeed'"),
        ("trim --airspeed 320 --altitude 11000", 1, "Mach 1.08"),
        (f"{SIMULATE} --rate 1e12 --out x.csv", 2, "'--rate'"),
        (f"{SIMULATE} --out x.csv --plot x.xyz", 2, "unknown figure format"),
        (f"{SIMULATE} --out x.png --plot x.png", 2, "another output"),
        ("envelope --altitude 0 --csv e.csv --plot e.csv", 2, "another output"),
    ],
)
def test_no_input_ends_in_an_internal_error(capsys, tmp_path, monkeypatch, command, code, fragment):
    monkeypatch.chdir(tmp_path)
    got, _, err = run(capsys, *command.split())
    assert got == code and fragment in one_error_line(err)
    assert list(tmp_path.iterdir()) == []  # nothing written before the refusal


def test_a_model_file_that_is_not_text(capsys, tmp_path):
    bad = tmp_path / "binary.toml"
    bad.write_bytes(b"\xff\xfe\x00mass")
    code, _, err = run(
        capsys, "trim", "--aircraft", str(bad), "--airspeed", "40", "--altitude", "0"
    )
    assert code == 2 and "UTF-8" in one_error_line(err)


def test_plain_gffsim_and_every_group_alone_print_their_help(capsys):
    for command in ([], ["tunnel"], ["aircraft"]):
        code, out, err = run(capsys, *command)
        assert code == 0 and err == "" and "Usage: gffsim" in out


def test_other_libraries_warnings_do_not_reach_the_user(capsys, monkeypatch):
    """A library's DeprecationWarning or UserWarning speaks to developers: the CLI drops it
    (stderr stays empty), while a GffsimWarning is printed as one line."""
    import warnings

    real_trim = cli_module.trim

    def noisy_trim(*args, **kwargs):
        warnings.warn("pyparsing name deprecated", DeprecationWarning, stacklevel=1)
        warnings.warn("tight_layout not applied", UserWarning, stacklevel=1)
        return real_trim(*args, **kwargs)

    monkeypatch.delenv("GFFSIM_DEBUG", raising=False)
    monkeypatch.setattr(cli_module, "trim", noisy_trim)
    code, out, err = run(capsys, "trim", *"--airspeed 40 --altitude 100 --json".split())
    assert code == 0 and json.loads(out)["airspeed_mps"] == 40.0
    assert err == ""


def test_an_argument_error_names_the_program_once(capsys):
    code, out, err = run(capsys, "tunnel", "reduce", "--linear-tolerance", "nan")
    assert code == 2 and out == ""
    assert err.startswith("gffsim: error: tunnel reduce: Invalid value for '--linear-tolerance'")
    assert err.count("gffsim") == 1


def test_a_gust_after_the_end_of_the_run_is_refused_like_a_late_manoeuvre(capsys, tmp_path):
    out = tmp_path / "run.csv"
    args = ["simulate", *"--airspeed 40 --altitude 100 --duration 60".split(), "--out", str(out)]
    code, _, err = run(capsys, *args, "--gust", "w:3:100:1")
    assert code == 2 and not out.exists()
    assert err.strip() == (
        "gffsim: error: --gust 'w:3:100:1': starts at 100 s, at or after the end of the run "
        "(--duration 60 s)"
    )
    code, _, err = run(capsys, *args, "--maneuver", "doublet", "--start", "61")
    assert code == 2 and "after the end of the run" in err


# --- simulate --maneuver file:CSV ---------------------------------------------------------------


def _input_csv(path, text):
    path.write_text(text, encoding="utf-8")
    return f"file:{path}"


def test_simulate_flies_a_file_of_samples_like_its_manoeuvre(capsys, tmp_path):
    # a doublet of 1 deg from 1 s, half-period 0.5 s, written at 100 Hz; the file's run and the
    # named manoeuvre's run agree to 1e-8 rad
    t = np.arange(0.0, 5.0, 0.01)
    elevator = np.where((t >= 1.0) & (t < 1.5), 1.0, np.where((t >= 1.5) & (t < 2.0), -1.0, 0.0))
    rows = "".join(f"{a:.2f},{math.radians(b)!r}\n" for a, b in zip(t, elevator, strict=True))
    maneuver = _input_csv(tmp_path / "in.csv", "time_s,elevator_rad\n" + rows)
    code, out, err = run(
        capsys, *SIMULATE.split(), "--maneuver", maneuver, "--out", str(tmp_path / "a.csv")
    )
    assert code == 0 and err == "" and "wrote" in out
    args = [*SIMULATE.split(), "--maneuver", "doublet", "--out", str(tmp_path / "b.csv")]
    assert run(capsys, *args)[0] == 0
    a = np.genfromtxt(tmp_path / "a.csv", delimiter=",", names=True)
    b = np.genfromtxt(tmp_path / "b.csv", delimiter=",", names=True)
    assert np.abs(a["alpha_rad"] - b["alpha_rad"]).max() < 1e-8
    assert a["elevator_rad"].max() - a["elevator_rad"][0] == pytest.approx(math.radians(1.0))


def test_simulate_file_throttle_is_an_increment_over_trim(capsys, tmp_path):
    # the throttle column means what --throttle-amplitude means: 0.1 over the trim throttle
    rows = "".join(f"{k / 10:g},0,{0.1 if k >= 10 else 0.0:g}\n" for k in range(50))
    maneuver = _input_csv(tmp_path / "in.csv", "time_s,elevator_rad,throttle\n" + rows)
    out_a, out_b = tmp_path / "a.csv", tmp_path / "b.csv"
    assert (
        run(capsys, *SIMULATE.split(), "--engine", "--maneuver", maneuver, "--out", str(out_a))[0]
        == 0
    )
    step_args = "--engine --throttle-maneuver step --throttle-start 1 --throttle-amplitude 0.1"
    assert run(capsys, *SIMULATE.split(), *step_args.split(), "--out", str(out_b))[0] == 0
    a = np.genfromtxt(out_a, delimiter=",", names=True)
    b = np.genfromtxt(out_b, delimiter=",", names=True)
    assert np.abs(a["thrust_N"] - b["thrust_N"]).max() < 1e-5
    assert a["thrust_N"][-1] > a["thrust_N"][0] + 1.0  # it really opened the throttle


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("time_s,elevator_rad\n0,0\n0.2,0\n0.1,0\n", "line 4, column time_s: 0.1 s does not come"),
        ("time_s,elevator_rad\n0,0\n0.1,nan\n", "line 3, column elevator_rad: nan is not finite"),
        ("time_s,elevator_rad\n0,0\n0.1,x\n", "line 3, column elevator_rad: 'x' is not a number"),
        ("time_s,elevator_rad\n0,0\n0.1,0.8\n", "line 3, column elevator_rad: 0.8 is outside"),
        ("time_s,throttle\n0,0\n", "line 1: no column elevator_rad"),
        ("time_s,elevator_rad,aileron\n0,0,0\n", "line 1: unknown column 'aileron'"),
        ("time_s,elevator_rad\n0,0,1\n", "line 2: 3 fields, the header has 2"),
        ("time_s,elevator_rad\n", "has a header but no rows"),
        ("", "is empty"),
        ("time_s,elevator_rad\n-1,0\n", "line 2, column time_s: -1 is outside 0 s or more"),
        ("time_s,elevator_rad,throttle\n0,0,1.5\n", "column throttle: 1.5 is outside -1 to 1"),
        ("time_s,elevator_rad\n9,0\n", "first sample at 9 s is at or after the end of the run"),
        ("time_s,elevator_rad,throttle\n0,0,0.1\n", "its throttle column needs --engine"),
        ("time_s,elevator_rad\n0,\x1b[31m\n", "'\\x1b[31m' is not a number"),
    ],
)
def test_a_bad_input_file_is_one_line_naming_the_file_line_and_column(
    capsys, tmp_path, text, fragment
):
    maneuver = _input_csv(tmp_path / "in.csv", text)
    out = tmp_path / "run.csv"
    code, _, err = run(capsys, *SIMULATE.split(), "--maneuver", maneuver, "--out", str(out))
    assert code == 2 and not out.exists()
    assert err.count("\n") == 1 and err.startswith("gffsim: error: ")
    assert "in.csv" in err and fragment in err


def test_an_input_file_beyond_the_row_limit_is_refused(capsys, tmp_path, monkeypatch):
    from gffsim import inputfile

    monkeypatch.setattr(inputfile, "MAX_INPUT_ROWS", 100)
    rows = "".join(f"{k / 100:g},0\n" for k in range(101))
    maneuver = _input_csv(tmp_path / "in.csv", "time_s,elevator_rad\n" + rows)
    code, _, err = run(
        capsys, *SIMULATE.split(), "--maneuver", maneuver, "--out", str(tmp_path / "o.csv")
    )
    assert code == 2 and "more than 100 rows (line 102)" in err


def test_an_input_file_is_never_overwritten_and_must_be_a_regular_file(capsys, tmp_path):
    maneuver = _input_csv(tmp_path / "in.csv", "time_s,elevator_rad\n0,0\n")
    code, _, err = run(
        capsys, *SIMULATE.split(), "--maneuver", maneuver, "--out", str(tmp_path / "in.csv")
    )
    assert code == 2 and "would overwrite an input file" in err
    assert (tmp_path / "in.csv").read_text() == "time_s,elevator_rad\n0,0\n"
    code, _, err = run(
        capsys,
        *SIMULATE.split(),
        "--maneuver",
        f"file:{tmp_path}",
        "--out",
        str(tmp_path / "o.csv"),
    )
    assert code == 2 and err.count("\n") == 1 and "is a folder, not a file" in err


def test_interpolation_is_only_for_a_file_and_a_short_file_warns(capsys, tmp_path):
    code, _, err = run(
        capsys, *SIMULATE.split(), "--interpolation", "linear", "--out", str(tmp_path / "o.csv")
    )
    assert code == 2 and "--interpolation applies to --maneuver file:CSV only" in err
    maneuver = _input_csv(tmp_path / "in.csv", "time_s,elevator_rad\n0,0\n1,0.01\n")
    args = [*SIMULATE.split(), "--maneuver", maneuver, "--interpolation", "linear"]
    code, _, err = run(capsys, *args, "--out", str(tmp_path / "o.csv"))
    assert code == 0
    assert err.strip() == (
        f"gffsim: warning: --maneuver file:{tmp_path / 'in.csv'}: its last sample is at 1 s, "
        "before the end of the run (5 s); its last values hold until then"
    )
    run_csv = np.genfromtxt(tmp_path / "o.csv", delimiter=",", names=True)
    # linear: half-way between the samples at 0.5 s, 0.005 rad over the trim elevator
    rise = run_csv["elevator_rad"] - run_csv["elevator_rad"][0]
    assert rise[50] == pytest.approx(0.005, abs=1e-15) and rise[-1] == pytest.approx(0.01)


def test_the_model_file_limits_are_the_ones_the_engine_and_servo_work_to(capsys, tmp_path):
    """[propulsion] thrust_max_N and [controls] elevator limits drive --engine and --actuator.

    By hand, with T_max = 200 N: the trim throttle is (T0 - 7) / 193, a +0.8 step commands
    T0 + 0.8 x 193 = T0 + 154.4 N (above the 160 N of the stock file), reached through the
    1.2 s spool lag; with the elevator limited to +-10 deg, a +20 deg step from the 8 deg trim
    stops at +10 deg (the stock file's servo would go on to 25 deg).
    """
    model = tmp_path / "strong.toml"
    text = GFF14_TEXT.replace("thrust_max_N = 160.0", "thrust_max_N = 200.0")
    text = text.replace("elevator_min_deg = -25.0", "elevator_min_deg = -10.0")
    text = text.replace("elevator_max_deg = 25.0", "elevator_max_deg = 10.0")
    model.write_text(text, encoding="utf-8")
    csv = tmp_path / "strong.csv"
    command = (
        f"{SIMULATE} --aircraft {model} --engine --throttle-maneuver step "
        "--throttle-amplitude 0.8 --throttle-start 1"
    )
    code, _, err = run(capsys, *command.split(), "--out", str(csv))
    assert code == 0, err
    header, table = read_csv(csv)
    t, thrust = table[:, 0], table[:, header.index("thrust_N")]
    _, thrust_trim, _ = hand_trim(40.0, 100.0)
    base = (thrust_trim - 7.0) / (200.0 - 7.0)
    np.testing.assert_allclose(table[t < 1.0, header.index("throttle_cmd")], base, rtol=1e-9)
    target = thrust_trim + 0.8 * 193.0
    expected = np.where(
        t < 1.0, thrust_trim, target - (target - thrust_trim) * np.exp(-(t - 1) / 1.2)
    )
    np.testing.assert_allclose(thrust, expected, rtol=1e-6)
    assert thrust[-1] > 160.0
    servo = tmp_path / "servo.csv"
    command = (
        "simulate --airspeed 40 --altitude 100 --duration 1 "
        f"--aircraft {model} --actuator --maneuver step --amplitude-deg 20 --start 0.2"
    )
    code, _, err = run(capsys, *command.split(), "--out", str(servo))
    assert code == 0, err
    header, table = read_csv(servo)
    elevator = table[:, header.index("elevator_rad")]
    assert elevator.max() <= math.radians(10.0) + 1e-9
    assert elevator[-1] == pytest.approx(math.radians(10.0), abs=math.radians(0.01))
    assert table[-1, header.index("elevator_cmd_rad")] > math.radians(25.0)


def test_simulate_method_adaptive_agrees_with_the_compiled_default(tmp_path):
    import numpy as np

    from gffsim.cli import main

    outputs = {}
    for method in ("rk4", "adaptive"):
        out = tmp_path / f"{method}.csv"
        args = ["simulate", "--airspeed", "40", "--altitude", "100", "--duration", "5"]
        args += ["--maneuver", "doublet", "--out", str(out)]
        assert main([*args, "--method", method]) == 0
        outputs[method] = np.genfromtxt(out, delimiter=",", names=True)
    difference = outputs["rk4"]["alpha_rad"] - outputs["adaptive"]["alpha_rad"]
    assert np.ptp(outputs["rk4"]["alpha_rad"]) > 1e-3 and np.abs(difference).max() < 1e-6


# --- simulate --pilot -------------------------------------------------------------------------


def test_simulate_pilot_hold_brings_a_gust_back_and_writes_its_commands(capsys, tmp_path):
    """The hold (docs/pilot.md) against fixed controls: a 3 m/s vertical 1-cosine gust at 5 s
    leaves the fixed-controls aircraft off its altitude; held, it is back within 5 cm and
    2 cm/s 30 s later, and the CSV carries the pilot's own commands."""
    base = f"{SIMULATE} --duration 40 --rate 10 --engine --actuator --gust w:3:5:1"
    code, out, _ = run(capsys, *f"{base} --pilot hold --out {tmp_path / 'held.csv'}".split())
    assert code == 0 and "pilot: attitude hold 2.5 rad/s, zeta 0.7" in out
    assert "settling time 13.7 s" in out
    code, _, _ = run(capsys, *f"{base} --out {tmp_path / 'fixed.csv'}".split())
    assert code == 0
    header, held = read_csv(tmp_path / "held.csv")
    _, fixed = read_csv(tmp_path / "fixed.csv")
    assert header[-2:] == ["pilot_elevator_rad", "pilot_throttle"]
    t = held[:, 0]
    late = t >= 36.0
    h, v = header.index("altitude_m"), header.index("airspeed_mps")
    assert np.max(np.abs(held[late, h] - 100.0)) < 0.05
    assert np.max(np.abs(held[late, v] - 40.0)) < 0.02
    assert np.min(np.abs(fixed[late, h] - 100.0)) > 0.5
    # the pilot's elevator is its increment: zero before the gust, moved by it
    pilot = held[:, header.index("pilot_elevator_rad")]
    assert np.all(pilot[t < 5.0] == 0.0) and np.ptp(pilot) > 1e-3


@pytest.mark.parametrize(
    ("options", "fragment"),
    [
        ("--pilot-bandwidth 3", "--pilot-bandwidth needs --pilot"),
        ("--pilot hold --pilot-delay 0.2", "--pilot-delay is the crossover pilot's"),
        ("--pilot crossover --pilot-delay 0.25", "--pilot-delay 0.25: not a whole number"),
        ("--pilot hold --pilot-bandwidth 9", "'--pilot-bandwidth': 9.0 is not in the range"),
        ("--pilot hold --pilot-bandwidth nan", "'--pilot-bandwidth'"),
        ("--pilot hold --method adaptive", "--pilot flies with --method rk4"),
        ("--pilot autopilot", "'--pilot'"),
    ],
)
def test_bad_pilot_options(capsys, tmp_path, options, fragment):
    command = f"{SIMULATE} {options} --out {tmp_path / 'x.csv'}"
    code, _, err = run(capsys, *command.split())
    assert code == 2 and fragment in one_error_line(err)
    assert list(tmp_path.iterdir()) == []
