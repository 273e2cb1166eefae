"""The two-contact model's equations of motion (seed paper Eqs 1-5) and their exact solution.

Coordinates ``q = (y_1, y_2, y_s, y_3)``: unsprung masses, sprung mass centre,
and the rotation coordinate y_3 = l * theta (the paper's Eq 3 written per unit
length, so beta * M_s * y_3'' = (1 - alpha) F_3 - alpha F_1).

The suspension deflections of Eqs 5a and 5c are ``d_1 = y_s - y_1 - alpha y_3``
and ``d_3 = y_s - y_2 + (1 - alpha) y_3``: the sprung mass's points above the
contacts are ``p_1 = y_s - alpha y_3`` and ``p_2 = y_s + (1 - alpha) y_3``.
Eqs 1-5 are then Lagrange's equations of

    T = (m_1 y_1'^2 + m_2 y_2'^2 + M_s y_s'^2 + beta M_s y_3'^2) / 2
    V = (k_1 d_1^2 + k_3 d_3^2 + k_2 (y_1 - z_1)^2 + k_4 (y_2 - z_2)^2) / 2

so ``M q'' + C q' + K q = K_z z + C_z z'`` with symmetric M, C, K (:func:`matrices`).

Sign convention. The dynamic force on the pavement at contact 1 is
``F_c1 = k_2 (z_1 - y_1) + c_2 (z_1' - y_1') = F_2`` of Eq 5b: positive when the
tire is compressed beyond its static load. The paper's Eq 6 writes
``(i omega c_2 + k_2)(A_1 - z_1)``, the opposite sign; standard deviations are
unaffected, total loads (static + dynamic, needed for damage) are not.

Exact solution per frequency (derived here, checked against the generic 4 x 4
solve of :func:`reference_response` in the tests): with complex stiffnesses
``s_1 = k_1 + i w c_1``, ``t_1 = k_2 + i w c_2``, ``u_1 = s_1 + t_1 - w^2 m_1``
(and s_3, t_2 = k_4 + i w c_4, u_2 for contact 2), eliminating the unsprung
masses gives ``y_1 = (t_1 z_1 + s_1 p_1) / u_1`` and a suspension force on the
sprung mass ``-e_1 p_1 + g_1 z_1`` with ``e_1 = s_1 (t_1 - w^2 m_1) / u_1`` and
``g_1 = s_1 t_1 / u_1``. Eqs 3 and 4 in p_1, p_2 are the 2 x 2 system

    [e_1 - W (1 - alpha),    e_2 - W alpha          ] [p_1]   [g_1 z_1 + g_2 z_2              ]
    [-alpha e_1 + W beta,   (1 - alpha) e_2 - W beta] [p_2] = [-alpha g_1 z_1 + (1-alpha) g_2 z_2]

with ``W = w^2 M_s``, solved by Cramer's rule. beta = 0 needs no special case
here (the matrix stays regular); only the time-domain solver needs beta > 0.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pitchroll.vehicles.two_contact import Vehicle

Array = NDArray[Any]


@dataclass(frozen=True)
class ModelParameters:
    """Vehicle parameters as arrays that broadcast against each other and against omega.

    Field names follow the paper's symbols (see ``docs/nomenclature.md``); all SI:
    masses [kg], stiffnesses [N/m], damping [N s/m], alpha and beta [-], and the tire
    footprints ``footprint1``, ``footprint2`` [m] (:mod:`pitchroll.vehicles.tire`).
    """

    sprung_mass: Array
    m1: Array
    m2: Array
    k1: Array
    k3: Array
    c1: Array
    c3: Array
    k2: Array
    k4: Array
    c2: Array
    c4: Array
    alpha: Array
    beta: Array
    footprint1: Array
    footprint2: Array

    @classmethod
    def from_vehicle(cls, vehicle: Vehicle) -> ModelParameters:
        """Scalars (0-d arrays) of one vehicle."""
        return cls.from_vehicles([vehicle], shape=())

    @classmethod
    def from_vehicles(
        cls, vehicles: list[Vehicle], shape: tuple[int, ...] | None = None
    ) -> ModelParameters:
        """Stack vehicles into arrays of `shape` (default ``(len(vehicles), 1)``, so that
        the trailing axis broadcasts against a frequency axis)."""
        shape = (len(vehicles), 1) if shape is None else shape

        def col(get: Any) -> Array:
            return np.array([get(v) for v in vehicles], dtype=float).reshape(shape)

        return cls(
            sprung_mass=col(lambda v: v.sprung_mass),
            m1=col(lambda v: v.unsprung_mass[0]),
            m2=col(lambda v: v.unsprung_mass[1]),
            k1=col(lambda v: v.suspension_stiffness[0]),
            k3=col(lambda v: v.suspension_stiffness[1]),
            c1=col(lambda v: v.suspension_damping[0]),
            c3=col(lambda v: v.suspension_damping[1]),
            k2=col(lambda v: v.tire_stiffness[0]),
            k4=col(lambda v: v.tire_stiffness[1]),
            c2=col(lambda v: v.tire_damping[0]),
            c4=col(lambda v: v.tire_damping[1]),
            alpha=col(lambda v: v.alpha),
            beta=col(lambda v: v.beta),
            footprint1=col(lambda v: v.tire_footprint[0]),
            footprint2=col(lambda v: v.tire_footprint[1]),
        )

    def take(self, index: Any) -> ModelParameters:
        """The parameter sets selected by `index` along the leading axis."""
        return ModelParameters(**{f.name: getattr(self, f.name)[index] for f in fields(self)})


def matrices(vehicle: Vehicle) -> dict[str, NDArray[np.float64]]:
    """Mass, damping, stiffness and input matrices of Eqs 1-5.

    Returns
    -------
    dict
        ``M, C, K`` (4 x 4) for ``q = (y_1, y_2, y_s, y_3)`` [kg, N s/m, N/m], the road
        input matrices ``Kz, Cz`` (4 x 2) so that the generalized force is
        ``Kz z + Cz z'``, and the output rows ``Fq, Fqd`` (2 x 4) and ``Fz, Fzd``
        (2 x 2) giving the pavement forces ``F = Fz z + Fzd z' + Fq q + Fqd q'`` [N].
    """
    a = vehicle.alpha
    m1, m2 = vehicle.unsprung_mass
    k1, k3 = vehicle.suspension_stiffness
    c1, c3 = vehicle.suspension_damping
    k2, k4 = vehicle.tire_stiffness
    c2, c4 = vehicle.tire_damping
    d1 = np.array([-1.0, 0.0, 1.0, -a])  # Eq 5a: y_s - y_1 - alpha y_3
    d3 = np.array([0.0, -1.0, 1.0, 1.0 - a])  # Eq 5c: y_s - y_2 + (1 - alpha) y_3
    tire = np.zeros((2, 4))
    tire[0, 0] = tire[1, 1] = 1.0
    M = np.diag([m1, m2, vehicle.sprung_mass, vehicle.beta * vehicle.sprung_mass])
    K = k1 * np.outer(d1, d1) + k3 * np.outer(d3, d3) + np.diag([k2, k4, 0.0, 0.0])
    C = c1 * np.outer(d1, d1) + c3 * np.outer(d3, d3) + np.diag([c2, c4, 0.0, 0.0])
    Kz = np.zeros((4, 2))
    Cz = np.zeros((4, 2))
    Kz[0, 0], Kz[1, 1], Cz[0, 0], Cz[1, 1] = k2, k4, c2, c4
    return {
        "M": M,
        "C": C,
        "K": K,
        "Kz": Kz,
        "Cz": Cz,
        "Fz": np.diag([k2, k4]),
        "Fzd": np.diag([c2, c4]),
        "Fq": -np.diag([k2, k4]) @ tire,
        "Fqd": -np.diag([c2, c4]) @ tire,
    }


def _corners(omega: ArrayLike, p: ModelParameters) -> tuple[Array, ...]:
    """The per-contact terms of the exact solution (module docstring): w^2, the complex
    stiffnesses s_1, s_3 (suspensions), t_1, t_2 (tires), u_1, u_2, and the unsprung masses
    eliminated: effective stiffness e_j and road gain g_j of each corner."""
    w = np.asarray(omega, dtype=float)
    w2 = w * w
    s1 = p.k1 + 1j * w * p.c1
    s3 = p.k3 + 1j * w * p.c3
    t1 = p.k2 + 1j * w * p.c2
    t2 = p.k4 + 1j * w * p.c4
    v1 = t1 - w2 * p.m1  # tire + unsprung inertia, contact 1
    v2 = t2 - w2 * p.m2
    u1 = s1 + v1
    u2 = s3 + v2
    return w2, s1, s3, t1, t2, u1, u2, s1 * v1 / u1, s3 * v2 / u2, s1 * t1 / u1, s3 * t2 / u2


def axle_response(omega: ArrayLike, p: ModelParameters) -> tuple[Array, Array, Array, Array]:
    """Pavement-force frequency responses of the two-contact model, exactly.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s] (omega = kappa v).
    p : ModelParameters
        Parameters broadcastable against `omega`.

    Returns
    -------
    h11, h12, h21, h22 : ndarray (complex)
        ``F_ci = h_i1 Z_1 + h_i2 Z_2`` [N/m]: the dynamic pavement force at contact i
        per unit elevation amplitude under contact j (Eqs 1-7 solved exactly; see the
        module docstring for the derivation).

    Examples
    --------
    The closed form against the batched 4 x 4 solve of the equations of motion
    (:func:`reference_response`), and by reciprocity h_12 = h_21 for the symmetric axle:

    >>> from pitchroll.vehicles.two_contact import preset
    >>> v = preset("seed-truck-axle").with_values(alpha=0.3)
    >>> w = np.linspace(0.5, 150.0, 50)
    >>> h11, h12, h21, h22 = axle_response(w, ModelParameters.from_vehicle(v))
    >>> ref = reference_response(w, v)
    >>> bool(np.allclose(np.stack([h11, h12, h21, h22], -1), ref.reshape(-1, 4), rtol=1e-9))
    True
    >>> sym = ModelParameters.from_vehicle(preset("seed-truck-axle"))
    >>> bool(np.allclose(axle_response(w, sym)[1], axle_response(w, sym)[2], rtol=1e-9))
    True
    """
    w2, s1, s3, t1, t2, u1, u2, e1, e2, g1, g2 = _corners(omega, p)
    big_w = w2 * p.sprung_mass
    a = p.alpha
    a11 = e1 - big_w * (1.0 - a)
    a12 = e2 - big_w * a
    a21 = big_w * p.beta - a * e1
    a22 = (1.0 - a) * e2 - big_w * p.beta
    det = a11 * a22 - a12 * a21
    # sprung-mass points p_1, p_2 per unit z_1 and per unit z_2 (Cramer's rule)
    p1_z1 = g1 * (a22 + a * a12) / det
    p2_z1 = -g1 * (a * a11 + a21) / det
    p1_z2 = g2 * (a22 - (1.0 - a) * a12) / det
    p2_z2 = g2 * ((1.0 - a) * a11 - a21) / det
    # F_c1 = t_1 (z_1 - y_1) with y_1 = (t_1 z_1 + s_1 p_1) / u_1 (Eq 5b)
    h11 = t1 * (s1 - w2 * p.m1 - s1 * p1_z1) / u1
    h12 = -t1 * s1 * p1_z2 / u1
    h21 = -t2 * s3 * p2_z1 / u2
    h22 = t2 * (s3 - w2 * p.m2 - s3 * p2_z2) / u2
    return h11, h12, h21, h22


def quarter_response(omega: ArrayLike, p: ModelParameters) -> Array:
    """Pavement-force response of contact 1's corner as a quarter car [N/m].

    Sprung mass (1 - alpha) M_s on suspension k_1, c_1, unsprung mass m_1 on tire
    k_2, c_2 (Eqs 1, 4, 5a, 5b with contact 2 removed).

    Examples
    --------
    A road that rises slowly lifts the whole car with it: no dynamic force at omega = 0:

    >>> from pitchroll.vehicles.two_contact import preset
    >>> p = ModelParameters.from_vehicle(preset("seed-truck-axle"))
    >>> float(abs(quarter_response(0.0, p)))
    0.0
    """
    w = np.asarray(omega, dtype=float)
    w2 = w * w
    s1 = p.k1 + 1j * w * p.c1
    t1 = p.k2 + 1j * w * p.c2
    v1 = t1 - w2 * p.m1
    u1 = s1 + v1
    e1 = s1 * v1 / u1
    g1 = s1 * t1 / u1
    p1 = g1 / (e1 - w2 * (1.0 - p.alpha) * p.sprung_mass)
    return t1 * (s1 - w2 * p.m1 - s1 * p1) / u1


def reference_response(omega: ArrayLike, vehicle: Vehicle) -> NDArray[np.complex128]:
    """The same responses by a batched complex 4 x 4 solve of ``(K + i w C - w^2 M) q = f``.

    An independent route kept as a reference and as the benchmark baseline.

    Returns
    -------
    ndarray, shape (n_omega, 2, 2)
        ``H[k, i, j]``: pavement force at contact i per unit elevation under contact j [N/m].
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    mat = matrices(vehicle)
    iw = 1j * w[:, None, None]
    dyn = mat["K"] + iw * mat["C"] - (w * w)[:, None, None] * mat["M"]
    rhs = mat["Kz"] + iw * mat["Cz"]
    q = np.linalg.solve(dyn, rhs)  # (n, 4, 2): response per unit z_j
    out = mat["Fq"] + iw * mat["Fqd"]
    return np.asarray(out @ q + mat["Fz"] + iw * mat["Fzd"])


