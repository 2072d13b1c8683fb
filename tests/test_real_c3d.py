"""End to end on a real Plug-in Gait C3D: ../shared/data/pig-flatfoot/walk.c3d, default options.

The file (BTK's test data, see its README) holds what a lab's files hold: the lab's own joint
centres (segment origins), the subject's mass and height, gait events on the file's clock, the
lab's own joint moments (per kg, Plug-in Gait's signs), and a foot standing beside the plates.
Expected values come from the file itself, read here with ezc3d apart from the package, and from
its README; the lab's moments are an independent computation (Plug-in Gait's inverse dynamics)
against which ours are held to the issue's targets. The file is read once per module, never
copied into the project; without ../shared the tests skip, saying why.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from inducedgait import analyze
from inducedgait.analysis.pipeline import inverse
from inducedgait.cli import main
from inducedgait.io import read_trial
from inducedgait.results.lab import lab_comparison
from inducedgait.results.stances import stance_frames
from inducedgait.results.summary import work_table

PIG = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "pig-flatfoot" / "walk.c3d"
#: From the file's README.
BODY_MASS = 66.5
RIGHT_STANCE = (4.04, 4.87)  # Right Foot Strike, Right Foot Off (EVENT, s)
LEFT_FOOT_OFF = 4.18  # the left foot stands beside the plates until then


@pytest.fixture(scope="module")
def path() -> Path:
    if not PIG.is_file():
        pytest.skip(f"the real Plug-in Gait C3D is not at {PIG} (../shared absent)")
    return PIG


@pytest.fixture(scope="module")
def raw(path):
    """The file as ezc3d reads it, apart from the package: points (mm) by label."""
    import ezc3d

    c3d = ezc3d.c3d(str(path))
    labels = [label.strip() for label in c3d["parameters"]["POINT"]["LABELS"]["value"]]
    points = c3d["data"]["points"][:3]
    return {label: points[:, i].T for i, label in enumerate(labels)}


@pytest.fixture(scope="module")
def trial(path):
    return read_trial(path)


@pytest.fixture(scope="module")
def moments(path):
    return inverse(path)


@pytest.fixture(scope="module")
def result(path):
    return analyze(path)


def test_times_are_on_the_files_clock(trial):
    # Header first frame 342 (ezc3d's 341, from 0) at 100 Hz: the clock starts at 3.41 s.
    assert_allclose(trial.time[[0, -1]], [3.41, 5.95], atol=1e-9)
    assert (
        "times on the file's clock: its first frame, number 342 (the header's, counted from 1 "
        "as capture software shows it), is at 3.41 s"
    ) in trial.notes


def test_the_files_own_stance_is_selected_by_its_event_times(path):
    # The README's complaint: --start 4.04 --end 4.87 found no frame on a 0-based clock.
    stance = read_trial(path, start=RIGHT_STANCE[0], end=RIGHT_STANCE[1])
    assert_allclose(stance.time[[0, -1]], RIGHT_STANCE, atol=1e-9)
    assert stance.n_frames == 84


def test_body_mass_and_height_come_from_the_subject_parameters(trial, moments):
    assert trial.body_mass == pytest.approx(BODY_MASS)
    assert trial.height == pytest.approx(1.79)
    # Without --body-mass the run works, with the file's mass, and says so.
    assert "Winter's table scaled to the file's body mass, 66.5 kg" in moments.attrs["notes"]


def test_a_given_body_mass_overrides_the_files(path):
    given = inverse(path, body_mass=70.0, start=4.0, end=4.9)
    assert "body mass 70 kg given; the file says 66.5 kg" in given.attrs["notes"]


def test_the_labs_joint_centres_are_the_joint_points(trial, raw):
    # Walking along +x of a z-up lab: sagittal x is lab x; y is lab z less the plate surface.
    for point, label in (("ankle", "RTIO"), ("knee", "RFEO"), ("hip", "RFEP"), ("mtp", "RFOO")):
        lab = raw[label] / 1000.0
        assert_allclose(trial.points[point][:, 0], lab[:, 0], atol=1e-9)
        offset = trial.points[point][:, 1] - lab[:, 2]
        assert_allclose(offset, offset[0], atol=1e-9)  # one ground shift for every frame
    assert trial.notes[5] == (
        "right leg from the lab's joint centres (mtp ← RFOO, ankle ← RTIO, knee ← RFEO, hip ← "
        "RFEP) and markers (shoulder ← RSHO); --joint-centres markers for the markers alone"
    )


def test_markers_alone_on_request(path, raw):
    markers = read_trial(path, joint_centres="markers")
    assert_allclose(markers.points["ankle"][:, 0], raw["RANK"][:, 0] / 1000.0, atol=1e-9)
    assert any(
        note.startswith(
            "right leg from markers: mtp ← RTOE, ankle ← RANK, knee ← RKNE, hip ← "
            "Harrington et al. (2007)"
        )
        for note in markers.notes
    )


def test_the_files_events_are_the_heel_strikes(trial, result):
    assert_allclose(trial.events["foot_strike"], [4.04, 5.31], atol=1e-9)
    assert_allclose(trial.events["foot_off"], [4.87], atol=1e-9)
    # The second right strike lands beside the plates: only the file knows it.
    assert_allclose(result.attrs["heel_strikes"], [4.04, 5.31], atol=1e-9)


def test_the_labs_moments_are_converted_to_newton_metres_and_our_signs(trial, raw):
    # Plug-in Gait: N·mm per kg, extensor and plantarflexor positive; DESIGN §1: the moment of
    # the proximal on the distal segment, counter-clockwise seen from the right.
    for joint, label, sign in (
        ("ankle", "RAnkleMoment", -1.0),
        ("knee", "RKneeMoment", 1.0),
        ("hip", "RHipMoment", -1.0),
    ):
        expected = sign * raw[label][:, 0] / 1000.0 * BODY_MASS
        assert_allclose(trial.lab_moments[joint], expected, rtol=1e-12, equal_nan=True)


def test_contact_states_per_frame(result):
    time = result.time.values
    state = result.contact_state.values
    # The right foot: on the floor beside the plates at the start and from its second strike,
    # on plate 1 in its stance, swinging between.
    assert (state[time < 3.555] == "unmeasured").all()
    assert (state[(time > 4.045) & (time < 4.865)] == "stance").all()
    assert (state[time >= 5.31 - 1e-9] == "unmeasured").all()
    assert (state[(time > 3.56) & (time < 4.04)] == "swing").all()
    assert not result.analysed.values[state == "unmeasured"].any()
    assert np.isnan(result.acceleration.values[state == "unmeasured"]).all()
    assert np.isfinite(result.acceleration.values[result.analysed.values]).all()
    note = next(n for n in result.attrs["notes"] if n.startswith("not analysed"))
    # The analysed interval (the default since issue 18) is 3.45–5.45 s: the stance on plate 1
    # (4.05–4.86 s), the swing before it back to 0.1 s before the foot leaves the floor (3.55
    # s) and after it to 0.1 s after it is on the floor again (5.35 s by its kinematics). The
    # whole trial's 80 frames on the floor off the plates are 26 within it.
    assert_allclose(time[[0, -1]], [3.45, 5.45], atol=1e-9)
    assert "26 frames where the right foot is unmeasured" in note
    whole = analyze(PIG, interval="all")
    assert whole.sizes["time"] == 255
    assert "80 frames where the right foot is unmeasured" in " ".join(whole.attrs["notes"])


#: What stays where a frame is not analysed: the measurement itself (the motion, the lab's own).
MEASURED = {
    "com",
    "com_velocity",
    "com_acceleration",
    "angle",
    "angular_velocity",
    "measured_angular_acceleration",
    "point_position",
    "lab_joint_moment",
}


def test_every_result_of_the_model_is_nan_where_a_frame_is_not_analysed(result):
    skipped = ~result.analysed.values
    outputs = [
        name
        for name, values in result.data_vars.items()
        if "time" in values.dims and values.dtype.kind == "f" and name not in MEASURED
    ]
    assert {"acceleration", "source_power", "joint_moment"} <= set(outputs)
    for name in outputs:
        values = result[name].transpose("time", ...).values
        assert np.isnan(values[skipped]).all(), name


def test_the_left_foot_beside_the_plates_is_unmeasured(path):
    left = inverse(path, side="left")
    time, state = left.time.values, left.contact_state.values
    assert (state[time <= LEFT_FOOT_OFF + 1e-9] == "unmeasured").all()
    assert (state[(time > 4.725) & (time < 5.425)] == "stance").all()  # plate 2
    assert np.isnan(left.joint_moment.values[time <= LEFT_FOOT_OFF]).all()


def test_only_the_complete_stance_enters_the_checks_and_the_work(result):
    (stance,) = stance_frames(result)
    assert_allclose(result.time.values[[stance[0], stance[1] - 1]], [4.05, 4.86], atol=1e-9)
    work = work_table(result)
    assert set(work.stance) == {1}
    assert np.isfinite(work.work).all()


def test_the_other_legs_unmeasured_foot_makes_the_stance_incomplete(path):
    # With the left leg's hip load, the right stance (from 4.05 s) overlaps the left foot on
    # the floor beside the plates (to 4.18 s): there the hip load is unknown.
    both = analyze(path, contralateral="other-side")
    assert stance_frames(both) == []
    assert (both.other_contact_state.values[both.time.values < 4.17] == "unmeasured").all()
    assert not both.analysed.values[both.time.values < 4.17].any()
    assert any(note.startswith("the other leg: not analysed") for note in both.attrs["notes"])


def test_a_stance_cut_by_unmeasured_frames_is_not_judged_and_validate_says_why(
    path, tmp_path, capsys
):
    # The left foot rolls off plate 2 over its edge 40 ms before its foot off (5.47 s).
    assert main(["validate", str(path), "--side", "left", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "overall: nothing to judge — no complete stance" in out
    assert "unmeasured frames" in out


def test_ankle_and_hip_moments_meet_the_issues_targets_against_the_labs(moments):
    # The issue's targets where the lab's joint centres are in the file: RMS within 5 % of the
    # lab's peak at the ankle, 10 % at the hip (measured: 3.7 % and 5.8 %). The knee is not a
    # target: Plug-in Gait's knee axis lies 12–24° off the lab's medio-lateral axis in stance
    # (the file's README), which a planar model cannot follow (measured 13.6 %); held here
    # below 20 % so that it cannot get worse unseen.
    table = lab_comparison(moments).set_index("joint")
    assert (table.n_stances == 1).all() and (table.n_frames == 82).all()
    assert table.loc["ankle", "rms_percent"] < 5.0
    assert table.loc["hip", "rms_percent"] < 10.0
    assert table.loc["knee", "rms_percent"] < 20.0
    # The signs agree: a flipped conversion would correlate negatively.
    assert (table.correlation > 0.95).all()


def test_the_labs_joint_centres_beat_the_markers_at_every_joint(path, moments):
    centres = lab_comparison(moments).set_index("joint").rms_percent
    markers = lab_comparison(inverse(path, joint_centres="markers")).set_index("joint")
    assert (centres < markers.rms_percent).all()


def test_half_a_cycle_later_works_with_the_files_events(path):
    # The force finds one right heel strike (the second is off the plates); the file has two.
    estimated = analyze(path, contralateral="half-cycle", start=4.0)
    assert "contralateral" in estimated.source.values
    assert any("from the cycle 4.040–5.310 s" in n for n in estimated.attrs["notes"])


def test_inverse_on_the_command_line_writes_and_prints_the_comparison(path, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["inverse", str(path), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert (
        "right leg: ours against the lab's own joint moments over 1 complete stance(s) (82 frames):"
    ) in printed
    assert "right leg:   ankle: RMS " in printed
    # Both legs by default, as analyze and validate (the file has both legs' points and plates).
    assert {p.name for p in out.iterdir()} == {"right", "left"}
    for side in ("right", "left"):
        assert {p.name for p in (out / side).iterdir()} == {
            "joint_moments.csv",
            "lab_moments.csv",
            "lab_comparison.csv",
        }


def test_the_moments_figure_draws_ours_and_the_labs_with_the_comparisons_numbers(result):
    from inducedgait.plots import lab_moments_figure

    from .figures import data_under_legends, legends_outside_the_figure

    figure = lab_moments_figure(result)
    table = lab_comparison(result).set_index("joint")
    assert [ax.get_title(loc="left").split(":")[0] for ax in figure.axes] == list(table.index)
    for ax in figure.axes:
        joint = ax.get_title(loc="left").split(":")[0]
        lines = {line.get_gid(): line for line in ax.get_lines()}
        ours = result.joint_moment.sel(joint=joint).values
        theirs = result.lab_joint_moment.sel(joint=joint).values
        assert_allclose(lines[f"ours:{joint}"].get_ydata(), ours)
        assert_allclose(lines[f"lab:{joint}"].get_ydata(), theirs)
        assert f"({table.loc[joint, 'rms_percent']:.1f} % of peak)" in ax.get_title(loc="left")
    assert data_under_legends(figure) == 0
    assert legends_outside_the_figure(figure) == []
    assert figure.get_figwidth() <= 10.0


def test_the_report_shows_ours_beside_the_labs_moments(result, tmp_path):
    from inducedgait.report import write_report

    page = write_report(result, tmp_path).read_text(encoding="utf-8")
    section = page[page.index('<section id="moments">') :]
    section = section[: section.index("</section>")]
    assert "Joint moments against the lab&#x27;s own" in section
    assert 'id="figure-lab_moments"' in section
    for row in lab_comparison(result).itertuples():
        assert f"<td>{row.joint}</td><td>{row.n_frames}</td><td>{row.rms:.2f}</td>" in section
    assert (tmp_path / "lab_moments.png").is_file()


def test_no_low_pass_on_its_markers_is_flagged(path, result):
    # Over the whole trial (RMS ratio 4.0). Over the default interval, 3.45–5.45 s, the ratio
    # is 0.18 and there is no warning: the 4.0 comes from the file's first and last few frames.
    unfiltered = analyze(path, cutoff=None, interval="all")
    assert not any("no low-pass" in note for note in analyze(path, cutoff=None).attrs["notes"])
    (warning,) = [note for note in unfiltered.attrs["notes"] if "no low-pass" in note]
    assert "the markers look unfiltered" in warning
    assert not any("no low-pass" in note for note in result.attrs["notes"])


# The file's EVENT section is input like any other (issue 22 item 5): the shared walk's right
# foot stands on the floor off the plates before its plate stance and after its foot strike at
# 5.31 s. Its kinematics find those frames without any event; edited events used to turn them
# into swing silently (15 frames not analysed with its foot strikes alone, 0 with the events
# before the trial or all at 0 s, the note still crediting the file's events).
EDITED_EVENTS = {
    "foot strikes alone": lambda e: {"foot_strike": e["foot_strike"]},
    "before the trial": lambda e: {kind: t - 3.0 for kind, t in e.items()},
    "all at 0 s": lambda e: {kind: 0.0 * t for kind, t in e.items()},
    "a foot off missing": lambda e: {"foot_strike": e["foot_strike"][:1], "foot_off": [5.5]},
    "a strike without a load rise": lambda e: {**e, "foot_strike": np.array([4.3, 5.31])},
}


@pytest.mark.parametrize("edit", list(EDITED_EVENTS))
def test_edited_events_never_turn_the_foot_on_the_floor_into_swing(trial, edit):
    from dataclasses import replace

    # Over the whole trial, as the issue found it.
    without = analyze(replace(trial, events=None), interval="all")
    edited = analyze(replace(trial, events=EDITED_EVENTS[edit](trial.events)), interval="all")
    kinematic = ~without.analysed.values
    # The foot on the floor by its kinematics alone (3.41–3.55 s, 5.31 s on) stays unmeasured.
    assert kinematic.sum() >= 70
    assert_array_equal(edited.analysed.values[kinematic], False)
    notes = " ".join(edited.attrs["notes"])
    if edit == "foot strikes alone":
        assert "heel strikes from the file's gait events" in notes
        assert "no foot off" in notes
    else:
        assert "heel strikes from the file's gait events" not in notes
        assert "not used: heel strikes from the plates' loading" in notes


def test_the_files_own_events_agree_and_are_used(trial):
    result = analyze(trial)
    notes = " ".join(result.attrs["notes"])
    assert "disagree" not in notes
    assert "heel strikes from the file's gait events" in notes
    assert_allclose(result.attrs["heel_strikes"], trial.events["foot_strike"])


def test_each_side_of_one_file_gets_the_others_load_over_its_own_frames():
    # sample04's two sides are kept over different frames (each its own markers' longest
    # interval: the right 0.117–3.83 s, the left 0.1–3.75 s); the other side is put on this
    # side's frames, not refused for a span of its own.
    sample = PIG.parents[1] / "btk-samples" / "c3d.org" / "sample04" / "sub_labels.c3d"
    if not sample.is_file():
        pytest.skip(f"the btk sample is not at {sample} (../shared absent)")
    right = read_trial(sample, side="right")
    left = read_trial(sample, side="left")
    assert right.n_frames != left.n_frames  # what made both legs fail before
    result = analyze(sample, side="left", contralateral="other-side", muscles=None)
    assert "contralateral" in result.source.values
    # Where the right foot is on the ground unmeasured, its load is unknown: not analysed.
    other = np.asarray(result.other_contact_state.values)
    assert_array_equal(result.analysed.values[other == "unmeasured"], False)
    assert result.analysed.values[other == "swing"].any()


def test_a_singular_frame_is_named_as_the_file_numbers_it(path, monkeypatch):
    # The solve's frame i of the analysed interval is the file's frame first_frame + i, at
    # time[i]: the message names the file, that frame and its time.
    import inducedgait.analysis.pipeline as pipeline
    from inducedgait.errors import SolveError

    def singular(*args, **kwargs):
        raise SolveError("singular equations of motion (degenerate posture?)", frame=7)

    monkeypatch.setattr(pipeline, "induced_accelerations", singular)
    with pytest.raises(SolveError) as caught:
        analyze(path, side="right")
    error = caught.value
    seconds = float(str(error).split(" at ")[-1].removesuffix(" s"))
    assert error.file == str(path)
    assert error.frame == round(seconds * 100) + 1  # 100 Hz, the header counts from 1
    assert error.frame > 342 + 7  # the analysed interval starts after the file's first frame
