"""Size limits checked before arrays are allocated, so that a huge or hostile input is refused
with one line instead of exhausting memory.

Each limit names what it bounds; :func:`check_samples` and friends raise the project's
errors with the size the request would take and the limit. The limits are generous for real
profiler data (a 2^24-sample track is 840 km at 5 cm) and small enough that the working set
of a solve (a few arrays of that length) fits in a few GiB.
"""

from __future__ import annotations

import math

from pitchroll.base.errors import OptionError, ProfileError

#: Samples per track of a profile, read, resampled or synthesized [-] (2^24).
MAX_SAMPLES_PER_TRACK = 2**24
#: Points of a sweep grid (product of all axes) [-].
MAX_GRID_POINTS = 10**6
#: Size of a profile or vehicle file read into memory [bytes] (2 GiB).
MAX_FILE_BYTES = 2 * 1024**3
#: Size of a vehicle or fleet TOML file [bytes] (1 MiB).
MAX_TOML_BYTES = 1024**2


def _bytes(n: float) -> str:
    for unit in ("bytes", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n < 1024 or unit == "PiB":
            return f"{n:.3g} {unit}"
        n /= 1024
    return f"{n:.3g} PiB"  # pragma: no cover


def check_samples(n: float, what: str, error: type[Exception] = ProfileError) -> int:
    """Refuse more than :data:`MAX_SAMPLES_PER_TRACK` samples (or a non-finite count).

    Parameters
    ----------
    n : float
        Samples the request would make.
    what : str
        What makes them, for the message (e.g. ``"road.csv: resampling to dx = 1e-6 m"``).

    Examples
    --------
    >>> check_samples(2001.0, "synthesizing 100 m at 0.05 m")
    2001
    """
    if not math.isfinite(n) or n > MAX_SAMPLES_PER_TRACK:
        size = "an unbounded number of" if not math.isfinite(n) else f"{n:.3g}"
        need = "" if not math.isfinite(8.0 * n) else f" ({_bytes(8.0 * n)} per track)"
        raise error(
            f"{what} would make {size} samples per track{need}; the limit is "
            f"{MAX_SAMPLES_PER_TRACK} samples per track"
        )
    return int(n)


def check_grid(n: float, what: str = "the sweep grid") -> int:
    """Refuse a parameter grid of more than :data:`MAX_GRID_POINTS` points."""
    if not math.isfinite(n) or n > MAX_GRID_POINTS:
        raise OptionError(
            f"{what} has {n:.3g} points; the limit is {MAX_GRID_POINTS} points in all"
        )
    return int(n)


#: Axles of one whole vehicle [-]: the longest road trains and modular heavy-haul trailers
#: have a few dozen axle lines; each axle adds one or two wheels to every solve.
MAX_AXLES = 100
#: Bodies (and, separately, load-sharing groups) of one whole vehicle [-].
MAX_BODIES = 50
#: Largest x of a whole vehicle's axles, bodies, groups and hitches [m] (x is measured behind
#: axle 1): road trains are at most about 55 m long.
MAX_VEHICLE_LENGTH_M = 100.0
#: Smallest distance between consecutive axles of a whole vehicle [m]: closer, two wheels of
#: road-vehicle size (0.3 m and more across) would overlap.
MIN_AXLE_SPACING_M = 0.3


#: Slowest and fastest vehicle speeds accepted, on the command line and in fleet files [km/h]:
#: from a walking pace (below it a heavy vehicle's dynamic load is quasi-static and the
#: time-domain step dx / v grows without bound) to well above any road's limit.
MIN_SPEED_KMH = 0.5
MAX_SPEED_KMH = 300.0
#: Shortest contact spacing l of the bicycle (pitch) model [m], on the command line and in
#: fleet files: the whole vehicle's closest axles (:data:`MIN_AXLE_SPACING_M`); closer, the two
#: contacts' wheels would overlap. The longest is :data:`MAX_VEHICLE_LENGTH_M`, and below half
#: the profile's length (checked where the profile is known).
MIN_SPACING_M = MIN_AXLE_SPACING_M


def speed_problem(speed_kmh: float) -> str | None:
    """None for a speed in [:data:`MIN_SPEED_KMH`, :data:`MAX_SPEED_KMH`] km/h, else what is
    allowed (``"must be a speed in [0.5, 300] km/h"``), for the caller to prefix with the option
    or field and to follow with the value given.

    Parameters
    ----------
    speed_kmh : float
        The speed [km/h].
    """
    if isinstance(speed_kmh, (int, float)) and MIN_SPEED_KMH <= speed_kmh <= MAX_SPEED_KMH:
        return None
    return f"must be a speed in [{MIN_SPEED_KMH:g}, {MAX_SPEED_KMH:g}] km/h"


def spacing_problem(spacing_m: float) -> str | None:
    """None for a finite bicycle-model spacing of at least :data:`MIN_SPACING_M`, else what is
    allowed, as :func:`speed_problem`.

    Parameters
    ----------
    spacing_m : float
        The contact spacing l [m].
    """
    if isinstance(spacing_m, (int, float)) and MIN_SPACING_M <= spacing_m <= \
            MAX_VEHICLE_LENGTH_M:
        return None
    return (f"must be a contact spacing of at least {MIN_SPACING_M:g} m (closer, the two "
            f"wheels would overlap) and at most {MAX_VEHICLE_LENGTH_M:g} m (the longest vehicle)")


# ------------------------------------------------------------------ the cost of a run
#: Estimated seconds of work a command may start [s]: more is refused before it starts,
#: with the estimate and what is allowed (issue 21: a run that would take hours is a
#: mistake, not a request). A run estimated above :data:`WORK_NOTE_SECONDS` is said first.
MAX_WORK_SECONDS = 3600.0
WORK_NOTE_SECONDS = 60.0
#: Cost of one solve, per solver: (seconds per point, seconds per sample and wheel),
#: measured in the process on the project's 2-core machines (``benchmarks/bench_estimates.py``
#: holds each against its runs, 22 Dec 2026: measured / estimated 0.3-2.1 at 2^10-2^17
#: samples) and rounded to the fast side, so that an estimate errs towards running:
#: ``seed-sweep`` one solve of the seed's closed form (a sweep's point or speed; the
#: two-contact sweep, :func:`pitchroll.runs.sweep.work_seconds`), ``seed-sweep-beta`` each
#: point of a swept beta on top (the betas of a set share one solve), the others one whole
#: solve (a fleet case, a sweep point of a whole vehicle, an analyze). The nonlinear
#: solver is costed by its integration steps instead (:data:`STEP_COST_S`).
SOLVE_COST_S = {
    "seed-sweep": (2.5e-4, 6e-8),
    "seed-sweep-beta": (2.5e-4, 1e-8),
    "spectral": (4e-3, 7e-8),
    "time-domain": (1e-2, 3e-6),
    "nonlinear": (1e-2, 6e-7),
    # about 25 spectral solves of the iteration (pitchroll.solvers.linearised) and one more
    "linearised": (1.5e-2, 1.4e-6),
}
#: Cost of one RK4 step of the nonlinear solver's compiled loop [s]: ``a + b n^2`` for n
#: degrees of freedom (the steps: :func:`pitchroll.solvers.nonlinear.planned_steps`, whose
#: warm-up from rest is most of a whole vehicle's work on a short road). Measured 0.34 us
#: (2 dof) to 2.7-3.0 us (15 dof), benchmarks/bench_estimates.py.
STEP_COST_S = (2.5e-7, 1.0e-8)


def step_seconds(steps: float, dof: float) -> float:
    """Estimated seconds of `steps` RK4 steps of a system of `dof` degrees of freedom
    (:data:`STEP_COST_S`)."""
    a, b = STEP_COST_S
    return float(steps) * (a + b * float(dof) ** 2)


#: Share of the memory available that a run's kept results may fill [-].
MEMORY_SHARE = 0.8


def available_memory_bytes() -> float:
    """Memory available to a new allocation [bytes]: ``MemAvailable`` of ``/proc/meminfo``,
    else the physical memory, else infinity (nothing known, nothing refused)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except (OSError, ValueError, IndexError):
        pass
    try:
        import os

        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, ValueError, OSError):
        return math.inf


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 2 * 86400:
        return f"{seconds / 3600:.3g} h"
    return f"{seconds / 86400:.3g} days"


def check_seconds(seconds: float, what: str, error: type[Exception] = OptionError) -> float:
    """Refuse work estimated at more than :data:`MAX_WORK_SECONDS` [s] (or a non-finite
    estimate) before it starts, and say an estimate above :data:`WORK_NOTE_SECONDS`: the
    rule of :func:`check_work` for work that is not solves of a profile. `what` names the
    run and its size (``"the response (3000 wheels x 1 points)"``). Returns the estimate."""
    if not math.isfinite(seconds) or seconds > MAX_WORK_SECONDS:
        raise error(f"{what} would take about {_duration(seconds)} here; the limit is "
                    f"{_duration(MAX_WORK_SECONDS)} of work: use fewer or nearer points, or "
                    "split the run")
    if seconds > WORK_NOTE_SECONDS:
        from pitchroll.base.warn import emit

        emit(f"{what}: about {_duration(seconds)} of work")
    return seconds


def estimate_work(points: float, samples: float, solver: str, wheels: float = 2.0) -> float:
    """Estimated seconds of `points` solves of `samples` samples with `wheels` contacts
    (:data:`SOLVE_COST_S`; an unknown solver costs as ``spectral``)."""
    per_point, per_sample = SOLVE_COST_S.get(solver, SOLVE_COST_S["spectral"])
    return float(points) * (per_point + float(samples) * float(wheels) * per_sample)


def check_work(points: float, samples: float, solver: str, what: str, *,
               wheels: float = 2.0, kept_bytes: float = 0.0, seconds: float | None = None,
               error: type[Exception] = OptionError) -> float:
    """Refuse a run that would take more than :data:`MAX_WORK_SECONDS` or keep more than
    the memory available (:func:`available_memory_bytes`), before anything is solved.

    Parameters
    ----------
    points : float
        Solves the run makes (sweep points, fleet cases).
    samples : float
        Samples of the profile(s) each solve covers (the longest, or their mean).
    solver : str
        A key of :data:`SOLVE_COST_S`.
    what : str
        The run, for the message (``"the sweep (3 profiles x 1000 speeds x ...)"``).
    wheels : float
        Contacts (wheels) of each solve.
    kept_bytes : float
        Memory the run's results keep [bytes].
    seconds : float, optional
        The estimate [s] when the caller costs the run itself (integration steps,
        :func:`step_seconds`; a sweep's shared solves); default :func:`estimate_work`.

    Returns
    -------
    float
        The estimate [s].

    Raises
    ------
    OptionError
        One line with the run's size, the estimate and the limit.
    """
    if seconds is None:
        seconds = estimate_work(points, samples, solver, wheels)
    if not math.isfinite(seconds) or seconds > MAX_WORK_SECONDS:
        raise error(
            f"{what}: {points:.3g} solves ({solver}) of {samples:.3g} samples and "
            f"{wheels:g} wheels would take about {_duration(seconds)} here; the limit is "
            f"{_duration(MAX_WORK_SECONDS)} of work: use fewer values, cases or a shorter "
            "profile (--start/--end), or split the run"
        )
    memory = available_memory_bytes()
    if kept_bytes > MEMORY_SHARE * memory:
        raise error(
            f"{what}: its results would keep {_bytes(kept_bytes)} in memory; this machine has "
            f"{_bytes(memory)} available: use fewer values, cases or a shorter profile"
        )
    if seconds > WORK_NOTE_SECONDS:
        from pitchroll.base.warn import emit

        emit(f"{what}: about {_duration(seconds)} of work ({points:.3g} solves of "
             f"{samples:.3g} samples)")
    return seconds
