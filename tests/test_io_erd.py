"""ERD reader and writer: hand-made files in the attested layouts, malformed files, round trips.

The hand-made files in ``tests/data`` come from ``tests/data/make_io_samples.py``; their
values are ``left = 1.5 i``, ``right = 2 - 0.5 i`` (file units) for scan ``i``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pitchroll.base.errors import PitchrollWarning, ProfileError
from pitchroll.road.io import read_profile, write_profile
from pitchroll.road.io.erd import read_erd, write_erd
from pitchroll.road.profile import RoadProfile

DATA = Path(__file__).parent / "data"
SCAN = np.arange(20)

LTPP_HEADER = [
    "ERDFILEV2.00",
    "      2,     20,     -1,      1,      5,       0.0250,     -1,",
    "TITLE   test",
    "SHORTNAMLEFT    RIGHT   ",
    "UNITSNAMmm      mm      ",
    "XUNITS  m",
    "END",
]


def ltpp_rows(n: int = 20) -> list[str]:
    return [f"{1.5 * i:10.4f}{2 - 0.5 * i:10.4f}" for i in range(n)]


def write_lines(path: Path, lines: list[str], newline: str = "\r\n") -> Path:
    path.write_bytes((newline.join(lines) + newline).encode("latin-1"))
    return path


# ---------------------------------------------------------------- hand-made files
def test_ltpp_style_two_channels_crlf_mm() -> None:
    prof = read_profile(DATA / "ltpp_style_2ch.erd")
    assert prof.n_tracks == 2
    assert prof.track_names == ("left", "right")
    assert prof.n_samples == 20
    assert prof.dx_m == 0.025
    assert prof.x0_m == 10.0
    np.testing.assert_allclose(prof.elevation_m[0], 1.5e-3 * SCAN, rtol=0, atol=1e-12)
    np.testing.assert_allclose(prof.elevation_m[1], 2e-3 - 0.5e-3 * SCAN, rtol=0, atol=1e-12)
    assert prof.metadata["channel_names"] == ("LEFT", "RIGHT")
    assert prof.metadata["channel_units"] == ("mm", "mm")
    assert prof.metadata["title"] == "LTPP-style hand-made test profile"


def test_vs_compact_line2_continuation_inches_feet() -> None:
    prof = read_erd(DATA / "vs_compact_1ch.erd")
    assert prof.n_tracks == 1
    # UNITSNAM's value is on its '&1000' continuation line: inches
    np.testing.assert_allclose(prof.elevation_m[0], 1.5 * 0.0254 * SCAN, rtol=0, atol=1e-12)
    assert prof.dx_m == pytest.approx(0.1 * 0.3048, abs=1e-15)
    assert prof.x0_m == pytest.approx(3 * 0.3048, abs=1e-15)
    assert prof.metadata["channel_units"] == ("in",)


def test_binary_pair_with_distance_channel() -> None:
    prof = read_erd(DATA / "binary_road.erd")
    assert prof.metadata["distance_channel"] is True
    assert prof.metadata["data_file"].endswith("binary_road.bin")
    assert prof.n_tracks == 2
    # the DIST channel (0.1 m steps) wins over line 2's nominal 0.05 m
    assert prof.dx_m == pytest.approx(0.1, abs=1e-7)
    assert prof.x0_m == pytest.approx(5.0, abs=1e-6)
    np.testing.assert_allclose(prof.elevation_m[0], 1.5e-3 * SCAN, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(prof.elevation_m[1], 2e-3 - 0.5e-3 * SCAN, rtol=1e-6, atol=1e-9)


def test_binary_distance_channel_option_off(tmp_path: Path) -> None:
    for suffix in (".erd", ".bin"):
        (tmp_path / f"road{suffix}").write_bytes((DATA / f"binary_road{suffix}").read_bytes())
    with pytest.raises(ProfileError, match="3 elevation channels"):
        read_erd(tmp_path / "road.erd", distance_channel=False)


def test_binary_companion_name_dot_bin(tmp_path: Path) -> None:
    """UMTRI's own convention: header 'out' (no suffix), data 'out.bin'."""
    header = [
        "ERDFILEV2.00",
        "2,20,20,8,1,0.05",
        "SHORTNAMLEFT    RIGHT   ",
        "UNITSNAMm       m       ",
        "XUNITS  m",
        "XSTART  1.25",
        "END",
    ]
    write_lines(tmp_path / "out.erd.txt", header)
    scans = np.column_stack([1.5e-3 * SCAN, 2e-3 - 0.5e-3 * SCAN]).astype("<f4")
    (tmp_path / "out.erd.txt.bin").write_bytes(scans.tobytes())
    prof = read_erd(tmp_path / "out.erd.txt")
    assert prof.metadata["data_file"].endswith("out.erd.txt.bin")
    assert prof.x0_m == 1.25 and prof.dx_m == 0.05
    np.testing.assert_allclose(prof.elevation_m, scans.T.astype(float), rtol=0, atol=0)


