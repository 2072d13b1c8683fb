"""Static optimisation: the joint moments shared among muscles, every frame at once.

Per frame, with moment arms ``R`` (joints × muscles), maximum forces ``F_max``, the joint
moments ``m`` (Hof & Otten eq. 6: ``m = R f``) and an exponent ``p > 1``::

    minimise   Σ_i (f_i / F_max,i)^p  +  Σ_j (M_res,j / M_ref)^2
    subject to R f + M_res = m,   0 <= f_i <= F_max,i

``M_res`` is a reserve moment per joint, a costly ideal actuator (``M_ref`` small, 1 N m by
default, as OpenSim's reserve actuators of optimal force 1 N m): it takes what the muscles
cannot make and next to nothing otherwise. Its cost stays quadratic for every ``p`` (OpenSim
gives reserves the muscles' exponent): what a reserve takes where the muscles saturate is set by
the constraint, not by its exponent, and the quadratic keeps the dual's curvature at least
``(p / 2) M_ref²`` in every direction, which a power ``p`` would not (it vanishes at 0 for ``p < 2``
and is unbounded for ``p > 2``). At ``p = 1`` the muscles' cost is linear and its minimiser
not unique in general, so ``p`` must exceed 1.

With the activations ``a = f / F_max``, ``A = R diag(F_max)``, the cost scaled by ``1/p`` and
``e = 1 / (p - 1)``, the problem is strictly convex, and its dual has one unknown per joint:
the minimiser is ``a = clip(Aᵀλ, 0, 1)^e`` and ``M_res = (p / 2) M_ref² λ``, and ``λ`` solves
``A a(λ) + M_res(λ) = m``, the gradient of the concave, continuously differentiable dual.
Newton's method on that equation runs on all frames at once: each step is one (joints ×
joints) solve per frame (Cramer's rule), and the frames already solved drop out. For ``p =
2`` the map is piecewise linear and the step a semismooth Newton step (a primal-dual
active-set method: the closed form of the equality-constrained least squares on the muscles
off their bounds, the others clamped). The full step is taken where it raises the dual
(Armijo, ``p = 2``) or where the dual's slope along it is still above ``-``:data:`OVERSHOOT`
of its start. Elsewhere, for ``p = 2``, the step goes to the exact maximum along it (the dual
is piecewise quadratic there: the kinks of its slope sorted, where muscles meet bounds); for
another ``p`` a safeguarded Newton iteration on that slope (the residual projected on the
step: no cancellation near the solution) finds a length where the slope lies between
``-``:data:`OVERSHOOT` and :data:`SLOPE_SHARE` of its start: near the line's maximum, the
dual risen or fallen by no more than ``OVERSHOOT`` of its first-order gain.
Where an activation is below :data:`ACTIVATION_FLOOR` its curvature ``da/ds`` is taken at the
floor (for ``p > 2`` it grows without bound at 0): the line search makes up for the model.

``p = 2`` starts from the unbounded least-norm solution ``λ = (A Aᵀ + M_ref² I)⁻¹ m``; another
``p`` from the ``p = 2`` solution (to :data:`START_TOLERANCE`), with the λ whose ``Aᵀλ`` is
closest (least squares over the muscles on) to ``a^(p - 1)`` of its activations ``a``: exact
where no bound is active and every muscle on has the same activation. Inside, frames are
held on the last axis, so that every array operation runs over contiguous frames.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["SharedMoments", "share_moments"]

#: Tolerance on ``|R f + M_res - m|`` per joint, relative to ``1 + |m|``. Units: 1.
TOLERANCE = 1e-10
#: The tolerance of the ``p = 2`` solution that starts another ``p``. Units: 1.
START_TOLERANCE = 1e-4
#: Newton steps at most, per stage (a handful are needed; the bound is for the rare hard frame).
MAX_ITERATIONS = 100
#: Steps of a line search at most.
MAX_SEARCH = 30
#: A step is long enough where the dual's slope along it has fallen below this share of its
#: start, and not too long while it is above minus :data:`OVERSHOOT` of it (then the dual has
#: risen, or fallen by no more than that share of the first-order gain). Units: 1.
SLOPE_SHARE = 0.1
OVERSHOOT = 1e-3
#: Armijo's share of the first-order gain that the full step must make (``p = 2``). Units: 1.
ARMIJO = 1e-4
#: The activation below which ``da/ds`` is that at the floor. Units: 1.
ACTIVATION_FLOOR = 1e-6
#: Added to the unit diagonal of a scaled Newton matrix singular to round-off (a Levenberg
#: term of 1e-12 of each direction's own curvature). Units: 1.
RIDGE = 1e-12


@dataclass(frozen=True)
class SharedMoments:
    """Muscle forces and reserve moments from :func:`share_moments`.

    Parameters
    ----------
    force : ndarray, shape (n_frames, n_muscles)
        Muscle forces, 0 … F_max. Units: N.
    reserve : ndarray, shape (n_frames, n_joints)
        Reserve moments, proximal on distal segment (DESIGN §1). Units: N m.
    iterations : int
        Newton steps taken (both stages for ``p != 2``).
    converged : ndarray of bool, shape (n_frames,)
        Frames whose moments are matched to :data:`TOLERANCE`.

    Examples
    --------
    >>> SharedMoments(np.zeros((1, 2)), np.zeros((1, 1)), 0, np.ones(1, bool)).force.shape
    (1, 2)
    """

    force: np.ndarray
    reserve: np.ndarray
    iterations: int
    converged: np.ndarray


def share_moments(
    arms: np.ndarray,
    max_force: np.ndarray,
    moments: np.ndarray,
    *,
    reserve: float = 1.0,
    exponent: float = 2.0,
) -> SharedMoments:
    """Share joint moments among muscles by static optimisation (module docstring).

    Parameters
    ----------
    arms : ndarray, shape (n_frames, n_joints, n_muscles)
        Moment arms, DESIGN §1 signs (the moment of the proximal on the distal segment per N).
        Units: m.
    max_force : ndarray, shape (n_muscles,)
        Maximum isometric forces, > 0. Units: N.
    moments : ndarray, shape (n_frames, n_joints)
        Joint moments to match (proximal on distal segment), finite. Units: N m.
    reserve : float, default 1.0
        ``M_ref``: the reserve moment whose cost equals a fully active muscle's. Units: N m.
    exponent : float, default 2.0
        ``p`` of the muscles' cost ``Σ (f / F_max)^p``, > 1. Units: 1.

    Returns
    -------
    SharedMoments
        Forces, reserves, the number of Newton steps and which frames converged.

    Examples
    --------
    >>> arms = np.array([[[-0.05, -0.05]]])  # two plantarflexors at one joint
    >>> max_force = np.array([1000.0, 3000.0])
    >>> shared = share_moments(arms, max_force, np.array([[-100.0]]))
    >>> shared.force.round().tolist()  # in proportion to F_max², the reserve next to nothing
    [[200.0, 1800.0]]
    >>> shared.reserve.round(3).tolist()  # a 1 N m reserve costs as much as a full muscle
    [[-0.004]]
    >>> cubic = share_moments(arms, max_force, np.array([[-100.0]]), exponent=3.0)
    >>> cubic.force.round().tolist()  # p = 3: in proportion to F_max^1.5
    [[323.0, 1677.0]]
    """
    n_joints = arms.shape[1]
    diagonal = np.arange(n_joints)
    # Frames last: A = R diag(F_max) as (joints, muscles, frames), m as (joints, frames).
    matrix = np.ascontiguousarray(np.moveaxis(arms * max_force, 0, -1))
    target = np.ascontiguousarray(moments.T)
    gram = np.einsum("jin,kin->jkn", matrix, matrix)
    gram[diagonal, diagonal] += reserve**2
    lam = _solve(gram, target)
    loose = TOLERANCE if exponent == 2.0 else START_TOLERANCE
    lam, activation, converged, iterations = _newton(matrix, target, lam, 1.0, reserve**2, loose)
    if exponent != 2.0:
        on = (activation > 0).astype(float)
        normal = np.einsum("jin,in,kin->jkn", matrix, on, matrix)
        normal[diagonal, diagonal] += reserve**2
        wanted = np.einsum("jin,in->jn", matrix, on * activation ** (exponent - 1.0))
        # The reserves keep theirs: (p / 2) M_ref² λ_p = M_ref² λ_2.
        lam = _solve(normal, wanted + reserve**2 * 2.0 / exponent * lam)
        e, weight = 1.0 / (exponent - 1.0), 0.5 * exponent * reserve**2
        lam, activation, converged, more = _newton(matrix, target, lam, e, weight, TOLERANCE)
        iterations += more
    force = activation.T * max_force
    made = np.einsum("nji,ni->nj", arms, force)
    # The reserves take the last round-off too, so that R f + M_res = m holds exactly.
    return SharedMoments(force, moments - made, iterations, converged)


def _activation(s: np.ndarray, e: float) -> tuple[np.ndarray, np.ndarray]:
    """``a = clip(s, 0, 1)^e`` and ``da/ds`` (0 off the box, at the floor below it)."""
    inside = (s > 0.0) & (s < 1.0)
    if e == 1.0:
        return np.clip(s, 0.0, 1.0), inside.astype(float)
    a = np.clip(s, 0.0, 1.0) ** e
    low = ACTIVATION_FLOOR ** (1.0 / e)
    return a, np.where(inside, e * np.maximum(a, ACTIVATION_FLOOR) / np.maximum(s, low), 0.0)


def _newton(
    matrix: np.ndarray,
    target: np.ndarray,
    lam: np.ndarray,
    e: float,
    weight: float,
    tolerance: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Newton steps with a line search until ``m - A a(λ) - w λ`` is within tolerance.

    Frames last: ``matrix`` (k, n_muscles, n), ``target`` and ``lam`` (k, n); ``w = (p / 2)
    M_ref²``. Returns λ, the activations (n_muscles, n), which frames converged and the number
    of steps taken.
    """
    n_frames = target.shape[1]
    lam = lam.copy()
    scale = 1.0 + np.abs(target)
    s = np.einsum("jin,jn->in", matrix, lam)
    a, curvature = _activation(s, e)
    residual = target - np.einsum("jin,in->jn", matrix, a) - weight * lam
    activation = a.copy()
    converged = np.zeros(n_frames, bool)
    rows = np.arange(n_frames)
    chosen, m, x = matrix, target, lam
    iterations = 0
    while True:
        done = np.all(np.abs(residual) <= tolerance * scale[:, rows], axis=0)
        converged[rows[done]] = True
        if done.all() or iterations == MAX_ITERATIONS:
            return lam, activation, converged, iterations
        if done.any():
            # compress keeps the frames contiguous (a boolean index on the last axis would not).
            rows, chosen, m, x, s, a, curvature, residual = (
                v.compress(~done, axis=-1) for v in (rows, chosen, m, x, s, a, curvature, residual)
            )
        iterations += 1
        # Newton direction; H = A diag(da/ds) Aᵀ + w I is positive definite.
        hessian = np.einsum("jin,in,kin->jkn", chosen, curvature, chosen)
        hessian[np.arange(hessian.shape[0]), np.arange(hessian.shape[0])] += weight
        step = _solve(hessian, residual, scaled=e != 1.0)
        u = np.einsum("jin,jn->in", chosen, step)
        t, found = _search(s, u, x, step, m, a, residual, e, weight)
        x = x + t * step
        s = s + t * u
        a, curvature = _activation(s, e) if found is None else found
        residual = m - np.einsum("jin,in->jn", chosen, a) - weight * x
        lam[:, rows] = x
        activation[:, rows] = a


