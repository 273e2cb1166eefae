"""AASHTO 1993 load equivalency factors and the ESALs of one pass, static and dynamic.

Everything here works on a :class:`pitchroll.base.result.Result` (force histories per
contact, compression positive, about the static loads) and is plain functions
returning small frozen result objects.

AASHTO load equivalency and ESALs
    The flexible-pavement load equivalency factor of [AASHTO1993]_ Appendix D
    (the equation from which its Tables D.1-D.9 are computed; also [Huang2004]_
    Section 6.2), with L_x the axle (group) load and L_2 the axle code (1 single,
    2 tandem), both in kips as the Guide has them::

        log10(W_tx / W_t18) = 4.79 log10(18 + 1) - 4.79 log10(L_x + L_2)
                              + 4.33 log10(L_2) + G_t / beta_x - G_t / beta_18  (D4)
        G_t = log10((4.2 - p_t) / (4.2 - 1.5))                                  (D5)
        beta_x = 0.40 + 0.081 (L_x + L_2)^3.23 / ((SN + 1)^5.19 L_2^3.23)       (D6)

    and LEF = W_t18 / W_tx (beta_18 is beta_x at L_x = 18, L_2 = 1). Axle loads
    enter in newtons and are converted at this edge (1 kip = 4448.2216152605 N).
    The dynamic load's effect is carried over by the power law:

        ESAL_dynamic = LEF(static axle load) * D_dynamic / D_static             (D7)

    with D_static = 1 in the normalization of (D1). Which contacts make an axle:
    ``axle`` model, contacts 1 + 2 (left and right wheel); ``bicycle``, each
    contact is one wheel of its own axle whose other wheel is taken to mirror it
    (axle load 2 P_s); ``quarter``, the same with one axle; a whole vehicle, the wheels
    of each of its axles (:func:`vehicle_axles`).

References
----------
.. [AASHTO1993] AASHTO, "Guide for Design of Pavement Structures", Washington DC
   (1993), Appendix D "Conversion of mixed traffic to equivalent single axle loads".
.. [Huang2004] Y. H. Huang, "Pavement Analysis and Design", 2nd ed., Pearson
   Prentice Hall (2004).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pitchroll.base.errors import OptionError
from pitchroll.base.result import Result
from pitchroll.pavement.damage.power_law import DamageFactors

AxleType = Literal["single", "tandem", "triple"]

#: One kip (1000 lbf) [N], exactly 1000 * 0.45359237 kg * 9.80665 m/s^2.
KIP_N = 4448.2216152605
#: AASHTO axle codes L_2 (Eq D4): 1 single, 2 tandem, 3 triple (tridem) axles, the codes of
#: the Guide's Appendix D tables (single, tandem and triple axles).
AXLE_CODES: dict[str, int] = {"single": 1, "tandem": 2, "triple": 3}
#: Standard axle of the ESAL: an 18-kip single axle [N].
STANDARD_AXLE_N = 18.0 * KIP_N
#: Defaults for the LEF: structural number [-] and terminal serviceability [-].
DEFAULT_STRUCTURAL_NUMBER = 5.0
#: Largest structural number accepted [-]: the Guide's LEF tables (Appendix D) cover SN 1-6
#: and the thickest pavements reach about 10; far above it (SN + 1)^5.19 of Eq (D6) overflows.
MAX_STRUCTURAL_NUMBER = 20.0
DEFAULT_TERMINAL_SERVICEABILITY = 2.5


def aashto_lef(
    axle_load_N: ArrayLike,
    axle: AxleType = "single",
    structural_number: float = DEFAULT_STRUCTURAL_NUMBER,
    terminal_serviceability: float = DEFAULT_TERMINAL_SERVICEABILITY,
) -> NDArray[np.float64]:
    """AASHTO 1993 flexible-pavement load equivalency factor, Eqs (D4)-(D6).

    Parameters
    ----------
    axle_load_N : array_like
        Load of the single axle or of the whole tandem or tridem group [N], > 0.
    axle : {"single", "tandem", "triple"}
        Axle configuration (axle code L_2 = 1, 2 or 3).
    structural_number : float
        SN of the flexible pavement [-] (inches-based index), > 0; the Guide
        tabulates 1-6.
    terminal_serviceability : float
        p_t [-] in [1.5, 4.2); the Guide tabulates 2.0, 2.5 and 3.0. Near 4.2
        (e.g. p_t = 4, SN = 1) the equation stops increasing with the load: it is an
        extrapolation there.

    Returns
    -------
    ndarray
        Passes of the 18-kip single axle doing the damage of one pass of this axle [-].

    Examples
    --------
    The standard axle is 1 by definition; a 10-kip single axle on SN 5, p_t 2.5 is the
    Guide's Table D.4 entry, 0.088:

    >>> round(float(aashto_lef(STANDARD_AXLE_N)), 12)
    1.0
    >>> round(float(aashto_lef(10 * KIP_N)), 3)
    0.088
    """
    if axle not in AXLE_CODES:
        raise OptionError(f"unknown axle type '{axle}'; allowed: {', '.join(AXLE_CODES)}")
    sn = float(structural_number)
    pt = float(terminal_serviceability)
    if not (math.isfinite(sn) and 0 < sn <= MAX_STRUCTURAL_NUMBER):
        raise OptionError(f"structural number SN must lie in (0, {MAX_STRUCTURAL_NUMBER:g}] "
                          f"(the Guide's tables: 1-6), got {structural_number!r}")
    if not (math.isfinite(pt) and 1.5 <= pt < 4.2):
        raise OptionError(
            f"terminal serviceability p_t must lie in [1.5, 4.2), got {terminal_serviceability!r}"
        )
    load = np.asarray(axle_load_N, dtype=float)
    if np.any(~np.isfinite(load)) or np.any(load <= 0):
        raise OptionError(f"axle loads must be finite and > 0 N, got {np.ravel(load).tolist()}")
    lx = load / KIP_N  # the Guide's equation is in kips
    l2 = float(AXLE_CODES[axle])
    gt = math.log10((4.2 - pt) / (4.2 - 1.5))  # Eq (D5)

    def beta(lx_kip: Any, l2_code: float) -> Any:  # Eq (D6)
        return 0.40 + 0.081 * (lx_kip + l2_code) ** 3.23 / ((sn + 1.0) ** 5.19 * l2_code**3.23)

    log_ratio = (  # log10(W_tx / W_t18), Eq (D4)
        4.79 * math.log10(18.0 + 1.0)
        - 4.79 * np.log10(lx + l2)
        + 4.33 * math.log10(l2)
        + gt / beta(lx, l2)
        - gt / beta(18.0, 1.0)
    )
    return np.asarray(10.0 ** (-log_ratio), dtype=float)


def vehicle_axles(result: Result) -> tuple[list[str], list[list[int]], NDArray[np.float64]]:
    """A whole vehicle's axles: label (``axle 1`` ...), its wheels (indices into the
    result's contacts: one in the pitch plane, left and right in 3-D) and its x behind
    axle 1 [m]."""
    if result.model != "vehicle":
        raise OptionError(f"axles by wheel need a whole-vehicle result, got model "
                          f"{result.model!r}")
    wheels: dict[str, list[int]] = {}
    for i, label in enumerate(result.labels):
        wheels.setdefault(" ".join(label.split()[:2]), []).append(i)
    offsets = np.asarray(result.contact_offset_m, dtype=float)
    return list(wheels), list(wheels.values()), np.array([offsets[w[0]] for w in
                                                           wheels.values()])


def axle_groups(result: Result) -> tuple[NDArray[np.float64], list[list[int]]]:
    """Static axle loads [N] and the contacts of each axle (see module docstring, (D7));
    a whole vehicle's axle carries the sum of its wheels (one wheel in the pitch plane, the
    whole axle; left and right in 3-D)."""
    ps = np.asarray(result.static_load_N, dtype=float)
    if result.model == "vehicle":
        _, wheels, _ = vehicle_axles(result)
        return np.array([ps[w].sum() for w in wheels]), wheels
    if result.model == "axle":
        return np.array([ps.sum()]), [[0, 1]]
    return 2.0 * ps, [[i] for i in range(ps.size)]


@dataclass(frozen=True)
class EsalEstimate:
    """Equivalent 18-kip single-axle loads of one pass of the vehicle, Eq (D7).

    Attributes
    ----------
    axle_load_N : ndarray, shape (n_axles,)
        Static axle loads [N].
    lef : ndarray, shape (n_axles,)
        AASHTO LEF of each static axle load [-].
    damage_ratio : ndarray, shape (n_axles,)
        D_dynamic / D_static of each axle (static-load-weighted over its wheels) [-].
    structural_number, terminal_serviceability : float
    """

    axle_load_N: NDArray[np.float64]
    lef: NDArray[np.float64]
    damage_ratio: NDArray[np.float64]
    structural_number: float
    terminal_serviceability: float

    @property
    def static(self) -> float:
        """ESALs of one pass under static loads [-]."""
        return float(self.lef.sum())

    @property
    def dynamic(self) -> float:
        """ESALs of one pass with the dynamic loads, Eq (D7) [-]."""
        return float(np.sum(self.lef * self.damage_ratio))


def esal(
    result: Result,
    factors: DamageFactors,
    structural_number: float = DEFAULT_STRUCTURAL_NUMBER,
    terminal_serviceability: float = DEFAULT_TERMINAL_SERVICEABILITY,
) -> EsalEstimate:
    """ESALs of one pass, static and dynamic, Eq (D7), single axles.

    Parameters
    ----------
    result : Result
    factors : DamageFactors
        From :func:`~pitchroll.pavement.damage.power_law.damage_factors` of the same result.
    structural_number : float
        SN [-].
    terminal_serviceability : float
        p_t [-].
    """
    loads, groups = axle_groups(result)
    ps = factors.static_load_N
    n = factors.exponent
    ratio = np.array(
        [np.sum(ps[g] ** n * factors.dynamic[g]) / np.sum(ps[g] ** n) for g in groups]
    )
    return EsalEstimate(
        axle_load_N=loads,
        lef=aashto_lef(loads, "single", structural_number, terminal_serviceability),
        damage_ratio=ratio,
        structural_number=float(structural_number),
        terminal_serviceability=float(terminal_serviceability),
    )

