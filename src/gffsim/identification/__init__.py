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
    "Estimate": "gffsim.identification.estimates",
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
    "finite_fourier_transform": "gffsim.identification.fourier",
    "frequency_grid_hz": "gffsim.identification.fourier",
    "remove_endpoint_line": "gffsim.identification.fourier",
    "TransferFunctionFit": "gffsim.identification.transfer_function",
    "fit_transfer_function": "gffsim.identification.transfer_function",
    "StateSpaceFit": "gffsim.identification.frequency_regression",
    "fit_short_period": "gffsim.identification.frequency_regression",
    "fit_state_equations": "gffsim.identification.frequency_regression",
    "DesignPrediction": "gffsim.identification.input_design",
    "LimitedAmplitude": "gffsim.identification.input_design",
    "Multisine": "gffsim.identification.input_design",
    "fisher_covariance": "gffsim.identification.input_design",
    "fit_to_limits": "gffsim.identification.input_design",
    "orthogonal_multisines": "gffsim.identification.input_design",
    "predicted_standard_errors": "gffsim.identification.input_design",
    "relative_peak_factor": "gffsim.identification.input_design",
    "short_period_mode": "gffsim.identification.input_design",
    "square_wave_input": "gffsim.identification.input_design",
}

__all__: list[str] = [
    "AircraftIdentification",
    "AircraftModel",
    "DesignPrediction",
    "Estimate",
    "LimitedAmplitude",
    "ModelDivergedError",
    "Multisine",
    "OutputErrorModel",
    "OutputErrorResult",
    "PredictionCheck",
    "RegressionResult",
    "StateSpaceFit",
    "StateSpaceModel",
    "StepwiseResult",
    "TransferFunctionFit",
    "colored_covariance",
    "colored_output_covariance",
    "finite_fourier_transform",
    "fisher_covariance",
    "fit_output_error",
    "fit_short_period",
    "fit_state_equations",
    "fit_to_limits",
    "fit_transfer_function",
    "frequency_grid_hz",
    "identify_aircraft",
    "least_squares",
    "orthogonal_multisines",
    "predicted_standard_errors",
    "prediction_check",
    "relative_peak_factor",
    "remove_endpoint_line",
    "short_period_mode",
    "smoothed_first_sample",
    "square_wave_input",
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
    from gffsim.identification.estimates import Estimate
    from gffsim.identification.fourier import (
        finite_fourier_transform,
        frequency_grid_hz,
        remove_endpoint_line,
    )
    from gffsim.identification.frequency_regression import (
        StateSpaceFit,
        fit_short_period,
        fit_state_equations,
    )
    from gffsim.identification.input_design import (
        DesignPrediction,
        LimitedAmplitude,
        Multisine,
        fisher_covariance,
        fit_to_limits,
        orthogonal_multisines,
        predicted_standard_errors,
        relative_peak_factor,
        short_period_mode,
        square_wave_input,
    )
    from gffsim.identification.output_error import (
        ModelDivergedError,
        OutputErrorModel,
        OutputErrorResult,
        colored_output_covariance,
        fit_output_error,
    )
    from gffsim.identification.state_space import StateSpaceModel
    from gffsim.identification.synthetic import synthetic_flight
    from gffsim.identification.transfer_function import (
        TransferFunctionFit,
        fit_transfer_function,
    )
    from gffsim.identification.update import updated_aircraft, write_updated_aircraft

install(__name__, _SOURCES)
