"""Whether a trial's folder can be reused: content hashes, the hash file, clearing folders.

A trial's outputs are written to temporary files and renamed into place
(:mod:`inducedgait.io.writers`), and the file ``.inducedgait-hash`` (:data:`HASH_FILE`) is
written last (:func:`write_hash_file`), with the SHA-256 of every output, so a folder holds a
complete set with its hash file, or nothing of ours. They are not flushed to the disk one by
one (``fsync``, ~1 ms a file here, more on a network file system): a machine that crashes may
leave an empty or partial file under its final name, which the next run finds by its checksum
and redoes.

The hash (:func:`trial_hash`) is a SHA-256 of the trial file's bytes, of the bytes of the files
that the settings name (model, marker map, forces, contralateral trial, muscles), of every
setting and of the package version. A trial whose hash file matches and whose outputs are all
there, each with its recorded SHA-256, is not run again: its summary row is read back
(:func:`reusable_row`; ``reused`` is true). Failed trials are always run again. A folder that is
not complete is emptied (:func:`clear_folder`) before its trial runs and when it fails or is
interrupted.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import os
import stat
from collections.abc import Sequence
from pathlib import Path

from ...core.options import OtherLeg
from ...io.writers import remove_temporaries, write_atomic
from .settings import _PATH_KEYS, TrialSettings

__all__ = [
    "HASH_FILE",
    "OUTPUT_FILES",
    "REPORT_FILES",
    "clear_folder",
    "clear_temporaries",
    "file_hash",
    "reusable_row",
    "trial_hash",
    "write_hash_file",
]

#: The file written last in a trial's folder: its hash, outputs and summary row (JSON).
HASH_FILE = ".inducedgait-hash"
#: What :func:`~inducedgait.report.write_report` may write: the page and each figure's PNG and
#: SVG (``figure_format="both"``; a batch writes the PNG alone).
REPORT_FILES = (
    "report.html",
    *(
        f"{stem}.{kind}"
        for stem in (
            "grf_check",
            "stick",
            "power",
            "work",
            "grf",
            "support_progression",
            "muscle_hat",
        )
        for kind in ("png", "svg")
    ),
)
#: Every output a trial's folder may hold (removed again when the trial is redone).
OUTPUT_FILES = (
    "induced_accelerations.csv",
    "reactions.csv",
    "power.csv",
    "work.csv",
    "validation.csv",
    "power_balance.csv",
    "validation_summary.csv",
    "muscles.csv",
    "muscle_forces.csv",
    "muscle_potentials.csv",
    "reserve_moments.csv",
    *REPORT_FILES,
    "normalised.parquet",
)
#: Bump when the outputs change for the same inputs, so that old folders are redone.
#: 6: the report's work figure (issue 20), the muscles' tables and figures (issue 21);
#: 7: the report's figures as PNG alone by default (issue 20 item 8).
_OUTPUT_FORMAT = 7


def file_hash(path: Path | None) -> str | None:
    """The SHA-256 of a file's bytes (hexadecimal), or what kept it from being read.

    Parameters
    ----------
    path : Path, optional
        The file; ``None`` gives ``None``.

    Returns
    -------
    str or None
        64 hexadecimal digits, or ``"unreadable: <reason>"`` (a missing file hashes as that).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     _ = (Path(folder) / "a.txt").write_bytes(b"abc")
    ...     found = file_hash(Path(folder) / "a.txt")
    ...     missing = file_hash(Path(folder) / "b.txt")
    >>> found
    'ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad'
    >>> missing
    'unreadable: No such file or directory'
    """
    if path is None:
        return None
    digest = hashlib.sha256()
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):  # a pipe would block; its reader says why
            return "unreadable: not a regular file"
        with open(path, "rb") as handle:
            for block in iter(lambda: handle.read(1 << 20), b""):
                digest.update(block)
    except OSError as err:
        return f"unreadable: {err.strerror or err}"
    return digest.hexdigest()


def _version() -> str:
    try:
        return importlib.metadata.version("inducedgait")
    except importlib.metadata.PackageNotFoundError:
        return "unknown"


def trial_hash(trial: Path, settings: TrialSettings) -> str:
    """SHA-256 of the trial's and its files' contents, the settings and the package version.

    Parameters
    ----------
    trial : Path
        The trial file.
    settings : TrialSettings
        What it is analysed with.

    Returns
    -------
    str
        64 hexadecimal digits. Every option counts as its text; files by their bytes (not their
        names), a keyword of ``contralateral`` and a built-in set of ``muscles`` by their name.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     trial = Path(folder) / "walk.csv"
    ...     _ = trial.write_text("time\\n0.0\\n")
    ...     light, heavy = (trial_hash(trial, TrialSettings(body_mass=m)) for m in (60.0, 80.0))
    >>> len(light), light == heavy
    (64, False)
    """
    record: dict = settings.options.as_text() | {
        "validate": settings.validate,
        "report": settings.report,
        "format": _OUTPUT_FORMAT,
        "inducedgait": _version(),
        "trial": file_hash(trial),
    }
    for name in _PATH_KEYS:
        value = getattr(settings, name)
        if isinstance(value, OtherLeg):
            value = value.trial
        if isinstance(value, Path):  # a file (settings_for_trials made it a Path), not a keyword
            record[name] = file_hash(value)
    return hashlib.sha256(json.dumps(record, sort_keys=True).encode()).hexdigest()


def write_hash_file(folder: Path, digest: str, outputs: Sequence[Path], row: dict) -> None:
    """Write the trial's hash file, last: its hash, each output's SHA-256 and its summary row.

    Parameters
    ----------
    folder : Path
        The trial's folder, holding its outputs.
    digest : str
        The trial's :func:`trial_hash`.
    outputs : sequence of Path
        The files the trial wrote; a rerun reuses the folder only if they all still match.
    row : dict
        The trial's row of ``summary.csv`` (JSON-serialisable), read back when reused.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     output = Path(folder) / "power.csv"
    ...     _ = output.write_text("time\\n")
    ...     write_hash_file(Path(folder), "0" * 64, [output], {"status": "ok"})
    ...     record = json.loads((Path(folder) / HASH_FILE).read_text())
    >>> sorted(record), list(record["outputs"])
    (['hash', 'outputs', 'row'], ['power.csv'])
    """
    record = {
        "hash": digest,
        "outputs": {path.name: file_hash(path) for path in outputs},
        "row": row,
    }
    text = json.dumps(record, indent=1).encode()
    write_atomic(folder / HASH_FILE, lambda handle: handle.write(text), durable=False)


def reusable_row(folder: Path, digest: str) -> dict | None:
    """The summary row stored with a complete, up-to-date folder, else None.

    Parameters
    ----------
    folder : Path
        The trial's folder.
    digest : str
        The trial's :func:`trial_hash` now.

    Returns
    -------
    dict or None
        The row of its hash file, with ``reused`` true, if that file has this hash and an
        ``ok`` row and every output it lists is there with its SHA-256; else None.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     output = Path(folder) / "power.csv"
    ...     _ = output.write_text("time\\n")
    ...     write_hash_file(Path(folder), "0" * 64, [output], {"status": "ok", "reused": False})
    ...     found = reusable_row(Path(folder), "0" * 64)
    ...     _ = output.write_text("time\\n0.0\\n")  # changed since
    ...     changed = reusable_row(Path(folder), "0" * 64)
    >>> found, changed
    ({'status': 'ok', 'reused': True}, None)
    """
    try:
        record = json.loads((folder / HASH_FILE).read_text())
        if record["hash"] != digest or record["row"]["status"] != "ok":
            return None
        outputs = record["outputs"]
        if not isinstance(outputs, dict):
            return None
        if any(file_hash(folder / name) != sha for name, sha in outputs.items()):
            return None
        return {**record["row"], "reused": True}
    except (OSError, ValueError, KeyError, TypeError):
        return None


def clear_folder(folder: Path, *, keep_complete: bool = False) -> None:
    """Remove our temporary files from a trial's folder and, unless it is complete, its outputs.

    Parameters
    ----------
    folder : Path
        The trial's folder; other files in it are left alone, and it is removed if empty. A
        symbolic link is left alone, and so is what it points to.
    keep_complete : bool, default False
        Leave a folder whose hash file exists with its outputs (only the temporary files go);
        without, the hash file goes first, so the folder is never taken for complete while it
        is being emptied.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     trial = Path(folder) / "walk"
    ...     trial.mkdir()
    ...     _ = (trial / "power.csv").write_text("time\\n")
    ...     _ = (trial / ".reactions.csv.0123abcd.tmp").write_text("ti")
    ...     clear_folder(trial)
    ...     gone = not trial.exists()
    >>> gone
    True
    """
    if folder.is_symlink() or not folder.is_dir():
        return  # nothing is removed through a link, which may lead out of --out
    for name in (*OUTPUT_FILES, HASH_FILE):
        remove_temporaries(folder / name)
    if keep_complete and (folder / HASH_FILE).exists():
        return
    (folder / HASH_FILE).unlink(missing_ok=True)
    for name in OUTPUT_FILES:
        (folder / name).unlink(missing_ok=True)
    try:
        folder.rmdir()
    except OSError:
        pass


def clear_temporaries(out: Path) -> None:
    """Remove leftover temporary files of ``summary.csv`` and ``combined.parquet``.

    An interruption that falls between creating such a file and taking charge of it leaves it.

    Parameters
    ----------
    out : Path
        The batch's output folder.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     _ = (Path(folder) / ".summary.csv.0123abcd.tmp").write_text("tri")
    ...     clear_temporaries(Path(folder))
    ...     left = list(Path(folder).iterdir())
    >>> left
    []
    """
    for name in ("summary.csv", "combined.parquet"):
        remove_temporaries(out / name)
