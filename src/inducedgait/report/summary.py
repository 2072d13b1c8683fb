"""The report's tables: the trial, the settings used, the data notes, the model, the checks.

:func:`summary_section` shows the trial (name, frames and rate, duration, stances and gait
cycles, force plate, sources in their colours, gravity, body mass, belt speed) and the data
notes (what was converted, filled, detected or dropped); :func:`settings_section` every setting
the analysis and the report were made with (each option as the command line writes it, with
its unit, whether it is the default, and what it means, from
:class:`~inducedgait.core.options.Options`) and each segment's mass and inertia;
:func:`checks_section` the paper's checks as ``validate`` prints them, with pass or fail per
stance and an overall line.
"""

from __future__ import annotations

import html
import json
import math

import numpy as np
import pandas as pd
import xarray as xr

from ..core.events import gait_cycles
from ..core.options import DEFAULTS, Options, flag, option_fields
from ..plots import source_colors
from ..plots.style import source_label
from ..results.stances import stance_frames
from ..results.validation import LIMITS, WINDOWS, validation_summary, verdict

__all__ = [
    "checks_section",
    "lab_table",
    "readable",
    "settings_section",
    "summary_section",
    "work_html",
]

#: Internal placeholders of objects given in Python, and how the page says them.
_PLACEHOLDERS = {
    "<DataFrame>": "a table given in Python",
    "(a Model object)": "a model given in Python",
}


def readable(text: str) -> str:
    """A text from the analysis with internal placeholders put in words.

    Parameters
    ----------
    text : str
        A note, a setting or the trial's name.

    Returns
    -------
    str
        The text, with ``<DataFrame>`` read as "a table given in Python" and the like.

    Examples
    --------
    >>> readable("contralateral: hip force and moment of <DataFrame> by inverse dynamics")
    'contralateral: hip force and moment of a table given in Python by inverse dynamics'
    """
    for placeholder, words in _PLACEHOLDERS.items():
        text = text.replace(placeholder, words)
    return text


def _table(rows: list[tuple[str, str]], kind: str = "summary") -> str:
    cells = "".join(f"<tr><th>{html.escape(k)}</th><td>{v}</td></tr>" for k, v in rows)
    return f'<table class="{kind}">{cells}</table>'


def _belt(result: xr.Dataset, settings: dict[str, str]) -> str:
    speed = float(result.attrs.get("belt_speed", 0.0))
    if settings.get("belt_speed"):
        return f"{speed:.3f} m/s (given)"
    if speed:
        return (
            f"{speed:.3f} m/s, detected from the stance foot's backward motion: a treadmill; "
            "powers are in the belt's frame"
        )
    return "0 m/s: over ground, powers in the lab frame"


#: Why a frame is not analysed, by its contact state.
_NOT_ANALYSED = {
    "unmeasured": "this foot on the ground where no plate measures it alone (off a plate's "
    "edge, or beside the plates)",
    "shared": "this foot on a plate that the other foot shares",
}


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """``(first, last + 1)`` of each run of True."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def _cut_by(result: xr.Dataset, first: int, stop: int) -> str:
    """The frames not analysed in and beside a run of ground contact, and why."""
    time = result.time.values
    analysed = np.asarray(result["analysed"].values, dtype=bool)
    states = (
        np.asarray(result["contact_state"].values).astype(str)
        if "contact_state" in result
        else np.full(time.size, "")
    )
    touching = np.zeros(time.size, dtype=bool)
    touching[max(first - 1, 0) : min(stop + 1, time.size)] = True
    other = "not analysed for another reason, see the data notes (the other leg unmeasured there?)"
    reasons = np.array([_NOT_ANALYSED.get(state, other) for state in states])
    said = []
    for why in dict.fromkeys(reasons[~analysed & touching]):
        for a, b in _runs(~analysed & (reasons == why)):
            if touching[a:b].any():
                said.append((a, f"{time[a]:.3f}–{time[b - 1]:.3f} s: {why}"))
    return "; ".join(text for _, text in sorted(said))


def _stances_text(result: xr.Dataset) -> str:
    time = result.time.values
    runs = stance_frames(result)
    contact = np.asarray(result.contact.values, dtype=bool)
    cut = [run for run in _runs(contact) if tuple(map(int, run)) not in runs]
    cut_text = "; ".join(
        f"ground contact {time[a]:.3f}–{time[b - 1]:.3f} s is cut by frames not analysed, "
        f"{_cut_by(result, a, b)}"
        for a, b in cut
        if "analysed" in result
    )
    if not runs:
        if not cut_text:
            return "none: the foot never touches the ground"
        return f"no complete stance: {cut_text}"
    spans = ", ".join(f"{time[a]:.3f}–{time[b - 1]:.3f} s" for a, b in runs)
    return f"{len(runs)}: {spans}" + (f"; not complete: {cut_text}" if cut_text else "")


def _cycles_text(result: xr.Dataset) -> str:
    cycles = gait_cycles(np.asarray(result.attrs.get("heel_strikes", []), dtype=float))
    if not cycles:
        return "none complete (fewer than two heel strikes of the analysed foot)"
    return f"{len(cycles)}: " + ", ".join(f"{a:.3f}–{b:.3f} s" for a, b in cycles)


def _settings_rows(result: xr.Dataset) -> str:
    """One row per option: flag, value with unit (and whether default), what it means."""
    used = json.loads(result.attrs.get("options", "{}"))
    defaults = DEFAULTS.as_text()
    rows = []
    for option_field in option_fields():
        name = option_field.name
        if name not in used:
            continue
        option = Options.option(name)
        text = used[name]
        if text in ("true", "false"):
            value = "yes" if text == "true" else "no"
        elif text == "":
            value = "not given"
        else:
            value = readable(text) + (f" {option.unit}" if option.unit and _numeric(text) else "")
        # The leg is a fact of this result (both legs are analysed without --side), not a choice.
        if text == defaults[name] and name != "side":
            value += " (default)"
        rows.append(
            f"<tr><th>{html.escape(flag(name))}</th><td>{html.escape(value)}</td>"
            f'<td class="meaning">{html.escape(option.help)}</td></tr>'
        )
    return "".join(rows)


def _numeric(text: str) -> bool:
    """Whether an option's text is a number (or numbers), to which its unit belongs."""
    try:
        [float(part) for part in text.replace(",", " ").split()]
    except ValueError:
        return False
    return bool(text.strip())


