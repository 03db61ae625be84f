"""The exported gff14 flown in JSBSim 1.3 against ``gffsim simulate --engine --actuator``.

From ``reset00.xml`` (the gffsim trim at 40 m/s, 100 m), JSBSim flies the 20 s doublet (+1 deg
from 1 s, half-period 0.5 s) at a 1 ms step, commanded only through ``fcs/elevator-cmd-rad`` and
``fcs/throttle-cmd-norm`` (held at the trim throttle), with the servo and spool of the export;
gffsim flies the same doublet with its engine and servo (``simulate`` with
``FlightTestSetup(engine=True, actuator=True)``, its default RK4). Before JSBSim's frame k the
command of the step that frame integrates is set (JSBSim integrates first, then runs its
flight-control system at the new time, where the exported servo steps exactly).

Measured (JSBSim 1.3.3, Adams-Bashforth 4/3), largest differences over the 20 s:

=============================================  ============  ==============
planet of the export                           alpha [rad]   airspeed [m/s]
=============================================  ============  ==============
flat, still, g0 (``--flat-earth``)             2.1e-7        3.0e-6
JSBSim's Earth at 45.8 N (reset00 default)     1.0e-5        3.5e-3
JSBSim's Earth at 58.4 N (Linköping)           7.0e-5        3.2e-2
=============================================  ============  ==============

The round rotating Earth adds the difference of its gravity from g0 (at 58.4 N JSBSim's
apparent gravity is 1.1e-2 m/s^2 above g0: the gffsim trim is short of lift there and the
phugoid starts) and the Coriolis acceleration 2 Omega V sin(latitude), 4.2e-3 m/s^2 sideways at
40 m/s, which slowly turns the aircraft. The flat planet leaves JSBSim's integration alone
(gffsim's RK4 is within 2.4e-12 rad of its adaptive DOP853 at rtol 1e-12 here).
benchmarks/jsbsim_export.py prints the table.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import gffsim
from gffsim.aircraft import Aircraft
from gffsim.export.jsbsim import FT_M, Site, export_jsbsim
from gffsim.vehicle import FlightTestSetup

pytest.importorskip("jsbsim", reason="jsbsim is not installed (pip install 'gffsim[jsbsim]')")

STEP_S = 1e-3


def fly(fdm: Any, elevator: Any, duration_s: float, every: int = 10) -> np.ndarray:
    """Time [s], alpha [rad] and airspeed [m/s] every ``every`` frames, the elevator increment
    set before each frame as its value over the step the frame integrates."""
    steps = round(duration_s / STEP_S)
    middles = (np.arange(steps) + 0.5) * STEP_S
    command = elevator(middles) if elevator is not None else np.zeros(steps)
    rows = [(fdm["simulation/sim-time-sec"], fdm["aero/alpha-rad"], fdm["velocities/vt-fps"])]
    for k in range(steps):
        fdm["fcs/elevator-cmd-rad"] = float(command[k])
        fdm.run()
        if (k + 1) % every == 0:
            rows.append(
                (fdm["simulation/sim-time-sec"], fdm["aero/alpha-rad"], fdm["velocities/vt-fps"])
            )
    table = np.array(rows)
    table[:, 2] *= FT_M
    return table


@pytest.fixture(scope="module")
def gffsim_doublet(gff14: Aircraft) -> Any:
    trimmed = gffsim.trim(gff14, 40.0, 100.0)
    doublet = gffsim.doublet(math.radians(1.0), start_s=1.0, width_s=0.5)
    flown = gffsim.simulate(
        gff14,
        trimmed,
        20.0,
        elevator=doublet,
        setup=FlightTestSetup(engine=True, actuator=True),
        rate_hz=100.0,
    )
    return trimmed, doublet, flown


@pytest.mark.parametrize(
    ("planet", "site", "alpha_tolerance_rad", "airspeed_tolerance_mps"),
    [
        ("flat", Site(), 1e-6, 1e-4),  # measured 2.1e-7 rad, 3.0e-6 m/s
        ("earth", Site(), 3e-4, 0.02),  # measured 1.0e-5 rad, 3.5e-3 m/s (the bounds)
    ],
)
def test_the_export_flies_the_doublet_as_gffsim(
    jsbsim_of: Callable[..., Any],
    gff14: Aircraft,
    gffsim_doublet: Any,
    planet: str,
    site: Site,
    alpha_tolerance_rad: float,
    airspeed_tolerance_mps: float,
) -> None:
    trimmed, doublet, reference = gffsim_doublet
    export = export_jsbsim(gff14, trimmed, planet=planet, site=site)
    fdm = jsbsim_of(export, match_density=True)
    flown = fly(fdm, doublet, 20.0)
    assert np.allclose(flown[:, 0], reference.time_s, rtol=0.0, atol=1e-9)
    alpha_error = np.abs(flown[:, 1] - reference.alpha_rad)
    airspeed_error = np.abs(flown[:, 2] - reference.airspeed_mps)
    assert np.ptp(reference.alpha_rad) > 0.06  # the doublet moves alpha by 0.066 rad
    assert alpha_error.max() < alpha_tolerance_rad
    assert airspeed_error.max() < airspeed_tolerance_mps


def test_the_crosscheck_sees_the_servo(
    jsbsim_of: Callable[..., Any], gff14: Aircraft, gffsim_doublet: Any
) -> None:
    # the same doublet without the servo in JSBSim's copy: the 0.05 s lag is missing and alpha
    # differs by 7.4e-3 rad, far above the 2.1e-7 agreement (the check is not idle)
    trimmed, doublet, reference = gffsim_doublet
    export = export_jsbsim(gff14.replace(actuator=None), trimmed, planet="flat")
    flown = fly(jsbsim_of(export, match_density=True), doublet, 20.0)
    assert np.abs(flown[:, 1] - reference.alpha_rad).max() > 3e-3


@pytest.mark.parametrize(
    ("planet", "alpha_bound_rad", "airspeed_bound_mps"),
    [("flat", 2e-6, 1e-3), ("earth", 0.01, 0.1)],
)
def test_the_export_holds_trim_for_60_s(
    jsbsim_of: Callable[..., Any],
    gff14: Aircraft,
    planet: str,
    alpha_bound_rad: float,
    airspeed_bound_mps: float,
) -> None:
    # hands off from reset00 with the trim throttle; JSBSim's atmosphere as it is (no density
    # match): measured flat 4.8e-7 rad and 2.6e-4 m/s, round Earth 1.0e-5 rad and 3.7e-3 m/s
    trimmed = gffsim.trim(gff14, 40.0, 100.0)
    fdm = jsbsim_of(export_jsbsim(gff14, trimmed, planet=planet))
    flown = fly(fdm, None, 60.0, every=100)
    assert flown[-1, 0] == pytest.approx(60.0)
    assert np.abs(flown[:, 1] - trimmed.alpha_rad).max() < alpha_bound_rad
    assert np.abs(flown[:, 2] - trimmed.airspeed_mps).max() < airspeed_bound_mps


def test_a_tabulated_aircraft_flies_the_doublet_as_gffsim(
    jsbsim_of: Callable[..., Any], gff14: Aircraft
) -> None:
    # wind-tunnel-like tables through the stall: C_L (maximum 1.05 at 20 deg), C_D and a
    # curved C_m(alpha, delta_e); gffsim flies their PCHIP, JSBSim the resampled tables
    # (within 1e-6 of it). Measured: 4.0e-6 rad and 9.6e-4 m/s on the flat planet.
    from gffsim.aircraft import AeroTables

    alpha = np.radians([-10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0])
    elevator = np.radians([-25.0, 0.0, 25.0])
    moment = np.stack(
        [0.0424 - 0.2 * alpha - 0.3 * e + 0.02 * np.sin(3.0 * alpha) for e in elevator], axis=1
    )
    tables = AeroTables(
        alpha_rad=tuple(alpha),
        lift=(-0.52, -0.26, -0.01, 0.24, 0.49, 0.80, 1.05, 0.90, 0.80),
        drag=(0.05, 0.03, 0.025, 0.03, 0.05, 0.09, 0.15, 0.30, 0.45),
        elevator_rad=tuple(elevator),
        pitching_moment_elevator=tuple(tuple(row) for row in moment),
    )
    aircraft = gff14.replace(aero_tables=tables)
    trimmed = gffsim.trim(aircraft, 40.0, 100.0)
    doublet = gffsim.doublet(math.radians(1.0), start_s=1.0, width_s=0.5)
    reference = gffsim.simulate(
        aircraft,
        trimmed,
        20.0,
        elevator=doublet,
        setup=FlightTestSetup(engine=True, actuator=True),
        rate_hz=100.0,
    )
    assert reference.stop_reason == "completed"
    export = export_jsbsim(aircraft, trimmed, planet="flat")
    flown = fly(jsbsim_of(export, match_density=True), doublet, 20.0)
    assert np.ptp(reference.alpha_rad) > 0.05
    assert np.abs(flown[:, 1] - reference.alpha_rad).max() < 2e-5
    assert np.abs(flown[:, 2] - reference.airspeed_mps).max() < 5e-3
