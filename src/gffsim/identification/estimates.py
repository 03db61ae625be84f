"""An estimated parameter with its standard errors: what every identification method gives."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Estimate"]


@dataclass(frozen=True)
class Estimate:
    """One estimated parameter with its standard errors (in the parameter's own unit).

    Attributes
    ----------
    value
        The estimate.
    std_error
        The standard error corrected for colored residuals (SIDPAC ``m_colores``/``r_colores``);
        equal to ``std_error_white`` when no correction was asked for.
    std_error_white
        The Cramér-Rao (white-residual) standard error.
    """

    value: float
    std_error: float
    std_error_white: float