def summary_section(result: xr.Dataset, *, heading: str = "Trial") -> str:
    """The section on the trial and its data notes.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`. Not modified.
    heading : str, default "Trial"
        The section's heading (``"Trial: left leg"`` where the report shows two legs).

    Returns
    -------
    str
        A ``<section id="summary">`` element with the headings "Trial" and "Data notes"; every
        text from the result HTML-escaped.

    Examples
    --------
    >>> import inducedgait
    >>> result = inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0)
    >>> section = summary_section(result.assign_attrs(trial="walk <1>.csv"))
    >>> section.startswith('<section id="summary">'), "walk &lt;1&gt;.csv" in section
    (True, True)
    """
    time = result.time.values
    n_frames = time.size
    duration = float(time[-1] - time[0]) if n_frames else 0.0
    rate = (n_frames - 1) / duration if duration > 0 else float("nan")
    contact = np.asarray(result.contact.values, dtype=bool)
    colors = source_colors(result.source.values)
    swatches = " ".join(
        f'<span class="source"><span class="swatch" style="background:{colors[str(s)]}"></span>'
        f"{html.escape(source_label(result, str(s)))}</span>"
        for s in result.source.values
    )
    attrs = result.attrs
    body_mass = attrs.get("body_mass")
    has_measured = bool(np.isfinite(result.grf_measured.values).any())
    used = json.loads(attrs.get("options", "{}"))
    rate_text = f"{rate:.4g} Hz" if math.isfinite(rate) else "one frame"
    rows = [
        ("trial", html.escape(readable(str(attrs.get("trial", ""))))),
        ("frames", f"{n_frames} at {rate_text}"),
        ("duration", f"{duration:.3f} s ({time[0]:.3f}–{time[-1]:.3f} s)"),
        ("ground contact", f"{100.0 * contact.mean():.0f} % of the frames"),
        ("stances", html.escape(_stances_text(result))),
        ("gait cycles", html.escape(_cycles_text(result))),
        ("measured GRF", "yes, from a force plate" if has_measured else "no"),
        ("sources", swatches),
        ("gravity", f"{float(attrs.get('gravity', math.nan)):.3f} m/s²"),
        ("body mass", "not given" if body_mass is None else f"{float(body_mass):.1f} kg"),
        ("belt speed", html.escape(_belt(result, used))),
    ]
    notes = [readable(str(n)) for n in attrs.get("notes", [])]
    notes_html = (
        "<ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>"
        if notes
        else "<p>No notes: nothing was converted, filled, detected or dropped.</p>"
    )
    key = "" if heading == "Trial" else "-" + heading.split()[-2]
    return (
        f'<section id="summary{key}"><h2>{html.escape(heading)}</h2>'
        f'{_table(rows)}<h3 id="notes{key}">Data notes</h3>{notes_html}</section>'
    )


