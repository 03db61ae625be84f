"""The pilot's design against the flight it flies.

The design places the poles of a sampled linear model (linearize + expm + place_poles). The
evidence it is right is the nonlinear closed loop itself: one sample period of the real loop
(:func:`gffsim.pilot.loop.pilot_loop` on the RK4 kernel, servo, spool and all) linearised by
central differences, whose eigenvalues must be the poles the design placed. The crossover
pilot's loop is checked in the frequency domain against scipy.signal's own sampling and
frequency response.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy import signal

from gffsim.aircraft import Aircraft
from gffsim.analysis.linearize import linearize
from gffsim.dynamics.longitudinal import kernel_row
from gffsim.errors import InputError
from gffsim.pilot import CROSSOVER, Pilot, PilotDesign, design_pilot
from gffsim.pilot.loop import pilot_loop
from gffsim.trim import TrimResult

SUBSTEPS = 20  # RK4 steps per sample period (1 ms at 50 Hz: 1/50 of the servo's lag)


def one_period(
    aircraft: Aircraft, trim: TrimResult, design: PilotDesign, x: np.ndarray
) -> np.ndarray:
    """The nonlinear closed loop over one sample: loop state x (deviations) to the next."""
    plant = design.plant_states
    z0 = np.zeros(9)
    z0[:5] = trim.state[:5]
    z0[6], z0[7] = trim.inputs  # servo at the trim elevator, spool at the trim thrust
    z0[:5] += x[:5]
    column = 5
    if design.servo:
        z0[6] += x[column]
        column += 1
    if design.engine:
        z0[7] += x[column]
    work = np.array(x, dtype=float)  # the pilot's memory from entry `plant` on
    grid = np.linspace(0.0, design.period_s, SUBSTEPS + 1)
    states = np.empty((SUBSTEPS + 1, 9))
    stages = np.empty((SUBSTEPS, 4, 9))
    references = (
        *design.references,
        design.altitude_error_limit_m,
        design.airspeed_error_limit_mps,
        design.period_s,
        design.climb_rate_mps,
    )
    pilot_loop(
        np.array(kernel_row(aircraft), dtype=float),
        z0,
        np.array(design.references[3:5]),
        grid,
        np.zeros((SUBSTEPS, 3, 2)),
        np.empty((0, 2)),
        False,
        (design.servo, design.engine, False),
        -1e9,
        1.0,
        np.array([0], dtype=np.int64),
        np.array([0], dtype=np.int64),
        design.pilot.kind == CROSSOVER,
        design.gains,
        design.outer,
        np.array(references),
        design.pilot.delay_samples,
        work,
        states,
        stages,
        np.zeros((1, 2)),
    )
    z = states[-1]
    out = work.copy()  # memory as the loop left it
    out[:5] = z[:5] - z0[:5] + x[:5]
    column = 5
    if design.servo:
        out[column] = z[6] - trim.inputs[0]
        column += 1
    if design.engine:
        out[column] = z[7] - trim.inputs[1]
    del plant
    return out


def nonlinear_poles(aircraft: Aircraft, trim: TrimResult, design: PilotDesign) -> np.ndarray:
    """Eigenvalues of the central-difference Jacobian of :func:`one_period`, as ln(z) / T."""
    m = design.closed_loop.shape[0]
    scale = np.array(
        [1.0, 1e-2, 1e-2, 1e-2, 1.0, *([1e-2] * design.servo), *([1.0] * design.engine)]
    )
    steps = np.concatenate((scale, np.ones(m - scale.size))) * 1e-5
    jacobian = np.empty((m, m))
    for j in range(m):
        e = np.zeros(m)
        e[j] = steps[j]
        jacobian[:, j] = (
            one_period(aircraft, trim, design, e) - one_period(aircraft, trim, design, -e)
        ) / (2 * steps[j])
    z = np.linalg.eigvals(jacobian).astype(complex)
    return np.log(z[np.abs(z) > 1e-9]) / design.period_s


@pytest.mark.parametrize("hardware", [False, True], ids=["rigid", "servo-and-spool"])
def test_placed_poles_are_those_of_the_nonlinear_closed_loop(
    gff14: Aircraft, trim_40mps: TrimResult, hardware: bool
) -> None:
    aircraft = gff14
    if hardware:  # a spool as quick up as down: the loop is then smooth at the trim
        engine = gff14.engine
        assert engine is not None
        aircraft = gff14.replace(
            engine=dataclasses.replace(
                engine, spool_down_time_constant_s=engine.spool_up_time_constant_s
            )
        )
    design = design_pilot(aircraft, trim_40mps, Pilot(), engine=hardware, servo=hardware)
    assert len(design.targets) == design.closed_loop.shape[0]  # every pole placed
    measured = nonlinear_poles(aircraft, trim_40mps, design)
    assert measured.size == len(design.targets)
    for target in design.targets:
        nearest = measured[np.argmin(np.abs(measured - target))]
        assert abs(nearest - target) < 2e-5 * max(1.0, abs(target)), (target, nearest)
    # the attitude pair at the stated bandwidth and damping, as asked
    pair = design.targets[0]
    assert abs(pair) == pytest.approx(2.5, rel=1e-12)
    assert -pair.real / abs(pair) == pytest.approx(0.7, rel=1e-12)


def test_asymmetric_spool_moves_the_placed_poles_by_under_half_a_percent(
    gff14: Aircraft, trim_40mps: TrimResult
) -> None:
    """The JetCat spools up in 1.2 s and down in 0.53 s: the design's spool runs at the mean
    rate, which is what central differences of the real loop see; the loop being a kink at the
    trim, its poles move a little (measured 0.3 % on the integrator's real pole, next to the
    spool's own at -1.35 1/s)."""
    design = design_pilot(gff14, trim_40mps, Pilot(), engine=True, servo=True)
    measured = nonlinear_poles(gff14, trim_40mps, design)
    for target in design.targets:
        nearest = measured[np.argmin(np.abs(measured - target))]
        assert abs(nearest - target) < 5e-3 * abs(target), (target, nearest)


def test_crossover_pilot_closes_at_the_crossover_frequency_with_its_delay(
    gff14: Aircraft, trim_40mps: TrimResult
) -> None:
    """L(j omega_c) = -j e^{-j omega_c tau} (McRuer's crossover model), from scipy's own ZOH
    sampling of the airframe (signal.cont2discrete), the pilot's gains and the delay z^-d."""
    pilot = Pilot(kind=CROSSOVER)
    design = design_pilot(gff14, trim_40mps, pilot)
    model = linearize(gff14, trim_40mps)
    keep = [0, 1, 2, 3, 4]
    a, b = model.A[np.ix_(keep, keep)], model.B[keep, :1]
    c = np.zeros((2, 5))
    c[0, 2], c[1, 3] = -1.0, 1.0  # the pilot sees -theta (the error) and q
    phi, gamma, cd, _, _ = signal.cont2discrete((a, b, c, np.zeros((2, 1))), design.period_s)
    omega = pilot.bandwidth
    k_p, k_q = design.gains[0, :2]
    z = np.exp(1j * omega * design.period_s)
    seen = (k_p * cd[0] + k_q * cd[1]) @ np.linalg.solve(z * np.eye(5) - phi, gamma[:, 0])
    response = [seen]
    loop = -response[0] * np.exp(-1j * omega * pilot.delay_s)  # broken at the pilot's output
    assert abs(loop) == pytest.approx(1.0, abs=1e-9)
    expected_phase = -math.pi / 2 - omega * pilot.delay_s
    assert np.angle(loop / np.exp(1j * expected_phase)) == pytest.approx(0.0, abs=1e-9)
    # phase margin 90 deg - omega_c tau: 55.6 deg at 3 rad/s and 0.2 s; the loop is stable
    assert np.max(np.abs(np.linalg.eigvals(design.closed_loop))) < 1.0


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"bandwidth_radps": 0.2}, "bandwidth_radps = 0.2 is outside 1 to 6 rad/s"),
        ({"bandwidth_radps": math.nan}, "bandwidth_radps = nan"),
        ({"damping": 1.5}, "damping = 1.5 is outside"),
        ({"kind": "robot"}, "pilot kind 'robot'"),
        ({"kind": CROSSOVER, "delay_s": 0.21}, "not a whole number of samples"),
        ({"hands_off_s": -1.0}, "hands_off_s"),
        (  # 6 rad/s x 0.4 s = 137.5 deg of lag: no phase margin left
            {"kind": CROSSOVER, "bandwidth_radps": 6.0, "delay_s": 0.4},
            "= 137.5 deg leaves the crossover pilot no phase margin",
        ),
    ],
)
def test_bad_pilot_is_one_line(kwargs: dict[str, object], words: str) -> None:
    with pytest.raises(InputError, match=words.replace("(", r"\(")) as caught:
        Pilot(**kwargs)  # type: ignore[arg-type]
    assert "\n" not in str(caught.value)


