"""Text/CSV profiles: distance [m] in the first column, then one or two elevation columns.

One delimiter per file, taken from the first data row: semicolon, comma, else white
space (blanks and tabs). A semicolon-separated file with commas inside its fields uses the
decimal comma (``1,25;0,0041``) and is read so (recorded in the metadata). Empty
fields (and ``nan``) are missing values (bridged if short, see below). An optional header
row (a first row whose fields are not all numbers); ``#`` starts a comment.
Units: metres by default; ``units="mm"`` (or a header name ending in ``_mm``, or
``left [mm]``, ``left (mm)``; quotes around a name dropped) scales the elevations,
``distance_units`` (or a distance header such as ``distance_ft``) the distances. A unit
given that the header contradicts, elevation columns of different units, and a header in
a unit of length not taken here (``distance_km``) are refused: the number would otherwise
be off by the ratio of the two units.
Irregular stations are resampled (see
:meth:`pitchroll.road.profile.RoadProfile.from_samples`).

Reading is streamed, so memory stays a small multiple of the samples whatever the file
size: the first 64 KiB are sniffed (encoding, header, delimiter), then the rest goes
through pyarrow's typed CSV reader in blocks into one preallocated float64 table (its
buffers from malloc, given back to the system when the read is over). Any
block pyarrow cannot take (a bad field, a ragged row, a thousands separator ...) sends the
whole file to the careful line-by-line parser, which reports exactly what and where; both
paths apply the same rules (ASCII decimal numbers only: ``0_0.05`` or non-ASCII digits are
not numbers). Files of at most :data:`SMALL_FILE_BYTES` take the careful parser directly
(faster than importing pyarrow).
"""

from __future__ import annotations

import io
import os
import re
import tempfile
from array import array
from collections.abc import Iterator
from pathlib import Path
from typing import IO

import numpy as np
from numpy.typing import NDArray

from pitchroll.base.errors import ProfileError
from pitchroll.base.limits import MAX_SAMPLES_PER_TRACK, check_samples
from pitchroll.base.memory import give_back_freed_memory
from pitchroll.road.profile import RoadProfile

#: Elevation units the text reader accepts, with their factor to metres.
UNIT_FACTORS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "um": 1e-6, "in": 0.0254, "ft": 0.3048}
_SPLIT = re.compile(r"[,;\t ]+")
#: A unit written after a column's name: ``left_mm``, ``left [mm]``, ``left (mm)``,
#: ``left_µm``; the name's quotes (``"left_mm"``) are not part of it.
_NAME_UNIT = re.compile(r"^(?P<name>.*?)(?:_(?P<suffix>[a-zµμ]+)|\s*[\[(]\s*(?P<bracket>[^\])]*?)"
                        r"\s*[\])])$", re.IGNORECASE)
#: Other spellings of the units of :data:`UNIT_FACTORS`.
_UNIT_ALIASES = {"µm": "um", "μm": "um"}
#: Units of length a header may name that the text reader does not scale: refused, never
#: read as metres (``distance_km`` would make every distance 1000 times too short).
_OTHER_LENGTH_UNITS = ("km", "mi", "mil", "mils", "yd", "dm", "nm", "µ", "μ")
#: Bytes sniffed for the layout (encoding, header, delimiter) [bytes].
SNIFF_BYTES = 64 * 1024
#: Bytes read and rewritten per chunk for pyarrow (and in the decimal-comma scan) [bytes].
BLOCK_BYTES = 1 << 20
#: pyarrow's CSV block [bytes]: its working set grows with it (~45 MiB at 1 MiB, ~20 MiB
#: at 128 KiB, measured with benchmarks/bench_memory.py); 256 KiB keeps most of the speed.
PYARROW_BLOCK_BYTES = 1 << 18
#: Files up to this size go straight to the line-by-line parser [bytes]: a few thousand rows
#: parse in milliseconds there, less than importing pyarrow takes (~0.15 s).
SMALL_FILE_BYTES = 256 * 1024
#: Longest line accepted [characters]: a profile row is a few dozen.
MAX_LINE_CHARS = 1 << 16
_NEWLINE = re.compile(rb"\r\n|\r|\n")
_COMMENT = re.compile(rb"#[^\r\n]*")


