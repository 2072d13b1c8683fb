"""Tests of the C3D reader (``io.c3d``), end to end on C3D files that the tests write with ezc3d.

The synthetic walker is defined in the sagittal frame (x forward, y up, z right) by closed-form
functions of time: footprints, smooth swings, a pelvis moving at 1.2 m/s, and a ground reaction
force with a known CoP under each foot in stance. It is written to a lab whose z is up and where
the subject walks along −y (so lab = (−z, −x, y) of the sagittal frame), markers in mm, and two
type-2 force plates whose six analog channels are made from the known force and CoP the way a
plate measures them (force *on the plate*, in plate axes with z down, moments about the sensor
40 mm below the surface). The reader must give back the sagittal truth.
"""

from __future__ import annotations

import struct
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import ezc3d
import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from inducedgait.errors import InputError
from inducedgait.io import READERS, read_trial
from inducedgait.io.c3d import read_c3d, read_c3d_lab

RATE = 100.0  # Hz, markers
ANALOG_PER_FRAME = 10  # analog samples per frame (1000 Hz)
N_FRAMES = 200  # 0 … 1.99 s
SPEED = 1.2  # m/s
STRIDE = 1.0  # s
STANCE = 0.6  # s
FIRST_STRIKE = {"right": 0.2, "left": 0.7}  # s, heel strikes; one every stride
FOOT_Z = {"right": 0.10, "left": -0.10}  # m, lateral position of the foot markers
PEAK = 800.0  # N, vertical GRF peak
SENSOR_DEPTH = 40.0  # mm below the plate surface
# Plates (sagittal x range, m): plate 1 under the right step at 0.2–0.8 s, plate 2 under the
# left step at 0.7–1.3 s; the other steps land on the floor.
PLATE_X = ((0.40, 0.90), (0.90, 1.40))
PLATE_HALF_WIDTH = 0.25  # m, in z
LABELS = ("RTOE", "RANK", "RHEE", "RKNE", "RHJC", "RSHO", "LTOE", "LANK", "LHEE", "LKNE",
          "LHJC", "LSHO")  # fmt: skip


def sagittal_to_lab(v: np.ndarray) -> np.ndarray:
    """Walking along −y of a z-up lab: lab = (−z, −x, y) of (forward, up, right)."""
    v = np.asarray(v, dtype=np.float64)
    return np.stack([-v[..., 2], -v[..., 0], v[..., 1]], axis=-1)


def stance(side: str, time: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Index of the step, stance phase s in [0, 1) (NaN in swing), and ankle x of that step."""
    since = time - FIRST_STRIKE[side]
    step = np.floor(since / STRIDE)
    phase = (since - step * STRIDE) / STANCE
    in_stance = phase < 1.0
    ankle_x = SPEED * (FIRST_STRIKE[side] + step * STRIDE + STANCE / 2)
    return step, np.where(in_stance, phase, np.nan), ankle_x


def foot_markers(side: str, time: np.ndarray) -> dict[str, np.ndarray]:
    """Heel, ankle, mtp of a flat foot: still in stance, a smooth arc in swing (sagittal)."""
    step, phase, ankle_x = stance(side, time)
    swing = np.isnan(phase)
    # Swing from the step's footprint to the next one, 1.2 m ahead, with zero velocity and
    # acceleration at both ends of x and a 5 cm lift.
    since = time - FIRST_STRIKE[side] - step * STRIDE - STANCE
    s = np.clip(since / (STRIDE - STANCE), 0.0, 1.0)
    advance = np.where(swing, SPEED * STRIDE * (s - np.sin(2 * np.pi * s) / (2 * np.pi)), 0.0)
    lift = np.where(swing, 0.05 * np.sin(np.pi * s) ** 2, 0.0)
    x = ankle_x + advance
    z = np.full_like(time, FOOT_Z[side])
    return {
        "HEE": np.column_stack([x - 0.06, 0.03 + lift, z]),
        "ANK": np.column_stack([x, 0.08 + lift, z]),
        "TOE": np.column_stack([x + 0.14, 0.02 + lift, z]),
    }


def body(time: np.ndarray) -> dict[str, np.ndarray]:
    """Every marker of the walker, sagittal frame, m."""
    markers = {}
    for side, letter in (("right", "R"), ("left", "L")):
        foot = foot_markers(side, time)
        hip = np.column_stack(
            [
                SPEED * time,
                0.92 + 0.01 * np.sin(4 * np.pi * time),
                np.full_like(time, FOOT_Z[side] * 0.8),
            ]
        )
        for name, values in foot.items():
            markers[letter + name] = values
        markers[letter + "HJC"] = hip
        markers[letter + "KNE"] = (hip + foot["ANK"]) / 2 + [0.05, 0.0, 0.0]
        markers[letter + "SHO"] = hip + [0.02, 0.55, FOOT_Z[side] * 0.8]
    return markers


def ground_reaction(side: str, time: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Force of the ground on one foot (N) and its CoP (m), sagittal frame; 0 / NaN in swing."""
    _, phase, ankle_x = stance(side, time)
    s = np.nan_to_num(phase)
    on = ~np.isnan(phase)
    medial = -np.sign(FOOT_Z[side])
    force = (
        np.column_stack(
            [
                -120.0 * np.sin(2 * np.pi * s),
                PEAK * np.sin(np.pi * s) ** 2,
                medial * 40.0 * np.sin(np.pi * s),
            ]
        )
        * on[:, None]
    )
    cop = np.column_stack(
        [
            ankle_x - 0.05 + 0.21 * s,
            np.zeros_like(s),
            FOOT_Z[side] - 0.02 * np.sign(FOOT_Z[side]) + 0 * s,
        ]
    )
    return force, np.where(on[:, None], cop, np.nan)


def on_plate(cop: np.ndarray, i_plate: int) -> np.ndarray:
    low, high = PLATE_X[i_plate]
    return (cop[:, 0] >= low) & (cop[:, 0] < high)


@dataclass
class Walker:
    """What the file holds, to compare with."""

    time: np.ndarray
    markers: dict[str, np.ndarray]
    grf: dict[str, np.ndarray]
    cop: dict[str, np.ndarray]


# Plate axes in the lab: x_p = lab +x, y_p = lab −y (= forward), z_p = x_p × y_p = lab −z (down).
PLATE_AXES = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])


