"""The identified model written back as a model file that every command flies."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math

import numpy as np
import pytest

import gffsim
from gffsim.cli import main
from gffsim.errors import InputError, ModelFileError
from gffsim.identification.aircraft_model import identify_aircraft
from gffsim.identification.synthetic import synthetic_flight
from gffsim.identification.update import (
    data_file_label,
    updated_aircraft,
    write_updated_aircraft,
)
from gffsim.inputs import three_two_one_one

ESTIMATE = ["Cm0", "Cm_q_per_rad", "Cm_delta_e_per_rad"]


@pytest.fixture(scope="module")
def fit():
    base = gffsim.load_aircraft("gff14")
    truth = base.replace(cm_q_per_rad=-2.0, cm_delta_e_per_rad=-0.33)
    t = np.arange(401) / 50.0
    data = synthetic_flight(truth, three_two_one_one(math.radians(0.5), 1.0, 0.3)(t), 50.0)
    result = identify_aircraft(base, data, ESTIMATE, estimate_initial_state=True)
    assert result.result.converged
    return result


def test_the_model_file_holds_the_estimates_and_their_sources(fit, tmp_path):
    raw = tmp_path / "flight.csv"
    raw.write_text("time_s\n0\n")
    label = data_file_label(raw)
    assert label == f"flight.csv, SHA-256 {hashlib.sha256(raw.read_bytes()).hexdigest()}"
    path = write_updated_aircraft(fit, tmp_path / "gff14_flight.toml", data_labels=[label])
    loaded = gffsim.load_aircraft(path)
    estimates = fit.result.parameters
    assert loaded.name == "gff14_flight"
    assert loaded.aero.cm0 == pytest.approx(estimates["Cm0"].value, rel=1e-12)
    assert loaded.aero.cm_q_per_rad == pytest.approx(estimates["Cm_q_per_rad"].value, rel=1e-12)
    # the values not estimated are the model file's
    base = gffsim.load_aircraft("gff14")
    assert loaded.aero.cl_alpha_per_rad == base.aero.cl_alpha_per_rad
    assert loaded.mass_kg == base.mass_kg
    source = loaded.sources["aerodynamics.Cm_q_per_rad"]
    e = estimates["Cm_q_per_rad"]
    assert "output-error" in source and "flight.csv, SHA-256" in source
    assert f"+- {e.std_error:.3g}" in source and f"Cramer-Rao {e.std_error_white:.3g}" in source
    assert "window 0.000 to 8.000 s" in source
    assert f"was {base.aero.cm_q_per_rad:.6g}" in source
    assert loaded.sources["aerodynamics.CL0"] == base.sources["aerodynamics.CL0"]
    assert path.read_text().startswith("# gff14_flight: gff14 with coefficients identified")


def test_every_command_flies_it(fit, tmp_path, capsys):
    path = write_updated_aircraft(fit, tmp_path / "gff14_flight.toml")
    common = ["--aircraft", str(path), "--airspeed", "40", "--altitude", "100"]
    assert main(["trim", *common, "--json"]) == 0, capsys.readouterr().err
    trimmed = json.loads(capsys.readouterr().out)
    # the trim of the file is the trim of the identified aircraft itself
    expected = gffsim.trim(fit.aircraft, 40.0, 100.0)
    assert trimmed["elevator_rad"] == pytest.approx(expected.elevator_rad, abs=1e-12)
    out = tmp_path / "run.csv"
    flags = ["--duration", "2", "--maneuver", "doublet", "--amplitude-deg", "0.5"]
    assert main(["simulate", *common, *flags, "--out", str(out)]) == 0, capsys.readouterr().err
    first = np.loadtxt(out, delimiter=",", skiprows=1, max_rows=1, usecols=(2, 7))
    # the run starts at the identified aircraft's trim: its alpha and elevator
    np.testing.assert_allclose(first, [expected.alpha_rad, expected.elevator_rad], atol=1e-12)


def test_never_over_a_file_and_never_a_fit_that_did_not_converge(fit, tmp_path):
    path = tmp_path / "gff14_flight.toml"
    path.write_text("keep me")
    with pytest.raises(ModelFileError, match="exists already"):
        write_updated_aircraft(fit, path)
    assert path.read_text() == "keep me"
    failed = dataclasses.replace(
        fit, result=dataclasses.replace(fit.result, converged=False, reason="50 iterations")
    )
    with pytest.raises(InputError, match="did not converge"):
        updated_aircraft(failed, name="x")
    with pytest.raises(InputError, match="base aircraft's own name"):
        updated_aircraft(fit, name="gff14")
