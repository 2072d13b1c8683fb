"""A C3D file's structure checked before the C3D library sees it, and the library run apart.

The C3D library (ezc3d, C++) trusts the sizes a file states: one flipped byte in the parameter
section (a dimension count of 255 where 0 stood) makes it read far beyond the data and crash the
process that called it, and it trusts the parameters where they and the header disagree on
the data's layout. Two defences and a check of the layout, in this order:

1. :func:`check_c3d_structure` reads the header and walks the parameter section in Python as the
   library does (C3D manual, Motion Lab Systems 2008, ch. 2–3; entry after entry, each read by
   its own lengths), and refuses only what would crash or hang the reader: a key byte that is
   not 80, a processor type the library cannot read (SGI/MIPS: one line naming the encoding and
   what to do), an entry or a data section beyond the end of the file, a parameter's type or
   dimension count that no C3D file has, a text without dimensions, a description length byte
   of 128 or more (read as signed, it makes the library allocate 4 GB), scales and offsets that
   do not cover the analog channels. Everything the C3D specification or common practice allows
   is accepted (names with spaces, ``POINT:LABELS`` longer than ``POINT:USED``, a parameter
   section longer or shorter than its block count, the data start inside the counted parameter
   blocks, ``ANALOG:USED`` × samples per frame disagreeing with the header, a parameter of a
   group the file lacks); what is odd but harmless becomes one of the layout's ``notes``, which
   the reader carries into the trial's notes. Force-plate parameters the library could not turn
   into plates (a channel beyond the analog ones, too few corners) do not refuse the file: they
   are the reader's plate error, naming the plate.
2. :func:`read_c3d_apart` runs the library in a child process (a fresh interpreter that
   imports only numpy and ezc3d; memory bounded; a time limit): whatever slips past the check
   (a signal, an abort, a hang) ends the child, never the caller, and becomes one clear error.
   Where the library refuses a file by default, it is read again with its
   ``ignore_bad_formatting`` (entries read by their lengths, the next-entry pointers not
   required to agree), and a note says so.
3. The library lays each frame out by the parameters (``POINT:USED`` points × 4 values,
   ``ANALOG:USED`` × ``ANALOG:RATE`` / ``POINT:RATE`` analog values, ``POINT:FRAMES`` frames).
   Where that disagrees with the header (words 2, 3, 4–5), the size of the data section
   decides: where only the header's layout fills it (padded to a 512-byte block or not), a
   temporary copy of the file whose parameters say what the header says is read instead (the
   copy outside any output folder, removed after); otherwise the library's reading stands.
   Either way a note gives the sizes.

Both take the file as it is and never write it (the copy of step 3 is another file).
"""

from __future__ import annotations

import math
import os
import pickle
import signal
import struct
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InputError
from .files import read_bytes

__all__ = ["C3DLayout", "check_c3d_structure", "read_c3d_apart", "text"]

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
    at: int  # the byte where its data begin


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
    notes : list of str
        What is odd but harmless in the file, one sentence each.
    plate_problem : str or None
        Why the force plates cannot be extracted from the parameters (the library would fail or
        read beyond them), or None.
    offsets : dict of (str, str) to int
        ``(group, name)`` -> the byte offset of the parameter's data in the file.
    parameters_end : int
        The byte after the last parameter entry, where the walk ended.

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
    notes: list[str] = field(default_factory=list)
    plate_problem: str | None = None
    offsets: dict[tuple[str, str], int] = field(default_factory=dict)
    parameters_end: int = 0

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
    """One 4-byte float in the processor's format (DEC: VAX F, 4 × the IEEE value; else IEEE,
    little-endian: MIPS files are refused before)."""
    if processor == "DEC":
        swapped = raw[2:4] + raw[0:2]
        return struct.unpack("<f", swapped)[0] / 4.0 if any(raw) else 0.0
    return struct.unpack("<f", raw)[0]


