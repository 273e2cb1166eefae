"""A vehicle description over a grid of its own fields: the generic half of the sweep.

Any description (a whole vehicle; :mod:`pitchroll.vehicles.description`) is swept over the
Cartesian grid of field values that :meth:`~pitchroll.vehicles.description.WholeVehicle.with_values`
names (``axle.3.suspension_stiffness``, ``body.2.mass``, ``track_width``): every point is
validated and assembled, then all points of a profile and speed run through one batched solve
(:func:`pitchroll.solvers.multibody.sweep_points`: one conditioning, one road spectrum, shared
wheel inputs; with ``solver="linearised"`` the points' leaf friction linearised first, all
points iterated together: :mod:`pitchroll.solvers.linearised`), or one nonlinear solve
each. The answer is the same :class:`~pitchroll.runs.sweep_result.SweepResult` the seed's
models give
(:func:`pitchroll.runs.sweep.run_sweep`).
"""

from __future__ import annotations

import itertools
import math
import warnings
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from pitchroll.base.errors import OptionError, VehicleError
from pitchroll.road.profile import RoadProfile

#: Fields that cannot be swept: names, references between tables, the number of wheel paths
#: (a sweep runs one vehicle structure through one batched solve).
STRUCTURAL_FIELDS = frozenset({"name", "body", "hitch", "wheel_paths"})


def check_field(name: str) -> None:
    """Refuse a field that is part of the vehicle's structure (:data:`STRUCTURAL_FIELDS`).

    Examples
    --------
    >>> check_field("axle.2.suspension_stiffness")  # a number: fine
    >>> check_field("axle.2.body")
    Traceback (most recent call last):
    ...
    pitchroll.base.errors.OptionError: --set axle.2.body: 'body' is part of the vehicle's ...
    """
    last = name.split(".")[-1]
    if last in STRUCTURAL_FIELDS:
        raise OptionError(
            f"--set {name}: '{last}' is part of the vehicle's structure, not a number to "
            "sweep; sweep masses, inertias, stiffnesses, damping, x, tire_footprint or "
            "track_width"
        )


def check_grid(description: Any, grid: Mapping[str, Sequence[float]], n_other: int) -> None:
    """Refuse a grid of more than :data:`pitchroll.base.limits.MAX_GRID_POINTS` points (with
    the `n_other` speeds x profiles), a structural field, and any value the vehicle does not
    take, before any work: every value through :meth:`WholeVehicle.with_values`, each axis'
    ends assembled too (static loads > 0, plausible natural frequencies)."""
    from pitchroll.base.limits import check_grid as check_points
    from pitchroll.vehicles.assembly import assemble

    for name in grid:
        check_field(name)
    sizes = [len(v) for v in grid.values()]
    check_points(float(math.prod(sizes)) * max(n_other, 1),
                 "the sweep grid (--set values x speeds x profiles)")
    for name, values in grid.items():
        if len(values) == 0:
            raise OptionError(f"sweep of '{name}' has no values")
        ends = {0, len(values) - 1}
        for i, value in enumerate(values):
            try:
                changed = description.with_values({name: value})
                if i in ends:
                    assemble(changed)
            except VehicleError as exc:
                text = str(exc).removeprefix("vehicle: ")
                raise OptionError(f"--set {name}={value:g}: {text}") from None


def _any_point_nonlinear(description: Any, grid: Mapping[str, Sequence[float]],
                         is_nonlinear: Any) -> bool:
    """Whether any point of the grid (every combination of its values; the description
    itself without a grid) has a nonlinear suspension element."""
    if not grid:
        return bool(is_nonlinear(description))
    names = list(grid)
    try:
        return any(is_nonlinear(description.with_values(dict(zip(names, combo, strict=True))))
                   for combo in itertools.product(*(grid[n] for n in names)))
    except VehicleError as exc:  # a combination of valid values that is none: named
        raise OptionError(_bad_point(description, grid, exc)) from None


