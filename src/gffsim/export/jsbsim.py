"""The gffsim aircraft as a JSBSim aircraft: pure text builders (aircraft and trim in, XML out).

:func:`export_jsbsim` makes the files of a JSBSim root folder::

    aircraft/<name>/<name>.xml                the flight-dynamics model (``fdm_config``)
    aircraft/<name>/reset00.xml               initial conditions at the gffsim trim
    aircraft/<name>/Engines/<name>_engine.xml the engine (JSBSim looks for it there first)
    aircraft/<name>/Engines/direct.xml        its thruster (thrust straight from the engine)
    aircraft/<name>/<name>-set.xml            FlightGear's aircraft file (gffsim.export.flightgear)

The model is gffsim's longitudinal model of COB-2021-1010 eqs 9-19, in JSBSim's conventions:

- **Units**: JSBSim's base units are slug, ft, lbf and s. Every number is converted here with
  the exact international foot (0.3048 m) and pound (0.45359237 kg) and g0 = 9.80665 m/s^2
  (:data:`LBF_N`, :data:`SLUG_KG`); the mass is given as a weight in lbf, which JSBSim divides
  by its own 32.174049 ft/s^2 (FGJSBBase::slugtolb) to get slugs.
- **Axes**: lift and drag in JSBSim's wind axes (LIFT, DRAG, SIDE) and the moments about the
  body axes (ROLL, PITCH, YAW), the paper's own choice (eqs 17-18 give C_L and C_D; eq 19 C_m
  about the centre of gravity). No force is given in body axes: JSBSim loads a model that mixes
  the two force systems with only a warning, and its forces then come out wrong.
- **Reference point**: the aerodynamic reference point, the centre of gravity and the origin of
  the structural frame coincide (gffsim's moments are about the centre of gravity); the thrust
  acts along body x at Z_E below it (eq 12; JSBSim's structural z points up).
- **Aerodynamics**: the linear derivatives as ``<function>`` sums and products; tabulated
  C_L(alpha), C_D(alpha), C_m(alpha) or C_m(alpha, delta_e) (``[aerodynamics.tables]``) as
  ``<table>``\\ s. JSBSim interpolates tables linearly, gffsim by PCHIP: each table is resampled
  from gffsim's PCHIP at knots fine enough that the linear interpolant stays within
  :data:`TABLE_TOLERANCE` of it (:func:`resampled_table`).
- **Controls**: ``fcs/elevator-cmd-norm`` (what FlightGear and ArduPilot SITL write; +1 is the
  trailing edge fully down, nose down, JSBSim's and gffsim's sign) scaled to the aircraft's
  elevator limits, plus ``fcs/pitch-trim-cmd-norm`` (scaled the same way), plus
  ``fcs/elevator-cmd-rad`` (an increment in radians), plus the trim deflection
  ``fcs/gffsim/elevator-trim-rad``; the sum is clipped to the limits and drives the servo of
  ``[actuator]`` (gffsim.actuators.servo_rate). ``fcs/throttle-cmd-norm`` commands thrust with
  gffsim's law T_cmd = T_idle + clip(tau, 0, 1) (T_max - T_idle), and the spool of ``[engine]``
  (gffsim.propulsion.spool_rate) follows it.
- **Servo and spool**: JSBSim's own actuator and turbine models follow other laws (a filter
  before a rate limit; N1/N2 spools), so both are written in the flight-control system as the
  exact solution of gffsim's law over one JSBSim step with the command held over the step: for
  d(x)/dt = clip((u - x) / T, -R, R), an error e0 = u - x above R T closes at the rate R until it
  reaches R T, and from there decays as e^(-t/T) (:func:`rate_limited_lag_step` is the same
  formula in Python). Nothing is integrated approximately; the spool takes the spool-up time
  constant when the thrust rises, the spool-down one when it falls, as gffsim does. The thrust
  reaches JSBSim through its simplest engine, an electric engine whose output is proportional to
  its input, and a direct thruster; the engine's input ``fcs/throttle-pos-norm`` is then the
  spool thrust over T_max (not the throttle lever).
- **Trim**: the aircraft file holds the trim of the export in initial property values: the
  trim deflection is the elevator bias (stick centred = trimmed), the spool starts at the trim
  thrust, and the trim throttle is ``fcs/gffsim/trim-throttle-norm`` (JSBSim's initial
  conditions cannot set a property, and the throttle lever is the pilot's: set
  ``fcs/throttle-cmd-norm`` to it to hold the trim thrust). With time stopped (``run_ic()`` and
  JSBSim's own trim) the servo and spool take their commands at once, as JSBSim's actuators do
  while it trims, the spool only once a throttle has been set, so that JSBSim's trimmer works
  through them and the first ``run_ic()`` keeps the trim thrust.
- **Planet**: by default JSBSim's own Earth (WGS84 ellipsoid, rotating, J2 gravity), which
  ArduPilot SITL and FlightGear fly; ``planet="flat"`` writes instead a still sphere of
  10^10 m radius whose gravity is g0 at the trim altitude, the flat Earth of gffsim's equations
  (for the cross-check: what the round Earth adds is measured in docs/validation.md).
- **Lateral-directional terms**: gffsim is longitudinal. So that the aircraft can be flown in a
  six-degree-of-freedom simulator, the file adds side force, roll and yaw damping, weathercock
  stability and aileron and rudder power from :data:`LATERAL_ESTIMATES`: ESTIMATES, not from the
  paper (COB-2021-1010 gives none), all zero in symmetric flight. Replace them with your
  aircraft's before tuning a roll or yaw loop.
- **Ground**: three gear contacts (nose and two mains, :func:`ground_reactions`) so that the
  aircraft sits on a runway (JSBSim refuses a model without ground reactions; ArduPilot SITL
  starts on the ground). Their geometry and springs are ESTIMATES scaled from the span and mass.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from gffsim.atmosphere import GRAVITY_MPS2
from gffsim.errors import InputError, shown
from gffsim.export.flightgear import set_xml

if TYPE_CHECKING:
    from gffsim.aircraft.model import Aircraft
    from gffsim.trim import TrimResult

__all__ = [
    "FT_M",
    "LATERAL_ESTIMATES",
    "LBF_N",
    "PLANETS",
    "SLUG_KG",
    "TABLE_TOLERANCE",
    "JSBSimExport",
    "Site",
    "aircraft_xml",
    "check_model_name",
    "engine_xml",
    "export_jsbsim",
    "rate_limited_lag_step",
    "resampled_table",
    "reset_xml",
]

# exact unit conversions: the international foot and pound (1959) and standard gravity
FT_M = 0.3048  # [m/ft]
IN_M = FT_M / 12.0  # [m/in]
LBM_KG = 0.45359237  # [kg/lb]
LBF_N = LBM_KG * GRAVITY_MPS2  # [N/lbf] = 4.4482216152605
SLUG_KG = LBF_N / FT_M  # [kg/slug] = lbf s^2 / ft = 14.593902937
SLUG_FT2_KGM2 = SLUG_KG * FT_M**2  # [kg m^2 per slug ft^2] = 1.3558179483
PSF_PA = LBF_N / FT_M**2  # [Pa/psf] = 47.880258980
# JSBSim's own constants (FGJSBBase.cpp, FGElectric.cpp)
JSBSIM_SLUG_TO_LB = 32.174049  # weight [lbf] of one slug: emptywt / this = mass [slug]
JSBSIM_HP_W = 745.7  # FGElectric's watts per horsepower
JSBSIM_HP_FTLBFPS = 550.0  # ft lbf/s per horsepower (hptoftlbssec)

TABLE_TOLERANCE = 1e-6
"""Largest difference between a resampled table, interpolated linearly as JSBSim does, and the
PCHIP of gffsim [-] (a coefficient; 1e-6 in C_L moves the GFF's trim alpha by 4e-7 rad)."""
MAX_TABLE_ROWS = 4001  # rows of one resampled table (a stall curve on 5 deg knots takes ~600)
PLANETS = ("earth", "flat")
FLAT_PLANET_RADIUS_M = 1.0e10  # benchmarks/jsbsim_model.py: curvature below 1e-8 rad in alpha

LATERAL_ESTIMATES: Mapping[str, float] = {
    # ESTIMATES (COB-2021-1010 gives no lateral-directional data): typical of a small jet,
    # chosen only to keep the wings level and let an autopilot bank and turn
    "CY_beta_per_rad": -1.0,  # side force
    "Cl_beta_per_rad": -0.05,  # dihedral effect
    "Cl_p_per_rad": -0.5,  # roll damping, per p b / (2 V)
    "Cl_delta_a_per_rad": 0.1,  # aileron power
    "Cn_beta_per_rad": 0.1,  # weathercock stability
    "Cn_r_per_rad": -0.3,  # yaw damping, per r b / (2 V)
    "Cn_delta_r_per_rad": -0.08,  # rudder power
    "aileron_max_rad": math.radians(20.0),
    "rudder_max_rad": math.radians(25.0),
    "roll_inertia_fraction": 1.0,  # I_xx / I_yy
    "yaw_inertia_fraction": 2.0,  # I_zz / I_yy
}
"""Lateral-directional ESTIMATES written into every export (not from the paper)."""

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")


@dataclass(frozen=True)
class Site:
    """Where ``reset00.xml`` puts the aircraft.

    Attributes
    ----------
    latitude_deg, longitude_deg
        Geodetic latitude and longitude [deg].
    heading_deg
        True heading [deg].
    ground_elevation_m
        Terrain elevation above sea level [m]; the trim altitude is above sea level.
    """

    latitude_deg: float = 45.8
    longitude_deg: float = 0.0
    heading_deg: float = 0.0
    ground_elevation_m: float = 0.0


DEFAULT_SITE = Site()
"""45.8 deg N, 0 deg E, heading north: where JSBSim's vertical acceleration of gravity (WGS84,
J2, with the Earth's rotation) is g0 at low altitude, so that gffsim's trim is a trim in JSBSim
(measured: 1e-5 m/s^2 left; at 58.4 deg N, Linköping, gravity is 1.1e-2 m/s^2 above g0)."""


@dataclass(frozen=True)
class JSBSimExport:
    """The files of one export, by path under the JSBSim root folder.

    Attributes
    ----------
    name
        The JSBSim model name (``aircraft/<name>/<name>.xml``).
    files
        Relative POSIX path -> UTF-8 text.
    trim
        The gffsim trim that ``reset00.xml`` and the initial property values hold.
    trim_throttle
        Throttle of that trim [-] (None without an engine model: the throttle then commands
        thrust directly).
    """

    name: str
    files: Mapping[str, str]
    trim: TrimResult
    trim_throttle: float | None


def check_model_name(name: str) -> str:
    """Refuse a model name that is not a plain file name (JSBSim finds the model by it).

    Parameters
    ----------
    name
        Proposed name: letters, digits, ``_``, ``-`` and ``.``, starting with a letter or digit,
        at most 64 characters.

    Returns
    -------
    str
        The name.

    Raises
    ------
    InputError
        Naming the name and the rule.
    """
    if not _NAME.match(name):
        raise InputError(
            f"--name {shown(name)!r}: a JSBSim model name is letters, digits, '_', '-' and '.', "
            "starting with a letter or digit, at most 64 characters"
        )
    return name


def _num(value: float) -> str:
    """A float as JSBSim reads it: shortest round-trip text, finite only."""
    number = float(value)
    if not math.isfinite(number):  # a model-file value is checked on load; this is a guard
        raise InputError(f"export: a value to write is {number!r}, not a finite number")
    return repr(number)


def _el(tag: str, text: str | None = None, **attributes: str) -> ET.Element:
    element = ET.Element(tag, {k.rstrip("_"): v for k, v in attributes.items()})
    if text is not None:
        element.text = text
    return element


def _sub(parent: ET.Element, tag: str, text: str | None = None, **attributes: str) -> ET.Element:
    element = _el(tag, text, **attributes)
    parent.append(element)
    return element


def _p(name: str) -> ET.Element:
    return _el("property", name)


def _v(value: float) -> ET.Element:
    return _el("value", _num(value))


def _op(tag: str, *arguments: ET.Element) -> ET.Element:
    element = _el(tag)
    element.extend(arguments)
    return element


def _function(name: str, description: str, body: ET.Element) -> ET.Element:
    function = _el("function", name=name)
    _sub(function, "description", description)
    function.append(body)
    return function


def _location(parent: ET.Element, name: str | None, x_m: float, y_m: float, z_m: float) -> None:
    """A structural-frame location in inches (JSBSim: x aft, y right, z up)."""
    attributes = {"unit": "IN"} if name is None else {"name": name, "unit": "IN"}
    location = _sub(parent, "location", **attributes)
    for axis, value in zip("xyz", (x_m, y_m, z_m), strict=True):
        _sub(location, axis, _num(value / IN_M))


def resampled_table(
    alpha_rad: Sequence[float],
    values: NDArray[np.float64],
    *,
    tolerance: float = TABLE_TOLERANCE,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Knots at which a linear interpolant stays within ``tolerance`` of gffsim's PCHIP.

    gffsim flies the PCHIP through the model file's knots (scipy.interpolate.PchipInterpolator
    along alpha); JSBSim interpolates its tables linearly. On each interval the PCHIP is a cubic,
    whose second derivative is linear, so the error of a linear interpolant with spacing h is at
    most h^2 max|f''| / 8 with the maximum at the interval's ends: each interval is cut into the
    fewest equal parts that bound it by ``tolerance``. The original knots are kept.

    Parameters
    ----------
    alpha_rad
        The table's alpha knots [rad], strictly increasing.
    values
        Its values [-], shape ``(len(alpha_rad),)`` or ``(len(alpha_rad), columns)`` (one column
        per elevator knot).
    tolerance
        Largest difference allowed [-].

    Returns
    -------
    tuple of numpy.ndarray
        The new alpha knots [rad] and the values there (same columns).

    Raises
    ------
    InputError
        If more than 4001 rows would be needed.
    """
    from scipy.interpolate import PchipInterpolator

    knots = np.asarray(alpha_rad, dtype=float)
    curve = PchipInterpolator(knots, np.asarray(values, dtype=float), axis=0)
    curvature = curve.derivative(2)
    widths = np.diff(knots)
    inside = 1e-9 * widths  # the one-sided second derivatives at each interval's ends
    ends = np.abs(
        np.stack([curvature(knots[:-1] + inside), curvature(knots[1:] - inside)])
    ).reshape(2, widths.size, -1)
    largest = ends.max(axis=(0, 2))
    parts = np.maximum(1, np.ceil(widths * np.sqrt(largest / (8.0 * tolerance)))).astype(int)
    rows = int(parts.sum()) + 1
    if rows > MAX_TABLE_ROWS:
        raise InputError(
            f"export: a table needs {rows} rows (more than {MAX_TABLE_ROWS}) for JSBSim's "
            f"linear interpolation to stay within {tolerance:g} of gffsim's PCHIP"
        )
    grid = np.concatenate(
        [knots[i] + widths[i] * np.arange(parts[i]) / parts[i] for i in range(widths.size)]
        + [knots[-1:]]
    )
    return grid, curve(grid)


def _table_1d(
    name: str, description: str, alpha: NDArray[np.float64], values: NDArray[np.float64]
) -> ET.Element:
    table = _el("table")
    _sub(table, "independentVar", "aero/alpha-rad", lookup="row")
    rows = "\n".join(f"{_num(a)} {_num(v)}" for a, v in zip(alpha, values, strict=True))
    _sub(table, "tableData", "\n" + rows + "\n")
    return _function(name, description, table)


def _table_2d(
    name: str,
    description: str,
    alpha: NDArray[np.float64],
    elevator: Sequence[float],
    values: NDArray[np.float64],
) -> ET.Element:
    table = _el("table")
    _sub(table, "independentVar", "aero/alpha-rad", lookup="row")
    _sub(table, "independentVar", "fcs/elevator-pos-rad", lookup="column")
    header = " ".join(_num(e) for e in elevator)
    rows = "\n".join(
        _num(a) + " " + " ".join(_num(v) for v in row) for a, row in zip(alpha, values, strict=True)
    )
    _sub(table, "tableData", f"\n{header}\n{rows}\n")
    return _function(name, description, table)


def _coefficient_functions(aircraft: Aircraft) -> list[ET.Element]:
    """C_L, C_D and C_m as JSBSim functions (``aero/gffsim/CL``, ``CD``, ``Cm``)."""
    d = aircraft.aero
    tables = aircraft.aero_tables
    alpha = _p("aero/alpha-rad")
    out: list[ET.Element] = []
    if tables is not None and tables.lift is not None:
        knots, values = resampled_table(tables.alpha_rad, np.asarray(tables.lift))
        out.append(_table_1d("aero/gffsim/CL", "C_L(alpha), the model file's table", knots, values))
    else:
        out.append(
            _function(
                "aero/gffsim/CL",
                "C_L = C_L0 + C_La alpha (COB-2021-1010 eq 18)",
                _op("sum", _v(d.cl0), _op("product", _v(d.cl_alpha_per_rad), alpha)),
            )
        )
    if tables is not None and tables.drag is not None:
        knots, drag = resampled_table(tables.alpha_rad, np.asarray(tables.drag))
        out.append(_table_1d("aero/gffsim/CD", "C_D(alpha), the model file's table", knots, drag))
    else:
        out.append(
            _function(
                "aero/gffsim/CD",
                "C_D = C_D0 + C_L^2 / (pi e AR) (eq 17)",
                _op(
                    "sum",
                    _v(d.cd0),
                    _op(
                        "product",
                        _v(aircraft.induced_drag_factor),
                        _p("aero/gffsim/CL"),
                        _p("aero/gffsim/CL"),
                    ),
                ),
            )
        )
    damping = _op("product", _v(d.cm_q_per_rad), _p("aero/ci2vel"), _p("velocities/q-aero-rad_sec"))
    elevator = _op("product", _v(d.cm_delta_e_per_rad), _p("fcs/elevator-pos-rad"))
    if tables is not None and tables.pitching_moment_elevator is not None:
        assert tables.elevator_rad is not None  # the model file gives both or neither
        knots, moment = resampled_table(
            tables.alpha_rad, np.asarray(tables.pitching_moment_elevator, dtype=float)
        )
        out.append(
            _table_2d(
                "aero/gffsim/Cm-static",
                "C_m(alpha, delta_e), the model file's table (linear between elevator columns)",
                knots,
                tables.elevator_rad,
                moment,
            )
        )
        static = _p("aero/gffsim/Cm-static")
        description = "C_m = C_m(alpha, delta_e) + C_mq q c / (2 V) (table, eq 16)"
        out.append(_function("aero/gffsim/Cm", description, _op("sum", static, damping)))
    elif tables is not None and tables.pitching_moment is not None:
        knots, moment = resampled_table(tables.alpha_rad, np.asarray(tables.pitching_moment))
        out.append(
            _table_1d("aero/gffsim/Cm-alpha", "C_m(alpha), the model file's table", knots, moment)
        )
        description = "C_m = C_m(alpha) + C_md delta_e + C_mq q c / (2 V) (table, eqs 16, 19)"
        out.append(
            _function(
                "aero/gffsim/Cm",
                description,
                _op("sum", _p("aero/gffsim/Cm-alpha"), elevator, damping),
            )
        )
    else:
        description = "C_m = C_m0 + C_ma alpha + C_md delta_e + C_mq q c / (2 V) (eqs 16, 19)"
        out.append(
            _function(
                "aero/gffsim/Cm",
                description,
                _op(
                    "sum",
                    _v(d.cm0),
                    _op("product", _v(d.cm_alpha_per_rad), _p("aero/alpha-rad")),
                    elevator,
                    damping,
                ),
            )
        )
    return out


def _axis_force(name: str, coefficient: ET.Element, description: str) -> ET.Element:
    axis = _el("axis", name=name)
    axis.append(
        _function(
            f"aero/force/gffsim-{name.lower()}",
            description,
            _op("product", _p("aero/qbar-psf"), _p("metrics/Sw-sqft"), coefficient),
        )
    )
    return axis


def _aerodynamics(aircraft: Aircraft) -> ET.Element:
    lat = LATERAL_ESTIMATES
    aero = _el("aerodynamics")
    aero.append(ET.Comment(" wind axes for the forces, body axes for the moments (see docs) "))
    aero.extend(_coefficient_functions(aircraft))
    aero.append(_axis_force("DRAG", _p("aero/gffsim/CD"), "D = q S C_D (eq 17)"))
    aero.append(
        _axis_force(
            "SIDE",
            _op("product", _v(lat["CY_beta_per_rad"]), _p("aero/beta-rad")),
            "ESTIMATE (not from the paper): C_Y = C_Ybeta beta, zero in symmetric flight",
        )
    )
    aero.append(_axis_force("LIFT", _p("aero/gffsim/CL"), "L = q S C_L (eq 18)"))
    qsb = (_p("aero/qbar-psf"), _p("metrics/Sw-sqft"), _p("metrics/bw-ft"))
    roll = _el("axis", name="ROLL")
    roll.append(
        _function(
            "aero/moment/gffsim-roll",
            "ESTIMATES (not from the paper): C_l = C_lbeta beta + C_lp p b / (2 V) + C_lda da",
            _op(
                "product",
                *qsb,
                _op(
                    "sum",
                    _op("product", _v(lat["Cl_beta_per_rad"]), _p("aero/beta-rad")),
                    _op(
                        "product",
                        _v(lat["Cl_p_per_rad"]),
                        _p("aero/bi2vel"),
                        _p("velocities/p-aero-rad_sec"),
                    ),
                    _op("product", _v(lat["Cl_delta_a_per_rad"]), _p("fcs/left-aileron-pos-rad")),
                ),
            ),
        )
    )
    aero.append(roll)
    pitch = _el("axis", name="PITCH")
    pitch.append(
        _function(
            "aero/moment/gffsim-pitch",
            "M = q S c C_m about the centre of gravity (eq 19)",
            _op(
                "product",
                _p("aero/qbar-psf"),
                _p("metrics/Sw-sqft"),
                _p("metrics/cbarw-ft"),
                _p("aero/gffsim/Cm"),
            ),
        )
    )
    aero.append(pitch)
    yaw = _el("axis", name="YAW")
    yaw.append(
        _function(
            "aero/moment/gffsim-yaw",
            "ESTIMATES (not from the paper): C_n = C_nbeta beta + C_nr r b / (2 V) + C_ndr dr",
            _op(
                "product",
                *[_p(e.text or "") for e in qsb],
                _op(
                    "sum",
                    _op("product", _v(lat["Cn_beta_per_rad"]), _p("aero/beta-rad")),
                    _op(
                        "product",
                        _v(lat["Cn_r_per_rad"]),
                        _p("aero/bi2vel"),
                        _p("velocities/r-aero-rad_sec"),
                    ),
                    _op("product", _v(lat["Cn_delta_r_per_rad"]), _p("fcs/rudder-pos-rad")),
                ),
            ),
        )
    )
    aero.append(yaw)
    return aero


def rate_limited_lag_step(
    state: float, command: float, time_constant_s: float, rate_limit: float, step_s: float
) -> float:
    """Exact solution over one step of d(x)/dt = clip((u - x) / T, -R, R), u held.

    The formula the exported flight-control system evaluates each JSBSim step for the elevator
    servo (gffsim.actuators.servo_rate) and the engine spool (gffsim.propulsion.spool_rate, with
    T the spool-up or spool-down time constant by the sign of u - x). An error |u - x| above
    R T closes at the rate R until it is R T; from there it decays as e^(-t / T).

    Parameters
    ----------
    state
        x at the start of the step [units of x].
    command
        u over the step (already clipped to the limits) [units of x].
    time_constant_s
        T [s].
    rate_limit
        R [units of x per s].
    step_s
        The step [s].

    Returns
    -------
    float
        x at the end of the step.
    """
    error = command - state
    size, sign = abs(error), math.copysign(1.0, error)
    knee = rate_limit * time_constant_s
    if size <= knee:
        left = size * math.exp(-step_s / time_constant_s)
    elif size - rate_limit * step_s >= knee:
        left = size - rate_limit * step_s
    else:
        left = knee * math.exp(-(step_s - (size - knee) / rate_limit) / time_constant_s)
    return command - sign * left


def _lag_components(
    prefix: str,
    command: str,
    state: str,
    up_s: float,
    down_s: float,
    rate: float,
    at_rest: ET.Element,
) -> list[ET.Element]:
    """fcs components that step ``state`` to the exact solution of the rate-limited lag.

    Three components write ``<prefix>-error`` (u - x), ``<prefix>-tau-s`` (the time constant by
    the sign of the error) and the new state, in that order, each step
    (:func:`rate_limited_lag_step` in JSBSim functions). With time stopped (``simulation/dt``
    zero: ``run_ic()`` and JSBSim's trim) the state is ``at_rest`` instead, as JSBSim's own
    actuators pass their command through while it trims.
    """
    error_name, tau_name = f"{prefix}-error", f"{prefix}-tau-s"
    error = _el("fcs_function", name=error_name)
    _sub(error, "description", "the error u - x of the lag at the start of the step")
    error.append(_op("function", _op("difference", _p(command), _p(state))))
    tau = _el("fcs_function", name=tau_name)
    _sub(tau, "description", "time constant: rising, falling (by the sign of the error)")
    tau.append(
        _op(
            "function",
            _op("ifthen", _op("ge", _p(error_name), _v(0.0)), _v(up_s), _v(down_s)),
        )
    )
    size = _op("abs", _p(error_name))
    knee = _op("product", _v(rate), _p(tau_name))  # R T
    dt = _p("simulation/dt")
    lag_only = _op(
        "product",
        _op("abs", _p(error_name)),
        _op("exp", _op("quotient", _op("product", _v(-1.0), dt), _p(tau_name))),
    )
    rate_only = _op(
        "difference", _op("abs", _p(error_name)), _op("product", _v(rate), _p("simulation/dt"))
    )
    # time left after the rate-limited part: dt - (|e| - R T) / R
    after_knee = _op(
        "difference",
        _p("simulation/dt"),
        _op(
            "quotient",
            _op("difference", _op("abs", _p(error_name)), _op("product", _v(rate), _p(tau_name))),
            _v(rate),
        ),
    )
    both = _op(
        "product",
        _op("product", _v(rate), _p(tau_name)),
        _op(
            "exp",
            _op("quotient", _op("product", _v(-1.0), after_knee), _p(tau_name)),
        ),
    )
    left = _op(
        "ifthen",
        _op("le", size, knee),
        lag_only,
        _op(
            "ifthen",
            _op(
                "ge",
                _op(
                    "difference",
                    _op("abs", _p(error_name)),
                    _op("product", _v(rate), _p("simulation/dt")),
                ),
                _op("product", _v(rate), _p(tau_name)),
            ),
            rate_only,
            both,
        ),
    )
    step = _el("fcs_function", name=f"{prefix}-next")
    _sub(
        step,
        "description",
        "exact step of dx/dt = clip((u - x)/T, -R, R) with u held: x = u - sign(e) |e|(dt)",
    )
    stepped = _op("difference", _p(command), _op("product", _op("sign", _p(error_name)), left))
    step.append(
        _op(
            "function",
            _op("ifthen", _op("gt", _p("simulation/dt"), _v(0.0)), stepped, at_rest),
        )
    )
    _sub(step, "output", state)
    return [error, tau, step]


def _flight_control(aircraft: Aircraft, trim: TrimResult, throttle: float | None) -> ET.Element:
    fcs = _el("flight_control", name=f"gffsim {aircraft.name}")
    low, high = float(aircraft.elevator_min_rad), float(aircraft.elevator_max_rad)
    thrust_idle_lbf = float(aircraft.thrust_idle_N) / LBF_N
    thrust_max_lbf = float(aircraft.thrust_max_N) / LBF_N
    declared = [
        ("fcs/elevator-cmd-rad", 0.0, "elevator command increment [rad] (added to the stick)"),
        ("fcs/gffsim/elevator-trim-rad", trim.elevator_rad, "trim deflection of the export [rad]"),
        ("fcs/gffsim/elevator-rad", trim.elevator_rad, "servo position [rad] (starts at trim)"),
        ("fcs/gffsim/thrust-lbf", trim.thrust_N / LBF_N, "spool thrust [lbf] (starts at trim)"),
        (
            "fcs/gffsim/trim-throttle-norm",
            throttle if throttle is not None else 0.0,
            "throttle of the export's trim [-]: set fcs/throttle-cmd-norm to it",
        ),
        ("fcs/gffsim/throttle-moved", 0.0, "1 once fcs/throttle-cmd-norm has left 0"),
    ]
    for name, value, _ in declared:
        fcs.append(ET.Comment(f" {name}: {_} "))
        _sub(fcs, "property", name, value=_num(value))

    pitch = _sub(fcs, "channel", name="Pitch")
    stick = _sub(pitch, "summer", name="fcs/gffsim/pitch-norm")
    _sub(stick, "description", "stick plus trim wheel [-]")
    _sub(stick, "input", "fcs/elevator-cmd-norm")
    _sub(stick, "input", "fcs/pitch-trim-cmd-norm")
    clip = _sub(stick, "clipto")
    _sub(clip, "min", "-1")
    _sub(clip, "max", "1")
    scale = _sub(pitch, "aerosurface_scale", name="fcs/gffsim/elevator-stick-rad")
    _sub(scale, "description", "-1 to +1 onto the elevator limits (0 stays 0)")
    _sub(scale, "input", "fcs/gffsim/pitch-norm")
    span = _sub(scale, "range")
    _sub(span, "min", _num(low))
    _sub(span, "max", _num(high))
    command = _sub(pitch, "summer", name="fcs/gffsim/elevator-command-rad")
    _sub(command, "description", "trim + stick + fcs/elevator-cmd-rad, within the limits [rad]")
    _sub(command, "input", "fcs/gffsim/elevator-trim-rad")
    _sub(command, "input", "fcs/gffsim/elevator-stick-rad")
    _sub(command, "input", "fcs/elevator-cmd-rad")
    clip = _sub(command, "clipto")
    _sub(clip, "min", _num(low))
    _sub(clip, "max", _num(high))
    servo = aircraft.actuator
    if servo is not None:
        pitch.extend(
            _lag_components(
                "fcs/gffsim/servo",
                "fcs/gffsim/elevator-command-rad",
                "fcs/gffsim/elevator-rad",
                servo.time_constant_s,
                servo.time_constant_s,
                servo.rate_limit_radps,
                at_rest=_p("fcs/gffsim/elevator-command-rad"),
            )
        )
        source = "fcs/gffsim/elevator-rad"
    else:
        source = "fcs/gffsim/elevator-command-rad"
    position = _sub(pitch, "pure_gain", name="fcs/gffsim/elevator-position")
    _sub(position, "description", "the surface: read by the aerodynamics and FlightGear")
    _sub(position, "input", source)
    _sub(position, "gain", "1")
    _sub(position, "output", "fcs/elevator-pos-rad")
    normalised = _sub(pitch, "fcs_function", name="fcs/gffsim/elevator-position-norm")
    _sub(normalised, "description", "the surface over its limit, -1 to +1 (for displays)")
    normalised.append(
        _op(
            "function",
            _op(
                "ifthen",
                _op("ge", _p("fcs/elevator-pos-rad"), _v(0.0)),
                _op("quotient", _p("fcs/elevator-pos-rad"), _v(high)),
                _op("quotient", _p("fcs/elevator-pos-rad"), _v(-low)),
            ),
        )
    )
    _sub(normalised, "output", "fcs/elevator-pos-norm")

    engine = _sub(fcs, "channel", name="Throttle")
    moved = _sub(engine, "fcs_function", name="fcs/gffsim/throttle-latch")
    _sub(moved, "description", "latches 1 the first time the throttle is away from 0")
    moved.append(
        _op(
            "function",
            _op(
                "max",
                _p("fcs/gffsim/throttle-moved"),
                _op("ifthen", _op("nq", _p("fcs/throttle-cmd-norm"), _v(0.0)), _v(1.0), _v(0.0)),
            ),
        )
    )
    _sub(moved, "output", "fcs/gffsim/throttle-moved")
    lever = _sub(engine, "fcs_function", name="fcs/gffsim/thrust-command-lbf")
    _sub(lever, "description", "T_cmd = T_idle + clip(throttle, 0, 1) (T_max - T_idle) [lbf]")
    lever.append(
        _op(
            "function",
            _op(
                "sum",
                _v(thrust_idle_lbf),
                _op(
                    "product",
                    _v(thrust_max_lbf - thrust_idle_lbf),
                    _op("min", _v(1.0), _op("max", _v(0.0), _p("fcs/throttle-cmd-norm"))),
                ),
            ),
        )
    )
    spool = aircraft.engine
    if spool is not None:
        engine.extend(
            _lag_components(
                "fcs/gffsim/spool",
                "fcs/gffsim/thrust-command-lbf",
                "fcs/gffsim/thrust-lbf",
                spool.spool_up_time_constant_s,
                spool.spool_down_time_constant_s,
                spool.thrust_rate_limit_Nps / LBF_N,
                # at rest: the commanded thrust once a throttle is set; before that (the lever
                # at 0, as JSBSim loads it) the initial trim thrust
                # at rest: the commanded thrust, as JSBSim's actuators do while it trims; but
                # the initial trim thrust until a throttle has ever been set (JSBSim loads the
                # lever at 0, and after load_ic and run_ic the engine runs at the trim thrust)
                at_rest=_op(
                    "ifthen",
                    _op("gt", _p("fcs/gffsim/throttle-moved"), _v(0.0)),
                    _p("fcs/gffsim/thrust-command-lbf"),
                    _p("fcs/gffsim/thrust-lbf"),
                ),
            )
        )
    else:
        copy = _sub(engine, "pure_gain", name="fcs/gffsim/thrust-direct")
        _sub(copy, "description", "no [engine] table: thrust as commanded")
        _sub(copy, "input", "fcs/gffsim/thrust-command-lbf")
        _sub(copy, "gain", "1")
        _sub(copy, "output", "fcs/gffsim/thrust-lbf")
    to_engine = _sub(engine, "pure_gain", name="fcs/gffsim/engine-input")
    _sub(to_engine, "description", "the electric engine's input: spool thrust / T_max [-]")
    _sub(to_engine, "input", "fcs/gffsim/thrust-lbf")
    _sub(to_engine, "gain", _num(1.0 / thrust_max_lbf))
    _sub(to_engine, "output", "fcs/throttle-pos-norm")

    lat = LATERAL_ESTIMATES
    lateral = _sub(fcs, "channel", name="Roll and yaw (ESTIMATES)")
    for what, command_name, output, limit in (
        ("aileron", "fcs/aileron-cmd-norm", "fcs/left-aileron-pos-rad", lat["aileron_max_rad"]),
        ("rudder", "fcs/rudder-cmd-norm", "fcs/rudder-pos-rad", lat["rudder_max_rad"]),
    ):
        surface = _sub(lateral, "aerosurface_scale", name=f"fcs/gffsim/{what}-rad")
        _sub(surface, "input", command_name)
        span = _sub(surface, "range")
        _sub(span, "min", _num(-limit))
        _sub(span, "max", _num(limit))
        _sub(surface, "output", output)
    return fcs


def ground_reactions(aircraft: Aircraft) -> ET.Element:
    """Three gear contacts (ESTIMATES): mains just behind the centre of gravity, a nose wheel.

    The centre of gravity sits a tenth of the span above the ground; the mains carry 90 % of
    the weight at a static compression of 2 % of that height, critically damped at 0.5 of
    critical. JSBSim refuses a model without ground reactions.

    Parameters
    ----------
    aircraft
        The aircraft (span, chord, mass).

    Returns
    -------
    xml.etree.ElementTree.Element
        ``<ground_reactions>``.
    """
    height_m = 0.1 * float(aircraft.span_m)
    weight_N = float(aircraft.mass_kg) * GRAVITY_MPS2
    chord_m = float(aircraft.mean_chord_m)
    gear = _el("ground_reactions")
    gear.append(ET.Comment(" ESTIMATES (the paper gives no landing gear) "))
    for name, x_m, y_m, share, steer in (
        ("NOSE", -1.0 * chord_m, 0.0, 0.10, 10.0),
        ("LEFT_MAIN", 0.15 * chord_m, -0.15 * float(aircraft.span_m), 0.45, 0.0),
        ("RIGHT_MAIN", 0.15 * chord_m, 0.15 * float(aircraft.span_m), 0.45, 0.0),
    ):
        stiffness_Npm = share * weight_N / (0.02 * height_m)
        damping_Nspm = 2 * 0.5 * math.sqrt(stiffness_Npm * share * float(aircraft.mass_kg))
        contact = _sub(gear, "contact", type="BOGEY", name=name)
        _location(contact, None, x_m, y_m, -height_m)
        _sub(contact, "static_friction", "0.8")
        _sub(contact, "dynamic_friction", "0.5")
        _sub(contact, "rolling_friction", "0.02")
        _sub(contact, "spring_coeff", _num(stiffness_Npm / LBF_N * FT_M), unit="LBS/FT")
        _sub(contact, "damping_coeff", _num(damping_Nspm / LBF_N * FT_M), unit="LBS/FT/SEC")
        _sub(contact, "max_steer", _num(steer), unit="DEG")
        _sub(contact, "brake_group", "NONE" if steer else ("LEFT" if y_m < 0 else "RIGHT"))
        _sub(contact, "retractable", "0")
    return gear


def _planet(trim: TrimResult) -> ET.Element:
    """The flat, still planet: a 10^10 m sphere with gravity g0 at the trim altitude."""
    radius_ft = FLAT_PLANET_RADIUS_M / FT_M
    # GM = g0 (R + h)^2 so that GM / r^2 = g0 at the trim altitude
    gm_ft3ps2 = (GRAVITY_MPS2 / FT_M) * (radius_ft + trim.altitude_m / FT_M) ** 2
    planet = _el("planet", name="gffsim flat Earth")
    _sub(planet, "equatorial_radius", _num(radius_ft), unit="FT")
    _sub(planet, "polar_radius", _num(radius_ft), unit="FT")
    _sub(planet, "rotation_rate", "0.0", unit="RAD/SEC")
    _sub(planet, "GM", _num(gm_ft3ps2), unit="FT3/SEC2")
    _sub(planet, "J2", "0.0")
    return planet


def aircraft_xml(
    aircraft: Aircraft,
    trim: TrimResult,
    *,
    name: str,
    planet: str = "earth",
) -> str:
    """The JSBSim ``fdm_config`` of the aircraft, trimmed as ``trim`` (see the module docs).

    Parameters
    ----------
    aircraft
        The aircraft (one, not a batch).
    trim
        The gffsim trim whose elevator and thrust the servo, the spool and the elevator bias
        start at.
    name
        The JSBSim model name.
    planet
        ``"earth"`` (JSBSim's rotating WGS84 Earth) or ``"flat"`` (gffsim's flat Earth, for
        cross-checks).

    Returns
    -------
    str
        The XML text.
    """
    if planet not in PLANETS:
        raise InputError(f"export: planet {shown(planet)!r} is not one of {', '.join(PLANETS)}")
    throttle = _trim_throttle(aircraft, trim)
    root = _el("fdm_config", name=name, version="2.0", release="BETA")
    header = _sub(root, "fileheader")
    _sub(header, "author", "gffsim export jsbsim")
    _sub(
        header,
        "description",
        f"{aircraft.name}: longitudinal model of COB-2021-1010 eqs 9-19, trimmed at "
        f"{trim.airspeed_mps:g} m/s and {trim.altitude_m:g} m",
    )
    _sub(
        header,
        "note",
        "Lateral-directional terms, inertias I_xx and I_zz and the landing "
        "gear are ESTIMATES (the paper gives none); see gffsim's docs/export.md.",
    )
    if planet == "flat":
        root.append(_planet(trim))
    metrics = _sub(root, "metrics")
    _sub(metrics, "wingarea", _num(float(aircraft.wing_area_m2) / FT_M**2), unit="FT2")
    _sub(metrics, "wingspan", _num(float(aircraft.span_m) / FT_M), unit="FT")
    _sub(metrics, "chord", _num(float(aircraft.mean_chord_m) / FT_M), unit="FT")
    for tag in ("htailarea", "htailarm", "vtailarea", "vtailarm"):
        _sub(metrics, tag, "0", unit="FT2" if tag.endswith("area") else "FT")
    for point in ("AERORP", "EYEPOINT", "VRP"):
        _location(metrics, point, 0.0, 0.0, 0.0)

    mass = _sub(root, "mass_balance")
    iyy = float(aircraft.inertia_yy_kgm2) / SLUG_FT2_KGM2
    lat = LATERAL_ESTIMATES
    for tag, value in (
        ("ixx", lat["roll_inertia_fraction"] * iyy),
        ("iyy", iyy),
        ("izz", lat["yaw_inertia_fraction"] * iyy),
        ("ixy", 0.0),
        ("ixz", 0.0),
        ("iyz", 0.0),
    ):
        _sub(mass, tag, _num(value), unit="SLUG*FT2")
    weight_lbf = float(aircraft.mass_kg) / SLUG_KG * JSBSIM_SLUG_TO_LB
    _sub(mass, "emptywt", _num(weight_lbf), unit="LBS")
    _location(mass, "CG", 0.0, 0.0, 0.0)

    root.append(ground_reactions(aircraft))

    propulsion = _sub(root, "propulsion")
    engine = _sub(propulsion, "engine", file=f"{name}_engine")
    thruster = _sub(engine, "thruster", file="direct")
    _location(thruster, None, 0.0, 0.0, 0.0 - float(aircraft.thrust_offset_z_m))  # z up, Z_E down
    orient = _sub(thruster, "orient", unit="DEG")
    for axis in ("roll", "pitch", "yaw"):
        _sub(orient, axis, "0")

    root.append(_flight_control(aircraft, trim, throttle))
    root.append(_aerodynamics(aircraft))
    ET.indent(root, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def engine_xml(aircraft: Aircraft, *, name: str) -> str:
    """The engine file: an electric engine whose output is proportional to its input.

    Its power P is chosen so that the direct thruster's thrust, P u / 745.7 W * 550 ft lbf/s
    (FGElectric), is T_max u lbf: the input u = ``fcs/throttle-pos-norm`` is the spool thrust
    over T_max, written by the flight-control system.

    Parameters
    ----------
    aircraft
        The aircraft (its maximum thrust and engine name).
    name
        The JSBSim model name.

    Returns
    -------
    str
        The XML text.
    """
    thrust_max_lbf = float(aircraft.thrust_max_N) / LBF_N
    power_W = thrust_max_lbf / JSBSIM_HP_FTLBFPS * JSBSIM_HP_W
    label = aircraft.engine.name if aircraft.engine is not None else "thrust"
    root = _el("electric_engine", name=f"{name} {label}")
    root.append(
        ET.Comment(
            f" gffsim's spool of {label} runs in the flight-control system; this engine only "
            f"turns fcs/throttle-pos-norm (spool thrust / T_max) into thrust: "
            f"P = T_max {thrust_max_lbf!r} lbf x 745.7 W / 550 ft lbf/s "
        )
    )
    _sub(root, "power", _num(power_W), unit="WATTS")
    ET.indent(root, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


_DIRECT_XML = """<?xml version="1.0"?>
<!-- thrust straight from the engine (JSBSim's direct thruster) -->
<direct name="direct">
</direct>
"""


def reset_xml(trim: TrimResult, *, site: Site = DEFAULT_SITE) -> str:
    """``reset00.xml``: the gffsim trim as JSBSim initial conditions (body velocities, attitude).

    Parameters
    ----------
    trim
        The trim: airspeed, alpha, theta and altitude above sea level (still air).
    site
        Latitude, longitude, heading and ground elevation.

    Returns
    -------
    str
        The XML text (JSBSim's initialization format 1).
    """
    root = _el("initialize", name="reset00")
    root.append(
        ET.Comment(
            f" gffsim trim: {trim.airspeed_mps!r} m/s, {trim.altitude_m!r} m, alpha "
            f"{trim.alpha_rad!r} rad, elevator {trim.elevator_rad!r} rad, thrust "
            f"{trim.thrust_N!r} N "
        )
    )
    _sub(root, "latitude", _num(site.latitude_deg), unit="DEG", type="geodetic")
    _sub(root, "longitude", _num(site.longitude_deg), unit="DEG")
    _sub(root, "elevation", _num(site.ground_elevation_m / FT_M), unit="FT")
    _sub(root, "altitudeMSL", _num(trim.altitude_m / FT_M), unit="FT")
    _sub(root, "phi", "0.0", unit="RAD")
    _sub(root, "theta", _num(trim.theta_rad), unit="RAD")
    _sub(root, "psi", _num(math.radians(site.heading_deg)), unit="RAD")
    speed_fps = trim.airspeed_mps / FT_M
    _sub(root, "ubody", _num(speed_fps * math.cos(trim.alpha_rad)), unit="FT/SEC")
    _sub(root, "vbody", "0.0", unit="FT/SEC")
    _sub(root, "wbody", _num(speed_fps * math.sin(trim.alpha_rad)), unit="FT/SEC")
    _sub(root, "running", "-1")
    ET.indent(root, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _trim_throttle(aircraft: Aircraft, trim: TrimResult) -> float | None:
    if aircraft.engine is None:
        idle, most = float(aircraft.thrust_idle_N), float(aircraft.thrust_max_N)
        if not idle <= trim.thrust_N <= most or idle >= most:
            raise InputError(
                f"export: the trim thrust {trim.thrust_N:.1f} N is outside the aircraft's "
                f"{idle:g} to {most:g} N"
            )
        return (trim.thrust_N - idle) / (most - idle)
    return aircraft.throttle_for_thrust(trim.thrust_N)


def export_jsbsim(
    aircraft: Aircraft,
    trim: TrimResult,
    *,
    name: str | None = None,
    planet: str = "earth",
    site: Site = DEFAULT_SITE,
) -> JSBSimExport:
    """Every file of the JSBSim export, by path under the JSBSim root folder.

    Parameters
    ----------
    aircraft
        The aircraft.
    trim
        Its gffsim trim (``gffsim.trim``), held by ``reset00.xml`` and the initial values.
    name
        JSBSim model name; None for the aircraft's name.
    planet
        ``"earth"`` (the default, JSBSim's Earth) or ``"flat"`` (gffsim's flat Earth).
    site
        Where ``reset00.xml`` puts the aircraft.

    Returns
    -------
    JSBSimExport
    """
    if name is None and not _NAME.match(str(aircraft.name)):
        raise InputError(
            f"aircraft name {shown(str(aircraft.name))!r} is not a JSBSim model name (letters, "
            "digits, '_', '-' and '.'): give --name"
        )
    model = check_model_name(name if name is not None else str(aircraft.name))
    folder = f"aircraft/{model}"
    files = {
        f"{folder}/{model}.xml": aircraft_xml(aircraft, trim, name=model, planet=planet),
        f"{folder}/reset00.xml": reset_xml(trim, site=site),
        f"{folder}/Engines/{model}_engine.xml": engine_xml(aircraft, name=model),
        f"{folder}/Engines/direct.xml": _DIRECT_XML,
        f"{folder}/{model}-set.xml": set_xml(aircraft, trim, name=model),
    }
    return JSBSimExport(
        name=model, files=files, trim=trim, trim_throttle=_trim_throttle(aircraft, trim)
    )
