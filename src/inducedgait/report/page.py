"""The report page: its figures rendered and embedded, its sections in order, its files written.

:func:`write_report` renders the figures of :mod:`inducedgait.plots` (each as PNG by default,
SVG or both on request, each drawn once per file by :mod:`~inducedgait.report.render`, in
several processes from the command line) and assembles ``report.html``: the trial and the
data notes (:mod:`~inducedgait.report.summary`), the paper's checks with pass or fail, the
stick figures (the paper's Fig. 1), the animated stick figure
(:mod:`~inducedgait.report.animation`), the power (Fig. 2) and the ground-reaction figures,
each with a sentence on how to read it, then the settings used and the body model, with the
style sheet ``report.css`` (a package file, read when a report is written) inline.
A result with bands (``analyze(..., uncertainty=N)``) shows them on Fig. 1 (an ellipse at each
arrow's tip) and Fig. 2 (shading), each caption saying how to read them, and gains a section
of its own (:mod:`~inducedgait.report.uncertainty`): what the bands are, the trunk's
acceleration over time with its bands, and the sensitivity table. Without bands none of this
is there.

Every figure is at most :data:`~inducedgait.plots.style.REPORT_WIDTH` inches wide and rendered
at 100 dots per inch, so that the page shows it at its own size, never shrunk.

Nothing is written until every figure is rendered; then each file goes to a temporary file in
the folder and is renamed into place with :func:`os.replace`, ``report.html`` last, so a failure
leaves no half-written report.
"""

from __future__ import annotations

import base64
import html
import json
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from importlib import metadata, resources
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib.figure import Figure

from ..core.options import FIGURE_FORMAT
from ..errors import InputError
from ..io import LAB_SUFFIXES
from ..io.writers import write_files_atomic
from ..plots import (
    arrow_scale,
    grf_check_figure,
    grf_figure,
    hat_acceleration_figure,
    lab_moments_figure,
    power_figure,
    stick_figure,
    work_figure,
)
from ..plots.stick import default_stick_sources, stick_instants
from ..plots.style import SIDE_COLORS, check_drawable, check_sources, drawable_sources
from ..results.lab import has_lab_moments
from ..results.summary import source_readings, work_table
from ..results.validation import LIMITS, moment_sources, validation_summary
from .animation import animation_data, animation_section
from .answer import answer_section, leg_name
from .muscles import muscle_figures, muscles_section
from .render import figure_formats, render_all
from .summary import (
    checks_section,
    lab_table,
    readable,
    settings_section,
    summary_section,
    work_html,
)
from .uncertainty import SENSITIVITY_GUIDE, has_bands, sensitivity_html, uncertainty_intro

__all__ = ["REPORT_NAME", "report_files", "version", "write_report"]

#: The page's file name in the report's folder.
REPORT_NAME = "report.html"
#: The page's style sheet, a file of this package.
_STYLE_FILE = "report.css"
#: The sections of figures, key -> heading; the animation comes after the stick figures.
_HEADINGS = {
    "validation": "The paper's checks",
    "stick": "Induced accelerations (Fig. 1 of the paper)",
    "power": "Power (Fig. 2 of the paper)",
    "work": "Work of each source, per stance and push-off",
    "grf": "Ground reaction force",
    "moments": "Joint moments against the lab's own",
    "uncertainty": "How sure: bands from versions of the inputs",
}


#: What to change where a figure cannot be drawn, per figure; :data:`_REMEDY` otherwise.
_REMEDIES = {
    "stick": "Choose other instants (--instants, % of the gait cycle) or sources (--source) "
    "that the analysis has at analysed frames.",
}
_REMEDY = "See the data notes for the frames that are not analysed and the options that change it."
#: The "settings used" line on the figure files, per figure format.
_FORMAT_NOTE = {
    "png": "PNG, 100 dpi (--figure-format svg or both for vector SVG)",
    "svg": "SVG, vector (shown in the page)",
    "both": "PNG, 100 dpi (shown in the page), and SVG, vector",
}


@dataclass(frozen=True)
class _PlannedFigure:
    """A figure of the report, still to be made: its file stem, title, caption and section."""

    stem: str
    title: str
    caption: str
    make: Callable[[], Figure]
    section: str


