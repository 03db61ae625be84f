"""Froude similarity: scale an aircraft by a length factor, and judge a real subscale model.

A dynamically similar model at length scale n keeps the Froude number V^2 / (g l) and the
relative density mu = 2 m / (rho S c) of the full-scale aircraft. With sigma = rho_scaled /
rho_original, the density ratio of the two flight conditions, that gives (Wolowicz, Bowman &
Gilbert, *Similitude requirements and scaling relationships as applied to model testing*,
NASA TP-1435, 1979, Froude scaling with a density ratio):

==================  ===============  ================================================
quantity            factor           here
==================  ===============  ================================================
length              n                c, b, Z_E, altitude excursions, distance
area                n^2              S
mass                n^3 sigma        m
force               n^3 sigma        thrust
moment of inertia   n^5 sigma        I_yy
speed               sqrt(n)          V
time                sqrt(n)          t, periods, time to half
frequency, rate     1 / sqrt(n)      omega, pitch rate q
angle, coefficient  1                alpha, theta, elevator, derivatives, limits
acceleration        1                dV/dt, load factor
mass or force rate  n^2.5 sigma      fuel flow, thrust rate limit
==================  ===============  ================================================

With these, eqs 9-14 of COB-2021-1010 map onto themselves term by term: each force over mass
is unchanged, each moment over inertia scales by 1/n, and q c / (2V) is unchanged. The only
term that does not scale is the change of density with altitude: the model's altitude
excursions are n times the full-scale ones, so the ISA density along them differs slightly.

Reynolds number (rho V c / mu_air) and Mach number (V / a) are *not* kept: with V ~ sqrt(n) the
Reynolds number falls as n^1.5 sigma (viscosity aside) and the Mach number as sqrt(n). They are
reported so the gap can be judged.

A real subscale model is rarely built to the Froude mass: the GFF 14 % model weighs 20 kg where
15,400 x 0.14^3 = 42.3 kg is required at equal density (COB-2021-1010 Table 1).
:func:`compare_similarity` reports such mismatches and what they do to mu, the level-flight lift
coefficient and the short-period frequency. The full-scale pitch inertia is often an estimate
(the paper gives none for the GFF concept), and the required short-period frequency scales
roughly as I_yy^-1/2, so the comparison also gives it over a range of radii of gyration
(:attr:`SimilarityComparison.inertia_sensitivity`).

Numeric arguments have plausible ranges (:data:`AIRSPEED_RANGE_MPS`, the ISA altitudes, the
length scale of ``froude_factors``); outside them an :class:`~gffsim.errors.InputError` names
the argument and the range, so no overflow or division by zero reaches the user.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from gffsim.aircraft.model import Aircraft
from gffsim.atmosphere import GRAVITY_MPS2, dynamic_viscosity_Pas, isa
from gffsim.errors import InputError, NoSolutionError
from gffsim.markdown import markdown_table

__all__ = [
    "ACTUATOR_LAWS",
    "AIRSPEED_RANGE_MPS",
    "ENGINE_LAWS",
    "FROUDE_LAWS",
    "INERTIA_SENSITIVITY_FACTORS",
    "SCALE_RANGE",
    "SENSOR_SIGNAL_LAWS",
    "FlightCondition",
    "FroudeFactors",
    "InertiaCase",
    "SimilarityComparison",
    "compare_similarity",
    "cruise_altitude_m",
    "flight_condition",
    "froude_factors",
    "froude_scale",
    "minimum_drag_airspeed_mps",
]

# Sutherland's law as used by the U.S. Standard Atmosphere 1976, eq 51 and its constants
SUTHERLAND_BETA = 1.458e-6  # [kg / (m s K^0.5)]
SUTHERLAND_S_K = 110.4  # Sutherland's constant [K]

# Plausible ranges of the arguments. A length scale beyond 1e-3..1e3 makes the n^5 law overflow
# the range of any model-file value; a true airspeed outside 1e-3..1e5 m/s is no flight
# condition (and V^2 must stay a normal float); a density ratio is that of two ISA altitudes
# (0 to 20 km: 0.072 to 14), with margin.
SCALE_RANGE = (1e-3, 1e3)
AIRSPEED_RANGE_MPS = (1e-3, 1e5)
DENSITY_RATIO_RANGE = (1e-3, 1e3)
# Radii of gyration of the sensitivity of the required short-period frequency, as fractions of
# the full-scale aircraft's own k = sqrt(I_yy / m): +-30 %, a spread chosen to show the trend
# (an inertia estimated from a similar aircraft is rarely known better), not a tolerance.
INERTIA_SENSITIVITY_FACTORS = (0.7, 0.85, 1.0, 1.15, 1.3)

# Field of Aircraft -> (model-file key, Froude law); fields not listed are unchanged.
# Laws: "n" length, "n^2" area, "n^3 sigma" mass and force, "n^5 sigma" inertia.
FROUDE_LAWS: dict[str, tuple[str, str]] = {
    "mass_kg": ("mass.mass_kg", "n^3 sigma"),
    "inertia_yy_kgm2": ("mass.inertia_yy_kgm2", "n^5 sigma"),
    "mean_chord_m": ("geometry.mean_chord_m", "n"),
    "span_m": ("geometry.span_m", "n"),
    "wing_area_m2": ("geometry.wing_area_m2", "n^2"),
    "thrust_max_N": ("propulsion.thrust_max_N", "n^3 sigma"),
    "thrust_idle_N": ("propulsion.thrust_idle_N", "n^3 sigma"),
    "thrust_offset_z_m": ("propulsion.thrust_offset_z_m", "n"),
}
# Parts the aircraft may carry (hardware models), scaled to stay dynamically similar:
# attribute -> (model-file key or None when the file holds it elsewhere, law).
ENGINE_LAWS: dict[str, tuple[str | None, str]] = {
    "spool_up_time_constant_s": ("engine.spool_up_time_constant_s", "sqrt(n)"),
    "spool_down_time_constant_s": ("engine.spool_down_time_constant_s", "sqrt(n)"),
    "thrust_rate_limit_Nps": ("engine.thrust_rate_limit_Nps", "n^2.5 sigma"),  # force / time
    "fuel_flow_idle_kgps": ("engine.fuel_flow_idle_kgpmin", "n^2.5 sigma"),  # mass / time
    "fuel_flow_max_kgps": ("engine.fuel_flow_max_kgpmin", "n^2.5 sigma"),
    "fuel_capacity_kg": ("engine.fuel_capacity_kg", "n^3 sigma"),  # a mass
}
ACTUATOR_LAWS: dict[str, tuple[str | None, str]] = {
    "time_constant_s": ("actuator.time_constant_s", "sqrt(n)"),
    "rate_limit_radps": ("actuator.rate_limit_degps", "1/sqrt(n)"),
}
# A sensor's noise, bias and resolution scale like its signal; its rate and delay like time.
SENSOR_SIGNAL_LAWS: dict[str, tuple[str, str]] = {  # signal -> (model-file key, law)
    "airspeed_mps": ("sensors.airspeed", "sqrt(n)"),
    "alpha_rad": ("sensors.alpha", "1"),
    "theta_rad": ("sensors.theta", "1"),
    "pitch_rate_radps": ("sensors.pitch_rate", "1/sqrt(n)"),
    "altitude_m": ("sensors.altitude", "n"),
    "nz_g": ("sensors.nz", "1"),
}
_UNITS = {
    "mass_kg": "kg",
    "inertia_yy_kgm2": "kg m^2",
    "mean_chord_m": "m",
    "span_m": "m",
    "wing_area_m2": "m^2",
    "thrust_max_N": "N",
    "thrust_idle_N": "N",
    "thrust_offset_z_m": "m",
}
_SAME_SCALE_RTOL = 1e-9  # a combined scale this close to 1 is the full-scale design itself


def _positive(name: str, value: float, limits: tuple[float, float] | None = None) -> float:
    """A positive finite float, inside ``limits`` (inclusive) when given; else InputError."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {value!r} must be a positive number") from None
    if not math.isfinite(number) or number <= 0:
        raise InputError(f"{name} = {number:g} must be a positive finite number")
    if limits is not None and not limits[0] <= number <= limits[1]:
        raise InputError(f"{name} = {number:g} is outside {limits[0]:g} to {limits[1]:g}")
    return number


