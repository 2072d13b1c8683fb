"""Filtering, differentiation and segment kinematics against closed forms."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from numpy.testing import assert_allclose, assert_array_equal

from inducedgait.core.kinematics import (
    _unwrap,
    differentiate,
    first_and_second_derivative,
    lowpass,
    run_velocity,
    segment_kinematics,
)
from inducedgait.core.model import WINTER_2009, one_leg_model, winter_segments

MODEL = one_leg_model(winter_segments(70.0, dict.fromkeys(WINTER_2009, 0.4)))


def test_differentiate_is_exact_for_parabolas_on_uneven_time_ends_included():
    time = np.array([0.0, 0.07, 0.15, 0.2, 0.31, 0.4])
    values = 3.0 * time**2 - 2.0 * time + 1.0
    # Second-order differences are exact for a parabola; 1e-12 is round-off on values ~1.
    assert_allclose(differentiate(values, time), 6.0 * time - 2.0, atol=1e-12)


@pytest.mark.parametrize(
    ("order", "exact"), [(1, lambda t: 3 * np.cos(3 * t)), (2, lambda t: -9 * np.sin(3 * t))]
)
def test_derivative_error_at_the_ends_falls_at_least_with_h_squared(order, exact):
    errors = []
    for n in (51, 101):
        time = np.linspace(0.0, 1.0, n)
        error = np.abs(differentiate(np.sin(3 * time), time, order) - exact(time))
        errors.append(max(error[:3].max(), error[-3:].max()))
    # Halving h divides an O(h²) error by about 4; finite differences applied twice are O(h)
    # next to the ends (a factor 2).
    assert errors[0] / errors[1] > 3.5
    assert errors[1] < 1e-4


@pytest.mark.parametrize("n_frames", [5, 40])
def test_both_derivatives_from_one_fit_are_those_of_differentiate_to_the_bit(n_frames):
    rng = np.random.default_rng(7)
    time = np.cumsum(rng.uniform(0.005, 0.015, n_frames))
    values = rng.standard_normal((n_frames, 3, 2))
    first, second = first_and_second_derivative(values, time)
    # Equal to the last bit (CSV files print the shortest exact repr), signed zeros included.
    for derivative, order in ((first, 1), (second, 2)):
        expected = differentiate(values, time, order)
        assert_array_equal(derivative, expected)
        assert_array_equal(np.signbit(derivative), np.signbit(expected))


def test_lowpass_is_minus_3_db_at_the_cutoff_after_the_double_pass():
    rate, cutoff = 100.0, 6.0
    time = np.arange(4000) / rate
    filtered = lowpass(np.sin(2 * np.pi * cutoff * time), rate, cutoff)
    middle = filtered[1000:-1000]
    amplitude = np.sqrt(2.0 * np.mean(middle**2))
    # Without the correction of the cutoff the double pass would give 0.5 here.
    assert_allclose(amplitude, 1 / np.sqrt(2.0), rtol=2e-3)


def test_lowpass_keeps_a_straight_line_to_the_ends():
    time = np.arange(50) / 100.0
    line = 0.3 + 1.2 * time
    # Odd reflection at the ends keeps a line unchanged: only round-off remains.
    assert_allclose(lowpass(line, 100.0, 6.0), line, atol=1e-9)


def rotating_foot(time, omega, com_offset=0.0):
    model = one_leg_model(
        {
            "foot": (1.0, 0.4, 0.01, com_offset),
            "shank": (3.0, 0.43, 0.05),
            "thigh": (7.0, 0.43, 0.1),
            "hat": (40.0, 0.6, 2.0),
        }
    )
    angle = omega * time
    spin = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    still = np.zeros((time.size, 2))
    points = {
        "ankle": still + [1.0, 0.1],
        "mtp": [1.0, 0.1] + 0.2 * spin,
        "knee": still + [1.0, 0.5],
        "hip": still + [1.0, 0.9],
        "shoulder": still + [1.0, 1.4],
    }
    return model, points, angle


def test_segment_kinematics_of_a_spinning_foot_with_offset_com():
    time = np.linspace(0.0, 2.0, 401)
    model, points, angle = rotating_foot(time, omega=2.0, com_offset=0.03)
    kinematics = segment_kinematics(model, time, points, cutoff=None)
    # CoM at 0.08 m along and 0.03 m to the left of the axis: radius vector (0.08, 0.03) turned.
    radius = np.array([0.08, 0.03])
    c, s = np.cos(angle), np.sin(angle)
    com = np.stack([c * radius[0] - s * radius[1], s * radius[0] + c * radius[1]], 1)
    assert_allclose(kinematics.com[:, 0], com + [1.0, 0.1], atol=1e-12)
    # The angle keeps going past ±pi (unwrapped).
    assert_allclose(kinematics.angle[:, 0], angle, atol=1e-12)
    # A spline reproduces the linear angle exactly; the CoM circle (h = 5 ms, w h = 0.01) to
    # O(h⁴) or better: errors ~ w⁵ h⁴ r ≈ 1e-8 m/s, w⁶ h⁴ r ≈ 1e-7 m/s² at the ends.
    assert_allclose(kinematics.omega[:, 0], 2.0, atol=1e-9)
    assert_allclose(kinematics.alpha[:, 0], 0.0, atol=1e-7)
    velocity = 2.0 * np.stack([-com[:, 1], com[:, 0]], 1)
    assert_allclose(kinematics.com_velocity[:, 0], velocity, atol=1e-6)
    assert_allclose(kinematics.com_acceleration[:, 0], -4.0 * com, atol=1e-5)
    assert_allclose(kinematics.joint_position[:, 1], points["knee"])


@settings(max_examples=25, deadline=None)
@given(st.floats(-5, 5), st.floats(-5, 5), st.sampled_from([None, 6.0]))
def test_translating_every_point_changes_no_velocity(dx, dy, cutoff):
    time = np.linspace(0.0, 1.0, 101)
    model, points, _ = rotating_foot(time, omega=1.5)
    moved = {name: value + [dx, dy] for name, value in points.items()}
    a = segment_kinematics(model, time, points, cutoff)
    b = segment_kinematics(model, time, moved, cutoff)
    # Tolerances: round-off on coordinates up to 5 m, amplified by 1/h = 100 per derivative.
    assert_allclose(b.com, a.com + [dx, dy], atol=1e-10)
    assert_allclose(b.omega, a.omega, atol=1e-8)
    assert_allclose(b.com_velocity, a.com_velocity, atol=1e-8)


@pytest.mark.parametrize("cutoff", [None, 6.0])
def test_versions_on_a_sample_axis_are_each_the_trial_analysed_alone(cutoff):
    # Three versions of a walk (shifted points, other CoM positions) on a sample axis after
    # the frames: each version's kinematics as from its own call, to the last bit.
    from inducedgait.analysis.legs import load_trial
    from inducedgait.synthetic.walking import walking_trials

    trial = load_trial(walking_trials(strides=1)[0])
    rng = np.random.default_rng(4)
    points = {
        name: trial.points[name][:, None] + rng.normal(0.0, 0.01, (3, 2)) for name in MODEL.points
    }
    com = np.array([s.com for s in MODEL.segments]) + rng.normal(0.0, 0.02, (3, 4))
    offset = rng.normal(0.0, 0.01, (3, 4))
    together = segment_kinematics(MODEL, trial.time, points, cutoff, com=com, com_offset=offset)
    for s in range(3):
        alone_model = MODEL.__class__(
            tuple(
                seg.__class__(
                    seg.name,
                    seg.mass,
                    float(com[s, i]),
                    seg.inertia,
                    float(offset[s, i]),
                    seg.proximal,
                    seg.distal,
                )
                for i, seg in enumerate(MODEL.segments)
            ),
            MODEL.joints,
            MODEL.contacts,
        )
        alone = segment_kinematics(
            alone_model, trial.time, {n: v[:, s] for n, v in points.items()}, cutoff
        )
        for name in ("com", "com_velocity", "com_acceleration", "angle", "omega", "alpha"):
            assert_array_equal(getattr(together, name)[:, s], getattr(alone, name))
        assert_array_equal(together.joint_position[:, s], alone.joint_position)
        assert_array_equal(together.points["knee"][:, s], alone.points["knee"])


def test_run_velocity_differentiates_each_run_alone():
    # Two stances moving at 1 and -2 u/s, apart from each other and from zero between them, and
    # one run too short to have a velocity: the jumps between runs do not leak into them.
    time = np.arange(40) / 100.0
    values = np.zeros(40)
    active = np.zeros(40, dtype=bool)
    values[3:15], active[3:15] = 5.0 + 1.0 * time[3:15], True
    values[20:35], active[20:35] = -7.0 - 2.0 * time[20:35], True
    values[37:40], active[37:40] = 9.0, True
    expected = np.zeros(40)
    expected[3:15], expected[20:35] = 1.0, -2.0
    # A straight line passes the filter unchanged (its line is taken out) and the spline
    # exactly: round-off only.
    assert_allclose(run_velocity(values, time, active, 6.0), expected, atol=1e-9)
    assert_allclose(run_velocity(values, time, active, None), expected, atol=1e-9)


@given(
    steps=arrays(
        float,
        st.tuples(st.integers(1, 40), st.integers(1, 3)),
        elements=st.sampled_from([0.0, -0.0, 0.5, -0.5, 3.0, -3.0, 3.2, -3.2, np.pi, -np.pi]),
    )
)
@example(steps=np.array([[-0.0, 0.5], [-0.0, -0.5]]))  # -0.0 after the first frame: 0.0
def test_unwrap_gives_numpys_values_and_signs_of_zero(steps):
    angle = np.cumsum(steps, axis=0)  # steps below, at and above pi; runs of -0.0 stay -0.0
    expected = np.unwrap(angle, axis=0)
    unwrapped = _unwrap(angle)
    np.testing.assert_array_equal(unwrapped, expected)
    np.testing.assert_array_equal(np.signbit(unwrapped), np.signbit(expected))
