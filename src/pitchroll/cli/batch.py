"""``pitchroll batch``: many profiles on Dask workers, results written as they complete."""

from __future__ import annotations

from typing import Any

import click

from pitchroll.base.files import quoted
from pitchroll.base.numbers import NUMBER, Count
from pitchroll.cli._common import (
    cap_workers,
    handle_errors,
    load_vehicle_for,
    profile_options,
    profile_reading,
    progress_bars,
    quiet_option,
    say_failed,
    say_interrupted,
    show_progress,
    solver_option,
    speed_m_s,
    vehicle_file_option,
    vehicle_model,
    vehicle_model_options,
)


@click.command("batch")
@click.argument("inputs", nargs=-1, required=True)
@vehicle_file_option
@vehicle_model_options
@click.option(
    "--out", "outdir", required=True, metavar="DIR",
    help="Output folder: results.csv/.parquet, errors.csv, run.json, parts/ (resumable).",
)
@click.option(
    "--workers", type=Count(1), default=None, metavar="N", callback=cap_workers,
    help="Worker processes (Dask) of the embedded cluster, >= 1; given, the cluster starts "
    "whatever the number of files.  [default: the machine's cores; at most 100 files "
    "(4 fleet sections) run in this process]",
)
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="Use a running Dask scheduler (tcp://host:port).")
@click.option(
    "--timeout", "timeout_s", default="10", show_default=True, metavar="S",
    help="Seconds to wait for --scheduler to answer and to have workers, and for a lost "
    "scheduler or workers to come back before giving up [s].",
)
@click.option(
    "--files-per-task", type=Count(1), default=None, metavar="N",
    help="Profiles per task, >= 1.  [default: sized from the files and the workers, "
    "at most 25, so that the bar moves; 1 with --fleet]",
)
@click.option("--retry-errors", is_flag=True, help="Analyse again files that failed before.")
@click.option(
    "--fleet", "fleet_path", default=None, type=click.Path(dir_okay=False), metavar="FILE.toml",
    help="A fleet TOML file instead of one vehicle: per section the fleet summary (fleet.csv) "
    "and the worst stretches of all sections ranked (worst_stretches.csv); docs/fleets.md.",
)
@click.option("--exponent", type=NUMBER, default=None, metavar="N",
              help="With --fleet: damage exponent n of the aggregate force [-], in (0, 20].  "
                   "[default: 4]")
@click.option("--maps/--no-maps", default=None,
              help="With --fleet: write each section's force and damage map into "
                   "OUT/maps/ (about 6.5 MB a km at 5 cm); --no-maps keeps the tables and "
                   "their hot spots only.  [default: --maps]")
@click.option("--structure", "structure_spec", default=None, metavar="FILE.toml|PRESET",
              help="With --fleet: a pavement structure TOML file or preset (thin, medium, "
              "thick): each section's shortest life in fleet.csv and the shortest-lived "
              "stretches of all sections ranked (shortest_stretches.csv), as `pitchroll "
              "life` computes them; the fleet counts passages per day.")
# pitchroll.runs.batch.parameters.BATCH_SOLVERS (not imported: --help loads no numerics)
@solver_option("spectral", "nonlinear", "linearised")
@quiet_option
@profile_options
@handle_errors
def command(
    inputs: tuple[str, ...],
    vehicle_spec: str,
    model: str | None,
    speed_kmh: str | None,
    spacing: float | None,
    boundary: str,
    outdir: str,
    workers: int | None,
    scheduler: str | None,
    timeout_s: str,
    files_per_task: int | None,
    retry_errors: bool,
    fleet_path: str | None,
    exponent: float | None,
    maps: bool | None,
    structure_spec: str | None,
    solver: str,
    quiet: bool,
    units: str | None,
) -> None:
    """Analyse every profile in INPUTS (files, folders, glob patterns) into --out.

    Rerunning into the same --out skips the profiles already done. For large runs
    read results.parquet. A whole vehicle (--model vehicle, or a whole-vehicle file or
    preset) gives one row per wheel (axle 1 left, ...). With --fleet FLEET.toml (no
    --vehicle, --model, --speed) each section gets what `pitchroll fleet` computes, one row
    of fleet.csv, and worst_stretches.csv ranks the hot spots of all sections; --structure
    adds each section's shortest life (what `pitchroll life` computes) and
    shortest_stretches.csv, the network's shortest-lived stretches ranked.
    """
    from pitchroll.runs.batch import cluster, parameters, runner

    if fleet_path is not None:  # a fleet over the sections (runner.run_fleet_batch)
        from pitchroll.cli import fleet_batch

        fleet_batch.run(click.get_current_context(), inputs, fleet_path, outdir,
                        exponent=exponent, boundary=boundary, units=units, workers=workers,
                        scheduler=scheduler, timeout_s=cluster.check_timeout(timeout_s),
                        files_per_task=files_per_task, retry_errors=retry_errors, quiet=quiet,
                        maps=True if maps is None else maps, structure_spec=structure_spec)
        return
    if (exponent is not None or maps is not None or structure_spec is not None
            or speed_kmh is None):
        from pitchroll.base.errors import OptionError

        raise OptionError("--exponent applies with --fleet only" if exponent is not None
                          else "--maps/--no-maps applies with --fleet only" if maps is not None
                          else "--structure applies with --fleet only (the pavement's life "
                          "under a fleet)" if structure_spec is not None
                          else "missing option --speed [km/h] (or --fleet FLEET.toml, whose "
                          "vehicles carry their speeds)")
    speed = speed_m_s(speed_kmh)
    model, spacing = vehicle_model(vehicle_spec, model, spacing=spacing)
    vehicle = load_vehicle_for(vehicle_spec, model, spacing_m=spacing)
    timeout = cluster.check_timeout(timeout_s)
    # the reading options as every command takes them (--spikes recorded as asked)
    params = parameters.BatchParameters(vehicle, model, speed, spacing, boundary, units=units,
                                   solver=solver, **profile_reading())
    running: list[runner.BatchSummary] = []  # the run's summary, once a task is done

    def count(summary: runner.BatchSummary) -> None:
        running[:] = [summary]

    import os

    created = not os.path.lexists(outdir)  # a folder of this run only: removed if it fails
    try:
        with cluster.quiet_command(), progress_bars(quiet):  # no teardown chatter
            summary = runner.run_batch(
                inputs, params, outdir, workers=workers, scheduler=scheduler,
                files_per_task=files_per_task,
                retry_errors=retry_errors,
                progress=show_progress(quiet),
                on_task_done=count,
                connect_timeout_s=timeout,
            )
    except KeyboardInterrupt:
        say_interrupted(running[0] if running else None, outdir)
    try:
        _report(summary, model, spacing, speed, boundary, solver, quiet, created)
    except KeyboardInterrupt:  # everything is written: the summary lines were cut short
        say_interrupted(summary, outdir)