def version() -> str:
    """The version of inducedgait that writes the report (and ``inducedgait --version``).

    Returns
    -------
    str
        The installed package's version, or ``"unknown"`` when it runs from a source tree
        that is not installed.

    Examples
    --------
    >>> version() != ""
    True
    """
    try:
        return metadata.version("inducedgait")
    except metadata.PackageNotFoundError:  # pragma: no cover - running from a source tree
        return "unknown"


def _figures(
    result: xr.Dataset, stick_sources: list[str], percent: Sequence[float] | None
) -> list[_PlannedFigure]:
    """The report's figures in the page's order; the checks and GRF where there are data."""
    has_contact = bool(np.asarray(result.contact.values, dtype=bool).any())
    has_measured = bool(np.isfinite(result.grf_measured.values).any())
    has_total = "total" in result.source.values
    banded = has_bands(result)
    n_versions = result.attrs.get("uncertainty_samples")
    figures = []
    if has_contact and has_total and (has_measured or moment_sources(result)):
        figures.append(
            _PlannedFigure(
                "grf_check",
                "The paper's checks",
                "How to read it: in the upper panels the model's ground reaction force "
                "(black) should lie on the measured one (grey dashes); in the lower panels "
                "every difference should stay between the red dotted limits outside the "
                "orange bands, the first 100 ms of each stance, which the paper leaves out. "
                "The titles give the largest difference and pass or fail, the numbers of "
                "the table above and of validation_summary.csv.",
                lambda: grf_check_figure(result),
                "validation",
            )
        )
    figures.append(
        _PlannedFigure(
            "stick",
            "The stance leg at four instants and what each source does to it",
            "How to read it: each panel shows one source alone; the stance leg and the "
            "trunk (HAT) are drawn at each instant in its own line style, and an arrow from "
            "each segment's centre of mass points along the acceleration the source gives it, "
            "its length read against the scale bar (one scale in every panel, so lengths "
            "compare across panels; the title gives it). Each instant has its own grey, line "
            "style and centre-of-pressure marker. An arrow pointing right, on the trunk, means the "
            "source drives the body forward; up, that it supports it."
            + (
                " The shaded ellipse at each arrow's tip is where 90 % of the tips of the "
                f"{n_versions} versions of the inputs would lie (from their spread in x and y "
                "and its correlation): where an ellipse reaches back to the arrow's start, even "
                "the direction of the acceleration is uncertain."
                if banded
                else ""
            ),
            lambda: stick_figure(result, stick_sources, percent=percent),
            "stick",
        )
    )
    figures.append(
        _PlannedFigure(
            "power",
            "Where each source's power goes",
            "How to read it: a line above zero means the source adds energy to that part of "
            "the body (the trunk's forward, upward or rotational motion, or the leg); their sum "
            "(black) should lie on the source's own power Pm (the wide grey band) for a joint "
            "moment or muscle; the text above each panel says whether their largest difference "
            "after the first 100 ms of stance keeps the paper's "
            f"{LIMITS['power'].text} or by how much it misses it."
            + (
                " The shading behind each line holds 90 % of the "
                f"{n_versions} versions of the inputs (5 … 95 %), each part's and their sum's "
                "(grey) taken version by version; where a band straddles zero, even the "
                "direction of that power is uncertain. Pm is drawn without a band."
                if banded
                else ""
            ),
            lambda: power_figure(result),
            "power",
        )
    )
    figures.append(
        _PlannedFigure(
            "work",
            "Work of each source on the HAT and the leg",
            "How to read it: each bar is the work one source does on one part of the body's "
            "motion over the first complete stance (left) and its push-off (right), the "
            "numbers of the table above and of work.csv; a bar above zero adds energy to it.",
            lambda: work_figure(result),
            "work",
        )
    )
    if banded:
        figures.append(
            _PlannedFigure(
                "hat_acceleration",
                "The trunk's acceleration over time, with its bands",
                "How to read it: each row is one source, the line the forward (left) or upward "
                "(right) acceleration it gives the trunk's (HAT's) centre of mass, the shading "
                f"the range that holds 90 % of the {n_versions} versions of the inputs "
                "(5 … 95 %), and the grey lines the same under the other contact models, which "
                "are not in the band; where the shading straddles zero, even the sign of the "
                "push is uncertain.",
                lambda: hat_acceleration_figure(result),
                "uncertainty",
            )
        )
    if has_contact:
        figures.append(
            _PlannedFigure(
                "grf",
                "Each source's share of the ground reaction force",
                "How to read it: each line is the part of the ground reaction force one source "
                "is responsible for; they add up to the thick black total, which should match "
                "the measured force (grey dashes). The vertical force supports the body; a "
                "negative horizontal force brakes it, a positive one propels it.",
                lambda: grf_figure(result),
                "grf",
            )
        )
    if has_lab_moments(result):
        figures.append(
            _PlannedFigure(
                "lab_moments",
                "Our joint moments against the lab's own",
                "How to read it: in each panel our joint moment from inverse dynamics (black) "
                "should follow the one the lab's pipeline wrote into the file (grey dashes) in "
                "the stances (grey); the title gives the RMS difference over the complete "
                "stances and the correlation, the numbers of the table above (inducedgait "
                "inverse writes them to lab_comparison.csv). Where the lab had no plate under "
                "the foot, its moments are zero or missing.",
                lambda: lab_moments_figure(result),
                "moments",
            )
        )
    return figures


