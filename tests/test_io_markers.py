"""Tests of marker maps, the Harrington hip and the lab → trial assembly (``io.markers``).

Expected values: Harrington's regression worked by hand for a level pelvis facing forward, and
its invariance under rigid motions (it is defined in the pelvis's own frame); labels and
messages written by hand; small synthetic labs built here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal
from scipy.spatial.transform import Rotation

from inducedgait.errors import InputError
from inducedgait.io.markers import (
    LabMarkers,
    harrington_hip,
    lab_trial,
    read_marker_map,
    resolve_marker_map,
    select_points,
)
from inducedgait.io.plates import Plate

# --- Harrington --------------------------------------------------------------------------------

WIDTH, DEPTH = 0.25, 0.18  # m, ASIS to ASIS, ASIS midpoint to sacrum


def pelvis(n: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A level pelvis facing +x with z to the right, ASIS midpoint at (0, 1, 0)."""
    middle = np.tile([0.0, 1.0, 0.0], (n, 1))
    return (
        middle + [0.0, 0.0, WIDTH / 2],
        middle - [0.0, 0.0, WIDTH / 2],
        middle - [DEPTH, 0.0, 0.0],
    )


def test_harrington_by_hand():
    rasi, lasi, sacrum = pelvis()
    forward = -(0.24 * DEPTH + 0.0099)
    up = 1.0 - (0.30 * WIDTH + 0.0109)
    lateral = 0.33 * WIDTH + 0.0073
    assert_allclose(harrington_hip(rasi, lasi, sacrum, side="right"), [[forward, up, lateral]])
    assert_allclose(harrington_hip(rasi, lasi, sacrum, side="left"), [[forward, up, -lateral]])


def test_the_sacrum_height_does_not_change_the_depth():
    # PD is measured along the pelvis's forward axis: a sacrum 3 cm higher tilts the frame but
    # keeps the depth the distance in the plane of the markers.
    rasi, lasi, sacrum = pelvis()
    tilted = harrington_hip(rasi, lasi, sacrum + [0.0, 0.03, 0.0], side="right")
    depth = np.hypot(DEPTH, 0.03)
    assert np.linalg.norm(tilted - [[0.0, 1.0, 0.0]]) == pytest.approx(
        np.linalg.norm([0.24 * depth + 0.0099, 0.30 * WIDTH + 0.0109, 0.33 * WIDTH + 0.0073])
    )


@given(
    st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda q: np.linalg.norm(q) > 0.1),
    st.lists(st.floats(-5, 5), min_size=3, max_size=3),
)
def test_harrington_moves_with_the_pelvis(quaternion, shift):
    rotation = Rotation.from_quat(quaternion).as_matrix()
    rasi, lasi, sacrum = pelvis()
    hip = harrington_hip(rasi, lasi, sacrum, side="right")
    moved = [p @ rotation.T + shift for p in (rasi, lasi, sacrum)]
    assert_allclose(harrington_hip(*moved, side="right"), hip @ rotation.T + shift, atol=1e-12)


# --- marker maps ---------------------------------------------------------------------------------


def test_user_entries_replace_built_in_ones():
    points, pelvis_labels = resolve_marker_map(
        {
            "right": {
                "mtp": "R_TOE",
                "ankle": ["RLMAL", "RANK"],
                "knee": {"mean": ["RKNE", "RKNM"]},
            },
            "pelvis": {"sacrum": "V.Sacral"},
        },
        "right",
    )
    assert points["mtp"] == ("R_TOE",)
    assert points["ankle"] == ("RLMAL", "RANK")
    assert points["knee"] == (("RKNE", "RKNM"),)
    assert points["shoulder"][0].text == "RSHO/R.Shoulder"  # built in: by landmark
    assert pelvis_labels["sacrum"] == ("V.Sacral",)


