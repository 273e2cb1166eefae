"""The linearised solver (:mod:`pitchroll.solvers.linearised`): without elements it is the
spectral answer; friction going to zero goes to it in proportion; the Maxwell element in the
fast core equals a plain per-frequency solve; the fixed point converges from either start
to the same coefficients, which satisfy Eqs L1-L2; the Coulomb limit and the Gaussian
identity behind (L1); against the nonlinear solver within a justified bound; sweeps."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pitchroll.base.errors import OptionError
from pitchroll.road.io import read_conditioned
from pitchroll.runs.sweep import run_sweep
from pitchroll.solvers import linearised as lz
from pitchroll.solvers import multibody
from pitchroll.solvers.multibody_core import core_response, wheel_spectra
from pitchroll.solvers.solve import analyze
from pitchroll.solvers.spectral import road_spectrum
from pitchroll.vehicles.assembly import assemble
from pitchroll.vehicles.loading import load, load_whole_vehicle
from pitchroll.vehicles.suspension import elements

PROFILE = "src/pitchroll/data/michalsorel_profile_1.txt"


@pytest.fixture(scope="module")
def road():  # type: ignore[no-untyped-def]
    return read_conditioned(PROFILE, spikes="keep")


def _pitch_plane(name: str, **changes: float):  # type: ignore[no-untyped-def]
    desc = load_whole_vehicle(name).with_values({"wheel_paths": 1})
    return desc.with_values({f"axle.2.{k}": v for k, v in changes.items()}) if changes \
        else desc


def test_without_elements_it_is_the_spectral_answer(road) -> None:  # type: ignore[no-untyped-def]
    """A linear vehicle (whole, or the seed's two-contact bicycle through its closed-form
    fast path) and a friction limit of 0 give the spectral solver's numbers bit for bit."""
    speed = 60 / 3.6
    for vehicle in (_pitch_plane("single-unit-2axle"),
                    load("seed-truck-axle", model="bicycle", spacing_m=5.0),
                    _pitch_plane("single-unit-2axle", suspension_friction=0.0,
                                 friction_deflection=1e-3)):
        spectral = analyze(road, vehicle, speed, histories=False)
        linear = analyze(road, vehicle, speed, solver="linearised", histories=False)
        assert linear.solver == "linearised"
        assert np.array_equal(linear.force_std_N, spectral.force_std_N)
        assert np.array_equal(linear.rate_std_N_per_s, spectral.rate_std_N_per_s)


def test_friction_to_zero_goes_to_the_linear_answer(road) -> None:  # type: ignore[no-untyped-def]
    """A friction limit of 1 mN gives the spectral DLC to 1e-6, and the distance grows in
    proportion to F_c (a tiny friction is a stuck pack of stiffness F_c / beta: a first-order
    change), so the agreement is not a path that ignores the friction."""
    speed = 60 / 3.6
    linear = analyze(road, _pitch_plane("single-unit-2axle"), speed, histories=False)
    gaps = []
    for fc in (1e-3, 1e-1):
        v = _pitch_plane("single-unit-2axle", suspension_friction=fc, friction_deflection=1e-3)
        res = analyze(road, v, speed, solver="linearised", histories=False)
        gaps.append(float(np.max(np.abs(res.force_std_N / linear.force_std_N - 1))))
    assert 0 < gaps[0] < 1e-6
    assert gaps[1] / gaps[0] == pytest.approx(100, rel=0.05)


def test_maxwell_element_in_the_core_equals_a_plain_solve(road) -> None:  # type: ignore[no-untyped-def]
    """The fast core's corner impedance with ``corner_equivalent`` against the plain
    per-frequency solve of ``(K + i w C - w^2 M + (k_e + a i w / (i w + b)) h h^T) q``:
    the same force spectra to 1e-9 of their largest."""
    v = assemble(_pitch_plane("rigid-2axle-steel-leaf"))
    els = elements(v)
    assert els is not None
    st = multibody.setup(road, v, 20.0)
    spec = road_spectrum(st)
    omega = spec.kappa_rad_per_m[:3000] * 20.0
    z = wheel_spectra(spec, v, v.wheel_footprint_m)[:, :3000]
    ke, a, b = 2e5, 3e6, 40.0
    eq = np.zeros((len(v.corner_wheels), 3))
    for w in els.wheels:
        eq[v.corner_wheels.index(w)] = (ke, a, b)
    fast, _, _ = core_response(omega, [dataclasses.replace(v, corner_equivalent=eq)], z)
    iw = 1j * omega[:, None, None]
    h = els.deflection_rows  # (n_el, n)
    extra = (ke + a * iw / (iw + b)) * (h.T @ h)[None]
    dyn = v.K + iw * v.C - (omega**2)[:, None, None] * v.M + extra
    rhs = (v.Kz + iw * v.Cz) @ z.T[:, :, None]
    q = np.linalg.solve(dyn, rhs)[..., 0]
    t = v.tire_stiffness_N_m + 1j * omega[:, None] * v.tire_damping_Ns_m
    plain = (t * (z.T - q @ v.contact_rows.T)).T
    assert np.max(np.abs(fast[0] - plain)) < 1e-9 * np.max(np.abs(plain))


