"""Pieces every command-line module shares (no physics)."""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import click

from gffsim.errors import InputError, NoSolutionError, shown
from gffsim.fileio import check_name_length, check_regular_target

__all__ = [
    "COLUMN_MAP_OPTION",
    "FiniteFloat",
    "OutputPlan",
    "figure_path",
    "first_non_finite",
    "json_text",
    "output_path",
]


class FiniteFloat(click.FloatRange):
    """A float option with a range that also refuses NaN and infinity.

    ``click.FloatRange`` lets NaN through, since every comparison with NaN is false. Give the
    plausible range of the quantity; the message names the option and the range.

    Parameters
    ----------
    min, max
        Bounds, in the option's own unit; None for none.
    min_open, max_open
        Whether the bound itself is excluded.
    """

    name = "float"

    def __init__(
        self,
        min: float | None = None,  # click's own argument names
        max: float | None = None,
        *,
        min_open: bool = False,
        max_open: bool = False,
    ) -> None:
        super().__init__(min=min, max=max, min_open=min_open, max_open=max_open, clamp=False)

    def _describe_range(self) -> str:
        """The range for the help, or "finite" without bounds (click would say x<=None)."""
        if self.min is None and self.max is None:
            return "finite"
        return super()._describe_range()

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        """Parse ``value`` as a finite float within the range (click's hook)."""
        number = float(click.FLOAT.convert(value, param, ctx))
        if not math.isfinite(number):
            self.fail(f"{shown(value)} is not a finite number.", param, ctx)
        return super().convert(number, param, ctx)


_PROBE_PREFIX = ".gffsim-"


def output_path(
    option: str,
    path: str,
    *,
    inputs: Sequence[str | Path] = (),
    others: Sequence[Path | None] = (),
) -> Path:
    """Check an output path before any work is done.

    The folder must exist and take a new file (a probe file is made there and removed), the name
    must fit the file system, and the target must be neither a folder nor an existing non-regular
    file (a device, FIFO or socket), nor one of the inputs or other outputs.

    Parameters
    ----------
    option
        The option that named it, for the error message (``"--out"``).
    path
        The path given.
    inputs
        Input files (or names) of the same command; an output may never overwrite one.
    others
        Outputs already checked for the same command; two outputs may not share a path.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    InputError
        Naming the option and the path.
    """
    where = f"{option} {shown(path)}"
    if "\0" in path:
        raise InputError(f"{where}: a path cannot contain a NUL byte")
    target = Path(path)
    if not path or target.name in ("", ".", ".."):
        raise InputError(f"{where}: give a file name")
    parent = target.parent
    if not parent.exists():
        raise InputError(f"{where}: the folder {shown(parent)} does not exist")
    if not parent.is_dir():
        raise InputError(f"{where}: {shown(parent)} is not a folder")
    check_name_length(target, label=option)
    check_regular_target(target, label=option)
    for source in inputs:
        if Path(source).is_file() and target.resolve() == Path(source).resolve():
            raise InputError(f"{where}: would overwrite an input file")
    for other in others:
        if other is not None and target.resolve() == other.resolve():
            raise InputError(f"{where}: is also another output of this command")
    try:
        handle, probe = tempfile.mkstemp(dir=parent, prefix=_PROBE_PREFIX)
    except OSError as error:
        raise InputError(f"{where}: cannot write in {shown(parent)} ({error.strerror})") from None
    os.close(handle)
    os.unlink(probe)
    return target


def figure_path(
    option: str,
    path: str,
    *,
    inputs: Sequence[str | Path] = (),
    others: Sequence[Path | None] = (),
) -> Path:
    """:func:`output_path` for a figure, whose suffix must be a format matplotlib writes.

    Parameters
    ----------
    option
        The option that named it (``"--plot"``).
    path
        The path given.
    inputs
        Input files of the same command.
    others
        Outputs already checked for the same command.

    Returns
    -------
    pathlib.Path
    """
    target = output_path(option, path, inputs=inputs, others=others)
    from matplotlib.backend_bases import FigureCanvasBase

    formats = FigureCanvasBase.get_supported_filetypes()
    if target.suffix.lstrip(".").lower() not in formats:
        raise InputError(
            f"{option} {shown(path)}: unknown figure format {shown(target.suffix)!r}; "
            f"use one of {', '.join('.' + f for f in sorted(formats))}"
        )
    return target


def first_non_finite(data: object, where: str = "") -> tuple[str, float] | None:
    """The first non-finite number in JSON-ready data.

    Parameters
    ----------
    data
        Dicts, lists, tuples, numbers, strings and None.
    where
        The key path of ``data`` itself (empty at the top).

    Returns
    -------
    tuple of (str, float) or None
        The dotted key path (``"modes.short_period.wn_radps"``, ``"rows[3]"``) and the value, or
        None when every number is finite.
    """
    if isinstance(data, float):
        return None if math.isfinite(data) else (where or "the value", data)
    items: Iterator[tuple[str, object]]
    if isinstance(data, dict):
        items = ((f"{where}.{key}" if where else str(key), value) for key, value in data.items())
    elif isinstance(data, list | tuple):
        items = ((f"{where}[{index}]", value) for index, value in enumerate(data))
    else:
        return None
    for path, value in items:
        found = first_non_finite(value, path)
        if found is not None:
            return found
    return None


