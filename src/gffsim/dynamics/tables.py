"""Tabulated aerodynamic coefficients in kernel form: packed knots, PCHIP slopes, evaluation.

An :class:`~gffsim.aircraft.model.AeroTables` is packed once into a flat block of numbers that
rides at the end of the kernel's parameter row (:func:`gffsim.dynamics.kernel.kernel_parameters`),
so the compiled integrator flies tables with no change to its signatures. Between the alpha knots
each coefficient is the cubic Hermite polynomial through the knot values with the slopes of the
monotone piecewise cubic interpolant (PCHIP: Fritsch & Carlson, SIAM J. Numer. Anal. 17, 1980;
the slopes are those of :class:`scipy.interpolate.PchipInterpolator`); between elevator columns
of C_m(alpha, delta_e) it is linear. Past the end knots the end cubics continue (the integrator
stops a run at the tables' alpha range, its range of validity).

Block layout, from its first entry: the number of alpha knots K (0: no tables), the number of
elevator knots J, four flags (lift, drag, moment, moment with elevator: 1 when tabulated), then
the K alpha knots [rad], C_L and its slopes, C_D and its slopes, C_m and its slopes (K each,
zeros when absent), the J elevator knots [rad], and C_m(alpha, delta_e) and its alpha slopes
(K J each, alpha-major).

:func:`tabulated` evaluates them: NumPy runs it over arrays of points, numba compiles the same
source for one point, so the two paths give the same numbers.
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from gffsim.aircraft.model import AeroTables

__all__ = ["HEADER", "hermite", "pack", "pchip_slopes", "steepest", "tabulated"]

HEADER = 6
"""Entries before the knots: K, J and the four flags."""
_LIFT, _DRAG, _MOMENT, _MOMENT_ELEVATOR = 2, 3, 4, 5


def pchip_slopes(x: Any, y: Any) -> NDArray[np.float64]:
    """Slopes dy/dx at the knots of the monotone piecewise cubic interpolant (PCHIP).

    Parameters
    ----------
    x
        Knots, strictly increasing, at least 2.
    y
        Values at the knots, shape ``(len(x),)`` or ``(len(x), m)`` (one column per curve).

    Returns
    -------
    numpy.ndarray
        The slopes, the shape of ``y`` [unit of y per unit of x].
    """
    from scipy.interpolate import PchipInterpolator

    x = np.asarray(x, dtype=float)
    return np.asarray(PchipInterpolator(x, np.asarray(y, dtype=float)).derivative()(x), float)


def pack(tables: AeroTables | None) -> NDArray[np.float64]:
    """The kernel block of some tables (see the module documentation).

    Parameters
    ----------
    tables
        The tables, or None for a linear-derivative aircraft (a block that says so).

    Returns
    -------
    numpy.ndarray
        The block, 1-D.
    """
    return np.array(_packed(tables))


@lru_cache(maxsize=64)
def _packed(tables: AeroTables | None) -> tuple[float, ...]:
    if tables is None:
        return (0.0,) * HEADER
    alpha = np.asarray(tables.alpha_rad, dtype=float)
    count = alpha.size
    columns = []
    for values in (tables.lift, tables.drag, tables.pitching_moment):
        if values is None:
            columns += [np.zeros(count), np.zeros(count)]
        else:
            columns += [np.asarray(values, dtype=float), pchip_slopes(alpha, values)]
    elevator = np.zeros(0) if tables.elevator_rad is None else np.asarray(tables.elevator_rad)
    grid = tables.pitching_moment_elevator
    surface = np.zeros((0,)) if grid is None else np.asarray(grid, dtype=float)
    surface_slopes = np.zeros((0,)) if grid is None else pchip_slopes(alpha, surface)
    flags = [float(v is not None) for v in (tables.lift, tables.drag, tables.pitching_moment, grid)]
    block = np.concatenate(
        [
            [float(count), float(elevator.size), *flags],
            alpha,
            *columns,
            elevator,
            surface.ravel(),
            surface_slopes.ravel(),
        ]
    )
    return tuple(float(v) for v in block)


def hermite(x0: Any, x1: Any, y0: Any, y1: Any, m0: Any, m1: Any, x: Any) -> Any:
    """The cubic Hermite polynomial on [x0, x1] with end values y and slopes m, at ``x``.

    Parameters
    ----------
    x0, x1
        Interval ends.
    y0, y1
        Values at the ends.
    m0, m1
        Slopes dy/dx at the ends.
    x
        Where to evaluate (floats or arrays that broadcast).

    Returns
    -------
    float or numpy.ndarray
        y(x) = h00 y0 + h10 h m0 + h01 y1 + h11 h m1 with t = (x - x0) / h, h = x1 - x0.
    """
    h = x1 - x0
    t = (x - x0) / h
    s = 1.0 - t
    return (
        (1.0 + 2.0 * t) * s * s * y0
        + t * s * s * h * m0
        + t * t * (3.0 - 2.0 * t) * y1
        - (t * t * s * h * m1)
    )


def _interval(knots: Any, count: int, x: Any) -> Any:
    """The interval index of ``x`` among ``count`` knots, the end intervals extended."""
    return np.minimum(np.maximum(np.searchsorted(knots, x, side="right") - 1, 0), count - 2)


def _curve(
    block: Any, values: int, slopes: int, stride: int, k: Any, x0: Any, x1: Any, x: Any
) -> Any:
    """One tabulated curve's cubic on interval ``k``: its knot values from entry ``values``,
    its slopes from ``slopes``, a knot every ``stride`` entries."""
    return hermite(
        x0,
        x1,
        block[values + k * stride],
        block[values + (k + 1) * stride],
        block[slopes + k * stride],
        block[slopes + (k + 1) * stride],
        x,
    )


def tabulated(block: Any, alpha_rad: Any, elevator_rad: Any) -> Any:
    """The tabulated coefficients at ``alpha_rad`` and ``elevator_rad``.

    The same source serves NumPy (arrays of points) and numba (one point, compiled).

    Parameters
    ----------
    block
        A block of :func:`pack` with K > 0, 1-D.
    alpha_rad, elevator_rad
        Angle of attack and elevator deflection [rad] (floats or arrays that broadcast).

    Returns
    -------
    tuple
        Flags and values: (has C_L, C_L, has C_D, C_D, has C_m, C_m), each value [-], where C_m
        includes the elevator when C_m(alpha, delta_e) is tabulated (flag 2) and not otherwise
        (flag 1). Values of absent tables are zeros.
    """
    count, columns = int(block[0]), int(block[1])
    b = HEADER
    k = _interval(block[b : b + count], count, alpha_rad)
    x0, x1 = block[b + k], block[b + k + 1]
    s = b + count
    cl = _curve(block, s, s + count, 1, k, x0, x1, alpha_rad)
    s += 2 * count
    cd = _curve(block, s, s + count, 1, k, x0, x1, alpha_rad)
    s += 2 * count
    cm = _curve(block, s, s + count, 1, k, x0, x1, alpha_rad)
    moment_flag = block[_MOMENT]
    if block[_MOMENT_ELEVATOR] > 0:
        e = b + 7 * count
        i = _interval(block[e : e + columns], columns, elevator_rad)
        e0, e1 = block[e + i], block[e + i + 1]
        v = e + columns
        d = v + count * columns
        low = _curve(block, v + i, d + i, columns, k, x0, x1, alpha_rad)
        high = _curve(block, v + i + 1, d + i + 1, columns, k, x0, x1, alpha_rad)
        cm = low + (elevator_rad - e0) / (e1 - e0) * (high - low)
        moment_flag = 2.0
    return block[_LIFT], cl, block[_DRAG], cd, moment_flag, cm


_TABLE_SAMPLES_PER_INTERVAL = 8  # alphas per knot interval where the table slopes are sampled


def steepest(block: NDArray[np.float64]) -> tuple[float | None, float | None, float | None]:
    """max |dC_L/dalpha|, max |C_D| and max |dC_m/dalpha| of a table block (None: not tabulated).

    The integrators cap their fixed step with these (the fastest airframe time constant).

    The slopes are central differences of :data:`gffsim.aero.SLOPE_STEP_RAD` of the kernel's
    own interpolants (:func:`gffsim.dynamics.tables.tabulated`), at the knots and
    :data:`_TABLE_SAMPLES_PER_INTERVAL` points between each pair; C_m(alpha, delta_e) at every
    elevator knot.

    Parameters
    ----------
    block
        A block of :func:`pack` with K > 0.

    Returns
    -------
    tuple
        The steepest lift slope [1/rad], the largest drag coefficient [-] and the steepest moment
        slope [1/rad]; None for a coefficient that is not tabulated.
    """
    from gffsim.aero import SLOPE_STEP_RAD

    count, columns = int(block[0]), int(block[1])
    knots = block[HEADER : HEADER + count]
    fractions = np.arange(_TABLE_SAMPLES_PER_INTERVAL) / _TABLE_SAMPLES_PER_INTERVAL
    between = knots[:-1, None] + np.diff(knots)[:, None] * fractions[None, :]
    fine = np.append(between.ravel(), knots[-1])
    elevator = block[HEADER + 7 * count : HEADER + 7 * count + columns] if columns else [0.0]
    alpha = fine[:, None]
    e = np.asarray(elevator, dtype=float)[None, :]
    h = SLOPE_STEP_RAD
    up, down, here = (tabulated(block, alpha + s, e) for s in (h, -h, 0.0))
    lift = float(np.max(np.abs(up[1] - down[1]))) / (2 * h) if up[0] else None
    drag = float(np.max(np.abs(here[3]))) if here[2] else None
    moment = float(np.max(np.abs(up[5] - down[5]))) / (2 * h) if up[4] else None
    return lift, drag, moment
