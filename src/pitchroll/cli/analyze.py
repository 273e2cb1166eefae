"""``pitchroll analyze``: dynamic forces of one vehicle on one profile."""

from __future__ import annotations

import click

from pitchroll.base.files import quoted
from pitchroll.base.numbers import NUMBER
from pitchroll.cli._common import (
    echo_bodies,
    emit_json,
    handle_errors,
    held_warnings,
    load_vehicle_for,
    profile_options,
    progress_bars,
    quiet_option,
    read_profile_file,
    solver_option,
    speed_m_s,
    vehicle_model,
    vehicle_model_options,
    vehicle_options,
)


@click.command("analyze")
@click.argument("profile", type=click.Path(dir_okay=True))
@vehicle_options
@vehicle_model_options
@click.option("--lead-in", "lead_in_m", type=NUMBER, default=None, metavar="M",
              help="Lead-in excluded with --boundary lead-in [m].  [default: the distance "
              "in which the slowest mode decays to 1 %, plus the spacing]")
@solver_option("spectral", "time-domain", "nonlinear", "linearised")
@click.option("--json", "as_json", is_flag=True, help="One JSON object on stdout.")
@click.option(
    "--histories",
    "histories_path",
    type=click.Path(dir_okay=False),
    default=None,
    metavar="FILE.csv",
    help="Write the force histories to this CSV file.",
)
@click.option(
    "--plot", "plot_path", type=click.Path(dir_okay=False), default=None, metavar="FILE.png",
    help="Write a figure: each contact's load along the road and the spectrum of its "
    "dynamic force, one row per axle.",
)
@quiet_option
@profile_options
@handle_errors
def command(
    profile: str,
    vehicle_spec: str,
    alpha: float | None,
    beta: float | None,
    model: str | None,
    speed_kmh: str,
    spacing: float | None,
    boundary: str,
    lead_in_m: float | None,
    solver: str,
    as_json: bool,
    histories_path: str | None,
    plot_path: str | None,
    quiet: bool,
    units: str | None,
) -> None:
    """Dynamic tire forces, DLC and std(dF/dt) of a vehicle on PROFILE."""
    speed = speed_m_s(speed_kmh)
    model, spacing_m = vehicle_model(vehicle_spec, model, spacing=spacing, beta=beta,
                                     alpha=alpha)
    from pitchroll.base.files import check_outputs

    if plot_path is not None and not plot_path.lower().endswith(".png"):
        from pitchroll.base.errors import OptionError

        raise OptionError(f"--plot {plot_path}: the figure must be a .png file")
    check_outputs([("--histories", histories_path), ("--plot", plot_path)], inputs=[profile])
    vehicle = load_vehicle_for(vehicle_spec, model, alpha=alpha, beta=beta, spacing_m=spacing_m)
    from pitchroll.solvers.solve import analyze

    # the reading's warnings (a bridged gap) held until the solve has taken the profile: a
    # vehicle that does not fit it (one track for the roll model, too short) is one line
    with held_warnings(), progress_bars(quiet):  # the nonlinear solver's loops
        road = read_profile_file(profile, units)
        result = analyze(road, vehicle, speed, solver=solver, boundary=boundary,
                         lead_in_m=lead_in_m,
                         histories=histories_path is not None or plot_path is not None,
                         body_outputs=True)
    if plot_path is not None:  # drawn before anything is written: a failure writes nothing
        from pitchroll.outputs.analysis_figure import analysis_figure

        figure = analysis_figure(result)
    if histories_path is not None:
        from pitchroll.outputs.export import write_histories_csv

        write_histories_csv(result, histories_path)
    if plot_path is not None:
        from pitchroll.outputs.plots import save_figure

        save_figure(figure, plot_path, dpi=110)
        click.echo(f"wrote {quoted(plot_path)}", err=True)
    if as_json:
        emit_json(result.to_dict())
        return
    click.echo(result.table())
    echo_bodies(result)
