"""The ``gffsim`` command line. No physics here: it parses, calls the library, and reports.

Exit codes: 0 success; 2 unusable input (bad file, field or argument), with one line on stderr
naming it; 1 a request with no solution (an infeasible trim, a run that stopped early), with one
line saying why. A traceback is never shown (set ``GFFSIM_DEBUG=1`` to see one for an internal
error).

Every float option has a documented plausible range (shown in ``--help``); NaN and infinity are
refused. Every output path is checked before the work starts, and a command's outputs are
written all or none.
"""

from __future__ import annotations

import importlib
import math
import os
import sys
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, TypeVar

import click

# Start-up: `gffsim --help` loads click and these light modules only. The physics (trim,
# simulate, the model-file reader, scipy, rich) is imported inside the command that uses it, and
# the command groups of other modules are loaded when named (LazyGroup).
from gffsim.cli_common import FiniteFloat, OutputPlan, json_text
from gffsim.errors import GffsimWarning, InputError, NoSolutionError, shown

if TYPE_CHECKING:
    from gffsim.aircraft.model import Aircraft
    from gffsim.inputfile import InputFile
    from gffsim.inputs import PiecewiseConstant, Sampled
    from gffsim.trim import TrimResult
    from gffsim.turbulence import DiscreteGust
    from gffsim.vehicle import FlightTestSetup

__all__ = ["main"]

F = TypeVar("F", bound=Callable[..., Any])

# Plausible ranges of the options (each is shown in --help and named in the refusal).
MAX_AIRSPEED_MPS = 350.0  # above Mach 1 at sea level (340.3 m/s); trim also refuses Mach >= 1
MAX_DURATION_S = 1800.0  # 30 min: longer than a subscale jet's fuel lasts (gff14: ~17 min)
MIN_RATE_HZ, MAX_RATE_HZ = 1.0, 1000.0  # output samples per second
MAX_CSV_SAMPLES = 1_000_000  # rows of one simulate CSV (about 0.5 GB of text at 30 columns)
MAX_ELEVATOR_AMPLITUDE_DEG = 45.0  # the aircraft's own elevator limits are checked as well
MIN_WIDTH_S, MAX_WIDTH_S = 0.01, 600.0  # input pulse widths and gust durations
MAX_GUST_MPS = 30.0  # twice the MIL-F-8785C severe discrete gust at low altitude
MAX_ALTITUDES = 50  # --altitude values in one envelope sweep


def _input_shape(name: str) -> Callable[[float, float, float], PiecewiseConstant]:
    """The shape ``name`` of :mod:`gffsim.inputs` as (amplitude, start [s], width [s]) -> input.

    :mod:`gffsim.inputs` is imported on the call, so that start-up loads no numpy.
    """

    def make(amplitude: float, start_s: float, width_s: float) -> PiecewiseConstant:
        from gffsim import inputs

        if name == "step":  # a step has no width
            return inputs.step(amplitude, start_s)
        factory: Callable[[float, float, float], PiecewiseConstant] = getattr(inputs, name)
        return factory(amplitude, start_s, width_s)

    return make


_MANOEUVRES: dict[str, Callable[[float, float, float], PiecewiseConstant] | None] = {
    "none": None,
    "doublet": _input_shape("doublet"),
    "3211": _input_shape("three_two_one_one"),
    "step": _input_shape("step"),
    "pulse": _input_shape("pulse"),
}


def _deferred_attribute(name: str) -> Any:
    """A property of :class:`_Deferred` that resolves the option before it is read."""

    def get(self: _Deferred) -> Any:
        self._load()
        return self.__dict__[f"_deferred_{name}"]

    def set(self: _Deferred, value: Any) -> None:
        self.__dict__[f"_deferred_{name}"] = value

    return property(get, set)


class _Deferred(click.Option):
    """An option whose help, default and type are read from a module only when first needed.

    ``resolve()`` returns those attributes. It is called the first time any of them is read (to
    show the option in a command's ``--help``, to parse it, to give its default), never when the
    command is merely defined, so ``gffsim --help`` does not load the model-file reader or the
    simulation for them.
    """

    type = _deferred_attribute("type")
    help = _deferred_attribute("help")
    default = _deferred_attribute("default")

    def __init__(
        self, param_decls: Sequence[str], *, resolve: Callable[[], dict[str, Any]], **attrs: Any
    ) -> None:
        self._resolve: Callable[[], dict[str, Any]] | None = None  # click's own set-up first
        super().__init__(param_decls, **attrs)
        self._resolve = resolve

    def _load(self) -> None:
        if self._resolve is not None:
            resolve, self._resolve = self._resolve, None
            for name, value in resolve().items():
                setattr(self, name, value)


def _aircraft_option() -> dict[str, Any]:
    """``--aircraft``: the default and the built-in names (from the model-file reader)."""
    from gffsim.aircraft.files import BUILTIN_AIRCRAFT, DEFAULT_AIRCRAFT

    return {
        "default": DEFAULT_AIRCRAFT,
        "help": f"Built-in aircraft ({', '.join(BUILTIN_AIRCRAFT)}) or a TOML model file.",
    }


def _altitude_type() -> dict[str, Any]:
    """``--altitude``: its range, that of the atmosphere model (:mod:`gffsim.atmosphere`)."""
    from gffsim.atmosphere import MAX_ALTITUDE_M, MIN_ALTITUDE_M

    return {"type": FiniteFloat(MIN_ALTITUDE_M, MAX_ALTITUDE_M)}


def _turbulence_ramp_option() -> dict[str, Any]:
    """``--turbulence-ramp``: its range and default (owned by :mod:`gffsim.vehicle`)."""
    from gffsim.vehicle import DEFAULT_TURBULENCE_RAMP_S, TURBULENCE_RAMP_RANGE_S

    return {
        "type": FiniteFloat(*TURBULENCE_RAMP_RANGE_S),
        "help": "With --turbulence: it grows from zero to full strength over this time [s] (a "
        "raised cosine), so the still-air trim does not meet full-strength turbulence at t = 0; "
        f"0 for full strength from the start. Default {DEFAULT_TURBULENCE_RAMP_S:g} s, about "
        "twice the GFF's undamped short-period period 2 pi/omega_n. Discrete gusts are not "
        "ramped.",
    }


