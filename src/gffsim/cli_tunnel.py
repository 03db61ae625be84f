"""``gffsim tunnel``: wind-tunnel blockage and data reduction. No physics here.

Registered in :mod:`gffsim.cli` with ``cli.add_command(tunnel)``; errors are
:class:`gffsim.errors.InputError` (one stderr line, exit 2 through :func:`gffsim.cli.main`).
"""

from __future__ import annotations

import hashlib
import json
import math
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import click
import numpy as np

from gffsim.cli_common import FiniteFloat, OutputPlan, json_text
from gffsim.errors import GffsimWarning, InputError, shown
from gffsim.windtunnel.aerotables import (
    DEFAULT_ALPHA_BIN_RAD,
    MAX_TABLE_POINTS,
    MIN_TABLE_POINTS,
    TunnelAeroModel,
    tunnel_aero_model,
)
from gffsim.windtunnel.blockage import solid_blockage_of
from gffsim.windtunnel.files import (
    BUILTIN_MODELS,
    BUILTIN_TUNNELS,
    DEFAULT_MODEL,
    DEFAULT_TUNNEL,
    load_model,
    load_tunnel,
)
from gffsim.windtunnel.liftcurve import DEFAULT_LINEAR_FALSE_ALARM
from gffsim.windtunnel.pipeline import SAMPLE_DATA, TunnelResult, reduce_file
from gffsim.windtunnel.reduction import CORRECTIONS, Corrections
from gffsim.windtunnel.report import blockage_summary, reduction_summary

__all__ = ["tunnel"]

F = TypeVar("F", bound=Callable[..., Any])

_TUNNEL_HELP = f"Built-in tunnel ({', '.join(BUILTIN_TUNNELS)}) or a tunnel TOML file."
_MODEL_HELP = f"Built-in test model ({', '.join(BUILTIN_MODELS)}) or a model TOML file."


def _tunnel_and_model(command: F) -> F:
    """The --tunnel and --model options every tunnel command takes."""
    command = click.option(
        "--model",
        "model_name",
        default=DEFAULT_MODEL,
        show_default=True,
        metavar="NAME|PATH",
        help=_MODEL_HELP,
    )(command)
    return click.option(
        "--tunnel",
        "tunnel_name",
        default=DEFAULT_TUNNEL,
        show_default=True,
        metavar="NAME|PATH",
        help=_TUNNEL_HELP,
    )(command)


@click.group("tunnel", invoke_without_command=True)
@click.pass_context
def tunnel(context: click.Context) -> None:
    """Wind-tunnel reduction: blockage, wall corrections, lift curve (COB-2021-1010 §3, §5.1).

    The defaults are the tunnel and model of the paper (COB-2021-1010): ITA's tunnel and the
    GFF 3.8 % model; without RAW.csv, reduce uses the shipped SYNTHETIC example data.
    """
    if context.invoked_subcommand is None:  # plain `gffsim tunnel`: the help
        click.echo(context.get_help())


@tunnel.command("blockage")
@_tunnel_and_model
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
def blockage_command(tunnel_name: str, model_name: str, as_json: bool) -> None:
    """Solid blockage of wing and body and the dynamic-pressure factor (COB-2021-1010 eqs 2-8)."""
    the_tunnel, model = load_tunnel(tunnel_name), load_model(model_name)
    solid = solid_blockage_of(model, the_tunnel)
    if as_json:
        click.echo(json_text(blockage_summary(solid)))
        return
    f = solid.factors
    origin = "computed" if solid.factors_computed else "chart"
    rows = [
        ("mean thickness ratio t_a (eq 2)", f"{model.mean_thickness_ratio:.4f}", "-"),
        ("span ratio b/B (eq 3)", f"{model.span_ratio(the_tunnel):.4f}", "-"),
        ("fineness ratio d/l (eq 5)", f"{model.fineness_ratio:.4f}", "-"),
        (f"K1, tau1, K3 ({origin})", f"{f.k1:.4g}, {f.tau1:.4g}, {f.k3:.4g}", "-"),
        ("wing solid blockage (eq 4)", f"{solid.wing:.3e}", "-"),
        ("body solid blockage (eq 6)", f"{solid.body:.3e}", "-"),
        ("total blockage (eq 7)", f"{solid.total:.3e}", "-"),
        ("dynamic pressure factor q_c/q_u (eq 8)", f"{solid.dynamic_pressure_factor:.6f}", "-"),
    ]
    click.echo(f"{model.name} in {the_tunnel.name} (C = {the_tunnel.area_m2:g} m^2)")
    for name, value, unit in rows:
        click.echo(f"  {name:<40} {value:>22} {unit}")


