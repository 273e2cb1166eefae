"""``pitchroll batch INPUTS --fleet FLEET.toml --out OUTDIR``: a fleet over many sections.

Called by ``pitchroll batch`` when ``--fleet`` is given; the numbers are those of
``pitchroll fleet`` on each section (:func:`pitchroll.runs.batch.runner.run_fleet_batch`).
"""

from __future__ import annotations

from typing import Any

import click
from click.core import ParameterSource

from pitchroll.base.files import quoted

#: ``pitchroll batch`` options that describe one vehicle at one speed: the fleet file holds
#: its vehicles, models, spacings and speeds instead.
_ONE_VEHICLE = {
    "vehicle_spec": "--vehicle", "model": "--model", "speed_kmh": "--speed",
    "spacing": "--spacing", "solver": "--solver",
}


def refuse_one_vehicle_options(ctx: click.Context) -> None:
    """Refuse (exit 2) the single-vehicle options given together with ``--fleet``."""
    from pitchroll.base.errors import OptionError

    for name, option in _ONE_VEHICLE.items():
        source = ctx.get_parameter_source(name)
        if source in (ParameterSource.COMMANDLINE, ParameterSource.ENVIRONMENT):
            raise OptionError(
                f"{option} does not apply with --fleet: the fleet file gives every vehicle "
                "its model, spacing and speeds (the fleet is solved by the spectral method, "
                "as `pitchroll fleet` does)"
            )


def run(ctx: click.Context, inputs: tuple[str, ...], fleet_path: str, outdir: str, *,
        exponent: float | None, boundary: str, units: str | None, workers: int | None,
        scheduler: str | None, timeout_s: float, files_per_task: int | None,
        retry_errors: bool, quiet: bool, maps: bool = True,
        structure_spec: str | None = None) -> None:
    """Parse the fleet and the reading options, run the batch, print one summary line."""
    from pitchroll.cli._common import (
        DEFAULT_SPIKES,
        progress_bars,
        say_interrupted,
        show_progress,
    )
    from pitchroll.pavement.damage.power_law import check_exponent
    from pitchroll.pavement.fleet.schema import load_fleet
    from pitchroll.runs.batch import parameters, runner, tasks

    refuse_one_vehicle_options(ctx)
    n = 4.0 if exponent is None else check_exponent(exponent, "option --exponent")
    meta = ctx.meta
    fleet = load_fleet(fleet_path)
    structure = None
    if structure_spec is not None:  # checked before any section is solved
        from pitchroll.base.errors import OptionError
        from pitchroll.pavement.influence import response_model
        from pitchroll.pavement.structure import load_structure

        if fleet.per != "day":
            raise OptionError(f"{fleet_path}: the life (--structure) needs passages per "
                              "day: give every [[fleet.vehicle]] a count, not a share")
        structure = load_structure(structure_spec)
        response_model(structure)  # two layers at least
    params = parameters.FleetBatchParameters(
        fleet,
        exponent=n,
        boundary=boundary,
        footprint_m=meta.get("pitchroll.footprint"),
        units=units,
        crg_offsets_m=meta.get("pitchroll.crg_offsets"),
        spikes=meta.get("pitchroll.spikes", DEFAULT_SPIKES),
        start_m=meta.get("pitchroll.start"),
        end_m=meta.get("pitchroll.end"),
        maps=maps,
        structure=structure,
    )
    running: list[Any] = []  # the run's summary, once a task is done

    def count(summary: Any) -> None:
        running[:] = [summary]

    import os

    created = not os.path.lexists(outdir)  # a folder of this run only: removed if it fails
    try:
        with progress_bars(quiet):
            summary = runner.run_fleet_batch(
                inputs, params, outdir, workers=workers, scheduler=scheduler,
                sections_per_task=files_per_task or tasks.DEFAULT_SECTIONS_PER_TASK,
                retry_errors=retry_errors, progress=show_progress(quiet), on_task_done=count,
                connect_timeout_s=timeout_s,
            )
    except KeyboardInterrupt:
        say_interrupted(running[0] if running else None, outdir, "sections")
    try:
        _report(summary, params, boundary, quiet, created)
    except KeyboardInterrupt:  # everything is written: the summary lines were cut short
        say_interrupted(summary, outdir, "sections")


