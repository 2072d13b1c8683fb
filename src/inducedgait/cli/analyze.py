"""``inducedgait analyze``: induced accelerations, reactions, powers and work of one trial."""

from __future__ import annotations

import argparse

from .common import Outcome, analyse_legs, analysed_line, both_legs_default, leg_notes
from .report import add_report_flags, report_flags_checked, report_settings

__all__ = ["HELP", "configure", "run"]

HELP = "induced accelerations, reactions and powers of one trial"
DESCRIPTION = (
    "Write induced_accelerations.csv, reactions.csv, power.csv and work.csv (work of each "
    "source per stance and push-off) for a trial."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the flags of ``analyze`` beyond the options (and the report's, for ``--report``).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser (the trial and the options are added by :func:`inducedgait.cli.main`).

    Examples
    --------
    >>> parser = argparse.ArgumentParser()
    >>> configure(parser)
    >>> parser.parse_args(["--normalise"]).normalise
    True
    """
    parser.add_argument(
        "--report",
        action="store_true",
        help="also write report.html and its figures (as the report command; its flags below)",
    )
    parser.add_argument(
        "--normalise",
        action="store_true",
        help="write the tables on 0-100 %% of each gait cycle (columns cycle, cycle_percent) "
        "instead of against time",
    )
    add_report_flags(parser)
    both_legs_default(parser)


def run(arguments: argparse.Namespace) -> Outcome:
    """Analyse the trial; the tables (on gait cycles with ``--normalise``) and work.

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
    ...     outcome = run(parse_arguments(["analyze", path, "--body-mass", "70"]))
    >>> sorted(name for name in outcome.tables if not name.startswith("muscle"))
    ['induced_accelerations.csv', 'power.csv', 'reactions.csv', 'work.csv']
    >>> sorted(name for name in outcome.tables if name.startswith("muscle"))  # the default pair
    ['muscle_forces.csv', 'muscle_potentials.csv', 'muscles.csv']
    """
    from ..analysis.pipeline import run as analyze
    from ..results.cycles import normalise_cycles
    from ..results.muscles import muscle_tables
    from ..results.summary import work_table
    from ..results.tables import tables

    legs, notes = analyse_legs(arguments, analyze)
    results = {side: result for side, (_, result, _) in legs.items()}
    notes += report_flags_checked(arguments, results)
    lines, folders = [], {}
    for side, result in results.items():
        lines.append(f"{side} leg: {analysed_line(result)}" if side else analysed_line(result))
        work = {} if legs[side][2].per_unit else {"work.csv": work_table(result)}
        work |= muscle_tables(result)
        if arguments.normalise:
            result = normalise_cycles(result)
            lines.append(f"normalised to {result.sizes['cycle']} gait cycle(s)")
        folders[side] = {**tables(result), **work}
    report = None
    if arguments.report:
        report = (results.get("", results), report_settings(arguments))
    notes = leg_notes(results) + notes
    if "" in folders:
        return Outcome(folders[""], notes, lines, report)
    return Outcome({}, notes, lines, report, folders)
