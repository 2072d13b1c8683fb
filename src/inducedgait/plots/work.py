"""Work of each source per stance phase: the bars of ``work.csv`` (Hof & Otten 2005, §3.3).

:func:`work_figure` draws, for the first complete stance, one group of bars per source: the
work it does on the HAT's horizontal, vertical and rotational motion and on the leg, over the
whole stance and over its push-off, the numbers of :func:`~inducedgait.results.summary.work_table`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from ..errors import InputError
from ..results.summary import work_table
from .style import REPORT_WIDTH, source_label

__all__ = ["WORK_PARTS", "work_figure"]

#: The parts drawn, their labels and colours (those of the power figure).
WORK_PARTS = {
    "hat_horizontal": ("HAT horizontal", "#1F4E79"),
    "hat_vertical": ("HAT vertical", "#2E86C1"),
    "hat_rotational": ("HAT rotational", "#5DADE2"),
    "leg": ("leg", "#A0522D"),
}


def work_figure(result: xr.Dataset, work: pd.DataFrame | None = None) -> Figure:
    """Draw each source's work on the HAT and the leg as bars, per phase of the first stance.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`. Not modified.
    work : pandas.DataFrame, optional
        Its :func:`~inducedgait.results.summary.work_table`, if already made.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels (``stance``, ``push-off``), one group of bars per source (``total`` and
        ``muscles`` left out), one bar per part of :data:`WORK_PARTS`
        (``gid="work:<phase>:<source>:<part>"``, height the table's ``work``, J).

    Raises
    ------
    InputError
        Without a complete stance (``work.csv`` is then empty).

    Examples
    --------
    >>> import inducedgait
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)  # one complete stance
    >>> result = inducedgait.analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> figure = work_figure(result)
    >>> [ax.get_title(loc="left") for ax in figure.axes]
    ['stance 1, whole', 'stance 1, push-off']
    """
    work = work_table(result) if work is None else work
    if work.empty:
        raise InputError(
            "no complete stance is analysed, so work.csv has no rows to draw (a stance needs "
            "a plate that measures the foot alone in every frame)"
        )
    first = work[work["stance"] == work["stance"].min()]
    sources = [
        str(s) for s in result.source.values if str(s) != "total" and str(s) in set(first.source)
    ]
    phases = [phase for phase in ("stance", "push-off") if phase in set(first.phase)]
    figure = Figure(figsize=(REPORT_WIDTH, 3.6), layout="constrained")
    axes = figure.subplots(1, len(phases), sharey=True, squeeze=False)[0]
    width = 0.8 / len(WORK_PARTS)
    positions = np.arange(len(sources))
    for ax, phase in zip(axes, phases, strict=True):
        rows = first[first["phase"] == phase].set_index(["source", "part"])["work"]
        start, end = first[first["phase"] == phase][["start", "end"]].iloc[0]
        for j, (part, (_, color)) in enumerate(WORK_PARTS.items()):
            heights = [float(rows.get((source, part), np.nan)) for source in sources]
            bars = ax.bar(positions + (j - 1.5) * width, heights, width, color=color)
            for bar, source in zip(bars, sources, strict=True):
                bar.set_gid(f"work:{phase}:{source}:{part}")
        ax.axhline(0.0, color="#777777", linewidth=0.8)
        ax.set_xticks(positions, [source_label(result, s) for s in sources], rotation=30)
        ax.set_title(
            f"stance {int(first['stance'].iloc[0])}, {'whole' if phase == 'stance' else phase}",
            loc="left",
            fontsize=10,
        )
        ax.text(
            0.99,
            0.98,
            f"{start:.2f}–{end:.2f} s",
            transform=ax.transAxes,
            ha="right",
            va="top",
            fontsize=8.5,
            color="#555555",
        )
        ax.grid(True, axis="y", color="#EEEEEE", linewidth=0.6)
    axes[0].set_ylabel("work (J)")
    figure.legend(
        [Patch(color=color) for _, color in WORK_PARTS.values()],
        [label for label, _ in WORK_PARTS.values()],
        loc="outside lower center",
        ncols=len(WORK_PARTS),
        frameon=False,
        fontsize=9,
    )
    return figure
