"""Every file pitchroll reads or writes goes through here: the one place for files.

Reading: checks made before a file is opened or decoded, shared by the profile readers and
the vehicle, fleet and structure loaders: only regular files of bounded size (a FIFO or a
device would block or stream forever), and text that is UTF-8 (UTF-16 and binary data are
named as such); TOML read with bounded nesting.

Writing, the one mechanism every command uses:

* :func:`check_outputs` before anything is computed: an output that is an input, a folder
  where a file is expected, ``.`` or ``..``, a missing or unwritable parent folder, two
  outputs at one path, a file name that is not valid UTF-8: refused with one line naming
  the option and the path the user gave.
* :func:`atomic_path` for every file: written beside the target, moved into place only
  when complete, with the permissions a plain ``open()`` would give (``0666`` less the
  umask; :func:`tempfile.mkstemp` alone makes ``0600``); an error names the user's path,
  never the temporary file.
* :func:`publish_folder` for output folders (reports, the demo): written as a temporary
  folder, moved into place; a manifest (:data:`FOLDER_MANIFEST`) lists the files the
  project wrote, so a later run replaces those and never deletes a file someone else put
  there.
"""

from __future__ import annotations

import codecs
import contextlib
import fnmatch
import json
import os
import shutil
import stat
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path

from pitchroll.base.errors import OptionError, PitchrollError, ProfileError
from pitchroll.base.limits import _bytes

# ------------------------------------------------------------------ inputs guarded
#: The files read while a command runs (:func:`guarding_inputs`): no output may replace one.
_GUARDED: list[list[Path]] = []


@contextlib.contextmanager
def guarding_inputs() -> Iterator[list[Path]]:
    """Within this block every file read through :func:`check_regular_file` (profiles,
    vehicles, fleets and the files they name) is an input: :func:`check_outputs` and
    :func:`atomic_path` refuse to write over it. The command line runs each command in one
    (:func:`pitchroll.cli._common.handle_errors`); a library caller outside one is free to
    write where it read."""
    noted: list[Path] = []
    _GUARDED.append(noted)
    try:
        yield noted
    finally:
        _GUARDED.remove(noted)


def note_input(path: str | Path) -> None:
    """Record `path` as an input of the running command (a no-op outside
    :func:`guarding_inputs`)."""
    if _GUARDED:
        p = Path(path)
        if all(not _same(p, q) for q in _GUARDED[-1]):
            _GUARDED[-1].append(p)


def noted_inputs() -> list[Path]:
    """The inputs recorded so far by the running command (:func:`note_input`)."""
    return list(_GUARDED[-1]) if _GUARDED else []


def _is_input(path: Path, inputs: Iterable[Path] = ()) -> bool:
    return any(_same(path, p) for p in [*inputs, *noted_inputs()])


def quoted(path: str | Path) -> str:
    """A path for a one-line message: :func:`shown`, and quoted (``'a\\nb'``) when it holds a
    line break, a tab or other control characters, so that the message stays one line."""
    text = shown(path)
    if any(ord(ch) < 32 or ord(ch) == 127 for ch in text):
        return repr(text)
    return text


def check_regular_file(
    p: Path, what: str, error: type[Exception], max_bytes: int
) -> int:
    """Refuse anything but an existing regular file of at most `max_bytes` [bytes]; return
    its size [bytes]. Shared by the profile readers and the vehicle loader; the file is
    recorded as an input of the running command (:func:`note_input`)."""
    try:
        st = os.stat(p)
    except FileNotFoundError:
        if os.path.islink(p):
            raise error(f"{quoted(p)}: a symbolic link to a missing file, not a {what} "
                        "file") from None
        raise error(f"{quoted(p)}: no such {what} file") from None
    except OSError as exc:
        raise error(f"{quoted(p)}: cannot read ({exc.strerror})") from None
    note_input(p)
    p_text = quoted(p)
    if stat.S_ISDIR(st.st_mode):
        raise error(f"{p_text}: is a directory, not a {what} file")
    if not stat.S_ISREG(st.st_mode):
        kind = (
            "a FIFO (named pipe)" if stat.S_ISFIFO(st.st_mode)
            else "a device" if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode)
            else "a socket" if stat.S_ISSOCK(st.st_mode)
            else "not a regular file"
        )
        raise error(f"{p_text}: is {kind}, not a regular {what} file; save the data to a file "
                    "first")
    if st.st_size > max_bytes:
        raise error(
            f"{p_text}: file of {_bytes(st.st_size)} is larger than the limit of "
            f"{_bytes(max_bytes)} for a {what} file"
        )
    return int(st.st_size)


