"""The compiled periodic pass that ``benchmarks/bench_vehicle.py`` measures as the way to 20x
against ``lsim`` (``benchmarks/compiled_pass.py``; not used by the library) gives the
library's answer to rounding: its figures stand for the same numbers. Its independent
checks are the library's numpy pass and, through it, the plain solve of the whole system."""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path
from typing import Any
from unittest import mock

import numpy as np
import pytest

from pitchroll.road.profile import RoadProfile
from pitchroll.road.synthetic import synthesize
from pitchroll.solvers import linearised, multibody
from pitchroll.vehicles.assembly import assemble
from pitchroll.vehicles.loading import load_whole_vehicle

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import compiled_pass  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::pitchroll.base.errors.PitchrollWarning")


@pytest.fixture(scope="module")
def road() -> RoadProfile:
    return synthesize((2**13 - 1) * 0.05, 0.05, iso_class="C", seed=5)


def compiled(func: Any, *args: Any, **kwargs: Any) -> Any:
    with mock.patch.object(multibody, "_periodic_pass", compiled_pass.periodic_pass):
        return func(*args, **kwargs)


def same(a: Any, b: Any) -> None:
    np.testing.assert_allclose(a.force_std_N, b.force_std_N, rtol=1e-12)
    np.testing.assert_allclose(a.rate_std_N_per_s, b.rate_std_N_per_s, rtol=1e-12)
    np.testing.assert_allclose(a.lift_off_fraction, b.lift_off_fraction, atol=1e-3)


@pytest.mark.parametrize("name", ["vbi2d-2a3-3d", "rigid-3axle-tandem", "vbi2d-2a3-g",
                                  "city-bus"])
@pytest.mark.parametrize("boundary", ["closed", "periodic"])
def test_compiled_pass_is_the_library_pass(name: str, boundary: str, road: RoadProfile) -> None:
    """Corners, beams (the tandem's walking beams, the -g variant's), both boundaries;
    body outputs included (the cross-spectral sums)."""
    v = assemble(load_whole_vehicle(name))
    lib = multibody.analyze(road, v, 20.0, histories=False, boundary=boundary)
    got = compiled(multibody.analyze, road, v, 20.0, histories=False, boundary=boundary)
    same(got, lib)
    for a, b in zip(got.extras["bodies"], lib.extras["bodies"], strict=True):
        for key, value in b.items():
            if isinstance(value, float):
                assert a[key] == pytest.approx(value, rel=1e-10, abs=1e-12), key


def test_compiled_pass_linearised_elements_and_sweeps(road: RoadProfile) -> None:
    """A leaf spring's linearised element (the equivalent's k_e + a i w / (i w + b); the
    corners without one carry b = 0, a = 0: the stuck pack, b = 0 with a > 0, is the next
    test's), and several parameter sets at once, with inputs shared and not (a sweep of
    the wheelbase moves the wheels)."""
    v = assemble(load_whole_vehicle("rigid-2axle-steel-leaf"))
    lib = linearised.run_solver(road, v, 20.0, histories=False)
    same(compiled(linearised.run_solver, road, v, 20.0, histories=False), lib)
    desc = load_whole_vehicle("vbi2d-2a3-3d")
    for grid in ({"axle.3.suspension_stiffness": [4e5, 8e5, 1.2e6]},
                 {"axle.2.x": [2.8, 3.0, 3.2]}):
        _, lib_points = multibody.sweep_points(road, desc, 20.0, grid)
        _, got_points = compiled(multibody.sweep_points, road, desc, 20.0, grid)
        for a, b in zip(got_points, lib_points, strict=True):
            same(a, b)


def test_compiled_pass_stuck_pack_and_pivoting_fallback(road: RoadProfile) -> None:
    """A stuck pack (a linearised element with b = 0 and a > 0: a spring a for w > 0, no
    force in the mean bin), which the leaf-spring truck's run does not reach (its b = 0 kind
    has no element, a = 0); and the kernel's fallback to partial pivoting, taken in every
    bin with a changed pivot when the floor is raised past any pivot (it is taken nowhere
    on the presets at the library's floor), against the library's pass at its own floor."""
    v = assemble(load_whole_vehicle("vbi2d-2a3-3d"))
    eq = np.zeros((len(v.corner_wheels), 3))
    eq[:, 0], eq[:, 1] = 1e5, 4e5  # k_e, a; b = 0: stuck
    eq[::3, 2] = 150.0  # and some sliding ones
    stuck = dataclasses.replace(v, corner_equivalent=eq)
    lib = multibody.analyze(road, stuck, 20.0, histories=False)
    assert not np.allclose(lib.force_std_N,
                           multibody.analyze(road, v, 20.0, histories=False).force_std_N)
    same(compiled(multibody.analyze, road, stuck, 20.0, histories=False), lib)
    for name in ("vbi2d-2a3-3d", "rigid-3axle-tandem"):
        w = assemble(load_whole_vehicle(name))
        lib = multibody.analyze(road, w, 20.0, histories=False)
        with mock.patch.object(compiled_pass, "PIVOT_FLOOR", 1e3):
            got = compiled(multibody.analyze, road, w, 20.0, histories=False)
        same(got, lib)
        for a, b in zip(got.extras["bodies"], lib.extras["bodies"], strict=True):
            for key, value in b.items():
                if isinstance(value, float):
                    assert a[key] == pytest.approx(value, rel=1e-10, abs=1e-12), key


def test_compiled_pivoting_solve_is_a_pivoting_solve() -> None:
    """The fallback's solver against numpy's on complex-symmetric systems, one with a zero
    leading pivot (elimination without pivoting divides by it)."""
    rng = np.random.default_rng(3)
    for n in (1, 3, 7):
        for zero_first in (False, True):
            a = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
            a = a + a.T
            if zero_first and n > 1:
                a[0, 0] = 0.0
            b = rng.normal(size=n) + 1j * rng.normal(size=n)
            x = np.empty(n, dtype=complex)
            upper = np.triu(a)
            compiled_pass._pivoting_solve(upper, b.copy(), x)
            np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-10, atol=0)
