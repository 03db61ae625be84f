"""Fixed-step RK4 over one aircraft or a batch: the loops that numba compiles.

Two loops, each in the form numba compiles (:mod:`gffsim._numba`) and plain Python runs:

- :func:`path_loop` flies one aircraft and keeps every step (states and stage derivatives, for
  the continuous extension of :func:`gffsim.simulate.simulate`);
- :func:`batch_loop` flies N aircraft, in parallel over aircraft, and keeps per aircraft only
  streaming reductions (peak and minimum of every output of
  :func:`gffsim.dynamics.kernel.observe`), the final state, the stop code and time, and a full
  history for the aircraft that ask for one.

Both fly a pilot in the loop when given one (their ``pilot`` argument; the pilot's law is
:func:`gffsim.pilot.loop.pilot_command`): one copy of the loop logic, fixed controls or piloted.
numba compiles the case without a pilot (``pilot`` None) without the pilot's code, so the
fixed-controls loop is as quick as if the pilot did not exist.

:func:`batch_loop_numpy` is the NumPy path of :func:`batch_loop`: the same kernel functions over
arrays of aircraft, for machines without numba. It gives the same numbers to rounding.

Inputs on the grid
------------------
``commands`` has shape ``(Nc, n, 3, 2)``: for each step, the elevator [rad] and thrust [N]
increments over the aircraft's base inputs (``base``, shape ``(N, 2)``) at its start, its
middle and just before its end (for a held input, three equal values), shared by all aircraft
(Nc = 1) or one set per aircraft. ``wind`` has shape ``(Nw, 2 n + 1, 2)``: the
air-mass velocity along body x and z [m/s] at every step end and middle, or ``(Nw, 0, 2)`` for
still air.

A stop limit (:data:`gffsim.dynamics.kernel.STOP_REASONS`) is checked at every step end. The
batch loop then stops that aircraft; its stop time is where the margin, linear between the
step's ends, reaches zero. (simulate refines it on the continuous extension.)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gffsim.dynamics.kernel import (
    OUTPUT_NAMES,
    P_MASS,
    STOP_REASONS,
    VEHICLE_STATES,
    applied,
    flow,
    limit_margins,
    local_density,
    observe,
    observe_from_loads,
    rk4_step,
    rk4_step_from,
    vehicle_rates_loads,
)
from gffsim.pilot.loop import pilot_command

__all__ = [
    "DIVERGED",
    "SERVO_STEP_LAGS",
    "batch_loop",
    "batch_loop_numpy",
    "fly_path",
    "path_loop",
    "stage_commands",
    "stage_times",
    "step_grid",
]

prange = range  # numba.prange in the compiled copy (gffsim._numba)

SERVO_STEP_LAGS = 0.02
"""With a servo, fixed steps of at most this many of its lags: its rate and position limits are
corners in the equations that longer steps round (see gffsim.simulate._fixed_step_limit)."""

DIVERGED = len(STOP_REASONS)
"""Stop code of a run whose state became infinite or NaN."""
_OUTPUTS = len(OUTPUT_NAMES)
_STATES = VEHICLE_STATES
_LIMITS = len(STOP_REASONS) - 1
_BISECTIONS = 40


def step_grid(edges_s: NDArray[np.float64], max_step_s: float) -> NDArray[np.float64]:
    """Step ends: each span between consecutive ``edges_s`` cut into equal steps of at most
    ``max_step_s`` [s], so that every edge (an input switch) is a step end.

    Parameters
    ----------
    edges_s
        Increasing times [s], the first 0 and the last the duration.
    max_step_s
        Longest step [s], positive.

    Returns
    -------
    numpy.ndarray
        The grid [s], shape ``(n + 1,)``.
    """
    edges = np.asarray(edges_s, dtype=float)
    spans = np.maximum(np.ceil(np.diff(edges) / max_step_s * (1 - 1e-12)), 1).astype(np.int64)
    if np.all(spans == 1):  # every span one step (a logged input at the step rate)
        return edges.copy()
    span = np.repeat(np.arange(spans.size), spans)
    first = np.cumsum(spans) - spans  # index of each span's first step
    within = np.arange(span.size) - first[span]
    starts = edges[span] + within * (np.diff(edges) / spans)[span]
    return np.concatenate((starts, edges[-1:]))


def stage_times(
    grid_s: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Where each step evaluates its inputs: start, middle, and the float before its end [s].

    An input is never read at a step's end, which may be the next switch: a held input so
    keeps the step's own value in all four stages.

    Parameters
    ----------
    grid_s
        Step ends [s], shape ``(n + 1,)``.

    Returns
    -------
    tuple
        Three arrays of shape ``(n,)`` [s].
    """
    starts, ends = grid_s[:-1], grid_s[1:]
    before_end = np.nextafter(ends, -np.inf)
    return starts, np.minimum(starts + 0.5 * (ends - starts), before_end), before_end


