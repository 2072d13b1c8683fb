"""One measured leg made ready for the core: its trial, model, kinematics, contact and belt.

:func:`prepare_leg` takes a trial (read by :func:`load_trial`) through the first steps of the
method: the frames of the analysed interval, the body model (a file, or Winter's table scaled to
the trial, with the file's body mass where it has one), the checked filter cutoff, the ground
contact and the contact state per frame, and the kinematics (filtered points, CoMs, angles and
their derivatives). A :class:`Leg` then knows where its foot is held under each contact model,
its joint moments (the trial's, else by inverse dynamics), its heel strikes (the file's events,
else the force's or contact's) and whether it walks on a treadmill.

**Contact state** (:data:`~inducedgait.core.contacts.CONTACT_STATES`, DESIGN §2). A frame is
``stance`` where the foot has ground contact (a plate measures this foot alone, or the table's
``contact``/force says so), ``shared`` or ``unmeasured`` where a lab reader says so (both feet on
one plate; the foot partly off a plate), and otherwise ``swing`` — unless the foot is on the
ground: by its kinematics (:func:`foot_on_ground`: its ankle or mtp point within
:data:`GROUND_HEIGHT` of its lowest level and slower than :data:`GROUND_SPEED`) or between the
file's own foot strike and foot off. A run of such frames that touches a stance is that stance's
edge, measured by its plate below the contact threshold, and stays ``swing``; a run that touches
none is ``unmeasured``: the foot stands on the floor beside the plates. Only ``swing`` and
``stance`` frames are analysed (:attr:`Leg.measured`).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.contacts import (
    ANALYSED_STATES,
    CONTACT_STATES,
    STATE_DTYPE,
    STATE_REASONS,
    ContactModel,
)
from ..core.events import check_events, event_stances, heel_strikes
from ..core.inverse import inverse_dynamics
from ..core.kinematics import (
    SegmentKinematics,
    lowpass,
    lowpass_runs,
    run_velocity,
    segment_kinematics,
)
from ..core.model import ONE_LEG_POINTS, Model, one_leg_model, winter_segments
from ..core.options import DEFAULTS, Options, checked_body_mass
from ..errors import InputError
from ..io import read_trial
from ..io.gaps import find_runs, frame_ranges
from ..io.model_toml import read_model
from ..io.table import check_interval, interval_words
from ..io.trial import Trial
from . import checks
from .body_mass import DISAGREEMENT, Weighing, is_static, weigh_static, weigh_walking

if TYPE_CHECKING:
    import pandas as pd

    TrialLike = str | os.PathLike | pd.DataFrame | Trial

__all__ = [
    "GROUND_HEIGHT",
    "GROUND_SPEED",
    "INTERVAL_MARGIN",
    "STANCE_EDGE",
    "Leg",
    "contact_states",
    "describe_states",
    "foot_on_ground",
    "load_trial",
    "prepare_leg",
    "resolve_model",
]

#: A stance foot whose CoP point moves backwards faster than this is on a treadmill. Units: m/s.
TREADMILL_SPEED = 0.3
#: … and does so steadily: the spread (interquartile range) of that speed stays below. Units: m/s.
TREADMILL_SPREAD = 0.25
#: A foot point is low within this height above its lowest level in the trial: the ankle and
#: mtp stay within 1–2 cm of it from heel strike to heel off (ankle) and from foot flat to toe
#: off (mtp), and rise 10–15 cm in swing. Units: m.
GROUND_HEIGHT = 0.03
#: … and slow below this speed: a foot point on the ground moves under 0.2 m/s (it rolls), one
#: in swing at 1–5 m/s except in the few frames after toe off and before heel strike. Units: m/s.
GROUND_SPEED = 0.5
#: The default interval reaches this beyond the swing around the measured stances: the
#: low-pass filter's edge (a 6 Hz Butterworth settles within about 1/6 s) falls on frames
#: that are on the ground off the plates, not analysed anyway. Units: s.
INTERVAL_MARGIN = 0.1
#: A stance's edge: the frames next to a plate's stance where the foot is on the ground by its
#: kinematics, the plate's force below the threshold. They last up to 0.03 s on the shared
#: trials and the synthetic walk (0.017 s on the OpenSim walk, 0.02 s on the Plug-in Gait walk,
#: 0.03 s on the synthetic one): twice that. Frames on the ground further from the stance are
#: the foot beside the plate (unmeasured), never swing. Units: s.
STANCE_EDGE = 0.06


def load_trial(trial: TrialLike, options: Options = DEFAULTS, *, side: str | None = None) -> Trial:
    """A :class:`Trial` from a path, a DataFrame in the trial-table schema, or a Trial.

    Parameters
    ----------
    trial : str, path, pandas.DataFrame or Trial
        The trial table (DESIGN §2) or a C3D or TRC file; a Trial is used as it is.
    options : Options, optional
        Its reading options (side, marker map, …) are passed to the reader of a file.
    side : {"right", "left"}, optional
        Read this leg instead of ``options.side`` (the other leg of a C3D or TRC file).

    Returns
    -------
    Trial
        In SI units, with the reader's notes.

    Raises
    ------
    InputError
        If the file cannot be read, the table breaks the schema, or a reading option is given
        for a table it does not apply to.

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> load_trial(example_trial()).source
    '<DataFrame>'
    """
    if isinstance(trial, Trial):
        return trial
    reading = options.reading | ({} if side is None else {"side": side})
    if isinstance(trial, str | os.PathLike):
        return read_trial(trial, **reading)
    from ..io.table import trial_from_frame

    for name in ("side", "marker_map", "joint_centres", "forces", "progression"):
        if reading[name] != getattr(DEFAULTS, name):
            raise InputError(f"{name} applies to .c3d and .trc files only", file="<DataFrame>")
    return trial_from_frame(
        trial,
        source="<DataFrame>",
        max_gap=reading["max_gap"],
        start=reading["start"],
        end=reading["end"],
    )


def resolve_model(model: Any, trial: Trial, *, body_mass: float | None = None) -> Model:
    """The model to use: a TOML path, a Model, or Winter's table scaled to the trial.

    Parameters
    ----------
    model : str, path, Model or None
        A model file (DESIGN §2) or object; ``None`` needs ``body_mass``.
    trial : Trial
        Its mean segment lengths scale Winter's table.
    body_mass : float, optional
        Whole-body mass for Winter's (2009) table. Units: kg.

    Returns
    -------
    Model
        The body model to analyse the trial with.

    Raises
    ------
    InputError
        If both or neither of ``model`` and ``body_mass`` are given, or the body mass is not a
        positive number.

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> trial = load_trial(example_trial())
    >>> round(resolve_model(None, trial, body_mass=70.0).segments[0].mass, 4)
    1.015
    """
    if model is not None and body_mass is not None:
        raise InputError("give a model or a body mass, not both")
    if isinstance(model, Model):
        return model
    if model is not None:
        return read_model(model)
    if body_mass is None:
        raise InputError("no body model: give a model file (--model) or a body mass (--body-mass)")
    body_mass = checked_body_mass(body_mass)
    lengths = {name: float(np.mean(trial.segment_lengths[name])) for name in ONE_LEG_POINTS}
    return one_leg_model(winter_segments(float(body_mass), lengths), body_mass=float(body_mass))


def _interval(trial: Trial, start: float | None, end: float | None) -> Trial:
    """The frames of a trial within [start, end] (s), or all of them."""
    if start is None and end is None:
        return trial
    check_interval(start, end, trial.time, trial.source)
    first = -np.inf if start is None else start
    last = np.inf if end is None else end
    # The frames first <= time <= last of the increasing times are one run: a slice (a mask
    # over (n, 2) rows costs 0.2 ms per array at 10,000 frames).
    keep = slice(
        int(np.searchsorted(trial.time, first, side="left")),
        int(np.searchsorted(trial.time, last, side="right")),
    )
    n_kept = max(keep.stop - keep.start, 0)
    if n_kept < 4:
        raise InputError(
            f"the interval {interval_words(start, end)} holds {n_kept} frames; the trial runs "
            f"{trial.time[0]:g} … {trial.time[-1]:g} s and an analysis needs at least 4",
            file=trial.source,
        )

    def cut(values):
        return None if values is None else values[keep]

    return replace(
        trial,
        first_frame=trial.first_frame + keep.start,
        time=trial.time[keep],
        points={name: values[keep] for name, values in trial.points.items()},
        grf=cut(trial.grf),
        cop=cut(trial.cop),
        contact=cut(trial.contact),
        moments=None
        if trial.moments is None
        else {name: values[keep] for name, values in trial.moments.items()},
        extra={name: values[keep] for name, values in trial.extra.items()},
        contact_state=cut(trial.contact_state),
        lab_moments=None
        if trial.lab_moments is None
        else {name: values[keep] for name, values in trial.lab_moments.items()},
        ground_force=cut(trial.ground_force),
        other_foot=None
        if trial.other_foot is None
        else {name: values[keep] for name, values in trial.other_foot.items()},
        lengths_3d=None
        if trial.lengths_3d is None
        else {name: values[keep] for name, values in trial.lengths_3d.items()},
        notes=(*trial.notes, f"analysed {trial.time[keep][0]:g} … {trial.time[keep][-1]:g} s"),
    )


def _around_stances(trial: Trial, options: Options) -> tuple[float | None, float | None, str]:
    """The default interval: the measured stances, the swing before and after each, a margin.

    A stance is measured where a plate carries this foot alone (or the ``contact`` column
    says so); the swing before the first and after the last reaches back and on to where
    the foot is next on the ground off the plates (by its low-passed kinematics,
    :func:`foot_on_ground`), or the trial's end; :data:`INTERVAL_MARGIN` more on each side
    keeps the filter's edge off the analysed frames. Returns ``(None, None, "")`` where the
    interval is the whole trial.
    """
    if trial.contact is not None:
        active = np.asarray(trial.contact, dtype=bool)
    elif trial.grf is not None:
        active = trial.grf[:, 1] > options.contact_threshold
    else:
        return None, None, ""
    if trial.contact_state is not None:
        active = active & (trial.contact_state == "stance")
    if not active.any() or trial.n_frames < 16:
        return None, None, ""
    time = trial.time
    rate = 1.0 / trial.frame_step
    cutoff = options.cutoff if options.cutoff is not None else 6.0
    points = [trial.points["mtp"], trial.points["ankle"]]
    if cutoff < 0.4 * rate:
        points = [lowpass(values, rate, cutoff) for values in points]
    off_plates = foot_on_ground(time, *points) & ~active
    stances = np.flatnonzero(active)
    first, last = int(stances[0]), int(stances[-1])
    before = np.flatnonzero(off_plates[:first])
    after = np.flatnonzero(off_plates[last + 1 :])
    # The edge of a stance (STANCE_EDGE) is no contact off the plates.
    before = before[time[first] - time[before] > STANCE_EDGE]
    after = after[time[last + 1 + after] - time[last] > STANCE_EDGE] + last + 1
    begin = time[before[-1]] if before.size else time[0]
    end = time[after[0]] if after.size else time[-1]
    # On frames: the first and last frame within the margin.
    begin = time[np.searchsorted(time, begin - INTERVAL_MARGIN - 1e-9)]
    end = time[np.searchsorted(time, end + INTERVAL_MARGIN + 1e-9, side="right") - 1]
    if begin <= time[0] and end >= time[-1]:
        return None, None, ""
    runs = find_runs(active)
    spans = ", ".join(f"{time[a]:.6g}–{time[b]:.6g} s" for a, b in runs[:4])
    cut_before, cut_after = time[time < begin], time[time > end]
    left = [f"{part[0]:.6g}–{part[-1]:.6g} s" for part in (cut_before, cut_after) if part.size]
    note = (
        f"analysed interval {begin:.6g}–{end:.6g} s, around the stances a force plate measures "
        f"({spans}{', …' if len(runs) > 4 else ''}) with the swing before and after them "
        f"(the default, --interval stances): left out {' and '.join(left)}, where no plate "
        "measures this foot and the foot is on the ground off the plates beyond that swing; "
        "the checks judge the analysed interval only (--start, --end or --interval all for "
        "another)"
    )
    return float(begin), float(end), note


def _check_cutoff(trial: Trial, cutoff: float | None) -> None:
    """The cutoff must lie below 0.4 × the trial's sampling rate (constant, as read)."""
    if cutoff is None:
        return
    rate = 1.0 / trial.frame_step
    if not 0 < cutoff < 0.4 * rate:
        raise InputError(
            f"cutoff must be above 0 and below 0.4 × the sampling rate ({0.4 * rate:g} Hz), "
            f"got {cutoff:g} Hz",
            file=trial.source,
        )