def text(raw: bytes) -> str:
    """A C3D text as written: UTF-8 where it is, else Latin-1.

    The C3D manual allows UTF-8 in labels and descriptions; older systems wrote one byte per
    character (``µm`` as ``b"\\xb5m"``).

    Parameters
    ----------
    raw : bytes
        The text's bytes in the file.

    Returns
    -------
    str
        The text, decoded.

    Examples
    --------
    >>> text(b"\\xb5m"), text("µm".encode())
    ('µm', 'µm')
    """
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        return raw.decode("latin-1")


def _decode(kind: int, dimensions: tuple[int, ...], data: bytes, processor: str) -> Any:
    """A parameter's data as numbers (or text for characters), first dimension fastest."""
    if kind == -1:
        return text(data)
    if kind == 1:
        return [float(b if b < 128 else b - 256) for b in data]
    if kind == 2:
        return [float(v) for v in struct.unpack(f"<{len(data) // 2}h", data)]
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
        The header's counts and the parameters, as read; ``notes`` say what is odd but
        harmless, ``plate_problem`` why the plates cannot be extracted.

    Raises
    ------
    InputError
        If the file is missing, not a regular file, in an encoding the C3D library cannot read
        (SGI/MIPS: the message says what to do), shorter than its header promises
        (``truncated C3D file: …``) or damaged in a way that would crash the reader (``not a
        readable C3D file (byte …: …)``): the message names the byte offset, the entry and what
        is wrong.

    Notes
    -----
    What the C3D library relies on without checking, and only that: each entry's name,
    next-entry pointer, type, dimension count, dimensions, data and description lie within the
    file; the type is one of -1, 1, 2, 4 and there are at most 7 dimensions (a text has at
    least one); a description is at most 127 bytes long (the library reads its length byte as
    signed); each entry belongs to a group id other than 0; ``ANALOG:SCALE`` and ``OFFSET``
    cover every channel of ``ANALOG:USED``; the data start after the header and the data
    section the header promises lies within the file. The entries are read one after the other
    by their own lengths, as the library reads them; a next-entry pointer that disagrees (the
    library then refuses the file unless told to ignore bad formatting) is a note.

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
    if processor == "MIPS":
        raise InputError(
            "the file is in the SGI/MIPS encoding of C3D (big-endian, processor type 86), which "
            "the C3D library (ezc3d) cannot read: export the trial again as PC/Intel C3D from "
            "the capture software (or convert it with a C3D editor)",
            file=name,
        )
    notes: list[str] = []
    end = start + n_blocks * BLOCK
    if n_blocks == 0:
        notes.append(f"the C3D parameter section counts 0 blocks (byte {start + 2}): read as it is")
    n_points, n_analog, first_frame, last_frame, _ = struct.unpack_from("<5H", data, 2)
    data_start, samples_per_frame = struct.unpack_from("<2H", data, 16)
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
        notes=notes,
    )
    parameters, walked = _walk(data, start, name, notes)
    layout.parameters_end = walked
    if n_blocks and walked > end:
        notes.append(
            f"the C3D parameters run to byte {walked}, past the {n_blocks} blocks their section "
            f"counts (to byte {end}): read to their end, as the C3D library does"
        )
    groups = {entry.name: entry.group for entry in parameters if entry.type == 0}
    names = {entry.group: entry.name for entry in parameters if entry.type == 0}
    layout.groups = groups
    orphans = []
    for entry in parameters:
        if entry.type == 0:
            continue
        if entry.group not in names:
            orphans.append(f"{entry.name} (group {entry.group}, byte {entry.offset})")
            continue
        layout.parameters[(names[entry.group], entry.name)] = (
            entry.type,
            entry.dimensions,
            _decode(entry.type, entry.dimensions, entry.data, processor),
        )
        layout.offsets[(names[entry.group], entry.name)] = entry.at
    if orphans:
        notes.append(
            f"C3D parameter(s) of a group the file does not have, ignored: {', '.join(orphans)}"
        )
    _check_counts(layout, name)
    layout.plate_problem = _check_plates(layout, _count(layout, "ANALOG", "USED", name) or 0, name)
    _check_data(layout, data, max(end, walked), name)
    return layout