@dataclass(frozen=True)
class FroudeFactors:
    """Factors that take a quantity of the original aircraft to the Froude-scaled one.

    Attributes
    ----------
    scale
        Length scale n [-].
    density_ratio
        sigma = rho_scaled / rho_original [-].
    length
        n [-].
    area
        n^2 [-].
    mass
        n^3 sigma [-].
    force
        n^3 sigma [-] (thrust, lift, drag).
    moment
        n^4 sigma [-] (pitching moment).
    inertia
        n^5 sigma [-].
    speed
        sqrt(n) [-].
    time
        sqrt(n) [-].
    frequency
        1 / sqrt(n) [-] (natural frequencies and angular rates).
    """

    scale: float
    density_ratio: float
    length: float
    area: float
    mass: float
    force: float
    moment: float
    inertia: float
    speed: float
    time: float
    frequency: float

    def factor(self, law: str) -> float:
        """The factor of a law named as in :data:`FROUDE_LAWS` (``"n^3 sigma"``) [-].

        Parameters
        ----------
        law
            ``"1"``, ``"n"``, ``"n^2"``, ``"n^3 sigma"``, ``"n^5 sigma"``, ``"sqrt(n)"``,
            ``"1/sqrt(n)"`` or ``"n^2.5 sigma"`` (mass or force per time).
        """
        table = {
            "1": 1.0,
            "n": self.length,
            "n^2": self.area,
            "n^3 sigma": self.mass,
            "n^5 sigma": self.inertia,
            "sqrt(n)": self.speed,
            "1/sqrt(n)": self.frequency,
            "n^2.5 sigma": self.mass / self.time,
        }
        return table[law]

    def as_dict(self) -> dict[str, float]:
        """The factors keyed by name [-]."""
        return asdict(self)


def cruise_altitude_m(aircraft: Aircraft) -> float | None:
    """The cruise altitude of a full-scale design: ``[similarity] cruise_altitude_m`` of its file.

    Parameters
    ----------
    aircraft
        The aircraft; only a full-scale one (``scale`` None) has a cruise altitude here.

    Returns
    -------
    float or None
        Cruise altitude [m], or None when its model file gives none.
    """
    if aircraft.scale is not None:
        return None
    height = aircraft.cruise_altitude_m
    return None if height is None else float(height)


