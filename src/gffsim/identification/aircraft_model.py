"""Output-error on gffsim's own aircraft: the nonlinear equations of motion as a model to fit.

:class:`AircraftModel` puts gffsim's longitudinal equations (COB-2021-1010 eqs 9-19, the
compiled batch engine of :mod:`gffsim.batch`) behind the output-error model protocol of
:mod:`gffsim.identification.output_error`:

- the estimated parameters are model-file names (``CD0``, ``CL0``, ``CL_alpha_per_rad``,
  ``Cm0``, ``Cm_alpha_per_rad``, ``Cm_q_per_rad``, ``Cm_delta_e_per_rad``,
  ``oswald_efficiency``) through :class:`gffsim.parameters.ParameterSet`; every other value
  stays at the model file's (for example a wind-tunnel CL_alpha held fixed, as the paper,
  COB-2021-1010 §5.2-6, proposes). ``thrust_N`` estimates a constant thrust for a log without
  a thrust channel;
- the measured inputs (the elevator, and the thrust, or the throttle through the aircraft's
  engine model) drive the model as zero-order-hold samples (:class:`gffsim.inputs.Sampled`);
- the outputs are named like flight-data channels (``airspeed_mps``, ``alpha_rad``,
  ``theta_rad``, ``pitch_rate_radps``, ``altitude_m``, ``nz_g``, ``a_x_mps2``, ``a_z_mps2``)
  and read from the observation model at the data's own samples;
- each manoeuvre starts from its data's first sample, or from an estimated initial state
  (``initial_<state>`` parameters, one set per manoeuvre); constant output biases
  (``bias_<output>``) are optional;
- the sensitivities dy/dtheta come from ONE :func:`gffsim.batch.simulate_batch` per
  manoeuvre of the p + 1 (forward differences, the default) or 2p + 1 (central) perturbed
  models, which share one fixed RK4 grid, so the differences carry no step-size noise
  (as :mod:`gffsim.sensitivity`). At the default step (1e-6 relative) a forward difference is
  within about 1e-6 of the derivative, far below what the Gauss-Newton step or the
  Cramer-Rao bounds feel, at half the runs of a central one. A bias enters linearly:
  dy/db = 1, no run needed.

A run that stops early (alpha beyond the model's range, the ground, too slow) raises
:class:`~gffsim.identification.output_error.ModelDivergedError`, on which the optimiser shortens
its step.
"""

from __future__ import annotations

import difflib
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.aircraft.model import Aircraft
from gffsim.errors import InputError, shown
from gffsim.flightdata.data import FlightData

if TYPE_CHECKING:  # annotations only
    from gffsim.identification.output_error import OutputErrorResult
    from gffsim.parameters import ParameterSet

__all__ = [
    "AERODYNAMIC",
    "AIRCRAFT_OUTPUTS",
    "ESTIMABLE",
    "AircraftIdentification",
    "AircraftModel",
    "check_estimate_names",
    "identify_aircraft",
]

AERODYNAMIC: tuple[str, ...] = (
    "CD0",
    "oswald_efficiency",
    "CL0",
    "CL_alpha_per_rad",
    "Cm0",
    "Cm_alpha_per_rad",
    "Cm_q_per_rad",
    "Cm_delta_e_per_rad",
)
"""The model file's aerodynamic coefficients (``[aerodynamics]``), in file order."""
ESTIMABLE: tuple[str, ...] = (*AERODYNAMIC, "thrust_N")
"""The names ``estimate`` accepts: the model file's aerodynamic coefficients, and a constant
thrust [N] for a log without a thrust channel."""

AIRCRAFT_OUTPUTS: dict[str, str] = {
    "airspeed_mps": "airspeed_mps",
    "alpha_rad": "alpha_rad",
    "theta_rad": "theta_rad",
    "pitch_rate_radps": "pitch_rate_radps",
    "altitude_m": "altitude_m",
    "nz_g": "nz_g",
    "a_x_mps2": "ax_mps2",
    "a_z_mps2": "az_mps2",
}
"""Flight-data channel -> the engine's output (:data:`gffsim.batch.OUTPUT_NAMES`) it is fitted
to."""

