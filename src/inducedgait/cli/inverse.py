"""``inducedgait inverse``: joint moments and forces by inverse dynamics."""

from __future__ import annotations

import argparse

from .common import Outcome, analyse_legs, both_legs_default, leg_notes

__all__ = ["HELP", "configure", "run"]

HELP = "joint moments and forces by inverse dynamics"
DESCRIPTION = (
    "Write joint_moments.csv (time, joint, moment, fx, fy) from the trial's kinematics and "
    "force plate; where the file holds the lab's own joint moments (Plug-in Gait's), also "
    "lab_moments.csv (time, joint, moment, lab_moment) and lab_comparison.csv (RMS difference "
    "per joint over the complete stances), and print the comparison. Without --side, a C3D "
    "or TRC file with both legs' points and plates gives both legs (OUT/right/, OUT/left/)."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """Without ``--side``, a lab file's both legs (as ``analyze``); no other flags.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser, after its options were added (by :func:`inducedgait.cli.main`).

    Examples
    --------
    >>> from inducedgait.cli.arguments import add_options
    >>> parser = argparse.ArgumentParser()
    >>> add_options(parser, "inverse")
    >>> configure(parser)
    >>> parser.parse_args([]).side is None
    True
    """
    both_legs_default(parser)


def run(arguments: argparse.Namespace) -> Outcome:
    """Inverse dynamics of the trial: ``joint_moments.csv``.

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
    ...     outcome = run(parse_arguments(["inverse", path, "--body-mass", "70"]))
    >>> list(outcome.tables)
    ['joint_moments.csv']
    """
    from ..analysis.pipeline import run_inverse
    from ..results.lab import comparison_lines, lab_comparison, lab_moments_table
    from ..results.tables import inverse_table

    legs, notes = analyse_legs(arguments, run_inverse)
    results = {side: result for side, (_, result, _) in legs.items()}
    lines, folders = [], {}
    for side, result in results.items():
        prefix = f"{side} leg: " if side else ""
        analysed = int(result["analysed"].sum())
        lines.append(
            f"{prefix}inverse dynamics of {result.sizes['time']} frames of {result.attrs['trial']}"
            + (f" ({analysed} analysed)" if analysed < result.sizes["time"] else "")
        )
        tables = {"joint_moments.csv": inverse_table(result)}
        if "lab_joint_moment" in result:
            comparison = lab_comparison(result)
            tables["lab_moments.csv"] = lab_moments_table(result)
            tables["lab_comparison.csv"] = comparison
            lines += [prefix + line for line in comparison_lines(comparison)]
        folders[side] = tables
    notes = leg_notes(results) + notes
    if "" in folders:
        return Outcome(folders[""], notes, lines)
    return Outcome({}, notes, lines, None, folders)
