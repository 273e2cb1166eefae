"""The nonlinear solver's system: a linear structure on tires that push but cannot pull.

Equations. The vehicle without its tires is a linear structure of n coordinates q
(deviations from static equilibrium on a flat road) with mass, damping and stiffness
matrices ``M, C_s, K_s`` (for the two-contact models Eqs 1-5 of the seed paper with
the tire terms k_2, c_2, k_4, c_4 taken out of :func:`pitchroll.solvers.model.matrices`; for the
quarter car contact 1's corner with sprung mass (1 - alpha) M_s). Tire j sits under the
structure's point ``y_j = G_j q`` (G: the contact matrix, one unit row per unsprung mass
for the built-in models) and its total force on the road is the no-tension contact law
(:func:`pitchroll.vehicles.tire.contact_force`)

    F_j = max(0, W_j + k_j (z_j - y_j) + c_j (z_j' - y_j')),

with W_j its static load, k_j, c_j its stiffness and damping and z_j the road it feels
(its track, delayed by its offset and seen through its footprint). The structure moves by

    M q'' + C_s q' + K_s q = G^T (F - W).                                    (N1)

While every F_j > 0, (N1) is the linear model ``M q'' + C q' + K q = Kz z + Cz z'`` of
:mod:`pitchroll.solvers.model` exactly (C = C_s + G^T c G, K = K_s + G^T k G), so the nonlinear
solver equals the linear solvers where no wheel lifts off; when a tire's would-be force
drops below zero it carries none, and the static load -W_j in (N1) is the weight that
pulls the wheel back (its free flight). The dynamic force reported is ``F_j - W_j``
(so DLC = std(F - W) / W as for the linear solvers); its rate is ``dF_j/dt =
k_j (z_j' - y_j') + c_j (z_j'' - y_j'')`` in contact and 0 in the air.

The two-contact models become such a system by :func:`vehicle_system`, whole vehicles (and
any M, C, K) by :func:`contact_system`; :mod:`pitchroll.solvers.nonlinear` drives it over the
road.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pitchroll.base.errors import OptionError
from pitchroll.solvers.model import matrices
from pitchroll.vehicles.suspension import SuspensionElements
from pitchroll.vehicles.two_contact import Vehicle

FArray = NDArray[np.float64]


@dataclass(frozen=True)
class ContactSystem:
    """A linear structure on tires that cannot pull (module docstring, Eq N1).

    Attributes
    ----------
    mass : ndarray, shape (n, n)
        Mass matrix M [kg, kg m^2], symmetric positive definite.
    damping, stiffness : ndarray, shape (n, n)
        C_s [N s/m], K_s [N/m] of the structure without its tires.
    contact_matrix : ndarray, shape (n_contacts, n)
        G: the displacement under tire j is ``G[j] @ q`` [m].
    tire_stiffness, tire_damping : ndarray, shape (n_contacts,)
        k_j [N/m], c_j [N s/m].
    static_load_N : ndarray, shape (n_contacts,)
        W_j, the static tire loads [N] (> 0).
    suspension : SuspensionElements or None
        The suspensions' nonlinear elements (:mod:`pitchroll.vehicles.suspension`: leaf
        friction, air springs, bump stops), acting as ``- H^T f`` in (N1); None: linear.
    """

    mass: FArray
    damping: FArray
    stiffness: FArray
    contact_matrix: FArray
    tire_stiffness: FArray
    tire_damping: FArray
    static_load_N: FArray
    suspension: SuspensionElements | None = None

    @property
    def n_contacts(self) -> int:
        """Number of tires."""
        return int(self.static_load_N.size)

    def with_tires(self) -> tuple[FArray, FArray]:
        """C and K of the linear model with every tire in contact [N s/m, N/m]."""
        G = self.contact_matrix
        C = self.damping + G.T @ np.diag(self.tire_damping) @ G
        K = self.stiffness + G.T @ np.diag(self.tire_stiffness) @ G
        return C, K

    def eigenvalues(self) -> NDArray[np.complex128]:
        """Eigenvalues of the first-order linear model with its tires on [1/s]."""
        C, K = self.with_tires()
        n = self.mass.shape[0]
        Minv = np.linalg.inv(self.mass)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
        return np.asarray(np.linalg.eigvals(A))

    def stiffest_eigenvalue(self) -> float:
        """Largest ``|lambda|`` [1/s] with the tires on and every suspension element at its
        stiffest near static (stuck leaves, bump stops engaged), for the integrator's step."""
        if self.suspension is None:
            return float(np.max(np.abs(self.eigenvalues())))
        C, K = self.with_tires()
        H = self.suspension.deflection_rows
        K = K + H.T @ np.diag(self.suspension.stuck_stiffness_N_m()) @ H
        n = self.mass.shape[0]
        Minv = np.linalg.inv(self.mass)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
        return float(np.max(np.abs(np.linalg.eigvals(A))))

    def slowest_decay_rate(self) -> float:
        """Smallest modal decay rate -Re(lambda) with the tires on [1/s] (0: undamped)."""
        lam = self.eigenvalues()
        rates = -lam.real
        rates = rates[rates > 1e-9 * np.maximum(np.abs(lam), 1.0)]
        return float(rates.min()) if rates.size else 0.0


