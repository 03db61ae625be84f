"""Derived channels for equation-error identification: q̂ and the force and moment coefficients.

From the measured channels and the aircraft's mass, wing area S, mean chord c̄, pitch inertia
I_yy and thrust-line offset Z_E:

- q̂ = q c̄ / (2 V), the non-dimensional pitch rate (COB-2021-1010 eq 16; SIDPAC column "qhat");
- the pitch acceleration q̇, the smoothed derivative of q (:mod:`gffsim.flightdata.smoothing`,
  SIDPAC ``deriv``), unless the data already carries one;
- q̄ as measured (``dynamic_pressure_Pa``), or ρ V² / 2 with ρ from a density channel, from
  pressure and temperature (ρ = p / (R T)), or from the standard atmosphere at ``altitude_m``;
- C_X = (m a_x − T) / (q̄ S) and C_Z = m a_z / (q̄ S) from the body-axis specific forces a_x,
  a_z (z down: a_z ≈ −g in level flight), thrust T along body x (SIDPAC ``compfc``;
  Klein & Morelli 2006, ch. 3);
- C_m = (I_yy q̇ − T Z_E) / (q̄ S c̄) (SIDPAC ``compmc`` without the lateral cross terms
  I_xz (p² − r²) + (I_xx − I_zz) p r, which vanish in longitudinal flight; the thrust moment
  T Z_E of COB-2021-1010 eq 12 removed, so that C_m is the aerodynamic moment alone);
- C_L = −C_Z cos α + C_X sin α and C_D = −C_X cos α − C_Z sin α, the body-axis coefficients
  rotated into stability axes (SIDPAC columns CL and CD).

The kernels take any consistent units (the names say SI); :func:`with_derived` applies them to
a :class:`~gffsim.flightdata.data.FlightData`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.atmosphere import GAS_CONSTANT_JPKGK, GRAVITY_MPS2, density_kgpm3
from gffsim.errors import InputError
from gffsim.flightdata.data import FlightData
from gffsim.flightdata.resample import missing_gaps
from gffsim.flightdata.smoothing import smoothed_derivative

if TYPE_CHECKING:
    from collections.abc import Iterable

    from gffsim.aircraft.model import Aircraft

__all__ = [
    "DERIVED_CHANNELS",
    "MIN_AIRSPEED_MPS",
    "dynamic_pressure",
    "force_coefficients",
    "lift_drag_coefficients",
    "nondimensional_pitch_rate",
    "pitching_moment_coefficient",
    "with_derived",
]

DERIVED_CHANNELS = ("qhat", "pitch_acceleration_radps2", "CX", "CZ", "Cm", "CL", "CD")
"""The channels :func:`with_derived` adds, when their inputs are in the data."""

MIN_AIRSPEED_MPS = 1.0
"""Lowest airspeed at which coefficients are derived [m/s]; below it the aircraft is not flying."""


def nondimensional_pitch_rate(
    pitch_rate_radps: ArrayLike, airspeed_mps: ArrayLike, mean_chord_m: float
) -> NDArray[np.float64]:
    """q̂ = q c̄ / (2 V) (COB-2021-1010 eq 16).

    Parameters
    ----------
    pitch_rate_radps
        Pitch rate q [rad/s].
    airspeed_mps
        True airspeed V [m/s], positive.
    mean_chord_m
        Mean aerodynamic chord c̄ [m] (the same length unit as V).

    Returns
    -------
    numpy.ndarray
        q̂ [-].
    """
    q = np.asarray(pitch_rate_radps, dtype=np.float64)
    return q * float(mean_chord_m) / (2.0 * np.asarray(airspeed_mps, dtype=np.float64))


def dynamic_pressure(density_kgpm3: ArrayLike, airspeed_mps: ArrayLike) -> NDArray[np.float64]:
    """q̄ = ρ V² / 2 (COB-2021-1010 eq 15).

    Parameters
    ----------
    density_kgpm3
        Air density ρ [kg/m^3].
    airspeed_mps
        True airspeed V [m/s].

    Returns
    -------
    numpy.ndarray
        q̄ [Pa].
    """
    speed = np.asarray(airspeed_mps, dtype=np.float64)
    return 0.5 * np.asarray(density_kgpm3, dtype=np.float64) * speed * speed


def force_coefficients(
    a_x_mps2: ArrayLike,
    a_z_mps2: ArrayLike,
    thrust_N: ArrayLike,
    dynamic_pressure_Pa: ArrayLike,
    mass_kg: ArrayLike,
    wing_area_m2: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Body-axis aerodynamic force coefficients from accelerometers (SIDPAC ``compfc``).

    C_X = (m a_x − T) / (q̄ S), C_Z = m a_z / (q̄ S); thrust acts along body x.

    Parameters
    ----------
    a_x_mps2, a_z_mps2
        Specific force along body x (forward) and z (down) at the centre of gravity [m/s^2]:
        what the accelerometers read (a_z ≈ −g in level flight).
    thrust_N
        Thrust along body x [N].
    dynamic_pressure_Pa
        q̄ [Pa].
    mass_kg
        Mass m [kg], one value or one per sample.
    wing_area_m2
        Reference area S [m^2].

    Returns
    -------
    tuple of numpy.ndarray
        C_X and C_Z [-].
    """
    qs = np.asarray(dynamic_pressure_Pa, dtype=np.float64) * float(wing_area_m2)
    mass = np.asarray(mass_kg, dtype=np.float64)  # may change sample by sample (fuel)
    cx = (
        mass * np.asarray(a_x_mps2, dtype=np.float64) - np.asarray(thrust_N, dtype=np.float64)
    ) / qs
    cz = mass * np.asarray(a_z_mps2, dtype=np.float64) / qs
    return cx, cz


