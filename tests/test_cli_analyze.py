"""``pitchroll analyze``: the JSON contract and every bad input -> exit 2, one clear line."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from pitchroll.cli import main

GOOD_TOML = """[vehicle]
sprung_mass = 6810.0
unsprung_mass = [681.0, 681.0]
suspension_stiffness = [497130.0, 497130.0]
suspension_damping = [6333.0, 6333.0]
tire_stiffness = [3.5e6, 3.5e6]
tire_damping = [511.0, 511.0]
alpha = 0.5
beta = 0.0833
"""


def run(args: list[str]) -> tuple[int, str, str]:
    result = CliRunner().invoke(main, args)
    return result.exit_code, result.stdout, result.stderr


def two_track_csv(path: Path, n: int = 4000, dx: float = 0.1) -> Path:
    rng = np.random.default_rng(3)
    x = dx * np.arange(n)
    z = np.cumsum(rng.normal(size=(2, n)), axis=1) * 2e-4
    np.savetxt(path, np.column_stack([x, z.T]), delimiter=",", header="distance_m,left,right",
               comments="")
    return path


def test_json_contract(tmp_path: Path, michalsorel_path: Path) -> None:
    code, out, err = run(["analyze", str(michalsorel_path), "--vehicle", "seed-truck-axle",
                          "--model", "bicycle", "--speed", "80", "--spacing", "4.5", "--json"])
    assert code == 0, err
    data = json.loads(out)
    assert len(data["dlc"]) == 2 and len(data["rdf_std"]) == 2 and len(data["static_load"]) == 2
    assert data["speed"] == pytest.approx(80.0)
    assert data["spacing"] == 4.5 and data["model"] == "bicycle"
    assert data["boundary"] == "closed"
    # equals the library call
    from pitchroll.road.io import read_profile
    from pitchroll.solvers.spectral import analyze
    from pitchroll.vehicles.two_contact import preset

    r = analyze(read_profile(michalsorel_path), preset("seed-truck-axle"), "bicycle", 80 / 3.6,
                spacing_m=4.5)
    np.testing.assert_allclose(data["dlc"], r.dlc, rtol=1e-12)


def test_overrides_and_quarter(tmp_path: Path) -> None:
    road = two_track_csv(tmp_path / "road.csv")
    toml = tmp_path / "truck.toml"
    toml.write_text(GOOD_TOML)
    code, out, err = run(["analyze", str(road), "--vehicle", str(toml), "--model", "quarter",
                          "--speed", "60", "--alpha", "0.3", "--json", "--boundary", "periodic"])
    assert code == 0, err
    data = json.loads(out)
    assert len(data["dlc"]) == 1 and data["alpha"] == 0.3 and data["boundary"] == "periodic"
    assert data["static_load"][0] == pytest.approx((0.7 * 6810 + 681) * 9.80665)
    code, out, err = run(["analyze", str(road), "--model", "axle", "--speed", "60"])
    assert code == 0 and "DLC" in out and "contact" in out


def test_histories_and_time_domain(tmp_path: Path) -> None:
    road = two_track_csv(tmp_path / "road.csv")
    out_csv = tmp_path / "hist.csv"
    code, out, err = run(["analyze", str(road), "--model", "axle", "--speed", "50",
                          "--solver", "time-domain", "--histories", str(out_csv), "--json"])
    assert code == 0, err
    table = np.genfromtxt(out_csv, delimiter=",", names=True)
    # columns named by the glossary's contact labels (docs/nomenclature.md)
    assert "force_left_N" in table.dtype.names and "rate_right_N_per_s" in table.dtype.names
    data = json.loads(out)
    assert np.std(table["force_left_N"]) / data["static_load"][0] == pytest.approx(data["dlc"][0])


def bad_files(tmp: Path) -> dict[str, tuple[Path, str]]:
    """name -> (file, a word the error must contain)."""
    cases: dict[str, tuple[Path, str]] = {}

    def write(name: str, content: str | bytes, needle: str) -> None:
        p = tmp / name
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)
        cases[name] = (p, needle)

    rows = "\n".join(f"{0.1 * i:.1f},{0.001 * np.sin(i):.6f}" for i in range(200))
    write("empty.csv", "", "empty")
    write("binary.csv", bytes(range(256)) * 4, "binary")
    write("garbled.csv", "distance,z\n0,0.1\n0.1,abc\n", "line 3")
    write("header_only.csv", "distance_m,left\n", "no data")
    write("few.csv", "0,0\n0.1,0\n0.2,0\n", "too few")
    write("decreasing.csv", rows.replace("\n1.0,", "\n0.5,", 1), "strictly increasing")
    write("infinite.csv", rows.replace(",0.000841", ",inf", 1), "infinite")
    write("absurd.csv", rows.replace(",0.000841", ",1e9", 1), "absurd")
    long_gap = "\n".join(
        f"{0.1 * i:.1f},{'nan' if 50 <= i < 70 else f'{0.001 * np.sin(i):.6f}'}"
        for i in range(200)
    )
    write("long_gap.csv", long_gap, "gap")
    write("columns.csv", "\n".join(f"{i},1,2,3" for i in range(30)), "columns")
    return cases


@pytest.mark.parametrize(
    "name",
    ["empty.csv", "binary.csv", "garbled.csv", "header_only.csv", "few.csv", "decreasing.csv",
     "infinite.csv", "absurd.csv", "long_gap.csv", "columns.csv"],
)
def test_bad_profiles(tmp_path: Path, name: str) -> None:
    path, needle = bad_files(tmp_path)[name]
    code, out, err = run(["analyze", str(path), "--model", "quarter", "--speed", "80"])
    assert_clean_failure(code, out, err, needle)
    assert name in err


def assert_clean_failure(code: int, out: str, err: str, needle: str) -> None:
    assert code == 2, (out, err)
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert 1 <= len(lines) <= 3, err
    assert "Traceback" not in err and "Traceback" not in out
    assert needle.lower() in err.lower(), err


def test_short_gap_is_bridged_with_a_warning(tmp_path: Path) -> None:
    rows = [f"{0.1 * i:.1f},{'nan' if i in (80, 81) else f'{0.001 * np.sin(i):.6f}'}"
            for i in range(3000)]
    path = tmp_path / "gap.csv"
    path.write_text("\n".join(rows))
    code, out, err = run(["analyze", str(path), "--model", "quarter", "--speed", "40", "--json"])
    assert code == 0, err
    assert "warning" in err and "bridged gap 8-8.1 m" in err
    assert any("bridged" in c for c in json.loads(out)["conditioning"])


def test_missing_file_and_directory(tmp_path: Path) -> None:
    code, out, err = run(["analyze", str(tmp_path / "nope.csv"), "--model", "quarter",
                          "--speed", "80"])
    assert_clean_failure(code, out, err, "no such profile file")
    code, out, err = run(["analyze", str(tmp_path), "--model", "quarter", "--speed", "80"])
    assert_clean_failure(code, out, err, "directory")


VEHICLE_CASES = {
    "garbage": ("sprung_mass = = 3\n", "not a valid TOML"),
    "no_table": ("sprung_mass = 3\n", "[vehicle]"),
    "unknown_key": (GOOD_TOML + "wheelbase = 4.0\n", "unknown key"),
    "missing_key": (GOOD_TOML.replace("sprung_mass = 6810.0\n", ""), "missing key"),
    "list_length": (GOOD_TOML.replace("[681.0, 681.0]", "[681.0, 681.0, 3.0]"), "list of 2"),
    "non_positive_mass": (GOOD_TOML.replace("6810.0", "0.0"), "must be > 0"),
    "negative_damping": (GOOD_TOML.replace("[511.0, 511.0]", "[511.0, -1.0]"), "must be >= 0"),
    "alpha_range": (GOOD_TOML.replace("alpha = 0.5", "alpha = 1.5"), "[0, 1]"),
    "beta_negative": (GOOD_TOML.replace("beta = 0.0833", "beta = -0.1"), "beta"),
    "string_value": (GOOD_TOML.replace("6810.0", '"heavy"'), "must be a number"),
    "infinite": (GOOD_TOML.replace("6810.0", "inf"), "finite"),
}


@pytest.mark.parametrize("case", sorted(VEHICLE_CASES))
def test_bad_vehicle_files(tmp_path: Path, case: str) -> None:
    text, needle = VEHICLE_CASES[case]
    toml = tmp_path / f"{case}.toml"
    toml.write_text(text)
    road = two_track_csv(tmp_path / "road.csv")
    code, out, err = run(["analyze", str(road), "--vehicle", str(toml), "--model", "axle",
                          "--speed", "80"])
    assert_clean_failure(code, out, err, needle)
    assert f"{case}.toml" in err


def test_unreadable_and_unknown_vehicle(tmp_path: Path) -> None:
    road = two_track_csv(tmp_path / "road.csv")
    code, out, err = run(["analyze", str(road), "--vehicle", "no-such-truck", "--model", "axle",
                          "--speed", "80"])
    assert_clean_failure(code, out, err, "unknown vehicle preset")
    binary = tmp_path / "v.toml"
    binary.write_bytes(b"\xff\xfe\x00\x01" * 10)
    code, out, err = run(["analyze", str(road), "--vehicle", str(binary), "--model", "axle",
                          "--speed", "80"])
    assert_clean_failure(code, out, err, "v.toml")
    code, out, err = run(["analyze", str(road), "--vehicle", str(tmp_path), "--model", "axle",
                          "--speed", "80"])
    assert_clean_failure(code, out, err, "directory")


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--speed", "0"], "--speed"),
        (["--speed", "-5"], "--speed"),
        (["--speed", "fast"], "--speed"),
        (["--speed", "nan"], "--speed"),
        (["--speed", "80", "--alpha", "-0.1"], "--alpha"),
        (["--speed", "80", "--beta", "-1"], "--beta"),
        (["--speed", "80", "--spacing", "3"], "spacing"),
        (["--speed", "80", "--boundary", "lead-in", "--lead-in", "-3"], "lead-in"),
        (["--speed", "80", "--lead-in", "3"], "boundary 'lead-in' only"),
        (["--speed", "80", "--boundary", "circular"], "--boundary"),
    ],
)
def test_bad_options(tmp_path: Path, extra: list[str], needle: str) -> None:
    road = two_track_csv(tmp_path / "road.csv")
    code, out, err = run(["analyze", str(road), "--model", "axle", *extra])
    assert_clean_failure(code, out, err, needle)


def test_model_needs(tmp_path: Path, michalsorel_path: Path) -> None:
    code, out, err = run(["analyze", str(michalsorel_path), "--model", "axle", "--speed", "80"])
    assert_clean_failure(code, out, err, "two tracks")
    # no --spacing: the one default (5 m), shown in the output
    code, out, err = run(["analyze", str(michalsorel_path), "--model", "bicycle",
                          "--speed", "80", "--spikes", "keep"])
    assert code == 0 and "spacing 5 m" in out, (out, err)
    # options that cannot matter are refused in one line
    code, out, err = run(["analyze", str(michalsorel_path), "--model", "quarter",
                          "--speed", "80", "--spacing", "4"])
    assert_clean_failure(code, out, err, "--spacing does not apply to --model quarter")
    code, out, err = run(["analyze", str(michalsorel_path), "--model", "quarter",
                          "--speed", "80", "--beta", "0.1"])
    assert_clean_failure(code, out, err, "--beta does not apply")
    # a spacing within the vehicles' (at most 100 m) but over half of a 120 m profile
    short = two_track_csv(tmp_path / "short.csv", n=1200, dx=0.1)
    code, out, err = run(["analyze", str(short), "--model", "bicycle",
                          "--speed", "80", "--spacing", "90"])
    assert_clean_failure(code, out, err, "half the profile")
    code, out, err = run(["analyze", str(michalsorel_path), "--model", "bicycle",
                          "--speed", "80", "--spacing", "400"])
    assert_clean_failure(code, out, err, "at most 100 m")
    code, out, err = run(["analyze", str(michalsorel_path), "--model", "quarter",
                          "--speed", "80", "--boundary", "lead-in", "--lead-in", "600"])
    assert_clean_failure(code, out, err, "lead-in")


def test_nothing_written_on_failure(tmp_path: Path) -> None:
    road = two_track_csv(tmp_path / "road.csv")
    hist = tmp_path / "hist.csv"
    code, out, err = run(["analyze", str(road), "--model", "axle", "--speed", "80",
                          "--beta", "-2", "--histories", str(hist)])
    assert code == 2 and not hist.exists()
    code, out, err = run(["analyze", str(road), "--model", "axle", "--speed", "80",
                          "--histories", str(tmp_path / "missing" / "h.csv")])
    assert_clean_failure(code, out, err, "does not exist")
    assert list(tmp_path.iterdir()) == [road]


def test_spikes_warned_removed_or_kept(michalsorel_path: Path) -> None:
    """The measured profile has two one-sample spikes (17 and 22 mm at 479.0 and 1021.0 m):
    warned about by default, replaced with --spikes remove (lowering std(dF/dt)), silent
    with --spikes keep."""
    base = ["analyze", str(michalsorel_path), "--model", "quarter", "--speed", "80", "--json",
            "--boundary", "lead-in"]
    code, out, err = run(base)
    assert code == 0 and "2 isolated spike sample(s)" in err and "479, 1021 m" in err
    kept = json.loads(out)
    code, out, err = run([*base, "--spikes", "remove"])
    assert code == 0 and "replaced 2 spike sample(s)" in err
    removed = json.loads(out)
    assert removed["rdf_std"][0] < 0.95 * kept["rdf_std"][0]
    assert any("replaced 2 spike" in c for c in removed["conditioning"])
    code, out, err = run([*base, "--spikes", "keep"])
    assert code == 0 and "spike" not in err
    assert json.loads(out)["dlc"] == kept["dlc"]


def test_no_spikes_flagged_on_gaussian_roads() -> None:
    """The CLI's detector flags profiler glitches, not road: nothing on ISO classes A-D."""
    from pitchroll.cli._common import SPIKE_DETECTOR
    from pitchroll.road.synthetic import synthesize

    for cls in "ABCD":
        road = synthesize(2000, 0.05, iso_class=cls, seed=11)
        assert road.spike_report(**SPIKE_DETECTOR) is None


