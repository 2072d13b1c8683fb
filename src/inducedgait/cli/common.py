"""What the commands share: reading a trial once, and what a command hands back to ``main``."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from ..core.options import Options, OtherLeg, OtherSide

__all__ = [
    "BOTH_LEGS_HELP",
    "Outcome",
    "analyse_legs",
    "analysed_line",
    "both_legs_default",
    "leg_notes",
    "read_trials",
    "sources_line",
    "write_outcome",
]


@dataclass
class Outcome:
    """What a command wrote and says: tables to write, notes and lines to print, a report.

    Parameters
    ----------
    tables : dict of str to pandas.DataFrame
        File name -> table, written atomically into ``--out``.
    notes : list of str
        The analysis's notes, printed as ``note: …``.
    lines : list of str
        Further lines to print.
    report : tuple, optional
        ``(result, keywords of write_report)`` for a report; the result may be a mapping of
        side to result (both legs).
    folders : dict of str to dict, optional
        Sub-folder of ``--out`` (``right``, ``left``) -> its tables, as ``tables``.

    Examples
    --------
    >>> Outcome({}, ["a"], []).notes
    ['a']
    """

    tables: dict[str, Any]
    notes: list[str]
    lines: list[str]
    report: tuple | None = field(default=None)
    folders: dict[str, dict[str, Any]] = field(default_factory=dict)


def read_trials(path: str, options: Options) -> tuple[Any, Options]:
    """The trial read once, and the options with ``other-side`` read into the other leg's trial.

    Parameters
    ----------
    path : str
        The trial file.
    options : Options
        Every option.

    Returns
    -------
    trial : Trial
        As read.
    options : Options
        With ``contralateral`` an :class:`OtherLeg` of the other side's trial where it was
        :class:`OtherSide`, so that repeated analyses read each file once.

    Examples
    --------
    >>> import tempfile
    >>> from inducedgait import example_trial
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     example_trial().to_csv(f"{folder}/squat.csv", index=False)
    ...     trial, options = read_trials(f"{folder}/squat.csv", Options(body_mass=70.0))
    >>> trial.n_frames, options.contralateral
    (401, None)
    """
    from ..analysis.contralateral import other_leg_trial
    from ..analysis.legs import load_trial

    trial = load_trial(path, options)
    if isinstance(options.contralateral, OtherSide):
        other = other_leg_trial(options.contralateral, path, options)
        options = replace(options, contralateral=OtherLeg(other))
    return trial, options


def sources_line(result: Any) -> str:
    """Name the sources of a result as printed: ``sources gravity, velocity, …``.

    Parameters
    ----------
    result : xarray.Dataset
        An analysis.

    Returns
    -------
    str
        The sources, as printed.

    Examples
    --------
    >>> from inducedgait import analyze, example_trial
    >>> sources_line(analyze(example_trial(), body_mass=70.0, muscles=None))
    'sources gravity, velocity, ankle, knee, hip, total'
    """
    return "sources " + ", ".join(str(source) for source in result.source.values)


def analysed_line(result: Any) -> str:
    """Say what was analysed, as printed: ``analysed N frames of TRIAL: sources …``.

    Parameters
    ----------
    result : xarray.Dataset
        An analysis.

    Returns
    -------
    str
        The line, as printed.

    Examples
    --------
    >>> from inducedgait import analyze, example_trial
    >>> analysed_line(analyze(example_trial(), body_mass=70.0))[:35]
    'analysed 401 frames of <DataFrame>:'
    """
    n_frames = result.sizes["time"]
    analysed = int(result["analysed"].sum()) if "analysed" in result else n_frames
    unmeasured = (
        f" ({n_frames - analysed} of them not analysed, NaN: see the notes)"
        if analysed < n_frames
        else ""
    )
    return (
        f"analysed {n_frames} frames of {result.attrs['trial']}{unmeasured}: {sources_line(result)}"
    )


#: What ``--side`` says where a command analyses both legs by default.
BOTH_LEGS_HELP = (
    " (default: both legs where there are two, else the right); without --side, a C3D or TRC "
    "file with both legs' points and force plates is analysed for both legs (tables in "
    "OUT/right/ and OUT/left/), each with the other as its contralateral load where that "
    "keeps its stances, and one report of both"
)


def both_legs_default(parser: Any) -> None:
    """Make ``--side`` default to both legs (``None``) on a parser, and say so in its help.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser of ``analyze`` or ``validate``, after its options were added.

    Examples
    --------
    >>> import argparse
    >>> from inducedgait.cli.arguments import add_options
    >>> parser = argparse.ArgumentParser()
    >>> add_options(parser, "analyze")
    >>> both_legs_default(parser)
    >>> parser.parse_args([]).side is None
    True
    """
    from .arguments import help_without_default

    parser.set_defaults(side=None)
    for action in parser._actions:  # the one flag's help; argparse has no public accessor
        if action.dest == "side":
            # Not "(default right)": without the flag both legs are read where there are two.
            action.help = help_without_default("side") + BOTH_LEGS_HELP


def _has_plates(trial: Any) -> bool:
    """Whether a leg's trial has a measured stance (a force on this foot alone)."""
    import numpy as np

    states = getattr(trial, "contact_state", None)
    if states is not None:
        return bool(np.any(np.asarray(states) == "stance"))
    grf = getattr(trial, "grf", None)
    return grf is not None and bool(np.isfinite(grf).any())