#: Byte-order marks of encodings that are not UTF-8.
_OTHER_BOMS = (
    (codecs.BOM_UTF32_LE, "UTF-32"),
    (codecs.BOM_UTF32_BE, "UTF-32"),
    (codecs.BOM_UTF16_LE, "UTF-16"),
    (codecs.BOM_UTF16_BE, "UTF-16"),
)


def check_text_head(p: Path, head: bytes, what: str) -> bytes:
    """The first bytes of a text file (or of a text header) without a UTF-8 byte-order
    mark; a ProfileError for UTF-16/UTF-32 text ("save as UTF-8") and for binary data.

    Parameters
    ----------
    p : Path
        The file, for messages.
    head : bytes
        Its first bytes (a few KiB are enough).
    what : str
        What the file should be, for the message (e.g. ``"a text profile"``).
    """
    for bom, name in _OTHER_BOMS:
        if head.startswith(bom):
            raise ProfileError(f"{quoted(p)}: {name} text; save it as UTF-8 (or ASCII) and "
                               "read that")
    if head.startswith(codecs.BOM_UTF8):
        head = head[len(codecs.BOM_UTF8):]
    sample = head[:4096]
    if b"\x00" in sample:
        # UTF-16 without a byte-order mark: every other byte of ASCII text is NUL
        even, odd = sample[0::2], sample[1::2]
        if len(sample) >= 4 and (
            (even.count(0) < 0.1 * len(even) and odd.count(0) > 0.9 * len(odd))
            or (odd.count(0) < 0.1 * len(odd) and even.count(0) > 0.9 * len(even))
        ):
            raise ProfileError(f"{quoted(p)}: UTF-16 text; save it as UTF-8 (or ASCII) and "
                               "read that")
        raise ProfileError(f"{quoted(p)}: binary data, not {what}")
    return head




#: Deepest nesting of arrays and inline tables accepted in a TOML file [-]: far more than any
#: vehicle or fleet file needs (2), far less than what overflows the parser's recursion.
MAX_TOML_NESTING = 32


#: Most parts of one dotted key (``a.b.c`` has 3) in a TOML file [-]: a vehicle or fleet file
#: needs 3; Python's TOML parser takes time quadratic in the parts (150,000 parts, 300 KB,
#: took minutes), so a longer key is refused before parsing.
MAX_TOML_KEY_PARTS = 64
#: Most key/value pairs of one TOML file [-] (each ``=`` outside strings and comments).
MAX_TOML_KEYS = 100_000
#: Characters that may stand between the parts of one dotted key (besides quoted parts).
_KEY_CHARS = frozenset("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-+ \t")


def _toml_shape(text: str) -> tuple[int, int, int]:
    """The deepest nesting of ``[`` / ``{`` (table headers ``[[a.b]]`` count 2), the most parts
    of one dotted key (a run of dots joined by key characters or quoted parts; a number such
    as ``1.5`` counts 2, which only errs high) and the number of ``=``, all outside strings
    and comments: upper bounds of the document's shape, found in one pass."""
    depth = deepest = 0
    dots = most_dots = 0
    keys = 0
    quote = ""
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if quote:
            if ch == "\\" and quote in ('"', '"""'):
                i += 2
                continue
            if text.startswith(quote, i):
                i += len(quote)
                quote = ""
                continue
            if ch == "\n" and len(quote) == 1:
                quote = ""  # an unterminated one-line string: tomllib will say so
                dots = 0
        elif ch == "#":
            end = text.find("\n", i)
            i = n if end < 0 else end
            continue
        elif ch in "\"'":
            quote = ch * 3 if text.startswith(ch * 3, i) else ch
            i += len(quote)
            continue
        elif ch == ".":
            dots += 1
            most_dots = max(most_dots, dots)
        elif ch not in _KEY_CHARS:
            dots = 0
            if ch == "=":
                keys += 1
            elif ch in "[{":
                depth += 1
                deepest = max(deepest, depth)
            elif ch in "]}":
                depth = max(depth - 1, 0)
        i += 1
    return deepest, most_dots + 1, keys


