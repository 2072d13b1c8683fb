"""Read OpenSim files: markers (.trc), and motions and storages (.mot, .sto, e.g. plate forces).

* :func:`read_trc` reads a TRC marker file (``PathFileType 4``, tab-separated) into
  :class:`~inducedgait.io.markers.LabMarkers` in metres. Its header names ``DataRate``,
  ``NumFrames``, ``NumMarkers`` and ``Units`` (mm, cm or m); each data row is ``Frame#, Time``
  and x, y, z per marker, an empty field for a missing sample. Frame times are rebuilt as
  ``t0 + i / DataRate`` when the ``Time`` column agrees with that to a quarter frame (TRC files
  often round times to 1 ms).
* :func:`read_mot` / :func:`read_sto` read an OpenSim storage: header lines (a name, then
  ``key=value`` lines such as ``version``, ``nRows``, ``nColumns``, ``inDegrees``) up to
  ``endheader``, a row of column labels, then numbers. The result is a
  :class:`pandas.DataFrame` with the parsed header in ``frame.attrs["header"]``.
* :func:`plates_from_mot` finds the force plates of a ground-reaction .mot: each set of
  ``<prefix>ground_force_vx, _vy, _vz, _px, _py, _pz`` columns (prefix ``""``, ``1_``, ``r_``,
  ``l_``, …) is one plate, in N and m, in the lab (OpenSim ground) frame. Free torques
  (``ground_torque_*``) are not used (the trial table has no column for them).
* :func:`read_trc_trial` combines a TRC with such a .mot into a trial, through
  :func:`~inducedgait.io.markers.lab_trial`.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..core.options import DEFAULTS
from ..errors import InputError
from .files import read_text
from .markers import LabMarkers, lab_trial
from .plates import Plate
from .table import check_memory
from .trial import POINTS, Trial

__all__ = ["TRC_UNITS", "plates_from_mot", "read_mot", "read_sto", "read_trc", "read_trc_trial"]

#: TRC ``Units`` -> metres per unit.
TRC_UNITS = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}

#: A plate's column sets in a .mot: ``<head>vx`` … ``<head>pz``.
_PLATE_COLUMN = re.compile(r"^(?P<head>.*ground_force_(?:[^_]+_)?)v(?P<axis>[xyz])$")

#: TRC header keys every file needs.
_TRC_KEYS = ("DataRate", "NumFrames", "NumMarkers", "Units")


def _text(path: str | os.PathLike[str], what: str) -> str:
    """A text file's contents (UTF-8, else Latin-1); failures as InputError."""
    return read_text(path, kind=what, latin1=True)


