"""Other labs' files (../shared/data/btk-samples): the CI tier of benchmarks/corpus.py.

The benchmark runs ``validate`` on every file and both sides (the README's conformance table).
Here, to keep the tier short, every file is only read as ``validate`` reads it (the reader of its
suffix with default options, the C3D library in its child process): no file may crash (any
exception but :class:`~inducedgait.errors.InputError` is one), hang (the child's time limit) or be
called "not a readable C3D file" while ezc3d, asked by this test in a process of its own with its
defaults, reads it. The six encodings of one trial give the same numbers where ezc3d reads them,
and the walking trials with force plates and a marker set a lab would call standard are
analysed (those not yet are strict xfails in NOT_YET, none now).
"""

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from inducedgait.errors import InputError
from inducedgait.io import read_trial
from inducedgait.io.c3d import POINT_UNITS, read_c3d_lab
from inducedgait.io.c3d_check import read_c3d_apart

CORPUS = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "btk-samples"
FILES = (
    sorted(
        str(path.relative_to(CORPUS))
        for path in CORPUS.rglob("*")
        if path.is_file() and path.suffix.lower() in (".c3d", ".trc")
    )
    if CORPUS.is_dir()
    else []
)

#: ezc3d with its defaults on one file: prints "ok", or the error's type and message. Its memory
#: is bounded: a length byte read as signed makes it allocate 4 GB (BKINtechnologies.c3d).
_EZC3D = """
import resource
import sys
import ezc3d
resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
try:
    ezc3d.c3d(sys.argv[1])
except Exception as error:
    print(type(error).__name__, error)
else:
    print("ok")
"""

#: The walking trials of the collection with force plates under the walker and a lower-limb
#: marker set of common practice (Plug-in Gait, with a subject prefix, VSAC, Helen Hayes with
#: spaces, Motion Analysis names), chosen by looking at each file's labels, plates and motion.
#: (others/parameterOverflow.c3d is no such trial: its markers have no valid sample, only the
#: lab's model outputs.)
WALKING = (
    "PiG/PiG_Motion-FlatFoot-Full.c3d",
    "PiG/PiG_Motion-FlatFoot-Hole.c3d",
    "c3d.org/sample04/sub_labels.c3d",
    "c3d.org/sample10/type-2a.c3d",
    "c3d.org/sample10/type-4a.c3d",
    "c3d.org/sample28/dynamic.C3D",
    "c3d.org/sample28/type1.C3D",
    "others/Gait.c3d",
    "others/ADemo1_rewrite_c3d_pc_float.c3d",
)
#: Those not analysed yet, and why (each must fail: a fix makes its test say so).
NOT_YET: dict[str, str] = {}

#: One trial in every encoding: PC (Intel), DEC (VAX) and SGI (MIPS), integers and floats.
ENCODINGS = {
    "c3d.org/sample01": ("Eb015pi", "Eb015pr", "Eb015vi", "Eb015vr", "Eb015si", "Eb015sr"),
    "c3d.org/sample02": ("pc_int", "pc_real", "DEC_INT", "Dec_real", "sgi_int", "sgi_real"),
}


def _path(name: str) -> Path:
    path = CORPUS / name
    if not path.exists():
        pytest.skip(f"shared data not found at {path}")
    return path