def read_toml(p: Path, what: str, error: type[Exception]) -> dict[str, object]:
    """Read a TOML file (a vehicle or a fleet) through the checks every reader makes.

    Only a name that is valid UTF-8 and a regular file of at most
    :data:`pitchroll.base.limits.MAX_TOML_BYTES`; UTF-8 text, with
    or without a byte-order mark (UTF-16/UTF-32 and binary data are named as such); nesting
    of at most :data:`MAX_TOML_NESTING` arrays or inline tables (deeper nesting overflows
    Python's TOML parser), dotted keys of at most :data:`MAX_TOML_KEY_PARTS` parts and at
    most :data:`MAX_TOML_KEYS` keys (the parser is quadratic in a key's parts), all checked
    before parsing. Every failure is one line of `error` naming the file.

    Parameters
    ----------
    p : Path
        The file.
    what : str
        What it should be, for messages (``"vehicle"`` or ``"fleet"``).
    error : type
        The exception raised (:class:`pitchroll.base.errors.VehicleError` for vehicles and fleets).
    """

    from pitchroll.base.limits import MAX_TOML_BYTES

    try:  # a name that is not UTF-8 is refused as for every other input (issue 14)
        check_name(p)
    except PitchrollError as exc:
        raise error(str(exc)) from None
    check_regular_file(p, f"{what} TOML", error, MAX_TOML_BYTES)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise error(f"{quoted(p)}: cannot read {what} file ({exc.strerror})") from None
    try:
        check_text_head(p, raw[:8192], f"a {what} TOML file")  # UTF-16/32, binary: named
    except ProfileError as exc:
        raise error(str(exc)) from None
    if raw.startswith(codecs.BOM_UTF8):  # Windows editors write one: accepted
        raw = raw[len(codecs.BOM_UTF8):]
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise error(
            f"{quoted(p)}, line {line}: byte 0x{raw[exc.start]:02x} is not UTF-8; save the {what} "
            "TOML file as UTF-8"
        ) from None
    return parse_toml(text, quoted(p), what, error)


def parse_toml(text: str, where: str, what: str, error: type[Exception]) -> dict[str, object]:
    """Parse TOML text through the checks made before parsing (nesting, dotted-key parts,
    keys: :func:`read_toml`): the one TOML parser of the package (files and text alike).

    Parameters
    ----------
    text : str
        The document (a leading byte-order mark is dropped).
    where : str
        Its name in messages (the file).
    what : str
        What it should be (``"vehicle"``, ``"fleet"``).
    error : type
        The exception raised, one line naming `where`.
    """
    import tomllib

    text = text.removeprefix("\ufeff")
    deepest, parts, keys = _toml_shape(text)
    if deepest > MAX_TOML_NESTING:
        raise error(
            f"{where}: arrays or inline tables nested {deepest} deep; a {what} TOML file "
            f"allows at most {MAX_TOML_NESTING}"
        )
    if parts > MAX_TOML_KEY_PARTS:  # tomllib is quadratic in them: refused before parsing
        raise error(
            f"{where}: a dotted key of {parts} parts (a.b.c...); a {what} TOML file allows "
            f"at most {MAX_TOML_KEY_PARTS}"
        )
    if keys > MAX_TOML_KEYS:
        raise error(
            f"{where}: {keys} keys; a {what} TOML file allows at most {MAX_TOML_KEYS}"
        )
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        first = str(exc).splitlines()[0] if str(exc) else "invalid TOML"
        raise error(f"{where}: not a valid TOML {what} file ({first})") from None
    except RecursionError:  # pragma: no cover - the nesting check comes first
        raise error(f"{where}: nested too deeply to read as a {what} TOML file") from None
    except ValueError:  # an integer of more digits than Python converts (4300)
        raise error(f"{where}: an integer of thousands of digits; a {what} TOML file allows "
                    f"integers of {_INT_RANGE_TEXT} (TOML's 64 bits)") from None
    _check_integers(data, where, what, error)
    return data


