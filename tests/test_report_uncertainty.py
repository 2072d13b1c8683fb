"""The report's bands: Fig. 2's shaded power, Fig. 1's tip ellipses, the trunk's acceleration
with its bands and the sensitivity table; none of it without ``--uncertainty``."""

import html
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import PolyCollection
from matplotlib.patches import Ellipse

import inducedgait
from inducedgait.cli import main
from inducedgait.plots import hat_acceleration_figure, power_figure, stick_figure
from inducedgait.plots.stick import TIP_SHARE, stick_instants
from inducedgait.report import write_report
from inducedgait.results.tables import sensitivity_table
from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_model, walking_trials

#: sqrt of the χ² quantile of two degrees of freedom at 90 %, from its closed form
#: -2 ln(1 - p) (the χ²₂ distribution is exponential with mean 2).
CHI2_90 = -2.0 * np.log(1.0 - 0.9)
N_VERSIONS = 60


@pytest.fixture(scope="module")
def walk():
    return walking_trials(strides=1)[0]


@pytest.fixture(scope="module")
def banded(walk):
    return inducedgait.analyze(
        walk, walking_model(), muscles="soleus-gastrocnemius", uncertainty=N_VERSIONS
    )


@pytest.fixture(scope="module")
def plain(walk):
    return inducedgait.analyze(walk, walking_model(), muscles="soleus-gastrocnemius")


def bands_of(ax):
    return {c.get_gid(): c for c in ax.collections if isinstance(c, PolyCollection)}


def band_limits(collection, time):
    """The lower and upper edge of a fill_between band at each time (NaN where it has none)."""
    low = np.full(time.size, np.nan)
    high = np.full(time.size, np.nan)
    for path in collection.get_paths():
        x, y = path.vertices.T
        for i, t in enumerate(time):
            at = np.isclose(x, t, rtol=0, atol=1e-12)
            if at.any():
                low[i] = np.nanmin([low[i], y[at].min()])
                high[i] = np.nanmax([high[i], y[at].max()])
    return low, high


def test_fig2_shades_each_part_and_their_sum_by_the_versions_own_sums(banded):
    figure = power_figure(banded, ["soleus"])
    (ax,) = [a for a in figure.axes if a.get_visible()]
    bands = bands_of(ax)
    parts = ["hat_horizontal", "hat_vertical", "hat_rotational", "leg"]
    assert sorted(bands) == sorted([f"band:{p}" for p in parts] + ["band:segments"])
    time = banded.time.values
    split = banded["power_split_quantiles"].sel(source="soleus")
    low, high = band_limits(bands["band:hat_horizontal"], time)
    finite = np.isfinite(low)
    assert finite.sum() > 0.9 * time.size
    np.testing.assert_allclose(low[finite], split.sel(part="hat_horizontal", quantile=0.05)[finite])
    np.testing.assert_allclose(
        high[finite], split.sel(part="hat_horizontal", quantile=0.95)[finite]
    )
    # The sum's band: the versions' own sums of the segment powers, not a sum of bands.
    total = banded["power_linear_quantiles"] + banded["power_angular_quantiles"]
    low, high = band_limits(bands["band:segments"], time)
    summed = total.sel(source="soleus").sum("segment").sel(quantile=0.95).values
    assert np.nanmax(summed - high) > 1.0  # W: summing the bands would widen it
    sums = banded["segment_power_quantiles"].sel(source="soleus")
    assert np.all(sums.sel(quantile=0.05) <= sums.sel(quantile=0.95) + 1e-9)
    # The point result's sum lies between the versions' 5 % and 95 % in most frames.
    point = (banded.power_linear + banded.power_angular).sel(source="soleus").sum("segment")
    inside = (point >= sums.sel(quantile=0.05)) & (point <= sums.sel(quantile=0.95))
    assert float(inside.mean()) > 0.8
    legend = [t.get_text() for t in figure.legends[0].get_texts()]
    assert f"shaded: 90 % of {N_VERSIONS} versions of the inputs" in legend


