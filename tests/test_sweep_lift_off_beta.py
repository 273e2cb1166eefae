"""The beta sweep's lift-off check (``runs.sweep._lift_off_beta``: single-precision spectra
from the rational form, the bound's first look, reused buffers, blocks on threads) against
an independent count: each beta's force histories in double precision from the batched
4 x 4 solve of the equations of motion (:func:`pitchroll.solvers.model.reference_response`)
and numpy's inverse transform, counted sample by sample.

The two may differ only where a sample's total load lies within single-precision rounding
of zero (a few samples of a window at most); a road too smooth to lift a wheel gives 0
exactly, without a transform."""

from __future__ import annotations

import numpy as np
import pytest

from pitchroll.road.synthetic import synthesize
from pitchroll.runs import sweep_lift
from pitchroll.runs.sweep import run_sweep
from pitchroll.solvers.model import reference_response
from pitchroll.solvers.road_setup import setup
from pitchroll.vehicles.tire import footprint_factor
from pitchroll.vehicles.two_contact import preset

SPEED = 80 / 3.6
BETAS = [0.0, 0.004, 0.02, 0.1, 0.17, 0.3]


def double_precision_shares(road, vehicle, model, boundary):
    """Lift-off share of each beta and contact, from float64 histories (window of the
    boundary as the sweep takes it)."""
    tracks = setup(road, vehicle, model, SPEED, boundary=boundary).tracks
    n = tracks.shape[1]
    z = np.fft.rfft(tracks, axis=-1)
    kappa = 2 * np.pi * np.arange(z.shape[1]) / (n * road.dx_m)
    z = z * footprint_factor(kappa, vehicle.tire_footprint[0])
    static = np.array(vehicle.static_loads(model))
    out = []
    for beta in BETAS:
        h = reference_response(kappa * SPEED, vehicle.with_values(beta=beta))
        shares = []
        for c in range(2):
            hist = np.fft.irfft(h[:, c, 0] * z[0] + h[:, c, 1] * z[1], n=n)
            shares.append(np.count_nonzero(hist <= -static[c]) / n)
        out.append(shares)
    return np.array(out)


@pytest.mark.parametrize("alpha", [0.5, 0.4])
@pytest.mark.parametrize("boundary", ["closed", "periodic"])
def test_beta_lift_off_equals_a_double_precision_count(
    boundary: str, alpha: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The symmetric axle (alpha 1/2: one transform per beta, the half sum's made once)
    and an asymmetric one (two per beta)."""
    road = synthesize(3000.0, 0.05, iso_class="E", seed=7, band_cycles_per_m=(0.01, 3.0))
    vehicle = preset("seed-truck-axle").with_values(alpha=alpha)
    assert vehicle.tire_footprint[0] > 0  # the footprint's factor is part of the check
    calls: list[int] = []
    real = sweep_lift.beta_independent_sum

    def seen(coeffs):
        calls.append(real(coeffs))
        return calls[-1]

    monkeypatch.setattr(sweep_lift, "beta_independent_sum", seen)
    sweep = run_sweep([road], vehicle, "axle", [SPEED], {"beta": BETAS}, boundary=boundary)
    assert sweep.lift_off_fraction is not None
    got = sweep.lift_off_fraction[0, 0]  # (beta, contact)
    want = double_precision_shares(road, vehicle, "axle", boundary)
    n = setup(road, vehicle, "axle", SPEED, boundary=boundary).tracks.shape[1]
    assert np.all(want > 1e-3), want  # the case lifts the wheels off at every beta
    assert np.max(np.abs(got - want)) * n <= 3, (got - want) * n
    assert calls == [alpha == 0.5]  # the path the case means to test


def test_a_smooth_road_gives_zero_without_a_transform(monkeypatch: pytest.MonkeyPatch) -> None:
    """No lift-off possible: the bound decides every row, no inverse transform is made."""
    # far smoother than ISO class A (16e-6 m^3): the bound itself stays below the static load
    road = synthesize(500.0, 0.05, gd_n0_m3=1e-10, seed=3, band_cycles_per_m=(0.01, 3.0))
    calls = []
    real = np.fft.irfft

    def counted(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    betas = {"beta": [0.05, 0.1, 0.3]}  # (beta = 0, no roll inertia, lifts off even here)
    sweep_ = run_sweep([road], preset("seed-truck-axle"), "axle", [SPEED], betas)
    monkeypatch.setattr(np.fft, "irfft", counted)
    again = run_sweep([road], preset("seed-truck-axle"), "axle", [SPEED], betas)
    assert again.lift_off_fraction is not None and sweep_.lift_off_fraction is not None
    assert np.all(again.lift_off_fraction == 0.0)
    np.testing.assert_array_equal(again.force_std_N, sweep_.force_std_N)
    assert calls == []


def test_the_prefix_decides_as_the_whole_bound() -> None:
    """The bound's first look only shortens the sum: the same rows need a transform as with
    the whole bound, above and below the threshold."""
    from pitchroll.solvers.realfft import history_bound, rows_to_transform

    rng = np.random.default_rng(5)
    n = 1 << 16
    spectra = (rng.standard_normal((40, n // 2 + 1))
               + 1j * rng.standard_normal((40, n // 2 + 1))).astype(np.complex64)
    spectra *= np.exp(-np.arange(n // 2 + 1) / 3000.0)  # most magnitude at low bins
    bound = history_bound(spectra, n)
    threshold = bound * np.linspace(0.5, 1.5, 40)  # half the rows above, half below
    np.testing.assert_array_equal(rows_to_transform(spectra, n, threshold),
                                  np.flatnonzero(bound >= threshold))


def test_blas_single_limits_and_gives_back() -> None:
    from threadpoolctl import threadpool_info

    from pitchroll.base.threads import blas_single

    np.ones((4, 4)) @ np.ones((4, 4))  # numpy's BLAS loaded
    before = [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
    with blas_single():
        inside = [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
    after = [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
    assert inside and all(t == 1 for t in inside)
    assert after == before


def test_blas_single_from_overlapping_threads_gives_back_once() -> None:
    """BLAS's thread count is the process's: two threads whose blocks overlap (A enters,
    B enters, A leaves, B leaves) keep one thread until B leaves, and the setting from
    before comes back after both (not one thread for good)."""
    import threading

    from threadpoolctl import threadpool_info, threadpool_limits

    from pitchroll.base.threads import blas_single

    def blas() -> list[int]:
        return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]

    np.ones((4, 4)) @ np.ones((4, 4))  # numpy's BLAS loaded
    with threadpool_limits(limits=2, user_api="blas"):  # more than one, on any machine
        before = blas()
        a_in, b_in, a_out = threading.Event(), threading.Event(), threading.Event()
        seen: dict[str, list[int]] = {}

        def a() -> None:
            with blas_single():
                a_in.set()
                b_in.wait(10)
            a_out.set()

        def b() -> None:
            a_in.wait(10)
            with blas_single():
                b_in.set()
                a_out.wait(10)
                seen["b after a left"] = blas()

        threads = [threading.Thread(target=a), threading.Thread(target=b)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(20)
        assert seen["b after a left"] and all(n == 1 for n in seen["b after a left"])
        assert blas() == before
