"""A pilot in the loop: an attitude, airspeed and altitude hold, or McRuer's crossover pilot.

:func:`design_pilot` designs the gains from the linear model at a trim
(:mod:`gffsim.pilot.design`); :func:`gffsim.simulate.simulate` flies them with ``pilot=``
(:mod:`gffsim.pilot.loop`). See docs/pilot.md.
"""

from gffsim.pilot.design import CROSSOVER, HOLD, Pilot, PilotDesign, design_pilot

__all__ = ["CROSSOVER", "HOLD", "Pilot", "PilotDesign", "design_pilot"]
