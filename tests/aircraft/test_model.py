"""The frozen aircraft: derived quantities by hand, copies, and batches."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from gffsim.aircraft import stack_aircraft


def test_derived_quantities(gff14):
    ar = 1.47**2 / 0.92
    assert gff14.aspect_ratio == pytest.approx(ar, rel=1e-15)
    assert gff14.induced_drag_factor == pytest.approx(1 / (math.pi * 0.8 * ar), rel=1e-15)


def test_replace_changes_only_what_it_names(gff14):
    changed = gff14.replace(mass_kg=25.0, cm_q_per_rad=-3.0)
    assert (changed.mass_kg, changed.aero.cm_q_per_rad) == (25.0, -3.0)
    assert (gff14.mass_kg, gff14.aero.cm_q_per_rad) == (20.0, -1.56)
    assert changed.aero.cl_alpha_per_rad == gff14.aero.cl_alpha_per_rad
    with pytest.raises(dataclasses.FrozenInstanceError):
        gff14.mass_kg = 1.0  # type: ignore[misc]


def test_stack_aircraft_makes_array_fields(gff14):
    batch = stack_aircraft([gff14, gff14.replace(mass_kg=30.0, cd0=0.03)])
    np.testing.assert_array_equal(batch.mass_kg, [20.0, 30.0])
    np.testing.assert_array_equal(batch.aero.cd0, [0.025, 0.03])
    assert batch.name == "gff14"
    with pytest.raises(ValueError, match="at least one"):
        stack_aircraft([])


def test_stack_aircraft_refuses_an_optional_figure_given_for_only_some(gff14):
    # cruise_altitude_m is None for gff14; a batch cannot mix None and a number (it would be NaN)
    with pytest.raises(ValueError, match="cruise_altitude_m is given for some aircraft, not all"):
        stack_aircraft([gff14, gff14.replace(cruise_altitude_m=9000.0)])
    batch = stack_aircraft([gff14, gff14])
    assert batch.cruise_altitude_m is None and batch.scale.tolist() == [0.14, 0.14]


def test_stack_aircraft_refuses_aircraft_whose_engine_servo_or_sensors_differ(gff14):
    from gffsim.errors import InputError
    from gffsim.sensors import DEFAULT_SENSORS

    slow_spool = dataclasses.replace(gff14.engine, spool_up_time_constant_s=2.4)
    slow_servo = dataclasses.replace(gff14.actuator, time_constant_s=0.1)
    for field, other in (
        ("engine", gff14.replace(name="slow spool", engine=slow_spool)),
        ("engine", gff14.replace(name="no engine", engine=None)),
        ("actuator", gff14.replace(name="slow servo", actuator=slow_servo)),
        ("sensors", gff14.replace(name="instrumented", sensors=DEFAULT_SENSORS[:2])),
    ):
        with pytest.raises(InputError, match=rf"^stack_aircraft: {field} of aircraft 2 "):
            stack_aircraft([gff14, gff14.replace(mass_kg=21.0), other])
        message = ""
        try:
            stack_aircraft([gff14, gff14, other])
        except InputError as error:
            message = str(error)
        assert f"'{other.name}'" in message and "'gff14'" in message and "\n" not in message


def test_stack_aircraft_keeps_the_hardware_when_every_aircraft_has_the_same(gff14):
    from gffsim.errors import InputError
    from gffsim.sensors import DEFAULT_SENSORS

    fitted = gff14.replace(sensors=DEFAULT_SENSORS[:3])
    batch = stack_aircraft([fitted, fitted.replace(mass_kg=22.0, thrust_max_N=200.0)])
    assert batch.engine == gff14.engine and batch.actuator == gff14.actuator
    assert batch.sensors == DEFAULT_SENSORS[:3]
    # the limits stay the aircraft's, one per row
    np.testing.assert_array_equal(batch.thrust_max_N, [160.0, 200.0])
    with pytest.raises(InputError, match="not a batch"):
        batch.throttle_for_thrust(83.5)
    bare = stack_aircraft([gff14.replace(engine=None, actuator=None)] * 2)
    assert bare.engine is None and bare.actuator is None and bare.sensors == ()
