"""Lift-curve analysis: fits with honest intervals, linear range, stall, polar, Cm, repeatability.

Pure and array-based (numpy, and scipy.stats on first use). The fits broadcast over leading
axes, so a thousand synthetic data sets are fitted in one call. Intervals are t-based (least
squares with the residual variance; e.g. Montgomery & Runger, *Applied Statistics and
Probability for Engineers*, ch. 11-12). Several runs are pooled with a random offset per run
(:func:`fit_runs`), so that run-to-run scatter widens the intervals instead of being ignored;
the linear range is found by significance tests that scale with the noise
(:func:`detect_linear_range`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "DEFAULT_LINEAR_FALSE_ALARM",
    "DragPolar",
    "LiftCurveAnalysis",
    "LinearFit",
    "PitchStability",
    "PooledFit",
    "Repeatability",
    "RunAnalysis",
    "Stall",
    "analyse_lift_curves",
    "detect_linear_range",
    "find_stall",
    "fit_drag_polar",
    "fit_line",
    "fit_pitch_stability",
    "fit_runs",
    "linear_range_is_minimum",
    "repeatability",
]


# scipy.stats is imported in these two, where it is used, not at the top: `gffsim tunnel
# --help` loads this module and needs no scipy (it costs about 0.6 s to import).


def _t_quantile(probability: float, dof: ArrayLike) -> Any:
    """Student's t quantile (``scipy.stats.t.ppf``) at ``probability`` for ``dof`` degrees of
    freedom [-]; a float for a scalar ``dof``, an array for an array."""
    from scipy import stats

    return stats.t.ppf(probability, dof)


def _f_survival(value: float, dof_numerator: int, dof_denominator: int) -> Any:
    """Survival function 1 - F of the F distribution (``scipy.stats.f.sf``) [-]."""
    from scipy import stats

    return stats.f.sf(value, dof_numerator, dof_denominator)


DEFAULT_LINEAR_FALSE_ALARM = 0.05  # chance of cutting a straight, noisy lift curve short [-]
NOISE_FLOOR_CL = 1e-6  # smallest residual standard deviation of C_L used (noise-free data) [-]
CONFIDENCE = 0.95
OFFSET_CONFIDENCE = 0.99  # two-sided level of the offset-run test


@dataclass(frozen=True)
class LinearFit:
    """Least-squares straight line y = intercept + slope x, with t-based intervals.

    Every field broadcasts over the leading axes of the data that were fitted.

    Attributes
    ----------
    intercept
        Fitted intercept [unit of y].
    slope
        Fitted slope [unit of y per unit of x].
    intercept_se, slope_se
        Standard errors [same units].
    residual_std
        Residual standard deviation s, with n - 2 degrees of freedom [unit of y].
    count
        Number of points n.
    x_mean
        Mean of x [unit of x].
    x_spread
        Sum of squared deviations of x, S_xx [unit of x squared].
    """

    intercept: NDArray[np.float64]
    slope: NDArray[np.float64]
    intercept_se: NDArray[np.float64]
    slope_se: NDArray[np.float64]
    residual_std: NDArray[np.float64]
    count: int
    x_mean: NDArray[np.float64]
    x_spread: NDArray[np.float64]

    @property
    def dof(self) -> int:
        """Residual degrees of freedom n - 2."""
        return self.count - 2

    @property
    def t_value(self) -> float:
        """Two-sided 95 % Student-t quantile for n - 2 degrees of freedom [-]."""
        return float(_t_quantile(0.5 + CONFIDENCE / 2.0, self.dof))

    @property
    def slope_ci(self) -> NDArray[np.float64]:
        """95 % confidence interval of the slope, shape (..., 2) [unit of slope]."""
        half = self.t_value * self.slope_se
        return np.stack([self.slope - half, self.slope + half], axis=-1)

    @property
    def intercept_ci(self) -> NDArray[np.float64]:
        """95 % confidence interval of the intercept, shape (..., 2) [unit of y]."""
        half = self.t_value * self.intercept_se
        return np.stack([self.intercept - half, self.intercept + half], axis=-1)

    def predict(self, x: ArrayLike) -> NDArray[np.float64]:
        """The fitted line at x.

        Parameters
        ----------
        x
            Abscissae [unit of x].

        Returns
        -------
        numpy.ndarray
            intercept + slope x [unit of y].
        """
        return self.intercept + self.slope * np.asarray(x, dtype=float)

    def _half_width(self, x: ArrayLike, new_observation: bool) -> NDArray[np.float64]:
        x = np.asarray(x, dtype=float)
        leverage = 1.0 / self.count + (x - self.x_mean) ** 2 / self.x_spread
        return self.t_value * self.residual_std * np.sqrt(leverage + float(new_observation))

    def confidence_band(self, x: ArrayLike) -> NDArray[np.float64]:
        """95 % confidence band of the mean line at x, shape (..., 2).

        Parameters
        ----------
        x
            Abscissae [unit of x].

        Returns
        -------
        numpy.ndarray
            Lower and upper bounds [unit of y].
        """
        half = self._half_width(x, False)
        centre = self.predict(x)
        return np.stack([centre - half, centre + half], axis=-1)

    def prediction_band(self, x: ArrayLike) -> NDArray[np.float64]:
        """95 % prediction band for one new measurement at x, shape (..., 2).

        Parameters
        ----------
        x
            Abscissae [unit of x].

        Returns
        -------
        numpy.ndarray
            Lower and upper bounds [unit of y].
        """
        half = self._half_width(x, True)
        centre = self.predict(x)
        return np.stack([centre - half, centre + half], axis=-1)


def fit_line(x: ArrayLike, y: ArrayLike) -> LinearFit:
    """Ordinary least-squares straight line through (x, y), over the last axis.

    Parameters
    ----------
    x
        Abscissae, shape (..., n) [any unit].
    y
        Ordinates, shape (..., n) [any unit].

    Returns
    -------
    LinearFit
        Fit with standard errors; fields have the leading shape of the data.
    """
    x_arr, y_arr = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    count = x_arr.shape[-1]
    if count < 3:
        raise ValueError(f"a line with intervals needs at least 3 points, got {count}")
    x_mean = x_arr.mean(axis=-1)
    y_mean = y_arr.mean(axis=-1)
    dx = x_arr - x_mean[..., None]
    sxx = np.sum(dx**2, axis=-1)
    if np.any(sxx <= 0.0):
        raise ValueError("the abscissae of a fit are all equal")
    slope = np.sum(dx * (y_arr - y_mean[..., None]), axis=-1) / sxx
    intercept = y_mean - slope * x_mean
    residual = y_arr - (intercept[..., None] + slope[..., None] * x_arr)
    s = np.sqrt(np.sum(residual**2, axis=-1) / (count - 2))
    return LinearFit(
        intercept=intercept,
        slope=slope,
        intercept_se=s * np.sqrt(1.0 / count + x_mean**2 / sxx),
        slope_se=s / np.sqrt(sxx),
        residual_std=s,
        count=count,
        x_mean=x_mean,
        x_spread=sxx,
    )


def _curvature_t(x: NDArray[np.float64], y: NDArray[np.float64], floor: float) -> NDArray[Any]:
    """|t| of the quadratic coefficient of a parabola fitted over the last axis (k >= 4)."""
    centred = x - x.mean(axis=-1, keepdims=True)
    u = centred / np.max(np.abs(centred), axis=-1, keepdims=True)  # well conditioned
    design = np.stack([np.ones_like(u), u, u**2], axis=-1)
    normal = np.einsum("...ki,...kj->...ij", design, design)
    inverse = np.linalg.inv(normal)
    coef = np.einsum("...ij,...kj,...k->...i", inverse, design, y)
    residual = y - np.einsum("...ki,...i->...k", design, coef)
    s = np.sqrt(np.sum(residual**2, axis=-1) / (x.shape[-1] - 3))
    return np.asarray(np.abs(coef[..., 2]) / (np.maximum(s, floor) * np.sqrt(inverse[..., 2, 2])))


def detect_linear_range(
    alpha_rad: ArrayLike,
    lift_coefficient: ArrayLike,
    *,
    false_alarm: float = DEFAULT_LINEAR_FALSE_ALARM,
    tolerance: float | None = None,
    min_points: int = 4,
    noise_floor: float = NOISE_FLOOR_CL,
) -> NDArray[np.bool_]:
    """The points of the linear part of a lift curve, from the lowest alpha upward.

    The window of the lowest ``k`` points (by alpha) grows one point at a time. The next point
    is added when it passes two t-tests (Montgomery & Runger ch. 11-12), both exact for a
    straight line with Gaussian noise:

    - it lies in the prediction interval of the line through the window,
      |C_L - line| <= t(1 - g/2, k - 2) s sqrt(1 + h), with s the window's residual standard
      deviation and h the leverage of the new alpha (a kink, or a bad point);
    - the quadratic coefficient of a parabola through the window and the point is not
      significant, |c2| / se(c2) <= t(1 - g/2, k - 2) (smooth curvature, which the line's
      residual would otherwise absorb).

    The first point that fails ends the range. The level g = false_alarm / (2 x number of
    points tested) (Bonferroni), so a straight noisy line is cut short with probability at most
    ``false_alarm``, and the criterion scales with the noise: curvature is found once it stands
    out of the noise, not at a fixed C_L distance. s is at least ``noise_floor`` (noise-free
    data). Broadcasts over leading axes (one run per row).

    Parameters
    ----------
    alpha_rad
        Angles of attack, shape (..., n) [rad].
    lift_coefficient
        C_L at those angles, shape (..., n) [-].
    false_alarm
        Probability of cutting a straight line short, in (0, 1) [-].
    tolerance
        If given, a point further than this from the extrapolated line also ends the range: a
        bound on the curvature bias accepted, whatever the noise [-].
    min_points
        The lowest points always taken (at least 3). :func:`linear_range_is_minimum` tells when
        the range is no more than these.
    noise_floor
        Smallest residual standard deviation used, for noise-free (synthetic) data [-].

    Returns
    -------
    numpy.ndarray
        Boolean mask, in the order of the input, of the points in the linear range.
    """
    alpha = np.asarray(alpha_rad, dtype=float)
    cl = np.asarray(lift_coefficient, dtype=float)
    if alpha.shape != cl.shape or alpha.ndim < 1:
        raise ValueError("alpha_rad and lift_coefficient must have one shape (..., n)")
    if not 0.0 < false_alarm < 1.0:
        raise ValueError(f"false_alarm must be in (0, 1), got {false_alarm:g}")
    min_points = max(int(min_points), 3)
    count = alpha.shape[-1]
    if count < min_points:
        raise ValueError(f"a linear range needs at least {min_points} points, got {count}")
    order = np.argsort(alpha, axis=-1, kind="stable")
    a_sorted = np.take_along_axis(alpha, order, axis=-1)
    c_sorted = np.take_along_axis(cl, order, axis=-1)
    accepted = np.full(alpha.shape[:-1], min_points)
    alive = np.ones(alpha.shape[:-1], dtype=bool)
    level = false_alarm / (2 * max(count - min_points, 1))  # two tests per added point
    for k in range(min_points, count):
        fit = fit_line(a_sorted[..., :k], c_sorted[..., :k])
        x_new, y_new = a_sorted[..., k], c_sorted[..., k]
        leverage = 1.0 / k + (x_new - fit.x_mean) ** 2 / fit.x_spread
        s = np.maximum(fit.residual_std, noise_floor)
        limit = float(_t_quantile(1.0 - level / 2.0, k - 2)) * s * np.sqrt(1.0 + leverage)
        miss = np.abs(y_new - fit.predict(x_new))
        ok = (miss <= limit) & (
            _curvature_t(a_sorted[..., : k + 1], c_sorted[..., : k + 1], noise_floor)
            <= float(_t_quantile(1.0 - level / 2.0, k + 1 - 3))
        )
        if tolerance is not None:
            ok &= miss <= tolerance
        alive &= ok
        accepted = np.where(alive, k + 1, accepted)
        if not np.any(alive):
            break
    ranks = np.empty_like(order)
    np.put_along_axis(ranks, order, np.arange(count), axis=-1)
    return np.asarray(ranks < accepted[..., None])


def linear_range_is_minimum(mask: ArrayLike, min_points: int = 4) -> bool:
    """True when a linear range holds only the forced lowest points and more were measured.

    Then the lift curve is curved (or noisy) from the start and its "linear" fit rests on
    ``min_points`` points taken without evidence: warn the user.

    Parameters
    ----------
    mask
        A mask of :func:`detect_linear_range` for one run.
    min_points
        The ``min_points`` it was called with.

    Returns
    -------
    bool
        Whether the range is the minimum.
    """
    kept = np.asarray(mask, dtype=bool)
    return bool(kept.sum() <= max(int(min_points), 3) < kept.size)


@dataclass(frozen=True)
class Stall:
    """Maximum lift of one run.

    Attributes
    ----------
    cl_max
        Highest measured C_L [-].
    alpha_rad
        Alpha of that point [rad].
    peak_is_last_point
        True when the highest C_L is at the highest alpha measured: the stall was not reached and
        CLmax is only a lower bound.
    """

    cl_max: float
    alpha_rad: float
    peak_is_last_point: bool


def find_stall(alpha_rad: ArrayLike, lift_coefficient: ArrayLike) -> Stall:
    """CLmax and the stall angle of one run.

    Parameters
    ----------
    alpha_rad
        Angles of attack [rad].
    lift_coefficient
        C_L [-].

    Returns
    -------
    Stall
        The peak, flagged when it is the last (highest-alpha) point.
    """
    alpha = np.asarray(alpha_rad, dtype=float)
    cl = np.asarray(lift_coefficient, dtype=float)
    peak = int(np.argmax(cl))
    return Stall(float(cl[peak]), float(alpha[peak]), bool(alpha[peak] >= np.max(alpha)))


@dataclass(frozen=True)
class DragPolar:
    """Parabolic drag polar C_D = C_D0 + k C_L^2 (COB-2021-1010 eq 17).

    Attributes
    ----------
    fit
        Line of C_D against C_L^2: intercept C_D0 [-], slope k [-].
    aspect_ratio
        b^2/S of the model [-].
    """

    fit: LinearFit
    aspect_ratio: float

    @property
    def cd0(self) -> float:
        """Zero-lift drag C_D0 [-]."""
        return float(self.fit.intercept)

    @property
    def k(self) -> float:
        """Induced-drag factor k [-]."""
        return float(self.fit.slope)

    @property
    def oswald_efficiency(self) -> float:
        """Oswald factor e = 1 / (pi A k) [-]."""
        return float(1.0 / (np.pi * self.aspect_ratio * self.k))


def fit_drag_polar(
    lift_coefficient: ArrayLike, drag_coefficient: ArrayLike, aspect_ratio: float
) -> DragPolar:
    """Fit C_D = C_D0 + k C_L^2 by least squares in C_L^2.

    Parameters
    ----------
    lift_coefficient
        C_L of attached-flow points [-].
    drag_coefficient
        C_D of the same points [-].
    aspect_ratio
        b^2/S [-], for the Oswald factor.

    Returns
    -------
    DragPolar
        C_D0, k and e = 1/(pi A k).
    """
    cl = np.asarray(lift_coefficient, dtype=float)
    return DragPolar(fit_line(cl**2, drag_coefficient), float(aspect_ratio))


@dataclass(frozen=True)
class PitchStability:
    """Static pitch stability from a linear fit of C_m.

    Attributes
    ----------
    cm_alpha
        Fit of C_m against alpha: slope C_m_alpha [1/rad], intercept C_m0 [-].
    cm_cl
        Fit of C_m against C_L: slope dC_m/dC_L [-].
    reference_x_over_chord
        Moment reference point aft of the mean-chord leading edge, over c [-], or None.
    """

    cm_alpha: LinearFit
    cm_cl: LinearFit
    reference_x_over_chord: float | None

    @property
    def static_margin(self) -> float:
        """Neutral point aft of the moment reference, -dC_m/dC_L, in mean chords [-]."""
        return float(-self.cm_cl.slope)

    @property
    def neutral_point_x_over_chord(self) -> float | None:
        """Neutral point aft of the mean-chord leading edge, x_np/c [-] (None if unknown)."""
        if self.reference_x_over_chord is None:
            return None
        return self.reference_x_over_chord + self.static_margin


def fit_pitch_stability(
    alpha_rad: ArrayLike,
    lift_coefficient: ArrayLike,
    pitching_moment_coefficient: ArrayLike,
    reference_x_over_chord: float | None = None,
) -> PitchStability:
    """Cm slope and neutral point: x_np = x_ref - c dC_m/dC_L (Etkin & Reid 1996 §2.3).

    Parameters
    ----------
    alpha_rad
        Angles of attack of attached-flow points [rad].
    lift_coefficient
        C_L [-].
    pitching_moment_coefficient
        C_m about the moment reference point [-].
    reference_x_over_chord
        Reference point aft of the mean-chord leading edge over c [-], if known.

    Returns
    -------
    PitchStability
        The fits and the neutral point.
    """
    return PitchStability(
        fit_line(alpha_rad, pitching_moment_coefficient),
        fit_line(lift_coefficient, pitching_moment_coefficient),
        reference_x_over_chord,
    )


def _unique_runs(run: Sequence[str] | NDArray[np.str_]) -> tuple[NDArray[np.str_], tuple[str, ...]]:
    run_arr = np.asarray(run).astype(str)
    if run_arr.ndim != 1:
        raise ValueError("run ids must be one per point (1-D)")
    return run_arr, tuple(dict.fromkeys(run_arr.tolist()))


@dataclass(frozen=True)
class PooledFit:
    """A lift-curve line pooled over runs, with intervals that include run-to-run scatter.

    The model is C_L = C_L0 + u_run + a alpha + e: a random offset u of each run
    (standard deviation sigma_b, run-to-run repeatability) and point noise e (sigma_w). The slope
    is the common within-run slope (run offsets cancel), with t on N - m - 1 degrees of freedom
    (N points, m runs). The intercept is the mean of the runs' intercepts. Its interval, and the
    band of the mean line, come either

    - from the scatter of the m separately fitted run lines, with t on m - 1 degrees of freedom
      (``run_to_run_std`` None; exact for runs at the same alphas, whatever sigma_b), or
    - from a stated sigma_b (``run_to_run_std``): var = sigma_b^2 / m + within-run variance,
      with t on N - m - 1 degrees of freedom (exact for sigma_b = 0, one run included).

    Every field broadcasts over the leading axes of the data that were fitted.

    Attributes
    ----------
    intercept
        C_L0, mean of the run intercepts under the common slope [-].
    slope
        Common within-run slope C_L_alpha [1/rad].
    slope_se
        Its standard error [1/rad].
    residual_std
        Within-run residual standard deviation s_w, N - m - 1 degrees of freedom [-].
    count
        Number of points N.
    run_count
        Number of runs m.
    run_to_run_std
        The stated sigma_b [-], or None when it is estimated from the runs' scatter.
    run_intercepts, run_slopes
        Separate straight-line fit of each run, shape (..., m) [-], [1/rad].
    run_x_means
        Mean alpha of each run, shape (..., m) [rad].
    run_x_spreads
        S_xx of each run, shape (..., m) [rad^2].
    run_counts
        Points in each run, shape (m,).
    """

    intercept: NDArray[np.float64]
    slope: NDArray[np.float64]
    slope_se: NDArray[np.float64]
    residual_std: NDArray[np.float64]
    count: int
    run_count: int
    run_to_run_std: float | None
    run_intercepts: NDArray[np.float64]
    run_slopes: NDArray[np.float64]
    run_x_means: NDArray[np.float64]
    run_x_spreads: NDArray[np.float64]
    run_counts: NDArray[np.int_]

    @property
    def estimated(self) -> bool:
        """True when the run-to-run scatter is estimated (two or more runs, none stated)."""
        return self.run_to_run_std is None and self.run_count > 1

    @property
    def slope_dof(self) -> int:
        """Degrees of freedom of the within-run residual, N - m - 1."""
        return self.count - self.run_count - 1

    @property
    def intercept_dof(self) -> int:
        """Degrees of freedom of the intercept interval: m - 1 (estimated) or N - m - 1."""
        return self.run_count - 1 if self.estimated else self.slope_dof

    def _mean_line_variance(self, x: ArrayLike) -> NDArray[np.float64]:
        x = np.asarray(x, dtype=float)
        if self.estimated:
            lines = [
                self.run_intercepts[..., i] + self.run_slopes[..., i] * x
                for i in range(self.run_count)
            ]
            return np.asarray(np.var(np.stack(lines, axis=-1), ddof=1, axis=-1) / self.run_count)
        sigma_b = self.run_to_run_std or 0.0
        m = self.run_count
        x_bar = np.mean(self.run_x_means, axis=-1)
        within = np.sum(1.0 / self.run_counts) / m**2 + (x - x_bar) ** 2 / np.sum(
            self.run_x_spreads, axis=-1
        )
        return np.asarray(sigma_b**2 / m + self.residual_std**2 * within)

    @property
    def intercept_se(self) -> NDArray[np.float64]:
        """Standard error of C_L0, run-to-run scatter included [-]."""
        return np.sqrt(self._mean_line_variance(0.0))

    @property
    def slope_ci(self) -> NDArray[np.float64]:
        """95 % confidence interval of the slope, shape (..., 2) [1/rad]."""
        half = float(_t_quantile(0.5 + CONFIDENCE / 2.0, self.slope_dof)) * self.slope_se
        return np.stack([self.slope - half, self.slope + half], axis=-1)

    @property
    def intercept_ci(self) -> NDArray[np.float64]:
        """95 % confidence interval of C_L0, shape (..., 2) [-]."""
        half = float(_t_quantile(0.5 + CONFIDENCE / 2.0, self.intercept_dof)) * self.intercept_se
        return np.stack([self.intercept - half, self.intercept + half], axis=-1)

    def predict(self, x: ArrayLike) -> NDArray[np.float64]:
        """The pooled line at x.

        Parameters
        ----------
        x
            Angles of attack [rad].

        Returns
        -------
        numpy.ndarray
            C_L0 + C_L_alpha x [-].
        """
        return self.intercept + self.slope * np.asarray(x, dtype=float)

    def confidence_band(self, x: ArrayLike) -> NDArray[np.float64]:
        """95 % confidence band of the mean line at x, shape (..., 2); C_L0's interval at 0.

        Parameters
        ----------
        x
            Angles of attack [rad].

        Returns
        -------
        numpy.ndarray
            Lower and upper bounds [-].
        """
        t = float(_t_quantile(0.5 + CONFIDENCE / 2.0, self.intercept_dof))
        half = t * np.sqrt(self._mean_line_variance(x))
        centre = self.predict(x)
        return np.stack([centre - half, centre + half], axis=-1)

    def prediction_band(self, x: ArrayLike) -> NDArray[np.float64]:
        """95 % prediction band for one measurement at x in a new run, shape (..., 2).

        Variance sigma_b^2 + sigma_w^2 + var(mean line). Estimated scatter: the runs' line
        variance at x estimates sigma_b^2 + sigma_w^2 c(x), c the mean leverage of a run, so
        the sum is s_lines^2 (1 + 1/m) + s_w^2 (1 - c), with Satterthwaite's degrees of
        freedom. That is an approximation: with three runs it covers 92-95 % (measured for
        sigma_b / sigma_w from 0 to 4); the C_L0, slope and mean-line intervals are exact.

        Parameters
        ----------
        x
            Angles of attack [rad].

        Returns
        -------
        numpy.ndarray
            Lower and upper bounds [-].
        """
        x = np.asarray(x, dtype=float)
        m, s2 = self.run_count, self.residual_std**2
        if self.estimated:
            lines = self._mean_line_variance(x) * m
            leverage = np.mean(
                1.0 / self.run_counts + (x[..., None] - self.run_x_means) ** 2 / self.run_x_spreads,
                axis=-1,
            )
            first = lines * (1.0 + 1.0 / m)
            second = s2 * np.maximum(1.0 - leverage, 0.0)
            variance = first + second
            dof = variance**2 / (first**2 / (m - 1) + second**2 / self.slope_dof)
            t = _t_quantile(0.5 + CONFIDENCE / 2.0, dof)
        else:
            sigma_b = self.run_to_run_std or 0.0
            variance = sigma_b**2 + s2 + self._mean_line_variance(x)
            t = _t_quantile(0.5 + CONFIDENCE / 2.0, self.slope_dof)
        half = t * np.sqrt(variance)
        centre = self.predict(x)
        return np.stack([centre - half, centre + half], axis=-1)

    @property
    def interval_basis(self) -> str:
        """One line saying what the intervals include."""
        if self.estimated:
            return (
                f"run-to-run scatter estimated from {self.run_count} runs "
                f"(C_L0 on {self.intercept_dof} degrees of freedom)"
            )
        if self.run_to_run_std is not None:
            return f"stated run-to-run standard deviation {self.run_to_run_std:g} in C_L"
        return "one run: within-run scatter only (run-to-run scatter unknown)"


def fit_runs(
    x: ArrayLike,
    y: ArrayLike,
    run: Sequence[str] | NDArray[np.str_],
    *,
    run_to_run_std: float | None = None,
) -> PooledFit:
    """Pool the lift curves of several runs into one line with honest intervals.

    Parameters
    ----------
    x
        Angles of attack, shape (..., N) [rad].
    y
        C_L, shape (..., N) [-].
    run
        Run id of each point, shape (N,).
    run_to_run_std
        Known run-to-run standard deviation of C_L (the facility's repeatability) [-]; None to
        estimate it from the runs' scatter (two or more runs).

    Returns
    -------
    PooledFit
        The pooled line; fields have the leading shape of the data.
    """
    x_arr, y_arr = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    run_arr, runs = _unique_runs(run)
    if run_arr.size != x_arr.shape[-1]:
        raise ValueError("one run id per point is needed")
    if run_to_run_std is not None and not (np.isfinite(run_to_run_std) and run_to_run_std >= 0):
        raise ValueError(f"run_to_run_std must be finite and >= 0, got {run_to_run_std:g}")
    m, count = len(runs), x_arr.shape[-1]
    if count - m - 1 < 1:
        raise ValueError(f"{count} points are too few for {m} run(s) and a common slope")
    fits = [fit_line(x_arr[..., run_arr == r], y_arr[..., run_arr == r]) for r in runs]
    x_means = np.stack([f.x_mean for f in fits], axis=-1)
    spreads = np.stack([f.x_spread for f in fits], axis=-1)
    slopes = np.stack([f.slope for f in fits], axis=-1)
    intercepts = np.stack([f.intercept for f in fits], axis=-1)
    y_means = intercepts + slopes * x_means
    common = np.sum(slopes * spreads, axis=-1) / np.sum(spreads, axis=-1)  # sum Sxy / sum Sxx
    index = np.array([runs.index(r) for r in run_arr])
    residual = y_arr - np.take(y_means, index, axis=-1)
    residual -= common[..., None] * (x_arr - np.take(x_means, index, axis=-1))
    s_w = np.sqrt(np.sum(residual**2, axis=-1) / (count - m - 1))
    return PooledFit(
        intercept=np.mean(y_means - common[..., None] * x_means, axis=-1),
        slope=common,
        slope_se=s_w / np.sqrt(np.sum(spreads, axis=-1)),
        residual_std=s_w,
        count=count,
        run_count=m,
        run_to_run_std=run_to_run_std,
        run_intercepts=intercepts,
        run_slopes=slopes,
        run_x_means=x_means,
        run_x_spreads=spreads,
        run_counts=np.array([f.count for f in fits]),
    )


@dataclass(frozen=True)
class Repeatability:
    """Run-to-run repeatability of a lift curve: a common slope with one intercept per run.

    Attributes
    ----------
    runs
        Run ids, in order.
    intercepts
        C_L0 of each run under the common slope [-].
    intercept_se
        Their standard errors from the within-run scatter alone [-].
    common_slope_per_rad
        The common lift-curve slope [1/rad].
    within_run_std
        Residual standard deviation of the common-slope model (within-run scatter) [-].
    between_run_std
        Standard deviation of the run intercepts (between-run scatter, within-run noise
        included) [-].
    runs_differ_p_value
        p-value of the F-test that every run has the same intercept (no run-to-run scatter
        beyond the point noise); small means the runs do not repeat (NaN for one run).
    run_to_run_std
        The stated run-to-run standard deviation used by the offset test [-], or None when the
        test estimates it from the runs.
    offset_runs
        Runs flagged as offset (see :func:`repeatability`), in the order they were found.
    offset_of_run
        For each run: its intercept minus the mean of the kept runs other than itself (for a
        flagged run: of the runs still in when it was flagged) [-].
    offset_score
        |offset| over its standard error, on the same basis [-]; NaN where it cannot be
        taken (a kept run with one other kept run and no stated repeatability).
    offset_limit_of_run
        The 99 % t-limit each score is compared with [-] (NaN where untested).
    offset_limit
        The limit the kept runs were tested against [-] (NaN when they were not tested).
    offset_threshold_std
        The largest stated run-to-run standard deviation of C_L with which the test would leave
        a run out [-]: any stated value below it leaves out ``offset_threshold_run`` (first
        round, all runs in; the estimated scatter plays no part). 0 when no stated value would
        single a run out; NaN with fewer than three runs.
    offset_threshold_run
        The run left out just below ``offset_threshold_std`` (the same at every lower value
        when the runs share their alphas, as the offsets then keep their order), or None.
    """

    runs: tuple[str, ...]
    intercepts: NDArray[np.float64]
    intercept_se: NDArray[np.float64]
    common_slope_per_rad: float
    within_run_std: float
    between_run_std: float
    runs_differ_p_value: float
    run_to_run_std: float | None
    offset_runs: tuple[str, ...]
    offset_of_run: Mapping[str, float]
    offset_score: Mapping[str, float]
    offset_limit_of_run: Mapping[str, float]
    offset_limit: float
    offset_threshold_std: float = float("nan")
    offset_threshold_run: str | None = None

    @property
    def note(self) -> str:
        """Plain words when the F-test and the offset test seem to disagree, else "".

        The F-test (:attr:`runs_differ_p_value`) compares the runs with the within-run
        scatter; the offset test compares each run with the run-to-run scatter. With no stated
        repeatability that scatter is estimated from these same runs, so the runs can differ
        significantly while no single run stands out.
        """
        p = self.runs_differ_p_value
        if self.offset_runs or not p < 1.0 - OFFSET_CONFIDENCE:
            return ""
        differ = f"The runs differ significantly (p = {p:.2g}), yet none is left out: "
        if len(self.runs) < 3:
            return (
                differ + f"with {len(self.runs)} runs the offset test cannot tell which one is "
                "off, so all are pooled."
            )
        threshold, run = self.offset_threshold_std, self.offset_threshold_run
        below = (
            f"any value below {threshold:.2g} in C_L leaves out run {run}"
            if run is not None and threshold > 0
            else "no value would single out one run"
        )
        if self.run_to_run_std is None:
            return (
                differ + "with no stated repeatability the run-to-run scatter is estimated "
                f"from these same {len(self.runs)} runs, so no single run can stand out. To "
                "test for an offset run give the tunnel's repeatability (--run-to-run-std or "
                f"the tunnel file's run_to_run_std_CL): {below}."
            )
        return (
            differ + "they differ by no more than the stated run-to-run standard deviation "
            f"{self.run_to_run_std:g} in C_L allows ({below})."
        )

    @property
    def basis(self) -> str:
        """One line: what the offset test compares each run with."""
        if self.run_to_run_std is not None:
            return (
                f"stated run-to-run standard deviation {self.run_to_run_std:g} in C_L plus the "
                "within-run scatter"
            )
        return "the scatter of the other runs' intercepts (no run-to-run repeatability stated)"


def repeatability(
    alpha_rad: ArrayLike,
    lift_coefficient: ArrayLike,
    run: Sequence[str] | NDArray[np.str_],
    *,
    run_to_run_std: float | None = None,
) -> Repeatability:
    """Fit C_L = C_L0,run + a alpha (one intercept per run) and flag offset runs.

    Offset test of run i against a set R of other runs: d = b_i - mean(b_R). With a stated
    run-to-run standard deviation sigma_b, var(d) = sigma_b^2 (1 + 1/|R|) plus the within-run
    variance of d, t on N - m - 1 degrees of freedom. Without one, var(d) is estimated from
    the sample variance of the intercepts of R times (1 + 1/|R|), t on |R| - 1 degrees of
    freedom: exact under random run offsets (runs at the same alphas), so a run is flagged only
    when it sits apart from the run-to-run scatter of the others. |R| >= 2 without a stated
    sigma_b, >= 1 with one.

    Runs are flagged one at a time (backward elimination): among the runs still in (three at
    least), the one with the largest score against the others still in is flagged when its
    score is above the 99 % limit; then the test is repeated without it. The scores reported
    agree with the flags: a flagged run's score is the one it was flagged with (against the
    runs still in then), a kept run's is taken against the other kept runs, so every flagged
    score is above its limit and every kept score at or below it. With three runs and no
    stated repeatability the test has one degree of freedom (limit 63.7) and flags only
    gross offsets: state the facility's repeatability to test against it.

    Parameters
    ----------
    alpha_rad
        Angles of attack of linear-range points [rad].
    lift_coefficient
        C_L [-].
    run
        Run id of each point.
    run_to_run_std
        Known run-to-run standard deviation of C_L [-], or None to estimate it.

    Returns
    -------
    Repeatability
        Intercepts, scatter within and between runs, and offset runs.
    """
    alpha = np.asarray(alpha_rad, dtype=float)
    cl = np.asarray(lift_coefficient, dtype=float)
    run_arr, runs = _unique_runs(run)
    design = np.column_stack([run_arr == r for r in runs] + [alpha]).astype(float)
    dof = alpha.size - design.shape[1]
    if dof < 1:
        raise ValueError("too few points for one intercept per run and a common slope")
    coef, *_ = np.linalg.lstsq(design, cl, rcond=None)
    residual = cl - design @ coef
    sse = float(residual @ residual)
    s2 = sse / dof
    covariance = s2 * np.linalg.inv(design.T @ design)
    n_runs = len(runs)
    intercepts = coef[:n_runs]
    p_value = float("nan")
    if n_runs > 1:
        single = np.column_stack([np.ones_like(alpha), alpha])
        one, *_ = np.linalg.lstsq(single, cl, rcond=None)
        sse_one = float(np.sum((cl - single @ one) ** 2))
        f_value = (sse_one - sse) / (n_runs - 1) / max(s2, np.finfo(float).tiny)
        p_value = float(_f_survival(f_value, n_runs - 1, dof))

    def test(i: int, others: list[int]) -> tuple[float, float, float]:
        """(offset, score, limit) of run i against the runs ``others``; NaN if untestable."""
        diff = float(intercepts[i] - np.mean(intercepts[others]))
        inflate = 1.0 + 1.0 / len(others)
        if run_to_run_std is None:
            if len(others) < 2:
                return diff, float("nan"), float("nan")
            variance = float(np.var(intercepts[others], ddof=1)) * inflate
            limit = float(_t_quantile(0.5 + OFFSET_CONFIDENCE / 2.0, len(others) - 1))
        else:
            weights = np.zeros(design.shape[1])
            weights[others] = -1.0 / len(others)
            weights[i] = 1.0
            variance = run_to_run_std**2 * inflate + float(weights @ covariance @ weights)
            limit = float(_t_quantile(0.5 + OFFSET_CONFIDENCE / 2.0, dof))
        if diff == 0.0:
            score = 0.0
        else:
            score = abs(diff) / np.sqrt(variance) if variance > 0 else float("inf")
        return diff, float(score), limit

    offsets: dict[str, float] = {}
    scores: dict[str, float] = {}
    limits: dict[str, float] = {}
    flagged: list[str] = []
    remaining = list(range(n_runs))
    while len(remaining) >= 3:
        round_results = {i: test(i, [j for j in remaining if j != i]) for i in remaining}
        worst = max(remaining, key=lambda i: round_results[i][1])
        _, worst_score, worst_limit = round_results[worst]
        if not worst_score > worst_limit:
            break
        offsets[runs[worst]], scores[runs[worst]], limits[runs[worst]] = round_results[worst]
        flagged.append(runs[worst])
        remaining.remove(worst)
    kept_limit = float("nan")
    for i in remaining:
        if len(remaining) < 2:
            break
        offset, score, limit = test(i, [j for j in remaining if j != i])
        offsets[runs[i]], scores[runs[i]], limits[runs[i]] = offset, score, limit
        kept_limit = limit
    # Stated sigma_b at which run i is flagged in the first round (all runs in): score > limit
    # <=> d^2 > limit^2 (sigma_b^2 (1 + 1/|R|) + v_w), v_w its within-run variance, so
    # sigma_b* = sqrt((d^2 / limit^2 - v_w) / (1 + 1/|R|)). Each score falls as sigma_b grows,
    # so some run is flagged exactly when sigma_b < max_i sigma_b*, and that run is the argmax.
    threshold, threshold_run = float("nan"), None
    if n_runs >= 3:
        limit_stated = float(_t_quantile(0.5 + OFFSET_CONFIDENCE / 2.0, dof))
        threshold = 0.0
        for i in range(n_runs):
            others = [j for j in range(n_runs) if j != i]
            weights = np.zeros(design.shape[1])
            weights[others] = -1.0 / len(others)
            weights[i] = 1.0
            diff = float(intercepts[i] - np.mean(intercepts[others]))
            room = diff**2 / limit_stated**2 - float(weights @ covariance @ weights)
            if room > 0.0 and np.sqrt(room / (1.0 + 1.0 / len(others))) > threshold:
                threshold = float(np.sqrt(room / (1.0 + 1.0 / len(others))))
                threshold_run = runs[i]
    order = {name: k for k, name in enumerate(runs)}
    return Repeatability(
        runs=runs,
        intercepts=intercepts,
        intercept_se=np.sqrt(np.diag(covariance)[:n_runs]),
        common_slope_per_rad=float(coef[-1]),
        within_run_std=float(np.sqrt(s2)),
        between_run_std=float(np.std(intercepts, ddof=1)) if n_runs > 1 else 0.0,
        runs_differ_p_value=p_value,
        run_to_run_std=run_to_run_std,
        offset_runs=tuple(flagged),
        offset_of_run=dict(sorted(offsets.items(), key=lambda kv: order[kv[0]])),
        offset_score=dict(sorted(scores.items(), key=lambda kv: order[kv[0]])),
        offset_limit_of_run=dict(sorted(limits.items(), key=lambda kv: order[kv[0]])),
        offset_limit=kept_limit,
        offset_threshold_std=threshold,
        offset_threshold_run=threshold_run,
    )


@dataclass(frozen=True)
class RunAnalysis:
    """Lift-curve analysis of one run.

    Attributes
    ----------
    run
        Run id.
    linear
        Mask of the run's points in its linear range (in the run's point order).
    fit
        Fit of C_L against alpha over the linear range (intercept C_L0, slope C_L_alpha [1/rad]).
    stall
        CLmax and stall angle.
    linear_is_minimum
        True when the linear range is only the forced lowest points (a warning: the curve
        is curved or noisy from the start).
    """

    run: str
    linear: NDArray[np.bool_]
    fit: LinearFit
    stall: Stall
    linear_is_minimum: bool = False


@dataclass(frozen=True, repr=False)
class LiftCurveAnalysis:
    """Lift-curve analysis of several runs (COB-2021-1010 §5.1, Fig 6).

    ``repr()`` is a short summary; the fits are the attributes.

    Attributes
    ----------
    runs
        Per-run analysis, by run id.
    alpha_linear_max_rad
        Upper end of the common linear range: the lowest of the runs' upper ends [rad].
    pooled
        Pooled fit (:func:`fit_runs`) of all runs' points in the common linear range.
    recommended
        Pooled fit of the runs not flagged as offset (equal to ``pooled`` when none is).
    runs_in_recommended
        The runs in ``recommended``.
    repeatability
        Common-slope model, scatter and offset-run flag.
    polar
        Drag polar of the recommended runs' linear-range points, or None without drag.
    pitch
        Cm slope and neutral point from the same points, or None without a measured C_m.
    warnings
        One line each: runs whose linear range is only the forced minimum of points.
    """

    runs: Mapping[str, RunAnalysis]
    alpha_linear_max_rad: float
    pooled: PooledFit
    recommended: PooledFit
    runs_in_recommended: tuple[str, ...]
    repeatability: Repeatability
    polar: DragPolar | None
    pitch: PitchStability | None
    warnings: tuple[str, ...] = ()

    def __repr__(self) -> str:
        fit = self.recommended
        return (
            f"LiftCurveAnalysis(runs {', '.join(self.runs)}; linear range alpha <= "
            f"{np.degrees(self.alpha_linear_max_rad):.2f} deg; fit of runs "
            f"{', '.join(self.runs_in_recommended)}: CL0 {float(fit.intercept):+.4f}, CL_alpha "
            f"{float(fit.slope):.4f} /rad; offset runs "
            f"{', '.join(self.repeatability.offset_runs) or 'none'}; {len(self.warnings)} "
            "warning(s))"
        )


def analyse_lift_curves(
    alpha_rad: ArrayLike,
    lift_coefficient: ArrayLike,
    run: Sequence[str] | NDArray[np.str_],
    *,
    drag_coefficient: ArrayLike | None = None,
    pitching_moment_coefficient: ArrayLike | None = None,
    aspect_ratio: float = float("nan"),
    reference_x_over_chord: float | None = None,
    false_alarm: float = DEFAULT_LINEAR_FALSE_ALARM,
    tolerance: float | None = None,
    run_to_run_std: float | None = None,
) -> LiftCurveAnalysis:
    """Per-run and pooled lift-curve fits, stall, polar, Cm slope and repeatability.

    Parameters
    ----------
    alpha_rad
        Corrected angles of attack [rad].
    lift_coefficient
        Corrected C_L [-].
    run
        Run id of each point.
    drag_coefficient
        Corrected C_D [-], for the polar (optional).
    pitching_moment_coefficient
        Corrected C_m [-], for the neutral point (optional).
    aspect_ratio
        b^2/S [-], for the Oswald factor (needed with ``drag_coefficient``).
    reference_x_over_chord
        Moment reference point over the mean chord [-], if known.
    false_alarm
        Chance of cutting a straight lift curve short (:func:`detect_linear_range`) [-].
    tolerance
        Optional bound on a point's distance from the line in the linear range [-].
    run_to_run_std
        Known run-to-run standard deviation of C_L [-]; None to estimate it from the runs.

    Returns
    -------
    LiftCurveAnalysis
        The analysis.
    """
    alpha = np.asarray(alpha_rad, dtype=float)
    cl = np.asarray(lift_coefficient, dtype=float)
    run_arr, names = _unique_runs(run)
    per_run: dict[str, RunAnalysis] = {}
    warnings: list[str] = []
    upper = np.inf
    for name in names:
        own = run_arr == name
        linear = detect_linear_range(
            alpha[own], cl[own], false_alarm=false_alarm, tolerance=tolerance
        )
        fit = fit_line(alpha[own][linear], cl[own][linear])
        minimum = linear_range_is_minimum(linear)
        if minimum:
            warnings.append(
                f"run {name}: the linear range is only the {int(linear.sum())} lowest points "
                "(the curve bends, or is noisy, from the start); its fit is not trustworthy"
            )
        per_run[name] = RunAnalysis(name, linear, fit, find_stall(alpha[own], cl[own]), minimum)
        upper = min(upper, float(np.max(alpha[own][linear])))
    common = alpha <= upper + 1e-12
    runs_rep = repeatability(
        alpha[common], cl[common], run_arr[common], run_to_run_std=run_to_run_std
    )
    pooled = fit_runs(alpha[common], cl[common], run_arr[common], run_to_run_std=run_to_run_std)
    loose = [
        name
        for name in runs_rep.runs
        if name not in runs_rep.offset_runs
        and runs_rep.offset_score.get(name, 0.0) > runs_rep.offset_limit_of_run.get(name, np.inf)
    ]
    if loose:
        warnings.append(
            f"runs {', '.join(loose)} differ from the other kept runs beyond the 99 % limit, "
            "but none can be told apart from the rest: the runs do not repeat within the "
            "stated run-to-run repeatability"
        )
    kept = common & ~np.isin(run_arr, runs_rep.offset_runs)
    recommended = fit_runs(alpha[kept], cl[kept], run_arr[kept], run_to_run_std=run_to_run_std)
    polar = None
    if drag_coefficient is not None:
        polar = fit_drag_polar(cl[kept], np.asarray(drag_coefficient, float)[kept], aspect_ratio)
    pitch = None
    if pitching_moment_coefficient is not None:
        cm = np.asarray(pitching_moment_coefficient, dtype=float)
        pitch = fit_pitch_stability(alpha[kept], cl[kept], cm[kept], reference_x_over_chord)
    return LiftCurveAnalysis(
        runs=per_run,
        alpha_linear_max_rad=upper,
        pooled=pooled,
        recommended=recommended,
        runs_in_recommended=tuple(r for r in per_run if r not in runs_rep.offset_runs),
        repeatability=runs_rep,
        polar=polar,
        pitch=pitch,
        warnings=tuple(warnings),
    )
