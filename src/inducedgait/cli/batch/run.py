"""Running a batch: one trial (:func:`run_trial`), many (:func:`run_batch`), here or on Dask.

Every trial is analysed by :func:`run_trial`, a pure ``(trial, settings) -> (paths, summary
row)`` task (STYLE §6): it writes ``out/<trial key>/`` (its stem made a plain folder name,
:mod:`.keys`) and returns what it wrote and one row of ``summary.csv``
(:data:`SUMMARY_COLUMNS`). :func:`run_batch` submits them all and gathers the rows as they
finish:

* **Where**: ``workers=1`` without a scheduler runs the trials one after the other in a child
  process of this one (no cluster to start, no dask needed); ``workers=N`` starts a Dask
  ``LocalCluster`` of ``N`` worker processes with one thread each; ``scheduler=ADDRESS`` uses
  an existing Dask distributed cluster unchanged (its workers must import the same inducedgait
  and see the same files: the trials and ``out`` on a shared file system).
* **Failure isolation**: an exception in a trial (bad input, a singular system, even a bug) or
  a worker that died running it becomes a ``failed`` row with the message; the batch goes on.
  On one worker the trials run in a forked child process (:mod:`.apart`; in this process
  where the platform cannot fork): a crash of it (a signal, the out-of-memory killer) is the
  ``failed`` row of the trial it was running, as a dead Dask worker's is, and the next trial
  gets a new child.
* **Outputs**: per trial the four CSV files of ``inducedgait analyze`` (with ``work.csv``),
  with ``validate`` also ``validation.csv``, ``power_balance.csv`` and
  ``validation_summary.csv``, with ``report``
  also ``report.html`` and its figures, and ``normalised.parquet`` (the trial's part of the
  combined dataset, :mod:`.combined`), then the hash file (:mod:`.reuse`: all or nothing of
  ours, and reused when nothing changed).
* **Interrupting** (Ctrl-C) cancels what has not started, closes a local cluster (its worker
  processes ignore SIGINT and finish the trial they are running), removes the temporary and
  incomplete files of the trials that did not finish, writes ``summary.csv`` with the trials
  finished so far and re-raises :class:`KeyboardInterrupt`. On a cluster given by
  ``scheduler`` the trials running at that moment cannot be stopped: they finish, all or
  nothing, by themselves. ``summary.csv`` is also rewritten (atomically) at most every two
  seconds while the batch runs, so a killed batch leaves a usable one.
"""

from __future__ import annotations

import contextlib
import math
import os
import signal
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from ...analysis.pipeline import run as analyze
from ...core.options import NOT_APPLICABLE, Options
from ...errors import InducedGaitError, InputError
from ...io.folder_lock import hold_folder
from ...io.writers import displayable, write_csv_atomic, write_tables_atomic
from ...results.muscles import muscle_tables
from ...results.summary import work_table
from ...results.tables import tables
from ...results.validation import (
    VALIDATION_FIGURES,
    power_balance,
    trial_figures,
    validation_summary,
    validation_table,
)
from .apart import Died, Worker
from .combined import (
    CombinedDataset,
    combined_available,
    cycles_of,
    normalised_table,
    write_parquet,
)
from .keys import own_outputs, trial_folder, trial_key, trial_keys
from .reuse import (
    REPORT_FILES,
    clear_folder,
    clear_temporaries,
    reusable_row,
    trial_hash,
    write_hash_file,
)
from .settings import (
    SETTINGS_KEYS,
    TrialSettings,
    check_defaults,
    settings_for_trials,
)

__all__ = ["SUMMARY_COLUMNS", "VALIDATION_FIGURES", "run_batch", "run_trial"]

#: Columns of ``summary.csv``; ``validate`` adds :data:`VALIDATION_FIGURES`.
SUMMARY_COLUMNS = (
    "trial",
    "file",
    "status",
    "error",
    "reused",
    "n_frames",
    "duration",
    "n_cycles",
    "normalised_over",
    *SETTINGS_KEYS,
    "elapsed_analyze",
    "elapsed_write",
    "elapsed_total",
    "notes",
    "hash",
)
#: Least time between two rewrites of ``summary.csv`` while a batch runs. Units: s.
_SUMMARY_INTERVAL = 2.0

Progress = Callable[[dict, int, int], None]


# --- one trial --------------------------------------------------------------------------------


def _settings_columns(settings: TrialSettings) -> dict[str, Any]:
    """Each option's column: numbers as numbers (NaN where unset), the rest as text."""
    text = settings.options.as_text()
    columns: dict[str, Any] = {}
    for name in SETTINGS_KEYS:
        value = getattr(settings, name)
        numeric = Options.option(name).python_type.startswith(("float", "int"))
        if numeric and not isinstance(value, bool):
            columns[name] = math.nan if value is None else value
        else:
            columns[name] = text[name]
    return columns


