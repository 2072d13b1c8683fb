"""Is the trial a person walking, and the model a person? Checked before the analysis.

Every reader's trial and every model pass here, from :func:`~inducedgait.analysis.legs.prepare_leg`
(the trial after the analysed interval is cut, the model once it is known, the contact once it is
found) and from :func:`~inducedgait.analyze` (the other leg against this one). Two kinds:

**Impossible** input is always refused (:class:`~inducedgait.errors.InputError`, naming column,
frames and what to change): numbers no lab records and no body makes, and geometry the equations
cannot take.

=========================================  ===================================================
check                                      refused when
=========================================  ===================================================
bounds                                     a point beyond ±50 m, a force beyond ±20 kN, a joint
                                           moment beyond ±5 kN m
jumps                                      a point moves faster than 30 m/s between two frames
                                           (isolated spikes aside, below)
degenerate geometry                        a segment shorter than 1 cm (or a tenth of its
                                           median) in a frame: its two points coincide
the other leg                              its frames differ from this leg's in rate or span
body mass                                  outside 5–400 kg (option, model file, or the sum
                                           of the model's segments)
=========================================  ===================================================

**Implausible** input is refused too, all findings of a stage in one message, unless
``allow_implausible`` is given: then each becomes a note ``warning: …`` that travels with the
result to every output (the command's notes, ``summary.csv``, the report):

=========================================  ===================================================
check                                      implausible when
=========================================  ===================================================
sampling interval                          a rate outside 20 Hz – 10 kHz (time in ms, in frames),
                                           a cutoff below 1 Hz
direction                                  y down (hip below knee below ankle), or the foot
                                           pointing along −x (walking towards −x)
units per point                            a point's median height outside −0.3 … 2.5 m (one
                                           marker in mm or cm)
segment lengths                            a median outside the human range of the segment, or
                                           a spread over 30 % of it (a point's x and y swapped)
vertical force                             ``grf_y`` below −50 N (the force on the plate)
centre of pressure                         more than 0.15 m from the foot (ankle to mtp) in over
                                           10 % of the loaded frames (CoP in mm), or its height
                                           varying by over 3 cm (cop_x and cop_y swapped)
contact                                    forces present (not zero in 5 % of the frames) but
                                           no frame in contact (GRF in kN or body weights)
body weight                                one foot's mean vertical force over a gait cycle off
                                           half the body weight by more than 25 % (a foot on the
                                           ground throughout: off 0.75–2.5 × half of it, or
                                           without another leg off the weight of the modelled
                                           leg and HAT by more than 25 %)
model                                      a segment's mass off its human share of the body
                                           mass, a radius of gyration off 0.15–0.9 × the
                                           segment's length, gravity off 9.7–9.9 m/s²
=========================================  ===================================================

**Isolated spikes** (one to three frames that leave a point by over 5 cm or a force by over
500 N and come back) are no refusal: they are reported with a warning, and replaced by straight
lines between their neighbours only with ``repair_spikes``.

**Unfiltered points**: with no low-pass asked (``cutoff=None``, ``--cutoff none``) the points'
accelerations are compared above and below 10 Hz, where a person's hardly reach; where the part
above is over 1.5 × the part below (RMS over the trial), the markers' noise differentiated twice
swamps every acceleration and power, and a warning says so (the lab may have filtered them: it is
no refusal).

The limits were set on ../shared/data (the OpenSim walk's joint centres and markers, the
Plug-in Gait C3D, both legs) and the package's synthetic trials, each with at least twice their
largest value as margin: a point leaves its 7-frame running median by at most 1.5 cm there (a
spike needs 5 cm), a force by 126 N (500 N), a point moves at most 4.6 m/s (30 m/s), the CoP
lies at most 6.5 cm beyond the ankle–mtp span (0.15 m), and one foot's mean vertical force over
a cycle is 0.499–0.506 of the body weight (0.375–0.625 passes).
"""

from __future__ import annotations

import functools
import itertools
import math
from dataclasses import replace

import numpy as np

from ..core.contacts import ANALYSED_STATES
from ..core.events import heel_strikes
from ..core.kinematics import first_and_second_derivative, lowpass
from ..core.model import ONE_LEG_POINTS, Model
from ..core.options import BODY_MASS_RANGE, DEFAULTS, Options, flag
from ..errors import InputError
from ..io.gaps import held_in
from ..io.trial import Trial

__all__ = [
    "check_body_weight",
    "check_contact",
    "check_model",
    "check_other_leg",
    "check_trial",
    "frame_list",
    "refuse_findings",
]

#: Largest coordinate of a point or CoP in any lab. Units: m.
MAX_POSITION = 50.0
#: Largest force on one foot. Units: N.
MAX_FORCE = 20_000.0
#: Largest joint moment. Units: N m.
MAX_MOMENT = 5_000.0
#: Fastest a point of the body moves between two frames. Units: m/s.
MAX_SPEED = 30.0
#: Shortest segment in any frame: this, or this fraction of its median length. Units: m, 1.
MIN_LENGTH = 0.01
MIN_LENGTH_FRACTION = 0.1
#: Plausible sampling rates. Units: Hz.
RATE_RANGE = (20.0, 10_000.0)
#: A low-pass cutoff below this removes the gait itself. Units: Hz.
MIN_CUTOFF = 1.0
#: Plausible median height of every point (ground at y = 0). Units: m.
HEIGHT_RANGE = (-0.3, 2.5)
#: Median segment lengths of people, from a small child to a tall adult. Units: m.
LENGTH_RANGES = {
    "foot": (0.07, 0.35),
    "shank": (0.2, 0.65),
    "thigh": (0.2, 0.7),
    "hat": (0.25, 1.0),
}
#: A segment's length from its two measured points varies over the trial (5th to 95th percentile)
#: by at most this fraction of its median (skin markers: 17 % for the foot).
LENGTH_SPREAD = 0.3
#: Segment masses as fractions of the body mass (Winter 2009: 1.45, 4.65, 10.0, 67.8 %).
MASS_FRACTIONS = {
    "foot": (0.005, 0.04, 0.0145),
    "shank": (0.02, 0.10, 0.0465),
    "thigh": (0.05, 0.20, 0.100),
    "hat": (0.40, 0.80, 0.678),
}
#: Radius of gyration about the CoM as a fraction of the segment's length.
GYRATION_RANGE = (0.15, 0.9)
#: Earth's gravity, equator to pole (and altitude). Units: m/s².
GRAVITY_RANGE = (9.7, 9.9)
#: Standard gravity, for the body weight. Units: m/s².
STANDARD_GRAVITY = 9.80665
#: Below this, grf_y is the force on the plate (negated). Units: N.
MIN_VERTICAL_FORCE = -50.0
#: The CoP may lie this far beyond the foot's ankle–mtp span … Units: m.
COP_REACH = 0.15
#: … in at most this fraction of the frames loaded by more than COP_LOAD.
COP_OUTSIDE_FRACTION = 0.1
#: Units: N.
COP_LOAD = 100.0
#: The CoP lies on a plate's surface: its height varies by at most this. Units: m.
COP_HEIGHT_SPREAD = 0.03
#: Forces are present when grf_y is not zero in this fraction of the frames (in kN or body
#: weights a stance's force is about 1).
FORCE_PRESENT = 0.05
#: One foot carries half the body weight over a gait cycle, within this fraction.
BODY_WEIGHT_TOLERANCE = 0.25
#: Isolated spikes: at most this many frames, leaving the running median (of 2 × 3 + 1 = 7
#: frames: a fixed network, _median_of_7) by more than …
SPIKE_FRAMES = 3
#: … this for a point (m) and this for a force (N).
SPIKE_POSITION = 0.05
SPIKE_FORCE = 500.0