def test_read_marker_map(tmp_path):
    path = tmp_path / "map.toml"
    path.write_text('[left]\nmtp = "L_TOE"\nknee = { mean = ["LKNE", "LKNM"] }\n')
    assert read_marker_map(path) == {"left": {"mtp": "L_TOE", "knee": {"mean": ["LKNE", "LKNM"]}}}
    points, _ = resolve_marker_map(path, "left")
    assert points["knee"] == (("LKNE", "LKNM"),)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('[middle]\nmtp = "X"\n', "key middle: unknown table; a marker map has [right], [left]"),
        ('[right]\ntoes = "X"\n', "key right.toes: unknown point; known: mtp, ankle, knee, hip"),
        ("[right]\nmtp = 3\n", "key right.mtp: must be a label, a list of labels or"),
        ('[right]\nmtp = { median = ["A"] }\n', "key right.mtp: must be a label, a list of"),
        ("[right\nmtp = 1\n", "not valid TOML: "),
    ],
)
def test_bad_marker_maps_name_the_key(tmp_path, text, message):
    path = tmp_path / "map.toml"
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        read_marker_map(path)
    assert str(caught.value).startswith(f"{path}: {message}")
    assert "\n" not in str(caught.value)


def test_a_missing_marker_map_file(tmp_path):
    with pytest.raises(InputError, match=r"map\.toml: no such file$"):
        resolve_marker_map(tmp_path / "map.toml", "right")


def test_a_bad_side():
    with pytest.raises(InputError, match="side must be 'right' or 'left', got 'middle'"):
        resolve_marker_map(None, "middle")


# --- lab_trial -----------------------------------------------------------------------------------

RATE = 100.0
LEG = {
    "RTOE": [0.0, -0.25, 0.03],
    "RANK": [0.0, -0.1, 0.08],
    "RKNE": [0.0, -0.12, 0.5],
    "RHJC": [0.0, -0.1, 0.93],
    "RSHO": [0.0, -0.12, 1.5],
}


def standing(labels: tuple[str, ...] = tuple(LEG), n: int = 8) -> LabMarkers:
    """A right leg standing still in a z-up lab, facing −y (lab coordinates, m)."""
    positions = np.tile(np.array(list(LEG.values())), (n, 1, 1))
    return LabMarkers(np.arange(n) / RATE, labels, positions, "stand.c3d")


def test_labels_match_ignoring_case_and_a_subject_prefix():
    labels = tuple(f"Pat:{label.lower()}" for label in LEG)
    trial = lab_trial(standing(labels))
    assert_allclose(trial.points["knee"][0], [0.12, 0.5])
    assert trial.notes[0] == (
        "right leg from the lab's joint centres (hip ← Pat:rhjc) and markers (mtp ← Pat:rtoe, "
        "ankle ← Pat:rank, knee ← Pat:rkne, shoulder ← Pat:rsho); --joint-centres markers for "
        "the markers alone"
    )


def test_a_label_without_a_valid_sample_counts_as_absent():
    # RHJC is in the file but never seen: the next candidate, Plug-in Gait's RFEP, is used.
    markers = standing()
    positions = np.concatenate([markers.positions, markers.positions[:, 3:4] + 0.01], axis=1)
    positions[:, 3] = np.nan
    trial = lab_trial(LabMarkers(markers.time, (*LEG, "RFEP"), positions, "stand.c3d"))
    assert_allclose(trial.points["hip"][0], [0.09, 0.94])  # lab y + 0.01 is 0.01 behind
    assert "hip ← RFEP" in trial.notes[0]
    assert "in the file but without a valid sample, taken as absent: RHJC" in trial.notes


def test_an_empty_label_and_no_other_is_named_in_the_error():
    markers = standing()
    positions = markers.positions.copy()
    positions[:, 4] = 0.0  # RSHO written as zeros throughout
    with pytest.raises(InputError) as caught:
        lab_trial(LabMarkers(markers.time, markers.labels, positions, "stand.c3d"))
    message = str(caught.value)
    assert message.startswith("stand.c3d: no marker for right shoulder (RSHO/R.Shoulder); ")
    assert "; in the file but without a valid sample: RSHO; the file's labels: " in message


