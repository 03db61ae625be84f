"""Figures. Matplotlib is imported here only, and only when a plot is asked for.

Axes are in readable units (m/s, degrees, deg/s, m); the data stay in SI and radians.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gffsim.aero import max_lift
from gffsim.fileio import atomic_path

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from gffsim.analysis.envelope import TrimEnvelope
    from gffsim.simulate import SimulationResult

__all__ = ["plot_envelope", "plot_time_history", "save_figure"]

_DEG = float(np.degrees(1.0))

# the six panels of every time history (COB-2021-1010 Figs 7 and 8):
# (attribute of SimulationResult, axis label, factor from SI to the plotted unit)
_PANELS: tuple[tuple[str, str, float], ...] = (
    ("airspeed_mps", r"airspeed $V$ [m/s]", 1.0),
    ("alpha_rad", r"$\alpha$ [deg]", _DEG),
    ("theta_rad", r"$\theta$ [deg]", _DEG),
    ("pitch_rate_radps", r"pitch rate $q$ [deg/s]", _DEG),
    ("altitude_m", r"altitude $h$ [m]", 1.0),
    ("elevator_rad", "elevator $\\delta_e$ [deg]\n(+ trailing edge down)", _DEG),
)
# In wind the vane and pitot measure the air-relative alpha and airspeed, not the inertial ones:
# the air-relative line is drawn above the measured one (which is faded), so that a reader sees
# the measurement follow it rather than take it for a sensor fault.
_AIR_STYLE: dict[str, Any] = {"color": "C2", "lw": 1.1, "zorder": 2.6}
_MEASURED_STYLE: dict[str, Any] = {
    "color": "C1",
    "lw": 0.8,
    "alpha": 0.75,
    "drawstyle": "steps-post",
    "zorder": 1.5,
}
# what is drawn over a panel's true signal when the run has it: (column, legend label, style)
_OVERLAYS: dict[str, tuple[tuple[str, str, dict[str, Any]], ...]] = {
    "airspeed_mps": (
        ("air_airspeed_mps", "air-relative", _AIR_STYLE),
        ("airspeed_meas_mps", "measured", _MEASURED_STYLE),
    ),
    "alpha_rad": (
        ("air_alpha_rad", "air-relative", _AIR_STYLE),
        ("alpha_meas_rad", "measured", _MEASURED_STYLE),
    ),
    "theta_rad": (("theta_meas_rad", "measured", _MEASURED_STYLE),),
    "pitch_rate_radps": (
        (
            "pitch_rate_meas_radps",
            "measured",
            _MEASURED_STYLE,
        ),
    ),
    "altitude_m": (("altitude_meas_m", "measured", _MEASURED_STYLE),),
    "elevator_rad": (("elevator_cmd_rad", "command", {"color": "C3", "lw": 0.9, "ls": "--"}),),
    "nz_g": (("nz_meas_g", "measured", _MEASURED_STYLE),),
}
TRUE_LABEL = "simulated"
TRUE_LABEL_WITH_SENSORS = "true (simulated, inertial)"
TRIM_LABEL = "trim value"


def _new_figure(rows: int, cols: int, size_in: tuple[float, float]) -> Figure:
    # The object-oriented API with no pyplot: no global state, no GUI backend needed.
    from matplotlib.figure import Figure

    figure = Figure(figsize=size_in, layout="constrained")
    figure.subplots(rows, cols, sharex=True, squeeze=False)
    return figure


def save_figure(figure: Figure, path: str | Path) -> Path:
    """Save a figure atomically; the suffix of ``path`` picks the format.

    Parameters
    ----------
    figure
        The figure.
    path
        Destination file; its folder must exist.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    with atomic_path(path) as temporary:
        figure.savefig(temporary, dpi=120)
    return Path(path)


def _rehearsal_panels(result: SimulationResult) -> list[tuple[str, str, float]]:
    """The panels a flight-test setup adds: n_z, the gusts, thrust and throttle."""
    setup = result.setup
    if not (setup.engine or setup.sensors or setup.has_wind):
        return []
    panels = [("nz_g", "load factor $n_z$ [g]", 1.0)]
    if "gust_w_mps" in result.extra:
        panels.append(("gusts", "gust [m/s]\n($u_g$ tailwind +, $w_g$ down +)", 1.0))
    if setup.engine:
        panels.append(("thrust_N", "thrust $T$ [N]", 1.0))
        panels.append(("throttle_cmd", "throttle command [-]", 1.0))
    return panels


