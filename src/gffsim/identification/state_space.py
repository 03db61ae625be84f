"""A user's state-space model, ``f(t, x, u, params)`` and ``g(t, x, u, params)``, for output error.

:class:`StateSpaceModel` integrates x' = f(t, x, u, params) on the data's own time grid with the
measured inputs u, and gives y = g(t, x, u, params) at every sample. It implements
:class:`~gffsim.identification.output_error.OutputErrorModel`, so that
:func:`~gffsim.identification.output_error.fit_output_error` estimates any subset of the named
parameters (the rest held), optionally the initial states of each manoeuvre and output biases.

The sensitivities ∂y/∂θ are finite differences taken by **one** vectorised integration of the
p + 1 (forward) or 2p + 1 (central) perturbed parameter sets: f and g receive a leading batch
axis. Output biases enter linearly and their sensitivities are exact (1).

Integrators (the second is SIDPAC's ``adamb3a``, which ``nldyn`` uses):

- ``"rk4"``: classical Runge-Kutta, one step per sample interval, the inputs at the interval's
  midpoint interpolated (linear) or held (zoh);
- ``"ab3"``: SIDPAC's scheme, two midpoint Runge-Kutta (RK2) start steps, then third-order
  Adams-Bashforth with weights 23/12, −16/12, 5/12; one evaluation of f per sample, and g at a
  sample sees the same state as that evaluation. Needs a uniform grid.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError
from gffsim.identification.output_error import ModelDivergedError

__all__ = ["StateSpaceModel"]

Function = Callable[[Any, NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]], Any]

INTEGRATORS = ("rk4", "ab3")
INTERPOLATIONS = ("linear", "zoh")
DIFFERENCES = ("central", "forward")
# the perturbation of a parameter: SIDPAC mnr's 1 % of |θ| in total, or 1e-4 where |θ| <= 1e-4
RELATIVE_STEP = 0.01
ABSOLUTE_STEP = 1e-4


def _as_list(value: Any, what: str) -> list[NDArray[np.float64]]:
    if isinstance(value, (list, tuple)):
        return [np.asarray(item, dtype=float) for item in value]
    return [np.asarray(value, dtype=float)]


class StateSpaceModel:
    """A user's nonlinear state-space model on measured inputs, for output-error estimation.

    Write ``f`` and ``g`` with ``x[..., i]``, ``u[..., k]`` and ``params[..., j]`` and numpy's
    elementwise functions; they are then called with leading axes: ``f(t, x, u, params)`` with t
    a float, x (B, n), u (n_u,) and params (B, p_all), returning x' (B, n); ``g`` once per
    record with t (N, 1), x (N, B, n), u (N, 1, n_u) and params (B, p_all), returning
    y (N, B, n_o). With ``vectorized=False`` both are called with one state (n,), one input
    (n_u,) and one parameter vector (p_all,) at a time (slow).

    Parameters
    ----------
    f
        The state derivative f(t, x, u, params) -> x', in state units per second.
    g
        The outputs g(t, x, u, params) -> y, in the units of the measured outputs.
    x0
        The initial state (n,), or one per manoeuvre (a list, or an array (K, n)).
    t_s
        The sample times in s (N,), increasing, or a list of them, one per manoeuvre.
    inputs
        The measured inputs on the same samples (N, n_u) (or (N,) for one), or a list.
    parameters
        Every model parameter by name, with its value (the fixed ones at their held values,
        the estimated ones at their starting values); ``params[..., j]`` is the j-th of this
        mapping's order.
    estimate
        The names of the parameters to estimate (None: all of ``parameters``).
    output_names
        The names of g's outputs (None: y1, y2, ...).
    state_names
        The names of the states, used by ``estimate_initial_state`` (None: x1, x2, ...).
    estimate_initial_state
        True to estimate every state's initial value of every manoeuvre, or the names of the
        states whose initial values are estimated; the parameters are named
        ``initial_<state>`` (``initial_<state>[k]`` for manoeuvre k of several).
    output_biases
        Names of outputs that get an additive bias ``bias_<output>`` (output unit), common to all
        manoeuvres, started at 0.
    integrator
        ``"rk4"`` or ``"ab3"`` (SIDPAC's RK2 start and third-order Adams-Bashforth).
    interpolation
        Inputs between samples: ``"linear"`` (the mean of the two neighbours at a midpoint, as
        SIDPAC) or ``"zoh"`` (held from the sample before).
    difference
        ``"central"`` (2p + 1 runs, SIDPAC's choice) or ``"forward"`` (p + 1 runs).
    relative_step
        Total width of a parameter's perturbation as a fraction of |θ_j| (0.01: ±0.5 % for
        central differences); 1e-8 to 0.5.
    absolute_step
        The width used where |θ_j| is under ``absolute_step``; in the parameter's unit, > 0.
    vectorized
        False if f and g accept one parameter set at a time.
    """

    def __init__(
        self,
        f: Function,
        g: Function,
        x0: ArrayLike | Sequence[ArrayLike],
        t_s: ArrayLike | Sequence[ArrayLike],
        inputs: ArrayLike | Sequence[ArrayLike],
        *,
        parameters: Mapping[str, float],
        estimate: Sequence[str] | None = None,
        output_names: Sequence[str] | None = None,
        state_names: Sequence[str] | None = None,
        estimate_initial_state: bool | Sequence[str] = False,
        output_biases: Sequence[str] = (),
        integrator: str = "rk4",
        interpolation: str = "linear",
        difference: str = "central",
        relative_step: float = RELATIVE_STEP,
        absolute_step: float = ABSOLUTE_STEP,
        vectorized: bool = True,
    ) -> None:
        if integrator not in INTEGRATORS:
            raise InputError(
                f"integrator must be one of {', '.join(INTEGRATORS)}, not {integrator!r}"
            )
        if interpolation not in INTERPOLATIONS:
            raise InputError(
                f"interpolation must be one of {', '.join(INTERPOLATIONS)}, not {interpolation!r}"
            )
        if difference not in DIFFERENCES:
            raise InputError(
                f"difference must be one of {', '.join(DIFFERENCES)}, not {difference!r}"
            )
        if not 1e-8 <= float(relative_step) <= 0.5:
            raise InputError(f"relative_step must be 1e-8 to 0.5, not {relative_step}")
        if not (np.isfinite(absolute_step) and absolute_step > 0.0):
            raise InputError(f"absolute_step must be a positive number, not {absolute_step}")
        self.f = f
        self.g = g
        self.integrator = integrator
        self.interpolation = interpolation
        self.difference = difference
        self.relative_step = float(relative_step)
        self.absolute_step = float(absolute_step)
        self.vectorized = bool(vectorized)
        self.measured: NDArray[np.float64] | None = None  # set by from_flight_data

        times = _as_list(t_s, "t_s")
        controls = _as_list(inputs, "inputs")
        if isinstance(t_s, (list, tuple)):
            # several manoeuvres: one initial state each
            if isinstance(x0, (list, tuple)):
                starts = [np.asarray(item, dtype=float).reshape(-1) for item in x0]
            else:
                starts = list(np.atleast_2d(np.asarray(x0, dtype=float)))
        else:
            starts = [np.asarray(x0, dtype=float).reshape(-1)]
        if len(times) != len(controls):
            raise InputError(f"t_s has {len(times)} manoeuvres but inputs has {len(controls)}")
        if len(starts) == 1 and len(times) > 1:
            raise InputError(
                f"x0 gives one initial state for {len(times)} manoeuvres; give one each"
            )
        if len(starts) != len(times):
            raise InputError(f"x0 has {len(starts)} initial states for {len(times)} manoeuvres")
        n_states = starts[0].size
        if n_states == 0:
            raise InputError("x0 is empty; the model needs at least one state")
        self.t_s: list[NDArray[np.float64]] = []
        self.inputs: list[NDArray[np.float64]] = []
        for k, (t, u) in enumerate(zip(times, controls, strict=True)):
            label = f"manoeuvre {k}" if len(times) > 1 else "the data"
            t = t.reshape(-1)
            if t.size < 3:
                raise InputError(f"t_s of {label} has {t.size} samples; at least 3 are needed")
            if not np.isfinite(t).all() or (np.diff(t) <= 0.0).any():
                raise InputError(f"t_s of {label} must be finite and increasing")
            if u.ndim == 1:
                u = u[:, None]
            if u.ndim != 2 or u.shape[0] != t.size:
                raise InputError(
                    f"inputs of {label} have shape {u.shape}; expected ({t.size}, inputs)"
                )
            if not np.isfinite(u).all():
                raise InputError(f"inputs of {label} have NaN or inf; fill or cut the gap first")
            if integrator == "ab3":
                step = np.diff(t)
                if np.ptp(step) > 1e-6 * step.mean():
                    raise InputError(f"the ab3 integrator needs a uniform time grid ({label})")
            self.t_s.append(t)
            self.inputs.append(u)
        n_inputs = self.inputs[0].shape[1]
        if any(u.shape[1] != n_inputs for u in self.inputs):
            raise InputError("every manoeuvre must have the same inputs")
        for k, start in enumerate(starts):
            if start.size != n_states or not np.isfinite(start).all():
                raise InputError(f"x0 of manoeuvre {k} must be {n_states} finite numbers")
        self.x0 = [start.copy() for start in starts]
        self.state_names = (
            tuple(state_names)
            if state_names is not None
            else tuple(f"x{i + 1}" for i in range(n_states))
        )
        if len(self.state_names) != n_states:
            raise InputError(f"state_names has {len(self.state_names)} names for {n_states} states")

        names = list(parameters)
        if len(set(names)) != len(names):
            raise InputError("parameter names must be unique")
        values = np.array([float(parameters[name]) for name in names])
        if not np.isfinite(values).all():
            bad = names[int(np.flatnonzero(~np.isfinite(values))[0])]
            raise InputError(f"parameter {bad} must be a finite number")
        self.all_parameter_names = tuple(names)
        self.values = values
        chosen = list(names) if estimate is None else list(estimate)
        for name in chosen:
            if name not in names:
                raise InputError(
                    f"unknown parameter {name!r} to estimate; the model has {', '.join(names)}"
                )
        if len(set(chosen)) != len(chosen):
            raise InputError("a parameter is named twice in estimate")
        self.estimated_index = np.array([names.index(name) for name in chosen], dtype=int)

        if estimate_initial_state is True:
            initial = list(range(n_states))
        elif estimate_initial_state is False:
            initial = []
        else:
            initial = []
            for name in estimate_initial_state:
                if name not in self.state_names:
                    raise InputError(
                        f"unknown state {name!r} in estimate_initial_state; "
                        f"the states are {', '.join(self.state_names)}"
                    )
                initial.append(self.state_names.index(name))
        self.initial_index = np.array(initial, dtype=int)

        self.segments = []
        start_row = 0
        for t in self.t_s:
            self.segments.append((start_row, start_row + t.size))
            start_row += t.size
        self.n_samples = start_row
        probe = self._outputs_batch(values[None, :], [x[None, :] for x in self.x0])
        n_outputs = probe.shape[2]
        self.output_names = (
            tuple(output_names)
            if output_names is not None
            else tuple(f"y{i + 1}" for i in range(n_outputs))
        )
        if len(self.output_names) != n_outputs:
            raise InputError(
                f"output_names has {len(self.output_names)} names; g gives {n_outputs}"
            )
        for name in output_biases:
            if name not in self.output_names:
                raise InputError(
                    f"unknown output {name!r} in output_biases; "
                    f"the outputs are {', '.join(self.output_names)}"
                )
        self.bias_index = np.array(
            [self.output_names.index(name) for name in output_biases], dtype=int
        )

        several = len(self.t_s) > 1
        initial_names = [
            f"initial_{self.state_names[i]}" + (f"[{k}]" if several else "")
            for k in range(len(self.t_s))
            for i in self.initial_index
        ]
        self.parameter_names = (
            tuple(chosen)
            + tuple(initial_names)
            + tuple(f"bias_{self.output_names[j]}" for j in self.bias_index)
        )

    @classmethod
    def from_flight_data(
        cls,
        f: Function,
        g: Function,
        data: Any,
        *,
        inputs: Sequence[str],
        parameters: Mapping[str, float],
        x0: ArrayLike | Sequence[ArrayLike] | None = None,
        **options: Any,
    ) -> StateSpaceModel:
        """The model on the time base and channels of flight data (one record or several).

        The inputs are the named channels (SI, see ``gffsim.flightdata.CHANNEL_UNITS``);
        ``measured`` is then set to the channels named like the outputs, when the data have
        them, ready for :func:`~gffsim.identification.output_error.fit_output_error`.

        Parameters
        ----------
        f, g
            The state derivative and the outputs, as for :class:`StateSpaceModel`.
        data
            A :class:`~gffsim.flightdata.FlightData`, or a list of them (one per manoeuvre).
        inputs
            The channel names that make up u, in order.
        parameters
            Every model parameter by name with its value, as for :class:`StateSpaceModel`.
        x0
            The initial state(s); None: the first sample of the channels named like the states
            (``state_names`` is then required).
        **options
            Any other keyword of :class:`StateSpaceModel` (``estimate``, ``output_names``,
            ``state_names``, ``output_biases``, ``integrator``, ...).

        Returns
        -------
        StateSpaceModel
            With ``measured`` (N, n_o) set when every output is a channel of the data.

        Raises
        ------
        InputError
            When a channel is missing (named, with the log message that would carry it) or an
            input has a gap.
        """
        records = list(data) if isinstance(data, (list, tuple)) else [data]
        if not records:
            raise InputError("no flight data given")
        if not inputs:
            raise InputError("inputs must name at least one channel")
        times = [np.asarray(record.time_s, dtype=float) for record in records]
        controls = [
            np.column_stack([np.asarray(record.channel(name), dtype=float) for name in inputs])
            for record in records
        ]
        for k, (record, u) in enumerate(zip(records, controls, strict=True)):
            bad = ~np.isfinite(u)
            if bad.any():
                column = int(np.flatnonzero(bad.any(axis=0))[0])
                first = int(np.flatnonzero(bad[:, column])[0])
                raise InputError(
                    f"input channel {inputs[column]} of {getattr(record, 'source', f'record {k}')} "
                    f"has a gap at {times[k][first]:.3f} s; choose a window without it"
                )
        if x0 is None:
            states = options.get("state_names")
            if states is None:
                raise InputError("give x0, or state_names that are channels of the data")
            starts = [
                np.array([float(record.channel(name)[0]) for name in states]) for record in records
            ]
            x0 = starts if len(records) > 1 else starts[0]
        several = len(records) > 1
        model = cls(
            f,
            g,
            x0,
            times if several else times[0],
            controls if several else controls[0],
            parameters=parameters,
            **options,
        )
        if all(name in record for record in records for name in model.output_names):
            model.measured = np.concatenate(
                [
                    np.column_stack([record.channel(name) for name in model.output_names])
                    for record in records
                ]
            )
        return model

    # -- the parameter vector θ = [estimated parameters, initial states, output biases] ----------
    @property
    def theta0(self) -> NDArray[np.float64]:
        """The starting θ: the estimated parameters' values, the given x0, zero biases."""
        initial = [x[self.initial_index] for x in self.x0]
        return np.concatenate(
            [self.values[self.estimated_index], *initial, np.zeros(self.bias_index.size)]
        )

    def _split(
        self, theta: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], list[NDArray[np.float64]], NDArray[np.float64]]:
        """θ (B, p) -> params (B, p_all), initial states per manoeuvre (B, n), biases (B, n_b)."""
        b = theta.shape[0]
        p_est = self.estimated_index.size
        n_init = self.initial_index.size
        params = np.repeat(self.values[None, :], b, axis=0)
        params[:, self.estimated_index] = theta[:, :p_est]
        starts = []
        offset = p_est
        for x in self.x0:
            start = np.repeat(x[None, :], b, axis=0)
            start[:, self.initial_index] = theta[:, offset : offset + n_init]
            offset += n_init
            starts.append(start)
        return params, starts, theta[:, offset:]

    def parameter_values(self, theta: ArrayLike) -> dict[str, float]:
        """Every model parameter by name at ``theta`` (the held ones at their values).

        Parameters
        ----------
        theta
            The estimated parameters (p,), in the order of ``parameter_names``.

        Returns
        -------
        dict
            Name -> value for ``parameters`` (the mapping given to the model).
        """
        params, _, _ = self._split(self._theta(theta)[None, :])
        return dict(zip(self.all_parameter_names, map(float, params[0]), strict=True))

    def _theta(self, theta: ArrayLike) -> NDArray[np.float64]:
        array = np.asarray(theta, dtype=float).reshape(-1)
        if array.size != len(self.parameter_names):
            raise InputError(
                f"theta has {array.size} values for {len(self.parameter_names)} parameters"
            )
        return array

    # -- integration ---------------------------------------------------------------------------
    def _f(self, t: float, x: NDArray, u: NDArray, params: NDArray) -> NDArray:
        if self.vectorized:
            xdot = np.asarray(self.f(t, x, u, params), dtype=float)
        else:
            xdot = np.array(
                [np.asarray(self.f(t, x[i], u, params[i]), dtype=float) for i in range(x.shape[0])]
            )
        if xdot.shape != x.shape:
            raise InputError(f"f returned shape {xdot.shape}; expected {x.shape} (batch, states)")
        return xdot

    def _g(self, t: NDArray, x: NDArray, u: NDArray, params: NDArray) -> NDArray:
        """y (N, B, n_o) for a whole record: t (N,), x (N, B, n), u (N, n_u), params (B, p_all)."""
        if self.vectorized:
            y = np.asarray(self.g(t[:, None], x, u[:, None, :], params), dtype=float)
            if y.ndim == 2 and y.shape == x.shape[:2]:
                y = y[:, :, None]
            if y.ndim != 3 or y.shape[:2] != x.shape[:2]:
                raise InputError(
                    f"g returned shape {y.shape}; expected (samples {x.shape[0]}, batch "
                    f"{x.shape[1]}, outputs)"
                )
            return y
        rows = [
            [
                np.atleast_1d(np.asarray(self.g(t[i], x[i, b], u[i], params[b]), dtype=float))
                for b in range(x.shape[1])
            ]
            for i in range(x.shape[0])
        ]
        return np.array(rows)

    def _integrate(self, k: int, params: NDArray, start: NDArray) -> NDArray:
        """States (N, B, n) of manoeuvre k for params (B, p_all) from start (B, n)."""
        t = self.t_s[k]
        u = self.inputs[k]
        n = t.size
        states = np.empty((n, *start.shape))
        states[0] = start
        x = start
        if self.interpolation == "linear":
            u_mid = 0.5 * (u[:-1] + u[1:])
            u_end = u[1:]
        else:
            u_mid = u[:-1]
            u_end = u[:-1]
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            if self.integrator == "rk4":
                for i in range(n - 1):
                    h = t[i + 1] - t[i]
                    k1 = self._f(t[i], x, u[i], params)
                    k2 = self._f(t[i] + 0.5 * h, x + 0.5 * h * k1, u_mid[i], params)
                    k3 = self._f(t[i] + 0.5 * h, x + 0.5 * h * k2, u_mid[i], params)
                    k4 = self._f(t[i + 1], x + h * k3, u_end[i], params)
                    x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
                    states[i + 1] = x
            else:
                # SIDPAC adamb3a: two RK2 (midpoint) start steps, then Adams-Bashforth 3
                h = float(t[1] - t[0])
                history: list[NDArray] = []
                for i in range(n - 1):
                    d = self._f(t[i], x, u[i], params)
                    if i < 2:
                        x = x + h * self._f(t[i] + 0.5 * h, x + 0.5 * h * d, u_mid[i], params)
                        history.insert(0, d)
                    else:
                        x = x + h * (
                            (23.0 / 12.0) * d
                            - (16.0 / 12.0) * history[0]
                            + (5.0 / 12.0) * history[1]
                        )
                        history = [d, history[0]]
                    states[i + 1] = x
        return states

    def _outputs_batch(self, params: NDArray, starts: list[NDArray]) -> NDArray:
        """y (N_total, B, n_o) over all manoeuvres for params (B, p_all)."""
        pieces = []
        for k, start in enumerate(starts):
            states = self._integrate(k, params, start)
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                pieces.append(self._g(self.t_s[k], states, self.inputs[k], params))
        return np.concatenate(pieces, axis=0)

    def _run(self, theta_batch: NDArray) -> NDArray:
        params, starts, biases = self._split(theta_batch)
        y = self._outputs_batch(params, starts)
        if self.bias_index.size:
            y[:, :, self.bias_index] += biases[None, :, :]
        if not np.isfinite(y).all():
            raise ModelDivergedError("the model's outputs are not finite")
        return y

    # -- the OutputErrorModel interface ----------------------------------------------------------
    def outputs(self, theta: ArrayLike) -> NDArray[np.float64]:
        """The model outputs (N, n_o) at ``theta``, all manoeuvres one after the other.

        Parameters
        ----------
        theta
            The estimated parameters (p,), in the order of ``parameter_names``.

        Returns
        -------
        numpy.ndarray
            y in the output units, rows of the manoeuvres in ``segments`` order.

        Raises
        ------
        ModelDivergedError
            When the integration gives non-finite values.
        """
        return self._run(self._theta(theta)[None, :])[:, 0, :]

    def sensitivities(self, theta: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The outputs and ∂y/∂θ by one vectorised run of the perturbed parameter sets.

        Central differences [y(θ + δ_j/2) − y(θ − δ_j/2)]/δ_j with δ_j = ``relative_step``·|θ_j|
        (``absolute_step`` where |θ_j| is smaller), SIDPAC ``mnr``; forward differences
        [y(θ + δ_j) − y(θ)]/δ_j. Biases are exact.

        Parameters
        ----------
        theta
            The estimated parameters (p,), in the order of ``parameter_names``.

        Returns
        -------
        tuple of numpy.ndarray
            y (N, n_o) and ∂y/∂θ (N, n_o, p), per unit of each parameter.

        Raises
        ------
        ModelDivergedError
            When any of the perturbed runs gives non-finite values.
        """
        theta = self._theta(theta)
        p = theta.size
        n_bias = self.bias_index.size
        n_run = p - n_bias  # biases need no run: ∂y_j/∂b_j = 1
        width = np.where(
            np.abs(theta) > self.absolute_step,
            self.relative_step * np.abs(theta),
            self.absolute_step,
        )
        eye = np.eye(p)[:n_run]
        if self.difference == "central":
            batch = np.vstack(
                [
                    theta[None, :],
                    theta + 0.5 * width[:n_run, None] * eye,
                    theta - 0.5 * width[:n_run, None] * eye,
                ]
            )
            y = self._run(batch)
            derivative = (y[:, 1 : 1 + n_run] - y[:, 1 + n_run :]) / width[None, :n_run, None]
        else:
            batch = np.vstack([theta[None, :], theta + width[:n_run, None] * eye])
            y = self._run(batch)
            derivative = (y[:, 1:] - y[:, :1]) / width[None, :n_run, None]
        n, _, n_o = y.shape
        s = np.zeros((n, n_o, p))
        s[:, :, :n_run] = np.transpose(derivative, (0, 2, 1))
        for column, j in enumerate(self.bias_index):
            s[:, j, n_run + column] = 1.0
        return y[:, 0, :], s
