"""Time a whole vehicle: the 5-axle 3-D tractor-semitrailer (``vbi2d-2a3-3d``, 15 DOF, 10
wheels) on a 2^18-sample two-track profile at 80 km/h, closed boundary.

Measured in this process, each against a baseline of the same run (best of a few
repeats; ``multibody.analyze`` and ``lsim`` timed in alternation, so that a changing load
on the machine weighs on both alike; wall time, and the process's CPU time, which a
busy machine inflates less):

- ``multibody.analyze`` (body outputs included, as the command line computes them) against
  the two-contact ``spectral.analyze`` (axle model) on the same profile (target: within 3x);
- where its time goes: set-up, road spectrum, the one pass over frequency blocks (wheel
  inputs, solve, Parseval sums, body cross-spectra), the lift-off check (ten
  single-precision inverse transforms of the loop's length);
- against a plain batched generic solve per frequency of the same model
  (``numpy.linalg.solve`` of the 15 x 15 system, :func:`multibody_core.generic_force_spectra`);
- against ``scipy.signal.lsim`` of the same model's state space (target: >= 20x);
- the modal form (``A = V diag(lambda) V^-1``, ``H = Cf V diag(1/(i w - lambda)) V^-1 B +
  Df + i w Ef``) as an alternative to the structured solve: its time on the 3-D truck, and
  on every preset its eigenvector condition number, closest eigenvalue pair and agreement
  with the direct solve (it is not used by the library: see the figures);
- the pass compiled with numba (``benchmarks/compiled_pass.py``, not used by the library):
  ``analyze`` with it against ``lsim`` and against the library's ``analyze`` in alternation,
  its agreement with the library, and what loading the compiler costs a process (wall time
  and peak memory of whole ``pitchroll analyze`` processes with and without it);
- the transform lengths: the closed loop's length against a 5-smooth one just below it;
- a 100-value stiffness sweep (axle 3) through ``multibody.sweep_points`` (one conditioning
  and road spectrum, shared wheel inputs, no body outputs) against 100 single ``analyze``
  calls;
- whole ``pitchroll analyze`` processes (``--json``), whole vehicle against the axle model.

Run: ``.venv/bin/python benchmarks/bench_vehicle.py [--quick]`` (``--quick``: 2^16 samples).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

from _common import N_SAMPLES, best_of, two_track_road, write_road  # noqa: E402

from pitchroll.solvers import (  # noqa: E402
    multibody,
    multibody_core,
    multibody_statistics,
    multibody_time,
    spectral,
)
from pitchroll.vehicles.assembly import assemble  # noqa: E402
from pitchroll.vehicles.loading import load_whole_vehicle, preset_names  # noqa: E402
from pitchroll.vehicles.two_contact import preset  # noqa: E402

SPEED = 80 / 3.6


def generic(road, v):  # type: ignore[no-untyped-def]
    """The same answer by a plain batched 15 x 15 solve per frequency."""
    st = multibody.setup(road, v, SPEED)
    rs = spectral.road_spectrum(st)
    z = multibody.wheel_spectra(rs, v, v.wheel_footprint_m)
    forces = multibody_core.generic_force_spectra(rs.kappa_rad_per_m * SPEED, v, z)
    return spectral.statistics(rs, forces, SPEED)[0]


def lsim_inputs(road, v):  # type: ignore[no-untyped-def]
    """The model's state space and the wheels' delayed, filtered inputs in time."""
    from scipy.signal import StateSpace

    st = multibody.setup(road, v, SPEED)
    rs = spectral.road_spectrum(st)
    z = multibody.wheel_spectra(rs, v, v.wheel_footprint_m)
    u = np.fft.irfft(z, n=rs.n_fft, axis=-1)
    ss = multibody_time.state_space(v)
    t = np.arange(u.shape[1]) * st.dx_m / SPEED
    return StateSpace(ss["A"], ss["B"], ss["Cf"], ss["Df"]), u.T, t


def timed(func: Callable[[], Any]) -> tuple[float, float]:
    """Wall time [s] and the process's CPU time [s] (all its threads: the lift-off check
    runs wheels on the cores) of one call."""
    w0, c0 = time.perf_counter(), time.process_time()
    func()
    return time.perf_counter() - w0, time.process_time() - c0


def modal_force_spectra(v, omega, z, block=2048):  # type: ignore[no-untyped-def]
    """Force spectra by the modal form of the first-order system: with ``A = V diag(lambda)
    V^-1``, ``F = Cf V diag(1 / (i w - lambda)) V^-1 B Z + (Df + i w Ef) Z``, two complex
    products per block of frequencies. Returns the spectra, cond(V) and the smallest
    distance between two eigenvalues relative to the largest modulus."""
    ss = multibody_time.state_space(v)
    lam, V = np.linalg.eig(ss["A"])
    G = np.linalg.solve(V, ss["B"])
    H = ss["Cf"] @ V
    gap = np.abs(lam[:, None] - lam[None, :])
    gap[np.diag_indices(lam.size)] = np.inf
    out = np.empty((v.n_wheels, omega.size), dtype=complex)
    for a in range(0, omega.size, block):
        sl = slice(a, a + block)
        iw = 1j * omega[sl]
        U = G @ z[:, sl]
        U /= iw - lam[:, None]
        out[:, sl] = H @ U + ss["Df"] @ z[:, sl] + iw * (ss["Ef"] @ z[:, sl])
    return out, float(np.linalg.cond(V)), float(gap.min() / np.abs(lam).max())


def cli(args: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pitchroll", "analyze", *args, "--json"],
                   check=True, capture_output=True)
    return time.perf_counter() - t0


#: A whole ``pitchroll analyze`` process, optionally with the compiled pass, that reports
#: its peak resident memory [KiB] on stderr (the kernel's VmHWM: ``ru_maxrss`` would hold
#: the benchmark's own peak across the fork).
RUNNER = """
import atexit, sys

