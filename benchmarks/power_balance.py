"""Why the paper's power check misses on the measured trials: every part, measured.

Run from the repository root: ``python benchmarks/power_balance.py`` (about 30 s; ``--data
DIR`` for another place of ``opensim-walk`` and ``pig-flatfoot``, default ``../shared/data``;
``--trials`` to pick some of them). Prints, per trial and leg, Markdown tables of W (power)
and N (GRF) per stance, ``RMS / max`` over the stance's frames from 100 ms after heel strike
(as ``inducedgait validate`` prints them; complete stances only, a stance cut by the record
being partial and not judged).

The power check (Hof & Otten 2005) compares the joint moments' power ``Σ M (ω_distal −
ω_proximal)`` with the power their induced accelerations deliver to the segments. Their
difference is exactly the power of the moment sources' reactions through the velocities the
model's constraints do not hold (``inducedgait.core.power``); table 1 splits it, for the
kinematics as measured and for the rigid chain fitted to them (``--kinematics``):

* **ground, vertical / horizontal**: the induced ground reaction times the velocity of the foot's
  material point at the CoP (belt frame on a treadmill), its y and x part: the foot not pivoting
  about its CoP, or that point sliding.
* **ankle, knee, hip joint**: each joint's induced force times the difference of the joint
  point's velocities on its two segments (the dataset's ``reaction_power``; zero to round-off for
  the rigid chain);
* **foot, shank, thigh, HAT length**: the joints' parts given to the segment whose length
  change makes them (the joint point's velocity by rigid motion from the segment's CoM minus the
  point's own, differentiated from its path).

Table 2 switches other causes off or corrects them (rigid kinematics) and gives the difference
that remains; table 3 puts the contact models side by side, both checks per stance: the paper's
CoP pin, the rolling CoP, and the pin at the foot's regularised pivot (the point of the foot that
moves least near the CoP: the ground's power nearly zero by construction), for both kinematics.
Default options otherwise, as a lab would run them: opensim-walk with its model files and the
other leg's table, pig-flatfoot as it comes (the file's body mass, the lab's joint centres RFOO,
RTIO, RFEO, RFEP) and once more with ``--joint-centres markers``; pig-flatfoot without the
other leg's load, whose foot stands beside the plates while the right foot strikes (with it, the
right stance would be cut and left out).
"""

from __future__ import annotations

import argparse
import time as clock
from pathlib import Path

import numpy as np

from inducedgait import analyze
from inducedgait.analysis import contralateral as other_leg
from inducedgait.analysis.legs import load_trial, prepare_leg
from inducedgait.core.induced import induced_accelerations
from inducedgait.core.kinematics import differentiate
from inducedgait.core.model import WINTER_2009, one_leg_model, winter_segments
from inducedgait.core.options import Options
from inducedgait.core.power import segment_power
from inducedgait.errors import InducedGaitError
from inducedgait.results.stances import stance_frames
from inducedgait.results.validation import AFTER_HEEL_STRIKE, power_balance_table

#: The one-leg model's joints (names, segments, points): structure only.
JOINTS = one_leg_model(winter_segments(70.0, dict.fromkeys(WINTER_2009, 0.4))).joints
MOMENTS = [joint.name for joint in JOINTS]
SEGMENTS = ("foot", "shank", "thigh", "hat")
LABELS = {"foot": "foot", "shank": "shank", "thigh": "thigh", "hat": "HAT"}
#: The pivot pin's regularisation: the pin leaves the CoP for the foot's instantaneous centre
#: where the foot turns much faster than this. Units: rad/s.
PIVOT_RATE = 1.0
#: Frames this close to the record's first or last frame are its edges. Units: s.
EDGE = 0.1


def trials(data: Path) -> dict[str, dict]:
    """Each trial leg: its file, options and the other leg's file (None: no other leg)."""
    walk, pig = data / "opensim-walk", data / "pig-flatfoot" / "walk.c3d"
    out = {}
    for side, other in (("right", "left"), ("left", "right")):
        model = "segments_opensim.toml" if side == "right" else "segments_opensim_left.toml"
        out[f"opensim-walk {side}"] = {
            "path": walk / f"{side}.csv",
            "other": walk / f"{other}.csv",
            "options": {"model": walk / model},
        }
    for side in ("right", "left"):
        for label, extra in (("lab joint centres", {}), ("markers", {"joint_centres": "markers"})):
            out[f"pig-flatfoot {side}, {label}"] = {
                "path": pig,
                "other": None,
                "options": {"side": side, **extra},
            }
    return out


