"""Gains of the pilot in the loop, designed from the linear model at the trim.

The pilot (or autopilot) samples the aircraft at ``rate_hz`` and holds its commands until the
next sample (zero-order hold), as a flight controller does. The design model is
:func:`gffsim.analysis.linearize` at the trim (the rigid body on V, alpha, theta, q, h), with
the elevator servo (a lag ``1 / tau``) and the engine spool (a lag at the mean of its spool-up
and spool-down rates, which is what small symmetric perturbations see) when the flight has
them, sampled with a zero-order hold (one matrix exponential; Franklin, Powell & Workman,
*Digital Control of Dynamic Systems*, 3rd ed., section 4.3). All gains act on deviations from
the trim, whose theta, airspeed, altitude, elevator and throttle are the references.

``hold`` (:data:`HOLD`): the autopilot
    Pitch attitude by the elevator and airspeed by the throttle, with the altitude held by a
    slow outer loop, as ArduPilot's FBWA and TECS do together. The law is a state feedback
    ``u = -K (x - x_trim, I_h, I_V)`` over the states the flight controller estimates (airspeed,
    alpha, theta, pitch rate, altitude, the servo's position and the thrust) and two
    integrators of the altitude and airspeed errors, ``I_h`` and ``I_V`` (sums of ``T e``), so
    neither has a standing error. ``K`` places every pole of the sampled closed loop
    (:func:`scipy.signal.place_poles`, the robust method of Kautsky, Nichols & Van Dooren 1985):
    the attitude pair at the stated bandwidth omega and damping zeta, the flight path's real
    pole at -omega/2, the airspeed pair at omega/5 and the altitude pair at omega/6 (damping
    zeta), the servo and the spool where they are. The elevator's gains fall mostly on theta
    and q, the throttle's on airspeed and its integrator.

``crossover`` (:data:`CROSSOVER`): McRuer's crossover pilot
    A human pilot on pitch attitude adapts a gain and a lead, ``Y_p = K_p (1 + T_L s)
    e^{-tau s}``, so that the open loop near crossover is ``Y_p Y_c = omega_c e^{-tau s} / s``
    (McRuer & Krendel, *Mathematical Models of Human Pilot Behavior*, AGARDograph 188, 1974;
    McRuer & Jex, IEEE Trans. HFE-8, 1967). The delay is a line of ``tau rate_hz`` samples;
    ``K_p`` (on the attitude error) and ``-K_p T_L`` (on the pitch rate, the error's rate
    being -q) solve
    ``L(e^{j omega_c T}) = -j e^{-j omega_c tau}`` on the airframe with the throttle fixed,
    which is linear in them. The pilot's attitude target and the throttle come from slow outer
    loops on altitude and airspeed: a linear-quadratic regulator
    (:func:`scipy.linalg.solve_discrete_are`) on the whole loop, weighted by Bryson's rule
    (2 m of altitude, 1 m/s of airspeed, 3 deg of attitude target, a tenth of the throttle).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gffsim.aircraft.model import Aircraft
from gffsim.errors import InputError, NoSolutionError
from gffsim.pilot.ranges import (
    BANDWIDTH_RANGE_RADPS,
    DAMPING_RANGE,
    DEFAULT_CROSSOVER_RADPS,
    DEFAULT_DAMPING,
    DEFAULT_DELAY_S,
    DEFAULT_HANDS_OFF_S,
    DEFAULT_HOLD_BANDWIDTH_RADPS,
    DEFAULT_RATE_HZ,
    DELAY_RANGE_S,
    RATE_RANGE_HZ,
)
from gffsim.trim import TrimResult

__all__ = [
    "BANDWIDTH_RANGE_RADPS",
    "CROSSOVER",
    "DAMPING_RANGE",
    "DEFAULT_CROSSOVER_RADPS",
    "DEFAULT_DAMPING",
    "DEFAULT_DELAY_S",
    "DEFAULT_HOLD_BANDWIDTH_RADPS",
    "DEFAULT_RATE_HZ",
    "DELAY_RANGE_S",
    "HOLD",
    "KINDS",
    "RATE_RANGE_HZ",
    "Pilot",
    "PilotDesign",
    "design_pilot",
]

HOLD = "hold"
CROSSOVER = "crossover"
KINDS = (HOLD, CROSSOVER)
PATH_SHARE = 0.5  # the flight path's real pole, a share of the bandwidth
SPEED_SHARE = 1.0 / 5.0  # the airspeed pair
ALTITUDE_SHARE = 1.0 / 6.0  # the altitude pair
_BRYSON = {"altitude_m": 2.0, "airspeed_mps": 1.0, "theta_rad": math.radians(3.0), "power": 0.1}
_INTEGRATOR_S = 5.0  # the integrators' weights: the error over this long


@dataclass(frozen=True)
class Pilot:
    """What flies the aircraft: the kind of pilot and its design targets.

    Attributes
    ----------
    kind
        ``"hold"``: the autopilot's attitude hold with speed and altitude held;
        ``"crossover"``: McRuer's crossover pilot on pitch attitude (the same speed and
        altitude loops).
    bandwidth_radps
        The hold's attitude bandwidth, or the crossover frequency omega_c [rad/s],
        0.5 to 8; None for the default of the kind (2.5 for the hold, 3 for the crossover
        pilot).
    damping
        Damping ratio of the placed pairs [-], 0.3 to 1.
    rate_hz
        Loop rate [Hz], 10 to 400: commands are computed from the state at each sample and
        held until the next.
    delay_s
        The crossover pilot's time delay tau [s], 0 to 0.5, a whole number of samples
        (the hold has none).
    hands_off_s
        How long the pilot stays hands-off after a manoeuvre's last switch [s], 0 or more.
    """

    kind: str = HOLD
    bandwidth_radps: float | None = None
    damping: float = DEFAULT_DAMPING
    rate_hz: float = DEFAULT_RATE_HZ
    delay_s: float = DEFAULT_DELAY_S
    hands_off_s: float = DEFAULT_HANDS_OFF_S

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InputError(f"pilot kind {self.kind!r} must be one of {', '.join(KINDS)}")
        _check_range("pilot bandwidth_radps", self.bandwidth, BANDWIDTH_RANGE_RADPS, "rad/s")
        _check_range("pilot damping", self.damping, DAMPING_RANGE, "")
        _check_range("pilot rate_hz", self.rate_hz, RATE_RANGE_HZ, "Hz")
        _check_range("pilot delay_s", self.delay_s, DELAY_RANGE_S, "s")
        if not (math.isfinite(self.hands_off_s) and self.hands_off_s >= 0):
            raise InputError(f"pilot hands_off_s = {self.hands_off_s:g} must be 0 or more")
        samples = self.delay_s * self.rate_hz
        lag_deg = math.degrees(self.bandwidth * self.delay_s)
        if self.kind == CROSSOVER and lag_deg >= 90.0:  # McRuer: phase margin 90 - omega_c tau
            raise InputError(
                f"pilot bandwidth_radps x delay_s (--pilot-bandwidth x --pilot-delay) = "
                f"{self.bandwidth:g} rad/s x {self.delay_s:g} s = {lag_deg:.1f} deg leaves the "
                "crossover pilot no phase margin (90 deg - omega_c tau); lower either"
            )
        if self.kind == CROSSOVER and abs(samples - round(samples)) > 1e-9:
            raise InputError(
                f"pilot delay_s = {self.delay_s:g} s is not a whole number of samples at "
                f"rate_hz = {self.rate_hz:g} Hz"
            )

    @property
    def bandwidth(self) -> float:
        """The bandwidth or crossover frequency in force [rad/s]."""
        if self.bandwidth_radps is not None:
            return float(self.bandwidth_radps)
        return DEFAULT_HOLD_BANDWIDTH_RADPS if self.kind == HOLD else DEFAULT_CROSSOVER_RADPS

    @property
    def delay_samples(self) -> int:
        """The pilot's delay in samples (0 for the hold)."""
        return round(self.delay_s * self.rate_hz) if self.kind == CROSSOVER else 0

    def describe(self) -> str:
        """The pilot in words, e.g. ``"attitude hold 2.5 rad/s, zeta 0.7, 50 Hz"``."""
        if self.kind == HOLD:
            return (
                f"attitude hold {self.bandwidth:g} rad/s, zeta {self.damping:g}, speed and "
                f"altitude held, {self.rate_hz:g} Hz"
            )
        return (
            f"crossover pilot omega_c {self.bandwidth:g} rad/s, tau {self.delay_s:g} s, speed "
            f"and altitude held, {self.rate_hz:g} Hz"
        )


