"""The ``inducedgait`` command: ``analyze`` a trial, or run the ``demo``.

Exit status 0 on success and 2 with one line ``error: …`` on bad input (DESIGN §2). Only
:class:`~inducedgait.errors.InducedGaitError` is caught: anything else is a bug and keeps its
traceback.
"""

from __future__ import annotations

import argparse
import logging
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from .errors import InducedGaitError
from .io.example import EXAMPLE_BODY_MASS, example_trial
from .io.results import write_tables_atomic
from .pipeline import analyze, tables

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line, like every other bad input."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"error: {message} (see {self.prog} --help)\n")


def _cutoff(text: str) -> float | None:
    if text.strip().lower() == "none":
        return None
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a frequency in Hz or 'none', got {text!r}"
        ) from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"cutoff must be a positive number of Hz, got {text!r}")
    return value


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


def _non_negative(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"expected a number >= 0, got {text!r}")
    return value


def _add_analysis_options(parser: argparse.ArgumentParser, *, out: str) -> None:
    body = parser.add_mutually_exclusive_group()
    body.add_argument("--model", metavar="MODEL.toml", help="segment parameters (DESIGN §2)")
    body.add_argument(
        "--body-mass",
        metavar="KG",
        type=_positive,
        help="scale Winter's (2009) table to this body mass and the trial's segment lengths",
    )
    parser.add_argument(
        "--cutoff",
        metavar="HZ|none",
        type=_cutoff,
        default=6.0,
        help="low-pass cutoff of the 4th-order zero-lag Butterworth filter (default 6; "
        "'none': points as given)",
    )
    parser.add_argument(
        "--contact-threshold",
        metavar="N",
        type=_non_negative,
        default=20.0,
        help="vertical force above which the foot is pinned at the CoP (default 20)",
    )
    parser.add_argument("--out", metavar="DIR", default=out, help=f"output folder (default {out})")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="inducedgait",
        description="Induced accelerations, forces and powers of walking (Hof & Otten 2005).",
    )
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    analyze_parser = commands.add_parser(
        "analyze",
        help="induced accelerations, reactions and powers of one trial",
        description="Write induced_accelerations.csv, reactions.csv and power.csv for a trial.",
    )
    analyze_parser.add_argument("trial", metavar="TRIAL", help="trial table (.csv, DESIGN §2)")
    _add_analysis_options(analyze_parser, out=".")
    demo_parser = commands.add_parser(
        "demo",
        help="analyse the built-in synthetic example trial",
        description="Write the synthetic one-leg squat that the package generates "
        "(example_trial.csv), analyse it and write the result tables beside it.",
    )
    demo_parser.add_argument(
        "--out", metavar="DIR", default="inducedgait-demo", help="output folder"
    )
    return parser


def _report(result, paths: list[Path]) -> None:
    for note in result.attrs["notes"]:
        print(f"note: {note}")
    n_frames = result.sizes["time"]
    sources = ", ".join(str(source) for source in result.source.values)
    print(f"analysed {n_frames} frames of {result.attrs['trial']}; sources: {sources}")
    for path in paths:
        print(f"wrote {path}")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        0 on success, 2 on bad input (after one line ``error: …`` on stderr).

    Examples
    --------
    >>> main(["analyze", "no-such-trial.csv", "--body-mass", "70"])
    2
    """
    arguments = _parser().parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s: %(message)s")
    try:
        if arguments.command == "demo":
            trial = example_trial()
            result = analyze(trial, body_mass=EXAMPLE_BODY_MASS)
            result.attrs["trial"] = "the synthetic example (a one-leg squat, see README)"
            written = {"example_trial.csv": trial, **tables(result)}
        else:
            result = analyze(
                arguments.trial,
                arguments.model,
                body_mass=arguments.body_mass,
                cutoff=arguments.cutoff,
                contact_threshold=arguments.contact_threshold,
            )
            written = tables(result)
        paths = write_tables_atomic(written, arguments.out)
    except InducedGaitError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    _report(result, paths)
    return 0


if __name__ == "__main__":
    sys.exit(main())
