"""report, damage and batch with whole vehicles (issue 10): the seed's axle and bicycle
models as whole vehicles give the two-contact path's numbers; an axle's equivalency is its
wheels' by the power law, computed here from the force histories; a group's AASHTO
equivalency follows from its axles by the documented rule (pitchroll.pavement.damage.vehicle,
Eq D12)."""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from pitchroll.cli import main
from pitchroll.outputs.report import write_report
from pitchroll.pavement.damage.aashto import STANDARD_AXLE_N, aashto_lef
from pitchroll.pavement.damage.assessment import assess
from pitchroll.runs.batch import parameters, worker
from pitchroll.solvers import multibody, spectral
from pitchroll.vehicles.loading import load_whole_vehicle
from pitchroll.vehicles.two_contact import preset
from test_multibody import axle_description, bicycle_description, road

SEED = preset("seed-truck-axle")
SPEED = 20.0  # m/s


def rel(a: object, b: object) -> float:
    """Largest relative difference |a - b| / |b|."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(x - y) / np.abs(y)))


def write_profile(path: Path, tracks: int = 2, n: int = 2000, seed: int = 3) -> Path:
    """A random-walk road of n samples at 0.05 m as a text CSV (distance, tracks)."""
    rng = np.random.default_rng(seed)
    x = np.arange(n) * 0.05
    z = np.cumsum(rng.normal(0.0, 1e-4, (tracks, n)), axis=1)
    z -= z.mean(axis=1, keepdims=True)
    names = ["left_m", "right_m"][:tracks]
    np.savetxt(path, np.column_stack([x, z.T]), delimiter=",",
               header=",".join(["distance_m", *names]), comments="", fmt="%.12g")
    return path


def vehicle_toml(desc: object, path: Path) -> Path:
    """A whole-vehicle TOML file of a description (its to_dict, as [vehicle] tables)."""
    # (to_dict warns on [left, right] pairs: pydantic's serializer)
    data = desc.model_dump(mode="json", exclude_none=True,  # type: ignore[attr-defined]
                           warnings=False)

    def value(v: object) -> str:
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(value(u) for u in v) + "]"
        return repr(float(v)) if not isinstance(v, bool) else str(v).lower()

    lines = ["[vehicle]"]
    tables: list[str] = []
    for key, v in data.items():
        if isinstance(v, list) and v and isinstance(v[0], dict):
            for item in v:
                tables.append(f"\n[[vehicle.{key}]]")
                for k, u in item.items():
                    if isinstance(u, dict):
                        inner = ", ".join(f"{a} = {value(b)}" for a, b in u.items())
                        tables.append(f"{k} = {{ {inner} }}")
                    else:
                        tables.append(f"{k} = {value(u)}")
        elif isinstance(v, int) and not isinstance(v, bool):
            lines.append(f"{key} = {v}")
        else:
            lines.append(f"{key} = {value(v)}")
    path.write_text("\n".join(lines + tables) + "\n")
    return path


# ------------------------------------------------------------------------------ damage
def test_damage_of_the_axle_as_a_whole_vehicle_is_the_axle_models() -> None:
    prof = road(tracks=2)
    ref = assess(spectral.analyze(prof, SEED, "axle", SPEED))
    got = assess(multibody.analyze(prof, axle_description(SEED, 1.8), SPEED))
    assert rel(got.factors.dynamic, ref.factors.dynamic) < 1e-10
    assert rel(got.factors.dlc, ref.factors.dlc) < 1e-9
    assert rel(got.esal.axle_load_N, ref.esal.axle_load_N) < 1e-12
    assert abs(got.esal.dynamic - ref.esal.dynamic) < 1e-10 * ref.esal.dynamic
    assert rel(got.spatial.wsf, ref.spatial.wsf) < 1e-9  # one wheel per path
    eq = got.equivalency
    assert eq is not None and eq.group_kinds == ("single",)
    # one single axle: the group's AASHTO equivalency is the axle model's ESAL
    assert abs(eq.esal_dynamic - ref.esal.dynamic) < 1e-10 * ref.esal.dynamic


@pytest.mark.parametrize("spacing", [5.0, 3.73])  # 100 samples at 0.05 m; between samples
def test_damage_of_the_bicycle_as_a_whole_vehicle_is_the_bicycle_models(spacing: float) -> None:
    prof = road(tracks=1)
    ref = assess(spectral.analyze(prof, SEED, "bicycle", SPEED, spacing_m=spacing))
    got = assess(multibody.analyze(prof, bicycle_description(SEED, spacing), SPEED))
    assert rel(got.factors.dynamic, ref.factors.dynamic) < 1e-10
    # the weighted stress factor: both axles in one wheel path, the rear one shifted by l
    assert got.spatial.wsf.shape == ref.spatial.wsf.shape == (1, ref.spatial.location_m.size)
    assert rel(got.spatial.location_m[1:], ref.spatial.location_m[1:]) < 1e-12
    assert rel(got.spatial.wsf, ref.spatial.wsf) < 1e-9
    assert rel(got.spatial.max_load_at_m, ref.spatial.max_load_at_m) < 1e-12


def test_axle_equivalency_is_its_wheels_by_the_power_law() -> None:
    res = multibody.analyze(road(tracks=2), load_whole_vehicle("vbi2d-2a3-3d"), SPEED)
    eq = assess(res).equivalency
    assert eq is not None
    assert res.force_N is not None
    n, p_std = 4.0, 18.0 * 1000 * 0.45359237 * 9.80665  # the 18-kip axle [N]
    # from the histories: (1/2)(2 P/P_std)^n E[max(0, 1 + F/P)^n] per wheel, sides summed
    d = np.mean(np.maximum(1.0 + res.force_N / res.static_load_N[:, None], 0.0) ** n, axis=1)
    wheel = 0.5 * (2.0 * res.static_load_N / p_std) ** n * d
    axle = wheel[0::2] + wheel[1::2]
    assert rel(eq.axle_dynamic, axle) < 1e-12
    assert rel(eq.axle_load_N, res.static_load_N[0::2] + res.static_load_N[1::2]) < 1e-12
    # the static equivalency is the fourth power of the axle load over the standard axle
    assert rel(eq.axle_static, (eq.axle_load_N / p_std) ** n) < 1e-12


def test_three_d_on_identical_tracks_is_the_pitch_plane_per_axle() -> None:
    prof = road(identical=True)
    desc = load_whole_vehicle("vbi2d-2a3-3d")
    three_d = assess(multibody.analyze(prof, desc, SPEED)).equivalency
    plane = assess(multibody.analyze(prof, desc.with_values({"wheel_paths": 1}),
                                         SPEED)).equivalency
    assert three_d is not None and plane is not None
    assert rel(three_d.axle_dynamic, plane.axle_dynamic) < 1e-9
    assert rel(three_d.group_esal_dynamic, plane.group_esal_dynamic) < 1e-9


@pytest.mark.parametrize(("name", "kinds"), [
    ("vbi2d-2a3-3d", ("single", "single", "tridem")),   # semitrailer axles 1.1 m apart
    ("rigid-3axle-tandem", ("single", "tandem")),
])
def test_group_equivalency_from_its_axles(name: str, kinds: tuple[str, ...]) -> None:
    res = multibody.analyze(road(tracks=2), load_whole_vehicle(name), SPEED)
    eq = assess(res, structural_number=4.0, terminal_serviceability=2.5).equivalency
    assert eq is not None and eq.group_kinds == kinds
    code = {"single": "single", "tandem": "tandem", "tridem": "triple"}
    for g, axles in enumerate(eq.group_axles):
        a = list(axles)
        load = eq.axle_load_N[a].sum()
        assert eq.group_load_N[g] == pytest.approx(load, rel=1e-12)
        lef = aashto_lef(load, code[kinds[g]], 4.0, 2.5)  # type: ignore[arg-type]
        # Eq (D12): the group's LEF carried by the power-law ratio of its axles
        want = float(lef) * eq.axle_dynamic[a].sum() / eq.axle_static[a].sum()
        assert eq.group_esal_dynamic[g] == pytest.approx(want, rel=1e-12)
        assert eq.group_power_dynamic[g] == pytest.approx(eq.axle_dynamic[a].sum(), rel=1e-12)
    # a group's equivalency is not its axles' single-axle LEFs: a tandem does less
    multi = [g for g, k in enumerate(kinds) if k != "single"][0]
    singles = aashto_lef(eq.axle_load_N[list(eq.group_axles[multi])], "single", 4.0, 2.5)
    assert eq.group_lef[multi] < singles.sum()


def test_triple_axle_code_in_the_lef() -> None:
    # AASHTO 1993 Eq (D4) with L_2 = 3: a triple axle of three times the load of the standard
    # axle does less than three standard axles, and L_2 = 3 changes the value
    lx = 3 * STANDARD_AXLE_N
    lef3 = float(aashto_lef(lx, "triple"))
    assert 0 < lef3 < 3.0
    assert lef3 != pytest.approx(float(aashto_lef(lx, "tandem")), rel=1e-3)


def test_cli_damage_whole_vehicle_json(tmp_path: Path) -> None:
    prof = write_profile(tmp_path / "road.csv")
    out = CliRunner().invoke(main, ["damage", str(prof), "--vehicle", "vbi2d-2a3-3d",
                                    "--speed", "72", "--json"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)
    assert data["wheels"][:2] == ["axle 1 left", "axle 1 right"]
    assert [g["kind"] for g in data["groups"]] == ["single", "single", "tridem"]
    assert data["groups"][2]["axles"] == [3, 4, 5]
    total = sum(g["esal_dynamic"] for g in data["groups"])
    assert data["esal_groups_dynamic"] == pytest.approx(total, rel=1e-12)
    # the same numbers as the library on the same road
    from pitchroll.road.io import read_conditioned

    res = multibody.analyze(read_conditioned(prof), load_whole_vehicle("vbi2d-2a3-3d"), 20.0)
    eq = assess(res).equivalency
    assert eq is not None
    assert rel(data["axle_equivalency_dynamic"], eq.axle_dynamic) < 1e-12


def test_cli_damage_whole_vehicle_table_and_plot(tmp_path: Path) -> None:
    prof = write_profile(tmp_path / "road.csv", tracks=1)
    png = tmp_path / "damage.png"
    out = CliRunner().invoke(main, ["damage", str(prof), "--vehicle", "vbi2d-2a3",
                                    "--speed", "72", "--plot", str(png)])
    assert out.exit_code == 0, out.output
    assert png.stat().st_size > 0
    assert "tridem (axles 3-5)" in out.stdout and "wheel path (all axles)" in out.stdout


@pytest.mark.parametrize("extra", [["--payload-body", "cab"], ["--spacing", "4"],
                                   ["--model", "axle"], ["--distribution", "uniform"]])
def test_cli_damage_whole_vehicle_refusals(tmp_path: Path, extra: list[str]) -> None:
    prof = write_profile(tmp_path / "road.csv")
    out = CliRunner().invoke(main, ["damage", str(prof), "--vehicle", "vbi2d-2a3",
                                    "--speed", "72", *extra])
    assert out.exit_code == 2
    assert out.output.startswith("pitchroll: error:") and out.output.count("\n") == 1


# ------------------------------------------------------------------------------- batch
def test_batch_rows_of_the_bicycle_as_a_whole_vehicle(tmp_path: Path) -> None:
    prof = write_profile(tmp_path / "road.csv", tracks=1)
    two = worker.analyze_file(prof, parameters.BatchParameters(SEED, "bicycle", SPEED, 5.0))
    whole = worker.analyze_file(prof, parameters.BatchParameters(
        bicycle_description(SEED, 5.0), "vehicle", SPEED))
    assert [r["contact"] for r in whole] == [1, 2]
    for key in ("dlc", "rdf_std", "static_load", "force_std"):
        assert rel([r[key] for r in whole], [r[key] for r in two]) < 1e-9, key
    assert [r["iri_left"] for r in whole] == [r["iri_left"] for r in two]


def test_cli_batch_whole_vehicle_labels_and_resume(tmp_path: Path) -> None:
    profs = [write_profile(tmp_path / f"road{i}.csv", seed=i) for i in range(2)]
    out_dir = tmp_path / "out"
    args = ["batch", *map(str, profs), "--vehicle", "vbi2d-2a3-3d", "--speed", "72",
            "--out", str(out_dir), "-q"]
    first = CliRunner().invoke(main, args)
    assert first.exit_code == 0, first.output
    table = pd.read_csv(out_dir / "results.csv")
    labels = [f"axle {a} {s}" for a in range(1, 6) for s in ("left", "right")]
    assert list(table["contact"][:10]) == labels
    assert len(table) == 20
    from pitchroll.road.io import read_conditioned

    res = multibody.analyze(read_conditioned(profs[0]), load_whole_vehicle("vbi2d-2a3-3d"),
                            20.0, histories=False)
    rows = table[table["profile"] == str(profs[0])]
    assert rel(rows["dlc"], res.dlc) < 1e-12
    recorded = json.loads((out_dir / "run.json").read_text())["parameters"]
    assert recorded["model"] == "vehicle"
    assert recorded["vehicle"]["axle"][2]["x"] == 10.6
    again = CliRunner().invoke(main, args)  # resume: nothing to do
    assert again.exit_code == 0, again.output
    other = CliRunner().invoke(main, [*args[:-1], "--footprint", "0.3"])
    assert other.exit_code == 2 and "other parameters" in other.output
    plane = CliRunner().invoke(main, [*args[:3], "--vehicle", "vbi2d-2a3", *args[5:]])
    assert plane.exit_code == 2 and "other parameters" in plane.output


# ------------------------------------------------------------------------------ report
def test_report_of_the_axle_as_a_whole_vehicle(tmp_path: Path) -> None:
    prof = write_profile(tmp_path / "road.csv")
    two = write_report([prof], SEED, tmp_path / "two", SPEED, betas=[0.1], spacings_m=[5.0])
    toml = vehicle_toml(axle_description(SEED, 1.8), tmp_path / "axle.toml")
    out = CliRunner().invoke(main, ["report", str(prof), "--vehicle", str(toml), "--speed",
                                    str(SPEED * 3.6), "--out", str(tmp_path / "whole"), "-q"])
    assert out.exit_code == 0, out.output
    stats = pd.read_csv(two.parent / "statistics.csv")
    ref = stats[stats["model"] == "axle"]
    got = pd.read_csv(tmp_path / "whole" / "vehicle_statistics.csv")
    assert list(got["wheel"]) == ["axle 1 left", "axle 1 right"]
    for key in ("static_load_N", "force_std_N", "dlc", "rdf_std_N_per_s"):
        assert rel(got[key], ref[key]) < 1e-8, key  # the CSVs hold 10 digits
    page = (tmp_path / "whole" / "index.html").read_text()
    assert "<h2>Every vehicle, wheel by wheel</h2>" in page and 'id="wheels"' in page
    assert "<h2>Dynamic load coefficient" not in page  # no two-contact models
    figure = pd.read_csv(tmp_path / "whole" / "vehicle_dlc_road_axle.csv")
    assert rel(figure["dlc"], got["dlc"]) < 1e-9
    # the two-contact report has the same section, built once: its axle model's wheels are
    # the whole vehicle's
    assert "<h2>Every vehicle, wheel by wheel</h2>" in two.read_text()
    seed = pd.read_csv(two.parent / "vehicle_statistics.csv")
    axle = seed[seed["vehicle"] == f"{SEED.name} (axle)"]
    assert list(axle["wheel"]) == ["left", "right"]
    for key in ("static_load_N", "force_std_N", "dlc", "rdf_std_N_per_s"):
        assert rel(axle[key], got[key]) < 1e-8, key
    seed_figure = pd.read_csv(two.parent / f"vehicle_dlc_road_{SEED.name}_axle.csv")
    assert list(seed_figure["side"]) == ["left", "right"]
    assert rel(seed_figure["dlc"], figure["dlc"]) < 1e-8


def test_report_picks_the_whole_vehicle_for_each_road(tmp_path: Path) -> None:
    one = write_profile(tmp_path / "one.csv", tracks=1)
    two = write_profile(tmp_path / "two.csv", tracks=2)
    notes: list[str] = []
    page = write_report([one, two], [SEED, "vbi2d-2a3", "vbi2d-2a3-3d"], tmp_path / "r", SPEED,
                        betas=[0.1], spacings_m=[5.0], notes_out=notes)
    table = pd.read_csv(page.parent / "vehicle_statistics.csv")
    vehicles = table.groupby("road")["vehicle"].unique()
    name = SEED.name
    assert list(vehicles["one"]) == [f"{name} (bicycle)", f"{name} (quarter)", "vbi2d-2a3"]
    assert list(vehicles["two"]) == [f"{name} (axle)", f"{name} (bicycle)", f"{name} (quarter)",
                                     "vbi2d-2a3-3d"]
    assert len(table) == (2 + 1 + 5) + (2 + 2 + 1 + 10)
    assert "<h2>Dynamic load coefficient" in page.read_text()  # the two-contact part stays
    # a 3-D vehicle alone on a one-track road: a note, no rows, and said
    from pitchroll.base.errors import PitchrollWarning

    with pytest.warns(PitchrollWarning, match="runs on any of its profiles"):
        page = write_report([one], "vbi2d-2a3-3d", tmp_path / "r3", SPEED)
    assert "not run (2 wheel paths, the road has 1 track(s))" in page.read_text()


@pytest.mark.slow
def test_demo_has_the_whole_truck(tmp_path: Path) -> None:
    out = CliRunner().invoke(main, ["demo", "--out", str(tmp_path / "demo"), "-q"])
    assert out.exit_code == 0, out.output
    for sub, vehicle in (("highway", "vbi2d-2a3"), ("rough-courses", "vbi2d-2a3-3d")):
        table = pd.read_csv(tmp_path / "demo" / sub / "vehicle_statistics.csv")
        seed = {f"seed-truck-axle ({m})" for m in ("axle", "bicycle", "quarter")}
        assert set(table["vehicle"]) - seed == {vehicle}
        assert set(table["vehicle"]) & seed
        assert np.all(table["dlc"] > 0) and not math.isnan(table["dlc"].sum())


def test_report_gives_the_nonlinear_answer_where_wheels_lift_off(tmp_path: Path) -> None:
    from pitchroll.data import bundled_profiles
    from pitchroll.road.io import read_conditioned
    from pitchroll.solvers.nonlinear import simulate_vehicle

    course = next(p for p in bundled_profiles() if "course_1in" in Path(p).name)
    speed = 10.0 / 3.6  # the demo's: the linear answer lifts the steer axle off 0.5 %
    notes: list[str] = []
    page = write_report([course], "vbi2d-2a3-3d", tmp_path / "r", speed, notes_out=notes)
    table = pd.read_csv(page.parent / "vehicle_statistics.csv")
    assert table["lift_off_fraction"].max() > 0
    desc = load_whole_vehicle("vbi2d-2a3-3d")
    with warnings.catch_warnings():  # flat ends kept, lift-off: the report's notes say so
        warnings.simplefilter("ignore")
        prof = read_conditioned(course)
        ref = simulate_vehicle(prof, desc, speed, histories=False)
        lin = multibody.analyze(prof, desc, speed, histories=False)
    assert rel(table["dlc_nonlinear"], ref.dlc) < 1e-9
    assert ref.lift_off_fraction is not None
    # a tire that cannot pull leaves the road where the linear one pulls on it
    lifted = table["lift_off_fraction"].to_numpy() > 0
    assert np.all(ref.lift_off_fraction[lifted] > 0)
    assert "DLC nonlinear" in page.read_text()
    bodies = pd.read_csv(page.parent / "vehicle_bodies.csv")
    assert list(bodies["body"]) == [b["name"] for b in lin.extras["bodies"]]
    assert rel(bodies["bounce_rms_m"], [b["bounce_rms_m"] for b in lin.extras["bodies"]]) < 1e-9


@pytest.mark.parametrize(("command", "vehicle", "extra"), [
    ("batch", "vbi2d-2a3-3d", ["--spacing", "4"]),
    ("batch", "seed-truck-axle", ["--model", "vehicle"]),
    ("batch", "seed-truck-axle", []),                    # two-contact: --model is needed
    ("batch", "vbi2d-2a3-3d", ["--model", "bicycle"]),
    ("report", "vbi2d-2a3-3d", ["--spacing", "4"]),
])
def test_cli_whole_vehicle_option_refusals(tmp_path: Path, command: str, vehicle: str,
                                           extra: list[str]) -> None:
    prof = write_profile(tmp_path / "road.csv")
    out = CliRunner().invoke(main, [command, str(prof), "--vehicle", vehicle, "--speed", "72",
                                    "--out", str(tmp_path / "out"), *extra])
    assert out.exit_code == 2, out.output
    assert out.output.startswith("pitchroll: error:") and out.output.count("\n") == 1
    assert not (tmp_path / "out").exists()  # nothing written
