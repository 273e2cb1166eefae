"""``pitchroll damage``: power-law damage, weighted stress factor and ESALs on one profile."""

from __future__ import annotations

import math
from pathlib import Path

import click

from pitchroll.base.errors import OptionError
from pitchroll.base.numbers import NUMBER
from pitchroll.cli._common import (
    emit_json,
    handle_errors,
    held_warnings,
    load_vehicle_for,
    profile_options,
    read_profile_file,
    speed_m_s,
    vehicle_model,
    vehicle_model_options,
    vehicle_options,
)


def _positive(value: float, option: str, what: str) -> float:
    if not (math.isfinite(value) and value > 0):
        raise OptionError(f"option {option} must be {what} > 0, got {value!r}")
    return value


def _check_plot_path(path: str) -> None:
    p = Path(path)
    if p.suffix.lower() != ".png":
        raise OptionError(f"option --plot: {p} must be a .png file name")
    if p.is_dir():
        raise OptionError(f"option --plot: {p} is a directory; give an output file name")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise OptionError(f"option --plot: the folder {parent} does not exist")


@click.command("damage")
@click.argument("profile", type=click.Path(dir_okay=True))
@vehicle_options
@vehicle_model_options
@click.option(
    "--exponent", type=NUMBER, default="4", show_default=True, metavar="N",
    help="Damage exponent n [-], in (0, 20] (4: AASHO fourth-power law).",
)
@click.option(
    "--payload-factor", type=NUMBER, default="1", show_default=True, metavar="F",
    help="Payload multiplier F [-], > 0 (1 = legal load). A whole vehicle: the payload body's "
    "mass and inertias scale, the static axle loads follow from its equilibrium.",
)
@click.option(
    "--payload-fraction", type=NUMBER, default="0.6", show_default=True, metavar="S",
    help="Share of the legal sprung mass that is payload [-], in [0, 1) (a whole vehicle: "
    "of the payload body's mass).",
)
@click.option(
    "--payload-body", default=None, metavar="NAME",
    help="Whole vehicles: the body that carries the payload.  [default: the heaviest]",
)
@click.option(
    "--distribution", type=click.Choice(["uniform", "concentrated", "split"]), default=None,
    help="How the payload lies (beta 1/12, 0.005, 1/4).  [default: the vehicle's beta]",
)
@click.option(
    "--structural-number", type=NUMBER, default="5", show_default=True, metavar="SN",
    help="AASHTO structural number SN [-] for the LEF.",
)
@click.option(
    "--terminal-serviceability", type=NUMBER, default="2.5", show_default=True, metavar="PT",
    help="AASHTO terminal serviceability p_t [-], in [1.5, 4.2).",
)
@click.option("--json", "as_json", is_flag=True, help="One JSON object on stdout.")
@click.option(
    "--plot", "plot_path", type=click.Path(dir_okay=False), default=None, metavar="FILE.png",
    help="Write the load and weighted stress factor along the road to this PNG file.",
)
@profile_options
@handle_errors
def command(
    profile: str,
    vehicle_spec: str,
    alpha: float | None,
    beta: float | None,
    model: str | None,
    speed_kmh: str,
    spacing: float | None,
    exponent: float,
    payload_factor: float,
    payload_fraction: float,
    payload_body: str | None,
    distribution: str | None,
    boundary: str,
    structural_number: float,
    terminal_serviceability: float,
    as_json: bool,
    plot_path: str | None,
    units: str | None,
) -> None:
    """Pavement damage (power law, Cebon's weighted stress factor, AASHTO ESALs) on PROFILE.

    The damage is also computed at the legal load (payload factor 1, same
    distribution) and the dynamic ESALs are compared with it. A whole vehicle (``--model
    vehicle``, or a whole-vehicle file or preset) gets the equivalency per wheel, per axle
    and per axle group (tandem, tridem) besides; its payload lies on one body (the
    heaviest, or --payload-body), whose mass and inertias scale, and its axle loads come
    from the static equilibrium again (docs/damage.md).
    """
    try:
        speed = speed_m_s(speed_kmh)
    except click.BadParameter as exc:
        raise OptionError(f"option --speed {exc.message}") from None
    from pitchroll.pavement.damage.power_law import check_exponent

    check_exponent(exponent, "option --exponent")
    from pitchroll.pavement.damage.aashto import STANDARD_AXLE_N, aashto_lef

    try:  # the Guide's ranges, said with the option before anything is solved
        aashto_lef(STANDARD_AXLE_N, structural_number=structural_number,
                   terminal_serviceability=terminal_serviceability)
    except OptionError as exc:
        option = ("--structural-number" if str(exc).startswith("structural number")
                  else "--terminal-serviceability")
        raise OptionError(f"option {option}: {exc}") from None
    from pitchroll.pavement.damage.payload import payload_problem

    problem = payload_problem(payload_factor, payload_fraction)
    if problem:  # the rule of the fleet file's payloads too
        raise OptionError(f"options --payload-factor/--payload-fraction: {problem}")
    given = click.get_current_context().get_parameter_source
    from click.core import ParameterSource

    if payload_factor == 1.0:  # the legal load: options that cannot change the answer
        for name, option, moot in (("payload_fraction", "--payload-fraction",
                                    distribution is None),
                                   ("payload_body", "--payload-body", True)):
            if moot and given(name) == ParameterSource.COMMANDLINE:
                raise OptionError(f"{option} cannot change the answer at the legal load "
                                  "(--payload-factor 1): give --payload-factor F"
                                  + ("" if name == "payload_body"
                                     else " or a --distribution"))
    model, spacing_m = vehicle_model(vehicle_spec, model, spacing=spacing, alpha=alpha,
                                     beta=beta, distribution=distribution,
                                     payload_body=payload_body)
    if plot_path is not None:
        _check_plot_path(plot_path)
    from pitchroll.base.files import check_outputs

    check_outputs([("--plot", plot_path)], inputs=[profile])
    vehicle = load_vehicle_for(vehicle_spec, model, alpha=alpha, beta=beta, spacing_m=spacing_m)
    from pitchroll.pavement.damage.payload import loaded_description
    from pitchroll.runs.damage_scenarios import scenario

    # what cannot be loaded (an unknown --payload-body, a payload no vehicle carries):
    # refused before the profile is read
    loaded_description(vehicle, payload_factor, payload_fraction, distribution=distribution,
                       payload_body=payload_body)
    with held_warnings():  # the reading's warnings only once the vehicle fits the road
        road = read_profile_file(profile, units)
        result = scenario(
            road, vehicle, speed, payload_factor=payload_factor, distribution=distribution,
            payload_fraction=payload_fraction, payload_body=payload_body, exponent=exponent,
            boundary=boundary, structural_number=structural_number,
            terminal_serviceability=terminal_serviceability,
        )
    if plot_path is not None:
        from pitchroll.outputs.plots import damage_figure, save_figure

        figure = damage_figure(result.loaded.spatial, labels=result.loaded.result.labels)
        save_figure(figure, plot_path, dpi=120)
    if as_json:
        emit_json(result.to_dict())
    else:
        click.echo(result.loaded.table())
        for line in result.comparison_lines():
            click.echo(line)