def plate_corners(i_plate: int) -> np.ndarray:
    """The surface corners in lab mm, (3, 4): quadrants (+x_p,+y_p), (−,+), (−,−), (+,−)."""
    low, high = PLATE_X[i_plate]
    centre = sagittal_to_lab(np.array([(low + high) / 2, 0.0, 0.0])) * 1000
    a, b = PLATE_HALF_WIDTH * 1000, (high - low) / 2 * 1000
    signs = [(1, 1), (-1, 1), (-1, -1), (1, -1)]
    return np.array(
        [centre + sa * a * PLATE_AXES[0] + sb * b * PLATE_AXES[1] for sa, sb in signs]
    ).T


def plate_channels(
    force_on_body: np.ndarray, cop: np.ndarray, i_plate: int, scale: float = 1000.0
) -> np.ndarray:
    """Fx, Fy, Fz, Mx, My, Mz (N, N × point unit) as a type-2 plate measures them, (6, n)."""
    centre = plate_corners(i_plate).mean(axis=1) * scale / 1000
    on_plate_lab = -sagittal_to_lab(force_on_body)  # the foot pushes the plate
    force = on_plate_lab @ PLATE_AXES.T
    point = (np.nan_to_num(sagittal_to_lab(cop)) * scale - centre) @ PLATE_AXES.T
    lever = point - [0.0, 0.0, SENSOR_DEPTH * scale / 1000]  # from the sensor, below
    moment = np.cross(lever, force)
    return np.concatenate([force, moment], axis=1).T