def froude_factors(scale: float, *, density_ratio: float = 1.0) -> FroudeFactors:
    """Froude scaling factors for a length scale and a density ratio (NASA TP-1435).

    Parameters
    ----------
    scale
        Length scale n of the scaled aircraft relative to the original [-], 1e-3 to 1e3
        (:data:`SCALE_RANGE`).
    density_ratio
        sigma = rho_scaled / rho_original, the air-density ratio of the two flight
        conditions [-], 1e-3 to 1e3; 1 when both fly at the same altitude.

    Returns
    -------
    FroudeFactors

    Raises
    ------
    InputError
        For a scale or density ratio that is not a number in its range.
    """
    n = _positive("scale", scale, SCALE_RANGE)
    sigma = _positive("density_ratio", density_ratio, DENSITY_RATIO_RANGE)
    root = math.sqrt(n)
    return FroudeFactors(
        scale=n,
        density_ratio=sigma,
        length=n,
        area=n**2,
        mass=n**3 * sigma,
        force=n**3 * sigma,
        moment=n**4 * sigma,
        inertia=n**5 * sigma,
        speed=root,
        time=root,
        frequency=1.0 / root,
    )


def froude_scale(
    aircraft: Aircraft, scale: float, *, density_ratio: float = 1.0, name: str | None = None
) -> Aircraft:
    """The Froude-similar aircraft at length scale n (module docstring, NASA TP-1435).

    Lengths scale by n, areas by n^2, mass and thrust by n^3 sigma, inertia by n^5 sigma; angles,
    aerodynamic derivatives and limits are unchanged. Hardware models the aircraft carries are
    scaled to stay similar (:data:`ENGINE_LAWS`, :data:`ACTUATOR_LAWS`,
    :data:`SENSOR_SIGNAL_LAWS`): time constants and delays x sqrt(n), rates and sample rates
    x 1/sqrt(n), fuel flow and thrust rate x n^2.5 sigma, sensor errors like their signal. They
    describe what the scaled aircraft would need to fly similar time histories, not the same
    hardware. ``scale`` and ``full_scale_name`` follow:
    a 14 % model (scale 0.14) scaled by n = 1/0.14 is the full-scale design (scale None); a
    full-scale aircraft scaled by n < 1 becomes a model of it. An aircraft larger than its design
    (a combined scale above 1, which a model file cannot hold) gets scale None. A cruise altitude
    (``[similarity] cruise_altitude_m``) belongs to the design, not to a scaled copy of it: it is
    kept only for n = 1 and sigma = 1. ``sources`` marks every scaled value
    ``FROUDE-SCALED from <name> (n = ..., sigma = ...)`` with its law and the original value and
    source; unchanged values keep their sources.

    Parameters
    ----------
    aircraft
        The original aircraft (a single one, not a batch).
    scale
        Length scale n of the new aircraft relative to ``aircraft`` [-], 1e-3 to 1e3 (0.14 makes
        a 14 % model, 1/0.14 makes the full-scale design of a 14 % model).
    density_ratio
        sigma = rho_scaled / rho_original [-], 1e-3 to 1e3: the density at the scaled aircraft's
        flight condition over the density at the original's. 1 (same altitude) by default.
    name
        Name of the new aircraft; default ``"<name>-x<n>"`` (``"gff14-x7.143"``).

    Returns
    -------
    Aircraft
        The scaled aircraft.

    Raises
    ------
    InputError
        For a scale or density ratio that is not a positive finite number, or an empty name.
    """
    factors = froude_factors(scale, density_ratio=density_ratio)
    n, sigma = factors.scale, factors.density_ratio
    new_name = f"{aircraft.name}-x{n:.4g}" if name is None else name
    if not new_name.strip():
        raise InputError("name of the scaled aircraft must not be empty")
    how = f"FROUDE-SCALED from {aircraft.name} (n = {n:.6g}, sigma = {sigma:.6g})"
    changes: dict[str, object] = {}
    sources = dict(aircraft.sources)
    for field_name, (key, law) in FROUDE_LAWS.items():
        value = getattr(aircraft, field_name)
        changes[field_name] = value * factors.factor(law)
        was = f"{value:.6g} {_UNITS[field_name]}"
        origin = aircraft.sources.get(key)
        sources[key] = f"{how}: x {law} of {was}" + (f" ({origin})" if origin else "")

    for part, laws in (("engine", ENGINE_LAWS), ("actuator", ACTUATOR_LAWS)):
        component = getattr(aircraft, part, None)
        if component is not None:
            changes[part] = _scaled_part(component, laws, factors, how, sources)
    sensors = getattr(aircraft, "sensors", ())
    if sensors:
        changes["sensors"] = tuple(_scaled_sensor(s, factors, how, sources) for s in sensors)

    base = 1.0 if aircraft.scale is None else float(aircraft.scale)
    combined = base * n
    design = (
        (aircraft.full_scale_name or "its design") if aircraft.scale is not None else aircraft.name
    )
    description = f"Froude-scaled from {aircraft.name} by n = {n:.6g} (sigma = {sigma:.6g})"
    new_scale: float | None
    if math.isclose(combined, 1.0, rel_tol=_SAME_SCALE_RTOL):
        new_scale, full_scale_name = None, ""
        description += f"; full scale of {design}"
    elif combined < 1.0:
        new_scale, full_scale_name = combined, design
        description += f"; a {combined:.4g} scale of {design}"
    else:
        new_scale, full_scale_name = None, ""
        description += f"; {combined:.4g} times the size of {design}"
    for key in ("similarity.scale", "similarity.full_scale_name"):
        sources.pop(key, None)
    if aircraft.cruise_altitude_m is not None and not (n == 1.0 and sigma == 1.0):
        changes["cruise_altitude_m"] = None  # the design's cruise altitude, not the copy's
        sources.pop("similarity.cruise_altitude_m", None)
    if new_scale is not None:
        sources["similarity.scale"] = f"{how}: {base:.6g} x n = {combined:.6g}"
        origin = aircraft.sources.get("similarity.full_scale_name")
        sources["similarity.full_scale_name"] = origin or f"the aircraft scaled from ({design})"
    if aircraft.description:
        description += f". Original: {aircraft.description}"
    return aircraft.replace(
        name=new_name,
        description=description,
        scale=new_scale,
        full_scale_name=full_scale_name,
        sources=sources,
        **changes,
    )