def settings_section(result: xr.Dataset, report_settings: dict[str, str] | None = None) -> str:
    """The page's section on the settings used and the body model.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`. Not modified.
    report_settings : dict of str to str, optional
        The report's own settings (its figures' sources and instants), shown after the
        analysis's.

    Returns
    -------
    str
        A ``<section id="settings">`` element: every option of the analysis with its value
        (and unit), whether it is the default and what it means, then the report's settings,
        then each segment's mass and inertia.

    Examples
    --------
    >>> import inducedgait
    >>> result = inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0)
    >>> "<th>--cutoff</th><td>6 Hz (default)</td>" in settings_section(result)
    True
    """
    report_rows = "".join(
        f"<tr><th>{html.escape(key)}</th><td>{html.escape(value)}</td><td></td></tr>"
        for key, value in (report_settings or {}).items()
    )
    settings = (
        '<table class="settings"><tr><th>setting</th><th>value</th>'
        '<th class="meaning">what it means</th></tr>'
        f"{_settings_rows(result)}{report_rows}</table>"
    )
    model_rows = "".join(
        f"<tr><td>{html.escape(str(s))}</td><td>{m:.3f}</td><td>{i:.5f}</td></tr>"
        for s, m, i in zip(
            result.segment.values,
            result.segment_mass.values,
            result.segment_inertia.values,
            strict=True,
        )
    )
    model = (
        '<table class="model"><tr><th>segment</th><th>mass (kg)</th>'
        f"<th>inertia about CoM (kg m²)</th></tr>{model_rows}</table>"
    )
    return f'<section id="settings"><h2>Settings used</h2>{settings}<h3>Model</h3>{model}</section>'


def _number(value: float, digits: int = 1) -> str:
    return "—" if not math.isfinite(value) else f"{value:.{digits}f}"


def checks_section(result: xr.Dataset) -> str:
    """The paper's checks as a table: per stance and check, pass or fail, and the verdict.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`.

    Returns
    -------
    str
        A ``<div class="checks">`` with the verdict (``class`` ``pass``, ``fail`` or
        ``none``), the limits, and a table of
        :func:`~inducedgait.results.validation.validation_summary`: per stance and check the
        RMS and largest difference in the first 100 ms and after it, when the largest came,
        the limit and the result; empty without a stance or without a ``total``.

    Examples
    --------
    >>> import inducedgait
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)  # one complete stance
    >>> result = inducedgait.analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> checks_section(result)[:70]  # the ankle's power check misses in the forefoot rocker
    '<div class="checks"><p class="verdict fail"><b>Fail:</b> 1 of 7 checks'
    """
    if "total" not in result.source.values or not stance_frames(result):
        return ""
    summary = validation_summary(result)
    found = verdict(summary)
    word = {"pass": "Pass", "fail": "Fail", "none": "Nothing to judge"}[found.status]
    contact = html.escape(str(result.attrs.get("contact_model", "")))
    intro = (
        f"Hof &amp; Otten (2005) check their model two ways; the same checks here, with the "
        f"contact model {contact}: the ground reaction force the model predicts against the "
        f"measured one ({html.escape(LIMITS['grf_y'].text)} after the first 100 ms of each "
        "stance, where the impact makes it larger), and for every joint moment and muscle the "
        "power it delivers to the segments against its own power M·Δω "
        f"({html.escape(LIMITS['power'].text)}). A stance is judged by its largest "
        "difference; the RMS is beside it."
    )
    names = {"grf_x": "GRF horizontal (N)", "grf_y": "GRF vertical (N)"}
    rows = []
    for (number, check, source), group in summary.groupby(
        ["stance", "check", "source"], sort=False
    ):
        by_window = {row.window: row for row in group.itertuples()}
        early, late = by_window.get(WINDOWS[0]), by_window.get(WINDOWS[1])
        first = group.iloc[0]
        name = names.get(check) or f"power, {source_label(result, source)} (W)"
        cells = [
            f"{number}",
            f"{first['start']:.3f}–{first['end']:.3f}",
            html.escape(name),
            _number(early.rms) if early else "—",
            _number(early.max) if early else "—",
            _number(late.rms) if late else "—",
            _number(late.max) if late else "—",
            f"{late.max_at:.3f}" if late else "—",
            html.escape(LIMITS[check].text),
        ]
        outcome = late.result if late else "no frame after 100 ms"
        rows.append(
            "<tr>"
            + "".join(f"<td>{cell}</td>" for cell in cells)
            + f'<td class="{html.escape(outcome.split()[0])}">{html.escape(outcome)}</td></tr>'
        )
    table = (
        '<table class="checks"><tr><th rowspan="2">stance</th><th rowspan="2">time (s)</th>'
        '<th rowspan="2">check</th><th colspan="2">first 100 ms (not judged)</th>'
        '<th colspan="3">after 100 ms</th><th rowspan="2">limit</th>'
        '<th rowspan="2">result</th></tr><tr><th>RMS</th><th>max</th><th>RMS</th>'
        f"<th>max</th><th>at (s)</th></tr>{''.join(rows)}</table>"
    )
    return (
        f'<div class="checks"><p class="verdict {found.status}"><b>{word}:</b> '
        f"{html.escape(found.text)}.</p><p>{intro}</p>{table}</div>"
    )