def read_text(
    path: str | Path,
    *,
    units: str | None = None,
    distance_units: str | None = None,
    max_gap_samples: int = 5,
) -> RoadProfile:
    r"""Read a text/CSV profile.

    Parameters
    ----------
    path : str or Path
        The file.
    units : str, optional
        Elevation units (``m``, ``mm``, ``cm``, ``um``, ``in``, ``ft``); default: from a
        header suffix such as ``left_mm``, else metres. Refused if the header's suffix
        says another unit.
    distance_units : str, optional
        Units of the distance column (same choices); default: from a header suffix such
        as ``distance_ft``, else metres. Refused if the header's suffix says another.
    max_gap_samples : int
        Longest run of missing values (empty, ``nan``) bridged by interpolation.

    Returns
    -------
    RoadProfile

    Examples
    --------
    The header's ``_mm`` says the elevations are millimetres; a European file's semicolons
    and decimal commas read the same:

    >>> import tempfile
    >>> rows = [(0.1 * i, i % 3) for i in range(20)]
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     plain, european = Path(folder) / "road.csv", Path(folder) / "road_eu.csv"
    ...     _ = plain.write_text("distance_m,left_mm\n"
    ...                          + "".join(f"{x:.1f},{z}\n" for x, z in rows))
    ...     _ = european.write_text("distance_m;left_mm\n"
    ...                             + "".join(f"{x:.1f};{z},0\n".replace(".", ",")
    ...                                       for x, z in rows))
    ...     road, road_eu = read_text(plain), read_text(european)
    >>> round(road.dx_m, 12), road.elevation_m[0, :4].tolist()
    (0.1, [0.0, 0.001, 0.002, 0.0])
    >>> bool(np.array_equal(road.elevation_m, road_eu.elevation_m))
    True
    """
    from pitchroll.road.io import check_path, check_text_head, read_head

    p = Path(path)
    check_path(p)
    size = os.stat(p).st_size
    raw_head = read_head(p, SNIFF_BYTES)
    head = check_text_head(p, raw_head, "a text profile")
    bom = len(raw_head) != len(head)
    if not head.strip():
        raise ProfileError(f"{p}: file is empty")
    complete = len(head) + (3 if bom else 0) >= size
    lines, offsets = _head_lines(head, complete)
    header, first_data, delimiter = _layout(lines)
    table: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
    decimal_comma = False
    if first_data is not None:
        start = offsets[first_data] + (3 if bom else 0)
        ncol = len(_split(_data_part(lines[first_data]), delimiter))
        if delimiter == ";":
            decimal_comma = _has_decimal_comma(p, start)
        if ncol in (2, 3) and size > SMALL_FILE_BYTES:
            avg = max(1.0, (offsets[-1] - offsets[first_data]) / max(1, len(lines) - first_data))
            tail = _tail(p, size)
            per_row = max(1.0, len(tail) / max(1, tail.count(b"\n") or tail.count(b"\r")))
            # plain CSV (no comments, blanks or decimal commas in the sniffed head and tail):
            # pyarrow may read the file directly; a surprise in between only means the
            # careful parser takes over
            plain = delimiter is not None and not decimal_comma and not any(
                c in chunk for chunk in (head[start - (3 if bom else 0):], tail)
                for c in (b"#", b" ", b"\t")
            )
            table = _fast_table(p, start, size, ncol, delimiter, decimal_comma,
                                min(avg, per_row), plain)
    if table is None:
        table, header, decimal_comma = _careful_table(p, delimiter)
    x, z = table
    del table
    return _to_profile(p, x, z, header, units, distance_units, max_gap_samples, decimal_comma)