Results = xr.Dataset | Mapping[str, xr.Dataset]


def _legs(results: Results) -> dict[str, xr.Dataset]:
    """Side -> analysis; a single analysis is the trial's one leg (side ``""``)."""
    if isinstance(results, xr.Dataset):
        return {_side_of(results): results}
    if isinstance(results, Mapping) and results:
        legs = dict(results)
        for side, result in legs.items():
            if side not in ("right", "left") or not isinstance(result, xr.Dataset):
                raise InputError(
                    "expected an analysis result (xarray.Dataset), or a mapping of 'right' "
                    f"and 'left' to results, got {side!r}: {type(result)}"
                )
        return legs
    raise InputError(f"expected an analysis result (xarray.Dataset), got {type(results)}")


def _side_of(result: xr.Dataset) -> str:
    """The side of a lab file's analysed leg (``right``, ``left``); ``""`` for a table's."""
    trial = str(result.attrs.get("trial", ""))
    if Path(trial).suffix.lower() not in LAB_SUFFIXES:
        return ""
    return str(json.loads(result.attrs.get("options", "{}")).get("side", ""))


@dataclass(frozen=True)
class _Leg:
    """One leg's part of the report: its result, sources, instants and tables."""

    side: str
    result: xr.Dataset
    stick_sources: list[str]
    drawable: list[str]
    instants_text: str
    readings: pd.DataFrame
    summary: pd.DataFrame


def _prepare(side: str, result: xr.Dataset, sources, percent) -> _Leg:
    """Check one leg's result and the report's settings before anything is drawn."""
    if "analysed" in result and not bool(result["analysed"].any()):
        raise InputError(
            "no frame is analysed (a foot on the ground that no plate measures alone in every "
            "frame; see the notes): nothing to report",
            file=str(result.attrs.get("trial")),
        )
    drawable = drawable_sources(result)
    if not drawable:
        raise InputError("no source induces any acceleration: nothing to report")
    if sources is not None:
        stick_sources = check_sources(result, sources)
        for name in stick_sources:
            check_drawable(result, name)
    else:
        stick_sources = default_stick_sources(result) or drawable[:1]
    instants = stick_instants(result, percent)  # checks the instants before anything is drawn
    has_total = "total" in result.source.values
    summary = validation_summary(result) if has_total else pd.DataFrame(columns=["window"])
    readings = source_readings(result, work_table(result))
    return _Leg(side, result, stick_sources, drawable, instants.text, readings, summary)


