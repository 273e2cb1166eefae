"""Writable folders for the caches of numba and matplotlib, when their own are not.

numba keeps compiled functions (``@njit(cache=True)``) beside the source (``__pycache__``) or
in the user's cache folder (``~/.cache/numba``); when neither can be written (pitchroll
installed by another user, and a HOME that is not writable: a container, a service account)
numba refuses to compile at import (``RuntimeError: cannot cache function ...: no locator
available``), a traceback for every command that solves with it. matplotlib in the same
case makes a new temporary folder on every run and says so on stderr, a line that is not
pitchroll's. Both are pointed at a folder of this user's own in the temporary directory
instead (``NUMBA_CACHE_DIR``, ``MPLCONFIGDIR``), only when theirs cannot be written and the
user has not chosen one.

A folder there that another user could have made or written is never used (numba's cache
holds code that would be loaded): a fresh private one is made instead.
"""

from __future__ import annotations

import os
import stat
import sys
import tempfile
from pathlib import Path


def _writable(folder: Path) -> bool:
    """Whether files can be created in `folder` (made if missing), as numba checks it."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except (OSError, ValueError):
        return False
    return True


def _own_private(folder: Path) -> bool:
    """Whether `folder` is a real folder of this user's that no one else may write."""
    try:
        info = os.lstat(folder)
    except OSError:
        return False
    getuid = getattr(os, "getuid", None)
    return (stat.S_ISDIR(info.st_mode) and (getuid is None or info.st_uid == getuid())
            and not info.st_mode & (stat.S_IWGRP | stat.S_IWOTH))


def private_cache_folder(name: str) -> Path | None:
    """This user's folder `name` in the temporary directory (made private, mode 0700), or a
    fresh private one when that name is taken by a folder that is not this user's alone;
    None when the temporary directory cannot be written either."""
    getuid = getattr(os, "getuid", None)
    user = getuid() if getuid is not None else os.environ.get("USERNAME", "user")
    try:
        base = Path(tempfile.gettempdir())
        folder = base / f"pitchroll-{name}-{user}"
        try:
            folder.mkdir(mode=0o700)
        except FileExistsError:
            pass
        if _own_private(folder) and _writable(folder):
            return folder
        return Path(tempfile.mkdtemp(prefix=f"pitchroll-{name}-"))
    except OSError:
        return None


def _user_cache_home() -> Path:
    return Path(os.environ.get("XDG_CACHE_HOME") or Path("~/.cache").expanduser())


def _user_config_home() -> Path:
    return Path(os.environ.get("XDG_CONFIG_HOME") or Path("~/.config").expanduser())


def compiled_cache_for(source_file: str) -> None:
    """Before a module compiles with ``@njit(cache=True)``: when numba could cache neither
    beside `source_file` nor in the user's cache folder (and ``NUMBA_CACHE_DIR`` is not set),
    set ``NUMBA_CACHE_DIR`` to :func:`private_cache_folder` (inherited by worker processes,
    and given to numba's configuration if it is loaded already)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    if _writable(Path(source_file).resolve().parent / "__pycache__"):
        return
    if _writable(_user_cache_home() / "numba"):
        return
    folder = private_cache_folder("numba")
    if folder is None:
        return
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    config = sys.modules.get("numba.core.config")
    if config is not None:
        config.CACHE_DIR = str(folder)  # type: ignore[attr-defined]


def plot_config_folder() -> None:
    """Before matplotlib is imported: when its configuration and cache folder
    (``~/.config/matplotlib``) cannot be written (and ``MPLCONFIGDIR`` is not set), set
    ``MPLCONFIGDIR`` to :func:`private_cache_folder`, so that matplotlib neither warns nor
    builds its font cache anew on every run."""
    if os.environ.get("MPLCONFIGDIR") or "matplotlib" in sys.modules:
        return
    home = _user_config_home() / "matplotlib"
    if _writable(home) and os.access(home, os.W_OK):
        return
    folder = private_cache_folder("matplotlib")
    if folder is not None:
        os.environ["MPLCONFIGDIR"] = str(folder)


__all__ = ["compiled_cache_for", "plot_config_folder", "private_cache_folder"]
