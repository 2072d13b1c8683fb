"""A C3D file's structure checked before the C3D library sees it, and the library run apart.

The C3D library (ezc3d, C++) trusts the sizes and pointers a file states: one flipped byte in
the parameter section (a dimension count of 255 where 0 stood) makes it read far beyond the
section and crash the process that called it. Two defences, in this order:

1. :func:`check_c3d_structure` reads the header and walks the parameter section in Python
   (C3D manual, Motion Lab Systems 2008, ch. 2–3): the key byte, the parameter blocks within
   the file, every group and parameter entry (name, type, dimensions, data and description)
   inside the section and inside the space up to the next entry, every parameter in a group
   that exists, the counts the reader relies on (``POINT:USED``, ``ANALOG:USED``, labels,
   scales and offsets, the force plates' channels) consistent with the header and with each
   other, and the data section as long as the header promises. A failure is an
   :class:`~inducedgait.errors.InputError` naming the byte and the entry.
2. :func:`read_c3d_apart` runs the library in a child process (a fresh interpreter that
   imports only numpy and ezc3d; memory bounded; a time limit): whatever slips past the check
   (a signal, an abort, a hang) ends the child, never the caller, and becomes one clear error.

Both take the file as it is and never write.
"""

from __future__ import annotations

import math
import os
import pickle
import signal
import struct
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InputError
from .files import read_bytes

__all__ = ["C3DLayout", "check_c3d_structure", "read_c3d_apart"]

#: Size of a C3D block. Units: bytes.
BLOCK = 512
#: Parameter data types: code -> bytes per element (char, byte, int16, float).
_TYPES = {-1: 1, 1: 1, 2: 2, 4: 4}
#: Processor types: 84 Intel, 85 DEC (VAX floats), 86 MIPS (big-endian).
_PROCESSORS = {84: "Intel", 85: "DEC", 86: "MIPS"}
#: Most dimensions a parameter may have (C3D manual: up to 7).
_MAX_DIMENSIONS = 7
#: Longest description of an entry (its length byte is signed). Units: bytes.
_MAX_DESCRIPTION = 127
#: Analog channels each force-plate type uses (the plate types ezc3d extracts).
_PLATE_CHANNELS = {1: 6, 2: 6, 3: 8, 4: 6}
#: The child may use this much memory beyond a multiple of the file. Units: bytes.
_MEMORY_BASE = 1 << 30
#: … plus this many times the file's size.
_MEMORY_PER_BYTE = 40
#: The child's time limit: this much … Units: s.
_TIME_BASE = 60.0
#: … plus this much per MB of file. Units: s.
_TIME_PER_MB = 2.0
#: Environment variables that set the thread count of numerical libraries.
_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
#: The child's script, run by path so that it imports neither inducedgait nor pandas.
_CHILD = Path(__file__).with_name("_ezc3d_child.py")


@dataclass
class _Parameter:
    group: int
    name: str
    type: int
    dimensions: tuple[int, ...]
    data: bytes
    offset: int


@dataclass
class C3DLayout:
    """What the check read from a C3D file: header counts and the parameters by group.

    Parameters
    ----------
    n_points, n_analog, first_frame, last_frame, data_start, samples_per_frame : int
        The header's words 2–5, 9 and 10 (analog measurements per frame are all channels'
        samples).
    scale, rate : float
        The header's point scale (negative: float data) and frame rate. Units: 1, Hz.
    processor : str
        ``"Intel"``, ``"DEC"`` or ``"MIPS"``.
    groups : dict of str to int
        Group name -> id.
    parameters : dict of (str, str) to tuple
        ``(group, name)`` -> ``(type, dimensions, values)``; values are the decoded numbers, or
        the text for a character parameter.

    Examples
    --------
    >>> layout = C3DLayout(1, 0, 1, 10, 3, 0, -1.0, 100.0, "Intel")
    >>> layout.n_frames
    10
    """

    n_points: int
    n_analog: int
    first_frame: int
    last_frame: int
    data_start: int
    samples_per_frame: int
    scale: float
    rate: float
    processor: str
    groups: dict[str, int] = field(default_factory=dict)
    parameters: dict[tuple[str, str], tuple[int, tuple[int, ...], Any]] = field(
        default_factory=dict
    )

    @property
    def n_frames(self) -> int:
        """Frames the header promises.

        Examples
        --------
        >>> C3DLayout(1, 0, 5, 4, 3, 0, -1.0, 100.0, "Intel").n_frames
        0
        """
        return max(0, self.last_frame - self.first_frame + 1)

    def value(self, group: str, name: str) -> Any:
        """A parameter's decoded values, or None where the file lacks it.

        Parameters
        ----------
        group, name : str
            The parameter, e.g. ``"POINT", "USED"``.

        Returns
        -------
        list of float, str or None

        Examples
        --------
        >>> C3DLayout(1, 0, 1, 10, 3, 0, -1.0, 100.0, "Intel").value("POINT", "USED") is None
        True
        """
        entry = self.parameters.get((group, name))
        return None if entry is None else entry[2]


