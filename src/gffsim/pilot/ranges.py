"""The pilot's defaults and documented ranges (light: the command line reads them at start)."""

from __future__ import annotations

__all__ = [
    "BANDWIDTH_RANGE_RADPS",
    "DAMPING_RANGE",
    "DEFAULT_CROSSOVER_RADPS",
    "DEFAULT_DAMPING",
    "DEFAULT_DELAY_S",
    "DEFAULT_HANDS_OFF_S",
    "DEFAULT_HOLD_BANDWIDTH_RADPS",
    "DEFAULT_RATE_HZ",
    "DELAY_RANGE_S",
    "RATE_RANGE_HZ",
]

DEFAULT_HOLD_BANDWIDTH_RADPS = 2.5
"""Attitude bandwidth of the hold [rad/s]: near the GFF's short-period frequency (2.7 rad/s
at 40 m/s) and an eighth of its servo's (20 rad/s), as an FBWA pitch loop is tuned."""
DEFAULT_CROSSOVER_RADPS = 3.0
"""Crossover frequency of the McRuer pilot [rad/s] (McRuer & Krendel 1974: 2-5 rad/s in
attitude tasks)."""
DEFAULT_DELAY_S = 0.2
"""The pilot's effective time delay [s] (McRuer & Krendel 1974: 0.2-0.3 s)."""
DEFAULT_DAMPING = 0.7
DEFAULT_RATE_HZ = 50.0
"""Loop rate [Hz] (ArduPlane runs its attitude loops at 50 Hz and more)."""
DEFAULT_HANDS_OFF_S = 3.0
"""How long the pilot stays hands-off after the manoeuvre's last switch [s]."""
BANDWIDTH_RANGE_RADPS = (1.0, 6.0)
DAMPING_RANGE = (0.4, 0.95)
RATE_RANGE_HZ = (20.0, 400.0)
DELAY_RANGE_S = (0.0, 0.4)