def test_binary_bytes_per_record_mismatch_warns(tmp_path: Path) -> None:
    header = ["ERDFILEV2.00", "1,20,20,1,1,0.05", "UNITSNAMm", "XUNITS  m", "END"]
    write_lines(tmp_path / "a.erd", header)
    (tmp_path / "a.bin").write_bytes((1e-3 * SCAN).astype("<f4").tobytes())
    with pytest.warns(PitchrollWarning, match="field 4 says 1 bytes per record"):
        prof = read_erd(tmp_path / "a.erd")
    assert prof.elevation_m[0, 19] == pytest.approx(0.019, rel=1e-6)


def test_distance_channel_forced_and_auto_rule(tmp_path: Path) -> None:
    rows = [f"{0.25 * i:g} {1.5 * i:g}" for i in range(20)]
    lines = [
        "ERDFILEV2.00",
        "2,-1,-1,1,5,0.1",
        "SHORTNAMX       Z       ",
        "UNITSNAMm       mm      ",
        "XUNITS  m",
        "END",
        *rows,
    ]
    write_lines(tmp_path / "x.erd", lines)
    # 'X' is not a distance name: two elevation tracks by default
    auto = read_erd(tmp_path / "x.erd")
    assert auto.n_tracks == 2 and auto.dx_m == 0.1
    forced = read_erd(tmp_path / "x.erd", distance_channel=True)
    assert forced.n_tracks == 1 and forced.dx_m == pytest.approx(0.25)
    np.testing.assert_allclose(forced.elevation_m[0], 1.5e-3 * SCAN, atol=1e-12)
    # DIST in metres but decreasing: refused, not read as an elevation channel (it was,
    # silently: a ramp of metres as a track), unless the reader is told so
    rows = [f"{10 - 0.25 * i:g} {1.5 * i:g}" for i in range(20)]
    lines[2] = "SHORTNAMDIST    Z       "
    write_lines(tmp_path / "d.erd", lines[:6] + rows)
    with pytest.raises(ProfileError, match=r"d\.erd: channel 1 \('DIST', m\) is named a "
                                           r"distance but does not increase at scan 2"):
        read_erd(tmp_path / "d.erd")
    assert read_erd(tmp_path / "d.erd", distance_channel=False).n_tracks == 2
    with pytest.raises(ProfileError, match=r"d\.erd: distance_channel=True .* strictly increasing"):
        read_erd(tmp_path / "d.erd", distance_channel=True)


def test_continuation_splits_channel_fields(tmp_path: Path) -> None:
    lines = [
        "ERDFILEV2.00",
        "2,20,20,1,5,0.05",
        "SHORTNAMLEFT    RI",
        "&1000   GHT     ",
        "UNITSNAMmm      ",
        "&1000   in      ",
        "XUNITS  m",
        "END",
        *ltpp_rows(),
    ]
    write_lines(tmp_path / "c.erd", lines, newline="\n")
    prof = read_erd(tmp_path / "c.erd")
    assert prof.metadata["channel_names"] == ("LEFT", "RIGHT")
    assert prof.metadata["channel_units"] == ("mm", "in")
    assert prof.elevation_m[1, 0] == pytest.approx(2 * 0.0254)


