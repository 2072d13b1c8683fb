"""Muscles as sources of an analysis: the set, and each muscle's load from the measured leg."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..core.kinematics import SegmentKinematics
from ..core.loads import joint_moment_load
from ..core.model import Model
from ..core.muscles import (
    MUSCLE_SETS,
    Muscle,
    check_muscles,
    max_forces,
    moment_arm_matrix,
    muscle_moments,
)
from ..core.options import DEFAULTS
from ..core.power import joint_power
from ..core.static_optimisation import share_moments
from ..errors import InputError
from ..io.muscles_toml import read_muscles
from .legs import Leg

logger = logging.getLogger(__name__)

__all__ = [
    "MuscleSources",
    "muscle_loads",
    "muscle_moments_of",
    "muscle_power",
    "muscle_set_of",
    "segment_lengths",
    "whole_body_mass",
]


def muscle_set_of(muscles: Any) -> tuple[Muscle, ...]:
    """The muscles: Muscle objects as they are, a built-in set by name, or a TOML file.

    Parameters
    ----------
    muscles : str, path or tuple of Muscle
        :data:`~inducedgait.core.muscles.MUSCLE_SETS` names the built-in sets.

    Returns
    -------
    tuple of Muscle
        The muscles, in order.

    Raises
    ------
    InputError
        If the file cannot be read or describes bad muscles.

    Examples
    --------
    >>> [muscle.name for muscle in muscle_set_of("soleus-gastrocnemius")]
    ['soleus', 'gastrocnemius']
    """
    if isinstance(muscles, tuple):
        return muscles
    if isinstance(muscles, str) and muscles in MUSCLE_SETS:
        return MUSCLE_SETS[muscles]()
    if isinstance(muscles, str) and not Path(muscles).exists():
        # Neither a built-in set nor a file: say which sets there are.
        raise InputError(
            "no such file, nor a built-in muscle set (built-in: "
            + ", ".join(MUSCLE_SETS)
            + "; or a TOML file with [muscles.*] tables)",
            file=muscles,
        )
    return read_muscles(muscles)


@dataclass(frozen=True)
class MuscleSources:
    """The muscles of an analysis: each one's joint moments, and the forces behind them.

    Parameters
    ----------
    moments : dict of str to ndarray
        Muscle name -> its moment at each joint of the body (proximal on distal, 0 at joints it
        does not span), shape (n_frames, n_joints). Units: N m.
    force : ndarray, shape (n_frames, n_muscles)
        Each muscle's force (1 N each per unit; NaN where its joint moments are not known).
        Units: N.
    max_force : ndarray, shape (n_muscles,)
        Maximum isometric forces (NaN for a muscle without one). Units: N.
    arms : ndarray, shape (n_frames, n_joints, n_muscles)
        Moment arms. Units: m.
    reserve : ndarray, shape (n_frames, n_joints), optional
        The reserve moments of static optimisation (0 at joints its muscles do not span).
        Units: N m.

    Examples
    --------
    >>> MuscleSources({}, np.zeros((1, 0)), np.zeros(0), np.zeros((1, 3, 0))).reserve is None
    True
    """

    moments: dict[str, np.ndarray]
    force: np.ndarray
    max_force: np.ndarray
    arms: np.ndarray
    reserve: np.ndarray | None = None


def segment_lengths(kinematics: SegmentKinematics) -> dict[str, float]:
    """Median thigh, shank and foot lengths of the analysed leg, to scale muscle paths to.

    Parameters
    ----------
    kinematics : SegmentKinematics
        With the points ``hip, knee, ankle, mtp``.

    Returns
    -------
    dict of str to float
        ``thigh`` (hip-knee), ``shank`` (knee-ankle), ``foot`` (ankle-mtp). Units: m.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> points = {"hip": np.array([[0.0, 0.9]]), "knee": np.array([[0.0, 0.5]]),
    ...           "ankle": np.array([[0.0, 0.08]]), "mtp": np.array([[0.15, 0.0]])}
    >>> {k: round(v, 2) for k, v in segment_lengths(SimpleNamespace(points=points)).items()}
    {'thigh': 0.4, 'shank': 0.42, 'foot': 0.17}
    """
    p = kinematics.points
    pairs = {"thigh": ("hip", "knee"), "shank": ("knee", "ankle"), "foot": ("ankle", "mtp")}
    return {name: float(np.median(np.hypot(*(p[b] - p[a]).T))) for name, (a, b) in pairs.items()}


def muscle_moments_of(
    leg: Leg,
    body: Model,
    kinematics: SegmentKinematics,
    moments: np.ndarray | None,
    muscles: Any,
    per_unit: bool,
    notes: list[str],
    reserve: float = DEFAULTS.reserve_moment,
    exponent: float = DEFAULTS.activation_exponent,
) -> MuscleSources:
    """One source per muscle: its moments ``R(theta) f`` at every joint (Hof & Otten eq. 6).

    A muscle's force is a trial column, a share of a joint moment, or, for muscles with a
    maximum force (``lower-limb``), what static optimisation gives them of the joint moments
    the other muscles leave (:func:`~inducedgait.core.static_optimisation.share_moments`).

    Parameters
    ----------
    leg : Leg
        The analysed leg (its trial's force columns, its body mass).
    body : Model
        The model the sources act on.
    kinematics : SegmentKinematics
        Its kinematics (joint angles for the moment arms).
    moments : ndarray, shape (n_frames, n_joints), optional
        Joint moments, for muscles that take a share of one or are optimised. Units: N m.
    muscles : str, path or tuple of Muscle
        A built-in set's name, a TOML file or Muscle objects.
    per_unit : bool
        Each muscle's force is 1 N.
    notes : list of str
        Warnings, the sources' names and the reserves are appended.
    reserve : float, default DEFAULTS.reserve_moment
        The reserve actuators' reference moment ``M_ref`` of static optimisation. Units: N m.
    exponent : float, default DEFAULTS.activation_exponent
        ``p`` of static optimisation's cost ``Σ (f / F_max)^p``, > 1. Units: 1.

    Returns
    -------
    MuscleSources
        The muscles' moments, forces, maximum forces, moment arms and reserves.

    Raises
    ------
    InputError
        If a force column is missing or not finite, or a share or an optimised muscle has no
        joint moment, or a share has a zero arm.

    Examples
    --------
    >>> from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials
    >>> from inducedgait.analysis.legs import load_trial, prepare_leg
    >>> from inducedgait.core.options import Options
    >>> leg = prepare_leg(load_trial(walking_trials()[0]), Options(body_mass=WALKING_BODY_MASS))
    >>> moments, _ = leg.joint_moments()
    >>> sources = muscle_moments_of(leg, leg.body, leg.kinematics, moments,
    ...                             "soleus-gastrocnemius", False, [])
    >>> sorted(sources.moments), sources.moments["soleus"].shape[1:]
    (['gastrocnemius', 'soleus'], (3,))
    """
    muscle_set = muscle_set_of(muscles)
    for warning in check_muscles(muscle_set, body):
        logger.warning(warning)
        notes.append(f"warning: {warning}")
    names = tuple(joint.name for joint in body.joints)
    index = body.segment_index
    angle = np.stack(
        [
            kinematics.angle[:, index[joint.distal]] - kinematics.angle[:, index[joint.proximal]]
            for joint in body.joints
        ],
        axis=1,
    )
    n_frames = angle.shape[0]
    paths = any(muscle.path is not None for muscle in muscle_set)
    lengths = segment_lengths(leg.kinematics) if paths else None
    arms = moment_arm_matrix(muscle_set, names, angle, lengths)
    if lengths is not None:
        notes.append(
            "muscle paths of gait10dof18musc scaled to the median segment lengths: "
            + ", ".join(f"{name} {length:.3f} m" for name, length in lengths.items())
        )
    forces = np.full((n_frames, len(muscle_set)), np.nan)
    by_muscle = {}
    optimised = [i for i, muscle in enumerate(muscle_set) if muscle.optimised]
    for i, muscle in enumerate(muscle_set):
        force = None
        if per_unit:
            force = np.ones(n_frames)
        elif muscle.force is not None:
            force = leg.trial.extra.get(muscle.force)
            if force is None:
                raise InputError(
                    f"no column for the force of muscle {muscle.name}",
                    file=leg.trial.source,
                    column=muscle.force,
                )
            bad = ~np.isfinite(force)
            if bad.any():
                raise InputError(
                    "muscle force is not a finite number",
                    file=leg.trial.source,
                    column=muscle.force,
                    frame=leg.trial.first_frame + int(np.argmax(bad)),
                )
        elif moments is None:
            how = "takes a share of" if muscle.share is not None else "is optimised to share"
            raise InputError(
                f"muscle {muscle.name} {how} the joint moments, but the trial has neither "
                "moment columns nor a force plate",
                file=leg.trial.source,
            )
        elif muscle.optimised:
            continue
        else:
            joint = muscle.share[0]
            arm = muscle.moment_arm(joint, angle[:, names.index(joint)])
            if np.any(arm == 0):
                raise InputError(
                    f"muscle {muscle.name}'s moment arm at the {joint} is 0",
                    file=leg.trial.source,
                    frame=leg.trial.first_frame + int(np.argmax(arm == 0)),
                )
            force = muscle.share[1] * moments[:, names.index(joint)] / arm
        if muscle.path is None:
            by_muscle[muscle.name] = muscle_moments(muscle, names, angle, moments, force)
        else:
            by_muscle[muscle.name] = arms[:, :, i] * force[:, None]
        forces[:, i] = force
    reserves = None
    max_force = np.full(len(muscle_set), np.nan)
    with_max = [i for i, muscle in enumerate(muscle_set) if muscle.max_force is not None]
    if with_max:
        max_force[with_max] = max_forces(
            tuple(muscle_set[i] for i in with_max), whole_body_mass(leg.body, notes)
        )
    if optimised and not per_unit:
        forces[:, optimised], reserves = _optimised(
            arms,
            max_force,
            moments,
            by_muscle,
            optimised,
            names,
            (reserve, exponent),
            notes,
            first_frame=leg.trial.first_frame,
        )
    by_muscle = {
        muscle.name: by_muscle.get(muscle.name, arms[:, :, i] * forces[:, i, None])
        for i, muscle in enumerate(muscle_set)
    }
    notes.append("muscle sources: " + ", ".join(by_muscle))
    return MuscleSources(by_muscle, forces, max_force, arms, reserves)


def whole_body_mass(body: Model, notes: list[str]) -> float:
    """The body mass the muscles' strength is scaled to: the model's, else HAT + two legs.

    Parameters
    ----------
    body : Model
        The analysed leg's model (foot, shank, thigh, hat).
    notes : list of str
        Where the mass is estimated, a note is appended.

    Returns
    -------
    float
        Units: kg.

    Examples
    --------
    >>> from inducedgait.core.model import WINTER_2009, one_leg_model, winter_segments
    >>> model = one_leg_model(winter_segments(70.0, dict.fromkeys(WINTER_2009, 0.4)))
    >>> round(whole_body_mass(model, []), 6)
    70.0
    """
    if body.body_mass is not None:
        return body.body_mass
    mass = {segment.name: segment.mass for segment in body.segments}
    estimate = mass["hat"] + 2 * (mass["foot"] + mass["shank"] + mass["thigh"])
    notes.append(
        f"muscle strength scaled to a body mass of {estimate:.1f} kg: the model's HAT and twice "
        "its leg (the model gives no body mass)"
    )
    return estimate


def _optimised(
    arms: np.ndarray,
    max_force: np.ndarray,
    moments: np.ndarray,
    by_muscle: dict[str, np.ndarray],
    optimised: list[int],
    names: tuple[str, ...],
    costs: tuple[float, float],
    notes: list[str],
    *,
    first_frame: int = 0,
) -> tuple[np.ndarray, np.ndarray]:
    """Forces of the optimised muscles and the reserves, where the moments are known.

    ``costs`` are the reserves' reference moment (N m) and the muscles' exponent;
    ``first_frame`` the file's number of frame 0, for the notes.
    """
    reserve, exponent = costs
    spanned = sorted({j for j in range(len(names)) if np.any(arms[:, j, optimised] != 0)})
    left = moments - sum(by_muscle.values(), np.zeros_like(moments))
    target = left[:, spanned]
    known = np.all(np.isfinite(target), axis=1)
    forces = np.full((moments.shape[0], len(optimised)), np.nan)
    reserves = np.full(moments.shape, np.nan)
    reserves[:, [j for j in range(len(names)) if j not in spanned]] = 0.0
    if known.any():
        shared = share_moments(
            arms[known][:, spanned][:, :, optimised],
            max_force[optimised],
            target[known],
            reserve=reserve,
            exponent=exponent,
        )
        forces[known] = shared.force
        reserves[np.ix_(known, spanned)] = shared.reserve
        unsolved = np.flatnonzero(known)[~shared.converged]
        if unsolved.size:
            notes.append(
                f"warning: static optimisation did not reach its tolerance on {unsolved.size} "
                f"frames (first: frame {first_frame + unsolved[0]}); their forces are its last "
                "iterate, the reserves take what they leave of the moments"
            )
    joints = [names[j] for j in spanned]
    peaks = np.nanmax(np.abs(reserves[:, spanned]), axis=0) if known.any() else []
    power = "²" if exponent == 2.0 else f"^{exponent:g}"
    notes.append(
        f"static optimisation (Σ (f/F_max){power} + Σ (M_res/"
        f"{reserve:g} N m)², 0 ≤ f ≤ F_max) of {', '.join(joints)} moments over "
        f"{int(known.sum())} frames; reserve moments (what the muscles cannot make) peak at "
        + ", ".join(f"{joint} {peak:.2g} N m" for joint, peak in zip(joints, peaks, strict=False))
    )
    return forces, reserves


def muscle_loads(body: Model, by_muscle: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Each muscle's joint moments as the load of a source on the segments.

    Parameters
    ----------
    body : Model
        The model the sources act on.
    by_muscle : dict of str to ndarray
        From :func:`muscle_moments_of`: muscle name -> moments, shape (n_frames, n_joints).
        Units: N m.

    Returns
    -------
    dict of str to ndarray
        Muscle name -> load, shape (n_frames, n_segments, 3). Units: N, N m.

    Examples
    --------
    >>> from inducedgait.synthetic.example import example_model
    >>> loads = muscle_loads(example_model(), {"m": np.array([[1.0, 0.0, 0.0]])})
    >>> loads["m"].shape
    (1, 4, 3)
    """
    return {name: joint_moment_load(body, moments) for name, moments in by_muscle.items()}


def muscle_power(body: Model, omega: np.ndarray, moments: np.ndarray) -> np.ndarray:
    """A muscle's own power: its moment at each joint times the joint's angular velocity, summed.

    Parameters
    ----------
    body : Model
        Names the joints and the segments they join.
    omega : ndarray, shape (n_frames, n_segments)
        Segment angular velocities. Units: rad/s, + counter-clockwise.
    moments : ndarray, shape (n_frames, n_joints)
        The muscle's moment at each joint of ``body`` (proximal on distal). Units: N m.

    Returns
    -------
    ndarray, shape (n_frames,)
        ``Pm = Σ_joints M (omega_distal - omega_proximal)`` (Hof & Otten 2005). Units: W.

    Examples
    --------
    >>> from inducedgait.synthetic.example import example_model
    >>> omega = np.array([[0.0, 1.0, 3.0, 0.0]])  # foot, shank, thigh, hat
    >>> muscle_power(example_model(), omega, np.array([[-10.0, 2.0, 0.0]]))
    array([6.])
    """
    index = body.segment_index
    power = np.zeros(omega.shape[0])
    for j, joint in enumerate(body.joints):
        distal, proximal = omega[:, index[joint.distal]], omega[:, index[joint.proximal]]
        power += joint_power(moments[:, j], distal, proximal)
    return power
