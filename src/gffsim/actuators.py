"""The elevator servo: position limits, rate limit and a first-order lag.

d(delta)/dt = clip((clip(delta_cmd, min, max) - delta) / tau, -rate, +rate),

with min and max the aircraft's elevator limits (its model file's ``[controls]``), passed in.

Saturating the command keeps the surface inside its position limits (a lag from inside the range
never leaves it), and clipping the rate keeps |d(delta)/dt| <= rate at every instant: both limits
hold exactly, not approximately. The 300 deg/s rate limit of the GFF is an **estimate** for a
digital RC servo under load; the 0.05 s lag is typical of such servos.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError

__all__ = ["Actuator", "servo_rate"]


@dataclass(frozen=True)
class Actuator:
    """A rate-limited first-order servo.

    The position limits are not the servo's: they are the aircraft's ``elevator_min_rad`` and
    ``elevator_max_rad`` (``[controls]`` of its model file), passed to :meth:`rate_radps`, so
    changing them on the aircraft changes what the servo does.

    Attributes
    ----------
    time_constant_s
        Lag tau [s].
    rate_limit_radps
        Largest |d(delta)/dt| [rad/s].
    """

    time_constant_s: float
    rate_limit_radps: float

    def __post_init__(self) -> None:
        values = (self.time_constant_s, self.rate_limit_radps)
        if not all(math.isfinite(v) for v in values):
            raise InputError("actuator figures must be finite")
        if self.time_constant_s <= 0 or self.rate_limit_radps <= 0:
            raise InputError("actuator time constant and rate limit must be positive")

    def rate_radps(
        self,
        position_rad: ArrayLike,
        command_rad: ArrayLike,
        min_rad: ArrayLike,
        max_rad: ArrayLike,
    ) -> NDArray[np.float64]:
        """Surface rate for a position and a command [rad/s].

        Parameters
        ----------
        position_rad
            Current surface position [rad].
        command_rad
            Commanded position [rad]; saturated to the limits first.
        min_rad, max_rad
            The aircraft's elevator limits [rad].
        """
        return np.asarray(
            servo_rate(
                np.asarray(position_rad, dtype=float),
                command_rad,
                min_rad,
                max_rad,
                self.time_constant_s,
                self.rate_limit_radps,
            ),
            dtype=float,
        )


def servo_rate(
    position_rad: Any,
    command_rad: Any,
    min_rad: Any,
    max_rad: Any,
    time_constant_s: Any,
    rate_limit_radps: Any,
) -> Any:
    """Rate of a rate-limited first-order servo [rad/s], for floats or arrays.

    d(delta)/dt = clip((clip(command, min, max) - delta) / tau, -rate limit, +rate limit).
    The one formula of the servo: :meth:`Actuator.rate_radps` and the compiled kernel
    (:func:`gffsim.dynamics.kernel.vehicle_rates`) both evaluate it.

    Parameters
    ----------
    position_rad
        Surface position [rad].
    command_rad
        Commanded position [rad].
    min_rad, max_rad
        Position limits [rad].
    time_constant_s
        Lag tau [s].
    rate_limit_radps
        Largest |d(delta)/dt| [rad/s].

    Returns
    -------
    float or numpy.ndarray
        The surface rate [rad/s].
    """
    # clip the command to the limits, then the rate (np.clip is slow on scalars)
    target = np.minimum(np.maximum(command_rad, min_rad), max_rad)
    lag = (target - position_rad) / time_constant_s
    return np.minimum(np.maximum(lag, -rate_limit_radps), rate_limit_radps)
