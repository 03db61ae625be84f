"""The gffsim aircraft flown by JSBSim 1.3, as an independent check of the physics and a baseline.

Run on demand (never in CI timing assertions):

    python benchmarks/jsbsim_model.py [--step-s 0.001] [--integrators ab4|default]
                                      [--timing split|lead|late]

It writes a JSBSim aircraft file (to a temporary folder, at run time) whose longitudinal model is
gffsim's, COB-2021-1010 eqs 9-19:

- C_L = C_L0 + C_La alpha and C_D = C_D0 + C_L^2 / (pi e AR) in wind axes (eqs 17-18),
- C_m = C_m0 + C_ma alpha + C_md delta_e + C_mq q c / (2 V) (eqs 16 and 19),
- mass, I_yy, S, c and b of the aircraft, the aerodynamic reference point at the centre of gravity,
- thrust along body x through the centre of gravity's vertical offset Z_E (an external force, so
  no JSBSim engine model comes in), the elevator as a property set directly (no servo), as
  ``gffsim.simulate`` flies the rigid aircraft without a flight-test setup.

JSBSim flies a full six-degree-of-freedom model. The lateral terms (side force, roll and yaw
damping, weathercock stability) are there only to keep the wings level; they are all zero in
symmetric flight, which the run starts in and never leaves. I_xx and I_zz are estimates (the paper
gives none) and play no part in symmetric flight.

gffsim's equations are flat-Earth with constant gravity g0 = 9.80665 m/s^2 and no Earth rotation.
JSBSim's Earth is a rotating WGS84 ellipsoid with J2 gravity; the aircraft file therefore defines
its own planet: a sphere of 10^10 m radius that does not rotate, with GM = g0 (R + h_trim)^2, so
gravity at the trim altitude is g0 and the curvature terms (V^2 / R, 2 h / R) are below 1e-9 of g.
(At 10^9 m the curvature leaves 7e-8 rad in alpha after 20 s; at 10^11 m the double-precision
position, 2e-5 m, leaves 1e-7 rad.)
Both use the U.S. Standard Atmosphere 1976 at geometric altitude; JSBSim's rounded constants
(2116.228 psf, 28.9645 g/mol) put its density 8e-6 above gffsim's, so its sea-level pressure is
set to give gffsim's density at the start altitude (3e-8 apart 100 m away). The curvature of the
big sphere still turns the local vertical by distance / R: 8e-8 rad over the 800 m of the flight,
which shows in theta (not in alpha, measured from the velocity).

The script trims with gffsim (``gffsim.trim``), starts JSBSim from the same state and inputs
(JSBSim's accelerations there are below 1e-13 m/s^2), flies the 20 s elevator doublet (+1 deg
from 1 s, half-period 0.5 s) at a fixed step and prints the largest difference in alpha from
``gffsim.simulate`` at rtol 1e-12.

Measured here at 1 ms (JSBSim 1.3.3), max |alpha_JSBSim - alpha_gffsim| over the 20 s:

====================  ===========  ==========  ==========
integrators           inputs late  lead        split
====================  ===========  ==========  ==========
default (Euler, AB2)  2.2e-4 rad   7.7e-5 rad  1.5e-4 rad
ab4 (AB4, AB3)        7.6e-5 rad   7.6e-5 rad  1.3e-7 rad
====================  ===========  ==========  ==========

The differences are JSBSim's integration, not the models: they halve with the step, or quarter
for ab4/split (at 0.5 ms: 3.8e-5 rad for default/lead, 3.2e-8 rad for ab4/split); after 5 s,
away from the doublet's steps, ab4/split leaves 7e-9 rad at either step.

JSBSim's default integrators are first order for the rotational rates (rectangular Euler) and
second order for the translational rates (Adams-Bashforth 2); ``ab4`` selects Adams-Bashforth 4
for the rates and 3 for the positions and attitude. An input set before a
JSBSim frame acts one step late (``late``); set one step early (``lead``) it is on time for
Euler, but an Adams-Bashforth integrator treats a step of the input as if it came half a step
early; ``split`` (the mean of the two) puts it on time, to first order, for every Adams-Bashforth
order (:func:`frame_inputs`).
"""