TRIM_POINT_AIRSPEED_MPS = 40.0  # the GFF's flight-test condition of docs/flight-test.md
TRIM_POINT_ALTITUDE_M = 100.0


def _trim_point(what: str) -> Callable[[F], F]:
    """``--airspeed`` and ``--altitude`` with the flight-test condition as defaults, for the
    commands that work at one trim (``what`` names it in the help: ``" of reset00.xml"``)."""
    options = [
        click.option(
            "--airspeed",
            "airspeed_mps",
            type=FiniteFloat(0, MAX_AIRSPEED_MPS, min_open=True),
            default=TRIM_POINT_AIRSPEED_MPS,
            show_default=True,
            metavar="MPS",
            help=f"Trim airspeed{what} [m/s], 0 to {MAX_AIRSPEED_MPS:g}.",
        ),
        click.option(
            "--altitude",
            "altitude_m",
            cls=_Deferred,
            resolve=_altitude_type,
            default=TRIM_POINT_ALTITUDE_M,
            show_default=True,
            metavar="M",
            help=f"Trim altitude{what} above sea level [m], ISA 0 to 20,000.",
        ),
    ]

    def decorate(command: F) -> F:
        for option in reversed(options):
            command = option(command)
        return command

    return decorate


def _flight_condition(command: F) -> F:
    """The options that pick an aircraft and a trim condition, shared by several commands."""
    options = [
        click.option(
            "--aircraft",
            cls=_Deferred,
            resolve=_aircraft_option,
            show_default=True,
            metavar="NAME|PATH",
        ),
        click.option(
            "--airspeed",
            "airspeed_mps",
            required=True,
            metavar="MPS",
            type=FiniteFloat(0, MAX_AIRSPEED_MPS, min_open=True),
            help=f"True airspeed [m/s], 0 to {MAX_AIRSPEED_MPS:g} (and below Mach 1).",
        ),
        click.option(
            "--altitude",
            "altitude_m",
            cls=_Deferred,
            resolve=_altitude_type,
            required=True,
            metavar="M",
            help="Geometric altitude [m], ISA 0 to 20,000.",
        ),
        click.option(
            "--gamma-deg",
            "gamma_deg",
            default=0.0,
            show_default=True,
            metavar="DEG",
            type=FiniteFloat(-60, 60),
            help="Flight-path angle [deg], positive climbing, -60 to 60.",
        ),
    ]
    for option in reversed(options):
        command = option(command)
    return command


def load_aircraft(name_or_path: str) -> Aircraft:
    """Load a built-in aircraft or a model file, for the commands.

    :func:`gffsim.aircraft.files.load_aircraft`, imported on the first call so that start-up does
    not load the model-file reader (pydantic).

    Parameters
    ----------
    name_or_path
        A built-in name or the path of a TOML model file.

    Returns
    -------
    Aircraft
    """
    from gffsim.aircraft import files

    return files.load_aircraft(name_or_path)


def trim(
    aircraft: Aircraft, airspeed_mps: float, altitude_m: float, gamma_rad: float = 0.0
) -> TrimResult:
    """Trim in steady straight flight, for the commands.

    :func:`gffsim.trim.trim`, imported on the first call so that start-up does not load scipy.

    Parameters
    ----------
    aircraft
        The aircraft.
    airspeed_mps
        True airspeed [m/s].
    altitude_m
        Geometric altitude [m].
    gamma_rad
        Flight-path angle [rad], positive climbing.

    Returns
    -------
    TrimResult
    """
    from gffsim.trim import trim as trim_aircraft

    return trim_aircraft(aircraft, airspeed_mps, altitude_m, gamma_rad)


def _trim_from(
    aircraft_name: str, airspeed_mps: float, altitude_m: float, gamma_deg: float
) -> TrimResult:
    aircraft = load_aircraft(aircraft_name)
    return trim(aircraft, airspeed_mps, altitude_m, math.radians(gamma_deg))


@contextmanager
def _working(what: str) -> Iterator[None]:
    """A spinner on stderr while long work runs, only when stderr is a terminal."""
    if not sys.stderr.isatty():
        yield
        return
    from rich.console import Console

    with Console(stderr=True).status(f"{what}..."):
        yield


# The command groups defined in other modules: name -> (module, attribute, first paragraph of
# its help). `gffsim --help` shows that paragraph without importing the module; the module is
# imported when its command runs or its own help is asked for.
_LAZY_COMMANDS: dict[str, tuple[str, str, str]] = {
    "aircraft": ("gffsim.cli_aircraft", "aircraft", "The built-in aircraft and their model files."),
    "design-input": (
        "gffsim.cli_design",
        "design_input",
        "Design an elevator input (multisine, 3-2-1-1, doublet) and predict its standard errors.",
    ),
    "export": (
        "gffsim.cli_export",
        "export",
        "The aircraft for other simulators: JSBSim, FlightGear and ArduPilot SITL.",
    ),
    "identify": (
        "gffsim.cli_identify",
        "identify",
        "System identification from flight data: regression, output-error, transfer function.",
    ),
    "log": ("gffsim.cli_log", "log", "Flight logs (ArduPilot .bin, PX4 .ulg): info and convert."),
    "montecarlo": (
        "gffsim.cli_montecarlo",
        "montecarlo",
        "Monte Carlo of dispersed runs: parquet and plots.",
    ),
    "scale": (
        "gffsim.cli_scale",
        "scale",
        "Froude-scale an aircraft and print it beside the original.",
    ),
    "tunnel": (
        "gffsim.cli_tunnel",
        "tunnel",
        "Wind-tunnel reduction: blockage, wall corrections, lift curve (COB-2021-1010 §3, §5.1).",
    ),
}


