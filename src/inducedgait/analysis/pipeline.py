"""``analyze()`` and ``inverse()``: the method of Hof & Otten (2005), step by step.

A trial (file, DataFrame or :class:`~inducedgait.io.trial.Trial`) and a model go in; an
:class:`xarray.Dataset` comes out, holding the same numbers as the tidy CSV files of DESIGN §2
(:func:`~inducedgait.results.tables.tables` turns one into the other).
"""

from __future__ import annotations

import inspect
import json
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.contacts import CONTACT_MODELS
from ..core.equations import constraints
from ..core.induced import Induced, induced_accelerations
from ..core.muscles import AUTO
from ..core.options import DEFAULTS, HalfCycle, Options, numpydoc_parameters
from ..core.power import joint_power, reaction_power, segment_power
from ..core.rigid import FOOT_ERROR, FOOT_WEIGHT, MOVED_WARNING, OTHER_ERROR
from ..errors import InputError, SolveError
from ..results.dataset import analysis_dataset, inverse_dataset, with_uncertainty
from ..results.muscles import with_muscles
from ..results.stances import partial_stance_notes
from . import contralateral as other_leg
from .checks import check_other_leg
from .legs import Leg, describe_states, load_trial, prepare_leg
from .muscles import muscle_loads, muscle_moments_of, muscle_power
from .uncertainty import check_uncertainty, estimate

if TYPE_CHECKING:
    import xarray as xr

    from .legs import TrialLike

__all__ = ["analyze", "inverse", "rigid_fit"]


def analyze(
    trial: TrialLike,
    model: Any = None,
    *,
    side: str = DEFAULTS.side,
    marker_map: Any = DEFAULTS.marker_map,
    joint_centres: str = DEFAULTS.joint_centres,
    forces: Any = DEFAULTS.forces,
    max_gap: int = DEFAULTS.max_gap,
    progression: str | None = DEFAULTS.progression,
    body_mass: float | None = DEFAULTS.body_mass,
    static: str | None = DEFAULTS.static,
    interval: str = DEFAULTS.interval,
    cutoff: float | None = DEFAULTS.cutoff,
    contact_threshold: float = DEFAULTS.contact_threshold,
    filter_forces: bool = DEFAULTS.filter_forces,
    start: float | None = DEFAULTS.start,
    end: float | None = DEFAULTS.end,
    contact: Any = DEFAULTS.contact.name,
    contralateral: Any = DEFAULTS.contralateral,
    model_kind: str = DEFAULTS.model_kind,
    muscles: Any = DEFAULTS.muscles,
    per_unit: bool = DEFAULTS.per_unit,
    belt_speed: float | None = DEFAULTS.belt_speed,
    repair_spikes: bool = DEFAULTS.repair_spikes,
    allow_implausible: bool = DEFAULTS.allow_implausible,
    uncertainty: int | None = DEFAULTS.uncertainty,
    seed: int = DEFAULTS.seed,
    kinematics: str = DEFAULTS.kinematics,
    reserve_moment: float = DEFAULTS.reserve_moment,
    activation_exponent: float = DEFAULTS.activation_exponent,
) -> xr.Dataset:
    """Induced accelerations, reaction forces and powers of every source (Hof & Otten 2005).

    Parameters
    ----------
    trial : str, path, pandas.DataFrame or Trial
        The trial table of DESIGN §2 (points in m, forces in N, moments in N m), or a C3D or
        TRC file read with the reading options below.
    {parameters}

    Returns
    -------
    xarray.Dataset
        Dimensions ``time, source, segment, joint, component``; variables ``acceleration``
        (m/s²), ``angular_acceleration`` (rad/s²), ``reaction_force`` (N; joints and
        ``ground``), ``power_linear`` and ``power_angular`` (W), the kinematics used, the
        ``contact_state`` of the analysed foot per frame (and ``other_contact_state``, where
        the other leg is used), ``analysed`` (the frames analysed: every output is NaN in the
        others) and, where the file holds them, the lab's own moments ``lab_joint_moment``
        (N m). ``attrs["notes"]`` lists what the user must know, ``attrs["heel_strikes"]`` the
        analysed foot's heel strikes (s: the file's foot strikes where it has them). With
        ``uncertainty``, also the bands of every variable (``*_quantiles``, dimension
        ``quantile``: 0.05, 0.5, 0.95; NaN where not analysed), every contact model's curves
        (``*_by_contact``), the headline results and their sensitivity (``headline_*``,
        ``sensitivity_*``; :func:`~inducedgait.results.dataset.with_uncertainty`).

    Raises
    ------
    InputError
        On a bad trial, model or option (the message names file, column and frame).
    SolveError
        If the equations are singular at a frame.

    Notes
    -----
    Joint moments come from the trial's ``m_*`` columns, else from inverse dynamics with its
    force plate. Signs: DESIGN §1 (x forward, y up, counter-clockwise positive; joint moment
    of the proximal on the distal segment, joint force of the distal on the proximal one).

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> result = analyze(example_trial(), body_mass=70.0)
    >>> result.source.values.tolist()  # the paper's two muscles by default
    ['gravity', 'velocity', 'ankle', 'knee', 'hip', 'soleus', 'gastrocnemius', 'total']
    >>> result.acceleration.dims
    ('time', 'source', 'segment', 'component')
    """
    options = {name: value for name, value in locals().items() if name != "trial"}
    return run(trial, Options(**options))


