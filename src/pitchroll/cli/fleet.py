"""``pitchroll fleet``: a fleet's loads mapped along each road, aggregate force, hot spots."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from pitchroll.base.files import quoted
from pitchroll.base.numbers import NUMBER, Count
from pitchroll.cli._common import (
    _remember_footprint,
    cap_workers,
    emit_json,
    handle_errors,
    profile_options,
    profile_reading,
    progress_bars,
    quiet_option,
    read_profile_files,
)

BOUNDARY_CHOICE = click.Choice(["closed", "lead-in", "periodic"])


#: ``--fleet``'s help, the same in ``fleet`` and ``wim`` (and its default).
FLEET_HELP = ("Fleet TOML file ([[fleet.vehicle]] tables; docs/fleets.md).  [default: the "
              "bundled example fleet, its pitch-plane version on one-track profiles; "
              "`pitchroll fleet --example` prints their paths]")


def _print_examples(ctx: click.Context, param: click.Parameter, value: bool) -> None:
    if not value or ctx.resilient_parsing:
        return
    from pitchroll.pavement.fleet.schema import example_fleet_path

    for n_tracks in (2, 1):
        click.echo(str(example_fleet_path(n_tracks)))
    ctx.exit(0)


def fleet_file_option(func: Any) -> Any:
    """``--fleet FILE.toml`` (optional: the bundled example fleet) and ``--example`` (print the
    example fleets' paths, two tracks then one, and exit), shared by ``fleet`` and ``wim``."""
    func = click.option(
        "--example", is_flag=True, expose_value=False, is_eager=True, callback=_print_examples,
        help="Print the paths of the bundled example fleets (two-track, then one-track) and "
        "exit: a file to copy and edit.",
    )(func)
    return click.option("--fleet", "fleet_path", default=None,
                        type=click.Path(dir_okay=False), metavar="FILE.toml",
                        help=FLEET_HELP)(func)


def fleet_for(fleet_path: str | None, roads: list[Any]) -> Any:
    """The fleet of ``--fleet``, or the bundled example fleet for the roads' number of tracks
    (one kind of profile only: a one-track and a two-track road need a ``--fleet``)."""
    from pitchroll.base.errors import OptionError
    from pitchroll.pavement.fleet.schema import example_fleet_path, load_fleet

    if fleet_path is not None:
        return load_fleet(fleet_path)
    tracks = {min(road.n_tracks, 2) for road in roads}
    if len(tracks) > 1:
        raise OptionError("the profiles have one and two tracks, and the example fleets are "
                          "one for each: give --fleet FILE.toml (or run them apart)")
    return load_fleet(example_fleet_path(tracks.pop()))


def fleet_options(func: Any) -> Any:
    """``--boundary``, ``--footprint`` and ``--threads``, shared by ``fleet`` and ``wim``."""
    func = click.option(
        "--threads", "workers", type=Count(1, 256), default=None, metavar="N", callback=cap_workers,
        help="Threads of this process solving the vehicle-speed cases at once, 1-256 (not "
        "batch's --workers, which are processes).  [default: the cores]",
    )(func)
    func = click.option(
        "--workers", "refused_workers", default=None, expose_value=False, hidden=True,
        callback=_refuse_workers,
    )(func)
    func = click.option(
        "--footprint", default=None, expose_value=False, callback=_remember_footprint,
        metavar="M",
        help="Tire footprint length of every wheel [m]; 0 is the paper's point contact.  "
        "[default: each vehicle's tire_footprint, 0.25 m]",
    )(func)
    return click.option(
        "--boundary", type=BOUNDARY_CHOICE, default="closed", show_default=True,
        help="closed: the profile closed into a smooth loop (positions wrap); lead-in: only "
        "the window after the start-up counts; periodic: the paper's.",
    )(func)


def _refuse_workers(ctx: click.Context, param: click.Parameter, value: str | None) -> None:
    if value is not None:
        raise click.BadParameter("is batch's option (Dask worker processes); here the cases "
                                 "are solved by threads of this process: --threads N")


def footprint_from_context() -> float | None:
    """The ``--footprint`` the user gave (None: the vehicles' own)."""
    ctx = click.get_current_context(silent=True)
    return ctx.meta.get("pitchroll.footprint") if ctx is not None else None


@click.command("fleet")
@click.argument("profiles", nargs=-1, required=True, type=click.Path(dir_okay=True))
@fleet_file_option
@click.option("--out", "out_dir", required=True, type=click.Path(file_okay=False),
              metavar="DIR",
              help="Output folder (created; one subfolder per profile when several).")
@click.option("--exponent", type=NUMBER, default="4", show_default=True, metavar="N",
              help="Damage exponent n of the aggregate force [-], in (0, 20].")
@fleet_options
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="Run the roads as tasks on a running Dask scheduler (tcp://host:port); each "
              "road's files are written by its task.")