class _LazyCommands(dict[str, click.Command]):
    """A group's commands, where those of a lazy table are imported when first read.

    The table maps a name to (module, attribute, short help), as :data:`_LAZY_COMMANDS`. Read
    by name, a lazy command is imported then; read in full (iterated, its keys, values, items or
    length), all are. ``in`` and :meth:`loaded` import nothing. So ``group.commands`` stays the
    complete mapping of click's API.
    """

    def __init__(
        self, commands: Mapping[str, click.Command], lazy: dict[str, tuple[str, str, str]]
    ) -> None:
        super().__init__(commands)
        self.lazy = lazy

    def loaded(self, name: str) -> bool:
        """Whether the command is imported already (without importing it)."""
        return super().__contains__(name)

    def loaded_names(self) -> list[str]:
        """The names of the commands imported already (without importing the others)."""
        return list(super().keys())

    def _load(self, name: str | None = None) -> None:
        for lazy in self.lazy if name is None else (name,):
            if lazy in self.lazy and not self.loaded(lazy):
                module, attribute, _ = self.lazy[lazy]
                self[lazy] = getattr(importlib.import_module(module), attribute)

    def __contains__(self, name: object) -> bool:
        return name in self.lazy or super().__contains__(name)

    def __getitem__(self, name: str) -> click.Command:
        self._load(name)
        return super().__getitem__(name)

    def get(self, name: str, default: Any = None) -> Any:
        self._load(name)
        return super().get(name, default)

    def __iter__(self) -> Iterator[str]:
        self._load()
        return super().__iter__()

    def __len__(self) -> int:
        self._load()
        return super().__len__()

    def keys(self) -> Any:
        self._load()
        return super().keys()

    def values(self) -> Any:
        self._load()
        return super().values()

    def items(self) -> Any:
        self._load()
        return super().items()


class LazyGroup(click.Group):
    """A click group whose commands of the table ``lazy`` are imported on demand.

    Its help lists them by their short help without importing them; a command's module is
    imported when it runs or its own help is asked for. The ``gffsim`` group is one, with
    :data:`_LAZY_COMMANDS`; ``gffsim identify`` and ``gffsim log`` are others.
    """

    _listing = False  # True while the help lists the commands

    def __init__(
        self, *args: Any, lazy: dict[str, tuple[str, str, str]] | None = None, **kwargs: Any
    ) -> None:
        super().__init__(*args, **kwargs)
        self.lazy = _LAZY_COMMANDS if lazy is None else lazy
        self.commands = _LazyCommands(self.commands, self.lazy)

    def list_commands(self, ctx: click.Context) -> list[str]:
        commands = self.commands
        loaded = commands.loaded_names() if isinstance(commands, _LazyCommands) else commands
        return sorted({*loaded, *self.lazy})

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        commands = self.commands
        if self._listing and isinstance(commands, _LazyCommands) and not commands.loaded(cmd_name):
            if cmd_name in self.lazy:  # a stand-in that gives the same short help
                return click.Command(cmd_name, help=self.lazy[cmd_name][2])
        return commands.get(cmd_name)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        self._listing = True
        try:
            super().format_commands(ctx, formatter)
        finally:
            self._listing = False


@click.group(
    cls=LazyGroup,
    context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100},
    invoke_without_command=True,
)
@click.version_option(package_name="gffsim")
@click.pass_context
def cli(context: click.Context) -> None:
    """gffsim: subscale flight-test toolkit for the GFF of the paper (COB-2021-1010).

    Every command works on the built-in 14 % GFF (gff14); give --aircraft PATH for another
    aircraft (`gffsim aircraft export gff14 --to my.toml` writes one to start from). Units are
    SI, angles in degrees where an option ends in -deg.
    """
    if context.invoked_subcommand is None:  # plain `gffsim`: the help, not a usage error
        click.echo(context.get_help())


@cli.command("trim", short_help="Trim in steady flight: alpha, elevator, thrust.")
@_flight_condition
@click.option(
    "--json", "as_json", is_flag=True, help="Print one JSON object in SI units and radians."
)
def trim_command(
    aircraft: str, airspeed_mps: float, altitude_m: float, gamma_deg: float, as_json: bool
) -> None:
    """Trim in steady straight flight: solve alpha, elevator and thrust.

    The JSON has the table's quantities in SI units and radians: airspeed_mps, altitude_m,
    gamma_rad, alpha_rad, theta_rad, elevator_rad, thrust_N, throttle (0 idle to 1 maximum;
    only for an aircraft with an [engine] table) and largest_residual.

    Exit code 1 when no trim exists within the aircraft's limits.
    """
    result = _trim_from(aircraft, airspeed_mps, altitude_m, gamma_deg)
    if as_json:
        click.echo(json_text(result.as_dict(), what="trim --json"))
        return
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    table = Table(title=escape(f"Trim of {shown(result.aircraft.name)}"), show_header=True)
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("unit")
    for label, value, unit in result.summary_rows():
        table.add_row(label, value, unit)
    Console().print(table)


_FILE_PREFIX = "file:"  # --maneuver file:PATH flies the samples of a CSV


class _ManoeuvreChoice(click.Choice):
    """A manoeuvre name or, for the elevator, ``file:PATH`` (a CSV of sampled inputs)."""

    def __init__(self, *, files: bool) -> None:
        super().__init__(list(_MANOEUVRES))
        self.files = files

    def get_metavar(self, param: click.Parameter, ctx: click.Context) -> str | None:
        names = super().get_metavar(param, ctx)
        return f"{names[:-1]}|{_FILE_PREFIX}CSV]" if self.files and names else names

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        if self.files and isinstance(value, str) and value.startswith(_FILE_PREFIX):
            if not value[len(_FILE_PREFIX) :]:
                self.fail(
                    f"{_FILE_PREFIX} needs a file name, e.g. {_FILE_PREFIX}in.csv", param, ctx
                )
            return value
        return super().convert(value, param, ctx)


def _input_options(
    prefix: str, what: str, amplitude: Callable[[Any], Any], width_default: float
) -> list[Callable[[Any], Any]]:
    """The manoeuvre, amplitude, start and width options of one input (elevator or throttle)."""
    return [
        click.option(
            f"--{prefix}maneuver",
            f"{prefix.replace('-', '_')}maneuver",
            default="none",
            show_default=True,
            type=_ManoeuvreChoice(files=not prefix),
            help=f"{what} input shape{' (needs --engine)' if prefix else ''}."
            + (
                ""
                if prefix
                else " Or file:CSV, a logged or designed input: a CSV with the header "
                "time_s,elevator_rad and optionally throttle, each an increment over trim "
                "(elevator [rad], positive trailing-edge down, within +-45 deg; throttle as "
                "--throttle-amplitude, a fraction of the full range, with --engine). Held "
                "between samples unless --interpolation linear; zero before the first sample, "
                "the last value after the last. --amplitude-deg, --start and --width do not "
                "apply to it."
            ),
        ),
        amplitude,
        click.option(
            f"--{prefix}start",
            f"{prefix.replace('-', '_')}start_s",
            default=1.0,
            show_default=True,
            metavar="S",
            type=FiniteFloat(0, MAX_DURATION_S),
            help=f"{what} input start time [s]; before the end of the run.",
        ),
        click.option(
            f"--{prefix}width",
            f"{prefix.replace('-', '_')}width_s",
            default=width_default,
            show_default=True,
            metavar="S",
            type=FiniteFloat(MIN_WIDTH_S, MAX_WIDTH_S),
            help="Doublet half-period, 3-2-1-1 unit pulse, or pulse length [s] (not for a step).",
        ),
    ]