def _head_lines(head: bytes, complete: bool) -> tuple[list[str], list[int]]:
    """The complete lines of the sniffed bytes (decoded) and the byte offset where each
    starts (one more offset: where the next, incomplete, line starts)."""
    lines: list[str] = []
    offsets = [0]
    pos = 0
    for m in _NEWLINE.finditer(head):
        lines.append(_decode(head[pos : m.start()]))
        pos = m.end()
        offsets.append(pos)
    if complete and pos < len(head):
        lines.append(_decode(head[pos:]))
        offsets.append(len(head))
    return lines, offsets


def _tail(p: Path, size: int) -> bytes:
    """The file's last 64 KiB: its mean line length sizes the table from the file size
    (later rows are usually the longest: more digits in the distance)."""
    with open(p, "rb") as fh:
        fh.seek(max(0, size - SNIFF_BYTES))
        return fh.read()


def _freeze(a: NDArray[np.float64]) -> None:
    """Make `a` and every array it views read-only (they are the reader's own)."""
    b: object = a
    while isinstance(b, np.ndarray):
        b.setflags(write=False)
        b = b.base


def _decode(raw: bytes) -> str:
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        return raw.decode("latin-1")


def _data_part(line: str) -> str:
    return line.split("#", 1)[0].strip()


def _split(line: str, delimiter: str | None) -> list[str]:
    if delimiter is None:
        return line.split()
    return [t.strip() for t in line.split(delimiter)]


def _all_numbers(tokens: list[str]) -> bool:
    from pitchroll.road.io import parse_float

    try:
        [parse_float(t) for t in tokens]
    except ValueError:
        return False
    return True


def _layout(lines: list[str]) -> tuple[list[str] | None, int | None, str | None]:
    """Header (if any), index of the first data line and the one delimiter of the file
    (``;``, ``,``, else white space, from the first data line)."""
    header_line: str | None = None
    for i, line in enumerate(lines):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        tokens = [t for t in _SPLIT.split(_data_part(stripped)) if t]
        if not _data_part(stripped):
            continue  # an inline comment alone
        if not _all_numbers(tokens):
            if header_line is None and not tokens[0][:1].isdigit():
                header_line = stripped
                continue
        # tabs are white space like blanks; a comma is a delimiter unless ";" is
        data = _data_part(stripped)
        delimiter = next((d for d in (";", ",") if d in data), None)
        header = None
        if header_line is not None:
            header = [t for t in _split(header_line, delimiter) if t]
        return header, i, delimiter
    header = None if header_line is None else [t for t in _SPLIT.split(header_line) if t]
    return header, None, None


def _has_decimal_comma(p: Path, start: int) -> bool:
    """Whether a ``;``-separated file has a comma in the data part of any line after
    `start` [bytes] (then the comma is its decimal mark). Streamed, line-aligned."""
    carry = b""
    with open(p, "rb") as fh:
        fh.seek(start)
        while True:
            chunk = fh.read(BLOCK_BYTES)
            data = carry + chunk
            if not chunk:
                carry = b""
            else:
                cut = max(data.rfind(b"\n"), data.rfind(b"\r"))
                data, carry = (data, b"") if cut < 0 else (data[: cut + 1], data[cut + 1 :])
            if b"," in data:
                if b"#" not in data or b"," in _COMMENT.sub(b"", data):
                    return True
            if not chunk:
                return False


