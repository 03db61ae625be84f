"""Design contracts (shared/DESIGN.md).

- The numeric core imports numpy, scipy, the standard library and other core modules only: no
  plotting, no command line, no file formats. Checked twice: by walking every import statement of
  every core module with ast (top level and inside functions), and by importing each core module
  in a fresh interpreter and looking at what it loaded (``sys.modules``), which also catches what
  a package ``__init__`` pulls in.
- ``import gffsim`` loads its public names on first use (PEP 562) and keeps them correct.
- Every public function documents every argument (the habit of python-control's
  docstrings_test), checked as one test that lists every miss.
"""

from __future__ import annotations

import ast
import dataclasses
import importlib
import inspect
import json
import pkgutil
import re
import subprocess
import sys
import textwrap
from importlib import metadata
from pathlib import Path

import gffsim

SOURCE = Path(gffsim.__file__).parent
CORE = [
    "atmosphere",
    "aero",
    "aircraft/model",
    "dynamics/longitudinal",
    "dynamics/kernel",
    "dynamics/tables",
    "integrator",
    "batch",
    "_numba",
    "trim",
    "inputs",
    "simulate",
    "analysis/response",
    "analysis/linearize",
    "analysis/modes",
    "analysis/handling",
    "analysis/envelope",
    "errors",
    "markdown",
    "vehicle",
    "propulsion",
    "actuators",
    "turbulence",
    "sensors",
    "similarity",
    "windtunnel/errors",
    "windtunnel/geometry",
    "windtunnel/blockage",
    "windtunnel/interference",
    "windtunnel/liftcurve",
    "windtunnel/reduction",
    "windtunnel/report",
    "windtunnel/aerotables",
    "export/jsbsim",
    "export/flightgear",
    "flightdata/data",
    "flightdata/resample",
    "flightdata/smoothing",
    "flightdata/derived",
    "flightdata/maneuvers",
    "flightdata/logsummary",
    "identification/estimates",
    "identification/output_error",
    "identification/state_space",
    "identification/regression",
    "identification/stepwise",
    "identification/fourier",
    "identification/transfer_function",
    "identification/frequency_regression",
    "identification/synthetic",
]
CORE_MODULES = {"gffsim." + m.replace("/", ".") for m in CORE}
# packages whose __init__ runs when a core module in them is imported; they may load core only
CORE_PACKAGES = {
    "gffsim",
    "gffsim.aircraft",
    "gffsim.analysis",
    "gffsim.dynamics",
    "gffsim.windtunnel",
    "gffsim.flightdata",
    "gffsim.identification",
    "gffsim.export",
}
# the packages' first-use loader (standard library only), which every package __init__ uses
PLUMBING = {"gffsim._lazy"}
ALLOWED_THIRD_PARTY = {"numpy", "scipy"}

# The output methods that DESIGN.md gives the result objects (SimulationResult .to_csv(),
# .to_pandas(), .plot(), and the same for the envelope and the linear model). They are the only
# places where a core module may import an edge module, and only inside the method, so that
# importing the core never loads it (checked in a fresh interpreter below).
EDGE_METHODS: dict[str, dict[str, set[str]]] = {
    "simulate": {
        "SimulationResult.to_csv": {"gffsim.fileio"},
        "SimulationResult.to_pandas": {"pandas"},
        "SimulationResult.plot": {"gffsim.plotting"},
    },
    "analysis/envelope": {
        "TrimEnvelope.to_csv": {"gffsim.fileio"},
        "TrimEnvelope.plot": {"gffsim.plotting"},
    },
    "analysis/linearize": {"LinearModel.to_control": {"control"}},
    # the one compiled place: numba is imported only when a kernel is first needed
    "_numba": {"available": {"numba"}, "compiled": {"numba"}},
}


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def all_imports(path: Path, package: str) -> list[tuple[str, str, int]]:
    """Every module a file imports, wherever the statement is, as (where, module, line).

    ``where`` is ``""`` at module level, else the qualified name of the enclosing function or
    class. Statements under ``if TYPE_CHECKING:`` never run and are skipped. Calls of
    ``importlib.import_module`` or ``__import__`` count as imports; with a non-literal argument
    the module is ``"<dynamic>"``. Relative imports are resolved against ``package``.
    """
    found: list[tuple[str, str, int]] = []

    def walk(node: ast.AST, scope: list[str]) -> None:
        for child in ast.iter_child_nodes(node):
            where = ".".join(scope)
            if isinstance(child, ast.If) and _is_type_checking(child.test):
                for other in child.orelse:
                    walk_one(other, scope)
                continue
            walk_one(child, scope, where)

    def walk_one(child: ast.AST, scope: list[str], where: str | None = None) -> None:
        where = ".".join(scope) if where is None else where
        if isinstance(child, ast.Import):
            found.extend((where, alias.name, child.lineno) for alias in child.names)
        elif isinstance(child, ast.ImportFrom):
            if child.level:
                base = package.split(".")
                base = base[: len(base) - child.level + 1]
                name = ".".join([*base, child.module] if child.module else base)
            else:
                name = child.module or ""
            found.append((where, name, child.lineno))
        elif isinstance(child, ast.Call) and _is_dynamic_import(child.func):
            arg = child.args[0] if child.args else None
            literal = isinstance(arg, ast.Constant) and isinstance(arg.value, str)
            found.append((where, arg.value if literal else "<dynamic>", child.lineno))  # type: ignore[union-attr]
        if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            walk(child, [*scope, child.name])
        elif not isinstance(child, ast.Import | ast.ImportFrom):
            walk(child, scope)

    walk(ast.parse(path.read_text(encoding="utf-8")), [])
    return found


