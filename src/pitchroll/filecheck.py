"""Checks made before a file is opened or decoded, shared by the profile readers and the
vehicle loader: only regular files of bounded size (a FIFO or a device would block or
stream forever), and text that is UTF-8 (UTF-16 and binary data are named as such).
"""

from __future__ import annotations

import codecs
import os
import stat
from pathlib import Path

from pitchroll.errors import ProfileError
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


