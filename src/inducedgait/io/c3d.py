"""Read a trial from a C3D file (markers and force plates) with ezc3d.

The file is read by `ezc3d <https://github.com/pyomeca/ezc3d>`_ with its force-platform
extraction (``ezc3d.c3d(path, extract_forceplat_data=True)``), which turns the analog channels
of each plate (types 1–4) into force, moment and centre of pressure in the lab frame; nothing of
that is re-derived here. Then:

* the points are named by the first ``POINT:USED`` labels of ``POINT:LABELS``, ``LABELS2``, …
  (the C3D manual; points beyond the labels ``point N``); a file of fewer than
  :data:`MIN_FRAMES` frames is an error;
* marker coordinates are converted from ``POINT:UNITS`` (mm, cm or m) to metres;
* frame times are on the file's clock: ``(first + i) / POINT:RATE`` with ``first`` the header's
  first frame (0-based, as ezc3d gives it), so that the file's EVENT times and a lab's own times
  select the same frames (a file whose first frame is 341 at 100 Hz starts at 3.41 s);
* each plate's samples are at ``first / POINT:RATE + k / ANALOG:RATE``, sample 0 with frame 0
  (the C3D layout);
* the subject's mass and height from ``PROCESSING:Bodymass`` (kg) and ``PROCESSING:Height``
  (mm, as Plug-in Gait writes it; a value below 3 is taken as m);
* the gait events from ``EVENT:CONTEXTS`` (``Right``, ``Left``), ``EVENT:LABELS`` (``Foot
  Strike``/``Heel Strike``, ``Foot Off``/``Toe Off``) and ``EVENT:TIMES`` (minutes, seconds);
* the lab's own joint moments ``{S}AnkleMoment``, ``{S}KneeMoment``, ``{S}HipMoment`` (the
  outputs of Plug-in Gait, whose X component is flexion–extension in the distal segment's
  frame) in ``POINT:MOMENT_UNITS``; Plug-in Gait writes them per kg of body mass under the unit
  "Nmm", which is recognised by their size (:data:`PER_KG_BELOW`) and multiplied by the file's
  body mass; its signs (extensor and plantarflexor moments positive) are turned into DESIGN
  §1's (:data:`PLUG_IN_GAIT_SIGNS`);
* a plate whose ``FORCE_PLATFORM:CORNERS`` are missing, zero or degenerate, whose
  ``CAL_MATRIX`` is all zero where its type needs one (type 4), or whose force is not finite,
  is **unusable**: it is left out and the notes say so; if ezc3d cannot extract the plates at
  all, the error names the plate it trips on;

and :func:`~inducedgait.io.markers.lab_trial` does the rest (marker map, gaps, sagittal frame,
plates to frames and to feet).
"""

from __future__ import annotations

import os
import struct
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from ..core.options import DEFAULTS
from ..errors import InputError
from .c3d_check import read_c3d_apart
from .markers import LabMarkers, lab_trial
from .plates import Plate
from .trial import Trial

__all__ = [
    "MIN_FRAMES",
    "MOMENT_UNITS",
    "PER_KG_BELOW",
    "PLUG_IN_GAIT_SIGNS",
    "POINT_UNITS",
    "plug_in_gait_moments",
    "read_c3d",
    "read_c3d_lab",
]

#: POINT:UNITS -> metres per unit.
POINT_UNITS = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}

#: POINT:MOMENT_UNITS -> N m per unit.
MOMENT_UNITS = {"nmm": 1e-3, "n.mm": 1e-3, "nm": 1.0, "n.m": 1.0}

#: Lab moments whose largest magnitude (in N m, after MOMENT_UNITS) stays below this are per kg
#: of body mass: a walking adult's sagittal joint moments peak near 1–2 N m/kg, 40–150 N m, and
#: even a 10 kg child's ankle moment exceeds 10 N m, while per-kg values stay under ~3. Units: N m.
PER_KG_BELOW = 10.0

