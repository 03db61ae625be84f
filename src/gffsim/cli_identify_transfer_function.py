"""``gffsim identify transfer-function``: a transfer function fitted in the frequency domain.

Reads DATA with :func:`gffsim.flightdata.read.read_flight_data` and fits the output/input
transfer function over a band (:func:`gffsim.identification.transfer_function.
fit_transfer_function`, SIDPAC tfest). Importing this module loads neither scipy, numba nor
matplotlib.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import click

from gffsim.cli_common import COLUMN_MAP_OPTION, FiniteFloat, OutputPlan, json_text
from gffsim.errors import InputError, shown

if TYPE_CHECKING:
    from pathlib import Path

    from gffsim.identification.transfer_function import TransferFunctionFit

__all__ = ["parse_band", "transfer_function"]

BAND_RANGE_HZ = (0.001, 1000.0)


def parse_band(text: str, option: str = "--band") -> tuple[float, float]:
    """A frequency band from ``LOW:HIGH`` [Hz].

    Parameters
    ----------
    text
        The option's value, e.g. ``"0.3:1.3"``.
    option
        The option's name, for errors.

    Returns
    -------
    tuple of float
        (low, high) [Hz], 0.001 <= low < high <= 1000.

    Raises
    ------
    InputError
        For text that is not two finite numbers in that range, low below high.
    """
    low_text, colon, high_text = text.partition(":")
    try:
        low, high = float(low_text), float(high_text)
    except ValueError:
        low = high = math.nan
    lowest, highest = BAND_RANGE_HZ
    if not colon or not (
        math.isfinite(low) and math.isfinite(high) and lowest <= low < high <= highest
    ):
        raise InputError(
            f"{option} {shown(text)}: give LOW:HIGH in Hz, {lowest:g} <= LOW < HIGH <= "
            f"{highest:g}, e.g. 0.3:1.3"
        )
    return low, high


def _bode(fit: TransferFunctionFit, path: Path, title: str) -> None:
    import numpy as np
    from matplotlib.figure import Figure

    from gffsim.plotting import save_figure

    figure = Figure(figsize=(7.0, 6.0), layout="constrained")
    magnitude, phase = figure.subplots(2, 1, sharex=True)
    f = fit.frequencies_hz
    dense = np.linspace(f[0], f[-1], 400)
    model = fit.response(dense)
    magnitude.semilogx(f, 20 * np.log10(np.abs(fit.measured)), ".", ms=3, label="data")
    magnitude.semilogx(dense, 20 * np.log10(np.abs(model)), "-", label="fit")
    phase.semilogx(f, np.degrees(np.unwrap(np.angle(fit.measured))), ".", ms=3, label="data")
    phase.semilogx(dense, np.degrees(np.unwrap(np.angle(model))), "-", label="fit")
    magnitude.set_ylabel(f"|{fit.output_name} / {fit.input_name}| [dB]")
    phase.set_ylabel("phase [deg]")
    phase.set_xlabel("frequency [Hz]")
    magnitude.legend()
    magnitude.grid(True, which="both", alpha=0.3)
    phase.grid(True, which="both", alpha=0.3)
    magnitude.set_title(title, fontsize=9)
    save_figure(figure, path)


def _polynomial(coefficients: Any) -> str:
    order = len(coefficients) - 1
    parts = []
    for i, c in enumerate(coefficients):
        power = order - i
        s = "" if power == 0 else ("s" if power == 1 else f"s^{power}")
        parts.append(f"{c:+.5g}{(' ' + s) if s else ''}")
    return " ".join(parts)


@click.command("transfer-function")
@click.argument("data", metavar="DATA")
@click.option(
    "--input",
    "input_name",
    default="elevator_rad",
    show_default=True,
    metavar="CHANNEL",
    help="The input channel u.",
)
@click.option(
    "--output",
    "output_name",
    default="pitch_rate_radps",
    show_default=True,
    metavar="CHANNEL",
    help="The output channel z.",
)
@click.option(
    "--band",
    default="0.3:1.3",
    show_default=True,
    metavar="LOW:HIGH",
    help="The band of the fit [Hz, 0.001 to 1000], below the data's Nyquist frequency; it "
    "should hold the mode of interest and the input's power.",
)
@click.option(
    "--numerator-order",
    type=click.IntRange(0, 6),
    default=1,
    show_default=True,
    help="Order of the numerator (0 to 6, at most the denominator's).",
)
@click.option(
    "--denominator-order",
    type=click.IntRange(1, 6),
    default=2,
    show_default=True,
    help="Order of the denominator (1 to 6); 2 gives wn and zeta.",
)
@click.option(
    "--frequency-step",
    "frequency_step_hz",
    type=FiniteFloat(1e-4, 1.0),
    default=0.01,
    show_default=True,
    metavar="HZ",
    help="Spacing of the frequency grid [Hz, 0.0001 to 1].",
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
    "--plot",
    "plot_path",
    metavar="FILE.png",
    help="Write a Bode plot of the data's frequency response against the fit.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def transfer_function(
    data: str,
    input_name: str,
    output_name: str,
    band: str,
    numerator_order: int,
    denominator_order: int,
    frequency_step_hz: float,
    start_s: float | None,
    end_s: float | None,
    column_map: dict[str, tuple[str, str | None]] | None,
    plot_path: str | None,
    as_json: bool,
) -> None:
    """Transfer-function fit in the frequency domain (wn, zeta of the short period).

    Fits the transfer function output/input of flight data DATA over a band.

    DATA is a simulate CSV (its *_meas_* sensor columns used where present), a CSV with --map,
    Parquet, an ArduPilot .bin or a PX4 .ulg. Both channels lose the line through their end
    samples, are Fourier transformed on the band (chirp-z) and fitted by equation error in the
    frequency domain (SIDPAC tfest). The coefficients are highest power first, the denominator
    monic, in output unit per input unit (rad/s per rad). For example: gffsim identify
    transfer-function flight.csv --band 0.3:1.3 --json.
    """
    low, high = parse_band(band)
    if numerator_order > denominator_order:
        raise InputError(
            f"--numerator-order {numerator_order} must be at most --denominator-order "
            f"{denominator_order}"
        )
    if start_s is not None and end_s is not None and end_s <= start_s:
        raise InputError(f"--to {end_s:g} s must be after --from {start_s:g} s")
    plan = OutputPlan(inputs=[data])
    figure = plan.figure("--plot", plot_path)
    from gffsim.flightdata.read import read_flight_data
    from gffsim.identification.transfer_function import fit_transfer_function

    if input_name == output_name:
        raise InputError(f"--output {shown(output_name)} is the --input itself; give another")
    flight = read_flight_data(data, column_map=column_map, start_s=start_s, end_s=end_s)
    length_s = float(flight.time_s[-1] - flight.time_s[0])
    if length_s * low < 1.0:
        raise InputError(
            f"{shown(data)}: the record is {length_s:.3g} s long, shorter than one period of "
            f"the band's lowest frequency ({low:g} Hz: {1 / low:.3g} s); give a longer window "
            "(--from/--to) or a higher --band"
        )
    u = flight.channel(input_name)
    z = flight.channel(output_name)
    for name in (input_name, output_name):
        gaps = flight.gaps_of(name)
        if gaps:
            raise InputError(
                f"{shown(data)}: channel {name} has a gap from {gaps[0].start_s:.6g} to "
                f"{gaps[0].end_s:.6g} s; choose a window without it (--from/--to)"
            )
    fit = fit_transfer_function(
        u,
        z,
        flight.dt_s,
        numerator_order=numerator_order,
        denominator_order=denominator_order,
        band_hz=(low, high),
        frequency_step_hz=frequency_step_hz,
        input_name=input_name,
        output_name=output_name,
    )
    summary: dict[str, Any] = fit.summary()
    summary["data"] = shown(str(data))
    summary["window_s"] = [float(flight.time_s[0]), float(flight.time_s[-1])]
    from gffsim.flightdata.csvfile import HELD_ELEVATOR_NOTE

    held = HELD_ELEVATOR_NOTE in flight.notes and "elevator_rad" in (input_name, output_name)
    summary["warnings"] = [HELD_ELEVATOR_NOTE] if held else []
    for text in summary["warnings"]:
        click.echo(f"warning: {text}", err=True)
    if figure is not None:
        title = f"{shown(str(data))}: {output_name}/{input_name}, {low:g}-{high:g} Hz"
        with plan.writing() as staged:
            _bode(fit, staged(figure), title)
    if as_json:
        click.echo(json_text(summary, what="identify transfer-function --json"))
        return
    click.echo(
        f"{output_name} / {input_name} over {low:g}-{high:g} Hz "
        f"({fit.frequencies_hz.size} frequencies, {flight.n_samples} samples of {shown(str(data))})"
    )
    click.echo(f"  numerator:   {_polynomial(fit.numerator)}")
    click.echo(f"  denominator: {_polynomial(fit.denominator)}")
    errors = ", ".join(
        f"{e:.3g}" for e in (*fit.numerator_std_error, *fit.denominator_std_error[1:])
    )
    click.echo(f"  standard errors (numerator, then denominator): {errors}")
    if math.isfinite(fit.wn_radps):
        click.echo(f"  wn = {fit.wn_radps:.4g} rad/s, zeta = {fit.zeta:.4g}")
    if figure is not None:
        click.echo(f"wrote {shown(str(figure))}")
