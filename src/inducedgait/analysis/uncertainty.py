"""How sure each answer is: many versions of a trial's inputs through the whole chain at once.

:func:`estimate` draws ``N`` versions of the measured leg's inputs (their errors as
:mod:`inducedgait.core.uncertainty` assumes them), takes every version through the method —
kinematics, inverse dynamics, muscles, induced accelerations, power — as **one batched
problem**, and returns bands (the 5 %, 50 % and 95 % points per frame), the spread of the
headline results and, one error source at a time, how much each source moves them.

The batch: the versions' points are filtered and differentiated together, as columns of one
array (one filter per distinct cutoff, one spline fit for all). Every later step works frame
by frame, so version ``s`` of frame ``f`` becomes frame ``f N + s`` of a trial ``N`` times as
long: inverse dynamics, the muscles, the equations and the power each run once per block of
such frames, with each frame's own masses and inertias. A version equal to the trial gives
its point result to the last bit.
"""

from __future__ import annotations

import numpy as np

from ..core.contacts import ContactModel
from ..core.induced import Induced, induced_accelerations
from ..core.inverse import inverse_dynamics
from ..core.kinematics import SegmentKinematics, lowpass, segment_kinematics
from ..core.loads import joint_moment_load
from ..core.model import Model
from ..core.muscles import max_forces, moment_arm_matrix, muscle_moments
from ..core.options import HalfCycle, Options
from ..core.power import segment_power
from ..core.static_optimisation import share_moments
from ..core.uncertainty import (
    GROUPS,
    STRUCTURAL,
    Draws,
    Samples,
    Spreads,
    Uncertainty,
    contact_threshold_samples,
    cop_samples,
    cutoff_samples,
    draw,
    half_width,
    moment_arm_samples,
    peak_in_stance,
    point_samples,
    quantiles,
    segment_samples,
    shares,
    skin_terms,
    spread_2d,
)
from ..errors import InputError, SolveError
from .legs import Leg
from .muscles import muscle_set_of, segment_lengths, whole_body_mass

__all__ = [
    "check_uncertainty",
    "estimate",
    "monte_carlo",
]

#: Stacked frames per block of the batched solve (~50 MB of work arrays; larger blocks are no
#: faster, smaller ones pay Python's overhead more often).
_BLOCK = 16384


def check_uncertainty(options: Options) -> None:
    """Refuse bands where they are not computed yet.

    Parameters
    ----------
    options : Options
        Its ``uncertainty``, ``model_kind``, ``contralateral``, ``contact`` and
        ``filter_forces``.

    Raises
    ------
    InputError
        For ``--uncertainty`` with the two-legged model, ``--contralateral``, ``--contact
        rolling`` or ``--filter-forces``.

    Examples
    --------
    >>> check_uncertainty(Options(uncertainty=100, contralateral="half-cycle"))
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: --uncertainty: bands are computed for the one-leg model ...
    """
    if options.uncertainty is None:
        return
    if options.model_kind != "one-leg" or options.contralateral is not None:
        other = "half-cycle" if isinstance(options.contralateral, HalfCycle) else "another leg"
        raise InputError(
            "--uncertainty: bands are computed for the one-leg model without --contralateral "
            f"(here: {options.model_kind}, {other}); drop one of them"
        )
    if options.contact.rolling:
        raise InputError(
            "--uncertainty: the versions' CoP velocities (--contact rolling) are not computed; "
            "use --contact cop (the rolling contact's curves are in contact_models.csv)"
        )
    if options.filter_forces:
        raise InputError(
            "--uncertainty: the versions' forces are not filtered at their own cutoffs "
            "(--filter-forces); drop one of them"
        )


def _segment_lengths(leg: Leg) -> np.ndarray:
    """Each segment's mean length between its two measured points. Units: m."""
    points = leg.trial.points
    return np.array(
        [np.mean(np.hypot(*(points[s.distal] - points[s.proximal]).T)) for s in leg.body.segments]
    )


