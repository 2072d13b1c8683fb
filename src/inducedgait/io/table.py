"""Validate a trial table (DESIGN §2) and turn it into a :class:`~inducedgait.io.trial.Trial`.

Every trial reader ends here: the CSV reader after parsing the file, and ``analyze()`` when it is
given a :class:`pandas.DataFrame`. The table holds one row per frame and these columns, in SI
units (s, m, N, N m):

==========================================  ========  ========================================
columns                                     required  what
==========================================  ========  ========================================
``time``                                    yes       s, strictly increasing, constant rate
``mtp_x … shoulder_y`` (five points, x, y)  yes       m; NaN gaps filled or trimmed off
``grf_x, grf_y``                            no        N, finite; both or neither
``cop_x, cop_y``                            no        m, NaN allowed (no contact); both or
                                                      neither; without GRF only with ``contact``
``contact``                                 no        0 or 1
``m_ankle, m_knee, m_hip``                  no        N m, finite; all three or none
==========================================  ========  ========================================

A point with a NaN in either coordinate is missing in that frame, as a lab marker would be: gaps
of at most ``max_gap`` frames are filled by cubic spline, and what cannot be filled (longer gaps,
missing rows at the start or end) is trimmed off to the longest usable interval, or, where the
interval is given (``start``, ``end``), named in one error (:func:`~inducedgait.io.gaps.fill_gaps`).
Every other problem raises :class:`~inducedgait.errors.InputError` naming the source, the column
and the frame (the 0-based row position), e.g. ``walk.csv: column grf_y, frame 212: not a finite
number (NaN)``. Columns outside the table are ignored and named in ``Trial.notes``.
"""

from __future__ import annotations

import os
from collections.abc import Iterable

import numpy as np
import pandas as pd

from ..core.options import DEFAULTS
from ..errors import InputError
from .gaps import fill_gaps
from .trial import POINTS, Trial

__all__ = [
    "ANALYSIS_BYTES_PER_FRAME",
    "MIN_FRAMES",
    "OPTIONAL_COLUMNS",
    "REQUIRED_COLUMNS",
    "available_memory",
    "check_interval",
    "check_memory",
    "interval_words",
    "trial_from_frame",
]

#: Columns every trial table has (DESIGN §2).
REQUIRED_COLUMNS: tuple[str, ...] = (
    "time",
    *(f"{point}_{axis}" for point in POINTS for axis in ("x", "y")),
)

#: Optional column groups: all columns of a group, or none of them.
_GROUPS: dict[str, tuple[str, ...]] = {
    "grf": ("grf_x", "grf_y"),
    "cop": ("cop_x", "cop_y"),
    "contact": ("contact",),
    "moments": ("m_ankle", "m_knee", "m_hip"),
}

#: Every optional column, in table order.
OPTIONAL_COLUMNS: tuple[str, ...] = tuple(name for group in _GROUPS.values() for name in group)

#: Fewest frames a trial may have (a filter and central differences need a few).
MIN_FRAMES = 4

#: A sampling interval may differ from the median one by this fraction (rounded times pass,
#: a dropped frame does not).
_RATE_TOLERANCE = 0.1

#: Plausibility limits that tell metres from millimetres or centimetres. Units: m.
_MAX_HIP_HEIGHT = 10.0
_MAX_SHANK_LENGTH = 3.0

#: Longest list of column names quoted in a message.
_MAX_LISTED = 30

#: Memory one frame of a trial takes, from reading to the written tables, without a report:
#: the slope of the peak address space (VmPeak, beyond what is mapped where the reader checks)
#: of ``inducedgait analyze`` on the synthetic walk, 15.0 kB per frame between 20,000 and
#: 40,000 frames (``python benchmarks/memory.py``; the resident set's 15.2 kB, tracemalloc's peak
#: of the Python and numpy allocations alone 12.6 kB), rounded up. Units: bytes.
ANALYSIS_BYTES_PER_FRAME = 16_000

