"""GRF figures: contributions add up to the plotted total; measured and model lines are the data."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

import inducedgait
from inducedgait import InputError
from inducedgait.plots import grf_check_figure, grf_figure, source_colors
from inducedgait.results.validation import validation_summary

from .figures import data_under_legends, legends_outside_the_figure

# Ground reactions of ~600 N summed over five sources: 1e-8 N is float64 round-off.
ATOL = 1e-8


@pytest.fixture(scope="module")
def result():
    full = inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0)
    # The squat's foot never leaves the ground, a stance the record cuts at both ends and so
    # not judged: one complete stance, 0.5–3.5 s, for the checks.
    return full.assign(contact=full.contact & (full.time >= 0.5) & (full.time <= 3.5))


def lines(ax, prefix):
    return [item for item in ax.get_lines() if (item.get_gid() or "").startswith(prefix)]


def line(ax, gid):
    (found,) = [item for item in ax.get_lines() if item.get_gid() == gid]
    return found


def test_contributions_sum_to_the_plotted_total_and_measured_is_the_force_plate(result):
    figure = grf_figure(result)
    vertical, horizontal = figure.axes
    ground = result.reaction_force.sel(joint="ground")
    colors = source_colors(result.source.values)
    for ax, component in ((vertical, "y"), (horizontal, "x")):
        contributions = lines(ax, "source:")
        # The muscles (default sources) split the joint moments: not drawn as contributions.
        parts = [*result.attrs["parts"], "total"]
        assert [c.get_gid() for c in contributions] == [
            f"source:{s}" for s in result.source.values if s not in parts
        ]
        for item in contributions:
            assert item.get_color() == colors[item.get_gid().removeprefix("source:")]
        total = line(ax, "total").get_ydata()
        assert_allclose(sum(c.get_ydata() for c in contributions), total, atol=ATOL)
        assert_allclose(total, ground.sel(source="total", component=component).values)
        measured = result.grf_measured.sel(component=component).values
        assert_allclose(line(ax, "measured").get_ydata(), measured)
        assert "(N)" in ax.get_ylabel()
    assert "vertical" in vertical.get_ylabel() and "horizontal" in horizontal.get_ylabel()
    weight = float(result.segment_mass.sum()) * float(result.attrs["gravity"])
    assert_allclose(line(vertical, "weight").get_ydata(), [weight, weight])
    assert "(s)" in horizontal.get_xlabel()


def test_without_force_data_there_is_no_measured_line(result):
    no_plate = result.copy(deep=True)
    no_plate["grf_measured"] = no_plate.grf_measured * np.nan
    figure = grf_figure(no_plate, ["knee"])
    assert lines(figure.axes[0], "measured") == []
    assert [c.get_gid() for c in lines(figure.axes[0], "source:")] == ["source:knee"]


def test_a_trial_without_contact_raises(result):
    swing = result.copy(deep=True)
    swing["contact"] = swing.contact & False
    with pytest.raises(InputError, match="never has ground contact"):
        grf_figure(swing)


def test_check_draws_model_and_measured_force_and_their_difference(result):
    figure = grf_check_figure(result)
    horizontal, vertical, difference, power = figure.axes
    model = result.reaction_force.sel(joint="ground", source="total")
    for ax, component in ((horizontal, "x"), (vertical, "y")):
        assert_allclose(line(ax, "model").get_ydata(), model.sel(component=component).values)
        measured = result.grf_measured.sel(component=component).values
        assert_allclose(line(ax, "measured").get_ydata(), measured)
        expected = model.sel(component=component).values - measured
        assert_allclose(line(difference, f"difference:{component}").get_ydata(), expected)
    limits = sorted(float(item.get_ydata()[0]) for item in lines(difference, "limit"))
    assert limits == [-10.0, 10.0]
    limits = sorted(float(item.get_ydata()[0]) for item in lines(power, "limit"))
    assert limits == [-20.0, 20.0]
    assert figure.get_figwidth() <= 10.0


def test_check_titles_carry_the_summarys_numbers(result):
    broken = result.copy(deep=True)
    measured = broken.grf_measured.values.copy()
    measured[250, 1] -= 14.0  # 2.5 s: the model 14 N above the measured force
    broken["grf_measured"] = (("time", "component"), measured)
    figure = grf_check_figure(broken)
    summary = validation_summary(broken)
    judged = summary[(summary.window == "after 100 ms") & (summary.check == "grf_y")].iloc[0]
    title = figure.axes[2].get_title(loc="left")
    assert f"largest after 100 ms {judged['max']:.1f} N (vertical) at 2.50 s" in title
    assert title.endswith("limit < 10 N: FAIL in 1 of 2")
    power = figure.axes[3].get_title(loc="left")
    assert power.endswith("limit ≤ 20 W: pass")


def test_check_draws_each_sources_power_balance(result):
    figure = grf_check_figure(result)
    power = figure.axes[3]
    segments = (result.power_linear + result.power_angular).sum("segment")
    for source in ("ankle", "knee", "hip"):
        expected = segments.sel(source=source) - result.source_power.sel(source=source)
        assert_allclose(line(power, f"difference:{source}").get_ydata(), expected.values)


def test_check_marks_the_first_100_ms_of_each_stance(result):
    lifted = result.copy(deep=True)
    lifted["contact"] = lifted.contact & (lifted.time >= 1.0)
    figure = grf_check_figure(lifted)
    (excluded,) = [patch for patch in figure.axes[0].patches if patch.get_gid() == "excluded"]
    assert_allclose([excluded.get_x(), excluded.get_width()], [0.995, 0.1], atol=1e-9)


def test_check_wants_an_analysis_result(result):
    with pytest.raises(InputError, match="got DataFrame"):
        grf_check_figure(pd.DataFrame({"time": [0.0]}))
    no_plate = result.copy(deep=True)
    no_plate["grf_measured"] = no_plate.grf_measured * np.nan
    assert len(grf_check_figure(no_plate).axes) == 1  # the power balance alone


def test_no_legend_covers_a_line_or_leaves_the_figure(result):
    for figure in (grf_check_figure(result), grf_figure(result)):
        assert data_under_legends(figure) == 0
        assert legends_outside_the_figure(figure) == []


def test_muscles_are_left_out_of_the_default_sum():
    import inducedgait

    result = inducedgait.analyze(
        inducedgait.example_trial(), body_mass=70.0, muscles="soleus-gastrocnemius"
    )
    figure = grf_figure(result)
    drawn = {line.get_gid() for axes in figure.axes for line in axes.get_lines()}
    assert "source:soleus" not in drawn and "source:ankle" in drawn
