"""Tests of the OpenSim readers (``io.opensim``): TRC markers, .mot/.sto storages, GRF plates.

Synthetic files are written here: the walker of ``test_io_c3d`` in OpenSim's ground frame
(x forward, y up, z right, so no rotation), markers in mm, and a GRF .mot at 1000 Hz with one
``r_``/``l_`` force set per foot. On ../shared's measured walk the reader must reproduce the
GRF and CoP of ``right.csv``/``left.csv`` (plates averaged the same way, the plate surface at
y = −7.5 mm moved to 0) and the Harrington hip, toe and shoulder of ``*_markers.csv``.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from inducedgait.errors import InputError
from inducedgait.io import READERS, read_trial
from inducedgait.io.opensim import (
    plates_from_mot,
    read_mot,
    read_sto,
    read_trc,
    read_trc_trial,
)

from .test_io_c3d import ANALOG_PER_FRAME, LABELS, N_FRAMES, RATE, body, ground_reaction

TRC_HEADER = (
    "PathFileType\t4\t(X/Y/Z)\t{name}\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame"
    "\tOrigNumFrames\n"
    "{rate}\t{rate}\t{n_frames}\t{n_markers}\t{units}\t{rate}\t1\t{n_frames}\n"
)


def trc_text(
    labels: tuple[str, ...],
    positions: np.ndarray,
    time: np.ndarray,
    *,
    units: str = "mm",
    rate: float = RATE,
    n_frames: int | None = None,
    n_markers: int | None = None,
) -> str:
    """A TRC file's text; positions (n_frames, n_markers, 3) already in `units`."""
    lines = [
        TRC_HEADER.format(
            name="walk.trc",
            rate=f"{rate:.2f}",
            n_frames=len(time) if n_frames is None else n_frames,
            n_markers=len(labels) if n_markers is None else n_markers,
            units=units,
        ),
        "Frame#\tTime\t" + "\t\t\t".join(labels) + "\t\t\t\n",
        "\t\t" + "\t".join(f"{c}{i + 1}" for i in range(len(labels)) for c in "XYZ") + "\t\n",
        "\n",
    ]
    for i, (t, row) in enumerate(zip(time, positions, strict=True)):
        cells = ["" if not np.isfinite(v) else f"{v:.5f}" for v in row.ravel()]
        lines.append(f"{i + 1}\t{t:.3f}\t" + "\t".join(cells) + "\t\n")
    return "".join(lines)


def mot_text(columns: dict[str, np.ndarray], *, n_rows: int | None = None) -> str:
    labels = list(columns)
    n = len(next(iter(columns.values())))
    head = (
        f"walk_grf.mot\nversion=1\nnRows={n if n_rows is None else n_rows}\n"
        f"nColumns={len(labels)}\ninDegrees=yes\nendheader\n"
    )
    rows = np.column_stack([columns[label] for label in labels])
    return (
        head
        + "\t".join(labels)
        + "\n"
        + "".join("\t".join(f"{v:.8g}" for v in row) + "\n" for row in rows)
    )


def write_walk(folder: Path, *, gaps: bool = True) -> tuple[Path, Path, np.ndarray]:
    """The walker as walk.trc (mm, OpenSim frame) and walk_grf.mot (1000 Hz, r_/l_ sets)."""
    time = np.arange(N_FRAMES) / RATE
    markers = body(time)
    positions = np.stack([markers[label] for label in LABELS], axis=1) * 1000
    if gaps:
        positions[40:44, LABELS.index("RKNE")] = np.nan  # empty fields
    trc = folder / "walk.trc"
    trc.write_text(trc_text(LABELS, positions, time))
    analog = np.arange(N_FRAMES * ANALOG_PER_FRAME) / (RATE * ANALOG_PER_FRAME)
    columns = {"time": analog}
    for side, prefix in (("right", "r_"), ("left", "l_")):
        force, cop = ground_reaction(side, analog)
        for i, axis in enumerate("xyz"):
            columns[f"{prefix}ground_force_v{axis}"] = force[:, i]
        for i, axis in enumerate("xyz"):
            columns[f"{prefix}ground_force_p{axis}"] = np.nan_to_num(cop[:, i])
    for side in "rl":
        for axis in "xyz":
            columns[f"{side}_ground_torque_{axis}"] = np.zeros_like(analog)
    mot = folder / "walk_grf.mot"
    mot.write_text(mot_text(columns))
    return trc, mot, time


