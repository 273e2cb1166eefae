"""The EU road-friendliness test, virtually: Directive 96/53/EC, Annex II.

What the Directive asks (Council Directive 96/53/EC of 25 July 1996, Annex II,
"Conditions concerning the equivalence between certain non-air suspensions and air
suspension", https://legislation.gov.uk/eudr/1996/53/contents, sections 2-4):

- 2.1-2.5: during the free transient low-frequency vertical oscillation of the sprung mass
  above the (driving) axle or axle group at maximum load, the bounce frequency must not
  exceed 2.0 Hz, the mean damping ratio D must exceed 20 % of critical with the hydraulic
  dampers in place, and with all hydraulic dampers removed or disabled D must not exceed
  50 % of that D.
- 3: the sprung mass M [kg] on the axle's vertical stiffness K [N/m] and damping C [N s/m]
  moves as ``M Z'' + C Z' + K Z = 0``, oscillating at ``F = sqrt(K / M - C^2 / (4 M^2))``
  [rad/s] (the damped frequency); the damping ratio is ``D = C / C_0`` with
  ``C_0 = 2 sqrt(K M)``. The frequency is measured from the time the observable cycles
  take, the damping from successive peaks in the same direction:
  ``D = ln(A_1 / A_2) / (2 pi)``, A_1 and A_2 the peaks of the first and second cycles.
- 4: the transient comes from driving the vehicle at creep speed (5 +- 1 km/h) off an
  80 mm step (or from pulling the chassis down 80 mm, or lifting it 80 mm, and letting go).

The virtual test (:func:`run`). The sprung mass over axle N is the axle's static load
divided by g less its unsprung mass (over a load-sharing group: the group's static load
less the group's and its axles' masses), carried by the axle's (group's) suspension and
tires: a pitch-plane description of that mass alone (:func:`tested_mass`), with every
nonlinear element of the axle (:mod:`pitchroll.vehicles.suspension`). It drives at
:data:`SPEED_M_S` off a step down of :data:`STEP_M` (its edge a half cosine over
:data:`STEP_EDGE_M`, seen through the tire's footprint) and is solved by the nonlinear
solver (:func:`pitchroll.solvers.nonlinear.solve`, from rest, wheel lift-off and friction
included), recording the sprung mass's displacement Z(t).

Measuring the decay (:func:`measure`). The extrema of Z after the wheel has left the step
(after :data:`SETTLE_CYCLES_HOP` periods of the faster modes, wheel hop: the Directive's
"low-frequency" oscillation; for a linear suspension also until they have decayed by
:data:`HOP_DECAY`, so that the measured mode is the bounce mode alone) are located to
sub-sample accuracy (the parabola through three samples). The level Z settles to is Aitken's
from three successive extrema ``c = (e_1 e_3 - e_2^2) / (e_1 + e_3 - 2 e_2)`` (exact for one
damped sinusoid; for dry friction it is the level the extrema close on). Peaks count while
their amplitude exceeds :data:`OBSERVABLE_FRACTION` of the first. The frequency is the
number of observed cycles over the time they take (section 3); the damping ratio by the
Directive's formula ``ln(A_1 / A_2) / (2 pi)`` (its verdict) and exactly, ``delta / sqrt(4
pi^2 + delta^2)`` with ``delta = ln(A_1 / A_2)`` (where the code departs from the Directive:
its formula is the small-damping limit, 2 % high at D = 0.2). For a linear suspension these
equal the bounce mode's eigenvalue lambda = -sigma + i omega_d of the same description:
``omega_d / (2 pi)`` and ``sigma / |lambda|`` (tests/test_suspension_test.py: to 1e-3).

The verdict (:class:`AnnexIITest`): frequency <= 2.0 Hz (with dampers), D > 0.20 (with
dampers, the Directive's formula), D without dampers <= 0.5 D. A suspension that stops
oscillating before a second cycle (stuck leaves) has no measurable D: its verdict says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from pitchroll.base.errors import OptionError
from pitchroll.road import boundary as bnd
from pitchroll.solvers.nonlinear import solve
from pitchroll.solvers.nonlinear_system import contact_system
from pitchroll.vehicles.assembly import AssembledVehicle, assemble
from pitchroll.vehicles.description import WholeVehicle, parse
from pitchroll.vehicles.suspension import elements, is_nonlinear
from pitchroll.vehicles.two_contact import STANDARD_GRAVITY

Array = NDArray[np.float64]

#: Creep speed of the step-down test (Annex II, 4: 5 +- 1 km/h) [m/s].
SPEED_M_S = 5.0 / 3.6
#: Height of the step (Annex II, 4: 80 mm) [m].
STEP_M = 0.080
#: The step's edge, a half cosine this long (the tire's footprint filters it further) [m].
STEP_EDGE_M = 0.02
#: Flat road before the step [m].
BEFORE_STEP_M = 1.0
#: Recorded time after the step [s].
RECORD_S = 8.0
#: The road's return to its first level after the record [s].
PAD_S = 2.0
#: Sample spacing of the test road [m] (3.6 ms at creep speed).
DX_M = 0.005
#: Wheel-hop periods waited after the step before the first extremum counts [-].
SETTLE_CYCLES_HOP = 6.0
#: ... and until the faster modes have decayed by this ratio (within the record) [-].
HOP_DECAY = 1e-3
#: A peak counts while its amplitude exceeds this share of the first one's [-].
OBSERVABLE_FRACTION = 0.02
#: The Directive's limits (Annex II 2.3-2.5).
MAX_FREQUENCY_HZ = 2.0
MIN_DAMPING_RATIO = 0.20
MAX_UNDAMPED_SHARE = 0.50


@dataclass(frozen=True)
class Decay:
    """Frequency and damping measured from one transient (module docstring).

    Attributes
    ----------
    frequency_hz : float
        Observed cycles over their time [Hz] (NaN: fewer than two peaks in one direction).
    damping_ratio_directive : float
        ``ln(A_1 / A_2) / (2 pi)`` [-] (Annex II, 3).
    damping_ratio : float
        The exact ``delta / sqrt(4 pi^2 + delta^2)`` [-].
    settled_m : float
        The level the extrema close on [m].
    peak_time_s, peak_m : ndarray
        The extrema used (both directions) [s, m].
    cycles : float
        Observed cycles.
    """

    frequency_hz: float
    damping_ratio_directive: float
    damping_ratio: float
    settled_m: float
    peak_time_s: Array
    peak_m: Array
    cycles: float


@dataclass(frozen=True)
class Transient:
    """The sprung mass's displacement after the step, one run."""

    time_s: Array
    body_m: Array
    decay: Decay
    eigen_frequency_hz: float
    eigen_damping_ratio: float
    lift_off_fraction: float


