"""OpenCRG road surfaces (ASAM OpenCRG 1.2): two wheel tracks cut from a curved regular grid.

The file is a plain-text header of data sections (``$CT``, ``$ROAD_CRG``,
``$KD_DEFINITION``, optional ``$ROAD_CRG_OPTS`` / ``$ROAD_CRG_MODS`` / ...), each
opened by ``$KEYWORD`` and closed by a line starting with ``$``; ``*`` starts a comment
line and ``!`` an inline comment. A line of ``$$$$...`` (or, in text files, the first
line outside any section) starts the road data, one row per reference-line station u:

* ``KRBI`` / ``KDBI``: big-endian float32 / float64, rows packed back to back in 80-byte
  records, the last record padded with NaN (the default when ``#:`` is absent);
* ``LRFI`` / ``LDFI``: text, 10- / 20-character numbers, at most 8 / 4 per 80-column
  record, each row starting on a new record; a field starting with ``*`` is NaN.

Channels (``D:`` lines, in column order): ``long section N`` (N = 1 at
``LONG_SECTION_V_RIGHT``, stepping ``LONG_SECTION_V_INCREMENT`` to the left) or
``long section at v = X``; ``reference line phi`` (heading) is skipped; ``reference line
slope`` is summed into the reference-line height the way the OpenCRG C API does it (value i
belongs to the step from row i-1 to row i; ``REFERENCE_LINE_START_S`` without a channel) and
``reference line banking`` (or ``REFERENCE_LINE_START_B``) adds ``banking * v``. The
modifiers of ``$ROAD_CRG_MODS`` are applied as the C API applies them, or refused with a
clear message; ``docs/formats.md`` lists each, with what pitchroll does differently
(stored heights kept where the C API's default modifiers would shift them by a constant).

The wheel tracks are cut at lateral offsets v [m] (positive to the left of the
reference line) by linear interpolation between the two neighbouring long sections.
Distances are the reference-line coordinate u, which follows the road even when the
reference line curves.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from pitchroll.base.errors import PitchrollWarning, ProfileError
from pitchroll.base.limits import check_samples
from pitchroll.base.warn import caller_stacklevel
from pitchroll.road.io import parse_float
from pitchroll.road.profile import DEFAULT_MAX_GAP_SAMPLES, RoadProfile

CrgFormat = Literal["KRBI", "KDBI", "LRFI", "LDFI"]
#: Lateral offsets of the (left, right) wheel tracks by default [m]; v > 0 is left.
DEFAULT_OFFSETS_M = (0.9, -0.9)
#: Size of one data record [bytes or columns].
RECORD_SIZE = 80
#: Per format: (binary?, bytes or characters per number).
FORMATS: dict[str, tuple[bool, int]] = {
    "KRBI": (True, 4),
    "KDBI": (True, 8),
    "LRFI": (False, 10),
    "LDFI": (False, 20),
}
#: Height units accepted on long-section channels, with their factor to metres.
HEIGHT_UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2}
#: Modifiers (``$ROAD_CRG_MODS``) the OpenCRG C API knows (``crgLoader.c``), each applied
#: here as ``crgDataSetModifiersApply`` applies it (see :func:`_apply_modifiers`).
MODIFIERS = (
    "SCALE_Z_GRID", "SCALE_SLOPE", "SCALE_BANKING", "SCALE_LENGTH", "SCALE_WIDTH",
    "SCALE_CURVATURE", "GRID_NAN_MODE", "GRID_NAN_OFFSET",
    "REFLINE_ROTCENTER_X", "REFLINE_ROTCENTER_Y", "REFLINE_OFFSET_PHI", "REFLINE_OFFSET_X",
    "REFLINE_OFFSET_Y", "REFLINE_OFFSET_Z",
    "REFPOINT_U_FRACTION", "REFPOINT_U_OFFSET", "REFPOINT_U", "REFPOINT_V_FRACTION",
    "REFPOINT_V_OFFSET", "REFPOINT_V", "REFPOINT_X", "REFPOINT_Y", "REFPOINT_Z",
    "REFPOINT_PHI",
)
#: Modifiers whose presence relocates the surface by a reference point (C API
#: ``crgDataApplyTransformations``): heights shift so that z(u_ref, v_ref) = REFPOINT_Z.
REFPOINT_MODIFIERS = (
    "REFPOINT_X", "REFPOINT_Y", "REFPOINT_Z", "REFPOINT_PHI", "REFPOINT_U",
    "REFPOINT_U_FRACTION", "REFPOINT_V", "REFPOINT_V_FRACTION",
)
#: Modifiers relocating by rotation and translation; only REFLINE_OFFSET_Z moves heights.
REFLINE_MODIFIERS = ("REFLINE_OFFSET_X", "REFLINE_OFFSET_Y", "REFLINE_OFFSET_Z",
                     "REFLINE_OFFSET_PHI")
_NUMBER = re.compile(r"\*\S*|[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?", re.ASCII)
_AT_V = re.compile(r"^long section at v\s*=\s*(\S*)$")
_NTH = re.compile(r"^long section\s+(\d+)$")
_TOL = 1e-9


@dataclass
class _Channel:
    name: str
    unit: str
    line: int
    kind: str = "other"  # "section", "phi", "slope", "banking", "other"
    v_m: float | None = None
    index: int | None = None


@dataclass
class _Header:
    path: Path
    params: dict[str, tuple[int, float]] = field(default_factory=dict)
    mods: dict[str, tuple[int, float]] = field(default_factory=dict)
    fmt: str = "KRBI"
    fmt_line: int = 0
    u_line: tuple[int, list[str]] | None = None
    channels: list[_Channel] = field(default_factory=list)
    data_offset: int = 0  # byte offset of the road data
    data_line: int = 0  # 1-based line number of the first data line (text formats)
    sections_seen: list[str] = field(default_factory=list)
    has_mods: bool = False  # a $ROAD_CRG_MODS section (then only its modifiers apply)


def _strip_comment(line: str) -> str:
    return line.split("!", 1)[0].strip()


def _parse_header(p: Path, raw: bytes) -> _Header:
    h = _Header(p)
    pos = 0
    lineno = 0
    section: str | None = None
    first = True
    while pos < len(raw):
        end = raw.find(b"\n", pos)
        nxt = len(raw) if end < 0 else end + 1
        line = raw[pos : (len(raw) if end < 0 else end)].rstrip(b"\r").decode("latin-1")
        lineno += 1
        here = f"{p}, line {lineno}"
        if line.startswith("$$$$"):
            h.data_offset, h.data_line = nxt, lineno + 1
            return h
        if line.startswith("*"):
            pos = nxt
            continue
        if first and line.strip():
            if not line.startswith("$"):
                raise ProfileError(
                    f"{here}: not an OpenCRG file: expected a '$CT' section, found {line[:40]!r}"
                )
            first = False
        if line.startswith("$"):
            keyword = _strip_comment(line[1:]).upper()
            section = keyword or None  # '$' alone (or '$!...') closes the section
            if section:
                h.sections_seen.append(section)
                h.has_mods = h.has_mods or section == "ROAD_CRG_MODS"
                if section == "ROAD_CRG_FILE":
                    raise ProfileError(
                        f"{here}: $ROAD_CRG_FILE (references to other CRG files) is not "
                        "supported; merge the referenced files into one first"
                    )
        elif section is None:
            if line.strip():
                # road data without a '$$$$' line (allowed for text formats)
                h.data_offset, h.data_line = pos, lineno
                return h
        elif section in ("ROAD_CRG", "ROAD_CRG_MODS"):
            text = _strip_comment(line)
            if text:
                if "=" not in text:
                    raise ProfileError(
                        f"{here}: ${section} line {text[:40]!r} is not 'KEYWORD = value'"
                    )
                key, value = (s.strip() for s in text.split("=", 1))
                try:
                    number = parse_float(value.replace("D", "E").replace("d", "e"))
                except ValueError:
                    raise ProfileError(
                        f"{here}: ${section} value of {key} is {value!r}, not a number"
                    ) from None
                if not np.isfinite(number):
                    raise ProfileError(
                        f"{here}: ${section} value of {key} is {value!r}; it must be finite"
                    )
                target = h.params if section == "ROAD_CRG" else h.mods
                target[key.upper()] = (lineno, number)
        elif section == "KD_DEFINITION":
            text = _strip_comment(line)
            if text.startswith("#:"):
                h.fmt, h.fmt_line = text[2:].strip().upper(), lineno
                if h.fmt not in FORMATS:
                    raise ProfileError(
                        f"{here}: unknown data format {h.fmt!r}; allowed: {', '.join(FORMATS)}"
                    )
            elif text.upper().startswith("U:"):
                h.u_line = (lineno, [s.strip() for s in text[2:].split(",")])
            elif text.upper().startswith("D:"):
                parts = [s.strip() for s in text[2:].split(",")]
                unit = parts[1] if len(parts) > 1 else ""
                h.channels.append(_Channel(" ".join(parts[0].lower().split()), unit, lineno))
            elif text:
                raise ProfileError(
                    f"{here}: $KD_DEFINITION line {text[:40]!r} is not '#:', 'U:' or 'D:'"
                )
        pos = nxt
    raise ProfileError(f"{p}: no road data: no '$$$$' line or data rows after the header")


def _classify_channels(h: _Header) -> list[_Channel]:
    """Give every long section its v [m]; return the long sections in column order."""
    p = h.path
    sections: list[_Channel] = []
    for ch in h.channels:
        if ch.name == "reference line phi":
            ch.kind = "phi"
        elif ch.name == "reference line slope":
            ch.kind = "slope"
        elif ch.name == "reference line banking":
            ch.kind = "banking"
        elif (m := _AT_V.match(ch.name)) is not None:
            try:
                ch.kind, ch.v_m = "section", parse_float(m.group(1))
            except ValueError:
                ch.kind = "bad"
            if ch.kind == "bad" or not np.isfinite(float(ch.v_m or 0.0)):
                raise ProfileError(
                    f"{p}, line {ch.line}: long section position v = {m.group(1)!r} is not a "
                    "finite number [m]"
                )
        elif (m := _NTH.match(ch.name)) is not None:
            ch.kind, ch.index = "section", int(m.group(1))
        if ch.kind == "section":
            if ch.unit.lower() not in HEIGHT_UNITS:
                raise ProfileError(
                    f"{p}, line {ch.line}: long section unit {ch.unit!r}; allowed: "
                    f"{', '.join(HEIGHT_UNITS)}"
                )
            sections.append(ch)
    if not sections:
        raise ProfileError(
            f"{p}: no 'D:long section ...' channel in $KD_DEFINITION; nothing to cut tracks from"
        )
    numbered = [ch for ch in sections if ch.index is not None]
    if numbered and sorted(ch.index or 0 for ch in numbered) != list(
        range(1, len(numbered) + 1)
    ):
        raise ProfileError(
            f"{p}, line {numbered[0].line}: numbered long sections must be 1, 2, ... "
            f"{len(numbered)}, each once; found {[ch.index for ch in numbered]}"[:200]
        )
    if numbered and len(numbered) != len(sections):
        raise ProfileError(
            f"{p}: long sections both numbered and 'at v = ...' in one file; use one way"
        )
    if numbered:
        n = max(ch.index for ch in numbered if ch.index is not None)
        right = h.params.get("LONG_SECTION_V_RIGHT")
        left = h.params.get("LONG_SECTION_V_LEFT")
        inc = h.params.get("LONG_SECTION_V_INCREMENT")
        if inc is None and right is not None and left is not None and n > 1:
            step = (left[1] - right[1]) / (n - 1)
        elif inc is not None:
            step = inc[1]
        elif n == 1:
            step = 0.0
        else:
            raise ProfileError(
                f"{p}: numbered long sections need LONG_SECTION_V_INCREMENT or both "
                "LONG_SECTION_V_RIGHT and LONG_SECTION_V_LEFT in $ROAD_CRG"
            )
        if right is not None:
            v_right = right[1]
        elif left is not None:
            v_right = left[1] - (n - 1) * step
        else:
            v_right = -(n - 1) * step / 2  # centred on the reference line
        if right is not None and left is not None and inc is not None:
            expected = v_right + (n - 1) * step
            if abs(expected - left[1]) > 1e-6 * max(1.0, abs(left[1])):
                raise ProfileError(
                    f"{p}, line {left[0]}: LONG_SECTION_V_LEFT = {left[1]:g} m but "
                    f"{n} sections from V_RIGHT = {v_right:g} m by {step:g} m end at "
                    f"{expected:g} m"
                )
        for ch in numbered:
            assert ch.index is not None
            ch.v_m = v_right + (ch.index - 1) * step
    return sections


def _binary_rows(
    h: _Header, raw: bytes, n_channels: int, n_rows: int | None
) -> NDArray[np.float64]:
    p = h.path
    size = FORMATS[h.fmt][1]
    block = raw[h.data_offset :]
    if len(block) % RECORD_SIZE:
        raise ProfileError(
            f"{p}: {h.fmt} binary block cut short or damaged: {len(block)} bytes after the "
            f"header is not a whole number of {RECORD_SIZE}-byte records"
        )
    check_samples(len(block) / size / n_channels, f"{p}: the {h.fmt} road data", ProfileError)
    values = np.frombuffer(block, dtype=f">f{size}")  # a view: columns converted when used
    per_record = RECORD_SIZE // size
    if n_rows is None:
        n_rows = values.size // n_channels
        # rows made only of the last record's NaN padding are not data
        while (
            n_rows > 0
            and values.size - (n_rows - 1) * n_channels < per_record
            and bool(np.all(np.isnan(values[(n_rows - 1) * n_channels : n_rows * n_channels])))
        ):
            n_rows -= 1
    need = n_rows * n_channels
    if values.size < need:
        raise ProfileError(
            f"{p}: {h.fmt} binary block cut short: {values.size} values where {n_rows} rows x "
            f"{n_channels} channels = {need} are declared"
        )
    padding = values[need:]
    if padding.size >= per_record or not np.all(np.isnan(padding)):
        raise ProfileError(
            f"{p}: {h.fmt} binary block holds {values.size} values, more than the {n_rows} "
            f"rows x {n_channels} channels declared plus NaN padding of the last record"
        )
    return values[:need].reshape(n_rows, n_channels)


def _text_rows(h: _Header, raw: bytes, n_channels: int) -> tuple[NDArray[np.float64], int]:
    p = h.path
    text = raw[h.data_offset :].decode("latin-1")
    per_record = RECORD_SIZE // FORMATS[h.fmt][1]
    from array import array

    values: array[float] = array("d")  # 8 bytes a value
    n_rows = 0
    current: list[float] = []
    lineno = h.data_line - 1
    for line in text.split("\n"):
        lineno += 1
        line = line.rstrip("\r")
        if not line.strip():
            continue
        tokens = _NUMBER.findall(line)
        if _NUMBER.sub("", line).strip():
            raise ProfileError(f"{p}, line {lineno}: not a row of numbers: {line.strip()[:60]!r}")
        for t in tokens:
            # the FORTRAN exponent letter d/D (1.0d-2) as the C API's atof-based reader has it
            current.append(np.nan if t.startswith("*") else
                           float(t.replace("D", "E").replace("d", "e")))
        if len(current) > n_channels:
            raise ProfileError(
                f"{p}, line {lineno}: row {n_rows + 1} has {len(current)} values; "
                f"$KD_DEFINITION defines {n_channels} channels"
            )
        if len(current) == n_channels:
            values.extend(current)
            n_rows += 1
            current = []
            check_samples(n_rows, f"{p}: the road data", ProfileError)
        elif len(tokens) < per_record:
            # a row continues on the next record only when this record is full
            raise ProfileError(
                f"{p}, line {lineno}: row {n_rows + 1} has {len(current)} values; "
                f"$KD_DEFINITION defines {n_channels} channels"
            )
    if current:
        raise ProfileError(
            f"{p}, line {lineno}: last row has {len(current)} values; $KD_DEFINITION defines "
            f"{n_channels} channels"
        )
    if not n_rows:
        raise ProfileError(f"{p}, line {h.data_line}: no road data rows after the header")
    return np.frombuffer(values, dtype=float).reshape(n_rows, n_channels).copy(), lineno


def _nan_runs(z: NDArray[np.float64]) -> list[tuple[int, int]]:
    bad = np.isnan(z).astype(np.int8)
    edges = np.diff(np.concatenate([[0], bad, [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def read_crg(
    path: str | Path,
    *,
    offsets_m: tuple[float, float] = DEFAULT_OFFSETS_M,
    max_gap_samples: int = DEFAULT_MAX_GAP_SAMPLES,
) -> RoadProfile:
    """Read an OpenCRG file and cut two wheel tracks from its surface.

    The heights are those the OpenCRG C API evaluates (``crgEvaluv2z``) after
    ``crgDataSetModifiersApply``, on the grid's stations: grid height + reference-line height
    (slope integrated, see :func:`_reference_line_z`) + banking * v, with the modifiers of the
    file's ``$ROAD_CRG_MODS`` section applied (:func:`_apply_modifiers`). A file without that
    section keeps its stored heights: the C API's *default* modifiers (reference point at
    the start, z = 0; NaN at the borders filled laterally) are not applied, which only shifts
    the surface by a constant (no effect on forces, IRI or PSDs) and leaves unmeasured
    border cells missing (refused where a track crosses them).

    Parameters
    ----------
    path : str or Path
        The ``.crg`` file (KRBI, KDBI, LRFI or LDFI data).
    offsets_m : tuple of float
        Lateral positions v of the (left, right) tracks [m], positive to the left of the
        reference line [default (0.9, -0.9)].
    max_gap_samples : int
        Longest run of missing (NaN) heights along a track that is bridged by linear
        interpolation, with a warning [samples]; longer runs are refused.

    Returns
    -------
    RoadProfile
        Tracks ``("left", "right")`` [m] along the reference-line coordinate u [m].

    Examples
    --------
    The bundled Belgian block: 10 m at 1 cm, two distinct tracks 1.8 m apart:

    >>> from pitchroll.data import bundled_profile
    >>> block = read_crg(bundled_profile("belgian_block"))
    >>> block.track_names, round(block.dx_m, 9), round(block.length_m, 6)
    (('left', 'right'), 0.01, 10.0)
    >>> bool(np.array_equal(block.track(0), block.track(1)))
    False
    """
    import codecs

    from pitchroll.road.io import check_path, check_text_head, read_bytes, read_head

    p = Path(path)
    check_path(p)
    first = read_head(p, 4096)
    # the first line must be text: UTF-16 is named, binary junk refused before reading it all
    check_text_head(p, first.split(b"\n", 1)[0], "an OpenCRG file")
    raw = read_bytes(p)
    if raw.startswith(codecs.BOM_UTF8):
        raw = raw[len(codecs.BOM_UTF8):]
    h = _parse_header(p, raw)
    if "ROAD_CRG" not in h.sections_seen:
        raise ProfileError(f"{p}: no $ROAD_CRG section (road parameters) before the road data")
    if not h.channels:
        raise ProfileError(f"{p}: no $KD_DEFINITION channels ('D:' lines) before the road data")
    mods = _check_modifiers(h)
    sections = _classify_channels(h)

    start_u = h.params.get("REFERENCE_LINE_START_U", (0, np.nan))[1]
    inc_entry = h.params.get("REFERENCE_LINE_INCREMENT")
    u_start_from_u_line = None
    if h.u_line is not None and len(h.u_line[1]) >= 4:
        try:
            u_start_from_u_line = parse_float(h.u_line[1][2])
            inc_u_line = parse_float(h.u_line[1][3])
            if not (np.isfinite(u_start_from_u_line) and np.isfinite(inc_u_line)):
                raise ValueError("not finite")
        except ValueError:
            raise ProfileError(
                f"{p}, line {h.u_line[0]}: 'U:' line start and increment must be finite numbers"
            ) from None
        if inc_entry is None:
            inc_entry = (h.u_line[0], inc_u_line)
    if np.isnan(start_u):
        start_u = u_start_from_u_line if u_start_from_u_line is not None else 0.0
    if inc_entry is None:
        raise ProfileError(
            f"{p}: REFERENCE_LINE_INCREMENT missing from $ROAD_CRG (it is mandatory)"
        )
    inc = inc_entry[1]
    if not (np.isfinite(inc) and inc > 0):
        raise ProfileError(
            f"{p}, line {inc_entry[0]}: REFERENCE_LINE_INCREMENT = {inc:g}; must be > 0 m"
        )
    n_rows: int | None = None
    end_entry = h.params.get("REFERENCE_LINE_END_U")
    if end_entry is not None:
        span = (end_entry[1] - start_u) / inc
        if not np.isfinite(span):
            raise ProfileError(
                f"{p}, line {end_entry[0]}: REFERENCE_LINE_END_U = {end_entry[1]:g} m is too "
                f"far from START_U = {start_u:g} m"
            )
        n_rows = int(round(span)) + 1
        if abs(span - round(span)) > 1e-6 * max(1.0, abs(span)) or n_rows < 1:
            raise ProfileError(
                f"{p}, line {end_entry[0]}: REFERENCE_LINE_END_U = {end_entry[1]:g} m is not a "
                f"whole number of increments ({inc:g} m) from START_U = {start_u:g} m"
            )
        check_samples(n_rows, f"{p}: REFERENCE_LINE_START_U to END_U", ProfileError)

    binary, _ = FORMATS[h.fmt]
    n_channels = len(h.channels)
    if binary:
        data = _binary_rows(h, raw, n_channels, n_rows)
    else:
        data, last_line = _text_rows(h, raw, n_channels)
        if n_rows is not None and data.shape[0] != n_rows:
            raise ProfileError(
                f"{p}, line {last_line}: {data.shape[0]} data rows, but REFERENCE_LINE_START_U "
                f"to END_U by REFERENCE_LINE_INCREMENT gives {n_rows}"
            )
    del raw
    n = data.shape[0]
    if n < 2:
        raise ProfileError(f"{p}: {n} road data row; the C API needs at least 2")

    # the long sections, sorted by v (right to left), in metres
    order = sorted(sections, key=lambda ch: float(ch.v_m or 0.0))
    v = np.array([float(ch.v_m or 0.0) for ch in order])
    if np.any(np.diff(v) <= 0):
        raise ProfileError(f"{p}: two long sections share the same lateral position v")
    # only the sections the tracks (and a reference point) fall between are converted
    keep = _needed_sections(v, offsets_m, mods)
    columns = [h.channels.index(order[k]) for k in keep]
    grid = data[:, columns].astype(float)
    grid *= np.array([HEIGHT_UNITS[order[k].unit.lower()] for k in keep])
    slope = _channel(h, data, "slope")
    bank = _channel(h, data, "banking")
    del data

    surface = _Surface(
        grid=grid,
        v=v[keep],
        v_all=v,
        u0=float(start_u),
        inc=float(inc),
        slope=slope,
        bank=bank,
        start_s=h.params.get("REFERENCE_LINE_START_S", (0, 0.0))[1],
        start_b=h.params.get("REFERENCE_LINE_START_B", (0, 0.0))[1],
        end_b=h.params.get("REFERENCE_LINE_END_B", (0, 0.0))[1],
        start_z=h.params.get("REFERENCE_LINE_START_Z", (0, 0.0))[1],
        end_z=h.params.get("REFERENCE_LINE_END_Z", (0, np.nan))[1],
    )
    applied = _apply_modifiers(p, surface, mods)
    base = _reference_line_z(surface)
    u = surface.u0 + surface.inc * np.arange(n, dtype=float)

    tracks = []
    v = surface.v_all
    for label, offset in zip(("left", "right"), offsets_m, strict=True):
        offset = float(offset)
        if not (np.isfinite(offset) and v[0] - _TOL <= offset <= v[-1] + _TOL):
            raise ProfileError(
                f"{p}: {label} track offset v = {offset:+.3f} m lies outside the surface "
                f"(long sections span v = {v[0]:+.3f} to {v[-1]:+.3f} m); choose offsets "
                "inside it (offsets_m, --crg-offsets)"
            )
        z = _cut(surface.grid, surface.v, offset) + base + surface.dz
        if surface.has_bank:
            z = z + _banking(surface) * offset
        for a, b in _nan_runs(z):
            if b - a > max_gap_samples or a == 0 or b == n:
                where = "start" if a == 0 else "end" if b == n else "middle"
                raise ProfileError(
                    f"{p}: the {label} track at v = {offset:+.3f} m has {b - a} missing (NaN) "
                    f"heights at u = {u[a]:g}-{u[b - 1]:g} m ({where} of the surface); at most "
                    f"{max_gap_samples} inside the track may be bridged; choose offsets "
                    "where the surface was measured (offsets_m, --crg-offsets)"
                )
        tracks.append(z)

    metadata = {
        "format": "crg",
        "data_format": h.fmt,
        "offsets_m": (float(offsets_m[0]), float(offsets_m[1])),
        "long_sections_v_m": tuple(float(x) for x in v),
        "skipped_channels": tuple(ch.name for ch in h.channels if ch.kind in ("phi", "other")),
        "modifiers_applied": tuple(applied),
    }
    profile = RoadProfile.from_samples(
        u,
        np.vstack(tracks),
        source=str(p),
        track_names=("left", "right"),
        max_gap_samples=max_gap_samples,
        metadata=metadata,
    )
    history = profile.history + tuple(f"OpenCRG modifier {m}" for m in applied)
    return replace(profile, dx_m=surface.inc, x0_m=surface.u0, history=history)


def _channel(h: _Header, data: NDArray[np.float64], kind: str) -> NDArray[np.float64] | None:
    """The reference-line slope or banking channel [m/m], or None; NaN refused (the C API
    would carry it into every later height)."""
    for index, ch in enumerate(h.channels):
        if ch.kind == kind:
            values = data[:, index].astype(float)
            bad = np.flatnonzero(np.isnan(values))
            # the slope of row 0 is never used (it belongs to the step before the first row)
            if kind == "slope":
                bad = bad[bad > 0]
            if bad.size:
                raise ProfileError(
                    f"{h.path}, line {ch.line}: 'reference line {kind}' is missing (NaN) in "
                    f"{bad.size} row(s), first row {bad[0] + 1}; every row needs a value"
                )
            return values
    return None


@dataclass
class _Surface:
    """The surface as the C API holds it between loading and evaluation."""

    grid: NDArray[np.float64]  # (n_rows, n_kept) [m], the sections kept, sorted by v
    v: NDArray[np.float64]  # lateral positions of the kept sections [m]
    v_all: NDArray[np.float64]  # lateral positions of all sections [m]
    u0: float  # first station [m]
    inc: float  # station step [m]
    slope: NDArray[np.float64] | None  # slope channel [m/m]
    bank: NDArray[np.float64] | None  # banking channel [m/m]
    start_s: float  # REFERENCE_LINE_START_S: constant slope without a channel [m/m]
    start_b: float  # REFERENCE_LINE_START_B: constant banking without a channel [m/m]
    end_b: float
    start_z: float  # REFERENCE_LINE_START_Z [m]
    end_z: float  # REFERENCE_LINE_END_Z [m] (NaN: not given)
    dz: float = 0.0  # constant shift from the relocation modifiers [m]

    @property
    def has_bank(self) -> bool:
        """Banking is applied when a channel or a non-zero header value exists
        (``util.hasBank`` in the C API)."""
        return self.bank is not None or self.start_b != 0.0 or self.end_b != 0.0


def _reference_line_z(s: _Surface) -> NDArray[np.float64]:
    """Height of the reference line at each row [m], as ``calcRefLineZ`` of the C API.

    OpenCRG's convention: slope value i belongs to the step from row i-1 to row i, so
    ``z_0 = REFERENCE_LINE_START_Z`` and ``z_i = z_0 + du * sum_{k=1..i} s_k`` (forward
    sums; the trapezoid rule would give the mean of neighbouring heights instead).
    Without a slope channel the header slope ``REFERENCE_LINE_START_S`` is constant. When
    ``REFERENCE_LINE_END_Z`` is given the C API integrates backward from it and blends the
    forward integration into that with the weight ``i / (n - 1)``; that is done here too.
    No slope at all (no channel, START_S = 0): the reference line adds nothing, not even
    START_Z (``channelRefZ`` stays invalid in the C API).
    """
    n = s.grid.shape[0]
    if s.slope is None and s.start_s == 0.0:
        return np.zeros(n)
    steps = (s.slope if s.slope is not None else np.full(n, s.start_s)) * s.inc
    forward = s.start_z + np.concatenate([[0.0], np.cumsum(steps[1:])])
    if np.isnan(s.end_z):
        return forward
    backward = s.end_z - np.concatenate([np.cumsum(steps[:0:-1])[::-1], [0.0]])
    z = backward.copy()
    z[0] = s.start_z
    for i in range(n - 2):  # sequential: each row blends the blended row before it
        fraction = i / (n - 1)
        z[i + 1] = (1.0 - fraction) * (z[i] + steps[i + 1]) + fraction * backward[i + 1]
    return z


def _banking(s: _Surface) -> NDArray[np.float64]:
    """Banking at each row [m/m]: the channel, else the constant START_B (C API)."""
    if s.bank is not None:
        return s.bank
    return np.full(s.grid.shape[0], s.start_b)


def _cut(grid: NDArray[np.float64], v: NDArray[np.float64], offset: float) -> NDArray[np.float64]:
    """Heights along v = `offset` [m] by linear interpolation between neighbouring sections."""
    if v.size == 1:
        return grid[:, 0].copy()
    j = int(np.clip(np.searchsorted(v, offset, side="right") - 1, 0, v.size - 2))
    w = (offset - v[j]) / (v[j + 1] - v[j])
    if abs(w) < _TOL:
        return grid[:, j].copy()
    if abs(w - 1) < _TOL:
        return grid[:, j + 1].copy()
    # exact where both neighbours agree (e.g. copied long sections)
    return grid[:, j] + w * (grid[:, j + 1] - grid[:, j])


def _needed_sections(
    v: NDArray[np.float64], offsets_m: tuple[float, float], mods: dict[str, tuple[int, float]]
) -> list[int]:
    """Indices of the long sections the heights are cut from: the two around each track
    offset and around a modifiers' reference point (all of them for GRID_NAN_MODE 2, which
    copies across the road). Keeps the grid small on wide surfaces (341 sections on the
    Belgian block, 4 used)."""
    if v.size <= 2 or ("GRID_NAN_MODE" in mods and mods["GRID_NAN_MODE"][1] == 2):
        return list(range(v.size))
    width = mods["SCALE_WIDTH"][1] if "SCALE_WIDTH" in mods else 1.0
    vv = v * (width if width > 0 else 1.0)
    points = [float(o) for o in offsets_m]
    if any(k in mods for k in REFPOINT_MODIFIERS):
        v_ref = mods["REFPOINT_V"][1] if "REFPOINT_V" in mods else 0.0
        if "REFPOINT_V_FRACTION" in mods:
            v_ref = (vv[0] + mods["REFPOINT_V_FRACTION"][1] * (vv[-1] - vv[0])
                     + (mods["REFPOINT_V_OFFSET"][1] if "REFPOINT_V_OFFSET" in mods else 0.0))
        points.append(v_ref)
    keep = {0, 1}
    for point in points:
        if np.isfinite(point):
            j = int(np.clip(np.searchsorted(vv, point, side="right") - 1, 0, v.size - 2))
            keep.update((j, j + 1))
    return sorted(keep)


def _check_modifiers(h: _Header) -> dict[str, tuple[int, float]]:
    """The modifiers of a ``$ROAD_CRG_MODS`` section (none without one), unknown ones
    warned about (the C API ignores them too)."""
    import warnings

    for key, (line, _value) in h.mods.items():
        if key not in MODIFIERS:
            warnings.warn(
                f"{h.path}, line {line}: unknown modifier {key} in $ROAD_CRG_MODS ignored "
                "(as the OpenCRG C API does)",
                PitchrollWarning,
                stacklevel=caller_stacklevel(),
            )
    return {k: v for k, v in h.mods.items() if k in MODIFIERS}


def _apply_modifiers(p: Path, s: _Surface, mods: dict[str, tuple[int, float]]) -> list[str]:
    """Apply the file's modifiers to the surface in place, in the order of the C API's
    ``crgDataSetModifiersApply``; return what was applied (for the history).

    A modifier present is applied with its value, whatever it is (a scale of 0 flattens);
    the neutral values are 1 for the scales and 0 for offsets. Scales act on values, not on
    NaN. SCALE_LENGTH and SCALE_WIDTH must be > 0 (the format's rule). GRID_NAN_MODE 0
    keeps NaN, 1 sets them to GRID_NAN_OFFSET, 2 copies the nearest measured value across
    the road (towards smaller v first, as ``crgLoaderHandleNaNs``); mode 2 with a non-zero
    GRID_NAN_OFFSET is refused (the C API adds the offset to a single cell). Heading and
    x/y modifiers (SCALE_CURVATURE, REFLINE_OFFSET_X/Y/PHI, REFLINE_ROTCENTER_X/Y,
    REFPOINT_X/Y/PHI) do not change heights along u. Relocation: if any REFPOINT_*
    modifier is present, every height shifts so that the surface at the reference point
    (u_ref, v_ref) equals REFPOINT_Z (default 0); otherwise REFLINE_OFFSET_Z adds itself.
    """
    applied: list[str] = []

    def value(key: str, default: float = np.nan) -> float:
        return mods[key][1] if key in mods else default

    def here(key: str) -> str:
        return f"{p}, line {mods[key][0]}: modifier {key} = {mods[key][1]:g}"

    if "SCALE_Z_GRID" in mods:
        s.grid *= value("SCALE_Z_GRID")
        applied.append(f"SCALE_Z_GRID = {value('SCALE_Z_GRID'):g}")
    if "SCALE_SLOPE" in mods:
        f = value("SCALE_SLOPE")
        if s.slope is not None:
            s.slope = s.slope * f
        s.start_s *= f
        s.end_z = np.nan  # "z end value of header is no longer valid"
        applied.append(f"SCALE_SLOPE = {f:g}")
    if "SCALE_BANKING" in mods:
        f = value("SCALE_BANKING")
        if s.bank is not None:
            s.bank = s.bank * f
        s.start_b *= f
        s.end_b *= f
        applied.append(f"SCALE_BANKING = {f:g}")
    for key in ("SCALE_LENGTH", "SCALE_WIDTH"):
        if key in mods and not value(key) > 0:
            raise ProfileError(f"{here(key)}; it must be > 0 (a factor on lengths)")
    if "SCALE_LENGTH" in mods:
        s.inc *= value("SCALE_LENGTH")  # u0 stays; the reference line is integrated anew
        s.end_z = np.nan
        applied.append(f"SCALE_LENGTH = {value('SCALE_LENGTH'):g}")
    if "SCALE_WIDTH" in mods:
        s.v = s.v * value("SCALE_WIDTH")
        s.v_all = s.v_all * value("SCALE_WIDTH")
        applied.append(f"SCALE_WIDTH = {value('SCALE_WIDTH'):g}")
    if "GRID_NAN_MODE" in mods:
        mode, offset = value("GRID_NAN_MODE"), value("GRID_NAN_OFFSET", 0.0)
        if mode not in (0, 1, 2):
            raise ProfileError(f"{here('GRID_NAN_MODE')}; allowed: 0 (keep), 1 (set), 2 (copy)")
        if mode == 2 and offset != 0:
            raise ProfileError(
                f"{here('GRID_NAN_OFFSET')} with GRID_NAN_MODE = 2: the C API adds it to one "
                "cell only; not applied by this reader (set it to 0 or use mode 1)"
            )
        missing = np.isnan(s.grid)
        if mode == 1:
            s.grid[missing] = offset
        elif mode == 2 and missing.any():
            s.grid = _fill_across(s.grid)
        applied.append(f"GRID_NAN_MODE = {mode:g}" + (f", offset {offset:g}" if mode == 1 else ""))
    if any(k in mods for k in REFPOINT_MODIFIERS):
        u_last = s.u0 + s.inc * (s.grid.shape[0] - 1)
        u_ref = value("REFPOINT_U", s.u0)
        if "REFPOINT_U_FRACTION" in mods:
            u_ref = (s.u0 + value("REFPOINT_U_FRACTION") * (u_last - s.u0)
                     + value("REFPOINT_U_OFFSET", 0.0))
        v_ref = value("REFPOINT_V", 0.0)
        if "REFPOINT_V_FRACTION" in mods:
            v_ref = (s.v_all[0] + value("REFPOINT_V_FRACTION") * (s.v_all[-1] - s.v_all[0])
                     + value("REFPOINT_V_OFFSET", 0.0))
        z_ref = _evaluate(p, s, u_ref, v_ref, u_last)
        s.dz = value("REFPOINT_Z", 0.0) - z_ref
        applied.append(f"reference point (u, v) = ({u_ref:g}, {v_ref:g}) m moved to "
                       f"z = {value('REFPOINT_Z', 0.0):g} m (heights {s.dz:+.6g} m)")
    elif any(k in mods for k in REFLINE_MODIFIERS):
        s.dz = value("REFLINE_OFFSET_Z", 0.0)
        applied.append(f"REFLINE_OFFSET_Z = {s.dz:g}")
    return applied


def _fill_across(grid: NDArray[np.float64]) -> NDArray[np.float64]:
    """GRID_NAN_MODE 2: each NaN takes the nearest measured value at smaller v in its cross
    section, else the nearest at larger v (both passes of ``crgLoaderHandleNaNs``)."""
    n_rows, n_v = grid.shape
    idx = np.where(~np.isnan(grid), np.arange(n_v)[None, :], -1)
    np.maximum.accumulate(idx, axis=1, out=idx)  # last measured index at or below
    rev = np.where(~np.isnan(grid), np.arange(n_v)[None, :], n_v)
    rev = np.minimum.accumulate(rev[:, ::-1], axis=1)[:, ::-1]  # first measured at or above
    pick = np.where(idx >= 0, idx, rev)
    out = grid.copy()
    rows = np.arange(n_rows)[:, None]
    ok = pick < n_v
    out[np.broadcast_to(rows, pick.shape)[ok], np.nonzero(ok)[1]] = grid[
        np.broadcast_to(rows, pick.shape)[ok], pick[ok]
    ]
    return out


def _evaluate(p: Path, s: _Surface, u: float, v: float, u_last: float) -> float:
    """The surface height at (u, v) [m] as ``crgDataEvaluv2z`` inside the grid: bilinear in
    the grid, linear in the reference line and banking. Outside the grid, or on missing
    cells, the C API's border options would decide: refused."""
    if not (np.isfinite(u) and np.isfinite(v)) or not (
        s.u0 - _TOL <= u <= u_last + _TOL and s.v_all[0] - _TOL <= v <= s.v_all[-1] + _TOL
    ):
        raise ProfileError(
            f"{p}: the modifiers' reference point (u, v) = ({u:g}, {v:g}) m lies outside the "
            f"surface (u {s.u0:g}-{u_last:g} m, v {s.v_all[0]:g}-{s.v_all[-1]:g} m); not "
            "applied by this reader"
        )
    frac = min(max((u - s.u0) / s.inc, 0.0), s.grid.shape[0] - 1.0)
    i = min(int(frac), s.grid.shape[0] - 2)
    fu = frac - i
    rows = s.grid[i : i + 2]
    line = _cut(rows, s.v, v)
    z = float(line[0] + fu * (line[1] - line[0]))
    base = _reference_line_z(s)
    z += float(base[i] + fu * (base[i + 1] - base[i]))
    if s.has_bank:
        bank = _banking(s)
        z += float(bank[i] + fu * (bank[i + 1] - bank[i])) * v
    if not np.isfinite(z):
        raise ProfileError(
            f"{p}: the surface is missing (NaN) at the modifiers' reference point (u, v) = "
            f"({u:g}, {v:g}) m; the relocation cannot be applied"
        )
    return z


def register_format() -> None:
    """Register the OpenCRG reader for ``.crg`` (reading only)."""
    from pitchroll.road.io import register

    register((".crg",), read_crg, None)
