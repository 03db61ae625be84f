"""`gffsim paper`: the §5.2 reproduction writes its files, all or none, leads Fig 8 with the
short period as the paper does, states each run's length and reaches the paper's conclusion."""

from __future__ import annotations

import math
import os
import re

import numpy as np
import pytest
from matplotlib.image import imread

import gffsim.plotting
import gffsim.windtunnel
from gffsim.errors import InputError
from gffsim.paper import PAPER_CONDITION, PAPER_FILES, SHORT_PERIOD_WINDOW_S, reproduce_paper


@pytest.fixture(scope="module")
def figures_and_report(tmp_path_factory):
    """One reproduction into a folder that already holds an old report and a user's file;
    the time-history figures are caught on their way to disk."""
    out = tmp_path_factory.mktemp("paper")
    (out / "report.md").write_text("old report\n", encoding="utf-8")
    (out / "notes.txt").write_text("mine\n", encoding="utf-8")
    figures = {}
    original = gffsim.plotting.plot_time_history

    def catching(result, **kwargs):
        figure = original(result, **kwargs)
        figures[os.path.basename(kwargs["path"])] = figure
        return figure

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(gffsim.plotting, "plot_time_history", catching)
        report = reproduce_paper(out)
    return figures, report


@pytest.fixture(scope="module")
def report(figures_and_report):
    return figures_and_report[1]


def _text(report) -> str:
    return report.files["report"].read_text(encoding="utf-8")


def test_files_are_written_and_nothing_else_is_touched(report):
    out = report.files["report"].parent
    assert set(report.files) == set(PAPER_FILES)
    assert {p.name for p in out.iterdir()} == {*PAPER_FILES.values(), "notes.txt"}  # no staging
    assert not [p for p in out.parent.iterdir() if p.name.startswith(".gffsim-paper-")]
    assert (out / "notes.txt").read_text(encoding="utf-8") == "mine\n"
    assert _text(report).startswith("# COB-2021-1010 reproduced with gffsim: gff14")
    for role in ("fig7", "fig8", "fig8_whole_run"):
        image = imread(report.files[role])
        # 10 x 7.5 in at 120 dpi (plotting.save_figure), and not a blank canvas
        assert image.shape[:2] == (900, 1200)
        assert np.ptp(image[..., :3]) > 0.5
    assert imread(report.files["fig6"]).shape[0] > 100


def test_fig8_leads_with_the_short_period_and_states_the_run_length(figures_and_report):
    figures, report = figures_and_report
    doublet_s = PAPER_CONDITION["doublet_duration_s"]
    assert report.doublet.time_s[-1] == pytest.approx(doublet_s)  # the run is 200 s long
    lead = figures[PAPER_FILES["fig8"]]
    assert lead.axes[0].get_xlim() == pytest.approx(SHORT_PERIOD_WINDOW_S)
    # the 1 s doublet (1 s to 2 s) fills a tenth of the time axis, not 1/200 of it
    start, width = PAPER_CONDITION["doublet_start_s"], 2 * PAPER_CONDITION["doublet_half_period_s"]
    low, high = lead.axes[0].get_xlim()
    assert low <= start and start + width <= high and width / (high - low) >= 0.1
    title = lead.get_suptitle()
    assert "short period" in title and f"of a {doublet_s:g} s run" in title
    whole = figures[PAPER_FILES["fig8_whole_run"]]
    low, high = whole.axes[0].get_xlim()
    assert low <= 0.0 and high >= doublet_s and f"over {doublet_s:g} s" in whole.get_suptitle()
    steady = figures[PAPER_FILES["fig7"]].get_suptitle()
    assert f"{PAPER_CONDITION['steady_duration_s']:g} s run" in steady


def test_report_leads_with_the_short_period_and_states_run_lengths(report):
    text = _text(report)
    assert "## Fig 7: steady flight, a 60 s run" in text
    assert "## Fig 8: elevator doublet, 1 deg, start 1 s, half-period 0.5 s, a 200 s run" in text
    assert text.index(f"]({PAPER_FILES['fig8']})") < text.index(
        f"]({PAPER_FILES['fig8_whole_run']})"
    )
    assert "the first 10 s of the 200 s run" in text
    assert f"settles {report.verdict.short_period_settling_s:.2f} s later" in text