def loaded(spec: dict) -> tuple:
    """The trial and the other leg's trial (None: none), read once."""
    trial = load_trial(spec["path"], Options(**spec["options"]))
    return trial, None if spec["other"] is None else load_trial(spec["other"])


def perp(vector: np.ndarray) -> np.ndarray:
    """k × vector."""
    return np.stack([-vector[..., 1], vector[..., 0]], axis=-1)


def parts(result) -> dict[str, np.ndarray]:
    """The power difference and its parts, frame by frame (module docstring). Units: W."""
    table = power_balance_table(result)
    belt = np.array([result.attrs["belt_speed"], 0.0])
    time = result.time.to_numpy()
    force = result.reaction_force.sel(source=MOMENTS).sum("source")
    com = {s: result.com.sel(segment=s).to_numpy() for s in SEGMENTS}
    velocity = {s: result.com_velocity.sel(segment=s).to_numpy() + belt for s in SEGMENTS}
    omega = {s: result.angular_velocity.sel(segment=s).to_numpy()[:, None] for s in SEGMENTS}
    out = {"difference": table.difference.to_numpy()}
    # The ground: the induced GRF times the velocity of the foot's point at the CoP.
    lever = np.nan_to_num(result.cop.to_numpy() - com["foot"])
    point = velocity["foot"] + omega["foot"] * perp(lever)
    ground = np.nan_to_num(force.sel(joint="ground").to_numpy())
    out["ground, vertical"] = ground[:, 1] * point[:, 1]
    out["ground, horizontal"] = ground[:, 0] * point[:, 0]
    # Each joint's part, exactly (the analysis's own reaction power of the moment sources).
    by_joint = result.reaction_power.sel(source=MOMENTS).sum("source")
    joints = {f"{joint.name} joint": by_joint.sel(joint=joint.name).to_numpy() for joint in JOINTS}
    # The joints: each segment's share, the joint point's rigid velocity less its own.
    for segment in SEGMENTS:
        out[f"{LABELS[segment]} length"] = np.zeros(time.size)
    for joint in JOINTS:
        position = result.point_position.sel(point=joint.point).to_numpy()
        own = differentiate(position, time) + belt
        joint_force = force.sel(joint=joint.name).to_numpy()
        for segment, sign in ((joint.proximal, 1.0), (joint.distal, -1.0)):
            rigid = velocity[segment] + omega[segment] * perp(position - com[segment])
            change = np.sum(joint_force * (rigid - own), axis=1)
            out[f"{LABELS[segment]} length"] += sign * change
    explained = sum(value for name, value in out.items() if name != "difference")
    out["(sum of the parts − difference)"] = explained - out["difference"]
    exact = out["ground, vertical"] + out["ground, horizontal"] + sum(joints.values())
    out |= joints
    out["(ground + joints − difference)"] = exact - out["difference"]
    return out


def stances(result) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """Each complete stance's label, its frames from 100 ms after heel strike and all its
    frames (a stance cut by the record is partial and not judged: results/stances.py)."""
    time = result.time.to_numpy()
    out = []
    for first, last in stance_frames(result):
        whole = np.arange(first, last)
        later = whole[time[whole] >= time[first] + AFTER_HEEL_STRIKE]
        if later.size:
            out.append((f"{time[first]:.2f}–{time[last - 1]:.2f} s", later, whole))
    return out


def figure(values: np.ndarray, frames: np.ndarray) -> str:
    """``RMS / max`` of values over frames."""
    chosen = values[frames]
    chosen = chosen[np.isfinite(chosen)]
    if not chosen.size:
        return "—"
    return f"{np.sqrt(np.mean(chosen**2)):.1f} / {np.abs(chosen).max():.0f}"


