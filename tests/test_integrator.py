"""The RK4 loops: the grid, the compiled and plain-Python paths, numba's cache, and which
commands load numba at all."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from gffsim import _numba
from gffsim.aircraft.files import load_aircraft
from gffsim.dynamics.kernel import kernel_parameters
from gffsim.inputs import Sampled, doublet, three_two_one_one
from gffsim.integrator import fly_path, stage_commands, stage_times, step_grid
from gffsim.trim import trim

needs_numba = pytest.mark.skipif(not _numba.available(), reason="numba is not installed")


def test_the_grid_ends_a_step_on_every_edge_and_never_exceeds_the_step():
    edges = np.array([0.0, 1.0, 1.005, 2.5, 20.0])
    grid = step_grid(edges, 0.01)
    assert set(edges) <= set(grid)
    steps = np.diff(grid)
    assert steps.max() <= 0.01 * (1 + 1e-12) and steps.min() > 0
    # 100 + 1 + 150 + 1750 steps: each span in equal steps, as few as the limit allows
    assert steps.size == 100 + 1 + 150 + 1750


def test_stage_times_stay_inside_their_step():
    grid = step_grid(np.array([0.0, 1.0, 3.0]), 0.25)
    start, middle, before_end = stage_times(grid)
    np.testing.assert_array_equal(start, grid[:-1])
    np.testing.assert_allclose(middle, 0.5 * (grid[:-1] + grid[1:]), rtol=1e-15)
    assert np.all(before_end < grid[1:]) and np.all(before_end == np.nextafter(grid[1:], 0))


def test_a_grid_of_edges_no_longer_than_the_step_is_the_edges_themselves():
    # a logged input at the step rate: one step per sample interval, the samples as the grid
    edges = np.concatenate((np.arange(0.0, 5.0, 0.01), [5.0]))
    grid = step_grid(edges, 0.01)
    np.testing.assert_array_equal(grid, edges)
    # one span a little longer than the step is cut in two, as the general rule says
    grid = step_grid(np.array([0.0, 0.01, 0.025]), 0.01)
    np.testing.assert_allclose(grid, [0.0, 0.01, 0.0175, 0.025], rtol=0, atol=1e-15)


@pytest.mark.parametrize(
    "signal",
    [
        three_two_one_one(0.02, 1.0, 0.3),
        Sampled(np.arange(0.0, 3.0, 0.1), np.sin(np.arange(30.0)), "zoh"),
        Sampled(np.arange(0.0, 3.0, 0.1), np.sin(np.arange(30.0)), "linear"),
    ],
    ids=["3-2-1-1", "samples held", "samples interpolated"],
)
def test_the_stage_commands_are_the_signal_at_each_stage_time(signal):
    # a held signal is read once per step; the result must equal reading it at all three
    # stage times, since every breakpoint is a step end
    edges = np.union1d([0.0, 4.0], signal.breakpoints_s)
    grid = step_grid(edges, 0.0125)
    expected = np.column_stack([signal(times) for times in stage_times(grid)])
    np.testing.assert_array_equal(stage_commands(signal, grid), expected)


def _doublet_path(compiled: bool):
    aircraft = load_aircraft()
    t = trim(aircraft, 40.0, 100.0)
    signal = doublet(math.radians(1.0), 1.0, 0.5)
    grid = step_grid(np.array([0.0, 1.0, 1.5, 2.0, 10.0]), 0.01)
    commands = np.zeros((grid.size - 1, 3, 2))
    for k, times in enumerate(stage_times(grid)):
        commands[:, k, 0] = signal(times)
    return fly_path(
        kernel_parameters(aircraft)[0],
        np.concatenate((t.state, t.inputs, [0.0])),  # the servo and spool states unused
        t.inputs,
        grid,
        commands,
        None,
        0.0,
        5.0,
        compiled=compiled,
    )


@needs_numba
def test_the_compiled_loop_and_plain_python_agree():
    compiled_states, compiled_stages, steps, fired = _doublet_path(compiled=True)
    python_states, python_stages, python_steps, python_fired = _doublet_path(compiled=False)
    assert (steps, fired) == (python_steps, python_fired) == (1000, 0)
    np.testing.assert_allclose(compiled_states, python_states, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(compiled_stages, python_stages, rtol=1e-12, atol=1e-12)


def test_the_one_step_ring_keeps_the_last_steps_stages():
    # only the last step's stage derivatives are kept (written once, at the end): they are
    # those of the run that keeps every step, and the states are the same
    aircraft = load_aircraft()
    t = trim(aircraft, 40.0, 100.0)
    grid = step_grid(np.array([0.0, 1.0, 1.5, 2.0, 3.0]), 0.01)
    commands = np.zeros((grid.size - 1, 3, 2))
    commands[:, :, 0] = stage_commands(doublet(math.radians(1.0), 1.0, 0.5), grid)
    runs = [
        fly_path(
            kernel_parameters(aircraft)[0],
            np.concatenate((t.state, t.inputs, [0.0])),
            t.inputs,
            grid,
            commands,
            None,
            0.0,
            5.0,
            compiled=_numba.available(),
            every_stage=every_stage,
        )
        for every_stage in (True, False)
    ]
    (states, stages, steps, _), (ring_states, ring, ring_steps, _) = runs
    assert steps == ring_steps == 300 and stages.shape == (300, 4, 9) and ring.shape == (1, 4, 9)
    np.testing.assert_array_equal(ring_states, states)
    np.testing.assert_array_equal(ring[0], stages[-1])
    assert np.any(stages[-1] != stages[-2])  # a different step's would not do


_CACHE_PROBE = """
import json, math
import numpy as np
from gffsim import _numba
from gffsim.aircraft.files import load_aircraft
from gffsim.batch import simulate_batch
from gffsim.trim import trim
aircraft = load_aircraft()
simulate_batch(aircraft, trim(aircraft, 40.0, 100.0), 1.0)
loop = _numba.compiled(linear=True).batch_loop  # gff14 flies its derivatives
print(json.dumps({"hits": sum(loop.stats.cache_hits.values()),
                  "misses": sum(loop.stats.cache_misses.values())}))
