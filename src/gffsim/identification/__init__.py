"""System identification: equation-error, output-error, frequency domain and input design.

The methods follow NASA's SIDPAC (E. A. Morelli) and Klein & Morelli, *Aircraft System
Identification* (AIAA 2006). The names below are loaded on first use (PEP 562).
"""

from __future__ import annotations

from gffsim._lazy import install

# public name -> the module that owns it
_SOURCES: dict[str, str] = {
    "AircraftIdentification": "gffsim.identification.aircraft_model",
    "AircraftModel": "gffsim.identification.aircraft_model",
    "identify_aircraft": "gffsim.identification.aircraft_model",
    "Estimate": "gffsim.identification.output_error",
    "ModelDivergedError": "gffsim.identification.output_error",
    "OutputErrorModel": "gffsim.identification.output_error",
    "OutputErrorResult": "gffsim.identification.output_error",
    "colored_output_covariance": "gffsim.identification.output_error",
    "fit_output_error": "gffsim.identification.output_error",
    "StateSpaceModel": "gffsim.identification.state_space",
}

__all__: list[str] = [
    "AircraftIdentification",
    "AircraftModel",
    "Estimate",
    "ModelDivergedError",
    "OutputErrorModel",
    "OutputErrorResult",
    "StateSpaceModel",
    "colored_output_covariance",
    "fit_output_error",
    "identify_aircraft",
]

install(__name__, _SOURCES)