@click.option("--json", "as_json", is_flag=True, help="One JSON object on stdout.")
@quiet_option
@profile_options
@handle_errors
def command(profiles: tuple[str, ...], fleet_path: str | None, out_dir: str, exponent: float,
            boundary: str, workers: int | None, scheduler: str | None, as_json: bool,
            quiet: bool, units: str | None) -> None:
    """Loads of a fleet at every road position of each PROFILE: mean and 95th percentile
    load, aggregate force (sum of (P/P_ref)^n, P_ref = 40 kN, the 80 kN ESAL axle's wheel)
    and its amplification over static loads, hot spots, and a summary.

    Writes map.csv, map.nc, hotspots.csv, map.png and summary.json into OUT; for several
    profiles into OUT/<profile name>/ each, with OUT/worst_stretches.csv ranking the hot
    spots of all of them and OUT/summary.json listing the roads.
    """
    from pitchroll.base.files import check_output_folder, check_outputs
    from pitchroll.pavement.damage.power_law import check_exponent
    from pitchroll.runs.fleet_files import check_finite
    from pitchroll.runs.fleet_roads import map_road

    check_exponent(exponent, "option --exponent")
    out = Path(out_dir)
    inputs = [*profiles, *([fleet_path] if fleet_path is not None else [])]
    # not ., .., /, nor a folder holding an input; not a folder of someone else's files
    check_outputs(folders=[("--out", out_dir)], inputs=inputs)
    check_output_folder(out)
    fleet = fleet_for(fleet_path, []) if fleet_path is not None else None
    check_outputs(folders=[("--out", out_dir)], inputs=inputs)  # + its vehicles
    # every profile read before any solving, and before any warning is said
    roads, said = read_profile_files(profiles, units)
    if fleet is None:
        fleet = fleet_for(None, roads)
    footprint = footprint_from_context()
    names = road_folder_names(profiles, subfolders=scheduler is not None)
    if scheduler is not None:
        _on_dask(scheduler, profiles, fleet, out, names, as_json, exponent=exponent,
                 boundary=boundary, footprint_m=footprint,
                 reading={"units": units, **profile_reading()}, workers=workers)
        return
    results = []
    with progress_bars(quiet):  # a bar of each road's cases
        for road, read_warnings in zip(roads, said, strict=True):  # all before writing
            fmap, info = map_road(road, fleet, exponent=exponent, boundary=boundary,
                                  footprint_m=footprint, workers=workers,
                                  read_warnings=read_warnings)
            check_finite(fmap, info)  # every road's map finite before any file is written
            results.append((road, fmap, info))
    summaries = _publish(out, names, results)
    if as_json:
        emit_json({"out": str(out), "roads": summaries})
        return
    _say(summaries)


def _publish(out: Path, names: list[str], results: list[Any]) -> list[dict[str, Any]]:
    """Write every road's files into a temporary folder beside `out`, then move it into
    place (:func:`pitchroll.base.files.publish_folder`): a run interrupted or failing
    part-way leaves `out` as it was, and a rerun replaces the previous run's files."""
    from pitchroll.base.files import publishing
    from pitchroll.runs.fleet_files import write_outputs

    with publishing(out, "fleet") as tmp:
        summaries = []
        for (road, fmap, info), name in zip(results, names, strict=True):
            info["files"] = write_outputs(fmap, info, tmp / name if name else tmp, road,
                                          record_as=out / name if name else out)
            info["all_hotspots"] = list(fmap.hotspots)
            summaries.append(info)
        if len(summaries) > 1:
            _write_network(tmp, out, summaries)
        for info in summaries:
            info.pop("all_hotspots", None)
    return summaries