def _with_options(options: list[Callable[[Any], Any]]) -> Callable[[F], F]:
    """Apply several click options as one decorator, in the order listed."""

    def decorate(command: F) -> F:
        for option in reversed(options):
            command = option(command)
        return command

    return decorate


INTERPOLATION_OPTION = click.option(
    "--interpolation",
    default=None,
    type=click.Choice(["zoh", "linear"]),
    help="With --maneuver file:CSV: zoh (the default) holds each sample until the next, as a "
    "logged command does; linear interpolates between samples.",
)


def vehicle_options(turbulence_help: str) -> list[Callable[[Any], Any]]:
    """The --engine, --burn-fuel, --actuator, --turbulence and --turbulence-ramp options."""
    return [
        click.option(
            "--engine", is_flag=True, help="Engine spool dynamics (the model file's [engine])."
        ),
        click.option("--burn-fuel", is_flag=True, help="With --engine: mass falls as fuel burns."),
        click.option(
            "--actuator",
            is_flag=True,
            help="Elevator servo (the model file's [actuator]): limits, rate limit and lag; the "
            "fixed steps are then at most 1/50 of its lag.",
        ),
        click.option(
            "--turbulence",
            default=None,
            type=click.Choice(["light", "moderate", "severe"]),
            help=turbulence_help,
        ),
        click.option(
            "--turbulence-ramp",
            "turbulence_ramp_s",
            cls=_Deferred,
            resolve=_turbulence_ramp_option,
            default=None,
            metavar="S",
        ),
    ]


def _pilot_options() -> list[Callable[[Any], Any]]:
    """The --pilot, --pilot-bandwidth and --pilot-delay options (simulate and montecarlo)."""
    from gffsim.pilot import ranges

    low, high = ranges.BANDWIDTH_RANGE_RADPS
    return [
        click.option(
            "--pilot",
            default=None,
            type=click.Choice(["hold", "crossover"]),
            help="A pilot in the loop: hold (the autopilot holds the trim's attitude, airspeed "
            "and altitude) or crossover (McRuer's crossover pilot on attitude, with a time "
            "delay). Hands-off during the manoeuvre. See docs/pilot.md.",
        ),
        click.option(
            "--pilot-bandwidth",
            "pilot_bandwidth_radps",
            default=None,
            metavar="RAD_S",
            type=FiniteFloat(low, high),
            help=f"With --pilot: the hold's attitude bandwidth (default "
            f"{ranges.DEFAULT_HOLD_BANDWIDTH_RADPS:g}) or the crossover frequency (default "
            f"{ranges.DEFAULT_CROSSOVER_RADPS:g}) [rad/s], {low:g} to {high:g}.",
        ),
        click.option(
            "--pilot-delay",
            "pilot_delay_s",
            default=None,
            metavar="S",
            type=FiniteFloat(*ranges.DELAY_RANGE_S),
            help=f"With --pilot crossover: the pilot's time delay [s] (default "
            f"{ranges.DEFAULT_DELAY_S:g}), {ranges.DELAY_RANGE_S[0]:g} to "
            f"{ranges.DELAY_RANGE_S[1]:g}, a whole number of {1e3 / ranges.DEFAULT_RATE_HZ:g} ms "
            "samples.",
        ),
    ]


PILOT_OPTIONS = _pilot_options()


def pilot_from_options(
    pilot: str | None, bandwidth_radps: float | None, delay_s: float | None
) -> Any:
    """The :class:`gffsim.pilot.Pilot` of the --pilot options, or None without --pilot."""
    if pilot is None:
        if bandwidth_radps is not None or delay_s is not None:
            given = "--pilot-bandwidth" if bandwidth_radps is not None else "--pilot-delay"
            raise InputError(f"{given} needs --pilot")
        return None
    if delay_s is not None and pilot != "crossover":
        raise InputError("--pilot-delay is the crossover pilot's: it needs --pilot crossover")
    from gffsim.pilot import Pilot
    from gffsim.pilot.ranges import DEFAULT_DELAY_S

    delay = DEFAULT_DELAY_S if delay_s is None else delay_s
    samples = delay * 50.0
    if abs(samples - round(samples)) > 1e-9:
        raise InputError(f"--pilot-delay {delay:g}: not a whole number of 20 ms samples")
    return Pilot(kind=pilot, bandwidth_radps=bandwidth_radps, delay_s=delay)