def _kinematics(
    body: Model,
    time: np.ndarray,
    points: np.ndarray,
    cutoffs: np.ndarray | None,
    com: np.ndarray,
    com_offset: np.ndarray,
    rigid: bool = False,
) -> SegmentKinematics:
    """Every version's kinematics, (n_frames, n_samples, …): one filter per distinct cutoff
    (the versions sorted by cutoff, so each filter takes a block of columns), then one spline
    fit for all (and one rigid-chain fit, each version to its own lengths, with ``rigid``)."""
    if cutoffs is not None:
        rate = (time.shape[0] - 1) / (time[-1] - time[0])
        values, starts = np.unique(cutoffs, return_index=True)
        stops = [*starts[1:], cutoffs.shape[0]]
        points = np.concatenate(
            [
                lowpass(points[:, a:b], rate, float(cutoff))
                for cutoff, a, b in zip(values, starts, stops, strict=True)
            ],
            axis=1,
        )
    given = {name: points[:, :, i] for i, name in enumerate(body.points)}
    return segment_kinematics(body, time, given, None, com=com, com_offset=com_offset, rigid=rigid)


def _stacked(values: np.ndarray, frames: slice) -> np.ndarray:
    """(n_frames, n_samples, …) -> the block's frames stacked: frame f, version s at f N + s."""
    block = values[frames]
    return block.reshape(block.shape[0] * block.shape[1], *block.shape[2:])


def _repeated(values: np.ndarray, frames: slice, n_samples: int) -> np.ndarray:
    """A trial's (n_frames, …) values, the same for every version, stacked as above."""
    return np.repeat(values[frames], n_samples, axis=0)


def _per_version(values: np.ndarray, n_frames: int) -> np.ndarray:
    """(n_samples, …) values of each version, stacked for a block of ``n_frames`` frames."""
    return np.broadcast_to(values, (n_frames, *values.shape)).reshape(-1, *values.shape[1:])


def _bands(values: np.ndarray, n_block: int, n_samples: int) -> np.ndarray:
    """The quantiles over the versions of a block's stacked (n_block n_samples, …) results.

    The engine's results are frames-first views of frames-last arrays: there the versions of
    a frame are contiguous, and sorting them needs no copy.
    """
    frames_last = np.moveaxis(values, (0, 1), (-1, -2))  # (…, n_sources, n_block n_samples)
    shape = frames_last.shape[:-1]
    # Sorted in place: the block's results are scratch once the peaks and spreads are taken.
    banded = quantiles(frames_last.reshape(*shape, n_block, n_samples), overwrite=True)
    return np.moveaxis(banded, (-2, -3), (0, 1))  # (n_block, n_sources, …, 3)


def _power_split(
    induced: Induced,
    p_linear: np.ndarray,
    p_angular: np.ndarray,
    mass: np.ndarray,
    inertia: np.ndarray,
    velocity: np.ndarray,
    omega: np.ndarray,
    body: Model,
) -> np.ndarray:
    """Each version's power parts of Fig. 2, as :func:`~inducedgait.results.summary.power_split`
    makes them for the point result (the same products in the same order): (frames, sources,
    :data:`~inducedgait.results.summary.POWER_PARTS`)."""
    index = body.segment_index
    hat = index["hat"]
    leg = [index[name] for name in ("foot", "shank", "thigh")]
    linear = mass[:, hat, None, None] * induced.acceleration[:, :, hat] * velocity[:, None, hat]
    rotational = inertia[:, hat, None] * induced.angular_acceleration[:, :, hat]
    rotational = rotational * omega[:, None, hat]
    to_leg = (p_linear[:, :, leg] + p_angular[:, :, leg]).sum(axis=2)
    return np.stack([linear[..., 0], linear[..., 1], rotational, to_leg], axis=2)