def report_files(
    results: Results,
    *,
    sources: str | Sequence[str] | None = None,
    percent: Sequence[float] | None = None,
    figure_format: str = FIGURE_FORMAT,
    jobs: int = 1,
) -> dict[str, bytes]:
    """The report's files, rendered: ``report.html`` last, every figure as PNG (or SVG, both).

    Parameters
    ----------
    results : xarray.Dataset, or mapping of str to xarray.Dataset
        From :func:`~inducedgait.analyze`; or ``{"right": …, "left": …}``, both legs of one
        trial, shown side by side (left red, right blue). Not modified.
    sources : str or sequence of str, optional
        As :func:`write_report`.
    percent : sequence of float, optional
        As :func:`write_report`. Units: %.
    figure_format : {"png", "svg", "both"}, default "png"
        As :func:`write_report`.
    jobs : int, default 1
        Processes to draw the figures in (:func:`~inducedgait.report.render.render_all`);
        the files are the same.

    Returns
    -------
    dict of str to bytes
        File name -> content; with two legs each figure's name ends in ``_right`` or
        ``_left``.

    Raises
    ------
    InputError
        As :func:`write_report`, before anything is drawn. A figure that cannot be drawn
        raises nothing: a note in its place says why and what to change.

    Examples
    --------
    >>> import inducedgait
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)  # one complete stance
    >>> result = inducedgait.analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> sorted(report_files(result, sources=["knee"]))[-1]
    'work.png'
    """
    formats = figure_formats(figure_format)
    legs = [_prepare(side, result, sources, percent) for side, result in _legs(results).items()]
    # Every figure of the page, the muscles' too, drawn in one go (in `jobs` processes).
    planned = [
        (leg, figure) for leg in legs for figure in _figures(leg.result, leg.stick_sources, percent)
    ]
    muscles = {leg.side: muscle_figures(leg.result) for leg in legs}
    makers = [figure.make for _, figure in planned]
    makers += [make for leg in legs for make in muscles[leg.side].values()]
    drawn = iter(render_all(makers, formats, jobs=jobs))
    files: dict[str, bytes] = {}
    # section -> side -> its parts, so that each leg's tables and figures stay together
    sections: dict[str, dict[str, list[str]]] = {
        key: {leg.side: [] for leg in legs} for key in _HEADINGS
    }
    for leg, figure in planned:
        suffix = f"_{leg.side}" if len(legs) > 1 else ""
        stem = f"{figure.stem}{suffix}"
        title = f"{leg_name(leg.side).capitalize()}: {figure.title}" if suffix else figure.title
        figure_files = next(drawn)
        if isinstance(figure_files, str):  # the figure's place says why; the rest is drawn
            sections[figure.section][leg.side].append(
                _missing_figure_html(figure, title, figure_files)
            )
            continue
        files |= {f"{stem}.{kind}": data for kind, data in figure_files.items()}
        sections[figure.section][leg.side].append(
            _figure_html(stem, title, figure.caption, figure_files, SIDE_COLORS.get(leg.side))
        )
    muscles_drawn = {leg.side: {stem: next(drawn) for stem in muscles[leg.side]} for leg in legs}

    first = legs[0]
    animation = animation_section(
        animation_data(
            first.result,
            sources=first.drawable,
            scale=arrow_scale(first.result, first.drawable, instants=first.result.time.values),
        ),
        first.stick_sources[0],
    )
    settings = {
        "figure files": _FORMAT_NOTE[figure_format],
        "stick figures": ", ".join(first.stick_sources),
        "stick figure instants": "; ".join(
            f"{leg_name(leg.side)}: {leg.instants_text}" if leg.side else leg.instants_text
            for leg in legs
        ),
    }
    body = [
        answer_section(
            {leg.side: leg.result for leg in legs},
            {leg.side: leg.readings for leg in legs},
            {leg.side: leg.summary for leg in legs},
            {leg.side: leg.stick_sources for leg in legs},
        )
    ]
    tables = {
        "validation": checks_section,
        "work": lambda result: work_html(result, work_table(result)),
        "moments": lab_table,
    }

    def parts(key: str) -> list[str]:
        """A section's parts, leg by leg: heading, the leg's table, its figures."""
        found = []
        for leg in legs:
            own = [tables[key](leg.result)] if key in tables else []
            own = [part for part in own + sections[key][leg.side] if part]
            if own:
                found += [_leg_heading(leg, len(legs)), *own]
        return found

    for key in ("validation", "stick"):
        if parts(key):
            body.append(_section(key, _HEADINGS[key], parts(key)))
    body.append(animation)
    for key in ("power", "work", "grf", "moments"):
        if parts(key):
            body.append(_section(key, _HEADINGS[key], parts(key)))
    for leg in legs:
        if has_bands(leg.result):
            table = (
                '<figure id="sensitivity"><div class="table">'
                f"{sensitivity_html(leg.result)}</div><figcaption><b>What moves each peak.</b> "
                f"{html.escape(SENSITIVITY_GUIDE)} The same numbers are in the sensitivity.csv "
                "that analyze writes.</figcaption></figure>"
            )
            body.append(
                _section(
                    "uncertainty",
                    _HEADINGS["uncertainty"],
                    [uncertainty_intro(leg.result), *sections["uncertainty"][leg.side], table],
                )
            )
            break
    for leg in legs:  # issue 21: each leg's muscles, a section of their own
        suffix = f"_{leg.side}" if len(legs) > 1 else ""
        muscles, muscle_files = muscles_section(
            leg.result,
            suffix=suffix,
            heading=_leg_heading(leg, len(legs)),
            drawn=muscles_drawn[leg.side],
        )
        if muscles:
            body.append(muscles)
            files |= muscle_files
    body.append(
        "".join(summary_section(leg.result, heading=_leg_title(leg, len(legs))) for leg in legs)
    )
    body.append(settings_section(first.result, settings))
    files[REPORT_NAME] = _page(first.result, body).encode("utf-8")
    return files


