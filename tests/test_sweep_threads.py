"""A seed sweep's numbers do not depend on the machine's cores nor on other sweeps running at
once: the beta sweep's statistics (blocks of bins x betas on threads, summed in the bins'
order), its lift-off check (blocks of betas on up to ``CHECK_THREADS`` threads, beside the
statistics) and a grid without beta, with ``os.cpu_count`` taken as 1, 2 and 4, and from
three threads at once, equal bit for bit (the same arithmetic in the same order, whatever
thread does it)."""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from pitchroll.road.synthetic import synthesize
from pitchroll.runs import sweep_lift
from pitchroll.runs.sweep import STATS_BINS, run_sweep
from pitchroll.vehicles.two_contact import preset

# 20,001 samples: 10,001 bins, three blocks of STATS_BINS; 24 betas: six blocks of the check
ROAD = synthesize(1000.0, 0.05, iso_class="D", seed=4, band_cycles_per_m=(0.01, 3.0))
BETAS = list(np.linspace(0.0, 0.3, 24))
CASES = [  # symmetric (the half-sum split) and not; periodic statistics and histories
    (0.5, "periodic", {"beta": BETAS}),
    (0.42, "lead-in", {"beta": BETAS}),
    (0.5, "closed", {"alpha": [0.4, 0.5], "beta": BETAS[::3]}),
    (0.5, "periodic", {"suspension_damping_1": [5e3, 1e4, 2e4]}),
]


def numbers(alpha: float, boundary: str, grid: dict) -> list[np.ndarray]:
    vehicle = preset("seed-truck-axle").with_values(alpha=alpha)
    s = run_sweep([ROAD], vehicle, "axle", [80 / 3.6, 50 / 3.6], grid, boundary=boundary)
    assert s.lift_off_fraction is not None
    return [s.force_std_N, s.rate_std_N_per_s, s.lift_off_fraction]


def test_the_case_uses_blocks_on_threads() -> None:
    assert ROAD.n_samples // 2 + 1 > 2 * STATS_BINS
    assert len(BETAS) > 2 * sweep_lift.BETAS_PER_CHECK


@pytest.mark.parametrize(("alpha", "boundary", "grid"), CASES)
def test_the_same_numbers_on_1_2_and_4_cores(alpha: float, boundary: str, grid: dict,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    runs = []
    for cores in (1, 2, 4):
        monkeypatch.setattr(os, "cpu_count", lambda cores=cores: cores)
        runs.append(numbers(alpha, boundary, grid))
    lifted = runs[0][2]
    assert np.any(lifted > 0) and np.any(lifted < np.max(lifted))  # the check has work
    for other in runs[1:]:
        for a, b in zip(runs[0], other, strict=True):
            np.testing.assert_array_equal(a, b)


def test_sweeps_from_several_threads_at_once() -> None:
    alone = [numbers(*case) for case in CASES[:3]]
    with ThreadPoolExecutor(3) as pool:
        together = list(pool.map(lambda case: numbers(*case), CASES[:3] * 2))
    for want, got in zip(alone * 2, together, strict=True):
        for a, b in zip(want, got, strict=True):
            np.testing.assert_array_equal(a, b)