def _contact(trial: Trial, contact_threshold: float) -> tuple[np.ndarray, list[str]]:
    """Ground contact per frame: the ``contact`` column, else the vertical force's threshold."""
    notes = []
    if trial.contact is not None:
        active = trial.contact.astype(bool)
    elif trial.grf is not None:
        active = trial.grf[:, 1] > contact_threshold
    else:
        active = np.zeros(trial.n_frames, dtype=bool)
        # What would measure it, in the terms of the file's own format.
        suffix = Path(str(trial.source)).suffix.lower()
        give = {
            ".trc": "give --forces FILE.mot (the OpenSim ground reactions recorded with it)",
            ".c3d": "the C3D file needs its force plates",
        }.get(suffix, "give grf_*, cop_* or contact with cop_* columns")
        notes.append(
            "no force plates or contact: no frame is a measured stance; the foot swings where "
            "it is off the ground, and is unmeasured (not analysed) where its kinematics put it "
            f"on the ground; to analyse those, {give}"
        )
    if active.any() and trial.cop is None:
        frame = trial.first_frame + int(np.argmax(active))
        raise InputError(
            "the foot has ground contact but the table has no centre of pressure",
            file=trial.source,
            column="cop_x",
            frame=frame,
        )
    if trial.cop is not None:
        missing = active & ~(np.isfinite(trial.cop[:, 0]) & np.isfinite(trial.cop[:, 1]))
        if missing.any():
            frame = trial.first_frame + int(np.argmax(missing))
            raise InputError(
                "the foot has ground contact but no finite centre of pressure",
                file=trial.source,
                column="cop_x",
                frame=frame,
            )
    return active, notes