def run(trial: TrialLike, options: Options) -> xr.Dataset:
    """:func:`analyze` with its options as one :class:`Options`.

    Parameters
    ----------
    trial : str, path, pandas.DataFrame or Trial
        As in :func:`analyze`.
    options : Options
        Every option.

    Returns
    -------
    xarray.Dataset
        As :func:`analyze`.

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> run(example_trial(), Options(body_mass=70.0, contact="weld")).attrs["contact_model"]
    'weld'
    """
    check_uncertainty(options)
    # 1. The measured leg: its frames, body model, ground contact and kinematics (checked).
    leg_trial = load_trial(trial, options)
    leg = prepare_leg(leg_trial, options)
    moments, notes = leg.joint_moments()
    fit, fit_notes = rigid_fit(leg)
    notes += fit_notes
    other_leg.check_mode(options)
    # 2. The other leg: its load on the HAT, or its own segments in the two-legged model; the
    # frames where it is not measured are not analysed either.
    external: dict[str, np.ndarray] = {}
    analysed, other = leg.measured, None
    mode = options.contralateral
    if mode is None:
        notes.append(
            "no other leg (--contralateral): the HAT carries this leg's load alone, so the "
            "induced and total accelerations lack the other leg's load throughout: its push in "
            "double support, all of the HAT's support while this leg swings; give the other "
            "leg's file, other-side or half-cycle"
        )
    elif isinstance(mode, HalfCycle):
        external["contralateral"], note, known = other_leg.half_cycle_load(leg)
        notes.append(note)
        analysed = analysed & known
    elif mode is not None:
        other_trial = other_leg.other_leg_trial(mode, trial, options)
        check_other_leg(leg_trial, other_trial)
        # The other leg on this leg's frames (its analysed interval, chosen around this leg's
        # stances where not given); where it has none, its load is unknown.
        other_trial, known = other_leg.on_frames(other_trial, leg.trial.time)
        if not known.all():
            analysed = analysed & known
            notes.append(other_leg.unknown_note(other_trial, known))
        half = 0.5 * leg.trial.frame_step
        framed = replace(options, start=leg.trial.time[0] - half, end=leg.trial.time[-1] + half)
        other = prepare_leg(other_trial, framed, other_leg.other_leg_model(options.model))
        if options.model_kind == "one-leg":
            # Winter's table is scaled to the other leg's own lengths.
            external["contralateral"] = other_leg.hip_load(leg, other)
            notes.append(
                f"contralateral: hip force and moment of {other.trial.source} by inverse dynamics"
            )
    # 3. The chain the equations describe, and where its feet are held.
    if options.model_kind == "bilateral":
        suffix = other_leg.other_suffix(leg, other, options.model)
        body, kinematics, held, active, moments, more = other_leg.two_legs(
            leg, other, moments, options.contact, options.cutoff, suffix
        )
        notes += more
        if options.kinematics == "rigid":
            notes.append(
                "two-legged model: its kinematics are the filtered points as measured (the rigid "
                "fit is of one leg's chain; its joint moments are from it)"
            )
    else:
        kinematics = leg.kinematics
        body, held, active = leg.held(options.contact)
    # A rolling contact: the held point's acceleration from the CoP moving along the foot.
    rolling = None
    if options.contact.rolling:
        legs = (leg, other) if options.model_kind == "bilateral" else (leg,)
        rolling = np.concatenate([one.held_acceleration(options.contact) for one in legs], axis=1)
    if other is not None:  # its frames are the analysed leg's (checked above)
        analysed = analysed & other.measured
        # Where it has no frame of its own, the note above says so.
        state = np.where(known, other.state, "swing")
        said = describe_states(
            other.trial.time, state, other.trial.side or "other", other.trial.first_frame
        )
        if said:
            notes.append(f"the other leg: {said}")
    # 4. The sources: gravity, velocity, the joint moments, the other leg, the muscles.
    options = _default_muscles(options, moments, notes)
    by_muscle, muscles = {}, None
    if options.muscles is not None:
        muscles = muscle_moments_of(
            leg,
            body,
            kinematics,
            moments,
            options.muscles,
            options.per_unit,
            notes,
            options.reserve_moment,
            options.activation_exponent,
        )
        by_muscle = muscles.moments
    parts = muscle_loads(body, by_muscle)
    if options.per_unit and moments is not None:
        moments = np.ones_like(moments)
        notes.append("per unit: joint-moment sources per N m, muscle sources per N of force")
    # 5. Every source's induced accelerations and reactions (one solve per frame), and 6. the
    # power each source delivers to each segment, in the belt's frame on a treadmill.
    k = kinematics
    belt, belt_notes = leg.belt_speed(options.belt_speed)
    velocity = k.com_velocity + np.array([belt, 0.0])

    def solved(body, held, active, rolling, extra=None):
        more = parts if extra is None else {**parts, **extra}
        try:
            induced = induced_accelerations(
                body,
                k.com,
                k.omega,
                k.joint_position,
                held,
                active,
                moments,
                external,
                more,
                rolling,
            )
        except SolveError as error:  # the frame as the file numbers it, and its time
            i = error.frame
            raise SolveError(
                error.message if i is None else f"{error.message} at {leg.trial.time[i]:.6g} s",
                file=leg.trial.source,
                frame=None if i is None else leg.trial.first_frame + i,
            ) from None
        power = segment_power(
            body.mass,
            body.inertia,
            induced.acceleration,
            induced.angular_acceleration,
            velocity,
            k.omega,
        )
        return induced, *power

    # Each muscle's potential, what 1 N of its force induces whatever the sharing, as more
    # right-hand sides of the same solve, taken out again after it.
    per_newton = {}
    if muscles is not None:
        per_newton = muscle_loads(
            body, {f"{name} per N": muscles.arms[:, :, i] for i, name in enumerate(by_muscle)}
        )
    induced, p_linear, p_angular = solved(body, held, active, rolling, per_newton)
    potential = None
    if per_newton:
        induced, potential, kept = _split(induced, [name[: -len(" per N")] for name in per_newton])
        p_linear, p_angular = p_linear[:, kept], p_angular[:, kept]
    if options.contact.name != "cop":
        notes.append(f"contact model: {options.contact.name} (not the CoP pin)")
    if options.contact.rolling:
        notes.append(
            "rolling contact: the foot's point at the CoP accelerates by ω × (its velocity − the "
            "CoP's), the CoP low-passed and differentiated stance by stance; only the velocity "
            "source (and the total) differ from the CoP pin"
        )
    # What the segment powers owe to motion the constraints do not hold (the power check).
    unheld = reaction_power(
        constraints(body, k.com, k.joint_position, held, active),
        velocity,
        k.omega,
        induced.force,
        induced.moment,
    )
    joint_powers = _joint_power(body, k.omega, moments)
    result = analysis_dataset(
        time=leg.trial.time,
        source=leg.trial.source,
        body=body,
        kinematics=k,
        induced=induced,
        power_linear=p_linear,
        power_angular=p_angular,
        contact=leg.active,
        cop=leg.contact_position[:, 0],
        grf=leg.trial.grf,
        moments=moments,
        joint_power=joint_powers,
        source_power=_source_power(body, k.omega, induced.sources, joint_powers, by_muscle),
        notes=[*leg.notes, *notes, *belt_notes],
        cutoff=options.cutoff,
        contact_threshold=options.contact_threshold,
        reaction_power=unheld,
        contact_state=leg.state,
        analysed=analysed,
        other_contact_state=None if other is None else other.state,
        lab_moments=leg.trial.lab_moments,
    )
    if muscles is not None:
        result = with_muscles(result, muscles, potential, [j.name for j in body.joints])
    result.attrs |= {
        # The stances cut by the record or by frames not analysed, and why (results/stances.py).
        "notes": [*result.attrs["notes"], *partial_stance_notes(result)],
        "belt_speed": belt,
        "contact_model": options.contact.name,
        "model_kind": options.model_kind,
        "per_unit": int(options.per_unit),
        # Sources that split others (muscles): not added into the total.
        "parts": list(parts),
        "heel_strikes": leg.heel_strikes().tolist(),
        "kinematics": options.kinematics,
        # How far the rigid fit moved each point, {point: [RMS, max]} in mm (JSON).
        "rigid_fit": json.dumps(fit),
        # Where the body mass was estimated (none given), how sure it is and how (issue 18).
        **(
            {}
            if leg.weighing is None
            else {
                "body_mass_uncertainty": leg.weighing.uncertainty,
                "body_mass_source": leg.weighing.source,
            }
        ),
        # Every option, as text (JSON: attributes of files must be plain values).
        "options": json.dumps(options.as_text()),
    }
    if options.uncertainty is not None:
        # 7. How sure each answer is: every contact model that holds the foot as a curve of
        # its own, and N versions of the inputs, their assumed errors drawn, through the same
        # chain at once (analysis/uncertainty.py).
        contact_models = {
            name: solved(*leg.held(model), leg.held_acceleration(model) if model.rolling else None)
            for name, model in CONTACT_MODELS.items()
            if model.holds
        }
        how_sure = estimate(
            leg,
            options,
            belt=belt,
            point=induced,
            contact_models=contact_models,
            analysed=analysed,
        )
        result = with_uncertainty(result, how_sure)
    # Per unit, the sources no longer add up to the motion: there is no total.
    return result.drop_sel(source="total") if options.per_unit else result