def test_one_value_per_line_two_channels(tmp_path: Path) -> None:
    values = [f"{v:g}" for i in range(20) for v in (1.5 * i, 2 - 0.5 * i)]
    write_lines(tmp_path / "s.erd", LTPP_HEADER + values)
    prof = read_erd(tmp_path / "s.erd")
    np.testing.assert_allclose(prof.elevation_m[1], 2e-3 - 0.5e-3 * SCAN, atol=1e-12)


def test_nan_short_gap_bridged_with_warning(tmp_path: Path) -> None:
    rows = ltpp_rows()
    rows[5] = "nan 0.0"
    write_lines(tmp_path / "g.erd", LTPP_HEADER + rows)
    with pytest.warns(PitchrollWarning, match="bridged gap"):
        prof = read_erd(tmp_path / "g.erd")
    assert prof.elevation_m[0, 5] == pytest.approx(7.5e-3)


# ---------------------------------------------------------------- malformed files
@pytest.mark.parametrize(
    ("edit", "pattern"),
    [
        (lambda h, r: (["ERDFILEV1.00", *h[1:]], r), r"line 1: not an ERD file.*ERDFILEV2\.00"),
        (lambda h, r: ([h[0], "2,20", *h[2:]], r), r"line 2: bad format line.*at least 6"),
        (lambda h, r: ([h[0], "2,x,-1,1,5,0.1", *h[2:]], r), r"line 2: bad format line.*numbers"),
        (lambda h, r: ([h[0], "4,20,-1,1,5,0.1", *h[2:]], r), r"line 2: 4 channels"),
        (lambda h, r: ([h[0], "2,20,-1,1,3,0.1", *h[2:]], r), r"line 2: unknown data type code 3"),
        (lambda h, r: ([h[0], "2,20,-1,1,5,0", *h[2:]], r), r"line 2: sample interval '0'"),
        (lambda h, r: ([h[0], "2,0,-1,1,5,0.1", *h[2:]], r), r"line 2: 0 points per channel"),
        (lambda h, r: ([x for x in h if x != "END"], r), r"no END line closes the ERD header"),
        (lambda h, r: (h, r[:-1]), r"line 26: text data hold 19 scans, cut short; line 2"),
        (lambda h, r: (h, [*r, "0 0"]), r"hold 21 scans; line 2 \(field 2\) declares 20"),
        (lambda h, r: (h, [*r[:3], "1 2 3", *r[4:]]), r"line 11: 3 values where a scan has 2"),
        (lambda h, r: (h, [*r[:3], "1 abc", *r[4:]]), r"line 11: not a row of numbers"),
        (
            lambda h, r: ([*h[:4], "UNITSNAMmm      furlongs", *h[5:]], r),
            r"line 5: unknown UNITSNAM \(channel 2, 'RIGHT'\) unit 'furlongs'",
        ),
        (
            lambda h, r: ([*h[:5], "XUNITS  parsecs", *h[6:]], r),
            r"line 6: unknown XUNITS unit 'parsecs'",
        ),
        (lambda h, r: ([*h[:3], "SCALEFAC2.0", *h[3:]], r), r"line 4: keyword 'SCALEFAC' looks"),
        (lambda h, r: ([*h[:3], "OFFSET  0.5", *h[3:]], r), r"line 4: keyword 'OFFSET' looks"),
        (lambda h, r: ([*h[:2], "&1000   x", *h[2:]], r), r"line 3: continuation line"),
        (lambda h, r: ([*h[:3], "XSTART  ten", *h[3:]], r), r"line 4: XSTART 'ten'"),
        (lambda h, r: (h, []), r"line 7: no data after END"),
    ],
)
def test_malformed_text_files(tmp_path: Path, edit, pattern: str) -> None:  # type: ignore[no-untyped-def]
    header, rows = edit(list(LTPP_HEADER), ltpp_rows())
    path = write_lines(tmp_path / "bad.erd", header + rows)
    with pytest.raises(ProfileError, match=pattern) as info:
        read_profile(path)
    message = str(info.value)
    assert str(path) in message
    assert "\n" not in message


