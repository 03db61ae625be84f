"""gffsim: a toolkit for subscale flight testing, built around the GFF of COB-2021-1010.

The public API, in the order of the loop it serves::

    import gffsim
    aircraft = gffsim.load_aircraft()                    # the built-in 14 % GFF
    trimmed = gffsim.trim(aircraft, airspeed_mps=40.0, altitude_m=100.0)
    run = gffsim.simulate(aircraft, trimmed, 20.0,
                          elevator=gffsim.doublet(0.0175, start_s=1.0, width_s=0.5))
    run.to_csv("doublet.csv"); run.plot("doublet.png")

The names below are loaded on first use (PEP 562), so that ``import gffsim.atmosphere`` or
``import gffsim.simulate`` loads the numeric core only, not the model-file reader (pydantic) or
the report writer. Subpackages (``gffsim.analysis``, ``gffsim.windtunnel``, ``gffsim.sensors``
...) are likewise imported when first named.
"""

from __future__ import annotations

import importlib
import importlib.util
from typing import TYPE_CHECKING, Any

from gffsim._lazy import install

# public name -> the module that owns it
_SOURCES: dict[str, str] = {
    "BUILTIN_AIRCRAFT": "gffsim.aircraft",
    "AeroDerivatives": "gffsim.aircraft",
    "Aircraft": "gffsim.aircraft",
    "load_aircraft": "gffsim.aircraft",
    "parse_aircraft": "gffsim.aircraft",
    "stack_aircraft": "gffsim.aircraft",
    "BatchResult": "gffsim.batch",
    "simulate_batch": "gffsim.batch",
    "ParameterSet": "gffsim.parameters",
    "Sensitivities": "gffsim.sensitivity",
    "output_sensitivities": "gffsim.sensitivity",
    "Sampled": "gffsim.inputs",
    "Atmosphere": "gffsim.atmosphere",
    "isa": "gffsim.atmosphere",
    "Input": "gffsim.dynamics",
    "State": "gffsim.dynamics",
    "longitudinal_derivatives": "gffsim.dynamics",
    "GffsimError": "gffsim.errors",
    "InputError": "gffsim.errors",
    "ModelFileError": "gffsim.errors",
    "NoSolutionError": "gffsim.errors",
    "TrimError": "gffsim.errors",
    "PiecewiseConstant": "gffsim.inputs",
    "doublet": "gffsim.inputs",
    "pulse": "gffsim.inputs",
    "step": "gffsim.inputs",
    "three_two_one_one": "gffsim.inputs",
    "reproduce_paper": "gffsim.paper",
    "SimulationResult": "gffsim.simulate",
    "simulate": "gffsim.simulate",
    "BatchTrim": "gffsim.trim",
    "TrimResult": "gffsim.trim",
    "trim": "gffsim.trim",
    "trim_batch": "gffsim.trim",
    "observations": "gffsim.dynamics",
}

__all__ = [
    "BUILTIN_AIRCRAFT",
    "AeroDerivatives",
    "Aircraft",
    "Atmosphere",
    "BatchResult",
    "BatchTrim",
    "GffsimError",
    "Input",
    "InputError",
    "ModelFileError",
    "NoSolutionError",
    "ParameterSet",
    "PiecewiseConstant",
    "Sampled",
    "Sensitivities",
    "SimulationResult",
    "State",
    "TrimError",
    "TrimResult",
    "__version__",
    "doublet",
    "isa",
    "load_aircraft",
    "longitudinal_derivatives",
    "observations",
    "output_sensitivities",
    "parse_aircraft",
    "pulse",
    "reproduce_paper",
    "simulate",
    "simulate_batch",
    "stack_aircraft",
    "step",
    "three_two_one_one",
    "trim",
    "trim_batch",
]

if TYPE_CHECKING:  # what the names are, for type checkers and IDEs
    from gffsim.aircraft import (
        BUILTIN_AIRCRAFT,
        AeroDerivatives,
        Aircraft,
        load_aircraft,
        parse_aircraft,
        stack_aircraft,
    )
    from gffsim.atmosphere import Atmosphere, isa
    from gffsim.batch import BatchResult, simulate_batch
    from gffsim.dynamics import Input, State, longitudinal_derivatives, observations
    from gffsim.errors import GffsimError, InputError, ModelFileError, NoSolutionError, TrimError
    from gffsim.inputs import PiecewiseConstant, Sampled, doublet, pulse, step, three_two_one_one
    from gffsim.paper import reproduce_paper
    from gffsim.parameters import ParameterSet
    from gffsim.sensitivity import Sensitivities, output_sensitivities
    from gffsim.simulate import SimulationResult, simulate
    from gffsim.trim import BatchTrim, TrimResult, trim, trim_batch

    __version__: str


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("gffsim")
    except PackageNotFoundError:  # pragma: no cover - a source tree without install
        return "0+unknown"


def _other(name: str) -> Any:
    """``__version__``, or a subpackage (``gffsim.sensors`` ...) imported when first named."""
    if name == "__version__":
        return _version()
    if not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


install(__name__, _SOURCES, fallback=_other)