"""


@needs_numba
def test_the_kernels_compile_once_per_machine(tmp_path):
    # numba's own counters: the first process compiles (a miss), the next loads (a hit)
    environment = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}

    def run() -> dict[str, int]:
        out = subprocess.run(
            [sys.executable, "-c", _CACHE_PROBE],
            capture_output=True,
            text=True,
            check=True,
            env=environment,
        )
        return json.loads(out.stdout.strip().splitlines()[-1])

    first, second = run(), run()
    assert first == {"hits": 0, "misses": 1}
    assert second == {"hits": 1, "misses": 0}
    # the cache entries carry the digest of the kernel sources (an edit is never served stale)
    names = {path.name for path in tmp_path.rglob("*.nbi")}
    assert any(name.startswith("integrator.batch_loop_") for name in names), names


def test_a_command_that_does_not_simulate_never_imports_numba():
    code = (
        "import sys\n"
        "from gffsim.cli import main\n"
        "main(['trim', '--airspeed', '40'])\n"
        "print('numba' in sys.modules, file=sys.stderr)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stderr.strip().splitlines()[-1] == "False"


def _piloted_path(compiled: bool, gain_per_m: float):
    """A doublet flown by path_loop with a pilot whose only gain is elevator on the altitude
    error, sampled every 7th step."""
    from gffsim.integrator import path_loop
    from gffsim.pilot import Pilot, design_pilot
    from gffsim.pilot.loop import loop_references

    aircraft = load_aircraft()
    t = trim(aircraft, 40.0, 100.0)
    design = design_pilot(aircraft, t, Pilot())
    p = kernel_parameters(aircraft)[0]
    z0 = np.concatenate((t.state, t.inputs, [0.0]))
    grid = step_grid(np.array([0.0, 0.5, 1.0, 1.5, 3.0]), 0.01)
    signal = doublet(math.radians(2.0), 0.5, 0.5)
    commands = np.zeros((grid.size - 1, 3, 2))
    for k, times in enumerate(stage_times(grid)):
        commands[:, k, 0] = signal(times)
    sample_step = np.arange(0, grid.size - 1, 7, dtype=np.int64)  # every 7th step start
    gains = np.zeros_like(design.gains)
    gains[0, 4] = gain_per_m  # u_e = -K h_error (pilot_command)
    states = np.empty((grid.size, 9))
    stages = np.empty((grid.size - 1, 4, 9))
    pilot_out = np.full((sample_step.size, 2), np.nan)
    arguments = (p, z0, np.array(t.inputs), grid, commands, np.empty((0, 2)), False)
    arguments += ((False, False, False), -1e9, 1.0, states, stages)
    references = loop_references(design)
    loops = (
        sample_step, np.zeros_like(sample_step), False, gains, design.outer, references, 0,
        np.zeros(gains.shape[1]), pilot_out,
    )  # fmt: skip
    loop = _numba.for_parameters(p).path_loop if compiled else path_loop
    with np.errstate(all="ignore"):
        flown, fired = loop(*arguments, loops)
    assert (flown, fired) == (grid.size - 1, 0)
    return grid, commands, states, pilot_out, sample_step, references


@pytest.mark.parametrize("compiled", [pytest.param(True, marks=needs_numba), False])
def test_the_pilot_in_the_engines_loop_reads_the_state_at_its_samples_and_holds(compiled):
    # by hand: the hold's elevator at a sample is -K (h - h_ref) of the state at that step's
    # start (pilot_command, no limits reached); and flying those held increments as plain
    # commands, without a pilot, must give the same flight (a zero-order hold from the sample)
    gain = -0.005  # rad/m, the sign of the design's altitude gain (a climb pitches down)
    grid, commands, states, pilot_out, sample_step, references = _piloted_path(compiled, gain)
    np.testing.assert_allclose(
        pilot_out[:, 0], -gain * (states[sample_step, 4] - references[2]), rtol=1e-12, atol=0
    )
    assert np.all(pilot_out[:, 1] == 0.0) and np.abs(pilot_out[:, 0]).max() > 1e-4
    held = np.repeat(pilot_out, np.diff(np.append(sample_step, grid.size - 1)), axis=0)
    commands_with_pilot = commands + held[:, None, :]
    aircraft = load_aircraft()
    t = trim(aircraft, 40.0, 100.0)
    states_replayed, _, _, _ = fly_path(
        kernel_parameters(aircraft)[0],
        np.concatenate((t.state, t.inputs, [0.0])),
        np.array(t.inputs),
        grid,
        commands_with_pilot,
        None,
        -1e9,
        1.0,
        compiled=compiled,
    )
    np.testing.assert_allclose(states_replayed, states, rtol=1e-12, atol=1e-12)
