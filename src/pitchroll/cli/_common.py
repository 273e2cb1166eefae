"""What every command shares: error handling (exit 2), warnings to stderr, common options."""

from __future__ import annotations

import contextlib
import functools
import json
import math
import re
import sys
import warnings
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

import click

from pitchroll.base import limits
from pitchroll.base.errors import OptionError, PitchrollError, one_line
from pitchroll.base.numbers import NUMBER, parse_number
from pitchroll.road.conditioning import DEFAULT_SPIKES
from pitchroll.road.profile import GLITCH_DETECTOR

F = TypeVar("F", bound=Callable[..., Any])

MODEL_CHOICE = click.Choice(["axle", "bicycle", "quarter"])


def fail(message: str) -> None:
    """Print one error line and exit with status 2."""
    click.echo(f"pitchroll: error: {message}", err=True)
    sys.exit(2)


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: Any = None,
    line: str | None = None,
) -> None:
    if issubclass(category, RuntimeWarning) and _NUMPY_FLOATING.match(str(message)):
        return  # numpy's raw floating-point notices: the finite checks of results speak
    if issubclass(category, RuntimeWarning) and _UNAWAITED.match(str(message)):
        return  # Dask's event loop cut short by Ctrl-C: its line is "interrupted ..."
    text = str(message)
    if any(ord(c) < 32 for c in text):  # a file name with a line break: still one line
        text = text.encode("unicode_escape").decode("ascii", "backslashreplace")
    click.echo(f"pitchroll: warning: {text}", err=True)


#: numpy's floating-point RuntimeWarnings ("invalid value encountered in subtract" ...).
_NUMPY_FLOATING = re.compile(r"(invalid value|divide by zero|overflow|underflow) encountered")
#: asyncio's notice of a coroutine a Ctrl-C left unawaited in Dask's event loop (pitchroll
#: has no coroutines of its own): seen once in tests/test_batch.py's Ctrl-C test on a busy
#: machine, as a second line after the interrupt's one.
_UNAWAITED = re.compile(r"coroutine '[^']*' was never awaited")


#: Exit status after the reader of stdout went away (``pitchroll demo --list | head -1``):
#: 128 + SIGPIPE, what a tool that the signal ends reports.
BROKEN_PIPE_STATUS = 141


def quiet_broken_pipe() -> None:
    """End quietly when stdout's reader has gone: no message, no traceback, and no second
    error when Python flushes stdout at exit (stdout pointed at the null device), exit status
    :data:`BROKEN_PIPE_STATUS`. (SIGPIPE is not restored to its default instead: that would
    also end a batch whose Dask worker wrote to a closed socket.)"""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # no real stdout (a test runner's): nothing to silence
        pass
    sys.exit(BROKEN_PIPE_STATUS)


#: Parameters (click names) that name files a command reads: each existing file among them
#: is an input no output may replace (:func:`pitchroll.base.files.guarding_inputs`), noted
#: before the command runs; the files read while it runs (vehicle and fleet files, the
#: vehicles a fleet names) are noted by the readers themselves.
INPUT_PARAMS = ("profile", "profiles", "inputs", "fleet_path", "vehicle_spec",
                "structure_path", "structure", "structure_spec", "vehicle")


def note_inputs(params: dict[str, Any]) -> None:
    """Note every existing file named by the :data:`INPUT_PARAMS` among `params`."""
    import os

    from pitchroll.base.files import note_input

    for name in INPUT_PARAMS:
        value = params.get(name)
        for item in value if isinstance(value, (tuple, list)) else (value,):
            if isinstance(item, str) and item:
                try:
                    if os.path.isfile(item):
                        note_input(item)
                except (OSError, ValueError):  # a name the system cannot look up
                    continue


