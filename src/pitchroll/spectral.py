"""The spectral method of the seed paper: forces as sums over the profile's Fourier components.

The profile's spectrum is computed once (``rfft``); each component of spatial
frequency kappa excites the vehicle at omega = kappa v (paper, text before
Eq 8) and the dynamic pavement force is the sum of the component responses
(Eqs 6-7, with the exact solution of Eqs 1-5 from :mod:`pitchroll.model`).
For the bicycle model the rear contact sees the same track delayed by l:
Z_2 = Z_1 exp(-i kappa l) (paper Eq 16's factor), which is exact for any l,
integer multiple of dx or not.

Statistics. With ``boundary="periodic"`` the standard deviations follow from the
force spectrum by Parseval, without an inverse transform:
``var F = (2 / N^2) sum_{k=1}^{N/2-1} |F_k|^2`` and likewise for dF/dt with
``|i omega_k F_k|^2``. With ``boundary="lead-in"`` (see :mod:`pitchroll.boundary`)
the forces are transformed back and the statistics taken over the window
after the lead-in. In both, the Nyquist component of an even-length record is
left out: a sampled cosine at Nyquist has no defined phase or derivative.

Transforms use ``numpy.fft`` (pocketfft); the padded length for ``lead-in`` is
rounded up with ``scipy.fft.next_fast_len``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from pitchroll import boundary as bnd
from pitchroll.model import ModelParameters, axle_response, quarter_response
from pitchroll.profile import RoadProfile
from pitchroll.result import Result
from pitchroll.tire import footprint_factor
from pitchroll.vehicle import Vehicle

CArray = NDArray[np.complex128]


@dataclass(frozen=True)
class RoadSpectrum:
    """A conditioned profile's spectrum, computed once and reused for every parameter set.

    Attributes
    ----------
    setup : boundary.Setup
        The conditioned tracks and options.
    spectra : ndarray, shape (n_inputs, n_freq), complex
        ``rfft`` of each (extended) input track [m].
    kappa_rad_per_m : ndarray, shape (n_freq,)
        Angular spatial frequency of each component [rad/m].
    n_fft : int
        Transform length [samples] (= number of samples for periodic).
    """

    setup: bnd.Setup
    spectra: CArray
    kappa_rad_per_m: NDArray[np.float64]
    n_fft: int

    @property
    def n_data(self) -> int:
        """Samples of measured road in the transform."""
        return self.setup.n_samples


def road_spectrum(setup: bnd.Setup, pad_samples: int = 0) -> RoadSpectrum:
    """Transform the conditioned tracks once.

    Parameters
    ----------
    setup : boundary.Setup
        From :func:`pitchroll.boundary.setup`.
    pad_samples : int
        For ``lead-in``: samples of return-to-zero and flat road appended
        (:func:`pitchroll.boundary.pad_samples`); the transform length is rounded up
        to a fast FFT size. Ignored for ``periodic``.
    """
    n = setup.n_samples
    if setup.periodic:
        n_fft = n
        tracks = setup.tracks
    else:
        from scipy.fft import next_fast_len

        n_fft = next_fast_len(n + max(pad_samples, 8), real=True)
        tracks = bnd.extend(setup.tracks, n_fft, setup.dx_m)
    # row by row into one array: the transform's working set is one row, not all tracks
    spectra = np.empty((tracks.shape[0], n_fft // 2 + 1), dtype=complex)
    for i, row in enumerate(tracks):
        spectra[i] = np.fft.rfft(row)
    if n_fft % 2 == 0:
        spectra[:, -1] = 0.0  # Nyquist component left out (see module docstring)
    kappa = np.asarray(2.0 * np.pi * np.arange(spectra.shape[-1]) / (n_fft * setup.dx_m),
                       dtype=float)
    return RoadSpectrum(setup=setup, spectra=spectra, kappa_rad_per_m=kappa, n_fft=n_fft)


#: Frequencies per block when one parameter set is solved (bounds the working set of the
#: response formulas to a few arrays of this length, whatever the profile's length).
FREQUENCY_BLOCK = 1 << 15


def force_spectra(
    road: RoadSpectrum,
    params: ModelParameters,
    speed_m_s: float,
    spacing_m: float | None = None,
    *,
    out: CArray | None = None,
) -> CArray:
    """Spectra of the dynamic pavement forces, for all parameter sets at once.

    Parameters
    ----------
    road : RoadSpectrum
    params : ModelParameters
        Arrays of shape ``P`` that broadcast against ``(n_freq,)`` (e.g. ``(n, 1)``).
    speed_m_s : float
        Speed [m/s]; omega = kappa v.
    spacing_m : float, optional
        Contact spacing l for the bicycle model [m].
    out : ndarray, shape (n_contacts, n_freq), complex, optional
        For one parameter set: where to write the force spectra; it may be
        ``road.spectra`` itself (each block of frequencies is read before it is
        written), which saves a copy when the road spectrum is not needed again.

    Returns
    -------
    ndarray, shape ``(n_contacts, *broadcast(P, n_freq))``, complex
        Force spectrum per contact [N] (rfft convention). One parameter set (0-d
        parameters) is solved in blocks of :data:`FREQUENCY_BLOCK` frequencies, so that
        the working set stays a small multiple of the profile's samples.
    """
    n_freq = road.kappa_rad_per_m.size
    if np.ndim(params.sprung_mass) == 0 and (n_freq > FREQUENCY_BLOCK or out is not None):
        n_contacts = 1 if road.setup.model == "quarter" else 2
        if out is None:
            out = np.empty((n_contacts, n_freq), dtype=complex)
        for lo in range(0, n_freq, FREQUENCY_BLOCK):
            part = slice(lo, min(lo + FREQUENCY_BLOCK, n_freq))
            sub = RoadSpectrum(setup=road.setup, spectra=road.spectra[:, part],
                               kappa_rad_per_m=road.kappa_rad_per_m[part], n_fft=road.n_fft)
            out[:, part] = _force_spectra(sub, params, speed_m_s, spacing_m)
        return out
    return _force_spectra(road, params, speed_m_s, spacing_m)


def _force_spectra(
    road: RoadSpectrum, params: ModelParameters, speed_m_s: float, spacing_m: float | None
) -> CArray:
    """:func:`force_spectra` in one piece."""
    model = road.setup.model
    kappa = road.kappa_rad_per_m
    omega = kappa * speed_m_s
    z1, z2 = contact_inputs(road, params, spacing_m)
    if model == "quarter":
        return np.asarray(quarter_response(omega, params) * z1)[np.newaxis]
    h11, h12, h21, h22 = axle_response(omega, params)
    return np.stack(np.broadcast_arrays(h11 * z1 + h12 * z2, h21 * z1 + h22 * z2))


def contact_inputs(
    road: RoadSpectrum, params: ModelParameters, spacing_m: float | None = None
) -> tuple[CArray, CArray]:
    """The elevation spectra each contact feels: its track, delayed and seen through its
    tire footprint.

    Contact 2 of the bicycle model follows contact 1 at l on the same track:
    ``Z_2 = Z_1 exp(-i kappa l)`` (paper Eq 16's factor). Each contact's input is
    multiplied by its footprint's transfer ``sinc(kappa L / 2)`` (:mod:`pitchroll.tire`),
    exactly and independently of dx; ``L = 0`` is the paper's point contact.

    Returns
    -------
    z1, z2 : ndarray (complex), broadcast against the parameters
        Inputs of contacts 1 and 2 [m] (z2 is z1's for the quarter car, unused there).
    """
    model = road.setup.model
    kappa = road.kappa_rad_per_m
    z = road.spectra[0]
    z1 = z * footprint_factor(kappa, params.footprint1)
    if model == "quarter":
        return z1, z1
    if model == "axle":
        z2 = road.spectra[1]
    else:
        if spacing_m is None:
            raise ValueError("bicycle model needs spacing_m")
        z2 = z * np.exp(-1j * kappa * spacing_m)
    return z1, z2 * footprint_factor(kappa, params.footprint2)


def statistics(
    road: RoadSpectrum,
    forces: CArray,
    speed_m_s: float,
    first_sample: int | NDArray[np.int64] = 0,
    histories: bool = False,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64] | None,
           NDArray[np.float64] | None]:
    """Standard deviations of force [N] and rate [N/s] from force spectra.

    Parameters
    ----------
    road : RoadSpectrum
    forces : ndarray, shape (..., n_freq), complex
        From :func:`force_spectra`.
    speed_m_s : float
        Speed [m/s].
    first_sample : int
        First measured sample inside the statistics window (lead-in only).
    histories : bool
        Also return the force and rate histories over the window.

    Returns
    -------
    force_std_N, rate_std_N_per_s : ndarray, shape forces.shape[:-1]
    force_N, rate_N_per_s : ndarray or None, shape (..., n_window)
    """
    omega = road.kappa_rad_per_m * speed_m_s
    if road.setup.periodic and not histories:
        n = road.n_fft
        w = np.full(omega.shape, 2.0)
        w[0] = 0.0  # the mean is not part of the standard deviation
        if n % 2 == 0:
            w[-1] = 0.0
        f_sum = np.zeros(forces.shape[:-1])
        r_sum = np.zeros(forces.shape[:-1])
        w_rate = w * omega**2
        for lo in range(0, omega.size, FREQUENCY_BLOCK):  # in blocks: no full-length |F_k|^2
            part = forces[..., lo : lo + FREQUENCY_BLOCK]
            power = part.real**2 + part.imag**2  # |F_k|^2; |i omega F_k|^2 = omega^2 |F_k|^2
            f_sum += power @ w[lo : lo + FREQUENCY_BLOCK]
            r_sum += power @ w_rate[lo : lo + FREQUENCY_BLOCK]
        return np.sqrt(f_sum) / n, np.sqrt(r_sum) / n, None, None
    rate = forces * (1j * omega)
    f_hist = np.fft.irfft(forces, n=road.n_fft, axis=-1)[..., : road.n_data]
    r_hist = np.fft.irfft(rate, n=road.n_fft, axis=-1)[..., : road.n_data]
    start = int(first_sample)
    f_hist = f_hist[..., start:]
    r_hist = r_hist[..., start:]
    f_std = f_hist.std(axis=-1)
    r_std = r_hist.std(axis=-1)
    if histories:
        return f_std, r_std, f_hist, r_hist
    return f_std, r_std, None, None


def analyze(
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
) -> Result:
    """Dynamic pavement forces by the spectral method.

    Parameters
    ----------
    profile : RoadProfile
        Two tracks for ``axle``; the first track is used by ``bicycle`` and ``quarter``.
    vehicle : Vehicle
    model : {"axle", "bicycle", "quarter"}
    speed_m_s : float
        Speed [m/s].
    spacing_m : float, optional
        Contact spacing l [m], bicycle model only.
    boundary : {"closed", "lead-in", "periodic"}
        See :mod:`pitchroll.boundary`. ``periodic`` with ``footprint_m=0`` is the seed
        paper's method exactly.
    lead_in_m : float, optional
        Override the lead-in excluded from the statistics [m].
    histories : bool
        Keep force and rate histories in the result.
    footprint_m : float, optional
        Tire footprint length for every contact [m] (:mod:`pitchroll.tire`); default the
        vehicle's ``tire_footprint`` (0.25 m unless the vehicle says otherwise); 0 is the
        paper's point contact.

    Returns
    -------
    Result
        With the footprint used, the band covered, and the lift-off check of the
        linear answer (``lift_off_fraction``); band-limited profiles and lift-off are
        warned about (:mod:`pitchroll.warn`) and recorded in ``warnings``.
    """
    vehicle = with_footprint(vehicle, footprint_m)
    st = bnd.setup(
        profile, vehicle, model, speed_m_s, spacing_m=spacing_m, boundary=boundary,
        lead_in_m=lead_in_m,
    )
    pad = 0
    if st.boundary == "lead-in":
        pad = bnd.pad_samples([vehicle], model, speed_m_s, st.dx_m)
    road = road_spectrum(st, pad)
    # the conditioned tracks are not needed after the transform (only their shape is)
    st = replace(st, tracks=np.broadcast_to(np.float64(0.0), st.tracks.shape))
    road = replace(road, setup=st)
    n_contacts = 1 if model == "quarter" else 2
    # the road spectrum is not used again: the force spectra overwrite it when shapes match
    forces = force_spectra(road, ModelParameters.from_vehicle(vehicle), speed_m_s, spacing_m,
                           out=road.spectra if road.spectra.shape[0] == n_contacts else None)
    f_std, r_std, f_hist, r_hist = statistics(
        road, forces, speed_m_s, st.first_sample, histories=histories
    )
    lift = None
    if f_hist is None:  # the lift-off check needs the force over the window, contact by contact
        static = np.asarray(vehicle.static_loads(st.model), dtype=float)  # type: ignore[arg-type,type-var]
        lift = np.empty(static.size)
        for c in range(static.size):
            window = np.fft.irfft(forces[c], n=road.n_fft)[st.first_sample : road.n_data]
            window += static[c]
            lift[c] = np.count_nonzero(window <= 0.0) / window.size
    return make_result("spectral", st, vehicle, speed_m_s, f_std, r_std, f_hist, r_hist,
                       profile.history, lift_off_fraction=lift, lift_off_checked=True)


def with_footprint(vehicle: Vehicle, footprint_m: float | None) -> Vehicle:
    """The vehicle with every tire's footprint set to `footprint_m` [m] (None: unchanged)."""
    if footprint_m is None:
        return vehicle
    from pitchroll.tire import check_footprint

    length = check_footprint(footprint_m, "footprint_m")
    return vehicle.with_values(tire_footprint=(length, length))


def make_result(
    solver: str,
    st: bnd.Setup,
    vehicle: Vehicle,
    speed_m_s: float,
    f_std: NDArray[np.float64],
    r_std: NDArray[np.float64],
    f_hist: NDArray[np.float64] | None,
    r_hist: NDArray[np.float64] | None,
    history: tuple[str, ...],
    *,
    check_force_N: NDArray[np.float64] | None = None,
    lift_off_fraction: NDArray[np.float64] | None = None,
    lift_off_checked: bool = False,
    warn: bool = True,
) -> Result:
    """Assemble a :class:`Result` (shared by every solver of the two-contact models).

    Records the footprint, the band covered and the vehicle's wheel-hop frequency, and
    checks the answer: when the profile is too coarse for the speed
    (:func:`pitchroll.bandwidth.is_band_limited`) or, for a linear solver, when the total
    tire force (static + dynamic, `check_force_N` or the histories) drops to zero or below
    anywhere in the window, it warns in one line and records the warning.
    """
    from pitchroll import bandwidth as bw
    from pitchroll import tire
    from pitchroll.model import wheel_hop_hz
    from pitchroll.result import CONTACT_LABELS
    from pitchroll.warn import emit

    x = np.asarray(st.x0_m + st.dx_m * np.arange(st.first_sample, st.n_samples), dtype=float)
    static: NDArray[np.float64] = np.array(
        vehicle.static_loads(st.model), dtype=float)  # type: ignore[arg-type]
    n_contacts = static.size
    footprint = tuple(float(f) for f in vehicle.tire_footprint[:n_contacts])
    hop = wheel_hop_hz(vehicle, st.model)
    notes: list[str] = []
    band_hz = tire.bandwidth_hz(speed_m_s, st.dx_m)
    if bw.is_band_limited(band_hz, hop, st.dx_m, min(footprint)):
        notes.append(bw.message(st.source, st.dx_m, speed_m_s, band_hz, hop))
    force_for_check = check_force_N if check_force_N is not None else f_hist
    if lift_off_fraction is None and force_for_check is not None:
        lift_off_fraction = tire.lift_off_fraction(static, force_for_check)
        lift_off_checked = True
    if lift_off_checked and lift_off_fraction is not None:
        if np.any(lift_off_fraction > 0):
            labels = CONTACT_LABELS[st.model]
            shares = ", ".join(f"{label} {share:.2%}" for label, share
                               in zip(labels, lift_off_fraction, strict=True))
            notes.append(
                f"{st.source}: the wheels leave the road at {speed_m_s * 3.6:.4g} km/h "
                f"({shares} of the time): the linear model pulls on the road there; use "
                "--solver nonlinear"
            )
    recorded = tuple(emit(n) if warn else n for n in notes)
    return Result(
        solver=solver,
        model=st.model,
        boundary=st.boundary,
        speed_m_s=float(speed_m_s),
        spacing_m=st.spacing_m,
        vehicle=vehicle,
        static_load_N=static,
        force_std_N=np.asarray(f_std, dtype=float),
        rate_std_N_per_s=np.asarray(r_std, dtype=float),
        window_m=(float(x[0]), float(x[-1])),
        distance_m=x if f_hist is not None else None,
        force_N=f_hist,
        rate_N_per_s=r_hist,
        source=st.source,
        conditioning=(*history, *st.steps),
        lead_in_m=st.lead_in_m,
        contact_labels=CONTACT_LABELS[st.model],
        contact_offset_m=(0.0,) if st.model == "quarter" else
        (0.0, float(st.spacing_m or 0.0)),
        contact_track=(1,) if st.model == "quarter" else
        ((1, 2) if st.model == "axle" else (1, 1)),
        footprint_m=footprint,
        dx_m=float(st.dx_m),
        wheel_hop_hz=hop,
        lift_off_fraction=lift_off_fraction,
        warnings=recorded,
    )