def write_walker(
    path: Path,
    *,
    labels: tuple[str, ...] = LABELS,
    units: str = "mm",
    gaps: bool = True,
    corners: dict[int, np.ndarray] | None = None,
    types: tuple[int, int] = (2, 2),
    n_plates: int = 2,
) -> Walker:
    """Write the walker to a C3D file; return the truth at the frame times."""
    time = np.arange(N_FRAMES) / RATE
    truth = body(time)
    scale = {"mm": 1000.0, "m": 1.0, "cm": 100.0}.get(units, 1000.0)
    points = np.ones((4, len(LABELS), N_FRAMES))
    for i, label in enumerate(LABELS):
        points[:3, i] = sagittal_to_lab(truth[label]).T * scale
    if gaps:
        points[:3, LABELS.index("RANK"), 97:103] = np.nan  # mid-swing, 6 frames
        points[:3, LABELS.index("LTOE"), 48:52] = 0.0  # written as zeros, 4 frames
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [RATE]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = list(labels)
    c3d["parameters"]["POINT"]["UNITS"]["value"] = [units]
    c3d["data"]["points"] = points
    if gaps:
        # Valid-looking coordinates with a negative residual: an invalid sample (ezc3d: NaN).
        points[:3, LABELS.index("RKNE"), 160:164] = 999.0
        residuals = np.zeros((1, len(LABELS), N_FRAMES))
        residuals[0, LABELS.index("RKNE"), 160:164] = -1.0
        c3d["data"]["meta_points"] = {
            "residuals": residuals,
            "camera_masks": np.zeros((7, len(LABELS), N_FRAMES), dtype=bool),
        }

    analog_time = np.arange(N_FRAMES * ANALOG_PER_FRAME) / (RATE * ANALOG_PER_FRAME)
    channels = np.zeros((6 * n_plates, len(analog_time)))
    for side in ("right", "left"):
        force, cop = ground_reaction(side, analog_time)
        for i_plate in range(n_plates):
            here = on_plate(np.nan_to_num(cop), i_plate)[:, None]
            channels[6 * i_plate : 6 * i_plate + 6] += (
                plate_channels(force * here, cop, i_plate, scale) * here.T
            )
    analog = c3d["parameters"]["ANALOG"]
    analog["RATE"]["value"] = [RATE * ANALOG_PER_FRAME]
    analog["LABELS"]["value"] = [
        f"{c}{i + 1}" for i in range(n_plates) for c in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
    ]
    analog["SCALE"]["value"] = np.ones(6 * n_plates)
    analog["UNITS"]["value"] = ["N", "N", "N", "Nmm", "Nmm", "Nmm"] * n_plates
    c3d["data"]["analogs"] = channels[None]
    plate = c3d["parameters"]["FORCE_PLATFORM"]
    plate["USED"]["value"] = np.array([n_plates])
    plate["TYPE"]["value"] = np.array(types[:n_plates])
    all_corners = np.stack([plate_corners(i) for i in range(n_plates)], axis=2) * scale / 1000
    for i_plate, value in (corners or {}).items():
        all_corners[:, :, i_plate] = value
    plate["CORNERS"]["value"] = all_corners
    plate["ORIGIN"]["value"] = np.tile([[0.0], [0.0], [SENSOR_DEPTH * scale / 1000]], (1, n_plates))
    plate["CHANNEL"]["value"] = np.arange(1, 6 * n_plates + 1).reshape(n_plates, 6).T
    plate["CAL_MATRIX"]["value"] = np.zeros((6, 6, n_plates))
    c3d.write(str(path))

    grf, cop = {}, {}
    for side in ("right", "left"):
        force, centre = ground_reaction(side, time)
        measured = np.zeros(N_FRAMES, dtype=bool)
        for i_plate in range(n_plates):
            measured |= on_plate(np.nan_to_num(centre), i_plate) & np.isfinite(centre[:, 0])
        grf[side] = np.where(measured[:, None], force, 0.0)
        cop[side] = np.where(measured[:, None], centre, np.nan)
    return Walker(time, truth, grf, cop)


@pytest.fixture
def walk(tmp_path: Path) -> tuple[Path, Walker]:
    path = tmp_path / "walk.c3d"
    return path, write_walker(path)


# --- end to end ----------------------------------------------------------------------------


@pytest.mark.parametrize("side", ["right", "left"])
def test_points_come_back_in_metres_in_the_sagittal_frame(walk, side):
    path, truth = walk
    trial = read_c3d(path, side=side)
    letter = side[0].upper()
    measured = np.ones(N_FRAMES, dtype=bool)
    measured[48:52] = side == "right"  # LTOE's zeros are filled (test_gaps_are_filled…)
    measured[160:164] = side == "left"  # so are RKNE's invalid samples
    for point, label in (("mtp", "TOE"), ("knee", "KNE"), ("hip", "HJC"), ("shoulder", "SHO")):
        # Stored as float32 mm: ~2.5e-4 mm for coordinates up to 2000 mm.
        assert_allclose(
            trial.points[point][measured],
            truth.markers[letter + label][measured, :2],
            atol=1e-6,
        )
    assert_allclose(trial.time, truth.time, atol=1e-12)
    assert "points in mm (POINT:UNITS): converted to m" in trial.notes


def test_progression_along_minus_y_is_detected_and_noted(walk):
    path, _ = walk
    trial = read_c3d(path)
    assert any(note.startswith("the pelvis moves 1.20 m/s over ground") for note in trial.notes)
    assert (
        "progression along -y of the lab, vertical +z: rotated to x = lab -y, y = lab +z "
        "(z = lab -x, to the right)"
    ) in trial.notes