@contextlib.contextmanager
def held_warnings() -> Iterator[None]:
    """Hold the warnings of a quick step that may still end in a usage error (reading a
    profile, then checking an option against it): said once the step succeeds, dropped when
    it fails, so that bad input stays one ``pitchroll: error:`` line (issue 21: a spike
    warning came before ``--segment`` was refused)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        yield
    for w in caught:
        warnings.showwarning(w.message, w.category, w.filename, w.lineno)


def _interrupted(exc: BaseException) -> bool:
    """Whether `exc` is a library's error wrapping a KeyboardInterrupt (pydantic reports an
    interrupt inside a validator as a validation error)."""
    seen: set[int] = set()
    cause: BaseException | None = exc
    while cause is not None and id(cause) not in seen:
        if isinstance(cause, KeyboardInterrupt):
            return True
        seen.add(id(cause))
        cause = cause.__cause__ or cause.__context__
    return type(exc).__name__ == "ValidationError" and "KeyboardInterrupt" in str(exc)


def _odd_names(params: dict[str, Any]) -> list[str]:
    """The command's string arguments holding a line break or another control character."""
    out: list[str] = []
    for value in params.values():
        for item in value if isinstance(value, (tuple, list)) else (value,):
            if isinstance(item, str) and any(ord(c) < 32 or ord(c) == 127 for c in item):
                out.append(item)
    return sorted(out, key=len, reverse=True)


def _from_stdout(exc: BaseException) -> bool:
    """Whether `exc` (an OS error without a file name: a full disk under ``> file``,
    ``/dev/full``) came from writing to standard output: every command prints there
    through ``click.echo``, so a frame of it writing to file descriptor 1 tells."""
    tb = exc.__traceback__
    while tb is not None:
        frame = tb.tb_frame
        if frame.f_code.co_name == "echo" and "click" in frame.f_code.co_filename:
            stream = frame.f_locals.get("file")
            with contextlib.suppress(AttributeError, OSError, ValueError):
                if stream is not None and stream.fileno() == 1:
                    return True
        tb = tb.tb_next
    return False


def stdout_failure(exc: BaseException) -> str | None:
    """The one error line (without ``pitchroll: error:``) for an OS error in writing
    standard output (:func:`_from_stdout`), None for any other error. Used by
    :func:`handle_errors` and by the group for what click prints itself (``--help``,
    ``--version``)."""
    if not isinstance(exc, OSError) or exc.filename is not None or not _from_stdout(exc):
        return None
    import errno

    full = exc.errno in (errno.ENOSPC, getattr(errno, "EDQUOT", errno.ENOSPC))
    return (f"standard output: {exc.strerror or exc} (the text printed there is incomplete"
            + ("; redirect it to a disk with room)" if full else ")"))


