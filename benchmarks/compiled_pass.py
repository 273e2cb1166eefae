"""The whole vehicle's periodic pass compiled with numba: the way to 20x against ``lsim``
that ``benchmarks/bench_vehicle.py`` measures, and the reason the library does not take it.

The library's pass (:func:`pitchroll.solvers.multibody_statistics._periodic_pass`, numpy)
runs a hundred-odd array operations per block of 2048 frequencies: at 2^18 samples its
time is the interpreter's and the memory traffic between those operations. This module
does the same arithmetic in one compiled loop over sub-blocks of :data:`SUB_BLOCK`
frequencies whose scratch rows stay in the first-level cache, each operation a loop the
compiler vectorizes:

- the wheel inputs of :class:`pitchroll.solvers.multibody_core._WheelInputs` (the same
  products in the same order);
- the corner coefficients (module docstring of :mod:`pitchroll.solvers.multibody_core`):
  ``s = k_s + i w c_s`` (plus a linearised element's ``k_e + a i w / (i w + b)``),
  ``t = k_t + i w c_t``, ``d = s + t - w^2 m``, the core term ``e = s (t - w^2 m) / d``,
  the load ``g = s t / d``; a tire on a beam ``t``;
- the core matrix ``K_0 + i w C_0 - w^2 M_0 + sum_j e_j p_j p_j^T + sum_d t_d p_d p_d^T``
  from the real weights of its structurally nonzero pairs (``_Core.W``) and its load
  ``sum_j g_j Z_j p_j``;
- Gaussian elimination without pivoting in the core's natural order on the pattern of the
  structural nonzeros and their fill (:func:`sparse_structure`); a frequency where an
  updated pivot falls below :data:`pitchroll.solvers.multibody_core.PIVOT_FLOOR` of its
  diagonal, or whose solution is not finite, is solved again with partial pivoting (as
  :func:`pitchroll.solvers.multibody_core.solve_symmetric`);
- the forces ``F = t (Z - u)``, ``u = (t Z + s p q) / d`` (``t_d (Z_d - p_d q)`` on a
  beam), the strokes ``p q - u``, and Parseval's sums of ``_periodic_pass``.

The numbers equal the library's to rounding (another order of summation; the benchmark
prints the largest difference of DLC, std(dF/dt) and lift-off). It is not used by the
library: the compiler it needs costs every process that loads it more than it saves a
single analysis (the benchmark measures both).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from pitchroll.solvers.multibody_core import PIVOT_FLOOR, _Core, _WheelInputs
from pitchroll.solvers.spectral import RoadSpectrum
from pitchroll.vehicles.tire import footprint_factor

Array = NDArray[np.float64]
CArray = NDArray[np.complex128]


def elimination_pattern(pairs: list[tuple[int, int]], n: int) -> tuple[NDArray[np.bool_],
                                                                      NDArray[np.bool_]]:
    """The upper-triangle entries nonzero during elimination without pivoting (the
    structural nonzeros `pairs` (i <= j) and their fill) and the diagonal entries it
    updates, as :func:`pitchroll.solvers.multibody_core.solve_symmetric` finds them."""
    nz = np.zeros((n, n), dtype=np.bool_)
    for i, j in pairs:
        nz[i, j] = True
    changed = np.zeros(n, dtype=np.bool_)
    for k in range(n):
        for i in range(k + 1, n):
            if not nz[k, i]:
                continue
            for j in range(i, n):
                if nz[k, j]:
                    nz[i, j] = True
                    changed[j] |= i == j
    return nz, changed


@njit(cache=True, error_model="numpy")
def _pivoting_solve(upper: CArray, b: CArray, x: CArray) -> None:  # pragma: no cover
    """x = A^-1 b by Gaussian elimination with partial pivoting, A the complex-symmetric
    matrix of upper triangle `upper` (neither argument changed)."""
    n = b.size
    A = np.empty((n, n), dtype=np.complex128)
    y = b.copy()
    for i in range(n):
        for j in range(i, n):
            A[i, j] = upper[i, j]
            A[j, i] = upper[i, j]
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                p = i
        if p != k:
            for j in range(n):
                A[k, j], A[p, j] = A[p, j], A[k, j]
            y[k], y[p] = y[p], y[k]
        for i in range(k + 1, n):
            f = A[i, k] / A[k, k]
            for j in range(k + 1, n):
                A[i, j] -= f * A[k, j]
            y[i] -= f * y[k]
    for i in range(n - 1, -1, -1):
        acc = y[i]
        for j in range(i + 1, n):
            acc -= A[i, j] * x[j]
        x[i] = acc / A[i, i]


def sparse_structure(W: Array, rows: Array, pairs: list[tuple[int, int]], n: int
                     ) -> tuple[NDArray[np.int64], ...]:
    """The index lists :func:`pass_block` runs over (no branch on a zero in its loops).

    Returns ``w_ptr, w_c`` (the nonzero weights of each pair: ``W[:, m, w_c[e]]`` for e in
    ``w_ptr[m] : w_ptr[m + 1]``), ``r_ptr, r_s`` (the slots whose parent point holds core
    coordinate i), ``p_ptr, p_i`` (the core coordinates of each slot's parent point),
    ``e_ptr, e_i, u_ptr, u_j`` (elimination without pivoting: the rows i that pivot k
    updates, and for each such (k, i) the columns j >= i updated) and ``b_ptr, b_j`` (the
    nonzero columns j > i of row i after elimination, for the back substitution); each
    pattern is the union over the parameter sets.
    """
    nz, _ = elimination_pattern(pairs, n)

    def csr(lists: list[list[int]]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        ptr = np.zeros(len(lists) + 1, dtype=np.int64)
        ptr[1:] = np.cumsum([len(x) for x in lists])
        flat = np.array([v for x in lists for v in x], dtype=np.int64)
        return ptr, flat

    w_any = np.any(W != 0.0, axis=0)  # (n_pairs, n_coef)
    r_any = np.any(rows != 0.0, axis=0)  # (nw, nc)
    w_ptr, w_c = csr([list(np.flatnonzero(row)) for row in w_any])
    r_ptr, r_s = csr([list(np.flatnonzero(col)) for col in r_any.T])
    p_ptr, p_i = csr([list(np.flatnonzero(row)) for row in r_any])
    # the same pattern the elimination's nonzero test walks (elimination_pattern)
    struct = np.zeros((n, n), dtype=np.bool_)
    for i, j in pairs:
        struct[i, j] = True
    couples: list[list[int]] = []
    updates: list[list[int]] = []
    for k in range(n):
        rows_k = [i for i in range(k + 1, n) if struct[k, i]]
        couples.append(rows_k)
        for i in rows_k:
            cols = [j for j in range(i, n) if struct[k, j]]
            updates.append(cols)
            for j in cols:
                struct[i, j] = True
    e_ptr, e_i = csr(couples)
    u_ptr, u_j = csr(updates)
    b_ptr, b_j = csr([[j for j in range(i + 1, n) if nz[i, j]] for i in range(n)])
    return w_ptr, w_c, r_ptr, r_s, p_ptr, p_i, e_ptr, e_i, u_ptr, u_j, b_ptr, b_j


#: Frequencies the kernel works on at once: its scratch rows (a few dozen of this length)
#: stay in the core's first-level cache, and each operation is a loop over them that the
#: compiler vectorizes.
SUB_BLOCK = 64


@njit(cache=True, error_model="numpy")
def pass_block(start: int, omega: Array, weight: Array, road: CArray, track: NDArray[np.int64],
               delay: NDArray[np.int64], felt: NDArray[np.int64], tables: CArray,
               factors: CArray, sinc: Array, corner: Array, beam: Array,
               equivalent: bool, slot_kind: NDArray[np.int64], W: Array,
               pair_i: NDArray[np.int64], pair_j: NDArray[np.int64], rows: Array,
               structure: tuple[NDArray[np.int64], ...], changed: NDArray[np.bool_],
               floor2: float, body: bool, forces32: NDArray[np.complex64], force: Array,
               rate: Array, stroke: Array, s0: Array, s4: Array
               ) -> None:  # pragma: no cover - compiled
    """One block of frequencies of the periodic pass (module docstring), summed into
    `force`, `rate` (P, nw), `stroke` (P, nw), `s0`, `s4` (P, nc, nc; upper triangle,
    with `body`) and the block's forces written to `forces32` (P, nw, f), slots in
    ``_Core.order``.

    `corner` (P, n_kinds, 8): k_s, c_s, m_u, k_t, c_t, k_e, a_e, b_e per kind; `beam`
    (P, n_beam_kinds, 2): k_t, c_t; `slot_kind[s]`: the kind of slot s (corner kinds first,
    then beam kinds); `W` (P, n_pairs, 3 + kinds): the core matrix's weights of the pairs
    (`pair_i`, `pair_j`); `rows` (P, nw, nc): each slot's parent point; `structure`: the
    index lists of :func:`sparse_structure`; `weight` (f,): Parseval's weights.

    The wheel inputs (:class:`pitchroll.solvers.multibody_core._WheelInputs`, the same
    products in the same order): slot s of set p is the road spectrum ``road[track[s]]``
    from bin `start`, times the footprint factor ``sinc[felt[p, s]]`` (none for -1), times
    the delay ``tables[delay[p, s]] * factors[delay[p, s]]`` (none for -1).
    """
    w_ptr, w_c, r_ptr, r_s, p_ptr, p_i, e_ptr, e_i, u_ptr, u_j, b_ptr, b_j = structure
    P, nk, _ = corner.shape
    nb = beam.shape[1]
    nw = rows.shape[1]
    nc = rows.shape[2]
    n_coef = W.shape[2]
    n_pairs = pair_i.size
    nf = omega.size
    L = SUB_BLOCK
    coef = np.empty((n_coef, L), dtype=np.complex128)
    g = np.empty((nk + nb, L), dtype=np.complex128)
    sd = np.empty((nk + nb, L), dtype=np.complex128)
    td = np.empty((nk + nb, L), dtype=np.complex128)
    tt = np.empty((nk + nb, L), dtype=np.complex128)
    A = np.zeros((nc * nc, L), dtype=np.complex128)
    A0 = np.zeros((nc * nc, L), dtype=np.complex128)
    r = np.empty((nc, L), dtype=np.complex128)
    r0 = np.empty((nc, L), dtype=np.complex128)
    q = np.empty((nc, L), dtype=np.complex128)
    inv = np.empty((nc, L), dtype=np.complex128)
    gain = np.empty((nw, L), dtype=np.complex128)
    pq = np.empty((nw, L), dtype=np.complex128)
    fs = np.empty(L, dtype=np.complex128)
    fb = np.empty(L, dtype=np.complex128)
    w2 = np.empty(L)
    bad = np.empty(L, dtype=np.bool_)
    # per-bin partial sums, added up once at the end (elementwise: the loops vectorize)
    acc_f = np.zeros((nw, L))
    acc_r = np.zeros((nw, L))
    acc_s = np.zeros((nw, L))
    acc_0 = np.zeros((nc * nc, L))
    acc_4 = np.zeros((nc * nc, L))
    z = np.empty((nw, L), dtype=np.complex128)
    for p in range(P):
        acc_f[:] = 0.0
        acc_r[:] = 0.0
        acc_s[:] = 0.0
        acc_0[:] = 0.0
        acc_4[:] = 0.0
        for k0 in range(0, nf, L):
            n = min(L, nf - k0)
            for s_ in range(nw):
                tr, li, xi = track[s_], felt[p, s_], delay[p, s_]
                for k in range(n):
                    z[s_, k] = road[tr, start + k0 + k]
                if li >= 0:
                    for k in range(n):
                        z[s_, k] = z[s_, k] * sinc[li, k0 + k]
                if xi >= 0:
                    fx = factors[xi]
                    for k in range(n):
                        z[s_, k] = z[s_, k] * (tables[xi, k0 + k] * fx)
            for k in range(n):
                om = omega[k0 + k]
                w2[k] = om * om
                coef[0, k] = 1.0
                coef[1, k] = 1j * om
                coef[2, k] = -om * om
            for c in range(nk):
                ks, cs, mu, kt, ct = (corner[p, c, 0], corner[p, c, 1], corner[p, c, 2],
                                      corner[p, c, 3], corner[p, c, 4])
                ke, ae, be = corner[p, c, 5], corner[p, c, 6], corner[p, c, 7]
                for k in range(n):
                    om = omega[k0 + k]
                    s = complex(ks, om * cs)
                    if equivalent:  # k_e + a i w / (i w + b), as the numpy pass
                        iw = complex(0.0, om)
                        s += ke + ae * iw / (iw + be)
                    t = complex(kt, om * ct)
                    v = complex(kt - w2[k] * mu, om * ct)
                    d = s + v
                    m2 = 1.0 / (d.real * d.real + d.imag * d.imag)
                    invd = complex(d.real * m2, -d.imag * m2)
                    sdc = s * invd
                    sd[c, k] = sdc
                    coef[3 + c, k] = sdc * v
                    g[c, k] = sdc * t
                    td[c, k] = t * invd
                    tt[c, k] = t
            for c in range(nb):  # a tire on a beam: u = p q (sd 1, td 0)
                kt, ct = beam[p, c, 0], beam[p, c, 1]
                for k in range(n):
                    tb = complex(kt, omega[k0 + k] * ct)
                    coef[3 + nk + c, k] = tb
                    g[nk + c, k] = tb
                    tt[nk + c, k] = tb
                    sd[nk + c, k] = 1.0
                    td[nk + c, k] = 0.0
            # the core matrix (upper triangle, dense rows i * nc + j) and its load
            A[:] = 0.0
            for m in range(n_pairs):
                row = pair_i[m] * nc + pair_j[m]
                for e in range(w_ptr[m], w_ptr[m + 1]):
                    c = w_c[e]
                    wmc = W[p, m, c]
                    for k in range(n):
                        A[row, k] += wmc * coef[c, k]
                for k in range(n):
                    A0[row, k] = A[row, k]
            for s_ in range(nw):
                c = slot_kind[s_]
                for k in range(n):
                    gain[s_, k] = g[c, k] * z[s_, k]
            for i in range(nc):
                for k in range(n):
                    r[i, k] = 0.0
                for e in range(r_ptr[i], r_ptr[i + 1]):
                    s_ = r_s[e]
                    w_ = rows[p, s_, i]
                    for k in range(n):
                        r[i, k] += w_ * gain[s_, k]
                for k in range(n):
                    r0[i, k] = r[i, k]
            # elimination without pivoting on the pattern (sparse_structure)
            for k in range(n):
                bad[k] = False
            u = 0
            for kk in range(nc):
                dk = kk * nc + kk
                for k in range(n):
                    piv = A[dk, k]
                    m2 = piv.real * piv.real + piv.imag * piv.imag
                    if changed[kk]:
                        d0 = A0[dk, k]
                        bad[k] |= not (m2 >= floor2 * (d0.real * d0.real + d0.imag * d0.imag))
                    h = 1.0 / m2
                    inv[kk, k] = complex(piv.real * h, -piv.imag * h)
                for e in range(e_ptr[kk], e_ptr[kk + 1]):
                    i = e_i[e]
                    for k in range(n):
                        fb[k] = A[kk * nc + i, k] * inv[kk, k]
                    for h_ in range(u_ptr[u], u_ptr[u + 1]):
                        j = u_j[h_]
                        for k in range(n):
                            A[i * nc + j, k] -= fb[k] * A[kk * nc + j, k]
                    u += 1
                    for k in range(n):
                        r[i, k] -= fb[k] * r[kk, k]
            for i in range(nc - 1, -1, -1):
                for k in range(n):
                    fb[k] = r[i, k]
                for e in range(b_ptr[i], b_ptr[i + 1]):
                    j = b_j[e]
                    for k in range(n):
                        fb[k] -= A[i * nc + j, k] * q[j, k]
                for k in range(n):
                    qi = fb[k] * inv[i, k]
                    q[i, k] = qi
                    bad[k] |= not (np.isfinite(qi.real) and np.isfinite(qi.imag))
            for k in range(n):
                if bad[k]:  # a small pivot or no finite solution: partial pivoting
                    _pivoting_solve_bin(A0, r0, q, k, nc)
            for s_ in range(nw):
                for k in range(n):
                    pq[s_, k] = 0.0
                for e in range(p_ptr[s_], p_ptr[s_ + 1]):
                    i = p_i[e]
                    w_ = rows[p, s_, i]
                    for k in range(n):
                        pq[s_, k] += w_ * q[i, k]
            for s_ in range(nw):
                c = slot_kind[s_]
                for k in range(n):
                    zs = z[s_, k]
                    um = td[c, k] * zs + sd[c, k] * pq[s_, k]
                    f_ = tt[c, k] * (zs - um)
                    fs[k] = um
                    forces32[p, s_, k0 + k] = f_
                    f2 = weight[k0 + k] * (f_.real * f_.real + f_.imag * f_.imag)
                    acc_f[s_, k] += f2
                    acc_r[s_, k] += f2 * w2[k]
                if body:
                    for k in range(n):
                        st = pq[s_, k] - fs[k]
                        acc_s[s_, k] += weight[k0 + k] * (st.real * st.real + st.imag * st.imag)
            if body:
                for i in range(nc):
                    for j in range(i, nc):
                        for k in range(n):
                            x = q[i, k].real * q[j, k].real + q[i, k].imag * q[j, k].imag
                            wx = weight[k0 + k] * x
                            acc_0[i * nc + j, k] += wx
                            acc_4[i * nc + j, k] += wx * w2[k] * w2[k]
        for s_ in range(nw):
            force[p, s_] += acc_f[s_].sum()
            rate[p, s_] += acc_r[s_].sum()
            stroke[p, s_] += acc_s[s_].sum()
        for i in range(nc):
            for j in range(i, nc):
                s0[p, i, j] += acc_0[i * nc + j].sum()
                s4[p, i, j] += acc_4[i * nc + j].sum()


@njit(cache=True, error_model="numpy")
def _pivoting_solve_bin(A0: CArray, r0: CArray, q: CArray, k: int, n: int
                        ) -> None:  # pragma: no cover - compiled
    """Bin k of the kernel's scratch solved with partial pivoting (:func:`_pivoting_solve`)."""
    upper = np.zeros((n, n), dtype=np.complex128)
    for i in range(n):
        for j in range(i, n):
            upper[i, j] = A0[i * n + j, k]
    x = np.empty(n, dtype=np.complex128)
    _pivoting_solve(upper, r0[:, k].copy(), x)
    for i in range(n):
        q[i, k] = x[i]


def periodic_pass(road: RoadSpectrum, core: _Core, inputs: Sequence[_WheelInputs],
                  speed_m_s: float, block: int, body: bool) -> dict[str, Any]:
    """:func:`pitchroll.solvers.multibody_statistics._periodic_pass` (same arguments, same
    sums) with this module's kernel."""
    from pitchroll.solvers.multibody_statistics import _parseval_weights_block

    P, nw, nc = core.P, core.nw, core.nc
    kappa = road.kappa_rad_per_m
    F = kappa.size
    sums: dict[str, Any] = {
        "force_slots": np.zeros((P, nw)), "rate_slots": np.zeros((P, nw)),
        "stroke_slots": np.zeros((P, nw)), "s0": np.zeros((P, nc, nc)),
        "s4": np.zeros((P, nc, nc)),
        "spectra32": [np.empty((P, F), dtype=np.complex64) for _ in range(nw)],
    }
    plan = Plan(core, inputs)
    forces32 = np.empty((P, nw, min(block, F)), dtype=np.complex64)
    for a in range(0, F, block):
        sl = slice(a, min(F, a + block))
        # the whole buffer (one array type: one compiled kernel), its first bins written
        plan.run(sl, kappa[sl] * speed_m_s, _parseval_weights_block(road, sl), body,
                 forces32, sums)
        for i, w in enumerate(core.order):
            sums["spectra32"][w][:, sl] = forces32[:, i, : sl.stop - a]
    for key in ("force", "rate", "stroke"):  # slots back to the wheels' order
        slots = sums.pop(f"{key}_slots")
        sums[key] = np.empty_like(slots)
        sums[key][:, core.order] = slots
    for key in ("s0", "s4"):  # the upper triangles summed: the symmetric matrices
        upper = sums[key]
        sums[key] = upper + np.triu(upper, 1).swapaxes(1, 2)
    if not body:
        for key in ("stroke", "s0", "s4"):
            del sums[key]
    return sums


class Plan:
    """The kernel's fixed arguments for parameter sets of one structure (:class:`_Core`)
    and their wheel inputs (one :class:`_WheelInputs`, shared, or one per set), made once
    per pass; :meth:`run` solves a block of frequencies."""

    def __init__(self, core: _Core, inputs: Sequence[_WheelInputs]) -> None:
        P, nw = core.P, core.nw
        self.core = core
        self.corner = np.ascontiguousarray(np.concatenate(
            [core.k_s, core.c_s, core.m_u, core.k_t, core.c_t, core.k_e, core.a_e,
             core.b_e], axis=2))  # (P, n_kinds, 8)
        self.beam = np.ascontiguousarray(np.concatenate([core.k_b, core.c_b], axis=2))
        self.slot_kind = np.empty(nw, dtype=np.int64)
        for k, (a, b) in enumerate(core.spans):
            self.slot_kind[a:b] = k
        self.pair_i = np.array([i for i, _ in core.pairs], dtype=np.int64)
        self.pair_j = np.array([j for _, j in core.pairs], dtype=np.int64)
        self.structure = sparse_structure(core.W, core.rows, core.pairs, core.nc)
        self.changed = elimination_pattern(core.pairs, core.nc)[1]
        first = inputs[0]
        self.road = first.road
        self.track = np.array([first.tracks[w] for w in core.order], dtype=np.int64)
        xs: list[float] = []  # distinct delays and footprints over all sets
        lengths: list[float] = []
        self.delay = np.full((P, nw), -1, dtype=np.int64)
        self.felt = np.full((P, nw), -1, dtype=np.int64)
        tables = []
        for p in range(P):
            wheel = inputs[p if len(inputs) > 1 else 0]
            for slot, w in enumerate(core.order):
                x, length = wheel.keys[w]
                if x:
                    if x not in xs:
                        xs.append(x)
                        tables.append(wheel.tables[x])
                    self.delay[p, slot] = xs.index(x)
                if length > 0:
                    if length not in lengths:
                        lengths.append(length)
                    self.felt[p, slot] = lengths.index(length)
        self.xs = np.array(xs, dtype=float)
        self.lengths = lengths
        size = first.road.kappa_rad_per_m.size
        width = max((t.size for t in tables), default=1)
        self.tables = (np.stack(tables) if tables
                       else np.zeros((0, min(width, size)), dtype=complex))

    def run(self, sl: slice, omega: Array, weight: Array, body: bool,
            forces32: NDArray[np.complex64], sums: dict[str, Any]) -> None:
        """Bins `sl` (frequencies `omega` [rad/s], Parseval's `weight`): Parseval's sums
        added to `sums`, the forces written to `forces32` (P, n_wheels, f), slot order."""
        kappa = self.road.kappa_rad_per_m
        a = sl.start or 0
        k = kappa[sl]
        factors = np.exp(-1j * (kappa[a] * self.xs))
        sinc = (np.stack([footprint_factor(k, length) for length in self.lengths])
                if self.lengths else np.zeros((0, k.size)))
        core = self.core
        pass_block(a, omega, weight, self.road.spectra, self.track, self.delay, self.felt,
                   self.tables, factors, sinc, self.corner, self.beam, core.equivalent,
                   self.slot_kind, core.W, self.pair_i, self.pair_j, core.rows,
                   self.structure, self.changed, PIVOT_FLOOR**2, body, forces32,
                   sums["force_slots"], sums["rate_slots"], sums["stroke_slots"],
                   sums["s0"], sums["s4"])
