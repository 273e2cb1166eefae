"""The sweep's lift-off fractions of every seed model and boundary against an independent
count, beyond the axle of tests/test_sweep_lift_off_beta.py: each point's force histories in
double precision from the batched 4 x 4 solve of the equations of motion
(:func:`pitchroll.solvers.model.reference_response`; the quarter car's two-mass transfer
written out here), numpy's inverse transform, and the window each point's own plain
solve takes (:func:`pitchroll.solvers.road_setup.setup`: with ``lead-in``, from each
beta's own first sample, in a transform padded past the measured samples).

The bicycle (pitch) model, symmetric (the half-sum split) and not; the lead-in boundary;
a grid of another field with beta; a single beta; a road on which only some points lift a
wheel. The two counts may differ only where a sample's total load lies within
single-precision rounding of zero: a few samples of a window at most."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from pitchroll.road.synthetic import synthesize
from pitchroll.runs.sweep import run_sweep
from pitchroll.solvers import road_setup
from pitchroll.solvers.model import reference_response
from pitchroll.solvers.spectral import road_spectrum
from pitchroll.vehicles.tire import footprint_factor
from pitchroll.vehicles.two_contact import preset

SPEED = 80 / 3.6
BETAS = [0.0, 0.01, 0.05, 0.12, 0.3]
ROUGH = synthesize(1500.0, 0.05, iso_class="D", seed=8, band_cycles_per_m=(0.01, 3.0))
# ISO class B's lower end: only some betas and contacts lift off
MILD = synthesize(1500.0, 0.05, gd_n0_m3=4e-5, seed=5, band_cycles_per_m=(0.01, 3.0))


def quarter_force(omega: np.ndarray, v) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Pavement force per unit elevation of the two-mass quarter car [N/m]: unsprung m_1 on
    the tire (k_2, c_2), (1 - alpha) M_s on the suspension (k_1, c_1)."""
    m1, ms = v.unsprung_mass[0], (1.0 - v.alpha) * v.sprung_mass
    s = v.suspension_stiffness[0] + 1j * omega * v.suspension_damping[0]
    t = v.tire_stiffness[0] + 1j * omega * v.tire_damping[0]
    a11, a22 = -omega**2 * m1 + s + t, -omega**2 * ms + s
    y1 = t * a22 / (a11 * a22 - s * s)  # unsprung motion per unit elevation
    return t * (1.0 - y1)


def double_precision_shares(road, vehicles, model, boundary, spacing):  # type: ignore[no-untyped-def]
    """(n_points, n_contacts) shares of each point's own window with total load <= 0."""
    lead = 0.0 if boundary == "lead-in" else None
    st = road_setup.setup(road, vehicles[0], model, SPEED, spacing_m=spacing,
                          boundary=boundary, lead_in_m=lead)
    pad = (road_setup.pad_samples(list(vehicles), model, SPEED, st.dx_m)
           if boundary == "lead-in" else 0)
    spectrum = road_spectrum(st, pad)  # the conditioned road's transform (input, not checked)
    n_fft, n_data = spectrum.n_fft, spectrum.n_data
    kappa = 2 * np.pi * np.arange(n_fft // 2 + 1) / (n_fft * st.dx_m)
    out = []
    for v in vehicles:
        first = road_setup.setup(road, v, model, SPEED, spacing_m=spacing,
                                 boundary=boundary).first_sample
        z1 = spectrum.spectra[0] * footprint_factor(kappa, v.tire_footprint[0])
        if model == "quarter":
            forces = [quarter_force(kappa * SPEED, v) * z1]
        else:
            z2 = (spectrum.spectra[1] if model == "axle"
                  else spectrum.spectra[0] * np.exp(-1j * kappa * spacing))
            z2 = z2 * footprint_factor(kappa, v.tire_footprint[1])
            h = reference_response(kappa * SPEED, v)
            forces = [h[:, c, 0] * z1 + h[:, c, 1] * z2 for c in range(2)]
        static = v.static_loads(model)
        row = []
        for c, f in enumerate(forces):
            window = np.fft.irfft(f, n=n_fft)[first:n_data]
            row.append(np.count_nonzero(window <= -static[c]) / window.size)
        out.append(row)
    return np.array(out), n_data


CASES = [  # (name, road, alpha, model, grid, boundary, spacing)
    ("bicycle symmetric, lead-in", ROUGH, 0.5, "bicycle", {"beta": BETAS}, "lead-in", 4.0),
    ("bicycle alpha 0.42, lead-in", ROUGH, 0.42, "bicycle", {"beta": BETAS}, "lead-in", 4.0),
    ("bicycle symmetric, periodic", ROUGH, 0.5, "bicycle", {"beta": BETAS}, "periodic", 4.0),
    ("axle, lead-in", ROUGH, 0.5, "axle", {"beta": BETAS}, "lead-in", None),
    ("axle, alpha x beta", ROUGH, 0.5, "axle", {"alpha": [0.42, 0.5], "beta": BETAS},
     "closed", None),
    ("axle, beta x damping", ROUGH, 0.45, "axle",
     {"beta": BETAS, "suspension_damping_1": [6e3, 2e4]}, "lead-in", None),
    ("axle, one beta", ROUGH, 0.5, "axle", {"beta": [0.1]}, "periodic", None),
    ("quarter, lead-in", ROUGH, 0.5, "quarter", {"alpha": [0.3, 0.5]}, "lead-in", None),
    ("axle, some lift off", MILD, 0.42, "axle", {"beta": list(np.linspace(0, 0.3, 12))},
     "lead-in", None),
    ("bicycle, some lift off", MILD, 0.5, "bicycle", {"beta": list(np.linspace(0, 0.3, 12))},
     "periodic", 4.0),
]


@pytest.mark.parametrize(("road", "alpha", "model", "grid", "boundary", "spacing"),
                         [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_lift_off_equals_a_double_precision_count(road, alpha, model, grid, boundary,  # type: ignore[no-untyped-def]
                                                  spacing) -> None:
    vehicle = preset("seed-truck-axle").with_values(alpha=alpha)
    sweep = run_sweep([road], vehicle, model, [SPEED], grid, boundary=boundary,
                      spacing_m=spacing)
    assert sweep.lift_off_fraction is not None
    names = list(grid)
    points = []
    for combo in itertools.product(*grid.values()):
        v = vehicle
        for name, value in zip(names, combo, strict=True):
            pair = name.rsplit("_", 1)
            if pair[-1] in ("1", "2") and name not in ("beta", "alpha"):
                values = list(getattr(v, pair[0]))
                values[int(pair[-1]) - 1] = value
                v = v.with_values(**{pair[0]: tuple(values)})
            else:
                v = v.with_values(**{name: value})
        points.append(v)
    want, n = double_precision_shares(road, points, model, boundary, spacing)
    got = sweep.lift_off_fraction[0, 0].reshape(want.shape)
    if boundary == "lead-in" and "beta" in grid and len(grid["beta"]) > 1:
        firsts = {road_setup.setup(road, v, model, SPEED, spacing_m=spacing,
                                   boundary=boundary).first_sample for v in points}
        assert len(firsts) > 1  # each beta's own window, not one for all
    if road is MILD:
        assert np.any(want == 0) and np.any(want > 0)  # some points lift off, some not
    else:
        assert np.all(want > 1e-3)
    assert np.max(np.abs(got - want)) * n <= 3, (got - want) * n
