"""Derived channels against two independent sources.

1. A gffsim simulation: the accelerometer readings of the observation model
   (gffsim.dynamics.longitudinal.observations) turned back into C_X, C_Z, C_L, C_D and C_m must
   be the aerodynamic model's own coefficients (gffsim.aero, from alpha, q, V and the elevator),
   with a thrust-line offset so that the thrust moment is tested too.
2. The NASA Twin Otter file (SIDPAC demonstration data): its columns CZ (63), CX (61), Cm (65),
   CL (69), CD (67) and qhat (72) were computed by SIDPAC compfc/compmc from the data before
   the bias corrections (fdatao, see the validation README and the system-identification
   note), in ft, slug, lbf, deg, g.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gffsim.aero import aero_coefficients
from gffsim.dynamics.longitudinal import observations
from gffsim.errors import InputError
from gffsim.flightdata.data import FlightData, Gap
from gffsim.flightdata.derived import (
    force_coefficients,
    lift_drag_coefficients,
    nondimensional_pitch_rate,
    pitching_moment_coefficient,
    with_derived,
)
from gffsim.inputs import doublet
from gffsim.simulate import simulate
from gffsim.trim import trim

G_FTPS2 = 32.174  # SIDPAC's g [ft/s^2]
FT, SLUG, LBF = 0.3048, 14.59390294, 4.4482216152605


@pytest.fixture(scope="module")
def flight(gff14):
    """A 2 deg doublet at 1 s (half-period 0.5 s) of the GFF with a 5 cm thrust-line offset,
    100 Hz, still air, no sensors: truth on every channel."""
    aircraft = gff14.replace(thrust_offset_z_m=0.05)
    start = trim(aircraft, airspeed_mps=40.0, altitude_m=100.0)
    run = simulate(aircraft, start, 4.0, elevator=doublet(math.radians(2.0), 1.0, 0.5))
    seen = observations(run.states, run.inputs, aircraft)
    channels = {
        "airspeed_mps": run.airspeed_mps,
        "alpha_rad": run.alpha_rad,
        "pitch_rate_radps": run.pitch_rate_radps,
        "altitude_m": run.altitude_m,
        "elevator_rad": run.elevator_rad,
        "thrust_N": run.thrust_N,
        "a_x_mps2": seen["ax_mps2"],
        "a_z_mps2": seen["az_mps2"],
    }
    units = {"airspeed_mps": "m/s", "altitude_m": "m", "thrust_N": "N"}
    units |= {n: "rad" for n in ("alpha_rad", "elevator_rad")}
    units |= {"pitch_rate_radps": "rad/s", "a_x_mps2": "m/s^2", "a_z_mps2": "m/s^2"}
    data = FlightData(run.time_s, channels, units, source="simulation")
    truth = aero_coefficients(
        run.alpha_rad, run.pitch_rate_radps, run.airspeed_mps, run.elevator_rad, aircraft
    )
    return aircraft, data, truth, seen["pitch_accel_radps2"]


def test_force_coefficients_are_the_aero_models(flight) -> None:
    aircraft, data, truth, _ = flight
    derived = with_derived(data, aircraft)
    alpha = data["alpha_rad"]
    cos_a, sin_a = np.cos(alpha), np.sin(alpha)
    # body axes from lift and drag (wind axes), by hand
    np.testing.assert_allclose(derived["CZ"], -truth.lift * cos_a - truth.drag * sin_a, atol=1e-12)
    np.testing.assert_allclose(derived["CX"], truth.lift * sin_a - truth.drag * cos_a, atol=1e-12)
    np.testing.assert_allclose(derived["CL"], truth.lift, atol=1e-12)
    np.testing.assert_allclose(derived["CD"], truth.drag, atol=1e-12)
    np.testing.assert_allclose(
        derived["qhat"],
        data["pitch_rate_radps"] * aircraft.mean_chord_m / (2 * data["airspeed_mps"]),
        rtol=1e-15,
    )
    assert derived.gaps == () and derived.aircraft == aircraft.name
    assert "standard atmosphere" in derived.origins["CZ"]


def test_pitching_moment_from_the_smoothed_pitch_rate(flight) -> None:
    """C_m from the five-point derivative of q: 1.5e-6 of the model's in the interior (at
    100 Hz; the derivative cannot follow the elevator's steps within 0.1 s of them)."""
    aircraft, data, truth, _ = flight
    derived = with_derived(data, aircraft)
    t = data.time_s
    interior = (t > 0.05) & (t < 3.95)
    for switch in (1.0, 1.5, 2.0):
        interior &= np.abs(t - switch) > 0.1
    error = np.abs(derived["Cm"] - truth.pitching_moment)
    assert error[interior].max() < 3e-6
    assert np.ptp(truth.pitching_moment) > 0.02  # the manoeuvre moves Cm 1e4 times the error
    # the thrust moment is removed: leaving it in would be off by T Z_E / (q S c) ~ 3e-3
    qbar = 0.5 * 1.2 * 40.0**2
    moment = data["thrust_N"][0] * aircraft.thrust_offset_z_m
    qsc = qbar * aircraft.wing_area_m2 * aircraft.mean_chord_m
    assert moment / qsc > 100 * error[interior].max()


