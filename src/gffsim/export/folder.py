"""Writing an export's files into a new folder, all or none.

The files are written into a temporary folder beside the destination, which is then renamed
into place in one step: a reader never sees half an export, and a failure leaves nothing. The
destination must not exist or be an empty folder; anything else is refused before any work.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Mapping
from pathlib import Path, PurePosixPath

from gffsim.errors import InputError, shown
from gffsim.fileio import check_name_length

__all__ = ["check_export_folder", "write_export_folder"]

_STAGING_PREFIX = ".gffsim-export-"


def check_export_folder(path: str | os.PathLike[str], *, label: str = "--to") -> Path:
    """Check, before the work, that ``path`` can become the export folder.

    Parameters
    ----------
    path
        The folder to make: it must not exist, or be an empty folder; its parent must be a
        folder we can write in.
    label
        What named it, for the message.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    InputError
        One line naming the folder and what is wrong.
    """
    text = os.fsdecode(path)
    where = f"{label} {shown(text)}"
    if "\0" in text or not text.strip():
        raise InputError(f"{where}: give a folder name")
    target = Path(text)
    if target.is_symlink() or (target.exists() and not target.is_dir()):
        raise InputError(f"{where}: exists and is not a folder")
    if target.is_dir() and any(target.iterdir()):
        raise InputError(f"{where}: the folder exists and is not empty; give a new folder")
    parent = target.absolute().parent
    if not parent.exists():
        raise InputError(f"{where}: the folder {shown(parent)} does not exist")
    if not parent.is_dir():
        raise InputError(f"{where}: {shown(parent)} is not a folder")
    check_name_length(target.absolute(), label=label)
    try:
        probe = tempfile.mkdtemp(dir=parent, prefix=_STAGING_PREFIX)
    except OSError as error:
        raise InputError(f"{where}: cannot write in {shown(parent)} ({error.strerror})") from None
    os.rmdir(probe)
    return target


def write_export_folder(files: Mapping[str, str], path: str | os.PathLike[str]) -> Path:
    """Write ``files`` (relative POSIX path -> text) as the new folder ``path``, all or none.

    Parameters
    ----------
    files
        The export's files, by path relative to the folder.
    path
        The folder to make (:func:`check_export_folder` rules).

    Returns
    -------
    pathlib.Path
        The folder written.

    Raises
    ------
    InputError
        For a folder that cannot be made (nothing is left behind).
    """
    target = check_export_folder(path)
    parent = target.absolute().parent
    staging = Path(tempfile.mkdtemp(dir=parent, prefix=_STAGING_PREFIX))
    try:
        for relative, text in files.items():
            parts = PurePosixPath(relative).parts
            if PurePosixPath(relative).is_absolute() or ".." in parts:
                raise ValueError(f"{relative!r} is not inside the folder")  # a programming error
            destination = staging.joinpath(*parts)
            destination.parent.mkdir(parents=True, exist_ok=True)
            destination.write_text(text, encoding="utf-8")
        for folder in [staging, *(p for p in staging.rglob("*") if p.is_dir())]:
            os.chmod(folder, 0o755)
        os.rename(staging, target)  # replaces an empty folder in one step
    except OSError as error:
        shutil.rmtree(staging, ignore_errors=True)
        where = f" {shown(error.filename)}" if error.filename else ""
        raise InputError(
            f"--to {shown(os.fsdecode(path))}: cannot write the export{where} "
            f"({error.strerror or error}); nothing was written"
        ) from None
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return target