#: Unfiltered points: a person's points hardly accelerate above this frequency (Hz) …
NOISE_FREQUENCY = 10.0
#: … and the RMS of their accelerations above it may be this many times that below (the demo
#: walk 0.27, the OpenSim walk's joint centres from its inverse kinematics 0.75, its markers
#: 2.6, the Plug-in Gait C3D's points 4.0).
NOISE_RATIO = 1.5

_SEGMENT_NAMES = {name: f"{name} ({a} → {b})" for name, (a, b) in ONE_LEG_POINTS.items()}


def frame_list(frames: np.ndarray, *, limit: int = 4, offset: int = 0) -> str:
    """Name frames for a message: runs as ranges, the first few, and how many in all.

    Parameters
    ----------
    frames : ndarray of bool or int
        A mask over the frames, or frame indices (0-based; ``offset`` numbers them).
    limit : int, default 4
        How many runs to show.
    offset : int, default 0
        The file's number of frame 0 (:attr:`~inducedgait.io.trial.Trial.first_frame`).

    Returns
    -------
    str
        E.g. ``"frames 3–7, 12"`` or ``"frame 4"``, numbered as the file numbers them.

    Examples
    --------
    >>> frame_list(np.array([3, 4, 5, 6, 7, 12]))
    'frames 3–7, 12'
    >>> frame_list(np.arange(0, 40, 2), limit=2)
    'frames 0, 2, … (20 frames)'
    """
    frames = np.asarray(frames)
    indices = np.flatnonzero(frames) if frames.dtype == bool else np.unique(frames.astype(int))
    if indices.size == 0:
        return "no frame"
    breaks = np.flatnonzero(np.diff(indices) > 1)
    starts = np.r_[indices[0], indices[breaks + 1]]
    ends = np.r_[indices[breaks], indices[-1]]
    starts, ends = starts + offset, ends + offset
    runs = [f"{a}" if a == b else f"{a}–{b}" for a, b in zip(starts, ends, strict=True)]
    shown = ", ".join(runs[:limit])
    if len(runs) > limit:
        shown += f", … ({indices.size} frames)"
    return f"frame {shown}" if indices.size == 1 else f"frames {shown}"


class _Findings:
    """Implausible findings of one stage: one refusal, or warnings with allow_implausible."""

    def __init__(self, options: Options, source: str) -> None:
        self.allow = options.allow_implausible
        self.source = source
        self.problems: list[str] = []

    def add(self, text: str) -> None:
        self.problems.append(text)

    def close(self) -> list[str]:
        if not self.problems:
            return []
        if self.allow:
            return [f"warning: {problem}{_ANYWAY}" for problem in self.problems]
        raise _refusal(self.problems, self.source)


#: How a finding analysed anyway (``allow_implausible``) ends its warning.
_ANYWAY = f" (analysed anyway: {flag('allow_implausible')})"


def _refusal(problems: list[str], source: str, *, span: str = "", missing: str = "") -> InputError:
    """One refusal of every finding, the span judged and what changes it."""
    listed = [*problems, *([missing] if missing else [])]
    text = (
        listed[0]
        if len(listed) == 1
        else f"{len(listed)} findings{span}: "
        + "; ".join(f"({i}) {p}" for i, p in enumerate(listed, start=1))
    )
    if len(listed) > 1 and not missing:
        text = text.replace(f"{len(listed)} findings", f"{len(listed)} implausible findings", 1)
    if problems:
        text += (
            f" (if the data are right, {flag('allow_implausible')} analyses them with a warning)"
        )
    return InputError(text, file=source)


def refuse_findings(
    notes: list[str],
    options: Options,
    source: str,
    *,
    span: tuple[float, float] | None = None,
    missing: str = "",
) -> list[str]:
    """All the implausible findings of every stage in one refusal (with a missing body model).

    Parameters
    ----------
    notes : list of str
        The stages' notes, their findings as warnings (the stages run with
        ``allow_implausible``).
    options : Options
        ``allow_implausible``: keep the warnings instead of refusing.
    source : str
        The trial, for the message.
    span : (float, float), optional
        The analysed interval the checks judged, for the message. Units: s.
    missing : str, optional
        What else stops the analysis (no body model); refused with the findings.

    Returns
    -------
    list of str
        ``notes``, where nothing is refused.

    Raises
    ------
    InputError
        Listing every finding (and ``missing``), numbered, the span judged, and the option
        that changes each: ``allow_implausible`` for the findings, the interval options.

    Examples
    --------
    >>> refuse_findings(["a note"], Options(), "walk.c3d")
    ['a note']
    >>> refuse_findings([f"warning: x is odd{_ANYWAY}"], Options(), "walk.c3d", span=(0, 1))
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: walk.c3d: x is odd (if the data are right, ...
    """
    problems = (
        []
        if options.allow_implausible
        else [
            note.removeprefix("warning: ").removesuffix(_ANYWAY)
            for note in notes
            if note.startswith("warning: ") and note.endswith(_ANYWAY)
        ]
    )
    if not problems and not missing:
        return notes
    where = (
        f" over the analysed frames {span[0]:.6g}–{span[1]:.6g} s (--start, --end or "
        "--interval all judge others)"
        if span is not None
        else ""
    )
    raise _refusal(problems, source, span=where, missing=missing)


def _unit_hint(typical: float, plausible: tuple[float, float], unit: str) -> str:
    """``"; in mm? …"`` where a typical value is too large but divided by 1000 (or 100) would
    be plausible, else ``""``."""
    if abs(typical) <= plausible[1]:
        return ""
    units = [
        f"{name} (divide by {factor:g})"
        for factor, name in ((100.0, "cm"), (1000.0, "mm"))
        if plausible[0] <= abs(typical) / factor <= plausible[1]
    ]
    return f"; in {' or '.join(units)}? (the trial table is in {unit})" if units else ""


