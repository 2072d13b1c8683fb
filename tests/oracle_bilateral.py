"""Independent generalized-coordinate oracle for a planar two-legged chain.

Seven segments -- right leg (foot, shank, thigh), HAT, left leg (foot_l,
shank_l, thigh_l) -- form a free (floating) tree whose equations of motion
``M(q) q_ddot = f(q, q_dot)`` are derived symbolically with
:class:`sympy.physics.mechanics.KanesMethod` and lambdified to numpy (with
common-subexpression elimination). Feet may be pinned to the ground; each pin
is a holonomic constraint ``phi(q) = 0`` with Jacobian ``J(q)`` and the
constrained forward dynamics is the KKT system

    [[M, -J^T], [J, 0]] [q_ddot; lambda] = [f; -Jdot q_dot],

solved numerically, ``lambda`` being the ground-on-foot force at each pin.
Nothing here uses a rectangular (per-segment Newton-Euler) formulation, so it
can be used to check one.

Conventions (x forward, y up, angles CCW positive, z out of page)
-----------------------------------------------------------------
* Segment ``k`` runs from a proximal point P to a distal point D with
  ``u = (D - P) / L`` and ``n = (-u_y, u_x)``; its CoM is
  ``P + com * L * u + com_offset * n``. The absolute angle of ``u`` from +x
  is the segment angle (rad).
* foot: ankle -> mtp; shank: knee -> ankle; thigh: hip -> knee;
  hat: hip -> shoulder; foot_l: ankle_l -> mtp_l; shank_l: knee_l ->
  ankle_l; thigh_l: hip_l -> knee_l.
* The left hip is a point fixed on the HAT: with ``hip_l = (a, b)``,
  ``hip_l = hip + a * L_hat * u_hat + b * n_hat`` (``a`` a fraction of the HAT
  length, ``b`` in m; ``(0, 0)`` makes both hips coincide).
* Joint moments (N m, in :data:`JOINTS` order) act from the proximal on the
  distal segment: ankle (shank on foot), knee (thigh on shank), hip (HAT on
  thigh), and the same with ``_l`` for the left leg, hip_l being HAT on
  thigh_l. The distal segment receives ``+M``, the proximal ``-M``.
* Gravity is the vector ``(0, -g)`` acting at every CoM.

Coordinates
-----------
``q = [x_hip, y_hip, th_hat, th_thigh, th_shank, th_foot, th_thigh_l,
th_shank_l, th_foot_l]`` (m, rad; absolute angles), ``q_dot`` likewise.

Pins
----
``pins`` maps ``"foot"`` and/or ``"foot_l"`` to ``(s, t, px, py)``: the foot
material point ``ankle + s L_foot u_foot + t n_foot`` (``s`` a fraction of the
foot length, ``t`` in m) is hinged at the fixed ground point ``(px, py)``.
The state passed in must already satisfy the pins (position and velocity);
:func:`random_state` produces such states. Only the acceleration-level
constraint ``J q_ddot + Jdot q_dot = 0`` is imposed (no Baumgarte terms).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import sympy as sm
import sympy.physics.mechanics as me
from numpy.typing import ArrayLike, NDArray

SEGMENTS: tuple[str, ...] = ("foot", "shank", "thigh", "hat", "foot_l", "shank_l", "thigh_l")
JOINTS: tuple[str, ...] = ("ankle", "knee", "hip", "ankle_l", "knee_l", "hip_l")
POINTS: tuple[str, ...] = (
    "mtp",
    "ankle",
    "knee",
    "hip",
    "shoulder",
    "mtp_l",
    "ankle_l",
    "knee_l",
    "hip_l",
)
FEET: tuple[str, ...] = ("foot", "foot_l")
NQ = 9

# (proximal segment, distal segment) of each joint, JOINTS order.
_JOINT_SEGMENTS: dict[str, tuple[str, str]] = {
    "ankle": ("shank", "foot"),
    "knee": ("thigh", "shank"),
    "hip": ("hat", "thigh"),
    "ankle_l": ("shank_l", "foot_l"),
    "knee_l": ("thigh_l", "shank_l"),
    "hip_l": ("hat", "thigh_l"),
}
# (proximal point, distal point) of each segment.
_SEGMENT_POINTS: dict[str, tuple[str, str]] = {
    "foot": ("ankle", "mtp"),
    "shank": ("knee", "ankle"),
    "thigh": ("hip", "knee"),
    "hat": ("hip", "shoulder"),
    "foot_l": ("ankle_l", "mtp_l"),
    "shank_l": ("knee_l", "ankle_l"),
    "thigh_l": ("hip_l", "knee_l"),
}
# Index of each segment's absolute angle in q.
_ANGLE_INDEX: dict[str, int] = {
    "hat": 2,
    "thigh": 3,
    "shank": 4,
    "foot": 5,
    "thigh_l": 6,
    "shank_l": 7,
    "foot_l": 8,
}
ANGLE_INDEX: tuple[int, ...] = tuple(_ANGLE_INDEX[k] for k in SEGMENTS)
_FIELDS = ("length", "mass", "inertia", "com", "com_offset")  # BilateralChain dicts
# Winter-style radii of gyration about the CoM, as a fraction of length.
_GYRATION: dict[str, float] = {"foot": 0.475, "shank": 0.302, "thigh": 0.323, "hat": 0.496}


@dataclass(frozen=True)
class BilateralChain:
    """Segment parameters, each a dict keyed by :data:`SEGMENTS`.

    Attributes
    ----------
    length : dict[str, float]
        Segment length (m).
    mass : dict[str, float]
        Segment mass (kg).
    inertia : dict[str, float]
        Moment of inertia about the CoM, normal to the plane (kg m^2).
    com : dict[str, float]
        CoM position along ``u`` as a fraction of length, from proximal (-).
    com_offset : dict[str, float]
        CoM offset along ``n`` (m).
    hip_l : tuple of float
        ``(a, b)``: left hip at ``hip + a L_hat u_hat + b n_hat`` (-, m).
    """

    length: dict[str, float]
    mass: dict[str, float]
    inertia: dict[str, float]
    com: dict[str, float]
    com_offset: dict[str, float]
    hip_l: tuple[float, float] = (0.0, 0.0)


class _Model(NamedTuple):
    """Lambdified functions.

    ``dynamics(q, u, p)`` -> ``[M (9, 9), f (9, 1), J (4, 9), Jdot_u (4, 1)]``
    (rows 0-1 of ``J`` the right pin, rows 2-3 the left pin);
    ``kinematics(q, u, ud, p)`` -> ``[points (9, 2), com (7, 2),
    com_velocity (7, 2), com_acceleration (7, 2), pin_points (2, 2)]``.
    """

    dynamics: Callable[..., Any]
    kinematics: Callable[..., Any]


@functools.cache
def _build() -> _Model:
    """Derive and lambdify the floating-chain equations of motion (cached)."""
    syms = {
        name: dict(zip(SEGMENTS, sm.symbols(f"{name}_0:7"), strict=True))
        for name in ("L", "m", "I", "c", "e")
    }
    L, m, inert, c, e = (syms[k] for k in ("L", "m", "I", "c", "e"))
    g = sm.Symbol("g")
    mom = dict(zip(JOINTS, sm.symbols("M_0:6"), strict=True))
    hip_a, hip_b = sm.symbols("hip_a hip_b")
    # NB: never name a symbol "t" -- that is dynamicsymbols._t (time).
    pin_s = dict(zip(FEET, sm.symbols("s_pin_r s_pin_l"), strict=True))
    pin_t = dict(zip(FEET, sm.symbols("t_pin_r t_pin_l"), strict=True))
    p_syms = [
        *(sym for name in ("L", "m", "I", "c", "e") for sym in syms[name].values()),
        g,
        *mom.values(),
        hip_a,
        hip_b,
        *(v for f in FEET for v in (pin_s[f], pin_t[f])),
    ]
    assert me.dynamicsymbols._t not in set(p_syms)

    q = me.dynamicsymbols(f"q0:{NQ}")
    u = me.dynamicsymbols(f"u0:{NQ}")
    qs = sm.symbols(f"qs0:{NQ}")
    us = sm.symbols(f"us0:{NQ}")
    uds = sm.symbols(f"uds0:{NQ}")

    N = me.ReferenceFrame("N")
    origin = me.Point("O")
    origin.set_vel(N, 0)
    frames: dict[str, me.ReferenceFrame] = {}
    for seg in SEGMENTS:
        A = me.ReferenceFrame(f"A_{seg}")
        A.orient_axis(N, N.z, q[_ANGLE_INDEX[seg]])
        A.set_ang_vel(N, u[_ANGLE_INDEX[seg]] * N.z)
        frames[seg] = A
    uvec = {seg: frames[seg].x for seg in SEGMENTS}
    nvec = {seg: frames[seg].y for seg in SEGMENTS}

    pts = {name: me.Point(name) for name in POINTS}
    pts["hip"].set_pos(origin, q[0] * N.x + q[1] * N.y)
    pts["hip"].set_vel(N, u[0] * N.x + u[1] * N.y)
    # Distal points, each from its (already placed) proximal point.
    for seg in ("hat", "thigh", "shank", "foot"):
        prox, dist = _SEGMENT_POINTS[seg]
        pts[dist].set_pos(pts[prox], L[seg] * uvec[seg])
        pts[dist].v2pt_theory(pts[prox], N, frames[seg])
    pts["hip_l"].set_pos(pts["hip"], hip_a * L["hat"] * uvec["hat"] + hip_b * nvec["hat"])
    pts["hip_l"].v2pt_theory(pts["hip"], N, frames["hat"])
    for seg in ("thigh_l", "shank_l", "foot_l"):
        prox, dist = _SEGMENT_POINTS[seg]
        pts[dist].set_pos(pts[prox], L[seg] * uvec[seg])
        pts[dist].v2pt_theory(pts[prox], N, frames[seg])

    bodies = []
    coms = []
    loads: list[tuple[Any, Any]] = []
    for seg in SEGMENTS:
        P = pts[_SEGMENT_POINTS[seg][0]]
        G = me.Point(f"G_{seg}")
        G.set_pos(P, c[seg] * L[seg] * uvec[seg] + e[seg] * nvec[seg])
        G.v2pt_theory(P, N, frames[seg])
        coms.append(G)
        Iz = me.inertia(frames[seg], 0, 0, inert[seg])
        bodies.append(me.RigidBody(f"B_{seg}", G, frames[seg], m[seg], (Iz, G)))
        loads.append((G, -m[seg] * g * N.y))
    for joint in JOINTS:
        prox, dist = _JOINT_SEGMENTS[joint]
        loads.append((frames[dist], mom[joint] * N.z))
        loads.append((frames[prox], -mom[joint] * N.z))

    kd = [qi.diff() - ui for qi, ui in zip(q, u, strict=True)]
    kane = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
    kane.kanes_equations(bodies, loads)

    rep: dict[Any, Any] = {}
    rep.update({ui.diff(): udi for ui, udi in zip(u, uds, strict=True)})
    rep.update({qi.diff(): ui for qi, ui in zip(q, us, strict=True)})
    rep.update(dict(zip(u, us, strict=True)))
    rep.update(dict(zip(q, qs, strict=True)))

    def sub(expr: Any) -> sm.Matrix:
        return sm.Matrix(expr).xreplace(rep)

    def xy(vec: Any) -> list[Any]:
        return [vec.dot(N.x), vec.dot(N.y)]

    qv, uv, udv = sm.Matrix(qs), sm.Matrix(us), sm.Matrix(uds)

    # Holonomic pin constraints: phi = r_pin(q) - (px, py); J = d r_pin / d q.
    pin_pts = [
        pts[_SEGMENT_POINTS[f][0]].pos_from(origin) + pin_s[f] * L[f] * uvec[f] + pin_t[f] * nvec[f]
        for f in FEET
    ]
    r_pin = sub([xy(r) for r in pin_pts])  # (2, 2)
    jac = r_pin.reshape(4, 1).jacobian(qv)
    jdot_u = (jac * uv).jacobian(qv) * uv

    pos = sub([xy(pts[n].pos_from(origin)) for n in POINTS])
    com_pos = sub([xy(G.pos_from(origin)) for G in coms])
    com_vel = sub([xy(G.vel(N)) for G in coms])
    # a = Jc(q) q_ddot + Jcdot(q, q_dot) q_dot with Jc = d v / d u, q_dot = u.
    vflat = com_vel.reshape(2 * len(SEGMENTS), 1)
    acc = vflat.jacobian(uv) * udv + vflat.jacobian(qv) * uv
    com_acc = acc.reshape(len(SEGMENTS), 2)

    dyn = [sub(kane.mass_matrix), sub(kane.forcing), jac, jdot_u]
    kin = [pos, com_pos, com_vel, com_acc, r_pin]
    return _Model(
        dynamics=sm.lambdify([list(qs), list(us), p_syms], dyn, modules="numpy", cse=True),
        kinematics=sm.lambdify(
            [list(qs), list(us), list(uds), p_syms], kin, modules="numpy", cse=True
        ),
    )


def _check_pins(
    pins: Mapping[str, Sequence[float]] | None,
) -> dict[str, tuple[float, float, float, float]]:
    out: dict[str, tuple[float, float, float, float]] = {}
    for name, value in (pins or {}).items():
        if name not in FEET:
            raise ValueError(f"cannot pin {name!r}; expected one of {FEET}")
        vals = tuple(float(v) for v in value)
        if len(vals) != 4:
            raise ValueError(f"pin for {name!r} must be (s, t, px, py)")
        out[name] = vals  # type: ignore[assignment]
    return out


def _params(
    chain: BilateralChain,
    moments: ArrayLike,
    gravity: float,
    pins: Mapping[str, tuple[float, float, float, float]],
) -> list[float]:
    """Flatten parameters in the order used by :func:`_build`."""
    mom = np.asarray(moments, dtype=float)
    if mom.shape != (len(JOINTS),):
        raise ValueError(f"moments must have shape ({len(JOINTS)},), got {mom.shape}")
    a, b = (float(v) for v in chain.hip_l)
    st = [v for f in FEET for v in (pins[f][:2] if f in pins else (0.0, 0.0))]
    return [
        *(float(getattr(chain, field)[k]) for field in _FIELDS for k in SEGMENTS),
        float(gravity),
        *(float(v) for v in mom),
        a,
        b,
        *(float(v) for v in st),
    ]


def _rows(pins: Mapping[str, Any]) -> list[int]:
    """Rows of the stacked (4, 9) pin Jacobian that are active."""
    return [r for k, f in enumerate(FEET) if f in pins for r in (2 * k, 2 * k + 1)]


def _solve(
    model: _Model, qv: NDArray[np.float64], uv: NDArray[np.float64], p: list[float], rows: list[int]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """KKT solve: returns ``q_ddot`` (9,) and the multipliers (len(rows),)."""
    mm, f, jac, jdu = (np.asarray(x, dtype=float) for x in model.dynamics(qv, uv, p))
    f = f.reshape(NQ)
    nc = len(rows)
    if nc == 0:
        return np.linalg.solve(mm, f), np.zeros(0)
    jr = jac[rows]
    kkt = np.zeros((NQ + nc, NQ + nc))
    kkt[:NQ, :NQ] = mm
    kkt[:NQ, NQ:] = -jr.T
    kkt[NQ:, :NQ] = jr
    rhs = np.concatenate([f, -jdu.reshape(4)[rows]])
    sol = np.linalg.solve(kkt, rhs)
    return sol[:NQ], sol[NQ:]


def forward_dynamics(
    chain: BilateralChain,
    q: ArrayLike,
    qdot: ArrayLike,
    *,
    moments: ArrayLike = (0.0,) * 6,
    gravity: float = 9.81,
    pins: Mapping[str, Sequence[float]] | None = None,
) -> dict[str, Any]:
    """Forward dynamics of the two-legged chain at one state.

    Parameters
    ----------
    chain : BilateralChain
        Segment parameters.
    q : array_like, shape (9,)
        Generalized coordinates (m, rad), see the module docstring.
    qdot : array_like, shape (9,)
        Generalized velocities (m/s, rad/s).
    moments : array_like, shape (6,)
        Joint moments (N m) in :data:`JOINTS` order, proximal on distal.
    gravity : float
        g (m/s^2); gravity vector is ``(0, -g)``.
    pins : dict, optional
        ``{"foot" | "foot_l": (s, t, px, py)}``; the state must satisfy them.

    Returns
    -------
    dict
        ``points`` (dict name -> (2,), m), ``com`` (7, 2) m, ``com_velocity``
        (7, 2) m/s, ``omega`` (7,) rad/s, ``qddot`` (9,), ``com_acceleration``
        (7, 2) m/s^2 (``J q_ddot + Jdot q_dot``), ``alpha`` (7,) rad/s^2,
        ``pin_force`` (dict foot -> (2,) N, ground on foot; zeros if the foot
        is not pinned). Per-segment arrays are in :data:`SEGMENTS` order.
    """
    pins_ = _check_pins(pins)
    qv = np.asarray(q, dtype=float).reshape(NQ)
    uv = np.asarray(qdot, dtype=float).reshape(NQ)
    model = _build()
    p = _params(chain, moments, gravity, pins_)
    qdd, lam = _solve(model, qv, uv, p, _rows(pins_))
    pos, com, com_vel, com_acc, _ = (
        np.asarray(x, dtype=float) for x in model.kinematics(qv, uv, qdd, p)
    )
    pin_force = {f: np.zeros(2) for f in FEET}
    k = 0
    for f in FEET:
        if f in pins_:
            pin_force[f] = lam[k : k + 2].copy()
            k += 2
    idx = list(ANGLE_INDEX)
    return {
        "points": {name: pos[i].copy() for i, name in enumerate(POINTS)},
        "com": com,
        "com_velocity": com_vel,
        "omega": uv[idx].copy(),
        "qddot": qdd,
        "com_acceleration": com_acc,
        "alpha": qdd[idx].copy(),
        "pin_force": pin_force,
    }


def state_derivative(
    chain: BilateralChain,
    *,
    moments: ArrayLike = (0.0,) * 6,
    gravity: float = 9.81,
    pins: Mapping[str, Sequence[float]] | None = None,
) -> Callable[[float, NDArray[np.float64]], NDArray[np.float64]]:
    """``f(t, y) -> dy/dt`` for ``y = [q, q_dot]`` (for ``solve_ivp``).

    Same dynamics as :func:`forward_dynamics` with the parameter flattening
    hoisted out and the kinematic outputs skipped.
    """
    pins_ = _check_pins(pins)
    model = _build()
    p = _params(chain, moments, gravity, pins_)
    rows = _rows(pins_)

    def rhs(_time: float, y: NDArray[np.float64]) -> NDArray[np.float64]:
        qdd, _ = _solve(model, y[:NQ], y[NQ:], p, rows)
        return np.concatenate([y[NQ:], qdd])

    return rhs


def mechanical_energy(
    chain: BilateralChain, result: dict[str, Any], gravity: float = 9.81
) -> tuple[float, float]:
    """Kinetic and potential energy from a :func:`forward_dynamics` result.

    ``T = sum(m |v|^2 / 2 + I w^2 / 2)``, ``V = sum(m g y_com)``.

    Returns
    -------
    tuple of float
        ``(T, V)`` in J.
    """
    m = np.array([chain.mass[k] for k in SEGMENTS])
    inert = np.array([chain.inertia[k] for k in SEGMENTS])
    v = result["com_velocity"]
    w = result["omega"]
    kinetic = 0.5 * float(np.sum(m * np.sum(v**2, axis=1)) + np.sum(inert * w**2))
    potential = float(gravity * np.sum(m * result["com"][:, 1]))
    return kinetic, potential


def random_chain(rng: np.random.Generator) -> BilateralChain:
    """Plausible adult-like, slightly asymmetric segment parameters.

    Right leg and HAT as ``tests/oracle.py``: lengths about 0.15/0.43/0.45/
    0.55 m and masses about 1/3.5/8/45 kg (each +-15 %), inertia ``m (k L)^2``
    with Winter-like radii of gyration (+-15 %), CoM fraction in [0.3, 0.7],
    offsets in [-0.03, 0.03] m. Left leg: the right leg's length, mass and
    inertia each times a factor in [0.95, 1.05] (never exactly 1), CoM
    fraction +-0.03 and offset +-0.005 m from the right's. Left hip
    ``(a, b)`` with ``a`` in [-0.05, 0.05] and ``b`` in [-0.03, 0.03] m.
    """
    base_len = {"foot": 0.15, "shank": 0.43, "thigh": 0.45, "hat": 0.55}
    base_mass = {"foot": 1.0, "shank": 3.5, "thigh": 8.0, "hat": 45.0}
    right = ("foot", "shank", "thigh", "hat")
    length = {k: base_len[k] * rng.uniform(0.85, 1.15) for k in right}
    mass = {k: base_mass[k] * rng.uniform(0.85, 1.15) for k in right}
    inertia = {
        k: mass[k] * (_GYRATION[k] * rng.uniform(0.85, 1.15) * length[k]) ** 2 for k in right
    }
    com = {k: rng.uniform(0.3, 0.7) for k in right}
    off = {k: rng.uniform(-0.03, 0.03) for k in right}

    def factor() -> float:
        return float(rng.choice([-1.0, 1.0]) * rng.uniform(0.005, 0.05) + 1.0)

    for k in ("foot", "shank", "thigh"):
        kl = f"{k}_l"
        length[kl] = length[k] * factor()
        mass[kl] = mass[k] * factor()
        inertia[kl] = inertia[k] * factor()
        com[kl] = com[k] + rng.uniform(-0.03, 0.03)
        off[kl] = off[k] + rng.uniform(-0.005, 0.005)
    hip_l = (float(rng.uniform(-0.05, 0.05)), float(rng.uniform(-0.03, 0.03)))

    def order(d: dict[str, float]) -> dict[str, float]:
        return {k: float(d[k]) for k in SEGMENTS}

    return BilateralChain(
        length=order(length),
        mass=order(mass),
        inertia=order(inertia),
        com=order(com),
        com_offset=order(off),
        hip_l=hip_l,
    )


def pin_points(
    chain: BilateralChain, q: ArrayLike, pins: Mapping[str, Sequence[float]]
) -> dict[str, NDArray[np.float64]]:
    """Current position (m) of each pinned foot material point ``(s, t)``."""
    pins_ = _check_pins(pins)
    qv = np.asarray(q, dtype=float).reshape(NQ)
    p = _params(chain, (0.0,) * 6, 0.0, pins_)
    zeros = np.zeros(NQ)
    r_pin = np.asarray(_build().kinematics(qv, zeros, zeros, p)[4], dtype=float)
    return {f: r_pin[k].copy() for k, f in enumerate(FEET) if f in pins_}


def pin_jacobian(
    chain: BilateralChain, q: ArrayLike, pins: Mapping[str, Sequence[float]]
) -> NDArray[np.float64]:
    """Stacked Jacobian ``d r_pin / d q`` of the pinned points, (2 n_pins, 9)."""
    pins_ = _check_pins(pins)
    qv = np.asarray(q, dtype=float).reshape(NQ)
    p = _params(chain, (0.0,) * 6, 0.0, pins_)
    jac = np.asarray(_build().dynamics(qv, np.zeros(NQ), p)[2], dtype=float)
    return jac[_rows(pins_)]


def random_state(
    rng: np.random.Generator,
    chain: BilateralChain,
    pins: Sequence[str] = ("foot",),
) -> tuple[NDArray[np.float64], NDArray[np.float64], dict[str, tuple[float, float, float, float]]]:
    """Plausible posture and velocities consistent with the requested pins.

    Each foot near horizontal pointing forward, shank and thigh pointing down
    with knee flexion ``th_thigh - th_shank`` in [0, 60] deg (the two legs
    drawn independently), HAT near upright; angular velocities within
    +-5 rad/s, hip velocity within +-1.5 m/s, hip at x in [-0.5, 0.5] m,
    y in [0.8, 1.0] m. For each pinned foot a material point ``s`` in
    [-0.3, 1.0], ``t`` in [-0.06, 0] m is drawn; if any foot is pinned the
    whole chain is translated so that the first pinned foot's point lies at
    ``(px, py)``, px in [-0.5, 0.5] m, py in [-0.02, 0.02] m, and every pin is
    then placed where its material point is. ``q_dot`` is orthogonally
    projected onto the null space of the pin Jacobian, so the pinned points
    have zero velocity.

    Parameters
    ----------
    rng : numpy.random.Generator
        Random source.
    chain : BilateralChain
        Chain (its geometry fixes where the pinned points are).
    pins : sequence of str
        Feet to pin: ``()``, ``("foot",)``, ``("foot_l",)`` or both.

    Returns
    -------
    q, qdot : ndarray, shape (9,)
        State satisfying the pins.
    pins : dict
        ``{foot: (s, t, px, py)}`` for :func:`forward_dynamics`.
    """
    names = tuple(pins)
    for f in names:
        if f not in FEET:
            raise ValueError(f"cannot pin {f!r}; expected one of {FEET}")
    if len(set(names)) != len(names):
        raise ValueError("duplicate pin")
    leg: dict[str, float] = {}
    for sfx in ("", "_l"):
        leg[f"foot{sfx}"] = rng.uniform(-0.3, 0.3)
        leg[f"shank{sfx}"] = -np.pi / 2 - rng.uniform(-0.3, 0.4)
        leg[f"thigh{sfx}"] = leg[f"shank{sfx}"] + np.deg2rad(rng.uniform(0.0, 60.0))
    th_hat = np.pi / 2 + rng.uniform(-0.3, 0.3)
    hip = np.array([rng.uniform(-0.5, 0.5), rng.uniform(0.8, 1.0)])
    q = np.array(
        [
            hip[0],
            hip[1],
            th_hat,
            leg["thigh"],
            leg["shank"],
            leg["foot"],
            leg["thigh_l"],
            leg["shank_l"],
            leg["foot_l"],
        ]
    )
    qdot = np.concatenate([rng.uniform(-1.5, 1.5, size=2), rng.uniform(-5.0, 5.0, size=7)])
    if not names:
        return q, qdot, {}
    st = {f: (float(rng.uniform(-0.3, 1.0)), float(rng.uniform(-0.06, 0.0))) for f in names}
    target = np.array([rng.uniform(-0.5, 0.5), rng.uniform(-0.02, 0.02)])
    dummy = {f: (*st[f], 0.0, 0.0) for f in names}
    q[:2] += target - pin_points(chain, q, dummy)[names[0]]
    where = pin_points(chain, q, dummy)
    out = {f: (*st[f], float(where[f][0]), float(where[f][1])) for f in names}
    jac = pin_jacobian(chain, q, out)
    qdot = qdot - np.linalg.pinv(jac) @ (jac @ qdot)
    return q, qdot, out
