"""Start-up: ``import gffsim`` and ``gffsim --help`` load no heavy library, and nothing is lost.

Each start-up check runs a fresh interpreter and reads its ``sys.modules``: a module imported
before it is needed is a failure here, whatever the machine's speed (the times themselves are
measured by ``benchmarks/bench_import.py``, never asserted). The lazy command groups are checked
against the click objects they stand for, and the numpy local-maximum finder against
``scipy.signal.find_peaks``, which it replaces.
"""

from __future__ import annotations

import importlib
import json
import subprocess
import sys
from importlib import resources

import click
import numpy as np
import pytest
from scipy.signal import find_peaks

from gffsim import cli as cli_module
from gffsim import inputs
from gffsim.analysis.response import _local_maxima
from gffsim.cli import main

# what start-up must not load: the numeric libraries beyond numpy, the model-file reader, the
# terminal tables, and the physics behind the commands
HEAVY_PACKAGES = ("scipy", "matplotlib", "pydantic", "rich", "numba", "pandas")
HEAVY_MODULES = (
    "gffsim.aircraft.files",
    "gffsim.simulate",
    "gffsim.trim",
    "gffsim.vehicle",
    "gffsim.turbulence",
    "gffsim.paper",
    "gffsim.plotting",
    "gffsim.report",
    "gffsim.cli_tunnel",
    "gffsim.cli_scale",
    "gffsim.cli_aircraft",
)
# every command of `gffsim` (the lazy group must list each without importing it)
COMMANDS = {
    "aircraft",
    "design-input",
    "envelope",
    "export",
    "identify",
    "log",
    "modes",
    "montecarlo",
    "paper",
    "scale",
    "simulate",
    "trim",
    "tunnel",
}


def modules_after(code: str) -> tuple[set[str], subprocess.CompletedProcess[str]]:
    """The modules loaded by ``code`` in a fresh interpreter, and the finished process."""
    script = (
        f"{code}\nimport json, sys\nsys.stderr.write('\\nMODULES ' + json.dumps(list(sys.modules)))"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, check=False
    )
    marker = done.stderr.rfind("MODULES ")
    assert marker >= 0, done.stderr
    return set(json.loads(done.stderr[marker + len("MODULES ") :])), done


def heavy(modules: set[str]) -> list[str]:
    """The loaded modules that start-up should not need."""
    return sorted(
        name
        for name in modules
        if name.split(".")[0] in HEAVY_PACKAGES
        or name in HEAVY_MODULES
        or name.startswith("gffsim.analysis")
    )


def test_import_gffsim_loads_no_heavy_module():
    modules, _ = modules_after("import gffsim")
    assert heavy(modules) == []
    assert "numpy" not in modules  # the names load on first use


@pytest.mark.parametrize("args", [["--help"], [], ["-h"]])
def test_top_level_help_loads_only_click_and_lists_every_command(args):
    modules, done = modules_after(
        f"from gffsim.cli import main\ncode = main({args!r})\nassert code == 0, code"
    )
    assert done.returncode == 0, done.stderr
    assert heavy(modules) == []
    assert "numpy" not in modules  # the option ranges and input shapes load on first use
    listed = done.stdout.split("Commands:")[1].splitlines()
    names = {line.split()[0] for line in listed if line.strip()}
    assert names == COMMANDS
    # each with its short help, as the command object itself gives it
    for line in listed:
        if line.strip():
            name, text = line.split(maxsplit=1)
            command = cli_module.cli.get_command(click.Context(cli_module.cli), name)
            assert command is not None
            assert text == command.get_short_help_str(limit=len(text)), name


def test_lazy_help_is_the_same_as_with_every_command_loaded(capsys):
    """The top-level help from the stand-ins (a fresh interpreter, nothing loaded) equals the
    help printed once every command is imported (this process)."""
    fresh = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys; from gffsim.cli import main; sys.exit(main(['--help']))",
        ],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    assert len(cli_module.cli.commands.values()) == len(COMMANDS)  # imports every group
    assert main(["--help"]) == 0
    assert capsys.readouterr().out == fresh.stdout


@pytest.mark.parametrize("name", sorted(cli_module._LAZY_COMMANDS))
def test_each_lazy_stand_in_gives_its_commands_own_short_help(name):
    module, attribute, help_text = cli_module._LAZY_COMMANDS[name]
    real = getattr(importlib.import_module(module), attribute)
    assert real.name == name
    stand_in = click.Command(name, help=help_text)
    for limit in (10, 30, 45, 60, 80, 120, 400):
        assert stand_in.get_short_help_str(limit) == real.get_short_help_str(limit), limit


