"""Find and fill gaps in marker trajectories, or trim them off (the core never sees NaN, STYLE §2).

A marker sample is *missing* where any coordinate is not finite (ezc3d gives NaN for a sample
with an invalid residual; a TRC leaves the field empty; a CSV table a NaN) or, for lab markers,
where all three coordinates are exactly 0 (some systems write ``0, 0, 0`` for an unseen marker;
a real marker sitting exactly on the lab origin in all three coordinates is taken to be unseen
too).

One pass (:func:`fill_gaps`) looks at every gap of every marker. A run of missing samples with
valid samples on both sides is a *gap*; gaps of at most ``max_gap`` frames are filled by a cubic
spline (:class:`scipy.interpolate.CubicSpline`, not-a-knot ends) through all the valid samples
of that marker. What a spline cannot fill — a longer gap, or missing samples at the very start
or end, which it could only extrapolate — is, for the markers the trial needs, **trimmed off**:
the trial keeps the longest interval in which every needed marker is present or filled, and one
note says what was cut and why. Where the user chose the interval (``--start``/``--end``), it
is not trimmed further: one error names every marker and frame range that cannot be filled, and
the longest usable interval. Markers the trial can do without (an optional heel marker, the
other foot) keep their unfillable samples as NaN and the notes say so.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from ..core.options import DEFAULTS
from ..errors import InputError

__all__ = [
    "FilledMarkers",
    "fill_gaps",
    "find_runs",
    "frame_ranges",
    "held_in",
    "missing_samples",
]


def missing_samples(positions: np.ndarray, *, zeros: bool = True) -> np.ndarray:
    """Which samples of one marker are missing.

    Parameters
    ----------
    positions : ndarray, shape (n_frames, n_coordinates)
        The marker's trajectory. Units: any length unit.
    zeros : bool, default True
        Whether a sample with every coordinate exactly 0 is missing (lab files; not for a
        trial table, whose origin is a real place).

    Returns
    -------
    ndarray of bool, shape (n_frames,)
        True where a coordinate is NaN or infinite, or (with `zeros`) all coordinates are
        exactly 0.

    Examples
    --------
    >>> missing_samples(np.array([[1.0, 2.0, 3.0], [np.nan, 2.0, 3.0], [0.0, 0.0, 0.0]]))
    array([False,  True,  True])
    """
    positions = np.asarray(positions, dtype=np.float64)
    # Coordinate by coordinate: a reduction along the short last axis is ten times slower.
    finite = np.ones(positions.shape[:-1], dtype=bool)
    zero = finite.copy()
    for coordinate in np.moveaxis(positions, -1, 0):
        finite &= np.isfinite(coordinate)
        zero &= coordinate == 0.0
    return ~finite | zero if zeros else ~finite


def find_runs(flags: np.ndarray) -> list[tuple[int, int]]:
    """The runs of consecutive True values.

    Parameters
    ----------
    flags : ndarray of bool, shape (n_frames,)
        E.g. the result of :func:`missing_samples`.

    Returns
    -------
    list of (int, int)
        ``(first, last)`` frame index of each run, both inclusive, in order.

    Examples
    --------
    >>> find_runs(np.array([True, False, False, True, True, False]))
    [(0, 0), (3, 4)]
    """
    flags = np.asarray(flags, dtype=bool)
    edges = np.diff(np.concatenate([[False], flags, [False]]).astype(np.int8))
    starts = np.flatnonzero(edges == 1)
    stops = np.flatnonzero(edges == -1) - 1
    return [(int(a), int(b)) for a, b in zip(starts, stops, strict=True)]


def frame_ranges(runs: Sequence[tuple[int, int]], *, offset: int = 0, limit: int = 8) -> str:
    """Format runs of frames as a user reads them: ``40–45, 50, 61–70``.

    Parameters
    ----------
    runs : sequence of (int, int)
        ``(first, last)`` pairs, inclusive, as from :func:`find_runs`.
    offset : int, default 0
        Added to every frame index (the first frame of a trimmed trial in the file).
    limit : int, default 8
        Show at most this many runs, then say how many more there are.

    Returns
    -------
    str
        The frame ranges, comma-separated.

    Examples
    --------
    >>> frame_ranges([(40, 45), (50, 50)])
    '40–45, 50'
    >>> frame_ranges([(0, 1), (3, 3), (5, 9)], offset=100, limit=2)
    '100–101, 103, … (1 more)'
    """
    shown = [f"{a + offset}" if a == b else f"{a + offset}–{b + offset}" for a, b in runs[:limit]]
    more = f", … ({len(runs) - limit} more)" if len(runs) > limit else ""
    return ", ".join(shown) + more


def held_in(held: np.ndarray, time: np.ndarray, *, limit: int = 3) -> str:
    """Where a finding over a trial holds: its frames, their time spans, what leaves them out.

    Where they are not all the frames, ``--start``/``--end`` can leave them out.

    Parameters
    ----------
    held : ndarray of bool, shape (n_frames,)
        The frames where it holds.
    time : ndarray, shape (n_frames,)
        Frame times. Units: s.
    limit : int, default 3
        Show at most this many spans.

    Returns
    -------
    str
        E.g. ``"in every frame (0.000–1.990 s)"``, ``"in no frame"``.

    Examples
    --------
    >>> held_in(np.array([False, True, True, False]), np.arange(4) / 100)
    'in 2 of 4 frames (0.010–0.020 s; --start, --end leave them out)'
    """
    runs = [
        f"{time[a]:.3f} s" if a == b else f"{time[a]:.3f}–{time[b]:.3f} s"
        for a, b in find_runs(held)
    ]
    if not runs:
        return "in no frame"
    shown = ", ".join(runs[:limit]) + (f", … ({len(runs)} spans)" if len(runs) > limit else "")
    n_held = int(np.count_nonzero(held))
    if n_held == len(held):
        return f"in every frame ({shown})"
    return f"in {n_held} of {len(held)} frames ({shown}; --start, --end leave them out)"


@dataclass(frozen=True)
class FilledMarkers:
    """Marker trajectories with their short gaps filled, and the frames the trial keeps.

    Parameters
    ----------
    markers : dict of str to ndarray
        Label -> trajectory over every frame given, short gaps filled; samples that cannot be
        filled are NaN. Units: as given.
    first, stop : int
        The trial keeps frames ``first … stop - 1``, in which every needed marker is present or
        filled.
    notes : tuple of str
        What was filled, trimmed and left missing, frames numbered as the file numbers them.

    Examples
    --------
    >>> filled = FilledMarkers({"RANK": np.zeros((3, 3))}, 0, 3, ())
    >>> filled.keep
    slice(0, 3, None)
    """

    markers: dict[str, np.ndarray]
    first: int
    stop: int
    notes: tuple[str, ...]

    @property
    def keep(self) -> slice:
        """The kept frames as a slice.

        Examples
        --------
        >>> FilledMarkers({}, 2, 5, ()).keep
        slice(2, 5, None)
        """
        return slice(self.first, self.stop)


def fill_gaps(
    time: np.ndarray,
    markers: Mapping[str, np.ndarray],
    *,
    max_gap: int = DEFAULTS.max_gap,
    required: Collection[str] | None = None,
    source: str = "<markers>",
    frame_offset: int = 0,
    trim: bool = True,
    zeros: bool = True,
    min_frames: int = 4,
    what: str = "marker",
) -> FilledMarkers:
    """Fill the short gaps of marker trajectories by cubic splines; trim off what cannot be.

    Parameters
    ----------
    time : ndarray, shape (n_frames,)
        Sample times, strictly increasing. Units: s.
    markers : mapping of str to ndarray
        Marker label -> trajectory, shape (n_frames, n_coordinates), missing samples as NaN
        (or all coordinates 0, with `zeros`; :func:`missing_samples`). Not modified.
        Units: any length unit.
    max_gap : int, default 10
        Longest gap, in frames, that is filled; 0 fills nothing.
    required : collection of str, optional
        Labels the trial cannot do without (default: all); the others keep unfillable samples
        as NaN and are not trimmed for.
    source : str, default ``"<markers>"``
        The file, for messages.
    frame_offset : int, default 0
        The file's frame index of ``time[0]``, so that messages and notes number frames as the
        file does.
    trim : bool, default True
        Keep the longest interval in which every required marker is present or filled; False
        (the user chose the interval): raise instead, naming every unfillable run.
    zeros : bool, default True
        Whether all-zero samples are missing (lab files).
    min_frames : int, default 4
        Fewest frames the kept interval may have.
    what : str, default "marker"
        What the trajectories are, for messages (``"marker"``, ``"point"``).

    Returns
    -------
    FilledMarkers
        The filled trajectories (new float64 arrays over every frame), the kept frames and the
        notes: one naming each filled marker and its frames, one saying what was trimmed off
        and why, and one for each optional marker left with missing samples.

    Raises
    ------
    InputError
        If a required marker cannot be filled somewhere and `trim` is False, or the longest
        interval in which every required marker is present is shorter than `min_frames`; the
        one message names every marker and frame range that cannot be filled, and ``frame``
        the first of them.

    Notes
    -----
    The spline goes through every valid sample of the marker, so a filled gap joins its
    neighbours with continuous velocity and acceleration. Its error grows with the fourth power
    of the gap's duration; 10 frames at 100 Hz of a swinging foot stay within about a
    millimetre. Of two equally long usable intervals the earlier is kept.

    Examples
    --------
    >>> t = np.arange(8) / 100.0
    >>> x = np.column_stack([t**3, t, np.ones(8)])
    >>> x[3:5] = np.nan
    >>> filled = fill_gaps(t, {"RANK": x})
    >>> np.allclose(filled.markers["RANK"][3:5, 0], t[3:5] ** 3)
    True
    >>> filled.notes
    ('filled marker gaps of at most 10 frames by cubic spline: RANK frames 3–4',)
    >>> x[:2] = np.nan
    >>> filled = fill_gaps(t, {"RANK": x})
    >>> filled.keep, filled.notes[0][:48]
    (slice(2, 8, None), 'trimmed to frames 2–7 (0.02–0.07 s), the longest')
    """
    time = np.asarray(time, dtype=np.float64)
    n_frames = len(time)
    needed = set(markers) if required is None else set(required)
    filled: dict[str, np.ndarray] = {}
    short_runs: dict[str, list[tuple[int, int]]] = {}
    rest_runs: dict[str, list[tuple[int, int]]] = {}
    for label, positions in markers.items():
        values = np.array(positions, dtype=np.float64)
        missing = missing_samples(values, zeros=zeros)
        filled[label] = values
        runs = find_runs(missing) if missing.any() else []  # most markers miss nothing
        if runs:
            values[missing] = np.nan
        short = [(a, b) for a, b in runs if a > 0 and b < n_frames - 1 and b - a + 1 <= max_gap]
        if short:
            valid = ~missing
            spline = CubicSpline(time[valid], values[valid], axis=0)
            for a, b in short:
                values[a : b + 1] = spline(time[a : b + 1])
        short_runs[label] = short
        rest_runs[label] = [run for run in runs if run not in short]

    unusable = np.zeros(n_frames, dtype=bool)
    problems = []
    for label in markers:
        if label not in needed:
            continue
        for a, b in rest_runs[label]:
            unusable[a : b + 1] = True
        if rest_runs[label]:
            problems.append(
                f"{label} "
                + ", ".join(
                    _describe_run(a, b, n_frames, time, frame_offset) for a, b in rest_runs[label]
                )
            )
    first, stop = 0, n_frames
    notes = []
    if unusable.any():
        usable = find_runs(~unusable)
        best = max(usable, key=lambda run: run[1] - run[0], default=None)
        where = "; ".join(problems)
        if best is not None:
            span = (
                f"frames {best[0] + frame_offset}–{best[1] + frame_offset} "
                f"({time[best[0]]:.6g}–{time[best[1]]:.6g} s)"
            )
        if trim and best is not None and best[1] - best[0] + 1 >= min_frames:
            first, stop = best[0], best[1] + 1
            notes.append(
                f"trimmed to {span}, the longest interval in which every needed {what} is "
                f"present (gaps of at most {max_gap} frames filled); a spline cannot fill: "
                f"{where}; --start/--end choose another interval"
            )
        else:
            longest = (
                f"the longest interval with every needed {what} is {span}: --start "
                f"{time[best[0]]:.6g} --end {time[best[1]]:.6g}"
                if best is not None
                else f"no frame has every needed {what}"
            )
            first_bad = int(np.argmax(unusable))
            raise InputError(
                f"needed {what}s are missing where a spline cannot fill them (gaps at the "
                f"start or end, or longer than max_gap = {max_gap}): {where}; {longest}",
                file=source,
                frame=first_bad + frame_offset,
            )
    done = []
    left = []
    for label in markers:
        inside = [(a, b) for a, b in short_runs[label] if a >= first and b < stop]
        if inside:
            done.append(f"{label} frames {frame_ranges(inside, offset=frame_offset)}")
        lost = [
            (max(a, first), min(b, stop - 1))
            for a, b in rest_runs[label]
            if b >= first and a < stop and label not in needed
        ]
        if lost:
            left.append(f"{label} frames {frame_ranges(lost, offset=frame_offset)}")
    if done:
        notes.append(
            f"filled {what} gaps of at most {max_gap} frames by cubic spline: {'; '.join(done)}"
        )
    if left:
        notes.append(
            f"{what} samples left missing (gap too long, or at the start or end), not used "
            f"there: {'; '.join(left)}"
        )
    return FilledMarkers(filled, first, stop, tuple(notes))


def _describe_run(a: int, b: int, n_frames: int, time: np.ndarray, offset: int) -> str:
    """One unfillable run of a marker, as a user reads it."""
    span = (
        f"frame {a + offset} ({time[a]:.6g} s)"
        if a == b
        else f"frames {a + offset}–{b + offset} ({time[a]:.6g}–{time[b]:.6g} s)"
    )
    if a == 0 and b == n_frames - 1:
        return "no valid sample"
    if a == 0:
        return f"missing at the start, {span}"
    if b == n_frames - 1:
        return f"missing at the end, {span}"
    return f"a gap of {b - a + 1} frames, {span}"
