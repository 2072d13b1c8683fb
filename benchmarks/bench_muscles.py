"""Static optimisation of 10,000 frames × 9 muscles, against scipy frame by frame.

Run: ``OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python benchmarks/bench_muscles.py [P ...]``
from the repository (default exponents ``P``: 2 and 3). The frames are the package's
synthetic walk (its joint angles and inverse-dynamics moments) repeated to 10,000 frames, and
the same number of random postures in the walking ranges with random moments (σ = 80 N m at
each joint: many frames beyond the muscles, a hard case for an active set). Timed (median of
7; wall time, and this process's CPU time, which other jobs on a shared machine do not
lengthen): ``share_moments`` on all frames at once, and the baseline frame by frame, scaled
to 10,000: for p = 2 scipy's ``lsq_linear`` (BVLS) on 200 frames, for another p scipy's
SLSQP on the primal on 50 frames. Printed: the times, their ratios, the Newton steps, the
largest force difference to scipy on the subsample, and the moment arms' time (the path
geometry, once per analysis).
"""

from __future__ import annotations

import os
import platform
import statistics
import sys
import time

import numpy as np
from scipy.optimize import lsq_linear, minimize

from inducedgait.analysis.legs import load_trial, prepare_leg
from inducedgait.core.muscle_paths import BODIES, GAIT10DOF18MUSC, path_moment_arms
from inducedgait.core.options import Options
from inducedgait.core.static_optimisation import share_moments
from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials

N_FRAMES = 10_000
N_BASELINE = {2.0: 200}  # frames of the baseline per exponent (SLSQP, slower: 50)
REPEATS = 7
MAX_FORCE = np.array([path.max_isometric_force for path in GAIT10DOF18MUSC.values()])


