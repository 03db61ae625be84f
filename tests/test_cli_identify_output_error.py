"""``gffsim identify output-error``: the JSON contract, the model file, errors and exit codes.

Independent sources: the truth of a synthetic flight (the estimates within 4 standard errors of
it), a bias added by hand to a *_meas column (recovered), and the sample count of a window.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import gffsim
from gffsim.cli import main
from gffsim.flightdata.csvfile import write_csv
from gffsim.identification.synthetic import synthetic_flight
from gffsim.inputs import three_two_one_one
from gffsim.parameters import ParameterSet

SEVEN = "CD0,CL0,CL_alpha_per_rad,Cm0,Cm_alpha_per_rad,Cm_q_per_rad,Cm_delta_e_per_rad"


@pytest.fixture(scope="module")
def truth():
    base = gffsim.load_aircraft("gff14")
    return base.replace(cm_q_per_rad=-2.0, cm_alpha_per_rad=-0.016, cd0=0.03)


@pytest.fixture(scope="module")
def flight(truth):
    t = np.arange(501) / 50.0
    return synthetic_flight(truth, three_two_one_one(math.radians(0.5), 1.0, 0.3)(t), 50.0)


@pytest.fixture(scope="module")
def csv_path(flight, tmp_path_factory):
    return write_csv(flight, tmp_path_factory.mktemp("oe") / "flight.csv")


def run(capsys, *args):
    code = main(["identify", "output-error", *map(str, args)])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_gives_each_estimate_with_its_errors_near_the_truth(capsys, csv_path, truth):
    code, out, err = run(
        capsys, csv_path, "--estimate", SEVEN, "--estimate-initial-state", "--json"
    )
    assert code == 0, err
    summary = json.loads(out)
    assert summary["converged"] is True
    names = SEVEN.split(",")
    assert set(names) <= set(summary["parameters"])
    truth_values = ParameterSet(names).vector(truth)
    for name, true_value in zip(names, truth_values, strict=True):
        p = summary["parameters"][name]
        assert set(p) >= {"value", "std_error", "std_error_white", "prior"}
        assert abs(p["value"] - true_value) < 4 * p["std_error_white"], name
    assert summary["held_fixed"] == ["oswald_efficiency"]
    assert summary["data"]["samples"] == 501


def test_update_aircraft_writes_a_model_file_that_flies(capsys, csv_path, tmp_path):
    new = tmp_path / "gff14_flight.toml"
    args = [csv_path, "--estimate", "Cm0,Cm_q_per_rad", "--estimate-initial-state"]
    code, out, err = run(capsys, *args, "--update-aircraft", "gff14", "--to", new, "--json")
    assert code == 0, err
    value = json.loads(out)["parameters"]["Cm_q_per_rad"]["value"]
    loaded = gffsim.load_aircraft(new)
    assert loaded.aero.cm_q_per_rad == pytest.approx(value, rel=1e-12)
    assert "flight.csv, SHA-256" in loaded.sources["aerodynamics.Cm_q_per_rad"]
    assert gffsim.trim(loaded, 40.0, 100.0).alpha_rad > 0
    # never over an existing file, checked before the work
    before = new.read_bytes()
    code, _, err = run(capsys, *args, "--update-aircraft", "gff14", "--to", new)
    assert code == 2 and "exists already" in err and err.count("\n") == 1
    assert new.read_bytes() == before


def test_a_window_and_the_new_file_both_by_to(capsys, csv_path, tmp_path):
    new = tmp_path / "windowed.toml"
    code, out, err = run(
        capsys, csv_path, "--estimate", "Cm0", "--from", "0.5", "--to", "6", "--to", new,
        "--update-aircraft", "gff14", "--json",
    )  # fmt: skip
    assert code == 0, err
    data = json.loads(out)["data"]
    assert (data["start_s"], data["end_s"], data["samples"]) == (0.5, 6.0, 276)  # 50 Hz
    assert "window 0.500 to 6.000 s" in gffsim.load_aircraft(new).sources["aerodynamics.Cm0"]


def test_measured_columns_are_used_and_a_bias_recovered(capsys, flight, tmp_path):
    """An alpha vane reading 1 deg high in alpha_meas_rad: --bias alpha_rad finds the degree."""
    offset = math.radians(1.0)
    measured = flight.with_channels(
        {"alpha_meas_rad": flight["alpha_rad"] + offset}, {"alpha_meas_rad": "rad"}
    )
    path = write_csv(measured, tmp_path / "biased.csv")
    args = [path, "--estimate", "Cm0,Cm_q_per_rad", "--estimate-initial-state", "--json"]
    code, out, err = run(capsys, *args, "--bias", "alpha_rad")
    assert code == 0, err
    bias = json.loads(out)["parameters"]["bias_alpha_rad"]
    assert abs(bias["value"] - offset) < 4 * bias["std_error_white"]


def test_a_plot_is_written(capsys, csv_path, tmp_path):
    png = tmp_path / "fit.png"
    code, _, err = run(capsys, csv_path, "--estimate", "Cm0", "--plot", png)
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_input_is_one_line_and_exit_2(capsys, csv_path, flight, tmp_path):
    code, _, err = run(capsys, csv_path, "--estimate", "Cm0,Cmq")
    assert code == 2 and err.count("\n") == 1
    assert "unknown parameter 'Cmq'" in err and "Cm_q_per_rad" in err and "thrust_N" in err
    code, _, err = run(capsys, csv_path, "--estimate", "Cm0", "--to", "x.txt")
    assert code == 2 and "--to x.txt" in err
    code, _, err = run(capsys, csv_path, "--estimate", "Cm0", "--to", tmp_path / "n.toml")
    assert code == 2 and "--update-aircraft and --to NEW.toml go together" in err
    no_thrust = type(flight)(
        flight.time_s,
        {n: flight[n] for n in flight.names if n != "thrust_N"},
        {n: flight.units[n] for n in flight.names if n != "thrust_N"},
    )
    path = write_csv(no_thrust, tmp_path / "no_thrust.csv")
    code, _, err = run(capsys, path, "--estimate", "Cm0")
    assert code == 2 and "thrust_N" in err and "--thrust-N" in err and err.count("\n") == 1
    held = flight["thrust_N"][0]
    code, out, err = run(capsys, path, "--estimate", "Cm0", "--thrust-N", held, "--json")
    assert code == 0, err
    # the synthetic flight's thrust is constant: holding it gives the same fit as the channel
    code, with_channel, _ = run(capsys, csv_path, "--estimate", "Cm0", "--json")
    assert code == 0
    value = json.loads(out)["parameters"]["Cm0"]["value"]
    assert value == pytest.approx(json.loads(with_channel)["parameters"]["Cm0"]["value"], abs=1e-9)


def test_no_convergence_is_exit_1_with_the_reason_and_no_file(capsys, csv_path, tmp_path):
    new = tmp_path / "never.toml"
    code, out, err = run(
        capsys, csv_path, "--estimate", SEVEN, "--max-iterations", "1",
        "--update-aircraft", "gff14", "--to", new, "--json",
    )  # fmt: skip
    assert code == 1
    assert "did not converge" in err and err.count("\n") == 1
    assert json.loads(out)["converged"] is False
    assert not new.exists()


def test_a_dataflash_log_gives_the_estimates_of_the_csv(capsys, flight, csv_path, tmp_path):
    """Round trip: the flight written as an ArduPilot .bin and read back through pymavlink
    gives, identified, the estimates of the same log converted to CSV to 1e-9, and those of
    the original CSV to a millionth of their standard error (the log keeps time in whole
    microseconds: its numbers differ by 1e-14, which the optimiser's stopping point carries
    to about 1e-8)."""
    pytest.importorskip("pymavlink")
    from gffsim.flightdata.dataflash import write_dataflash
    from gffsim.flightdata.read import read_flight_data

    log = write_dataflash(flight, tmp_path / "flight.bin", aircraft="gff14")
    converted = write_csv(read_flight_data(log, aircraft="gff14"), tmp_path / "converted.csv")
    names = ("Cm0", "Cm_q_per_rad", "Cm_delta_e_per_rad")
    args = ["--estimate", ",".join(names), "--estimate-initial-state", "--json"]
    answers = {}
    for label, path in (("csv", csv_path), ("log", log), ("converted", converted)):
        code, out, err = run(capsys, path, *args)
        assert code == 0, err
        answers[label] = json.loads(out)["parameters"]
    for name in names:
        log_value = answers["log"][name]["value"]
        assert log_value == pytest.approx(answers["converted"][name]["value"], abs=1e-9)
        csv = answers["csv"][name]
        assert abs(log_value - csv["value"]) < 1e-6 * csv["std_error_white"]


def test_a_real_log_without_the_channels_names_the_message_that_would_carry_them(
    capsys, validation_file
):
    """The shared ArduPilot log has no ARSP (and the PX4 one no alpha vane): one line each."""
    pytest.importorskip("pymavlink")
    log = validation_file("ardupilot/center_0003.bin")
    code, _, err = run(capsys, log, "--estimate", "Cm0", "--thrust-N", "20")
    assert code == 2 and err.count("\n") == 1
    assert "no channel 'airspeed_mps' (it comes from ARSP.Airspeed)" in err
    pytest.importorskip("pyulog")
    ulog = validation_file("px4/sample_log_small.ulg")
    code, _, err = run(capsys, ulog, "--estimate", "Cm0", "--thrust-N", "20")
    assert code == 2 and "no channel 'alpha_rad' (it comes from airflow_aoa.aoa_rad)" in err


def test_two_windows_are_two_manoeuvres_each_from_its_own_start(capsys, csv_path):
    args = [csv_path, "--estimate", "Cm0,Cm_q_per_rad", "--estimate-initial-state", "--json"]
    code, out, err = run(capsys, *args, "--window", "0:4", "--window", "5:10")
    assert code == 0, err
    summary = json.loads(out)
    assert summary["data"]["samples"] == 201 + 251  # 50 Hz, both ends kept
    assert summary["data"]["windows_s"] == [[0.0, 4.0], [5.0, 10.0]]
    assert {"initial_alpha_rad[1]", "initial_alpha_rad[2]"} <= set(summary["parameters"])
    code, _, err = run(capsys, *args, "--window", "4:1")
    assert code == 2 and "ends before it starts" in err
    code, _, err = run(capsys, *args, "--window", "0:4", "--from", "1")
    assert code == 2 and "give one of them" in err


def test_overlapping_windows_are_refused(capsys, csv_path):
    # two manoeuvres sharing samples would count those twice: standard errors too small
    code, _, err = run(capsys, csv_path, "--estimate", "Cm0", "--window", "1:6", "--window", "4:9")
    assert code == 2 and err.count("\n") == 1 and "overlap" in err


def test_simulate_to_bin_to_identify_gives_the_csv_paths_estimates_to_1e9(capsys, tmp_path):
    """The round trip of the issue: one gffsim simulate run written as CSV and as a DataFlash
    log, read back (the log through pymavlink), identified by output error converged tightly:
    the same estimates to 1e-9. (At the default tolerance the optimiser stops within 3e-9 on
    Cm_q: where it stops, not the data, which agree to 1e-13.)"""
    pytest.importorskip("pymavlink")
    from gffsim.flightdata.read import read_flight_data
    from gffsim.identification import identify_aircraft

    csv, log = tmp_path / "run.csv", tmp_path / "run.bin"
    assert main(["simulate", "--airspeed", "40", "--altitude", "100", "--duration", "12",
                 "--maneuver", "3211", "--amplitude-deg", "1", "--width", "0.3", "--sensors",
                 "--seed", "1", "--out", str(csv), "--log", str(log)]) == 0  # fmt: skip
    capsys.readouterr()
    names = ["Cm0", "Cm_alpha_per_rad", "Cm_q_per_rad", "Cm_delta_e_per_rad"]
    base = gffsim.load_aircraft("gff14")
    found = {
        path.suffix: identify_aircraft(
            base, read_flight_data(path, aircraft="gff14"), names, tolerance=1e-12
        ).result
        for path in (csv, log)
    }
    assert found[".csv"].converged and found[".bin"].converged
    for name in names:
        assert found[".bin"].parameters[name].value == pytest.approx(
            found[".csv"].parameters[name].value, abs=1e-9
        ), name


def test_with_a_lift_table_the_json_says_the_table_is_held(capsys, csv_path, tmp_path):
    # the flight's lift is the straight line of gff14's own C_L0 and C_L_alpha, tabulated: what
    # is held is the table (flown as given) and the coefficients that still act, not C_L_alpha
    from gffsim.aircraft import AeroTables, write_aircraft

    base = gffsim.load_aircraft("gff14")
    d = base.aero
    alpha = np.radians(np.arange(-10.0, 31.0, 2.0))
    tabulated = base.replace(
        aero_tables=AeroTables(tuple(alpha), lift=tuple(d.cl0 + d.cl_alpha_per_rad * alpha))
    )
    model = write_aircraft(tabulated, tmp_path / "lift_table.toml")
    code, out, err = run(
        capsys, csv_path, "--aircraft", model, "--estimate", "Cm_q_per_rad,Cm_delta_e_per_rad",
        "--json",
    )  # fmt: skip
    assert code == 0, err
    summary = json.loads(out)
    assert summary["tables_held"] == ["lift"]
    assert summary["held_fixed"] == ["CD0", "oswald_efficiency", "Cm0", "Cm_alpha_per_rad"]
