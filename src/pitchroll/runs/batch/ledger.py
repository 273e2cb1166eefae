"""OUTDIR's record of truth: the part files, the lock, and what is left to do on resume.

``OUTDIR/parts/`` is the record of truth. The client writes one JSON part file per
completed task, holding the files the task covered, their result rows and their
error rows; each part is written to a temporary file, flushed with ``fsync`` and
moved into place with :func:`os.replace`, so a part is either wholly there or not
at all. From the parts, the tables (:mod:`pitchroll.runs.batch.tables`) are
consolidated (each again through a temporary file and ``os.replace``) at the end of
a run, also of an interrupted one. Why parts rather than an append-only journal:
a part is atomic by construction (no torn last line to detect after a crash), needs
no lock between writer and reader, and the cost, one small file per 25 profiles
(4,000 files for 100,000 profiles), is negligible.

* Interrupted run (Ctrl-C, client killed): what is lost is at most the tasks in
  flight, whose results had not reached the client; everything in ``parts/`` stays.
* Rerun into the same OUTDIR: files already covered by a part (by resolved path)
  are skipped (:func:`left_to_do`); ``retry_errors=True`` analyses again those whose last
  outcome was an error. ``OUTDIR/run.json`` records the parameters
  (:mod:`pitchroll.runs.batch.parameters`); resuming with different ones is refused.
* No duplicates: a path is taken once per run; when several parts name the same
  path (only after ``retry_errors``) the latest part wins at consolidation.
* A file lock (``OUTDIR/.lock``, ``fcntl.flock``, released by the OS when the process
  dies) refuses a second client writing into the same OUTDIR at the same time; run.json
  is checked again once the lock is held (no check-then-act race).
* Nothing is created before OUTDIR is known to be usable (:func:`check_output_folder`);
  a tampered run.json or part is refused with one line.
* A fleet batch (:class:`FleetOutputFolder`) writes each section's map folder before
  its part: a section whose part is recorded has its maps, and one whose map folder has
  lost a file is mapped again on the next run.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from pitchroll.base.errors import OptionError
from pitchroll.base.files import check_name, file_mode, refuse_broken_link, shown
from pitchroll.runs.batch.failures import BatchError, error_text
from pitchroll.runs.batch.parameters import RUN_FILE, RunParameters, read_run_file, run_record
from pitchroll.runs.batch.tables import write_fleet_tables, write_tables
from pitchroll.runs.batch.worker import (
    FLEET_COLUMNS,
    FLEET_UNITS,
    LIFE_UNITS,
    MAPS_DIR,
    NUMERIC_RESULT_COLUMNS,
    RESULT_UNITS,
)

PARTS_DIR = "parts"


def _fsync_write(path: Path, data: bytes) -> None:
    """Write `data` to `path` atomically: temp file in the same folder, fsync, replace.

    The file gets the umask's permissions, as :func:`pitchroll.base.files.atomic_path` gives.
    """
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=path.suffix)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fchmod(fh.fileno(), file_mode())
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _bad_part(part: Path, why: str) -> BatchError:
    return BatchError(
        f"{shown(part)}: not a pitchroll batch part ({why}); move it out of "
        f"{shown(part.parent)} to analyse its files again"
    )


def _checked_part(part: Path, numeric: Sequence[str] = NUMERIC_RESULT_COLUMNS) -> dict[str, Any]:
    """A part file's content, checked field by field (a tampered part is refused); every
    result row holds a number in each of `numeric`."""
    try:
        data = json.loads(part.read_bytes().decode("utf-8"))
    except (OSError, ValueError) as exc:
        raise _bad_part(part, f"not readable JSON: {error_text(exc)}") from None
    if not isinstance(data, dict):
        raise _bad_part(part, "not a JSON object")
    for key in ("files", "results", "errors"):
        if not isinstance(data.get(key), list):
            raise _bad_part(part, f"no list '{key}'")
    if not all(isinstance(f, str) for f in data["files"]):
        raise _bad_part(part, "a file name that is not text")
    for row in data["results"]:
        if not isinstance(row, dict) or not isinstance(row.get("profile"), str):
            raise _bad_part(part, "a result row without a profile")
        said = row.get("warnings", "")  # text (a fleet section's: a list of lines); none
        if not (isinstance(said, str) or (isinstance(said, list)  # in parts before it
                                          and all(isinstance(w, str) for w in said))):
            raise _bad_part(part, "a result row whose 'warnings' is not text")
        for column in numeric:
            value = row.get(column)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise _bad_part(part, f"a result row whose {column!r} is not a number")
    for row in data["errors"]:
        if not (isinstance(row, dict) and isinstance(row.get("profile"), str)
                and isinstance(row.get("error"), str)):
            raise _bad_part(part, "an error row without profile and error text")
    return data


def check_output_folder(path: str | Path, params: RunParameters) -> None:
    """Refuse an OUTDIR that cannot take this batch, without writing anything.

    Raises
    ------
    OptionError
        The path is a file, its parent is missing or not writable, it is a folder that
        is not writable, not empty and not a batch, or a batch made with other
        parameters.
    """
    if not os.fspath(path):  # Path("") is the working folder: the batch would write there
        raise OptionError("--out: the folder name is empty; give an output folder")
    p = Path(path)
    check_name(p, "--out")
    refuse_broken_link(p, "--out")
    if p.exists() and not p.is_dir():
        raise OptionError(f"--out {shown(p)}: is a file, not a folder")
    if not p.exists():
        parent = next((q for q in p.absolute().parents if q.exists()), Path("/"))
        if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
            raise OptionError(
                f"--out {shown(p)}: cannot create the folder ({shown(parent)} is not a "
                "writable folder)"
            )
        return
    if not os.access(p, os.W_OK | os.X_OK):
        raise OptionError(f"--out {shown(p)}: the folder is not writable")
    run_file = p / RUN_FILE
    if run_file.exists():
        parameters = read_run_file(run_file)
        try:
            diff = params.differences(parameters)
        except (TypeError, ValueError, AttributeError):
            raise OptionError(
                f"--out {shown(p)}: {RUN_FILE} is not a pitchroll batch record"
            ) from None
        if diff:
            raise OptionError(
                f"--out {shown(p)}: made with other parameters ({'; '.join(diff)}); "
                "resume with the same options or choose another folder"
            )
    elif any(q.name != ".lock" for q in p.iterdir()):
        raise OptionError(
            f"--out {shown(p)}: folder is not empty and holds no {RUN_FILE} (not a pitchroll "
            "batch); choose a new or empty folder"
        )


def read_parts(
    folder: str | Path, numeric: Sequence[str] = NUMERIC_RESULT_COLUMNS,
) -> tuple[dict[str, list[dict[str, Any]]], dict[str, dict[str, Any]]]:
    """The latest outcome per profile in OUTDIR `folder`: result rows and error rows by path.

    Raises
    ------
    BatchError
        A part file that is not one pitchroll wrote (damaged or edited).
    """
    parts = Path(folder) / PARTS_DIR
    results: dict[str, list[dict[str, Any]]] = {}
    errors: dict[str, dict[str, Any]] = {}
    if not parts.is_dir():
        return results, errors
    for part in sorted(q for q in parts.glob("*.json") if not q.name.startswith(".")):
        data = _checked_part(part, numeric)
        by_file: dict[str, list[dict[str, Any]]] = {f: [] for f in data["files"]}
        for row in data["results"]:
            by_file.setdefault(row["profile"], []).append(row)
        failed = {row["profile"]: row for row in data["errors"]}
        for f in by_file:  # later parts win (names sort by time)
            if f in failed:
                errors[f] = failed[f]
                results.pop(f, None)
            else:
                results[f] = by_file[f]
                errors.pop(f, None)
    return results, errors


class OutputFolder:
    """OUTDIR of a batch: run.json, parts/, the consolidated tables (see module docstring).

    The folder is created, its lock taken, and only then are run.json and the folder's
    content checked (:func:`check_output_folder`), so that two clients cannot both pass
    the check and write.

    Parameters
    ----------
    path : str or Path
        The folder; created if missing. An existing folder must be empty or hold a
        batch made with the same parameters.
    params : pitchroll.runs.batch.parameters.BatchParameters

    Raises
    ------
    OptionError
        The path is a file, cannot be created, is a non-batch folder that is not
        empty, was made with other parameters, or is in use by another batch.
    """

    #: Columns every result row holds as a number, and their units (run.json); a subclass
    #: for other rows (:class:`FleetOutputFolder`) sets its own and its `consolidate`.
    numeric_columns: tuple[str, ...] = NUMERIC_RESULT_COLUMNS
    units: dict[str, str] = RESULT_UNITS

    def __init__(self, path: str | Path, params: Any) -> None:
        self.path = Path(path)
        self.params = params
        self._lock_fh: Any = None
        self._prefix = f"{time.time_ns():020d}-{os.getpid()}"
        self._count = 0
        self._open()

    def _open(self) -> None:
        p = self.path
        check_output_folder(p, self.params)  # before creating anything
        try:
            p.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OptionError(
                f"--out {shown(p)}: cannot create the folder ({exc.strerror})"
            ) from None
        made_lock = not (p / ".lock").exists()
        self._lock()
        try:
            check_output_folder(p, self.params)  # again, now that no one else can write
            run_file = p / RUN_FILE
            if not run_file.exists():
                record = run_record(self.params, self.units)
                _fsync_write(run_file, (json.dumps(record, indent=2) + "\n").encode())
            if not self.parts.is_dir():
                self.parts.mkdir()
            for stale in self.parts.glob(".tmp-*"):  # from a client killed mid-write
                stale.unlink(missing_ok=True)
        except BaseException:
            self.close()
            if made_lock and not (p / RUN_FILE).exists():
                (p / ".lock").unlink(missing_ok=True)
            raise

    def _lock(self) -> None:
        try:
            import fcntl
        except ImportError:  # pragma: no cover - not on Windows
            return
        fh = open(self.path / ".lock", "a+")  # noqa: SIM115 - held open while running
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            raise OptionError(
                f"--out {shown(self.path)}: another batch is writing into this folder right now"
            ) from None
        self._lock_fh = fh

    def close(self) -> None:
        """Release the folder's lock."""
        if self._lock_fh is not None:
            self._lock_fh.close()
            self._lock_fh = None

    @property
    def parts(self) -> Path:
        """The folder of part files."""
        return self.path / PARTS_DIR

    def read_parts(self) -> tuple[dict[str, list[dict[str, Any]]], dict[str, dict[str, Any]]]:
        """The latest outcome per profile: result rows by path, error rows by path
        (:func:`read_parts`)."""
        return read_parts(self.path, self.numeric_columns)

    def write_part(self, outcome: dict[str, Any]) -> Path:
        """Record one task's outcome atomically (temp file, fsync, os.replace)."""
        self._count += 1
        path = self.parts / f"{self._prefix}-{self._count:06d}.json"
        # ensure_ascii: a name's undecodable bytes (surrogate escapes) stay as \udcNN
        _fsync_write(path, json.dumps(outcome, separators=(",", ":")).encode("ascii"))
        return path

    def consolidate(self) -> tuple[int, int]:
        """Write results.csv, results.parquet and errors.csv from the parts, atomically.

        A profile name that is not valid UTF-8 (recorded by a version that did not refuse
        such names) is written with its undecodable bytes as ``\\xNN``.

        Returns
        -------
        (int, int)
            Profiles with results, profiles with errors.
        """
        results, errors = self.read_parts()
        write_tables(self.path, results, errors, self.params.model, self.params.contact_labels)
        return len(results), len(errors)


