"""``gffsim export``: the aircraft for other simulators (JSBSim, FlightGear, ArduPilot SITL).

No physics here: it trims with :func:`gffsim.trim.trim`, builds the files with
:mod:`gffsim.export.jsbsim` and writes them with :mod:`gffsim.export.folder`. Importing this
module loads neither scipy, numba nor jsbsim.
"""

from __future__ import annotations

from pathlib import Path

import click
from click.core import ParameterSource

from gffsim.cli import _aircraft_option, _Deferred, _trim_point
from gffsim.cli_common import FiniteFloat
from gffsim.errors import TrimError, shown

__all__ = ["export"]


@click.group("export", invoke_without_command=True)
@click.pass_context
def export(context: click.Context) -> None:
    """The aircraft for other simulators: JSBSim, FlightGear and ArduPilot SITL."""
    if context.invoked_subcommand is None:  # plain `gffsim export`: the help
        click.echo(context.get_help())


@export.command("jsbsim")
@click.option(
    "--aircraft", cls=_Deferred, resolve=_aircraft_option, show_default=True, metavar="NAME|PATH"
)
@click.option(
    "--to",
    "folder",
    required=True,
    metavar="DIR",
    help="New folder (or an empty one) to write: DIR/aircraft/NAME/NAME.xml and the rest.",
)
@_trim_point(" of reset00.xml")
@click.option(
    "--name",
    "model_name",
    metavar="NAME",
    help="JSBSim model name (letters, digits, _ - .); default the aircraft's name.",
)
@click.option(
    "--latitude",
    "latitude_deg",
    type=FiniteFloat(-90, 90),
    default=45.8,
    show_default=True,
    metavar="DEG",
    help="Latitude of reset00.xml [deg], -90 to 90. The default is where JSBSim's gravity is "
    "g0, gffsim's (so gffsim's trim is a trim there).",
)
@click.option(
    "--longitude",
    "longitude_deg",
    type=FiniteFloat(-180, 180),
    default=0.0,
    show_default=True,
    metavar="DEG",
    help="Longitude of reset00.xml [deg], -180 to 180.",
)
@click.option(
    "--flat-earth",
    is_flag=True,
    help="Give the model gffsim's flat, still Earth with gravity g0 instead of JSBSim's round, "
    "rotating one (for comparisons with gffsim; not for ArduPilot SITL or FlightGear).",
)
def jsbsim_command(
    aircraft: str,
    folder: str,
    airspeed_mps: float,
    altitude_m: float,
    model_name: str | None,
    latitude_deg: float,
    longitude_deg: float,
    flat_earth: bool,
) -> None:
    """A JSBSim aircraft of the model, trimmed, with its FlightGear aircraft file.

    Writes DIR/aircraft/NAME/: NAME.xml (the flight-dynamics model), reset00.xml (the gffsim
    trim at --airspeed and --altitude as initial conditions), NAME-set.xml (FlightGear) and
    Engines/. The pilot's inputs are fcs/elevator-cmd-norm (+1 trailing edge down), also
    fcs/elevator-cmd-rad (an increment), and fcs/throttle-cmd-norm with gffsim's throttle law.
    See docs/export.md.
    """
    from gffsim.aircraft.files import load_aircraft
    from gffsim.export.folder import check_export_folder, write_export_folder
    from gffsim.export.jsbsim import Site, check_model_name, export_jsbsim
    from gffsim.trim import trim

    target = check_export_folder(folder)
    if model_name is not None:
        check_model_name(model_name)
    model = load_aircraft(aircraft)
    try:
        trimmed = trim(model, airspeed_mps, altitude_m)
    except TrimError as error:
        source = click.get_current_context().get_parameter_source("airspeed_mps")
        if source is not ParameterSource.DEFAULT:
            raise
        raise TrimError(
            _with_default_airspeed(str(error), airspeed_mps),
            reason=error.reason,
            value=error.value,
            limit=error.limit,
        ) from None
    files = export_jsbsim(
        model,
        trimmed,
        name=model_name,
        planet="flat" if flat_earth else "earth",
        site=Site(latitude_deg=latitude_deg, longitude_deg=longitude_deg),
    )
    write_export_folder(files.files, target)
    where = Path(target) / "aircraft" / files.name
    click.echo(f"Wrote {shown(str(where))}/ ({len(files.files)} files) for JSBSim and FlightGear")
    throttle = "" if files.trim_throttle is None else f", throttle {files.trim_throttle:.4f}"
    click.echo(
        f"  reset00.xml: trim at {trimmed.airspeed_mps:g} m/s, {trimmed.altitude_m:g} m: alpha "
        f"{trimmed.alpha_rad:.4f} rad, elevator {trimmed.elevator_rad:.4f} rad, thrust "
        f"{trimmed.thrust_N:.2f} N{throttle}"
    )
    if files.trim_throttle is not None:
        click.echo(
            "  to hold it, set fcs/throttle-cmd-norm to fcs/gffsim/trim-throttle-norm "
            f"({files.trim_throttle:.4f}) before run_ic()"
        )


def _with_default_airspeed(message: str, airspeed_mps: float) -> str:
    """A trim failure at the --airspeed default, saying that the speed was not the user's."""
    note = " (the --airspeed default; give the aircraft's own speed)"
    at = f"at {airspeed_mps:g} m/s"
    if at in message:
        return message.replace(at, at + note, 1)
    return (
        f"{message}; {airspeed_mps:g} m/s is the --airspeed default: give the aircraft's own speed"
    )