def _filter_forces(trial: Trial, active: np.ndarray, cutoff: float | None) -> Trial:
    """The GRF and CoP low-passed like the points, stance by stance, keeping their moment.

    The forces (x, y), the CoP's height and the GRF's moment about the origin
    (``cop_x F_y − cop_y F_x``) are filtered; the CoP follows from them, so the filtered force
    acts with the filtered moment (filtering the CoP itself would not keep it).
    """
    if trial.grf is None:
        return trial
    if cutoff is None:
        note = "filter forces: no cutoff (--cutoff none), so the forces are used as measured too"
        return replace(trial, notes=(*trial.notes, note))
    cop = np.nan_to_num(trial.cop)
    grf = trial.grf
    moment = cop[:, 0] * grf[:, 1] - cop[:, 1] * grf[:, 0]
    signals = np.column_stack([grf, cop[:, 1], moment])
    filtered = lowpass_runs(np.where(active[:, None], signals, 0.0), trial.time, active, cutoff)
    force, height, moment = filtered[:, :2], filtered[:, 2], filtered[:, 3]
    # Where the filtered vertical force is no longer positive the CoP is undefined: as measured.
    usable = active & (force[:, 1] > 0)
    along = cop[:, 0].copy()
    np.divide(moment + height * force[:, 0], force[:, 1], where=usable, out=along)
    new_cop = np.where(usable[:, None], np.column_stack([along, height]), trial.cop)
    new_grf = np.where(active[:, None], force, grf)
    return replace(
        trial,
        grf=new_grf,
        cop=new_cop,
        notes=(
            *trial.notes,
            f"ground reaction and CoP low-passed at {cutoff:g} Hz like the points, stance by "
            "stance (filter forces)",
        ),
    )