#: What the analysis takes besides, whatever the frames: the intercept there, 95 MB (the
#: libraries imported once the trial is read, scratch space), rounded up. With both, the
#: estimate is 1.06 × the measured peak at 20,000 and at 40,000 frames. Units: bytes.
ANALYSIS_BYTES_FIXED = 100_000_000

#: Memory each trial-table column beyond the 15 of the synthetic walk adds per frame (a float
#: in the parsed table, its copy as an array and in the trial's extra columns). Units: bytes.
BYTES_PER_EXTRA_COLUMN = 24


def trial_from_frame(
    frame: pd.DataFrame,
    *,
    source: str,
    max_gap: int = DEFAULTS.max_gap,
    start: float | None = None,
    end: float | None = None,
    memory_checked: bool = False,
) -> Trial:
    """Check a trial table and convert it into a :class:`Trial`.

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per frame, with the columns of DESIGN §2 (see the module docstring). Rows are
        frames in order; the index is ignored. Not modified. Units: s, m, N, N m.
    source : str
        Where the table came from (a file name, or ``"<DataFrame>"``), for messages and
        ``Trial.source``.
    max_gap : int, default 10
        Longest NaN gap of a point filled by cubic spline, in frames.
    start, end : float, optional
        Keep only the rows with ``start <= time <= end``; point gaps inside that cannot be
        filled are then an error, not trimmed off. Units: s.
    memory_checked : bool, default False
        Whether the reader has checked, before reading, that the analysis of these rows fits
        in memory (:func:`check_memory`); otherwise it is checked here.

    Returns
    -------
    Trial
        ``points`` maps ``mtp, ankle, knee, hip, shoulder`` to float64 C-contiguous arrays of
        shape (n_frames, 2), x forward and y up, units: m; ``grf`` (units: N) and ``cop``
        (units: m, NaN without contact) have shape (n_frames, 2) or are None; ``contact`` is a
        bool array of shape (n_frames,) or None; ``moments`` maps ``ankle, knee, hip`` to
        arrays of shape (n_frames,) (units: N m, proximal on distal, + counter-clockwise) or
        is None. ``notes`` names the ignored columns, the filled gaps and what was trimmed.

    Raises
    ------
    InputError
        If a column is missing, repeated or incomplete as a group, a value is not a number or
        not finite, ``contact`` holds anything but 0 and 1, there are fewer than 4 frames, time
        does not increase at a constant rate, or the coordinates look like millimetres. The
        error's ``file`` is `source`, its ``column`` and ``frame`` (0-based row position) say
        where.

    Notes
    -----
    Signs and units follow DESIGN §1. The CoP may be NaN in any frame: whether each contact
    frame has a CoP is checked later, where the contact frames are known. Frames whose
    sampling interval differs from the median interval by more than 10 % are rejected
    (dropped frames, mixed rates): filters and derivatives assume a constant rate.

    Examples
    --------
    >>> import numpy as np
    >>> import pandas as pd
    >>> t = np.arange(5) / 100.0
    >>> table = pd.DataFrame({"time": t, "mtp_x": 0.25, "mtp_y": 0.03, "ankle_x": 0.1,
    ...                       "ankle_y": 0.08, "knee_x": 0.12, "knee_y": 0.5, "hip_x": 0.1,
    ...                       "hip_y": 0.93, "shoulder_x": 0.12, "shoulder_y": 1.5,
    ...                       "subject": "s01"})
    >>> trial = trial_from_frame(table, source="<DataFrame>")
    >>> trial.points["knee"][0]
    array([0.12, 0.5 ])
    >>> trial.grf is None, trial.notes
    (True, ('ignored column(s) not in the trial table: subject',))
    >>> trial_from_frame(table.iloc[:3], source="walk.csv")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: walk.csv: 3 frames; a trial needs at least 4
    """
    if not isinstance(frame, pd.DataFrame):
        raise InputError(f"expected a pandas DataFrame, got {type(frame).__name__}", file=source)
    names = [str(name) for name in frame.columns]
    _check_names(names, frame, source)
    present = {
        group: columns for group, columns in _GROUPS.items() if _check_group(columns, names, source)
    }
    if "cop" in present and "grf" not in present and "contact" not in present:
        raise InputError(
            "cop_x, cop_y without grf_x, grf_y need a contact column "
            "(stance is otherwise found from grf_y)",
            file=source,
            column="cop_x",
        )
    used = [*REQUIRED_COLUMNS, *(name for columns in present.values() for name in columns)]
    by_name = dict(zip(names, frame.columns, strict=True))
    plain = _plain_numbers(frame, names)
    values = {
        name: plain[name] if plain else _numeric(frame[by_name[name]], name, source)
        for name in used
    }

    n_frames = len(frame)
    if n_frames < MIN_FRAMES:
        raise InputError(f"{n_frames} frames; a trial needs at least {MIN_FRAMES}", file=source)
    points = REQUIRED_COLUMNS[1:]
    for name in used:
        if name == "contact":
            continue
        _check_finite(
            values[name], name, source, allow_nan=name in _GROUPS["cop"] or name in points
        )
    if "contact" in present:
        _check_contact(values["contact"], source)
    _check_time(values["time"], source)

    ignored = [name for name in names if name not in used]
    notes = [f"ignored column(s) not in the trial table: {_listing(ignored)}"] if ignored else []
    # Numeric extra columns stay available, e.g. as muscle forces (checked where they are used).
    extra = {
        name: plain[name] if plain else frame[by_name[name]].to_numpy(dtype=np.float64, copy=True)
        for name in ignored
        if plain
        or (
            pd.api.types.is_numeric_dtype(frame[by_name[name]].dtype)
            and not pd.api.types.is_bool_dtype(frame[by_name[name]].dtype)
        )
    }
    rows, first = _rows(values["time"], start, end, source)
    if not memory_checked:
        check_memory(
            rows.stop - rows.start,
            n_columns=len(names),
            source=source,
            span=(float(values["time"][0]), float(values["time"][-1]), n_frames),
        )
    if rows.start != 0 or rows.stop != n_frames:
        notes.append(
            f"rows {rows.start}–{rows.stop - 1} ({values['time'][rows.start]:.6g}–"
            f"{values['time'][rows.stop - 1]:.6g} s) kept, as --start/--end ask"
        )
    values = {name: column[rows] for name, column in values.items()}
    extra = {name: column[rows] for name, column in extra.items()}
    gaps = fill_gaps(
        values["time"],
        {point: _pair(values, point) for point in POINTS},
        max_gap=max_gap,
        source=source,
        frame_offset=first,
        trim=start is None and end is None,
        zeros=False,
        min_frames=MIN_FRAMES,
        what="point",
    )
    for point in POINTS:
        values[f"{point}_x"] = gaps.markers[point][:, 0]
        values[f"{point}_y"] = gaps.markers[point][:, 1]
    values = {name: column[gaps.keep] for name, column in values.items()}
    extra = {name: column[gaps.keep] for name, column in extra.items()}
    _check_metres(values, source)
    return Trial(
        time=values["time"],
        points={point: gaps.markers[point][gaps.keep] for point in POINTS},
        grf=_pair(values, "grf") if "grf" in present else None,
        cop=_pair(values, "cop") if "cop" in present else None,
        contact=values["contact"].astype(bool) if "contact" in present else None,
        moments=(
            {name[2:]: values[name] for name in _GROUPS["moments"]}
            if "moments" in present
            else None
        ),
        source=source,
        notes=(*notes, *gaps.notes),
        extra=extra,
        first_frame=first + gaps.keep.start,
    )


