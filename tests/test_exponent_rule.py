"""One rule for the damage exponent n in every command and module that raises loads to a
power (damage, fleet, batch --fleet): (0, 20], one line naming --exponent, nothing written;
and an implausible payload named by its option."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from pitchroll import fleet
from pitchroll.cli import main
from pitchroll.damage import MAX_EXPONENT, check_exponent
from pitchroll.errors import OptionError
from pitchroll.io import write_profile
from pitchroll.synthetic import synthesize


@pytest.fixture(scope="module")
def road(tmp_path_factory: pytest.TempPathFactory) -> str:
    path = tmp_path_factory.mktemp("road") / "road.csv"
    write_profile(synthesize(200.0, 0.05, iso_class="A", seed=1), path)
    return str(path)


def _commands(road: str, out: Path) -> dict[str, list[str]]:
    example = str(fleet.example_fleet_path())
    return {
        "damage": ["damage", road, "--speed", "80", "--model", "quarter"],
        "fleet": ["fleet", road, "--fleet", example, "--out", str(out)],
        "batch": ["batch", road, "--fleet", example, "--out", str(out)],
    }


@pytest.mark.parametrize("command", ["damage", "fleet", "batch"])
@pytest.mark.parametrize("value", ["0", "-1", "20.5", "200", "1e308"])
def test_every_command_refuses_the_same_exponents(command: str, value: str, road: str,
                                                  tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = CliRunner().invoke(main, [*_commands(road, out)[command], "--exponent", value])
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("pitchroll: error: ")
    assert "--exponent" in lines[0] and f"(0, {MAX_EXPONENT:g}]" in lines[0]
    assert not out.exists()


@pytest.mark.parametrize("value", [1e-3, 2.5, 4, 12, MAX_EXPONENT])
def test_the_rule_takes_the_exponents_damage_laws_use(value: float) -> None:
    assert check_exponent(value) == float(value)


@pytest.mark.parametrize("value", [0.0, -4.0, MAX_EXPONENT * 1.0001, float("nan"),
                                   float("inf")])
def test_the_rule_in_the_library(value: float) -> None:
    with pytest.raises(OptionError, match="exponent"):
        check_exponent(value, "--exponent")
    run = None  # fleet_map checks the exponent before it looks at the run
    with pytest.raises(OptionError, match="--exponent"):
        fleet.fleet_map(run, value)  # type: ignore[arg-type]


@pytest.mark.parametrize("vehicle", [["--model", "quarter"], ["--vehicle", "vbi2d-2a3"]])
def test_an_implausible_payload_names_the_option(vehicle: list[str], road: str) -> None:
    """A payload factor that makes an implausible vehicle is the option's fault: the one
    line names --payload-factor, not only a mass field the user never wrote."""
    result = CliRunner().invoke(main, ["damage", road, "--speed", "80", *vehicle,
                                       "--payload-factor", "1000"])
    assert result.exit_code == 2
    lines = [ln for ln in result.output.splitlines() if ln.startswith("pitchroll: error")]
    assert len(lines) == 1 and "--payload-factor 1000" in lines[0]
    assert "mass" in lines[0]