def test_the_sums_band_is_the_quantile_of_each_versions_sum(walk):
    from inducedgait.analysis.legs import load_trial, prepare_leg
    from inducedgait.analysis.uncertainty import monte_carlo
    from inducedgait.core.options import Options
    from inducedgait.core.uncertainty import Spreads, draw, skin_terms

    options = Options(model=walking_model(), muscles=None)  # drawn for no muscles
    leg = prepare_leg(load_trial(walk), options)
    spreads = Spreads()
    time = leg.trial.time
    draws = draw(
        np.random.default_rng(5),
        25,
        n_frames=leg.trial.n_frames,
        n_points=len(leg.body.points),
        n_segments=4,
        n_muscles=0,
        n_terms=skin_terms(time[-1] - time[0], spreads.skin_bandwidth),
    )
    samples = monte_carlo(leg, options, spreads, draws, belt=0.0, each=True)
    # Each version's segment power summed by hand over the four segments.
    each = samples.each["power_linear"] + samples.each["power_angular"]
    expected = np.quantile(each.sum(axis=3), [0.05, 0.5, 0.95], axis=1)
    np.testing.assert_allclose(
        samples.bands["segment_power"], np.moveaxis(expected, 0, -1), rtol=1e-12, atol=1e-9
    )


def test_fig1_ellipses_hold_90_percent_of_the_tips_spread(banded):
    sources = ["soleus", "gravity"]
    figure = stick_figure(banded, sources)
    frames = stick_instants(banded).frames
    segments = ["foot", "shank", "thigh", "hat"]
    for ax, source in zip(figure.axes, sources, strict=False):
        ellipses = [p for p in ax.patches if isinstance(p, Ellipse)]
        assert len(ellipses) == len(frames) * len(segments)
        assert {e.get_gid() for e in ellipses} == {f"tip-ellipse:{k}" for k in range(len(frames))}
        # The arrows' scale: a quiver's length over the acceleration it stands for.
        gid = f"induced-acceleration:{source}"
        quiver = next(c for c in ax.collections if c.get_gid() == gid)
        acceleration = banded.acceleration.sel(source=source, segment=segments)
        first = acceleration.isel(time=frames[0]).transpose("segment", "component").values
        per_unit = np.hypot(quiver.U, quiver.V).max() / np.hypot(*first.T).max()
        for k, frame in enumerate(frames):
            sd = banded.acceleration_sd.sel(source=source, segment=segments).isel(time=frame)
            r = banded.acceleration_correlation.sel(source=source, segment=segments)
            r = r.isel(time=frame).values
            sd = sd.transpose("segment", "component").values * per_unit
            tips = (
                banded.com.sel(segment=segments).isel(time=frame).values
                + acceleration.isel(time=frame).transpose("segment", "component").values * per_unit
            )
            mine = [e for e in ellipses if e.get_gid() == f"tip-ellipse:{k}"]
            for j, ellipse in enumerate(mine):
                assert np.allclose(ellipse.center, tips[j])
                # Every point on the outline (the ends of matplotlib's eight Bézier arcs, every
                # third vertex) lies at Mahalanobis distance² χ²₂(90 %).
                ends = ellipse.get_path().vertices[:-1:3]
                outline = ellipse.get_patch_transform().transform(ends)
                assert len(outline) >= 8
                d = outline - tips[j]
                c = r[j] * sd[j, 0] * sd[j, 1]
                inverse = np.linalg.inv([[sd[j, 0] ** 2, c], [c, sd[j, 1] ** 2]])
                distance = np.einsum("ni,ij,nj->n", d, inverse, d)
                np.testing.assert_allclose(distance, CHI2_90, rtol=1e-3)
                # Inside the panel's limits.
                assert ax.get_xlim()[0] <= outline[:, 0].min() <= outline[:, 0].max()
                assert outline[:, 0].max() <= ax.get_xlim()[1]
                assert ax.get_ylim()[0] <= outline[:, 1].min()
                assert outline[:, 1].max() <= ax.get_ylim()[1]
    legend = [t.get_text() for t in figure.legends[0].get_texts()]
    assert f"{100 * TIP_SHARE:.0f} % of the arrow tips of {N_VERSIONS} versions of the inputs" in (
        legend
    )