class _Cleaned(io.RawIOBase):
    """The file from the first data row on, rewritten in blocks into plain CSV for pyarrow:
    comments removed, blanks around fields removed, white-space runs made one comma, and
    for the decimal comma ``;`` -> ``,`` and ``,`` -> ``.``. A ``.`` in a decimal-comma file
    (a thousands separator) stops it: the careful parser then reports the line."""

    def __init__(self, fh: IO[bytes], delimiter: str | None, decimal_comma: bool) -> None:
        super().__init__()
        self._fh = fh
        self._delimiter = delimiter
        self._decimal_comma = decimal_comma
        self._carry = b""
        self._out = memoryview(b"")
        self._eof = False
        self.failed = False

    def readable(self) -> bool:
        return True

    def readinto(self, buffer: bytearray | memoryview) -> int:  # type: ignore[override]
        while not len(self._out):
            if self._eof:
                return 0
            chunk = self._fh.read(BLOCK_BYTES)
            data = self._carry + chunk
            if not chunk:
                self._eof, self._carry = True, b""
            else:
                cut = max(data.rfind(b"\n"), data.rfind(b"\r"))
                if cut < 0:
                    if len(data) > MAX_LINE_CHARS:
                        raise _Fallback  # the careful parser names the line
                    self._carry = data
                    continue
                data, self._carry = data[: cut + 1], data[cut + 1 :]
            self._out = memoryview(self._clean(data))
        n = min(len(buffer), len(self._out))
        buffer[:n] = self._out[:n]
        self._out = self._out[n:]
        return n

    def _clean(self, data: bytes) -> bytes:
        if b"#" in data:
            data = _COMMENT.sub(b"", data)
        if b"\t" in data:
            data = data.replace(b"\t", b" ")
        if b" " in data:
            # byte-level replaces run at C speed: collapse blank runs to one blank, drop it
            # at the line ends and around a delimiter, then (white space) make it the comma
            while b"  " in data:
                data = data.replace(b"  ", b" ")
            for end in (b"\n", b"\r"):
                data = data.replace(b" " + end, end).replace(end + b" ", end)
            if data.startswith(b" "):
                data = data[1:]
            if data.endswith(b" "):
                data = data[:-1]
            if self._delimiter is None:
                data = data.replace(b" ", b",")
            else:
                d = self._delimiter.encode()
                data = data.replace(b" " + d, d).replace(d + b" ", d)
        if self._decimal_comma:
            if b"." in data:
                self.failed = True
                raise _Fallback
            data = data.translate(_DECIMAL_COMMA)
        return data


_DECIMAL_COMMA = bytes.maketrans(b";,", b",.")


class _Fallback(Exception):
    """Raised inside the fast path to hand the file to the careful parser."""