#: Plug-in Gait's sagittal moments (extensor, plantarflexor positive) times these give DESIGN
#: §1's, the moment of the proximal on the distal segment, counter-clockwise positive in the
#: sagittal frame (x forward, y up; seen from the subject's right): a plantarflexor moment turns
#: the foot toe-down, clockwise (−); a knee extensor swings the shank forward, counter-clockwise
#: (+); a hip extensor swings the thigh back, clockwise (−). The same for the left leg: its
#: sagittal frame is seen from the right as well, and Plug-in Gait's clinical signs are the same
#: on both sides.
PLUG_IN_GAIT_SIGNS = MappingProxyType({"ankle": -1.0, "knee": 1.0, "hip": -1.0})

#: The lab's moment outputs per joint, ``{S}`` = ``R`` or ``L``.
_MOMENT_LABELS = {"ankle": "{S}AnkleMoment", "knee": "{S}KneeMoment", "hip": "{S}HipMoment"}

#: EVENT:LABELS (lower case) -> the kind of event.
_EVENT_KINDS = {
    "foot strike": "foot_strike",
    "heel strike": "foot_strike",
    "foot off": "foot_off",
    "toe off": "foot_off",
}

#: Plate types ezc3d extracts; the number of analog channels each uses.
_PLATE_CHANNELS = {1: 6, 2: 6, 3: 8, 4: 6}

#: Fewest frames of points a trial may have: velocities and accelerations need a motion.
MIN_FRAMES = 2

#: Smallest plate side still taken for a real plate. Units: m.
_MIN_PLATE_SIDE = 0.05


def read_c3d(
    path: str | os.PathLike[str],
    *,
    side: str = DEFAULTS.side,
    marker_map: str | os.PathLike[str] | Mapping[str, Any] | None = None,
    joint_centres: str = DEFAULTS.joint_centres,
    max_gap: int = DEFAULTS.max_gap,
    contact_threshold: float = DEFAULTS.contact_threshold,
    progression: str | None = None,
    start: float | None = None,
    end: float | None = None,
) -> Trial:
    """Read one leg of a walking trial from a C3D file.

    Parameters
    ----------
    path : str or path-like
        The C3D file: markers in ``POINT`` (any of mm, cm, m), force plates in
        ``FORCE_PLATFORM`` (types 1–4, as ezc3d extracts them).
    side : {"right", "left"}, default "right"
        The leg to read.
    marker_map : str, path-like, mapping or None
        Labels of the points (:func:`~inducedgait.io.markers.resolve_marker_map`): a TOML file,
        a dict, or None for the common marker sets read by name.
    joint_centres : {"lab", "markers"}, default "lab"
        The lab's joint centres where the file has them (Plug-in Gait's segment origins,
        ``RHJC`` …; :data:`~inducedgait.io.markers.JOINT_CENTRES`), or the markers alone.
    max_gap : int, default 10
        Longest marker gap filled by cubic spline, in frames.
    contact_threshold : float, default 20.0
        A plate loads a foot where its vertical force exceeds this; below it the CoP is NaN and
        the force 0. Units: N.
    progression : str, optional
        The lab axis of progression (``"+x"``, ``"-x"``, ``"+y"``, ``"-y"``, …); detected when
        None.
    start, end : float, optional
        Keep only the frames with ``start <= time <= end``, on the file's clock. Units: s.

    Returns
    -------
    Trial
        ``source`` = ``str(path)``; times on the file's clock (units: s); points in the
        sagittal frame (x forward, y up, ground at y = 0), units: m; with plates, ``grf``
        (units: N), ``cop`` (units: m), ``contact`` and ``contact_state`` of that foot; the
        file's ``body_mass`` (kg), ``height`` (m), ``events`` and ``lab_moments`` (N m, DESIGN
        §1) where it has them. ``notes`` say what was converted, filled, rotated and assigned.

    Raises
    ------
    InputError
        If the file is missing, not a C3D file, truncated or unreadable by ezc3d (naming the
        file), lacks the mapped labels (listing the labels it has), has plates that ezc3d cannot
        extract (naming the plate), or fails the checks of
        :func:`~inducedgait.io.markers.lab_trial`.

    Notes
    -----
    Plate data come at the analog rate and are averaged over one frame interval to the frame
    times (:func:`~inducedgait.io.plates.average_to_frames`): a boxcar anti-aliasing filter,
    −3 dB near 0.44 × the frame rate, that lowers sharp force peaks a little.

    Examples
    --------
    >>> read_c3d("no/such/walk.c3d")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: no/such/walk.c3d: no such file
    """
    markers, plates, plate_notes = read_c3d_lab(path)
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