@dataclass(frozen=True)
class AnnexIITest:
    """The virtual Annex II test of one axle or axle group.

    Attributes
    ----------
    vehicle, axle : str, int
        The vehicle's name and the axle tested (1-based).
    group : str or None
        The load-sharing group tested with it, if the axle rides on one.
    sprung_mass_kg : float
        M over the axle (group) [kg].
    nonlinear : bool
        The suspension has friction, an air spring or a bump stop.
    with_dampers, without_dampers : Transient
    """

    vehicle: str
    axle: int
    group: str | None
    sprung_mass_kg: float
    nonlinear: bool
    with_dampers: Transient
    without_dampers: Transient
    checks: dict[str, bool] = field(default_factory=dict)

    @property
    def passes(self) -> bool:
        """Every limit of Annex II 2.3-2.5 met."""
        return all(self.checks.values())

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready figures (``--json``), by the glossary's names (``docs/nomenclature.md``;
        the sprung mass's unit in ``units``)."""
        def one(t: Transient) -> dict[str, Any]:
            d = t.decay
            return {"frequency_hz": _num(d.frequency_hz),
                    "damping_ratio_directive": _num(d.damping_ratio_directive),
                    "damping_ratio_exact": _num(d.damping_ratio),
                    "cycles": _num(d.cycles),
                    "eigen_frequency_hz": _num(t.eigen_frequency_hz),
                    "eigen_damping_ratio": _num(t.eigen_damping_ratio),
                    "lift_off_fraction": t.lift_off_fraction}
        return {"vehicle": self.vehicle, "axle": self.axle, "group": self.group,
                "sprung_mass": self.sprung_mass_kg, "nonlinear": self.nonlinear,
                "method": f"step down {STEP_M * 1e3:g} mm at {SPEED_M_S * 3.6:g} km/h "
                          "(Directive 96/53/EC Annex II, 4), nonlinear solver",
                "limits": {"max_frequency_hz": MAX_FREQUENCY_HZ,
                           "min_damping_ratio": MIN_DAMPING_RATIO,
                           "max_undamped_share": MAX_UNDAMPED_SHARE},
                "with_dampers": one(self.with_dampers),
                "without_dampers": one(self.without_dampers),
                "checks": dict(self.checks), "passes": self.passes,
                "units": {"sprung_mass": "kg"}}


def _num(x: float) -> float | None:
    return None if not math.isfinite(x) else float(x)


