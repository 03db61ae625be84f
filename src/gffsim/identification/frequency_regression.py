"""Frequency-domain equation error for a linear state-space model (K&M ch. 7; SIDPAC fdoe's start).

For the short period the state equations are

    alpha_dot = Z_alpha alpha + Z_q q + Z_de de (+ bias)
    q_dot     = M_alpha alpha + M_q q + M_de de (+ bias)

in perturbations from the first sample. Each equation is a complex linear regression of the
finite Fourier transform of the state derivative on the transforms of the regressors,
frequency by frequency over a band (K&M ch. 7). The derivative is not differentiated
numerically: integration by parts gives its transform exactly from the state's,

    F[x_dot](omega) = j omega X(omega) + x(T) exp(-j omega T) - x(0),

and a constant bias b in the equation contributes b (1 - exp(-j omega T)) / (j omega), its own
regressor. The transforms are those of :mod:`gffsim.identification.fourier` (chirp-z, cubic
endpoint correction). The regression is :func:`gffsim.identification.regression.least_squares`
with complex data, which solves Re(X^H X) theta = Re(X^H z) (note §1) and gives s^2 [Re(X^H
X)]^-1 standard errors. Any states and regressors may be given: with airspeed and theta among
the regressors the rows of the full longitudinal A and B matrices are estimated.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError, shown
from gffsim.identification.fourier import finite_fourier_transform, frequency_grid_hz

if TYPE_CHECKING:  # annotations only
    from gffsim.flightdata.data import FlightData
    from gffsim.identification.regression import RegressionResult

__all__ = [
    "SHORT_PERIOD_INPUTS",
    "SHORT_PERIOD_STATES",
    "StateSpaceFit",
    "fit_short_period",
    "fit_state_equations",
]

SHORT_PERIOD_STATES = ("alpha_rad", "pitch_rate_radps")
SHORT_PERIOD_INPUTS = ("elevator_rad",)
BIAS = "bias"


@dataclass(frozen=True)
class StateSpaceFit:
    """Estimated rows of dx/dt = A x + B u, one regression per state equation.

    Attributes
    ----------
    state_names
        The states whose equations were fitted (the rows), in order.
    regressor_names
        The regressors of every equation (states and inputs), in order, without the bias.
    input_names
        Which regressors are inputs (their coefficients form B).
    equations
        State name -> its regression result (``.parameters`` gives value and standard error
        per regressor, ``"bias"`` last when fitted).
    frequencies_hz
        The frequencies of the fit [Hz].
    """

    state_names: tuple[str, ...]
    regressor_names: tuple[str, ...]
    input_names: tuple[str, ...]
    equations: Mapping[str, RegressionResult]
    frequencies_hz: NDArray[np.float64]

    def _matrix(self, names: Sequence[str], errors: bool) -> NDArray[np.float64]:
        rows = []
        for state in self.state_names:
            estimates = self.equations[state].parameters
            rows.append([estimates[n].std_error if errors else estimates[n].value for n in names])
        return np.array(rows, dtype=float).reshape(len(self.state_names), len(names))

    @property
    def state_regressors(self) -> tuple[str, ...]:
        """The regressors that are states (the columns of :attr:`A`)."""
        return tuple(n for n in self.regressor_names if n not in self.input_names)

    @property
    def A(self) -> NDArray[np.float64]:
        """Coefficients of the state regressors, shape ``(n_equations, n_state_regressors)``."""
        return self._matrix(self.state_regressors, errors=False)

    @property
    def B(self) -> NDArray[np.float64]:
        """Coefficients of the inputs, shape ``(n_equations, n_inputs)``."""
        return self._matrix(self.input_names, errors=False)

    @property
    def A_std_error(self) -> NDArray[np.float64]:
        """Standard errors of :attr:`A`."""
        return self._matrix(self.state_regressors, errors=True)

    @property
    def B_std_error(self) -> NDArray[np.float64]:
        """Standard errors of :attr:`B`."""
        return self._matrix(self.input_names, errors=True)

    def summary(self) -> dict[str, object]:
        """Every equation's coefficients and errors as plain data."""
        return {
            state: {
                name: {"value": e.value, "std_error": e.std_error}
                for name, e in self.equations[state].parameters.items()
            }
            for state in self.state_names
        }