def _reynolds_in_flight(chord_m: float, airspeed_mps: float, altitude_m: float) -> float:
    from gffsim.atmosphere import dynamic_viscosity_Pas, isa

    air = isa(altitude_m)
    mu = float(dynamic_viscosity_Pas(air.temperature_K))
    return float(air.density_kgpm3) * airspeed_mps * chord_m / mu


def _data_file_label(raw_path: Path, is_sample: bool) -> str:
    """The raw file by name and SHA-256 (never an absolute path: the model file travels)."""
    digest = hashlib.sha256(raw_path.read_bytes()).hexdigest()
    shipped = " (the SYNTHETIC sample shipped with gffsim)" if is_sample else ""
    return f"{shown(raw_path.name)}{shipped}, SHA-256 {digest}"


def _aircraft_label(aircraft_name: str) -> str:
    from gffsim.aircraft.files import BUILTIN_AIRCRAFT

    if aircraft_name in BUILTIN_AIRCRAFT and not Path(aircraft_name).is_file():
        return f"built-in aircraft {aircraft_name}"
    return f"model file {shown(Path(aircraft_name).name)}"


def _checked_tunnel_model(
    result: TunnelResult, aspect_ratio: float, bin_width_rad: float
) -> TunnelAeroModel:
    """The tables and fits for the model file, refused in one line if they cannot be written."""
    source = shown(result.reduced.source)
    model = tunnel_aero_model(result.reduced, result.analysis, aspect_ratio, bin_width_rad)
    count, width_deg = model.alpha_rad.size, math.degrees(bin_width_rad)
    if count < MIN_TABLE_POINTS:
        raise InputError(
            f"{source}: runs {', '.join(model.runs)} give {count} distinct alphas (within "
            f"--alpha-bin {width_deg:g} deg); a model-file table needs at least "
            f"{MIN_TABLE_POINTS}; no model file is written"
        )
    if count > MAX_TABLE_POINTS:
        raise InputError(
            f"{source}: runs {', '.join(model.runs)} give {count} distinct alphas (within "
            f"--alpha-bin {width_deg:g} deg); a model-file table holds at most "
            f"{MAX_TABLE_POINTS}: give a wider --alpha-bin; no model file is written"
        )
    tables = {"C_L": model.lift, "C_D": model.drag, "C_m": model.pitching_moment}
    for name, values in {"alpha": model.alpha_rad, **tables}.items():
        if values is not None and not np.all(np.isfinite(values)):
            raise InputError(
                f"{source}: the averaged {name} table is not finite; no model file is written"
            )
    if model.drag is not None and float(np.min(model.drag)) < 0.0:
        raise InputError(
            f"{source}: the averaged C_D is negative at alpha "
            f"{math.degrees(float(model.alpha_rad[np.argmin(model.drag)])):.2f} deg; check "
            "the axial force and its tare; no model file is written"
        )
    k = model.induced_drag_factor
    if k is not None and not k.value > 0.0:
        raise InputError(
            f"{source}: the drag polar over the linear range gives k = {k.value:.3g} <= 0 "
            "(C_D does not rise with C_L^2), so no Oswald factor; no model file is written"
        )
    return model


def _interval(low: float, high: float, digits: int) -> str:
    """``95 % CI low to high``; an infinite upper bound is "unbounded"."""
    top = f"{high:.{digits}f}" if math.isfinite(high) else "unbounded"
    return f"95 % CI {low:.{digits}f} to {top}"