def _write_network(tmp: Path, out: Path, summaries: list[dict[str, Any]],
                   stretches: Any = None) -> None:
    """``worst_stretches.csv`` (the hot spots of every road, ranked) and ``summary.json``
    (the roads) into `tmp`, naming their final place `out`."""
    import json

    from pitchroll.base.files import atomic_path
    from pitchroll.runs.fleet_roads import worst_stretches

    if stretches is None:
        stretches = worst_stretches(summaries)
    with atomic_path(tmp / "worst_stretches.csv") as path:
        stretches.to_csv(path, index=False, float_format="%.10g")
    roads = [{k: v for k, v in info.items() if k != "all_hotspots"} for info in summaries]
    with atomic_path(tmp / "summary.json") as path:
        path.write_text(json.dumps({"roads": roads,
                                    "worst_stretches": str(out / "worst_stretches.csv")},
                                   indent=1, allow_nan=False) + "\n", encoding="utf-8")


def _say(summaries: list[dict[str, Any]]) -> None:
    for info in summaries:
        rep = info["repeatability"]["mean_correlation"]
        click.echo(
            f"{quoted(info['profile'])}: the worst 5 % of the road carries "
            f"{100 * info['worst_5pct_damage_share']:.1f} % of the damage; peak amplification "
            f"{info['peak_amplification']:.3g} at {info['peak_at']:.2f} m (wheel path "
            f"{info['peak_wheel_path']}); {info['hotspots']} hot spots"
            + (f"; repeatability between types {rep:.2f}" if rep is not None else "")
            + f"; written to {quoted(Path(info['files']['map.csv']).parent)}"
        )


#: Longest name of a road's folder [characters] (file systems allow 255 bytes).
MAX_FOLDER_NAME = 100


def road_folder_names(profiles: tuple[str, ...], subfolders: bool = False) -> list[str]:
    """The folder of each road inside ``--out`` ("" for the folder itself: one profile, no
    scheduler): the profile's file name without its suffix, made safe and unique.

    Safe: only letters, digits, ``-`` and ``_`` (anything else, ``.`` and ``/`` included,
    becomes ``_``), so no name is ``.``, ``..``, hidden, or one of the files beside it
    (``summary.json``, ``worst_stretches.csv``); at most :data:`MAX_FOLDER_NAME` characters.
    Unique: a name already taken (case alike, for file systems that ignore it) gets
    ``_2``, ``_3`` ... until it is free, so ``x/a.csv``, ``y/a.csv`` and ``a_2.csv`` get
    ``a``, ``a_2`` and ``a_2_2``.
    """
    if len(profiles) == 1 and not subfolders:
        return [""]
    taken: set[str] = set()
    names = []
    for p in profiles:
        stem = Path(p).stem if Path(p).suffix else Path(p).name
        safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in stem)
        safe = (safe or "profile")[:MAX_FOLDER_NAME]
        name, k = safe, 1
        while name.casefold() in taken:
            k += 1
            name = f"{safe}_{k}"
        taken.add(name.casefold())
        names.append(name)
    return names


def _on_dask(scheduler: str, profiles: tuple[str, ...], fleet: Any, out: Path,
             names: list[str], as_json: bool, **options: Any) -> None:
    """The roads as tasks on a Dask scheduler (:func:`pitchroll.runs.fleet_roads.network`),
    each writing its folder inside a temporary folder, then the ranked worst stretches of
    all of them; the folder is moved into place when all is done (:func:`_publish`'s
    discipline). A scheduler that cannot be reached leaves nothing behind."""

    from pitchroll.base.files import publishing
    from pitchroll.runs.batch.cluster import open_client
    from pitchroll.runs.fleet_roads import network

    with open_client(scheduler=scheduler) as client, publishing(out, "fleet") as tmp:
        summaries, stretches = network(
            list(profiles), fleet, client=client, out_dirs=[str(tmp / n) for n in names],
            record_dirs=[str(out / n) for n in names], **options)
        _write_network(tmp, out, summaries, stretches)
        for info in summaries:
            info.pop("all_hotspots", None)
    if as_json:
        emit_json({"out": str(out), "roads": summaries})
    else:
        _say(summaries)