def stage_commands(
    signal: Any, grid_s: NDArray[np.float64], out: NDArray[np.float64] | None = None
) -> NDArray[np.float64]:
    """A signal at each step's three input stages (:func:`stage_times`), shape ``(n, 3)``.

    A signal that is held between its breakpoints (a :class:`~gffsim.inputs.PiecewiseConstant`,
    a zero-order-hold :class:`~gffsim.inputs.Sampled`) is read once per step, at its start:
    the grid has every breakpoint as a step end, so the step's other stages see the same value.
    Any other signal is read at all three stage times.

    Parameters
    ----------
    signal
        The input, a callable of time [s] (:mod:`gffsim.inputs`).
    grid_s
        Step ends [s], shape ``(n + 1,)``, with every breakpoint of ``signal`` inside the
        grid's span among them.
    out
        An array of shape ``(n, 3)`` to fill (a view of a larger one), or None for a new one.

    Returns
    -------
    numpy.ndarray
        Shape ``(n, 3)``, in the signal's unit (``out`` when given).
    """
    if out is None:
        out = np.empty((grid_s.size - 1, 3))
    if getattr(signal, "held", False):
        out[:] = signal(grid_s[:-1])[:, None]
    else:
        for stage, times in enumerate(stage_times(grid_s)):
            out[:, stage] = signal(times)
    return out


def _extremes(high: Any, low: Any, y: Any) -> Any:
    """Element-wise running peak and minimum of two 12-tuples of outputs (unrolled for numba)."""
    return (
        max(high[0], y[0]),
        max(high[1], y[1]),
        max(high[2], y[2]),
        max(high[3], y[3]),
        max(high[4], y[4]),
        max(high[5], y[5]),
        max(high[6], y[6]),
        max(high[7], y[7]),
        max(high[8], y[8]),
        max(high[9], y[9]),
        max(high[10], y[10]),
        max(high[11], y[11]),
    ), (
        min(low[0], y[0]),
        min(low[1], y[1]),
        min(low[2], y[2]),
        min(low[3], y[3]),
        min(low[4], y[4]),
        min(low[5], y[5]),
        min(low[6], y[6]),
        min(low[7], y[7]),
        min(low[8], y[8]),
        min(low[9], y[9]),
        min(low[10], y[10]),
        min(low[11], y[11]),
    )


def _between(a: Any, b: Any, share: Any) -> Any:
    """a + share (b - a), element by element, for nine-element tuples."""
    return (
        a[0] + share * (b[0] - a[0]),
        a[1] + share * (b[1] - a[1]),
        a[2] + share * (b[2] - a[2]),
        a[3] + share * (b[3] - a[3]),
        a[4] + share * (b[4] - a[4]),
        a[5] + share * (b[5] - a[5]),
        a[6] + share * (b[6] - a[6]),
        a[7] + share * (b[7] - a[7]),
        a[8] + share * (b[8] - a[8]),
    )


def _between3(a: Any, b: Any, share: Any) -> Any:
    """a + share (b - a)."""
    return a + share * (b - a)


def _along(z: Any, k1: Any, k2: Any, k3: Any, k4: Any, step: Any, share: Any) -> Any:
    """The state at ``share`` of an RK4 step, by its third-order continuous extension.

    x(t_k + s h) = x_k + h (b1 k1 + b2 (k2 + k3) + b4 k4), b1 = s - 3 s^2 / 2 + 2 s^3 / 3,
    b2 = s^2 - 2 s^3 / 3, b4 = -s^2 / 2 + 2 s^3 / 3 (Hairer, Norsett & Wanner, Solving ODEs I,
    section II.6); the step's own end at s = 1.
    """
    s2 = share * share
    s3 = s2 * share
    b1 = step * (share - 1.5 * s2 + 2.0 / 3.0 * s3)
    b2 = step * (s2 - 2.0 / 3.0 * s3)
    b4 = step * (-0.5 * s2 + 2.0 / 3.0 * s3)
    return (
        z[0] + b1 * k1[0] + b2 * (k2[0] + k3[0]) + b4 * k4[0],
        z[1] + b1 * k1[1] + b2 * (k2[1] + k3[1]) + b4 * k4[1],
        z[2] + b1 * k1[2] + b2 * (k2[2] + k3[2]) + b4 * k4[2],
        z[3] + b1 * k1[3] + b2 * (k2[3] + k3[3]) + b4 * k4[3],
        z[4] + b1 * k1[4] + b2 * (k2[4] + k3[4]) + b4 * k4[4],
        z[5] + b1 * k1[5] + b2 * (k2[5] + k3[5]) + b4 * k4[5],
        z[6] + b1 * k1[6] + b2 * (k2[6] + k3[6]) + b4 * k4[6],
        z[7] + b1 * k1[7] + b2 * (k2[7] + k3[7]) + b4 * k4[7],
        z[8] + b1 * k1[8] + b2 * (k2[8] + k3[8]) + b4 * k4[8],
    )