def handle_errors(func: F) -> F:
    """Turn pitchroll's errors (ValueError subclasses) and OS errors into exit status 2."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        from pitchroll.base.files import guarding_inputs

        previous = warnings.showwarning
        warnings.showwarning = _show_warning
        odd = _odd_names(kwargs)
        try:
            with warnings.catch_warnings(), guarding_inputs():
                warnings.simplefilter("always")
                warnings.showwarning = _show_warning
                note_inputs(kwargs)
                try:
                    return func(*args, **kwargs)
                except Exception as exc:  # Ctrl-C inside a library (pydantic) that wraps it
                    if _interrupted(exc):
                        raise KeyboardInterrupt from None
                    raise
        except BrokenPipeError:
            quiet_broken_pipe()
        except (PitchrollError, OSError) as exc:  # the explorer says it the same way
            line = stdout_failure(exc)
            if line is not None:
                fail(line)
            fail(one_line(exc, odd) or type(exc).__name__)
        except MemoryError:
            fail("out of memory: the input is too large for this machine (see "
                 "pitchroll.base.limits for the sizes pitchroll accepts)")
        except RecursionError:
            fail("the input is nested too deeply to read (a recursive or hostile file)")
        except RuntimeError as exc:
            if not str(exc).startswith("NetCDF:"):  # netCDF4's errors, e.g. on a full disk
                raise
            fail(f"writing a NetCDF file failed ({exc}): is the disk full or the folder "
                 "not writable? The file was not written")
        except ValueError as exc:
            if "not JSON compliant" not in str(exc):  # json.dumps(..., allow_nan=False)
                raise
            fail("the result holds a value that is not a finite number (NaN or infinity); "
                 "its JSON was not written")
        except KeyboardInterrupt:
            click.echo("pitchroll: interrupted", err=True)
            sys.exit(130)
        finally:
            warnings.showwarning = previous

    return wrapper  # type: ignore[return-value]


#: Slowest and fastest speeds accepted [km/h] (:data:`pitchroll.base.limits.MIN_SPEED_KMH`, shared
#: with fleet files).
MIN_SPEED_KMH = limits.MIN_SPEED_KMH
MAX_SPEED_KMH = limits.MAX_SPEED_KMH


def speed_m_s(speed_kmh: str | float, option: str = "--speed") -> float:
    """Parse a speed in km/h and return it in m/s, refusing non-numbers and <= 0."""
    from pitchroll.base.errors import OptionError
    from pitchroll.base.numbers import parse_number

    value = parse_number(speed_kmh, option)
    problem = limits.speed_problem(value)
    if problem:
        raise OptionError(f"{option} {problem}, got {speed_kmh!r}")
    return value / 3.6


def emit_json(obj: Any) -> None:
    """Write one JSON object on stdout; a NaN or infinity anywhere in it is refused (one line,
    exit 2) rather than written as the invalid JSON tokens ``NaN``/``Infinity``."""
    from pitchroll.base.errors import OptionError

    try:
        text = json.dumps(obj, indent=None, allow_nan=False)
    except ValueError:
        raise OptionError(
            "the result holds a value that is not a finite number; nothing was printed"
        ) from None
    click.echo(text)


#: The one default contact spacing l of the bicycle (pitch) model [m], in every command
#: (``analyze``, ``report``, ``sweep``, ``damage``, ``batch``); equal to
#: :data:`pitchroll.outputs.report.DEFAULT_SPACING_M` (tests/test_consistency.py).
DEFAULT_SPACING_M = 5.0
#: The one default boundary rule (:data:`pitchroll.road.boundary.DEFAULT_BOUNDARY`).
DEFAULT_BOUNDARY = "closed"
BOUNDARY_CHOICE = click.Choice(["closed", "lead-in", "periodic"])
_BOUNDARY_HELP = (
    "closed: remove the grade, close the profile into a smooth loop, steady state; "
    "lead-in: remove the grade, start from equilibrium, discard the start-up; periodic: "
    "the paper's (the profile as one period, nothing removed)."
)
_SPACING_HELP = (
    "Contact spacing l of the bicycle (pitch) model [m]; refused for the other models, "
    f"where it cannot change the answer.  [default: {DEFAULT_SPACING_M:g}]"
)


def boundary_option(func: F) -> F:
    """``--boundary`` (closed, lead-in, periodic; default closed), the same in every command."""
    return click.option("--boundary", type=BOUNDARY_CHOICE, default=DEFAULT_BOUNDARY,
                        show_default=True, help=_BOUNDARY_HELP)(func)


def spacing_option(func: F) -> F:
    """``--spacing M`` [m]: the bicycle model's contact spacing (see :func:`resolve_spacing`)."""
    return click.option("--spacing", type=NUMBER, default=None, metavar="M",
                        help=_SPACING_HELP)(func)


def solver_option(*choices: str) -> Callable[[F], F]:
    """``--solver``: the solvers a command offers, with one help text for all of them."""
    texts = {
        "spectral": "spectral: exact, frequency domain (linear; lift-off is checked and said)",
        "time-domain": "time-domain: the independent linear check",
        "nonlinear": "nonlinear: tires that cannot pull (wheel lift-off), time domain, compiled",
        "linearised": "linearised: leaf friction and bump stops by statistical linearisation, "
                      "iterated with the spectral solve (fast, approximate; tires always touch)",
    }

    def decorate(func: F) -> F:
        return click.option(
            "--solver",
            type=click.Choice(list(choices)),
            default="spectral",
            show_default=True,
            help="; ".join(texts[c] for c in choices) + ".",
        )(func)

    return decorate


