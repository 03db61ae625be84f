"""Trim envelope: both ends against hand calculations, the sweep, and its outputs."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from gffsim.analysis.envelope import trim_envelope
from gffsim.atmosphere import isa
from gffsim.errors import InputError

G = 9.80665
S, K = 0.92, 1 / (math.pi * 0.8 * 1.47**2 / 0.92)


def cl(alpha):
    return -0.0100 + 2.8648 * alpha


def cd(alpha):
    return 0.0250 + K * cl(alpha) ** 2


@pytest.fixture(scope="module")
def envelope(gff14):
    return trim_envelope(gff14, [0.0, 3000.0], n_points=21)


@pytest.mark.parametrize("index", [0, 1])
def test_low_end_is_where_alpha_reaches_its_limit(envelope, index):
    env = envelope.altitudes[index]
    # level flight at alpha_max: L + T sin(a) = W and T cos(a) = D give
    # q S (C_L + C_D tan(a)) = W, so V = sqrt(2 W / (rho S (C_L + C_D tan(a))))
    a = math.radians(16.0)
    rho = float(isa(env.altitude_m).density_kgpm3)
    v_low = math.sqrt(2 * 20.0 * G / (rho * S * (cl(a) + cd(a) * math.tan(a))))
    assert env.low_end.airspeed_mps == pytest.approx(v_low, rel=1e-7)
    assert env.low_end.reason == "alpha_above_range"
    assert env.trims[0].alpha_rad == pytest.approx(a, abs=1e-7)


@pytest.mark.parametrize("index", [0, 1])
def test_high_end_is_where_thrust_reaches_its_maximum(envelope, index):
    env = envelope.altitudes[index]
    rho = float(isa(env.altitude_m).density_kgpm3)
    # fixed-point iteration on the two force balances with T = 160 N, solved for V and alpha
    v, alpha = 100.0, 0.01
    for _ in range(200):
        qs = 0.5 * rho * v * v * S
        alpha = ((20.0 * G - 160.0 * math.sin(alpha)) / qs + 0.0100) / 2.8648
        v = math.sqrt(160.0 * math.cos(alpha) / (0.5 * rho * S * cd(alpha)))
    assert env.high_end.airspeed_mps == pytest.approx(v, rel=1e-7)
    assert env.high_end.reason == "thrust_above_max"
    assert env.trims[-1].thrust_N == pytest.approx(160.0, rel=1e-6)


def test_sweep_has_trims_and_modes_at_every_speed(envelope):
    env = envelope.altitudes[0]
    speeds = env.column("airspeed_mps")
    assert speeds.size == 21 and np.all(np.diff(speeds) > 0)
    assert np.all(env.short_period_zeta > 0) and np.all(env.short_period_wn_radps > 0)
    # the short-period frequency grows about linearly with speed (M_alpha ~ q)
    ratio = env.short_period_wn_radps[-1] / env.short_period_wn_radps[0]
    assert ratio == pytest.approx(speeds[-1] / speeds[0], rel=0.1)


def test_csv_and_plot(envelope, tmp_path):
    path = envelope.to_csv(tmp_path / "env.csv")
    with path.open(encoding="utf-8") as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == 2 * (21 + 2)
    assert rows[0]["trimmed"] == "False" and "alpha" in rows[0]["note"]
    assert rows[0]["alpha_rad"] == ""  # no value where no trim exists: never NaN
    assert rows[1]["trimmed"] == "True" and rows[1]["note"].startswith("low end")
    assert rows[1]["short_period_time_to_double_s"] == ""  # a stable short period
    assert float(rows[1]["alpha_rad"]) == pytest.approx(math.radians(16.0), abs=1e-7)
    assert "thrust" in rows[22]["note"]
    assert "nan" not in path.read_text().lower()
    figure = envelope.plot(tmp_path / "env.png")
    assert len(figure.axes) >= 6 and (tmp_path / "env.png").stat().st_size > 10_000


def test_an_altitude_where_nothing_trims(gff14):
    weak = gff14.replace(thrust_max_N=10.0)  # the minimum drag is about 25 N
    env = trim_envelope(weak, [0.0]).altitudes[0]
    assert env.trims == () and "no trim at any speed" in env.failure
    assert "thrust at max" in env.failure and "thrust_above_max" not in env.failure


def test_bad_requests(gff14):
    with pytest.raises(InputError, match="altitude_m"):
        trim_envelope(gff14, [25000.0])
    with pytest.raises(InputError, match="at least one altitude"):
        trim_envelope(gff14, [])


def test_failed_rows_hold_a_speed_that_was_tried_and_failed(envelope, gff14):
    from gffsim.errors import TrimError
    from gffsim.trim import trim

    env = envelope.altitudes[0]
    for end in (env.low_end, env.high_end):
        with pytest.raises(TrimError):
            trim(gff14, end.failing_airspeed_mps, env.altitude_m)
        assert abs(end.failing_airspeed_mps / end.airspeed_mps - 1) < 2e-9


def test_repr_is_one_line_per_altitude_with_the_ends(envelope):
    """The repr held every trim (an aircraft and 21 trims per altitude); now one line each,
    with the ends that the hand calculations above check."""
    text = repr(envelope)
    assert len(text.splitlines()) == 3 and len(text) < 400 and "TrimResult" not in text
    for env in envelope.altitudes:
        assert f"{env.low_end.airspeed_mps:.4g} to {env.high_end.airspeed_mps:.4g} m/s" in text
    assert "alpha at max below" in text and "alpha_above_range" not in text
    table = envelope._repr_markdown_()
    assert table.count("\n| ") == 3 and "| 3000 |" in table


@pytest.mark.parametrize(
    "change",
    [{"span_m": 1e-300}, {"span_m": 1e308}, {"mass_kg": 1e308}, {"cl_alpha_per_rad": 1e308}],
)
def test_extreme_aircraft_values_are_one_line_errors(gff14, change):
    """Before: ZeroDivisionError, OverflowError or scipy's 'function value is NaN' (exit 3)."""
    from gffsim.errors import GffsimError

    with pytest.raises(GffsimError) as caught:
        trim_envelope(gff14.replace(**change), [0.0], n_points=3)
    message = str(caught.value)
    assert "\n" not in message and "gff14" in message
    assert "plausible ranges" in message or "no trim" in message


