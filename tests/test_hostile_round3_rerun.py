"""Hostile input, round three run again on main (issue 21): each case a real invocation.

Bad input is one ``pitchroll: error:`` line and exit status 2, never a traceback; nothing
of the user's changed and no folder made.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

import pytest

from conftest import invoke, one_error
from pitchroll.road.io import write_profile
from pitchroll.road.synthetic import synthesize
from pitchroll.vehicles.two_contact import preset

DATA = resources.files("pitchroll.data")
STRUCTURE = Path(str(DATA.joinpath("structures/medium.toml")))


@pytest.fixture(scope="module")
def roads(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("rerun")
    road = synthesize(120.0, 0.05, iso_class="A", coherence="isotropic", seed=1,
                      band_cycles_per_m=(0.05, 2.0))
    write_profile(road, folder / "road.csv")
    one = synthesize(120.0, 0.05, iso_class="A", seed=3, band_cycles_per_m=(0.05, 2.0))
    write_profile(one.with_tracks(one.elevation_m[:1], "left"), folder / "one.csv")
    return folder


def _listing(folder: Path) -> dict[str, bytes | str]:
    out: dict[str, bytes | str] = {}
    for p in sorted(folder.rglob("*")):
        out[str(p.relative_to(folder))] = (f"link:{os.readlink(p)}" if p.is_symlink()
                                           else p.read_bytes() if p.is_file() else "dir")
    return out


# ------------------------------------------------- integers beyond TOML's 64 bits
def _axle_with(tmp_path: Path, mass: str) -> Path:
    text = preset("seed-truck-axle").to_toml()
    lines = [f"sprung_mass = {mass}" if ln.startswith("sprung_mass") else ln
             for ln in text.splitlines()]
    path = tmp_path / "v.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("digits", [30, 400, 5000])
def test_a_vehicle_integer_of_many_digits_is_one_line(roads: Path, tmp_path: Path,
                                                      digits: int) -> None:
    # 400 digits overflowed the float it became (OverflowError), 5000 exceeded Python's
    # digit limit inside the TOML parser (ValueError): both were tracebacks
    vehicle = _axle_with(tmp_path, "9" * digits)
    line = one_error(invoke("analyze", roads / "road.csv", "--vehicle", vehicle, "--model",
                            "axle", "--speed", "80"))
    assert "v.toml" in line and "64 bits" in line
    if digits < 4300:
        assert "sprung_mass" in line


def test_a_plain_integer_still_reads(roads: Path, tmp_path: Path) -> None:
    r = invoke("analyze", roads / "road.csv", "--vehicle", _axle_with(tmp_path, "6810"),
               "--model", "axle", "--speed", "80", "--quiet")
    assert r.exit_code == 0, r.output


def test_a_structure_integer_of_many_digits_is_one_line(roads: Path, tmp_path: Path) -> None:
    structure = tmp_path / "s.toml"
    structure.write_text(STRUCTURE.read_text().replace("modulus = 3.0e9",
                                                       "modulus = " + "9" * 400))
    before = _listing(tmp_path)
    line = one_error(invoke("life", roads / "road.csv", "--structure", structure, "--out",
                            tmp_path / "L", "--quiet"))
    assert "pavement.layer[1].modulus" in line
    assert _listing(tmp_path) == before  # no folder made


def test_a_fleet_integer_of_thousands_of_digits_is_one_line(roads: Path, tmp_path: Path) -> None:
    fleet = tmp_path / "f.toml"
    fleet.write_text("[fleet]\nx = " + "9" * 5000 + "\n")
    line = one_error(invoke("fleet", roads / "road.csv", "--fleet", fleet, "--out",
                            tmp_path / "o"))
    assert "f.toml" in line and "integer" in line
    assert not (tmp_path / "o").exists()


# ------------------------------------------ an output folder that is a broken link
@pytest.mark.parametrize("target", ["loop", "missing"])
@pytest.mark.parametrize("command", ["fleet", "batch", "report"])
def test_an_output_folder_that_is_a_broken_link_is_refused_first(
        roads: Path, tmp_path: Path, command: str, target: str) -> None:
    out = tmp_path / "o"
    os.symlink("o" if target == "loop" else "nowhere", out)
    before = _listing(tmp_path)
    args: list[object] = {
        "fleet": ["fleet", roads / "road.csv", "--out", out, "--quiet"],
        "batch": ["batch", roads / "road.csv", "--vehicle", "seed-truck-axle", "--model",
                  "axle", "--speed", "80", "--out", out, "--quiet"],
        "report": ["report", roads / "road.csv", "--out", out],
    }[command]
    line = one_error(invoke(*args))
    assert "--out" in line and "symbolic link" in line and "." + "o." not in line
    assert _listing(tmp_path) == before


# ------------------------------------------------------------- options that conflict
def test_sweep_refuses_speed_and_speeds_together(roads: Path) -> None:
    # --speed 80 was silently dropped for --speeds
    line = one_error(invoke("sweep", roads / "road.csv", "--vehicle", "seed-truck-axle",
                            "--model", "axle", "--speed", "80", "--speeds", "60,70"))
    assert "--speed" in line and "--speeds" in line


@pytest.mark.parametrize("option", [["--at", "60", "--half-width", "-5"], ["--at", "1e6"],
                                    ["--at", "-10"]])
def test_wim_options_off_the_road_are_refused_before_solving(
        roads: Path, option: list[str], monkeypatch: pytest.MonkeyPatch) -> None:
    # were refused after the fleet's solve, behind its warnings (lift-off): two lines or more
    import pitchroll.pavement.fleet.cases as cases

    def no_solve(*args: object, **kwargs: object) -> None:
        raise AssertionError("the fleet was solved before the options were checked")

    monkeypatch.setattr(cases, "run_fleet", no_solve)
    line = one_error(invoke("wim", roads / "one.csv", *option))
    assert option[-2] in line


# ------------------------------------------------- a batch whose every file failed
@pytest.mark.parametrize("kind", ["vehicle", "fleet"])
def test_a_batch_window_off_every_record_is_a_usage_error(roads: Path, tmp_path: Path,
                                                          kind: str) -> None:
    # exited 0, silently under --quiet, with every file in errors.csv
    out = tmp_path / "B"
    what = (["--vehicle", "seed-truck-axle", "--model", "axle", "--speed", "80"]
            if kind == "vehicle" else ["--fleet", DATA.joinpath("fleets/example.toml")])
    line = one_error(invoke("batch", roads / "road.csv", *what, "--out", out, "--start", "1e5",
                            "--quiet"))
    assert "every one of the 1" in line and "--start" in line and "nothing was kept" in line
    assert not out.exists()  # a folder of this run only: bad input writes nothing
    out.mkdir()  # an earlier (here: empty) folder stays, errors.csv its record
    line = one_error(invoke("batch", roads / "road.csv", *what, "--out", out, "--start", "1e5",
                            "--quiet"))
    assert "errors.csv lists why" in line and (out / "errors.csv").is_file()


# ------------------------------------------- response: work bounded before it starts
def test_a_response_of_hours_is_refused_before_any_quadrature(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # 3000 wheels spread over 3 km ran for minutes unannounced; 10^4 x 10^3 for hours
    import pitchroll.pavement.response as response

    def no_quadrature(*args: object, **kwargs: object) -> None:
        raise AssertionError("the quadrature ran before the work was bounded")

    monkeypatch.setattr(response, "_unit_fields", no_quadrature)
    args = ["response", STRUCTURE, "--pressure", "7e5", "--radius", "0.15"]
    far = [a for i in range(1000) for a in ("--wheel", f"{5 * i},0")]
    points = [a for i in range(100) for a in ("--point", f"{i},0,0.1")]
    line = one_error(invoke(*args, *far, *points))  # 100,000 pairs, nearly all far
    assert "1000 wheels x 100 points" in line and "min here" in line and "limit" in line
    many = [a for i in range(1100) for a in ("--point", f"0,0,{0.001 * (i + 1):.3f}")]
    line = one_error(invoke(*args, *far, *many))
    assert "wheel-point pairs" in line


def test_a_response_of_near_points_still_runs() -> None:
    r = invoke("response", STRUCTURE, "--pressure", "7e5", "--radius", "0.15", "--wheel", "0,0",
               "--wheel", "0,0.34", *[a for i in range(200) for a in
                                      ("--point", f"0,0.17,{0.005 * (i + 1):.3f}")])
    assert r.exit_code == 0 and "warning" not in r.stderr, r.output


def test_a_set_index_of_non_ascii_digits_is_refused(roads: Path) -> None:
    # 'axle.１' (a fullwidth one) was taken as axle 1: numbers are ASCII everywhere else
    line = one_error(invoke("sweep", roads / "road.csv", "--vehicle", "single-unit-2axle",
                            "--speed", "80", "--set", "axle.\uff11.suspension_stiffness=1e5",
                            "--quiet"))
    assert "there is no axle '\uff11'" in line


# ------------------------------------- a fleet's vehicle file: by the fleet, not by cwd
def test_a_fleet_vehicle_missing_beside_the_fleet_is_not_taken_from_cwd(
        roads: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # docs/fleets.md: relative to the fleet file's folder; a same-named file in the current
    # folder was read instead (whatever it held)
    (tmp_path / "v.toml").write_text(preset("seed-truck-axle").to_toml())
    sub = tmp_path / "sub"
    sub.mkdir()
    fleet = sub / "f.toml"
    fleet.write_text('[fleet]\n[[fleet.vehicle]]\nvehicle = "v.toml"\nmodel = "axle"\n'
                     "count = 1\nspeed_kmh = [80.0]\n")
    monkeypatch.chdir(tmp_path)
    line = one_error(invoke("fleet", roads / "road.csv", "--fleet", fleet, "--out",
                            tmp_path / "o", "--quiet"))
    assert "fleet.vehicle[1].vehicle" in line and str(sub / "v.toml") in line
    assert "no such vehicle TOML file" in line and not (tmp_path / "o").exists()
    (sub / "v.toml").write_text(preset("seed-truck-axle").to_toml())  # beside it: read
    r = invoke("fleet", roads / "road.csv", "--fleet", fleet, "--out", tmp_path / "o", "-q")
    assert r.exit_code == 0, r.output


# ------------------------------------------------- huge numbers in numeric options
def test_analyze_spacing_of_1e300_is_one_line(roads: Path) -> None:
    # spacing_m**2 overflowed in the model's assembly: OverflowError
    line = one_error(invoke("analyze", roads / "one.csv", "--vehicle", "seed-truck-axle",
                            "--model", "bicycle", "--speed", "80", "--spacing", "1e300"))
    assert "--spacing" in line and "at most 100 m" in line


def test_damage_structural_number_of_1e300_is_one_line(roads: Path) -> None:
    # (SN + 1)^5.19 of AASHTO's Eq (D6) overflowed: OverflowError
    line = one_error(invoke("damage", roads / "road.csv", "--vehicle", "single-unit-2axle",
                            "--speed", "80", "--structural-number", "1e300"))
    assert "structural number" in line and "(0, 20]" in line


@pytest.mark.parametrize("args", [["--track-width", "1e300"], ["--seed", "\uff11"]])
def test_synth_refuses_absurd_track_widths_and_non_ascii_seeds(tmp_path: Path,
                                                               args: list[str]) -> None:
    out = tmp_path / "s.csv"
    line = one_error(invoke("synth", "--class", "C", "--length", "100", "--dx", "0.05",
                            "--out", out, *args))
    assert args[0] in line and not out.exists()


def test_suspension_test_axle_of_non_ascii_digits_is_refused() -> None:
    line = one_error(invoke("suspension-test", "single-unit-2axle", "--axle", "\uff11"))
    assert "--axle" in line


# ------------------------------------ Ctrl-C where Python would print and carry on
_BOOM = '''
import signal, sys, time
import click
from pitchroll.cli import main, run
from pitchroll.cli._common import handle_errors

@main.command("boom")
@handle_errors
def boom() -> None:
    class Dying:
        def __del__(self) -> None:  # a Ctrl-C landing in a finaliser or a GC callback
            raise KeyboardInterrupt
    Dying()
    time.sleep(0.2)
    print("carried on")

sys.argv = ["pitchroll", "boom"]
try:
    run()
finally:
    print("after:", signal.getsignal(signal.SIGINT) == signal.SIG_IGN, file=sys.stderr)
'''


def test_an_interrupt_in_a_finaliser_is_the_commands_one_line(tmp_path: Path) -> None:
    # Python printed "Exception ignored in ... KeyboardInterrupt" with a traceback and went
    # on (the fleet finished, exit 0); a Ctrl-C in the shutdown ended it with status 130
    import subprocess
    import sys

    script = tmp_path / "boom.py"
    script.write_text(_BOOM)
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1] / "src"))
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          env=env, timeout=120)
    assert done.returncode == 130, done.stderr
    assert "carried on" not in done.stdout and "Traceback" not in done.stderr
    lines = done.stderr.strip().splitlines()
    assert lines == ["pitchroll: interrupted", "after: True"], done.stderr


@pytest.mark.parametrize("segment", ["1e300", "1e-300"])
def test_iri_segment_refused_without_the_readings_warnings(segment: str) -> None:
    # the bundled profile's spike warning came first: two lines for one bad --segment
    profile = Path(str(DATA.joinpath("michalsorel_profile_1.txt")))
    line = one_error(invoke("iri", profile, "--segment", segment))
    assert "--segment" in line or "segment" in line


def test_iri_warnings_still_said_when_it_succeeds() -> None:
    profile = Path(str(DATA.joinpath("michalsorel_profile_1.txt")))
    r = invoke("iri", profile, "--segment", "100")
    assert r.exit_code == 0 and "pitchroll: warning:" in r.stderr and "spike" in r.stderr


def test_wim_at_outside_the_covered_road_is_one_line(roads: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    # --at on the record but beyond where every vehicle runs is known after the solve; the
    # solve's warnings (lift-off) came first: two lines
    import pitchroll.pavement.fleet.cases as cases
    import pitchroll.pavement.wim as wim
    from pitchroll.base.errors import OptionError
    from pitchroll.base.warn import emit

    def warned_run(*args: object, **kwargs: object) -> None:
        emit("the wheels leave the road in 1 of 13 fleet cases")

    def refused(*args: object, **kwargs: object) -> None:
        raise OptionError("--at 115 m lies outside the road positions every vehicle covers")

    monkeypatch.setattr(cases, "run_fleet", warned_run)
    monkeypatch.setattr(wim, "wim_assessment", refused)
    line = one_error(invoke("wim", roads / "one.csv", "--at", "115"))
    assert "--at 115" in line