def command_paths(group: click.Group, path: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    found = []
    context = click.Context(group)
    for name in group.list_commands(context):
        command = group.get_command(context, name)
        assert command is not None, name
        found.append((*path, name))
        if isinstance(command, click.Group):
            found += command_paths(command, (*path, name))
    return found


def command_at(path: tuple[str, ...]) -> click.Command:
    command: click.Command = cli_module.cli
    for name in path:
        assert isinstance(command, click.Group)
        found = command.get_command(click.Context(command), name)
        assert found is not None, path
        command = found
    return command


PATHS = command_paths(cli_module.cli)


def test_every_command_is_still_there():
    assert {path[0] for path in PATHS} == COMMANDS
    assert ("tunnel", "reduce") in PATHS and ("aircraft", "export") in PATHS
    assert set(cli_module.cli.commands) == COMMANDS


@pytest.mark.parametrize("path", PATHS, ids=" ".join)
def test_every_commands_help_lists_each_of_its_options(capsys, path):
    command = command_at(path)
    assert main([*path, "--help"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"Usage: gffsim {' '.join(path)}")
    options = [p for p in command.params if isinstance(p, click.Option) and not p.hidden]
    for option in options:
        for flag in (*option.opts, *option.secondary_opts):
            assert flag in out, (path, flag)
        record = option.get_help_record(click.Context(command))
        assert record is not None and record[1] and record[1].split()[0] in out, (path, option)


# what no command's --help may load: it prints text, and each of these costs 0.2 to 1 s to import
HELP_MUST_NOT_LOAD = ("scipy", "matplotlib", "numba", "dask", "distributed")


@pytest.mark.parametrize("path", PATHS, ids=" ".join)
def test_no_commands_help_loads_scipy_matplotlib_or_numba(path):
    """A fresh ``gffsim <command> --help`` for every command and subcommand: the help is
    printed, and none of the heavy numeric or plotting libraries is imported (``gffsim tunnel
    --help`` loaded scipy.stats and scipy.special through the wind-tunnel modules)."""
    modules, done = modules_after(
        f"from gffsim.cli import main\ncode = main({[*path, '--help']!r})\nassert code == 0, code"
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith(f"Usage: gffsim {' '.join(path)}"), done.stdout[:200]
    loaded = sorted(name for name in modules if name.split(".")[0] in HELP_MUST_NOT_LOAD)
    assert loaded == [], (path, loaded[:10])


@pytest.mark.parametrize("path", [p for p in PATHS if p[0] == "tunnel"], ids=" ".join)
def test_tunnel_help_builds_no_file_schema(path):
    """The pydantic schemas of the tunnel and model files (about 80 ms to build) load when a
    file is read, not for the help; the built-in names in the help come from the library."""
    modules, done = modules_after(
        f"from gffsim.cli import main\ncode = main({[*path, '--help']!r})\nassert code == 0, code\n"
        "import gffsim.windtunnel.files as files\n"
        "assert 'ModelFile' not in vars(files) and 'TunnelFile' not in vars(files)"
    )
    assert done.returncode == 0, done.stderr
    assert "gffsim.windtunnel.schema" not in modules
    assert "gff38" in done.stdout or path == ("tunnel",), done.stdout


def test_the_deferred_options_show_the_library_and_the_vehicle_values(capsys):
    """--aircraft and --turbulence-ramp read their values on first use: the help shows the
    shipped model files and the ramp's range, and a default still applies when omitted."""
    from gffsim.vehicle import TURBULENCE_RAMP_RANGE_S

    library = resources.files("gffsim.aircraft") / "library"
    shipped = sorted(
        p.name.removesuffix(".toml") for p in library.iterdir() if p.name.endswith(".toml")
    )
    for command in ("trim", "modes", "envelope", "simulate"):
        assert main([command, "--help"]) == 0
        out = " ".join(capsys.readouterr().out.split())
        assert f"Built-in aircraft ({', '.join(shipped)})" in out, command
        assert "[default: gff14]" in out, command
    assert main(["simulate", "--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    low, high = TURBULENCE_RAMP_RANGE_S
    assert f"[{low!r}<=x<={high!r}]" in out  # click shows the floats as given
    ramp = next(p for p in command_at(("simulate",)).params if p.name == "turbulence_ramp_s")
    assert isinstance(ramp.type, click.FloatRange)
    assert (ramp.type.min, ramp.type.max) == TURBULENCE_RAMP_RANGE_S
    # the default aircraft, with no --aircraft: the paper's 20 kg GFF
    assert main(["trim", "--airspeed", "40", "--altitude", "100", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["airspeed_mps"] == 40.0


def test_an_unknown_command_is_one_line():
    """A misspelt lazy group is one line (recent click also suggests 'tunnel': it reads the
    names, which the lazy group lists without importing the modules)."""
    done = subprocess.run(
        [sys.executable, "-m", "gffsim", "tunel"], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 2
    (line,) = done.stderr.splitlines()
    assert line.startswith("gffsim: error: No such command 'tunel'."), line
    if "Did you mean" in line:
        assert line.endswith("Did you mean 'tunnel'?"), line


def test_the_paper_module_does_not_load_every_analysis():
    modules, _ = modules_after("import gffsim.paper")
    assert "gffsim.analysis.envelope" not in modules
    modules, _ = modules_after("import gffsim.analysis.response")
    assert [m for m in modules if m.split(".")[0] == "scipy"] == []


def test_the_analysis_names_load_on_first_use():
    code = (
        "import types\n"
        "import gffsim.analysis.linearize\n"  # the module first: the function must win
        "from gffsim.analysis import linearize, trim_envelope\n"
        "import gffsim.analysis as analysis\n"
        "assert callable(linearize) and not isinstance(linearize, types.ModuleType)\n"
        "assert analysis.linearize is linearize\n"
        "assert all(getattr(analysis, name) is not None for name in analysis.__all__)\n"
    )
    _, done = modules_after(code)
    assert done.returncode == 0, done.stderr


@pytest.mark.parametrize(
    ("name", "direct"),
    [
        ("doublet", lambda: inputs.doublet(0.02, 1.5, 0.4)),
        ("3211", lambda: inputs.three_two_one_one(0.02, 1.5, 0.4)),
        ("pulse", lambda: inputs.pulse(0.02, 1.5, 0.4)),
        ("step", lambda: inputs.step(0.02, 1.5)),
    ],
)
def test_the_lazy_input_shapes_are_those_of_gffsim_inputs(name, direct):
    made = cli_module._MANOEUVRES[name]
    assert made is not None
    expected = direct()  # the function of gffsim.inputs, called directly
    shape = made(0.02, 1.5, 0.4)
    times = np.linspace(0.0, 10.0, 2001)
    np.testing.assert_array_equal(shape(times), expected(times))
    assert shape.breakpoints_s == expected.breakpoints_s


def test_local_maxima_by_hand():
    # single peaks, a flat top of two (its left middle), of three (its middle); the ends never
    x = np.array([5.0, 1, 3, 1, 2, 2, 0, 4, 4, 4, 1, 9])
    assert _local_maxima(x).tolist() == [2, 4, 8]
    assert _local_maxima(np.array([1.0, 1, 1])).tolist() == []
    assert _local_maxima(np.array([0.0, 1])).tolist() == []


def test_local_maxima_match_scipy_find_peaks():
    """Small integers give many plateaus, the case where a hand-written finder goes wrong."""
    rng = np.random.default_rng(20261216)
    for size in range(40):
        for _ in range(100):
            x = rng.integers(0, 4, size).astype(float)
            expected, _ = find_peaks(x)
            found = _local_maxima(x)
            assert found.dtype == expected.dtype
            np.testing.assert_array_equal(found, expected, err_msg=str(x))
    x = np.sin(np.linspace(0, 40, 4001)) * np.exp(-np.linspace(0, 4, 4001))
    np.testing.assert_array_equal(_local_maxima(x), find_peaks(x)[0])


def test_each_identify_stand_in_gives_its_commands_own_short_help():
    # `gffsim identify --help` lists its methods without importing them; each line must be the
    # one the command itself gives once imported
    from gffsim.cli_identify import _IDENTIFY_COMMANDS

    for name, (module, attribute, help_text) in _IDENTIFY_COMMANDS.items():
        command = getattr(importlib.import_module(module), attribute)
        assert command.get_short_help_str(limit=200) == help_text, name
