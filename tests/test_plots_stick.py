"""Stick figures: the arrows drawn are the induced accelerations times the scale."""

import re

import numpy as np
import pytest
from matplotlib.lines import Line2D
from matplotlib.quiver import Quiver
from numpy.testing import assert_allclose

import inducedgait
from inducedgait import InputError
from inducedgait.plots import arrow_scale, source_colors, stick_figure

# Arrows are stored as given (float64 products); 1e-12 m is far below any drawing detail.
ATOL = 1e-12


@pytest.fixture(scope="module")
def result():
    return inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0)


def quivers(ax):
    return [c for c in ax.collections if isinstance(c, Quiver)]


def lines_with_gid(ax, gid):
    return [line for line in ax.get_lines() if line.get_gid() == gid]


def nearest_frames(result, instants):
    time = result.time.values
    return [int(np.argmin(np.abs(time - t))) for t in instants]


def test_arrows_are_induced_accelerations_times_the_scale(result):
    instants = [0.5, 1.234, 3.0]
    scale = 2.0  # m/s² per cm: an arrow of a m/s² is a * 0.01 / 2 m long
    figure = stick_figure(result, "knee", instants=instants, scale=scale)
    axes = figure.axes
    assert len(axes) == 3
    segments = list(result.segment.values)
    for ax, frame in zip(axes, nearest_frames(result, instants), strict=True):
        (quiver,) = quivers(ax)
        assert quiver.get_gid() == "induced-acceleration:knee"
        acceleration = result.acceleration.isel(time=frame).sel(source="knee", segment=segments)
        com = result.com.isel(time=frame).sel(segment=segments)
        assert_allclose(quiver.get_offsets(), com.values, atol=ATOL)
        assert_allclose(quiver.U, acceleration.sel(component="x").values * 0.01 / scale, atol=ATOL)
        assert_allclose(quiver.V, acceleration.sel(component="y").values * 0.01 / scale, atol=ATOL)
        # Drawn in data units, so that the arrow's length on the axes is its length in m.
        assert (quiver.angles, quiver.scale_units, quiver.scale) == ("xy", "xy", 1.0)


def test_one_row_per_source_one_panel_per_instant_same_scale_and_limits(result):
    figure = stick_figure(result, ["gravity", "hip"], percent=[10, 50, 90], scale=1.0)
    axes = np.array(figure.axes).reshape(2, 3)
    colors = source_colors(result.source.values)
    for row, source in zip(axes, ["gravity", "hip"], strict=True):
        frames = nearest_frames(result, result.time.values[0] + np.array([0.4, 2.0, 3.6]))
        for ax, frame in zip(row, frames, strict=True):
            (quiver,) = quivers(ax)
            expected = result.acceleration.isel(time=frame).sel(source=source, component="x")
            assert_allclose(quiver.U, expected.values * 0.01, atol=ATOL)
            assert_allclose(quiver.get_facecolor()[0][:3], _rgb(colors[source]), atol=1e-9)
            # the stick: the leg mtp-ankle-knee-hip and the HAT hip-shoulder, at this frame
            leg, hat = lines_with_gid(ax, "stick")
            points = result.point_position.isel(time=frame)
            assert_allclose(leg.get_xydata(), points.sel(point=["mtp", "ankle", "knee", "hip"]))
            assert_allclose(hat.get_xydata(), points.sel(point=["hip", "shoulder"]))
            (com,) = lines_with_gid(ax, "com")
            assert_allclose(com.get_xydata(), result.com.isel(time=frame).values, atol=ATOL)
            assert ax.get_xlim() == axes[0, 0].get_xlim()
            assert ax.get_ylim() == axes[0, 0].get_ylim()
            assert ax.get_aspect() == 1.0
        assert len(lines_with_gid(row[0], "scale-bar")) == 1
        assert all(not lines_with_gid(ax, "scale-bar") for ax in row[1:])
    assert "(m)" in axes[-1, 0].get_xlabel() and "(m)" in axes[0, 0].get_ylabel()


def _rgb(hex_color):
    return [int(hex_color[i : i + 2], 16) / 255 for i in (1, 3, 5)]


@pytest.mark.parametrize(("scale", "bar", "length"), [(2.0, 20.0, 0.10), (0.5, 5.0, 0.10)])
def test_scale_bar_is_a_round_acceleration_drawn_to_scale(result, scale, bar, length):
    figure = stick_figure(result, "gravity", percent=[50], scale=scale)
    (ax,) = figure.axes
    (line,) = lines_with_gid(ax, "scale-bar")
    (text,) = [t for t in ax.texts if t.get_gid() == "scale-bar-label"]
    assert text.get_text() == f"{bar:g} m/s²"
    x = line.get_xdata()
    # bar m/s² at scale m/s² per cm is bar / scale cm
    assert_allclose(x[1] - x[0], length, atol=ATOL)
    assert f"{scale:g} m/s² per cm" in figure.get_suptitle()


