"""The report's first screen: the answer, in words and numbers, for each analysed leg.

:func:`answer_section` says who and what was analysed (trial, subject, leg or legs, the stances
analysed) and, per leg, what each source of the figures does to the HAT in the first complete
stance, in the words of the paper (accelerates it forward, supports it, does work on it and on
the leg), then the paper's checks in plain words: which pass, which miss and by how much, and
what a miss means for reading the figures. Every number is one of the tables'
(:func:`~inducedgait.results.summary.source_readings`, ``validation_summary``), and each is
written with its exact value in a ``data-value`` attribute beside the rounded text, so that a
test can compare the page with the CSV files.
"""

from __future__ import annotations

import html
import math
import re
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
import xarray as xr

from ..plots.style import SIDE_COLORS, hat_unsupported, source_label
from ..results.validation import LIMITS, WINDOWS
from .summary import _stances_text, readable

__all__ = [
    "answer_section",
    "answer_sources",
    "leg_name",
    "scaling_warnings",
    "sign_run",
]

#: The check names in plain words.
_CHECK_WORDS = {"grf_x": "horizontal ground force", "grf_y": "vertical ground force"}


def leg_name(side: str) -> str:
    """``"right leg"``, ``"left leg"``, or ``"the leg"`` for a trial of unknown side.

    Parameters
    ----------
    side : str
        ``right``, ``left`` or ``""``.

    Returns
    -------
    str
        The leg in words.

    Examples
    --------
    >>> leg_name("left"), leg_name("")
    ('left leg', 'the leg')
    """
    return f"{side} leg" if side else "the leg"


def _value(value: float, digits: int, unit: str, *, sign: bool = False) -> str:
    """A number as read (rounded) with its exact value for the tests."""
    if not math.isfinite(value):
        return "—"
    text = (f"{value:+.{digits}f}" if sign else f"{value:.{digits}f}").replace("-", "−")
    unit = f"\u00a0{unit}" if unit else ""  # a number and its unit on one line
    return f'<span class="number" data-value="{value!r}">{text}</span>{unit}'


def _when(t: float, row: pd.Series) -> str:
    """A time as % of the gait cycle where the stance has one, else in s."""
    if math.isfinite(row.cycle_start):
        share = 100.0 * (t - row.cycle_start) / (row.cycle_end - row.cycle_start)
        return f"{share:.0f}\u00a0%"
    return f"{t:.2f} s"


def _span(a: float, b: float, row: pd.Series) -> str:
    """A run of frames as % of the cycle (or s); one frame, or one rounded value, "at …"."""
    first, last = _when(a, row), _when(b, row)
    if first == last:
        return f"at {first}"
    return f"in {first[:-2]}–{last}"


def _hat_series(result: xr.Dataset, row: pd.Series, component: str) -> tuple[np.ndarray, ...]:
    """The stance's times and the source's HAT acceleration, as in induced_accelerations.csv."""
    time = result["time"].values
    inside = (time >= row.start) & (time <= row.end)
    values = (
        result["acceleration"].sel(source=row.source, segment="hat", component=component).values
    )
    return time[inside], np.asarray(values)[inside]


def sign_run(times: np.ndarray, values: np.ndarray, at: float) -> tuple[float, float]:
    """The first and last time of the run of frames around ``at`` where the sign holds.

    Parameters
    ----------
    times : ndarray, shape (n_frames,)
        The frames' times. Units: s.
    values : ndarray, shape (n_frames,)
        A signed value per frame (NaN where not analysed, which ends a run). Units: any
        (m/s² in the answer).
    at : float
        One of ``times``, where ``values`` is non-zero. Units: s.

    Returns
    -------
    tuple of float
        The run's first and last frame's time (equal for a one-frame run). Units: s.

    Examples
    --------
    >>> sign_run(np.arange(6.0), np.array([1.0, -1, -2, -1, 3, 2]), 2.0)
    (1.0, 3.0)
    """
    k = int(np.flatnonzero(times == at)[0])
    same = np.concatenate([[False], np.sign(values) == np.sign(values[k]), [False]])
    begin = int(np.flatnonzero(~same[: k + 1])[-1])  # index in ``same``: the frame before
    stop = k + 1 + int(np.flatnonzero(~same[k + 1 :])[0])
    return float(times[begin]), float(times[stop - 2])


#: Per component, the two directions: (peak column, its time's column, words, again).
_DIRECTIONS = {
    "x": (
        ("peak_forward", "accelerates the HAT forward", "accelerates it forward"),
        ("peak_backward", "brakes the HAT", "brakes it"),
    ),
    "y": (
        ("peak_up", "supports it", "supports it"),
        ("peak_down", "pulls it down", "pulls it down"),
    ),
}


