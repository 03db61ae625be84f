"""Reproduce COB-2021-1010 with the embedded GFF: the wind-tunnel blockage table and Fig 6
(§3, §5.1), then parameters, trim, Figs 7 and 8 and the stability verdict (§5.2), with the modes
and handling qualities the paper does not compute, and the paper's loop (§5.2-6): a synthetic
flight test identified with the wind-tunnel lift curve held fixed
(:mod:`gffsim.identification.paper_loop`).

The paper does not state the flight condition or the doublet of its Figs 7 and 8; gffsim uses
40 m/s at 100 m, level, and a 1 deg elevator doublet starting at 1 s with a 0.5 s half-period.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from gffsim.aircraft.files import DEFAULT_AIRCRAFT, load_aircraft
from gffsim.aircraft.model import Aircraft
from gffsim.analysis.handling import CategoryLevels, HandlingQualities, handling_qualities
from gffsim.analysis.linearize import linearize
from gffsim.analysis.modes import ModalAnalysis, modal_analysis
from gffsim.analysis.response import OscillationEstimate, estimate_oscillation, settling_time_s
from gffsim.dynamics.longitudinal import STATE_NAMES, STATE_UNITS, State
from gffsim.errors import InputError, shown
from gffsim.fileio import atomic_text_writer, check_name_length, check_regular_target
from gffsim.inputs import doublet
from gffsim.report import handling_rows, markdown, metrics_rows, modes_rows
from gffsim.simulate import SimulationResult, simulate
from gffsim.trim import TrimResult, trim

__all__ = [
    "PAPER_CONDITION",
    "PAPER_FILES",
    "SHORT_PERIOD_WINDOW_S",
    "PaperReport",
    "StabilityVerdict",
    "judge_stability",
    "reproduce_paper",
    "response_length_s",
]

PAPER_CONDITION = {
    "airspeed_mps": 40.0,
    "altitude_m": 100.0,
    "gamma_rad": 0.0,
    "doublet_amplitude_rad": math.radians(1.0),
    "doublet_start_s": 1.0,
    "doublet_half_period_s": 0.5,
    "steady_duration_s": 60.0,
    "doublet_duration_s": 200.0,
}
_OSCILLATING = (State.AIRSPEED, State.ALPHA, State.THETA, State.PITCH_RATE)
RETURN_FRACTION = 0.05  # "back at trim": within 5 % of the peak deviation
SETTLE_FRACTION = 0.02  # short period settled: |q| within 2 % of its peak


@dataclass(frozen=True)
class StabilityVerdict:
    """Stability judged from a doublet response, as in COB-2021-1010 §5.2.

    Attributes
    ----------
    stable
        True when the run completed, the short period settled, the phugoid decays and airspeed,
        alpha, theta and pitch rate end within :data:`RETURN_FRACTION` of their peak deviation.
    short_period_settling_s
        Time after the doublet ends from which |q| stays within 2 % of its peak [s].
    phugoid
        Period and damping of the airspeed oscillation, from successive peaks (None if too few).
    final_fraction
        Largest |deviation from trim| over the last quarter of the run, as a fraction of the peak
        deviation, per oscillating state name.
    altitude_offset_m
        Altitude at the end minus trim altitude [m]. With thrust and elevator held, level trims
        exist at every altitude with the same rho V^2 (neutral height mode), so the doublet's
        net energy change leaves a small, constant offset instead of decaying.
    """

    stable: bool
    short_period_settling_s: float
    phugoid: OscillationEstimate | None
    final_fraction: dict[str, float]
    altitude_offset_m: float

    def summary(self) -> str:
        """One paragraph for people."""
        words = "stable: it returns to the trimmed condition" if self.stable else "NOT stable"
        parts = [
            f"The aircraft is {words}.",
            f"The short period settles {self.short_period_settling_s:.2f} s "
            "after the doublet ends.",
        ]
        if self.phugoid is not None:
            parts.append(
                f"The phugoid has a period of {self.phugoid.period_s:.1f} s and a damping ratio "
                f"of {self.phugoid.damping_ratio:.3f} (logarithmic decrement of airspeed peaks)."
            )
        worst = max(self.final_fraction, key=self.final_fraction.__getitem__)
        parts.append(
            f"Over the last quarter of the run every oscillating state is within "
            f"{100 * self.final_fraction[worst]:.2f} % of its peak deviation (largest: {worst})."
        )
        parts.append(
            f"Altitude settles {self.altitude_offset_m:+.2f} m from trim: the height mode is "
            "neutral with fixed thrust and elevator."
        )
        return " ".join(parts)


def judge_stability(result: SimulationResult, input_end_s: float) -> StabilityVerdict:
    """Judge stability from a doublet response that started at trim.

    Parameters
    ----------
    result
        A run that started from a :class:`~gffsim.trim.TrimResult`.
    input_end_s
        When the input ended [s].

    Returns
    -------
    StabilityVerdict
    """
    if result.trim is None:
        raise ValueError("judge_stability needs a run that started from a trim")
    deviation = result.states - result.trim.state
    t = result.time_s
    late = t >= t[-1] - 0.25 * (t[-1] - t[0])
    peak = np.abs(deviation).max(axis=0)
    fractions = {
        STATE_NAMES[i]: float(np.abs(deviation[late, i]).max() / peak[i]) if peak[i] > 0 else 0.0
        for i in _OSCILLATING
    }
    settling = (
        settling_time_s(t, deviation[:, State.PITCH_RATE], SETTLE_FRACTION, after_s=0.0)
        - input_end_s
    )
    try:
        phugoid: OscillationEstimate | None = estimate_oscillation(
            t, deviation[:, State.AIRSPEED], after_s=input_end_s
        )
    except ValueError:
        phugoid = None
    stable = (
        result.completed
        and np.isfinite(settling)
        and (phugoid is None or phugoid.damping_ratio > 0)
        and max(fractions.values()) < RETURN_FRACTION
    )
    return StabilityVerdict(
        stable=bool(stable),
        short_period_settling_s=float(max(settling, 0.0)),
        phugoid=phugoid,
        final_fraction=fractions,
        altitude_offset_m=float(deviation[-1, State.ALTITUDE]),
    )


@dataclass(frozen=True)
class PaperReport:
    """What :func:`reproduce_paper` computed and wrote.

    Attributes
    ----------
    trim
        The trim at :data:`PAPER_CONDITION`.
    steady
        The 60 s steady run (Fig 7).
    doublet
        The doublet run (Fig 8).
    steady_drift
        Largest |state - trim| over the steady run, per state name [state units].
    verdict
        Stability judged from the doublet run.
    modes
        Modal analysis of the model linearized about the trim.
    handling
        MIL-F-8785C levels, subscale and (for a subscale aircraft) full-scale equivalent.
    files
        Paths written, keyed by role (``"report"``, ``"fig7"``, ...).
    """

    trim: TrimResult
    steady: SimulationResult
    doublet: SimulationResult
    steady_drift: dict[str, float]
    verdict: StabilityVerdict
    modes: ModalAnalysis
    handling: HandlingQualities
    files: dict[str, Path] = field(default_factory=dict)


PAPER_FILES = {
    "fig6": "fig6_lift_curve.png",
    "fig7": "fig7_steady.png",
    "fig8": "fig8_doublet.png",
    "fig8_whole_run": "fig8_doublet_whole_run.png",
    "fig_identification": "fig_identification_fit.png",
    "report": "report.md",
}
"""The files :func:`reproduce_paper` writes, by role, in the order the report shows them."""

SHORT_PERIOD_WINDOW_S = (0.0, 10.0)
"""Time axis of Fig 8 [s]: the doublet and the short period it excites, as in the paper."""


def _output_folder(out_dir: str | Path) -> tuple[Path, Path]:
    """Check the output folder before any work; return it and a new staging folder.

    The staging folder is made where the files will end up (in ``out_dir`` if it exists, else
    beside it), which also proves that the place is writable.
    """
    out = Path(out_dir)
    where = f"output folder {shown(out)}"
    if not str(out_dir):
        raise InputError(f"{where}: give a folder name")
    check_name_length(out, label="output folder")
    try:
        exists, is_dir = out.exists(), out.is_dir()
    except OSError as error:
        raise InputError(f"{where}: cannot be used ({error.strerror})") from None
    if exists and not is_dir:
        raise InputError(f"{where}: exists and is not a folder")
    home = out if is_dir else out.parent
    if not home.is_dir():
        raise InputError(f"{where}: the folder {shown(home)} does not exist")
    for name in PAPER_FILES.values():
        check_regular_target(out / name, label="output")
    try:
        staging = Path(tempfile.mkdtemp(dir=home, prefix=".gffsim-paper-"))
    except OSError as error:
        raise InputError(f"{where}: cannot write in {shown(home)} ({error.strerror})") from None
    return out, staging


def _commit(staging: Path, out: Path) -> dict[str, Path]:
    """Move the staged files into ``out``: the whole folder at once if ``out`` is new."""
    for name in PAPER_FILES.values():
        if not (staging / name).is_file():
            raise RuntimeError(f"the paper reproduction did not write {name}")  # a bug
    os.chmod(staging, 0o755)
    if not out.exists():
        try:
            os.rename(staging, out)  # one step: the folder appears complete
            return {role: out / name for role, name in PAPER_FILES.items()}
        except OSError:
            pass  # made meanwhile: fall back to moving the files
    for name in PAPER_FILES.values():  # refuse before touching anything
        check_regular_target(out / name, label="output")
    for name in PAPER_FILES.values():
        os.replace(staging / name, out / name)
    return {role: out / name for role, name in PAPER_FILES.items()}


def reproduce_paper(out_dir: str | Path = "paper", aircraft: Aircraft | None = None) -> PaperReport:
    """Run COB-2021-1010 §5.2 and write its figures and a Markdown report into ``out_dir``.

    The output folder is checked before any work. Every file is made in a staging folder and
    moved into ``out_dir`` only when all of them are done, so a failure leaves ``out_dir`` as
    it was (all files or none; see :data:`PAPER_FILES`).

    Parameters
    ----------
    out_dir
        Output folder. It is created if missing; the folder that holds it must exist. Files of
        the same names in it are replaced; other files are left alone.
    aircraft
        The aircraft; the built-in ``gff14`` by default.

    Returns
    -------
    PaperReport

    Raises
    ------
    InputError
        If ``out_dir`` cannot take the files (not a folder, missing parent, not writable, or one
        of the file names there is a folder or a device).
    """
    out, staging = _output_folder(out_dir)
    try:
        chosen = aircraft if aircraft is not None else load_aircraft(DEFAULT_AIRCRAFT)
        report = _reproduce(staging, chosen)
        files = _commit(staging, out)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return replace(report, files=files)


def _reproduce(folder: Path, aircraft: Aircraft) -> PaperReport:
    c = PAPER_CONDITION
    trimmed = trim(aircraft, c["airspeed_mps"], c["altitude_m"], c["gamma_rad"])

    steady = simulate(aircraft, trimmed, c["steady_duration_s"])
    drift = np.abs(steady.states - trimmed.state)
    drift[:, State.DISTANCE] = np.abs(
        steady.distance_m - trimmed.airspeed_mps * np.cos(trimmed.gamma_rad) * steady.time_s
    )
    steady_drift = dict(zip(STATE_NAMES, drift.max(axis=0).tolist(), strict=True))

    manoeuvre = doublet(
        c["doublet_amplitude_rad"], c["doublet_start_s"], c["doublet_half_period_s"]
    )
    response = simulate(aircraft, trimmed, c["doublet_duration_s"], elevator=manoeuvre)
    verdict = judge_stability(response, manoeuvre.breakpoints_s[-1])

    files = {role: folder / name for role, name in PAPER_FILES.items()}
    first, last = SHORT_PERIOD_WINDOW_S
    steady_s, doublet_s = response_length_s(steady), response_length_s(response)
    from gffsim.plotting import plot_time_history

    # The plot adds a second title line naming the aircraft, condition and manoeuvre
    # (SimulationResult.title); the first line says which figure of the paper and which view.
    # The figures are plain matplotlib Figure objects (no pyplot), freed with their references.
    plot_time_history(
        steady, path=files["fig7"], title=f"Fig 7: steady flight, a {steady_s:g} s run"
    )
    plot_time_history(
        response,
        path=files["fig8"],
        time_window_s=SHORT_PERIOD_WINDOW_S,
        title=f"Fig 8: the short period, {first:g} to {last:g} s of a {doublet_s:g} s run",
    )
    plot_time_history(
        response,
        path=files["fig8_whole_run"],
        title=f"Fig 8, whole run: the same doublet over {doublet_s:g} s, and the phugoid",
    )
    modes = modal_analysis(linearize(aircraft, trimmed))
    handling = handling_qualities(modes, scale=aircraft.scale)
    from gffsim.windtunnel import paper_section

    tunnel_text, tunnel_files = paper_section(folder)
    if tunnel_files.get("fig6") != files["fig6"]:
        raise RuntimeError(f"Fig 6 was written to {tunnel_files}, not {files['fig6']}")  # a bug
    from gffsim.identification.paper_loop import paper_section as loop_section

    loop_text, loop_files = loop_section(folder, aircraft)
    if loop_files.get("fig_identification") != files["fig_identification"]:  # a bug
        raise RuntimeError(f"the loop's figure went to {loop_files}")
    report = PaperReport(trimmed, steady, response, steady_drift, verdict, modes, handling, files)
    with atomic_text_writer(files["report"]) as stream:
        stream.write(_markdown(report, aircraft, tunnel_text) + "\n" + loop_text)
    return report


def response_length_s(result: SimulationResult) -> float:
    """Length of a run [s]: its last time minus its first.

    Parameters
    ----------
    result
        The run.

    Returns
    -------
    float
    """
    return float(result.time_s[-1] - result.time_s[0])


def _markdown(report: PaperReport, aircraft: Aircraft, tunnel_text: str) -> str:
    c = PAPER_CONDITION
    steady_s, doublet_s = response_length_s(report.steady), response_length_s(report.doublet)
    first, last = SHORT_PERIOD_WINDOW_S
    input_end_s = c["doublet_start_s"] + 2 * c["doublet_half_period_s"]
    t = report.trim
    d = aircraft.aero
    rows = [
        ("mass.mass_kg", "mass m", aircraft.mass_kg, "kg"),
        ("mass.inertia_yy_kgm2", "pitch inertia Iyy", aircraft.inertia_yy_kgm2, "kg m^2"),
        ("geometry.mean_chord_m", "mean chord c", aircraft.mean_chord_m, "m"),
        ("geometry.span_m", "span b", aircraft.span_m, "m"),
        ("geometry.wing_area_m2", "wing area S", aircraft.wing_area_m2, "m^2"),
        ("aerodynamics.oswald_efficiency", "Oswald factor e", d.oswald_efficiency, "-"),
        ("aerodynamics.CD0", "C_D0", d.cd0, "-"),
        ("aerodynamics.CL0", "C_L0", d.cl0, "-"),
        ("aerodynamics.CL_alpha_per_rad", "C_L_alpha", d.cl_alpha_per_rad, "1/rad"),
        ("aerodynamics.Cm0", "C_m0", d.cm0, "-"),
        ("aerodynamics.Cm_alpha_per_rad", "C_m_alpha", d.cm_alpha_per_rad, "1/rad"),
        ("aerodynamics.Cm_q_per_rad", "C_m_q", d.cm_q_per_rad, "1/rad"),
        ("aerodynamics.Cm_delta_e_per_rad", "C_m_delta_e", d.cm_delta_e_per_rad, "1/rad"),
        ("propulsion.thrust_max_N", "maximum thrust", aircraft.thrust_max_N, "N"),
        ("propulsion.thrust_idle_N", "idle thrust", aircraft.thrust_idle_N, "N"),
        ("propulsion.thrust_offset_z_m", "thrust offset Z_E", aircraft.thrust_offset_z_m, "m"),
    ]
    lines = [
        f"# COB-2021-1010 reproduced with gffsim: {aircraft.name}",
        "",
        aircraft.description,
        "",
        "Equations 9-19 of the paper, with eq 10 corrected to `-F_T sin(alpha)`.",
        "",
        "The flight condition and the doublet of Figs 7 and 8 are an estimate: the paper "
        f"gives none. gffsim flies {c['airspeed_mps']:g} m/s at "
        f"{c['altitude_m']:g} m, level, and a {math.degrees(c['doublet_amplitude_rad']):g} deg "
        f"elevator doublet from {c['doublet_start_s']:g} s with a "
        f"{c['doublet_half_period_s']:g} s half-period; the steady run lasts {steady_s:g} s and "
        f"the doublet run {doublet_s:g} s.",
        "",
        tunnel_text,
        "",
        "## Parameters",
        "",
        "| parameter | value | unit | source |",
        "|---|---|---|---|",
    ]
    lines += [
        f"| {label} | {value:.6g} | {unit} | {aircraft.sources.get(key, '-')} |"
        for key, label, value, unit in rows
    ]
    lines += [
        f"| aspect ratio b^2/S | {aircraft.aspect_ratio:.4f} | - | derived |",
        "",
        f"## Trim: {t.airspeed_mps:g} m/s, {t.altitude_m:g} m, level",
        "",
        "| quantity | value |",
        "|---|---|",
        f"| alpha | {math.degrees(t.alpha_rad):.4f} deg |",
        f"| theta | {math.degrees(t.theta_rad):.4f} deg |",
        f"| elevator (+ trailing edge down) | {math.degrees(t.elevator_rad):+.4f} deg |",
        f"| thrust | {t.thrust_N:.3f} N |",
        f"| largest residual | {np.max(np.abs(t.residuals)):.2e} |",
        "",
        f"## Fig 7: steady flight, a {steady_s:g} s run",
        "",
        f"The trimmed aircraft flown for {steady_s:g} s with the controls held.",
        "",
        f"![Fig 7: steady flight, {steady_s:g} s]({PAPER_FILES['fig7']})",
        "",
        "Largest drift from trim over the run (distance against V t):",
        "",
        "| state | drift |",
        "|---|---|",
    ]
    lines += [
        f"| {name} | {report.steady_drift[name]:.2e} {unit} |"
        for name, unit in zip(STATE_NAMES, STATE_UNITS, strict=True)
    ]
    lines += [
        "",
        f"## Fig 8: elevator doublet, {math.degrees(c['doublet_amplitude_rad']):g} deg, "
        f"start {c['doublet_start_s']:g} s, half-period {c['doublet_half_period_s']:g} s, "
        f"a {doublet_s:g} s run",
        "",
        "The paper shows the doublet exciting the short period. Fig 8 shows the first "
        f"{last - first:g} s of the {doublet_s:g} s run: the doublet ends at "
        f"{input_end_s:g} s and the pitch rate settles "
        f"{report.verdict.short_period_settling_s:.2f} s later.",
        "",
        f"![Fig 8: short period, {first:g} to {last:g} s of the {doublet_s:g} s run]"
        f"({PAPER_FILES['fig8']})",
        "",
        f"The whole {doublet_s:g} s run shows the slow phugoid that follows, on which the "
        "stability verdict below also rests.",
        "",
        f"![Fig 8, whole run: {doublet_s:g} s]({PAPER_FILES['fig8_whole_run']})",
        "",
        "## Stability verdict",
        "",
        report.verdict.summary(),
        "",
        "## Modes (linearized about the trim)",
        "",
        "The paper judges stability from the doublet response only; these are the eigenvalues",
        "of the model linearized about the same trim, with the classical approximations.",
        "",
        markdown(modes_rows(report.modes)),
        "",
        "## Handling qualities (MIL-F-8785C)",
        "",
        markdown(metrics_rows(report.handling)),
        "",
        markdown(handling_rows(report.handling)),
        "",
        _handling_verdict(report.handling),
        "",
    ]
    return "\n".join(lines)


def _handling_verdict(hq: HandlingQualities) -> str:
    def levels(by_category: dict[str, CategoryLevels]) -> str:
        return "; ".join(
            f"Category {c}: short period {_level_words(v.short_period)}, "
            f"phugoid {_level_words(v.phugoid)}"
            for c, v in by_category.items()
        )

    text = f"Subscale, as flown: {levels(hq.subscale_levels)}."
    if hq.full_scale is not None:
        text += (
            f" Full-scale equivalent (n = {hq.scale:g}): {levels(hq.full_scale_levels)}."
            f" Similarity assumption: {hq.similarity}"
        )
    return text


def _level_words(level: int) -> str:
    return f"Level {level}" if level <= 3 else "worse than Level 3"
