"""Figures: what each panel shows (labels, lines and the data in them), titles, legends that
point at drawn lines, and the envelope's layout. Each figure is drawn (not only built) so the
layout engine has placed every axis."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gffsim.inputs import doublet, step, three_two_one_one
from gffsim.simulate import simulate
from gffsim.turbulence import DiscreteGust
from gffsim.vehicle import FlightTestSetup

DEG = math.degrees(1.0)


def _lines(axis):
    """{label: line} of the lines drawn on an axis (matplotlib's own _child labels left out)."""
    return {line.get_label(): line for line in axis.get_lines() if not line.get_label()[0] == "_"}


def _by_ylabel(figure):
    return {axis.get_ylabel(): axis for axis in figure.axes if axis.get_visible()}


@pytest.fixture(scope="module")
def doublet_figure(gff14, trim_40mps):
    run = simulate(gff14, trim_40mps, 10.0, elevator=doublet(math.radians(1.0), 1.0, 0.5))
    figure = run.plot(title="gff14: doublet")
    figure.canvas.draw()
    return run, figure


def test_the_title_names_speed_altitude_manoeuvre_and_amplitude(doublet_figure):
    _, figure = doublet_figure
    assert figure.get_suptitle() == (
        "gff14: doublet\n"
        "gff14, 40 m/s at 100 m, level: elevator doublet +1 deg, start 1 s, half-period 0.5 s"
    )


def test_panels_are_labelled_with_mathtext_and_carry_the_data(doublet_figure):
    run, figure = doublet_figure
    panels = _by_ylabel(figure)
    assert list(panels) == [
        "airspeed $V$ [m/s]",
        r"$\alpha$ [deg]",
        r"$\theta$ [deg]",
        "pitch rate $q$ [deg/s]",
        "altitude $h$ [m]",
        "elevator $\\delta_e$ [deg]\n(+ trailing edge down)",
    ]
    alpha = _lines(panels[r"$\alpha$ [deg]"])["simulated"]
    np.testing.assert_allclose(alpha.get_ydata(), DEG * run.alpha_rad)
    np.testing.assert_allclose(alpha.get_xdata(), run.time_s)
    elevator = _lines(panels["elevator $\\delta_e$ [deg]\n(+ trailing edge down)"])["simulated"]
    assert elevator.get_drawstyle() == "steps-post"  # a piecewise-constant input
    # the doublet by hand: trim + 1 deg over [1, 1.5) s, trim - 1 deg over [1.5, 2) s
    trim_deg = DEG * run.trim.elevator_rad
    y = np.asarray(elevator.get_ydata())
    assert y[120] == pytest.approx(trim_deg + 1.0) and y[170] == pytest.approx(trim_deg - 1.0)
    assert all(a.get_xlabel() == "time $t$ [s]" for a in figure.axes[-2:])


def test_the_trim_legend_entry_points_at_a_visible_line_on_every_panel(doublet_figure):
    run, figure = doublet_figure
    legend = figure.legends[0]
    entries = {
        t.get_text(): h for t, h in zip(legend.get_texts(), legend.legend_handles, strict=True)
    }
    assert set(entries) == {"simulated", "trim value"}
    for axis in figure.axes:
        lines = _lines(axis)
        trim_line, data_line = lines["trim value"], lines["simulated"]
        # drawn in the legend's style, above the data, so a response sitting on its trim value
        # (the first second, before the doublet) does not hide it
        assert trim_line.get_linestyle() == entries["trim value"].get_linestyle() == "--"
        assert trim_line.get_color() == entries["trim value"].get_color()
        assert trim_line.get_zorder() > data_line.get_zorder()
    trim_alpha = _lines(figure.axes[1])["trim value"].get_ydata()
    np.testing.assert_allclose(trim_alpha, DEG * run.trim.alpha_rad)


def test_a_stopped_run_says_so_in_its_title(gff14, trim_40mps):
    run = simulate(gff14, trim_40mps, 60.0, elevator=step(math.radians(2.0), 1.0))
    title = run.plot().get_suptitle()
    assert title.splitlines()[-1].startswith(f"stopped at {run.stop_time_s:.2f} s: alpha below")


@pytest.fixture(scope="module")
def rehearsal(gff14, trim_40mps):
    setup = FlightTestSetup(
        engine=True,
        actuator=True,
        turbulence="light",
        gusts=(DiscreteGust("w", 2.0, 6.0, 1.0),),
        sensors=True,
        seed=3,
    )
    run = simulate(
        gff14,
        trim_40mps,
        8.0,
        elevator=three_two_one_one(math.radians(1.0), 1.0, 0.3),
        throttle_increment=step(0.2, 4.0),
        setup=setup,
    )
    figure = run.plot()
    figure.canvas.draw()
    return run, figure


def test_a_rehearsal_plot_shows_measured_signals_gusts_thrust_throttle_and_nz(rehearsal):
    run, figure = rehearsal
    panels = _by_ylabel(figure)
    assert len(panels) == 10
    assert {"load factor $n_z$ [g]", "thrust $T$ [N]", "throttle command [-]"} <= set(panels)
    gusts = next(a for label, a in panels.items() if label.startswith("gust [m/s]"))
    gust_lines = _lines(gusts)
    np.testing.assert_allclose(gust_lines["$w_g$"].get_ydata(), run.extra["gust_w_mps"])
    np.testing.assert_allclose(gust_lines["$u_g$"].get_ydata(), run.extra["gust_u_mps"])
    assert gust_lines["end of ramp-in"].get_xdata()[0] == 5.0  # the default ramp-in
    # measured over true, with the measured data, on every panel that has a sensor
    for label, column, true_column in (
        (r"$\alpha$ [deg]", "alpha_meas_rad", "alpha_rad"),
        ("pitch rate $q$ [deg/s]", "pitch_rate_meas_radps", "pitch_rate_radps"),
        ("load factor $n_z$ [g]", "nz_meas_g", "nz_g"),
    ):
        lines = _lines(panels[label])
        factor = 1.0 if column == "nz_meas_g" else DEG
        np.testing.assert_allclose(lines["measured"].get_ydata(), factor * run.extra[column])
        true = run.extra[true_column] if true_column in run.extra else getattr(run, true_column)
        np.testing.assert_allclose(lines["true (simulated, inertial)"].get_ydata(), factor * true)
    # the vane sees the air-relative alpha, drawn too
    alpha_lines = _lines(panels[r"$\alpha$ [deg]"])
    np.testing.assert_allclose(
        alpha_lines["air-relative"].get_ydata(), DEG * run.extra["air_alpha_rad"]
    )
    # the throttle steps from the trim throttle by +0.2 at 4 s; thrust follows the spool
    throttle = _lines(panels["throttle command [-]"])
    assert throttle["trim value"].get_ydata()[0] == pytest.approx(run.trim.throttle)
    y = np.asarray(throttle["true (simulated, inertial)"].get_ydata())
    assert y[-1] == pytest.approx(run.trim.throttle + 0.2)
    thrust = np.asarray(_lines(panels["thrust $T$ [N]"])["true (simulated, inertial)"].get_ydata())
    np.testing.assert_allclose(thrust, run.thrust_N)
    assert thrust[-1] > thrust[0] + 10.0
    elevator = _lines(panels["elevator $\\delta_e$ [deg]\n(+ trailing edge down)"])
    np.testing.assert_allclose(elevator["command"].get_ydata(), DEG * run.extra["elevator_cmd_rad"])
    legend_texts = {t.get_text() for t in figure.legends[0].get_texts()}
    assert legend_texts == {
        "true (simulated, inertial)",
        "air-relative",
        "measured",
        "trim value",
        "command",
    }
    # the vane's alpha follows the air-relative line: it must not hide under the measured one
    assert alpha_lines["air-relative"].get_zorder() > alpha_lines["measured"].get_zorder()
    title = figure.get_suptitle()
    assert "light turbulence, ramp-in 5 s, gust w 2 m/s at 6 s for 1 s" in title
    assert (
        "elevator 3-2-1-1 +1 deg, start 1 s, unit pulse 0.3 s; throttle step +0.2 at 4 s" in title
    )


def test_the_envelope_colour_bar_squeezes_no_panel(gff14):
    from gffsim.analysis.envelope import trim_envelope

    envelope = trim_envelope(gff14, [0.0, 100.0], n_points=9)
    figure = envelope.plot()
    figure.canvas.draw()
    panels = [a for a in figure.axes if a.get_title()]
    assert len(panels) == 6
    boxes = np.array([a.get_position().bounds for a in panels])  # x0, y0, width, height
    widths, heights = boxes[:, 2], boxes[:, 3]
    # every panel of a row as high as the others, and each column as wide in both rows: the
    # root loci sit under the trim curves, not pushed aside by the bar
    np.testing.assert_allclose(widths[:3], widths[3:], rtol=0.02)
    np.testing.assert_allclose(boxes[:3, 0], boxes[3:, 0], atol=0.01)
    np.testing.assert_allclose(heights[3:5], heights[3], rtol=1e-6)
    colour_bar = next(a for a in figure.axes if a.get_xlabel() == "airspeed $V$ of the root [m/s]")
    assert colour_bar.get_position().y1 < boxes[3, 1]  # under the root loci
    assert panels[0].get_ylabel() == r"trim $\alpha$ [deg]"
    assert panels[3].get_xlabel() == r"Re($\lambda$) [1/s]"
