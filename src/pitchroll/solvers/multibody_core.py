"""The whole vehicle's exact response per frequency (:mod:`pitchroll.vehicles.assembly`): the
road under each wheel and the fast block solve of the core.

Road input. Wheel w at x_w behind axle 1 on track t_w meets the road later than axle 1:
``z_w(s) = z_t(s - x_w)``, so its spectrum is ``Z_w = Z_t exp(-i kappa x_w)`` (exact for
any x_w, as the bicycle model's contact 2 in :mod:`pitchroll.solvers.spectral`), seen through its
tire footprint: times ``sinc(kappa L_w / 2)`` (:func:`pitchroll.vehicles.tire.footprint_factor`).

Spectral solve (exact per frequency, omega = kappa v). The unsprung mass of a suspended
wheel j is coupled only to its parent's point p_j (a body or a beam) and to the road, so it
is eliminated exactly as in :mod:`pitchroll.solvers.model`: with ``s_j = k_s + i w c_s``,
``t_j = k_t + i w c_t`` and ``d_j = s_j + t_j - w^2 m_j``,

    u_j = (t_j Z_j + s_j p_j q) / d_j,   e_j = s_j (t_j - w^2 m_j) / d_j,   g_j = s_j t_j / d_j,

and the bodies and beams (the core, a few coordinates) solve

    [K_0 + i w C_0 - w^2 M_0 + sum_j e_j p_j p_j^T + sum_d t_d p_d p_d^T] q
        = sum_j g_j Z_j p_j + sum_d t_d Z_d p_d

(d: wheels riding directly on a beam), batched over frequencies in cache-sized blocks. The
pavement force is ``F_j = t_j (Z_j - u_j) = a_j Z_j - g_j p_j q`` with
``a_j = t_j (s_j - w^2 m_j) / d_j`` (``t_d (Z_d - p_d q)`` on a beam); body outputs on the
periodic boundaries follow from the weighted cross-spectral matrices of q
(:func:`pitchroll.solvers.body_outputs.body_outputs`). The generic solve of the whole
``(K + i w C - w^2 M) q = (Kz + i w Cz) Z`` (:func:`generic_force_spectra`) is the
independent check and the benchmark's baseline.

Linearised suspension elements (``AssembledVehicle.corner_equivalent``, made by
:mod:`pitchroll.solvers.linearised`) add ``k_e + a i w / (i w + b)`` to a corner's s_j; the
rest is unchanged.

The modal form of the first-order system, ``H = Cf V diag(1 / (i w - lambda)) V^-1 B + Df
+ i w Ef``, costs its 30 modes times 10 inputs and 10 outputs per frequency and measured far
slower than this structured solve, and the presets' eigenvectors are ill-conditioned
(cond(V) 1e6-2e7, repeated eigenvalues of identical left and right wheels): it is not used;
``benchmarks/bench_vehicle.py`` times it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from pitchroll.solvers.spectral import RoadSpectrum
from pitchroll.vehicles.assembly import AssembledVehicle
from pitchroll.vehicles.tire import footprint_factor

Array = NDArray[np.float64]
CArray = NDArray[np.complex128]

#: Frequencies solved at once by :func:`core_response` (blocks that stay in the cache).
FREQUENCY_BLOCK = 4096


class _WheelInputs:
    """The road spectrum under each wheel (:func:`wheel_spectra`), block by block.

    The delay factor ``exp(-i kappa x)`` of a block starting at bin a is
    ``exp(-i kappa_a x) exp(-i j dkappa x)``, j = 0, 1, ...: one table per distinct wheel
    position, set up once, and one complex product per block instead of a complex
    exponential per bin (the same values to rounding: both phases are correctly rounded
    products of the same factors).
    """

    def __init__(self, road: RoadSpectrum, vehicle: AssembledVehicle, footprint_m: Array,
                 block: int = FREQUENCY_BLOCK) -> None:
        self.road = road
        self.tracks = [t - 1 for t in vehicle.wheel_track]
        self.keys = [(float(vehicle.wheel_x_m[w]), float(footprint_m[w]))
                     for w in range(vehicle.n_wheels)]
        kappa = road.kappa_rad_per_m
        dk = kappa[1] - kappa[0] if kappa.size > 1 else 0.0
        j = np.arange(min(block, kappa.size))
        self.tables = {x: np.exp(-1j * (dk * x) * j) for x, _ in self.keys if x}

    def block(self, sl: slice, order: Sequence[int] | NDArray[np.int_] | None = None
              ) -> CArray:
        """Wheel inputs (n_wheels, f) [m] for the bins `sl` (at most the table's length),
        wheel ``order[i]`` in row i (default: the wheels' order)."""
        kappa = self.road.kappa_rad_per_m
        k = kappa[sl]
        a = sl.start or 0
        felt: dict[tuple[int, float], CArray] = {}  # each track through each footprint
        sincs: dict[float, Array] = {}
        delays: dict[float, CArray] = {}
        out = np.empty((len(self.keys), k.size), dtype=complex)
        for i, w in enumerate(range(len(self.keys)) if order is None else order):
            x, length = self.keys[w]
            track = self.tracks[w]
            if (track, length) not in felt:
                z = self.road.spectra[track, sl]
                if length > 0 and length not in sincs:
                    sincs[length] = footprint_factor(k, length)
                felt[track, length] = z * sincs[length] if length > 0 else z
            if not x:
                out[i] = felt[track, length]
                continue
            if x not in delays:
                delays[x] = self.tables[x][: k.size] * np.exp(-1j * (kappa[a] * x))
            np.multiply(felt[track, length], delays[x], out=out[i])
        return out


def wheel_spectra(road: RoadSpectrum, vehicle: AssembledVehicle, footprint_m: Array) -> CArray:
    """Road spectrum under each wheel: ``Z_t exp(-i kappa x_w) sinc(kappa L_w / 2)`` [m]."""
    inputs = _WheelInputs(road, vehicle, footprint_m)
    size = road.kappa_rad_per_m.size
    out = np.empty((vehicle.n_wheels, size), dtype=complex)
    for a in range(0, size, FREQUENCY_BLOCK):  # in cache-sized blocks
        sl = slice(a, min(size, a + FREQUENCY_BLOCK))
        out[:, sl] = inputs.block(sl)
    return out


def _real_matmul(W: Array, Z: CArray) -> CArray:
    """``W @ Z`` for real W (..., a, b) and complex Z (..., b, F) as one real product."""
    Zr = np.ascontiguousarray(Z).view(np.float64)  # (..., b, 2F)
    return np.ascontiguousarray(np.matmul(W, Zr)).view(np.complex128)


#: A pivot smaller than this fraction of its row's diagonal sends that frequency to
#: the pivoting solver (numpy.linalg.solve).
PIVOT_FLOOR = 1e-6


def solve_symmetric(entries: list[list[CArray | None]], rhs: list[CArray],
                    out: CArray | None = None) -> CArray:
    """Solve complex-symmetric systems, one per frequency, held entry by entry.

    Gaussian elimination without pivoting on the upper triangle (``entries[i][j]``, j >= i,
    arrays of shape (..., F); None for a structural zero), the natural order of the core's
    coordinates; a frequency where a pivot that the elimination changed falls below
    :data:`PIVOT_FLOOR` of its diagonal (``|p|^2 < floor^2 |d|^2``), or whose solution is
    not finite, is solved again with partial pivoting (``numpy.linalg.solve``), so the
    result is that of a pivoting solver everywhere. (A pivot the elimination leaves alone
    is its own diagonal: nothing to compare.)

    Parameters
    ----------
    entries : list of list of ndarray or None
    rhs : list of ndarray, length n
    out : ndarray, shape (..., n, F), optional
        Where to write the solution (coordinate i in ``out[..., i, :]``).

    Returns
    -------
    ndarray, shape (n, ..., F)
        The solution (a view of `out`, its coordinate axis moved first, when given).

    Examples
    --------
    Three complex-symmetric 2 x 2 systems (one per "frequency") against numpy's pivoting
    solve; the third has a zero first pivot, which sends it to the pivoting solver:

    >>> a11 = np.array([2.0 + 1j, 1.0, 0.0])
    >>> a12 = np.array([0.5j, 2.0, 1.0 + 1j])
    >>> a22 = np.array([3.0, 1.0 - 1j, 2.0])
    >>> b = [np.array([1.0, 2.0, 3.0 + 0j]), np.array([1j, 0.0, 1.0 + 0j])]
    >>> q = solve_symmetric([[a11, a12], [None, a22]], b)
    >>> A = np.moveaxis(np.array([[a11, a12], [a12, a22]]), -1, 0)
    >>> want = np.linalg.solve(A, np.array(b).T[..., None])[..., 0].T
    >>> bool(np.allclose(q, want, rtol=1e-13, atol=0))
    True
    """
    if out is None:
        out = np.empty((*rhs[0].shape[:-1], len(rhs), rhs[0].shape[-1]), dtype=complex)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        _solve_symmetric(entries, rhs, out)
    return np.moveaxis(out, -2, 0)


def _magnitude2(x: CArray) -> Array:
    """``|x|^2`` [-] elementwise, without the square root of ``abs``."""
    out = np.square(x.real)
    out += np.square(x.imag)
    return out


def _entry(e: CArray | None) -> CArray:
    assert e is not None
    return e


def _solve_symmetric(entries: list[list[CArray | None]], rhs: list[CArray],
                     out: CArray) -> None:
    n = len(rhs)
    a = [[entries[i][j] if j >= i else None for j in range(n)] for i in range(n)]
    original = [list(row) for row in a]  # the updates below make new arrays: no copies
    r = list(rhs)
    bad = np.zeros(rhs[0].shape, dtype=bool)
    changed = [False] * n  # diagonal entries the elimination has updated
    inverse: list[CArray | None] = [None] * n
    for k in range(n):
        pivot = a[k][k]
        assert pivot is not None
        if changed[k]:  # a small pivot (or NaN) sends its frequency to the pivoting solver
            diag = original[k][k]
            assert diag is not None
            bad |= ~(_magnitude2(pivot) >= PIVOT_FLOOR**2 * _magnitude2(diag))
        couples = [i for i in range(k + 1, n) if a[k][i] is not None]
        if not couples:
            continue
        inv = 1.0 / pivot
        inverse[k] = inv
        for i in couples:
            aki = a[k][i]
            assert aki is not None
            f = aki * inv
            for j in range(i, n):
                akj = a[k][j]
                if akj is None:
                    continue
                aij = a[i][j]
                a[i][j] = -(f * akj) if aij is None else aij - f * akj
                changed[j] |= i == j
            r[i] = r[i] - f * r[k]
    x = [out[..., i, :] for i in range(n)]
    total: CArray | None = None  # a non-finite solution (a zero pivot) shows in the sum
    for i in range(n - 1, -1, -1):
        acc = r[i]
        for j in range(i + 1, n):
            aij = a[i][j]
            if aij is not None:
                acc = acc - aij * x[j]
        inv_i = inverse[i]
        if inv_i is not None:
            np.multiply(acc, inv_i, out=x[i])
        else:
            np.divide(acc, _entry(a[i][i]), out=x[i])
        total = x[i].copy() if total is None else np.add(total, x[i], out=total)
    assert total is not None
    bad |= ~np.isfinite(total)
    idx = np.nonzero(bad)
    if idx[0].size:
        zero = np.zeros(idx[0].size, dtype=complex)
        full = np.empty((idx[0].size, n, n), dtype=complex)
        for i in range(n):
            for j in range(n):
                e = original[min(i, j)][max(i, j)]
                full[:, i, j] = zero if e is None else e[idx]
        b = np.stack([v[idx] for v in rhs], axis=-1)
        solved = np.linalg.solve(full, b[..., None])[..., 0]  # (n_bad, n)
        for i in range(n):
            x[i][idx] = solved[:, i]


class _Core:
    """The fast exact solve's structure for parameter sets of one structure (module
    docstring), set up once and applied to blocks of frequencies by :meth:`block`.

    The tires are handled in "slots": the suspended wheels grouped by their "kind" (a
    distinct set of suspension and tire values: the two sides of an axle, the axles of a
    group usually share one), then the wheels riding on beams grouped by tire values, so
    that each kind's coefficients are computed once and applied to all its wheels at
    once. ``order[s]`` is the wheel in slot s.
    """

    def __init__(self, vehicles: Sequence[AssembledVehicle]) -> None:
        first = vehicles[0]
        self.P = P = len(vehicles)
        self.nc = nc = first.n_core
        self.nw = first.n_wheels
        cw = list(first.corner_wheels)
        dw = list(first.direct_wheels)

        def stack(name: str) -> Array:
            return np.stack([getattr(v, name) for v in vehicles])

        ks, cs = stack("corner_stiffness_N_m"), stack("corner_damping_Ns_m")
        mu = stack("corner_mass_kg")
        kt, ct = stack("tire_stiffness_N_m"), stack("tire_damping_Ns_m")
        # linearised elements (AssembledVehicle.corner_equivalent): k_e, a, b per corner
        self.equivalent = any(v.corner_equivalent is not None for v in vehicles)
        eq = np.stack([np.zeros((len(cw), 3)) if v.corner_equivalent is None
                       else v.corner_equivalent for v in vehicles])  # (P, n_corner, 3)
        kinds: dict[bytes, list[int]] = {}  # kind -> its corners j (wheel cw[j])
        for j, w in enumerate(cw):
            key = np.stack([ks[:, j], cs[:, j], mu[:, j], kt[:, w], ct[:, w],
                            *eq[:, j].T]).tobytes()
            kinds.setdefault(key, []).append(j)
        direct: dict[bytes, list[int]] = {}
        for j, w in enumerate(dw):
            direct.setdefault(np.stack([kt[:, w], ct[:, w]]).tobytes(), []).append(j)
        corners = [j for js in kinds.values() for j in js]
        beams = [j for js in direct.values() for j in js]
        self.order = np.array([cw[j] for j in corners] + [dw[j] for j in beams], dtype=int)
        self.n_corner = len(corners)
        self.spans: list[tuple[int, int]] = []  # slots of each kind, corners then beams
        for js in (*kinds.values(), *direct.values()):
            start = self.spans[-1][1] if self.spans else 0
            self.spans.append((start, start + len(js)))
        first_j = [js[0] for js in kinds.values()]
        # kind parameters, (P, n_kinds, 1) each
        self.k_s, self.c_s, self.m_u = (x[:, first_j, None] for x in (ks, cs, mu))
        self.k_e, self.a_e, self.b_e = (eq[:, first_j, i, None] for i in range(3))
        # b = 0 (a stuck pack: a spring a) or no element: no 0 / 0 in the mean bin (w = 0),
        # where a Maxwell element carries no force
        self.b_e = np.where(self.b_e > 0.0, self.b_e, np.finfo(float).tiny)
        wheel_of = [cw[j] for j in first_j]
        self.k_t, self.c_t = kt[:, wheel_of, None], ct[:, wheel_of, None]
        beam_of = [dw[js[0]] for js in direct.values()]
        self.k_b, self.c_b = kt[:, beam_of, None], ct[:, beam_of, None]
        self.n_kinds = len(kinds)
        rows = np.concatenate([stack("corner_rows")[:, corners],
                               stack("direct_rows")[:, beams]], axis=1)  # (P, nt, nc)
        # D_ij = K0_ij + i w C0_ij - w^2 M0_ij + sum_kinds coef_k sum_{t of kind k} R_ti R_tj:
        # one real product with the upper-triangle weights W (P, n_pairs, 3 + n_kinds) of
        # the structurally nonzero pairs (a left-right symmetric vehicle's bounce-roll
        # weights cancel exactly)
        iu, ju = np.triu_indices(nc)
        W = np.zeros((P, iu.size, 3 + len(self.spans)))
        W[:, :, 0] = stack("core_K")[:, iu, ju]
        W[:, :, 1] = stack("core_C")[:, iu, ju]
        W[:, :, 2] = stack("core_M")[:, iu, ju]
        products = rows[:, :, iu] * rows[:, :, ju]  # (P, nt, n_pairs)
        for k, (a, b) in enumerate(self.spans):
            W[:, :, 3 + k] = products[:, a:b].sum(axis=1)
        structural = np.flatnonzero(np.any(W != 0.0, axis=(0, 2)))
        self.W = np.ascontiguousarray(W[:, structural])
        self.pairs = [(int(iu[m]), int(ju[m])) for m in structural]
        self.rows = np.ascontiguousarray(rows)
        self.rows_t = np.ascontiguousarray(np.swapaxes(rows, 1, 2))

    def block(self, omega: Array, z: CArray, stroke: bool = True
              ) -> tuple[CArray, CArray, CArray | None]:
        """Forces (P, n_wheels, f) [N], core coordinates (P, n_core, f) and suspension
        strokes (P, n_wheels, f) [m] (0 on beams; None unless `stroke`), wheels in slot
        order, for the frequencies `omega` (f,) [rad/s] and the wheel inputs `z`
        (1 or P, n_wheels, f) [m] in slot order."""
        P, nc, nw = self.P, self.nc, self.nw
        n_f = omega.size
        nk = self.n_kinds
        iw = 1j * omega
        w2 = omega * omega
        coef = np.empty((P, 3 + len(self.spans), n_f), dtype=complex)
        coef[:, 0] = 1.0
        coef[:, 1] = iw
        coef[:, 2] = -w2
        # corner of kind k (s = k_s + i w c_s, t = k_t + i w c_t, d = s + t - w^2 m): core
        # term e = s (t - w^2 m) / d, load g Z with g = s t / d; after the solve the
        # unsprung mass u = (t Z + s p) / d, the force F = t (Z - u), the stroke p - u
        # (p: the parent point). A tire on a beam: term t, load t Z, force t (Z - p).
        s_ = iw * self.c_s  # (P, n_kinds, f)
        s_ += self.k_s
        if self.equivalent:  # linearised elements: k_e + a i w / (i w + b)
            s_ += self.k_e + self.a_e * iw / (iw + self.b_e)
        t_ = iw * self.c_t
        t_ += self.k_t
        v_ = t_ - w2 * self.m_u
        inv_d = s_ + v_
        np.divide(1.0, inv_d, out=inv_d)
        s_ *= inv_d  # s / d
        np.multiply(s_, v_, out=coef[:, 3 : 3 + nk])
        g_ = s_ * t_
        inv_d *= t_  # t / d
        if len(self.spans) > nk:
            t_b = iw * self.c_b
            t_b += self.k_b
            coef[:, 3 + nk :] = t_b
        gain = np.empty((P, nw, n_f), dtype=complex)
        for k, (a, b) in enumerate(self.spans):
            coefficient = g_[:, k, None] if k < nk else t_b[:, k - nk, None]
            np.multiply(coefficient, z[:, a:b], out=gain[:, a:b])
        pairs = _real_matmul(self.W, coef)  # (P, n_structural, f)
        rhs = _real_matmul(self.rows_t, gain)  # (P, nc, f)
        entries: list[list[CArray | None]] = [[None] * nc for _ in range(nc)]
        for m, (i, j) in enumerate(self.pairs):
            entries[i][j] = pairs[:, m]
        q = np.empty((P, nc, n_f), dtype=complex)
        solve_symmetric(entries, [rhs[:, i] for i in range(nc)], out=q)
        pq = _real_matmul(self.rows, q)  # (P, nw, f): each slot's parent point
        forces = gain  # reused: the loads are no longer needed
        strokes = None
        if stroke:  # 0 on beams: no suspension
            strokes = (np.empty if nw == self.n_corner else np.zeros)((P, nw, n_f),
                                                                     dtype=complex)
        for k, (a, b) in enumerate(self.spans):
            if k >= nk:
                np.subtract(z[:, a:b], pq[:, a:b], out=forces[:, a:b])
                forces[:, a:b] *= t_b[:, k - nk, None]
                continue
            u = inv_d[:, k, None] * z[:, a:b]
            u += s_[:, k, None] * pq[:, a:b]
            np.subtract(z[:, a:b], u, out=forces[:, a:b])
            forces[:, a:b] *= t_[:, k, None]
            if strokes is not None:
                np.subtract(pq[:, a:b], u, out=strokes[:, a:b])
        return forces, q, strokes


def core_response(
    omega: Array, vehicles: Sequence[AssembledVehicle], z_wheels: CArray,
    block: int = FREQUENCY_BLOCK,
) -> tuple[CArray, CArray, CArray]:
    """The fast exact solve (module docstring) for parameter sets of one structure.

    Parameters
    ----------
    omega : ndarray, shape (F,)
        Angular frequencies [rad/s].
    vehicles : sequence of AssembledVehicle, length P
        Models with the same coordinates and wheels (e.g. the points of a sweep).
    z_wheels : ndarray, shape (n_wheels, F) or (P, n_wheels, F)
        Road spectra under the wheels [m].
    block : int
        Frequencies solved at once (default :data:`FREQUENCY_BLOCK`; many parameter sets
        keep to the cache with fewer).

    Returns
    -------
    forces : ndarray, shape (P, n_wheels, F)
        Pavement force spectra [N].
    q : ndarray, shape (P, n_core, F)
        Spectra of the core coordinates (bodies and beams).
    stroke : ndarray, shape (P, n_wheels, F)
        Spectrum of each suspended wheel's suspension stroke (parent point minus unsprung
        mass) [m]; 0 for wheels riding on a beam.

    Examples
    --------
    The structured solve against the plain batched solve of the whole assembled system
    (:func:`generic_force_spectra`), for the 3-D tractor-semitrailer and any wheel inputs:

    >>> from pitchroll.vehicles.assembly import assemble
    >>> from pitchroll.vehicles.loading import load_whole_vehicle
    >>> truck = assemble(load_whole_vehicle("vbi2d-2a3-3d"))
    >>> omega = np.linspace(0.5, 200.0, 300)
    >>> rng = np.random.default_rng(3)
    >>> shape = (truck.n_wheels, omega.size)
    >>> z = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    >>> forces, _, _ = core_response(omega, [truck], z)
    >>> plain = generic_force_spectra(omega, truck, z)
    >>> bool(np.max(np.abs(forces[0] - plain)) < 1e-9 * np.max(np.abs(plain)))
    True
    """
    core = _Core(vehicles)
    P, F = core.P, omega.size
    Z = z_wheels if z_wheels.ndim == 3 else z_wheels[None]  # slot order block by block
    forces = np.empty((P, core.nw, F), dtype=complex)
    qc = np.empty((P, core.nc, F), dtype=complex)
    stroke = np.empty((P, core.nw, F), dtype=complex)
    # frequency blocks small enough for the cache: the same operations, far less memory
    # traffic and no large temporaries
    for a in range(0, F, block):
        sl = slice(a, min(F, a + block))
        f_b, q_b, s_b = core.block(omega[sl], Z[:, core.order, sl])
        forces[:, core.order, sl] = f_b
        qc[:, :, sl] = q_b
        stroke[:, core.order, sl] = s_b
    return forces, qc, stroke


def generic_force_spectra(omega: Array, vehicle: AssembledVehicle, z_wheels: CArray) -> CArray:
    """Force spectra by the plain batched solve of ``(K + i w C - w^2 M) q = (Kz + i w Cz) Z``
    per frequency (the independent check and the benchmark baseline). Shape (n_wheels, F)."""
    iw = 1j * omega[:, None, None]
    dyn = vehicle.K + iw * vehicle.C - (omega * omega)[:, None, None] * vehicle.M
    rhs = (vehicle.Kz + iw * vehicle.Cz) @ z_wheels.T[:, :, None]  # (F, n, 1)
    qv = np.linalg.solve(dyn, rhs)[..., 0]  # (F, n)
    t = vehicle.tire_stiffness_N_m + 1j * omega[:, None] * vehicle.tire_damping_Ns_m
    return np.asarray((t * (z_wheels.T - qv @ vehicle.contact_rows.T)).T)
