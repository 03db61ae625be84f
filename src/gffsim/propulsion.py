"""A small turbojet: throttle-to-thrust map, spool dynamics and fuel flow (JetCat P160 class).

- Throttle tau in [0, 1] commands thrust linearly between idle and maximum,
  T_cmd = T_idle + tau (T_max - T_idle). Idle and maximum thrust are the aircraft's (its
  model file's ``[propulsion]`` table), not the engine's: the methods take them as arguments.
- The spool follows the command as a first-order lag with separate time constants for
  acceleration and deceleration, dT/dt = (T_cmd - T) / tau_up (or tau_down), clipped to a rate
  limit.
- Fuel flow is linear in thrust between the idle and maximum flows.

The JetCat P160 figures are **estimates**: idle 7 N, maximum 160 N and fuel flows of 0.096
(idle) and 0.468 kg/min (maximum) are the maker's published figures for this class of engine;
the spool times "idle to 95 % thrust in about 3.6 s" and "maximum to 5 % in about 1.6 s" are
typical of published small-turbojet data. gffsim reads them as settling times of the step, the
usual convention: 95 % of the way from idle to maximum, and back to within 5 % of the way above
idle. For a first-order lag that is 3 tau (e^-3 = 0.0498), so tau_up = 3.6 / 3 = 1.2 s and
tau_down = 1.6 / 3 = 0.533 s. (Read as percentages of maximum thrust instead, 5 % is 8 N, only
1 N above idle, and the same 1.6 s would need tau_down = 0.32 s.) The 400 N/s rate limit is
chosen not to bind on those two transients.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError

__all__ = ["Engine"]


def _check_limits(thrust_idle_N: ArrayLike, thrust_max_N: ArrayLike) -> None:
    idle, most = np.asarray(thrust_idle_N, dtype=float), np.asarray(thrust_max_N, dtype=float)
    if not np.all((0 <= idle) & (idle < most) & np.isfinite(most)):
        raise InputError(
            "the aircraft's thrust limits must satisfy 0 <= thrust_idle_N < thrust_max_N "
            "for the throttle map"
        )


@dataclass(frozen=True)
class Engine:
    """Turbojet model: spool dynamics and fuel flow.

    The thrust limits are not the engine's: they are the aircraft's ``thrust_idle_N`` and
    ``thrust_max_N`` (``[propulsion]`` of its model file), passed to each method, so changing
    them on the aircraft changes what the engine does.

    Attributes
    ----------
    name
        Engine name.
    spool_up_time_constant_s, spool_down_time_constant_s
        First-order time constants while thrust rises and falls [s].
    thrust_rate_limit_Nps
        Largest |dT/dt| [N/s].
    fuel_flow_idle_kgps, fuel_flow_max_kgps
        Fuel flow at idle and maximum thrust [kg/s].
    fuel_capacity_kg
        Usable fuel on board at the start [kg]; a run that burns fuel stops when it is gone.
    """

    name: str
    spool_up_time_constant_s: float
    spool_down_time_constant_s: float
    thrust_rate_limit_Nps: float
    fuel_flow_idle_kgps: float
    fuel_flow_max_kgps: float
    fuel_capacity_kg: float

    def __post_init__(self) -> None:
        values = (
            self.spool_up_time_constant_s,
            self.spool_down_time_constant_s,
            self.thrust_rate_limit_Nps,
            self.fuel_flow_idle_kgps,
            self.fuel_flow_max_kgps,
        )
        if not all(math.isfinite(v) for v in values) or min(values) <= 0:
            raise InputError(f"engine {self.name!r}: every figure must be finite and positive")

    def thrust_command_N(
        self, throttle: ArrayLike, thrust_idle_N: ArrayLike, thrust_max_N: ArrayLike
    ) -> NDArray[np.float64]:
        """Commanded thrust for a throttle setting, clipped to [0, 1] [N].

        T_cmd = T_idle + tau (T_max - T_idle).

        Parameters
        ----------
        throttle
            Throttle [-], 0 idle to 1 maximum.
        thrust_idle_N, thrust_max_N
            The aircraft's idle and maximum thrust [N].
        """
        return np.asarray(
            commanded_thrust(
                np.asarray(throttle, dtype=float),
                np.asarray(thrust_idle_N, dtype=float),
                np.asarray(thrust_max_N, dtype=float),
            ),
            dtype=float,
        )

    def throttle_for_thrust(
        self, thrust_N: float, thrust_idle_N: float, thrust_max_N: float
    ) -> float:
        """The throttle whose steady thrust is ``thrust_N`` (the inverse map) [-].

        Parameters
        ----------
        thrust_N
            Thrust between idle and maximum [N].
        thrust_idle_N, thrust_max_N
            The aircraft's idle and maximum thrust [N]
            (:meth:`gffsim.aircraft.Aircraft.throttle_for_thrust` passes them).

        Raises
        ------
        InputError
            If the thrust is outside idle to maximum, or the limits are not ordered.
        """
        _check_limits(thrust_idle_N, thrust_max_N)
        if not thrust_idle_N <= thrust_N <= thrust_max_N:
            raise InputError(
                f"thrust {thrust_N:.1f} N is outside {self.name}'s range "
                f"{thrust_idle_N:g} to {thrust_max_N:g} N"
            )
        return float((thrust_N - thrust_idle_N) / (thrust_max_N - thrust_idle_N))

    def thrust_rate_Nps(
        self,
        thrust_N: ArrayLike,
        throttle: ArrayLike,
        thrust_idle_N: ArrayLike,
        thrust_max_N: ArrayLike,
    ) -> NDArray[np.float64]:
        """Spool dynamics dT/dt [N/s]: a first-order lag, clipped to the rate limit.

        Parameters
        ----------
        thrust_N
            Current thrust [N].
        throttle
            Throttle command [-].
        thrust_idle_N, thrust_max_N
            The aircraft's idle and maximum thrust [N].
        """
        return np.asarray(
            spool_rate(
                np.asarray(thrust_N, dtype=float),
                np.asarray(throttle, dtype=float),
                thrust_idle_N,
                thrust_max_N,
                self.spool_up_time_constant_s,
                self.spool_down_time_constant_s,
                self.thrust_rate_limit_Nps,
            ),
            dtype=float,
        )

    def fuel_flow_kgps(
        self, thrust_N: ArrayLike, thrust_idle_N: ArrayLike, thrust_max_N: ArrayLike
    ) -> NDArray[np.float64]:
        """Fuel flow at a thrust, linear between idle and maximum [kg/s].

        Parameters
        ----------
        thrust_N
            Thrust [N].
        thrust_idle_N, thrust_max_N
            The aircraft's idle and maximum thrust [N].
        """
        return np.asarray(
            fuel_flow(
                np.asarray(thrust_N, dtype=float),
                np.asarray(thrust_idle_N, dtype=float),
                np.asarray(thrust_max_N, dtype=float),
                self.fuel_flow_idle_kgps,
                self.fuel_flow_max_kgps,
            ),
            dtype=float,
        )


def commanded_thrust(throttle: Any, thrust_idle_N: Any, thrust_max_N: Any) -> Any:
    """T_cmd = T_idle + clip(throttle, 0, 1) (T_max - T_idle) [N], for floats or arrays.

    Parameters
    ----------
    throttle
        Throttle [-], 0 idle to 1 maximum (clipped).
    thrust_idle_N, thrust_max_N
        Idle and maximum thrust [N].

    Returns
    -------
    float or numpy.ndarray
        The commanded thrust [N].
    """
    clipped = np.minimum(np.maximum(throttle, 0.0), 1.0)  # np.clip is slow on scalars
    return thrust_idle_N + clipped * (thrust_max_N - thrust_idle_N)


def spool_rate(
    thrust_N: Any,
    throttle: Any,
    thrust_idle_N: Any,
    thrust_max_N: Any,
    spool_up_s: Any,
    spool_down_s: Any,
    rate_limit_Nps: Any,
) -> Any:
    """Spool dynamics dT/dt [N/s] for floats or arrays: the one formula of the spool.

    A first-order lag to T_cmd = T_idle + clip(throttle, 0, 1) (T_max - T_idle), with the
    spool-up time constant while the thrust rises and the spool-down one while it falls,
    clipped to the rate limit. :meth:`Engine.thrust_rate_Nps` and the compiled kernel
    (:func:`gffsim.dynamics.kernel.vehicle_rates`) both evaluate it.

    Parameters
    ----------
    thrust_N
        Current thrust [N].
    throttle
        Throttle command [-].
    thrust_idle_N, thrust_max_N
        Idle and maximum thrust [N].
    spool_up_s, spool_down_s
        Spool time constants [s].
    rate_limit_Nps
        Largest |dT/dt| [N/s].

    Returns
    -------
    float or numpy.ndarray
        dT/dt [N/s].
    """
    error = commanded_thrust(throttle, thrust_idle_N, thrust_max_N) - thrust_N
    rising = error >= 0.0
    tau = rising * spool_up_s + (rising == 0) * spool_down_s
    return np.minimum(np.maximum(error / tau, -rate_limit_Nps), rate_limit_Nps)


def fuel_flow(
    thrust_N: Any,
    thrust_idle_N: Any,
    thrust_max_N: Any,
    flow_idle_kgps: Any,
    flow_max_kgps: Any,
) -> Any:
    """Fuel flow [kg/s], linear in thrust between idle and maximum, for floats or arrays.

    Parameters
    ----------
    thrust_N
        Thrust [N].
    thrust_idle_N, thrust_max_N
        Idle and maximum thrust [N].
    flow_idle_kgps, flow_max_kgps
        Fuel flow at idle and at maximum thrust [kg/s].

    Returns
    -------
    float or numpy.ndarray
        Fuel flow [kg/s].
    """
    fraction = (thrust_N - thrust_idle_N) / (thrust_max_N - thrust_idle_N)
    return flow_idle_kgps + fraction * (flow_max_kgps - flow_idle_kgps)
