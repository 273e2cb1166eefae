"""Strains along the road: every tire of a passage superposed, at each road position.

The pavement is linear elastic and the loading quasi-static (the module docstring of
:mod:`pitchroll.pavement.life` says where that stops). The response to one tire is then the
structure's axisymmetric response to a circular load, evaluated once per structure on a grid
and interpolated (:class:`~pitchroll.pavement.influence.InfluenceTable`); the response to a
vehicle is the sum over its tires.

Critical strains (S1)
    Fatigue: the largest horizontal principal strain at the bottom of the asphalt (z = h_1,
    the point on the interface belonging to the asphalt),

        eps_t = (e_xx + e_yy) / 2 + sqrt(((e_xx - e_yy) / 2)^2 + e_xy^2),

    the tensor sum of every tire's (e_rr, e_tt) turned to the road's axes: a tire at
    horizontal offset (d_x, d_y) = r (cos th, sin th) from the point adds
    e_xx = e_rr cos^2 th + e_tt sin^2 th, e_yy = e_rr sin^2 th + e_tt cos^2 th,
    e_xy = (e_rr - e_tt) sin th cos th.
    Rutting: the vertical compressive strain on top of the subgrade, eps_c = -e_zz (the point
    :data:`~pitchroll.pavement.influence.SUBGRADE_OFFSET_M` below the interface, in the
    subgrade). Tension positive inside;
    eps_t and eps_c are clipped at 0: compression at the bottom of the asphalt and extension
    of the subgrade do no damage under the transfer functions.
A passage over a point (S2)
    When a vehicle's first contact is u past road position x, wheel w (a_w behind it) is at
    x + u - a_w and carries the load it applies there, P_w(x + u - a_w) of the loads on the
    road ((F1), :mod:`pitchroll.pavement.fleet.loads`). The strain at x is

        eps(x, u) = sum over tires i of G(a_w - u, y_point - y_i; share_i P_w(x + u - a_w))

    with G the influence table. As u runs from -R (no tire within the influence radius R) to
    a_max + R, eps(x, u) is the strain history of x for that passage, every tire at its own
    dynamic load while it is near x: tandem and tridem axles interact where their influences
    overlap.
Turning points (S3)
    A history's cycles (rainflow, :mod:`pitchroll.pavement.cycles`) depend only on its turning
    points. They are found once per vehicle type, payload and point on the static history
    (every wheel at its static load, sampled every :data:`HISTORY_STEP_M`): zero at both ends,
    a peak under each axle, a valley between. At each road position the dynamic history is
    evaluated at those instants, each interior one refined by a parabola through three
    samples h apart (h from the static peak's width), so a peak that the dynamic loads move
    by less than h is found to fourth order. A turning point the dynamic loads would create
    where the static history has none is not seen.

Terms (S4)
    A term is one wheel's tires at one instant: their strain components as a function of the
    wheel's load. With a fixed radius it is linear, c P; with a radius following the load it
    is smooth in P and is fitted, from the influence table on Chebyshev nodes, by a
    polynomial over the range of loads the wheel carries in the passages that share the plan
    (every speed of one vehicle type and payload), its degree the lowest of
    :data:`FIT_DEGREES` that meets :data:`FIT_TOLERANCE`.

The sums run in a compiled kernel (numba) over road positions; load histories are read
between samples by linear interpolation, wrapping on a loop and held at the ends of a
``lead-in`` window.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from pitchroll.base.caches import compiled_cache_for
from pitchroll.pavement.contacts import PassageTires, Tire
from pitchroll.pavement.influence import InfluenceTable

compiled_cache_for(__file__)  # numba's cache needs a writable folder (base.caches)

FArray = NDArray[np.float64]

#: The two critical strains of (S1).
KINDS = ("fatigue", "rutting")
#: Sampling of the static history that finds the turning points, (S3) [m].
HISTORY_STEP_M = 0.01
#: Reversals of the static history smaller than this share of its peak are left out [-]: a
#: cycle of 1e-3 of the peak strain does less than 1e-9 of its damage (exponent >= 3.3).
TURNING_TOLERANCE = 1e-3
#: Bounds of the refinement step h of (S3) [m].
REFINE_STEP_M = (0.01, 0.1)
#: Each term's strains are a polynomial in its wheel's load over the loads it carries (S4):
#: the lowest degree from these whose error is below :data:`FIT_TOLERANCE` of the history's
#: peak at every term [-].
FIT_DEGREES = (2, 4, 6, 8, 10, 12)
FIT_TOLERANCE = 1e-6

# ------------------------------------------------------------------ one passage over a point
@dataclass(frozen=True)
class HistoryPlan:
    """Where one vehicle type's history at one point is evaluated, (S3).

    Attributes
    ----------
    kind : str
        ``fatigue`` or ``rutting``.
    instants_m : ndarray, shape (n_raw,)
        u of every evaluation [m].
    points : ndarray of int, shape (n_seq, 3)
        Per turning point, its three instants (minus, centre, plus); -1: the point is a zero
        end (nothing evaluated); all three equal: not refined.
    signs : ndarray, shape (n_seq,)
        +1 at a peak, -1 at a valley.
    term_instant, term_wheel : ndarray of int, shape (n_terms,)
        Each term's instant and wheel (load row).
    term_shift_m : ndarray, shape (n_terms,)
        u - a_w of each term [m]: the wheel's load is read at x + shift.
    term_poly : ndarray, shape (n_terms, n_comp, degree + 1)
        Each term's strain components (fatigue: e_xx, e_yy, e_xy; rutting: e_zz) as
        polynomials in s = (P - centre) x scale, highest power first, (S4).
    term_centre_N, term_scale_per_N : ndarray, shape (n_terms,)
        The centre [N] and scale [1/N] of each term's load variable (0 and 1 when linear).
    linear : bool
        Every term is c P (a fixed contact radius).
    load_range_N : ndarray, shape (n_wheels, 2)
        The loads each wheel's polynomials span [N].
    static_peak : float
        Largest value of the static history [-].
    """

    kind: str
    instants_m: FArray
    points: NDArray[np.int64]
    signs: FArray
    term_instant: NDArray[np.int64]
    term_wheel: NDArray[np.int64]
    term_shift_m: FArray
    term_poly: FArray
    term_centre_N: FArray
    term_scale_per_N: FArray
    linear: bool
    load_range_N: FArray
    static_peak: float


def _components(table: InfluenceTable, tires: Sequence[tuple[Tire, float]], kind: str,
                u: FArray, wheel_loads_N: FArray) -> FArray:
    """Strain components of `kind` at instants `u` (n,), every listed tire with its wheel's
    load from `wheel_loads_N` (n_wheels, n) (broadcast), summed: shape (n_comp, n)."""
    n_comp = 3 if kind == "fatigue" else 1
    out = np.zeros((n_comp, u.size))
    for tire, dy in tires:
        dx = tire.offset_m - u
        r = np.hypot(dx, dy)
        e = table.strains(r, tire.share * wheel_loads_N[tire.wheel])
        if kind == "rutting":
            out[0] += e[2]
            continue
        with np.errstate(invalid="ignore", divide="ignore"):
            c = np.where(r > 0, dx / r, 1.0)
            s = np.where(r > 0, dy / r, 0.0)
        out[0] += e[0] * c * c + e[1] * s * s
        out[1] += e[0] * s * s + e[1] * c * c
        out[2] += (e[0] - e[1]) * c * s
    return out


def critical_strain(components: FArray, kind: str) -> FArray:
    """(S1): eps_t from (e_xx, e_yy, e_xy) or eps_c from e_zz, clipped at 0 [-].

    Examples
    --------
    The larger principal strain of the plane: for pure shear e_xy it is e_xy itself; a
    compressed subgrade gives its compression, a stretched one nothing:

    >>> critical_strain(np.array([[0.0], [0.0], [1e-4]]), "fatigue").tolist()
    [0.0001]
    >>> critical_strain(np.array([[-2e-4, 1e-4]]), "rutting").tolist()
    [0.0002, 0.0]
    """
    if kind == "fatigue":
        xx, yy, xy = components
        value = 0.5 * (xx + yy) + np.sqrt(0.25 * (xx - yy) ** 2 + xy * xy)
    else:
        value = -components[0]
    return np.asarray(np.maximum(value, 0.0), dtype=float)


def turning_points(history: FArray, tolerance: float) -> list[tuple[int, int, int]]:
    """Peaks and valleys of a sampled history; reversals of `tolerance` or less are ignored.

    Returns
    -------
    list of (first, last, sign)
        Each turning point's plateau (first and last sample holding its value) and +1 for a
        peak, -1 for a valley; the ends of the history are not listed.

    Examples
    --------
    A tandem's two peaks (the second a plateau of two samples) and the valley between;
    a ripple within the tolerance is no reversal:

    >>> turning_points(np.array([0.0, 1.0, 0.5, 2.0, 2.0, 0.0]), 1e-3)
    [(1, 1, 1), (2, 2, -1), (3, 4, 1)]
    >>> turning_points(np.array([0.0, 1.0, 0.9995, 1.2, 0.0]), 1e-3)
    [(3, 3, 1)]
    """
    h = np.asarray(history, dtype=float)
    out: list[tuple[int, int, int]] = []
    direction = 0  # +1 rising toward a peak, -1 falling toward a valley, 0 not yet moved
    extreme = h[0]
    first = last = 0
    for i in range(1, h.size):
        v = float(h[i])
        if direction == 0:
            if abs(v - h[0]) > tolerance:
                direction = 1 if v > h[0] else -1
                extreme, first, last = v, i, i
        elif (v - extreme) * direction > 0:
            extreme, first, last = v, i, i
        elif v == extreme:
            last = i
        elif (extreme - v) * direction > tolerance:
            out.append((first, last, direction))
            direction = -direction
            extreme, first, last = v, i, i
    return out


def history_plan(tires: PassageTires, path: int, delta_m: float, kind: str,
                 table_of: Callable[[Tire], InfluenceTable], static_load_N: FArray,
                 load_range_N: FArray | None = None) -> HistoryPlan | None:
    """The turning instants of one vehicle type's history at one point, and the terms of
    (S2) that evaluate them, (S3); None when none of its tires loads the point.

    Parameters
    ----------
    tires : PassageTires
    path : int
        The wheel path.
    delta_m : float
        The point, outward of the path's centre line [m].
    kind : {"fatigue", "rutting"}
    table_of : callable
        The influence table of each tire.
    static_load_N : ndarray, shape (n_wheels,)
        Each wheel's static load [N].
    load_range_N : ndarray, shape (n_wheels, 2), optional
        The least and largest load each wheel carries in the passages the plan serves [N]
        (the polynomials of (S4) span it; default 0 to twice the static load).
    """
    on_path = tires.on_path(path, delta_m)
    if not on_path:
        return None
    reach = max(table_of(t).cutoff_m for t, _ in on_path)
    a_max = max(t.offset_m for t, _ in on_path)
    u = np.arange(-reach, a_max + reach + HISTORY_STEP_M, HISTORY_STEP_M)
    static = np.broadcast_to(np.asarray(static_load_N, dtype=float)[:, None],
                             (len(static_load_N), u.size))
    by_table: dict[int, list[tuple[Tire, float]]] = {}
    tables: dict[int, InfluenceTable] = {}
    for t, dy in on_path:
        tab = table_of(t)
        tables[id(tab)] = tab
        by_table.setdefault(id(tab), []).append((t, dy))
    comps = sum(_components(tables[k], group, kind, u, static) for k, group in by_table.items())
    history = critical_strain(np.asarray(comps), kind)
    peak = float(history.max())
    if peak <= 0:
        return None
    tps = turning_points(history, TURNING_TOLERANCE * peak)
    instants: list[float] = []
    points: list[list[int]] = [[-1, -1, -1]]  # the zero at the start
    signs: list[float] = [-1.0]
    for first, last, sign in tps:
        i = (first + last) // 2
        value = history[i]
        if value <= TURNING_TOLERANCE * peak or first != last or not 0 < i < u.size - 1:
            instants.append(float(u[i]))
            points.append([len(instants) - 1] * 3)
        else:
            curvature = (history[i - 1] - 2.0 * value + history[i + 1]) / HISTORY_STEP_M**2
            width = math.sqrt(value / abs(curvature)) if curvature != 0 else REFINE_STEP_M[1]
            h = min(max(0.5 * width, REFINE_STEP_M[0]), REFINE_STEP_M[1])
            instants += [float(u[i] - h), float(u[i]), float(u[i] + h)]
            points.append([len(instants) - 3, len(instants) - 2, len(instants) - 1])
        signs.append(float(sign))
    points.append([-1, -1, -1])  # the zero at the end
    signs.append(-1.0)
    inst = np.asarray(instants, dtype=float)
    linear = all(tables[k].linear for k in tables)
    statics = np.asarray(static_load_N, dtype=float)
    if load_range_N is None:
        span = np.column_stack([np.zeros_like(statics), 2.0 * statics])
    else:
        span = np.array(load_range_N, dtype=float, copy=True)
        span[:, 0] = np.minimum(np.maximum(span[:, 0], 0.0), statics)
        span[:, 1] = np.maximum(span[:, 1], statics)
    narrow = span[:, 1] - span[:, 0] < 1e-3 * np.maximum(statics, 1.0)
    span[narrow, 0] = np.maximum(0.0, statics[narrow] * 0.999 - 1.0)
    span[narrow, 1] = statics[narrow] * 1.001 + 1.0
    n_comp = 3 if kind == "fatigue" else 1
    t_inst: list[int] = []
    t_wheel: list[int] = []
    t_shift: list[float] = []
    t_grid: list[FArray] = []
    n_nodes = 2 if linear else 2 * FIT_DEGREES[-1] + 1
    cheb = np.cos(np.pi * (np.arange(n_nodes) + 0.5) / n_nodes)[::-1]  # in (-1, 1)
    for w in sorted({t.wheel for t, _ in on_path}):
        lo, hi = span[w]
        loads = np.array([0.0, 1.0]) if linear else 0.5 * (lo + hi) + 0.5 * (hi - lo) * cheb
        grid = np.zeros((n_comp, inst.size, loads.size))
        near = np.zeros(inst.size, dtype=bool)
        offset = 0.0
        for t, dy in on_path:
            if t.wheel != w:
                continue
            offset = t.offset_m
            dx = (t.offset_m - inst)[:, None]
            r = np.hypot(dx, dy)
            near |= r[:, 0] < table_of(t).cutoff_m
            e = table_of(t).strains(r, t.share * loads[None, :])
            if kind == "rutting":
                grid[0] += e[2]
                continue
            with np.errstate(invalid="ignore", divide="ignore"):
                c = np.where(r > 0, dx / r, 1.0)
                s_ = np.where(r > 0, dy / r, 0.0)
            grid[0] += e[0] * c * c + e[1] * s_ * s_
            grid[1] += e[0] * s_ * s_ + e[1] * c * c
            grid[2] += (e[0] - e[1]) * c * s_
        for k in np.flatnonzero(near):
            t_inst.append(int(k))
            t_wheel.append(w)
            t_shift.append(float(inst[k] - offset))
            t_grid.append(grid[:, k, :])
    grids = np.asarray(t_grid, dtype=float).reshape(len(t_grid), n_comp, n_nodes)
    wheels = np.asarray(t_wheel, dtype=np.int64)
    if linear:
        poly = np.zeros((len(t_grid), n_comp, 2))
        poly[:, :, 0] = grids[:, :, 1]  # c of c P (the table is per newton)
        centre = np.zeros(len(t_grid))
        scale = np.ones(len(t_grid))
    else:
        poly, centre, scale = _fit_terms(grids, cheb, span[wheels], peak)
    return HistoryPlan(
        kind=kind, instants_m=inst, points=np.asarray(points, dtype=np.int64),
        signs=np.asarray(signs, dtype=float),
        term_instant=np.asarray(t_inst, dtype=np.int64), term_wheel=wheels,
        term_shift_m=np.asarray(t_shift, dtype=float), term_poly=poly,
        term_centre_N=centre, term_scale_per_N=scale, linear=linear, load_range_N=span,
        static_peak=peak)


def _fit_terms(grids: FArray, nodes: FArray, spans: FArray, peak: float
               ) -> tuple[FArray, FArray, FArray]:
    """(S4): least-squares polynomials in s in [-1, 1] through every term's strains at the
    Chebyshev `nodes`, the lowest degree of :data:`FIT_DEGREES` within
    :data:`FIT_TOLERANCE` x `peak` at every node; returned highest power first, with each
    term's centre [N] and scale [1/N]."""
    n_terms, n_comp, n_nodes = grids.shape
    centre = 0.5 * (spans[:, 0] + spans[:, 1])
    scale = 2.0 / (spans[:, 1] - spans[:, 0])
    values = grids.reshape(n_terms * n_comp, n_nodes).T
    for degree in FIT_DEGREES:
        cheb = np.polynomial.chebyshev.chebfit(nodes, values, degree)
        if np.max(np.abs(np.polynomial.chebyshev.chebval(nodes, cheb) - values.T),
                  initial=0.0) <= FIT_TOLERANCE * peak:
            break
    n = cheb.shape[0]
    convert = np.zeros((n, n))  # column i: T_i in powers of s
    for i in range(n):
        row = np.polynomial.chebyshev.cheb2poly(np.eye(n)[i])
        convert[:row.size, i] = row
    power = (convert @ cheb).T.reshape(n_terms, n_comp, n)
    return np.ascontiguousarray(power[:, :, ::-1]), centre, scale