def test_joint_centres_markers_passes_over_the_labs_centres():
    # RHJC is a lab's joint centre: with the markers alone the hip needs the pelvis markers.
    with pytest.raises(InputError) as caught:
        lab_trial(standing(), joint_centres="markers")
    assert str(caught.value).startswith(
        "stand.c3d: no marker for right hip (for Harrington et al. 2007 RASI, LASI and SACR or "
    )


def test_one_frame_is_a_clean_error():
    with pytest.raises(InputError) as caught:
        lab_trial(standing(n=1))
    assert str(caught.value) == (
        "stand.c3d: 1 frame of markers: a trial needs at least 2 (a one-frame static trial "
        "cannot be analysed; 'inducedgait inspect' lists it)"
    )


def test_a_given_progression_is_used_and_noted():
    trial = lab_trial(standing(), progression="+y")
    assert_allclose(trial.points["mtp"][0], [-0.25, 0.03])  # now facing +y: the toe is behind
    assert "progression axis +y given" in trial.notes


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (
            {"start": 0.05, "end": 0.02},
            "stand.c3d: --start 0.05 s is after --end 0.02 s: the interval would hold no frame "
            "(the trial runs 0 … 0.07 s)",
        ),
        ({"start": 1.0}, "stand.c3d: no frame from 1 s; the trial spans 0–0.07 s"),
        ({"start": "0.1"}, "stand.c3d: start must be a time in s, got '0.1'"),
        ({"max_gap": 2.5}, "max_gap must be a whole number of frames >= 0, got 2.5"),
        ({"contact_threshold": -1.0}, "contact threshold must be >= 0 N, got -1.0"),
        ({"progression": "z"}, "axis must be one of +x, -x, +y, -y, +z, -z, got 'z'"),
        ({"progression": "-z"}, "progression -z and vertical +z are the same axis"),
    ],
)
def test_bad_options(options, message):
    with pytest.raises(InputError) as caught:
        lab_trial(standing(), **options)
    assert str(caught.value) == message


def test_trimming_keeps_the_files_frame_numbers_in_messages():
    markers = standing(n=30)
    positions = markers.positions.copy()
    positions[12:26, 1] = np.nan  # RANK missing in frames 12–25
    markers = LabMarkers(markers.time, markers.labels, positions, markers.source)
    with pytest.raises(InputError) as caught:
        lab_trial(markers, start=0.05)
    assert str(caught.value).startswith("stand.c3d: frame 12: needed markers are missing")
    assert "RANK a gap of 14 frames, frames 12–25 (0.12–0.25 s)" in str(caught.value)


def test_a_missing_hip_says_what_harrington_needs():
    # RTHI is a thigh wand, no hip: the message names what would do, the file's labels, those
    # that look like leg markers and a marker map with the hip to fill in.
    labels = tuple(label if label != "RHJC" else "RTHI" for label in LEG)
    with pytest.raises(InputError) as caught:
        lab_trial(standing(labels))
    assert str(caught.value) == (
        "stand.c3d: no marker for right hip (RHJC, RFEP, RHIP, or for Harrington et al. 2007 "
        "RASI, LASI and SACR or RPSI + LPSI, or RGT); the file's labels: RTOE, RANK, RKNE, "
        "RTHI, RSHO; those that look like leg and pelvis markers: RTOE, RANK, RKNE, RTHI; name "
        'the points in a --marker-map file (TOML, a table a line): right = { mtp = "RTOE", '
        'ankle = "RANK", knee = "RKNE", hip = "?", shoulder = "RSHO" } '
        "('inducedgait inspect FILE' shows what was found)"
    )


def test_the_marker_map_in_the_message_reads_back_and_fills_the_leg(tmp_path):
    # The snippet of the message, with its "?" filled in, is a marker map that works.
    labels = tuple(label if label != "RHJC" else "R_HIP_CENTRE_X" for label in LEG)
    with pytest.raises(InputError) as caught:
        lab_trial(standing(labels))
    line = str(caught.value).split("a table a line): ")[1].split(" ('inducedgait")[0]
    path = tmp_path / "map.toml"
    path.write_text("\n".join(line.split(" / ")).replace('"?"', '"R_HIP_CENTRE_X"'))
    trial = lab_trial(standing(labels), marker_map=path)
    assert_allclose(trial.points["hip"][0], [0.1, 0.93])