def _median_within(values: np.ndarray, low: float, high: float) -> bool:
    """Whether ``low <= np.median(values) <= high``.

    The median of values that all lie within the range lies within it (one of them, or the
    mean of two, rounded), so the partition is needed only where some value lies outside (or
    is NaN).
    """
    if low <= values.min() and values.max() <= high:
        return True
    return low <= float(np.median(values)) <= high


def _median_below(values: np.ndarray, bound: float) -> bool:
    """Whether ``np.median(values) < bound``; the partition only where some value is below."""
    if values.min() >= bound:
        return False
    return float(np.median(values)) < bound


def _columns(trial: Trial) -> dict[str, tuple[np.ndarray, float, str]]:
    """Every checked column: values, bound and unit."""
    columns = {}
    for point, values in trial.points.items():
        for i, axis in enumerate("xy"):
            columns[f"{point}_{axis}"] = (values[:, i], MAX_POSITION, "m")
    for name, values, limit, unit in (
        ("grf", trial.grf, MAX_FORCE, "N"),
        ("cop", trial.cop, MAX_POSITION, "m"),
    ):
        if values is not None:
            for i, axis in enumerate("xy"):
                columns[f"{name}_{axis}"] = (values[:, i], limit, unit)
    for joint, values in (trial.moments or {}).items():
        columns[f"m_{joint}"] = (values, MAX_MOMENT, "N m")
    return columns


def _check_bounds(trial: Trial) -> None:
    """Refuse a value no lab records (beyond tens of metres, kN, kN m)."""
    for column, (values, limit, unit) in _columns(trial).items():
        beyond = np.abs(values) > limit  # NaN (an undefined CoP) compares False
        if not beyond.any():
            continue
        i_frame = trial.first_frame + int(np.argmax(beyond))
        extreme = float(np.nanmax(np.abs(values)))
        what = {
            "m": "no lab is that large",
            "N": "no body puts that on one foot",
            "N m": "no joint makes that",
        }[unit]
        hint = ""
        if unit == "m":
            typical = float(np.nanmedian(np.abs(values)))
            hint = _unit_hint(typical, (0.0, 3.0), "m")
        raise InputError(
            f"{extreme:.4g} {unit} in {frame_list(beyond, offset=trial.first_frame)}, "
            f"beyond ±{limit:g} {unit}: {what}; "
            f"correct or cut those frames (--start, --end){hint}",
            file=trial.source,
            column=column,
            frame=i_frame,
        )


def _check_rate(trial: Trial, findings: _Findings, cutoff: float | None) -> bool:
    """A plausible sampling rate (and cutoff); whether the rate is."""
    if cutoff is not None and cutoff < MIN_CUTOFF:
        findings.add(
            f"cutoff {cutoff:g} Hz: below {MIN_CUTOFF:g} Hz the filter removes the gait itself "
            f"(a stride lasts about a second; {DEFAULTS.cutoff:g} Hz is usual: {flag('cutoff')} "
            f"{DEFAULTS.cutoff:g})"
        )
    step = trial.frame_step
    rate = 1.0 / step
    if RATE_RANGE[0] <= rate <= RATE_RANGE[1]:
        return True
    hint = ""
    if RATE_RANGE[0] <= 1000.0 * rate <= RATE_RANGE[1]:
        hint = ": time in ms? (divide it by 1000)"
    elif step == 1.0:
        hint = ": time in frame numbers? (divide it by the frame rate)"
    findings.add(
        f"column time: frames are {step:.4g} s apart ({rate:.4g} Hz); a gait trial is sampled "
        f"at {RATE_RANGE[0]:g} Hz – {RATE_RANGE[1] / 1000:g} kHz{hint}"
    )
    return False


#: A median of seven values as a selection network (N. Devillard 1998, ``opt_med7``): each
#: step ``(i, j, keep)`` compares values i and j and leaves the smaller in i and the larger in j;
#: ``"min"`` or ``"max"`` keeps only the one a later step uses. The median ends in 3.
_MEDIAN_OF_7 = (
    (0, 5, "both"),
    (0, 3, "both"),
    (1, 6, "both"),
    (2, 4, "both"),
    (0, 1, "max"),
    (3, 5, "both"),
    (2, 6, "both"),
    (2, 3, "max"),
    (3, 6, "min"),
    (4, 5, "min"),
    (1, 4, "both"),
    (1, 3, "max"),
    (3, 4, "min"),
)


def _median_of_7(windows: np.ndarray) -> np.ndarray:
    """The median of each window of seven values (the last axis), by a selection network.

    A median is one of the window's values, and the comparisons (np.minimum, np.maximum,
    :data:`_MEDIAN_OF_7`) select the same one as a sort would: over the running windows of a
    signal with its edge values repeated, exactly ``scipy.ndimage.median_filter(values,
    size=(7, 1), mode="nearest")``. Without NaN (a comparison with NaN selects nothing).
    """
    # Own buffers, so that every step writes in place.
    shifted = [windows[..., i].copy() for i in range(7)]
    spare = np.empty_like(shifted[0])
    for i, j, keep in _MEDIAN_OF_7:
        if keep == "min":
            np.minimum(shifted[i], shifted[j], out=shifted[i])
        elif keep == "max":
            np.maximum(shifted[i], shifted[j], out=shifted[j])
        else:
            np.minimum(shifted[i], shifted[j], out=spare)
            np.maximum(shifted[i], shifted[j], out=shifted[j])
            shifted[i], spare = spare, shifted[i]
    return shifted[3]