from __future__ import annotations

import argparse
import math
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

import gffsim
from gffsim.aircraft.model import Aircraft
from gffsim.atmosphere import (
    GAS_CONSTANT_JPKGK,
    GRAVITY_MPS2,
    SEA_LEVEL_PRESSURE_PA,
    density_kgpm3,
)
from gffsim.inputs import PiecewiseConstant
from gffsim.trim import TrimResult

# exact unit conversions (international foot and pound; the slug is lbf s^2/ft)
FT_M = 0.3048
LBM_KG = 0.45359237
SLUG_KG = LBM_KG * GRAVITY_MPS2 / FT_M  # 14.5939029372 kg
LBF_N = LBM_KG * GRAVITY_MPS2  # 4.4482216152605 N
PSF_PA = LBF_N / FT_M**2  # 47.880258980 Pa
# JSBSim's gas constants (FGAtmosphere.h): R* [J/(mol K)] and the molar mass of air [kg/mol]
JSBSIM_RSTAR = 8.31432
JSBSIM_AIR_MOLAR_MASS = 28.9645e-3
# JSBSim turns an empty weight in lbs into a mass in slugs with this constant (FGJSBBase.h)
JSBSIM_SLUG_TO_LB = 32.174049

PLANET_RADIUS_M = 1.0e10  # flat enough (curvature below 1e-8 rad in alpha), yet 2e-6 m resolution
MODEL_NAME = "gffsim_longitudinal"

# JSBSim integrator codes (FGPropagate::eIntegrateType)
RECT_EULER, ADAMS_BASHFORTH_2, ADAMS_BASHFORTH_3, ADAMS_BASHFORTH_4 = 1, 3, 4, 5
INTEGRATORS = {
    # rate/rotational, rate/translational, position/rotational, position/translational
    "default": (RECT_EULER, ADAMS_BASHFORTH_2, RECT_EULER, ADAMS_BASHFORTH_3),
    "ab4": (ADAMS_BASHFORTH_4, ADAMS_BASHFORTH_4, ADAMS_BASHFORTH_3, ADAMS_BASHFORTH_3),
}

ELEVATOR_PROPERTY = "fcs/gffsim-elevator-rad"
THRUST_PROPERTY = "propulsion/gffsim-thrust-lbs"