def _check_range(name: str, value: float, bounds: tuple[float, float], unit: str) -> None:
    low, high = bounds
    if not (isinstance(value, int | float) and math.isfinite(value) and low <= value <= high):
        raise InputError(f"{name} = {value} is outside {low:g} to {high:g} {unit}".rstrip())


@dataclass(frozen=True)
class PilotDesign:
    """A designed pilot: its gains and the closed loop the linear model predicts.

    The loop's states are ``x = (V - V0, alpha - alpha0, theta - theta0, q, h - h0[, delta -
    delta0][, T - T0], I_h, I_V[, the delay line])`` (:attr:`state_names`).

    - hold: ``(elevator - elevator0, power - power0) = -gains x``;
    - crossover: the pilot's output ``p = gains[0, 0] (theta_c - theta) + gains[0, 1] q``
      (the rest of row 0 zero) enters the delay line, whose last entry is the elevator
      increment; ``(theta_c - theta0, power - power0) = -outer x``.

    Attributes
    ----------
    pilot
        What was asked for.
    gains
        The state-feedback gains (hold), shape ``(2, m)``; for the crossover pilot row 0 holds
        ``K_p`` and ``-K_p T_L`` (on the attitude error and the pitch rate) in its first two
        places, and the rest is zero.
    outer
        The crossover pilot's outer-loop gains, shape ``(2, m)`` (zero for the hold).
    references
        theta0 [rad], V0 [m/s], h0 [m], elevator0 [rad], power0 (throttle [-], or thrust
        [N] without an engine), alpha0 [rad], delta0 [rad], T0 [N].
    engine, servo
        Whether the loop has the spool and the servo.
    state_names
        Names of the loop's states.
    closed_loop
        The closed loop's transition matrix over one sample, Phi_cl.
    targets
        The poles placed (hold), continuous-time equivalents [1/s]; empty for the crossover
        pilot.
    altitude_error_limit_m, airspeed_error_limit_mps
        Larger altitude [m] and airspeed [m/s] errors act as these (the loop's climb and
        acceleration demands are bounded, as TECS bounds them), and do not wind up the
        integrators. Small disturbances never reach them: the design is linear there.
    climb_rate_mps
        The trim's climb rate V0 sin(gamma0) [m/s]: the altitude reference is h0 plus it times
        the time flown, so that a climbing or descending trim is held on its path.
    """

    pilot: Pilot
    gains: NDArray[np.float64]
    outer: NDArray[np.float64]
    references: tuple[float, ...]
    engine: bool
    servo: bool
    state_names: tuple[str, ...]
    closed_loop: NDArray[np.float64]
    targets: tuple[complex, ...]

    altitude_error_limit_m: float = 15.0
    airspeed_error_limit_mps: float = 5.0
    climb_rate_mps: float = 0.0

    @property
    def period_s(self) -> float:
        """The sample period T [s]."""
        return 1.0 / self.pilot.rate_hz

    def sample_times(self, duration_s: float) -> NDArray[np.float64]:
        """The pilot's sample times k / rate before the end of a run [s] (correctly rounded:
        a sample and a manoeuvre's switch at the same time are one grid point).

        Parameters
        ----------
        duration_s
            Length of the run [s].

        Returns
        -------
        numpy.ndarray
            The times, from 0.
        """
        rate = self.pilot.rate_hz
        return np.arange(math.ceil(duration_s * rate * (1 - 1e-12))) / rate

    @property
    def plant_states(self) -> int:
        """How many of the loop's states are the aircraft's."""
        return 5 + self.servo + self.engine

    @property
    def poles(self) -> NDArray[np.complex128]:
        """The closed loop's poles as continuous-time equivalents, ln(z) / T [1/s], sorted.

        The delay line's poles at z = 0 have no equivalent and are left out.
        """
        z = np.linalg.eigvals(self.closed_loop).astype(complex)
        z = z[np.abs(z) > 1e-9]
        s = np.log(z) / self.period_s
        return s[np.lexsort((s.imag, s.real))]

    @property
    def settling_time_s(self) -> float:
        """The 2 % settling time of the slowest closed-loop pole, 4 / min |Re s| [s]."""
        return float(4.0 / np.min(np.abs(self.poles.real)))

    def summary(self) -> str:
        """The pilot, its closed-loop poles and its settling time, in a few lines."""
        poles = ", ".join(
            f"{p.real:.3g}{p.imag:+.3g}j" if p.imag else f"{p.real:.3g}"
            for p in self.poles
            if p.imag >= 0
        )
        return (
            f"{self.pilot.describe()}; closed-loop poles [1/s]: {poles}; settling time "
            f"{self.settling_time_s:.3g} s"
        )


