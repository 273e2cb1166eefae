"""``pitchroll sweep``: DLC and std(dF/dt) over a parameter grid."""

from __future__ import annotations

import click

from pitchroll.base.files import quoted
from pitchroll.base.numbers import NUMBER
from pitchroll.cli._common import (
    DEFAULT_SPACING_M,
    VEHICLE_MODEL_CHOICE,
    boundary_option,
    emit_json,
    handle_errors,
    profile_options,
    progress_bars,
    quiet_option,
    read_profile_files,
    refuse_inapplicable,
    resolve_spacing,
    show_progress,
    solver_option,
    speed_m_s,
    sweep_vehicle_for,
    vehicle_file_option,
)


@click.command("sweep")
@click.argument("profiles", nargs=-1, required=True, type=click.Path())
@vehicle_file_option
@click.option("--model", type=VEHICLE_MODEL_CHOICE, default=None,
              help="axle, bicycle, quarter, or vehicle (a whole vehicle: --set axle.3.FIELD=...); "
              "a whole-vehicle file or preset needs no --model, as in analyze.")
@click.option("--speed", "speed_kmh", default=None, metavar="KMH",
              help="Speed [km/h] (or --speeds).")
@click.option("--speeds", "speeds_spec", default=None, metavar="VALUES",
              help="Speeds [km/h]: START:STOP:N or V1,V2,...")
@click.option("--beta", "beta_spec", default=None, metavar="VALUES",
              help="beta values [-]: START:STOP:N or V1,V2,...  [default: the vehicle's]")
@click.option("--alpha", "alpha_spec", default=None, metavar="VALUES",
              help="alpha values [-]: START:STOP:N or V1,V2,...  [default: the vehicle's]")
@click.option("--spacing", "spacing_spec", default=None, metavar="VALUES",
              help="Contact spacing l of the bicycle (pitch) model [m]: START:STOP:N or "
              f"V1,V2,...; refused for the other models.  [default: {DEFAULT_SPACING_M:g}]")
@click.option(
    "--set",
    "extra",
    multiple=True,
    metavar="FIELD=VALUES",
    help="Sweep any vehicle field, e.g. --set tire_stiffness=2e6:4e6:5 (repeatable).",
)
@boundary_option
@click.option("--lead-in", "lead_in_m", type=NUMBER, default=None, metavar="M",
              help="Lead-in excluded with --boundary lead-in [m].  [default: the distance in "
              "which the slowest mode decays to 1 %, plus the spacing]")
@click.option("--json", "as_json", is_flag=True, help="Points as JSON on stdout.")
@click.option("--out", "out_path", type=click.Path(), default=None, metavar="FILE",
              help="Write the results: .nc, .csv or .xlsx (then stdout gets one summary line, "
              "not the table).")
@click.option("--plot", "plot_path", type=click.Path(), default=None, metavar="FILE.png",
              help="Write a figure of DLC against the first swept value (.png).")
