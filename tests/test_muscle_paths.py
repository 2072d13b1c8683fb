"""Muscle paths of gait10dof18musc: splines, joint-angle mapping, moment arms and their signs."""

import itertools
import math

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from inducedgait.core import muscle_paths
from inducedgait.core.muscle_paths import (
    BODIES,
    GAIT10DOF18MUSC,
    model_coordinates,
    path_lengths,
    path_moment_arms,
)

ONES = dict.fromkeys(BODIES, 1.0)
#: Walking ranges of the model's coordinates (rad): hip −20…+35°, knee −65…0°, ankle −20…+15°.
RANGES = ((-0.35, 0.6), (-1.13, 0.0), (-0.35, 0.26))


def package_angles(q):
    """This package's joint angles for the model's coordinates, by the line angles directly."""
    knee = np.stack(
        [muscle_paths._spline(*muscle_paths._KNEE_X, q[:, 1]),
         muscle_paths._spline(*muscle_paths._KNEE_Y, q[:, 1])],
        axis=1,
    )  # fmt: skip
    thigh = np.arctan2(knee[:, 1], knee[:, 0])
    foot = math.atan2(*np.add(muscle_paths._CALCANEUS, muscle_paths._MTP)[::-1])
    shoulder = np.subtract(muscle_paths._SHOULDER, muscle_paths._SUBJECT_HIP)
    hat = math.atan2(shoulder[1], shoulder[0])
    # Pelvis at 0: thigh line q_hip + thigh, shank q_hip + q_knee − 90°, foot + q_ankle more.
    return np.stack(
        [q[:, 0] + thigh - hat, q[:, 1] - np.pi / 2 - thigh, q[:, 2] + foot + np.pi / 2], axis=1
    )


def random_postures(n, seed=0):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(low, high, n) for low, high in RANGES])


def test_the_spline_reproduces_a_cubic_as_its_end_conditions_promise():
    # Forsythe, Malcolm & Moler's end conditions match the end cubics' third derivatives, so a
    # cubic through the knots comes back exactly (a natural spline would not).
    knots = np.array([-2.0, -1.1, -0.4, 0.3, 0.35, 1.2, 2.0])
    cubic = np.polynomial.Polynomial([0.01, -0.02, 0.003, 0.004])
    x = np.linspace(-2.0, 2.0, 41)
    assert_allclose(muscle_paths._spline(knots, cubic(knots), x), cubic(x), atol=1e-14)


def test_the_mapping_inverts_the_line_angles():
    q = random_postures(200)
    # The knee's fixed point converges to round-off within its eight steps.
    assert_allclose(model_coordinates(package_angles(q)), q, atol=1e-9)


def test_the_mapping_gives_opensims_inverse_kinematics_on_its_own_walk(shared_data):
    # right.csv holds the forward kinematics of the scaled model at the IK coordinates.
    trial = pd.read_csv(shared_data / "right.csv")
    ik = pd.read_csv(shared_data / "raw" / "subject01_walk_IK.mot", sep=r"\s+", skiprows=10)

    def line(a, b):
        return np.arctan2(trial[f"{b}_y"] - trial[f"{a}_y"], trial[f"{b}_x"] - trial[f"{a}_x"])

    thigh, shank, foot = line("hip", "knee"), line("knee", "ankle"), line("ankle", "mtp")
    # The pelvis as the HAT, at its default-pose angle to the HAT line: the trial's trunk leans
    # 14-26° on it (lumbar extension), which a four-segment chain cannot see.
    shoulder = np.subtract(muscle_paths._SHOULDER, muscle_paths._SUBJECT_HIP)
    pelvis = np.radians(ik["pelvis_tilt"]) + math.atan2(shoulder[1], shoulder[0])
    q = np.degrees(model_coordinates(np.stack([thigh - pelvis, shank - thigh, foot - shank], 1)))
    assert_allclose(q[:, 1], ik["knee_angle_r"], atol=1e-3)  # the IK file's 8 digits
    # The subject's foot is scaled apart in x and y: its ankle-mtp line turns by the angle
    # between the scaled model's talus->calcaneus->mtp offsets (subject01.osim) and these.
    generic = math.atan2(-0.04195 - 0.002, -0.04877 + 0.1788)
    scaled = math.atan2(-0.0467315 - 0.00205416, -0.0543288 + 0.183642)
    assert_allclose(q[:, 2], ik["ankle_angle_r"] + math.degrees(scaled - generic), atol=1e-3)
    # The hip: the pelvis's scale leaves the line angles as they are (uniform, 1.02458).
    assert_allclose(q[:, 0], ik["hip_flexion_r"], atol=0.05)


