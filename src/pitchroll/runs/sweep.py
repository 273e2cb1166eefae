"""Parameter sweeps: any grid over beta, alpha, spacing l, speed and vehicle fields.

The work is arranged so that nothing is computed twice:

* each profile's spectrum is computed once (:func:`pitchroll.solvers.spectral.road_spectrum`),
  with a zero pad long enough for every vehicle and speed of the grid;
* the frequency responses are evaluated for a whole block of parameter sets at
  once, as arrays of shape (n_sets, n_freq) (:func:`pitchroll.solvers.model.axle_response`);
  the bicycle model's delay factor exp(-i kappa l) is applied per spacing to
  responses that do not depend on l;
* with ``boundary="periodic"`` the statistics come from the force spectra by
  Parseval, without inverse transforms; ``lead-in`` needs the force histories
  (one inverse transform per set), each set with its own lead-in exactly as
  :func:`pitchroll.solvers.spectral.analyze` would choose it.

The result is an ``xarray.Dataset`` with dimensions ``profile``, ``speed`` and
the swept parameters in the order given, then ``contact``; variables ``dlc``,
``rdf_std``, ``force_std``, ``static_load`` and ``lead_in``, units in attributes.
"""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from pitchroll.base.errors import OptionError
from pitchroll.base.warn import caller_stacklevel
from pitchroll.road import boundary as bnd
from pitchroll.road.profile import RoadProfile
from pitchroll.runs.sweep_lift import beside, lift_off_beta, lift_off_block
from pitchroll.runs.sweep_result import SweepResult, _progress_bar, lift_off_line
from pitchroll.solvers import road_setup
from pitchroll.solvers.model import ModelParameters, beta_rational_coefficients
from pitchroll.solvers.spectral import force_spectra, road_spectrum
from pitchroll.vehicles.two_contact import Vehicle, field_names

#: Parameters a sweep may vary besides vehicle fields.
SPECIAL = ("spacing_m",)
#: Vehicle fields that hold a pair: sweeping "<field>" sets both contacts,
#: "<field>_1" / "<field>_2" one contact.
PAIR_FIELDS = (
    "unsprung_mass",
    "suspension_stiffness",
    "suspension_damping",
    "tire_stiffness",
    "tire_damping",
)
#: Most values of one swept parameter (``START:STOP:N`` or a list) [-]: a figure or a table
#: of a sweep resolves far fewer; the whole grid is bounded by its cost as well.
MAX_AXIS_VALUES = 10_000
#: Upper bound on complex array elements held at once per block (memory control).
BLOCK_ELEMENTS = 2_000_000


def sweepable() -> list[str]:
    """Names a grid may use.

    Examples
    --------
    >>> names = sweepable()
    >>> "beta" in names, "spacing_m" in names, "tire_stiffness_2" in names, "name" in names
    (True, True, True, False)
    """
    names = [n for n in field_names() if n != "name"] + list(SPECIAL)
    names += [f"{p}_{i}" for p in PAIR_FIELDS for i in (1, 2)]
    return names


def _apply(vehicle: Vehicle, name: str, value: float) -> Vehicle:
    if name in PAIR_FIELDS:
        return vehicle.with_values(**{name: (value, value)})
    if name[-2:] in ("_1", "_2") and name[:-2] in PAIR_FIELDS:
        base = name[:-2]
        pair = list(getattr(vehicle, base))
        pair[int(name[-1]) - 1] = value
        return vehicle.with_values(**{base: tuple(pair)})
    return vehicle.with_values(**{name: value})


def sweep(*args: Any, **kwargs: Any) -> Any:
    """:func:`run_sweep` returning an ``xarray.Dataset`` directly."""
    return run_sweep(*args, **kwargs).to_dataset()


