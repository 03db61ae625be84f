"""Figures of a Monte Carlo: histograms, exceedance probabilities and a fan chart.

Each function takes plain columns (name -> numpy array; a run not flown is NaN there) and
returns a matplotlib figure, saved atomically when a path is given. Matplotlib is imported on
the call. Axes are in readable units (degrees, m/s, m, g); the data stay in SI and radians.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from gffsim.dynamics.kernel import STOP_REASONS
from gffsim.plotting import save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["plot_exceedance", "plot_fan", "plot_histograms", "wilson_interval"]

_DEG = math.degrees(1.0)
# (column, axis label, factor from SI to the plotted unit)
_HISTOGRAMS: tuple[tuple[str, str, float], ...] = (
    ("alpha_max_rad", r"peak $\alpha$ [deg]", _DEG),
    ("alpha_min_rad", r"lowest $\alpha$ [deg]", _DEG),
    ("nz_max_g", r"peak $n_z$ [g]", 1.0),
    ("nz_min_g", r"lowest $n_z$ [g]", 1.0),
    ("airspeed_min_mps", "lowest airspeed [m/s]", 1.0),
    ("altitude_min_m", "lowest altitude [m]", 1.0),
    ("pitch_rate_max_radps", "peak pitch rate [deg/s]", _DEG),
    ("theta_max_rad", r"peak $\theta$ [deg]", _DEG),
)
_FAN: tuple[tuple[str, str, float], ...] = (
    ("airspeed_mps", "airspeed [m/s]", 1.0),
    ("alpha_rad", r"$\alpha$ [deg]", _DEG),
    ("pitch_rate_radps", "pitch rate [deg/s]", _DEG),
    ("nz_g", r"$n_z$ [g]", 1.0),
    ("theta_rad", r"$\theta$ [deg]", _DEG),
    ("altitude_m", "altitude [m]", 1.0),
)
# the limits whose reaching stops a run, as bars: the engine's stop reasons after "completed"
_STOPS = STOP_REASONS[1:]


def _figure(rows: int, cols: int, size_in: tuple[float, float]) -> Figure:
    from matplotlib.figure import Figure

    figure = Figure(figsize=size_in, layout="constrained")
    figure.subplots(rows, cols, squeeze=False)
    return figure


def _finish(figure: Figure, path: str | Path | None) -> Figure:
    if path is not None:
        save_figure(figure, path)
    return figure


def wilson_interval(successes: int, trials: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score interval of a binomial probability (Wilson 1927, JASA 22, 209).

    Parameters
    ----------
    successes
        Runs with the event [-].
    trials
        Runs [-], 1 or more.
    z
        Standard normal quantile (1.96 for 95 %) [-].

    Returns
    -------
    tuple of float
        Lower and upper bounds of the probability [-].
    """
    if trials <= 0:
        return 0.0, 1.0
    p = successes / trials
    denominator = 1 + z**2 / trials
    centre = (p + z**2 / (2 * trials)) / denominator
    half = z * math.sqrt(p * (1 - p) / trials + z**2 / (4 * trials**2)) / denominator
    low = 0.0 if successes <= 0 else max(0.0, centre - half)  # exact ends: no rounding past p
    high = 1.0 if successes >= trials else min(1.0, centre + half)
    return low, high


def plot_histograms(
    columns: Mapping[str, NDArray[np.float64]],
    *,
    path: str | Path | None = None,
    title: str = "",
) -> Figure:
    """Histograms of the main reductions over the runs that were flown.

    Parameters
    ----------
    columns
        The summary's columns (``alpha_max_rad`` [rad], ``nz_max_g`` [g], ...); NaN where a
        run was not flown.
    path
        Save the figure here too (its suffix picks the format).
    title
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    figure = _figure(2, 4, (13.0, 6.0))
    axes = figure.axes
    for ax, (name, label, factor) in zip(axes, _HISTOGRAMS, strict=True):
        values = np.asarray(columns.get(name, np.zeros(0)), dtype=float) * factor
        values = values[np.isfinite(values)]
        if values.size:
            ax.hist(values, bins=min(50, max(5, int(np.sqrt(values.size)))), color="C0")
            ax.axvline(float(np.median(values)), color="k", lw=0.8, ls="--", label="median")
        else:
            ax.text(0.5, 0.5, "no run flown", ha="center", va="center", transform=ax.transAxes)
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
    figure.suptitle(f"{title}: {_flown(columns):,} runs flown" if title else "")
    return _finish(figure, path)


def _flown(columns: Mapping[str, NDArray[np.float64]]) -> int:
    status = columns.get("status")
    return 0 if status is None else int(np.sum(np.asarray(status) == "flown"))


def _exceedance(values: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Sorted values x and P(X > x) over the finite values (the empirical survival function)."""
    x = np.sort(values[np.isfinite(values)])
    n = x.size
    return x, 1.0 - np.arange(1, n + 1) / n


