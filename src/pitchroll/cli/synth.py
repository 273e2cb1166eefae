"""``pitchroll synth``: write a random two-track ISO 8608 road profile."""

from __future__ import annotations

from pathlib import Path

import click

from pitchroll.base.files import quoted
from pitchroll.cli._common import fail, handle_errors
from pitchroll.cli.iri import parse_number

#: --waviness must lie below this [-] (:func:`pitchroll.road.synthetic.synthesize`'s range).
MAX_WAVINESS = 10.0
#: Most digits of a ``--seed`` [-]: Python's own limit on converting text to an integer.
MAX_SEED_DIGITS = 4300


@click.command("synth")
@click.option("--class", "iso_class", default=None, metavar="A-H",
              help="ISO 8608 class A-H (G_d(n_0), w = 2).")
@click.option(
    "--gd0", default=None, metavar="M3",
    help="G_d(n_0) at n_0 = 0.1 cycles/m [m^3], instead of --class.",
)
@click.option("--waviness", default=None, metavar="W",
              help="Waviness w [-], > 0.  [default: 2]")
@click.option("--length", "length", required=True, metavar="M", help="Profile length [m], > 0.")
@click.option("--dx", "dx", required=True, metavar="M", help="Sample spacing [m], > 0.")
@click.option(
    "--coherence",
    "coherence",
    type=click.Choice(["correlated", "independent", "isotropic"]),
    default="isotropic",
    show_default=True,
    help="Left/right model: correlated, independent, isotropic (Dodds & Robson 1973).",
)
@click.option("--track-width", "track_width", default=None, metavar="M",
              help="Wheel-path spacing [m].  [default: 1.8]")
@click.option("--seed", "seed", default=None, metavar="N",
              help="Integer seed (same seed, same road).  [default: a new road each run]")
@click.option("--units", default="m", show_default=True, metavar="UNIT",
              help="Elevation units written to a text profile (m, mm, cm, um, in, ft): the "
              "header says them (left_mm ...), so every command reads them back.")
@click.option("--out", "out", required=True, metavar="FILE",
              help="Output file; format from the suffix (.csv, .txt, .erd).")
@handle_errors
def command(
    iso_class: str | None,
    gd0: str | None,
    waviness: str | None,
    length: str,
    dx: str,
    coherence: str,
    track_width: str | None,
    seed: str | None,
    units: str,
    out: str,
) -> None:
    """Generate a random road of an ISO 8608 class (or G_d(n_0), w) and write it to --out."""
    from pitchroll.base.errors import OptionError
    from pitchroll.base.limits import check_samples
    from pitchroll.road.profile import MIN_SAMPLES
    from pitchroll.road.synthetic import (
        COHERENCE_MODELS,
        DEFAULT_MIN_FREQUENCY,
        DEFAULT_TRACK_WIDTH_M,
        GD_N0_RANGE_M3,
        synthesize,
    )

    if (iso_class is None) == (gd0 is None):
        fail("give exactly one of --class (A-H) and --gd0 (G_d(n_0) [m^3])")
    if iso_class is not None and iso_class.strip().upper() not in tuple("ABCDEFGH"):
        fail(f"--class: unknown ISO 8608 class {iso_class!r}; allowed: A, B, C, D, E, F, G, H")
    if coherence not in COHERENCE_MODELS:
        fail(f"--coherence: unknown model {coherence!r}; allowed: {', '.join(COHERENCE_MODELS)}")
    gd0_m3 = parse_number(gd0, "--gd0", positive=True)
    low, high = GD_N0_RANGE_M3
    if gd0_m3 is not None and not low <= gd0_m3 <= high:
        fail(f"--gd0: got {gd0!r} m^3; allowed: {low:g}-{high:g} m^3 (classes A-H: 1.6e-05-0.26)")
    w = parse_number(waviness, "--waviness", positive=True)
    if w is not None and not w < MAX_WAVINESS:  # the library's range, said with the option
        fail(f"--waviness: got {waviness!r}; allowed: a number in (0, {MAX_WAVINESS:g})")
    length_m = parse_number(length, "--length", positive=True)
    dx_m = parse_number(dx, "--dx", positive=True)
    width_m = parse_number(track_width, "--track-width", positive=True)
    if width_m is not None:  # the wheel paths of a vehicle (vehicles.description)
        from pitchroll.vehicles.description import PLAUSIBLE_RANGES

        low_m, high_m, _ = PLAUSIBLE_RANGES["vehicle"]["track_width"]
        if not low_m <= width_m <= high_m:
            fail(f"--track-width: got {track_width!r} m; allowed: {low_m:g}-{high_m:g} m "
                 "(the wheel paths of a vehicle)")
    assert length_m is not None and dx_m is not None
    # before anything is allocated (length / dx may even overflow to inf)
    check_samples(length_m / dx_m + 1, f"--length {length_m:g} m at --dx {dx_m:g} m", OptionError)
    if 0.5 / dx_m <= DEFAULT_MIN_FREQUENCY:  # no wavelength of the band is sampled
        fail(f"--dx: got {dx!r} m; allowed: < {0.5 / DEFAULT_MIN_FREQUENCY:g} m (the road's "
             f"waves start at {1 / DEFAULT_MIN_FREQUENCY:g} m, and a wave needs two samples)")
    if round(length_m / dx_m) + 1 < MIN_SAMPLES:
        fail(
            f"--length: {length_m:g} m at --dx {dx_m:g} m is too short; allowed: "
            f">= {(MIN_SAMPLES - 1) * dx_m:g} m ({MIN_SAMPLES} samples)"
        )
    seed_value: int | None = None
    if seed is not None:
        text = seed.strip()
        if not (text.isascii() and text.isdigit()):  # not '１', '1_0' nor '-1'
            fail(f"--seed: got {seed!r}; allowed: a non-negative integer")
        if len(text.lstrip("0")) > MAX_SEED_DIGITS:  # Python converts at most 4300 digits
            fail(f"--seed: got {len(text)} digits; allowed: a non-negative integer of at most "
                 f"{MAX_SEED_DIGITS} digits")
        seed_value = int(text)
        if seed_value is not None and seed_value < 0:
            fail(f"--seed: got {seed!r}; allowed: a non-negative integer")
    from pitchroll.road.io.text import UNIT_FACTORS

    if units not in UNIT_FACTORS:
        fail(f"--units: unknown units {units!r}; allowed: {', '.join(UNIT_FACTORS)}")
    if units != "m" and Path(out).suffix.lower() not in (".csv", ".txt"):
        fail(f"--units {units} applies to text profiles (.csv, .txt) only; {out} is not one "
             "(an ERD file states its units in its header, in metres)")
    from pitchroll.base.files import check_outputs

    check_outputs([("--out", out)])
    road = synthesize(
        length_m,
        dx_m,
        iso_class=iso_class.strip().upper() if iso_class is not None else None,
        gd_n0_m3=gd0_m3,
        waviness=2.0 if w is None else w,
        coherence=coherence,  # type: ignore[arg-type]
        track_width_m=DEFAULT_TRACK_WIDTH_M if width_m is None else width_m,
        seed=seed_value,
    )
    from pitchroll.road.io import write_profile

    write_profile(road, out, **({"units": units} if units != "m" else {}))
    click.echo(
        f"wrote {quoted(out)}: {road.n_samples} samples x 2 tracks, dx {dx_m:g} m, "
        f"{road.source.strip('<>')}" + (f", elevations in {units}" if units != "m" else ""),
        err=True,
    )