DEFAULT_OUTPUTS = ("airspeed_mps", "alpha_rad", "theta_rad", "pitch_rate_radps")
# the states that an estimated initial state holds (altitude and distance stay measured)
INITIAL_STATES = ("airspeed_mps", "alpha_rad", "theta_rad", "pitch_rate_radps")
_STATE_INDEX = {name: k for k, name in enumerate(INITIAL_STATES)}
MAX_MODEL_STEP_S = 0.01  # longest RK4 step [s]: 1e-9 rad in alpha on the GFF (docs/engine.md)
DEFAULT_RELATIVE_STEP = 1e-6  # finite-difference step h_j = 1e-6 max(|theta_j|, 0.01)
STEP_FLOOR = 0.01  # below it the step is absolute: a Cm_alpha of -0.012 gets 1.2e-8, not 1e-6
SCHEMES = ("central", "forward")
START_WINDOW_S = 0.2  # the first state: a straight line through the first 0.2 s of each channel


def _diverged(message: str) -> Exception:
    """The optimiser's ModelDivergedError (it shortens its step on it)."""
    from gffsim.identification.output_error import ModelDivergedError

    return ModelDivergedError(message)


def _first_value(time_s: NDArray[np.float64], values: NDArray[np.float64]) -> float:
    """A channel's value at the first sample, from a straight line fitted to its first
    :data:`START_WINDOW_S` (at least 3 samples): the noise of one sample would otherwise start
    the model off the measured flight (SIDPAC smooths the first state, xsmep; K&M ch. 11)."""
    inside = np.flatnonzero((time_s - time_s[0] <= START_WINDOW_S) & np.isfinite(values))
    if inside.size < 3 or inside[0] != 0:
        return float(values[0])
    _slope, intercept = np.polyfit(time_s[inside] - time_s[0], values[inside], 1)
    return float(intercept)


def check_estimate_names(names: Sequence[str]) -> None:
    """Refuse a name ``estimate`` does not know, listing the known ones.

    Parameters
    ----------
    names
        Names to estimate.

    Raises
    ------
    InputError
        One line naming the first unknown name, a close match, and :data:`ESTIMABLE`.
    """
    for name in names:
        if name not in ESTIMABLE:
            raise _unknown(name)


def _channel(data: FlightData, name: str) -> NDArray[np.float64]:
    """A channel, or one line naming it and the log message that would carry it."""
    if name in data:
        return data.channel(name)
    suffix = data.source.rsplit(".", 1)[-1].lower() if "." in data.source else ""
    carriers: Any = {}
    if suffix == "bin":
        from gffsim.flightdata.ardupilot import DATAFLASH_CARRIERS as carriers
    elif suffix == "ulg":
        from gffsim.flightdata.px4 import ULOG_CARRIERS as carriers
    return data.channel(name, carried_by=carriers.get(name))