def _scaled_part(
    component: Any,
    laws: dict[str, tuple[str | None, str]],
    factors: FroudeFactors,
    how: str,
    sources: dict[str, str],
) -> Any:
    """A frozen hardware model with each figure scaled by its law; sources marked."""
    changes = {}
    for attribute, (key, law) in laws.items():
        if hasattr(component, attribute):
            changes[attribute] = getattr(component, attribute) * factors.factor(law)
            if key is not None and key in sources:
                sources[key] = f"{how}: x {law} of ({sources[key]})"
    marker = ", Froude-scaled"
    if hasattr(component, "name") and not component.name.endswith(marker):
        changes["name"] = component.name + marker
    return dataclasses.replace(component, **changes)


def _scaled_sensor(sensor: Any, factors: FroudeFactors, how: str, sources: dict[str, str]) -> Any:
    key, law = SENSOR_SIGNAL_LAWS[sensor.signal]
    value_factor = factors.factor(law)
    if key in sources:
        sources[key] = f"{how}: noise, bias, resolution x {law}, rate x 1/sqrt(n), delay x " + (
            f"sqrt(n) of ({sources[key]})"
        )
    return dataclasses.replace(
        sensor,
        noise_std=sensor.noise_std * value_factor,
        bias=sensor.bias * value_factor,
        resolution=sensor.resolution * value_factor,
        rate_hz=sensor.rate_hz * factors.frequency,
        delay_s=sensor.delay_s * factors.time,
    )


def minimum_drag_airspeed_mps(aircraft: Aircraft, altitude_m: float) -> float:
    """Level-flight speed of minimum drag, where induced drag equals C_D0 (polar of eq 17).

    C_L* = sqrt(C_D0 / k) with k = 1 / (pi e AR), and V = sqrt(2 m g / (rho S C_L*))
    (e.g. Anderson, *Aircraft Performance and Design*, 1999, §5.4). With a lift or drag table,
    C_L* is where the tables' C_L / C_D is largest, below the stall. The thrust component along
    the lift is neglected. Used as the default reference speed of the similarity comparison.

    Parameters
    ----------
    aircraft
        The aircraft.
    altitude_m
        Geometric altitude [m], ISA 0 to 20,000 m.

    Returns
    -------
    float
        True airspeed [m/s].

    Raises
    ------
    InputError
        For C_D0 <= 0 (no drag minimum), an altitude outside the ISA range, or a speed outside
        :data:`AIRSPEED_RANGE_MPS` (then give the speed instead).
    """
    density = float(isa(altitude_m).density_kgpm3)
    tables = aircraft.aero_tables
    tabulated = tables is not None and (tables.lift is not None or tables.drag is not None)
    if tabulated:
        cl_star = _tabulated_best_lift(aircraft)
    elif not aircraft.aero.cd0 > 0:
        raise InputError(f"{aircraft.name}: C_D0 = {aircraft.aero.cd0:g} has no minimum-drag speed")
    with np.errstate(all="ignore"):  # extreme model values: judged by the range check below
        if not tabulated:
            cl_star = math.sqrt(aircraft.aero.cd0 / aircraft.induced_drag_factor)
        weight = aircraft.mass_kg * GRAVITY_MPS2
        speed = float(np.sqrt(2.0 * weight / np.float64(density * aircraft.wing_area_m2 * cl_star)))
    low, high = AIRSPEED_RANGE_MPS
    if not low <= speed <= high:  # also False for NaN
        raise InputError(
            f"{aircraft.name}: its minimum-drag speed at {altitude_m:g} m, {speed:g} m/s, is "
            f"outside {low:g} to {high:g} m/s; give the airspeed"
        )
    return speed


_BEST_LIFT_GRID = 801  # alphas of the scan for the best C_L / C_D of tables, then a root