def state_space(vehicle: Vehicle) -> dict[str, NDArray[np.float64]]:
    """A proper state-space form ``x' = A x + B z``, ``F = Cf x + Df z + Ef z'``.

    The tire damping puts z' into the equations of motion; the states
    ``x = (q, M q' - Cz z)`` absorb it so that only z enters the state equation
    (requires a regular M, i.e. beta > 0).
    """
    mat = matrices(vehicle)
    M, C, K, Kz, Cz = mat["M"], mat["C"], mat["K"], mat["Kz"], mat["Cz"]
    Minv = np.linalg.inv(M)
    # q' = Minv (w + Cz z);  w' = M q'' - Cz z' = -C q' - K q + Kz z
    A = np.block([[np.zeros((4, 4)), Minv], [-K, -C @ Minv]])
    B = np.vstack([Minv @ Cz, Kz - C @ Minv @ Cz])
    Fq, Fqd = mat["Fq"], mat["Fqd"]
    Cf = np.hstack([Fq, Fqd @ Minv])
    Df = mat["Fz"] + Fqd @ Minv @ Cz
    return {"A": A, "B": B, "Cf": Cf, "Df": Df, "Ef": mat["Fzd"]}


def slowest_decay_rate(vehicle: Vehicle, model: str) -> float:
    """Smallest modal decay rate -Re(lambda) of the model [1/s], for settling estimates.

    Examples
    --------
    An undamped vehicle never settles:

    >>> from pitchroll.vehicles.two_contact import preset
    >>> v = preset("seed-truck-axle")
    >>> undamped = v.with_values(suspension_damping=(0.0, 0.0), tire_damping=(0.0, 0.0))
    >>> slowest_decay_rate(undamped, "axle"), slowest_decay_rate(v, "quarter") > 0
    (0.0, True)
    """
    from scipy.linalg import eig

    mat = matrices(vehicle)
    M, C, K = mat["M"], mat["C"], mat["K"]
    if model == "quarter":
        a = vehicle.alpha
        ms = (1.0 - a) * vehicle.sprung_mass
        m1 = vehicle.unsprung_mass[0]
        k1, k2 = vehicle.suspension_stiffness[0], vehicle.tire_stiffness[0]
        c1, c2 = vehicle.suspension_damping[0], vehicle.tire_damping[0]
        M = np.diag([m1, ms])
        K = np.array([[k1 + k2, -k1], [-k1, k1]])
        C = np.array([[c1 + c2, -c1], [-c1, c1]])
    n = M.shape[0]
    lhs = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -C]])
    rhs = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]])
    lam = eig(lhs, rhs, right=False)
    lam = lam[np.isfinite(lam)]
    rates = -lam.real
    # a decay rate below 1e-9 of the mode's frequency is round-off: an undamped mode
    rates = rates[rates > 1e-9 * np.maximum(np.abs(lam), 1.0)]
    if rates.size == 0:
        return 0.0
    return float(rates.min())