@cli.command("simulate", short_help="Simulate from trim with inputs; write a CSV.")
@_flight_condition
@click.option(
    "--duration",
    "duration_s",
    required=True,
    metavar="S",
    type=FiniteFloat(0, MAX_DURATION_S, min_open=True),
    help=f"Length of the run [s], up to {MAX_DURATION_S:g} (30 min, longer than a subscale "
    "jet's fuel lasts).",
)
@click.option(
    "--rate",
    "rate_hz",
    default=100.0,
    show_default=True,
    metavar="HZ",
    type=FiniteFloat(MIN_RATE_HZ, MAX_RATE_HZ),
    help=f"Output sample rate [Hz]; duration x rate is at most {MAX_CSV_SAMPLES:,} samples.",
)
@_with_options(
    _input_options(
        "",
        "Elevator",
        click.option(
            "--amplitude-deg",
            default=1.0,
            show_default=True,
            metavar="DEG",
            type=FiniteFloat(-MAX_ELEVATOR_AMPLITUDE_DEG, MAX_ELEVATOR_AMPLITUDE_DEG),
            help="Elevator input amplitude [deg], an increment over the trim elevator; positive "
            "is trailing-edge down (nose down). Trim plus input stays within the elevator limits.",
        ),
        0.5,
    )
)
@_with_options(
    _input_options(
        "throttle-",
        "Throttle",
        click.option(
            "--throttle-amplitude",
            "throttle_amplitude",
            default=0.1,
            show_default=True,
            metavar="FRACTION",
            type=FiniteFloat(-1, 1),
            help="Throttle input amplitude, an increment over the trim throttle as a fraction "
            "of the full range (0 idle, 1 maximum); positive opens the throttle. Trim plus "
            "input stays within 0 to 1.",
        ),
        2.0,
    )
)
@INTERPOLATION_OPTION
@click.option(
    "--out", "out_path", required=True, metavar="FILE.csv", help="CSV of the time history."
)
@click.option("--plot", "plot_path", default=None, metavar="FILE.png", help="Also plot it here.")
@click.option(
    "--log",
    "log_path",
    default=None,
    metavar="FILE.bin",
    help="Also write the run as an ArduPilot DataFlash log (what an ArduPlane would record: "
    "ATT, IMU, ARSP, BARO, RCOU, AETR, PARM), measured signals where --sensors adds them; the "
    "aircraft needs a [calibration.elevator] table.",
)
@click.option(
    "--method",
    type=click.Choice(["rk4", "adaptive"]),
    default="rk4",
    show_default=True,
    help="rk4: fixed steps (at most 10 ms) in the compiled kernel; adaptive: DOP853 at "
    "rtol 1e-9, the slower reference.",
)
@click.option(
    "--allow-early-stop",
    is_flag=True,
    help="Exit 0 when the run stops before its duration (ground, alpha or airspeed limit, fuel); "
    "without it such a run exits 1. The output up to the stop is written either way.",
)
@_with_options(vehicle_options("Dryden turbulence (MIL-F-8785C, low altitude)."))
@click.option(
    "--gust",
    "gusts",
    multiple=True,
    metavar="C:AMP:START:DUR",
    help=f"1-cosine gust: component u or w, amplitude [m/s] (within +-{MAX_GUST_MPS:g}), start "
    f"[s], duration [s] ({MIN_WIDTH_S:g} to {MAX_WIDTH_S:g}); e.g. w:3:2:1.5 (w positive down). "
    "Repeatable.",
)
@click.option(
    "--sensors", is_flag=True, help="Add measured signals (noise, bias, rate, quantisation, delay)."
)
@click.option(
    "--seed",
    default=None,
    type=click.IntRange(min=0),
    metavar="N",
    help="Random seed for turbulence and sensor noise; the same seed repeats the run.",
)
@_with_options(PILOT_OPTIONS)
def simulate_command(
    aircraft: str,
    airspeed_mps: float,
    altitude_m: float,
    gamma_deg: float,
    duration_s: float,
    rate_hz: float,
    maneuver: str,
    amplitude_deg: float,
    start_s: float,
    width_s: float,
    throttle_maneuver: str,
    throttle_amplitude: float,
    throttle_start_s: float,
    throttle_width_s: float,
    interpolation: str | None,
    out_path: str,
    plot_path: str | None,
    log_path: str | None,
    method: str,
    allow_early_stop: bool,
    engine: bool,
    burn_fuel: bool,
    actuator: bool,
    turbulence: str | None,
    turbulence_ramp_s: float | None,
    gusts: tuple[str, ...],
    sensors: bool,
    seed: int | None,
    pilot: str | None,
    pilot_bandwidth_radps: float | None,
    pilot_delay_s: float | None,
) -> None:
    """Simulate from trim, with optional elevator and throttle inputs, and write a CSV.

    The CSV columns are time_s, airspeed_mps, alpha_rad, theta_rad, pitch_rate_radps,
    altitude_m, distance_m, elevator_rad, thrust_N, then nz_g and the columns the options add
    (commands, gusts, air-relative airspeed and alpha, measured signals *_meas_*). With no
    option the aircraft is the rigid model of the paper (COB-2021-1010).

    Both inputs are increments over the trim: --amplitude-deg over the trim elevator,
    --throttle-amplitude over the trim throttle (with --engine). --maneuver file:CSV flies the
    elevator (and throttle) samples of a CSV file, held between samples (or --interpolation
    linear); for example a logged input replayed.

    A run that stops before its duration (ground contact, alpha or airspeed beyond the model,
    fuel exhausted) writes its output up to the stop, names the reason and the time on stderr,
    and exits 1; with --allow-early-stop it exits 0.

    --pilot hold flies the run with the autopilot in the loop: it holds the trim's pitch
    attitude by the elevator, its airspeed by the throttle (through the engine model with
    --engine) and, slowly, its altitude, with gains designed from the linear model at the trim
    (servo and spool included) for --pilot-bandwidth; it is hands-off from the manoeuvre's
    first switch to 3 s after its last, the manoeuvre adding to its held commands.
    --pilot crossover puts McRuer's crossover pilot (a delay --pilot-delay) on pitch
    attitude instead. The CSV gains pilot_elevator_rad and pilot_throttle (pilot_thrust_N
    without --engine), the pilot's increments over the trim. See docs/pilot.md.
    """
    from gffsim.inputs import Sampled
    from gffsim.simulate import simulate

    n_samples = math.floor(duration_s * rate_hz) + 1
    if n_samples > MAX_CSV_SAMPLES:
        raise InputError(
            f"--duration {duration_s:g} s at --rate {rate_hz:g} Hz gives {n_samples:,} samples; "
            f"at most {MAX_CSV_SAMPLES:,} (lower --rate or --duration)"
        )
    input_file = maneuver[len(_FILE_PREFIX) :] if maneuver.startswith(_FILE_PREFIX) else None
    if input_file is None:
        _check_start("--start", start_s, maneuver, "--maneuver", duration_s)
        if interpolation is not None:
            raise InputError("--interpolation applies to --maneuver file:CSV only")
    _check_start(
        "--throttle-start", throttle_start_s, throttle_maneuver, "--throttle-maneuver", duration_s
    )
    if throttle_maneuver != "none" and not engine:
        raise InputError("--throttle-maneuver needs --engine (the throttle drives the engine)")
    if turbulence_ramp_s is not None and turbulence is None:
        raise InputError("--turbulence-ramp needs --turbulence")
    pilot_spec = pilot_from_options(pilot, pilot_bandwidth_radps, pilot_delay_s)
    if pilot_spec is not None and method == "adaptive":
        raise InputError("--pilot flies with --method rk4 (its loop samples on the fixed steps)")
    plan = OutputPlan(inputs=[aircraft] if input_file is None else [aircraft, input_file])
    csv_out = plan.file("--out", out_path)
    png_out = plan.figure("--plot", plot_path)
    if log_path is not None and not log_path.lower().endswith(".bin"):
        raise InputError(f"--log {shown(log_path)}: a DataFlash log's name must end in .bin")
    log_out = plan.file("--log", log_path)
    sampled = (
        None
        if input_file is None
        else _read_maneuver_file(
            input_file, interpolation or "zoh", duration_s, engine=engine, other=throttle_maneuver
        )
    )
    gust_list = tuple(_parse_gust(g) for g in gusts)
    for text, gust in zip(gusts, gust_list, strict=True):
        if gust.start_s >= duration_s:  # as for the manoeuvres: an input that never happens
            raise InputError(
                f"--gust '{shown(text)}': starts at {gust.start_s:g} s, at or after the end of "
                f"the run (--duration {duration_s:g} s)"
            )

    trimmed = _trim_from(aircraft, airspeed_mps, altitude_m, gamma_deg)
    if log_out is not None and trimmed.aircraft.elevator_calibration is None:
        raise InputError(
            f"--log: aircraft '{shown(trimmed.aircraft.name)}' has no [calibration.elevator] "
            "table (pwm_us, deflection_deg): a DataFlash log records the elevator as a servo "
            "pulse width"
        )
    elevator: PiecewiseConstant | Sampled | None
    throttle: PiecewiseConstant | Sampled | None
    if sampled is not None:
        elevator, throttle = sampled.elevator, sampled.throttle
    else:
        factory = _MANOEUVRES[maneuver]
        elevator = factory(math.radians(amplitude_deg), start_s, width_s) if factory else None
        throttle_factory = _MANOEUVRES[throttle_maneuver]
        throttle = (
            throttle_factory(throttle_amplitude, throttle_start_s, throttle_width_s)
            if throttle_factory
            else None
        )
    setup = _flight_test_setup(
        trimmed.aircraft,
        engine=engine,
        burn_fuel=burn_fuel,
        actuator=actuator,
        turbulence=turbulence,
        turbulence_ramp_s=turbulence_ramp_s,
        gusts=gust_list,
        sensors=sensors,
        seed=seed,
    )
    if isinstance(throttle, Sampled):
        _check_throttle(trimmed, throttle, f"--maneuver {shown(maneuver)}, column throttle:")
    elif throttle is not None:
        _check_throttle(trimmed, throttle, f"--throttle-amplitude {throttle_amplitude:g}:")
    with _working(f"simulating {duration_s:g} s"):
        result = simulate(
            trimmed.aircraft,
            trimmed,
            duration_s,
            elevator=elevator,
            rate_hz=rate_hz,
            setup=setup,
            throttle_increment=throttle,
            method=method,
            pilot=pilot_spec,
        )
    with plan.writing() as staged:
        if csv_out is not None:
            result.to_csv(staged(csv_out))
        if png_out is not None:
            result.plot(staged(png_out))  # titled with the run: aircraft, condition, inputs
        if log_out is not None:
            from gffsim.flightdata.dataflash import write_dataflash

            write_dataflash(result, staged(log_out))
    if result.completed:
        ending = "completed"
    else:
        ending = f"stopped early at t = {result.stop_time_s:.3f} s: {result.stop_reason}"
    for path in plan.written:
        what = f" ({result.time_s.size} samples, {ending})" if path == csv_out else ""
        click.echo(f"wrote {path}{what}")
    if result.pilot is not None:
        click.echo(f"pilot: {result.pilot.summary()}")
    if not result.completed and not allow_early_stop:
        raise NoSolutionError(
            f"the run stopped early at t = {result.stop_time_s:.3f} s of {duration_s:g} s: "
            f"{result.stop_reason}; the output up to the stop was written "
            "(--allow-early-stop accepts this with exit 0)"
        )


