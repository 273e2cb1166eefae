"""Statistics of a whole vehicle's spectra: Parseval's sums, the memory-lean periodic pass
and the lift-off check.

On the periodic boundaries without histories, :func:`pitchroll.solvers.multibody.analyze`
runs wheel inputs, solve, Parseval sums and body cross-spectra in one pass over blocks of
frequencies (:func:`_periodic_pass`) and keeps only what the lift-off check transforms
back: the force spectra in single precision (:func:`_lift_off`), moved into the road
spectrum's buffer once it is not needed any more (:func:`_into_road_buffer`). Elsewhere
the standard deviations are those of :func:`pitchroll.solvers.spectral.statistics`
(:func:`_std`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from pitchroll.solvers.multibody_core import _Core, _WheelInputs
from pitchroll.solvers.spectral import RoadSpectrum

Array = NDArray[np.float64]
CArray = NDArray[np.complex128]

#: Single-precision force spectra elements kept at once for the lift-off check: bounds the
#: parameter sets of a sweep solved together on the periodic boundaries (one at a time for
#: long profiles, where batching them measured slower: its working set leaves the cache).
LIFT_CHECK_ELEMENTS = 1 << 20
#: Frequencies per block of :func:`_periodic_pass` for one parameter set (its working set,
#: a few arrays of wheels x block, stays in a core's cache: measured fastest).
PASS_BLOCK = 2048


def _std(road: RoadSpectrum, spectra: CArray, speed_m_s: float, first: int) -> Array:
    """Standard deviation of each row of `spectra` over the statistics window (Parseval for
    the periodic boundaries, as :func:`pitchroll.solvers.spectral.statistics`)."""
    if spectra.shape[0] == 0:
        return np.zeros(0)
    if not road.setup.periodic:
        # row by row: the working set is one history, not every row's (and no rates)
        out = np.empty(spectra.shape[0])
        for i, row in enumerate(spectra):
            out[i] = np.fft.irfft(row, n=road.n_fft)[: road.n_data][first:].std()
        return out
    return np.sqrt(_power_sums(spectra, _parseval_weights(road))) / road.n_fft


def _parseval_weights(road: RoadSpectrum) -> Array:
    """Parseval's weights of an rfft: 2, but 0 for the mean and an even record's Nyquist."""
    weight = np.full(road.kappa_rad_per_m.size, 2.0)
    weight[0] = 0.0  # the mean is not part of the standard deviation
    if road.n_fft % 2 == 0:
        weight[-1] = 0.0
    return weight


def _power_sums(spectra: CArray, weight: Array) -> Array:
    """``sum_k weight_k |X_k|^2`` per row, as one real product over the interleaved parts."""
    parts = np.ascontiguousarray(spectra).view(np.float64)
    return np.asarray(np.square(parts) @ np.repeat(weight, 2), dtype=float)



def _into_road_buffer(road: RoadSpectrum, spectra32: list[NDArray[np.complex64]]) -> None:
    """Move as many wheels' single-precision force spectra (:func:`_periodic_pass`, one
    array per wheel) as fit into the road spectrum's buffer, which is not needed any more,
    and let go of their own arrays: the lift-off check then holds the spectra in less
    memory (a two-track road's buffer holds four wheels' spectra). The same values."""
    if not spectra32:
        return
    shape, size = spectra32[0].shape, spectra32[0].size
    k = 0
    for row in road.spectra:
        if not (row.flags.c_contiguous and row.flags.writeable):
            continue
        room = row.view(np.complex64)  # the row's bytes as single-precision values
        for j in range(room.size // size):
            if k == len(spectra32):
                return
            moved = room[j * size : (j + 1) * size].reshape(shape)
            moved[...] = spectra32[k]
            spectra32[k] = moved  # the wheel's own array is freed here
            k += 1


def _parts_weights(road: RoadSpectrum, omega: Array, body: bool, sl: slice | None = None
                   ) -> tuple[Array, Array, Array | None]:
    """Parseval's weights w, w omega^2 and (for `body`) w omega^4, each repeated for the
    interleaved real and imaginary parts of a spectrum (length 2F); with `sl`, those of
    the bins `sl` only (`omega` then the bins' own, the same numbers as the slice
    ``2 sl.start : 2 sl.stop`` of the whole: elementwise products)."""
    weight = _parseval_weights(road) if sl is None else _parseval_weights_block(road, sl)
    w_rate = weight * omega**2
    return (np.repeat(weight, 2), np.repeat(w_rate, 2),
            np.repeat(w_rate * omega**2, 2) if body else None)


def _parseval_weights_block(road: RoadSpectrum, sl: slice) -> Array:
    """The bins `sl` of :func:`_parseval_weights` (no array of the spectrum's length)."""
    size = road.kappa_rad_per_m.size
    a, b = sl.start or 0, min(sl.stop, size)
    weight = np.full(b - a, 2.0)
    if a == 0:
        weight[0] = 0.0
    if b == size and road.n_fft % 2 == 0:
        weight[-1] = 0.0
    return weight


def _periodic_pass(
    road: RoadSpectrum,
    core: _Core,
    inputs: Sequence[_WheelInputs],
    speed_m_s: float,
    block: int,
    body: bool,
) -> dict[str, Any]:
    """One pass over blocks of frequencies on a periodic boundary: solve, accumulate
    Parseval's sums, keep the force spectra in single precision for the lift-off check.

    With Parseval's weights w_k (:func:`_parseval_weights`), per parameter set:
    ``force = sum_k w_k |F_k|^2`` and ``rate = sum_k w_k omega_k^2 |F_k|^2`` per wheel
    (``N^2 var F`` and ``N^2 var dF/dt``), ``stroke`` the same sum of the strokes, and
    the real parts of the core coordinates' weighted cross-spectral matrices,
    ``s0 = Re sum_k w_k q_k q_k^H`` and ``s4 = Re sum_k w_k omega_k^4 q_k q_k^H``: for a
    real row r, ``r^T s r = sum_k w_k |r q_k|^2`` (body outputs:
    :func:`pitchroll.solvers.body_outputs._body_stds_cross`).

    The frequencies ``omega = kappa v`` (`speed_m_s` [m/s]) and the weights are made block
    by block: besides the single-precision spectra, nothing of the spectrum's length.
    """
    P, nw, nc = core.P, core.nw, core.nc
    order: slice | NDArray[np.int_] = core.order
    if np.array_equal(core.order, np.arange(nw)):
        order = slice(None)  # the wheels' own order: plain slices below
    kappa = road.kappa_rad_per_m
    F = kappa.size
    sums: dict[str, Any] = {
        "force": np.zeros((P, nw)), "rate": np.zeros((P, nw)),
        # one array per wheel (P, F): :func:`_into_road_buffer` can free them one by one
        "spectra32": [np.empty((P, F), dtype=np.complex64) for _ in range(nw)],
    }
    if body:
        sums.update(stroke=np.zeros((P, nw)), s0=np.zeros((P, nc, nc)),
                    s4=np.zeros((P, nc, nc)))
    for a in range(0, F, block):
        sl = slice(a, min(F, a + block))
        omega = kappa[sl] * speed_m_s
        # the interleaved parts' weights of these bins
        w_force, w_rate, w_acc = _parts_weights(road, omega, body, sl)
        z = (inputs[0].block(sl, core.order)[None] if len(inputs) == 1
             else np.stack([i.block(sl, core.order) for i in inputs]))
        forces, q, strokes = core.block(omega, z, stroke=body)  # wheels in slot order
        # |F_k|^2 = re^2 + im^2: one real product of the interleaved parts with the weights
        power = np.square(forces.view(np.float64))  # (P, nw, 2f)
        sums["force"][:, order] += power @ w_force
        sums["rate"][:, order] += power @ w_rate
        for i, w in enumerate(core.order):
            sums["spectra32"][w][:, sl] = forces[:, i]
        if body:
            assert strokes is not None and w_acc is not None
            np.square(strokes.view(np.float64), out=power)
            sums["stroke"][:, order] += power @ w_force
            # the real parts of sum_k w_k q_k q_k^H (all a real row's variance needs),
            # from the interleaved parts: sum over 2f reals of w x x^T
            parts = q.view(np.float64)  # (P, nc, 2f)
            parts_t = np.swapaxes(parts, 1, 2)
            sums["s0"] += (parts * w_force) @ parts_t
            sums["s4"] += (parts * w_acc) @ parts_t
    return sums


def _lift_off(spectra32: Sequence[NDArray[np.complexfloating[Any, Any]]]
              | NDArray[np.complexfloating[Any, Any]], n_fft: int, first: int, n_data: int,
              static_N: Array) -> Array:
    """Share of the window each wheel's total load is <= 0, from its force spectrum in
    single precision (ample to tell a total load <= 0: a relative error of 1e-7), as
    :func:`pitchroll.vehicles.tire.lift_off_fraction` without widening the samples.

    Wheel by wheel, one at a time (the same transforms as all at once, bit for bit): the
    working set is one single-precision history, not every wheel's, and none for a wheel
    whose spectrum bounds its force below the static load
    (:func:`pitchroll.solvers.realfft.lift_off_shares`). Not on several threads: each
    transform at once holds its history and numpy's scratch (about 1.4 x the sample bytes);
    two at once took read+vehicle's peak from 5.55 to 7.0 x the sample bytes at 2^20
    samples (benchmarks/bench_memory.py, its bound 6 x) for 4 % of analyze's time (86.3
    against 89.8 ms, benchmarks/bench_vehicle.py, 22 Dec 2026).
    `spectra32`: one spectrum per wheel, (n_wheels, F) or a list of (F,).
    """
    from pitchroll.solvers.realfft import lift_off_shares

    lift = np.zeros(len(spectra32))
    start = np.array([first])
    for w in range(len(spectra32)):  # (double precision rows: rounded one by one)
        # no transform where the spectrum's bound rules lift-off out (issue 21)
        lift[w] = lift_off_shares(spectra32[w][None], n_fft, start, n_data,
                                  static_N[w : w + 1])[0]
    return lift
