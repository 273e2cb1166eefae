"""``pitchroll batch --solver``: each solver a batch offers is that of ``pitchroll analyze
--solver`` (the worker calls :func:`pitchroll.solvers.solve.analyze`), so a batch row is the
number ``analyze`` prints for the same file. The linearised solver on a leaf-sprung truck
(whose friction the spectral solver refuses) is the case that shows the solver reaches the
workers: ``--solver spectral`` turns the same file into an error row."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from pitchroll.base.errors import OptionError
from pitchroll.cli import main
from pitchroll.data import bundled_profile

MEASURED = bundled_profile("michalsorel_profile_1")  # one track, 0.25 m
LEAF = ["--vehicle", "vbi2d-2a3-steel-leaf", "--speed", "60"]  # leaf friction on axle 2


def invoke(*args: object):  # type: ignore[no-untyped-def]
    return CliRunner().invoke(main, [str(a) for a in args])


def test_a_linearised_row_is_analyzes_answer(tmp_path: Path) -> None:
    """Every wheel's DLC, std dF/dt, std F, static load and lift-off share in results.csv
    equal ``analyze --solver linearised --json`` on the same file (1e-9: the same solve,
    the batch without histories); run.json records the solver; the spectral solver refuses
    the leaf friction in that file's error row."""
    out = tmp_path / "lin"
    done = invoke("batch", MEASURED, *LEAF, "--solver", "linearised", "--out", out, "-q")
    assert done.exit_code == 0, done.output
    rows = pd.read_csv(out / "results.csv")
    assert len(rows) == 5 and (pd.read_csv(out / "errors.csv").empty)
    shown = invoke("analyze", MEASURED, *LEAF, "--solver", "linearised", "--json")
    assert shown.exit_code == 0, shown.output
    ref = json.loads(shown.stdout)
    assert ref["solver"] == "linearised"
    assert list(rows["contact"]) == ref["contacts"]
    for column, key in (("dlc", "dlc"), ("rdf_std_N_per_s", "rdf_std"),
                        ("force_std_N", "force_std"), ("static_load_N", "static_load"),
                        ("lift_off_fraction", "lift_off_fraction")):
        np.testing.assert_allclose(rows[column], ref[key], rtol=1e-9, atol=0, err_msg=column)
    record = json.loads((out / "run.json").read_text())
    assert record["parameters"]["solver"] == "linearised"

    spectral = tmp_path / "spec"
    done = invoke("batch", MEASURED, *LEAF, "--out", spectral, "-q")
    # every file failed: a usage error naming the first failure, the folder its record
    assert done.exit_code == 2 and "linearised" in done.stderr, done.output
    assert not spectral.exists()  # a folder of this run only, holding nothing but the error


def test_the_batch_solvers_are_solvers_of_analyze() -> None:
    """BATCH_SOLVERS (the record's check) are discovered solvers and the CLI's --solver
    choices; another name is refused in one line listing them."""
    from pitchroll.cli.batch import command
    from pitchroll.runs.batch.parameters import BATCH_SOLVERS, BatchParameters
    from pitchroll.solvers.solve import solver_names

    assert set(BATCH_SOLVERS) <= set(solver_names()) and "linearised" in BATCH_SOLVERS
    option = next(p for p in command.params if p.name == "solver")
    assert list(option.type.choices) == list(BATCH_SOLVERS)  # type: ignore[attr-defined]
    with pytest.raises(OptionError, match="spectral, nonlinear, linearised"):
        BatchParameters("seed-truck-axle", "axle", 60 / 3.6, solver="time-domain")
