"""Stepwise regression: choose which candidate regressors a coefficient model needs.

SIDPAC ``swr`` with ``pfstat``, ``press`` and ``regsel`` (Klein & Morelli, *Aircraft System
Identification*, AIAA 2006, ch. 5, model structure determination), made automatic. SIDPAC's
program is interactive: the analyst moves one regressor in or out per step, guided by the
statistics printed here. :func:`stepwise_regression` takes the steps itself:

- The model always has a bias term. It starts with the bias alone.
- Forward: the candidate out of the model with the largest squared partial correlation
  (the candidate orthogonalised against the model's regressors, correlated with the model's
  residual) is tried. It enters when its partial F, theta_j^2 / Var(theta_j) with the white
  s^2 (X'X)^-1 variance, is at least ``f_in``.
- Backward: after each entry, a regressor whose partial F has dropped below ``f_out`` leaves.
- The steps end when the best candidate would not enter (or every candidate is in). The
  model chosen is the one of least predicted squared error (PSE) along the way, so a step
  that makes the PSE rise is taken back.

The cut-offs default to SIDPAC's fixed, conservative F = 20 (a 95 % single-regressor F value
of about 4 times a safety factor of 5). PSE = v'v/N + 2 sigma_max^2 p/N, with p the number of
terms (bias included) and sigma_max^2 fixed before any regressor enters at half the sample
variance of z, so the penalty is Var(z) p / N (``swr``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError, shown
from gffsim.identification.estimates import Estimate
from gffsim.identification.regression import RegressionResult, least_squares

__all__ = [
    "DEFAULT_F_CUTOFF",
    "Step",
    "StepwiseResult",
    "partial_f",
    "predicted_squared_error",
    "press",
    "squared_partial_correlation",
    "stepwise_regression",
]

DEFAULT_F_CUTOFF = 20.0
"""SIDPAC swr's partial-F cut-off: a 95 % F value of about 4 times a safety factor of 5."""


@dataclass(frozen=True)
class Step:
    """One step of a stepwise regression and the statistics after it.

    Attributes
    ----------
    action
        ``"start"`` (the bias alone), ``"add"`` or ``"remove"``.
    name
        The regressor moved (None at the start).
    selected
        The regressors in the model after the step, in candidate order (bias not listed).
    partial_f
        Partial F of each regressor in the model [-].
    partial_correlation_squared
        Squared partial correlation with the response of each candidate out of the model [-].
    pse
        Predicted squared error, in the response's unit squared.
    press
        PRESS, the sum of squared leave-one-out prediction errors (response unit squared).
    r_squared
        Coefficient of determination, 0 to 1.
    fit_error
        s = sqrt(v'v / (N - p)), in the response's unit.
    """

    action: str
    name: str | None
    selected: tuple[str, ...]
    partial_f: Mapping[str, float]
    partial_correlation_squared: Mapping[str, float]
    pse: float
    press: float
    r_squared: float
    fit_error: float


@dataclass(frozen=True, eq=False)
class StepwiseResult:
    """The model a stepwise regression chose.

    Attributes
    ----------
    selected
        The regressors kept, in candidate order (the bias is always in the model).
    fit
        The least-squares fit of the chosen model (with colored-residual errors when asked).
    steps
        Every step taken, from the bias alone to the last one tried.
    chosen_step
        The index in ``steps`` of the model chosen: the one of least PSE.
    f_in, f_out
        The partial-F cut-offs used [-].
    sigma_max_squared
        sigma_max^2 of the PSE, half the sample variance of the response.
    """

    selected: tuple[str, ...]
    fit: RegressionResult
    steps: tuple[Step, ...]
    chosen_step: int
    f_in: float
    f_out: float
    sigma_max_squared: float

    @property
    def parameters(self) -> Mapping[str, Estimate]:
        """Name -> estimate of the chosen model, ``"bias"`` last."""
        return self.fit.parameters

    @property
    def chosen(self) -> Step:
        """The statistics of the chosen model."""
        return self.steps[self.chosen_step]


def partial_f(fit: RegressionResult) -> dict[str, float]:
    """Partial F of each regressor of a fit: theta_j^2 / Var(theta_j), white variance.

    SIDPAC ``pfstat`` (after NASA TP-1916; it holds for complex data too): for one regressor
    it is the squared t statistic of its estimate in the model that contains it.

    Parameters
    ----------
    fit
        A least-squares fit.

    Returns
    -------
    dict
        Regressor name -> partial F [-] (the bias is left out); infinite for an exact fit.
    """
    variance = np.diag(fit.covariance_white)
    out: dict[str, float] = {}
    for j, name in enumerate(fit.names):
        if fit.bias and j == len(fit.names) - 1:
            continue
        value = float(np.abs(fit.theta[j]) ** 2)
        out[name] = value / float(variance[j]) if variance[j] > 0 else float("inf")
    return out


