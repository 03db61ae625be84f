"""N aircraft, each held by its own pilot, through one manoeuvre: the Monte Carlo's engine.

:func:`fly_batch_piloted` is :func:`gffsim.batch.simulate_batch` with a pilot in the loop: the
same fixed-step RK4 kernel, stop limits, streaming reductions and histories
(:class:`gffsim.batch.BatchResult`), and the same turbulence of each aircraft's seed
(:func:`gffsim.turbulence.dryden_gusts`), so that a piloted Monte Carlo meets the gusts of the
fixed-controls one. Each aircraft has its own pilot, designed at its own trim
(:func:`gffsim.pilot.design_pilot`); the engine's loop (:func:`gffsim.integrator.batch_loop`
with its ``pilot``) runs in parallel over aircraft, compiled by numba, or as plain Python
without it (the same numbers).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from gffsim.batch import BatchResult, fly_on_grid, turbulence_seeds
from gffsim.dynamics.kernel import (
    P_SERVO_TAU,
    P_SPOOL_DOWN,
    P_SPOOL_UP,
    P_THRUST_IDLE,
    P_THRUST_MAX,
)
from gffsim.errors import InputError
from gffsim.inputs import PiecewiseConstant, Sampled, zero
from gffsim.integrator import SERVO_STEP_LAGS, batch_loop, stage_commands, step_grid
from gffsim.pilot.design import PilotDesign
from gffsim.pilot.loop import hands_off_samples, loop_references

__all__ = ["fly_batch_piloted"]

_SPOOL_STEP_SHARE = 0.25  # steps of at most a quarter of the spool's time constants


def fly_batch_piloted(
    params: NDArray[np.float64],
    states: NDArray[np.float64],
    base_inputs: NDArray[np.float64],
    duration_s: float,
    designs: Sequence[PilotDesign],
    *,
    elevator: PiecewiseConstant | Sampled | None = None,
    throttle: PiecewiseConstant | Sampled | None = None,
    vehicle: tuple[bool, bool, bool] = (False, False, False),
    turbulence: str | None = None,
    seeds: NDArray[np.int64] | None = None,
    turbulence_ramp_s: float = 5.0,
    step_s: float = 0.01,
    histories: Sequence[int] = (),
    history_every: int = 1,
    limits: tuple[float, float] = (5.0, 0.0),
    compiled: bool | None = None,
) -> BatchResult:
    """Fly N aircraft from their trims, each with its pilot (see the module documentation).

    Parameters
    ----------
    params
        Kernel parameters, one row per aircraft (:func:`gffsim.dynamics.kernel.
        kernel_parameters`).
    states
        Trim states, shape ``(N, 6)`` [SI, rad].
    base_inputs
        Trim elevator [rad] and thrust [N], shape ``(N, 2)``.
    duration_s
        Length of every flight [s].
    designs
        Each aircraft's pilot, designed at its trim; all of one kind, with the same servo and
        engine as ``vehicle``.
    elevator, throttle
        The manoeuvre: elevator [rad] and throttle [-] (thrust [N] without an engine)
        increments, shared; the pilots are hands-off over it.
    vehicle
        ``(servo, engine, burn_fuel)``.
    turbulence, seeds, turbulence_ramp_s
        Dryden intensity or None, each aircraft's seed, the ramp-in [s].
    step_s
        Longest step [s]; also at most 1/50 of the servo's lag and a quarter of the spool's
        time constants. Steps end on every sample of the pilots and every switch.
    histories
        The aircraft that keep full histories.
    history_every
        Keep every k-th grid point in them.
    limits
        Airspeed floor [m/s] and ground altitude [m].
    compiled
        Use the numba loop (default: when numba is installed).

    Returns
    -------
    gffsim.batch.BatchResult

    Raises
    ------
    InputError
        For designs that do not match each other or the vehicle.
    """
    from gffsim import _numba

    count = states.shape[0]
    if len(designs) != count or count == 0:
        raise InputError(f"{len(designs)} pilots for {count} aircraft")
    first = designs[0]
    for design in designs:
        if (design.pilot.kind, design.pilot.rate_hz, design.pilot.delay_samples) != (
            first.pilot.kind,
            first.pilot.rate_hz,
            first.pilot.delay_samples,
        ) or (design.servo, design.engine) != (vehicle[0], vehicle[1]):
            raise InputError("the pilots of a batch must be of one kind, rate and vehicle")
    servo, engine, _ = vehicle
    if servo:
        step_s = min(step_s, SERVO_STEP_LAGS * float(np.min(params[:, P_SERVO_TAU])))
    if engine:
        spool = np.minimum(params[:, P_SPOOL_UP], params[:, P_SPOOL_DOWN])
        step_s = min(step_s, _SPOOL_STEP_SHARE * float(np.min(spool)))
    elevator_signal = elevator if elevator is not None else zero()
    power_signal = throttle if throttle is not None else zero()
    pilot_times = first.sample_times(duration_s)
    switches = np.union1d(
        np.union1d(elevator_signal.breakpoints_s, power_signal.breakpoints_s), pilot_times
    )
    inner = switches[(switches > 0) & (switches < duration_s)]
    grid = step_grid(np.concatenate(([0.0], inner, [float(duration_s)])), step_s)
    steps = grid.size - 1
    commands = np.empty((1, steps, 3, 2))
    commands[0, :, :, 0] = stage_commands(elevator_signal, grid)
    commands[0, :, :, 1] = stage_commands(power_signal, grid)
    sample_step = np.searchsorted(grid, pilot_times - 1e-9 * first.period_s).astype(np.int64)
    frozen = hands_off_samples(
        (elevator_signal, power_signal), pilot_times, first.pilot.hands_off_s
    )

    z0 = np.column_stack((states, base_inputs, np.zeros(count)))
    base = np.array(base_inputs, dtype=float)
    if engine:
        idle, most = params[:, P_THRUST_IDLE], params[:, P_THRUST_MAX]
        base[:, 1] = (base[:, 1] - idle) / (most - idle)
    gains = np.ascontiguousarray(np.stack([d.gains for d in designs]))
    outer = np.ascontiguousarray(np.stack([d.outer for d in designs]))
    references = np.ascontiguousarray(np.stack([loop_references(d) for d in designs]))
    work = np.zeros((count, gains.shape[2]))

    rows = np.asarray(list(histories), dtype=np.int64)
    use_numba = _numba.available() if compiled is None else compiled
    loop = _numba.for_parameters(params).batch_loop if use_numba else batch_loop
    return fly_on_grid(
        loop,
        params,
        z0,
        base,
        grid,
        commands,
        (bool(vehicle[0]), bool(vehicle[1]), bool(vehicle[2])),
        (float(limits[0]), float(limits[1])),
        rows,
        int(history_every),
        (
            turbulence,
            None if turbulence is None else turbulence_seeds(seeds, count),
            turbulence_ramp_s,
        ),
        (
            sample_step,
            frozen,
            first.pilot.kind == "crossover",
            gains,
            outer,
            references,
            int(first.pilot.delay_samples),
            work,
        ),
    )