def wheel_hop_hz(vehicle: Vehicle, model: str) -> float:
    """Highest undamped natural frequency of the model [Hz]: its wheel hop.

    Used by the bandwidth rule (:mod:`pitchroll.base.bandwidth`).

    Examples
    --------
    The golden quarter car's wheel hop, the larger root of its two-mass characteristic
    equation ``m M w^4 - (m k_1 + M (k_1 + k_2)) w^2 + k_1 k_2 = 0``:

    >>> from pitchroll.vehicles.two_contact import preset
    >>> car = preset("iri-golden-car")
    >>> big_m, m, k1, k2 = 1.0, 0.15, 63.3, 653.0
    >>> b = m * k1 + big_m * (k1 + k2)
    >>> w2 = (b + np.sqrt(b**2 - 4 * m * big_m * k1 * k2)) / (2 * m * big_m)
    >>> bool(np.isclose(wheel_hop_hz(car, "quarter"), np.sqrt(w2) / (2 * np.pi), rtol=1e-9))
    True
    """
    return float(wheel_hops_hz([vehicle], model)[0])


def wheel_hops_hz(vehicles: Sequence[Vehicle], model: str) -> NDArray[np.float64]:
    """:func:`wheel_hop_hz` of each vehicle, in one batched eigenvalue solve
    (:func:`pitchroll.base.bandwidth.wheel_hops_hz`): a sweep's grid at once.

    Examples
    --------
    The same numbers as one by one:

    >>> from pitchroll.vehicles.two_contact import preset
    >>> axle = preset("seed-truck-axle")
    >>> grid = [axle.with_values(beta=b) for b in (0.0, 0.1, 0.3)]
    >>> bool(np.allclose(wheel_hops_hz(grid, "axle"),
    ...                  [wheel_hop_hz(v, "axle") for v in grid], rtol=1e-12))
    True
    """
    from pitchroll.base.bandwidth import wheel_hops_hz as highest

    if model == "quarter":
        masses, stiffnesses = [], []
        for v in vehicles:
            ms = (1.0 - v.alpha) * v.sprung_mass
            k1, k2 = v.suspension_stiffness[0], v.tire_stiffness[0]
            masses.append(np.diag([v.unsprung_mass[0], ms]))
            stiffnesses.append(np.array([[k1 + k2, -k1], [-k1, k1]]))
        return highest(np.array(masses), np.array(stiffnesses))
    mats = [matrices(v) for v in vehicles]
    return highest(np.array([m["M"] for m in mats]), np.array([m["K"] for m in mats]))