# --- read_trc ---------------------------------------------------------------------------------


def small_trc(folder: Path, **options) -> Path:
    time = np.arange(5) / 100.0
    positions = np.tile([[100.0, 80.0, 50.0], [250.0, 30.0, 50.0]], (5, 1, 1))
    path = folder / "small.trc"
    text = options.pop("text", None)
    path.write_text(text or trc_text(("RANK", "RTOE"), positions, time, **options))
    return path


@pytest.mark.parametrize(("units", "scale"), [("mm", 1e-3), ("cm", 1e-2), ("m", 1.0)])
def test_read_trc_converts_units(tmp_path, units, scale):
    markers = read_trc(small_trc(tmp_path, units=units))
    assert markers.labels == ("RANK", "RTOE")
    assert_allclose(markers.positions[3, 1], np.array([250.0, 30.0, 50.0]) * scale)
    assert_allclose(markers.time, np.arange(5) / 100.0)


def test_read_trc_rebuilds_rounded_times_and_says_so(tmp_path):
    time = np.arange(7) / 60.0  # written with 3 decimals: 0.017, 0.033, …
    path = tmp_path / "walk.trc"
    path.write_text(trc_text(("RANK",), np.ones((7, 1, 3)), time, rate=60.0))
    markers = read_trc(path)
    assert_allclose(markers.time, time, atol=1e-12)
    assert markers.notes == (
        "markers in mm (TRC Units): converted to m",
        "frame times rebuilt as t0 + i / DataRate (60 Hz); the file's Time column is rounded "
        "(by up to 0.33 ms)",
    )


def test_empty_fields_are_missing_samples(tmp_path):
    positions = np.ones((4, 2, 3))
    positions[2, 1] = np.nan
    path = tmp_path / "walk.trc"
    path.write_text(trc_text(("A", "B"), positions, np.arange(4) / 100.0))
    markers = read_trc(path)
    assert np.isnan(markers.positions[2, 1]).all()
    assert np.isfinite(markers.positions[[0, 1, 3]]).all()


def trc_error(tmp_path: Path, **options) -> str:
    with pytest.raises(InputError) as caught:
        read_trc(small_trc(tmp_path, **options))
    message = str(caught.value)
    assert "\n" not in message
    assert message.startswith(str(tmp_path / "small.trc") + ": ")
    return message.split(": ", 1)[1]


def test_trc_errors_each_in_one_line(tmp_path):
    good = small_trc(tmp_path).read_text()
    lines = good.splitlines(keepends=True)
    assert trc_error(tmp_path, text="Frame#\tTime\n" + good) == (
        "not a TRC file: line 1 must start with PathFileType"
    )
    assert trc_error(tmp_path, units="inch") == "TRC Units is 'inch'; known: mm, cm, m"
    no_rate = lines[1].replace("DataRate", "Rate", 1)
    assert trc_error(tmp_path, text="".join([lines[0], no_rate, *lines[2:]])) == (
        "TRC header (lines 2–3) lacks DataRate; it has Rate, CameraRate, NumFrames, NumMarkers, "
        "Units, OrigDataRate, OrigDataStartFrame, OrigNumFrames"
    )
    extra = lines[:6] + [lines[6].rstrip("\n") + "\t1.0\t2.0\n"] + lines[7:]
    assert trc_error(tmp_path, text="".join(extra)) == (
        "TRC line 7 has 11 fields: the 3 after the named markers' 8 are not whole x, y, z triplets"
    )
    word = lines[:7] + [lines[7].replace("250.00000", "abc", 1)] + lines[8:]
    assert trc_error(tmp_path, text="".join(word)).startswith("TRC line 8: not a number (")
    dropped = lines[:8] + [lines[8].replace("0.020", "0.030", 1)] + lines[9:]
    assert trc_error(tmp_path, text="".join(dropped)) == (  # its Frame# (from 1)
        "frame 3: TRC Time 0.03 s is not at DataRate 100 Hz (expected 0.02 s): a dropped frame?"
    )


