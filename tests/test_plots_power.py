"""Fig. 2: the parts add up to the segment power, Pm is the source's own, the gap is the check's."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import inducedgait
from inducedgait import InputError
from inducedgait.plots import power_figure, power_split
from inducedgait.results.validation import validation_summary

from .figures import data_under_legends, legends_outside_the_figure, texts_outside_the_figure

PARTS = ["hat_horizontal", "hat_vertical", "hat_rotational", "leg"]
# Sums of a few float64 products of size ≤ 100 W: 1e-9 W is round-off, far below a pixel.
ATOL = 1e-9


@pytest.fixture(scope="module")
def result():
    full = inducedgait.analyze(
        inducedgait.example_trial(), body_mass=70.0, muscles="soleus-gastrocnemius"
    )
    # The squat's foot never leaves the ground, a stance the record cuts at both ends and so
    # not judged: one complete stance, 0.5–3.5 s, for the checks.
    return full.assign(contact=full.contact & (full.time >= 0.5) & (full.time <= 3.5))


def line(ax, gid):
    (found,) = [item for item in ax.get_lines() if item.get_gid() == gid]
    return found


def panels(figure):
    return {ax.get_title(loc="left"): ax for ax in figure.axes if ax.get_visible()}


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
    assert split.hat_vertical.dims == ("time", "source")
    assert split.hat_vertical.attrs["units"] == "W"


def test_panels_are_the_muscles_then_the_joint_moments_then_the_rest_without_the_total(result):
    figure = power_figure(result)
    assert list(panels(figure)) == [
        "soleus",
        "gastrocnemius",
        "ankle moment",
        "knee moment",
        "hip moment",
        "gravity",
        "velocity-dependent",
    ]
    assert figure.get_figwidth() <= 10.0


def test_plotted_parts_sum_to_each_sources_segment_power(result):
    figure = power_figure(result)
    segments = (result.power_linear + result.power_angular).sum("segment")
    for name, ax in panels(figure).items():
        source = name.removesuffix(" moment").replace("velocity-dependent", "velocity")
        parts = sum(line(ax, gid).get_ydata() for gid in PARTS)
        # independent: the pipeline's m a·v + I α ω summed over all four segments
        assert_allclose(parts, segments.sel(source=source).values, atol=ATOL)
        assert_allclose(line(ax, "segments").get_ydata(), parts, atol=ATOL)
        assert_allclose(line(ax, "hat_horizontal").get_xdata(), result.time.values)


def test_a_muscles_pm_is_its_moments_times_the_relative_angular_velocities(result):
    ax = panels(power_figure(result, ["soleus", "knee", "gravity"]))
    omega = result.angular_velocity
    # soleus: half the ankle moment at the ankle alone (the paper's example)
    ankle = 0.5 * result.joint_moment.sel(joint="ankle")
    expected = ankle * (omega.sel(segment="foot") - omega.sel(segment="shank"))
    assert_allclose(line(ax["soleus"], "own").get_ydata(), expected.values, rtol=1e-12, atol=1e-9)
    knee = result.joint_moment.sel(joint="knee")
    expected = knee * (omega.sel(segment="shank") - omega.sel(segment="thigh"))
    assert_allclose(line(ax["knee moment"], "own").get_ydata(), expected.values, rtol=1e-12)
    assert [item.get_gid() for item in ax["gravity"].get_lines()].count("own") == 0
    # the power identity on a foot at rest: the sum lies on Pm (a few W of differentiation
    # error in the example against peaks of ~50 W)
    knee_panel = ax["knee moment"]
    assert_allclose(
        line(knee_panel, "segments").get_ydata(), line(knee_panel, "own").get_ydata(), atol=3.0
    )


def test_the_largest_difference_printed_is_the_checks_and_is_judged_against_20_w(result):
    broken = result.copy(deep=True)
    own = broken.source_power.values.copy()
    own[200, list(broken.source.values).index("soleus")] += 30.0
    broken["source_power"] = (("time", "source"), own)
    ax = panels(power_figure(broken, ["soleus", "gastrocnemius", "gravity"]))
    summary = validation_summary(broken)
    judged = summary[(summary.check == "power") & (summary.window == "after 100 ms")]
    for name in ("soleus", "gastrocnemius"):
        (text,) = [t for t in ax[name].texts if t.get_gid() == "check"]
        largest = float(judged[judged.source == name]["max"].max())
        assert f"{largest:.1f} W" in text.get_text()
    soleus = next(t for t in ax["soleus"].texts if t.get_gid() == "check").get_text()
    # worded as the check, not as the muscle: "power check: misses by 10.0 W (30.0 W)"
    largest = float(judged[judged.source == "soleus"]["max"].max())
    assert soleus == f"power check: misses by {largest - 20:.1f} W ({largest:.1f} W)"
    gastrocnemius = next(t for t in ax["gastrocnemius"].texts if t.get_gid() == "check")
    assert gastrocnemius.get_text().startswith("power check: within 20 W (largest ")
    assert list(ax["gravity"].texts) == []


def test_stance_and_the_first_100_ms_are_shaded(result):
    swing = result.copy(deep=True)
    contact = swing.contact.values.copy()
    contact[:100] = False
    swing["contact"] = ("time", contact)
    ax = panels(power_figure(swing, "knee"))["knee moment"]
    spans = [patch for patch in ax.patches]
    excluded = [patch for patch in spans if patch.get_gid() == "excluded"]
    (first,) = excluded
    step = 0.01
    # heel strike at 1.00 s: 1.00–1.09 s, half a frame wider each side
    assert_allclose(first.get_x(), 1.0 - step / 2)
    assert_allclose(first.get_width(), 0.1, atol=1e-9)
    labels = [text.get_text() for text in ax.figure.legends[0].get_texts()]
    assert "stance" in labels and "first 100 ms of stance: not judged" in labels


def test_frames_not_analysed_are_shaded_where_the_result_says_so(result):
    marked = result.assign(
        contact_state=("time", np.where(np.arange(401) < 50, "unmeasured", "stance"))
    )
    figure = power_figure(marked, "knee")
    labels = [text.get_text() for text in figure.legends[0].get_texts()]
    assert "not analysed (no plate measures the foot alone)" in labels


@pytest.mark.parametrize("sources", [["knee"], ["knee", "gravity"], None])
def test_no_legend_covers_a_line_or_leaves_the_figure(result, sources):
    figure = power_figure(result, sources)
    assert data_under_legends(figure) == 0
    assert legends_outside_the_figure(figure) == []


def test_the_checks_above_the_panels_stay_inside_the_figure(result):
    broken = result.copy(deep=True)
    own = broken.source_power.values.copy()
    own[200] += 123.4  # every check fails with a three-digit difference: the longest text
    broken["source_power"] = (("time", "source"), own)
    figure = power_figure(broken)
    assert len(figure.axes) >= 3  # a third column, at the figure's right edge
    assert [t for ax in figure.axes for t in ax.texts if t.get_gid() == "check"]
    assert texts_outside_the_figure(figure) == []


def test_unknown_source_and_missing_hat_raise(result):
    with pytest.raises(InputError, match="unknown source 'elbow'"):
        power_figure(result, "elbow")
    with pytest.raises(InputError, match="no 'hat' segment"):
        power_split(result.sel(segment=["foot", "shank", "thigh"]))


def test_in_the_two_legged_model_the_other_leg_is_a_part_of_the_sum():
    from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials

    right, left = walking_trials(strides=1)
    result = inducedgait.analyze(
        right, body_mass=WALKING_BODY_MASS, contralateral=left, model_kind="bilateral"
    )
    ax = panels(power_figure(result, ["knee"]))["knee moment"]
    segments = (result.power_linear + result.power_angular).sum("segment").sel(source="knee")
    parts = sum(line(ax, gid).get_ydata() for gid in [*PARTS, "other_leg"])
    assert_allclose(parts, segments.values, atol=ATOL)
    assert_allclose(line(ax, "segments").get_ydata(), segments.values, atol=ATOL)


def test_on_a_trial_with_gait_cycles_the_power_is_drawn_on_0_to_100_percent_of_each():
    from inducedgait.plots.style import analysed_cycles
    from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials

    right, _ = walking_trials()
    walk = inducedgait.analyze(right, body_mass=WALKING_BODY_MASS, cutoff=None)
    cycles = analysed_cycles(walk)
    assert len(cycles) == 1  # 2.2 s: two stances, one cycle from heel strike to heel strike
    ax = panels(power_figure(walk, ["ankle", "gravity"]))["ankle moment"]
    assert ax.get_xlabel() == "% of the gait cycle"
    assert ax.get_xlim() == (0.0, 100.0)
    # the cycle's line is the table's power over that cycle, on its own %
    a, b, _, _ = cycles[0]
    time = walk.time.values
    inside = (time >= a - 1e-9) & (time <= b + 1e-9)
    expected = power_split(walk)["hat_horizontal"].sel(source="ankle").values[inside]
    assert_allclose(line(ax, "hat_horizontal").get_ydata(), expected)
    assert_allclose(line(ax, "hat_horizontal").get_xdata(), 100 * (time[inside] - a) / (b - a))
    # the swing without the other leg is hatched: the HAT has no support there
    assert [p.get_gid() for p in ax.patches].count("unsupported") == 1


def test_several_cycles_are_drawn_thin_with_their_mean_on_top():
    from matplotlib.figure import Figure

    from inducedgait.plots.style import CycleAxis, plot_cycles

    ax = Figure().subplots()
    values = np.array([0.0, 2.0, 4.0, 1.0, 3.0, 5.0])
    percent = np.array([0.0, 50.0, 100.0])
    axis = CycleAxis([np.arange(3), np.arange(3, 6)], [percent, percent], 60.0, 9.0, [], [])
    plot_cycles(ax, axis, values, color="k", linewidth=2.0, gid="mean")
    thin = [item for item in ax.get_lines() if item.get_gid() != "mean"]
    assert [item.get_ydata().tolist() for item in thin] == [[0.0, 2.0, 4.0], [1.0, 3.0, 5.0]]
    mean = line(ax, "mean")
    # the mean of the two cycles on every 1 %: at 0, 50 and 100 % the mean of the samples
    assert_allclose(
        np.interp([0.0, 50.0, 100.0], mean.get_xdata(), mean.get_ydata()), [0.5, 2.5, 4.5]
    )
