"""``inducedgait report``: one self-contained HTML page with the figures of an analysis.

Its flags ``--source``, ``--instants`` and ``--figure-format`` are the report's own settings, not
the analysis's:
:func:`add_report_flags` adds them to ``report`` and to ``analyze`` (for ``--report``), and
:func:`report_settings` turns them into :func:`~inducedgait.report.write_report`'s keywords.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from ..core.options import FIGURE_FORMAT, FIGURE_FORMATS
from .common import Outcome, analyse_legs, analysed_line, both_legs_default, leg_notes

__all__ = [
    "HELP",
    "add_report_flags",
    "configure",
    "percent_list",
    "report_flags_checked",
    "report_settings",
    "run",
]

HELP = "an HTML report: the paper's checks and figures, an animated stick figure"
DESCRIPTION = (
    "Write report.html (one self-contained page: open it in any browser) and every figure as "
    "PNG (--figure-format for SVG): the paper's checks with pass or fail, the stance leg at "
    "four instants with each source's induced accelerations (the paper's Fig. 1), where each "
    "source's power goes (Fig. 2), each source's share of the ground reaction force, and an "
    "animated stick figure."
)
#: The paper's instants, as the flag's default says them.
_PAPER_INSTANTS = "21,39,48,57"


def percent_list(text: str) -> tuple[float, ...]:
    """Read percentages separated by commas, e.g. ``21,39,48,57``.

    Parameters
    ----------
    text : str
        The flag's text.

    Returns
    -------
    tuple of float
        Units: %.

    Raises
    ------
    argparse.ArgumentTypeError
        If an item is not a number >= 0.

    Examples
    --------
    >>> percent_list("21, 39,48")
    (21.0, 39.0, 48.0)
    """
    values = []
    for item in text.split(","):
        try:
            value = float(item)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and value >= 0):
            raise argparse.ArgumentTypeError(
                f"expected percentages >= 0 separated by commas (e.g. {_PAPER_INSTANTS}), "
                f"got {text!r}"
            )
        values.append(value)
    return tuple(values)


def _names(text: str) -> tuple[str, ...]:
    names = tuple(item.strip() for item in text.split(",") if item.strip())
    if not names:
        raise argparse.ArgumentTypeError("expected source names separated by commas")
    return names


def add_report_flags(parser: argparse.ArgumentParser) -> None:
    """Add the report's own flags, ``--source``, ``--instants`` and ``--figure-format``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser of ``report`` or ``analyze``.

    Examples
    --------
    >>> parser = argparse.ArgumentParser()
    >>> add_report_flags(parser)
    >>> parser.parse_args(["--source", "soleus,gravity", "--instants", "30,50"]).instants
    (30.0, 50.0)
    """
    group = parser.add_argument_group("report")
    group.add_argument(
        "--source",
        metavar="NAME[,NAME…]",
        type=_names,
        default=None,
        help="the sources of the stick figures, one panel each, e.g. soleus,gravity (any of "
        "the analysis's: gravity, velocity, ankle, knee, hip, contralateral, the muscles, "
        "total); the animation starts with the first (default: soleus, gastrocnemius and "
        "gravity where --muscles gives them, else ankle, knee, hip and gravity)",
    )
    group.add_argument(
        "--instants",
        metavar="PCT[,PCT…]",
        type=percent_list,
        default=None,
        help="the stick figures' instants, %% of the gait cycle from heel strike (default "
        f"{_PAPER_INSTANTS}, the paper's; without a complete cycle in the trial a stance "
        "stands for the paper's 0-61 %%, and the figure says so)",
    )
    group.add_argument(
        "--figure-format",
        choices=FIGURE_FORMATS,
        default=FIGURE_FORMAT,
        help="the files of each figure beside the page: png (100 dpi, shown in the page), svg "
        "(vector, for print and publication; shown in the page instead) or both; each figure "
        f"is drawn once per file (default {FIGURE_FORMAT})",
    )


def report_settings(arguments: argparse.Namespace) -> dict[str, Any]:
    """The keywords of :func:`~inducedgait.report.write_report` from the report's flags.

    Parameters
    ----------
    arguments : argparse.Namespace
        Parsed by a parser with :func:`add_report_flags`.

    Returns
    -------
    dict
        ``sources`` and ``percent`` (None where the flag was not given), ``figure_format``.

    Examples
    --------
    >>> report_settings(argparse.Namespace(source=("knee",), instants=None, figure_format="svg"))
    {'sources': ['knee'], 'percent': None, 'figure_format': 'svg'}
    """
    sources = None if arguments.source is None else list(arguments.source)
    percent = None if arguments.instants is None else list(arguments.instants)
    return {"sources": sources, "percent": percent, "figure_format": arguments.figure_format}


def report_flags_checked(arguments: argparse.Namespace, results: dict[str, Any]) -> list[str]:
    """Check ``--source`` against every leg's analysis, whether or not a report is written.

    One check for every command that takes the flag (``analyze``, ``report``), so that a name
    the analysis does not have is the same one-line error with or without ``--report``.

    Parameters
    ----------
    arguments : argparse.Namespace
        Parsed by a parser with :func:`add_report_flags` (``report`` absent or True: written).
    results : dict of str to xarray.Dataset
        Side (``""`` for one leg) -> its result.

    Returns
    -------
    list of str
        A note where the report's flags were given without a report (they change nothing).

    Raises
    ------
    InputError
        On a source an analysis does not have (:func:`~inducedgait.plots.style.check_sources`).

    Examples
    --------
    >>> import xarray as xr
    >>> result = xr.Dataset(coords={"source": ["gravity", "total"]})
    >>> given = argparse.Namespace(source=("gravity",), instants=None, report=False)
    >>> report_flags_checked(given, {"": result})[0][:45]
    '--source and --instants shape the report only'
    """
    from ..plots.style import check_sources

    if arguments.source is not None:
        for result in results.values():
            check_sources(result, list(arguments.source))
    given = arguments.source is not None or arguments.instants is not None
    if given and not getattr(arguments, "report", True):
        return [
            "--source and --instants shape the report only: without --report they change nothing"
        ]
    return []


def configure(parser: argparse.ArgumentParser) -> None:
    """Add ``--source`` and ``--instants``; without ``--side`` a lab file's both legs.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser (the trial and the options are added by :func:`inducedgait.cli.main`).

    Examples
    --------
    >>> parser = argparse.ArgumentParser()
    >>> configure(parser)
    >>> parser.parse_args(["--source", "gravity"]).source
    ('gravity',)
    """
    add_report_flags(parser)
    both_legs_default(parser)


def run(arguments: argparse.Namespace) -> Outcome:
    """Analyse the trial for its report.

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
    ...     outcome = run(parse_arguments(["report", path, "--body-mass", "70"]))
    >>> outcome.tables, outcome.report[1]
    ({}, {'sources': None, 'percent': None, 'figure_format': 'png'})
    """
    from ..analysis.pipeline import run as analyze

    legs, notes = analyse_legs(arguments, analyze)
    results = {side: result for side, (_, result, _) in legs.items()}
    report_flags_checked(arguments, results)
    lines = [
        f"{side} leg: {analysed_line(result)}" if side else analysed_line(result)
        for side, result in results.items()
    ]
    report = (results.get("", results), report_settings(arguments))
    return Outcome({}, leg_notes(results) + notes, lines, report)
