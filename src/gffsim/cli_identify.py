"""``gffsim identify``: system identification from flight data.

Each method is its own command module, imported when it runs: ``regress`` (equation-error),
``output-error`` (maximum likelihood on the equations of motion) and ``transfer-function``
(frequency domain). This module only gathers them, so ``gffsim identify --help`` stays fast.
"""

from __future__ import annotations

import click

from gffsim.cli import LazyGroup

_IDENTIFY_COMMANDS: dict[str, tuple[str, str, str]] = {
    "regress": (
        "gffsim.cli_identify_regress",
        "regress",
        "Equation-error regression of a coefficient on flight data DATA.",
    ),
    "output-error": (
        "gffsim.cli_identify_output_error",
        "output_error",
        "Output-error maximum likelihood on the equations of motion; --update-aircraft.",
    ),
    "transfer-function": (
        "gffsim.cli_identify_transfer_function",
        "transfer_function",
        "Transfer-function fit in the frequency domain (wn, zeta of the short period).",
    ),
}


@click.group(cls=LazyGroup, lazy=_IDENTIFY_COMMANDS)
def identify() -> None:
    """System identification from flight data: regression, output-error, transfer function.

    DATA is a simulate CSV (its measured *_meas columns used where present), any CSV with a
    column map (--map), Parquet, an ArduPilot .bin or a PX4 .ulg. The aerodynamic derivatives
    of the model file are estimated by equation-error regression, output-error maximum
    likelihood (wind-tunnel values held fixed where wanted) or a transfer-function fit, with
    standard errors corrected for colored residuals.
    """