def test_crg_offsets_choose_the_wheel_tracks() -> None:
    """--crg-offsets picks the lateral positions on an OpenCRG surface (exit 2 outside it)."""
    from conftest import real_file

    path = str(real_file("opencrg-belgian-block", "belgian_block.crg"))
    base = ["analyze", path, "--model", "axle", "--speed", "10", "--boundary", "periodic",
            "--json", "--spikes", "keep"]
    default = json.loads(run(base)[1])
    explicit = json.loads(run([*base, "--crg-offsets", "0.9,-0.9"])[1])
    narrow = json.loads(run([*base, "--crg-offsets", "0.3,-0.3"])[1])
    assert explicit["dlc"] == default["dlc"]
    assert narrow["dlc"] != default["dlc"]
    code, out, err = run([*base, "--crg-offsets", "5,-0.9"])
    assert_clean_failure(code, out, err, "outside the surface")
    code, out, err = run([*base, "--crg-offsets", "left"])
    assert_clean_failure(code, out, err, "--crg-offsets")


@pytest.mark.parametrize(
    ("scale", "needle"), [(1e300, "implausible distance"), (1e-12, "implausible sample spacing")]
)
def test_absurd_distances(tmp_path: Path, scale: float, needle: str) -> None:
    x = 0.25 * np.arange(400) * scale
    path = tmp_path / "x.csv"
    np.savetxt(path, np.column_stack([x, 0.001 * np.sin(np.arange(400))]), delimiter=",")
    code, out, err = run(["analyze", str(path), "--model", "quarter", "--speed", "80",
                          "--boundary", "periodic"])
    assert_clean_failure(code, out, err, needle)


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--boundary", "lead-in", "--lead-in", "1e308"], "lead-in"),
        (["--boundary", "lead-in", "--lead-in", "nan"], "lead-in"),
        (["--lead-in", "5", "--boundary", "periodic"], "lead-in"),
        (["--alpha", "1"], "alpha = 1"),
    ],
)
def test_bad_lead_in_and_alpha(tmp_path: Path, extra: list[str], needle: str) -> None:
    road = two_track_csv(tmp_path / "road.csv")
    for solver in ("spectral", "time-domain"):
        code, out, err = run(["analyze", str(road), "--model", "quarter", "--speed", "80",
                              "--solver", solver, *extra])
        assert_clean_failure(code, out, err, needle)
    code, out, err = run(["sweep", str(road), "--model", "quarter", "--speed", "80",
                          "--set", "sprung_mass=5000,6000", *extra])
    assert_clean_failure(code, out, err, needle)