def test_odd_value_count_one_per_line(tmp_path: Path) -> None:
    values = [f"{i:g}" for i in range(41)]
    lines = [LTPP_HEADER[0], "2,-1,-1,1,5,0.1", *LTPP_HEADER[2:], *values]
    path = write_lines(tmp_path / "odd.erd", lines)
    with pytest.raises(ProfileError, match=r"line 48: 41 values after END are not a whole"):
        read_erd(path)


def test_binary_cut_short_and_missing(tmp_path: Path) -> None:
    header = ["ERDFILEV2.00", "2,20,20,8,1,0.05", "UNITSNAMm       m       ", "XUNITS  m", "END"]
    write_lines(tmp_path / "b.erd", header)
    with pytest.raises(ProfileError, match=r"b\.erd: data type 1 \(binary\) but no companion"):
        read_erd(tmp_path / "b.erd")
    scans = np.zeros((20, 2), dtype="<f4").tobytes()
    (tmp_path / "b.bin").write_bytes(scans[:-3])
    with pytest.raises(ProfileError, match=r"b\.bin: binary data cut short: 157 bytes"):
        read_erd(tmp_path / "b.erd")
    (tmp_path / "b.bin").write_bytes(scans[:-8])
    with pytest.raises(ProfileError, match=r"b\.bin: binary data hold 19 scans, cut short"):
        read_erd(tmp_path / "b.erd")
    (tmp_path / "b.bin").write_bytes(b"")
    with pytest.raises(ProfileError, match=r"b\.bin: binary data file .* is empty"):
        read_erd(tmp_path / "b.erd")


def test_empty_and_missing_files(tmp_path: Path) -> None:
    (tmp_path / "e.erd").write_bytes(b"  \r\n")
    with pytest.raises(ProfileError, match=r"e\.erd: file is empty"):
        read_erd(tmp_path / "e.erd")
    with pytest.raises(ProfileError, match="no such profile file"):
        read_erd(tmp_path / "none.erd")


def test_missing_units_warn(tmp_path: Path) -> None:
    lines = ["ERDFILEV2.00", "1,20,-1,1,5,0.1", "END", *[f"{i}" for i in range(20)]]
    write_lines(tmp_path / "u.erd", lines)
    with pytest.warns(PitchrollWarning) as record:
        prof = read_erd(tmp_path / "u.erd")
    messages = " ".join(str(w.message) for w in record)
    assert "no UNITSNAM" in messages and "no XUNITS" in messages
    assert prof.elevation_m[0, 19] == 19.0


# ---------------------------------------------------------------- writer
def random_profile(n_tracks: int, seed: int = 7) -> RoadProfile:
    rng = np.random.default_rng(seed)
    z = 583.0 + np.cumsum(rng.normal(0, 1e-3, size=(n_tracks, 500)), axis=1)
    return RoadProfile(
        z,
        dx_m=0.01524,
        x0_m=478.123456789,
        source="random",
        track_names=("left", "right")[:n_tracks],
        history=("made up",),
    )


@pytest.mark.parametrize("n_tracks", [1, 2])
@pytest.mark.parametrize("units", ["m", "mm", "in"])
def test_round_trip(tmp_path: Path, n_tracks: int, units: str) -> None:
    prof = random_profile(n_tracks)
    path = tmp_path / "rt.erd"
    write_profile(prof, path, units=units)
    back = read_profile(path)
    assert back.n_tracks == n_tracks
    assert back.dx_m == prof.dx_m  # printed with enough digits: exact
    assert back.x0_m == pytest.approx(prof.x0_m, abs=1e-12)
    np.testing.assert_allclose(back.distance_m, prof.distance_m, rtol=0, atol=1e-9)
    np.testing.assert_allclose(back.elevation_m, prof.elevation_m, rtol=0, atol=1e-9)