# TRC as real systems write it (issue 18): the rows and names decide, the header is noted.


def _small_trc_lines(tmp_path: Path, **options) -> list[str]:
    return small_trc(tmp_path, **options).read_text().splitlines(keepends=True)


def _read_small(tmp_path: Path, lines: list[str]):
    path = tmp_path / "small.trc"
    path.write_text("".join(lines))
    return read_trc(path)


def test_header_counts_that_disagree_with_the_rows_are_noted_and_the_rows_read(tmp_path):
    good = read_trc(small_trc(tmp_path))
    for options, note in [
        ({"n_markers": 4}, "TRC header says NumMarkers 4, line 4 names 2 markers: the named"),
        ({"n_markers": 0}, "TRC header says NumMarkers 0, line 4 names 2 markers: the named"),
        ({"n_frames": 6}, "TRC header says NumFrames 6, the file has 5 data rows: the rows"),
        ({"n_frames": 3}, "TRC header says NumFrames 3, the file has 5 data rows: the rows"),
    ]:
        markers = read_trc(small_trc(tmp_path, **options))
        assert markers.labels == good.labels
        assert_array_equal(markers.positions, good.positions)
        assert_array_equal(markers.time, good.time)
        assert [n for n in markers.notes if n.startswith("TRC header")] == [
            note + (" ones are read" if "Markers" in note else " are read")
        ]


def test_unnamed_markers_after_the_named_ones_are_left_out_and_counted(tmp_path):
    # As Gait.trc of the BTK samples: 33 names, NumMarkers 66, rows with up to 72 more
    # triplets (the markers the capture software did not identify) and a trailing tab.
    lines = _small_trc_lines(tmp_path, n_markers=5)
    lines[6] = lines[6].rstrip("\n") + "1.0\t2.0\t3.0\t\t\t\t4.0\t5.0\t6.0\t\n"
    lines[8] = lines[8].rstrip("\n") + "\t\t\t7.0\t8.0\t9.0\n"
    markers = _read_small(tmp_path, lines)
    assert markers.labels == ("RANK", "RTOE")
    assert_array_equal(markers.positions, read_trc(small_trc(tmp_path)).positions)
    assert markers.notes[-2:] == (
        "TRC header says NumMarkers 5, line 4 names 2 markers: the named ones are read",
        "the rows hold up to 3 unnamed markers after the named ones (markers the capture "
        "software did not identify): not read",
    )


def test_a_name_left_empty_between_named_markers_keeps_the_columns_in_place(tmp_path):
    positions = np.stack([np.full((5, 3), 10.0), np.full((5, 3), 20.0), np.full((5, 3), 30.0)], 1)
    path = tmp_path / "gap.trc"
    path.write_text(trc_text(("A", "B", "C"), positions, np.arange(5) / 100.0).replace("B", " "))
    markers = read_trc(path)
    assert markers.labels == ("A", "C")
    assert_allclose(markers.positions[:, 1], 0.03)  # C's column, not B's
    assert "1 marker column triplet(s) without a name in line 4: not read" in markers.notes


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("inf", "it must be a whole number >= 0"),
        ("1e400", "it must be a whole number >= 0"),
        ("nan", "it must be a whole number >= 0"),
        ("-3", "it must be a whole number >= 0"),
        ("2.5", "it must be a whole number >= 0"),
        ("many", "not a number"),
    ],
)
@pytest.mark.parametrize("key", ["NumFrames", "NumMarkers", "DataRate"])
def test_header_numbers_that_are_not_counts_or_rates_are_clean_errors(
    tmp_path, key, value, message
):
    lines = _small_trc_lines(tmp_path)
    column = lines[1].split("\t").index(key)
    cells = lines[2].split("\t")
    cells[column] = value
    lines[2] = "\t".join(cells)
    path = tmp_path / "small.trc"
    path.write_text("".join(lines))
    if key == "DataRate":
        message = message.replace("a whole number >= 0", "a finite number > 0")
        if value == "2.5":
            # 2.5 Hz is a rate; the times at 100 Hz are then not at it.
            message = "is not at DataRate 2.5 Hz"
    with pytest.raises(InputError) as caught:
        read_trc(path)
    assert message in str(caught.value)
    assert "\n" not in str(caught.value)