def aircraft_xml(aircraft: Aircraft, *, trim_altitude_m: float) -> str:
    """JSBSim aircraft file (XML text) with the longitudinal model of ``aircraft``.

    Parameters
    ----------
    aircraft
        One gffsim aircraft (float fields).
    trim_altitude_m
        Altitude at which the planet's gravity equals g0 [m].

    Returns
    -------
    str
        The ``fdm_config`` document, all values in JSBSim's base units (ft, lbs, slug ft^2).
    """
    d = aircraft.aero
    k = aircraft.induced_drag_factor  # 1 / (pi e AR), eq 17
    area_ft2 = aircraft.wing_area_m2 / FT_M**2
    chord_ft = aircraft.mean_chord_m / FT_M
    span_ft = aircraft.span_m / FT_M
    weight_lbs = aircraft.mass_kg / SLUG_KG * JSBSIM_SLUG_TO_LB  # JSBSim: mass = weight / 32.174049
    slug_ft2 = SLUG_KG * FT_M**2
    iyy = aircraft.inertia_yy_kgm2 / slug_ft2
    # estimates (the paper gives none): roll and yaw inertia of the same order as pitch
    ixx, izz = iyy, 2.0 * iyy
    radius_ft = PLANET_RADIUS_M / FT_M
    gm_ft3ps2 = (GRAVITY_MPS2 / FT_M) * (radius_ft + trim_altitude_m / FT_M) ** 2
    thrust_z_in = -aircraft.thrust_offset_z_m / FT_M * 12.0  # structural z is up, Z_E is down
    return f"""<?xml version="1.0"?>
<fdm_config name="{MODEL_NAME}" version="2.0" release="ALPHA">
  <fileheader>
    <author>gffsim benchmarks/jsbsim_model.py</author>
    <description>{aircraft.name}: longitudinal model of COB-2021-1010 eqs 9-19</description>
  </fileheader>
  <planet name="flat, still">
    <equatorial_radius unit="FT">{radius_ft!r}</equatorial_radius>
    <polar_radius unit="FT">{radius_ft!r}</polar_radius>
    <rotation_rate unit="RAD/SEC">0.0</rotation_rate>
    <GM unit="FT3/SEC2">{gm_ft3ps2!r}</GM>
    <J2>0.0</J2>
  </planet>
  <metrics>
    <wingarea unit="FT2">{area_ft2!r}</wingarea>
    <wingspan unit="FT">{span_ft!r}</wingspan>
    <chord unit="FT">{chord_ft!r}</chord>
    <htailarea unit="FT2">0</htailarea>
    <htailarm unit="FT">0</htailarm>
    <vtailarea unit="FT2">0</vtailarea>
    <vtailarm unit="FT">0</vtailarm>
    <location name="AERORP" unit="IN"><x>0</x><y>0</y><z>0</z></location>
    <location name="EYEPOINT" unit="IN"><x>0</x><y>0</y><z>0</z></location>
    <location name="VRP" unit="IN"><x>0</x><y>0</y><z>0</z></location>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2">{ixx!r}</ixx>
    <iyy unit="SLUG*FT2">{iyy!r}</iyy>
    <izz unit="SLUG*FT2">{izz!r}</izz>
    <ixy unit="SLUG*FT2">0</ixy>
    <ixz unit="SLUG*FT2">0</ixz>
    <iyz unit="SLUG*FT2">0</iyz>
    <emptywt unit="LBS">{weight_lbs!r}</emptywt>
    <location name="CG" unit="IN"><x>0</x><y>0</y><z>0</z></location>
  </mass_balance>
  <ground_reactions>
    <contact type="STRUCTURE" name="BELLY">
      <location unit="IN"><x>0</x><y>0</y><z>-10</z></location>
      <static_friction>0.8</static_friction>
      <dynamic_friction>0.5</dynamic_friction>
      <spring_coeff unit="LBS/FT">500</spring_coeff>
      <damping_coeff unit="LBS/FT/SEC">50</damping_coeff>
    </contact>
  </ground_reactions>
  <external_reactions>
    <property value="0">{THRUST_PROPERTY}</property>
    <force name="thrust" frame="BODY">
      <function><property>{THRUST_PROPERTY}</property></function>
      <location unit="IN"><x>0</x><y>0</y><z>{thrust_z_in!r}</z></location>
      <direction><x>1</x><y>0</y><z>0</z></direction>
    </force>
  </external_reactions>
  <flight_control name="direct">
    <property value="0">{ELEVATOR_PROPERTY}</property>
  </flight_control>
  <aerodynamics>
    <function name="aero/gffsim-CL">
      <description>C_L = C_L0 + C_La alpha (COB-2021-1010 eq 18)</description>
      <sum>
        <value>{d.cl0!r}</value>
        <product><value>{d.cl_alpha_per_rad!r}</value><property>aero/alpha-rad</property></product>
      </sum>
    </function>
    <axis name="LIFT">
      <function name="aero/force/gffsim-lift">
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/gffsim-CL</property>
        </product>
      </function>
    </axis>
    <axis name="DRAG">
      <function name="aero/force/gffsim-drag">
        <description>C_D = C_D0 + C_L^2 / (pi e AR) (eq 17)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum>
            <value>{d.cd0!r}</value>
            <product>
              <value>{k!r}</value>
              <property>aero/gffsim-CL</property>
              <property>aero/gffsim-CL</property>
            </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="SIDE">
      <function name="aero/force/gffsim-side">
        <description>keeps the wings level: C_Y = -1 beta (zero in symmetric flight)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <value>-1.0</value>
          <property>aero/beta-rad</property>
        </product>
      </function>
    </axis>
    <axis name="ROLL">
      <function name="aero/moment/gffsim-roll-damping">
        <description>keeps the wings level: C_lp = -0.5 (zero in symmetric flight)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value>-0.5</value>
        </product>
      </function>
    </axis>
    <axis name="PITCH">
      <function name="aero/moment/gffsim-pitch">
        <description>C_m = C_m0 + C_ma alpha + C_md de + C_mq q c / (2 V), eqs 16, 19</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <sum>
            <value>{d.cm0!r}</value>
            <product><value>{d.cm_alpha_per_rad!r}</value><property>aero/alpha-rad</property></product>
            <product>
              <value>{d.cm_delta_e_per_rad!r}</value><property>{ELEVATOR_PROPERTY}</property>
            </product>
            <product>
              <value>{d.cm_q_per_rad!r}</value>
              <property>aero/ci2vel</property>
              <property>velocities/q-aero-rad_sec</property>
            </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="YAW">
      <function name="aero/moment/gffsim-yaw">
        <description>wings level: C_nbeta 0.1, C_nr -0.3 (zero in symmetric flight)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <sum>
            <product><value>0.1</value><property>aero/beta-rad</property></product>
            <product>
              <value>-0.3</value>
              <property>aero/bi2vel</property>
              <property>velocities/r-aero-rad_sec</property>
            </product>
          </sum>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
"""