def _search(
    s: np.ndarray,
    u: np.ndarray,
    lam: np.ndarray,
    step: np.ndarray,
    target: np.ndarray,
    a: np.ndarray,
    residual: np.ndarray,
    e: float,
    weight: float,
) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray] | None]:
    """The step length along ``step`` (:data:`SLOPE_SHARE`, :data:`ARMIJO`), frames last.

    ``s = Aᵀλ``, ``u = Aᵀd`` (n_muscles, n); ``lam``, ``step``, ``target`` (k, n); ``a`` the
    activations at ``s``. Returns the lengths and, where every frame takes the full step, the
    activations and their ``da/ds`` there (else None).
    """

    def slope(t, s, u, lam, step, target):
        # φ'(t) = dᵀ(m − A a − w λ) at λ + t d, -φ''(t), and a, da/ds there.
        a, da = _activation(s + t * u, e)
        value = np.einsum("jn,jn->n", step, target - weight * (lam + t * step))
        value -= np.einsum("in,in->n", u, a)
        bend = np.einsum("in,in,in->n", u, da, u) + weight * np.einsum("jn,jn->n", step, step)
        return value, bend, (a, da)

    rise = np.einsum("jn,jn->n", step, residual)
    t = np.ones(s.shape[1])
    end, bend, found = slope(t, s, u, lam, step, target)
    short = end < -OVERSHOOT * rise
    if e == 1.0:
        # p = 2: the full step where it raises the dual by Armijo's share of the first order.
        gain = (
            np.einsum("jn,jn->n", step, target - weight * (lam + 0.5 * step))
            - _conjugate(s + u, found[0]).sum(0)
            + _conjugate(s, a).sum(0)
        )
        short &= gain < ARMIJO * rise
    if not short.any():
        return t, found
    if e == 1.0:
        # p = 2: the dual along the step is piecewise quadratic, its maximum found at once.
        index = np.flatnonzero(short)
        t[index] = _exact_step(
            s[:, index].T,
            u[:, index].T,
            weight * np.einsum("jn,jn->n", step[:, index], step[:, index]),
            rise[index],
        )
        return t, None
    # Safeguarded Newton on φ' over the bracket [lo, hi] (φ'(lo) > 0 > φ'(hi)), from t = 1.
    index = np.flatnonzero(short)
    open_, ss, uu, ll, dd, mm = index, *(v[:, index] for v in (s, u, lam, step, target))
    goal, floor = SLOPE_SHARE * rise[index], -OVERSHOOT * rise[index]
    lo, hi = np.zeros(index.size), np.ones(index.size)
    trial, value, bend, last = hi.copy(), end[index], bend[index], np.full(index.size, np.inf)
    for _ in range(MAX_SEARCH):
        with np.errstate(divide="ignore", invalid="ignore"):
            newton = trial + value / bend
        # Bisect where Newton leaves the bracket or the last step did not halve |φ'|.
        inside = (newton > lo) & (newton < hi) & (np.abs(value) <= 0.5 * last)
        trial = np.where(inside, newton, 0.5 * (lo + hi))
        last = np.abs(value)
        value, bend, _ = slope(trial, ss, uu, ll, dd, mm)
        ok = (value <= goal) & (value >= floor)
        t[open_[ok]] = trial[ok]
        up = value > 0
        lo, hi = np.where(up, trial, lo), np.where(up, hi, trial)
        if ok.all():
            return t, None
        keep = ~ok
        open_, goal, floor, lo, hi, trial, value, bend, last = (
            v[keep] for v in (open_, goal, floor, lo, hi, trial, value, bend, last)
        )
        ss, uu, ll, dd, mm = (v.compress(keep, axis=-1) for v in (ss, uu, ll, dd, mm))
    # The bracket has closed on a kink (p > 2: a muscle turning on, its slope unbounded
    # there): the end that still rises, or if none did the other, which starts the next step
    # on the kink.
    t[open_] = np.where(lo > 0, lo, hi)
    return t, None