# ------------------------------------------------------------------ the tested mass
def _whole(value: Any) -> Any:
    """A whole-axle value of a [left, right] pair (their sum), else the value."""
    return None if value is None else (sum(value) if isinstance(value, tuple) else value)


def _mean(value: Any) -> Any:
    return None if value is None else (sum(value) / 2 if isinstance(value, tuple) else value)


_PER_SPRING = ("tire_footprint", "friction_deflection", "air_spring_height", "bump_stop_clearance")


def tested_mass(vehicle: AssembledVehicle, axle: int, *, dampers: bool = True
                 ) -> tuple[WholeVehicle, str | None]:
    """The sprung mass over `axle` (1-based) on its suspension and tires, pitch plane
    (module docstring); over its group and the group's axles if it rides on one. Without
    `dampers` the suspension damping is 0 (friction stays: it is not a damper)."""
    desc = vehicle.description
    if not 1 <= axle <= len(desc.axle):
        raise OptionError(f"--axle: got {axle}; allowed: 1-{len(desc.axle)} "
                          f"({desc.name} has {len(desc.axle)} axles)")
    groups = {g.name: g for g in desc.group}
    target = desc.axle[axle - 1]
    group = groups.get(target.body)
    members = ([i for i, a in enumerate(desc.axle) if a.body == group.name] if group
               else [axle - 1])
    load = sum(float(vehicle.static_load_N[w]) for w in range(len(vehicle.wheel_axle))
               if vehicle.wheel_axle[w] in members)
    unsprung = sum(float(_whole(desc.axle[i].unsprung_mass) or 0.0) for i in members)
    beam = group.mass if group else 0.0
    sprung = load / STANDARD_GRAVITY - unsprung - beam
    if sprung <= 0:
        raise OptionError(f"{desc.source}: axle {axle}: no sprung mass above it "
                          f"(static load {load:g} N)")
    x0 = desc.axle[members[0]].x
    axles = []
    for i in members:
        a = desc.axle[i]
        row: dict[str, Any] = {"body": "test" if group is None else "beam", "x": a.x - x0}
        for key in a.model_dump(exclude_none=True):
            if key in ("body", "x"):
                continue
            row[key] = _mean(getattr(a, key)) if key in _PER_SPRING else _whole(
                getattr(a, key))
        if not dampers and "suspension_damping" in row:
            row["suspension_damping"] = 0.0
        axles.append(row)
    data: dict[str, Any] = {"name": f"{desc.name} axle {axle}", "wheel_paths": 1,
                            "axle": axles}
    body_x = 0.0 if group is None else group.x - x0
    data["body"] = [{"name": "test", "mass": sprung, "x": body_x}]
    if group is not None:
        data["group"] = [{"name": "beam", "body": "test", "x": group.x - x0,
                          "mass": group.mass, "pitch_inertia": group.pitch_inertia,
                          "suspension_stiffness": _whole(group.suspension_stiffness),
                          "suspension_damping": 0.0 if not dampers
                          else _whole(group.suspension_damping)}]
    return parse(data, f"{desc.source}: Annex II test of axle {axle}"), (
        group.name if group else None)


def step_road(n_before: int, n_after: int, dx_m: float) -> Array:
    """The test road [m]: flat, then down by :data:`STEP_M` over a half cosine of
    :data:`STEP_EDGE_M`.

    Examples
    --------
    >>> road = step_road(100, 400, 0.01)
    >>> bool(road[0] == 0), bool(np.isclose(road[-1], -STEP_M)), bool(np.all(np.diff(road) <= 0))
    (True, True, True)
    """
    x = dx_m * np.arange(n_before + n_after) - n_before * dx_m
    ramp = np.clip(x / STEP_EDGE_M, 0.0, 1.0)
    return np.asarray(-STEP_M * 0.5 * (1.0 - np.cos(np.pi * ramp)), dtype=float)


# ------------------------------------------------------------------ measuring
def _extrema(t: Array, y: Array) -> tuple[Array, Array]:
    """Interior extrema of y(t), each refined by the parabola through its three samples."""
    dy = np.diff(y)
    idx = np.flatnonzero(np.sign(dy[:-1]) * np.sign(dy[1:]) < 0) + 1
    times, values = [], []
    h = t[1] - t[0]
    for i in idx:
        a, b, c = y[i - 1], y[i], y[i + 1]
        den = a - 2 * b + c
        off = 0.5 * (a - c) / den if den != 0 else 0.0
        times.append(t[i] + off * h)
        values.append(b - 0.25 * (a - c) * off)
    return np.array(times), np.array(values)