def _check_start(
    option: str, start_s: float, maneuver: str, maneuver_option: str, duration_s: float
) -> None:
    """Refuse an input that would begin at or after the end of the run."""
    if maneuver != "none" and start_s >= duration_s:
        raise InputError(
            f"{option} {start_s:g} s: the {maneuver_option} {maneuver} input would start at or "
            f"after the end of the run (--duration {duration_s:g} s)"
        )


def _read_maneuver_file(
    path: str, interpolation: str, duration_s: float, *, engine: bool, other: str
) -> InputFile:
    """The samples of ``--maneuver file:PATH``, checked against the run's other options."""
    from gffsim.inputfile import read_input_file

    signals = read_input_file(path, interpolation=interpolation, what="--maneuver input file")
    where = f"--maneuver {_FILE_PREFIX}{shown(path)}"
    if signals.throttle is not None and not engine:
        raise InputError(f"{where}: its throttle column needs --engine (it drives the engine)")
    if signals.throttle is not None and other != "none":
        raise InputError(
            f"{where}: has a throttle column; give --throttle-maneuver or it, not both"
        )
    times = signals.elevator.time_s
    first, last = float(times[0]), float(times[-1])
    spacing = float(times[-1] - times[-2]) if times.size > 1 else 0.0
    if first >= duration_s:
        raise InputError(
            f"{where}: its first sample at {first:g} s is at or after the end of the run "
            f"(--duration {duration_s:g} s)"
        )
    if duration_s - last > spacing * (1 + 1e-9):  # held longer than one sample interval
        warnings.warn(
            f"{where}: its last sample is at {last:g} s, before the end of the run "
            f"({duration_s:g} s); its last values hold until then",
            GffsimWarning,
            stacklevel=2,
        )
    return signals


def _check_throttle(
    trimmed: TrimResult, throttle: PiecewiseConstant | Sampled, option: str
) -> None:
    """Refuse a throttle input that would command beyond idle (0) or maximum (1)."""
    base = trimmed.throttle
    if base is None:  # pragma: no cover - --engine already needs an [engine] table
        raise InputError("--throttle-maneuver: the aircraft has no [engine] table")
    low, high = (base + v for v in throttle.value_range)
    if low < 0.0 or high > 1.0:
        raise InputError(
            f"{option} the trim throttle {base:.3f} plus the input "
            f"reaches {high if high > 1.0 else low:.3f}, outside 0 (idle) to 1 (maximum)"
        )