def _spikes(values: np.ndarray, threshold: float) -> np.ndarray:
    """Frames of isolated spikes in a (n_frames, k) signal: where a coordinate leaves its
    running median of 2 SPIKE_FRAMES + 1 = 7 frames (the edge frames repeated) by more than the
    threshold, in runs of at most SPIKE_FRAMES."""
    from numpy.lib.stride_tricks import sliding_window_view

    n_frames = values.shape[0]
    reach = SPIKE_FRAMES
    if n_frames < 2 * reach + 1:
        return np.zeros(n_frames, dtype=bool)
    padded = np.concatenate([*[values[:1]] * reach, values, *[values[-1:]] * reach])
    if not np.isfinite(padded).all():  # a trial's points and forces are finite, as a rule
        np.nan_to_num(padded, copy=False)
    here = padded[reach:-reach]
    # A frame is that far off its median only where at least four of the six others in its
    # window are that far on one side (the median is the fourth value from either end, and
    # the rounded differences are ordered as the values): at least one of any three of them,
    # here the frame before, the one after and the second after. Only there is the median
    # computed.
    step = np.abs(np.diff(padded, axis=0)) > threshold  # step[k]: frames k and k + 1
    near = step[reach - 1 : n_frames + reach - 1] | step[reach : n_frames + reach]
    near |= np.abs(padded[reach + 2 : n_frames + reach + 2] - here) > threshold
    # Column by column: a reduction along the short axis is ten times slower.
    frames = np.flatnonzero(functools.reduce(np.logical_or, near.T))
    off = np.zeros(n_frames, dtype=bool)
    if frames.size == 0:
        return off
    windows = sliding_window_view(padded, 2 * reach + 1, axis=0)[frames]
    away = np.abs(here[frames] - _median_of_7(windows)) > threshold
    off[frames] = functools.reduce(np.logical_or, away.T)
    return _short_runs(off) if off.any() else off


def _short_runs(off: np.ndarray) -> np.ndarray:
    """The runs of at most SPIKE_FRAMES frames of a mask, inside the trial."""
    # Only short runs are spikes; a long run is a jump or another signal (checked elsewhere).
    n_frames = off.size
    padded = np.r_[False, off, False]
    edges = np.flatnonzero(np.diff(padded.astype(int)))
    spikes = np.zeros(n_frames, dtype=bool)
    for start, end in zip(edges[::2], edges[1::2], strict=True):
        if end - start <= SPIKE_FRAMES and start > 0 and end < n_frames:
            spikes[start:end] = True
    return spikes


def _bridged(values: np.ndarray, spikes: np.ndarray) -> np.ndarray:
    """The signal with its spike frames replaced by straight lines between their neighbours."""
    frames = np.arange(values.shape[0])
    good = ~spikes
    repaired = values.copy()
    for i in range(values.shape[1]):
        repaired[spikes, i] = np.interp(frames[spikes], frames[good], values[good, i])
    return repaired


def _handle_spikes(trial: Trial, repair: bool) -> tuple[Trial, dict[str, np.ndarray], list[str]]:
    """Find isolated spikes per point and force; warn, or repair where asked.

    Returns the trial (repaired or not), every point without its spikes (for the jump test),
    and the notes.
    """
    notes = []
    clean = {}
    points = dict(trial.points)
    for point, values in trial.points.items():
        spikes = _spikes(values, SPIKE_POSITION)
        clean[point] = _bridged(values, spikes) if spikes.any() else values
        if spikes.any():
            size = float(np.max(np.hypot(*(values - clean[point])[spikes].T)))
            notes.append(
                _spike_note(f"{point}_x, {point}_y", size, "m", spikes, repair, trial.first_frame)
            )
            if repair:
                points[point] = np.ascontiguousarray(clean[point])
    grf = trial.grf
    if grf is not None:
        spikes = _spikes(grf, SPIKE_FORCE)
        if spikes.any():
            bridged = _bridged(grf, spikes)
            size = float(np.max(np.abs(grf - bridged)[spikes]))
            notes.append(_spike_note("grf_x, grf_y", size, "N", spikes, repair, trial.first_frame))
            if repair:
                grf = np.ascontiguousarray(bridged)
    if repair and notes:
        trial = replace(trial, points=points, grf=grf)
    return trial, clean, notes


def _spike_note(
    columns: str, size: float, unit: str, spikes: np.ndarray, repair: bool, offset: int
) -> str:
    done = (
        "replaced by straight lines between their neighbours (--repair-spikes)"
        if repair
        else "left as they are (--repair-spikes replaces them by straight lines)"
    )
    return (
        f"warning: columns {columns}: isolated spike(s) of up to {size:.3g} {unit} in "
        f"{frame_list(spikes, offset=offset)}, {done}"
    )


def _marker_map(side: str | None) -> str:
    """``" (--marker-map names others)"`` for a lab file's leg, whose points come from its
    markers; nothing for a trial table."""
    return "" if side is None else f" ({flag('marker_map')} names others)"


def _check_jumps(trial: Trial, clean: dict[str, np.ndarray]) -> None:
    """Refuse a point that moves faster than any body part between two frames.

    A point whose median height is off (in cm or mm: every move 100 or 1000 times too fast) is
    left to the units check, whose message names the unit.
    """
    step = np.diff(trial.time)
    # |dx| + |dy| is at least the distance: a move below half the limit is not fast, whatever
    # the rounding, and needs no hypot (the costly part).
    reach = 0.5 * MAX_SPEED * step
    for point, values in clean.items():
        move = np.diff(values, axis=0)
        candidates = np.flatnonzero(np.abs(move[:, 0]) + np.abs(move[:, 1]) >= reach)
        if candidates.size == 0:
            continue
        fast = np.zeros(step.size, dtype=bool)
        fast[candidates] = np.hypot(*move[candidates].T) / step[candidates] > MAX_SPEED
        if fast.any() and _median_within(np.abs(values[:, 1]), *HEIGHT_RANGE):
            i = int(np.argmax(fast))
            distance = np.hypot(*move[i])
            raise InputError(
                f"the {point} moves {distance:.3g} m between frames {trial.first_frame + i} "
                f"and {trial.first_frame + i + 1} "
                f"({distance / step[i]:.3g} m/s; {int(fast.sum())} such jump(s)); no body "
                f"part moves faster than {MAX_SPEED:g} m/s: a marker swapped or relabelled, or "
                "a coordinate frame changed? correct it, or cut those frames (--start, --end)",
                file=trial.source,
                column=f"{point}_x",
                frame=trial.first_frame + i + 1,
            )


def _check_geometry(trial: Trial, lengths: dict[str, np.ndarray]) -> None:
    """Refuse a segment whose two points coincide (or nearly) in some frame."""
    for name, length in lengths.items():
        # The median is at most the longest frame: none is short where the shortest frame is
        # longer than the limit with the longest in place of the median.
        if length.min() >= max(MIN_LENGTH, MIN_LENGTH_FRACTION * length.max()):
            continue
        median = float(np.median(length))
        short = length < max(MIN_LENGTH, MIN_LENGTH_FRACTION * median)
        if short.any():
            proximal, distal = ONE_LEG_POINTS[name]
            raise InputError(
                f"segment {_SEGMENT_NAMES[name]} is {float(length[short].min()):.3g} m long in "
                f"{frame_list(short, offset=trial.first_frame)} (median {median:.3g} m): "
                f"{proximal} and {distal} "
                "coincide there; each segment needs two distinct points in every frame (a "
                "copied column? cut those frames with --start, --end)",
                file=trial.source,
                column=f"{distal}_x",
                frame=trial.first_frame + int(np.argmax(short)),
            )