def _updated_aircraft(
    result: TunnelResult,
    aircraft: Any,
    data_label: str,
    base_label: str,
    new_name: str,
    flight_airspeed_mps: float,
    flight_altitude_m: float,
    bin_width_rad: float,
) -> tuple[Any, str]:
    """The aircraft with the tunnel's tables and linear-range derivatives, and its file header,
    checked, not written."""
    from gffsim.aircraft import AeroTables
    from gffsim.aircraft.files import aircraft_to_data, parse_aircraft

    fit, analysis = result.analysis.recommended, result.analysis
    re_test = float(np.mean(result.reduced.reynolds_number))
    re_flight = _reynolds_in_flight(aircraft.mean_chord_m, flight_airspeed_mps, flight_altitude_m)
    ci_0, ci_a = fit.intercept_ci, fit.slope_ci
    numbers = {
        "CL0": float(fit.intercept),
        "CL_alpha": float(fit.slope),
        "CL0 interval": float(ci_0[1] - ci_0[0]),
        "CL_alpha interval": float(ci_a[1] - ci_a[0]),
        "test Reynolds number": re_test,
    }
    for name, value in numbers.items():
        if not math.isfinite(value):
            raise InputError(
                f"{shown(result.reduced.source)}: the {name} of the reduction is not finite; "
                "no model file is written"
            )
    if not math.isfinite(re_flight):
        raise InputError(
            f"--update-aircraft: the flight Reynolds number of {base_label} is not finite "
            "(check its mean_chord_m, --flight-airspeed and --flight-altitude)"
        )
    model = _checked_tunnel_model(result, aircraft.aspect_ratio, bin_width_rad)
    runs = ", ".join(model.runs)
    offset = ", ".join(analysis.repeatability.offset_runs) or "none"
    off = [n for n in CORRECTIONS if not getattr(result.reduced.corrections, n.replace("-", "_"))]
    linear_deg = math.degrees(analysis.alpha_linear_max_rad)
    test = f"tunnel {result.tunnel.name}, model {result.model.name}"
    where = (
        f"wind tunnel: {data_label}, {test}, runs {runs} (offset runs left out: {offset}), "
        f"alpha <= {linear_deg:.1f} deg, Re {re_test:.3g} (flight {re_flight:.3g})"
    )
    x_ref = result.model.reference_x_over_chord
    reference = (
        f"the test model's moment reference point, {x_ref:g} of the mean chord aft of its "
        "leading edge"
        if x_ref is not None
        else "the test model's moment reference point (its position on the chord not given)"
    )
    cg = (
        f"moments about {reference}, taken as the aircraft's centre of gravity (the model file "
        "holds no c.g. position, and no transfer is made)"
    )
    lo_deg, hi_deg = (math.degrees(float(model.alpha_rad[i])) for i in (0, -1))
    bin_deg = math.degrees(model.bin_width_rad)
    table_where = (
        f"wind tunnel: {data_label}, {test}, corrected points of runs {runs} (offset runs left "
        f"out: {offset}), {model.alpha_rad.size} alphas from {lo_deg:.3f} to {hi_deg:.3f} deg: "
        f"binned by corrected alpha (a bin takes the points up to {bin_deg:g} deg above its "
        "lowest) and averaged (arithmetic mean of alpha and coefficient)"
    )
    # the base's tables are replaced, and so are their sources
    sources = {k: v for k, v in aircraft.sources.items() if not k.startswith("aerodynamics.tables")}
    sources["aerodynamics.CL0"] = (
        f"{where}; 95 % CI {ci_0[0]:+.4f} to {ci_0[1]:+.4f} ({fit.interval_basis})"
    )
    sources["aerodynamics.CL_alpha_per_rad"] = f"{where}; 95 % CI {ci_a[0]:.4f} to {ci_a[1]:.4f}"
    sources["aerodynamics.tables.alpha_deg"] = table_where
    sources["aerodynamics.tables.CL"] = (
        f"{table_where}; C_L,max {model.cl_max:.4f} at {math.degrees(model.alpha_cl_max_rad):.2f} "
        "deg" + ("" if model.stall_reached else " (the last point: stall not reached)")
    )
    changes: dict[str, Any] = {}
    transferred = ["CL0", "CL_alpha"]
    lines: list[str] = []
    polar = "drag polar C_D = C_D0 + k C_L^2, least squares in C_L^2 (COB-2021-1010 eq 17)"
    if model.cd0 is not None and model.oswald_efficiency is not None and model.drag is not None:
        cd0, e = model.cd0, model.oswald_efficiency
        k = model.induced_drag_factor
        assert k is not None
        changes |= {"cd0": cd0.value, "oswald_efficiency": e.value}
        transferred += ["CD0", "e"]
        sources["aerodynamics.tables.CD"] = table_where
        sources["aerodynamics.CD0"] = (
            f"{where}; {polar}, {model.linear_points} points; 95 % CI {cd0.low:.5f} to "
            f"{cd0.high:.5f}"
        )
        sources["aerodynamics.oswald_efficiency"] = (
            f"{where}; {polar}: k = {k.value:.5f} (95 % CI {k.low:.5f} to {k.high:.5f}), "
            f"e = 1 / (pi A k) with this aircraft's A = {aircraft.aspect_ratio:.4f} (the test "
            f"model's is {result.model.aspect_ratio:.4f}), so that it flies the tunnel's k; "
            f"{_interval(e.low, e.high, 4)}"
        )
        lines.append(
            f"CD0 = {cd0.value:.5f} (95 % CI {cd0.low:.5f} to {cd0.high:.5f}), k = "
            f"{k.value:.5f}, e = {e.value:.4f} ({_interval(e.low, e.high, 4)}; A = "
            f"{aircraft.aspect_ratio:.4f}): drag polar over the linear range"
        )
    else:
        lines.append(
            "Drag: the base aircraft's CD0 and e, no C_D table (the balance gives no drag)."
        )
    if model.cm0 is not None and model.cm_alpha_per_rad is not None:
        cm0, cm_a = model.cm0, model.cm_alpha_per_rad
        changes |= {"cm0": cm0.value, "cm_alpha_per_rad": cm_a.value}
        transferred += ["Cm0", "Cm_alpha"]
        moment = f"least squares of C_m on alpha, {model.linear_points} points; {cg}"
        sources["aerodynamics.tables.Cm"] = f"{table_where}; {cg}"
        sources["aerodynamics.Cm0"] = (
            f"{where}; {moment}; 95 % CI {cm0.low:+.5f} to {cm0.high:+.5f}"
        )
        sources["aerodynamics.Cm_alpha_per_rad"] = (
            f"{where}; {moment}; 95 % CI {cm_a.low:+.5f} to {cm_a.high:+.5f}"
        )
        lines.append(
            f"Cm0 = {cm0.value:+.5f} (95 % CI {cm0.low:+.5f} to {cm0.high:+.5f}), Cm_alpha = "
            f"{cm_a.value:+.5f} /rad (95 % CI {cm_a.low:+.5f} to {cm_a.high:+.5f}): straight "
            "line over the linear range"
        )
        lines.append(f"Pitching moment: {cg}.")
    else:
        lines.append(
            "Pitching moment: the base aircraft's Cm0 and Cm_alpha, no C_m table (the balance "
            "gives no pitching moment)."
        )
    tables = AeroTables(
        alpha_rad=tuple(float(v) for v in model.alpha_rad),
        lift=tuple(float(v) for v in model.lift),
        drag=None if model.drag is None else tuple(float(v) for v in model.drag),
        pitching_moment=(
            None
            if model.pitching_moment is None
            else tuple(float(v) for v in model.pitching_moment)
        ),
    )
    range_note = "the tables' alpha range, the range flown"
    sources["aerodynamics.alpha_min_deg"] = range_note
    sources["aerodynamics.alpha_max_deg"] = range_note
    given = {"C_L": model.lift, "C_D": model.drag, "C_m": model.pitching_moment}
    axes = ", ".join(n for n, v in given.items() if v is not None)
    updated = aircraft.replace(
        name=new_name,
        cl0=float(fit.intercept),
        cl_alpha_per_rad=float(fit.slope),
        alpha_min_rad=float(model.alpha_rad[0]),
        alpha_max_rad=float(model.alpha_rad[-1]),
        aero_tables=tables,
        description=f"{aircraft.description} ({axes} tables and "
        f"{', '.join(transferred)} from the wind tunnel)",
        sources=sources,
        **changes,
    )
    stall = (
        f"C_L,max {model.cl_max:.4f} at {math.degrees(model.alpha_cl_max_rad):.2f} deg"
        if model.stall_reached
        else f"no stall in the data: the largest C_L, {model.cl_max:.4f}, is at the last alpha"
    )
    header = "\n".join(
        [
            f"{new_name}: {aircraft.name} with {axes} tables and {', '.join(transferred)} "
            "from wind-tunnel data (gffsim tunnel reduce).",
            f"Base aircraft: {base_label}. Raw data: {data_label}.",
            f"Tunnel {result.tunnel.name}, model {result.model.name}; corrections off: "
            f"{', '.join(off) or 'none'}; wake model {result.reduced.corrections.wake_model}.",
            f"Tables ({axes}): the corrected points of runs {runs}, {model.alpha_rad.size} "
            f"alphas, {lo_deg:.3f} to {hi_deg:.3f} deg (the range flown; {aircraft.name} flew "
            f"{_degrees_text(math.degrees(aircraft.alpha_min_rad))} to "
            f"{_degrees_text(math.degrees(aircraft.alpha_max_rad))} deg), points within "
            f"{bin_deg:g} deg averaged; {stall}. Any tables of the base aircraft are replaced.",
            f"Fit: runs {runs}, alpha <= {linear_deg:.2f} deg, "
            f"{fit.count} points; offset runs left out: {offset}.",
            f"Repeatability: {result.repeatability_source}.",
            f"CL0 = {float(fit.intercept):+.5f} (95 % CI {ci_0[0]:+.5f} to {ci_0[1]:+.5f}; "
            f"{fit.interval_basis})",
            f"CL_alpha = {float(fit.slope):.5f} /rad (95 % CI {ci_a[0]:.5f} to {ci_a[1]:.5f})",
            *lines,
            f"Reynolds number on the mean chord: test {re_test:.3g} "
            f"({result.model.mean_chord_m:g} m), flight {re_flight:.3g} "
            f"({aircraft.mean_chord_m:g} m, {flight_airspeed_mps:g} m/s, ISA "
            f"{flight_altitude_m:g} m): flight/test = {re_flight / re_test:.2f}.",
        ]
    )
    origin = f"--to: the updated model '{shown(new_name)}' (from {base_label})"
    parse_aircraft(aircraft_to_data(updated), origin=origin)  # it must validate first
    return updated, header