def _report(summary: Any, model: str, spacing: float | None, speed: float, boundary: str,
            solver: str, quiet: bool, created: bool = False) -> None:
    """The summary line and the warnings about the folder, after the run."""
    if not quiet:
        click.echo(
            f"{summary.n_results} profiles with results, {summary.n_errors} with errors "
            f"({summary.n_done} analysed now, {summary.n_skipped} done before, "
            f"{summary.elapsed_s:.1f} s) in {quoted(summary.outdir)}{_where(summary)}; "
            f"{model} model"
            + (f", spacing {spacing:g} m" if spacing is not None else "")
            + f", {speed * 3.6:g} km/h, boundary {boundary}, solver {solver}",
            err=True,
        )
    from pitchroll.outputs.network_figure import write_network_figure
    from pitchroll.outputs.report_text import model_text

    what = model_text(model)
    drawn = write_network_figure(summary.outdir, title=f"{summary.n_results} section"
                                 f"{'' if summary.n_results == 1 else 's'}, "
                                 f"{what}, {speed * 3.6:g} km/h, {solver} solver: DLC "
                                 "against roughness")
    if drawn is not None and not quiet:
        click.echo(f"the network at a glance: {quoted(drawn)} (DLC against IRI per section)",
                   err=True)
    _say_lift_off(summary, solver)
    _say_warnings(summary)
    say_failed(summary, created=created)


def _say_warnings(summary: Any) -> None:
    """One warning line when profiles of the folder have warnings (rows' ``warnings``)."""
    table = summary.outdir / "results.csv"
    if summary.n_results == 0 or not table.is_file():
        return
    import pandas as pd

    from pitchroll.base.warn import emit

    rows = pd.read_csv(table, usecols=["profile", "warnings"], keep_default_na=False)
    warned = rows.loc[rows["warnings"] != "", "profile"].nunique()
    if warned:
        emit(f"{summary.outdir}: {warned} of {rows['profile'].nunique()} profiles have "
             "warnings (the warnings column of results.csv)")


for _param in command.params:  # --speed: required unless --fleet (checked in the command)
    if _param.name == "speed_kmh":
        _param.required = False


def _say_lift_off(summary: Any, solver: str) -> None:
    """One warning line when linear answers in the folder lift off (rows' lift_off_fraction;
    the spectral and the linearised solver's answers are linear)."""
    if solver == "nonlinear" or summary.n_results == 0:
        return
    import pandas as pd

    from pitchroll.base.warn import emit

    table = summary.outdir / "results.csv"
    if not table.is_file():
        return
    rows = pd.read_csv(table)
    column = next((c for c in rows.columns if c.startswith("lift_off_fraction")), None)
    if column is None:
        return
    lifted = rows.loc[rows[column] > 0, rows.columns[0]].nunique()
    if lifted:
        from pitchroll.runs.batch.tables import LIFT_OFF_LIST

        listed = summary.outdir / LIFT_OFF_LIST
        emit(f"{summary.outdir}: the wheels leave the road in the linear answers of {lifted} "
             f"of {rows[rows.columns[0]].nunique()} profiles ({column} in results.csv): "
             f"the linear model pulls on the road there; {listed} lists them: rerun just "
             f"those with `pitchroll batch @{listed} --solver nonlinear --out NEW_FOLDER` "
             "and the other options as before")


def _where(summary: object) -> str:
    from pitchroll.runs.batch import runner
    assert isinstance(summary, runner.BatchSummary)
    if summary.where != "in-process":
        return ""
    return (f"; analysed in this process (at most {runner.IN_PROCESS_MAX_FILES} files; "
            "--workers N starts Dask workers)")
