"""Pavement life along the road: Miner's damage per day of a fleet's passages, dynamic and static.

The fleet's passages and their loads on the road are those of the fleet map
(:func:`pitchroll.pavement.fleet.cases.run_fleet`: one solution per vehicle type, payload
and speed, the spectral solver's or, for a nonlinear suspension, the nonlinear solver's;
(F1) of :mod:`pitchroll.pavement.fleet.loads`); no force is computed again.

Damage per day (L1)
    At road position x of wheel path p, passage i (a type, payload and speed, w_i passages per
    day) has the strain history of (S2) (:mod:`pitchroll.pavement.strain_map`), counted by
    rainflow (R1) into cycles of ranges e_ij (:mod:`pitchroll.pavement.cycles`). Miner's rule
    (R2) sums their damage over the day:

        D_f(x, p) = max over the points d of p of sum_i w_i sum_j c_ij / N_f(e_ij)       (L1)

    for fatigue (N_f of (T2) or (T4), :mod:`pitchroll.pavement.transfer`, at the bottom of
    the asphalt), and D_r the same for rutting (N_d of (T3), on top of the subgrade); the
    points d of a wheel path are its centre line and each dual tire's centre line
    ((C3) of :mod:`pitchroll.pavement.contacts`), the most damaged one counting.
Life (L2)
    Damage 1 fails the pavement; at D per day that takes 1 / (365.25 D) years:

        life(x, p) = 1 / (365.25 max(D_f, D_r))   [years]                              (L2)

    the shorter of the fatigue and the rutting life governing.
Static against dynamic (L3)
    The same with every wheel at its static load gives the static life, the road's life if
    it were smooth (the same at every x); the ratio life / static life per position says
    where the profile, not the traffic, shortens the pavement's life (1 everywhere on a
    perfectly flat road).

Where the model stops
    Linear elastic layers under quasi-static loads: no viscoelasticity, so no dependence of
    the asphalt's modulus on temperature, speed or loading time (unless the user sets the
    modulus of a structure per case), no inertia of the pavement, no damage feedback (the
    moduli do not fall as damage grows, the profile does not change as the road ruts and
    cracks), no lateral wander (every wheel runs on its wheel path's centre line, as in the
    fleet map), and the transfer functions' own calibration (MS-1: 20 % of the wheel path
    cracked, a 12.7 mm rut). The next step is a viscoelastic moving-load model: the
    continuum finite-layer approach of 3D-Move (Siddharthan, Yao and Sebaaly 1998), Al-Qadi's
    three-dimensional finite-element moving-load models, or Cebon's (1999) moving-load
    pavement models, with damage feeding back into the moduli as in Collop and Cebon's
    (1995) whole-life pavement model.

References
----------
.. [Cebon1999] D. Cebon, "Handbook of Vehicle-Road Interaction", Swets & Zeitlinger,
   Lisse (1999).
.. [Collop1995] A. C. Collop and D. Cebon, "A model of whole-life flexible pavement
   performance", Proc. IMechE Part C 209 (1995) 389-407.
.. [Siddharthan1998] R. V. Siddharthan, J. Yao and P. E. Sebaaly, "Pavement strain from moving
   dynamic 3D load distribution", J. Transp. Eng. 124 (1998) 557-566 (the basis of 3D-Move).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from pitchroll.base.errors import OptionError
from pitchroll.pavement.contacts import (
    CONTACT_MODES,
    DEFAULT_CONTACT_RADIUS_M,
    PassageTires,
    Tire,
    check_contact,
    evaluation_offsets_m,
    passage_tires,
)
from pitchroll.pavement.cycles import Cycles, history_damage
from pitchroll.pavement.fleet.cases import FleetRun
from pitchroll.pavement.fleet.statistics import common_range
from pitchroll.pavement.influence import (
    InfluenceTable,
    ResponseModel,
    check_table_work,
    influence_table,
)
from pitchroll.pavement.strain_map import KINDS, HistoryPlan, history_plan, sequences
from pitchroll.pavement.transfer import FATIGUE_MODELS, PowerLaw, damage_law, rutting_law

FArray = NDArray[np.float64]

#: Days of a year in (L2) [-].
DAYS_PER_YEAR = 365.25
#: Share of the map's positions (all wheel paths) that are the shortest-lived [-].
SHORTEST_FRACTION = 0.01
#: Shortest-lived positions closer than this form one stretch [m].
STRETCH_MERGE_M = 5.0

#: Where the model stops, said in every summary.
LIMITS = (
    "linear elastic layers under quasi-static loads (Burmister): no viscoelasticity, no "
    "temperature, speed or loading-time dependence of the asphalt modulus (one modulus per "
    "structure), no pavement inertia, no damage feedback (moduli and profile do not change "
    "with damage), no lateral wander; transfer functions as calibrated (MS-1: 20 % of the "
    "wheel path cracked, a 12.7 mm rut). Next step: a viscoelastic moving-load model "
    "(3D-Move, Siddharthan, Yao and Sebaaly 1998; Al-Qadi's finite-element moving-load "
    "models; Cebon 1999) with damage feeding back into the moduli (Collop and Cebon 1995)"
)


@dataclass(frozen=True)
class LifeMap:
    """Damage per day and life per wheel path and road position, (L1)-(L3).

    Attributes
    ----------
    x_m : ndarray, shape (n_x,)
        Road positions [m].
    wheel_paths : tuple of int
    fatigue_damage_per_day, rutting_damage_per_day : ndarray, shape (n_paths, n_x)
        D_f and D_r of (L1) [1/day].
    static_fatigue_damage_per_day, static_rutting_damage_per_day : ndarray, shape (n_paths,)
        The same with static loads [1/day].
    offsets_m : tuple of float
        The points of each wheel path evaluated, outward of its centre line [m].
    fatigue_model : str
    contact : str
    contact_radius_m : float or None
    source, boundary : str
    structure : dict
        The structure's description.
    periodic : bool
    """

    x_m: FArray
    wheel_paths: tuple[int, ...]
    fatigue_damage_per_day: FArray
    rutting_damage_per_day: FArray
    static_fatigue_damage_per_day: FArray
    static_rutting_damage_per_day: FArray
    offsets_m: tuple[float, ...]
    fatigue_model: str
    contact: str
    contact_radius_m: float | None
    source: str = "<array>"
    boundary: str = "closed"
    structure: dict[str, Any] = field(default_factory=dict)
    periodic: bool = False

    @property
    def dx_m(self) -> float:
        """Spacing of the positions [m]."""
        return float(self.x_m[1] - self.x_m[0]) if self.x_m.size > 1 else float("nan")

    @staticmethod
    def _years(damage_per_day: FArray) -> FArray:
        with np.errstate(divide="ignore"):
            return np.asarray(1.0 / (DAYS_PER_YEAR * damage_per_day), dtype=float)

    @property
    def life_years(self) -> FArray:
        """(L2) [years], shape (n_paths, n_x) (infinite where nothing damages)."""
        return self._years(np.maximum(self.fatigue_damage_per_day, self.rutting_damage_per_day))

    @property
    def static_life_years(self) -> FArray:
        """(L3): the life with static loads [years], shape (n_paths,)."""
        return self._years(np.maximum(self.static_fatigue_damage_per_day,
                                      self.static_rutting_damage_per_day))

    @property
    def life_ratio(self) -> FArray:
        """Life over static life [-], shape (n_paths, n_x)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.asarray(self.life_years / self.static_life_years[:, None], dtype=float)

    @property
    def governing(self) -> NDArray[np.str_]:
        """Which mode fails first at each position (``fatigue`` or ``rutting``)."""
        return np.where(self.fatigue_damage_per_day >= self.rutting_damage_per_day,
                        "fatigue", "rutting")

    def table(self) -> Any:
        """The map as a long ``pandas.DataFrame`` with the columns of ``life.csv``: ``x_m,
        wheel_path, fatigue_damage_per_day, rutting_damage_per_day, life_years,
        static_life_years, life_ratio`` (names from the glossary,
        :mod:`pitchroll.base.names`)."""
        import pandas as pd

        from pitchroll.base.names import QUANTITIES

        n_p, n_x = self.fatigue_damage_per_day.shape
        columns = {
            "x": np.tile(self.x_m, n_p),
            "wheel_path": np.repeat(np.array(self.wheel_paths, dtype=int), n_x),
            "fatigue_damage": self.fatigue_damage_per_day.ravel(),
            "rutting_damage": self.rutting_damage_per_day.ravel(),
            "life": self.life_years.ravel(),
            "static_life": np.repeat(self.static_life_years, n_x),
            "life_ratio": self.life_ratio.ravel(),
        }
        return pd.DataFrame({QUANTITIES[k].column: v for k, v in columns.items()})