@contextmanager
def jsbsim_folder(aircraft: Aircraft, *, trim_altitude_m: float) -> Iterator[Path]:
    """A temporary JSBSim root folder holding the aircraft file; removed on exit.

    Parameters
    ----------
    aircraft
        The gffsim aircraft.
    trim_altitude_m
        Altitude at which the planet's gravity is g0 [m].

    Yields
    ------
    pathlib.Path
        The root folder (``aircraft/<MODEL_NAME>/<MODEL_NAME>.xml`` inside).
    """
    with tempfile.TemporaryDirectory(prefix="gffsim-jsbsim-") as folder:
        root = Path(folder)
        model = root / "aircraft" / MODEL_NAME
        model.mkdir(parents=True)
        (root / "engine").mkdir()
        (root / "systems").mkdir()
        xml = aircraft_xml(aircraft, trim_altitude_m=trim_altitude_m)
        (model / f"{MODEL_NAME}.xml").write_text(xml, encoding="utf-8")
        yield root


@dataclass(frozen=True)
class JSBSimRun:
    """Alpha history of one JSBSim flight.

    Attributes
    ----------
    time_s
        Sample times [s].
    alpha_rad
        Angle of attack at those times [rad].
    airspeed_mps, theta_rad, altitude_m
        True airspeed [m/s], pitch attitude [rad] and altitude [m] at those times.
    start_derivatives
        JSBSim's udot [ft/s^2], wdot [ft/s^2] and qdot [rad/s^2] at the start (the trim residual
        in JSBSim's model).
    """

    time_s: NDArray[np.float64]
    alpha_rad: NDArray[np.float64]
    airspeed_mps: NDArray[np.float64]
    theta_rad: NDArray[np.float64]
    altitude_m: NDArray[np.float64]
    start_derivatives: tuple[float, float, float]