def work_seconds(profiles: Sequence[RoadProfile], vehicle: Any, model: str,
                 speeds_m_s: Sequence[float], grid: Mapping[str, Sequence[float]], *,
                 solver: str = "spectral", boundary: str = bnd.DEFAULT_BOUNDARY) -> float:
    """Estimated seconds of a two-contact sweep (:func:`pitchroll.base.limits.check_work`).

    Spectral: every point but those of a swept beta is one solve of the seed's closed
    form (``SOLVE_COST_S["seed-sweep"]``); a swept beta's points share the solve of the
    rest and cost ``SOLVE_COST_S["seed-sweep-beta"]`` each on top (the fast path). The
    nonlinear solver: each point drives the integrator the steps of
    :func:`pitchroll.solvers.nonlinear.planned_steps` for its profile and speed (the base
    vehicle's; a swept field changes them little), at
    :func:`pitchroll.base.limits.step_seconds` each.
    """
    from pitchroll.base.limits import estimate_work

    wheels = 1 if model == "quarter" else 2
    per_set = math.prod(len(v) for v in grid.values()) if grid else 1
    if solver == "nonlinear":
        from pitchroll.solvers.nonlinear import planned_seconds

        return planned_seconds(vehicle, model, profiles, speeds_m_s, per_set,
                               periodic=boundary != "lead-in")
    samples = max(p.n_samples for p in profiles)
    points = float(len(profiles)) * len(speeds_m_s) * per_set
    betas = len(grid["beta"]) if "beta" in grid and model != "quarter" else 1
    if betas == 1:
        return estimate_work(points, samples, "seed-sweep", wheels)
    return (estimate_work(points / betas, samples, "seed-sweep", wheels)
            + estimate_work(points, samples, "seed-sweep-beta", wheels))


def run_sweep(
    profiles: Sequence[RoadProfile],
    vehicle: Any,
    model: str | None,
    speeds_m_s: Sequence[float],
    grid: Mapping[str, Sequence[float]] | None = None,
    *,
    boundary: str = bnd.DEFAULT_BOUNDARY,
    lead_in_m: float | None = None,
    progress: bool = False,
    check_lift_off: bool = True,
    solver: str = "spectral",
    spacing_m: float | None = None,
) -> SweepResult:
    """DLC and std(dF/dt) over a grid of parameters, for one or many profiles.

    Parameters
    ----------
    profiles : sequence of RoadProfile
    vehicle : Vehicle, WholeVehicle or AssembledVehicle
        Base vehicle; swept fields replace its values. The one description
        (:func:`pitchroll.vehicles.loading.load`) of either kind; a description of the seed's
        models sweeps its two-contact parameters (the fast path below).
    model : {"axle", "bicycle", "quarter", "vehicle"} or None
        The seed's model of a two-contact :class:`Vehicle`; ``"vehicle"`` or None for a
        description (its own model).
    speeds_m_s : sequence of float
        Speeds [m/s].
    grid : mapping of name to values
        Swept parameters in dimension order. For the seed's models: vehicle fields (``beta``,
        ``alpha``, ``sprung_mass``, ``tire_stiffness``, ``tire_stiffness_1`` ...) and
        ``spacing_m`` (bicycle model; its description's spacing when left out). For any other
        description: its fields as :meth:`WholeVehicle.with_values` names them
        (``axle.3.suspension_stiffness``, ``body.2.mass``, ``track_width``).
    boundary : {"lead-in", "periodic"}
    lead_in_m : float, optional
        Fixed lead-in for every point [m]; default: each point's own.
    progress : bool
        Show a tqdm progress bar (after one second).
    check_lift_off : bool
        Check every point's linear answer for lift-off (total tire force <= 0 in the
        window; one inverse transform per point and contact) and warn once, in one line.
    spacing_m : float, optional
        The bicycle model's contact spacing l [m] for a two-contact :class:`Vehicle` when
        the grid sweeps none (an assembled bicycle model brings its own).
    solver : {"spectral", "nonlinear", "linearised"}
        ``nonlinear``: every point by :func:`pitchroll.solvers.nonlinear.simulate` (tires that
        cannot pull), one point at a time; ``lift_off_fraction`` is then the share of
        the time each wheel is off the road. ``linearised``: the points' suspension
        elements linearised (:mod:`pitchroll.solvers.linearised`), all points iterated and
        solved in one batch; the seed's two-contact models carry no such elements, so
        theirs is the spectral answer.

    Returns
    -------
    SweepResult
        ``.to_dataset()`` gives the ``xarray.Dataset``.

    Examples
    --------
    The bicycle model with alpha = 1/2 and beta = alpha (1 - alpha) = 1/4 splits into two
    quarter cars (the seed's limit): its front contact is the quarter car's:

    >>> from pitchroll.road.synthetic import synthesize
    >>> from pitchroll.solvers.solve import analyze
    >>> from pitchroll.vehicles.loading import load
    >>> from pitchroll.vehicles.two_contact import preset
    >>> road = synthesize(200.0, 0.1, iso_class="C", seed=1)
    >>> swept = run_sweep([road], preset("seed-truck-axle"), "bicycle", [20.0],
    ...                   {"beta": [0.05, 0.25], "spacing_m": [5.0]})
    >>> swept.dims, swept.dlc.shape
    (('profile', 'speed', 'beta', 'spacing_m', 'contact'), (1, 1, 2, 1, 2))
    >>> quarter = analyze(road, load("seed-truck-axle", model="quarter"), 20.0)
    >>> bool(np.isclose(swept.dlc[0, 0, 1, 0, 0], quarter.dlc[0], rtol=1e-9))
    True
    """
    from pitchroll.vehicles.seed_models import seed_parameters

    seed = seed_parameters(vehicle, model)
    options: dict[str, Any] = dict(boundary=boundary, lead_in_m=lead_in_m, progress=progress,
                                   check_lift_off=check_lift_off, solver=solver)
    from pitchroll.base.threads import blas_single

    if seed is None:  # any description: the generic assembled solve
        from pitchroll.runs.vehicle_sweep import sweep_description

        with blas_single():  # the sweep's own threads, not BLAS's on top (base.threads)
            return sweep_description(profiles, vehicle, speeds_m_s, grid or {}, **options)
    vehicle, model, own_spacing = seed
    spacing_m = own_spacing if own_spacing is not None else spacing_m
    grid = dict(grid or {})
    if model == "bicycle" and "spacing_m" not in grid and spacing_m is not None:
        grid["spacing_m"] = [spacing_m]
    with blas_single():
        return _seed_sweep(profiles, vehicle, model, speeds_m_s, grid, **options)