def _column_map(
    context: click.Context, parameter: click.Parameter, texts: tuple[str, ...]
) -> dict[str, tuple[str, str | None]] | None:
    """``--map`` entries parsed (:func:`gffsim.flightdata.csvfile.parse_column_map`), or None."""
    if not texts:
        return None
    from gffsim.flightdata.csvfile import parse_column_map  # only when a map is given

    return parse_column_map(texts)


COLUMN_MAP_OPTION = click.option(
    "--map",
    "column_map",
    multiple=True,
    metavar="CHANNEL=COLUMN[:UNIT]",
    callback=_column_map,
    help="For a CSV whose columns are not gffsim's: e.g. alpha_rad=AOA:deg (repeat).",
)
"""``--map``, the column map of a CSV that is not gffsim's (the identify commands'): the
command receives it parsed, a dict channel -> (column, unit), or None."""


def json_text(data: object, *, what: str = "the result") -> str:
    """Indented JSON of ``data``, refusing NaN and infinity (they are not JSON).

    Parameters
    ----------
    data
        JSON-ready data (dicts, lists, numbers, strings, None).
    what
        What is printed, for the message (``"trim --json"``).

    Raises
    ------
    NoSolutionError
        Naming the key whose value is not finite; nothing is printed.
    """
    found = first_non_finite(data)
    if found is not None:
        key, value = found
        raise NoSolutionError(
            f"{what}: {key} is {value:g}, which JSON cannot hold; no JSON written"
        )
    return json.dumps(data, indent=2, allow_nan=False)


class OutputPlan:
    """The outputs of one command, checked before the work and written all or none.

    Parameters
    ----------
    inputs
        The command's input files (or names); no output may overwrite one.

    Examples
    --------
    >>> plan = OutputPlan(inputs=[model_file])                      # doctest: +SKIP
    >>> csv_out = plan.file("--out", out)                           # doctest: +SKIP
    >>> png_out = plan.figure("--plot", plot)                       # doctest: +SKIP
    >>> ...  # the work                                             # doctest: +SKIP
    >>> with plan.writing() as staged:                              # doctest: +SKIP
    ...     result.to_csv(staged(csv_out)); result.plot(staged(png_out))
    """

    def __init__(self, inputs: Sequence[str | Path | None] = ()) -> None:
        self._inputs = [Path(item) for item in inputs if item is not None]
        self._targets: list[Path] = []
        self.written: list[Path] = []
        """Destinations written by :meth:`writing`, in the order they were planned."""

    def file(self, option: str, path: str | Path | None) -> Path | None:
        """Check an output file named by ``option``; None passes through.

        Parameters
        ----------
        option
            The option that named it (``"--out"``).
        path
            The path given, or None when the option was not used.

        Returns
        -------
        pathlib.Path or None
        """
        return self._add(option, path, output_path)

    def figure(self, option: str, path: str | Path | None) -> Path | None:
        """:meth:`file` for a figure, whose suffix must be a format matplotlib writes.

        Parameters
        ----------
        option
            The option that named it (``"--plot"``).
        path
            The path given, or None.

        Returns
        -------
        pathlib.Path or None
        """
        return self._add(option, path, figure_path)

    def _add(self, option: str, path: str | Path | None, check: Callable[..., Path]) -> Path | None:
        if path is None:
            return None
        target = check(option, str(path), inputs=self._inputs, others=self._targets)
        self._targets.append(target)
        return target

    @contextmanager
    def writing(self) -> Iterator[Callable[[Path], Path]]:
        """Stage every output in a temporary file; rename them all into place only on success.

        Yields
        ------
        callable
            ``staged(destination) -> temporary path`` for each planned destination. When the
            block raises, every temporary file is removed and no destination is touched.
        """
        staged: dict[Path, Path] = {}

        def temporary_for(destination: Path) -> Path:
            if destination not in self._targets:
                raise ValueError(f"{destination} was not planned")  # a programming error
            if destination not in staged:
                handle, name = tempfile.mkstemp(
                    dir=destination.parent, prefix=_PROBE_PREFIX, suffix=destination.suffix
                )
                os.close(handle)
                staged[destination] = Path(name)
            return staged[destination]

        try:
            yield temporary_for
            for destination in self._targets:
                if destination in staged:
                    check_regular_target(destination)
            for destination in self._targets:
                if destination in staged:
                    os.chmod(staged[destination], 0o644)
                    os.replace(staged[destination], destination)
                    self.written.append(destination)
        except OSError as error:  # a full disk, a folder removed meanwhile: one line, not a trace
            where = f" {shown(error.filename)}" if error.filename else ""
            done = "nothing was written" if not self.written else "some outputs were written"
            raise InputError(
                f"cannot write the outputs{where} ({error.strerror or error}); {done}"
            ) from None
        finally:
            for temporary in staged.values():
                temporary.unlink(missing_ok=True)
