"""The stances of a result: the runs of frames in which the analysed foot is held.

One definition for every table and figure that goes stance by stance (the paper's checks, the
work per stance and push-off, the report's counts): :func:`stance_frames`. A stance is
**complete** when its heel strike and its toe-off both lie in the record and the frames just
before and after it are analysed (``analysed``, DESIGN §2). Any other stance is partial and left
out, since its numbers would be a fragment of a stance: one that began before the record (its
heel strike, and so its first 100 ms, unknown), one that ends after it (no toe-off, no
push-off), or one cut by frames where a foot is on the ground unmeasured or both feet share a
plate. :func:`partial_stances` names them and why, for the notes.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

__all__ = ["partial_stance_notes", "partial_stances", "stance_frames"]


def _runs(result: xr.Dataset) -> tuple[list[tuple[int, int, str]], int]:
    """Every run of ground contact ``(first, last + 1, why partial or "")`` and the frame count."""
    contact = np.asarray(result["contact"].values, dtype=int)
    n_frames = contact.size
    if "analysed" in result:
        analysed = np.asarray(result["analysed"].values, dtype=bool)
    else:
        analysed = np.ones(n_frames, dtype=bool)
    edges = np.diff(np.concatenate([[0], contact, [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    runs = []
    for a, b in zip(starts, ends, strict=True):
        before, after = a == 0, b == n_frames
        if before and after:
            why = "spans the whole record (neither its heel strike nor its toe-off is in it)"
        elif before:
            why = "began before the record (its heel strike is not in it)"
        elif after:
            why = "ends after the record (its toe-off is not in it)"
        elif not analysed[a - 1 : b + 1].all():
            why = "is cut by frames that are not analysed"
        else:
            why = ""
        runs.append((int(a), int(b), why))
    return runs, n_frames


def stance_frames(result: xr.Dataset) -> list[tuple[int, int]]:
    """``(first, last + 1)`` frame of every complete stance of the analysed foot, in order.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`~inducedgait.analyze` or :func:`~inducedgait.analysis.pipeline.inverse`
        (its ``contact`` and, where present, ``analysed``).

    Returns
    -------
    list of (int, int)
        The frames ``first … last`` of each run of ground contact with a frame before and
        after it in the record, none of them (nor those two) left unanalysed.

    Examples
    --------
    >>> import xarray as xr
    >>> result = xr.Dataset({"contact": ("time", np.array([0, 1, 1, 0, 1, 1, 0], dtype=bool))})
    >>> stance_frames(result)
    [(1, 3), (4, 6)]
    >>> stance_frames(result.assign(analysed=("time", np.array([1, 1, 1, 1, 1, 1, 0]) > 0)))
    [(1, 3)]
    >>> stance_frames(result.isel(time=slice(2, None)))  # the first began before the record
    [(2, 4)]
    """
    runs, _ = _runs(result)
    return [(a, b) for a, b, why in runs if not why]


def partial_stances(result: xr.Dataset) -> list[tuple[int, int, str]]:
    """Every stance :func:`stance_frames` leaves out: ``(first, last + 1, why)``, in order.

    Parameters
    ----------
    result : xarray.Dataset
        As :func:`stance_frames`.

    Returns
    -------
    list of (int, int, str)
        Its frames and why it is partial (``"began before the record (…)"``, ``"ends after
        the record (…)"``, ``"spans the whole record (…)"``, ``"is cut by frames that are not
        analysed"``).

    Examples
    --------
    >>> import xarray as xr
    >>> result = xr.Dataset({"contact": ("time", np.array([1, 0, 1, 0, 1], dtype=bool))})
    >>> [(a, b, why.split(" (")[0]) for a, b, why in partial_stances(result)]
    [(0, 1, 'began before the record'), (4, 5, 'ends after the record')]
    """
    runs, _ = _runs(result)
    return [(a, b, why) for a, b, why in runs if why]


def partial_stance_notes(result: xr.Dataset) -> list[str]:
    """One note per partial stance: its times, why, and that it is not judged.

    Parameters
    ----------
    result : xarray.Dataset
        As :func:`stance_frames`, with its ``time`` (s).

    Returns
    -------
    list of str
        ``"stance 0.000–0.150 s began before the record (…): not judged (…)"``.

    Examples
    --------
    >>> import xarray as xr
    >>> time = np.arange(5) / 10.0
    >>> result = xr.Dataset(
    ...     {"contact": ("time", np.array([1, 1, 0, 0, 0], dtype=bool))}, coords={"time": time}
    ... )
    >>> partial_stance_notes(result)[0].split(" (")[0]
    'stance 0.000–0.100 s began before the record'
    """
    time = np.asarray(result["time"].values, dtype=float)
    return [
        f"stance {time[a]:.3f}–{time[b - 1]:.3f} s {why}: not judged (a partial stance is left "
        "out of the checks, work.csv and the counts of stances)"
        for a, b, why in partial_stances(result)
    ]
