"""The band a result covers, and when a profile is too coarse for the speed.

A profile sampled every dx holds wavelengths down to 2 dx; at speed v it excites
the vehicle up to ``f_max = v / (2 dx)`` [Hz]. The dynamic tire force of a heavy
vehicle is dominated by body bounce/pitch (1-4 Hz) and wheel hop (8-15 Hz). When
f_max lies below 1.5 times the highest natural frequency of the vehicle (its
wheel hop, :func:`wheel_hop_hz`), the file lacks the excitation of the wheel-hop
band, and DLC and std(dF/dt) come out low. The shortfall is excused when the
tire would not feel those waves anyway: when 2 dx is no longer than the tire
footprint (:mod:`pitchroll.vehicles.tire`), the missing wavelengths are shorter than the
footprint, which bridges them. :func:`is_band_limited` states the rule; every
command warns through :func:`pitchroll.base.warn.emit` when it holds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

#: f_max must reach this multiple of the wheel-hop frequency [-].
WHEEL_HOP_MARGIN = 1.5


def wheel_hop_hz(mass: ArrayLike, stiffness: ArrayLike) -> float:
    """Highest undamped natural frequency of ``M q'' + K q = 0`` [Hz].

    Parameters
    ----------
    mass, stiffness : array_like, shape (n, n)
        Mass [kg or kg m^2] and stiffness [N/m] matrices; a singular M (beta = 0)
        is allowed (its infinite eigenvalues are left out).

    Examples
    --------
    One mass on one spring: sqrt(k / m) / (2 pi); of two uncoupled ones, the faster:

    >>> k = (2 * np.pi * 10.0) ** 2  # 10 Hz per kg
    >>> round(wheel_hop_hz([[1.0]], [[k]]), 9)
    10.0
    >>> round(wheel_hop_hz(np.eye(2), np.diag([k, 4 * k])), 9)
    20.0
    """
    m = np.asarray(mass, dtype=float)
    k = np.asarray(stiffness, dtype=float)
    return float(wheel_hops_hz(m[None], k[None])[0])


def wheel_hops_hz(masses: ArrayLike, stiffnesses: ArrayLike) -> np.ndarray:
    """:func:`wheel_hop_hz` of each of a stack of systems, in one batched solve.

    Parameters
    ----------
    masses, stiffnesses : array_like, shape (s, n, n)
        Mass and stiffness matrices of s systems.

    Returns
    -------
    ndarray, shape (s,)
        Highest undamped natural frequency of each [Hz] (NaN where none is positive).

    Examples
    --------
    Two masses on springs, each a system of its own, against their closed forms:

    >>> k = (2 * np.pi * 10.0) ** 2
    >>> hops = wheel_hops_hz([[[1.0]], [[4.0]]], [[[k]], [[k]]])
    >>> [round(float(h), 9) for h in hops]
    [10.0, 5.0]
    """
    m = np.asarray(masses, dtype=float)
    k = np.asarray(stiffnesses, dtype=float)
    out = np.full(m.shape[0], np.nan)
    fine = np.linalg.cond(k) <= 1e12  # K invertible: mu of M v = mu K v, numpy alone
    if np.any(fine):
        mu = np.linalg.eigvals(np.linalg.solve(k[fine], m[fine]))
        size = np.maximum(np.abs(mu).max(axis=-1, keepdims=True), np.finfo(float).tiny)
        keep = np.abs(mu) > 1e-12 * size  # a singular M: mu = 0, lambda infinite, left out
        lam = np.where(keep, 1.0 / np.where(keep, mu, 1.0), np.nan).real
        lam = np.where(lam > 0, lam, np.nan)
        valid = np.any(np.isfinite(lam), axis=-1)
        highest = np.full(lam.shape[0], np.nan)
        highest[valid] = np.nanmax(lam[valid], axis=-1)
        out[fine] = np.sqrt(highest) / (2.0 * np.pi)
    for i in np.flatnonzero(~fine):  # a singular K: scipy's QZ, one by one
        lam = _generalized_eigenvalues(k[i], m[i])
        lam = lam[np.isfinite(lam)].real
        lam = lam[lam > 0]
        if lam.size:
            out[i] = np.sqrt(lam.max()) / (2.0 * np.pi)
    return out


def _generalized_eigenvalues(k: np.ndarray, m: np.ndarray) -> np.ndarray:
    """The eigenvalues lambda of ``K v = lambda M v`` of a singular K, by scipy's QZ (an
    invertible K is :func:`wheel_hops_hz`'s batched solve with numpy alone: a sweep asks
    this for every parameter set, and scipy.linalg's import costs more than the sweep,
    issue 21)."""
    from scipy.linalg import eigvals

    return np.asarray(eigvals(k, m))


def is_band_limited(
    bandwidth_hz: float, wheel_hop: float, dx_m: float, footprint_m: float
) -> bool:
    """True when the profile is too coarse for the speed (module docstring).

    Parameters
    ----------
    bandwidth_hz : float
        v / (2 dx) [Hz].
    wheel_hop : float
        Highest natural frequency of the vehicle [Hz].
    dx_m : float
        Sample spacing [m].
    footprint_m : float
        Shortest footprint of the vehicle's tires [m].
    """
    if not (math.isfinite(bandwidth_hz) and math.isfinite(wheel_hop) and math.isfinite(dx_m)):
        return False
    return bandwidth_hz < WHEEL_HOP_MARGIN * wheel_hop and 2.0 * dx_m > footprint_m


def sweep_message(source: str, dx_m: float, speed_m_s: float, bandwidth_hz: float,
                  wheel_hops: Sequence[float], n_points: int) -> str:
    """The one line for the band-limited points of a sweep at one speed on one profile: the
    points' wheel hops (they move with the swept values) as a range, how many of the
    `n_points` are band-limited.

    Examples
    --------
    >>> line = sweep_message("road.csv", 0.25, 20.0, 40.0, [30.0, 35.0], 4)
    >>> line.split(", below ")[1].split(":")[0]
    '1.5 x the wheel hop (30-35 Hz) at 2 of 4 sweep points'
    """
    lo, hi = min(wheel_hops), max(wheel_hops)
    hop = f"{lo:.3g} Hz" if f"{lo:.3g}" == f"{hi:.3g}" else f"{lo:.3g}-{hi:.3g} Hz"
    return (
        f"{source}: dx = {dx_m:g} m at {speed_m_s * 3.6:.4g} km/h excites only up to "
        f"{bandwidth_hz:.3g} Hz, below {WHEEL_HOP_MARGIN:g} x the wheel hop ({hop}) at "
        f"{len(wheel_hops)} of {n_points} sweep points: DLC and std(dF/dt) are underestimated "
        "there (use a finer profile)"
    )


def message(source: str, dx_m: float, speed_m_s: float, bandwidth_hz: float,
            wheel_hop: float) -> str:
    """The one-line warning for a band-limited result."""
    return (
        f"{source}: dx = {dx_m:g} m at {speed_m_s * 3.6:.4g} km/h excites only up to "
        f"{bandwidth_hz:.3g} Hz, below {WHEEL_HOP_MARGIN:g} x the wheel hop "
        f"({wheel_hop:.3g} Hz): DLC and std(dF/dt) are underestimated (use a finer profile)"
    )
