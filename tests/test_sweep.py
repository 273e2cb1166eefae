"""Sweeps: equal to single analyze calls, the JSON contract, exports engineers can open."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from conftest import smooth_two_track
from pitchroll.base.errors import OptionError
from pitchroll.cli import main
from pitchroll.runs.sweep import range_values, run_sweep
from pitchroll.solvers.spectral import analyze
from pitchroll.vehicles.two_contact import preset

TRUCK = preset("seed-truck-axle")


@pytest.mark.parametrize("boundary", ["periodic", "lead-in", "closed"])
@pytest.mark.parametrize(
    ("model", "grid"),
    [
        ("axle", {"beta": [0.0, 0.02, 0.25], "alpha": [0.3, 0.5]}),
        ("axle", {"alpha": [0.2, 0.6], "tire_stiffness_2": [2.5e6, 4e6]}),
        ("bicycle", {"spacing_m": [1.05, 6.3], "beta": [0.01, 0.1]}),
        ("quarter", {"sprung_mass": [5000.0, 8000.0], "suspension_damping": [4e3, 9e3]}),
    ],
)
def test_sweep_equals_single_calls(model: str, grid: dict, boundary: str) -> None:
    road = smooth_two_track(n=2**13)
    speeds = [50 / 3.6, 90 / 3.6]
    res = run_sweep([road], TRUCK, model, speeds, grid, boundary=boundary)
    names = list(grid)
    assert res.dlc.shape == (1, 2, *[len(grid[n]) for n in names], 1 if model == "quarter" else 2)
    for iv, speed in enumerate(speeds):
        for index in np.ndindex(*[len(grid[n]) for n in names]):
            values = {n: grid[n][i] for n, i in zip(names, index, strict=True)}
            spacing = values.pop("spacing_m", None)
            v = TRUCK
            for k, x in values.items():
                if k.endswith("_2"):
                    pair = list(getattr(v, k[:-2]))
                    pair[1] = x
                    v = v.with_values(**{k[:-2]: tuple(pair)})
                else:
                    v = v.with_values(**{k: x})
            single = analyze(road, v, model, speed, spacing_m=spacing, boundary=boundary,
                             histories=False)
            np.testing.assert_allclose(res.dlc[(0, iv, *index)], single.dlc, rtol=1e-9)
            np.testing.assert_allclose(res.rate_std_N_per_s[(0, iv, *index)],
                                       single.rate_std_N_per_s, rtol=1e-9)
            np.testing.assert_allclose(res.static_load_N[(0, iv, *index)],
                                       single.static_load_N, rtol=1e-12)
            assert res.lead_in_m[(0, iv, *index)] == pytest.approx(single.lead_in_m)


def test_dataset_dims_and_units() -> None:
    road = smooth_two_track(n=2**12)
    ds = run_sweep([road, road.with_tracks(road.elevation_m * 2, "x2")], TRUCK, "axle",
                   [80 / 3.6], {"alpha": [0.4, 0.5], "beta": [0.05, 0.1, 0.2]}).to_dataset()
    assert ds["dlc"].dims == ("profile", "speed", "alpha", "beta", "contact")
    # CF-1.10 (UDUNITS): dimensionless as 1; every variable and coordinate with its unit
    assert ds["rdf_std"].attrs["units"] == "N/s" and ds["beta"].attrs["units"] == "1"
    assert ds.attrs["Conventions"] == "CF-1.10" and ds.attrs["swept"] == "profile,alpha,beta"
    # the speed coordinate in km/h as users give it, m/s beside it; contacts by label
    assert ds["speed"].attrs["units"] == "km/h" and ds["speed_m_s"].attrs["units"] == "m/s"
    assert ds["speed"].values == pytest.approx([80.0])
    assert list(ds["contact"].values) == ["left", "right"]
    np.testing.assert_allclose(ds["dlc"].isel(profile=1), 2 * ds["dlc"].isel(profile=0),
                               rtol=1e-10)


def test_range_values() -> None:
    assert range_values("0:1:5", "--beta") == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert range_values("0.1,0.2", "--beta") == [0.1, 0.2]
    assert range_values("3:3:1", "--beta") == [3.0]
    for bad in ["0:1", "a,b", "0:1:0", "1:2:x", "", "nan"]:
        with pytest.raises(OptionError, match="--beta"):
            range_values(bad, "--beta")


def test_bad_grids() -> None:
    road = smooth_two_track(n=2**12)
    with pytest.raises(OptionError, match="cannot sweep 'wheelbase'"):
        run_sweep([road], TRUCK, "axle", [20.0], {"wheelbase": [1.0]})
    with pytest.raises(OptionError, match="spacing"):
        run_sweep([road], TRUCK, "bicycle", [20.0], {"beta": [0.1]})
    with pytest.raises(OptionError, match="bicycle model only"):
        run_sweep([road], TRUCK, "axle", [20.0], {"spacing_m": [1.0]})
    with pytest.raises(ValueError, match="beta"):
        run_sweep([road], TRUCK, "axle", [20.0], {"beta": [-0.1]})


def invoke(args: list[str]) -> tuple[int, str, str]:
    r = CliRunner().invoke(main, args)
    return r.exit_code, r.stdout, r.stderr


def road_file(tmp_path: Path) -> Path:
    road = smooth_two_track(n=2**12)
    path = tmp_path / "road.csv"
    np.savetxt(path, np.column_stack([road.distance_m, road.elevation_m.T]), delimiter=",")
    return path


def test_cli_json_grid_order(tmp_path: Path) -> None:
    path = road_file(tmp_path)
    code, out, err = invoke(["sweep", str(path), "--model", "axle", "--speed", "80",
                             "--beta", "0:0.2:3", "--alpha", "0.4,0.5", "--json",
                             "--boundary", "periodic"])
    assert code == 0, err
    pts = json.loads(out)["points"]
    assert [(p["beta"], p["alpha"]) for p in pts] == [
        (0.0, 0.4), (0.0, 0.5), (0.1, 0.4), (0.1, 0.5), (0.2, 0.4), (0.2, 0.5)]
    assert all(len(p["dlc"]) == 2 and len(p["rdf_std"]) == 2 for p in pts)
    assert pts[0]["speed"] == pytest.approx(80) and pts[0]["spacing"] is None
    assert "it/s" not in err and "pt/s" not in err  # no progress bar off a terminal


@pytest.mark.parametrize("suffix", [".nc", ".csv", ".xlsx"])
def test_cli_exports(tmp_path: Path, suffix: str) -> None:
    path = road_file(tmp_path)
    out = tmp_path / f"sweep{suffix}"
    code, stdout, err = invoke(["sweep", str(path), "--model", "bicycle", "--speeds", "60,80",
                                "--spacing", "2,4", "--beta", "0.05,0.25", "--out", str(out),
                                "--quiet", "--json"])
    assert code == 0, err
    pts = json.loads(stdout)["points"]
    if suffix == ".nc":
        import xarray as xr

        with xr.open_dataset(out) as ds:
            assert ds["dlc"].dims == ("profile", "speed", "beta", "spacing", "contact")
            assert ds["spacing"].attrs["units"] == "m" and ds.attrs["swept"] == (
                "speed,beta,spacing")
            assert ds["rdf_std"].attrs["units"] == "N/s"
            np.testing.assert_allclose(ds["dlc"].values.reshape(-1, 2),
                                       [p["dlc"] for p in pts], rtol=1e-12)
    elif suffix == ".csv":
        import pandas as pd

        table = pd.read_csv(out)
        assert {"rdf_std_N_per_s", "force_std_N", "static_load_N", "spacing_m"} <= set(table)
        assert list(table["contact"][:2]) == ["front", "rear"]
        np.testing.assert_allclose(table["dlc"].to_numpy(),
                                   np.ravel([p["dlc"] for p in pts]), rtol=1e-9)
    else:
        import openpyxl

        wb = openpyxl.load_workbook(out)
        assert wb.sheetnames == ["results", "settings", "vehicle"]
        sheet = wb["results"]
        head = [c.value for c in sheet[1]]
        assert "std dF/dt front [N/s]" in head and "speed [km/h]" in head
        assert "spacing [m]" in head and "lift-off rear [-]" in head
        assert sheet.max_row == 1 + len(pts) == 1 + 8  # one row per point
        rows = list(sheet.iter_rows(min_row=2, values_only=True))
        assert all(isinstance(v, float | int) for row in rows for v in row[1:])
        for row, point in zip(rows, pts, strict=True):
            at = {h: v for h, v in zip(head, row, strict=True)}
            assert [at["DLC front [-]"], at["DLC rear [-]"]] == pytest.approx(point["dlc"],
                                                                              rel=1e-12)
            assert at["speed [km/h]"] == point["speed"] and at["spacing [m]"] == point["spacing"]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--beta", "0:1"], "--beta"),
        (["--beta", "-1,0.1"], "beta"),
        (["--out", "x.txt"], "allowed: .nc, .csv, .xlsx"),
        (["--set", "wheelbase=1,2"], "wheelbase"),
        (["--set", "nonsense"], "FIELD=VALUES"),
        (["--speeds", "0,80"], "--speeds"),
        (["--plot", "fig.pdf"], ".png"),
    ],
)
def test_cli_bad_input(tmp_path: Path, args: list[str], needle: str) -> None:
    path = road_file(tmp_path)
    args = [a.replace("x.txt", str(tmp_path / "x.txt")) for a in args]
    code, out, err = invoke(["sweep", str(path), "--model", "axle", "--speed", "80", *args])
    assert code == 2, err
    assert len([ln for ln in err.splitlines() if ln.strip()]) <= 3
    assert needle in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["road.csv"]


def test_cli_nothing_written_when_the_figure_cannot_be_drawn(tmp_path: Path) -> None:
    """A single point has no axis to plot along: refused before --out is written."""
    path = road_file(tmp_path)
    code, out, err = invoke(["sweep", str(path), "--model", "axle", "--speed", "80",
                             "--out", str(tmp_path / "s.nc"), "--plot", str(tmp_path / "s.png"),
                             "-q"])
    assert code == 2 and "nothing was swept" in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["road.csv"]


def test_cli_out_prints_one_summary_line(tmp_path: Path) -> None:
    path = road_file(tmp_path)
    code, out, err = invoke(["sweep", str(path), "--model", "axle", "--speed", "80",
                             "--beta", "0:0.25:50", "--out", str(tmp_path / "s.csv"), "-q"])
    assert code == 0, err
    assert len(out.strip().splitlines()) == 1 and "100 points" not in out
    assert out.startswith(f"wrote {tmp_path / 's.csv'}: 50 points x 2 contacts (left, right)")


def test_the_points_of_a_many_speed_sweep_make_the_speeds_once() -> None:
    """Listing a sweep's points (its CSV table, its JSON) made the whole speed tuple again
    for every point: a 5000-speed sweep spent 30 of its 35 s there (quadratic). Counted,
    not timed: the speeds are made once per listing, and the listing is the same."""
    from unittest import mock

    from pitchroll.outputs.export import sweep_table
    from pitchroll.road.synthetic import synthesize
    from pitchroll.runs.sweep import run_sweep
    from pitchroll.runs.sweep_result import SweepResult
    from pitchroll.vehicles.two_contact import preset

    road = synthesize(60.0, 0.1, iso_class="A", seed=3)
    speeds = [10.0 + i for i in range(40)]
    result = run_sweep([road], preset("seed-truck-axle"), "quarter", speeds)
    made = 0
    original = SweepResult.speeds_kmh.fget

    def counted(self: SweepResult) -> tuple[float, ...]:
        nonlocal made
        made += 1
        return original(self)

    with mock.patch.object(SweepResult, "speeds_kmh", property(counted)):
        listed = result.points()
        table = sweep_table(result)
    assert made <= 4
    assert [p["speed"] for p in listed] == [round(s * 3.6, 9) for s in speeds]
    assert len(table) == len(speeds)