def _direction(result: xr.Dataset, row: pd.Series, component: str, *, both: bool = True) -> str:
    """One component's reading: its largest effect first, then the other direction if any.

    Each direction with its run around the peak (where the sign holds) and the peak at its
    time; the peak forward push with its band where the result has bands.
    """
    times, values = _hat_series(result, row, component)
    found = []
    for sign, (column, words, again) in zip((1.0, -1.0), _DIRECTIONS[component], strict=True):
        peak, at = float(row[column]), float(row[f"{column}_at"])
        if math.isfinite(peak) and sign * peak > 0:
            found.append((abs(peak), column, words, again, peak, at))
    found.sort(key=lambda item: -item[0])
    # the other direction where it is there: not where it reads as 0.00 m/s²
    found = found[:1] + [item for item in found[1:] if both and round(item[0], 2) > 0]
    parts = []
    for i, (_, column, words, again, peak, at) in enumerate(found):
        start, end = sign_run(times, values, at)
        band = (
            f" (90 % band {_value(row.peak_forward_q05, 2, '')} … "
            f"{_value(row.peak_forward_q95, 2, 'm/s²')})"
            if column == "peak_forward" and math.isfinite(row.peak_forward_q05)
            else ""
        )
        span = _span(start, end, row)
        peak_text = f"{_value(peak, 2, 'm/s²')}{band}"
        verb = words if i == 0 else again
        text = (
            f"{verb} {span}, {peak_text}"
            if span.startswith("at ")
            else f"{verb} {span}, peak {peak_text} at {_when(at, row)}"
        )
        parts.append(
            f'<span class="run" data-component="{component}" data-start="{start!r}" '
            f'data-end="{end!r}" data-at="{at!r}">{text}</span>'
        )
    return ", and ".join(parts)


def _reading(result: xr.Dataset, row: pd.Series, color: str) -> str:
    """One source's reading: forward and backward, up and down, work, as one sentence."""
    name = html.escape(source_label(result, row.source))
    parts = [text for text in (_direction(result, row, "x"), _direction(result, row, "y")) if text]
    if math.isfinite(row.work_hat_horizontal):
        parts.append(
            f"does {_value(row.work_hat_horizontal, 1, 'J', sign=True)} of work on the HAT's "
            f"forward motion, {_value(row.work_leg, 1, 'J', sign=True)} on the leg"
        )
    if not parts:
        parts.append("induces nothing in this stance")
    source = html.escape(str(row.source))
    return (
        f'<li data-source="{source}"><b style="color:{color}">{name}</b>: '
        + "; ".join(parts)
        + ".</li>"
    )


def _moments_line(result: xr.Dataset, rows: Sequence[pd.Series]) -> str:
    """The joint moments in one line: each one's largest effect forward or back, up or down."""
    parts = []
    for row in rows:
        name = html.escape(source_label(result, row.source))
        color = _source_color(result, row.source)
        found = [_direction(result, row, c, both=False) for c in ("x", "y")]
        found = [text for text in found if text]
        if found:
            parts.append(
                f'<span data-source="{html.escape(str(row.source))}"><b style="color:{color}">'
                f"{name}</b> {', '.join(found)}</span>"
            )
    if not parts:
        return ""
    return (
        '<li class="moments">Each joint moment, its largest effects (all in the tables): '
        + "; ".join(parts)
        + ".</li>"
    )


def answer_sources(result: xr.Dataset, given: Sequence[str]) -> tuple[list[str], list[str]]:
    """The sources the answer reads in full, and the joint moments it reads in one line.

    Every muscle of the analysis, in its set's order; then the figures' other sources
    (``given``) and gravity; the joint moments not among them go to the one line.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`.
    given : sequence of str
        The sources of the report's figures.

    Returns
    -------
    full : list of str
        The sources read in a sentence each.
    moments : list of str
        The joint moments read in one line.

    Examples
    --------
    >>> import inducedgait
    >>> result = inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0)
    >>> answer_sources(result, ["knee"])
    (['soleus', 'gastrocnemius', 'knee', 'gravity'], ['ankle', 'hip'])
    """
    names = [str(s) for s in result.source.values]
    muscles = (
        [str(m) for m in result.muscle.values if str(m) in names] if "muscle" in result.dims else []
    )
    full = list(dict.fromkeys([*muscles, *(s for s in given if s in names and s != "gravity")]))
    full += ["gravity"] if "gravity" in names else []
    joints = {str(j) for j in result.joint.values} if "joint" in result else set()
    moments = [s for s in names if s in joints and s not in full]
    return full, moments