def _leg_title(leg: _Leg, n_legs: int) -> str:
    return f"Trial: {leg_name(leg.side)}" if n_legs > 1 else "Trial"


def _leg_heading(leg: _Leg, n_legs: int) -> str:
    if n_legs < 2:
        return ""
    color = SIDE_COLORS[leg.side]
    return f'<h3 style="color:{color}">{html.escape(leg_name(leg.side).capitalize())}</h3>'


def write_report(
    result: Results,
    directory: str | os.PathLike[str],
    *,
    sources: str | Sequence[str] | None = None,
    percent: Sequence[float] | None = None,
    figure_format: str = FIGURE_FORMAT,
    jobs: int = 1,
) -> Path:
    """Write ``report.html``, one self-contained page, and every figure as PNG (or SVG, both).

    Parameters
    ----------
    result : xarray.Dataset, or mapping of str to xarray.Dataset
        From :func:`~inducedgait.analyze`; or ``{"right": …, "left": …}``, both legs of one
        trial, shown side by side. Not modified.
    directory : str or path-like
        Folder of the report; created (with its parents) if missing. Files of the same names
        (``report.html``, ``stick.png``, ``power.svg``, …) are replaced.
    sources : str or sequence of str, optional
        The panels of the stick figures, and the source the animation starts with (the
        first); default :func:`~inducedgait.plots.stick.default_stick_sources`, the paper's
        soleus, gastrocnemius and gravity where the analysis has the muscles.
    percent : sequence of float, optional
        The stick figures' instants, % of the gait cycle; default the paper's 21, 39, 48 and
        57 % (:func:`~inducedgait.plots.stick.stick_instants`). Units: %.
    figure_format : {"png", "svg", "both"}, default "png"
        The files of each figure: ``png`` (100 dpi, shown in the page), ``svg`` (vector,
        shown in the page instead) or ``both`` (the page shows the PNG). Each figure is drawn
        once per file.
    jobs : int, default 1
        Processes to draw the figures in (``inducedgait analyze --report`` draws in up to
        four, :func:`~inducedgait.report.render.report_jobs`); the files are the same.

    Returns
    -------
    pathlib.Path
        The report, ``directory / "report.html"``.

    Raises
    ------
    InputError
        On an unknown or empty source, an instant outside the trial, a result with no frame
        analysed, an unknown figure format, a folder that cannot be created or written
        (nothing half-written is left behind). A figure that cannot be drawn is a note in its
        place, not an error.

    Notes
    -----
    The page needs no network: figures are base64 PNG (SVG with ``figure_format="svg"``),
    the animation's numbers JSON
    (:func:`~inducedgait.report.animation_data`), the script and style inline. Appending
    ``#autoplay`` to its URL starts the animation on load.

    Examples
    --------
    >>> import tempfile
    >>> import inducedgait
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)  # one complete stance
    >>> result = inducedgait.analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = write_report(result, folder, sources=["knee"])
    ...     names = sorted(p.name for p in path.parent.iterdir())
    >>> path.name, names[:4]
    ('report.html', ['grf.png', 'grf_check.png', 'muscle_hat.png', 'power.png'])
    """
    directory = Path(directory)
    if directory.exists() and not directory.is_dir():
        raise InputError("exists and is not a folder", file=str(directory))
    files = report_files(
        result, sources=sources, percent=percent, figure_format=figure_format, jobs=jobs
    )
    # The figures, then report.html last: all of them, or none.
    write_files_atomic(files, directory)
    return directory / REPORT_NAME


