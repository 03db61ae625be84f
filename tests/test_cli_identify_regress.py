"""``gffsim identify regress`` on a simulate CSV of gff14 (no noise): the regression recovers
the model file's own derivatives (a second source), and bad input is one line with exit 2."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from gffsim.cli import main
from gffsim.inputs import Sampled
from gffsim.simulate import simulate
from gffsim.trim import trim


def _smooth_input(duration_s, frequencies_hz, amplitude_rad, phase=0.0):
    # 1 s at trim (the reference of --first-sample-reference), then smooth (sum of sines, faded
    # in over 1 s, linear between samples) so that the pitch
    # acceleration derived from q is accurate; low frequencies keep the 5-point derivative's
    # bias small
    t = np.arange(0.0, duration_s + 1e-9, 0.01)
    u = (
        sum(np.sin(2 * np.pi * f * t + phase + k) for k, f in enumerate(frequencies_hz))
        * amplitude_rad
    )
    return Sampled(t, u * np.clip(t - 1.0, 0.0, 1.0), interpolation="linear")


@pytest.fixture(scope="module")
def flights(gff14, tmp_path_factory):
    folder = tmp_path_factory.mktemp("regress")
    start = trim(gff14, airspeed_mps=40.0, altitude_m=100.0)
    paths = []
    for name, frequencies, phase in (("a", (0.3, 0.7, 1.2), 0.0), ("b", (0.25, 0.9), 2.0)):
        run = simulate(
            gff14, start, 12.0, elevator=_smooth_input(12.0, frequencies, math.radians(0.3), phase)
        )
        path = folder / f"{name}.csv"
        run.to_csv(path)
        paths.append(path)
    return start, paths


def regress(capsys, *args):
    code = main(["identify", "regress", *map(str, args)])
    out, err = capsys.readouterr()
    return code, out, err


def test_cm_recovers_the_model_files_derivatives(capsys, gff14, flights):
    _, (path, _) = flights
    code, out, err = regress(
        capsys, path, "--response", "Cm", "--regressors", "alpha_rad,qhat,elevator_rad", "--json"
    )
    assert code == 0, err
    result = json.loads(out)
    p = result["parameters"]
    assert set(p) == {"alpha_rad", "qhat", "elevator_rad", "bias"}
    assert set(p["qhat"]) == {"value", "std_error", "std_error_white"}
    aero = gff14.aero
    # gff14.toml: Cm = Cm0 + Cm_alpha alpha + Cm_delta_e delta_e + Cm_q qhat, exactly
    # (measured: within 0.6 %, 0.3 %, 0.1 % and 1.4 %; what is left is the bias of the
    # 5-point derivative that gives the pitch acceleration, not noise)
    assert p["qhat"]["value"] == pytest.approx(aero.cm_q_per_rad, rel=0.01)
    assert p["elevator_rad"]["value"] == pytest.approx(aero.cm_delta_e_per_rad, rel=0.005)
    assert p["bias"]["value"] == pytest.approx(aero.cm0, rel=0.005)
    # Cm_alpha is small (-0.0121) and the weakest identified
    assert p["alpha_rad"]["value"] == pytest.approx(aero.cm_alpha_per_rad, rel=0.03)
    assert result["r_squared"] > 0.999
    assert all(v["std_error"] > v["std_error_white"] for v in p.values())


def test_cz_recovers_the_lift_curve_and_the_trim_reference(capsys, gff14, flights):
    start, (path, _) = flights
    code, out, err = regress(
        capsys,
        path,
        "--response", "CZ",
        "--regressors", "alpha_rad,qhat,elevator_rad",
        "--first-sample-reference",
        "--json",
    )  # fmt: skip
    assert code == 0, err
    result = json.loads(out)
    p = result["parameters"]
    # the model file's closed form: CZ = -CL cos(alpha) - CD sin(alpha) (body z, thrust along
    # x), CL = CL0 + CL_alpha alpha, CD = CD0 + k CL^2; its slope at the trim alpha
    a, k = gff14.aero, gff14.induced_drag_factor

    def cz(alpha):
        cl = a.cl0 + a.cl_alpha_per_rad * alpha
        return -cl * math.cos(alpha) - (a.cd0 + k * cl**2) * math.sin(alpha)

    alpha = float(start.alpha_rad)
    cl = a.cl0 + a.cl_alpha_per_rad * alpha
    cd = a.cd0 + k * cl**2
    slope = (
        -a.cl_alpha_per_rad * math.cos(alpha)
        + cl * math.sin(alpha)
        - 2 * k * cl * a.cl_alpha_per_rad * math.sin(alpha)
        - cd * math.cos(alpha)
    )
    assert p["alpha_rad"]["value"] == pytest.approx(slope, rel=0.002)
    # no lift from q or the elevator in gff14's model
    assert abs(p["qhat"]["value"]) < 0.01
    assert abs(p["elevator_rad"]["value"]) < 0.001
    # the reference is the start (the trim, smoothed), and the bias is CZ there
    reference = result["first_sample_reference"]
    assert reference["alpha_rad"] == pytest.approx(alpha, abs=1e-3)
    assert reference["elevator_rad"] == pytest.approx(float(start.elevator_rad), abs=1e-3)
    assert p["bias"]["value"] == pytest.approx(cz(reference["alpha_rad"]), rel=2e-4)


def test_stepwise_and_prediction_on_a_second_flight(capsys, gff14, flights):
    _, (first, second) = flights
    code, out, err = regress(
        capsys,
        first,
        "--response", "Cm",
        "--stepwise", "alpha_rad,qhat,elevator_rad,alpha_rad*elevator_rad,alpha_rad^2",
        "--first-sample-reference",
        "--predict", second,
        "--json",
    )  # fmt: skip
    assert code == 0, err
    result = json.loads(out)
    assert {"qhat", "elevator_rad"} <= set(result["stepwise"]["selected"])
    steps = result["stepwise"]["steps"]
    assert steps[0]["action"] == "start"
    chosen = steps[result["stepwise"]["chosen_step"]]
    assert chosen["pse"] == min(s["pse"] for s in steps)
    prediction = result["prediction"]
    assert prediction["bias_reestimated"] is True
    # the same aircraft in another flight: the model predicts it nearly perfectly
    assert prediction["r_squared"] > 0.999
    assert prediction["fit_error"] < 5 * result["fit_error"]
    # each flight starts at the same trim, where Cm = 0: both biases about 0
    assert abs(prediction["bias"]) < 1e-4


def test_readable_table(capsys, flights):
    _, (path, _) = flights
    code, out, _ = regress(capsys, path, "--response", "Cm", "--regressors", "alpha_rad,qhat")
    assert code == 0
    assert "std error" in out and "bias" in out and "R^2" in out
    _, (first, second) = flights
    code, out, _ = regress(
        capsys, first, "--response", "Cm", "--stepwise", "alpha_rad,qhat,elevator_rad",
        "--predict", second,
    )  # fmt: skip
    assert code == 0
    assert "chosen (least PSE): alpha_rad, qhat, elevator_rad" in out
    assert "prediction on" in out and "bias re-estimated" in out


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--response", "Cm", "--regressors", "alpha_rad,flap_rad"], "no channel 'flap_rad'"),
        (["--response", "Cm", "--regressors", "alpha_rad^x"], "a power is a whole number"),
        (["--response", "Cm", "--regressors", "alpha_rad,,qhat"], "none empty"),
        (["--response", "Cm"], "give --regressors"),
        (["--response", "Cm", "--regressors", "qhat", "--stepwise", "qhat"], "one"),
        (["--response", "Cm", "--regressors", "qhat", "--from", "5", "--to", "2"], "after"),
        (["--response", "Cm", "--regressors", "qhat", "--from", "20"], "fewer than 2 samples"),
        (["--response", "Cm", "--regressors", "alpha_rad,Cm"], "also among the regressors"),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, flights, args, words):
    _, (path, _) = flights
    code, out, err = regress(capsys, path, *args)
    assert code == 2
    assert words in err and len(err.strip().splitlines()) == 1 and not out


def test_missing_file_is_exit_2(capsys, tmp_path):
    code, _, err = regress(
        capsys, tmp_path / "none.csv", "--response", "Cm", "--regressors", "qhat"
    )
    assert code == 2 and "none.csv" in err


def test_samples_in_a_gap_are_left_out_and_said(capsys, flights, tmp_path):
    _, (path, _) = flights
    lines = path.read_text().splitlines()
    column = lines[0].split(",").index("alpha_rad")
    rows = [line.split(",") for line in lines[1:]]
    for row in rows[300:320]:  # 0.2 s without alpha
        row[column] = ""
    gapped = tmp_path / "gap.csv"
    gapped.write_text("\n".join([lines[0], *(",".join(r) for r in rows)]) + "\n")
    args = ["--response", "Cm", "--regressors", "alpha_rad,qhat,elevator_rad", "--json"]
    code, out, err = regress(capsys, gapped, *args)
    assert code == 0, err
    assert "20 samples inside gaps" in err
    result = json.loads(out)
    assert result["data"]["samples"] == len(rows) - 20
    assert result["data"]["samples_in_gaps_left_out"] == 20
    _, whole, _ = regress(capsys, path, *args)
    for name, estimate in json.loads(whole)["parameters"].items():
        assert result["parameters"][name]["value"] == pytest.approx(estimate["value"], rel=1e-3)


def test_a_stepped_elevator_without_the_servo_is_warned_and_the_servo_cures_it(
    capsys, gff14, tmp_path
):
    # a 1 deg doublet: without the servo its steps reach the differentiated pitch rate half a
    # sample late (Cm_q comes out about 30 % low), which the command says; flown through the
    # servo (a lag, as on the aircraft) the regression recovers the model file's Cm_q
    words = "sees each step half a sample late"
    cm_q = {}
    for label, extra in (("steps", []), ("servo", ["--actuator"])):
        path = tmp_path / f"{label}.csv"
        assert main(["simulate", "--airspeed", "40", "--altitude", "100", "--duration", "20",
                     "--maneuver", "doublet", "--out", str(path), *extra]) == 0  # fmt: skip
        capsys.readouterr()
        code, out, err = regress(
            capsys, path, "--response", "Cm", "--regressors", "alpha_rad,qhat,elevator_rad",
            "--json",
        )  # fmt: skip
        assert code == 0
        found = json.loads(out)
        assert (words in err) == (label == "steps")
        assert any(words in w for w in found["warnings"]) == (label == "steps")
        cm_q[label] = found["parameters"]["qhat"]["value"]
    assert cm_q["servo"] == pytest.approx(gff14.aero.cm_q_per_rad, rel=0.03)
    assert cm_q["steps"] > 1.15 * gff14.aero.cm_q_per_rad  # less damping than the truth