def test_a_normal_spread_of_tips_falls_in_its_ellipse_nine_times_in_ten():
    from inducedgait.plots.stick import _ellipse

    rng = np.random.default_rng(1)
    sd, r = np.array([0.3, 0.1]), -0.7
    covariance = [[sd[0] ** 2, r * sd[0] * sd[1]], [r * sd[0] * sd[1], sd[1] ** 2]]
    tips = rng.multivariate_normal([1.0, 2.0], covariance, size=40000)
    ellipse = _ellipse(np.array([1.0, 2.0]), sd, r, "black", "probe")
    path = ellipse.get_patch_transform().transform_path(ellipse.get_path())
    assert abs(path.contains_points(tips).mean() - 0.9) < 0.006
    assert _ellipse(np.array([1.0, 2.0]), np.zeros(2), 0.0, "black", "none") is None


def test_the_trunks_acceleration_has_bands_and_the_other_contact_models(banded, plain):
    figure = hat_acceleration_figure(banded, ["soleus", "gravity"])
    assert [ax.get_title(loc="left") for ax in figure.axes] == [
        "soleus: forward",
        "soleus: upward",
        "gravity: forward",
        "gravity: upward",
    ]
    time = banded.time.values
    ax = figure.axes[0]
    low, high = band_limits(bands_of(ax)["band"], time)
    band = banded.acceleration_quantiles.sel(source="soleus", segment="hat", component="x")
    finite = np.isfinite(low)
    np.testing.assert_allclose(low[finite], band.sel(quantile=0.05)[finite])
    np.testing.assert_allclose(high[finite], band.sel(quantile=0.95)[finite])
    lines = {line.get_gid(): line for line in ax.get_lines() if line.get_gid()}
    models = ["rolling", "ankle", "mtp", "weld"]
    assert set(lines) == {"point", *(f"contact:{m}" for m in models)}
    welded = banded.acceleration_by_contact.sel(
        source="soleus", segment="hat", component="x", contact_model="weld"
    )
    np.testing.assert_array_equal(lines["contact:weld"].get_ydata(), welded.values)
    # Without bands: the point curves alone.
    figure = hat_acceleration_figure(plain, ["soleus"])
    assert bands_of(figure.axes[0]) == {}
    assert [line.get_gid() for line in figure.axes[0].get_lines() if line.get_gid()] == ["point"]


def test_without_bands_the_figures_have_none(plain):
    power = power_figure(plain, ["soleus"])
    assert not any(str(gid).startswith("band") for gid in bands_of(power.axes[0]))
    stick = stick_figure(plain, ["soleus"])
    assert not [p for ax in stick.axes for p in ax.patches if isinstance(p, Ellipse)]
    labels = [t.get_text() for t in stick.legends[0].get_texts()]
    assert not any("versions" in label for label in labels)


@pytest.fixture(scope="module")
def pages(banded, plain, tmp_path_factory):
    folder = tmp_path_factory.mktemp("reports")
    found = {}
    for name, result in (("banded", banded), ("plain", plain)):
        path = write_report(result, folder / name)
        found[name] = (path, path.read_text(encoding="utf-8"))
    return found


