"""Tunnel and test-model description files (TOML), validated with pydantic, and the built-ins.

The formats are documented in the gffsim documentation (docs/windtunnel.md in the source
repository); the built-in ``ita-tunnel`` and ``gff38`` files (``library/`` in this package) are
the reference files (the values of the paper, COB-2021-1010 §3).
Every numeric field has a plausible range (:class:`gffsim.tomlfiles.Range`); a value outside
it is one error line naming the file, the field and the range.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gffsim.tomlfiles import first_error, read_toml
from gffsim.windtunnel.errors import TunnelFileError

if TYPE_CHECKING:
    from gffsim.windtunnel.geometry import TestModel, Tunnel
    from gffsim.windtunnel.schema import ModelFile, TunnelFile, fields_markdown

__all__ = [
    "BUILTIN_MODELS",
    "BUILTIN_TUNNELS",
    "DEFAULT_MODEL",
    "DEFAULT_TUNNEL",
    "ModelFile",
    "TunnelFile",
    "fields_markdown",
    "load_model",
    "load_tunnel",
    "parse_model",
    "parse_tunnel",
]

DEFAULT_TUNNEL = "ita-tunnel"
DEFAULT_MODEL = "gff38"
_LIBRARY = resources.files("gffsim.windtunnel") / "library"
_TUNNEL_NAMES = ("ita-tunnel",)
BUILTIN_TUNNELS: tuple[str, ...] = tuple(
    sorted(
        p.name.removesuffix(".toml")
        for p in _LIBRARY.iterdir()
        if p.name.endswith(".toml") and p.name.removesuffix(".toml") in _TUNNEL_NAMES
    )
)
BUILTIN_MODELS: tuple[str, ...] = tuple(
    sorted(
        p.name.removesuffix(".toml")
        for p in _LIBRARY.iterdir()
        if p.name.endswith(".toml") and p.name.removesuffix(".toml") not in _TUNNEL_NAMES
    )
)


_SCHEMA_NAMES = ("ModelFile", "TunnelFile", "fields_markdown")


def __getattr__(name: str) -> Any:  # PEP 562: the schemas are built on first use
    if name in _SCHEMA_NAMES:
        from gffsim.windtunnel import schema

        return getattr(schema, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def parse_tunnel(data: dict[str, Any], *, origin: str = "<data>") -> Tunnel:
    """Validate the contents of a tunnel file.

    Parameters
    ----------
    data
        The parsed TOML tables.
    origin
        File name or label for error messages.

    Returns
    -------
    Tunnel
        The tunnel, SI units.

    Raises
    ------
    TunnelFileError
        Naming the origin and the first failing field.
    """
    from pydantic import ValidationError

    from gffsim.windtunnel.schema import TunnelFile

    try:
        return TunnelFile.model_validate(data).to_tunnel()
    except ValidationError as error:
        raise TunnelFileError(f"{origin}: {first_error(error)}") from None


def parse_model(data: dict[str, Any], *, origin: str = "<data>") -> TestModel:
    """Validate the contents of a test-model file.

    Parameters
    ----------
    data
        The parsed TOML tables.
    origin
        File name or label for error messages.

    Returns
    -------
    TestModel
        The model, SI units.

    Raises
    ------
    TunnelFileError
        Naming the origin and the first failing field.
    """
    from pydantic import ValidationError

    from gffsim.windtunnel.schema import ModelFile

    try:
        return ModelFile.model_validate(data).to_model()
    except ValidationError as error:
        raise TunnelFileError(f"{origin}: {first_error(error)}") from None


def _read(name_or_path: str | Path, builtins: tuple[str, ...], kind: str) -> tuple[str, dict]:
    return read_toml(
        name_or_path,
        library=_LIBRARY,
        builtins=builtins,
        kind=kind,
        error=TunnelFileError,
        what=f"{kind} file",
    )


def load_tunnel(name_or_path: str | Path = DEFAULT_TUNNEL) -> Tunnel:
    """Load a built-in tunnel by name, or a tunnel file by path.

    Parameters
    ----------
    name_or_path
        A name of :data:`BUILTIN_TUNNELS`, or a TOML file path.

    Returns
    -------
    Tunnel
        The validated tunnel.

    Raises
    ------
    TunnelFileError
        For an unknown name, an unreadable file, bad TOML or a failing field.
    """
    origin, data = _read(name_or_path, BUILTIN_TUNNELS, "tunnel")
    return parse_tunnel(data, origin=origin)


def load_model(name_or_path: str | Path = DEFAULT_MODEL) -> TestModel:
    """Load a built-in test model by name, or a model file by path.

    Parameters
    ----------
    name_or_path
        A name of :data:`BUILTIN_MODELS`, or a TOML file path.

    Returns
    -------
    TestModel
        The validated model.

    Raises
    ------
    TunnelFileError
        For an unknown name, an unreadable file, bad TOML or a failing field.
    """
    origin, data = _read(name_or_path, BUILTIN_MODELS, "model")
    return parse_model(data, origin=origin)