def measure(time_s: Array, body_m: Array, start_s: float) -> Decay:
    """Frequency and damping from the decay after `start_s` [s] (module docstring).

    Examples
    --------
    A body settling 80 mm down at 1.5 Hz with a damping ratio of 0.2:

    >>> t = np.arange(0.0, 5.0, 1e-3)
    >>> zeta, f = 0.2, 1.5
    >>> rate = zeta * 2 * np.pi * f / np.sqrt(1 - zeta**2)  # zeta omega_n
    >>> body = -0.08 + 0.02 * np.exp(-rate * t) * np.cos(2 * np.pi * f * t)
    >>> d = measure(t, body, 0.1)
    >>> round(d.frequency_hz, 3), round(d.damping_ratio, 3), round(d.settled_m, 4)
    (1.5, 0.2, -0.08)
    """
    tp, yp = _extrema(time_s, body_m)
    keep = tp >= start_s
    tp, yp = tp[keep], yp[keep]
    nan = math.nan
    if tp.size < 3:
        return Decay(nan, nan, nan, float(body_m[-1]), tp, yp, 0.0)
    e1, e2, e3 = yp[:3]
    den = e1 + e3 - 2 * e2
    settled = (e1 * e3 - e2**2) / den if den != 0 else float(body_m[-1])
    amp = np.abs(yp - settled)
    n_obs = int(np.argmax(amp < OBSERVABLE_FRACTION * amp[0])) if np.any(
        amp < OBSERVABLE_FRACTION * amp[0]) else amp.size
    tp, yp, amp = tp[:n_obs], yp[:n_obs], amp[:n_obs]
    if tp.size < 3:
        return Decay(nan, nan, nan, settled, tp, yp, 0.0)
    cycles = (tp.size - 1) / 2.0
    frequency = cycles / (tp[-1] - tp[0])
    delta = math.log(amp[0] / amp[2])
    return Decay(frequency_hz=float(frequency),
                 damping_ratio_directive=delta / (2 * math.pi),
                 damping_ratio=delta / math.sqrt(4 * math.pi**2 + delta**2),
                 settled_m=float(settled), peak_time_s=tp, peak_m=yp, cycles=cycles)


def bounce_eigenvalue(vehicle: AssembledVehicle, nonlinear: bool = False
                      ) -> tuple[float, float, float]:
    """The linear model's slowest oscillating mode: damped frequency [Hz], damping ratio
    [-], and the time [s] the faster modes (wheel hop) take to decay by
    :data:`HOP_DECAY` (at least :data:`SETTLE_CYCLES_HOP` of their periods; with a
    `nonlinear` suspension only those periods: the Directive's first cycles, which friction
    damps out faster than the linear part's modes decay)."""
    n = vehicle.M.shape[0]
    Minv = np.linalg.inv(vehicle.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ vehicle.K, -Minv @ vehicle.C]])
    lam = np.linalg.eigvals(A)
    osc = lam[lam.imag > 1e-9]
    if osc.size == 0:
        return math.nan, math.nan, math.nan
    slow = osc[np.argmin(np.abs(osc))]
    others = lam[np.abs(lam) > 1.5 * abs(slow)]
    settle = 0.0
    for mu in others:
        rate = max(-mu.real, 1e-12)
        period = 2 * math.pi / abs(mu.imag) if abs(mu.imag) > 1e-9 else 0.0
        settle = max(settle, SETTLE_CYCLES_HOP * period,
                     0.0 if nonlinear else math.log(1 / HOP_DECAY) / rate)
    return float(slow.imag / (2 * math.pi)), float(-slow.real / abs(slow)), settle