def peak():
    with open("/proc/self/status") as f:
        hwm = [line.split()[1] for line in f if line.startswith("VmHWM")]
    print("maxrss", hwm[0], file=sys.stderr)

atexit.register(peak)
if sys.argv[1] == "compiled":
    sys.path.insert(0, sys.argv[2])
    import compiled_pass
    from pitchroll.solvers import multibody
    multibody._periodic_pass = compiled_pass.periodic_pass
from pitchroll.cli import run
sys.argv = ["pitchroll", "analyze", *sys.argv[3:], "--json"]
run()
"""


def process_cost(path: Path, compiled: bool) -> tuple[float, float, float]:
    """Wall time [s], CPU time [s] (user + system, which a busy machine inflates less) and
    peak resident memory [MiB] of one whole analyze process."""
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", RUNNER, "compiled" if compiled else "plain",
                           str(Path(__file__).parent), str(path), "--vehicle", "vbi2d-2a3-3d",
                           "--speed", "80"], capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    rss = [line for line in done.stderr.splitlines() if line.startswith("maxrss")]
    if done.returncode != 0 or not rss:
        raise RuntimeError(done.stderr)
    return wall, cpu, int(rss[-1].split()[1]) / 1024


def compiled_alternative(road: Any, v: Any, lsim_run: Callable[[], Any]) -> None:
    """The pass compiled (``compiled_pass.py``) in place of the library's: time, agreement
    and what loading the compiler costs a whole process."""
    from unittest import mock

    import compiled_pass

    def plain() -> Any:
        return multibody.analyze(road, v, SPEED, histories=False)

    def compiled() -> Any:
        with mock.patch.object(multibody, "_periodic_pass", compiled_pass.periodic_pass):
            return plain()

    t0 = time.perf_counter()
    fast = compiled()  # compiles, or loads the compiled code from numba's cache
    first = time.perf_counter() - t0
    ref = plain()
    agree = max(np.max(np.abs(fast.dlc / ref.dlc - 1)),
                np.max(np.abs(fast.rate_std_N_per_s / ref.rate_std_N_per_s - 1)))
    lift = np.max(np.abs(fast.lift_off_fraction - ref.lift_off_fraction))
    runs: dict[str, list[tuple[float, float]]] = {"plain": [], "compiled": [], "lsim": []}
    for _ in range(3):
        for _ in range(3):
            runs["plain"].append(timed(plain))
            runs["compiled"].append(timed(compiled))
        runs["lsim"].append(timed(lsim_run))
    best = {k: (min(x[0] for x in r), min(x[1] for x in r)) for k, r in runs.items()}
    (t_p, _), (t_c, c_c), (t_l, c_l) = best["plain"], best["compiled"], best["lsim"]
    print(f"  compiled pass (numba, not used by the library; first call {first:.2f} s): "
          f"analyze {t_c * 1e3:.1f} ms against the library's {t_p * 1e3:.1f} ms, lsim "
          f"{t_l:.2f} s: ratio {t_l / t_c:.1f}x (CPU {c_l / c_c:.1f}x); DLC and std(dF/dt) "
          f"agree to {agree:.1e}, lift-off fractions to {lift:.1e}")
    with tempfile.TemporaryDirectory() as tmp:
        path = write_road(Path(tmp) / "road.csv", road.n_samples)
        measured: dict[str, list[tuple[float, float, float]]] = {"plain": [], "compiled": []}
        for _ in range(3):  # in alternation: the same load on both
            for k in measured:
                measured[k].append(process_cost(path, k == "compiled"))
    cost = {k: tuple(min(x[i] for x in r) for i in range(3)) for k, r in measured.items()}
    (w_p, u_p, m_p), (w_c, u_c, m_c) = cost["plain"], cost["compiled"]
    print(f"    whole analyze process: {w_c:.2f} s (CPU {u_c:.2f} s) and {m_c:.0f} MiB peak "
          f"with it, {w_p:.2f} s (CPU {u_p:.2f} s) and {m_p:.0f} MiB without: loading the "
          f"compiler costs {w_c - w_p:+.2f} s (CPU {u_c - u_p:+.2f} s) and {m_c - m_p:+.0f} "
          f"MiB, {(w_c - w_p) / (t_p - t_c):.0f} analyses' worth of what it saves")


def main() -> None:
    warnings.simplefilter("ignore")
    n = 2**16 if "--quick" in sys.argv else N_SAMPLES
    road = two_track_road(n)
    v = assemble(load_whole_vehicle("vbi2d-2a3-3d"))
    axle = preset("seed-truck-axle")
    print(f"whole vehicle vbi2d-2a3-3d ({v.M.shape[0]} DOF, {v.n_wheels} wheels), {n} samples "
          "x 2 tracks, 80 km/h, closed boundary")

    def analyze() -> Any:
        return multibody.analyze(road, v, SPEED, histories=False)

    analyze()
    system, u, t = lsim_inputs(road, v)
    from scipy.signal import lsim

    runs: dict[str, list[tuple[float, float]]] = {"analyze": [], "axle": [], "lsim": []}
    for _ in range(3):  # in alternation: the same load on all three
        for _ in range(3):
            runs["analyze"].append(timed(analyze))
            runs["axle"].append(timed(lambda: spectral.analyze(road, axle, "axle", SPEED,
                                                               histories=False)))
        runs["lsim"].append(timed(lambda: lsim(system, u, t)))
    best = {k: (min(x[0] for x in r), min(x[1] for x in r)) for k, r in runs.items()}
    (t_v, c_v), (t_2, c_2), (t_l, c_l) = best["analyze"], best["axle"], best["lsim"]
    print(f"  multibody.analyze {t_v * 1e3:7.1f} ms (CPU {c_v * 1e3:6.1f} ms)   two-contact "
          f"analyze (axle) {t_2 * 1e3:6.1f} ms (CPU {c_2 * 1e3:6.1f} ms)   ratio "
          f"{t_v / t_2:4.2f}x, CPU {c_v / c_2:4.2f}x (target <= 3x)")
    print(f"  scipy.signal.lsim (the simulation alone) {t_l:6.2f} s (CPU {c_l:5.2f} s)   "
          f"ratio {t_l / t_v:5.1f}x, CPU {c_l / c_v:5.1f}x (target >= 20x)")

    compiled_alternative(road, v, lambda: lsim(system, u, t))

    # where the time goes
    st = multibody.setup(road, v, SPEED)
    rs = spectral.road_spectrum(st)
    omega = rs.kappa_rad_per_m * SPEED
    core = multibody_core._Core([v])
    block = multibody_statistics.PASS_BLOCK
    inputs = multibody_core._WheelInputs(rs, v, v.wheel_footprint_m, block)
    sums = multibody_statistics._periodic_pass(rs, core, [inputs], SPEED, block, True)
    stages = {
        "set-up": lambda: multibody.setup(road, v, SPEED),
        "road spectrum": lambda: spectral.road_spectrum(st),
        "one pass (inputs, solve, sums, body)": lambda: multibody_statistics._periodic_pass(
            rs, core, [inputs], SPEED, block, True),
        "lift-off check (10 inverse FFTs)": lambda: multibody_statistics._lift_off(
            [s[0] for s in sums["spectra32"]], rs.n_fft, 0, rs.n_data, v.static_load_N),
    }
    parts = []
    for name, func in stages.items():
        cpu = min(timed(func)[1] for _ in range(5))
        parts.append(f"{name} {cpu * 1e3:.1f}")
    print("  of which (CPU ms): " + "; ".join(parts))

    t_g = best_of(lambda: generic(road, v), repeats=2)
    ref = analyze()
    diff = np.max(np.abs(generic(road, v) / ref.force_std_N - 1))
    print(f"  generic batched 15 x 15 solve {t_g * 1e3:8.1f} ms   ratio {t_g / t_v:5.1f}x "
          f"(forces agree to {diff:.1e})")

    # the modal form, timed on the 3-D truck and checked on every preset
    z = multibody.wheel_spectra(rs, v, v.wheel_footprint_m)
    t_m = min(timed(lambda: modal_force_spectra(v, omega, z))[1] for _ in range(2))
    t_core = min(timed(lambda: multibody_core.core_response(omega, [v], z))[1] for _ in range(2))
    print(f"  modal form: the force spectra alone {t_m * 1e3:.1f} ms CPU against "
          f"{t_core * 1e3:.1f} ms for the structured solve (forces, core coordinates and "
          "strokes)")
    small = two_track_road(2**13)
    for name in preset_names():
        p = assemble(load_whole_vehicle(name))
        s = multibody.setup(small, p, SPEED, boundary="periodic")  # pitch plane: track 1
        r = spectral.road_spectrum(s)
        om = r.kappa_rad_per_m * SPEED
        zw = multibody.wheel_spectra(r, p, p.wheel_footprint_m)
        direct = multibody_core.generic_force_spectra(om, p, zw)
        modal, cond, gap = modal_force_spectra(p, om, zw)
        err = np.abs(modal - direct).max() / np.abs(direct).max()
        print(f"    {name:20s} cond(V) {cond:8.1e}  closest eigenvalues {gap:8.1e} of |lambda| "
              f"max  modal - direct {err:8.1e} of the largest force component")

    # transform lengths: the closed loop's against a 5-smooth one just below it
    def smooth5_below(m: int) -> int:
        best_len = 1
        p2 = 1
        while p2 <= m:
            p3 = p2
            while p3 <= m:
                p5 = p3
                while p5 <= m:
                    best_len = max(best_len, p5)
                    p5 *= 5
                p3 *= 3
            p2 *= 2
        return best_len

    loop = rs.n_fft
    other = smooth5_below(loop)
    lengths = []
    for m in (loop, other):
        x32 = np.ones((v.n_wheels, m // 2 + 1), dtype=np.complex64)
        x64 = np.ones((2, m))
        inv = min(timed(lambda: np.fft.irfft(x32, n=m, axis=-1))[1] for _ in range(3))  # noqa: B023
        fwd = min(timed(lambda: np.fft.rfft(x64, axis=-1))[1] for _ in range(3))  # noqa: B023
        lengths.append(f"{m}: 10 single-precision inverse {inv * 1e3:.1f} ms, 2 forward "
                       f"{fwd * 1e3:.1f} ms")
    print("  transform lengths (CPU): the loop's " + "; a 5-smooth ".join(lengths))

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
        t_cv = min(cli([str(path), "--vehicle", "vbi2d-2a3-3d", "--speed", "80"])
                   for _ in range(2))
        t_c2 = min(cli([str(path), "--model", "axle", "--speed", "80"]) for _ in range(2))
        print(f"  whole process: pitchroll analyze whole vehicle {t_cv:6.2f} s, axle model "
              f"{t_c2:6.2f} s, ratio {t_cv / t_c2:4.2f}x (target <= 3x)")


if __name__ == "__main__":
    main()
