"""Figures of an :func:`~inducedgait.analyze` result (Hof & Otten 2005).

Every function here takes the :class:`xarray.Dataset` that ``analyze()`` returns and gives back a
:class:`matplotlib.figure.Figure`; none reads a trial or computes physics, and none touches
pyplot's global state (no ``plt.figure``, ``plt.show`` or rcParams). Save a figure with
``figure.savefig("stick.png")``.

* :func:`stick_figure`: the sagittal stick figure with one source's induced CoM accelerations.
* :func:`power_figure`: where each source's power goes (HAT horizontal, vertical, rotational and
  the leg) against the muscle power.
* :func:`grf_figure` and :func:`grf_check_figure`: induced and measured ground reaction forces.

One source has one colour in every figure (:func:`source_colors`).

This package imports matplotlib; ``import inducedgait`` does not import it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np
import xarray as xr

from ..errors import InputError

__all__ = [
    "arrow_scale",
    "grf_check_figure",
    "grf_figure",
    "power_figure",
    "power_split",
    "source_colors",
    "stick_figure",
]

#: Fixed colours of the sources every analysis has (Okabe & Ito's colour-blind-safe palette).
_FIXED_COLORS = {
    "gravity": "#0072B2",
    "velocity": "#E69F00",
    "ankle": "#009E73",
    "knee": "#D55E00",
    "hip": "#CC79A7",
    "contralateral": "#8C564B",
    "total": "#000000",
}
#: Colours of the other sources (muscles, the other leg's joints), in the Dataset's order (Tol).
_OTHER_COLORS = (
    "#332288",
    "#44AA99",
    "#882255",
    "#999933",
    "#88CCEE",
    "#AA4499",
    "#117733",
    "#DDCC77",
    "#661100",
    "#6699CC",
)
#: Measured quantities (GRF from the force plate) are drawn in this grey, dashed.
MEASURED_COLOR = "#7F7F7F"


def source_colors(sources: Iterable[str]) -> dict[str, str]:
    """The colour of each source, the same in every figure and in the report.

    Parameters
    ----------
    sources : iterable of str
        Source names, e.g. ``result.source.values`` of an :func:`~inducedgait.analyze` result.
        Pass all of the Dataset's sources (not a subset) so that a source keeps its colour
        whichever figure shows it.

    Returns
    -------
    dict of str to str
        Source name -> hex colour. ``gravity``, ``velocity``, ``ankle``, ``knee``, ``hip``,
        ``contralateral`` and ``total`` (black) have fixed colours; other sources (muscles)
        take the next colour of a second palette in the order given.

    Examples
    --------
    >>> source_colors(["gravity", "soleus", "total"])
    {'gravity': '#0072B2', 'soleus': '#332288', 'total': '#000000'}
    """
    colors = {}
    n_other = 0
    for name in sources:
        name = str(name)
        if name in _FIXED_COLORS:
            colors[name] = _FIXED_COLORS[name]
        else:
            colors[name] = _OTHER_COLORS[n_other % len(_OTHER_COLORS)]
            n_other += 1
    return colors


def _source_label(result: xr.Dataset, source: str) -> str:
    """How a source reads in a legend: 'knee moment', 'velocity-dependent', 'gravity'."""
    joints = [str(j) for j in result.joint.values if j != "ground"] if "joint" in result else []
    if source in joints:
        return f"{source} moment"
    if source == "velocity":
        return "velocity-dependent"
    return source


def _check_sources(result: xr.Dataset, sources: str | Sequence[str] | None) -> list[str]:
    """The sources asked for, checked against the Dataset (``None``: all of them)."""
    available = [str(s) for s in result.source.values]
    if sources is None:
        return available
    if isinstance(sources, str):
        sources = [sources]
    unknown = [str(s) for s in sources if str(s) not in available]
    if unknown:
        raise InputError(
            f"unknown source {', '.join(map(repr, unknown))}; this result has "
            f"{', '.join(available)}"
        )
    if not sources:
        raise InputError("no source to plot")
    return [str(s) for s in sources]


def _analysis_interval(result: xr.Dataset) -> tuple[float, float, str]:
    """Start and end (s) of what percentages refer to, and its name.

    A gait cycle where the Dataset names one (``attrs["cycle_start"]``, ``attrs["cycle_end"]``,
    in s), otherwise the whole trial.
    """
    if "cycle_start" in result.attrs and "cycle_end" in result.attrs:
        return float(result.attrs["cycle_start"]), float(result.attrs["cycle_end"]), "gait cycle"
    time = result.time.values
    return float(time[0]), float(time[-1]), "trial"


def _stance_spans(result: xr.Dataset) -> list[tuple[float, float]]:
    """(start, end) times of each run of ground contact; empty if the foot never leaves it."""
    contact = np.asarray(result.contact.values, dtype=bool)
    if contact.all() or not contact.any():
        return []
    time = result.time.values
    edges = np.flatnonzero(np.diff(np.concatenate([[0], contact.astype(int), [0]])))
    return [
        (float(time[a]), float(time[b - 1])) for a, b in zip(edges[::2], edges[1::2], strict=True)
    ]


def _shade_stance(ax, result: xr.Dataset) -> bool:
    """Shade the stance phases of an axes whose x axis is time; True if anything was shaded."""
    spans = _stance_spans(result)
    for i, (start, end) in enumerate(spans):
        ax.axvspan(
            start, end, color="#E8E8E8", zorder=0, linewidth=0, label="stance" if i == 0 else None
        )
    return bool(spans)


def _time_label(result: xr.Dataset) -> str:
    """x-axis label of a time plot; says so when the foot is in stance throughout."""
    contact = np.asarray(result.contact.values, dtype=bool)
    if contact.all():
        return "time (s) — foot in stance throughout"
    if not contact.any():
        return "time (s) — foot in swing throughout"
    return "time (s) — grey: stance"


def _grid_figure(
    n_rows: int,
    n_columns: int,
    panel: tuple[float, float],
    *,
    margins: tuple[float, float, float, float],
    gaps: tuple[float, float],
    min_width: float = 0.0,
    sharex: bool = True,
    sharey: bool = True,
):
    """A figure of equal panels laid out in inches (a layout engine costs about a second).

    ``panel`` is (width, height), ``margins`` (left, right, top, bottom) and ``gaps`` (between
    columns, between rows), all in inches; returns the figure and its 2-d array of axes.
    """
    from matplotlib.figure import Figure

    panel_width, panel_height = panel
    left, right, top, bottom = margins
    column_gap, row_gap = gaps
    panels_width = n_columns * panel_width + (n_columns - 1) * column_gap
    width = max(left + right + panels_width, min_width)
    height = top + bottom + n_rows * panel_height + (n_rows - 1) * row_gap
    figure = Figure(figsize=(width, height))
    grid = figure.subplots(
        n_rows,
        n_columns,
        sharex=sharex,
        sharey=sharey,
        squeeze=False,
        gridspec_kw={
            "left": left / width,
            "right": (left + panels_width) / width,
            "top": 1 - top / height,
            "bottom": bottom / height,
            "wspace": column_gap / panel_width,
            "hspace": row_gap / panel_height,
        },
    )
    return figure, grid


def _legend_below(figure, handles, labels, n_columns: int) -> None:
    """A figure legend centred at the bottom edge (room for it is in the bottom margin)."""
    height = figure.get_figheight()
    figure.legend(
        handles,
        labels,
        loc="lower center",
        bbox_to_anchor=(0.5, 0.05 / height),
        ncols=n_columns,
        fontsize=9,
        frameon=False,
    )


def _legend_height(n_entries: int, n_columns: int) -> float:
    """Height (inch) of a 9-point legend of so many entries in so many columns."""
    return 0.22 * -(-n_entries // n_columns) + 0.15


# The figure modules use the helpers above, so they are imported after them.
from .grf import grf_check_figure, grf_figure  # noqa: E402
from .power import power_figure, power_split  # noqa: E402
from .stick import arrow_scale, stick_figure  # noqa: E402