def test_pitching_moment_from_a_given_pitch_acceleration_is_exact(flight) -> None:
    aircraft, data, truth, qdot = flight
    derived = with_derived(data.with_channels({"pitch_acceleration_radps2": qdot}), aircraft)
    np.testing.assert_allclose(derived["Cm"], truth.pitching_moment, atol=1e-14)


def test_missing_inputs_are_named(flight) -> None:
    aircraft, data, _, _ = flight
    no_accel = FlightData(
        data.time_s,
        {n: v for n, v in data.channels.items() if n not in ("a_x_mps2", "a_z_mps2")},
        data.units,
        source="log.bin",
    )
    derived = with_derived(no_accel, aircraft)
    assert "qhat" in derived and "Cm" in derived and "CZ" not in derived
    assert "CZ not derived: no a_z_mps2 in the data" in derived.notes
    with pytest.raises(InputError, match=r"log\.bin: cannot derive CZ: the data has no a_z_mps2 "):
        with_derived(no_accel, aircraft, require=["CZ"])
    with pytest.raises(InputError, match=r"IMU\.AccZ"):
        with_derived(no_accel, aircraft, require=["CZ"])
    no_thrust = FlightData(
        data.time_s,
        {n: v for n, v in data.channels.items() if n != "thrust_N"},
        data.units,
        source="log.bin",
    )
    with pytest.raises(InputError, match=r"cannot derive CX: the data has no thrust_N.*--thrust-N"):
        with_derived(no_thrust, aircraft, require=["CX"])
    # the thrust line is offset, so Cm needs the thrust too
    with pytest.raises(InputError, match="cannot derive Cm: the data has no thrust_N"):
        with_derived(no_thrust, aircraft, require=["Cm"])
    no_air = FlightData(
        data.time_s,
        {n: v for n, v in data.channels.items() if n != "altitude_m"},
        data.units,
        source="log.bin",
    )
    with pytest.raises(InputError, match="no density_kgpm3, pressure_Pa with temperature_K, or"):
        with_derived(no_air, aircraft, require=["CZ"])
    with pytest.raises(InputError, match="cannot derive 'Cq'"):
        with_derived(data, aircraft, require=["Cq"])


