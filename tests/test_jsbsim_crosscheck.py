"""gffsim's longitudinal equations against JSBSim 1.3 flying the same aircraft (optional).

JSBSim (an independent six-degree-of-freedom flight dynamics model, its own integrators, units
and axes) flies the aircraft of benchmarks/jsbsim_model.py: gffsim's C_L, C_D and C_m of
COB-2021-1010 eqs 16-19, mass, I_yy, S, c, thrust along body x at the offset Z_E, on a still,
nearly flat planet with g0 at the trim altitude. From the gffsim trim it flies the 20 s doublet
(+1 deg from 1 s, half-period 0.5 s) at 1 ms with Adams-Bashforth 4. Measured: alpha agrees
with ``simulate`` at rtol 1e-12 to 1.25e-7 rad, and to 7e-9 rad after 5 s (the swing is
0.068 rad); a 1 % change of C_mq, I_yy or the Oswald efficiency in JSBSim's copy moves alpha
by 5e-5 to 3e-4 rad.

The product a user flies, ``gffsim export jsbsim`` (with its servo, spool, tables and JSBSim's
Earth), is checked against gffsim in tests/export/test_jsbsim_crosscheck.py.

Skipped when jsbsim is not installed (``pip install 'gffsim[jsbsim]'``).
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

from gffsim.aircraft import Aircraft

pytest.importorskip(
    "jsbsim", reason="jsbsim is not installed (pip install 'gffsim[jsbsim]'): no JSBSim cross-check"
)

MODEL_FILE = Path(__file__).resolve().parents[1] / "benchmarks" / "jsbsim_model.py"


@pytest.fixture(scope="module")
def jsbsim_model() -> ModuleType:
    """benchmarks/jsbsim_model.py, imported from its path (benchmarks/ is not a package)."""
    spec = importlib.util.spec_from_file_location("gffsim_benchmarks_jsbsim_model", MODEL_FILE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look the module up while the class is made
    spec.loader.exec_module(module)
    return module


def test_doublet_alpha_agrees_with_jsbsim(jsbsim_model: ModuleType, gff14: Aircraft) -> None:
    flown, alpha = jsbsim_model.crosscheck(gff14, step_s=1e-3)
    error = np.abs(flown.alpha_rad - alpha)
    assert flown.time_s[-1] == pytest.approx(20.0)
    assert np.ptp(alpha) > 0.06  # the doublet moves alpha by 0.068 rad: the check is not idle
    assert np.ptp(flown.alpha_rad) == pytest.approx(np.ptp(alpha), rel=1e-5)
    assert error[flown.time_s < 1.0].max() < 1e-9  # the gffsim trim holds in JSBSim (4e-11)
    assert error.max() < 3e-7  # measured 1.25e-7 rad, at the doublet's steps (JSBSim's AB4)
    assert error[flown.time_s > 5.0].max() < 3e-8  # measured 7e-9 rad
    udot, wdot, qdot = flown.start_derivatives  # JSBSim's accelerations at the gffsim trim
    assert abs(udot) < 1e-9 and abs(wdot) < 1e-9 and abs(qdot) < 1e-9


@pytest.mark.parametrize("offset_m", [0.05, -0.05])
def test_thrust_offset_moment_agrees_with_jsbsim(
    jsbsim_model: ModuleType, gff14: Aircraft, offset_m: float
) -> None:
    # eq 12's thrust moment F_T Z_E: the wrong sign would leave JSBSim out of trim by
    # 2 F_T Z_E / I_yy = 0.7 rad/s^2 and alpha off by far more than 1e-3 rad
    aircraft = gff14.replace(thrust_offset_z_m=offset_m)
    flown, alpha = jsbsim_model.crosscheck(aircraft, duration_s=10.0)
    assert abs(flown.start_derivatives[2]) < 1e-9
    assert np.abs(flown.alpha_rad - alpha).max() < 3e-7  # measured 1.3e-7 rad


@pytest.mark.parametrize(
    ("field", "factor", "smallest_rad"),
    [
        ("cm_q_per_rad", 1.01, 1e-4),
        ("inertia_yy_kgm2", 1.01, 1e-4),
        ("oswald_efficiency", 1.01, 2e-5),
    ],
)
def test_the_check_sees_a_one_percent_change(
    jsbsim_model: ModuleType, gff14: Aircraft, field: str, factor: float, smallest_rad: float
) -> None:
    # JSBSim flies a copy with one figure 1 % off (none of them changes the trim's alpha much);
    # measured 2.1e-4 (C_mq), 3.2e-4 (I_yy) and 4.8e-5 rad (e): far above the 3e-7 agreement
    value = getattr(gff14.aero, field, None)
    value = getattr(gff14, field) if value is None else value
    changed = gff14.replace(**{field: value * factor})
    flown, alpha = jsbsim_model.crosscheck(gff14, jsbsim_aircraft=changed)
    assert np.abs(flown.alpha_rad - alpha).max() > smallest_rad
