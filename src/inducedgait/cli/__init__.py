"""The ``inducedgait`` command: analyze, inverse, validate, report, inspect, batch and demo.

One module per command (``cli/analyze.py``, …) says what the command adds to the options of
:class:`~inducedgait.core.options.Options` and runs it; :func:`main` parses, runs, prints the
notes and writes the tables. Exit status 0 on success and 2 with one line ``error: …`` on bad
input (DESIGN §2). Only :class:`~inducedgait.errors.InducedGaitError` is caught: anything else
is a bug and keeps its traceback. The heavy libraries are imported by a command when it runs,
never for ``--help``.

A command holds its ``--out`` alone while it runs (:func:`~inducedgait.io.folder_lock.hold_folder`:
a second command on the same folder stops at once, exit 2, naming the process that holds it)
and writes its whole output set (tables, figures, report) to a staging folder there, moved into
place together at the end (:class:`~inducedgait.io.writers.StagedOutputs`): all of it appears,
or none. Ctrl-C (SIGINT) and SIGTERM end a command with one line, nothing partial, and exit
status 130 or 143 (128 + the signal's number), without a traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import logging
import os
import shlex
import signal
import sys
import threading
import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path

from ..errors import InducedGaitError
from .arguments import Parser, add_options

__all__ = ["COMMANDS", "main", "parse_arguments"]

# Arrow's default allocator (mimalloc; pandas' strings are Arrow's) reserves 1 GiB of address
# space at its first use: under a 2 GB ``ulimit -v`` a 20,000-frame trial ran out of memory
# (40,000 crashed inside pandas). The system allocator takes what it uses (issue 22).
os.environ.setdefault("ARROW_DEFAULT_MEMORY_POOL", "system")

#: The commands, each a module of this package, in the order of ``--help``.
COMMANDS = ("analyze", "inverse", "validate", "report", "inspect", "batch", "demo")
#: The line a command that runs out of memory ends with.
_OUT_OF_MEMORY = "out of memory: analyse the trial in parts with --start/--end, or without --report"
#: The commands that analyse one trial and write into ``--out``.
_TRIAL_COMMANDS = ("analyze", "inverse", "validate", "report")


def _parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="inducedgait",
        description="Induced accelerations, forces and powers of walking (Hof & Otten 2005): "
        "what gravity, the body's motion, each joint moment and each muscle contribute to "
        "the accelerations of the foot, shank, thigh and trunk. Start with 'inducedgait "
        "demo'; 'inducedgait COMMAND --help' describes each command.",
    )
    parser.add_argument(
        "--version", action="version", version=f"inducedgait {_version()}", help="show the version"
    )
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for name in COMMANDS:
        if name == "batch":
            from .batch import add_batch_arguments

            batch = commands.add_parser(
                "batch",
                help="analyse many trials, in parallel on Dask, resumable, with a combined table",
                description="Run analyze (and --validate, --report) on every trial matching the "
                "patterns (.csv, .c3d, .trc); write OUT/<trial>/, summary.csv and "
                "combined.parquet (pip install inducedgait[batch]: dask's distributed for more "
                "than one worker, pyarrow for combined.parquet; without them one worker writes "
                "the rest, and says so).",
            )
            add_batch_arguments(batch)
            continue
        module = importlib.import_module(f".{name}", __name__)
        command = commands.add_parser(name, help=module.HELP, description=module.DESCRIPTION)
        if name in _TRIAL_COMMANDS:
            command.add_argument(
                "trial",
                metavar="TRIAL",
                help="the trial: a table (.csv: time, mtp_x, mtp_y, ankle_x, … in s, m, N; "
                "see the README), a C3D file (.c3d, with its force plates) or an OpenSim "
                "marker file (.trc, with --forces)",
            )
            add_options(command, name)
            command.add_argument(
                "--out",
                metavar="DIR",
                default=".",
                help="output folder, made if missing (default: the current folder)",
            )
        module.configure(command)
    return parser


def _version() -> str:
    """The installed package's version (the report says the same)."""
    from importlib import metadata

    try:
        return metadata.version("inducedgait")
    except metadata.PackageNotFoundError:  # pragma: no cover - running from a source tree
        return "unknown"


