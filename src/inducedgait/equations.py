"""Newton–Euler equations of a planar tree in rectangular coordinates, for all frames at once.

Hof & Otten (2005) write, per frame, one linear system ``A x = c`` whose unknowns are the joint
forces, the segments' CoM and angular accelerations and, in stance, the ground reaction. This
module builds its pieces for every frame of a trial at once (no loop over frames) and, for
reference and for the paper's layout, the dense ``A`` and ``c``.

Symbols (frames first; ``s`` a segment, ``k`` a constraint = a joint or a contact):

=========  ============================================  =======  ==========================
symbol     quantity                                      unit     rows / columns
=========  ============================================  =======  ==========================
``m``      segment mass                                  kg       Newton rows ``2s, 2s+1``
``I``      moment of inertia about the CoM               kg m²    Euler row ``2 n_s + s``
``r``      CoM position                                  m
``d``      lever: constraint point − CoM of the segment  m
``omega``  segment angular velocity                      rad/s
``a``      CoM acceleration (unknown)                    m/s²     columns ``2 n_k + 2s, +1``
``alpha``  angular acceleration (unknown)                rad/s²   column ``2 n_k + 2 n_s + s``
``F``      constraint force (unknown): at a joint, of    N        columns ``2k, 2k+1``
           the distal on the proximal segment; at a
           contact, of the ground on the segment
``f``      applied load on a segment: force (x, y) and   N, N m
           moment about its CoM (gravity, joint
           moments, external loads)
``gamma``  velocity (centripetal) terms of a constraint  m/s²     rows ``3 n_s + 2k, +1``
=========  ============================================  =======  ==========================

Unknowns ``x = [F_joints, F_contacts, a, alpha]``; rows: Newton (2 per segment), Euler (1 per
segment), then two acceleration constraints per joint and per contact. A constraint ``k`` acts on
segment ``s`` with sign ``sigma`` (+1 on a joint's proximal segment and on a contact's segment,
−1 on a joint's distal segment). With ``perp(d) = (-d_y, d_x)``:

* Newton:  ``m_s a_s − Σ_k sigma_ks F_k = f_s``
* Euler:   ``I_s alpha_s − Σ_k sigma_ks perp(d_ks)·F_k = f_s,moment``
* constraint: ``Σ_s sigma_ks (a_s + alpha_s perp(d_ks)) = Σ_s sigma_ks omega_s² d_ks = gamma_k``

i.e. the joint point has the same acceleration on both its segments, and a contact's point (the
centre of pressure) has zero acceleration. An inactive contact's rows read ``F_k = 0``. The one-leg
model in stance gives the paper's 20×20 system (18×18 in swing, with the contact dropped).

In block form ``[[-C^T, M], [0, C]]`` with ``M = diag(m, m, I)`` constant: a saddle-point system
that :mod:`inducedgait.induced` solves through its Schur complement ``C M^-1 C^T``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import Model

__all__ = ["Constraints", "assemble_system", "constraints", "velocity_terms"]


@dataclass(frozen=True)
class Constraints:
    """Which segments each constraint (joints, then contacts) acts on, and the levers.

    Parameters
    ----------
    segment : ndarray of int, shape (n_constraints, 2)
        The segments a constraint acts on (a contact repeats its segment with zero sign).
    sign : ndarray, shape (n_constraints, 2, n_frames)
        ``sigma``: +1 proximal/contact segment, −1 distal segment, 0 for an inactive contact
        (and for a contact's unused second end). Units: 1.
    lever : ndarray, shape (n_constraints, 2, 2, n_frames)
        ``d`` (x, y): the constraint point minus the CoM of each of its segments. Units: m.
    active : ndarray of bool, shape (n_constraints, n_frames)
        False for a contact without ground contact at that frame.

    Notes
    -----
    Frames are last, so that every scalar entry is one contiguous array over frames for the
    element-wise steps of :func:`inducedgait.induced.solve`.

    Examples
    --------
    >>> from inducedgait.model import WINTER_2009, one_leg_model, winter_segments
    >>> model = one_leg_model(winter_segments(70.0, dict.fromkeys(WINTER_2009, 0.4)))
    >>> com = np.zeros((1, 4, 2)); points = np.ones((1, 3, 2)); cop = np.ones((1, 1, 2))
    >>> constraints(model, com, points, cop, np.array([[True]])).segment.tolist()
    [[1, 0], [2, 1], [3, 2], [0, 0]]
    """

    segment: np.ndarray
    sign: np.ndarray
    lever: np.ndarray
    active: np.ndarray


def constraints(
    model: Model,
    com: np.ndarray,
    joint_position: np.ndarray,
    contact_position: np.ndarray,
    contact_active: np.ndarray,
) -> Constraints:
    """Find the signs and levers of every joint and contact constraint at every frame.

    Parameters
    ----------
    model : Model
        The body model.
    com : ndarray, shape (n_frames, n_segments, 2)
        CoM positions, in ``model.segments`` order. Units: m.
    joint_position : ndarray, shape (n_frames, n_joints, 2)
        Joint centres, in ``model.joints`` order. Units: m.
    contact_position : ndarray, shape (n_frames, n_contacts, 2)
        Contact points (centre of pressure), finite also where inactive. Units: m.
    contact_active : ndarray of bool, shape (n_frames, n_contacts)
        Whether each contact touches the ground.

    Returns
    -------
    Constraints
        Segments, signs, levers and activity of the joints, then the contacts.

    Examples
    --------
    >>> from inducedgait.model import WINTER_2009, one_leg_model, winter_segments
    >>> model = one_leg_model(winter_segments(70.0, dict.fromkeys(WINTER_2009, 0.4)))
    >>> c = constraints(model, np.zeros((1, 4, 2)), np.ones((1, 3, 2)), np.ones((1, 1, 2)),
    ...                 np.array([[False]]))
    >>> c.sign[..., 0].tolist()
    [[1.0, -1.0], [1.0, -1.0], [1.0, -1.0], [0.0, 0.0]]
    """
    index = model.segment_index
    pairs = [(index[joint.proximal], index[joint.distal]) for joint in model.joints]
    pairs += [(index[contact.segment],) * 2 for contact in model.contacts]
    segment = np.array(pairs, dtype=int).reshape(-1, 2)
    n_frames, n_joints = joint_position.shape[:2]
    active = np.concatenate(
        [np.ones((n_joints, n_frames), dtype=bool), np.asarray(contact_active, dtype=bool).T]
    )
    sign = np.zeros((len(pairs), 2, n_frames))
    sign[:n_joints, 0], sign[:n_joints, 1] = 1.0, -1.0
    sign[n_joints:, 0] = active[n_joints:]
    point = np.concatenate([joint_position, contact_position], axis=1).transpose(1, 2, 0)
    lever = point[:, None] - com.transpose(1, 2, 0)[segment]
    return Constraints(segment=segment, sign=sign, lever=lever, active=active)


def velocity_terms(constraint: Constraints, omega: np.ndarray) -> np.ndarray:
    """Centripetal terms ``gamma_k = Σ_s sigma_ks omega_s² d_ks`` of every constraint.

    Parameters
    ----------
    constraint : Constraints
        From :func:`constraints`.
    omega : ndarray, shape (n_frames, n_segments)
        Segment angular velocities. Units: rad/s, + counter-clockwise.

    Returns
    -------
    ndarray, shape (n_constraints, 2, n_frames)
        Right-hand side of the acceleration constraints. Units: m/s².

    Examples
    --------
    >>> from inducedgait.model import WINTER_2009, one_leg_model, winter_segments
    >>> model = one_leg_model(winter_segments(70.0, dict.fromkeys(WINTER_2009, 0.4)))
    >>> c = constraints(model, np.zeros((1, 4, 2)), np.ones((1, 3, 2)), np.ones((1, 1, 2)),
    ...                 np.array([[True]]))
    >>> velocity_terms(c, np.array([[2.0, 1.0, 0.0, 0.0]]))[0, :, 0].tolist()  # ankle: 1² - 2²
    [-3.0, -3.0]
    """
    weight = constraint.sign * (omega.T**2)[constraint.segment]
    return np.einsum("kef,keif->kif", weight, constraint.lever)


def assemble_system(
    model: Model, constraint: Constraints, load: np.ndarray, gamma: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The dense system ``A x = c`` of every frame, in the layout of the module docstring.

    Parameters
    ----------
    model : Model
        The body model (masses and inertias).
    constraint : Constraints
        From :func:`constraints`.
    load : ndarray, shape (n_segments, 3, n_sources, n_frames)
        Applied force (x, y) and moment about the CoM on each segment, per source, laid out as
        :func:`inducedgait.induced.source_loads` makes it. Units: N, N m.
    gamma : ndarray, shape (n_constraints, 2, n_sources, n_frames)
        Velocity terms per source (see :func:`velocity_terms`). Units: m/s².

    Returns
    -------
    A : ndarray, shape (n_frames, n, n)
        ``n = 3 n_segments + 2 n_constraints``; inactive contacts have the row ``F = 0``.
        Units: kg, kg m, kg m² (mass and inertia columns), 1 and m (force columns).
    c : ndarray, shape (n_frames, n, n_sources)
        Right-hand sides. Units: N, N m (Newton and Euler rows), m/s² (constraint rows).

    Notes
    -----
    This is the paper's formulation, kept for transparency, tests and the benchmark baseline;
    :func:`inducedgait.induced.solve` gives the same solution faster.

    Examples
    --------
    >>> from inducedgait.model import WINTER_2009, one_leg_model, winter_segments
    >>> model = one_leg_model(winter_segments(70.0, dict.fromkeys(WINTER_2009, 0.4)))
    >>> c = constraints(model, np.zeros((2, 4, 2)), np.ones((2, 3, 2)), np.ones((2, 1, 2)),
    ...                 np.array([[True], [False]]))
    >>> A, rhs = assemble_system(model, c, np.zeros((4, 3, 1, 2)), np.zeros((4, 2, 1, 2)))
    >>> A.shape, rhs.shape
    ((2, 20, 20), (2, 20, 1))
    """
    load = load.transpose(3, 0, 1, 2)
    gamma = gamma.transpose(3, 0, 1, 2)
    n_frames, n_segments = load.shape[:2]
    n_constraints = constraint.segment.shape[0]
    n_force = 2 * n_constraints
    n = n_force + 3 * n_segments
    mass = np.array([segment.mass for segment in model.segments])
    inertia = np.array([segment.inertia for segment in model.segments])
    A = np.zeros((n_frames, n, n))
    c = np.zeros((n_frames, n, load.shape[-1]))
    newton = np.arange(2 * n_segments)
    euler = 2 * n_segments + np.arange(n_segments)
    acceleration_column = n_force + newton
    alpha_column = n_force + 2 * n_segments + np.arange(n_segments)
    A[:, newton, acceleration_column] = np.repeat(mass, 2)
    A[:, euler, alpha_column] = inertia
    c[:, newton] = load[:, :, :2].reshape(n_frames, 2 * n_segments, -1)
    c[:, euler] = load[:, :, 2]
    for k in range(n_constraints):
        rows = 3 * n_segments + 2 * k + np.arange(2)
        columns = 2 * k + np.arange(2)
        for end in (0, 1):
            s = constraint.segment[k, end]
            sigma = constraint.sign[k, end]
            lever = constraint.lever[k, end]
            perp = np.stack([-lever[1], lever[0]], -1)
            # Newton and Euler rows of segment s receive sigma F_k at the constraint point.
            A[:, 2 * s + np.arange(2), columns] -= sigma[:, None]
            A[:, euler[s], columns] -= sigma[:, None] * perp
            # The constraint rows: sigma (a_s + alpha_s perp(d)).
            A[:, rows, acceleration_column[2 * s + np.arange(2)]] += sigma[:, None]
            A[:, rows, alpha_column[s]] += sigma[:, None] * perp
        inactive = ~constraint.active[k]
        A[:, rows, columns] += inactive[:, None]
        c[:, rows] = np.where(inactive[:, None, None], 0.0, gamma[:, k])
    return A, c
