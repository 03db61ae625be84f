"""Output sensitivities dy/dtheta for identification, by finite differences in one batched run.

For a parameter set (:class:`~gffsim.parameters.ParameterSet`) and a point theta of p values,
:func:`output_sensitivities` flies the nominal model and p (forward differences) or 2p (central
differences) perturbed copies, theta +- h_j e_j, as ONE batch of :func:`gffsim.batch.simulate_batch`
with full histories, and differences the outputs of the observation model
(:data:`gffsim.batch.OUTPUT_NAMES`):

- forward: dy/dtheta_j = (y(theta + h_j e_j) - y(theta)) / h_j, error O(h_j);
- central: dy/dtheta_j = (y(theta + h_j e_j) - y(theta - h_j e_j)) / (2 h_j), error O(h_j^2).

The step is h_j = ``relative_step`` * max(|theta_j|, 1) in theta's unit (SI, rad), or given.
Every run shares the fixed RK4 grid, so the outputs are smooth functions of theta and the
differences carry no step-size control noise: at the default 1e-6 a central difference is
converged to 1e-7 of the sensitivity or better on the GFF's doublet (the tests compare step
sizes); below about 1e-7 rounding takes over.

The start is held fixed by default (the state and base inputs of a trim of the base aircraft,
or a state given): dy/dtheta is then the derivative at a fixed initial condition, as an output
error fit with the initial state known uses it. With ``retrim=True`` each perturbed model starts
from its own trim at the start's airspeed, altitude and flight-path angle
(:func:`gffsim.trim.trim_batch`), so the sensitivity includes how the trim itself moves.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.aircraft.model import Aircraft
from gffsim.errors import InputError, NoSolutionError, shown
from gffsim.trim import TrimResult, trim_batch

if TYPE_CHECKING:  # annotations only
    from gffsim.inputs import PiecewiseConstant, Sampled
    from gffsim.parameters import ParameterSet

__all__ = ["SCHEMES", "Sensitivities", "output_sensitivities"]

SCHEMES = ("central", "forward")
RELATIVE_STEP_RANGE = (1e-10, 1e-2)  # relative finite-difference step [-]
MAX_BYTES = 2**30  # the runs' histories and the sensitivities together [bytes]


@dataclass(frozen=True)
class Sensitivities:
    """Output sensitivities of one model at one point theta.

    Attributes
    ----------
    time_s
        Times of the samples [s], shape ``(n,)``.
    output_names
        The outputs y, in the order of the second axis (names of
        :data:`gffsim.batch.OUTPUT_NAMES`, with their units).
    parameter_names
        The parameters theta, in the order of the last axis (names with units, as
        :attr:`gffsim.parameters.ParameterSet.names`).
    theta
        The point [theta's units: SI, rad], shape ``(p,)``.
    steps
        The finite-difference step h_j of each parameter [theta's units], shape ``(p,)``.
    scheme
        ``"central"`` or ``"forward"``.
    nominal
        The outputs at theta, shape ``(n, n_outputs)`` [output units].
    dy_dtheta
        The sensitivities dy_i/dtheta_j, shape ``(n, n_outputs, p)`` [output unit per theta
        unit].
    """

    time_s: NDArray[np.float64]
    output_names: tuple[str, ...]
    parameter_names: tuple[str, ...]
    theta: NDArray[np.float64]
    steps: NDArray[np.float64]
    scheme: str
    nominal: NDArray[np.float64]
    dy_dtheta: NDArray[np.float64]

    def of(self, output: str, parameter: str) -> NDArray[np.float64]:
        """The history of one sensitivity dy/dtheta_j, shape ``(n,)``.

        Parameters
        ----------
        output
            An output name of :attr:`output_names` (``"alpha_rad"``).
        parameter
            A parameter name of :attr:`parameter_names` (``"Cm0"``).

        Returns
        -------
        numpy.ndarray
            [output unit per theta unit].

        Raises
        ------
        InputError
            For a name that is not there.
        """
        if output not in self.output_names:
            raise InputError(
                f"output '{shown(output)}' is not among {', '.join(self.output_names)}"
            )
        if parameter not in self.parameter_names:
            raise InputError(
                f"parameter '{shown(parameter)}' is not among {', '.join(self.parameter_names)}"
            )
        return self.dy_dtheta[
            :, self.output_names.index(output), self.parameter_names.index(parameter)
        ]

    def relative(self) -> NDArray[np.float64]:
        """Sensitivities to a relative change, theta_j dy/dtheta_j, shape ``(n, n_outputs, p)``.

        Each column is then in the output's unit (per unit relative change of theta_j), so
        parameters of different units can be compared for identifiability.

        Returns
        -------
        numpy.ndarray
            [output units].
        """
        return self.dy_dtheta * self.theta


def _steps(
    parameter_set: ParameterSet,
    theta: NDArray[np.float64],
    relative_step: float,
    steps: ArrayLike | None,
) -> NDArray[np.float64]:
    if steps is not None:
        h = np.asarray(steps, dtype=float)
        if h.shape != theta.shape or not np.all(np.isfinite(h) & (h > 0)):
            raise InputError(
                f"steps must be {theta.size} positive numbers, one per parameter "
                f"({', '.join(parameter_set.names)})"
            )
        return h
    low, high = RELATIVE_STEP_RANGE
    if not (np.isfinite(relative_step) and low <= relative_step <= high):
        raise InputError(f"relative_step = {relative_step:g} is outside {low:g} to {high:g}")
    return relative_step * np.maximum(np.abs(theta), 1.0)


def _perturbed(
    parameter_set: ParameterSet, theta: NDArray[np.float64], h: NDArray[np.float64], scheme: str
) -> NDArray[np.float64]:
    """Theta of the nominal and perturbed models, shape (p + 1, p) or (2 p + 1, p)."""
    p = theta.size
    signs = (1.0, -1.0) if scheme == "central" else (1.0,)
    rows = [theta]
    for sign in signs:
        rows.extend(theta + sign * h * np.eye(p))
    for sign in signs:
        for j, parameter in enumerate(parameter_set.parameters):
            moved = theta[j] + sign * h[j]
            if not parameter.contains(moved):
                raise InputError(
                    f"parameter {parameter.name}: its step to {moved:.6g} leaves the plausible "
                    f"range {parameter.range_text()}; use a smaller step"
                )
    return np.array(rows)


def output_sensitivities(
    parameter_set: ParameterSet,
    base_aircraft: Aircraft,
    theta: ArrayLike,
    start: TrimResult | ArrayLike,
    duration_s: float,
    *,
    base_inputs: ArrayLike | None = None,
    elevator: PiecewiseConstant | Sampled | None = None,
    thrust: PiecewiseConstant | Sampled | None = None,
    retrim: bool = False,
    scheme: str = "central",
    relative_step: float = 1e-6,
    steps: ArrayLike | None = None,
    outputs: Sequence[str] | None = None,
    step_s: float = 0.01,
    history_every: int = 1,
    turbulence: str | None = None,
    seed: int | None = None,
    backend: str = "auto",
) -> Sensitivities:
    """Sensitivities dy/dtheta of the observation model's outputs over one flight.

    Parameters
    ----------
    parameter_set
        The parameters theta (:class:`~gffsim.parameters.ParameterSet`).
    base_aircraft
        A single aircraft; every value not in theta is its own.
    theta
        The point, shape ``(p,)`` [SI, rad], inside the plausible ranges (and so must be
        theta +- the steps).
    start
        A :class:`~gffsim.trim.TrimResult` (its state and inputs start every run; with
        ``retrim`` only its airspeed, altitude and flight-path angle are used), or a state of
        shape ``(6,)`` with ``base_inputs``.
    duration_s
        Length of the flight [s], positive.
    base_inputs
        Elevator [rad] and thrust [N] held, shape ``(2,)``; default the trim's. Not with
        ``retrim``.
    elevator, thrust
        Increments over the base inputs [rad], [N]: a manoeuvre or samples
        (:mod:`gffsim.inputs`), the same for every run; None holds the base.
    retrim
        Start each model from its own trim at the start's condition (see the module
        documentation); the default holds the start state and inputs fixed.
    scheme
        ``"central"`` (2p + 1 runs, error O(h^2)) or ``"forward"`` (p + 1 runs, error O(h)).
    relative_step
        h_j = relative_step * max(|theta_j|, 1) [-], from 1e-10 to 1e-2.
    steps
        The steps h_j themselves [theta's units], shape ``(p,)``, in place of
        ``relative_step``.
    outputs
        Which outputs of :data:`gffsim.batch.OUTPUT_NAMES`; None for all of them.
    step_s
        Fixed RK4 step [s] (see :func:`gffsim.batch.simulate_batch`).
    history_every
        Keep every k-th grid point, 1 or more.
    turbulence
        Dryden intensity (``"light"``, ``"moderate"``, ``"severe"``) or None; every run meets
        the same gusts (``seed``), so the differences see the parameters alone.
    seed
        Turbulence seed, with ``turbulence``.
    backend
        ``"auto"``, ``"numba"`` or ``"numpy"``, as for :func:`gffsim.batch.simulate_batch`.

    Returns
    -------
    Sensitivities
        ``dy_dtheta`` of shape ``(n_times, n_outputs, p)``, with the nominal outputs and the
        steps used.

    Raises
    ------
    InputError
        For a bad theta, step, scheme, output name or start, or a step that leaves a
        parameter's plausible range (naming it).
    NoSolutionError
        If a perturbed model cannot trim (with ``retrim``) or a run stops before the end
        (ground contact, alpha beyond its range, ...), naming the parameter and the reason.
    """
    from gffsim.batch import OUTPUT_NAMES, simulate_batch  # the batched engine, on first use

    if scheme not in SCHEMES:
        raise InputError(f"scheme = '{shown(scheme)}' must be one of {', '.join(SCHEMES)}")
    names = tuple(OUTPUT_NAMES) if outputs is None else tuple(outputs)
    unknown = [n for n in names if n not in OUTPUT_NAMES]
    if unknown or not names:
        raise InputError(
            f"unknown output '{shown(unknown[0] if unknown else '')}'; the outputs are "
            f"{', '.join(OUTPUT_NAMES)}"
        )
    for name, number in (("duration_s", duration_s), ("step_s", step_s)):
        if not (np.isfinite(number) and number > 0):
            raise InputError(f"{name} = {number:g} must be a positive number")
    point = parameter_set.check(theta)
    if point.ndim != 1:
        raise InputError(f"theta has shape {point.shape}; one point needs ({len(parameter_set)},)")
    h = _steps(parameter_set, point, relative_step, steps)
    thetas = _perturbed(parameter_set, point, h, scheme)
    # every run keeps all outputs of every kept sample, then the differences: bound them first
    samples = duration_s / step_s / max(int(history_every), 1) + 2
    need = (thetas.shape[0] * len(OUTPUT_NAMES) + point.size * len(names)) * samples * 8.0
    if need > MAX_BYTES:
        raise InputError(
            f"{thetas.shape[0]} runs of {samples:.3g} samples need {need / 2**30:.3g} GiB, more "
            f"than {MAX_BYTES / 2**30:g} GiB: raise history_every, shorten the run or use "
            "fewer parameters"
        )
    batch = parameter_set.batch(base_aircraft, thetas)
    labels = ["the nominal model"] + [
        f"{name} {sign} its step"
        for sign in (("+", "-") if scheme == "central" else ("+",))
        for name in parameter_set.names
    ]

    if retrim:
        if not isinstance(start, TrimResult):
            raise InputError("retrim needs a TrimResult as the start (its speed, height, path)")
        if base_inputs is not None:
            raise InputError("retrim sets each model's inputs from its trim: no base_inputs")
        trims = trim_batch(batch, start.airspeed_mps, start.altitude_m, start.gamma_rad)
        failed = np.flatnonzero(~trims.ok)
        if failed.size:
            k = int(failed[0])
            raise NoSolutionError(f"{labels[k]} does not trim: {trims.message[k]}")
        states, inputs = trims.states, trims.inputs
    elif isinstance(start, TrimResult):
        states = start.state
        inputs = start.inputs if base_inputs is None else np.asarray(base_inputs, dtype=float)
    else:
        if base_inputs is None:
            raise InputError("base_inputs (elevator_rad, thrust_N) are required with a state")
        states, inputs = np.asarray(start, dtype=float), np.asarray(base_inputs, dtype=float)
    count = thetas.shape[0]
    if np.shape(states) == (6,):
        states = np.tile(states, (count, 1))
    if np.shape(inputs) == (2,):
        inputs = np.tile(inputs, (count, 1))
    if turbulence is not None and seed is None:
        raise InputError("turbulence needs a seed (every run meets the same gusts)")

    flown = simulate_batch(
        batch,
        states,
        duration_s,
        base_inputs=inputs,
        elevator=elevator,
        thrust=thrust,
        turbulence=turbulence,
        seeds=None if turbulence is None else np.full(count, seed, dtype=np.int64),
        step_s=step_s,
        histories=count,
        history_every=history_every,
        backend=backend,
    )
    stopped = np.flatnonzero(~flown.completed)
    if stopped.size:
        k = int(stopped[0])
        raise NoSolutionError(
            f"{labels[k]} stopped at {flown.stop_time_s[k]:.3f} s of {duration_s:g} s "
            f"({flown.stop_reason[k]}); sensitivities need every run to reach the end"
        )
    columns = [OUTPUT_NAMES.index(n) for n in names]
    y = flown.histories[:, :, columns]  # (runs, n, n_outputs)
    p = point.size
    if scheme == "central":
        differences = (y[1 : p + 1] - y[p + 1 :]) / (2.0 * h[:, None, None])
    else:
        differences = (y[1 : p + 1] - y[0]) / h[:, None, None]
    return Sensitivities(
        time_s=flown.history_time_s.copy(),
        output_names=names,
        parameter_names=parameter_set.names,
        theta=point,
        steps=h,
        scheme=scheme,
        nominal=y[0].copy(),
        dy_dtheta=np.ascontiguousarray(np.moveaxis(differences, 0, -1)),
    )
