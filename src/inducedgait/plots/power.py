"""Where each source's power goes (Hof & Otten 2005, Fig. 2).

The power that a source delivers to the head-arms-trunk (HAT) is split into its horizontal
(``m a_x v_x``), vertical (``m a_y v_y``) and rotational (``I α ω``) parts; the power it delivers
to the leg (foot, shank and thigh, linear and angular) is one line, and the four add up to the
source's segment power. Beside their sum stands, for a joint moment or a muscle, the source's
own power ``Pm = Σ M (ω_distal − ω_proximal)``: by the power identity the two agree where the
ground does no work, and the paper finds them within 20 W. Each such panel prints the largest
difference after the first 100 ms of stance, the number the ``validate`` command judges
(:func:`~inducedgait.results.validation.validation_summary`). Gravity, the motion (velocity)
and the other leg have no power of their own to compare with: their panels show the split
alone.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..errors import InputError
from ..results import summary
from ..results.validation import LIMITS, WINDOWS, moment_sources, validation_summary
from .style import (
    REPORT_WIDTH,
    check_sources,
    cycle_axis,
    cycle_title,
    grid_figure,
    legend_below,
    legend_height,
    phase_legend,
    plot_cycles,
    shade_cycle,
    shade_stance,
    source_colors,
    source_label,
)

__all__ = ["default_power_sources", "power_figure", "power_split"]

#: The four parts of a source's power: variable name -> (legend label, colour, line style).
_PARTS = {
    "hat_horizontal": (r"HAT horizontal $m\,a_x v_x$", "#1F4E79", "-"),
    "hat_vertical": (r"HAT vertical $m\,a_y v_y$", "#2E86C1", (0, (5, 2))),
    "hat_rotational": (r"HAT rotational $I\,\alpha\,\omega$", "#5DADE2", (0, (1, 1.2))),
    "leg": ("leg (foot + shank + thigh)", "#A0522D", "-"),
}
#: The two-legged model's fifth part.
_OTHER_LEG = ("other leg (its foot, shank, thigh)", "#D4A017", (0, (6, 2)))
_PASS_COLOR = "#1B7837"
#: Pm, the source's own power: a wide light band under the black Σ.
_OWN_COLOR = "#A9A9A9"
_FAIL_COLOR = "#B2182B"
_COLUMNS = 3
#: Opacity of the bands: light enough that the lines stay readable where bands overlap.
#: The bands' legend swatch: a colour, unlike the grey of stance.
_BAND_SWATCH = "#1F4E79"
_BAND_ALPHA = 0.2


def power_split(result: xr.Dataset) -> xr.Dataset:
    """Each source's power to the HAT (horizontal, vertical, rotational) and to the leg.

    The parts of :func:`inducedgait.results.summary.power_split` (with the analysis's velocities:
    in the belt's frame on a treadmill) as variables, and each source's own power beside them.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`, with a ``hat`` segment. Not modified.

    Returns
    -------
    xarray.Dataset
        ``hat_horizontal`` (``m a_x v_x``), ``hat_vertical`` (``m a_y v_y``),
        ``hat_rotational`` (``I α ω``) and ``leg`` (foot, shank and thigh), in the two-legged
        model ``other_leg`` (the other leg's segments), and ``own``, the source's own power
        ``Σ M (ω_distal − ω_proximal)`` (NaN for a source that is not a joint moment or
        muscle), each with dims ``(time, source)``. Units: W.

    Raises
    ------
    InputError
        If the result has no ``hat`` segment.

    Examples
    --------
    >>> import inducedgait
    >>> result = inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0)
    >>> split = power_split(result)
    >>> split.hat_vertical.dims
    ('time', 'source')
    >>> parts = split.hat_horizontal + split.hat_vertical + split.hat_rotational + split.leg
    >>> segments = (result.power_linear + result.power_angular).sum("segment")
    >>> bool(abs(parts - segments).max() < 1e-9)
    True
    """
    segments = [str(s) for s in result.segment.values]
    if "hat" not in segments:
        raise InputError(f"the result has no 'hat' segment (segments: {', '.join(segments)})")
    split = summary.power_split(result)
    names = {
        "hat_horizontal": "power to the HAT, horizontal",
        "hat_vertical": "power to the HAT, vertical",
        "hat_rotational": "power to the HAT, rotational",
        "leg": "power to the leg segments",
    }
    data = {
        part: split.sel(part=part, drop=True).assign_attrs(units="W", long_name=long_name)
        for part, long_name in names.items()
    }
    others = [s for s in segments if s not in ("foot", "shank", "thigh", "hat")]
    if others:  # the two-legged model: the other leg's segments take power too
        power = (result["power_linear"] + result["power_angular"]).sel(segment=others)
        data["other_leg"] = (
            power.sum("segment")
            .transpose("time", "source")
            .assign_attrs(units="W", long_name="power to the other leg's segments")
        )
    data["own"] = (
        result["source_power"]
        .transpose("time", "source")
        .assign_attrs(units="W", long_name="the source's own power, Σ M Δω")
    )
    return xr.Dataset(data)


def default_power_sources(result: xr.Dataset) -> list[str]:
    """The panels of Fig. 2: every joint moment and muscle, then the other sources.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`.

    Returns
    -------
    list of str
        The muscles first (the paper's panels), then the joint moments, then gravity, the
        motion and the other leg; not the ``total``, whose sum includes them all.

    Examples
    --------
    >>> import inducedgait
    >>> default_power_sources(inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0))
    ['soleus', 'gastrocnemius', 'ankle', 'knee', 'hip', 'gravity', 'velocity']
    """
    sources = [str(s) for s in result.source.values]
    own = moment_sources(result)
    muscles = [s for s in own if s in result.attrs.get("parts", [])]
    joints = [s for s in own if s not in muscles]
    others = [s for s in sources if s not in own and s != "total"]
    return [*muscles, *joints, *others]


def _largest_differences(result: xr.Dataset, names: list[str]) -> dict[str, tuple[float, str]]:
    """Source -> (largest |segments − own| after 100 ms over every stance (W), pass/fail)."""
    checks = validation_summary(result)
    judged = checks[(checks["check"] == "power") & (checks["window"] == WINDOWS[1])]
    found = {}
    for name in names:
        rows = judged[judged["source"] == name]
        if not rows.empty:
            worst = rows.loc[rows["max"].idxmax()]
            found[name] = (float(worst["max"]), str(worst["result"]))
    return found


def _bands(ax, result: xr.Dataset, source: str, parts: dict) -> None:
    """Shade each power part's band and their sum's (5 … 95 % of the versions) in its colour."""
    time = result.time.values
    split = result["power_split_quantiles"].sel(source=source)
    levels = split["quantile"].values
    low, high = levels.min(), levels.max()
    for part, (_, color, _) in parts.items():
        if part in split["part"].values:
            band = split.sel(part=part)
            ax.fill_between(
                time,
                band.sel(quantile=low).values,
                band.sel(quantile=high).values,
                color=color,
                alpha=_BAND_ALPHA,
                linewidth=0,
                zorder=1.5,
                gid=f"band:{part}",
            )
    if "segment_power_quantiles" in result:
        band = result["segment_power_quantiles"].sel(source=source)
        ax.fill_between(
            time,
            band.sel(quantile=low).values,
            band.sel(quantile=high).values,
            color="black",
            alpha=_BAND_ALPHA * 0.6,
            linewidth=0,
            zorder=1.5,
            gid="band:segments",
        )


def power_figure(result: xr.Dataset, sources: str | Sequence[str] | None = None) -> Figure:
    """Hof & Otten's Fig. 2: each source's power to the HAT and the leg, against its own.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`. Not modified.
    sources : str or sequence of str, optional
        The sources to show, one panel each; default :func:`default_power_sources`.

    Returns
    -------
    matplotlib.figure.Figure
        At most 10 inches wide, three panels across: power in W against % of the gait cycle
        where the trial has a cycle whose stance is analysed whole (each cycle thin and their
        mean on top where there are several; stance shaded, toe-off dashed, partial stances
        named in the title and not drawn), else against time in s (and always with bands);
        the axes shared, the first 100 ms of stance marked, and the swing hatched where the
        HAT has no support (one-leg model, no other leg). Each panel draws the lines of
        :func:`power_split` (``gid`` ``hat_horizontal``, ``hat_vertical``, ``hat_rotational``,
        ``leg``, and ``other_leg`` in the two-legged model) and their sum
        (``gid="segments"``); for a joint moment or muscle also its own
        power (``gid="own"``) and, above the panel (``gid="check"``), the largest difference
        of the two after the first 100 ms of stance against the paper's 20 W. A result with
        bands (``analyze(..., uncertainty=N)``) shades behind each line the 5 … 95 % range of
        its versions (``gid`` ``band:<part>``, and ``band:segments`` for their sum, each
        taken per version; :class:`~matplotlib.collections.PolyCollection`); ``Pm`` has none.

    Raises
    ------
    InputError
        On an unknown source or a result without a ``hat`` segment.

    Notes
    -----
    Power is positive when the source adds energy to the segment.

    Examples
    --------
    >>> import inducedgait
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)  # one complete stance to judge
    >>> result = inducedgait.analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> figure = power_figure(result, ["knee", "gravity"])
    >>> [ax.get_title(loc="left") for ax in figure.axes]
    ['knee moment', 'gravity']
    >>> [text.get_text() for text in figure.axes[0].texts]  # doctest: +ELLIPSIS
    ['power check: within 20 W (largest ... W)']
    """
    names = default_power_sources(result) if sources is None else check_sources(result, sources)
    if not names:
        raise InputError("no source to draw")
    split = power_split(result)
    parts = {**_PARTS, **({"other_leg": _OTHER_LEG} if "other_leg" in split else {})}
    colors = source_colors(result.source.values)
    time = result.time.values
    differences = _largest_differences(result, names)
    n_columns = min(_COLUMNS, len(names))
    n_rows = -(-len(names) // n_columns)
    left, right, column_gap = 0.8, 0.15, 0.35
    panel_width = (REPORT_WIDTH - left - right - (_COLUMNS - 1) * column_gap) / _COLUMNS
    banded = "power_split_quantiles" in result
    # On 0–100 % of each analysed gait cycle where there is one (bands: against time).
    axis = None if banded else cycle_axis(result)
    n_legend = len(parts) + 2 + 3 + int(banded)
    figure, grid = grid_figure(
        n_rows,
        n_columns,
        (panel_width, 2.1),
        margins=(left, right, 0.85 if axis is None else 1.05, 0.55 + legend_height(n_legend, 3)),
        gaps=(column_gap, 0.75),
        min_width=REPORT_WIDTH,  # room for the legend, however few the panels
    )
    for ax in grid.flat[len(names) :]:
        ax.set_visible(False)
    shaded: list[str] = []
    limit = LIMITS["power"]

    def draw(ax, values, **style):
        if axis is None:
            ax.plot(time, values, **style)
        else:
            plot_cycles(ax, axis, values, **style)

    for ax, source in zip(grid.flat, names, strict=False):
        kinds = (
            shade_stance(ax, result, excluded=True)
            if axis is None
            else shade_cycle(ax, result, axis, excluded=True)
        )
        for kind in kinds:
            if kind not in shaded:
                shaded.append(kind)
        ax.axhline(0.0, color="#BBBBBB", linewidth=0.8, zorder=1)
        if banded:
            _bands(ax, result, source, parts)
        total = np.zeros_like(time)
        for part, (label, color, style) in parts.items():
            values = split[part].sel(source=source).values
            total = total + values
            draw(ax, values, color=color, linestyle=style, linewidth=1.4, label=label, gid=part)
        draw(ax, total, color="black", linewidth=1.1, gid="segments", zorder=3)
        own = split["own"].sel(source=source).values
        if np.isfinite(own).any():
            # A wide light band under Σ: both stay visible where they agree.
            draw(
                ax,
                own,
                color=_OWN_COLOR,
                linewidth=4.5,
                alpha=0.8,
                solid_capstyle="butt",
                gid="own",
                zorder=2.5,
            )
        ax.set_title(
            source_label(result, source),
            color=colors[source],
            fontweight="bold",
            loc="left",
            fontsize=10,
            pad=15,
        )
        if source in differences:
            largest, outcome = differences[source]
            words = (
                f"within {limit.value:g} W (largest {largest:.1f} W)"
                if outcome == "pass"
                else f"misses by {largest - limit.value:.1f} W ({largest:.1f} W)"
            )
            ax.text(
                0.0,
                1.02,
                f"power check: {words}",
                color=_PASS_COLOR if outcome == "pass" else _FAIL_COLOR,
                transform=ax.transAxes,
                fontsize=8.5,
                va="bottom",
                gid="check",
            )
        ax.grid(True, color="#EEEEEE", linewidth=0.6)
        if axis is None:
            ax.set_xlim(time[0], time[-1])
    xlabel = "time (s)" if axis is None else "% of the gait cycle"
    for ax in grid.flat[: len(names)]:
        ax.set_ylabel("power (W)")
        ax.set_xlabel(xlabel)
        ax.label_outer()
    for ax in grid.flat[len(names) - n_columns : len(names)]:  # above an empty cell
        ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_xlabel(xlabel)
    handles = [
        Line2D([], [], color=color, linestyle=style, linewidth=1.4)
        for _, color, style in parts.values()
    ]
    labels = [label for label, _, _ in parts.values()]
    handles.append(Line2D([], [], color="black", linewidth=1.2))
    labels.append("Σ: their sum, the segment power")
    handles.append(Line2D([], [], color=_OWN_COLOR, linewidth=4.5, alpha=0.8))
    labels.append("Pm: the source's own power M·Δω (wide band)")
    if banded:
        handles.append(Patch(facecolor=_BAND_SWATCH, alpha=_BAND_ALPHA, linewidth=0))
        labels.append(
            f"shaded: 90 % of {result.attrs['uncertainty_samples']} versions of the inputs"
        )
    phase_handles, phase_labels = phase_legend(shaded)
    legend_below(figure, handles + phase_handles, labels + phase_labels, 3)
    figure.suptitle(
        "Power each source delivers to the HAT and the leg, and its own power Pm "
        "(joint moments and muscles)" + ("" if axis is None else f"\n{cycle_title(axis)}"),
        fontsize=11,
        y=1 - 0.1 / figure.get_figheight(),
        va="top",
    )
    return figure