def transient(desc: WholeVehicle, *, speed_m_s: float = SPEED_M_S,
              dx_m: float = DX_M) -> Transient:
    """Drive `desc` (a :func:`tested_mass`) off the step; its body's displacement and the
    decay measured."""
    v = assemble(desc, checked=False)
    system = contact_system(
        v.M, v.C, v.K, tire_stiffness=v.tire_stiffness_N_m, tire_damping=v.tire_damping_Ns_m,
        static_load_N=v.static_load_N, contact_matrix=v.contact_rows, tires_included=True,
        suspension=elements(v))
    n_before = int(round(BEFORE_STEP_M / dx_m))
    n_after = int(math.ceil(RECORD_S * speed_m_s / dx_m))
    road = step_road(n_before, n_after, dx_m)[None, :]
    n_data = road.shape[1]
    # the road returns to its start level after the record (only the solver's start, a
    # few samples before the first, lies on that return: nothing recorded does)
    pad = int(math.ceil(PAD_S * speed_m_s / dx_m))
    tracks = bnd.extend(road, bnd.transform_length(n_data, pad), dx_m)
    feet = np.asarray(v.wheel_footprint_m, dtype=float)
    sol = solve(system, tracks, dx_m, speed_m_s, contact_track=np.zeros(v.n_wheels, int),
                contact_offset_m=np.asarray(v.wheel_x_m, dtype=float), footprint_m=feet,
                periodic=False, n_data=n_data, first_sample=0, record_states=True)
    assert sol.states is not None
    body = sol.states[0]  # the test body's bounce: its first coordinate
    time = (dx_m * np.arange(n_data) - n_before * dx_m) / speed_m_s
    f_bounce, zeta, settle_s = bounce_eigenvalue(v, is_nonlinear(desc))
    last_wheel = float(np.max(v.wheel_x_m) + np.max(feet) / 2 + STEP_EDGE_M)
    # the fast modes die out, but at least three bounce cycles stay in the record
    room = RECORD_S - 3.0 / f_bounce if math.isfinite(f_bounce) else 0.0
    start = last_wheel / speed_m_s + max(0.0, min(settle_s, room))
    return Transient(time_s=time, body_m=np.asarray(body, dtype=float),
                     decay=measure(time, body, start), eigen_frequency_hz=f_bounce,
                     eigen_damping_ratio=zeta,
                     lift_off_fraction=float(np.max(sol.lift_off_fraction)))


def load_tested(spec: str) -> AssembledVehicle:
    """The vehicle file or preset `spec` for the test: a whole vehicle, assembled; a
    two-contact parameter set is refused as such in one line (loading it without a model
    would ask for a ``--model``, an option the test does not have)."""
    from pitchroll.vehicles.loading import is_whole_vehicle, load

    return whole_vehicle(load(spec, model=None if is_whole_vehicle(spec) else "quarter"), spec)


def whole_vehicle(vehicle: AssembledVehicle, spec: str) -> AssembledVehicle:
    """`vehicle` if it is a whole vehicle; a two-contact parameter set is refused (one line)."""
    if vehicle.two_contact is not None:
        raise OptionError(f"{spec}: a two-contact parameter set; the test takes a whole "
                          "vehicle (file or preset of `pitchroll vehicle list`)")
    return vehicle


def tested_axles(vehicle: AssembledVehicle) -> list[int]:
    """The axles (1-based) with a suspension of their own, and the first axle of each
    load-sharing group: one test per suspension."""
    desc = vehicle.description
    seen: set[str] = set()
    out: list[int] = []
    groups = {g.name for g in desc.group}
    for i, a in enumerate(desc.axle):
        if a.body in groups:
            if a.body in seen:
                continue
            seen.add(a.body)
        out.append(i + 1)
    return out


def run(vehicle: AssembledVehicle | WholeVehicle, axle: int = 1,
        where: str | None = None) -> AnnexIITest:
    """The virtual Annex II test of `axle` (1-based): with and without dampers, the
    verdict (module docstring). `where` (the file or preset given) names the vehicle in a
    refusal; by default its name."""
    v = vehicle if isinstance(vehicle, AssembledVehicle) else assemble(vehicle)
    desc_on, group = tested_mass(v, axle, dampers=True)
    desc_off, _ = tested_mass(v, axle, dampers=False)
    try:
        on = transient(desc_on)
        off = transient(desc_off)
    except OptionError as exc:  # the sub-grid's limit, said of the axle and its fields
        if "integrator's sub-grid" not in str(exc):
            raise
        raise OptionError(
            f"{where or v.description.name}: axle {axle}: too stiff to integrate at the test's "
            f"{SPEED_M_S * 3.6:g} km/h ({exc}); check its suspension_stiffness, "
            "suspension_damping, tire_stiffness, tire_damping and unsprung_mass") from None
    f_on, d_on = on.decay.frequency_hz, on.decay.damping_ratio_directive
    d_off = off.decay.damping_ratio_directive
    checks = {
        "frequency_at_most_2.0_hz": bool(math.isfinite(f_on) and f_on <= MAX_FREQUENCY_HZ),
        "damping_above_20_percent": bool(math.isfinite(d_on) and d_on > MIN_DAMPING_RATIO),
        # no second cycle without dampers: the decay is too fast to measure (a failure)
        "undamped_at_most_half": bool(math.isfinite(d_on) and math.isfinite(d_off)
                                      and d_off <= MAX_UNDAMPED_SHARE * d_on),
    }
    return AnnexIITest(vehicle=v.description.name, axle=axle, group=group,
                       sprung_mass_kg=float(desc_on.body[0].mass),
                       nonlinear=is_nonlinear(desc_on), with_dampers=on,
                       without_dampers=off, checks=checks)