def _rising_moment(alpha_rad: tuple[float, ...], moment: tuple[float, ...]) -> dict[str, Any]:
    """Where a C_m table rises with alpha (statically unstable), from the signs of its steps.

    PCHIP follows the sign of each step between knots (it is monotone where the data are), so
    the model flown has dC_m/dalpha > 0 exactly on the intervals whose step is positive.

    Returns
    -------
    dict
        ``sign_changes`` (how often the sign of the step changes, zero steps skipped) and
        ``rising_alpha_deg`` (the alpha intervals of positive step, neighbours merged, [deg]).
    """
    steps = np.diff(np.asarray(moment, dtype=float))
    signs = np.sign(steps[steps != 0.0])
    alpha_deg = np.degrees(np.asarray(alpha_rad, dtype=float))
    rising: list[list[float]] = []
    for k in np.flatnonzero(steps > 0.0):
        if rising and rising[-1][1] == alpha_deg[k]:
            rising[-1][1] = float(alpha_deg[k + 1])
        else:
            rising.append([float(alpha_deg[k]), float(alpha_deg[k + 1])])
    return {"sign_changes": int(np.sum(signs[1:] != signs[:-1])), "rising_alpha_deg": rising}


def _degrees_text(value_deg: float, digits: int = 3) -> str:
    """An angle to ``digits`` decimals without trailing zeros: ``-0.002``, ``16.243``, ``-5``."""
    text = f"{value_deg:.{digits}f}".rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def _moment_warning(target: str, summary: dict[str, Any]) -> str | None:
    """One line when the written C_m table's slope changes sign, naming where it rises."""
    moment = summary.get("pitching_moment_table")
    if moment is None or moment["sign_changes"] == 0:
        return None
    where = ", ".join(
        f"{_degrees_text(low, 2)} to {_degrees_text(high, 2)}"
        for low, high in moment["rising_alpha_deg"]
    )
    cm_alpha = summary["derivatives"]["Cm_alpha_per_rad"]
    return (
        f"--to {target}: the C_m table rises with alpha from {where} deg, so the model is "
        f"statically unstable there (the slope of C_m changes sign {moment['sign_changes']} "
        f"times between knots; over the linear range Cm_alpha is {cm_alpha:+.4f} /rad): the "
        "binned moment is noisier than its slope; a wider --alpha-bin averages neighbouring "
        "alphas"
    )


