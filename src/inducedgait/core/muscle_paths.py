"""Sagittal muscle paths of OpenSim's gait10dof18musc model, and their moment arms.

Source of every number in this module: the right-leg muscles, joints and bodies of
``Models/Gait10dof18musc/gait10dof18musc.osim`` in the public repository
github.com/opensim-org/opensim-models (commit 0e6c823d847106e0195b730713d0534dea5fe98b; credits:
A. Seth, after Delp et al. 1990, IEEE Trans Biomed Eng 37:757, the knee of Yamaguchi & Zajac
1989, J Biomech 22:1; licence CC BY 3.0). Copied are the x, y of every path point (m, in its
body's frame; the z, out of the sagittal plane, is dropped: the model is planar, every joint
turns about z), the coordinate ranges of the conditional points, the knots of the knee's and
the moving points' splines, the joint offsets, and ``max_isometric_force`` (N, for the model's
75.16 kg). The model has no wrap objects. The code is this package's own.

The path's length ``L`` is the sum of the straight pieces between its active points. Its
moment arm at a joint is ``r = -dL/dq`` (OpenSim's definition), here by a central difference
of ``L`` over ±:data:`STEP` rad. OpenSim's coordinates ``q`` (hip flexion, knee angle, ankle
angle) each turn the child body about +z relative to its parent: counter-clockwise with
progression to the right, the sign of DESIGN §1, so ``r`` is the moment arm of this package
(moment of the proximal on the distal segment per N of tension): a plantarflexor, a knee flexor
and a hip extensor have negative arms.

The package's joint angle is the distal segment line's angle minus the proximal one's (foot
ankle→mtp, shank knee→ankle, thigh hip→knee, HAT hip→shoulder); :func:`model_coordinates`
turns it into the model's ``q`` with the angles of those lines in the model's bodies. The
pelvis keeps the angle to the HAT line that it has in the model's default pose (lumbar
extension 0; the line 5.5° behind the pelvis's vertical): a four-segment chain does not see
the pelvis tilt against the trunk, so a lumbar flexion or extension of the trial turns the
hip's arms by as much.

The geometry is scaled per body to the measured segments: femur by the thigh length over the
model's hip-knee distance, tibia by the shank length over 0.43 m, calcaneus (and the talus to
calcaneus offset) by the foot length over the model's ankle-mtp distance, and the pelvis by the
femur's factor (the chain has no pelvis width).

No published or OpenSim-produced table of this model's moment arms was found to check these
against: opensim-models' ``Pipelines/Gait10dof18musc/OutputReference`` (e.g. @ 0e6c823d,
a26e12cb) holds IK, ID, RRA and CMC results but no MuscleAnalysis ``*_MomentArm_*.sto`` or
``*_Length.sto``, nor do opensim-core's ``Applications/CMC/test`` and
``Applications/Analyze/test`` for this model. ``tests/test_muscle_paths.py`` checks every arm
against an independent formulation instead: the virtual work of a unit tension along the path's
pieces (for a piece across a pin joint, the perpendicular distance of its line from the joint
centre).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "GAIT10DOF18MUSC",
    "MODEL_MASS",
    "STEP",
    "MusclePath",
    "PathPoint",
    "model_coordinates",
    "model_lengths",
    "path_lengths",
    "path_moment_arms",
]

#: Half-width of the central difference of the path length. Units: rad. Small enough not to
#: straddle the quadriceps splines' knots at knee 0, 1.7e-4 and 3.5e-4 rad (1e-4 missed the
#: vasti's arm there by 2e-5 m), large enough for round-off of ~1e-10 m.
STEP = 1e-6
#: The model's total mass (sum of its 12 bodies in the .osim file). Units: kg.
MODEL_MASS = 75.1646
#: The bodies in chain order and the joint each turns at (its parent's joint).
BODIES = ("pelvis", "femur", "tibia", "calcn")
#: The model's coordinates, in order: the joint each turns.
COORDINATES = ("hip", "knee", "ankle")

# Joint geometry (gait10dof18musc.osim, right leg; m). Hip centre in the pelvis frame:
_HIP = (-0.0707, -0.0661)
# Knee: the tibia origin in the femur frame is a SimmSpline of knee_angle_r (rad) in x and y.
_KNEE_X = (
    (-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395)
    + (0.490178, 1.52146, 2.0944),
    (-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435)
    + (-0.005574, -0.005435, -0.00525),
)
_KNEE_Y = (
    (-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944),
    (-0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.395264, -0.396),
)
# The HAT line (hip to shoulder) in the pelvis frame at the model's default pose (lumbar
# extension 0): from the hip centre to the torso's R.Acromium marker through the back joint,
# both of the scaled subject01.osim of opensim-models' Pipelines/Gait10dof18musc/OutputReference
# (the generic model holds no markers; the pelvis is scaled uniformly there, by 1.02458).
_SHOULDER = (-0.103175 - 0.0248718, 0.0835033 + 0.426445)
_SUBJECT_HIP = (-0.0724378, -0.0677247)
# Ankle: the talus origin in the tibia frame; the calcaneus origin in the talus frame; the mtp
# (toes origin) in the calcaneus frame.
_ANKLE = (0.0, -0.43)
_CALCANEUS = (-0.04877, -0.04195)
_MTP = (0.1788, -0.002)

# The moving points of the quadriceps (tibia frame): SimmSplines of knee_angle_r.
_QUADRICEPS_KNOTS = (
    -2.0944,
    -1.99997,
    -1.5708,
    -1.45752,
    -1.39626,
    -1.0472,
    -0.698132,
    -0.526391,
    -0.349066,
) + (-0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944)
_RECTUS_X = (
    (0.0155805, 0.0179938, 0.0275081, 0.0296564, 0.0307615, 0.0365695, 0.0422074, 0.0450902)
    + (0.048391, 0.0534299, 0.0617576, 0.0617669, 0.0617762, 0.0633083, 0.066994, 0.0733035)
    + (0.0573481,)
)
_RECTUS_Y = (
    (0.0234116, 0.0237613, 0.0251141, 0.0252795, 0.0253146, 0.0249184, 0.0242373, 0.0238447)
    + (0.0234197, 0.0227644, 0.020984, 0.0209814, 0.0209788, 0.0205225, 0.0191754, 0.0159554)
    + (-0.0673774,)
)
_VASTI_X = (
    (0.0082733, 0.0106866, 0.0202042, 0.022353, 0.0234583, 0.0292715, 0.0349465, 0.037871)
    + (0.0412569, 0.0465287, 0.0554632, 0.0554735, 0.0554837, 0.0571717, 0.061272, 0.0684368)
    + (0.0648818,)
)
_VASTI_Y = (
    (0.025599, 0.0259487, 0.0273124, 0.0274796, 0.0275151, 0.0271363, 0.0265737, 0.0263073)
    + (0.0261187, 0.0260129, 0.0252923, 0.0252911, 0.0252898, 0.0250526, 0.0242191, 0.0218288)
    + (-0.0685706,)
)


@dataclass(frozen=True)
class PathPoint:
    """A point of a muscle path in one body's frame.

    Parameters
    ----------
    body : str
        One of :data:`BODIES`.
    location : tuple of float
        ``(x, y)`` in the body's frame (a fixed point). Units: m.
    moving : tuple, optional
        ``(knots, x_values, y_values)``: the point moves with the knee angle (knots in rad,
        values in m, cubic splines), as OpenSim's MovingPathPoint; ``location`` is then unused.
    active : tuple of (str, float, float), optional
        ``(coordinate, low, high)``: the point is on the path only while that model coordinate
        (:data:`COORDINATES`) lies within low … high, as OpenSim's ConditionalPathPoint.
        Units: rad.

    Examples
    --------
    >>> PathPoint("tibia", (-0.0024, -0.1533)).body
    'tibia'
    """

    body: str
    location: tuple[float, float]
    moving: tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]] | None = None
    active: tuple[str, float, float] | None = None


@dataclass(frozen=True)
class MusclePath:
    """A muscle of the model: its path and its maximum isometric force.

    Parameters
    ----------
    name : str
        The model's muscle name (e.g. ``"soleus_r"``).
    points : tuple of PathPoint
        From origin to insertion.
    max_isometric_force : float
        For the model's mass :data:`MODEL_MASS`. Units: N.

    Examples
    --------
    >>> GAIT10DOF18MUSC["soleus"].joints
    ('ankle',)
    """

    name: str
    points: tuple[PathPoint, ...]
    max_isometric_force: float

    @property
    def joints(self) -> tuple[str, ...]:
        """The joints between the origin's body and the insertion's, in chain order.

        Returns
        -------
        tuple of str

        Examples
        --------
        >>> GAIT10DOF18MUSC["hamstrings"].joints
        ('hip', 'knee')
        """
        first = BODIES.index(self.points[0].body)
        last = BODIES.index(self.points[-1].body)
        return COORDINATES[first:last]


def _knee_range(low: float, high: float) -> tuple[str, float, float]:
    return ("knee", low, high)


#: The nine right-leg muscles of gait10dof18musc (names: this package's; in brackets the
#: model's): path points (m) and max_isometric_force (N), from the .osim file.
GAIT10DOF18MUSC: dict[str, MusclePath] = {
    "iliopsoas": MusclePath(
        "iliopsoas_r",
        (
            PathPoint("pelvis", (-0.0647, 0.0887)),
            PathPoint("pelvis", (-0.0238, -0.057)),
            PathPoint("pelvis", (-0.0288, -0.0805), active=("hip", -1.5708, 0.785398)),
            PathPoint("femur", (0.0016, -0.0507)),
            PathPoint("femur", (-0.0188, -0.0597)),
        ),
        2342.0,
    ),
    "gluteus_maximus": MusclePath(
        "glut_max_r",
        (
            PathPoint("pelvis", (-0.1349, 0.0176)),
            PathPoint("pelvis", (-0.1376, -0.052)),
            PathPoint("femur", (-0.0426, -0.053)),
            PathPoint("femur", (-0.0156, -0.1016)),
        ),
        1944.0,
    ),
    "hamstrings": MusclePath(
        "hamstrings_r",
        (
            PathPoint("pelvis", (-0.12596, -0.10257)),
            PathPoint("tibia", (-0.0301, -0.036)),
            PathPoint("tibia", (-0.0234, -0.0563)),
        ),
        2700.0,
    ),
    "biceps_femoris_short_head": MusclePath(
        "bifemsh_r",
        (
            PathPoint("femur", (0.005, -0.2111)),
            PathPoint("tibia", (-0.0301, -0.036)),
            PathPoint("tibia", (-0.0234, -0.0563)),
        ),
        804.0,
    ),
    "rectus_femoris": MusclePath(
        "rect_fem_r",
        (
            PathPoint("pelvis", (-0.0295, -0.0311)),
            PathPoint("femur", (0.0334, -0.403), active=_knee_range(-2.61799, -1.45997)),
            PathPoint("tibia", (0.0, 0.0), moving=(_QUADRICEPS_KNOTS, _RECTUS_X, _RECTUS_Y)),
        ),
        1169.0,
    ),
    "vasti": MusclePath(
        "vasti_r",
        (
            PathPoint("femur", (0.029, -0.1924)),
            PathPoint("femur", (0.0335, -0.2084)),
            PathPoint("femur", (0.0343, -0.403), active=_knee_range(-2.61799, -1.42)),
            PathPoint("tibia", (0.0, 0.0), moving=(_QUADRICEPS_KNOTS, _VASTI_X, _VASTI_Y)),
        ),
        5000.0,
    ),
    "gastrocnemius": MusclePath(
        "gastroc_r",
        (
            PathPoint("femur", (-0.019, -0.3929)),
            PathPoint("femur", (-0.03, -0.4022), active=_knee_range(-0.785398, 0.174533)),
            PathPoint("calcn", (0.0, 0.031)),
        ),
        2500.0,
    ),
    "soleus": MusclePath(
        "soleus_r",
        (PathPoint("tibia", (-0.0024, -0.1533)), PathPoint("calcn", (0.0, 0.031))),
        5137.0,
    ),
    "tibialis_anterior": MusclePath(
        "tib_ant_r",
        (
            PathPoint("tibia", (0.0179, -0.1624)),
            PathPoint("tibia", (0.0329, -0.3951)),
            PathPoint("calcn", (0.1166, 0.0178)),
        ),
        3000.0,
    ),
}


def _spline(knots: tuple[float, ...], values: tuple[float, ...], x: np.ndarray) -> np.ndarray:
    """Cubic spline through the knots, end conditions of Forsythe, Malcolm & Moler (1977).

    SIMM's (and OpenSim's SimmSpline) interpolant: the third derivative at each end matches
    that of the cubic through the four end knots; two knots give the line, three a parabola
    (``numpy.polyfit`` through them). Outside the knots it continues the end pieces.
    """
    t = np.asarray(knots, dtype=float)
    y = np.asarray(values, dtype=float)
    n = t.size
    if n < 4:
        return np.polyval(np.polyfit(t, y, n - 1), x)
    h = np.diff(t)
    slope = np.diff(y) / h
    # Second derivatives s at the knots: the interior continuity rows and the FMM end rows.
    matrix = np.zeros((n, n))
    rhs = np.zeros(n)
    for i in range(1, n - 1):
        matrix[i, i - 1 : i + 2] = (h[i - 1], 2 * (h[i - 1] + h[i]), h[i])
        rhs[i] = 6 * (slope[i] - slope[i - 1])

    def third(k: slice) -> float:
        # y''' of the cubic through four knots: 6 × their third divided difference.
        first = np.diff(y[k]) / np.diff(t[k])
        second = np.diff(first) / (t[k][2:] - t[k][:-2])
        return 6 * float(np.diff(second)[0] / (t[k][3] - t[k][0]))

    # s[1] - s[0] = h0 · y''' at the start, s[n-1] - s[n-2] = h[n-2] · y''' at the end.
    matrix[0, :2] = (-1.0, 1.0)
    rhs[0] = h[0] * third(slice(0, 4))
    matrix[-1, -2:] = (-1.0, 1.0)
    rhs[-1] = h[-1] * third(slice(n - 4, n))
    s = np.linalg.solve(matrix, rhs)
    i = np.clip(np.searchsorted(t, x, side="right") - 1, 0, n - 2)
    a = t[i + 1] - x
    b = x - t[i]
    return (
        s[i] * a**3 / (6 * h[i])
        + s[i + 1] * b**3 / (6 * h[i])
        + (y[i] / h[i] - s[i] * h[i] / 6) * a
        + (y[i + 1] / h[i] - s[i + 1] * h[i] / 6) * b
    )


def _knee_centre(q_knee: np.ndarray) -> np.ndarray:
    """The tibia origin (knee centre) in the femur frame, shape (n, 2). Units: m."""
    return np.stack([_spline(*_KNEE_X, q_knee), _spline(*_KNEE_Y, q_knee)], axis=-1)


def model_lengths() -> dict[str, float]:
    """The model's segment lengths along this package's segment lines, at q = 0.

    Returns
    -------
    dict of str to float
        ``thigh`` (hip to knee centre), ``shank`` (knee to ankle) and ``foot`` (ankle to mtp).
        Units: m.

    Examples
    --------
    >>> {name: round(length, 3) for name, length in model_lengths().items()}
    {'thigh': 0.396, 'shank': 0.43, 'foot': 0.137}
    """
    knee = _knee_centre(np.zeros(1))[0]
    foot = np.add(_CALCANEUS, _MTP)
    return {
        "thigh": float(np.hypot(*knee)),
        "shank": float(np.hypot(*_ANKLE)),
        "foot": float(np.hypot(*foot)),
    }


def _line_angles(q_knee: np.ndarray) -> tuple[np.ndarray, float, float]:
    """Angles of the thigh, shank and foot lines in their own bodies' frames. Units: rad."""
    knee = _knee_centre(q_knee)
    foot = np.add(_CALCANEUS, _MTP)
    return (
        np.arctan2(knee[:, 1], knee[:, 0]),
        math.atan2(_ANKLE[1], _ANKLE[0]),
        math.atan2(foot[1], foot[0]),
    )


