"""Hostile input, round four: each case a real invocation that broke the promise.

Bad input is one ``pitchroll: error:`` line and exit status 2, never a traceback; nothing of
the user's replaced (a write-protected file or folder included); a machine whose HOME cannot
be written runs every command as any other.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from conftest import invoke, one_error
from pitchroll.road.io import write_profile
from pitchroll.road.synthetic import synthesize

SRC = Path(__file__).resolve().parents[1] / "src"


@pytest.fixture(scope="module")
def road(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("round4")
    profile = synthesize(40.0, 0.05, iso_class="B", coherence="isotropic", seed=5,
                         band_cycles_per_m=(0.05, 2.0))
    write_profile(profile, folder / "road.csv")
    return folder / "road.csv"


# ------------------------------------------------- whole numbers beyond Python's 4300 digits
@pytest.mark.parametrize("args", [
    ("batch", "ROAD", "--speed", "80", "--model", "axle", "--out", "OUT", "--workers"),
    ("fleet", "ROAD", "--out", "OUT", "--threads"),
    ("suspension-test", "vbi2d-2a3-3d", "--axle"),
    ("explore", "--no-browser", "--port"),
])
def test_a_whole_number_of_thousands_of_digits_is_one_line(road: Path, tmp_path: Path,
                                                           args: tuple[str, ...]) -> None:
    # int() of more than 4300 digits raised ValueError: a traceback in every Count option
    given = [str(road) if a == "ROAD" else str(tmp_path / "out") if a == "OUT" else a
             for a in args]
    line = one_error(invoke(*given, "9" * 5000))
    assert args[-1] in line and "digits" in line
    assert not (tmp_path / "out").exists()


def test_a_seed_of_thousands_of_digits_is_one_line(tmp_path: Path) -> None:
    out = tmp_path / "r.csv"
    line = one_error(invoke("synth", "--class", "B", "--length", "100", "--dx", "0.1",
                            "--out", out, "--seed", "9" * 5000))
    assert "--seed" in line and "4300 digits" in line
    assert not out.exists()
    ok = invoke("synth", "--class", "B", "--length", "100", "--dx", "0.1", "--out", out,
                "--seed", "9" * 4300)
    assert ok.exit_code == 0, ok.output


# --------------------------------------------------- another user, an unwritable HOME
def _other_user() -> list[str] | None:
    """The prefix that runs a command as a user without root's rights (nobody), or [] when
    this process is no root already; None when neither is possible."""
    if os.geteuid() != 0:
        return []
    if shutil.which("setpriv") is None:
        return None
    return ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"]


def _as_other_user(folder: Path, *args: object, env: dict[str, str] | None = None
                   ) -> subprocess.CompletedProcess[str]:
    prefix = _other_user()
    if prefix is None:
        pytest.skip("needs setpriv to run as another user")
    if prefix:
        subprocess.run(["chown", "-R", "65534:65534", str(folder)], check=True)
    environ = {k: v for k, v in os.environ.items()
               if k not in ("NUMBA_CACHE_DIR", "MPLCONFIGDIR", "XDG_CACHE_HOME",
                            "XDG_CONFIG_HOME")}
    scratch = folder.parent / "tmp"  # the temporary directory, apart from the outputs
    scratch.mkdir(exist_ok=True)
    os.chmod(scratch, 0o777)
    environ.update({"PYTHONPATH": str(SRC), "MPLBACKEND": "Agg", "TMPDIR": str(scratch)})
    environ.update(env or {})
    return subprocess.run([*prefix, sys.executable, "-m", "pitchroll", *map(str, args)],
                          cwd=folder, env=environ, capture_output=True, text=True, timeout=600)


@pytest.fixture
def shared(road: Path) -> Iterator[tuple[Path, Path]]:
    """A working folder the other user can reach (pytest's own is root's alone), with a copy
    of the road."""
    import tempfile

    base = Path(tempfile.mkdtemp(prefix="pitchroll-round4-"))
    os.chmod(base, 0o777)
    folder = base / "work"
    folder.mkdir()
    os.chmod(folder, 0o777)
    copy = folder / "road.csv"
    shutil.copy(road, copy)
    os.chmod(copy, 0o644)
    try:
        yield folder, copy
    finally:
        subprocess.run(["chmod", "-R", "u+rwx", str(base)], check=False)
        shutil.rmtree(base, ignore_errors=True)


def _one_error_line(proc: subprocess.CompletedProcess[str]) -> str:
    assert proc.returncode == 2, proc.stderr
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("pitchroll: error:"), proc.stderr
    return lines[0]


def test_compiled_solvers_run_without_a_writable_cache_folder(
        shared: tuple[Path, Path]) -> None:
    # numba found no folder to cache in (the sources not the user's, HOME not writable) and
    # refused at import: a traceback from every nonlinear solve, life and fleet cycle count
    if _other_user() == []:
        pytest.skip("the sources are this user's: numba caches beside them")
    folder, copy = shared
    proc = _as_other_user(folder, "analyze", copy, "--speed", "80", "--model", "axle",
                          "--solver", "nonlinear", "--json", env={"HOME": "/nonexistent"})
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr and proc.stderr.strip() == ""


def test_the_cache_folder_is_private_and_numba_is_told(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    from pitchroll.base import caches

    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(caches, "_writable", lambda folder: str(folder).startswith(
        str(tmp_path)))
    monkeypatch.setattr(caches.tempfile, "gettempdir", lambda: str(tmp_path))
    taken = tmp_path / f"pitchroll-numba-{os.getuid()}"
    taken.mkdir(mode=0o777)
    os.chmod(taken, 0o777)  # a folder anyone may write: not used
    caches.compiled_cache_for("/nowhere/module.py")
    chosen = Path(os.environ["NUMBA_CACHE_DIR"])
    assert chosen.parent == tmp_path and chosen != taken
    assert chosen.stat().st_mode & 0o077 == 0
    import numba.core.config

    assert numba.core.config.CACHE_DIR == str(chosen)


def test_a_plot_with_an_unwritable_home_says_nothing_of_matplotlibs(
        shared: tuple[Path, Path]) -> None:
    # matplotlib said "Matplotlib created a temporary cache directory ..." on stderr
    if _other_user() == []:
        pytest.skip("needs a HOME this user cannot write")
    folder, copy = shared
    proc = _as_other_user(folder, "damage", copy, "--speed", "80", "--model", "axle",
                          "--plot", "d.png", "--json", env={"HOME": "/root"})
    assert proc.returncode == 0, proc.stderr
    assert "atplotlib" not in proc.stderr, proc.stderr
    assert (folder / "d.png").is_file()


# ------------------------------------------------- write-protected outputs stay as they are
def _protected(folder: Path, name: str) -> Path:
    path = folder / name
    path.write_text("precious\n")
    if _other_user():
        os.chown(path, 65534, 65534)
    os.chmod(path, 0o444)
    return path


@pytest.mark.parametrize("args", [
    ("synth", "--class", "B", "--length", "100", "--dx", "0.1", "--out", "PROTECTED.csv"),
    ("analyze", "ROAD", "--speed", "80", "--model", "axle", "--histories", "PROTECTED.csv"),
    ("sweep", "ROAD", "--model", "axle", "--speeds", "60,80", "--out", "PROTECTED.csv"),
    ("damage", "ROAD", "--speed", "80", "--model", "axle", "--plot", "PROTECTED.png"),
])
def test_a_write_protected_output_file_is_not_replaced(shared: tuple[Path, Path],
                                                       args: tuple[str, ...]) -> None:
    # the new file was renamed over it: its write protection did not stop pitchroll
    folder, copy = shared
    name = next(a for a in args if a.startswith("PROTECTED"))
    kept = _protected(folder, name)
    given = [str(copy) if a == "ROAD" else a for a in args]
    line = _one_error_line(_as_other_user(folder, *given))
    assert name in line and "read-only" in line
    assert kept.read_text() == "precious\n"
    assert sorted(p.name for p in folder.iterdir()) == sorted([name, "road.csv"])


@pytest.mark.parametrize("args", [
    ("report", "ROAD", "--out", "ro", "-q"),
    ("fleet", "ROAD", "--out", "ro", "-q"),
])
def test_a_write_protected_output_folder_is_not_replaced(shared: tuple[Path, Path],
                                                         args: tuple[str, ...]) -> None:
    # batch refused it; report, fleet and life swapped their own folder in its place
    folder, copy = shared
    ro = folder / "ro"
    ro.mkdir()
    if _other_user():
        os.chown(ro, 65534, 65534)
    os.chmod(ro, 0o555)
    given = [str(copy) if a == "ROAD" else a for a in args]
    line = _one_error_line(_as_other_user(folder, *given))
    assert "--out ro" in line and "not writable" in line
    assert ro.is_dir() and not any(ro.iterdir()) and (ro.stat().st_mode & 0o777) == 0o555


# ------------------------------------------ a header's units as people write them, or refused
def _text_profile(path: Path, head: str) -> Path:
    import numpy as np

    x = np.arange(0.0, 60.0, 0.05)
    rng = np.random.default_rng(1)
    left, right = (rng.normal(0.0, 2.0, x.size).cumsum() * 0.05 for _ in range(2))  # [mm]
    rows = "\n".join(f"{a:.4f},{b:.4f},{c:.4f}" for a, b, c in zip(x, left, right,
                                                                    strict=True))
    path.write_text(head + "\n" + rows + "\n")
    return path


def _iri(path: Path) -> list[float]:
    import json

    result = invoke("iri", path, "--json")
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)["segments"][0]["iri"]


@pytest.mark.parametrize("head", [
    "distance [m],left [mm],right [mm]",
    "distance (m),left (mm),right (mm)",
    '"distance_m","left_mm","right_mm"',
    "distance_m,left_\u00b5m,right_\u00b5m",
])
def test_a_header_unit_in_brackets_quotes_or_micro_sign_is_used(tmp_path: Path,
                                                                head: str) -> None:
    # read as metres before: a profile in mm became 1000 times rougher, without a word
    plain = _iri(_text_profile(tmp_path / "plain.csv", "distance_m,left_mm,right_mm"))
    got = _iri(_text_profile(tmp_path / "odd.csv", head))
    factor = 1e-3 if "\u00b5" in head else 1.0  # micrometres: 1000 times smaller
    assert got == pytest.approx([v * factor for v in plain], rel=1e-9)


def test_a_header_in_a_unit_the_reader_does_not_scale_is_refused(tmp_path: Path) -> None:
    # distance_km was read as metres: every distance 1000 times too short
    path = _text_profile(tmp_path / "km.csv", "distance_km,left_mm,right_mm")
    line = one_error(invoke("iri", path))
    assert "'distance_km'" in line and "km" in line and "allowed: m, mm" in line


def test_a_name_that_only_looks_like_a_unit_is_still_a_name(tmp_path: Path) -> None:
    path = _text_profile(tmp_path / "lane.csv", "distance_m,left_lane,right_lane")
    from pitchroll.road.io import read_profile

    assert read_profile(path).track_names == ("left_lane", "right_lane")


# ------------------------------------------------ one sweep value from two options
@pytest.mark.parametrize(("model", "option", "value", "field"), [
    ("axle", "--alpha", "0.3", "alpha"),
    ("bicycle", "--beta", "0.1", "beta"),
    ("bicycle", "--spacing", "4", "spacing_m"),
])
def test_a_sweep_field_given_by_its_option_and_by_set_is_refused(
        road: Path, model: str, option: str, value: str, field: str) -> None:
    # --set alpha=0.2,0.4 silently replaced --alpha 0.3
    line = one_error(invoke("sweep", road, "--model", model, "--speed", "80", option, value,
                            "--set", f"{field}=0.2,0.4" if field != "spacing_m" else
                            f"{field}=3,5"))
    assert f"--set {field}" in line and option in line


# --------------------------------------------------- the line names the option or the file
def test_synth_names_the_option_of_a_coarse_dx_and_of_the_waviness(tmp_path: Path) -> None:
    # "frequency band 0.01-5e-07 cycles/m is empty" and "waviness w must be in (0, 10)"
    # named no option
    out = tmp_path / "r.csv"
    line = one_error(invoke("synth", "--class", "B", "--length", "1e10", "--dx", "1e6",
                            "--out", out))
    assert line.startswith("pitchroll: error: --dx:") and "< 50 m" in line
    line = one_error(invoke("synth", "--class", "B", "--length", "100", "--dx", "0.1",
                            "--waviness", "1e6", "--out", out))
    assert line.startswith("pitchroll: error: --waviness:") and "(0, 10)" in line
    assert not out.exists()


@pytest.mark.parametrize(("option", "value"), [("--terminal-serviceability", "4.2"),
                                               ("--structural-number", "25")])
def test_damage_names_the_aashto_option(road: Path, option: str, value: str) -> None:
    line = one_error(invoke("damage", road, "--speed", "80", "--model", "axle", option, value))
    assert f"option {option}:" in line


@pytest.mark.parametrize("args", [
    ("response", "", "--pressure", "7e5", "--radius", "0.15", "--wheel", "0,0",
     "--point", "0,0,0.1"),
    ("life", "ROAD", "--structure", "", "--out", "OUT"),
    ("fleet", "ROAD", "--fleet", "", "--out", "OUT"),
])
def test_an_empty_structure_or_fleet_name_is_called_empty(road: Path, tmp_path: Path,
                                                          args: tuple[str, ...]) -> None:
    # '' became Path('.'): ".: is a directory, not a structure TOML file"
    given = [str(road) if a == "ROAD" else str(tmp_path / "out") if a == "OUT" else a
             for a in args]
    line = one_error(invoke(*given))
    assert "name is empty ('' given)" in line and ".:" not in line
    assert not (tmp_path / "out").exists()


# ------------------------------------------------------ the life's tables bounded first
THIN_STIFF_ON_SOFT = """[pavement]
[[pavement.layer]]
thickness = 0.001
modulus = 1e12
poisson = 0.2
interface = "frictionless"
[[pavement.layer]]
modulus = 1e5
poisson = 0.49
"""


def test_the_life_tables_of_a_thin_stiff_layer_are_bounded_before_they_are_built(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # 1 mm of 1e12 Pa on 1e5 Pa (both in range) took minutes per table without a word: here
    # the limit is lowered to what one table of it takes, so the run is refused in one line
    from pitchroll.base import limits

    one = synthesize(40.0, 0.05, iso_class="B", seed=5, band_cycles_per_m=(0.05, 2.0))
    road = tmp_path / "one.csv"
    write_profile(one.with_tracks(one.elevation_m[:1], "left"), road)
    structure = tmp_path / "h.toml"
    structure.write_text(THIN_STIFF_ON_SOFT)
    monkeypatch.setattr(limits, "MAX_WORK_SECONDS", 10.0)
    line = one_error(invoke("life", road, "--structure", structure, "--out",
                            tmp_path / "out", "-q"))
    assert "response tables" in line and "limit is" in line
    assert not (tmp_path / "out").exists()


def test_the_life_tables_of_a_real_pavement_pass_the_bound() -> None:
    from pitchroll.pavement.influence import check_table_work, response_model
    from pitchroll.pavement.structure import load_structure

    seconds = check_table_work(response_model(load_structure("thin")), 3, 0.15)
    assert 0.0 < seconds < 60.0


def test_suspension_test_of_an_axle_too_stiff_to_integrate_names_the_axle(
        tmp_path: Path) -> None:
    # "nonlinear: the integrator's sub-grid ..." named neither the file, the axle nor a field
    from importlib import resources

    text = resources.files("pitchroll.data").joinpath("vehicles/vbi2d-2a3-3d.toml").read_text()
    vehicle = tmp_path / "v.toml"
    vehicle.write_text(text.replace("suspension_damping = 1.0e3", "suspension_damping = 1.0e9",
                                    1))
    line = one_error(invoke("suspension-test", vehicle, "--axle", "1"))
    assert str(vehicle) in line and "axle 1" in line and "suspension_damping" in line


def test_a_local_cluster_that_cannot_start_its_workers_is_one_line(
        road: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # where no worker process can start (here: as another user, the Python itself not
    # runnable again), distributed's "RuntimeError: Nanny failed to start." was a traceback
    from pitchroll.runs.batch import cluster

    def refuse(*args: object, **kwargs: object) -> None:
        raise RuntimeError("Nanny failed to start.")

    monkeypatch.setattr(cluster, "_local_cluster", refuse)
    line = one_error(invoke("batch", road, "--speed", "80", "--model", "quarter", "--out",
                            tmp_path / "out", "--workers", "2", "-q"))
    assert "--workers 2" in line and "could not start its worker processes" in line
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_a_python_this_user_cannot_run_again_is_said_before_any_worker(
        road: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # each worker and multiprocessing's resource tracker failed to start with a traceback
    from pitchroll.runs.batch import cluster

    real = os.access
    monkeypatch.setattr(cluster.os, "access", lambda path, mode: False
                        if os.fspath(path) == sys.executable else real(path, mode))
    line = one_error(invoke("batch", road, "--speed", "80", "--model", "quarter", "--out",
                            tmp_path / "out", "--workers", "2", "-q"))
    assert "--workers 2" in line and "may not run" in line
