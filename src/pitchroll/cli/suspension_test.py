"""``pitchroll suspension-test``: the EU road-friendliness test of a suspension, virtually
(Directive 96/53/EC, Annex II; :mod:`pitchroll.runs.suspension_test`)."""

from __future__ import annotations

import click

from pitchroll.base.numbers import Count
from pitchroll.cli._common import emit_json, handle_errors


@click.command("suspension-test")
@click.argument("vehicle")
@click.option("--axle", type=Count(0), default=None, metavar="N",
              help="Axle to test, 1-based.  [default: every axle with its own suspension or "
                   "group, one test per suspension]")
@click.option("--json", "as_json", is_flag=True, help="One JSON object (a list of tests).")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False), default=None,
              metavar="FILE.png",
              help="Write the transient of the (first) tested axle to this PNG file.")
@handle_errors
def command(vehicle: str, axle: int | None, as_json: bool, plot_path: str | None) -> None:
    """Directive 96/53/EC Annex II test of VEHICLE (file or preset): step down 80 mm at
    5 km/h, the sprung mass's bounce frequency and damping ratio with and without dampers,
    against the limits (<= 2.0 Hz, D > 20 %, without dampers <= 50 % of D)."""
    from pitchroll.base.errors import OptionError
    from pitchroll.base.files import check_outputs
    from pitchroll.runs import suspension_test as st

    if plot_path is not None and not plot_path.lower().endswith(".png"):
        raise OptionError(f"--plot: {plot_path!r} must end in .png")
    check_outputs([("--plot", plot_path)])
    v = st.load_tested(vehicle)  # a two-contact vehicle refused as such
    axles = [axle] if axle is not None else st.tested_axles(v)
    tests = [st.run(v, a, where=vehicle) for a in axles]
    if plot_path is not None:
        from pitchroll.outputs.plots import save_figure
        from pitchroll.outputs.suspension_plots import suspension_test_figure

        ax = suspension_test_figure(tests[0])
        save_figure(ax.figure, plot_path)
    if as_json:
        emit_json({"tests": [t.to_dict() for t in tests]})
        return
    for t in tests:
        on, off = t.with_dampers, t.without_dampers
        where = f"axle {t.axle}" + (f" (group '{t.group}')" if t.group else "")
        click.echo(f"{t.vehicle}, {where}: sprung mass {t.sprung_mass_kg:.0f} kg"
                   f"{', nonlinear suspension (nonlinear solver)' if t.nonlinear else ''}")
        for label, tr in (("with dampers   ", on), ("dampers removed", off)):
            d = tr.decay
            click.echo(f"  {label}: {d.frequency_hz:.3f} Hz, D = {d.damping_ratio_directive:.3f}"
                       f" (exact {d.damping_ratio:.3f}; {d.cycles:g} cycles); linear part's "
                       f"eigenvalue {tr.eigen_frequency_hz:.3f} Hz, {tr.eigen_damping_ratio:.3f}")
        for name, ok in t.checks.items():
            click.echo(f"  {'pass' if ok else 'FAIL'}  {name.replace('_', ' ')}")
        click.echo(f"  Annex II: {'passes' if t.passes else 'fails'}")
