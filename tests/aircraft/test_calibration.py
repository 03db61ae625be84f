"""[calibration.elevator] of the model file: validation, the table both ways, the round trip."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gffsim.aircraft import load_aircraft
from gffsim.aircraft.files import aircraft_to_data, parse_aircraft
from gffsim.errors import ModelFileError


def with_table(**table):
    data = aircraft_to_data(load_aircraft("gff14"))
    data["calibration"] = {"elevator": table}
    return data


def test_gff14_ships_an_estimated_table_marked_as_such():
    gff14 = load_aircraft("gff14")
    calibration = gff14.elevator_calibration
    assert calibration.pwm_us == (1100.0, 1500.0, 1900.0)
    np.testing.assert_allclose(np.degrees(calibration.deflection_rad), [-25.0, 0.0, 25.0])
    assert gff14.sources["calibration.elevator"].startswith("ESTIMATE")


def test_the_table_by_hand_both_ways():
    calibration = parse_aircraft(
        with_table(pwm_us=[1000.0, 1400.0, 2000.0], deflection_deg=[20.0, 0.0, -30.0])
    ).elevator_calibration
    # 1700 us: halfway from 1400 to 2000 -> -15 deg; 1200 us -> 10 deg; beyond: held
    np.testing.assert_allclose(
        np.degrees(calibration.deflection([1700.0, 1200.0, 2500.0])), [-15.0, 10.0, -30.0]
    )
    np.testing.assert_allclose(
        calibration.pulse_width(np.radians([-15.0, 10.0])), [1700.0, 1200.0], atol=1e-9
    )


def test_it_survives_the_model_file_round_trip():
    data = with_table(pwm_us=[1100.0, 1900.0], deflection_deg=[-20.0, 20.0], channel="RCOU.C4")
    aircraft = parse_aircraft(data)
    again = parse_aircraft(aircraft_to_data(aircraft))
    assert again.elevator_calibration == aircraft.elevator_calibration
    assert again.elevator_calibration.channel == "RCOU.C4"


@pytest.mark.parametrize(
    ("table", "words"),
    [
        (
            {"pwm_us": [1100.0, 1900.0, 2000.0], "deflection_deg": [0, 1]},
            "one deflection per pulse",
        ),
        ({"pwm_us": [1500.0, 1100.0], "deflection_deg": [0.0, 1.0]}, "strictly increasing"),
        ({"pwm_us": [1100.0, 1500.0, 1900.0], "deflection_deg": [0, 5, 5]}, "strictly"),
        ({"pwm_us": [100.0, 1900.0], "deflection_deg": [0.0, 1.0]}, "500 to 2,500 us"),
        ({"pwm_us": [1100.0, 1900.0], "deflection_deg": [0.0, 95.0]}, "-90 to 90 deg"),
        ({"pwm_us": [1100.0], "deflection_deg": [0.0]}, "at least 2"),
        ({"pwm_us": [1100.0, 1900.0], "deflection_deg": [0.0, 1.0], "channel": "C2"}, "pattern"),
        ({"pwm_us": [1100.0, 1900.0], "deflection_deg": [0.0, math.nan]}, "deflection_deg"),
    ],
)
def test_a_bad_table_is_one_line_naming_the_field(table, words):
    with pytest.raises(ModelFileError) as caught:
        parse_aircraft(with_table(**table), origin="my.toml")
    message = str(caught.value)
    assert message.startswith("my.toml: calibration.elevator") and "\n" not in message
    assert words in message
