"""Self-tests of the two-legged generalized-coordinate oracle.

``tests/oracle_bilateral.py`` derives a floating 7-segment chain with Kane's
method and adds pinned feet as holonomic constraints (KKT solve). Each test
checks a physical law (or an independent model) that a wrong mass matrix,
forcing vector, constraint Jacobian, sign convention or kinematic map would
violate. Conventions are restated here rather than imported, so that a wrong
convention inside the oracle cannot silently agree with itself. Tolerances are
stated next to each assertion; "roundoff" tolerances come from double
precision (eps ~ 2e-16) times the magnitudes involved (accelerations <~ 1e3
m/s^2, forces <~ 1e3 N, powers <~ 1e3 W) times a generous factor for the
linear solve (cond of the KKT matrix <~ 1e5 for these human-like chains).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from scipy.integrate import solve_ivp

try:  # tests/ on sys.path (rootdir-relative)
    import oracle
    import oracle_bilateral as ob
except ImportError:  # pragma: no cover - tests is a package
    from tests import oracle
    from tests import oracle_bilateral as ob

pytestmark = pytest.mark.filterwarnings("error")

G = 9.81
G_VEC = np.array([0.0, -G])
SEEDS = range(4)
PIN_SETS = [(), ("foot",), ("foot_l",), ("foot", "foot_l")]
PIN_IDS = ["free", "right", "left", "both"]

# Conventions restated from the spec.
SEGMENTS = ("foot", "shank", "thigh", "hat", "foot_l", "shank_l", "thigh_l")
JOINTS = ("ankle", "knee", "hip", "ankle_l", "knee_l", "hip_l")
ANGLE_INDEX = (5, 4, 3, 2, 8, 7, 6)  # SEGMENTS order -> index in q
SEG_POINTS = {
    "foot": ("ankle", "mtp"),
    "shank": ("knee", "ankle"),
    "thigh": ("hip", "knee"),
    "hat": ("hip", "shoulder"),
    "foot_l": ("ankle_l", "mtp_l"),
    "shank_l": ("knee_l", "ankle_l"),
    "thigh_l": ("hip_l", "knee_l"),
}
JOINT_SEGMENTS = {
    "ankle": ("shank", "foot"),
    "knee": ("thigh", "shank"),
    "hip": ("hat", "thigh"),
    "ankle_l": ("shank_l", "foot_l"),
    "knee_l": ("thigh_l", "shank_l"),
    "hip_l": ("hat", "thigh_l"),
}
# Segments distal of each joint (the subsystem the joint moment acts on).
DISTAL = {
    "ankle": ("foot",),
    "knee": ("foot", "shank"),
    "hip": ("foot", "shank", "thigh"),
    "ankle_l": ("foot_l",),
    "knee_l": ("foot_l", "shank_l"),
    "hip_l": ("foot_l", "shank_l", "thigh_l"),
}
SEG = {k: i for i, k in enumerate(SEGMENTS)}
MIRROR_SEG = {"foot": "foot_l", "shank": "shank_l", "thigh": "thigh_l", "hat": "hat"}
MIRROR_SEG.update({v: k for k, v in MIRROR_SEG.items()})
MIRROR_Q = [0, 1, 2, 6, 7, 8, 3, 4, 5]  # swap the legs' angles in q
MIRROR_JOINTS = [3, 4, 5, 0, 1, 2]


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """z component of the 2-D cross product (broadcasts over rows)."""
    a, b = np.broadcast_arrays(a, b)
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _perp(a: np.ndarray) -> np.ndarray:
    """Rotate 2-D vectors by +90 deg (z x a)."""
    return np.stack([-a[..., 1], a[..., 0]], axis=-1)


def _arrays(chain: ob.BilateralChain) -> tuple[np.ndarray, np.ndarray]:
    m = np.array([chain.mass[k] for k in SEGMENTS])
    inertia = np.array([chain.inertia[k] for k in SEGMENTS])
    return m, inertia


def _case(
    seed: int, pins: tuple[str, ...]
) -> tuple[ob.BilateralChain, np.ndarray, np.ndarray, dict[str, Any]]:
    rng = np.random.default_rng(3000 + seed)
    chain = ob.random_chain(rng)
    q, qdot, pin = ob.random_state(rng, chain, pins)
    return chain, q, qdot, pin


def _moments(seed: int, scale: float = 80.0) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-scale, scale, size=6)


def _pin_point(chain: ob.BilateralChain, res: dict[str, Any], foot: str, s: float, t_: float):
    """Material point (s, t_) of ``foot`` from the returned ankle and mtp."""
    ankle, mtp = (res["points"][n] for n in SEG_POINTS[foot])
    u = (mtp - ankle) / chain.length[foot]
    return ankle + s * chain.length[foot] * u + t_ * _perp(u)


def _energy(chain: ob.BilateralChain, res: dict[str, Any], gravity: float = G) -> float:
    """T + V from the returned CoM positions/velocities and omega (J)."""
    m, inertia = _arrays(chain)
    v = res["com_velocity"]
    kin = 0.5 * (np.sum(m * np.sum(v**2, axis=1)) + np.sum(inertia * res["omega"] ** 2))
    return float(kin + gravity * np.sum(m * res["com"][:, 1]))


def _power(res: dict[str, Any], chain: ob.BilateralChain, gravity: float) -> float:
    """dE/dt from the returned CoM velocities/accelerations and omega/alpha (W)."""
    m, inertia = _arrays(chain)
    v, a = res["com_velocity"], res["com_acceleration"]
    d_kin = np.sum(m * np.sum(v * a, axis=1)) + np.sum(inertia * res["omega"] * res["alpha"])
    return float(d_kin + gravity * np.sum(m * v[:, 1]))


def _joint_power(res: dict[str, Any], moments: np.ndarray) -> float:
    w = dict(zip(SEGMENTS, res["omega"], strict=True))
    return float(
        sum(
            mj * (w[JOINT_SEGMENTS[j][1]] - w[JOINT_SEGMENTS[j][0]])
            for j, mj in zip(JOINTS, moments, strict=True)
        )
    )


# --------------------------------------------------------------------------
# geometry / kinematics
# --------------------------------------------------------------------------


@pytest.mark.parametrize("pins", PIN_SETS, ids=PIN_IDS)
@pytest.mark.parametrize("seed", SEEDS)
def test_geometry_matches_conventions(seed: int, pins: tuple[str, ...]) -> None:
    """Segment lengths and angles, CoM placement, hip, hip_l and pin locations.

    All quantities are O(1 m); roundoff is ~1e-16 m, tolerance 1e-12 m.
    """
    chain, q, qdot, pin = _case(seed, pins)
    assert set(pin) == set(pins)
    res = ob.forward_dynamics(chain, q, qdot, pins=pin)
    pts = res["points"]
    assert set(pts) == {"mtp", "ankle", "knee", "hip", "shoulder"} | {
        "mtp_l",
        "ankle_l",
        "knee_l",
        "hip_l",
    }
    for k, seg in enumerate(SEGMENTS):
        prox, dist = (pts[n] for n in SEG_POINTS[seg])
        length = chain.length[seg]
        assert np.linalg.norm(dist - prox) == pytest.approx(length, abs=1e-12)
        u = (dist - prox) / length
        theta = q[ANGLE_INDEX[k]]
        np.testing.assert_allclose(u, [np.cos(theta), np.sin(theta)], atol=1e-12)
        com = prox + chain.com[seg] * length * u + chain.com_offset[seg] * _perp(u)
        np.testing.assert_allclose(res["com"][k], com, atol=1e-12)
    np.testing.assert_allclose(pts["hip"], q[:2], atol=1e-12)
    a, b = chain.hip_l
    u_hat = np.array([np.cos(q[2]), np.sin(q[2])])
    hip_l = q[:2] + a * chain.length["hat"] * u_hat + b * _perp(u_hat)
    np.testing.assert_allclose(pts["hip_l"], hip_l, atol=1e-12)
    assert np.linalg.norm(hip_l - q[:2]) > 1e-3  # random_chain: hips do not coincide
    for foot, (s, t_, px, py) in pin.items():
        np.testing.assert_allclose(_pin_point(chain, res, foot, s, t_), [px, py], atol=1e-12)
    np.testing.assert_allclose(res["omega"], qdot[list(ANGLE_INDEX)], atol=0.0)
    for foot in ("foot", "foot_l"):
        if foot not in pin:
            np.testing.assert_allclose(res["pin_force"][foot], 0.0, atol=0.0)


def test_random_chain_is_near_symmetric_but_not_equal() -> None:
    """Left-leg parameters within a few % of the right's, never equal."""
    chain = ob.random_chain(np.random.default_rng(7))
    for seg in ("foot", "shank", "thigh"):
        for field in ("length", "mass", "inertia"):
            right, left = getattr(chain, field)[seg], getattr(chain, field)[f"{seg}_l"]
            assert left != right
            assert left == pytest.approx(right, rel=0.06)
    assert 0 < max(abs(v) for v in chain.hip_l) < 0.06