def _wrapped(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2 * np.pi) - np.pi


def model_coordinates(joint_angle: np.ndarray) -> np.ndarray:
    """The model's hip flexion, knee angle and ankle angle from this package's joint angles.

    Parameters
    ----------
    joint_angle : ndarray, shape (n_frames, 3)
        Hip, knee and ankle angles: the distal segment line's angle minus the proximal one's
        (thigh − HAT, shank − thigh, foot − shank). Units: rad, + counter-clockwise.
        Where the HAT line is 5.5° behind the pelvis's vertical, as in the model's default pose
        (module docstring).

    Returns
    -------
    ndarray, shape (n_frames, 3)
        ``hip_flexion, knee_angle, ankle_angle`` of gait10dof18musc (0 in its upright pose;
        hip flexion, knee extension, ankle dorsiflexion positive), within −π … π. Units: rad.

    Examples
    --------
    >>> upright = np.array([[-np.pi, 0.0, np.pi / 2 - 0.3259]])  # thigh down, foot forward
    >>> np.round(np.degrees(model_coordinates(upright)), 1)  # hip: 5.5° HAT, 0.65° femur
    array([[ 6.1, -0.6,  0. ]])
    """
    hip, knee, ankle = joint_angle[:, 0], joint_angle[:, 1], joint_angle[:, 2]
    q_knee = _wrapped(knee)
    for _ in range(8):  # the thigh line turns a little with the knee centre (fixed point)
        thigh, shank, foot = _line_angles(q_knee)
        q_knee = _wrapped(knee - shank + thigh)
    thigh, shank, foot = _line_angles(q_knee)
    hat = math.atan2(_SHOULDER[1] - _SUBJECT_HIP[1], _SHOULDER[0] - _SUBJECT_HIP[0])
    q_hip = _wrapped(hip + hat - thigh)
    q_ankle = _wrapped(ankle + shank - foot)
    return np.stack([q_hip, q_knee, q_ankle], axis=1)


