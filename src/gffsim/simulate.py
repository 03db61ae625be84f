"""Time simulation of the longitudinal equations: fixed-step RK4 compiled, or adaptive DOP853.

Two methods (``method=``):

- ``"rk4"``, the default: the classical fourth-order Runge-Kutta method in the compiled kernel
  (:mod:`gffsim.integrator`, numba; the same loop in plain Python without it), over the whole
  vehicle (rigid body, servo, engine spool, fuel). The steps are at most
  :data:`SAMPLED_MAX_STEP_S` (10 ms) and a quarter of the run's fastest time constant, at
  most 1/50 of the servo's lag when it is flown, at most half the turbulence sample spacing,
  and they end on every input switch and every sample of a sampled input
  (:class:`~gffsim.inputs.Sampled`). No step straddles a switch, so a held input is
  integrated exactly as held; a linearly interpolated input is evaluated at each stage time.
  The inputs at every stage time and the wind at every step end and middle are evaluated
  once, before the loop. Output between step ends comes from the method's third-order
  continuous extension (Hairer, Norsett & Wanner, *Solving Ordinary Differential Equations
  I*, 2nd ed., section II.6). On the GFF's 20 s doublet alpha stays within 7e-10 rad of a
  converged reference, and the run takes about a millisecond.
- ``"adaptive"`` (or tolerances given): :func:`scipy.integrate.solve_ivp` (DOP853) over each
  span between input switch times with the inputs constant across it, restarted at each
  switch; the reference the fixed-step method is tested against.

Output samples are read on a fixed grid ``k / rate_hz``; the integration itself does not
depend on the sample rate.

Stop events end a run early (ground contact, alpha leaving the model's validity range, airspeed
collapsing), and the result records which fired and when (:attr:`SimulationResult.stopped_early`,
``stop_reason``, ``stop_time_s``).

The work is bounded before anything is allocated or integrated, and a request beyond a bound is
an :class:`~gffsim.errors.InputError` naming the argument and the limit:

- ``duration_s`` at most :data:`MAX_DURATION_S` (10^5 s, about 28 h);
- at most :data:`MAX_SAMPLES` (2 x 10^7) samples on the output grid (``duration_s * rate_hz``),
  and as many on each sensor's own grid (``duration_s * sensor.rate_hz``,
  :data:`gffsim.sensors.MAX_SENSOR_SAMPLES`); at most
  :data:`gffsim.turbulence.MAX_TURBULENCE_SAMPLES` (5 x 10^6) on the turbulence grid;
- at most :data:`MAX_MEMORY_BYTES` (2 GiB) of estimated peak memory for the output, the sensors,
  the turbulence and the integrator's dense output;
- at most :data:`MAX_RHS_EVALUATIONS` estimated evaluations of the equations of motion: four
  per fixed step (1.25 x 10^6 steps); for the adaptive method (about 2 to 5 minutes of
  computing) about 15 per simulated second in still air, 60 per turbulence sample (turbulence
  is rough: the integrator steps about twice per sample), and 2.5 per fastest time constant of
  the servo or the spool (an explicit integrator is stable only for steps shorter than a few
  time constants). An adaptive run that passes the estimate but still needs twice as many
  evaluations is stopped with a :class:`~gffsim.errors.NoSolutionError`.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from gffsim.aircraft.model import Aircraft
from gffsim.atmosphere import density_kgpm3
from gffsim.dynamics.kernel import (
    ALPHA_TOLERANCE_RAD,
    GROUND_TOLERANCE_M,
    P_TABLES,
    air_relative,
    kernel_parameters,
)
from gffsim.dynamics.longitudinal import INPUT_NAMES, STATE_NAMES, Input, State, kernel_row
from gffsim.dynamics.tables import steepest
from gffsim.errors import InputError, NoSolutionError, shown
from gffsim.inputs import PiecewiseConstant, Sampled, zero
from gffsim.integrator import SERVO_STEP_LAGS, step_grid
from gffsim.markdown import markdown_cell, markdown_table
from gffsim.sensors import MAX_SENSOR_SAMPLES, measured_name
from gffsim.trim import TrimResult
from gffsim.turbulence import (
    MAX_TURBULENCE_SAMPLES,
    WindField,
    dryden_parameters,
    make_wind,
    turbulence_sample_count,
)
from gffsim.vehicle import FlightTestSetup, VehicleLayout, vehicle_rates, vehicle_signals

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from gffsim.pilot.design import Pilot, PilotDesign

__all__ = [
    "CSV_COLUMNS",
    "DEFAULT_ATOL",
    "DEFAULT_RTOL",
    "MAX_DURATION_S",
    "MAX_MEMORY_BYTES",
    "MAX_RHS_EVALUATIONS",
    "MAX_SAMPLES",
    "SAMPLED_MAX_STEP_S",
    "SimulationResult",
    "simulate",
]

CSV_COLUMNS: tuple[str, ...] = ("time_s", *STATE_NAMES, *INPUT_NAMES)
DEFAULT_RTOL = 1e-9
# absolute tolerance per state: [m/s, rad, rad, rad/s, m, m]
DEFAULT_ATOL: tuple[float, ...] = (1e-8, 1e-10, 1e-10, 1e-10, 1e-7, 1e-6)
COMPLETED = "completed"
MAX_DURATION_S = 1e5  # about 28 h; no flight test of a subscale aircraft lasts that long
MAX_SAMPLES = 2e7  # on the output grid (160 MB per column)
MAX_MEMORY_BYTES = 2 * 2**30  # estimated peak memory of one run
MAX_RHS_EVALUATIONS = 5e6  # estimated evaluations of the equations of motion (2-5 min)
_CHUNK_SAMPLES = 200_000  # sensor grids are evaluated in pieces of this many samples
# cost model of the evaluation estimate (measured on the GFF; see the module docstring)
_EVALUATIONS_PER_S = 15.0  # still air, after the first seconds of a manoeuvre
_EVALUATIONS_PER_SEGMENT = 30.0  # each restart at an input switch
_EVALUATIONS_PER_TURBULENCE_SAMPLE = 60.0
_EVALUATIONS_PER_TIME_CONSTANT = 2.5  # per second, times 1 / (fastest time constant [s])
_BYTES_PER_STEP = 1100.0  # the integrator's dense output (DOP853, 6 to 9 states)
_EVALUATIONS_PER_STEP = 12.0
SAMPLED_MAX_STEP_S = 0.01  # fixed Runge-Kutta step with a sampled input (see the docstring)
_FIXED_STEP_TIME_CONSTANTS = 0.25  # and at most this many of the fastest time constants
_EVALUATIONS_PER_RK4_STEP = 4.0
_ON_GRID = 1e-9  # a sample within this many steps of a step end is taken at the step end


@dataclass(frozen=True)
class SimulationResult:
    """A simulated time history, sampled at a fixed rate.

    Attributes
    ----------
    time_s
        Sample times [s], shape ``(n,)``.
    states
        States, shape ``(n, 6)``, in the :class:`~gffsim.dynamics.State` layout [SI, rad].
    inputs
        Inputs applied, shape ``(n, 2)``: elevator [rad], thrust [N].
    aircraft
        The aircraft simulated.
    trim
        The trim the run started from, or None when it started from a given state.
    stop_reason
        ``"completed"``, or the stop event that ended the run early.
    stop_time_s
        When the run ended [s]: the requested duration, or the event time.
    duration_s
        The duration asked for [s].
    maneuver
        The inputs in words, e.g. ``"elevator doublet +1 deg, start 1 s, half-period 0.5 s"``,
        or ``"none"``.
    setup
        The flight-test setup of the run (engine, servo, turbulence, sensors...).
    pilot
        The pilot that flew the run (:class:`gffsim.pilot.PilotDesign`), or None for fixed
        controls.
    extra
        Further output columns, shape ``(n,)`` each, in CSV order after :data:`CSV_COLUMNS`:
        always ``nz_g`` (normal load factor [g]); with a flight-test setup also servo and
        engine commands, fuel, gusts, air-relative airspeed and alpha, and measured signals
        (``alpha_meas_rad`` beside ``alpha_rad`` and so on).
    """

    time_s: NDArray[np.float64]
    states: NDArray[np.float64]
    inputs: NDArray[np.float64]
    aircraft: Aircraft
    trim: TrimResult | None
    stop_reason: str
    stop_time_s: float
    extra: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    duration_s: float = math.nan
    maneuver: str = "none"
    setup: FlightTestSetup = field(default_factory=FlightTestSetup)
    pilot: PilotDesign | None = None

    @property
    def completed(self) -> bool:
        """True when the run reached its requested duration."""
        return self.stop_reason == COMPLETED

    @property
    def stopped_early(self) -> bool:
        """True when a stop event ended the run before its duration (see ``stop_reason``)."""
        return not self.completed

    @property
    def rate_hz(self) -> float:
        """Output sample rate [Hz] (NaN with fewer than two samples)."""
        return 1.0 / float(self.time_s[1] - self.time_s[0]) if self.time_s.size > 1 else math.nan

    @property
    def conditions(self) -> str:
        """The flight condition in words: ``"40 m/s at 100 m, level"``."""
        if self.trim is not None:
            gamma = math.degrees(self.trim.gamma_rad)
            path = "level" if gamma == 0 else f"gamma {gamma:+.3g} deg"
            return f"{self.trim.airspeed_mps:.4g} m/s at {self.trim.altitude_m:.5g} m, {path}"
        speed, height = self.states[0, State.AIRSPEED], self.states[0, State.ALTITUDE]
        return f"from a given state, {speed:.4g} m/s at {height:.5g} m"

    @property
    def additions(self) -> str:
        """What the flight-test setup added, in words (empty for the rigid aircraft alone)."""
        s = self.setup
        words = []
        if s.turbulence is not None:
            ramp = f", ramp-in {s.turbulence_ramp_s:g} s" if s.turbulence_ramp_s > 0 else ""
            words.append(f"{s.turbulence} turbulence{ramp}")
        words += [
            f"gust {g.component} {g.amplitude_mps:g} m/s at {g.start_s:g} s for {g.duration_s:g} s"
            for g in s.gusts
        ]
        parts = s.subsystems(self.aircraft)
        if parts.engine is not None:
            words.append(f"engine {parts.engine.name}" + (", burning fuel" if s.burn_fuel else ""))
        if parts.actuator is not None:
            words.append("elevator servo")
        if parts.sensors:
            words.append(f"{len(parts.sensors)} sensors")
        if self.pilot is not None:
            words.append(self.pilot.pilot.describe())
        if s.seed is not None and (s.turbulence is not None or parts.sensors):
            words.append(f"seed {s.seed}")
        return ", ".join(words)

    @property
    def title(self) -> str:
        """A figure title: aircraft, speed, altitude, manoeuvre and amplitude, additions."""
        manoeuvre = "no input" if self.maneuver == "none" else self.maneuver
        first = f"{self.aircraft.name}, {self.conditions}: {manoeuvre}"
        return f"{first}\n{self.additions}" if self.additions else first

    def _summary_rows(self) -> list[tuple[str, str, float, float, float]]:
        """(label, unit, start, minimum, maximum) of the main signals, in display units."""
        deg = math.degrees(1.0)
        rows = [
            ("airspeed", "m/s", self.airspeed_mps, 1.0),
            ("alpha", "deg", self.alpha_rad, deg),
            ("theta", "deg", self.theta_rad, deg),
            ("pitch rate", "deg/s", self.pitch_rate_radps, deg),
            ("altitude", "m", self.altitude_m, 1.0),
            ("elevator", "deg", self.elevator_rad, deg),
            ("thrust", "N", self.thrust_N, 1.0),
        ]
        if "nz_g" in self.extra:
            rows.append(("n_z", "g", self.extra["nz_g"], 1.0))
        if self.time_s.size == 0:
            return []
        return [
            (label, unit, factor * v[0], factor * v.min(), factor * v.max())
            for label, unit, v, factor in rows
        ]

    def _status(self) -> str:
        if self.completed:
            return f"completed {self.stop_time_s:g} s"
        return f"STOPPED EARLY at {self.stop_time_s:.4g} s: {self.stop_reason}"

    def __repr__(self) -> str:
        """A one-screen summary: what was flown, how it ended, and the range of each signal."""
        header = f"SimulationResult({self.title.replace(chr(10), '; ')})"
        lines = [
            *_wrap_at_commas(header, width=100, indent="    "),
            f"  {self._status()}; {self.time_s.size} samples at {self.rate_hz:.4g} Hz, "
            f"{len(self.columns)} columns",
        ]
        lines += [
            f"  {label:<10} {low:11.5g} to {high:<11.5g} {unit:<5} (start {start:.6g})"
            for label, unit, start, low, high in self._summary_rows()
        ]
        return "\n".join(lines)

    def _repr_markdown_(self) -> str:
        """The summary as a Markdown table, for Jupyter."""
        table = markdown_table(
            ("signal", "unit", "start", "minimum", "maximum"),
            [
                (label, unit, f"{start:.6g}", f"{low:.5g}", f"{high:.5g}")
                for label, unit, start, low, high in self._summary_rows()
            ],
            align="llrrr",
        )
        heading = markdown_cell(self.title.replace(chr(10), "; "))
        status = (
            f"{self._status()}; {self.time_s.size} samples at {self.rate_hz:.4g} Hz, "
            f"{len(self.columns)} columns"
        )
        return f"**{heading}**\n\n{markdown_cell(status)}\n\n{table}"

    @property
    def airspeed_mps(self) -> NDArray[np.float64]:
        """True airspeed [m/s]."""
        return self.states[:, State.AIRSPEED]

    @property
    def alpha_rad(self) -> NDArray[np.float64]:
        """Angle of attack [rad]."""
        return self.states[:, State.ALPHA]

    @property
    def theta_rad(self) -> NDArray[np.float64]:
        """Pitch attitude [rad]."""
        return self.states[:, State.THETA]

    @property
    def pitch_rate_radps(self) -> NDArray[np.float64]:
        """Pitch rate [rad/s]."""
        return self.states[:, State.PITCH_RATE]

    @property
    def altitude_m(self) -> NDArray[np.float64]:
        """Geometric altitude [m]."""
        return self.states[:, State.ALTITUDE]

    @property
    def distance_m(self) -> NDArray[np.float64]:
        """Horizontal distance flown [m]."""
        return self.states[:, State.DISTANCE]

    @property
    def elevator_rad(self) -> NDArray[np.float64]:
        """Elevator deflection applied [rad]."""
        return self.inputs[:, Input.ELEVATOR]

    @property
    def thrust_N(self) -> NDArray[np.float64]:
        """Thrust applied [N]."""
        return self.inputs[:, Input.THRUST]

    @property
    def columns(self) -> tuple[str, ...]:
        """Names of the columns of :meth:`table`: :data:`CSV_COLUMNS`, then ``extra``."""
        return (*CSV_COLUMNS, *self.extra)

    def table(self) -> NDArray[np.float64]:
        """All samples as one array, shape ``(n, len(columns))``, in :attr:`columns` order."""
        return np.column_stack((self.time_s, self.states, self.inputs, *self.extra.values()))

    def to_csv(self, path: str | Path) -> Path:
        """Write the samples as CSV with a header of :data:`CSV_COLUMNS`, atomically.

        Parameters
        ----------
        path
            Destination file; its folder must exist.

        Returns
        -------
        pathlib.Path
            The path written.

        Raises
        ------
        NoSolutionError
            If any value is not finite (the file is then not written: gffsim never writes NaN).
        """
        from gffsim.fileio import atomic_text_writer

        table = self.table()
        bad = ~np.isfinite(table)
        if bad.any():
            row, column = (int(v) for v in np.argwhere(bad)[0])
            raise NoSolutionError(
                f"the run has a non-finite {self.columns[column]} at t = {table[row, 0]:g} s; "
                "nothing was written"
            )
        with atomic_text_writer(path) as stream:
            np.savetxt(
                stream,
                table,
                delimiter=",",
                header=",".join(self.columns),
                comments="",
                fmt="%.17g",
            )
        return Path(path)

    def to_pandas(self) -> Any:
        """The samples as a :class:`pandas.DataFrame` indexed by ``time_s``.

        Raises
        ------
        ImportError
            If pandas is not installed (``pip install 'gffsim[pandas]'``).
        """
        try:
            import pandas as pd
        except ImportError:  # pragma: no cover - exercised only without pandas
            raise ImportError("to_pandas() needs pandas: pip install 'gffsim[pandas]'") from None
        frame = pd.DataFrame(self.table(), columns=list(self.columns))
        return frame.set_index("time_s")

    def plot(self, path: str | Path | None = None, *, title: str | None = None) -> Figure:
        """Plot the time histories (airspeed, alpha, theta, pitch rate, altitude, elevator).

        With a flight-test setup the figure also shows the measured signals over the true
        ones, the gusts, thrust and throttle, and n_z (see
        :func:`gffsim.plotting.plot_time_history`).

        Parameters
        ----------
        path
            If given, also save the figure there (atomically; the suffix picks the format).
        title
            A first title line; the line naming the aircraft, speed, altitude and manoeuvre
            (:attr:`title`) always follows.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from gffsim.plotting import plot_time_history

        return plot_time_history(self, path=path, title=title)


