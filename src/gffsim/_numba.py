"""The one compiled place: numba versions of the kernel functions and loops, made on first use.

The kernel functions (:mod:`gffsim.dynamics.kernel`, the atmosphere's density) and the loops
(:mod:`gffsim.integrator`) are plain Python that NumPy can run. :func:`compiled` makes numba
copies of them: each function is cloned with a namespace in which its callees are the compiled
copies, and compiled with ``cache=True``, so a machine compiles each kernel once and later
processes load it from numba's cache. The cached names carry a digest of the source files, so an
edited kernel is never served from a stale cache.

Nothing imports numba until :func:`compiled` is called: commands that do not simulate never
pay for it.
"""

from __future__ import annotations

import hashlib
import types
from functools import cache
from pathlib import Path
from typing import Any

__all__ = ["available", "compiled", "for_parameters"]

# (module, function, parallel) in dependency order: callees first
_FUNCTIONS: tuple[tuple[str, str, bool], ...] = (
    ("gffsim.atmosphere", "_geopotential", False),
    ("gffsim.atmosphere", "_temperature_pressure", False),
    ("gffsim.atmosphere", "_density", False),
    ("gffsim.atmosphere", "_density_expansion", False),
    ("gffsim.actuators", "servo_rate", False),
    ("gffsim.propulsion", "commanded_thrust", False),
    ("gffsim.propulsion", "spool_rate", False),
    ("gffsim.propulsion", "fuel_flow", False),
    ("gffsim.dynamics.kernel", "_air_relative_from", False),
    ("gffsim.dynamics.kernel", "air_relative", False),
    ("gffsim.dynamics.kernel", "still_air", False),
    ("gffsim.dynamics.kernel", "flow", False),
    ("gffsim.dynamics.kernel", "angles", False),
    ("gffsim.dynamics.kernel", "_turned", False),
    ("gffsim.dynamics.kernel", "angles_near", False),
    ("gffsim.dynamics.kernel", "_flow_with", False),
    ("gffsim.dynamics.tables", "hermite", False),
    ("gffsim.dynamics.tables", "_interval", False),
    ("gffsim.dynamics.tables", "_curve", False),
    ("gffsim.dynamics.tables", "tabulated", False),
    ("gffsim.dynamics.kernel", "_linear_coefficients", False),
    ("gffsim.dynamics.kernel", "_tabulated_coefficients", False),
    ("gffsim.dynamics.kernel", "coefficients", False),
    ("gffsim.dynamics.kernel", "body_loads", False),
    ("gffsim.dynamics.kernel", "_rigid_rates_with", False),
    ("gffsim.dynamics.kernel", "rigid_rates_from_loads", False),
    ("gffsim.dynamics.kernel", "rigid_rates", False),
    ("gffsim.dynamics.kernel", "observe_from_loads", False),
    ("gffsim.dynamics.kernel", "observe", False),
    ("gffsim.dynamics.kernel", "limit_margins", False),
    ("gffsim.dynamics.kernel", "local_density", False),
    ("gffsim.dynamics.kernel", "_shifted", False),
    ("gffsim.dynamics.kernel", "applied", False),
    ("gffsim.dynamics.kernel", "_vehicle_rates_with", False),
    ("gffsim.dynamics.kernel", "vehicle_rates_loads", False),
    ("gffsim.dynamics.kernel", "vehicle_rates", False),
    ("gffsim.dynamics.kernel", "rk4_step_from", False),
    ("gffsim.dynamics.kernel", "rk4_step", False),
    ("gffsim.integrator", "_extremes", False),
    ("gffsim.integrator", "_between", False),
    ("gffsim.integrator", "_between3", False),
    ("gffsim.integrator", "_along", False),
    ("gffsim.integrator", "_margin_along", False),
    ("gffsim.integrator", "_stop_share", False),
    ("gffsim.pilot.loop", "pilot_command", False),
    ("gffsim.integrator", "path_loop", False),
    ("gffsim.integrator", "batch_loop", True),
)

# functions whose NumPy form is not numba's: the compiled copy is made from this twin instead;
# the linear variant (no tables) leaves the table lookup out altogether, since merely having it
# in the step costs a quarter of the step's time
_COMPILED_FROM = {
    "general": {"coefficients": "_coefficients_one"},
    "linear": {"coefficients": "_linear_coefficients"},
}


@cache
def available() -> bool:
    """True when numba can be imported here."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def _digest(modules: list[types.ModuleType]) -> str:
    """A short hash of the source files of the compiled functions."""
    sha = hashlib.sha256(Path(__file__).read_bytes())  # the compile options live here
    for module in modules:
        sha.update(Path(str(module.__file__)).read_bytes())
    return sha.hexdigest()[:12]


def for_parameters(params: Any) -> types.SimpleNamespace:
    """The compiled functions for these kernel parameters: :func:`compiled` with ``linear`` set
    when they carry no tables (the quicker variant).

    Parameters
    ----------
    params
        Kernel parameters, a row or rows (:func:`gffsim.dynamics.kernel.kernel_parameters`).

    Returns
    -------
    types.SimpleNamespace
        As :func:`compiled`.
    """
    from gffsim.dynamics.kernel import P_TABLES

    rows = params.reshape(-1, params.shape[-1])
    return compiled(linear=not bool(rows[:, P_TABLES].any()))


@cache
def compiled(*, linear: bool = False) -> types.SimpleNamespace:
    """The compiled functions, by name (``compiled().batch_loop``).

    Parameters
    ----------
    linear
        Compile the variant that flies the linear derivatives only: quicker, and wrong for an
        aircraft with tables (:func:`for_parameters` chooses).

    Returns
    -------
    types.SimpleNamespace
        numba dispatchers; each compiles (or loads from the cache) on its first call.

    Raises
    ------
    ImportError
        If numba is not installed.
    """
    import numba

    from gffsim import actuators, atmosphere, integrator, propulsion
    from gffsim.dynamics import kernel, tables
    from gffsim.pilot import loop as pilot_loop

    modules = {
        "gffsim.actuators": actuators,
        "gffsim.propulsion": propulsion,
        "gffsim.atmosphere": atmosphere,
        "gffsim.dynamics.tables": tables,
        "gffsim.dynamics.kernel": kernel,
        "gffsim.integrator": integrator,
        "gffsim.pilot.loop": pilot_loop,
    }
    digest = _digest(list(modules.values()))
    namespaces: dict[str, dict[str, Any]] = {
        name: {**vars(module), "prange": numba.prange} for name, module in modules.items()
    }
    dispatchers: dict[str, Any] = {}
    variant = "linear" if linear else "general"
    for module_name, function_name, parallel in _FUNCTIONS:
        source = _COMPILED_FROM[variant].get(function_name, function_name)
        original = getattr(modules[module_name], source)
        clone = types.FunctionType(
            original.__code__,
            namespaces[module_name],
            function_name,
            original.__defaults__,
            original.__closure__,
        )
        clone.__module__ = module_name
        clone.__qualname__ = f"{function_name}_{variant}_{digest}"  # a cache entry per source
        dispatchers[function_name] = numba.njit(cache=True, parallel=parallel)(clone)
    for namespace in namespaces.values():  # callees resolve to the compiled copies
        for function_name, dispatcher in dispatchers.items():
            if function_name in namespace:
                namespace[function_name] = dispatcher
    return types.SimpleNamespace(**dispatchers)