def test_a_truncated_trc_is_a_clean_error(tmp_path):
    text = small_trc(tmp_path).read_text()
    for cut, message in [
        (text.index("NumFrames"), "TRC file ends after line 2; its header has 5 lines"),
        (len(text) - 20, "TRC file ends inside line 11 without a line end (5 rows, NumFrames"),
        (text.index("4\t0.030") + 3, "ends inside line 10 without a line end (4 rows, NumF"),
    ]:
        (tmp_path / "cut.trc").write_text(text[:cut])
        with pytest.raises(InputError, match=re.escape(message)):
            read_trc(tmp_path / "cut.trc")


def test_an_infinite_cell_and_a_file_without_names_are_clean_errors(tmp_path):
    lines = _small_trc_lines(tmp_path)
    lines[7] = lines[7].replace("250.00000", "1e400", 1)
    with pytest.raises(InputError, match="TRC line 8: not a finite number"):
        _read_small(tmp_path, lines)
    lines = _small_trc_lines(tmp_path, n_markers=0)
    lines[3] = "Frame#\tTime\t\t\n"
    with pytest.raises(
        InputError, match=r"line 4 names no markers \(NumMarkers 0\); its rows hold up"
    ):
        _read_small(tmp_path, lines)


BTK_TRC = Path(__file__).resolve().parents[2] / "shared" / "data" / "btk-samples" / "TRCSamples"


@pytest.mark.skipif(not BTK_TRC.is_dir(), reason=f"BTK samples not found at {BTK_TRC}")
def test_every_btk_trc_sample_reads_or_gives_one_clear_line():
    outcome = {}
    for path in sorted(BTK_TRC.rglob("*.trc")):
        try:
            markers = read_trc(path)
            outcome[path.name] = markers.positions.shape[1:2]
        except InputError as error:
            assert "\n" not in str(error)
            outcome[path.name] = str(error).split(": ", 1)[1].split(";")[0]
    # The three that real systems wrote with a header or rows the old reader refused.
    assert outcome["Gait.trc"] == (33,)
    assert outcome["SprintCalib.trc"] == (65,)
    assert outcome["UpperLimbStatic.trc"] == (34,)
    assert outcome["Truncated.trc"] == "TRC file ends after line 2"
    assert (
        outcome["10002-20130626160334-Unnamed.trc"] == "TRC line 4 names no markers (NumMarkers 0)"
    )
    assert len(outcome) == 12


# --- read_mot / read_sto ----------------------------------------------------------------------


def test_read_mot_parses_the_header(tmp_path):
    path = tmp_path / "ik.mot"
    path.write_text(mot_text({"time": np.array([0.0, 0.01]), "knee_angle_r": np.array([1.0, 2.0])}))
    frame = read_mot(path)
    assert frame.columns.tolist() == ["time", "knee_angle_r"]
    assert_array_equal(frame["knee_angle_r"], [1.0, 2.0])
    assert frame.attrs["header"] == {
        "name": "walk_grf.mot",
        "version": "1",
        "nRows": 2,
        "nColumns": 2,
        "inDegrees": True,
    }
    assert_array_equal(read_sto(path), frame)


def mot_error(tmp_path: Path, text: str) -> str:
    path = tmp_path / "bad.mot"
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        read_mot(path)
    message = str(caught.value)
    assert "\n" not in message and message.startswith(f"{path}: ")
    return message.split(": ", 1)[1]