def _margin_along(
    limit: Any,
    z: Any,
    stages: Any,
    step: Any,
    share: Any,
    gusts: Any,
    windy: bool,
    ground_m: float,
    min_airspeed_mps: float,
    burn: bool,
    p: Any,
) -> Any:
    """Margin ``limit`` of :func:`gffsim.dynamics.kernel.limit_margins` at ``share`` of a step,
    on the continuous extension, with the gusts linear over the step."""
    x = _along(z, stages[0], stages[1], stages[2], stages[3], step, share)
    gust_u = _between3(gusts[0], gusts[1], share)
    gust_w = _between3(gusts[2], gusts[3], share)
    margins = limit_margins(x, flow(x, gust_u, gust_w, windy), ground_m, min_airspeed_mps, burn, p)
    return margins[limit]


def _stop_share(
    limit: Any,
    z: Any,
    stages: Any,
    step: Any,
    gusts: Any,
    windy: bool,
    ground_m: float,
    min_airspeed_mps: float,
    burn: bool,
    p: Any,
) -> Any:
    """Where in a step margin ``limit`` reaches zero, as a share of the step: 40 bisections on
    the continuous extension (the margin is positive at the start, not at the end), to 1e-12 of
    a step. Floats or arrays."""
    low = 0.0 * step
    high = low + 1.0
    for _ in range(_BISECTIONS):
        middle = 0.5 * (low + high)
        positive = (
            _margin_along(
                limit, z, stages, step, middle, gusts, windy, ground_m, min_airspeed_mps, burn, p
            )
            > 0.0
        )
        low = positive * middle + (positive == 0) * low
        high = positive * high + (positive == 0) * middle
    return high