def read_c3d_lab(
    path: str | os.PathLike[str],
) -> tuple[LabMarkers, tuple[Plate, ...], tuple[str, ...]]:
    """Read a C3D file's markers and usable force plates in the lab frame, in SI units.

    Parameters
    ----------
    path : str or path-like
        The C3D file.

    Returns
    -------
    markers : LabMarkers
        All points by label, lab frame, missing samples NaN. Units: s, m.
    plates : tuple of Plate
        The usable plates at the analog rate, lab frame, as ezc3d gives them (force on the
        plate). Units: s, N, m.
    notes : tuple of str
        About the plates: how many, their rate, which are unusable and why.

    Raises
    ------
    InputError
        As :func:`read_c3d`, for the file itself.

    Examples
    --------
    >>> read_c3d_lab("walk.c3d")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: walk.c3d: no such file
    """
    name = str(path)
    file = Path(path)
    # Structure checked, then ezc3d in a child process: a damaged file cannot crash this one.
    c3d, plate_error = read_c3d_apart(path)
    parameters = c3d["parameters"]
    points = np.asarray(c3d["data"]["points"], dtype=np.float64)
    n_frames = points.shape[2]
    if n_frames < MIN_FRAMES:
        raise InputError(
            f"the file holds {n_frames} frame{'' if n_frames == 1 else 's'} of points as the C3D "
            f"library reads it{_promise(file)}: a motion needs at least {MIN_FRAMES} (a single "
            "instant has no velocities or accelerations)",
            file=name,
        )
    _check_complete(c3d, points, file, name)
    labels, label_notes = _point_labels(parameters, points.shape[1])
    rate = float(c3d["header"]["points"]["frame_rate"])
    if not rate > 0:
        raise InputError(f"point rate is {rate} Hz", file=name)
    positions = np.moveaxis(points[:3], (0, 1, 2), (2, 1, 0))  # (n_frames, n_points, 3)
    scale, unit_note = _point_scale(parameters, positions, name)
    first_frame = int(c3d["header"]["points"]["first_frame"])
    start = first_frame / rate
    notes = [*c3d.get("notes", []), *label_notes, unit_note]
    if first_frame:
        notes.append(
            f"times on the file's clock: its first frame, number {first_frame + 1} (the "
            f"header's, counted from 1 as capture software shows it), is at {start:.6g} s"
        )
    body_mass, height, subject_notes = _subject(parameters)
    events, event_notes = _events(parameters)
    lab_moments, moment_notes = plug_in_gait_moments(parameters, labels, positions, body_mass)
    markers = LabMarkers(
        time=(first_frame + np.arange(n_frames)) / rate,
        labels=tuple(labels),
        positions=np.ascontiguousarray(positions * scale),
        source=name,
        notes=(*notes, *subject_notes, *event_notes, *moment_notes),
        body_mass=body_mass,
        height=height,
        events=events,
        lab_moments=lab_moments,
        descriptions=tuple(_point_descriptions(parameters, len(labels))),
        frame_offset=first_frame + 1,  # frame numbers in messages are the file's
    )
    plates, plate_notes = _plates(c3d, name, scale, plate_error, start)
    return markers, plates, plate_notes


def _reason(err: Exception) -> str:
    """ezc3d's message on one line."""
    text = " ".join(str(err).split()) or type(err).__name__
    return text.removesuffix(": iostream error")


def _promise(file: Path) -> str:
    """``" (its header promises N)"`` where the header's frames (words 4, 5) are not 0 or 1."""
    with file.open("rb") as handle:
        block = handle.read(12)
    first, last = struct.unpack_from("<2H", block, 6)
    promised = last - first + 1
    return f" (its header promises {promised})" if promised >= MIN_FRAMES else ""