@pytest.mark.parametrize("pins", PIN_SETS, ids=PIN_IDS)
@pytest.mark.parametrize("seed", SEEDS)
def test_velocity_and_acceleration_by_finite_differences(seed: int, pins: tuple[str, ...]) -> None:
    """com_velocity = d(com)/dt, com_acceleration = d(com_velocity)/dt, alpha = d(omega)/dt.

    Central differences along q(t) = q + h qdot + h^2/2 qddot (q_dot(t) =
    qdot + h qddot is its exact derivative), h = 1e-6 s: truncation
    ~h^2/6 |d3v/dt3| <~ 1e-12 * 1e4, roundoff ~eps * 10 m/s / h ~ 2e-9 m/s^2;
    tolerance 1e-6 still catches a missing Jdot qdot term (O(|omega|^2 L) ~
    1-10 m/s^2). The pins are irrelevant to this kinematic identity except
    that they change q_ddot.
    """
    chain, q, qdot, pin = _case(seed, pins)
    res = ob.forward_dynamics(chain, q, qdot, moments=_moments(seed, 10.0), pins=pin)
    qdd = res["qddot"]
    h = 1e-6
    plus = ob.forward_dynamics(chain, q + h * qdot + 0.5 * h**2 * qdd, qdot + h * qdd, pins=pin)
    minus = ob.forward_dynamics(chain, q - h * qdot + 0.5 * h**2 * qdd, qdot - h * qdd, pins=pin)
    np.testing.assert_allclose(
        res["com_velocity"], (plus["com"] - minus["com"]) / (2 * h), atol=1e-6
    )
    np.testing.assert_allclose(
        res["com_acceleration"], (plus["com_velocity"] - minus["com_velocity"]) / (2 * h), atol=1e-6
    )
    np.testing.assert_allclose(res["alpha"], (plus["omega"] - minus["omega"]) / (2 * h), atol=1e-6)
    np.testing.assert_allclose(res["alpha"], qdd[list(ANGLE_INDEX)], atol=0.0)


