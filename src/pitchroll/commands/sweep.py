"""``pitchroll sweep``: DLC and std(dF/dt) over a parameter grid."""

from __future__ import annotations

import sys

import click

from pitchroll.commands._common import (
    MODEL_CHOICE,
    emit_json,
    handle_errors,
    load_vehicle_with_overrides,
    profile_options,
    read_profile_file,
    speed_m_s,
    vehicle_file_option,
)


@click.command("sweep")
@click.argument("profiles", nargs=-1, required=True, type=click.Path())
@vehicle_file_option
@click.option("--model", type=MODEL_CHOICE, required=True, help="axle, bicycle or quarter.")
@click.option("--speed", "speed_kmh", default=None, help="Speed [km/h] (or --speeds).")
@click.option("--speeds", "speeds_spec", default=None, help="Speeds [km/h]: START:STOP:N or V1,V2.")
@click.option("--beta", "beta_spec", default=None, help="beta values: START:STOP:N or V1,V2,...")
@click.option("--alpha", "alpha_spec", default=None, help="alpha values: START:STOP:N or V1,...")
@click.option("--spacing", "spacing_spec", default=None, help="Spacing l [m] values (bicycle).")
@click.option(
    "--set",
    "extra",
    multiple=True,
    metavar="FIELD=VALUES",
    help="Sweep any vehicle field, e.g. --set tire_stiffness=2e6:4e6:5 (repeatable).",
)
@click.option("--boundary", type=click.Choice(["closed", "lead-in", "periodic"]), default="closed",
              show_default=True)
@click.option("--lead-in", "lead_in_m", type=float, default=None, help="Fixed lead-in [m].")
@click.option("--json", "as_json", is_flag=True, help="Points as JSON on stdout.")
@click.option("--out", "out_path", type=click.Path(), default=None,
              help="Write the results: .nc, .csv or .xlsx.")
@click.option("--plot", "plot_path", type=click.Path(), default=None, help="Write a figure (.png).")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@profile_options
@handle_errors
def command(
    profiles: tuple[str, ...],
    vehicle_spec: str,
    model: str,
    speed_kmh: str | None,
    speeds_spec: str | None,
    beta_spec: str | None,
    alpha_spec: str | None,
    spacing_spec: str | None,
    extra: tuple[str, ...],
    boundary: str,
    lead_in_m: float | None,
    as_json: bool,
    out_path: str | None,
    plot_path: str | None,
    quiet: bool,
    units: str | None,
) -> None:
    """DLC and std(dF/dt) of a vehicle on PROFILE... over a grid of parameters."""
    from pitchroll.errors import OptionError
    from pitchroll.sweep import range_values, run_sweep

    if speeds_spec is not None:
        speeds = [speed_m_s(s, "--speeds") for s in range_values(speeds_spec, "--speeds")]
    elif speed_kmh is not None:
        speeds = [speed_m_s(speed_kmh)]
    else:
        raise OptionError("--speed or --speeds is required (km/h)")
    grid: dict[str, list[float]] = {}
    if beta_spec is not None:
        grid["beta"] = range_values(beta_spec, "--beta")
    if alpha_spec is not None:
        grid["alpha"] = range_values(alpha_spec, "--alpha")
    if spacing_spec is not None:
        grid["spacing_m"] = range_values(spacing_spec, "--spacing")
    for item in extra:
        if "=" not in item:
            raise OptionError(f"--set {item!r}: expected FIELD=VALUES, e.g. sprung_mass=5e3:8e3:4")
        name, spec = item.split("=", 1)
        grid[name.strip()] = range_values(spec, f"--set {name.strip()}")
    from pitchroll.export import check_outputs

    check_outputs([("--out", out_path), ("--plot", plot_path)], inputs=profiles)
    if plot_path is not None and not plot_path.lower().endswith(".png"):
        raise OptionError(f"--plot {plot_path}: the figure must be a .png file")
    vehicle = load_vehicle_with_overrides(vehicle_spec)
    roads = [read_profile_file(p, units) for p in profiles]
    progress = not quiet and sys.stderr.isatty()
    result = run_sweep(roads, vehicle, model, speeds, grid, boundary=boundary,
                       lead_in_m=lead_in_m, progress=progress)
    if out_path is not None:
        from pitchroll.export import write_sweep

        write_sweep(result, out_path)
    if plot_path is not None:
        from pitchroll.plots import save_sweep_figure

        save_sweep_figure(result, plot_path, roads=roads)
    if as_json:
        emit_json({"points": result.points()})
    else:
        from pitchroll.export import sweep_table

        click.echo(sweep_table(result).to_string(index=False, float_format=lambda x: f"{x:.6g}"))
        if out_path:
            click.echo(f"wrote {out_path}", err=True)