def _check_positive(name: str, value: float) -> None:
    if not np.isfinite(value) or value <= 0:
        raise InputError(f"{name} = {value:g} must be a positive number")


METHODS = ("auto", "rk4", "adaptive")
RTOL_RANGE = (1e-13, 1e-2)  # below 100 machine epsilons the integrator cannot honour it


def _check_tolerances(rtol: float, atol: ArrayLike) -> None:
    low, high = RTOL_RANGE
    if not (math.isfinite(rtol) and low <= rtol <= high):
        raise InputError(f"rtol = {rtol:g} is outside {low:g} to {high:g}")
    values = np.asarray(atol, dtype=float)
    if values.shape not in ((), (len(State),)) or not np.all(np.isfinite(values) & (values > 0)):
        raise InputError(f"atol must be one positive number or {len(State)}, one per state")


def _air_relative(wind: WindField | None, t: float, z: NDArray[np.float64]) -> tuple[float, float]:
    """Airspeed [m/s] and alpha [rad] of the air-relative flow, which the aero model sees."""
    speed, alpha = float(z[State.AIRSPEED]), float(z[State.ALPHA])
    if wind is None:
        return speed, alpha
    gust_u, gust_w = (float(v) for v in wind(t))
    air = air_relative(speed, alpha, gust_u, gust_w)
    return float(air[0]), float(air[1])