def _bad(message: str, name: str) -> InputError:
    return InputError(f"not a readable C3D file ({message})", file=name)


def _float(raw: bytes, processor: str) -> float:
    """One 4-byte float in the processor's format (DEC: VAX F, 4 × the IEEE value)."""
    if processor == "MIPS":
        return struct.unpack(">f", raw)[0]
    if processor == "DEC":
        swapped = raw[2:4] + raw[0:2]
        return struct.unpack("<f", swapped)[0] / 4.0 if any(raw) else 0.0
    return struct.unpack("<f", raw)[0]


def _decode(kind: int, dimensions: tuple[int, ...], data: bytes, processor: str) -> Any:
    """A parameter's data as numbers (or text for characters), first dimension fastest."""
    if kind == -1:
        return data.decode("latin-1")
    if kind == 1:
        return [float(b if b < 128 else b - 256) for b in data]
    if kind == 2:
        order = ">" if processor == "MIPS" else "<"
        return [float(v) for v in struct.unpack(f"{order}{len(data) // 2}h", data)]
    return [_float(data[i : i + 4], processor) for i in range(0, len(data), 4)]


def check_c3d_structure(path: str | os.PathLike[str]) -> C3DLayout:
    """Check a C3D file's header, parameter section and data size, in pure Python.

    Parameters
    ----------
    path : str or path-like
        The C3D file (a regular file).

    Returns
    -------
    C3DLayout
        The header's counts and the parameters, as read.

    Raises
    ------
    InputError
        If the file is missing, not a regular file, shorter than its header promises
        (``truncated C3D file: …``) or inconsistent (``not a readable C3D file (byte …: …)``):
        the message names the byte offset, the group and parameter and what is wrong.

    Notes
    -----
    The checks are what the C3D library relies on without checking: each entry's name length,
    type, dimension count, data and description lie inside the parameter section and before
    the next entry; each parameter belongs to a group; ``POINT:USED`` and ``ANALOG:USED`` agree
    with the header; ``POINT:LABELS`` name every point; ``ANALOG:SCALE``, ``OFFSET`` and
    ``LABELS`` cover every channel; each used force plate has its ``TYPE``, ``CORNERS``,
    ``ORIGIN`` and ``CHANNEL`` entries with channels among the analog ones; the data section
    lies after the parameters and within the file.

    Examples
    --------
    >>> check_c3d_structure("no/such/walk.c3d")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: no/such/walk.c3d: no such file
    """
    name = str(path)
    data = read_bytes(path, kind="C3D")
    if len(data) < 2 or data[1] != 0x50:
        found = f"is {data[1]}" if len(data) >= 2 else "is missing"
        raise _bad(f"byte 1 {found}, not the C3D key 80", name)
    if len(data) < BLOCK:
        raise InputError(f"truncated C3D file: {len(data)} bytes, less than its header", file=name)
    first_block = data[0]
    if first_block < 2:
        raise _bad(f"byte 0 puts the parameters in block {first_block}; they follow block 1", name)
    start = (first_block - 1) * BLOCK
    if start + 4 > len(data):
        raise _bad(
            f"byte 0 puts the parameters at byte {start}, beyond the file's {len(data)} bytes",
            name,
        )
    n_blocks, processor_code = data[start + 2], data[start + 3]
    if processor_code not in _PROCESSORS:
        raise _bad(
            f"byte {start + 3}: processor type {processor_code}; known: 84 Intel, 85 DEC, 86 MIPS",
            name,
        )
    processor = _PROCESSORS[processor_code]
    if n_blocks == 0:
        raise _bad(f"byte {start + 2}: the parameter section has 0 blocks", name)
    end = start + n_blocks * BLOCK
    if end > len(data):
        raise InputError(
            f"truncated C3D file: its {n_blocks} parameter blocks end at byte {end}, the file has "
            f"{len(data)} bytes",
            file=name,
        )
    order = ">" if processor == "MIPS" else "<"
    words = struct.unpack_from(f"{order}5H", data, 2)
    n_points, n_analog, first_frame, last_frame, _ = words
    data_start, samples_per_frame = struct.unpack_from(f"{order}2H", data, 16)
    scale = _float(data[12:16], processor)
    rate = _float(data[20:24], processor)
    layout = C3DLayout(
        n_points,
        n_analog,
        first_frame,
        last_frame,
        data_start,
        samples_per_frame,
        scale,
        rate,
        processor,
    )
    parameters = _walk(data, start, end, order, processor, name)
    groups = {entry.name: entry.group for entry in parameters if entry.type == 0}
    names = {entry.group: entry.name for entry in parameters if entry.type == 0}
    layout.groups = groups
    for entry in parameters:
        if entry.type == 0:
            continue
        if entry.group not in names:
            raise _bad(
                f"byte {entry.offset}: parameter {entry.name} belongs to group {entry.group}, "
                "which the file does not have",
                name,
            )
        layout.parameters[(names[entry.group], entry.name)] = (
            entry.type,
            entry.dimensions,
            _decode(entry.type, entry.dimensions, entry.data, processor),
        )
    _check_counts(layout, name)
    _check_data(layout, data, end, name)
    return layout