#: Integers a TOML file may hold (TOML 1.0: 64-bit signed; Python's parser takes any size,
#: and a larger one overflows the float it becomes: issue 21).
_INT_MIN, _INT_MAX = -(2**63), 2**63 - 1
_INT_RANGE_TEXT = "-2^63 to 2^63-1"


def _check_integers(value: object, where: str, what: str, error: type[Exception],
                    key: str = "") -> None:
    """Refuse an integer outside TOML's 64-bit range anywhere in `value`, naming its key."""
    if isinstance(value, dict):
        for k, v in value.items():
            _check_integers(v, where, what, error, f"{key}.{k}" if key else str(k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _check_integers(v, where, what, error, f"{key}[{i + 1}]")
    elif isinstance(value, int) and not isinstance(value, bool) and \
            not _INT_MIN <= value <= _INT_MAX:
        raise error(f"{where}: {key}: an integer of {len(str(abs(value)))} digits; a {what} "
                    f"TOML file allows integers of {_INT_RANGE_TEXT} (TOML's 64 bits)")


#: File that marks a folder as written by pitchroll and lists the files it wrote there.
FOLDER_MANIFEST = ".pitchroll-report"
_MANIFEST_FORMAT = "pitchroll-folder"
#: Files of reports and demos written before the manifest listed them (the marker was a
#: plain line of text): these names are taken to be the project's.
_LEGACY_OWN = ("index.html", "psd.csv", "psd.png", "roughness.csv", "statistics.csv",
               "beta_*.csv", "beta_*.png", "spacing_*.csv", "spacing_*.png",
               "forces_*.csv", "forces_*.png")


# ------------------------------------------------------------------------ permissions
def current_umask() -> int:
    """The process's umask (read from ``/proc`` where possible, so nothing is changed)."""
    with contextlib.suppress(OSError, ValueError):
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    mask = os.umask(0o022)  # the only portable way to read it: set and restore at once
    os.umask(mask)
    return mask


def file_mode() -> int:
    """Permissions of a new file as ``open()`` makes them: ``0o666`` less the umask."""
    return 0o666 & ~current_umask()


def dir_mode() -> int:
    """Permissions of a new folder as ``mkdir`` makes them: ``0o777`` less the umask."""
    return 0o777 & ~current_umask()


# ------------------------------------------------------------------ checking paths
def shown(path: str | Path) -> str:
    """A path as text that can always be printed: undecodable bytes as ``\\xNN``."""
    return os.fsencode(os.fspath(path)).decode("utf-8", "backslashreplace")


def check_name(path: str | Path, what: str = "") -> None:
    """Refuse a path that is not valid UTF-8 (a name no table, HTML page or NetCDF can hold).

    Raises
    ------
    OptionError
        Naming the path with its bad bytes as ``\\xNN``.
    """
    text = os.fspath(path)
    try:
        os.fsencode(text).decode("utf-8")
        text.encode("utf-8")
    except UnicodeError:
        lead = f"{what} " if what else ""
        raise OptionError(
            f"{lead}{quoted(text)}: the file name is not valid UTF-8; rename it (e.g. with "
            "convmv) to use it with pitchroll"
        ) from None


def _real(path: Path) -> Path:
    """`path` with symbolic links resolved as far as they go (a link loop, which
    :meth:`pathlib.Path.resolve` reports as a RuntimeError, stays as it is)."""
    return Path(os.path.realpath(path))


def _same(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        return os.path.abspath(a) == os.path.abspath(b) or _real(a) == _real(b)


def _inside(path: Path, folder: Path) -> bool:
    """Whether `path` is `folder` or lies inside it (symbolic links resolved)."""
    p, f = _real(path), _real(folder)
    return p == f or f in p.parents


def check_outputs(
    files: Iterable[tuple[str, str | Path | None]] = (),
    inputs: Iterable[str | Path] = (),
    *,
    folders: Iterable[tuple[str, str | Path | None]] = (),
) -> None:
    """Refuse output paths that cannot or must not be written, before anything is computed.

    Parameters
    ----------
    files : iterable of (str, path or None)
        Output files as (option, path); ``None`` (option not given) is skipped.
    inputs : iterable of path
        The files the command reads: no output may be one of them (nor hold one, for a
        folder), and each name must be valid UTF-8. Every file read so far under
        :func:`guarding_inputs` (vehicles, fleets and the files they name) counts too.
    folders : iterable of (str, path or None)
        Output folders that are written whole and replaced (a report, the demo).

    Raises
    ------
    OptionError
        One line naming the option, the path as given and what is wrong: an output that is
        an input or the same as another output; ``.``, ``..``, a folder where a file is
        expected, or a non-regular file (a FIFO, a device); a folder output that is a
        file, the working folder or one of its parents, or holds an input; a parent folder
        that is missing or not writable; a name that is not valid UTF-8.
    """
    ins = [Path(p) for p in inputs]
    for p in ins:
        check_name(p)
    ins += [p for p in noted_inputs() if all(not _same(p, q) for q in ins)]
    seen: list[tuple[str, Path]] = []
    for option, given in files:
        if given is None:
            continue
        if not os.fspath(given):  # Path("") is "." and would be called a folder
            raise OptionError(f"{option}: the file name is empty; give an output file name")
        path = Path(given)
        check_name(path, option)
        text = quoted(given)
        last = os.path.basename(os.fspath(given).rstrip("/" + os.sep))
        if last in ("", ".", "..") or os.fspath(given).endswith(("/", os.sep)) or path.is_dir():
            raise OptionError(f"{option} {text}: is a folder; give an output file name")
        if path.exists() and not path.is_file():
            raise OptionError(
                f"{option} {text}: is not a regular file (a pipe or a device); give an "
                "output file name"
            )
        _check_parent(option, path)
        _check_replaceable(option, path)
        for p in ins:
            if _same(path, p):
                raise OptionError(
                    f"{option} {text}: is an input of this command; writing it would destroy "
                    "the input; give another output file name"
                )
        _check_distinct(option, path, seen)
    for option, given in folders:
        if given is None:
            continue
        if not os.fspath(given):
            raise OptionError(f"{option}: the folder name is empty; give an output folder")
        path = Path(given)
        check_name(path, option)
        text = quoted(given)
        if path.exists() and not path.is_dir():
            raise OptionError(f"{option} {text}: exists and is not a folder; give a folder")
        cwd = Path.cwd()
        last = os.path.basename(os.fspath(given).rstrip("/" + os.sep))
        if last in ("", ".", "..") or _inside(cwd, path):
            raise OptionError(
                f"{option} {text}: is the working folder or one of its parents; give the "
                f"output a folder of its own (e.g. {option} report)"
            )
        _check_parent(option, path)
        for p in ins:
            if _inside(p, path):
                raise OptionError(
                    f"{option} {text}: holds the input {quoted(p)}; writing the folder could "
                    "destroy it; give another output folder"
                )
        _check_distinct(option, path, seen)


def _check_parent(option: str, path: Path) -> None:
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise OptionError(f"{option} {quoted(path)}: the folder {quoted(parent)} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OptionError(f"{option} {quoted(path)}: the folder {quoted(parent)} is not writable")


def _check_replaceable(option: str, path: Path) -> None:
    """Refuse an existing output file that its owner made read-only: the file is replaced
    by renaming a new one over it, which its write protection would not stop."""
    if path.is_file() and not os.access(path, os.W_OK):
        raise OptionError(
            f"{option} {quoted(path)}: exists and is read-only; pitchroll does not replace a "
            "write-protected file: make it writable or give another output file name"
        )


def _check_distinct(option: str, path: Path, seen: list[tuple[str, Path]]) -> None:
    for other_option, other in seen:
        if _same(path, other) or _inside(path, other) or _inside(other, path):
            raise OptionError(
                f"{option} {quoted(path)}: is also the output of {other_option}; give each "
                "output its own path"
            )
    seen.append((option, path))


# ------------------------------------------------------------------------ writing files
def renamed_error(exc: BaseException, tmp: str | Path, target: str | Path) -> BaseException:
    """`exc` naming `target` where it named the temporary `tmp` (a file or a folder, whose
    files it then names inside `target`); `exc` itself if it names neither."""
    return _renamed(exc, os.fspath(tmp), Path(target)) or exc


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside `path`; move it into place only if the block succeeds.

    The file gets the permissions ``open()`` would give it (``0666`` less the umask), and
    an error raised in the block names `path`, not the temporary file.
    """
    target = Path(path)
    if target.is_dir():
        raise OptionError(f"{quoted(target)}: is a folder; give an output file name")
    if _is_input(target):  # the last guard: checked before anything is computed as well
        raise OptionError(f"{quoted(target)}: is an input of this command; writing it would "
                          "destroy the input; give another output file name")
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise OptionError(f"{quoted(target)}: the folder {quoted(parent)} does not exist")
    if target.is_file() and not os.access(target, os.W_OK):  # checked before, too
        raise OptionError(f"{quoted(target)}: exists and is read-only; pitchroll does not "
                          "replace a write-protected file: make it writable or give another "
                          "output file name")
    try:
        fd, tmp = tempfile.mkstemp(dir=parent, prefix=f".{target.name}.", suffix=target.suffix)
    except OSError as exc:  # name the file the user asked for, not our temporary one
        raise type(exc)(exc.errno, exc.strerror or str(exc), str(target)) from None
    os.close(fd)
    try:
        try:
            yield Path(tmp)
        except BaseException as exc:
            renamed = _renamed(exc, tmp, target)
            if renamed is None:
                raise
            raise renamed from None
        os.chmod(tmp, file_mode())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _renamed(exc: BaseException, tmp: str, target: Path) -> BaseException | None:
    """`exc` with the temporary path replaced by the target's, or None if it names neither."""
    if isinstance(exc, OSError) and exc.filename is None:  # a write's "No space left on
        try:  # device" names no file: name the user's
            return type(exc)(exc.errno, exc.strerror or str(exc), str(target))
        except TypeError:  # an OSError subclass with a constructor of its own
            return None
    if isinstance(exc, OSError) and exc.filename is not None:
        name = os.fspath(exc.filename)
        if isinstance(name, str) and name.startswith(tmp):
            return type(exc)(exc.errno, exc.strerror or str(exc), str(target) + name[len(tmp):])
        return None
    if isinstance(exc, RuntimeError) and str(exc).startswith("NetCDF:"):  # netCDF4, full disk
        return OptionError(f"{quoted(target)}: writing failed ({exc}): is the disk full or the "
                           "folder not writable? The file was not written")
    text = str(exc)
    if not isinstance(exc, Exception) or tmp not in text:
        return None
    text = text.replace(tmp, str(target)).replace(os.path.basename(tmp), target.name)
    if isinstance(exc, PitchrollError):
        return type(exc)(text)
    return OptionError(f"{quoted(target)}: cannot be written ({type(exc).__name__}: {text})")


# ---------------------------------------------------------------------- output folders
def make_temporary_folder(target: str | Path) -> Path:
    """An empty temporary folder beside `target` for :func:`publish_folder` to move in."""
    target = Path(target)
    parent = target.parent if str(target.parent) else Path(".")
    return Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=parent))


def _listing(folder: Path) -> set[str]:
    """Every file (and symbolic link) below `folder`, as POSIX paths relative to it, and
    every empty folder (with a trailing ``/``, so that someone's empty folder counts too)."""
    out: set[str] = set()
    for root, dirs, names in os.walk(folder, followlinks=False):
        rel = Path(root).relative_to(folder)
        out.update((rel / n).as_posix() for n in names)
        out.update((rel / d).as_posix() for d in dirs if (Path(root) / d).is_symlink())
        if not dirs and not names and rel != Path("."):
            out.add(rel.as_posix() + "/")
    return out


def read_manifest(folder: str | Path) -> set[str] | None:
    """The files pitchroll wrote into `folder` (POSIX, relative), or None if it wrote none.

    Folders written before the manifest listed its files hold a one-line marker; their
    own files are then those named as the reports named them.
    """
    marker = Path(folder) / FOLDER_MANIFEST
    if not marker.is_file():
        return None
    try:
        data = json.loads(marker.read_text(encoding="utf-8"))
        if not isinstance(data, dict) or data.get("format") != _MANIFEST_FORMAT:
            raise ValueError
        files = data["files"]
        if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
            raise ValueError
        return {f for f in files if ".." not in Path(f).parts and not Path(f).is_absolute()}
    except (OSError, ValueError, KeyError, UnicodeError):  # an older, one-line marker
        own: set[str] = set()
        for rel in _listing(Path(folder)):
            parts = rel.split("/")
            if len(parts) == 1 and any(fnmatch.fnmatchcase(rel, pat) for pat in _LEGACY_OWN):
                own.add(rel)
            elif len(parts) > 1:  # a demo's report subfolder: its own marker says
                sub = read_manifest(Path(folder) / parts[0])
                if sub is not None and "/".join(parts[1:]) in sub | {FOLDER_MANIFEST}:
                    own.add(rel)
        return own


def write_manifest(folder: str | Path, kind: str) -> None:
    """List every file in `folder` (recursively) in its :data:`FOLDER_MANIFEST`."""
    folder = Path(folder)
    _write_listed(folder, sorted(_listing(folder) - {FOLDER_MANIFEST}), kind)


def refuse_broken_link(target: str | Path, option: str = "--out") -> None:
    """Refuse an output folder `target` that is a symbolic link leading nowhere (a loop, or
    to something missing): :meth:`pathlib.Path.exists` calls it absent, and writing would
    fail half-way with an error about a temporary folder (issue 21)."""
    target = Path(target)
    if target.is_symlink() and not target.exists():
        raise OptionError(
            f"{option} {quoted(target)}: a symbolic link that leads to no folder (a loop, or "
            "to something missing); give a folder, or a name that does not exist yet")


def check_output_folder(target: str | Path, option: str = "--out") -> None:
    """Refuse a folder output that exists and is neither empty nor a pitchroll folder."""
    target = Path(target)
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise OptionError(f"{option} {quoted(target)}: the folder {quoted(parent)} does not exist")
    refuse_broken_link(target, option)
    if target.exists():
        if not target.is_dir():
            raise OptionError(
                f"{option} {quoted(target)}: exists and is not a folder; give a report folder")
        if not os.access(target, os.W_OK | os.X_OK):  # its owner's protection: not replaced
            raise OptionError(f"{option} {quoted(target)}: the folder is not writable")
        if any(target.iterdir()) and not (target / FOLDER_MANIFEST).exists():
            raise OptionError(
                f"{option} {quoted(target)}: folder exists, is not empty and is not a pitchroll "
                "report; choose another output folder"
            )


def output_paths(folder: str | Path, names: Sequence[str],
                 record_as: str | Path | None = None) -> tuple[dict[str, str], dict[str, str]]:
    """The paths of a run's files `names` in `folder` (created if its parent exists), and
    the same names in `record_as`, the folder they will be found in once the run is published
    (:func:`publishing`; `folder` itself when None): what the writers write to, and what
    their summary records.

    Raises
    ------
    OptionError
        `folder` exists and is not a folder, or its parent does not exist.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> tmp = Path(tempfile.mkdtemp())
    >>> write, record = output_paths(tmp / "run", ["a.csv"], record_as="/final")
    >>> Path(write["a.csv"]).parent.is_dir(), record["a.csv"]
    (True, '/final/a.csv')
    """
    out = Path(folder)
    if out.exists() and not out.is_dir():
        raise OptionError(f"--out {quoted(out)}: exists and is not a folder")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        raise OptionError(f"--out {quoted(out)}: the folder {quoted(parent)} does not exist")
    out.mkdir(exist_ok=True)
    files = {name: str(out / name) for name in names}
    recorded = files if record_as is None else {name: str(Path(record_as) / name)
                                                for name in names}
    return files, recorded


@contextlib.contextmanager
def publishing(target: str | Path, kind: str) -> Iterator[Path]:
    """A temporary folder beside `target` to write a run's files into; when the block ends
    without an error it is published as `target` (:func:`publish_folder`), and in any case it
    is gone afterwards: an interrupted or failing run leaves `target` as it was.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> out = Path(tempfile.mkdtemp()) / "out"
    >>> with publishing(out, "example") as tmp:
    ...     _ = (tmp / "a.txt").write_text("a")
    >>> sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    ['a.txt']
    """
    tmp = make_temporary_folder(target)
    try:
        yield tmp
        publish_folder(tmp, target, kind=kind)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def publish_folder(tmp: str | Path, target: str | Path, kind: str = "report") -> None:
    """Move the finished folder `tmp` to `target` (both in one parent folder).

    The manifest listing `tmp`'s files is written first. A missing or empty `target`, or one
    holding only pitchroll's files, is replaced at once (:func:`os.replace`; the old one is
    kept until the new one is in place). A `target` that also holds files pitchroll did not
    write keeps them: pitchroll's files are replaced one by one, its obsolete ones removed,
    the others left untouched.

    Raises
    ------
    OptionError
        `target` is not a folder, is a non-empty folder pitchroll did not write, or holds a
        file of someone else's where the new folder has one of the same name.
    """
    tmp, target = Path(tmp), Path(target)
    try:
        write_manifest(tmp, kind)
        _set_modes(tmp)
        check_output_folder(target)
        if not target.exists():
            os.replace(tmp, target)
            return
        own = read_manifest(target) or set()
        foreign = _listing(target) - own - {FOLDER_MANIFEST}
        if not foreign:
            _swap(tmp, target)
            return
        new = _listing(tmp) - {FOLDER_MANIFEST}
        clash = sorted(new & foreign) + [rel for rel in sorted(new) if _blocked(target, rel)]
        if clash:
            raise OptionError(
                f"--out {quoted(target)}: holds {quoted(clash[0])}, which pitchroll did not "
                "write and would now overwrite; move it or choose another output folder"
            )
        _replace_own(tmp, target, own, new, kind)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def _blocked(target: Path, rel: str) -> bool:
    """Whether a folder stands where `rel` goes, or a file where one of its folders goes."""
    dest = target / rel
    if dest.is_dir() and not dest.is_symlink():
        return True
    parents = dest.relative_to(target).parents[:-1]
    return any((target / q).exists() and not (target / q).is_dir() for q in parents)


def _set_modes(folder: Path) -> None:
    """Folders made by ``mkdtemp`` are private: give them (all levels) the umask's mode."""
    mode = dir_mode()
    os.chmod(folder, mode)
    for root, dirs, _ in os.walk(folder):
        for d in dirs:
            if not (Path(root) / d).is_symlink():
                os.chmod(Path(root) / d, mode)


def _swap(tmp: Path, target: Path) -> None:
    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=tmp.parent))
    old.rmdir()
    os.replace(target, old)
    try:
        os.replace(tmp, target)
    except BaseException:
        os.replace(old, target)
        raise
    if old.is_symlink():  # the target was a link to an earlier report: only the link goes
        old.unlink()
    else:
        shutil.rmtree(old, ignore_errors=True)