def response_tables(model: ResponseModel, tires: Sequence[PassageTires], contact: str,
                    radius_m: float | None, max_wheel_load_N: float
                    ) -> dict[float | None, InfluenceTable]:
    """The influence tables a fleet needs: one per tire pressure (``load``) or one for the
    fixed radius (key None)."""
    if contact == "fixed-radius":
        return {None: influence_table(model, radius_m=radius_m)}
    pressures = sorted({t.pressure_Pa for pt in tires for t in pt.tires})
    # the work bounded before it starts: timed on one load, refused past the limit
    check_table_work(model, len(pressures), DEFAULT_CONTACT_RADIUS_M)
    return {p: influence_table(model, pressure_Pa=p, max_tire_load_N=max_wheel_load_N)
            for p in pressures}


def life_map(run: FleetRun, model: ResponseModel, *, contact: str = "load",
             radius_m: float | None = None, fatigue_model: str = "asphalt-institute",
             tables: dict[float | None, InfluenceTable] | None = None) -> LifeMap:
    """Damage per day and life of every wheel path and road position, (L1)-(L3).

    Parameters
    ----------
    run : FleetRun
        The fleet's passages with their loads on the road; its fleet gives counts per day.
    model : ResponseModel
        The pavement (:func:`pitchroll.pavement.influence.response_model` of a structure).
    contact : {"load", "fixed-radius"}
        (C1): the contact area follows each tire's load at its pressure, or its radius is
        `radius_m`.
    radius_m : float, optional
        The fixed radius [m] (default
        :data:`~pitchroll.pavement.contacts.DEFAULT_CONTACT_RADIUS_M`).
    fatigue_model : {"asphalt-institute", "mepdg"}
        (T2) or (T4).
    tables : dict, optional
        Influence tables already made (:func:`response_tables`).

    Returns
    -------
    LifeMap
    """
    if run.fleet.per != "day":
        raise OptionError(f"{run.fleet.source}: the life needs passages per day: give every "
                          "[[fleet.vehicle]] a count, not a share")
    if fatigue_model not in FATIGUE_MODELS:
        raise OptionError(f"--fatigue-model must be one of {', '.join(FATIGUE_MODELS)}, got "
                          f"{fatigue_model!r}")
    radius = check_contact(contact, radius_m)
    passages = run.passages
    lo, hi = common_range(passages)
    n_x = hi - lo
    p0 = passages[0].loads
    x = np.asarray(p0.x0_m + p0.dx_m * np.arange(lo, hi), dtype=float)
    paths = tuple(sorted({t for p in passages for t in p.loads.track}))
    all_tires = [passage_tires(p) for p in passages]
    offsets = evaluation_offsets_m(all_tires)
    biggest = max(max(float(np.max(p.loads.load_N)), float(np.max(p.loads.static_load_N)))
                  for p in passages)
    if not math.isfinite(biggest):
        raise OptionError(f"{run.profile.source}: the loads on the road are not finite")
    max_load = max(biggest, 1.0) * 1.01
    tabs = tables if tables is not None else response_tables(model, all_tires, contact,
                                                             radius, max_load)

    def table_of(tire: Tire) -> InfluenceTable:
        return tabs[None] if contact == "fixed-radius" else tabs[tire.pressure_Pa]

    laws: dict[str, PowerLaw] = {
        "fatigue": damage_law(fatigue_model, modulus_Pa=model.asphalt_modulus_Pa,
                              thickness_m=model.asphalt_thickness_m,
                              air_voids=model.air_voids, binder_volume=model.binder_volume),
        "rutting": rutting_law(),
    }
    dynamic = {k: np.zeros((len(paths), len(offsets), n_x)) for k in KINDS}
    static = {k: np.zeros((len(paths), len(offsets))) for k in KINDS}
    plans: dict[Any, tuple[HistoryPlan | None, float]] = {}
    cache: dict[Any, Cycles] = {}
    ranges: dict[Any, FArray] = {}  # per vehicle type and payload: each wheel's loads (S4)
    for passage in passages:
        kind_of = (passage.entry, np.asarray(passage.loads.static_load_N, float).tobytes())
        s = lo - passage.loads.first_index
        window = passage.loads.load_N[:, max(0, s - 200): s + n_x + 200]
        here = np.column_stack([window.min(axis=1), window.max(axis=1)])
        if passage.loads.periodic:
            here = np.column_stack([passage.loads.load_N.min(axis=1),
                                    passage.loads.load_N.max(axis=1)])
        old = ranges.get(kind_of)
        ranges[kind_of] = here if old is None else np.column_stack(
            [np.minimum(old[:, 0], here[:, 0]), np.maximum(old[:, 1], here[:, 1])])
    from pitchroll.base.progress import bar

    with bar(len(passages), f"life on {str(run.profile.source).rsplit('/', 1)[-1]}",
             unit="case") as shown:
        for passage, tires in zip(passages, all_tires, strict=True):
            _passage_damage(passage, tires, paths, offsets, lo, n_x, table_of, ranges, plans,
                            cache, laws, dynamic, static)
            shown.update(1)
    return LifeMap(
        x_m=x, wheel_paths=paths,
        fatigue_damage_per_day=dynamic["fatigue"].max(axis=1),
        rutting_damage_per_day=dynamic["rutting"].max(axis=1),
        static_fatigue_damage_per_day=static["fatigue"].max(axis=1),
        static_rutting_damage_per_day=static["rutting"].max(axis=1),
        offsets_m=offsets, fatigue_model=fatigue_model, contact=contact,
        contact_radius_m=radius, source=run.profile.source, boundary=run.boundary,
        structure=dict(model.description), periodic=run.boundary == "periodic")



