"""Profile readers and writers, one module per format, chosen by file suffix.

Every reader returns a :class:`pitchroll.road.profile.RoadProfile` and raises
:class:`pitchroll.base.errors.ProfileError` naming the file (and line) when the file
cannot be used.
"""

from __future__ import annotations

import importlib
import os
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

from pitchroll.base.errors import ProfileError
from pitchroll.base.files import check_regular_file, check_text_head
from pitchroll.base.limits import MAX_FILE_BYTES, _bytes

__all__ = [
    "check_path", "check_regular_file", "check_text_head", "parse_float", "read_bytes",
    "read_conditioned", "read_profile", "register", "supported_suffixes", "write_profile",
]
from pitchroll.base.warn import caller_stacklevel
from pitchroll.road.profile import RoadProfile

Reader = Callable[..., RoadProfile]
Writer = Callable[..., None]

_READERS: dict[str, Reader] = {}
_WRITERS: dict[str, Writer] = {}


def register(suffixes: tuple[str, ...], reader: Reader | None, writer: Writer | None) -> None:
    """Register a format's reader and writer for the given lower-case suffixes."""
    for s in suffixes:
        if reader is not None:
            _READERS[s] = reader
        if writer is not None:
            _WRITERS[s] = writer


#: The profile formats, one module of this package each, registered at the first read or write
#: in this order: each module's ``register_format()`` calls :func:`register` with its suffixes,
#: reader and writer. A new format is one module ``road/io/<format>.py`` and its name here.
#: ``text`` (also the reader of unknown suffixes) must import; a format whose module cannot be
#: imported is left out.
_FORMATS = ("text", "erd", "crg")


def _load_builtin() -> None:
    for name in _FORMATS:
        try:
            module = importlib.import_module(f"pitchroll.road.io.{name}")
        except ImportError:
            if name == "text":
                raise
            continue
        module.register_format()


def check_path(path: str | Path) -> Path:
    """The path as a readable regular file, or a ProfileError naming it.

    Only ``os.stat`` is called, so a FIFO, a device (``/dev/zero``) or a socket is refused
    at once instead of blocking or streaming forever; a file larger than
    :data:`pitchroll.base.limits.MAX_FILE_BYTES` is refused before any byte is read. An
    empty name is refused as such (``Path("")`` would be the working folder, ``.``).
    """
    if not os.fspath(path):
        raise ProfileError("the profile file name is empty ('' given): name a profile file")
    p = Path(path)
    check_regular_file(p, "profile", ProfileError, MAX_FILE_BYTES)
    return p


#: A decimal number as the readers accept it: ASCII digits only, no digit-group underscores
#: (Python's ``float`` takes ``"0_0.05"`` and Arabic-Indic digits; a profile file must not).
NUMBER = re.compile(
    r"[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|nan|inf|infinity)", re.ASCII | re.IGNORECASE
)


def parse_float(token: str) -> float:
    """`token` as a float under :data:`NUMBER`'s rule, else ``ValueError``.

    Examples
    --------
    Python's ``float`` takes digit-group underscores; a profile file may not:

    >>> parse_float(" -1.5e-3 "), float("0_0.05")
    (-0.0015, 0.05)
    >>> parse_float("0_0.05")
    Traceback (most recent call last):
    ...
    ValueError: not a number: '0_0.05'
    """
    t = token.strip()
    if NUMBER.fullmatch(t) is None:
        raise ValueError(f"not a number: {token!r}")
    return float(t)


def read_bytes(path: str | Path) -> bytes:
    """A profile file's bytes, or a ProfileError naming it (missing, a folder, not a regular
    file, too large, unreadable, empty)."""
    p = Path(path)
    check_path(p)
    try:
        raw = p.read_bytes()
    except IsADirectoryError:
        raise ProfileError(f"{p}: is a directory, not a profile file") from None
    except FileNotFoundError:
        raise ProfileError(f"{p}: no such profile file") from None
    except OSError as exc:
        raise ProfileError(f"{p}: cannot read ({exc.strerror})") from None
    if not raw.strip():
        raise ProfileError(f"{p}: file is empty")
    return raw


def read_head(p: Path, n_bytes: int) -> bytes:
    """The first `n_bytes` of a file already checked by :func:`check_path`."""
    try:
        with open(p, "rb") as fh:
            return fh.read(n_bytes)
    except OSError as exc:
        raise ProfileError(f"{p}: cannot read ({exc.strerror})") from None


def read_profile(path: str | Path, **options: Any) -> RoadProfile:
    """Read a profile file of any supported format (chosen by suffix; text otherwise).

    Parameters
    ----------
    path : str or Path
        The file.
    **options
        Format options (e.g. ``units="mm"`` for text, ``offsets_m`` for OpenCRG).
    """
    if not _READERS:
        _load_builtin()
    p = check_path(path)
    reader = _READERS.get(p.suffix.lower(), _READERS["text"])
    try:
        return reader(p, **options)
    except MemoryError:
        raise ProfileError(
            f"{p}: out of memory while reading ({_bytes(os.path.getsize(p))} file); "
            "split the profile or read it on a machine with more memory"
        ) from None