def _report(summary: Any, params: Any, boundary: str, quiet: bool,
            created: bool = False) -> None:
    """The summary lines and the warnings about the folder, after the run."""
    from pitchroll.base.warn import emit
    from pitchroll.cli._common import say_failed
    from pitchroll.runs.batch import runner, worker

    warned = _sections_with_warnings(summary.outdir)
    if not quiet:
        where = ""
        if summary.where == "in-process":
            where = (f"; mapped in this process (at most {runner.IN_PROCESS_MAX_SECTIONS}"
                     " sections; --workers N starts Dask workers)")
        click.echo(
            f"{summary.n_results} sections with fleet summaries, {summary.n_errors} with errors "
            f"({summary.n_done} mapped now, {summary.n_skipped} done before, "
            f"{summary.elapsed_s:.1f} s) in {quoted(summary.outdir)}{where}; fleet "
            f"{params.fleet.name} ({params.fleet.n_cases} cases), exponent "
            f"{params.exponent:g}, boundary {boundary}; fleet.csv per section, "
            "worst_stretches.csv ranked, "
            + (f"each section's map in {worker.MAPS_DIR}/" if params.maps
               else "no new section maps (--no-maps)"),
            err=True,
        )
        for line in (_worst(summary.outdir), _shortest(summary.outdir)):
            if line:
                click.echo(line, err=True)
    if warned:
        emit(f"{summary.outdir}: {warned} of {summary.n_results} sections have warnings "
             "(the warnings column of fleet.csv)")
    say_failed(summary, "sections", created=created)


def _sections_with_warnings(outdir: Any) -> int:
    import pandas as pd

    table = outdir / "fleet.csv"
    if not table.is_file():
        return 0
    rows = pd.read_csv(table, keep_default_na=False)
    return int((rows["warnings"].astype(str) != "").sum()) if "warnings" in rows else 0


def _first_row(table: Any) -> Any:
    """Rank 1 of a ranked table (a pandas row), or None when the file is missing or empty."""
    import pandas as pd

    if not table.is_file():
        return None
    top = pd.read_csv(table, nrows=1)
    return None if top.empty else top.iloc[0]


def _shortest(outdir: Any) -> str:
    """One line on the network's shortest-lived stretch (rank 1 of shortest_stretches.csv,
    ``--structure``), or ""."""
    table = outdir / "shortest_stretches.csv"
    h = _first_row(table)
    if h is None:
        return ""
    return (f"shortest life: {h['profile']} {h['start_m']:.2f}-{h['end_m']:.2f} m, wheel "
            f"path {int(h['wheel_path'])}, {h['shortest_life_years']:.4g} years at "
            f"{h['at_m']:.2f} m ({h['governing']}), {h['life_ratio']:.3g} of its static life; "
            f"every section's in fleet.csv, the network's shortest stretches ranked in "
            f"{table}")


def _worst(outdir: Any) -> str:
    """One line on the network's worst stretch (rank 1 of worst_stretches.csv), or ""."""
    h = _first_row(outdir / "worst_stretches.csv")
    if h is None:
        return ""
    return (f"worst stretch: {h['profile']} {h['start_m']:.2f}-{h['end_m']:.2f} m, wheel path "
            f"{int(h['wheel_path'])}, peak amplification {h['peak_amplification']:.3g} at "
            f"{h['peak_m']:.2f} m ({h['top_contributor']} contributes most)"
            + (f"; its map: {outdir / h['map']}" if isinstance(h.get("map"), str) else ""))