def test_settling_time_is_that_of_the_slowest_pole(gff14: Aircraft, trim_40mps: TrimResult) -> None:
    design = design_pilot(gff14, trim_40mps, Pilot())
    # the altitude pair at 2.5 / 6 rad/s, zeta 0.7: 4 / (0.7 x 0.4167) = 13.71 s
    assert design.settling_time_s == pytest.approx(4.0 / (0.7 * 2.5 / 6.0), rel=1e-9)


def test_crossover_closed_loop_is_that_of_the_nonlinear_flight(
    gff14: Aircraft, trim_40mps: TrimResult
) -> None:
    """The crossover pilot's whole loop (its delay line, the outer regulator) as predicted:
    the central-difference eigenvalues of one sample of the real loop, compared in the z plane
    (the delay line's poles sit at z = 0)."""
    design = design_pilot(gff14, trim_40mps, Pilot(kind=CROSSOVER))
    m = design.closed_loop.shape[0]
    assert m == 5 + 2 + 10  # the airframe, two integrators, 0.2 s of 20 ms samples
    steps = np.full(m, 1e-6)
    jacobian = np.empty((m, m))
    for j in range(m):
        e = np.zeros(m)
        e[j] = steps[j]
        up = one_period(gff14, trim_40mps, design, e)
        down = one_period(gff14, trim_40mps, design, -e)
        jacobian[:, j] = (up - down) / (2 * steps[j])
    np.testing.assert_allclose(jacobian, design.closed_loop, rtol=0, atol=1e-6)
    measured = np.linalg.eigvals(jacobian)
    predicted = np.linalg.eigvals(design.closed_loop)
    for z in predicted[np.abs(predicted) > 0.5]:  # the airframe's and the loops' poles
        assert np.min(np.abs(measured - z)) < 1e-6, z


def test_a_crossover_pilot_without_elevator_power_is_no_solution(
    gff14: Aircraft, trim_40mps: TrimResult
) -> None:
    from gffsim.errors import NoSolutionError

    limp = dataclasses.replace(gff14, aero=dataclasses.replace(gff14.aero, cm_delta_e_per_rad=0.0))
    with pytest.raises(NoSolutionError, match="the elevator does not move the pitch attitude"):
        design_pilot(limp, trim_40mps, Pilot(CROSSOVER))