def path_loop(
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
    states: Any,
    stages: Any,
    pilot: Any = None,
) -> Any:
    """Fly one aircraft over the grid, keeping every step (compiled by numba).

    As in :func:`batch_loop`, each step's first stage is evaluated at the previous step's end
    with the inputs there (the same numbers as :func:`gffsim.dynamics.kernel.rk4_step`), from
    the flow its stop limits were checked with; a one-step ring of stages is written once, at
    the end.

    Parameters
    ----------
    p
        Parameters (:func:`gffsim.dynamics.kernel.kernel_parameters` row).
    z0
        Start vehicle state, shape ``(9,)`` (:data:`~gffsim.dynamics.kernel.VEHICLE_STATES`).
    base
        Base elevator [rad] and thrust [N] (or throttle [-] with an engine), shape ``(2,)``,
        to which ``commands`` add.
    grid
        Step ends [s], shape ``(n + 1,)``.
    commands, wind
        Inputs on the grid (module documentation), ``commands`` of shape ``(n, 3, 2)`` and
        ``wind`` of shape ``(2 n + 1, 2)`` or ``(0, 2)``.
    windy
        True when ``wind`` is given.
    vehicle
        ``(servo, engine, burn_fuel)``: the subsystems flown.
    ground_m, min_airspeed_mps
        Stop limits: ground altitude [m] and airspeed floor [m/s].
    states, stages
        Filled in: states ``(n + 1, 9)`` at the step ends, stage derivatives ``(n, 4, 9)``;
        or ``(1, 4, 9)`` to keep only the last step's (all a stop needs).
    pilot
        None to fly the inputs alone, or the pilot in the loop (:mod:`gffsim.pilot.loop`):
        ``(sample_step, frozen, crossover, gains, outer, references, delay, work, pilot_out)``
        as :func:`gffsim.pilot.loop.pilot_loop` takes them. At each of its samples (a step
        start) the pilot reads the state and its commands, held to the next sample, add to
        ``base`` and ``commands``; ``pilot_out`` gets them. (numba compiles the None case
        without the pilot's code.)

    Returns
    -------
    tuple
        ``(steps, fired)``: the number of steps flown, and a bit mask of the limits whose
        margin was not positive at the last step's end (bit j for STOP_REASONS[j + 1]), or -1
        if the state stopped being finite.
    """
    n = grid.shape[0] - 1
    servo, engine, burn = vehicle[0], vehicle[1], vehicle[2]
    z = (z0[0], z0[1], z0[2], z0[3], z0[4], z0[5], z0[6], z0[7], z0[8])
    for j in range(_STATES):
        states[0, j] = z0[j]
    if n == 0:
        return 0, 0
    gust_u = (0.0, 0.0, 0.0)
    gust_w = (0.0, 0.0, 0.0)
    if windy:
        gust_u = (wind[0, 0], 0.0, 0.0)
        gust_w = (wind[0, 1], 0.0, 0.0)
    density = local_density(z[4])
    # the elevator [rad] and power that the commands add to: the base, plus the pilot's
    # commands of its last sample when it flies
    held_e, held_p = base[0], base[1]
    sample = 0
    if pilot is not None:
        sample_step, frozen, pilot_out = pilot[0], pilot[1], pilot[8]
        pilot_e, pilot_p = 0.0, 0.0
        if sample_step.shape[0] > 0 and sample_step[0] == 0:
            pilot_e, pilot_p = pilot_command(
                z, grid[0], p, base, frozen[0], pilot[2], pilot[3], pilot[4], pilot[5],
                pilot[6], vehicle, pilot[7], pilot_e, pilot_p,
            )  # fmt: skip
            pilot_out[0, 0], pilot_out[0, 1] = pilot_e, pilot_p
            sample = 1
        held_e, held_p = base[0] + pilot_e, base[1] + pilot_p
    # each step's first stage is evaluated at the previous step's end, from the flow that the
    # stop limits were checked with there (one flow per step end, not two)
    k1 = vehicle_rates_loads(
        z,
        flow(z, gust_u[0], gust_w[0], windy),
        held_e + commands[0, 0, 0],
        held_p + commands[0, 0, 1],
        density[0],
        servo,
        engine,
        burn,
        p,
    )[0]
    s1, s2, s3, s4 = k1, k1, k1, k1
    every_step = stages.shape[0] == n  # else a one-step ring, written once, at the end
    flown, fired = n, 0
    for k in range(n):
        step = grid[k + 1] - grid[k]
        elevator = (
            held_e + commands[k, 0, 0],
            held_e + commands[k, 1, 0],
            held_e + commands[k, 2, 0],
        )
        power = (
            held_p + commands[k, 0, 1],
            held_p + commands[k, 1, 1],
            held_p + commands[k, 2, 1],
        )
        if windy:
            gust_u = (wind[2 * k, 0], wind[2 * k + 1, 0], wind[2 * k + 2, 0])
            gust_w = (wind[2 * k, 1], wind[2 * k + 1, 1], wind[2 * k + 2, 1])
        z, s1, s2, s3, s4 = rk4_step_from(
            z, k1, step, elevator, power, gust_u, gust_w, windy, vehicle, density, p
        )
        total = 0.0
        for j in range(_STATES):
            states[k + 1, j] = z[j]
            total += z[j]
        if every_step:
            for j in range(_STATES):
                stages[k, 0, j] = s1[j]
                stages[k, 1, j] = s2[j]
                stages[k, 2, j] = s3[j]
                stages[k, 3, j] = s4[j]
        if not math.isfinite(total):
            flown, fired = k + 1, -1
            break
        air = flow(z, gust_u[2], gust_w[2], windy)
        margins = limit_margins(z, air, ground_m, min_airspeed_mps, burn, p)
        for j in range(_LIMITS):
            if margins[j] <= 0.0:
                fired |= 1 << j
        if fired:
            flown = k + 1
            break
        density = local_density(z[4])
        if k + 1 < n:
            if pilot is not None:  # the next step's inputs, after the pilot's sample there
                if sample < sample_step.shape[0] and sample_step[sample] == k + 1:
                    pilot_e, pilot_p = pilot_command(
                        z, grid[k + 1], p, base, frozen[sample], pilot[2], pilot[3], pilot[4],
                        pilot[5], pilot[6], vehicle, pilot[7], pilot_e, pilot_p,
                    )  # fmt: skip
                    pilot_out[sample, 0], pilot_out[sample, 1] = pilot_e, pilot_p
                    sample += 1
                    held_e, held_p = base[0] + pilot_e, base[1] + pilot_p
            k1 = vehicle_rates_loads(
                z,
                air,
                held_e + commands[k + 1, 0, 0],
                held_p + commands[k + 1, 0, 1],
                density[0],
                servo,
                engine,
                burn,
                p,
            )[0]
    if not every_step:
        for j in range(_STATES):
            stages[0, 0, j] = s1[j]
            stages[0, 1, j] = s2[j]
            stages[0, 2, j] = s3[j]
            stages[0, 3, j] = s4[j]
    return flown, fired


