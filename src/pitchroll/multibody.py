"""Solvers for an assembled whole vehicle (:mod:`pitchroll.assembly`): spectral and time domain.

Road input. Wheel w at x_w behind axle 1 on track t_w meets the road later than axle 1:
``z_w(s) = z_t(s - x_w)``, so its spectrum is ``Z_w = Z_t exp(-i kappa x_w)`` (exact for
any x_w, as the bicycle model's contact 2 in :mod:`pitchroll.spectral`), seen through its
tire footprint: times ``sinc(kappa L_w / 2)`` (:func:`pitchroll.tire.footprint_factor`).

Spectral solve (exact per frequency, omega = kappa v). The unsprung mass of a suspended
wheel j is coupled only to its parent's point p_j (a body or a beam) and to the road, so it
is eliminated exactly as in :mod:`pitchroll.model`: with ``s_j = k_s + i w c_s``,
``t_j = k_t + i w c_t`` and ``d_j = s_j + t_j - w^2 m_j``,

    u_j = (t_j Z_j + s_j p_j q) / d_j,   e_j = s_j (t_j - w^2 m_j) / d_j,   g_j = s_j t_j / d_j,

and the bodies and beams (the core, a few coordinates) solve

    [K_0 + i w C_0 - w^2 M_0 + sum_j e_j p_j p_j^T + sum_d t_d p_d p_d^T] q
        = sum_j g_j Z_j p_j + sum_d t_d Z_d p_d

(d: wheels riding directly on a beam), batched over frequencies in cache-sized blocks. The
pavement force is ``F_j = t_j (Z_j - u_j) = a_j Z_j - g_j p_j q`` with
``a_j = t_j (s_j - w^2 m_j) / d_j`` (``t_d (Z_d - p_d q)`` on a beam); body outputs on the
periodic boundaries follow from the weighted cross-spectral matrices of q
(:func:`body_outputs`). The generic solve of the whole ``(K + i w C - w^2 M) q =
(Kz + i w Cz) Z`` (:func:`generic_force_spectra`) is the independent check and the
benchmark's baseline.

Boundaries and statistics are those of the two-contact models (:mod:`pitchroll.boundary`,
:func:`pitchroll.spectral.statistics`). For ``lead-in`` the lead-in adds the last wheel's
distance x_max (it reaches the first sample last) and the zero pad covers x_max, so the
delayed inputs wrap around onto flat road only.

Time domain (:func:`simulate`): the same reduced equations in state space
``x = (q, M q' - Cz z)`` (as :func:`pitchroll.model.state_space`), each wheel's input the
cubic spline through the delayed (and footprint-filtered) track, discretized exactly for
the piecewise-cubic input (:func:`pitchroll.timedomain._cubic_hold`) and run mode by mode;
``periodic``/``closed`` are solved for the periodic steady state exactly (per mode,
``xi_0 = xi_N / (1 - lambda^N)``, the limit of driving the loop until every mode has
decayed), ``lead-in`` from rest.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from pitchroll import boundary as bnd
from pitchroll.assembly import AssembledVehicle, WholeVehicle, assemble
from pitchroll.errors import OptionError, ProfileError
from pitchroll.profile import RoadProfile
from pitchroll.result import Result
from pitchroll.spectral import RoadSpectrum, road_spectrum, statistics
from pitchroll.tire import check_footprint, footprint_factor, lift_off_fraction

Array = NDArray[np.float64]
CArray = NDArray[np.complex128]

#: Elements of the batched (P, F, n, n) core matrix computed at once (memory bound).
CHUNK_ELEMENTS = 1 << 22
#: Frequencies solved at once by :func:`core_response` (blocks that stay in the cache).
FREQUENCY_BLOCK = 4096


def as_assembled(vehicle: AssembledVehicle | WholeVehicle) -> AssembledVehicle:
    """An assembled model from a description or an assembled model."""
    return vehicle if isinstance(vehicle, AssembledVehicle) else assemble(vehicle)


def footprints(vehicle: AssembledVehicle, footprint_m: float | None) -> Array:
    """Footprint per wheel [m]: the description's, or `footprint_m` for every wheel."""
    if footprint_m is None:
        return np.asarray(vehicle.wheel_footprint_m, dtype=float)
    return np.full(vehicle.n_wheels, check_footprint(footprint_m, "footprint_m"))


