"""``gffsim design-input``: an elevator input for identification, and its predicted errors.

Designs a multisine (SIDPAC mkmsswp), 3-2-1-1 or doublet
(:mod:`gffsim.identification.input_design`), flies it from trim to hold alpha and n_z within
limits, predicts the standard errors an output-error fit of that flight would reach (Fisher
information), and writes the input as the CSV ``gffsim simulate --maneuver file:CSV`` flies.
Importing this module loads neither scipy, numba nor matplotlib.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from gffsim.cli import _aircraft_option, _Deferred, _trim_point
from gffsim.cli_common import FiniteFloat, OutputPlan, json_text
from gffsim.cli_identify_transfer_function import parse_band
from gffsim.errors import InputError, shown

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

__all__ = ["design_input"]


def _rows(kind: str, shape: Any, amplitude: float, duration_s: float, rate_hz: float) -> tuple:
    """The CSV's time and elevator samples (held between rows, as simulate flies them)."""
    import numpy as np

    if kind == "multisine":
        t = np.append(shape.time_s, shape.duration_s)
        u = np.append(
            shape.signals[:, 0] * amplitude / float(np.max(np.abs(shape.signals[:, 0]))), 0.0
        )
        return t, u
    times = np.array((0.0, *shape.breakpoints_s))
    values = np.array((0.0, *shape.levels)) * amplitude / max(abs(v) for v in shape.levels)
    keep = times <= duration_s
    return times[keep], values[keep]


@dataclass(frozen=True)
class _Settings:
    aircraft_label: str
    duration_s: float
    amplitude_rad: float
    band_hz: tuple[float, float]
    n_inputs: int
    start_s: float
    rate_hz: float
    nz_limits_g: tuple[float, float]


@dataclass(frozen=True)
class _Designed:
    summary: dict[str, Any]
    lines: list[str]
    time_s: Any
    elevator_rad: Any
    mode: Any


def _design(kind: str, model: Any, start: Any, settings: _Settings) -> _Designed:
    """One design: its shape, its amplitude after the limits, its predicted standard errors."""
    from gffsim.identification import input_design as design
    from gffsim.inputs import Sampled

    mode = design.short_period_mode(model, start)
    duration_s = settings.duration_s
    described: dict[str, Any] = {"type": kind}
    lines: list[str] = []
    if kind == "multisine":
        rate_hz = settings.rate_hz
        if abs(round(duration_s * rate_hz) - duration_s * rate_hz) > 1e-6:
            raise InputError(
                f"--duration {duration_s:g} s is not a whole number of samples at --rate "
                f"{rate_hz:g} Hz"
            )
        shape: Any = design.orthogonal_multisines(
            settings.n_inputs, duration_s, 1.0 / rate_hz, settings.band_hz
        )
        described["inputs"] = [
            {
                "harmonics": [int(k) for k in shape.harmonics[j]],
                "frequencies_hz": [float(f) for f in shape.frequencies_hz[j]],
                "phases_rad": [float(p) for p in shape.phases_rad[j]],
                "relative_peak_factor": float(shape.relative_peak_factors[j]),
            }
            for j in range(settings.n_inputs)
        ]
        rpfs = ", ".join(f"{d['relative_peak_factor']:.3f}" for d in described["inputs"])
        lines.append(
            f"{shape.harmonics[0].size} harmonics on the elevator; relative peak factors {rpfs}"
        )
    else:
        if not math.isfinite(mode.wn_radps) or mode.wn_radps <= 0:
            raise InputError(
                f"{shown(settings.aircraft_label)} has no short-period frequency at this trim "
                f"to size a {kind}"
            )
        shape = design.square_wave_input(kind, 1.0, mode.wn_radps, start_s=settings.start_s)
        width = shape.parts[0].width_s
        described["width_s"] = float(width)
        described["rule"] = (
            f"the input's energy peak on the short period: width {design.PEAK_WIDTH_DOUBLET:.3f}/wn"
            if kind == "doublet"
            else f"the 3-2-1-1's mid-band energy peak on the short period: width "
            f"{design.PEAK_WIDTH_3211:.3f}/wn"
        )
        end = settings.start_s + width * (2 if kind == "doublet" else 7)
        if end > duration_s:
            raise InputError(
                f"the {kind} ends at {end:.3g} s, after --duration {duration_s:g} s; lengthen it"
            )
        lines.append(f"pulse width {width:.3g} s ({described['rule']})")
    t0, u0 = _rows(kind, shape, 1.0, duration_s, settings.rate_hz)
    limited = design.fit_to_limits(
        model,
        start,
        Sampled(t0, u0, "zoh"),
        settings.amplitude_rad,
        duration_s,
        nz_limits_g=settings.nz_limits_g,
    )
    u = u0 * limited.amplitude_rad
    prediction = design.predicted_standard_errors(model, start, Sampled(t0, u, "zoh"), duration_s)
    scale_text = (
        "as asked"
        if limited.limiting == "none"
        else f"cut to {100 * limited.scale:.0f} % by the {limited.limiting} limit"
    )
    lines.append(
        f"amplitude {math.degrees(limited.amplitude_rad):.3g} deg ({scale_text}); alpha "
        f"{math.degrees(limited.alpha_range_rad[0]):.3g} to "
        f"{math.degrees(limited.alpha_range_rad[1]):.3g} deg, n_z {limited.nz_range_g[0]:.3g} "
        f"to {limited.nz_range_g[1]:.3g} g"
    )
    summary = {
        "design": described,
        "amplitude_deg": math.degrees(limited.amplitude_rad),
        "scale": limited.scale,
        "limited_by": limited.limiting,
        "alpha_range_deg": [math.degrees(a) for a in limited.alpha_range_rad],
        "nz_range_g": list(limited.nz_range_g),
        "predicted_standard_errors": prediction.summary(),
        "outputs": list(prediction.outputs),
        "noise_std": [float(v) for v in prediction.noise_std],
    }
    return _Designed(summary, lines, t0, u, mode)