def squared_partial_correlation(
    candidate: ArrayLike, model_regressors: ArrayLike, residuals: ArrayLike
) -> float:
    """Squared partial correlation of a candidate regressor with the response, given a model.

    The candidate is orthogonalised against the model's regressors (bias included),
    x~ = x - X_m (X_m'X_m)^-1 X_m'x, then correlated with the model's residual z - y
    (SIDPAC ``swr``).

    Parameters
    ----------
    candidate
        The candidate regressor, shape ``(N,)``.
    model_regressors
        The model's regressors with the column of ones, shape ``(N, p)``.
    residuals
        The model's residual z - y, shape ``(N,)``.

    Returns
    -------
    float
        0 to 1; 0 when the candidate is already explained by the model.
    """
    x = np.asarray(candidate, dtype=np.float64)
    model = np.asarray(model_regressors, dtype=np.float64)
    v = np.asarray(residuals, dtype=np.float64)
    coefficients = np.linalg.lstsq(model, x, rcond=None)[0]
    orthogonal = x - model @ coefficients
    a = orthogonal - orthogonal.mean()
    b = v - v.mean()
    denominator = float(np.dot(a, a) * np.dot(b, b))
    scale = float(np.dot(x - x.mean(), x - x.mean()))
    if denominator <= 0 or float(np.dot(a, a)) <= 1e-24 * max(scale, 1e-300):
        return 0.0
    return float(np.dot(a, b) ** 2 / denominator)


def press(fit: RegressionResult, design: ArrayLike) -> float:
    """PRESS: the sum of squared errors of predicting each sample from a fit without it.

    The leave-one-out residual is v_i / (1 - h_ii), h_ii the diagonal of the hat matrix
    X (X'X)^-1 X' (the closed form of SIDPAC ``press``'s N refits).

    Parameters
    ----------
    fit
        A least-squares fit (real data, no prior).
    design
        Its regressors with the column of ones, shape ``(N, p)``, in the fit's order.

    Returns
    -------
    float
        In the response's unit squared.
    """
    x = np.asarray(design, dtype=np.float64)
    inverse = np.linalg.pinv(x.T @ x)
    leverage = np.einsum("ij,jk,ik->i", x, inverse, x)
    v = np.real(np.asarray(fit.residuals))
    with np.errstate(divide="ignore", invalid="ignore"):
        loo = v / (1.0 - leverage)
    loo = np.where(leverage < 1.0 - 1e-12, loo, 0.0)  # a sample that alone fixes a parameter
    return float(loo @ loo)


def predicted_squared_error(residuals: ArrayLike, n_terms: int, sigma_max_squared: float) -> float:
    """PSE = v'v/N + 2 sigma_max^2 p / N (SIDPAC ``swr``; K&M ch. 5).

    Parameters
    ----------
    residuals
        The model's residual, shape ``(N,)``.
    n_terms
        p, the number of model terms, bias included.
    sigma_max_squared
        The fixed sigma_max^2 (half the sample variance of the response in ``swr``).

    Returns
    -------
    float
        In the response's unit squared.
    """
    v = np.asarray(residuals)
    n = v.size
    return float(np.real(np.vdot(v, v))) / n + 2.0 * sigma_max_squared * n_terms / n