def _parse_gust(text: str) -> DiscreteGust:
    """A ``--gust C:AMP:START:DUR`` value as a gust, each number within its range."""
    from gffsim.turbulence import DiscreteGust

    where = f"--gust '{shown(text)}'"
    parts = text.split(":")
    try:
        if len(parts) != 4:
            raise ValueError
        amplitude, start, duration = (float(p) for p in parts[1:])
    except ValueError:
        raise InputError(
            f"{where}: expected COMPONENT:AMPLITUDE_MPS:START_S:DURATION_S, e.g. w:3:2:1.5"
        ) from None
    for name, value, low, high, unit in (
        ("amplitude", amplitude, -MAX_GUST_MPS, MAX_GUST_MPS, "m/s"),
        ("start", start, 0.0, MAX_DURATION_S, "s"),
        ("duration", duration, MIN_WIDTH_S, MAX_WIDTH_S, "s"),
    ):
        if not (math.isfinite(value) and low <= value <= high):
            raise InputError(f"{where}: {name} {value:g} {unit} is outside {low:g} to {high:g}")
    try:
        return DiscreteGust(parts[0], amplitude, start, duration)
    except InputError as error:
        raise InputError(f"{where}: {error}") from None


def _flight_test_setup(
    aircraft: Aircraft,
    *,
    engine: bool,
    burn_fuel: bool,
    actuator: bool,
    turbulence: str | None,
    turbulence_ramp_s: float | None,
    gusts: tuple[DiscreteGust, ...],
    sensors: bool,
    seed: int | None,
) -> FlightTestSetup:
    """The simulation add-ons the options switch on; none of them gives the rigid aircraft.

    The engine, servo and sensors are the aircraft's (from its model file): the options only
    switch them on.
    """
    from gffsim.vehicle import DEFAULT_TURBULENCE_RAMP_S, FlightTestSetup

    name = shown(aircraft.name)
    if engine and aircraft.engine is None:
        raise InputError(f"--engine: aircraft {name!r} has no [engine] table")
    if actuator and aircraft.actuator is None:
        raise InputError(f"--actuator: aircraft {name!r} has no [actuator] table")
    if burn_fuel and not engine:
        raise InputError("--burn-fuel needs --engine")
    return FlightTestSetup(
        engine=engine,
        actuator=actuator,
        burn_fuel=burn_fuel,
        turbulence=turbulence,
        gusts=gusts,
        sensors=sensors,
        seed=seed,
        turbulence_ramp_s=(
            DEFAULT_TURBULENCE_RAMP_S if turbulence_ramp_s is None else turbulence_ramp_s
        ),
    )


@cli.command("paper", short_help="Reproduce the paper (COB-2021-1010).")
@click.option(
    "--out",
    "out_dir",
    default="paper",
    show_default=True,
    metavar="DIR",
    help="Folder for the figures and report.md (made if missing; its parent must exist).",
)
def paper_command(out_dir: str) -> None:
    """Reproduce the paper (COB-2021-1010) with the built-in GFF: Fig 6, trim, Figs 7-8, verdict."""
    from gffsim.paper import reproduce_paper

    with _working("reproducing the paper (COB-2021-1010)"):
        report = reproduce_paper(out_dir)
    t = report.trim
    click.echo(
        f"trim at {t.airspeed_mps:g} m/s, {t.altitude_m:g} m: "
        f"alpha {math.degrees(t.alpha_rad):.2f} deg, "
        f"elevator {math.degrees(t.elevator_rad):+.2f} deg, thrust {t.thrust_N:.1f} N"
    )
    click.echo(report.verdict.summary())
    for role, path in report.files.items():
        click.echo(f"wrote {path}  ({role})")


@cli.command("modes", short_help="Modes and handling qualities about a trim.")
@_flight_condition
@click.option(
    "--scale",
    "scale",
    default=None,
    metavar="N",
    type=FiniteFloat(0, 1, min_open=True),
    help="Length scale for full-scale equivalents, 0 to 1 (default: the aircraft file's).",
)
@click.option(
    "--class",
    "aircraft_class",
    default="IV",
    show_default=True,
    type=click.Choice(["I", "II-C", "II-L", "III", "IV"]),
    help="MIL-F-8785C airplane class (IV: fighter).",
)
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object in SI units.")
def modes_command(
    aircraft: str,
    airspeed_mps: float,
    altitude_m: float,
    gamma_deg: float,
    scale: float | None,
    aircraft_class: str,
    as_json: bool,
) -> None:
    """Linearize about a trim: modes, classical approximations and handling qualities.

    The short period and phugoid are named by their eigenvector content. Levels follow
    MIL-F-8785C; a subscale aircraft is also judged at Froude-scaled full-scale frequencies.
    """
    from gffsim.analysis.handling import handling_qualities
    from gffsim.analysis.linearize import linearize
    from gffsim.analysis.modes import modal_analysis

    trimmed = _trim_from(aircraft, airspeed_mps, altitude_m, gamma_deg)
    model = linearize(trimmed.aircraft, trimmed)
    analysis = modal_analysis(model)
    used_scale = scale if scale is not None else trimmed.aircraft.scale
    hq = handling_qualities(analysis, scale=used_scale, aircraft_class=aircraft_class)
    if as_json:
        click.echo(
            json_text(
                {
                    "trim": trimmed.as_dict(),
                    "short_period": analysis.short_period.as_dict(),
                    "phugoid": analysis.phugoid.as_dict(),
                    "approximations": {
                        "short_period_two_state": analysis.short_period_two_state.as_dict(),
                        "phugoid_reduced": analysis.phugoid_reduced.as_dict(),
                        "phugoid_lanchester": analysis.phugoid_lanchester.as_dict(),
                    },
                    "eigenvalues": [[float(v.real), float(v.imag)] for v in model.eigenvalues],
                    "A": model.A.tolist(),
                    "B": model.B.tolist(),
                    "state_names": list(model.state_names),
                    "input_names": list(model.input_names),
                    "linearization": model.method,
                    "handling_qualities": hq.as_dict(),
                },
                what="modes --json",
            )
        )
        return
    from rich.console import Console
    from rich.markup import escape

    from gffsim.report import handling_tables, modes_table

    console = Console()
    title = escape(
        f"Modes of {shown(trimmed.aircraft.name)} at {airspeed_mps:g} m/s, {altitude_m:g} m"
    )
    console.print(modes_table(analysis, title=title))
    for table in handling_tables(hq):
        console.print(table)
    if hq.similarity:
        console.print(escape(f"Similarity assumption: {hq.similarity}"))


