"""A self-contained HTML report of roughness and dynamic pavement forces on one or more roads.

:func:`write_report` reads the profiles, computes per road the IRI (ASTM E1926), the
ride rating PSR (Paterson 1986), the ISO 8608 class, and the DLC and std(dF/dt) of
the seed paper's models (axle/roll where the road has two tracks, bicycle/pitch,
quarter car), then writes into one folder

* ``index.html``: tables, parameters, the conditioning applied, and every figure
  embedded as a base64 PNG (the file opens anywhere, alone);
* one CSV per figure with the data drawn (units in the column names), plus
  ``roughness.csv`` and ``statistics.csv`` with the tables.

The vehicle is one description (:func:`pitchroll.vehicles.loading.load`) or several. Every
description the report analyses, the seed's models included, gets the section "Every vehicle,
wheel by wheel" (:mod:`pitchroll.outputs.vehicle_report`): per road a wheel-by-wheel table
(``vehicle_statistics.csv``), the bodies' rms motions (``vehicle_bodies.csv``) and the DLC per
axle. The seed paper's tables and figures of its two-contact models (the statistics of the axle,
bicycle and quarter models, the beta and spacing sweeps of its Figs 2-5, the force history) are
there for a description that offers them (:func:`pitchroll.vehicles.seed_models.seed_family`):
a whole vehicle has no beta to sweep.

The folder is written atomically: everything goes into a temporary folder beside the
target, which is moved into place only when the whole report succeeded
(:func:`pitchroll.base.files.publish_folder`). A failed run leaves no trace. An existing
target is used only if it is empty or an earlier pitchroll report (it holds
:data:`MARKER`, the manifest of the files the report wrote); files someone else put
there are kept. The output folder is checked before anything is computed.
"""

from __future__ import annotations

import base64
import html
import io
import math
import re
import shutil
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from pitchroll.base.errors import OptionError, ProfileError
from pitchroll.base.files import (
    FOLDER_MANIFEST,
    check_output_folder,
    check_outputs,
    make_temporary_folder,
    publish_folder,
    renamed_error,
)
from pitchroll.base.result import Result
from pitchroll.road import boundary as bnd
from pitchroll.road.profile import RoadProfile
from pitchroll.vehicles.assembly import TwoContact
from pitchroll.vehicles.two_contact import Vehicle

ReportBoundary = Literal["auto", "closed", "lead-in", "periodic"]
#: File that marks a folder as a pitchroll report and lists the files it wrote.
MARKER = FOLDER_MANIFEST
#: Default contact spacing l of the bicycle (pitch) model in the tables [m].
DEFAULT_SPACING_M = 5.0
#: Default beta values of the beta sweeps [-] (dense near 0, where the effect lives).
DEFAULT_BETAS = tuple(float(b) for b in np.unique(np.round(np.concatenate(
    [np.linspace(0.0025, 0.03, 12), np.linspace(0.035, 0.25, 16)]), 6)))
#: Default spacings of the bicycle sweeps [m] (seed paper Figs 4-5: 0.5-10 m).
DEFAULT_SPACINGS_M = tuple(float(s) for s in np.arange(0.5, 10.0 + 1e-9, 0.25))


@dataclass
class RoadReport:
    """Everything the report says about one road (internal)."""

    name: str
    source: str
    profile: RoadProfile
    boundary: str
    notes: list[str] = field(default_factory=list)
    conditioning: list[str] = field(default_factory=list)
    iri_m_per_km: tuple[float, ...] | None = None
    psr: float | None = None
    iso_class: tuple[str, ...] | None = None
    gd_n0_m3: tuple[float, ...] | None = None
    waviness: tuple[float, ...] | None = None
    results: dict[str, Result] = field(default_factory=dict)
    nonlinear: dict[str, Result] = field(default_factory=dict)
    others: list[Result] = field(default_factory=list)  # alternative vehicles (vehicle_report)
    other_notes: list[str] = field(default_factory=list)
    other_nonlinear: list[Result | None] = field(default_factory=list)
    beta_sweeps: dict[str, Any] = field(default_factory=dict)
    spacing_sweep: Any = None
    quarter: Any = None
    spectrum: Any = None


def _say_if_no_vehicle_ran(roads: Sequence[RoadReport], descriptions: Sequence[Any]) -> None:
    """Say in one line (on top of the report's notes) that no vehicle ran on any road (a 3-D
    vehicle and one-track profiles only): the report then holds the roads alone (their
    roughness), and ``analyze`` would refuse the same case (round four: it was said in the
    HTML notes only)."""
    if any(road.results or road.others for road in roads):
        return
    from pitchroll.base.warn import emit

    why = next((n for road in roads for n in road.other_notes + road.notes
                if "not run" in n), None)
    names = ", ".join(sorted({str(getattr(d, "name", d)) for d in descriptions}))
    emit(f"no vehicle of the report ({names}) runs on any of its profiles"
         + (f" ({why})" if why else "") + ": the report holds the roads only")