def stepwise_regression(
    candidates: Mapping[str, ArrayLike],
    z: ArrayLike,
    *,
    f_in: float = DEFAULT_F_CUTOFF,
    f_out: float = DEFAULT_F_CUTOFF,
    colored: bool = True,
    max_steps: int | None = None,
) -> StepwiseResult:
    """Choose the regressors of a linear model by forward and backward steps (SIDPAC ``swr``).

    Parameters
    ----------
    candidates
        Name -> candidate regressor, each of shape ``(N,)`` (alpha, qhat, alpha^2,
        alpha*elevator, ...), real. The bias is added by itself.
    z
        Response, shape ``(N,)`` (CZ, Cm, ...).
    f_in
        Partial F a candidate needs to enter [-], positive.
    f_out
        Partial F below which a regressor leaves [-], positive and at most ``f_in`` (so that
        a regressor that just entered does not leave at once).
    colored
        Give the chosen model's standard errors corrected for colored residuals.
    max_steps
        Most steps taken; default four times the number of candidates.

    Returns
    -------
    StepwiseResult

    Raises
    ------
    InputError
        No candidates, shapes that differ, non-finite values, a cut-off out of range.
    """
    names = tuple(str(name) for name in candidates)
    if not names:
        raise InputError("stepwise_regression: give at least one candidate regressor")
    response = np.asarray(z)
    if np.iscomplexobj(response) or response.ndim != 1:
        raise InputError("stepwise_regression: z must be a real vector of shape (N,)")
    response = response.astype(np.float64)
    n = response.size
    columns: dict[str, NDArray[np.float64]] = {}
    for name in names:
        values = np.asarray(candidates[name])
        if np.iscomplexobj(values) or values.shape != (n,):
            raise InputError(
                f"stepwise_regression: candidate '{shown(name)}' must be real with shape ({n},), "
                f"not {values.shape}"
            )
        values = values.astype(np.float64)
        if not np.all(np.isfinite(values)):
            raise InputError(f"stepwise_regression: candidate '{shown(name)}' has NaN or inf")
        columns[name] = values
    if not np.all(np.isfinite(response)):
        raise InputError("stepwise_regression: z has NaN or infinite values")
    if not (np.isfinite(f_in) and np.isfinite(f_out) and 0 < f_out <= f_in):
        raise InputError(
            f"stepwise_regression: need 0 < f_out <= f_in, finite; got f_in={f_in}, f_out={f_out}"
        )
    if n < len(names) + 3:
        raise InputError(
            f"stepwise_regression: {n} samples are too few for {len(names)} candidates and a bias"
        )
    limit = 4 * len(names) if max_steps is None else int(max_steps)

    # swr: sigma_max^2 = s^2/2 of the bias-only model, s^2 the sample variance of z
    sigma2_max = float(np.var(response, ddof=1)) / 2.0

    def evaluate(selected: tuple[str, ...], action: str, moved: str | None) -> tuple[Step, float]:
        design = np.column_stack([*(columns[c] for c in selected), np.ones(n)])
        fit = least_squares(design[:, :-1], response, names=selected, colored=False)
        ins = partial_f(fit)
        outs = {
            c: squared_partial_correlation(columns[c], design, fit.residuals)
            for c in names
            if c not in selected
        }
        pse = predicted_squared_error(fit.residuals, len(selected) + 1, sigma2_max)
        step = Step(
            action=action,
            name=moved,
            selected=selected,
            partial_f=MappingProxyType(ins),
            partial_correlation_squared=MappingProxyType(outs),
            pse=pse,
            press=press(fit, design),
            r_squared=fit.r_squared,
            fit_error=fit.fit_error,
        )
        return step, pse

    def ordered(chosen: set[str]) -> tuple[str, ...]:
        return tuple(c for c in names if c in chosen)

    current, _ = evaluate((), "start", None)
    steps = [current]
    seen = {frozenset[str]()}
    while len(steps) <= limit:
        outs = current.partial_correlation_squared
        if not outs:
            break
        # the largest squared partial correlation is also the largest partial F on entry
        best = max(outs, key=lambda c: outs[c])
        trial_selected = ordered({*current.selected, best})
        if frozenset(trial_selected) in seen:
            break
        trial, _ = evaluate(trial_selected, "add", best)
        if trial.partial_f[best] < f_in:
            break
        current = trial
        steps.append(current)
        seen.add(frozenset(trial_selected))
        while current.selected and len(steps) <= limit:
            weakest = min(current.partial_f, key=lambda c: current.partial_f[c])
            if current.partial_f[weakest] >= f_out:
                break
            kept = ordered(set(current.selected) - {weakest})
            current, _ = evaluate(kept, "remove", weakest)
            steps.append(current)
            seen.add(frozenset(kept))
    # the model at the minimum of the PSE along the path (the first of equals)
    chosen = min(range(len(steps)), key=lambda i: (steps[i].pse, i))
    current = steps[chosen]

    selected = current.selected
    final = least_squares(
        np.column_stack([columns[c] for c in selected]) if selected else np.zeros((n, 0)),
        response,
        names=selected,
        colored=colored,
    )
    return StepwiseResult(
        selected=selected,
        fit=final,
        steps=tuple(steps),
        chosen_step=chosen,
        f_in=float(f_in),
        f_out=float(f_out),
        sigma_max_squared=sigma2_max,
    )
