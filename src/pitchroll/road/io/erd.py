"""ERD profiles (UMTRI / ProVAL "ERDFILEV2.00"): text data or a binary ``.bin`` companion.

No public copy of the UMTRI specification was available; this reader follows
``shared/notes/erd-format.md``, which records what real LTPP and CarSim/TruckSim
files show:

* line 1 begins ``ERDFILEV2.00``; line 2 is the comma-separated format line
  (channels, points per channel or -1, ?, bytes per record, data type, interval [XUNITS]);
* header lines carry a keyword in columns 1-8 and the value from column 9; ``&1000``
  lines continue the previous keyword's value; unknown keywords and free text are ignored;
  the header ends at a line ``END``;
* per-channel keywords (``SHORTNAM``, ``UNITSNAM``, ...) are fixed-width fields, 8 columns
  per channel; ``XUNITS`` gives the unit of distance, ``XSTART`` the first station;
* data type 5: text scans after ``END``; data type 1: little-endian float32 scans in
  ``<stem>.bin`` or ``<name>.bin``.

Nothing in a real file scales or offsets the values except the units, so a scale- or
offset-like keyword is refused rather than ignored. Every problem is a one-line
:class:`~pitchroll.base.errors.ProfileError` naming the file and, where there is one, the line.
"""

from __future__ import annotations

import os
import re
import tempfile
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from pitchroll.base.errors import PitchrollWarning, ProfileError
from pitchroll.base.warn import caller_stacklevel
from pitchroll.road.io import parse_float
from pitchroll.road.profile import DEFAULT_MAX_GAP_SAMPLES, RoadProfile

#: Length units accepted in ``UNITSNAM`` and ``XUNITS``, with their factor to metres.
LENGTH_UNITS: dict[str, float] = {
    "m": 1.0,
    "meter": 1.0,
    "meters": 1.0,
    "metre": 1.0,
    "metres": 1.0,
    "mm": 1e-3,
    "millimeter": 1e-3,
    "millimeters": 1e-3,
    "millimetre": 1e-3,
    "millimetres": 1e-3,
    "cm": 1e-2,
    "um": 1e-6,
    "micron": 1e-6,
    "microns": 1e-6,
    "km": 1e3,
    "in": 0.0254,
    "inch": 0.0254,
    "inches": 0.0254,
    "mils": 2.54e-5,
    "ft": 0.3048,
    "foot": 0.3048,
    "feet": 0.3048,
    "mi": 1609.344,
    "mile": 1609.344,
    "miles": 1609.344,
}
#: Data-type codes (line 2, field 5) this reader knows: 1 = binary float32 .bin, 5 = text.
DATA_TYPES = {1: "binary", 5: "text"}
#: First-channel names that mark a distance channel (with a length unit, strictly increasing).
DISTANCE_NAMES = ("DIST", "DISTANCE", "STATION", "STA")
#: Width of one channel's field in the per-channel keywords [columns].
FIELD_WIDTH = 8
#: Keywords that hold one fixed-width field per channel.
CHANNEL_KEYWORDS = ("SHORTNAM", "UNITSNAM", "LONGNAME", "GENNAME")
_CHANNEL_WIDTHS = {"SHORTNAM": 8, "UNITSNAM": 8, "LONGNAME": 32, "GENNAME": 32}
_SCALE_LIKE = re.compile(r"SCAL|OFFS|FACT|GAIN|BIAS|MULT|CALIB")
_DATA_SPLIT = re.compile(r"[\s,]+")


def _unit_factor(unit: str, where: str, what: str) -> float:
    key = unit.strip().strip("[]()").strip().lower()
    if key not in LENGTH_UNITS:
        allowed = "m, mm, cm, um, km, in, mils, ft, mi"
        raise ProfileError(f"{where}: unknown {what} unit {unit.strip()!r}; allowed: {allowed}")
    return LENGTH_UNITS[key]


def _fields(value: str, n: int, width: int) -> list[str]:
    """The `n` fixed-width fields of a per-channel keyword value (padded first)."""
    padded = value.ljust(n * width)
    return [padded[i * width : (i + 1) * width].strip() for i in range(n)]