def ezc3d_verdict(path: Path) -> str:
    """What ezc3d says of the file with its defaults, in a process of its own."""
    done = subprocess.run(
        [sys.executable, "-c", _EZC3D, str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    if done.returncode:
        return f"the process died (status {done.returncode})"
    return done.stdout.strip()


@pytest.mark.parametrize("name", FILES)
def test_no_file_crashes_hangs_or_is_called_unreadable_while_ezc3d_reads_it(name):
    path = _path(name)
    started = time.monotonic()
    try:
        read_trial(path)
    except InputError as err:
        message = str(err)
        assert "\n" not in message
        if "not a readable C3D file" in message:
            assert ezc3d_verdict(path) != "ok", message
    assert time.monotonic() - started < 60.0


@pytest.mark.parametrize("folder", sorted(ENCODINGS))
def test_the_encodings_of_one_trial_give_the_same_numbers(folder):
    names = [next(_path(folder).glob(f"{stem}.[cC]3[dD]")) for stem in ENCODINGS[folder]]
    read, refused = {}, {}
    for path in names:
        try:
            read[path.name] = (read_c3d_lab(path), read_c3d_apart(path)[0])
        except InputError as err:
            refused[path.name] = str(err)
    # The SGI files: ezc3d reads no MIPS file, and the error says what to do instead.
    for name, message in refused.items():
        assert "SGI/MIPS encoding" in message and "PC/Intel" in message, message
        assert ezc3d_verdict(CORPUS / folder / name) != "ok"
    assert len(read) == 4
    (reference, c3d_reference), *others = read.values()
    markers, plates, _ = reference
    for (other, other_plates, _), c3d in others:
        # Integers hold the coordinates to one step of POINT:SCALE (in the file's unit).
        scale = abs(float(c3d["parameters"]["POINT"]["SCALE"]["value"][0]))
        step = scale * POINT_UNITS[str(c3d["parameters"]["POINT"]["UNITS"]["value"][0]).strip()]
        assert other.labels == markers.labels
        np.testing.assert_array_equal(np.isnan(other.positions), np.isnan(markers.positions))
        np.testing.assert_allclose(other.positions, markers.positions, rtol=0, atol=1.01 * step)
        np.testing.assert_allclose(
            c3d["data"]["analogs"], c3d_reference["data"]["analogs"], rtol=1e-6, atol=1e-9
        )
        assert len(other_plates) == len(plates) > 0
        for plate, expected in zip(other_plates, plates, strict=True):
            np.testing.assert_allclose(plate.force, expected.force, rtol=1e-6, atol=1e-6)


def test_one_trial_under_two_marker_names_reads_the_same_points_and_forces():
    # sample28's dynamic.C3D (Vicon's lower-case names) and type1.C3D (4-letter names) hold one
    # trial; their parameters lack ANALOG:RATE and their data sections differ in size (no padding
    # in one), so each is read by its header's layout: the same numbers come out of both.
    markers, plates, _ = read_c3d_lab(_path("c3d.org/sample28/dynamic.C3D"))
    other, other_plates, _ = read_c3d_lab(_path("c3d.org/sample28/type1.C3D"))
    pairs = {
        "r asis": "RASI",
        "r mall": "RMALL",
        "r met": "RMET",
        "r hip": "RHIP",
        "l mall": "LMALL",
    }
    for label, name in pairs.items():
        mine = markers.positions[:, markers.labels.index(label)]
        theirs = other.positions[:, other.labels.index(name)]
        np.testing.assert_array_equal(mine, theirs)  # the same float32 values
    assert len(plates) == len(other_plates) == 1
    np.testing.assert_array_equal(plates[0].force, other_plates[0].force)
    # A person's weight on the plate (N), whatever the lab's vertical axis (here y).
    assert np.linalg.norm(plates[0].force, axis=1).max() > 500.0


@pytest.mark.parametrize(
    "name",
    [
        pytest.param(name, marks=pytest.mark.xfail(strict=True, reason=NOT_YET[name]))
        if name in NOT_YET
        else name
        for name in WALKING
    ],
)
def test_each_walking_trial_with_plates_and_a_recognisable_set_is_analysed(name, tmp_path):
    from inducedgait.cli import main

    # One side here (a full analysis each); the benchmark runs both.
    path = _path(name)
    assert main(["validate", str(path), "--side", "right", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "validation.csv").exists()


def test_every_note_numbers_frames_as_the_file_does():
    """The plates' note and the analysis' note name the same frames by the same numbers.

    In ``ADemo1_rewrite_c3d_pc_float.c3d`` (200 Hz, header first frame 1) the left foot steps
    onto the right foot's plate before the right's toe-off: the reader's plate note and the
    analysis' note on the frames left out both give them, and frame ``n`` is at ``(n − 1) / 200``.
    """
    import re

    import ezc3d

    from inducedgait import analyze

    path = _path("others/ADemo1_rewrite_c3d_pc_float.c3d")
    first = int(
        ezc3d.c3d(str(path), extract_forceplat_data=False)["header"]["points"]["first_frame"]
    )
    notes = " ".join(analyze(path, side="right").attrs["notes"])
    on_plate = re.search(
        r"both feet on the plate \(CoP between them\) in frames (\d+)–(\d+)", notes
    )
    shared = re.search(
        r"frames where the right foot is shared \(both feet are on one force plate: "
        r"frames (\d+)–(\d+); ([\d.]+)–([\d.]+) s\)",
        notes,
    )
    assert on_plate is not None and shared is not None
    assert on_plate.groups() == shared.groups()[:2]
    # ezc3d's first frame 0 is the header's 1: frame n at (n − 1) / 200 s.
    assert first == 0
    number, seconds = int(shared.group(1)), float(shared.group(3))
    assert seconds == pytest.approx((number - 1) / 200)