def changed(shift: np.ndarray) -> str:
    """How much an alternative moved the difference: ``identical``, ``changes ≤ x`` (W)."""
    lost = np.isnan(shift)
    if lost.all():
        return "n/a (NaN)"
    text = "identical" if np.nanmax(shift) == 0 else f"changes ≤ {np.nanmax(shift):.1g}"
    return text + (f" (NaN in {lost.sum()} frames)" if lost.any() else "")


def markdown(title: str, header: list[str], rows: list[list[str]]) -> str:
    lines = [f"**{title}**", "", "| " + " | ".join(header) + " |"]
    lines.append("|" + "|".join("---" for _ in header) + "|")
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def checks(result) -> dict[str, np.ndarray]:
    """Both checks frame by frame: the GRF's model − measured (x, y) and each moment source's
    segment power − its own power. Units: N, W."""
    error = result.reaction_force.sel(source="total", joint="ground") - result.grf_measured
    segments = (result.power_linear + result.power_angular).sel(source=MOMENTS).sum("segment")
    power = segments - result.source_power.sel(source=MOMENTS)
    return {"grf": error.to_numpy(), "power": power.transpose("time", "source").to_numpy()}


def pivot_checks(trial, other, options: dict, kinematics: str) -> dict[str, np.ndarray]:
    """Both checks with the foot pinned at its regularised pivot, the moments as measured.

    The held point moves from the CoP towards the foot's instantaneous centre (belt frame) by
    ``ω k × v / (ω² + PIVOT_RATE²)`` (v: the foot's velocity at the CoP): the point of the foot
    that moves least near the CoP, so the ground's power is nearly zero by construction. The
    joint moments stay those of inverse dynamics with the measured force at the measured CoP,
    which does not act at the pin: the GRF check says what that costs. Computed with the core
    directly (a trial with its CoP moved there would fail the CoP's height check).
    """
    settings = Options(**{**options, "kinematics": kinematics})
    leg = prepare_leg(trial, settings)
    k, body = leg.kinematics, leg.body
    moments, _ = leg.joint_moments()
    belt = np.array([leg.belt_speed(None)[0], 0.0])
    external = {}
    if other is not None:
        external["contralateral"] = other_leg.hip_load(leg, prepare_leg(other, settings))
    cop = leg.contact_position[:, 0]
    omega = k.omega[:, :1]
    point = k.com_velocity[:, 0] + belt + omega * perp(cop - k.com[:, 0])
    held = (cop + omega * perp(point) / (omega**2 + PIVOT_RATE**2))[:, None]
    active = leg.active[:, None]
    induced = induced_accelerations(
        body, k.com, k.omega, k.joint_position, held, active, moments, external
    )
    p_linear, p_angular = segment_power(
        body.mass,
        body.inertia,
        induced.acceleration,
        induced.angular_acceleration,
        k.com_velocity + belt,
        k.omega,
    )
    sources = list(induced.sources)
    index = body.segment_index
    power = np.stack(
        [
            (p_linear + p_angular)[:, sources.index(joint.name)].sum(axis=-1)
            - moments[:, j] * (k.omega[:, index[joint.distal]] - k.omega[:, index[joint.proximal]])
            for j, joint in enumerate(body.joints)
        ],
        axis=1,
    )
    grf = induced.force[:, sources.index("total"), -1] - np.nan_to_num(leg.trial.grf)
    unjudged = ~leg.measured
    power[unjudged], grf[unjudged] = np.nan, np.nan
    return {"grf": grf, "power": power}


def worst(check: dict[str, np.ndarray], frames: np.ndarray) -> str:
    """``GRF RMS / max (N) · power RMS / max (W)``, each the worst component or source."""
    out = []
    for name in ("grf", "power"):
        values = check[name][frames]
        values = values[np.isfinite(values).all(axis=1)]
        if not values.size:
            out.append("—")
            continue
        rms = np.sqrt(np.mean(values**2, axis=0)).max()
        out.append(f"{rms:.1f} / {np.abs(values).max():.0f}")
    return " · ".join(out)