def analyse_legs(
    arguments: Any, analyze: Any
) -> tuple[dict[str, tuple[Any, Any, Options]], list[str]]:
    """Each leg to analyse, its trial, result and options: both where the file has them.

    With ``--side`` given, or a table (one leg), or a file without both legs' points and
    plates, one leg, as the options say. Otherwise both, each with the other leg as its
    contralateral load unless another was asked for; where the other leg's load would leave
    one of this leg's stances out (the other foot on the ground unmeasured in it), this leg
    is analysed without it, and a note says so.

    Parameters
    ----------
    arguments : argparse.Namespace
        The parsed command line (``side`` None: not given).
    analyze : callable
        ``(trial, options) -> result``.

    Returns
    -------
    legs : dict of str to (Trial, xarray.Dataset, Options)
        Side -> its trial, result and options; the key ``""`` for one leg.
    notes : list of str
        What was chosen, to print with the notes.

    Raises
    ------
    InducedGaitError
        On bad input (the right leg's error where neither leg can be read).

    Examples
    --------
    >>> import tempfile
    >>> from inducedgait import example_trial
    >>> from inducedgait.analysis.pipeline import run
    >>> from inducedgait.cli import parse_arguments
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     example_trial().to_csv(f"{folder}/squat.csv", index=False)
    ...     legs, _ = analyse_legs(
    ...         parse_arguments(["analyze", f"{folder}/squat.csv", "--body-mass", "70"]), run
    ...     )
    >>> list(legs)
    ['']
    """
    import argparse
    from pathlib import Path

    from ..analysis.legs import load_trial
    from ..errors import InducedGaitError
    from ..io import LAB_SUFFIXES
    from .arguments import options_from

    given = vars(arguments).copy()
    side_given = given.get("side") is not None
    given["side"] = given.get("side") or "right"
    options = options_from(argparse.Namespace(**given))
    one_leg = (
        side_given
        or Path(str(arguments.trial)).suffix.lower() not in LAB_SUFFIXES
        or options.model_kind != "one-leg"
        or isinstance(options.contralateral, OtherLeg)
    )
    if one_leg:
        trial, options = read_trials(arguments.trial, options)
        return {"": (trial, analyze(trial, options), options)}, []
    trials, errors = {}, {}
    for side in ("right", "left"):
        try:
            trials[side] = load_trial(arguments.trial, replace(options, side=side))
        except InducedGaitError as error:
            errors[side] = error
    measured = [side for side in trials if _has_plates(trials[side])]
    if len(measured) < 2:
        side = measured[0] if measured else next(iter(trials), None)
        if side is None:
            raise errors["right"]
        trial, chosen = read_trials(arguments.trial, replace(options, side=side))
        missing = "left" if side == "right" else "right"
        why = errors.get(missing) or "no force plate measures it"
        return {side: (trial, analyze(trial, chosen), chosen)}, [
            f"{side} leg analysed alone: the {missing} leg is not ({why})"
        ]
    legs, notes = {}, []
    for side, other in (("right", "left"), ("left", "right")):
        own = replace(options, side=side)
        if options.contralateral is None or isinstance(options.contralateral, OtherSide):
            with_other = replace(own, contralateral=OtherLeg(trials[other]))
            result = analyze(trials[side], with_other)
            if options.contralateral is None and len(_own_stances(result)) > len(_stances(result)):
                result = analyze(trials[side], own)
                notes.append(
                    f"{side} leg: without the {other} leg's load, which would leave out a "
                    f"{side} stance (the {other} foot is on the ground unmeasured in it); "
                    "--contralateral other-side uses it anyway"
                )
                legs[side] = (trials[side], result, own)
                continue
            legs[side] = (trials[side], result, with_other)
        else:
            legs[side] = (trials[side], analyze(trials[side], own), own)
    return legs, notes


