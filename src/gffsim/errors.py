"""Exceptions and warnings of gffsim.

Every failure a user can cause is one of these. Each message is one line that names the file,
field, argument or residual at fault. The CLI maps :class:`InputError` (and its subclasses) to
exit code 2 and :class:`NoSolutionError` (and its subclasses) to exit code 1. Unusual but legitimate
input (a statically unstable aircraft, say) is a :class:`GffsimWarning`, which the CLI prints as one
line on stderr and goes on.
"""

from __future__ import annotations

__all__ = [
    "GffsimError",
    "GffsimWarning",
    "InputError",
    "ModelFileError",
    "NoSolutionError",
    "TrimError",
    "shown",
]


def shown(text: object, *, limit: int = 200) -> str:
    """User text made safe to echo inside a one-line message.

    Newlines, tabs and other control characters become their backslash escapes (``\\n``,
    ``\\x1b``), so that a key or file name can never split an error line or drive the terminal;
    text longer than ``limit`` characters is shortened with an ellipsis.

    Parameters
    ----------
    text
        What the user wrote (a key, a file name, a cell); converted with :func:`str`.
    limit
        Longest result kept, in characters.

    Returns
    -------
    str
        One printable line.
    """
    escaped = "".join(
        character if character.isprintable() else character.encode("unicode_escape").decode("ascii")
        for character in str(text)
    )
    return escaped if len(escaped) <= limit else escaped[: limit - 1] + "…"


class GffsimWarning(UserWarning):
    """Unusual but legitimate input, such as a statically unstable Cm_alpha (printed, not fatal)."""


class GffsimError(Exception):
    """Base class of every error that gffsim raises on purpose."""


class InputError(GffsimError, ValueError):
    """Unusable input: a bad argument, file or field (CLI exit code 2)."""


class ModelFileError(InputError):
    """An aircraft model file, or built-in aircraft name, that cannot be used."""


class NoSolutionError(GffsimError):
    """A well-formed request that has no physical solution (CLI exit code 1)."""


class TrimError(NoSolutionError):
    """A trim that cannot exist, or that the solver could not find.

    Parameters
    ----------
    message
        One line saying why, with the values involved.
    reason
        A short machine-readable tag: ``"alpha_above_range"``, ``"alpha_below_range"``,
        ``"thrust_above_max"``, ``"thrust_below_idle"``, ``"elevator_above_max"``,
        ``"elevator_below_min"``, ``"mach_above_model"``, ``"lift_above_max"`` (more lift than
        the lift table's C_L,max: ``value`` is the C_L needed, ``limit`` C_L,max) or
        ``"not_converged"``.
    value
        The value the trim would need, in SI units and radians (NaN when there is none).
    limit
        The limit it breaks, in SI units and radians (NaN when there is none).
    """

    def __init__(
        self, message: str, *, reason: str, value: float = float("nan"), limit: float = float("nan")
    ) -> None:
        super().__init__(message)
        self.reason = reason
        self.value = value
        self.limit = limit