class _Header:
    """The parsed ERD header: line-2 fields, keywords and the line where data begin."""

    def __init__(self, p: Path, lines: list[str]) -> None:
        self.path = p
        if not lines or not lines[0].lstrip("\ufeff").startswith("ERDFILEV2.00"):
            first = lines[0][:40] if lines else ""
            raise ProfileError(
                f"{p}, line 1: not an ERD file: expected 'ERDFILEV2.00', found {first!r}"
            )
        if len(lines) < 2:
            raise ProfileError(f"{p}, line 2: missing format line (channels, points, ...)")
        self._parse_line2(lines[1])
        # keyword -> list of (line number, raw value); '&1000' appends to the last entry
        self.keywords: dict[str, list[tuple[int, str]]] = {}
        last: str | None = None
        self.data_start: int | None = None
        for index in range(2, len(lines)):
            lineno = index + 1
            line = lines[index]
            if line.strip().upper() == "END":
                self.data_start = index + 1
                break
            if not line.strip() or line[0].isspace():
                last = None  # blank or free text (blank keyword columns): ignored
                continue
            keyword = line[:FIELD_WIDTH].strip().upper()
            value = line[FIELD_WIDTH:]
            if keyword == "&1000":
                if last is None:
                    raise ProfileError(
                        f"{p}, line {lineno}: continuation line '&1000' follows no keyword"
                    )
                n, old = self.keywords[last][-1]
                self.keywords[last][-1] = (n, old + value)
                continue
            if _SCALE_LIKE.search(keyword):
                raise ProfileError(
                    f"{p}, line {lineno}: keyword {keyword!r} looks like a scale factor or "
                    "offset, which this reader does not apply; only the units in UNITSNAM and "
                    "XUNITS scale ERD values. Remove the keyword or convert the data first"
                )
            self.keywords.setdefault(keyword, []).append((lineno, value))
            last = keyword
        if self.data_start is None:
            raise ProfileError(f"{p}, line {len(lines)}: no END line closes the ERD header")

    def _parse_line2(self, line: str) -> None:
        p = self.path
        tokens = [t.strip() for t in line.split(",") if t.strip()]
        layout = "channels, points, -1, bytes per record, data type, interval"
        if len(tokens) < 6:
            raise ProfileError(
                f"{p}, line 2: bad format line {line.strip()[:60]!r}: expected at least 6 "
                f"comma-separated fields ({layout})"
            )
        try:
            numbers = [parse_float(t) for t in tokens[:6]]
            if not all(np.isfinite(v) and v == int(v) for v in numbers[:5]):
                raise ValueError("fields 1-5 must be whole numbers")
            ints = [int(v) for v in numbers[:5]]
            interval = numbers[5]
        except (ValueError, OverflowError):
            raise ProfileError(
                f"{p}, line 2: bad format line {line.strip()[:60]!r}: fields 1-5 must be "
                f"whole numbers and field 6 a number ({layout})"
            ) from None
        self.n_channels, self.n_points, _, self.bytes_per_record, self.data_type = ints
        self.interval = interval
        if not 1 <= self.n_channels <= 3:
            raise ProfileError(
                f"{p}, line 2: {self.n_channels} channels; allowed: 1 or 2 elevation channels, "
                "optionally after a distance channel (at most 3)"
            )
        if self.n_points != -1 and self.n_points < 1:
            raise ProfileError(
                f"{p}, line 2: {self.n_points} points per channel; allowed: a positive count "
                "or -1 (count the data)"
            )
        if self.data_type not in DATA_TYPES:
            raise ProfileError(
                f"{p}, line 2: unknown data type code {self.data_type} (field 5); allowed: "
                "1 (binary float32 in a .bin file) or 5 (text after END)"
            )
        if not (np.isfinite(interval) and interval > 0):
            raise ProfileError(
                f"{p}, line 2: sample interval {tokens[5]!r} (field 6) must be a number > 0"
            )

    def single(self, keyword: str) -> tuple[int, str] | None:
        """The (line, stripped value) of a single-valued keyword (last occurrence wins)."""
        entries = self.keywords.get(keyword)
        if not entries:
            return None
        lineno, value = entries[-1]
        return lineno, value.strip()

    def channel_fields(self, keyword: str) -> tuple[int, list[str]] | None:
        entries = self.keywords.get(keyword)
        if not entries:
            return None
        lineno, value = entries[-1]
        return lineno, _fields(value, self.n_channels, _CHANNEL_WIDTHS[keyword])


def _read_lines(p: Path) -> tuple[bytes, list[str]]:
    from pitchroll.road.io import check_path, check_text_head, read_bytes, read_head

    check_path(p)
    check_text_head(p, read_head(p, 4096), "an ERD file")  # before reading it all
    raw = check_text_head(p, read_bytes(p), "an ERD file")  # UTF-8 byte-order mark dropped
    text = raw.decode("latin-1")
    lines = [line.rstrip("\r") for line in text.split("\n")]
    return raw, lines