@pytest.mark.parametrize("side", ["right", "left"])
def test_ground_reaction_and_cop_match_the_plates_truth(walk, side):
    path, truth = walk
    trial = read_c3d(path, side=side)
    expected_contact = truth.grf[side][:, 1] > 20.0
    # Away from the threshold the contact frames are exactly those of the truth; the frame
    # average moves a force by < 0.2 N (h²/24 · max|F''|, h = 10 ms), so 1 N is a safe band.
    clear = np.abs(truth.grf[side][:, 1] - 20.0) > 1.0
    assert_array_equal(trial.contact[clear], expected_contact[clear])
    on = trial.contact
    # The average over one 10 ms frame interval differs from the value at the frame time by
    # h²/24 · max|F''| ≈ 0.2 N for this 800 N, 0.6 s stance (float32 storage adds ~1e-4 N).
    assert_allclose(trial.grf[on], truth.grf[side][on][:, :2], atol=0.5)
    assert_array_equal(trial.grf[~on], 0.0)
    # The force-weighted CoP of a CoP moving at 0.35 m/s: bias below 0.3 mm near heel strike.
    assert_allclose(trial.cop[on], truth.cop[side][on][:, :2], atol=1e-3)
    assert np.isnan(trial.cop[~on]).all()


def test_each_plate_goes_to_its_foot_and_the_floor_steps_get_no_force(walk):
    path, truth = walk
    trial = read_c3d(path, side="right")
    note = next(n for n in trial.notes if n.startswith("force plates to feet"))
    assert "force plate 1 → right foot in frames" in note
    assert "force plate 2 → left foot in frames" in note
    assert "force plate 1 → left" not in note and "force plate 2 → right" not in note
    # The right foot's second step (1.2–1.8 s) is on the floor: no force there.
    floor = (truth.time > 1.25) & (truth.time < 1.75)
    assert_array_equal(trial.contact[floor], False)
    assert any("the file gives the force on the plate" in n for n in trial.notes)


def test_gaps_are_filled_by_spline_and_noted(walk):
    path, truth = walk
    trial = read_c3d(path, side="right")
    # 6 missing frames in mid-swing: the spline's error (1/384)·max|x''''|·H⁴ with H = 70 ms
    # is about 0.7 mm for this swing, so 2 mm.
    assert_allclose(trial.points["ankle"][97:103], truth.markers["RANK"][97:103, :2], atol=2e-3)
    # A negative residual marks frames 160–163 of RKNE invalid; the knee (midway between a
    # still ankle and a smoothly moving hip) is filled to well within 1 mm.
    assert_allclose(trial.points["knee"][160:164], truth.markers["RKNE"][160:164, :2], atol=1e-3)
    note = next(n for n in trial.notes if n.startswith("filled marker gaps"))
    # Frame numbers as the file counts them: its header's first frame is 1.
    assert "RANK frames 98–103" in note
    assert "RKNE frames 161–164" in note
    assert "LTOE frames 49–52" in note  # the other foot's zeros, filled too


def test_a_long_gap_is_trimmed_off_and_the_note_says_why(tmp_path):
    path = tmp_path / "walk.c3d"
    truth = write_walker(path)
    trial = read_c3d(path, max_gap=5)
    # Frames 0–96 and 103–199 are equally long (97 frames): the earlier is kept.
    assert_allclose(trial.time[[0, -1]], truth.time[[0, 96]], atol=1e-12)
    assert_allclose(trial.points["ankle"], truth.markers["RANK"][:97, :2], atol=1e-6)
    # Frame numbers as the file counts them (from 1): indices 0–96 are frames 1–97.
    note = next(n for n in trial.notes if n.startswith("trimmed to frames 1–97 (0–0.96 s), "))
    assert "RANK a gap of 6 frames, frames 98–103 (0.97–1.02 s)" in note
    assert "--start/--end choose another interval" in note


def test_unfillable_gaps_in_a_given_interval_are_one_error_naming_them_all(tmp_path):
    path = tmp_path / "walk.c3d"
    write_walker(path)
    with pytest.raises(InputError) as caught:
        read_c3d(path, max_gap=3, start=0.5, end=1.8)
    message = str(caught.value)
    assert message == (
        f"{path}: frame 98: needed markers are missing where a spline cannot fill them (gaps "
        "at the start or end, or longer than max_gap = 3): RANK a gap of 6 frames, frames "
        "98–103 (0.97–1.02 s); RKNE a gap of 4 frames, frames 161–164 (1.6–1.63 s); the longest "
        "interval with every needed marker is frames 104–160 (1.03–1.59 s): --start 1.03 --end "
        "1.59"
    )
    assert "\n" not in message