def _check_direction(trial: Trial, findings: _Findings) -> bool:
    """y up, x forward; whether y is up (the heights mean something)."""
    points = trial.points
    # Down the chain, point by point: one point in another unit cannot turn two of three.
    rises = [
        points[upper][:, 1] - points[lower][:, 1]
        for upper, lower in (("shoulder", "hip"), ("hip", "knee"), ("knee", "ankle"))
    ]
    if sum(_median_below(rise, 0.0) for rise in rises) >= 2:
        held = sum((rise < 0.0).astype(int) for rise in rises) >= 2
        medians = [float(np.median(rise)) for rise in rises]
        findings.add(
            f"y points down: the hip is {-medians[1]:.3g} m below the knee and the knee "
            f"{-medians[2]:.3g} m below the ankle (medians; two of the three segments hang "
            f"down {held_in(held, trial.time)}); y must point up (DESIGN §1): negate every y "
            "column (points, grf_y, cop_y)"
        )
        return False
    # y up, yet one segment upside down: a walker's trunk, thigh and shank stand upright.
    for (upper, lower), rise in zip(
        (("shoulder", "hip"), ("hip", "knee"), ("knee", "ankle")), rises, strict=True
    ):
        if _median_below(rise, 0.0):
            findings.add(
                f"the {upper} is {-float(np.median(rise)):.3g} m below the {lower} (median; "
                f"below it {held_in(rise < 0.0, trial.time)}) while y points up: the segment "
                f"{lower} → {upper} stands on its head; {upper}_y or {lower}_y in another unit, "
                f"or the wrong marker{_marker_map(trial.side)}?"
            )
    forward = points["mtp"][:, 0] - points["ankle"][:, 0]
    if _median_below(forward, 0.0):
        findings.add(
            f"the foot points along −x (the mtp behind the ankle "
            f"{held_in(forward < 0.0, trial.time)}): the subject walks towards −x, but x must "
            "point forward (DESIGN §1): negate every x column (points, grf_x, cop_x)"
            + ("" if trial.side is None else " or give --progression")
        )
    return True


def _check_heights(trial: Trial, findings: _Findings) -> None:
    """Each point's median height within a person's reach (units per point)."""
    for point, values in trial.points.items():
        if not _median_within(values[:, 1], *HEIGHT_RANGE):
            height = float(np.median(values[:, 1]))
            hint = _unit_hint(height, (0.0, HEIGHT_RANGE[1]), "m")
            low, high = HEIGHT_RANGE
            held = (values[:, 1] < low) | (values[:, 1] > high)
            findings.add(
                f"column {point}_y: median height {height:.4g} m, out of reach "
                f"{held_in(held, trial.time)}; a point of the body is {low:g}–{high:g} m "
                "above the ground"
                + (
                    f"{hint}: convert {point}_x and {point}_y"
                    if hint
                    else "; is the ground at y = 0 and this the right marker"
                    f"{_marker_map(trial.side)}?"
                )
            )


def _check_lengths(
    lengths: dict[str, np.ndarray],
    findings: _Findings,
    lengths_3d: dict[str, np.ndarray] | None = None,
    time: np.ndarray | None = None,
    side: str | None = None,
) -> list[str]:
    """Each segment's median length within the human range, and steady over the trial.

    A segment whose length in the plane varies while its 3-D length (`lengths_3d`, where the
    reader had 3-D points) stays steady is turning out of the sagittal plane, not mislabelled:
    a note, not a finding. A swinging length's finding says when it is shortest and longest
    (`time`, s), so that ``--start``/``--end`` can leave that part out; a median out of range
    says in which frames it is out. `side`: the leg of a lab file (its markers can be mapped
    otherwise), None for a trial table. Returns the notes.
    """
    notes = []
    for name, length in lengths.items():
        low, high = LENGTH_RANGES[name]
        if not _median_within(length, low, high):
            median = float(np.median(length))
            held = (length < low) | (length > high)
            where = "" if time is None else f", out of range {held_in(held, time)}"
            findings.add(
                f"segment {_SEGMENT_NAMES[name]}: median length {median:.3g} m{where}; a "
                f"person's {name} is {low:g}–{high:g} m: points swapped (knee and ankle?), a "
                f"point in another unit, or the wrong marker{_marker_map(side)}?"
            )
            continue
        # The percentiles lie within the shortest and longest frame, the median above the
        # shortest: a spread within that is no finding (nor needs the percentiles).
        shortest, longest = length.min(), length.max()
        if shortest > 0 and (longest - shortest) / shortest <= LENGTH_SPREAD:
            continue
        median = float(np.median(length))
        short, long = np.percentile(length, [5, 95])
        if (long - short) / median <= LENGTH_SPREAD:
            continue
        spatial = None if lengths_3d is None else lengths_3d.get(name)
        if spatial is not None and not (
            spatial.shape == length.shape and np.isfinite(spatial).all()
        ):
            spatial = None  # not of these frames: the plane's length alone decides
        if spatial is not None:
            short_3d, long_3d = np.percentile(spatial, [5, 95])
            if (long_3d - short_3d) / float(np.median(spatial)) <= LENGTH_SPREAD:
                notes.append(
                    f"segment {_SEGMENT_NAMES[name]}: its length in the sagittal plane varies "
                    f"from {short:.3g} to {long:.3g} m (5th to 95th percentile) while its 3-D "
                    f"length stays within {short_3d:.3g}–{long_3d:.3g} m: it turns out of the "
                    "plane (a foot's toe-out, a turn), which the planar model does not see (the "
                    "rigid fit, --kinematics rigid, keeps its median length)"
                )
                continue
        findings.add(
            f"segment {_SEGMENT_NAMES[name]}: its length varies from {short:.3g} to "
            f"{long:.3g} m (5th to 95th percentile) over the trial"
            + (
                ""
                if time is None
                else f" (shortest at {time[np.argmin(length)]:.3f} s, longest at "
                f"{time[np.argmax(length)]:.3f} s)"
            )
            + ("" if spatial is None else ", in the plane and in 3-D alike")
            + f"; a rigid segment's varies by less than {LENGTH_SPREAD:.0%}: a point's x and y "
            "swapped, the wrong marker, or markers swapped part of the way?"
        )
    return notes


