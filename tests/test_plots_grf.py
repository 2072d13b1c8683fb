"""GRF figures: contributions add up to the plotted total; measured and model lines are the data."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

import inducedgait
from inducedgait import InputError
from inducedgait.plots import grf_check_figure, grf_figure, source_colors

# Ground reactions of ~600 N summed over five sources: 1e-8 N is float64 round-off.
ATOL = 1e-8


@pytest.fixture(scope="module")
def result():
    return inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0)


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
        assert [c.get_gid() for c in contributions] == [
            f"source:{s}" for s in result.source.values if s != "total"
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
    with pytest.raises(InputError, match="no measured ground reaction"):
        grf_check_figure(no_plate)


def test_a_trial_without_contact_raises(result):
    swing = result.copy(deep=True)
    swing["contact"] = swing.contact & False
    with pytest.raises(InputError, match="never has ground contact"):
        grf_figure(swing)


def test_check_from_a_result_compares_measured_with_the_total(result):
    figure = grf_check_figure(result)
    assert len(figure.axes) == 2
    model = result.reaction_force.sel(joint="ground", source="total")
    for ax, component in zip(figure.axes, ("x", "y"), strict=True):
        assert_allclose(line(ax, "model").get_ydata(), model.sel(component=component).values)
        measured = result.grf_measured.sel(component=component).values
        assert_allclose(line(ax, "measured").get_ydata(), measured)
        rms = np.sqrt(np.mean((model.sel(component=component).values - measured) ** 2))
        assert f"RMS difference {rms:.3g} N" in ax.get_title()


def validation_table(result):
    model = result.reaction_force.sel(joint="ground", source="total")
    return pd.DataFrame(
        {
            "time": result.time.values,
            "grf_x_measured": result.grf_measured.sel(component="x").values,
            "grf_y_measured": result.grf_measured.sel(component="y").values,
            "grf_x_model": model.sel(component="x").values + 1.0,
            "grf_y_model": model.sel(component="y").values,
            "p_muscle": result.joint_power.sum("joint").values,
            "p_segments": np.linspace(-1, 1, result.sizes["time"]),
        }
    )


def test_check_from_a_validation_table_draws_its_columns_and_power(result):
    table = validation_table(result)
    before = table.copy()
    figure = grf_check_figure(table)
    horizontal, vertical, power = figure.axes
    assert_allclose(line(horizontal, "model").get_ydata(), table["grf_x_model"])
    assert_allclose(line(horizontal, "measured").get_ydata(), table["grf_x_measured"])
    assert_allclose(line(vertical, "model").get_ydata(), table["grf_y_model"])
    assert_allclose(line(power, "p_muscle").get_ydata(), table["p_muscle"])
    assert_allclose(line(power, "p_segments").get_ydata(), table["p_segments"])
    assert power.get_ylabel() == "power (W)"
    pd.testing.assert_frame_equal(table, before)
    # without power values the power panel is left out
    table = table.assign(p_muscle=np.nan, p_segments=np.nan)
    assert len(grf_check_figure(table).axes) == 2


def test_check_names_missing_columns(result):
    table = validation_table(result).drop(columns=["grf_y_model", "p_segments"])
    with pytest.raises(InputError, match="lacks column\\(s\\) grf_y_model, p_segments"):
        grf_check_figure(table)
    with pytest.raises(InputError, match="got list"):
        grf_check_figure([1, 2])


def test_muscles_are_left_out_of_the_default_sum():
    import inducedgait

    result = inducedgait.analyze(
        inducedgait.example_trial(), body_mass=70.0, muscles="soleus-gastrocnemius"
    )
    figure = grf_figure(result)
    drawn = {line.get_gid() for axes in figure.axes for line in axes.get_lines()}
    assert "source:soleus" not in drawn and "source:ankle" in drawn