def image_source(files: Mapping[str, bytes]) -> str:
    """The ``src`` of a figure's image in the page: its PNG, else its SVG, as a data URI.

    Parameters
    ----------
    files : mapping of str to bytes
        Suffix -> bytes, as :func:`~inducedgait.report.render.render` makes them.

    Returns
    -------
    str
        ``data:image/png;base64,…`` or ``data:image/svg+xml;base64,…``.

    Examples
    --------
    >>> image_source({"svg": b"<svg/>"})
    'data:image/svg+xml;base64,PHN2Zy8+'
    """
    kind = "png" if "png" in files else "svg"
    data = base64.b64encode(files[kind]).decode("ascii")
    return f"data:image/{'png' if kind == 'png' else 'svg+xml'};base64,{data}"


def file_links(stem: str, files: Mapping[str, bytes]) -> str:
    """Links to a figure's files beside the page, e.g. ``stick.png`` (and ``stick.svg``).

    Examples
    --------
    >>> file_links("stick", {"png": b""})
    '<a href="stick.png">stick.png</a>'
    """
    return ", ".join(f'<a href="{stem}.{kind}">{stem}.{kind}</a>' for kind in files)


def _figure_html(
    stem: str, title: str, caption: str, files: Mapping[str, bytes], color: str | None = None
) -> str:
    style = f' style="color:{color}"' if color else ""
    return (
        f'<figure id="figure-{stem}"><img alt="{html.escape(title)}" '
        f'src="{image_source(files)}">'
        f"<figcaption><b{style}>{html.escape(title)}.</b> {html.escape(caption)} "
        f"Files: {file_links(stem, files)}."
        "</figcaption></figure>"
    )


def _missing_figure_html(figure: _PlannedFigure, title: str, why: str) -> str:
    """A note in a figure's place: that it could not be drawn, why, and what to change."""
    return (
        f'<figure id="figure-{figure.stem}" class="missing"><p class="note"><b>'
        f"{html.escape(title)}: not drawn.</b> {html.escape(readable(why))}. "
        f"{html.escape(_REMEDIES.get(figure.stem, _REMEDY))} The tables are written "
        "all the same.</p></figure>"
    )


def _section(key: str, heading: str, parts: list[str]) -> str:
    return f'<section id="{key}"><h2>{html.escape(heading)}</h2>{"".join(parts)}</section>'


def _page(result: xr.Dataset, body: list[str]) -> str:
    """The whole page: head with the style sheet, header, the sections, footer."""
    made_by = html.escape(f"inducedgait {version()}")
    trial = html.escape(readable(str(result.attrs.get("trial", ""))))
    style = resources.files(__package__).joinpath(_STYLE_FILE).read_text(encoding="utf-8")
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>inducedgait report: {trial}</title><style>\n{style}</style></head><body>"
        "<header><h1>Induced acceleration analysis</h1><p>What gravity, the body's motion, "
        "each joint moment and each muscle do to the body (Hof &amp; Otten 2005), from the "
        "measured motion and ground reaction force; x forward, y up, counter-clockwise "
        f'positive. Made by <span id="version">{made_by}</span>.</p></header>'
        + "".join(body)
        + f"<footer><p>Made by {made_by}.</p></footer></body></html>\n"
    )