def test_writer_layout(tmp_path: Path) -> None:
    prof = random_profile(2)
    path = tmp_path / "w.erd"
    write_erd(prof, path, title="my road")
    raw = path.read_bytes()
    assert raw.count(b"\r\n") == raw.count(b"\n")  # CRLF throughout
    lines = raw.decode().split("\r\n")
    assert lines[0] == "ERDFILEV2.00"
    assert lines[1] == "      2,    500,     -1,      1,      5,     0.015240,     -1,"
    assert lines[2] == "TITLE   my road"
    assert lines[3] == "SHORTNAMLEFT    RIGHT   "
    assert lines[4] == "UNITSNAMm       m       "
    assert "XUNITS  m" in lines and "XSTART  478.123456789" in lines
    assert "HISTORY made up" in lines
    assert len(lines[lines.index("END") + 1].split()) == 2
    assert not list(tmp_path.glob("*.part"))


def test_writer_interval_digits(tmp_path: Path) -> None:
    prof = RoadProfile(np.zeros(20), dx_m=0.1 / 3)
    write_erd(prof, tmp_path / "d.erd")
    line2 = (tmp_path / "d.erd").read_text().splitlines()[1]
    assert float(line2.split(",")[5]) == 0.1 / 3


def test_writer_unknown_units(tmp_path: Path) -> None:
    with pytest.raises(ProfileError, match="unknown elevation unit 'yards'"):
        write_erd(random_profile(1), tmp_path / "x.erd", units="yards")


def test_no_xunits_warning_when_a_dist_channel_gives_the_distance(tmp_path: Path) -> None:
    """The DIST channel's own unit (UNITSNAM) sets the distance: XUNITS is not needed."""
    import warnings

    rows = [f"{0.25 * i:g} {1.5 * i:g}" for i in range(20)]
    lines = ["ERDFILEV2.00", "2,-1,-1,1,5,0.25", "SHORTNAMDIST    Z       ",
             "UNITSNAMft      mm      ", "END", *rows]
    write_lines(tmp_path / "d.erd", lines)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        prof = read_erd(tmp_path / "d.erd")
    assert prof.metadata["distance_channel"] and prof.dx_m == pytest.approx(0.25 * 0.3048)
    lines[2] = "SHORTNAMX       Z       "  # no distance channel: the interval needs XUNITS
    write_lines(tmp_path / "x.erd", lines)
    with pytest.warns(PitchrollWarning, match="no XUNITS line"):
        read_erd(tmp_path / "x.erd")


def test_utf8_bom_accepted_and_line2_infinities_refused(tmp_path: Path) -> None:
    lines = list(LTPP_HEADER) + ltpp_rows()
    path = tmp_path / "bom.erd"
    path.write_bytes(b"\xef\xbb\xbf" + ("\r\n".join(lines) + "\r\n").encode("latin-1"))
    assert read_erd(path).n_samples == 20
    for field in range(5):
        tokens = ["2", "20", "-1", "1", "5", "0.025"]
        tokens[field] = "inf"
        bad = [lines[0], ",".join(tokens), *lines[2:]]
        with pytest.raises(ProfileError, match=r"line 2: bad format line .*fields 1-5 must be"):
            read_erd(write_lines(tmp_path / f"inf{field}.erd", bad))


def test_a_binary_companion_that_is_no_file_is_named(tmp_path: Path) -> None:
    """Round four: a ``.bin`` that is a folder (or a FIFO, a link loop) was reported as "no
    companion data file was found"."""
    header = ["ERDFILEV2.00", "1,20,20,4,1,0.05", "UNITSNAMm", "XUNITS  m", "END"]
    write_lines(tmp_path / "a.erd", header)
    (tmp_path / "a.bin").mkdir()
    with pytest.raises(ProfileError, match=r"a\.bin: is a directory, not a binary ERD data"):
        read_erd(tmp_path / "a.erd")
    (tmp_path / "a.bin").rmdir()
    with pytest.raises(ProfileError, match="no companion data file was found"):
        read_erd(tmp_path / "a.erd")