@cli.command("envelope", short_help="Trimmable speed range and its limits.")
@click.option(
    "--aircraft", cls=_Deferred, resolve=_aircraft_option, show_default=True, metavar="NAME|PATH"
)
@click.option(
    "--altitude",
    "altitudes_m",
    cls=_Deferred,
    resolve=_altitude_type,
    required=True,
    multiple=True,
    metavar="M",
    help=f"Altitude [m], ISA 0 to 20,000; repeat for several (at most {MAX_ALTITUDES}).",
)
@click.option(
    "--gamma-deg",
    "gamma_deg",
    default=0.0,
    show_default=True,
    metavar="DEG",
    type=FiniteFloat(-60, 60),
    help="Flight-path angle [deg], -60 to 60.",
)
@click.option(
    "--points",
    "n_points",
    default=41,
    show_default=True,
    type=click.IntRange(min=2, max=2000),
    help="Speeds per altitude.",
)
@click.option("--csv", "csv_path", default=None, metavar="FILE", help="Write the sweep as CSV.")
@click.option(
    "--plot", "plot_path", default=None, metavar="FILE.png", help="Plot trim curves and root loci."
)
def envelope_command(
    aircraft: str,
    altitudes_m: tuple[float, ...],
    gamma_deg: float,
    n_points: int,
    csv_path: str | None,
    plot_path: str | None,
) -> None:
    """Sweep airspeed over the trimmable range: trims, modes, and why trim fails at each end."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from gffsim.analysis.envelope import limit_words, trim_envelope

    if len(altitudes_m) > MAX_ALTITUDES:
        raise InputError(f"--altitude: {len(altitudes_m)} values; at most {MAX_ALTITUDES}")
    plan = OutputPlan(inputs=[aircraft])
    csv_out = plan.file("--csv", csv_path)
    png_out = plan.figure("--plot", plot_path)
    model = load_aircraft(aircraft)
    with _working(f"sweeping {len(altitudes_m)} altitude(s)"):
        envelope = trim_envelope(
            model, list(altitudes_m), gamma_rad=math.radians(gamma_deg), n_points=n_points
        )
    table = Table(title=escape(f"Trim envelope of {shown(model.name)}"))
    for column in ("altitude [m]", "lowest [m/s]", "limited by", "highest [m/s]", "limited by"):
        table.add_column(escape(column))  # "[m]" is a unit, not rich markup
    for env in envelope.altitudes:
        if env.low_end is None or env.high_end is None:
            table.add_row(f"{env.altitude_m:g}", "-", escape(env.failure), "-", "")
            continue
        table.add_row(
            f"{env.altitude_m:g}",
            f"{env.low_end.airspeed_mps:.2f}",
            limit_words(env.low_end.reason),
            f"{env.high_end.airspeed_mps:.2f}",
            limit_words(env.high_end.reason),
        )
    with plan.writing() as staged:
        if csv_out is not None:
            envelope.to_csv(staged(csv_out))
        if png_out is not None:
            envelope.plot(staged(png_out))
    Console().print(table)
    if envelope.stall_text():
        click.echo(envelope.stall_text())
        for env in envelope.altitudes:
            if env.stall_speed_mps is not None:
                click.echo(
                    f"  {env.altitude_m:g} m: 1-g stall speed V_s = {env.stall_speed_mps:.2f} m/s"
                )
    for path in plan.written:
        click.echo(f"wrote {path}")


def _one_line(message: str) -> str:
    """A message as one line: a last guard, since every message should be one line already."""
    return " ".join(part.strip() for part in str(message).splitlines() if part.strip())


def _fail(message: str, code: int) -> int:
    click.echo(f"gffsim: error: {_one_line(message)}", err=True)
    return code


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: Any = None,
    line: str | None = None,
) -> None:
    """Print a gffsim warning as one line on stderr (unusual but legitimate input).

    Other libraries' warnings (deprecations in matplotlib or scipy, say) speak to developers, not
    to a flight-test engineer: they are dropped unless GFFSIM_DEBUG is set.
    """
    if issubclass(category, GffsimWarning) or os.environ.get("GFFSIM_DEBUG"):
        click.echo(f"gffsim: warning: {_one_line(str(message))}", err=True)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line and return its exit code (the console script's entry point).

    Parameters
    ----------
    argv
        Arguments without the program name; ``sys.argv[1:]`` by default.

    Returns
    -------
    int
        0 on success, 1 for a request with no solution, 2 for unusable input.
    """
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        # numerical warnings would add lines to stderr; non-finite results are refused where
        # they would be written instead (SimulationResult.to_csv, the JSON writers)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            warnings.simplefilter("always", GffsimWarning)
            warnings.showwarning = _show_warning
            code = cli.main(args=args, prog_name="gffsim", standalone_mode=False)
        return int(code or 0)
    except click.exceptions.NoArgsIsHelpError as error:  # a command group alone: its help
        click.echo(error.ctx.get_help() if error.ctx is not None else error.format_message())
        return 0
    except click.ClickException as error:  # bad or missing argument: one line, exit 2
        context = getattr(error, "ctx", None)
        # "gffsim: error: trim: ...", not "gffsim: error: gffsim trim: ..."
        command = context.command_path.removeprefix("gffsim").strip() if context else ""
        where = f"{command}: " if command else ""
        return _fail(f"{where}{error.format_message()}", 2)
    except click.exceptions.Abort as error:  # Ctrl-C; a command may say what it kept
        return _fail(str(error) or "aborted", 130)
    except InputError as error:
        return _fail(str(error), 2)
    except NoSolutionError as error:
        return _fail(str(error), 1)
    except KeyboardInterrupt:
        return _fail("interrupted", 130)
    except Exception as error:
        if os.environ.get("GFFSIM_DEBUG"):
            raise
        return _fail(
            f"internal error: {type(error).__name__}: {error} (GFFSIM_DEBUG=1 shows the traceback)",
            3,
        )


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
