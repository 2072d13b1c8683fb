"""The ``inducedgait batch`` command: its arguments, the progress it shows, its exit status.

:func:`add_batch_arguments` is the one place where the command's options are declared (the
shared groups come from :mod:`inducedgait.cli.arguments`); :func:`batch_command` hands what they
parse to :func:`~inducedgait.cli.batch.run.run_batch`, shows each finished trial (a bar on a
terminal, a line per trial otherwise) and turns the outcome into an exit status.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path
from typing import TextIO

from ...core.options import option_fields, whole_at_least
from ...errors import InducedGaitError
from ..arguments import add_options, argument_type, options_from

__all__ = ["add_batch_arguments", "batch_command"]


def add_batch_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``inducedgait batch`` to a (sub)parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser of the ``batch`` command; :func:`batch_command` reads what it parses.

    Examples
    --------
    >>> parser = argparse.ArgumentParser(prog="inducedgait batch")
    >>> add_batch_arguments(parser)
    >>> arguments = parser.parse_args(["trials/*.csv", "--out", "results", "--workers", "2"])
    >>> arguments.patterns, arguments.workers, arguments.cutoff
    (['trials/*.csv'], 2, 6.0)
    """
    parser.add_argument(
        "patterns",
        metavar="PATTERN",
        nargs="+",
        help="trial files or glob patterns (quote them; ** for any depth of folders)",
    )
    parser.add_argument(
        "--out", metavar="DIR", required=True, help="output folder: one subfolder per trial"
    )
    keys = ", ".join(f.name for f in option_fields("batch"))
    parser.add_argument(
        "--settings",
        "--body-mass-from",
        dest="settings",
        metavar="FILE",
        help="per-trial settings table (.csv with a 'trial' column, or .toml tables) keyed by "
        f"file name, with any of the options as columns: {keys} (paths relative to FILE); "
        "they override the options below for that trial (a file per trial, e.g. the other "
        "leg's contralateral trial or a TRC's forces, goes there)",
    )
    add_options(parser, "batch")
    parser.add_argument(
        "--validate",
        action="store_true",
        help="also write each trial's checks (validation.csv, power_balance.csv, "
        "validation_summary.csv) and their pass or fail in summary.csv",
    )
    parser.add_argument(
        "--report",
        action="store_true",
        help="also write each trial's report.html and its figures",
    )
    where = parser.add_mutually_exclusive_group()
    where.add_argument(
        "--workers",
        metavar="N",
        type=argument_type(whole_at_least(1, "a number of workers")),
        default=1,
        help="worker processes of a local Dask cluster (default 1: no cluster, the trials in a "
        "child process of this one)",
    )
    where.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on an existing Dask distributed cluster (e.g. tcp://host:8786)",
    )


class _Printer:
    """Progress for people: a bar on a terminal, one line per trial otherwise."""

    def __init__(self, bar: TextIO | None, lines: TextIO) -> None:
        self.bar, self.lines = bar, lines
        self.start = time.monotonic()
        self.n_run = self.n_failed = 0
        self.width = 0

    def __call__(self, row: dict, n_done: int, n_trials: int) -> None:
        self.n_failed += row["status"] == "failed"
        self.n_run += not row["reused"]
        if row["status"] == "failed":
            what = f"failed {row['trial']}: {row['error']}"
        elif row["reused"]:
            what = f"unchanged {row['trial']}"
        else:
            what = f"ok {row['trial']} ({row['elapsed_total']:.2f} s)"
        line = f"[{n_done:{len(str(n_trials))}}/{n_trials}] {what}"
        if self.bar is None:
            print(line, file=self.lines, flush=True)
            return
        if row["status"] == "failed":  # above the bar, so that it stays in view
            print(f"\r{line:<{self.width}}", file=self.bar)
        elapsed = time.monotonic() - self.start
        rate = self.n_run / elapsed if elapsed > 0 else 0.0
        left = (n_trials - n_done) / rate if rate > 0 else math.nan
        filled = round(20 * n_done / n_trials)
        eta = "--:--" if math.isnan(left) else f"{int(left) // 60:02d}:{int(left) % 60:02d}"
        bar = (
            f"[{'#' * filled}{'.' * (20 - filled)}] {n_done}/{n_trials} done, "
            f"{self.n_failed} failed, {rate:.1f} trials/s, {eta} left"
        )
        self.width = max(self.width, len(bar))
        print(f"\r{bar:<{self.width}}", end="", file=self.bar, flush=True)

    def close(self) -> None:
        if self.width:
            print(file=self.bar, flush=True)


def batch_command(arguments: argparse.Namespace) -> int:
    """Run ``inducedgait batch`` from parsed arguments (:func:`add_batch_arguments`).

    Parameters
    ----------
    arguments : argparse.Namespace
        The parsed options.

    Returns
    -------
    int
        0 when every trial is ``ok``, 1 when some failed (see ``summary.csv``), 2 on bad
        input (after one line ``error: …`` on stderr), 130 when interrupted (143 by SIGTERM).

    Examples
    --------
    >>> parser = argparse.ArgumentParser(prog="inducedgait batch")
    >>> add_batch_arguments(parser)
    >>> batch_command(parser.parse_args(["no-such-*.csv", "--out", "x", "--body-mass", "70"]))
    2
    """
    from .combined import WITHOUT_PYARROW, combined_available
    from .run import run_batch
    from .settings import expand

    printer = _Printer(sys.stderr if sys.stderr.isatty() else None, sys.stdout)
    try:
        trials = expand(arguments.patterns)
        options = options_from(arguments)
        summary = run_batch(
            trials,
            arguments.out,
            settings=arguments.settings,
            validate=arguments.validate,
            report=arguments.report,
            workers=arguments.workers,
            scheduler=arguments.scheduler,
            progress=printer,
            **{f.name: getattr(options, f.name) for f in option_fields("batch")},
        )
    except InducedGaitError as error:
        printer.close()
        print(f"error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as stop:
        from .. import exit_status

        printer.close()
        print(
            f"interrupted after {printer.n_run} trials; nothing partial is left. Run the same "
            "command again to do the rest.",
            file=sys.stderr,
        )
        return exit_status(stop)
    printer.close()
    out = Path(arguments.out)
    n_failed = int((summary["status"] == "failed").sum())
    n_reused = int(summary["reused"].sum())
    print(
        f"{len(summary)} trials: {len(summary) - n_failed} ok ({n_reused} unchanged), "
        f"{n_failed} failed"
    )
    print(f"wrote {out / 'summary.csv'}")
    if (out / "combined.parquet").exists():
        print(f"wrote {out / 'combined.parquet'}")
    elif not combined_available():
        print(f"note: {WITHOUT_PYARROW}")
    return 1 if n_failed else 0
