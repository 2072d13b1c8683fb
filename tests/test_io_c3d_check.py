"""A damaged C3D file is one clear error, never a crash (io/c3d_check.py).

The reproducer: one flipped byte in the parameter section of the real Plug-in Gait file (byte
600, the dimension count of TRIAL:CAMERA_RATE, 0 → 255) crashed the C3D library inside our
process (exit 139), and a batch on one worker with it. Each damage below is made in a copy in
``tmp_path`` (of the shared file, or of a C3D file the tests write) and checked twice: the
structure check names it, and with the check switched off the library runs in its child process
and its crash still comes back as an error.
"""

import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import inducedgait.io.c3d_check
from inducedgait.errors import InputError
from inducedgait.io.c3d import read_c3d, read_c3d_lab
from inducedgait.io.c3d_check import C3DLayout, check_c3d_structure, read_c3d_apart, text

from .test_io_c3d import write_walker

PIG = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "pig-flatfoot" / "walk.c3d"
BTK = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "btk-samples"


def _unchecked(path):
    """A stand-in for the structure check: nothing found, nothing noted."""
    return C3DLayout(0, 0, 1, 1, 2, 0, -1.0, 100.0, "Intel")


@pytest.fixture
def flipped(tmp_path) -> Path:
    """The reproducer: a copy of the shared Plug-in Gait file with byte 600 flipped."""
    if not PIG.exists():
        pytest.skip(f"shared data not found at {PIG}")
    data = bytearray(PIG.read_bytes())
    data[600] ^= 0xFF
    path = tmp_path / "flipped.c3d"
    path.write_bytes(bytes(data))
    return path


@pytest.fixture(scope="module")
def walker(tmp_path_factory) -> bytes:
    """A C3D file with markers and two force plates, as ezc3d writes it."""
    path = tmp_path_factory.mktemp("walker") / "walk.c3d"
    write_walker(path)
    return path.read_bytes()


def entry(data: bytes, group: str, name: str | None = None) -> int:
    """Byte offset of a group's (or its parameter's) entry, walking the parameter section."""
    position = (data[0] - 1) * 512 + 4
    ids = {}
    while True:
        length = abs(struct.unpack_from("b", data, position)[0])
        gid = struct.unpack_from("b", data, position + 1)[0]
        label = data[position + 2 : position + 2 + length].decode()
        if gid < 0:
            ids[-gid] = label
            if name is None and label == group:
                return position
        elif name == label and ids.get(gid) == group:
            return position
        (step,) = struct.unpack_from("<h", data, position + 2 + length)
        position += 2 + length + step


def damaged(data: bytes, tmp_path: Path, changes: dict[int, int]) -> Path:
    copy = bytearray(data)
    for offset, value in changes.items():
        copy[offset] = value
    path = tmp_path / "damaged.c3d"
    path.write_bytes(bytes(copy))
    return path