def _tabulated_best_lift(aircraft: Aircraft) -> float:
    """C_L at the largest C_L / C_D of tabulated aerodynamics, on the front of the lift curve.

    The minimum drag in level flight, D = W C_D / C_L, is where d(C_L / C_D)/dalpha =
    (C_L' C_D - C_L C_D') / C_D^2 is zero: scanned over the alpha range up to C_L,max
    (:func:`gffsim.aero.max_lift`), then the root of C_L' C_D - C_L C_D' by Brent's method
    (:func:`gffsim.aero.coefficient_slopes` for the slopes). For tables sampled from the polar
    of eq 17 this is C_L* = sqrt(C_D0 / k).
    """
    from scipy.optimize import brentq

    from gffsim.aero import aero_coefficients, coefficient_slopes, max_lift

    stall = max_lift(aircraft)
    high = aircraft.alpha_max_rad if stall is None else min(stall[1], aircraft.alpha_max_rad)
    alpha = np.linspace(aircraft.alpha_min_rad, high, _BEST_LIFT_GRID)
    c = aero_coefficients(alpha, 0.0, 1.0, 0.0, aircraft)
    usable = (c.lift > 0) & (c.drag > 0)
    if not np.any(usable):
        raise InputError(
            f"{aircraft.name}: its tables give no positive C_L with positive C_D below the stall, "
            "so no minimum-drag speed; give the airspeed"
        )
    ratio = np.where(usable, c.lift / np.where(usable, c.drag, 1.0), -np.inf)
    k = int(np.argmax(ratio))

    def turning(a: float) -> float:
        here = aero_coefficients(a, 0.0, 1.0, 0.0, aircraft)
        slopes = coefficient_slopes(a, 0.0, aircraft)
        return float(slopes.lift_per_rad * here.drag - here.lift * slopes.drag_per_rad)

    best = float(alpha[k])
    if 0 < k < alpha.size - 1 and usable[k - 1]:
        lo, hi = float(alpha[k - 1]), float(alpha[k + 1])
        if turning(lo) > 0 > turning(hi):
            best = brentq(turning, lo, hi, xtol=1e-14)
    return float(aero_coefficients(best, 0.0, 1.0, 0.0, aircraft).lift)


@dataclass(frozen=True)
class FlightCondition:
    """The similarity numbers of one aircraft at one speed and altitude.

    Attributes
    ----------
    aircraft_name
        Name of the aircraft.
    altitude_m
        Geometric altitude [m].
    airspeed_mps
        True airspeed V [m/s].
    density_kgpm3
        ISA density rho [kg/m^3].
    temperature_K
        ISA static temperature [K].
    speed_of_sound_mps
        ISA speed of sound a [m/s].
    viscosity_Pas
        Dynamic viscosity of air mu_air, Sutherland's law [Pa s].
    relative_density
        mu = 2 m / (rho S c) [-] (Etkin & Reid, *Dynamics of Flight*, 3rd ed., 1996).
    reynolds_number
        Re = rho V c / mu_air on the mean chord [-].
    mach_number
        M = V / a [-].
    froude_number
        Fr = V^2 / (g c) on the mean chord [-].
    lift_coefficient
        Level-flight lift coefficient m g / (rho V^2 S / 2) [-].
    """

    aircraft_name: str
    altitude_m: float
    airspeed_mps: float
    density_kgpm3: float
    temperature_K: float
    speed_of_sound_mps: float
    viscosity_Pas: float
    relative_density: float
    reynolds_number: float
    mach_number: float
    froude_number: float
    lift_coefficient: float

    def as_dict(self) -> dict[str, object]:
        """The numbers keyed by unit-suffixed names, SI units."""
        return asdict(self)


def flight_condition(aircraft: Aircraft, airspeed_mps: float, altitude_m: float) -> FlightCondition:
    """Relative density, Reynolds, Mach and Froude numbers of an aircraft at a condition.

    Parameters
    ----------
    aircraft
        The aircraft.
    airspeed_mps
        True airspeed [m/s], 1e-3 to 1e5 (:data:`AIRSPEED_RANGE_MPS`).
    altitude_m
        Geometric altitude [m], ISA 0 to 20,000 m.

    Returns
    -------
    FlightCondition

    Raises
    ------
    InputError
        For an airspeed outside its range or an altitude outside the ISA range.
    """
    speed = _positive("airspeed_mps", airspeed_mps, AIRSPEED_RANGE_MPS)
    air = isa(altitude_m)
    rho = float(air.density_kgpm3)
    temperature = float(air.temperature_K)
    viscosity = float(dynamic_viscosity_Pas(temperature))  # Sutherland, USSA 1976 eq 51
    chord, area = aircraft.mean_chord_m, aircraft.wing_area_m2
    return FlightCondition(
        aircraft_name=aircraft.name,
        altitude_m=float(altitude_m),
        airspeed_mps=speed,
        density_kgpm3=rho,
        temperature_K=temperature,
        speed_of_sound_mps=float(air.speed_of_sound_mps),
        viscosity_Pas=viscosity,
        relative_density=2.0 * aircraft.mass_kg / (rho * area * chord),
        reynolds_number=rho * speed * chord / viscosity,
        mach_number=speed / float(air.speed_of_sound_mps),
        froude_number=speed**2 / (GRAVITY_MPS2 * chord),
        lift_coefficient=aircraft.mass_kg * GRAVITY_MPS2 / (0.5 * rho * speed**2 * area),
    )


@dataclass(frozen=True)
class InertiaCase:
    """The required short-period frequency for one assumed full-scale pitch inertia.

    Attributes
    ----------
    radius_of_gyration_m
        Full-scale pitch radius of gyration k [m].
    inertia_yy_kgm2
        I_yy = m k^2 of the full-scale aircraft [kg m^2].
    full_scale_short_period_wn_radps
        Its short-period frequency at the full-scale condition [rad/s]; None if it does not trim
        or its modes do not separate.
    short_period_wn_required_radps
        That frequency Froude-scaled to the subscale, wn / sqrt(n) [rad/s]; None likewise.
    short_period_frequency_ratio
        The subscale's actual short-period frequency over the required one [-]; None likewise.
    """

    radius_of_gyration_m: float
    inertia_yy_kgm2: float
    full_scale_short_period_wn_radps: float | None
    short_period_wn_required_radps: float | None
    short_period_frequency_ratio: float | None