def available_memory() -> tuple[float, str]:
    """The memory this process may still take, and what limits it.

    The least of the address space left under the process' limit (``ulimit -v``,
    ``RLIMIT_AS``: the limit less what the process maps now) and the machine's available
    memory (``MemAvailable`` of /proc/meminfo, else the free pages of ``os.sysconf``).

    Returns
    -------
    bytes : float
        What may be taken; inf where neither limit is known. Units: bytes.
    why : str
        What sets it, for messages: ``"the address-space limit (ulimit -v) of 2,048 MB"``.

    Examples
    --------
    >>> free, why = available_memory()
    >>> free > 0
    True
    """
    found = [(float("inf"), "")]
    try:
        import resource

        soft = resource.getrlimit(resource.RLIMIT_AS)[0]
        unlimited = soft == resource.RLIM_INFINITY
    except (ImportError, OSError, ValueError):  # no resource module (Windows)
        soft, unlimited = 0, True
    if not unlimited:
        found.append(
            (soft - _mapped(), f"the address-space limit (ulimit -v) of {soft / 1e6:,.0f} MB")
        )
    physical = _meminfo_available()
    if physical is None:
        try:
            physical = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
        except (AttributeError, ValueError, OSError):
            physical = None
    if physical is not None:
        found.append((float(physical), "the machine's available memory"))
    return min(found)