def _is_dynamic_import(func: ast.expr) -> bool:
    return (isinstance(func, ast.Name) and func.id == "__import__") or (
        isinstance(func, ast.Attribute) and func.attr == "import_module"
    )


def _core_may_import(name: str) -> bool:
    root = name.split(".")[0]
    if root == "gffsim":
        return name in CORE_MODULES or name in CORE_PACKAGES or name in PLUMBING
    if root in ("tomllib",):  # a file format, even if the standard library has it
        return False
    return root in ALLOWED_THIRD_PARTY or root in sys.stdlib_module_names or root == "__future__"


def test_import_walker_sees_nested_relative_dynamic_and_skips_type_checking(tmp_path):
    sample = tmp_path / "sample.py"
    sample.write_text(
        textwrap.dedent(
            """
            from typing import TYPE_CHECKING
            import numpy as np
            if TYPE_CHECKING:
                import matplotlib
            else:
                import json
            from . import sibling
            class Result:
                def plot(self):
                    from gffsim.plotting import plot_time_history
                    def inner():
                        import pandas
            def load(name):
                import importlib
                importlib.import_module("click")
                return __import__(name)
            """
        ),
        encoding="utf-8",
    )
    got = {(where, name) for where, name, _ in all_imports(sample, "gffsim.analysis")}
    assert got == {
        ("", "typing"),
        ("", "numpy"),
        ("", "json"),
        ("", "gffsim.analysis"),
        ("Result.plot", "gffsim.plotting"),
        ("Result.plot.inner", "pandas"),
        ("load", "importlib"),
        ("load", "click"),
        ("load", "<dynamic>"),
    }


def test_numeric_core_imports_only_numpy_scipy_and_core_anywhere_in_the_file():
    """Every import statement of every core module, including those inside functions."""
    failures, used_exemptions = [], set()
    for module in CORE:
        package = "gffsim." + module.replace("/", ".").rpartition(".")[0]
        package = package.rstrip(".")
        for where, name, line in all_imports(SOURCE / f"{module}.py", package):
            if _core_may_import(name):
                continue
            if name in EDGE_METHODS.get(module, {}).get(where, set()):
                used_exemptions.add((module, where, name))
                continue
            failures.append(f"{module}.py:{line} ({where or 'module level'}) imports {name}")
    assert not failures, "the numeric core imports edge modules:\n" + "\n".join(failures)
    listed = {
        (m, w, n) for m, methods in EDGE_METHODS.items() for w, ns in methods.items() for n in ns
    }
    assert used_exemptions == listed, f"stale EDGE_METHODS entries: {listed - used_exemptions}"


def _forbidden_distributions() -> set[str]:
    """Import names of everything gffsim depends on (any extra), and their dependencies,
    except numpy and scipy: none of it may be loaded by the core."""

    def norm(text: str) -> str:
        return re.sub(r"[-_.]+", "-", text).lower()

    def requirement_names(dist: str) -> set[str]:
        try:
            requires = metadata.requires(dist) or []
        except metadata.PackageNotFoundError:
            return set()
        return {norm(re.split(r"[\s;<>=!~\[(]", r, maxsplit=1)[0]) for r in requires}

    allowed = {"numpy", "scipy", "gffsim"}
    todo, dists = requirement_names("gffsim") - allowed, set()
    while todo:
        dist = todo.pop()
        dists.add(dist)
        todo |= requirement_names(dist) - allowed - dists
    names = {
        top
        for top, owners in metadata.packages_distributions().items()
        if any(norm(owner) in dists for owner in owners)
    }
    return {name for name in names if name.isidentifier()} | {"tomllib"}