def report(label: str, spec: dict) -> str:
    trial, other = loaded(spec)
    # The trials are read: the reading options are spent.
    options = {k: v for k, v in spec["options"].items() if k not in ("side", "joint_centres")}

    def run(this=trial, **more):
        return analyze(this, **{"contralateral": other, **options, **more})

    base = run()
    columns = [(name, later) for name, later, _ in stances(base)]
    whole = [frames for _, _, frames in stances(base)]
    header = ["", *(name for name, _ in columns)]
    if not columns:
        return f"### {label}\n\nno complete stance to judge (see the notes of `validate`)\n"
    out = [f"### {label}\n"]
    notes = [note for note in base.attrs["notes"] if "treadmill" in note or "rigid" in note]
    out += [f"{note}\n" for note in notes]

    rows = []
    by_kinematics = {"rigid": base, "measured": run(kinematics="measured")}
    for kinematics in ("measured", "rigid"):
        split = parts(by_kinematics[kinematics])
        rows.append(
            [
                f"**{kinematics}**: difference (paper ≤ 20 W)",
                *(figure(split["difference"], f) for _, f in columns),
            ]
        )
        rows.append(["… over the whole stance", *(figure(split["difference"], w) for w in whole)])
        for name, values in split.items():
            if name != "difference":
                rows.append([f"part: {name}", *(figure(values, f) for _, f in columns)])
    out.append(
        markdown("1. The power check's difference and its parts (W, RMS / max)", header, rows)
    )

    difference = parts(base)["difference"]

    def remaining(result) -> list[str]:
        return [figure(parts(result)["difference"], f) for _, f in columns]

    def change(result) -> list[str]:
        shifted = np.abs(parts(result)["difference"] - difference)
        return [changed(shifted[f]) for _, f in columns]

    rows = [["as analysed (rigid)", *(figure(difference, f) for _, f in columns)]]
    try:
        rows.append(["other leg: none", *change(run(contralateral=None))])
        rows.append(["other leg: half-cycle estimate", *change(run(contralateral="half-cycle"))])
    except InducedGaitError:
        rows.append(["other leg: half-cycle estimate", *(["n/a (no gait cycle)"] * len(columns))])
    rows.append(["contact: rolling (CoP's rolling term)", *change(run(contact="rolling"))])
    rows.append(["GRF and CoP low-passed like the points", *remaining(run(filter_forces=True))])
    belt = base.attrs["belt_speed"]
    if belt:
        for speed in (belt - 0.03, belt + 0.03):
            rows.append([f"belt speed {speed:.3f} m/s", *remaining(run(belt_speed=speed))])
    for cutoff in (4.0, 8.0):
        rows.append([f"cutoff {cutoff:g} Hz", *remaining(run(cutoff=cutoff))])
    time = base.time.to_numpy()
    edge = (time < time[0] + EDGE) | (time > time[-1] - EDGE)
    rows.append(
        [
            f"within {EDGE * 1000:.0f} ms of the record's ends only",
            *(figure(difference, f[edge[f]]) for _, f in columns),
        ]
    )
    rows.append(["without those frames", *(figure(difference, f[~edge[f]]) for _, f in columns)])
    out.append(
        markdown(
            "2. Causes switched off or corrected: the difference left (W, RMS / max)", header, rows
        )
    )

    rows = []
    for kinematics in ("measured", "rigid"):
        for name, check in (
            ("CoP pin (the paper's)", checks(by_kinematics[kinematics])),
            ("rolling", checks(run(contact="rolling", kinematics=kinematics))),
            (
                f"pin at the foot's pivot ({PIVOT_RATE:g} rad/s), moments as measured",
                pivot_checks(trial, other, options, kinematics),
            ),
        ):
            rows.append([f"{kinematics}, {name}", *(worst(check, f) for _, f in columns)])
    out.append(
        markdown(
            "3. The contact models, both checks: GRF model − measured (N, worst component) · "
            "power difference (W, worst source), RMS / max; paper < 10 N, ≤ 20 W",
            header,
            rows,
        )
    )
    return "\n".join(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", type=Path, default=Path("../shared/data"))
    parser.add_argument("--trials", nargs="*", help="labels (or their start) to run; default all")
    arguments = parser.parse_args()
    started = clock.perf_counter()
    for label, spec in trials(arguments.data).items():
        if arguments.trials and not any(label.startswith(t) for t in arguments.trials):
            continue
        print(report(label, spec))
    print(f"({clock.perf_counter() - started:.0f} s)")


if __name__ == "__main__":
    main()
