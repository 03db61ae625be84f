"""System identification: equation-error, output-error, frequency domain and input design.

The methods follow NASA's SIDPAC (E. A. Morelli) and Klein & Morelli, *Aircraft System
Identification* (AIAA 2006). The names below are loaded on first use (PEP 562).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from gffsim._lazy import install

# public name -> the module that owns it
_SOURCES: dict[str, str] = {
    "AircraftIdentification": "gffsim.identification.aircraft_model",
    "AircraftModel": "gffsim.identification.aircraft_model",
    "identify_aircraft": "gffsim.identification.aircraft_model",
    "synthetic_flight": "gffsim.identification.synthetic",
    "updated_aircraft": "gffsim.identification.update",
    "write_updated_aircraft": "gffsim.identification.update",
    "Estimate": "gffsim.identification.output_error",
    "ModelDivergedError": "gffsim.identification.output_error",
    "OutputErrorModel": "gffsim.identification.output_error",
    "OutputErrorResult": "gffsim.identification.output_error",
    "colored_output_covariance": "gffsim.identification.output_error",
    "fit_output_error": "gffsim.identification.output_error",
    "StateSpaceModel": "gffsim.identification.state_space",
    "PredictionCheck": "gffsim.identification.regression",
    "RegressionResult": "gffsim.identification.regression",
    "colored_covariance": "gffsim.identification.regression",
    "least_squares": "gffsim.identification.regression",
    "prediction_check": "gffsim.identification.regression",
    "smoothed_first_sample": "gffsim.identification.regression",
    "StepwiseResult": "gffsim.identification.stepwise",
    "stepwise_regression": "gffsim.identification.stepwise",
}

__all__: list[str] = [
    "AircraftIdentification",
    "AircraftModel",
    "Estimate",
    "ModelDivergedError",
    "OutputErrorModel",
    "OutputErrorResult",
    "PredictionCheck",
    "RegressionResult",
    "StateSpaceModel",
    "StepwiseResult",
    "colored_covariance",
    "colored_output_covariance",
    "fit_output_error",
    "identify_aircraft",
    "least_squares",
    "prediction_check",
    "smoothed_first_sample",
    "stepwise_regression",
    "synthetic_flight",
    "updated_aircraft",
    "write_updated_aircraft",
]

if TYPE_CHECKING:
    from gffsim.identification.aircraft_model import (
        AircraftIdentification,
        AircraftModel,
        identify_aircraft,
    )
    from gffsim.identification.output_error import (
        Estimate,
        ModelDivergedError,
        OutputErrorModel,
        OutputErrorResult,
        colored_output_covariance,
        fit_output_error,
    )
    from gffsim.identification.state_space import StateSpaceModel
    from gffsim.identification.synthetic import synthetic_flight
    from gffsim.identification.update import updated_aircraft, write_updated_aircraft

install(__name__, _SOURCES)