class FleetOutputFolder(OutputFolder):
    """OUTDIR of a fleet batch: :class:`OutputFolder` with the sections'
    rows and tables (``fleet.csv``, ``worst_stretches.csv``, ``errors.csv``) and their maps
    (``maps/``)."""

    numeric_columns = FLEET_COLUMNS[1:]

    @property
    def units(self) -> dict[str, str]:  # type: ignore[override]
        """The columns' units (run.json), the life's with ``--structure``."""
        life = getattr(self.params, "structure", None) is not None
        return {**FLEET_UNITS, **(LIFE_UNITS if life else {})}

    def write_part(self, outcome: dict[str, Any]) -> Path:
        """Write the task's section maps (:func:`pitchroll.runs.fleet_files.write_outputs`, the
        writer of ``pitchroll fleet``), then record its part: a recorded section has its
        maps."""
        from pitchroll.runs.fleet_files import write_outputs

        maps = outcome.pop("maps", None) or {}
        if maps:
            (self.path / MAPS_DIR).mkdir(exist_ok=True)
        for folder, (fmap, info, road) in maps.items():
            write_outputs(fmap, info, self.path / folder, road)
        return super().write_part(outcome)

    def _has_map(self, row: dict[str, Any]) -> bool:
        from pitchroll.runs.fleet_files import OUTPUT_FILES as MAP_FILES

        if not getattr(self.params, "maps", True):
            return True  # none asked for: a recorded row is done as it is
        folder = row.get("map")
        if not isinstance(folder, str) or Path(folder).is_absolute() or ".." in Path(
                folder).parts:
            return False
        return all((self.path / folder / name).is_file() for name in MAP_FILES)

    def read_parts(self) -> tuple[dict[str, list[dict[str, Any]]], dict[str, dict[str, Any]]]:
        """The latest outcome per section (:func:`read_parts`), less the
        sections whose map folder is missing a file (or that a version without maps
        recorded): those are mapped again."""
        results, errors = super().read_parts()
        return {f: rows for f, rows in results.items()
                if all(self._has_map(r) for r in rows)}, errors

    def consolidate(self) -> tuple[int, int]:
        """Write the tables from the parts, each atomically.

        Returns
        -------
        (int, int)
            Sections with results, sections with errors.
        """
        results, errors = self.read_parts()
        write_fleet_tables(self.path, self.parts, results, errors)
        return len(results), len(errors)


def left_to_do(
    files: list[str],
    done: tuple[dict[str, Any], dict[str, Any]],
    retry_errors: bool,
) -> list[str]:
    results, errors = done
    finished = set(results) if retry_errors else set(results) | set(errors)
    return [f for f in files if f not in finished]