def _passage_damage(passage: Any, tires: Any, paths: Any, offsets: Any, lo: int, n_x: int,
                    table_of: Any, ranges: dict[Any, FArray], plans: dict[Any, Any],
                    cache: dict[Any, Cycles], laws: dict[str, PowerLaw],
                    dynamic: dict[str, FArray], static: dict[str, FArray]) -> None:
    """Add one passage's damage per day, dynamic and static, at every wheel path, offset and
    position (the loop body of :func:`life_map`)."""
    loads = passage.loads
    statics = np.asarray(loads.static_load_N, dtype=float)
    start = lo - loads.first_index
    weight = float(passage.case.weight)
    for ip, path in enumerate(paths):
        if path not in tires.paths:
            continue
        for io, delta in enumerate(offsets):
            for kind in KINDS:
                key: Any = (passage.entry, statics.tobytes(), path, delta, kind)
                if key not in plans:
                    plan = history_plan(tires, path, delta, kind, table_of, statics,
                                        ranges[(passage.entry, statics.tobytes())])
                    d_static = 0.0 if plan is None else float(history_damage(
                        sequences(plan, statics[:, None], 0, 1, loads.dx_m, True),
                        laws[kind], cache)[0])
                    plans[key] = (plan, d_static)
                plan, d_static = plans[key]
                if plan is None:
                    continue
                seq = sequences(plan, loads.load_N, start, n_x, loads.dx_m,
                                loads.periodic)
                dynamic[kind][ip, io] += weight * history_damage(seq, laws[kind], cache)
                static[kind][ip, io] += weight * d_static