def pitching_moment_coefficient(
    pitch_acceleration_radps2: ArrayLike,
    dynamic_pressure_Pa: ArrayLike,
    inertia_yy_kgm2: ArrayLike,
    wing_area_m2: float,
    mean_chord_m: float,
    *,
    thrust_N: ArrayLike = 0.0,
    thrust_offset_z_m: float = 0.0,
) -> NDArray[np.float64]:
    """Aerodynamic pitching-moment coefficient from the pitch acceleration (SIDPAC ``compmc``).

    C_m = (I_yy q̇ − T Z_E) / (q̄ S c̄): the moment equation of COB-2021-1010 eq 12 solved for
    the aerodynamic part (longitudinal flight: no p, r cross terms).

    Parameters
    ----------
    pitch_acceleration_radps2
        q̇ [rad/s^2].
    dynamic_pressure_Pa
        q̄ [Pa].
    inertia_yy_kgm2
        I_yy [kg m^2], one value or one per sample.
    wing_area_m2
        S [m^2].
    mean_chord_m
        c̄ [m].
    thrust_N
        Thrust T [N].
    thrust_offset_z_m
        Thrust-line offset Z_E along body z (down) from the centre of gravity [m].

    Returns
    -------
    numpy.ndarray
        C_m [-].
    """
    inertia = np.asarray(inertia_yy_kgm2, dtype=np.float64)
    moment = inertia * np.asarray(pitch_acceleration_radps2, dtype=np.float64)
    moment = moment - np.asarray(thrust_N, dtype=np.float64) * float(thrust_offset_z_m)
    qsc = np.asarray(dynamic_pressure_Pa, dtype=np.float64) * wing_area_m2 * mean_chord_m
    return np.asarray(moment / qsc, dtype=np.float64)