def plate_under_the_foot(force_lab: list[float], corners: np.ndarray | None = None) -> Plate:
    n = 80  # 10 samples per frame
    time = np.arange(n) / (10 * RATE)
    cop = np.tile([0.0, -0.18, 0.0], (n, 1))  # between ankle and toe, lab
    return Plate("plate 1", time, np.tile(force_lab, (n, 1)), cop, corners)


def test_a_plate_is_turned_into_the_sagittal_frame_and_noted():
    trial = lab_trial(standing(), [plate_under_the_foot([0.0, 30.0, -700.0])])
    # On the plate, 700 N down and 30 N along +y (backwards): on the foot 700 N up, 30 N forward.
    assert_allclose(trial.grf, np.tile([30.0, 700.0], (8, 1)), atol=1e-9)
    assert_allclose(trial.cop, np.tile([0.18, 0.0], (8, 1)), atol=1e-12)
    assert_array_equal(trial.contact, True)
    assert (
        "plate 1: the file gives the force on the plate (downwards); its negative, the force on "
        "the foot, is used"
    ) in trial.notes
    assert (
        "no left foot markers: a plate under both feet cannot be told from one under the right foot"
        in trial.notes
    )


def test_a_plate_pushing_sideways_means_the_frames_disagree():
    with pytest.raises(InputError) as caught:
        lab_trial(standing(), [plate_under_the_foot([700.0, 0.0, 20.0])])
    assert str(caught.value) == (
        "stand.c3d: plate 1: its force is mostly along lab x, but the markers' vertical is lab "
        "z: plate and marker frames disagree"
    )


def test_a_cop_outside_its_plate_is_an_error():
    corners = np.array([[1.0, 1.0, 0.0], [1.5, 1.0, 0.0], [1.5, 1.5, 0.0], [1.0, 1.5, 0.0]])
    with pytest.raises(InputError) as caught:
        lab_trial(standing(), [plate_under_the_foot([0.0, 0.0, -700.0], corners)])
    assert str(caught.value) == (
        "stand.c3d: plate 1: the centre of pressure lies outside the plate in 100 % of its "
        "loaded frames (calibration, ORIGIN, CORNERS or moment units wrong?)"
    )


def test_the_plate_surface_becomes_the_ground():
    corners = np.array([[0.3, 0.2, 0.01], [-0.3, 0.2, 0.01], [-0.3, -0.4, 0.01], [0.3, -0.4, 0.01]])
    plate = plate_under_the_foot([0.0, 0.0, -700.0], corners)
    plate = Plate(plate.name, plate.time, plate.force, plate.cop + [0.0, 0.0, 0.01], corners)
    trial = lab_trial(standing(), [plate])
    assert_allclose(trial.points["ankle"][0], [0.1, 0.07])
    assert_allclose(trial.cop[0], [0.18, 0.0], atol=1e-12)
    assert (
        "ground at y = 0: the plate surface is at +0.0100 m in the lab, -0.0100 m added to every y"
        in trial.notes
    )


def test_the_arguments_are_not_modified():
    markers = standing()
    before = markers.positions.copy()
    lab_trial(markers)
    assert_array_equal(markers.positions, before)


