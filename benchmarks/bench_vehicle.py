"""Time a whole vehicle: the 5-axle 3-D tractor-semitrailer (``vbi2d-2a3-3d``, 15 DOF, 10
wheels) on a 2^18-sample two-track profile at 80 km/h, closed boundary.

Measured in this process (best of a few repeats), each against a baseline of the same run:

- ``multibody.analyze`` against the two-contact ``spectral.analyze`` (axle model) on the
  same profile (target: within 3x);
- against a plain batched generic solve per frequency of the same model
  (``numpy.linalg.solve`` of the 15 x 15 system, :func:`multibody.generic_force_spectra`);
- against ``scipy.signal.lsim`` of the same model's state space (target: >= 20x);
- a 100-value stiffness sweep (axle 3) through ``multibody.sweep_points`` (one conditioning
  and road spectrum, shared wheel inputs, no body outputs) against 100 single ``analyze``
  calls;
- whole ``pitchroll analyze`` processes (``--json``), whole vehicle against the axle model,
  when the CLI takes whole vehicles.

Run: ``.venv/bin/python benchmarks/bench_vehicle.py [--quick]`` (``--quick``: 2^16 samples).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

from _common import N_SAMPLES, best_of, two_track_road, write_road  # noqa: E402

from pitchroll import multibody, spectral  # noqa: E402
from pitchroll.assembly import assemble, load_whole_vehicle  # noqa: E402
from pitchroll.vehicle import preset  # noqa: E402

SPEED = 80 / 3.6


def generic(road, v):  # type: ignore[no-untyped-def]
    """The same answer by a plain batched 15 x 15 solve per frequency."""
    st = multibody.setup(road, v, SPEED)
    rs = spectral.road_spectrum(st)
    z = multibody.wheel_spectra(rs, v, v.wheel_footprint_m)
    forces = multibody.generic_force_spectra(rs.kappa_rad_per_m * SPEED, v, z)
    return spectral.statistics(rs, forces, SPEED)[0]


def lsim(road, v):  # type: ignore[no-untyped-def]
    """The same model through scipy.signal.lsim (force outputs without the z' feedthrough,
    which lsim cannot take; the wheels' delayed, filtered inputs prepared beforehand)."""
    from scipy.signal import StateSpace
    from scipy.signal import lsim as scipy_lsim

    st = multibody.setup(road, v, SPEED)
    rs = spectral.road_spectrum(st)
    z = multibody.wheel_spectra(rs, v, v.wheel_footprint_m)
    u = np.fft.irfft(z, n=rs.n_fft, axis=-1)
    ss = multibody.state_space(v)
    t = np.arange(u.shape[1]) * st.dx_m / SPEED
    t0 = time.perf_counter()
    _, y, _ = scipy_lsim(StateSpace(ss["A"], ss["B"], ss["Cf"], ss["Df"]), u.T, t)
    return time.perf_counter() - t0, y


def cli(args: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pitchroll", "analyze", *args, "--json"],
                   check=True, capture_output=True)
    return time.perf_counter() - t0


def main() -> None:
    warnings.simplefilter("ignore")
    n = 2**16 if "--quick" in sys.argv else N_SAMPLES
    road = two_track_road(n)
    v = assemble(load_whole_vehicle("vbi2d-2a3-3d"))
    axle = preset("seed-truck-axle")
    print(f"whole vehicle vbi2d-2a3-3d ({v.M.shape[0]} DOF, {v.n_wheels} wheels), {n} samples "
          "x 2 tracks, 80 km/h, closed boundary")
    t_v = best_of(lambda: multibody.analyze(road, v, SPEED, histories=False))
    t_2 = best_of(lambda: spectral.analyze(road, axle, "axle", SPEED, histories=False))
    print(f"  multibody.analyze {t_v * 1e3:8.1f} ms   two-contact analyze (axle) "
          f"{t_2 * 1e3:8.1f} ms   ratio {t_v / t_2:5.2f}x (target <= 3x)")
    t_g = best_of(lambda: generic(road, v), repeats=2)
    ref = multibody.analyze(road, v, SPEED, histories=False)
    diff = np.max(np.abs(generic(road, v) / ref.force_std_N - 1))
    print(f"  generic batched 15 x 15 solve {t_g * 1e3:8.1f} ms   ratio {t_g / t_v:5.1f}x "
          f"(forces agree to {diff:.1e})")
    t_l, _ = lsim(road, v)
    print(f"  scipy.signal.lsim (the simulation alone) {t_l:8.2f} s   ratio {t_l / t_v:5.1f}x "
          "(target >= 20x)")
    desc = load_whole_vehicle("vbi2d-2a3-3d")
    values = np.linspace(4e5, 1.2e6, 100)
    vehicles = [assemble(desc.with_values({"axle.3.suspension_stiffness": float(k)}))
                for k in values]
    t0 = time.perf_counter()
    _, many = multibody.sweep_points(road, desc, SPEED,
                                     {"axle.3.suspension_stiffness": list(values)})
    t_many = time.perf_counter() - t0
    t0 = time.perf_counter()
    single = [multibody.analyze(road, x, SPEED, histories=False) for x in vehicles]
    t_single = time.perf_counter() - t0
    same = max(np.max(np.abs(a.dlc / b.dlc - 1)) for a, b in zip(many, single, strict=True))
    print(f"  100-value stiffness sweep: sweep_points {t_many:6.2f} s, 100 analyze calls "
          f"{t_single:6.2f} s, ratio {t_single / t_many:4.2f}x (DLC equal to {same:.1e})")
    with tempfile.TemporaryDirectory() as tmp:
        path = write_road(Path(tmp) / "road.csv", n)
        try:
            t_cv = min(cli([str(path), "--vehicle", "vbi2d-2a3-3d", "--speed", "80"])
                       for _ in range(2))
        except subprocess.CalledProcessError as exc:
            print(f"  whole process: the CLI does not take whole vehicles yet ({exc.stderr!r})")
            return
        t_c2 = min(cli([str(path), "--model", "axle", "--speed", "80"]) for _ in range(2))
        print(f"  whole process: pitchroll analyze whole vehicle {t_cv:6.2f} s, axle model "
              f"{t_c2:6.2f} s, ratio {t_cv / t_c2:4.2f}x (target <= 3x)")


if __name__ == "__main__":
    main()
