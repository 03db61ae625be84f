"""The piloted batch against the fixed-controls batch and against itself in plain Python.

A pilot with every gain zero commands nothing: its batch must then be
:func:`gffsim.batch.simulate_batch` (the same steps, gusts, stops and reductions), which
checks the whole loop around the pilot against the engine it copies. With the real gains, the
compiled loop (parallel over aircraft) must give the plain-Python loop's numbers.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from gffsim.aircraft import Aircraft
from gffsim.batch import simulate_batch
from gffsim.dynamics.kernel import kernel_parameters
from gffsim.errors import InputError
from gffsim.inputs import doublet
from gffsim.pilot import CROSSOVER, Pilot, design_pilot
from gffsim.pilot.batch import fly_batch_piloted
from gffsim.trim import TrimResult

COUNT = 3
ELEVATOR = doublet(math.radians(1.0), 1.0, 0.5)


def batch_inputs(aircraft: Aircraft, trim: TrimResult) -> tuple[np.ndarray, ...]:
    params = np.repeat(kernel_parameters(aircraft), COUNT, axis=0)
    return params, np.tile(trim.state, (COUNT, 1)), np.tile(trim.inputs, (COUNT, 1))


@pytest.mark.parametrize("hardware", [False, True], ids=["rigid", "servo-and-spool"])
def test_a_pilot_without_gains_flies_the_fixed_controls_batch(
    gff14: Aircraft, trim_40mps: TrimResult, hardware: bool
) -> None:
    design = design_pilot(gff14, trim_40mps, Pilot(), engine=hardware, servo=hardware)
    silent = dataclasses.replace(
        design, gains=np.zeros_like(design.gains), outer=np.zeros_like(design.outer)
    )
    seeds = np.arange(COUNT)
    held = fly_batch_piloted(
        *batch_inputs(gff14, trim_40mps),
        12.0,
        [silent] * COUNT,
        elevator=ELEVATOR,
        vehicle=(hardware, hardware, False),
        turbulence="moderate",
        seeds=seeds,
        histories=[1],
    )
    fixed = simulate_batch(
        gff14,
        [trim_40mps] * COUNT,
        12.0,
        elevator=ELEVATOR,
        engine=hardware,
        actuator=hardware,
        turbulence="moderate",
        seeds=seeds,
        histories=[1],
    )
    np.testing.assert_allclose(held.grid_s, fixed.grid_s, rtol=0, atol=1e-12)
    for name, values in fixed.reductions.items():
        np.testing.assert_allclose(held.reductions[name], values, rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(held.final_states, fixed.final_states, rtol=1e-11, atol=1e-10)
    np.testing.assert_allclose(held.histories, fixed.histories, rtol=1e-11, atol=1e-10)
    assert np.ptp(fixed.reductions["altitude_m_min"]) > 0.1  # the seeds' gusts differ


def test_compiled_pilot_batch_gives_the_numbers_of_the_python_loop(
    gff14: Aircraft, trim_40mps: TrimResult
) -> None:
    design = design_pilot(gff14, trim_40mps, Pilot(kind=CROSSOVER), engine=True, servo=True)
    arguments = (*batch_inputs(gff14, trim_40mps), 8.0, [design] * COUNT)
    options = {
        "elevator": ELEVATOR,
        "vehicle": (True, True, False),
        "turbulence": "light",
        "seeds": np.arange(COUNT),
        "histories": [0, 2],
    }
    fast = fly_batch_piloted(*arguments, compiled=True, **options)  # type: ignore[arg-type]
    slow = fly_batch_piloted(*arguments, compiled=False, **options)  # type: ignore[arg-type]
    np.testing.assert_allclose(fast.final_states, slow.final_states, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(fast.histories, slow.histories, rtol=1e-13, atol=1e-12)
    for name, values in slow.reductions.items():
        np.testing.assert_allclose(fast.reductions[name], values, rtol=1e-13, atol=1e-13)


def test_pilots_of_another_vehicle_are_refused(gff14: Aircraft, trim_40mps: TrimResult) -> None:
    design = design_pilot(gff14, trim_40mps, Pilot())
    with pytest.raises(InputError, match="one kind, rate and vehicle"):
        fly_batch_piloted(
            *batch_inputs(gff14, trim_40mps), 5.0, [design] * COUNT, vehicle=(True, True, False)
        )


@pytest.mark.parametrize(
    ("seeds", "words"),
    [(None, "needs a seed"), (np.arange(COUNT - 1), "2 entries for 3"), ([0.5, 1, 2], "whole")],
)
def test_the_piloted_batch_checks_its_seeds_as_the_fixed_controls_batch_does(
    gff14: Aircraft, trim_40mps: TrimResult, seeds: object, words: str
) -> None:
    design = design_pilot(gff14, trim_40mps, Pilot())
    with pytest.raises(InputError, match=words):
        fly_batch_piloted(
            *batch_inputs(gff14, trim_40mps),
            1.0,
            [design] * COUNT,
            turbulence="light",
            seeds=seeds,  # type: ignore[arg-type]
        )
