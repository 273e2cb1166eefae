"""``pitchroll life``: a pavement's fatigue and rutting life along each road under a fleet,
dynamic against static (:mod:`pitchroll.pavement.life`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from pitchroll.base.files import quoted
from pitchroll.base.numbers import NUMBER
from pitchroll.cli._common import (
    emit_json,
    handle_errors,
    profile_options,
    progress_bars,
    quiet_option,
    read_profile_files,
)
from pitchroll.cli.fleet import (
    fleet_file_option,
    fleet_for,
    fleet_options,
    footprint_from_context,
    road_folder_names,
)


@click.command("life")
@click.argument("profiles", nargs=-1, required=True, type=click.Path(dir_okay=True))
@fleet_file_option
@click.option("--structure", "structure_spec", required=True, metavar="FILE.toml|PRESET",
              help="Pavement structure TOML file ([[pavement.layer]] tables) or a preset "
              "(thin, medium, thick).")
@click.option("--out", "out_dir", required=True, type=click.Path(file_okay=False),
              metavar="DIR",
              help="Output folder (created; one subfolder per profile when several).")
@click.option("--contact", type=click.Choice(["load", "fixed-radius"]), default="load",
              show_default=True,
              help="load: each tire's contact area follows its load at its inflation "
              "pressure (the vehicle's tire_pressure); fixed-radius: every contact has the "
              "radius --contact-radius.")
@click.option("--contact-radius", "contact_radius", type=NUMBER, default=None, metavar="M",
              help="Contact radius with --contact fixed-radius [m].  [default: 0.15]")
@click.option("--fatigue-model", type=click.Choice(["asphalt-institute", "mepdg"]),
              default="asphalt-institute", show_default=True,
              help="Fatigue transfer function: Asphalt Institute MS-1 or the AASHTO MEPDG's "
              "bottom-up cracking (global calibration); rutting is MS-1's subgrade strain.")
@fleet_options
@click.option("--json", "as_json", is_flag=True, help="One JSON object on stdout.")
@quiet_option
@profile_options
@handle_errors
def command(profiles: tuple[str, ...], fleet_path: str | None, structure_spec: str,
            out_dir: str,
            contact: str, contact_radius: float | None, fatigue_model: str, boundary: str,
            workers: int | None, as_json: bool, quiet: bool, units: str | None) -> None:
    """Fatigue and rutting life of a pavement at every road position of each PROFILE under
    the fleet's dynamic tire loads, against its life under static loads.

    Each tire is a circle of uniform pressure on a linear elastic layered pavement
    (Burmister); the strains at the bottom of the asphalt and on top of the subgrade under
    every passing vehicle are counted by rainflow and summed by Miner's rule with the
    Asphalt Institute's (or the MEPDG's) transfer functions. Quasi-static and linear
    elastic: no viscoelasticity, temperature or damage feedback.

    Writes life.csv, life.png and summary.json into OUT; for several profiles into
    OUT/<profile name>/ each, with OUT/shortest_stretches.csv ranking the shortest-lived
    stretches of all of them and OUT/summary.json listing the roads.
    """
    from pitchroll.base.errors import OptionError
    from pitchroll.base.files import check_output_folder, check_outputs
    from pitchroll.outputs.life_files import check_finite
    from pitchroll.pavement.contacts import check_contact
    from pitchroll.pavement.fleet.schema import load_fleet
    from pitchroll.pavement.influence import response_model
    from pitchroll.pavement.structure import load_structure
    from pitchroll.runs.life_roads import life_road

    radius = check_contact(contact, contact_radius)
    out = Path(out_dir)
    structure_inputs = [structure_spec] if Path(structure_spec).exists() else []
    fleet_inputs = [fleet_path] if fleet_path is not None else []
    # not ., .., /, nor a folder holding an input; not a folder of someone else's files
    check_outputs(folders=[("--out", out_dir)], inputs=[*profiles, *fleet_inputs,
                                                        *structure_inputs])
    check_output_folder(out)
    fleet = load_fleet(fleet_path) if fleet_path is not None else None
    check_outputs(folders=[("--out", out_dir)], inputs=[*profiles, *fleet_inputs,
                                                        *structure_inputs])
    if fleet is not None and fleet.per != "day":
        raise OptionError(f"{fleet_path}: the life needs passages per day: give every "
                          "[[fleet.vehicle]] a count, not a share")
    structure = load_structure(structure_spec)
    model = response_model(structure)
    # every profile read before any solving, and before any warning is said
    roads, said = read_profile_files(profiles, units)
    if fleet is None:  # the bundled example fleet (counts per day) for the roads' tracks
        fleet = fleet_for(None, roads)
    footprint = footprint_from_context()
    results = []
    with progress_bars(quiet):  # a bar of each road's fleet cases, then of its life
        for road, read_warnings in zip(roads, said, strict=True):  # all before writing
            lmap, _, info = life_road(road, fleet, model, contact=contact, radius_m=radius,
                                      fatigue_model=fatigue_model, boundary=boundary,
                                      footprint_m=footprint, workers=workers,
                                      read_warnings=read_warnings)
            check_finite(lmap, info)
            results.append((road, lmap, info))
    summaries = _publish(out, road_folder_names(profiles), results)
    if as_json:
        emit_json({"out": str(out), "roads": summaries})
        return
    for info in summaries:
        click.echo(
            f"{quoted(info['profile'])}: shortest life {info['shortest_life_years']:.4g} years at "
            f"{info['shortest_life_at_m']:.2f} m (wheel path {info['shortest_life_wheel_path']},"
            f" {info['shortest_life_governing']}), {info['life_ratio_at_shortest']:.3g} of the "
            f"static life there; median ratio {info['median_life_ratio']:.3g}; "
            f"{info['stretches']} short-lived stretches; written to "
            f"{quoted(Path(info['files']['life.csv']).parent)}")


def _publish(out: Path, names: list[str], results: list[Any]) -> list[dict[str, Any]]:
    """Write every road's files into a temporary folder beside `out`, then move it into
    place (:func:`pitchroll.base.files.publish_folder`): a run interrupted or failing
    part-way leaves `out` as it was, and a rerun replaces the previous run's files."""
    from pitchroll.base.files import publishing
    from pitchroll.outputs.life_files import write_life

    with publishing(out, "life") as tmp:
        summaries = []
        for (road, lmap, info), name in zip(results, names, strict=True):
            info["files"] = write_life(lmap, info, tmp / name if name else tmp, road,
                                       record_as=out / name if name else out)
            summaries.append(info)
        if len(summaries) > 1:
            _write_network(tmp, out, summaries)
    return summaries


def _write_network(tmp: Path, out: Path, summaries: list[dict[str, Any]]) -> None:
    """``shortest_stretches.csv`` (every road's shortest-lived stretches, ranked) and
    ``summary.json`` (the roads) into `tmp`, naming their final place `out`."""
    import json

    from pitchroll.base.files import atomic_path
    from pitchroll.runs.life_roads import ranked_stretches

    table = ranked_stretches(summaries)
    with atomic_path(tmp / "shortest_stretches.csv") as path:
        table.to_csv(path, index=False, float_format="%.10g")
    with atomic_path(tmp / "summary.json") as path:
        path.write_text(json.dumps({"roads": summaries,
                                    "shortest_stretches": str(out / "shortest_stretches.csv")},
                                   indent=1, allow_nan=False) + "\n", encoding="utf-8")
