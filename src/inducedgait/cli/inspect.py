"""``inducedgait inspect FILE``: what a C3D or TRC file holds, which points fill the model.

Nothing is analysed or written: the file's points (units, valid samples), force plates, rate,
clock, subject, body mass and events are listed, then for each leg which point fills each point
of the model (``mtp, ankle, knee, hip, shoulder``, and the heel and toe that tell plates apart)
and why (:func:`~inducedgait.io.markers.select_points`). A readable file exits 0 even when a
point cannot be filled: the listing says which, and prints a marker map to fill in.
"""

from __future__ import annotations

import argparse
import textwrap
from pathlib import Path
from typing import Any

from ..core.options import DEFAULTS, Options, flag
from ..errors import InputError
from .arguments import _help, argument_type
from .common import Outcome

__all__ = ["DESCRIPTION", "HELP", "configure", "run"]

HELP = "list what a C3D or TRC file holds and which of its points fill the model"
DESCRIPTION = (
    "Read a C3D or TRC file and list its points (units, share of valid samples), force "
    "plates, rate, clock, subject, body mass and events, and for each leg which point fills "
    "the model's mtp, ankle, knee, hip and shoulder, and why (marker set, rule, labels). "
    "Writes nothing; exits 0 on a readable file even when a point is missing, and then prints "
    "a --marker-map file to fill in."
)

#: The options of the trial commands that inspect takes too.
_OPTIONS = ("marker_map", "joint_centres")
#: Width of the listing.
_WIDTH = 100


def configure(parser: argparse.ArgumentParser) -> None:
    """Add ``FILE``, ``--side`` and the trial commands' ``--marker-map`` and ``--joint-centres``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.

    Examples
    --------
    >>> parser = argparse.ArgumentParser()
    >>> configure(parser)
    >>> parser.parse_args(["walk.c3d", "--side", "left"]).side
    'left'
    """
    parser.add_argument("file", metavar="FILE", help="a C3D (.c3d) or TRC (.trc) file")
    parser.add_argument(
        "--side",
        metavar="right|left",
        type=argument_type(Options.option("side").parse),
        default=None,
        help="the leg to show (default: both)",
    )
    for option_field in Options.__dataclass_fields__.values():
        if option_field.name in _OPTIONS:
            option = option_field.metadata["option"]
            parser.add_argument(
                flag(option_field.name),
                metavar=option.metavar,
                type=argument_type(option.parse),
                default=getattr(DEFAULTS, option_field.name),
                help=_help(option_field),
            )


def run(arguments: argparse.Namespace) -> Outcome:
    """The listing of one file.

    Parameters
    ----------
    arguments : argparse.Namespace
        The parsed command line.

    Returns
    -------
    Outcome
        No tables; the listing as lines.

    Raises
    ------
    InducedGaitError
        If the file cannot be read (``main`` prints it as one line) or an option is bad.

    Examples
    --------
    >>> from inducedgait.cli import parse_arguments
    >>> run(parse_arguments(["inspect", "walk.csv"]))
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: walk.csv: inspect reads C3D (.c3d) and TRC (.trc) files
    """
    from ..io.markers import select_points

    path = arguments.file
    suffix = Path(path).suffix.lower()
    plates: tuple[Any, ...] = ()
    plate_notes: tuple[str, ...] = ()
    if suffix == ".c3d":
        from ..io.c3d import read_c3d_lab

        markers, plates, plate_notes = read_c3d_lab(path)
        kind = "C3D"
    elif suffix == ".trc":
        from ..io.opensim import read_trc

        markers = read_trc(path)
        kind = "TRC"
    else:
        raise InputError("inspect reads C3D (.c3d) and TRC (.trc) files", file=path)
    lines = [f"{path}: {kind} file", *_points(markers), *_plates(plates, plate_notes)]
    lines += _subject(markers)
    sides = (arguments.side,) if arguments.side else ("right", "left")
    for side in sides:
        selection = select_points(
            markers,
            side=side,
            marker_map=arguments.marker_map,
            joint_centres=arguments.joint_centres,
        )
        lines += _leg(selection)
    return Outcome({}, [], lines)


def _wrapped(head: str, text: str) -> list[str]:
    return textwrap.wrap(
        text, _WIDTH, initial_indent=head, subsequent_indent="    ", break_on_hyphens=False
    ) or [head.rstrip()]


def _points(markers: Any) -> list[str]:
    """The points: how many, rate, clock, units, each one's share of valid samples."""
    import numpy as np

    from ..io.gaps import missing_samples

    n_frames = markers.n_frames
    valid = (~missing_samples(markers.positions)).mean(axis=0) if n_frames else np.zeros(0)
    step = float(np.median(np.diff(markers.time))) if n_frames > 1 else float("nan")
    rate = f"{1.0 / step:.6g} Hz" if np.isfinite(step) and step > 0 else "rate unknown"
    with_data = [i for i, share in enumerate(valid) if share > 0]
    empty = [markers.labels[i] for i, share in enumerate(valid) if share == 0]
    lines = [
        f"frames: {n_frames} at {rate}, {markers.time[0]:.6g}–{markers.time[-1]:.6g} s on the "
        "file's clock"
        if n_frames
        else "frames: none"
    ]
    lines += [f"note: {note}" for note in markers.notes if not note.startswith("the file's subj")]
    shares = ", ".join(
        f"{markers.labels[i]} {100 * valid[i]:.0f} %" if valid[i] < 0.995 else markers.labels[i]
        for i in with_data
    )
    lines += _wrapped(
        f"points: {len(markers.labels)}, {len(with_data)} with data (units: m; "
        "share of valid samples where below 100 %): ",
        shares or "none",
    )
    if empty:
        lines += _wrapped("points without a valid sample: ", ", ".join(empty))
    return lines


