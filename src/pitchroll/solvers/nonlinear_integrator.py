"""The nonlinear solver's integrator: each contact's road on the integrator's sub-grid and
the compiled RK4 loop with the no-tension contact law (Eq N1 of
:mod:`pitchroll.solvers.nonlinear_system`).

Road input. The tracks are one period of a periodic road (``periodic`` and ``closed``
boundaries; for ``lead-in`` the track extended by the spectral solver's smooth return and
flat pad, :func:`pitchroll.road.boundary.extend`). Each contact's input is built in the
wavenumber domain exactly as :mod:`pitchroll.solvers.spectral` builds it: the track's spectrum
(Nyquist component removed), times ``exp(-i kappa d_j)`` for a contact d_j behind the
first (the bicycle model's rear), times the footprint's ``sinc(kappa L_j / 2)``
(:func:`pitchroll.vehicles.tire.footprint_factor`; the same operation as
:func:`pitchroll.vehicles.tire.filter_tracks`, checked in the tests). Between samples the road is
the band-limited (trigonometric) interpolant the spectral solver implies, evaluated on
the integrator's sub-grid by zero-padding the spectrum; z' and z'' are exact derivatives
of that interpolant. No spline or hold departs from the linear solvers' road.

Integration. Classical fourth-order Runge-Kutta with a fixed step h / S (h = dx / v, S
substeps per sample) on the first-order form of (N1), compiled with numba
(``@njit(cache=True)``), one call per pass over the road (no Python loop over time
steps). Why RK4: the contact law is continuous but has a kink, so implicit schemes would
need a nonlinear (piecewise-linear) solve per step for no gain in order; the system is
not stiff (the largest eigenvalue ``|lambda|`` of the model with its tires on is 77 1/s for
the seed truck, its wheel hop), so an explicit scheme is stable at the steps accuracy
asks for anyway. S is the least integer with ``|lambda|_max h / S <= SUBSTEP_THETA``
(:data:`SUBSTEP_THETA`): RK4's relative error per cycle of a mode is about (``|lambda|``
h)^4 / 120, below 1e-6 there. RK4 needs the road at the step's start, middle and end:
the sub-grid holds 2 S points per sample. Lift-off and touch-down put a kink into the
force (F is continuous, dF/dt jumps), across which RK4 would fall to about second order;
so a step in which a tire's would-be force changes sign is redone as two RK4 steps that
meet where it crosses zero (linearly interpolated between the step's ends), the road
inside the step taken from the quintic Hermite through its values and slopes at the
step's start, middle and end. Measured against scipy's DOP853 at rtol 1e-10 with the
wheels leaving the road, the worst total-force error at 2 steps per sample is 5e-5 of
the static load (1e-3 without the splitting) and falls about 8-fold per halving of the
step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from pitchroll.base.caches import compiled_cache_for
from pitchroll.solvers.band_limited import contact_spectra
from pitchroll.solvers.nonlinear_system import ContactSystem

compiled_cache_for(__file__)  # numba's cache needs a writable folder (base.caches)

FArray = NDArray[np.float64]

#: Largest |lambda| h_sub of the model with its tires on (sets the substeps per sample) [-].
SUBSTEP_THETA = 0.1


def substeps_for(system: ContactSystem, dx_m: float, speed_m_s: float) -> int:
    """Least S with ``|lambda|_max (dx / v) / S <= SUBSTEP_THETA`` (module docstring)."""
    lam_max = system.stiffest_eigenvalue()
    return max(1, math.ceil(lam_max * dx_m / speed_m_s / SUBSTEP_THETA - 1e-12))



# ---------------------------------------------------------------------------- compiled loop
@njit(cache=True)
def _hermite(zg, dg, h, t, out, dout):
    """The quintic through the road's values zg[k] and slopes dg[k] at k h / 2 (k = 0, 1, 2),
    and its slope, evaluated at t (Newton form on the doubled nodes 0, 0, h/2, h/2, h, h),
    per contact."""
    nodes = np.array([0.0, 0.0, 0.5 * h, 0.5 * h, h, h])
    c = np.empty(6)
    for j in range(zg.shape[1]):
        for k in range(3):
            c[2 * k] = zg[k, j]
            c[2 * k + 1] = zg[k, j]
        slope = (dg[0, j], dg[1, j], dg[2, j])
        for order in range(1, 6):
            for i in range(5, order - 1, -1):
                span = nodes[i] - nodes[i - order]
                if span == 0.0:
                    c[i] = slope[i // 2]
                else:
                    c[i] = (c[i] - c[i - 1]) / span
        value = c[5]
        deriv = 0.0
        for i in range(4, -1, -1):
            deriv = deriv * (t - nodes[i]) + value
            value = value * (t - nodes[i]) + c[i]
        out[j] = value
        dout[j] = deriv


def _drive(q, v, AK, AC, P, G, kt, ct, W, z, zd, zdd, start, n_run, n_skip, substeps,
           h_sub, force, rate, q_out, v_out, split):
    """:func:`_drive_elements` for linear suspensions (no suspension element)."""
    n = q.size
    none = np.zeros(0)
    _drive_elements(q, v, AK, AC, P, G, kt, ct, W, z, zd, zdd, start, n_run, n_skip,
                    substeps, h_sub, force, rate, q_out, v_out, split, np.zeros((0, n)),
                    np.zeros((n, 0)), none, none, none, none, 1.0, none, none, none.copy(),
                    np.zeros((0, 0)))


@njit(cache=True)
def _drive_elements(q, v, AK, AC, P, G, kt, ct, W, z, zd, zdd, start, n_run, n_skip,
                    substeps, h_sub, force, rate, q_out, v_out, split, H, PH, fc, beta,
                    klin, ha, na, kb, clr, sf, s_out):
    """Drive `n_run` samples from sample `start` (wrapping around the period), RK4 with
    `substeps` steps per sample; record total force and rate (and states when q_out has
    columns) at every sample from the `n_skip`-th on. q and v are updated in place.
    With `split`, a step in which a tire leaves or touches the road is redone as two
    steps meeting where its would-be force crosses zero (module docstring).

    Suspension elements (:mod:`pitchroll.vehicles.suspension`, Eqs S1-S4), one per row of
    H (deflection d = H q, compression positive; PH = M^-1 H^T): Fancher's leaf friction
    (limit fc [N], build-up deflection beta [m]; its force sf integrated with q and v,
    recorded in s_out when that has columns), the polytropic air spring's excess over its
    linear stiffness klin [N/m] (gas height ha [m], exponent na; ha = 0: none) and the bump
    stop kb [N/m] beyond clr [m]."""
    n = q.size
    ne = fc.size
    fe = np.empty(ne)  # element forces (compression positive)
    sf0 = np.empty(ne)
    sfs = np.empty(ne)
    dsf = np.empty((4, ne))  # stage rates of the friction forces
    dsf0 = np.empty(ne)
    record_friction = s_out.shape[1] > 0
    nc = W.size
    n_fine = z.shape[1]
    n_period = zdd.shape[1]
    per_sample = 2 * substeps
    record_states = q_out.shape[1] > 0
    f = np.empty(nc)  # total tire forces at (q, v)
    x = np.empty(nc)  # would-be tire forces at (q, v)
    acc = np.empty(n)  # accelerations at (q, v)
    x0 = np.empty(nc)
    acc0 = np.empty(n)
    q0 = np.empty(n)
    v0 = np.empty(n)
    qs = np.empty(n)
    vs = np.empty(n)
    fs = np.empty(nc)
    xs = np.empty(nc)
    kv = np.empty((4, n))  # stage velocities
    ka = np.empty((4, n))  # stage accelerations
    grid = np.empty((3, nc))  # the road at the step's start, middle and end (sub-grid)
    dgrid = np.empty((3, nc))
    road = np.empty((3, nc))  # the road at a piece's start, middle and end
    droad = np.empty((3, nc))
    z_start = np.empty(nc)
    zd_start = np.empty(nc)
    za = np.empty(nc)
    zda = np.empty(nc)
    zb = np.empty(nc)
    zdb = np.empty(nc)
    zc = np.empty(nc)
    zdc = np.empty(nc)

    def elements(qq, vv, ss, ds_out):
        # Eqs S1-S4: each element's force on the structure and its friction force's rate
        for e in range(ne):
            d = 0.0
            dd = 0.0
            for i in range(n):
                d += H[e, i] * qq[i]
                dd += H[e, i] * vv[i]
            total = ss[e]
            if beta[e] > 0.0:
                ds_out[e] = (fc[e] * dd - abs(dd) * ss[e]) / beta[e]
            else:
                ds_out[e] = 0.0
            if ha[e] > 0.0:
                dc = min(d, 0.9 * ha[e])
                total += klin[e] * ha[e] / na * ((ha[e] / (ha[e] - dc)) ** na - 1.0) - klin[e] * d
            if kb[e] > 0.0 and d > clr[e]:
                total += kb[e] * (d - clr[e])
            fe[e] = total

    def evaluate(qq, vv, zz, zzd, f_out, a_out, x_out):
        # Eq N1 with the contact law: would-be and total tire forces, accelerations
        for j in range(nc):
            y = 0.0
            yd = 0.0
            for i in range(n):
                y += G[j, i] * qq[i]
                yd += G[j, i] * vv[i]
            x_out[j] = W[j] + kt[j] * (zz[j] - y) + ct[j] * (zzd[j] - yd)
            f_out[j] = x_out[j] if x_out[j] > 0.0 else 0.0
        for i in range(n):
            s = 0.0
            for k in range(n):
                s -= AK[i, k] * qq[k] + AC[i, k] * vv[k]
            for j in range(nc):
                s += P[i, j] * (f_out[j] - W[j])
            for e in range(ne):
                s -= PH[i, e] * fe[e]
            a_out[i] = s

    def step(dt):
        # one RK4 step of (q, v) over dt, acc holding the start's accelerations, the road
        # in `road`/`droad` at the step's start, middle and end
        for i in range(n):
            kv[0, i] = v[i]
            ka[0, i] = acc[i]
        for stage in range(1, 4):
            c = 0.5 * dt if stage < 3 else dt
            for i in range(n):
                qs[i] = q[i] + c * kv[stage - 1, i]
                vs[i] = v[i] + c * ka[stage - 1, i]
                kv[stage, i] = vs[i]
            for e in range(ne):
                sfs[e] = sf[e] + c * dsf[stage - 1, e]
            elements(qs, vs, sfs, dsf[stage])
            evaluate(qs, vs, road[1 if stage < 3 else 2], droad[1 if stage < 3 else 2],
                     fs, ka[stage], xs)
        sixth = dt / 6.0
        for i in range(n):
            q[i] += sixth * (kv[0, i] + 2.0 * kv[1, i] + 2.0 * kv[2, i] + kv[3, i])
            v[i] += sixth * (ka[0, i] + 2.0 * ka[1, i] + 2.0 * ka[2, i] + ka[3, i])
        for e in range(ne):
            sf[e] += sixth * (dsf[0, e] + 2.0 * dsf[1, e] + 2.0 * dsf[2, e] + dsf[3, e])

    m_first = (start % n_period) * per_sample
    for j in range(nc):
        z_start[j] = z[j, m_first]
        zd_start[j] = zd[j, m_first]
    elements(q, v, sf, dsf[0])
    evaluate(q, v, z_start, zd_start, f, acc, x)
    for r in range(n_run):
        s = (start + r) % n_period
        base = s * per_sample
        for sub in range(substeps):
            m0 = base + 2 * sub
            m1 = m0 + 1
            m2 = m0 + 2
            if m2 >= n_fine:
                m2 -= n_fine
            # (f, acc, x) hold the evaluation at (q, v) and the road at m0
            if sub == 0 and r >= n_skip:
                col = r - n_skip
                for j in range(nc):
                    force[j, col] = f[j]
                    if f[j] > 0.0:
                        yd = 0.0
                        ydd = 0.0
                        for i in range(n):
                            yd += G[j, i] * v[i]
                            ydd += G[j, i] * acc[i]
                        rate[j, col] = kt[j] * (zd[j, m0] - yd) + ct[j] * (zdd[j, s] - ydd)
                    else:
                        rate[j, col] = 0.0
                if record_states:
                    for i in range(n):
                        q_out[i, col] = q[i]
                        v_out[i, col] = v[i]
                if record_friction:
                    for e in range(ne):
                        s_out[e, col] = sf[e]
            for i in range(n):
                q0[i] = q[i]
                v0[i] = v[i]
                acc0[i] = acc[i]
            for e in range(ne):
                sf0[e] = sf[e]
                dsf0[e] = dsf[0, e]
            for j in range(nc):
                x0[j] = x[j]
                grid[0, j] = z[j, m0]
                grid[1, j] = z[j, m1]
                grid[2, j] = z[j, m2]
                dgrid[0, j] = zd[j, m0]
                dgrid[1, j] = zd[j, m1]
                dgrid[2, j] = zd[j, m2]
                for k in range(3):
                    road[k, j] = grid[k, j]
                    droad[k, j] = dgrid[k, j]
            dt = h_sub
            for piece in range(3):
                if piece == 1:
                    # a tire left or touched the road in this step: redo it as two steps
                    # meeting at the crossing (linear in the would-be force)
                    tau = h_sub
                    for j in range(nc):
                        if (x0[j] > 0.0) != (x[j] > 0.0):
                            t = h_sub * x0[j] / (x0[j] - x[j])
                            if t < tau:
                                tau = t
                    if tau >= h_sub:
                        break
                    tau = min(max(tau, 1e-3 * h_sub), (1.0 - 1e-3) * h_sub)
                    _hermite(grid, dgrid, h_sub, 0.5 * tau, za, zda)
                    _hermite(grid, dgrid, h_sub, tau, zb, zdb)
                    _hermite(grid, dgrid, h_sub, 0.5 * (tau + h_sub), zc, zdc)
                    for i in range(n):
                        q[i] = q0[i]
                        v[i] = v0[i]
                        acc[i] = acc0[i]
                    for e in range(ne):
                        sf[e] = sf0[e]
                        dsf[0, e] = dsf0[e]
                    for j in range(nc):
                        road[1, j] = za[j]
                        road[2, j] = zb[j]
                        droad[1, j] = zda[j]
                        droad[2, j] = zdb[j]
                    dt = tau
                elif piece == 2:
                    for j in range(nc):
                        road[0, j] = zb[j]
                        road[1, j] = zc[j]
                        road[2, j] = grid[2, j]
                        droad[0, j] = zdb[j]
                        droad[1, j] = zdc[j]
                        droad[2, j] = dgrid[2, j]
                    elements(q, v, sf, dsf[0])
                    evaluate(q, v, road[0], droad[0], fs, acc, xs)
                    dt = h_sub - dt
                step(dt)
                if piece == 1:
                    continue
                elements(q, v, sf, dsf[0])
                evaluate(q, v, grid[2], dgrid[2], f, acc, x)
                if not split or piece == 2:
                    break


# ---------------------------------------------------------------------------- road input
@dataclass(frozen=True)
class ContactRoad:
    """Each contact's input on the integrator's sub-grid (module docstring, Road input).

    Attributes
    ----------
    z_m, dz_m_per_s : ndarray, shape (n_contacts, n * 2 S)
        Elevation [m] and its time derivative [m/s] at t = (i / (2 S)) dx / v.
    ddz_m_per_s2 : ndarray, shape (n_contacts, n)
        Second time derivative at the samples [m/s^2].
    substeps : int
        S, RK4 steps per sample.
    """

    z_m: FArray
    dz_m_per_s: FArray
    ddz_m_per_s2: FArray
    substeps: int

    @property
    def samples(self) -> FArray:
        """The inputs at the samples, shape (n_contacts, n) [m]."""
        return np.ascontiguousarray(self.z_m[:, :: 2 * self.substeps])


def contact_road(
    tracks_m: ArrayLike,
    dx_m: float,
    speed_m_s: float,
    contact_track: ArrayLike,
    contact_offset_m: ArrayLike,
    footprint_m: ArrayLike,
    substeps: int,
) -> ContactRoad:
    """The inputs of every contact, band-limited, delayed and footprint-filtered.

    Parameters
    ----------
    tracks_m : array_like, shape (n_tracks, n)
        One period of each track [m].
    dx_m : float
        Sample spacing [m].
    speed_m_s : float
        Speed [m/s].
    contact_track : array_like of int, shape (n_contacts,)
        Row of `tracks_m` each contact runs on (0-based).
    contact_offset_m : array_like, shape (n_contacts,)
        Distance of each contact behind the first [m].
    footprint_m : array_like, shape (n_contacts,)
        Tire footprint per contact [m].
    substeps : int
        RK4 steps per sample; the sub-grid has 2 `substeps` points per sample.
    """
    z = np.atleast_2d(np.asarray(tracks_m, dtype=float))
    n = z.shape[1]
    kappa, zc = contact_spectra(z, dx_m, contact_track, contact_offset_m, footprint_m)
    n_contacts = zc.shape[0]
    up = 2 * substeps
    n_fine = n * up
    omega = kappa * speed_m_s
    big = np.zeros((n_contacts, n_fine // 2 + 1), dtype=complex)
    big[:, : kappa.size] = zc * up
    fine = np.fft.irfft(big, n=n_fine, axis=-1)
    big[:, : kappa.size] *= 1j * omega
    dfine = np.fft.irfft(big, n=n_fine, axis=-1)
    ddz = np.fft.irfft(zc * (-(omega**2)), n=n, axis=-1)
    return ContactRoad(
        z_m=fine,
        dz_m_per_s=dfine,
        ddz_m_per_s2=ddz,
        substeps=int(substeps),
    )

