"""The paper's two self-checks (Hof & Otten 2005, §4.1), judged against the paper's limits.

(a) **Ground reaction force**: the model, driven by the inverse-dynamics joint moments (with
gravity, the velocity terms and the other leg), predicts the ground reaction — the ``total``
source's ``ground`` force — which should match the measured one. The paper finds it within
:data:`GRF_LIMIT` (10 N) except in the first :data:`AFTER_HEEL_STRIKE` (100 ms) after heel strike.

(b) **Power**: a source that is a set of joint moments (one joint's moment, or a muscle's moments
at the joints it spans) has its own power ``Pm = Σ M (ω_distal − ω_proximal)``; the power its
induced accelerations deliver to the segments, ``Σ (m a·v + I α ω)``, should equal it when the
ground does no work (the foot truly pivots about the CoP; on a treadmill, in the belt's frame).
The paper finds them within :data:`POWER_LIMIT` (20 W).

Every number of the checks is defined here, once: frame by frame (:func:`validation_table`,
:func:`power_balance`), per stance, source and window (:func:`validation_summary`), judged
(:data:`LIMITS`, :func:`verdict`) and for a batch's summary (:func:`trial_figures`). The
``validate`` command's printout and files, the report's table and the model-check figure all
take their numbers from these functions.

The limits bound the difference at every frame ("less than 10 N"), so a window passes when its
largest absolute difference is within the limit; the RMS is given beside it.

**Why the power check misses** (:func:`power_balance_table`). The difference is exactly the
power of the joint-moment sources' reactions through the motion the model's constraints do not
hold (:mod:`inducedgait.core.power`): at a joint, its induced force times the difference of the
joint point's velocities on its two segments, non-zero where a segment changes length (skin
markers, a translating knee, a trunk that bends: the HAT is a rigid hip–shoulder line); at the
ground, the induced ground reaction times the velocity of the foot's held material point, non-zero
where the foot does not pivot about its CoP. Nothing else enters: not the other leg's load, not
the accelerations' errors, not the rolling of the CoP (a velocity term).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pandas as pd
import xarray as xr

from .stances import stance_frames

__all__ = [
    "AFTER_HEEL_STRIKE",
    "CHECKS",
    "GRF_LIMIT",
    "LIMITS",
    "POWER_LIMIT",
    "SUMMARY_COLUMNS",
    "VALIDATION_COLUMNS",
    "VALIDATION_FIGURES",
    "WINDOWS",
    "Limit",
    "Stance",
    "Verdict",
    "moment_sources",
    "power_balance",
    "power_balance_summary",
    "power_balance_table",
    "stances",
    "trial_figures",
    "validation_summary",
    "validation_table",
    "verdict",
]

#: Columns of ``validation.csv`` (one row per frame).
VALIDATION_COLUMNS = (
    "time",
    "grf_x_measured",
    "grf_y_measured",
    "grf_x_model",
    "grf_y_model",
    "p_muscle",
    "p_segments",
)

#: The paper leaves out this long a time after heel strike from the GRF check. Units: s.
AFTER_HEEL_STRIKE = 0.1
#: The paper's bound on model − measured ground reaction force, each component. Units: N.
GRF_LIMIT = 10.0
#: The paper's bound on segment power − the source's own power. Units: W.
POWER_LIMIT = 20.0
#: The windows of a stance: its first 100 ms (not judged) and the rest (judged).
WINDOWS = ("first 100 ms", "after 100 ms")
#: A frame this close to 100 ms after heel strike counts as after (time round-off). Units: s.
_TIME_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Limit:
    """A limit of the paper: the largest difference a window may have.

    Parameters
    ----------
    value : float
        The bound. Units: ``unit``.
    unit : str
        ``"N"`` or ``"W"``.
    strict : bool
        The difference must stay below the bound (``<``), not at most at it (``≤``).

    Examples
    --------
    >>> limit = Limit(10.0, "N", strict=True)
    >>> limit.text, limit.passes(9.9), limit.passes(10.0)
    ('< 10 N', True, False)
    """

    value: float
    unit: str
    strict: bool

    @property
    def text(self) -> str:
        """The limit as the paper writes it, e.g. ``< 10 N``."""
        return f"{'<' if self.strict else '≤'} {self.value:g} {self.unit}"

    def passes(self, largest: float) -> bool:
        """Whether a largest absolute difference keeps the limit."""
        return bool(largest < self.value if self.strict else largest <= self.value)


#: The checks: name -> what it compares, as a person reads it.
CHECKS = {
    "grf_x": "horizontal GRF, model − measured",
    "grf_y": "vertical GRF, model − measured",
    "power": "segment power − the source's own power",
}
#: The paper's limit of each check.
LIMITS = {
    "grf_x": Limit(GRF_LIMIT, "N", strict=True),
    "grf_y": Limit(GRF_LIMIT, "N", strict=True),
    "power": Limit(POWER_LIMIT, "W", strict=False),
}
#: Columns of ``validation_summary.csv`` (one row per contact model, stance, check, source and
#: window).
SUMMARY_COLUMNS = (
    "contact",
    "stance",
    "start",
    "end",
    "n_frames",
    "check",
    "source",
    "window",
    "window_start",
    "window_end",
    "window_frames",
    "rms",
    "max",
    "max_at",
    "limit",
    "unit",
    "result",
)
#: A batch's summary columns of the checks (:func:`trial_figures`).
VALIDATION_FIGURES = (
    "grf_rms_x",
    "grf_max_x",
    "grf_rms_y",
    "grf_max_y",
    "power_rms",
    "power_max",
    "checks",
)


def moment_sources(result: xr.Dataset) -> list[str]:
    """The sources that are joint moments or muscles: those with a power of their own.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`inducedgait.analyze` (its ``source_power``).

    Returns
    -------
    list of str
        In the result's order: the joint moments (``ankle``, ``knee``, ``hip``, the other
        leg's in the two-legged model) and the muscles.

    Examples
    --------
    >>> from inducedgait import analyze, example_trial
    >>> moment_sources(analyze(example_trial(), body_mass=70.0, muscles="soleus-gastrocnemius"))
    ['ankle', 'knee', 'hip', 'soleus', 'gastrocnemius']
    """
    own = result["source_power"].transpose("time", "source").values
    finite = np.isfinite(own).any(axis=0)
    return [str(s) for s, keep in zip(result.source.values, finite, strict=True) if keep]


def _segment_power(result: xr.Dataset, sources: list[str]) -> xr.DataArray:
    """Σ over the segments of ``m a·v + I α ω`` of each source, (time, source). Units: W."""
    power = (result["power_linear"] + result["power_angular"]).sel(source=sources)
    return power.sum("segment", skipna=False).transpose("time", "source")


def power_balance(result: xr.Dataset) -> pd.DataFrame:
    """Each joint moment's and muscle's own power against the power it delivers to the segments.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`inducedgait.analyze`.

    Returns
    -------
    pandas.DataFrame
        Tidy, one row per frame and source of :func:`moment_sources`: ``time`` (s),
        ``source``, ``p_source`` (its own power ``Σ M (ω_distal − ω_proximal)``) and
        ``p_segments`` (``Σ m a·v + I α ω`` of its induced accelerations over every
        segment), in W. The table ``power_balance.csv``.

    Examples
    --------
    >>> from inducedgait import analyze, example_trial
    >>> table = power_balance(analyze(example_trial(), body_mass=70.0, cutoff=None, muscles=None))
    >>> table.columns.tolist(), sorted(set(table.source))
    (['time', 'source', 'p_source', 'p_segments'], ['ankle', 'hip', 'knee'])
    >>> bool((table.p_segments - table.p_source).abs().max() < 1e-3)  # a foot at rest
    True
    """
    sources = moment_sources(result)
    own = result["source_power"].sel(source=sources).transpose("time", "source").values
    segments = _segment_power(result, sources).values
    time = result["time"].values
    return pd.DataFrame(
        {
            "time": np.repeat(time, len(sources)),
            "source": np.tile(np.array(sources, dtype=object), time.size),
            "p_source": own.ravel(),
            "p_segments": segments.ravel(),
        }
    )


def validation_table(result: xr.Dataset) -> pd.DataFrame:
    """Measured vs model ground reaction, and the joint moments' power, frame by frame.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`inducedgait.analyze` of a trial with a force plate.

    Returns
    -------
    pandas.DataFrame
        :data:`VALIDATION_COLUMNS`: ``time`` (s), ``grf_x_measured, grf_y_measured,
        grf_x_model, grf_y_model`` (N; the model's is 0 where the foot is free) and
        ``p_muscle, p_segments`` (W): the analysed leg's joint moments' own power and the
        power they deliver to the segments, summed over the joints. The table
        ``validation.csv``.

    Examples
    --------
    >>> from inducedgait import analyze, example_trial
    >>> table = validation_table(analyze(example_trial(), body_mass=70.0, cutoff=None))
    >>> float((table.grf_y_model - table.grf_y_measured).abs().max()) < 1.0
    True
    """
    joints = [str(j) for j in result.joint.values if str(j) in moment_sources(result)]
    model = result["reaction_force"].sel(source="total", joint="ground")
    measured = result["grf_measured"]
    own = result["source_power"].sel(source=joints).sum("source", skipna=False)
    return pd.DataFrame(
        {
            "time": result["time"].values,
            "grf_x_measured": measured.sel(component="x").values,
            "grf_y_measured": measured.sel(component="y").values,
            "grf_x_model": model.sel(component="x").values,
            "grf_y_model": model.sel(component="y").values,
            "p_muscle": own.values,
            "p_segments": _segment_power(result, joints).sum("source", skipna=False).values,
        },
        columns=list(VALIDATION_COLUMNS),
    )


@dataclass(frozen=True)
class Stance:
    """One stance of the analysed foot and its two windows.

    Parameters
    ----------
    number : int
        1, 2, … in order.
    first, last : int
        Its first and last frame.
    windows : dict of str to ndarray
        :data:`WINDOWS` -> frame indices: the frames within 100 ms of its first frame, and the
        rest.

    Examples
    --------
    >>> Stance(1, 5, 9, {}).last
    9
    """

    number: int
    first: int
    last: int
    windows: dict


def stances(result: xr.Dataset) -> list[Stance]:
    """The stances the checks judge, each split into its first 100 ms and the rest.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`inducedgait.analyze`.

    Returns
    -------
    list of Stance
        Those of :func:`~inducedgait.results.stances.stance_frames`: complete stances only,
        so that the first 100 ms are counted from a heel strike in the record.

    Examples
    --------
    >>> from inducedgait import analyze
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)
    >>> result = analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> (stance,) = stances(result)  # its strike at 0.01 s, its toe-off at 0.66 s
    >>> stance.first, stance.last, stance.windows["first 100 ms"].size
    (1, 65, 10)
    """
    time = result["time"].values
    found = []
    for number, (first, end) in enumerate(stance_frames(result), start=1):
        frames = np.arange(first, end)
        early = time[frames] - time[first] < AFTER_HEEL_STRIKE - _TIME_TOLERANCE
        found.append(
            Stance(
                number,
                int(first),
                int(end - 1),
                {WINDOWS[0]: frames[early], WINDOWS[1]: frames[~early]},
            )
        )
    return found


def _differences(result: xr.Dataset) -> dict[tuple[str, str], np.ndarray]:
    """(check, source) -> difference per frame, NaN where it cannot be formed."""
    table = validation_table(result)
    differences = {}
    if np.isfinite(table[["grf_x_measured", "grf_y_measured"]].to_numpy()).any():
        for component in ("x", "y"):
            model = table[f"grf_{component}_model"].to_numpy()
            differences[f"grf_{component}", "total"] = (
                model - table[f"grf_{component}_measured"].to_numpy()
            )
    sources = moment_sources(result)
    own = result["source_power"].sel(source=sources).transpose("time", "source").values
    segments = _segment_power(result, sources).values
    for i, source in enumerate(sources):
        differences["power", source] = segments[:, i] - own[:, i]
    return differences


def validation_summary(result: xr.Dataset) -> pd.DataFrame:
    """Every check per stance, source and window, with the paper's limit and pass or fail.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`inducedgait.analyze`.

    Returns
    -------
    pandas.DataFrame
        :data:`SUMMARY_COLUMNS`, one row per stance (:func:`stances`), check, source and
        window with frames: ``contact`` (the contact model), ``stance`` (1, 2, …), ``start``,
        ``end`` (s, its first and last frame), ``n_frames``, ``check`` (:data:`CHECKS`:
        ``grf_x``, ``grf_y`` where the trial has a measured GRF, and ``power``), ``source``
        (``total`` for the GRF; each
        :func:`moment_sources` for the power), ``window`` (:data:`WINDOWS`),
        ``window_start``, ``window_end`` (s), ``window_frames``, ``rms`` and ``max`` (of the
        absolute difference; N or W), ``max_at`` (s), ``limit`` (N or W; NaN where not
        judged), ``unit`` and ``result``: ``pass`` or ``fail`` against the paper's limit
        after the first 100 ms, ``not judged`` within it. The table
        ``validation_summary.csv``.

    Examples
    --------
    >>> from inducedgait import analyze
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)
    >>> result = analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> summary = validation_summary(result)
    >>> judged = summary[summary.window == "after 100 ms"]
    >>> judged[["check", "source", "result"]].head(3).to_numpy().tolist()
    [['grf_x', 'total', 'pass'], ['grf_y', 'total', 'pass'], ['power', 'ankle', 'fail']]
    """
    time = result["time"].values
    contact = str(result.attrs.get("contact_model", ""))
    differences = _differences(result)
    rows = []
    for stance in stances(result):
        for (check, source), difference in differences.items():
            limit = LIMITS[check]
            for window, frames in stance.windows.items():
                frames = frames[np.isfinite(difference[frames])]
                if not frames.size:
                    continue
                values = np.abs(difference[frames])
                largest = int(np.argmax(values))
                judged = window == WINDOWS[1]
                rows.append(
                    {
                        "contact": contact,
                        "stance": stance.number,
                        "start": float(time[stance.first]),
                        "end": float(time[stance.last]),
                        "n_frames": stance.last - stance.first + 1,
                        "check": check,
                        "source": source,
                        "window": window,
                        "window_start": float(time[frames[0]]),
                        "window_end": float(time[frames[-1]]),
                        "window_frames": int(frames.size),
                        "rms": float(np.sqrt(np.mean(values**2))),
                        "max": float(values[largest]),
                        "max_at": float(time[frames[largest]]),
                        "limit": limit.value if judged else np.nan,
                        "unit": limit.unit,
                        "result": (
                            ("pass" if limit.passes(values[largest]) else "fail")
                            if judged
                            else "not judged"
                        ),
                    }
                )
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))


class Verdict(NamedTuple):
    """The checks in one word and one line.

    Parameters
    ----------
    status : str
        ``pass`` (every judged check keeps its limit), ``fail`` or ``none`` (nothing to judge).
    n_judged, n_failed : int
        Checks judged, and of them outside the paper's limit.
    text : str
        The line, e.g. ``all 12 checks keep the paper's limits``.

    Examples
    --------
    >>> Verdict("pass", 2, 0, "all 2 checks keep the paper's limits").status
    'pass'
    """

    status: str
    n_judged: int
    n_failed: int
    text: str


def _check_name(check: str, source: str) -> str:
    """``vertical GRF``, ``soleus power``: a check as the verdict names it."""
    if check == "power":
        return f"{source} power"
    return CHECKS[check].split(",")[0]


def verdict(summary: pd.DataFrame) -> Verdict:
    """Whether every judged check of a summary keeps the paper's limit, and which do not.

    Parameters
    ----------
    summary : pandas.DataFrame
        From :func:`validation_summary` (of one contact model).

    Returns
    -------
    Verdict
        The status, the counts and a line naming every check that fails with its largest
        difference and when.

    Examples
    --------
    >>> from inducedgait import analyze
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)
    >>> result = analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> verdict(validation_summary(result)).text[:42]
    "1 of 7 checks misses the paper's limits: s"
    """
    judged = summary[summary["result"] != "not judged"]
    failed = judged[judged["result"] == "fail"]
    if judged.empty:
        return Verdict(
            "none",
            0,
            0,
            "no complete stance with frames 100 ms after its start (a stance cut by the "
            "record's ends or by unmeasured frames is not judged: see the notes)",
        )
    if failed.empty:
        return Verdict("pass", len(judged), 0, f"all {len(judged)} checks keep the paper's limits")
    named = "; ".join(
        f"stance {row.stance} {_check_name(row.check, row.source)} {row.max:.1f} {row.unit} "
        f"at {row.max_at:.3f} s"
        for row in failed.itertuples()
    )
    return Verdict(
        "fail",
        len(judged),
        len(failed),
        f"{len(failed)} of {len(judged)} checks {'misses' if len(failed) == 1 else 'miss'} the "
        f"paper's limits: {named}",
    )


def trial_figures(summary: pd.DataFrame) -> dict[str, float | str]:
    """A trial's checks in a few numbers, for a batch's ``summary.csv``.

    Parameters
    ----------
    summary : pandas.DataFrame
        From :func:`validation_summary` (of one contact model).

    Returns
    -------
    dict
        :data:`VALIDATION_FIGURES`: the RMS and largest difference over every judged window
        (after the first 100 ms of each stance) of the horizontal and vertical GRF (N) and of
        the power of every joint moment and muscle (W), pooled (NaN where there is none), and
        ``checks``, the :func:`verdict`'s status.

    Examples
    --------
    >>> from inducedgait import analyze
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)
    >>> result = analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> figures = trial_figures(validation_summary(result))
    >>> sorted(figures) == sorted(VALIDATION_FIGURES), figures["checks"]
    (True, 'fail')
    """
    judged = summary[summary["window"] == WINDOWS[1]]
    figures: dict[str, float | str] = {}
    for check, (rms_name, max_name) in {
        "grf_x": ("grf_rms_x", "grf_max_x"),
        "grf_y": ("grf_rms_y", "grf_max_y"),
        "power": ("power_rms", "power_max"),
    }.items():
        rows = judged[judged["check"] == check]
        n = rows["window_frames"].to_numpy(dtype=float)
        if n.sum() > 0:
            # The RMS of the pooled frames from each window's RMS and frame count.
            figures[rms_name] = float(np.sqrt(np.sum(n * rows["rms"] ** 2) / n.sum()))
            figures[max_name] = float(rows["max"].max())
        else:
            figures[rms_name] = figures[max_name] = np.nan
    figures["checks"] = verdict(summary).status
    return figures


def power_balance_table(result: xr.Dataset) -> pd.DataFrame:
    """The power check's difference, frame by frame, split by the reaction that causes it.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`inducedgait.analyze` (with its ``reaction_power``).

    Returns
    -------
    pandas.DataFrame
        ``time`` (s); ``p_muscle, p_segments`` and ``difference`` (segments − muscles) as in
        :func:`validation_table` (W); then ``reaction_<joint>`` for every joint and contact
        (``reaction_ankle`` … ``reaction_ground``): the power of the joint-moment sources'
        reaction there through the velocity its constraint does not hold (W); and
        ``unexplained``, the difference less their sum (round-off, W).

    Examples
    --------
    The example's foot stands still and its segments are rigid: next to nothing to explain (the
    spline derivatives' ~1e-6 W).

    >>> from inducedgait import analyze, example_trial
    >>> table = power_balance_table(analyze(example_trial(), body_mass=70.0, cutoff=None))
    >>> list(table.columns)[3:]
    ['difference', 'reaction_ankle', 'reaction_knee', 'reaction_hip', 'reaction_ground', \
'unexplained']
    >>> bool(table.difference.abs().max() < 1e-4), bool(table.unexplained.abs().max() < 1e-9)
    (True, True)
    """
    checks = validation_table(result)
    joints = [str(j) for j in result.joint.values if str(j) in result.source.values]
    reactions = result["reaction_power"].sel(source=joints).sum("source")
    table = pd.DataFrame(
        {
            "time": checks["time"],
            "p_muscle": checks["p_muscle"],
            "p_segments": checks["p_segments"],
            "difference": checks["p_segments"] - checks["p_muscle"],
        }
    )
    for name in result.joint.values:
        table[f"reaction_{name}"] = reactions.sel(joint=name).values
    table["unexplained"] = table["difference"] - reactions.sum("joint").values
    return table


def power_balance_summary(result: xr.Dataset, table: pd.DataFrame) -> pd.DataFrame:
    """RMS and largest value of the power difference and of each of its parts, per stance.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`inducedgait.analyze` (its ``contact``).
    table : pandas.DataFrame
        From :func:`power_balance_table`.

    Returns
    -------
    pandas.DataFrame
        One row per stance and part (``stance``: every frame; ``stance after 100 ms``: as in
        :func:`validation_summary`), columns ``part, start, end, n_frames`` and, for
        ``difference`` and every ``reaction_*`` column, ``<column>_rms`` and ``<column>_max``
        (the largest magnitude). Units: s, W.

    Examples
    --------
    >>> from inducedgait import analyze
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)
    >>> result = analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> summary = power_balance_summary(result, power_balance_table(result))
    >>> summary.part.tolist(), summary.n_frames.tolist()
    (['stance', 'stance after 100 ms'], [65, 55])
    """
    time = table["time"].to_numpy()
    columns = ["difference", *(name for name in table.columns if name.startswith("reaction_"))]
    rows = []
    for first, last in stance_frames(result):
        frames = np.arange(first, last)
        start = float(time[first])
        later = frames[time[frames] >= start + AFTER_HEEL_STRIKE]
        for part, chosen in (("stance", frames), ("stance after 100 ms", later)):
            if not chosen.size:
                continue
            row = {
                "part": part,
                "start": start,
                "end": float(time[chosen[-1]]),
                "n_frames": int(chosen.size),
            }
            for name in columns:
                values = table[name].to_numpy()[chosen]
                row[f"{name}_rms"] = float(np.sqrt(np.mean(values**2)))
                row[f"{name}_max"] = float(np.max(np.abs(values)))
            rows.append(row)
    return pd.DataFrame(rows)
