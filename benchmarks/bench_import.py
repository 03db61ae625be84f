"""Benchmark: how long a fresh interpreter takes to import gffsim and to print each ``--help``.

Run on demand (never in CI timing assertions):

    python benchmarks/bench_import.py [--repeats N]

Each case runs in a new interpreter (``python -c ...`` or the ``gffsim`` console script), so the
times include Python's own start-up. The machine is noisy, so the cases are run in turns (one run
of each, then again, N times) and every figure is also given as a ratio to ``python -c pass``
measured in the same run. The goal is ``import gffsim`` and ``gffsim --help`` within 0.3 s.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import time

GOAL_S = 0.3  # import gffsim and gffsim --help, best of the runs
REFERENCE = "python -c pass"
SUBCOMMANDS = [
    "trim",
    "simulate",
    "modes",
    "envelope",
    "montecarlo",
    "paper",
    "tunnel",
    "tunnel reduce",
    "tunnel blockage",
    "scale",
    "aircraft",
    "aircraft show",
    "aircraft list",
    "aircraft export",
]  # every command and subcommand (tests/test_startup.py checks what each --help imports)


def _cli(args: list[str]) -> list[str]:
    """``gffsim ARGS`` through gffsim.cli.main in a fresh interpreter."""
    code = f"import sys; from gffsim.cli import main; sys.exit(main({args!r}))"
    return [sys.executable, "-c", code]


def cases() -> dict[str, list[str]]:
    """Name -> command line of every case, the reference first."""
    found = {
        REFERENCE: [sys.executable, "-c", "pass"],
        "python -c 'import click'": [sys.executable, "-c", "import click"],
        "import gffsim": [sys.executable, "-c", "import gffsim"],
        "import gffsim.atmosphere": [sys.executable, "-c", "import gffsim.atmosphere"],
        "import gffsim.simulate": [sys.executable, "-c", "import gffsim.simulate"],
        "gffsim.load_aircraft()": [sys.executable, "-c", "import gffsim; gffsim.load_aircraft()"],
        "gffsim --help (console script)": [shutil.which("gffsim") or "gffsim", "--help"],
        "gffsim --help": _cli(["--help"]),
    }
    for words in SUBCOMMANDS:
        found[f"gffsim {words} --help"] = _cli([*words.split(), "--help"])
    return found


def wall_times(commands: dict[str, list[str]], repeats: int) -> dict[str, list[float]]:
    """Wall times [s] of each command, run in turns ``repeats`` times."""
    times: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(repeats):
        for name, command in commands.items():
            start = time.perf_counter()
            subprocess.run(command, check=True, capture_output=True)
            times[name].append(time.perf_counter() - start)
    return times


def main(argv: list[str] | None = None) -> None:
    """Print the best and median time of each case and its ratio to ``python -c pass``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7, help="runs of each case (default 7)")
    repeats = parser.parse_args(argv).repeats
    times = wall_times(cases(), repeats)
    reference = min(times[REFERENCE])
    print(f"fresh interpreter each time, {repeats} runs of each in turns; ratio = best / best of")
    print(f"'{REFERENCE}' ({1e3 * reference:.0f} ms in this run)")
    print(f"  {'case':34s} {'best':>8s} {'median':>8s} {'ratio':>6s}")
    for name, values in times.items():
        print(
            f"  {name:34s} {1e3 * min(values):6.0f} ms {1e3 * statistics.median(values):5.0f} ms"
            f" {min(values) / reference:6.1f}"
        )
    for name in ("import gffsim", "gffsim --help", *(f"gffsim {w} --help" for w in SUBCOMMANDS)):
        best = min(times[name])
        verdict = "within" if best <= GOAL_S else "OVER"
        print(f"goal: {name} best {1e3 * best:.0f} ms, {verdict} {1e3 * GOAL_S:.0f} ms")


if __name__ == "__main__":
    main()