def batch_loop(
    params: Any,
    z0: Any,
    base: Any,
    grid: Any,
    commands: Any,
    wind: Any,
    windy: bool,
    vehicle: Any,
    ground_m: float,
    min_airspeed_mps: float,
    slot: Any,
    every: int,
    reductions: Any,
    final: Any,
    stop_code: Any,
    stop_time: Any,
    histories: Any,
    pilot: Any = None,
) -> None:
    """Fly N aircraft over one grid, in parallel over aircraft (compiled by numba).

    Parameters
    ----------
    params
        Parameters, one row per aircraft (:func:`gffsim.dynamics.kernel.kernel_parameters`).
    z0
        Start vehicle states, shape ``(N, 9)``.
    base
        Base elevator [rad] and thrust [N] (or throttle [-]) of each aircraft, shape ``(N, 2)``.
    grid, commands, wind, windy, vehicle, ground_m, min_airspeed_mps
        As for :func:`path_loop`, with a leading axis of 1 or N on ``commands`` and ``wind``.
    slot
        Row of ``histories`` that each aircraft fills, or -1, shape ``(N,)``.
    every
        Keep every ``every``-th grid point in the histories.
    reductions
        Filled in, shape ``(N, 2 * 12)``: the peak of each output of
        :data:`~gffsim.dynamics.kernel.OUTPUT_NAMES`, then its minimum, up to the stop.
    final, stop_code, stop_time
        Filled in: last state ``(N, 9)``, stop code ``(N,)`` (0 completed, j for
        STOP_REASONS[j], :data:`DIVERGED`), stop time [s] ``(N,)``.
    histories
        Filled in where ``slot`` points, shape ``(K, n // every + 1, 12)`` (left as given after
        a stop).
    pilot
        None, or a pilot in the loop for each aircraft (as for :func:`path_loop`):
        ``(sample_step, frozen, crossover, gains, outer, references, delay, work)``, with
        ``gains`` and ``outer`` of shape ``(N, 2, m)``, ``references`` ``(N, 12)`` and
        ``work`` ``(N, m)``, one row per aircraft (:func:`gffsim.pilot.loop.pilot_loop`).
    """
    count = z0.shape[0]
    n = grid.shape[0] - 1
    command_sets = commands.shape[0]
    wind_sets = max(wind.shape[0], 1)
    servo, engine, burn = vehicle[0], vehicle[1], vehicle[2]
    for i in prange(count):
        p = params[i]
        c = i % command_sets  # 0 when all aircraft share one set
        w = i % wind_sets
        z = (
            z0[i, 0],
            z0[i, 1],
            z0[i, 2],
            z0[i, 3],
            z0[i, 4],
            z0[i, 5],
            z0[i, 6],
            z0[i, 7],
            z0[i, 8],
        )
        gust_u = (0.0, 0.0, 0.0)
        gust_w = (0.0, 0.0, 0.0)
        if windy:
            gust_u = (wind[w, 0, 0], 0.0, 0.0)
            gust_w = (wind[w, 0, 1], 0.0, 0.0)
        air = flow(z, gust_u[0], gust_w[0], windy)
        # the elevator [rad] and power that the commands add to: the base, plus the pilot's
        # commands of its last sample when it flies
        elevator_base, power_base = base[i, 0], base[i, 1]
        sample = 0
        if pilot is not None:  # this aircraft's pilot
            sample_step, frozen, crossover, delay = pilot[0], pilot[1], pilot[2], pilot[6]
            gains, outer, references, work = pilot[3][i], pilot[4][i], pilot[5][i], pilot[7][i]
            trim_i = base[i]
            pilot_e, pilot_p = 0.0, 0.0
            if sample_step.shape[0] > 0 and sample_step[0] == 0:
                pilot_e, pilot_p = pilot_command(
                    z, grid[0], p, trim_i, frozen[0], crossover, gains, outer, references,
                    delay, vehicle, work, pilot_e, pilot_p,
                )  # fmt: skip
                sample = 1
            elevator_base, power_base = base[i, 0] + pilot_e, base[i, 1] + pilot_p
        density = local_density(z[4])
        # the first stage of each step, evaluated at the previous step's end with that step's
        # inputs, gives the outputs there too (one evaluation, not two)
        k1, loads = vehicle_rates_loads(
            z,
            air,
            elevator_base + commands[c, 0, 0, 0],
            power_base + commands[c, 0, 0, 1],
            density[0],
            servo,
            engine,
            burn,
            p,
        )
        y = observe_from_loads(z, air, loads, p[P_MASS] - z[8], p)
        high = y
        low = y
        row = slot[i]
        if row >= 0:
            for j in range(_OUTPUTS):
                histories[row, 0, j] = y[j]
        code = 0
        t_stop = grid[n]
        for k in range(n):
            step = grid[k + 1] - grid[k]
            elevator = (
                elevator_base + commands[c, k, 0, 0],
                elevator_base + commands[c, k, 1, 0],
                elevator_base + commands[c, k, 2, 0],
            )
            power = (
                power_base + commands[c, k, 0, 1],
                power_base + commands[c, k, 1, 1],
                power_base + commands[c, k, 2, 1],
            )
            if windy:
                gust_u = (wind[w, 2 * k, 0], wind[w, 2 * k + 1, 0], wind[w, 2 * k + 2, 0])
                gust_w = (wind[w, 2 * k, 1], wind[w, 2 * k + 1, 1], wind[w, 2 * k + 2, 1])
            z_new, s1, s2, s3, s4 = rk4_step_from(
                z, k1, step, elevator, power, gust_u, gust_w, windy, vehicle, density, p
            )
            total = 0.0
            for j in range(_STATES):
                total += z_new[j]
            if not math.isfinite(total):
                code = DIVERGED
                t_stop = grid[k]
                break
            air = flow(z_new, gust_u[2], gust_w[2], windy)
            margins = limit_margins(z_new, air, ground_m, min_airspeed_mps, burn, p)
            stages = (s1, s2, s3, s4)
            gusts = (gust_u[0], gust_u[2], gust_w[0], gust_w[2])
            share = 1.0
            for j in range(_LIMITS):
                if margins[j] <= 0.0:  # where it crosses zero, on the continuous extension
                    share_j = _stop_share(
                        j, z, stages, step, gusts, windy, ground_m, min_airspeed_mps, burn, p
                    )
                    if code == 0 or share_j < share:
                        code = j + 1
                        share = share_j
            # the inputs at the step end: the next step's first (after a switch there, and
            # after the pilot's sample there)
            elevator_end, power_end = elevator[2], power[2]
            if code != 0:  # the flight ends inside the step: the state there
                t_stop = grid[k] + share * step
                z_new = _along(z, s1, s2, s3, s4, step, share)
                gust_at_stop = _between3(gust_u[0], gust_u[2], share)
                air = flow(z_new, gust_at_stop, _between3(gust_w[0], gust_w[2], share), windy)
            elif k + 1 < n:
                if pilot is not None:
                    if sample < sample_step.shape[0] and sample_step[sample] == k + 1:
                        pilot_e, pilot_p = pilot_command(
                            z_new, grid[k + 1], p, trim_i, frozen[sample], crossover, gains,
                            outer, references, delay, vehicle, work, pilot_e, pilot_p,
                        )  # fmt: skip
                        sample += 1
                        elevator_base = base[i, 0] + pilot_e
                        power_base = base[i, 1] + pilot_p
                elevator_end = elevator_base + commands[c, k + 1, 0, 0]
                power_end = power_base + commands[c, k + 1, 0, 1]
            z = z_new
            density = local_density(z[4])
            k1, loads = vehicle_rates_loads(
                z, air, elevator_end, power_end, density[0], servo, engine, burn, p
            )
            y = observe_from_loads(z, air, loads, p[P_MASS] - z[8], p)
            high, low = _extremes(high, low, y)
            if code != 0:
                break
            if row >= 0 and (k + 1) % every == 0:
                for j in range(_OUTPUTS):
                    histories[row, (k + 1) // every, j] = y[j]
        for j in range(_OUTPUTS):
            reductions[i, j] = high[j]
            reductions[i, _OUTPUTS + j] = low[j]
        for j in range(_STATES):
            final[i, j] = z[j]
        stop_code[i] = code
        stop_time[i] = t_stop


def batch_loop_numpy(
    params: Any,
    z0: Any,
    base: Any,
    grid: Any,
    commands: Any,
    wind: Any,
    windy: bool,
    vehicle: Any,
    ground_m: float,
    min_airspeed_mps: float,
    slot: Any,
    every: int,
    reductions: Any,
    final: Any,
    stop_code: Any,
    stop_time: Any,
    histories: Any,
    pilot: Any = None,
) -> None:
    """The NumPy path of :func:`batch_loop`: the same arguments, the same numbers.

    The loop runs over steps with arrays over aircraft; an aircraft that has stopped keeps its
    state, reductions and stop.

    Parameters
    ----------
    params, z0, base, grid, commands, wind, windy, vehicle, ground_m, min_airspeed_mps
        As for :func:`batch_loop`.
    slot, every
        As for :func:`batch_loop`.
    reductions, final, stop_code, stop_time, histories
        Filled in, as by :func:`batch_loop`.
    pilot
        None: this path flies no pilot (a piloted batch without numba runs
        :func:`batch_loop` itself as plain Python).
    """
    if pilot is not None:
        raise ValueError("batch_loop_numpy flies no pilot: use batch_loop")
    count = z0.shape[0]
    n = grid.shape[0] - 1
    p = params.T  # p[k] is the array of parameter k over the aircraft
    servo, engine, burn = (bool(v) for v in vehicle)

    def pick(array: NDArray[np.float64], *index: Any) -> Any:
        return array[(0, *index)] if array.shape[0] == 1 else array[(slice(None), *index)]

    def stacked(values: Any) -> NDArray[np.float64]:
        return np.stack(np.broadcast_arrays(*values))

    z = tuple(z0[:, j].copy() for j in range(_STATES))
    zero = np.zeros(count)
    gust_u0 = pick(wind, 0, 0) if windy else zero
    gust_w0 = pick(wind, 0, 1) if windy else zero
    air = flow(z, gust_u0, gust_w0, windy)
    elevator_base, power_base = base[:, 0], base[:, 1]
    density = local_density(z[4])
    acting = applied(
        z,
        elevator_base + pick(commands, 0, 0, 0),
        power_base + pick(commands, 0, 0, 1),
        servo,
        engine,
    )
    y = stacked(observe(z, air, acting[0], acting[1], p[P_MASS] - z[8], density[0], p))
    highest, lowest = y.copy(), y.copy()  # (12, N)
    rows = np.flatnonzero(slot >= 0)
    if rows.size:
        histories[slot[rows], 0, :] = y[:, rows].T
    code = np.zeros(count, dtype=np.int64)
    t_stop = np.full(count, grid[n])
    active = np.ones(count, dtype=bool)
    with np.errstate(all="ignore"):
        for k in range(n):
            if not active.any():
                break
            step = grid[k + 1] - grid[k]
            elevator = tuple(elevator_base + pick(commands, k, s, 0) for s in range(3))
            power = tuple(power_base + pick(commands, k, s, 1) for s in range(3))
            if windy:
                gust_u = tuple(pick(wind, 2 * k + s, 0) for s in range(3))
                gust_w = tuple(pick(wind, 2 * k + s, 1) for s in range(3))
            else:
                gust_u = gust_w = (0.0, 0.0, 0.0)
            z_new, s1, s2, s3, s4 = rk4_step(
                z, step, elevator, power, gust_u, gust_w, windy, (servo, engine, burn), density, p
            )
            finite = np.isfinite(sum(z_new))
            diverged = active & ~finite
            code[diverged], t_stop[diverged] = DIVERGED, grid[k]
            active &= finite
            air = flow(z_new, gust_u[2], gust_w[2], windy)
            margins = stacked(limit_margins(z_new, air, ground_m, min_airspeed_mps, burn, p))
            crossed = active & (margins <= 0.0)  # (5, N)
            stopping = crossed.any(axis=0)
            share = np.ones(count)
            if stopping.any():  # where each crosses zero, on the continuous extension
                for j in range(_LIMITS):
                    these = np.flatnonzero(crossed[j])
                    if not these.size:
                        continue

                    def part(value: Any, rows: NDArray[np.int64] = these) -> Any:
                        return value[rows] if np.ndim(value) else value

                    share_j = _stop_share(
                        j,
                        tuple(part(v) for v in z),
                        tuple(tuple(part(v) for v in stage) for stage in (s1, s2, s3, s4)),
                        step,
                        tuple(part(g) for g in (gust_u[0], gust_u[2], gust_w[0], gust_w[2])),
                        windy,
                        ground_m,
                        min_airspeed_mps,
                        burn,
                        params[these].T,
                    )
                    first_or_earlier = (code[these] == 0) | (share_j < share[these])
                    code[these[first_or_earlier]] = j + 1
                    share[these[first_or_earlier]] = share_j[first_or_earlier]
                t_stop[stopping] = grid[k] + share[stopping] * step
            # the inputs at the step end: the next step's first (after a switch there)
            if k + 1 < n:
                elevator_end = elevator_base + pick(commands, k + 1, 0, 0)
                power_end = power_base + pick(commands, k + 1, 0, 1)
            else:
                elevator_end, power_end = elevator[2], power[2]
            if stopping.any():  # those flights end inside the step: the state there
                z_new = tuple(
                    np.where(stopping, along, new)
                    for new, along in zip(
                        z_new, _along(z, s1, s2, s3, s4, step, share), strict=True
                    )
                )
                gusts = [
                    np.where(stopping, g[0] + share * (g[2] - g[0]), g[2]) for g in (gust_u, gust_w)
                ]
                air = flow(z_new, gusts[0], gusts[1], windy)
                elevator_end = np.where(stopping, elevator[2], elevator_end)
                power_end = np.where(stopping, power[2], power_end)
            z = tuple(np.where(active, new, old) for new, old in zip(z_new, z, strict=True))
            density = local_density(z[4])
            acting = applied(z, elevator_end, power_end, servo, engine)
            y = stacked(observe(z, air, acting[0], acting[1], p[P_MASS] - z[8], density[0], p))
            highest = np.where(active & (y > highest), y, highest)
            lowest = np.where(active & (y < lowest), y, lowest)
            active &= ~stopping
            if rows.size and (k + 1) % every == 0:
                keep = rows[active[rows]]
                histories[slot[keep], (k + 1) // every, :] = y[:, keep].T
    reductions[:, :_OUTPUTS] = highest.T
    reductions[:, _OUTPUTS:] = lowest.T
    final[:] = np.column_stack(z)
    stop_code[:] = code
    stop_time[:] = t_stop


def fly_path(
    p: NDArray[np.float64],
    z0: NDArray[np.float64],
    base: NDArray[np.float64],
    grid: NDArray[np.float64],
    commands: NDArray[np.float64],
    wind: NDArray[np.float64] | None,
    ground_m: float,
    min_airspeed_mps: float,
    *,
    compiled: bool,
    vehicle: tuple[bool, bool, bool] = (False, False, False),
    every_stage: bool = True,
) -> tuple[NDArray[np.float64], NDArray[np.float64], int, int]:
    """Fly one aircraft with :func:`path_loop`, compiled by numba or as plain Python.

    Parameters
    ----------
    p, z0, base, grid, commands, ground_m, min_airspeed_mps
        As for :func:`path_loop`.
    wind
        Gusts at the step ends and middles, shape ``(2 n + 1, 2)`` [m/s], or None.
    compiled
        Use the numba copy (:func:`gffsim._numba.compiled`).
    vehicle
        ``(servo, engine, burn_fuel)``: the subsystems flown.
    every_stage
        Keep the stage derivatives of every step (for output between step ends), or of the
        last step only (output on the step ends only: a tenth of the memory traffic).

    Returns
    -------
    tuple
        States ``(m + 1, 9)`` and stages ``(m, 4, 9)`` (or ``(1, 4, 9)``, the last step's) of
        the m steps flown, m, and the bit
        mask of the limits reached (-1 if the state stopped being finite).
    """
    steps = grid.size - 1
    states = np.empty((steps + 1, _STATES))
    stages = np.empty((steps if every_stage else min(steps, 1), 4, _STATES))
    windy = wind is not None
    wind_array = np.ascontiguousarray(wind) if wind is not None else np.empty((0, 2))
    arguments = (
        np.ascontiguousarray(p, dtype=float),
        np.ascontiguousarray(z0, dtype=float),
        np.ascontiguousarray(base, dtype=float),
        np.ascontiguousarray(grid, dtype=float),
        np.ascontiguousarray(commands, dtype=float),
        wind_array,
        windy,
        tuple(bool(v) for v in vehicle),
        float(ground_m),
        float(min_airspeed_mps),
        states,
        stages,
        None,
    )
    if compiled:
        from gffsim import _numba

        flown, fired = _numba.for_parameters(arguments[0]).path_loop(*arguments)
    else:
        with np.errstate(all="ignore"):
            flown, fired = path_loop(*arguments)
    if every_stage:
        stages = stages[:flown]
    elif flown > 0:  # the ring holds the step (flown - 1) % 1 = the last one
        stages = stages[:1]
    return states[: flown + 1], stages, int(flown), int(fired)