def rigid_fit(leg: Leg) -> tuple[dict[str, list[float]], list[str]]:
    """How far the rigid fit moved each point (RMS and max, mm), and what to say about it.

    Parameters
    ----------
    leg : Leg
        The prepared leg (its kinematics fitted, or as measured).

    Returns
    -------
    moved : dict of str to [float, float]
        Per point its RMS and largest move over the leg's analysed frames. Units: mm. Empty
        for kinematics as measured.
    notes : list of str
        The chain's lengths and the moves, and a warning for each point moved further than the
        skin's movement explains (:data:`~inducedgait.core.rigid.MOVED_WARNING` times its
        likely error).

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> from .legs import load_trial, prepare_leg
    >>> leg = prepare_leg(load_trial(example_trial()), Options(body_mass=70.0))
    >>> sorted(rigid_fit(leg)[0])
    ['ankle', 'hip', 'knee', 'mtp', 'shoulder']
    """
    k = leg.kinematics
    if k.moved is None:
        return {}, []
    frames = leg.measured if leg.measured.any() else slice(None)
    time = leg.trial.time[frames]
    feet = {
        point
        for contact in leg.body.contacts
        for point in (
            leg.body.segments[leg.body.segment_index[contact.segment]].proximal,
            leg.body.segments[leg.body.segment_index[contact.segment]].distal,
        )
    }
    moved, warnings = {}, []
    for i, point in enumerate(leg.body.points):
        distance = k.moved[frames, i]
        largest = int(np.argmax(distance))
        moved[point] = [
            float(1000 * np.sqrt(np.mean(distance**2))),
            float(1000 * distance[largest]),
        ]
        error = FOOT_ERROR if point in feet else OTHER_ERROR
        if distance[largest] > MOVED_WARNING * error:
            warnings.append(
                f"warning: the rigid fit moved the {point} point by up to "
                f"{1000 * distance[largest]:.0f} mm (at {time[largest]:.3f} s), more than the "
                f"skin's movement over the bone explains ({MOVED_WARNING:g} × "
                f"{1000 * error:.0f} mm there); check that point (swapped, mislabelled, a joint "
                "centre that wanders), or analyse with --kinematics measured"
            )
    lengths = ", ".join(
        f"{segment.name} {1000 * length:.0f}"
        for segment, length in zip(leg.body.segments, k.lengths, strict=True)
    )
    said = "; ".join(f"{point} {rms:.1f} / {top:.1f}" for point, (rms, top) in moved.items())
    return moved, [
        f"kinematics: the rigid chain (segment lengths {lengths} mm, the median filtered) fitted "
        f"to the filtered points, the feet's points weighted {FOOT_WEIGHT:g}× the others (their "
        "inverse variances: the feet's markers sit on bone); points moved, RMS / max mm: "
        f"{said}",
        *warnings,
    ]


