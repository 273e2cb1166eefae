"""How a finite, measured profile becomes the road both solvers drive on.

Two boundary treatments, shared by :mod:`pitchroll.spectral` and
:mod:`pitchroll.timedomain` so that either solver can be swapped for the other:

``"periodic"``
    The seed paper's method exactly: the profile is one period of a periodic road
    and the response is the steady-state periodic one. Nothing is detrended,
    tapered or filtered; every sample enters the statistics.

``"lead-in"`` (the default for measured profiles)
    1. Each track's least-squares line (the grade) is removed; a steady grade
       changes no tire force but makes a huge wrap-around jump.
    2. Each track is offset to start at zero: the vehicle starts in static
       equilibrium on the first sample (the static loads of a statically
       determinate two-contact vehicle do not depend on constant offsets).
    3. The vehicle drives from rest; the start-up transient is excluded by
       discarding a lead-in: the distance in which the slowest vehicle mode
       decays to 1 % (:data:`LEAD_IN_DECAY`), plus the spacing l for the
       bicycle model (contact 2 reaches the first sample only after l).

    The spectral solver realizes this exactly as a linear (not circular)
    convolution: the track is extended by a smooth (cubic Hermite) return to zero and a
    flat zero stretch long enough for the response to die out to 1e-12
    (:data:`PAD_DECAY`), so the periodic solution of the extended road equals
    the response from rest on the measured one.

``"closed"`` (the default; fast for large sweeps)
    The grade (the line through the first and last samples) is removed and the
    measured track is closed into a loop by a power-complementary crossfade: its
    last n_c samples are faded out (cos) onto its first n_c samples faded in (sin),
    n_c covering :data:`CLOSURE_M` (at most :data:`CLOSURE_FRACTION` of the record,
    at least 8 samples), lengthened a little so that the loop is a fast transform
    size. The vehicle drives that loop in periodic steady state: no wrap-around
    jump (the loop is continuous), no start-up transient, every measured sample
    counts, and the statistics follow by Parseval without inverse transforms, as for
    ``periodic``. Nothing synthetic is added: with weights whose squares sum to one
    the crossfaded stretch has the road's own variance and spectrum (for stretches
    that are uncorrelated, as a road's ends are), so it biases no statistic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from pitchroll.errors import OptionError, ProfileError
from pitchroll.model import slowest_decay_rate
from pitchroll.profile import RoadProfile
from pitchroll.vehicle import MODELS, Vehicle

Boundary = Literal["periodic", "lead-in", "closed"]
BOUNDARIES: tuple[str, ...] = ("periodic", "lead-in", "closed")
DEFAULT_BOUNDARY: Boundary = "closed"
#: Boundaries whose tracks are one period of a periodic road (Parseval applies).
PERIODIC: tuple[str, ...] = ("periodic", "closed")
#: Amplitude ratio the start-up transient must decay to inside the lead-in [-].
LEAD_IN_DECAY = 0.01
#: Amplitude ratio the response must decay to inside the spectral solver's zero pad [-].
PAD_DECAY = 1e-12
#: Length of the smooth return to zero appended to each track [m] (at least 4 samples).
RAMP_M = 5.0
#: Length of the crossfade that closes a measured profile into a loop [m] (``closed``)...
CLOSURE_M = 10.0
#: ... but at most this fraction of the record, and at least 8 samples.
CLOSURE_FRACTION = 0.05
#: Base of the end slopes the closing connector matches [m].
SLOPE_BASE_M = 2.0
#: Travel time the spectral solver's zero pad covers at least [s]. Making the pad depend
#: on the speed only (not on the vehicle, unless its response outlasts this) keeps the
#: transform length, and so every bit of the result, the same across a parameter sweep.
PAD_TIME_S = 60.0


@dataclass(frozen=True)
class Setup:
    """The validated analysis set-up common to both solvers.

    Attributes
    ----------
    tracks : ndarray, shape (n_inputs, n)
        The conditioned input tracks [m]: left/right for ``axle``, one track for
        ``bicycle`` (contact 2 follows on the same track) and ``quarter``.
    dx_m : float
        Sample spacing [m].
    x0_m : float
        Station of the first sample [m].
    model, boundary : str
    spacing_m : float or None
        Contact spacing l of the bicycle model [m].
    lead_in_m : float
        Distance excluded from the statistics at the start [m] (0 for periodic).
    first_sample : int
        Index of the first sample that enters the statistics.
    steps : tuple of str
        The conditioning applied (for the result's metadata).
    """

    tracks: NDArray[np.float64]
    dx_m: float
    x0_m: float
    model: str
    boundary: str
    spacing_m: float | None
    lead_in_m: float
    first_sample: int
    steps: tuple[str, ...]
    source: str

    @property
    def n_samples(self) -> int:
        """Samples per input track."""
        return int(self.tracks.shape[1])

    @property
    def periodic(self) -> bool:
        """The tracks are one period of a periodic road (``periodic`` and ``closed``)."""
        return self.boundary in PERIODIC


def check_lead_in(boundary: str, lead_in_m: float | None) -> None:
    """Refuse a lead-in that is not a finite distance >= 0, or one given for ``periodic``."""
    if lead_in_m is None:
        return
    if boundary != "lead-in" and lead_in_m != 0:
        raise OptionError("a lead-in applies to boundary 'lead-in' only")
    if not (isinstance(lead_in_m, (int, float)) and math.isfinite(lead_in_m) and lead_in_m >= 0):
        raise OptionError(f"lead-in must be a distance >= 0 m, got {lead_in_m!r}")


def check_spacing(profile: RoadProfile, spacing_m: float | None) -> None:
    """Refuse a bicycle spacing of half the profile or more (the delay would wrap around)."""
    if spacing_m is not None and spacing_m >= profile.length_m / 2:
        raise OptionError(
            f"spacing {spacing_m:g} m must be below half the profile length "
            f"({profile.length_m / 2:g} m of {profile.length_m:g} m)"
        )


def check_vehicle(vehicle: Vehicle, model: str) -> None:
    """Refuse a quarter car without sprung mass (alpha = 1 puts all of M_s on contact 2)."""
    if model == "quarter" and (1.0 - vehicle.alpha) * vehicle.sprung_mass <= 0:
        raise OptionError(
            "the quarter car carries (1 - alpha) M_s; alpha = 1 leaves it no sprung mass: "
            "use alpha < 1"
        )


def check_options(model: str, boundary: str, speed_m_s: float, spacing_m: float | None) -> None:
    """Refuse unknown models/boundaries, bad speeds, a missing or stray spacing."""
    if model not in MODELS:
        raise OptionError(f"unknown model '{model}'; allowed: {', '.join(MODELS)}")
    if boundary not in BOUNDARIES:
        raise OptionError(f"unknown boundary '{boundary}'; allowed: {', '.join(BOUNDARIES)}")
    if not (isinstance(speed_m_s, (int, float)) and math.isfinite(speed_m_s) and speed_m_s > 0):
        raise OptionError(f"speed must be a number > 0, got {speed_m_s!r}")
    if model == "bicycle":
        if spacing_m is None:
            raise OptionError("the bicycle model needs the contact spacing l (--spacing, m)")
        if not (math.isfinite(spacing_m) and spacing_m > 0):
            raise OptionError(f"spacing must be > 0 m, got {spacing_m!r}")
    elif spacing_m is not None:
        raise OptionError(
            f"spacing applies to the bicycle model only (model '{model}' uses alpha and beta)"
        )


def settle_distance_m(vehicle: Vehicle, model: str, speed_m_s: float, decay: float) -> float:
    """Distance [m] in which the slowest mode's amplitude decays by the factor `decay`."""
    rate = slowest_decay_rate(vehicle, model)
    if rate <= 0:
        raise OptionError(
            "the vehicle has an undamped mode (all damping zero?); a lead-in cannot be "
            "found: use boundary 'periodic'"
        )
    return speed_m_s * math.log(1.0 / decay) / rate


def setup(
    profile: RoadProfile,
    vehicle: Vehicle,
    model: str,
    speed_m_s: float,
    *,
    spacing_m: float | None = None,
    boundary: str = DEFAULT_BOUNDARY,
    lead_in_m: float | None = None,
) -> Setup:
    """Validate options and condition the profile's tracks for `boundary`."""
    check_options(model, boundary, speed_m_s, spacing_m)
    check_lead_in(boundary, lead_in_m)
    check_vehicle(vehicle, model)
    if model == "axle":
        if profile.n_tracks != 2:
            raise ProfileError(
                f"{profile.source}: the axle (roll) model needs two tracks (left, right); the "
                "profile has one: use --model bicycle or quarter"
            )
        tracks = profile.elevation_m
    else:
        tracks = profile.elevation_m[:1]
    check_spacing(profile, spacing_m)
    lead = 0.0
    if boundary == "lead-in":
        if lead_in_m is None:
            lead = settle_distance_m(vehicle, model, speed_m_s, LEAD_IN_DECAY)
            if model == "bicycle" and spacing_m is not None:
                lead += spacing_m
        else:
            lead = float(lead_in_m)
    return condition(profile, tracks, model=model, boundary=boundary, lead_m=lead,
                     spacing_m=spacing_m)


def setup_time_domain(
    profile: RoadProfile,
    vehicle: Vehicle,
    model: str,
    speed_m_s: float,
    *,
    solver: str,
    spacing_m: float | None = None,
    boundary: str = DEFAULT_BOUNDARY,
    lead_in_m: float | None = None,
) -> Setup:
    """:func:`setup` for the solvers that integrate the equations of motion in time.

    Parameters
    ----------
    solver : str
        The solver's name for the message ("time-domain", "nonlinear").

    Raises
    ------
    OptionError
        Also for beta = 0 with a two-contact model: the rotational mass matrix is
        singular (the spectral solver handles that limit exactly).
    """
    st = setup(profile, vehicle, model, speed_m_s, spacing_m=spacing_m, boundary=boundary,
               lead_in_m=lead_in_m)
    if model != "quarter" and vehicle.beta <= 0:
        raise OptionError(
            f"the {solver} solver needs beta > 0 (beta = 0 makes the mass matrix "
            "singular); use the spectral solver for beta = 0"
        )
    return st


def condition(
    profile: RoadProfile,
    tracks: NDArray[np.float64],
    *,
    model: str,
    boundary: str,
    lead_m: float = 0.0,
    spacing_m: float | None = None,
) -> Setup:
    """Condition the input `tracks` (rows of ``profile.elevation_m``) for `boundary`.

    The step every model shares, after its own checks: :func:`setup` for the two-contact
    models, :mod:`pitchroll.multibody` for whole vehicles (any number of tracks).

    Parameters
    ----------
    profile : RoadProfile
        The profile the tracks come from (grid, source).
    tracks : ndarray, shape (n_inputs, n)
        The tracks the model drives on [m].
    model, boundary : str
    lead_m : float
        For ``lead-in``: the distance excluded from the statistics [m].
    spacing_m : float, optional
        Recorded in the set-up (bicycle model).
    """
    steps: list[str] = []
    first = 0
    lead = 0.0
    if boundary == "lead-in":
        x = profile.distance_m - profile.distance_m.mean()
        slope = (tracks - tracks.mean(axis=1, keepdims=True)) @ x / (x @ x)
        detrended = tracks - tracks.mean(axis=1, keepdims=True) - slope[:, None] * x[None, :]
        tracks = detrended - detrended[:, :1]
        steps.append("grade removed (least-squares line per track)")
        steps.append("offset to start at 0 (vehicle starts in static equilibrium)")
        lead = float(lead_m)
        if lead >= profile.length_m or profile.n_samples - math.ceil(lead / profile.dx_m) < 16:
            raise ProfileError(
                f"{profile.source}: the profile ({profile.length_m:g} m) is not longer than "
                f"the lead-in of {lead:.1f} m needed at this speed to let the start-up "
                "transient die out; use a longer profile, a shorter --lead-in or "
                "--boundary periodic"
            )
        first = int(math.ceil(lead / profile.dx_m - 1e-9))
        steps.append(f"first {lead:.2f} m excluded from the statistics (start-up transient)")
    elif boundary == "closed":
        # the grade as the line through the end samples: the two ends the crossfade joins
        # then lie at the same level
        # (row by row, in place: the working set stays one copy of the tracks)
        n = profile.n_samples
        s = np.arange(n, dtype=float)
        s /= n - 1
        detrended = np.array(tracks, dtype=float)
        for row in detrended:
            start, rise = row[0], row[-1] - row[0]
            row -= start
            row -= rise * s
        del s
        want = min(CLOSURE_M, CLOSURE_FRACTION * profile.length_m)
        n_min = max(8, int(round(want / profile.dx_m)))
        loop = _smooth_length_below(n - n_min)  # a fast transform size
        n_fade = n - loop
        if n_fade > n // 4:
            raise ProfileError(
                f"{profile.source}: {n} samples are too few for the closed boundary (its "
                f"crossfade of {n_fade} samples would be a quarter of the record or more); "
                "use --boundary periodic"
            )
        tracks = crossfade_loop(detrended, n_fade, in_place=True)
        del detrended
        steps.append("grade removed (line through the first and last samples per track)")
        steps.append(
            f"closed into a loop of {loop} samples: the last {n_fade} samples "
            f"({n_fade * profile.dx_m:g} m, from {profile.x0_m + loop * profile.dx_m:g} m) "
            "crossfaded onto the first"
        )
    return Setup(
        tracks=np.asarray(tracks, dtype=float),
        dx_m=profile.dx_m,
        x0_m=profile.x0_m,
        model=model,
        boundary=boundary,
        spacing_m=spacing_m,
        lead_in_m=lead,
        first_sample=first,
        steps=tuple(steps),
        source=profile.source,
    )


def _fast_length(n: int) -> int:
    """The smallest 5-smooth length >= n (a fast transform size for pocketfft).

    The same numbers as ``scipy.fft.next_fast_len(n, real=True)`` (checked in the tests),
    computed here because importing scipy.fft costs a CLI run about 0.15 s.
    """
    best = 1 << max(0, (n - 1).bit_length())
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            m = p35
            while m < n:
                m *= 2
            best = min(best, m)
            p35 *= 3
        p5 *= 5
    return best


def _smooth_length_below(n: int) -> int:
    """The largest 11-smooth length <= n: pocketfft's own radices (2, 3, 4, 5, 7, 11), so a
    fast transform size; dense enough to lie within about 1 % of n."""
    best = 1
    p11 = 1
    while p11 <= n:
        p7 = p11
        while p7 <= n:
            p5 = p7
            while p5 <= n:
                p3 = p5
                while p3 <= n:
                    m = p3
                    while m * 2 <= n:
                        m *= 2
                    best = max(best, m)
                    p3 *= 3
                p5 *= 5
            p7 *= 7
        p11 *= 11
    return best


def crossfade_loop(
    tracks: NDArray[np.float64], n_fade: int, in_place: bool = False
) -> NDArray[np.float64]:
    """Close tracks into a loop of ``n - n_fade`` samples: the last `n_fade` samples fade out
    (cos) onto the first `n_fade`, which fade in (sin).

    With theta rising from 0 to pi/2 across the stretch, sample i < n_fade of the loop is
    ``sin(theta_i) z[i] + cos(theta_i) z[n - n_fade + i]``; the loop's end (z[n - n_fade - 1])
    runs on into its start (about z[n - n_fade]) and its stretch's end (about z[n_fade - 1])
    into z[n_fade], so it is continuous, and sin^2 + cos^2 = 1 keeps the variance of
    uncorrelated stretches. With `in_place` the loop is a view of `tracks`, overwritten.
    """
    n = tracks.shape[1]
    theta = 0.5 * np.pi * (np.arange(n_fade) + 0.5) / n_fade
    faded = np.sin(theta) * tracks[:, :n_fade] + np.cos(theta) * tracks[:, n - n_fade :]
    loop = tracks[:, : n - n_fade] if in_place else tracks[:, : n - n_fade].copy()
    loop[:, :n_fade] = faded
    return loop


def pad_samples(vehicles: list[Vehicle], model: str, speed_m_s: float, dx_m: float) -> int:
    """Zero-pad length [samples] after which every vehicle's response has died out to
    :data:`PAD_DECAY`: :data:`PAD_TIME_S` of travel, longer only for a vehicle whose
    response outlasts it (the return-to-zero ramp included)."""
    dist = max(settle_distance_m(v, model, speed_m_s, PAD_DECAY) for v in vehicles)
    dist = max(dist, PAD_TIME_S * speed_m_s)
    return int(math.ceil((dist + RAMP_M) / dx_m)) + 4


def extend(tracks: NDArray[np.float64], n_total: int, dx_m: float) -> NDArray[np.float64]:
    """Tracks followed by a smooth return to zero over :data:`RAMP_M`, then zeros.

    The return is a cubic Hermite curve from the last sample's value and slope to
    zero value and slope, so the extended road has a continuous slope and the
    spectral method's band-limited road does not ring at the end of the data.
    """
    n = tracks.shape[1]
    out = np.zeros((tracks.shape[0], n_total))
    out[:, :n] = tracks
    n_ramp = max(4, int(round(RAMP_M / dx_m)))
    n_ramp = min(n_ramp, n_total - n)
    length = (n_ramp + 1) * dx_m
    s = np.arange(1, n_ramp + 1) / (n_ramp + 1)
    slope = (tracks[:, -1] - tracks[:, -2]) / dx_m
    h00 = 2 * s**3 - 3 * s**2 + 1
    h10 = s**3 - 2 * s**2 + s
    out[:, n : n + n_ramp] = tracks[:, -1:] * h00 + (slope * length)[:, None] * h10
    return out