def test_not_flying_is_a_gap_and_never_flying_an_error(gff14) -> None:
    t = np.arange(6) * 0.1
    data = FlightData(
        t,
        {"airspeed_mps": [0.3, 0.5, 5, 5, 5, 5], "pitch_rate_radps": np.full(6, 0.1)},
        {"airspeed_mps": "m/s", "pitch_rate_radps": "rad/s"},
        source="hover.ulg",
    )
    derived = with_derived(data, gff14)
    qhat = derived["qhat"]
    assert np.all(np.isnan(qhat[:2]))
    np.testing.assert_allclose(qhat[2:], 0.1 * gff14.mean_chord_m / 10.0)
    assert derived.gaps_of("qhat") == (Gap("qhat", 0.0, float(t[2])),)
    assert np.all(np.isfinite(derived["pitch_acceleration_radps2"]))  # q-dot needs no speed
    assert any("2 samples between 0 s and 0.1 s" in note for note in derived.notes)
    hover = FlightData(
        t, {"airspeed_mps": np.full(6, 0.2)}, {"airspeed_mps": "m/s"}, source="hover.ulg"
    )
    with pytest.raises(InputError, match=r"hover\.ulg: airspeed_mps is below 1 m/s throughout"):
        with_derived(hover, gff14)


def test_gaps_carry_into_what_is_derived(flight) -> None:
    aircraft, data, _, _ = flight
    q = data["pitch_rate_radps"].copy()
    q[100:150] = np.nan  # 0.5 s without the gyro
    t = data.time_s
    gapped = FlightData(
        t,
        {**data.channels, "pitch_rate_radps": q},
        data.units,
        gaps=(Gap("pitch_rate_radps", t[99], t[150]),),
        source="x",
    )
    derived = with_derived(gapped, aircraft)
    for name in ("qhat", "pitch_acceleration_radps2", "Cm"):
        assert derived.gaps_of(name) == (Gap(name, t[99], t[150]),)
        assert np.all(np.isnan(derived[name][100:150]))
        assert np.all(np.isfinite(derived[name][:100])) and np.all(np.isfinite(derived[name][150:]))
    assert derived.gaps_of("CZ") == ()


# -- the Twin Otter ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def totter(validation_file):
    scipy_io = pytest.importorskip("scipy.io")
    mat = scipy_io.loadmat(validation_file("twin-otter/totter_lon_020213f1_018.mat"))
    return mat, mat["sarea"].item(), mat["cbar"].item()


def column(f: np.ndarray, one_based: int) -> np.ndarray:
    return f[:, one_based - 1]