# --------------------------------------------------------------------------
# dynamics at one state
# --------------------------------------------------------------------------


@pytest.mark.parametrize("gravity", [G, 0.0, 3.7])
@pytest.mark.parametrize("seed", SEEDS)
def test_free_fall(seed: int, gravity: float) -> None:
    """Free chain at rest, no moments: every CoM accelerates at (0, -g), alpha = 0.

    Accelerations O(10 m/s^2); roundoff through the solve ~1e-13; tolerance
    1e-9. A wrong gravity load or mass-matrix coupling gives O(1) residuals.
    """
    chain, q, _, _ = _case(seed, ())
    res = ob.forward_dynamics(chain, q, np.zeros(9), gravity=gravity)
    np.testing.assert_allclose(res["com_acceleration"], np.tile([0.0, -gravity], (7, 1)), atol=1e-9)
    np.testing.assert_allclose(res["alpha"], 0.0, atol=1e-9)
    np.testing.assert_allclose(res["qddot"], [0.0, -gravity, *[0.0] * 7], atol=1e-9)
    for force in res["pin_force"].values():
        np.testing.assert_allclose(force, 0.0, atol=0.0)


@pytest.mark.parametrize("pins", PIN_SETS[1:], ids=PIN_IDS[1:])
@pytest.mark.parametrize("seed", SEEDS)
def test_pinned_points_have_zero_velocity_and_acceleration(
    seed: int, pins: tuple[str, ...]
) -> None:
    """v_pin = v_com + omega z x d = 0 and a_pin = a_com + alpha z x d - omega^2 d = 0.

    d = pin - com_foot, recomputed from the returned points. Terms are
    O(10-100 m/s^2); roundoff ~1e-13; tolerances 1e-12 m/s (velocity: the
    projection in random_state is exact to roundoff) and 1e-9 m/s^2. A wrong
    constraint Jacobian or Jdot qdot gives O(1) residuals. Non-vacuity: from
    the same state without pins, the same material point accelerates at
    > 1 m/s^2.
    """
    chain, q, qdot, pin = _case(seed, pins)
    moments = _moments(seed)
    res = ob.forward_dynamics(chain, q, qdot, moments=moments, pins=pin)
    free = ob.forward_dynamics(chain, q, qdot, moments=moments)

    def point_kinematics(r: dict[str, Any], foot: str, s: float, t_: float):
        k = SEG[foot]
        d = _pin_point(chain, r, foot, s, t_) - r["com"][k]
        w, al = r["omega"][k], r["alpha"][k]
        v = r["com_velocity"][k] + w * _perp(d)
        return v, r["com_acceleration"][k] + al * _perp(d) - w**2 * d

    for foot, (s, t_, _, _) in pin.items():
        v_pin, a_pin = point_kinematics(res, foot, s, t_)
        np.testing.assert_allclose(v_pin, 0.0, atol=1e-12)
        np.testing.assert_allclose(a_pin, 0.0, atol=1e-9)
        assert np.linalg.norm(point_kinematics(free, foot, s, t_)[1]) > 1.0


