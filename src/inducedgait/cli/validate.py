"""``inducedgait validate``: the paper's two checks, pass or fail, for every contact model."""

from __future__ import annotations

import argparse
import math
from dataclasses import replace
from typing import Any

from .common import Outcome, analyse_legs, analysed_line, both_legs_default, leg_notes

__all__ = ["HELP", "check_lines", "configure", "run"]

HELP = "the paper's two checks, pass or fail: model vs measured GRF, each source's power"
DESCRIPTION = (
    "Check the analysis as Hof & Otten (2005) did: the ground reaction force the model predicts "
    "against the measured one (< 10 N after the first 100 ms of each stance), and for every "
    "joint moment and muscle its own power M·Δω against the power it delivers to the segments "
    "(≤ 20 W). Prints the checks of each stance with pass or fail and an overall line, the "
    "other contact models in one line each, and writes validation.csv (frame by frame), "
    "power_balance.csv (each source frame by frame) and validation_summary.csv (every contact "
    "model, stance, check and window)."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """``validate`` has no flags beyond the options; without ``--side`` it checks both legs.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser (the trial and the options are added by :func:`inducedgait.cli.main`).

    Examples
    --------
    >>> parser = argparse.ArgumentParser()
    >>> configure(parser)
    >>> parser.parse_args([])
    Namespace(side=None)
    """
    both_legs_default(parser)


def _number(value: float, digits: int = 1) -> str:
    return "—" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def _check_name(result: Any, check: str, source: str) -> str:
    from ..plots.style import source_label

    if check == "grf_x":
        return "GRF horizontal (N)"
    if check == "grf_y":
        return "GRF vertical (N)"
    return f"power, {source_label(result, source)} (W)"


def check_lines(summary: Any, result: Any) -> list[str]:
    """The printed checks of one contact model: its stances, a table, and the overall line.

    Parameters
    ----------
    summary : pandas.DataFrame
        :func:`~inducedgait.results.validation.validation_summary` of ``result``.
    result : xarray.Dataset
        The analysis (for the sources' labels).

    Returns
    -------
    list of str
        One line per complete stance (its times and frames), a table with
        one row per stance and check: RMS and largest difference in the first 100 ms and
        after it, when the largest came, the limit and pass or fail; and the verdict.

    Examples
    --------
    >>> from inducedgait import analyze
    >>> from inducedgait.results.validation import validation_summary
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)
    >>> result = analyze(right, body_mass=70.0, contralateral=left, cutoff=None, muscles=None)
    >>> lines = check_lines(validation_summary(result), result)
    >>> lines[-1].split(":")[:2]  # the synthetic ankle's power misses (README, demo)
    ['overall', " FAIL — 1 of 5 checks misses the paper's limits"]
    """
    from ..results.validation import LIMITS, WINDOWS, verdict

    contact = str(result.attrs.get("contact_model", ""))
    lines = [
        f"checks of Hof & Otten (2005), contact model {contact}: GRF model − measured "
        f"{LIMITS['grf_y'].text} after the first 100 ms of each stance; each joint moment's "
        f"and muscle's segment power − its own power {LIMITS['power'].text}"
    ]
    # Complete stances only (results/stances.py); the notes name the partial ones.
    stances = summary.drop_duplicates("stance")
    for row in stances.itertuples():
        lines.append(f"stance {row.stance}: {row.start:.3f}–{row.end:.3f} s, {row.n_frames} frames")
    header = (
        f"{'stance':>6}  {'check':<34}{'first 100 ms':^16}{'after 100 ms':^24}{'limit':>8}  result"
    )
    units = f"{'':6}  {'':<34}{'RMS':>7}{'max':>8} {'RMS':>7}{'max':>8}{'at (s)':>9}"
    table = [header, units]
    for (number, check, source), rows in summary.groupby(["stance", "check", "source"], sort=False):
        by_window = {row.window: row for row in rows.itertuples()}
        early, late = by_window.get(WINDOWS[0]), by_window.get(WINDOWS[1])
        cells = f"{number:>6}  {_check_name(result, check, source):<34}"
        cells += (
            f"{_number(early.rms):>7}{_number(early.max):>8} " if early else f"{'—':>7}{'—':>8} "
        )
        if late is None:
            cells += f"{'—':>7}{'—':>8}{'—':>9}{'':>8}  no frame after 100 ms"
        else:
            limit = LIMITS[check].text.rsplit(" ", 1)[0]
            cells += f"{_number(late.rms):>7}{_number(late.max):>8}{late.max_at:>9.3f}"
            cells += f"{limit:>8}  {late.result if late.result == 'pass' else 'FAIL'}"
        table.append(cells)
    if summary.empty:
        table = []
    found = verdict(summary)
    word = {"pass": "pass", "fail": "FAIL", "none": "nothing to judge"}[found.status]
    return [*lines, *table, f"overall: {word} — {found.text}"]


def _other_line(summary: Any, contact: str) -> str:
    """One contact model's checks in one line."""
    from ..results.validation import verdict

    found = verdict(summary)
    if found.status == "none":
        return f"  {contact}: nothing to judge"
    judged = summary[summary["result"] != "not judged"]
    largest = {
        check: judged.loc[judged["check"].isin(checks), "max"].max()
        for check, checks in (("GRF", ("grf_x", "grf_y")), ("power", ("power",)))
    }
    return (
        f"  {contact}: {found.status}, {found.n_judged - found.n_failed} of {found.n_judged} "
        f"checks pass (largest GRF difference {_number(largest['GRF'])} N, power "
        f"{_number(largest['power'])} W)"
    )


def run(arguments: argparse.Namespace) -> Outcome:
    """The checks of the chosen contact model in full, and of every other in one line.

    Parameters
    ----------
    arguments : argparse.Namespace
        The parsed command line.

    Returns
    -------
    Outcome
        The tables to write, the notes and lines to print, and the report to write.

    Raises
    ------
    InducedGaitError
        On bad input (``main`` prints it as one line).

    Examples
    --------
    >>> import tempfile
    >>> from inducedgait import example_trial
    >>> from inducedgait.cli import parse_arguments
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = f"{folder}/squat.csv"
    ...     example_trial().to_csv(path, index=False)
    ...     outcome = run(parse_arguments(["validate", path, "--body-mass", "70"]))
    >>> list(outcome.tables)
    ['validation.csv', 'power_balance.csv', 'validation_summary.csv']
    """
    import pandas as pd

    from ..analysis.pipeline import run as analyze
    from ..core.contacts import CONTACT_MODELS
    from ..results.validation import power_balance, validation_summary, validation_table

    legs, notes = analyse_legs(arguments, analyze)
    lines, folders = [], {}
    for side, (trial, result, options) in legs.items():
        leg_lines = [analysed_line(result)]
        if not bool(result["analysed"].any()):
            leg_lines.append("nothing to check: no frame is analysed (see the notes)")
        summaries = []
        others = []
        # A model that never holds the foot (free) has no ground reaction to check.
        for contact in (model for model in CONTACT_MODELS.values() if model.holds):
            if contact == options.contact:
                summary = validation_summary(result)
                leg_lines += check_lines(summary, result)
            else:
                summary = validation_summary(analyze(trial, replace(options, contact=contact)))
                others.append(_other_line(summary, contact.name))
            summaries.append(summary)
        if others:
            leg_lines += ["the other contact models, the same checks:", *others]
        lines += [f"{side} leg: {leg_lines[0]}", *leg_lines[1:]] if side else leg_lines
        folders[side] = {
            "validation.csv": validation_table(result),
            "power_balance.csv": power_balance(result),
            "validation_summary.csv": pd.concat(summaries, ignore_index=True),
        }
    notes = leg_notes({side: result for side, (_, result, _) in legs.items()}) + notes
    if "" in folders:
        return Outcome(folders[""], notes, lines)
    return Outcome({}, notes, lines, folders=folders)