def _check_forces(trial: Trial, findings: _Findings) -> None:
    """The vertical force up, the CoP under the foot."""
    if trial.grf is None:
        return
    vertical = trial.grf[:, 1]
    down = vertical < MIN_VERTICAL_FORCE
    if down.any():
        findings.add(
            f"column grf_y: below {MIN_VERTICAL_FORCE:g} N in "
            f"{frame_list(down, offset=trial.first_frame)} (down to "
            f"{float(vertical.min()):.4g} N): the force on the plate rather than on the foot? "
            "the table needs the force of the ground on the foot, up: negate grf_x and grf_y"
        )
    if trial.cop is None:
        return
    loaded = (vertical > COP_LOAD) & np.isfinite(trial.cop[:, 0]) & np.isfinite(trial.cop[:, 1])
    if trial.contact is not None:
        loaded &= trial.contact
    if not loaded.any():
        return
    # Column by column: a mask over (n, 2) rows costs five times more than over a column.
    loaded_x = [trial.points[name][:, 0][loaded] for name in ("ankle", "mtp")]
    along, height = trial.cop[:, 0][loaded], trial.cop[:, 1][loaded]
    spread = float(np.ptp(height))
    if spread > COP_HEIGHT_SPREAD:
        findings.add(
            f"column cop_y: the centre of pressure's height varies by {spread:.3g} m over the "
            f"loaded frames (lowest at {trial.time[loaded][np.argmin(height)]:.3f} s, highest at "
            f"{trial.time[loaded][np.argmax(height)]:.3f} s); it lies on the plate's surface, "
            f"at one height (within "
            f"{COP_HEIGHT_SPREAD:g} m): cop_x and cop_y swapped, or the CoP of another frame?"
        )
    beyond = np.maximum(np.minimum(*loaded_x) - along, along - np.maximum(*loaded_x))
    away = np.maximum(beyond, np.abs(height))
    outside = away > COP_REACH
    if outside.mean() > COP_OUTSIDE_FRACTION:
        frames = np.flatnonzero(loaded)[outside]
        hint = _unit_hint(float(np.median(np.abs(along))), (0.0, 3.0), "m")
        findings.add(
            f"columns cop_x, cop_y: the centre of pressure lies more than {COP_REACH:g} m from "
            f"the foot (ankle to mtp) in {int(outside.sum())} of the {int(loaded.sum())} loaded "
            f"frames ({frame_list(frames, offset=trial.first_frame)}; up to "
            f"{float(away.max()):.4g} m away): it must be "
            f"in metres, in the points' frame, under this foot{hint}"
        )


def check_trial(trial: Trial, options: Options) -> tuple[Trial, list[str]]:
    """Check the analysed frames of a trial; refuse the impossible, flag the implausible.

    Parameters
    ----------
    trial : Trial
        As read, cut to the analysed interval.
    options : Options
        ``allow_implausible`` (warn instead of refusing) and ``repair_spikes``.

    Returns
    -------
    trial : Trial
        The same, or with its isolated spikes replaced where ``repair_spikes`` asks.
    notes : list of str
        ``warning: …`` for each spike and, with ``allow_implausible``, each implausible finding.

    Raises
    ------
    InputError
        On a value beyond the bounds, a jump, a degenerate segment (naming column and frames),
        or (without ``allow_implausible``) one or more implausible findings in one message.

    Examples
    --------
    >>> from dataclasses import replace
    >>> from inducedgait import example_trial
    >>> from inducedgait.analysis.legs import load_trial
    >>> trial = load_trial(example_trial())
    >>> check_trial(trial, Options())[1]
    []
    >>> upside_down = {name: values * [1, -1] for name, values in trial.points.items()}
    >>> check_trial(replace(trial, points=upside_down, grf=None, cop=None), Options())
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: <DataFrame>: y points down: the hip is 0.413 m below the knee ...
    """
    _check_bounds(trial)
    findings = _Findings(options, trial.source)
    plausible_rate = _check_rate(trial, findings, options.cutoff)
    trial, clean, notes = _handle_spikes(trial, options.repair_spikes)
    if plausible_rate:
        _check_jumps(trial, clean)
    lengths = trial.segment_lengths
    _check_geometry(trial, lengths)
    if _check_direction(trial, findings):
        _check_heights(trial, findings)
    notes += _check_lengths(lengths, findings, trial.lengths_3d, trial.time, trial.side)
    _check_forces(trial, findings)
    return trial, [*notes, *_unfiltered(trial, options.cutoff), *findings.close()]


def _unfiltered(trial: Trial, cutoff: float | None) -> list[str]:
    """A warning where no low-pass is asked and the points' accelerations are mostly noise."""
    if cutoff is not None or trial.n_frames < 6:
        return []
    rate = 1.0 / trial.frame_step
    if NOISE_FREQUENCY >= 0.4 * rate:  # too slow a rate to tell
        return []
    points = np.concatenate(list(trial.points.values()), axis=1)
    _, acceleration = first_and_second_derivative(points, trial.time)
    _, slow = first_and_second_derivative(lowpass(points, rate, NOISE_FREQUENCY), trial.time)
    noise, motion = float(np.mean((acceleration - slow) ** 2)), float(np.mean(slow**2))
    if not noise > NOISE_RATIO**2 * motion:  # points at rest: neither
        return []
    ratio = math.sqrt(noise / motion) if motion > 0 else math.inf
    return [
        f"warning: no low-pass (--cutoff none): the points' accelerations above "
        f"{NOISE_FREQUENCY:g} Hz are {ratio:.2g} × those below it (RMS over the trial), where a "
        f"person's are a fraction: the markers look unfiltered, and their noise, differentiated "
        f"twice, swamps every acceleration, force and power; give a cutoff ({DEFAULTS.cutoff:g} "
        "Hz is the default) unless the lab filtered them"
    ]


def _body_mass(body: Model, options: Options) -> tuple[float, str]:
    """The body mass to check against, and where it came from. Units: kg."""
    if options.body_mass is not None:
        return float(options.body_mass), "the given body mass"
    if body.body_mass is not None:
        return float(body.body_mass), "the model's body_mass"
    names = {segment.name for segment in body.segments}
    legs = sum(s.mass for s in body.segments if s.name in ("foot", "shank", "thigh"))
    total = float(body.mass.sum())
    if {"foot", "shank", "thigh", "hat"} <= names and len(names) == 4:
        total += legs  # the one-leg model lacks the other leg
    return total, "the model's segments (both legs)"