def _walk(data: bytes, start: int, name: str, notes: list[str]) -> tuple[list[_Parameter], int]:
    """Every group (type 0) and parameter entry, read one after the other as the library does.

    Returns the entries and the byte after the last one. The walk ends at a name length of 0, a
    next-entry pointer of 0 or the end of the file.
    """
    entries = []
    disagree = []
    position = start + 4
    size = len(data)
    while position + 2 <= size:
        length = abs(struct.unpack_from("b", data, position)[0])
        group = struct.unpack_from("b", data, position + 1)[0]
        if length == 0:
            break
        here = f"byte {position}"
        after_name = position + 2 + length
        if after_name + 2 > size:
            raise _bad(f"{here}: an entry's name runs past the end of the file", name)
        label = text(data[position + 2 : after_name])
        (step,) = struct.unpack_from("<H", data, after_name)
        cursor = after_name + 2
        if group < 0:
            kind, dimensions, payload, at = 0, (), b"", cursor
            entry_group = -group
        elif group == 0:
            raise _bad(f"{here}: entry {label!r} has group id 0", name)
        else:
            entry_group = group
            if cursor + 2 > size:
                raise _bad(f"{here}: parameter {label!r} runs past the end of the file", name)
            kind = struct.unpack_from("b", data, cursor)[0]
            n_dimensions = data[cursor + 1]
            if kind not in _TYPES:
                shown = _shown_name(label)
                after = f" (the entry after {entries[-1].name})" if entries else ""
                raise _bad(
                    f"{here}{after}: parameter {shown} has type {kind}; known: -1, 1, 2, 4", name
                )
            if n_dimensions > _MAX_DIMENSIONS:
                raise _bad(
                    f"byte {cursor + 1}: parameter {label} claims {n_dimensions} dimensions; "
                    f"a C3D parameter has at most {_MAX_DIMENSIONS}",
                    name,
                )
            if kind == -1 and n_dimensions == 0:
                raise _bad(f"byte {cursor + 1}: text parameter {label} has no dimensions", name)
            cursor += 2
            dimensions = tuple(data[cursor : cursor + n_dimensions])
            cursor += n_dimensions
            n_bytes = _TYPES[kind] * math.prod(dimensions)
            if cursor + n_bytes + 1 > size:
                raise _bad(
                    f"{here}: parameter {label} claims {n_bytes} bytes of data "
                    f"(dimensions {list(dimensions)}), beyond the end of the file "
                    f"({size - cursor - 1} bytes left)",
                    name,
                )
            payload = data[cursor : cursor + n_bytes]
            at = cursor
            cursor += n_bytes
        if cursor + 1 > size:
            raise _bad(f"{here}: {label} has no room for its description in the file", name)
        description = data[cursor]
        if description > _MAX_DESCRIPTION:
            # The library reads the byte as signed and the negative length as unsigned: 4 GB.
            raise _bad(
                f"byte {cursor}: {label}'s description length is {description}; at most "
                f"{_MAX_DESCRIPTION} (the C3D library reads the byte as signed, "
                f"{description - 256}, and would allocate 4 GB for it)",
                name,
            )
        following = cursor + 1 + description
        if following > size:
            raise _bad(
                f"{here}: {label}'s description of {description} bytes runs past the end of "
                "the file",
                name,
            )
        if step and after_name + step != following:
            disagree.append(f"{label} at byte {position}")
        entries.append(_Parameter(entry_group, label, kind, dimensions, payload, position, at))
        position = following
        if not step:
            break
    if disagree:
        notes.append(
            f"{len(disagree)} C3D parameter entr{'y' if len(disagree) == 1 else 'ies'} whose "
            f"next-entry pointer disagrees with its length (first: {disagree[0]}): read by "
            "their lengths"
        )
    return entries, position


def _count(layout: C3DLayout, group: str, key: str, name: str) -> int | None:
    """A whole-number scalar parameter, or None where absent."""
    values = layout.value(group, key)
    if values is None:
        return None
    if isinstance(values, str) or len(values) == 0:
        raise _bad(f"{group}:{key} holds no number", name)
    return int(values[0]) if values[0] >= 0 else int(values[0]) + 65536


