"""A pilot in the loop: an attitude, airspeed and altitude hold, or McRuer's crossover pilot.

:func:`design_pilot` designs the gains from the linear model at a trim
(:mod:`gffsim.pilot.design`); :func:`gffsim.simulate.simulate` flies them with ``pilot=``
(:mod:`gffsim.pilot.loop`). See docs/pilot.md. The names load on first use (PEP 562), so the
command line can read :mod:`gffsim.pilot.ranges` without scipy.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["CROSSOVER", "HOLD", "Pilot", "PilotDesign", "design_pilot"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        return getattr(importlib.import_module("gffsim.pilot.design"), name)
    raise AttributeError(f"module 'gffsim.pilot' has no attribute {name!r}")
