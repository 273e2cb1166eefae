"""The seed sweep's lift-off check: where a linear answer's total tire force goes <= 0.

For each point of a sweep the share of the measured window in which static load plus the
dynamic force is <= 0 (the wheel would have to pull on the road: lift-off). No transform
where the spectrum's bound rules lift-off out, a single-precision inverse transform
elsewhere (:func:`pitchroll.solvers.realfft.lift_off_shares`), beside the statistics and
on the machine's cores.

A beta sweep builds every point's spectra from the rational form of
:func:`pitchroll.solvers.model.beta_rational_coefficients`,
``F_c = (E_c0 - beta E_c1) / (D_0 - beta D_1)``, without a complex division, and a
symmetric vehicle needs half the transforms: when ``F_1 + F_2`` does not depend on beta
(bounce does not feel the roll or pitch inertia), its history is made once and each beta
only transforms ``(F_1 - F_2) / 2`` (:func:`lift_off_beta`).
"""

from __future__ import annotations

import os
import threading
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

#: Elements of a block's spectra at most (bounds the check's working set per thread).
CHECK_BLOCK_ELEMENTS = 2_000_000
#: Betas of one block of the lift-off check (their spectra in one transform call).
BETAS_PER_CHECK = 4
#: Threads of the lift-off check at most (besides the thread computing the statistics).
CHECK_THREADS = 4
#: ``F_1 + F_2`` counts as independent of beta when ``E_s0 D_1 - E_s1 D_0`` (the numerator
#: of its change with beta) stays below this fraction of its terms' size, bin by bin:
#: about ten thousand times double-precision rounding, a hundred thousand times below
#: single precision's (the histories' own).
SYMMETRY_TOLERANCE = 1e-12


def window_min_share(
    road: Any, forces: NDArray[np.complexfloating[Any, Any]], firsts: NDArray[np.int64],
    static: NDArray[np.float64], work: NDArray[np.float32] | None = None,
) -> NDArray[np.float64]:
    """Share of each set's window with total force <= 0, shape (n_contacts, n_sets)
    (:func:`pitchroll.solvers.realfft.lift_off_shares`: no transform where the spectrum's
    bound excludes lift-off, single precision elsewhere; `work`, room for the histories)."""
    from pitchroll.solvers.realfft import lift_off_shares

    n_contacts, n_sets = forces.shape[:2]
    rows = forces.reshape(n_contacts * n_sets, forces.shape[-1])
    shares = lift_off_shares(rows, road.n_fft, np.tile(np.asarray(firsts), n_contacts),
                             road.n_data, np.asarray(static, dtype=float).T.reshape(-1),
                             work=work)
    return shares.reshape(n_contacts, n_sets)