def test_envelope_is_replaced_by_footprint(tmp_path: Path) -> None:
    """--envelope is gone with a clear message; --footprint sets every contact's footprint,
    is recorded in the JSON, can only lower std(dF/dt) of a rough road, and equals the
    library's footprint_m."""
    from pitchroll.road.io import read_profile
    from pitchroll.solvers.spectral import analyze
    from pitchroll.vehicles.two_contact import preset

    road = two_track_csv(tmp_path / "road.csv", n=3000, dx=0.02)
    base = ["analyze", str(road), "--model", "axle", "--speed", "30", "--json",
            "--boundary", "periodic"]
    code, out, err = run([*base, "--envelope", "0.25"])
    assert_clean_failure(code, out, err, "--footprint")
    point = json.loads(run([*base, "--footprint", "0"])[1])
    assert point["footprint_m"] == [0.0, 0.0]
    default = json.loads(run(base)[1])
    assert default["footprint_m"] == [0.25, 0.25]
    assert default["rdf_std"][0] < point["rdf_std"][0]
    lib = analyze(read_profile(road), preset("seed-truck-axle"), "axle", 30 / 3.6,
                  boundary="periodic", footprint_m=0.1)
    mid = json.loads(run([*base, "--footprint", "0.1"])[1])
    np.testing.assert_allclose(mid["dlc"], lib.dlc, rtol=1e-12)
    for bad in ("-0.1", "nan", "3", "x"):
        code, out, err = run([*base, "--footprint", bad])
        assert_clean_failure(code, out, err, "--footprint")


def test_options_that_do_not_apply_are_warned_about(michalsorel_path: Path) -> None:
    base = ["analyze", str(michalsorel_path), "--model", "quarter", "--speed", "80",
            "--spikes", "keep"]
    code, _, err = run([*base, "--crg-offsets", "0.5,-0.5"])
    assert code == 0
    assert "--crg-offsets applies to OpenCRG" in err
    from conftest import real_file

    crg = str(real_file("opencrg-belgian-block", "belgian_block.crg"))
    code, _, err = run(["analyze", crg, "--model", "axle", "--speed", "10", "--units", "mm",
                        "--boundary", "periodic", "--spikes", "keep"])
    assert code == 0 and "--units ignored" in err