def _split(induced: Induced, names: list[str]) -> tuple[Induced, Induced, list[int]]:
    """The solve's sources without the last ``len(names)`` parts, and those parts (renamed)."""
    n_sources = len(induced.sources)
    taken = list(range(n_sources - 1 - len(names), n_sources - 1))  # before the total
    kept = [i for i in range(n_sources) if i not in taken]

    def part(indices: list[int], sources: tuple[str, ...]) -> Induced:
        return Induced(
            sources,
            induced.acceleration[:, indices],
            induced.angular_acceleration[:, indices],
            induced.force[:, indices],
            induced.moment[:, indices],
        )

    return (
        part(kept, tuple(induced.sources[i] for i in kept)),
        part(taken, tuple(names)),
        kept,
    )


def _default_muscles(options: Options, moments: np.ndarray | None, notes: list[str]) -> Options:
    """``muscles="auto"``: the paper's soleus and gastrocnemius where the ankle moment is known."""
    if options.muscles != AUTO:
        return options
    if moments is None:
        notes.append("no muscle sources: without joint moments the muscles' forces are unknown")
        return replace(options, muscles=None)
    notes.append(
        "muscle sources by default: the paper's soleus and gastrocnemius, each half the ankle "
        "moment, arms 1:2 at the knee (Hof & Otten 2005); --muscles none turns them off, "
        "--muscles lower-limb gives nine muscles shared by static optimisation"
    )
    return replace(options, muscles="soleus-gastrocnemius")