def read_trc(path: str | os.PathLike[str]) -> LabMarkers:
    """Read the markers of an OpenSim TRC file.

    Parameters
    ----------
    path : str or path-like
        The TRC file (``PathFileType 4``; units mm, cm or m).

    Returns
    -------
    LabMarkers
        Times (units: s), labels as in the file, positions of shape
        (n_frames, n_markers, 3) in the file's axes (units: m), missing samples NaN; ``notes``
        say the units converted and whether the times were rebuilt from ``DataRate``.

    Raises
    ------
    InputError
        If the file is missing, unreadable or truncated (in its header, or inside a row with
        frames missing), its header lacks a key or has a bad value (``DataRate`` not a finite
        number > 0, ``NumFrames`` or ``NumMarkers`` not a whole number >= 0), the units are not
        mm, cm or m, line 4 names no marker, a row holds a non-number, an infinite one or
        fields after the named markers that are not whole x, y, z triplets, or the times are
        not at ``DataRate``; one line naming the file and the line.

    Notes
    -----
    The rows and line 4's names decide what is read; where the header's ``NumFrames`` or
    ``NumMarkers`` disagrees with them (real systems write ``NumMarkers`` 66 for 33 names,
    or the count of every marker seen), the notes say so. Markers the capture software did not
    identify, written after the named ones without a name, are not read (a note counts them).

    Examples
    --------
    >>> import tempfile
    >>> text = ("PathFileType\\t4\\t(X/Y/Z)\\twalk.trc\\n"
    ...         "DataRate\\tCameraRate\\tNumFrames\\tNumMarkers\\tUnits\\n"
    ...         "100\\t100\\t2\\t1\\tmm\\n"
    ...         "Frame#\\tTime\\tRANK\\n\\t\\tX1\\tY1\\tZ1\\n\\n"
    ...         "1\\t0.00\\t100\\t80\\t50\\n2\\t0.01\\t101\\t80\\t50\\n")
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = Path(folder) / "walk.trc"
    ...     _ = path.write_text(text)
    ...     markers = read_trc(path)
    >>> markers.labels, markers.positions[1, 0]
    (('RANK',), array([0.101, 0.08 , 0.05 ]))
    """
    name = str(path)
    text = _text(path, "TRC")
    lines = text.splitlines()
    if not lines or not lines[0].startswith("PathFileType"):
        raise InputError("not a TRC file: line 1 must start with PathFileType", file=name)
    if len(lines) < 5:
        raise InputError(
            f"TRC file ends after line {len(lines)}; its header has 5 lines (truncated?)",
            file=name,
        )
    keys = [key.strip() for key in lines[1].split("\t")]
    values = [value.strip() for value in lines[2].split("\t")]
    while keys and not keys[-1]:
        keys.pop()
    header = dict(zip(keys, values, strict=False))
    lacking = [key for key in _TRC_KEYS if not header.get(key)]
    if lacking:
        raise InputError(
            f"TRC header (lines 2–3) lacks {', '.join(lacking)}; it has {', '.join(keys)}",
            file=name,
        )
    rate = _header_number(header, "DataRate", name)
    n_frames = _header_count(header, "NumFrames", name)
    n_markers = _header_count(header, "NumMarkers", name)
    unit = header["Units"]
    if unit.lower() not in TRC_UNITS:
        raise InputError(f"TRC Units is {unit!r}; known: {', '.join(TRC_UNITS)}", file=name)
    fields = lines[3].split("\t")
    if len(fields) < 2 or fields[0].strip() != "Frame#" or fields[1].strip() != "Time":
        raise InputError("not a TRC file: line 4 must start with Frame#, Time", file=name)
    slots = _trc_slots(fields, name)
    body = [(i_line, line) for i_line, line in enumerate(lines[5:], start=6) if line.strip()]
    n_columns = 2 + 3 * (max(slots) + 1 if slots else 0)
    if not slots:
        most = max((_unnamed(line.split("\t"), 2) for _, line in body), default=0)
        held = f"; its rows hold up to {most} unnamed markers" if most else ""
        raise InputError(
            f"TRC line 4 names no markers (NumMarkers {n_markers}){held}: name the markers in "
            "the capture software and export the file again",
            file=name,
        )
    try:
        span = (float(body[0][1].split("\t")[1]), float(body[-1][1].split("\t")[1]), len(body))
    except (IndexError, ValueError):
        span = None
    # Each cell a Python float (24 bytes) in a list (8) until the array (8) and its copies (16).
    # (The frames to analyse are checked where they are chosen, in lab_trial.)
    check_memory(
        0,
        n_columns=len(POINTS) * 2 + 5,
        source=name,
        span=span,
        n_read=len(body),
        read_bytes_per_frame=n_columns * (24 + 8 + 8 + 16),
    )
    rows = []
    most_unnamed = 0
    for i_line, line in body:
        cells = line.split("\t")
        most_unnamed = max(most_unnamed, _unnamed(cells, n_columns, i_line=i_line, name=name))
        cells = cells[:n_columns] + [""] * (n_columns - len(cells))
        try:
            rows.append([float(cell) if cell.strip() else math.nan for cell in cells])
        except ValueError as err:
            raise InputError(f"TRC line {i_line}: not a number ({err})", file=name) from err
        if math.inf in rows[-1] or -math.inf in rows[-1]:
            raise InputError(f"TRC line {i_line}: not a finite number (inf)", file=name)
    # A last line without a line end that is shorter than the one before, or with frames
    # still to come, was cut off.
    cut = len(body) > 1 and len(body[-1][1].split("\t")) < len(body[-2][1].split("\t"))
    if (len(rows) < n_frames or cut) and not text.endswith(("\n", "\r")):
        raise InputError(
            f"TRC file ends inside line {body[-1][0]} without a line end ({len(rows)} rows, "
            f"NumFrames says {n_frames}): truncated",
            file=name,
        )
    if len(rows) < 2:
        raise InputError(f"TRC has {len(rows)} frame(s); a trial needs more", file=name)
    data = np.array(rows)
    # Frame numbers in messages are the file's Frame# where it counts them one by one.
    numbers = data[:, 0]
    counted = np.isfinite(numbers).all() and (np.diff(numbers) == 1).all() and numbers[0] >= 0
    first = int(numbers[0]) if counted and numbers[0] == int(numbers[0]) else 0
    time, time_note = _trc_time(data[:, 1], rate, name, first)
    labels = tuple(slots.values())
    positions = data[:, 2:].reshape(len(rows), -1, 3)[:, list(slots)] * TRC_UNITS[unit.lower()]
    notes = [
        f"markers in {unit} (TRC Units): converted to m"
        if unit.lower() != "m"
        else "markers in m (TRC Units)"
    ]
    if time_note:
        notes.append(time_note)
    notes += _trc_disagreements(
        n_frames, n_markers, len(rows), len(labels), max(slots) + 1, most_unnamed
    )
    return LabMarkers(
        time=time,
        labels=labels,
        positions=np.ascontiguousarray(positions),
        source=name,
        notes=tuple(notes),
        frame_offset=first,
    )