def _fast_table(
    p: Path,
    start: int,
    size: int,
    ncol: int,
    delimiter: str | None,
    decimal_comma: bool,
    bytes_per_row: float,
    plain: bool = False,
) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """The distances (n,) and elevations (ncol - 1, n) via pyarrow's streaming CSV reader,
    or None when pyarrow cannot take the file (the careful parser then reports why)."""
    import pyarrow as pa
    import pyarrow.csv as pacsv

    names = [f"c{i}" for i in range(ncol)]
    read_options = pacsv.ReadOptions(column_names=names, block_size=PYARROW_BLOCK_BYTES,
                                     use_threads=True)
    sep = "," if delimiter is None or decimal_comma else delimiter
    parse_options = pacsv.ParseOptions(delimiter=sep, quote_char=False, escape_char=False,
                                       newlines_in_values=False, ignore_empty_lines=True)
    convert_options = pacsv.ConvertOptions(
        column_types={n: pa.float64() for n in names},
        null_values=["", "nan", "NaN", "NAN", "-nan", "-NaN", "+nan"],
        strings_can_be_null=False,
        quoted_strings_can_be_null=False,
    )
    # an overestimate costs address space only (pages never written are never resident);
    # an underestimate costs a copy when the table grows
    estimate = int((size - start) / bytes_per_row * 1.05) + 64
    capacity = min(max(estimate, 64), MAX_SAMPLES_PER_TRACK + 1)
    xs = np.empty(capacity)  # untouched pages cost nothing: an overestimate is free
    zs = np.empty((ncol - 1, capacity))
    n = 0
    # every buffer of the read from malloc (pyarrow's default pool, mimalloc, would keep
    # what it frees for later), given back to the system when the read is over; the pool
    # is passed to each pyarrow object, not set process-wide (reads in other threads)
    pool = pa.system_memory_pool()
    try:
        with open(p, "rb") as fh:
            fh.seek(start)
            source: IO[bytes] | pa.NativeFile
            if plain:  # clean CSV at both ends: pyarrow reads the file itself
                source = pa.OSFile(str(p), memory_pool=pool)
                source.seek(start)
            else:
                source = io.BufferedReader(_Cleaned(fh, delimiter, decimal_comma), BLOCK_BYTES)
            reader = pacsv.open_csv(source,
                                    read_options=read_options, parse_options=parse_options,
                                    convert_options=convert_options,
                                    # malloc, not pyarrow's caching pool: freed blocks go back
                                    memory_pool=pool)
            for batch in reader:
                rows = batch.num_rows
                if n + rows > xs.size:
                    check_samples(n + rows, f"{p}: the table", ProfileError)
                    grow = max(n + rows, int(1.25 * xs.size))
                    xs = np.concatenate([xs[:n], np.empty(grow - n)])
                    zs = np.concatenate([zs[:, :n], np.empty((ncol - 1, grow - n))], axis=1)
                for j in range(ncol):
                    column = batch.column(j)
                    # a view of pyarrow's buffer when nothing is missing; NaN for nulls
                    values = (
                        np.frombuffer(column.buffers()[1], dtype=np.float64,
                                      count=len(column), offset=8 * column.offset)
                        if column.null_count == 0
                        else column.to_numpy(zero_copy_only=False)
                    )
                    if j == 0:
                        xs[n : n + rows] = values
                    else:
                        zs[j - 1, n : n + rows] = values
                n += rows
    except (pa.ArrowException, _Fallback, ValueError, OSError):
        return None
    finally:
        give_back_freed_memory()
    if n == 0:
        return None
    check_samples(n, f"{p}: the table", ProfileError)
    return xs[:n], _compact(zs, n)


def _compact(zs: NDArray[np.float64], n: int) -> NDArray[np.float64]:
    """The first `n` columns of `zs` as a C-contiguous array in zs's own memory, read-only
    (so the profile can hold it without a copy)."""
    if n != zs.shape[1]:
        flat = zs.reshape(-1)
        for j in range(1, zs.shape[0]):
            flat[j * n : (j + 1) * n] = zs[j, :n]  # numpy buffers overlapping copies
        zs = flat[: zs.shape[0] * n].reshape(zs.shape[0], n)
    return zs


def _lines(p: Path) -> Iterator[tuple[int, str]]:
    """(line number, text) of every line, streamed; universal newlines, UTF-8 with any
    undecodable byte kept as a surrogate escape (reported, never guessed)."""
    with open(p, encoding="utf-8-sig", errors="surrogateescape", newline=None) as fh:
        lineno = 0
        while line := fh.readline(MAX_LINE_CHARS + 1):
            lineno += 1
            if len(line) > MAX_LINE_CHARS:
                raise ProfileError(
                    f"{p}, line {lineno}: longer than {MAX_LINE_CHARS} characters; not a "
                    "profile row"
                )
            yield lineno, line.rstrip("\n")