@pytest.mark.parametrize("pins", PIN_SETS, ids=PIN_IDS)
@pytest.mark.parametrize("seed", SEEDS)
def test_momentum_balance(seed: int, pins: tuple[str, ...]) -> None:
    """Whole-body linear and angular momentum balance with random joint moments.

    sum m (a - g_vec) = sum pin forces; about the fixed origin O,
    sum (r x m a) + I alpha = sum r x m g_vec + sum pin x F_pin (joint torque
    pairs cancel). Terms O(1e3) N or N m; roundoff ~1e-12 relative;
    tolerance 1e-8 abs. A sign error in one torque pair leaves 2 |M| ~ 1e2
    N m; a pin force at the wrong point leaves |F| |offset| >~ 1 N m.
    """
    chain, q, qdot, pin = _case(seed, pins)
    res = ob.forward_dynamics(chain, q, qdot, moments=_moments(seed), pins=pin)
    m, inertia = _arrays(chain)
    r, a = res["com"], res["com_acceleration"]
    forces = {f: res["pin_force"][f] for f in pin}
    total = sum(forces.values(), np.zeros(2))
    np.testing.assert_allclose((m[:, None] * (a - G_VEC)).sum(0), total, atol=1e-8)
    dh = np.sum(m * _cross(r, a)) + np.sum(inertia * res["alpha"])
    torque = np.sum(m * _cross(r, G_VEC)) + sum(
        float(_cross(np.array(pin[f][2:]), forces[f])) for f in pin
    )
    assert dh == pytest.approx(torque, abs=1e-8)
    if pins:
        assert np.linalg.norm(total) > 10.0  # the pins carry load


