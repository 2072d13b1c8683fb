"""The in-memory trial: what every reader returns, in SI units (DESIGN §2)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..core.model import ONE_LEG_POINTS

__all__ = ["POINTS", "Trial"]

#: The points of the trial table, distal to proximal (DESIGN §2).
POINTS = ("mtp", "ankle", "knee", "hip", "shoulder")


@dataclass(frozen=True)
class Trial:
    """One measured leg of one walking trial, in the sagittal frame and SI units.

    Parameters
    ----------
    time : ndarray, shape (n_frames,)
        Strictly increasing. Units: s.
    points : dict of str to ndarray
        Point name (``mtp, ankle, knee, hip, shoulder``) -> positions, shape (n_frames, 2),
        x forward, y up, finite. Units: m.
    grf : ndarray, shape (n_frames, 2), optional
        Ground reaction force on this foot (x, y), finite. Units: N.
    cop : ndarray, shape (n_frames, 2), optional
        Centre of pressure; NaN where the foot has no contact. Units: m.
    contact : ndarray of bool, shape (n_frames,), optional
        The ``contact`` column, where the table has one.
    moments : dict of str to ndarray, optional
        Joint name (``ankle, knee, hip``) -> joint moment of the proximal on the distal
        segment, shape (n_frames,). Units: N m, + counter-clockwise.
    source : str
        Where the trial came from (file name, or ``"<DataFrame>"``), for messages.
    notes : tuple of str
        What the reader did that the user must know (units converted, gaps filled, …).
    extra : dict of str to ndarray
        Numeric columns outside the trial table, shape (n_frames,) each, e.g. muscle forces
        (N); not checked until used.
    side : {"right", "left"} or None
        The leg, where the reader knows it (a C3D or TRC file); None for a trial table.
    contact_state : ndarray of str, shape (n_frames,), optional
        What the reader knows of this foot's contact per frame, one of
        :data:`~inducedgait.core.contacts.CONTACT_STATES`: ``stance`` where a plate measures
        this foot alone, ``shared`` where both feet are on one plate, ``unmeasured`` where a
        plate is loaded by this foot but cannot measure it (partly off the plate), ``swing``
        elsewhere (the kinematics may still find the foot on the ground there).
    body_mass : float, optional
        The subject's mass from the file (C3D ``PROCESSING:Bodymass``). Units: kg.
    height : float, optional
        The subject's height from the file (C3D ``PROCESSING:Height``). Units: m.
    events : dict of str to ndarray, optional
        The file's gait events of this foot, ``foot_strike`` and ``foot_off`` -> times,
        increasing. Units: s, on the trial's clock.
    lab_moments : dict of str to ndarray, optional
        The lab's own sagittal joint moments (``ankle, knee, hip`` -> shape (n_frames,), NaN
        where the file has none), converted to DESIGN §1: the moment of the proximal on the
        distal segment. Units: N m, + counter-clockwise.
    ground_force : ndarray, shape (n_frames,), optional
        The vertical force of every usable force plate on the body, summed (both feet, on a
        plate of their own or one shared), 0 where none is loaded: what the plates weigh.
        Units: N, + up.
    other_foot : dict of str to ndarray, optional
        The other foot's ``ankle`` and ``mtp`` points in this leg's sagittal frame, shape
        (n_frames, 2), NaN where unknown: where it is on the ground. Units: m.
    lengths_3d : dict of str to ndarray, optional
        Each one-leg segment's length in the lab's 3-D space per frame (``foot``, ``shank``,
        ``thigh``, ``hat`` -> shape (n_frames,)), where the reader had 3-D points: what tells a
        segment that turns out of the sagittal plane (its projection shortens) from a marker
        error (its 3-D length changes too). Units: m.
    first_frame : int
        The file's number of the first frame here, for messages: a C3D's frame number as its
        header and the capture software count them, a TRC's ``Frame#``, a table's data row
        (from 0); frame ``first_frame + i`` is ``time[i]``.

    Examples
    --------
    >>> t = np.linspace(0.0, 0.1, 5)
    >>> trial = Trial(t, {name: np.zeros((5, 2)) for name in POINTS})
    >>> trial.n_frames
    5
    """

    time: np.ndarray
    points: dict[str, np.ndarray]
    grf: np.ndarray | None = None
    cop: np.ndarray | None = None
    contact: np.ndarray | None = None
    moments: dict[str, np.ndarray] | None = None
    source: str = "<trial>"
    notes: tuple[str, ...] = field(default_factory=tuple)
    extra: dict[str, np.ndarray] = field(default_factory=dict)
    side: str | None = None
    contact_state: np.ndarray | None = None
    body_mass: float | None = None
    height: float | None = None
    events: dict[str, np.ndarray] | None = None
    lab_moments: dict[str, np.ndarray] | None = None
    ground_force: np.ndarray | None = None
    other_foot: dict[str, np.ndarray] | None = None
    lengths_3d: dict[str, np.ndarray] | None = None
    first_frame: int = 0

    @property
    def n_frames(self) -> int:
        """Number of frames.

        Examples
        --------
        >>> Trial(np.arange(4.0), {}).n_frames
        4
        """
        return int(self.time.shape[0])

    @cached_property
    def frame_step(self) -> float:
        """The median time between two frames, computed once per trial (the checks of the
        sampling rate and of the cutoff ask for it). Units: s.

        Examples
        --------
        >>> points = {name: np.zeros((3, 2)) for name in POINTS}
        >>> Trial(np.array([0.0, 0.01, 0.02]), points).frame_step
        0.01
        """
        return float(np.median(np.diff(self.time)))

    @cached_property
    def segment_lengths(self) -> dict[str, np.ndarray]:
        """Each one-leg segment's length per frame, where the trial has its two points.

        Computed once per trial (the checks and Winter's scaling ask for it, and np.hypot is
        costly); a Trial's arrays are not changed in place. Units: m.

        Examples
        --------
        >>> points = {name: np.zeros((2, 2)) for name in POINTS}
        >>> points["knee"] = np.array([[0.3, 0.4], [0.0, 0.5]])
        >>> Trial(np.arange(2.0), points).segment_lengths["shank"]
        array([0.5, 0.5])
        """
        lengths = {}
        for name, (proximal, distal) in ONE_LEG_POINTS.items():
            if proximal in self.points and distal in self.points:
                axis = self.points[distal] - self.points[proximal]
                lengths[name] = np.hypot(axis[:, 0], axis[:, 1])
        return lengths