def write_report(
    profile_paths: Sequence[str | Path],
    vehicles: Any,
    out_dir: str | Path,
    speed_m_s: float = 80.0 / 3.6,
    *,
    spacing_m: float | None = None,
    betas: Sequence[float] = DEFAULT_BETAS,
    spacings_m: Sequence[float] = DEFAULT_SPACINGS_M,
    boundary: ReportBoundary = "closed",
    title: str | None = None,
    units: str | None = None,
    spikes: Literal["warn", "remove", "keep"] = "warn",
    crg_offsets_m: tuple[float, float] | None = None,
    envelope_m: float | None = None,
    start_m: float | None = None,
    end_m: float | None = None,
    progress: bool = False,
    notes_out: list[str] | None = None,
    fleet: Any = None,
    structure: Any = None,
) -> Path:
    """Write the HTML report (and its CSVs) of `profile_paths` into `out_dir`, atomically.

    Parameters
    ----------
    profile_paths : sequence of str or Path
        Profile files (any format :func:`pitchroll.road.io.read_profile` reads).
    vehicles : description, or a sequence of descriptions
        The vehicle: an assembled description (:func:`pitchroll.vehicles.loading.load`), or
        what :func:`~pitchroll.vehicles.loading.load` reads (a preset name or TOML file of
        either kind, a :class:`~pitchroll.vehicles.two_contact.Vehicle` or
        :class:`~pitchroll.vehicles.description.WholeVehicle`). A description of the seed's
        models (:func:`pitchroll.vehicles.seed_models.seed_family`; at most one) is analysed
        as its axle, bicycle and quarter models, with the seed paper's tables and sweeps; the
        others are alternatives of which each road runs those that fit it
        (:mod:`pitchroll.outputs.vehicle_report`). Every analysed description is in the
        section "Every vehicle, wheel by wheel".
    out_dir : str or Path
        The report folder; its parent must exist. Replaced if it is an earlier report.
    speed_m_s : float
        Speed [m/s] (default 80 km/h, the seed paper's).
    spacing_m : float, optional
        Contact spacing l of the bicycle model in the tables and beta figures [m] (default:
        the bicycle description's, else :data:`DEFAULT_SPACING_M`).
    betas : sequence of float
        beta values of the beta sweeps [-].
    spacings_m : sequence of float
        Spacings of the bicycle sweep [m]; those not below half a road's length are
        left out for that road.
    boundary : {"closed", "lead-in", "periodic"}
        The boundary rule of every model (:mod:`pitchroll.road.boundary`); ``"auto"``, accepted
        for older callers, is the default ``closed``. The report states the rule it used.
    crg_offsets_m : (float, float), optional
        Wheel-track positions on OpenCRG surfaces [m] (default +0.9, -0.9).
    envelope_m : float, optional
        Tire-envelopment moving average applied to every profile [m].
    spikes : {"warn", "remove", "keep"}
        Isolated one-sample spikes (:data:`pitchroll.road.profile.GLITCH_DETECTOR`): noted in
        the report and kept (the default of every command), replaced by interpolation
        (noted), or kept unchecked.
    start_m, end_m : float, optional
        Chainage window of every profile [m] (``--start/--end``). Profiles are read by
        :func:`pitchroll.road.io.read_conditioned`, as by every command: flat constant ends are
        kept and stated, never trimmed behind the user's back.
    progress : bool
        Show a progress bar on stderr (tqdm).
    fleet : pitchroll.pavement.fleet.schema.Fleet or str or Path, optional
        A fleet (or fleet TOML file): adds the section "Fleet: where the road is loaded
        hardest" (:func:`pitchroll.outputs.fleet_report.report_section`: per road the summary,
        the worst stretches and the amplification map).
    structure : Structure or str or Path, optional
        A pavement structure (or its file or preset), with `fleet`: adds the section
        "Pavement life" (:func:`pitchroll.outputs.life_report.report_section`).
    notes_out : list, optional
        Receives the warnings raised while reading and computing (they are not raised
        again: the report lists them in its notes, under Conditioning).
    title : str, optional
    units : str, optional
        Elevation units of text profiles (see :func:`pitchroll.road.io.read_profile`).

    Returns
    -------
    Path
        The ``index.html`` inside `out_dir`.

    Raises
    ------
    ProfileError, OptionError, VehicleError
        Bad input; nothing is written.
    """
    from pitchroll.outputs import vehicle_report
    from pitchroll.road.io import read_conditioned
    from pitchroll.vehicles.seed_models import seed_family

    target = Path(out_dir)
    check_outputs(folders=[("--out", out_dir)], inputs=[Path(str(p)) for p in profile_paths])
    _check_target(target)
    if not (isinstance(speed_m_s, (int, float)) and math.isfinite(speed_m_s) and speed_m_s > 0):
        raise OptionError(f"speed must be a number > 0 m/s, got {speed_m_s!r}")
    if spacing_m is not None and not (math.isfinite(spacing_m) and spacing_m > 0):
        raise OptionError(f"spacing must be > 0 m, got {spacing_m!r}")
    if boundary not in ("auto", "closed", "lead-in", "periodic"):
        raise OptionError(
            f"unknown boundary {boundary!r}; allowed: auto, closed, lead-in, periodic"
        )
    if not profile_paths:
        raise OptionError("a report needs at least one profile")
    betas = tuple(float(b) for b in betas)
    spacings = tuple(float(s) for s in spacings_m)
    if not betas or any(not (math.isfinite(b) and b >= 0) for b in betas):
        raise OptionError("betas must be finite numbers >= 0")
    if not spacings or any(not (math.isfinite(s) and s > 0) for s in spacings):
        raise OptionError("spacings must be finite numbers > 0 m")
    descriptions = vehicle_report.descriptions(
        vehicles, DEFAULT_SPACING_M if spacing_m is None else spacing_m)
    families = [f for f in map(seed_family, descriptions) if f is not None]
    if len(families) > 1:
        raise OptionError("a report takes at most one two-contact vehicle (its axle, bicycle "
                          "and quarter models); give the others as whole vehicles")
    family = families[0] if families else None
    others = [d for d in descriptions if seed_family(d) is None]
    if spacing_m is None:  # the bicycle description's spacing l
        given = family.spacing_m if family is not None else None
        spacing_m = DEFAULT_SPACING_M if given is None else given
    if fleet is not None and not hasattr(fleet, "entries"):
        from pitchroll.pavement.fleet.schema import load_fleet

        fleet = load_fleet(fleet)
    if structure is not None:
        from pitchroll.pavement.structure import load_structure

        if fleet is None:
            raise OptionError("--structure needs --fleet: the life is the fleet's")
        if fleet.per != "day":
            raise OptionError(f"{fleet.source}: the life needs passages per day: give every "
                              "[[fleet.vehicle]] a count, not a share")
        structure = load_structure(structure)
    if boundary == "auto":
        boundary = bnd.DEFAULT_BOUNDARY

    roads: list[RoadReport] = []
    names: set[str] = set()
    bar = _progress(progress, None)  # a counter: each model, sweep and figure one step

    def tick(what: str) -> None:
        bar.set_postfix_str(what, refresh=False)
        bar.update(1)

    try:
        for path in profile_paths:
            tick(f"reading {Path(str(path)).name}")
            with warnings.catch_warnings(record=True) as said:  # into the report's notes
                warnings.simplefilter("always")
                profile = read_conditioned(path, units=units, crg_offsets_m=crg_offsets_m,
                                           spikes=spikes, envelope_m=envelope_m,
                                           start_m=start_m, end_m=end_m)
                name = _unique(_slug(Path(str(path)).stem), names)
                road = _analyze_road(name, profile, family, float(speed_m_s), spacing_m,
                                     betas, spacings, boundary, others, tick=tick)
            told = list(dict.fromkeys(str(w.message) for w in said))
            road.notes[:0] = [t for t in told if t not in road.notes  # said once
                              and not any(step in t for step in road.conditioning)]
            roads.append(road)
        _say_if_no_vehicle_ran(roads, descriptions)
        tmp = make_temporary_folder(target)
        try:
            _write_all(tmp, roads, family, descriptions[0].name, float(speed_m_s), spacing_m,
                       betas, boundary, title, fleet, structure, tick=tick)
        except BaseException as exc:
            shutil.rmtree(tmp, ignore_errors=True)
            renamed = renamed_error(exc, tmp, target)  # name the user's folder, not ours
            if renamed is exc:
                raise
            raise renamed from None
    finally:
        bar.close()
    publish_folder(tmp, target, kind="report")
    if notes_out is not None:  # the notes as the page shows them: one per fact
        from pitchroll.outputs.report_text import condense_notes

        notes_out.extend(n for r in roads for n in condense_notes(r.notes, r.conditioning))
    return target / "index.html"