def _careful_table(
    p: Path, delimiter: str | None
) -> tuple[tuple[NDArray[np.float64], NDArray[np.float64]], list[str] | None, bool]:
    """Line by line, so that a bad line is reported with its number; empty fields are
    missing values (NaN), bridged later if the gap is short. Streamed into typed arrays
    (8 bytes a value). Returns the (ncol, n) table, the header and the decimal-comma flag.
    """
    from pitchroll.road.io import parse_float

    header: list[str] | None = None
    header_seen = False
    columns: list[array[float]] = []
    ncol = 0
    decimal_comma: bool | None = None
    for lineno, line in _lines(p):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        data = _data_part(stripped)
        if not data:
            continue
        if ncol == 0:
            tokens = [t for t in _SPLIT.split(data) if t]
            if not _all_numbers(tokens) and not header_seen and not tokens[0][:1].isdigit():
                header_seen = True
                # the header decoded as the fast path does (UTF-8, else Latin-1)
                header_line = _decode(stripped.encode("utf-8", "surrogateescape"))
                continue
            delimiter = next((d for d in (";", ",") if d in data), None)
            if header_seen:
                header = [t for t in _split(header_line, delimiter) if t]
            if delimiter == ";":
                decimal_comma = _has_decimal_comma_lines(p, lineno)
        if decimal_comma:
            if "." in data:
                raise ProfileError(
                    f"{p}, line {lineno}: both ',' (the decimal mark of this ';'-separated "
                    f"file) and '.' in {stripped[:60]!r}; thousands separators are not "
                    "allowed"
                )
            data = data.replace(",", ".")
        tokens = _split(data, delimiter)
        try:
            values = [parse_float(t) if t != "" else float("nan") for t in tokens]
        except ValueError:
            hint = " (a header row must start with a letter)" if lineno == 1 else ""
            raise ProfileError(
                f"{p}, line {lineno}: not a row of numbers: {stripped[:60]!r}{hint}"
            ) from None
        if ncol == 0:
            ncol = len(values)
            if ncol not in (2, 3):
                raise ProfileError(
                    f"{p}, line {lineno}: {ncol} columns; expected distance and 1 or 2 "
                    "elevation columns"
                )
            columns = [array("d") for _ in range(ncol)]
        elif len(values) != ncol:
            raise ProfileError(
                f"{p}, line {lineno}: {len(values)} columns where earlier rows have {ncol}"
            )
        for column, value in zip(columns, values, strict=True):
            column.append(value)
        if len(columns[0]) > MAX_SAMPLES_PER_TRACK:
            check_samples(len(columns[0]), f"{p}: the table", ProfileError)
    if not columns:
        if header_seen:
            raise ProfileError(f"{p}: a header but no data rows")
        raise ProfileError(f"{p}: no data rows")
    x = np.frombuffer(columns[0], dtype=float).copy()
    z = np.empty((ncol - 1, x.size))
    for j, column in enumerate(columns[1:]):
        z[j] = np.frombuffer(column, dtype=float)
    return (x, z), header, bool(decimal_comma)


def _has_decimal_comma_lines(p: Path, first: int) -> bool:
    for lineno, line in _lines(p):
        if lineno >= first and "," in _data_part(line):
            return True
    return False


def _name_unit(p: Path, name: str) -> tuple[str, str | None]:
    """A header column's name without its quotes and unit, and the unit (a key of
    :data:`UNIT_FACTORS`) or None when it names none; a unit of length the reader does
    not take (km, mi ...) is refused, naming the column."""
    bare = name.strip().strip("\"'").strip()
    m = _NAME_UNIT.match(bare)
    if m is None:
        return bare, None
    raw = m.group("suffix") if m.group("suffix") is not None else m.group("bracket")
    unit = _UNIT_ALIASES.get(raw, raw).lower()
    if unit in UNIT_FACTORS:
        return m.group("name") or bare, unit
    if unit in _OTHER_LENGTH_UNITS or raw in _OTHER_LENGTH_UNITS:
        raise ProfileError(f"{p}: the header's column '{name}' is in '{raw}', a unit this "
                           f"reader does not scale; allowed: {', '.join(UNIT_FACTORS)} (as "
                           "left_mm or left [mm]); convert the column or the header")
    return bare, None  # "left_lane", "left (filtered)": a name, no unit


