"""The closed-loop flight: the pilot of :mod:`gffsim.pilot.design` in the engine's loop.

:func:`pilot_command` is the pilot's law at one sample, in the form numba compiles
(:mod:`gffsim._numba`) and plain Python runs. The engine's own loops fly it
(:func:`gffsim.integrator.path_loop` and :func:`gffsim.integrator.batch_loop` with their
``pilot`` argument): the kernel's RK4 steps over a grid whose step ends include every sample of
the pilot. At each sample the pilot reads the vehicle state (the true state: no sensor noise),
computes its commands and holds them until the next sample (zero-order hold).

Hands-off: while a sample is marked frozen (the manoeuvre's window), the pilot's commands stay
where they were at the window's start and its integrators (and its delay line) are held; the
manoeuvre adds to those commands. After the window the pilot takes the aircraft back from
where it is.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gffsim.dynamics.kernel import (
    P_ELEVATOR_MAX,
    P_ELEVATOR_MIN,
    P_THRUST_IDLE,
    P_THRUST_MAX,
    VEHICLE_STATES,
)

__all__ = [
    "fly_piloted",
    "hands_off_samples",
    "loop_references",
    "pilot_command",
    "pilot_loop",
]

_STATES = VEHICLE_STATES


def pilot_command(
    z: Any,
    time_s: float,
    p: Any,
    base: Any,
    frozen: Any,
    crossover: bool,
    gains: Any,
    outer: Any,
    references: Any,
    delay: int,
    vehicle: Any,
    work: Any,
    held_e: float,
    held_p: float,
) -> Any:
    """The pilot's commands at one sample, and its memory updated (compiled by numba).

    Parameters
    ----------
    z
        Vehicle state at the sample (nine entries).
    time_s
        Time of the sample [s] (the altitude reference rises with it on a climbing trim).
    p
        Kernel parameters of the aircraft (its elevator and thrust limits).
    base
        Trim elevator [rad] and power (throttle, or thrust [N]).
    frozen
        Nonzero while hands-off: the commands and the memory are held.
    crossover, gains, outer, references, delay, vehicle
        As for :func:`pilot_loop`.
    work
        The loop state (:func:`pilot_loop`), updated in place.
    held_e, held_p
        The commands of the previous sample: elevator [rad] and power increments.

    Returns
    -------
    tuple
        The elevator [rad] and power increments over ``base``, within the elevator limits
        (and, without an engine, within idle to maximum thrust).
    """
    m = work.shape[0]
    servo, engine = vehicle[0], vehicle[1]
    plant = 5 + servo + engine
    if frozen != 0:  # hands-off: the commands held, the memory too; the line holds the hand
        for j in range(plant + 2, m):
            work[j] = held_e
        return held_e, held_p
    # the loop state: deviations from the trim, then the pilot's memory; airspeed and altitude
    # errors beyond their limits count as at the limits (TECS's climb-rate and speed-rate
    # limits), and do not wind the integrators
    speed_error = z[0] - references[1]
    height_error = z[4] - (references[2] + references[11] * time_s)
    work[0] = min(max(speed_error, -references[9]), references[9])
    work[1] = z[1] - references[5]
    work[2] = z[2] - references[0]
    work[3] = z[3]
    work[4] = min(max(height_error, -references[8]), references[8])
    column = 5
    if servo:
        work[column] = z[6] - references[6]
        column += 1
    if engine:
        work[column] = z[7] - references[7]
    u_e = 0.0
    u_p = 0.0
    if not crossover:
        for j in range(m):
            u_e -= gains[0, j] * work[j]
            u_p -= gains[1, j] * work[j]
    else:
        target = 0.0
        for j in range(m):
            target -= outer[0, j] * work[j]
            u_p -= outer[1, j] * work[j]
        output = gains[0, 0] * (target - work[2]) + gains[0, 1] * work[3]
        if delay > 0:
            tail = plant + 2 + delay - 1
            u_e = work[tail]
            for j in range(tail, plant + 2, -1):
                work[j] = work[j - 1]
            work[plant + 2] = output
        else:
            u_e = output
    period = references[10]
    if work[4] == height_error:  # I_h, after the commands used it
        work[plant] += period * work[4]
    if work[0] == speed_error:  # I_V
        work[plant + 1] += period * work[0]
    low_p = -math.inf
    high_p = math.inf
    if not engine:  # thrust itself: between idle and maximum
        low_p = p[P_THRUST_IDLE] - base[1]
        high_p = p[P_THRUST_MAX] - base[1]
    elevator = min(max(u_e, p[P_ELEVATOR_MIN] - base[0]), p[P_ELEVATOR_MAX] - base[0])
    return elevator, min(max(u_p, low_p), high_p)


def pilot_loop(
    p: Any,
    z0: Any,
    base: Any,
    grid: Any,
    commands: Any,
    wind: Any,
    windy: bool,
    vehicle: Any,
    ground_m: float,
    min_airspeed_mps: float,
    sample_step: Any,
    frozen: Any,
    crossover: bool,
    gains: Any,
    outer: Any,
    references: Any,
    delay: int,
    work: Any,
    states: Any,
    stages: Any,
    pilot_out: Any,
) -> Any:
    """Fly one aircraft with the pilot over the grid, keeping every step (plain Python).

    :func:`gffsim.integrator.path_loop` with the pilot's arguments: the engine's own loop,
    which numba compiles (:func:`fly_piloted` calls the compiled copy).

    Parameters
    ----------
    p, z0, base, grid, commands, wind, windy, vehicle, ground_m, min_airspeed_mps
        As for :func:`gffsim.integrator.path_loop`; ``commands`` are the manoeuvre's
        increments, to which the pilot's add.
    sample_step
        The grid step at whose start each sample of the pilot is taken, increasing, shape
        ``(J,)``.
    frozen
        1 where the sample falls in the hands-off window, else 0, shape ``(J,)``.
    crossover
        True for the crossover pilot, False for the hold (:class:`~gffsim.pilot.PilotDesign`).
    gains, outer
        The design's gains, shape ``(2, m)`` each.
    references
        The design's references (:attr:`~gffsim.pilot.PilotDesign.references`), then the
        altitude [m] and airspeed [m/s] error limits, the sample period [s] and the trim's
        climb rate [m/s] (the altitude reference rises at it), shape ``(12,)``.
    delay
        The delay line's length in samples.
    work
        The loop state x, shape ``(m,)``: its entries from 5 + servo + engine on (the
        integrators and the delay line) are the pilot's memory, given at the start (zero
        from a trim) and left as they are at the end.
    states, stages
        Filled in as by :func:`gffsim.integrator.path_loop`.
    pilot_out
        Filled in: the pilot's elevator [rad] and power increments over ``base`` at each
        sample, shape ``(J, 2)``.

    Returns
    -------
    tuple
        ``(steps, fired)`` as :func:`gffsim.integrator.path_loop` returns.
    """
    from gffsim.integrator import path_loop

    pilot = (sample_step, frozen, crossover, gains, outer, references, delay, work, pilot_out)
    return path_loop(
        p, z0, base, grid, commands, wind, windy, vehicle, ground_m, min_airspeed_mps, states,
        stages, pilot,
    )  # fmt: skip


def loop_references(design: Any) -> NDArray[np.float64]:
    """The ``references`` of :func:`pilot_loop` for a design, shape ``(12,)``.

    Parameters
    ----------
    design
        The :class:`~gffsim.pilot.PilotDesign`.

    Returns
    -------
    numpy.ndarray
        Its references, error limits [m, m/s], sample period [s] and climb rate [m/s].
    """
    return np.array(
        (
            *design.references,
            design.altitude_error_limit_m,
            design.airspeed_error_limit_mps,
            design.period_s,
            design.climb_rate_mps,
        ),
        dtype=float,
    )


def hands_off_samples(
    signals: Sequence[Any], sample_times_s: NDArray[np.float64], hands_off_s: float
) -> NDArray[np.int64]:
    """1 at the pilot's samples inside the manoeuvre's window, else 0: from the first switch
    of the manoeuvre's signals to ``hands_off_s`` after the last.

    Parameters
    ----------
    signals
        The manoeuvre's inputs (:mod:`gffsim.inputs`); zero signals do not count.
    sample_times_s
        The pilot's sample times [s].
    hands_off_s
        How long the pilot stays hands-off after the last switch [s].

    Returns
    -------
    numpy.ndarray
        ``frozen`` of :func:`pilot_loop`, shape ``(J,)``.
    """
    switches = [float(t) for s in signals if not s.is_zero for t in s.breakpoints_s]
    if not switches:
        return np.zeros(sample_times_s.size, dtype=np.int64)
    start, end = min(switches), max(switches) + hands_off_s
    return ((sample_times_s >= start) & (sample_times_s < end)).astype(np.int64)


def fly_piloted(
    p: NDArray[np.float64],
    z0: NDArray[np.float64],
    base: NDArray[np.float64],
    grid: NDArray[np.float64],
    commands: NDArray[np.float64],
    wind: NDArray[np.float64] | None,
    limits: tuple[float, float],
    samples: tuple[NDArray[np.int64], NDArray[np.int64]],
    design: Any,
    *,
    compiled: bool,
    vehicle: tuple[bool, bool, bool],
    every_stage: bool = True,
) -> tuple[NDArray[np.float64], NDArray[np.float64], int, int, NDArray[np.float64]]:
    """Fly one aircraft with :func:`pilot_loop`, compiled by numba or as plain Python.

    Parameters
    ----------
    p, z0, base, grid, commands
        As for :func:`gffsim.integrator.fly_path`.
    wind
        Gusts at the step ends and middles, shape ``(2 n + 1, 2)`` [m/s], or None.
    limits
        Ground altitude [m] and airspeed floor [m/s].
    samples
        ``(sample_step, frozen)`` of :func:`pilot_loop`.
    design
        The :class:`~gffsim.pilot.PilotDesign`.
    compiled
        Use the numba copy.
    vehicle
        ``(servo, engine, burn_fuel)``.
    every_stage
        Keep every step's stage derivatives, or the last step's only.

    Returns
    -------
    tuple
        States, stages, steps flown, the stop bit mask (as
        :func:`gffsim.integrator.fly_path`), and the pilot's increments at each sample
        ``(J, 2)``.
    """
    steps = grid.size - 1
    states = np.empty((steps + 1, _STATES))
    stages = np.empty((steps if every_stage else min(steps, 1), 4, _STATES))
    sample_step, frozen = samples
    pilot_out = np.zeros((sample_step.size, 2))
    arguments = (
        np.ascontiguousarray(p, dtype=float),
        np.ascontiguousarray(z0, dtype=float),
        np.ascontiguousarray(base, dtype=float),
        np.ascontiguousarray(grid, dtype=float),
        np.ascontiguousarray(commands, dtype=float),
        np.ascontiguousarray(wind) if wind is not None else np.empty((0, 2)),
        wind is not None,
        tuple(bool(v) for v in vehicle),
        float(limits[0]),
        float(limits[1]),
        np.ascontiguousarray(sample_step, dtype=np.int64),
        np.ascontiguousarray(frozen, dtype=np.int64),
        design.pilot.kind == "crossover",
        np.ascontiguousarray(design.gains, dtype=float),
        np.ascontiguousarray(design.outer, dtype=float),
        loop_references(design),
        int(design.pilot.delay_samples),
        np.zeros(design.gains.shape[1]),
        states,
        stages,
        pilot_out,
    )
    if compiled:
        from gffsim import _numba

        flown, fired = _numba.for_parameters(arguments[0]).path_loop(
            *arguments[:10], states, stages, (*arguments[10:18], pilot_out)
        )
    else:
        with np.errstate(all="ignore"):
            flown, fired = pilot_loop(*arguments)
    if every_stage:
        stages = stages[:flown]
    elif flown > 0:
        stages = stages[:1]
    return states[: flown + 1], stages, int(flown), int(fired), pilot_out