@pytest.mark.parametrize("pins", PIN_SETS, ids=PIN_IDS)
@pytest.mark.parametrize("seed", SEEDS)
def test_joint_moment_balance_of_distal_subsystems(seed: int, pins: tuple[str, ...]) -> None:
    """For every joint j, the moment balance of the segments distal of j about j.

    sum_i (r_i - P_j) x m_i (a_i - g_vec) + I_i alpha_i
        = M_j + sum_{pinned feet in the subsystem} (pin - P_j) x F_pin
    (the joint force at P_j has no arm; the other internal pairs cancel; the
    identity holds about any point, moving or not). Unlike the whole-body
    balance this fixes each foot's pin force separately (ankle and knee give
    two independent equations per foot) and checks every joint moment's sign
    and point of action. Tolerance 1e-8 N m as in test_momentum_balance.
    """
    chain, q, qdot, pin = _case(seed, pins)
    moments = _moments(seed)
    res = ob.forward_dynamics(chain, q, qdot, moments=moments, pins=pin)
    m, inertia = _arrays(chain)
    r, a, al = res["com"], res["com_acceleration"], res["alpha"]
    for j, mj in zip(JOINTS, moments, strict=True):
        pj = res["points"][j]
        idx = [SEG[k] for k in DISTAL[j]]
        lhs = np.sum(m[idx] * _cross(r[idx] - pj, a[idx] - G_VEC)) + np.sum(inertia[idx] * al[idx])
        rhs = mj + sum(
            float(_cross(np.array(pin[f][2:]) - pj, res["pin_force"][f]))
            for f in pin
            if f in DISTAL[j]
        )
        assert lhs == pytest.approx(rhs, abs=1e-8), j


@pytest.mark.parametrize("pins", PIN_SETS, ids=PIN_IDS)
@pytest.mark.parametrize("seed", SEEDS)
def test_work_energy_all_moments(seed: int, pins: tuple[str, ...]) -> None:
    """dE/dt = sum_j M_j (omega_distal - omega_proximal); pins do no work.

    Powers O(1e2-1e3) W; roundoff ~1e-12 relative; tolerance 1e-7 W. A
    flipped moment sign gives a residual of 2 |M dw| >~ 1 W.
    """
    chain, q, qdot, pin = _case(seed, pins)
    moments = _moments(seed)
    res = ob.forward_dynamics(chain, q, qdot, moments=moments, pins=pin, gravity=5.0)
    assert _power(res, chain, 5.0) == pytest.approx(_joint_power(res, moments), abs=1e-7)


@pytest.mark.parametrize("joint", JOINTS)
def test_work_energy_single_joint(joint: str) -> None:
    """Each joint moment alone does work M (omega_distal - omega_proximal).

    One pinned foot, tolerance 1e-7 W as above; non-vacuity |expected| > 1 W.
    """
    chain, q, qdot, pin = _case(0, ("foot",))
    moments = np.zeros(6)
    moments[JOINTS.index(joint)] = 60.0
    res = ob.forward_dynamics(chain, q, qdot, moments=moments, pins=pin)
    expected = _joint_power(res, moments)
    assert abs(expected) > 1.0
    assert _power(res, chain, G) == pytest.approx(expected, abs=1e-7)


