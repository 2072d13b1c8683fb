"""The in-memory trial: what every reader returns, in SI units (DESIGN §2)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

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

    @property
    def n_frames(self) -> int:
        """Number of frames.

        Examples
        --------
        >>> Trial(np.arange(4.0), {}).n_frames
        4
        """
        return int(self.time.shape[0])