def _trc_slots(fields: list[str], name: str) -> dict[int, str]:
    """The markers that line 4 names: their column triplet (0 for the first) and label.

    A TRC names each marker above its X column, two empty fields after it (every third
    field); a file that writes the names side by side is read so too.
    """
    named = [(i, field.strip()) for i, field in enumerate(fields[2:]) if field.strip()]
    if all(i % 3 == 0 for i, _ in named):
        return {i // 3: label for i, label in named}
    if [i for i, _ in named] == list(range(len(named))):
        return {i: label for i, label in named}
    raise InputError(
        "TRC line 4: the marker names are neither one every third field (above X, Y, Z) nor "
        "side by side",
        file=name,
    )


def _unnamed(cells: list[str], n_columns: int, *, i_line: int = 0, name: str = "") -> int:
    """How many x, y, z triplets a row holds after its named markers' columns.

    Capture software (Motion Analysis' among them) writes the markers it did not identify
    there. Trailing empty fields do not count; a remainder that is not whole triplets, each
    empty or filled (a field too many or too few), is an error.
    """
    extra = len(cells)
    while extra > n_columns and not cells[extra - 1].strip():
        extra -= 1
    extra -= n_columns
    if extra <= 0:
        return 0
    triplets = [cells[i : i + 3] for i in range(n_columns, n_columns + extra, 3)]
    filled = [[bool(cell.strip()) for cell in triplet] for triplet in triplets]
    if extra % 3 or any(any(flags) and not all(flags) for flags in filled):
        raise InputError(
            f"TRC line {i_line} has {n_columns + extra} fields: the {extra} after the named "
            f"markers' {n_columns} are not whole x, y, z triplets",
            file=name,
        )
    return extra // 3


def _trc_disagreements(
    n_frames: int, n_markers: int, n_rows: int, n_named: int, n_slots: int, n_unnamed: int
) -> list[str]:
    """Notes where the TRC header's counts disagree with the rows and labels read."""
    notes = []
    if n_frames != n_rows:
        notes.append(
            f"TRC header says NumFrames {n_frames}, the file has {n_rows} data rows: the rows "
            "are read"
        )
    if n_markers != n_named:
        notes.append(
            f"TRC header says NumMarkers {n_markers}, line 4 names {n_named} markers: the named "
            "ones are read"
        )
    if n_slots > n_named:
        notes.append(
            f"{n_slots - n_named} marker column triplet(s) without a name in line 4: not read"
        )
    if n_unnamed:
        notes.append(
            f"the rows hold up to {n_unnamed} unnamed markers after the named ones (markers the "
            "capture software did not identify): not read"
        )
    return notes


def _header_number(header: dict[str, str], key: str, name: str) -> float:
    """A positive finite number from the TRC header."""
    try:
        value = float(header[key])
    except ValueError as err:
        raise InputError(f"TRC {key} is {header[key]!r}, not a number", file=name) from err
    if not (math.isfinite(value) and value > 0):
        raise InputError(f"TRC {key} is {header[key]!r}; it must be a finite number > 0", file=name)
    return value


def _header_count(header: dict[str, str], key: str, name: str) -> int:
    """A count (a whole number >= 0) from the TRC header."""
    try:
        value = float(header[key])
    except ValueError as err:
        raise InputError(f"TRC {key} is {header[key]!r}, not a number", file=name) from err
    if not (math.isfinite(value) and value >= 0 and value == int(value)):
        raise InputError(f"TRC {key} is {header[key]!r}; it must be a whole number >= 0", file=name)
    return int(value)


def _trc_time(column: np.ndarray, rate: float, name: str, first: int = 0) -> tuple[np.ndarray, str]:
    """Frame times at DataRate, and a note if the file's times were rounded (``first``: the
    file's number of the first frame, for messages)."""
    if not np.isfinite(column).all():
        i_frame = int(np.argmax(~np.isfinite(column)))
        raise InputError("TRC Time is empty or not finite", file=name, frame=first + i_frame)
    rebuilt = column[0] + np.arange(len(column)) / rate
    off = np.abs(column - rebuilt)
    if off.max() > 0.25 / rate:
        i_frame = int(np.argmax(off))
        raise InputError(
            f"TRC Time {column[i_frame]:.6g} s is not at DataRate {rate:g} Hz (expected "
            f"{rebuilt[i_frame]:.6g} s): a dropped frame?",
            file=name,
            frame=first + i_frame,
        )
    if off.max() > 1e-9:
        return rebuilt, (
            f"frame times rebuilt as t0 + i / DataRate ({rate:g} Hz); the file's Time column is "
            f"rounded (by up to {1000 * off.max():.2g} ms)"
        )
    return rebuilt, ""


def read_mot(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Read an OpenSim motion or storage file (.mot, .sto).

    Parameters
    ----------
    path : str or path-like
        The file: header lines up to ``endheader``, a row of column labels (tab-separated),
        then rows of numbers.

    Returns
    -------
    pandas.DataFrame
        One column per label, float64; ``attrs["header"]`` holds the header: ``name`` (the
        first line, if it is not ``key=value``), ``nRows`` and ``nColumns`` (int),
        ``inDegrees`` (bool) and any other ``key=value`` as text. Units: as in the file
        (OpenSim: s, m, N, N m, degrees or radians as ``inDegrees`` says).

    Raises
    ------
    InputError
        If the file is missing or unreadable, has no ``endheader`` or no labels, ``nRows`` or
        ``nColumns`` disagree with the data, ``inDegrees`` is not yes/no, a label repeats, or a
        row has the wrong number of fields or a non-number; one line naming the file.

    Examples
    --------
    >>> import tempfile
    >>> text = ("forces\\nnRows=2\\nnColumns=2\\ninDegrees=no\\nendheader\\n"
    ...         "time\\tfy\\n0\\t1\\n0.1\\t2\\n")
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = Path(folder) / "grf.mot"
    ...     _ = path.write_text(text)
    ...     frame = read_mot(path)
    >>> frame["fy"].tolist(), frame.attrs["header"]["inDegrees"]
    ([1.0, 2.0], False)
    """
    name = str(path)
    lines = _text(path, "motion").splitlines()
    try:
        end = next(i for i, line in enumerate(lines) if line.strip().lower() == "endheader")
    except StopIteration:
        raise InputError("not an OpenSim storage: no endheader line", file=name) from None
    header: dict[str, Any] = {}
    for i_line, line in enumerate(lines[:end]):
        text = line.strip()
        if "=" in text:
            key, value = (part.strip() for part in text.split("=", 1))
            header[key] = value
        elif i_line == 0 and text:
            header["name"] = text
    for key in ("nRows", "nColumns"):
        if key in header:
            try:
                header[key] = int(header[key])
            except ValueError as err:
                raise InputError(f"{key}={header[key]} is not a whole number", file=name) from err
    if "inDegrees" in header:
        flag = str(header["inDegrees"]).lower()
        if flag not in ("yes", "no"):
            raise InputError(f"inDegrees={header['inDegrees']}; expected yes or no", file=name)
        header["inDegrees"] = flag == "yes"
    body = [(i, line) for i, line in enumerate(lines[end + 1 :], start=end + 2) if line.strip()]
    if not body:
        raise InputError("no column labels after endheader", file=name)
    label_line, label_text = body[0]
    labels = [
        label.strip()
        for label in (label_text.split("\t") if "\t" in label_text else label_text.split())
    ]
    while labels and not labels[-1]:
        labels.pop()
    repeated = sorted({label for label in labels if labels.count(label) > 1})
    if repeated:
        raise InputError(f"column label(s) repeated: {', '.join(repeated)}", file=name)
    if "nColumns" in header and header["nColumns"] != len(labels):
        raise InputError(
            f"nColumns={header['nColumns']} but line {label_line} has {len(labels)} labels",
            file=name,
        )
    rows = []
    for i_line, line in body[1:]:
        cells = line.split()
        if len(cells) != len(labels):
            raise InputError(
                f"line {i_line} has {len(cells)} fields, the labels {len(labels)}", file=name
            )
        try:
            rows.append([float(cell) for cell in cells])
        except ValueError as err:
            raise InputError(f"line {i_line}: not a number ({err})", file=name) from err
    if "nRows" in header and header["nRows"] != len(rows):
        raise InputError(f"nRows={header['nRows']} but the file has {len(rows)} rows", file=name)
    frame = pd.DataFrame(np.array(rows).reshape(len(rows), len(labels)), columns=labels)
    frame.attrs["header"] = header
    return frame


def read_sto(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Read an OpenSim storage file (.sto); the same format as :func:`read_mot`.

    Parameters
    ----------
    path : str or path-like
        The file.

    Returns
    -------
    pandas.DataFrame
        As :func:`read_mot`. Units: as in the file.

    Raises
    ------
    InputError
        As :func:`read_mot`.

    Examples
    --------
    >>> read_sto("no/such/walk_ID.sto")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: no/such/walk_ID.sto: no such file
    """
    return read_mot(path)


def plates_from_mot(frame: pd.DataFrame, *, source: str = "<mot>") -> tuple[Plate, ...]:
    """The force plates of a ground-reaction table (OpenSim ``ground_force_*`` columns).

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`read_mot`: a ``time`` column and, per plate, ``<prefix>ground_force_vx,
        _vy, _vz`` (units: N) and ``_px, _py, _pz`` (units: m), in the lab frame.
    source : str, default ``"<mot>"``
        The file, for messages.

    Returns
    -------
    tuple of Plate
        One per prefix, in column order, named by it (``ground_force``, ``1_ground_force``);
        force as in the file, CoP NaN where not finite; no corners. Units: s, N, m.

    Raises
    ------
    InputError
        If there is no ``time`` column, no complete plate, or a plate lacks a column.

    Examples
    --------
    >>> table = pd.DataFrame({"time": [0.0, 0.01], "ground_force_vx": 1.0,
    ...     "ground_force_vy": 700.0, "ground_force_vz": 0.0, "ground_force_px": 0.3,
    ...     "ground_force_py": 0.0, "ground_force_pz": 0.1})
    >>> [plate.name for plate in plates_from_mot(table)]
    ['ground_force']
    """
    if "time" not in frame.columns:
        raise InputError(
            f"no time column; columns: {', '.join(map(str, frame.columns[:20]))}", file=source
        )
    heads = []
    for column in frame.columns:
        match = _PLATE_COLUMN.match(str(column))
        if match and match["head"] not in heads:
            heads.append(match["head"])
    if not heads:
        raise InputError(
            "no force plate: no <prefix>ground_force_vx, _vy, _vz, _px, _py, _pz columns",
            file=source,
        )
    time = frame["time"].to_numpy(dtype=np.float64)
    plates = []
    for head in heads:
        names = [f"{head}{kind}{axis}" for kind in "vp" for axis in "xyz"]
        lacking = [column for column in names if column not in frame.columns]
        if lacking:
            raise InputError(f"plate {head.rstrip('_')} lacks {', '.join(lacking)}", file=source)
        values = frame[names].to_numpy(dtype=np.float64)
        cop = values[:, 3:].copy()
        cop[~np.isfinite(cop).all(axis=1)] = np.nan
        force = values[:, :3]
        if not np.isfinite(force).all():
            i_row = int(np.argmax(~np.isfinite(force).all(axis=1)))
            raise InputError(
                f"plate {head.rstrip('_')}: force not finite", file=source, frame=i_row
            )
        plates.append(Plate(name=head.rstrip("_"), time=time, force=force, cop=cop))
    return tuple(plates)


def read_trc_trial(
    trc_path: str | os.PathLike[str],
    *,
    forces: str | os.PathLike[str] | None = None,
    side: str = DEFAULTS.side,
    marker_map: str | os.PathLike[str] | Mapping[str, Any] | None = None,
    joint_centres: str = DEFAULTS.joint_centres,
    max_gap: int = DEFAULTS.max_gap,
    contact_threshold: float = DEFAULTS.contact_threshold,
    progression: str | None = None,
    start: float | None = None,
    end: float | None = None,
) -> Trial:
    """Read one leg of a walking trial from a TRC file and, optionally, a GRF .mot.

    Parameters
    ----------
    trc_path : str or path-like
        The markers (:func:`read_trc`).
    forces : str or path-like, optional
        A .mot (or .sto) with OpenSim ``ground_force_*`` columns (:func:`plates_from_mot`), in
        the TRC's lab frame.
    side : {"right", "left"}, default "right"
        The leg to read.
    marker_map : str, path-like, mapping or None
        Labels of the points (:func:`~inducedgait.io.markers.resolve_marker_map`).
    joint_centres : {"lab", "markers"}, default "lab"
        The lab's joint centres where the file has them
        (:data:`~inducedgait.io.markers.JOINT_CENTRES`), or the markers alone.
    max_gap : int, default 10
        Longest marker gap filled by cubic spline, in frames.
    contact_threshold : float, default 20.0
        A plate loads a foot where its vertical force exceeds this. Units: N.
    progression : str, optional
        The lab axis of progression; detected when None.
    start, end : float, optional
        Keep only the frames with ``start <= time <= end``. Units: s.

    Returns
    -------
    Trial
        ``source`` = ``str(trc_path)``; points in the sagittal frame (units: m) and, with
        `forces`, that foot's ``grf`` (units: N), ``cop`` (units: m) and ``contact``.

    Raises
    ------
    InputError
        As :func:`read_trc`, :func:`read_mot`, :func:`plates_from_mot` and
        :func:`~inducedgait.io.markers.lab_trial`.

    Examples
    --------
    >>> read_trc_trial("no/such/walk.trc")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: no/such/walk.trc: no such file
    """
    markers = read_trc(trc_path)
    plates: tuple[Plate, ...] = ()
    plate_notes: tuple[str, ...] = ()
    if forces is not None:
        table = read_mot(forces)
        plates = plates_from_mot(table, source=str(forces))
        torques = [column for column in table.columns if "torque" in str(column)]
        rate = (len(table) - 1) / (table["time"].iloc[-1] - table["time"].iloc[0])
        plate_notes = (
            f"force plates from {Path(forces).name}: {', '.join(p.name for p in plates)} at "
            f"{rate:.4g} Hz, averaged to the frame times over one frame interval (boxcar "
            "anti-aliasing, −3 dB near 0.44 × the frame rate)"
            + ("; free torques (…torque…) not used" if torques else ""),
        )
    return lab_trial(
        markers,
        plates,
        side=side,
        marker_map=marker_map,
        joint_centres=joint_centres,
        max_gap=max_gap,
        contact_threshold=contact_threshold,
        progression=progression,
        start=start,
        end=end,
        plate_notes=plate_notes,
    )