def test_reads_through_read_trial(walk):
    path, truth = walk
    assert READERS[".c3d"].read is read_c3d
    trial = read_trial(path)
    assert_allclose(trial.points["hip"], truth.markers["RHJC"][:, :2], atol=1e-6)


def test_metres_need_no_conversion(tmp_path):
    path = tmp_path / "walk_m.c3d"
    truth = write_walker(path, units="m", gaps=False)
    trial = read_c3d(path)
    assert_allclose(trial.points["knee"], truth.markers["RKNE"][:, :2], atol=1e-6)
    assert "points in m (POINT:UNITS)" in trial.notes


def test_start_and_end_trim_the_trial(walk):
    path, truth = walk
    trial = read_c3d(path, start=0.5, end=1.5)
    assert_allclose(trial.time[[0, -1]], [0.5, 1.5], atol=1e-9)
    assert_allclose(trial.points["mtp"], truth.markers["RTOE"][50:151, :2], atol=1e-6)
    assert "trimmed to frames 51–151 (0.5–1.5 s)" in trial.notes  # the file counts from 1


def test_harrington_hip_from_the_pelvis_markers(tmp_path):
    # A pelvis 0.25 m wide, the sacrum 0.18 m behind the ASIS midpoint, level and facing
    # forward: Harrington's hip is at (−0.24·0.18 − 0.0099, −0.30·0.25 − 0.0109,
    # +0.33·0.25 + 0.0073) m from the ASIS midpoint in (forward, up, right).
    path = tmp_path / "walk.c3d"
    labels = tuple(label.replace("HJC", "XXX") for label in LABELS)
    truth = write_walker(path, labels=labels)
    c3d = ezc3d.c3d(str(path))
    middle = truth.markers["RHJC"] * [1, 1, 0] + [0.0, 0.1, 0.0]
    pelvis = {
        "RASI": middle + [0.0, 0.0, 0.125],
        "LASI": middle - [0.0, 0.0, 0.125],
        "SACR": middle - [0.18, 0.0, 0.0],
    }
    points = c3d["data"]["points"]
    extra = np.ones((4, 3, N_FRAMES))
    for i, values in enumerate(pelvis.values()):
        extra[:3, i] = sagittal_to_lab(values).T * 1000
    c3d["data"]["points"] = np.concatenate([points, extra], axis=1)
    c3d["parameters"]["POINT"]["LABELS"]["value"] = [*labels, *pelvis]
    del c3d["data"]["meta_points"]
    c3d.write(str(path))
    trial = read_c3d(path)
    expected = middle + [-0.24 * 0.18 - 0.0099, -0.30 * 0.25 - 0.0109, 0.0]
    assert_allclose(trial.points["hip"], expected[:, :2], atol=1e-6)
    assert any("hip ← Harrington et al. (2007) from RASI, LASI, SACR" in n for n in trial.notes)


def test_user_marker_map_from_toml(tmp_path):
    path = tmp_path / "walk.c3d"
    labels = tuple(label.replace("RTOE", "R_TOE") for label in LABELS)
    truth = write_walker(path, labels=labels, gaps=False)
    marker_map = tmp_path / "map.toml"
    marker_map.write_text('[right]\nmtp = "R_TOE"\nknee = { mean = ["RKNE", "RHJC"] }\n')
    trial = read_c3d(path, marker_map=marker_map)
    assert_allclose(trial.points["mtp"], truth.markers["RTOE"][:, :2], atol=1e-6)
    knee = (truth.markers["RKNE"] + truth.markers["RHJC"]) / 2
    assert_allclose(trial.points["knee"], knee[:, :2], atol=1e-6)


# --- bad input -------------------------------------------------------------------------------


def test_missing_labels_list_those_the_file_has(tmp_path):
    path = tmp_path / "walk.c3d"
    labels = tuple(label.replace("RKNE", "RKNX") for label in LABELS)
    write_walker(path, labels=labels)
    with pytest.raises(InputError) as caught:
        read_c3d(path)
    message = str(caught.value)
    # The lab's joint centres first, then the markers.
    assert message.startswith(
        f"{path}: no marker for right knee (RKJC, RFEO, RKNE/RLE + RKNM/RME, "
    )
    assert "the file's labels: RTOE, RANK, RHEE, RKNX, RHJC, RSHO, LTOE" in message
    assert "\n" not in message