def quiet_option(func: F) -> F:
    """``-q/--quiet``: no progress bar (none is shown either when stderr is not a terminal)."""
    return click.option("--quiet", "-q", is_flag=True,
                        help="No progress bar or progress summary (no bar either when stderr "
                        "is not a terminal).")(func)


def cap_workers(ctx: click.Context, param: click.Parameter, value: int | None) -> int | None:
    """``--workers`` / ``--threads`` callback (every command that has them): more than the machine's
    cores is capped to them, with one warning line (more processes or threads than cores
    only add memory and switching)."""
    import os

    if value is None:
        return None
    cores = os.cpu_count() or 1
    option = param.opts[0] if param.opts else "--workers"
    if value > cores:
        click.echo(f"pitchroll: warning: {option} {value}: this machine has {cores} "
                   f"core{'s' if cores != 1 else ''}; using {cores}", err=True)
        return cores
    return value


def show_progress(quiet: bool) -> bool:
    """Whether to draw a progress bar: not with ``-q`` and only on a terminal (stderr)."""
    return not quiet and sys.stderr.isatty()


def progress_bars(quiet: bool) -> Any:
    """Within the block the library's progress bars are drawn when :func:`show_progress`
    says so (:func:`pitchroll.base.progress.shown`): every command that can take more
    than a couple of seconds runs its work inside it."""
    from pitchroll.base.progress import shown

    return shown(show_progress(quiet))


#: Options that cannot change the answer of a model: given explicitly, they are refused
#: (exit 2) with this reason, the same way in every command.
#: How an error names a model other than by its ``--model`` value.
MODEL_PHRASE = {"vehicle": "a whole vehicle"}
_ONE_SPRUNG_MASS = "a two-contact vehicle has one sprung mass, which carries the payload"
INAPPLICABLE: dict[str, dict[str, str]] = {
    "quarter": {
        "--beta": "the quarter car has one contact and no rotation, so beta cannot matter",
        "--distribution": "the payload distribution only sets beta, which the quarter car "
                          "does not have",
        "--spacing": "the spacing l is the bicycle model's only",
        "--payload-body": _ONE_SPRUNG_MASS,
    },
    "axle": {"--spacing": "the spacing l is the bicycle model's only (the axle's track "
                          "width does not enter the roll model)",
             "--payload-body": _ONE_SPRUNG_MASS},
    "bicycle": {"--payload-body": _ONE_SPRUNG_MASS},
    "vehicle": {
        **dict.fromkeys(("--alpha", "--beta", "--spacing"), "its geometry and inertias are in "
                        "the vehicle file (edit it, or use sweep --set)"),
        "--distribution": "its payload lies on one body (--payload-body), whose mass and "
                          "inertias scale",
    },
}


def refuse_inapplicable(model: str, **given: Any) -> None:
    """Refuse options given for a model they cannot affect (one line, exit 2).

    Parameters
    ----------
    model : str
    **given
        Option names without dashes (``beta``, ``spacing``, ``distribution``) and the
        value given; None means not given.
    """
    reasons = INAPPLICABLE.get(model, {})
    for name, value in given.items():
        option = "--" + name.replace("_", "-")
        if value is not None and option in reasons:
            to = MODEL_PHRASE.get(model, f"--model {model}")
            raise OptionError(f"{option} does not apply to {to}: {reasons[option]}")