@dataclass(frozen=True)
class SimilarityComparison:
    """An actual subscale aircraft against the values Froude similarity requires of it.

    The required values are those of the full-scale aircraft Froude-scaled by n with
    sigma = rho_subscale / rho_fullscale; the "same density" values use sigma = 1 (both at one
    altitude), as in 15,400 x 0.14^3 = 42.3 kg. The flight speeds are related by Froude,
    V_subscale = sqrt(n) V_fullscale.

    Attributes
    ----------
    subscale_name, full_scale_name
        Names of the two aircraft.
    factors
        Froude factors from the full scale to the subscale (n, sigma).
    subscale, full_scale
        Flight conditions of each (mu, Re, Mach, Froude number, C_L).
    chord_ratio, span_ratio, area_ratio
        Subscale over full-scale geometry [-]; n, n and n^2 for a geometrically similar model.
    mass_kg, mass_required_kg, mass_required_same_density_kg
        Subscale mass; m_full n^3 sigma; m_full n^3 [kg].
    inertia_yy_kgm2, inertia_required_kgm2, inertia_required_same_density_kgm2
        Subscale I_yy; I_full n^5 sigma; I_full n^5 [kg m^2].
    thrust_max_N, thrust_max_required_N
        Subscale maximum thrust; T_full n^3 sigma [N].
    short_period_wn_radps, short_period_zeta
        Short period of the actual subscale aircraft at its condition [rad/s], [-]; None if it
        does not trim there.
    full_scale_short_period_wn_radps, full_scale_short_period_zeta
        Short period of the full-scale aircraft at its condition [rad/s], [-]; None if it does
        not trim there.
    trim_failures
        Why a trim failed, one line each; empty when both trimmed.
    inertia_sensitivity
        The required short-period frequency for full-scale radii of gyration of
        :data:`INERTIA_SENSITIVITY_FACTORS` times the full-scale aircraft's own, in increasing k.
    """

    subscale_name: str
    full_scale_name: str
    factors: FroudeFactors
    subscale: FlightCondition
    full_scale: FlightCondition
    chord_ratio: float
    span_ratio: float
    area_ratio: float
    mass_kg: float
    mass_required_kg: float
    mass_required_same_density_kg: float
    inertia_yy_kgm2: float
    inertia_required_kgm2: float
    inertia_required_same_density_kgm2: float
    thrust_max_N: float
    thrust_max_required_N: float
    short_period_wn_radps: float | None
    short_period_zeta: float | None
    full_scale_short_period_wn_radps: float | None
    full_scale_short_period_zeta: float | None
    trim_failures: tuple[str, ...] = ()
    inertia_sensitivity: tuple[InertiaCase, ...] = field(default=(), repr=False)

    def __repr__(self) -> str:
        """One screen: the mass, inertia and short-period ratios, not every number."""

        def number(value: float | None) -> str:
            return "none" if value is None else f"{value:.4g}"

        return (
            f"SimilarityComparison({self.subscale_name} against {self.full_scale_name}, "
            f"n = {self.scale:.4g}, sigma = {self.density_ratio:.4g}: mass ratio "
            f"{self.mass_ratio:.4g}, I_yy ratio {self.inertia_ratio:.4g}, mu ratio "
            f"{self.relative_density_ratio:.4g}, short-period wn "
            f"{number(self.short_period_wn_radps)} against "
            f"{number(self.short_period_wn_froude_radps)} rad/s required"
            + (f"; {len(self.trim_failures)} trim failure(s)" if self.trim_failures else "")
            + ")"
        )

    def _repr_markdown_(self) -> str:
        """Markdown table of the actual and required values (Jupyter)."""
        rows = [
            ("mass [kg]", self.mass_kg, self.mass_required_kg),
            ("I_yy [kg m^2]", self.inertia_yy_kgm2, self.inertia_required_kgm2),
            ("maximum thrust [N]", self.thrust_max_N, self.thrust_max_required_N),
            (
                "mu = 2m/(rho S c)",
                self.subscale.relative_density,
                self.full_scale.relative_density,
            ),
            (
                "level-flight C_L",
                self.subscale.lift_coefficient,
                self.full_scale.lift_coefficient,
            ),
            (
                "short-period wn [rad/s]",
                self.short_period_wn_radps,
                self.short_period_wn_froude_radps,
            ),
            ("short-period zeta", self.short_period_zeta, self.full_scale_short_period_zeta),
            ("Reynolds number", self.subscale.reynolds_number, self.full_scale.reynolds_number),
            ("Mach number", self.subscale.mach_number, self.full_scale.mach_number),
        ]

        def cell(value: float | None) -> str:
            return "no trim" if value is None else f"{value:.5g}"

        return markdown_table(
            ("quantity", f"{self.subscale_name} (actual)", "required", "ratio"),
            [
                (
                    label,
                    cell(actual),
                    cell(required),
                    "-" if actual is None or required is None else f"{actual / required:.4g}",
                )
                for label, actual, required in rows
            ],
            title=f"{self.subscale_name} against {self.full_scale_name} (n = {self.scale:.4g}, "
            f"sigma = {self.density_ratio:.4g})",
            align="lrrr",
        )

    @property
    def scale(self) -> float:
        """Length scale n [-]."""
        return self.factors.scale

    @property
    def density_ratio(self) -> float:
        """sigma = rho_subscale / rho_fullscale [-]."""
        return self.factors.density_ratio

    @property
    def mass_ratio(self) -> float:
        """Actual over required mass [-] (1 for a similar model)."""
        return self.mass_kg / self.mass_required_kg

    @property
    def mass_ratio_same_density(self) -> float:
        """Actual mass over m_full n^3 [-]."""
        return self.mass_kg / self.mass_required_same_density_kg

    @property
    def inertia_ratio(self) -> float:
        """Actual over required I_yy [-]."""
        return self.inertia_yy_kgm2 / self.inertia_required_kgm2

    @property
    def inertia_ratio_same_density(self) -> float:
        """Actual I_yy over I_full n^5 [-]."""
        return self.inertia_yy_kgm2 / self.inertia_required_same_density_kgm2

    @property
    def relative_density_ratio(self) -> float:
        """mu_subscale / mu_fullscale [-]; equal to :attr:`mass_ratio` for a similar geometry."""
        return self.subscale.relative_density / self.full_scale.relative_density

    @property
    def short_period_wn_froude_radps(self) -> float | None:
        """The full-scale short-period frequency Froude-scaled to the subscale, wn / sqrt(n)."""
        wn = self.full_scale_short_period_wn_radps
        return None if wn is None else wn * self.factors.frequency

    @property
    def short_period_frequency_ratio(self) -> float | None:
        """Actual over Froude-scaled short-period frequency [-]."""
        froude = self.short_period_wn_froude_radps
        if froude is None or self.short_period_wn_radps is None:
            return None
        return self.short_period_wn_radps / froude

    @property
    def reynolds_ratio(self) -> float:
        """Re_subscale / Re_fullscale [-]."""
        return self.subscale.reynolds_number / self.full_scale.reynolds_number

    @property
    def mach_ratio(self) -> float:
        """M_subscale / M_fullscale [-] (sqrt(n) a_full / a_sub under Froude speeds)."""
        return self.subscale.mach_number / self.full_scale.mach_number

    def as_dict(self) -> dict[str, object]:
        """JSON-ready summary in SI units; missing values are None."""
        data: dict[str, object] = {
            "subscale_name": self.subscale_name,
            "full_scale_name": self.full_scale_name,
            "scale": self.scale,
            "density_ratio": self.density_ratio,
            "factors": self.factors.as_dict(),
            "subscale": self.subscale.as_dict(),
            "full_scale": self.full_scale.as_dict(),
        }
        for name in (
            "chord_ratio",
            "span_ratio",
            "area_ratio",
            "mass_kg",
            "mass_required_kg",
            "mass_required_same_density_kg",
            "mass_ratio",
            "mass_ratio_same_density",
            "inertia_yy_kgm2",
            "inertia_required_kgm2",
            "inertia_required_same_density_kgm2",
            "inertia_ratio",
            "inertia_ratio_same_density",
            "thrust_max_N",
            "thrust_max_required_N",
            "relative_density_ratio",
            "short_period_wn_radps",
            "short_period_zeta",
            "full_scale_short_period_wn_radps",
            "full_scale_short_period_zeta",
            "short_period_wn_froude_radps",
            "short_period_frequency_ratio",
            "reynolds_ratio",
            "mach_ratio",
        ):
            data[name] = getattr(self, name)
        data["trim_failures"] = list(self.trim_failures)
        data["inertia_sensitivity"] = [asdict(case) for case in self.inertia_sensitivity]
        return data


