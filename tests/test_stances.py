"""One rule for every stance-by-stance table: which stances are complete, and why not."""

import numpy as np
import pytest
import xarray as xr

from inducedgait.results.stances import partial_stance_notes, partial_stances, stance_frames


def result_of(contact, analysed=None):
    """A result holding only what the rule reads, at 100 Hz."""
    contact = np.asarray(contact, dtype=bool)
    data = {"contact": ("time", contact)}
    if analysed is not None:
        data["analysed"] = ("time", np.asarray(analysed, dtype=bool))
    return xr.Dataset(data, coords={"time": np.arange(contact.size) / 100.0})


@pytest.mark.parametrize(
    ("contact", "analysed", "complete", "why"),
    [
        # strike and toe-off in the record, a swing frame on each side
        ([0, 1, 1, 1, 0], None, [(1, 4)], []),
        # on the ground in the first frame: its strike may be earlier
        ([1, 1, 1, 0, 0], None, [], ["began before the record"]),
        # on the ground in the last frame: its toe-off is not recorded
        ([0, 0, 1, 1, 1], None, [], ["ends after the record"]),
        ([1, 1, 1, 1, 1], None, [], ["spans the whole record"]),
        # the frame before the strike not analysed: where it began is not known
        ([0, 1, 1, 0, 0], [0, 1, 1, 1, 1], [], ["is cut by frames that are not analysed"]),
        # one of its own frames not analysed
        ([0, 1, 1, 1, 0], [1, 1, 0, 1, 1], [], ["is cut by frames that are not analysed"]),
        # two stances, the second partial
        ([0, 1, 0, 1, 1], None, [(1, 2)], ["ends after the record"]),
    ],
)
def test_a_stance_is_complete_only_with_its_strike_and_toe_off_analysed(
    contact, analysed, complete, why
):
    result = result_of(contact, analysed)
    assert stance_frames(result) == complete
    assert [reason.split(" (")[0] for _, _, reason in partial_stances(result)] == why
    assert len(partial_stance_notes(result)) == len(why)


def test_the_note_names_the_stance_by_its_times():
    (note,) = partial_stance_notes(result_of([1] * 16 + [0] * 4))
    assert note.startswith(
        "stance 0.000–0.150 s began before the record (its heel strike is not in it): not judged"
    )
