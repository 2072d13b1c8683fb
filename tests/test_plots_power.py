"""Power figure: the plotted parts add up to the segment power, the muscle line is Σ joint power."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import inducedgait
from inducedgait import InputError
from inducedgait.plots import power_figure, power_split

PARTS = ["hat_horizontal", "hat_vertical", "hat_rotational", "leg"]
# Sums of a few float64 products of size ≤ 100 W: 1e-9 W is round-off, far below a pixel.
ATOL = 1e-9


@pytest.fixture(scope="module")
def result():
    return inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0)


def line(ax, gid):
    (found,) = [item for item in ax.get_lines() if item.get_gid() == gid]
    return found


def test_split_multiplies_the_stored_numbers(result):
    # The example's foot is at rest (no power); give it some so that the leg sum must hold it.
    result = result.copy(deep=True)
    result["power_linear"] = result.power_linear + (result.segment == "foot") * 1.0
    split = power_split(result)
    i_hat = list(result.segment.values).index("hat")
    mass = result.segment_mass.values[i_hat]
    inertia = result.segment_inertia.values[i_hat]
    a = result.acceleration.values[:, :, i_hat, :]  # (time, source, component)
    v = result.com_velocity.values[:, i_hat, :]  # (time, component)
    alpha = result.angular_acceleration.values[:, :, i_hat]
    omega = result.angular_velocity.values[:, i_hat]
    assert_allclose(split.hat_horizontal.values, mass * a[..., 0] * v[:, None, 0], atol=ATOL)
    assert_allclose(split.hat_vertical.values, mass * a[..., 1] * v[:, None, 1], atol=ATOL)
    assert_allclose(split.hat_rotational.values, inertia * alpha * omega[:, None], atol=ATOL)
    leg = result.power_linear.values + result.power_angular.values
    assert_allclose(split.leg.values, np.delete(leg, i_hat, axis=2).sum(axis=2), atol=ATOL)
    assert_allclose(split.muscle.values, result.joint_power.values.sum(axis=1), atol=ATOL)
    assert split.hat_vertical.dims == ("time", "source")
    assert split.hat_vertical.attrs["units"] == "W"


def test_plotted_parts_sum_to_each_sources_segment_power(result):
    figure = power_figure(result)
    sources = list(result.source.values)
    axes = [ax for ax in figure.axes if ax.get_visible()]
    assert len(axes) == len(sources)
    segments = (result.power_linear + result.power_angular).sum("segment")
    for ax, source in zip(axes, sources, strict=True):
        parts = sum(line(ax, gid).get_ydata() for gid in PARTS)
        # independent: the pipeline's m a·v + I α ω summed over all four segments
        assert_allclose(parts, segments.sel(source=source).values, atol=ATOL)
        assert_allclose(line(ax, "segments").get_ydata(), parts, atol=ATOL)
        assert_allclose(line(ax, "hat_horizontal").get_xdata(), result.time.values)
        assert ax.get_ylabel() in ("power (W)", "")
    assert axes[0].get_ylabel() == "power (W)"
    assert "(s)" in axes[-1].get_xlabel()


def test_muscle_line_is_the_joint_power(result):
    figure = power_figure(result, ["gravity", "knee", "total"])
    gravity, knee, total = figure.axes[:3]
    assert_allclose(line(total, "muscle").get_ydata(), result.joint_power.sum("joint").values)
    assert_allclose(line(knee, "muscle").get_ydata(), result.joint_power.sel(joint="knee").values)
    assert [item.get_gid() for item in gravity.get_lines()].count("muscle") == 0
    # the power identity: a joint moment's segment powers add up to its joint power (the
    # example's differentiation error is a few W at most against peaks of ~50 W)
    assert_allclose(line(knee, "segments").get_ydata(), line(knee, "muscle").get_ydata(), atol=3.0)


def test_panels_titled_and_shared(result):
    figure = power_figure(result, ["ankle", "hip"])
    assert [ax.get_title() for ax in figure.axes] == ["ankle moment", "hip moment"]
    assert figure.axes[0].get_ylim() == figure.axes[1].get_ylim()
    labels = [text.get_text() for text in figure.legends[0].get_texts()]
    assert labels[:4] == [
        r"HAT horizontal $m\,a_x v_x$",
        r"HAT vertical $m\,a_y v_y$",
        r"HAT rotational $I\,\alpha\,\omega$",
        "leg (foot + shank + thigh)",
    ]


def test_stance_is_shaded_where_the_foot_leaves_the_ground(result):
    swing = result.copy(deep=True)
    contact = swing.contact.values.copy()
    contact[200:] = False
    swing["contact"] = ("time", contact)
    (ax,) = power_figure(swing, "knee").axes
    (span,) = ax.patches
    assert_allclose(span.get_x(), 0.0)
    assert_allclose(span.get_width(), result.time.values[199])
    assert len(power_figure(result, "knee").axes[0].patches) == 0


def test_unknown_source_and_missing_hat_raise(result):
    with pytest.raises(InputError, match="unknown source 'soleus'"):
        power_figure(result, "soleus")
    with pytest.raises(InputError, match="no 'hat' segment"):
        power_split(result.sel(segment=["foot", "shank", "thigh"]))
