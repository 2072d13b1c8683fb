"""From the 3-D lab frame to the sagittal frame of DESIGN §1: x forward, y up.

A lab frame (C3D, TRC) has its axes wherever the lab put them: C3D labs usually have +z up and
walk along ±x or ±y, OpenSim's ground has +y up. The functions here find the lab's vertical axis
and the direction of progression, each snapped to the nearest lab axis (``"+x"``, ``"-y"``, …),
and build the proper rotation that takes lab vectors to ``(forward, up, right)``: the sagittal x
and y of DESIGN §1, and z = x × y, which points to the subject's right (out of the page when
the subject walks to the right).

How the direction of progression is found, in this order:

1. **Over ground**: the pelvis (or hip) moves, net, at least ``min_speed`` (0.3 m/s) over the
   trial; progression is its horizontal displacement.
2. **Treadmill**: the pelvis stays, but the feet move backwards while they are down. The median
   horizontal velocity of the feet over the frames where each foot is in the lower half of its
   height range is dominated by stance; on a belt it is the belt velocity, at least
   ``min_speed`` backwards. Progression is against it.
3. **Standing**: neither moves; the feet point forward (heel or ankle → toe).

All functions are pure numpy and leave their arguments alone.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .gaps import held_in

__all__ = [
    "AXES",
    "axis_vector",
    "describe_rotation",
    "progression_axis",
    "sagittal_rotation",
    "to_sagittal",
    "vertical_axis",
]

#: The six lab axes a direction can be snapped to.
AXES = ("+x", "-x", "+y", "-y", "+z", "-z")

#: A detected direction may lie this far off the lab axis it is snapped to before it is an
#: error (a lab whose walkway is diagonal to its axes). Units: degrees.
_MAX_OFF_AXIS = 30.0
#: Shortest shoulder − ankle that tells the vertical. Units: m.
_MIN_UP = 0.3


def axis_vector(axis: str) -> np.ndarray:
    """The unit vector of a lab axis.

    Parameters
    ----------
    axis : str
        One of :data:`AXES`, e.g. ``"-y"``.

    Returns
    -------
    ndarray, shape (3,)
        The unit vector in lab coordinates. Units: 1.

    Raises
    ------
    InputError
        If `axis` is not one of :data:`AXES`.

    Examples
    --------
    >>> axis_vector("-y")
    array([ 0., -1.,  0.])
    """
    if axis not in AXES:
        raise InputError(f"axis must be one of {', '.join(AXES)}, got {axis!r}")
    vector = np.zeros(3)
    vector["xyz".index(axis[1])] = 1.0 if axis[0] == "+" else -1.0
    return vector


def _snap(direction: np.ndarray, candidates: tuple[int, ...]) -> tuple[str, float]:
    """The lab axis (among the `candidates` indices) nearest to a direction, and the angle off."""
    direction = direction / np.linalg.norm(direction)
    i_axis = max(candidates, key=lambda i: abs(direction[i]))
    sign = "+" if direction[i_axis] > 0 else "-"
    off = float(np.degrees(np.arccos(min(1.0, abs(direction[i_axis])))))
    return f"{sign}{'xyz'[i_axis]}", off


def vertical_axis(
    up: np.ndarray, *, source: str = "<markers>", time: np.ndarray | None = None
) -> str:
    """The lab axis that points up, from vectors that point up in each frame.

    Parameters
    ----------
    up : ndarray, shape (n_frames, 3)
        A vector that points roughly upwards, e.g. shoulder − ankle; NaN frames are ignored.
        Units: m.
    source : str, default ``"<markers>"``
        The file, for messages.
    time : ndarray, shape (n_frames,), optional
        Frame times, for a refusal to say in which frames the vector is too short or off the
        axes. Units: s.

    Returns
    -------
    str
        One of :data:`AXES`, e.g. ``"+z"``.

    Raises
    ------
    InputError
        If the median vector is shorter than 0.3 m, or lies more than 30° off every lab axis.

    Examples
    --------
    >>> vertical_axis(np.array([[0.1, 0.05, 1.2], [0.12, 0.0, 1.25]]))
    '+z'
    """
    up = np.asarray(up, dtype=np.float64)
    median = np.nanmedian(up[np.isfinite(up).all(axis=1)], axis=0)
    length = float(np.linalg.norm(median))
    frames = np.linalg.norm(up, axis=1)
    if not np.isfinite(length) or length < _MIN_UP:
        short = frames < _MIN_UP
        valid = int(np.count_nonzero(np.isfinite(frames)))
        if time is None:
            where = ""
        elif 2 * np.count_nonzero(short) >= valid:
            where = f"; shorter than {_MIN_UP:g} m {held_in(short, time)}"
        else:
            where = (
                f"; longer in {valid - np.count_nonzero(short)} of {valid} frames, but pointing "
                "every way (their median cancels)"
            )
        raise InputError(
            f"cannot tell the lab's vertical axis: shoulder − ankle is {length:.3g} m long "
            f"in the median frame (x, y, z {', '.join(f'{v:.3g}' for v in median)} m){where}, "
            "where a person's is about a metre: points in another unit than the file states, "
            "image or 2-D coordinates, or the wrong markers (--marker-map names others)?",
            file=source,
        )
    axis, off = _snap(median, (0, 1, 2))
    if off > _MAX_OFF_AXIS:
        # A frame's vector is off every axis where its largest component is below cos 30°.
        aside = np.max(np.abs(up), axis=1) < np.cos(np.radians(_MAX_OFF_AXIS)) * frames
        where = "" if time is None else f", {held_in(aside, time)}"
        raise InputError(
            f"cannot tell the lab's vertical axis: shoulder − ankle points {off:.0f}° away from "
            f"the nearest lab axis ({axis}) in the median frame; more than {_MAX_OFF_AXIS:g}° "
            f"off every axis{where}: the wrong markers (--marker-map names others)?",
            file=source,
        )
    return axis


def progression_axis(
    time: np.ndarray,
    pelvis: np.ndarray,
    feet: list[np.ndarray],
    pointing: list[np.ndarray],
    vertical: str,
    *,
    min_speed: float = 0.3,
    source: str = "<markers>",
) -> tuple[str, str]:
    """The lab axis of the direction of progression, and how it was found.

    Parameters
    ----------
    time : ndarray, shape (n_frames,)
        Frame times. Units: s.
    pelvis : ndarray, shape (n_frames, 3)
        A pelvis or hip point, gaps filled. Units: m.
    feet : list of ndarray, shape (n_frames, 3)
        A point on each foot (ankle or mtp); NaN frames are ignored. Units: m.
    pointing : list of ndarray, shape (n_frames, 3)
        For each foot, a vector from its heel (or ankle) to its toe (or mtp). Units: m.
    vertical : str
        The lab's up axis, from :func:`vertical_axis`.
    min_speed : float, default 0.3
        Slowest net pelvis speed that counts as walking over ground, and slowest belt speed
        that counts as a treadmill. Units: m/s.
    source : str, default ``"<markers>"``
        The file, for messages.

    Returns
    -------
    axis : str
        One of the two horizontal lab axes with a sign, e.g. ``"-y"``.
    how : str
        The cue and its size, for the notes, e.g. ``"the pelvis moves 1.20 m/s (0° off the
        axis)"``.

    Raises
    ------
    InputError
        If the progression lies more than 30° off the horizontal lab axes, or nothing moves and
        the feet do not point anywhere.

    Notes
    -----
    The three cues (over ground, treadmill, standing) are in the module docstring.

    Examples
    --------
    >>> t = np.arange(5) / 10.0
    >>> pelvis = np.column_stack([np.zeros(5), -1.2 * t, np.full(5, 0.95)])
    >>> foot = pelvis * [1.0, 1.0, 0.0]
    >>> pointing = np.tile([0.0, -0.15, 0.0], (5, 1))
    >>> progression_axis(t, pelvis, [foot], [pointing], "+z")
    ('-y', 'the pelvis moves 1.20 m/s over ground (0° off the axis)')
    """
    time = np.asarray(time, dtype=np.float64)
    i_up = "xyz".index(vertical[1])
    horizontal = tuple(i for i in range(3) if i != i_up)
    flat = np.ones(3)
    flat[i_up] = 0.0
    duration = float(time[-1] - time[0])

    moved = (np.asarray(pelvis[-1]) - np.asarray(pelvis[0])) * flat
    speed = float(np.linalg.norm(moved)) / duration if duration > 0 else 0.0
    if speed >= min_speed:
        return _checked(moved, horizontal, f"the pelvis moves {speed:.2f} m/s over ground", source)

    velocities = []
    for foot in feet:
        foot = np.asarray(foot, dtype=np.float64)
        velocity = np.gradient(foot, time, axis=0)
        height = foot[:, i_up]
        low = np.isfinite(velocity).all(axis=1) & (height <= np.nanmedian(height))
        velocities.append(velocity[low] * flat)
    pooled = np.concatenate(velocities) if velocities else np.empty((0, 3))
    belt = np.median(pooled, axis=0) if len(pooled) else np.zeros(3)
    belt_speed = float(np.linalg.norm(belt))
    if belt_speed >= min_speed:
        return _checked(
            -belt,
            horizontal,
            f"treadmill: the pelvis moves {speed:.2f} m/s, the feet move backwards at "
            f"{belt_speed:.2f} m/s while down",
            source,
        )

    vectors = np.concatenate([np.asarray(p, dtype=np.float64) * flat for p in pointing])
    vectors = vectors[np.isfinite(vectors).all(axis=1)]
    forward = np.median(vectors, axis=0) if len(vectors) else np.zeros(3)
    if float(np.linalg.norm(forward)) < 0.03:
        raise InputError(
            f"cannot tell the direction of progression: the pelvis moves {speed:.2f} m/s, the "
            f"feet {belt_speed:.2f} m/s, and the feet do not point anywhere; give the "
            "progression axis (e.g. progression='+x')",
            file=source,
        )
    return _checked(
        forward,
        horizontal,
        f"standing: the pelvis moves {speed:.2f} m/s, the feet {belt_speed:.2f} m/s; "
        "from the direction the feet point",
        source,
    )


def _checked(
    direction: np.ndarray, horizontal: tuple[int, ...], how: str, source: str
) -> tuple[str, str]:
    """Snap a horizontal direction to a lab axis; raise if it lies too far off."""
    axis, off = _snap(direction, horizontal)
    if off > _MAX_OFF_AXIS:
        raise InputError(
            f"the direction of progression lies {off:.0f}° off the nearest lab axis ({axis}): "
            f"{how}; only walks along a lab axis are rotated",
            file=source,
        )
    return axis, f"{how} ({off:.0f}° off the axis)"


def sagittal_rotation(progression: str, vertical: str) -> np.ndarray:
    """The rotation from lab coordinates to (forward, up, right).

    Parameters
    ----------
    progression : str
        The lab axis of the direction of progression, e.g. ``"-y"``.
    vertical : str
        The lab axis pointing up, e.g. ``"+z"``; not along `progression`.

    Returns
    -------
    ndarray, shape (3, 3)
        Proper rotation matrix ``R`` (det +1) whose rows are the forward, up and right unit
        vectors in lab coordinates: ``R @ v_lab`` is ``v`` in the sagittal frame. Units: 1.

    Raises
    ------
    InputError
        If an axis is unknown, or both are along the same lab axis.

    Examples
    --------
    >>> sagittal_rotation("-y", "+z")
    array([[ 0., -1.,  0.],
           [ 0.,  0.,  1.],
           [-1.,  0.,  0.]])
    """
    forward, up = axis_vector(progression), axis_vector(vertical)
    if progression[1] == vertical[1]:
        raise InputError(f"progression {progression} and vertical {vertical} are the same axis")
    return np.array([forward, up, np.cross(forward, up)]) + 0.0


def to_sagittal(vectors: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """Express lab vectors or points in the sagittal frame.

    Parameters
    ----------
    vectors : ndarray, shape (..., 3)
        Lab coordinates. Not modified. Units: any (m, N, …).
    rotation : ndarray, shape (3, 3)
        From :func:`sagittal_rotation`. Units: 1.

    Returns
    -------
    ndarray, shape (..., 3)
        ``(forward, up, right)`` components, a new array. Units: as given.

    Examples
    --------
    >>> to_sagittal(np.array([0.1, -2.0, 0.9]), sagittal_rotation("-y", "+z"))
    array([ 2. ,  0.9, -0.1])
    """
    return np.asarray(vectors, dtype=np.float64) @ np.asarray(rotation).T


def describe_rotation(progression: str, vertical: str) -> str:
    """The rotation in words, for ``Trial.notes``.

    Parameters
    ----------
    progression : str
        The lab axis of the direction of progression.
    vertical : str
        The lab axis pointing up.

    Returns
    -------
    str
        E.g. ``"progression along -y of the lab, vertical +z: rotated to x = lab -y, y = lab
        +z (z = lab -x, to the right)"``, or that no rotation was needed.

    Examples
    --------
    >>> describe_rotation("+x", "+y")
    'progression along +x of the lab, vertical +y: the lab is already x forward, y up'
    """
    head = f"progression along {progression} of the lab, vertical {vertical}"
    if (progression, vertical) == ("+x", "+y"):
        return f"{head}: the lab is already x forward, y up"
    right = sagittal_rotation(progression, vertical)[2]
    i_right = int(np.argmax(np.abs(right)))
    lateral = f"{'+' if right[i_right] > 0 else '-'}{'xyz'[i_right]}"
    return (
        f"{head}: rotated to x = lab {progression}, y = lab {vertical} "
        f"(z = lab {lateral}, to the right)"
    )