def _walk(
    data: bytes, start: int, end: int, order: str, processor: str, name: str
) -> list[_Parameter]:
    """Every group (type 0) and parameter entry of the parameter section, checked."""
    entries = []
    position = start + 4
    while position + 2 <= end:
        length = abs(struct.unpack_from("b", data, position)[0])
        group = struct.unpack_from("b", data, position + 1)[0]
        if length == 0:
            break
        here = f"byte {position}"
        after_name = position + 2 + length
        if after_name + 2 > end:
            raise _bad(f"{here}: an entry's name runs past the parameter section", name)
        label = data[position + 2 : after_name]
        if not all(32 < b < 127 for b in label):
            raise _bad(f"{here}: an entry's name {label!r} is not printable text", name)
        text = label.decode("ascii")
        (step,) = struct.unpack_from(f"{order}h", data, after_name)
        following = after_name + step if step else end
        if step and (step < 2 or following > end):
            raise _bad(
                f"{here}: {text} points to the next entry at byte {following}, outside the "
                f"parameter section ({position + 4}–{end})",
                name,
            )
        cursor = after_name + 2
        if group < 0:
            kind, dimensions, payload = 0, (), b""
            entry_group = -group
        elif group == 0:
            raise _bad(f"{here}: entry {text} has group id 0", name)
        else:
            entry_group = group
            if cursor + 2 > following:
                raise _bad(f"{here}: parameter {text} has no room for its type", name)
            kind = struct.unpack_from("b", data, cursor)[0]
            n_dimensions = data[cursor + 1]
            if kind not in _TYPES:
                raise _bad(f"{here}: parameter {text} has type {kind}; known: -1, 1, 2, 4", name)
            if n_dimensions > _MAX_DIMENSIONS:
                raise _bad(
                    f"byte {cursor + 1}: parameter {text} claims {n_dimensions} dimensions; "
                    f"a C3D parameter has at most {_MAX_DIMENSIONS}",
                    name,
                )
            if kind == -1 and n_dimensions == 0:
                raise _bad(f"byte {cursor + 1}: text parameter {text} has no dimensions", name)
            cursor += 2
            dimensions = tuple(data[cursor : cursor + n_dimensions])
            cursor += n_dimensions
            size = _TYPES[kind] * math.prod(dimensions)
            if cursor + size + 1 > following:
                raise _bad(
                    f"{here}: parameter {text} claims {size} bytes of data "
                    f"(dimensions {list(dimensions)}), more than the {following - cursor - 1} "
                    "before the next entry",
                    name,
                )
            payload = data[cursor : cursor + size]
            cursor += size
        if cursor + 1 > following:
            raise _bad(f"{here}: {text} has no room for its description", name)
        description = data[cursor]
        if description > _MAX_DESCRIPTION:
            raise _bad(
                f"byte {cursor}: {text}'s description length is {description}; at most "
                f"{_MAX_DESCRIPTION} (the byte is signed)",
                name,
            )
        if cursor + 1 + description > following:
            raise _bad(
                f"{here}: {text}'s description of {description} bytes runs past the next entry",
                name,
            )
        entries.append(_Parameter(entry_group, text, kind, dimensions, payload, position))
        if not step:
            break
        position = following
    return entries