@pytest.mark.parametrize("pins", [(), ("foot",), ("foot", "foot_l")], ids=["free", "right", "both"])
@pytest.mark.parametrize("seed", SEEDS)
def test_mirror_symmetry(seed: int, pins: tuple[str, ...]) -> None:
    """A left-right symmetric chain (hip_l = (0, 0)) gives mirrored answers.

    Swapping the legs' parameters, angles, moments and pins swaps every
    per-segment output and the pin forces. This checks the left leg's
    derivation against the right's. Everything is the same arithmetic up to
    summation order: tolerance 1e-9 (accelerations O(1e2), forces O(1e3)).
    """
    chain0, q, qdot, pin = _case(seed, pins)

    def sym(d: dict[str, float]) -> dict[str, float]:
        return {k: d[k.removesuffix("_l")] for k in SEGMENTS}

    chain = ob.BilateralChain(
        length=sym(chain0.length),
        mass=sym(chain0.mass),
        inertia=sym(chain0.inertia),
        com=sym(chain0.com),
        com_offset=sym(chain0.com_offset),
        hip_l=(0.0, 0.0),
    )
    moments = _moments(seed)
    # with the symmetric chain the pinned points move: re-place the pins
    res_pts = ob.forward_dynamics(chain, q, qdot)
    pin = {f: (s, t_, *_pin_point(chain, res_pts, f, s, t_)) for f, (s, t_, _, _) in pin.items()}
    pin_m = {MIRROR_SEG[f]: v for f, v in pin.items()}
    if pin:
        jac = ob.pin_jacobian(chain, q, pin)
        qdot = qdot - np.linalg.pinv(jac) @ (jac @ qdot)
    res = ob.forward_dynamics(chain, q, qdot, moments=moments, pins=pin)
    mir = ob.forward_dynamics(
        chain, q[MIRROR_Q], qdot[MIRROR_Q], moments=moments[MIRROR_JOINTS], pins=pin_m
    )
    perm = [SEG[MIRROR_SEG[k]] for k in SEGMENTS]
    for key in ("com", "com_velocity", "com_acceleration", "omega", "alpha"):
        np.testing.assert_allclose(mir[key], res[key][perm], atol=1e-9, err_msg=key)
    for f in ("foot", "foot_l"):
        np.testing.assert_allclose(
            mir["pin_force"][MIRROR_SEG[f]], res["pin_force"][f], atol=1e-9, err_msg=f
        )
    # non-vacuity: the two legs are really in different states
    assert np.abs(res["alpha"] - res["alpha"][perm]).max() > 1.0


# --------------------------------------------------------------------------
# cross-check against the one-leg oracle
# --------------------------------------------------------------------------


def _light_left_leg(chain1: oracle.Chain, rng: np.random.Generator) -> ob.BilateralChain:
    """The one-leg chain plus a 1e-9-scaled left leg with hip_l = (0, 0)."""
    other = ob.random_chain(rng)
    out: dict[str, dict[str, float]] = {}
    for field in ("length", "mass", "inertia", "com", "com_offset"):
        d = dict(getattr(chain1, field))
        for seg in ("foot_l", "shank_l", "thigh_l"):
            scale = 1e-9 if field in ("mass", "inertia") else 1.0
            d[seg] = getattr(other, field)[seg] * scale
        out[field] = d
    return ob.BilateralChain(**out, hip_l=(0.0, 0.0))