def parse_arguments(argv: Sequence[str] | None = None) -> argparse.Namespace:
    """The parsed command line (argparse exits with status 2 and one line on a usage error).

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    argparse.Namespace
        ``command``, the trial, the options and the command's own flags.

    Examples
    --------
    >>> parse_arguments(["inverse", "walk.csv", "--cutoff", "none"]).cutoff is None
    True
    """
    return _parser().parse_args(argv)


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised as an interruption so that every clean-up of one runs.

    Parameters
    ----------
    number : int
        The signal's number.

    Examples
    --------
    >>> Terminated(15).number
    15
    """

    def __init__(self, number: int) -> None:
        super().__init__(number)
        self.number = number


@contextlib.contextmanager
def _interruptions() -> Iterator[list[int]]:
    """SIGINT raises KeyboardInterrupt and SIGTERM :class:`Terminated` while the block runs.

    Yields the signals received: a library may turn the interruption into an error of its own
    (matplotlib's drawing a ValueError, a class being made a RuntimeError), which is then the
    interruption's doing, not a bug. An ignored SIGINT (a background job) stays ignored.
    """
    received: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield received
        return

    def interrupt(number: int, frame: object) -> None:
        received.append(number)
        if number == signal.SIGINT:
            raise KeyboardInterrupt
        signal.signal(number, signal.SIG_DFL)  # a second SIGTERM ends the process at once
        raise Terminated(number)

    previous = {signal.SIGTERM: signal.signal(signal.SIGTERM, interrupt)}
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        previous[signal.SIGINT] = signal.signal(signal.SIGINT, interrupt)
    try:
        yield received
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)


def exit_status(stop: KeyboardInterrupt) -> int:
    """The exit status of an interrupted command: 128 + the signal's number (130 for Ctrl-C).

    Parameters
    ----------
    stop : KeyboardInterrupt
        The interruption (a :class:`Terminated` for SIGTERM).

    Returns
    -------
    int
        130 for SIGINT, 143 for SIGTERM.

    Examples
    --------
    >>> exit_status(KeyboardInterrupt()), exit_status(Terminated(15))
    (130, 143)
    """
    return 128 + (stop.number if isinstance(stop, Terminated) else signal.SIGINT)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        0 on success, 2 on bad input (after one line ``error: …`` on stderr), 130 when
        interrupted by Ctrl-C and 143 by SIGTERM (after one line; nothing partial is left).

    Examples
    --------
    >>> main(["analyze", "no-such-trial.csv", "--body-mass", "70"])
    2
    """
    words = sys.argv[1:] if argv is None else list(argv)
    if not words:  # the usage and the commands, not only "required: command"
        print(_parser().format_help(), end="", file=sys.stderr)
        return 2
    with _interruptions() as received:
        try:
            arguments = parse_arguments(argv)
            logging.basicConfig(level=logging.WARNING, format="%(levelname)s: %(message)s")
            return _run(arguments, shlex.join(["inducedgait", *words]))
        except KeyboardInterrupt as stop:  # before or after the command's own handling of it
            print("interrupted", file=sys.stderr)
            return exit_status(stop)
        except Exception:
            if not received:
                raise  # a bug: its traceback
            print("interrupted", file=sys.stderr)  # and a library made it an error of its own
            return 128 + received[0]


def _run(arguments: argparse.Namespace, command: str) -> int:
    # A library's warning (numpy's overflow on a wild value) is held back: before an error line
    # it would only bury it; after a success it is shown as usual.
    if arguments.command == "batch":
        from .batch import batch_command

        with warnings.catch_warnings(record=True) as caught:
            try:
                status = batch_command(arguments)
            except MemoryError:
                print(f"error: {_OUT_OF_MEMORY}", file=sys.stderr)
                return 2
        _show(caught if status not in (2, 130, 143) else [])
        return status
    from ..io.folder_lock import hold_folder
    from ..io.writers import displayable

    module = importlib.import_module(f".{arguments.command}", __name__)
    given = getattr(arguments, "out", None)  # a command without --out writes nothing
    with warnings.catch_warnings(record=True) as caught:
        try:
            with hold_folder(given, command) if given is not None else contextlib.nullcontext():
                outcome = module.run(arguments)
                paths = _write(outcome, Path(given)) if given is not None else []
        except InducedGaitError as error:
            print(f"error: {error}", file=sys.stderr)
            return 2
        except KeyboardInterrupt as stop:
            # The outputs are all in place (a Ctrl-C held back over the renames) or none is.
            where = f" in {given}" if given is not None else ""
            print(f"interrupted; nothing partial is left{where}", file=sys.stderr)
            return exit_status(stop)
        except MemoryError:  # the estimate before reading missed (a report's figures)
            print(f"error: {_OUT_OF_MEMORY}", file=sys.stderr)
            return 2
    _show(caught)
    for note in outcome.notes:
        print(displayable(f"note: {note}"))
    for line in outcome.lines:
        print(displayable(line))
    figures = [path for path in paths if path.suffix in (".png", ".svg")]
    for path in paths:
        if path not in figures:
            print(displayable(f"wrote {path}"))
    if figures:  # one line for the report's figures, not one per file
        folder = Path(os.path.commonpath([path.parent for path in figures]))
        n_figures = len({path.with_suffix("") for path in figures})
        kinds = " and ".join(sorted({path.suffix[1:].upper() for path in figures}))
        print(displayable(f"wrote the report's {n_figures} figures ({kinds}) in {folder}/"))
    return 0


def _write(outcome, out: Path) -> list[Path]:
    """Write a command's report and tables into `out`, all together or none of them.

    Returns the files written, in their place in `out` (the tables, the page, its figures).
    """
    from dataclasses import replace

    from ..io.writers import StagedOutputs, displayable
    from .common import write_outcome

    staged = StagedOutputs(out)
    try:
        if outcome.report is not None:
            # A trial's name that is not valid UTF-8 is shown with its bytes as \\xNN.
            result, settings = outcome.report
            shown = {
                side: _displayable_result(one, displayable)
                for side, one in (result.items() if isinstance(result, dict) else [("", result)])
            }
            outcome = replace(outcome, report=(shown.get("", shown), settings))
        written = write_outcome(outcome, staged.folder)  # the tables, then the report
        staged.commit()
        paths = [out / path.relative_to(staged.folder) for path in written]
    except BaseException as error:
        staged.discard()
        if isinstance(error, InducedGaitError) and error.file:
            # Named as the user will look for it, not by the staging folder it failed in.
            error.file = error.file.replace(str(staged.folder), str(out))
        raise
    return paths


def _displayable_result(result, displayable):
    """A result whose text attributes can be printed and written as UTF-8."""
    result = result.copy(deep=False)
    result.attrs = {
        key: _displayable_value(value, displayable) for key, value in result.attrs.items()
    }
    return result


def _displayable_value(value, displayable):
    if isinstance(value, str):
        return displayable(value)
    if isinstance(value, list | tuple):
        return type(value)(_displayable_value(one, displayable) for one in value)
    return value


def _show(caught: list[warnings.WarningMessage]) -> None:
    """Show warnings held back, as Python would have (after the context that held them)."""
    for warning in caught:
        warnings.showwarning(
            warning.message, warning.category, warning.filename, warning.lineno, warning.file
        )


if __name__ == "__main__":
    sys.exit(main())