def _seed_sweep(
    profiles: Sequence[RoadProfile],
    vehicle: Vehicle,
    model: str,
    speeds_m_s: Sequence[float],
    grid: Mapping[str, Sequence[float]],
    *,
    boundary: str,
    lead_in_m: float | None,
    progress: bool,
    check_lift_off: bool,
    solver: str,
) -> SweepResult:
    """The seed's models over a grid of their parameters, batched through the closed-form
    kernel (module docstring)."""
    grid = {k: tuple(float(x) for x in v) for k, v in grid.items()}
    named = solver
    if solver == "linearised":  # no nonlinear elements in the seed's models: spectral
        solver = "spectral"
    allowed = sweepable()
    for name, values in grid.items():
        if name not in allowed:
            raise OptionError(f"cannot sweep '{name}'; allowed: {', '.join(allowed)}")
        if len(values) == 0:
            raise OptionError(f"sweep of '{name}' has no values")
    if not profiles:
        raise OptionError("a sweep needs at least one profile")
    speeds = tuple(float(s) for s in speeds_m_s)
    if not speeds:
        raise OptionError("a sweep needs at least one speed")
    spacings: tuple[float | None, ...]
    if model == "bicycle":
        if "spacing_m" not in grid:
            raise OptionError("the bicycle model needs the spacing l (--spacing, m)")
        spacings = tuple(grid["spacing_m"])
    else:
        if "spacing_m" in grid:
            raise OptionError(f"spacing applies to the bicycle model only, not '{model}'")
        spacings = (None,)
    for s in speeds:
        road_setup.check_options(model, boundary, s, spacings[0])
    for sp in spacings:
        road_setup.check_options(model, boundary, speeds[0], sp)
    bnd.check_lead_in(boundary, lead_in_m)
    for profile in profiles:
        for sp in spacings:
            bnd.check_spacing(profile, sp)

    from pitchroll.base.limits import check_grid

    points = float(len(profiles)) * len(speeds)
    for values in grid.values():
        points *= len(values)
    check_grid(points, "the sweep grid (profiles x speeds x every swept value)")
    from pitchroll.base.limits import check_work

    n_contacts = 1 if model == "quarter" else 2
    size = " x ".join([f"{len(profiles)} profiles", f"{len(speeds)} speeds",
                       *(f"{len(v)} {n}" for n, v in grid.items())])
    check_work(points, max(p.n_samples for p in profiles),
               "nonlinear" if solver == "nonlinear" else "seed-sweep", f"the sweep ({size})",
               wheels=n_contacts, kept_bytes=points * n_contacts * 8.0 * 5,
               seconds=work_seconds(profiles, vehicle, model, speeds, grid, solver=solver,
                                    boundary=boundary))
    names = list(grid)
    vnames = [n for n in names if n != "spacing_m"]
    # beta innermost: the periodic fast path evaluates all betas of a set at once
    fast = model != "quarter" and "beta" in vnames
    order = [n for n in vnames if n != "beta"] + (["beta"] if "beta" in vnames else [])
    combos = list(itertools.product(*[grid[n] for n in order])) if order else [()]
    vehicles = []
    for combo in combos:
        v = vehicle
        for name, value in zip(order, combo, strict=True):
            v = _apply(v, name, value)
        vehicles.append(v)
    for v in vehicles:
        road_setup.check_vehicle(v, model)
    n_sets = len(vehicles)
    n_beta = len(grid["beta"]) if fast else 1
    n_contacts = 1 if model == "quarter" else 2
    out_f = np.empty((len(profiles), len(speeds), len(spacings), n_sets, n_contacts))
    out_r = np.empty_like(out_f)
    out_lead = np.zeros(out_f.shape[:-1])
    out_lift = np.zeros_like(out_f)
    params = ModelParameters.from_vehicles(vehicles)
    static_sets = np.array([v.static_loads(model) for v in vehicles])  # type: ignore[arg-type]
    notes: list[str] = []

    if solver not in ("spectral", "nonlinear"):
        raise OptionError(f"unknown solver '{solver}' for a sweep; allowed: spectral, nonlinear")
    band_limits = _band_limits(vehicles, model) if solver == "spectral" else (0.0, 0.0)
    bar = _progress_bar(out_lead.size, progress)
    try:
        for ip, profile in enumerate(profiles):
            if solver == "nonlinear":
                _nonlinear_points(profile, vehicles, model, speeds, spacings, boundary,
                                  lead_in_m, bar, out_f[ip], out_r[ip], out_lead[ip],
                                  out_lift[ip])
                continue
            st = road_setup.setup(
                profile, vehicles[0], model, speeds[0], spacing_m=spacings[0], boundary=boundary,
                lead_in_m=0.0 if boundary == "lead-in" else None,
            )
            roads: dict[int, Any] = {}
            for iv, speed in enumerate(speeds):
                # one transform per pad length: the pad depends on the speed, rarely on more
                pad = 0
                if boundary == "lead-in":
                    pad = road_setup.pad_samples(vehicles, model, speed, st.dx_m)
                if pad not in roads:
                    roads[pad] = road_spectrum(st, pad)
                road = roads[pad]
                _check_band(notes, st, band_limits, speed)
                n_freq = road.kappa_rad_per_m.size
                block = max(1, BLOCK_ELEMENTS // (n_freq * n_contacts))
                for isp, spacing in enumerate(spacings):
                    if fast:
                        # one set of beta-independent coefficients per n_beta vehicles
                        betas = np.asarray(grid["beta"])
                        for lo in range(0, n_sets, n_beta):
                            idx = slice(lo, lo + n_beta)
                            coeffs = _beta_coefficients(
                                road, params.take(slice(lo, lo + 1)), speed, spacing
                            )
                            check = None
                            if check_lift_off:  # beside the statistics, in other threads
                                _, firsts = _lead_ins(
                                    profile, vehicles[idx], model, speed, spacing, boundary,
                                    lead_in_m,
                                )
                                check = beside(lift_off_beta, road, coeffs, betas, firsts,
                                               static_sets[idx])
                            if boundary in bnd.PERIODIC:
                                f_std, r_std = _stats_beta(road, coeffs, betas, speed)
                            else:
                                leads, firsts = _lead_ins(
                                    profile, vehicles[idx], model, speed, spacing, boundary,
                                    lead_in_m,
                                )
                                f_std, r_std = _stats_beta_histories(
                                    road, coeffs, betas, speed, firsts
                                )
                                out_lead[ip, iv, isp, idx] = leads
                            out_f[ip, iv, isp, idx] = f_std.T
                            out_r[ip, iv, isp, idx] = r_std.T
                            if check is not None:
                                out_lift[ip, iv, isp, idx] = check.result().T
                            bar.update(n_beta)
                        continue
                    for lo in range(0, n_sets, block):
                        idx = slice(lo, min(lo + block, n_sets))
                        forces = force_spectra(road, params.take(idx), speed, spacing)
                        leads, firsts = _lead_ins(
                            profile, vehicles[idx], model, speed, spacing, boundary, lead_in_m
                        )
                        f_std, r_std = _stats(road, forces, speed, firsts)
                        out_f[ip, iv, isp, idx] = f_std.T
                        out_r[ip, iv, isp, idx] = r_std.T
                        out_lead[ip, iv, isp, idx] = leads
                        if check_lift_off:
                            out_lift[ip, iv, isp, idx] = lift_off_block(
                                road, forces, firsts, static_sets[idx]
                            ).T
                        bar.update(idx.stop - idx.start)
    finally:
        bar.close()

    static = static_sets  # (n_sets, n_contacts)
    said = lift_off_line(out_lift) if solver == "spectral" and check_lift_off else None
    if said is not None:
        from pitchroll.base.warn import emit

        notes.append(emit(said, stacklevel=caller_stacklevel()))
    internal = ["profile", "speed", "spacing_m", *order, "contact"]
    shape = [len(profiles), len(speeds), len(spacings), *[len(grid[n]) for n in order],
             n_contacts]
    static_full = np.broadcast_to(static.reshape(shape[3:]), shape)
    arrays = [out_f.reshape(shape), out_r.reshape(shape), static_full, out_lift.reshape(shape)]
    lead = out_lead.reshape(shape[:-1])
    if model != "bicycle":
        internal.remove("spacing_m")
        arrays = [a[:, :, 0] for a in arrays]
        lead = lead[:, :, 0]
    wanted = ["profile", "speed", *names, "contact"]
    perm = [internal.index(d) for d in wanted]
    arrays = [np.ascontiguousarray(np.transpose(a, perm)) for a in arrays]
    lead = np.ascontiguousarray(np.transpose(lead, perm[:-1]))
    return SweepResult(
        model=model,
        boundary=boundary,
        vehicle=vehicle,
        profiles=tuple(p.source for p in profiles),
        speeds_m_s=speeds,
        swept={n: tuple(grid[n]) for n in names},
        force_std_N=arrays[0],
        rate_std_N_per_s=arrays[1],
        static_load_N=arrays[2],
        lead_in_m=lead,
        lift_off_fraction=arrays[3] if check_lift_off or solver == "nonlinear" else None,
        solver=named,
        footprint_m=tuple(vehicle.tire_footprint[:n_contacts]),
        warnings=tuple(notes),
    )


def _parseval_weights(road: Any, speed: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Weights w_k / N^2 of Parseval's sums for force and rate (mean and Nyquist left out)."""
    omega = road.kappa_rad_per_m * speed
    n = road.n_fft
    w = np.full(omega.shape, 2.0) / float(n) ** 2
    w[0] = 0.0
    if n % 2 == 0:
        w[-1] = 0.0
    return w, w * omega**2


def _beta_coefficients(
    road: Any, p: ModelParameters, speed: float, spacing: float | None
) -> tuple[NDArray[np.complex128], ...]:
    """Beta-independent coefficients of one parameter set (see
    :func:`pitchroll.solvers.model.beta_rational_coefficients`), flattened to (n_freq,).

    Bin by bin, so in blocks of :data:`COEFFICIENT_BLOCK` bins: the formula's forty-odd
    temporaries are a block's size and reused block after block, not the spectrum's (the
    same arithmetic; numpy's vectorised loops round about one product in ten to the other
    neighbour, 1 unit in the last place, as they do for arrays of other lengths)."""
    from pitchroll.solvers.spectral import contact_inputs

    omega = road.kappa_rad_per_m * speed
    z1, z2 = contact_inputs(road, p, spacing)
    z1, z2 = np.broadcast_arrays(z1, z2)
    out = tuple(np.empty(omega.size, dtype=complex) for _ in range(6))

    def block(a: int) -> None:
        sl = slice(a, min(a + COEFFICIENT_BLOCK, omega.size))
        part = beta_rational_coefficients(omega[sl], p, z1[..., sl], z2[..., sl])
        for whole, values in zip(out, part, strict=True):
            whole[sl] = np.ravel(values)

    for a in range(0, omega.size, COEFFICIENT_BLOCK):  # (on threads: slower, measured)
        block(a)
    return out


#: Bins per block of :func:`_beta_coefficients`.
COEFFICIENT_BLOCK = 8192


def _stats_beta(
    road: Any, coeffs: tuple[NDArray[np.complex128], ...], betas: NDArray[np.float64],
    speed: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Periodic statistics for many betas, shape (n_contacts, n_beta), by Parseval:
    |F_i|^2 is a ratio of real quadratics in beta at each frequency."""
    e10, e11, e20, e21, d0, d1 = coeffs
    wf, wr = _parseval_weights(road, speed)

    def weights_of(sl: slice) -> tuple[tuple[NDArray[np.float64], ...], NDArray[np.float64]]:
        """The bins `sl`'s denominator quadratic and weights (bins, 12): contact,
        force/rate, power of beta. sum_k w_k num_k(beta) / den_k(beta) =
        sum_j beta^j [(1 / den(beta)) @ (w num_j)]: one matrix product per block of betas
        gives all Parseval sums at once."""
        columns: list[NDArray[np.float64]] = []
        for e0, e1 in ((e10[sl], e11[sl]), (e20[sl], e21[sl])):
            num = _quadratic(e0, e1)
            for w in (wf[sl], wr[sl]):
                columns.extend(w * q for q in num)
        return _quadratic(d0[sl], d1[sl]), np.stack(columns, axis=1)

    f_std = np.empty((2, betas.size))
    r_std = np.empty((2, betas.size))
    # blocks of bins x betas small enough to stay in the processor's shared (L3) cache
    # through the five passes of the Horner form (100 betas x 4096 bins of complex128:
    # 6.4 MiB, more than a core's L2); each block's sums kept apart and added in the bins'
    # order, so the numbers do not depend on the threads
    n_freq = d0.size
    chunk = min(n_freq, STATS_BINS)
    step = max(1, BLOCK_ELEMENTS // chunk)
    items = [(lo, a) for lo in range(0, betas.size, step) for a in range(0, n_freq, chunk)]

    def block(item: tuple[int, int]) -> NDArray[np.float64]:
        lo, a = item
        b = betas[lo : lo + step]
        den, weights = weights_of(slice(a, a + chunk))  # (the bins' own: cache-sized)
        inv_den = np.multiply.outer(b, den[2])  # Horner in place: 1 / (d0 + b (d1 + b d2))
        inv_den += den[1]
        inv_den *= b[:, None]
        inv_den += den[0]
        np.reciprocal(inv_den, out=inv_den)
        return np.asarray(inv_den @ weights)  # (n_b, 12)

    workers = min(len(items), os.cpu_count() or 1)
    if workers > 1:  # numpy releases the GIL in these loops: blocks run on all cores
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=workers) as pool:
            parts = list(pool.map(block, items))
    else:
        parts = [block(item) for item in items]
    for lo in range(0, betas.size, step):
        b = betas[lo : lo + step]
        sums = np.zeros((b.size, 12))
        for (start, _), part in zip(items, parts, strict=True):
            if start == lo:
                sums += part
        sums4 = sums.reshape(b.size, 2, 2, 3)
        powers = np.stack([np.ones_like(b), b, b * b], axis=1)  # (n_b, 3)
        total = np.einsum("bcfj,bj->cfb", sums4, powers)  # (contact, force/rate, n_b)
        f_std[:, lo : lo + step] = np.sqrt(np.maximum(total[:, 0], 0.0))
        r_std[:, lo : lo + step] = np.sqrt(np.maximum(total[:, 1], 0.0))
    return f_std, r_std


#: Bins per block of :func:`_stats_beta` (its blocks of bins x betas stay in the L3 cache).
STATS_BINS = 4096


def _stats_beta_histories(
    road: Any, coeffs: tuple[NDArray[np.complex128], ...], betas: NDArray[np.float64],
    speed: float, firsts: NDArray[np.int64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Lead-in statistics for many betas: force spectra from the rational form, then
    inverse transforms; shape (n_contacts, n_beta)."""
    e10, e11, e20, e21, d0, d1 = coeffs
    f_std = np.empty((2, betas.size))
    r_std = np.empty((2, betas.size))
    step = max(1, BLOCK_ELEMENTS // (2 * d0.size))
    for lo in range(0, betas.size, step):
        b = betas[lo : lo + step, None]
        inv = 1.0 / (d0 - b * d1)
        forces = np.stack([(e10 - b * e11) * inv, (e20 - b * e21) * inv])
        f, r = _stats(road, forces, speed, firsts[lo : lo + step])
        f_std[:, lo : lo + step] = f
        r_std[:, lo : lo + step] = r
    return f_std, r_std


def _quadratic(c0: NDArray[np.complex128], c1: NDArray[np.complex128]) -> tuple[
    NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]
]:
    """Real coefficients of |c0 - beta c1|^2 = q0 + q1 beta + q2 beta^2."""
    return (
        c0.real**2 + c0.imag**2,
        -2.0 * (c0.real * c1.real + c0.imag * c1.imag),
        c1.real**2 + c1.imag**2,
    )


def _lead_ins(
    profile: RoadProfile,
    vehicles: Sequence[Vehicle],
    model: str,
    speed: float,
    spacing: float | None,
    boundary: str,
    lead_in_m: float | None,
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Each set's lead-in [m] and first sample, exactly as :func:`road_setup.setup` picks them."""
    if boundary in bnd.PERIODIC:
        return np.zeros(len(vehicles)), np.zeros(len(vehicles), dtype=np.int64)
    leads = np.empty(len(vehicles))
    for i, v in enumerate(vehicles):
        if lead_in_m is not None:
            leads[i] = lead_in_m
        else:
            leads[i] = (road_setup.settle_distance_m(v, model, speed, bnd.LEAD_IN_DECAY)
                        + (spacing or 0.0))
    if np.any(leads >= profile.length_m) or np.any(
        profile.n_samples - np.ceil(leads / profile.dx_m) < 16
    ):
        raise OptionError(
            f"{profile.source}: the profile ({profile.length_m:g} m) is not longer than the "
            f"lead-in of {leads.max():.1f} m needed at {speed * 3.6:g} km/h; use a longer "
            "profile, a shorter lead-in or boundary 'periodic'"
        )
    firsts = np.ceil(leads / profile.dx_m - 1e-9).astype(np.int64)
    return leads, firsts


def _stats(
    road: Any, forces: NDArray[np.complex128], speed: float, firsts: NDArray[np.int64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """std of force and rate, shape (n_contacts, n_sets)."""
    omega = road.kappa_rad_per_m * speed
    if road.setup.periodic:
        wf, wr = _parseval_weights(road, speed)
        power = forces.real**2 + forces.imag**2
        return np.sqrt(power @ wf), np.sqrt(power @ wr)
    from scipy.fft import irfft  # batched over the block's sets, on every core

    f_hist = irfft(forces, n=road.n_fft, axis=-1, workers=-1)[..., : road.n_data]
    r_hist = irfft(forces * (1j * omega), n=road.n_fft, axis=-1, workers=-1)[..., : road.n_data]
    f_std = np.empty(forces.shape[:-1])
    r_std = np.empty(forces.shape[:-1])
    for i, first in enumerate(firsts):
        f_std[:, i] = f_hist[:, i, first:].std(axis=-1)
        r_std[:, i] = r_hist[:, i, first:].std(axis=-1)
    return f_std, r_std


def _nonlinear_points(
    profile: RoadProfile, vehicles: Sequence[Vehicle], model: str,
    speeds: Sequence[float], spacings: Sequence[float | None], boundary: str,
    lead_in_m: float | None, bar: Any, out_f: NDArray[np.float64],
    out_r: NDArray[np.float64], out_lead: NDArray[np.float64], out_lift: NDArray[np.float64],
) -> None:
    """Every point of one profile by the nonlinear solver (arrays indexed speed, spacing,
    set, contact); the same statistics as :func:`pitchroll.solvers.nonlinear.simulate` reports."""
    from pitchroll.solvers.nonlinear import simulate

    for iv, speed in enumerate(speeds):
        for isp, spacing in enumerate(spacings):
            for i, v in enumerate(vehicles):
                r = simulate(profile, v, model, speed, spacing_m=spacing, boundary=boundary,
                             lead_in_m=lead_in_m, histories=False)
                out_f[iv, isp, i] = r.force_std_N
                out_r[iv, isp, i] = r.rate_std_N_per_s
                out_lead[iv, isp, i] = r.lead_in_m
                assert r.lift_off_fraction is not None
                out_lift[iv, isp, i] = r.lift_off_fraction
                bar.update(1)


def _band_limits(vehicles: Sequence[Vehicle], model: str) -> tuple[float, float]:
    """The highest wheel hop of the grid [Hz] (its first 1000 sets) and its shortest tire
    footprint [m], for :func:`_check_band` (the same for every profile and speed)."""
    from pitchroll.solvers.model import wheel_hops_hz

    hops = wheel_hops_hz(vehicles[:1000], model)
    return float(np.nanmax(hops)), min(min(v.tire_footprint) for v in vehicles)


def _check_band(notes: list[str], st: Any, limits: tuple[float, float], speed: float) -> None:
    """Warn once per profile and speed when the profile is too coarse for the speed
    (:func:`pitchroll.base.bandwidth.is_band_limited`, with the highest wheel hop of the grid
    and its shortest footprint, :func:`_band_limits`)."""
    from pitchroll.base import bandwidth as bw
    from pitchroll.base.warn import emit

    hop, shortest = limits
    band = speed / (2.0 * st.dx_m)
    if bw.is_band_limited(band, hop, st.dx_m, shortest):
        notes.append(emit(bw.message(st.source, st.dx_m, speed, band, hop)))


def range_values(text: str, option: str) -> list[float]:
    """Parse ``START:STOP:N`` (N evenly spaced values, both ends included) or ``V1,V2,...``.

    Examples
    --------
    >>> range_values("0:1:5", "--beta"), range_values("0.05, 0.25", "--beta")
    ([0.0, 0.25, 0.5, 0.75, 1.0], [0.05, 0.25])
    """
    text = text.strip()
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            from pitchroll.base.numbers import parse_number

            start, stop = parse_number(parts[0], option), parse_number(parts[1], option)
            count = parts[2].strip()
            if not (count.isascii() and count.isdigit()):
                raise OptionError(f"{option}: N in START:STOP:N must be a whole number, "
                                  f"got {parts[2]!r}")
            n = int(count)
            if n < 1 or n > MAX_AXIS_VALUES:
                raise OptionError(f"{option}: N in START:STOP:N must be 1-{MAX_AXIS_VALUES}, "
                                  f"got {n}")
            if not (math.isfinite(start) and math.isfinite(stop)):
                raise OptionError(f"{option}: START and STOP must be finite numbers, got "
                                  f"{text!r}")
            values = list(np.linspace(start, stop, n))
        else:
            from pitchroll.base.numbers import parse_number

            parts = [t for t in text.split(",") if t.strip() != ""]
            if len(parts) > MAX_AXIS_VALUES:
                raise OptionError(f"{option}: {len(parts)} values; at most {MAX_AXIS_VALUES} "
                                  "per swept parameter")
            values = [parse_number(t, option) for t in parts]
    except OptionError:
        raise  # the specific message (N out of range, NaN ...), not the form's
    except ValueError:
        raise OptionError(
            f"{option}: expected START:STOP:N or V1,V2,..., got {text!r}"
        ) from None
    if not values or not all(math.isfinite(v) for v in values):
        raise OptionError(f"{option}: values must be finite numbers, got {text!r}")
    return [float(v) for v in values]