def _replace_own(tmp: Path, target: Path, own: set[str], new: set[str], kind: str) -> None:
    """Replace pitchroll's files in `target` by `tmp`'s, one by one, leaving all others.

    The manifest is first written for the union of old and new files, so that an
    interruption part-way leaves no file of pitchroll's unlisted (and none of the
    user's listed).
    """
    _write_listed(target, sorted(own | new), kind)
    mode = dir_mode()
    for rel in sorted(new):
        dest = target / rel
        for parent in reversed(dest.relative_to(target).parents[:-1]):
            d = target / parent
            if not d.is_dir():
                d.mkdir()
                os.chmod(d, mode)
        os.replace(tmp / rel, dest)
    for rel in sorted(own - new):
        with contextlib.suppress(OSError):
            (target / rel).unlink()
        with contextlib.suppress(OSError):  # a folder of pitchroll's left empty
            parent = (target / rel).parent
            while parent != target and not any(parent.iterdir()):
                parent.rmdir()
                parent = parent.parent
    _write_listed(target, sorted(new), kind)


def _write_listed(folder: Path, files: Sequence[str], kind: str) -> None:
    record = {"format": _MANIFEST_FORMAT, "kind": kind, "files": list(files),
              "note": "files written by pitchroll; a later run replaces only these"}
    with atomic_path(folder / FOLDER_MANIFEST) as tmp:
        tmp.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")