def _exact_step(
    s: np.ndarray, u: np.ndarray, reserve_curvature: np.ndarray, slope_at_zero: np.ndarray
) -> np.ndarray:
    """The step length ``t`` that maximises the dual along ``λ + t d``, per frame.

    ``s = Aᵀλ`` and ``u = Aᵀd`` of the muscles (n, n_muscles). Along d the dual's slope
    ``φ'(t) = dᵀ(m − B x(λ + t d))`` decreases linearly between kinks, where a muscle enters
    its box (the curvature ``-φ''`` grows by ``u_i²``) or leaves it (shrinks by ``u_i²``); the
    reserves always add ``M_ref² |d|²``. Its root lies on the piece where it turns negative.
    """
    muscle, arm = s, u
    with np.errstate(divide="ignore", invalid="ignore"):
        at_zero, at_one = -muscle / arm, (1.0 - muscle) / arm
    # Rising (u > 0) a muscle enters at the 0 bound and leaves at 1, falling the other way.
    enters = np.where(arm > 0, at_zero, at_one)
    leaves = np.where(arm > 0, at_one, at_zero)
    kinks = np.concatenate([enters, leaves], axis=1)
    change = np.concatenate([arm**2, -(arm**2)], axis=1)
    ahead = np.isfinite(kinks) & (kinks > 0)
    kinks, change = np.where(ahead, kinks, np.inf), np.where(ahead, change, 0.0)
    # No kink before the Newton step's end: the full step is the exact one.
    t = np.ones(s.shape[0])
    bent = kinks.min(axis=1) < 1.0
    if not bent.any():
        return t
    slope_at_zero, reserve_curvature = slope_at_zero[bent], reserve_curvature[bent]
    muscle, arm, kinks, change = muscle[bent], arm[bent], kinks[bent], change[bent]
    order = np.argsort(kinks, axis=1)
    kinks = np.take_along_axis(kinks, order, axis=1)
    change = np.take_along_axis(change, order, axis=1)
    free = (muscle > 0) & (muscle < 1)
    curvature = np.where(free, arm**2, 0.0).sum(1) + reserve_curvature
    # Curvature on each piece [start_k, start_k+1) and φ' at its start.
    curvatures = curvature[:, None] + np.concatenate(
        [np.zeros((muscle.shape[0], 1)), np.cumsum(change, axis=1)], axis=1
    )
    starts = np.concatenate([np.zeros((muscle.shape[0], 1)), kinks], axis=1)
    lengths = np.diff(np.where(np.isfinite(starts), starts, 0.0), axis=1)
    lengths = np.where(np.isfinite(kinks), lengths, 0.0)
    slopes = slope_at_zero[:, None] - np.concatenate(
        [np.zeros((muscle.shape[0], 1)), np.cumsum(curvatures[:, :-1] * lengths, axis=1)], axis=1
    )
    # The last piece whose start still rises (the first always does: a Newton ascent).
    rising = (slopes >= 0) & np.isfinite(starts)
    piece = rising.shape[1] - 1 - np.argmax(rising[:, ::-1], axis=1)
    pick = piece[:, None]
    start = np.take_along_axis(starts, pick, axis=1)[:, 0]
    bend = np.take_along_axis(curvatures, pick, axis=1)[:, 0]
    t[bent] = start + np.take_along_axis(slopes, pick, axis=1)[:, 0] / bend
    return t