def test_default_scale_is_round_shared_and_keeps_the_longest_arrow_within_30_cm(result):
    sources = ["gravity", "ankle", "knee"]
    scale = arrow_scale(result, sources)
    mantissa = scale / 10 ** np.floor(np.log10(scale))
    assert round(float(mantissa), 9) in (1.0, 2.0, 5.0)
    figure = stick_figure(result, sources)
    lengths = np.concatenate([np.hypot(q.U, q.V) for ax in figure.axes for q in quivers(ax)])
    # ceil to 1-2-5 lengthens the scale at most 2.5 times: the longest arrow is 12–30 cm
    assert 0.12 <= lengths.max() <= 0.30
    frames = nearest_frames(result, result.time.values[0] + np.array([0.8, 1.6, 2.4, 3.2]))
    expected = result.acceleration.isel(time=frames).sel(source=sources)
    norms = np.hypot(expected.sel(component="x"), expected.sel(component="y"))
    assert_allclose(lengths.max(), float(norms.max()) * 0.01 / scale, atol=ATOL)


def test_percent_places_the_default_instants_inside_the_trial(result):
    figure = stick_figure(result, "hip", scale=1.0)
    titles = [ax.get_title() for ax in figure.axes]
    assert titles == ["0.80 s (20 %)", "1.60 s (40 %)", "2.40 s (60 %)", "3.20 s (80 %)"]
    figure = stick_figure(result, "hip", percent=[0, 100], scale=1.0)
    assert [ax.get_title() for ax in figure.axes] == ["0.00 s (0 %)", "4.00 s (100 %)"]


def test_centre_of_pressure_is_drawn_only_where_the_foot_has_contact(result):
    swing = result.copy(deep=True)
    frames = nearest_frames(result, [1.0, 2.0])
    contact = swing.contact.values.copy()
    contact[frames[1]] = False
    swing["contact"] = ("time", contact)  # the contact flag rules, even with a finite CoP
    figure = stick_figure(swing, "gravity", instants=[1.0, 2.0], scale=1.0)
    (triangle,) = lines_with_gid(figure.axes[0], "cop")
    assert triangle.get_marker() == "^"
    assert_allclose(
        np.ravel([triangle.get_xdata(), triangle.get_ydata()]),
        result.cop.isel(time=frames[0]).values,
        atol=ATOL,
    )
    assert lines_with_gid(figure.axes[1], "cop") == []


def test_an_empty_or_unknown_source_raises_instead_of_drawing_nothing(result):
    empty = result.copy(deep=True)
    empty["acceleration"] = empty.acceleration.where(empty.source != "velocity", 0.0)
    with pytest.raises(InputError, match="'velocity' induces no acceleration"):
        stick_figure(empty, "velocity")
    with pytest.raises(InputError, match=re.escape("unknown source 'soleus'; this result has")):
        stick_figure(result, "soleus")
    # a source that exists but is zero is refused even next to a drawable one
    with pytest.raises(InputError, match="'velocity'"):
        stick_figure(empty, ["knee", "velocity"], scale=1.0)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"instants": [5.0]}, "outside the trial"),
        ({"percent": [120]}, "0–100 %"),
        ({"instants": [1.0], "percent": [50]}, "not both"),
        ({"scale": 0.0}, "positive number"),
        ({"scale": float("nan")}, "positive number"),
    ],
)
def test_bad_options_raise_input_errors(result, options, message):
    with pytest.raises(InputError, match=message):
        stick_figure(result, "knee", **options)


def test_the_result_is_not_modified(result):
    before = result.copy(deep=True)
    stick_figure(result, ["knee", "total"], scale=1.0)
    assert result.identical(before)


def test_legend_names_every_source_drawn(result):
    figure = stick_figure(result, ["gravity", "knee"], percent=[50], scale=1.0)
    (legend,) = figure.legends
    labels = [text.get_text() for text in legend.get_texts()]
    assert "induced CoM acceleration: gravity" in labels
    assert "induced CoM acceleration: knee moment" in labels
    assert "centre of pressure (ground contact)" in labels
    assert all(isinstance(h, Line2D) for h in legend.legend_handles)
