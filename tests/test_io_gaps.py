"""Tests of gap detection and filling (``io.gaps``).

Expected values: a not-a-knot cubic spline reproduces a cubic polynomial exactly, so gaps cut
into cubic trajectories must come back to rounding; the runs and messages are written by hand.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal

from inducedgait.errors import InputError
from inducedgait.io.gaps import fill_gaps, find_runs, frame_ranges, missing_samples

RATE = 100.0


def cubic(n_frames: int = 40) -> tuple[np.ndarray, np.ndarray]:
    """Time and a trajectory whose coordinates are cubic polynomials of time (m)."""
    t = np.arange(n_frames) / RATE
    return t, np.column_stack([0.2 + 1.1 * t - 0.4 * t**3, 0.1 + 0.3 * t**2, 0.05 - t + t**3])


def test_missing_samples_are_nan_inf_or_all_zero():
    positions = np.array(
        [[1.0, 2.0, 3.0], [np.nan, 2.0, 3.0], [0.0, 0.0, 0.0], [0.0, 2.0, 0.0], [1.0, np.inf, 0.0]]
    )
    assert_array_equal(missing_samples(positions), [False, True, True, False, True])


def test_find_runs_and_frame_ranges():
    flags = np.array([True, True, False, True, False, False, True])
    assert find_runs(flags) == [(0, 1), (3, 3), (6, 6)]
    assert find_runs(np.zeros(4, dtype=bool)) == []
    assert frame_ranges(find_runs(flags), offset=10) == "10–11, 13, 16"


@given(st.lists(st.booleans(), max_size=60))
def test_runs_rebuild_the_flags(flags):
    flags = np.array(flags, dtype=bool)
    rebuilt = np.zeros(len(flags), dtype=bool)
    for first, last in find_runs(flags):
        rebuilt[first : last + 1] = True
    assert_array_equal(rebuilt, flags)


def test_a_cubic_is_filled_exactly_and_noted():
    t, truth = cubic()
    holed = truth.copy()
    holed[10:16] = np.nan
    holed[25:27] = 0.0
    filled, notes = fill_gaps(t, {"RANK": holed})
    # Not-a-knot splines reproduce cubics: only rounding remains.
    assert_allclose(filled["RANK"], truth, atol=1e-12)
    assert notes == (
        "filled marker gaps of at most 10 frames by cubic spline: RANK frames 10–15, 25–26",
    )


def test_the_input_is_not_modified_and_valid_samples_are_kept():
    t, truth = cubic()
    holed = truth.copy()
    holed[5:8] = np.nan
    before = holed.copy()
    filled, _ = fill_gaps(t, {"RANK": holed})
    assert_array_equal(holed, before)
    valid = np.isfinite(before).all(axis=1)
    assert_array_equal(filled["RANK"][valid], before[valid])


def test_complete_markers_give_no_note():
    t, truth = cubic()
    filled, notes = fill_gaps(t, {"RANK": truth})
    assert_array_equal(filled["RANK"], truth)
    assert notes == ()


def test_a_long_gap_of_a_required_marker_names_marker_and_frames():
    t, truth = cubic()
    truth[10:22] = np.nan
    with pytest.raises(InputError) as caught:
        fill_gaps(t, {"RKNE": truth}, source="walk.c3d", frame_offset=100)
    assert caught.value.frame == 110
    assert str(caught.value) == (
        "walk.c3d: frame 110: marker RKNE has a gap of 12 frames (frames 110–121, 0.1–0.21 s), "
        "longer than max_gap = 10; raise max_gap or trim the trial (--start/--end)"
    )


def test_max_gap_zero_fills_nothing():
    t, truth = cubic()
    truth[10] = np.nan
    with pytest.raises(InputError, match=r"gap of 1 frames .* longer than max_gap = 0"):
        fill_gaps(t, {"RKNE": truth}, max_gap=0)


def test_a_gap_at_the_start_suggests_start():
    t, truth = cubic()
    truth[:3] = np.nan
    with pytest.raises(InputError) as caught:
        fill_gaps(t, {"RTOE": truth}, source="walk.c3d")
    assert str(caught.value) == (
        "walk.c3d: frame 0: marker RTOE is missing at the start of the trial (frames 0–2, "
        "0–0.02 s): a spline cannot fill it; trim the trial (--start 0.03)"
    )


def test_a_gap_at_the_end_suggests_end():
    t, truth = cubic()
    truth[-2:] = 0.0
    with pytest.raises(InputError) as caught:
        fill_gaps(t, {"RTOE": truth}, source="walk.c3d")
    assert str(caught.value).endswith(
        "marker RTOE is missing at the end of the trial (frames 38–39, 0.38–0.39 s): a spline "
        "cannot fill it; trim the trial (--end 0.37)"
    )


def test_a_marker_never_seen_is_an_error():
    t, truth = cubic()
    truth[:] = np.nan
    with pytest.raises(InputError, match=r"^walk.c3d: marker RSHO has no valid sample$"):
        fill_gaps(t, {"RSHO": truth}, source="walk.c3d")


def test_an_optional_marker_keeps_its_long_gaps_as_nan_and_says_so():
    t, truth = cubic()
    holed = truth.copy()
    holed[:2] = np.nan
    holed[10:12] = np.nan
    holed[20:35] = np.nan
    filled, notes = fill_gaps(t, {"LHEE": holed, "RANK": truth}, required={"RANK"})
    assert np.isnan(filled["LHEE"][[0, 1, *range(20, 35)]]).all()
    assert_allclose(filled["LHEE"][10:12], truth[10:12], atol=1e-12)
    assert notes == (
        "filled marker gaps of at most 10 frames by cubic spline: LHEE frames 10–11",
        "marker samples left missing (gap too long, or at the start or end), not used there: "
        "LHEE frames 0–1, 20–34",
    )
