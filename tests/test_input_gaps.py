"""Input gaps the third hostile round left open (issue 21's closing note): each case a real
invocation or a real file; bad input is one ``pitchroll: error:`` line and exit status 2."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from conftest import one_error
from pitchroll.base.errors import ProfileError
from pitchroll.cli import main
from pitchroll.road.io import read_profile

EMPTY_PROFILE = "the profile file name is empty"


def invoke(*args: object, cwd: Path | None = None):  # type: ignore[no-untyped-def]
    runner = CliRunner()
    if cwd is None:
        return runner.invoke(main, [str(a) for a in args])
    old = os.getcwd()
    os.chdir(cwd)
    try:
        return runner.invoke(main, [str(a) for a in args])
    finally:
        os.chdir(old)




def _profile(path: Path, header: str, n: int = 400, gap: int | None = None,
             scale: float = 1.0, dx: float = 0.1) -> Path:
    rows = [header]
    for i in range(n):
        z = "" if i == gap else f"{scale * 0.002 * np.sin(i / 7.0):.6f}"
        rows.append(f"{i * dx:.1f},{z}")
    path.write_text("\n".join(rows) + "\n")
    return path


@pytest.fixture
def road(tmp_path: Path) -> Path:
    return _profile(tmp_path / "road.csv", "distance_m,elevation_m")


# ------------------------------------------------- an empty name is not the working folder
@pytest.mark.parametrize("args", [
    ("analyze", "", "--speed", "80", "--model", "quarter"),
    ("iri", ""),
    ("roughness", ""),
    ("report", "", "--out", "r"),
])
def test_an_empty_profile_name_is_named_as_such(args: tuple[str, ...], tmp_path: Path) -> None:
    """``Path("")`` is ``.``: the message said ``.: is a directory``."""
    line = one_error(invoke(*args, cwd=tmp_path))
    assert EMPTY_PROFILE in line and ".:" not in line
    assert list(tmp_path.iterdir()) == []


def test_an_empty_batch_input_does_not_search_the_working_folder(tmp_path: Path) -> None:
    """``batch ''`` searched the working folder (it found a stray profile there)."""
    _profile(tmp_path / "stray.csv", "distance_m,elevation_m")
    line = one_error(invoke("batch", "", "--out", "b", "--speed", "80", "--model", "quarter",
                            cwd=tmp_path))
    assert "an input name is empty" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["stray.csv"]


@pytest.mark.parametrize("args", [
    ("analyze", "--speed", "80", "--model", "quarter", "--histories"),
    ("sweep", "--speed", "80", "--model", "bicycle", "--beta", "0.1:1:3", "--out"),
])
def test_an_empty_output_name_is_named_as_such(args: tuple[str, ...], road: Path) -> None:
    """``Path("")`` is ``.``: the message said ``--histories : is a folder``."""
    line = one_error(invoke(args[0], road, *args[1:], ""))
    assert f"{args[-1]}: the file name is empty" in line


# ------------------------------------------------- a full standard output is named
@pytest.mark.parametrize("args", [("vehicle", "list"), ("--help",), ("--version",),
                                  ("synth", "--help")])
def test_a_full_standard_output_is_named(args: tuple[str, ...]) -> None:
    """``> /dev/full`` (a full disk under ``> file``) said only "No space left on device";
    what click prints itself (``--help``, ``--version``) ended in a traceback."""
    if not Path("/dev/full").exists():
        pytest.skip("no /dev/full on this system")
    with open("/dev/full", "w") as full:
        done = subprocess.run([sys.executable, "-m", "pitchroll", *args],
                              stdout=full, stderr=subprocess.PIPE, text=True, check=False)
    assert done.returncode == 2, done.stderr
    lines = [ln for ln in done.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("pitchroll: error: standard output:"), lines
    assert "Traceback" not in done.stderr


# ------------------------------------------------- units the header says
def test_a_distance_header_in_feet_scales_the_distances(tmp_path: Path) -> None:
    """``distance_ft`` was read as metres: a 39.9 ft record became 39.9 m long."""
    feet = read_profile(_profile(tmp_path / "ft.csv", "distance_ft,left_m"))
    metres = read_profile(_profile(tmp_path / "m.csv", "distance_m,left_m"))
    assert feet.length_m == pytest.approx(0.3048 * metres.length_m, rel=1e-12)
    assert feet.dx_m == pytest.approx(0.3048 * metres.dx_m, rel=1e-12)


@pytest.mark.parametrize("header", ["elevation_mm", "distance_m;left_mm", "distance_ft left_mm"])
def test_a_header_that_does_not_name_every_column_leaves_the_distances_alone(
        header: str, tmp_path: Path) -> None:
    """A header of one name (a lone elevation name, or names split by another delimiter than
    the data's) had its suffix taken as the distance column's unit: 29.9 m read as 0.03 m."""
    got = read_profile(_profile(tmp_path / "one.csv", header))
    want = read_profile(_profile(tmp_path / "m.csv", "distance_m,left_m"))
    assert got.length_m == pytest.approx(want.length_m, rel=1e-12)
    np.testing.assert_array_equal(got.elevation_m, want.elevation_m)


def test_elevation_columns_of_different_units_are_refused(tmp_path: Path) -> None:
    """``left_mm,right_m`` read both columns as millimetres (the right track 1000x small)."""
    path = tmp_path / "mixed.csv"
    rows = ["distance_m,left_mm,right_m"] + [f"{i * 0.1:.1f},{i % 5},{0.001 * (i % 3)}"
                                             for i in range(200)]
    path.write_text("\n".join(rows) + "\n")
    with pytest.raises(ProfileError, match="different units"):
        read_profile(path)
    line = one_error(invoke("iri", path))
    assert "'left_mm' (mm), 'right_m' (m)" in line


def test_units_that_contradict_the_header_are_refused(road: Path) -> None:
    """``--units mm`` on a header that says ``_m`` silently read metres as millimetres."""
    line = one_error(invoke("iri", road, "--units", "mm"))
    assert "'mm' contradict the header's 'elevation_m' (m)" in line
    same = invoke("iri", road, "--units", "m")  # the header's own unit is no contradiction
    assert same.exit_code == 0, same.output
    plain = _profile(road.with_name("plain.csv"), "x,z", scale=1000.0)
    mm = read_profile(plain, units="mm")  # a header without units: the option says
    np.testing.assert_allclose(mm.elevation_m, read_profile(road).elevation_m, rtol=0,
                               atol=1e-6)  # the files' six decimals


# ------------------------------------------------- reading warnings wait for the window
@pytest.mark.parametrize("args", [
    ("analyze", "--speed", "80", "--model", "quarter"),
    ("sweep", "--speed", "80", "--model", "bicycle", "--beta", "0.1:1:3"),
    ("roughness",),
    ("damage", "--speed", "80", "--model", "quarter"),
])
def test_a_refused_window_is_one_line_without_the_readings_warnings(
        args: tuple[str, ...], tmp_path: Path) -> None:
    """A bridged gap's warning came before ``--start`` was refused (two lines)."""
    gap = _profile(tmp_path / "gap.csv", "distance_m,elevation_m", gap=50)
    line = one_error(invoke(args[0], gap, *args[1:], "--start", "100"))
    assert "--start 100 m lies outside the record" in line
    ok = invoke(args[0], gap, *args[1:], "--start", "1")
    assert ok.exit_code == 0, ok.output
    assert "bridged gap" in ok.stderr  # said when the window is fine


@pytest.mark.parametrize("command", ["analyze", "damage"])
def test_a_vehicle_that_does_not_fit_the_road_is_one_line(command: str, tmp_path: Path
                                                          ) -> None:
    """The roll model on a one-track road with a bridged gap: the gap's warning came before
    the refusal. The solve's own warnings (lift-off, band limit) still come, after the
    reading's, when it runs."""
    gap = _profile(tmp_path / "gap.csv", "distance_m,elevation_m", gap=50, dx=1.0)
    line = one_error(invoke(command, gap, "--speed", "80", "--model", "axle"))
    assert "needs two tracks" in line
    ok = invoke(command, gap, "--speed", "80", "--model", "quarter")
    assert ok.exit_code == 0, ok.output
    said = [ln for ln in ok.stderr.splitlines() if ln.startswith("pitchroll: warning:")]
    assert "bridged gap" in said[0] and any("excites only up to" in ln for ln in said[1:])


@pytest.mark.parametrize("args", [
    ("sweep", "--speed", "80", "--model", "bicycle", "--beta", "0.1:1:3"),
    ("fleet", "--out", "f"),
    ("life", "--structure", "thin", "--out", "l"),
])
def test_a_window_that_misses_a_later_profile_is_one_line(args: tuple[str, ...],
                                                          tmp_path: Path) -> None:
    """Several profiles: the first one's bridged gap was said before the second one's
    refused window (two lines); nothing is written."""
    long = _profile(tmp_path / "long.csv", "distance_m,elevation_m", n=2000, gap=50)
    short = _profile(tmp_path / "short.csv", "distance_m,elevation_m", n=1000)
    line = one_error(invoke(args[0], long, short, *args[1:], "--start", "120", cwd=tmp_path))
    assert "short.csv: --start 120 m lies outside the record" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["long.csv", "short.csv"]
    if args[0] == "sweep":  # the window fits both: the gap said, once
        ok = invoke(args[0], long, short, *args[1:], "--start", "10")
        assert ok.exit_code == 0, ok.output
        assert ok.stderr.count("bridged gap") == 1, ok.stderr


@pytest.mark.parametrize("args", [
    ("batch", "--speed", "80", "--model", "quarter"),
    ("fleet",),
    ("life", "--structure", "thin"),
    ("report",),
    ("demo",),
])
def test_an_empty_output_folder_is_named_as_such(args: tuple[str, ...], tmp_path: Path
                                                 ) -> None:
    """The folder outputs were checked as ``Path("")``, the working folder: ``--out .: is the
    working folder``, and ``batch --out ''`` in an empty folder wrote its run there."""
    road = _profile(tmp_path / "road.csv", "distance_m,elevation_m", n=2000)
    work = tmp_path / "work"
    work.mkdir()
    profile = () if args[0] == "demo" else (road,)
    line = one_error(invoke(args[0], *profile, *args[1:], "--out", "", cwd=work))
    assert "--out: the folder name is empty" in line
    assert list(work.iterdir()) == []


def test_an_unawaited_coroutine_after_ctrl_c_is_not_a_users_warning(capsys) -> None:  # type: ignore[no-untyped-def]
    """Ctrl-C in a batch on the embedded Dask cluster once printed asyncio's "coroutine
    'Future._result' was never awaited" after the interrupt's line (a busy machine); other
    warnings still show."""
    from pitchroll.cli._common import _show_warning

    _show_warning(RuntimeWarning("coroutine 'Future._result' was never awaited"),
                  RuntimeWarning, "x.py", 1)
    assert capsys.readouterr().err == ""
    _show_warning(RuntimeWarning("something else"), RuntimeWarning, "x.py", 1)
    assert capsys.readouterr().err == "pitchroll: warning: something else\n"


def test_a_batch_of_a_folder_skips_pitchrolls_own_outputs_there(tmp_path: Path) -> None:
    """Round four: a batch of a folder that holds an earlier batch's output read its
    results.csv and errors.csv as roads (each an error row). pitchroll's own output folders
    (a batch's run file, a report's manifest) are no inputs; a folder of nothing else is
    refused in one line that says so."""
    import csv

    roads = tmp_path / "roads"
    roads.mkdir()
    _profile(roads / "a.csv", "distance_m,elevation_m", dx=0.1)
    opts = ["--speed", "80", "--model", "quarter", "--quiet"]
    first = invoke("batch", roads, "--out", roads / "run1", *opts)
    assert first.exit_code == 0, first.output
    assert (roads / "run1" / "results.csv").is_file()
    second = invoke("batch", roads, "--out", tmp_path / "run2", *opts)
    assert second.exit_code == 0, second.output
    with open(tmp_path / "run2" / "errors.csv", newline="") as fh:
        assert list(csv.reader(fh))[1:] == []
    with open(tmp_path / "run2" / "results.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r.get("profile", "").endswith(".csv")]
    assert {Path(r["profile"]).name for r in rows} == {"a.csv"}
    line = one_error(invoke("batch", roads / "run1", "--out", tmp_path / "run3", *opts))
    assert "only pitchroll's own output folders" in line


def test_a_report_whose_vehicle_runs_on_no_profile_says_so(tmp_path: Path) -> None:
    """Round four: a 3-D vehicle's report of one-track profiles only said its "not run" in
    the HTML notes alone. The report (the roads' roughness) is still written, as designed
    (tests/test_whole_vehicle_commands.py), and the command says why it holds no loads."""
    one = _profile(tmp_path / "one.csv", "distance_m,elevation_m", n=800)
    done = invoke("report", one, "--vehicle", "vbi2d-2a3-3d", "--speed", "80",
                  "--out", tmp_path / "rep")
    assert done.exit_code == 0, done.output
    said = [ln for ln in done.stderr.splitlines() if "runs on any of its profiles" in ln]
    assert len(said) == 1 and "2 wheel paths" in said[0] and "roads only" in said[0]
    assert (tmp_path / "rep" / "index.html").is_file()