def _text_data(p: Path, lines: list[str], start: int, n_channels: int) -> NDArray[np.float64]:
    """Scans after END as an array of shape (n_scans, n_channels)."""
    from array import array

    from pitchroll.base.limits import MAX_SAMPLES_PER_TRACK, check_samples

    values: array[float] = array("d")  # 8 bytes a value, not a Python float's 32
    most = (MAX_SAMPLES_PER_TRACK + 1) * n_channels
    all_single = True  # one value per line so far
    first_other: tuple[int, int] | None = None  # first line not holding a whole scan
    last_line = start
    for index in range(start, len(lines)):
        stripped = lines[index].strip()
        if not stripped:
            continue
        tokens = [t for t in _DATA_SPLIT.split(stripped) if t]
        try:
            row = [parse_float(t) for t in tokens]
        except ValueError:
            raise ProfileError(
                f"{p}, line {index + 1}: not a row of numbers: {stripped[:60]!r}"
            ) from None
        values.extend(row)
        last_line = index + 1
        all_single = all_single and len(row) == 1
        if first_other is None and len(row) != n_channels:
            first_other = (index + 1, len(row))
        if len(values) > most:
            check_samples(len(values) / n_channels, f"{p}: the text data", ProfileError)
    if not values:
        raise ProfileError(f"{p}, line {start}: no data after END")
    if not all_single and first_other is not None:
        lineno, c = first_other
        raise ProfileError(
            f"{p}, line {lineno}: {c} values where a scan has {n_channels} "
            f"(one per channel, line 2 field 1)"
        )
    if len(values) % n_channels:
        raise ProfileError(
            f"{p}, line {last_line}: {len(values)} values after END are not a whole "
            f"number of {n_channels}-channel scans"
        )
    return np.frombuffer(values, dtype=float).reshape(-1, n_channels).copy()


def _binary_companion(p: Path) -> Path:
    candidates = [p.with_suffix(".bin"), p.with_name(p.name + ".bin"), p.with_suffix(".BIN")]
    for c in candidates:
        if c.is_file():
            return c
    for c in candidates:  # one there but no regular file (a folder, a FIFO, a link loop)
        if os.path.lexists(c):
            return c  # check_regular_file names what it is
    tried = ", ".join(str(c) for c in dict.fromkeys(candidates))
    raise ProfileError(
        f"{p}: data type 1 (binary) but no companion data file was found; tried {tried}"
    )


def _binary_data(p: Path, n_channels: int) -> tuple[Path, NDArray[np.float64]]:
    from pitchroll.base.files import check_regular_file
    from pitchroll.base.limits import MAX_FILE_BYTES

    bin_path = _binary_companion(p)
    check_regular_file(bin_path, "binary ERD data", ProfileError, MAX_FILE_BYTES)
    try:
        raw = bin_path.read_bytes()
    except OSError as exc:
        raise ProfileError(f"{bin_path}: cannot read ({exc.strerror})") from None
    scan = 4 * n_channels
    if len(raw) == 0:
        raise ProfileError(f"{bin_path}: binary data file (for {p.name}) is empty")
    if len(raw) % scan:
        raise ProfileError(
            f"{bin_path}: binary data cut short: {len(raw)} bytes is not a whole number of "
            f"{n_channels}-channel scans ({scan} bytes each)"
        )
    from pitchroll.base.limits import check_samples

    check_samples(len(raw) / scan, f"{bin_path}: binary data", ProfileError)
    data = np.frombuffer(raw, dtype="<f4").astype(float).reshape(-1, n_channels)
    return bin_path, data


def _is_distance_channel(name: str, unit: str, column: NDArray[np.float64]) -> bool:
    return (
        name.upper() in DISTANCE_NAMES
        and unit.strip().strip("[]()").strip().lower() in LENGTH_UNITS
        and column.size > 1
        and bool(np.all(np.diff(column) > 0))
    )