def _events(
    aircraft: Aircraft,
    x0: NDArray[np.float64],
    min_airspeed_mps: float,
    ground_altitude_m: float,
    wind: WindField | None,
) -> list[tuple[str, Callable[[float, NDArray[np.float64]], float]]]:
    """Stop events (reason, function): each is positive while the flight may go on.

    Alpha and airspeed are the air-relative values, those the aerodynamic model is evaluated
    at. The start must be inside every limit (on one counts as inside).
    """
    if wind is None:  # still air: the states are the air-relative values (and it is quicker)

        def air_alpha(t: float, z: NDArray[np.float64]) -> float:
            return float(z[State.ALPHA])

        def air_speed(t: float, z: NDArray[np.float64]) -> float:
            return float(z[State.AIRSPEED])
    else:

        def air_alpha(t: float, z: NDArray[np.float64]) -> float:
            return _air_relative(wind, t, z)[1]

        def air_speed(t: float, z: NDArray[np.float64]) -> float:
            return _air_relative(wind, t, z)[0]

    alpha_max = aircraft.alpha_max_rad + ALPHA_TOLERANCE_RAD
    alpha_min = aircraft.alpha_min_rad - ALPHA_TOLERANCE_RAD
    events: list[tuple[str, Callable[[float, NDArray[np.float64]], float]]] = [
        (
            f"ground contact (altitude below {ground_altitude_m:g} m)",
            lambda t, z: z[State.ALTITUDE] - ground_altitude_m + GROUND_TOLERANCE_M,
        ),
        (
            f"alpha above the model's validity range ({np.degrees(aircraft.alpha_max_rad):g} deg)",
            lambda t, z: alpha_max - air_alpha(t, z),
        ),
        (
            f"alpha below the model's validity range ({np.degrees(aircraft.alpha_min_rad):g} deg)",
            lambda t, z: air_alpha(t, z) - alpha_min,
        ),
        (
            f"airspeed collapsed below {min_airspeed_mps:g} m/s",
            lambda t, z: air_speed(t, z) - min_airspeed_mps,
        ),
    ]
    for reason, function in events:
        if function(0.0, x0) <= 0:
            raise InputError(f"the run starts outside its limits: {reason}")
        function.terminal = True  # type: ignore[attr-defined]
        function.direction = -1.0  # type: ignore[attr-defined]
    return events


@dataclass(frozen=True)
class _Trajectory:
    """The integrator's dense solutions, one per input interval, as one function of time."""

    starts_s: list[float]
    solutions: list[Any]

    def __call__(self, time_s: NDArray[np.float64]) -> NDArray[np.float64]:
        segment = np.clip(np.searchsorted(self.starts_s, time_s, side="right") - 1, 0, None)
        out = np.empty((time_s.size, self.solutions[0](0.0 + self.starts_s[0]).size))
        for k in np.unique(segment):
            mask = segment == k
            out[mask] = self.solutions[k](time_s[mask]).T
        return out