def _count(layout: C3DLayout, group: str, key: str, name: str) -> int | None:
    """A whole-number scalar parameter, or None where absent."""
    values = layout.value(group, key)
    if values is None:
        return None
    if isinstance(values, str) or len(values) == 0:
        raise _bad(f"{group}:{key} holds no number", name)
    return int(values[0]) if values[0] >= 0 else int(values[0]) + 65536


def _labels(layout: C3DLayout, group: str) -> int:
    """How many labels LABELS, LABELS2, … hold."""
    total = 0
    key, i = "LABELS", 1
    while (group, key) in layout.parameters:
        kind, dimensions, _ = layout.parameters[(group, key)]
        if kind == -1:
            total += dimensions[1] if len(dimensions) >= 2 else (1 if dimensions else 0)
        i += 1
        key = f"LABELS{i}"
    return total


def _check_counts(layout: C3DLayout, name: str) -> None:
    """The counts the reader relies on, against the header and each other."""
    if not (math.isfinite(layout.rate) and layout.rate > 0):
        raise _bad(f"the header's frame rate is {layout.rate:g} Hz", name)
    if not math.isfinite(layout.scale) or layout.scale == 0:
        raise _bad(f"the header's point scale is {layout.scale:g}", name)
    if layout.n_frames == 0:
        raise _bad(
            f"the header's frames run from {layout.first_frame} to {layout.last_frame}: none", name
        )
    points = _count(layout, "POINT", "USED", name)
    if points is not None and points != layout.n_points:
        raise _bad(f"POINT:USED is {points}, the header says {layout.n_points} points", name)
    if layout.n_points and _labels(layout, "POINT") < layout.n_points:
        raise _bad(
            f"POINT:LABELS name {_labels(layout, 'POINT')} of the {layout.n_points} points", name
        )
    channels = _count(layout, "ANALOG", "USED", name) or 0
    per_frame = layout.samples_per_frame
    if channels and per_frame and channels * per_frame != layout.n_analog:
        raise _bad(
            f"ANALOG:USED is {channels} channels × {per_frame} samples per frame, the header "
            f"says {layout.n_analog} analog measurements per frame",
            name,
        )
    if layout.n_analog and not per_frame:
        raise _bad("the header has analog measurements but 0 analog samples per frame", name)
    if channels:
        for key in ("SCALE", "OFFSET"):
            values = layout.value("ANALOG", key)
            if values is not None and (isinstance(values, str) or len(values) < channels):
                got = 0 if isinstance(values, str) else len(values)
                raise _bad(f"ANALOG:{key} has {got} values for {channels} channels", name)
        if (("ANALOG", "LABELS") in layout.parameters) and _labels(layout, "ANALOG") < channels:
            raise _bad(
                f"ANALOG:LABELS name {_labels(layout, 'ANALOG')} of the {channels} channels", name
            )
    _check_plates(layout, channels, name)


def _check_plates(layout: C3DLayout, channels: int, name: str) -> None:
    """Each used force plate's type, corners, origin and channels, within the analog ones."""
    used = _count(layout, "FORCE_PLATFORM", "USED", name)
    if not used:
        return
    types = layout.value("FORCE_PLATFORM", "TYPE")
    if types is None or isinstance(types, str) or len(types) < used:
        raise _bad(f"FORCE_PLATFORM:USED is {used}, but TYPE does not give a type for each", name)
    for key, size in (("CORNERS", 12), ("ORIGIN", 3)):
        values = layout.value("FORCE_PLATFORM", key)
        if values is not None and (isinstance(values, str) or len(values) < size * used):
            raise _bad(f"FORCE_PLATFORM:{key} is too short for {used} plates", name)
    entry = layout.parameters.get(("FORCE_PLATFORM", "CHANNEL"))
    if entry is None:
        return
    kind, dimensions, values = entry
    if kind == -1:
        raise _bad("FORCE_PLATFORM:CHANNEL is text, not channel numbers", name)
    rows = dimensions[0] if dimensions else 1
    for i_plate in range(used):
        plate_type = int(types[i_plate])
        needed = _PLATE_CHANNELS.get(plate_type)
        if needed is None:
            continue  # ezc3d refuses it cleanly; the reader names the plate
        if rows < needed or len(values) < rows * (i_plate + 1):
            raise _bad(
                f"FORCE_PLATFORM:CHANNEL has {rows} rows for {len(values) // max(rows, 1)} "
                f"plates; plate {i_plate + 1} (type {plate_type}) needs {needed}",
                name,
            )
        for channel in values[i_plate * rows : i_plate * rows + needed]:
            if not 1 <= channel <= channels:
                raise _bad(
                    f"force plate {i_plate + 1} reads analog channel {channel:g}; the file has "
                    f"channels 1–{channels}",
                    name,
                )