def plot_exceedance(
    columns: Mapping[str, NDArray[np.float64]],
    *,
    alpha_limits_rad: tuple[float, float],
    ground_altitude_m: float = 0.0,
    path: str | Path | None = None,
    title: str = "",
) -> Figure:
    """The probability of reaching each limit, and of exceeding each level of the reductions.

    The first panel gives, for each limit that stops a run (ground contact, alpha above or below
    the model's range, airspeed collapse), for a missing trim, and for the runs not flown for
    another reason (an elevator limit, a draw outside its range) or that diverged, the fraction
    of all runs, with its 95 % Wilson interval (Wilson 1927). The others are empirical
    exceedance curves P(peak alpha > x), P(peak n_z > x) and P(lowest altitude < x) over the
    runs flown, with the limit drawn.

    Parameters
    ----------
    columns
        The summary's columns; ``stop_reason`` and ``status`` as text.
    alpha_limits_rad
        The nominal aircraft's alpha range [rad].
    ground_altitude_m
        The ground [m].
    path
        Save the figure here too.
    title
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    figure = _figure(2, 2, (11.0, 7.5))
    bars, alpha_ax, nz_ax, height_ax = figure.axes
    reasons = np.asarray(columns["stop_reason"]).astype(str)
    n = reasons.size
    labels = [r.replace(" the model's validity range", " range") for r in _STOPS]
    counts = [int(np.sum(reasons == r)) for r in _STOPS]
    labels.append("no trim")
    counts.append(int(np.sum(np.char.startswith(reasons, "no trim"))))
    no_trim = np.char.startswith(reasons, "no trim")
    others = ~np.isin(reasons, STOP_REASONS) & ~no_trim
    if others.any():  # not flown for another reason, or a flight that diverged
        labels.append("other")
        counts.append(int(np.sum(others)))
    probabilities = [c / n if n else 0.0 for c in counts]
    intervals = [wilson_interval(c, n) for c in counts]
    low = [max(0.0, p - lo) for p, (lo, _) in zip(probabilities, intervals, strict=True)]
    high = [max(0.0, hi - p) for p, (_, hi) in zip(probabilities, intervals, strict=True)]
    positions = np.arange(len(labels))
    bars.bar(positions, probabilities, yerr=[low, high], capsize=4, color="C3")
    bars.set_xticks(positions, labels, rotation=20, ha="right")
    bars.set_ylabel("probability over all runs")
    bars.set_title(f"limits reached ({n:,} runs, 95 % Wilson intervals)")
    for position, count in zip(positions, counts, strict=True):
        bars.annotate(
            f"{count:,}",
            (position, 0),
            xytext=(0, 3),
            textcoords="offset points",
            ha="center",
            fontsize=8,
        )
    for ax, name, label, factor, limit, below in (
        # the air-relative alpha: the one the stop limit is on (body alpha differs in wind)
        (
            alpha_ax,
            "air_alpha_max_rad",
            r"peak air-relative $\alpha$ [deg]",
            _DEG,
            alpha_limits_rad[1],
            False,
        ),
        (nz_ax, "nz_max_g", r"peak $n_z$ [g]", 1.0, None, False),
        (height_ax, "altitude_min_m", "lowest altitude [m]", 1.0, ground_altitude_m, True),
    ):
        values = np.asarray(columns.get(name, np.zeros(0)), dtype=float) * factor
        x, survival = _exceedance(values)
        if x.size:
            probability = 1.0 - survival if below else survival
            ax.step(x, probability, where="post", color="C0")
            ax.set_yscale("log")
            ax.set_ylim(max(0.5 / x.size, 1e-7), 1.5)
        if limit is not None:
            ax.axvline(limit * factor, color="C3", ls="--", lw=1.0, label="limit")
            ax.legend(loc="best", fontsize=8)
        ax.set_xlabel(label)
        ax.set_ylabel(f"P({'lower' if below else 'higher'})")
        ax.grid(True, which="both", alpha=0.3)
    figure.suptitle(title)
    return _finish(figure, path)


def plot_fan(
    histories: Mapping[str, NDArray[np.float64]],
    *,
    path: str | Path | None = None,
    title: str = "",
) -> Figure:
    """A fan chart of the saved histories: median and 5-95 % and 25-75 % bands over time.

    Parameters
    ----------
    histories
        Long-format columns: ``run``, ``time_s`` [s] and the outputs (``alpha_rad`` [rad],
        ``nz_g`` [g], ...). The percentiles at a time are over the runs still flying then,
        drawn while at least 5 of them (or all, if fewer are saved) still fly.
    path
        Save the figure here too.
    title
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    figure = _figure(3, 2, (11.0, 8.5))
    times = np.asarray(histories["time_s"], dtype=float)
    grid, where = np.unique(times, return_inverse=True)
    runs = np.unique(np.asarray(histories["run"]))
    # percentiles of the last few survivors mislead: drawn while 5 runs (or all) still fly
    enough = min(runs.size, 5)
    for ax, (name, label, factor) in zip(figure.axes, _FAN, strict=True):
        values = np.asarray(histories[name], dtype=float) * factor
        # the runs' values on the common grid; NaN after a run's stop (plots only)
        table = np.full((runs.size, grid.size), np.nan)
        row = np.searchsorted(runs, np.asarray(histories["run"]))
        table[row, where] = values
        counts = np.isfinite(table).sum(axis=0)
        band = counts >= enough
        if band.any():
            t = grid[band]
            q = np.nanpercentile(table[:, band], [5, 25, 50, 75, 95], axis=0)
            ax.fill_between(t, q[0], q[4], color="C0", alpha=0.2, lw=0, label="5-95 %")
            ax.fill_between(t, q[1], q[3], color="C0", alpha=0.4, lw=0, label="25-75 %")
            ax.plot(t, q[2], color="C0", lw=1.2, label="median")
        ax.set_ylabel(label)
        ax.set_xlabel("time [s]")
        ax.grid(True, alpha=0.3)
    figure.axes[0].legend(loc="best", fontsize=8)
    words = (
        f"{runs.size:,} saved histories; bands over the runs still flying, while {enough:,} or more"
    )
    figure.suptitle(f"{title}\n{words}" if title else words)  # two lines: it fits the width
    return _finish(figure, path)
