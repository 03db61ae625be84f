"""The corrected wind-tunnel curves as an aircraft's aerodynamic tables and linear derivatives.

Pure and array-based (numpy only). :func:`average_by_alpha` turns the corrected points of
several runs into one curve with strictly increasing alpha (points whose alphas lie within
one bin width are averaged); :func:`tunnel_aero_model` adds the linear-range fits that the
model file keeps beside its tables: C_L0 and C_L_alpha (the recommended pooled fit), C_D0 and
the Oswald factor from the drag polar (COB-2021-1010 eq 17), and C_m0 and C_m_alpha from a
straight line of C_m against alpha (eq 19), each with its 95 % interval.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.windtunnel.liftcurve import LiftCurveAnalysis, fit_drag_polar, fit_line
from gffsim.windtunnel.reduction import ReducedData

__all__ = [
    "DEFAULT_ALPHA_BIN_RAD",
    "MAX_TABLE_POINTS",
    "MIN_TABLE_POINTS",
    "Estimate",
    "TunnelAeroModel",
    "average_by_alpha",
    "linear_range_mask",
    "tunnel_aero_model",
]

DEFAULT_ALPHA_BIN_RAD = math.radians(0.25)  # points within 0.25 deg are one table point
MIN_TABLE_POINTS = 4  # the model file's limits on an alpha table
MAX_TABLE_POINTS = 200


@dataclass(frozen=True)
class Estimate:
    """A fitted value with its 95 % confidence interval.

    Attributes
    ----------
    value
        The estimate [unit of the quantity].
    low, high
        Bounds of its 95 % confidence interval [same unit].
    """

    value: float
    low: float
    high: float


@dataclass(frozen=True)
class TunnelAeroModel:
    """Tables and linear-range derivatives for the aircraft model, from a reduced tunnel test.

    Attributes
    ----------
    alpha_rad
        Table knots: the mean corrected alpha of each bin, strictly increasing [rad].
    lift
        Mean corrected C_L of each bin [-].
    drag
        Mean corrected C_D of each bin [-], or None when the balance gives no drag.
    pitching_moment
        Mean corrected C_m of each bin about the test model's moment reference point [-], or
        None when the balance gives no pitching moment.
    points_per_alpha
        How many points were averaged into each knot.
    runs
        The runs tabulated and fitted (the recommended fit's: offset runs left out).
    bin_width_rad
        Points within this width of a bin's lowest alpha are averaged into it [rad].
    linear_points
        Points in the linear-range fits.
    cl0, cl_alpha_per_rad
        Lift at zero alpha [-] and lift-curve slope [1/rad], the recommended pooled fit.
    cd0
        Zero-lift drag of the polar C_D = C_D0 + k C_L^2 [-], or None without drag.
    induced_drag_factor
        k of that polar [-], or None.
    oswald_efficiency
        e = 1 / (pi A k) for the aspect ratio A given to :func:`tunnel_aero_model` [-], so
        that the aircraft flies the tunnel's k; None without drag. Its interval is that of k.
    cm0, cm_alpha_per_rad
        Intercept [-] and slope [1/rad] of C_m against alpha, or None without C_m.
    cl_max, alpha_cl_max_rad
        The largest tabulated C_L [-] and its knot [rad].
    stall_reached
        True when that maximum is an interior knot (the lift falls beyond it).
    """

    alpha_rad: NDArray[np.float64]
    lift: NDArray[np.float64]
    drag: NDArray[np.float64] | None
    pitching_moment: NDArray[np.float64] | None
    points_per_alpha: NDArray[np.int_]
    runs: tuple[str, ...]
    bin_width_rad: float
    linear_points: int
    cl0: Estimate
    cl_alpha_per_rad: Estimate
    cd0: Estimate | None
    induced_drag_factor: Estimate | None
    oswald_efficiency: Estimate | None
    cm0: Estimate | None
    cm_alpha_per_rad: Estimate | None
    cl_max: float
    alpha_cl_max_rad: float
    stall_reached: bool


def average_by_alpha(
    alpha_rad: ArrayLike,
    values: Mapping[str, ArrayLike],
    bin_width_rad: float = DEFAULT_ALPHA_BIN_RAD,
) -> tuple[NDArray[np.float64], dict[str, NDArray[np.float64]], NDArray[np.int_]]:
    """Average points of several runs (or repeats) that share an alpha into one curve.

    The points are sorted by alpha; a bin starts at the lowest point not yet binned and
    takes every point within ``bin_width_rad`` above it. Each bin gives the arithmetic mean of
    its points' alphas and values, so that the knots are strictly increasing (every point of
    a bin lies below every point of the next).

    Parameters
    ----------
    alpha_rad
        Corrected angles of attack of the points, shape (n,) [rad].
    values
        Coefficients of the same points by name, each shape (n,) [-].
    bin_width_rad
        Bin width [rad], above 0: less than the alpha step of a run, more than the spread of
        the runs' corrected alphas at one setting.

    Returns
    -------
    tuple
        The knots (m,) [rad], the mean of each value at the knots (name -> (m,)) [-], and the
        number of points in each bin (m,).
    """
    if not bin_width_rad > 0.0:
        raise ValueError(f"the alpha bin width must be above 0, got {bin_width_rad!r}")
    alpha = np.asarray(alpha_rad, dtype=float)
    order = np.argsort(alpha, kind="stable")
    sorted_alpha = alpha[order]
    label = np.empty(alpha.size, dtype=int)
    start, index = -np.inf, -1
    for i, a in enumerate(sorted_alpha):
        if a > start + bin_width_rad:
            start, index = a, index + 1
        label[i] = index
    counts = np.bincount(label)
    knots = np.bincount(label, weights=sorted_alpha) / counts
    means = {
        name: np.bincount(label, weights=np.asarray(v, dtype=float)[order]) / counts
        for name, v in values.items()
    }
    return knots, means, counts


def linear_range_mask(reduced: ReducedData, analysis: LiftCurveAnalysis) -> NDArray[np.bool_]:
    """The points of the recommended lift-curve fit: its runs, alpha in the linear range.

    Parameters
    ----------
    reduced
        The corrected data.
    analysis
        Its lift-curve analysis.

    Returns
    -------
    numpy.ndarray
        Boolean mask over the points of ``reduced``.
    """
    alpha = np.asarray(reduced.alpha_rad, dtype=float)
    runs = np.asarray(reduced.run).astype(str)
    # the same selection as analyse_lift_curves' recommended fit, polar and C_m fit
    common = alpha <= analysis.alpha_linear_max_rad + 1e-12
    return np.asarray(common & np.isin(runs, analysis.runs_in_recommended))


def _estimate(value: float, interval: ArrayLike) -> Estimate:
    low, high = np.asarray(interval, dtype=float)
    return Estimate(float(value), float(low), float(high))


def tunnel_aero_model(
    reduced: ReducedData,
    analysis: LiftCurveAnalysis,
    aspect_ratio: float,
    bin_width_rad: float = DEFAULT_ALPHA_BIN_RAD,
) -> TunnelAeroModel:
    """The tables (the whole alpha range, post-stall included) and linear-range fits.

    Tables: the recommended runs' corrected points averaged by :func:`average_by_alpha`.
    Fits over the linear range of the recommended fit (:func:`linear_range_mask`): the drag
    polar C_D = C_D0 + k C_L^2 by least squares in C_L^2 (eq 17), and C_m = C_m0 +
    C_m_alpha alpha by least squares (eq 19); ordinary t-based 95 % intervals.

    Parameters
    ----------
    reduced
        The corrected data (``measured`` says whether C_D and C_m come from the balance).
    analysis
        Its lift-curve analysis (the linear range and the runs kept).
    aspect_ratio
        Aspect ratio b^2/S of the aircraft the model is for [-], above 0: its Oswald factor
        is e = 1 / (pi A k), which keeps the tunnel's induced-drag factor k.
    bin_width_rad
        Bin width of the alpha averaging [rad], above 0.

    Returns
    -------
    TunnelAeroModel
        The tables and fits.
    """
    if not aspect_ratio > 0.0:
        raise ValueError(f"the aspect ratio must be above 0, got {aspect_ratio!r}")
    runs = np.asarray(reduced.run).astype(str)
    alpha = np.asarray(reduced.alpha_rad, dtype=float)
    kept = np.isin(runs, analysis.runs_in_recommended)
    has_drag = "CD" in reduced.measured
    has_moment = "Cm" in reduced.measured
    names = ["CL"] + (["CD"] if has_drag else []) + (["Cm"] if has_moment else [])
    coefficient = {n: np.asarray(reduced.coefficients[n], dtype=float) for n in names}
    knots, means, counts = average_by_alpha(
        alpha[kept], {n: c[kept] for n, c in coefficient.items()}, bin_width_rad
    )
    linear = linear_range_mask(reduced, analysis)
    fit = analysis.recommended
    cd0 = k = e = cm0 = cm_alpha = None
    if has_drag:
        polar = fit_drag_polar(coefficient["CL"][linear], coefficient["CD"][linear], aspect_ratio)
        cd0 = _estimate(polar.cd0, polar.fit.intercept_ci)
        k = _estimate(polar.k, polar.fit.slope_ci)
        # e = 1 / (pi A k) falls as k rises: the bounds swap; a k interval reaching 0 or below
        # leaves e unbounded above
        e_of = [
            1.0 / (math.pi * aspect_ratio * b) if b > 0.0 else math.inf for b in (k.high, k.low)
        ]
        e = Estimate(1.0 / (math.pi * aspect_ratio * k.value), e_of[0], e_of[1])
    if has_moment:
        line = fit_line(alpha[linear], coefficient["Cm"][linear])
        cm0 = _estimate(float(line.intercept), line.intercept_ci)
        cm_alpha = _estimate(float(line.slope), line.slope_ci)
    lift = means["CL"]
    peak = int(np.argmax(lift))
    return TunnelAeroModel(
        alpha_rad=knots,
        lift=lift,
        drag=means.get("CD"),
        pitching_moment=means.get("Cm"),
        points_per_alpha=counts,
        runs=tuple(analysis.runs_in_recommended),
        bin_width_rad=float(bin_width_rad),
        linear_points=int(np.count_nonzero(linear)),
        cl0=_estimate(float(fit.intercept), fit.intercept_ci),
        cl_alpha_per_rad=_estimate(float(fit.slope), fit.slope_ci),
        cd0=cd0,
        induced_drag_factor=k,
        oswald_efficiency=e,
        cm0=cm0,
        cm_alpha_per_rad=cm_alpha,
        cl_max=float(lift[peak]),
        alpha_cl_max_rad=float(knots[peak]),
        stall_reached=0 < peak < lift.size - 1,
    )