def simulate(
    aircraft: Aircraft,
    start: TrimResult | ArrayLike,
    duration_s: float,
    *,
    elevator: PiecewiseConstant | Sampled | None = None,
    thrust: PiecewiseConstant | Sampled | None = None,
    throttle_increment: PiecewiseConstant | Sampled | None = None,
    base_inputs: ArrayLike | None = None,
    setup: FlightTestSetup | None = None,
    rate_hz: float = 100.0,
    method: str = "auto",
    rtol: float | None = None,
    atol: ArrayLike | None = None,
    min_airspeed_mps: float = 5.0,
    ground_altitude_m: float = 0.0,
    pilot: Any = None,  # Pilot | PilotDesign | None (loose: callers pass inputs by **kwargs)
) -> SimulationResult:
    """Simulate the aircraft from a trim (or a given state) with elevator and thrust inputs.

    Parameters
    ----------
    aircraft
        The aircraft.
    start
        A :class:`~gffsim.trim.TrimResult`, whose state and inputs start the run, or a state of
        shape ``(6,)`` (then ``base_inputs`` is required).
    duration_s
        Length of the run [s], positive, at most :data:`MAX_DURATION_S`.
    elevator
        Elevator (command) increment over the base value [rad]; None holds the base value.
        A manoeuvre (:class:`~gffsim.inputs.PiecewiseConstant`) or samples
        (:class:`~gffsim.inputs.Sampled`, held or interpolated; then the run is integrated
        with fixed steps ending on every sample, see the module documentation).
    thrust
        Thrust increment over the base value [N], a manoeuvre or samples; None holds it. Not
        with an engine.
    throttle_increment
        Throttle increment over the trim throttle [-], a manoeuvre or samples:
        ``step(0.2, 30.0)`` takes a trim throttle of 0.147 to 0.347 at 30 s. Only with an
        engine in ``setup``; the engine clips the sum to 0-1.
    base_inputs
        Elevator [rad] and thrust [N] to hold, shape ``(2,)``. Defaults to the trim's.
    setup
        Engine, servo, fuel burn, turbulence (with its ramp-in), gusts and sensors
        (:class:`~gffsim.vehicle.FlightTestSetup`); None for the rigid aircraft alone, which
        is also what a setup with everything off gives, exactly.
    rate_hz
        Output sample rate [Hz]; samples are at ``k / rate_hz``.
    method
        ``"rk4"``: fixed-step classical Runge-Kutta in the compiled kernel
        (:mod:`gffsim.integrator`), steps of at most 10 ms ending on every input switch;
        ``"adaptive"``: DOP853 restarted at every switch, with ``rtol`` and ``atol``;
        ``"auto"`` (the default): ``"rk4"`` unless tolerances are given. The kernel flies the
        engine spool, the servo and fuel burn too. Both keep alpha within 1e-6 rad of a
        converged reference over 20 s of a doublet (RK4: 7e-10 rad on the GFF).
    rtol, atol
        Tolerances of the adaptive method: relative [-] (default :data:`DEFAULT_RTOL`) and
        absolute for the six rigid-body states [state units] (default :data:`DEFAULT_ATOL`).
        Giving either chooses the adaptive method under ``"auto"``.
    min_airspeed_mps
        Airspeed below which the run stops [m/s].
    ground_altitude_m
        Altitude of the ground [m]; descending through it stops the run. A run may start on the
        ground (a trim at 0 m) but not below it.
    pilot
        A pilot in the loop (:class:`gffsim.pilot.Pilot`, designed here at the trim with the
        setup's servo and engine, or a :class:`gffsim.pilot.PilotDesign`): it holds the trim's
        attitude, airspeed and altitude, and is hands-off from the manoeuvre's first switch
        until ``hands_off_s`` after its last (its commands and integrators held; the
        manoeuvre adds to them). Needs a trim start and method ``"rk4"``. The output gains
        the columns ``pilot_elevator_rad`` and ``pilot_throttle`` (``pilot_thrust_N``
        without an engine), the pilot's increments over the trim.

    Returns
    -------
    SimulationResult
        Up to the stop time; ``stopped_early``, ``stop_reason`` and ``stop_time_s`` say
        whether and why a stop event ended the run.

    Raises
    ------
    InputError
        For a non-positive duration or rate, a start state of the wrong shape or with a
        non-positive airspeed, inputs that command the elevator beyond its limits (without a
        servo, which would saturate them), a thrust input with an engine, or a run beyond the
        bounds of work and memory listed in this module's documentation.
    NoSolutionError
        If the integrator fails or needs far more work than estimated (one line of text).
    """
    _check_positive("duration_s", duration_s)
    _check_positive("rate_hz", rate_hz)
    if method not in METHODS:
        raise InputError(f"method = {shown(str(method))!r} must be one of {', '.join(METHODS)}")
    if method == "rk4" and (rtol is not None or atol is not None):
        raise InputError("rtol and atol are tolerances of method 'adaptive', not of 'rk4'")
    adaptive = method == "adaptive" or (method == "auto" and (rtol, atol) != (None, None))
    rtol = DEFAULT_RTOL if rtol is None else rtol
    atol = DEFAULT_ATOL if atol is None else atol
    _check_tolerances(rtol, atol)
    if not (math.isfinite(min_airspeed_mps) and min_airspeed_mps >= 0):
        raise InputError(f"min_airspeed_mps = {min_airspeed_mps:g} must be 0 or more")
    if not math.isfinite(ground_altitude_m):
        raise InputError(f"ground_altitude_m = {ground_altitude_m:g} must be finite")
    if duration_s > MAX_DURATION_S:
        raise InputError(
            f"duration_s = {duration_s:g} s is beyond the limit of {MAX_DURATION_S:g} s "
            f"({MAX_DURATION_S / 3600:.3g} h)"
        )
    if duration_s * rate_hz > MAX_SAMPLES:
        raise InputError(
            f"duration_s x rate_hz = {duration_s:g} s x {rate_hz:g} Hz = "
            f"{duration_s * rate_hz:.3g} output samples; the limit is {MAX_SAMPLES:.3g}"
        )
    setup = setup if setup is not None else FlightTestSetup()
    trim_result = start if isinstance(start, TrimResult) else None
    if pilot is not None:
        if trim_result is None:
            raise InputError("a pilot needs a trim to start from (its references)")
        if adaptive:
            raise InputError("a pilot flies with method 'rk4' (its loop samples on the grid)")
        if base_inputs is not None:
            raise InputError("a pilot holds the trim's inputs: give no base_inputs with it")
    if trim_result is not None:
        x0 = trim_result.state
        u_base = trim_result.inputs if base_inputs is None else np.asarray(base_inputs, float)
    else:
        x0 = np.asarray(start, dtype=float)
        if base_inputs is None:
            raise InputError("base_inputs (elevator_rad, thrust_N) are required with a start state")
        u_base = np.asarray(base_inputs, dtype=float)
    if x0.shape != (len(State),) or not np.all(np.isfinite(x0)):
        raise InputError(f"the start state must be {len(State)} finite numbers, got {x0.shape}")
    if x0[State.AIRSPEED] <= 0:
        raise InputError("the start state's airspeed must be positive")
    if u_base.shape != (len(Input),) or not np.all(np.isfinite(u_base)):
        raise InputError(f"base_inputs must be {len(Input)} finite numbers")
    parts = setup.subsystems(aircraft)  # the aircraft's hardware that the setup switches on
    elevator_signal = elevator if elevator is not None else zero()
    if parts.engine is not None:
        if thrust is not None:
            raise InputError("with an engine, drive it with throttle_increment, not a thrust input")
        power_signal = throttle_increment if throttle_increment is not None else zero()
        power_base = aircraft.throttle_for_thrust(float(u_base[Input.THRUST]))
    else:
        if throttle_increment is not None:
            raise InputError("throttle_increment needs an engine in the setup")
        power_signal = thrust if thrust is not None else zero()
        power_base = float(u_base[Input.THRUST])
    if parts.actuator is None:
        _check_elevator(aircraft, u_base[Input.ELEVATOR], elevator_signal)
    maneuver = _describe_inputs(elevator_signal, power_signal, engine=parts.engine is not None)

    def commands(time_s: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return (u_base[Input.ELEVATOR] + elevator_signal(time_s), power_base + power_signal(time_s))

    layout = VehicleLayout.of(setup)
    design = None
    pilot_times = np.empty(0)
    if pilot is not None and trim_result is not None:
        design = _pilot_design(aircraft, trim_result, pilot, parts)
        pilot_times = design.sample_times(duration_s)
    switch_times = _switch_times(
        elevator_signal.breakpoints_s,
        power_signal.breakpoints_s,
        [b for g in setup.gusts for b in g.breakpoints_s]
        + ([setup.turbulence_ramp_s] if setup.turbulence is not None else []),
        pilot_times,
    )
    inner = switch_times[(switch_times > 0) & (switch_times < duration_s)]
    edges = np.concatenate(([0.0], inner, [duration_s]))
    fixed_step = not adaptive
    steps_per_span = _fixed_steps(aircraft, setup, x0, edges) if fixed_step else None
    evaluations = _check_work(
        aircraft,
        setup,
        layout,
        x0,
        duration_s,
        rate_hz,
        len(edges) - 1,
        fixed_steps=int(steps_per_span.sum()) if steps_per_span is not None else 0,
    )

    wind = None
    if setup.has_wind:
        wind = make_wind(
            duration_s=duration_s,
            airspeed_mps=float(x0[State.AIRSPEED]),
            altitude_m=float(x0[State.ALTITUDE]),
            turbulence=setup.turbulence,
            gusts=setup.gusts,
            seed=_child_seed(setup.seed, 0),
            rate_hz=setup.turbulence_rate_hz,
            ramp_s=setup.turbulence_ramp_s,
        )
    z0 = np.concatenate((x0, [u_base[Input.ELEVATOR], u_base[Input.THRUST], 0.0]))
    z0 = z0[
        [
            *range(len(State)),
            *(
                len(State) + i
                for i, k in enumerate((layout.elevator, layout.thrust, layout.fuel))
                if k is not None
            ),
        ]
    ]
    atol_rigid = np.broadcast_to(np.asarray(atol, dtype=float), (len(State),))
    atol_all = np.concatenate((atol_rigid, np.full(len(z0) - len(State), 1e-10)))

    events = _events(aircraft, z0, min_airspeed_mps, ground_altitude_m, wind)
    if layout.fuel is not None and parts.engine is not None:
        capacity, fuel = parts.engine.fuel_capacity_kg, layout.fuel

        def fuel_left(t: float, z: NDArray[np.float64]) -> float:
            return capacity - z[fuel]

        fuel_left.terminal = True  # type: ignore[attr-defined]
        fuel_left.direction = -1.0  # type: ignore[attr-defined]
        events.append((f"fuel exhausted ({capacity:g} kg burned)", fuel_left))

    trajectory: Callable[[NDArray[np.float64]], NDArray[np.float64]]
    n_samples = int(np.floor(duration_s * rate_hz * (1 + 1e-12))) + 1
    sample_times = np.arange(n_samples) / rate_hz
    if steps_per_span is not None:
        grid = step_grid(edges, _fixed_step_limit(aircraft, setup, x0))
        # with every output sample on a step end (and no sensor reading between), the loop
        # keeps only the last step's stages, for a stop
        every_stage = bool(parts.sensors) or not _on_grid(sample_times, grid)
    if steps_per_span is not None and design is not None:
        trajectory, stop_reason, stop_time, pilot_out = _integrate_piloted(
            aircraft,
            design,
            (elevator_signal, power_signal),
            grid,
            (x0, float(u_base[Input.ELEVATOR]), float(u_base[Input.THRUST])),
            wind,
            events,
            duration_s,
            (ground_altitude_m, min_airspeed_mps),
            layout.fuel is not None,
            every_stage=every_stage,
        )
        pilot_elevator = Sampled(pilot_times, pilot_out[:, 0], source="pilot")
        pilot_power = Sampled(pilot_times, pilot_out[:, 1], source="pilot")
        manoeuvre_commands = commands

        def commands(  # the manoeuvre's commands plus the pilot's
            time_s: NDArray[np.float64],
        ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
            elevator_cmd, power_cmd = manoeuvre_commands(time_s)
            return elevator_cmd + pilot_elevator(time_s), power_cmd + pilot_power(time_s)

    elif steps_per_span is not None:
        step_inputs = _step_inputs((elevator_signal, power_signal), grid)
        trajectory, stop_reason, stop_time = _integrate_compiled(
            aircraft,
            layout,
            (u_base[Input.ELEVATOR], power_base),
            step_inputs,
            grid,
            (x0, float(u_base[Input.ELEVATOR]), float(u_base[Input.THRUST])),
            wind,
            events,
            duration_s,
            (ground_altitude_m, min_airspeed_mps),
            every_stage=every_stage,
        )
    else:
        trajectory, stop_reason, stop_time = _integrate_adaptive(
            lambda e, p: vehicle_rates(aircraft, setup, layout, wind, e, p),
            commands,
            edges,
            z0,
            events,
            duration_s,
            evaluations,
            rtol,
            atol_all,
        )
    sample_times = sample_times[sample_times <= stop_time]

    def signals_at(
        time_s: NDArray[np.float64], z: NDArray[np.float64] | None = None
    ) -> dict[str, NDArray[np.float64]]:
        elevator_cmd, power_cmd = commands(time_s)
        z = trajectory(time_s) if z is None else z
        return vehicle_signals(aircraft, layout, wind, time_s, z, elevator_cmd, power_cmd)

    z_samples = trajectory(sample_times)
    on_grid = None
    if steps_per_span is not None and design is None:  # held inputs on the step ends: the
        bases = (u_base[Input.ELEVATOR], power_base)  # loop's own
        on_grid = _held_on_grid(
            sample_times, grid, step_inputs, bases, elevator_signal, power_signal
        )
    if on_grid is None:
        signals = signals_at(sample_times, z_samples)
    else:
        signals = vehicle_signals(aircraft, layout, wind, sample_times, z_samples, *on_grid)
    if design is not None:
        signals["pilot_elevator_rad"] = pilot_elevator(sample_times)
        power_name = "pilot_throttle" if design.engine else "pilot_thrust_N"
        signals[power_name] = pilot_power(sample_times)
    for name in STATE_NAMES:  # the states are the trajectory's first columns
        del signals[name]
    states = np.ascontiguousarray(z_samples[:, : len(STATE_NAMES)])
    inputs = np.column_stack([signals.pop(name) for name in INPUT_NAMES])
    streams = np.random.SeedSequence(_child_seed(setup.seed, 1)).spawn(max(len(parts.sensors), 1))
    for sensor, stream in zip(parts.sensors, streams, strict=False):

        def seen(time_s: NDArray[np.float64], signal: str = sensor.signal) -> NDArray[np.float64]:
            # in pieces: a fast sensor's grid can be far longer than the output grid
            pieces = [
                _true_for_sensor(signals_at(time_s[k : k + _CHUNK_SAMPLES]), signal)
                for k in range(0, max(time_s.size, 1), _CHUNK_SAMPLES)
            ]
            return np.concatenate(pieces)

        signals[measured_name(sensor.signal)] = sensor.measure(
            seen, sample_times, np.random.default_rng(stream)
        )
    return SimulationResult(
        time_s=sample_times,
        states=states,
        inputs=inputs,
        aircraft=aircraft,
        trim=trim_result,
        stop_reason=stop_reason,
        stop_time_s=stop_time,
        extra=signals,
        duration_s=float(duration_s),
        maneuver=maneuver,
        setup=setup,
        pilot=design,
    )


_Rates = Callable[[float, NDArray[np.float64]], NDArray[np.float64]]
_RatesFactory = Callable[[float, float], _Rates]
_Commands = Callable[[NDArray[np.float64]], tuple[NDArray[np.float64], NDArray[np.float64]]]
_Event = tuple[str, Callable[[float, NDArray[np.float64]], float]]


def _integrate_adaptive(
    rates_for: _RatesFactory,
    commands: _Commands,
    edges: NDArray[np.float64],
    z0: NDArray[np.float64],
    events: list[_Event],
    duration_s: float,
    evaluations: float,
    rtol: float,
    atol: NDArray[np.float64],
) -> tuple[_Trajectory, str, float]:
    """DOP853 over each span between input switches, restarted at each (see the module doc).

    Returns the trajectory, the stop reason and the stop time [s].
    """
    budget = _Budget(limit=max(2 * MAX_RHS_EVALUATIONS, 2 * evaluations))
    z_start = z0
    starts: list[float] = []
    solutions: list[Any] = []
    stop_reason, stop_time = COMPLETED, float(duration_s)
    # overflow or NaN inside a trial step only makes the integrator retry with a smaller step;
    # what matters is checked below, so numpy's warnings are not shown to the user
    with np.errstate(all="ignore"):
        for t_a, t_b in itertools.pairwise(edges):
            elevator_cmd, power_cmd = (float(v) for v in commands(np.array(t_a)))
            rates = budget.wrap(rates_for(elevator_cmd, power_cmd))
            try:
                solution = solve_ivp(
                    rates,
                    (t_a, t_b),
                    z_start,
                    method="DOP853",
                    rtol=rtol,
                    atol=atol,
                    dense_output=True,
                    events=[e[1] for e in events] or None,
                )
            except _WorkLimitReached:
                raise NoSolutionError(
                    f"the integrator gave up after {budget.limit:.3g} evaluations of the equations "
                    f"of motion, near t = {budget.last_time_s:.6g} s of duration_s = "
                    f"{duration_s:g} s: the run is too long, too rough or too stiff"
                ) from None
            if solution.status < 0 or not np.all(np.isfinite(solution.y[:, -1])):
                raise NoSolutionError(_integration_failure(solution, t_a))
            starts.append(float(t_a))
            solutions.append(solution.sol)
            z_start = solution.y[:, -1]
            if solution.status == 1:  # a terminal event fired
                fired = next(i for i, te in enumerate(solution.t_events) if te.size)
                stop_reason, stop_time = events[fired][0], float(solution.t[-1])
                break
    return _Trajectory(starts, solutions), stop_reason, stop_time


def _fixed_step_limit(aircraft: Aircraft, setup: FlightTestSetup, x0: NDArray[np.float64]) -> float:
    """The longest fixed Runge-Kutta step of a run (method ``"rk4"``) [s].

    At most :data:`SAMPLED_MAX_STEP_S` and a quarter of the fastest time constant (the servo,
    the spool or the airframe): classical RK4 is stable up to |lambda h| = 2.79, and at
    |lambda h| = 1/4 its error per step is (1/4)^5 / 120, about 1e-5 of that mode's change.
    With turbulence, at most half its sample spacing, so that every wiggle of the interpolated
    gusts is resolved. With the servo, at most 1/50 of its lag: its rate and position limits
    are kinks in the equations, which a fixed step integrates to low order only where they
    bind; at tau/50 a +-40 deg doublet that drives the GFF's servo into both limits stays within
    6e-7 rad in alpha of the adaptive reference (4.7e-5 rad at tau/4).
    """
    limit = min(
        SAMPLED_MAX_STEP_S,
        _FIXED_STEP_TIME_CONSTANTS * _fastest_time_constant(aircraft, setup, x0)[0],
    )
    if setup.turbulence is not None:
        limit = min(limit, 0.5 / setup.turbulence_rate_hz)
    servo = setup.subsystems(aircraft).actuator
    if servo is not None:
        limit = min(limit, SERVO_STEP_LAGS * servo.time_constant_s)
    return limit


def _switch_times(*sets: ArrayLike) -> NDArray[np.float64]:
    """The sorted union of several sets of switch times [s]. A single non-empty set that is
    strictly increasing already (an input's breakpoints) is taken as it is: a logged input's
    thousands of samples need no sort."""
    given = [np.asarray(times, dtype=float).reshape(-1) for times in sets]
    filled = [times for times in given if times.size]
    if len(filled) == 1 and np.all(np.diff(filled[0]) > 0):
        return filled[0]
    return np.unique(np.concatenate(given))


def _fixed_steps(
    aircraft: Aircraft, setup: FlightTestSetup, x0: NDArray[np.float64], edges: NDArray[np.float64]
) -> NDArray[np.int64]:
    """How many fixed steps each span between switches is cut into; refuses too many."""
    limit_s = _fixed_step_limit(aircraft, setup, x0)
    with np.errstate(all="ignore"):
        spans = np.ceil(np.diff(edges) / limit_s * (1 - 1e-12))
    total = float(spans.sum())
    most = MAX_RHS_EVALUATIONS / _EVALUATIONS_PER_RK4_STEP
    if not total <= most:
        fastest, what = _fastest_time_constant(aircraft, setup, x0)
        raise InputError(
            f"method 'rk4' integrates in fixed steps of at most {limit_s:.3g} s "
            f"({what} {fastest:.3g} s): duration_s = {edges[-1]:g} s needs {total:.3g} steps, "
            f"and the limit is {most:.3g} (real servo, spool and airframe time constants are "
            "above about 1 ms)"
        )
    return spans.astype(np.int64)


@dataclass(frozen=True)
class _FixedStepTrajectory:
    """Classical RK4 steps as one function of time, by its continuous extension.

    ``x(t_k + theta h) = x_k + h (b1 k1 + b2 k2 + b3 k3 + b4 k4)`` with
    ``b1 = theta - 3 theta^2 / 2 + 2 theta^3 / 3``, ``b2 = b3 = theta^2 - 2 theta^3 / 3``,
    ``b4 = -theta^2 / 2 + 2 theta^3 / 3`` (third order; at theta = 1 the step itself; Hairer,
    Norsett & Wanner, Solving ODEs I, section II.6).
    """

    grid_s: NDArray[np.float64]  # (n + 1,) step ends
    states: NDArray[np.float64]  # (n + 1, m) states at the step ends
    stages: NDArray[np.float64]  # (n, 4, m) the four stage derivatives of each step
    last_only: bool = False  # stages is (1, 4, m): the last step's; elsewhere step ends only

    def __call__(self, time_s: NDArray[np.float64]) -> NDArray[np.float64]:
        t = np.asarray(time_s, dtype=float)
        if _grid_prefix(t, self.grid_s):  # the output times are the first step ends
            return self.states[: t.size].copy()
        count = self.grid_s.size - 1
        index = np.clip(np.searchsorted(self.grid_s, t, side="right") - 1, 0, max(count - 1, 0))
        if count == 0:
            return self.states[index].copy()
        h = self.grid_s[index + 1] - self.grid_s[index]
        theta = (t - self.grid_s[index]) / h
        if self.last_only:  # a time within 1e-9 of a step of a step end is that step end
            ends = theta >= 1.0 - _ON_GRID
            index, theta = np.where(ends, index + 1, index), np.where(ends, 0.0, theta)
            theta[theta <= _ON_GRID] = 0.0
        out = self.states[index].copy()
        inside = theta > 0
        if self.last_only:
            if np.any(index[inside] != count - 1):
                raise RuntimeError("the continuous extension was asked between two step ends")
            k = np.broadcast_to(self.stages[0], (int(inside.sum()), *self.stages.shape[1:]))
        else:
            k = self.stages[index[inside]]
        theta, h = theta[inside], h[inside]
        b1 = theta - 1.5 * theta**2 + 2.0 / 3.0 * theta**3
        b23 = theta**2 - 2.0 / 3.0 * theta**3
        b4 = -0.5 * theta**2 + 2.0 / 3.0 * theta**3
        weights = np.stack((b1, b23, b23, b4), axis=-1) * h[:, None]  # (m, 4)
        out[inside] += np.einsum("ij,ijk->ik", weights, k)
        return out


def _grid_prefix(time_s: NDArray[np.float64], grid_s: NDArray[np.float64]) -> bool:
    """True when the times are the grid's first step ends, each within 1e-9 of a step (the
    common case of output samples at the step rate: no search is needed)."""
    if time_s.ndim != 1 or not 0 < time_s.size <= grid_s.size:
        return False
    if grid_s.size == 1:
        return bool(time_s[0] == grid_s[0])
    tolerance = _ON_GRID * float(np.min(np.diff(grid_s)))
    return bool(np.all(np.abs(time_s - grid_s[: time_s.size]) <= tolerance))


def _on_grid(time_s: NDArray[np.float64], grid_s: NDArray[np.float64]) -> bool:
    """True when every time is within 1e-9 of a step of some step end."""
    if _grid_prefix(time_s, grid_s):
        return True
    after = np.clip(np.searchsorted(grid_s, time_s), 1, grid_s.size - 1)
    step = grid_s[after] - grid_s[after - 1]
    gap = np.minimum(grid_s[after] - time_s, time_s - grid_s[after - 1])
    return bool(np.all(np.abs(gap) <= _ON_GRID * step))


def _stop_within_last_step(
    trajectory: _FixedStepTrajectory, events: list[_Event], fired: list[int]
) -> tuple[str, float]:
    """The first event to fire inside the last step, found on the continuous extension by
    Brent's method: its reason and time [s]."""
    from scipy.optimize import brentq

    t_a, t_b = float(trajectory.grid_s[-2]), float(trajectory.grid_s[-1])

    def along(i: int) -> Callable[[float], float]:
        g = events[i][1]
        return lambda t: float(g(t, trajectory(np.array([t]))[0]))

    roots = [(brentq(along(i), t_a, t_b, xtol=1e-12), i) for i in fired]
    stop_time, first = min(roots)
    return events[first][0], float(stop_time)


def _step_inputs(
    signals: tuple[PiecewiseConstant | Sampled, PiecewiseConstant | Sampled],
    grid_s: NDArray[np.float64],
) -> NDArray[np.float64]:
    """The elevator and power increments at each step's three input stages
    (:func:`gffsim.integrator.stage_commands`), shape ``(n, 3, 2)``."""
    from gffsim.integrator import stage_commands

    commands = np.zeros((grid_s.size - 1, 3, 2))
    for j, signal in enumerate(signals):
        if not signal.is_zero:  # a signal held at zero (no input) needs no evaluation
            stage_commands(signal, grid_s, out=commands[:, :, j])
    return commands


def _held_on_grid(
    time_s: NDArray[np.float64],
    grid_s: NDArray[np.float64],
    step_inputs: NDArray[np.float64],
    bases: tuple[float, float],
    *signals: PiecewiseConstant | Sampled,
) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """The elevator and power commands at output times that are the grid's first step ends,
    read from the step inputs the loop flew (no search of the signals), or None when the
    times are not such step ends or an input is not held.

    Every switch of a held input is a step end, so at a time at or after step end k the input
    is step k's, and at a time within 1e-9 of a step before it (an output time ``k / rate_hz``
    against a sample time rounded a little later) step k - 1's: the signals' own values there,
    exactly. At the last step end, the signals are read.
    """
    if not all(s.held for s in signals) or not _grid_prefix(time_s, grid_s):
        return None
    count, steps = time_s.size, grid_s.size - 1
    # the step whose input holds at each time (the first time is the grid's start, 0)
    step = np.arange(count)
    step -= time_s < grid_s[:count]
    at_end = step[-1] == steps
    step[-1] = min(step[-1], steps - 1)
    commands = []
    for j, (signal, base) in enumerate(zip(signals, bases, strict=True)):
        value = step_inputs[:, 0, j][step]
        if at_end and not signal.is_zero:
            value[-1] = float(signal(grid_s[steps]))
        commands.append(base + value)
    return commands[0], commands[1]


def _integrate_compiled(
    aircraft: Aircraft,
    layout: VehicleLayout,
    base: tuple[float, float],
    commands: NDArray[np.float64],
    grid_s: NDArray[np.float64],
    start: tuple[NDArray[np.float64], float, float],
    wind: WindField | None,
    events: list[_Event],
    duration_s: float,
    limits: tuple[float, float],
    every_stage: bool = True,
) -> tuple[_FixedStepTrajectory, str, float]:
    """Classical RK4 of the vehicle in the compiled kernel (:func:`gffsim.integrator.
    fly_path`), on ``grid_s``, whose steps end on every input switch. The inputs at every
    stage time (start, middle, just before the end; ``commands``, from :func:`_step_inputs`)
    and the wind at every step end and middle are evaluated once, before the loop. No step
    straddles a switch, so a held input is
    integrated exactly as held; a linearly interpolated one is evaluated at each stage time.
    Numba compiles the kernel on the first run on a machine and caches it; without numba the
    same loop runs in Python.

    ``start`` is the rigid-body state, the elevator and the thrust at the start (the servo's
    and spool's initial positions). Returns the trajectory in the layout's states, the stop
    reason and the stop time [s].
    """
    from gffsim import _numba
    from gffsim.integrator import fly_path

    steps = grid_s.size - 1
    gusts = None
    if wind is not None:
        times = np.empty(2 * steps + 1)
        times[0::2], times[1::2] = grid_s, 0.5 * (grid_s[:-1] + grid_s[1:])
        gusts = np.column_stack(wind(times))
    x0, elevator0, thrust0 = start
    vehicle = (layout.elevator is not None, layout.thrust is not None, layout.fuel is not None)
    states, stages, flown, fired = fly_path(
        np.array(kernel_row(aircraft), dtype=float),
        np.concatenate((x0, [elevator0, thrust0, 0.0])),
        np.array(base, dtype=float),
        grid_s,
        commands,
        gusts,
        *limits,
        compiled=_numba.available(),
        vehicle=vehicle,
        every_stage=every_stage,
    )
    # the kernel's vehicle state keeps all nine; the layout only the subsystems flown (a
    # view when they are the first columns, as for the rigid aircraft alone)
    columns = [*range(len(State)), *(6 + j for j in range(3) if vehicle[j])]
    kept = slice(0, len(columns)) if columns == list(range(len(columns))) else columns
    states, stages = states[:, kept], stages[:, :, kept]
    if fired < 0:
        raise NoSolutionError(
            f"the simulation diverged near t = {grid_s[flown]:.6g} s: a state became infinite "
            "or NaN (the model's figures are far outside a flying aircraft's)"
        )
    trajectory = _FixedStepTrajectory(
        grid_s[: flown + 1], states, stages, last_only=not every_stage
    )
    if fired == 0:
        return trajectory, COMPLETED, float(duration_s)
    # the kernel's limits are the events, in the same order (fuel last, when it burns)
    reached = [j for j in range(len(events)) if fired & (1 << j)]
    return (trajectory, *_stop_within_last_step(trajectory, events, reached))


def _pilot_design(
    aircraft: Aircraft, trim: TrimResult, pilot: Pilot | PilotDesign, parts: Any
) -> PilotDesign:
    """The pilot designed at the trim with the run's servo and engine (or the one given,
    checked against them)."""
    from gffsim.pilot.design import Pilot, PilotDesign, design_pilot

    servo, engine = parts.actuator is not None, parts.engine is not None
    if isinstance(pilot, Pilot):
        return design_pilot(aircraft, trim, pilot, engine=engine, servo=servo)
    if not isinstance(pilot, PilotDesign):
        raise InputError(f"pilot must be a Pilot or a PilotDesign, not {type(pilot).__name__}")
    if (pilot.servo, pilot.engine) != (servo, engine):
        raise InputError(
            f"the pilot was designed with servo {pilot.servo} and engine {pilot.engine}; this "
            f"run flies servo {servo} and engine {engine}"
        )
    return pilot


def _integrate_piloted(
    aircraft: Aircraft,
    design: PilotDesign,
    signals: tuple[PiecewiseConstant | Sampled, PiecewiseConstant | Sampled],
    grid_s: NDArray[np.float64],
    start: tuple[NDArray[np.float64], float, float],
    wind: WindField | None,
    events: list[_Event],
    duration_s: float,
    limits: tuple[float, float],
    burn_fuel: bool,
    every_stage: bool = True,
) -> tuple[_FixedStepTrajectory, str, float, NDArray[np.float64]]:
    """:func:`_integrate_compiled` with the pilot in the loop (:func:`gffsim.pilot.loop.
    fly_piloted`); also returns the pilot's increments at its samples ``(J, 2)``."""
    from gffsim import _numba
    from gffsim.integrator import stage_commands
    from gffsim.pilot.loop import fly_piloted, hands_off_samples

    steps = grid_s.size - 1
    commands = np.empty((steps, 3, 2))
    commands[:, :, 0] = stage_commands(signals[0], grid_s)
    commands[:, :, 1] = stage_commands(signals[1], grid_s)
    gusts = None
    if wind is not None:
        times = np.empty(2 * steps + 1)
        times[0::2], times[1::2] = grid_s, 0.5 * (grid_s[:-1] + grid_s[1:])
        gusts = np.column_stack(wind(times))
    pilot_times = design.sample_times(duration_s)
    sample_step = np.searchsorted(grid_s, pilot_times - 1e-9 * design.period_s)
    if not np.allclose(grid_s[sample_step], pilot_times, rtol=0, atol=1e-9 * design.period_s):
        raise RuntimeError("the pilot's samples are not on the step grid")
    frozen = hands_off_samples(signals, pilot_times, design.pilot.hands_off_s)
    x0, elevator0, thrust0 = start
    vehicle = (design.servo, design.engine, burn_fuel)
    states, stages, flown, fired, pilot_out = fly_piloted(
        np.array(kernel_row(aircraft), dtype=float),
        np.concatenate((x0, [elevator0, thrust0, 0.0])),
        np.array(design.references[3:5], dtype=float),
        grid_s,
        commands,
        gusts,
        limits,
        (sample_step, frozen),
        design,
        compiled=_numba.available(),
        vehicle=vehicle,
        every_stage=every_stage,
    )
    columns = [*range(len(State)), *(6 + j for j in range(3) if vehicle[j])]
    states, stages = states[:, columns], stages[:, :, columns]
    if fired < 0:
        raise NoSolutionError(
            f"the simulation diverged near t = {grid_s[flown]:.6g} s: a state became infinite "
            "or NaN (the model's figures are far outside a flying aircraft's)"
        )
    trajectory = _FixedStepTrajectory(
        grid_s[: flown + 1], states, stages, last_only=not every_stage
    )
    if fired == 0:
        return trajectory, COMPLETED, float(duration_s), pilot_out
    reached = [j for j in range(len(events)) if fired & (1 << j)]
    reason, stop_s = _stop_within_last_step(trajectory, events, reached)
    return trajectory, reason, stop_s, pilot_out


def _wrap_at_commas(text: str, *, width: int, indent: str) -> list[str]:
    """Lines of at most ``width`` characters, broken after a comma or semicolon only."""
    lines: list[str] = []
    for piece in re.split(r"(?<=[,;]) ", text):
        if lines and len(lines[-1]) + 1 + len(piece) <= width:
            lines[-1] += " " + piece
        else:
            lines.append(piece if not lines else indent + piece)
    return lines


class _WorkLimitReached(Exception):
    """Raised inside the right-hand side when the evaluation budget is spent."""


@dataclass
class _Budget:
    """Counts evaluations of the right-hand side and stops the integrator beyond a limit."""

    limit: float
    count: int = 0
    last_time_s: float = 0.0

    def wrap(
        self, rates: Callable[[float, NDArray[np.float64]], NDArray[np.float64]]
    ) -> Callable[[float, NDArray[np.float64]], NDArray[np.float64]]:
        def counted(t: float, z: NDArray[np.float64]) -> NDArray[np.float64]:
            self.count += 1
            if self.count > self.limit:
                self.last_time_s = float(t)
                raise _WorkLimitReached
            return rates(t, z)

        return counted


def _integration_failure(solution: Any, t_start: float) -> str:
    """One line of our own for an integrator failure (scipy's text can span lines)."""
    t_end = float(solution.t[-1]) if solution.t.size else t_start
    if not np.all(np.isfinite(solution.y[:, -1])):
        return (
            f"the simulation diverged near t = {t_end:.6g} s: a state became infinite or NaN "
            "(the model's figures are far outside a flying aircraft's)"
        )
    message = " ".join(str(solution.message).split())
    if "step size" in message.lower():
        reason = "the step size it needs fell below the resolution of the time axis"
    else:
        reason = shown(message)
    return (
        f"the integrator could not continue at t = {t_end:.6g} s: {reason} "
        "(the equations of motion are too stiff or not finite there)"
    )


def _fastest_time_constant(
    aircraft: Aircraft, setup: FlightTestSetup, x0: NDArray[np.float64]
) -> tuple[float, str]:
    """The shortest time scale of the run [s], and what sets it.

    Candidates: the servo's lag, the spool's lags, and the airframe's fastest rates at the
    start (pitch damping M_q, pitch stiffness sqrt(M_alpha), lift curve Z_alpha, drag X_V), from
    the dimensional derivatives of the linear model (Etkin & Reid, Dynamics of Flight, ch. 7).
    """
    speed, height = float(x0[State.AIRSPEED]), float(x0[State.ALTITUDE])
    with np.errstate(all="ignore"):
        q_bar_s = 0.5 * float(density_kgpm3(height)) * speed**2 * aircraft.wing_area_m2
        a = aircraft.aero
        cm_alpha, cl_alpha, cd = abs(a.cm_alpha_per_rad), abs(a.cl_alpha_per_rad), a.cd0
        if aircraft.aero_tables is not None:  # the steepest the tables get, as simulate_batch
            lift, drag, moment = steepest(kernel_parameters(aircraft)[0, P_TABLES:])
            cl_alpha = cl_alpha if lift is None else lift
            cd = cd if drag is None else drag
            cm_alpha = cm_alpha if moment is None else moment
        chord, inertia, mass = aircraft.mean_chord_m, aircraft.inertia_yy_kgm2, aircraft.mass_kg
        rates = (
            q_bar_s * chord**2 * abs(a.cm_q_per_rad) / (2 * speed * inertia),  # M_q
            math.sqrt(q_bar_s * chord * cm_alpha / inertia),  # sqrt(M_alpha)
            q_bar_s * cl_alpha / (mass * speed),  # Z_alpha / V
            2 * q_bar_s * cd / (mass * speed),  # X_V
        )
    fastest = max(rates)
    candidates = [
        (
            1.0 / fastest if fastest > 0 else math.inf,
            f"the airframe's fastest rate at the start ({fastest:.3g} 1/s, from the mass, "
            "inertia and derivatives) gives a time constant of",
        )
    ]
    parts = setup.subsystems(aircraft)
    if parts.actuator is not None:
        candidates.append((parts.actuator.time_constant_s, "the servo's time_constant_s is"))
    if parts.engine is not None:
        e = parts.engine
        candidates.append((e.spool_up_time_constant_s, "the engine's spool_up_time_constant_s is"))
        candidates.append(
            (e.spool_down_time_constant_s, "the engine's spool_down_time_constant_s is")
        )
    return min(candidates)


def _output_columns(setup: FlightTestSetup, layout: VehicleLayout, sensor_count: int) -> int:
    """How many columns the run's table has (see SimulationResult.columns)."""
    count = len(CSV_COLUMNS) + 1  # and nz_g
    count += (layout.elevator is not None) + (layout.thrust is not None)
    count += 2 * (layout.fuel is not None) + 4 * setup.has_wind + sensor_count
    return count


def _check_work(
    aircraft: Aircraft,
    setup: FlightTestSetup,
    layout: VehicleLayout,
    x0: NDArray[np.float64],
    duration_s: float,
    rate_hz: float,
    segments: int,
    fixed_steps: int = 0,
) -> float:
    """Refuse, before any allocation, a run beyond the bounds of the module docstring.

    ``fixed_steps`` is the number of fixed Runge-Kutta steps of a run with a sampled input
    (0 for the adaptive integrator); each costs four evaluations, and nothing else does.

    Returns the estimated number of evaluations of the equations of motion.
    """
    sensors = setup.subsystems(aircraft).sensors
    for sensor in sensors:
        count = duration_s * sensor.rate_hz + 1
        if count > MAX_SENSOR_SAMPLES:
            raise InputError(
                f"sensor {sensor.signal}: rate_hz = {sensor.rate_hz:g} Hz over duration_s = "
                f"{duration_s:g} s gives {count:.3g} samples; the limit is "
                f"{MAX_SENSOR_SAMPLES:.3g}"
            )
    turbulence_samples = 0.0
    if setup.turbulence is not None:
        parameters = dryden_parameters(float(x0[State.ALTITUDE]), setup.turbulence)
        turbulence_samples = turbulence_sample_count(
            parameters, float(x0[State.AIRSPEED]), duration_s + 1.0, setup.turbulence_rate_hz
        )
        if turbulence_samples > MAX_TURBULENCE_SAMPLES:
            raise InputError(
                f"turbulence over duration_s = {duration_s:g} s at turbulence_rate_hz = "
                f"{setup.turbulence_rate_hz:g} Hz needs {turbulence_samples:.3g} samples; "
                f"the limit is {MAX_TURBULENCE_SAMPLES:.3g}"
            )
    # evaluations of the equations of motion
    still_air = _EVALUATIONS_PER_S * duration_s + _EVALUATIONS_PER_SEGMENT * segments
    rough = _EVALUATIONS_PER_TURBULENCE_SAMPLE * setup.turbulence_rate_hz * duration_s
    rough = rough if setup.turbulence is not None else 0.0
    fastest = _fastest_time_constant(aircraft, setup, x0)
    stiff = _EVALUATIONS_PER_TIME_CONSTANT * duration_s / fastest[0]
    evaluations = still_air + rough + stiff
    if fixed_steps:
        still_air, rough, stiff = _EVALUATIONS_PER_RK4_STEP * fixed_steps, 0.0, 0.0
        evaluations = still_air
    if evaluations > MAX_RHS_EVALUATIONS:
        limit = f"the limit is {MAX_RHS_EVALUATIONS:.3g}"
        if stiff >= rough and stiff >= still_air:
            raise InputError(
                f"{fastest[1]} {fastest[0]:.3g} s, which makes the equations stiff: a run of "
                f"duration_s = {duration_s:g} s would need about {evaluations:.3g} evaluations "
                f"of the equations of motion, and {limit} (real servo, spool and airframe "
                "time constants are above about 1 ms)"
            )
        if setup.turbulence is not None:
            most_s = MAX_RHS_EVALUATIONS / (
                _EVALUATIONS_PER_TURBULENCE_SAMPLE * setup.turbulence_rate_hz + _EVALUATIONS_PER_S
            )
            raise InputError(
                f"duration_s = {duration_s:g} s of turbulence at turbulence_rate_hz = "
                f"{setup.turbulence_rate_hz:g} Hz would need about {evaluations:.3g} evaluations "
                f"of the equations of motion; {limit}, about {most_s:.3g} s at that rate"
            )
        raise InputError(
            f"duration_s = {duration_s:g} s would need about {evaluations:.3g} evaluations of "
            f"the equations of motion; {limit}"
        )
    # peak memory, estimated
    output_samples = duration_s * rate_hz + 1
    columns = _output_columns(setup, layout, len(sensors))
    sensor_samples = sum(duration_s * sensor.rate_hz + 1 for sensor in sensors)
    memory = (
        8.0 * output_samples * (2 * columns + 2 * len(layout.names) + 4)
        + 8.0 * 4 * sensor_samples
        + 8.0 * 40 * min(sensor_samples, len(sensors) * _CHUNK_SAMPLES)
        + 130.0 * turbulence_samples
        + _BYTES_PER_STEP * evaluations / _EVALUATIONS_PER_STEP
    )
    if memory > MAX_MEMORY_BYTES:
        raise InputError(
            f"the run would need about {memory / 2**30:.3g} GiB ({output_samples:.3g} output "
            f"samples x {columns} columns at rate_hz = {rate_hz:g} Hz, "
            f"{sensor_samples:.3g} sensor samples); the limit is "
            f"{MAX_MEMORY_BYTES / 2**30:g} GiB: lower duration_s or rate_hz"
        )
    return evaluations


def _describe_inputs(
    elevator: PiecewiseConstant | Sampled, power: PiecewiseConstant | Sampled, *, engine: bool
) -> str:
    """The run's inputs in words, e.g. ``"elevator doublet +1 deg, start 1 s, ..."``."""
    words = []
    if not elevator.is_zero:
        words.append("elevator " + elevator.describe("deg", math.degrees(1.0)))
    if not power.is_zero:
        words.append("throttle " + power.describe() if engine else "thrust " + power.describe("N"))
    return "; ".join(words) if words else "none"


def _true_for_sensor(signals: dict[str, NDArray[np.float64]], signal: str) -> NDArray[np.float64]:
    """What a sensor sees: a pitot and a vane sense the air-relative airspeed and alpha."""
    air = {"airspeed_mps": "air_airspeed_mps", "alpha_rad": "air_alpha_rad"}
    return signals[air[signal]] if signal in air and air[signal] in signals else signals[signal]


def _child_seed(seed: int | None, index: int) -> int | None:
    """Independent, reproducible seeds for turbulence (0) and sensors (1) from one seed."""
    if seed is None:
        return None
    return int(np.random.SeedSequence([seed, index]).generate_state(1)[0])


def _check_elevator(
    aircraft: Aircraft, base_rad: float, signal: PiecewiseConstant | Sampled
) -> None:
    low, high = (base_rad + v for v in signal.value_range)
    if high > aircraft.elevator_max_rad or low < aircraft.elevator_min_rad:
        worst = high if high > aircraft.elevator_max_rad else low
        limit = aircraft.elevator_max_rad if worst == high else aircraft.elevator_min_rad
        raise InputError(
            f"the elevator input reaches {np.degrees(worst):+.4g} deg (trim plus manoeuvre), "
            f"beyond the limit {np.degrees(limit):+.2f} deg"
        )
