"""The FlightGear aircraft around a JSBSim export: ``<name>-set.xml``, pure text.

FlightGear finds an aircraft by its ``<name>-set.xml`` in a folder of ``--fg-aircraft``; the file
says which flight-dynamics model flies it (``<flight-model>jsb</flight-model>`` and
``<aero>``, the JSBSim file ``<name>.xml`` beside it). FlightGear writes the pilot's controls to
the JSBSim properties the export reads (``fcs/elevator-cmd-norm``, ``fcs/pitch-trim-cmd-norm``,
``fcs/throttle-cmd-norm``, ``fcs/aileron-cmd-norm``, ``fcs/rudder-cmd-norm``). No 3D model is
written (add one as ``<sim><model><path>``).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from gffsim.aircraft.model import Aircraft
    from gffsim.trim import TrimResult

__all__ = ["set_xml"]


def set_xml(aircraft: Aircraft, trim: TrimResult, *, name: str) -> str:
    """FlightGear's ``<name>-set.xml`` for the JSBSim model ``name``.

    Parameters
    ----------
    aircraft
        The aircraft (its name and description).
    trim
        The trim of the export: its airspeed [m/s] and altitude [m] are suggested as the
        ``--in-air`` start in the description.
    name
        The JSBSim model name (``<name>.xml`` beside this file).

    Returns
    -------
    str
        The XML text.
    """
    root = ET.Element("PropertyList")
    sim = ET.SubElement(root, "sim")
    description = (
        f"{aircraft.name} (gffsim export): longitudinal model of the paper (COB-2021-1010); "
        f"trimmed at {trim.airspeed_mps:g} m/s and {trim.altitude_m:g} m"
    )
    for tag, text in (
        ("description", description),
        ("long-description", str(aircraft.description)),
        ("author", "gffsim export jsbsim"),
        ("status", "alpha"),
        ("flight-model", "jsb"),
        ("aero", name),
    ):
        ET.SubElement(sim, tag).text = text
    ET.indent(root, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
