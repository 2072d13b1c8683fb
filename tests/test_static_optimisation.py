"""Static optimisation against scipy (BVLS, SLSQP: independent solvers) and closed forms."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import lsq_linear, minimize

from inducedgait.core.muscle_paths import BODIES, GAIT10DOF18MUSC, path_moment_arms
from inducedgait.core.static_optimisation import share_moments

from .test_muscle_paths import package_angles, random_postures

MAX_FORCE = np.array([path.max_isometric_force for path in GAIT10DOF18MUSC.values()])


def gait_arms(n, seed):
    return path_moment_arms(package_angles(random_postures(n, seed)), dict.fromkeys(BODIES, 1.0))


def bounded_least_squares(arms, max_force, moment, reserve=1.0):
    """The same problem for one frame by scipy's bounded-variable least squares (BVLS).

    The reserves are what the muscles leave, ``M_res = m − R f``, so the cost is
    ``|a|² + |(m − R F a) / M_ref|²`` over ``0 <= a <= 1``: a least-squares problem in the
    activations alone, solved by an active-set method of its own (Stark & Parker 1995).
    """
    n_muscles = arms.shape[1]
    matrix = np.vstack([np.eye(n_muscles), arms * max_force / reserve])
    target = np.concatenate([np.zeros(n_muscles), moment / reserve])
    found = lsq_linear(matrix, target, bounds=(0.0, 1.0), method="bvls", tol=1e-14)
    assert found.success, found.message
    force = found.x * max_force
    return force, moment - arms @ force


@pytest.mark.parametrize("spread", [20.0, 150.0])  # N m: muscles enough, and far too weak
def test_forces_and_reserves_agree_with_scipy_on_random_postures(spread):
    rng = np.random.default_rng(int(spread))
    arms = gait_arms(12, seed=int(spread))
    moments = rng.normal(0.0, spread, (12, 3))
    shared = share_moments(arms, MAX_FORCE, moments)
    assert shared.converged.all()
    for i in range(12):
        force, reserve = bounded_least_squares(arms[i], MAX_FORCE, moments[i])
        # Both solve to round-off; activations ~1e-12 times forces up to 5000 N.
        assert_allclose(shared.force[i], force, atol=1e-6)
        assert_allclose(shared.reserve[i], reserve, atol=1e-6)


@pytest.mark.parametrize(
    ("joints", "muscles"),
    [
        ([2], ["gastrocnemius", "soleus"]),  # the ankle's plantarflexors
        ([0, 1], ["gluteus_maximus", "hamstrings", "biceps_femoris_short_head"]),  # extend, flex
    ],
)
def test_the_closed_form_where_no_bound_is_active(joints, muscles):
    # Moments made by activations well inside their box, of muscles that all pull the same
    # way: no bound binds, and the answer is the least-norm solution x = Bᵀ(BBᵀ)⁻¹m of the
    # equality constraint alone (the reserves among x).
    rng = np.random.default_rng(5)
    chosen = [list(GAIT10DOF18MUSC).index(name) for name in muscles]
    arms = gait_arms(300, seed=5)[:, joints][:, :, chosen]
    max_force = MAX_FORCE[chosen]
    moments = np.einsum("nji,ni->nj", arms * max_force, rng.uniform(0.02, 0.1, (300, len(chosen))))
    n_joints = len(joints)
    eye = np.broadcast_to(np.eye(n_joints), (300, n_joints, n_joints))
    matrix = np.concatenate([arms * max_force, eye], axis=2)
    lam = np.linalg.solve(matrix @ matrix.transpose(0, 2, 1), moments[..., None])[..., 0]
    x = np.einsum("nji,nj->ni", matrix, lam)
    inside = np.all((x[:, : len(chosen)] > 0) & (x[:, : len(chosen)] < 1), axis=1)
    assert inside.sum() > 100  # enough frames to say something
    shared = share_moments(arms[inside], max_force, moments[inside])
    assert_allclose(shared.force, x[inside, : len(chosen)] * max_force, rtol=1e-9, atol=1e-9)
    assert_allclose(shared.reserve, x[inside, len(chosen) :], rtol=1e-9, atol=1e-12)
    assert shared.iterations == 0  # the start is the answer


def test_moments_are_matched_and_forces_stay_in_their_box():
    rng = np.random.default_rng(7)
    arms = gait_arms(2000, seed=7)
    moments = rng.normal(0.0, 100.0, (2000, 3))
    shared = share_moments(arms, MAX_FORCE, moments)
    assert shared.converged.all()
    made = np.einsum("nji,ni->nj", arms, shared.force) + shared.reserve
    assert_allclose(made, moments, rtol=0, atol=1e-9)
    assert np.all(shared.force >= 0) and np.all(shared.force <= MAX_FORCE)


def test_muscles_strong_enough_leave_next_to_nothing_to_the_reserves():
    arms = gait_arms(200, seed=9)
    moments = np.einsum("nji,ni->nj", arms * MAX_FORCE, np.full((200, 9), 0.2))
    shared = share_moments(arms, MAX_FORCE, moments)
    # A reserve costs as a full muscle per 1 N m; the muscles' ~1e2 N m per unit make it
    # worth under a permille of the moment.
    assert np.abs(shared.reserve).max() < 1e-3 * np.abs(moments).max()


def test_a_stronger_reserve_takes_more():
    arms = gait_arms(50, seed=11)
    moments = np.full((50, 3), 60.0)  # within the muscles: a cheaper reserve takes a share
    weak, strong = (share_moments(arms, MAX_FORCE, moments, reserve=r) for r in (1.0, 100.0))
    assert np.all(np.abs(strong.reserve).sum(1) >= np.abs(weak.reserve).sum(1) - 1e-9)
    assert np.abs(strong.reserve).sum() > np.abs(weak.reserve).sum()


def sequential_quadratic(arms, max_force, moment, exponent, reserve=1.0):
    """The same problem for one frame by scipy's SLSQP on the primal, with ``p`` of the cost.

    Unknowns: the activations ``a`` (bounded to [0, 1]) and the reserves ``y = M_res / M_ref``;
    cost ``Σ a^p + Σ y²``; the moments ``R F a + M_ref y = m`` an equality constraint. Returns
    the forces and the cost.
    """
    n_muscles = arms.shape[1]
    matrix = np.hstack([arms * max_force, reserve * np.eye(arms.shape[0])])

    def cost(x):
        return np.sum(x[:n_muscles] ** exponent) + np.sum(x[n_muscles:] ** 2)

    def gradient(x):
        return np.concatenate([exponent * x[:n_muscles] ** (exponent - 1), 2 * x[n_muscles:]])

    found = minimize(
        cost,
        np.concatenate([np.full(n_muscles, 0.1), moment / reserve]),
        jac=gradient,
        bounds=[(0.0, 1.0)] * n_muscles + [(None, None)] * arms.shape[0],
        constraints=[{"type": "eq", "fun": lambda x: matrix @ x - moment, "jac": lambda x: matrix}],
        method="SLSQP",
        options={"ftol": 1e-15, "maxiter": 1000},
    )
    # SLSQP may stop at "positive directional derivative" at this ftol, on its optimum: its
    # moments met to ~1e-8 N m of ~1e2 N m.
    assert np.abs(matrix @ found.x - moment).max() < 1e-6, found.message
    return found.x[:n_muscles] * max_force, found.fun


@pytest.mark.parametrize("exponent", [1.5, 2.0, 3.0])
@pytest.mark.parametrize("spread", [20.0, 150.0])  # N m: muscles enough, and far too weak
def test_any_exponent_agrees_with_scipys_slsqp_on_the_primal(exponent, spread):
    rng = np.random.default_rng(int(spread) + 1)
    arms = gait_arms(8, seed=int(spread) + 1)
    moments = rng.normal(0.0, spread, (8, 3))
    shared = share_moments(arms, MAX_FORCE, moments, exponent=exponent)
    assert shared.converged.all()
    activations = shared.force / MAX_FORCE
    bounded = 0
    for i in range(8):
        force, cost = sequential_quadratic(arms[i], MAX_FORCE, moments[i], exponent)
        ours = np.sum(activations[i] ** exponent) + np.sum(shared.reserve[i] ** 2)
        # Ours solves to 1e-10 of the moments, SLSQP (a quasi-Newton method, its constraint
        # met to ~1e-8 N m) to some 1e-7 of the activations: forces of up to 5000 N agree to
        # 0.01 N, and its cost is never below ours by more than its own slack (reserves of
        # ~1e2 N m off by 1e-6 N m change a cost of ~1e4 by ~1e-8 of it).
        assert_allclose(shared.force[i], force, atol=1e-2)
        assert ours <= cost * (1 + 1e-8)
        bounded += np.any((activations[i] < 1e-9) | (activations[i] > 1 - 1e-9))
    assert bounded >= 4  # bounds active on most frames, not only the easy interior


@pytest.mark.parametrize("exponent", [1.2, 1.5, 3.0, 5.0])
def test_the_closed_form_of_any_exponent_where_no_bound_is_active(exponent):
    # Choose the multipliers λ and make the moments from the optimality conditions: a muscle's
    # activation is (λᵀR_i F_i)^(1/(p-1)) when inside its box, a reserve (p/2) M_ref² λ
    # (stationarity of Σ a^p + Σ y², scaled by 1/p). Hip extensors and knee flexors have
    # negative arms at both joints, so a negative λ makes every activation positive.
    rng = np.random.default_rng(11)
    chosen = [list(GAIT10DOF18MUSC).index(m) for m in ("gluteus_maximus", "hamstrings")]
    chosen.append(list(GAIT10DOF18MUSC).index("biceps_femoris_short_head"))
    arms = gait_arms(300, seed=11)[:, :2][:, :, chosen]
    max_force = MAX_FORCE[chosen]
    lam = -rng.uniform(1e-5, 2e-3, (300, 2))
    s = np.einsum("nji,nj->ni", arms * max_force, lam)
    inside = np.all((s > 0) & (s < 1), axis=1)
    assert inside.sum() > 100  # enough frames to say something
    activation = s[inside] ** (1 / (exponent - 1))
    reserve = exponent / 2 * lam[inside]
    moments = np.einsum("nji,ni->nj", arms[inside] * max_force, activation) + reserve
    shared = share_moments(arms[inside], max_force, moments, exponent=exponent)
    assert shared.converged.all()
    # Solved to 1e-10 of (1 + |m|), moments of ~1e2 N m: forces of ~1e3 N to 1e-6 N, and
    # the reserves (which take what is left) to ~1e-8 N m.
    assert_allclose(shared.force, activation * max_force, rtol=1e-8, atol=1e-6)
    assert_allclose(shared.reserve, reserve, rtol=0, atol=3e-8)


def test_a_higher_exponent_spreads_the_force_over_more_muscles():
    # Two plantarflexors with equal arms: a_i ∝ F_i^(1/(p-1)) (stationarity), so their
    # forces go as F^(p/(p-1)): F² at p = 2, F^1.5 at p = 3, F^3 at p = 1.5.
    arms = np.full((1, 1, 2), -0.05)
    max_force = np.array([1000.0, 3000.0])
    for exponent, power in ((2.0, 2.0), (3.0, 1.5), (1.5, 3.0)):
        shared = share_moments(arms, max_force, np.array([[-20.0]]), exponent=exponent)
        # The reserve takes ~1e-4 of the moment (it costs as a full muscle per 1 N m).
        assert_allclose(shared.force[0, 1] / shared.force[0, 0], 3.0**power, rtol=1e-3)


def test_hard_frames_converge_for_several_exponents():
    # Random postures and moments beyond the muscles (σ = 80 N m, as the benchmark's hard
    # case): every frame meets the tolerance, the moments are matched exactly.
    rng = np.random.default_rng(21)
    arms = gait_arms(2000, seed=21)
    moments = rng.normal(0.0, 80.0, (2000, 3))
    for exponent in (1.1, 1.5, 3.0, 4.0):
        shared = share_moments(arms, MAX_FORCE, moments, exponent=exponent)
        assert shared.converged.all(), exponent
        made = np.einsum("nji,ni->nj", arms, shared.force) + shared.reserve
        assert_allclose(made, moments, rtol=0, atol=1e-9)
        assert np.all(shared.force >= 0) and np.all(shared.force <= MAX_FORCE)


def test_a_steep_exponent_keeps_every_frame_feasible_and_finite():
    # p = 8: a = s^(1/7) is nearly a step; its curvature near 0 spans 30 orders of magnitude.
    # Frames that miss the tolerance (reported, `converged`) still hold forces in their box
    # and the moments exactly (the reserves take the rest), and no step is NaN.
    rng = np.random.default_rng(23)
    arms = gait_arms(500, seed=23)
    moments = rng.normal(0.0, 80.0, (500, 3))
    shared = share_moments(arms, MAX_FORCE, moments, exponent=8.0)
    assert np.all(np.isfinite(shared.force)) and np.all(np.isfinite(shared.reserve))
    assert np.all(shared.force >= 0) and np.all(shared.force <= MAX_FORCE)
    made = np.einsum("nji,ni->nj", arms, shared.force) + shared.reserve
    assert_allclose(made, moments, rtol=0, atol=1e-9)
    assert shared.converged.mean() > 0.95
