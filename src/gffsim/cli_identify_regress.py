"""``gffsim identify regress``: equation-error regression of a coefficient on flight data.

Reads DATA with :func:`gffsim.flightdata.read.read_flight_data`, derives the coefficients and
q̂ it needs with :func:`gffsim.flightdata.derived.with_derived` (mass, S, c̄ and I_yy from
``--aircraft``), builds the regressors (channels, products ``alpha_rad*elevator_rad``, powers
``alpha_rad^2``) and fits them by least squares with colored-residual standard errors
(:mod:`gffsim.identification.regression`), or chooses them by stepwise regression
(:mod:`gffsim.identification.stepwise`). Importing this module loads neither scipy, numba nor
matplotlib.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import click

from gffsim.cli import _aircraft_option, _Deferred
from gffsim.cli_common import COLUMN_MAP_OPTION, FiniteFloat, json_text
from gffsim.errors import InputError, shown

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

    from gffsim.aircraft import Aircraft
    from gffsim.flightdata.data import FlightData

__all__ = ["regress"]

MAX_POWER = 5
"""Highest power a regressor term may raise a channel to (``alpha_rad^3``)."""

REFERENCE_CUTOFF_HZ = 1.0
"""Cut-off of the endpoint smoothing of ``--first-sample-reference`` [Hz] (SIDPAC's demo)."""

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


@dataclass(frozen=True)
class Term:
    """A regressor: a product of channels, each to a power (``alpha_rad*elevator_rad``)."""

    text: str
    factors: tuple[tuple[str, int], ...]

    @property
    def channels(self) -> tuple[str, ...]:
        """The channels it reads."""
        return tuple(name for name, _ in self.factors)


def parse_terms(text: str, option: str) -> list[Term]:
    """Regressor terms from ``a,b*c,d^2`` (channel names, ``*`` products, ``^`` integer powers).

    Parameters
    ----------
    text
        The option's value.
    option
        The option's name, for errors (``"--regressors"``).

    Returns
    -------
    list of Term
        In the order given; each term's text is as written, without spaces.
    """
    terms: list[Term] = []
    for raw in text.split(","):
        term_text = raw.replace(" ", "")
        if not term_text:
            raise InputError(f"{option} {shown(text)}: give terms separated by commas, none empty")
        factors: list[tuple[str, int]] = []
        for factor in term_text.split("*"):
            name, _, power_text = factor.partition("^")
            if not _NAME.match(name):
                raise InputError(
                    f"{option}: '{shown(term_text)}' is not a channel, product (a*b) or power "
                    "(a^2) of channels"
                )
            power = 1
            if power_text:
                if not power_text.isdigit() or not 1 <= int(power_text) <= MAX_POWER:
                    raise InputError(
                        f"{option}: '{shown(term_text)}': a power is a whole number from 1 to "
                        f"{MAX_POWER}"
                    )
                power = int(power_text)
            factors.append((name, power))
        if any(t.text == term_text for t in terms):
            raise InputError(f"{option}: '{shown(term_text)}' is given twice")
        terms.append(Term(term_text, tuple(factors)))
    return terms


def _prepared(
    path: str,
    *,
    needed: Sequence[str],
    column_map: Any,
    aircraft_name: str,
    thrust_N: float | None,
    start_s: float | None,
    end_s: float | None,
) -> tuple[FlightData, Aircraft | None]:
    """The data read, with the derived channels it needs, in the window."""
    from gffsim.flightdata.read import read_flight_data

    flight = read_flight_data(path, column_map=column_map, thrust_N=thrust_N)
    derived = [name for name in dict.fromkeys(needed) if name not in flight]
    aircraft = None
    if derived:
        from gffsim.flightdata.derived import DERIVED_CHANNELS, with_derived

        unknown = [name for name in derived if name not in DERIVED_CHANNELS]
        if unknown:
            flight.channel(unknown[0])  # the one-line error that lists what the data has
        from gffsim.cli import load_aircraft

        aircraft = load_aircraft(aircraft_name)
        flight = with_derived(flight, aircraft, require=derived)
    if start_s is not None or end_s is not None:
        flight = flight.window(start_s, end_s)
    return flight, aircraft


def _columns(
    flight: FlightData, terms: Sequence[Term], response: str, reference: bool
) -> tuple[NDArray[np.float64], NDArray[np.float64], dict[str, float], int]:
    """Regressor matrix (N, k) and response (N,) on the complete samples; the reference values
    removed from each channel (with ``reference``) and how many samples lay in gaps."""
    import numpy as np

    from gffsim.identification.regression import smoothed_first_sample

    channels = list(dict.fromkeys(c for term in terms for c in term.channels))
    values = {name: np.asarray(flight.channel(name)) for name in [*channels, response]}
    good = flight.complete([*channels, response])
    left_out = int(np.count_nonzero(~good))
    if np.count_nonzero(good) < len(terms) + 3:
        raise InputError(
            f"{flight.source}: {int(np.count_nonzero(good))} complete samples are too few for "
            f"{len(terms)} regressors and a bias; choose a longer window (--from/--to)"
        )
    references: dict[str, float] = {}
    if reference and np.count_nonzero(good) < 10:
        raise InputError(
            f"{flight.source}: --first-sample-reference needs at least 10 samples in the "
            "window (it smooths the first value from the next ones)"
        )
    if reference:
        for name in channels:
            references[name] = float(
                smoothed_first_sample(
                    values[name][good], flight.dt_s, cutoff_hz=REFERENCE_CUTOFF_HZ
                )
            )
    columns = []
    for term in terms:
        column = np.ones(int(np.count_nonzero(good)))
        for name, power in term.factors:
            column = column * (values[name][good] - references.get(name, 0.0)) ** power
        columns.append(column)
    matrix = np.column_stack(columns) if columns else np.zeros((int(good.sum()), 0))
    return matrix, values[response][good], references, left_out


def _estimates(parameters: Any) -> dict[str, dict[str, float]]:
    return {
        name: {
            "value": e.value,
            "std_error": e.std_error,
            "std_error_white": e.std_error_white,
        }
        for name, e in parameters.items()
    }


@click.command("regress")
@click.argument("data", metavar="DATA")
@click.option(
    "--response",
    required=True,
    metavar="CHANNEL",
    help="The coefficient to model: CZ, Cm, CX, CL, CD (derived from the data and --aircraft "
    "when the data has none) or any channel of the data.",
)
@click.option(
    "--regressors",
    metavar="TERMS",
    help="Regressors separated by commas: channels (alpha_rad, qhat, elevator_rad), products "
    "(alpha_rad*elevator_rad) and powers (alpha_rad^2). A bias term is always added.",
)
@click.option(
    "--stepwise",
    "candidates",
    metavar="TERMS",
    help="Candidate regressors (as --regressors) for stepwise regression, which chooses among "
    "them (partial F cut-off --f-cutoff, least predicted squared error).",
)
@click.option(
    "--f-cutoff",
    type=FiniteFloat(1.0, 1000.0),
    default=20.0,
    show_default=True,
    metavar="F",
    help="With --stepwise: the partial F a regressor needs to enter and to stay (1 to 1000; "
    "SIDPAC's 20 is a 95 % F value times a safety factor of 5).",
)
@click.option(
    "--aircraft", cls=_Deferred, resolve=_aircraft_option, show_default=True, metavar="NAME|PATH"
)
@click.option(
    "--from",
    "start_s",
    type=FiniteFloat(),
    metavar="S",
    help="Start of the time window [s, on the data's clock].",
)
@click.option("--to", "end_s", type=FiniteFloat(), metavar="S", help="End of the time window [s].")
@COLUMN_MAP_OPTION
@click.option(
    "--thrust-N",
    "thrust_N",
    type=FiniteFloat(0, 100_000),
    metavar="N",
    help="Hold the thrust at this value [N, 0 to 100,000] when the data has none (for CX).",
)
@click.option(
    "--first-sample-reference",
    is_flag=True,
    help="Remove from each channel its first value (smoothed from the next samples, 1 Hz, "
    "SIDPAC xsmep) before the terms are formed: the bias is then the response at the start.",
)
@click.option(
    "--predict",
    "predict_path",
    metavar="DATA2",
    help="Check the model on a second manoeuvre (its whole record): the slopes fitted here, "
    "the bias re-estimated on DATA2, as SIDPAC's demo does.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def regress(
    data: str,
    response: str,
    regressors: str | None,
    candidates: str | None,
    f_cutoff: float,
    aircraft: str,
    start_s: float | None,
    end_s: float | None,
    column_map: dict[str, tuple[str, str | None]] | None,
    thrust_N: float | None,
    first_sample_reference: bool,
    predict_path: str | None,
    as_json: bool,
) -> None:
    """Equation-error regression of a coefficient on flight data DATA.

    DATA is a simulate CSV (its *_meas_* sensor columns used where present), a CSV with
    --map, Parquet, an ArduPilot .bin or a PX4 .ulg. Least squares with a bias (SIDPAC lesq);
    std_error is corrected for colored residuals (SIDPAC r_colores), std_error_white assumes
    white ones. For example: gffsim identify regress flight.csv --response Cm
    --regressors alpha_rad,qhat,elevator_rad --first-sample-reference.
    """
    if (regressors is None) == (candidates is None):
        raise InputError("give --regressors (a fixed model) or --stepwise (candidates), one")
    if not _NAME.match(response):
        raise InputError(f"--response {shown(response)}: give one channel name, such as CZ")
    option = "--regressors" if regressors is not None else "--stepwise"
    terms = parse_terms(regressors if regressors is not None else str(candidates), option)
    if start_s is not None and end_s is not None and end_s <= start_s:
        raise InputError(f"--to {end_s:g} s must be after --from {start_s:g} s")
    if any(response in t.channels for t in terms):
        raise InputError(
            f"--response {shown(response)} is also among the regressors: a model of a "
            "coefficient by itself explains nothing"
        )
    needed = [response, *(c for t in terms for c in t.channels)]

    def load(path: str, start: float | None, end: float | None) -> tuple[FlightData, Any]:
        return _prepared(
            path,
            needed=needed,
            column_map=column_map,
            aircraft_name=aircraft,
            thrust_N=thrust_N,
            start_s=start,
            end_s=end,
        )

    flight, used_aircraft = load(data, start_s, end_s)
    matrix, z, references, left_out = _columns(flight, terms, response, first_sample_reference)
    names = [t.text for t in terms]

    from gffsim.identification.regression import least_squares, prediction_check
    from gffsim.identification.stepwise import stepwise_regression

    summary: dict[str, Any] = {}
    if candidates is not None:
        chosen = stepwise_regression(
            {name: matrix[:, j] for j, name in enumerate(names)}, z, f_in=f_cutoff, f_out=f_cutoff
        )
        fit = chosen.fit
        kept = [names.index(n) for n in chosen.selected]
        summary["stepwise"] = {
            "candidates": names,
            "selected": list(chosen.selected),
            "f_cutoff": f_cutoff,
            "steps": [
                {
                    "action": step.action,
                    "regressor": step.name,
                    "model": list(step.selected),
                    # an exact fit has an infinite partial F: null in JSON
                    "partial_f": {
                        k: (v if math.isfinite(v) else None) for k, v in step.partial_f.items()
                    },
                    "partial_correlation_squared": dict(step.partial_correlation_squared),
                    "pse": step.pse,
                    "press": step.press,
                    "r_squared": step.r_squared,
                }
                for step in chosen.steps
            ],
            "chosen_step": chosen.chosen_step,
        }
    else:
        fit = least_squares(matrix, z, names=names)
        kept = list(range(len(names)))
    summary = {
        "parameters": _estimates(fit.parameters),
        "r_squared": fit.r_squared,
        "fit_error": fit.fit_error,
        "response": response,
        "regressors": list(fit.names[:-1]),
        "method": "equation-error least squares with a bias (SIDPAC lesq), std_error corrected "
        "for colored residuals (r_colores), std_error_white for white residuals",
        "correlation": {
            "names": list(fit.names),
            "matrix": [[float(x) for x in row] for row in fit.correlation],
        },
        "data": {
            "source": flight.source,
            "start_s": float(flight.time_s[0]),
            "end_s": float(flight.time_s[-1]),
            "samples": fit.n_samples,
            "samples_in_gaps_left_out": left_out,
            "rate_hz": 1.0 / flight.dt_s,
            "aircraft": used_aircraft.name if used_aircraft is not None else None,
        },
        "first_sample_reference": references if first_sample_reference else None,
        "warnings": list(fit.warnings),
        **summary,
    }
    if predict_path is not None:
        second, _ = load(predict_path, None, None)
        matrix2, z2, references2, _ = _columns(second, terms, response, first_sample_reference)
        check = prediction_check(fit, matrix2[:, kept], z2, reestimate_bias=True)
        summary["prediction"] = {
            "source": second.source,
            "samples": check.n_samples,
            "fit_error": check.fit_error,
            "r_squared": check.r_squared,
            "bias": check.bias,
            "bias_reestimated": check.bias_reestimated,
            "first_sample_reference": references2 if first_sample_reference else None,
        }
    if left_out:
        click.echo(
            f"warning: {left_out} samples inside gaps of the data were left out; the "
            "colored-residual errors treat the rest as consecutive",
            err=True,
        )
    from gffsim.flightdata.csvfile import HELD_ELEVATOR_NOTE

    if HELD_ELEVATOR_NOTE in flight.notes:
        summary["warnings"] = [HELD_ELEVATOR_NOTE, *summary["warnings"]]
        click.echo(f"warning: {HELD_ELEVATOR_NOTE}", err=True)
    for text in fit.warnings:
        click.echo(f"warning: {text}", err=True)
    if as_json:
        click.echo(json_text(summary, what="identify regress --json"))
        return
    _echo(summary)


def _echo(summary: dict[str, Any]) -> None:
    data = summary["data"]
    click.echo(
        f"{data['source']}: {data['samples']} samples at {data['rate_hz']:.4g} Hz, "
        f"{data['start_s']:.3f} to {data['end_s']:.3f} s"
        + (f"; aircraft {data['aircraft']}" if data["aircraft"] else "")
    )
    if "stepwise" in summary:
        step = summary["stepwise"]
        click.echo(
            f"  stepwise regression (F cut-off {step['f_cutoff']:g}): "
            + "; ".join(
                f"{s['action']} {s['regressor']} (PSE {s['pse']:.4g})" for s in step["steps"][1:]
            )
        )
        click.echo(f"  chosen (least PSE): {', '.join(step['selected']) or 'the bias alone'}")
    click.echo(f"  {summary['response']} = sum of the terms below (least squares)")
    width = max(9, *(len(n) for n in summary["parameters"]))
    click.echo(f"  {'term':<{width}}  {'estimate':>12}  {'std error':>10}  {'white':>10}")
    for name, p in summary["parameters"].items():
        click.echo(
            f"  {name:<{width}}  {p['value']:>12.6g}  {p['std_error']:>10.3g}  "
            f"{p['std_error_white']:>10.3g}"
        )
    click.echo("  (std error corrected for colored residuals; white: for white residuals)")
    click.echo(f"  R^2 {summary['r_squared']:.5f}, fit error {summary['fit_error']:.4g}")
    if summary["first_sample_reference"]:
        click.echo(
            "  reference (first sample, smoothed): "
            + ", ".join(f"{k} {v:.6g}" for k, v in summary["first_sample_reference"].items())
        )
    if "prediction" in summary:
        p = summary["prediction"]
        click.echo(
            f"  prediction on {p['source']} ({p['samples']} samples, bias re-estimated "
            f"{p['bias']:.6g}): fit error {p['fit_error']:.4g}, R^2 {p['r_squared']:.5f}"
        )
