"""`gffsim montecarlo`: the parquet files, byte identity on 1 or 2 workers, --resume, bad input.

Every command goes through ``gffsim.cli.main``, as the console script does. The expected values
come from the core (tests/test_montecarlo.py checks it against its own sources), from a second
way of computing them (a 2-worker Dask LocalCluster, an uninterrupted run) or from the spec
itself (the run's seeds and draws from numpy's SeedSequence).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import sys

import numpy as np
import pyarrow.parquet as pq
import pytest

from gffsim import montecarlo
from gffsim.cli import cli, main
from gffsim.dynamics.kernel import OUTPUT_NAMES
from gffsim.montecarlo import Dispersions, draw_values, parse_dispersion, run_seeds

BASE = [
    "montecarlo",
    "--airspeed", "40",
    "--altitude", "100",
    "--duration", "4",
    "--maneuver", "doublet",
    "--runs", "23",
    "--chunk-size", "5",
    "--seed", "11",
    "--disperse", "Cm_q_per_rad=normal:-1.56:0.3",
    "--disperse", "mass_kg=uniform:19:21",
    "--disperse", "airspeed_mps=normal:40:1.5",
]  # fmt: skip


def run(capsys, *args):
    code = main([*args])
    out, err = capsys.readouterr()
    return code, out, err


def summary(folder):
    return pq.read_table(folder / "summary.parquet")


def test_montecarlo_is_a_registered_command(capsys):
    assert "montecarlo" in cli.commands
    code, out, _ = run(capsys, "--help")
    assert code == 0 and "montecarlo" in out


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """One uninterrupted in-process run with plots, that the other runs are compared with."""
    out = tmp_path_factory.mktemp("reference") / "mc"
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main([*BASE, "--histories", "7", "--out", str(out)])
    assert code == 0, stderr.getvalue()
    return out, stdout.getvalue(), stderr.getvalue()


def test_the_summary_holds_one_row_per_run_with_its_seed_draws_and_reductions(reference):
    out, stdout, err = reference
    assert err == ""
    table = summary(out)
    assert table.num_rows == 23
    rows = table.to_pydict()
    assert rows["run"] == list(range(23))
    # the seeds and draws of each run are those of the documented streams
    assert rows["seed"] == run_seeds(11, 0, 23).tolist()
    spread = Dispersions(
        tuple(parse_dispersion(t) for t in BASE[BASE.index("--disperse") + 1 :: 2])
    )
    draws = draw_values(spread, 11, 0, 23)
    for k, name in enumerate(("Cm_q_per_rad", "mass_kg", "airspeed_mps")):
        assert rows[name] == draws[:, k].tolist()
    for y in OUTPUT_NAMES:
        for which in ("max", "min"):
            assert montecarlo.reduction_column(y, which) in rows
    assert set(rows["status"]) == {"flown"} and set(rows["stop_reason"]) == {"completed"}
    # the trim thrust balances the drag: more mass or speed off 40 m/s changes it; the doublet
    # of +-1 deg raises alpha above its trim and lowers it below
    alpha_max, alpha_min = np.array(rows["alpha_max_rad"]), np.array(rows["alpha_min_rad"])
    trim_alpha = np.array(rows["trim_alpha_rad"])
    assert np.all(alpha_max > trim_alpha + math.radians(0.5))
    assert np.all(alpha_min < trim_alpha - math.radians(0.5))
    assert "23 runs: completed 23; 23 flown; this call took" in stdout
    for name in (
        "summary.parquet",
        "histories.parquet",
        "plots/histograms.png",
        "plots/exceedance.png",
        "plots/fan.png",
    ):
        assert f"wrote {out / name}" in stdout
    histories = pq.read_table(out / "histories.parquet").to_pydict()
    assert sorted(set(histories["run"])) == list(range(7))
    run1 = np.array(histories["run"]) == 1
    time_s = np.array(histories["time_s"])[run1]
    assert time_s[0] == 0.0 and time_s[-1] == pytest.approx(4.0, abs=1e-12)
    alpha1 = np.array(histories["alpha_rad"])[run1]
    # the summary's peak is the history's peak (the same step ends, every step kept)
    assert alpha1.max() == rows["alpha_max_rad"][1] and alpha1.min() == rows["alpha_min_rad"][1]
    stored = json.loads((out / "run.json").read_text())
    assert stored["runs"] == 23 and stored["seed"] == 11 and stored["chunk_size"] == 5
    assert sorted(p.name for p in (out / "chunks").iterdir()) == [
        *(f"chunk-{i:06d}.parquet" for i in range(5)),
        "history-000000.parquet",
        "history-000001.parquet",
    ]


def test_one_process_and_a_two_worker_cluster_write_the_same_bytes(reference, tmp_path, capsys):
    pytest.importorskip("distributed")
    alone, cluster = reference[0], tmp_path / "cluster"
    common = [*BASE, "--histories", "7", "--no-plots"]
    code, _, err = run(capsys, *common, "--out", str(cluster), "--workers", "2")
    assert code == 0, err
    for name in ("summary.parquet", "histories.parquet", "run.json"):
        assert (alone / name).read_bytes() == (cluster / name).read_bytes(), name


def test_an_existing_scheduler_gets_the_chunks_and_the_same_bytes(reference, tmp_path, capsys):
    """--scheduler: here a cluster in this process (its address inproc://...), so the test is
    quick; a tcp:// address goes through the same client."""
    distributed = pytest.importorskip("distributed")
    out = tmp_path / "scheduled"
    with distributed.LocalCluster(
        n_workers=1, processes=False, dashboard_address=None, silence_logs=50
    ) as cluster:
        code, _, err = run(capsys, *BASE, "--histories", "7", "--no-plots", "--out", str(out),
                           "--scheduler", cluster.scheduler_address)  # fmt: skip
    assert code == 0, err
    for name in ("summary.parquet", "histories.parquet"):
        assert (reference[0] / name).read_bytes() == (out / name).read_bytes(), name


def test_resume_after_an_interruption_flies_only_the_missing_chunks(
    reference, tmp_path, capsys, monkeypatch
):
    whole, broken = reference[0], tmp_path / "broken"
    common = [*BASE, "--histories", "7", "--no-plots"]

    real = montecarlo.fly_chunk
    flown = []

    def interrupted(plan, first, stop):
        if len(flown) == 2:
            raise KeyboardInterrupt
        flown.append(first)
        return real(plan, first, stop)

    monkeypatch.setattr(montecarlo, "fly_chunk", interrupted)
    code, _, err = run(capsys, *common, "--out", str(broken))
    assert code == 130
    assert "2 of 5 chunks are in" in err and "--resume flies the rest" in err
    assert not (broken / "summary.parquet").exists()
    assert sorted(p.name for p in (broken / "chunks").iterdir()) == [
        "chunk-000000.parquet", "chunk-000001.parquet", "history-000000.parquet",
        "history-000001.parquet",
    ]  # fmt: skip

    monkeypatch.setattr(montecarlo, "fly_chunk", real)
    (broken / "chunks" / "chunk-000000.parquet").unlink()  # and one finished chunk lost
    code, out, err = run(capsys, *common, "--out", str(broken), "--resume")
    assert code == 0, err
    assert "23 runs (resumed)" in out and "for 18 runs" in out  # chunks 0, 2, 3, 4
    for name in ("summary.parquet", "histories.parquet", "run.json"):
        assert (whole / name).read_bytes() == (broken / name).read_bytes(), name


def test_resume_refuses_other_settings_and_a_full_folder_needs_it(tmp_path, capsys):
    out = tmp_path / "mc"
    common = [*BASE, "--no-plots", "--out", str(out)]
    assert run(capsys, *common)[0] == 0
    code, _, err = run(capsys, *common)
    assert code == 2 and "the folder is not empty; --resume completes it" in err
    code, _, err = run(capsys, *[a if a != "11" else "12" for a in common], "--resume")
    assert code == 2 and err.count("\n") == 1
    assert "settings differ" in err and "seed: stored 11, now 12" in err
    code, _, err = run(capsys, *BASE, "--out", str(tmp_path / "none"), "--resume")
    assert code == 2 and "--resume needs the folder of an earlier run" in err


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--disperse", "Cm_q_per_rd=normal:-1.56:0.3"], "did you mean 'Cm_q_per_rad'"),
        (["--disperse", "mass_kg=gauss:20:1"], "expected NAME=normal:MEAN:STD"),
        (["--disperse", "mass_kg=normal:20:-0.5"], "STD -0.5 is negative"),
        (
            ["--disperse", "mass_kg=normal:20:1", "--disperse", "mass_kg=normal:20:2"],
            "dispersed by an earlier --disperse",
        ),
        (["--runs", "0"], "--runs"),
        (["--runs", "2000000"], "--runs"),
        (["--histories", "30"], "--histories 30: more than --runs 23"),
        (["--workers", "2", "--scheduler", "tcp://127.0.0.1:8786"], "give one"),
        (["--scheduler", "localhost"], "give an address such as tcp://HOST:8786"),
        (["--turbulence-ramp", "2"], "--turbulence-ramp needs --turbulence"),
        (["--start", "9"], "would start at or after the end of the run"),
        (["--histories", "20", "--duration", "1800"], "save fewer histories"),
        (["--runs", "1000000", "--duration", "1800"], "above the 1e+11 bound"),
        (["--from-covariance", "missing.json"], "missing.json: no such file"),
        (["--maneuver", "file:THROTTLE"], "its throttle column needs --engine"),
        (["--throttle-maneuver", "step"], "--throttle-maneuver needs --engine"),
        (["--burn-fuel"], "--burn-fuel needs --engine"),
        (["--engine", "--throttle-maneuver", "step", "--throttle-start", "5"], "at or after"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, args, words):
    throttle = tmp_path / "throttle.csv"
    throttle.write_text("time_s,elevator_rad,throttle\n0,0,0\n1,0.01,0.1\n4,0,0\n")
    args = [a.replace("THROTTLE", str(throttle)) for a in args]
    code, _, err = run(capsys, *BASE, "--out", str(tmp_path / "mc"), *args)
    assert code == 2, err
    assert words in err and err.count("\n") == 1 and err.startswith("gffsim: error:")
    assert "Traceback" not in err
    assert not (tmp_path / "mc").exists()  # refused before the folder is made


def test_a_covariance_file_disperses_its_parameters(tmp_path, capsys):
    path = tmp_path / "id.json"
    data = {"parameters": ["Cm_q_per_rad", "CD0"], "mean": [-1.56, 0.025],
            "covariance": [[0.04, 0.0], [0.0, 1e-6]]}  # fmt: skip
    path.write_text(json.dumps(data))
    out = tmp_path / "mc"
    code, _, err = run(
        capsys, *BASE[:-6], "--from-covariance", str(path), "--no-plots", "--out", str(out)
    )
    assert code == 0, err
    rows = summary(out).to_pydict()
    assert "Cm_q_per_rad" in rows and "CD0" in rows and "mass_kg" not in rows
    assert json.loads((out / "run.json").read_text())["covariance"] == data
    path.write_text(json.dumps({**data, "covariance": [[0.04, 1.0], [1.0, 1e-6]]}))
    code, _, err = run(
        capsys, *BASE[:-6], "--from-covariance", str(path), "--out", str(tmp_path / "other")
    )
    assert code == 2 and "not positive semi-definite" in err and err.count("\n") == 1


def test_runs_that_cannot_trim_are_rows_with_nulls(tmp_path, capsys):
    out = tmp_path / "mc"
    code, stdout, err = run(
        capsys,
        *BASE[:-6],
        "--disperse",
        "airspeed_mps=uniform:30:120",
        "--no-plots",
        "--out",
        str(out),
    )
    assert code == 0, err
    table = summary(out)
    rows = table.to_pydict()
    no_trim = [i for i, s in enumerate(rows["status"]) if s == "no trim"]
    assert no_trim and all(rows["stop_reason"][i].startswith("no trim: ") for i in no_trim)
    assert all(rows["alpha_max_rad"][i] is None for i in no_trim)  # null, not NaN
    assert table.column("alpha_max_rad").null_count == len(no_trim)
    flown = [v for v in rows["alpha_max_rad"] if v is not None]
    assert all(math.isfinite(v) for v in flown)
    assert "no trim: thrust_above_max" in stdout


def test_without_pyarrow_one_line_names_the_scale_extra(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "pyarrow", None)  # an import of it now fails
    code, _, err = run(capsys, *BASE, "--out", str(tmp_path / "mc"))
    assert code == 2 and "pip install 'gffsim[scale]'" in err and err.count("\n") == 1


def test_an_unreachable_scheduler_is_one_line(tmp_path, capsys, monkeypatch):
    pytest.importorskip("distributed")
    from gffsim import cli_montecarlo

    monkeypatch.setattr(cli_montecarlo, "CONNECT_TIMEOUT", "1s")
    code, _, err = run(
        capsys,
        *BASE,
        "--no-plots",
        "--out",
        str(tmp_path / "mc"),
        "--scheduler",
        "tcp://127.0.0.1:9",
    )
    assert code == 2 and "--scheduler tcp://127.0.0.1:9: cannot connect" in err
    assert err.count("\n") == 1


def test_a_terminal_gets_a_progress_bar_with_runs_per_second(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    code, _, err = run(capsys, *BASE, "--no-plots", "--out", str(tmp_path / "mc"))
    assert code == 0
    assert "23/23" in err and "runs/s" in err and "ETA" in err


def test_without_a_terminal_there_is_no_progress_output(tmp_path, capsys):
    code, _, err = run(capsys, *BASE, "--no-plots", "--out", str(tmp_path / "mc"))
    assert code == 0 and err == ""


def test_a_file_input_flies_as_the_doublet_it_samples(tmp_path, capsys):
    """A held CSV of 0, +1 deg at 1 s, -1 deg at 1.5 s, 0 at 2 s is the doublet of --start 1
    --width 0.5, so each run's peaks are the same (the grid ends a step at each switch)."""
    a = math.radians(1.0)
    path = tmp_path / "doublet.csv"
    path.write_text(f"time_s,elevator_rad\n0,0\n1,{a!r}\n1.5,{-a!r}\n2,0\n4,0\n")
    common = [*BASE[:-6], "--disperse", "Cm_q_per_rad=normal:-1.56:0.3", "--no-plots"]
    assert run(capsys, *common, "--out", str(tmp_path / "a"))[0] == 0
    words = list(common)
    words[words.index("doublet")] = f"file:{path}"
    code, _, err = run(capsys, *words, "--out", str(tmp_path / "c"))
    assert code == 0, err
    doublet_rows = summary(tmp_path / "a").to_pydict()
    file_rows = summary(tmp_path / "c").to_pydict()
    for name in ("alpha_max_rad", "alpha_min_rad", "nz_max_g", "altitude_min_m"):
        assert file_rows[name] == pytest.approx(doublet_rows[name], abs=1e-12), name


def test_the_engine_flies_a_throttle_step_and_its_settings_are_stored(tmp_path, capsys):
    """A +0.3 throttle step at 1 s: the spool accelerates the GFF, so every run's peak airspeed
    is above its start (the nominal 40 m/s, no airspeed dispersed here)."""
    out = tmp_path / "mc"
    args = [*BASE[:-2], "--engine", "--burn-fuel", "--throttle-maneuver", "step",
            "--throttle-amplitude", "0.3", "--no-plots", "--out", str(out)]  # fmt: skip
    code, _, err = run(capsys, *args)
    assert code == 0, err
    rows = summary(out).to_pydict()
    assert all(v > 40.5 for v in rows["airspeed_max_mps"])
    stored = json.loads((out / "run.json").read_text())
    assert stored["engine"] and stored["burn_fuel"] and not stored["actuator"]
    assert (stored["throttle_maneuver"], stored["throttle_amplitude"]) == ("step", 0.3)
    code, _, err = run(capsys, *[a for a in args if a != "--burn-fuel"], "--resume")
    assert code == 2 and "burn_fuel: stored true, now false" in err


def test_the_pilot_holds_every_dispersed_run_and_its_settings_are_stored(tmp_path, capsys):
    """Cm_alpha dispersed across zero: with fixed controls a 40 s doublet in light turbulence
    loses the statically unstable run (Cm_alpha +0.042: alpha leaves the model at 7.3 s) and
    lets the others wander by 15-20 m; with the hold (designed at each run's trim) every run
    completes, the unstable one after a 25 m dip while hands-off, the others within 5 m."""
    common = ["montecarlo", "--airspeed", "40", "--altitude", "100", "--duration", "40",
              "--maneuver", "doublet", "--runs", "6", "--seed", "3", "--turbulence", "light",
              "--disperse", "Cm_alpha_per_rad=normal:-0.0121:0.03", "--no-plots"]  # fmt: skip
    code, _, err = run(capsys, *common, "--out", str(tmp_path / "fixed"))
    assert code == 0, err
    code, _, err = run(capsys, *common, "--pilot", "hold", "--out", str(tmp_path / "held"))
    assert code == 0, err
    fixed, held = summary(tmp_path / "fixed").to_pydict(), summary(tmp_path / "held").to_pydict()
    assert fixed["seed"] == held["seed"]
    unstable = [c > 0 for c in held["Cm_alpha_per_rad"]]
    assert unstable.count(True) == 1
    assert fixed["stop_reason"][unstable.index(True)] != "completed"
    assert max(fixed["altitude_max_m"]) > 115.0
    assert held["stop_reason"] == ["completed"] * 6
    stable = [i for i, u in enumerate(unstable) if not u]
    assert all(
        abs(held[f"altitude_{w}_m"][i] - 100.0) < 5.0 for i in stable for w in ("min", "max")
    )
    stored = json.loads((tmp_path / "held" / "run.json").read_text())
    assert (stored["pilot"], stored["pilot_bandwidth_radps"]) == ("hold", 2.5)
    code, _, err = run(capsys, *common, "--out", str(tmp_path / "bad"), "--pilot-delay", "0.2")
    assert code == 2 and "--pilot-delay needs --pilot" in err
