"""Shared fixtures: the built-in GFF, its trim at the reference condition of `gffsim paper`, and
the validation data we did not write (found through GFFSIM_SHARED, default ../shared)."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import pytest

from gffsim.aircraft import Aircraft, load_aircraft
from gffsim.trim import TrimResult, trim

PROJECT = Path(__file__).resolve().parents[1]


def shared_path() -> Path:
    """The shared folder: $GFFSIM_SHARED, or ../shared from the project root."""
    return Path(os.environ.get("GFFSIM_SHARED", PROJECT.parent / "shared"))


@pytest.fixture(scope="session")
def gff14() -> Aircraft:
    return load_aircraft("gff14")


@pytest.fixture(scope="session")
def trim_40mps(gff14: Aircraft) -> TrimResult:
    """Level trim at 40 m/s and 100 m (gffsim.paper.PAPER_CONDITION, used throughout the tests)."""
    return trim(gff14, airspeed_mps=40.0, altitude_m=100.0)


@pytest.fixture(scope="session")
def validation_file() -> Callable[[str], Path]:
    """``validation_file("twin-otter/totter_lon_020213f1_018.mat")``: the path of a file of the
    shared validation data, or a skip that says where it was looked for."""

    def find(relative: str) -> Path:
        path = shared_path() / "validation" / relative
        if not path.is_file():
            pytest.skip(
                f"validation data {relative} not found under {shared_path()} "
                "(set GFFSIM_SHARED to the shared folder)"
            )
        return path

    return find