def test_a_lower_body_marker_set_puts_the_shoulder_on_the_pelvis_vertical_axis():
    from numpy.testing import assert_allclose

    from inducedgait.io.markers import LabMarkers, lab_trial

    n = 20
    time = np.arange(n) / 100.0
    walk = np.column_stack([1.2 * time, np.zeros(n), np.zeros(n)])  # lab x forward, z up
    # Pelvis tilted forward by 10° about the lab's right axis (-y here): up is tilted too.
    tilt = np.radians(10.0)
    forward = np.array([np.cos(tilt), 0.0, -np.sin(tilt)])
    up = np.array([np.sin(tilt), 0.0, np.cos(tilt)])
    hip = walk + [0.0, -0.08, 0.92]
    centre = walk + [0.0, 0.0, 0.95]
    markers = {
        "RASI": centre + 0.07 * forward + [0.0, -0.12, 0.0],
        "LASI": centre + 0.07 * forward + [0.0, 0.12, 0.0],
        "SACR": centre - 0.10 * forward,
        "RHJC": hip,
        "RKNE": hip + [0.0, 0.0, -0.45],
        "RANK": hip + [0.0, 0.0, -0.88],
        "RTOE": hip + [0.15, 0.0, -0.95],
    }
    labels = tuple(markers)
    positions = np.stack([markers[label] for label in labels], axis=1)
    trial = lab_trial(
        LabMarkers(time, labels, positions, source="lower.c3d"),
        side="right",
        marker_map=None,
        max_gap=10,
        contact_threshold=20.0,
        progression="+x",
        start=None,
        end=None,
    )
    # Winter: HAT 0.288 of body height, thigh + shank 0.491 of it (here 0.45 + 0.43 m).
    length = 0.288 / 0.491 * 0.88
    shoulder = hip[:, [0, 2]] + length * up[[0, 2]]
    assert_allclose(trial.points["shoulder"], shoulder, atol=1e-9)
    assert any("no shoulder marker" in note for note in trial.notes)


# --- marker sets by landmark ---------------------------------------------------------------------


def leg_lab(labels: dict[str, list[float]], n: int = 8, descriptions: tuple[str, ...] = ()):
    """Markers standing still at the given lab positions (z up, facing −y)."""
    positions = np.tile(np.array(list(labels.values()), dtype=float), (n, 1, 1))
    names = tuple(label.split("#")[0] for label in labels)
    return LabMarkers(np.arange(n) / RATE, names, positions, "set.c3d", descriptions=descriptions)


def test_cast_malleoli_and_epicondyles_give_midpoints():
    # CAST names: lateral and medial malleoli and epicondyles, 1st and 5th metatarsal heads.
    markers = leg_lab(
        {
            "RLM": [0.03, -0.10, 0.08],
            "RMM": [-0.05, -0.11, 0.09],
            "RLE": [0.05, -0.12, 0.50],
            "RME": [-0.05, -0.14, 0.50],
            "RFM": [-0.03, -0.24, 0.03],
            "RVM": [0.05, -0.22, 0.03],
            "RHJC": [0.0, -0.10, 0.93],
            "RSHO": [0.0, -0.12, 1.50],
        }
    )
    selection = select_points(markers, side="right")
    assert selection.chosen["ankle"] == ("RLM", "RMM")
    assert selection.chosen["knee"] == ("RLE", "RME")
    assert selection.chosen["mtp"] == ("RFM", "RVM")
    trial = lab_trial(markers)
    assert_allclose(trial.points["ankle"][0], [0.105, 0.085])  # lab −y forward, z up
    assert_allclose(trial.points["knee"][0], [0.13, 0.5])
    assert_allclose(trial.points["mtp"][0], [0.23, 0.03])


def test_helen_hayes_written_centres_come_before_the_markers_and_harrington():
    markers = leg_lab(
        {
            "r asis": [0.12, 0.05, 0.95],
            "l asis": [-0.12, 0.05, 0.95],
            "sacrum": [0.0, 0.20, 1.0],
            "r mall": [0.0, -0.1, 0.08],
            "r met": [0.0, -0.25, 0.03],
            "r knee": [0.0, -0.12, 0.5],
            "r hip": [0.08, -0.1, 0.9],
            "r should": [0.0, -0.12, 1.5],
        }
    )
    selection = select_points(markers, side="right")
    assert selection.chosen == {
        "mtp": "r met",
        "ankle": "r mall",
        "knee": "r knee",
        "hip": "r hip",
        "shoulder": "r should",
    }
    assert selection.centres == {"hip"}
    assert select_points(markers, side="right", joint_centres="markers").chosen["hip"] == (
        "harrington"
    )


