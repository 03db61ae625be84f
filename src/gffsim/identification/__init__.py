"""System identification: equation-error, output-error, frequency domain and input design.

The methods follow NASA's SIDPAC (E. A. Morelli) and Klein & Morelli, *Aircraft System
Identification* (AIAA 2006). The names below are loaded on first use (PEP 562).
"""

from __future__ import annotations

from gffsim._lazy import install

# public name -> the module that owns it
_SOURCES: dict[str, str] = {}

__all__: list[str] = []

install(__name__, _SOURCES)
