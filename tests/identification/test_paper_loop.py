"""The paper's loop section: the truth is Table 2 moved by the stated factors, still air
recovers it, light turbulence shows the bias of unmeasured gusts."""

from __future__ import annotations

import re

import pytest

import gffsim
from gffsim.identification.paper_loop import FIGURE, LOOP_FACTORS, paper_section


@pytest.fixture(scope="module")
def section(tmp_path_factory):
    folder = tmp_path_factory.mktemp("loop")
    text, files = paper_section(folder, gffsim.load_aircraft("gff14"))
    return text, files


def rows(text: str, heading: str) -> dict[str, list[str]]:
    part = text.split(f"### {heading}")[1].split("###")[0]
    table = {}
    for line in part.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if cells[0] in LOOP_FACTORS:
            table[cells[0]] = cells[1:]
    return table


def test_the_truth_is_table_2_moved_by_the_factors(section):
    text, files = section
    assert files["fig_identification"].name == FIGURE
    assert files["fig_identification"].read_bytes()[:4] == b"\x89PNG"
    table = rows(text, "Still air")
    assert set(table) == set(LOOP_FACTORS)
    # Table 2 of the paper (COB-2021-1010), as printed in the model file
    table_2 = {"CD0": 0.025, "CL0": -0.01, "Cm0": 0.0424, "Cm_alpha_per_rad": -0.0121}
    table_2 |= {"Cm_q_per_rad": -1.56, "Cm_delta_e_per_rad": -0.3}
    for name, prior in table_2.items():
        assert float(table[name][0]) == pytest.approx(prior)
        assert float(table[name][1]) == pytest.approx(prior * LOOP_FACTORS[name], rel=1e-4)
    assert "held at the wind-tunnel value of the model file (2.8648 /rad)" in text


def test_still_air_recovers_the_truth_and_turbulence_biases_it(section):
    text, _ = section
    still = [abs(float(r[5])) for r in rows(text, "Still air").values()]
    windy = [abs(float(r[5])) for r in rows(text, "Light turbulence").values()]
    assert max(still) < 3.0  # within 3 standard errors, each
    assert max(windy) > max(still)
    # each identified value is the truth plus its stated error times the stated z
    for name, r in rows(text, "Still air").items():
        truth, value = float(r[1]), float(r[2])
        larger = max(float(r[3]), float(r[4]))
        assert (value - truth) / larger == pytest.approx(float(r[5]), abs=0.1), name
    assert re.search(r"In still air the largest error is \d\.\d standard errors", text)