FORBIDDEN = _forbidden_distributions()

# Imports each core module in turn in one fresh interpreter. A finder placed first on
# sys.meta_path records every attempt to import a forbidden module and blocks it (so it is never
# loaded and every later attempt is seen too), naming the gffsim module that asked. Edge modules
# of gffsim itself are recorded and allowed to load; all of gffsim is unloaded between modules.
_PROBE = r"""
import importlib, json, sys

tested, core, packages, forbidden = (set(x) for x in json.loads(sys.argv[1]))
found, current = {}, None


def asker():
    # the chain of gffsim modules being imported, outermost first: "gffsim > gffsim.aircraft"
    chain, frame = [], sys._getframe(2)
    while frame is not None:
        name = frame.f_globals.get("__name__", "")
        if name.startswith("gffsim") and (not chain or chain[-1] != name):
            chain.append(name)
        frame = frame.f_back
    return " > ".join(reversed(chain)) or "?"


class Recorder:
    def find_spec(self, name, path=None, target=None):
        root = name.partition(".")[0]
        if root == "gffsim" and name not in core and name not in packages:
            found.setdefault(current, []).append(f"{asker()} imports {name}")
        elif root in forbidden:
            found.setdefault(current, []).append(f"{asker()} imports {name}")
            raise ImportError(f"{name} is blocked by the import-contract probe")
        return None


sys.meta_path.insert(0, Recorder())
for current in sorted(tested):
    for loaded in [m for m in sys.modules if m == "gffsim" or m.startswith("gffsim.")]:
        del sys.modules[loaded]
    try:
        importlib.import_module(current)
    except ImportError as error:
        found.setdefault(current, []).append(f"ImportError: {error}")
print(json.dumps(found))
"""


def test_forbidden_set_covers_the_edge_dependencies():
    # the set comes from the installed metadata; make sure it is not empty or misread
    assert {"matplotlib", "pydantic", "click", "rich", "tomli_w", "tomllib"} <= FORBIDDEN
    assert not FORBIDDEN & ALLOWED_THIRD_PARTY


def _eager_init_imports(package: str) -> list[str]:
    """Edge modules that a package ``__init__`` imports at module level."""
    path = SOURCE / package.replace("gffsim", "", 1).strip(".").replace(".", "/") / "__init__.py"
    return [
        n for where, n, _ in all_imports(path, package) if not where and not _core_may_import(n)
    ]


# every core module, and the package itself
TESTED = [*sorted(CORE_MODULES), "gffsim"]


def test_importing_a_core_module_loads_no_edge_module():
    """Each core module imported alone, fresh: what its package __init__ pulls in counts too.
    ``import gffsim`` itself is one of them."""
    argv = json.dumps(
        [TESTED, sorted(CORE_MODULES), sorted(CORE_PACKAGES | PLUMBING), sorted(FORBIDDEN)]
    )
    run = subprocess.run(
        [sys.executable, "-c", _PROBE, argv], capture_output=True, text=True, timeout=120
    )
    assert run.returncode == 0, run.stderr
    found = json.loads(run.stdout)
    report = [f"import {module}: {'; '.join(dict.fromkeys(why))}" for module, why in found.items()]
    assert not found, "importing the core loads edge modules:\n" + "\n".join(report)