def _stances(result: Any) -> list[tuple[int, int]]:
    from ..results.stances import stance_frames

    return stance_frames(result)


def _own_stances(result: Any) -> list[tuple[int, int]]:
    """The complete stances the leg would have on its own contact states alone."""
    import numpy as np
    import xarray as xr

    from ..results.stances import stance_frames

    own = np.isin(np.asarray(result["contact_state"].values), ["stance", "swing"])
    return stance_frames(xr.Dataset({"contact": result["contact"], "analysed": ("time", own)}))


def write_outcome(outcome: Outcome, out: str) -> list[Any]:
    """Write a command's outputs into ``out``: the tables first, then the report's files.

    Parameters
    ----------
    outcome : Outcome
        What the command made.
    out : str
        The output folder.

    Returns
    -------
    list of Path
        The files written: the tables, the report's page, then its figures.

    Raises
    ------
    InducedGaitError
        On a report setting that does not fit the analysis (before anything is written) or a
        folder that cannot be written.

    Examples
    --------
    >>> import tempfile
    >>> import pandas as pd
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     paths = write_outcome(Outcome({"a.csv": pd.DataFrame({"x": [1]})}, [], []), folder)
    >>> [path.name for path in paths]
    ['a.csv']
    """
    from pathlib import Path

    from ..io.writers import write_files_atomic, write_tables_atomic

    report = None
    if outcome.report is not None:
        # Imported here: plotting loads matplotlib, which no other command needs.
        from ..report.page import REPORT_NAME, report_files
        from ..report.render import report_jobs

        result, settings = outcome.report
        # A bad setting fails before any write; the figures drawn in parallel (issue 20).
        report = report_files(result, **settings, jobs=report_jobs())
    paths = []
    if outcome.tables:
        paths += write_tables_atomic(outcome.tables, out)
    for folder, tables in outcome.folders.items():
        paths += write_tables_atomic(tables, Path(out) / folder)
    if report is not None:
        write_files_atomic(report, out)
        paths.append(Path(out) / REPORT_NAME)
        paths += [Path(out) / name for name in report if name != REPORT_NAME]
    return paths


def leg_notes(results: dict[str, Any]) -> list[str]:
    """The notes of one or two legs' analyses: those of both once, the others by leg.

    Parameters
    ----------
    results : dict of str to xarray.Dataset
        Side (``""`` for one leg) -> its result.

    Returns
    -------
    list of str
        The notes, each leg's own prefixed ``right leg:`` or ``left leg:``.

    Examples
    --------
    >>> import xarray as xr
    >>> leg_notes({"right": xr.Dataset(attrs={"notes": ["a", "b"]}),
    ...            "left": xr.Dataset(attrs={"notes": ["a", "c"]})})
    ['a', 'right leg: b', 'left leg: c']
    """
    lists = {side: list(result.attrs.get("notes", [])) for side, result in results.items()}
    if len(lists) < 2:
        return next(iter(lists.values()), [])
    shared = [note for note in next(iter(lists.values())) if all(note in n for n in lists.values())]
    own = [
        f"{side} leg: {note}"
        for side, notes in lists.items()
        for note in notes
        if note not in shared
    ]
    return shared + own
