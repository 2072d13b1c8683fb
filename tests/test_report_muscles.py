"""The report's muscle section: the figures, and the table's numbers those of muscles.csv."""

import re

import pytest

from inducedgait import analyze
from inducedgait.report.muscles import muscles_section
from inducedgait.results.muscles import muscles_table
from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials


@pytest.fixture(scope="module")
def result():
    right, left = walking_trials()[:2]
    return analyze(right, body_mass=WALKING_BODY_MASS, contralateral=left, muscles="lower-limb")


def test_the_section_shows_every_muscle_with_the_tables_numbers(result):
    text, files = muscles_section(result)
    assert sorted(files) == ["muscle_hat.png", "support_progression.png"]
    for muscle in result.muscle.values:
        assert f"<th>{str(muscle).replace('_', ' ')}</th>" in text
    # One definition: the vasti's row gives muscles.csv's means over the stances, per phase.
    table = muscles_table(result)
    vasti = table[table.source == "vasti"].groupby("phase", sort=False)["hat_upward"].mean()
    row = re.search(r"<tr><th>vasti</th>(.*?)</tr>", text).group(1)
    cells = re.findall(r"<td>([^<]*)</td>", row)
    assert cells[0] == f"{vasti['loading response']:+.2f}"
    assert cells[6] == f"{vasti['pre-swing']:+.2f}"


def test_no_section_without_muscles(result):
    assert muscles_section(result.drop_dims("muscle")) == ("", {})
