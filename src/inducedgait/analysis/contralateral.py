"""The other leg: its hip load on the HAT (one-leg model), or the two-legged model.

In the paper's one-leg model the other leg acts on the HAT at its hip with a force and a moment
(the source ``contralateral``). They come from the other leg's own inverse dynamics
(:class:`~inducedgait.core.options.OtherLeg`, :class:`~inducedgait.core.options.OtherSide`)
or, without its data, from this leg's own half a gait cycle later
(:class:`~inducedgait.core.options.HalfCycle`; Hof & Otten 2005). The two-legged model
instead puts both legs under the HAT, each foot pinned in its own stance.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Any

import numpy as np

from ..core.contacts import ContactModel
from ..core.events import gait_cycles
from ..core.kinematics import SegmentKinematics, segment_kinematics
from ..core.loads import point_load
from ..core.model import Model, bilateral_model
from ..core.options import HalfCycle, Options, OtherLeg, OtherSide
from ..errors import InputError
from ..io import LAB_SUFFIXES
from ..io.gaps import find_runs, frame_ranges
from ..io.model_toml import other_leg_suffix, read_other_leg
from ..io.trial import Trial
from .legs import Leg, load_trial

__all__ = [
    "check_mode",
    "half_cycle_load",
    "hip_load",
    "on_frames",
    "other_leg_model",
    "other_leg_trial",
    "other_suffix",
    "two_legs",
    "unknown_note",
]


def other_leg_trial(mode: OtherLeg | OtherSide, trial: Any, options: Options) -> Trial:
    """The other leg's trial: its own table or file, or the other side of this file.

    Parameters
    ----------
    mode : OtherLeg or OtherSide
        Where the other leg is.
    trial : str, path, DataFrame or Trial
        The analysed leg's trial as given (for ``OtherSide``: a C3D or TRC file).
    options : Options
        The reading options (for ``OtherSide``; an ``OtherLeg``'s file is read as it is).

    Returns
    -------
    Trial
        The other leg's trial, as read.

    Raises
    ------
    InputError
        For ``OtherSide`` with a trial that is not a C3D or TRC file.

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> other_leg_trial(OtherLeg(example_trial()), None, Options()).n_frames
    401
    """
    if isinstance(mode, OtherLeg):
        return load_trial(mode.trial)
    if not isinstance(trial, str | os.PathLike) or Path(trial).suffix.lower() not in LAB_SUFFIXES:
        source = trial if isinstance(trial, str | os.PathLike) else getattr(trial, "source", None)
        raise InputError(
            "--contralateral other-side needs a .c3d or .trc file with both legs",
            file=None if source is None else str(source),
        )
    return load_trial(trial, options, side="left" if options.side == "right" else "right")


def other_leg_model(model: Any) -> Any:
    """The other leg's segments: a model file's ``[segments.foot_l]`` … tables, else the same.

    Parameters
    ----------
    model : str, path, Model or None
        The analysed leg's model (file or object).

    Returns
    -------
    Model, str, path or None
        The other leg's one-leg model read from the file, or ``model`` itself.

    Examples
    --------
    >>> other_leg_model(None) is None
    True
    """
    return read_other_leg(model) if isinstance(model, str | os.PathLike) else model


#: What the other leg's per-frame arrays hold where it has no frame of this leg's: numbers for
#: the core that no output uses (those frames are not analysed), in the reader's own terms
#: (no force, its centre of pressure and other foot unknown, the foot in swing).
_UNKNOWN_FILL = {
    "grf": 0.0,
    "cop": np.nan,
    "contact": 0,
    "contact_state": "swing",
    "ground_force": 0.0,
    "other_foot": np.nan,
    "lab_moments": np.nan,
}


def _on_frames(values: np.ndarray, name: str, index: np.ndarray, n_frames: int) -> np.ndarray:
    """One per-frame array of the other leg put on this leg's ``n_frames`` frames."""
    first, last = int(index[0]), int(index[-1]) + 1
    before, after = first, n_frames - last
    pad = [(before, after)] + [(0, 0)] * (values.ndim - 1)
    if name == "points":
        # Its points continued smoothly (an odd reflection, as a zero-phase filter pads), so
        # that the low-pass over its own frames is as without the extra frames.
        return np.pad(values, pad, mode="reflect", reflect_type="odd")
    if name in _UNKNOWN_FILL:
        return np.pad(values, pad, mode="constant", constant_values=_UNKNOWN_FILL[name])
    return np.pad(values, pad, mode="edge")


def on_frames(other: Trial, time: np.ndarray) -> tuple[Trial, np.ndarray]:
    """The other leg's trial on this leg's frames, and where it has data.

    Both legs on one clock (:func:`~inducedgait.analysis.checks.check_other_leg`), e.g. the
    two sides of one C3D file, each kept over the frames its own markers allow: the other leg
    is cut to this leg's frames, and where it has none its load is unknown. There its arrays
    are filled (points continued smoothly, no force, the foot in swing) only so that the core
    has numbers; those frames are not analysed.

    Parameters
    ----------
    other : Trial
        The other leg, as read, on this leg's clock (checked). Units: SI.
    time : ndarray, shape (n_frames,)
        This leg's frame times. Units: s.

    Returns
    -------
    trial : Trial
        The other leg on exactly these frames.
    known : ndarray of bool, shape (n_frames,)
        Where the other leg has a frame of its own.

    Examples
    --------
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = (load_trial(t) for t in walking_trials(strides=1))
    >>> trial, known = on_frames(load_trial(walking_trials(strides=1)[1].iloc[:100]), right.time)
    >>> trial.n_frames, int(known.sum())
    (111, 100)
    """
    step = float(np.median(np.diff(time))) if time.size > 1 else 1.0
    position = (np.asarray(other.time) - time[0]) / step
    index = np.rint(position).astype(int)
    inside = (index >= 0) & (index < time.size)
    index = index[inside]
    known = np.zeros(time.size, dtype=bool)
    known[index] = True
    if known.all() and other.n_frames == time.size:
        return other, known
    kept = np.flatnonzero(inside)
    changes: dict[str, Any] = {
        "time": np.asarray(time, dtype=float),
        # This leg's frames, numbered as its file numbers them.
        "first_frame": other.first_frame + int(np.rint((time[0] - other.time[0]) / step)),
    }
    for item in dataclasses.fields(other):
        value = getattr(other, item.name)
        if item.name in ("time", "events", "first_frame"):  # events are times, not frames
            continue
        if isinstance(value, np.ndarray) and value.shape[:1] == (other.n_frames,):
            changes[item.name] = _on_frames(value[kept], item.name, index, time.size)
        elif isinstance(value, dict) and all(
            isinstance(v, np.ndarray) and v.shape[:1] == (other.n_frames,) for v in value.values()
        ):
            changes[item.name] = {
                key: _on_frames(v[kept], item.name, index, time.size) for key, v in value.items()
            }
    return dataclasses.replace(other, **changes), known


def unknown_note(other: Trial, known: np.ndarray) -> str:
    """The note on this leg's frames where the other leg has none (:func:`on_frames`).

    Parameters
    ----------
    other : Trial
        The other leg on this leg's frames. Units: s (its ``time``).
    known : ndarray of bool, shape (n_frames,)
        Where it has a frame of its own.

    Returns
    -------
    str
        Which frames and times, and that they are not analysed.

    Examples
    --------
    >>> trial = Trial(np.arange(5) / 10.0, {}, source="left.csv")
    >>> unknown_note(trial, np.array([0, 1, 1, 1, 0], dtype=bool))[:63]
    'the other leg (left.csv) has no frame of its own in 2 frames of'
    """
    runs = find_runs(~np.asarray(known, dtype=bool))
    spans = ", ".join(f"{other.time[a]:.6g}–{other.time[b]:.6g} s" for a, b in runs)
    return (
        f"the other leg ({other.source}) has no frame of its own in {int((~known).sum())} "
        f"frames of this leg's (frames {frame_ranges(runs, offset=other.first_frame)}; {spans}; "
        "its record does not "
        "cover them): its load on the HAT is unknown there, so they are not analysed (NaN)"
    )


def _check_same_frames(leg: Leg, other: Leg) -> None:
    """Both legs' tables must hold the same frames."""
    if other.trial.n_frames != leg.trial.n_frames or not np.allclose(
        other.trial.time, leg.trial.time, rtol=0, atol=1e-6
    ):
        raise InputError(
            f"the other leg's times differ from {leg.trial.source}'s; both must share the frames",
            file=other.trial.source,
            column="time",
        )


def _hip_index(leg: Leg) -> int:
    return next(j for j, joint in enumerate(leg.body.joints) if joint.name == "hip")


def _thigh_on_hat(leg: Leg, position: np.ndarray, force: np.ndarray, moment: np.ndarray):
    """Load on the HAT of another thigh that pushes with ``force`` at ``position``.

    The force is the thigh's joint force (distal on proximal); the HAT, proximal, receives
    ``-moment`` of the thigh's hip moment.
    """
    hat = leg.body.joints[_hip_index(leg)].proximal
    com = leg.kinematics.com[:, leg.body.segment_index[hat]]
    return point_load(leg.body, hat, com, position, force, -moment)


def hip_load(leg: Leg, other: Leg) -> np.ndarray:
    """Load of the other leg's hip on this leg's HAT, from the other leg's inverse dynamics.

    Parameters
    ----------
    leg, other : Leg
        The analysed and the other leg (same frames).

    Returns
    -------
    ndarray, shape (n_frames, n_segments, 3)
        Force and moment about the HAT's CoM. Units: N, N m.

    Raises
    ------
    InputError
        If the two legs' frames differ.

    Examples
    --------
    >>> from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials
    >>> from inducedgait.analysis.legs import load_trial, prepare_leg
    >>> right, left = walking_trials()
    >>> options = Options(body_mass=WALKING_BODY_MASS)
    >>> legs = [prepare_leg(load_trial(trial), options) for trial in (right, left)]
    >>> hip_load(*legs).shape[1:]  # on the HAT alone
    (4, 3)
    """
    _check_same_frames(leg, other)
    moments, forces, _ = other.inverse
    hip = _hip_index(other)
    position = other.kinematics.joint_position[:, hip]
    return _thigh_on_hat(leg, position, forces[:, hip], moments[:, hip])


def half_cycle_load(leg: Leg) -> tuple[np.ndarray, str, np.ndarray]:
    """The other leg's hip load estimated as this leg's own, half a gait cycle later.

    Parameters
    ----------
    leg : Leg
        The analysed leg, with a complete gait cycle.

    Returns
    -------
    load : ndarray, shape (n_frames, n_segments, 3)
        Units: N, N m.
    note : str
        What was estimated from which cycle.
    known : ndarray of bool, shape (n_frames,)
        Where the estimate comes from frames of this leg that are analysed (both neighbours
        of the shifted time measured: :attr:`~inducedgait.analysis.legs.Leg.measured`).

    Raises
    ------
    InputError
        If the leg has no complete gait cycle.

    Examples
    --------
    >>> from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials
    >>> from inducedgait.analysis.legs import load_trial, prepare_leg
    >>> leg = prepare_leg(load_trial(walking_trials()[0]), Options(body_mass=WALKING_BODY_MASS))
    >>> load, note, known = half_cycle_load(leg)
    >>> note[:60], bool(known.all())
    ("contralateral: the other leg's hip force and moment estimate", True)
    """
    cycles = gait_cycles(leg.heel_strikes())
    if not cycles:
        raise InputError(
            "--contralateral half-cycle needs a complete gait cycle (two heel strikes) of the "
            "analysed leg",
            file=leg.trial.source,
        )
    start, end = cycles[0]
    period = end - start
    moments, forces, _ = leg.inverse
    hip = _hip_index(leg)
    time = leg.trial.time
    # The other leg at t does what this one did at t + T/2, folded into the first full cycle.
    shifted = start + np.mod(time + period / 2 - start, period)
    force = np.stack([np.interp(shifted, time, forces[:, hip, a]) for a in (0, 1)], axis=1)
    moment = np.interp(shifted, time, moments[:, hip])
    load = _thigh_on_hat(leg, leg.kinematics.joint_position[:, hip], force, moment)
    # Linear interpolation: 1 only where both frames around the shifted time are measured.
    known = np.interp(shifted, time, leg.measured.astype(float)) > 1.0 - 1e-9
    note = (
        "contralateral: the other leg's hip force and moment estimated as this leg's own, "
        f"half a gait cycle ({period / 2:.3f} s) later, from the cycle {start:.3f}–{end:.3f} s, "
        "at this leg's hip point"
    )
    return load, note, known


def other_suffix(leg: Leg, other: Leg, model: Any) -> str:
    """The other leg's suffix (DESIGN §2): ``_r`` if the analysed leg is the left one, else ``_l``.

    The sides are those the readers know (C3D, TRC); for two trial tables, the model file's
    other-leg tables decide, and without them it is ``_l``.

    Parameters
    ----------
    leg, other : Leg
        The analysed and the other leg.
    model : str, path, Model or None
        The model (a file may have other-leg tables).

    Returns
    -------
    str
        ``"_l"`` or ``"_r"``.

    Raises
    ------
    InputError
        If both legs are the same side, or the model file's tables name the wrong one.

    Examples
    --------
    >>> from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials
    >>> from inducedgait.analysis.legs import load_trial, prepare_leg
    >>> options = Options(body_mass=WALKING_BODY_MASS)
    >>> legs = [prepare_leg(load_trial(trial), options) for trial in walking_trials()]
    >>> other_suffix(*legs, None)
    '_l'
    """
    side, other_side = leg.trial.side, other.trial.side
    if side is not None and side == other_side:
        raise InputError(
            f"the two-legged model's other leg is the {side} leg too (the analysed leg is "
            f"{leg.trial.source}'s {side})",
            file=other.trial.source,
        )
    if side is not None:
        suffix = "_r" if side == "left" else "_l"
    elif other_side is not None:
        suffix = "_l" if other_side == "left" else "_r"
    else:
        suffix = None
    tables = other_leg_suffix(model) if isinstance(model, str | os.PathLike) else None
    if suffix is not None and tables is not None and tables != suffix:
        leg_name = "left" if suffix == "_l" else "right"
        raise InputError(
            f"the other leg is the {leg_name} one (suffix {suffix}), but the model file "
            f"describes it in [segments.foot{tables}] … tables",
            file=str(model),
        )
    return suffix or tables or "_l"


TwoLegs = tuple[Model, SegmentKinematics, np.ndarray, np.ndarray, np.ndarray | None, list[str]]


def two_legs(
    leg: Leg,
    other: Leg,
    moments: np.ndarray | None,
    contact: ContactModel,
    cutoff: float | None,
    suffix: str,
) -> TwoLegs:
    """Model, kinematics, contacts and joint moments of HAT and both legs (other leg: `suffix`).

    Parameters
    ----------
    leg, other : Leg
        The analysed and the other leg (same frames).
    moments : ndarray, shape (n_frames, 3), optional
        The analysed leg's joint moments. Units: N m.
    contact : ContactModel
        Holds each foot in its own stance.
    cutoff : float or None
        The filter's cutoff for the joint kinematics. Units: Hz.
    suffix : str
        ``"_l"`` or ``"_r"``.

    Returns
    -------
    body : Model
        HAT and both legs.
    kinematics : SegmentKinematics
        Of its seven segments.
    contact_position : ndarray, shape (n_frames, 2, 2)
        The held points of both feet. Units: m.
    active : ndarray of bool, shape (n_frames, 2)
        Where each is held.
    moments : ndarray, shape (n_frames, 6) or None
        Both legs' joint moments (None if one leg has none). Units: N m.
    notes : list of str
        What the user must know.

    Examples
    --------
    >>> from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials
    >>> from inducedgait.analysis.legs import load_trial, prepare_leg
    >>> from inducedgait.core.contacts import CONTACT_MODELS
    >>> options = Options(body_mass=WALKING_BODY_MASS)
    >>> legs = [prepare_leg(load_trial(trial), options) for trial in walking_trials()]
    >>> body = two_legs(*legs, None, CONTACT_MODELS["cop"], 6.0, "_l")[0]
    >>> [contact.name for contact in body.contacts]
    ['ground', 'ground_l']
    """
    _check_same_frames(leg, other)
    body = contact.body(bilateral_model(leg.body, other.body, suffix=suffix))
    points = {**leg.trial.points}
    points |= {name + suffix: other.trial.points[name] for name in ("mtp", "ankle", "knee", "hip")}
    kinematics = segment_kinematics(body, leg.trial.time, points, cutoff)
    positions, actives = [], []
    for one in (leg, other):
        _, position, active = one.held(contact)
        positions.append(position)
        actives.append(active)
    other_moments, notes = other.joint_moments()
    if moments is None or other_moments is None:
        both = None
    else:
        both = np.concatenate([moments, other_moments], axis=1)
    notes = [
        f"two-legged model: the other leg is {other.trial.source} (suffix {suffix})",
        *(f"other leg ({suffix}): {note}" for note in notes),
    ]
    return (
        body,
        kinematics,
        np.concatenate(positions, axis=1),
        np.concatenate(actives, axis=1),
        both,
        notes,
    )


def check_mode(options: Options) -> None:
    """The two-legged model needs the other leg's own data.

    Parameters
    ----------
    options : Options
        Its ``model_kind`` and ``contralateral``.

    Raises
    ------
    InputError
        For the two-legged model without the other leg's trial.

    Examples
    --------
    >>> check_mode(Options(model_kind="bilateral", contralateral="half-cycle"))
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: the two-legged model needs the other leg's trial ...
    """
    if options.model_kind == "bilateral" and (
        options.contralateral is None or isinstance(options.contralateral, HalfCycle)
    ):
        raise InputError("the two-legged model needs the other leg's trial (--contralateral)")
