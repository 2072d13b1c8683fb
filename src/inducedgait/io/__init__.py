"""Readers and writers: trial tables, model files and result tables, in SI units.

Each format has one module with a ``read_<format>(path) -> Trial``; :func:`read_trial` picks the
reader from the file's suffix.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

from ..errors import InputError
from .c3d import read_c3d
from .csv import read_csv
from .opensim import read_trc_trial
from .trial import Trial

__all__ = ["READERS", "read_trial"]

#: File suffix -> reader.
READERS: dict[str, Callable[[str | os.PathLike], Trial]] = {
    ".csv": read_csv,
    ".c3d": read_c3d,
    ".trc": read_trc_trial,
}


def read_trial(path: str | os.PathLike) -> Trial:
    """Read a trial file with the reader its suffix names.

    Parameters
    ----------
    path : str or path
        A trial file; suffixes: ``.csv``, ``.c3d``, ``.trc`` (markers only).

    Returns
    -------
    Trial
        In SI units, the sagittal frame of DESIGN §1.

    Raises
    ------
    InputError
        If no reader handles the suffix, or the reader rejects the file.

    Examples
    --------
    >>> read_trial("walk.xyz")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: walk.xyz: no reader for '.xyz' files; known: .csv, .c3d, .trc
    """
    suffix = Path(path).suffix.lower()
    reader = READERS.get(suffix)
    if reader is None:
        known = ", ".join(READERS)
        raise InputError(
            f"no reader for {suffix or 'suffix-less'!r} files; known: {known}", file=str(path)
        )
    return reader(path)