def _joint_power(body, omega: np.ndarray, moments: np.ndarray | None) -> np.ndarray:
    """``M (omega_distal - omega_proximal)`` per joint (0 for contacts and without moments)."""
    power = np.zeros((omega.shape[0], len(body.joints) + len(body.contacts)))
    if moments is not None:
        index = body.segment_index
        for j, joint in enumerate(body.joints):
            distal, proximal = omega[:, index[joint.distal]], omega[:, index[joint.proximal]]
            power[:, j] = joint_power(moments[:, j], distal, proximal)
    return power


def _source_power(
    body,
    omega: np.ndarray,
    sources: tuple[str, ...],
    joint_powers: np.ndarray,
    by_muscle: dict[str, np.ndarray],
) -> np.ndarray:
    """Each source's own power ``Σ M (omega_distal - omega_proximal)``, (n_frames, n_sources).

    A joint-moment source's is its joint's power, a muscle's the sum over the joints it spans
    of its moment there times their relative angular velocity (Hof & Otten's ``Pm``); NaN for a
    source that is not a set of joint moments (gravity, velocity, the other leg, the total).
    """
    joints = [joint.name for joint in body.joints]
    power = np.full((omega.shape[0], len(sources)), np.nan)
    for i, source in enumerate(sources):
        if source in joints:
            power[:, i] = joint_powers[:, joints.index(source)]
        elif source in by_muscle:
            power[:, i] = muscle_power(body, omega, by_muscle[source])
    return power