def _progress(show: bool, total: int | None) -> Any:
    """The report's bar on stderr (roads, then the figures):
    :func:`pitchroll.base.progress.bar`."""
    from pitchroll.base.progress import bar

    return bar(total, "report", unit="step", force=show)


# ------------------------------------------------------------------------ computing
def _check_target(target: Path) -> None:
    """Refuse a report folder that exists and is neither empty nor an earlier report."""
    check_output_folder(target)


def _move_into_place(tmp: Path, target: Path) -> None:
    """Move the finished folder `tmp` to `target`: :func:`pitchroll.base.files.publish_folder`
    (files in `target` that pitchroll did not write are kept)."""
    publish_folder(tmp, target, kind="report")


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_") or "road"


def _unique(name: str, seen: set[str]) -> str:
    out, k = name, 2
    while out in seen:
        out, k = f"{name}_{k}", k + 1
    seen.add(out)
    return out


def _analyze_road(
    name: str,
    profile: RoadProfile,
    family: TwoContact | None,
    speed: float,
    spacing: float,
    betas: tuple[float, ...],
    spacings: tuple[float, ...],
    boundary: str,
    others: Sequence[Any] = (),
    tick: Any = None,
) -> RoadReport:
    """One road: its roughness, the alternative vehicles `others` that fit it, and the
    seed's models of `family` with their sweeps (none without a family); `tick(what)` is
    called at each step (the report's progress)."""
    if tick is None:
        def tick(what: str) -> None:
            pass

    from pitchroll.outputs.vehicle_report import (
        analyze_linear,
        analyze_road,
        nonlinear_answer,
    )
    from pitchroll.road.iri import iri, psr
    from pitchroll.road.psd import iso8608_fit, psd
    from pitchroll.runs.sweep import run_sweep
    from pitchroll.vehicles.seed_models import seed_model

    chosen = boundary
    road = RoadReport(name=name, source=profile.source, profile=profile, boundary=chosen)
    if others:  # pitchroll.outputs.vehicle_report says which runs on this road
        tick(f"{name}: whole vehicles")
        road.others, road.other_notes, road.other_nonlinear = analyze_road(profile, others,
                                                                           speed, chosen)
        if road.others:
            road.conditioning = list(road.others[0].conditioning)
    vehicle = family.vehicle if family is not None else None
    if vehicle is not None and profile.n_tracks == 2 and np.array_equal(
            profile.elevation_m[0], profile.elevation_m[1]):
        road.notes.append("the two tracks are identical: no roll input, so the axle model "
                          "gives each wheel the quarter-car force")

    # roughness [E1926; Paterson 1986; ISO 8608]: short roads have none
    try:
        values = iri(profile).iri_m_per_km[:, 0]
        road.iri_m_per_km = tuple(float(v) for v in values)
        road.psr = float(psr(float(np.mean(values))))
    except ProfileError as exc:
        road.notes.append(f"no IRI: {exc}")
    try:
        road.spectrum = psd(profile)
        fit = iso8608_fit(road.spectrum)
        road.iso_class = tuple(fit.label(t) for t in range(len(fit.quality)))  # class + quality
        road.gd_n0_m3 = tuple(float(g) for g in fit.gd_n0_m3)
        road.waviness = tuple(float(w) for w in fit.waviness)
    except ProfileError as exc:
        road.notes.append(f"no ISO 8608 class: {exc}")
    if family is None or vehicle is None:  # no seed models offered: no two-contact tables
        return road

    models = ["axle"] if profile.n_tracks == 2 else []
    bicycle_ok = spacing < profile.length_m / 2
    if bicycle_ok:
        models.append("bicycle")
    else:
        road.notes.append(f"no bicycle model at l = {spacing:g} m: the spacing must be below "
                          f"half the profile length ({profile.length_m:g} m)")
    models.append("quarter")
    if profile.n_tracks == 1:
        road.notes.append("one track: no axle (roll) model")
    described = {model: seed_model(family, model, spacing) for model in models}
    for model, description in described.items():  # each model one description
        tick(f"{name}: {model} model")
        road.results[model] = analyze_linear(profile, description, speed, chosen,
                                             histories=True)
    for model, res in road.results.items():
        # where the linear answer lifts off (its warning is in the notes already), the
        # nonlinear solver's answer goes beside it [issue 9: tires that cannot pull]
        tick(f"{name}: {model} model, lift-off")
        nl = nonlinear_answer(profile, described[model], res, speed, chosen, histories=True)
        if nl is not None:
            road.nonlinear[model] = nl
    road.conditioning = list(road.results["quarter"].conditioning)
    road.quarter = run_sweep([profile], vehicle, "quarter", [speed], boundary=chosen)
    for model in models[:-1]:
        tick(f"{name}: {model} model against beta")
        grid: dict[str, Sequence[float]] = {"beta": betas}
        if model == "bicycle":
            grid = {"spacing_m": [spacing], "beta": betas}
        road.beta_sweeps[model] = run_sweep([profile], vehicle, model, [speed], grid,
                                            boundary=chosen)
    usable = [s for s in spacings if s < profile.length_m / 2]
    if usable:
        tick(f"{name}: bicycle model against the spacing")
        road.spacing_sweep = run_sweep(
            [profile], vehicle, "bicycle", [speed],
            {"spacing_m": usable, "beta": sorted({0.01, float(vehicle.beta)})},
            boundary=chosen,
        )
    return road


