"""The input files of a batch, found and grouped into tasks.

:func:`expand_inputs` turns paths, folders (searched recursively) and glob patterns into the
profile files of a batch: files inside OUTDIR are never inputs, and names that are not UTF-8
are refused up front (no table could hold them). :func:`groups_of` groups the files left to
do into tasks of a fixed size (``--files-per-task N``). Without one, :class:`TaskSizer` sizes
each task from what the finished ones took: one file of 2,000 to 20,000 samples takes 5-40 ms
with the spectral solver, the same order as the scheduler's cost per task, so small files are
grouped (up to :data:`DEFAULT_FILES_PER_TASK`); a nonlinear or a long file takes seconds, and
is a task alone. A task aims at :data:`TASK_TARGET_S` of work, so that the bar moves and an
interruption (which loses the tasks under way) loses a few seconds. A fleet batch's section
is a whole fleet's solutions, one per task (:data:`DEFAULT_SECTIONS_PER_TASK`).
"""

from __future__ import annotations

import glob
import os
from collections.abc import Sequence
from pathlib import Path

from pitchroll.base.errors import OptionError
from pitchroll.base.files import check_name, shown

#: Files per Dask task: enough that the scheduler's ~1 ms per task is small beside
#: the task's own work (25 files x 5-40 ms), few enough to spread over the workers.
DEFAULT_FILES_PER_TASK = 25
#: Sections per task: one section is a whole fleet's solutions (0.1-10 s), far above the
#: scheduler's cost per task.
DEFAULT_SECTIONS_PER_TASK = 1
#: Seconds of work a task aims at when the batch sizes its tasks [s]: some 1000 times the
#: scheduler's cost per task, and what a worker loses to Ctrl-C.
TASK_TARGET_S = 1.0
#: Tasks in flight per worker thread when the batch sizes its tasks: one running, one queued.
TASKS_IN_FLIGHT = 2