def add_lab_parameters(path: Path, first_frame: int) -> None:
    """Give a written walker a clock, a subject and events, as a lab's file has them."""
    c3d = ezc3d.c3d(str(path))
    c3d["header"]["points"]["first_frame"] = first_frame
    c3d.add_parameter("PROCESSING", "Bodymass", [70.5])
    c3d.add_parameter("PROCESSING", "Height", [1712.0])  # mm, as Plug-in Gait writes it
    c3d.add_parameter("EVENT", "CONTEXTS", ["Right", "Left", "Right", "General"])
    c3d.add_parameter("EVENT", "LABELS", ["Foot Strike", "Foot Off", "Foot Off", "Foot Strike"])
    # Minutes, then seconds, on the file's clock.
    c3d.add_parameter("EVENT", "TIMES", np.array([[0.0, 0.0, 0.0, 0.0], [0.9, 1.1, 1.6, 2.0]]))
    c3d.write(str(path))


def test_a_labs_clock_subject_and_events_are_read(tmp_path):
    path = tmp_path / "walk.c3d"
    truth = write_walker(path, gaps=False)
    plain = read_c3d(path)
    add_lab_parameters(path, first_frame=50)
    trial = read_c3d(path)
    # Frames on the file's clock, 0.5 s later; the plates move with them (same forces).
    assert_allclose(trial.time, truth.time + 0.5, atol=1e-12)
    assert_allclose(trial.grf, plain.grf, atol=1e-9)
    assert (trial.body_mass, trial.height) == (pytest.approx(70.5), pytest.approx(1.712))
    assert_allclose(trial.events["foot_strike"], [0.9], atol=1e-9)
    assert_allclose(trial.events["foot_off"], [1.6], atol=1e-9)
    assert (
        "times on the file's clock: its first frame, number 51 (the header's, counted from 1 as "
        "capture software shows it), is at 0.5 s"
    ) in trial.notes
    assert (
        "the file's gait events (EVENT, s): right foot strike 0.9; right foot off 1.6; left foot "
        "strike none; left foot off 1.1"
    ) in trial.notes
    # A start on the file's clock selects the file's frames.
    later = read_c3d(path, start=1.0)
    assert_allclose(later.time[0], 1.0, atol=1e-12)


def test_the_files_body_mass_is_used_without_body_mass(tmp_path):
    from inducedgait.analysis.pipeline import inverse

    path = tmp_path / "walk.c3d"
    write_walker(path, gaps=False)
    add_lab_parameters(path, first_frame=0)
    result = inverse(path)
    assert "Winter's table scaled to the file's body mass, 70.5 kg" in result.attrs["notes"]


@pytest.mark.parametrize(
    ("unit", "values", "mass", "expected", "note"),
    [
        # Plug-in Gait: "Nmm" per kg; 1.2 N m/kg plantarflexor at 70 kg.
        ("Nmm", [1200.0], 70.0, [-84.0], "labelled Nmm but per kg of body mass"),
        # True N·mm of a 70 kg adult: 84 N m.
        ("Nmm", [84000.0], 70.0, [-84.0], "in Nmm (POINT:MOMENT_UNITS)"),
        ("Nm", [84.0], None, [-84.0], "in Nm (POINT:MOMENT_UNITS)"),
    ],
)
def test_the_labs_moments_take_their_units_from_the_file(unit, values, mass, expected, note):
    from inducedgait.io.c3d import plug_in_gait_moments

    parameters = {"POINT": {"MOMENT_UNITS": {"value": [unit]}}}
    data = np.zeros((len(values), 2, 3))
    data[:, 0, 0] = values
    data[:, 1, 0] = np.asarray(values) / 2
    moments, notes = plug_in_gait_moments(
        parameters, ["Pat:RAnkleMoment", "LHipMoment"], data, mass
    )
    assert_allclose(moments["right"]["ankle"], expected)
    assert_allclose(moments["left"]["hip"], np.asarray(expected) / 2)  # hip: − as the ankle
    assert note in notes[0]


@pytest.mark.parametrize(
    ("unit", "mass", "why"),
    [
        ("Nmm", None, "so they are per kg of body mass, and the file has no PROCESSING:Bodymass"),
        ("kgf", 70.0, "POINT:MOMENT_UNITS is 'kgf'"),
    ],
)
def test_lab_moments_that_cannot_be_converted_are_left_out_and_said(unit, mass, why):
    from inducedgait.io.c3d import plug_in_gait_moments

    parameters = {"POINT": {"MOMENT_UNITS": {"value": [unit]}}}
    moments, notes = plug_in_gait_moments(
        parameters, ["RKneeMoment"], np.full((3, 1, 3), 500.0), mass
    )
    assert moments == {}
    assert notes[0].startswith("the lab's joint moments (RKneeMoment) not used: ")
    assert why in notes[0]


