"""The work estimates against the work: each cost of ``pitchroll.base.limits`` (the
seconds a run is refused or announced by, before it starts) held against runs measured in
this process.

- two-contact sweeps (:func:`pitchroll.runs.sweep.work_seconds`): a swept beta (its points
  share one solve), alpha x beta, alpha alone, speeds (axle and quarter car);
- whole-vehicle sweeps over speeds, spectral and linearised
  (``SOLVE_COST_S["spectral"]``, ``["linearised"]``);
- the nonlinear solver (:func:`pitchroll.solvers.nonlinear.planned_steps` x
  :func:`pitchroll.base.limits.step_seconds`) for the seed's models and whole vehicles.

Each at 2^10, 2^14 and (where it is quick) 2^17 samples; the ratio measured / estimated
should lie near 1 (the costs are rounded to the fast side: a little above 1 is the rule).

Run: ``.venv/bin/python benchmarks/bench_estimates.py``.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from pitchroll.base.limits import estimate_work, step_seconds
from pitchroll.road.synthetic import synthesize
from pitchroll.runs.sweep import run_sweep, work_seconds
from pitchroll.solvers.nonlinear import planned_steps
from pitchroll.solvers.solve import analyze
from pitchroll.vehicles.loading import load, load_whole_vehicle
from pitchroll.vehicles.two_contact import preset


def timed(func: Callable[[], Any]) -> float:
    """Seconds of the second of two calls (the first warms caches and compiled code)."""
    func()
    t0 = time.perf_counter()
    func()
    return time.perf_counter() - t0


def line(name: str, n: int, measured: float, estimated: float) -> None:
    print(f"  {name:34s} {n:7d} samples  measured {measured:8.3f} s  estimated "
          f"{estimated:8.3f} s  ratio {measured / estimated:5.2f}", flush=True)


def main() -> None:
    warnings.simplefilter("ignore")
    roads = {n: synthesize((n - 1) * 0.05, 0.05, iso_class="B", seed=1)
             for n in (2**10, 2**14, 2**17)}
    axle = preset("seed-truck-axle")
    betas = list(np.linspace(0.1, 2.0, 20))
    alphas = list(np.linspace(0.3, 0.7, 50))
    two_contact = [
        ("axle: 200 betas", "axle", [22.2], {"beta": list(np.linspace(0.1, 2.0, 200))}),
        ("axle: 50 alphas x 20 betas", "axle", [22.2], {"alpha": alphas, "beta": betas}),
        ("axle: 200 alphas", "axle", [22.2], {"alpha": list(np.linspace(0.3, 0.7, 200))}),
        ("axle: 100 speeds", "axle", list(np.linspace(3.0, 30.0, 100)), {}),
        ("quarter: 100 speeds", "quarter", list(np.linspace(3.0, 30.0, 100)), {}),
    ]
    print("two-contact sweeps (run_sweep, closed boundary)")
    for n, road in roads.items():
        for name, model, speeds, grid in two_contact:
            points = len(speeds) * int(np.prod([len(v) for v in grid.values()]))
            if n == 2**17 and points > 300:
                continue
            measured = timed(lambda: run_sweep([road], axle, model, speeds, grid))  # noqa: B023
            line(name, n, measured, work_seconds([road], axle, model, speeds, grid))
    print("whole-vehicle sweeps over speeds")
    for vname, solver in (("vbi2d-2a3-3d", "spectral"), ("city-bus", "spectral"),
                          ("rigid-2axle-steel-leaf", "linearised")):
        desc = load_whole_vehicle(vname)
        for n, road in roads.items():
            m = {2**10: 20, 2**14: 5, 2**17: 2}[n]
            speeds = list(np.linspace(15.0, 25.0, m))
            measured = timed(lambda: run_sweep([road], desc, None, speeds, {},  # noqa: B023
                                               solver=solver))  # noqa: B023
            wheels = load(vname).n_wheels
            line(f"{vname} ({solver}): {m} speeds", n, measured,
                 estimate_work(m, road.n_samples, solver, wheels))
    print("nonlinear solver (analyze; steps x seconds per step)")
    for vname, model in (("seed-truck-axle", "quarter"), ("seed-truck-axle", "axle"),
                         ("city-bus", None), ("rigid-3axle-tandem", None),
                         ("vbi2d-2a3-3d", None)):
        v = load(vname, model=model) if model else load(vname)
        for n in (2**10, 2**14):
            road = roads[n]
            measured = timed(lambda: analyze(road, v, 20.0, solver="nonlinear",  # noqa: B023
                                             histories=False))
            steps, dof = planned_steps(v, model, road.n_samples, road.dx_m, 20.0)
            line(f"{vname} {model or ''} ({dof} dof, {steps:.2g} steps)", n, measured,
                 step_seconds(steps, dof))


if __name__ == "__main__":
    main()