def read_erd(
    path: str | Path,
    *,
    distance_channel: bool | None = None,
    max_gap_samples: int = DEFAULT_MAX_GAP_SAMPLES,
) -> RoadProfile:
    """Read an ERD profile (text data, or binary data in a ``.bin`` companion file).

    Parameters
    ----------
    path : str or Path
        The ERD header file.
    distance_channel : bool, optional
        Whether channel 1 holds the distance (as in TruckSim road files). ``None``
        (default): yes when channel 1 is named DIST/DISTANCE/STATION/STA, has a length
        unit and strictly increasing values. When it does, its values give the
        stations (and win over the nominal interval of line 2).
    max_gap_samples : int
        Longest run of missing (NaN) samples bridged by interpolation [samples].

    Returns
    -------
    RoadProfile
        One or two tracks (left, right in channel order) [m].

    Examples
    --------
    Written in millimetres by :func:`write_erd` and read back in metres:

    >>> import tempfile
    >>> from pitchroll.road.synthetic import synthesize
    >>> road = synthesize(20.0, 0.05, iso_class="B", seed=2)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     write_erd(road, Path(folder) / "road.erd", units="mm")
    ...     back = read_erd(Path(folder) / "road.erd")
    >>> back.n_tracks, back.dx_m, bool(np.allclose(back.elevation_m, road.elevation_m,
    ...                                            rtol=1e-12, atol=1e-15))
    (2, 0.05, True)
    """
    p = Path(path)
    _, lines = _read_lines(p)
    header = _Header(p, lines)
    n_channels = header.n_channels
    assert header.data_start is not None

    if header.data_type == 1:
        if header.bytes_per_record != 4 * n_channels:
            warnings.warn(
                f"{p}, line 2: field 4 says {header.bytes_per_record} bytes per record; "
                f"{n_channels} float32 channels take {4 * n_channels}, which is used",
                PitchrollWarning,
                stacklevel=caller_stacklevel(),
            )
        data_file, data = _binary_data(p, n_channels)
        where_count = f"{data_file}: binary data"
    else:
        data_file = p
        data = _text_data(p, lines, header.data_start, n_channels)
        last = max(i for i, line in enumerate(lines) if line.strip()) + 1
        where_count = f"{p}, line {last}: text data"
    if header.n_points != -1 and data.shape[0] != header.n_points:
        short = ", cut short" if data.shape[0] < header.n_points else ""
        raise ProfileError(
            f"{where_count} hold {data.shape[0]} scans{short}; line 2 (field 2) declares "
            f"{header.n_points} points per channel"
        )

    names_entry = header.channel_fields("SHORTNAM")
    units_entry = header.channel_fields("UNITSNAM")
    names = names_entry[1] if names_entry else [f"CH{i + 1}" for i in range(n_channels)]
    if units_entry is None:
        warnings.warn(
            f"{p}: no UNITSNAM line; channel values are taken to be in metres",
            PitchrollWarning,
            stacklevel=caller_stacklevel(),
        )
        units = ["m"] * n_channels
        units_line = 0
    else:
        units_line, units = units_entry
        units = [u or "m" for u in units]
    xunits_entry = header.single("XUNITS")
    if xunits_entry is None:
        xunit, xfactor = "m", 1.0
    else:
        xunit = xunits_entry[1] or "m"
        xfactor = _unit_factor(xunit, f"{p}, line {xunits_entry[0]}", "XUNITS")
    xstart_entry = header.single("XSTART")
    x0 = 0.0
    if xstart_entry is not None and xstart_entry[1]:
        try:
            x0 = parse_float(xstart_entry[1].split()[0].rstrip(","))
            if not np.isfinite(x0):
                raise ValueError("not finite")
        except ValueError:
            raise ProfileError(
                f"{p}, line {xstart_entry[0]}: XSTART {xstart_entry[1]!r} is not a number"
            ) from None

    use_distance = distance_channel
    if use_distance is None:
        use_distance = n_channels >= 2 and _is_distance_channel(names[0], units[0], data[:, 0])
        named = (n_channels >= 2 and names[0].upper() in DISTANCE_NAMES
                 and units[0].strip().strip("[]()").strip().lower() in LENGTH_UNITS)
        if named and not use_distance and data.shape[0] > 1:
            # a distance channel that goes back would be read as an elevation channel
            bad = int(np.flatnonzero(~(np.diff(data[:, 0]) > 0))[0])
            raise ProfileError(
                f"{data_file}: channel 1 ({names[0]!r}, {units[0].strip()}) is named a "
                f"distance but does not increase at scan {bad + 2}: correct the distances "
                "(or read it as an elevation channel with distance_channel=False)"
            )
    elif use_distance:
        if n_channels < 2:
            raise ProfileError(
                f"{p}: distance_channel=True but the file has only 1 channel; a distance "
                "channel needs at least one elevation channel after it"
            )
        if not np.all(np.diff(data[:, 0]) > 0):
            bad = int(np.flatnonzero(~(np.diff(data[:, 0]) > 0))[0])
            raise ProfileError(
                f"{data_file}: distance_channel=True but channel 1 ({names[0]!r}) is not "
                f"strictly increasing at scan {bad + 2}"
            )
    first = 1 if use_distance else 0
    n_tracks = n_channels - first
    if n_tracks not in (1, 2):
        raise ProfileError(
            f"{p}, line 2: {n_tracks} elevation channels (after "
            f"{'the distance channel' if use_distance else 'no distance channel'}); "
            "allowed: 1 or 2 (left, right)"
        )
    where_units = f"{p}, line {units_line}" if units_line else str(p)
    factors = [
        _unit_factor(units[c], where_units, f"UNITSNAM (channel {c + 1}, {names[c]!r})")
        for c in range(first, n_channels)
    ]
    z = data[:, first:].T * np.asarray(factors)[:, None]

    x: NDArray[np.float64]
    if use_distance:
        dfactor = _unit_factor(units[0], where_units, f"UNITSNAM (channel 1, {names[0]!r})")
        x = data[:, 0] * dfactor
    else:
        if xunits_entry is None:
            # only here: a distance channel carries its own unit (UNITSNAM)
            warnings.warn(
                f"{p}: no XUNITS line; distances are taken to be in metres",
                PitchrollWarning,
                stacklevel=caller_stacklevel(),
            )
        from pitchroll.base.limits import check_samples

        check_samples(data.shape[0], f"{p}: the data", ProfileError)
        x = (x0 + header.interval * np.arange(data.shape[0], dtype=float)) * xfactor

    title = header.single("TITLE")
    metadata = {
        "format": "erd",
        "data_type": DATA_TYPES[header.data_type],
        "data_file": str(data_file),
        "channel_names": tuple(names),
        "channel_units": tuple(units),
        "xunits": xunit,
        "nominal_interval_m": header.interval * xfactor,
        "distance_channel": bool(use_distance),
        "title": title[1] if title else "",
    }
    profile = RoadProfile.from_samples(
        x,
        z,
        source=str(p),
        track_names=("left", "right")[:n_tracks],
        max_gap_samples=max_gap_samples,
        metadata=metadata,
    )
    if not use_distance:
        # The nominal grid exactly, not the spacing re-derived from the end stations.
        profile = replace(profile, dx_m=header.interval * xfactor, x0_m=x0 * xfactor)
    return profile