def test_mot_errors_each_in_one_line(tmp_path):
    good = mot_text({"time": np.array([0.0, 0.01]), "fy": np.array([1.0, 2.0])})
    assert mot_error(tmp_path, good.replace("endheader\n", "")) == (
        "not an OpenSim storage: no endheader line"
    )
    assert mot_error(tmp_path, good.replace("nRows=2", "nRows=3")) == (
        "nRows=3 but the file has 2 rows"
    )
    assert mot_error(tmp_path, good.replace("nColumns=2", "nColumns=19")) == (
        "nColumns=19 but line 7 has 2 labels"
    )
    assert mot_error(tmp_path, good.replace("inDegrees=yes", "inDegrees=maybe")) == (
        "inDegrees=maybe; expected yes or no"
    )
    assert mot_error(tmp_path, good.replace("0.01\t2\n", "0.01\t2\t3\n")) == (
        "line 9 has 3 fields, the labels 2"
    )
    assert mot_error(tmp_path, good.replace("0.01\t2\n", "0.01\tx\n")).startswith(
        "line 9: not a number ("
    )
    assert mot_error(tmp_path, good.replace("time\tfy", "fy\tfy")) == "column label(s) repeated: fy"


# --- plates_from_mot --------------------------------------------------------------------------


@pytest.mark.parametrize("prefixes", [("", "1_"), ("r_", "l_"), ("R_", "ground_force_l_")])
def test_each_force_set_is_a_plate(prefixes):
    columns = {"time": [0.0, 0.001]}
    for i, prefix in enumerate(prefixes):
        head = prefix if prefix.endswith("ground_force_l_") else f"{prefix}ground_force_"
        for kind in "vp":
            for axis in "xyz":
                columns[f"{head}{kind}{axis}"] = [float(i), float(i)]
    plates = plates_from_mot(pd.DataFrame(columns))
    assert len(plates) == 2
    assert_array_equal(plates[1].force, [[1.0, 1.0, 1.0]] * 2)
    assert plates[1].corners is None


def test_a_plate_lacking_a_column_is_an_error():
    table = pd.DataFrame({"time": [0.0], "1_ground_force_vx": [1.0], "1_ground_force_vy": [1.0]})
    with pytest.raises(InputError) as caught:
        plates_from_mot(table, source="grf.mot")
    assert str(caught.value) == (
        "grf.mot: plate 1_ground_force lacks 1_ground_force_vz, 1_ground_force_px, "
        "1_ground_force_py, 1_ground_force_pz"
    )


def test_a_table_without_plates_is_an_error():
    with pytest.raises(InputError, match=r"grf\.mot: no force plate: no <prefix>ground_force_vx"):
        plates_from_mot(pd.DataFrame({"time": [0.0], "knee": [1.0]}), source="grf.mot")


# --- read_trc_trial ---------------------------------------------------------------------------


@pytest.mark.parametrize("side", ["right", "left"])
def test_trc_and_mot_give_the_walkers_truth(tmp_path, side):
    trc, mot, time = write_walk(tmp_path)
    trial = read_trc_trial(trc, forces=mot, side=side)
    markers = body(time)
    letter = side[0].upper()
    # Written with 5 decimals in mm: 5e-9 m.
    assert_allclose(trial.points["mtp"], markers[letter + "TOE"][:, :2], atol=1e-8)
    assert_allclose(trial.points["hip"], markers[letter + "HJC"][:, :2], atol=1e-8)
    force, cop = ground_reaction(side, time)
    clear = np.abs(force[:, 1] - 20.0) > 1.0  # see test_io_c3d: averaging moves F by < 0.2 N
    assert_array_equal(trial.contact[clear], (force[:, 1] > 20.0)[clear])
    on = trial.contact.copy()
    edges = on & np.isin(np.arange(N_FRAMES), [0, N_FRAMES - 1])
    on[[0, -1]] = False
    # As in test_io_c3d: ≤ 0.2 N from the frame average, 8 significant digits in the file.
    assert_allclose(trial.grf[on], force[on][:, :2], atol=0.5)
    assert_allclose(trial.cop[on], cop[on][:, :2], atol=1e-3)
    # The first and last frame average half a window, off-centre by h/4 = 2.5 ms: a bias of
    # 2.5 ms · max|F'| ≈ 3.1 N for this stance (|F_x'| ≤ 120 · 2π / 0.6 s).
    assert_allclose(trial.grf[edges], force[edges][:, :2], atol=4.0)
    assert "progression along +x of the lab, vertical +y: the lab is already x forward, y up" in (
        trial.notes
    )
    assert any(
        n.startswith("force plates from walk_grf.mot: r_ground_force, l_ground_force")
        for n in trial.notes
    )