def _passes(result: xr.Dataset, passed: list, n_judged: int, stances: bool) -> str:
    """The passes in one line: how many, and the largest force and power difference of them."""
    largest = []
    for kind, checks in (("force", ("grf_x", "grf_y")), ("power", ("power",))):
        rows = [row for row in passed if row.check in checks]
        if not rows:
            continue
        row = max(rows, key=lambda r: r.max)
        what = (
            html.escape(source_label(result, row.source))
            if row.check == "power"
            else _CHECK_WORDS.get(row.check, row.check)
        )
        where = f", stance {row.stance}" if stances else ""
        largest.append(
            f"largest {kind} difference {_value(row.max, 1, row.unit)} ({what}{where}; limit "
            f"{html.escape(LIMITS[row.check].text)})"
        )
    return (
        f"<li><b>pass: {len(passed)} of {n_judged}</b> (judged by the largest difference "
        f"after the first 100 ms of each stance): {', '.join(largest)}; each one in "
        '<a href="#validation">the checks table</a>.</li>'
    )


#: How to give the other leg, for a one-leg analysis whose force check misses.
_CONTRALATERAL_FIX = (
    "give the other leg: --contralateral OTHER.csv (its trial table, the same frames), "
    "--contralateral other-side (the other leg of the same C3D or TRC file) or "
    "--contralateral half-cycle (this leg's own load, half a gait cycle later)"
)


def _other_foot(other: xr.Dataset | None, side: str, times: Sequence[float]) -> str:
    """Where the other foot is at the misses' times, where the other leg's analysis says."""
    if other is None or "contact_state" not in other:
        return ""
    time = other["time"].values
    states = other["contact_state"].values
    foot = f"the {side} foot" if side else "the other foot"
    said = []
    for t in times:
        i = int(np.argmin(np.abs(time - t)))
        where = "in swing" if str(states[i]) == "swing" else "on the ground too"
        said.append(f"at {t:.3f} s {foot} is {where}")
    return " (" + "; ".join(said) + ")"


def _force_cause(
    result: xr.Dataset, missed: pd.DataFrame, other: xr.Dataset | None, other_side: str
) -> str:
    """The likely cause and the fix of force misses where no other leg loads the HAT."""
    if not hat_unsupported(result) or missed.empty:
        return ""
    shares = []
    for row in missed.itertuples():
        share = 100.0 * (row.max_at - row.start) / (row.end - row.start)
        shares.append(f"{row.max_at:.3f} s, {share:.0f} % into stance {row.stance}")
    where = _other_foot(other, other_side, list(missed["max_at"]))
    if not where:
        where = (
            f" (the largest at {'; '.join(shares)}; in walking both feet are on the ground "
            "in about the first and the last sixth of a stance)"
        )
    return (
        " <b>Likely cause here:</b> no other leg was given (the one-leg model without "
        "--contralateral), so the HAT carries this leg's load alone and lacks the other "
        "leg's: its share of the body's weight while both feet are on the ground, its hip "
        f"force while it swings{where}. To fix it, {html.escape(_CONTRALATERAL_FIX)}."
    )


def _checks(
    result: xr.Dataset,
    summary: pd.DataFrame,
    other: xr.Dataset | None = None,
    other_side: str = "",
) -> str:
    """The paper's checks in words: passes in one line, each miss with its size and meaning."""
    judged = summary[(summary["window"] == WINDOWS[1]) & (summary["result"] != "not judged")]
    if judged.empty:
        return (
            '<p class="checks-words none">The paper\'s checks: nothing to judge (no complete '
            "stance with frames 100 ms after its start; see the notes).</p>"
        )
    passed, missed, kinds = [], [], set()
    for row in judged.itertuples():
        what = (
            html.escape(source_label(result, row.source))
            if row.check == "power"
            else _CHECK_WORDS.get(row.check, row.check)
        )
        stance = f"stance {row.stance}" if judged["stance"].nunique() > 1 else ""
        limit = LIMITS[row.check]
        if row.result == "pass":
            passed.append(row)
            continue
        kind = "power" if row.check == "power" else "force"
        kinds.add(kind)
        missed.append(
            f"<li><b>{kind} check: misses by {_value(row.max - limit.value, 1, row.unit)}</b>"
            f" — {what}{', ' + stance if stance else ''}: {_value(row.max, 1, row.unit)} at "
            f"{row.max_at:.3f} s (limit {html.escape(limit.text)})</li>"
        )
    meaning = {
        "power": "A power miss: that source's lines in the power figure, and its arrows near "
        "that time, carry an error of about that size, because the foot does not turn about "
        "its CoP there, or the segments are not rigid, as the method assumes (README: why "
        "the power check misses).",
        "force": "A force miss: the model's ground reaction is that far off the measured one "
        "there, and every source's share of it with it.",
    }
    lines = [_passes(result, passed, len(judged), judged["stance"].nunique() > 1)] if passed else []
    lines += missed
    status = "fail" if missed else "pass"
    force_missed = judged[(judged["result"] == "fail") & (judged["check"] != "power")]
    meaning["force"] += _force_cause(result, force_missed, other, other_side)
    after = " ".join(meaning[kind] for kind in ("force", "power") if kind in kinds)
    return (
        f'<div class="checks-words {status}"><p><b>The paper\'s checks</b> (does the model '
        "reproduce the measured force; does each moment's power add up?):</p>"
        f"<ul>{''.join(lines)}</ul>{f'<p>{after}</p>' if after else ''}</div>"
    )