def lift_drag_coefficients(
    cx: ArrayLike, cz: ArrayLike, alpha_rad: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """C_L and C_D from the body-axis C_X, C_Z (rotation by α into stability axes).

    C_L = −C_Z cos α + C_X sin α, C_D = −C_X cos α − C_Z sin α.

    Parameters
    ----------
    cx, cz
        Body-axis force coefficients C_X (forward) and C_Z (down) [-].
    alpha_rad
        Angle of attack α [rad].

    Returns
    -------
    tuple of numpy.ndarray
        C_L and C_D [-].
    """
    x = np.asarray(cx, dtype=np.float64)
    z = np.asarray(cz, dtype=np.float64)
    a = np.asarray(alpha_rad, dtype=np.float64)
    cos_a, sin_a = np.cos(a), np.sin(a)
    return -z * cos_a + x * sin_a, -x * cos_a - z * sin_a


def with_derived(
    data: FlightData,
    aircraft: Aircraft,
    *,
    window: int = 5,
    polyorder: int = 2,
    require: Iterable[str] = (),
) -> FlightData:
    """The data with q̂, the pitch acceleration and the coefficients added (what it allows).

    Each of :data:`DERIVED_CHANNELS` is added when its inputs are in the data (for CX the
    thrust; for every coefficient a density source and the airspeed); what could not be
    derived is listed in the notes with the channel it needs. A sample inside a gap of an
    input is inside a gap of what is derived from it.

    Parameters
    ----------
    data
        Flight data in SI (``airspeed_mps``, ``pitch_rate_radps``, ``alpha_rad``,
        ``a_x_mps2``, ``a_z_mps2`` (or, without it, the load factor ``nz_g``, a_z = −g n_z),
        ``thrust_N``, and for q̄ a measured
        ``dynamic_pressure_Pa``, else ``density_kgpm3``, else ``pressure_Pa`` with
        ``temperature_K``, else ``altitude_m`` through the standard atmosphere). An existing
        ``pitch_acceleration_radps2`` is used as it is; the other derived channels are
        replaced.
    aircraft
        The aircraft flown: mass [kg], S [m^2], c̄ [m], I_yy [kg m^2], Z_E [m].
    window
        Samples in each local fit of the pitch-rate derivative (odd; 5 is SIDPAC's ``deriv``).
    polyorder
        Degree of that local fit (2 is SIDPAC's).
    require
        Derived channels that must be computed (``["CZ", "Cm"]``); one missing is an error.

    Returns
    -------
    FlightData

    Raises
    ------
    InputError
        If a required channel cannot be derived (the message names the input missing and the
        log message that carries it), or the airspeed is below :data:`MIN_AIRSPEED_MPS`
        throughout. Where it is below only in part (the ground roll, a hover), q̂ and the
        coefficients are NaN there, in a gap of their own, and the notes say so.
    """
    wanted = list(require)
    unknown = [name for name in wanted if name not in DERIVED_CHANNELS]
    if unknown:
        raise InputError(
            f"cannot derive '{unknown[0]}'; derived channels are {', '.join(DERIVED_CHANNELS)}"
        )
    have = set(data.names)
    missing: dict[str, str] = {}  # derived channel -> the input it lacks
    new: dict[str, NDArray[np.float64]] = {}
    origins: dict[str, str] = {}
    a_z = data["a_z_mps2"] if "a_z_mps2" in have else None
    a_z_origin = "a_z"
    if a_z is None and "nz_g" in have:  # a load factor (simulate's CSV): n_z = -a_z / g
        a_z, a_z_origin = -GRAVITY_MPS2 * data["nz_g"], "a_z = -g nz_g"
        have.add("a_z_mps2")

    speed = data["airspeed_mps"] if "airspeed_mps" in have else None
    ground_note: tuple[str, ...] = ()
    slow = np.zeros(data.n_samples, dtype=bool)
    if speed is not None:
        slow = np.isfinite(speed) & (speed < MIN_AIRSPEED_MPS)
        if np.all(slow | ~np.isfinite(speed)):
            raise InputError(
                f"{data.source}: airspeed_mps is below {MIN_AIRSPEED_MPS:g} m/s throughout; "
                "q̂ and the coefficients need flight: choose a window in flight (--from/--to)"
            )
        if slow.any():
            # not flying (on the ground, hovering): q̂ and the coefficients have no meaning
            speed = np.where(slow, np.nan, speed)
            first, last = data.time_s[slow][0], data.time_s[slow][-1]
            ground_note = (
                f"q̂ and the coefficients are left out (a gap) at the {np.count_nonzero(slow)} "
                f"samples between {first:.6g} s and {last:.6g} s where airspeed_mps is below "
                f"{MIN_AIRSPEED_MPS:g} m/s",
            )
    airspeed = speed if speed is not None else np.full(data.n_samples, np.nan)

    def lacks(names: tuple[str, ...], inputs: tuple[str, ...]) -> bool:
        absent = [n for n in inputs if n not in have]
        for name in names:
            if absent and name not in missing:
                missing[name] = absent[0]
        return bool(absent)

    if not lacks(("qhat",), ("pitch_rate_radps", "airspeed_mps")):
        new["qhat"] = nondimensional_pitch_rate(
            data["pitch_rate_radps"], airspeed, aircraft.mean_chord_m
        )
        origins["qhat"] = "pitch_rate_radps c / (2 airspeed_mps)"

    if "pitch_acceleration_radps2" in have:
        qdot = data["pitch_acceleration_radps2"]
    elif not lacks(("pitch_acceleration_radps2", "Cm"), ("pitch_rate_radps",)):
        qdot = smoothed_derivative(
            data["pitch_rate_radps"], data.dt_s, window=window, polyorder=polyorder
        )
        new["pitch_acceleration_radps2"] = qdot
        origins["pitch_acceleration_radps2"] = (
            f"d(pitch_rate_radps)/dt, local degree-{polyorder} fit over {window} samples"
        )
    else:
        qdot = None

    coefficients = ("CX", "CZ", "Cm", "CL", "CD")
    qbar = None
    if "dynamic_pressure_Pa" in have:  # measured by the air-data system
        qbar, rho_origin = data["dynamic_pressure_Pa"], "q̄ from dynamic_pressure_Pa"
        qbar = np.where(slow, np.nan, qbar)
    elif not lacks(coefficients, ("airspeed_mps",)):
        rho, rho_origin = _density(data)
        if rho is None:
            for name in coefficients:
                missing.setdefault(name, rho_origin)
        else:
            qbar = dynamic_pressure(rho, airspeed)
    if qbar is not None:
        thrust = data["thrust_N"] if "thrust_N" in have else None
        if not lacks(("CZ", "CL", "CD"), ("a_z_mps2",)) and a_z is not None:
            _, cz = force_coefficients(0.0, a_z, 0.0, qbar, aircraft.mass_kg, aircraft.wing_area_m2)
            new["CZ"] = cz
            origins["CZ"] = f"m a_z / (q̄ S), {a_z_origin}, {rho_origin}"
        if not lacks(("CX", "CL", "CD"), ("a_x_mps2", "thrust_N")):
            cx, _ = force_coefficients(
                data["a_x_mps2"],
                0.0,
                data["thrust_N"],
                qbar,
                aircraft.mass_kg,
                aircraft.wing_area_m2,
            )
            new["CX"] = cx
            origins["CX"] = f"(m a_x - T) / (q̄ S), {rho_origin}"
        if qdot is not None:
            offset = aircraft.thrust_offset_z_m
            if offset != 0.0 and thrust is None:
                missing["Cm"] = "thrust_N"
            else:
                new["Cm"] = pitching_moment_coefficient(
                    qdot,
                    qbar,
                    aircraft.inertia_yy_kgm2,
                    aircraft.wing_area_m2,
                    aircraft.mean_chord_m,
                    thrust_N=0.0 if thrust is None else thrust,
                    thrust_offset_z_m=offset,
                )
                origins["Cm"] = f"(I_yy q̇ - T Z_E) / (q̄ S c), {rho_origin}"
        if "CX" in new and "CZ" in new and not lacks(("CL", "CD"), ("alpha_rad",)):
            new["CL"], new["CD"] = lift_drag_coefficients(new["CX"], new["CZ"], data["alpha_rad"])
            origins["CL"] = origins["CD"] = "C_X, C_Z rotated by alpha_rad"

    for name in wanted:
        if name not in new and not (name == "pitch_acceleration_radps2" and qdot is not None):
            needed = missing.get(name, "its inputs")
            raise InputError(
                f"{data.source}: cannot derive {name}: the data has no {needed}"
                f"{_CARRIED_BY.get(needed, '')}"
            )
    notes = [
        f"{name} not derived: no {missing[name]} in the data"
        for name in DERIVED_CHANNELS
        if name not in new and name in missing
    ]
    gaps = [g for g in data.gaps if g.channel not in new]
    for name, values in new.items():
        gaps.extend(missing_gaps(name, data.time_s, values))
    out = data.with_channels(new, origins=origins)
    return FlightData(
        out.time_s,
        out.channels,
        out.units,
        source=out.source,
        aircraft=out.aircraft if out.aircraft is not None else aircraft.name,
        gaps=tuple(sorted(gaps, key=lambda g: (g.start_s, g.channel))),
        notes=(*out.notes, *ground_note, *notes),
        origins=out.origins,
    )


# where a flight log carries each input (for the error message)
_CARRIED_BY = {
    "a_x_mps2": " (IMU.AccX in an ArduPilot log, sensor_combined in a PX4 log)",
    "a_z_mps2": " (IMU.AccZ in an ArduPilot log, sensor_combined in a PX4 log)",
    "airspeed_mps": " (ARSP.Airspeed in an ArduPilot log, airspeed in a PX4 log)",
    "pitch_rate_radps": " (IMU.GyrY in an ArduPilot log, vehicle_angular_velocity in PX4)",
    "thrust_N": " (no log measures it: hold it with --thrust-N)",
    "alpha_rad": " (AOA.AOA in an ArduPilot log)",
}


def _density(data: FlightData) -> tuple[NDArray[np.float64] | None, str]:
    """Density [kg/m^3] from the best source in the data, and what it came from."""
    if "density_kgpm3" in data:
        return data["density_kgpm3"], "ρ from density_kgpm3"
    if "pressure_Pa" in data and "temperature_K" in data:
        rho = data["pressure_Pa"] / (GAS_CONSTANT_JPKGK * data["temperature_K"])  # ideal gas
        return rho, "ρ = pressure_Pa / (R temperature_K)"
    if "altitude_m" in data:
        return density_kgpm3(data["altitude_m"]), "ρ of the standard atmosphere at altitude_m"
    return None, "density_kgpm3, pressure_Pa with temperature_K, or altitude_m"
