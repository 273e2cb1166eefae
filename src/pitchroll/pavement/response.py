r"""The pavement's response: stresses, strains and displacements under circular wheel loads.

Multilayer linear elastic theory (Burmister 1945), written here on numpy and scipy: layers of
isotropic linear elastic material (:mod:`pitchroll.pavement.structure`), the last a half-space,
bonded or frictionless interfaces, loaded on the surface by circles of uniform vertical
pressure. One load is axisymmetric and solved in the Hankel domain
(:mod:`pitchroll.pavement.burmister`, which states the equations and their sources); several
loads are superposed, each load's (r, theta, z) field turned into (x, y, z) about its centre.

**Conventions** (here, in ``docs/pavement-response.md`` and in every output):

* SI units: m, Pa, strain [-].
* x, y horizontal on the surface, **z downward** (depth, z = 0 the surface, z >= 0).
* **Tension positive** for stresses and strains: a wheel's pressure gives sigma_zz = -q under
  its centre, the horizontal strain at the bottom of an asphalt layer is positive (tensile),
  the vertical strain on top of the subgrade negative (compressive).
* Displacements along +x, +y, +z: **u_z positive downward** (a deflection is positive).
* Shear strains are **tensor** components, eps_xz = sigma_xz / (2 G) (half the engineering
  shear strain gamma_xz).
* A point exactly on an interface belongs to **the layer above** (the bottom-of-asphalt
  convention); its layer's E and nu turn its stresses into strains. Pass ``layer`` to take it
  in the layer below (the top of the subgrade).
* Stress and strain components in the order xx, yy, zz, xy, xz, yz; layers numbered from 1
  at the top.

For one load of pressure q and radius a at offset r and angle theta from its centre
(x - x_0 = r cos theta, y - y_0 = r sin theta):

.. math::

    \sigma_{xx} = \sigma_r\cos^2\theta + \sigma_\theta\sin^2\theta,\quad
    \sigma_{yy} = \sigma_r\sin^2\theta + \sigma_\theta\cos^2\theta,\quad
    \sigma_{xy} = (\sigma_r - \sigma_\theta)\sin\theta\cos\theta,\\
    \sigma_{xz} = \tau_{rz}\cos\theta,\quad \sigma_{yz} = \tau_{rz}\sin\theta,\quad
    u_x = u_r\cos\theta,\quad u_y = u_r\sin\theta,

summed over the loads; the strains follow from Hooke's law of the point's layer,
eps = ((1 + nu) sigma - nu tr(sigma) I) / E.

Accuracy: the Hankel integrals converge to about 1e-14 of the load's scale (the pressure for
stresses, q a / E for displacements): changing the panels, the nodes or the cut-off changes
nothing above that, and the half-space is exact to 1e-15 (on the axis against the closed forms,
off it against the point load integrated over the disk). On the surface the kernel's limit is
integrated in closed form; within a few tenths of a millimetre of it (a node budget) the field
is interpolated in depth (:func:`shallowest_depth_m`). ``tests/test_response.py`` and
``tests/test_response_tables.py`` (ELLEA1, KENPAVE, AMADEUS, PyMastic) measure it;
``docs/pavement-response.md`` lists the figures.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pitchroll.base.errors import OptionError
from pitchroll.pavement.burmister import (
    DECAY_EXPONENT,
    GAUSS_NODES,
    MAX_NODES,
    LayerSystem,
    unit_load_group,
)
from pitchroll.pavement.structure import Structure

FArray = NDArray[np.float64]
IArray = NDArray[np.int64]

#: Order of the six stress and strain components.
COMPONENTS = ("xx", "yy", "zz", "xy", "xz", "yz")
#: Most wheels and points one call takes (memory stays bounded by chunking inside).
MAX_WHEELS = 10_000
MAX_POINTS = 1_000_000
#: Most wheel-point pairs one call takes: the work is per pair (:func:`_check_cost`).
MAX_PAIRS = 1_000_000
#: Cost of one wheel-point pair [s], measured on the project's 2-core machines (issue 21):
#: near the load (offset below :data:`_FAR_RADII` radii) the pairs share the quadrature of
#: their band and depth; a far pair needs its band's many more panels on its own.
_NEAR_PAIR_S, _FAR_PAIR_S = 2e-4, 4e-2
_FAR_RADII = 20.0
#: Largest coordinate of a point or wheel [m] (1000 km): beyond it differences of
#: coordinates could overflow, and no pavement problem is that large.
MAX_COORDINATE_M = 1.0e6
#: Range of a loaded circle's radius [m]: 0.1 mm to 10 m (a tire's contact is 0.05-0.4 m, a
#: plate's 0.15-0.45 m); outside it the quadrature is not checked and a stress can overflow.
RADIUS_RANGE_M = (1.0e-4, 10.0)
#: Largest contact pressure [Pa] (100 MPa, some 50 times a tire's): results are linear in
#: it, and a larger one can overflow to infinite strains.
MAX_PRESSURE_PA = 1.0e8


@dataclass(frozen=True)
class LayeredResponse:
    """Stresses, strains and displacements at points under surface loads (SI, tension +).

    Attributes
    ----------
    points_m : ndarray, shape (m, 3)
        The points (x, y, z) [m], z the depth.
    layer : ndarray of int, shape (m,)
        The layer of each point, 1 at the top (a point on an interface: the layer above,
        unless asked otherwise).
    stress_Pa : ndarray, shape (m, 6)
        sigma_xx, sigma_yy, sigma_zz, sigma_xy, sigma_xz, sigma_yz [Pa], tension positive.
    strain : ndarray, shape (m, 6)
        eps_xx ... eps_yz [-], tensor (not engineering) shear strains, tension positive.
    displacement_m : ndarray, shape (m, 3)
        u_x, u_y, u_z [m], u_z positive downward.
    """

    points_m: FArray
    layer: IArray
    stress_Pa: FArray
    strain: FArray
    displacement_m: FArray

    def to_dict(self) -> dict[str, Any]:
        """The ``pitchroll response --json`` document: ``{"points": [{x, y, z, layer,
        sigma_xx ... sigma_yz, eps_xx ... eps_yz, u_x, u_y, u_z}, ...]}`` in SI units."""
        rows = []
        for i in range(self.layer.size):
            row: dict[str, Any] = {"x": float(self.points_m[i, 0]),
                                   "y": float(self.points_m[i, 1]),
                                   "z": float(self.points_m[i, 2]),
                                   "layer": int(self.layer[i])}
            for j, c in enumerate(COMPONENTS):
                row[f"sigma_{c}"] = float(self.stress_Pa[i, j])
            for j, c in enumerate(COMPONENTS):
                row[f"eps_{c}"] = float(self.strain[i, j])
            for j, c in enumerate("xyz"):
                row[f"u_{c}"] = float(self.displacement_m[i, j])
            rows.append(row)
        return {"points": rows}


@dataclass(frozen=True)
class AxisymmetricResponse:
    """The field of one circular load at radial offsets r and depths z (arrays of one shape).

    Attributes
    ----------
    r_m, z_m : ndarray
        Radial offset from the load's centre and depth [m].
    layer : ndarray of int
        1-based layer of each point.
    sigma_rr, sigma_tt, sigma_zz, tau_rz : ndarray
        Radial, tangential (hoop), vertical and shear stress [Pa], tension positive.
    u_r, u_z : ndarray
        Radial (outward) and vertical (downward) displacement [m].
    eps_rr, eps_tt, eps_zz, eps_rz : ndarray
        Strains [-], tensor shear eps_rz = tau_rz / (2 G), tension positive.
    """

    r_m: FArray
    z_m: FArray
    layer: IArray
    sigma_rr: FArray
    sigma_tt: FArray
    sigma_zz: FArray
    tau_rz: FArray
    u_r: FArray
    u_z: FArray
    eps_rr: FArray
    eps_tt: FArray
    eps_zz: FArray
    eps_rz: FArray


def _as_points(points_xyz_m: ArrayLike) -> FArray:
    pts = np.asarray(points_xyz_m, dtype=float)
    if pts.ndim == 1 and pts.size == 3:
        pts = pts[None, :]
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise OptionError(f"points: expected an array of (x, y, z) rows [m], got shape "
                          f"{pts.shape}")
    if pts.shape[0] > MAX_POINTS:
        raise OptionError(f"points: {pts.shape[0]} points, at most {MAX_POINTS} per call")
    if not np.all(np.isfinite(pts)):
        raise OptionError("points: every coordinate must be a finite number (m)")
    if np.any(np.abs(pts) > MAX_COORDINATE_M):
        raise OptionError(f"points: every coordinate must lie within +-{MAX_COORDINATE_M:g} m, "
                          f"got {float(np.abs(pts).max()):g}")
    if np.any(pts[:, 2] < 0):
        raise OptionError(f"points: z is the depth below the surface and must be >= 0 m, got "
                          f"{float(pts[:, 2].min())!r}")
    return pts


def _per_wheel(value: ArrayLike, n: int, what: str) -> FArray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise OptionError(f"{what}: expected one number or one per wheel ({n}), got shape "
                          f"{arr.shape}")
    return arr


def _check_loads(pressure: FArray, radius: FArray) -> None:
    if not np.all(np.isfinite(pressure)):
        raise OptionError("pressure: must be a finite number (Pa)")
    if np.any(np.abs(pressure) > MAX_PRESSURE_PA):
        raise OptionError(f"pressure: must be at most {MAX_PRESSURE_PA:g} Pa in magnitude, got "
                          f"{float(np.abs(pressure).max()):g}")
    low, high = RADIUS_RANGE_M
    if not np.all(np.isfinite(radius) & (radius > 0)):
        raise OptionError("radius: must be a finite number > 0 (m)")
    if np.any((radius < low) | (radius > high)):
        bad = float(radius[(radius < low) | (radius > high)][0])
        raise OptionError(f"radius: must lie in [{low:g}, {high:g}] m, got {bad:g}")


def _layers(structure: Structure, z: FArray, layer: ArrayLike | None) -> IArray:
    """The 1-based layer of each depth: the convention, or `layer` where it is consistent."""
    auto = structure.layer_of(z)
    if layer is None:
        return auto
    given = np.broadcast_to(np.asarray(layer), z.shape)
    if not np.issubdtype(given.dtype, np.integer) and not np.all(given == np.round(given)):
        raise OptionError("layer: must be whole layer numbers (1 at the top)")
    given = given.astype(np.int64)
    if np.any((given < 1) | (given > structure.n_layers)):
        raise OptionError(f"layer: must lie in 1-{structure.n_layers}")
    depths = np.concatenate([[0.0], structure.interface_depths_m, [np.inf]])
    top = depths[given - 1]
    bottom = depths[given]
    bad = (z < top) | (z > bottom)
    if np.any(bad):
        i = int(np.argmax(bad))
        raise OptionError(f"layer: the point at depth {z[i]:g} m is not in layer {given[i]} "
                          f"({top[i]:g}-{bottom[i]:g} m)")
    return given


def _band_reach_m(radius_m: float, r_max_m: float) -> float:
    """The largest wavenumber [1/m] a quadrature of :data:`MAX_NODES` nodes reaches for
    offsets up to `r_max_m` (panels of pi / (a + r_max))."""
    cap = np.pi / (radius_m + r_max_m)
    return float(cap * (MAX_NODES / GAUSS_NODES - 65))


def shallowest_depth_m(structure: Structure, radius_m: float, r_max_m: float) -> float:
    """The shallowest depth below the surface [m] (other than the surface itself) evaluated
    by direct quadrature for loads of `radius_m` and offsets up to `r_max_m` [m].

    A point at depth z needs wavenumbers up to 40 / z, at panels of pi / (a + r_max): within
    :data:`~pitchroll.pavement.burmister.MAX_NODES` nodes, z >= about 3e-4 (a + r_max)
    (0.1 mm for a 0.15 m load and offsets to 0.15 m). A point between the surface and this
    depth is interpolated linearly in z between the surface (whose limit is integrated in
    closed form) and this depth: the error is of order (z_min / a)^2 of the pressure, except
    within z_min of the load's edge, where the surface stress jumps. Where z_min would exceed
    a twentieth of the radius or of the top layer (offsets of metres from the load, where the
    field is small), the point is evaluated at its depth with the integral cut at the largest
    wavenumber the budget reaches instead.
    """
    return DECAY_EXPONENT / _band_reach_m(radius_m, r_max_m)


def _unit_fields(structure: Structure, radius_m: float, r: FArray, z: FArray,
                 layers: IArray) -> FArray:
    """(sigma_r, sigma_t, sigma_z, tau_rz, u_r, u_z) of a unit pressure, shape (6, P)."""
    system = LayerSystem.of(structure)
    out = np.zeros((6, r.size))
    if r.size == 0:
        return out
    # one quadrature per band of offsets (its panels are set by the band's largest offset, so
    # far points do not make the near ones pay for their oscillations) and depth
    band = np.floor(np.log2(1.0 + r / radius_m))
    top = float(system.thicknesses_m[0]) if system.n > 1 else np.inf
    for b in np.unique(band):
        in_band = band == b
        r_max = float(r[in_band].max())
        reach = _band_reach_m(radius_m, r_max)
        z_min = DECAY_EXPONENT / reach
        shallow = in_band & (z > 0) & (z < z_min)
        if np.any(shallow) and z_min <= min(radius_m, top) / 20.0:
            # between the surface and z_min: linear in z (shallowest_depth_m)
            idx = np.flatnonzero(shallow)
            k = np.zeros(idx.size, dtype=np.int64)
            upper = _group(system, radius_m, r[idx], 0.0, k, reach)
            lower = _group(system, radius_m, r[idx], z_min, k, reach)
            out[:, idx] = upper + (z[idx] / z_min) * (lower - upper)
            in_band &= ~shallow
        here = np.flatnonzero(in_band)
        depths, inverse = np.unique(z[here], return_inverse=True)
        inverse = np.asarray(inverse).ravel()
        for g, depth in enumerate(depths):
            idx = here[inverse == g]
            out[:, idx] = _group(system, radius_m, r[idx], float(depth), layers[idx] - 1,
                                 reach)
    return out


def _group(system: LayerSystem, radius_m: float, r: FArray, depth: float, k: IArray,
           reach: float) -> FArray:
    f = unit_load_group(system, radius_m, r, depth, k, m_limit=reach)
    return np.stack([f.sigma_r, f.sigma_t, f.sigma_z, f.tau_rz, f.u_r, f.u_z])


def _hooke(stress: FArray, modulus: FArray, nu: FArray) -> FArray:
    """Strains (tensor shear) of stresses (m, 6) in xx, yy, zz, xy, xz, yz order."""
    trace = stress[:, 0] + stress[:, 1] + stress[:, 2]
    strain = (1.0 + nu)[:, None] * stress / modulus[:, None]
    strain[:, :3] -= (nu * trace / modulus)[:, None]
    return strain


def axisymmetric_response(
    structure: Structure,
    radius_m: float,
    pressure_Pa: float,
    r_m: ArrayLike,
    z_m: ArrayLike,
    *,
    layer: ArrayLike | None = None,
) -> AxisymmetricResponse:
    """The field of ONE circular load at many radial offsets and depths (the fast path).

    The points sharing a depth share one quadrature and one solve of the layered system,
    so a table of many offsets at a few depths (an influence surface) costs little more than
    one point per depth.

    Parameters
    ----------
    structure : Structure
    radius_m : float
        Radius a of the loaded circle [m], > 0.
    pressure_Pa : float
        Uniform vertical pressure q [Pa] (compressive for q > 0; results are linear in q).
    r_m, z_m : array_like
        Radial offsets from the load's centre [m] (>= 0) and depths [m] (>= 0), broadcast
        to one shape.
    layer : array_like of int, optional
        1-based layer of each point; a point on an interface may be put in the layer below.
        Default: the layer containing it, the upper one on an interface.

    Returns
    -------
    AxisymmetricResponse

    Examples
    --------
    The centre of a circular load on a homogeneous half-space sinks by the exact
    2 (1 - nu^2) p a / E (Boussinesq):

    >>> from pitchroll.pavement.structure import structure_from_dict
    >>> soil = structure_from_dict({"pavement": {"layer": [{"modulus": 1e8, "poisson": 0.35}]}})
    >>> field = axisymmetric_response(soil, 0.15, 7e5, [0.0], [0.0])
    >>> exact = 2 * (1 - 0.35**2) * 7e5 * 0.15 / 1e8
    >>> bool(abs(field.u_z[0] / exact - 1) < 1e-6)
    True
    """
    r, z = np.broadcast_arrays(np.asarray(r_m, dtype=float), np.asarray(z_m, dtype=float))
    shape = r.shape
    r = r.ravel().copy()
    z = z.ravel().copy()
    q = float(pressure_Pa)
    a = float(radius_m)
    _check_loads(np.array([q]), np.array([a]))
    if r.size > MAX_POINTS:
        raise OptionError(f"points: {r.size} points, at most {MAX_POINTS} per call")
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(z))):
        raise OptionError("r, z: every offset and depth must be a finite number (m)")
    if np.any(r < 0) or np.any(z < 0):
        raise OptionError("r, z: offsets and depths must be >= 0 m")
    if np.any(r > MAX_COORDINATE_M) or np.any(z > MAX_COORDINATE_M):
        raise OptionError(f"r, z: offsets and depths must be at most {MAX_COORDINATE_M:g} m")
    layers = _layers(structure, z, None if layer is None else np.ravel(
        np.broadcast_to(np.asarray(layer), shape)))
    f = q * _unit_fields(structure, a, r, z, layers)
    e = structure.moduli_Pa[layers - 1]
    nu = structure.poissons[layers - 1]
    sr, st, sz, tau, ur, uz = f
    eps_r = (sr - nu * (st + sz)) / e
    eps_t = (st - nu * (sr + sz)) / e
    eps_z = (sz - nu * (sr + st)) / e
    eps_rz = (1.0 + nu) * tau / e

    def back(v: FArray) -> FArray:
        return np.asarray(v).reshape(shape)

    return AxisymmetricResponse(
        r_m=back(r), z_m=back(z), layer=layers.reshape(shape),
        sigma_rr=back(sr), sigma_tt=back(st), sigma_zz=back(sz), tau_rz=back(tau),
        u_r=back(ur), u_z=back(uz), eps_rr=back(eps_r), eps_tt=back(eps_t),
        eps_zz=back(eps_z), eps_rz=back(eps_rz),
    )


def _check_cost(wheels: FArray, a: FArray, pts: FArray) -> None:
    """Refuse, before any quadrature, more than :data:`MAX_PAIRS` wheel-point pairs or work
    estimated at more than an hour (:func:`pitchroll.base.limits.check_seconds`): the far
    pairs cost most (3000 wheels spread over 3 km took minutes, unannounced)."""
    from pitchroll.base.limits import check_seconds

    size = f"the response ({wheels.shape[0]} wheels x {pts.shape[0]} points)"
    pairs = wheels.shape[0] * pts.shape[0]
    if pairs > MAX_PAIRS:
        raise OptionError(f"{size}: {pairs:.3g} wheel-point pairs; at most {MAX_PAIRS:.3g} "
                          "in one run: use fewer wheels or points, or split the run")
    far = 0
    for i in range(wheels.shape[0]):  # one wheel at a time: memory of one row of offsets
        r = np.hypot(pts[:, 0] - wheels[i, 0], pts[:, 1] - wheels[i, 1])
        far += int(np.count_nonzero(r > _FAR_RADII * a[i]))
    check_seconds((pairs - far) * _NEAR_PAIR_S + far * _FAR_PAIR_S, size)


def layered_response(
    structure: Structure,
    wheels_xy_m: ArrayLike,
    pressure_Pa: ArrayLike,
    radius_m: ArrayLike,
    points_xyz_m: ArrayLike,
    *,
    layer: ArrayLike | None = None,
) -> LayeredResponse:
    """Stresses, strains and displacements at points under circular surface loads.

    Parameters
    ----------
    structure : Structure
        The layers (:func:`pitchroll.pavement.structure.load_structure`).
    wheels_xy_m : array_like, shape (n, 2)
        Centres of the loaded circles on the surface [m].
    pressure_Pa : float or array_like, shape (n,)
        Uniform vertical contact pressure of each wheel [Pa] (compressive for > 0).
    radius_m : float or array_like, shape (n,)
        Radius of each loaded circle [m], > 0.
    points_xyz_m : array_like, shape (m, 3)
        Points (x, y, z) [m], z the depth below the surface (>= 0).
    layer : array_like of int, shape (m,), optional
        1-based layer of each point (a point on an interface may be taken in the layer
        below); default: the layer containing it, the upper one on an interface.

    Returns
    -------
    LayeredResponse
        Tension positive, u_z downward, tensor shear strains.

    Raises
    ------
    OptionError
        Points, wheels, pressures or radii that are not finite (or negative depths, radii
        <= 0), or shapes that do not match.

    Examples
    --------
    On a homogeneous half-space, one radius below the centre of the load, Boussinesq's
    sigma_zz = -q (1 - z^3 / (a^2 + z^2)^(3/2)); dual wheels load points mirrored about
    their centre line alike:

    >>> from pitchroll.pavement.structure import load_structure, structure_from_dict
    >>> soil = structure_from_dict({"pavement": {"layer": [{"modulus": 1e8, "poisson": 0.35}]}})
    >>> one = layered_response(soil, [0.0, 0.0], 7e5, 0.15, [[0.0, 0.0, 0.15]])
    >>> bool(np.isclose(one.stress_Pa[0, 2], -7e5 * (1 - 2**-1.5), rtol=1e-6))
    True
    >>> duals = layered_response(load_structure("medium"), [[0.0, 0.17], [0.0, -0.17]],
    ...                          7e5, 0.12, [[0.0, 0.1, 0.15], [0.0, -0.1, 0.15]])
    >>> bool(np.isclose(duals.strain[0, 0], duals.strain[1, 0], rtol=1e-9))
    True
    """
    pts = _as_points(points_xyz_m)
    wheels = np.asarray(wheels_xy_m, dtype=float)
    if wheels.ndim == 1 and wheels.size == 2:
        wheels = wheels[None, :]
    if wheels.ndim != 2 or wheels.shape[1] != 2 or wheels.shape[0] == 0:
        raise OptionError(f"wheels: expected an array of (x, y) rows [m], got shape "
                          f"{wheels.shape}")
    if wheels.shape[0] > MAX_WHEELS:
        raise OptionError(f"wheels: {wheels.shape[0]} wheels, at most {MAX_WHEELS}")
    if not np.all(np.isfinite(wheels)):
        raise OptionError("wheels: every coordinate must be a finite number (m)")
    if np.any(np.abs(wheels) > MAX_COORDINATE_M):
        raise OptionError(f"wheels: every coordinate must lie within +-{MAX_COORDINATE_M:g} m, "
                          f"got {float(np.abs(wheels).max()):g}")
    n = wheels.shape[0]
    q = _per_wheel(pressure_Pa, n, "pressure")
    a = _per_wheel(radius_m, n, "radius")
    _check_loads(q, a)
    _check_cost(wheels, a, pts)
    z = pts[:, 2]
    layers = _layers(structure, z, layer)
    stress = np.zeros((pts.shape[0], 6))
    disp = np.zeros((pts.shape[0], 3))
    for radius in np.unique(a):
        which = np.flatnonzero(a == radius)
        dx = pts[None, :, 0] - wheels[which, 0][:, None]
        dy = pts[None, :, 1] - wheels[which, 1][:, None]
        r = np.hypot(dx, dy)
        with np.errstate(invalid="ignore", divide="ignore"):
            c = np.where(r > 0, dx / np.where(r > 0, r, 1.0), 1.0)
            s = np.where(r > 0, dy / np.where(r > 0, r, 1.0), 0.0)
        zz = np.broadcast_to(z, r.shape).ravel()
        ll = np.broadcast_to(layers, r.shape).ravel()
        sr, st, sz, tau, ur, uz = (v.reshape(r.shape) * q[which][:, None]
                                   for v in _unit_fields(structure, float(radius), r.ravel(),
                                                         zz, ll))
        stress[:, 0] += np.sum(sr * c**2 + st * s**2, axis=0)
        stress[:, 1] += np.sum(sr * s**2 + st * c**2, axis=0)
        stress[:, 2] += np.sum(sz, axis=0)
        stress[:, 3] += np.sum((sr - st) * c * s, axis=0)
        stress[:, 4] += np.sum(tau * c, axis=0)
        stress[:, 5] += np.sum(tau * s, axis=0)
        disp[:, 0] += np.sum(ur * c, axis=0)
        disp[:, 1] += np.sum(ur * s, axis=0)
        disp[:, 2] += np.sum(uz, axis=0)
    strain = _hooke(stress, structure.moduli_Pa[layers - 1], structure.poissons[layers - 1])
    return LayeredResponse(points_m=pts, layer=layers, stress_Pa=stress, strain=strain,
                           displacement_m=disp)


__all__ = [
    "COMPONENTS",
    "MAX_COORDINATE_M",
    "MAX_PRESSURE_PA",
    "RADIUS_RANGE_M",
    "AxisymmetricResponse",
    "LayeredResponse",
    "axisymmetric_response",
    "layered_response",
    "shallowest_depth_m",
]