def test_point_count_is_bounded(gff14):
    with pytest.raises(InputError, match="n_points = 100000 must be 2 to 2001"):
        trim_envelope(gff14, [0.0], n_points=100_000)


# every reason tag a TrimError can carry (gffsim.errors.TrimError)
REASON_TAGS = (
    "alpha_above_range",
    "alpha_below_range",
    "thrust_above_max",
    "thrust_below_idle",
    "elevator_above_max",
    "elevator_below_min",
    "mach_above_model",
    "not_converged",
    "lift_above_max",
)


def test_failed_rows_tell_the_boundary_from_the_trim_beside_it(envelope, tmp_path):
    """The failed row just below the low end read "no trim at 20.5092 m/s" next to a trimmed
    row that also printed as 20.5092 m/s (they are 1e-9 relative apart). Now both speeds are
    printed to 12 digits, differ, and the note says which boundary the row is."""
    import re

    path = envelope.to_csv(tmp_path / "env.csv")
    with path.open(encoding="utf-8") as stream:
        rows = list(csv.DictReader(stream))
    low_note, high_note = rows[0]["note"], rows[22]["note"]
    assert "just below the lowest trimmable speed" in low_note
    assert "just above the highest trimmable speed" in high_note
    for note, failed, trimmed in ((low_note, rows[0], rows[1]), (high_note, rows[22], rows[21])):
        printed = re.findall(r"(\d+\.\d+) m/s", note)
        assert len(printed) == 2 and printed[0] != printed[1]
        assert float(printed[0]) == pytest.approx(float(failed["airspeed_mps"]), rel=1e-11)
        assert float(printed[1]) == pytest.approx(float(trimmed["airspeed_mps"]), rel=1e-11)
    # the printed lowest trimmable speed is the hand-calculated alpha_max speed of
    # test_low_end_is_where_alpha_reaches_its_limit
    a = math.radians(16.0)
    v_low = math.sqrt(2 * 20.0 * G / (1.225 * S * (cl(a) + cd(a) * math.tan(a))))
    assert float(re.findall(r"(\d+\.\d+) m/s", low_note)[1]) == pytest.approx(v_low, rel=1e-4)


def test_notes_and_summaries_use_words_not_reason_tags(envelope, tmp_path):
    from gffsim.analysis.envelope import LIMIT_WORDS, limit_words

    assert set(LIMIT_WORDS) == set(REASON_TAGS)
    assert all("_" not in words for words in LIMIT_WORDS.values())
    text = envelope.to_csv(tmp_path / "env.csv").read_text(encoding="utf-8")
    shown = text + repr(envelope) + envelope._repr_markdown_()
    assert not [tag for tag in REASON_TAGS if tag in shown]
    assert "low end (lowest trimmable speed): alpha at max" in text
    assert "high end (highest trimmable speed): thrust at max" in text
    assert limit_words("mach_above_model") == "Mach 1" and limit_words("other") == "other"