def test_all_of_the_core_together_in_a_fresh_interpreter():
    """The plain second method: import every core module, then list sys.modules."""
    code = (
        "import importlib, json, sys\n"
        "start = set(sys.modules)\n"
        f"for m in {TESTED!r}: importlib.import_module(m)\n"
        "print(json.dumps(sorted(set(sys.modules) - start)))\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    loaded = json.loads(run.stdout)
    assert "numpy" in loaded and "gffsim.simulate" in loaded  # the probe did import the core
    bad = sorted({m.partition(".")[0] for m in loaded} & FORBIDDEN)
    allowed = CORE_MODULES | CORE_PACKAGES | PLUMBING
    edge = [m for m in loaded if m.startswith("gffsim") and m not in allowed]
    assert not bad and not edge, f"third party: {bad}; gffsim edge modules: {edge}"


def test_the_core_packages_load_only_core_modules_at_import():
    """The static view of what the probe above sees: each package ``__init__`` that runs when a
    core module is imported has no module-level import of an edge module."""
    assert {package: _eager_init_imports(package) for package in sorted(CORE_PACKAGES)} == {
        package: [] for package in sorted(CORE_PACKAGES)
    }


def test_the_package_loads_its_names_lazily_and_correctly():
    """``import gffsim`` is cheap, and each public name is the object its module defines, also
    after the submodules ``gffsim.trim`` and ``gffsim.simulate`` (same names as the functions)
    have been imported."""
    code = textwrap.dedent(
        """
        import json, sys
        import gffsim
        before = sorted(m for m in sys.modules if m.startswith("gffsim"))
        import gffsim.trim, gffsim.simulate
        print(json.dumps({
            "before": before,
            "trim_is_function": gffsim.trim is sys.modules["gffsim.trim"].trim,
            "simulate_is_function": gffsim.simulate is sys.modules["gffsim.simulate"].simulate,
            "sensors": gffsim.sensors.__name__,
            "dir_has_all": set(gffsim.__all__) <= set(dir(gffsim)),
            "version": gffsim.__version__,
        }))
        """
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    got = json.loads(run.stdout)
    assert got["before"] == ["gffsim", "gffsim._lazy"]  # nothing else on `import gffsim`
    assert got["trim_is_function"] and got["simulate_is_function"]
    assert got["sensors"] == "gffsim.sensors" and got["dir_has_all"]
    assert got["version"] == metadata.version("gffsim")


def test_every_public_name_of_the_package_is_its_modules_object():
    for name in gffsim.__all__:
        if name == "__version__":
            continue
        owner = importlib.import_module(gffsim._SOURCES[name])
        assert getattr(gffsim, name) is getattr(owner, name), name
    assert sorted(gffsim.__all__) == sorted({*gffsim._SOURCES, "__version__"})
    try:
        gffsim.no_such_name  # noqa: B018
    except AttributeError as error:
        assert "no_such_name" in str(error)
    else:
        raise AssertionError("an unknown name must raise AttributeError")


def public_callables():
    for info in pkgutil.walk_packages(gffsim.__path__, "gffsim."):
        if info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        for name in getattr(module, "__all__", []):
            obj = getattr(module, name)
            if (inspect.isfunction(obj) or inspect.isclass(obj)) and obj.__module__ == info.name:
                yield f"{info.name}.{name}", obj


_ENTRY_SECTIONS = ("Parameters", "Other Parameters", "Attributes")


def documented_names(doc: str) -> set[str]:
    """Names listed as entries of a numpydoc docstring's Parameters, Other Parameters or
    Attributes section: unindented lines ``name``, ``name : type`` or ``a, b : type``."""
    names: set[str] = set()
    lines, section = doc.splitlines(), None
    for k, line in enumerate(lines):
        underline = k + 1 < len(lines) and re.fullmatch(r"-{3,}", lines[k + 1].strip())
        if underline and line.strip():
            section = line.strip()
        elif section in _ENTRY_SECTIONS and line[:1].strip() and not re.fullmatch(r"-{3,}", line):
            head = line.split(" : ")[0]
            names |= {name.strip().lstrip("*") for name in head.split(",")}
    return names


def test_documented_names_reads_numpydoc_entries():
    doc = inspect.cleandoc(
        """Summary mentioning states and x.

        Parameters
        ----------
        t
            Time; the word x here is not an entry.
        gust_u_mps, gust_w_mps : array_like
            Two at once.
        **kwargs
            More.

        Returns
        -------
        y
            Not a parameter.
        """
    )
    assert documented_names(doc) == {"t", "gust_u_mps", "gust_w_mps", "kwargs"}


def test_public_api_is_documented():
    """One test for the whole API: every public function and class has a docstring; every
    argument of a public function is an entry of its Parameters section, and every field of a
    public dataclass an entry of its Attributes (or Parameters) section. All misses are listed
    together."""
    checked, failures = [], []
    for qualname, obj in public_callables():
        checked.append(qualname)
        doc = inspect.getdoc(obj)
        if not doc:
            failures.append(f"{qualname}: no docstring")
            continue
        if inspect.isfunction(obj):
            wanted = [p.name for p in inspect.signature(obj).parameters.values()]
        elif dataclasses.is_dataclass(obj):
            wanted = [f.name for f in dataclasses.fields(obj) if f.init]
        else:
            wanted = []
        listed = documented_names(doc)
        failures += [
            f"{qualname}: {name!r} is not an entry of its docstring's Parameters/Attributes"
            for name in wanted
            if name != "self" and not name.startswith("_") and name not in listed
        ]
    # the walk did find the API (a broken walk must not pass by checking nothing)
    assert {"gffsim.simulate.simulate", "gffsim.trim.trim", "gffsim.atmosphere.isa"} <= set(checked)
    assert len(checked) > 100
    assert not failures, f"{len(failures)} misses in {len(checked)} public objects:\n" + "\n".join(
        failures
    )
