"""Readers and writers: trial tables, model files and result tables, in SI units.

Each format has one module with a ``read_<format>(path) -> Trial``; :func:`read_trial` picks the
reader from the file's suffix and passes the lab options on to the C3D and TRC readers.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from ..errors import InputError
from .c3d import read_c3d
from .csv import read_csv
from .opensim import read_trc_trial
from .trial import Trial

__all__ = ["LAB_SUFFIXES", "READERS", "read_trial"]

#: File suffix -> reader; the C3D and TRC readers also take :func:`read_trial`'s lab options.
READERS: dict[str, Callable[..., Trial]] = {
    ".csv": read_csv,
    ".c3d": read_c3d,
    ".trc": read_trc_trial,
}
#: Suffixes of the lab files (markers and force plates) that the lab options apply to.
LAB_SUFFIXES = (".c3d", ".trc")


def read_trial(
    path: str | os.PathLike,
    *,
    side: str = "right",
    marker_map: str | os.PathLike | Mapping[str, Any] | None = None,
    forces: str | os.PathLike | None = None,
    max_gap: int = 10,
    contact_threshold: float = 20.0,
    progression: str | None = None,
    start: float | None = None,
    end: float | None = None,
) -> Trial:
    """Read a trial file with the reader its suffix names, with the lab options of C3D and TRC.

    Parameters
    ----------
    path : str or path
        A trial file; suffixes: ``.csv`` (DESIGN §2), ``.c3d``, ``.trc``.
    side : {"right", "left"}, default "right"
        The leg to read from a C3D or TRC file.
    marker_map : str, path-like, mapping or None
        Labels of the points in a C3D or TRC file
        (:func:`~inducedgait.io.markers.resolve_marker_map`); None: the built-in map.
    forces : str or path-like, optional
        An OpenSim ground-reaction file (.mot) for a TRC file, in its lab frame.
    max_gap : int, default 10
        Longest marker gap of a C3D or TRC file filled by cubic spline, in frames.
    contact_threshold : float, default 20.0
        A plate of a C3D or TRC file loads a foot where its vertical force exceeds this.
        Units: N.
    progression : str, optional
        The lab axis of progression of a C3D or TRC file (``"+x"``, ``"-x"``, ``"+y"``,
        ``"-y"``); detected when None.
    start, end : float, optional
        Keep only the frames of a C3D or TRC file with ``start <= time <= end``. Units: s.

    Returns
    -------
    Trial
        In SI units, the sagittal frame of DESIGN §1.

    Raises
    ------
    InputError
        If no reader handles the suffix, the reader rejects the file, or a lab option differs
        from its default for a file it does not apply to (``side`` for a ``.csv`` table,
        ``forces`` for a ``.c3d`` file), naming the file and the option.

    Notes
    -----
    A ``.csv`` table is returned whole and as written: ``contact_threshold``, ``start`` and
    ``end`` are the reader's part for lab files only, and :func:`~inducedgait.analyze` applies
    the same options to any trial.

    Examples
    --------
    >>> read_trial("walk.xyz")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: walk.xyz: no reader for '.xyz' files; known: .csv, .c3d, .trc
    >>> read_trial("walk.csv", side="left")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: walk.csv: side applies to .c3d and .trc files only
    """
    suffix = Path(path).suffix.lower()
    reader = READERS.get(suffix)
    if reader is None:
        known = ", ".join(READERS)
        raise InputError(
            f"no reader for {suffix or 'suffix-less'!r} files; known: {known}", file=str(path)
        )
    if forces is not None and suffix != ".trc":
        raise InputError("forces applies to .trc files only", file=str(path))
    lab = {"side": side, "marker_map": marker_map, "max_gap": max_gap, "progression": progression}
    if suffix not in LAB_SUFFIXES:
        defaults = {"side": "right", "marker_map": None, "max_gap": 10, "progression": None}
        for name, value in lab.items():
            if value != defaults[name]:
                raise InputError(f"{name} applies to .c3d and .trc files only", file=str(path))
        return reader(path)
    options = {**lab, "contact_threshold": contact_threshold, "start": start, "end": end}
    if forces is not None:
        options["forces"] = forces
    return reader(path, **options)
