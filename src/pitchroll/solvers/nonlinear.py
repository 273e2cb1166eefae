"""Wheel lift-off: the time-domain model with tires that push but cannot pull.

The system (the structure, its tires and Eq N1) is :mod:`pitchroll.solvers.nonlinear_system`;
each contact's road and the compiled RK4 loop are :mod:`pitchroll.solvers.nonlinear_integrator`.
This module drives them over the road (:func:`solve`) and builds the result.

Steady state (``periodic``, ``closed``). Starting from rest, the vehicle first drives
the last stretch of the loop in which its slowest mode decays by 1e-12 (or whole loops
when the loop is shorter), then drives whole loops until the state at a loop's end
repeats the state at its start to :data:`PERIODIC_TOLERANCE`: the motion that differs,
measured by its energy with the tires on (``(dv^T M dv + dq^T K dq) / 2``), at most
PERIODIC_TOLERANCE^2 times the tires' static strain energy ``sum W_j^2 / (2 k_j)`` (a
tire-force amplitude of about 1e-9 of the static load). The last loop is reported.
With moderate lift-off the response repeats after one loop (an ISO 8608 class D road at
80 km/h, wheels in the air 23 % of the time). Wheels that bounce much of the time
(class E and rougher at 80 km/h, the Belgian block) make an impact oscillator whose
response can be subharmonic or chaotic (the 2 and 4 in RMS courses at 80 km/h): no loop
repeats the one before. After :data:`MAX_PERIODS` loops the statistics are then pooled
over the last :data:`STATISTICS_LOOPS` loops, or over as many as cover
:data:`STATISTICS_TIME_S` of travel on a short loop (those loops driven in addition), the
histories are those of the last loop,
and a warning says so, with the loop-to-loop spread of DLC. In that regime the force
history depends on every detail (of the road, of the step), and only its statistics
mean something: DLC to about 1 % (measured over step sizes).

``lead-in``: as :mod:`pitchroll.solvers.timedomain`: the vehicle starts from rest in static
equilibrium on the flat road just before the first sample (:data:`N_BEFORE` samples plus
a footprint before it) and the statistics exclude the lead-in.

Limits: the footprint is a fixed moving average (the contact patch does not change with
the load, the tire does not bounce on a changing patch), the tire force is a linear
spring-damper in compression. The suspensions are linear unless the description gives
them leaf friction, air springs or bump stops (:mod:`pitchroll.vehicles.suspension`, whole
vehicles only): those act through ``- H^T f`` in Eq N1, the friction force integrated with
the state by the same RK4 steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pitchroll.base.errors import OptionError
from pitchroll.base.result import CONTACT_LABELS, Result
from pitchroll.road import boundary as bnd
from pitchroll.road.profile import RoadProfile
from pitchroll.solvers import road_setup
from pitchroll.solvers.nonlinear_integrator import _drive_elements, contact_road, substeps_for
from pitchroll.solvers.nonlinear_system import ContactSystem, contact_system, vehicle_system
from pitchroll.vehicles import tire
from pitchroll.vehicles.suspension import AIR_SPRING_EXPONENT
from pitchroll.vehicles.suspension import elements as suspension_elements
from pitchroll.vehicles.two_contact import Vehicle

FArray = NDArray[np.float64]

#: A loop repeats when its end state differs from its start by this tire-force ratio [-].
PERIODIC_TOLERANCE = 1e-9
#: Loops whose DLC differ by less than this share of it [-] are as good as one repeating:
#: statistics pooled over them get no warning (the conditioning record still says how many
#: loops were pooled and the residual).
POOLED_SPREAD_NOTED = 1e-3
#: Loops driven at most, after the warm-up, in search of the periodic steady state.
MAX_PERIODS = 8
#: Loops pooled in the statistics when none repeats (a bouncing wheel's response can be
#: subharmonic or chaotic: then no loop repeats the one before).
STATISTICS_LOOPS = 4
#: ... but at least this much travel time [s] (a 10 m loop at 30 km/h lasts 1.2 s).
STATISTICS_TIME_S = 60.0
#: Amplitude ratio the start-up transient decays to in the warm-up before the loops [-].
WARM_UP_DECAY = 1e-12
#: Largest (friction rate) x (RK4 step) of a leaf spring's friction force [-]: its decay
#: rate |d'| / beta times the step (RK4 is stable to 2.78 on a real decay).
FRICTION_THETA = 0.5
#: Flat-road samples the vehicle starts on before the first sample (``lead-in``).
N_BEFORE = 16


# ---------------------------------------------------------------------------- the solver
@dataclass(frozen=True)
class Solution:
    """Total tire forces over the window, their statistics and how they were found.

    Attributes
    ----------
    total_force_N, rate_N_per_s : ndarray, shape (n_contacts, n_window)
        Total tire force F >= 0 [N] and its rate dF/dt [N/s] at each sample of the window
        (of the last loop for the periodic boundaries).
    force_std_N, rate_std_N_per_s : ndarray, shape (n_contacts,)
        Standard deviations of F - W [N] and of dF/dt [N/s]: over the window, or pooled
        over the last loops when no loop repeated (:data:`STATISTICS_LOOPS`,
        :data:`STATISTICS_TIME_S`).
    lift_off_fraction : ndarray, shape (n_contacts,)
        Share of the same samples with F = 0 [-].
    loop_force_std_N : ndarray, shape (n_loops, n_contacts)
        std(F - W) of each loop in the statistics [N].
    substeps : int
        RK4 steps per sample.
    periods : int
        Loops driven after the warm-up (0 for ``lead-in``).
    residual : float
        The last loop's start-end mismatch as a tire-force ratio (NaN for ``lead-in``).
    converged : bool
        The periodic steady state was reached to :data:`PERIODIC_TOLERANCE`.
    states : ndarray or None, shape (2 n + n_elements, n_window)
        q, q' and the suspension elements' friction forces s [N] (Eq S1 of
        :mod:`pitchroll.vehicles.suspension`) at each sample (``record_states=True`` only).
    """

    total_force_N: FArray
    rate_N_per_s: FArray
    force_std_N: FArray
    rate_std_N_per_s: FArray
    lift_off_fraction: FArray
    loop_force_std_N: FArray
    substeps: int
    periods: int
    residual: float
    converged: bool
    states: FArray | None = field(default=None)

    @property
    def loops_in_statistics(self) -> int:
        """Loops pooled in the statistics (1 when the response repeats)."""
        return int(self.loop_force_std_N.shape[0])



def solve(
    system: ContactSystem,
    tracks_m: ArrayLike,
    dx_m: float,
    speed_m_s: float,
    *,
    contact_track: ArrayLike,
    contact_offset_m: ArrayLike,
    footprint_m: ArrayLike,
    periodic: bool,
    n_data: int | None = None,
    first_sample: int = 0,
    substeps: int | None = None,
    record_states: bool = False,
    split: bool = True,
) -> Solution:
    """Drive a :class:`ContactSystem` over a road with the no-tension contact law.

    The generic core: the two-contact models (:func:`simulate`) and assembled whole
    vehicles call it alike.

    Parameters
    ----------
    system : ContactSystem
    tracks_m : array_like, shape (n_tracks, n)
        One period of each conditioned track [m]: the loop (``periodic``/``closed``), or
        the track followed by its return to zero and flat pad (``lead-in``,
        :func:`pitchroll.road.boundary.extend`).
    dx_m, speed_m_s : float
        Sample spacing [m], speed [m/s].
    contact_track, contact_offset_m, footprint_m : array_like, shape (n_contacts,)
        Per contact: track row (0-based), distance behind the first contact [m],
        footprint [m].
    periodic : bool
        True: periodic steady state, statistics over the whole period. False: start from
        rest before the first sample, statistics over samples ``first_sample`` to
        ``n_data`` of the measured road.
    n_data : int, optional
        Measured samples at the start of `tracks_m` (``lead-in``; default all).
    first_sample : int
        First sample of the window (``lead-in``).
    substeps : int, optional
        RK4 steps per sample (default :func:`substeps_for`).
    record_states : bool
        Keep q and q' at the samples.
    split : bool
        Split the steps in which a tire leaves or touches the road at the crossing
        (default; False only to measure what the splitting buys).
    """
    z = np.atleast_2d(np.asarray(tracks_m, dtype=float))
    n = z.shape[1]
    nc = system.n_contacts
    track = np.asarray(contact_track, dtype=int).reshape(-1)
    offset = np.asarray(contact_offset_m, dtype=float).reshape(-1)
    foot = np.broadcast_to(np.asarray(footprint_m, dtype=float), (nc,))
    if track.shape != (nc,) or offset.shape != (nc,):
        raise OptionError(f"nonlinear: {nc} contacts need {nc} tracks and offsets")
    if np.any((track < 0) | (track >= z.shape[0])):
        raise OptionError(f"nonlinear: contact tracks must lie in [0, {z.shape[0]}), "
                          f"got {track.tolist()}")
    if not (math.isfinite(speed_m_s) and speed_m_s > 0):
        raise OptionError(f"speed must be a number > 0, got {speed_m_s!r}")
    s_count = substeps_for(system, dx_m, speed_m_s) if substeps is None else int(substeps)
    els = system.suspension
    if substeps is None and els is not None and np.any(els.friction_N > 0):
        # the friction force's own rate |d'| / beta (Eq S1 of pitchroll.vehicles.suspension),
        # |d'| bounded by twice the road's fastest slope times the speed
        beta = float(np.min(els.friction_deflection_m[els.friction_N > 0]))
        slope = float(np.max(np.abs(np.diff(z, axis=-1)))) / dx_m
        friction_rate = 2.0 * slope * speed_m_s / beta
        s_count = max(s_count, math.ceil(friction_rate * dx_m / speed_m_s / FRICTION_THETA - 1e-12))
    if s_count < 1:
        raise OptionError(f"nonlinear: substeps must be >= 1, got {substeps!r}")
    from pitchroll.base.limits import check_samples

    check_samples(n * 2 * s_count, f"nonlinear: the integrator's sub-grid ({n} samples x "
                  f"{2 * s_count} points, {s_count} RK4 steps per sample at this speed)",
                  OptionError)
    road = contact_road(z, dx_m, speed_m_s, track, offset, foot, s_count)
    M = system.mass
    Minv = np.linalg.inv(M)
    G = np.ascontiguousarray(system.contact_matrix)
    AK = np.ascontiguousarray(Minv @ system.stiffness)
    AC = np.ascontiguousarray(Minv @ system.damping)
    P = np.ascontiguousarray(Minv @ G.T)
    kt = np.ascontiguousarray(system.tire_stiffness)
    ct = np.ascontiguousarray(system.tire_damping)
    W = np.ascontiguousarray(system.static_load_N)
    ndof = M.shape[0]
    h_sub = dx_m / speed_m_s / s_count
    q = np.zeros(ndof)
    v = np.zeros(ndof)
    empty = np.zeros((nc, 0))
    no_states = np.zeros((ndof, 0))
    if els is None:
        H = np.zeros((0, ndof))
        par = [np.zeros(0)] * 7
    else:
        H = np.ascontiguousarray(els.deflection_rows)
        par = [np.ascontiguousarray(a, dtype=float) for a in (
            els.friction_N, els.friction_deflection_m, els.linear_stiffness_N_m,
            els.air_height_m, els.bump_stiffness_N_m, els.bump_clearance_m)]
    PH = np.ascontiguousarray(Minv @ H.T)
    ne = H.shape[0]
    sf = np.zeros(ne)  # friction forces (Eq S1), from rest: none
    no_friction = np.zeros((ne, 0))
    s_rec: list[FArray] = []

    def drive(start: int, n_run: int, n_skip: int, n_rec: int) -> tuple[FArray, FArray,
                                                                           FArray, FArray]:
        force = np.empty((nc, n_rec)) if n_rec else empty
        rate = np.empty((nc, n_rec)) if n_rec else empty
        n_states = n_rec if record_states else 0
        q_out = np.empty((ndof, n_states)) if n_states else no_states
        v_out = np.empty((ndof, n_states)) if n_states else no_states
        s_out = np.empty((ne, n_states)) if n_states else no_friction
        _drive_elements(q, v, AK, AC, P, G, kt, ct, W, road.z_m, road.dz_m_per_s,
                        road.ddz_m_per_s2, int(start), int(n_run), int(n_skip), int(s_count),
                        float(h_sub), force, rate, q_out, v_out, bool(split), H, PH, par[0],
                        par[1], par[2], par[3], float(AIR_SPRING_EXPONENT), par[4], par[5],
                        sf, s_out)
        s_rec[:] = [s_out]
        return force, rate, q_out, v_out

    periods = 0
    residual = float("nan")
    converged = True
    pooled: list[FArray] = []
    if periodic:
        _, K_on = system.with_tires()
        e_ref = float(np.sum(W**2 / (2.0 * kt)))
        sigma = system.slowest_decay_rate()
        if sigma <= 0:
            raise OptionError(
                "the vehicle has an undamped mode (all damping zero?); no periodic steady "
                "state is reached: give it some damping"
            )
        # warm-up from rest: the slowest mode decays by WARM_UP_DECAY, ending at sample 0
        warm = int(math.ceil(speed_m_s * math.log(1.0 / WARM_UP_DECAY) / sigma / dx_m))
        n_stat = max(STATISTICS_LOOPS,
                     math.ceil(STATISTICS_TIME_S * speed_m_s / (n * dx_m) - 1e-9))
        max_loops = MAX_PERIODS + n_stat - STATISTICS_LOOPS
        from pitchroll.base.progress import bar

        # the bar counts the warm-up as one step, then the loops (at most max_loops; it
        # ends early when a loop repeats)
        with bar(max_loops + 1, "nonlinear", unit="step") as shown:
            shown.set_postfix_str("warm-up", refresh=False)
            drive((-warm) % n, warm, warm, 0)
            shown.update(1)
            converged = False
            while periods < max_loops:
                q0, v0, sf0 = q.copy(), v.copy(), sf.copy()
                force, rate, q_out, v_out = drive(0, n, 0, n)
                periods += 1
                pooled.append(_moments(force, rate, W))
                dq, dv = q - q0, v - v0
                energy = 0.5 * float(dv @ M @ dv + dq @ K_on @ dq)
                if els is not None:  # the stuck leaves' energy (Eq S2) of the friction's change
                    stuck = els.stuck_stiffness_N_m()
                    energy += 0.5 * float(np.sum((sf - sf0) ** 2 / np.where(stuck > 0, stuck,
                                                                             np.inf)))
                residual = math.sqrt(max(energy, 0.0) / e_ref)
                shown.set_postfix_str(f"residual {residual:.1e}", refresh=False)
                shown.update(1)
                if residual <= PERIODIC_TOLERANCE:
                    converged = True
                    break
        pooled = pooled[-1:] if converged else pooled[-n_stat:]
    else:
        n_meas = n if n_data is None else int(n_data)
        before = N_BEFORE + int(math.ceil(float(np.max(foot)) / dx_m))
        if before >= n - n_meas:
            raise OptionError("nonlinear: the flat pad after the data is too short to start on")
        force, rate, q_out, v_out = drive(n - before, before + n_meas, before + first_sample,
                                          n_meas - first_sample)
        pooled.append(_moments(force, rate, W))
    m = np.array(pooled)  # (loops, 5, n_contacts): per loop mean/var of F - W and rate, lift
    mean = m.mean(axis=0)
    # pooled over equal loops: var = mean(var_i + mu_i^2) - mean(mu_i)^2 (one loop: var_1)
    f_var = mean[1] + (m[:, 0] ** 2).mean(axis=0) - mean[0] ** 2
    r_var = mean[3] + (m[:, 2] ** 2).mean(axis=0) - mean[2] ** 2
    states = np.vstack([q_out, v_out, *s_rec]) if record_states else None
    return Solution(
        total_force_N=force,
        rate_N_per_s=rate,
        force_std_N=np.sqrt(np.maximum(f_var, 0.0)),
        rate_std_N_per_s=np.sqrt(np.maximum(r_var, 0.0)),
        lift_off_fraction=np.asarray(mean[4], dtype=float),
        loop_force_std_N=np.sqrt(m[:, 1]),
        substeps=s_count,
        periods=periods,
        residual=residual,
        converged=converged,
        states=states,
    )


def _moments(force: FArray, rate: FArray, static: FArray) -> FArray:
    """Per contact: mean and variance of F - W [N, N^2] and of dF/dt, and the share of
    samples with F = 0, shape (5, n_contacts)."""
    dynamic = force - static[:, None]
    return np.array([dynamic.mean(axis=1), dynamic.var(axis=1), rate.mean(axis=1),
                     rate.var(axis=1), np.mean(force <= 0.0, axis=1)])


# ---------------------------------------------------------------------------- public entry
def _footprints(vehicle: Any, n_contacts: int, footprint_m: Any) -> tuple[float, ...]:
    """Per-contact footprints [m]: the argument, else the vehicle's ``tire_footprint``,
    else :data:`pitchroll.vehicles.tire.DEFAULT_FOOTPRINT_M`."""
    if footprint_m is not None:
        value: Any = footprint_m
        where = "footprint_m"
    else:
        value = getattr(vehicle, "tire_footprint", tire.DEFAULT_FOOTPRINT_M)
        where = "vehicle field 'tire_footprint'"
    values = np.atleast_1d(np.asarray(value, dtype=object)).tolist()
    if len(values) == 1:
        values = values * n_contacts
    if len(values) < n_contacts:
        raise OptionError(f"{where}: one footprint or one per contact ({n_contacts}), "
                          f"got {value!r}")
    return tuple(tire.check_footprint(x, where) for x in values[:n_contacts])


def planned_steps(vehicle: Any, model: str | None, n_samples: float, dx_m: float,
                  speed_m_s: float, periodic: bool = True) -> tuple[float, int]:
    """RK4 steps :func:`solve` takes on a road of `n_samples` samples when its first loop
    repeats (the boundary's loop is within a few samples of the profile's), and the
    system's degrees of freedom: the work of one solve, for an estimate made before it
    starts (:func:`pitchroll.base.limits.check_work`).

    On a periodic boundary the warm-up from rest drives until the slowest mode has decayed
    by :data:`WARM_UP_DECAY`, ``v ln(1 / WARM_UP_DECAY) / sigma`` of road whatever the
    profile's length (for a whole vehicle with a slow mode, most of the work), then at least
    one loop; each sample takes :func:`substeps_for` steps. More loops (no repeat yet) and
    a leaf's friction (more substeps on steep roads) only add: the count errs towards
    running. ``lead-in``: the samples once.

    Parameters
    ----------
    vehicle : Vehicle, AssembledVehicle or WholeVehicle
    model : {"axle", "bicycle", "quarter"} or None
        The seed's model of a two-contact :class:`Vehicle`; None for a whole vehicle.
    n_samples : float
        Samples of the loop (or the record) [samples].
    dx_m, speed_m_s : float
        Sample spacing [m] and speed [m/s].
    periodic : bool

    Returns
    -------
    steps : float
    dof : int
    """
    tc = getattr(vehicle, "two_contact", None)  # the one description of a seed's model
    if tc is not None:
        vehicle, model = tc.vehicle, tc.model
    if model is None or model == "vehicle":
        from pitchroll.solvers import multibody as mb

        v = mb.as_assembled(vehicle)
        system = contact_system(
            v.M, v.C, v.K, tire_stiffness=v.tire_stiffness_N_m,
            tire_damping=v.tire_damping_Ns_m, static_load_N=v.static_load_N,
            contact_matrix=v.contact_rows, tires_included=True,
            suspension=suspension_elements(v))
    else:
        system = vehicle_system(vehicle, model)
    sub = substeps_for(system, dx_m, speed_m_s)
    samples = float(n_samples)
    if periodic:
        sigma = system.slowest_decay_rate()
        if sigma > 0:
            samples += math.ceil(speed_m_s * math.log(1.0 / WARM_UP_DECAY) / sigma / dx_m)
    return sub * samples, int(system.mass.shape[0])


def planned_seconds(vehicle: Any, model: str | None, profiles: Any, speeds_m_s: Any,
                    points_per_speed: float = 1.0, periodic: bool = True) -> float:
    """Estimated seconds of the solves of `vehicle` on each of `profiles` at each of
    `speeds_m_s`, `points_per_speed` each (a sweep's grid): :func:`planned_steps` at
    :func:`pitchroll.base.limits.step_seconds`."""
    from pitchroll.base.limits import step_seconds

    total = 0.0
    for road in profiles:
        for speed in speeds_m_s:
            steps, dof = planned_steps(vehicle, model, road.n_samples, road.dx_m, speed,
                                       periodic=periodic)
            total += points_per_speed * step_seconds(steps, dof)
    return total


def simulate(
    profile: RoadProfile,
    vehicle: Vehicle,
    model: str,
    speed_m_s: float,
    *,
    spacing_m: float | None = None,
    boundary: str = bnd.DEFAULT_BOUNDARY,
    lead_in_m: float | None = None,
    histories: bool = True,
    footprint_m: float | None = None,
    substeps: int | None = None,
) -> Result:
    """Tire forces with wheel lift-off (same arguments as
    :func:`pitchroll.solvers.spectral.analyze`).

    Parameters
    ----------
    profile : RoadProfile
        Two tracks for ``axle``; the first track for ``bicycle`` and ``quarter``.
    vehicle : Vehicle
    model : {"axle", "bicycle", "quarter"}
    speed_m_s : float
        Speed [m/s].
    spacing_m : float, optional
        Contact spacing l of the bicycle model [m].
    boundary : {"closed", "lead-in", "periodic"}
        See :mod:`pitchroll.road.boundary`; periodic steady state for ``closed`` and
        ``periodic`` (module docstring), start from rest for ``lead-in``.
    lead_in_m : float, optional
        Override the lead-in excluded from the statistics [m].
    histories : bool
        Keep the force histories: ``force_N`` is the total force minus the static load
        [N] (its ``load`` in :meth:`Result.histories` the total force).
    footprint_m : float, optional
        Tire footprint of every contact [m]; default the vehicle's ``tire_footprint``
        (:data:`pitchroll.vehicles.tire.DEFAULT_FOOTPRINT_M` if it has none); 0: point contact.
    substeps : int, optional
        RK4 steps per sample (default from the model's fastest mode, :func:`substeps_for`).

    Returns
    -------
    Result
        ``solver="nonlinear"``, with ``lift_off_fraction`` per contact.

    Examples
    --------
    Where the tires never leave a smooth road the contact is linear, and the answer is the
    spectral solver's (to the integrator's error):

    >>> from pitchroll.road.synthetic import synthesize
    >>> from pitchroll.solvers import spectral
    >>> from pitchroll.vehicles.two_contact import preset
    >>> road = synthesize(100.0, 0.1, iso_class="A", seed=7)
    >>> v = preset("seed-truck-axle")
    >>> lifted = simulate(road, v, "quarter", 20.0)
    >>> lifted.lift_off_fraction.tolist()
    [0.0]
    >>> exact = spectral.analyze(road, v, "quarter", 20.0)
    >>> bool(np.allclose(lifted.force_std_N, exact.force_std_N, rtol=1e-3))
    True
    """
    st = road_setup.setup_time_domain(
        profile, vehicle, model, speed_m_s, solver="nonlinear", spacing_m=spacing_m,
        boundary=boundary, lead_in_m=lead_in_m,
    )
    system = vehicle_system(vehicle, model)
    nc = system.n_contacts
    foot = _footprints(vehicle, nc, footprint_m)
    if footprint_m is not None and hasattr(vehicle, "tire_footprint"):
        # the result's vehicle records the footprint used, as the spectral solver's does
        vehicle = vehicle.with_values(tire_footprint=(foot * 2)[:2])
    if model == "quarter":
        track, offset = [0], [0.0]
    elif model == "axle":
        track, offset = [0, 1], [0.0, 0.0]
    else:
        track, offset = [0, 0], [0.0, float(spacing_m or 0.0)]
    tracks = st.tracks
    if not st.periodic:
        pad = road_setup.pad_samples([vehicle], model, speed_m_s, st.dx_m)
        n_ext = bnd.transform_length(st.n_samples, pad)
        tracks = bnd.extend(st.tracks, n_ext, st.dx_m)
    sol = solve(
        system, tracks, st.dx_m, speed_m_s, contact_track=track, contact_offset_m=offset,
        footprint_m=foot, periodic=st.periodic, n_data=st.n_samples,
        first_sample=st.first_sample, substeps=substeps,
    )
    return _result(st, vehicle, system, speed_m_s, sol, foot, profile.history, histories)


def simulate_vehicle(
    profile: RoadProfile,
    vehicle: Any,
    speed_m_s: float,
    *,
    boundary: str = bnd.DEFAULT_BOUNDARY,
    lead_in_m: float | None = None,
    histories: bool = True,
    footprint_m: float | None = None,
    substeps: int | None = None,
) -> Result:
    """A whole vehicle (:mod:`pitchroll.vehicles.assembly`) with wheel lift-off; the same arguments
    as :func:`pitchroll.solvers.multibody.analyze`.

    The assembled M, C, K (tires included, taken out here), each wheel's contact row,
    tire, static load, track, distance behind the first axle and footprint go to
    :func:`solve`; conditioning, lead-in and pad are those of :mod:`pitchroll.solvers.multibody`.

    Parameters
    ----------
    profile : RoadProfile
        One track (``wheel_paths = 1``) or two (left, right).
    vehicle : AssembledVehicle or WholeVehicle
    speed_m_s : float
        Speed [m/s].
    boundary : {"closed", "lead-in", "periodic"}
    lead_in_m : float, optional
        Override the lead-in excluded from the statistics [m] (``lead-in`` only).
    histories : bool
        Keep the force histories (total force minus static load) [N].
    footprint_m : float, optional
        Tire footprint of every wheel [m] (default each axle's ``tire_footprint``).
    substeps : int, optional
        RK4 steps per sample (default :func:`substeps_for`).

    Returns
    -------
    Result
        ``solver="nonlinear"``, ``model="vehicle"``, with ``lift_off_fraction`` per wheel.
    """
    from pitchroll.solvers import multibody as mb
    v = mb.as_assembled(vehicle)
    st = mb.setup(profile, v, speed_m_s, boundary=boundary, lead_in_m=lead_in_m)
    feet = tuple(float(f) for f in mb.footprints(v, footprint_m))
    system = contact_system(
        v.M, v.C, v.K, tire_stiffness=v.tire_stiffness_N_m, tire_damping=v.tire_damping_Ns_m,
        static_load_N=v.static_load_N, contact_matrix=v.contact_rows, tires_included=True,
        suspension=suspension_elements(v),
    )
    tracks = st.tracks
    if not st.periodic:
        pad = mb.pad_samples([v], speed_m_s, st.dx_m)
        tracks = bnd.extend(st.tracks, bnd.transform_length(st.n_samples, pad), st.dx_m)
    sol = solve(
        system, tracks, st.dx_m, speed_m_s,
        contact_track=np.asarray(v.wheel_track, dtype=int) - 1,
        contact_offset_m=np.asarray(v.wheel_x_m, dtype=float), footprint_m=feet,
        periodic=st.periodic, n_data=st.n_samples, first_sample=st.first_sample,
        substeps=substeps,
    )
    contacts = (tuple(v.wheel_labels), tuple(float(x) for x in v.wheel_x_m),
                tuple(int(t) for t in v.wheel_track))
    return _result(st, v, system, speed_m_s, sol, feet, profile.history, histories, contacts)




def _result(
    st: bnd.Setup,
    vehicle: Any,
    system: ContactSystem,
    speed_m_s: float,
    sol: Solution,
    foot: tuple[float, ...],
    history: tuple[str, ...],
    histories: bool,
    contacts: tuple[tuple[str, ...], tuple[float, ...], tuple[int, ...]] | None = None,
) -> Result:
    """Assemble the :class:`Result`, with its warnings; `contacts` (labels, offsets [m],
    1-based tracks) for a whole vehicle, else those of the two-contact model."""
    from pitchroll.base import bandwidth as bw
    static = system.static_load_N
    dynamic = sol.total_force_N - static[:, None]
    x = np.asarray(st.x0_m + st.dx_m * np.arange(st.first_sample, st.n_samples), dtype=float)
    _, K_on = system.with_tires()
    hop = bw.wheel_hop_hz(system.mass, K_on)
    notes: list[str] = []
    band_hz = tire.bandwidth_hz(speed_m_s, st.dx_m)
    if bw.is_band_limited(band_hz, hop, st.dx_m, min(foot)):
        notes.append(bw.message(st.source, st.dx_m, speed_m_s, band_hz, hop))
    if contacts is None:
        contacts = (CONTACT_LABELS[st.model],
                    (0.0,) if st.model == "quarter" else (0.0, float(st.spacing_m or 0.0)),
                    (1,) if st.model == "quarter" else ((1, 2) if st.model == "axle"
                                                        else (1, 1)))
    labels, offsets, track_numbers = contacts
    if not sol.converged and (note := _pooled_note(st.source, speed_m_s, sol, static, labels)):
        notes.append(note)
    recorded = tuple(_warn(line) for line in notes)
    steps = list(st.steps)
    if st.periodic:
        steps.append(f"nonlinear: {sol.periods} loop(s) after the warm-up, residual "
                     f"{sol.residual:.1e} (tolerance {PERIODIC_TOLERANCE:g}), statistics "
                     f"over {sol.loops_in_statistics} loop(s)")
    steps.append(f"nonlinear: RK4, {sol.substeps} step(s) per sample")
    return Result(
        solver="nonlinear",
        model=st.model,
        boundary=st.boundary,
        speed_m_s=float(speed_m_s),
        spacing_m=st.spacing_m,
        vehicle=vehicle,
        static_load_N=np.asarray(static, dtype=float),
        force_std_N=sol.force_std_N,
        rate_std_N_per_s=sol.rate_std_N_per_s,
        window_m=(float(x[0]), float(x[-1])),
        distance_m=x if histories else None,
        force_N=dynamic if histories else None,
        rate_N_per_s=sol.rate_N_per_s if histories else None,
        source=st.source,
        conditioning=(*history, *steps),
        lead_in_m=st.lead_in_m,
        contact_labels=labels,
        contact_offset_m=offsets,
        contact_track=track_numbers,
        footprint_m=foot,
        dx_m=float(st.dx_m),
        wheel_hop_hz=hop,
        lift_off_fraction=sol.lift_off_fraction,
        warnings=recorded,
        extras={"nonlinear": {"substeps": sol.substeps, "periods": sol.periods,
                              "converged": sol.converged,
                              "loops_in_statistics": sol.loops_in_statistics,
                              "periodic_residual": None if math.isnan(sol.residual)
                              else sol.residual,
                              "periodic_tolerance": PERIODIC_TOLERANCE}},
    )


def _pooled_note(source: str, speed_m_s: float, sol: Solution, static_N: FArray,
                 labels: tuple[str, ...]) -> str:
    """The warning for statistics pooled over loops that never repeat.

    The spread of the loops' DLC, (max - min) / mean over the loops, and the pooled value's
    standard error, std / sqrt(k) / mean, are relative to each contact's mean DLC and so are
    taken over the contacts whose DLC is not 0. A contact whose F - W never varies in any loop
    (a wheel in the air for the whole record: F = 0) has no relative spread; it is named
    instead, and the figures are never NaN. When every varying contact's loops differ by
    less than :data:`POOLED_SPREAD_NOTED` and none is in the air throughout, the pooled
    values are as good as a repeating loop's and there is nothing to warn about: "".

    Parameters
    ----------
    source : str
        The profile's name.
    speed_m_s : float
        Speed [m/s].
    sol : Solution
        The solver's answer (``loop_force_std_N``: std(F - W) per loop and contact [N]).
    static_N : ndarray, shape (n_contacts,)
        Static loads W [N].
    labels : tuple of str
        The contacts' names.
    """
    loop_dlc = sol.loop_force_std_N / static_N
    mean_dlc = loop_dlc.mean(axis=0)
    k = loop_dlc.shape[0]
    varies = mean_dlc > 0
    airborne = [labels[i] for i in np.flatnonzero(~varies)]
    if varies.any() and not airborne:
        dlc = loop_dlc[:, varies]
        if float(np.max((dlc.max(axis=0) - dlc.min(axis=0)) / mean_dlc[varies])) \
                < POOLED_SPREAD_NOTED:
            return ""
    head = (f"{source}: at {speed_m_s * 3.6:.4g} km/h the bouncing wheels never settle into a "
            f"response that repeats with the loop (its end still differs from its start by "
            f"{sol.residual:.1e} of the static load): DLC and std(dF/dt) are pooled over the "
            f"last {k} loops")
    if varies.any():
        dlc = loop_dlc[:, varies]
        spread = float(np.max((dlc.max(axis=0) - dlc.min(axis=0)) / mean_dlc[varies]))
        error = float(np.max(dlc.std(axis=0) / np.sqrt(k) / mean_dlc[varies]))
        head += (f", whose DLC differ by up to {spread:.1%} (the pooled value's standard "
                 f"error about {error:.1%})")
    if airborne:
        shown = ", ".join(airborne[:4]) + (f" and {len(airborne) - 4} more"
                                           if len(airborne) > 4 else "")
        who = ("no wheel touches" if not varies.any() else
               f"{shown} never {'touches' if len(airborne) == 1 else 'touch'}")
        head += (f"; {who} the road in those loops (in the air throughout: a DLC of 0 there "
                 "says nothing of the road)")
    return head + "; the histories are of the last loop"


def _warn(line: str) -> str:
    """Warn through :mod:`pitchroll.base.warn` (one line, recorded in the result)."""
    from pitchroll.base.warn import emit

    return emit(line)


# ------------------------------------------------------------------ the solver's entry
#: This module is the nonlinear solver of :mod:`pitchroll.solvers.solve` (found by this name).
SOLVER_NAME = "nonlinear"


def run_solver(profile: RoadProfile, vehicle: Any, speed_m_s: float, *,
               body_outputs: bool = False, **kwargs: Any) -> Result:
    """The nonlinear (lift-off) solver of the one description
    (:func:`pitchroll.solvers.solve.analyze`): the seed's two-contact contact system
    (:func:`simulate`) for a description of one of the seed's models, the assembled one
    (:func:`simulate_vehicle`) for every other."""
    tc = vehicle.two_contact
    if tc is None:
        return simulate_vehicle(profile, vehicle, speed_m_s, **kwargs)
    return simulate(profile, tc.vehicle, tc.model, speed_m_s, spacing_m=tc.spacing_m, **kwargs)
