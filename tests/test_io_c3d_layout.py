"""Header and parameters that disagree on a C3D frame's layout: the file's size decides.

A frame holds ``POINT:USED × 4`` point values and ``ANALOG:USED × samples per frame`` analog
values by the parameters, ``n_points × 4 + n_analog`` by the header (words 2 and 3). The C3D
library trusts the parameters; where only the header's layout fills the file's data section
(padded to a 512-byte block or not), the reader reads it that way and says so. Each file here is
a copy, damaged in its parameters only, of a file that ezc3d reads right (one the tests write,
or the collection's PC and DEC encodings of one trial): what the copy reads must equal what the
original reads.
"""

import os
import struct
import tempfile
from pathlib import Path

import ezc3d
import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from inducedgait.io.c3d import read_c3d_lab
from inducedgait.io.c3d_check import check_c3d_structure, read_c3d_apart

from .test_io_c3d import write_walker
from .test_io_c3d_check import entry

BTK = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "btk-samples"


def _written(tmp_path: Path) -> bytes:
    path = tmp_path / "walk.c3d"
    write_walker(path)
    return path.read_bytes()


def _with_value(data: bytes, group: str, name: str, value: int) -> bytes:
    """The file with an int16 scalar parameter set to `value` in place."""
    at = entry(data, group, name)
    length = abs(struct.unpack_from("b", data, at)[0])
    cursor = at + 2 + length + 2
    assert data[cursor] == 2, "an int16 parameter"
    cursor += 2 + data[cursor + 1]  # type, dimension count, dimensions
    copy = bytearray(data)
    struct.pack_into("<h", copy, cursor, value)
    return bytes(copy)


def _without(data: bytes, group: str, name: str) -> bytes:
    """The file with a parameter renamed (its last letter X): to the library it is missing."""
    at = entry(data, group, name)
    copy = bytearray(data)
    copy[at + 2 + len(name) - 1] = ord("X")
    return bytes(copy)


def _same_reading(original: Path, damaged: Path) -> list[str]:
    """Assert both files read the same points and plates; return the damaged one's notes."""
    markers, plates, _ = read_c3d_lab(original)
    other, other_plates, _ = read_c3d_lab(damaged)
    assert other.labels == markers.labels
    assert_array_equal(np.isnan(other.positions), np.isnan(markers.positions))
    # The same bytes read the same way: equal to the last bit.
    assert_allclose(other.positions, markers.positions, rtol=0, atol=0)
    assert len(other_plates) == len(plates) > 0
    for plate, expected in zip(other_plates, plates, strict=True):
        assert_allclose(plate.force, expected.force, rtol=0, atol=0)
        assert_allclose(plate.time, expected.time, rtol=0, atol=0)
    return list(other.notes)


def _library_reads_it_shifted(damaged: Path, original: Path) -> None:
    """The damage is real: ezc3d alone reads other points from the copy."""
    wrong = ezc3d.c3d(str(damaged))["data"]["points"]
    right = ezc3d.c3d(str(original))["data"]["points"]
    assert wrong.shape == right.shape
    assert not np.allclose(np.nan_to_num(wrong), np.nan_to_num(right))


@pytest.mark.parametrize(
    ("damage", "given"),
    [
        (lambda data: _with_value(data, "ANALOG", "USED", 0), "ANALOG:USED 12"),
        (lambda data: _without(data, "ANALOG", "RATE"), "ANALOG:RATE 1000"),
    ],
    ids=["ANALOG:USED 0", "ANALOG:RATE missing"],
)
def test_the_header_s_layout_that_fits_the_file_is_read(tmp_path, damage, given):
    data = _written(tmp_path)
    original = tmp_path / "walk.c3d"
    damaged = tmp_path / "damaged.c3d"
    damaged.write_bytes(damage(data))
    _library_reads_it_shifted(damaged, original)
    notes = _same_reading(original, damaged)
    said = [note for note in notes if "the file's data section has" in note]
    assert len(said) == 1, notes
    assert "read with the header's, which fit" in said[0]
    assert f"({given} given to the C3D library in a temporary copy of the file)" in said[0]