@pytest.mark.parametrize("boundary", ["closed", "lead-in"])
def test_fixed_point_converges_from_either_start(road, boundary: str) -> None:  # type: ignore[no-untyped-def]
    """From the stuck pack and from a sliding one the iteration converges (the last change
    at most the tolerance, the changes shrinking) to the same coefficients to 1e-7, and the
    converged coefficients satisfy Eqs L1-L2 with the moments of their own response."""
    v = assemble(_pitch_plane("rigid-2axle-steel-leaf"))
    speed = 60 / 3.6
    out = {}
    for start in ("stuck", "sliding"):
        changes: list[float] = []
        lin = lz.linearise_many(road, [v], speed, boundary=boundary, start=start,  # type: ignore[arg-type]
                                on_iteration=lambda k, c, seen=changes: seen.append(c))[0]
        assert lin is not None
        assert lin.change <= lz.TOLERANCE and changes[-1] == lin.change
        assert changes[-1] < 1e-3 * changes[len(changes) // 2]
        out[start] = lin
    s, g = out["stuck"], out["sliding"]
    for name in ("stiffness_N_m", "rate_per_s", "velocity_std_m_s", "power_W"):
        assert getattr(s, name) == pytest.approx(getattr(g, name), rel=1e-7)
    a, b = lz.friction_coefficients(s.elements.friction_N, s.elements.friction_deflection_m,
                                    s.velocity_std_m_s, s.power_W)
    assert a == pytest.approx(s.stiffness_N_m, rel=1e-7)
    assert b == pytest.approx(s.rate_per_s, rel=1e-7)
    # the pack neither fully stuck nor sliding here: b is of the order of the wheel hop's w
    assert 10 < s.rate_per_s[0] < 500


def test_gaussian_identity_behind_L1() -> None:
    """``E[sign(x) y] = sqrt(2/pi) E[x y] / sigma_x`` and ``E|x| = sqrt(2/pi) sigma_x`` for
    zero-mean jointly Gaussian x, y (Eq L1), by sampling: within 5 standard errors."""
    rng = np.random.default_rng(7)
    n = 400_000
    x = 0.3 * rng.standard_normal(n)
    y = 0.8 * x + 0.5 * rng.standard_normal(n)
    lhs, rhs = np.sign(x) * y, lz.GAUSS * x * y / 0.3
    assert abs(lhs.mean() - rhs.mean()) < 5 * (lhs - rhs).std() / math.sqrt(n)
    assert abs(np.abs(x).mean() - lz.GAUSS * 0.3) < 5 * np.abs(x).std() / math.sqrt(n)


def test_coulomb_limit(road) -> None:  # type: ignore[no-untyped-def]
    """beta -> 0 (ideal Coulomb friction): the pack slides (b >> w) and its damping a / b goes
    to ``F_c sqrt(pi/8) / sigma_v`` (module docstring), pi/4 of Caughey's
    ``F_c sqrt(2/pi) / sigma_v``: to 1e-2 at beta = 0.01 mm, the smallest plausible (there
    b is about 60 w of the wheel hop)."""
    v = assemble(_pitch_plane("rigid-2axle-steel-leaf", friction_deflection=1e-5))
    lin = lz.linearise_many(road, [v], 60 / 3.6)[0]
    assert lin is not None
    fc, sv = lin.elements.friction_N, lin.velocity_std_m_s
    damping = lin.stiffness_N_m / lin.rate_per_s
    assert damping == pytest.approx(fc * math.sqrt(math.pi / 8) / sv, rel=1e-2)
    assert damping == pytest.approx(math.pi / 4 * lz.coulomb_damping_Ns_m(fc, sv), rel=1e-2)


#: Measured (benchmarks/eval_linearised.py, the table of docs/suspensions.md): the drive
#: axle's linearised DLC and std(dF/dt) against the nonlinear ones, relative, on roads where
#: no wheel leaves the road and the nonlinear steady state repeats (no pooling: not chaotic).
MEASURED = {
    ("michalsorel", 60.0): (-0.105, -0.156),
    ("michalsorel", 90.0): (-0.059, -0.085),
    ("class C", 90.0): (0.071, 0.007),
}


def _margin(measured: float) -> float:
    """The bound on a distance: the measured one, and a third of it or 3 % more, whichever
    is larger (a change of either solver that moves them apart by more fails)."""
    return abs(measured) + max(abs(measured) / 3, 0.03)


@pytest.mark.parametrize(("which", "kmh"), list(MEASURED))
def test_against_the_nonlinear_solver(road, which: str, kmh: float) -> None:  # type: ignore[no-untyped-def]
    """The steel leaf preset (pitch plane) on michalsorel_profile_1 and on the synthetic ISO
    8608 class C road of the table: both axles' DLC and std(dF/dt) within :func:`_margin` of
    the nonlinear answer, the drive axle's distance of the measured sign."""
    from pitchroll.road.profile import RoadProfile
    from pitchroll.road.synthetic import synthesize

    if which == "class C":
        syn = synthesize(1000.0, 0.05, iso_class="C", seed=2)
        road = RoadProfile(elevation_m=syn.elevation_m[:1], dx_m=syn.dx_m, source="class C")
    v = assemble(_pitch_plane("rigid-2axle-steel-leaf"))
    lin = analyze(road, v, kmh / 3.6, solver="linearised", histories=False)
    nl = analyze(road, v, kmh / 3.6, solver="nonlinear", histories=False)
    assert np.all(nl.lift_off_fraction == 0) and not nl.warnings  # well-conditioned
    d_dlc = lin.force_std_N / nl.force_std_N - 1
    d_rate = lin.rate_std_N_per_s / nl.rate_std_N_per_s - 1
    dlc_measured, rate_measured = MEASURED[which, kmh]
    assert np.all(np.abs(d_dlc) < _margin(dlc_measured))
    assert np.all(np.abs(d_rate) < _margin(rate_measured))
    assert np.sign(d_dlc[-1]) == np.sign(dlc_measured)
    assert any("linearised friction" in step for step in lin.conditioning)


def test_a_whole_truck_against_the_nonlinear_solver() -> None:
    """The 3-D tractor-semitrailer with a steel leaf drive axle on the two-track ISO 8608
    class B road of the table at 60 km/h (no lift-off, a repeating steady state): every
    wheel's DLC and std(dF/dt) within :func:`_margin` of the largest measured distance
    (3.4 % and 1.4 %)."""
    from pitchroll.road.synthetic import synthesize

    syn = synthesize(1000.0, 0.05, iso_class="B", seed=1)
    v = load("vbi2d-2a3-steel-leaf")
    lin = analyze(syn, v, 60 / 3.6, solver="linearised", histories=False)
    nl = analyze(syn, v, 60 / 3.6, solver="nonlinear", histories=False)
    assert np.all(nl.lift_off_fraction == 0) and not nl.warnings
    assert np.all(np.abs(lin.force_std_N / nl.force_std_N - 1) < _margin(0.034))
    assert np.all(np.abs(lin.rate_std_N_per_s / nl.rate_std_N_per_s - 1) < _margin(0.014))


def test_sweep_of_the_friction(road) -> None:  # type: ignore[no-untyped-def]
    """A sweep of the friction limit with the linearised solver equals the points' own
    analyses (all points iterated together), its friction-free point the spectral answer;
    the spectral sweep of a vehicle with friction is refused in one line."""
    desc = _pitch_plane("rigid-2axle-steel-leaf")
    speed = 70 / 3.6
    values = [0.0, 2e3, 6e3]
    sw = run_sweep([road], desc, None, [speed], {"axle.2.suspension_friction": values},
                   solver="linearised")
    assert sw.solver == "linearised"
    for i, fc in enumerate(values):
        one = analyze(road, desc.with_values({"axle.2.suspension_friction": fc}), speed,
                      solver="linearised", histories=False)
        assert sw.force_std_N[0, 0, i] == pytest.approx(one.force_std_N, rel=1e-9)
    # friction makes the drive axle's force differ from the friction-free answer
    assert abs(sw.force_std_N[0, 0, 2, 1] / sw.force_std_N[0, 0, 0, 1] - 1) > 0.01
    with pytest.raises(OptionError, match="use --solver nonlinear"):
        run_sweep([road], desc, None, [speed], {"axle.2.suspension_friction": values})


def test_a_grid_without_friction_is_linear(road, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A spectral sweep judges point by point: friction set to 0 while another field is
    swept is a linear grid (each point the spectral answer of its own friction-free
    vehicle); friction above 0 at any point is refused in one line. (The steel-leaf truck
    without its bump stops: friction its only nonlinear element.)"""
    from importlib import resources

    text = (resources.files("pitchroll.data") / "vehicles" / "rigid-2axle-steel-leaf.toml"
            ).read_text(encoding="utf-8")
    leaf = tmp_path / "leaf.toml"
    leaf.write_text("\n".join(ln for ln in text.splitlines()
                              if not ln.startswith("bump_stop")), encoding="utf-8")
    desc = load_whole_vehicle(str(leaf)).with_values({"wheel_paths": 1})
    speed = 70 / 3.6
    stiff = [3e6, 4e6]
    grid = {"axle.2.suspension_friction": [0.0], "axle.1.tire_stiffness": stiff}
    sw = run_sweep([road], desc, None, [speed], grid)
    for i, k in enumerate(stiff):
        one = analyze(road, desc.with_values({"axle.2.suspension_friction": 0.0,
                                              "axle.1.tire_stiffness": k}), speed,
                      histories=False)
        assert sw.force_std_N[0, 0, 0, i] == pytest.approx(one.force_std_N, rel=1e-12)
    with pytest.raises(OptionError, match="use --solver nonlinear"):
        run_sweep([road], desc, None, [speed],
                  {"axle.2.suspension_friction": [0.0, 2e3], "axle.1.tire_stiffness": stiff})


def test_unknown_start_is_refused(road) -> None:  # type: ignore[no-untyped-def]
    v = assemble(_pitch_plane("rigid-2axle-steel-leaf"))
    with pytest.raises(OptionError, match="allowed: stuck, sliding"):
        lz.linearise_many(road, [v], 20.0, start="warm")  # type: ignore[arg-type]


def test_the_commands_take_it(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """``analyze --solver linearised --json`` on a vehicle with friction names the solver and
    equals the library's answer; ``sweep --solver linearised --set`` of the friction writes
    its points; without ``--solver`` the vehicle is still refused in one line (exit 2)."""
    import json
    import warnings

    from click.testing import CliRunner

    from pitchroll.base.errors import PitchrollWarning
    from pitchroll.cli import main as cli

    course = "src/pitchroll/data/detrended_rms_course_1in.crg"
    runner = CliRunner()
    out = runner.invoke(cli, ["analyze", course, "--vehicle", "rigid-2axle-steel-leaf",
                              "--speed", "60", "--solver", "linearised", "--json"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)
    assert data["solver"] == "linearised"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PitchrollWarning)
        lib = analyze(read_conditioned(course), load("rigid-2axle-steel-leaf"), 60 / 3.6,
                      solver="linearised", histories=False)
    assert data["dlc"] == pytest.approx(list(lib.force_std_N / lib.static_load_N), rel=1e-12)
    assert data["conditioning"][-1].startswith("linearised friction")
    refused = runner.invoke(cli, ["analyze", course, "--vehicle", "rigid-2axle-steel-leaf",
                                  "--speed", "60"])
    assert refused.exit_code == 2 and "--solver nonlinear" in refused.output
    target = tmp_path / "sweep.csv"
    swept = runner.invoke(cli, ["sweep", course, "--vehicle", "rigid-2axle-steel-leaf",
                                "--speed", "60", "--set", "axle.2.suspension_friction=0,6e3",
                                "--solver", "linearised", "--out", str(target), "-q"])
    assert swept.exit_code == 0, swept.output
    assert target.exists() and "2 points" in swept.output


def test_sweep_of_a_two_contact_model_is_the_spectral_one(road) -> None:  # type: ignore[no-untyped-def]
    """The seed's models carry no nonlinear element: their linearised sweep is the spectral
    sweep's numbers, named linearised."""
    from pitchroll.vehicles.two_contact import preset

    truck = preset("seed-truck-axle")
    grid = {"beta": [0.1, 0.3], "tire_stiffness": [1.5e6, 2.5e6]}
    spectral = run_sweep([road], truck, "bicycle", [20.0, 25.0], {**grid, "spacing_m": [5.0]})
    lin = run_sweep([road], truck, "bicycle", [20.0, 25.0], {**grid, "spacing_m": [5.0]},
                    solver="linearised")
    assert lin.solver == "linearised" and spectral.solver == "spectral"
    assert np.array_equal(lin.force_std_N, spectral.force_std_N)
    assert np.array_equal(lin.rate_std_N_per_s, spectral.rate_std_N_per_s)
