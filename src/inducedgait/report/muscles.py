"""The report's section on the muscles: support and progression per phase, forces, reserves.

:func:`muscles_section` gives the HTML of the section and its figure files: the bar figure of
:func:`~inducedgait.plots.muscles.support_progression_figure`, the table of ``muscles.csv``
(each muscle's mean upward and forward acceleration of the HAT per phase of stance), and per
muscle its peak force and activation, its own power's range and the reserves of static
optimisation. Self-contained: :mod:`inducedgait.report.page` calls it once.
"""

from __future__ import annotations

import html
from collections.abc import Callable, Mapping

import numpy as np
import xarray as xr

from ..results.muscles import PHASES, muscles_table

__all__ = ["muscle_figures", "muscles_section"]


def _muscle_names(result: xr.Dataset) -> list[str]:
    """The result's muscles that are sources of its own."""
    sources = {str(s) for s in result.source.values}
    if "muscle" not in result.dims:
        return []
    return [str(m) for m in result.muscle.values if str(m) in sources]


def muscle_figures(result: xr.Dataset) -> dict[str, Callable]:
    """The section's figures, still to be made: file stem -> a function that makes it.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`.

    Returns
    -------
    dict of str to callable
        ``support_progression`` and ``muscle_hat``; empty without muscle sources.

    Examples
    --------
    >>> from inducedgait import analyze, example_trial
    >>> muscle_figures(analyze(example_trial(), body_mass=70.0, muscles=None))
    {}
    """
    names = _muscle_names(result)
    if not names:
        return {}
    from ..plots.hat import hat_acceleration_figure
    from ..plots.muscles import support_progression_figure

    return {
        "support_progression": lambda: support_progression_figure(result),
        "muscle_hat": lambda: hat_acceleration_figure(result, names),
    }


def muscles_section(
    result: xr.Dataset,
    *,
    suffix: str = "",
    heading: str = "",
    drawn: Mapping[str, dict[str, bytes] | str] | None = None,
) -> tuple[str, dict[str, bytes]]:
    """The muscles' section of the report and its files (none without muscles).

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze`.
    suffix : str, default ""
        Added to each file's stem (``_right``, ``_left`` where a report shows both legs).
    heading : str, default ""
        HTML put first in the section (a leg's heading where a report shows both legs).
    drawn : mapping, optional
        The figures of :func:`muscle_figures` drawn, stem -> files (suffix -> bytes) or why
        not (:func:`~inducedgait.report.render.render_all`); default: drawn here, as PNG.

    Returns
    -------
    html : str
        ``<section id="muscles">…</section>``, or ``""`` without muscle sources.
    files : dict of str to bytes
        ``muscle_hat.png`` (each muscle's HAT acceleration over time), and
        ``support_progression.png`` where a whole stance lets that be drawn (with ``.svg``
        where ``drawn`` has them).

    Examples
    --------
    >>> from inducedgait import analyze
    >>> from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials
    >>> result = analyze(walking_trials()[0], body_mass=WALKING_BODY_MASS, muscles="lower-limb")
    >>> text, files = muscles_section(result)
    >>> text.startswith('<section id="muscles">'), sorted(files)
    (True, ['muscle_hat.png', 'support_progression.png'])
    """
    names = _muscle_names(result)
    if not names:
        return "", {}
    from .page import file_links, image_source  # imported here: page imports this module
    from .render import render_all

    if drawn is None:
        makers = muscle_figures(result)
        drawn = dict(zip(makers, render_all(list(makers.values())), strict=True))

    parts = [
        "<p>Each muscle is a source of its own (in every figure and table above, and in "
        "induced_accelerations.csv, reactions.csv and power.csv). Its force comes from "
        + _how(result)
        + "; its potential, what 1 N of its force would induce whatever the sharing, is in "
        "muscle_potentials.csv.</p>"
    ]
    files: dict[str, bytes] = {}
    table = muscles_table(result)
    bars = drawn["support_progression"]
    if isinstance(bars, str):
        parts.append(f"<p>No bar figure: {html.escape(bars)}.</p>")
    else:
        stem = f"support_progression{suffix}"
        files = {f"{stem}.{kind}": data for kind, data in bars.items()}
        parts.append(
            f'<figure id="figure-{stem}"><img alt="support and progression" '
            f'src="{image_source(bars)}"><figcaption><b>What each muscle does to the '
            "trunk in each phase of stance.</b> How to read it: a bar above zero in the upper "
            "panel means the muscle supports the trunk (HAT) in that phase, in the lower panel "
            "that it drives it forward; gravity is drawn for scale. The published pattern "
            "(Anderson &amp; Pandy 2003, Neptune et al. 2001, Liu et al. 2006): vasti and "
            "gluteus maximus support the body in early stance, soleus and gastrocnemius in "
            "late stance; soleus drives the trunk forward, gastrocnemius mostly the leg. "
            f"Files: {file_links(stem, bars)}, the numbers in "
            "muscles.csv.</figcaption></figure>"
        )
    if not table.empty:
        parts.append(_phase_table(table, names))
    hat = drawn["muscle_hat"]
    if isinstance(hat, str):
        parts.append(f"<p>No figure of each muscle's trunk acceleration: {html.escape(hat)}.</p>")
    else:
        stem = f"muscle_hat{suffix}"
        files |= {f"{stem}.{kind}": data for kind, data in hat.items()}
        parts.append(
            f'<figure id="figure-{stem}"><img alt="each muscle\'s trunk acceleration" '
            f'src="{image_source(hat)}"><figcaption>'
            "<b>Each muscle's acceleration of the trunk over time.</b> How to read it: one row "
            "per muscle, the forward (left) and upward (right) acceleration it gives the trunk's "
            f"(HAT's) centre of mass; stance shaded. Files: {file_links(stem, hat)}; every "
            "segment in induced_accelerations.csv.</figcaption></figure>"
        )
    parts.append(_force_table(result, names))
    return (
        f'<section id="muscles{suffix}"><h2>Muscles: support and progression per phase of '
        "stance</h2>" + heading + "".join(parts) + "</section>",
        files,
    )