def setup(
    profile: RoadProfile,
    vehicle: AssembledVehicle,
    speed_m_s: float,
    *,
    boundary: str = bnd.DEFAULT_BOUNDARY,
    lead_in_m: float | None = None,
) -> bnd.Setup:
    """Validate the options and condition the profile's tracks for a whole vehicle."""
    if boundary not in bnd.BOUNDARIES:
        raise OptionError(f"unknown boundary '{boundary}'; allowed: {', '.join(bnd.BOUNDARIES)}")
    if not (isinstance(speed_m_s, (int, float)) and math.isfinite(speed_m_s) and speed_m_s > 0):
        raise OptionError(f"speed must be a number > 0, got {speed_m_s!r}")
    bnd.check_lead_in(boundary, lead_in_m)
    paths = vehicle.description.wheel_paths
    if paths == 2 and profile.n_tracks != 2:
        raise ProfileError(
            f"{profile.source}: the vehicle '{vehicle.name}' has two wheel paths "
            "(wheel_paths = 2) and needs two tracks (left, right); the profile has one: use "
            "a pitch-plane vehicle (wheel_paths = 1)"
        )
    x_max = float(vehicle.wheel_x_m.max())
    if x_max >= profile.length_m / 2:
        raise OptionError(
            f"the vehicle '{vehicle.name}' is {x_max:g} m long (axle 1 to the last axle); the "
            f"profile ({profile.length_m:g} m) must be longer than twice that"
        )
    lead = 0.0
    if boundary == "lead-in":
        if lead_in_m is None:
            rate = vehicle.slowest_decay_rate
            if rate <= 0:
                raise OptionError(
                    "the vehicle has an undamped mode (all damping zero?); a lead-in cannot "
                    "be found: use boundary 'periodic'"
                )
            lead = speed_m_s * math.log(1.0 / bnd.LEAD_IN_DECAY) / rate + x_max
        else:
            lead = float(lead_in_m)
    return bnd.condition(profile, profile.elevation_m[:paths], model="vehicle",
                         boundary=boundary, lead_m=lead)


def pad_samples(vehicles: Sequence[AssembledVehicle], speed_m_s: float, dx_m: float) -> int:
    """Zero pad [samples] for ``lead-in``: the response dies out to :data:`boundary.PAD_DECAY`
    (at least :data:`boundary.PAD_TIME_S` of travel) after the last wheel has left the data."""
    dist = bnd.PAD_TIME_S * speed_m_s
    for v in vehicles:
        rate = v.slowest_decay_rate
        if rate <= 0:
            raise OptionError(
                f"the vehicle '{v.name}' has an undamped mode (all damping zero?): its response "
                "from rest never dies out; use boundary 'periodic' or 'closed'"
            )
        dist = max(dist, speed_m_s * math.log(1.0 / bnd.PAD_DECAY) / rate)
    x_max = max(float(v.wheel_x_m.max()) for v in vehicles)
    return int(math.ceil((dist + x_max + bnd.RAMP_M) / dx_m)) + 4


def wheel_spectra(road: RoadSpectrum, vehicle: AssembledVehicle, footprint_m: Array) -> CArray:
    """Road spectrum under each wheel: ``Z_t exp(-i kappa x_w) sinc(kappa L_w / 2)`` [m]."""
    kappa = road.kappa_rad_per_m
    out = np.empty((vehicle.n_wheels, kappa.size), dtype=complex)
    keys = [(float(vehicle.wheel_x_m[w]), float(footprint_m[w]))
            for w in range(vehicle.n_wheels)]
    for a in range(0, kappa.size, FREQUENCY_BLOCK):  # in cache-sized blocks
        sl = slice(a, a + FREQUENCY_BLOCK)
        k = kappa[sl]
        factors: dict[tuple[float, float], CArray] = {}  # delay times footprint, per (x, L)
        sincs: dict[float, Array] = {}
        for w, key in enumerate(keys):
            if key not in factors:
                factor = np.exp(-1j * (k * key[0])) if key[0] else np.ones(k.size, complex)
                if key[1] > 0:
                    if key[1] not in sincs:
                        sincs[key[1]] = footprint_factor(k, key[1])
                    factor *= sincs[key[1]]
                factors[key] = factor
            np.multiply(road.spectra[vehicle.wheel_track[w] - 1, sl], factors[key],
                        out=out[w, sl])
    return out


def _real_matmul(W: Array, Z: CArray) -> CArray:
    """``W @ Z`` for real W (..., a, b) and complex Z (..., b, F) as one real product."""
    Zr = np.ascontiguousarray(Z).view(np.float64)  # (..., b, 2F)
    return np.ascontiguousarray(np.matmul(W, Zr)).view(np.complex128)


#: A pivot smaller than this fraction of its row's diagonal sends that frequency to
#: the pivoting solver (numpy.linalg.solve).
PIVOT_FLOOR = 1e-6


def solve_symmetric(entries: list[list[CArray | None]], rhs: list[CArray]) -> CArray:
    """Solve complex-symmetric systems, one per frequency, held entry by entry.

    Gaussian elimination without pivoting on the upper triangle (``entries[i][j]``, j >= i,
    arrays of shape (..., F); None for a structural zero), the natural order of the core's
    coordinates; a frequency whose pivot falls below :data:`PIVOT_FLOOR` of its diagonal
    is solved again with partial pivoting (``numpy.linalg.solve``), so the result is that
    of a pivoting solver everywhere.

    Returns
    -------
    ndarray, shape (n, ..., F)
    """
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return _solve_symmetric(entries, rhs)


