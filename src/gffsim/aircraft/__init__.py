"""Aircraft descriptions: the frozen model the core uses, and the TOML files that define it.

The model-file reader (:mod:`gffsim.aircraft.files`, which needs pydantic) is imported on first
use of one of its names (PEP 562), so ``gffsim.aircraft.model`` and the numeric core that uses it
load without it.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from gffsim.aircraft.model import AeroDerivatives, AeroTables, Aircraft, stack_aircraft

if TYPE_CHECKING:
    from gffsim.aircraft.files import (
        BUILTIN_AIRCRAFT,
        aircraft_to_data,
        load_aircraft,
        parse_aircraft,
        write_aircraft,
    )

_FROM_FILES = frozenset(
    {"BUILTIN_AIRCRAFT", "aircraft_to_data", "load_aircraft", "parse_aircraft", "write_aircraft"}
)

__all__ = [
    "BUILTIN_AIRCRAFT",
    "AeroDerivatives",
    "AeroTables",
    "Aircraft",
    "aircraft_to_data",
    "load_aircraft",
    "parse_aircraft",
    "stack_aircraft",
    "write_aircraft",
]


def __getattr__(name: str) -> Any:
    """Load a name of :mod:`gffsim.aircraft.files` on first use (PEP 562)."""
    if name in _FROM_FILES:
        value = getattr(importlib.import_module("gffsim.aircraft.files"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'gffsim.aircraft' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | _FROM_FILES)