def _series(result: SimulationResult, name: str) -> np.ndarray:
    """A plotted quantity in SI: a SimulationResult attribute or an extra column."""
    return result.extra[name] if name in result.extra else getattr(result, name)


def plot_time_history(
    result: SimulationResult,
    *,
    path: str | Path | None = None,
    title: str | None = None,
    time_window_s: tuple[float, float] | None = None,
) -> Figure:
    """Time histories of airspeed, alpha, theta, pitch rate, altitude and elevator.

    In the spirit of COB-2021-1010 Figs 7 and 8. When the run started from a trim, the trim
    value is drawn as a dashed grey line on each panel. A run with a flight-test setup (engine,
    sensors, turbulence or gusts) is a rehearsal: each panel also shows the measured signal
    over the true one (and the air-relative airspeed and alpha in wind, the servo command),
    and panels are added for n_z, the gusts, thrust and the throttle command. One legend above
    the panels names every line style in the figure.

    Parameters
    ----------
    result
        The simulation.
    path
        If given, save the figure there too.
    title
        A headline; the run's own description (aircraft, speed, altitude, manoeuvre and
        amplitude, additions: :attr:`SimulationResult.title`) always follows it.
    time_window_s
        Limits of the time axis [s]; the whole run by default.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.lines import Line2D

    panels = [*_PANELS, *_rehearsal_panels(result)]
    rows = (len(panels) + 1) // 2
    figure = _new_figure(rows, 2, (10.0, 1.2 + 2.1 * rows))
    axes = figure.axes
    trim_values: dict[str, float] = {}
    if result.trim is not None:
        trim_values = {**result.trim.as_dict(), "pitch_rate_radps": 0.0}
        # steady flight: the body-normal aero force carries W cos(theta) (cos(alpha) when level)
        trim_values["nz_g"] = float(np.cos(result.trim.theta_rad))
        if result.setup.engine and result.trim.throttle is not None:
            trim_values["throttle_cmd"] = float(result.trim.throttle)
    styles: dict[str, dict[str, Any]] = {}
    true_label = TRUE_LABEL_WITH_SENSORS if result.setup.sensors else TRUE_LABEL
    for axis, (name, label, factor) in zip(axes, panels, strict=False):
        # inputs are piecewise constant: draw them as steps, not ramps between samples
        step = name in ("elevator_rad", "throttle_cmd") or (
            name == "thrust_N" and not result.setup.engine
        )
        if name == "gusts":
            axis.plot(result.time_s, result.extra["gust_u_mps"], color="C4", lw=1.0, label="$u_g$")
            axis.plot(result.time_s, result.extra["gust_w_mps"], color="C5", lw=1.0, label="$w_g$")
            ramp = result.setup.turbulence_ramp_s
            if result.setup.turbulence is not None and 0 < ramp < result.time_s[-1]:
                axis.axvline(ramp, color="0.4", ls=":", lw=0.9, label="end of ramp-in")
            axis.legend(loc="upper right", fontsize="x-small", ncol=3)
        else:
            true_style: dict[str, Any] = {"color": "C0", "lw": 1.2}
            axis.plot(
                result.time_s,
                factor * _series(result, name),
                drawstyle="steps-post" if step else "default",
                label=true_label,
                **true_style,
            )
            styles[true_label] = true_style
            for column, overlay_label, style in _OVERLAYS.get(name, ()):
                if column in result.extra:
                    axis.plot(
                        result.time_s,
                        factor * result.extra[column],
                        label=overlay_label,
                        **style,
                    )
                    styles[overlay_label] = {k: v for k, v in style.items() if k != "drawstyle"}
        if name in trim_values:
            # above the data, dashed: visible even where the response sits on it
            trim_style: dict[str, Any] = {"color": "0.35", "ls": (0, (4, 3)), "lw": 1.0}
            axis.axhline(factor * trim_values[name], zorder=3, label=TRIM_LABEL, **trim_style)
            styles[TRIM_LABEL] = trim_style
        axis.set_ylabel(label)
        axis.grid(True, alpha=0.3)
        axis.ticklabel_format(axis="y", useOffset=False)
    for axis in axes[len(panels) :]:
        axis.set_visible(False)
    for axis in axes[max(len(panels) - 2, 0) : len(panels)]:
        axis.set_xlabel("time $t$ [s]")
        axis.xaxis.set_tick_params(labelbottom=True)
    if time_window_s is not None:
        axes[0].set_xlim(*time_window_s)
    handles = [Line2D([], [], label=label, **style) for label, style in styles.items()]
    figure.legend(handles=handles, loc="outside lower center", ncol=len(handles), fontsize="small")
    text = result.title if title is None else f"{title}\n{result.title}"
    if not result.completed:
        text += f"\nstopped at {result.stop_time_s:.2f} s: {result.stop_reason}"
    figure.suptitle(text, fontsize="medium")
    if path is not None:
        save_figure(figure, path)
    return figure


def plot_envelope(envelope: TrimEnvelope, *, path: str | Path | None = None) -> Figure:
    """Trim curves (alpha, elevator, thrust against airspeed) and root loci over speed.

    Parameters
    ----------
    envelope
        From :func:`gffsim.analysis.envelope.trim_envelope`.
    path
        If given, save the figure there too.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    figure = Figure(figsize=(13.0, 7.5), layout="constrained")
    axes = figure.subplots(2, 3)
    deg = float(np.degrees(1.0))
    aircraft = envelope.aircraft
    all_speeds = [env.column("airspeed_mps") for env in envelope.altitudes if env.trims]
    from matplotlib.colors import Normalize

    norm = (
        Normalize(min(v.min() for v in all_speeds), max(v.max() for v in all_speeds))
        if all_speeds
        else None
    )
    markers = "os^vD<>p*h"
    for k, env in enumerate(envelope.altitudes):
        if not env.trims:
            continue
        color, label = f"C{k}", f"{env.altitude_m:g} m"
        speed = env.column("airspeed_mps")
        axes[0, 0].plot(speed, deg * env.column("alpha_rad"), color=color, label=label)
        axes[0, 1].plot(speed, deg * env.column("elevator_rad"), color=color, label=label)
        axes[0, 2].plot(speed, env.column("thrust_N"), color=color, label=label)
        for axis, roots in ((axes[1, 0], env.short_period_roots), (axes[1, 1], env.phugoid_roots)):
            points = axis.scatter(
                roots.real.ravel(),
                roots.imag.ravel(),
                s=12,
                marker=markers[k % len(markers)],
                c=np.repeat(speed, roots.shape[1]),
                cmap="viridis",
                norm=norm,
                label=label,
            )
        axes[1, 2].plot(
            speed, env.short_period_zeta, color=color, ls="-", label=f"short period, {label}"
        )
        axes[1, 2].plot(speed, env.phugoid_zeta, color=color, ls="--", label=f"phugoid, {label}")
    axes[0, 0].axhline(deg * aircraft.alpha_max_rad, color="0.4", ls=":", label=r"$\alpha$ limit")
    stall = max_lift(aircraft)
    if stall is not None:  # the front side of the lift curve ends here
        axes[0, 0].axhline(
            deg * stall[1], color="C3", ls="--", lw=0.8, label=rf"$C_{{L,max}}$ {stall[0]:.3g}"
        )
    axes[0, 2].axhline(aircraft.thrust_max_N, color="0.4", ls=":", label="maximum thrust")
    speed_label = "airspeed $V$ [m/s]"
    labels = (
        (r"trim $\alpha$ [deg]", speed_label),
        (r"trim $\delta_e$ [deg] (+ TE down)", speed_label),
        ("trim thrust $T$ [N]", speed_label),
        (r"Im($\lambda$) [rad/s]", r"Re($\lambda$) [1/s]"),
        (r"Im($\lambda$) [rad/s]", r"Re($\lambda$) [1/s]"),
        (r"damping ratio $\zeta$ [-]", speed_label),
    )
    titles = (
        "trim alpha",
        "trim elevator",
        "trim thrust",
        "short-period roots",
        "phugoid roots",
        "damping",
    )
    for axis, (ylabel, xlabel), title in zip(axes.flat, labels, titles, strict=True):
        axis.set(xlabel=xlabel, ylabel=ylabel, title=title)
        axis.grid(True, alpha=0.3)
    for axis in (axes[0, 0], axes[0, 2], axes[1, 0], axes[1, 2]):
        axis.legend(fontsize="small")
    if any(env.trims for env in envelope.altitudes):
        # one horizontal bar under both root loci: they shrink alike, and the columns stay
        # aligned with the trim curves above (a bar at the side squeezed one panel)
        figure.colorbar(
            points,
            ax=list(axes[1, :2]),
            location="bottom",
            shrink=0.6,
            aspect=40,
            label="airspeed $V$ of the root [m/s]",
        )
    figure.suptitle(f"Trim envelope of {aircraft.name}")
    if path is not None:
        save_figure(figure, path)
    return figure