def _check_complete(c3d: Any, points: np.ndarray, file: Path, name: str) -> None:
    """Raise if the file holds fewer frames, or fewer bytes, than its own header promises.

    ezc3d reads a truncated file without complaint and shortens its header to what it read, so
    the promise is read from the file's first 512-byte block (C3D header words 2–5 and 9).
    """
    with file.open("rb") as handle:
        block = handle.read(512)
        handle.seek(max(0, (block[0] - 1) * 512 + 3) if block else 0)
        processor = handle.read(1)
    if len(block) < 20:
        raise InputError(f"truncated C3D file: {len(block)} bytes", file=name)
    order = ">" if processor == bytes([86]) else "<"  # 86: MIPS, big-endian; 84, 85: Intel, DEC
    n_points, n_analog, first, last = struct.unpack_from(f"{order}4H", block, 2)
    (data_start,) = struct.unpack_from(f"{order}H", block, 16)
    try:
        floats = float(c3d["parameters"]["POINT"]["SCALE"]["value"][0]) < 0
    except (KeyError, IndexError, TypeError):
        floats = True
    promised = last - first + 1
    frame_bytes = (4 if floats else 2) * (4 * n_points + n_analog)
    needed = (data_start - 1) * 512 + promised * frame_bytes
    size = file.stat().st_size
    if size < needed:
        raise InputError(
            f"truncated C3D file: its header promises {promised} frames ({needed} bytes), the "
            f"file has {size} bytes",
            file=name,
        )
    got = points.shape[2]
    if got < promised and (n_points or n_analog):
        frames = _parameter(c3d["parameters"], "POINT", "FRAMES")
        said = f" (POINT:FRAMES is {int(frames[0])})" if frames is not None and frames.size else ""
        raise InputError(
            f"the C3D library read {got} of the {promised} frames its header promises{said}, "
            f"though the file's {size} bytes hold them all: header and parameters disagree",
            file=name,
        )


def _point_labels(parameters: Any, n_points: int) -> tuple[list[str], list[str]]:
    """One label per point and the notes: the first ``n_points`` of POINT:LABELS, LABELS2, …
    (the C3D manual: the labels of the points used), points beyond them named by number."""
    labels = _labels(parameters, "POINT")
    if len(labels) == n_points:
        return labels, []
    if len(labels) > n_points:
        return labels[:n_points], [
            f"POINT:LABELS has {len(labels)} labels for {n_points} points: the first "
            f"{n_points} are theirs (the C3D manual)"
        ]
    unnamed = [f"point {i + 1}" for i in range(len(labels), n_points)]
    return labels + unnamed, [
        f"POINT:LABELS names {len(labels)} of the {n_points} points: the others are called "
        f"'{unnamed[0]}'" + (f" … '{unnamed[-1]}'" if len(unnamed) > 1 else "")
    ]


def _labels(parameters: Any, group: str) -> list[str]:
    """LABELS, LABELS2, … of a parameter group, in order."""
    found: list[str] = []
    key = "LABELS"
    i = 1
    while key in parameters[group]:
        found.extend(str(label).strip() for label in parameters[group][key]["value"])
        i += 1
        key = f"LABELS{i}"
    return found


def _point_scale(parameters: Any, positions: np.ndarray, name: str) -> tuple[float, str]:
    """Metres per unit of the points, and the note that says so."""
    values = parameters["POINT"].get("UNITS", {}).get("value", [])
    unit = str(values[0]).strip() if len(values) else ""
    if unit.lower() in POINT_UNITS:
        factor = POINT_UNITS[unit.lower()]
        if factor == 1.0:
            return 1.0, "points in m (POINT:UNITS)"
        return factor, f"points in {unit} (POINT:UNITS): converted to m"
    if unit:
        raise InputError(f"POINT:UNITS is {unit!r}; known: {', '.join(POINT_UNITS)}", file=name)
    valid = positions[np.isfinite(positions).all(axis=2) & (positions != 0).any(axis=2)]
    typical = float(np.median(np.abs(valid))) if valid.size else 0.0
    if typical > 20.0:
        return 1e-3, f"POINT:UNITS missing: points taken as mm (median |coordinate| {typical:.0f})"
    return 1.0, f"POINT:UNITS missing: points taken as m (median |coordinate| {typical:.3g})"


