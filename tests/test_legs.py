"""Tests of a measured leg made ready (``analysis.legs``): contact states, ground detection.

Expected states are written by hand from the frames put in; the kinematic detection is checked
on a foot moved by hand (resting, then swinging), and the events on hand-placed times.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from inducedgait.analysis.legs import (
    GROUND_HEIGHT,
    GROUND_SPEED,
    STANCE_EDGE,
    contact_states,
    describe_states,
    foot_on_ground,
)
from inducedgait.core.contacts import CONTACT_STATES

RATE = 100.0


def flags(text: str) -> np.ndarray:
    return np.array([c == "1" for c in text])


def test_a_grounded_run_that_touches_a_stance_is_its_edge_and_swings():
    # Heel contact below the force threshold (frame 1) and toe off after it (frame 6).
    state = contact_states(flags("00111100"), flags("01111110"))
    assert state.tolist() == [
        "swing",
        "swing",
        "stance",
        "stance",
        "stance",
        "stance",
        "swing",
        "swing",
    ]


def test_a_grounded_run_that_touches_no_stance_is_unmeasured():
    state = contact_states(flags("00110000111"), flags("00000110000"))
    assert state.tolist()[4:] == ["swing", "unmeasured", "unmeasured", "swing", *["stance"] * 3]
    # One frame longer, the run reaches the stance: it is that stance's edge, measured.
    state = contact_states(flags("00110000111"), flags("00000111000"))
    assert "unmeasured" not in state.tolist()


def test_the_readers_shared_and_unmeasured_frames_are_kept():
    reader = np.array(["stance", "shared", "shared", "swing", "unmeasured", "swing"])
    state = contact_states(flags("100000"), flags("000000"), reader)
    assert state.tolist() == ["stance", "shared", "shared", "swing", "unmeasured", "swing"]
    # A grounded run touching the reader's unmeasured frame (not a stance) is unmeasured too.
    state = contact_states(flags("100000"), flags("000011"), reader)
    assert state.tolist()[4:] == ["unmeasured", "unmeasured"]


def test_every_state_is_one_of_the_four():
    rng = np.random.default_rng(7)
    state = contact_states(rng.random(50) < 0.4, rng.random(50) < 0.5)
    assert set(state.tolist()) <= set(CONTACT_STATES)


def test_a_resting_foot_is_on_the_ground_and_a_swinging_one_is_not():
    time = np.arange(60) / RATE
    # Rests 0.2 s, then swings at 2 m/s rising to 10 cm, then stands again from 0.45 s.
    x = np.clip(time - 0.2, 0.0, 0.25) * 2.0
    y = 0.08 + 0.1 * np.sin(np.pi * np.clip((time - 0.2) / 0.25, 0.0, 1.0))
    ankle = np.column_stack([x, y])
    ground = foot_on_ground(time, ankle + [0.15, -0.05], ankle)
    assert ground[:19].all() and ground[47:].all()
    assert not ground[22:44].any()


def test_low_but_fast_is_not_on_the_ground():
    # Mid-swing the foot passes low over the floor, but fast: not a foot on the ground.
    time = np.arange(20) / RATE
    ankle = np.column_stack([3.0 * time, np.full(20, 0.08)])
    assert not foot_on_ground(time, ankle + [0.15, -0.05], ankle).any()


def test_the_thresholds_are_the_documented_ones():
    time = np.arange(20) / RATE
    slow = 0.9 * GROUND_SPEED
    ankle = np.column_stack([slow * time, 0.08 + np.where(time < 0.1, 0.0, 1.1 * GROUND_HEIGHT)])
    ground = foot_on_ground(time, ankle + [0.15, 0.3], ankle)  # the mtp high: the ankle decides
    assert ground[1:9].all() and not ground[12:].any()


@pytest.mark.parametrize(
    ("strikes", "offs", "expected"),
    [
        ([0.02], [0.06], "0011111000"),  # strike to off, both included
        ([], [0.03], "1111000000"),  # an off without a strike: on the ground from the start
        ([0.07], [0.03], "1111000111"),  # a strike without an off after it: to the end
        # Foot strikes alone (no foot off in the file) say nothing of where a stance ends: the
        # kinematics decide (they used to put the foot on the ground to the end: issue 22).
        ([0.07], [], "0000000000"),
        ([0.05], [0.02], "1110011111"),
    ],
)
def test_the_files_events_put_the_foot_on_the_ground(strikes, offs, expected):
    time = np.arange(10) / RATE
    high = np.column_stack([4.0 * time, np.full(10, 0.5)])  # fast: kinematically in the air
    events = {"foot_strike": np.array(strikes), "foot_off": np.array(offs)}
    assert_array_equal(foot_on_ground(time, high, high, events=events), flags(expected))


def test_the_note_counts_the_frames_and_says_why():
    time = 3.41 + np.arange(6) / RATE
    state = np.array(["unmeasured", "unmeasured", "swing", "stance", "shared", "swing"])
    assert describe_states(time, state, "left") == (
        "not analysed (NaN in every output): 2 frames where the left foot is unmeasured (the "
        "foot is on the ground but no force plate measures it alone: frames 0–1; 3.41–3.42 s); "
        "1 frames where the left foot is shared (both feet are on one force plate: frames 4; "
        "3.45–3.45 s)"
    )
    assert describe_states(time, np.array(["swing"] * 6), "left") == ""


@pytest.mark.parametrize(("cutoff", "refused"), [(39.9, False), (40.1, True), (1e9, True)])
def test_a_cutoff_must_lie_below_four_tenths_of_the_rate(cutoff, refused):
    """At 100 Hz the limit is 40 Hz, whatever the rounding of the frame times."""
    from inducedgait.analysis.legs import load_trial, prepare_leg
    from inducedgait.core.options import Options
    from inducedgait.errors import InputError
    from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials

    trial = load_trial(walking_trials()[0])
    options = Options(body_mass=WALKING_BODY_MASS, cutoff=cutoff, allow_implausible=True)
    if refused:
        with pytest.raises(InputError, match=r"below 0.4 × the sampling rate \(40 Hz\)"):
            prepare_leg(trial, options)
    else:
        assert prepare_leg(trial, options).cutoff == cutoff


def test_a_grounded_run_touching_a_stance_is_its_edge_only_near_it():
    # On the ground by its kinematics for 0.2 s after the plate's stance ends: the first
    # STANCE_EDGE of it is the stance's edge (below the threshold), the rest the foot on the floor
    # beside the plate, never swing (issue 22 item 5).
    time = np.arange(40) / RATE
    active = (time >= 0.05) & (time < 0.15)
    grounded = (time >= 0.05) & (time < 0.35)
    state = contact_states(active, grounded, time=time)
    edge = (time >= 0.15) & (time <= 0.14 + STANCE_EDGE + 1e-9)
    assert_array_equal(state[edge], "swing")
    assert_array_equal(state[(time >= 0.15) & (time < 0.35) & ~edge], "unmeasured")
    assert_array_equal(state[time >= 0.35], "swing")


@pytest.mark.parametrize(
    ("source", "advice"),
    [
        ("walk.trc", "give --forces FILE.mot"),
        ("walk.c3d", "the C3D file needs its force plates"),
        ("walk.csv", "give grf_*, cop_* or contact with cop_* columns"),
    ],
)
def test_a_trial_without_forces_is_told_how_to_give_them_in_its_formats_terms(source, advice):
    from inducedgait.analysis.legs import _contact
    from inducedgait.io.trial import POINTS, Trial

    time = np.arange(5) / 100.0
    trial = Trial(time, {name: np.zeros((5, 2)) for name in POINTS}, source=source)
    active, (note,) = _contact(trial, 20.0)
    assert not active.any()
    assert note.endswith(
        f"to analyse those, {advice}"
        + (" (the OpenSim ground reactions recorded with it)" if source.endswith(".trc") else "")
    )
