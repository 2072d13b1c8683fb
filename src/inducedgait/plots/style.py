"""What the figures and the report share: colours, labels, sources, shading, layout, rounding.

One source has one colour and one label wherever it is shown (:func:`source_colors`,
:func:`source_label`); the sources asked for are checked once (:func:`check_sources`), and only
a source that induces some acceleration is drawn (:func:`check_drawable`,
:func:`drawable_sources`). Time plots shade the stance phases, the first 100 ms of each stance
that the paper's checks leave out and the frames not analysed (:func:`shade_stance`,
:func:`phase_legend`). Figures are laid out in inches, not by a layout engine
(:func:`grid_figure`, :func:`legend_below`, :func:`legend_height`). Stick figures and the
report's animation join the same points (:func:`stick_chains`) and round their arrow scale and
scale bar alike (:func:`nice_ceil`, :func:`scale_bar_acceleration`).

This module does not import matplotlib until :func:`grid_figure` makes a figure.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import NamedTuple

import numpy as np
import xarray as xr

from ..core.muscles import sets_providing
from ..errors import InputError

__all__ = [
    "EXCLUDED_COLOR",
    "MEASURED_COLOR",
    "NOT_ANALYSED_COLOR",
    "PHASES",
    "REPORT_WIDTH",
    "SCALE_BAR_LENGTH",
    "SIDE_COLORS",
    "STANCE_COLOR",
    "UNSUPPORTED_COLOR",
    "CycleAxis",
    "analysed_cycles",
    "check_drawable",
    "check_sources",
    "cycle_axis",
    "cycle_title",
    "drawable_sources",
    "grid_figure",
    "hat_unsupported",
    "legend_below",
    "legend_height",
    "nice_ceil",
    "not_analysed",
    "phase_legend",
    "plot_cycles",
    "scale_bar_acceleration",
    "shade_cycle",
    "shade_stance",
    "source_colors",
    "source_label",
    "stick_chains",
]

#: Fixed colours of the sources every analysis has: Okabe & Ito's colour-blind-safe palette,
#: its orange darkened (#E69F00, 2.3:1 on white) so that every source's colour has a contrast
#: of at least 3:1 against the white page (WCAG 2.1 for graphics; tests/test_plots_style.py).
_FIXED_COLORS = {
    "gravity": "#0072B2",
    "velocity": "#B86E00",
    "ankle": "#009E73",
    "knee": "#D55E00",
    "hip": "#CC79A7",
    "contralateral": "#8C564B",
    "total": "#000000",
}
#: Colours of the other sources (muscles, the other leg's joints), in the Dataset's order:
#: Paul Tol's muted palette with its pale colours darkened to 3:1 on white or more (teal
#: #44AA99, olive #999933, cyan #88CCEE) or replaced (sand #DDCC77 by a darker rose;
#: #6699CC left out, as it reads like gravity's blue).
_OTHER_COLORS = (
    "#332288",
    "#337A70",
    "#882255",
    "#7A7A29",
    "#1F7A99",
    "#AA4499",
    "#117733",
    "#B5495B",
    "#661100",
)
#: Measured quantities (GRF from the force plate) are drawn in this grey, dashed.
MEASURED_COLOR = "#7F7F7F"
#: Colour of the stance phases shaded behind time plots.
STANCE_COLOR = "#E8E8E8"
#: Colour of the first 100 ms of each stance, which the paper's checks leave out.
EXCLUDED_COLOR = "#FBE3C0"
#: Colour of frames not analysed (the foot on the ground but no plate measures it alone).
NOT_ANALYSED_COLOR = "#F7C9C9"
#: The widest a figure is: the report's column at 100 dots per inch. Units: inch.
REPORT_WIDTH = 10.0
#: The scale bar of a stick figure stands for a round acceleration about this long. Units: cm
#: of the drawing.
SCALE_BAR_LENGTH = 10.0
#: The gait-lab convention: the left leg red, the right blue (figures and the report).
SIDE_COLORS = {"left": "#C62828", "right": "#1565C0"}
#: The analysed leg's points from toe to hip; other legs add a suffix (``mtp_l``).
_LEG = ("mtp", "ankle", "knee", "hip")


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


def source_label(result: xr.Dataset, source: str) -> str:
    """How a source reads in a legend, a title or the report's menu.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`; its ``joint`` coordinate tells which sources are
        joint moments.
    source : str
        A source name of the result.

    Returns
    -------
    str
        ``"<joint> moment"`` for a joint's moment (``"knee moment"``), ``"velocity-dependent"``
        for ``velocity``, the name itself otherwise (``"gravity"``, ``"soleus"``).

    Examples
    --------
    >>> import xarray as xr
    >>> result = xr.Dataset(coords={"joint": ["ankle", "knee", "hip", "ground"]})
    >>> [source_label(result, s) for s in ("knee", "velocity", "gravity", "ground")]
    ['knee moment', 'velocity-dependent', 'gravity', 'ground']
    """
    joints = [str(j) for j in result.joint.values if j != "ground"] if "joint" in result else []
    if source in joints:
        return f"{source} moment"
    if source == "velocity":
        return "velocity-dependent"
    return source


def check_sources(result: xr.Dataset, sources: str | Sequence[str] | None) -> list[str]:
    """The sources asked for, checked against the result's.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`.
    sources : str or sequence of str or None
        One source, several, or ``None`` for all of the result's sources.

    Returns
    -------
    list of str
        The sources, in the order asked for (the result's order for ``None``).

    Raises
    ------
    InputError
        On a source the result does not have, or an empty sequence.

    Examples
    --------
    >>> import xarray as xr
    >>> result = xr.Dataset(coords={"source": ["gravity", "knee", "total"]})
    >>> check_sources(result, "knee"), check_sources(result, None)
    (['knee'], ['gravity', 'knee', 'total'])
    >>> try:
    ...     check_sources(result, ["vasti"])
    ... except InputError as error:
    ...     for part in str(error).split("; "):
    ...         print(part)
    unknown source 'vasti'
    this result has gravity, knee, total
    vasti is a muscle of --muscles lower-limb
    """
    available = [str(s) for s in result.source.values]
    if sources is None:
        return available
    if isinstance(sources, str):
        sources = [sources]
    unknown = [str(s) for s in sources if str(s) not in available]
    if unknown:
        # A muscle of a built-in set that was not loaded: say which --muscles has it.
        hints = [
            f"{name} is a muscle of --muscles {' or '.join(sets_providing(name))}"
            for name in unknown
            if sets_providing(name)
        ]
        raise InputError(
            f"unknown source {', '.join(map(repr, unknown))}; this result has "
            f"{', '.join(available)}" + "".join(f"; {hint}" for hint in hints)
        )
    if not sources:
        raise InputError("no source to plot")
    return [str(s) for s in sources]


def check_drawable(result: xr.Dataset, source: str) -> None:
    """Refuse a source whose arrows would all be zero: it would give an empty picture.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`, with an ``acceleration`` variable.
    source : str
        A source name of the result.

    Raises
    ------
    InputError
        If the source's induced accelerations are all zero or not finite.

    Examples
    --------
    >>> import xarray as xr
    >>> result = xr.Dataset(
    ...     {"acceleration": (("source", "time"), [[0.0, -9.8], [0.0, 0.0]])},
    ...     coords={"source": ["gravity", "knee"]},
    ... )
    >>> check_drawable(result, "gravity")
    >>> check_drawable(result, "knee")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: source 'knee' induces no acceleration in this result ...
    """
    values = result.acceleration.sel(source=source).values
    finite = values[np.isfinite(values)]
    if finite.size == 0 or not np.any(finite != 0):
        raise InputError(
            f"source {source!r} induces no acceleration in this result (all zero or missing): "
            "nothing to draw; is its joint moment or muscle force in the trial?"
        )


def drawable_sources(result: xr.Dataset) -> list[str]:
    """The result's sources that induce some acceleration (:func:`check_drawable`).

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`, with an ``acceleration`` variable.

    Returns
    -------
    list of str
        Those sources, in the result's order; empty if none induces any acceleration.

    Examples
    --------
    >>> import xarray as xr
    >>> result = xr.Dataset(
    ...     {"acceleration": (("source", "time"), [[0.0, -9.8], [0.0, 0.0]])},
    ...     coords={"source": ["gravity", "knee"]},
    ... )
    >>> drawable_sources(result)
    ['gravity']
    """
    names = []
    for name in result.source.values:
        try:
            check_drawable(result, str(name))
        except InputError:
            continue
        names.append(str(name))
    return names


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """``(first, last)`` frame of each run of True."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def _span(time: np.ndarray, first: int, last: int) -> tuple[float, float]:
    """A run of frames as a time span, half a frame interval wider on each side."""
    step = float(np.median(np.diff(time))) if time.size > 1 else 0.0
    return float(time[first]) - step / 2, float(time[last]) + step / 2


#: What :func:`shade_stance` shades: kind -> (legend label, colour).
PHASES = {
    "stance": ("stance", STANCE_COLOR),
    "excluded": ("first 100 ms of stance: not judged", EXCLUDED_COLOR),
    "not analysed": ("not analysed (no plate measures the foot alone)", NOT_ANALYSED_COLOR),
}


def not_analysed(result: xr.Dataset) -> np.ndarray:
    """Find the frames left out of the analysis: ``contact_state`` neither swing nor stance.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`; without a ``contact_state`` variable every frame
        counts as analysed.

    Returns
    -------
    ndarray of bool, shape (n_frames,)
        True where the frame was not analysed.

    Examples
    --------
    >>> import xarray as xr
    >>> state = ["swing", "unmeasured", "stance", "shared"]
    >>> not_analysed(xr.Dataset({"contact_state": ("time", state)})).tolist()
    [False, True, False, True]
    """
    if "contact_state" not in result:
        return np.zeros(result.sizes["time"], dtype=bool)
    state = np.asarray(result["contact_state"].values).astype(str)
    return ~np.isin(state, ["swing", "stance"])


def shade_stance(
    ax, result: xr.Dataset, *, excluded: bool = False, unsupported: bool = True
) -> list[str]:
    """Shade the stance phases behind a plot against time, and what the checks leave out.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes whose x axis is time in s.
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`, with a ``contact`` variable along ``time`` (and a
        ``contact_state``, where the analysis has one).
    excluded : bool, default False
        Also shade the first 100 ms of each stance, which the paper's checks do not judge
        (:func:`~inducedgait.results.validation.stances`).
    unsupported : bool, default True
        Hatch the swing where the HAT has no support (:func:`hat_unsupported`); False for a
        figure the HAT's support does not change (the joint moments).

    Returns
    -------
    list of str
        The kinds shaded, keys of :data:`PHASES` (for :func:`phase_legend`): ``stance``
        (grey), ``excluded`` (orange), ``not analysed`` (red: frames whose
        ``contact_state`` is neither swing nor stance) and ``unsupported`` (hatched: swing
        frames of the one-leg model without the other leg, where the HAT has no support).

    Examples
    --------
    >>> import xarray as xr
    >>> result = xr.Dataset({"contact": ("time", [0, 1, 1, 0])}, coords={"time": [0, 1, 2, 3]})
    >>> figure, axes = grid_figure(1, 1, (3.0, 2.0), margins=(0.5, 0.2, 0.3, 0.5), gaps=(0, 0))
    >>> shade_stance(axes[0, 0], result)
    ['stance']
    """
    time = result.time.values
    contact = np.asarray(result.contact.values, dtype=bool)
    shaded = []
    if contact.any() and not contact.all():
        for first, last in _runs(contact):
            ax.axvspan(*_span(time, first, last), color=STANCE_COLOR, zorder=0, linewidth=0)
        shaded.append("stance")
    if excluded:
        from ..results.validation import WINDOWS, stances

        for stance in stances(result):
            frames = stance.windows[WINDOWS[0]]
            if frames.size:
                ax.axvspan(
                    *_span(time, int(frames[0]), int(frames[-1])),
                    color=EXCLUDED_COLOR,
                    zorder=0,
                    linewidth=0,
                    gid="excluded",
                )
                if "excluded" not in shaded:
                    shaded.append("excluded")
    missing = not_analysed(result)
    for first, last in _runs(missing):
        ax.axvspan(*_span(time, first, last), color=NOT_ANALYSED_COLOR, zorder=0, linewidth=0)
        if "not analysed" not in shaded:
            shaded.append("not analysed")
    if unsupported and hat_unsupported(result):
        for first, last in _runs(~contact & ~missing):
            ax.axvspan(
                *_span(time, first, last),
                facecolor="none",
                edgecolor=UNSUPPORTED_COLOR,
                hatch="///",
                linewidth=0,
                zorder=0,
                gid="unsupported",
            )
            if "unsupported" not in shaded:
                shaded.append("unsupported")
    return shaded


def phase_legend(kinds: Sequence[str]) -> tuple[list, list[str]]:
    """Legend handles and labels of the shading :func:`shade_stance` did.

    Parameters
    ----------
    kinds : sequence of str
        Keys of :data:`PHASES`, as :func:`shade_stance` returns them.

    Returns
    -------
    handles : list of matplotlib.patches.Patch
        One patch in each kind's colour.
    labels : list of str
        What each colour means.

    Examples
    --------
    >>> phase_legend(["stance"])[1]
    ['stance']
    """
    from matplotlib.patches import Patch

    handles = [
        Patch(facecolor="none", edgecolor=PHASES[kind][1], hatch="///")
        if kind == "unsupported"
        else Patch(color=PHASES[kind][1])
        for kind in kinds
    ]
    return handles, [PHASES[kind][0] for kind in kinds]


def grid_figure(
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
    """A figure of equal panels laid out in inches, without a layout engine.

    A layout engine costs about a second per figure of many panels; the figures here know
    their sizes.

    Parameters
    ----------
    n_rows, n_columns : int
        Panels down and across.
    panel : tuple of float
        Width and height of each panel. Units: inch.
    margins : tuple of float
        Left, right, top and bottom margin around the panels (the bottom one holds the legend
        of :func:`legend_below`). Units: inch.
    gaps : tuple of float
        Gap between columns and gap between rows. Units: inch.
    min_width : float, default 0.0
        The figure is at least this wide (room for a legend below); narrower panels are
        centred in it. Units: inch.
    sharex, sharey : bool, default True
        Share the x and the y axes between the panels.

    Returns
    -------
    figure : matplotlib.figure.Figure
        The figure (not attached to pyplot).
    axes : 2-d array of matplotlib.axes.Axes
        The panels, shape ``(n_rows, n_columns)``.

    Examples
    --------
    >>> figure, axes = grid_figure(2, 3, (2.0, 1.5), margins=(0.8, 0.2, 0.5, 0.5), gaps=(0.3, 0.3))
    >>> axes.shape, [round(float(x), 6) for x in figure.get_size_inches()]
    ((2, 3), [7.6, 4.3])
    """
    from matplotlib.figure import Figure

    panel_width, panel_height = panel
    left, right, top, bottom = margins
    column_gap, row_gap = gaps
    panels_width = n_columns * panel_width + (n_columns - 1) * column_gap
    width = max(left + right + panels_width, min_width)
    left += (width - left - right - panels_width) / 2  # centred where min_width widens it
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


def legend_below(figure, handles: Sequence, labels: Sequence[str], n_columns: int) -> None:
    """Put a figure legend centred at the bottom edge, in the room the bottom margin leaves.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        From :func:`grid_figure`, with a bottom margin of at least :func:`legend_height`.
    handles : sequence of matplotlib.artist.Artist
        The legend's handles.
    labels : sequence of str
        Their labels.
    n_columns : int
        Columns of the legend.

    Examples
    --------
    >>> figure, axes = grid_figure(1, 1, (3.0, 2.0), margins=(0.5, 0.2, 0.3, 0.8), gaps=(0, 0))
    >>> lines = axes[0, 0].plot([0, 1], [0, 1], label="a line")
    >>> legend_below(figure, *axes[0, 0].get_legend_handles_labels(), 1)
    >>> [text.get_text() for text in figure.legends[0].get_texts()]
    ['a line']
    """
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


def legend_height(n_entries: int, n_columns: int) -> float:
    """The height a 9-point legend of :func:`legend_below` takes.

    Parameters
    ----------
    n_entries : int
        Entries in the legend.
    n_columns : int
        Columns of the legend.

    Returns
    -------
    float
        0.22 inch per row and 0.15 inch besides. Units: inch.

    Examples
    --------
    >>> round(legend_height(5, 2), 2)
    0.81
    """
    return 0.22 * -(-n_entries // n_columns) + 0.15


def nice_ceil(value: float) -> float:
    """The smallest 1, 2 or 5 × 10^k that is at least a positive value.

    Parameters
    ----------
    value : float
        A positive number. Units: any.

    Returns
    -------
    float
        1, 2 or 5 × 10^k, ≥ ``value`` (up to a relative 1e-12). Units: those of ``value``.

    Examples
    --------
    >>> nice_ceil(0.3), nice_ceil(2.0), nice_ceil(7.5)
    (0.5, 2.0, 10.0)
    """
    exponent = math.floor(math.log10(value))
    for mantissa in (1.0, 2.0, 5.0, 10.0):
        nice = mantissa * 10.0**exponent
        if nice >= value * (1 - 1e-12):
            return nice
    return 10.0 ** (exponent + 1)  # pragma: no cover - the loop ends at 10


def scale_bar_acceleration(scale: float) -> float:
    """The round acceleration that a stick figure's scale bar stands for.

    Parameters
    ----------
    scale : float
        The arrow scale: an arrow 1 cm long on the drawing stands for ``scale`` m/s².
        Units: m/s² per cm of the drawing.

    Returns
    -------
    float
        :func:`nice_ceil` of the acceleration a bar :data:`SCALE_BAR_LENGTH` (10 cm) long
        stands for. Units: m/s².

    Examples
    --------
    >>> scale_bar_acceleration(0.5), scale_bar_acceleration(0.3)
    (5.0, 5.0)
    """
    return nice_ceil(SCALE_BAR_LENGTH * float(scale))


def stick_chains(points: Sequence[str]) -> list[list[str]]:
    """The polylines of a stick figure: each leg from toe to hip, and the HAT from hip to shoulder.

    Parameters
    ----------
    points : sequence of str
        The result's point names (``result.point.values``): ``mtp, ankle, knee, hip,
        shoulder``, and the other leg's with its suffix (``mtp_l``, …) in the two-legged model.

    Returns
    -------
    list of list of str
        Point names to join in order; a leg of fewer than two points is left out.

    Examples
    --------
    >>> stick_chains(["mtp", "ankle", "knee", "hip", "shoulder", "ankle_l", "knee_l", "hip_l"])
    [['mtp', 'ankle', 'knee', 'hip'], ['ankle_l', 'knee_l', 'hip_l'], ['hip', 'shoulder']]
    """
    suffixes = ["", *(s for s in ("_l", "_r") if any(p.endswith(s) for p in points))]
    chains = []
    for suffix in suffixes:
        chain = [p + suffix for p in _LEG if p + suffix in points]
        if len(chain) > 1:
            chains.append(chain)
    if "hip" in points and "shoulder" in points:
        chains.append(["hip", "shoulder"])
    return chains


#: Swing frames where the HAT has no support (one-leg model, no other leg): hatched grey.
UNSUPPORTED_COLOR = "#9E9E9E"
PHASES["unsupported"] = ("swing: the HAT has no support (no other leg given)", UNSUPPORTED_COLOR)
#: Samples of a gait cycle on which the mean of the cycles is drawn (every 1 %).
_CYCLE_SAMPLES = 101


class CycleAxis(NamedTuple):
    """The gait cycles a figure draws on 0–100 %, and what it leaves out.

    Parameters
    ----------
    frames : list of ndarray of int
        Each cycle's frames, heel strike to heel strike.
    percent : list of ndarray of float
        Their % of the cycle. Units: %.
    toe_off : float
        The stance's end, mean over the cycles. Units: % of the cycle.
    excluded : float
        The first 100 ms of stance, mean over the cycles. Units: % of the cycle.
    spans : list of tuple of float
        Each cycle's start and end. Units: s.
    left_out : list of tuple of float
        The stances not drawn (cut by the record or by frames not analysed). Units: s.

    Examples
    --------
    >>> CycleAxis([], [], 60.0, 9.0, [], []).toe_off
    60.0
    """

    frames: list
    percent: list
    toe_off: float
    excluded: float
    spans: list
    left_out: list


def analysed_cycles(result: xr.Dataset) -> list[tuple[float, float, int, int]]:
    """The gait cycles whose stance (the first that starts in them) is whole and analysed.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze` (``attrs["heel_strikes"]``, ``contact``).

    Returns
    -------
    list of (float, float, int, int)
        Each cycle's start and end (heel strikes) and its stance's first and last frame.
        Units: s (the frames: indices).

    Examples
    --------
    >>> import inducedgait
    >>> analysed_cycles(inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0))
    []
    """
    from ..core.events import gait_cycles
    from ..results.stances import stance_frames

    time = result.time.values
    half_frame = 0.5 * float(np.median(np.diff(time))) if time.size > 1 else 0.0
    whole = [(a, b - 1) for a, b in stance_frames(result) if a > 0 and b < time.size and b - a > 1]
    found = []
    for a, b in gait_cycles(np.asarray(result.attrs.get("heel_strikes", []), dtype=float)):
        inside = [(f, e) for f, e in whole if a - half_frame <= time[f] < b and time[e] <= b]
        if inside:
            found.append((float(a), float(b), *inside[0]))
    return found


def cycle_axis(result: xr.Dataset) -> CycleAxis | None:
    """The gait cycles to draw time figures on, or None (then seconds) without one.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`.

    Returns
    -------
    CycleAxis or None
        The cycles of :func:`analysed_cycles` with their frames and % of the cycle.

    Examples
    --------
    >>> import inducedgait
    >>> cycle_axis(inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0)) is None
    True
    """
    cycles = analysed_cycles(result)
    if not cycles:
        return None
    time = result.time.values
    frames, percent, toe_offs, excluded, spans = [], [], [], [], []
    for a, b, first, last in cycles:
        chosen = np.flatnonzero((time >= a - 1e-9) & (time <= b + 1e-9))
        frames.append(chosen)
        percent.append(100.0 * (time[chosen] - a) / (b - a))
        toe_offs.append(100.0 * (time[last] - a) / (b - a))
        excluded.append(100.0 * (time[first] + 0.1 - a) / (b - a))
        spans.append((a, b))
    drawn = {first for _, _, first, _ in cycles}
    contact = np.asarray(result.contact.values, dtype=bool)
    left_out = [
        (float(time[f]), float(time[e]))
        for f, e in _runs(contact)
        if f not in drawn and not any(a <= time[f] < b for a, b in spans)
    ]
    return CycleAxis(
        frames, percent, float(np.mean(toe_offs)), float(np.mean(excluded)), spans, left_out
    )


def plot_cycles(ax, axis: CycleAxis, values: np.ndarray, **style) -> None:
    """Draw a series on 0–100 % of each gait cycle: every cycle thin, their mean on top.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes whose x axis is % of the gait cycle.
    axis : CycleAxis
        From :func:`cycle_axis`.
    values : ndarray, shape (n_frames,)
        The series against time. Units: those of the series (W, N, …).
    **style
        Line properties of the mean (or of the one cycle); ``gid`` names the mean.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> axis = CycleAxis([np.arange(3)], [np.array([0.0, 50.0, 100.0])], 60.0, 9.0, [], [])
    >>> plot_cycles(ax, axis, np.array([1.0, 2.0, 3.0]), color="k")
    >>> len(ax.lines)
    1
    """
    if len(axis.frames) == 1:
        ax.plot(axis.percent[0], values[axis.frames[0]], **style)
        return
    grid = np.linspace(0.0, 100.0, _CYCLE_SAMPLES)
    thin = {k: v for k, v in style.items() if k in ("color", "linestyle")}
    width = float(style.get("linewidth", 1.4))
    curves = []
    for frames, percent in zip(axis.frames, axis.percent, strict=True):
        ax.plot(percent, values[frames], linewidth=0.6 * width, alpha=0.45, **thin)
        curves.append(np.interp(grid, percent, values[frames]))
    ax.plot(grid, np.mean(curves, axis=0), **style)


def shade_cycle(ax, result: xr.Dataset, axis: CycleAxis, *, excluded: bool = False) -> list[str]:
    """Shade the stance (0 to toe-off, marked), and the swing where the HAT has no support.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes whose x axis is % of the gait cycle.
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`.
    axis : CycleAxis
        From :func:`cycle_axis`.
    excluded : bool, default False
        Also shade the first 100 ms of stance, which the paper's checks do not judge.

    Returns
    -------
    list of str
        The kinds shaded, keys of :data:`PHASES`.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> import xarray as xr
    >>> axis = CycleAxis([np.arange(3)], [np.array([0.0, 50.0, 100.0])], 60.0, 9.0, [], [])
    >>> shade_cycle(Figure().subplots(), xr.Dataset(coords={"source": ["gravity"]}), axis)
    ['stance', 'unsupported']
    """
    ax.axvspan(0.0, axis.toe_off, color=STANCE_COLOR, zorder=0, linewidth=0)
    ax.axvline(axis.toe_off, color="#666666", linewidth=1.0, linestyle="--", zorder=0.5)
    kinds = ["stance"]
    if excluded:
        ax.axvspan(0.0, axis.excluded, color=EXCLUDED_COLOR, zorder=0, linewidth=0)
        kinds.append("excluded")
    if hat_unsupported(result):
        ax.axvspan(
            axis.toe_off,
            100.0,
            facecolor="none",
            edgecolor=UNSUPPORTED_COLOR,
            hatch="///",
            linewidth=0,
            zorder=0,
            gid="unsupported",
        )
        kinds.append("unsupported")
    ax.set_xlim(0.0, 100.0)
    return kinds


def hat_unsupported(result: xr.Dataset) -> bool:
    """Whether the HAT has no support in the analysed leg's swing (no other leg given).

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`.

    Returns
    -------
    bool
        True for the one-leg model without a ``contralateral`` source (False for a dataset
        without sources).

    Examples
    --------
    >>> import xarray as xr
    >>> hat_unsupported(xr.Dataset(coords={"source": ["gravity", "total"]}))
    True
    """
    if "source" not in result.coords:
        return False
    sources = [str(s) for s in result.source.values]
    return result.attrs.get("model_kind", "one-leg") == "one-leg" and "contralateral" not in sources


def cycle_title(axis: CycleAxis) -> str:
    """What a figure on the gait cycle shows and leaves out, for its title.

    Parameters
    ----------
    axis : CycleAxis
        From :func:`cycle_axis`.

    Returns
    -------
    str
        E.g. ``1 gait cycle (4.04–5.31 s), toe-off at 65 %; partial stances not drawn: …``.

    Examples
    --------
    >>> cycle_title(CycleAxis([0], [0], 60.0, 9.0, [(0.0, 1.1)], []))
    '1 gait cycle (0.00–1.10 s), toe-off at 60 % (dashed line)'
    """
    spans = ", ".join(f"{a:.2f}–{b:.2f} s" for a, b in axis.spans)
    n = len(axis.spans)
    text = (
        f"{n} gait cycle{'s' if n > 1 else ''} ({spans}"
        f"{'; thin: each, thick: their mean' if n > 1 else ''}), toe-off at "
        f"{axis.toe_off:.0f} % (dashed line)"
    )
    if axis.left_out:
        text += "; partial stances not drawn: " + ", ".join(
            f"{a:.2f}–{b:.2f} s" for a, b in axis.left_out
        )
    return text