def _plates(
    c3d: Any, name: str, scale: float, error: Exception | None, start: float
) -> tuple[tuple[Plate, ...], tuple[str, ...]]:
    """The usable force plates, in N and m, and notes about them.

    `error` is ezc3d's, if it read the file but failed to extract the plates; `start` the time
    of the first frame (s), that of the first analog sample.
    """
    parameters = c3d["parameters"]
    group = parameters.get("FORCE_PLATFORM")
    used = group.get("USED", {}).get("value", [0]) if group is not None else [0]
    n_plates = int(used[0]) if len(used) else 0
    if n_plates == 0:
        return (), ("the C3D file has no force plates (FORCE_PLATFORM:USED = 0)",)
    if error is not None:
        n_channels = np.asarray(c3d["data"]["analogs"]).shape[1]
        i_plate, problem = _diagnose(group, n_plates, n_channels)
        raise InputError(
            f"force plate {i_plate}: {problem}; ezc3d cannot extract the plates ({_reason(error)})",
            file=name,
        ) from error
    extracted = c3d["data"]["platform"]
    analog_rate = float(c3d["header"]["analogs"]["frame_rate"])
    types = np.asarray(group["TYPE"]["value"]).ravel()
    plates = []
    unusable = []
    for i_plate, platform in enumerate(extracted, start=1):
        label = f"force plate {i_plate}"
        problem = _unusable(platform, int(types[i_plate - 1]))
        if problem:
            unusable.append(f"{label} ({problem})")
            continue
        unit = str(platform["unit_force"]).strip()
        if unit not in ("N", ""):
            raise InputError(f"{label}: force units {unit!r}; expected N", file=name)
        force = np.asarray(platform["force"], dtype=np.float64).T
        cop = np.asarray(platform["center_of_pressure"], dtype=np.float64).T * scale
        cop[~np.isfinite(cop).all(axis=1)] = np.nan
        corners = np.asarray(platform["corners"], dtype=np.float64).T * scale
        plates.append(
            Plate(
                name=label,
                time=start + np.arange(force.shape[0]) / analog_rate,
                force=force,
                cop=cop,
                corners=corners,
            )
        )
    notes = [
        f"{len(plates)} force plate(s) at {analog_rate:g} Hz (ezc3d), averaged to the frame "
        "times over one frame interval (boxcar anti-aliasing, −3 dB near 0.44 × the frame rate)"
    ]
    if unusable:
        notes.append(f"unusable force plate(s), left out: {'; '.join(unusable)}")
    return tuple(plates), tuple(notes)


def _unusable(platform: Mapping[str, Any], plate_type: int) -> str:
    """Why an extracted plate cannot be used, or ``""``."""
    corners = np.asarray(platform["corners"], dtype=np.float64)
    if corners.shape != (3, 4) or not np.isfinite(corners).all():
        return "FORCE_PLATFORM:CORNERS missing or not finite"
    sides = np.linalg.norm(corners[:, [0, 0]] - corners[:, [1, 3]], axis=0)
    unit = str(platform.get("unit_position", "m")).strip().lower()
    sides = sides * POINT_UNITS.get(unit, 1.0)
    if not (sides > _MIN_PLATE_SIDE).all():
        return "FORCE_PLATFORM:CORNERS zero or degenerate: no calibration"
    if plate_type == 4 and not np.any(np.asarray(platform["cal_matrix"])):
        return "type 4 with an all-zero FORCE_PLATFORM:CAL_MATRIX: no calibration"
    force = np.asarray(platform["force"], dtype=np.float64)
    if not np.isfinite(force).all():
        return "its force is not finite"
    return ""


def _diagnose(group: Mapping[str, Any], n_plates: int, n_channels: int) -> tuple[int, str]:
    """The first plate whose FORCE_PLATFORM parameters cannot be extracted, and why."""

    def values(key: str) -> np.ndarray:
        entry = group.get(key)
        return np.asarray(entry["value"]).ravel() if entry is not None else np.empty(0)

    types = values("TYPE")
    for i_plate in range(n_plates):
        number = i_plate + 1
        if types.size <= i_plate:
            return number, f"FORCE_PLATFORM:TYPE has {types.size} values for {n_plates} plates"
        plate_type = int(types[i_plate])
        if plate_type not in _PLATE_CHANNELS:
            return number, f"type {plate_type} is not supported"
        if values("CORNERS").size < 12 * number:
            return number, "FORCE_PLATFORM:CORNERS missing or too short"
        if values("ORIGIN").size < 3 * number:
            return number, "FORCE_PLATFORM:ORIGIN missing or too short"
        if values("CHANNEL").size < _PLATE_CHANNELS[plate_type] * number:
            return number, "FORCE_PLATFORM:CHANNEL missing or too short"
        channels = np.asarray(group["CHANNEL"]["value"])  # (channel of the plate, plate)
        columns = channels.ndim == 2 and channels.shape[1] > i_plate
        used = channels[: _PLATE_CHANNELS[plate_type], i_plate] if columns else []
        beyond = [int(c) for c in used if not 1 <= c <= n_channels]
        if beyond:
            return number, (
                f"FORCE_PLATFORM:CHANNEL gives it analog channel(s) "
                f"{', '.join(map(str, beyond))}; the file has {n_channels}"
            )
        if plate_type == 4 and values("CAL_MATRIX").size < 36 * number:
            return number, "FORCE_PLATFORM:CAL_MATRIX missing or too short for type 4"
    return 1, "the FORCE_PLATFORM parameters are inconsistent"


