"""``pitchroll report``: an HTML report (figures, tables, CSVs) of one or more profiles."""

from __future__ import annotations

import click

from pitchroll.commands._common import (
    handle_errors,
    load_vehicle_with_overrides,
    profile_options,
    speed_m_s,
    vehicle_file_option,
)


@click.command("report")
@click.argument("profiles", nargs=-1, required=True, type=click.Path())
@vehicle_file_option
@click.option("--out", "out_dir", required=True, type=click.Path(),
              help="Report folder (created; an earlier report there is replaced).")
@click.option("--speed", "speed_kmh", default="80", show_default=True, help="Speed [km/h].")
@click.option("--spacing", "spacing_m", type=float, default=None,
              help="Contact spacing l of the bicycle model [m] [default: 5].")
@click.option("--boundary", type=click.Choice(["auto", "closed", "lead-in", "periodic"]),
              default="auto", show_default=True,
              help="auto: the default boundary (closed), for roads of any length.")
@profile_options
@handle_errors
def command(
    profiles: tuple[str, ...],
    vehicle_spec: str,
    out_dir: str,
    speed_kmh: str,
    spacing_m: float | None,
    boundary: str,
    units: str | None,
) -> None:
    """Write an HTML report of PROFILE...: IRI, PSR, ISO 8608 class, DLC and std(dF/dt)."""
    from pitchroll.report import DEFAULT_SPACING_M, write_report

    speed = speed_m_s(speed_kmh)
    vehicle = load_vehicle_with_overrides(vehicle_spec)
    meta = click.get_current_context().meta
    page = write_report(
        list(profiles), vehicle, out_dir, speed,
        spacing_m=DEFAULT_SPACING_M if spacing_m is None else spacing_m,
        boundary=boundary,  # type: ignore[arg-type]
        units=units,
        spikes=meta.get("pitchroll.spikes", "warn"),
        crg_offsets_m=meta.get("pitchroll.crg_offsets"),
    )
    click.echo(f"wrote {page}")