def inverse(
    trial: TrialLike,
    model: Any = None,
    *,
    side: str = DEFAULTS.side,
    marker_map: Any = DEFAULTS.marker_map,
    joint_centres: str = DEFAULTS.joint_centres,
    forces: Any = DEFAULTS.forces,
    max_gap: int = DEFAULTS.max_gap,
    progression: str | None = DEFAULTS.progression,
    body_mass: float | None = DEFAULTS.body_mass,
    static: str | None = DEFAULTS.static,
    interval: str = DEFAULTS.interval,
    cutoff: float | None = DEFAULTS.cutoff,
    contact_threshold: float = DEFAULTS.contact_threshold,
    filter_forces: bool = DEFAULTS.filter_forces,
    start: float | None = DEFAULTS.start,
    end: float | None = DEFAULTS.end,
    repair_spikes: bool = DEFAULTS.repair_spikes,
    allow_implausible: bool = DEFAULTS.allow_implausible,
    kinematics: str = DEFAULTS.kinematics,
) -> xr.Dataset:
    """Joint moments and forces by inverse dynamics with the measured ground reaction.

    Parameters
    ----------
    trial : str, path, pandas.DataFrame or Trial
        The trial table of DESIGN §2 with ``grf_x, grf_y, cop_x, cop_y``, or a C3D or TRC file.
    {parameters}

    Returns
    -------
    xarray.Dataset
        ``joint_moment (time, joint)`` (N m, proximal on distal, + counter-clockwise),
        ``joint_force (time, joint, component)`` (N, distal on proximal) and ``residual
        (time, load)``: the force (x, y) and moment the HAT lacks for its own equations
        (N, N m); NaN where the foot is on the ground unmeasured (``contact_state``,
        ``analysed``); ``lab_joint_moment (time, joint)``, the lab's own (N m, DESIGN §1),
        where the file holds them.

    Raises
    ------
    InputError
        On bad input, or a trial without force-plate columns.

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> moments = inverse(example_trial(), body_mass=70.0, cutoff=None)
    >>> moments.joint_moment.dims
    ('time', 'joint')
    """
    options = {name: value for name, value in locals().items() if name != "trial"}
    return run_inverse(trial, Options(**options))


def run_inverse(trial: TrialLike, options: Options) -> xr.Dataset:
    """:func:`inverse` with its options as one :class:`Options`.

    Parameters
    ----------
    trial : str, path, pandas.DataFrame or Trial
        As in :func:`inverse`.
    options : Options
        The options that apply to inverse dynamics.

    Returns
    -------
    xarray.Dataset
        As :func:`inverse`.

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> run_inverse(example_trial(), Options(body_mass=70.0)).sizes["joint"]
    3
    """
    leg: Leg = prepare_leg(load_trial(trial, options), options)
    if leg.trial.grf is None:
        raise InputError("inverse dynamics needs grf_x, grf_y, cop_x, cop_y", file=leg.trial.source)
    moments, forces, residual = leg.inverse
    result = inverse_dataset(
        time=leg.trial.time,
        source=leg.trial.source,
        joints=[joint.name for joint in leg.body.joints],
        moments=moments,
        forces=forces,
        residual=residual,
        notes=leg.notes,
        contact=leg.active,
        contact_state=leg.state,
        analysed=leg.measured,
        lab_moments=leg.trial.lab_moments,
    )
    result.attrs["notes"] = [*result.attrs["notes"], *partial_stance_notes(result)]
    return result


for _function in (analyze, inverse):
    _names = [name for name in inspect.signature(_function).parameters if name != "trial"]
    _function.__doc__ = _function.__doc__.replace("{parameters}", numpydoc_parameters(_names))
