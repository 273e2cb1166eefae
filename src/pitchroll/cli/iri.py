"""``pitchroll iri``: International Roughness Index (ASTM E1926) of a profile, per segment."""

from __future__ import annotations

import math

import click

from pitchroll.base.files import quoted
from pitchroll.cli._common import (
    emit_json,
    fail,
    handle_errors,
    held_warnings,
    profile_options,
    read_profile_file,
)


def parse_number(value: str | None, option: str, *, positive: bool = False) -> float | None:
    """A finite number given to `option`, or exit 2 with one line saying what is allowed."""
    if value is None:
        return None
    allowed = "a number > 0" if positive else "a number"
    from pitchroll.base.errors import OptionError
    from pitchroll.base.numbers import parse_number

    try:
        number = parse_number(value, option)
    except OptionError:
        number = math.nan
    if not math.isfinite(number) or (positive and number <= 0):
        fail(f"{option}: got {value!r}; allowed: {allowed}")
    return number


@click.command("iri")
@click.argument("profile")
@click.option(
    "--segment",
    "segment",
    default=None,
    metavar="M",
    help="Segment length [m], >= the spacing. "
    "What is left after the last complete segment is reported as a partial one.  "
    "[default: the whole profile as one segment]",
)
@click.option(
    "--ltpp", is_flag=True, help="LTPP convention: 300 mm moving average instead of 250 mm."
)
@click.option("--json", "as_json", is_flag=True, help="One JSON object on stdout.")
@profile_options
@handle_errors
def command(
    profile: str,
    segment: str | None,
    ltpp: bool,
    as_json: bool,
    units: str | None,
) -> None:
    """IRI [m/km] of every track of PROFILE in consecutive segments (golden car, 80 km/h).

    The last, shorter segment (what is left after the last complete one) is listed,
    marked partial, and left out of the mean. The first segment starts at --start (the
    chainage window every command takes), by default at the record's start.
    """
    segment_m = parse_number(segment, "--segment", positive=True)
    from pitchroll.road.iri import iri

    with held_warnings():  # the reading's warnings (spikes) only if --segment fits the road
        road = read_profile_file(profile, units)
        if segment_m is not None and segment_m < road.dx_m * (1 - 1e-9):
            fail(
                f"--segment: got {segment!r} m, shorter than the spacing {road.dx_m:g} m of "
                f"{quoted(profile)}; allowed: >= {road.dx_m:g} m"
            )
        result = iri(road, segment_m, convention="ltpp" if ltpp else "astm")
    if as_json:
        emit_json(result.as_dict())
        return
    from pitchroll.base.names import QUANTITIES

    names = list(result.track_names)
    two = len(names) == 2
    # the glossary's headers, as every table: label and unit in brackets
    head = f"{QUANTITIES['start_m'].header:>10} {QUANTITIES['end_m'].header:>10} " + " ".join(
        f"{'IRI ' + n[:12] + ' [m/km]':>20}" for n in names
    )
    if two:
        head += f" {QUANTITIES['mri'].header:>14}"
    click.echo(head)
    for j in range(result.start_m.size):
        row = f"{result.start_m[j]:10.2f} {result.end_m[j]:10.2f} "
        row += " ".join(f"{v:20.4f}" for v in result.iri_m_per_km[:, j])
        if two:
            row += f" {result.mri_m_per_km[j]:14.4f}"
        if result.partial[j]:
            row += f"  partial ({result.length_m[j]:.4g} m, not in the mean)"
        click.echo(row)
    tail = f"{'mean':>21} " + " ".join(f"{v:20.4f}" for v in result.mean_m_per_km)
    if two:
        tail += f" {result.mean_mri_m_per_km:14.4f}"
    if result.partial.any():
        tail += "  (complete segments)"
    click.echo(tail)