def _check_work(profiles: Sequence[RoadProfile], speeds: Sequence[float],
                grid: Mapping[str, Sequence[float]], solver: str, base: Any,
                boundary: str) -> None:
    """Refuse a sweep that would take hours (:func:`pitchroll.base.limits.check_work`): every
    point is one whole solve of the longest profile; the nonlinear solver's by its
    integration steps for each profile and speed (the base vehicle's:
    :func:`pitchroll.solvers.nonlinear.planned_steps`, whose warm-up is most of a slow
    vehicle's work on a short road)."""
    from pitchroll.base.limits import check_work

    per_set = math.prod(len(v) for v in grid.values())
    points = float(len(profiles)) * len(speeds) * per_set
    samples = max(p.n_samples for p in profiles)
    size = " x ".join([f"{len(profiles)} profiles", f"{len(speeds)} speeds",
                       *(f"{len(v)} {n}" for n, v in grid.items())])
    seconds = None
    if solver == "nonlinear":
        from pitchroll.solvers.nonlinear import planned_seconds

        seconds = planned_seconds(base, None, profiles, speeds, per_set,
                                  periodic=boundary != "lead-in")
    check_work(points, samples, solver, f"the sweep ({size})", wheels=base.n_wheels,
               kept_bytes=points * base.n_wheels * 8.0 * 5, seconds=seconds)


def _bad_point(description: Any, grid: Mapping[str, Sequence[float]], exc: Exception) -> str:
    """The message for the first grid point that is no valid vehicle (each value alone is)."""
    from pitchroll.vehicles.assembly import assemble

    names = list(grid)
    for combo in itertools.product(*(grid[k] for k in names)):
        point = dict(zip(names, combo, strict=True))
        try:
            assemble(description.with_values(point))
        except VehicleError as bad:
            where = ", ".join(f"{k}={v:g}" for k, v in point.items())
            return f"--set: the point {where} is not a valid vehicle: " + \
                str(bad).removeprefix("vehicle: ")
    return f"--set: {str(exc).removeprefix('vehicle: ')}"


def _solve_points(road: RoadProfile, description: Any, speed: float,
                  grid: Mapping[str, Sequence[float]], names: Sequence[str], solver: str,
                  boundary: str, lead_in_m: float | None, bar: Any) -> list[Any]:
    """Every point of the grid at one speed on one profile, by `solver`, in grid order."""
    from pitchroll.solvers import linearised, multibody
    from pitchroll.solvers.solve import analyze
    from pitchroll.vehicles.assembly import assemble

    if solver == "spectral":
        _, results = multibody.sweep_points(
            road, description, speed, grid, boundary=boundary, lead_in_m=lead_in_m,
            on_done=bar.update, say_lift_off=False)
        return list(results)
    combos = list(itertools.product(*(grid[k] for k in names)))
    if solver == "linearised":
        return list(linearised.analyze_many(
            road, [assemble(description.with_values(dict(zip(names, c, strict=True))))
                   for c in combos], speed, boundary=boundary, lead_in_m=lead_in_m,
            body_outputs=False, on_done=bar.update, say_lift_off=False))
    results = []
    for c in combos:
        results.append(analyze(road, assemble(description.with_values(
            dict(zip(names, c, strict=True)))), speed, solver="nonlinear",
            boundary=boundary, lead_in_m=lead_in_m, histories=False))
        bar.update(1)
    return results


def _say_points(caught: Sequence[Any], results: Sequence[Any], n_points: int) -> list[str]:
    """What the points' solves warned of (`caught`), said once: the band-limited points of
    this profile and speed in one line (their wheel hops move with the swept values, so each
    point's line differs), every other warning as it was. Returns the lines for the record."""
    from pitchroll.base import bandwidth
    from pitchroll.base.warn import emit

    limited = [r for r in results if r.band_limited]
    own = {" ".join(bandwidth.message(r.source, r.dx_m, r.speed_m_s, r.bandwidth_hz,
                                      r.wheel_hop_hz).split()) for r in limited}
    said: list[str] = []
    for w in caught:
        text = str(w.message)
        if text in own:
            continue
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        if text not in said:
            said.append(text)
    if limited:
        r = limited[0]
        said.append(emit(bandwidth.sweep_message(
            r.source, r.dx_m, r.speed_m_s, r.bandwidth_hz,
            [x.wheel_hop_hz for x in limited], n_points)))
    return said


