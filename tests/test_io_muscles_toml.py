"""The muscle TOML reader."""

import pytest

from inducedgait import ModelError
from inducedgait.io.muscles_toml import read_muscles


def write(tmp_path, text):
    path = tmp_path / "muscles.toml"
    path.write_text(text)
    return path


def test_reads_constant_and_polynomial_arms_shares_and_force_columns(tmp_path):
    path = write(
        tmp_path,
        """
[muscles.gastrocnemius]
moment_arms = { ankle = -0.05, knee = -0.025 }
share = { ankle = 0.5 }
[muscles.vasti]
moment_arms = { knee = [0.045, 0.0, -0.01] }
force = "f_vasti"
""",
    )
    gastrocnemius, vasti = read_muscles(path)
    assert gastrocnemius.moment_arms == {"ankle": (-0.05,), "knee": (-0.025,)}
    assert gastrocnemius.share == ("ankle", 0.5)
    assert vasti.moment_arms["knee"] == (0.045, 0.0, -0.01) and vasti.force == "f_vasti"


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("[muscles.a]\nmoment_arms = {ankle = -0.05}\n", "muscles.a"),
        ("[muscles.a]\nmoment_arms = {ankle = 'x'}\nforce = 'f'\n", "muscles.a.moment_arms.ankle"),
        (
            "[muscles.a]\nmoment_arms = {ankle = -0.05}\nshare = {ankle = 0.5, knee = 0.5}\n",
            "muscles.a.share",
        ),
        ("[muscles.a]\nmoment_arms = {ankle = -0.05}\nforce = 3\n", "muscles.a.force"),
        ("[muscles.a]\nmoment_arm = {ankle = -0.05}\nforce = 'f'\n", "muscles.a"),
        ("gravity = 9.81\n", "muscles"),
    ],
)
def test_bad_muscle_files_name_the_key(tmp_path, text, key):
    with pytest.raises(ModelError) as info:
        read_muscles(write(tmp_path, text))
    assert info.value.key == key
    assert info.value.file == str(tmp_path / "muscles.toml")