def _leg_column(
    side: str,
    result: xr.Dataset,
    readings: pd.DataFrame,
    summary: pd.DataFrame,
    sources: Sequence[str],
    other: tuple[str, xr.Dataset] | None = None,
) -> str:
    color = SIDE_COLORS.get(side, "#222222")
    checks = _checks(result, summary, other[1], other[0]) if other else _checks(result, summary)
    heading = f'<h3 style="color:{color}">{html.escape(leg_name(side).capitalize())}</h3>'
    if readings.empty:
        why = _stances_text(result).removeprefix("no complete stance")
        why = html.escape(why) if why.startswith(": ") else ""
        return (
            f'<div class="leg">{heading}<p>No complete stance is analysed{why} (a stance needs '
            "a plate that measures this foot alone, and every frame of it analysed; see the "
            f"notes): nothing to read.</p>{checks}</div>"
        )
    first = readings[readings["stance"] == _stance_to_read(result, readings)]
    n_stances = readings["stance"].nunique()
    row0 = first.iloc[0]
    n_stances = f"{n_stances} complete" if n_stances > 1 else "the one"
    cycle = (
        f"gait cycle {row0.cycle_start:.2f}–{row0.cycle_end:.2f} s"
        if math.isfinite(row0.cycle_start)
        else "no complete gait cycle: times in s"
    )
    intro = (
        f"<p>Stance {int(row0.stance)} of {n_stances} analysed ({row0.start:.2f}–"
        f"{row0.end:.2f} s; {cycle}); what each source does to the HAT (head, arms, trunk), "
        f"its largest effect first, each with the frames around its peak where it holds"
        f"{' (% of the gait cycle)' if math.isfinite(row0.cycle_start) else ''}:</p>"
    )
    by_source = {row.source: row for _, row in first.iterrows()}
    full, moments = answer_sources(result, sources)
    items = "".join(
        _reading(result, by_source[name], _source_color(result, name))
        for name in full
        if name in by_source
    ) + _moments_line(result, [by_source[name] for name in moments if name in by_source])
    return f'<div class="leg">{heading}{intro}<ul class="readings">{items}</ul>{checks}</div>'


def _stance_to_read(result: xr.Dataset, readings: pd.DataFrame) -> int:
    """The first stance in a gait cycle; else the first inside the record; else the first."""
    time = result.time.values
    stances = readings.drop_duplicates("stance")
    inside = stances[(stances["start"] > time[0]) & (stances["end"] < time[-1])]
    for chosen in (inside[np.isfinite(inside["cycle_start"])], inside, stances):
        if not chosen.empty:
            return int(chosen["stance"].iloc[0])
    return int(stances["stance"].iloc[0])


def _source_color(result: xr.Dataset, name: str) -> str:
    from ..plots import source_colors

    return source_colors(result.source.values)[name]


def scaling_warnings(result: xr.Dataset) -> list[str]:
    """The notes that scale every number of the answer, one short line each.

    A warning (``warning: …``: the body mass off what the plates weigh, and the like), an
    estimate the whole model rests on (the body mass weighed on the plates, the HAT along
    the pelvis' axis where the file has no shoulder marker, the other leg's load), each
    without its parenthesised details, which stay in the data notes.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`; its ``notes``.

    Returns
    -------
    list of str
        One line per such note, in the notes' order, plain text.

    Examples
    --------
    >>> import xarray as xr
    >>> scaling_warnings(xr.Dataset(attrs={"notes": [
    ...     "points in mm: converted to m",
    ...     "warning: body mass 66.5 kg, +21% off the plates' 54.9 kg (on (its) plates)?"]}))
    ["body mass 66.5 kg, +21% off the plates' 54.9 kg?"]
    """
    lines = []
    for note in result.attrs.get("notes", []):
        text = readable(str(note))
        if "no shoulder marker" in text:
            found = re.search(r"no shoulder marker: ([^(;]+?) \(", text)
            where = found.group(1) if found else "along the pelvis' vertical axis from the hip"
            lines.append(
                f"the HAT is estimated (no shoulder marker): the shoulder put {where}, the "
                "trunk taken to move with the pelvis"
            )
        elif text.startswith("warning: ") or "estimated" in text:
            short = text.removeprefix("warning: ")
            while True:  # the parenthesised details, innermost first
                shorter = re.sub(r" ?\([^()]*\)", "", short)
                if shorter == short:
                    break
                short = shorter
            lines.append(short.strip())
    return list(dict.fromkeys(lines))


