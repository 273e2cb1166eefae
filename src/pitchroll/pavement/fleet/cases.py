"""Running a fleet's cases: one solution per vehicle type, payload and speed.

A case is one vehicle type of the fleet (:mod:`pitchroll.pavement.fleet.schema`) at one
payload and one speed. :func:`run_fleet` solves every case on a profile (:func:`solve_case`:
:func:`pitchroll.solvers.solve.analyze` of the type's one description, with
``histories=True``), on threads, and maps each solution's loads to road
positions ((F1), :func:`pitchroll.pavement.fleet.loads.wheel_loads`). The
:class:`FleetRun` it returns is what the fleet map
(:func:`pitchroll.pavement.fleet.statistics.fleet_map`) and the WIM site assessment
(:mod:`pitchroll.pavement.wim`) reduce. No second solver: every number of a fleet is a
function of the histories of the one solution per vehicle, payload and speed, the spectral
solver's, or the nonlinear solver's for a type with leaf friction, an air spring or bump
stops (:func:`case_solver`), which the spectral solver cannot take.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, replace

import numpy as np

from pitchroll.base.errors import OptionError, PitchrollError
from pitchroll.base.result import Result
from pitchroll.pavement.fleet.loads import WheelLoads, wheel_loads
from pitchroll.pavement.fleet.schema import Case, Fleet, FleetEntry
from pitchroll.road.profile import RoadProfile


@dataclass(frozen=True)
class Passage:
    """One vehicle type at one payload and speed on the road, with its weight.

    Attributes
    ----------
    entry : int
        Index of the type in the fleet.
    label : str
        The type's label.
    case : Case
    loads : WheelLoads
    result : Result
        The solution (:func:`case_solver`): its statistics, and its force history only when
        the run kept it (``run_fleet(keep_histories=True)``); the rates are always dropped.
    """

    entry: int
    label: str
    case: Case
    loads: WheelLoads
    result: Result


@dataclass(frozen=True)
class FleetRun:
    """Every passage of a fleet on one profile.

    Attributes
    ----------
    fleet : Fleet
    profile : RoadProfile
    passages : tuple of Passage
    boundary : str
    footprint_m : float or None
        The footprint asked for (None: the solver's default).
    """

    fleet: Fleet
    profile: RoadProfile
    passages: tuple[Passage, ...]
    boundary: str
    footprint_m: float | None

    @property
    def warnings(self) -> tuple[str, ...]:
        """The solver's one-line warnings, once each."""
        return tuple(dict.fromkeys(w for p in self.passages for w in p.result.warnings))


def case_solver(entry: FleetEntry) -> str:
    """The solver of a fleet type: ``"spectral"`` (exact, the default), or ``"nonlinear"`` for
    a vehicle with a nonlinear suspension element
    (:func:`pitchroll.vehicles.suspension.is_nonlinear`), the only solver that takes one."""
    from pitchroll.vehicles.suspension import is_nonlinear

    return "nonlinear" if is_nonlinear(entry.description.description) else "spectral"


def solve_case(profile: RoadProfile, entry: FleetEntry, case: Case, *,
               boundary: str = "closed", footprint_m: float | None = None) -> Result:
    """The solution of one type at one payload and speed, with force histories.

    The type's one vehicle description (:attr:`FleetEntry.description`) loaded by the payload
    rule every consumer shares (:func:`pitchroll.pavement.damage.payload.loaded_description`:
    Eq D8 for the seed's two-contact models, Eq D13 for a whole vehicle, its heaviest body
    carrying the payload), solved by :func:`pitchroll.solvers.solve.analyze` with the type's
    solver (:func:`case_solver`: spectral, or nonlinear for a suspension with leaf friction,
    an air spring or bump stops).

    Parameters
    ----------
    profile : RoadProfile
    entry : FleetEntry
    case : Case
    boundary : {"closed", "lead-in", "periodic"}
    footprint_m : float, optional
        Tire footprint [m]; None keeps the vehicle's.
    """
    from pitchroll.pavement.damage.payload import loaded_description
    from pitchroll.solvers.solve import analyze

    try:
        vehicle = loaded_description(entry.description, case.payload_factor,
                                     entry.payload_fraction, distribution=entry.distribution)
        result = analyze(profile, vehicle, case.speed_m_s, boundary=boundary,
                         footprint_m=footprint_m, histories=True, solver=case_solver(entry))
    except PitchrollError as exc:  # name the fleet's type: the file's entry is the cause
        text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if text.startswith(f"{profile.source}: "):
            text = text[len(profile.source) + 2:]
        raise type(exc)(f"{profile.source}: fleet type '{entry.label}' at "
                        f"{case.speed_m_s * 3.6:.4g} km/h: {text}") from None
    return replace(result, rate_N_per_s=None)  # the rates are not needed: free their memory


def run_fleet(profile: RoadProfile, fleet: Fleet, *, boundary: str = "closed",
              footprint_m: float | None = None, workers: int | None = None,
              keep_histories: bool = False) -> FleetRun:
    """Solve every type, payload and speed of `fleet` on `profile` and map the loads (F1).

    Parameters
    ----------
    profile : RoadProfile
    fleet : Fleet
    boundary : {"closed", "lead-in", "periodic"}
    footprint_m : float, optional
        Tire footprint [m] (None: the solver's default).
    workers : int, optional
        Threads solving cases at once (default: the machine's cores); the FFTs release
        the interpreter lock.
    keep_histories : bool
        Keep each result's force history besides its loads on the road (twice the memory);
        by default the results keep their statistics only.
    """
    jobs = [(i, e, c) for i, e in enumerate(fleet.entries) for c in e.cases]
    _check_work(profile, fleet, len(jobs))
    needs_two = [e.label for e in fleet.entries if max(e.description.wheel_track) == 2]
    if needs_two and profile.n_tracks < 2:
        raise OptionError(
            f"{profile.source}: one track, but '{needs_two[0]}' runs on two wheel paths; use "
            "a two-track profile or pitch-plane vehicles (bicycle, quarter)"
        )

    def one(job: tuple[int, FleetEntry, Case]) -> Passage:
        i, e, c = job
        result = solve_case(profile, e, c, boundary=boundary, footprint_m=footprint_m)
        loads = wheel_loads(result, profile.x0_m)
        if not keep_histories:
            result = replace(result, force_N=None, distance_m=None)
        return Passage(entry=i, label=e.label, case=c, loads=loads, result=result)

    from pitchroll.base.progress import bar

    n_workers = max(1, min(workers or os.cpu_count() or 1, len(jobs)))
    name = getattr(profile, "source", "") or "road"
    with warnings.catch_warnings(record=True) as caught, \
            bar(len(jobs), f"fleet on {name.rsplit('/', 1)[-1]}", unit="case") as shown:
        warnings.simplefilter("always")  # one summary instead of one per case
        if n_workers == 1:
            passages = []
            for j in jobs:
                passages.append(one(j))
                shown.update(1)
        else:
            with ThreadPoolExecutor(n_workers) as pool:
                futures = [pool.submit(one, j) for j in jobs]
                for future in as_completed(futures):
                    future.result()  # the first failure stops the run
                    shown.update(1)
                passages = [f.result() for f in futures]
    _summarize_warnings(profile, passages, [str(w.message) for w in caught])
    return FleetRun(fleet=fleet, profile=profile, passages=tuple(passages), boundary=boundary,
                    footprint_m=footprint_m)


def _check_work(profile: RoadProfile, fleet: Fleet, n_cases: int) -> None:
    """Refuse a fleet run that would take hours or keep more loads than the memory holds
    (:func:`pitchroll.base.limits.check_work`): each case is one solve, and keeps its wheels'
    loads along the road. A nonlinear type is costed by its integration steps at its mean
    speed (:func:`pitchroll.solvers.nonlinear.planned_steps`), the others as spectral
    solves; the message names the fleet's dearest solver."""
    from pitchroll.base.limits import check_work, estimate_work

    wheels = sum(len(e.cases) * e.description.n_wheels for e in fleet.entries)
    mean_wheels = wheels / max(n_cases, 1)
    solver = ("nonlinear" if any(case_solver(e) == "nonlinear" for e in fleet.entries)
              else "spectral")
    seconds = 0.0  # the nonlinear types by their integration steps at their mean speed
    for e in fleet.entries:
        if not e.cases:
            continue
        if case_solver(e) == "nonlinear":
            from pitchroll.solvers.nonlinear import planned_seconds

            speed = float(np.mean([c.speed_m_s for c in e.cases]))
            seconds += planned_seconds(e.description, None, [profile], [speed],
                                       len(e.cases))
        else:
            seconds += estimate_work(len(e.cases), profile.n_samples, "spectral",
                                     e.description.n_wheels)
    check_work(n_cases, profile.n_samples, solver,
               f"{fleet.source}: the fleet run ({n_cases} cases on {profile.source})",
               wheels=mean_wheels, kept_bytes=3 * 8.0 * wheels * profile.n_samples,
               seconds=seconds)


def _summarize_warnings(profile: RoadProfile, passages: Sequence[Passage],
                        messages: Sequence[str]) -> None:
    """Warn once per kind: lift-off summed over the cases, every other message once."""
    from pitchroll.base.warn import emit

    lifted = [(float(np.max(p.result.lift_off_fraction)), p) for p in passages
              if p.result.lift_off_fraction is not None and np.any(p.result.lift_off_fraction > 0)]
    if lifted:
        worst, p = max(lifted, key=lambda t: t[0])
        linear = any(q.result.solver != "nonlinear" for _, q in lifted)
        emit(f"{profile.source}: the wheels leave the road in {len(lifted)} of {len(passages)} "
             f"fleet cases (up to {worst:.2%} of the time, '{p.label}' at "
             f"{p.case.speed_m_s * 3.6:.4g} km/h): "
             + ("the linear model pulls on the road there; those loads count as 0 in the "
                "aggregate force" if linear else
                "the nonlinear solver's tires push only, so those loads are 0"))
    for m in dict.fromkeys(m for m in messages if "leave the road" not in m):
        emit(m)