def resolve_spacing(model: str, spacing_m: float | None) -> float | None:
    """The spacing l [m] the bicycle model uses (``--spacing`` or
    :data:`DEFAULT_SPACING_M`); None for the other models, which refuse ``--spacing``."""
    refuse_inapplicable(model, spacing=spacing_m)
    if model != "bicycle":
        return None
    value = DEFAULT_SPACING_M if spacing_m is None else float(spacing_m)
    problem = limits.spacing_problem(value)
    if problem:
        raise OptionError(f"--spacing {problem}, got {spacing_m!r}")
    return value


def _speed_spacing_boundary(func: F) -> F:
    """``--speed`` (km/h), ``--spacing`` (m) and ``--boundary``, as every model option
    set takes them."""
    func = boundary_option(func)
    func = spacing_option(func)
    return click.option(
        "--speed", "speed_kmh", required=True, metavar="KMH",
        help=f"Vehicle speed [km/h], {MIN_SPEED_KMH:g}-{MAX_SPEED_KMH:g}.",
    )(func)


def model_options(func: F) -> F:
    """``--model``, ``--speed`` (km/h), ``--spacing`` (m) and ``--boundary``, shared by the
    commands that analyze one vehicle at one speed."""
    func = _speed_spacing_boundary(func)
    return click.option(
        "--model", type=MODEL_CHOICE, required=True, help="axle (roll), bicycle (pitch), quarter."
    )(func)


#: ``--model`` of the commands that take whole vehicles too (``pitchroll.solvers.multibody``).
VEHICLE_MODEL_CHOICE = click.Choice(["axle", "bicycle", "quarter", "vehicle"])


def vehicle_model_options(func: F) -> F:
    """:func:`model_options` with ``--model vehicle`` (a whole vehicle) allowed and
    ``--model`` optional: left out, a whole-vehicle file or preset means ``vehicle``."""
    func = _speed_spacing_boundary(func)
    return click.option(
        "--model", type=VEHICLE_MODEL_CHOICE, default=None,
        help="axle (roll), bicycle (pitch), quarter, or vehicle (a whole vehicle: "
        "docs/vehicles.md).  [default: vehicle for a whole-vehicle file or preset; the "
        "others need it]",
    )(func)


def _remember_footprint(
    ctx: click.Context, param: click.Parameter, value: str | None
) -> None:
    if value is None:
        return
    from pitchroll.vehicles.tire import check_footprint

    try:
        ctx.meta["pitchroll.footprint"] = check_footprint(value)
    except PitchrollError as exc:
        raise click.BadParameter(str(exc).replace("--footprint ", "", 1)) from None


def vehicle_file_option(func: F) -> F:
    """``--vehicle`` (a TOML file or a preset name) and ``--footprint`` (the tire footprint
    of every contact, kept in the click context and applied by
    :func:`load_vehicle_for`, so every command that computes forces takes it
    the same way)."""
    func = click.option(
        "--footprint",
        default=None,
        expose_value=False,
        callback=_remember_footprint,
        metavar="M",
        help="Tire footprint length of every contact [m]: the road is seen through a moving "
        "average of this length, applied exactly in the wavenumber domain; 0 is the paper's "
        "point contact.  [default: the vehicle's tire_footprint, 0.25 m]",
    )(func)
    return click.option(
        "--vehicle",
        "vehicle_spec",
        default="seed-truck-axle",
        show_default=True,
        metavar="PRESET|FILE",
        help="A vehicle preset or a vehicle TOML file. `pitchroll vehicle list` lists the "
        "presets with what each is: the seed paper's axle seed-truck-axle, whole trucks such "
        "as the 5-axle tractor-semitrailer vbi2d-2a3-3d ...",
    )(func)


def vehicle_options(func: F) -> F:
    """``--vehicle`` (TOML file or preset), ``--alpha``, ``--beta`` overrides."""
    func = click.option(
        "--beta", type=NUMBER, default=None, metavar="B",
        help="Override beta = (r_G/l)^2 [-], >= 0.  [default: the vehicle's]"
    )(func)
    func = click.option(
        "--alpha", type=NUMBER, default=None, metavar="A",
        help="Override alpha, load position [-] in [0, 1].  [default: the vehicle's]"
    )(func)
    return vehicle_file_option(func)