def shortest_stretches(lmap: LifeMap, fraction: float = SHORTEST_FRACTION,
                       merge_m: float = STRETCH_MERGE_M) -> list[dict[str, Any]]:
    """The shortest-lived stretches: the positions among the shortest-lived `fraction` of the
    map (all wheel paths), merged per wheel path when closer than `merge_m`, shortest first.

    Returns
    -------
    list of dict
        ``rank, wheel_path, start_m, end_m, length_m, shortest_life_years, at_m,
        life_ratio, governing``.

    Examples
    --------
    A road that lasts 20 years by fatigue, but half as long over 2 m of it (D doubled):

    >>> x = 0.1 * np.arange(1000)
    >>> fatigue = np.full((1, 1000), 1 / (20 * DAYS_PER_YEAR))
    >>> fatigue[0, 500:520] *= 2
    >>> lmap = LifeMap(x, (1,), fatigue, fatigue / 10, fatigue[:, 0], fatigue[:, 0] / 10,
    ...                (0.0,), "asphalt-institute", "load", None)
    >>> worst = shortest_stretches(lmap)[0]
    >>> round(worst["start_m"], 9), round(worst["end_m"], 9), round(worst["shortest_life_years"], 9)
    (50.0, 51.9, 10.0)
    >>> round(worst["life_ratio"], 9), worst["governing"]
    (0.5, 'fatigue')
    """
    life = lmap.life_years
    finite = life[np.isfinite(life)]
    if finite.size == 0:
        return []
    threshold = float(np.quantile(finite, fraction))
    ratio = lmap.life_ratio
    governing = lmap.governing
    out: list[dict[str, Any]] = []
    gap = max(1, int(round(merge_m / lmap.dx_m))) if lmap.x_m.size > 1 else 1
    for ip, path in enumerate(lmap.wheel_paths):
        cells = np.flatnonzero(life[ip] <= threshold)
        if cells.size == 0:
            continue
        breaks = np.flatnonzero(np.diff(cells) > gap)
        for run_ in np.split(cells, breaks + 1):
            k = int(run_[np.argmin(life[ip, run_])])
            out.append({
                "wheel_path": int(path), "start_m": float(lmap.x_m[run_[0]]),
                "end_m": float(lmap.x_m[run_[-1]]),
                "length_m": float(lmap.x_m[run_[-1]] - lmap.x_m[run_[0]] + lmap.dx_m),
                "shortest_life_years": float(life[ip, k]), "at_m": float(lmap.x_m[k]),
                "life_ratio": float(ratio[ip, k]), "governing": str(governing[ip, k]),
            })
    out.sort(key=lambda s: s["shortest_life_years"])
    for rank, s in enumerate(out, start=1):
        s["rank"] = rank
    return [{"rank": s.pop("rank"), **s} for s in out]


