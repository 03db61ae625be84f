"""``gffsim identify output-error``: fit the aircraft's coefficients to flight data.

Output-error maximum likelihood on gffsim's own equations of motion
(:mod:`gffsim.identification.aircraft_model`): the coefficients named by ``--estimate`` are
fitted, every other value stays at the model file's (for example the wind-tunnel lift curve).
``--update-aircraft NAME --to NEW.toml`` writes the identified model as a new model file
(:mod:`gffsim.identification.update`), ``--plot`` the measured and model outputs, residuals and
the parameter table. Importing this module loads neither scipy, numba nor matplotlib.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from gffsim.cli import _aircraft_option, _Deferred, load_aircraft
from gffsim.cli_common import COLUMN_MAP_OPTION, FiniteFloat, OutputPlan, json_text
from gffsim.errors import InputError, NoSolutionError, shown

if TYPE_CHECKING:
    from gffsim.identification.aircraft_model import AircraftIdentification

__all__ = ["output_error"]

_DEFAULT_OUTPUTS = "airspeed_mps,alpha_rad,theta_rad,pitch_rate_radps"
MAX_ITERATIONS = 500


def _names(text: str | None, option: str) -> list[str]:
    if text is None:
        return []
    names = [part.strip() for part in text.split(",")]
    if any(not name for name in names):
        raise InputError(f"{option} {shown(text)}: give names separated by commas, none empty")
    return names


def _split_to(values: tuple[str, ...]) -> tuple[float | None, str | None]:
    """``--to`` may be given twice: a number ends the time window, NAME.toml is the new file."""
    end_s: float | None = None
    model_file: str | None = None
    for value in values:
        number = _number(value)
        if number is None:
            if not value.lower().endswith(".toml"):
                raise InputError(
                    f"--to {shown(value)}: give the window's end [s] or the new model file "
                    "(NAME.toml, with --update-aircraft)"
                )
            if model_file is not None:
                raise InputError("--to names the new model file twice")
            model_file = value
            continue
        if not math.isfinite(number):
            raise InputError(f"--to {shown(value)}: the window's end must be a finite time [s]")
        if end_s is not None:
            raise InputError("--to gives the window's end twice")
        end_s = number
    return end_s, model_file


def _window(text: str) -> tuple[float, float]:
    """``--window START:END`` as two finite times, START before END [s]."""
    start, colon, end = text.partition(":")
    first, last = _number(start), _number(end)
    if not colon or first is None or last is None or not math.isfinite(first + last):
        raise InputError(f"--window {shown(text)}: give START:END in seconds, e.g. 12.5:30")
    if last <= first:
        raise InputError(f"--window {shown(text)}: ends before it starts")
    return first, last


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def _summary(fit: AircraftIdentification, files: dict[str, str]) -> dict[str, Any]:
    from gffsim.identification.aircraft_model import AERODYNAMIC
    from gffsim.parameters import acting

    result, model = fit.result, fit.model
    parameters = {}
    for name, e in result.parameters.items():
        parameters[name] = {
            "value": e.value,
            "std_error": e.std_error,
            "std_error_white": e.std_error_white,
            "prior": fit.prior[name],
        }
    first, last = model.data[0], model.data[-1]
    return {
        "parameters": parameters,
        "converged": bool(result.converged),
        "reason": result.reason,
        "iterations": int(result.iterations),
        "method": "output-error maximum likelihood (Gauss-Newton, R by relaxation)",
        "aircraft": model.aircraft.name,
        "held_fixed": [n for n in acting(AERODYNAMIC, model.aircraft) if n not in result.names],
        "tables_held": list(
            () if model.aircraft.aero_tables is None else model.aircraft.aero_tables.axes
        ),
        "outputs": list(model.output_names),
        "fit_error": result.fit_error,
        "correlation": {
            "names": list(result.names),
            "matrix": [[float(x) for x in row] for row in result.correlation],
        },
        "warnings": list(result.warnings),
        "data": {
            "source": first.source,
            "start_s": float(first.time_s[0]),
            "end_s": float(last.time_s[-1]),
            "samples": int(model.measured.shape[0]),
            "windows_s": [[float(d.time_s[0]), float(d.time_s[-1])] for d in model.data],
            "rate_hz": 1.0 / model.dt_s,
        },
        "files": files,
    }


def _echo(summary: dict[str, Any]) -> None:
    data = summary["data"]
    click.echo(
        f"{data['source']}: {data['samples']} samples at {data['rate_hz']:.4g} Hz, "
        f"{data['start_s']:.3f} to {data['end_s']:.3f} s; aircraft {summary['aircraft']}"
    )
    state = "converged" if summary["converged"] else "NOT converged"
    why = "" if summary["reason"] == "converged" else f" ({summary['reason']})"
    click.echo(f"  {state} after {summary['iterations']} iterations{why}")
    width = max(len(n) for n in summary["parameters"])
    click.echo(
        f"  {'parameter':<{width}}  {'estimate':>12}  {'std error':>10}  {'Cramer-Rao':>10}  "
        f"{'prior':>12}"
    )
    for name, p in summary["parameters"].items():
        click.echo(
            f"  {name:<{width}}  {p['value']:>12.6g}  {p['std_error']:>10.3g}  "
            f"{p['std_error_white']:>10.3g}  {p['prior']:>12.6g}"
        )
    click.echo("  (std error corrected for colored residuals; Cramer-Rao for white residuals)")
    click.echo(f"  held fixed: {', '.join(summary['held_fixed']) or 'none'}")
    if summary["tables_held"]:
        click.echo(f"  tables held (flown as given): {', '.join(summary['tables_held'])}")
    click.echo(
        "  fit error (rms residual): "
        + ", ".join(f"{k} {v:.3g}" for k, v in summary["fit_error"].items())
    )
    for role, path in summary["files"].items():
        click.echo(f"wrote {path}  ({role})")


@click.command("output-error")
@click.argument("data", metavar="DATA")
@click.option(
    "--aircraft", cls=_Deferred, resolve=_aircraft_option, show_default=True, metavar="NAME|PATH"
)
@click.option(
    "--estimate",
    "estimate",
    required=True,
    metavar="NAMES",
    help="Coefficients to estimate, separated by commas: CD0, oswald_efficiency, CL0, "
    "CL_alpha_per_rad, Cm0, Cm_alpha_per_rad, Cm_q_per_rad, Cm_delta_e_per_rad, and thrust_N "
    "(a constant thrust, for a log without one). The others stay at the model file's values.",
)
@click.option(
    "--outputs",
    "outputs",
    default=_DEFAULT_OUTPUTS,
    show_default=True,
    metavar="NAMES",
    help="Channels to fit, separated by commas: airspeed_mps, alpha_rad, theta_rad, "
    "pitch_rate_radps, altitude_m, nz_g, a_x_mps2, a_z_mps2.",
)
@click.option(
    "--inputs",
    "inputs",
    type=click.Choice(["elevator_rad,thrust_N", "elevator_rad,throttle"]),
    default="elevator_rad,thrust_N",
    show_default=True,
    help="Measured inputs: the elevator with the thrust, or with the throttle through the "
    "aircraft's engine model.",
)
@click.option(
    "--from",
    "start_s",
    type=FiniteFloat(),
    metavar="S",
    help="Start of the time window [s, on the data's clock].",
)
@click.option(
    "--window",
    "windows",
    multiple=True,
    metavar="START:END",
    help="A manoeuvre's time window [s, on the data's clock]; repeat to fit several "
    "manoeuvres together, each from its own start (not with --from/--to S).",
)
@click.option(
    "--to",
    "to_values",
    multiple=True,
    metavar="S|NEW.toml",
    help="End of the time window [s], and/or, with --update-aircraft, the new model file "
    "(NEW.toml; never an existing file). Give it twice for both.",
)
@click.option(
    "--thrust-N",
    "thrust_N",
    type=FiniteFloat(0, 100_000),
    metavar="N",
    help="Hold the thrust at this value [N, 0 to 100,000] when the data has no thrust.",
)
@click.option(
    "--estimate-initial-state",
    is_flag=True,
    help="Also estimate the initial airspeed, alpha, theta and pitch rate (otherwise a straight "
    "line through the first 0.2 s of each).",
)
@click.option(
    "--bias",
    "biases",
    metavar="OUTPUTS",
    help="Outputs with a constant bias to estimate, separated by commas.",
)
@COLUMN_MAP_OPTION
@click.option(
    "--rate",
    "rate_hz",
    type=FiniteFloat(1, 1000),
    metavar="HZ",
    help="Resample a log to this rate [Hz, 1 to 1000]; default its fastest message's.",
)
@click.option(
    "--max-iterations",
    type=click.IntRange(1, MAX_ITERATIONS),
    default=50,
    show_default=True,
    help=f"Most Gauss-Newton iterations (1 to {MAX_ITERATIONS}).",
)
@click.option(
    "--update-aircraft",
    "update_name",
    metavar="NAME|PATH",
    help="Write this aircraft with the identified coefficients as a new model file (--to).",
)
@click.option(
    "--name",
    "new_name",
    metavar="NAME",
    help="Name of the new aircraft (default: the --to file name without .toml).",
)
@click.option(
    "--plot",
    "plot_path",
    metavar="FIT.png",
    help="Measured and model outputs, residuals and the parameter table.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def output_error(
    data: str,
    aircraft: str,
    estimate: str,
    outputs: str,
    inputs: str,
    start_s: float | None,
    windows: tuple[str, ...],
    to_values: tuple[str, ...],
    thrust_N: float | None,
    estimate_initial_state: bool,
    biases: str | None,
    column_map: dict[str, tuple[str, str | None]] | None,
    rate_hz: float | None,
    max_iterations: int,
    update_name: str | None,
    new_name: str | None,
    plot_path: str | None,
    as_json: bool,
) -> None:
    """Output-error maximum likelihood on the equations of motion; --update-aircraft.

    Estimates the aircraft's coefficients from the flight data DATA: a simulate CSV (its
    *_meas_* sensor columns used where present), a CSV with --map, Parquet, an ArduPilot .bin
    or a PX4 .ulg. The model is gffsim's own nonlinear equations of motion driven by the
    measured elevator and thrust (or throttle); the coefficients not named by --estimate are
    held at the model file's values. Standard errors are corrected for colored residuals
    (SIDPAC m_colores) and also given for white ones (Cramer-Rao). A fit that does not
    converge exits 1 with the reason and writes no file.
    """
    end_s, model_file = _split_to(to_values)
    spans = [_window(text) for text in windows]
    ordered = sorted(spans)
    for (a0, a1), (b0, b1) in itertools.pairwise(ordered):
        if b0 < a1:  # the same samples would count twice, and the errors come out too small
            raise InputError(
                f"--window {a0:g}:{a1:g} and --window {b0:g}:{b1:g} overlap; give manoeuvres "
                "that do not share samples"
            )
    if spans and (start_s is not None or end_s is not None):
        raise InputError("--window and --from/--to S both cut the data: give one of them")
    if (update_name is None) != (model_file is None):
        raise InputError("--update-aircraft and --to NEW.toml go together")
    if new_name is not None and model_file is None:
        raise InputError("--name names the new aircraft of --to NEW.toml; give --update-aircraft")
    if update_name is not None and update_name != aircraft:
        given = click.get_current_context().get_parameter_source("aircraft")
        if given is not click.core.ParameterSource.DEFAULT:
            raise InputError(
                f"--update-aircraft {shown(update_name)}: the fit is of --aircraft "
                f"{shown(aircraft)}; update the aircraft that was fitted"
            )
        aircraft = update_name  # the aircraft to update is the one fitted
    names = _names(estimate, "--estimate")
    output_names = _names(outputs, "--outputs")
    bias_names = _names(biases, "--bias")
    plan = OutputPlan(inputs=[data, aircraft])
    png_out = plan.figure("--plot", plot_path)
    toml_out = plan.file("--to", model_file)
    if toml_out is not None and toml_out.exists():
        raise InputError(
            f"--to {shown(model_file)}: exists already; gffsim never overwrites a model file"
        )
    base = load_aircraft(aircraft)
    if toml_out is not None:
        from gffsim.aircraft.files import aircraft_to_data, parse_aircraft

        chosen = new_name if new_name is not None else toml_out.stem
        if chosen == base.name:
            raise InputError(
                f"--name {shown(chosen)}: is the base aircraft's own name; give the identified "
                "model a name of its own"
            )
        option = "--name" if new_name is not None else "--to (its file name)"
        parse_aircraft(aircraft_to_data(base.replace(name=chosen)), origin=f"{option} '{chosen}'")
        new_name = chosen
    from gffsim.flightdata.read import read_flight_data
    from gffsim.identification.aircraft_model import check_estimate_names

    check_estimate_names(names)  # before the file is read

    flight = read_flight_data(
        data,
        column_map=column_map,
        aircraft=base,
        rate_hz=rate_hz,
        start_s=start_s,
        end_s=end_s,
        thrust_N=thrust_N,
    )
    from gffsim.identification.aircraft_model import identify_aircraft
    from gffsim.identification.output_error import ModelDivergedError

    pieces = [flight.window(a, b) for a, b in spans] if spans else [flight]
    try:
        fit = identify_aircraft(
            base,
            pieces,
            names,
            outputs=output_names,
            inputs=tuple(inputs.split(",")),
            estimate_initial_state=estimate_initial_state,
            output_biases=bias_names,
            thrust_N=thrust_N,
            max_iterations=max_iterations,
        )
    except ModelDivergedError as error:
        raise NoSolutionError(f"{shown(data)}: the model cannot fly the data: {error}") from None
    files = {role: str(path) for role, path in (("plot", png_out), ("aircraft", toml_out)) if path}
    summary = _summary(fit, files if fit.result.converged else {})
    text = json_text(summary, what="identify output-error --json")
    if not fit.result.converged:
        if as_json:
            click.echo(text)
        else:
            _echo(summary)
        raise NoSolutionError(
            f"{shown(data)}: the fit did not converge ({fit.result.reason}); no file written"
        )
    updated = None
    if toml_out is not None and new_name is not None:
        from gffsim.identification.update import data_file_label, updated_aircraft

        label = "built-in aircraft" if not Path(aircraft).is_file() else "model file"
        updated = updated_aircraft(
            fit,
            name=new_name,
            data_labels=[data_file_label(data)],
            base_label=f"{label} {shown(Path(aircraft).name)}",
        )
    figure = None
    if png_out is not None:
        from gffsim.plotting_identification import plot_output_error_fit

        figure = plot_output_error_fit(fit)
    with plan.writing() as staged:
        if figure is not None and png_out is not None:
            from gffsim.plotting import save_figure

            save_figure(figure, staged(png_out))
        if updated is not None and toml_out is not None:
            from gffsim.aircraft.files import write_aircraft

            write_aircraft(updated[0], staged(toml_out), header=updated[1], overwrite=True)
    for warning in fit.result.warnings:
        click.echo(f"gffsim: warning: {warning}", err=True)
    if as_json:
        click.echo(text)
        return
    _echo(summary)