def sweep_description(
    profiles: Sequence[RoadProfile],
    vehicle: Any,
    speeds_m_s: Sequence[float],
    grid: Mapping[str, Sequence[float]],
    *,
    boundary: str,
    lead_in_m: float | None,
    progress: bool,
    check_lift_off: bool,
    solver: str,
) -> Any:
    """A description (WholeVehicle or AssembledVehicle) over `grid` (module docstring); the
    arguments are :func:`pitchroll.runs.sweep.run_sweep`'s.

    Examples
    --------
    The batched solve of every point is each point's own analysis:

    >>> from pitchroll.road.synthetic import synthesize
    >>> from pitchroll.runs.sweep import run_sweep
    >>> from pitchroll.solvers.solve import analyze
    >>> from pitchroll.vehicles.loading import load_whole_vehicle
    >>> road = synthesize(100.0, 0.1, iso_class="B", seed=10)
    >>> truck = load_whole_vehicle("vbi2d-2a3")
    >>> k = truck.axle[1].suspension_stiffness
    >>> swept = run_sweep([road], truck, None, [20.0], {"axle.2.suspension_stiffness": [k, 2 * k]})
    >>> stiffer = analyze(road, truck.with_values({"axle.2.suspension_stiffness": 2 * k}), 20.0)
    >>> bool(np.allclose(swept.force_std_N[0, 0, 1], stiffer.force_std_N, rtol=1e-9))
    True
    """
    from pitchroll.base.warn import emit
    from pitchroll.runs.sweep_result import SweepResult, _progress_bar, lift_off_line
    from pitchroll.vehicles.assembly import AssembledVehicle, assemble
    from pitchroll.vehicles.suspension import is_nonlinear

    description = vehicle.description if isinstance(vehicle, AssembledVehicle) else vehicle
    grid = {k: tuple(float(x) for x in v) for k, v in grid.items()}
    if not profiles:
        raise OptionError("a sweep needs at least one profile")
    speeds = tuple(float(s) for s in speeds_m_s)
    if not speeds:
        raise OptionError("a sweep needs at least one speed")
    if solver not in ("spectral", "nonlinear", "linearised"):
        raise OptionError(f"unknown solver '{solver}' for a sweep; allowed: spectral, "
                          "nonlinear, linearised")
    base = assemble(description)
    _check_work(profiles, speeds, grid, solver, base, boundary)  # before the values' checks
    check_grid(description, grid, len(speeds) * len(profiles))  # before any work
    # point by point (a tenth of a millisecond each, against the point's own solve): a
    # grid that sets the friction to 0 while it sweeps another field is linear throughout
    if solver == "spectral" and _any_point_nonlinear(description, grid, is_nonlinear):
        raise OptionError(
            f"{description.source}: its suspensions have leaf friction, air springs or bump "
            "stops (pitchroll.vehicles.suspension), which the spectral solver (linear) cannot "
            "take; use --solver nonlinear (or linearised: friction linearised, fast)")
    names = list(grid)
    sizes = [len(grid[n]) for n in names]
    n_points = math.prod(sizes)
    shape = (len(profiles), len(speeds), *sizes, base.n_wheels)
    out = {k: np.empty(shape) for k in ("force", "rate", "static", "lift")}
    lead = np.zeros(shape[:-1])
    notes: list[str] = []
    bar = _progress_bar(len(profiles) * len(speeds) * n_points, progress)
    try:
        for ip, road in enumerate(profiles):
            for iv, speed in enumerate(speeds):
                try:
                    with warnings.catch_warnings(record=True) as caught:
                        warnings.simplefilter("always")  # said after the points, below
                        results = _solve_points(road, description, speed, grid, names, solver,
                                                boundary, lead_in_m, bar)
                except VehicleError as exc:  # a combination of valid values that is none
                    raise OptionError(_bad_point(description, grid, exc)) from None
                notes += _say_points(caught, results, n_points)
                for k, res in enumerate(results):
                    index = (ip, iv, *(int(i) for i in np.unravel_index(k, sizes)))
                    out["force"][index] = res.force_std_N
                    out["rate"][index] = res.rate_std_N_per_s
                    out["static"][index] = res.static_load_N
                    out["lift"][index] = (0.0 if res.lift_off_fraction is None
                                          else res.lift_off_fraction)
                    lead[index] = res.lead_in_m
    finally:
        bar.close()
    # the linear answers' lift-off in one line for the whole sweep, as the two-contact
    # sweep says it (each point's solve above says none)
    said = lift_off_line(out["lift"]) if solver != "nonlinear" and check_lift_off else None
    if said is not None:
        notes.append(emit(said))
    return SweepResult(
        model="vehicle", boundary=boundary, vehicle=description,
        profiles=tuple(p.source for p in profiles), speeds_m_s=speeds,
        swept={n: grid[n] for n in names}, force_std_N=out["force"],
        rate_std_N_per_s=out["rate"], static_load_N=out["static"], lead_in_m=lead,
        lift_off_fraction=out["lift"] if check_lift_off or solver == "nonlinear" else None,
        footprint_m=tuple(float(f) for f in base.wheel_footprint_m), warnings=tuple(notes),
        solver=solver, contact_labels=base.wheel_labels)