def _failed_row(trial: Path, key: str, settings: TrialSettings, message: str, digest: str) -> dict:
    row = dict.fromkeys(SUMMARY_COLUMNS, math.nan)
    row |= {
        "trial": key,
        "file": displayable(str(trial)),
        "status": "failed",
        "error": displayable(message),
    }
    row |= {"reused": False, "normalised_over": "", "notes": "", "hash": digest}
    row |= _settings_columns(settings)
    if settings.validate:
        row |= dict.fromkeys(VALIDATION_FIGURES, math.nan)
    return row


def _message(error: BaseException) -> str:
    if isinstance(error, InducedGaitError):
        return str(error)
    # Not bad input but a bug (or a resource running out): say so, with the exception's type.
    return f"unexpected {type(error).__name__}: {error}"


def run_trial(
    trial: str | os.PathLike[str],
    settings: TrialSettings,
    out: str | os.PathLike[str],
    key: str | None = None,
) -> tuple[list[Path], dict]:
    """Analyse one trial into ``out/<key>/``: the task that a batch runs for each trial.

    Parameters
    ----------
    trial : str or path-like
        The trial table (DESIGN §2), or a C3D or TRC file (read with the settings' side,
        marker map, forces, …: :func:`~inducedgait.io.read_trial`).
    settings : TrialSettings
        Model, options and whether to validate and to write a report.
    out : str or path-like
        The batch's output folder; the trial's outputs go to its subfolder `key`.
    key : str, optional
        The trial's folder name and its name in the summary (:func:`.keys.trial_keys`, unique
        in the batch); default the trial's stem made a plain folder name
        (:func:`.keys.trial_key`). The folder must lie in `out` and not be a symbolic link.

    Returns
    -------
    paths : list of Path
        The files written (none when the trial failed): those of ``inducedgait analyze``
        (:data:`~inducedgait.cli.batch.reuse.OUTPUT_FILES`), without the hash file.
    row : dict
        The trial's row of ``summary.csv`` (:data:`SUMMARY_COLUMNS`): ``status`` is ``ok`` or
        ``failed`` with ``error`` (also when the trial's folder is a symbolic link or a file:
        nothing is written or removed through it).

    Notes
    -----
    Pure in the sense that matters for a batch: the outputs depend only on the arguments and
    the files they name, and nothing is modified but the trial's own folder. Any
    :class:`Exception` becomes a ``failed`` row and an empty folder; an interruption
    (:class:`KeyboardInterrupt`) empties the folder too and is re-raised.

    Examples
    --------
    >>> import tempfile
    >>> from inducedgait import example_trial
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = Path(folder) / "squat.csv"
    ...     example_trial(duration=2.0, rate=50.0).to_csv(path, index=False)
    ...     paths, row = run_trial(path, TrialSettings(body_mass=70.0), Path(folder) / "out")
    ...     names = sorted(p.name for p in (Path(folder) / "out" / "squat").iterdir())
    >>> row["status"], row["normalised_over"], names[0]
    ('ok', 'whole trial', '.inducedgait-hash')
    """
    start = time.perf_counter()
    trial = Path(trial)
    key = trial_key(trial.stem) if key is None else key
    digest = trial_hash(trial, settings)
    try:
        folder = trial_folder(Path(out), key)
    except InputError as error:
        return [], _failed_row(trial, key, settings, str(error), digest)
    clear_folder(folder)
    try:
        result = analyze(trial, settings.options)
        written = tables(result)
        if not settings.per_unit:
            written["work.csv"] = work_table(result)
        written |= muscle_tables(result)
        figures = {}
        if settings.validate:
            summary = validation_summary(result)
            written |= {
                "validation.csv": validation_table(result),
                "power_balance.csv": power_balance(result),
                "validation_summary.csv": summary,
            }
            figures = trial_figures(summary)
        # The trial's part of the combined dataset, where pyarrow is there to write it.
        normalised, n_cycles, over = None, *cycles_of(result)
        if combined_available():
            normalised, n_cycles, over = normalised_table(result, key)
        analysed = time.perf_counter()
        paths = []
        if settings.report:
            paths += _write_report(result, folder)
        paths += write_tables_atomic(written, folder, durable=False)
        if normalised is not None:
            write_parquet(normalised, folder / "normalised.parquet")
            paths.append(folder / "normalised.parquet")
        time_ = result["time"].values
        row = {
            "trial": key,
            "file": displayable(str(trial)),
            "status": "ok",
            "error": "",
            "reused": False,
            "n_frames": int(time_.size),
            "duration": float(time_[-1] - time_[0]),
            "n_cycles": n_cycles if over == "gait cycle" else 0,
            "normalised_over": over,
            **_settings_columns(settings),
            "elapsed_analyze": analysed - start,
            "elapsed_write": math.nan,
            "elapsed_total": math.nan,
            "notes": displayable("; ".join(str(note) for note in result.attrs["notes"])),
            "hash": digest,
            **figures,
        }
        finished = time.perf_counter()
        row["elapsed_write"] = finished - analysed
        row["elapsed_total"] = finished - start
        write_hash_file(folder, digest, paths, row)
    except Exception as error:
        clear_folder(folder)
        row = _failed_row(trial, key, settings, _message(error), digest)
        row["elapsed_total"] = time.perf_counter() - start
        return [], row
    except BaseException:
        clear_folder(folder)
        raise
    return paths, row