#: Road positions one kernel thread takes at a time [-].
_BLOCK = 128


@njit(cache=True)
def _refined(minus: float, centre: float, plus: float, sign: float) -> float:  # pragma: no cover
    gm, g0, gp = sign * minus, sign * centre, sign * plus
    best = max(gm, g0, gp)
    curvature = gm - 2.0 * g0 + gp
    if curvature < 0.0 and abs(gm - gp) <= -2.0 * curvature:
        vertex = g0 - (gp - gm) ** 2 / (8.0 * curvature)
        if vertex > best:
            best = vertex
    return sign * best


def _kernel_py(loads: FArray, base: int, n_x: int, t_col: NDArray[np.int64], t_frac: FArray,
               t_wheel: NDArray[np.int64], t_inst: NDArray[np.int64], poly: FArray,
               centre: FArray, scale: FArray, n_inst: int, fatigue: bool,
               points: NDArray[np.int64], signs: FArray) -> FArray:  # pragma: no cover
    n_terms = t_inst.shape[0]
    n_comp = poly.shape[1]
    n_coef = poly.shape[2]
    n_seq = points.shape[0]
    out = np.zeros((n_x, n_seq))
    n_blocks = (n_x + _BLOCK - 1) // _BLOCK
    for b in prange(n_blocks):
        i0 = b * _BLOCK
        nb = min(_BLOCK, n_x - i0)
        acc = np.zeros((n_inst, 3, _BLOCK))
        xs = np.empty(_BLOCK)
        ys = np.empty(_BLOCK)
        for m in range(n_terms):
            j = base + i0 + t_col[m]
            t = t_frac[m]
            row = loads[t_wheel[m]]
            c_m = centre[m]
            s_m = scale[m]
            for ii in range(nb):
                v = row[j + ii] + (row[j + ii + 1] - row[j + ii]) * t
                xs[ii] = (max(v, 0.0) - c_m) * s_m
            a = acc[t_inst[m]]
            for c in range(n_comp):
                pc = poly[m, c]
                ac = a[c]
                first = pc[0]
                for ii in range(nb):
                    ys[ii] = first
                for d in range(1, n_coef):
                    coef = pc[d]
                    for ii in range(nb):
                        ys[ii] = ys[ii] * xs[ii] + coef
                for ii in range(nb):
                    ac[ii] += ys[ii]
        e = np.empty((n_inst, _BLOCK))
        for k in range(n_inst):
            for ii in range(nb):
                if fatigue:
                    xx = acc[k, 0, ii]
                    yy = acc[k, 1, ii]
                    xy = acc[k, 2, ii]
                    v = 0.5 * (xx + yy) + math.sqrt(0.25 * (xx - yy) ** 2 + xy * xy)
                else:
                    v = -acc[k, 0, ii]
                e[k, ii] = v if v > 0.0 else 0.0
        for q in range(n_seq):
            a_ = points[q, 0]
            if a_ < 0:
                continue
            c0 = points[q, 1]
            c1 = points[q, 2]
            for ii in range(nb):
                if a_ == c0:
                    out[i0 + ii, q] = e[c0, ii]
                else:
                    out[i0 + ii, q] = _refined(e[a_, ii], e[c0, ii], e[c1, ii], signs[q])
    return out