def _shortest_repr(value: float, min_decimals: int = 6) -> str:
    """Fixed-point text of `value` with at least `min_decimals` and enough to read back exactly."""
    for decimals in range(min_decimals, 18):
        s = f"{value:.{decimals}f}"
        if float(s) == value:
            return s
    return repr(value)


def write_erd(
    profile: RoadProfile,
    path: str | Path,
    *,
    units: str = "m",
    title: str | None = None,
) -> None:
    """Write a profile as an ERD text file in the LTPP layout (CRLF), atomically.

    Parameters
    ----------
    profile : RoadProfile
        The profile; its tracks become the channels, in order.
    path : str or Path
        The file to write (replaced atomically: temporary file, then ``os.replace``).
    units : str
        Units of the elevations written (``m``, ``mm``, ``in``, ``ft``, ...) [default m].
        Distances are always written in metres.
    title : str, optional
        ``TITLE`` line; default: the profile's source.
    """
    p = Path(path)
    factor = _unit_factor(units, str(p), "elevation")
    n_channels = profile.n_tracks
    n_points = profile.n_samples
    delta = _shortest_repr(profile.dx_m)
    header = [
        "ERDFILEV2.00",
        f"{n_channels:7d},{n_points:7d},{-1:7d},{1:7d},{5:7d},{delta:>13},{-1:7d},",
        f"TITLE   {(title if title is not None else profile.source)[:990]}",
        "SHORTNAM" + "".join(f"{n.upper()[:FIELD_WIDTH]:<8}" for n in profile.track_names),
        "UNITSNAM" + "".join(f"{units:<8}" for _ in profile.track_names),
        "XUNITS  m",
    ]
    if profile.x0_m != 0.0:
        header.append(f"XSTART  {profile.x0_m!r}")
    header.extend(f"HISTORY {step[:990]}" for step in profile.history)
    header.append("END")
    table = profile.elevation_m.T / factor
    fd, tmp = tempfile.mkstemp(dir=p.parent or ".", prefix=p.name, suffix=".part")
    try:
        with os.fdopen(fd, "w", newline="", encoding="latin-1", errors="replace") as fh:
            fh.write("\r\n".join(header) + "\r\n")
            np.savetxt(fh, table, fmt="%.15g", delimiter=" ", newline="\r\n")
        from pitchroll.base.files import file_mode

        os.chmod(tmp, file_mode())  # mkstemp makes 0600; honour the umask
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def register_format() -> None:
    """Register the ERD reader and writer for ``.erd``."""
    from pitchroll.road.io import register

    register((".erd",), read_erd, write_erd)