class JSBSimAircraft:
    """A JSBSim executive loaded with the gffsim aircraft, ready to fly from a gffsim trim.

    Parameters
    ----------
    root
        Folder made by :func:`jsbsim_folder`.
    step_s
        Fixed JSBSim step [s].
    integrators
        ``"ab4"`` or ``"default"`` (JSBSim's; see the module documentation).
    timing
        How an input is set before JSBSim's frames: ``"split"``, ``"lead"`` or ``"late"``
        (:func:`frame_inputs`).
    """

    def __init__(
        self,
        root: Path,
        *,
        step_s: float = 1e-3,
        integrators: str = "ab4",
        timing: str = "split",
    ) -> None:
        import jsbsim

        jsbsim.FGJSBBase().debug_lvl = 0  # no start-up banner or model echo
        self.fdm = jsbsim.FGFDMExec(str(root), None)
        self.fdm.set_debug_level(0)
        if not self.fdm.load_model(MODEL_NAME):
            raise RuntimeError(f"JSBSim could not load {root / 'aircraft' / MODEL_NAME}")
        self.fdm.set_dt(step_s)
        # JSBSim's US 1976 atmosphere has a sea-level pressure of 2116.228 psf (101,325.5 Pa) and
        # a molar mass of air of 28.9645 g/mol (USSA 1976: 101,325 Pa and 28.9644): its density
        # is 8e-6 above gffsim's. Temperatures agree (518.67 R = 288.15 K), so scaling the
        # sea-level pressure by R_JSBSim / R_USSA76 makes p / (R T) agree to 3e-8 at 100 m (the
        # lapse exponent g0 / (R L) keeps JSBSim's R); :meth:`start` then matches the density
        # at the start altitude exactly (JSBSim's pressure is proportional to the sea-level one).
        jsbsim_gas_constant = JSBSIM_RSTAR / JSBSIM_AIR_MOLAR_MASS
        self.fdm["atmosphere/P-sl-psf"] = (
            SEA_LEVEL_PRESSURE_PA * jsbsim_gas_constant / GAS_CONSTANT_JPKGK / PSF_PA
        )
        self.step_s = step_s
        self.integrators = INTEGRATORS[integrators]
        self.timing = timing

    def start(self, trim: TrimResult) -> None:
        """Set the initial conditions to a gffsim trim (state and inputs) and initialise.

        Parameters
        ----------
        trim
            The gffsim trim: airspeed, alpha, theta, q, altitude, elevator and thrust.
        """
        fdm = self.fdm
        x, u = trim.state, trim.inputs
        fdm["simulation/gravity-model"] = 0  # GM / r^2 (the planet has J2 = 0 anyway)
        fdm["ic/lat-geod-deg"] = 0.0
        fdm["ic/long-gc-deg"] = 0.0
        fdm["ic/psi-true-rad"] = 0.0
        fdm["ic/phi-rad"] = 0.0
        fdm["ic/beta-rad"] = 0.0
        fdm["ic/h-sl-ft"] = float(x[gffsim.State.ALTITUDE]) / FT_M
        fdm["ic/vt-fps"] = float(x[gffsim.State.AIRSPEED]) / FT_M
        fdm["ic/alpha-rad"] = float(x[gffsim.State.ALPHA])
        fdm["ic/theta-rad"] = float(x[gffsim.State.THETA])
        fdm["ic/q-rad_sec"] = float(x[gffsim.State.PITCH_RATE])
        fdm["ic/p-rad_sec"] = 0.0
        fdm["ic/r-rad_sec"] = 0.0
        fdm[ELEVATOR_PROPERTY] = float(u[gffsim.Input.ELEVATOR])
        fdm[THRUST_PROPERTY] = float(u[gffsim.Input.THRUST]) / LBF_N
        if not fdm.run_ic():
            raise RuntimeError("JSBSim refused the initial conditions")
        density = fdm["atmosphere/rho-slugs_ft3"] * SLUG_KG / FT_M**3
        wanted = float(density_kgpm3(x[gffsim.State.ALTITUDE]))
        if abs(density / wanted - 1.0) > 1e-14:  # see __init__; once per altitude
            fdm["atmosphere/P-sl-psf"] = fdm["atmosphere/P-sl-psf"] * wanted / density
            fdm.run_ic()
        names = (
            "simulation/integrator/rate/rotational",
            "simulation/integrator/rate/translational",
            "simulation/integrator/position/rotational",
            "simulation/integrator/position/translational",
        )
        for name, code in zip(names, self.integrators, strict=True):
            fdm[name] = code

    def fly(
        self,
        trim: TrimResult,
        duration_s: float,
        elevator: PiecewiseConstant,
        *,
        sample_every: int = 10,
        record: bool = True,
    ) -> JSBSimRun | None:
        """Fly from the trim with an elevator increment, at the fixed step.

        The increment is held over each step at its value at the step's middle, so that every
        breakpoint on a multiple of the step is flown exactly.

        Parameters
        ----------
        trim
            Start (gffsim trim).
        duration_s
            Length of the flight [s].
        elevator
            Elevator increment over the trim's [rad].
        sample_every
            Record every k-th step.
        record
            False for a timed run that only flies.

        Returns
        -------
        JSBSimRun or None
            The history, or None when ``record`` is False.
        """
        fdm = self.fdm
        self.start(trim)
        steps = round(duration_s / self.step_s)
        base = float(trim.inputs[gffsim.Input.ELEVATOR])
        command = base + frame_inputs(elevator, steps, self.step_s, self.timing)
        changes = np.flatnonzero(np.diff(command, prepend=np.nan))
        levels = command[changes]
        start_derivatives = (
            fdm["accelerations/udot-ft_sec2"],
            fdm["accelerations/wdot-ft_sec2"],
            fdm["accelerations/qdot-rad_sec2"],
        )
        if not record:
            run = fdm.run
            bounds = [*changes.tolist(), steps]
            for i, level in enumerate(levels.tolist()):
                fdm[ELEVATOR_PROPERTY] = level
                for _ in range(bounds[i + 1] - bounds[i]):
                    run()
            return None
        samples = []
        change_at = dict(zip(changes.tolist(), levels.tolist(), strict=True))

        def sample() -> None:
            samples.append(
                (
                    fdm["simulation/sim-time-sec"],
                    fdm["aero/alpha-rad"],
                    fdm["velocities/vt-fps"] * FT_M,
                    fdm["attitude/theta-rad"],
                    fdm["position/h-sl-ft"] * FT_M,
                )
            )

        sample()
        for k in range(steps):
            if k in change_at:
                fdm[ELEVATOR_PROPERTY] = change_at[k]
            fdm.run()
            if (k + 1) % sample_every == 0:
                sample()
        table = np.array(samples)
        return JSBSimRun(
            time_s=table[:, 0],
            alpha_rad=table[:, 1],
            airspeed_mps=table[:, 2],
            theta_rad=table[:, 3],
            altitude_m=table[:, 4],
            start_derivatives=start_derivatives,
        )


