"""``pitchroll demo``: reports on the bundled real profiles with the seed paper's truck axle.

The bundled roads are of two kinds, and each is run where it means something:

* the michalsorel profile, a measured road of IRI 3.3 m/km, at the paper's 80 km/h;
* the Chrono/KRC military ride courses (IRI 30-100 m/km) and the Belgian block surface, far
  rougher than any highway: at 80 km/h the seed truck's wheels would leave them a third of the
  time (DLC 2-5, which a linear model cannot describe), so they are run at 10 km/h, where
  their dynamic loads stay in the range the linear model covers better.

Both reports analyse, beside the seed axle's models, the 5-axle tractor-semitrailer of VBI-2D:
its pitch-plane preset (``vbi2d-2a3``) on the one-track measured road, its 3-D preset
(``vbi2d-2a3-3d``) on the two-track courses; every one of them is in the section "Every
vehicle, wheel by wheel" (:mod:`pitchroll.outputs.vehicle_report`).

Both reports and a short index page go into one folder, written atomically.
"""

from __future__ import annotations

from typing import Any

import click

from pitchroll.base.files import quoted
from pitchroll.cli._common import (
    handle_errors,
    quiet_option,
    resolve_spacing,
    say_report_notes,
    show_progress,
)

#: Where the demo writes unless told otherwise.
DEFAULT_OUT = "pitchroll-demo"
#: Speeds of the two reports [km/h].
HIGHWAY_KMH = 80.0
ROUGH_KMH = 10.0
#: The whole truck beside the seed axle, each road running the one that fits it: pitch plane,
#: then 3-D (docs/vehicles.md).
WHOLE_TRUCKS = ("vbi2d-2a3", "vbi2d-2a3-3d")


def demo_vehicles() -> list[Any]:
    """The demo's vehicles: the seed axle (every model, the bicycle at the default spacing l)
    and :data:`WHOLE_TRUCKS`, loaded as the report command loads them."""
    from pitchroll.vehicles.loading import every_model, load

    return [load(v, model=(model := every_model(v)), spacing_m=resolve_spacing(model, None))
            for v in ("seed-truck-axle", *WHOLE_TRUCKS)]


@click.command("demo")
@click.option("--out", "out_dir", default=DEFAULT_OUT, show_default=True, type=click.Path(),
              metavar="DIR",
              help="Demo folder (an earlier demo there is replaced).")
@click.option("--list", "list_only", is_flag=True,
              help="Only list the bundled profiles (paths to give any command) and exit.")
@quiet_option
@handle_errors
def command(out_dir: str, quiet: bool, list_only: bool) -> None:
    """Reports on the bundled real profiles: a highway profile at 80 km/h, rough courses at
    10 km/h (--list: the bundled profiles' paths)."""
    import tempfile
    from pathlib import Path

    from pitchroll.data import bundled_profiles

    if list_only:
        for path in bundled_profiles():
            click.echo(str(path))
        return
    from pitchroll.base.files import check_outputs
    from pitchroll.outputs.report import MARKER, _check_target, _move_into_place, write_report

    target = Path(out_dir)
    check_outputs(folders=[("--out", out_dir)])
    _check_target(target)
    parent = target.parent if str(target.parent) else Path(".")
    vehicles = demo_vehicles()
    profiles = bundled_profiles()
    highway = [p for p in profiles if "michalsorel" in Path(p).name]
    rough = [p for p in profiles if p not in highway]
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=parent))
    try:
        # both pages read as every command does (pitchroll.road.io.read_conditioned, defaults):
        # the measured road's two one-sample glitches (479.0, 1021.0 m) are kept and noted,
        # the courses' flat lead-in and run-out kept and stated
        progress = show_progress(quiet)
        notes: list[str] = []
        write_report(highway, vehicles, tmp / "highway", HIGHWAY_KMH / 3.6, progress=progress,
                     notes_out=notes,
                     title=f"pitchroll demo: the seed truck axle on a measured road, "
                           f"{HIGHWAY_KMH:g} km/h")
        write_report(rough, vehicles, tmp / "rough-courses", ROUGH_KMH / 3.6,
                     progress=progress, notes_out=notes,
                     title=f"pitchroll demo: the seed truck axle on rough courses and "
                           f"Belgian block, {ROUGH_KMH:g} km/h")
        (tmp / "index.html").write_text(_INDEX.format(hw=HIGHWAY_KMH, rough=ROUGH_KMH))
        (tmp / MARKER).write_text("pitchroll demo\n")
        tmp.chmod(0o755)  # mkdtemp makes it private
        _move_into_place(tmp, target)
    except BaseException:
        import shutil

        shutil.rmtree(tmp, ignore_errors=True)
        raise
    say_report_notes(notes, "both reports")
    click.echo(f"wrote the demo to {quoted((target / 'index.html').resolve())}")
    click.echo(f"  highway/index.html: measured road at {HIGHWAY_KMH:g} km/h (the paper's speed)")
    click.echo(f"  rough-courses/index.html: ride courses and Belgian block at {ROUGH_KMH:g} km/h")
    click.echo("open them in a browser; the CSVs next to each hold the data of every figure")


_INDEX = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>pitchroll demo</title>
<style>body{{font-family:sans-serif;max-width:50em;margin:2em auto;line-height:1.5}}</style>
</head><body>
<h1>pitchroll demo</h1>
<p>The seed paper's truck axle (M<sub>s</sub> = 6810 kg, m<sub>1</sub> = m<sub>2</sub> = 681 kg,
the paper's stiffness and damping ratios) on the real profiles bundled with pitchroll.</p>
<ul>
<li><a href="highway/index.html">A measured road (michalsorel profile, IRI 3.3 m/km) at
{hw:g} km/h</a>: the paper's speed; bicycle (pitch) and quarter-car models (one track).</li>
<li><a href="rough-courses/index.html">Military ride courses (Chrono/KRC, IRI 30-100 m/km) and a
Belgian block surface at {rough:g} km/h</a>: far rougher than highways, so run slowly; the
Belgian block is the only bundled surface with different left and right tracks (roll model).</li>
</ul>
<p>Each report ends with the section <i>Every vehicle, wheel by wheel</i>: the seed axle's
models and the 5-axle tractor-semitrailer of the VBI-2D code, every wheel's DLC, the DLC per
axle and the bodies' motions; the truck in the pitch plane on the one-track measured road,
pitch and roll together on the two-track courses (the Belgian block, 10 m, is shorter than twice
the truck and is left out there, with a note).</p>
<p>Sources and licenses of the data: <code>pitchroll/data/ATTRIBUTION.md</code>.</p>
</body></html>
"""