# ------------------------------------------------------------------------ writing
def _figure() -> Any:
    from matplotlib.figure import Figure

    return Figure(figsize=(11.0, 4.4), layout="constrained")


def _png_file(fig: Any, path: Path) -> str:
    """Write `fig` as PNG to `path` and return it as base64 text (embedded in the page)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    data = buffer.getvalue()
    path.write_bytes(data)
    return base64.b64encode(data).decode("ascii")


def _sweep_rows(result: Any, model_label: str) -> Any:
    from pitchroll.outputs.export import sweep_table

    table = sweep_table(result)
    table.insert(0, "model", model_label)
    return table


def _write_all(
    folder: Path,
    roads: list[RoadReport],
    family: TwoContact | None,
    vehicle_name: str,
    speed: float,
    spacing: float,
    betas: tuple[float, ...],
    boundary: str,
    title: str | None,
    fleet: Any = None,
    structure: Any = None,
    tick: Any = None,
) -> None:
    import pandas as pd

    from pitchroll.outputs import interactive, plots

    def _png(fig: Any, path: Path) -> str:  # each figure one step of the report's progress
        if tick is not None:
            tick(f"figure {path.name}")
        return _png_file(fig, path)

    figures: list[tuple[str, str, str, str]] = []  # (title, caption, png base64, csv name)
    zooms: dict[str, Any] = {}  # csv name: its figure as one that zooms (outputs.interactive)

    # PSD of every road
    with_psd = [r for r in roads if r.spectrum is not None]
    if with_psd:
        fig = _figure()
        ax = fig.subplots()
        rows = []
        colors = plt_colors()
        for k, r in enumerate(with_psd):
            for t, track in enumerate(r.spectrum.track_names):
                if t > 0 and np.array_equal(r.spectrum.gd_m3[t], r.spectrum.gd_m3[0]):
                    continue  # identical tracks: one line says it
                ax.loglog(r.spectrum.n_cycles_per_m, r.spectrum.gd_m3[t], lw=1.0,
                          color=colors[k % len(colors)], ls=("-", "--")[t % 2],
                          label=f"{r.name}, {track}")
                rows.append(pd.DataFrame({
                    "road": r.name, "track": track,
                    "n_cycles_per_m": r.spectrum.n_cycles_per_m,
                    "gd_m3": r.spectrum.gd_m3[t],
                }))
        _iso_lines(ax)
        ax.set_xlabel("spatial frequency n [cycles/m]")
        ax.set_ylabel("displacement PSD G_d(n) [m^3]")
        ax.grid(True, which="both", lw=0.3, alpha=0.5)
        ax.legend(fontsize="small", ncol=2)
        ax.set_title("Displacement PSD (Welch) over the ISO 8608 classes A-H (grey lines: "
                     "their boundaries)")
        pd.concat(rows).to_csv(folder / "psd.csv", index=False, float_format="%.10g")
        figures.append(("Road spectra", "One-sided displacement PSD of each track "
                        "[ISO 8608]; grey lines are the class boundaries A/B ... G/H (w = 2).",
                        _png(fig, folder / "psd.png"), "psd.csv"))

    for r in roads:
        # DLC and std(dF/dt) against beta: axle and bicycle over the quarter car
        if r.beta_sweeps:
            fig = _figure()
            axes = fig.subplots(1, 2)
            tables = []
            for ax, variable in zip(axes, ("dlc", "rdf_std"), strict=True):
                for k, (model, sweep) in enumerate(r.beta_sweeps.items()):
                    label = ("axle (roll)" if model == "axle"
                             else f"bicycle (pitch), l = {spacing:g} m")
                    plots.plot_sweep(sweep, variable, x="beta", ax=ax, labels=[label],
                                     color=f"C{k}", legend=False, title="",
                                     quarter=r.quarter if k == len(r.beta_sweeps) - 1 else None)
                    if variable == "dlc":
                        tables.append(_sweep_rows(sweep, model))
            axes[0].legend(fontsize="small")
            tables.append(_sweep_rows(r.quarter, "quarter"))
            fig.suptitle(f"{r.name}: DLC and std(dF/dt) against beta, "
                         f"{speed * 3.6:.4g} km/h, boundary {r.boundary}")
            csv = f"beta_{r.name}.csv"
            pd.concat(tables).to_csv(folder / csv, index=False, float_format="%.10g")
            figures.append((f"{r.name}: rotation parameter beta",
                            "Solid: left (axle) / front (bicycle), dashed: right / rear, "
                            "dotted: the quarter car (wheel) on track 1.",
                            _png(fig, folder / f"beta_{r.name}.png"), csv))
        # bicycle against the spacing l (seed paper Figs 4-5)
        if r.spacing_sweep is not None:
            fig = _figure()
            axes = fig.subplots(1, 2)
            for ax, variable in zip(axes, ("dlc", "rdf_std"), strict=True):
                plots.plot_sweep(r.spacing_sweep, variable, x="spacing_m", ax=ax,
                                 quarter=r.quarter, legend=variable == "dlc", title="")
            fig.suptitle(f"{r.name}: bicycle (pitch) model against the spacing l, "
                         f"{speed * 3.6:.4g} km/h, boundary {r.boundary}")
            csv = f"spacing_{r.name}.csv"
            pd.concat([_sweep_rows(r.spacing_sweep, "bicycle"),
                       _sweep_rows(r.quarter, "quarter")]).to_csv(
                folder / csv, index=False, float_format="%.10g")
            figures.append((f"{r.name}: contact spacing l",
                            "DLC and std(dF/dt) of the front (solid) and rear (dashed) "
                            "contact against l, with the quarter-car level (dotted).",
                            _png(fig, folder / f"spacing_{r.name}.png"), csv))
        if not r.results:  # no seed models: the vehicles' figures are in their own section
            continue
        # force history of the main model
        model = "axle" if "axle" in r.results else "bicycle" if "bicycle" in r.results \
            else "quarter"
        res = r.results[model]
        fig = _figure()
        plots.plot_force_history(res, ax=fig.subplots())
        csv = f"forces_{r.name}.csv"
        _forces_frame(res).to_csv(folder / csv, index=False, float_format="%.10g")
        figures.append((f"{r.name}: tire loads along the road",
                        f"Total load (static + dynamic) of the {model} model over the "
                        "statistics window, with the static loads (dashed).",
                        _png(fig, folder / f"forces_{r.name}.png"), csv))
        zooms[csv] = interactive.forces_figure(res, r.profile)

    roughness_table = _roughness_frame(roads)
    stats_table = _statistics_frame(roads)
    roughness_table.to_csv(folder / "roughness.csv", index=False, float_format="%.10g")
    if len(stats_table):  # the seed's models only (every vehicle: vehicle_statistics.csv)
        stats_table.to_csv(folder / "statistics.csv", index=False, float_format="%.10g")
    fleet_html = ""
    if fleet is not None:  # outputs.fleet_report: per road the map, summary, worst stretches
        from pitchroll.outputs.fleet_report import report_section

        fleet_html, fleet_figures = report_section(
            [(r.name, r.profile) for r in roads], fleet, folder, _png, _figure,
            boundary=boundary, zooms=zooms)
        figures.extend(fleet_figures)
    if structure is not None:  # outputs.life_report: per road the life, stretches, figure
        from pitchroll.outputs.life_report import report_section as life_section

        life_html, life_figures = life_section(
            [(r.name, r.profile) for r in roads], fleet, structure, folder, _png, _figure,
            boundary=boundary, zooms=zooms)
        fleet_html += life_html
        figures.extend(life_figures)
    seed = family.vehicle if family is not None else None
    page = _html(roads, seed, vehicle_name, speed, spacing, betas, boundary, title,
                 roughness_table, stats_table, figures)
    vehicles_html = ""
    analysed = [(r.name, [*r.results.values(), *r.others], r.other_notes,
                 [*(r.nonlinear.get(m) for m in r.results), *r.other_nonlinear]) for r in roads]
    if any(results or notes for _, results, notes, _ in analysed):
        from pitchroll.outputs.vehicle_report import section

        vehicles_html = section(analysed, folder, _png, _figure, speed)
    page = page.replace("<h2>Parameters</h2>",
                        vehicles_html + fleet_html + "<h2>Parameters</h2>", 1)
    page = interactive.add_zoom(page, zooms)  # the along-road figures zoom; PNGs for print
    (folder / "index.html").write_text(page, encoding="utf-8")


def plt_colors() -> list[str]:
    """The default matplotlib colour cycle."""
    import matplotlib as mpl

    return list(mpl.rcParams["axes.prop_cycle"].by_key().get("color", ["C0"]))


def _iso_lines(ax: Any) -> None:
    """The ISO 8608 class boundaries A/B ... G/H (w = 2) across the data's range, each class
    named by its letter between its boundaries (G_d(n_0) = 16e-6 4^k m^3, A to H)."""
    lo, hi = ax.get_xlim()
    bottom, top = ax.get_ylim()
    n = np.array([lo, hi])
    for k in range(7):
        ax.loglog(n, 32e-6 * 4.0**k * (n / 0.1) ** -2.0, color="0.7", lw=0.7, zorder=0)
    at = lo * (hi / lo) ** 0.9  # letters near the right, between the boundaries
    for k, letter in enumerate("ABCDEFGH"):
        y = 16e-6 * 4.0**k * (at / 0.1) ** -2.0
        if bottom < y < top:
            ax.text(at, y, letter, color="0.45", fontsize=8, ha="center", va="center",
                    zorder=1, bbox={"fc": "white", "ec": "none", "pad": 0.5, "alpha": 0.8})
    ax.set_xlim(lo, hi)
    ax.set_ylim(bottom, top)


def _forces_frame(res: Result) -> Any:
    import pandas as pd

    from pitchroll.base.names import contact_column

    assert res.distance_m is not None and res.force_N is not None
    data: dict[str, Any] = {"distance_m": res.distance_m}  # station of contact 1
    for i, label in enumerate(res.labels):  # glossary names: force_left_N, load_left_N ...
        data[contact_column("force", label)] = res.force_N[i]
        data[contact_column("load", label)] = res.static_load_N[i] + res.force_N[i]
        data[contact_column("static_load", label)] = res.static_load_N[i]
    return pd.DataFrame(data)


def _roughness_frame(roads: list[RoadReport]) -> Any:
    import pandas as pd

    rows = []
    for r in roads:
        for t, track in enumerate(r.profile.track_names):
            rows.append({
                "road": r.name,
                "track": track,
                "length_m": r.profile.length_m,
                "dx_m": r.profile.dx_m,
                "iri_m_per_km": r.iri_m_per_km[t] if r.iri_m_per_km else np.nan,
                "psr": r.psr if r.psr is not None else np.nan,
                "iso8608_class": r.iso_class[t] if r.iso_class else "n/a",
                "gd_n0_m3": r.gd_n0_m3[t] if r.gd_n0_m3 else np.nan,
                "waviness": r.waviness[t] if r.waviness else np.nan,
            })
    return pd.DataFrame(rows)


def _statistics_frame(roads: list[RoadReport]) -> Any:
    import pandas as pd

    rows = []
    for r in roads:
        pairs = [*r.results.items(), *r.nonlinear.items()]
        for model, res in pairs:
            lift = res.lift_off_fraction
            for i, label in enumerate(res.labels):
                rows.append({
                    "road": r.name,
                    "model": model,
                    "solver": res.solver,
                    "boundary": res.boundary,
                    "spacing_m": res.spacing_m if res.spacing_m is not None else np.nan,
                    "beta": res.vehicle.beta if model != "quarter" else np.nan,
                    "contact": label,  # the glossary's labels, as in every CSV
                    "static_load_N": float(res.static_load_N[i]),
                    "force_std_N": float(res.force_std_N[i]),
                    "dlc": float(res.dlc[i]),
                    "rdf_std_N_per_s": float(res.rate_std_N_per_s[i]),
                    "lift_off_fraction": float(lift[i]) if lift is not None else np.nan,
                    "footprint_m": float(res.footprint_m[i]) if res.footprint_m else np.nan,
                    "bandwidth_hz": float(res.bandwidth_hz),
                    "band_limited": bool(res.band_limited),
                    "window_start_m": res.window_m[0],
                    "window_end_m": res.window_m[1],
                })
    return pd.DataFrame(rows)


# ---------------------------------------------------------------------------- HTML
_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;
max-width:1150px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em}h2{margin-top:1.8em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:0.8em 0;font-size:0.9em}
th,td{border:1px solid #bbb;padding:0.25em 0.6em;text-align:right}
th{background:#eef}td.t{text-align:left}
figure{margin:1.2em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:0.9em;color:#444}code{background:#f4f4f4;padding:0 0.2em}
.note{color:#844}
"""