def _warnings_html(legs: Mapping[str, xr.Dataset]) -> str:
    """The answer's warnings, one line each, with the leg where the report has two."""
    lines = []
    for side, result in legs.items():
        key = f"-{side}" if len(legs) > 1 and side else ""
        who = f"{leg_name(side)}: " if len(legs) > 1 and side else ""
        lines += [
            f'<li>{html.escape(who + line)} (<a href="#notes{key}">data notes</a>)</li>'
            for line in scaling_warnings(result)
        ]
    if not lines:
        return ""
    return (
        '<div class="warnings"><p><b>Read every number below with these in mind</b> (they '
        f"scale the whole model):</p><ul>{''.join(lines)}</ul></div>"
    )


def answer_section(
    legs: Mapping[str, xr.Dataset],
    readings: Mapping[str, pd.DataFrame],
    summaries: Mapping[str, pd.DataFrame],
    sources: Mapping[str, Sequence[str]],
) -> str:
    """The first screen: who and what was analysed, each leg's reading and checks in words.

    Parameters
    ----------
    legs : mapping of str to xarray.Dataset
        Side (``right``, ``left``, or ``""`` for a trial of unknown side) -> its analysis.
    readings : mapping of str to pandas.DataFrame
        Side -> :func:`~inducedgait.results.summary.source_readings` of its analysis.
    summaries : mapping of str to pandas.DataFrame
        Side -> ``validation_summary`` of its analysis.
    sources : mapping of str to sequence of str
        Side -> the figures' sources; the answer reads every muscle of the analysis (in its
        set's order), then these and gravity, and the other joint moments in one line
        (:func:`answer_sources`).

    Returns
    -------
    str
        A ``<section id="answer">``: one line on the trial, subject, legs and stances, then
        one column per leg (left red, right blue) with a sentence per source and the checks.

    Examples
    --------
    >>> import inducedgait
    >>> from inducedgait.results.summary import source_readings
    >>> from inducedgait.results.validation import validation_summary
    >>> result = inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0)
    >>> html_text = answer_section({"": result}, {"": source_readings(result)},
    ...                            {"": validation_summary(result)}, {"": ["gravity"]})
    >>> html_text.startswith('<section id="answer">')
    True
    """
    first = next(iter(legs.values()))
    trial = html.escape(readable(str(first.attrs.get("trial", ""))))
    body_mass = first.attrs.get("body_mass")
    subject = (
        f"body mass {float(body_mass):.1f} kg" if body_mass is not None else "body mass not given"
    )
    named = [side for side in legs if side]
    which = (
        " and ".join(f'<b style="color:{SIDE_COLORS[s]}">{s}</b>' for s in named)
        + " leg"
        + ("s" if len(named) > 1 else "")
        if named
        else "the trial's one leg"
    )
    stances = "; ".join(
        f"{leg_name(side)}: {readings[side]['stance'].nunique()} complete" for side in legs
    )
    meta = (
        f'<p class="meta">Trial <b>{trial}</b> · subject: {subject} · analysed: {which} · '
        f"stances analysed: {stances}.</p>"
    )
    where = "; each leg's in right/ and left/" if len(named) > 1 else ""
    columns = "".join(
        _leg_column(
            side,
            legs[side],
            readings[side],
            summaries[side],
            sources[side],
            next(((s, legs[s]) for s in legs if s != side), None),
        )
        for side in legs
    )
    return (
        f'<section id="answer"><h2>The answer</h2>{meta}{_warnings_html(legs)}'
        f'<div class="legs n{len(legs)}">{columns}</div>'
        '<p class="how">Positive work adds energy to that motion, negative takes it away. '
        "Every number here is one of the tables that inducedgait analyze writes "
        f"(induced_accelerations.csv, work.csv{where}) or of "
        '<a href="#validation">the checks table</a> below (inducedgait validate writes it as '
        "validation_summary.csv), and of the figures below.</p></section>"
    )
