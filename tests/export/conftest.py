"""JSBSim 1.3 loaded with an export: the shared helpers of tests/export (skipped without jsbsim)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from gffsim.atmosphere import density_kgpm3
from gffsim.export.folder import write_export_folder
from gffsim.export.jsbsim import FT_M, SLUG_KG, JSBSimExport

# JSBSim's integrator codes (FGPropagate::eIntegrateType): Adams-Bashforth 4 for the rates,
# 3 for the positions and attitude (benchmarks/jsbsim_model.py measures the choice)
AB4_INTEGRATORS = {
    "simulation/integrator/rate/rotational": 5,
    "simulation/integrator/rate/translational": 5,
    "simulation/integrator/position/rotational": 4,
    "simulation/integrator/position/translational": 4,
}


def start_jsbsim(
    export: JSBSimExport,
    folder: Path,
    *,
    step_s: float = 1e-3,
    match_density: bool = False,
    throttle: bool = True,
) -> Any:
    """Write ``export`` to ``folder``, load it in JSBSim, ``load_ic("reset00")`` and ``run_ic()``.

    ``throttle`` sets fcs/throttle-cmd-norm to the trim throttle first. ``match_density``
    scales JSBSim's sea-level pressure so that its density at the start equals gffsim's
    (JSBSim's rounded constants put it 8e-6 above: a property of the test, not of the model).
    """
    jsbsim = pytest.importorskip(
        "jsbsim", reason="jsbsim is not installed (pip install 'gffsim[jsbsim]')"
    )
    write_export_folder(export.files, folder)
    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(str(folder), None)
    fdm.set_debug_level(0)
    assert fdm.load_model(export.name), "JSBSim refused the exported model"
    fdm.set_dt(step_s)
    assert fdm.load_ic("reset00", True)
    if throttle and export.trim_throttle is not None:
        fdm["fcs/throttle-cmd-norm"] = export.trim_throttle
    assert fdm.run_ic()
    if match_density:
        density = fdm["atmosphere/rho-slugs_ft3"] * SLUG_KG / FT_M**3
        wanted = float(density_kgpm3(export.trim.altitude_m))
        fdm["atmosphere/P-sl-psf"] = fdm["atmosphere/P-sl-psf"] * wanted / density
        assert fdm.run_ic()
    for name, code in AB4_INTEGRATORS.items():
        fdm[name] = code
    return fdm


@pytest.fixture
def jsbsim_of(tmp_path: Path) -> Callable[..., Any]:
    """``jsbsim_of(export, **options)``: :func:`start_jsbsim` in a fresh folder of tmp_path."""
    count = iter(range(1000))

    def start(export: JSBSimExport, **options: Any) -> Any:
        return start_jsbsim(export, tmp_path / f"root{next(count)}", **options)

    return start
