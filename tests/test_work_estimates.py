"""The work estimates that refuse a run of hours before it starts (base/limits.py): the
nonlinear solver's by the integration steps it takes, counted against the integrator's own
count; the sweeps' by what they solve. Counted, never timed (the seconds per step and per
solve are measured in benchmarks/bench_estimates.py)."""

from __future__ import annotations

from unittest import mock

import numpy as np
import pytest

from pitchroll.base.errors import OptionError
from pitchroll.base.limits import MAX_WORK_SECONDS, SOLVE_COST_S, estimate_work, step_seconds
from pitchroll.road.synthetic import synthesize
from pitchroll.runs import vehicle_sweep
from pitchroll.runs.sweep import work_seconds
from pitchroll.solvers import nonlinear
from pitchroll.solvers.nonlinear_integrator import substeps_for
from pitchroll.solvers.nonlinear_system import vehicle_system
from pitchroll.solvers.solve import analyze
from pitchroll.vehicles.assembly import assemble
from pitchroll.vehicles.loading import load, load_whole_vehicle
from pitchroll.vehicles.two_contact import preset


@pytest.fixture(scope="module")
def road():  # type: ignore[no-untyped-def]
    return synthesize(1023 * 0.05, 0.05, iso_class="B", seed=1)


@pytest.mark.parametrize("name,model", [("city-bus", None), ("vbi2d-2a3", None),
                                        ("seed-truck-axle", "axle"),
                                        ("seed-truck-axle", "quarter")])
def test_planned_steps_are_the_integrators_least(name: str, model: str | None, road) -> None:  # type: ignore[no-untyped-def]
    """The steps planned are the warm-up and one loop at the integrator's substeps: what it
    drives when the first loop repeats (as it does here), to the few samples by which the
    boundary's loop differs from the profile's."""
    vehicle = load(name, model=model) if model else load(name)
    driven: list[int] = []
    original = nonlinear._drive_elements

    def counted(*args):  # type: ignore[no-untyped-def]
        driven.append(int(args[13]) * int(args[15]))  # samples run x substeps
        return original(*args)

    with mock.patch.object(nonlinear, "_drive_elements", counted):
        analyze(road, vehicle, 20.0, solver="nonlinear", histories=False)
    steps, dof = nonlinear.planned_steps(vehicle, model, road.n_samples, road.dx_m, 20.0)
    assert len(driven) == 2  # the warm-up and one loop that repeats
    assert driven[0] > driven[1]  # a short road: the warm-up is most of the work
    assert steps == pytest.approx(sum(driven), rel=1e-2)
    assert dof == vehicle.M.shape[0]


def test_planned_steps_of_a_seed_model_are_its_contact_systems() -> None:
    """A two-contact model: the substeps of its own system (Eqs 1-5), the warm-up of its
    slowest mode."""
    v = preset("seed-truck-axle")
    system = vehicle_system(v, "axle")
    steps, dof = nonlinear.planned_steps(v, "axle", 1000, 0.05, 20.0)
    sub = substeps_for(system, 0.05, 20.0)
    warm = np.ceil(20.0 * np.log(1.0 / nonlinear.WARM_UP_DECAY)
                   / system.slowest_decay_rate() / 0.05)
    assert steps == sub * (1000 + warm)
    assert dof == 4
    lead_in, _ = nonlinear.planned_steps(v, "axle", 1000, 0.05, 20.0, periodic=False)
    assert lead_in == sub * 1000


def test_a_nonlinear_whole_vehicle_sweep_of_hours_is_refused(road) -> None:  # type: ignore[no-untyped-def]
    """The 3-D tractor-semitrailer's slowest mode makes its warm-up some 20 km of road: a
    nonlinear sweep of 3000 speeds on a 51 m road takes about an hour and a quarter (1.3 s a
    point measured), where the estimate by samples said 48 s."""
    base = assemble(load_whole_vehicle("vbi2d-2a3-3d"))
    speeds = list(np.linspace(10.0, 30.0, 3000))
    with pytest.raises(OptionError, match="would take about"):
        vehicle_sweep._check_work([road], speeds, {}, "nonlinear", base, "closed")
    vehicle_sweep._check_work([road], speeds[:10], {}, "nonlinear", base, "closed")
    old = estimate_work(3000, road.n_samples, "nonlinear", base.n_wheels)
    assert old < 0.02 * MAX_WORK_SECONDS  # what the samples alone said


def test_a_sweep_of_alpha_and_beta_costs_its_points(road) -> None:  # type: ignore[no-untyped-def]
    """A swept beta's points share one solve, but each costs its own statistics and
    lift-off check: 50 alphas x 20 betas were estimated at a tenth of the points' solves
    (0.03 s for 0.29 s measured at 2^10 samples)."""
    v = preset("seed-truck-axle")
    grid = {"alpha": list(np.linspace(0.3, 0.7, 50)), "beta": list(np.linspace(0.1, 2, 20))}
    seconds = work_seconds([road], v, "axle", [22.2], grid)
    per_point, _ = SOLVE_COST_S["seed-sweep-beta"]
    assert seconds >= 1000 * per_point
    solves = work_seconds([road], v, "axle", [22.2], {"alpha": grid["alpha"]})
    assert seconds == pytest.approx(solves + estimate_work(1000, road.n_samples,
                                                           "seed-sweep-beta", 2))
    assert step_seconds(1e6, 4) == pytest.approx(1e6 * (2.5e-7 + 16e-8))