def _plant(
    aircraft: Aircraft, trim: TrimResult, *, engine: bool, servo: bool
) -> tuple[NDArray[np.float64], NDArray[np.float64], list[str]]:
    """The continuous linear plant (A, B) on V, alpha, theta, q, h (and the servo and spool),
    inputs the elevator command [rad] and the power command (throttle, or thrust [N])."""
    from gffsim.analysis.linearize import linearize

    rigid = linearize(aircraft, trim)
    keep = [0, 1, 2, 3, 4]  # the distance flown changes nothing
    names = [rigid.state_names[i] for i in keep]
    a_rigid = rigid.A[np.ix_(keep, keep)]
    b_elevator, b_thrust = rigid.B[keep, 0], rigid.B[keep, 1]
    n = len(keep) + servo + engine
    a, b = np.zeros((n, n)), np.zeros((n, 2))
    a[:5, :5] = a_rigid
    column = 5
    if servo:
        actuator = aircraft.actuator
        assert actuator is not None
        a[:5, column] = b_elevator
        a[column, column] = -1.0 / actuator.time_constant_s  # d(delta)/dt = (cmd - delta) / tau
        b[column, 0] = 1.0 / actuator.time_constant_s
        names.append("elevator_rad")
        column += 1
    else:
        b[:5, 0] = b_elevator
    if engine:
        e = aircraft.engine
        assert e is not None
        rate = 0.5 * (1.0 / e.spool_up_time_constant_s + 1.0 / e.spool_down_time_constant_s)
        a[:5, column] = b_thrust
        a[column, column] = -rate  # dT/dt = (T_idle + throttle (T_max - T_idle) - T) / tau
        b[column, 1] = rate * (aircraft.thrust_max_N - aircraft.thrust_idle_N)
        names.append("thrust_N")
    else:
        b[:5, 1] = b_thrust
    return a, b, names


