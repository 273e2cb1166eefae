"""Shared fixtures: real profiles from ../shared/profiles (or the bundled copies)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings

# Property tests draw the same examples on every run and machine ("derandomize"): the suite's
# outcome is a function of the code, not of a random seed. HYPOTHESIS_PROFILE=explore draws
# fresh examples (for looking for new counterexamples, not for CI).
settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("explore", derandomize=False, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

ROOT = Path(__file__).resolve().parents[1]
SHARED_CANDIDATES = (
    ()
    if os.environ.get("PITCHROLL_TEST_LOCAL_DATA")  # check that the local copies suffice
    else (ROOT.parent / "shared" / "profiles", Path("/work/shared/profiles"))
)
#: Local copies: bundled in the package, or kept with the tests.
LOCAL_COPIES = {
    "profile_1.txt": ROOT / "src" / "pitchroll" / "data" / "michalsorel_profile_1.txt",
    "profile_2.txt": ROOT / "tests" / "data" / "michalsorel_profile_2.txt",
}


def real_path(*parts: str) -> Path:
    """Where a real profile of ../shared/profiles is: the shared folder when present, else the
    copy bundled in src/pitchroll/data or kept in tests/data (so CI on a clean clone runs the
    real-file tests too). The returned path may not exist."""
    for root in SHARED_CANDIDATES:
        if root.joinpath(*parts).exists():
            return root.joinpath(*parts)
    name = parts[-1]
    local = LOCAL_COPIES.get(name, ROOT / "src" / "pitchroll" / "data" / name)
    return local


def real_file(*parts: str) -> Path:
    """Like :func:`real_path`, skipping the test when the file is nowhere."""
    p = real_path(*parts)
    if not p.exists():
        pytest.skip(f"real profile {'/'.join(parts)} not available")
    return p


@pytest.fixture(autouse=True)
def _mpl_config(tmp_path_factory: pytest.TempPathFactory) -> None:
    os.environ.setdefault("MPLCONFIGDIR", str(tmp_path_factory.mktemp("mpl")))
    os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def michalsorel_path() -> Path:
    return real_file("michalsorel-iri", "profile_1.txt")


@pytest.fixture
def michalsorel(michalsorel_path: Path):  # type: ignore[no-untyped-def]
    from pitchroll.road.io import read_profile

    return read_profile(michalsorel_path)


def smooth_two_track(
    n: int = 2**14, dx: float = 0.05, seed: int = 7, shift: int = 1234, band: int = 4
):
    """A band-limited periodic two-track road (content below 1/band of Nyquist), with a
    roughness that gives the seed truck a DLC of about 0.1 at 80 km/h."""
    from pitchroll.road.profile import RoadProfile

    rng = np.random.default_rng(seed)
    k = np.arange(n // 2 + 1)
    kappa = 2 * np.pi * k / (n * dx)
    amp = np.zeros_like(kappa)
    inside = (k > 0) & (k < n // (2 * band))
    amp[inside] = 4e-5 / np.maximum(kappa[inside], 0.05)  # roughly ISO-like, w = 2
    spec = amp * np.exp(2j * np.pi * rng.random(k.size)) * n
    z1 = np.fft.irfft(spec, n)
    spec2 = amp * np.exp(2j * np.pi * rng.random(k.size)) * n
    z2 = 0.7 * z1 + 0.3 * np.fft.irfft(spec2, n)
    return RoadProfile(np.vstack([z1, np.roll(z2, shift)]), dx_m=dx, source="smooth")


def invoke(*args: object):  # type: ignore[no-untyped-def]
    """The command line run in the process (click's ``CliRunner``), each argument as text."""
    from click.testing import CliRunner

    from pitchroll.cli import main

    return CliRunner().invoke(main, [str(a) for a in args])


def one_error(result):  # type: ignore[no-untyped-def]
    """The one line of a CLI run (click's ``CliRunner`` result) refused as bad input: exit
    status 2, no exception but the exit, stderr exactly one ``pitchroll: error:`` line (no
    warning before it). Shared by the hostile-input tests."""
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), \
        result.exception
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("pitchroll: error:"), result.stderr
    return lines[0]