def test_the_trc_gap_is_filled(tmp_path):
    trc, mot, time = write_walk(tmp_path)
    trial = read_trc_trial(trc, forces=mot)
    # Frames 40–43 of the knee (= hip/ankle midpoint, smooth in stance): spline error < 1 mm.
    assert_allclose(trial.points["knee"][40:44], body(time)["RKNE"][40:44, :2], atol=1e-3)
    assert any("RKNE frames 41–44" in n for n in trial.notes)  # the TRC's Frame# from 1


def test_trc_is_a_trial_reader(tmp_path):
    trc, _, time = write_walk(tmp_path, gaps=False)
    assert READERS[".trc"].read is read_trc_trial
    trial = read_trial(trc)
    assert trial.grf is None
    assert_allclose(trial.points["shoulder"], body(time)["RSHO"][:, :2], atol=1e-8)


def test_trc_without_the_mapped_markers_lists_its_labels(tmp_path):
    path = small_trc(tmp_path)
    with pytest.raises(InputError) as caught:
        read_trc_trial(path)
    message = str(caught.value)
    assert message.startswith(
        f"{path}: no marker for right knee (RKJC, RFEO, RKNE/RLE + RKNM/RME, "
    )
    assert "the file's labels: RANK, RTOE; those that look like leg and pelvis markers: " in message


# --- the measured walk of ../shared ------------------------------------------------------------

SHARED_MAP = {
    side: {
        # The walk has no ankle or knee markers: stand-ins; only mtp, hip, shoulder, GRF and CoP
        # are compared below.
        "mtp": f"{s}.Toe.Lat",
        "ankle": {"mean": [f"{s}.Heel", f"{s}.Midfoot.Lat"]},
        "knee": f"{s}.Shank.Upper",
        "shoulder": f"{s}.Acromium",
        "heel": f"{s}.Heel",
        "toe": f"{s}.Toe.Tip",
    }
    for side, s in (("right", "R"), ("left", "L"))
}


@pytest.mark.parametrize("side", ["right", "left"])
def test_the_shared_walk_matches_its_csv_files(shared_data, side):
    raw = shared_data / "raw"
    trial = read_trc_trial(
        raw / "subject01_walk.trc",
        forces=raw / "subject01_walk_grf.mot",
        side=side,
        marker_map=SHARED_MAP,
    )
    plates = pd.read_csv(shared_data / f"{side}.csv")
    markers = pd.read_csv(shared_data / f"{side}_markers.csv")
    assert_allclose(trial.time, plates["time"], atol=5e-7)  # the CSV has 6 decimals
    # Same averaging, same 20 N threshold: the CSV's rounding (3 decimals of N) is all that is
    # left; measured 0.0005 N.
    assert_allclose(trial.grf, plates[["grf_x", "grf_y"]], atol=6e-4)
    assert_array_equal(np.isnan(trial.cop[:, 0]), plates["cop_x"].isna())
    on = trial.contact
    # 6 decimals of m in the CSV; measured 4.9e-7 m, the plate surface moved from −7.5 mm to 0.
    assert_allclose(trial.cop[on], plates[["cop_x", "cop_y"]][on], atol=6e-7)
    for point in ("mtp", "hip", "shoulder"):
        # The Harrington hip and the raw markers of *_markers.csv, to its 6 decimals.
        assert_allclose(trial.points[point], markers[[f"{point}_x", f"{point}_y"]], atol=6e-7)
    assert any(
        n.startswith("treadmill: the pelvis moves 0.01 m/s, the feet move backwards at 1.1")
        for n in trial.notes
    )
    assert (
        "ground at y = 0: the plate surface is at -0.0075 m in the lab, +0.0075 m added to every y"
        in trial.notes
    )
    mine, other = (
        ("ground_force", "1_ground_force")
        if side == "right"
        else ("1_ground_force", "ground_force")
    )
    assignment = next(n for n in trial.notes if n.startswith("force plates to feet: "))
    pairs = [part.split(" foot in frames")[0] for part in assignment[22:].split("; ")]
    assert f"{mine} → {side}" in pairs
    assert f"{other} → {side}" not in pairs