def test_points_the_parameters_leave_out_are_read_by_the_header(tmp_path):
    data = _written(tmp_path)
    original = tmp_path / "walk.c3d"
    damaged = tmp_path / "damaged.c3d"
    damaged.write_bytes(_with_value(data, "POINT", "USED", 0))
    notes = _same_reading(original, damaged)
    assert any("POINT:USED 12 given to the C3D library" in note for note in notes), notes


def _filled(tmp_path: Path) -> Path:
    """The written file with a text parameter that leaves 4 bytes before the data: an inserted
    parameter moves the data by a block."""
    written = tmp_path / "walk.c3d"
    write_walker(written)

    def room(n_texts: int) -> int:
        c3d = ezc3d.c3d(str(written))
        c3d.add_parameter("FILL", "TEXT", ["xy"] * n_texts)
        c3d.write(str(tmp_path / "filled.c3d"))
        layout = check_c3d_structure(tmp_path / "filled.c3d")
        return (layout.data_start - 1) * 512 - layout.parameters_end

    assert room(1 + (room(1) - 4) // 2) == 4
    return tmp_path / "filled.c3d"


def test_a_parameter_without_room_before_the_data_moves_them_by_a_block(tmp_path):
    original = _filled(tmp_path)
    damaged = tmp_path / "damaged.c3d"
    damaged.write_bytes(_without(original.read_bytes(), "ANALOG", "RATE"))
    notes = _same_reading(original, damaged)
    assert any("ANALOG:RATE 1000 given to the C3D library" in note for note in notes), notes


def test_the_temporary_copy_is_removed(tmp_path, monkeypatch):
    data = _written(tmp_path)
    damaged = tmp_path / "damaged.c3d"
    damaged.write_bytes(_without(data, "ANALOG", "RATE"))
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    markers, _, _ = read_c3d_lab(damaged)
    assert any("temporary copy" in note for note in markers.notes)
    assert os.listdir(scratch) == []


def test_without_a_writable_temporary_folder_the_library_s_reading_stands(tmp_path, monkeypatch):
    data = _written(tmp_path)
    damaged = tmp_path / "damaged.c3d"
    damaged.write_bytes(_without(data, "ANALOG", "RATE"))

    def refused(*args, **kwargs):
        raise PermissionError(13, "Permission denied", "/tmp")

    monkeypatch.setattr(tempfile, "mkstemp", refused)
    c3d, _ = read_c3d_apart(damaged)
    assert_array_equal(c3d["data"]["points"], ezc3d.c3d(str(damaged))["data"]["points"])
    assert any("did not read a copy with them (no temporary copy: " in n for n in c3d["notes"])


def test_where_neither_layout_fits_the_file_is_read_as_the_library_reads_it(tmp_path):
    data = _written(tmp_path)
    damaged = tmp_path / "damaged.c3d"
    # Two blocks more than either layout needs: the size decides nothing.
    damaged.write_bytes(_with_value(data, "ANALOG", "USED", 0) + bytes(1024))
    c3d, _ = read_c3d_apart(damaged)
    library = ezc3d.c3d(str(damaged))["data"]["points"]
    assert_array_equal(c3d["data"]["points"], library)
    assert any("neither fits, read as the C3D library reads" in note for note in c3d["notes"])


@pytest.mark.parametrize("name", ["pc_real.c3d", "pc_int.c3d", "Dec_real.c3d", "DEC_INT.C3D"])
def test_the_encodings_read_the_header_s_layout_alike(tmp_path, name):
    # PC and DEC, floats and integers: the inserted ANALOG:RATE is a float in the file's format.
    original = BTK / "c3d.org" / "sample02" / name
    if not original.exists():
        pytest.skip(f"shared data not found at {original}")
    damaged = tmp_path / name
    damaged.write_bytes(_without(original.read_bytes(), "ANALOG", "RATE"))
    notes = _same_reading(original, damaged)
    assert any("read with the header's, which fit" in note for note in notes), notes