def test_a_duplicate_label_takes_the_one_with_more_valid_samples_and_says_so():
    markers = standing()
    positions = np.concatenate([markers.positions, markers.positions[:, 1:2] + 0.02], axis=1)
    positions[:5, 1] = np.nan  # the first RANK seen in 3 of 8 frames, the second in all
    labels = (*LEG, "RANK")
    selection = select_points(LabMarkers(markers.time, labels, positions, "x.c3d"), side="right")
    assert selection.chosen["ankle"] == "RANK (#2)"
    assert selection.notes == (
        "right lateral malleolus: 2 points fit; RANK (#2), with the most valid samples (100 %), "
        "taken over RANK (#1) 38 %",
    )
    trial = lab_trial(LabMarkers(markers.time, labels, positions, "x.c3d"))
    assert_allclose(trial.points["ankle"][0], [0.08, 0.10])


def test_descriptions_tell_duplicated_short_labels_apart():
    # VSAC-era files: RKNE twice, their POINT:DESCRIPTIONS R.Knee and R.Knee.Medial.
    leg = dict(LEG)
    leg["RKNE#2"] = [0.0, -0.16, 0.5]
    descriptions = ("", "", "R.Knee", "", "", "R.Knee.Medial")
    markers = leg_lab(leg, descriptions=descriptions)
    selection = select_points(markers, side="right")
    assert selection.chosen["knee"] == ("RKNE (R.Knee)", "RKNE (R.Knee.Medial)")
    assert_allclose(lab_trial(markers).points["knee"][0], [0.14, 0.5])


def test_the_lower_body_snippet_asks_for_the_pelvis():
    markers = leg_lab({"RTOE": [0, -0.25, 0.03], "RANK": [0, -0.1, 0.08], "RASI": [0.1, 0, 1]})
    selection = select_points(markers, side="right")
    assert selection.snippet == (
        '[right]\nmtp = "RTOE"\nankle = "RANK"\nknee = "?"\nhip = "harrington"\n'
        'shoulder = "?"\n[pelvis]\nrasi = "RASI"\nlasi = "?"\nsacrum = "?"'
    )
    assert selection.lower_limb == ("RTOE", "RANK", "RASI")


# --- real files of other labs, read by ezc3d directly ------------------------------------------

BTK = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "btk-samples"
PIG_WALK = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "pig-flatfoot"


