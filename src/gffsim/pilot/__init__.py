"""A pilot in the loop: an attitude, airspeed and altitude hold, or McRuer's crossover pilot.

:func:`design_pilot` designs the gains from the linear model at a trim
(:mod:`gffsim.pilot.design`); :func:`gffsim.simulate.simulate` flies them with ``pilot=``
(:mod:`gffsim.pilot.loop`), :func:`gffsim.pilot.batch.fly_batch_piloted` a batch of them. See
docs/pilot.md. The names load on first use (PEP 562), so the command line reads
:mod:`gffsim.pilot.ranges` without loading scipy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from gffsim._lazy import install

__all__ = ["CROSSOVER", "HOLD", "Pilot", "PilotDesign", "design_pilot"]

if TYPE_CHECKING:  # what the names are, for type checkers and IDEs
    from gffsim.pilot.design import CROSSOVER, HOLD, Pilot, PilotDesign, design_pilot

install(__name__, {name: "gffsim.pilot.design" for name in __all__})