def _muscle_parts(
    muscles: tuple,
    body: Model,
    angle: np.ndarray,
    moments: np.ndarray | None,
    forces: dict[str, np.ndarray],
    factor: np.ndarray,
    optimised: tuple | None = None,
) -> dict[str, np.ndarray]:
    """Each muscle's load, its arms beyond the shared joint scaled by its version's factor.

    ``optimised`` = ``(lengths, max_force, reserve, exponent)`` for muscles shared by static
    optimisation: their arms (all of them scaled by the factor) and the joint moments the others
    leave are shared again in every version, so that the band holds the spread of the
    moment arms and of the sharing they cause.
    """
    names = tuple(joint.name for joint in body.joints)
    parts = {}
    for i, muscle in enumerate(muscles):
        if muscle.optimised and forces.get(muscle.name) is None:
            continue
        force = forces.get(muscle.name)
        if force is None:
            joint = muscle.share[0]
            arm = muscle.moment_arm(joint, angle[:, names.index(joint)])
            if np.any(arm == 0):
                raise InputError(
                    f"--uncertainty: muscle {muscle.name}'s moment arm at the {joint} is 0 in "
                    "a version of the trial"
                )
        if muscle.path is None:
            moment = muscle_moments(muscle, names, angle, moments, force)
        else:
            arms = moment_arm_matrix((muscle,), names, angle, optimised[0])[:, :, 0]
            moment = arms * force[:, None]
        shared = muscle.share[0] if muscle.share is not None else None
        for joint in muscle.joints:
            if joint != shared:
                moment[:, names.index(joint)] *= factor[:, i]
        parts[muscle.name] = moment
    chosen = [i for i, m in enumerate(muscles) if m.optimised and m.name not in parts]
    if chosen:
        lengths, max_force, reserve, exponent = optimised
        arms = moment_arm_matrix(tuple(muscles[i] for i in chosen), names, angle, lengths)
        arms = arms * factor[:, None, chosen]
        spanned = sorted({j for j in range(len(names)) if np.any(arms[:, j] != 0)})
        left = moments - sum(parts.values(), np.zeros_like(moments))
        target = left[:, spanned]
        known = np.all(np.isfinite(target), axis=1)
        force = np.full((angle.shape[0], len(chosen)), np.nan)
        if known.any():
            force[known] = share_moments(
                arms[known][:, spanned],
                max_force[chosen],
                target[known],
                reserve=reserve,
                exponent=exponent,
            ).force
        for k, i in enumerate(chosen):
            parts[muscles[i].name] = arms[:, :, k] * force[:, k, None]
    return {
        muscle.name: joint_moment_load(body, parts[muscle.name])
        for muscle in muscles
        if muscle.name in parts
    }


