"""Figures of an identification: measured against model outputs, residuals, parameter table.

Matplotlib is imported on the call. Axes are in readable units (m/s, degrees, deg/s, m, g);
the data stay in SI and radians.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from gffsim.plotting import save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from gffsim.identification.aircraft_model import AircraftIdentification

__all__ = ["parameter_rows", "plot_output_error_fit"]

_DEG = math.degrees(1.0)
# channel -> (axis label, factor from SI to the plotted unit)
_AXES: dict[str, tuple[str, float]] = {
    "airspeed_mps": ("airspeed [m/s]", 1.0),
    "alpha_rad": (r"$\alpha$ [deg]", _DEG),
    "theta_rad": (r"$\theta$ [deg]", _DEG),
    "pitch_rate_radps": ("pitch rate [deg/s]", _DEG),
    "altitude_m": ("altitude [m]", 1.0),
    "nz_g": (r"$n_z$ [g]", 1.0),
    "a_x_mps2": (r"$a_x$ [m/s$^2$]", 1.0),
    "a_z_mps2": (r"$a_z$ [m/s$^2$]", 1.0),
}


def parameter_rows(fit: AircraftIdentification) -> list[tuple[str, str, str, str, str]]:
    """The parameter table: name, estimate, standard error, Cramer-Rao error, prior.

    Parameters
    ----------
    fit
        An output-error fit of an aircraft.

    Returns
    -------
    list of tuple
        One row of text per parameter, values in SI and radians as in the model file.
    """
    rows = []
    for name, e in fit.result.parameters.items():
        rows.append(
            (
                name,
                f"{e.value:.5g}",
                f"{e.std_error:.2g}",
                f"{e.std_error_white:.2g}",
                f"{fit.prior[name]:.5g}",
            )
        )
    return rows


def plot_output_error_fit(
    fit: AircraftIdentification,
    path: str | Path | None = None,
    *,
    title: str | None = None,
) -> Figure:
    """Measured and model outputs, their residuals, and the identified against prior values.

    Parameters
    ----------
    fit
        An output-error fit (:func:`gffsim.identification.aircraft_model.identify_aircraft`).
    path
        Where to save it (the suffix picks the format), or None to only return it.
    title
        The figure's title; default names the aircraft and the data.

    Returns
    -------
    matplotlib.figure.Figure
        One row per output (measured and model on the left, residual on the right), and the
        parameter table below.
    """
    from matplotlib.figure import Figure

    model, result = fit.model, fit.result
    names = model.output_names
    rows = len(names)
    figure = Figure(
        figsize=(11.0, 2.0 * rows + 0.35 * len(result.names) + 1.5), layout="constrained"
    )
    grid = figure.add_gridspec(
        rows + 1, 2, height_ratios=[*([1.0] * rows), 0.18 * len(result.names) + 0.4]
    )
    time_s = model.time_s
    measured, outputs, residuals = model.measured, result.outputs, result.residuals
    breaks = [start for start, _ in model.segments[1:]]
    first_axis = None
    for j, name in enumerate(names):
        label, factor = _AXES[name]
        left = figure.add_subplot(grid[j, 0], sharex=first_axis)
        right = figure.add_subplot(grid[j, 1], sharex=left)
        first_axis = first_axis or left
        for k, (start, stop) in enumerate(model.segments):
            t = time_s[start:stop]
            left.plot(
                t,
                measured[start:stop, j] * factor,
                color="C1",
                lw=0.8,
                label="measured" if k == 0 else None,
            )
            left.plot(
                t,
                outputs[start:stop, j] * factor,
                color="C0",
                lw=1.2,
                label="model" if k == 0 else None,
            )
            right.plot(t, residuals[start:stop, j] * factor, color="C3", lw=0.7)
        for where in breaks:
            for axis in (left, right):
                axis.axvline(time_s[where], color="0.6", lw=0.6, ls=":")
        right.axhline(0.0, color="0.4", lw=0.6)
        left.set_ylabel(label)
        rms = float(np.sqrt(np.mean(residuals[:, j] ** 2))) * factor
        right.set_ylabel(f"residual\n(rms {rms:.3g})")
        if j == 0:
            left.legend(loc="best", fontsize="small")
            left.set_title("measured and model outputs")
            right.set_title("residuals (measured - model)")
    for axis in figure.axes:
        axis.grid(True, lw=0.3)
    figure.axes[-2].set_xlabel("time [s, on the data's clock]")
    figure.axes[-1].set_xlabel("time [s, on the data's clock]")
    table_axis = figure.add_subplot(grid[rows, :])
    table_axis.axis("off")
    table = table_axis.table(
        cellText=[list(row) for row in parameter_rows(fit)],
        colLabels=[
            "parameter",
            "identified",
            "std error (colored)",
            "Cramer-Rao",
            "prior (model file; data start)",
        ],
        loc="center",
        cellLoc="right",
    )
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    state = "converged" if result.converged else "NOT converged"
    figure.suptitle(
        title
        or f"Output-error fit of {model.aircraft.name} to {model.data[0].source} ({state}, "
        f"{result.iterations} iterations)"
    )
    if path is not None:
        save_figure(figure, path)
    return figure