def _plates(plates: tuple[Any, ...], notes: tuple[str, ...]) -> list[str]:
    """The usable force plates: rate, largest force, loaded time."""
    import numpy as np

    lines = []
    for plate in plates:
        magnitude = np.linalg.norm(plate.force, axis=1)
        if plate.n_samples < 2:
            lines.append(f"{plate.name}: {plate.n_samples} samples")
            continue
        step = float(np.median(np.diff(plate.time)))
        loaded = magnitude > DEFAULTS.contact_threshold
        lines.append(
            f"{plate.name}: {plate.n_samples} samples at {1.0 / step:.6g} Hz, largest force "
            f"{np.nanmax(magnitude):.0f} N, loaded (> {DEFAULTS.contact_threshold:g} N) "
            f"{loaded.sum() * step:.2f} s"
        )
    if not plates:
        lines.append("force plates: none usable")
    return lines + [f"note: {note}" for note in notes]


def _subject(markers: Any) -> list[str]:
    """Subject (label prefixes), body mass and height with their source, events."""
    import numpy as np

    prefixes = sorted({label.rsplit(":", 1)[0] for label in markers.labels if ":" in label})
    lines = [
        f"subject: {', '.join(prefixes)} (the labels' prefix)"
        if prefixes
        else "subject: not named in the labels"
    ]
    said = [note for note in markers.notes if note.startswith("the file's subject")]
    if markers.body_mass is not None:
        lines.append(f"body mass: {markers.body_mass:.4g} kg ({'; '.join(said) or 'the file'})")
    else:
        lines.append("body mass: not in the file (PROCESSING:Bodymass missing or 0)")
    if markers.height is not None:
        lines.append(f"height: {markers.height:.4g} m")
    if markers.events:
        first, last = float(markers.time[0]), float(markers.time[-1])
        step = float(np.median(np.diff(markers.time))) if markers.time.size > 1 else 0.0
        outside = 0
        for side, kinds in markers.events.items():
            listed = []
            for kind, times in kinds.items():
                if not len(times):
                    continue
                marked = []
                for time in times:
                    out = not first - step / 2 <= time <= last + step / 2
                    outside += out
                    marked.append(f"{time:.3f}" + (" (outside)" if out else ""))
                listed.append(f"{kind.replace('_', ' ')} {', '.join(marked)} s")
            lines.append(f"events, {side}: {'; '.join(listed) or 'none'}")
        if outside:
            lines.append(
                f"note: {outside} of the file's events lie outside its clock ({first:.6g}–"
                f"{last:.6g} s): the analysis leaves them out and checks the rest against the "
                "plates and the kinematics"
            )
    else:
        lines.append("events: none in the file")
    return lines


def _leg(selection: Any) -> list[str]:
    """Which point fills each point of one leg, and why; what is missing and a map to fill."""
    from ..io.markers import inline_snippet
    from ..io.trial import POINTS

    lines = [f"{selection.side} leg:"]
    for point in (*POINTS, "heel", "toe"):
        entry = selection.chosen.get(point, selection.optional.get((selection.side, point)))
        if entry is None and point in ("heel", "toe"):
            where = "behind the ankle" if point == "heel" else "ahead of the mtp"
            lines.append(f"  {point:<8} : none (placed {where} to tell the plates apart)")
            continue
        if entry is None:
            missing = [m for m in selection.missing if m.split(" ", 2)[1] == point]
            lines.append(f"  {point:<8} : MISSING, wanted {missing[0].split(' ', 2)[2]}")
            continue
        if entry == "harrington" and selection.pelvis:
            shown = "Harrington hip from " + ", ".join(selection.pelvis.values())
        elif entry == "pelvis" and selection.pelvis:
            shown = "placed up the pelvis' axis from " + ", ".join(selection.pelvis.values())
        else:
            shown = entry if isinstance(entry, str) else " + ".join(entry)
        why = selection.why.get(point, "")
        lines.append(f"  {point:<8} ← {shown}" + (f"  ({why})" if why else ""))
    lines += [f"  note: {note}" for note in selection.notes]
    if selection.passed:
        lines.append(
            f"  note: without a valid sample, taken as absent: {', '.join(selection.passed)}"
        )
    if selection.missing:
        lines += _wrapped(
            "  labels that look like leg and pelvis markers: ",
            ", ".join(selection.lower_limb) or "none",
        )
        lines.append('  a --marker-map file to fill in ("?": name the file\'s label):')
        lines += [f"    {line}" for line in selection.snippet.splitlines()]
        lines.append(f"  (on one line each: {inline_snippet(selection.snippet)})")
    else:
        lines.append("  every point filled")
    return lines