def _conjugate(s: np.ndarray, a: np.ndarray) -> np.ndarray:
    """``φ*(s) = max over 0 <= a <= 1 of s a - a²/2`` at ``a = clip(s, 0, 1)`` (p = 2)."""
    return np.where(s < 1.0, 0.5 * s * a, s - 0.5)


def _solve(matrix: np.ndarray, rhs: np.ndarray, scaled: bool = False) -> np.ndarray:
    """``matrix⁻¹ rhs`` per frame, frames last: (k, k, n) symmetric positive definite, (k, n).

    Cramer's rule to 3 × 3. ``scaled``: on the matrix scaled to a unit diagonal (``D^-1/2 H
    D^-1/2``, entries at most 1 in size), so that curvatures of very different size (p > 2
    near an activation of 0) do not overflow; where that matrix is singular to round-off (one
    curvature 1e30 times the others) :data:`RIDGE` is added to its diagonal, so that it still
    gives a step.
    """
    k = matrix.shape[0]
    if k == 1:
        return rhs / matrix[0]
    if k > 3:
        solved = np.linalg.solve(np.moveaxis(matrix, -1, 0), rhs.T[..., None])[..., 0]
        return np.ascontiguousarray(solved.T)
    pairs = ((0, 1),) if k == 2 else ((0, 1), (0, 2), (1, 2))
    if not scaled:
        diagonal = [matrix[i, i] for i in range(k)]
        return _cramer(diagonal, [matrix[i, j] for i, j in pairs], rhs)[0]
    scale = 1.0 / np.sqrt(matrix[np.arange(k), np.arange(k)])
    off = [matrix[i, j] * scale[i] * scale[j] for i, j in pairs]
    solved, determinant = _cramer([1.0] * k, off, rhs * scale)
    singular = np.flatnonzero(determinant <= 1e3 * RIDGE)
    if singular.size:
        ridge = [1.0 + RIDGE] * k
        solved[:, singular] = _cramer(
            ridge, [h[singular] for h in off], (rhs * scale)[:, singular]
        )[0]
    return solved * scale


