"""Equations of motion."""

from gffsim.dynamics.longitudinal import (
    INPUT_NAMES,
    INPUT_UNITS,
    STATE_NAMES,
    STATE_UNITS,
    Input,
    State,
    flight_path_angle_rad,
    longitudinal_derivatives,
    normal_load_factor,
    observations,
)

__all__ = [
    "INPUT_NAMES",
    "INPUT_UNITS",
    "STATE_NAMES",
    "STATE_UNITS",
    "Input",
    "State",
    "flight_path_angle_rad",
    "longitudinal_derivatives",
    "normal_load_factor",
    "observations",
]