def test_moment_arms_are_the_perpendicular_distance_of_the_last_piece_across_the_ankle():
    # An independent formulation: the tension pulls the insertion on the calcaneus toward the
    # path's previous point; its moment about the ankle per N is (p - ankle) x u.
    q = random_postures(50, seed=1)
    arms = path_moment_arms(package_angles(q), ONES, ("soleus", "tibialis_anterior"))
    for k, (name, before) in enumerate((("soleus", 0), ("tibialis_anterior", 1))):
        points = GAIT10DOF18MUSC[name].points
        for i in range(q.shape[0]):
            hip, knee, ankle = q[i]

            def turn(angle, v):
                c, s = math.cos(angle), math.sin(angle)
                return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])

            # Tibia frame at the knee (its own origin, turned by hip + knee); calcaneus below.
            shank = hip + knee
            ankle_centre = turn(shank, muscle_paths._ANKLE)
            calcn = ankle_centre + turn(shank + ankle, muscle_paths._CALCANEUS)
            insertion = calcn + turn(shank + ankle, points[-1].location)
            previous = turn(shank, points[before].location)
            u = (previous - insertion) / np.linalg.norm(previous - insertion)
            r = insertion - ankle_centre
            # Central differences of ±1e-6 rad: round-off ~ 1e-16 L / h ~ 1e-10 m.
            assert_allclose(arms[i, 2, k], r[0] * u[1] - r[1] * u[0], atol=1e-9)


def _turn(angle, v):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def _cross(w):
    """ẑ × w in the plane."""
    return np.array([-w[1], w[0]])


def _points_and_their_motion(path, q):
    """The active path points at the model's coordinates q (pelvis fixed at 0) and ∂P/∂q.

    Each body's frame from the joint offsets of the .osim file: femur at the hip centre turned
    by q_hip; tibia at the knee's moving centre t(q_knee) in the femur frame, turned by q_hip +
    q_knee; calcaneus at the ankle (talus origin) and its offset, turned by the ankle too. A
    point on a body distal to a joint moves, as that joint's coordinate turns, about the
    joint's centre: ∂P/∂q = ẑ × (P − centre), plus at the knee the drift of the tibia's origin
    R(q_hip) t'(q_knee), and a moving point's drift in its tibia frame.
    """
    hip_q, knee_q, ankle_q = q
    h = 1e-6  # central differences of the knee's splines only: error ~ h² t''' ~ 1e-13 m
    grid = np.array([knee_q - h, knee_q, knee_q + h])
    centre = muscle_paths._knee_centre(grid)
    hip = np.array(muscle_paths._HIP)
    tibia = hip + _turn(hip_q, centre[1])
    drift = _turn(hip_q, (centre[2] - centre[0]) / (2 * h))
    shank = hip_q + knee_q
    ankle = tibia + _turn(shank, muscle_paths._ANKLE)
    calcaneus = ankle + _turn(shank + ankle_q, muscle_paths._CALCANEUS)
    found = []
    for point in path.points:
        if point.active is not None:
            name, low, high = point.active
            if not low <= q[muscle_paths.COORDINATES.index(name)] <= high:
                continue
        motion = np.zeros((3, 2))
        if point.body == "pelvis":
            position = np.array(point.location)
        elif point.body == "femur":
            position = hip + _turn(hip_q, point.location)
        elif point.body == "tibia":
            local = np.array(point.location)
            if point.moving is not None:
                knots, xs, ys = point.moving
                xy = np.stack([muscle_paths._spline(knots, v, grid) for v in (xs, ys)], 1)
                local = xy[1]
                motion[1] += _turn(shank, (xy[2] - xy[0]) / (2 * h))
            position = tibia + _turn(shank, local)
        else:
            position = calcaneus + _turn(shank + ankle_q, point.location)
            motion[2] = _cross(position - ankle)
        if point.body in ("tibia", "calcn"):
            motion[1] += drift + _cross(position - tibia)
        if point.body != "pelvis":
            motion[0] = _cross(position - hip)
        found.append((position, motion))
    return found


#: Sample postures (deg: hip flexion, knee angle, ankle angle): upright, the walking ranges'
#: ends and middles.
SAMPLE_ANGLES = [
    (hip, knee, ankle)
    for hip in (-20.0, 0.0, 15.0, 35.0)
    for knee in (-65.0, -40.0, -15.0, 0.0)
    for ankle in (-20.0, 0.0, 15.0)
]