def beta_rational_coefficients(
    omega: ArrayLike, p: ModelParameters, z1_spectrum: ArrayLike, z2_spectrum: ArrayLike
) -> tuple[Array, Array, Array, Array, Array, Array]:
    """The pavement forces as exact rational functions of beta, for fast beta sweeps.

    With every other parameter fixed, the 2 x 2 system of the module docstring is
    affine in beta, so by Cramer's rule the force spectra at both contacts are

        F_1 = (E_10 - beta E_11) / (D_0 - beta D_1),
        F_2 = (E_20 - beta E_21) / (D_0 - beta D_1),

    with coefficients independent of beta (``p.beta`` is ignored). Then
    ``|F_i|^2`` is a ratio of two real quadratics in beta, and a whole beta sweep
    costs a few real operations per frequency and beta.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s].
    p : ModelParameters
        Parameters (beta unused), broadcastable against `omega`.
    z1_spectrum, z2_spectrum : array_like
        Elevation spectra under contacts 1 and 2 [m] (for the bicycle model,
        ``z2 = z1 exp(-i kappa l)``).

    Returns
    -------
    E10, E11, E20, E21, D0, D1 : ndarray (complex)
    """
    w2, s1, s3, t1, t2, u1, u2, e1, e2, g1, g2 = _corners(omega, p)
    z1 = np.asarray(z1_spectrum)
    z2 = np.asarray(z2_spectrum)
    big_w = w2 * p.sprung_mass
    a = p.alpha
    a11 = e1 - big_w * (1.0 - a)
    a12 = e2 - big_w * a
    r1 = g1 * z1 + g2 * z2
    r2 = -a * g1 * z1 + (1.0 - a) * g2 * z2
    d0 = a11 * (1.0 - a) * e2 + a12 * a * e1
    d1 = big_w * (a11 + a12)
    n10 = r1 * (1.0 - a) * e2 - a12 * r2
    n20 = a11 * r2 + a * e1 * r1
    n_1 = big_w * r1  # the beta coefficient of both numerators
    # F_1 = c_1 Z_1 - q_1 p_1 with c_1 = t_1 (s_1 - w^2 m_1) / u_1, q_1 = t_1 s_1 / u_1
    c_1 = t1 * (s1 - w2 * p.m1) / u1 * z1
    q_1 = t1 * s1 / u1
    c_2 = t2 * (s3 - w2 * p.m2) / u2 * z2
    q_2 = t2 * s3 / u2
    e10 = c_1 * d0 - q_1 * n10
    e11 = c_1 * d1 - q_1 * n_1
    e20 = c_2 * d0 - q_2 * n20
    e21 = c_2 * d1 - q_2 * n_1
    return e10, e11, e20, e21, d0, d1