def _parameter(parameters: Any, group: str, key: str) -> np.ndarray | None:
    """A parameter's values as a flat array, or None where the file lacks it."""
    entry = parameters.get(group, {}).get(key)
    if entry is None:
        return None
    return np.asarray(entry["value"]).ravel()


def _subject(parameters: Any) -> tuple[float | None, float | None, list[str]]:
    """The subject's mass (kg) and height (m) from PROCESSING, and the note that says so."""
    found = {}
    for key in ("Bodymass", "Height"):
        values = _parameter(parameters, "PROCESSING", key)
        try:
            value = float(values[0]) if values is not None and values.size else None
        except (TypeError, ValueError):
            value = None
        found[key] = value if value is not None and np.isfinite(value) and value > 0 else None
    body_mass, height = found["Bodymass"], found["Height"]
    if height is not None and height >= 3.0:
        height = height / 1000.0  # Plug-in Gait writes mm
    said = []
    if body_mass is not None:
        said.append(f"body mass {body_mass:.4g} kg (PROCESSING:Bodymass; --body-mass overrides)")
    if height is not None:
        said.append(f"height {height:.4g} m (PROCESSING:Height)")
    return body_mass, height, ([f"the file's subject: {', '.join(said)}"] if said else [])


def _events(parameters: Any) -> tuple[dict[str, dict[str, np.ndarray]], list[str]]:
    """The file's foot strikes and foot offs per side, on the file's clock (s)."""
    contexts = _parameter(parameters, "EVENT", "CONTEXTS")
    names = _parameter(parameters, "EVENT", "LABELS")
    times = parameters.get("EVENT", {}).get("TIMES")
    if contexts is None or names is None or times is None:
        return {}, []
    values = np.asarray(times["value"], dtype=np.float64)
    if values.ndim == 2 and values.shape[0] == 2:
        seconds = 60.0 * values[0] + values[1]  # minutes, seconds
    else:
        seconds = values.ravel()
    found: dict[str, dict[str, list[float]]] = {}
    for context, label, time in zip(contexts, names, seconds, strict=False):
        side = str(context).strip().lower()
        kind = _EVENT_KINDS.get(str(label).strip().lower())
        if side in ("right", "left") and kind is not None and np.isfinite(time):
            found.setdefault(side, {"foot_strike": [], "foot_off": []})[kind].append(float(time))
    # Rounded to the microsecond: the file stores them as 32-bit floats (4.18 as 4.1799998).
    events = {
        side: {
            kind: np.sort(np.round(np.asarray(t, dtype=np.float64), 6)) for kind, t in kinds.items()
        }
        for side, kinds in found.items()
    }
    listed = [
        f"{side} {kind.replace('_', ' ')} "
        + (", ".join(f"{t:.6g}" for t in times_of) if times_of.size else "none")
        for side, kinds in events.items()
        for kind, times_of in kinds.items()
    ]
    if not listed:
        return {}, []
    return events, [f"the file's gait events (EVENT, s): {'; '.join(listed)}"]