def _aircraft_summary(aircraft: Any, base: Any) -> dict[str, Any]:
    """What the --to model file holds from the tunnel, for the JSON and text summaries."""
    from gffsim.aero import max_lift

    t = aircraft.aero_tables
    names = (("CL", t.lift), ("CD", t.drag), ("Cm", t.pitching_moment))
    stall = max_lift(aircraft)
    d = aircraft.aero
    return {
        "name": aircraft.name,
        "tables": [n for n, v in names if v is not None],
        "table_points": len(t.alpha_rad),
        "alpha_range_deg": [math.degrees(t.alpha_rad[0]), math.degrees(t.alpha_rad[-1])],
        "base_name": base.name,
        "base_alpha_range_deg": [
            math.degrees(base.alpha_min_rad),
            math.degrees(base.alpha_max_rad),
        ],
        "pitching_moment_table": (
            None if t.pitching_moment is None else _rising_moment(t.alpha_rad, t.pitching_moment)
        ),
        "CL_max": None if stall is None else stall[0],
        "alpha_CL_max_deg": None if stall is None else math.degrees(stall[1]),
        "derivatives": {
            "CL0": d.cl0,
            "CL_alpha_per_rad": d.cl_alpha_per_rad,
            "CD0": d.cd0,
            "oswald_efficiency": d.oswald_efficiency,
            "Cm0": d.cm0,
            "Cm_alpha_per_rad": d.cm_alpha_per_rad,
        },
        "aspect_ratio": aircraft.aspect_ratio,
    }