def _how(result: xr.Dataset) -> str:
    if "reserve_moment" not in result:
        return "the trial's force columns or its fixed share of a joint moment"
    reserve = result["reserve_moment"]
    joints = [str(j) for j in reserve.joint.values if bool(reserve.sel(joint=j).notnull().any())]
    peaks = ", ".join(
        f"{joint} {float(np.nanmax(np.abs(reserve.sel(joint=joint).values))):.2g} N m"
        for joint in joints
        if bool((reserve.sel(joint=joint).fillna(0) != 0).any())
    )
    return (
        "static optimisation: per frame the joint moments shared among the muscles at the "
        "least sum of squared activations (force / maximum force), each between 0 and its "
        "maximum, with a reserve moment per joint for what they cannot make (reserves peak at "
        + html.escape(peaks or "0 N m")
        + "; reserve_moments.csv)"
    )


def _phase_table(table, names: list[str]) -> str:
    """Rows: muscles; columns: each phase's upward and forward HAT acceleration (m/s²)."""
    means = table.groupby(["source", "phase"], observed=True)[["hat_upward", "hat_forward"]].mean()
    head = "".join(f'<th colspan="2">{html.escape(phase)}</th>' for phase in PHASES)
    sub = "<th>up</th><th>fwd</th>" * len(PHASES)
    rows = []
    for name in ["gravity", *names]:
        cells = []
        for phase in PHASES:
            for column in ("hat_upward", "hat_forward"):
                value = means[column].get((name, phase), np.nan)
                cells.append(f"<td>{value:+.2f}</td>" if np.isfinite(value) else "<td>–</td>")
        rows.append(f"<tr><th>{html.escape(name.replace('_', ' '))}</th>{''.join(cells)}</tr>")
    n_stances = table.stance.nunique()
    return (
        '<figure id="muscles-table"><div class="table"><table>'
        f'<thead><tr><th rowspan="2">source</th>{head}</tr><tr>{sub}</tr></thead>'
        f"<tbody>{''.join(rows)}</tbody></table></div><figcaption><b>The HAT's mean upward "
        "(up) and forward (fwd) acceleration, m/s², per phase of stance</b>, averaged over "
        f"{n_stances} stance{'s' * (n_stances != 1)} (muscles.csv has each stance, and the "
        "body's centre of mass too).</figcaption></figure>"
    )


def _force_table(result: xr.Dataset, names: list[str]) -> str:
    """Per muscle: peak force, peak activation, and the range of its own power Pm."""
    force = result["muscle_force"]
    rows = []
    for name in names:
        values = force.sel(muscle=name).values
        maximum = float(result["max_force"].sel(muscle=name))
        peak = float(np.nanmax(values)) if np.isfinite(values).any() else np.nan
        activation = f"{peak / maximum:.2f}" if np.isfinite(maximum) and maximum > 0 else "–"
        power = result["source_power"].sel(source=name).values
        low, high = (np.nanmin(power), np.nanmax(power)) if np.isfinite(power).any() else (0, 0)
        rows.append(
            f"<tr><th>{html.escape(name.replace('_', ' '))}</th><td>{peak:.0f}</td>"
            f"<td>{activation}</td><td>{low:+.0f} … {high:+.0f}</td></tr>"
        )
    return (
        '<figure id="muscle-forces"><div class="table"><table><thead><tr><th>muscle</th>'
        "<th>peak force (N)</th><th>peak activation</th><th>own power Pm (W)</th></tr></thead>"
        f"<tbody>{''.join(rows)}</tbody></table></div><figcaption><b>Each muscle's force and "
        "power.</b> Activation is force over the maximum isometric force (scaled to the body "
        "mass); Pm is the muscle's moments times the joints' angular velocities (Fig. 2). "
        "Per frame in muscle_forces.csv.</figcaption></figure>"
    )