def fit_state_equations(
    signals: Mapping[str, ArrayLike],
    dt_s: float,
    *,
    states: Sequence[str] = SHORT_PERIOD_STATES,
    regressors: Sequence[str] | None = None,
    inputs: Sequence[str] = SHORT_PERIOD_INPUTS,
    band_hz: tuple[float, float] = (0.1, 2.0),
    frequency_step_hz: float | None = None,
    bias: bool = True,
) -> StateSpaceFit:
    """Fit the state equations dx_i/dt = sum_r theta_ir x_r by frequency-domain equation error.

    Parameters
    ----------
    signals
        Channel name -> samples on one uniform grid, shape ``(N,)`` each [SI, rad]; must hold
        every state and regressor.
    dt_s
        Sample interval [s], positive.
    states
        The states whose equations are fitted (default alpha and pitch rate).
    regressors
        The regressors of every equation; default the states then the inputs.
    inputs
        Which regressors are inputs (default the elevator), for :attr:`StateSpaceFit.B`.
    band_hz
        The band (low, high) [Hz], 0 < low < high < Nyquist; the model should cover it.
    frequency_step_hz
        Grid spacing [Hz]; default a quarter of the record's resolution 1 / T.
    bias
        Fit a constant term in each equation.

    Returns
    -------
    StateSpaceFit

    Raises
    ------
    InputError
        For a missing or non-finite channel, channels of different lengths, a bad band, or
        fewer frequencies than parameters.
    """
    from gffsim.identification.regression import least_squares

    regressors = (*states, *inputs) if regressors is None else tuple(regressors)
    inputs = tuple(n for n in inputs if n in regressors)
    names = tuple(dict.fromkeys((*states, *regressors)))
    if not states or not regressors:
        raise InputError("give at least one state equation and one regressor")
    columns = {}
    for name in names:
        if name not in signals:
            raise InputError(
                f"no channel '{shown(name)}' for the state equations; the data have "
                f"{', '.join(signals)}"
            )
        columns[name] = np.asarray(signals[name], dtype=float).reshape(-1)
    lengths = {c.size for c in columns.values()}
    if len(lengths) != 1:
        raise InputError("the channels of the state equations differ in length")
    n = lengths.pop()
    if n < 8:
        raise InputError(f"the state equations need 8 samples or more (got {n})")
    if not (np.isfinite(dt_s) and dt_s > 0):
        raise InputError(f"dt_s = {dt_s:g} s must be positive")
    for name, values in columns.items():
        if not np.all(np.isfinite(values)):
            raise InputError(f"channel '{shown(name)}' has a value that is not finite (a gap?)")
    length_s = (n - 1) * dt_s
    step = 0.25 / length_s if frequency_step_hz is None else float(frequency_step_hz)
    low, high = (float(b) for b in band_hz)
    if not (np.isfinite(low) and np.isfinite(high) and 0 < low < high < 0.5 / dt_s):
        raise InputError(
            f"band {low:g} to {high:g} Hz must satisfy 0 < low < high < the Nyquist "
            f"frequency {0.5 / dt_s:g} Hz"
        )
    f = frequency_grid_hz(low, high, step)
    p = len(regressors) + int(bias)
    if f.size <= p:
        raise InputError(f"{f.size} frequencies are too few for {p} parameters; widen the band")
    matrix = np.column_stack([columns[name] - columns[name][0] for name in names])
    transforms = finite_fourier_transform(matrix, dt_s, f)  # perturbations from the first sample
    omega = 2 * np.pi * f
    x_cols = [transforms[:, names.index(r)] for r in regressors]
    regressor_names = list(regressors)
    if bias:  # the transform of a constant over [0, T]
        x_cols.append((1 - np.exp(-1j * omega * length_s)) / (1j * omega))
        regressor_names.append(BIAS)
    x = np.column_stack(x_cols)
    equations = {}
    for state in states:
        values = matrix[:, names.index(state)]
        # F[x_dot] = j omega X + x(T) exp(-j omega T) - x(0), integration by parts
        derivative = (
            1j * omega * transforms[:, names.index(state)]
            + values[-1] * np.exp(-1j * omega * length_s)
            - values[0]
        )
        equations[state] = least_squares(x, derivative, names=regressor_names, bias=False)
    return StateSpaceFit(
        state_names=tuple(states),
        regressor_names=tuple(regressors),
        input_names=inputs,
        equations=equations,
        frequencies_hz=f,
    )


def fit_short_period(
    data: FlightData,
    *,
    band_hz: tuple[float, float] = (0.1, 2.0),
    frequency_step_hz: float | None = None,
    regressors: Sequence[str] | None = None,
) -> StateSpaceFit:
    """The short-period alpha and q equations from flight data (K&M ch. 7).

    Parameters
    ----------
    data
        Flight data with ``alpha_rad``, ``pitch_rate_radps`` and ``elevator_rad`` (and any
        further regressors), without gaps over the record (take a window).
    band_hz
        The band [Hz] (see :func:`fit_state_equations`).
    frequency_step_hz
        Grid spacing [Hz]; default a quarter of 1 / T.
    regressors
        Default alpha, q and elevator; add ``airspeed_mps`` and ``theta_rad`` for the rows of
        the full longitudinal model.

    Returns
    -------
    StateSpaceFit

    Raises
    ------
    InputError
        For a channel missing from the data (naming it) or any error of
        :func:`fit_state_equations`.
    """
    wanted = (*SHORT_PERIOD_STATES, *SHORT_PERIOD_INPUTS) if regressors is None else regressors
    names = tuple(dict.fromkeys((*SHORT_PERIOD_STATES, *wanted)))
    signals = {name: data.channel(name) for name in names}
    return fit_state_equations(
        signals,
        data.dt_s,
        regressors=wanted,
        band_hz=band_hz,
        frequency_step_hz=frequency_step_hz,
    )