def check_memory(
    n_frames: int,
    *,
    n_columns: int,
    source: str,
    span: tuple[float, float, int] | None = None,
    n_read: int = 0,
    read_bytes_per_frame: float = 0.0,
) -> None:
    """Refuse a trial whose analysis would need more memory than the process may take.

    Parameters
    ----------
    n_frames : int
        Frames to analyse. Units: 1 (a count).
    n_columns : int
        Columns of the trial table (extra ones cost :data:`BYTES_PER_EXTRA_COLUMN` a frame).
    source : str
        The file, for the message.
    span : tuple (float, float, int), optional
        The first and last time of the file and its frame count, for the ``--start/--end``
        advice. Units: s, s, 1.
    n_read : int, default 0
        Frames a reader holds before the frames to analyse are chosen (all the file's, where
        ``--start``/``--end`` keep fewer). Units: 1 (a count).
    read_bytes_per_frame : float, default 0
        Memory the reader takes per frame read, beyond the analysis' (a CSV's parsed table,
        a TRC's rows as Python floats). Units: bytes.

    Raises
    ------
    InputError
        With the memory needed, what may be taken and why, and how many frames fit: the
        trial is then analysed in parts (``--start``/``--end``).

    Notes
    -----
    The need is :data:`ANALYSIS_BYTES_FIXED` plus per frame :data:`ANALYSIS_BYTES_PER_FRAME`,
    measured on the synthetic walk; a ``--report`` takes more (its figures) and is caught
    where it fails.

    Examples
    --------
    >>> check_memory(1000, n_columns=15, source="walk.csv")
    >>> check_memory(10**12, n_columns=15, source="walk.csv")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: walk.csv: 1,000,000,000,000 frames need about ...
    """
    per_frame = ANALYSIS_BYTES_PER_FRAME + max(n_columns - 15, 0) * BYTES_PER_EXTRA_COLUMN
    reading = n_read * read_bytes_per_frame
    need = ANALYSIS_BYTES_FIXED + reading + n_frames * per_frame
    free, why = available_memory()
    if need <= free:
        return
    fits = max(int((free - ANALYSIS_BYTES_FIXED - reading) // per_frame), 0)
    if fits < MIN_FRAMES:  # the reading alone is too much: --start/--end would not help
        advice = "split the file into shorter ones"
    elif span is not None:
        first, last, n_file = span
        part = (fits - 1) * (last - first) / max(n_file - 1, 1)
        advice = (
            f"split it with --start/--end into parts of at most {fits:,} frames ({part:.6g} s), "
            f"e.g. --start {first:.6g} --end {first + part:.6g}; the file runs "
            f"{first:.6g}–{last:.6g} s"
        )
    else:
        advice = f"split it with --start/--end into parts of at most {fits:,} frames"
    frames = (
        f"{n_frames:,} of the {n_read:,} frames"
        if n_read > n_frames > 0
        else f"{max(n_frames, n_read):,} frames"
    )
    read = "read and " if n_read else ""
    raise InputError(
        f"{frames} need about {need / 1e6:,.0f} MB to {read}analyse, "
        f"more than the {max(free, 0) / 1e6:,.0f} MB this process may still take ({why}); "
        f"{advice}",
        file=source,
    )


def _mapped() -> float:
    """The address space this process maps now (Linux /proc; 0 where unknown). Units: bytes."""
    try:
        with open("/proc/self/statm", encoding="ascii") as handle:
            return int(handle.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError, AttributeError):
        return 0.0


def _meminfo_available() -> float | None:
    """The machine's ``MemAvailable`` (Linux), free and reclaimable memory. Units: bytes."""
    try:
        with open("/proc/meminfo", encoding="ascii") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024.0
    except (OSError, ValueError, IndexError):
        return None
    return None


def interval_words(start: float | None, end: float | None) -> str:
    """The interval ``--start``/``--end`` ask for, in words.

    Parameters
    ----------
    start, end : float or None
        Its first and last time; None: from the start, to the end. Units: s.

    Returns
    -------
    str
        ``from 5 s to the end``, ``from the start to 2 s`` or ``1 … 2 s``.

    Examples
    --------
    >>> interval_words(5.0, None), interval_words(None, 2.0), interval_words(1.0, 2.0)
    ('from 5 s to the end', 'from the start to 2 s', '1 … 2 s')
    """
    if end is None:
        return f"from {start:g} s to the end"
    if start is None:
        return f"from the start to {end:g} s"
    return f"{start:g} … {end:g} s"


def check_interval(start: float | None, end: float | None, time: np.ndarray, source: str) -> None:
    """Refuse ``--start`` after ``--end``, naming both and the trial's span.

    Parameters
    ----------
    start, end : float or None
        The interval asked for. Units: s.
    time : ndarray, shape (n_frames,)
        The trial's frame times. Units: s.
    source : str
        The file, for the message.

    Raises
    ------
    InputError
        If both are given and ``start > end``.

    Examples
    --------
    >>> check_interval(1.5, 0.5, np.array([0.0, 4.0]), "walk.csv")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: walk.csv: --start 1.5 s is after --end 0.5 s: ...
    """
    if start is not None and end is not None and start > end:
        raise InputError(
            f"--start {start:g} s is after --end {end:g} s: the interval would hold no frame "
            f"(the trial runs {time[0]:g} … {time[-1]:g} s)",
            file=source,
        )


def _rows(
    time: np.ndarray, start: float | None, end: float | None, source: str
) -> tuple[slice, int]:
    """The rows with ``start <= time <= end`` (all without either), and the first one."""
    if start is None and end is None:
        return slice(0, time.size), 0
    check_interval(start, end, time, source)
    low = -np.inf if start is None else float(start)
    high = np.inf if end is None else float(end)
    # Half a microsecond of slack: times printed with 6 decimals still select their frame.
    keep = np.flatnonzero((time >= low - 5e-7) & (time <= high + 5e-7))
    if keep.size < MIN_FRAMES:
        raise InputError(
            f"the interval {interval_words(start, end)} holds {keep.size} frames; the trial runs "
            f"{time[0]:g} … {time[-1]:g} s and an analysis needs at least {MIN_FRAMES}",
            file=source,
        )
    return slice(int(keep[0]), int(keep[-1]) + 1), int(keep[0])


def _check_names(names: list[str], frame: pd.DataFrame, source: str) -> None:
    """Raise on a repeated column name or a missing required column."""
    seen: set[str] = set()
    for name in names:
        if name in seen:
            raise InputError(
                f"column name appears {names.count(name)} times", file=source, column=name
            )
        seen.add(name)
    missing = [name for name in REQUIRED_COLUMNS if name not in seen]
    if not missing:
        return
    hints = []
    for name in missing:
        similar = [other for other in names if other.strip().lower() == name and other != name]
        if similar:
            hints.append(f"{_listing(similar)} is not {name}: names are exact, lower case")
    if frame.index.name in missing:
        hints.append(f"{frame.index.name} is the DataFrame's index: use frame.reset_index()")
    if len(names) == 1 and any(separator in names[0] for separator in ";\t|"):
        hints.append("one column only: are the fields separated by something other than commas?")
    has = f"the table has {_listing(names)}" if names else "the table has no columns"
    raise InputError(
        f"missing required column(s) {', '.join(missing)}; {has}"
        + "".join(f"; {hint}" for hint in hints),
        file=source,
        column=missing[0],
    )


def _check_group(columns: tuple[str, ...], names: list[str], source: str) -> bool:
    """Whether an optional column group is present; raise if it is present only in part."""
    found = [name for name in columns if name in names]
    if found and len(found) < len(columns):
        lacking = [name for name in columns if name not in found]
        raise InputError(
            f"{', '.join(found)} without {', '.join(lacking)}: "
            f"give all of {', '.join(columns)} or none",
            file=source,
            column=lacking[0],
        )
    return bool(found)


def _plain_numbers(frame: pd.DataFrame, names: list[str]) -> dict[str, np.ndarray] | None:
    """Every column as a new float64 array, if all hold numpy integers or floats; else None.

    One conversion of the whole table (a tenth of the time of one per column); the columns are
    the contiguous rows of its transposed copy.
    """
    if not all(isinstance(dtype, np.dtype) and dtype.kind in "iuf" for dtype in frame.dtypes):
        return None
    block = np.ascontiguousarray(frame.to_numpy(dtype=np.float64, copy=True).T)
    return dict(zip(names, block, strict=True))


def _numeric(series: pd.Series, name: str, source: str) -> np.ndarray:
    """A column as a new float64 array; raise on the first cell that is not a real number."""
    dtype = series.dtype
    if pd.api.types.is_bool_dtype(dtype) and name != "contact":
        raise InputError(
            f"not a number ({_cell(series.iloc[0])})", file=source, column=name, frame=0
        )
    if pd.api.types.is_numeric_dtype(dtype) and not pd.api.types.is_complex_dtype(dtype):
        return series.to_numpy(dtype=np.float64, na_value=np.nan, copy=True)
    if not (pd.api.types.is_object_dtype(dtype) or pd.api.types.is_string_dtype(dtype)):
        raise InputError(f"not a number column (dtype {dtype})", file=source, column=name)
    converted = pd.to_numeric(series, errors="coerce")
    bad = np.flatnonzero((converted.isna() & series.notna()).to_numpy())
    if bad.size:
        raise InputError(
            f"not a number ({_cell(series.iloc[bad[0]])})",
            file=source,
            column=name,
            frame=int(bad[0]),
        )
    if pd.api.types.is_complex_dtype(converted.dtype):
        raise InputError("not a real number", file=source, column=name)
    return converted.to_numpy(dtype=np.float64, na_value=np.nan, copy=True)


def _check_finite(values: np.ndarray, name: str, source: str, *, allow_nan: bool) -> None:
    """Raise at the first NaN (unless allowed) or infinite value of a column."""
    bad = np.isinf(values) if allow_nan else ~np.isfinite(values)
    if not bad.any():
        return
    i_frame = int(np.argmax(bad))
    value = values[i_frame]
    what = "NaN" if np.isnan(value) else "inf" if value > 0 else "-inf"
    count = f"; {int(bad.sum())} of {values.size} frames" if bad.sum() > 1 else ""
    hint = (
        "; use NaN where the CoP is undefined"
        if name in _GROUPS["cop"]
        else "; use NaN where the point is missing"
        if allow_nan
        else ""
    )
    raise InputError(
        f"not a finite number ({what}{count}){hint}", file=source, column=name, frame=i_frame
    )


def _check_contact(values: np.ndarray, source: str) -> None:
    """Raise at the first contact value other than 0 and 1."""
    bad = ~np.isin(values, (0.0, 1.0))
    if bad.any():
        i_frame = int(np.argmax(bad))
        raise InputError(
            f"must be 0 or 1, got {_number(values[i_frame])}",
            file=source,
            column="contact",
            frame=i_frame,
        )


def _check_time(time: np.ndarray, source: str) -> None:
    """Raise where time does not increase, or where the sampling interval changes."""
    step = np.diff(time)
    bad = step <= 0
    if bad.any():
        i_frame = int(np.argmax(bad)) + 1
        now, before = _number(time[i_frame]), _number(time[i_frame - 1])
        problem = f"repeats {now} s" if step[i_frame - 1] == 0 else f"{now} s after {before} s"
        raise InputError(
            f"time must increase strictly: {problem}", file=source, column="time", frame=i_frame
        )
    # Every step lies within the tolerance of the median (itself between the shortest and the
    # longest step) where the longest lies within it of the shortest: no median needed then.
    if step.max() - step.min() <= _RATE_TOLERANCE * step.min():
        return
    median = float(np.median(step))
    uneven = np.abs(step - median) > _RATE_TOLERANCE * median
    if uneven.any():
        i_frame = int(np.argmax(uneven)) + 1
        raise InputError(
            f"sampling interval {step[i_frame - 1]:.6g} s differs from the median "
            f"{median:.6g} s by more than {100 * _RATE_TOLERANCE:g} % (a dropped frame?); "
            "the table must have a constant frame rate",
            file=source,
            column="time",
            frame=i_frame,
        )


def _check_metres(values: dict[str, np.ndarray], source: str) -> None:
    """Raise if the coordinates look like millimetres or centimetres rather than metres."""
    expected = "the trial table must be in metres (millimetres or centimetres?)"
    # A median is at most the largest value: computed only where that is implausible.
    if values["hip_y"].max() > _MAX_HIP_HEIGHT:
        hip_height = float(np.median(values["hip_y"]))
        if hip_height > _MAX_HIP_HEIGHT:
            raise InputError(
                f"median hip height is {hip_height:.6g}, expected about 1 m; {expected}",
                file=source,
                column="hip_y",
            )
    along, up = values["knee_x"] - values["ankle_x"], values["knee_y"] - values["ankle_y"]
    # |x| + |y| is at least the length: below the limit everywhere, no hypot (costly) needed.
    if (np.abs(along) + np.abs(up)).max() < _MAX_SHANK_LENGTH:
        return
    shank_length = float(np.median(np.hypot(along, up)))
    if shank_length > _MAX_SHANK_LENGTH:
        raise InputError(
            f"median shank length (knee to ankle) is {shank_length:.6g}, expected about "
            f"0.4 m; {expected}",
            file=source,
        )


def _pair(values: dict[str, np.ndarray], prefix: str) -> np.ndarray:
    """Stack ``<prefix>_x`` and ``<prefix>_y`` into a C-contiguous (n_frames, 2) array."""
    return np.ascontiguousarray(np.column_stack([values[f"{prefix}_x"], values[f"{prefix}_y"]]))


def _number(value: float) -> str:
    """A number as a user reads it: 2 rather than 2.0, NaN rather than nan."""
    if np.isnan(value):
        return "NaN"
    return f"{value:.10g}"


def _cell(value: object) -> str:
    """A table cell as a user reads it: ``'abc'`` for text, ``True`` for a boolean."""
    if isinstance(value, bool | np.bool_):
        return str(bool(value))
    return repr(value) if isinstance(value, str) else str(value)


def _listing(names: Iterable[str]) -> str:
    """Column names for a message: comma-separated, odd ones quoted, long lists cut."""
    names = list(names)
    shown = [
        name
        if name and name.isprintable() and name == name.strip() and "," not in name
        else repr(name)
        for name in names[:_MAX_LISTED]
    ]
    more = f", … ({len(names) - _MAX_LISTED} more)" if len(names) > _MAX_LISTED else ""
    return ", ".join(shown) + more