def lab_table(result: xr.Dataset) -> str:
    """Our joint moments against the lab's own, as a table, where the file holds them.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`. Not modified.

    Returns
    -------
    str
        A paragraph and a table of :func:`~inducedgait.results.lab.lab_comparison` per joint
        (frames, RMS in N m, the lab's peak in N m, RMS in % of it, r); a paragraph alone when
        no stance is complete; ``""`` when the result holds no lab moment.

    Examples
    --------
    >>> import inducedgait
    >>> lab_table(inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0))
    ''
    """
    from ..results.lab import has_lab_moments, lab_comparison

    if not has_lab_moments(result):
        return ""
    table = lab_comparison(result)
    if not table.n_frames.any():
        return (
            "<p>The file holds the lab's joint moments, but no stance is complete here (a "
            "plate measuring the foot alone, every frame analysed; see the notes), so there "
            "is nothing to compare.</p>"
        )
    rows = "".join(
        f"<tr><td>{html.escape(str(row.joint))}</td><td>{row.n_frames}</td>"
        f"<td>{row.rms:.2f}</td><td>{row.lab_peak:.1f}</td><td>{row.rms_percent:.1f}</td>"
        f"<td>{row.correlation:.3f}</td></tr>"
        for row in table.itertuples()
    )
    return (
        "<p>Ours (inverse dynamics of this "
        "analysis) against the moments the lab's pipeline wrote into the file, over the "
        f"{int(table.n_stances.iloc[0])} complete stance(s); both as the moment of the "
        "proximal on the distal segment, counter-clockwise positive.</p>"
        '<table class="model"><tr><th>joint</th><th>frames</th><th>RMS (N m)</th>'
        "<th>lab's peak (N m)</th><th>RMS (% of peak)</th><th>r</th></tr>"
        f"{rows}</table>"
    )


#: The columns of the report's work table: (phase, part, heading).
_WORK_COLUMNS = (
    ("stance", "hat_horizontal", "HAT horizontal"),
    ("stance", "hat_vertical", "HAT vertical"),
    ("stance", "hat_rotational", "HAT rotational"),
    ("stance", "leg", "leg"),
    ("stance", "total", "total"),
    ("push-off", "hat_horizontal", "HAT horizontal"),
    ("push-off", "leg", "leg"),
)


def work_html(result: xr.Dataset, work: pd.DataFrame) -> str:
    """The work of each source in the first complete stance, as ``work.csv`` holds it.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`. Not modified.
    work : pandas.DataFrame
        Its :func:`~inducedgait.results.summary.work_table`.

    Returns
    -------
    str
        A paragraph naming the stance and what the signs mean, then a ``<table class="work">``:
        one row per source, the work (J, one decimal) over the whole stance per part and over
        the push-off on the HAT's horizontal motion and the leg; each cell's exact value in its
        ``data-value``. ``""`` without a stance.

    Examples
    --------
    >>> import inducedgait
    >>> from inducedgait.results.summary import work_table
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)  # one complete stance
    >>> result = inducedgait.analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> page = work_html(result, work_table(result))
    >>> page.startswith("<p>Stance 1"), '<table class="work">' in page
    (True, True)
    """
    if work.empty:
        return ""
    first = work[work["stance"] == work["stance"].min()]
    values = first.set_index(["phase", "source", "part"])["work"]
    head = (
        '<tr><th rowspan="2">source</th><th colspan="5">whole stance (J)</th>'
        '<th colspan="2">push-off (J)</th></tr><tr>'
        + "".join(f"<th>{html.escape(heading)}</th>" for _, _, heading in _WORK_COLUMNS)
        + "</tr>"
    )
    rows = []
    for source in dict.fromkeys(str(s) for s in first.source):
        cells = []
        for phase, part, _ in _WORK_COLUMNS:
            value = float(values.get((phase, source, part), math.nan))
            cells.append(
                f'<td data-value="{value!r}">{_number(value)}</td>'
                if math.isfinite(value)
                else "<td>—</td>"
            )
        label = (
            "all joint moments (Σ M·Δω)" if source == "muscles" else source_label(result, source)
        )
        rows.append(f"<tr><th>{html.escape(label)}</th>{''.join(cells)}</tr>")
    start, end = first[first["phase"] == "stance"][["start", "end"]].iloc[0]
    return (
        f"<p>Stance {int(first['stance'].iloc[0])} ({start:.2f}–{end:.2f} s), the numbers of "
        "work.csv: positive work adds energy to that motion, negative takes it away; push-off "
        "is the stance's second half where the ankle moment generates power.</p>"
        f'<table class="work">{head}{"".join(rows)}</table>'
    )
