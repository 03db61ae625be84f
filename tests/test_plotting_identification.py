"""The figure of an output-error fit draws the fit's own numbers, in readable units."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gffsim
from gffsim.identification.aircraft_model import identify_aircraft
from gffsim.identification.synthetic import synthetic_flight
from gffsim.inputs import three_two_one_one
from gffsim.plotting_identification import parameter_rows, plot_output_error_fit


@pytest.fixture(scope="module")
def fit():
    aircraft = gffsim.load_aircraft("gff14")
    t = np.arange(301) / 50.0
    data = synthetic_flight(aircraft, three_two_one_one(math.radians(0.5), 1.0, 0.3)(t), 50.0)
    halves = [data.window(0.0, 3.0), data.window(3.02, 6.0)]
    return identify_aircraft(aircraft, halves, ["Cm0", "Cm_q_per_rad"])


def test_panels_show_measured_model_and_residuals_in_degrees(fit, tmp_path):
    figure = plot_output_error_fit(fit, tmp_path / "fit.png")
    assert (tmp_path / "fit.png").read_bytes()[:4] == b"\x89PNG"
    axes = figure.axes
    assert len(axes) == 2 * 4 + 1  # 4 outputs, residuals, the table
    alpha, alpha_residual = axes[2], axes[3]
    assert alpha.get_ylabel() == r"$\alpha$ [deg]"
    start, stop = fit.model.segments[0]
    measured, model = alpha.lines[0].get_ydata(), alpha.lines[1].get_ydata()
    np.testing.assert_allclose(measured, np.degrees(fit.model.measured[start:stop, 1]))
    np.testing.assert_allclose(model, np.degrees(fit.result.outputs[start:stop, 1]))
    # the residual is measured minus model, the difference of the two lines drawn
    np.testing.assert_allclose(alpha_residual.lines[0].get_ydata(), measured - model, atol=1e-12)
    # a dotted line where the second manoeuvre starts
    second = fit.model.time_s[fit.model.segments[1][0]]
    assert any(np.allclose(line.get_xdata(), second) for line in alpha.lines[2:])


def test_the_table_sets_identified_against_prior(fit):
    rows = {row[0]: row for row in parameter_rows(fit)}
    e = fit.result.parameters["Cm_q_per_rad"]
    assert rows["Cm_q_per_rad"][1] == f"{e.value:.5g}"
    assert rows["Cm_q_per_rad"][2] == f"{e.std_error:.2g}"
    assert rows["Cm_q_per_rad"][4] == f"{-1.56:.5g}"  # the model file's (Table 2)
