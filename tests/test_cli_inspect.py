"""Tests of ``inducedgait inspect FILE`` (``cli.inspect``).

Expected values: the facts of ../shared's Plug-in Gait walk as its README and the C3D
parameters give them (66.5 kg, 100 Hz from frame 341, the lab's events), written by hand; small
TRC files written here.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from inducedgait.cli import main

from .test_io_opensim import trc_text

SHARED = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"
WALK = SHARED / "pig-flatfoot" / "walk.c3d"


def inspect(capsys, *words: str) -> tuple[int, list[str], str]:
    status = main(["inspect", *words])
    captured = capsys.readouterr()
    return status, captured.out.splitlines(), captured.err


def test_a_plug_in_gait_walk_is_listed_and_every_point_is_filled(capsys, tmp_path):
    if not WALK.is_file():
        pytest.skip(f"shared data not found at {WALK}")
    os.chdir(tmp_path)
    status, lines, err = inspect(capsys, str(WALK))
    assert (status, err) == (0, "")
    assert f"{WALK}: C3D file" == lines[0]
    assert "frames: 255 at 100 Hz, 3.41–5.95 s on the file's clock" in lines
    assert "note: points in mm (POINT:UNITS): converted to m" in lines
    assert any(line.startswith("body mass: 66.5 kg (") for line in lines)
    assert "events, right: foot strike 4.040, 5.310 s; foot off 4.870 s" in lines
    assert sum(line.startswith("force plate ") for line in lines) == 2
    right = lines.index("right leg:")
    assert lines[right + 4].startswith("  hip      ← RFEP  (the lab's joint centre: Plug-in Gait")
    assert lines.count("  every point filled") == 2
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_markers_alone_and_one_side(capsys):
    if not WALK.is_file():
        pytest.skip(f"shared data not found at {WALK}")
    status, lines, _ = inspect(capsys, str(WALK), "--side", "left", "--joint-centres", "markers")
    assert status == 0
    assert "right leg:" not in lines
    hip = [line for line in lines if line.startswith("  hip ")]
    assert hip == [
        "  hip      ← Harrington hip from RASI, LASI, RPSI, LPSI  (Harrington et al. (2007) "
        "regression from the pelvis markers)"
    ]


def trc(folder: Path, labels: tuple[str, ...]) -> Path:
    time = np.arange(6) / 100.0
    positions = np.tile(np.arange(3 * len(labels), dtype=float).reshape(-1, 3), (6, 1, 1))
    path = folder / "lab.trc"
    path.write_text(trc_text(labels, 100.0 + positions, time))
    return path


def test_missing_points_exit_0_with_a_marker_map_that_works(capsys, tmp_path):
    # Unknown knee and hip names: listed as missing, and a marker map to fill in is printed;
    # filled in and given back, every point of the right leg is found.
    path = trc(tmp_path, ("RTOE", "R_KNEE_X", "RANK", "HIPR_X", "RSHO"))
    status, lines, err = inspect(capsys, str(path), "--side", "right")
    assert (status, err) == (0, "")
    assert "  knee     : MISSING, wanted (RKJC, RFEO, RKNE/RLE + RKNM/RME, RKNE/RLE)" in lines
    start = lines.index('  a --marker-map file to fill in ("?": name the file\'s label):')
    snippet = [line.strip() for line in lines[start + 1 :] if line.startswith("    ")]
    assert snippet == [
        "[right]",
        'mtp = "RTOE"',
        'ankle = "RANK"',
        'knee = "?"',
        'hip = "?"',
        'shoulder = "RSHO"',
    ]
    filled = "\n".join(snippet).replace('knee = "?"', 'knee = "R_KNEE_X"')
    (tmp_path / "map.toml").write_text(filled.replace('hip = "?"', 'hip = "HIPR_X"'))
    given = str(tmp_path / "map.toml")
    status, lines, _ = inspect(capsys, str(path), "--side", "right", "--marker-map", given)
    assert status == 0, lines
    assert "  every point filled" in lines


@pytest.mark.parametrize(
    ("words", "message"),
    [
        (["walk.csv"], "error: walk.csv: inspect reads C3D (.c3d) and TRC (.trc) files"),
        (["no/such.c3d"], "error: no/such.c3d: no such file"),
        (["no/such.trc"], "error: no/such.trc: no such file"),
    ],
)
def test_a_file_that_cannot_be_read_is_one_line(capsys, words, message):
    status, lines, err = inspect(capsys, *words)
    assert (status, lines, err.rstrip("\n")) == (2, [], message)


@pytest.mark.parametrize(
    "name",
    ["others/Gait.c3d", "c3d.org/sample04/sub_labels.c3d", "TRCSamples/SprintMotion.trc"],
)
def test_other_labs_files_are_listed_without_a_traceback(capsys, name):
    path = SHARED / "btk-samples" / name
    if not path.is_file():
        pytest.skip(f"shared data not found at {path}")
    status, lines, err = inspect(capsys, str(path))
    assert (status, err) == (0, "")
    assert lines.count("  every point filled") == 2


def test_events_outside_the_files_clock_are_marked(capsys):
    # Plug-in Gait's full-body trial: its EVENT list holds strikes at 0 s, before its clock.
    path = SHARED / "btk-samples" / "PiG" / "PiG_Motion-FlatFoot-Full.c3d"
    if not path.is_file():
        pytest.skip(f"shared data not found at {path}")
    status, lines, _ = inspect(capsys, str(path))
    assert status == 0
    right = next(line for line in lines if line.startswith("events, right:"))
    assert "0.000 (outside)" in right and "2.020, 4.050 s" in right
    assert any("events lie outside its clock (1.47–4.61 s)" in line for line in lines)
