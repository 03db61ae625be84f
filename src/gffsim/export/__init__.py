"""The aircraft outside gffsim: JSBSim flight-dynamics files and the FlightGear aircraft file.

- :mod:`gffsim.export.jsbsim`: the JSBSim aircraft (``<name>.xml``, its engine files and the
  ``reset00.xml`` initial conditions at a gffsim trim), as text;
- :mod:`gffsim.export.flightgear`: the FlightGear ``<name>-set.xml`` that points at it;
- :mod:`gffsim.export.folder`: the folder that holds them, written all or none.

The text builders are pure (an aircraft and a trim in, XML text out); only
:mod:`gffsim.export.folder` touches the disk. Nothing here imports jsbsim.
"""

from __future__ import annotations