class TaskSizer:
    """Files per task, from the seconds per file the finished tasks took.

    The first tasks hold one file each (nothing is known yet); then each task holds as
    many files as take :data:`TASK_TARGET_S`, at most `limit`, and at most a share of what
    is left such that every worker still gets some at the end.

    Parameters
    ----------
    n_workers : int
        Worker threads of the cluster, >= 1.
    limit : int
        Most files per task.

    Examples
    --------
    >>> sizer = TaskSizer(n_workers=2)
    >>> sizer.next_size(n_left=1000)       # nothing measured yet: one file
    1
    >>> sizer.record(n_files=1, elapsed_s=0.02)
    >>> sizer.next_size(n_left=1000)       # 20 ms a file: 25 (the limit) make 0.5 s
    25
    >>> sizer.next_size(n_left=40)         # the end: 40 files over 2 workers, 2 in flight
    10
    >>> sizer.record(n_files=1, elapsed_s=5.0)   # a slow file: the mean is 2.5 s a file
    >>> sizer.next_size(n_left=1000)
    1
    """

    def __init__(self, n_workers: int, limit: int = DEFAULT_FILES_PER_TASK) -> None:
        self.n_workers = max(1, int(n_workers))
        self.limit = max(1, int(limit))
        self._files = 0
        self._seconds = 0.0

    def record(self, n_files: int, elapsed_s: float) -> None:
        """A finished task: `n_files` in `elapsed_s` seconds of the worker's time [s]."""
        if n_files > 0 and elapsed_s >= 0:
            self._files += n_files
            self._seconds += elapsed_s

    def next_size(self, n_left: int) -> int:
        """Files for the next task, `n_left` files not yet given to a task."""
        if self._files == 0:
            return 1
        per_file = max(self._seconds / self._files, 1e-6)
        share = -(-n_left // (self.n_workers * TASKS_IN_FLIGHT))  # ceil
        return max(1, min(self.limit, int(TASK_TARGET_S / per_file), share))


def expand_inputs(
    specs: Sequence[str | Path], exclude: str | Path | None = None
) -> list[Path]:
    """Profile files named by paths, folders (searched recursively) and glob patterns.

    A file named outright is taken whatever its suffix (the text reader is the
    fallback); files found in folders or by patterns must have a suffix of
    :func:`pitchroll.road.io.supported_suffixes`, and hidden files are left out.
    ``@LIST`` names a text file of such specs, one a line (blank lines and lines starting
    with ``#`` skipped; relative paths from the list's folder): a batch's ``lift_off.txt``,
    say.

    Parameters
    ----------
    specs : sequence of str or Path
    exclude : str or Path, optional
        A folder whose files are never inputs (the batch's own OUTDIR, when it lies
        inside an input folder: its ``results.csv`` is no profile).

    Returns
    -------
    list of Path
        Resolved paths, sorted, each once.

    Raises
    ------
    OptionError
        No specs, a spec that matches no profile file, or a file name that is not
        valid UTF-8 (no table can hold it; refused before anything is written).
    """
    from pitchroll.road.io import supported_suffixes

    if not specs:
        raise OptionError("no profile files or folders given")
    specs = _with_lists(specs)
    suffixes = set(supported_suffixes())
    skip = Path(exclude).resolve() if exclude is not None else None
    found: set[Path] = set()
    for spec in specs:
        text = os.fspath(spec)
        if not text:  # Path("") is the working folder: it would be searched
            raise OptionError("an input name is empty ('' given): name a profile file, a "
                              "folder or a pattern")
        p = Path(text)
        matched: list[Path] = []
        if p.is_file():
            matched = [p]
        elif p.is_dir():
            matched = [q for q in p.rglob("*") if _is_profile(q, suffixes, relative_to=p)]
        elif glob.has_magic(text):
            for hit in glob.glob(text, recursive=True):
                q = Path(hit)
                if q.is_dir():
                    matched += [r for r in q.rglob("*") if _is_profile(r, suffixes, q)]
                elif _is_profile(q, suffixes, q.parent):
                    matched.append(q)
        resolved = [q.resolve() for q in matched]
        if skip is not None:
            resolved = [q for q in resolved if q != skip and skip not in q.parents]
        if not resolved:
            allowed = ", ".join(sorted(suffixes))
            what = "no such file or folder" if not glob.has_magic(text) else "no match"
            inside_out = skip is not None and p.is_dir() and (
                p.resolve() == skip or skip in p.resolve().parents)
            if matched or inside_out:
                what = f"only files inside --out {shown(exclude or '')}"
            elif p.is_dir() and any(q.suffix.lower() in suffixes and q.is_file()
                                    and _in_own_output(q, p) for q in p.rglob("*")):
                what = "only pitchroll's own output folders (a batch's, a report's ...)"
            raise OptionError(
                f"{shown(text)}: no profile files matched ({what}; suffixes {allowed})"
            )
        for q in resolved:
            check_name(q)
        found.update(resolved)
    return sorted(found)


def _with_lists(specs: Sequence[str | Path]) -> list[str | Path]:
    """`specs` with each ``@LIST`` replaced by the specs its file lists."""
    out: list[str | Path] = []
    for spec in specs:
        text = os.fspath(spec)
        if not (isinstance(spec, str) and text.startswith("@") and len(text) > 1):
            out.append(spec)
            continue
        listing = Path(text[1:])
        try:
            lines = listing.read_text(encoding="utf-8").splitlines()
        except (OSError, UnicodeDecodeError) as exc:
            raise OptionError(f"{shown(text)}: cannot read the list of profiles "
                              f"({getattr(exc, 'strerror', None) or exc})") from None
        named = [line.strip() for line in lines
                 if line.strip() and not line.lstrip().startswith("#")]
        if not named:
            raise OptionError(f"{shown(text)}: the list names no profile")
        out += [n if Path(n).is_absolute() else str(listing.parent / n) for n in named]
    return out


def _is_profile(path: Path, suffixes: set[str], relative_to: Path) -> bool:
    try:
        parts = path.relative_to(relative_to).parts
    except ValueError:
        parts = (path.name,)
    if any(part.startswith(".") for part in parts):
        return False
    if path.suffix.lower() not in suffixes or not path.is_file():
        return False
    return not _in_own_output(path, relative_to)


def _in_own_output(path: Path, root: Path) -> bool:
    """Whether `path`, found below the folder `root`, lies in one of pitchroll's own output
    folders there (a batch's, marked by its run file; a report's, fleet's, life's or demo's,
    by their manifest): their tables and figure data are no profiles (round four: a batch of
    a folder holding an earlier batch read its results.csv and errors.csv as roads)."""
    from pitchroll.base.files import FOLDER_MANIFEST
    from pitchroll.runs.batch.parameters import RUN_FILE

    folder = path.parent
    inside = folder == root or root in folder.parents
    while True:
        if (folder / RUN_FILE).is_file() or (folder / FOLDER_MANIFEST).is_file():
            return True
        if not inside or folder == root or folder.parent == folder:
            return False
        folder = folder.parent


def groups_of(paths: Sequence[str], size: int) -> list[list[str]]:
    """Consecutive groups of at most `size` paths."""
    return [list(paths[i : i + size]) for i in range(0, len(paths), size)]