def _solve_symmetric(entries: list[list[CArray | None]], rhs: list[CArray]) -> CArray:
    n = len(rhs)
    a = [[entries[i][j] if j >= i else None for j in range(n)] for i in range(n)]
    original = [list(row) for row in a]  # the updates below make new arrays: no copies
    r = list(rhs)
    bad = np.zeros(rhs[0].shape, dtype=bool)
    inverse: list[CArray] = []
    for k in range(n):
        pivot = a[k][k]
        diag = original[k][k]
        assert pivot is not None and diag is not None
        # a small pivot (or NaN) sends its frequency to the pivoting solver
        bad |= ~(np.abs(pivot) >= PIVOT_FLOOR * np.abs(diag))
        inv = 1.0 / pivot
        inverse.append(inv)
        for i in range(k + 1, n):
            aki = a[k][i]
            if aki is None:
                continue
            f = aki * inv
            for j in range(i, n):
                akj = a[k][j]
                if akj is None:
                    continue
                aij = a[i][j]
                if aij is None:
                    a[i][j] = -f * akj
                else:
                    a[i][j] = aij - f * akj
            r[i] = r[i] - f * r[k]
    x: list[CArray] = [np.empty(0, dtype=complex)] * n
    for i in range(n - 1, -1, -1):
        acc = r[i]
        for j in range(i + 1, n):
            aij = a[i][j]
            if aij is not None:
                acc = acc - aij * x[j]
        x[i] = acc * inverse[i]
    out = np.stack(x)
    idx = np.nonzero(bad)
    if idx[0].size:
        zero = np.zeros(idx[0].size, dtype=complex)
        full = np.empty((idx[0].size, n, n), dtype=complex)
        for i in range(n):
            for j in range(n):
                e = original[min(i, j)][max(i, j)]
                full[:, i, j] = zero if e is None else e[idx]
        b = np.stack([v[idx] for v in rhs], axis=-1)
        where: tuple[Any, ...] = (slice(None), *idx)
        out[where] = np.linalg.solve(full, b[..., None])[..., 0].T
    return out


