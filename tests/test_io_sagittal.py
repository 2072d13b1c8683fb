"""Tests of the lab → sagittal frame functions (``io.sagittal``).

Expected rotations are written out by hand (rows: forward, up, right in lab coordinates); the
walks are synthetic: a pelvis at constant speed, feet that stand still (over ground) or move
back at belt speed (treadmill) while down and swing forward in between.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal

from inducedgait.errors import InputError
from inducedgait.io.sagittal import (
    AXES,
    axis_vector,
    describe_rotation,
    progression_axis,
    sagittal_rotation,
    to_sagittal,
    vertical_axis,
)

PAIRS = [(p, v) for p, v in itertools.product(AXES, AXES) if p[1] != v[1]]
RATE = 100.0


def test_axis_vectors():
    assert_array_equal(axis_vector("+x"), [1.0, 0.0, 0.0])
    assert_array_equal(axis_vector("-z"), [0.0, 0.0, -1.0])
    with pytest.raises(InputError, match=r"axis must be one of \+x, -x, \+y, -y, \+z, -z, got 'y'"):
        axis_vector("y")


def test_walking_along_minus_y_with_z_up():
    # Facing −y with z up, the subject's right is −x of the lab.
    expected = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])
    assert_array_equal(sagittal_rotation("-y", "+z"), expected)
    assert_array_equal(to_sagittal(np.array([-0.1, -2.0, 0.9]), expected), [2.0, 0.9, 0.1])


def test_opensim_ground_needs_no_rotation():
    assert_array_equal(sagittal_rotation("+x", "+y"), np.eye(3))


@pytest.mark.parametrize(("progression", "vertical"), PAIRS)
def test_every_rotation_is_proper_and_maps_the_axes(progression, vertical):
    rotation = sagittal_rotation(progression, vertical)
    assert_allclose(rotation @ rotation.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(rotation) == pytest.approx(1.0)
    assert_array_equal(rotation @ axis_vector(progression), [1.0, 0.0, 0.0])
    assert_array_equal(rotation @ axis_vector(vertical), [0.0, 1.0, 0.0])


def test_the_same_axis_twice_is_an_error():
    with pytest.raises(InputError, match="progression -z and vertical \\+z are the same axis"):
        sagittal_rotation("-z", "+z")


@given(
    st.sampled_from(PAIRS),
    st.lists(st.floats(-10, 10), min_size=3, max_size=3),
)
def test_to_sagittal_keeps_lengths_and_is_undone_by_the_transpose(pair, vector):
    rotation = sagittal_rotation(*pair)
    v = np.array(vector)
    w = to_sagittal(v, rotation)
    assert_allclose(np.linalg.norm(w), np.linalg.norm(v), rtol=1e-12, atol=1e-12)
    assert_allclose(w @ rotation, v, atol=1e-12)


def test_describe_rotation():
    assert describe_rotation("-y", "+z") == (
        "progression along -y of the lab, vertical +z: rotated to x = lab -y, y = lab +z "
        "(z = lab -x, to the right)"
    )
    assert describe_rotation("+x", "+y") == (
        "progression along +x of the lab, vertical +y: the lab is already x forward, y up"
    )


@pytest.mark.parametrize(
    ("up", "expected"),
    [([0.1, 0.05, 1.4], "+z"), ([0.1, 1.4, -0.2], "+y"), ([0.0, 0.3, -1.4], "-z")],
)
def test_vertical_axis(up, expected):
    vectors = np.tile(up, (5, 1)) + np.linspace(-0.01, 0.01, 5)[:, None]
    assert vertical_axis(vectors) == expected


def test_vertical_axis_refuses_short_and_slanted_vectors():
    with pytest.raises(InputError, match=r"shoulder − ankle is 0.0014 m long in the median frame"):
        vertical_axis(np.tile([0.0, 0.0, 0.0014], (3, 1)), source="walk.c3d")
    with pytest.raises(InputError, match=r"points 45° away from the nearest lab axis \(\+y\)"):
        vertical_axis(np.tile([0.0, 1.0, 1.0], (3, 1)))


def test_a_refusal_of_the_vertical_says_in_which_frames_it_holds():
    # Frames 0-5 (0.00-0.05 s) and 9 short, the others a metre: the median is short.
    time = np.arange(10) / 100
    up = np.tile([0.0, 0.0, 0.01], (10, 1))
    up[6:9] = [0.0, 0.0, 1.0]
    with pytest.raises(InputError) as caught:
        vertical_axis(up, time=time)
    assert "; shorter than 0.3 m in 7 of 10 frames (0.000–0.050 s, 0.090 s; --start, --end " in (
        str(caught.value)
    )
    # Slanted in every frame: no interval helps.
    with pytest.raises(InputError) as caught:
        vertical_axis(np.tile([0.0, 1.0, 1.0], (4, 1)), time=time[:4])
    assert "more than 30° off every axis, in every frame (0.000–0.030 s)" in str(caught.value)
    # A metre long in every frame but pointing every way (a damaged file): the median cancels.
    scattered = np.vstack([np.eye(3), -np.eye(3)])
    with pytest.raises(InputError) as caught:
        vertical_axis(scattered, time=time[:6])
    assert "m); longer in 6 of 6 frames, but pointing every way (their median cancels)" in str(
        caught.value
    )


def walk(
    time: np.ndarray, direction: np.ndarray, *, belt: float = 0.0, speed: float = 1.2
) -> tuple[np.ndarray, list[np.ndarray], list[np.ndarray]]:
    """Pelvis, two ankles and their heel→toe vectors in a z-up lab, walking along `direction`.

    Over ground (belt 0) the pelvis moves at `speed` and the feet stand still for 60 % of each
    1 s stride; on a treadmill the pelvis stays and the feet move back at `belt` while down.
    """
    up = np.array([0.0, 0.0, 1.0])
    pelvis_speed = speed if belt == 0.0 else 0.0
    pelvis = np.outer(pelvis_speed * time, direction) + 0.95 * up
    ankles, pointing = [], []
    for delay in (0.0, 0.5):
        phase = (time + delay) % 1.0
        down = phase < 0.6
        # Along the walk: still (over ground) or back at belt speed while down; in swing fast
        # enough forward to cover a stride (over ground) or undo the belt (treadmill).
        if belt:
            along_velocity = np.where(down, -belt, 0.6 * belt / 0.4)
        else:
            along_velocity = np.where(down, 0.0, speed * 1.0 / 0.4)
        along = np.cumsum(along_velocity) / RATE
        height = np.where(down, 0.08, 0.08 + 0.05 * np.sin(np.pi * (phase - 0.6) / 0.4))
        ankles.append(np.outer(along, direction) + height[:, None] * up)
        pointing.append(np.tile(0.2 * direction, (len(time), 1)))
    return pelvis, ankles, pointing


@pytest.mark.parametrize("axis", ["+x", "-x", "+y", "-y"])
def test_progression_over_ground_follows_the_pelvis(axis):
    time = np.arange(200) / RATE
    pelvis, ankles, pointing = walk(time, axis_vector(axis))
    found, how = progression_axis(time, pelvis, ankles, pointing, "+z")
    assert found == axis
    assert how == "the pelvis moves 1.20 m/s over ground (0° off the axis)"


@pytest.mark.parametrize("axis", ["+x", "-y"])
def test_progression_on_a_treadmill_is_against_the_feet(axis):
    time = np.arange(250) / RATE
    pelvis, ankles, pointing = walk(time, axis_vector(axis), belt=1.1)
    found, how = progression_axis(time, pelvis, ankles, pointing, "+z")
    assert found == axis
    assert how.startswith("treadmill: the pelvis moves 0.00 m/s, the feet move backwards at 1.10")


def test_progression_when_standing_is_where_the_feet_point():
    time = np.arange(50) / RATE
    still = np.tile([0.0, 0.0, 0.95], (50, 1))
    feet = [np.tile([0.0, 0.0, 0.08], (50, 1))] * 2
    pointing = [np.tile([0.01, -0.2, -0.05], (50, 1))] * 2
    found, how = progression_axis(time, still, feet, pointing, "+z")
    assert found == "-y"
    assert how.startswith("standing: the pelvis moves 0.00 m/s, the feet 0.00 m/s")


def test_no_cue_at_all_is_an_error():
    time = np.arange(50) / RATE
    still = np.tile([0.0, 0.0, 0.95], (50, 1))
    with pytest.raises(InputError) as caught:
        progression_axis(time, still, [still * 0], [np.zeros((50, 3))], "+z", source="s.c3d")
    assert str(caught.value) == (
        "s.c3d: cannot tell the direction of progression: the pelvis moves 0.00 m/s, the feet "
        "0.00 m/s, and the feet do not point anywhere; give the progression axis (e.g. "
        "progression='+x')"
    )


def test_a_diagonal_walk_is_an_error():
    time = np.arange(200) / RATE
    pelvis, ankles, pointing = walk(time, np.array([1.0, 1.0, 0.0]) / np.sqrt(2))
    with pytest.raises(InputError, match=r"progression lies 45° off the nearest lab axis"):
        progression_axis(time, pelvis, ankles, pointing, "+z")
