"""``pitchroll wim``: the dynamic-load part of a weigh-in-motion scale's error, and where on
the road a scale would be best placed."""

from __future__ import annotations

import click

from pitchroll.base.numbers import NUMBER
from pitchroll.cli._common import (
    emit_json,
    handle_errors,
    held_warnings,
    profile_options,
    progress_bars,
    quiet_option,
    read_profile_file,
)
from pitchroll.cli.fleet import fleet_file_option, fleet_for, fleet_options, footprint_from_context


@click.command("wim")
@click.argument("profile", type=click.Path(dir_okay=True))
@click.option("--at", "at_m", type=NUMBER, default=None, metavar="M",
              help="Chainage X of the scale [m]; the best place is sought within X +- "
              "--half-width.  [default: none: the whole road is scanned and the scale "
              "assessed at its best place]")
@fleet_file_option
@click.option("--half-width", "half_width_m", type=NUMBER, default="100", show_default=True,
              metavar="M", help="With --at: search X +- this distance for the best place [m] "
              "(clipped, and said, at the road's ends).")
@click.option("--out", "out_path", default=None, type=click.Path(dir_okay=False),
              metavar="FILE.csv",
              help="Write the stretch (x_m, GVW error mean, std and rms, axle ratio std, the rms "
              "over each site) to CSV.")
@click.option("--plot", "plot_path", default=None, type=click.Path(dir_okay=False),
              metavar="FILE.png",
              help="Write the GVW error along the stretch to this PNG file.")
@fleet_options
@click.option("--json", "as_json", is_flag=True, help="One JSON object on stdout.")
@quiet_option
@profile_options
@handle_errors
def command(profile: str, at_m: float | None, fleet_path: str | None, half_width_m: float,
            out_path: str | None, plot_path: str | None, boundary: str,
            workers: int | None, as_json: bool, quiet: bool, units: str | None) -> None:
    """Axle-load ratio, gross-weight and axle-group (tandem, tridem) error of a WIM scale on
    PROFILE over a fleet: mean, standard deviation and 95 % interval per vehicle type and for
    the fleet, at X (--at) or, without --at, at the best place of the whole road.

    A place is judged by the rms gross-weight error over the length a scale and its approach
    occupy: 50 m before to 25 m after the scale, the site length of the COST 323 European
    WIM specification. Predicts the dynamic-load part of the WIM error only.
    """
    from pitchroll.base.errors import OptionError
    from pitchroll.outputs.wim_stretch import write_plot, write_stretch
    from pitchroll.pavement import wim
    from pitchroll.pavement.fleet.cases import run_fleet

    if out_path is not None and not out_path.lower().endswith(".csv"):
        raise OptionError(f"option --out: {out_path} must be a .csv file name")
    if plot_path is not None and not plot_path.lower().endswith(".png"):
        raise OptionError(f"option --plot: {plot_path} must be a .png file name")
    ctx = click.get_current_context()
    from click.core import ParameterSource

    if at_m is None and ctx.get_parameter_source("half_width_m") == ParameterSource.COMMANDLINE:
        raise OptionError("--half-width applies with --at only: without --at the whole road "
                          "is scanned")
    from pitchroll.base.files import check_outputs  # an output onto an input: refused first

    wim.check_half_width(half_width_m)  # the options first, before any work
    road = read_profile_file(profile, units)
    x_end = road.x0_m + road.dx_m * (road.n_samples - 1)
    if at_m is not None and not road.x0_m <= at_m <= x_end:  # off the record: no solve needed
        raise OptionError(f"--at {at_m!r} m lies outside the road ({road.x0_m:g}-{x_end:g} m)")
    fleet = fleet_for(fleet_path, [road])
    # an output onto an input (the profile, the fleet, its vehicles): refused before solving
    check_outputs([("--out", out_path), ("--plot", plot_path)], [profile, fleet_path or profile])
    # the fleet's warnings (lift-off) held until --at is known to lie where every vehicle
    # runs: a refused --at is one line
    with held_warnings():
        with progress_bars(quiet):
            run = run_fleet(road, fleet, boundary=boundary,
                            footprint_m=footprint_from_context(), workers=workers)
        assessment = wim.wim_assessment(run, at_m, half_width_m)
    if assessment.clipped:
        from pitchroll.base.warn import emit

        emit(assessment.clipped)
    if out_path is not None:
        write_stretch(assessment, out_path)
    if plot_path is not None:
        write_plot(assessment, plot_path)
    if as_json:
        emit_json({**assessment.to_dict(), "fleet": fleet.to_dict(),
                   "warnings": list(run.warnings)})
    else:
        click.echo(assessment.table())