def vehicle_model(spec: str, model: str | None, *, spacing: float | None = None,
                  **given: Any) -> tuple[str, float | None]:
    """The model `spec` is analysed with and the spacing l it uses, every option that cannot
    change the answer refused: one place for every command that takes ``--vehicle``.

    Parameters
    ----------
    spec : str
        ``--vehicle``: a file or preset of either kind.
    model : str or None
        ``--model``; left out, a whole vehicle means ``vehicle``.
    spacing : float or None
        ``--spacing`` [m].
    **given
        Other options and their values (``alpha``, ``beta``, ``distribution`` ...); None means
        not given.

    Returns
    -------
    (str, float or None)
        The model (``"vehicle"`` for a whole vehicle) and the bicycle model's spacing [m].
    """
    from pitchroll.vehicles.loading import resolve_model

    model = resolve_model(spec, model)
    refuse_inapplicable(model, **given)
    return model, resolve_spacing(model, spacing)


def load_vehicle_for(spec: str, model: str, *, alpha: float | None = None,
                     beta: float | None = None, spacing_m: float | None = None) -> Any:
    """The one vehicle description (:func:`pitchroll.vehicles.loading.load`) of ``--vehicle``
    for `model` (:func:`vehicle_model`), with ``--alpha``/``--beta`` and ``--footprint``."""
    from pitchroll.vehicles.loading import load

    ctx = click.get_current_context(silent=True)
    footprint = ctx.meta.get("pitchroll.footprint") if ctx is not None else None
    return load(spec, model=model, alpha=alpha, beta=beta, spacing_m=spacing_m,
                footprint_m=footprint)


def sweep_vehicle_for(spec: str, model: str) -> Any:
    """The vehicle of ``--vehicle`` with ``--footprint`` as a sweep takes it
    (:func:`pitchroll.vehicles.loading.load_for_sweep`)."""
    from pitchroll.vehicles.loading import load_for_sweep

    ctx = click.get_current_context(silent=True)
    footprint = ctx.meta.get("pitchroll.footprint") if ctx is not None else None
    return load_for_sweep(spec, model, footprint)


def echo_bodies(result: Any) -> None:
    """Print each body's rms motions (``result.extras["bodies"]``, the spectral solver's body
    outputs), one line per body."""
    for body in result.extras.get("bodies", []):
        parts = [f"bounce {1e3 * body['bounce_rms_m']:.3g} mm"]
        if body["pitch_rms_rad"] is not None:
            parts.append(f"pitch {1e3 * body['pitch_rms_rad']:.3g} mrad")
        if body["roll_rms_rad"] is not None:
            parts.append(f"roll {1e3 * body['roll_rms_rad']:.3g} mrad")
        parts.append(f"vertical acceleration {body['acceleration_rms_m_s2']:.3g} m/s^2")
        click.echo(f"body {body['name']} (rms): " + ", ".join(parts))


SPIKE_CHOICES = ("warn", "remove", "keep")
DEFAULT_SPIKE_RULE = DEFAULT_SPIKES
#: The CLI's spike detector: :data:`pitchroll.road.profile.GLITCH_DETECTOR`.
SPIKE_DETECTOR: dict[str, Any] = dict(GLITCH_DETECTOR)


def _remember_spikes(ctx: click.Context, param: click.Parameter, value: str) -> str:
    """Keep ``--spikes`` exactly as asked; commands read it back through
    :func:`profile_reading` only, so what they apply and record is the rule asked for
    (tests/test_spike_record.py)."""
    ctx.meta["pitchroll.spikes"] = value
    return value


