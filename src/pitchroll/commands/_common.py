"""What every command shares: error handling (exit 2), warnings to stderr, common options."""

from __future__ import annotations

import functools
import json
import math
import sys
import warnings
from collections.abc import Callable
from typing import Any, TypeVar

import click

from pitchroll.errors import PitchrollError
from pitchroll.profile import GLITCH_DETECTOR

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
    click.echo(f"pitchroll: warning: {message}", err=True)


def handle_errors(func: F) -> F:
    """Turn pitchroll's errors (ValueError subclasses) and OS errors into exit status 2."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        previous = warnings.showwarning
        warnings.showwarning = _show_warning
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("always")
                warnings.showwarning = _show_warning
                return func(*args, **kwargs)
        except PitchrollError as exc:
            fail(str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
        except OSError as exc:
            where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
            fail(f"{where}{exc.strerror or exc}")
        except KeyboardInterrupt:
            click.echo("pitchroll: interrupted", err=True)
            sys.exit(130)
        finally:
            warnings.showwarning = previous

    return wrapper  # type: ignore[return-value]


def speed_m_s(speed_kmh: str | float, option: str = "--speed") -> float:
    """Parse a speed in km/h and return it in m/s, refusing non-numbers and <= 0."""
    from pitchroll.errors import OptionError

    try:
        value = float(speed_kmh)
    except (TypeError, ValueError):
        raise OptionError(f"{option} must be a number of km/h > 0, got {speed_kmh!r}") from None
    if not math.isfinite(value) or value <= 0 or value > 1000:
        raise OptionError(f"{option} must be a number of km/h in (0, 1000], got {speed_kmh!r}")
    return value / 3.6


def emit_json(obj: Any) -> None:
    """Write one JSON object on stdout."""
    click.echo(json.dumps(obj, indent=None, allow_nan=False))


def model_options(func: F) -> F:
    """``--model``, ``--speed`` (km/h), ``--spacing`` (m) and ``--boundary``, shared by the
    commands that analyze one vehicle at one speed."""
    func = click.option(
        "--boundary",
        type=click.Choice(["closed", "lead-in", "periodic"]),
        default="closed",
        show_default=True,
        help="closed: remove the grade, close the profile into a smooth loop, steady state; "
        "lead-in: remove the grade, start from equilibrium, discard the start-up; periodic: "
        "the paper's (the profile as one period, nothing removed).",
    )(func)
    func = click.option(
        "--spacing", type=float, default=None, help="Contact spacing l [m] (bicycle model)."
    )(func)
    func = click.option(
        "--speed", "speed_kmh", required=True, help="Vehicle speed [km/h], > 0."
    )(func)
    return click.option(
        "--model", type=MODEL_CHOICE, required=True, help="axle (roll), bicycle (pitch), quarter."
    )(func)


def _remember_footprint(
    ctx: click.Context, param: click.Parameter, value: str | None
) -> None:
    if value is None:
        return
    from pitchroll.tire import check_footprint

    try:
        ctx.meta["pitchroll.footprint"] = check_footprint(value)
    except PitchrollError as exc:
        raise click.BadParameter(str(exc).replace("--footprint ", "", 1)) from None


def vehicle_file_option(func: F) -> F:
    """``--vehicle`` (a TOML file or a preset name) and ``--footprint`` (the tire footprint
    of every contact, kept in the click context and applied by
    :func:`load_vehicle_with_overrides`, so every command that computes forces takes it
    the same way)."""
    func = click.option(
        "--footprint",
        default=None,
        expose_value=False,
        callback=_remember_footprint,
        metavar="M",
        help="Tire footprint length of every contact [m]: the road is seen through a moving "
        "average of this length, applied exactly in the wavenumber domain; 0 is the paper's "
        "point contact [default: the vehicle's tire_footprint, 0.25 m].",
    )(func)
    return click.option(
        "--vehicle",
        "vehicle_spec",
        default="seed-truck-axle",
        show_default=True,
        help="Vehicle TOML file or preset name (seed-truck-axle, iri-golden-car).",
    )(func)


def vehicle_options(func: F) -> F:
    """``--vehicle`` (TOML file or preset), ``--alpha``, ``--beta`` overrides."""
    func = click.option(
        "--beta", type=float, default=None, help="Override beta = (r_G/l)^2 [-], >= 0."
    )(func)
    func = click.option(
        "--alpha", type=float, default=None, help="Override alpha, load position [-] in [0, 1]."
    )(func)
    return vehicle_file_option(func)


def load_vehicle_with_overrides(
    spec: str, alpha: float | None = None, beta: float | None = None
) -> Any:
    """The vehicle of `spec` with ``--alpha``/``--beta`` and ``--footprint`` applied
    (validated)."""
    from pitchroll.vehicle import load_vehicle

    vehicle = load_vehicle(spec)
    ctx = click.get_current_context(silent=True)
    footprint = ctx.meta.get("pitchroll.footprint") if ctx is not None else None
    if footprint is not None:
        vehicle = vehicle.with_values(tire_footprint=(footprint, footprint))
    changes: dict[str, float] = {}
    if alpha is not None:
        changes["alpha"] = alpha
    if beta is not None:
        changes["beta"] = beta
    if changes:
        from pitchroll.errors import OptionError, VehicleError

        try:
            vehicle = vehicle.with_values(**changes)
        except VehicleError as exc:
            # name the option, not the field
            text = str(exc)
            for key in changes:
                text = text.replace(f"field '{key}'", f"option --{key}")
            raise OptionError(text.replace("vehicle: ", "", 1)) from None
    return vehicle


SPIKE_CHOICES = ("warn", "remove", "keep")
#: The CLI's spike detector: :data:`pitchroll.profile.GLITCH_DETECTOR`.
SPIKE_DETECTOR: dict[str, Any] = dict(GLITCH_DETECTOR)

def _remember_spikes(ctx: click.Context, param: click.Parameter, value: str) -> str:
    ctx.meta["pitchroll.spikes"] = value
    return value


def _remember_offsets(ctx: click.Context, param: click.Parameter, value: str | None) -> None:
    if value is None:
        return
    try:
        left, right = (float(v) for v in value.split(","))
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


def profile_options(func: F) -> F:
    """``--units`` for text profiles, ``--crg-offsets`` for OpenCRG surfaces and ``--spikes``
    (what to do with isolated spikes); ``--envelope`` is refused with a pointer to
    ``--footprint``.

    All but ``--units`` are kept in the click context (not passed to the command):
    :func:`read_profile_file` applies them, in that order, to every profile the command
    reads.
    """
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
        help="Lateral positions v [m] of the wheel tracks taken from an OpenCRG surface "
        "[default: 0.9,-0.9].",
    )(func)
    func = click.option(
        "--spikes",
        type=click.Choice(SPIKE_CHOICES),
        default="warn",
        show_default=True,
        expose_value=False,
        callback=_remember_spikes,
        help="Isolated one-sample spikes of 10 mm and 10 robust sigma or more (profiler "
        "glitches): warn and keep them, remove them (interpolated, recorded in the "
        "result), or keep them silently.",
    )(func)
    func = click.option(
        "--units",
        default=None,
        help="Elevation units of a text profile (m, mm, cm, um, in, ft) [default: m or header].",
    )(func)
    return func


def read_profile_file(path: str, units: str | None = None) -> Any:
    """Read a profile with the options the user gave (``--units``, and from the context
    ``--crg-offsets``, ``--spikes``, ``--envelope``): :func:`pitchroll.io.read_conditioned`."""
    from pitchroll.io import read_conditioned

    ctx = click.get_current_context(silent=True)
    meta = ctx.meta if ctx is not None else {}
    return read_conditioned(
        path,
        units=units,
        crg_offsets_m=meta.get("pitchroll.crg_offsets"),
        spikes=meta.get("pitchroll.spikes", "warn"),
    )