@pytest.mark.parametrize("seed", SEEDS)
def test_light_left_leg_pinned_matches_one_leg_oracle(seed: int) -> None:
    """Right foot pinned, left leg of mass 1e-9 x nominal: tests/oracle.py's pinned chain.

    The one-leg state (absolute angles, pin) is mapped to the floating
    coordinates by hand: hip from the one-leg oracle's points, hip velocity
    from v_ankle = w_foot z x (ankle - pin), v_knee = v_ankle + w_shank z x
    (knee - ankle), v_hip = v_knee + w_thigh z x (hip - knee). The free left
    leg's reaction on the HAT is ~1e-9 x O(1e2) N, i.e. ~1e-9 relative; M
    has cond ~1e12-1e13 but the roundoff lands on the light coordinates.
    Measured agreement ~1e-10 relative; tolerance rel 1e-6 (atol 1e-6 x the
    largest entry).
    """
    rng = np.random.default_rng(4000 + seed)
    chain1 = oracle.random_chain(rng)
    q1, w1, pin = oracle.random_state(rng, "pinned")
    moments1 = rng.uniform(-80, 80, size=3)
    ref = oracle.forward_dynamics(chain1, "pinned", q1, w1, moments=moments1, pin=pin)

    chain = _light_left_leg(chain1, rng)
    _, q_l, qd_l, _ = _case(seed, ())
    pts = ref["points"]
    w_f, w_s, w_t, w_h = w1
    v_ankle = w_f * _perp(pts["ankle"] - np.asarray(pin[2:]))
    v_knee = v_ankle + w_s * _perp(pts["knee"] - pts["ankle"])
    v_hip = v_knee + w_t * _perp(pts["hip"] - pts["knee"])
    q = np.array([*pts["hip"], q1[3], q1[2], q1[1], q1[0], *q_l[6:]])
    qdot = np.array([*v_hip, w_h, w_t, w_s, w_f, *qd_l[6:]])
    moments = np.array([*moments1, *rng.uniform(-1e-8, 1e-8, size=3)])
    res = ob.forward_dynamics(chain, q, qdot, moments=moments, pins={"foot": pin})

    # the mapped state satisfies the pin (sanity of the mapping itself)
    d = np.asarray(pin[2:]) - res["com"][0]
    np.testing.assert_allclose(res["com_velocity"][0] + w_f * _perp(d), 0.0, atol=1e-12)

    def close(actual: np.ndarray, desired: np.ndarray) -> None:
        scale = np.abs(desired).max()
        np.testing.assert_allclose(actual, desired, rtol=1e-6, atol=1e-6 * scale)

    right = [SEG[k] for k in oracle.SEGMENTS]
    close(res["alpha"][right], ref["alpha"])
    close(res["com_acceleration"][right], ref["com_acceleration"])
    close(res["com"][right], ref["com"])
    close(res["com_velocity"][right], ref["com_velocity"])
    close(res["pin_force"]["foot"], ref["pin_force"])
    np.testing.assert_allclose(res["pin_force"]["foot_l"], 0.0, atol=0.0)


@pytest.mark.parametrize("seed", SEEDS)
def test_light_left_leg_floating_matches_one_leg_oracle(seed: int) -> None:
    """Same limit without pins: tests/oracle.py's floating chain (same q[:6]).

    Tolerance rel 1e-6 as above.
    """
    rng = np.random.default_rng(5000 + seed)
    chain1 = oracle.random_chain(rng)
    q1, qd1, _ = oracle.random_state(rng, "floating")
    moments1 = rng.uniform(-80, 80, size=3)
    ref = oracle.forward_dynamics(chain1, "floating", q1, qd1, moments=moments1)
    chain = _light_left_leg(chain1, rng)
    _, q_l, qd_l, _ = _case(seed, ())
    q = np.concatenate([q1, q_l[6:]])
    qdot = np.concatenate([qd1, qd_l[6:]])
    res = ob.forward_dynamics(chain, q, qdot, moments=[*moments1, 0.0, 0.0, 0.0])
    right = [SEG[k] for k in oracle.SEGMENTS]
    for key in ("alpha", "com_acceleration"):
        desired = ref[key]
        np.testing.assert_allclose(
            res[key][right], desired, rtol=1e-6, atol=1e-6 * np.abs(desired).max(), err_msg=key
        )
    np.testing.assert_allclose(
        res["qddot"][:6], ref["qddot"], rtol=1e-6, atol=1e-6 * np.abs(ref["qddot"]).max()
    )


# --------------------------------------------------------------------------
# integration
# --------------------------------------------------------------------------


def _integrate(chain, q0, qdot0, pin, moments, duration=0.3):
    rhs = ob.state_derivative(chain, moments=moments, pins=pin)
    t_eval = np.linspace(0.0, duration, 16)
    sol = solve_ivp(
        rhs,
        (0.0, duration),
        np.concatenate([q0, qdot0]),
        method="DOP853",
        rtol=1e-11,
        atol=1e-11,
        t_eval=t_eval,
    )
    assert sol.success, sol.message
    results = [ob.forward_dynamics(chain, y[:9], y[9:], moments=moments, pins=pin) for y in sol.y.T]
    return sol, results