def check_model(
    body: Model, trial: Trial, options: Options, *, source: str | None = None
) -> list[str]:
    """Check a body model against a person: body mass, segment masses, inertias, gravity.

    Parameters
    ----------
    body : Model
        The model the trial is analysed with.
    trial : Trial
        Its segment lengths judge the inertias.
    options : Options
        ``body_mass`` (the reference where given) and ``allow_implausible``.
    source : str, optional
        The model file, for messages.

    Returns
    -------
    list of str
        With ``allow_implausible``, a ``warning: …`` per implausible finding.

    Raises
    ------
    InputError
        If the body mass lies outside 5–400 kg, or (without ``allow_implausible``) a segment's
        mass, radius of gyration or the gravity is implausible; each finding names the key,
        the value, the range and why.

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> from inducedgait.analysis.legs import load_trial
    >>> from inducedgait.synthetic.example import example_model
    >>> check_model(example_model(), load_trial(example_trial()), Options())
    []
    """
    where = source or trial.source
    mass, origin = _body_mass(body, options)
    low, high = BODY_MASS_RANGE
    if not low <= mass <= high:
        hint = " (masses in g?)" if low <= mass / 1000 <= high else ""
        raise InputError(
            f"{origin} is {mass:.4g} kg; a person's is {low:g}–{high:g} kg{hint}",
            file=where,
            key="body_mass" if origin.startswith("the model's body") else None,
        )
    findings = _Findings(options, where)
    if not GRAVITY_RANGE[0] <= body.gravity <= GRAVITY_RANGE[1]:
        findings.add(
            f"key gravity: {body.gravity:g} m/s²; on Earth it is {GRAVITY_RANGE[0]:g}–"
            f"{GRAVITY_RANGE[1]:g} m/s² (leave the key out for 9.81)"
        )
    for segment in body.segments:
        kind = segment.name.removesuffix("_l").removesuffix("_r")
        if kind not in MASS_FRACTIONS:
            continue
        share_low, share_high, winter = MASS_FRACTIONS[kind]
        share = segment.mass / mass
        if not share_low <= share <= share_high:
            findings.add(
                f"key segments.{segment.name}.mass: {segment.mass:.4g} kg is {share:.3g} of "
                f"{origin} ({mass:.4g} kg); a person's {kind} is {share_low:g}–{share_high:g} "
                f"of it (Winter 2009: {winter:g}): a typo, or masses in another unit?"
            )
        frames = trial.segment_lengths.get(kind)
        if frames is None or segment.name != kind:
            continue
        radius = float(np.sqrt(segment.inertia / segment.mass))
        # The median length lies between the shortest and the longest frame: a radius within
        # the range over both is within it over the median, which is then not needed.
        low, high = GYRATION_RANGE
        if frames.min() > 0 and low <= radius / frames.max() and radius / frames.min() <= high:
            continue
        length = float(np.median(frames))
        if length and not low <= radius / length <= high:
            findings.add(
                f"key segments.{segment.name}.inertia: {segment.inertia:.4g} kg m² gives a "
                f"radius of gyration of {radius / length:.3g} × the segment's length in the "
                f"trial ({length:.3g} m); a person's is {low:g}–{high:g} ×: inertia in another "
                "unit (g m², kg cm²)?"
            )
    return findings.close()


def check_contact(trial: Trial, active: np.ndarray, options: Options) -> list[str]:
    """Refuse forces present but never a contact: forces in another unit (kN, body weights).

    Parameters
    ----------
    trial : Trial
        The analysed frames.
    active : ndarray of bool, shape (n_frames,)
        Ground contact per frame, as found.
    options : Options
        ``contact_threshold`` and ``allow_implausible``.

    Returns
    -------
    list of str
        With ``allow_implausible``, the warning.

    Raises
    ------
    InputError
        If ``grf_y`` holds forces (not zero in 5 % of the frames) but no frame has contact.

    Examples
    --------
    >>> from inducedgait import example_trial
    >>> from inducedgait.analysis.legs import load_trial
    >>> trial = load_trial(example_trial())
    >>> check_contact(trial, np.ones(trial.n_frames, dtype=bool), Options())
    []
    """
    if trial.grf is None or active.any():
        return []
    vertical = trial.grf[:, 1]
    if np.mean(vertical != 0) < FORCE_PRESENT:
        return []
    findings = _Findings(options, trial.source)
    findings.add(
        f"column grf_y: no frame has ground contact, yet the vertical force reaches "
        f"{float(vertical.max()):.4g} at {trial.time[np.argmax(vertical)]:.3f} s (never above "
        f"the contact threshold, {options.contact_threshold:g} N, "
        f"{flag('contact_threshold')}): forces in kN or in body weights? the table is in N "
        "(if the foot never touches the ground and this is the plate's noise, leave out the grf "
        "and cop columns or set them to 0)"
    )
    return findings.close()