@solver_option("spectral", "nonlinear", "linearised")
@quiet_option
@profile_options
@handle_errors
def command(
    profiles: tuple[str, ...],
    vehicle_spec: str,
    model: str | None,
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
    solver: str,
    quiet: bool,
    units: str | None,
) -> None:
    """DLC and std(dF/dt) of a vehicle on PROFILE... over a grid of parameters.

    Everything is checked, and the figure drawn in memory, before any file is written.
    """
    from pitchroll.base.errors import OptionError
    from pitchroll.base.files import check_outputs
    from pitchroll.base.memory import keep_freed_blocks
    from pitchroll.runs.sweep import range_values, run_sweep
    from pitchroll.vehicles.loading import resolve_model

    if boundary != "lead-in":  # a periodic sweep's few-MiB blocks, made and freed again
        keep_freed_blocks()  # and again (base.memory; lead-in's larger ones: glibc's own)

    if speeds_spec is not None and speed_kmh is not None:  # which one was meant?
        raise OptionError("--speed and --speeds: give one (--speeds V1,V2,... holds every "
                          "speed of the sweep)")
    if speeds_spec is not None:
        speeds = [speed_m_s(s, "--speeds") for s in range_values(speeds_spec, "--speeds")]
    elif speed_kmh is not None:
        speeds = [speed_m_s(speed_kmh)]
    else:
        raise OptionError("--speed or --speeds is required (km/h)")
    model = resolve_model(vehicle_spec, model)
    refuse_inapplicable(model, beta=beta_spec, alpha=alpha_spec, spacing=spacing_spec)
    grid: dict[str, list[float]] = {}
    if beta_spec is not None:
        grid["beta"] = range_values(beta_spec, "--beta")
    if alpha_spec is not None:
        grid["alpha"] = range_values(alpha_spec, "--alpha")
    if spacing_spec is not None:
        grid["spacing_m"] = range_values(spacing_spec, "--spacing")
        for spacing in grid["spacing_m"]:  # the one check of analyze's --spacing
            resolve_spacing(model, spacing)
    options = {"beta": "--beta", "alpha": "--alpha", "spacing_m": "--spacing"}
    for name, values in parse_sets(extra).items():
        if name in grid:  # --alpha and --set alpha=...: one would be dropped without a word
            raise OptionError(f"--set {name}: {options[name]} gives {name} too; give its "
                              "values once")
        refuse_inapplicable(model, **{name: values})
        if model == "quarter" and name.endswith("_2"):
            raise OptionError(f"--set {name} does not apply to --model quarter: the quarter car "
                              "has contact 1 only")
        grid[name] = values
    if plot_path is not None and not plot_path.lower().endswith(".png"):
        raise OptionError(f"--plot {plot_path}: the figure must be a .png file")
    check_outputs([("--out", out_path), ("--plot", plot_path)], inputs=profiles)
    if out_path is not None:
        from pathlib import Path

        if Path(out_path).suffix.lower() not in (".nc", ".csv", ".xlsx"):
            raise OptionError(f"--out {out_path}: unknown output type "
                              f"'{Path(out_path).suffix}'; allowed: .nc, .csv, .xlsx")
    from pitchroll.base.limits import check_grid

    points = float(len(profiles)) * len(speeds)
    for values in grid.values():
        points *= len(values)
    check_grid(points, "the sweep grid (profiles x speeds x every swept value)")  # before reading
    vehicle = sweep_vehicle_for(vehicle_spec, model)
    roads = read_profile_files(profiles, units)[0]  # all read before any warning is said
    with progress_bars(quiet):
        result = run_sweep(roads, vehicle, model, speeds, grid,
                           spacing_m=resolve_spacing(model, None), boundary=boundary,
                           lead_in_m=lead_in_m, progress=show_progress(quiet), solver=solver)
    figure = None
    if plot_path is not None:  # drawn before anything is written: a failure writes nothing
        from pitchroll.outputs.plots import sweep_figure

        figure = sweep_figure(result, roads=roads)
    if out_path is not None:
        from pitchroll.outputs.export import write_sweep

        write_sweep(result, out_path)
    if figure is not None and plot_path is not None:
        from pitchroll.outputs.plots import save_figure

        save_figure(figure, plot_path)
    if as_json:
        from pitchroll.base.names import units_of

        listed = result.points()
        emit_json({"contacts": list(result.labels), "points": listed,
                   "units": units_of(listed[0] if listed else {})})
    elif out_path is not None:
        click.echo(_summary(result, out_path))
    else:
        from pitchroll.outputs.export import sweep_text

        click.echo(sweep_text(result))
    if plot_path is not None:
        click.echo(f"wrote {quoted(plot_path)}", err=True)


def _summary(result: object, out_path: str) -> str:
    """One line instead of the table when the results went to a file."""
    import numpy as np

    from pitchroll.runs.sweep_result import SweepResult

    assert isinstance(result, SweepResult)
    n_points = int(np.prod(result.dlc.shape[:-1]))
    dims = ", ".join(f"{n} {len(v)}" for n, v in
                     [("profiles", result.profiles), ("speeds", result.speeds_m_s),
                      *result.swept.items()])
    dlc = result.dlc
    return (f"wrote {quoted(out_path)}: {n_points} points x {dlc.shape[-1]} contacts "
            f"({', '.join(result.labels)}) over {dims}; DLC {np.min(dlc):.4g}-{np.max(dlc):.4g}, "
            f"std dF/dt {np.min(result.rate_std_N_per_s):.4g}-"
            f"{np.max(result.rate_std_N_per_s):.4g} N/s")


def parse_sets(items: tuple[str, ...]) -> dict[str, list[float]]:
    """``--set FIELD=VALUES`` items (VALUES: ``START:STOP:N`` or ``V1,V2``) as a grid; which
    fields a vehicle takes is checked by the sweep (:func:`pitchroll.runs.sweep.run_sweep`)."""
    from pitchroll.base.errors import OptionError
    from pitchroll.runs.sweep import range_values
    from pitchroll.runs.vehicle_sweep import check_field

    grid: dict[str, list[float]] = {}
    for item in items:
        if "=" not in item:
            raise OptionError(
                f"--set {item!r}: expected FIELD=VALUES, e.g. sprung_mass=5e3:8e3:4 or "
                "axle.3.suspension_stiffness=4e5:1.2e6:5"
            )
        name, spec = (part.strip() for part in item.split("=", 1))
        if not name:
            raise OptionError(f"--set {item!r}: the FIELD before '=' is empty")
        if name in grid:
            raise OptionError(f"--set {name}: given twice; give all its values once "
                              "(V1,V2,... or START:STOP:N)")
        check_field(name)
        grid[name] = range_values(spec, f"--set {name}")
    return grid