_WHAT = {"buoyancy": "buoyancy corrections (the empty tunnel's gradient and the wake's)"}
_DISABLE = [
    click.option(
        f"--no-{name}",
        f"no_{name.replace('-', '_')}",
        is_flag=True,
        help=f"Do not apply the {_WHAT.get(name, name.replace('-', ' ') + ' correction')}.",
    )
    for name in CORRECTIONS
]


def _with_disable_flags(command: F) -> F:
    """Add one ``--no-NAME`` flag per correction of :data:`CORRECTIONS`."""
    for option in reversed(_DISABLE):
        command = option(command)
    return command


@tunnel.command("reduce")
@click.argument("raw", required=False, metavar="[RAW.csv]")
@_tunnel_and_model
@click.option(
    "--out",
    "out_csv",
    metavar="COEFFS.csv",
    help="Write corrected coefficients and every increment as CSV.",
)
@click.option(
    "--plot", "plot_png", metavar="FIG.png", help="Plot C_L against alpha with the fit (Fig 6)."
)
@click.option("--json", "as_json", is_flag=True, help="Print a JSON summary instead of text.")
@_with_disable_flags
@click.option(
    "--wake-model",
    type=click.Choice(["maskell", "attached"]),
    default="maskell",
    show_default=True,
    help="Wake-blockage form.",
)
@click.option(
    "--linear-false-alarm",
    type=FiniteFloat(0, 1, min_open=True, max_open=True),
    default=DEFAULT_LINEAR_FALSE_ALARM,
    show_default=True,
    metavar="P",
    help="Chance of cutting a straight, noisy lift curve short (linear-range detection), "
    "between 0 and 1.",
)
@click.option(
    "--linear-tolerance",
    type=FiniteFloat(0, 1, min_open=True),
    default=None,
    metavar="CL",
    help="Also end the linear range where a point is further than CL (above 0 up to 1) from "
    "the line (default: the noise alone decides).",
)
@click.option(
    "--run-to-run-std",
    "run_to_run_std",
    type=FiniteFloat(0, 0.1),
    default=None,
    metavar="CL",
    help="Run-to-run standard deviation of C_L (the facility's repeatability, 0 to 0.1) for "
    "the offset-run test and the pooled intervals. Default: the tunnel file's "
    "run_to_run_std_CL, or, when it gives none, estimated from the runs' scatter.",
)
@click.option(
    "--update-aircraft",
    "aircraft_name",
    metavar="NAME|PATH",
    help="Aircraft to give the tunnel's curves as tables, and its CL0, CL_alpha, CD0, e, Cm0 "
    "and Cm_alpha (where the balance gives them) (needs --to).",
)
@click.option(
    "--to",
    "aircraft_out",
    metavar="NEW.toml",
    help="New aircraft file to write; never an existing file.",
)
@click.option(
    "--name",
    "new_name",
    metavar="NAME",
    help="Name of the new aircraft (default: the --to file name without .toml).",
)
@click.option(
    "--flight-airspeed",
    "flight_airspeed_mps",
    default=40.0,
    show_default=True,
    type=FiniteFloat(0, 300, min_open=True),
    metavar="MPS",
    help="Flight airspeed for the flight Reynolds number [m/s] (above 0 up to 300).",
)
@click.option(
    "--flight-altitude",
    "flight_altitude_m",
    default=100.0,
    show_default=True,
    type=FiniteFloat(0, 20_000),
    metavar="M",
    help="Flight altitude (ISA) for the flight Reynolds number [m] (0 to 20,000).",
)
@click.option(
    "--alpha-bin",
    "alpha_bin_deg",
    default=math.degrees(DEFAULT_ALPHA_BIN_RAD),
    show_default=True,
    type=FiniteFloat(0, 5, min_open=True),
    metavar="DEG",
    help="Points of the runs whose corrected alphas lie within DEG of each other are averaged "
    "into one point of the --to tables [deg] (above 0 up to 5).",
)
def reduce_command(
    raw: str | None,
    tunnel_name: str,
    model_name: str,
    out_csv: str | None,
    plot_png: str | None,
    as_json: bool,
    wake_model: str,
    linear_false_alarm: float,
    linear_tolerance: float | None,
    run_to_run_std: float | None,
    aircraft_name: str | None,
    aircraft_out: str | None,
    new_name: str | None,
    flight_airspeed_mps: float,
    flight_altitude_m: float,
    alpha_bin_deg: float,
    **disabled: bool,
) -> None:
    """Reduce balance data RAW.csv to corrected coefficients and fit the lift curve.

    Without RAW.csv the shipped SYNTHETIC example (three runs, 0-16 deg) is used; it is
    reduced exactly as the same file given by name. Every output is checked before any work
    is done, and all of them are written, or none, when everything has passed.
    """
    if (aircraft_name is None) != (aircraft_out is None):
        raise InputError("--update-aircraft and --to go together")
    if new_name is not None and aircraft_out is None:
        raise InputError("--name names the new aircraft of --to; give --update-aircraft and --to")
    raw_path = Path(raw) if raw is not None else SAMPLE_DATA
    plan = OutputPlan(inputs=[raw_path, tunnel_name, model_name, aircraft_name])
    csv_out = plan.file("--out", out_csv)
    png_out = plan.figure("--plot", plot_png)
    toml_out = plan.file("--to", aircraft_out)
    if toml_out is not None and toml_out.exists():
        raise InputError(
            f"--to {shown(aircraft_out)}: exists already; gffsim never overwrites a model file"
        )
    aircraft = None
    if aircraft_name is not None and toml_out is not None:
        from gffsim.aircraft.files import load_aircraft

        aircraft = load_aircraft(aircraft_name)  # its own errors name its own file
        from gffsim.aircraft.files import aircraft_to_data, parse_aircraft

        option = "--name" if new_name is not None else "--to (its file name)"
        new_name = new_name if new_name is not None else toml_out.stem
        if new_name == aircraft.name:
            raise InputError(
                f"--name {shown(new_name)}: is the base aircraft's own name; give the "
                "tunnel-updated model a name of its own"
            )
        # a name the model file cannot hold is refused before the work, not after it
        renamed = aircraft_to_data(aircraft.replace(name=new_name))
        parse_aircraft(renamed, origin=f"{option} '{shown(new_name)}'")
    off = [n for n in CORRECTIONS if disabled[f"no_{n.replace('-', '_')}"]]
    corrections = Corrections(
        wake_model="attached" if wake_model == "attached" else "maskell",
        linear_false_alarm=linear_false_alarm,
        linear_tolerance=linear_tolerance,
    ).without(*off)
    result = reduce_file(
        raw_path,
        tunnel=tunnel_name,
        model=model_name,
        corrections=corrections,
        run_to_run_std=run_to_run_std,
    )
    # everything is computed and checked before the first file is written
    updated = None
    if aircraft is not None and aircraft_name is not None and new_name is not None:
        updated = _updated_aircraft(
            result,
            aircraft,
            _data_file_label(raw_path, raw is None),
            _aircraft_label(aircraft_name),
            new_name,
            flight_airspeed_mps,
            flight_altitude_m,
            math.radians(alpha_bin_deg),
        )
    roles = {csv_out: "coefficients", png_out: "plot", toml_out: "aircraft"}
    summary = reduction_summary(result.reduced, result.analysis) | {
        "repeatability_source": result.repeatability_source,
        "files": {roles[p]: str(p) for p in (csv_out, png_out, toml_out) if p is not None},
    }
    if updated is not None and aircraft is not None:
        summary["aircraft"] = _aircraft_summary(updated[0], aircraft)
        warning = _moment_warning(shown(aircraft_out), summary["aircraft"])
        if warning is not None:
            warnings.warn(warning, GffsimWarning, stacklevel=1)
    try:
        text = json.dumps(summary, indent=2, allow_nan=False)
    except ValueError:
        raise InputError(
            f"{shown(raw_path)}: the reduction gives a value that is not finite; nothing is written"
        ) from None
    figure = None
    if png_out is not None:
        from gffsim.windtunnel.plots import plot_lift_curve

        figure = plot_lift_curve(result.reduced, result.analysis)
    with plan.writing() as staged:
        if csv_out is not None:
            from gffsim.windtunnel.tables import write_coefficients_csv

            write_coefficients_csv(result.reduced, staged(csv_out))
        if figure is not None and png_out is not None:
            from gffsim.plotting import save_figure

            save_figure(figure, staged(png_out))
        if updated is not None and toml_out is not None:
            from gffsim.aircraft.files import write_aircraft

            write_aircraft(updated[0], staged(toml_out), header=updated[1], overwrite=True)
    for warning in result.analysis.warnings:
        click.echo(f"gffsim: warning: {warning}", err=True)
    if as_json:
        click.echo(text)
        return
    _echo_summary(summary)