def summary(lmap: LifeMap, fleet: Any = None) -> dict[str, Any]:
    """The life map reduced to its answers: the shortest life and where, the median ratio,
    the static lives, the shortest stretches, the structure, the fleet and where the model
    stops."""
    life = lmap.life_years
    ip, ix = np.unravel_index(int(np.argmin(life)), life.shape)
    ratio = lmap.life_ratio
    stretches = shortest_stretches(lmap)
    out: dict[str, Any] = {
        "profile": lmap.source,
        "boundary": lmap.boundary,
        "x_range_m": [float(lmap.x_m[0]), float(lmap.x_m[-1])],
        "dx_m": lmap.dx_m,
        "wheel_paths": list(lmap.wheel_paths),
        "shortest_life_years": float(life[ip, ix]),
        "shortest_life_at_m": float(lmap.x_m[ix]),
        "shortest_life_wheel_path": int(lmap.wheel_paths[ip]),
        "shortest_life_governing": str(lmap.governing[ip, ix]),
        "life_ratio_at_shortest": float(ratio[ip, ix]),
        "median_life_ratio": float(np.median(ratio)),
        "lowest_life_ratio": float(np.min(ratio)),
        "static_life_years": {str(p): float(v) for p, v in
                              zip(lmap.wheel_paths, lmap.static_life_years, strict=True)},
        "static_governing": {str(p): ("fatigue" if f >= r else "rutting") for p, f, r in zip(
            lmap.wheel_paths, lmap.static_fatigue_damage_per_day,
            lmap.static_rutting_damage_per_day, strict=True)},
        "median_life_years": float(np.median(life)),
        "fatigue_model": lmap.fatigue_model,
        "contact": lmap.contact,
        "contact_radius_m": lmap.contact_radius_m,
        "evaluation_offsets_m": list(lmap.offsets_m),
        "shortest_stretches": stretches[:10],
        "stretches": len(stretches),
        "structure": lmap.structure,
        "limits": LIMITS,
        "units": {"shortest_life_years": "years", "static_life_years": "years",
                  "median_life_years": "years", "shortest_life_at_m": "m",
                  "x_range_m": "m", "dx_m": "m", "contact_radius_m": "m",
                  "evaluation_offsets_m": "m", "start_m": "m", "end_m": "m",
                  "length_m": "m", "at_m": "m", "life_ratio": "-",
                  "median_life_ratio": "-", "lowest_life_ratio": "-",
                  "life_ratio_at_shortest": "-"},
    }
    if fleet is not None:
        out["fleet"] = fleet.to_dict()
    return out


__all__ = ["CONTACT_MODES", "DAYS_PER_YEAR", "LIMITS", "LifeMap", "life_map",
           "response_tables", "shortest_stretches", "summary"]
