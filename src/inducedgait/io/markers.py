"""Lab markers to trial points: marker maps, the lab's joint centres, the Harrington hip, and the
lab → trial assembly.

**Joint centres.** Where the file holds the lab's own joint centres (:data:`JOINT_CENTRES`), they
are the joint points by default (``joint_centres="lab"``): written ``RHJC``/``RKJC``/``RAJC``
centres, Plug-in Gait's segment ends — ``RFEP`` (femur proximal: the hip), ``RFEO`` (femur
origin: the knee), ``RTIO`` (tibia origin: the ankle) and ``RFOO`` (foot origin: the foot's
distal end, the mtp point of the chain) — and a lab's written hip (``RHIP``, ``r hip``,
``R.Hip``). ``joint_centres="markers"`` uses the markers alone. The notes say which point came
from which.

**Marker sets by name.** Each trial point of one side (``mtp, ankle, knee, hip, shoulder``, and
for telling plates apart the optional ``heel`` and ``toe``) is found by landmark: every label
(or, where a label is duplicated or names nothing, its ``POINT:DESCRIPTIONS`` entry) is read as
side + landmark by :func:`~inducedgait.io.marker_sets.identify`, whatever the marker set
(Plug-in Gait, Helen Hayes, Motion Analysis, CAST/IOR). :data:`BUILT_IN` says, per point, which
landmarks in which order: the midpoint of the lateral and medial malleoli or femoral
epicondyles before the lateral marker alone, the second metatarsal head before the midpoint of
the first and fifth, the Harrington hip (:func:`harrington_hip`) before the greater trochanter.
Of several points that fit, the one spelled first in the set's list, then the one with the most
valid samples, is taken, and a note says so; a point without a valid sample counts as absent.
:func:`select_points` makes these choices (``inducedgait inspect`` shows them); where a point is
missing, the error lists the file's labels, those that look like leg markers and a marker map to
fill in (:func:`missing_advice`).

**Marker maps.** A user map, as a TOML file or the equivalent dict, replaces the built-in
candidates of the points it names; its labels match exactly, or else ignoring case, a
``Subject:`` prefix, spaces and ``. _ -`` where that leaves one spelling::

    [right]
    mtp = "R_TOE"                           # one label
    ankle = ["RANK", "RLMAL"]               # the first of these the file has
    knee = { mean = ["RKNE", "RKNM"] }      # the midpoint of these (lateral, medial)
    hip = "harrington"                      # from the [pelvis] markers
    [left]
    mtp = "L_TOE"
    [pelvis]                                # for the Harrington hip
    rasi = "R.ASIS"
    lasi = "L.ASIS"
    sacrum = "V.Sacral"                     # or rpsi and lpsi, whose midpoint is used

**Assembly** (:func:`lab_trial`), shared by the C3D and TRC readers: the user's interval →
joint points → gaps filled, or trimmed off to the longest usable interval
(:mod:`~inducedgait.io.gaps`) → vertical axis and progression (:mod:`~inducedgait.io.sagittal`)
→ plates to the frame rate, rotated, ground at y = 0, assigned to the feet, with each frame's
contact state (:mod:`~inducedgait.io.plates`) → the trial table, checked by
:func:`~inducedgait.io.table.trial_from_frame`, with the file's subject, events and lab moments.
Every step that changes the data says so in ``Trial.notes``.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

import numpy as np
import pandas as pd

from ..core.model import ONE_LEG_POINTS
from ..core.options import DEFAULTS, JOINT_CENTRE_CHOICES
from ..errors import InputError
from .files import read_toml
from .gaps import fill_gaps, missing_samples
from .marker_sets import LANDMARKS, Identity, identify, looks_lower_limb
from .plates import Plate, assign_plates, average_to_frames, outline_distance, rotate_plate
from .sagittal import (
    describe_rotation,
    progression_axis,
    sagittal_rotation,
    to_sagittal,
    vertical_axis,
)
from .table import check_interval, trial_from_frame
from .trial import POINTS, Trial

__all__ = [
    "BUILT_IN",
    "FOOT_POINTS",
    "JOINT_CENTRES",
    "PELVIS_BUILT_IN",
    "SIDES",
    "LabMarkers",
    "Landmarks",
    "Selection",
    "harrington_hip",
    "inline_snippet",
    "lab_trial",
    "missing_advice",
    "read_marker_map",
    "resolve_marker_map",
    "select_points",
]

#: The sides a trial can be read for, and their label letters.
SIDES = MappingProxyType({"right": "R", "left": "L"})

#: Optional foot points that help tell which plate is under which foot.
FOOT_POINTS = ("heel", "toe")

#: The lab's own joint centres per point, in order of preference, as landmarks of
#: :data:`~inducedgait.io.marker_sets.LANDMARKS`: written ``{S}HJC``-style centres, then Plug-in
#: Gait's segment ends (femur proximal = hip, femur origin = knee, tibia origin = ankle, foot
#: origin = the foot's distal end), then the lab's written hip point (``RHIP``, ``R.Hip``).
JOINT_CENTRES: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {
        "mtp": ("mtp_foot_origin",),
        "ankle": ("ankle_centre", "ankle_tibia_origin"),
        "knee": ("knee_centre", "knee_femur_origin"),
        "hip": ("hip_centre", "hip_femur_proximal", "hip_point"),
    }
)

#: The markers of each point, in order of preference (after :data:`JOINT_CENTRES`, unless
#: ``joint_centres="markers"``): one landmark, or two whose midpoint is the point (the ankle
#: between the malleoli, the knee between the femoral epicondyles, the mtp between the first and
#: fifth metatarsal heads; without a metatarsal marker the toe tip, a few cm ahead of the mtp
#: joint), or ``"harrington"``: the hip from the pelvis markers.
BUILT_IN: Mapping[str, tuple[tuple[str, ...] | str, ...]] = MappingProxyType(
    {
        "mtp": (("mt2",), ("mt1", "mt5"), ("mt1",), ("mt5",), ("toe_tip",)),
        "ankle": (("ankle_lateral", "ankle_medial"), ("ankle_lateral",)),
        "knee": (("knee_lateral", "knee_medial"), ("knee_lateral",)),
        "hip": ("harrington", ("trochanter",)),
        "shoulder": (("shoulder",),),
        "heel": (("heel",),),
        "toe": (("toe_tip",),),
    }
)

#: The pelvis markers of the Harrington hip: key -> (side, landmark).
PELVIS_BUILT_IN: Mapping[str, tuple[str | None, str]] = MappingProxyType(
    {
        "rasi": ("right", "asis"),
        "lasi": ("left", "asis"),
        "sacrum": (None, "sacrum"),
        "rpsi": ("right", "psis"),
        "lpsi": ("left", "psis"),
    }
)

#: A label of each landmark for messages, ``{S}`` = ``R`` or ``L``.
_EXAMPLES = MappingProxyType(
    {
        "mtp_foot_origin": "{S}FOO",
        "ankle_centre": "{S}AJC",
        "ankle_tibia_origin": "{S}TIO",
        "knee_centre": "{S}KJC",
        "knee_femur_origin": "{S}FEO",
        "hip_centre": "{S}HJC",
        "hip_femur_proximal": "{S}FEP",
        "hip_point": "{S}HIP",
        "mt2": "{S}TOE/{S}MT2",
        "mt1": "{S}MT1",
        "mt5": "{S}MT5",
        "ankle_lateral": "{S}ANK/{S}LM",
        "ankle_medial": "{S}MED/{S}MM",
        "knee_lateral": "{S}KNE/{S}LE",
        "knee_medial": "{S}KNM/{S}ME",
        "trochanter": "{S}GT",
        "shoulder": "{S}SHO/{S}.Shoulder",
        "heel": "{S}HEE",
        "toe_tip": "{S}HLX",
        "asis": "{S}ASI",
        "psis": "{S}PSI",
        "sacrum": "SACR",
    }
)

#: The token that asks for the Harrington hip.
_HARRINGTON = "harrington"
#: A lower-body marker set: the shoulder is placed on the pelvis' vertical axis (see lab_trial).
_FROM_PELVIS = "pelvis"
#: Winter (2009), Fig. 4.1: hip (greater trochanter) to shoulder (glenohumeral joint) 0.288 of
#: body height; hip to ankle (thigh + shank) 0.491 of it.
_HAT_PER_LEG = 0.288 / 0.491

#: Where the heel and toe are, when no marker gives them: behind the ankle and ahead of the mtp
#: by these fractions of the ankle → mtp distance (a foot of ~0.14 m: heel ~6 cm behind the
#: ankle, toe tip ~5 cm ahead of the mtp).
_HEEL_BEHIND_ANKLE = 0.45
_TOE_AHEAD_OF_MTP = 0.35

#: A plate whose loaded CoP lies farther than this outside its outline is mis-calibrated. Units: m.
_COP_OUTSIDE = 0.02

#: Longest list of labels quoted in a message.
_MAX_LISTED = 40


@dataclass(frozen=True)
class LabMarkers:
    """Marker trajectories in the lab frame, in metres, as a reader found them.

    Parameters
    ----------
    time : ndarray, shape (n_frames,)
        Frame times, constant rate. Units: s.
    labels : tuple of str
        Marker labels as in the file.
    positions : ndarray, shape (n_frames, n_markers, 3)
        Lab coordinates; missing samples NaN (or ``0, 0, 0`` as some files write them).
        Units: m.
    source : str
        The file, for messages.
    notes : tuple of str
        What the reader did (units converted, …).
    frame_offset : int
        The file's number of the first frame here (after trimming), for messages: a C3D's
        frame number as its header and the capture software count them (from 1), a TRC's
        ``Frame#``; 0 where the file numbers none.
    body_mass : float, optional
        The subject's mass, from the file's subject parameters. Units: kg.
    height : float, optional
        The subject's height, from the file's subject parameters. Units: m.
    events : mapping, optional
        The file's gait events: side (``"right"``, ``"left"``) -> ``{"foot_strike": times,
        "foot_off": times}``, on the frames' clock. Units: s.
    lab_moments : mapping, optional
        The lab's own sagittal joint moments: side -> joint (``ankle, knee, hip``) -> shape
        (n_frames,), in DESIGN §1's convention (proximal on distal, + counter-clockwise), NaN
        where the file has none. Units: N m.
    descriptions : tuple of str, optional
        The file's description of each marker (C3D ``POINT:DESCRIPTIONS``), ``""`` where none:
        it tells apart labels a file duplicates (``RKNE`` twice, ``R.Knee`` and
        ``R.Knee.Medial``).

    Examples
    --------
    >>> markers = LabMarkers(np.arange(3) / 100.0, ("RANK",), np.zeros((3, 1, 3)), "walk.c3d")
    >>> markers.n_frames
    3
    """

    time: np.ndarray
    labels: tuple[str, ...]
    positions: np.ndarray
    source: str = "<markers>"
    notes: tuple[str, ...] = ()
    frame_offset: int = 0
    body_mass: float | None = None
    height: float | None = None
    events: Mapping[str, Mapping[str, np.ndarray]] = field(default_factory=dict)
    lab_moments: Mapping[str, Mapping[str, np.ndarray]] = field(default_factory=dict)
    descriptions: tuple[str, ...] = ()

    def frames(self, first: int, stop: int, note: str) -> LabMarkers:
        """Frames ``first … stop - 1`` only (positions and lab moments), with a note.

        Parameters
        ----------
        first, stop : int
            The kept frames.
        note : str
            Why, for ``notes``.

        Returns
        -------
        LabMarkers

        Examples
        --------
        >>> markers = LabMarkers(np.arange(5) / 100.0, ("RANK",), np.ones((5, 1, 3)))
        >>> markers.frames(1, 3, "cut").time.tolist(), markers.frames(1, 3, "cut").frame_offset
        ([0.01, 0.02], 1)
        """
        return replace(
            self,
            time=self.time[first:stop],
            positions=self.positions[first:stop],
            frame_offset=self.frame_offset + first,
            notes=(*self.notes, note),
            lab_moments={
                side: {joint: values[first:stop] for joint, values in joints.items()}
                for side, joints in self.lab_moments.items()
            },
        )

    @property
    def n_frames(self) -> int:
        """Number of frames.

        Examples
        --------
        >>> LabMarkers(np.arange(4.0), (), np.zeros((4, 0, 3))).n_frames
        4
        """
        return int(self.time.shape[0])


def harrington_hip(
    rasi: np.ndarray, lasi: np.ndarray, sacrum: np.ndarray, *, side: str
) -> np.ndarray:
    """The hip-joint centre of Harrington et al. (2007) from three pelvis markers.

    Parameters
    ----------
    rasi, lasi : ndarray, shape (n_frames, 3)
        Right and left anterior superior iliac spines. Units: m.
    sacrum : ndarray, shape (n_frames, 3)
        The sacral marker, or the midpoint of the two posterior iliac spines. Units: m.
    side : {"right", "left"}
        Which hip.

    Returns
    -------
    ndarray, shape (n_frames, 3)
        The hip-joint centre, in the markers' frame. Units: m.

    Notes
    -----
    In the pelvic frame (origin at the ASIS midpoint; z from the left to the right ASIS; x
    anterior, normal to z in the plane of the three markers; y = z × x superior), with the
    pelvic width PW (ASIS to ASIS) and depth PD (the sacrum's distance behind the ASIS midpoint
    along x), the hip lies at x = −(0.24 PD + 9.9 mm), y = −(0.30 PW + 10.9 mm),
    z = ±(0.33 PW + 7.3 mm) (Harrington, Zavatsky, Lawson, Yuan & Theologis 2007, J Biomech
    40:595–602, the regression on PW and PD). It is the regression of ../shared's marker files.

    Examples
    --------
    A pelvis 0.25 m wide and 0.18 m deep, facing +x, z to the right:

    >>> rasi, lasi = np.array([[0.0, 1.0, 0.125]]), np.array([[0.0, 1.0, -0.125]])
    >>> harrington_hip(rasi, lasi, np.array([[-0.18, 1.0, 0.0]]), side="right").round(4)
    array([[-0.0531,  0.9141,  0.0898]])
    """
    rasi, lasi, sacrum = (np.asarray(a, dtype=np.float64) for a in (rasi, lasi, sacrum))
    middle = (rasi + lasi) / 2
    across = rasi - lasi
    width = np.linalg.norm(across, axis=-1, keepdims=True)
    lateral = across / width
    behind = middle - sacrum
    forward = behind - np.sum(behind * lateral, axis=-1, keepdims=True) * lateral
    depth = np.linalg.norm(forward, axis=-1, keepdims=True)
    forward = forward / depth
    up = np.cross(lateral, forward)
    sign = 1.0 if side == "right" else -1.0
    return (
        middle
        - (0.24 * depth + 0.0099) * forward
        - (0.30 * width + 0.0109) * up
        + sign * (0.33 * width + 0.0073) * lateral
    )


def read_marker_map(path: str | os.PathLike[str]) -> dict[str, dict[str, Any]]:
    """Read a marker map from a TOML file.

    Parameters
    ----------
    path : str or path-like
        The TOML file: tables ``[right]``, ``[left]`` (point -> label, list of labels, or
        ``{ mean = [labels] }``) and ``[pelvis]`` (``rasi, lasi, sacrum, rpsi, lpsi``), as in the
        module docstring.

    Returns
    -------
    dict
        The checked map, e.g. ``{"right": {"mtp": "R_TOE"}}``.

    Raises
    ------
    InputError
        If the file cannot be read, is not TOML, or names an unknown table, point or value;
        ``key`` says where, e.g. ``right.mtp``.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = Path(folder) / "map.toml"
    ...     _ = path.write_text('[right]\\nmtp = "R_TOE"\\n')
    ...     read_marker_map(path)
    {'right': {'mtp': 'R_TOE'}}
    """
    name = str(path)
    data = read_toml(path, kind="marker-map")
    _check_map(data, name)
    return data


def _check_map(data: Mapping[str, Any], source: str) -> None:
    """Raise on an unknown table, point or value of a user marker map."""
    if not isinstance(data, Mapping):
        raise InputError(f"a marker map is a table, got {type(data).__name__}", file=source)
    for table, entries in data.items():
        if table not in (*SIDES, "pelvis"):
            raise InputError(
                "unknown table; a marker map has [right], [left] and [pelvis]",
                file=source,
                key=str(table),
            )
        if not isinstance(entries, Mapping):
            raise InputError("must be a table", file=source, key=str(table))
        allowed = PELVIS_BUILT_IN if table == "pelvis" else BUILT_IN
        for point, value in entries.items():
            key = f"{table}.{point}"
            if point not in allowed:
                raise InputError(
                    f"unknown point; known: {', '.join(allowed)}", file=source, key=key
                )
            if isinstance(value, str) and value:
                continue
            if (
                isinstance(value, list)
                and value
                and all(isinstance(label, str) and label for label in value)
            ):
                continue
            if (
                table != "pelvis"
                and isinstance(value, Mapping)
                and list(value) == ["mean"]
                and isinstance(value["mean"], list)
                and value["mean"]
                and all(isinstance(label, str) and label for label in value["mean"])
            ):
                continue
            raise InputError(
                f"must be a label, a list of labels or {{ mean = [labels] }}, got {value!r}",
                file=source,
                key=key,
            )


@dataclass(frozen=True)
class Landmarks:
    """A built-in candidate for a point: the file's point(s) that name these landmarks.

    Parameters
    ----------
    keys : tuple of str
        Landmarks of :data:`~inducedgait.io.marker_sets.LANDMARKS`; two: their midpoint.
    side : {"right", "left"} or None
        Whose landmarks (None: midline).
    centre : bool, default False
        Whether they are the lab's joint centre (left out with ``joint_centres="markers"``).

    Examples
    --------
    >>> Landmarks(("knee_lateral", "knee_medial"), "right").text
    'RKNE/RLE + RKNM/RME'
    """

    keys: tuple[str, ...]
    side: str | None
    centre: bool = False

    @property
    def text(self) -> str:
        """Example labels, for messages."""
        letter = SIDES.get(self.side or "", "")
        return " + ".join(_EXAMPLES[key].replace("{S}", letter) for key in self.keys)


#: A candidate: a label, labels whose midpoint is the point, landmarks, or "harrington".
Candidate = str | tuple[str, ...] | Landmarks


def resolve_marker_map(
    marker_map: str | os.PathLike[str] | Mapping[str, Any] | None,
    side: str,
    *,
    joint_centres: str = DEFAULTS.joint_centres,
) -> tuple[dict[str, tuple[Candidate, ...]], dict[str, tuple[str | Landmarks, ...]]]:
    """The candidates of every point of one side, built-in ones replaced by the user's.

    Parameters
    ----------
    marker_map : str, path-like, mapping or None
        A TOML file (:func:`read_marker_map`), the same as a dict, or None for the built-in map.
    side : {"right", "left"}
        The side whose points are wanted.
    joint_centres : {"lab", "markers"}, default "lab"
        ``"lab"``: the lab's joint centres (:data:`JOINT_CENTRES`) come first among the built-in
        candidates; ``"markers"``: they are left out.

    Returns
    -------
    points : dict of str to tuple
        Point (``mtp, ankle, knee, hip, shoulder, heel, toe``) -> candidates in order; a
        candidate is a label, a tuple of labels (their midpoint), :class:`Landmarks` (built
        in), or ``"harrington"`` (hip).
    pelvis : dict of str to tuple
        ``rasi, lasi, sacrum, rpsi, lpsi`` -> a label or :class:`Landmarks`.

    Raises
    ------
    InputError
        If `side` is not ``"right"`` or ``"left"``, or the user map is bad.

    Examples
    --------
    >>> points, pelvis = resolve_marker_map({"left": {"knee": {"mean": ["LKNE", "LKNM"]}}}, "left")
    >>> points["knee"], [c.text for c in points["ankle"]], pelvis["sacrum"][0].text
    ((('LKNE', 'LKNM'),), ['LAJC', 'LTIO', 'LANK/LLM + LMED/LMM', 'LANK/LLM'], 'SACR')
    >>> resolve_marker_map(None, "right", joint_centres="markers")[0]["hip"][0]
    'harrington'
    """
    if side not in SIDES:
        raise InputError(f"side must be 'right' or 'left', got {side!r}")
    if joint_centres not in JOINT_CENTRE_CHOICES:
        raise InputError(
            f"joint centres must be one of {', '.join(JOINT_CENTRE_CHOICES)}, got {joint_centres!r}"
        )
    if marker_map is None:
        user: Mapping[str, Any] = {}
    elif isinstance(marker_map, Mapping):
        _check_map(marker_map, "<marker map>")
        user = marker_map
    else:
        user = read_marker_map(marker_map)
    centres = JOINT_CENTRES if joint_centres == "lab" else {}
    points: dict[str, tuple[Candidate, ...]] = {}
    for point, recipes in BUILT_IN.items():
        points[point] = (
            *(Landmarks((key,), side, centre=True) for key in centres.get(point, ())),
            *(r if isinstance(r, str) else Landmarks(r, side) for r in recipes),
        )
    for point, value in user.get(side, {}).items():
        if isinstance(value, str):
            points[point] = (value,)
        elif isinstance(value, list):
            points[point] = tuple(value)
        else:
            points[point] = (tuple(value["mean"]),)
    pelvis: dict[str, tuple[str | Landmarks, ...]] = {
        key: (Landmarks((landmark,), where),) for key, (where, landmark) in PELVIS_BUILT_IN.items()
    }
    for point, value in user.get("pelvis", {}).items():
        pelvis[point] = (value,) if isinstance(value, str) else tuple(value)
    return points, pelvis


def _loose(label: str) -> str:
    """A label without subject prefix, case, spaces, ``.``, ``_``, ``-``."""
    return re.sub(r"[\s._\-]+", "", label.rsplit(":", 1)[-1]).casefold()


class _Points:
    """The file's points, found by label or by landmark; duplicates resolved and remembered.

    A label is found exactly, else ignoring case, a ``Subject:`` prefix and ``. _ -`` and spaces
    (if that names one spelling only). A landmark is read from each label
    (:func:`~inducedgait.io.marker_sets.identify`), or from its ``POINT:DESCRIPTIONS`` entry where
    the label is duplicated or names no landmark. Of several points that fit, the one whose
    label names the landmark first in :data:`~inducedgait.io.marker_sets.LANDMARKS`, then the one
    with the most valid samples, is taken, and a note says so. A point without a valid sample
    is absent; the ones asked for are remembered in ``passed``.
    """

    def __init__(
        self, labels: Sequence[str], descriptions: Sequence[str], valid: np.ndarray
    ) -> None:
        self.labels = list(labels)
        self.valid = valid
        self.n_frames = 0
        count: dict[str, int] = {}
        for label in self.labels:
            count[label] = count.get(label, 0) + 1
        descriptions = [*descriptions, *[""] * (len(self.labels) - len(descriptions))]
        self.names = []
        seen: dict[str, int] = {}
        for i, label in enumerate(self.labels):
            seen[label] = seen.get(label, 0) + 1
            if count[label] == 1:
                self.names.append(label)
            elif descriptions[i].strip() and descriptions[i].strip() != label:
                self.names.append(f"{label} ({descriptions[i].strip()})")
            else:
                self.names.append(f"{label} (#{seen[label]})")
        self.index = {name: i for i, name in enumerate(self.names)}
        loose_count: dict[str, int] = {}
        for label in self.labels:
            loose_count[_loose(label)] = loose_count.get(_loose(label), 0) + 1
        self.identities: list[tuple[Identity, int]] = []
        for i, label in enumerate(self.labels):
            identity = identify(label)
            rank = 0
            text = descriptions[i].strip()
            if text and (identity.landmark is None or loose_count[_loose(label)] > 1):
                described = identify(text)
                if described.landmark is not None:
                    identity, rank = described, 1
            self.identities.append((identity, rank))
        self.passed: list[str] = []
        self.notes: list[str] = []

    def _best(self, indices: list[int], ordered: list[tuple[int, int]], what: str) -> int | None:
        """The first group of `ordered` (key, index) with data; its point with the most."""
        empty = [i for i in indices if self.valid[i] == 0]
        for i in empty:
            if self.names[i] not in self.passed:
                self.passed.append(self.names[i])
        usable = [(key, i) for key, i in ordered if self.valid[i] > 0]
        if not usable:
            return None
        first = min(key for key, _ in usable)
        group = [i for key, i in usable if key == first]
        best = max(group, key=lambda i: (self.valid[i], -i))
        if len(group) > 1:
            others = ", ".join(f"{self.names[i]} {self._share(i)}" for i in group if i != best)
            note = (
                f"{what}: {len(group)} points fit; {self.names[best]}, with the most valid "
                f"samples ({self._share(best)}), taken over {others}"
            )
            if note not in self.notes:
                self.notes.append(note)
        return best

    def _share(self, i: int) -> str:
        return f"{100 * self.valid[i] / max(self.n_frames, 1):.0f} %"

    def find(self, label: str) -> int | None:
        """The point of a label (a user map's)."""
        indices = [i for i, x in enumerate(self.labels) if x == label]
        if not indices:
            loose = _loose(label)
            indices = [i for i, x in enumerate(self.labels) if _loose(x) == loose]
            if len({self.labels[i] for i in indices}) > 1:
                return None
        if not indices:
            return None
        return self._best(indices, [(0, i) for i in indices], label)

    def find_landmark(self, side: str | None, key: str) -> int | None:
        """The point of one landmark of one side."""
        spellings = LANDMARKS[key][0]
        ordered = []
        for i, (identity, rank) in enumerate(self.identities):
            if identity.side == side and identity.landmark == key:
                order = (
                    spellings.index(identity.words)
                    if identity.words in spellings
                    else len(spellings)
                )
                ordered.append((rank * 100 + order, i))
        where = f"{side} " if side else ""
        return self._best(
            [i for _, i in ordered], ordered, f"{where}{LANDMARKS[key][1].split(' (')[0]}"
        )

    def listing(self, indices: Sequence[int] | None = None) -> str:
        shown = [self.names[i] for i in (range(len(self.names)) if indices is None else indices)]
        more = f", … ({len(shown) - _MAX_LISTED} more)" if len(shown) > _MAX_LISTED else ""
        return (", ".join(shown[:_MAX_LISTED]) + more) if shown else "none"


def _pick(points: _Points, candidates: Sequence[Candidate]) -> tuple[tuple[int, ...], Any] | None:
    """The first candidate the file has: the points' indices, and the candidate."""
    for candidate in candidates:
        if candidate == _HARRINGTON:
            return (), _HARRINGTON
        if isinstance(candidate, Landmarks):
            found = [points.find_landmark(candidate.side, key) for key in candidate.keys]
        else:
            group = (candidate,) if isinstance(candidate, str) else candidate
            found = [points.find(label) for label in group]
        if all(i is not None for i in found):
            return tuple(i for i in found if i is not None), candidate
    return None


def _pick_pelvis(
    points: _Points, pelvis: Mapping[str, Sequence[str | Landmarks]]
) -> dict[str, str] | None:
    """The pelvis points for the Harrington hip: rasi, lasi and sacrum (or rpsi + lpsi)."""
    found = {}
    for key, candidates in pelvis.items():
        picked = _pick(points, candidates)
        if picked is not None:
            found[key] = points.names[picked[0][0]]
    if "rasi" not in found or "lasi" not in found:
        return None
    if "sacrum" in found:
        return {key: found[key] for key in ("rasi", "lasi", "sacrum")}
    if "rpsi" in found and "lpsi" in found:
        return {key: found[key] for key in ("rasi", "lasi", "rpsi", "lpsi")}
    return None


def _describe(candidate: str | tuple[str, ...]) -> str:
    return candidate if isinstance(candidate, str) else f"mean of {' + '.join(candidate)}"


def _wanted(candidates: Sequence[Candidate]) -> str:
    return ", ".join(
        c.text if isinstance(c, Landmarks) else _describe(c) for c in candidates if c != _HARRINGTON
    )


def _why(candidate: Candidate, names: tuple[str, ...]) -> str:
    """Why a point was chosen: the rule and the marker set."""
    if isinstance(candidate, Landmarks):
        what = [LANDMARKS[key][1] for key in candidate.keys]
        if len(what) == 2:
            return f"midpoint of {what[0]} and {what[1]}"
        if candidate.keys == ("toe_tip",):
            return f"no metatarsal marker: the {what[0]}, a few cm ahead of the mtp joint"
        return ("the lab's joint centre: " if candidate.centre else "") + what[0]
    return "named by the marker map"


@dataclass(frozen=True)
class Selection:
    """Which of a file's points fill each point of one leg, and why.

    Parameters
    ----------
    side : {"right", "left"}
        The leg.
    chosen : mapping
        Point -> the file's point name(s) (two or more: their midpoint), ``"harrington"`` (the
        hip from the pelvis) or ``"pelvis"`` (the shoulder on the pelvis' axis).
    why : mapping of str to str
        Point -> the rule that chose it (landmark, marker set, midpoint, marker map).
    centres : frozenset of str
        The points taken from the lab's joint centres.
    pelvis : mapping of str to str, optional
        ``rasi, lasi, sacrum`` (or ``rpsi, lpsi``) -> the file's point names.
    optional : mapping
        ``(side, point)`` -> point name(s) of the feet's other points (heel, toe; the other
        foot's ankle and mtp).
    missing : tuple of str
        The points not found, each with the labels that would fill it.
    notes : tuple of str
        Duplicates resolved.
    passed : tuple of str
        Points asked for but without a valid sample (taken as absent).
    index : mapping of str to int
        Point name -> its index among the file's points.
    lower_limb : tuple of str
        The file's labels that look like pelvis or leg markers.
    snippet : str
        A marker map (TOML) with this side's points, ``"?"`` where none was found.

    Examples
    --------
    >>> markers = LabMarkers(np.arange(2.0), ("RKNE",), np.ones((2, 1, 3)))
    >>> select_points(markers, side="right").chosen
    {'knee': 'RKNE'}
    """

    side: str
    chosen: Mapping[str, str | tuple[str, ...]]
    why: Mapping[str, str]
    centres: frozenset[str]
    pelvis: Mapping[str, str] | None
    optional: Mapping[tuple[str, str], str | tuple[str, ...]]
    missing: tuple[str, ...]
    notes: tuple[str, ...]
    passed: tuple[str, ...]
    index: Mapping[str, int]
    lower_limb: tuple[str, ...]
    snippet: str


def select_points(
    markers: LabMarkers,
    *,
    side: str = DEFAULTS.side,
    marker_map: str | os.PathLike[str] | Mapping[str, Any] | None = None,
    joint_centres: str = DEFAULTS.joint_centres,
) -> Selection:
    """Find the file's points for each point of one leg, by marker map or by landmark.

    Parameters
    ----------
    markers : LabMarkers
        The file's markers.
    side : {"right", "left"}, default "right"
        The leg.
    marker_map : str, path-like, mapping or None
        See :func:`resolve_marker_map`.
    joint_centres : {"lab", "markers"}, default "lab"
        The lab's joint centres first, or the markers alone (:data:`JOINT_CENTRES`).

    Returns
    -------
    Selection
        What fills each point, why, and what is missing (no error is raised for that).

    Raises
    ------
    InputError
        If `side`, `joint_centres` or the marker map is bad.

    Examples
    --------
    >>> markers = LabMarkers(np.arange(2.0), ("r mall", "R.Ankle.Medial"), np.ones((2, 2, 3)))
    >>> selection = select_points(markers, side="right")
    >>> selection.chosen["ankle"], selection.why["ankle"]
    (('r mall', 'R.Ankle.Medial'), 'midpoint of lateral malleolus (Plug-in Gait, Helen Hayes, CAST) and medial malleolus (CGM, CAST, Motion Analysis)')
    """  # noqa: E501
    valid = (~missing_samples(markers.positions)).sum(axis=0)
    points = _Points(markers.labels, markers.descriptions, valid)
    points.n_frames = markers.n_frames
    other = "left" if side == "right" else "right"
    wanted, pelvis_map = resolve_marker_map(marker_map, side, joint_centres=joint_centres)
    other_wanted, _ = resolve_marker_map(marker_map, other, joint_centres=joint_centres)

    chosen: dict[str, str | tuple[str, ...]] = {}
    why: dict[str, str] = {}
    centres = set()
    missing = []
    pelvis = _pick_pelvis(points, pelvis_map)
    for point in POINTS:
        picked = _pick(points, wanted[point])
        if picked is not None and picked[1] == _HARRINGTON and pelvis is None:
            rest = list(wanted[point])
            picked = _pick(points, rest[rest.index(_HARRINGTON) + 1 :])
        if picked is None and point == "shoulder" and pelvis is not None:
            chosen[point] = _FROM_PELVIS
            why[point] = "no shoulder marker: on the pelvis' vertical axis (a lower-body set)"
        elif picked is None and point == "hip":
            keys = {k: c[0] for k, c in pelvis_map.items()}
            candidates = list(wanted[point])
            if _HARRINGTON in candidates:
                i = candidates.index(_HARRINGTON)
                parts = [
                    _wanted(candidates[:i]),
                    f"for Harrington et al. 2007 {_text(keys['rasi'])}, {_text(keys['lasi'])} "
                    f"and {_text(keys['sacrum'])} or {_text(keys['rpsi'])} + "
                    f"{_text(keys['lpsi'])}",
                    _wanted(candidates[i + 1 :]),
                ]
            else:
                parts = [_wanted(candidates)]
            missing.append(f"{side} hip ({', or '.join(part for part in parts if part)})")
        elif picked is None:
            missing.append(f"{side} {point} ({_wanted(wanted[point])})")
        elif picked[1] == _HARRINGTON:
            chosen[point] = _HARRINGTON
            why[point] = "Harrington et al. (2007) regression from the pelvis markers"
        else:
            names = tuple(points.names[i] for i in picked[0])
            chosen[point] = names[0] if len(names) == 1 else names
            why[point] = _why(picked[1], names)
            if isinstance(picked[1], Landmarks) and picked[1].centre:
                centres.add(point)
    optional: dict[tuple[str, str], str | tuple[str, ...]] = {}
    for s, point, candidates in [
        *((side, p, wanted[p]) for p in FOOT_POINTS),
        *((other, p, other_wanted[p]) for p in ("ankle", "mtp", *FOOT_POINTS)),
    ]:
        picked = _pick(points, [c for c in candidates if c != _HARRINGTON])
        if picked is not None:
            names = tuple(points.names[i] for i in picked[0])
            optional[(s, point)] = names[0] if len(names) == 1 else names
    lower = tuple(points.names[i] for i, x in enumerate(points.labels) if looks_lower_limb(x))
    return Selection(
        side=side,
        chosen=chosen,
        why=why,
        centres=frozenset(centres),
        pelvis=pelvis,
        optional=optional,
        missing=tuple(missing),
        notes=tuple(points.notes),
        passed=tuple(points.passed),
        index=MappingProxyType(dict(points.index)),
        lower_limb=lower,
        snippet=_snippet(side, chosen, pelvis, pelvis_map, points),
    )


def _text(candidate: str | Landmarks) -> str:
    return candidate.text if isinstance(candidate, Landmarks) else candidate


def _snippet(
    side: str,
    chosen: Mapping[str, str | tuple[str, ...]],
    pelvis: Mapping[str, str] | None,
    pelvis_map: Mapping[str, Sequence[str | Landmarks]],
    points: _Points,
) -> str:
    """A marker map of this side's points (TOML), ``"?"`` where the file's label is to be named.

    A point found keeps the file's label; a midpoint is ``{ mean = [...] }``; the hip is
    ``"harrington"`` with a ``[pelvis]`` table when the file has some pelvis marker.
    """

    def label(name: str) -> str:
        return points.labels[points.index[name]]

    def value(entry: str | tuple[str, ...] | None) -> str:
        if entry is None:
            return '"?"'
        if isinstance(entry, tuple):
            return "{ mean = [" + ", ".join(f'"{label(n)}"' for n in entry) + "] }"
        return f'"{label(entry)}"' if entry in points.index else f'"{entry}"'

    lines = [f"[{side}]"]
    found_pelvis = {}
    for key, candidates in pelvis_map.items():
        picked = _pick(points, candidates)
        if picked is not None:
            found_pelvis[key] = points.names[picked[0][0]]
    hip = chosen.get("hip")
    for point in POINTS:
        entry = chosen.get(point)
        if point == "hip" and hip is None and found_pelvis:
            entry = _HARRINGTON
        if point == "shoulder" and entry == _FROM_PELVIS:
            continue
        lines.append(f"{point} = {value(entry)}")
    if (hip == _HARRINGTON or (hip is None and found_pelvis)) and pelvis is None:
        lines.append("[pelvis]")
        for key in ("rasi", "lasi", "sacrum"):
            lines.append(f"{key} = {value(found_pelvis.get(key))}")
    elif hip == _HARRINGTON and pelvis is not None:
        lines.append("[pelvis]")
        lines.extend(f"{key} = {value(name)}" for key, name in pelvis.items())
    return "\n".join(lines)


def inline_snippet(snippet: str) -> str:
    """A marker map's TOML tables as inline tables, one line each, joined by ``" / "``.

    Parameters
    ----------
    snippet : str
        TOML of ``[table]`` headers and ``key = value`` lines (:attr:`Selection.snippet`).

    Returns
    -------
    str
        ``right = { mtp = "RTOE", … }``: each table a valid one-line TOML document.

    Examples
    --------
    >>> inline_snippet('[right]\\nmtp = "RTOE"\\nknee = "?"')
    'right = { mtp = "RTOE", knee = "?" }'
    """
    tables: list[tuple[str, list[str]]] = []
    for line in snippet.splitlines():
        if line.startswith("["):
            tables.append((line.strip("[]"), []))
        elif line.strip() and tables:
            tables[-1][1].append(line.strip())
    return " / ".join(f"{name} = {{ {', '.join(entries)} }}" for name, entries in tables)


def missing_advice(selection: Selection) -> str:
    """What to do when points are missing: the file's labels, its leg labels, a marker map.

    Parameters
    ----------
    selection : Selection
        From :func:`select_points`.

    Returns
    -------
    str
        One line: the file's labels, those that look like pelvis and leg markers, and a
        ``--marker-map`` file to fill in (``"?"`` where a label is to be named).

    Examples
    --------
    >>> markers = LabMarkers(np.arange(2.0), ("r knee 1",), np.ones((2, 1, 3)))
    >>> missing_advice(select_points(markers, side="right"))[:64]
    "the file's labels: r knee 1; those that look like leg and pelvis"
    """
    names = list(selection.index)
    shown = ", ".join(names[:_MAX_LISTED]) or "none"
    if len(names) > _MAX_LISTED:
        shown += f", … ({len(names) - _MAX_LISTED} more)"
    leg = ", ".join(selection.lower_limb) or "none"
    return (
        f"the file's labels: {shown}; those that look like leg and pelvis markers: {leg}; "
        f"name the points in a --marker-map file (TOML, a table a line): "
        f"{inline_snippet(selection.snippet)} ('inducedgait inspect FILE' shows what was found)"
    )


def _shoulder_from_pelvis(
    filled: Mapping[str, np.ndarray], pelvis: Mapping[str, str], lab: Mapping[str, np.ndarray]
) -> tuple[np.ndarray, str]:
    """A shoulder point for a lower-body marker set, and how it was placed.

    The HAT axis is taken as the pelvis' vertical axis through the hip: perpendicular to the
    inter-ASIS line and to the line from the sacrum (or PSIS midpoint) to the ASIS midpoint
    (the ISB pelvis frame's y axis). Its length is Winter's 0.288 of body height, the height
    estimated from the mean thigh + shank length (0.491 of it). The trunk is thereby assumed
    to move with the pelvis.
    """
    right, left = filled[pelvis["rasi"]], filled[pelvis["lasi"]]
    back = (
        filled[pelvis["sacrum"]]
        if "sacrum" in pelvis
        else (filled[pelvis["rpsi"]] + filled[pelvis["lpsi"]]) / 2
    )
    lateral = right - left
    forward = (right + left) / 2 - back
    up = np.cross(lateral, forward)
    with np.errstate(invalid="ignore", divide="ignore"):  # pelvis markers in one line: a gap
        up /= np.linalg.norm(up, axis=1, keepdims=True)
    leg = np.linalg.norm(lab["hip"] - lab["knee"], axis=1) + np.linalg.norm(
        lab["knee"] - lab["ankle"], axis=1
    )
    length = _HAT_PER_LEG * float(np.mean(leg))
    text = (
        f"shoulder ← no shoulder marker: {length:.3f} m up the pelvis' vertical axis from the "
        "hip (HAT length 0.288 of a body height estimated from the leg, Winter 2009; the trunk "
        "is assumed to move with the pelvis)"
    )
    return lab["hip"] + length * up, text


def lab_trial(
    markers: LabMarkers,
    plates: Sequence[Plate] = (),
    *,
    side: str = DEFAULTS.side,
    marker_map: str | os.PathLike[str] | Mapping[str, Any] | None = None,
    joint_centres: str = DEFAULTS.joint_centres,
    max_gap: int = DEFAULTS.max_gap,
    contact_threshold: float = DEFAULTS.contact_threshold,
    progression: str | None = None,
    start: float | None = None,
    end: float | None = None,
    plate_notes: Sequence[str] = (),
) -> Trial:
    """Turn lab markers and plates into the trial of one leg (sagittal frame, SI).

    Parameters
    ----------
    markers : LabMarkers
        The file's markers in metres, lab frame.
    plates : sequence of Plate, default ()
        Force plates in the same lab frame, force on the body or on the plate (the sign is
        found from the vertical component), at their own rate.
    side : {"right", "left"}, default "right"
        The leg to analyse.
    marker_map : str, path-like, mapping or None
        See :func:`resolve_marker_map`.
    joint_centres : {"lab", "markers"}, default "lab"
        The lab's joint centres where the file has them, or the markers alone
        (:data:`JOINT_CENTRES`).
    max_gap : int, default 10
        Longest marker gap filled, in frames (:func:`~inducedgait.io.gaps.fill_gaps`).
    contact_threshold : float, default 20.0
        A plate loads a foot where its vertical force exceeds this. Units: N.
    progression : str, optional
        The lab axis of progression (``"+x"``, ``"-y"``, …); detected when None.
    start, end : float, optional
        Keep only the frames with ``start <= time <= end``; then unfillable marker gaps inside
        are an error rather than trimmed off. Units: s.
    plate_notes : sequence of str, default ()
        The reader's notes about the plates (how many, their rate, which are unusable).

    Returns
    -------
    Trial
        Points of `side` in the sagittal frame (x forward, y up, ground at y = 0); with plates,
        that foot's ``grf`` (units: N), ``cop`` (units: m, NaN without contact), ``contact``
        and ``contact_state``; the file's ``body_mass``, ``height``, ``events`` and
        ``lab_moments`` of that side. ``notes`` say what was converted, filled, trimmed,
        rotated and assigned.

    Raises
    ------
    InputError
        For missing markers (one message naming every missing point and listing the file's
        labels), marker gaps that cannot be filled within a given interval or leave too few
        frames (one message naming every marker and frame range), an undetectable vertical or
        progression, a plate whose force is not vertical or whose CoP lies outside it, bad
        options, or a table that fails :func:`~inducedgait.io.table.trial_from_frame`.

    Examples
    --------
    A leg standing still on nothing (no plates), in a lab with z up, facing −y:

    >>> leg = {"RTOE": [0.0, -0.25, 0.03], "RANK": [0.0, -0.1, 0.08], "RKNE": [0.0, -0.12, 0.5],
    ...        "RHJC": [0.0, -0.1, 0.93], "RSHO": [0.0, -0.12, 1.5]}
    >>> positions = np.tile(np.array(list(leg.values())), (5, 1, 1))
    >>> markers = LabMarkers(np.arange(5) / 100.0, tuple(leg), positions, "stand.c3d")
    >>> trial = lab_trial(markers)
    >>> trial.points["mtp"][0]
    array([0.25, 0.03])
    >>> trial.notes[1].startswith("standing: the pelvis moves 0.00 m/s")
    True
    """
    source = markers.source
    if isinstance(max_gap, bool) or not isinstance(max_gap, int | np.integer) or max_gap < 0:
        raise InputError(f"max_gap must be a whole number of frames >= 0, got {max_gap!r}")
    if (
        isinstance(contact_threshold, bool)
        or not isinstance(contact_threshold, int | float | np.floating | np.integer)
        or not np.isfinite(contact_threshold)
        or contact_threshold < 0
    ):
        raise InputError(f"contact threshold must be >= 0 N, got {contact_threshold!r}")
    markers = _trim(markers, start, end)
    selection = select_points(
        markers, side=side, marker_map=marker_map, joint_centres=joint_centres
    )
    other = "left" if side == "right" else "right"
    chosen = dict(selection.chosen)
    pelvis = selection.pelvis
    if selection.missing:
        passed = (
            f"; in the file but without a valid sample: {', '.join(selection.passed)}"
            if selection.passed
            else ""
        )
        raise InputError(
            f"no marker for {'; '.join(selection.missing)}{passed}; {missing_advice(selection)}",
            file=source,
        )
    optional = dict(selection.optional)

    def group(candidate: str | tuple[str, ...]) -> tuple[str, ...]:
        return (candidate,) if isinstance(candidate, str) else candidate

    derived = (_HARRINGTON, _FROM_PELVIS)
    required_labels = {
        label for point, c in chosen.items() if c not in derived for label in group(c)
    }
    if (chosen["hip"] == _HARRINGTON or chosen["shoulder"] == _FROM_PELVIS) and pelvis:
        required_labels |= set(pelvis.values())
    optional_labels = {label for c in optional.values() for label in group(c)} - required_labels
    trajectories = {
        label: markers.positions[:, selection.index[label]]
        for label in sorted(required_labels | optional_labels)
    }
    gaps = fill_gaps(
        markers.time,
        trajectories,
        max_gap=int(max_gap),
        required=required_labels,
        source=source,
        frame_offset=markers.frame_offset,
        trim=start is None and end is None,
    )
    filled = {label: values[gaps.keep] for label, values in gaps.markers.items()}
    if gaps.first > 0 or gaps.stop < markers.n_frames:
        markers = markers.frames(gaps.first, gaps.stop, gaps.notes[0])
        gap_notes = gaps.notes[1:]
    else:
        gap_notes = gaps.notes
    time, offset = markers.time, markers.frame_offset
    if time.size < 2:
        raise InputError(
            f"{time.size} frame{'' if time.size == 1 else 's'} of markers: a trial needs at least "
            "2 (a one-frame static trial cannot be analysed; 'inducedgait inspect' lists it)",
            file=source,
        )

    def position(candidate: str | tuple[str, ...]) -> np.ndarray:
        return np.mean([filled[label] for label in group(candidate)], axis=0)

    lab = {point: position(c) for point, c in chosen.items() if c not in derived}

    def is_centre(point: str) -> bool:
        return point in selection.centres

    used = [
        f"{point} ← {_describe(c)}"
        for point, c in chosen.items()
        if c not in derived and not is_centre(point)
    ]
    from_centres = [f"{point} ← {_describe(c)}" for point, c in chosen.items() if is_centre(point)]
    if chosen["hip"] == _HARRINGTON:
        assert pelvis is not None
        sacrum = (
            filled[pelvis["sacrum"]]
            if "sacrum" in pelvis
            else (filled[pelvis["rpsi"]] + filled[pelvis["lpsi"]]) / 2
        )
        lab["hip"] = harrington_hip(
            filled[pelvis["rasi"]], filled[pelvis["lasi"]], sacrum, side=side
        )
        back = pelvis.get("sacrum") or f"{pelvis['rpsi']} + {pelvis['lpsi']}"
        used.insert(
            sum(entry.split(" ")[0] in ("mtp", "ankle", "knee") for entry in used),
            f"hip ← Harrington et al. (2007) from {pelvis['rasi']}, {pelvis['lasi']}, {back}",
        )
    if chosen["shoulder"] == _FROM_PELVIS:
        assert pelvis is not None
        lab["shoulder"], text = _shoulder_from_pelvis(filled, pelvis, lab)
        used.append(text)
    foot_lab = {
        (side, "ankle"): lab["ankle"],
        (side, "mtp"): lab["mtp"],
        **{key: position(c) for key, c in optional.items()},
    }
    if from_centres:
        notes = [
            f"{side} leg from the lab's joint centres ({', '.join(from_centres)}) and markers "
            f"({', '.join(used)}); --joint-centres markers for the markers alone"
        ]
    else:
        notes = [f"{side} leg from markers: {', '.join(used)}"]
    if selection.passed:
        notes.append(
            "in the file but without a valid sample, taken as absent: "
            f"{', '.join(selection.passed)}"
        )
    notes.extend(selection.notes)
    notes.extend(
        f"{side} {point} ← {_describe(chosen[point])}: {why}"
        for point, why in selection.why.items()
        if why.startswith("no metatarsal") or why.startswith("greater trochanter")
    )
    found_optional = [f"{s} {p} ← {_describe(c)}" for (s, p), c in optional.items()]
    if found_optional:
        notes.append(f"to tell the plates apart: {', '.join(found_optional)}")

    vertical = vertical_axis(lab["shoulder"] - lab["ankle"], source=source, time=time)
    i_up = "xyz".index(vertical[1])
    if progression is None:
        feet = [foot_lab[key] for key in foot_lab if key[1] in ("ankle", "mtp")]
        pointing = []
        for s in (side, other):
            back_point = foot_lab.get((s, "heel"), foot_lab.get((s, "ankle")))
            front_point = foot_lab.get((s, "toe"), foot_lab.get((s, "mtp")))
            if back_point is not None and front_point is not None:
                pointing.append(front_point - back_point)
        progression, how = progression_axis(
            time, lab["hip"], feet, pointing, vertical, source=source
        )
        notes.append(how)
    else:
        notes.append(f"progression axis {progression} given")
    rotation = sagittal_rotation(progression, vertical)
    notes.append(describe_rotation(progression, vertical))
    sagittal = {point: to_sagittal(values, rotation) for point, values in lab.items()}
    foot_sagittal = {key: to_sagittal(values, rotation) for key, values in foot_lab.items()}

    columns: dict[str, np.ndarray] = {"time": time}
    if plates:
        loads, plate_text, ground, ground_force = _plates(
            plates,
            time,
            i_up,
            rotation,
            foot_sagittal,
            side,
            other,
            contact_threshold,
            source,
            offset,
        )
        notes.extend(plate_notes)
        notes.extend(plate_text)
        load = loads[side]
    else:
        ground, ground_force = 0.0, None
        notes.extend(plate_notes)
        notes.append("no force plates: no ground reaction force; y = 0 is the lab's floor")
        load = None
    for point in POINTS:
        columns[f"{point}_x"] = sagittal[point][:, 0]
        columns[f"{point}_y"] = sagittal[point][:, 1] - ground
    if load is not None:
        columns["grf_x"] = load.force[:, 0]
        columns["grf_y"] = load.force[:, 1]
        columns["cop_x"] = load.cop[:, 0]
        columns["cop_y"] = load.cop[:, 1] - ground
        columns["contact"] = load.contact.astype(float)
    trial = trial_from_frame(pd.DataFrame(columns), source=source)
    rows = np.searchsorted(time, trial.time)  # the frames the table kept
    events = markers.events.get(side)
    return replace(
        trial,
        side=side,
        first_frame=offset + int(rows[0]),
        notes=(*markers.notes, *notes, *gap_notes, *trial.notes),
        contact_state=None if load is None else load.state,
        body_mass=markers.body_mass,
        height=markers.height,
        events=None if events is None else {kind: np.asarray(t) for kind, t in events.items()},
        lab_moments=dict(markers.lab_moments[side]) if side in markers.lab_moments else None,
        ground_force=None if ground_force is None else ground_force[rows],
        other_foot={
            point: (foot_sagittal[other, point][:, :2] - [0.0, ground])[rows]
            for point in ("ankle", "mtp")
            if (other, point) in foot_sagittal
        }
        or None,
        lengths_3d={
            name: np.linalg.norm(lab[distal] - lab[proximal], axis=1)[rows]
            for name, (proximal, distal) in ONE_LEG_POINTS.items()
        },
    )


def _trim(markers: LabMarkers, start: float | None, end: float | None) -> LabMarkers:
    """Keep the frames with start <= time <= end."""
    if start is None and end is None:
        return markers
    time = markers.time
    for name, value in (("start", start), ("end", end)):
        if value is not None and (
            isinstance(value, bool)
            or not isinstance(value, int | float | np.floating | np.integer)
            or not np.isfinite(value)
        ):
            raise InputError(f"{name} must be a time in s, got {value!r}", file=markers.source)
    low = -np.inf if start is None else float(start)
    high = np.inf if end is None else float(end)
    check_interval(start, end, time, markers.source)
    # Half a microsecond of slack: times printed with 6 decimals still select their frame.
    keep = np.flatnonzero((time >= low - 5e-7) & (time <= high + 5e-7))
    if keep.size == 0:
        wanted = (
            f"from {low:g} s"
            if end is None
            else f"up to {high:g} s"
            if start is None
            else f"between {low:g} s and {high:g} s"
        )
        raise InputError(
            f"no frame {wanted}; the trial spans {time[0]:.6g}–{time[-1]:.6g} s",
            file=markers.source,
        )
    first, last = int(keep[0]), int(keep[-1]) + 1
    return markers.frames(
        first,
        last,
        f"trimmed to frames {markers.frame_offset + first}–{markers.frame_offset + last - 1} "
        f"({time[first]:.6g}–{time[last - 1]:.6g} s)",
    )


def _plates(
    plates: Sequence[Plate],
    time: np.ndarray,
    i_up: int,
    rotation: np.ndarray,
    feet: dict[tuple[str, str], np.ndarray],
    side: str,
    other: str,
    contact_threshold: float,
    source: str,
    offset: int,
) -> tuple[dict, list[str], float]:
    """Plates at the frame rate, on the body, in the sagittal frame, assigned to the feet."""
    notes = []
    framed = []
    flipped = []
    for plate in plates:
        force = np.asarray(plate.force, dtype=np.float64)
        magnitude = np.linalg.norm(force, axis=1)
        loaded = magnitude > contact_threshold
        if loaded.any():
            mean_abs = np.abs(force[loaded]).mean(axis=0)
            i_main = int(np.argmax(mean_abs))
            if i_main != i_up:
                raise InputError(
                    f"{plate.name}: its force is mostly along lab {'xyz'[i_main]}, but the "
                    f"markers' vertical is lab {'xyz'[i_up]}: plate and marker frames disagree",
                    file=source,
                )
            if force[loaded, i_up].sum() < 0:
                plate = replace(plate, force=-force)
                flipped.append(plate.name)
        try:
            averaged = average_to_frames(plate, time, vertical=i_up)
        except InputError as err:
            raise InputError(err.message, file=source) from err
        framed.append(rotate_plate(averaged, rotation))
    if flipped:
        notes.append(
            f"{', '.join(flipped)}: the file gives the force on the plate (downwards); its "
            "negative, the force on the foot, is used"
        )

    heights = []
    for plate in framed:
        loaded = (plate.force[:, 1] > contact_threshold) & np.isfinite(plate.cop).all(axis=1)
        if plate.corners is not None:
            heights.append(float(np.mean(plate.corners[:, 1])))
        elif loaded.any():
            heights.append(float(np.median(plate.cop[loaded, 1])))
    ground = float(np.median(heights)) if heights else 0.0
    if heights and abs(ground) > 5e-4:
        notes.append(
            f"ground at y = 0: the plate surface is at {ground:+.4f} m in the lab, "
            f"{-ground:+.4f} m added to every y"
        )

    for plate in framed:
        if plate.corners is None:
            continue
        loaded = (plate.force[:, 1] > contact_threshold) & np.isfinite(plate.cop).all(axis=1)
        if not loaded.any():
            continue
        outside = outline_distance(plate.cop[loaded], plate.corners) < -_COP_OUTSIDE
        if outside.mean() > 0.5:
            raise InputError(
                f"{plate.name}: the centre of pressure lies outside the plate in "
                f"{100 * outside.mean():.0f} % of its loaded frames (calibration, ORIGIN, "
                "CORNERS or moment units wrong?)",
                file=source,
            )

    stacks = {}
    for s in (side, other):
        points = []
        ankle, mtp = feet.get((s, "ankle")), feet.get((s, "mtp"))
        heel, toe = feet.get((s, "heel")), feet.get((s, "toe"))
        if ankle is not None and mtp is not None:
            step = mtp - ankle
            points += [ankle, mtp]
            points.append(heel if heel is not None else ankle - _HEEL_BEHIND_ANKLE * step)
            points.append(toe if toe is not None else mtp + _TOE_AHEAD_OF_MTP * step)
        else:
            points += [p for p in (ankle, mtp, heel, toe) if p is not None]
        if points:
            stacks[s] = np.stack(points, axis=1)
    if other not in stacks:
        notes.append(
            f"no {other} foot markers: a plate under both feet cannot be told from one under "
            f"the {side} foot"
        )
    loads, assignment = assign_plates(
        framed, stacks, contact_threshold=contact_threshold, frame_offset=offset
    )
    notes.extend(assignment)
    # Every plate's vertical force on the body, summed: what the plates weigh (body mass).
    weighed = np.sum([np.nan_to_num(plate.force[:, 1]) for plate in framed], axis=0)
    return loads, notes, ground, weighed