def _shown_name(label: str) -> str:
    """An entry's name for a message: quoted if it is text, else its first bytes in hex."""
    if label.isprintable():
        return repr(label) if len(label) <= 24 else f"{label[:24]!r}…"
    raw = label.encode("latin-1", "replace")[:8].hex(" ")
    return f"whose {len(label)}-byte name is not text ({raw} …: the entry before points amiss)"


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
    """The counts the reader relies on: what would make it read beyond a parameter is refused,
    what disagrees harmlessly is noted."""
    notes = layout.notes
    points = _count(layout, "POINT", "USED", name)
    if points is not None and points != layout.n_points:
        notes.append(
            f"POINT:USED is {points}, the C3D header says {layout.n_points} points: the C3D "
            "library reads POINT:USED"
        )
    channels = _count(layout, "ANALOG", "USED", name) or 0
    per_frame = layout.samples_per_frame
    if channels and per_frame and channels * per_frame != layout.n_analog:
        notes.append(
            f"ANALOG:USED is {channels} channels × {per_frame} samples per frame, the C3D "
            f"header says {layout.n_analog} analog measurements per frame: read as the C3D "
            "library reads it"
        )
    if layout.n_analog and not per_frame:
        notes.append(
            f"the C3D header has {layout.n_analog} analog measurements per frame but 0 analog "
            "samples per frame: no analog data read"
        )
    if channels:
        for key in ("SCALE", "OFFSET"):
            values = layout.value("ANALOG", key)
            if values is not None and (isinstance(values, str) or len(values) < channels):
                got = 0 if isinstance(values, str) else len(values)
                raise _bad(f"ANALOG:{key} has {got} values for {channels} channels", name)
        labels = _labels(layout, "ANALOG")
        if ("ANALOG", "LABELS") in layout.parameters and labels < channels:
            notes.append(f"ANALOG:LABELS name {labels} of the {channels} analog channels")


def _check_plates(layout: C3DLayout, channels: int, name: str) -> str | None:
    """Why the used force plates cannot be extracted from the parameters, or None."""
    used = _count(layout, "FORCE_PLATFORM", "USED", name)
    if not used:
        return None
    types = layout.value("FORCE_PLATFORM", "TYPE")
    if types is None or isinstance(types, str) or len(types) < used:
        return f"FORCE_PLATFORM:USED is {used}, but TYPE does not give a type for each"
    for key, size in (("CORNERS", 12), ("ORIGIN", 3)):
        values = layout.value("FORCE_PLATFORM", key)
        if values is not None and (isinstance(values, str) or len(values) < size * used):
            return f"FORCE_PLATFORM:{key} is too short for {used} plates"
    entry = layout.parameters.get(("FORCE_PLATFORM", "CHANNEL"))
    if entry is None:
        return None
    kind, dimensions, values = entry
    if kind == -1:
        return "FORCE_PLATFORM:CHANNEL is text, not channel numbers"
    rows = dimensions[0] if dimensions else 1
    for i_plate in range(used):
        plate_type = int(types[i_plate])
        needed = _PLATE_CHANNELS.get(plate_type)
        if needed is None:
            continue  # ezc3d refuses it cleanly; the reader names the plate
        if rows < needed or len(values) < rows * (i_plate + 1):
            return (
                f"FORCE_PLATFORM:CHANNEL has {rows} rows for {len(values) // max(rows, 1)} "
                f"plates; plate {i_plate + 1} (type {plate_type}) needs {needed}"
            )
        for channel in values[i_plate * rows : i_plate * rows + needed]:
            if not 1 <= channel <= channels:
                return (
                    f"force plate {i_plate + 1} reads analog channel {channel:g}; the file has "
                    f"channels 1–{channels}"
                )
    return None