def test_the_reproducer_is_one_error_line_and_exit_2(flipped, tmp_path):
    # In a child interpreter: if the check failed, the crash would end it, not this test run.
    out = tmp_path / "out"
    done = subprocess.run(
        [sys.executable, "-m", "inducedgait", "analyze", str(flipped), "--body-mass", "66.5"]
        + ["--out", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 2, done
    assert done.stdout == ""
    assert done.stderr == (
        f"error: {flipped}: not a readable C3D file (byte 600: parameter CAMERA_RATE claims 255 "
        "dimensions; a C3D parameter has at most 7)\n"
    )
    assert not out.exists()


def test_a_crash_the_check_misses_is_still_an_error(flipped, monkeypatch):
    monkeypatch.setattr(inducedgait.io.c3d_check, "check_c3d_structure", _unchecked)
    with pytest.raises(InputError) as caught:
        read_c3d_apart(flipped)
    assert str(caught.value) == (
        f"{flipped}: not a readable C3D file (the C3D library crashed on it (SIGSEGV); the file "
        "is damaged in a way the structure check did not catch)"
    )


def test_a_batch_with_the_reproducer_has_its_failed_row_and_goes_on(flipped, tmp_path):
    pytest.importorskip("pyarrow")
    from inducedgait.cli.batch import run_batch

    good = tmp_path / "good.c3d"
    good.write_bytes(PIG.read_bytes())
    summary = run_batch([flipped, good], tmp_path / "out", body_mass=66.5)
    assert summary["status"].tolist() == ["failed", "ok"]
    assert "byte 600: parameter CAMERA_RATE claims 255 dimensions" in summary["error"][0]
    assert (tmp_path / "out" / "combined.parquet").exists()
    assert pd.read_csv(tmp_path / "out" / "summary.csv")["status"].tolist() == ["failed", "ok"]


def test_the_check_passes_the_files_ezc3d_writes_and_the_shared_one(walker, tmp_path):
    path = tmp_path / "walk.c3d"
    path.write_bytes(walker)
    layout = check_c3d_structure(path)
    assert (layout.n_points, layout.rate, layout.processor) == (12, 100.0, "Intel")
    assert layout.value("FORCE_PLATFORM", "USED") == [2.0]
    if PIG.exists():
        pig = check_c3d_structure(PIG)
        # The header counts frames from 1: its README's 341–595 (ezc3d, from 0) are 342–596.
        assert (pig.first_frame, pig.last_frame, pig.rate) == (342, 596, 100.0)
        assert pig.value("PROCESSING", "Bodymass") == [66.5]


#: Damage (where, new byte value) and the words of its error. Offsets are found in the file.
DAMAGE = [
    ("the key", lambda d: {1: 0}, "byte 1 is 0, not the C3D key 80"),
    ("the parameter pointer", lambda d: {0: 1}, "byte 0 puts the parameters in block 1"),
    (
        "the processor",
        lambda d: {(d[0] - 1) * 512 + 3: 99},
        "byte 515: processor type 99; known: 84 Intel, 85 DEC, 86 MIPS",
    ),
    (
        "a dimension count",
        lambda d: {entry(d, "POINT", "USED") + 9: 255},
        "parameter USED claims 255 dimensions; a C3D parameter has at most 7",
    ),
    (
        "a text without dimensions",
        lambda d: {entry(d, "POINT", "UNITS") + 10: 0},
        "text parameter UNITS has no dimensions",
    ),
    (
        "dimensions beyond the file",
        lambda d: dict.fromkeys(
            range(
                entry(d, "FORCE_PLATFORM", "CORNERS") + 13,
                entry(d, "FORCE_PLATFORM", "CORNERS") + 16,
            ),
            255,
        ),
        "parameter CORNERS claims 66325500 bytes of data (dimensions [255, 255, 255]), beyond "
        "the end of the file",
    ),
    (
        "a group id 0",
        lambda d: {entry(d, "POINT", "RATE") + 1: 0},
        "entry 'RATE' has group id 0",
    ),
    (
        "a description length",
        lambda d: {entry(d, "EZC3D", "VERSION") + 19: 200},
        "VERSION's description length is 200; at most 127 (the C3D library reads the byte as "
        "signed, -56, and would allocate 4 GB for it)",
    ),
    ("the header's frame count", lambda d: {9: 0x7F}, "truncated C3D file: its header promises"),
    ("the header's data block", lambda d: {16: 1}, "the header puts the data at block 1, inside"),
    (
        "the SGI/MIPS encoding",
        lambda d: {(d[0] - 1) * 512 + 3: 86},
        "the file is in the SGI/MIPS encoding of C3D (big-endian, processor type 86), which the "
        "C3D library (ezc3d) cannot read: export the trial again as PC/Intel C3D",
    ),
]


@pytest.mark.parametrize(("what", "change", "words"), DAMAGE, ids=[d[0] for d in DAMAGE])
def test_each_damage_is_named_before_the_library_sees_it(walker, tmp_path, what, change, words):
    path = damaged(walker, tmp_path, change(walker))
    with pytest.raises(InputError) as caught:
        check_c3d_structure(path)
    assert words in str(caught.value)
    assert str(caught.value).startswith(f"{path}: ")
    with pytest.raises(InputError) as again:
        read_c3d(path)
    assert str(again.value) == str(caught.value)


@pytest.mark.parametrize(
    ("what", "change"),
    [
        ("a dimension count", lambda d: {entry(d, "POINT", "USED") + 9: 255}),
        ("a text without dimensions", lambda d: {entry(d, "POINT", "UNITS") + 10: 0}),
    ],
)
def test_the_library_crashes_on_these_and_its_child_reports_it(
    walker, tmp_path, monkeypatch, what, change
):
    # Without the check, ezc3d dies of SIGSEGV on both (measured): in its child, not here.
    monkeypatch.setattr(inducedgait.io.c3d_check, "check_c3d_structure", _unchecked)
    with pytest.raises(InputError, match=r"the C3D library crashed on it \(SIGSEGV\)"):
        read_c3d_apart(damaged(walker, tmp_path, change(walker)))


def test_only_regular_files_are_read(tmp_path):
    import os

    pipe = tmp_path / "walk.c3d"
    os.mkfifo(pipe)
    with pytest.raises(InputError, match=r"walk.c3d: is a named pipe, not a C3D file"):
        check_c3d_structure(pipe)
    with pytest.raises(InputError, match=r"is a folder, not a C3D file$"):
        check_c3d_structure(tmp_path)


def _ezc3d_here(path):
    """ezc3d in the calling process, without the structure check: the crash reaches it."""
    import faulthandler

    import ezc3d

    faulthandler.disable()  # pytest's would print the dying child's stack
    ezc3d.c3d(str(path), extract_forceplat_data=True)
    raise AssertionError("ezc3d read the flipped file; the reproducer no longer crashes it")


def test_a_batch_on_one_worker_survives_the_reproducer_crashing_its_process(
    flipped, tmp_path, monkeypatch
):
    # Both defences of the reader off: ezc3d segfaults in the process that runs the trial. The
    # batch's own process must survive it, with that trial's failed row and the next one ok.
    pytest.importorskip("pyarrow")
    import inducedgait.io.c3d
    from inducedgait.cli.batch import run_batch

    good = tmp_path / "good.c3d"
    good.write_bytes(PIG.read_bytes())
    real = inducedgait.io.c3d.read_c3d_apart

    def reader(path):
        return _ezc3d_here(path) if Path(path).name == "flipped.c3d" else real(path)

    monkeypatch.setattr(inducedgait.io.c3d, "read_c3d_apart", reader)
    summary = run_batch([flipped, good], tmp_path / "out")
    assert summary["status"].tolist() == ["failed", "ok"]
    assert summary["error"][0] == (
        "the trial could not finish: its process died of signal SIGSEGV (11)"
    )
    assert (tmp_path / "out" / "combined.parquet").exists()


def _step(data: bytes, group: str, name: str) -> int:
    """Byte offset of a parameter's next-entry pointer."""
    position = entry(data, group, name)
    return position + 2 + abs(struct.unpack_from("b", data, position)[0])


#: What the C3D manual or common practice allows, or odd but harmless: (what, change, the
#: words of its note, or None where nothing needs saying). Offsets are found in the file.
HARMLESS = [
    (
        "a name with a space (Vicon's 'Pelvis Width')",
        lambda d: {entry(d, "EZC3D", "VERSION") + 5: 32},
        None,
    ),
    (
        "a parameter of a group the file lacks",
        lambda d: {entry(d, "EZC3D", "VERSION") + 1: 99},
        "C3D parameter(s) of a group the file does not have, ignored: VERSION (group 99",
    ),
    (
        "a next-entry pointer that disagrees with the entry's length",
        lambda d: {_step(d, "POINT", "USED") + 1: 0x40},
        "the C3D library refuses the file by default (The format is not standard",
    ),
    (
        "the data start inside the counted parameter blocks",
        lambda d: {(d[0] - 1) * 512 + 2: d[(d[0] - 1) * 512 + 2] + 5},
        "inside the parameter section",
    ),
    (
        "parameters running past their section's blocks",
        lambda d: {(d[0] - 1) * 512 + 2: d[(d[0] - 1) * 512 + 2] - 1},
        "blocks their section counts (to byte",
    ),
    (
        "a parameter section counting 0 blocks",
        lambda d: {(d[0] - 1) * 512 + 2: 0},
        "the C3D parameter section counts 0 blocks",
    ),
]


@pytest.mark.parametrize(("what", "change", "words"), HARMLESS, ids=[h[0] for h in HARMLESS])
def test_what_the_format_allows_is_read_as_the_clean_file(walker, tmp_path, what, change, words):
    clean = tmp_path / "clean.c3d"
    clean.write_bytes(walker)
    path = damaged(walker, tmp_path, change(walker))
    layout = check_c3d_structure(path)
    markers, plates, _ = read_c3d_lab(path)
    reference, reference_plates, _ = read_c3d_lab(clean)
    assert markers.labels == reference.labels
    np.testing.assert_array_equal(markers.positions, reference.positions)
    assert len(plates) == len(reference_plates) == 2
    for plate, expected in zip(plates, reference_plates, strict=True):
        np.testing.assert_array_equal(plate.force, expected.force)
    new_notes = [note for note in markers.notes if note not in reference.notes]
    if words is None:
        assert new_notes == [] and layout.notes == []
    else:
        assert any(words in note for note in new_notes), new_notes


def test_a_plate_the_parameters_cannot_give_is_the_plates_error_not_an_unreadable_file(
    walker, tmp_path
):
    path = damaged(walker, tmp_path, {entry(walker, "FORCE_PLATFORM", "CHANNEL") + 15: 99})
    problem = "force plate 1 reads analog channel 99; the file has channels 1–12"
    assert check_c3d_structure(path).plate_problem == problem
    with pytest.raises(InputError) as caught:
        read_c3d(path)
    assert str(caught.value) == (
        f"{path}: force plate 1: FORCE_PLATFORM:CHANNEL gives it analog channel(s) 99; the file "
        f"has 12; ezc3d cannot extract the plates ({problem})"
    )


def test_a_file_ezc3d_refuses_both_ways_says_both(tmp_path):
    dance = BTK / "c3d.org" / "sample13" / "Dance.c3d"
    if not dance.exists():
        pytest.skip(f"shared data not found at {dance}")
    with pytest.raises(InputError) as caught:
        read_c3d_apart(dance)
    assert str(caught.value) == (
        f"{dance}: not a readable C3D file (OFFSET parameter is not an INT; read again with its "
        "ignore_bad_formatting: OFFSET parameter is not an INT)"
    )


def test_texts_are_utf8_where_they_are_else_latin1(walker, tmp_path):
    assert text("µm".encode()) == text(b"\xb5m") == "µm"
    at = walker.index(b"mm", entry(walker, "POINT", "UNITS"))
    path = damaged(walker, tmp_path, {at: 0xB5})  # "µm" in Latin-1, as older systems wrote it
    assert check_c3d_structure(path).value("POINT", "UNITS") == "µm"
    with pytest.raises(InputError) as caught:
        read_c3d(path)
    assert str(caught.value) == f"{path}: POINT:UNITS is 'µm'; known: mm, cm, m"


@pytest.mark.parametrize(
    ("name", "words"),
    [
        (
            "c3d.org/sample24/MotionMonitorC3D.c3d",
            "ANALOG:USED is 16 channels × 7 samples per frame, the C3D header says 16 analog "
            "measurements per frame",
        ),
        ("c3d.org/sample28/dynamic.C3D", None),  # 'Pelvis Width', 'Marker Diameter': Vicon's names
        ("c3d.org/sample15/FP1.C3D", "blocks their section counts (to byte"),
        ("others/ADemo1_rewrite_c3d_pc_float.c3d", "inside the parameter section"),
        ("c3d.org/sample10/TYPE-2.C3D", "of a group the file does not have, ignored: IS_STATIC"),
    ],
)
def test_real_files_the_check_refused_are_read_with_their_notes(name, words):
    path = BTK / name
    if not path.exists():
        pytest.skip(f"shared data not found at {path}")
    c3d, _ = read_c3d_apart(path)  # the reader's notes begin with these
    layout = check_c3d_structure(path)
    assert c3d["notes"][: len(layout.notes)] == layout.notes
    if words is None:
        assert any(" " in key for _, key in layout.parameters)
    else:
        assert any(words in note for note in layout.notes), layout.notes


def test_an_entry_whose_name_is_not_text_is_shown_in_hex():
    # BTK's sample of a broken parameter chain: the entry after LABELS lands mid-entry.
    path = (
        Path(__file__).resolve().parents[1]
        / ".."
        / "shared"
        / "data"
        / "btk-samples"
        / "others"
        / "badParameterOffset.c3d"
    )
    if not path.is_file():
        pytest.skip(f"shared data not found at {path}")
    with pytest.raises(InputError) as raised:
        inducedgait.io.c3d_check.check_c3d_structure(path)
    message = str(raised.value)
    assert message.isprintable(), message
    assert "name is not text (00 ff 02" in message