def frame_inputs(
    signal: PiecewiseConstant, steps: int, step_s: float, timing: str
) -> NDArray[np.float64]:
    """The value of an input to set before each JSBSim frame [input units].

    JSBSim's frame k first integrates over its step with the derivatives of frame k - 1, then
    computes the forces with the inputs set before it: an input set before frame k acts over
    step k + 1. ``"late"`` sets before frame k the input of step k (one step late); ``"lead"``
    sets the input of step k + 1 (on time for the rectangular-Euler integrator; the
    Adams-Bashforth integrators then act as if a step of the input came half a step early);
    ``"split"`` sets the mean of the two (a step of the input is then on time, to first order,
    for the Adams-Bashforth integrators as well).

    Parameters
    ----------
    signal
        The input [input units].
    steps
        Number of frames.
    step_s
        Step [s].
    timing
        ``"late"``, ``"lead"`` or ``"split"``.

    Returns
    -------
    numpy.ndarray
        Shape ``(steps,)``.
    """
    middles = (np.arange(steps + 1) + 0.5) * step_s  # the middle of steps 0 ... steps
    values = signal(middles)
    if timing == "late":
        return values[:-1]
    if timing == "lead":
        return values[1:]
    if timing == "split":
        return 0.5 * (values[:-1] + values[1:])
    raise ValueError(f"timing must be late, lead or split, not {timing!r}")


def default_doublet() -> PiecewiseConstant:
    """The benchmark's elevator doublet: +1 deg from 1 s, -1 deg from 1.5 s, 0 from 2 s [rad]."""
    return gffsim.doublet(math.radians(1.0), start_s=1.0, width_s=0.5)


