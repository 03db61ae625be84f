"""The exported aircraft (``gffsim export jsbsim``) flown in JSBSim against gffsim: the figures.

Run on demand:

    python benchmarks/jsbsim_export.py [--aircraft gff14] [--step-s 0.001]

Prints, for the flat planet (``--flat-earth``) and JSBSim's Earth at reset00's default site and
at Linköping, the largest differences in alpha and airspeed between JSBSim flying the 20 s,
1 deg doublet from ``reset00.xml`` through ``fcs/elevator-cmd-rad`` (throttle held at the trim
throttle) and ``gffsim.simulate`` with the engine and servo on; then the 60 s hands-off drift
from trim; and JSBSim's accelerations at the gffsim trim. tests/export/test_jsbsim_crosscheck.py
asserts the same figures; docs/validation.md quotes them.
"""

from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

import gffsim
from gffsim.atmosphere import density_kgpm3
from gffsim.export.folder import write_export_folder
from gffsim.export.jsbsim import FT_M, SLUG_KG, Site, export_jsbsim
from gffsim.vehicle import FlightTestSetup

AB4 = {
    "simulation/integrator/rate/rotational": 5,
    "simulation/integrator/rate/translational": 5,
    "simulation/integrator/position/rotational": 4,
    "simulation/integrator/position/translational": 4,
}


def start(export: Any, root: Path, step_s: float, match_density: bool) -> Any:
    """JSBSim loaded with the export, at reset00 with the trim throttle."""
    import jsbsim

    write_export_folder(export.files, root)
    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(str(root), None)
    fdm.set_debug_level(0)
    fdm.load_model(export.name)
    fdm.set_dt(step_s)
    fdm.load_ic("reset00", True)
    fdm["fcs/throttle-cmd-norm"] = export.trim_throttle
    fdm.run_ic()
    if match_density:
        density = fdm["atmosphere/rho-slugs_ft3"] * SLUG_KG / FT_M**3
        fdm["atmosphere/P-sl-psf"] *= float(density_kgpm3(export.trim.altitude_m)) / density
        fdm.run_ic()
    for name, code in AB4.items():
        fdm[name] = code
    return fdm


def fly(fdm: Any, elevator: Any, duration_s: float, step_s: float) -> np.ndarray:
    """Time, alpha and airspeed every 10 frames."""
    steps = round(duration_s / step_s)
    middles = (np.arange(steps) + 0.5) * step_s
    command = elevator(middles) if elevator is not None else np.zeros(steps)
    rows = [(0.0, fdm["aero/alpha-rad"], fdm["velocities/vt-fps"] * FT_M)]
    for k in range(steps):
        fdm["fcs/elevator-cmd-rad"] = float(command[k])
        fdm.run()
        if (k + 1) % 10 == 0:
            rows.append(
                (
                    fdm["simulation/sim-time-sec"],
                    fdm["aero/alpha-rad"],
                    fdm["velocities/vt-fps"] * FT_M,
                )
            )
    return np.array(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--aircraft", default="gff14")
    parser.add_argument("--step-s", type=float, default=1e-3)
    args = parser.parse_args()
    import jsbsim

    aircraft = gffsim.load_aircraft(args.aircraft)
    trimmed = gffsim.trim(aircraft, 40.0, 100.0)
    doublet = gffsim.doublet(math.radians(1.0), start_s=1.0, width_s=0.5)
    reference = gffsim.simulate(
        aircraft,
        trimmed,
        20.0,
        elevator=doublet,
        setup=FlightTestSetup(engine=True, actuator=True),
        rate_hz=1.0 / (10 * args.step_s),
    )
    print(
        f"JSBSim {jsbsim.__version__}, step {args.step_s * 1e3:g} ms; gffsim {gffsim.__version__}"
    )
    cases = [
        ("flat, still, g0", "flat", Site()),
        ("Earth, 45.8 N (reset00 default)", "earth", Site()),
        ("Earth, 58.4 N (Linkoping)", "earth", Site(latitude_deg=58.4, longitude_deg=15.6)),
    ]
    with tempfile.TemporaryDirectory() as folder:
        for count, (label, planet, site) in enumerate(cases):
            export = export_jsbsim(aircraft, trimmed, planet=planet, site=site)
            fdm = start(export, Path(folder) / f"d{count}", args.step_s, match_density=True)
            accelerations = (
                fdm["accelerations/udot-ft_sec2"] * FT_M,
                fdm["accelerations/vdot-ft_sec2"] * FT_M,
                fdm["accelerations/wdot-ft_sec2"] * FT_M,
            )
            flown = fly(fdm, doublet, 20.0, args.step_s)
            alpha = np.abs(flown[:, 1] - reference.alpha_rad).max()
            speed = np.abs(flown[:, 2] - reference.airspeed_mps).max()
            hold = fly(
                start(export, Path(folder) / f"h{count}", args.step_s, match_density=False),
                None,
                60.0,
                args.step_s,
            )
            drift_alpha = np.abs(hold[:, 1] - trimmed.alpha_rad).max()
            drift_speed = np.abs(hold[:, 2] - trimmed.airspeed_mps).max()
            print(
                f"  {label:34s} doublet: alpha {alpha:.1e} rad, airspeed {speed:.1e} m/s; "
                f"60 s hold: {drift_alpha:.1e} rad, {drift_speed:.1e} m/s; "
                "trim residual u, v, w dot "
                + ", ".join(f"{a:.1e}" for a in accelerations)
                + " m/s^2"
            )


if __name__ == "__main__":
    main()
