"""The power analysis (Hof & Otten 2005, Fig. 2): where each source's power goes, and its work.

Per source, the power to the HAT is split into horizontal (``m a_x v_x``), vertical
(``m a_y v_y``) and rotational (``I alpha omega``) parts, and the power to the leg is the sum over
its segments; against them stands the muscle power ``Σ M_joint (omega_distal - omega_proximal)``.
Velocities are those of the analysis: in the belt's frame on a treadmill.

Work per phase is the time integral (trapezoid rule) of each part over every stance (heel strike
to toe off of the analysed foot) and over its push-off: the frames of the stance's second half
where the ankle moment generates power (ankle joint power > 0; the A2 burst of gait analysis).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from ..core.events import gait_cycles
from .stances import stance_frames

__all__ = ["POWER_PARTS", "READING_COLUMNS", "power_split", "source_readings", "work_table"]

#: Parts of a source's power (W) in :func:`power_split`.
POWER_PARTS = ("hat_horizontal", "hat_vertical", "hat_rotational", "leg")


def power_split(result: xr.Dataset) -> xr.DataArray:
    """Each source's power to the HAT (horizontal, vertical, rotational) and to the leg.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`inducedgait.analyze` (one- or two-legged; the leg is the analysed one's
        foot, shank and thigh).

    Returns
    -------
    xarray.DataArray
        Dimensions ``time, source, part`` with parts :data:`POWER_PARTS`; they add up to the
        power of the source to HAT and analysed leg. Units: W.

    Examples
    --------
    >>> from inducedgait import analyze, example_trial
    >>> split = power_split(analyze(example_trial(), body_mass=70.0))
    >>> split.part.values.tolist()
    ['hat_horizontal', 'hat_vertical', 'hat_rotational', 'leg']
    """
    segments = [str(segment) for segment in result.segment.values]
    hat = segments.index("hat")
    leg = [segments.index(name) for name in ("foot", "shank", "thigh")]
    # (time, source, segment[, component]) arrays; velocities (time, segment[, component]).
    acceleration = result["acceleration"].transpose("time", "source", "segment", "component")
    velocity = result["com_velocity"].transpose("time", "segment", "component").values[:, hat]
    velocity = velocity + [result.attrs["belt_speed"], 0.0]
    components = [str(component) for component in acceleration.component.values]
    linear = float(result["segment_mass"][hat]) * acceleration.values[:, :, hat] * velocity[:, None]
    angular = result["angular_acceleration"].transpose("time", "source", "segment").values
    omega = result["angular_velocity"].transpose("time", "segment").values[:, hat]
    rotational = float(result["segment_inertia"][hat]) * angular[:, :, hat] * omega[:, None]
    power = result["power_linear"] + result["power_angular"]
    to_leg = power.transpose("time", "source", "segment").values[:, :, leg].sum(axis=2)
    x, y = components.index("x"), components.index("y")
    parts = np.stack([linear[..., x], linear[..., y], rotational, to_leg], axis=2)
    split = xr.DataArray(
        parts,
        dims=("time", "source", "part"),
        coords={"time": result["time"], "source": result["source"], "part": list(POWER_PARTS)},
    )
    return split.assign_attrs(units="W", long_name="power of each source to HAT and leg")


def work_table(result: xr.Dataset) -> pd.DataFrame:
    """Work of every source's power parts and of the muscles, per stance and push-off.

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`inducedgait.analyze`, with joint moments.

    Returns
    -------
    pandas.DataFrame
        Tidy columns ``stance`` (1, 2, …), ``phase`` (``stance``, ``push-off``), ``start``,
        ``end`` (s), ``source`` (the sources, and ``muscles`` for Σ joint power), ``part``
        (:data:`POWER_PARTS`, and ``total``), ``work`` (J). A stance cut by the record counts
        as far as it is recorded; one cut by frames that are not analysed is left out
        (:func:`~inducedgait.results.stances.stance_frames`).

    Examples
    --------
    >>> from inducedgait import analyze
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)
    >>> result = analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> work = work_table(result)
    >>> sorted(set(work.phase)), work.columns.tolist()[-3:]
    (['push-off', 'stance'], ['source', 'part', 'work'])
    """
    time = result["time"].values
    split = power_split(result)
    joints = [str(j) for j in result.joint.values if str(j) in result.source.values]
    muscles = result["joint_power"].sel(joint=joints).sum("joint").values
    ankle = result["joint_power"].sel(joint="ankle").values
    # (time, source, part) with the parts' total last; the muscles as one more source.
    parts = split.values
    powers = np.concatenate([parts, parts.sum(axis=2, keepdims=True)], axis=2)
    sources = [str(source) for source in split.source.values]
    part_names = [*POWER_PARTS, "total"]
    rows = []
    for number, (first, last) in enumerate(stance_frames(result), start=1):
        frames = np.arange(first, last)
        second_half = frames[frames >= (first + last - 1) / 2]
        phases = {"stance": frames, "push-off": second_half[ankle[second_half] > 0]}
        for phase, chosen in phases.items():
            if chosen.size < 2:
                continue
            # Trapezoids over the intervals whose two ends are both chosen frames, as a weight
            # per frame: half of each interval it ends.
            inside = np.zeros(time.size, dtype=bool)
            inside[chosen] = True
            interval = np.diff(time) * (inside[:-1] & inside[1:])
            weight = np.zeros(time.size)
            weight[:-1] += interval / 2
            weight[1:] += interval / 2
            # Over the weighted frames only: frames outside the stance may be NaN (not analysed).
            used = weight > 0
            work = np.tensordot(weight[used], powers[used], axes=(0, 0))  # (source, part)
            start, end = float(time[chosen[0]]), float(time[chosen[-1]])
            for i, source in enumerate(sources):
                for j, part in enumerate(part_names):
                    rows.append((number, phase, start, end, source, part, float(work[i, j])))
            muscle_work = float(weight[used] @ muscles[used])
            rows.append((number, phase, start, end, "muscles", "total", muscle_work))
    columns = ["stance", "phase", "start", "end", "source", "part", "work"]
    return pd.DataFrame(rows, columns=columns)


#: Columns of :func:`source_readings`, one row per complete stance and source.
READING_COLUMNS = (
    "stance",
    "start",
    "end",
    "cycle_start",
    "cycle_end",
    "source",
    "forward_start",
    "forward_end",
    "peak_forward",
    "peak_forward_at",
    "peak_backward",
    "peak_backward_at",
    "peak_up",
    "peak_up_at",
    "peak_down",
    "peak_down_at",
    "peak_forward_q05",
    "peak_forward_q95",
    "work_hat_horizontal",
    "work_hat_vertical",
    "work_leg",
)


def _extreme(values: np.ndarray, times: np.ndarray, largest: bool) -> tuple[float, float]:
    """The largest (or smallest) finite value and its time; NaN, NaN without one."""
    finite = np.isfinite(values)
    if not finite.any():
        return float("nan"), float("nan")
    index = np.flatnonzero(finite)[
        np.argmax(values[finite]) if largest else np.argmin(values[finite])
    ]
    return float(values[index]), float(times[index])


def source_readings(result: xr.Dataset, work: pd.DataFrame | None = None) -> pd.DataFrame:
    """What each source does to the HAT in each complete stance: the paper's reading of Fig. 1.

    Every number is one of the tables': the accelerations are values of
    ``induced_accelerations.csv`` (segment ``hat``) at the stance's frames, their times its
    times, the work values of ``work.csv`` (phase ``stance``).

    Parameters
    ----------
    result : xarray.Dataset
        From :func:`inducedgait.analyze`.
    work : pandas.DataFrame, optional
        :func:`work_table` of the result, if already made.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`READING_COLUMNS`: ``stance`` (numbered as in ``work.csv``), its first
        and last frame's ``start``, ``end`` (s); the gait cycle (heel strike to heel strike)
        it starts, ``cycle_start``, ``cycle_end`` (s; NaN without one); per ``source`` the
        run of frames around the peak forward HAT acceleration in which it stays forward
        (``forward_start``, ``forward_end``, s; NaN where the source never pushes the HAT
        forward), the largest forward, backward, upward and downward HAT acceleration and
        when (m/s², s), the 5 % and 95 % points of the peak forward value where the result
        has bands (m/s², else NaN), and the work on the HAT's horizontal and vertical motion
        and on the leg over the stance (J). Units: s, m/s², J.

    Examples
    --------
    >>> from inducedgait import analyze
    >>> from inducedgait.synthetic.walking import walking_trials
    >>> right, left = walking_trials(strides=1)
    >>> result = analyze(right, body_mass=70.0, contralateral=left, cutoff=None)
    >>> readings = source_readings(result)
    >>> readings.source.tolist()
    ['gravity', 'velocity', 'ankle', 'knee', 'hip', 'contralateral', 'soleus', 'gastrocnemius', \
'total']
    """
    time = result["time"].values
    work = work_table(result) if work is None else work
    hat = result["acceleration"].sel(segment="hat").transpose("time", "source", "component")
    components = [str(c) for c in hat.component.values]
    values = hat.values
    x, y = values[..., components.index("x")], values[..., components.index("y")]
    quantiles = None
    if "acceleration_quantiles" in result:
        bands = result["acceleration_quantiles"].sel(segment="hat", component="x")
        levels = bands["quantile"].values
        quantiles = (
            bands.sel(quantile=levels.min()).transpose("time", "source").values,
            bands.sel(quantile=levels.max()).transpose("time", "source").values,
        )
    sources = [str(source) for source in result.source.values]
    half_frame = 0.5 * float(np.median(np.diff(time))) if time.size > 1 else 0.0
    cycles = gait_cycles(np.asarray(result.attrs.get("heel_strikes", []), dtype=float))
    stance_work = work[work["phase"] == "stance"].set_index(["stance", "source", "part"])["work"]
    rows = []
    for number, (first, last) in enumerate(stance_frames(result), start=1):
        frames = np.arange(first, last)
        times = time[frames]
        cycle = next(
            ((a, b) for a, b in cycles if a - half_frame <= times[0] < b), (np.nan, np.nan)
        )
        for i, source in enumerate(sources):
            forward = x[frames, i]
            peak, peak_at = _extreme(forward, times, True)
            forward_start = forward_end = q05 = q95 = float("nan")
            if peak > 0:
                k = int(np.flatnonzero(times == peak_at)[0])
                positive = np.concatenate([[False], forward > 0, [False]])
                begin = np.flatnonzero(~positive[: k + 1])[-1]  # index in positive: frame k-…
                stop = k + 1 + np.flatnonzero(~positive[k + 1 :])[0]
                forward_start, forward_end = float(times[begin]), float(times[stop - 2])
                if quantiles is not None:
                    q05 = float(quantiles[0][frames[k], i])
                    q95 = float(quantiles[1][frames[k], i])
            backward = _extreme(forward, times, False)
            up = _extreme(y[frames, i], times, True)
            down = _extreme(y[frames, i], times, False)

            def done(part: str, number: int = number, source: str = source) -> float:
                return float(stance_work.get((number, source, part), np.nan))

            rows.append(
                (
                    number,
                    float(times[0]),
                    float(times[-1]),
                    float(cycle[0]),
                    float(cycle[1]),
                    source,
                    forward_start,
                    forward_end,
                    peak,
                    peak_at,
                    *backward,
                    *up,
                    *down,
                    q05,
                    q95,
                    done("hat_horizontal"),
                    done("hat_vertical"),
                    done("leg"),
                )
            )
    return pd.DataFrame(rows, columns=list(READING_COLUMNS))