def crosscheck(
    aircraft: Aircraft | None = None,
    *,
    airspeed_mps: float = 40.0,
    altitude_m: float = 100.0,
    duration_s: float = 20.0,
    step_s: float = 1e-3,
    integrators: str = "ab4",
    timing: str = "split",
    sample_every: int = 10,
    jsbsim_aircraft: Aircraft | None = None,
) -> tuple[JSBSimRun, NDArray[np.float64]]:
    """Fly the doublet in JSBSim and in gffsim (rtol 1e-12) from the same gffsim trim.

    Parameters
    ----------
    aircraft
        The aircraft; None for ``gffsim.load_aircraft()``.
    airspeed_mps, altitude_m
        Trim point [m/s, m].
    duration_s
        Length of the flight [s].
    step_s
        JSBSim's fixed step [s].
    integrators
        JSBSim integrators (``"default"`` or ``"ab4"``).
    timing
        How inputs are set before JSBSim's frames (:func:`frame_inputs`).
    sample_every
        Compare every k-th JSBSim step.
    jsbsim_aircraft
        A different aircraft for JSBSim to fly (to show that the check sees a difference);
        None for the same one.

    Returns
    -------
    tuple
        The JSBSim run, and gffsim's alpha [rad] at the same times.
    """
    aircraft = aircraft if aircraft is not None else gffsim.load_aircraft()
    trimmed = gffsim.trim(aircraft, airspeed_mps, altitude_m)
    manoeuvre = default_doublet()
    flown_aircraft = jsbsim_aircraft if jsbsim_aircraft is not None else aircraft
    with jsbsim_folder(flown_aircraft, trim_altitude_m=altitude_m) as root:
        flown = JSBSimAircraft(root, step_s=step_s, integrators=integrators, timing=timing).fly(
            trimmed, duration_s, manoeuvre, sample_every=sample_every
        )
    assert flown is not None
    reference = gffsim.simulate(
        aircraft,
        trimmed,
        duration_s,
        elevator=manoeuvre,
        rtol=1e-12,
        atol=1e-14,
        rate_hz=1.0 / (step_s * sample_every),
    )
    if reference.time_s.shape != flown.time_s.shape or not np.allclose(
        reference.time_s, flown.time_s, rtol=0.0, atol=1e-9
    ):
        raise RuntimeError("JSBSim's samples are not at gffsim's output times")
    return flown, reference.alpha_rad


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step-s", type=float, default=1e-3, help="JSBSim step [s]")
    parser.add_argument("--integrators", choices=sorted(INTEGRATORS), default="ab4")
    parser.add_argument("--timing", choices=("late", "lead", "split"), default="split")
    args = parser.parse_args()
    import jsbsim

    flown, alpha = crosscheck(step_s=args.step_s, integrators=args.integrators, timing=args.timing)
    error = np.abs(flown.alpha_rad - alpha)
    udot, wdot, qdot = flown.start_derivatives
    print(
        f"JSBSim {jsbsim.__version__}, step {args.step_s * 1e3:g} ms, {args.integrators} "
        f"integrators, inputs {args.timing}; gffsim {gffsim.__version__} at rtol 1e-12"
    )
    print(
        f"  the gffsim trim in JSBSim: udot {udot * FT_M:.1e} m/s^2, "
        f"wdot {wdot * FT_M:.1e} m/s^2, qdot {qdot:.1e} rad/s^2"
    )
    print(f"  alpha swing in the doublet: {np.ptp(alpha):.4f} rad")
    print(
        f"  max |alpha_JSBSim - alpha_gffsim| over {flown.time_s[-1]:g} s: {error.max():.2e} rad "
        f"at t = {flown.time_s[error.argmax()]:.2f} s; before the doublet "
        f"{error[flown.time_s < 1.0].max():.1e} rad, "
        f"after 5 s {error[flown.time_s > 5.0].max():.1e} rad"
    )


if __name__ == "__main__":
    main()