def lift_off_block(
    road: Any, forces: NDArray[np.complex128], firsts: NDArray[np.int64],
    static: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Lift-off share of a block of sets, shape (n_contacts, n_sets)."""
    forces = np.broadcast_to(forces, (forces.shape[0], len(firsts), forces.shape[-1]))
    return window_min_share(road, np.ascontiguousarray(forces), firsts, static)


def beta_independent_sum(coeffs: tuple[NDArray[np.complex128], ...]) -> bool:
    """Whether ``F_1 + F_2`` of the rational form is the same for every beta.

    ``(E_s0 - beta E_s1) / (D_0 - beta D_1)`` with ``E_s = E_1 + E_2`` changes with beta
    by ``(beta - beta') (E_s0 D_1 - E_s1 D_0) / ((D_0 - beta D_1)(D_0 - beta' D_1))``: none
    where that numerator vanishes. It does, to rounding, for a symmetric axle or bicycle
    (alpha 1/2, the same corners on both sides: bounce and roll, or bounce and pitch, are
    uncoupled, and bounce does not feel the body's inertia about its centre).

    Examples
    --------
    >>> from pitchroll.vehicles.two_contact import preset
    >>> from pitchroll.solvers.model import ModelParameters, beta_rational_coefficients
    >>> omega = np.linspace(0.0, 300.0, 64)
    >>> z = np.exp(1j * omega)  # any inputs: left and right alike or not
    >>> def coefficients(vehicle):
    ...     p = ModelParameters.from_vehicles([vehicle])
    ...     return beta_rational_coefficients(omega, p, z, 0.5 * z)
    >>> axle = preset("seed-truck-axle")
    >>> beta_independent_sum(coefficients(axle))
    True
    >>> beta_independent_sum(coefficients(axle.with_values(alpha=0.45)))
    False
    """
    e10, e11, e20, e21, d0, d1 = (np.ravel(c) for c in coeffs)
    es0, es1 = e10 + e20, e11 + e21
    residual = np.abs(es0 * d1 - es1 * d0)
    size = (np.abs(e10) + np.abs(e20)) * np.abs(d1) + (np.abs(e11) + np.abs(e21)) * np.abs(d0)
    return bool(np.all(residual <= SYMMETRY_TOLERANCE * size))


def lift_off_beta(
    road: Any, coeffs: tuple[NDArray[np.complex128], ...], betas: NDArray[np.float64],
    firsts: NDArray[np.int64], static: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Lift-off share for many betas from the rational form, shape (n_contacts, n_beta)
    (in single precision, as :func:`window_min_share`), a few betas per block on the
    machine's cores (:func:`in_threads`; numpy's transforms and array operations release
    the interpreter lock): the numbers do not depend on the blocks' threads
    (tests/test_sweep_threads.py).

    The spectra ``F_c = (E_c0 - beta E_c1) / (D_0 - beta D_1)`` are built without a
    complex division (numpy's, Smith's algorithm: 2.1 ms for 2^17 bins in single
    precision, two thirds of one row's inverse transform at 2^18 samples):
    ``1 / D = conj(D) / |D|^2`` with ``|D|^2`` a sum of squares, as accurate (2.5e-7
    relative against 2.0e-7 for numpy's division, two units of single-precision rounding)
    at a quarter of the cost (0.5 ms with the numerator's product). The coefficients are
    first divided, bin by bin, by ``max(|D_0|, |D_1|)`` in double precision (the ratio is
    unchanged), so that ``|D|^2`` cannot overflow in single precision, nor underflow unless
    ``D`` itself cancels to 1e-19 of its terms (a resonance without damping).

    When ``F_1 + F_2`` does not depend on beta (:func:`beta_independent_sum`), the
    histories are ``s + d`` and ``s - d`` with ``s`` the transform of ``(F_1 + F_2) / 2``,
    made once from the first beta's spectra (any beta's, to rounding: a beta alone may
    differ from it in a sample within single-precision rounding of lift-off), and ``d``
    that of ``(F_1 - F_2) / 2``, one transform per beta instead of two. Each contact's
    spectrum is still formed for the bound that skips a transform: its first
    :data:`~pitchroll.solvers.realfft.PREFIX_BINS` bins, and whole only where those do not
    decide.
    """
    from pitchroll.solvers.realfft import LIFT_BOUND_MARGIN, PREFIX_BINS, decided_rows

    scale = np.maximum(np.abs(coeffs[4]), np.abs(coeffs[5]))
    scale[scale == 0.0] = 1.0
    inv_scale = 1.0 / scale
    split = beta_independent_sum(coeffs)
    scaled = [c * inv_scale for c in coeffs]
    if split:  # numerators of the half sum and the half difference instead of F_1, F_2
        e10, e11, e20, e21 = scaled[:4]
        scaled[:4] = [0.5 * (e10 + e20), 0.5 * (e11 + e21), 0.5 * (e10 - e20),
                      0.5 * (e11 - e21)]
    # float32 views (re, im pairs) of the scaled coefficients: a real beta times a complex
    # array is a real product of its pairs
    e10f, e11f, e20f, e21f, d0, d1 = (c.astype(np.complex64).view(np.float32) for c in scaled)
    numerators = ((e10f, e11f), (e20f, e21f))
    m = scale.size
    n_fft, n_data = road.n_fft, road.n_data
    out = np.zeros((2, betas.size))
    # a few betas per transform call: each call of numpy's transform costs about one or two
    # rows' transforms of its own at 2^18 samples (measured at 2^18 and the closed
    # boundary's 11-smooth 261,360)
    step = max(1, min(BETAS_PER_CHECK, CHECK_BLOCK_ELEMENTS // (2 * m)))
    rooms = threading.local()  # each thread's buffers, made once, reused block by block

    def spectra(b: np.float32, forces: NDArray[np.complex64], j: int,
                contacts: tuple[int, ...] = (0, 1)) -> None:
        if not hasattr(rooms, "den"):
            rooms.den = np.empty(m, dtype=np.complex64)
            rooms.sq = np.empty(2 * m, dtype=np.float32)
            rooms.q = np.empty(m, dtype=np.float32)
        den, sq, q = rooms.den, rooms.sq, rooms.q
        dv = den.view(np.float32)
        np.multiply(d1, b, out=dv)  # D = D_0 - beta D_1
        np.subtract(d0, dv, out=dv)
        np.multiply(dv, dv, out=sq)
        np.add(sq[0::2], sq[1::2], out=q)  # |D|^2
        np.reciprocal(q, out=q)
        np.conjugate(den, out=den)
        np.multiply(den, q, out=den)  # 1 / D
        for c in contacts:
            e0, e1 = numerators[c]
            row = forces[c, j]
            fv = row.view(np.float32)
            np.multiply(e1, b, out=fv)  # (E_c0 - beta E_c1) / D
            np.subtract(e0, fv, out=fv)
            np.multiply(row, den, out=row)

    half_sum = np.empty((2, 1, m), dtype=np.complex64)  # (F_1 + F_2) / 2: any beta's
    if split:
        spectra(np.float32(betas[0]), half_sum, 0, (0,))
    # its history s, made once when first needed, and the limits -W_1 - s, s + W_2 the half
    # difference's history is held against, once per pair of static loads W_1, W_2
    history: list[NDArray[Any]] = []
    held: dict[tuple[float, float], tuple[NDArray[Any], NDArray[Any]]] = {}
    made = threading.Lock()

    def limits(w1: float, w2: float) -> tuple[NDArray[Any], NDArray[Any]]:
        with made:
            if not history:
                history.append(np.fft.irfft(half_sum[0, 0], n=n_fft))
            if (w1, w2) not in held:
                if len(held) > 4:  # a grid of many loads: a few pairs' limits held at once
                    held.clear()
                s = history[0]
                held[w1, w2] = (np.float32(-w1) - s, s + np.float32(w2))
            return held[w1, w2]

    def block(lo: int) -> None:
        k = min(step, betas.size - lo)
        if not hasattr(rooms, "forces"):
            rooms.forces = np.empty((2, step, m), dtype=np.complex64)
            rooms.hist = np.empty((2 * step, n_fft), dtype=np.float32)
        forces = rooms.forces[:, :k]
        for j in range(k):
            spectra(np.float32(betas[lo + j]), forces, j, (1,) if split else (0, 1))
        if not split:
            out[:, lo : lo + k] = window_min_share(
                road, forces, firsts[lo : lo + k], static[lo : lo + k], rooms.hist
            )
            return
        # forces[1]: the half differences; each contact's spectrum for its bound, formed
        # on its first bins, and whole in a buffer only where those do not decide
        limit = (1.0 - LIFT_BOUND_MARGIN) * static[lo : lo + k]
        head = min(PREFIX_BINS, n_fft // 2)
        if not hasattr(rooms, "row"):
            rooms.row = np.empty(m, dtype=np.complex64)
        need = []
        for c, combine in ((0, np.add), (1, np.subtract)):
            def whole(r: int, combine: Any = combine) -> NDArray[np.complex64]:
                return combine(half_sum[0, 0], forces[1, r], out=rooms.row)

            firsts_bins = combine(half_sum[0, :, :head], forces[1, :, :head])
            need.append(set(decided_rows(firsts_bins, whole, n_fft, limit[:, c]).tolist()))
        rows = sorted(need[0] | need[1])
        if not rows:
            return
        d = np.fft.irfft(forces[1, rows], n=n_fft, axis=-1, out=rooms.hist[: len(rows)])
        for i, j in enumerate(rows):
            first = int(firsts[lo + j])
            if first >= n_data:
                continue
            # contact 1 lifts off where s + d <= -W_1, i.e. d <= -W_1 - s; contact 2 where
            # s - d <= -W_2, i.e. d >= s + W_2: against limits made once per static load
            below, above = limits(float(static[lo + j, 0]), float(static[lo + j, 1]))
            window = d[i, first:n_data]
            if j in need[0]:
                out[0, lo + j] = (np.count_nonzero(window <= below[first:n_data])
                                  / (n_data - first))
            if j in need[1]:
                out[1, lo + j] = (np.count_nonzero(window >= above[first:n_data])
                                  / (n_data - first))

    in_threads(block, list(range(0, betas.size, step)))
    return out


def in_threads(func: Any, items: Sequence[Any]) -> None:
    """``func(item)`` for every item, on up to :data:`CHECK_THREADS` threads (no more than
    the cores); in order, here, with one core or one item."""
    workers = min(os.cpu_count() or 1, len(items), CHECK_THREADS)
    if workers <= 1:
        for item in items:
            func(item)
        return
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(workers) as pool:
        for done in [pool.submit(func, item) for item in items]:
            done.result()  # an error of any block raised here


class Done:
    """A computation already made, with the :meth:`concurrent.futures.Future.result` face."""

    def __init__(self, value: Any) -> None:
        self.value = value

    def result(self) -> Any:
        return self.value


def beside(func: Any, *args: Any) -> Any:
    """``func(*args)`` started in a thread of its own (with more than one core), to run
    beside the caller's work; ``.result()`` waits for it. One core: computed here, now."""
    if (os.cpu_count() or 1) <= 1:
        return Done(func(*args))
    import threading
    from concurrent.futures import Future

    future: Future[Any] = Future()

    def run() -> None:
        try:
            future.set_result(func(*args))
        except BaseException as exc:  # handed to the caller by result()
            future.set_exception(exc)

    threading.Thread(target=run, name="pitchroll-lift-off", daemon=True).start()
    return future