def monte_carlo(
    leg: Leg,
    options: Options,
    spreads: Spreads,
    draws: Draws,
    *,
    belt: float,
    bands: bool = True,
    each: bool = False,
    analysed: np.ndarray | None = None,
) -> Samples:
    """Every version of the leg's inputs through the whole chain, as one batched problem.

    Parameters
    ----------
    leg : Leg
        The measured leg (:func:`~inducedgait.analysis.legs.prepare_leg`).
    options : Options
        The analysis's options (contact model, muscles, cutoff, threshold, per unit).
    spreads : Spreads
        The input errors.
    draws : Draws
        Their variates, one row per version.
    belt : float
        The belt speed added to every velocity for power (the point analysis's). Units: m/s.
    bands : bool, default True
        Compute the bands (the per-frame quantiles); else only the headline results.
    each : bool, default False
        Keep every version's results (memory grows with the versions: for checks).
    analysed : ndarray of bool, shape (n_frames,), optional
        The frames analysed (default the leg's measured ones): a version's headline results
        are taken in its stance frames among them.

    Returns
    -------
    Samples
        The bands and each version's headline results.

    Raises
    ------
    InputError
        If a muscle's moment arm is 0 in a version.
    SolveError
        If a version's equations are singular at a frame.

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> from inducedgait.analysis.legs import load_trial, prepare_leg
    >>> squat = load_trial(example_trial(duration=2.0, rate=50.0))
    >>> leg = prepare_leg(squat, Options(body_mass=70.0))
    >>> draws = draw(np.random.default_rng(0), 20, n_frames=101, n_points=5, n_segments=4,
    ...              n_muscles=0, n_terms=4)
    >>> options = Options(body_mass=70.0, muscles=None)
    >>> samples = monte_carlo(leg, options, Spreads(), draws, belt=0.0)
    >>> samples.bands["acceleration"].shape, samples.peaks.shape
    ((101, 6, 4, 2, 3), (20, 6, 2))
    """
    trial, body = leg.trial, leg.body
    n_frames, n_samples = trial.n_frames, draws.n_samples
    analysed = leg.measured if analysed is None else analysed
    hat = body.segment_index["hat"]
    rate = (n_frames - 1) / (trial.time[-1] - trial.time[0])
    cutoffs = cutoff_samples(spreads, draws, options.cutoff, rate)
    # The versions in the order of their cutoffs (each filter then takes a block of them);
    # their results are put back in the draws' order at the end.
    order = np.arange(n_samples) if cutoffs is None else np.argsort(cutoffs, kind="stable")
    draws = draws.take(order)
    cutoffs = None if cutoffs is None else cutoffs[order]
    # 1. Each version's body, measured points and filter, and their kinematics.
    mass, com, com_offset, inertia = segment_samples(
        spreads,
        draws,
        body.mass,
        np.array([s.com for s in body.segments]),
        np.array([s.com_offset for s in body.segments]),
        body.inertia,
        _segment_lengths(leg),
    )
    positions = np.stack([trial.points[name] for name in body.points], axis=1)
    points = point_samples(spreads, draws, trial.time, positions, body.points)
    rigid = options.kinematics == "rigid"
    k = _kinematics(body, trial.time, points, cutoffs, com, com_offset, rigid)
    # 2. Each version's ground contact, centre of pressure and ground force (the CoP only
    # where the plate gives one: a lower threshold adds no frames the plate cannot place).
    if trial.contact is not None:
        active = np.repeat(trial.contact.astype(bool)[:, None], n_samples, axis=1)
    elif trial.grf is not None:
        finite = np.isfinite(trial.cop).all(axis=1) if trial.cop is not None else False
        thresholds = contact_threshold_samples(spreads, draws, options.contact_threshold)
        active = (trial.grf[:, 1][:, None] > thresholds) & np.asarray(finite)[..., None]
    else:
        active = np.zeros((n_frames, n_samples), dtype=bool)
    fallback = k.points["ankle"]
    if trial.cop is None:
        contact_position = fallback
    else:
        cop = np.nan_to_num(trial.cop)
        cop_x = cop_samples(spreads, draws, cop[:, 0], trial.grf[:, 1])
        cop = np.stack([cop_x, np.broadcast_to(cop[:, 1:], cop_x.shape)], axis=-1)
        contact_position = np.where(active[..., None], cop, fallback)
    if trial.grf is not None:
        contact_force = np.where(active[..., None], trial.grf[:, None], 0.0)
    muscles = muscle_set_of(options.muscles) if options.muscles is not None else ()
    factors = moment_arm_samples(spreads, draws)
    optimised = None
    if any(m.path is not None or m.optimised for m in muscles):
        max_force = np.full(len(muscles), np.nan)
        with_max = [i for i, m in enumerate(muscles) if m.max_force is not None]
        if with_max:
            max_force[with_max] = max_forces(
                tuple(muscles[i] for i in with_max), whole_body_mass(leg.body, [])
            )
        optimised = (
            segment_lengths(leg.kinematics),
            max_force,
            options.reserve_moment,
            options.activation_exponent,
        )
    columns = {
        m.name: np.ones(n_frames) if options.per_unit else trial.extra[m.force]
        for m in muscles
        if options.per_unit or m.force is not None
    }
    given = (
        None
        if trial.moments is None
        else np.stack([trial.moments[joint.name] for joint in body.joints], axis=1)
    )
    contact: ContactModel = options.contact
    held_body = contact.body(body)
    foot = body.segment_index[body.contacts[0].segment]
    index = body.segment_index
    # 3. Block by block of frames, every version at once: moments, muscles, equations, power.
    per_block = max(1, _BLOCK // n_samples)
    outputs: dict[str, list[np.ndarray]] = {}
    peak_parts = []
    for start in range(0, n_frames, per_block):
        frames = slice(start, min(start + per_block, n_frames))
        n_block = frames.stop - frames.start
        mass_b, inertia_b = _per_version(mass, n_block), _per_version(inertia, n_block)
        com_b, omega_b = _stacked(k.com, frames), _stacked(k.omega, frames)
        joints_b, active_b = _stacked(k.joint_position, frames), _stacked(active, frames)
        position_b = _stacked(contact_position, frames)
        if given is not None:
            moments = _repeated(given, frames, n_samples)
        elif trial.grf is not None:
            moments, _, _ = inverse_dynamics(
                body,
                com_b,
                _stacked(k.com_acceleration, frames),
                _stacked(k.alpha, frames),
                joints_b,
                _stacked(contact_force, frames)[:, None],
                position_b[:, None],
                mass=mass_b,
                inertia=inertia_b,
            )
        else:
            moments = None
        parts = {}
        if muscles:
            angle = _stacked(k.angle, frames)
            angle = np.stack(
                [angle[:, index[j.distal]] - angle[:, index[j.proximal]] for j in body.joints],
                axis=1,
            )
            parts = _muscle_parts(
                muscles,
                body,
                angle,
                moments,
                {name: _repeated(values, frames, n_samples) for name, values in columns.items()},
                _per_version(factors, n_block),
                optimised,
            )
        if options.per_unit and moments is not None:
            moments = np.ones_like(moments)
        # The stacked points only for a model that holds a point of them (ankle, mtp).
        points_b = {
            name: _stacked(values, frames)
            for name, values in k.points.items()
            if name == contact.at
        }
        held = contact.position(position_b, com_b[:, foot], points_b)[:, None]
        try:
            induced = induced_accelerations(
                held_body,
                com_b,
                omega_b,
                joints_b,
                held,
                contact.active(active_b)[:, None],
                moments,
                None,
                parts,
                mass=mass_b,
                inertia=inertia_b,
            )
        except SolveError as error:
            frame = frames.start + error.frame // n_samples
            raise SolveError(
                f"singular equations in version {error.frame % n_samples} of the trial "
                f"(--uncertainty) at {trial.time[frame]:.6g} s",
                file=trial.source,
                frame=trial.first_frame + frame,  # as the file numbers it
            ) from None
        velocity = _stacked(k.com_velocity, frames) + np.array([belt, 0.0])
        p_linear, p_angular = segment_power(
            mass_b,
            inertia_b,
            induced.acceleration,
            induced.angular_acceleration,
            velocity,
            omega_b,
        )
        results = {
            "acceleration": induced.acceleration,
            "angular_acceleration": induced.angular_acceleration,
            "reaction_force": induced.force,
            "power_linear": p_linear,
            "power_angular": p_angular,
            "power_split": _power_split(
                induced, p_linear, p_angular, mass_b, inertia_b, velocity, omega_b, body
            ),
            # Fig. 2's sum of the parts, each version's own: a band of a sum is no sum of bands.
            "segment_power": (p_linear + p_angular).sum(axis=2),
        }
        stance = (active[frames] & analysed[frames, None])[:, :, None]
        hat_acceleration = induced.acceleration[:, :, hat].reshape(n_block, n_samples, -1, 2)
        peak_parts.append(
            np.stack(
                [
                    np.where(stance, hat_acceleration[..., 0], -np.inf).max(axis=0),
                    np.where(stance, hat_acceleration[..., 1], -np.inf).max(axis=0),
                ],
                axis=-1,
            )
        )
        if bands:
            # Versions last (frames-last views of the engine's arrays): (n_segments, 2,
            # n_sources, n_block, n_samples) -> the spread of x and y and their correlation.
            linear = np.moveaxis(induced.acceleration, (0, 1), (-1, -2))
            linear = linear.reshape(*linear.shape[:-1], n_block, n_samples)
            sd_x, sd_y, correlation = spread_2d(linear[:, 0], linear[:, 1])
            outputs.setdefault("acceleration_sd", []).append(
                np.moveaxis(np.stack([sd_x, sd_y], axis=-1), (-2, -3), (0, 1))
            )
            outputs.setdefault("acceleration_correlation", []).append(
                np.moveaxis(correlation, (-1, -2), (0, 1))
            )
        for name, values in results.items():
            if each:
                # Frame f, version s at f N + s: (n_block, n_samples, …), in the draws' order.
                shaped = values.reshape(n_block, n_samples, *values.shape[1:])
                outputs.setdefault(f"each {name}", []).append(shaped[:, np.argsort(order)])
            if bands:
                outputs.setdefault(name, []).append(_bands(values, n_block, n_samples))
    peaks = np.max(peak_parts, axis=0)[np.argsort(order)]
    peaks = np.where(np.isfinite(peaks), peaks, np.nan)
    return Samples(
        sources=induced.sources,
        peaks=peaks,
        bands={
            name: np.concatenate(values)
            for name, values in outputs.items()
            if not name.startswith("each ")
        }
        if bands
        else None,
        each={
            name.removeprefix("each "): np.concatenate(values)
            for name, values in outputs.items()
            if name.startswith("each ")
        }
        if each
        else None,
    )


def _applies(group: str, leg: Leg, options: Options, spreads: Spreads) -> bool:
    """Whether an error source can move anything in this trial."""
    trial = leg.trial
    can = {
        "cop": trial.cop is not None,
        "cutoff": options.cutoff is not None,
        "contact_threshold": trial.contact is None and trial.grf is not None,
        "moment_arm": options.muscles is not None,
    }
    return spreads.acts(group) and can.get(group, True)


def estimate(
    leg: Leg,
    options: Options,
    *,
    belt: float,
    point: Induced,
    contact_models: dict[str, tuple[Induced, np.ndarray, np.ndarray]],
    analysed: np.ndarray | None = None,
    spreads: Spreads | None = None,
    n_sensitivity: int | None = None,
) -> Uncertainty:
    """Bands, headline spreads and their sensitivity for ``options.uncertainty`` versions.

    Parameters
    ----------
    leg : Leg
        The measured leg.
    options : Options
        Its ``uncertainty`` (the number of versions) and ``seed`` are used, and the options
        of the analysis.
    belt : float
        The point analysis's belt speed. Units: m/s.
    point : Induced
        The point analysis's induced accelerations (its headline results). Units: m/s².
    contact_models : dict
        Contact model name -> ``(Induced, power_linear, power_angular)`` of the point
        analysis under each model that holds the foot
        (:func:`~inducedgait.analysis.pipeline.run` makes them). Units: m/s², W.
    analysed : ndarray of bool, shape (n_frames,), optional
        The frames analysed (default the leg's measured ones); the headline results are
        taken in the stance frames among them.
    spreads : Spreads, optional
        The input errors; default :class:`~inducedgait.core.uncertainty.Spreads`'s.
    n_sensitivity : int, optional
        Versions for each source alone; default a fifth of the versions, at least 20.

    Returns
    -------
    Uncertainty
        The bands, the headline results and what moves them.

    Raises
    ------
    InputError
        For the two-legged model or ``--contralateral`` (:func:`check_uncertainty`).

    Examples
    --------
    >>> from inducedgait import analyze, example_trial
    >>> result = analyze(example_trial(duration=2.0, rate=50.0), body_mass=70.0, uncertainty=40)
    >>> result.acceleration_quantiles.dims[-1], result.attrs["uncertainty_samples"]
    ('quantile', 40)
    """
    check_uncertainty(options)
    analysed = leg.measured if analysed is None else analysed
    stance = leg.active & analysed
    spreads = Spreads() if spreads is None else spreads
    n_samples = int(options.uncertainty)
    n_sensitivity = max(20, n_samples // 5) if n_sensitivity is None else n_sensitivity
    trial = leg.trial
    n_muscles = len(muscle_set_of(options.muscles)) if options.muscles is not None else 0
    rng = np.random.default_rng(options.seed)
    draws = draw(
        rng,
        max(n_samples, n_sensitivity),
        n_frames=trial.n_frames,
        n_points=len(leg.body.points),
        n_segments=len(leg.body.segments),
        n_muscles=n_muscles,
        n_terms=skin_terms(trial.time[-1] - trial.time[0], spreads.skin_bandwidth),
    )
    samples = monte_carlo(
        leg, options, spreads, draws.head(n_samples), belt=belt, analysed=analysed
    )
    hat = leg.body.segment_index["hat"]
    hat_point = point.acceleration[:, :, hat]
    peak = np.stack(
        [peak_in_stance(hat_point[..., axis], stance[:, None]) for axis in (0, 1)], axis=-1
    )
    # One error source at a time, on the first versions' very draws.
    groups = tuple(GROUPS)
    widths = np.zeros((*peak.shape, len(groups) + 1))
    for g, group in enumerate(groups):
        if _applies(group, leg, options, spreads):
            alone = monte_carlo(
                leg,
                options,
                spreads.only(group),
                draws.head(n_sensitivity),
                belt=belt,
                bands=False,
                analysed=analysed,
            )
            widths[..., g] = half_width(np.moveaxis(alone.peaks, 0, -1))
    # The contact model: half the range of the point results over the models.
    by_model = np.stack(
        [
            np.stack(
                [
                    # Every model holds the foot where it has ground contact.
                    peak_in_stance(induced.acceleration[:, :, hat, axis], stance[:, None])
                    for axis in (0, 1)
                ],
                axis=-1,
            )
            for induced, _, _ in contact_models.values()
        ]
    )
    widths[..., -1] = (np.max(by_model, axis=0) - np.min(by_model, axis=0)) / 2
    # Without stance there is no headline result to move.
    widths[np.isnan(peak)] = np.nan
    notes = [
        f"uncertainty: {n_samples} versions of the inputs (seed {options.seed}); bands are their "
        "5 % … 95 % range; sensitivity from each error source alone "
        f"({n_sensitivity} versions each); other contact models as curves of their own"
    ]
    return Uncertainty(
        n_samples=n_samples,
        seed=int(options.seed),
        spreads=spreads,
        samples=samples,
        peak=peak,
        peak_bands=quantiles(np.moveaxis(samples.peaks, 0, -1)),
        perturbations=(*groups, STRUCTURAL),
        widths=widths,
        shares=np.concatenate(
            [shares(widths[..., :-1], axis=-1), np.full((*peak.shape, 1), np.nan)], axis=-1
        ),
        n_sensitivity=n_sensitivity,
        contact_models=contact_models,
        notes=notes,
    )