def read_conditioned(
    path: str | Path,
    *,
    units: str | None = None,
    crg_offsets_m: tuple[float, float] | None = None,
    spikes: str = "warn",
    envelope_m: float | None = None,
    start_m: float | None = None,
    end_m: float | None = None,
) -> RoadProfile:
    """Read a profile and condition it the way the commands' options say.

    The steps, in this order, each recorded in the profile's ``history``
    (:mod:`pitchroll.road.conditioning`): the elevation units read (and a warning naming
    ``--units mm`` for a record rougher than any road); the chainage window
    ``start_m``-``end_m``; flat constant ends found and stated (kept: nothing the user did
    not ask for is dropped); the spike rule; the envelope.

    Parameters
    ----------
    path : str or Path
    units : str, optional
        Elevation units of a text profile (ignored, with a warning, for ERD and OpenCRG,
        whose headers state their units).
    crg_offsets_m : (float, float), optional
        Lateral positions of the left and right wheel tracks on an OpenCRG surface [m]
        (ignored, with a warning, for other formats).
    spikes : {"warn", "remove", "keep"}
        Isolated one-sample spikes (:data:`pitchroll.road.profile.GLITCH_DETECTOR`): kept with a
        warning naming them (the default of every command), replaced by interpolation, or
        kept unchecked; recorded in each case.
    envelope_m : float, optional
        Base of the tire-envelopment moving average applied last [m].
    start_m, end_m : float, optional
        Chainage window [m] (``--start/--end``); default: the whole record.

    Examples
    --------
    A profile written and read back through the commands' path, windowed to 10-20 m:

    >>> import tempfile
    >>> from pathlib import Path
    >>> from pitchroll.road.synthetic import synthesize
    >>> road = synthesize(50.0, 0.1, iso_class="A", seed=1)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = Path(folder) / "road.csv"
    ...     write_profile(road, path)
    ...     back = read_conditioned(path, start_m=10.0, end_m=20.0)
    >>> back.n_tracks, back.n_samples, back.x0_m
    (2, 101, 10.0)
    >>> bool(np.allclose(back.elevation_m, road.slice(10.0, 20.0).elevation_m, atol=1e-12))
    True
    """
    import warnings

    from pitchroll.base.errors import PitchrollWarning
    from pitchroll.base.warn import emit
    from pitchroll.road import conditioning

    if spikes not in ("keep", "warn", "remove"):
        raise ProfileError(f"spikes must be keep, warn or remove, got {spikes!r}")
    options: dict[str, Any] = {}
    suffix = Path(path).suffix.lower()
    if crg_offsets_m is not None:
        if suffix == ".crg":
            options["offsets_m"] = crg_offsets_m
        else:
            warnings.warn(f"{path}: --crg-offsets applies to OpenCRG (.crg) files only; "
                          "ignored", PitchrollWarning, stacklevel=caller_stacklevel())
    if units is not None:
        if suffix in (".crg", ".erd"):
            warnings.warn(f"{path}: --units ignored: this format states its units in its "
                          "header", PitchrollWarning, stacklevel=caller_stacklevel())
        else:
            options["units"] = units
    road = conditioning.record_units(read_profile(path, **options))
    rough = conditioning.roughness_note(road)
    if rough is not None:
        emit(rough)
    road = conditioning.window(road, start_m, end_m)
    road, flat_note = conditioning.note_flat_ends(road)
    if flat_note is not None:
        emit(f"{road.source}: {flat_note}")
    road, spike_note = conditioning.spikes(road, spikes)
    if spike_note is not None:
        emit(spike_note)
    if envelope_m is not None:
        if envelope_m <= road.dx_m:
            warnings.warn(
                f"{path}: --envelope {envelope_m:g} m is not longer than the sample spacing "
                f"{road.dx_m:g} m: nothing to average",
                PitchrollWarning,
                stacklevel=caller_stacklevel(),
            )
        road = road.envelope(envelope_m)
    return road


def write_profile(profile: RoadProfile, path: str | Path, **options: Any) -> None:
    """Write a profile in the format given by the suffix (``.csv``/``.txt``, ``.erd``, ...).

    Examples
    --------
    Every format written reads back to the same elevations (to the digits it stores):

    >>> import tempfile
    >>> from pathlib import Path
    >>> from pitchroll.road.synthetic import synthesize
    >>> road = synthesize(20.0, 0.05, iso_class="B", seed=2)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     backs = []
    ...     for suffix in (".csv", ".erd"):
    ...         write_profile(road, Path(folder) / f"road{suffix}")
    ...         backs.append(read_profile(Path(folder) / f"road{suffix}"))
    >>> [bool(np.allclose(b.elevation_m, road.elevation_m, atol=1e-6)) for b in backs]
    [True, True]
    """
    if not _WRITERS:
        _load_builtin()
    p = Path(path)
    writer = _WRITERS.get(p.suffix.lower())
    if writer is None:
        raise ProfileError(
            f"{p}: cannot write profiles with suffix '{p.suffix}'; allowed: "
            f"{', '.join(sorted(k for k in _WRITERS if k.startswith('.')))}"
        )
    try:
        writer(profile, p, **options)
    except OSError as exc:  # a full disk's write error names no file: name the user's
        if exc.filename is not None:
            raise
        raise OSError(exc.errno, exc.strerror or str(exc), str(p)) from None


def supported_suffixes() -> list[str]:
    """Suffixes with a registered reader.

    Examples
    --------
    >>> [s for s in (".csv", ".erd", ".crg") if s in supported_suffixes()]
    ['.csv', '.erd', '.crg']
    """
    if not _READERS:
        _load_builtin()
    return sorted(k for k in _READERS if k.startswith("."))