def _remember_offsets(ctx: click.Context, param: click.Parameter, value: str | None) -> None:
    if value is None:
        return
    try:
        left, right = (parse_number(v, "--crg-offsets") for v in value.split(","))
    except ValueError:
        raise click.BadParameter(
            f"expected LEFT,RIGHT lateral offsets in m, e.g. 0.9,-0.9; got {value!r}"
        ) from None
    ctx.meta["pitchroll.crg_offsets"] = (left, right)


def _refuse_envelope(
    ctx: click.Context, param: click.Parameter, value: str | None
) -> None:
    if value is None:
        return
    raise click.BadParameter(
        "was replaced by --footprint M (the tire footprint, applied exactly in the "
        "wavenumber domain by every solver, 0.25 m by default)"
    )


def _remember_window(ctx: click.Context, param: click.Parameter, value: str | None) -> None:
    if value is None:
        return
    try:
        number = parse_number(value, f"--{param.name}")
    except ValueError:
        number = math.nan
    if not math.isfinite(number):
        raise click.BadParameter(f"expected a chainage in m, got {value!r}")
    ctx.meta[f"pitchroll.{param.name}"] = number
    start, end = ctx.meta.get("pitchroll.start"), ctx.meta.get("pitchroll.end")
    if start is not None and end is not None and not start < end:  # wrong for every file
        raise click.BadParameter(f"--end {end:g} m must lie after --start {start:g} m (an "
                                 "empty window, for every file)")


def profile_options(func: F) -> F:
    """``--units`` for text profiles, ``--crg-offsets`` for OpenCRG surfaces, ``--spikes``
    (what to do with isolated spikes) and ``--start/--end`` (the chainage window);
    ``--envelope`` is refused with a pointer to ``--footprint``.

    All but ``--units`` are kept in the click context (not passed to the command):
    :func:`read_profile_file` gives them to :func:`pitchroll.road.io.read_conditioned` for
    every profile the command reads.
    """
    for name, what in (("end", "End"), ("start", "Start")):
        func = click.option(
            f"--{name}", name, default=None, expose_value=False, callback=_remember_window,
            metavar="M",
            help=f"{what} of the chainage window analysed [m]; flat constant ends are kept "
            f"unless this leaves them out.  [default: the record's {name}]",
        )(func)
    func = click.option(
        "--envelope",
        default=None,
        expose_value=False,
        callback=_refuse_envelope,
        hidden=True,
    )(func)
    func = click.option(
        "--crg-offsets",
        default=None,
        expose_value=False,
        callback=_remember_offsets,
        metavar="LEFT,RIGHT",
        help="Lateral positions v [m] of the wheel tracks taken from an OpenCRG surface.  "
        "[default: 0.9,-0.9]",
    )(func)
    func = click.option(
        "--spikes",
        type=click.Choice(SPIKE_CHOICES),
        default=DEFAULT_SPIKES,
        show_default=True,
        expose_value=False,
        callback=_remember_spikes,
        help="Profiler glitches (runs of 1-2 samples out of line with both neighbours, "
        ">= 3 mm and 6x sharper than anything within 32 samples): warn and keep them, "
        "remove them (interpolated, recorded in the result), or keep them silently.",
    )(func)
    func = click.option(
        "--units",
        default=None,
        metavar="UNIT",
        help="Elevation units of a text profile (m, mm, cm, um, in, ft).  [default: a "
        "header's _mm, _cm ... suffix, else m]",
    )(func)
    return func


def profile_reading(ctx: click.Context | None = None) -> dict[str, Any]:
    """The reading options the user gave, as :func:`pitchroll.road.io.read_conditioned`'s
    keywords (``crg_offsets_m``, ``spikes``, ``start_m``, ``end_m``)."""
    if ctx is None:
        ctx = click.get_current_context(silent=True)
    meta = ctx.meta if ctx is not None else {}
    return {
        "crg_offsets_m": meta.get("pitchroll.crg_offsets"),
        "spikes": meta.get("pitchroll.spikes", DEFAULT_SPIKES),
        "start_m": meta.get("pitchroll.start"),
        "end_m": meta.get("pitchroll.end"),
    }