def _short_period(
    aircraft: Aircraft, airspeed_mps: float, altitude_m: float
) -> tuple[float, float]:
    # imported here: `gffsim scale --help` and the scaling itself need no trim (scipy)
    from gffsim.analysis.envelope import guarded_trim
    from gffsim.analysis.linearize import linearize
    from gffsim.analysis.modes import modal_analysis

    trimmed = guarded_trim(aircraft, airspeed_mps, altitude_m)
    mode = modal_analysis(linearize(aircraft, trimmed)).short_period
    if not (math.isfinite(mode.wn_radps) and math.isfinite(mode.zeta) and mode.wn_radps > 0):
        raise NoSolutionError(
            f"the short period at {airspeed_mps:g} m/s, {altitude_m:g} m has no finite frequency "
            "and damping (a neutral pitch mode)"
        )
    return mode.wn_radps, mode.zeta


def _inertia_sensitivity(
    full_scale: Aircraft,
    airspeed_mps: float,
    altitude_m: float,
    frequency_factor: float,
    actual_wn_radps: float | None,
) -> tuple[InertiaCase, ...]:
    """The required short-period frequency for k = f sqrt(I_yy / m), f in the factors."""
    k_own = math.sqrt(full_scale.inertia_yy_kgm2 / full_scale.mass_kg)
    cases = []
    for factor in INERTIA_SENSITIVITY_FACTORS:
        k = factor * k_own
        inertia = full_scale.mass_kg * k**2  # I_yy = m k^2
        try:
            wn: float | None = _short_period(
                full_scale.replace(inertia_yy_kgm2=inertia), airspeed_mps, altitude_m
            )[0]
        except NoSolutionError:
            wn = None
        required = None if wn is None else wn * frequency_factor
        ratio = None if required is None or actual_wn_radps is None else actual_wn_radps / required
        cases.append(InertiaCase(k, inertia, wn, required, ratio))
    return tuple(cases)


