"""A pavement structure's response to one tire, tabulated once and interpolated.

The strain map (:mod:`pitchroll.pavement.strain_map`) needs, of a structure, its axisymmetric
response to one circular load of uniform pressure at two depths: the bottom of the asphalt
(the first layer; the point on the interface belongs to it) and the top of the subgrade (the
last layer, :data:`SUBGRADE_OFFSET_M` into it). :func:`response_model` takes them from the
Burmister response (:func:`pitchroll.pavement.response.axisymmetric_response`);
:func:`influence_table` evaluates them once on a grid of radial offsets (and of tire loads
when the contact area follows the load, (C1) of :mod:`pitchroll.pavement.contacts`) and
interpolates (bicubic splines): the influence is smooth in both. Beyond the radius where every
strain falls below :data:`INFLUENCE_FLOOR` of its largest value the influence is tapered to
zero (a raised cosine over a quarter more radius), so a tire farther away adds nothing.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from pitchroll.base.errors import OptionError
from pitchroll.pavement.contacts import contact_radius_m

FArray = NDArray[np.float64]

#: Depth below the asphalt-subgrade interface of the point on top of the subgrade [m] (a point
#: on the interface belongs to the layer above).
SUBGRADE_OFFSET_M = 1e-6
#: Beyond the radius where every strain of a table falls below this share of its largest
#: value, the influence is tapered to zero over a quarter more radius [-].
INFLUENCE_FLOOR = 1e-3
#: Tire loads the tables of a load-following radius are evaluated at, from 0 up [-].
TABLE_LOADS = 25

#: An axisymmetric response: (radius [m], pressure [Pa], r [m] (n,), z [m] (n,)) ->
#: (e_rr, e_tt, e_zz), each (n,), tension positive.
Axisymmetric = Callable[[float, float, FArray, FArray], tuple[FArray, FArray, FArray]]


@dataclass(frozen=True)
class ResponseModel:
    """What the strain map needs of a pavement structure.

    Attributes
    ----------
    axisymmetric : callable
        :data:`Axisymmetric`: the structure's response to one circular load.
    fatigue_depth_m : float
        z of the bottom of the asphalt [m].
    rutting_depth_m : float
        z of the top of the subgrade [m].
    asphalt_modulus_Pa, asphalt_thickness_m : float
        For the transfer functions [Pa], [m].
    air_voids, binder_volume : float
        The asphalt's volumetrics [-].
    name : str
    description : dict
        JSON-ready description of the structure (for summaries).
    """

    axisymmetric: Axisymmetric
    fatigue_depth_m: float
    rutting_depth_m: float
    asphalt_modulus_Pa: float
    asphalt_thickness_m: float
    air_voids: float
    binder_volume: float
    name: str = "structure"
    description: dict[str, object] = field(default_factory=dict)


def _r_grid(r_max: float) -> FArray:
    near = np.linspace(0.0, 0.6, 61)
    far = np.geomspace(0.62, max(r_max, 0.7), 60)
    return np.asarray(np.concatenate([near, far]), dtype=float)


@dataclass(frozen=True)
class InfluenceTable:
    """One structure's response to one tire on a grid of radial offsets (and tire loads).

    Attributes
    ----------
    r_m : ndarray, shape (n_r,)
        Radial offsets [m].
    load_N : ndarray, shape (n_p,) or None
        Tire loads [N] of a load-following radius (C1); None: fixed radius, the values are
        per newton (linear in the load).
    values : ndarray, shape (3, n_r, n_p) or (3, n_r)
        e_rr and e_tt at the bottom of the asphalt, e_zz on top of the subgrade [-] (per N
        for a fixed radius), tapered beyond `cutoff_m`.
    cutoff_m : float
        No influence beyond it [m].
    pressure_Pa, radius_m : float or None
        The tire pressure (load-following radius) or the fixed radius.
    """

    r_m: FArray
    load_N: FArray | None
    values: FArray
    cutoff_m: float
    pressure_Pa: float | None
    radius_m: float | None
    _splines: tuple[object, ...] = field(default=(), repr=False, compare=False)

    @property
    def linear(self) -> bool:
        """The values are per newton: the response is linear in the load."""
        return self.load_N is None

    def strains(self, r_m: FArray, tire_load_N: FArray) -> FArray:
        """(e_rr, e_tt, e_zz) of a tire at radial offsets `r_m` with loads `tire_load_N`
        (broadcast together), zero beyond the cutoff; shape (3, ...)."""
        r = np.asarray(r_m, dtype=float)
        p = np.maximum(np.asarray(tire_load_N, dtype=float), 0.0)
        r, p = np.broadcast_arrays(r, p)
        out = np.zeros((3, *r.shape))
        inside = r < self.cutoff_m
        if not np.any(inside):
            return out
        for c, spline in enumerate(self._splines):
            if self.linear:
                out[c, inside] = spline(r[inside]) * p[inside]  # type: ignore[operator]
            else:
                out[c, inside] = spline.ev(r[inside], p[inside])  # type: ignore[attr-defined]
        return out


def influence_table(model: ResponseModel, *, pressure_Pa: float | None = None,
                    radius_m: float | None = None, max_tire_load_N: float = 1.0,
                    r_max_m: float | None = None) -> InfluenceTable:
    """Evaluate `model`'s response once on a grid and make it interpolable.

    Parameters
    ----------
    model : ResponseModel
    pressure_Pa : float, optional
        Tire pressure of a load-following radius (C1) [Pa]; the table spans tire loads from 0
        to `max_tire_load_N` (:data:`TABLE_LOADS` of them, bicubic in r and the load).
    radius_m : float, optional
        A fixed contact radius [m] (give this or `pressure_Pa`); the table is per newton.
    max_tire_load_N : float
        Largest tire load to tabulate [N].
    r_max_m : float, optional
        Largest radial offset [m] (default: max(4 m, 8 x the depth of the subgrade)).

    Examples
    --------
    With a fixed radius the response is linear in the load; directly under the tire the
    asphalt's bottom is stretched (e_rr > 0) and the subgrade's top compressed (e_zz < 0):

    >>> from pitchroll.pavement.structure import load_structure
    >>> table = influence_table(response_model(load_structure("medium")), radius_m=0.15)
    >>> one, two = table.strains(0.0, 20e3), table.strains(0.0, 40e3)
    >>> table.linear, bool(np.allclose(two, 2 * one, rtol=1e-12))
    (True, True)
    >>> bool(one[0] > 0), bool(one[2] < 0)
    (True, True)
    """
    from scipy.interpolate import CubicSpline, RectBivariateSpline

    if (pressure_Pa is None) == (radius_m is None):
        raise OptionError("an influence table needs a tire pressure or a fixed radius")
    r_max = r_max_m or max(4.0, 8.0 * model.rutting_depth_m)
    r = _r_grid(r_max)
    depths = (model.fatigue_depth_m, model.rutting_depth_m)

    def evaluate(radius: float, pressure: float) -> FArray:
        rows = []
        for k, z in enumerate(depths):
            e_rr, e_tt, e_zz = model.axisymmetric(radius, pressure, r, np.full(r.shape, z))
            rows += [e_rr, e_tt] if k == 0 else [e_zz]
        return np.asarray(rows, dtype=float)

    if radius_m is not None:
        values = evaluate(float(radius_m), 1.0 / (math.pi * radius_m**2))  # per newton
        loads = None
    else:
        assert pressure_Pa is not None
        loads = np.linspace(0.0, float(max_tire_load_N) * 1.02, TABLE_LOADS)
        values = np.zeros((3, r.size, loads.size))
        for j, p in enumerate(loads[1:], start=1):  # no load, no strain
            values[:, :, j] = evaluate(float(contact_radius_m(p, pressure_Pa)), pressure_Pa)
    if not np.all(np.isfinite(values)):
        raise OptionError(f"{model.name}: the response is not finite on the influence grid")
    envelope = np.abs(values) if values.ndim == 2 else np.abs(values).max(axis=2)
    peak = envelope.max(axis=1, keepdims=True)
    above = np.nonzero((envelope > INFLUENCE_FLOOR * peak).any(axis=0))[0]
    r_c = float(r[above[-1] + 1]) if above.size and above[-1] + 1 < r.size else float(r[-1])
    r_c = min(r_c, 0.8 * float(r[-1]))  # taper within the grid even when it reaches its end
    cutoff = min(float(r[-1]), 1.25 * r_c)
    taper = np.where(r <= r_c, 1.0, np.where(
        r >= cutoff, 0.0, 0.5 * (1.0 + np.cos(np.pi * (r - r_c) / max(cutoff - r_c, 1e-12)))))
    values = values * (taper[None, :, None] if values.ndim == 3 else taper[None, :])
    if loads is None:
        splines: tuple[object, ...] = tuple(CubicSpline(r, values[c]) for c in range(3))
    else:
        splines = tuple(RectBivariateSpline(r, loads, values[c], kx=3, ky=3, s=0)
                        for c in range(3))
    return InfluenceTable(r_m=r, load_N=loads, values=values, cutoff_m=cutoff,
                          pressure_Pa=pressure_Pa, radius_m=radius_m, _splines=splines)


def check_table_work(model: ResponseModel, tables: int, radius_m: float,
                     r_max_m: float | None = None) -> float:
    """Refuse, before they are built, influence tables whose response evaluations would take
    more than :data:`pitchroll.base.limits.MAX_WORK_SECONDS` (and say those above a minute):
    one evaluation (both depths, the table's radial grid, a load of `radius_m`) is timed, and
    a table of a tire pressure takes ``TABLE_LOADS - 1`` of them. A very thin, stiff first
    layer on soft soil (1 mm of 1e12 Pa on 1e5 Pa) needs a hundred times the quadrature
    nodes of a real pavement: minutes per table, unannounced before.

    Returns
    -------
    float
        The estimate [s] of the `tables` tables.
    """
    import time

    from pitchroll.base.limits import check_seconds

    r = _r_grid(r_max_m or max(4.0, 8.0 * model.rutting_depth_m))
    start = time.perf_counter()
    for z in (model.fatigue_depth_m, model.rutting_depth_m):
        model.axisymmetric(radius_m, 1.0, r, np.full(r.shape, z))
    seconds = (time.perf_counter() - start) * (TABLE_LOADS - 1) * tables
    return check_seconds(seconds, f"structure {model.name}: the response tables ({tables} tire "
                         f"pressure(s) x {TABLE_LOADS - 1} loads)")


def response_model(structure: object) -> ResponseModel:
    """The :class:`ResponseModel` of a pavement structure
    (:func:`pitchroll.pavement.structure.load_structure`): its Burmister response
    (:func:`pitchroll.pavement.response.axisymmetric_response`), the bottom of its first layer
    (the asphalt) and the top of its last (the subgrade, :data:`SUBGRADE_OFFSET_M` into it),
    and the first layer's modulus, thickness and volumetrics (% in the file, shares here).

    Raises
    ------
    OptionError
        For a structure of one layer: the life needs an asphalt layer on a subgrade.

    Examples
    --------
    >>> from pitchroll.pavement.structure import load_structure
    >>> model = response_model(load_structure("medium"))
    >>> model.fatigue_depth_m, round(model.rutting_depth_m, 5), model.asphalt_modulus_Pa
    (0.15, 0.75, 3000000000.0)
    >>> model.air_voids, model.binder_volume
    (0.05, 0.11)
    """
    from pitchroll.pavement.response import axisymmetric_response
    from pitchroll.pavement.structure import Structure

    if not isinstance(structure, Structure):
        raise OptionError(f"expected a pavement Structure, got {type(structure).__name__}")
    if structure.n_layers < 2:
        raise OptionError(f"{structure.source}: the life needs an asphalt layer on a subgrade "
                          "(two layers at least); a single layer is a half-space")
    asphalt = structure.layers[0]
    depths = structure.interface_depths_m
    air, binder = asphalt.volumetrics()

    def response(radius: float, pressure: float, r: FArray, z: FArray
                 ) -> tuple[FArray, FArray, FArray]:
        field_ = axisymmetric_response(structure, radius, pressure, r, z)
        return field_.eps_rr, field_.eps_tt, field_.eps_zz

    assert asphalt.thickness_m is not None
    return ResponseModel(
        axisymmetric=response, fatigue_depth_m=float(depths[0]),
        rutting_depth_m=float(depths[-1]) + SUBGRADE_OFFSET_M,
        asphalt_modulus_Pa=float(asphalt.modulus_Pa),
        asphalt_thickness_m=float(asphalt.thickness_m), air_voids=air / 100.0,
        binder_volume=binder / 100.0, name=structure.name,
        description=structure.to_dict())