def test_report_speaks_to_an_engineer(report):
    """No project jargon: "seed" reads as a random seed to a user."""
    text = _text(report)
    for pattern in (r"\bseed\b", r"issue \d", r"\bpinned\b", r"issue guide", r"reading notes"):
        found = [line for line in text.splitlines() if re.search(pattern, line, re.IGNORECASE)]
        assert not found, f"{pattern!r} in report.md: {found}"
    assert "Figs 7 and 8 are an estimate: the paper gives none." in text  # their condition


def test_report_has_parameters_trim_and_verdict(report, gff14):
    text = _text(report)
    assert "| C_m_q | -1.56 | 1/rad | COB-2021-1010 Table 2" in text
    # S = b c = 1.47 x 0.627 = 0.92 m^2 (rounded), with the model file's source text
    assert (
        f"| wing area S | {1.47 * 0.627:.2f} | m^2 | {gff14.sources['geometry.wing_area_m2']} |"
        in text
    )
    assert f"| alpha | {math.degrees(report.trim.alpha_rad):.4f} deg |" in text
    assert "The aircraft is stable" in text


def test_fig7_stays_at_trim_and_fig8_returns(report):
    assert max(report.steady_drift.values()) < 1e-8
    verdict = report.verdict
    assert verdict.stable
    assert 0 < verdict.short_period_settling_s < 4.0  # |q| < 2 % of peak before t = 5 s
    assert max(verdict.final_fraction.values()) < 0.05
    # the phugoid damping from the log decrement agrees with the airspeed envelope: peak
    # deviations shrink by exp(-zeta wn T) per period
    ph = verdict.phugoid
    assert ph is not None and ph.damping_ratio > 0
    dv = report.doublet.airspeed_mps - 40.0
    t = report.doublet.time_s
    first = np.abs(dv[(t > 2) & (t < 2 + ph.period_s)]).max()
    later = np.abs(dv[(t > 2 + 3 * ph.period_s) & (t < 2 + 4 * ph.period_s)]).max()
    decay = np.exp(-ph.damping_ratio * ph.natural_frequency_radps * 3 * ph.period_s)
    assert later / first == pytest.approx(decay, rel=0.25)


def test_report_has_modes_and_handling_qualities(report):
    text = _text(report)
    assert "## Modes (linearized about the trim)" in text
    assert f"| short period (exact) | {report.modes.short_period.wn_radps:.4f} |" in text
    assert "| phugoid, Lanchester |" in text
    assert "## Handling qualities (MIL-F-8785C)" in text
    assert "Full-scale equivalent (n = 0.14)" in text and "Froude" in text
    # the stability verdict from the time response and the eigenvalues agree
    assert report.verdict.phugoid.damping_ratio == pytest.approx(
        report.modes.phugoid.zeta, rel=0.05
    )


def test_report_has_the_wind_tunnel_blockage_table(report):
    text = _text(report)
    # COB-2021-1010 eqs 4, 6, 7, 8 to the digits printed
    for quantity, value in (
        ("wing solid blockage eps_sb,W", "7.91e-5"),
        ("body solid blockage eps_sb,B", "7.47e-4"),
        ("total solid blockage eps_t", "8.26e-4"),
        ("q_c / q_u", "1.001652"),
    ):
        assert re.search(rf"\| {re.escape(quantity)} \| {value} \| {value} \|", text), quantity
    assert "![Fig 6" in text and "SYNTHETIC" in text


# --- the output folder is checked before the work, and written all or none -----------------


@pytest.fixture
def no_work(monkeypatch):
    """Make any start of the work fail loudly: the checks must come first."""

    def refuse(*args, **kwargs):
        raise AssertionError("the work started before the output folder was checked")

    monkeypatch.setattr("gffsim.paper.trim", refuse)