@pytest.mark.parametrize("pins", [("foot",), ("foot", "foot_l")], ids=["right", "both"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_energy_conservation(seed: int, pins: tuple[str, ...]) -> None:
    """T + V is constant over 0.3 s of unforced motion (DOP853, rtol = atol = 1e-11).

    Only the acceleration-level constraint is imposed (no Baumgarte terms), so
    the pins drift with the integration error: measured <~ 4e-12 m over 0.3 s
    (tolerance 1e-10 m); measured energy drift <~ 3e-10 J on O(1e2-1e3) J
    (with rtol = 1e-9 it grows to ~2e-8 J, i.e. it is integration error, not
    model error); tolerance 1e-8 J. Non-vacuity: T and V each change by
    > 10 J (observed 1e2-3e2 J), so a wrong inertia, mass matrix, gravity
    or constraint term would show.
    """
    chain, q0, qdot0, pin = _case(seed, pins)
    _, results = _integrate(chain, q0, qdot0, pin, np.zeros(6))
    total = np.array([_energy(chain, r) for r in results])
    m, inertia = _arrays(chain)
    kin = np.array(
        [0.5 * (m @ np.sum(r["com_velocity"] ** 2, 1) + inertia @ r["omega"] ** 2) for r in results]
    )
    assert np.ptp(kin) > 10.0 and np.ptp(total - kin) > 10.0
    np.testing.assert_allclose(total, total[0], atol=1e-8)
    for r in results:
        for foot, (s, t_, px, py) in pin.items():
            np.testing.assert_allclose(_pin_point(chain, r, foot, s, t_), [px, py], atol=1e-10)


@pytest.mark.parametrize("pins", [(), ("foot",), ("foot", "foot_l")], ids=["free", "right", "both"])
def test_integrated_work_energy_with_constant_moments(pins: tuple[str, ...]) -> None:
    """E(t) - E(0) = sum_j M_j [(th_distal - th_proximal)(t) - (...)(0)].

    For constant moments the work integral is exact in the joint angles, so no
    quadrature error enters; same integrator settings and tolerance (1e-8 J)
    as test_energy_conservation. Moments of +-30 N m do O(10) J of work
    (asserted > 1 J).
    """
    chain, q0, qdot0, pin = _case(1, pins)
    moments = _moments(11, 30.0)
    sol, results = _integrate(chain, q0, qdot0, pin, moments)
    energy = np.array([_energy(chain, r) for r in results])
    theta = sol.y[list(ANGLE_INDEX)]  # (7, n) absolute angles, SEGMENTS order
    work = sum(
        mj * (theta[SEG[JOINT_SEGMENTS[j][1]]] - theta[SEG[JOINT_SEGMENTS[j][0]]])
        for j, mj in zip(JOINTS, moments, strict=True)
    )
    work = work - work[0]
    assert np.abs(work).max() > 1.0
    np.testing.assert_allclose(energy - energy[0], work, atol=1e-8)


def test_input_validation() -> None:
    """Unknown feet, malformed pins and wrong moment shapes are rejected."""
    chain, q, qdot, pin = _case(0, ("foot",))
    with pytest.raises(ValueError):
        ob.forward_dynamics(chain, q, qdot, pins={"hat": (0.0, 0.0, 0.0, 0.0)})
    with pytest.raises(ValueError):
        ob.forward_dynamics(chain, q, qdot, pins={"foot": (0.0, 0.0, 0.0)})
    with pytest.raises(ValueError):
        ob.forward_dynamics(chain, q, qdot, moments=np.zeros(3), pins=pin)
    with pytest.raises(ValueError):
        ob.random_state(np.random.default_rng(0), chain, ("shank",))