@dataclass(frozen=True)
class Leg:
    """One measured leg, ready for the core.

    Parameters
    ----------
    trial : Trial
        The analysed frames of the trial.
    body : Model
        Its one-leg model.
    kinematics : SegmentKinematics
        Of ``body``'s segments.
    active : ndarray of bool, shape (n_frames,)
        Ground contact per frame.
    contact_position : ndarray, shape (n_frames, 1, 2)
        The CoP where the foot has contact, the ankle elsewhere (unused there). Units: m.
    contact_threshold : float
        The threshold the contact came from, where it came from the force. Units: N.
    notes : tuple of str
        What the reader and the preparation did that the user must know.
    state : ndarray of str, shape (n_frames,)
        The foot's contact state per frame (:func:`contact_states`).
    cutoff : float or None, optional
        The points' low-pass cutoff, with which the CoP is filtered for its velocity
        (:attr:`contact_velocity`); None for none. Units: Hz.
    weighing : Weighing, optional
        Where the body mass was estimated (none given): its value, uncertainty and source.

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> leg = prepare_leg(load_trial(example_trial()), Options(body_mass=70.0))
    >>> leg.contact_position.shape[1:], bool(leg.active.all())
    ((1, 2), True)
    """

    trial: Trial
    body: Model
    kinematics: SegmentKinematics
    active: np.ndarray
    contact_position: np.ndarray
    contact_threshold: float
    notes: tuple[str, ...]
    state: np.ndarray
    cutoff: float | None = None
    weighing: Weighing | None = None

    @property
    def measured(self) -> np.ndarray:
        """Where the frame can be analysed: the foot swings, or a plate measures it alone."""
        return np.isin(self.state, ANALYSED_STATES)

    @property
    def contact_force(self) -> np.ndarray:
        """Measured force of the ground on the foot, zero without contact, (n_frames, 1, 2)."""
        if self.trial.grf is None:
            return np.zeros_like(self.contact_position)
        return np.where(self.active[:, None], self.trial.grf, 0.0)[:, None, :]

    def held(self, contact: ContactModel) -> tuple[Model, np.ndarray, np.ndarray]:
        """Model, held point (n_frames, 1, 2) and where it is held (n_frames, 1) under a model.

        Parameters
        ----------
        contact : ContactModel
            The contact model.

        Returns
        -------
        body : Model
            Welded contacts for a weld.
        position : ndarray, shape (n_frames, 1, 2)
            Units: m.
        active : ndarray of bool, shape (n_frames, 1)
        """
        foot = self.body.segment_index[self.body.contacts[0].segment]
        k = self.kinematics
        position = contact.position(self.contact_position[:, 0], k.com[:, foot], k.points)
        return contact.body(self.body), position[:, None], contact.active(self.active)[:, None]

    @cached_property
    def contact_velocity(self) -> np.ndarray:
        """The CoP's velocity in each stance, zero elsewhere, (n_frames, 1, 2); m/s.

        Filtered with the points' cutoff and differentiated stance by stance
        (:func:`~inducedgait.core.kinematics.run_velocity`); computed when a contact model
        needs it (``rolling``), as it is a large part of an analysis of many stances.
        """
        return run_velocity(self.contact_position, self.trial.time, self.active, self.cutoff)

    def held_acceleration(self, contact: ContactModel) -> np.ndarray:
        """The held point's acceleration from the motion under a contact model (rolling).

        Parameters
        ----------
        contact : ContactModel
            The contact model.

        Returns
        -------
        ndarray, shape (n_frames, 1, 2)
            :meth:`~inducedgait.core.contacts.ContactModel.acceleration` at the CoP with the
            foot's kinematics; zero for every model but ``rolling``. Units: m/s².
        """
        foot = self.body.segment_index[self.body.contacts[0].segment]
        k = self.kinematics
        acceleration = contact.acceleration(
            self.contact_position[:, 0],
            self.contact_velocity[:, 0],
            k.com[:, foot],
            k.com_velocity[:, foot],
            k.omega[:, foot],
        )
        return acceleration[:, None]

    @cached_property
    def inverse(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint moments, joint forces and the HAT's residual from the measured GRF.

        Computed once per leg (the joint moments and a half-cycle estimate both use them);
        the arrays are shared, not copies.
        """
        k = self.kinematics
        return inverse_dynamics(
            self.body,
            k.com,
            k.com_acceleration,
            k.alpha,
            k.joint_position,
            self.contact_force,
            self.contact_position,
        )

    def joint_moments(self) -> tuple[np.ndarray | None, list[str]]:
        """The trial's moment columns, else inverse dynamics from its force plate, else none."""
        if self.trial.moments is not None:
            moments = [self.trial.moments[joint.name] for joint in self.body.joints]
            return np.stack(moments, axis=1), []
        if self.trial.grf is not None:
            moments, _, _ = self.inverse
            return moments, [
                "joint moments from inverse dynamics with the measured ground reaction"
            ]
        return None, [
            "no joint moments (no m_ankle, m_knee, m_hip columns and no force plate): only "
            "gravity and velocity are sources"
        ]

    def heel_strikes(self) -> np.ndarray:
        """Heel strikes: the file's foot strikes, else the force's crossings or contact's edges.

        The file's events (C3D ``EVENT``) within the analysed frames take precedence; without
        them the one rule of :func:`~inducedgait.core.events.heel_strikes`. Units: s.
        """
        events = self.trial.events
        if events is not None and events.get("foot_strike") is not None:
            time = self.trial.time
            strikes = np.asarray(events["foot_strike"], dtype=np.float64)
            return strikes[(strikes >= time[0]) & (strikes <= time[-1])]
        from_force = self.trial.contact is None and self.trial.grf is not None
        force = self.trial.grf[:, 1] if from_force else None
        return heel_strikes(
            self.trial.time, self.active, vertical_force=force, threshold=self.contact_threshold
        )

    def belt_speed(self, given: float | None) -> tuple[float, list[str]]:
        """The belt speed to add to every velocity for power, and what to say about it.

        Parameters
        ----------
        given : float or None
            The user's belt speed; None detects a treadmill from the stance foot's motion.
            Units: m/s.

        Returns
        -------
        speed : float
            Units: m/s.
        notes : list of str
        """
        if given is not None:
            if given == 0:
                return 0.0, []
            return float(given), [
                f"powers in the frame of a belt moving backwards at {given:g} m/s (given)"
            ]
        if self.active.sum() < 4:
            return 0.0, []
        k = self.kinematics
        foot = self.body.segment_index[self.body.contacts[0].segment]
        lever = self.contact_position[:, 0] - k.com[:, foot]
        # Velocity of the foot's material point under the CoP: zero over ground, -belt on a belt.
        speed = (k.com_velocity[:, foot, 0] - k.omega[:, foot] * lever[:, 1])[self.active]
        median = float(np.median(speed))
        spread = float(np.subtract(*np.percentile(speed, [75, 25])))
        if median < -TREADMILL_SPEED and spread < TREADMILL_SPREAD:
            return -median, [
                f"treadmill detected: the stance foot moves backwards at {-median:.3f} m/s; powers "
                "are in the belt's frame (give --belt-speed 0 for the lab frame)"
            ]
        return 0.0, []


def prepare_leg(trial: Trial, options: Options, model: Any = None) -> Leg:
    """A trial's leg made ready for the core: interval, model, cutoff, contact, kinematics.

    Parameters
    ----------
    trial : Trial
        As read (:func:`load_trial`).
    options : Options
        Its ``start``, ``end``, ``body_mass`` (else the trial's, from its file), ``cutoff``,
        ``contact_threshold`` and ``filter_forces`` are used.
    model : str, path or Model, optional
        The body model; default ``options.model``.

    Returns
    -------
    Leg
        Its frames, model, contact and kinematics.

    Raises
    ------
    InputError
        If the interval holds too few frames, there is no body model (no model file, no
        ``body_mass`` option and none in the file), the cutoff is too high for the sampling
        rate, or a contact frame has no centre of pressure.

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> prepare_leg(load_trial(example_trial()), Options(body_mass=70.0)).trial.n_frames
    401
    """
    start, end, interval_note = options.start, options.end, ""
    if start is None and end is None and options.interval == "stances":
        start, end, interval_note = _around_stances(trial, options)
    trial = _interval(trial, start, end)
    if interval_note:
        trial = replace(trial, notes=(*trial.notes[:-1], interval_note))
    # Plausibility and hostile input (analysis/checks.py): the trial, its model, its contact;
    # every stage's findings gathered, refused at once (with a missing body model) below.
    lenient = replace(options, allow_implausible=True)
    span = (float(trial.time[0]), float(trial.time[-1]))
    trial, check_notes = checks.check_trial(trial, lenient)
    model = options.model if model is None else model
    body_mass, mass_notes, weighing = _body_mass(trial, model, options)
    if model is None and body_mass is None:
        said = " ".join(note for note in mass_notes if "static trial" in note)
        missing = (
            "no body model: the file has no body mass, and its plates cannot weigh the subject "
            "(no window of 0.2 s with all of the body's ground contact on force plates, or no "
            "plates or other foot's markers): give a model file (--model), a body mass "
            "(--body-mass) or a static trial on plates (--static)" + (f"; {said}" if said else "")
        )
        checks.refuse_findings(check_notes, options, trial.source, span=span, missing=missing)
    body = resolve_model(model, trial, body_mass=body_mass)
    # The checks judge the body mass used (the option's, else the file's).
    checked = lenient if body_mass == options.body_mass else replace(lenient, body_mass=body_mass)
    source = str(model) if isinstance(model, str | os.PathLike) else None
    model_notes = checks.check_model(body, trial, checked, source=source)
    if source is not None:  # a model file's findings are the file's: refused naming it
        model_notes = checks.refuse_findings(model_notes, options, source)
    check_notes += model_notes
    try:
        _check_cutoff(trial, options.cutoff)
    except InputError as error:  # with the findings that may explain it (time in ms)
        checks.refuse_findings(check_notes, options, trial.source, span=span, missing=error.message)
    active, notes = _contact(trial, options.contact_threshold)
    check_notes += checks.check_contact(trial, active, checked)
    if options.filter_forces:
        trial = _filter_forces(trial, active, options.cutoff)
    notes = [*mass_notes, *notes, *check_notes]
    kinematics = segment_kinematics(
        body, trial.time, trial.points, options.cutoff, rigid=options.kinematics == "rigid"
    )
    # On the ground by the points as filtered (the rigid fit's feet are nearly those).
    points = kinematics.points if kinematics.filtered is None else kinematics.filtered
    foot = points["mtp"], points["ankle"]
    # The file's events are input like any other: checked against the plates and the
    # kinematics, and used only where they agree (core/events.py).
    loaded = (
        active
        if trial.contact_state is None
        else active | np.isin(trial.contact_state, tuple(STATE_REASONS))
    )
    events, event_notes = check_events(
        trial.time, trial.events, loaded, foot_on_ground(trial.time, *foot)
    )
    notes += event_notes
    if events is not trial.events:
        trial = replace(trial, events=events)
    grounded = foot_on_ground(trial.time, *foot, events=events)
    state = contact_states(active, grounded, trial.contact_state, time=trial.time)
    # Judged over the cycles whose every frame is analysed (a hole in a stance is none).
    notes += checks.check_body_weight(trial, active, body, checked, state=state)
    notes = checks.refuse_findings(notes, options, trial.source, span=span)
    said = describe_states(trial.time, state, trial.side or "analysed", trial.first_frame)
    if said:
        notes.append(said)
    if events is not None:
        notes.append(
            "heel strikes from the file's gait events (its foot strikes), not from the force; "
            "ground contact off the plates from its foot strikes and foot offs and the kinematics"
            if len(events.get("foot_off", ()))
            else "heel strikes from the file's gait events (its foot strikes), not from the force"
        )
    # Where the foot is free its contact point is unused; any finite point will do.
    fallback = kinematics.points["ankle"]
    cop = fallback if trial.cop is None else np.nan_to_num(trial.cop)
    contact_position = np.where(active[:, None], cop, fallback)[:, None, :]
    return Leg(
        trial,
        body,
        kinematics,
        active,
        contact_position,
        options.contact_threshold,
        (*trial.notes, *notes),
        state,
        options.cutoff,
        weighing,
    )


def _body_mass(
    trial: Trial, model: Any, options: Options
) -> tuple[float | None, list[str], Weighing | None]:
    """The body mass for Winter's table, what to say, and the weighing it came from, if any.

    The option's, else the file's, else the static trial's plates (``--static``), else the
    walking trial's own (analysis/body_mass.py); a given mass is checked against the plates.
    """
    static_note = is_static(trial)
    notes = [static_note] if static_note else []
    if model is not None:
        return None, notes, None
    given = options.body_mass
    walking = weigh_walking(
        trial, contact_threshold=options.contact_threshold, cutoff=options.cutoff
    )
    static = None
    if options.static is not None:
        # The whole static trial: the walk's --start/--end (or its framing) are not its own.
        static_trial = load_trial(options.static, replace(options, start=None, end=None))
        static = weigh_static(static_trial, cutoff=options.cutoff)
        if static is None:
            raise InputError(
                "the static trial cannot weigh the subject: it has no force plates, or no "
                "frame where the body stands still on them",
                file=str(options.static),
            )
    if given is None and trial.body_mass is not None:
        given, origin = trial.body_mass, "the file's"
        notes.append(f"Winter's table scaled to the file's body mass, {given:.4g} kg")
    elif given is not None:
        origin = "the given"
        if trial.body_mass is not None and abs(given - trial.body_mass) > 1e-9 * given:
            notes.append(f"body mass {given:.4g} kg given; the file says {trial.body_mass:.4g} kg")
    if given is None:
        weighing = static or walking
        if weighing is None:
            return None, notes, None
        how = "the static trial" if weighing is static else "the trial's own plates"
        notes.append(
            f"body mass not given (no --model, --body-mass, nor one in the file): estimated "
            f"from {how}, {weighing.text}; Winter's table scaled to {weighing.mass:.4g} kg "
            "(give --body-mass to use another)"
        )
        return weighing.mass, notes, weighing
    for weighing in (static, walking):
        if weighing is not None and abs(given / weighing.mass - 1.0) > DISAGREEMENT:
            notes.append(
                f"warning: {origin} body mass, {given:.4g} kg, is {given / weighing.mass - 1:+.0%} "
                f"off what the plates weigh, {weighing.text}: the wrong subject's mass, or a "
                "plate that misses part of the load?"
            )
    return given, notes, None


def foot_on_ground(
    time: np.ndarray,
    mtp: np.ndarray,
    ankle: np.ndarray,
    *,
    events: dict[str, np.ndarray] | None = None,
    height: float = GROUND_HEIGHT,
    speed: float = GROUND_SPEED,
) -> np.ndarray:
    """Where a foot is on the ground by its kinematics (slow and low) or the file's events.

    Parameters
    ----------
    time : ndarray, shape (n_frames,)
        Frame times, strictly increasing. Units: s.
    mtp, ankle : ndarray, shape (n_frames, 2)
        The foot's points, x forward, y up (filtered: speeds are differentiated from them).
        Units: m.
    events : dict of str to ndarray, optional
        The file's ``foot_strike`` and ``foot_off`` times of this foot, checked
        (:func:`~inducedgait.core.events.check_events`); the foot is on the ground in their
        stances (:func:`~inducedgait.core.events.event_stances`). Units: s.
    height : float, default GROUND_HEIGHT
        A point is low within this of its lowest height in the trial. Units: m.
    speed : float, default GROUND_SPEED
        … and slow below this. Units: m/s.

    Returns
    -------
    ndarray of bool, shape (n_frames,)
        True where the ankle or the mtp point is low and slow, or the events say so.

    Notes
    -----
    In the lab's frame: on a treadmill the stance foot moves with the belt and is not found
    (its plates measure it anyway).

    Examples
    --------
    A foot resting 0.2 s, then swinging forward at 1.5 m/s:

    >>> time = np.arange(40) / 100.0
    >>> x = np.where(time < 0.2, 0.0, 1.5 * (time - 0.2))
    >>> ankle = np.column_stack([x, np.full(40, 0.08)])
    >>> ground = foot_on_ground(time, ankle + [0.15, -0.05], ankle)
    >>> int(ground.sum()), bool(ground[:19].all())
    (20, True)
    """
    time = np.asarray(time, dtype=np.float64)
    grounded = np.zeros(time.shape, dtype=bool)
    if time.size >= 2:
        # Both points in one np.gradient (the same weights for every column).
        both = np.concatenate([np.asarray(mtp, np.float64), np.asarray(ankle, np.float64)], axis=1)
        velocity = np.gradient(both, time, axis=0)
        for x, y in ((0, 1), (2, 3)):
            # The speed (np.hypot, the costly part) only where the point is low.
            low = np.flatnonzero(both[:, y] <= both[:, y].min() + height)
            grounded[low] |= np.hypot(velocity[low, x], velocity[low, y]) < speed
    for down, up in event_stances(time, events):
        grounded |= (time >= down) & (time <= up)
    return grounded


def contact_states(
    active: np.ndarray,
    grounded: np.ndarray,
    reader: np.ndarray | None = None,
    *,
    time: np.ndarray | None = None,
    edge: float = STANCE_EDGE,
) -> np.ndarray:
    """The contact state per frame (module docstring): stance, swing, unmeasured or shared.

    Parameters
    ----------
    active : ndarray of bool, shape (n_frames,)
        Ground contact measured by a plate (or a ``contact`` column).
    grounded : ndarray of bool, shape (n_frames,)
        Where the foot is on the ground by its kinematics or the file's events
        (:func:`foot_on_ground`).
    reader : ndarray of str, shape (n_frames,), optional
        The reader's states (``Trial.contact_state``): its ``shared`` and ``unmeasured``
        frames are kept.
    time : ndarray, shape (n_frames,), optional
        Frame times. Where given, only the frames of a grounded run within ``edge`` of the
        stance it touches are that stance's edge (swing); the rest of the run is unmeasured.
        Units: s.
    edge : float, default STANCE_EDGE
        Units: s.

    Returns
    -------
    ndarray of str, shape (n_frames,)
        One of :data:`~inducedgait.core.contacts.CONTACT_STATES` per frame.

    Examples
    --------
    A stance with an edge frame on the ground below the threshold, and the foot standing
    beside the plates later:

    >>> active = np.array([0, 1, 1, 0, 0, 0, 0, 0], dtype=bool)
    >>> grounded = np.array([1, 1, 1, 1, 0, 1, 1, 0], dtype=bool)
    >>> contact_states(active, grounded).tolist()
    ['swing', 'stance', 'stance', 'swing', 'swing', 'unmeasured', 'unmeasured', 'swing']
    """
    active = np.asarray(active, dtype=bool)
    # Worked out on masks, named at the end (comparing strings costs 100 us a pass).
    swing = ~active
    if reader is not None:
        kept = np.isin(reader, tuple(STATE_REASONS)) & ~active
        swing &= ~kept
    unmeasured = np.zeros(active.shape, dtype=bool)
    n_frames = active.size
    for first, last in find_runs(np.asarray(grounded, dtype=bool) & swing):
        after = first > 0 and active[first - 1]
        before = last < n_frames - 1 and active[last + 1]
        if not (after or before):
            unmeasured[first : last + 1] = True
        elif time is not None:
            run = time[first : last + 1]
            near = np.zeros(run.shape, dtype=bool)
            if after:
                near |= run - time[first - 1] <= edge + 1e-9
            if before:
                near |= time[last + 1] - run <= edge + 1e-9
            unmeasured[first : last + 1] = ~near
    code = np.where(active, CONTACT_STATES.index("stance"), CONTACT_STATES.index("swing"))
    code[unmeasured] = CONTACT_STATES.index("unmeasured")
    state = np.array(CONTACT_STATES, dtype=STATE_DTYPE)[code]
    if reader is not None:
        state[kept] = np.asarray(reader)[kept]
    return state


def describe_states(time: np.ndarray, state: np.ndarray, foot: str, first_frame: int = 0) -> str:
    """The note on the frames that are not analysed, by state: how many, where and why.

    Parameters
    ----------
    time : ndarray, shape (n_frames,)
        Units: s.
    state : ndarray of str, shape (n_frames,)
        The contact states (:func:`contact_states`).
    foot : str
        Whose, for the note (``"right"``, ``"left"``, ``"other leg's"``).
    first_frame : int, default 0
        The file's number of frame 0 (:attr:`~inducedgait.io.trial.Trial.first_frame`).

    Returns
    -------
    str
        Empty where every frame is analysed.

    Examples
    --------
    >>> state = np.array(["unmeasured", "unmeasured", "swing", "stance"])
    >>> describe_states(np.arange(4) / 100.0, state, "right")[:68]
    'not analysed (NaN in every output): 2 frames where the right foot is'
    """
    parts = []
    for name, reason in STATE_REASONS.items():
        flags = np.asarray(state) == name
        if flags.any():
            runs = find_runs(flags)
            spans = ", ".join(f"{time[a]:.6g}–{time[b]:.6g} s" for a, b in runs[:4])
            more = f", … ({len(runs) - 4} more)" if len(runs) > 4 else ""
            parts.append(
                f"{int(flags.sum())} frames where the {foot} foot is {name} ({reason}: "
                f"frames {frame_ranges(runs, offset=first_frame)}; {spans}{more})"
            )
    if not parts:
        return ""
    return "not analysed (NaN in every output): " + "; ".join(parts)
