"""analyze(): the seam between readers and core, on the synthetic example and on bad options."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from inducedgait import InputError, analyze, example_trial, tables
from inducedgait.io.example import example_model

BODY_MASS = 70.0


@pytest.fixture(scope="module")
def trial():
    return example_trial()


@pytest.fixture(scope="module")
def result(trial):
    return analyze(trial, body_mass=BODY_MASS, cutoff=None)


def test_dataset_layout_and_units(result, trial):
    assert result.acceleration.dims == ("time", "source", "segment", "component")
    assert result.source.values.tolist() == ["gravity", "velocity", "ankle", "knee", "hip", "total"]
    assert result.segment.values.tolist() == ["foot", "shank", "thigh", "hat"]
    assert result.joint.values.tolist() == ["ankle", "knee", "hip", "ground"]
    for name, units in (
        ("acceleration", "m/s^2"),
        ("angular_acceleration", "rad/s^2"),
        ("reaction_force", "N"),
        ("power_linear", "W"),
        ("power_angular", "W"),
    ):
        assert result[name].attrs["units"] == units
    assert_allclose(result.time, trial.time)


def test_total_reproduces_the_measured_motion_of_a_consistent_trial(result, trial):
    # The example is exactly consistent (foot at rest, moments from its exact accelerations), so
    # the total induced motion is the measured one, up to the O(h⁴) spline derivatives of the
    # analysis (h = 10 ms): ≤ 1e-3 m/s² and 1e-2 rad/s² against values of ~1 and ~10.
    total = result.sel(source="total")
    assert_allclose(total.acceleration, result.com_acceleration, atol=1e-3)
    assert_allclose(total.angular_acceleration, result.measured_angular_acceleration, atol=1e-2)
    # … and the induced ground reaction is the measured one: ~1e-3 of ~600 N.
    grf = trial[["grf_x", "grf_y"]].to_numpy()
    assert_allclose(total.reaction_force.sel(joint="ground"), grf, atol=0.5)


def test_passing_the_model_object_gives_the_same_numbers(result, trial):
    again = analyze(trial, example_model(), cutoff=None)
    # Winter's table from the trial's mean lengths equals the example's model to ~1e-16
    # relative; near-zero entries (~1e-13 m/s²) then differ by round-off only.
    assert_allclose(again.acceleration, result.acceleration, rtol=1e-10, atol=1e-10)


def test_without_moments_only_gravity_and_velocity_and_a_note(trial):
    bare = analyze(trial.drop(columns=["m_ankle", "m_knee", "m_hip"]), body_mass=BODY_MASS)
    assert bare.source.values.tolist() == ["gravity", "velocity", "total"]
    assert any("m_ankle" in note for note in bare.attrs["notes"])


def test_without_force_data_the_foot_is_free_and_says_so(trial):
    swing = analyze(trial.drop(columns=["grf_x", "grf_y", "cop_x", "cop_y"]), body_mass=70.0)
    assert not swing.contact.any()
    assert_allclose(swing.reaction_force.sel(joint="ground"), 0.0, atol=0)
    assert any("swing" in note for note in swing.attrs["notes"])


def test_contact_threshold_decides_stance(trial):
    high = analyze(trial, body_mass=BODY_MASS, contact_threshold=1e4)
    assert not high.contact.any()


def test_tables_are_tidy_one_row_per_frame_source_item(result):
    frames = tables(result)
    n = result.sizes["time"] * result.sizes["source"]
    accelerations = frames["induced_accelerations.csv"]
    assert accelerations.shape == (n * 4, 6)
    assert frames["reactions.csv"].shape == (n * 4, 5)
    assert frames["power.csv"].shape == (n * 4, 5)
    row = accelerations.iloc[4 * 3 + 2]  # frame 0, source ankle, segment thigh
    assert (row["source"], row["segment"]) == ("knee", "thigh")
    expected = result.acceleration.sel(source="knee", segment="thigh")[0]
    assert_allclose([row["ax"], row["ay"]], expected)


@pytest.mark.parametrize(
    ("options", "match"),
    [
        ({"body_mass": 70.0, "model": example_model()}, "not both"),
        ({}, "--body-mass"),
        ({"body_mass": -3.0}, "positive"),
        ({"body_mass": 70.0, "cutoff": 45.0}, "0.4"),
        ({"body_mass": 70.0, "contact_threshold": -1.0}, ">= 0"),
        ({"body_mass": 70.0, "cutoff": float("nan")}, "number"),
    ],
)
def test_bad_options(trial, options, match):
    with pytest.raises(InputError, match=match):
        analyze(trial, **options)


def test_a_dropped_frame_is_refused(trial):
    uneven = trial.drop(index=100).reset_index(drop=True)
    with pytest.raises(InputError) as info:
        analyze(uneven, body_mass=BODY_MASS)
    assert (info.value.column, info.value.frame) == ("time", 100)


def test_a_stance_frame_without_cop_names_the_frame(trial):
    holed = trial.copy()
    holed.loc[37, ["cop_x", "cop_y"]] = np.nan
    with pytest.raises(InputError) as info:
        analyze(holed, body_mass=BODY_MASS)
    assert (info.value.column, info.value.frame) == ("cop_x", 37)
    assert "<DataFrame>" in str(info.value)


def test_the_input_frame_is_not_modified(trial):
    before = trial.copy()
    analyze(trial, body_mass=BODY_MASS)
    pd.testing.assert_frame_equal(trial, before)


def test_joint_power_is_moment_times_relative_angular_velocity(result):
    # Independent of the engine: M_knee (omega_shank - omega_thigh) from the stored inputs.
    omega = result.angular_velocity
    expected = result.joint_moment.sel(joint="knee") * (
        omega.sel(segment="shank") - omega.sel(segment="thigh")
    )
    assert_allclose(result.joint_power.sel(joint="knee"), expected, rtol=1e-12)
    assert_allclose(result.joint_power.sel(joint="ground"), 0.0, atol=0)


def test_for_a_consistent_trial_muscle_power_equals_the_summed_segment_power(result):
    # The foot is at rest (no ground work), so the joint moments' power is the power they
    # deliver to the segments: the paper's check (b), here to the spline's accuracy.
    moments = ["ankle", "knee", "hip"]
    segments = (result.power_linear + result.power_angular).sel(source=moments).sum(
        ["source", "segment"]
    )
    muscles = result.joint_power.sel(joint=moments).sum("joint")
    assert_allclose(segments, muscles, atol=0.05)