def _sampled(
    a: NDArray[np.float64], b: NDArray[np.float64], period_s: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Zero-order-hold sampling: Phi = e^{A T}, Gamma = int_0^T e^{A s} ds B (by one matrix
    exponential of [[A, B], [0, 0]] T; Franklin, Powell & Workman, Digital Control, 3rd ed.,
    eq 4.58)."""
    from scipy.linalg import expm

    n, m = b.shape
    block = np.zeros((n + m, n + m))
    block[:n, :n], block[:n, n:] = a, b
    full = expm(block * period_s)
    return full[:n, :n], full[:n, n:]


def _pair(omega: float, zeta: float) -> list[complex]:
    """The poles -zeta omega +- j omega sqrt(1 - zeta^2) [1/s]."""
    imag = omega * math.sqrt(1.0 - zeta * zeta)
    return [complex(-zeta * omega, imag), complex(-zeta * omega, -imag)]


def _response(
    phi: NDArray[np.float64], g: NDArray[np.float64], c: NDArray[np.float64], z: complex
) -> NDArray[np.complex128]:
    """w(z) = C (zI - Phi)^-1 g."""
    return np.asarray(c @ np.linalg.solve(z * np.eye(phi.shape[0]) - phi, g.astype(complex)))


def _augmented(
    a: NDArray[np.float64], b: NDArray[np.float64], period_s: float, delay: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The sampled plant with the integrators I_h += T (h - h0), I_V += T (V - V0) and a
    delay line of ``delay`` samples on the elevator: (Phi, Gamma), Gamma's columns the
    elevator increment (into the line's head when there is one) and the power."""
    n = a.shape[0]
    phi_p, gamma_p = _sampled(a, b, period_s)
    m = n + 2 + delay
    phi, gamma = np.zeros((m, m)), np.zeros((m, 2))
    phi[:n, :n], gamma[:n, 1] = phi_p, gamma_p[:, 1]
    phi[n, n], phi[n, 4] = 1.0, period_s  # I_h
    phi[n + 1, n + 1], phi[n + 1, 0] = 1.0, period_s  # I_V
    if delay:
        head, tail = n + 2, n + 2 + delay - 1
        for k in range(head + 1, tail + 1):
            phi[k, k - 1] = 1.0
        phi[:n, tail] = gamma_p[:, 0]  # the elevator computed ``delay`` samples ago
        gamma[head, 0] = 1.0
    else:
        gamma[:n, 0] = gamma_p[:, 0]
    return phi, gamma


def _hold_gains(
    phi: NDArray[np.float64], gamma: NDArray[np.float64], poles_s: list[complex], period_s: float
) -> NDArray[np.float64]:
    """K placing the sampled closed loop Phi - Gamma K at e^{s T}."""
    from scipy.signal import place_poles

    with warnings.catch_warnings():  # the robust method's own tolerance, not the placement's
        warnings.simplefilter("ignore")
        try:
            placed = place_poles(phi, gamma, np.exp(np.array(poles_s) * period_s), maxiter=30)
        except (ValueError, np.linalg.LinAlgError):
            raise NoSolutionError(
                "the hold's poles cannot be placed at this trim: the elevator and the throttle "
                "do not reach every mode (an elevator or thrust without effect)"
            ) from None
    return np.asarray(placed.gain_matrix, dtype=float)


def _crossover_gains(
    phi: NDArray[np.float64],
    gamma: NDArray[np.float64],
    omega: float,
    delay_s: float,
    period_s: float,
) -> NDArray[np.float64]:
    """(K_p, -K_p T_L) on (theta_c - theta, q): with the loop broken at the pilot's output,
    the return ratio is L = -F w, so F w(z_c) = j e^{-j omega_c tau} at z_c = e^{j omega_c T}."""
    c = np.zeros((2, phi.shape[0]))
    c[0, 2], c[1, 3] = -1.0, 1.0
    w = _response(phi, gamma[:, 0], c, complex(np.exp(1j * omega * period_s)))
    target = 1j * np.exp(-1j * omega * delay_s)
    rows = np.array([[w[0].real, w[1].real], [w[0].imag, w[1].imag]])
    try:
        gains = np.linalg.solve(rows, np.array([target.real, target.imag]))
    except np.linalg.LinAlgError:
        raise NoSolutionError(
            "the crossover pilot cannot be designed at this trim: the elevator does not move "
            "the pitch attitude at the crossover frequency (an elevator without effect)"
        ) from None
    if not np.all(np.isfinite(gains)):
        raise NoSolutionError("the crossover pilot's gains at this trim are not finite")
    return np.asarray(gains, dtype=float)


def _regulator(
    phi: NDArray[np.float64],
    gamma: NDArray[np.float64],
    q_diag: NDArray[np.float64],
    r_diag: NDArray[np.float64],
) -> NDArray[np.float64]:
    """The discrete LQ regulator K = (R + G' P G)^-1 G' P Phi (Franklin, Powell & Workman,
    section 9.3), P from the discrete algebraic Riccati equation."""
    from scipy.linalg import solve_discrete_are

    q, r = np.diag(q_diag), np.diag(r_diag)
    p = solve_discrete_are(phi, gamma, q, r)
    return np.asarray(np.linalg.solve(r + gamma.T @ p @ gamma, gamma.T @ p @ phi), dtype=float)


def design_pilot(
    aircraft: Aircraft,
    trim: TrimResult,
    pilot: Pilot | None = None,
    *,
    engine: bool = False,
    servo: bool = False,
) -> PilotDesign:
    """Design the pilot from the linear model at the trim (see the module documentation).

    Parameters
    ----------
    aircraft
        The aircraft flown.
    trim
        The trim held: its theta, airspeed and altitude are the references.
    pilot
        The pilot and its targets; None for the default attitude hold.
    engine, servo
        Whether the flight has the engine spool (the loop then commands the throttle) and
        the elevator servo; the design's linear model has them too.

    Returns
    -------
    PilotDesign

    Raises
    ------
    InputError
        If the flight asks for an engine or servo the aircraft does not have.
    NoSolutionError
        If the closed loop is not stable (the design cannot hold this trim).
    """
    pilot = pilot if pilot is not None else Pilot()
    if engine and aircraft.engine is None:
        raise InputError(f"engine: aircraft '{aircraft.name}' has no engine model")
    if servo and aircraft.actuator is None:
        raise InputError(f"actuator: aircraft '{aircraft.name}' has no elevator servo model")
    period = 1.0 / pilot.rate_hz
    a, b, names = _plant(aircraft, trim, engine=engine, servo=servo)
    n = len(names)
    delay = pilot.delay_samples
    phi, gamma = _augmented(a, b, period, delay)
    omega, zeta = pilot.bandwidth, pilot.damping
    outer = np.zeros((2, phi.shape[0]))
    targets: list[complex] = []
    if pilot.kind == HOLD:
        targets = [
            *_pair(omega, zeta),
            complex(-PATH_SHARE * omega),
            *_pair(SPEED_SHARE * omega, zeta),
            *_pair(ALTITUDE_SHARE * omega, zeta),
        ]
        if servo:
            targets.append(complex(a[5, 5]))  # the servo and the spool stay where they are
        if engine:
            targets.append(complex(a[n - 1, n - 1]))
        gains = _hold_gains(phi, gamma, targets, period)
        closed = phi - gamma @ gains
    else:
        # the pilot on the airframe alone, throttle fixed, outer loops open
        pilot_gains = _crossover_gains(phi, gamma, omega, pilot.delay_s, period)
        gains = np.zeros((2, phi.shape[0]))
        gains[0, :2] = pilot_gains
        feedback = np.zeros(phi.shape[0])
        feedback[2], feedback[3] = -pilot_gains[0], pilot_gains[1]  # p = K_p (-theta) + K_q q
        inner = phi + np.outer(gamma[:, 0], feedback)
        # the outer inputs: theta_c through K_p into the pilot, and the power
        inputs = np.column_stack((gamma[:, 0] * pilot_gains[0], gamma[:, 1]))
        power_unit = 1.0 if engine else aircraft.thrust_max_N - aircraft.thrust_idle_N
        q_diag = np.zeros(phi.shape[0])
        q_diag[4] = 1.0 / _BRYSON["altitude_m"] ** 2
        q_diag[0] = 1.0 / _BRYSON["airspeed_mps"] ** 2
        q_diag[n] = 1.0 / (_BRYSON["altitude_m"] * _INTEGRATOR_S) ** 2
        q_diag[n + 1] = 1.0 / (_BRYSON["airspeed_mps"] * _INTEGRATOR_S) ** 2
        r_diag = np.array(
            [1.0 / _BRYSON["theta_rad"] ** 2, 1.0 / (_BRYSON["power"] * power_unit) ** 2]
        )
        outer = _regulator(inner, inputs, q_diag * period, r_diag * period)
        closed = inner - inputs @ outer
    radius = float(np.max(np.abs(np.linalg.eigvals(closed))))
    if not (np.all(np.isfinite(gains)) and radius < 1.0):
        raise NoSolutionError(
            f"the {pilot.kind} pilot designed for {omega:g} rad/s cannot hold this trim: its "
            f"closed loop is unstable (a pole at |z| = {radius:.4g}); try another bandwidth"
        )
    engine_model = aircraft.engine
    thrust0 = float(trim.inputs[1])
    power0 = (
        aircraft.throttle_for_thrust(thrust0) if engine_model is not None and engine else thrust0
    )
    return PilotDesign(
        pilot=pilot,
        gains=gains,
        outer=outer,
        references=(
            float(trim.theta_rad),
            float(trim.airspeed_mps),
            float(trim.altitude_m),
            float(trim.inputs[0]),
            float(power0),
            float(trim.alpha_rad),
            float(trim.inputs[0]),
            thrust0,
        ),
        engine=engine,
        servo=servo,
        state_names=(
            *names,
            "altitude_integral_m_s",
            "airspeed_integral_m",
            *(f"elevator_delay_{k + 1}_rad" for k in range(delay)),
        ),
        closed_loop=closed,
        targets=tuple(targets),
        climb_rate_mps=float(trim.airspeed_mps * math.sin(trim.gamma_rad)),
    )