def compare_similarity(
    subscale: Aircraft,
    full_scale: Aircraft,
    *,
    subscale_altitude_m: float,
    full_scale_altitude_m: float,
    full_scale_airspeed_mps: float | None = None,
    scale: float | None = None,
) -> SimilarityComparison:
    """Compare an actual subscale aircraft with the values Froude similarity requires.

    The subscale flies at V_sub = sqrt(n) V_full (equal Froude number V^2 / (g c)), at its own
    altitude; sigma = rho(subscale_altitude_m) / rho(full_scale_altitude_m). The short-period
    frequency of each comes from a level trim, :func:`~gffsim.analysis.linearize.linearize` and
    :func:`~gffsim.analysis.modes.modal_analysis`; the full-scale one divided by sqrt(n) is what a
    similar model would show. A trim that fails leaves that frequency None and says why in
    ``trim_failures``. The required frequency is also computed for full-scale radii of gyration
    of 0.7 to 1.3 times the full-scale aircraft's own (``inertia_sensitivity``), since the
    full-scale inertia is often an estimate.

    Parameters
    ----------
    subscale
        The actual subscale aircraft (for example gff14).
    full_scale
        The full-scale design it represents (for example gff-concept).
    subscale_altitude_m
        Altitude of the subscale flight [m], ISA 0 to 20,000 m.
    full_scale_altitude_m
        Altitude of the full-scale flight [m], ISA 0 to 20,000 m.
    full_scale_airspeed_mps
        True airspeed of the full-scale aircraft [m/s], 1e-3 to 1e5 (and the subscale speed
        sqrt(n) times it too). Default: its minimum-drag speed at ``full_scale_altitude_m``
        (:func:`minimum_drag_airspeed_mps`).
    scale
        Length scale n [-], 1e-3 to 1e3. Default: ``subscale.scale``, or the ratio of the mean
        chords when the subscale aircraft has none.

    Returns
    -------
    SimilarityComparison

    Raises
    ------
    InputError
        For a scale or airspeed outside its range, or an altitude outside the ISA range.
    """
    if scale is None:
        scale = (
            subscale.scale
            if subscale.scale is not None
            else subscale.mean_chord_m / full_scale.mean_chord_m
        )
    rho_sub = float(isa(subscale_altitude_m).density_kgpm3)
    rho_full = float(isa(full_scale_altitude_m).density_kgpm3)
    factors = froude_factors(scale, density_ratio=rho_sub / rho_full)
    n = factors.scale
    if full_scale_airspeed_mps is None:
        full_scale_airspeed_mps = minimum_drag_airspeed_mps(full_scale, full_scale_altitude_m)
    v_full = _positive("full_scale_airspeed_mps", full_scale_airspeed_mps, AIRSPEED_RANGE_MPS)
    v_sub = _positive(
        "subscale airspeed sqrt(n) V_full", v_full * factors.speed, AIRSPEED_RANGE_MPS
    )
    failures: list[str] = []
    modes: list[tuple[float, float] | tuple[None, None]] = []
    for role, aircraft, speed, altitude in (
        ("subscale", subscale, v_sub, subscale_altitude_m),
        ("full scale", full_scale, v_full, full_scale_altitude_m),
    ):
        try:
            modes.append(_short_period(aircraft, speed, altitude))
        except NoSolutionError as error:  # no trim, or modes that do not separate
            failures.append(f"{role} {aircraft.name}: {error}")
            modes.append((None, None))
    (wn_sub, zeta_sub), (wn_full, zeta_full) = modes
    sensitivity = _inertia_sensitivity(
        full_scale, v_full, full_scale_altitude_m, factors.frequency, wn_sub
    )
    return SimilarityComparison(
        subscale_name=subscale.name,
        full_scale_name=full_scale.name,
        factors=factors,
        subscale=flight_condition(subscale, v_sub, subscale_altitude_m),
        full_scale=flight_condition(full_scale, v_full, full_scale_altitude_m),
        chord_ratio=subscale.mean_chord_m / full_scale.mean_chord_m,
        span_ratio=subscale.span_m / full_scale.span_m,
        area_ratio=subscale.wing_area_m2 / full_scale.wing_area_m2,
        mass_kg=subscale.mass_kg,
        mass_required_kg=full_scale.mass_kg * factors.mass,
        mass_required_same_density_kg=full_scale.mass_kg * n**3,
        inertia_yy_kgm2=subscale.inertia_yy_kgm2,
        inertia_required_kgm2=full_scale.inertia_yy_kgm2 * factors.inertia,
        inertia_required_same_density_kgm2=full_scale.inertia_yy_kgm2 * n**5,
        thrust_max_N=subscale.thrust_max_N,
        thrust_max_required_N=full_scale.thrust_max_N * factors.force,
        short_period_wn_radps=wn_sub,
        short_period_zeta=zeta_sub,
        full_scale_short_period_wn_radps=wn_full,
        full_scale_short_period_zeta=zeta_full,
        trim_failures=tuple(failures),
        inertia_sensitivity=sensitivity,
    )
