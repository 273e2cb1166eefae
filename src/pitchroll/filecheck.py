"""Checks made before a file is opened or decoded, shared by the profile readers and the
vehicle loader: only regular files of bounded size (a FIFO or a device would block or
stream forever), and text that is UTF-8 (UTF-16 and binary data are named as such).
"""

from __future__ import annotations

import codecs
import os
import stat
from pathlib import Path

from pitchroll.errors import PitchrollError, ProfileError
from pitchroll.limits import _bytes


def check_regular_file(
    p: Path, what: str, error: type[Exception], max_bytes: int
) -> int:
    """Refuse anything but an existing regular file of at most `max_bytes` [bytes]; return
    its size [bytes]. Shared by the profile readers and the vehicle loader."""
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise error(f"{p}: no such {what} file") from None
    except OSError as exc:
        raise error(f"{p}: cannot read ({exc.strerror})") from None
    if stat.S_ISDIR(st.st_mode):
        raise error(f"{p}: is a directory, not a {what} file")
    if not stat.S_ISREG(st.st_mode):
        kind = (
            "a FIFO (named pipe)" if stat.S_ISFIFO(st.st_mode)
            else "a device" if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode)
            else "a socket" if stat.S_ISSOCK(st.st_mode)
            else "not a regular file"
        )
        raise error(f"{p}: is {kind}, not a regular {what} file; save the data to a file first")
    if st.st_size > max_bytes:
        raise error(
            f"{p}: file of {_bytes(st.st_size)} is larger than the limit of "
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
            raise ProfileError(f"{p}: {name} text; save it as UTF-8 (or ASCII) and read that")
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
            raise ProfileError(f"{p}: UTF-16 text; save it as UTF-8 (or ASCII) and read that")
        raise ProfileError(f"{p}: binary data, not {what}")
    return head




#: Deepest nesting of arrays and inline tables accepted in a TOML file [-]: far more than any
#: vehicle or fleet file needs (2), far less than what overflows the parser's recursion.
MAX_TOML_NESTING = 32


def _nesting(text: str) -> int:
    """The deepest nesting of ``[`` / ``{`` outside strings and comments (an upper bound of
    the TOML document's nesting; table headers ``[[a.b]]`` count 2)."""
    depth = deepest = 0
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
        elif ch == "#":
            end = text.find("\n", i)
            i = n if end < 0 else end
            continue
        elif ch in "\"'":
            quote = ch * 3 if text.startswith(ch * 3, i) else ch
            i += len(quote)
            continue
        elif ch in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif ch in "]}":
            depth = max(depth - 1, 0)
        i += 1
    return deepest


def read_toml(p: Path, what: str, error: type[Exception]) -> dict[str, object]:
    """Read a TOML file (a vehicle or a fleet) through the checks every reader makes.

    Only a name that is valid UTF-8 and a regular file of at most
    :data:`pitchroll.limits.MAX_TOML_BYTES`; UTF-8 text, with
    or without a byte-order mark (UTF-16/UTF-32 and binary data are named as such); nesting
    of at most :data:`MAX_TOML_NESTING` arrays or inline tables (deeper nesting overflows
    Python's TOML parser). Every failure is one line of `error` naming the file.

    Parameters
    ----------
    p : Path
        The file.
    what : str
        What it should be, for messages (``"vehicle"`` or ``"fleet"``).
    error : type
        The exception raised (:class:`pitchroll.errors.VehicleError` for vehicles and fleets).
    """
    import tomllib

    from pitchroll.export import check_name
    from pitchroll.limits import MAX_TOML_BYTES

    try:  # a name that is not UTF-8 is refused as for every other input (issue 14)
        check_name(p)
    except PitchrollError as exc:
        raise error(str(exc)) from None
    check_regular_file(p, f"{what} TOML", error, MAX_TOML_BYTES)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise error(f"{p}: cannot read {what} file ({exc.strerror})") from None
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
            f"{p}, line {line}: byte 0x{raw[exc.start]:02x} is not UTF-8; save the {what} "
            "TOML file as UTF-8"
        ) from None
    deepest = _nesting(text)
    if deepest > MAX_TOML_NESTING:
        raise error(
            f"{p}: arrays or inline tables nested {deepest} deep; a {what} TOML file allows at "
            f"most {MAX_TOML_NESTING}"
        )
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        first = str(exc).splitlines()[0] if str(exc) else "invalid TOML"
        raise error(f"{p}: not a valid TOML {what} file ({first})") from None
    except RecursionError:  # pragma: no cover - the nesting check comes first
        raise error(f"{p}: nested too deeply to read as a {what} TOML file") from None
    return data