def _unknown(name: str) -> InputError:
    close = difflib.get_close_matches(name, ESTIMABLE, n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    return InputError(
        f"unknown parameter '{shown(name)}'{hint}; the parameters that can be estimated are "
        f"{', '.join(ESTIMABLE)}"
    )


@dataclass(frozen=True)
class _Manoeuvre:
    """One stretch of flight data prepared for the engine (times from 0)."""

    label: str
    time_s: NDArray[np.float64]  # from 0 [s]
    measured: NDArray[np.float64]  # (n, n_o)
    start: NDArray[np.float64]  # the measured first state (6,)
    elevator_rad: NDArray[np.float64]
    power: NDArray[np.float64] | None  # thrust [N] or throttle [-] samples, None for a constant


class AircraftModel:
    """gffsim's aircraft as an output-error model: theta -> outputs at the data's samples.

    Parameters
    ----------
    aircraft
        The aircraft (a single one); every value not estimated is its own.
    data
        One manoeuvre or a list of them (:class:`~gffsim.flightdata.FlightData`, already cut
        to its time window). Each needs the output and input channels, and ``altitude_m``
        (for the air density) unless ``altitude_m`` is given.
    estimate
        Names of :data:`ESTIMABLE` to estimate, in theta's order.
    outputs
        Channels to fit, keys of :data:`AIRCRAFT_OUTPUTS`.
    inputs
        The measured inputs: ``("elevator_rad", "thrust_N")`` or ``("elevator_rad",
        "throttle")`` (through the aircraft's engine model, which it must have).
    estimate_initial_state
        Also estimate each manoeuvre's initial airspeed, alpha, theta and pitch rate
        (``initial_alpha_rad``, ...; with several manoeuvres ``initial_alpha_rad[2]`` for the
        second); otherwise they are the data's first samples.
    output_biases
        Outputs that get a constant bias ``bias_<output>`` [the output's unit], estimated.
    thrust_N
        A constant thrust [N] to hold when the data has no thrust channel (and ``thrust_N``
        is not estimated); also the start value of an estimated ``thrust_N``.
    altitude_m
        Start altitude [m] for data without ``altitude_m``.
    scheme
        Finite differences: ``"forward"`` (p + 1 runs, the default) or ``"central"``
        (2p + 1).
    initial_state
        The start airspeed [m/s], alpha [rad], theta [rad] and pitch rate [rad/s] of each
        manoeuvre, shape ``(4,)`` or ``(K, 4)``, in place of the data's first samples (for
        example a trim known from elsewhere); the start values when they are estimated.
    relative_step
        Step h_j = relative_step * max(|theta_j|, 0.01) [-], 1e-10 to 1e-2.
    step_s
        Longest RK4 step [s]; default the data's interval divided until it is at most 10 ms.
    backend
        ``"auto"``, ``"numba"`` or ``"numpy"`` (see :func:`gffsim.batch.simulate_batch`).
    balance_start
        Start the fit with the CL0 and Cm0 (those estimated) that balance the first sample as
        steady flight, not the model file's: an aircraft of small static stability flown from
        the data's first state with a Cm0 off by 0.005 can leave its alpha range within
        seconds. :attr:`prior` keeps the model file's values.

    Raises
    ------
    InputError
        For an unknown parameter, output or input name (listing the valid ones), a missing
        channel, a channel with a gap inside the window, or data whose manoeuvres have
        different sample intervals.
    """

    def __init__(
        self,
        aircraft: Aircraft,
        data: FlightData | Sequence[FlightData],
        estimate: Sequence[str],
        *,
        outputs: Sequence[str] = DEFAULT_OUTPUTS,
        inputs: Sequence[str] = ("elevator_rad", "thrust_N"),
        estimate_initial_state: bool = False,
        output_biases: Sequence[str] = (),
        thrust_N: float | None = None,
        altitude_m: float | None = None,
        scheme: str = "forward",
        initial_state: ArrayLike | None = None,
        relative_step: float = DEFAULT_RELATIVE_STEP,
        step_s: float | None = None,
        backend: str = "auto",
        balance_start: bool = True,
    ) -> None:
        from gffsim.parameters import ParameterSet

        if not isinstance(aircraft, Aircraft) or np.ndim(aircraft.mass_kg) != 0:
            raise InputError("the aircraft must be one Aircraft (gffsim.load_aircraft)")
        self.aircraft = aircraft
        manoeuvres = [data] if isinstance(data, FlightData) else list(data)
        if not manoeuvres or not all(isinstance(d, FlightData) for d in manoeuvres):
            raise InputError("data must be flight data (FlightData) or a list of them")
        if isinstance(estimate, str):
            estimate = [n for n in estimate.split(",") if n]
        names = [str(n).strip() for n in estimate]
        for name in names:
            if name not in ESTIMABLE:
                raise _unknown(name)
        if len(set(names)) != len(names):
            raise InputError(f"a parameter is named twice in {', '.join(names)}")
        if not names and not estimate_initial_state and not output_biases:
            raise InputError("give at least one parameter to estimate")
        self.estimate_thrust = "thrust_N" in names
        aero = [n for n in names if n != "thrust_N"]
        self._set: ParameterSet | None = ParameterSet(aero) if aero else None
        self.outputs_channels = tuple(outputs)
        for name in self.outputs_channels:
            if name not in AIRCRAFT_OUTPUTS:
                raise InputError(
                    f"unknown output '{shown(name)}'; the outputs are {', '.join(AIRCRAFT_OUTPUTS)}"
                )
        if not self.outputs_channels or len(set(self.outputs_channels)) != len(outputs):
            raise InputError("outputs must be distinct and at least one")
        inputs = tuple(inputs)
        if inputs not in (("elevator_rad", "thrust_N"), ("elevator_rad", "throttle")):
            raise InputError(
                f"inputs {', '.join(map(shown, inputs))}: use elevator_rad with thrust_N or "
                "with throttle"
            )
        self.engine = inputs[1] == "throttle"
        if self.engine and aircraft.engine is None:
            raise InputError(
                f"inputs elevator_rad, throttle: aircraft {shown(aircraft.name)} has no [engine] "
                "table to turn the throttle into thrust"
            )
        if self.engine and self.estimate_thrust:
            raise InputError("thrust_N cannot be estimated when the throttle drives the engine")
        biases = tuple(output_biases)
        for name in biases:
            if name not in self.outputs_channels:
                raise InputError(
                    f"output bias '{shown(name)}' is not among the outputs "
                    f"{', '.join(self.outputs_channels)}"
                )
        self.biases = biases
        if scheme not in SCHEMES:
            raise InputError(f"scheme '{shown(scheme)}' must be one of {', '.join(SCHEMES)}")
        self.scheme = scheme
        if not (math.isfinite(relative_step) and 1e-10 <= relative_step <= 1e-2):
            raise InputError(f"relative_step = {relative_step:g} is outside 1e-10 to 1e-2")
        self.relative_step = float(relative_step)
        self.backend = backend
        self.estimate_initial_state = bool(estimate_initial_state)

        dts = [d.dt_s for d in manoeuvres]
        if max(dts) - min(dts) > 1e-9 * max(dts):
            raise InputError(
                "the manoeuvres have different sample intervals ("
                + ", ".join(f"{dt:g} s" for dt in dts)
                + "); resample them to one rate"
            )
        self.dt_s = float(dts[0])
        if step_s is None:
            step_s = self.dt_s / math.ceil(self.dt_s / MAX_MODEL_STEP_S * (1 - 1e-12))
        self.step_s = float(step_s)
        if thrust_N is not None and not (math.isfinite(thrust_N) and thrust_N >= 0):
            raise InputError(f"thrust_N = {thrust_N!r} must be 0 N or more")
        self._manoeuvres = [
            self._prepare(d, k, len(manoeuvres), thrust_N, altitude_m)
            for k, d in enumerate(manoeuvres)
        ]
        self.data = tuple(manoeuvres)
        if initial_state is not None:
            given = np.array(initial_state, dtype=float)
            if given.shape == (4,):
                given = given[None, :]
            if given.shape != (len(manoeuvres), 4) or not np.all(np.isfinite(given)):
                raise InputError(
                    f"initial_state must be 4 finite numbers (airspeed, alpha, theta, pitch "
                    f"rate) for each of the {len(manoeuvres)} manoeuvres"
                )
            for m, row in zip(self._manoeuvres, given, strict=True):
                m.start[:4] = row

        # theta: aerodynamics, thrust, initial states per manoeuvre, biases
        pnames: list[str] = list(self._set.names) if self._set is not None else []
        start: list[float] = list(self._set.vector(aircraft)) if self._set is not None else []
        lower: list[float] = list(self._set.lower) if self._set is not None else []
        upper: list[float] = list(self._set.upper) if self._set is not None else []
        self._n_aero = len(self._set) if self._set is not None else 0
        if self.estimate_thrust:
            pnames.append("thrust_N")
            start.append(thrust_N if thrust_N is not None else self._thrust_guess())
            lower.append(0.0)
            upper.append(math.inf)
        file_values = list(start)
        if balance_start and self._set is not None:
            start[: self._n_aero] = self._balanced(np.array(start[: self._n_aero]), start)
        self._initial_index: list[list[int]] = []
        if self.estimate_initial_state:
            for k, m in enumerate(self._manoeuvres):
                tag = f"[{k + 1}]" if len(self._manoeuvres) > 1 else ""
                self._initial_index.append(list(range(len(pnames), len(pnames) + 4)))
                for j, state in enumerate(INITIAL_STATES):
                    pnames.append(f"initial_{state}{tag}")
                    start.append(float(m.start[j]))
                    lower.append(1e-3 if state == "airspeed_mps" else -math.inf)
                    upper.append(math.inf)
        self._bias_index = {}
        for name in biases:
            self._bias_index[name] = len(pnames)
            pnames.append(f"bias_{name}")
            start.append(0.0)
            lower.append(-math.inf)
            upper.append(math.inf)
        self.parameter_names: tuple[str, ...] = tuple(pnames)
        self.output_names: tuple[str, ...] = self.outputs_channels
        self.theta0: NDArray[np.float64] = np.array(start, dtype=float)
        self._prior = np.array(file_values + start[len(file_values) :], dtype=float)
        self.lower: NDArray[np.float64] = np.array(lower, dtype=float)
        self.upper: NDArray[np.float64] = np.array(upper, dtype=float)
        from gffsim.batch import OUTPUT_NAMES

        self._columns = [OUTPUT_NAMES.index(AIRCRAFT_OUTPUTS[n]) for n in self.outputs_channels]

    # -- the data ---------------------------------------------------------------------------
    def _prepare(
        self,
        data: FlightData,
        k: int,
        count: int,
        thrust_N: float | None,
        altitude_m: float | None,
    ) -> _Manoeuvre:
        label = shown(data.source) + (f" (manoeuvre {k + 1})" if count > 1 else "")
        for name in self.outputs_channels:
            _channel(data, name)  # named when missing; gaps in an output are left out of the fit
        starts = list(INITIAL_STATES)
        if altitude_m is None or "altitude_m" in data:
            starts.append("altitude_m")
        driving = ["elevator_rad"]
        power: NDArray[np.float64] | None = None
        if self.engine:
            driving.append("throttle")
        elif not self.estimate_thrust:
            if "thrust_N" in data:
                driving.append("thrust_N")
            elif thrust_N is None:
                raise InputError(
                    f"{label}: no channel 'thrust_N'; hold a thrust (--thrust-N) or estimate "
                    "thrust_N as a constant"
                )
        # the inputs drive the model at every sample, the states start it at the first
        for name, values in [(n, _channel(data, n)) for n in driving] + [
            (n, _channel(data, n)[:1]) for n in starts
        ]:
            bad = ~np.isfinite(values)
            if bad.any():
                where = data.gaps_of(name)
                span = (
                    f"{where[0].start_s:.6g} to {where[0].end_s:.6g} s"
                    if where
                    else f"{float(data.time_s[np.argmax(bad)]):.6g} s"
                )
                raise InputError(
                    f"{label}: channel '{shown(name)}' has a gap ({span}) where the model needs "
                    "it; choose a window without it (--from/--to)"
                )
        if data.n_samples < 10:
            raise InputError(f"{label}: {data.n_samples} samples; output-error needs at least 10")
        time_s = np.asarray(data.time_s - data.time_s[0], dtype=float)
        measured = np.column_stack([data.channel(n) for n in self.outputs_channels])
        if "altitude_m" in starts:
            height = _first_value(data.time_s, data.channel("altitude_m"))
        else:
            assert altitude_m is not None
            height = float(altitude_m)
        start = np.array(
            [*(_first_value(data.time_s, data.channel(n)) for n in INITIAL_STATES), height, 0.0]
        )
        if not start[0] > 0:
            raise InputError(
                f"{label}: the first airspeed is {start[0]:g} m/s; it must be positive"
            )
        if self.engine:
            power = np.asarray(data.channel("throttle"), dtype=float)
        elif not self.estimate_thrust and "thrust_N" in data:
            power = np.asarray(data.channel("thrust_N"), dtype=float)
        elif not self.estimate_thrust:
            power = np.full(time_s.size, float(thrust_N))  # type: ignore[arg-type]
        return _Manoeuvre(
            label,
            time_s,
            measured,
            start,
            np.asarray(data.channel("elevator_rad"), dtype=float),
            power,
        )

    def _balanced(self, aero: NDArray[np.float64], start: list[float]) -> list[float]:
        """The start's CL0 and Cm0 (those estimated) that balance the first sample.

        The first sample is taken as steady flight: lift and thrust carry the weight normal to
        the path, L + T sin(alpha) = W cos(gamma), and the pitching moment is zero,
        q S c Cm + T z_T = 0 (COB-2021-1010 eqs 11-12 with the rates zero).
        """
        from gffsim.atmosphere import isa

        assert self._set is not None
        names = self._set.names
        a = self._set.aircraft(self.aircraft, aero)
        m = self._manoeuvres[0]
        v, alpha, theta, q, h = (float(x) for x in m.start[:5])
        if self.engine:
            assert m.power is not None
            first = float(np.clip(m.power[0], 0.0, 1.0))
            thrust = a.thrust_idle_N + first * (a.thrust_max_N - a.thrust_idle_N)
        elif self.estimate_thrust:
            thrust = float(start[self._n_aero])
        else:
            assert m.power is not None
            thrust = float(m.power[0])
        q_bar_s = 0.5 * float(isa(h).density_kgpm3) * v**2 * a.wing_area_m2
        weight = a.mass_kg * 9.80665
        values = list(aero)
        d = a.aero
        # C_L0 and C_m0 are only estimated where no table replaces them (ParameterSet refuses
        # them otherwise), so the lift is C_L0 + C_L_alpha alpha (eq 18) and the moment the
        # linear eq 19 here, whatever else the aircraft tabulates (a C_D table, say)
        if "CL0" in names:
            lift = weight * math.cos(theta - alpha) - thrust * math.sin(alpha)
            values[names.index("CL0")] = lift / q_bar_s - d.cl_alpha_per_rad * alpha
        if "Cm0" in names:
            cm = -thrust * a.thrust_offset_z_m / (q_bar_s * a.mean_chord_m)
            rest = (
                d.cm_alpha_per_rad * alpha
                + d.cm_delta_e_per_rad * float(m.elevator_rad[0])
                + d.cm_q_per_rad * q * a.mean_chord_m / (2 * v)
            )
            values[names.index("Cm0")] = cm - rest
        lows, highs = self._set.lower, self._set.upper
        return [
            float(x) if lo < x < hi else float(x0)
            for x, x0, lo, hi in zip(values, aero, lows, highs, strict=True)
        ]

    def _thrust_guess(self) -> float:
        """Thrust balancing drag and weight along the path at the first sample [N] (eq 10)."""
        from gffsim.aero import aero_coefficients
        from gffsim.atmosphere import isa

        m = self._manoeuvres[0]
        v, alpha, theta, q, h = m.start[:5]
        c = aero_coefficients(alpha, q, v, m.elevator_rad[0], self.aircraft)
        q_bar_s = 0.5 * float(isa(h).density_kgpm3) * v**2 * self.aircraft.wing_area_m2
        weight = self.aircraft.mass_kg * 9.80665
        along = q_bar_s * float(c.drag) + weight * math.sin(theta - alpha)
        return float(max(along / max(math.cos(alpha), 0.1), 0.0))

    @property
    def measured(self) -> NDArray[np.float64]:
        """The measured outputs of every manoeuvre, stacked, shape ``(N, n_o)``."""
        return np.vstack([m.measured for m in self._manoeuvres])

    @property
    def segments(self) -> tuple[tuple[int, int], ...]:
        """Each manoeuvre's rows in :attr:`measured`: ``(first, end)`` sample indices."""
        bounds = np.cumsum([0, *(m.time_s.size for m in self._manoeuvres)])
        return tuple((int(a), int(b)) for a, b in itertools.pairwise(bounds))

    @property
    def time_s(self) -> NDArray[np.float64]:
        """Each row's time on its data's own clock [s], shape ``(N,)``."""
        return np.concatenate([d.time_s for d in self.data])

    def prior(self) -> dict[str, float]:
        """The model file's value of each estimated coefficient, the start thrust, the data's
        first state and zero biases [SI, rad] (the fit itself starts at :attr:`theta0`)."""
        return {n: float(v) for n, v in zip(self.parameter_names, self._prior, strict=True)}

    def aircraft_at(self, theta: ArrayLike) -> Aircraft:
        """The aircraft with theta's aerodynamic coefficients (the rest is the base's).

        Parameters
        ----------
        theta
            Shape ``(p,)`` in :attr:`parameter_names` order [SI, rad].
        """
        values = np.asarray(theta, dtype=float)
        if self._set is None:
            return self.aircraft
        return self._set.aircraft(self.aircraft, values[: self._n_aero])

    # -- the runs ---------------------------------------------------------------------------
    def _steps(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        return self.relative_step * np.maximum(np.abs(theta), STEP_FLOOR)

    def _fly(self, k: int, thetas: NDArray[np.float64]) -> NDArray[np.float64]:
        """Outputs of manoeuvre k for each row of thetas, shape (R, n, n_o), biases excluded."""
        from gffsim.batch import simulate_batch
        from gffsim.inputs import Sampled

        m = self._manoeuvres[k]
        runs = thetas.shape[0]
        if self._set is not None:
            try:
                batch: Aircraft = self._set.batch(self.aircraft, thetas[:, : self._n_aero])
            except InputError as error:  # a trial point outside the plausible ranges
                raise _diverged(str(error)) from None
        else:
            batch = self.aircraft
        states = np.tile(m.start, (runs, 1))
        if self.estimate_initial_state:
            states[:, :4] = thetas[:, self._initial_index[k]]
        base = np.zeros((runs, 2))
        elevator = Sampled(m.time_s, m.elevator_rad, "zoh")
        power: Sampled | None = None
        if self.engine:
            assert m.power is not None and self.aircraft.engine is not None
            idle, most = self.aircraft.thrust_idle_N, self.aircraft.thrust_max_N
            # the spool starts in equilibrium at the first throttle: T = T_idle + u (T_max - T_idle)
            first = float(np.clip(m.power[0], 0.0, 1.0))
            base[:, 1] = idle + first * (most - idle)
            power = Sampled(m.time_s, m.power - first, "zoh")
        elif self.estimate_thrust:
            base[:, 1] = thetas[:, self._n_aero]
        else:
            assert m.power is not None
            power = Sampled(m.time_s, m.power, "zoh")
        duration = float(m.time_s[-1])
        every = max(1, round(self.dt_s / self.step_s))
        kwargs: dict[str, Any] = {
            "base_inputs": base,
            "elevator": elevator,
            "step_s": self.step_s,
            "histories": runs,
            "backend": self.backend,
            "engine": self.engine,
        }
        kwargs["throttle" if self.engine else "thrust"] = power
        try:
            flown = simulate_batch(batch, states, duration, history_every=every, **kwargs)
            if flown.history_time_s.size != m.time_s.size or not np.allclose(
                flown.history_time_s, m.time_s, rtol=0, atol=1e-9 * max(duration, 1.0)
            ):  # the engine cut the step further: keep every step and pick the samples
                flown = simulate_batch(batch, states, duration, history_every=1, **kwargs)
                rows = np.searchsorted(flown.history_time_s, m.time_s - 1e-9 * duration)
                histories = flown.histories[:, rows, :]
            else:
                histories = flown.histories
        except InputError as error:
            if "starts outside its limits" in str(error):
                raise _diverged(f"{m.label}: {error}") from None
            raise
        stopped = np.flatnonzero(~flown.completed)
        if stopped.size:
            j = int(stopped[0])
            raise _diverged(
                f"{m.label}: the model stopped at {flown.stop_time_s[j]:.3f} s of "
                f"{duration:g} s ({flown.stop_reason[j]})"
            )
        y = histories[:, :, self._columns]
        if not np.all(np.isfinite(y)):
            raise _diverged(f"{m.label}: the model's outputs are not finite")
        return y

    def _check(self, theta: ArrayLike) -> NDArray[np.float64]:
        values = np.array(theta, dtype=float).reshape(-1)
        if values.size != len(self.parameter_names):
            raise InputError(
                f"theta has {values.size} values; the model has {len(self.parameter_names)} "
                f"({', '.join(self.parameter_names)})"
            )
        if not np.all(np.isfinite(values)):
            raise _diverged("theta is not finite")
        return values

    def _with_biases(self, y: NDArray[np.float64], theta: NDArray[np.float64]) -> None:
        for name, index in self._bias_index.items():
            y[..., self.outputs_channels.index(name)] += theta[index]

    def outputs(self, theta: ArrayLike) -> NDArray[np.float64]:
        """Model outputs at every sample of every manoeuvre, stacked.

        Parameters
        ----------
        theta
            Shape ``(p,)``, in :attr:`parameter_names` order [SI, rad].

        Returns
        -------
        numpy.ndarray
            Shape ``(N, n_o)`` [the outputs' units], rows as :attr:`measured`.

        Raises
        ------
        ModelDivergedError
            If a run stops early or theta leaves a coefficient's plausible range.
        """
        point = self._check(theta)
        y = np.vstack([self._fly(k, point[None, :])[0] for k in range(len(self._manoeuvres))])
        self._with_biases(y, point)
        return y

    def sensitivities(self, theta: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Outputs and their sensitivities dy/dtheta by finite differences, one batch per manoeuvre.

        Parameters
        ----------
        theta
            Shape ``(p,)`` [SI, rad].

        Returns
        -------
        tuple
            y of shape ``(N, n_o)`` and dy/dtheta of shape ``(N, n_o, p)`` [output unit per
            theta unit]; central differences (y(theta + h e_j) - y(theta - h e_j)) / 2h or
            forward ones, h_j = relative_step * max(|theta_j|, 0.01). A bias column is 1 on its
            output, 0 elsewhere.

        Raises
        ------
        ModelDivergedError
            If any run stops early.
        """
        point = self._check(theta)
        p = point.size
        h = self._steps(point)
        blocks_y, blocks_s = [], []
        for k, m in enumerate(self._manoeuvres):
            # the columns that move this manoeuvre's runs (not a bias, not another's start)
            moving = list(range(self._n_aero + int(self.estimate_thrust)))
            if self.estimate_initial_state:
                moving += self._initial_index[k]
            signs = (1.0, -1.0) if self.scheme == "central" else (1.0,)
            rows = [point]
            for sign in signs:
                for j in moving:
                    moved = point.copy()
                    moved[j] += sign * h[j]
                    rows.append(moved)
            y = self._fly(k, np.array(rows))
            s = np.zeros((m.time_s.size, len(self.outputs_channels), p))
            count, step = len(moving), h[moving][:, None, None]
            if self.scheme == "central":
                columns = (y[1 : 1 + count] - y[1 + count :]) / (2.0 * step)
            else:
                columns = (y[1 : 1 + count] - y[0]) / step
            s[:, :, moving] = np.moveaxis(columns, 0, -1)
            for name, index in self._bias_index.items():
                s[:, self.outputs_channels.index(name), index] = 1.0
            blocks_y.append(y[0])
            blocks_s.append(s)
        nominal = np.vstack(blocks_y)
        self._with_biases(nominal, point)
        return nominal, np.concatenate(blocks_s, axis=0)


@dataclass(frozen=True)
class AircraftIdentification:
    """An output-error fit of an aircraft's coefficients to flight data.

    Attributes
    ----------
    model
        The :class:`AircraftModel` fitted (its data, outputs and the fixed values).
    result
        The optimiser's result (:class:`~gffsim.identification.output_error.OutputErrorResult`):
        estimates, Cramer-Rao and colored-residual standard errors, correlations, residuals.
    prior
        The start value of each parameter: the model file's coefficients, the data's first
        state, zero biases [SI, rad].
    aircraft
        The aircraft with the identified coefficients (every other value the model file's).
    """

    model: AircraftModel
    result: OutputErrorResult
    prior: dict[str, float]
    aircraft: Aircraft

    @property
    def coefficients(self) -> tuple[str, ...]:
        """The model-file coefficients estimated (no thrust, initial state or bias)."""
        return tuple(n for n in self.model.parameter_names if n in ESTIMABLE and n != "thrust_N")


def identify_aircraft(
    aircraft: Aircraft,
    data: FlightData | Sequence[FlightData],
    estimate: Sequence[str],
    *,
    outputs: Sequence[str] = DEFAULT_OUTPUTS,
    inputs: Sequence[str] = ("elevator_rad", "thrust_N"),
    estimate_initial_state: bool = False,
    output_biases: Sequence[str] = (),
    thrust_N: float | None = None,
    altitude_m: float | None = None,
    max_iterations: int = 50,
    tolerance: float = 1e-5,
    colored: bool = True,
    scheme: str = "forward",
    initial_state: ArrayLike | None = None,
    backend: str = "auto",
) -> AircraftIdentification:
    """Estimate an aircraft's coefficients from flight data by output-error maximum likelihood.

    The coefficients not in ``estimate`` stay at the model file's values (e.g. wind-tunnel
    ones). The fit starts from the model file's values and the data's first state; the
    optimiser is :func:`gffsim.identification.output_error.fit_output_error` (Gauss-Newton with
    the noise covariance by relaxation, as SIDPAC's oe.m; Klein & Morelli ch. 6).

    Parameters
    ----------
    aircraft
        The aircraft (its model file's values are the prior and the fixed values).
    data
        One manoeuvre or a list of them, each cut to its window.
    estimate
        Names of :data:`ESTIMABLE`.
    outputs
        Channels to fit (keys of :data:`AIRCRAFT_OUTPUTS`).
    inputs
        ``("elevator_rad", "thrust_N")`` or ``("elevator_rad", "throttle")``.
    estimate_initial_state
        Estimate each manoeuvre's initial airspeed, alpha, theta and pitch rate.
    output_biases
        Outputs with an estimated constant bias.
    thrust_N
        Constant thrust [N] for data without a thrust channel (or the start of an estimated one).
    altitude_m
        Start altitude [m] for data without ``altitude_m``.
    max_iterations
        Most Gauss-Newton iterations.
    tolerance
        Convergence tolerance of the optimiser (relative change of the cost).
    colored
        Correct the standard errors for colored residuals (SIDPAC m_colores).
    scheme
        ``"forward"`` or ``"central"`` finite differences for the sensitivities.
    initial_state
        Start airspeed, alpha, theta and pitch rate of each manoeuvre [SI, rad], shape ``(4,)``
        or ``(K, 4)``, in place of the data's first samples.
    backend
        ``"auto"``, ``"numba"`` or ``"numpy"``.

    Returns
    -------
    AircraftIdentification
        The model, the optimiser's result, the priors and the identified aircraft.

    Raises
    ------
    InputError
        For bad names or data (see :class:`AircraftModel`).
    """
    from gffsim.identification.output_error import fit_output_error

    model = AircraftModel(
        aircraft,
        data,
        estimate,
        outputs=outputs,
        inputs=inputs,
        estimate_initial_state=estimate_initial_state,
        output_biases=output_biases,
        thrust_N=thrust_N,
        altitude_m=altitude_m,
        scheme=scheme,
        initial_state=initial_state,
        backend=backend,
    )
    lower = np.where(np.isfinite(model.lower), model.lower, -np.inf)
    upper = np.where(np.isfinite(model.upper), model.upper, np.inf)
    result = fit_output_error(
        model,
        model.measured,
        model.theta0,
        lower=lower,
        upper=upper,
        segments=model.segments,
        max_iterations=max_iterations,
        tolerance=tolerance,
        colored=colored,
    )
    identified = model.aircraft_at(np.asarray(result.theta, dtype=float))
    return AircraftIdentification(model, result, model.prior(), identified)
