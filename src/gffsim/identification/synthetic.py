"""Synthetic flight tests: a known aircraft flown through a manoeuvre, measured with noise.

The rehearsal of an identification: :func:`synthetic_flight` trims an aircraft whose
coefficients are known (the "truth"), flies it with :func:`gffsim.simulate.simulate` through
an elevator input held between samples, optionally in Dryden turbulence, and adds Gaussian
white noise of given standard deviations to the measured outputs. What comes out is
:class:`~gffsim.flightdata.FlightData`, as a log reader gives, so the same identification runs
on rehearsals and on real flights, and its answer can be set against the truth.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike

from gffsim.aircraft.model import Aircraft
from gffsim.errors import InputError, shown
from gffsim.flightdata.data import CHANNEL_UNITS, FlightData

__all__ = ["DEFAULT_NOISE", "synthetic_flight"]

DEFAULT_NOISE: Mapping[str, float] = {
    "airspeed_mps": 0.2,
    "alpha_rad": math.radians(0.2),
    "theta_rad": math.radians(0.1),
    "pitch_rate_radps": math.radians(0.3),
    "altitude_m": 0.5,
    "nz_g": 0.01,
}
"""Standard deviations of the white measurement noise [the channel's unit]: an estimate of a
Pixhawk-class installation (pitot, vane, attitude, rate gyro, barometer, accelerometer)."""

_STATES = ("airspeed_mps", "alpha_rad", "theta_rad", "pitch_rate_radps", "altitude_m")
_MEASURED = (*_STATES, "nz_g", "a_x_mps2", "a_z_mps2")


def synthetic_flight(
    aircraft: Aircraft,
    elevator_rad: ArrayLike,
    rate_hz: float,
    *,
    airspeed_mps: float = 40.0,
    altitude_m: float = 100.0,
    noise: Mapping[str, float] | None = None,
    seed: int = 0,
    turbulence: str | None = None,
    source: str = "synthetic flight",
) -> FlightData:
    """Fly an aircraft from trim through an elevator input and measure it with noise.

    Parameters
    ----------
    aircraft
        The "true" aircraft.
    elevator_rad
        Elevator increments over the trim [rad], one per sample at k / rate_hz, held between
        samples; the flight lasts (len - 1) / rate_hz seconds.
    rate_hz
        Sample rate [Hz], 1 to 1000.
    airspeed_mps, altitude_m
        The trim condition: true airspeed [m/s] and altitude [m], level flight.
    noise
        Channel -> standard deviation of its white noise [its unit]; default
        :data:`DEFAULT_NOISE`. The inputs (elevator, thrust) are recorded without noise.
    seed
        Seed of the noise (and of the turbulence).
    turbulence
        Dryden intensity ``"light"``, ``"moderate"`` or ``"severe"``, or None for still air.
    source
        A description for the data.

    Returns
    -------
    FlightData
        ``airspeed_mps``, ``alpha_rad``, ``theta_rad``, ``pitch_rate_radps``, ``altitude_m``,
        ``nz_g``, ``a_x_mps2``, ``a_z_mps2`` (measured; in turbulence the airspeed and alpha
        the air-relative ones a pitot and a vane sense), ``elevator_rad`` and ``thrust_N``
        (absolute), time from 0.
    """
    from gffsim.dynamics.longitudinal import observations
    from gffsim.inputs import Sampled
    from gffsim.simulate import simulate
    from gffsim.trim import trim
    from gffsim.vehicle import FlightTestSetup

    u = np.asarray(elevator_rad, dtype=float).reshape(-1)
    if u.size < 2 or not np.all(np.isfinite(u)):
        raise InputError("elevator_rad needs at least 2 finite samples")
    if not (math.isfinite(rate_hz) and 1.0 <= rate_hz <= 1000.0):
        raise InputError(f"rate_hz = {rate_hz!r} must be 1 to 1000 Hz")
    stds = dict(DEFAULT_NOISE if noise is None else noise)
    for name, std in stds.items():
        if name not in _MEASURED:
            raise InputError(
                f"noise for '{shown(name)}': the measured channels are {', '.join(_MEASURED)}"
            )
        if not (math.isfinite(std) and std >= 0):
            raise InputError(f"noise for {name} = {std!r} must be 0 or more")
    time_s = np.arange(u.size) / rate_hz  # the samples of simulate, k / rate_hz
    trimmed = trim(aircraft, airspeed_mps, altitude_m)
    setup = None
    if turbulence is not None:
        setup = FlightTestSetup(turbulence=turbulence, seed=seed)
    run = simulate(
        aircraft,
        trimmed,
        float(time_s[-1]),
        elevator=Sampled(time_s, u, "zoh"),
        rate_hz=rate_hz,
        setup=setup,
    )
    if not run.completed:
        raise InputError(
            f"the synthetic flight stopped at {run.stop_time_s:.3f} s: {run.stop_reason}"
        )
    truth = {name: run.states[:, k] for k, name in enumerate(_STATES)}
    truth["nz_g"] = run.extra["nz_g"]
    # what body-axis accelerometers at the centre of gravity read (the observation model)
    seen = observations(
        run.states,
        run.inputs,
        aircraft,
        gust_u_mps=run.extra.get("gust_u_mps"),
        gust_w_mps=run.extra.get("gust_w_mps"),
    )
    truth["a_x_mps2"], truth["a_z_mps2"] = seen["ax_mps2"], seen["az_mps2"]
    for name in ("airspeed_mps", "alpha_rad"):  # in wind, the pitot and the vane sense the air
        if f"air_{name}" in run.extra:
            truth[name] = run.extra[f"air_{name}"]
    rng = np.random.default_rng(seed)
    channels = {}
    for name, values in truth.items():
        std = stds.get(name, 0.0)
        channels[name] = values + (rng.normal(0.0, std, values.size) if std > 0 else 0.0)
    channels["elevator_rad"] = run.inputs[:, 0]
    channels["thrust_N"] = run.inputs[:, 1]
    return FlightData(
        run.time_s,
        channels,
        {name: CHANNEL_UNITS[name] for name in channels},
        source=source,
        aircraft=aircraft.name,
        notes=(
            f"synthetic: {aircraft.name} trimmed at {airspeed_mps:g} m/s, {altitude_m:g} m; "
            f"turbulence {turbulence or 'none'}; noise seed {seed}",
        ),
    )
