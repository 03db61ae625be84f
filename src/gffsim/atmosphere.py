"""International Standard Atmosphere (U.S. Standard Atmosphere 1976), 0 to 20 km.

Pure and vectorised: every function takes arrays of geometric altitude and broadcasts.

Source: U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562), eqs 18, 23, 33a/b and Table 4.
Two layers are covered: the troposphere (lapse rate -6.5 K/km up to 11 km geopotential) and the
isothermal lower stratosphere (216.65 K, up to 20 km geopotential).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError

__all__ = [
    "GRAVITY_MPS2",
    "MAX_ALTITUDE_M",
    "MIN_ALTITUDE_M",
    "Atmosphere",
    "density_kgpm3",
    "dynamic_viscosity_Pas",
    "geopotential_altitude_m",
    "isa",
]

GRAVITY_MPS2 = 9.80665  # standard gravity g0 [m/s^2], USSA 1976
EARTH_RADIUS_M = 6_356_766.0  # effective Earth radius r0 for geopotential altitude [m], USSA 1976
GAS_CONSTANT_JPKGK = 287.05287  # R* / M0 for dry air [J/(kg K)], USSA 1976
HEAT_RATIO = 1.4  # ratio of specific heats of air [-]

SEA_LEVEL_TEMPERATURE_K = 288.15
SEA_LEVEL_PRESSURE_PA = 101_325.0
LAPSE_RATE_KPM = -0.0065  # troposphere, dT/dH [K/m]
TROPOPAUSE_GEOPOTENTIAL_M = 11_000.0
TROPOPAUSE_TEMPERATURE_K = SEA_LEVEL_TEMPERATURE_K + LAPSE_RATE_KPM * TROPOPAUSE_GEOPOTENTIAL_M
# Pressure at the tropopause from the troposphere law (USSA 1976 eq 33a) [Pa]
TROPOPAUSE_PRESSURE_PA = SEA_LEVEL_PRESSURE_PA * (
    TROPOPAUSE_TEMPERATURE_K / SEA_LEVEL_TEMPERATURE_K
) ** (-GRAVITY_MPS2 / (LAPSE_RATE_KPM * GAS_CONSTANT_JPKGK))

MIN_ALTITUDE_M = 0.0
MAX_ALTITUDE_M = 20_000.0


@dataclass(frozen=True)
class Atmosphere:
    """Air properties at one or more altitudes (arrays broadcast like the input altitude).

    Attributes
    ----------
    altitude_m
        Geometric altitude [m].
    temperature_K
        Static temperature [K].
    pressure_Pa
        Static pressure [Pa].
    density_kgpm3
        Density [kg/m^3].
    speed_of_sound_mps
        Speed of sound [m/s].
    """

    altitude_m: NDArray[np.float64]
    temperature_K: NDArray[np.float64]
    pressure_Pa: NDArray[np.float64]
    density_kgpm3: NDArray[np.float64]
    speed_of_sound_mps: NDArray[np.float64]


def geopotential_altitude_m(altitude_m: ArrayLike) -> NDArray[np.float64]:
    """Geopotential altitude from geometric altitude, H = r0 h / (r0 + h) (USSA 1976 eq 18).

    Parameters
    ----------
    altitude_m
        Geometric altitude [m].

    Returns
    -------
    numpy.ndarray
        Geopotential altitude [m'].
    """
    return _geopotential(np.asarray(altitude_m, dtype=float))


# The three functions below are the compiled kernels' atmosphere too (gffsim.dynamics.kernel):
# they take floats or arrays and use only arithmetic and NumPy ufuncs, so numba compiles them
# unchanged and NumPy runs them over a batch.


def _geopotential(altitude_m: Any) -> Any:
    """H = r0 h / (r0 + h) [m'] (USSA 1976 eq 18), for a float or an array."""
    return EARTH_RADIUS_M * altitude_m / (EARTH_RADIUS_M + altitude_m)  # eq 18


def _temperature_pressure(altitude_m: Any) -> tuple[Any, Any]:
    """Temperature [K] and pressure [Pa], without a range check (USSA 1976 eqs 23, 33a, 33b).

    One branch-free expression covers both layers: the troposphere law (eq 33a) is evaluated at
    min(H, 11 km), and the isothermal law (eq 33b) multiplies it by
    exp(-g0 max(H - 11 km, 0) / (R T_11)), which is 1 below the tropopause.
    Takes a float or an array of geometric altitudes [m].
    """
    geopotential = _geopotential(altitude_m)
    temperature = SEA_LEVEL_TEMPERATURE_K + LAPSE_RATE_KPM * np.minimum(
        geopotential, TROPOPAUSE_GEOPOTENTIAL_M
    )  # eq 23
    above_tropopause_m = np.maximum(geopotential - TROPOPAUSE_GEOPOTENTIAL_M, 0.0)
    pressure = (
        SEA_LEVEL_PRESSURE_PA
        * (temperature / SEA_LEVEL_TEMPERATURE_K)
        ** (-GRAVITY_MPS2 / (LAPSE_RATE_KPM * GAS_CONSTANT_JPKGK))
        * np.exp(
            -GRAVITY_MPS2 * above_tropopause_m / (GAS_CONSTANT_JPKGK * TROPOPAUSE_TEMPERATURE_K)
        )
    )
    return temperature, pressure


def density_kgpm3(altitude_m: ArrayLike) -> NDArray[np.float64]:
    """Air density from the ideal-gas law rho = p / (R T), without a range check.

    This is the hot-path form used inside the equations of motion, where an integrator may probe
    a few metres outside the table before a stop event fires. Use :func:`isa` at the edges.

    Parameters
    ----------
    altitude_m
        Geometric altitude [m].

    Returns
    -------
    numpy.ndarray
        Density [kg/m^3].
    """
    return _density(np.asarray(altitude_m, dtype=float))


def _density(altitude_m: Any) -> Any:
    """rho = p / (R T) [kg/m^3] for a float or an array of geometric altitudes [m]."""
    temperature, pressure = _temperature_pressure(altitude_m)
    return pressure / (GAS_CONSTANT_JPKGK * temperature)


def _density_expansion(altitude_m: Any) -> Any:
    """rho [kg/m^3] and the first two derivatives of ln(rho) with altitude [1/m, 1/m^2].

    For the integrator's stages: within a step the altitude moves by centimetres, and
    rho(h + d) = rho(h) exp(a d + b d^2 / 2) ~ rho (1 + a d + (a^2 + b) d^2 / 2) with an error of
    order (a d)^3 (a is 1e-4/m): 6e-14 for a metre, 4e-16 for the 5 cm of a 10 ms step. From
    eqs 23 and 33a/b: in the troposphere ln(rho) = n ln(T) + const with n = -g0 / (L R) - 1,
    so d ln(rho)/dH = n L / T and d2 ln(rho)/dH2 = -n L^2 / T^2; above it d ln(rho)/dH =
    -g0 / (R T_11). With dH/dh = (r0 / (r0 + h))^2 (eq 18) and d2H/dh2 = -2 r0^2 / (r0 + h)^3.
    """
    geopotential = _geopotential(altitude_m)
    below = geopotential < TROPOPAUSE_GEOPOTENTIAL_M
    above = geopotential >= TROPOPAUSE_GEOPOTENTIAL_M
    temperature = SEA_LEVEL_TEMPERATURE_K + LAPSE_RATE_KPM * np.minimum(
        geopotential, TROPOPAUSE_GEOPOTENTIAL_M
    )
    exponent = -GRAVITY_MPS2 / (LAPSE_RATE_KPM * GAS_CONSTANT_JPKGK) - 1.0
    slope_per_m = exponent * LAPSE_RATE_KPM / temperature
    first_h = below * slope_per_m + above * (
        -GRAVITY_MPS2 / (GAS_CONSTANT_JPKGK * TROPOPAUSE_TEMPERATURE_K)
    )
    second_h = below * (-slope_per_m * LAPSE_RATE_KPM / temperature)
    ratio = EARTH_RADIUS_M / (EARTH_RADIUS_M + altitude_m)
    dh = ratio * ratio  # dH/dh
    d2h = -2.0 * dh / (EARTH_RADIUS_M + altitude_m)
    return _density(altitude_m), first_h * dh, second_h * dh * dh + first_h * d2h


def isa(altitude_m: ArrayLike) -> Atmosphere:
    """ISA 1976 properties from 0 to 20 km geometric altitude.

    Parameters
    ----------
    altitude_m
        Geometric altitude [m], scalar or array, each within 0 to 20,000 m.

    Returns
    -------
    Atmosphere
        Temperature [K], pressure [Pa], density [kg/m^3] and speed of sound [m/s].

    Raises
    ------
    InputError
        If any altitude is not finite or lies outside 0 to 20,000 m.
    """
    h = np.asarray(altitude_m, dtype=float)
    bad = ~np.isfinite(h) | (h < MIN_ALTITUDE_M) | (h > MAX_ALTITUDE_M)
    if np.any(bad):
        first = float(h[bad].flat[0]) if h.ndim else float(h)
        raise InputError(
            f"altitude_m = {first:g} m is outside the ISA range "
            f"{MIN_ALTITUDE_M:g} to {MAX_ALTITUDE_M:g} m"
        )
    temperature, pressure = _temperature_pressure(h)
    return Atmosphere(
        altitude_m=h,
        temperature_K=temperature,
        pressure_Pa=pressure,
        density_kgpm3=pressure / (GAS_CONSTANT_JPKGK * temperature),
        speed_of_sound_mps=np.sqrt(HEAT_RATIO * GAS_CONSTANT_JPKGK * temperature),
    )


SUTHERLAND_BETA = 1.458e-6  # [kg/(m s K^0.5)], USSA 1976
SUTHERLAND_S_K = 110.4  # Sutherland's constant [K], USSA 1976


def dynamic_viscosity_Pas(temperature_K: ArrayLike) -> NDArray[np.float64]:
    """Dynamic viscosity of air by Sutherland's law, mu = beta T^1.5 / (T + S).

    U.S. Standard Atmosphere 1976 eq 51, beta = 1.458e-6 kg/(m s K^0.5), S = 110.4 K.

    Parameters
    ----------
    temperature_K
        Static temperature [K], positive.

    Returns
    -------
    numpy.ndarray
        Dynamic viscosity [Pa s].

    Raises
    ------
    InputError
        For a temperature that is not positive and finite.
    """
    t = np.asarray(temperature_K, dtype=float)
    if not np.all(np.isfinite(t) & (t > 0)):
        raise InputError("temperature_K must be positive and finite")
    return SUTHERLAND_BETA * t**1.5 / (t + SUTHERLAND_S_K)  # USSA 1976 eq 51