def test_a_file_in_place_of_the_folder_is_refused_first(tmp_path, no_work):
    target = tmp_path / "paper"
    target.write_text("keep\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"output folder .*paper: exists and is not a folder"):
        reproduce_paper(target)
    assert target.read_text(encoding="utf-8") == "keep\n"


def test_a_missing_parent_is_refused_first(tmp_path, no_work):
    with pytest.raises(InputError, match=r"the folder .*missing does not exist"):
        reproduce_paper(tmp_path / "missing" / "paper")
    assert not (tmp_path / "missing").exists()


def test_an_unwritable_place_is_refused_first(no_work):
    # /proc/self exists and is a folder, but nothing can be created in it, not even by root
    with pytest.raises(InputError, match=r"cannot write in /proc/self"):
        reproduce_paper("/proc/self/paper")


def test_a_name_too_long_is_refused_first(tmp_path, no_work):
    with pytest.raises(InputError, match="longer than the 255 bytes allowed"):
        reproduce_paper(tmp_path / ("p" * 300))


@pytest.mark.parametrize("kind", ["folder", "fifo"])
def test_a_non_regular_file_where_an_output_goes_is_refused_first(tmp_path, no_work, kind):
    out = tmp_path / "paper"
    out.mkdir()
    target = out / PAPER_FILES["fig7"]
    if kind == "folder":
        target.mkdir()
    else:
        os.mkfifo(target)
    with pytest.raises(InputError, match=re.escape(PAPER_FILES["fig7"])):
        reproduce_paper(out)
    assert target.is_dir() if kind == "folder" else target.is_fifo()
    assert [p.name for p in out.iterdir()] == [PAPER_FILES["fig7"]]  # no staging left


def test_a_failure_halfway_leaves_the_folder_as_it_was(tmp_path, monkeypatch):
    """Fig 7 is already written when Fig 8 fails: neither may reach the folder."""
    out = tmp_path / "paper"
    out.mkdir()
    (out / "report.md").write_text("old report\n", encoding="utf-8")
    calls = []
    original = gffsim.plotting.plot_time_history

    def fail_second(result, **kwargs):
        calls.append(kwargs["path"])
        if len(calls) == 2:
            assert os.path.getsize(calls[0]) > 0  # the first figure does exist, staged
            raise OSError(28, "No space left on device")
        return original(result, **kwargs)

    monkeypatch.setattr(gffsim.plotting, "plot_time_history", fail_second)
    with pytest.raises(OSError, match="No space left"):
        reproduce_paper(out)
    assert [p.name for p in out.iterdir()] == ["report.md"]
    assert (out / "report.md").read_text(encoding="utf-8") == "old report\n"
    assert not os.path.exists(calls[0])  # the staged Fig 7 is gone too


def test_a_failure_leaves_no_new_folder(tmp_path, monkeypatch):
    def broken(folder):
        raise InputError("sample data: unreadable")

    monkeypatch.setattr(gffsim.windtunnel, "paper_section", broken)
    with pytest.raises(InputError, match="unreadable"):
        reproduce_paper(tmp_path / "paper")
    assert list(tmp_path.iterdir()) == []


def test_report_has_the_papers_loop_with_the_truth_recovered(report):
    # the synthetic flight test identified with CL_alpha held: in still air each coefficient
    # must come back within 3 of its standard errors of the truth it was flown with
    text = _text(report)
    loop = text.split("## The paper's loop", 1)[1].split("\n## ", 1)[0]
    assert "held at the wind-tunnel value" in loop
    still = loop.split("### Still air", 1)[1].split("###", 1)[0]
    rows = [line for line in still.splitlines() if line.startswith("| C") and "---" not in line]
    assert {row.split("|")[1].strip() for row in rows} == {
        "CD0", "CL0", "Cm0", "Cm_alpha_per_rad", "Cm_q_per_rad", "Cm_delta_e_per_rad",
    }  # fmt: skip
    for row in rows:
        cells = [cell.strip() for cell in row.strip("|").split("|")]
        truth, found = float(cells[2]), float(cells[3])
        error = max(float(cells[4]), float(cells[5]))
        assert abs(found - truth) <= 3 * error, cells
    assert "fig_identification_fit.png" in loop