def _cramer(
    diagonal: list, off: list[np.ndarray], rhs: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Cramer's rule for a symmetric 2 × 2 or 3 × 3 matrix per frame, frames last: its diagonal
    and off-diagonal entries ((0, 1) or (0, 1), (0, 2), (1, 2)); the solution and determinant."""
    if len(off) == 1:
        (a, d), (b,) = diagonal, off
        determinant = a * d - b * b
        solved = np.stack([d * rhs[0] - b * rhs[1], a * rhs[1] - b * rhs[0]])
    else:
        (h00, h11, h22), (h01, h02, h12) = diagonal, off
        # The adjugate (cofactors).
        c00, c01, c02 = h11 * h22 - h12 * h12, h02 * h12 - h01 * h22, h01 * h12 - h02 * h11
        c11, c12, c22 = h00 * h22 - h02 * h02, h01 * h02 - h00 * h12, h00 * h11 - h01 * h01
        b0, b1, b2 = rhs
        solved = np.stack(
            [
                c00 * b0 + c01 * b1 + c02 * b2,
                c01 * b0 + c11 * b1 + c12 * b2,
                c02 * b0 + c12 * b1 + c22 * b2,
            ]
        )
        determinant = h00 * c00 + h01 * c01 + h02 * c02
    with np.errstate(divide="ignore", invalid="ignore"):
        return solved / determinant, determinant