def contact_system(
    mass: ArrayLike,
    damping: ArrayLike,
    stiffness: ArrayLike,
    *,
    tire_stiffness: ArrayLike,
    tire_damping: ArrayLike,
    static_load_N: ArrayLike,
    contact_dof: ArrayLike | None = None,
    contact_matrix: ArrayLike | None = None,
    tires_included: bool = False,
    suspension: SuspensionElements | None = None,
) -> ContactSystem:
    """Validate generic matrices into a :class:`ContactSystem` (the whole-vehicle entry).

    Parameters
    ----------
    mass, damping, stiffness : array_like, shape (n, n)
        M [kg], C [N s/m], K [N/m] of the structure; without the tires unless
        `tires_included` (then ``G^T diag(k) G`` and ``G^T diag(c) G`` are taken out).
    tire_stiffness, tire_damping, static_load_N : array_like, shape (n_contacts,)
        Per tire: k [N/m] (> 0), c [N s/m] (>= 0), static load W [N] (> 0).
    contact_dof : array_like of int, shape (n_contacts,), optional
        The coordinate each tire sits under (its unsprung mass).
    contact_matrix : array_like, shape (n_contacts, n), optional
        Or the general map from coordinates to the displacement under each tire.
    tires_included : bool
        The given damping and stiffness include the tires.
    suspension : SuspensionElements, optional
        Nonlinear suspension elements (:func:`pitchroll.vehicles.suspension.elements`).
    """
    M = np.atleast_2d(np.asarray(mass, dtype=float))
    C = np.atleast_2d(np.asarray(damping, dtype=float))
    K = np.atleast_2d(np.asarray(stiffness, dtype=float))
    n = M.shape[0]
    for name, mat in (("mass", M), ("damping", C), ("stiffness", K)):
        if mat.shape != (n, n) or not np.all(np.isfinite(mat)):
            raise OptionError(f"nonlinear: {name} must be a finite {n} x {n} matrix, "
                              f"got shape {mat.shape}")
    kt = np.atleast_1d(np.asarray(tire_stiffness, dtype=float))
    ct = np.atleast_1d(np.asarray(tire_damping, dtype=float))
    W = np.atleast_1d(np.asarray(static_load_N, dtype=float))
    nc = W.size
    if (contact_dof is None) == (contact_matrix is None):
        raise OptionError("nonlinear: give either contact_dof or contact_matrix")
    if contact_matrix is not None:
        G = np.atleast_2d(np.asarray(contact_matrix, dtype=float))
    else:
        dof = np.atleast_1d(np.asarray(contact_dof))
        if dof.shape != (nc,) or not np.all((dof >= 0) & (dof < n)):
            raise OptionError(f"nonlinear: contact_dof must be {nc} coordinate indices in "
                              f"[0, {n}), got {dof.tolist()}")
        G = np.zeros((nc, n))
        G[np.arange(nc), dof.astype(int)] = 1.0
    if G.shape != (nc, n) or kt.shape != (nc,) or ct.shape != (nc,):
        raise OptionError(f"nonlinear: {nc} static loads need {nc} tire stiffnesses, "
                          f"dampings and a {nc} x {n} contact matrix")
    if not (np.all(kt > 0) and np.all(ct >= 0) and np.all(W > 0)):
        raise OptionError("nonlinear: tire stiffness and static load must be > 0 and tire "
                          "damping >= 0")
    if tires_included:
        C = C - G.T @ np.diag(ct) @ G
        K = K - G.T @ np.diag(kt) @ G
    try:
        np.linalg.cholesky(0.5 * (M + M.T))
    except np.linalg.LinAlgError:
        raise OptionError(
            "nonlinear: the mass matrix is not positive definite (beta = 0?); the "
            "time-domain solvers need every coordinate to carry mass"
        ) from None
    return ContactSystem(M, C, K, G, kt, ct, W, suspension)


def vehicle_system(vehicle: Vehicle, model: str) -> ContactSystem:
    """The two-contact models as a :class:`ContactSystem` (module docstring).

    ``axle`` and ``bicycle``: coordinates (y_1, y_2, y_s, y_3) of Eqs 1-5 with the
    tires taken out; ``quarter``: (y_1, y_s) of contact 1's corner, sprung mass
    (1 - alpha) M_s. Static loads by the lever rule (:meth:`Vehicle.static_loads`).

    Examples
    --------
    With its tires on, the axle's system is the linear model of
    :func:`pitchroll.solvers.model.matrices` (tires included there), and its static loads
    carry the vehicle's weight:

    >>> from pitchroll.solvers.model import matrices
    >>> from pitchroll.vehicles.two_contact import preset
    >>> axle = preset("seed-truck-axle")
    >>> system = vehicle_system(axle, "axle")
    >>> C, K = system.with_tires()
    >>> bool(np.allclose(K, matrices(axle)["K"], rtol=1e-12)), system.n_contacts
    (True, 2)
    >>> weight = 9.80665 * (axle.sprung_mass + sum(axle.unsprung_mass))  # standard g
    >>> bool(np.isclose(system.static_load_N.sum(), weight, rtol=1e-12))
    True
    """
    loads = vehicle.static_loads(model)  # type: ignore[arg-type]
    static = np.asarray(loads, dtype=float)
    if model == "quarter":
        ms = (1.0 - vehicle.alpha) * vehicle.sprung_mass
        k1, c1 = vehicle.suspension_stiffness[0], vehicle.suspension_damping[0]
        return contact_system(
            np.diag([vehicle.unsprung_mass[0], ms]),
            c1 * np.array([[1.0, -1.0], [-1.0, 1.0]]),
            k1 * np.array([[1.0, -1.0], [-1.0, 1.0]]),
            tire_stiffness=[vehicle.tire_stiffness[0]], tire_damping=[vehicle.tire_damping[0]],
            static_load_N=static, contact_dof=[0],
        )
    mat = matrices(vehicle)
    return contact_system(
        mat["M"], mat["C"], mat["K"], tire_stiffness=list(vehicle.tire_stiffness),
        tire_damping=list(vehicle.tire_damping), static_load_N=static, contact_dof=[0, 1],
        tires_included=True,
    )