def _echo_summary(s: dict[str, Any]) -> None:
    fit = s["fit"]
    click.echo(f"{s['source']}: {s['points']} points, runs {', '.join(s['runs'])}")
    click.echo(
        f"  boundary factor delta {s['boundary_factor']:.4f}, tau2(c/4) "
        f"{s['streamline_curvature_factor']:.4f}, S/C {s['area_ratio']:.4f}, "
        f"Re {s['reynolds_number']:.3g}"
    )
    click.echo(
        f"  fit (runs {', '.join(fit['runs'])}, alpha <= {s['alpha_linear_max_deg']:.1f} deg): "
        f"CL0 {fit['CL0']:+.4f} [{fit['CL0_ci95'][0]:+.4f}, {fit['CL0_ci95'][1]:+.4f}], "
        f"CL_alpha {fit['CL_alpha_per_rad']:.4f} /rad "
        f"[{fit['CL_alpha_ci95_per_rad'][0]:.4f}, {fit['CL_alpha_ci95_per_rad'][1]:.4f}] (95 %)"
    )
    for name, run in s["per_run"].items():
        flag = "  (peak is the last point: stall not reached)" if run["peak_is_last_point"] else ""
        click.echo(
            f"  run {name}: CL0 {run['CL0']:+.4f}, CL_alpha {run['CL_alpha_per_rad']:.4f} /rad, "
            f"CLmax {run['CLmax']:.4f} at {run['alpha_stall_deg']:.2f} deg{flag}"
        )
    click.echo(f"  repeatability used: {s['repeatability_source']}")
    click.echo(f"  intervals: {fit['interval_basis']}")
    rep = s["repeatability"]
    p_value = rep["runs_differ_p_value"]
    click.echo(
        f"  scatter: within-run {rep['within_run_std']:.4f}, between-run "
        f"{rep['between_run_std']:.4f}"
        + ("" if p_value is None else f" (runs differ: p = {p_value:.2g})")
        + f"; offset runs left out: {', '.join(rep['offset_runs']) or 'none'}"
    )
    if rep["offset_score"]:
        parts = []
        for k, v in rep["offset_score"].items():
            limit = rep["offset_limit_of_run"].get(k)
            if v is None or limit is None:
                parts.append(f"run {k} untested")
            else:
                flag = ", offset" if k in rep["offset_runs"] else ""
                parts.append(f"run {k} {v:.3g} (limit {limit:.3g}{flag})")
        click.echo(
            "  offset scores (|offset| / its standard error against the kept runs, each run "
            "left out of its own mean; 99 %): " + "; ".join(parts)
        )
    if rep["note"]:
        click.echo(f"  note: {rep['note']}")
    if "polar" in s:
        p = s["polar"]
        e = p["oswald_efficiency"]
        click.echo(
            f"  polar: CD0 {p['CD0']:.4f}, k {p['k']:.4f}, Oswald e "
            + ("n/a (k <= 0)" if e is None else f"{e:.3f}")
        )
    if "pitch" in s:
        p = s["pitch"]
        click.echo(
            f"  pitch: Cm0 {p['Cm0']:+.4f}, Cm_alpha {p['Cm_alpha_per_rad']:+.4f} /rad, "
            f"static margin {p['static_margin']:+.4f} c"
        )
    for name, size in s["correction_sizes"].items():
        click.echo(f"  {name}: " + ", ".join(f"{k} {v:.3g}" for k, v in size.items()))
    if "aircraft" in s:
        a = s["aircraft"]
        tables = a["tables"]
        stall = (
            f"C_L,max {a['CL_max']:.4f} at {a['alpha_CL_max_deg']:.2f} deg"
            if a["CL_max"] is not None
            else "no stall in the tables"
        )
        click.echo(
            f"  model file {a['name']}: {', '.join(tables)} tables at {a['table_points']} alphas "
            f"({a['alpha_range_deg'][0]:.3f} to {a['alpha_range_deg'][1]:.3f} deg), {stall}; "
            + ", ".join(f"{k} {v:.4g}" for k, v in a["derivatives"].items())
            + f" (e for the aircraft's aspect ratio {a['aspect_ratio']:.4g})"
        )
        flown = " to ".join(_degrees_text(v) for v in a["alpha_range_deg"])
        before = " to ".join(_degrees_text(v) for v in a["base_alpha_range_deg"])
        click.echo(
            f"  the model flies alpha {flown} deg (the tables' range; "
            + (
                f"{a['base_name']} flew {before} deg)"
                if flown != before
                else f"the same as {a['base_name']})"
            )
        )
    for role, path in s["files"].items():
        click.echo(f"wrote {path}  ({role})")