def _rotation(angle: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def path_lengths(
    q: np.ndarray, scale: dict[str, float], muscles: tuple[str, ...] | None = None
) -> np.ndarray:
    """Path lengths of the model's muscles at the model's coordinates.

    Parameters
    ----------
    q : ndarray, shape (n, 3)
        ``hip_flexion, knee_angle, ankle_angle`` (:func:`model_coordinates`). Units: rad.
    scale : dict of str to float
        Scale factor of each body (``pelvis, femur, tibia, calcn``). Units: 1.
    muscles : tuple of str, optional
        Names in :data:`GAIT10DOF18MUSC`; default all.

    Returns
    -------
    ndarray, shape (n, n_muscles)
        Units: m.

    Examples
    --------
    >>> ones = dict.fromkeys(BODIES, 1.0)
    >>> float(path_lengths(np.zeros((1, 3)), ones, ("soleus",))[0, 0].round(4))
    0.2914
    """
    names = tuple(GAIT10DOF18MUSC) if muscles is None else muscles
    # Each body's rotation and origin in the pelvis frame (the lengths do not depend on it).
    turn = {
        "pelvis": np.zeros(q.shape[0]),
        "femur": q[:, 0],
        "tibia": q[:, 0] + q[:, 1],
        "calcn": q[:, 0] + q[:, 1] + q[:, 2],
    }
    rotation = {body: _rotation(angle) for body, angle in turn.items()}
    origin = {"pelvis": np.zeros((q.shape[0], 2))}
    origin["femur"] = np.broadcast_to(np.multiply(scale["pelvis"], _HIP), (q.shape[0], 2))
    knee = scale["femur"] * _knee_centre(q[:, 1])
    origin["tibia"] = origin["femur"] + np.einsum("nij,nj->ni", rotation["femur"], knee)
    ankle = origin["tibia"] + rotation["tibia"] @ (scale["tibia"] * np.asarray(_ANKLE))
    origin["calcn"] = ankle + rotation["calcn"] @ (scale["calcn"] * np.asarray(_CALCANEUS))
    coordinate = dict(zip(COORDINATES, q.T, strict=True))
    lengths = np.zeros((q.shape[0], len(names)))
    for m, name in enumerate(names):
        previous = None
        for point in GAIT10DOF18MUSC[name].points:
            if point.moving is None:
                local = np.broadcast_to(np.asarray(point.location), (q.shape[0], 2))
            else:
                knots, x, y = point.moving
                local = np.stack([_spline(knots, x, q[:, 1]), _spline(knots, y, q[:, 1])], -1)
            where = origin[point.body] + np.einsum(
                "nij,nj->ni", rotation[point.body], scale[point.body] * local
            )
            if previous is None:
                previous = where
                continue
            on = np.ones(q.shape[0], dtype=bool)
            if point.active is not None:
                name_q, low, high = point.active
                on = (coordinate[name_q] >= low) & (coordinate[name_q] <= high)
            lengths[:, m] += np.where(on, np.hypot(*(where - previous).T), 0.0)
            previous = np.where(on[:, None], where, previous)
    return lengths


def path_moment_arms(
    joint_angle: np.ndarray, scale: dict[str, float], muscles: tuple[str, ...] | None = None
) -> np.ndarray:
    """Moment arms ``r = -dL/dq`` of the model's muscles at this package's joint angles.

    Parameters
    ----------
    joint_angle : ndarray, shape (n_frames, 3)
        Hip, knee and ankle angles as :func:`model_coordinates` takes them. Units: rad.
    scale : dict of str to float
        Scale factor of each body (``pelvis, femur, tibia, calcn``). Units: 1.
    muscles : tuple of str, optional
        Names in :data:`GAIT10DOF18MUSC`; default all.

    Returns
    -------
    ndarray, shape (n_frames, 3, n_muscles)
        At the hip, knee and ankle (0 at a joint the path does not cross), DESIGN §1 signs:
        the moment of the proximal on the distal segment per N of tension. Units: m.

    Examples
    --------
    >>> ones = dict.fromkeys(BODIES, 1.0)
    >>> upright = np.array([[-np.pi, 0.0, np.pi / 2 - 0.3259]])
    >>> arms = path_moment_arms(upright, ones, ("soleus", "vasti"))
    >>> np.round(100 * arms[0], 1).tolist()  # cm at hip, knee, ankle
    [[0.0, 0.0], [0.0, 4.9], [-4.6, 0.0]]
    """
    names = tuple(GAIT10DOF18MUSC) if muscles is None else muscles
    q = model_coordinates(joint_angle)
    n = q.shape[0]
    shifted = []
    for j in range(3):
        step = np.zeros(3)
        step[j] = STEP
        shifted += [q + step, q - step]
    lengths = path_lengths(np.concatenate(shifted), scale, names).reshape(6, n, len(names))
    arms = -(lengths[0::2] - lengths[1::2]) / (2 * STEP)  # (3, n, n_muscles)
    spans = np.array(
        [[joint in GAIT10DOF18MUSC[name].joints for name in names] for joint in COORDINATES]
    )
    return np.where(spans[None], arms.transpose(1, 0, 2), 0.0)