def test_twin_otter_coefficients_are_sidpacs(totter) -> None:
    mat, area_ft2, chord_ft = totter
    f = mat["fdatao"]  # the data SIDPAC's derived columns were computed from
    mass_slug, qbar_psf = column(f, 48), column(f, 27)
    thrust_lbf = column(f, 38) + column(f, 39) + column(f, 40) + column(f, 41)
    cx, cz = force_coefficients(
        G_FTPS2 * column(f, 11),  # a_x [g] -> ft/s^2
        G_FTPS2 * column(f, 13),
        thrust_lbf,
        qbar_psf,
        mass_slug,  # per-sample mass broadcasts
        area_ft2,
    )
    np.testing.assert_allclose(cz, column(f, 63), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(cx, column(f, 61), rtol=1e-12, atol=1e-15)
    cl, cd = lift_drag_coefficients(cx, cz, np.radians(column(f, 4)))
    np.testing.assert_allclose(cl, column(f, 69), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(cd, column(f, 67), rtol=1e-12, atol=1e-15)
    qhat = nondimensional_pitch_rate(np.radians(column(f, 6)), column(f, 2), chord_ft)
    np.testing.assert_allclose(qhat, column(f, 72), rtol=1e-12, atol=1e-15)
    # compmc's lateral cross terms (p, r ~ 1 deg/s here) are what separates our Cm from its
    cm = pitching_moment_coefficient(
        np.radians(column(f, 43)), qbar_psf, column(f, 50), area_ft2, chord_ft
    )
    assert np.max(np.abs(cm - column(f, 65))) < 5e-6
    assert np.ptp(column(f, 65)) > 0.1


def test_twin_otter_bias_corrected_data_moves_cz_as_the_note_says(totter) -> None:
    """fdata's az is bias-corrected: CZ from it sits 0.0018 above column 63 (note, §10)."""
    mat, area_ft2, _ = totter
    f = mat["fdata"]
    _, cz = force_coefficients(
        0.0, G_FTPS2 * column(f, 13), 0.0, column(f, 27), column(f, 48), area_ft2
    )
    shift = cz - column(f, 63)
    assert np.mean(shift) == pytest.approx(0.0018, abs=1e-4)
    assert np.ptp(shift) < 1e-4


def test_twin_otter_through_flight_data(totter) -> None:
    """The whole path in SI: CZ equals column 63, and C_m from the five-point derivative of
    q follows column 65, whose q-dot (column 43) SIDPAC differentiated otherwise: they differ
    by 7 % rms, correlation 0.997."""
    mat, area_ft2, chord_ft = totter
    f = mat["fdatao"]
    t = np.arange(f.shape[0]) * mat["dt"].item()
    data = FlightData(
        t,
        {
            "airspeed_mps": column(f, 2) * FT,
            "alpha_rad": np.radians(column(f, 4)),
            "pitch_rate_radps": np.radians(column(f, 6)),
            "a_z_mps2": G_FTPS2 * FT * column(f, 13),
            "dynamic_pressure_Pa": column(f, 27) * LBF / FT**2,
        },
        {
            "airspeed_mps": "m/s",
            "alpha_rad": "rad",
            "pitch_rate_radps": "rad/s",
            "a_z_mps2": "m/s^2",
            "dynamic_pressure_Pa": "Pa",
        },
        source="totter 018",
    )
    from gffsim.aircraft import load_aircraft

    otter = load_aircraft("gff14").replace(
        mass_kg=float(column(f, 48)[0]) * SLUG,
        inertia_yy_kgm2=float(column(f, 50)[0]) * SLUG * FT**2,
        wing_area_m2=area_ft2 * FT**2,
        mean_chord_m=chord_ft * FT,
        thrust_offset_z_m=0.0,
    )
    derived = with_derived(data, otter)
    assert np.ptp(column(f, 48)) < 0.04  # the mass is constant to 1e-4: one value will do
    np.testing.assert_allclose(derived["CZ"], column(f, 63), rtol=2e-4)
    np.testing.assert_allclose(derived["qhat"], column(f, 72), rtol=1e-9)
    cm, sidpac = derived["Cm"], column(f, 65)
    rms = np.sqrt(np.mean((cm - sidpac) ** 2))
    assert rms < 0.1 * np.std(sidpac)
    assert np.corrcoef(cm, sidpac)[0, 1] > 0.99


def test_simulate_csv_gives_cz_from_its_load_factor(gff14, trim_40mps, tmp_path) -> None:
    """simulate's CSV has nz_g, not a_z: a_z = -g n_z (its definition in the observation
    model), so CZ still equals the aerodynamic model's; CX needs a_x, which it lacks."""
    from gffsim.flightdata.csvfile import read_csv

    run = simulate(gff14, trim_40mps, 2.0, elevator=doublet(math.radians(1.0), 0.5, 0.5))
    data = read_csv(run.to_csv(tmp_path / "run.csv"))
    derived = with_derived(data, gff14)
    truth = aero_coefficients(
        run.alpha_rad, run.pitch_rate_radps, run.airspeed_mps, run.elevator_rad, gff14
    )
    alpha = run.alpha_rad
    body_cz = -truth.lift * np.cos(alpha) - truth.drag * np.sin(alpha)
    np.testing.assert_allclose(derived["CZ"], body_cz, atol=1e-12)
    assert "a_z = -g nz_g" in derived.origins["CZ"]
    assert "CX not derived: no a_x_mps2 in the data" in derived.notes
    assert "CX" not in derived and "CL" not in derived