#: Fewer road positions than this run on one thread [-].
PARALLEL_POSITIONS = 4096
_KERNEL_SERIAL = njit(cache=True)(_kernel_py)
_KERNEL_PARALLEL = njit(parallel=True, cache=True)(_kernel_py)


def refine(minus: FArray, centre: FArray, plus: FArray, sign: float) -> FArray:
    """The extremum (peak for `sign` +1, valley for -1) of the parabola through three samples
    h apart when it lies between them, else the most extreme sample, (S3).

    Examples
    --------
    Samples of the parabola 1 - (x - 0.25)^2 at x = -1, 0, 1 give its vertex, 1:

    >>> f = lambda x: 1 - (x - 0.25) ** 2
    >>> refine(f(-1.0), f(0.0), f(1.0), 1.0).tolist()
    1.0
    """
    m, c, p = np.broadcast_arrays(np.asarray(minus, float), np.asarray(centre, float),
                                  np.asarray(plus, float))
    return np.asarray([_refined(a, b, d, float(sign)) for a, b, d in
                       zip(m.ravel(), c.ravel(), p.ravel(), strict=True)],
                      dtype=float).reshape(m.shape)


def sequences(plan: HistoryPlan, loads_N: FArray, start: int, n_x: int, dx_m: float,
              periodic: bool) -> FArray:
    """The turning-point values of the history at `n_x` road positions, (S2)-(S3).

    Parameters
    ----------
    plan : HistoryPlan
    loads_N : ndarray, shape (n_wheels, n_lattice)
        Every wheel's load on the road, P_w [N] (a passage's
        :attr:`~pitchroll.pavement.fleet.loads.WheelLoads.load_N`, or one column of static
        loads).
    start : int
        Column of `loads_N` of the first road position.
    n_x : int
        Road positions [-].
    dx_m : float
        The lattice's spacing [m].
    periodic : bool
        The lattice wraps (a loop); else reads beyond its ends hold the end values.

    Returns
    -------
    ndarray, shape (n_x, n_seq)
        The clipped critical strain [-] at each turning point, zeros at both ends.
    """
    loads = np.asarray(loads_N, dtype=float)
    n_total = loads.shape[1]
    if plan.term_instant.size == 0:
        return np.zeros((n_x, plan.points.shape[0]))
    position = start + plan.term_shift_m / dx_m
    col = np.floor(position).astype(np.int64)
    frac = position - col
    lo = int(min(0, col.min()))
    hi = int(max(n_total, col.max() + n_x + 2))
    index = np.arange(lo, hi)
    index = index % n_total if periodic else np.clip(index, 0, n_total - 1)
    padded = np.ascontiguousarray(loads[:, index])
    kernel = _KERNEL_PARALLEL if n_x >= PARALLEL_POSITIONS else _KERNEL_SERIAL
    return np.asarray(kernel(
        padded, -lo, int(n_x), col, frac, plan.term_wheel, plan.term_instant,
        np.ascontiguousarray(plan.term_poly), plan.term_centre_N, plan.term_scale_per_N,
        int(plan.instants_m.size), plan.kind == "fatigue", plan.points, plan.signs),
        dtype=float)