def check_body_weight(
    trial: Trial,
    active: np.ndarray,
    body: Model,
    options: Options,
    *,
    state: np.ndarray | None = None,
) -> list[str]:
    """One foot's mean vertical force over each gait cycle against half the body weight.

    Parameters
    ----------
    trial : Trial
        The analysed frames, with ``grf``.
    active : ndarray of bool, shape (n_frames,)
        Ground contact per frame.
    body : Model
        Its ``body_mass`` (or its segments' sum) where ``options.body_mass`` is not given.
    options : Options
        ``body_mass``, ``contact_threshold`` and ``allow_implausible``.
    state : ndarray of str, shape (n_frames,), optional
        The foot's contact states: a cycle with a frame that is not analysed (the foot
        unmeasured or sharing a plate, e.g. a hole in a plate's stance) is not judged, its
        force being incomplete; nor is one whose heel strike rises from such a frame.

    Returns
    -------
    list of str
        With ``allow_implausible``, a warning per cycle off.

    Raises
    ------
    InputError
        If, over a complete gait cycle (heel strike to heel strike), the foot's mean vertical
        force differs from half the body weight by more than 25 % (GRF doubled, in another
        unit, or the wrong body mass); or, for a foot on the ground in every frame, if it lies
        outside 0.75–2.5 × half the body weight (0.75–1.25 × the weight of the modelled leg
        and HAT where no other leg is given: this foot alone holds them up).

    Notes
    -----
    Over a whole cycle the vertical forces under both feet average the body weight (the
    centre of mass ends where it began, at the same speed); each foot carries half of it in
    symmetric walking: 0.499–0.506 on the shared OpenSim walk and the synthetic walk. A foot on
    the ground in every frame (standing, a squat) carries between half the body weight (both
    feet down) and all of it; without another leg (no ``contralateral``, the one-leg model) it
    alone holds the modelled chain up, and over the trial its mean vertical force is the chain's
    weight (the package's squat: exactly 58.73 kg × g). Otherwise, without a complete cycle,
    nothing is checked.

    Examples
    --------
    >>> from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials, walking_model
    >>> from inducedgait.analysis.legs import load_trial
    >>> trial = load_trial(walking_trials()[0])
    >>> active = trial.grf[:, 1] > 20.0
    >>> check_body_weight(trial, active, walking_model(), Options(body_mass=WALKING_BODY_MASS))
    []
    """
    if trial.grf is None:
        return []
    from_force = trial.contact is None
    strikes = heel_strikes(
        trial.time,
        active,
        vertical_force=trial.grf[:, 1] if from_force else None,
        threshold=options.contact_threshold,
    )
    mass, origin = _body_mass(body, options)
    half = 0.5 * mass * STANDARD_GRAVITY
    # The force the analysis uses: none where the foot has no contact.
    vertical = np.where(active, trial.grf[:, 1], 0.0)
    findings = _Findings(options, trial.source)
    if active.all() and strikes.size == 0:
        mean = float(vertical.mean())
        if trial.ground_force is not None:
            # Standing (a static trial): the plates weigh the whole body, whichever foot
            # carries how much of it.
            total = float(trial.ground_force.mean())
            weight = 2.0 * half
            if abs(total / weight - 1.0) > BODY_WEIGHT_TOLERANCE:
                findings.add(
                    f"the foot has contact in every frame and all the plates carry {total:.4g} N "
                    f"on average, {total / weight:.3g} × the body weight ({origin}, "
                    f"{mass:.4g} kg: {weight:.4g} N); standing, they carry "
                    f"{1 - BODY_WEIGHT_TOLERANCE:g}–{1 + BODY_WEIGHT_TOLERANCE:g} × it: the wrong "
                    f"body mass ({flag('body_mass')}), or forces in another unit?"
                )
        elif options.contralateral is None and options.model_kind == "one-leg":
            # Never off the ground and no other leg: this foot alone holds the modelled chain
            # (one leg and the HAT) up, so over the trial it carries the chain's weight.
            chain = float(body.mass.sum()) * STANDARD_GRAVITY
            low, high = 1 - BODY_WEIGHT_TOLERANCE, 1 + BODY_WEIGHT_TOLERANCE
            if not low <= mean / chain <= high:
                findings.add(
                    f"column grf_y: the foot has contact in every frame and its vertical force "
                    f"averages {mean:.4g} N, {mean / chain:.3g} × the weight of the modelled "
                    f"leg and HAT ({float(body.mass.sum()):.4g} kg: {chain:.4g} N), which this "
                    f"foot alone holds up without another leg; it carries {low:g}–{high:g} × "
                    "that: forces halved, doubled or in another unit, the wrong body mass "
                    f"({flag('body_mass')}), or the other foot on the ground too (then give "
                    f"{flag('contralateral')})?"
                )
        else:
            # Never off the ground (standing, a squat, a cut stance): this foot carries between
            # half the body weight (on both feet) and all of it (on this one).
            low, high = 1 - BODY_WEIGHT_TOLERANCE, 2 * (1 + BODY_WEIGHT_TOLERANCE)
            if not low <= mean / half <= high:
                findings.add(
                    f"column grf_y: the foot has contact in every frame and its vertical force "
                    f"averages {mean:.4g} N, {mean / half:.3g} × half the body weight ({origin}, "
                    f"{mass:.4g} kg: {half:.4g} N); a foot carries {low:g}–{high:g} × that: "
                    f"forces doubled or in another unit, or the wrong body mass "
                    f"({flag('body_mass')})?"
                )
    # A cycle's frames (start <= time < end) are a run of the increasing times: a slice holds
    # the same values in the same order as a mask would, and finds them without a pass.
    bounds = np.searchsorted(trial.time, strikes)
    for (start, end), first, stop in zip(
        itertools.pairwise(strikes), bounds[:-1], bounds[1:], strict=True
    ):
        if (
            state is not None
            and not np.isin(state[max(first - 1, 0) : stop], ANALYSED_STATES).all()
        ):
            continue  # the force of a cycle with frames not analysed is incomplete
        mean = float(vertical[first:stop].mean())
        if abs(mean / half - 1.0) > BODY_WEIGHT_TOLERANCE:
            findings.add(
                f"column grf_y: over the gait cycle {start:.3g}–{end:.3g} s this foot's vertical "
                f"force averages {mean:.4g} N, {mean / half:.3g} × half the body weight "
                f"({origin}, {mass:.4g} kg: {half:.4g} N); one foot carries "
                f"{1 - BODY_WEIGHT_TOLERANCE:g}–{1 + BODY_WEIGHT_TOLERANCE:g} × that: forces "
                f"doubled or in another unit, or the wrong body mass ({flag('body_mass')})?"
            )
    return findings.close()


def check_other_leg(trial: Trial, other: Trial) -> None:
    """Refuse another leg that is not on this leg's clock: its rate, or frames between these.

    Its frames need not span this leg's (the two sides of one file are each kept over the
    frames their own markers allow): :func:`~inducedgait.analysis.contralateral.on_frames`
    puts it on this leg's frames, its load unknown where it has none.

    Parameters
    ----------
    trial, other : Trial
        This leg's and the other leg's trial, as read.

    Raises
    ------
    InputError
        Naming both trials' rates, spans and frame counts: another rate, frames at other
        instants than this leg's (beyond 1 % of a frame), or fewer than two frames within
        this leg's.

    Examples
    --------
    >>> from dataclasses import replace
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> from inducedgait.analysis.legs import load_trial
    >>> right, left = (load_trial(t) for t in walking_trials())
    >>> check_other_leg(right, left)
    >>> check_other_leg(right, load_trial(walking_trials()[1].iloc[5:]))  # a later start
    >>> check_other_leg(right, replace(left, time=left.time * 2))
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: <DataFrame>: column time: the other leg's rate differs ...
    """

    def describe(t: Trial) -> str:
        rate = 1.0 / t.frame_step
        return f"{t.n_frames} frames at {rate:.4g} Hz over {t.time[0]:.4g}–{t.time[-1]:.4g} s"

    step = trial.frame_step
    # 1 % of a frame: clocks that differ in the rounding of their times, not in their frames.
    tolerance = 0.01
    same_rate = abs(other.frame_step - step) <= tolerance * step / max(trial.n_frames, 1)
    position = (np.asarray(other.time) - trial.time[0]) / step
    on_clock = bool(np.all(np.abs(position - np.rint(position)) <= tolerance))
    within = int(np.count_nonzero((position > -0.5) & (position < trial.n_frames - 0.5)))
    if same_rate and on_clock and within >= 2:
        return
    if not same_rate:
        what = "the other leg's rate differs from this leg's"
    elif not on_clock:
        what = "the other leg's frames fall between this leg's"
    else:
        what = "the other leg has fewer than two frames within this leg's"
    raise InputError(
        f"{what}: it has {describe(other)}, this leg ({trial.source}) {describe(trial)}: both "
        "legs need the same rate and frames at the same instants (resample the other leg's "
        "trial onto this leg's frames)",
        file=other.source,
        column="time",
    )