def _check_data(layout: C3DLayout, data: bytes, end: int, name: str) -> None:
    """The data section after the header and within the file, as long as the header promises.

    `end` is the byte after the parameters (their counted blocks or their entries, the later).
    """
    start = (layout.data_start - 1) * BLOCK
    if layout.data_start < 2:
        raise _bad(
            f"the header puts the data at block {layout.data_start}, inside the header", name
        )
    if start < end:
        layout.notes.append(
            f"the C3D header puts the data at block {layout.data_start}, inside the parameter "
            f"section (which ends at byte {end}): read from block {layout.data_start}, as the "
            "C3D library does"
        )
    declared = _count(layout, "POINT", "DATA_START", name)
    if declared is not None and declared != layout.data_start:
        layout.notes.append(
            f"POINT:DATA_START is block {declared}, the C3D header says {layout.data_start}: "
            "the header's read"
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


#: A frame layout: points, analog values per frame (every channel's samples), frames.
_Frames = tuple[int, int, int]


def _header_frames(layout: C3DLayout) -> _Frames:
    """The layout the C3D header states (words 2, 3, 4–5)."""
    return layout.n_points, layout.n_analog, layout.n_frames


def _read_frames(c3d: dict[str, Any]) -> _Frames:
    """The layout the C3D library read: points ``(4, n_points, n_frames)``, analogs ``(1,
    n_channels, n_samples)``."""
    _, n_points, n_frames = c3d["data"]["points"].shape
    _, n_channels, n_samples = c3d["data"]["analogs"].shape
    return n_points, (n_channels * n_samples // n_frames if n_frames else 0), n_frames


def _data_bytes(layout: C3DLayout, frames: _Frames) -> int:
    """Bytes of a data section of that layout, in the header's format (int16 or float32)."""
    n_points, n_analog, n_frames = frames
    return n_frames * (4 if layout.scale < 0 else 2) * (4 * n_points + n_analog)


def _fits(layout: C3DLayout, frames: _Frames, size: int) -> bool:
    """Whether a layout's data fill the file from the header's data start to its end, padded
    to a 512-byte block or not."""
    needed = _data_bytes(layout, frames)
    held = size - (layout.data_start - 1) * BLOCK
    return needed <= held <= -(-needed // BLOCK) * BLOCK


def _shown(value: Any) -> str:
    """A parameter's first value as the file holds it, or "missing"."""
    if value is None or isinstance(value, str) or len(value) == 0:
        return "missing"
    return f"{value[0]:g}"


def _disagreement(layout: C3DLayout, read: _Frames) -> tuple[str, str]:
    """What the header and the parameters (as the library reads them) say, part by part."""
    header = _header_frames(layout)
    said, other = [], []
    if header[0] != read[0]:
        said.append(f"{header[0]} points")
        other.append(f"{read[0]} points (POINT:USED {_shown(layout.value('POINT', 'USED'))})")
    if header[1] != read[1]:
        said.append(f"{header[1]} analog values per frame")
        used, rate = layout.value("ANALOG", "USED"), layout.value("ANALOG", "RATE")
        point_rate = layout.value("POINT", "RATE")
        other.append(
            f"{read[1]} analog values per frame (ANALOG:USED {_shown(used)}, ANALOG:RATE "
            f"{_shown(rate)}, POINT:RATE {_shown(point_rate)})"
        )
    if header[2] != read[2]:
        said.append(f"{header[2]} frames")
        other.append(f"{read[2]} frames (POINT:FRAMES {_shown(layout.value('POINT', 'FRAMES'))})")
    return ", ".join(said), ", ".join(other)


def _float32(value: float) -> float:
    return struct.unpack("<f", struct.pack("<f", value))[0]


def _analog_rate(per_frame: int, point_rate: float) -> float:
    """ANALOG:RATE as a 32-bit float whose ratio to POINT:RATE the library truncates to
    ``per_frame`` (the product rounded down would give one sample fewer). Units: Hz."""
    rate = _float32(per_frame * point_rate)
    while rate / _float32(point_rate) < per_frame:
        (bits,) = struct.unpack("<I", struct.pack("<f", rate))
        rate = struct.unpack("<f", struct.pack("<I", bits + 1))[0]
    return rate


def _header_changes(layout: C3DLayout, read: _Frames) -> list[tuple[str, str, int, float]] | None:
    """The parameters that make the library read the header's layout: ``(group, name, type,
    value)``, those the file holds with another value or lacks; None where no such change is
    safe (analog channels without a scale and offset each); empty where the parameters say it
    already."""
    n_points, n_analog, n_frames = _header_frames(layout)
    changes: list[tuple[str, str, int, float]] = []
    if read[0] != n_points:
        changes.append(("POINT", "USED", 2, n_points))
    if read[1] != n_analog:
        per_frame = layout.samples_per_frame
        if n_analog and (not per_frame or n_analog % per_frame):
            return None
        channels = n_analog // per_frame if n_analog else 0
        for key in ("SCALE", "OFFSET"):
            values = layout.value("ANALOG", key)
            if channels and (values is None or isinstance(values, str) or len(values) < channels):
                return None
        changes.append(("ANALOG", "USED", 2, channels))
        if channels:
            point_rate = layout.value("POINT", "RATE")
            rate = layout.rate if _shown(point_rate) in ("missing", "0") else point_rate[0]
            changes.append(("ANALOG", "RATE", 4, _analog_rate(per_frame, rate)))
    # The library takes the header's frame count where POINT:FRAMES is missing or 0.
    if read[2] != n_frames and _shown(layout.value("POINT", "FRAMES")) not in ("missing", "0"):
        changes.append(("POINT", "FRAMES", 2, n_frames))
    return [
        change
        for change in changes
        if _shown(layout.value(change[0], change[1])) != f"{change[3]:g}"
    ]


def _encoded(kind: int, value: float, processor: str) -> bytes:
    """One value as a C3D parameter holds it: int16 (type 2; beyond 32767 as unsigned) or a
    float (type 4; DEC: 4 × the IEEE value with its 16-bit halves swapped)."""
    if kind == 2:
        return struct.pack("<H" if value > 32767 else "<h", int(value))
    if processor == "DEC" and value:
        raw = struct.pack("<f", value * 4.0)
        return raw[2:4] + raw[0:2]
    return struct.pack("<f", value)


def _entry(name: str, group: int, body: bytes = b"") -> bytes:
    """A C3D parameter (`body`: type, dimension count, data) or group entry (no body), without
    a description; its next-entry pointer leads to the byte after it."""
    label = name.encode("ascii")
    return (
        bytes([len(label), group & 0xFF]) + label + struct.pack("<H", 2 + len(body) + 1) + body
    ) + b"\x00"


def _patched(
    data: bytes, layout: C3DLayout, changes: list[tuple[str, str, int, float]]
) -> bytes | None:
    """The file with `changes` made in its parameters: values overwritten in place, missing
    parameters (and groups) inserted at the start of the section, the data moved by whole
    blocks where the section outgrows its room (header word 9, the section's block count and
    every DATA_START moved with them). None where that cannot be done safely."""
    copy = bytearray(data)
    groups = dict(layout.groups)
    inserted = bytearray()
    for group, key, kind, value in changes:
        entry = layout.parameters.get((group, key))
        if entry is not None:
            had, dimensions, _ = entry
            if had not in (2, 4) or math.prod(dimensions) < 1:
                return None
            at = layout.offsets[(group, key)]
            copy[at : at + _TYPES[had]] = _encoded(had, value, layout.processor)
            continue
        if group not in groups:
            groups[group] = max(groups.values(), default=0) + 1
            if groups[group] > 127:
                return None
            inserted += _entry(group, -groups[group])
        body = bytes([kind, 0]) + _encoded(kind, value, layout.processor)
        inserted += _entry(key, groups[group], body)
    if not inserted:
        return bytes(copy)
    start = (data[0] - 1) * BLOCK
    data_start = (layout.data_start - 1) * BLOCK
    if data_start < layout.parameters_end:
        return None  # the data begin inside the parameters: no room to move them
    old = bytes(copy[start + 4 : data_start])
    kept = max(len(old.rstrip(b"\x00")), layout.parameters_end - start - 4)
    section = bytes(copy[start : start + 4]) + bytes(inserted) + old[:kept] + b"\x00"
    room = (data_start - start) // BLOCK
    n_blocks = max(room, -(-len(section) // BLOCK))
    moved = n_blocks - room  # blocks the data move by
    if n_blocks > 255 or layout.data_start + moved > 65535:
        return None
    grown = bytearray(section.ljust(n_blocks * BLOCK, b"\x00"))
    head = bytearray(copy[:start])
    if moved:
        grown[2] = n_blocks
        struct.pack_into("<H", head, 16, layout.data_start + moved)
        for (group, key), (kind, dimensions, values) in layout.parameters.items():
            if key == "DATA_START" and kind == 2 and math.prod(dimensions) >= 1:
                at = layout.offsets[(group, key)] - start + len(inserted)
                grown[at : at + 2] = _encoded(2, int(values[0]) % 65536 + moved, layout.processor)
    return bytes(head) + bytes(grown) + bytes(copy[data_start:])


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
        ``ezc3d.c3d(path, extract_forceplat_data=True)`` holds; texts decoded by :func:`text`;
        and ``notes``, a list of what the check and the reading found odd but harmless
        (ezc3d's ``ignore_bad_formatting`` among them, where it was needed).
    plate_error : Exception or None
        The error of ezc3d (its message, as a :class:`RuntimeError`) where it read the file but
        could not extract the force plates, or the check's reason not to let it try.

    Raises
    ------
    InputError
        If the check fails, ezc3d refuses the file (also with ``ignore_bad_formatting``), or
        the child dies (a signal), runs out of memory or time: the message says which, naming
        the file.

    Examples
    --------
    >>> read_c3d_apart("no/such/walk.c3d")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: no/such/walk.c3d: no such file
    """
    name = str(path)
    layout = check_c3d_structure(path)
    plates = layout.plate_problem is None
    lenient = False
    try:
        try:
            outcome = _run_child(path, plates=plates, lenient=False)
        except _Refused as refused:
            if refused.crashed:
                raise
            try:
                outcome = _run_child(path, plates=plates, lenient=True)
            except _Refused as again:
                raise _Refused(
                    f"{refused}; read again with its ignore_bad_formatting: {again}", True
                ) from again
            lenient = True
            layout.notes.append(
                f"the C3D library refuses the file by default ({refused}); read with its "
                "ignore_bad_formatting"
            )
    except _Refused as failed:
        raise _bad(str(failed), name) from failed
    outcome, plates = _by_size(path, layout, outcome, plates, lenient)
    c3d = outcome["c3d"]
    c3d["notes"] = list(layout.notes)
    plate_error = outcome["plate_error"] if plates else layout.plate_problem
    return c3d, None if plate_error is None else RuntimeError(plate_error)


def _by_size(
    path: str | os.PathLike[str],
    layout: C3DLayout,
    outcome: dict[str, Any],
    plates: bool,
    lenient: bool,
) -> tuple[dict[str, Any], bool]:
    """Where the header and the parameters disagree on the frame layout, the one whose size the
    file's data section has; the outcome read that way and whether the plates were extracted.

    The library trusts the parameters. Where only the header's layout fits the file, a copy of
    the file whose parameters say what the header says (a temporary file, removed after) is
    read instead; where that cannot be made or read, or neither layout fits, the file is read
    as the library reads it. Each case is a note.
    """
    read = _read_frames(outcome["c3d"])
    header = _header_frames(layout)
    if read == header:
        return outcome, plates
    size = Path(path).stat().st_size
    header_fits, read_fits = _fits(layout, header, size), _fits(layout, read, size)
    said, other = _disagreement(layout, read)
    held = size - (layout.data_start - 1) * BLOCK
    sizes = (
        f"the file's data section has {held} bytes; the C3D header's {said} need "
        f"{_data_bytes(layout, header)}, the parameters' {other} {_data_bytes(layout, read)}"
    )
    if read_fits and not header_fits:
        layout.notes.append(f"{sizes}: read with the parameters', which fit")
        return outcome, plates
    if not header_fits or read_fits:
        fit = "both fit" if read_fits else "neither fits"
        layout.notes.append(f"{sizes}: {fit}, read as the C3D library reads the parameters")
        return outcome, plates
    changes = _header_changes(layout, read)
    copy = _patched(read_bytes(path, kind="C3D"), layout, changes) if changes else None
    if not changes or copy is None:
        layout.notes.append(
            f"{sizes}: the header's fit, but its layout cannot be given to the C3D library "
            "safely: read as the library reads the parameters"
        )
        return outcome, plates
    channels = header[1] // layout.samples_per_frame if header[1] else 0
    problem = _check_plates(layout, channels, str(path))
    again, failed = None, ""
    try:
        handle, temporary = tempfile.mkstemp(prefix="inducedgait-", suffix=".c3d")
    except OSError as err:  # no writable temporary folder
        failed = f"no temporary copy: {err}"
    else:
        try:
            with os.fdopen(handle, "wb") as file:
                file.write(copy)
            again = _run_child(temporary, plates=problem is None, lenient=lenient)
        except (_Refused, OSError) as refused:
            failed = str(refused)
        finally:
            os.unlink(temporary)
    if again is not None and _read_frames(again["c3d"]) != header:
        again, failed = None, f"it read {_read_frames(again['c3d'])}"
    if again is None:
        layout.notes.append(
            f"{sizes}: the header's fit, but the C3D library did not read a copy with them "
            f"({failed}): read as the library reads the parameters"
        )
        return outcome, plates
    given = ", ".join(f"{group}:{key} {value:g}" for group, key, _, value in changes)
    layout.notes.append(
        f"{sizes}: read with the header's, which fit ({given} given to the C3D library in a "
        "temporary copy of the file)"
    )
    layout.plate_problem = problem
    return again, problem is None


class _Refused(Exception):
    """The C3D library did not read the file: it raised an error, or (``crashed``) its child
    died, ran out of memory or time."""

    def __init__(self, message: str, crashed: bool = False) -> None:
        super().__init__(message)
        self.crashed = crashed


def _run_child(path: str | os.PathLike[str], *, plates: bool, lenient: bool) -> dict[str, Any]:
    """ezc3d on the file in a child process (with the plates, with ``ignore_bad_formatting``):
    its outcome.

    Raises :class:`_Refused` where the library did not read the file, :class:`InputError`
    where ezc3d is missing or no process can be started.
    """
    name = str(path)
    size = Path(path).stat().st_size
    limit = _MEMORY_BASE + _MEMORY_PER_BYTE * size
    timeout = _TIME_BASE + _TIME_PER_MB * size / 1e6
    command = [sys.executable, str(_CHILD), str(Path(path).absolute()), str(limit)]
    command += [str(int(plates)), str(int(lenient))]
    # One thread for any BLAS the child loads: its buffers would count against the memory bound.
    environment = os.environ | dict.fromkeys(_THREAD_VARIABLES, "1")
    try:
        done = subprocess.run(
            command, capture_output=True, timeout=timeout, check=False, env=environment
        )
    except subprocess.TimeoutExpired as err:
        raise _Refused(f"the C3D library did not finish within {timeout:.0f} s", True) from err
    except OSError as err:
        raise InputError(f"cannot start a process to read the C3D file: {err}", file=name) from err
    if done.returncode < 0:
        number = -done.returncode
        try:
            signal_name = signal.Signals(number).name
        except ValueError:
            signal_name = f"signal {number}"
        raise _Refused(
            f"the C3D library crashed on it ({signal_name}); the file is damaged in a way the "
            "structure check did not catch",
            True,
        )
    try:
        outcome = pickle.loads(done.stdout)
    except Exception as err:
        last = done.stderr.decode("utf-8", "replace").strip().splitlines()[-1:] or ["no output"]
        raise _Refused(f"the C3D library failed: {last[0]}", True) from err
    if outcome["status"] == "memory":
        raise _Refused("the C3D library ran out of memory on it", True)
    if outcome["status"] == "missing":
        raise InputError(outcome["message"], file=name)
    if outcome["status"] == "error":
        raise _Refused(outcome["message"])
    return outcome