def ezc3d_markers(path: Path) -> LabMarkers:
    """A C3D file's points as ezc3d reads them (not through the package's reader)."""
    ezc3d = pytest.importorskip("ezc3d")
    if not path.is_file():
        pytest.skip(f"shared data not found at {path}")
    c3d = ezc3d.c3d(str(path))
    point = c3d["parameters"]["POINT"]
    points = np.asarray(c3d["data"]["points"], dtype=float)
    n = points.shape[1]
    labels = tuple(str(x).strip() for x in point["LABELS"]["value"])[:n]
    descriptions = tuple(str(x).strip() for x in point.get("DESCRIPTIONS", {}).get("value", []))
    unit = (list(point.get("UNITS", {}).get("value", [])) or ["mm"])[0].strip()
    scale = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}.get(unit, 1e-3)
    positions = np.ascontiguousarray(np.moveaxis(points[:3], (0, 1, 2), (2, 1, 0)) * scale)
    rate = float(c3d["header"]["points"]["frame_rate"])
    time = np.arange(positions.shape[0]) / rate
    return LabMarkers(time, labels, positions, str(path), descriptions=descriptions[:n])


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        # VSAC: 4-letter labels, duplicated, told apart by their descriptions.
        (
            "others/Gait.c3d",
            {"knee": ("RKNE (R.Knee)", "RKNE (R.Knee.Medial)"), "hip": "harrington"},
        ),
        # ... its R.Ankle.Medial written but never seen: the lateral malleolus alone.
        ("c3d.org/sample10/type-2a.c3d", {"ankle": "RANK (R.Ankle)", "hip": "harrington"}),
        # Helen Hayes in lower case with spaces, and its written centres beside the markers.
        ("c3d.org/sample28/dynamic.C3D", {"hip": "r hip", "knee": "r knee", "mtp": "r met (#2)"}),
        ("c3d.org/sample28/type1.C3D", {"hip": "RHIP", "ankle": "RANK", "mtp": "RMET"}),
        # Subject prefixes on Plug-in Gait labels.
        ("c3d.org/sample04/sub_labels.c3d", {"knee": "Matt:RFEO", "hip": "Matt:RFEP"}),
        # A CAST-style set with French names.
        ("others/Res16bits.c3d", {"ankle": ("RML", "RMM"), "knee": ("RCL", "RCM")}),
        # One- and two-letter labels named by their descriptions (Sacrum, Right knee, …);
        # the "great toe" for the mtp, no metatarsal marker being there.
        ("c3d.org/sample10/TYPE-2.C3D", {"knee": "RK", "ankle": "RA", "mtp": "RD"}),
        # Motion Analysis names.
        ("others/ADemo1_rewrite_c3d_pc_float.c3d", {"knee": "R.Knee", "hip": "R.Hip"}),
    ],
)
def test_other_labs_marker_sets_fill_both_legs(name, expected):
    markers = ezc3d_markers(BTK / name)
    for side in ("right", "left"):
        selection = select_points(markers, side=side)
        assert selection.missing == ()
    right = select_points(markers, side="right")
    assert {point: right.chosen[point] for point in expected} == expected


def test_plug_in_gait_centres_removed_are_estimated_near_the_labs():
    # Plug-in Gait's own centres (RFEP hip, RFEO knee, RTIO ankle) against the points built from
    # its markers with every written centre removed: the Harrington hip, the lateral epicondyle
    # and malleolus markers. Measured on the five Plug-in Gait walks and statics of ../shared
    # (both sides, sagittal plane, mean over frames): hip 15–31 mm (Harrington's regression vs
    # Plug-in Gait's Davis regression, which disagree by 2–3 cm in the literature, mostly in
    # height), knee 6–21 mm, ankle 3–27 mm (the markers lie half a joint width lateral of the
    # centres; their sagittal share depends on the segment's rotation). A wrong marker (the
    # ASIS for the hip, the shank wand for the knee) lands 8–20 cm off.
    markers = ezc3d_markers(PIG_WALK / "walk.c3d")
    centre_words = ("hjc", "kjc", "ajc", "fep", "feo", "tio", "foo")
    kept = [i for i, label in enumerate(markers.labels) if label[1:].casefold() not in centre_words]
    removed = LabMarkers(
        markers.time, tuple(markers.labels[i] for i in kept), markers.positions[:, kept], "walk"
    )
    tolerance = {"hip": 0.035, "knee": 0.025, "ankle": 0.030}
    for side in ("right", "left"):
        lab = lab_trial(markers, side=side, progression="+x")
        estimated = lab_trial(removed, side=side, progression="+x")
        assert select_points(removed, side=side).chosen["hip"] == "harrington"
        common, i_lab, i_est = np.intersect1d(
            lab.time.round(6), estimated.time.round(6), return_indices=True
        )
        assert common.size > 100
        for point, limit in tolerance.items():
            distance = np.linalg.norm(
                lab.points[point][i_lab] - estimated.points[point][i_est], axis=1
            )
            assert distance.mean() < limit, (side, point, distance.mean())


def test_a_toe_tip_stands_for_a_missing_metatarsal_marker_and_is_noted():
    labels = tuple("RHLX" if label == "RTOE" else label for label in LEG)
    trial = lab_trial(standing(labels))
    assert_allclose(trial.points["mtp"][0], [0.25, 0.03])
    assert (
        "right mtp ← RHLX: no metatarsal marker: the toe tip (hallux), a few cm ahead of the "
        "mtp joint" in trial.notes
    )