def walk_case() -> tuple[np.ndarray, np.ndarray]:
    """Joint angles (hip, knee, ankle) and moments of the synthetic walk, to N_FRAMES."""
    leg = prepare_leg(load_trial(walking_trials()[0]), Options(body_mass=WALKING_BODY_MASS))
    moments, _ = leg.joint_moments()
    index = leg.body.segment_index
    names = [joint.name for joint in leg.body.joints]
    angle = np.stack(
        [
            leg.kinematics.angle[:, index[j.distal]] - leg.kinematics.angle[:, index[j.proximal]]
            for j in leg.body.joints
        ],
        axis=1,
    )
    order = [names.index(name) for name in ("hip", "knee", "ankle")]
    keep = np.all(np.isfinite(moments), axis=1)
    repeat = -(-N_FRAMES // int(keep.sum()))
    return (
        np.tile(angle[keep][:, order], (repeat, 1))[:N_FRAMES],
        np.tile(moments[keep][:, order], (repeat, 1))[:N_FRAMES],
    )


def random_case(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Random postures in the walking ranges and random moments (σ = 80 N m)."""
    from inducedgait.core import muscle_paths

    q = np.column_stack(
        [rng.uniform(-0.35, 0.6, N_FRAMES), rng.uniform(-1.13, 0.0, N_FRAMES),
         rng.uniform(-0.35, 0.26, N_FRAMES)]
    )  # fmt: skip
    knee = muscle_paths._knee_centre(q[:, 1])
    thigh = np.arctan2(knee[:, 1], knee[:, 0])
    foot = np.arctan2(*np.add(muscle_paths._CALCANEUS, muscle_paths._MTP)[::-1])
    shoulder = np.subtract(muscle_paths._SHOULDER, muscle_paths._SUBJECT_HIP)
    hat = np.arctan2(shoulder[1], shoulder[0])
    angle = np.stack(
        [q[:, 0] + thigh - hat, q[:, 1] - np.pi / 2 - thigh, q[:, 2] + foot + np.pi / 2], axis=1
    )
    return angle, rng.normal(0.0, 80.0, (N_FRAMES, 3))


def baseline(arms: np.ndarray, moments: np.ndarray, exponent: float) -> np.ndarray:
    """scipy per frame (reserves of 1 N m): for p = 2 BVLS, min |a|² + |m − R F a|² over
    0 <= a <= 1; else SLSQP, min Σ a^p + |y|² subject to R F a + y = m, 0 <= a <= 1."""
    forces = []
    for r, m in zip(arms, moments, strict=True):
        if exponent == 2.0:
            matrix = np.vstack([np.eye(r.shape[1]), r * MAX_FORCE])
            target = np.concatenate([np.zeros(r.shape[1]), m])
            found = lsq_linear(matrix, target, bounds=(0.0, 1.0), method="bvls").x
        else:
            found = _slsqp(r * MAX_FORCE, m, exponent)
        forces.append(found[: r.shape[1]] * MAX_FORCE)
    return np.array(forces)


def _slsqp(matrix: np.ndarray, moment: np.ndarray, exponent: float) -> np.ndarray:
    """SLSQP on the primal of one frame: activations, then reserves (N m)."""
    n = matrix.shape[1]
    whole = np.hstack([matrix, np.eye(matrix.shape[0])])
    return minimize(
        lambda x: np.sum(x[:n] ** exponent) + np.sum(x[n:] ** 2),
        np.concatenate([np.full(n, 0.1), moment]),
        jac=lambda x: np.concatenate([exponent * x[:n] ** (exponent - 1), 2 * x[n:]]),
        bounds=[(0.0, 1.0)] * n + [(None, None)] * matrix.shape[0],
        constraints=[{"type": "eq", "fun": lambda x: whole @ x - moment, "jac": lambda x: whole}],
        method="SLSQP",
        options={"ftol": 1e-15, "maxiter": 1000},
    ).x


def timed(function, *arguments) -> tuple[float, float, object]:
    """Median wall time and median CPU time of this process (s), and the value."""
    times, cpu, value = [], [], None
    for _ in range(REPEATS):
        start, start_cpu = time.perf_counter(), time.process_time()
        value = function(*arguments)
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return statistics.median(times), statistics.median(cpu), value


def main() -> None:
    exponents = [float(text) for text in sys.argv[1:]] or [2.0, 3.0]
    rng = np.random.default_rng(0)
    print(
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, BLAS threads "
        f"{os.environ.get('OPENBLAS_NUM_THREADS', 'default')}; {N_FRAMES} frames x "
        f"{MAX_FORCE.size} muscles, median of {REPEATS}"
    )
    for label, (angle, moments) in (("walk", walk_case()), ("random", random_case(rng))):
        _, arm_cpu, arms = timed(path_moment_arms, angle, dict.fromkeys(BODIES, 1.0))
        for exponent in exponents:
            ours, ours_cpu, shared = timed(
                lambda a=arms, m=moments, p=exponent: share_moments(a, MAX_FORCE, m, exponent=p)
            )
            n_baseline = N_BASELINE.get(exponent, 50)
            pick = rng.choice(N_FRAMES, n_baseline, replace=False)
            theirs, theirs_cpu, forces = timed(baseline, arms[pick], moments[pick], exponent)
            theirs, theirs_cpu = (t * N_FRAMES / n_baseline for t in (theirs, theirs_cpu))
            difference = np.abs(forces - shared.force[pick]).max()
            solver = "BVLS" if exponent == 2.0 else "SLSQP"
            print(
                f"{label:>6} p = {exponent:g}: share_moments {1e3 * ours:6.1f} ms wall, "
                f"{1e3 * ours_cpu:6.1f} ms CPU ({shared.iterations} Newton steps, "
                f"{int(shared.converged.sum())} of {N_FRAMES} converged); scipy {solver} per "
                f"frame {1e3 * theirs:7.0f} ms wall, {1e3 * theirs_cpu:7.0f} ms CPU (from "
                f"{n_baseline} frames); ratio {theirs / ours:5.1f} wall, "
                f"{theirs_cpu / ours_cpu:5.1f} CPU; largest force difference {difference:.1e} N"
            )
        print(f"{label:>6}: moment arms {1e3 * arm_cpu:.0f} ms CPU")
    print(f"load average {os.getloadavg()[0]:.1f} (wall times on a busy machine are longer)")


if __name__ == "__main__":
    main()
