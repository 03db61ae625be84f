"""Smoothed time derivatives of measured signals (pitch acceleration from pitch rate).

The derivative at each sample is the slope of a local least-squares polynomial fitted to the
samples around it: a Savitzky-Golay differentiator (:func:`scipy.signal.savgol_filter` with
``deriv=1``). With its defaults, a quadratic through five points, it is SIDPAC's ``deriv.m``
(Klein & Morelli 2006, ch. 11, data analysis), including at the two ends of the record, where
the same quadratic fitted to the first (last) five samples is differentiated there. A longer
window smooths more noise at the cost of resolving less of a fast response.

NaN samples (a gap in the data) are never bridged: each stretch of finite samples is
differentiated on its own.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.signal import savgol_filter

from gffsim.errors import InputError

__all__ = ["smoothed_derivative"]


def smoothed_derivative(
    values: ArrayLike, dt_s: float, *, window: int = 5, polyorder: int = 2
) -> NDArray[np.float64]:
    """Time derivative by a local least-squares polynomial (SIDPAC ``deriv``; K&M ch. 11).

    Parameters
    ----------
    values
        Samples x_k at a uniform interval, shape ``(N,)`` [any unit]; NaN inside gaps.
    dt_s
        Sample interval [s], > 0.
    window
        Samples in each local fit, odd, 3 to 1001, more than ``polyorder``; 5 is SIDPAC's.
    polyorder
        Degree of the local polynomial, 1 to 5 and below ``window``; 2 is SIDPAC's.

    Returns
    -------
    numpy.ndarray
        dx/dt at each sample [unit/s], shape ``(N,)``. NaN where ``values`` is NaN and on a
        finite stretch of a single sample; a stretch shorter than ``window`` is fitted with
        the longest odd window it holds.

    Raises
    ------
    InputError
        If ``values`` is not one-dimensional, ``dt_s`` is not positive and finite, or
        ``window``/``polyorder`` are out of range.
    """
    x = np.asarray(values, dtype=np.float64)
    if x.ndim != 1:
        raise InputError("smoothed_derivative: values must be one-dimensional")
    step = float(dt_s)
    if not (np.isfinite(step) and step > 0):
        raise InputError(f"smoothed_derivative: dt_s must be a positive time [s], got {dt_s}")
    if not (isinstance(window, int) and 3 <= window <= 1001 and window % 2 == 1):
        raise InputError(f"smoothed_derivative: window must be an odd count 3-1001, got {window}")
    if not (isinstance(polyorder, int) and 1 <= polyorder <= 5 and polyorder < window):
        raise InputError(
            f"smoothed_derivative: polyorder must be 1-5 and below the window, got {polyorder}"
        )
    result = np.full_like(x, np.nan)
    finite = np.isfinite(x).astype(np.int8)
    edges = np.diff(np.concatenate([[0], finite, [0]]))
    for start, stop in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True):
        length = int(stop - start)
        if length < 2:
            continue
        size = min(window, length if length % 2 else length - 1)
        if size < 3:  # two samples: their difference
            result[start:stop] = (x[start + 1] - x[start]) / step
            continue
        # mode="interp": at the ends, the fit to the first/last `size` samples (SIDPAC's ends)
        result[start:stop] = savgol_filter(
            x[start:stop], size, min(polyorder, size - 1), deriv=1, delta=step, mode="interp"
        )
    return result