def _write_csv(path: Path, t: NDArray[np.float64], u: NDArray[np.float64]) -> None:
    lines = ["time_s,elevator_rad", *(f"{a:.6f},{b:.9e}" for a, b in zip(t, u, strict=True))]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _plot(path: Path, t: Any, u: Any, title: str) -> None:
    import numpy as np
    from matplotlib.figure import Figure

    from gffsim.plotting import save_figure

    figure = Figure(figsize=(7.0, 3.2), layout="constrained")
    axes = figure.subplots()
    axes.step(t, np.degrees(u), where="post")
    axes.set_xlabel("time [s]")
    axes.set_ylabel("elevator increment [deg]")
    axes.grid(True, alpha=0.3)
    axes.set_title(title, fontsize=9)
    save_figure(figure, path)


@click.command("design-input")
@click.option(
    "--type",
    "kind",
    type=click.Choice(["multisine", "3211", "doublet"]),
    default="multisine",
    show_default=True,
    help="multisine: harmonics of 1/duration over --band, phases of least peak factor; 3211 and "
    "doublet: pulse widths from the short period (the input's energy peak on its frequency).",
)
@click.option(
    "--band",
    default="0.1:2",
    show_default=True,
    metavar="LOW:HIGH",
    help="Multisine band [Hz, 0.001 to 1000], clipped to 2/duration and the Nyquist frequency.",
)
@click.option(
    "--duration",
    "duration_s",
    type=FiniteFloat(2.0, 600.0),
    default=20.0,
    show_default=True,
    metavar="S",
    help="Length of the record [s, 2 to 600]; the multisine is periodic on it.",
)
@click.option(
    "--amplitude-deg",
    type=FiniteFloat(0.01, 20.0),
    default=2.0,
    show_default=True,
    metavar="DEG",
    help="Largest elevator increment over trim [deg, 0.01 to 20], cut down if the flight "
    "breaks the alpha, n_z or elevator limits.",
)
@click.option(
    "--inputs",
    "n_inputs",
    type=click.IntRange(1, 6),
    default=1,
    show_default=True,
    help="Multisine: the number of mutually orthogonal inputs to share the band (1 to 6); the "
    "elevator takes every N-th harmonic, the others are reported for other surfaces.",
)
@click.option(
    "--start",
    "start_s",
    type=FiniteFloat(0.0, 600.0),
    default=1.0,
    show_default=True,
    metavar="S",
    help="3211 and doublet: when the first pulse starts [s, 0 to 600].",
)
@click.option(
    "--rate",
    "rate_hz",
    type=FiniteFloat(10.0, 1000.0),
    default=100.0,
    show_default=True,
    metavar="HZ",
    help="Multisine sample rate of the CSV [Hz, 10 to 1000].",
)
@click.option(
    "--nz-min",
    type=FiniteFloat(-5.0, 0.99),
    default=0.0,
    show_default=True,
    metavar="G",
    help="Lowest load factor n_z allowed in flight [g, -5 to 0.99].",
)
@click.option(
    "--nz-max",
    type=FiniteFloat(1.01, 10.0),
    default=2.0,
    show_default=True,
    metavar="G",
    help="Highest load factor n_z allowed in flight [g, 1.01 to 10].",
)
@click.option(
    "--aircraft", cls=_Deferred, resolve=_aircraft_option, show_default=True, metavar="NAME|PATH"
)
@_trim_point("")
@click.option("--out", "out_path", required=True, metavar="FILE.csv", help="The input CSV.")
@click.option("--plot", "plot_path", metavar="FILE.png", help="A plot of the input.")
@click.option(
    "--compare",
    is_flag=True,
    help="Also design the other two types with the same options and print their predicted "
    "standard errors beside this one's (the file is still this --type).",
)
@click.option("--json", "as_json", is_flag=True, help="Print the design as JSON.")
def design_input(
    kind: str,
    band: str,
    duration_s: float,
    amplitude_deg: float,
    n_inputs: int,
    start_s: float,
    rate_hz: float,
    nz_min: float,
    nz_max: float,
    aircraft: str,
    airspeed_mps: float,
    altitude_m: float,
    out_path: str,
    plot_path: str | None,
    compare: bool,
    as_json: bool,
) -> None:
    """Design an elevator input (multisine, 3-2-1-1, doublet) and predict its standard errors.

    Writes FILE.csv with the header time_s,elevator_rad (increments over trim), which
    gffsim simulate --maneuver file:FILE.csv flies. The amplitude is flown from trim first and
    cut until alpha stays in the aircraft's aerodynamic range, n_z within --nz-min/--nz-max
    and the elevator within its travel. The predicted standard errors are the Cramer-Rao
    bounds of the seven aerodynamic derivatives from the Fisher information of the flight,
    with the sensor noise of the model file (gffsim's default sensors when it has none): a
    lower bound to compare designs before flying. For example: gffsim design-input --type
    multisine --band 0.1:2 --duration 20 --amplitude-deg 2 --out in.csv.
    """
    low, high = parse_band(band)
    if kind != "multisine" and n_inputs != 1:
        raise InputError(f"--inputs {n_inputs} is for --type multisine, not {kind}")
    if kind != "multisine" and start_s >= duration_s:
        raise InputError(
            f"--start {start_s:g} s must be before the end, --duration {duration_s:g} s"
        )
    plan = OutputPlan(inputs=[aircraft])
    out = plan.file("--out", out_path)
    figure = plan.figure("--plot", plot_path)
    assert out is not None  # required

    from gffsim.cli import load_aircraft
    from gffsim.trim import trim

    model = load_aircraft(aircraft)
    start = trim(model, airspeed_mps, altitude_m)
    settings = _Settings(
        aircraft_label=aircraft,
        duration_s=duration_s,
        amplitude_rad=math.radians(amplitude_deg),
        band_hz=(low, high),
        n_inputs=n_inputs,
        start_s=start_s,
        rate_hz=rate_hz,
        nz_limits_g=(nz_min, nz_max),
    )
    chosen = _design(kind, model, start, settings)
    others = {}
    if compare:
        for other in ("multisine", "3211", "doublet"):
            if other != kind:
                others[other] = _design(other, model, start, settings)
    summary: dict[str, Any] = {
        **chosen.summary,
        "aircraft": model.name,
        "trim": {"airspeed_mps": airspeed_mps, "altitude_m": altitude_m},
        "short_period": {"wn_radps": float(chosen.mode.wn_radps), "zeta": float(chosen.mode.zeta)},
        "requested_amplitude_deg": amplitude_deg,
        "out": shown(str(out)),
    }
    if compare:
        summary["compare"] = {
            name: {
                key: entry.summary[key]
                for key in ("design", "amplitude_deg", "limited_by", "predicted_standard_errors")
            }
            for name, entry in {kind: chosen, **others}.items()
        }
    t, u = chosen.time_s, chosen.elevator_rad
    with plan.writing() as staged:
        _write_csv(staged(out), t, u)
        if figure is not None:
            _plot(staged(figure), t, u, f"{kind} for {model.name} at {airspeed_mps:g} m/s")
    if as_json:
        click.echo(json_text(summary, what="design-input --json"))
        return
    mode = chosen.mode
    click.echo(
        f"{kind} for {model.name} at {airspeed_mps:g} m/s, {altitude_m:g} m; short period "
        f"wn {mode.wn_radps:.3g} rad/s, zeta {mode.zeta:.3g}"
    )
    for line in chosen.lines:
        click.echo(f"  {line}")
    prediction = chosen.summary["predicted_standard_errors"]
    click.echo(
        "  predicted standard errors, the Cramer-Rao lower bounds for white sensor noise "
        f"(outputs {', '.join(chosen.summary['outputs'])}; a fit's own errors come out larger):"
    )
    for name, entry in prediction.items():
        click.echo(
            f"    {name:<20} {entry['value']:>11.5g} +- {entry['std_error']:.3g} "
            f"({100 * entry['relative']:.2g} %)"
        )
    if compare:
        designs = {kind: chosen, **others}
        click.echo(
            "compared (predicted standard error, in % of the value; amplitude after limits):"
        )
        click.echo(
            "    "
            + f"{'':<20}"
            + "".join(
                f"{n + ' ' + format(d.summary['amplitude_deg'], '.2g') + ' deg':>22}"
                for n, d in designs.items()
            )
        )
        for name in prediction:
            cells = "".join(
                f"{100 * d.summary['predicted_standard_errors'][name]['relative']:>21.2g}%"
                for d in designs.values()
            )
            click.echo(f"    {name:<20}{cells}")
    click.echo(f"wrote {shown(str(out))}" + (f" and {shown(str(figure))}" if figure else ""))