def test_statically_unstable_aircraft_csv_has_no_nan(gff14, tmp_path):
    """Cm_alpha = +0.5 /rad: the short period is two real roots of opposite sign at every
    speed, with no omega_n or zeta. The CSV wrote "nan" there; now the fields are empty and
    the time to double, ln 2 / sigma of the growing root, is given."""
    import dataclasses

    unstable = gff14.replace(aero=dataclasses.replace(gff14.aero, cm_alpha_per_rad=0.5))
    envelope = trim_envelope(unstable, [0.0], n_points=3)
    path = envelope.to_csv(tmp_path / "unstable.csv")
    assert "nan" not in path.read_text(encoding="utf-8").lower()
    with path.open(encoding="utf-8") as stream:
        trimmed = [r for r in csv.DictReader(stream) if r["trimmed"] == "True"]
    env = envelope.altitudes[0]
    assert len(trimmed) == 3
    for row, roots in zip(trimmed, env.short_period_roots, strict=True):
        assert row["short_period_wn_radps"] == "" and row["short_period_zeta"] == ""
        sigma = max(r.real for r in roots)
        assert sigma > 0 and min(r.real for r in roots) < 0
        assert float(row["short_period_time_to_double_s"]) == pytest.approx(math.log(2) / sigma)
        assert float(row["phugoid_zeta"]) > 0  # the phugoid is still a damped oscillation
    assert "| - |" in envelope._repr_markdown_() and "nan" not in envelope._repr_markdown_()


# USSA 1976 Table I: density [kg/m^3] at geometric altitude [m]
USSA_DENSITY = {5000.0: 0.73612, 20000.0: 0.088910}


def _thrust_limited_speed(rho, thrust_N=160.0):
    """Level flight at thrust T: the two force balances solved for V and alpha (fixed point)."""
    v, alpha = 100.0, 0.01
    for _ in range(200):
        qs = 0.5 * rho * v * v * S
        alpha = ((20.0 * G - thrust_N * math.sin(alpha)) / qs + 0.0100) / 2.8648
        v = math.sqrt(thrust_N * math.cos(alpha) / (0.5 * rho * S * cd(alpha)))
    return v


def _thrust_at(rho, v):
    """Thrust for level flight at speed V (fixed point on alpha) [N]."""
    thrust, alpha, qs = 0.0, 0.0, 0.5 * rho * v * v * S
    for _ in range(200):
        alpha = ((20.0 * G - thrust * math.sin(alpha)) / qs + 0.0100) / 2.8648
        thrust = qs * cd(alpha) / math.cos(alpha)
    return thrust


def test_at_20_km_the_high_end_is_mach_1_with_thrust_to_spare(gff14):
    """The thrust limit does not lapse with altitude: at 20 km the high end is the speed of
    sound (216.65 K, USSA 1976) with about 91 N of the 160 N used."""
    env = trim_envelope(gff14, [20000.0], n_points=2).altitudes[0]
    speed_of_sound = math.sqrt(1.4 * 287.05287 * 216.65)
    assert env.high_end.reason == "mach_above_model"
    assert env.high_end.airspeed_mps == pytest.approx(speed_of_sound, rel=1e-7)
    thrust = _thrust_at(USSA_DENSITY[20000.0], speed_of_sound)
    assert thrust == pytest.approx(91.0, abs=0.5)
    assert env.trims[-1].thrust_N == pytest.approx(thrust, rel=1e-3)


def test_theory_md_states_the_envelope_and_that_thrust_does_not_lapse():
    """docs/theory.md's envelope figures against the hand calculations, and the warning that
    the high end at altitude is optimistic because the thrust limits do not lapse."""
    import re
    from pathlib import Path

    text = (Path(__file__).parents[2] / "docs" / "theory.md").read_text(encoding="utf-8")
    section = text[text.index("## Trim envelope") :]
    assert "do not lapse" in section and "optimistic" in section
    assert "sea-level static" in section and "no engine deck" in section
    high_5km = float(re.search(r"(\d+\.\d) m/s at 5 km", section).group(1))
    assert high_5km == pytest.approx(_thrust_limited_speed(USSA_DENSITY[5000.0]), abs=0.06)
    at_20km = re.search(r"up to (\d+\.\d) m/s with (\d+) N", section)
    assert float(at_20km.group(1)) == pytest.approx(math.sqrt(1.4 * 287.05287 * 216.65), abs=0.06)
    assert float(at_20km.group(2)) == pytest.approx(
        _thrust_at(USSA_DENSITY[20000.0], 295.07), abs=0.6
    )