def _unit_of(p: Path, names: list[str], given: str | None, label: str) -> tuple[str, str]:
    """The unit of the columns `names` and where it came from: the one `given` (checked
    against the names' suffixes), else the suffixes' (one unit for all), else metres."""
    said = [(name, u) for name in names if (u := _name_unit(p, name)[1]) is not None]
    units = {u for _, u in said}
    if len(units) > 1:
        shown = ", ".join(f"'{name}' ({u})" for name, u in said)
        raise ProfileError(f"{p}: the header's columns give different units ({shown}); "
                           "give every elevation column the same unit")
    if given is not None:
        unit = given.lower()
        if unit not in UNIT_FACTORS:
            raise ProfileError(f"{p}: unknown {label} '{unit}'; allowed: "
                               f"{', '.join(UNIT_FACTORS)}")
        if units and unit not in units:
            name, u = said[0]
            raise ProfileError(f"{p}: {label} '{unit}' contradict the header's '{name}' "
                               f"({u}); drop the {label} or correct the header")
        return unit, "option"
    if said:
        return said[0][1], f"header '{said[0][0]}'"
    return "m", "default"


def _to_profile(
    p: Path,
    x: NDArray[np.float64],
    z: NDArray[np.float64],
    header: list[str] | None,
    units: str | None,
    distance_units: str | None,
    max_gap_samples: int,
    decimal_comma: bool = False,
) -> RoadProfile:
    """Scale distances (n,) and elevations (n_tracks, n) to SI and build the profile (the
    elevations are scaled in place and frozen: the profile holds them without a copy)."""
    ncol = z.shape[0] + 1
    unit, unit_source = _unit_of(p, header[1:] if header else [], units, "units")
    # the first name is the distance column's only in a header that names every column: a
    # lone "elevation_mm", or "distance_m;left_mm" over comma-separated data (one name),
    # says nothing of the distances
    named = header is not None and len(header) == ncol
    distance, _ = _unit_of(p, header[:1] if named and header else [], distance_units,
                           "distance units")
    dfactor, zfactor = UNIT_FACTORS[distance], UNIT_FACTORS[unit]
    if dfactor != 1.0:
        x = x * dfactor
    if zfactor != 1.0:
        z *= zfactor  # in place: the table is ours
    _freeze(z)
    names = None
    if header is not None and len(header) == ncol:
        # "left_mm" names the track "left"; the suffix is the unit, not part of the name
        names = tuple(_name_unit(p, h)[0] or h for h in header[1:])
    return RoadProfile.from_samples(
        x,
        z,
        source=str(p),
        track_names=names,
        max_gap_samples=max_gap_samples,
        metadata={"format": "text", "units": unit, "units_from": unit_source,
                  "decimal_comma": decimal_comma},
    )


def write_text(profile: RoadProfile, path: str | Path, *, units: str = "m") -> None:
    """Write a CSV with a header ``distance_m,<track>_<units>,...``, atomically."""
    p = Path(path)
    if units not in UNIT_FACTORS:
        raise ProfileError(f"{p}: unknown units '{units}'; allowed: {', '.join(UNIT_FACTORS)}")
    if not (p.parent if str(p.parent) else Path(".")).is_dir():
        raise ProfileError(f"{p}: the folder {p.parent} does not exist")
    names = [f"{n}_{units}" for n in profile.track_names]
    table = np.column_stack([profile.distance_m, profile.elevation_m.T / UNIT_FACTORS[units]])
    fd, tmp = tempfile.mkstemp(dir=p.parent or ".", prefix=p.name, suffix=".part")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(",".join(["distance_m", *names]) + "\n")
            np.savetxt(fh, table, delimiter=",", fmt="%.10g")
        from pitchroll.base.files import file_mode

        os.chmod(tmp, file_mode())  # mkstemp makes 0600; honour the umask
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def register_format() -> None:
    """Register the text reader for ``.txt``, ``.csv``, ``.dat`` and as the fallback."""
    from pitchroll.road.io import register

    register(("text", ".txt", ".csv", ".dat", ".tsv"), read_text, write_text)