def _e(value: Any) -> str:
    return html.escape(str(value))


def _num(value: Any, fmt: str) -> str:
    if isinstance(value, str):
        return _e(value)
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    return format(value, fmt)


def _table(headers: Sequence[str], rows: Sequence[Sequence[str]], text_cols: int = 1,
           table_id: str = "") -> str:
    head = "".join(f"<th>{_e(h)}</th>" for h in headers)
    body = []
    for row in rows:
        cells = "".join(
            f"<td class=\"t\">{c}</td>" if j < text_cols else f"<td>{c}</td>"
            for j, c in enumerate(row)
        )
        body.append(f"<tr>{cells}</tr>")
    ident = f' id="{table_id}"' if table_id else ""
    return f"<table{ident}><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def _html(
    roads: list[RoadReport],
    vehicle: Vehicle | None,
    vehicle_name: str,
    speed: float,
    spacing: float,
    betas: tuple[float, ...],
    boundary: str,
    title: str | None,
    roughness_table: Any,
    stats_table: Any,
    figures: list[tuple[str, str, str, str]],
) -> str:
    from importlib.metadata import PackageNotFoundError, version

    from pitchroll.base.names import header
    from pitchroll.outputs.report_text import condense_notes, merge_sides

    try:
        software = f"pitchroll {version('pitchroll')}"
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        software = "pitchroll"
    heading = title or "Dynamic pavement forces: roughness, DLC and std(dF/dt)"
    parts = [f"<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
             f"<title>{_e(heading)}</title><style>{_CSS}</style></head><body>",
             f"<h1>{_e(heading)}</h1>",
             f"<p>{len(roads)} road(s), vehicle <code>{_e(vehicle_name)}</code>, "
             f"{speed * 3.6:.4g} km/h ({speed:.4g} m/s). Made by {_e(software)}; every figure's "
             "data are in the CSV named under it.</p>"]

    parts.append("<h2>Roughness</h2>")
    parts.append("<p>IRI by ASTM E1926 over the whole (conditioned) profile, PSR = 5 "
                 "exp(-0.18 IRI) (Paterson 1986) from the mean IRI of the tracks, ISO 8608 "
                 "class of a least-squares fit G_d(n_0)(n/n_0)^-w to the Welch PSD. "
                 "<a href=\"roughness.csv\">roughness.csv</a></p>")
    rows = [[_e(row.road), _e(row.track), _num(row.length_m, ".4g"), _num(row.dx_m, ".4g"),
             _num(row.iri_m_per_km, ".3f"), _num(row.psr, ".2f"), _e(row.iso8608_class),
             # a fit that extrapolates G_d to n_0 (a record too short) has no number to show
             "n/a (extrapolated)" if "extrapolated" in str(row.iso8608_class) else
             _num(row.gd_n0_m3 * 1e6 if math.isfinite(row.gd_n0_m3) else math.nan, ".4g"),
             _num(row.waviness, ".2f")] for row in roughness_table.itertuples()]
    rows = merge_sides(rows, 1)  # identical tracks: one row
    parts.append(_table(["road", "track", "length [m]", "dx [m]", "IRI [m/km]", "PSR [-]",
                         "ISO 8608 class", "G_d(n_0) [1e-6 m^3]", "w [-]"], rows, 2,
                        "roughness"))

    if vehicle is not None:  # the seed's two-contact models, where the vehicle offers them
        parts.append("<h2>Dynamic load coefficient and rate of dynamic force</h2>")
        parts.append(f"<p>Axle (roll) model where the road has two tracks, bicycle (pitch) model "
                     f"with spacing l = {spacing:g} m on track 1, quarter car on track 1; "
                     f"alpha = {vehicle.alpha:g}, beta = {vehicle.beta:.4g}. DLC = std(F) / static "
                     "load. <a href=\"statistics.csv\">statistics.csv</a></p>")
        parts.append("<p>Every tire sees the road through its footprint (a moving average, "
                     "applied exactly in the wavenumber domain; 0 is the paper's point contact). "
                     "<i>lift-off</i> is the share of the window in which the total tire force "
                     "(static + dynamic) is zero or below: for a linear answer that is where the "
                     "model pulls on the road, and the nonlinear answer (tires that cannot pull) "
                     "is given beside it. <i>band</i>: the highest frequency the profile excites "
                     "at this speed, v / (2 dx); a * marks answers underestimated because it lies "
                     "below 1.5 x the wheel hop.</p>")
        linear = stats_table[stats_table["solver"] != "nonlinear"]
        rows = [[_e(row.road), _e(row.model), _e(row.contact), _e(row.boundary),
                 _num(row.footprint_m, "g"), _num(row.static_load_N, ".1f"),
                 _num(row.force_std_N, ".1f"), _num(row.dlc, ".4f"),
                 _num(row.rdf_std_N_per_s, ".4g"), _num(row.lift_off_fraction, ".3f"),
                 _num(row.bandwidth_hz, ".3g") + ("*" if row.band_limited else "")]
                for row in linear.itertuples()]
        rows = merge_sides(rows, 2)
        parts.append(_table(["road", "model", "contact", "boundary", "footprint [m]",
                             *(header(k) for k in ("static_load", "force_std", "dlc", "rdf_std")),
                             "lift-off [-]", "band [Hz]"],
                            rows, 4, "statistics"))
        nonlinear = stats_table[stats_table["solver"] == "nonlinear"]
        if len(nonlinear):
            parts.append("<h2>Wheel lift-off: linear and nonlinear side by side</h2>")
            parts.append("<p>Where the linear answer lifts off, the nonlinear solver (the same "
                         "model with tires that push but cannot pull, time-domain, compiled) "
                         "gives the answer to use: DLC and std(dF/dt) of the total force minus "
                         "the static load, and the share of the time each wheel is off the road."
                         "</p>")
            rows = []
            for row in nonlinear.itertuples():
                match = linear[(linear["road"] == row.road) & (linear["model"] == row.model)
                               & (linear["contact"] == row.contact)]
                lin = match.iloc[0] if len(match) else None
                rows.append([_e(row.road), _e(row.model), _e(row.contact),
                             _num(lin.dlc if lin is not None else math.nan, ".4f"),
                             _num(row.dlc, ".4f"),
                             _num(lin.lift_off_fraction if lin is not None else math.nan, ".3f"),
                             _num(row.lift_off_fraction, ".3f"),
                             _num(lin.rdf_std_N_per_s if lin is not None else math.nan, ".4g"),
                             _num(row.rdf_std_N_per_s, ".4g")])
            rows = merge_sides(rows, 2)
            parts.append(_table(["road", "model", "contact", "DLC linear [-]",
                                 "DLC nonlinear [-]", "lift-off linear [-]",
                                 "off the road, nonlinear [-]", "std dF/dt linear [N/s]",
                                 "std dF/dt nonlinear [N/s]"], rows, 3, "lift-off"))

    parts.append("<h2>Parameters</h2>")
    from pitchroll.vehicles.two_contact import FIELD_UNITS as units

    rows = []
    for key, unit in units.items() if vehicle is not None else ():
        value = getattr(vehicle, key)
        text = ", ".join(f"{v:.6g}" for v in value) if isinstance(value, tuple) \
            else f"{value:.6g}"
        rows.append([_e(key), _e(text), _e(unit)])
    rows += [["speed", f"{speed * 3.6:.4g}", "km/h"],
             *([["spacing l (bicycle)", f"{spacing:g}", "m"],
                ["beta values of the sweeps", _e(", ".join(f"{b:g}" for b in betas)), "-"]]
               if vehicle is not None else []),
             ["boundary rule", _e(boundary), ""]]
    parts.append(_table(["parameter", "value", "unit"], rows, 2, "parameters"))

    parts.append("<h2>Conditioning</h2><ul>")
    for r in roads:
        items = "".join(f"<li>{_e(s)}</li>" for s in r.conditioning) or "<li>none</li>"
        notes = "".join(f"<li class=\"note\">{_e(s)}</li>"
                        for s in condense_notes(r.notes, r.conditioning))
        parts.append(f"<li><b>{_e(r.name)}</b> (<code>{_e(r.source)}</code>), boundary "
                     f"<code>{_e(r.boundary)}</code><ul>{items}{notes}</ul></li>")
    parts.append("</ul>")

    parts.append("<h2>Figures</h2>")
    for fig_title, caption, data, csv in figures:
        parts.append(f"<figure><img alt=\"{_e(fig_title)}\" src=\"data:image/png;base64,{data}\">"
                     f"<figcaption><b>{_e(fig_title)}.</b> {_e(caption)} Data: "
                     f"<a href=\"{_e(csv)}\">{_e(csv)}</a></figcaption></figure>")
    parts.append("</body></html>\n")
    return "\n".join(parts)


__all__ = ["MARKER", "write_report"]