def core_response(
    omega: Array, vehicles: Sequence[AssembledVehicle], z_wheels: CArray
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

    Returns
    -------
    forces : ndarray, shape (P, n_wheels, F)
        Pavement force spectra [N].
    q : ndarray, shape (P, n_core, F)
        Spectra of the core coordinates (bodies and beams).
    stroke : ndarray, shape (P, n_wheels, F)
        Spectrum of each suspended wheel's suspension stroke (parent point minus unsprung
        mass) [m]; 0 for wheels riding on a beam.
    """
    first = vehicles[0]
    P = len(vehicles)
    nc = first.n_core
    nw = first.n_wheels
    cw = np.array(first.corner_wheels, dtype=int)
    dw = np.array(first.direct_wheels, dtype=int)
    nco = cw.size
    F = omega.size
    Z = np.broadcast_to(z_wheels, (P, nw, F))

    def stack(name: str) -> Array:
        return np.stack([getattr(v, name) for v in vehicles])

    rows = np.concatenate([stack("corner_rows"), stack("direct_rows")], axis=1)  # (P,nt,nc)
    # per-wheel coefficients, computed once per distinct parameter set of a wheel (the two
    # sides of an axle, the axles of a group usually share theirs): its "kind"
    ks, cs = stack("corner_stiffness_N_m"), stack("corner_damping_Ns_m")
    mu = stack("corner_mass_kg")
    kt, ct = stack("tire_stiffness_N_m"), stack("tire_damping_Ns_m")
    keys: dict[bytes, int] = {}
    kinds: list[int] = []
    values: list[tuple[Array, ...]] = []
    for j, w in enumerate(cw):
        key = np.stack([ks[:, j], cs[:, j], mu[:, j], kt[:, w], ct[:, w]])
        kinds.append(keys.setdefault(key.tobytes(), len(keys)))
        if kinds[-1] == len(values):
            values.append(tuple(col[:, None] for col in key))
    direct_keys: dict[bytes, int] = {}
    direct_kinds: list[int] = []
    direct_values: list[tuple[Array, Array]] = []
    for w in dw:
        key = np.stack([kt[:, w], ct[:, w]])
        direct_kinds.append(direct_keys.setdefault(key.tobytes(), len(direct_keys)))
        if direct_kinds[-1] == len(direct_values):
            direct_values.append((kt[:, w, None], ct[:, w, None]))
    # D_ij = K0_ij + i w C0_ij - w^2 M0_ij + sum_kinds coef_k sum_{t of kind k} R_ti R_tj:
    # one real product with the upper-triangle weights W (P, n_pairs, 3 + n_kinds) of the
    # structurally nonzero pairs (a left-right symmetric vehicle's bounce-roll weights cancel
    # exactly)
    iu, ju = np.triu_indices(nc)
    n_kinds = len(values) + len(direct_values)
    W = np.zeros((P, iu.size, 3 + n_kinds))
    W[:, :, 0] = stack("core_K")[:, iu, ju]
    W[:, :, 1] = stack("core_C")[:, iu, ju]
    W[:, :, 2] = stack("core_M")[:, iu, ju]
    products = rows[:, :, iu] * rows[:, :, ju]  # (P, nt, n_pairs)
    for j in range(nco):
        W[:, :, 3 + kinds[j]] += products[:, j]
    for j in range(dw.size):
        W[:, :, 3 + len(values) + direct_kinds[j]] += products[:, nco + j]
    structural = np.flatnonzero(np.any(W != 0.0, axis=(0, 2)))
    W = np.ascontiguousarray(W[:, structural])
    rows_t = np.ascontiguousarray(np.swapaxes(rows, 1, 2))
    nt = nco + dw.size
    forces = np.empty((P, nw, F), dtype=complex)
    qc = np.empty((P, nc, F), dtype=complex)
    stroke = np.zeros((P, nw, F), dtype=complex)
    # frequency blocks small enough for the cache: the same operations, far less memory
    # traffic and no large temporaries
    for a in range(0, F, FREQUENCY_BLOCK):
        sl = slice(a, min(F, a + FREQUENCY_BLOCK))
        om = omega[sl]
        iw = 1j * om
        w2 = om * om
        z = Z[:, :, sl]
        n_f = om.size
        coef = np.empty((P, 3 + n_kinds, n_f), dtype=complex)
        coef[:, 0] = 1.0
        coef[:, 1] = iw
        coef[:, 2] = -w2
        # corner: e = s v / d, g = s t / d (eliminated unsprung mass), force F = a Z - g p
        # with a = t (s - w^2 m) / d, stroke p - u = (v p - t Z) / d; direct: F = t (Z - p)
        coef_g, coef_a, coef_v, coef_t = [], [], [], []
        for k, (k_s, c_s, m_u, k_t, c_t) in enumerate(values):
            s_ = k_s + iw * c_s
            t_ = k_t + iw * c_t
            v_ = t_ - w2 * m_u
            inv_d = 1.0 / (s_ + v_)
            s_d = s_ * inv_d
            np.multiply(s_d, v_, out=coef[:, 3 + k])
            coef_g.append(s_d * t_)
            coef_a.append(t_ * (s_ - w2 * m_u) * inv_d)
            coef_v.append(v_ * inv_d)
            coef_t.append(t_ * inv_d)
        t_direct = []
        for k, (k_t, c_t) in enumerate(direct_values):
            t_direct.append(k_t + iw * c_t)
            coef[:, 3 + len(values) + k] = t_direct[-1]
        gain = np.empty((P, nt, n_f), dtype=complex)
        for j, w in enumerate(cw):
            np.multiply(coef_g[kinds[j]], z[:, w], out=gain[:, j])
        for j, w in enumerate(dw):
            np.multiply(t_direct[direct_kinds[j]], z[:, w], out=gain[:, nco + j])
        pairs = _real_matmul(W, coef)  # (P, n_structural, f)
        rhs = _real_matmul(rows_t, gain)  # (P, nc, f)
        entries: list[list[CArray | None]] = [[None] * nc for _ in range(nc)]
        for m, pair in enumerate(structural):
            entries[int(iu[pair])][int(ju[pair])] = pairs[:, m]
        q_blk = solve_symmetric(entries, [rhs[:, i] for i in range(nc)])  # (nc, P, f)
        qc[:, :, sl] = np.moveaxis(q_blk, 0, 1)
        pq = _real_matmul(rows, qc[:, :, sl])  # (P, nt, f): each wheel's parent point
        for j, w in enumerate(cw):
            k = kinds[j]
            out = forces[:, w, sl]
            np.multiply(coef_a[k], z[:, w], out=out)
            out -= coef_g[k] * pq[:, j]
            out = stroke[:, w, sl]
            np.multiply(coef_v[k], pq[:, j], out=out)
            out -= coef_t[k] * z[:, w]
        for j, w in enumerate(dw):
            out = forces[:, w, sl]
            np.subtract(z[:, w], pq[:, nco + j], out=out)
            out *= t_direct[direct_kinds[j]]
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


def _std(road: RoadSpectrum, spectra: CArray, speed_m_s: float, first: int) -> Array:
    """Standard deviation of each row of `spectra` over the statistics window (Parseval for
    the periodic boundaries, as :func:`pitchroll.spectral.statistics`)."""
    if spectra.shape[0] == 0:
        return np.zeros(0)
    if not road.setup.periodic:
        return statistics(road, spectra, speed_m_s, first, histories=False)[0]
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


def analyze(
    profile: RoadProfile,
    vehicle: AssembledVehicle | WholeVehicle,
    speed_m_s: float,
    *,
    boundary: str = bnd.DEFAULT_BOUNDARY,
    lead_in_m: float | None = None,
    footprint_m: float | None = None,
    histories: bool = True,
    points: Sequence[tuple[str, float, float]] = (),
) -> Result:
    """Dynamic tire forces of every wheel of a whole vehicle by the exact spectral method.

    Parameters
    ----------
    profile : RoadProfile
        One track (``wheel_paths = 1``) or two (left, right).
    vehicle : AssembledVehicle or WholeVehicle
    speed_m_s : float
        Speed [m/s].
    boundary : {"closed", "lead-in", "periodic"}
        See :mod:`pitchroll.boundary`.
    lead_in_m : float, optional
        Override the lead-in excluded from the statistics [m] (``lead-in`` only).
    footprint_m : float, optional
        Tire footprint for every wheel [m] (default: each axle's ``tire_footprint``,
        else :data:`pitchroll.tire.DEFAULT_FOOTPRINT_M`); 0 is the point contact.
    histories : bool
        Keep the force and rate histories in the result.
    points : sequence of (body, x [m], y [m])
        Points whose rms vertical acceleration is reported (besides each body's centre).

    Returns
    -------
    Result
        ``model="vehicle"``; the body outputs in ``extras``.
    """
    return analyze_many(profile, [as_assembled(vehicle)], speed_m_s, boundary=boundary,
                        lead_in_m=lead_in_m, footprint_m=footprint_m, histories=histories,
                        points=points)[0]


def analyze_many(
    profile: RoadProfile,
    vehicles: Sequence[AssembledVehicle],
    speed_m_s: float,
    *,
    boundary: str = bnd.DEFAULT_BOUNDARY,
    lead_in_m: float | None = None,
    footprint_m: float | None = None,
    histories: bool = False,
    points: Sequence[tuple[str, float, float]] = (),
    body_outputs: bool = True,
) -> list[Result]:
    """:func:`analyze` for parameter sets of one structure (a sweep), sharing the profile's
    conditioning and spectrum, the wheels' delayed inputs and the solve's batching.

    The set-up (lead-in, pad) is that of the first vehicle's slowest mode and the longest
    pad, so every point of a sweep uses the same window. ``body_outputs=False`` leaves the
    body motions out of ``extras`` (a sweep's points need the wheel forces only).
    """
    if not vehicles:
        return []
    first = vehicles[0]
    for v in vehicles[1:]:
        if v.coordinates != first.coordinates or v.wheel_labels != first.wheel_labels:
            raise OptionError("analyze_many needs vehicles of one structure (same bodies, "
                              "groups and axles)")
    st = setup(profile, first, speed_m_s, boundary=boundary, lead_in_m=lead_in_m)
    pad = pad_samples(vehicles, speed_m_s, st.dx_m) if st.boundary == "lead-in" else 0
    road = road_spectrum(st, pad)
    omega = road.kappa_rad_per_m * speed_m_s
    feet = [footprints(v, footprint_m) for v in vehicles]
    same_inputs = all(np.array_equal(v.wheel_x_m, first.wheel_x_m) and np.array_equal(f, feet[0])
                      for v, f in zip(vehicles, feet, strict=True))
    if same_inputs:
        z_w: CArray = wheel_spectra(road, first, feet[0])
    else:
        z_w = np.stack([wheel_spectra(road, v, f) for v, f in zip(vehicles, feet, strict=True)])
    out: list[Result] = []
    step = max(1, CHUNK_ELEMENTS // max(1, omega.size * first.n_core ** 2))
    for a in range(0, len(vehicles), step):
        chunk = list(vehicles[a : a + step])
        zc = z_w if same_inputs else z_w[a : a + step]
        forces, q, stroke = core_response(omega, chunk, zc)
        for p, v in enumerate(chunk):
            out.append(_result(profile, st, road, v, speed_m_s, feet[a + p], forces[p], q[p],
                               stroke[p], omega, histories, points if body_outputs else None))
    return out


def _result(
    profile: RoadProfile,
    st: bnd.Setup,
    road: RoadSpectrum,
    v: AssembledVehicle,
    speed_m_s: float,
    feet: Array,
    forces: CArray,
    q: CArray,
    stroke: CArray,
    omega: Array,
    histories: bool,
    points: Sequence[tuple[str, float, float]] | None,
) -> Result:

    first = st.first_sample
    if road.setup.periodic and not histories:
        # Parseval as spectral.statistics, |i w F|^2 = w^2 |F|^2 from one power spectrum
        n = road.n_fft
        weight = _parseval_weights(road)
        square = np.square(np.ascontiguousarray(forces).view(np.float64))
        f_std = np.sqrt(square @ np.repeat(weight, 2)) / n
        r_std = np.sqrt(square @ np.repeat(weight * omega**2, 2)) / n
        f_hist = r_hist = None
    else:
        f_std, r_std, f_hist, r_hist = statistics(road, forces, speed_m_s, first,
                                                  histories=histories)
    if f_hist is None:  # the lift-off check needs the force over the window; single
        # precision is ample to tell a total load <= 0 (a relative error of 1e-7)
        check = np.fft.irfft(forces.astype(np.complex64), n=road.n_fft,
                             axis=-1)[..., first : road.n_data]
    else:
        check = f_hist
    static = v.static_load_N
    if check.dtype == np.float32:  # as tire.lift_off_fraction, without widening the samples
        lift = np.count_nonzero(check <= -static.astype(np.float32)[:, None],
                                axis=-1) / check.shape[-1]
    else:
        lift = lift_off_fraction(static, check)
    extras = ({} if points is None
              else body_outputs(road, v, speed_m_s, first, q, stroke, omega, points))
    return _vehicle_result("spectral", profile, st, v, speed_m_s, feet, f_std, r_std, f_hist,
                          r_hist, histories, lift, extras)


def _vehicle_result(
    solver: str,
    profile: RoadProfile,
    st: bnd.Setup,
    v: AssembledVehicle,
    speed_m_s: float,
    feet: Array,
    f_std: Array,
    r_std: Array,
    f_hist: Array | None,
    r_hist: Array | None,
    histories: bool,
    lift: Array,
    extras: dict[str, Any] | None = None,
) -> Result:
    """The :class:`Result` of a whole vehicle's solve (shared by the spectral and the
    time-domain solver), its band-limit and lift-off warnings emitted and recorded.

    Parameters
    ----------
    solver : str
    profile : RoadProfile
        The profile as given (its conditioning history).
    st : Setup
    v : AssembledVehicle
    speed_m_s : float
        Speed [m/s].
    feet : ndarray
        Each wheel's footprint [m].
    f_std, r_std : ndarray
        Per wheel: std of the dynamic force [N] and of its rate [N/s].
    f_hist, r_hist : ndarray or None
        Force [N] and rate [N/s] histories over the window, (n_wheels, n_window).
    histories : bool
        Keep the histories.
    lift : ndarray
        Per wheel, the share of the window with total force <= 0.
    extras : dict, optional
        Body outputs.
    """
    from pitchroll.bandwidth import wheel_hop_hz

    first = st.first_sample
    result = Result(
        solver=solver,
        model="vehicle",
        boundary=st.boundary,
        speed_m_s=float(speed_m_s),
        spacing_m=None,
        vehicle=v,
        static_load_N=np.asarray(v.static_load_N, dtype=float),
        force_std_N=np.asarray(f_std, dtype=float),
        rate_std_N_per_s=np.asarray(r_std, dtype=float),
        window_m=(st.x0_m + st.dx_m * first, st.x0_m + st.dx_m * (st.n_samples - 1)),
        distance_m=(np.asarray(st.x0_m + st.dx_m * np.arange(first, st.n_samples), dtype=float)
                    if histories else None),
        force_N=f_hist if histories else None,
        rate_N_per_s=r_hist if histories else None,
        source=st.source,
        conditioning=(*profile.history, *st.steps),
        lead_in_m=st.lead_in_m,
        contact_labels=v.wheel_labels,
        contact_offset_m=tuple(float(x) for x in v.wheel_x_m),
        contact_track=v.wheel_track,
        footprint_m=tuple(float(f) for f in feet),
        dx_m=float(st.dx_m),
        wheel_hop_hz=float(wheel_hop_hz(v.M, v.K)),
        lift_off_fraction=np.asarray(lift, dtype=float),
        extras={} if extras is None else extras,
    )
    lines = _warnings(result, stacklevel=5)
    if lines:
        from dataclasses import replace

        result = replace(result, warnings=tuple(lines))
    return result


def _warnings(result: Result, stacklevel: int = 4) -> list[str]:
    """Band-limited profile and wheel lift-off: one line each, emitted and recorded
    (`stacklevel` as :func:`pitchroll.warn.emit`'s, counted from this function's caller's
    caller)."""
    from pitchroll import bandwidth, warn

    lines: list[str] = []
    if result.band_limited:
        lines.append(warn.emit(bandwidth.message(result.source, result.dx_m, result.speed_m_s,
                                                 result.bandwidth_hz, result.wheel_hop_hz),
                               stacklevel=stacklevel))
    lift = result.lift_off_fraction
    if lift is not None and np.any(lift > 0):
        worst = int(np.argmax(lift))
        n = int(np.count_nonzero(lift > 0))
        lines.append(warn.emit(
            f"{result.source}: {n} wheel(s) leave the road in the linear answer (total tire "
            f"force <= 0; worst {result.labels[worst]}, {100 * lift[worst]:.3g} % of the "
            "window): DLC and std(dF/dt) there are not physical", stacklevel=stacklevel))
    return lines


def body_outputs(
    road: RoadSpectrum,
    v: AssembledVehicle,
    speed_m_s: float,
    first: int,
    q: CArray,
    stroke: CArray,
    omega: Array,
    points: Sequence[tuple[str, float, float]] = (),
) -> dict[str, Any]:
    """rms bounce [m], pitch and roll [rad] and centre-of-mass vertical acceleration
    [m/s^2] per body, rms suspension stroke per wheel [m] (None for a wheel riding on a
    beam) and per group side, rms vertical acceleration at the requested points.

    `q` holds the core coordinates' spectra (n_core, F), `stroke` the wheels' (n_wheels, F).
    """
    desc = v.description
    nc = v.n_core
    rows: list[Array] = []
    for b in desc.body:
        z, pitch, roll = v.body_rows[b.name]
        rows.append(z)
        rows.append(pitch if pitch is not None else np.zeros_like(z))
        rows.append(roll if roll is not None else np.zeros_like(z))
    disp_rows = np.array(rows)[:, :nc]
    acc_rows = [v.point_row(b.name, b.x, 0.0) for b in desc.body]
    acc_rows += [v.point_row(name, x, y) for name, x, y in points]
    acc_r = np.array(acc_rows)[:, :nc]
    groups = list(v.group_stroke_rows)
    g_rows = (np.array([v.group_stroke_rows[k] for k in groups])[:, :nc] if groups
              else np.zeros((0, nc)))
    if road.setup.periodic:
        # Parseval for every combination r q of the core coordinates at once: with the
        # weighted cross-spectral matrices S_p = sum_k w_k omega_k^p q_k q_k^H,
        # var(r q) = r^T S_0 r / N^2 and var of its acceleration r^T S_4 r / N^2
        weight = _parseval_weights(road)
        qh = q.conj().T
        s0 = (q * weight) @ qh
        s4 = (q * (weight * omega**4)) @ qh

        def rms(r: Array, s: CArray) -> Array:
            var = np.einsum("ri,ij,rj->r", r, s, r).real
            return np.asarray(np.sqrt(np.maximum(var, 0.0)) / road.n_fft, dtype=float)

        disp_std = rms(disp_rows, s0)
        acc_std = rms(acc_r, s4)
        g_std = rms(g_rows, s0)
        stroke_std = _std(road, stroke, speed_m_s, first)
    else:
        disp = _real_matmul(disp_rows, q)  # (3 n_bodies, F)
        acc = -(omega * omega) * _real_matmul(acc_r, q)
        gstroke = _real_matmul(np.ascontiguousarray(g_rows), q)
        stds = _std(road, np.concatenate([disp, acc, stroke, gstroke]), speed_m_s, first)
        disp_std = stds[: disp_rows.shape[0]]
        acc_std = stds[disp_rows.shape[0] : disp_rows.shape[0] + len(acc_rows)]
        stroke_std = stds[disp_rows.shape[0] + len(acc_rows) :][: v.n_wheels]
        g_std = stds[disp_rows.shape[0] + len(acc_rows) + v.n_wheels :]
    nb = len(desc.body)
    disp_std = disp_std.reshape(nb, 3)
    bodies = []
    for i, b in enumerate(desc.body):
        _, pitch, roll = v.body_rows[b.name]
        bodies.append({
            "name": b.name,
            "bounce_rms_m": float(disp_std[i, 0]),
            "pitch_rms_rad": float(disp_std[i, 1]) if pitch is not None else None,
            "roll_rms_rad": float(disp_std[i, 2]) if roll is not None else None,
            "acceleration_rms_m_s2": float(acc_std[i]),
        })
    direct = set(v.direct_wheels)
    return {
        "bodies": bodies,
        "suspension_stroke_rms_m": [None if w in direct else float(stroke_std[w])
                                    for w in range(v.n_wheels)],
        "group_stroke_rms_m": {k: float(x) for k, x in zip(groups, g_std, strict=True)},
        "acceleration_points": [
            {"body": name, "x_m": float(x), "y_m": float(y),
             "acceleration_rms_m_s2": float(acc_std[nb + i])}
            for i, (name, x, y) in enumerate(points)
        ],
    }


# ---------------------------------------------------------------------- time domain
def state_space(v: AssembledVehicle) -> dict[str, Array]:
    """``x' = A x + B z``, ``F = Cf x + Df z + Ef z'`` with ``x = (q, M q' - Cz z)``.

    Raises
    ------
    OptionError
        When M is singular (a massless coordinate: a beam of zero mass).
    """
    M, C, K, Kz, Cz = v.M, v.C, v.K, v.Kz, v.Cz
    if np.linalg.cond(M) > 1e12:
        raise OptionError(
            f"the time-domain solver needs a regular mass matrix; '{v.name}' has a massless "
            "coordinate (a group beam of zero mass?): use the spectral solver"
        )
    Minv = np.linalg.inv(M)
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), Minv], [-K, -C @ Minv]])
    B = np.vstack([Minv @ Cz, Kz - C @ Minv @ Cz])
    kt, ct = v.tire_stiffness_N_m, v.tire_damping_Ns_m
    Fq = -kt[:, None] * v.contact_rows
    Fqd = -ct[:, None] * v.contact_rows
    return {
        "A": A,
        "B": B,
        "Cf": np.hstack([Fq, Fqd @ Minv]),
        "Df": np.diag(kt) + Fqd @ Minv @ Cz,
        "Ef": np.diag(ct),
    }


def simulate(
    profile: RoadProfile,
    vehicle: AssembledVehicle | WholeVehicle,
    speed_m_s: float,
    *,
    boundary: str = bnd.DEFAULT_BOUNDARY,
    lead_in_m: float | None = None,
    footprint_m: float | None = None,
    histories: bool = True,
) -> Result:
    """The same forces by time-domain simulation of the assembled equations (module
    docstring); same arguments as :func:`analyze`. Body outputs are not computed."""
    from scipy.interpolate import CubicSpline

    from pitchroll.timedomain import cubic_hold_response
    from pitchroll.tire import filter_tracks

    v = as_assembled(vehicle)
    st = setup(profile, v, speed_m_s, boundary=boundary, lead_in_m=lead_in_m)
    feet = footprints(v, footprint_m)
    ss = state_space(v)
    n = st.n_samples
    dx = st.dx_m
    periodic = st.periodic
    x_max = float(v.wheel_x_m.max())
    n_before = int(math.ceil(x_max / dx)) + 8
    x = dx * np.arange(n)
    splines = []
    n_ext = 0
    if not periodic and np.any(feet > 0):
        # the footprint on the road the spectral solver drives: the track, its return to zero
        # and the flat pad, as one period of the same length
        from scipy.fft import next_fast_len

        n_ext = next_fast_len(n + max(pad_samples([v], speed_m_s, dx), 8), real=True)
    for w in range(v.n_wheels):
        track = st.tracks[v.wheel_track[w] - 1]
        before = np.zeros(n_before)
        if feet[w] > 0 and periodic:
            track = filter_tracks(track[None], dx, feet[w])[0]
        elif feet[w] > 0:
            ext = filter_tracks(bnd.extend(track[None], n_ext, dx), dx, feet[w])[0]
            track, before = ext[:n], ext[n_ext - n_before :]
        xs = x - v.wheel_x_m[w]
        if periodic:
            base = CubicSpline(dx * np.arange(n + 1), np.append(track, track[0]),
                               bc_type="periodic")
            vals = base(np.mod(xs, dx * n))
            splines.append(CubicSpline(dx * np.arange(n + 1), np.append(vals, vals[0]),
                                       bc_type="periodic"))
        else:
            # flat road before the first sample (the spectral solver's pad), delayed by x_w
            grid = dx * np.arange(-n_before, n)
            base = CubicSpline(grid, np.concatenate([before, track]))
            shifted = grid - v.wheel_x_m[w]
            vals = np.where(shifted < grid[0], 0.0, base(np.maximum(shifted, grid[0])))
            splines.append(CubicSpline(grid, vals))
    force, rate = cubic_hold_response(ss, splines, n, dx, speed_m_s, periodic,
                                      0 if periodic else n_before)
    start = st.first_sample
    f_hist, r_hist = force[:, start:], rate[:, start:]
    return _vehicle_result("time-domain", profile, st, v, speed_m_s, feet, f_hist.std(axis=1),
                          r_hist.std(axis=1), f_hist, r_hist, histories,
                          lift_off_fraction(v.static_load_N, f_hist))


def sweep_points(
    profile: RoadProfile,
    description: WholeVehicle,
    speed_m_s: float,
    grid: Mapping[str, Sequence[Any]],
    **kwargs: Any,
) -> tuple[list[dict[str, Any]], list[Result]]:
    """A whole vehicle over the Cartesian grid of field values (``body.2.mass``,
    ``axle.3.suspension_stiffness``, ``track_width``: :meth:`WholeVehicle.with_values`).

    Every point is validated and assembled, then all points run through
    :func:`analyze_many` (one conditioning, one road spectrum, shared wheel inputs).
    `kwargs` go to :func:`analyze_many`.

    Returns
    -------
    points : list of dict
        The field values of each point, in grid order (the last key varying fastest).
    results : list of Result
    """
    import itertools

    names = list(grid)
    points = [dict(zip(names, combo, strict=True))
              for combo in itertools.product(*(grid[k] for k in names))]
    vehicles = [assemble(description.with_values(p)) for p in points]
    kwargs.setdefault("body_outputs", False)
    return points, analyze_many(profile, vehicles, speed_m_s, **kwargs)
