"""Output-error maximum likelihood: the optimiser, for any model of the outputs.

The method is SIDPAC's ``oe``/``mnr`` (E. A. Morelli, NASA Langley) and Klein & Morelli,
*Aircraft System Identification* (AIAA 2006), ch. 6:

- the cost J(θ) = ½ Σ_i v(i)ᵀ R⁻¹ v(i), v = z − y(θ), with the noise covariance R diagonal and
  held fixed while θ is optimised (relaxation: R is re-estimated from the residuals, R_jj =
  (1/N) Σ_i v_j(i)², once θ has converged for the current R, and the loop repeats until R settles);
- the modified Newton-Raphson (Gauss-Newton) step Δθ = M⁻¹ g with the information matrix
  M = Σ_i S(i)ᵀ R⁻¹ S(i) and g = Σ_i S(i)ᵀ R⁻¹ v(i), S = ∂y/∂θ, M inverted by SVD with the
  singular values under ε·N of the largest dropped (SIDPAC ``misvd``);
- where the full step raises the cost (or the model diverges), the step is halved, then damped
  (Levenberg-Marquardt) instead of SIDPAC's simplex fall-back;
- the Cramér-Rao standard errors from M⁻¹ (white residuals) and the colored-residual correction
  of ``m_colores`` (see :func:`colored_output_covariance`).

The model is anything with the :class:`OutputErrorModel` shape; :class:`StateSpaceModel`
(``gffsim.identification.state_space``) wraps a user's ``f(t, x, u, params)``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError
from gffsim.identification.estimates import Estimate

__all__ = [
    "ModelDivergedError",
    "OutputErrorModel",
    "OutputErrorResult",
    "colored_output_covariance",
    "fit_output_error",
]

# above this |r| two estimates are reported as correlated (a usual limit in flight testing)
CORRELATION_LIMIT = 0.9
# Unidentifiable: the information matrix scaled to a unit diagonal (so that units do not matter)
# has a singular value under SINGULAR_LIMIT of its largest (for two parameters, |r| > 1 − 2e-8),
# and the parameter's share of that direction exceeds NULL_DIRECTION_SHARE; or the outputs do not
# depend on the parameter at all.
SINGULAR_LIMIT = 1e-8
NULL_DIRECTION_SHARE = 0.1


class ModelDivergedError(Exception):
    """Raised by a model whose simulation diverged at the parameters asked for.

    :func:`fit_output_error` answers with a shorter step; it never reaches the user unless the
    starting parameters themselves diverge.
    """


@runtime_checkable
class OutputErrorModel(Protocol):
    """What :func:`fit_output_error` needs of a model.

    Attributes
    ----------
    parameter_names
        The estimated parameters, in the order of θ.
    output_names
        The outputs, in the order of the columns of ``measured``.
    """

    parameter_names: tuple[str, ...]
    output_names: tuple[str, ...]

    def outputs(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        """The model outputs y (N, n_o) at the data's samples for parameters ``theta`` (p,)."""
        ...

    def sensitivities(
        self, theta: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The outputs y (N, n_o) and their sensitivities ∂y/∂θ (N, n_o, p) at ``theta``."""
        ...


@dataclass(frozen=True)
class OutputErrorResult:
    """The answer of :func:`fit_output_error`.

    Attributes
    ----------
    theta
        The estimates (p,), in the order of ``names``.
    names
        The parameter names.
    output_names
        The output names, the columns of ``outputs`` and ``residuals``.
    std_error
        Standard errors corrected for colored residuals (p,) (SIDPAC ``m_colores``), per
        segment when several manoeuvres were fitted; the white ones when ``colored`` was False.
    std_error_white
        Cramér-Rao standard errors for white residuals (p,): the square roots of diag(M⁻¹).
    covariance
        The covariance behind ``std_error`` (p, p).
    covariance_white
        The Cramér-Rao covariance M⁻¹ (p, p).
    correlation
        The correlation matrix of the estimates (p, p), from the Cramér-Rao covariance.
    noise_covariance
        The estimated output noise covariance R (n_o, n_o), diagonal, from the final residuals.
    cost_history
        The cost J after each accepted iteration (the first is at the start); a value after an
        update of R is not comparable with the one before it.
    iterations
        Gauss-Newton iterations made.
    noise_updates
        How many times R was re-estimated during the fit.
    converged
        Whether the convergence tests passed.
    reason
        Why the iterations stopped, in words.
    outputs
        The model outputs at ``theta`` (N, n_o).
    residuals
        measured − outputs (N, n_o); zero where the measurement was missing (NaN).
    warnings
        Lines about highly correlated pairs (|r| > 0.9), parameters the data cannot identify and
        parameters on a bound.
    """

    theta: NDArray[np.float64]
    names: tuple[str, ...]
    output_names: tuple[str, ...]
    std_error: NDArray[np.float64]
    std_error_white: NDArray[np.float64]
    covariance: NDArray[np.float64]
    covariance_white: NDArray[np.float64]
    correlation: NDArray[np.float64]
    noise_covariance: NDArray[np.float64]
    cost_history: tuple[float, ...]
    iterations: int
    noise_updates: int
    converged: bool
    reason: str
    outputs: NDArray[np.float64]
    residuals: NDArray[np.float64]
    warnings: tuple[str, ...] = field(default=())

    @property
    def parameters(self) -> dict[str, Estimate]:
        """The estimates by name, each with its colored and white standard errors."""
        return {
            name: Estimate(float(value), float(colored), float(white))
            for name, value, colored, white in zip(
                self.names, self.theta, self.std_error, self.std_error_white, strict=True
            )
        }

    @property
    def fit_error(self) -> dict[str, float]:
        """The rms residual of each output, in the output's unit."""
        return {
            name: float(math.sqrt(self.noise_covariance[j, j]))
            for j, name in enumerate(self.output_names)
        }


def _svd_inverse(matrix: NDArray[np.float64], cutoff: float) -> tuple[NDArray, NDArray]:
    """Pseudo-inverse of a symmetric matrix, dropping singular values under ``cutoff`` × largest.

    SIDPAC ``misvd``. Returns the inverse and the right singular vectors that were dropped
    (columns), so that the caller can name the parameters they involve.
    """
    u, s, vt = np.linalg.svd(matrix, hermitian=True)
    keep = s > cutoff * (s[0] if s.size and s[0] > 0.0 else 1.0)
    inverse = (vt[keep].T / s[keep]) @ u[:, keep].T
    return 0.5 * (inverse + inverse.T), vt[~keep].T


def _cross_correlations(v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Unbiased residual cross-correlations Ř_ab(k) = (1/(N−k)) Σ_m v_a(m+k) v_b(m), k = 0..N−1.

    SIDPAC ``xcorrs`` (Klein & Morelli ch. 6). Returns (N, n_o, n_o). Computed by FFT.
    """
    n = v.shape[0]
    size = 1 << (2 * n - 1).bit_length()
    spectrum = np.fft.rfft(v, n=size, axis=0)
    # cross-spectrum X_a X_b*: its inverse is Σ_m v_a(m+k) v_b(m) at lag k >= 0
    cross = np.fft.irfft(spectrum[:, :, None] * np.conj(spectrum[:, None, :]), n=size, axis=0)[:n]
    return cross / (n - np.arange(n))[:, None, None]


def colored_output_covariance(
    sensitivities: ArrayLike,
    residuals: ArrayLike,
    weights: ArrayLike,
    information_inverse: ArrayLike,
) -> NDArray[np.float64]:
    """Covariance of output-error estimates corrected for colored residuals (SIDPAC ``m_colores``).

    Cov = M⁻¹ [Σ_i Σ_j S(i)ᵀ W Ř(|i − j|) W S(j)] M⁻¹ (Klein & Morelli ch. 6), with the
    residual cross-correlation Ř(k) estimated without bias (1/(N − k)), over all lags and all
    output pairs, and the same Ř(k) used for lags +k and −k, as SIDPAC does (the textbook form
    would use Ř(k)ᵀ on one side; on the Twin Otter that moves the errors by up to 25 %).

    Parameters
    ----------
    sensitivities
        S = ∂y/∂θ (N, n_o, p), in output unit per parameter unit, of one manoeuvre.
    residuals
        v = z − y (N, n_o), in output units, of the same manoeuvre.
    weights
        W, the diagonal of R⁻¹ (n_o,), in 1/output unit².
    information_inverse
        M⁻¹ (p, p) of the whole fit.

    Returns
    -------
    numpy.ndarray
        The corrected covariance (p, p) when this manoeuvre alone contributes; for several
        manoeuvres, sum the brackets (see :func:`fit_output_error`).
    """
    from scipy.linalg import matmul_toeplitz

    s = np.asarray(sensitivities, dtype=float)
    v = np.asarray(residuals, dtype=float)
    w = np.asarray(weights, dtype=float)
    m_inv = np.asarray(information_inverse, dtype=float)
    bracket = _colored_bracket(s, v, w, matmul_toeplitz)
    covariance = m_inv @ bracket @ m_inv
    return 0.5 * (covariance + covariance.T)


def _colored_bracket(s: NDArray, v: NDArray, w: NDArray, matmul_toeplitz: object) -> NDArray:
    """Σ_ab A_aᵀ T_ab A_b, A = W S, T_ab the symmetric Toeplitz matrix of Ř_ab (m_colores)."""
    n, n_o, p = s.shape
    a = s * w[None, :, None]  # A(i) = W S(i)
    r = _cross_correlations(v)
    bracket = np.zeros((p, p))
    for i_a in range(n_o):
        for i_b in range(n_o):
            column = r[:, i_a, i_b]
            if n > 64:
                product = matmul_toeplitz((column, column), a[:, i_b, :])  # type: ignore[operator]
            else:
                from scipy.linalg import toeplitz

                product = toeplitz(column) @ a[:, i_b, :]
            bracket += a[:, i_a, :].T @ product
    return 0.5 * (bracket + bracket.T)


def _as_bound(value: ArrayLike | None, p: int, fill: float, what: str) -> NDArray[np.float64]:
    if value is None:
        return np.full(p, fill)
    array = np.broadcast_to(np.asarray(value, dtype=float), (p,)).copy()
    if np.isnan(array).any():
        raise InputError(f"{what} has a NaN; give a number or ±inf for no bound")
    return array


def _segments(segments: Sequence[tuple[int, int]] | None, n: int) -> list[tuple[int, int]]:
    if segments is None:
        return [(0, n)]
    result = []
    for k, item in enumerate(segments):
        try:
            start, stop = (int(item[0]), int(item[1]))
        except (TypeError, ValueError, IndexError):
            raise InputError(f"segments[{k}] must be a (start, stop) pair of indices") from None
        if not 0 <= start < stop <= n:
            raise InputError(
                f"segments[{k}] = ({start}, {stop}) is outside the {n} samples or empty"
            )
        result.append((start, stop))
    ordered = sorted(result)
    for (_, stop), (start, _) in itertools.pairwise(ordered):
        if start < stop:
            raise InputError("segments overlap; give each sample to one manoeuvre at most")
    return result


@dataclass
class _State:
    theta: NDArray[np.float64]
    y: NDArray[np.float64]
    v: NDArray[np.float64]


def fit_output_error(
    model: OutputErrorModel,
    measured: ArrayLike,
    theta0: ArrayLike,
    *,
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    segments: Sequence[tuple[int, int]] | None = None,
    max_iterations: int = 50,
    tolerance: float = 1e-5,
    colored: bool = True,
    weights: ArrayLike | None = None,
    noise_tolerance: float = 0.01,
) -> OutputErrorResult:
    """Estimate model parameters by output-error maximum likelihood (SIDPAC ``oe``).

    Gauss-Newton (modified Newton-Raphson) on J = ½ Σ vᵀ R⁻¹ v with the noise covariance R
    estimated by relaxation, step halving and Levenberg-Marquardt damping where a step raises the
    cost, bounds by an active set; Klein & Morelli ch. 6.

    Parameters
    ----------
    model
        An :class:`OutputErrorModel`: ``outputs(theta)`` (N, n_o) and ``sensitivities(theta)``.
        It may raise :class:`ModelDivergedError`; a step that makes it diverge is shortened.
    measured
        The measured outputs z (N, n_o), in the model's output units; NaN marks a missing
        sample, which is left out of the cost.
    theta0
        Starting parameters (p,), for example the equation-error estimates; clipped into the
        bounds.
    lower, upper
        Bounds on θ (p,) or one number for all; ±inf (the default) for none.
    segments
        (start, stop) sample ranges of the manoeuvres when the rows of ``measured`` join several
        (each ``stop`` exclusive); the colored-residual correction is then made per manoeuvre
        (residuals of different manoeuvres are taken as uncorrelated). None: the model's own
        ``segments`` attribute if it has one (:class:`StateSpaceModel` does), else one
        manoeuvre.
    max_iterations
        Gauss-Newton iterations at most (1 to 10000).
    tolerance
        Convergence for the current R: the relative change of the cost under ``tolerance`` and
        every parameter change under √tolerance of its Cramér-Rao standard error
        (1e-12 to 0.1).
    colored
        Correct the standard errors for colored residuals (``m_colores``).
    weights
        Fixed output weights (n_o,), the diagonal of R⁻¹ in 1/output unit², instead of the
        relaxation; the Cramér-Rao covariance then uses the sandwich with the R estimated from
        the final residuals. None: estimate R.
    noise_tolerance
        The relaxation has settled when no diagonal element of R changed by more than this
        fraction at its last update (SIDPAC uses 0.05; 1e-6 to 1).

    Returns
    -------
    OutputErrorResult
        Estimates, standard errors, correlation, R, history and warnings. ``converged`` is False
        with a ``reason`` when the tests did not pass within ``max_iterations`` or no step
        lowered the cost.

    Raises
    ------
    InputError
        When the shapes disagree, an argument is out of its range, the model diverges at
        ``theta0`` or an output has no finite sample.
    """
    names = tuple(model.parameter_names)
    output_names = tuple(model.output_names)
    z = np.asarray(measured, dtype=float)
    if z.ndim == 1:
        z = z[:, None]
    theta = np.asarray(theta0, dtype=float).reshape(-1).copy()
    p = theta.size
    if p != len(names):
        raise InputError(f"theta0 has {p} values for {len(names)} parameters {names}")
    if p == 0:
        raise InputError("the model estimates no parameter")
    if not np.isfinite(theta).all():
        raise InputError("theta0 must be finite")
    if z.ndim != 2 or z.shape[1] != len(output_names):
        raise InputError(
            f"measured has shape {z.shape}; expected (samples, {len(output_names)}) "
            f"for {output_names}"
        )
    if not 1 <= int(max_iterations) <= 10000:
        raise InputError(f"max_iterations must be 1 to 10000, not {max_iterations}")
    if not 1e-12 <= float(tolerance) <= 0.1:
        raise InputError(f"tolerance must be 1e-12 to 0.1, not {tolerance}")
    if not 1e-6 <= float(noise_tolerance) <= 1.0:
        raise InputError(f"noise_tolerance must be 1e-6 to 1, not {noise_tolerance}")
    n, n_o = z.shape
    if np.isinf(z).any():
        raise InputError("measured has an infinite value; mark a missing sample with NaN")
    valid = np.isfinite(z)
    counts = valid.sum(axis=0)
    for j in range(n_o):
        if counts[j] == 0:
            raise InputError(f"output {output_names[j]} has no finite measured sample")
    if n * n_o <= p:
        raise InputError(f"{n} samples of {n_o} outputs cannot determine {p} parameters")
    z_filled = np.where(valid, z, 0.0)
    lo = _as_bound(lower, p, -np.inf, "lower")
    hi = _as_bound(upper, p, np.inf, "upper")
    if (lo > hi).any():
        raise InputError("a lower bound is above its upper bound")
    theta = np.clip(theta, lo, hi)
    if segments is None:
        segments = getattr(model, "segments", None)  # a model of several manoeuvres knows them
    spans = _segments(segments, n)
    fixed_weights = None
    if weights is not None:
        fixed_weights = np.broadcast_to(np.asarray(weights, dtype=float), (n_o,)).copy()
        if not (np.isfinite(fixed_weights).all() and (fixed_weights > 0).all()):
            raise InputError("weights must be positive and finite, one per output")

    def residual(y: NDArray[np.float64]) -> NDArray[np.float64]:
        y = np.asarray(y, dtype=float)
        if y.shape != (n, n_o):
            raise InputError(f"the model returned outputs of shape {y.shape}, not {(n, n_o)}")
        return np.where(valid, z_filled - y, 0.0)

    def noise(v: NDArray[np.float64]) -> NDArray[np.float64]:
        # SIDPAC estrr: R_jj = (1/N) Σ v_j², over the samples present
        r = (v**2).sum(axis=0) / counts
        return np.maximum(r, np.finfo(float).tiny)

    def cost(v: NDArray[np.float64], w: NDArray[np.float64]) -> float:
        return 0.5 * float(((v**2) * w).sum())

    def evaluate(candidate: NDArray[np.float64]) -> _State | None:
        try:
            y = np.asarray(model.outputs(candidate), dtype=float)
        except ModelDivergedError:
            return None
        v = residual(y)
        if not np.isfinite(v).all():
            return None
        return _State(candidate, y, v)

    start = evaluate(theta)
    if start is None:
        raise InputError("the model diverges (or is not finite) at the starting parameters")
    current = start
    r_diag = noise(current.v)
    w = fixed_weights if fixed_weights is not None else 1.0 / r_diag
    j_current = cost(current.v, w)
    history = [j_current]
    cutoff = np.finfo(float).eps * n  # SIDPAC's oe step
    iterations = 0
    noise_updates = 0
    converged = False
    reason = f"no convergence in {max_iterations} iterations"
    s_current: NDArray[np.float64] | None = None
    s_theta: NDArray[np.float64] | None = None  # where s_current was taken
    while iterations < max_iterations:
        if s_theta is None or not np.array_equal(s_theta, current.theta):
            try:
                _, s = model.sensitivities(current.theta)
            except ModelDivergedError:
                reason = "the model diverged while its sensitivities were computed"
                break
            s = np.asarray(s, dtype=float)
            if s.shape != (n, n_o, p):
                raise InputError(
                    f"the model returned sensitivities of shape {s.shape}, not {(n, n_o, p)}"
                )
            s_current = np.where(valid[:, :, None], s, 0.0)
            s_theta = current.theta.copy()
        assert s_current is not None
        iterations += 1
        # SIDPAC mnr: M = Σ Sᵀ R⁻¹ S, g = Σ Sᵀ R⁻¹ v (K&M ch. 6)
        ws = s_current * w[None, :, None]
        info = np.einsum("iap,iaq->pq", ws, s_current)
        grad = np.einsum("iap,ia->p", ws, current.v)
        free, step = _bounded_step(info, grad, current.theta, lo, hi, cutoff)
        m_inv_full, _ = _svd_inverse(info, cutoff)
        sigma = np.sqrt(np.maximum(np.diag(m_inv_full), 0.0))
        scale = np.where(sigma > 0.0, sigma, np.maximum(np.abs(current.theta), 1.0))
        limit = math.sqrt(tolerance) * scale
        # the Gauss-Newton model's own prediction of the decrease, ½ gᵀΔθ
        predicted = 0.5 * float(grad @ step)
        settled_theta = predicted <= tolerance * j_current and bool((np.abs(step) <= limit).all())
        if not settled_theta:
            accepted = None
            smallest_rise = math.inf
            for trial in _trial_steps(step, info, grad, free):
                state = evaluate(np.clip(current.theta + trial, lo, hi))
                if state is None:
                    continue  # the model diverged there: a shorter step next
                j_new = cost(state.v, w)
                if j_new <= j_current:
                    accepted = (state, j_new)
                    break
                smallest_rise = min(smallest_rise, j_new - j_current)
            if accepted is None:
                if smallest_rise <= tolerance * j_current:
                    settled_theta = True  # at the minimum to within the differences' noise
                else:
                    reason = (
                        "no step lowered the cost (the starting values may be too far from "
                        "the data, or the model diverges near them)"
                    )
                    break
            else:
                state, j_new = accepted
                change = state.theta - current.theta
                relative_cost = (j_current - j_new) / max(j_current, np.finfo(float).tiny)
                current, j_current = state, j_new
                history.append(j_current)
                settled_theta = relative_cost < tolerance and bool((np.abs(change) <= limit).all())
        if not settled_theta:
            continue
        if fixed_weights is not None:
            converged, reason = True, "converged"
            break
        # relaxation (SIDPAC oe, estrr): a new R once θ has converged for the current one
        r_new = noise(current.v)
        changed = float(np.max(np.abs(r_new - r_diag) / r_diag))
        r_diag = r_new
        if changed <= noise_tolerance:
            converged, reason = True, "converged"
            break
        w = 1.0 / r_diag
        noise_updates += 1
        j_current = cost(current.v, w)  # J jumps with the new R; expected
        history.append(j_current)

    theta = current.theta
    # final R from the residuals and M at θ̂ (SIDPAC oe's last step)
    r_final = noise(current.v)
    w_final = fixed_weights if fixed_weights is not None else 1.0 / r_final
    # the sensitivities at θ̂ itself
    if s_current is not None and s_theta is not None and np.array_equal(s_theta, theta):
        s_final_arr = s_current
    else:
        try:
            _, s_final = model.sensitivities(theta)
            s_final_arr = np.where(valid[:, :, None], np.asarray(s_final, dtype=float), 0.0)
        except ModelDivergedError:
            if s_current is None:
                raise InputError("the model diverges when its sensitivities are computed") from None
            s_final_arr = s_current
            reason = "the model diverged while its final sensitivities were computed"
            converged = False
    ws = s_final_arr * w_final[None, :, None]
    info = np.einsum("iap,iaq->pq", ws, s_final_arr)
    # SIDPAC misvd's default cut-off for the final covariance
    m_inv, _ = _svd_inverse(info, np.finfo(float).eps * max(n * n_o, p))
    if fixed_weights is not None:
        middle = np.einsum("iap,iaq->pq", ws * r_final[None, :, None], ws)
        cov_white = m_inv @ middle @ m_inv
    else:
        cov_white = m_inv
    cov_white = 0.5 * (cov_white + cov_white.T)
    if colored:
        from scipy.linalg import matmul_toeplitz

        bracket = np.zeros((p, p))
        for begin, end in spans:
            bracket += _colored_bracket(
                s_final_arr[begin:end], current.v[begin:end], w_final, matmul_toeplitz
            )
        cov = m_inv @ bracket @ m_inv
        cov = 0.5 * (cov + cov.T)
    else:
        cov = cov_white
    std_white = np.sqrt(np.maximum(np.diag(cov_white), 0.0))
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        correlation = cov_white / np.outer(std_white, std_white)
    correlation = np.where(np.isfinite(correlation), correlation, 0.0)
    np.fill_diagonal(correlation, 1.0)
    notes = _warnings(names, theta, std, correlation, _weak_directions(info), lo, hi)
    return OutputErrorResult(
        theta=theta.copy(),
        names=names,
        output_names=output_names,
        std_error=std,
        std_error_white=std_white,
        covariance=cov,
        covariance_white=cov_white,
        correlation=correlation,
        noise_covariance=np.diag(r_final),
        cost_history=tuple(history),
        iterations=iterations,
        noise_updates=noise_updates,
        converged=converged,
        reason=reason,
        outputs=current.y.copy(),
        residuals=current.v.copy(),
        warnings=tuple(notes),
    )


def _bounded_step(
    info: NDArray[np.float64],
    grad: NDArray[np.float64],
    theta: NDArray[np.float64],
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
    cutoff: float,
) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """The Gauss-Newton step M⁻¹g with the parameters held that sit on a bound it pushes past."""
    p = theta.size
    free = np.ones(p, dtype=bool)
    step = np.zeros(p)
    for _ in range(p + 1):
        m_inv, _ = _svd_inverse(info[np.ix_(free, free)], cutoff)
        step[:] = 0.0
        step[free] = m_inv @ grad[free]
        blocked = free & (((theta <= lo) & (step < 0.0)) | ((theta >= hi) & (step > 0.0)))
        if not blocked.any():
            break
        free &= ~blocked
    return free, step


def _trial_steps(
    step: NDArray[np.float64],
    info: NDArray[np.float64],
    grad: NDArray[np.float64],
    free: NDArray[np.bool_],
) -> list[NDArray[np.float64]]:
    """The steps tried in turn: the full one, halved twice, then Levenberg-Marquardt damped.

    The damped step solves (M + λ diag M) Δθ = g for λ = 1e-3 ... 1e4 (K&M ch. 6): it turns
    from the Gauss-Newton direction to the (scaled) steepest descent and shortens.
    """
    trials = [step, 0.5 * step, 0.25 * step]
    diag = np.diag(info).copy()
    diag[diag <= 0.0] = 1.0
    sub_info = info[np.ix_(free, free)]
    for damping in (1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0, 1e3, 1e4):
        damped = np.zeros_like(step)
        try:
            damped[free] = np.linalg.solve(sub_info + damping * np.diag(diag[free]), grad[free])
        except np.linalg.LinAlgError:
            continue
        trials.append(damped)
    return trials


def _weak_directions(info: NDArray[np.float64]) -> NDArray[np.float64]:
    """Unit vectors (p, k) of the directions the data hardly inform; a zero column of M is one.

    From the SVD of M scaled to a unit diagonal: the singular vectors whose singular value is
    under SINGULAR_LIMIT of the largest, and e_j for every parameter with M_jj = 0.
    """
    p = info.shape[0]
    diag = np.diag(info)
    live = diag > 0.0
    vectors = [np.eye(p)[j] for j in np.flatnonzero(~live)]
    if live.any():
        root = np.sqrt(diag[live])
        _, singular, vt = np.linalg.svd(info[np.ix_(live, live)] / np.outer(root, root))
        for k in np.flatnonzero(singular < SINGULAR_LIMIT * singular[0]):
            vector = np.zeros(p)
            vector[live] = vt[k]
            vectors.append(vector)
    return np.array(vectors).T if vectors else np.zeros((p, 0))


def _warnings(
    names: tuple[str, ...],
    theta: NDArray[np.float64],
    std: NDArray[np.float64],
    correlation: NDArray[np.float64],
    weak: NDArray[np.float64],
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
) -> list[str]:
    notes = []
    p = len(names)
    for a in range(p):
        for b in range(a + 1, p):
            if abs(correlation[a, b]) > CORRELATION_LIMIT:
                notes.append(
                    f"{names[a]} and {names[b]} are correlated (r = {correlation[a, b]:+.3f}); "
                    "the data hardly separate them"
                )
    unidentifiable = {
        j for j in range(p) if weak.size and np.max(np.abs(weak[j])) > NULL_DIRECTION_SHARE
    }
    for j in sorted(unidentifiable):
        notes.append(
            f"{names[j]} cannot be identified from these data (the outputs do not depend on it, "
            "or only in a combination with other parameters); its standard error is not meaningful"
        )
    for j in range(p):
        if j not in unidentifiable and std[j] > abs(theta[j]) and theta[j] != 0.0:
            notes.append(
                f"{names[j]} = {theta[j]:.4g} is not distinguishable from zero "
                f"(standard error {std[j]:.3g})"
            )
        if theta[j] <= lo[j] or theta[j] >= hi[j]:
            notes.append(
                f"{names[j]} ended on its bound ({theta[j]:.6g}); "
                "its standard error assumes it free"
            )
    return notes
