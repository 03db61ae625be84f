"""``gffsim aircraft``: the built-in aircraft, their parameters, and a model file to start from.

No physics here: :mod:`gffsim.aircraft.files` reads and validates the files. Registered on the
``gffsim`` group by ``cli.add_command(aircraft)``.
"""

from __future__ import annotations

import re
import tomllib
from importlib import resources
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

import click
import tomli_w

from gffsim.aircraft.files import (
    BUILTIN_AIRCRAFT,
    AircraftFile,
    builtin_text,
    load_aircraft,
    parse_aircraft,
    read_aircraft_file,
)
from gffsim.cli_common import OutputPlan
from gffsim.errors import InputError, shown
from gffsim.tomlfiles import schema_fields

__all__ = ["aircraft", "parameter_rows"]


@click.group("aircraft")
def aircraft() -> None:
    """The built-in aircraft and their model files.

    \b
    gffsim aircraft list                          the built-in aircraft
    gffsim aircraft show gff14                    every parameter, with units, ranges, sources
    gffsim aircraft export gff14 --to my.toml     a model file to edit, comments and all
    """


@aircraft.command("list", short_help="The built-in aircraft, one line each.")
def list_aircraft() -> None:
    """List the built-in aircraft, one line each: name and description."""
    width = max(len(name) for name in BUILTIN_AIRCRAFT)
    for name in BUILTIN_AIRCRAFT:
        click.echo(f"{name:<{width}}  {shown(load_aircraft(name).description, limit=500)}")


def _value(data: dict[str, Any], dotted: str) -> Any:
    node: Any = data
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


_WHOLE_LIST_CHARACTERS = 20
"""A list whose text is longer than this is shown as a summary (count and extent)."""
_LIST_UNIT_SUFFIXES = {"_deg": "deg", "_us": "us"}


def _list_summary(dotted: str, value: list[Any]) -> str:
    """A list field as ``show`` prints it: whole when short, else its size and extent.

    ``[1100.0, 1500.0, 1900.0]`` stays as it is; a wind-tunnel table of 17 alphas becomes
    ``17 values, -0.00164 to 16.2 deg`` and a C_m(alpha, elevator) table ``17 rows x 5,
    -0.1 to 0.08``, so that the field names keep their column at 80 characters.
    """
    text = str(value)
    if len(text) <= _WHOLE_LIST_CHARACTERS:
        return text
    rows = [row for row in value if isinstance(row, list)]
    numbers = [v for row in (rows or [value]) for v in row if isinstance(v, int | float)]
    size = f"{len(value)} rows x {len(rows[0])}" if rows else f"{len(value)} values"
    if not numbers:
        return size
    unit = next((u for end, u in _LIST_UNIT_SUFFIXES.items() if dotted.endswith(end)), "")
    return f"{size}, {_compact(min(numbers))} to {_compact(max(numbers))} {unit}".strip()


def _compact(value: float) -> str:
    """Three significant digits, whole numbers from 100 on (``1100``, not ``1.1e+03``)."""
    return f"{value:.0f}" if 100 <= abs(value) < 1e7 else f"{value:.3g}"


def parameter_rows(data: dict[str, Any]) -> list[dict[str, str]]:
    """The rows of ``gffsim aircraft show``: every field present in a validated model file.

    Parameters
    ----------
    data
        The TOML tables of a model file that validates (:func:`gffsim.aircraft.parse_aircraft`).

    Returns
    -------
    list of dict
        One dict per field, in file order, with keys ``field`` (``"mass.mass_kg"``), ``value``
        (as in the file: degrees for ``_deg`` fields; a long list, such as a wind-tunnel table,
        as its size and extent: ``17 values, -0.00164 to 16.2 deg``, ``17 rows x 5, -0.1 to
        0.08``), ``unit``, ``range`` (the plausible range in the field's unit, empty for text
        and lists) and ``source`` (from ``[sources]``, empty when the file gives none).
    """
    sources = data.get("sources", {})
    rows = []
    for field in schema_fields(AircraftFile):
        dotted, bounds = field.name, field.range
        value = _value(data, dotted)
        if value is None or dotted == "sources":
            continue
        table = dotted.rsplit(".", 1)[0]
        if isinstance(value, list):
            text = _list_summary(dotted, value)
        else:
            text = f"{value:.6g}" if isinstance(value, int | float) else str(value)
        rows.append(
            {
                "field": dotted,
                "value": text,
                "unit": bounds.unit if bounds else "",
                "range": bounds.text(unit=False) if bounds else "",
                "source": sources.get(dotted, sources.get(table, "")),
            }
        )
    return rows