def _write_report(result, folder: Path) -> list[Path]:
    """Write ``report.html`` and its figures into the trial's folder, as ``analyze --report``."""
    # Imported here: plotting loads matplotlib, which a batch without reports does not need.
    from ...report import write_report

    before = set(folder.iterdir()) if folder.is_dir() else set()
    write_report(result, folder)
    written = sorted(set(folder.iterdir()) - before)
    unknown = [path for path in written if path.name not in REPORT_FILES]
    if unknown:  # clear_folder would not remove it again: REPORT_FILES is behind report.py
        for path in unknown:
            path.unlink()
        raise RuntimeError(f"the report wrote {unknown[0].name}, which is not in REPORT_FILES")
    return written


# --- many trials ------------------------------------------------------------------------------


def _require(module: str) -> None:
    try:
        __import__(module)
    except ImportError as err:
        raise InducedGaitError(
            f"inducedgait batch needs {module}: pip install 'inducedgait[batch]'"
        ) from err


class _Summary:
    """The rows finished so far, written to ``summary.csv`` at most every few seconds."""

    def __init__(self, path: Path, trials: Sequence[Path], validate: bool) -> None:
        self.path = path
        self.rows: list[dict | None] = [None] * len(trials)
        self.columns = [*SUMMARY_COLUMNS, *(VALIDATION_FIGURES if validate else ())]
        self.written = -math.inf

    def add(self, index: int, row: dict) -> None:
        self.rows[index] = row
        if time.monotonic() - self.written >= _SUMMARY_INTERVAL:
            self.write()

    def frame(self) -> pd.DataFrame:
        rows = [row for row in self.rows if row is not None]
        return pd.DataFrame(rows, columns=self.columns)

    def write(self) -> None:
        write_csv_atomic(self.frame(), self.path)
        self.written = time.monotonic()


Job = tuple[int, Path, str, TrialSettings]


def _run_here(jobs: list[Job], out: Path, finish) -> None:
    # The trials in a child process (apart.py): a crash is that trial's failed row.
    with Worker(run_trial) as worker:
        for index, trial, key, settings in jobs:
            outcome = worker.run(trial, settings, out, key)
            if isinstance(outcome, Died):
                clear_folder(out / key)
                message = f"the trial could not finish: {outcome.reason}"
                digest = trial_hash(trial, settings)
                outcome = [], _failed_row(trial, key, settings, message, digest)
            _, row = outcome
            finish(index, row)