def test_the_report_with_bands_has_their_section_table_and_reading_guides(pages, banded):
    path, page = pages["banded"]
    assert '<section id="uncertainty">' in page
    assert (path.parent / "hat_acceleration.png").exists()
    assert 'id="figure-hat_acceleration"' in page
    assert f"90 % of the tips of the {N_VERSIONS} versions" in page  # Fig. 1's guide
    assert f"90 % of the {N_VERSIONS} versions of the inputs (5 … 95 %)" in page  # Fig. 2's
    # The table: one row per source with stance and headline, its numbers the CSV's.
    table = re.search(r'<table class="sensitivity">(.*?)</table>', page, re.S).group(1)
    rows = re.findall(r"<tr>(.*?)</tr>", table, re.S)
    frame = sensitivity_table(banded)
    frame = frame[np.isfinite(frame["value"])]
    assert len(rows) - 1 == frame.groupby(["source", "headline"]).ngroups
    header = re.findall(r"<th[^>]*>(.*?)</th>", rows[0])
    assert header[:4] == ["source", "peak in stance", "value", "90 % range"]
    assert "segment masses" in header and "contact model" in header
    assert "moment arms" in header  # the gastrocnemius' knee arm moves something here
    soleus = frame[(frame.source == "soleus") & (frame.headline.str.contains("forward"))]
    mass = soleus[soleus.perturbation == "mass"].iloc[0]
    (row,) = [r for r in rows if "soleus</th>" in r]
    cells = re.findall(r"<td[^>]*>(.*?)</td>", row)
    assert cells[0] == "forward"
    assert html.unescape(cells[1]) == f"{mass['value']:.2f}"
    assert f"±{mass['spread']:.2f}" in cells[3 + header[4:].index("segment masses")]
    # The error that moves the peak most is bold.
    top = soleus.loc[soleus["rank"] == 1, "perturbation"].iloc[0]
    bold = re.findall(r'<td class="number top"[^>]*>±([0-9.]+)', row)
    assert bold == [f"{soleus.loc[soleus.perturbation == top, 'spread'].iloc[0]:.2f}"]
    guide = "How to read it: each row is one source's largest forward or upward"
    assert guide in html.unescape(page)


def test_the_report_without_bands_is_as_before(pages):
    path, page = pages["plain"]
    absent = ('id="uncertainty"', '<table class="sensitivity"', "hat_acceleration", "tips of the")
    for word in (*absent, "The shading behind each line"):
        assert word not in page
    assert not (path.parent / "hat_acceleration.png").exists()
    # The five figures (with the work figure), and the muscles' section (two figures, two tables).
    assert page.count("<figure ") == 5 + 4


def test_the_reports_figures_with_bands_keep_their_legends_off_the_lines(banded, tmp_path):
    from matplotlib.figure import Figure

    import inducedgait.report.render as render_module

    from .figures import data_under_legends, legends_outside_the_figure

    made: list[Figure] = []
    real_render = render_module.render

    def render(figure, formats):
        made.append(figure)
        return real_render(figure, formats)

    render_module.render = render
    try:
        write_report(banded, tmp_path)
    finally:
        render_module.render = real_render
    assert len(made) == 6 + 2  # with the work figure, and the muscles' two (their legends too)
    for figure in made:
        assert data_under_legends(figure) == 0, figure.get_suptitle()
        assert legends_outside_the_figure(figure) == [], figure.get_suptitle()
        assert figure.get_figwidth() <= 10.0


def test_analyze_with_uncertainty_and_report_writes_the_bands(walk, tmp_path):
    trial = tmp_path / "walk.csv"
    walk.to_csv(trial, index=False)
    out = tmp_path / "out"
    mass = str(WALKING_BODY_MASS)
    arguments = ["analyze", str(trial), "--body-mass", mass, "--uncertainty", "30"]
    assert main([*arguments, "--report", "--figure-format", "both", "--out", str(out)]) == 0
    page = (out / "report.html").read_text(encoding="utf-8")
    assert '<table class="sensitivity">' in page and "hat_acceleration.png" in page
    assert "sensitivity.csv" in {p.name for p in out.iterdir()}
    svg = (out / "power.svg").read_text(encoding="utf-8")
    assert 'id="band:segments' in svg or "band:segments" in svg
    assert "tip-ellipse:0" in (out / "stick.svg").read_text(encoding="utf-8")
    assert pd.read_csv(out / "sensitivity.csv").shape[0] > 0


PIG = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "pig-flatfoot" / "walk.c3d"


def test_on_a_lab_trial_with_frames_not_analysed_the_legends_stay_inside():
    # Its frames not analysed add the longest legend entry; the bands' entries must still fit.
    if not PIG.is_file():
        pytest.skip(f"shared data not found at {PIG}")
    from .figures import data_under_legends, legends_outside_the_figure

    result = inducedgait.analyze(PIG, uncertainty=20)
    assert bool((~result.analysed).any())
    for figure in (hat_acceleration_figure(result), power_figure(result), stick_figure(result)):
        assert legends_outside_the_figure(figure) == [], figure.get_suptitle()
        assert data_under_legends(figure) == 0, figure.get_suptitle()