@aircraft.command("show", short_help="Every parameter, with its unit, range and source.")
@click.argument("name_or_path", metavar="NAME|PATH")
def show(name_or_path: str) -> None:
    """Every parameter of a built-in aircraft or a model file, with units, ranges and sources.

    Values are as in the file: angles in degrees, derivatives per radian. The range is the
    plausible range a value must lie in to load. A long list, such as a wind-tunnel table, is
    shown as its size and extent (17 values, -0.00164 to 16.2 deg); the file holds each value.
    """
    from rich import box
    from rich.console import Console, Group
    from rich.markup import escape
    from rich.padding import Padding
    from rich.table import Table
    from rich.text import Text

    origin, data = read_aircraft_file(name_or_path)
    plane = parse_aircraft(data, origin=origin)
    console = Console(highlight=False)
    console.print(f"[bold]{escape(shown(plane.name))}[/bold]: {escape(shown(plane.description))}")
    console.print(escape(f"from {origin}; angles in degrees, derivatives per radian"))
    rows = [row for row in parameter_rows(data) if not row["field"].startswith("aircraft.")]
    # the field names keep their width (the sources wrap under them, a long range at its
    # spaces); a value, a list's summary included, stays on one line
    names = [len(row["field"].rsplit(".", 1)[1]) for row in rows]
    names += [len(f"[{row['field'].rsplit('.', 1)[0]}]") for row in rows]
    values = max(len(f"{row['value']} {row['unit']}".strip()) for row in rows)
    ranges = max(len(row["range"]) for row in rows)
    spare = console.width - values - ranges - 6  # a separator and two pads between columns
    table = Table(box=box.SIMPLE_HEAD, show_edge=False, pad_edge=False)
    table.add_column("field and its source", overflow="fold", width=max(*names, spare))
    table.add_column("value", no_wrap=True)
    table.add_column("plausible range", overflow="fold")
    current = ""
    for row in rows:  # name and description head the table
        section, key = row["field"].rsplit(".", 1)
        if section != current:
            table.add_row(f"[bold]\\[{escape(section)}][/bold]", "", "")
            current = section
        value = f"{row['value']} {row['unit']}".strip()
        source = shown(row["source"], limit=2000) if row["source"] else "(no source given)"
        cell = Group(Text(key), Padding(Text(source, style="dim"), (0, 0, 0, 2)))
        table.add_row(cell, Text(shown(value)), Text(row["range"]))
    console.print(table)
    loading_kgpm2 = plane.mass_kg / plane.wing_area_m2
    console.print(
        f"aspect ratio b^2/S = {plane.aspect_ratio:.3f}, wing loading m/S = {loading_kgpm2:.2f} "
        "kg/m^2 (derived)"
    )


def _renamed(text: str, new_name: str) -> str:
    """The model-file text with the ``name`` of its ``[aircraft]`` table replaced."""
    table = re.search(r"^\[aircraft\][ \t]*$", text, flags=re.MULTILINE)
    line = re.compile(r"^name[ \t]*=.*$", flags=re.MULTILINE)
    found = line.search(text, table.end()) if table else None
    if found is None:  # every shipped file has it; a safeguard, not a user error
        raise InputError("--name: this built-in file has no [aircraft] name line to replace")
    return text[: found.start()] + tomli_w.dumps({"name": new_name}).strip() + text[found.end() :]


def _package_version() -> str:
    try:
        return version("gffsim")
    except PackageNotFoundError:  # pragma: no cover - a source tree without install
        return "unknown"


@aircraft.command("export", short_help="Write a built-in model file to edit, comments and all.")
@click.argument("name", metavar="NAME")
@click.option(
    "--to",
    "to",
    required=True,
    metavar="FILE",
    help="The model file to write (.toml). An existing file is kept unless --force is given.",
)
@click.option(
    "--name",
    "new_name",
    metavar="TEXT",
    help="The copy's own [aircraft] name (one line, at most 80 characters). "
    "Default: the --to file name without .toml, so that the copy never passes for the built-in.",
)
@click.option("--force", is_flag=True, help="Replace an existing regular file at --to.")
def export(name: str, to: str, new_name: str | None, force: bool) -> None:
    """Write the model file of a built-in aircraft, comments and all, ready to edit.

    The file is the shipped text (with its comments and [sources]), headed by one comment line
    saying where it came from. Edit it and pass its path:

    \b
    gffsim trim --aircraft my.toml --airspeed 40 --altitude 100

    The file is written atomically; an existing file is never replaced without --force, and a
    device, pipe or folder never.
    """
    shipped = builtin_text(name)  # refuses a name that is not built in
    library_file = resources.files("gffsim.aircraft") / "library" / f"{name}.toml"
    plan = OutputPlan(inputs=[Path(str(library_file))])
    target = plan.file("--to", to)
    assert target is not None  # --to is required
    if target.suffix.lower() != ".toml":
        raise InputError(f"--to {shown(to)}: a model file must end in .toml")
    if target.exists() and not force:
        raise InputError(f"--to {shown(to)}: exists already; give --force to replace it")
    named_by = "--name"
    if new_name is None:  # a copy with the built-in's name would pass for it in reports
        new_name, named_by = target.stem, "--to"
    text = _renamed(shipped, new_name)
    header = (
        f"# Exported by `gffsim aircraft export {name}` (gffsim {_package_version()}) from the "
        f"built-in aircraft '{name}'.\n"
    )
    text = header + text
    # it must load before it is written; a bad --name is refused naming the option
    try:
        parse_aircraft(tomllib.loads(text), origin=f"--to {shown(to)}")
    except InputError as error:
        if "aircraft.name" in str(error):
            detail = str(error).split("aircraft.name: ", 1)[-1]
            if named_by == "--name":
                raise InputError(f"--name {shown(new_name)}: {detail}") from None
            raise InputError(
                f"--to {shown(to)}: its name cannot be the aircraft's name ({detail}); give --name"
            ) from None
        raise
    with plan.writing() as staged:
        staged(target).write_text(text, encoding="utf-8", newline="\n")
    for path in plan.written:
        click.echo(f"wrote {path}")
    click.echo(f"edit it, then: gffsim trim --aircraft {target} --airspeed 40 --altitude 100")