@contextlib.contextmanager
def _workers_ignore_ctrl_c() -> Iterator[None]:
    """Start worker processes with SIGINT ignored (they keep it), then restore this process's.

    Ctrl-C reaches every process of the terminal's group: the workers would each die with a
    traceback. Ignoring it there leaves the interruption to this process, which stops them.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _run_on_dask(
    jobs: list[Job],
    out: Path,
    finish,
    *,
    workers: int,
    scheduler: str | None,
) -> None:
    import logging

    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    try:
        if scheduler is None:
            with _workers_ignore_ctrl_c():
                cluster = LocalCluster(
                    n_workers=workers,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=":0",  # any free port: 8787 may be taken
                    # Worker trouble becomes a failed row; its log lines would bury the bar.
                    silence_logs=logging.CRITICAL,
                )
            client = Client(cluster)
        else:
            client = Client(scheduler)
    except (OSError, TimeoutError) as err:
        if cluster is not None:
            cluster.close()
        where = "start a local cluster" if scheduler is None else f"reach the scheduler {scheduler}"
        raise InducedGaitError(f"cannot {where}: {err}") from err
    futures = {}
    try:
        for index, trial, key, settings in jobs:
            future = client.submit(run_trial, trial, settings, out, key, pure=False)
            futures[future] = (index, trial, key, settings)
        for future in as_completed(futures):
            index, trial, key, settings = futures[future]
            try:
                _, row = future.result()
            except Exception as error:
                # Not the trial's (run_trial makes those a row) but Dask's: a KilledWorker (its
                # workers died running it) or a result lost on the way. Given up, so no worker
                # runs it any more: a complete folder is its result, anything else is removed.
                digest = trial_hash(trial, settings)
                done = _reusable(out, key, digest)
                if done is None:
                    clear_folder(out / key)
                    row = _failed_row(trial, key, settings, _message(error), digest)
                else:
                    row = {**done, "reused": False}
            finish(index, row)
            future.release()
    finally:
        for future in futures:
            future.cancel()
        client.close()
        if cluster is not None:
            cluster.close()


def run_batch(
    trials: Sequence[str | os.PathLike[str]],
    out: str | os.PathLike[str],
    *,
    settings: str | os.PathLike[str] | None = None,
    validate: bool = False,
    report: bool = False,
    workers: int = 1,
    scheduler: str | None = None,
    progress: Progress | None = None,
    **options: Any,
) -> pd.DataFrame:
    """Analyse many trials, each into ``out/<stem>/``, with a summary and a combined dataset.

    Parameters
    ----------
    trials : sequence of str or path-like
        Trial files (see :func:`expand` for patterns); their stems must differ.
    out : str or path-like
        Output folder: one subfolder per trial, ``summary.csv`` and ``combined.parquet``.
    settings : str or path-like, optional
        Per-trial settings table (:func:`read_settings`); each trial's entries override the
        options below (its ``model`` replaces the default ``body_mass`` and vice versa).
    validate : bool, default False
        Also write each trial's ``validation.csv``, ``power_balance.csv`` and
        ``validation_summary.csv`` and put the whole-trial figures of the checks
        (:func:`~inducedgait.results.validation.trial_figures`) in the summary.
    report : bool, default False
        Also write each trial's ``report.html`` and its figures.
    workers : int, default 1
        1: one trial after the other in a child process of this one (where the platform forks;
        else in this process); more: a Dask ``LocalCluster`` of
        that many worker processes, one thread each.
    scheduler : str, optional
        Address of an existing Dask distributed scheduler (``tcp://host:8786``) to run on
        instead; it must see the same files.
    progress : callable, optional
        Called as ``progress(row, n_done, n_trials)`` after each trial (reused ones too) with
        its summary row.
    **options
        Every option of an analysis (:class:`~inducedgait.core.options.Options`, as
        :func:`~inducedgait.analyze` takes them), the default of every trial. ``contralateral``
        is ``"other-side"`` or ``"half-cycle"`` here (a file per trial goes in ``settings``).

    Returns
    -------
    pandas.DataFrame
        ``summary.csv``: one row per trial in the order given (:data:`SUMMARY_COLUMNS`).

    Raises
    ------
    InputError
        On bad settings (naming the table, the trial and the key) or options, colliding stems,
        ``workers`` not a positive integer, or when `out` is a file, cannot be written in or
        is in use by another command (naming the process: :func:`hold_folder`).
    InducedGaitError
        If dask's distributed is missing for more than one worker or a scheduler, or the
        cluster cannot be started or reached.
    KeyboardInterrupt
        When interrupted, after stopping the workers, removing incomplete outputs and writing
        ``summary.csv`` with the trials done so far.

    Notes
    -----
    A bad trial never stops the batch: its row says ``failed`` and why. Trials whose folder
    holds up-to-date outputs (same hash) are not run again (``reused``). ``combined.parquet``
    is written when every trial has a row, where pyarrow is installed
    (:func:`.combined.combined_available`; without it the rest is written all the same).
    Paths are made absolute before they go to the workers (and so appear in the summary's
    ``file`` column).

    Each trial's folder and its name in the summary (``trial``) is its stem made a plain,
    unique folder name (:func:`.keys.trial_keys`: ``...csv`` goes to ``trial/``, a second
    ``Walk`` ignoring case to ``walk-2/``, ``summary.csv.csv`` to ``_summary.csv/``), checked
    to lie inside `out` and not to be a symbolic link: nothing is written or removed outside
    `out`. Files the patterns match that are the batch's own outputs in `out`
    (:func:`.keys.own_outputs`: `out` inside the trials' folder) are not trials. `out` is held
    alone while the batch runs (:func:`~inducedgait.io.folder_lock.hold_folder`).

    Examples
    --------
    >>> import tempfile
    >>> from inducedgait import example_trial
    >>> from inducedgait.cli.batch import expand
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     for i, duration in enumerate((2.0, 2.4)):
    ...         squat = example_trial(duration=duration, rate=50.0)
    ...         squat.to_csv(f"{folder}/squat{i}.csv", index=False)
    ...     trials = expand([f"{folder}/squat*.csv"])
    ...     first = run_batch(trials, f"{folder}/out", body_mass=70.0)
    ...     again = run_batch(trials, f"{folder}/out", body_mass=70.0)
    >>> first.status.tolist(), again.reused.tolist()
    (['ok', 'ok'], [True, True])
    """
    paths = [Path(trial) for trial in trials]
    if not paths:
        raise InputError("no trials to analyse")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InputError(f"workers must be a positive whole number, got {workers!r}")
    if scheduler is not None and workers != 1:
        raise InputError("give workers or a scheduler, not both: the cluster has its own workers")
    unknown = sorted(set(options) - set(SETTINGS_KEYS))
    if unknown:
        raise InputError(
            f"unknown option {unknown[0]!r}; the options are {', '.join(SETTINGS_KEYS)}"
        )
    defaults = TrialSettings(**options, validate=validate, report=report)
    if validate and defaults.per_unit:
        raise InputError(
            f"validate does not apply per unit: {NOT_APPLICABLE['validate', 'per_unit']}"
        )
    check_defaults(defaults)
    out = Path(os.path.realpath(out))
    ours = own_outputs(out, paths)
    paths = [path for path in paths if path not in ours]
    if not paths:
        raise InputError(
            f"no trials to analyse: the files matched ({ours[0]}, …) are this batch's own "
            f"outputs in {out}"
        )
    keys = trial_keys(paths)
    per_trial = settings_for_trials(paths, defaults, settings)
    # Absolute paths, for workers that may run elsewhere (they need the same file system).
    paths = [path.absolute() for path in paths]
    if workers > 1 or scheduler is not None:
        _require("distributed")
    with hold_folder(out) as held:
        return _run_held(
            list(zip(paths, keys, per_trial, strict=True)),
            held,
            validate=validate,
            workers=workers,
            scheduler=scheduler,
            progress=progress,
        )


def _reusable(out: Path, key: str, digest: str) -> dict | None:
    """The trial's reusable row (:func:`reusable_row`), if its folder is its own and no link."""
    folder = out / key
    if folder.is_symlink():
        return None
    row = reusable_row(folder, digest)
    if row is not None and combined_available() and not (folder / "normalised.parquet").is_file():
        return None  # made without pyarrow: its part of the combined dataset is wanted now
    return row if row is not None and row.get("trial") == key else None


def _run_held(
    trials: list[tuple[Path, str, TrialSettings]],
    out: Path,
    *,
    validate: bool,
    workers: int,
    scheduler: str | None,
    progress: Progress | None,
) -> pd.DataFrame:
    """Run the batch's trials into `out`, which this process holds (:func:`hold_folder`)."""
    clear_temporaries(out)
    summary = _Summary(out / "summary.csv", [trial for trial, _, _ in trials], validate)
    combined = CombinedDataset(out, summary.rows) if combined_available() else None
    n_done = 0

    def finish(index: int, row: dict) -> None:
        nonlocal n_done
        n_done += 1
        summary.add(index, row)
        if combined is not None:
            combined.append_ready()
        if progress is not None:
            progress(row, n_done, len(trials))

    reused, jobs = {}, []
    for index, (trial, key, trial_settings) in enumerate(trials):
        row = _reusable(out, key, trial_hash(trial, trial_settings))
        if row is None:
            jobs.append((index, trial, key, trial_settings))
        else:
            reused[index] = row
    if jobs:
        (out / "combined.parquet").unlink(missing_ok=True)
    try:
        for index, row in reused.items():
            finish(index, row)
        if workers == 1 and scheduler is None:
            _run_here(jobs, out, finish)
        else:
            _run_on_dask(jobs, out, finish, workers=workers, scheduler=scheduler)
    except BaseException:
        # The workers are gone (ours) or go on with what they run (a cluster's, whose tasks
        # cannot be stopped: they finish all-or-nothing by themselves, so leave them be).
        if scheduler is None:
            for index, _, key, _ in jobs:
                if summary.rows[index] is None:
                    clear_folder(out / key, keep_complete=True)
        if combined is not None:
            combined.abort()
        summary.write()
        clear_temporaries(out)
        raise
    if combined is not None:
        combined.close()
    summary.write()
    return summary.frame()