def test_every_moment_arm_is_the_moment_of_the_tension_about_the_joint_centre():
    # The model's own moment-arm tables (OpenSim MuscleAnalysis output) were not found (the
    # README's muscles section says where we looked). An independent formulation instead: the
    # virtual work of a unit tension along the path, -dL/dq = -Σ û_k · (∂P_k+1/∂q - ∂P_k/∂q)
    # over its straight pieces (û_k along piece k); for a piece across a pin joint the moment
    # of the tension about the joint centre, (P - centre) × u, the perpendicular distance of
    # its line; at the knee about the tibia's moving origin with its drift, the quadriceps'
    # moving points with theirs. Against the code's central differences of the path length.
    q = np.vstack([np.radians(SAMPLE_ANGLES), random_postures(40, seed=4)])
    bounds = [p.active for m in GAIT10DOF18MUSC.values() for p in m.points if p.active]
    # Frames within 1e-3 rad of a conditional point's switch: the length has a kink there.
    near = [
        np.abs(q[:, muscle_paths.COORDINATES.index(name)] - edge) < 1e-3
        for name, low, high in bounds
        for edge in (low, high)
    ]
    q = q[~np.any(near, axis=0)]
    arms = path_moment_arms(package_angles(q), ONES)
    for m, path in enumerate(GAIT10DOF18MUSC.values()):
        for i in range(q.shape[0]):
            points = _points_and_their_motion(path, q[i])
            expected = np.zeros(3)
            for (start, moves), (end, moves_end) in itertools.pairwise(points):
                along = (end - start) / np.linalg.norm(end - start)
                expected -= (moves_end - moves) @ along
            # Central differences of ±1e-6 rad of lengths of 0.1-0.5 m: round-off ~ 1e-16 L /
            # h ~ 1e-10 m (truncation ~ h² L''' is below it, also across the splines' knots).
            assert_allclose(arms[i, :, m], expected, atol=1e-9, err_msg=f"{path.name} {q[i]}")


SIGNS = {
    # muscle: signs at hip, knee, ankle (DESIGN §1: the moment on the distal segment)
    "iliopsoas": (1, 0, 0),
    "gluteus_maximus": (-1, 0, 0),
    "hamstrings": (-1, -1, 0),
    "biceps_femoris_short_head": (0, -1, 0),
    "rectus_femoris": (1, 1, 0),
    "vasti": (0, 1, 0),
    "gastrocnemius": (0, -1, -1),
    "soleus": (0, 0, -1),
    "tibialis_anterior": (0, 0, 1),
}


def test_each_muscle_turns_its_joints_the_way_anatomy_says():
    # Physics, not the code's convention: a plantarflexor's pull on the foot turns its toes
    # down (clockwise, progression to the right), a knee extensor turns the shank forward, a
    # hip flexor the thigh forward; over the walking ranges of every joint.
    q = random_postures(500, seed=2)
    arms = path_moment_arms(package_angles(q), ONES)
    for m, name in enumerate(GAIT10DOF18MUSC):
        for j, sign in enumerate(SIGNS[name]):
            if sign == 0:
                assert_allclose(arms[:, j, m], 0.0, atol=0)
            else:
                assert np.all(sign * arms[:, j, m] > 0.002), (name, j)


def test_soleus_pull_lifts_the_heel_by_plain_geometry():
    # Turning the foot toes-down (q_ankle smaller) shortens the soleus: it plantarflexes.
    lengths = path_lengths(np.array([[0.0, 0.0, 0.1], [0.0, 0.0, -0.1]]), ONES, ("soleus",))
    assert lengths[1, 0] < lengths[0, 0]


def test_moment_arms_scale_with_the_segments():
    q = random_postures(20, seed=3)
    angles = package_angles(q)
    twice = path_moment_arms(angles, dict.fromkeys(BODIES, 2.0))
    # Every length doubles, so every arm does (round-off of the difference quotient).
    assert_allclose(twice, 2 * path_moment_arms(angles, ONES), atol=1e-9)


@pytest.mark.parametrize(
    ("name", "joint", "low", "high"),
    [
        # Broad ranges at the upright pose (cm) of the sagittal arms commonly reported for
        # these muscles: plantarflexors 4-6, knee extensors 4-5.5, hip extensors 5-7 cm. No
        # table of the model's own arms was found to test against; this only catches a
        # transcribed point in the wrong place.
        ("soleus", 2, -6.0, -4.0),
        ("gastrocnemius", 2, -6.0, -4.0),
        ("vasti", 1, 4.0, 5.5),
        ("gluteus_maximus", 0, -7.0, -5.0),
        ("hamstrings", 0, -7.0, -5.0),
    ],
)
def test_upright_moment_arms_lie_in_the_published_ranges(name, joint, low, high):
    arms = 100 * path_moment_arms(package_angles(np.zeros((1, 3))), ONES, (name,))
    assert low <= arms[0, joint, 0] <= high