def test_a_missing_file_is_named(tmp_path):
    with pytest.raises(InputError, match=r"^.*nothere\.c3d: no such file$"):
        read_c3d(tmp_path / "nothere.c3d")


def test_a_file_that_is_not_c3d_is_named(tmp_path):
    path = tmp_path / "walk.c3d"
    path.write_text("time,mtp_x\n0,1\n")
    with pytest.raises(InputError) as caught:
        read_c3d(path)
    assert str(caught.value).startswith(f"{path}: not a readable C3D file (")
    assert "\n" not in str(caught.value)


@pytest.mark.parametrize("keep", [0.98, 0.5, 0.1])
def test_a_truncated_file_is_named(walk, keep):
    path, _ = walk
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * keep)])
    with pytest.raises(InputError) as caught:
        read_c3d(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: ")
    assert "truncated C3D file" in message or "not a readable C3D file" in message
    assert "\n" not in message


def test_unknown_point_units_are_refused(tmp_path):
    path = tmp_path / "walk.c3d"
    write_walker(path, units="inch")
    with pytest.raises(InputError, match=r"POINT:UNITS is 'inch'; known: mm, cm, m$"):
        read_c3d(path)


def test_a_plate_with_zero_corners_is_left_out_and_named(tmp_path):
    path = tmp_path / "walk.c3d"
    write_walker(path, corners={1: np.zeros((3, 4))})
    trial = read_c3d(path, side="left")
    assert (
        "unusable force plate(s), left out: force plate 2 (FORCE_PLATFORM:CORNERS zero or "
        "degenerate: no calibration)"
    ) in trial.notes
    assert not trial.contact.any()  # the left foot's only plate was plate 2


def test_a_type_4_plate_without_calibration_matrix_is_left_out(tmp_path):
    path = tmp_path / "walk.c3d"
    write_walker(path, types=(2, 4))
    trial = read_c3d(path, side="right")
    assert any(
        "force plate 2 (type 4 with an all-zero FORCE_PLATFORM:CAL_MATRIX" in n for n in trial.notes
    )
    assert trial.contact.any()  # plate 1 still serves the right foot


def test_a_plate_ezc3d_cannot_extract_is_an_error_naming_it(tmp_path):
    path = tmp_path / "walk.c3d"
    write_walker(path, types=(2, 5))
    with pytest.raises(InputError) as caught:
        read_c3d(path)
    message = str(caught.value)
    assert message.startswith(
        f"{path}: force plate 2: type 5 is not supported; ezc3d cannot extract the plates ("
    )
    assert "\n" not in message


def test_a_file_without_plates_has_no_ground_reaction(tmp_path):
    path = tmp_path / "walk.c3d"
    truth = write_walker(path, n_plates=1)
    c3d = ezc3d.c3d(str(path))
    c3d["parameters"]["FORCE_PLATFORM"]["USED"]["value"] = np.array([0])
    c3d.write(str(path))
    trial = read_c3d(path)
    assert trial.grf is None and trial.cop is None
    assert_allclose(trial.points["ankle"][:90], truth.markers["RANK"][:90, :2], atol=1e-6)
    assert "the C3D file has no force plates (FORCE_PLATFORM:USED = 0)" in trial.notes


def test_read_c3d_lab_gives_lab_frame_markers_and_raw_plates(walk):
    path, truth = walk
    markers, plates, _ = read_c3d_lab(path)
    i_toe = markers.labels.index("RTOE")
    assert_allclose(markers.positions[:, i_toe], sagittal_to_lab(truth.markers["RTOE"]), atol=1e-6)
    assert [plate.name for plate in plates] == ["force plate 1", "force plate 2"]
    assert plates[0].force.shape == (N_FRAMES * ANALOG_PER_FRAME, 3)
    # ezc3d gives the force on the plate: downwards, lab −z, while the right foot stands on it.
    assert plates[0].force[500, 2] == pytest.approx(-PEAK, abs=0.01)  # mid-stance, float32


def _frames_kept(source: Path, path: Path, n_frames: int) -> None:
    """The walker's first `n_frames` frames (points and analogs), written by ezc3d."""
    c3d = ezc3d.c3d(str(source))
    kept = ezc3d.c3d()
    kept["parameters"]["POINT"]["RATE"]["value"] = c3d["parameters"]["POINT"]["RATE"]["value"]
    kept["parameters"]["POINT"]["LABELS"]["value"] = c3d["parameters"]["POINT"]["LABELS"]["value"]
    kept["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    kept["data"]["points"] = c3d["data"]["points"][:, :, :n_frames]
    kept.write(str(path))


def test_a_file_of_one_frame_is_one_clean_error(walk, tmp_path):
    # (ezc3d writes no file of 0 frames; the collection's phasespace_sample.c3d is one, see
    # tests/test_corpus.py.)
    path = tmp_path / "short.c3d"
    _frames_kept(walk[0], path, 1)
    with pytest.raises(InputError) as caught:
        read_c3d(path)
    assert str(caught.value) == (
        f"{path}: the file holds 1 frame of points as the C3D library reads it: a motion needs at "
        "least 2 (a single instant has no velocities or accelerations)"
    )


def test_the_real_one_frame_trial_is_exit_2_not_a_traceback(tmp_path):
    one = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "btk-samples"
    one = one / "PiG" / "PiG_Calibration-FlatFoot-One.c3d"
    if not one.exists():
        pytest.skip(f"shared data not found at {one}")
    done = subprocess.run(
        [sys.executable, "-m", "inducedgait", "validate", str(one), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 2, done.stderr
    assert done.stderr == (
        f"error: {one}: the file holds 1 frame of points as the C3D library reads it: a motion "
        "needs at least 2 (a single instant has no velocities or accelerations)\n"
    )


def test_frames_the_library_leaves_out_are_read_or_not_called_a_truncation(walk, tmp_path):
    # POINT:FRAMES below the header's count: ezc3d reads that many, though every byte is there.
    # Where the file's size is that of the header's frames, they are read (io/c3d_check.py);
    # where it is neither's (two blocks more), the refusal says that they disagree.
    data = bytearray(walk[0].read_bytes())
    position = (data[0] - 1) * 512 + 4
    groups = {}
    while True:
        length = abs(struct.unpack_from("b", data, position)[0])
        gid = struct.unpack_from("b", data, position + 1)[0]
        label = data[position + 2 : position + 2 + length].decode()
        if gid < 0:
            groups[-gid] = label
        elif label == "FRAMES" and groups.get(gid) == "POINT":
            break
        (step,) = struct.unpack_from("<h", data, position + 2 + length)
        position += 2 + length + step
    struct.pack_into("<h", data, position + 12, 150)
    path = tmp_path / "frames.c3d"
    path.write_bytes(bytes(data))
    markers, _, _ = read_c3d_lab(path)
    expected, _, _ = read_c3d_lab(walk[0])
    assert_array_equal(markers.positions, expected.positions)
    assert any(f"POINT:FRAMES {N_FRAMES} given to the C3D library" in n for n in markers.notes)
    path.write_bytes(bytes(data) + bytes(1024))
    with pytest.raises(InputError) as caught:
        read_c3d(path)
    assert str(caught.value) == (
        f"{path}: the C3D library read 150 of the {N_FRAMES} frames its header promises "
        f"(POINT:FRAMES is 150), though the file's {len(data) + 1024} bytes hold them all: "
        "header and parameters disagree"
    )


def test_labels_beyond_the_points_used_are_left_and_missing_ones_numbered():
    from inducedgait.io.c3d import _point_labels

    parameters = {"POINT": {"LABELS": {"value": ["A", "B"]}, "LABELS2": {"value": ["C"]}}}
    assert _point_labels(parameters, 2) == (
        ["A", "B"],
        ["POINT:LABELS has 3 labels for 2 points: the first 2 are theirs (the C3D manual)"],
    )
    assert _point_labels(parameters, 5) == (
        ["A", "B", "C", "point 4", "point 5"],
        ["POINT:LABELS names 3 of the 5 points: the others are called 'point 4' … 'point 5'"],
    )
    assert _point_labels(parameters, 3) == (["A", "B", "C"], [])


def test_the_first_labels_name_the_points_in_a_real_file_with_more_labels():
    eb015 = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "btk-samples"
    eb015 = eb015 / "c3d.org" / "sample01" / "Eb015pi.c3d"
    if not eb015.exists():
        pytest.skip(f"shared data not found at {eb015}")
    markers, _, _ = read_c3d_lab(eb015)
    labels = [
        str(label).strip()
        for label in ezc3d.c3d(str(eb015))["parameters"]["POINT"]["LABELS"]["value"]
    ]
    assert len(labels) == 48
    assert markers.labels == tuple(labels[:26])
    assert (
        "POINT:LABELS has 48 labels for 26 points: the first 26 are theirs (the C3D manual)"
        in markers.notes
    )