def _check_data(layout: C3DLayout, data: bytes, end: int, name: str) -> None:
    """The data section after the parameters, as long as the header promises."""
    start = (layout.data_start - 1) * BLOCK
    if layout.data_start < 2 or start < end:
        raise _bad(
            f"the header puts the data at block {layout.data_start}, inside the header or the "
            f"parameters (which end at block {end // BLOCK})",
            name,
        )
    declared = _count(layout, "POINT", "DATA_START", name)
    if declared is not None and declared != layout.data_start:
        raise _bad(
            f"POINT:DATA_START is block {declared}, the header says {layout.data_start}", name
        )
    width = 4 if layout.scale < 0 else 2
    frame_bytes = width * (4 * layout.n_points + layout.n_analog)
    needed = start + layout.n_frames * frame_bytes
    if len(data) < needed:
        raise InputError(
            f"truncated C3D file: its header promises {layout.n_frames} frames ({needed} bytes), "
            f"the file has {len(data)} bytes",
            file=name,
        )


def read_c3d_apart(path: str | os.PathLike[str]) -> tuple[dict[str, Any], Exception | None]:
    """Read a checked C3D file with ezc3d in a child process, as plain dicts and arrays.

    Parameters
    ----------
    path : str or path-like
        The C3D file; :func:`check_c3d_structure` runs first.

    Returns
    -------
    c3d : dict
        The ``header``, ``parameters`` and ``data`` of ezc3d (with ``platform`` where the plates
        could be extracted) as nested dicts of numpy arrays, lists and numbers: what
        ``ezc3d.c3d(path, extract_forceplat_data=True)`` holds.
    plate_error : Exception or None
        The error of ezc3d (its message, as a :class:`RuntimeError`) where it read the file but
        could not extract the force plates.

    Raises
    ------
    InputError
        If the check fails, ezc3d refuses the file, or the child dies (a signal), runs out of
        memory or time: the message says which, naming the file.

    Examples
    --------
    >>> read_c3d_apart("no/such/walk.c3d")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: no/such/walk.c3d: no such file
    """
    name = str(path)
    check_c3d_structure(path)
    size = Path(path).stat().st_size
    limit = _MEMORY_BASE + _MEMORY_PER_BYTE * size
    timeout = _TIME_BASE + _TIME_PER_MB * size / 1e6
    command = [sys.executable, str(_CHILD), str(Path(path).absolute()), str(limit)]
    # One thread for any BLAS the child loads: its buffers would count against the memory bound.
    environment = os.environ | dict.fromkeys(_THREAD_VARIABLES, "1")
    try:
        done = subprocess.run(
            command, capture_output=True, timeout=timeout, check=False, env=environment
        )
    except subprocess.TimeoutExpired as err:
        raise _bad(f"the C3D library did not finish within {timeout:.0f} s", name) from err
    except OSError as err:
        raise InputError(f"cannot start a process to read the C3D file: {err}", file=name) from err
    if done.returncode < 0:
        number = -done.returncode
        try:
            signal_name = signal.Signals(number).name
        except ValueError:
            signal_name = f"signal {number}"
        raise _bad(
            f"the C3D library crashed on it ({signal_name}); the file is damaged in a way the "
            "structure check did not catch",
            name,
        )
    try:
        outcome = pickle.loads(done.stdout)
    except Exception as err:
        last = done.stderr.decode("utf-8", "replace").strip().splitlines()[-1:] or ["no output"]
        raise _bad(f"the C3D library failed: {last[0]}", name) from err
    if outcome["status"] == "memory":
        raise _bad("the C3D library ran out of memory on it", name)
    if outcome["status"] == "missing":
        raise InputError(outcome["message"], file=name)
    if outcome["status"] == "error":
        raise _bad(outcome["message"], name)
    plate_error = outcome["plate_error"]
    return outcome["c3d"], None if plate_error is None else RuntimeError(plate_error)