def read_profile_file(path: str, units: str | None = None) -> Any:
    """Read a profile with the options the user gave (``--units``, and from the context
    ``--crg-offsets``, ``--spikes``, ``--start/--end``):
    :func:`pitchroll.road.io.read_conditioned`. Its warnings (a bridged gap, spikes) are
    said once the window is known to lie on the record (:func:`held_warnings`): a refused
    window is one error line in every command."""
    from pitchroll.road.io import read_conditioned

    with held_warnings():
        return read_conditioned(path, units=units, **profile_reading())


def read_profile_files(paths: Any, units: str | None = None
                       ) -> tuple[list[Any], list[list[str]]]:
    """Every profile of `paths` read (:func:`read_profile_file`) before any of their
    warnings is said (a window that misses a later one is one error line), and what
    reading each said (its warnings' lines, for a summary)."""
    roads: list[Any] = []
    said: list[list[str]] = []
    with held_warnings():
        for p in paths:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                roads.append(read_profile_file(p, units))
            for w in caught:
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
            said.append([str(w.message) for w in caught])
    return roads, said


def say_interrupted(summary: Any, outdir: str, unit: str = "files") -> None:
    """The one line after Ctrl-C in a batch, from the running summary (None: nothing was
    finished): whether everything was written (then there is nothing to resume), whether only
    the tables are left to write, or how much is kept; exit status 130."""
    if summary is None or summary.n_done == 0:
        text = f"interrupted before any {unit[:-1]} was finished; rerun the same command to start"
    elif summary.n_done >= summary.n_todo and summary.consolidated:
        text = (f"interrupted after all {summary.n_done} {unit} were analysed and written: "
                f"{outdir} is complete, nothing is left to resume")
    elif summary.n_done >= summary.n_todo:
        text = (f"interrupted while writing the tables: all {summary.n_done} {unit} are "
                f"analysed and kept in {outdir}/parts; rerun the same command to write the "
                "tables (nothing is analysed again)")
    else:
        text = (f"interrupted after {summary.n_done} of {summary.n_todo} {unit}, kept in "
                f"{outdir}; rerun the same command to resume with the other "
                f"{summary.n_todo - summary.n_done}")
    click.echo(f"pitchroll: {text}", err=True)
    sys.exit(130)


def say_failed(summary: Any, unit: str = "profiles", *, created: bool = False) -> None:
    """A usage error (exit status 2) when every file of a batch folder failed (a window off
    every record, a vehicle that fits no road), naming the first failure: not a silent exit
    status 0 under --quiet. Some failed: the summary line says how many. A folder this run
    created (`created`) holds nothing but those errors and is removed, as for any other
    bad input; an earlier folder stays, its errors.csv the record (--retry-errors)."""
    if not summary.n_errors or summary.n_results:
        return
    import csv
    import os
    import shutil

    from pitchroll.base.errors import OptionError
    from pitchroll.base.files import quoted

    first = ""
    try:
        with open(os.path.join(summary.outdir, "errors.csv"), newline="",
                  encoding="utf-8") as fh:
            row = next(csv.DictReader(fh), None)
            first = " ".join(str((row or {}).get("error", "")).split())
    except (OSError, UnicodeError, csv.Error):
        pass
    if created:
        shutil.rmtree(summary.outdir, ignore_errors=True)
    raise OptionError(f"{quoted(summary.outdir)}: every one of the {summary.n_errors} {unit} "
                      "failed" + (f", the first: {first}" if first else "")
                      + ("; nothing was kept" if created else "; errors.csv lists why"))


def say_report_notes(notes: list[str], where: str) -> None:
    """One warning line for the warnings a report or the demo put into its notes."""
    if notes:
        from pitchroll.base.warn import emit

        emit(f"{len(notes)} warning(s) (spikes, flat ends, lift-off, bandwidth ...) are in "
             f"the notes of {where}, under Conditioning")