def plug_in_gait_moments(
    parameters: Any,
    labels: list[str],
    positions: np.ndarray,
    body_mass: float | None,
) -> tuple[dict[str, dict[str, np.ndarray]], list[str]]:
    """The lab's own sagittal joint moments of a C3D file, in N m and DESIGN §1's signs.

    Parameters
    ----------
    parameters : mapping
        The file's parameters as ezc3d reads them (``POINT:MOMENT_UNITS``).
    labels : list of str
        ``POINT:LABELS``; the moments are ``{S}AnkleMoment``, ``{S}KneeMoment`` and
        ``{S}HipMoment`` (a ``Subject:`` prefix allowed).
    positions : ndarray, shape (n_frames, n_points, 3)
        The point data as stored (not scaled to metres); a moment's X component is its
        flexion–extension. Units: ``POINT:MOMENT_UNITS`` (per kg for Plug-in Gait).
    body_mass : float or None
        The file's body mass, for moments per kg. Units: kg.

    Returns
    -------
    moments : dict
        Side (``"right"``, ``"left"``) -> joint -> shape (n_frames,), NaN where the file has
        none. Units: N m, proximal on distal, + counter-clockwise (DESIGN §1).
    notes : list of str
        What was read and how it was converted (or why not).

    Examples
    --------
    One frame of a right ankle moment of 1.2 N m/kg, plantarflexor, as Plug-in Gait writes it:

    >>> parameters = {"POINT": {"MOMENT_UNITS": {"value": ["Nmm"]}}}
    >>> data = np.array([[[1200.0, 0.0, 0.0]]])
    >>> moments, notes = plug_in_gait_moments(parameters, ["RAnkleMoment"], data, 70.0)
    >>> moments["right"]["ankle"]
    array([-84.])
    """
    found = {}
    for side, letter in (("right", "R"), ("left", "L")):
        for joint, pattern in _MOMENT_LABELS.items():
            wanted = pattern.replace("{S}", letter).casefold()
            for i, label in enumerate(labels):
                if label.rsplit(":", 1)[-1].strip().casefold() == wanted:
                    found[side, joint] = (label, positions[:, i, 0].astype(np.float64))
                    break
    if not found:
        return {}, []
    names = ", ".join(label for label, _ in found.values())
    units = _parameter(parameters, "POINT", "MOMENT_UNITS")
    unit = str(units[0]).strip() if units is not None and units.size else ""
    factor = MOMENT_UNITS.get(unit.lower().replace(" ", ""))
    if factor is None:
        return {}, [
            f"the lab's joint moments ({names}) not used: POINT:MOMENT_UNITS is {unit!r}; "
            f"known: {', '.join(sorted({'Nmm', 'Nm'}))}"
        ]
    values = {key: raw * factor for key, (_, raw) in found.items()}
    finite = np.concatenate([v[np.isfinite(v)] for v in values.values()])
    largest = float(np.max(np.abs(finite))) if finite.size else 0.0
    how = f"in {unit} (POINT:MOMENT_UNITS)"
    if largest < PER_KG_BELOW:
        if body_mass is None:
            return {}, [
                f"the lab's joint moments ({names}) not used: their largest is {largest:.3g} "
                f"N m from {unit}, so they are per kg of body mass, and the file has no "
                "PROCESSING:Bodymass to undo that"
            ]
        values = {key: v * body_mass for key, v in values.items()}
        how = (
            f"labelled {unit} but per kg of body mass (read as {unit} they peak at "
            f"{largest:.3g} N m, below {PER_KG_BELOW:g} N m, too small for a person's joints: "
            f"Plug-in Gait's N·mm/kg): × {factor:g} × {body_mass:.4g} kg"
        )
    moments: dict[str, dict[str, np.ndarray]] = {}
    for (side, joint), value in values.items():
        moments.setdefault(side, {})[joint] = PLUG_IN_GAIT_SIGNS[joint] * value
    signs = ", ".join(
        f"{joint} {'+' if sign > 0 else '−'}" for joint, sign in PLUG_IN_GAIT_SIGNS.items()
    )
    return moments, [
        f"the lab's joint moments as a reference: {names} (X, flexion–extension), {how}; "
        f"Plug-in Gait's signs (extensor, plantarflexor +) turned into ours (proximal on distal, "
        f"+ counter-clockwise: {signs})"
    ]


def _point_descriptions(parameters: Any, n_points: int) -> list[str]:
    """POINT:DESCRIPTIONS of the first `n_points` points, ``""`` where the file has none."""
    values = parameters["POINT"].get("DESCRIPTIONS", {}).get("value", [])
    found = [str(text).strip() for text in list(values)[:n_points]]
    return found + [""] * (n_points - len(found))
