"""The command line: round trip against the API, and one clear line for every bad input."""

import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from inducedgait import InputError, analyze, example_trial, tables
from inducedgait.cli import main

OUTPUTS = ("induced_accelerations.csv", "reactions.csv", "power.csv")
#: With the default muscles (the paper's pair, where the ankle moment is known), their tables.
MUSCLE_OUTPUTS = ("muscles.csv", "muscle_forces.csv", "muscle_potentials.csv")
ANALYZE_OUTPUTS = (*OUTPUTS, "work.csv", *MUSCLE_OUTPUTS)


@pytest.fixture(scope="module")
def trial_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("trial") / "squat.csv"
    example_trial().to_csv(path, index=False)
    return path


def test_analyze_writes_the_same_numbers_as_the_api(trial_file, tmp_path):
    out = tmp_path / "out"
    executable = Path(sys.executable).with_name("inducedgait")
    run = subprocess.run(
        [
            str(executable),
            "analyze",
            str(trial_file),
            "--body-mass",
            "70",
            "--cutoff",
            "8",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    assert run.stderr == ""
    assert "wrote" in run.stdout
    expected = tables(analyze(trial_file, body_mass=70.0, cutoff=8.0))
    for name in OUTPUTS:
        written = pd.read_csv(out / name)
        assert list(written.columns) == list(expected[name].columns)
        labels = [column for column in written.columns if column in ("source", "segment", "joint")]
        numbers = [column for column in written.columns if column not in labels]
        for column in labels:
            assert written[column].tolist() == expected[name][column].tolist()
        # Written with 17 significant digits: the round trip is exact.
        assert_allclose(
            written[numbers].to_numpy(), expected[name][numbers].to_numpy(), rtol=0, atol=0
        )


def test_demo_writes_its_tables(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path / "demo")]) == 0
    written = {p.name for p in (tmp_path / "demo").iterdir()}
    expected = {*ANALYZE_OUTPUTS, "walk_right.csv", "walk_left.csv", "report.html", "stick.png"}
    assert expected <= written
    printed = capsys.readouterr().out
    assert "synthetic walk" in printed and "contralateral" in printed
    # Every file written is said: the tables and the page one by one, the figures in one line.
    figures = {p.stem for p in (tmp_path / "demo").iterdir() if p.suffix in (".png", ".svg")}
    assert (
        f"wrote the report's {len(figures)} figures (PNG) in {tmp_path / 'demo'}/"
        in printed.splitlines()
    )
    sources = set(pd.read_csv(tmp_path / "demo" / "power.csv").source)
    assert {"soleus", "gastrocnemius", "contralateral", "total"} <= sources


def test_report_and_analyze_report_write_the_page(trial_file, tmp_path):
    arguments = ["--body-mass", "70", "--source", "ankle", "--out", str(tmp_path / "r")]
    assert main(["report", str(trial_file), *arguments]) == 0
    page = (tmp_path / "r" / "report.html").read_text()
    assert "<svg" in page or "data:image/png;base64" in page
    assert not (tmp_path / "r" / "power.csv").exists()
    arguments = ["--body-mass", "70", "--report", "--out", str(tmp_path / "a")]
    assert main(["analyze", str(trial_file), *arguments]) == 0
    assert {"report.html", *ANALYZE_OUTPUTS} <= {p.name for p in (tmp_path / "a").iterdir()}


def test_a_report_of_an_unknown_source_is_one_line(trial_file, tmp_path, capsys):
    out = tmp_path / "out"
    arguments = ["report", str(trial_file), "--body-mass", "70", "--source", "elbow"]
    assert main([*arguments, "--out", str(out)]) == 2
    assert "elbow" in one_error_line(capsys)
    assert not (out / "report.html").exists()


def test_analyze_writes_the_work_table(trial_file, tmp_path):
    assert main(["analyze", str(trial_file), "--body-mass", "70", "--out", str(tmp_path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(ANALYZE_OUTPUTS)
    work = pd.read_csv(tmp_path / "work.csv")
    assert work.columns.tolist() == ["stance", "phase", "start", "end", "source", "part", "work"]


def one_error_line(capsys) -> str:
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("error: ")
    assert "Traceback" not in captured.err
    return lines[0]


def edit(trial_file, tmp_path, change) -> Path:
    frame = pd.read_csv(trial_file)
    frame = change(frame)
    path = tmp_path / "bad.csv"
    frame.to_csv(path, index=False)
    return path


def set_cell(row, column, value):
    def change(frame):
        frame[column] = frame[column].astype(object) if isinstance(value, str) else frame[column]
        frame.loc[row, column] = value
        return frame

    return change


BAD_TRIALS = {
    "missing column": (lambda f: f.drop(columns=["knee_y"]), ["knee_y"]),
    "NaN in a force": (set_cell(12, "grf_y", np.nan), ["grf_y", "frame 12"]),
    "inf in a point": (set_cell(30, "mtp_y", np.inf), ["mtp_y", "frame 30"]),
    "text in a cell": (set_cell(5, "ankle_x", "abc"), ["ankle_x", "frame 5"]),
    "three frames": (lambda f: f.iloc[:3], ["4"]),
    "time going back": (set_cell(20, "time", 0.1), ["time", "frame 20"]),
    "millimetres": (
        lambda f: f.assign(
            **{
                c: f[c] * 1000
                for c in f
                if c[-2:] in ("_x", "_y") and not c.startswith(("grf", "cop"))
            }
        ),
        ["metres"],
    ),
    "stance without CoP": (set_cell(40, "cop_x", np.nan), ["cop_x", "frame 40"]),
}


@pytest.mark.parametrize("case", BAD_TRIALS)
def test_bad_trials_give_one_line_naming_file_and_place(case, trial_file, tmp_path, capsys):
    change, words = BAD_TRIALS[case]
    path = edit(trial_file, tmp_path, change)
    out = tmp_path / "out"
    assert main(["analyze", str(path), "--body-mass", "70", "--out", str(out)]) == 2
    line = one_error_line(capsys)
    for word in [path.name, *words]:
        assert word in line
    assert not out.exists() or list(out.iterdir()) == []


def test_point_gaps_in_a_given_interval_are_one_line_naming_them_all(trial_file, tmp_path, capsys):
    def holes(frame):
        frame.loc[50:61, "knee_x"] = np.nan  # 12 frames, longer than --max-gap 10
        frame.loc[100:104, "hip_y"] = np.nan  # 5 frames: filled
        frame.loc[300:304, "hip_y"] = np.nan
        frame.loc[200:215, "mtp_y"] = np.nan  # 16 frames
        return frame

    path = edit(trial_file, tmp_path, holes)
    out = tmp_path / "out"
    arguments = ["analyze", str(path), "--body-mass", "70", "--start", "0.2", "--end", "2.5"]
    assert main([*arguments, "--out", str(out)]) == 2
    line = one_error_line(capsys)
    for words in ("knee a gap of 12 frames, frames 50–61", "mtp a gap of 16 frames", "--start"):
        assert words in line
    assert "hip" not in line
    assert not out.exists() or list(out.iterdir()) == []
    # Without --start/--end the longest usable interval is analysed, and the notes say so.
    assert main(["analyze", str(path), "--body-mass", "70", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "note: trimmed to frames 216–400 (2.16–4 s), the longest interval" in printed
    assert "note: filled point gaps of at most 10 frames by cubic spline: hip frames 300–304" in (
        printed
    )


def test_a_trial_with_no_frame_analysed_is_checked_as_nothing_and_not_reported(
    trial_file, tmp_path, capsys
):
    # Without its plate the squat's foot stands unmeasured in every frame: NaN everywhere.
    path = edit(
        trial_file, tmp_path, lambda f: f.drop(columns=["grf_x", "grf_y", "cop_x", "cop_y"])
    )
    out = tmp_path / "out"
    assert main(["validate", str(path), "--body-mass", "70", "--out", str(out)]) == 0
    assert "nothing to check: no frame is analysed (see the notes)" in capsys.readouterr().out
    report = tmp_path / "report"
    assert main(["report", str(path), "--body-mass", "70", "--out", str(report)]) == 2
    assert one_error_line(capsys).endswith(
        "no frame is analysed (a foot on the ground that no "
        "plate measures alone in every frame; see the notes): "
        "nothing to report"
    )
    assert not report.exists() or list(report.iterdir()) == []


def write(tmp_path, name, text) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


GOOD_MODEL = """
[segments.foot]
mass = 1.0
com = 0.5
inertia = 0.004
[segments.shank]
mass = 3.3
com = 0.43
inertia = 0.05
[segments.thigh]
mass = 7.0
com = 0.43
inertia = 0.12
[segments.hat]
mass = 47.0
com = 0.63
inertia = 3.0
"""


@pytest.mark.parametrize(
    ("arguments", "words"),
    [
        (["analyze", "{dir}/absent.csv", "--body-mass", "70"], ["absent.csv"]),
        (["analyze", "{trial}"], ["--body-mass"]),
        (["analyze", "{trial}", "--model", "{dir}/broken.toml"], ["broken.toml"]),
        (["analyze", "{trial}", "--model", "{dir}/negative.toml"], ["segments.foot.mass"]),
        (
            ["analyze", "{trial}", "--model", "{dir}/good.toml", "--body-mass", "70"],
            ["not allowed"],
        ),
        (["analyze", "{trial}", "--body-mass", "-70"], ["--body-mass"]),
        (["analyze", "{trial}", "--body-mass", "70", "--cutoff", "fast"], ["--cutoff"]),
        (["analyze", "{trial}", "--body-mass", "70", "--cutoff", "45"], ["0.4"]),
        (["analyze", "{trial}", "--body-mass", "70", "--contact-threshold", "-5"], ["threshold"]),
        (["analyze", "{dir}/walk.xyz", "--body-mass", "70"], ["walk.xyz"]),
        (["analyze", "{trial}", "--body-mass", "70", "--uncertainty", "5"], ["--uncertainty"]),
        (
            ["analyze", "{trial}", "--body-mass", "70", "--uncertainty", "--contralateral"]
            + ["half-cycle"],
            ["--uncertainty", "one-leg"],
        ),
        (["analyze", "{trial}", "--body-mass", "70", "--seed", "-1"], ["--seed"]),
        (
            ["analyze", "{trial}", "--body-mass", "70", "--muscles", "soleus"],
            ["soleus: no such file, nor a built-in muscle set", "soleus-gastrocnemius"],
        ),
        (["frobnicate"], ["frobnicate"]),
    ],
)
def test_bad_arguments_give_one_line(arguments, words, trial_file, tmp_path, capsys):
    write(tmp_path, "broken.toml", "[segments.foot\nmass = 1")
    write(tmp_path, "negative.toml", GOOD_MODEL.replace("mass = 1.0", "mass = -1.0"))
    write(tmp_path, "good.toml", GOOD_MODEL)
    write(tmp_path, "walk.xyz", "nothing")
    out = tmp_path / "out"
    arguments = [a.format(dir=tmp_path, trial=trial_file) for a in arguments]
    if arguments[0] == "analyze":
        arguments += ["--out", str(out)]
    assert run(arguments) == 2
    line = one_error_line(capsys)
    for word in words:
        assert word in line
    assert not out.exists()


def run(arguments) -> int:
    """main()'s exit status, also where argparse exits on a usage error."""
    try:
        return main(arguments)
    except SystemExit as exit:
        return exit.code


def test_a_model_file_gives_the_same_result_as_its_values(trial_file, tmp_path, capsys):
    model = write(tmp_path, "good.toml", GOOD_MODEL)
    assert main(["analyze", str(trial_file), "--model", str(model), "--out", str(tmp_path)]) == 0
    frame = pd.read_csv(tmp_path / "power.csv")
    joints = {"gravity", "velocity", "ankle", "knee", "hip", "total"}
    assert set(frame.source) == {*joints, "soleus", "gastrocnemius"}  # the default muscles


def test_inverse_writes_joint_moments_like_the_api(trial_file, tmp_path, capsys):
    from inducedgait.analysis.pipeline import inverse
    from inducedgait.results.tables import inverse_table

    assert main(["inverse", str(trial_file), "--body-mass", "70", "--out", str(tmp_path)]) == 0
    written = pd.read_csv(tmp_path / "joint_moments.csv")
    expected = inverse_table(inverse(trial_file, body_mass=70.0))
    assert written.columns.tolist() == ["time", "joint", "moment", "fx", "fy"]
    assert written.joint.tolist() == expected.joint.tolist()
    assert_allclose(written[["moment", "fx", "fy"]], expected[["moment", "fx", "fy"]], rtol=0)


def test_inverse_without_a_force_plate_is_one_line(trial_file, tmp_path, capsys):
    path = edit(
        trial_file, tmp_path, lambda f: f.drop(columns=["grf_x", "grf_y"]).assign(contact=1)
    )
    out = tmp_path / "out"
    assert main(["inverse", str(path), "--body-mass", "70", "--out", str(out)]) == 2
    assert "grf_x" in one_error_line(capsys)
    assert not out.exists()


@pytest.fixture(scope="module")
def walk_files(tmp_path_factory):
    """The synthetic walk of one stride: the right leg's file and the left's."""
    from inducedgait.synthetic.walking import walking_trials

    folder = tmp_path_factory.mktemp("walk")
    for side, table in zip(("right", "left"), walking_trials(strides=1), strict=True):
        table.to_csv(folder / f"walk_{side}.csv", index=False)
    return folder / "walk_right.csv", folder / "walk_left.csv"


def test_validate_prints_the_summary_and_writes_both_tables(walk_files, tmp_path, capsys):
    right, left = walk_files
    arguments = ["validate", str(right), "--body-mass", "70", "--cutoff", "none"]
    arguments += ["--contralateral", str(left)]
    arguments += ["--muscles", "none"]  # the five checks of the joint moments alone
    assert main([*arguments, "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out.splitlines()
    # The walk's right heel strikes at 0 s and its toe leaves at 60 % of 1.1 s: the force
    # crosses 20 N one frame (10 ms) after the one and before the other.
    (stance,) = [line for line in printed if line.startswith("stance 1:")]
    assert stance == "stance 1: 0.010–0.650 s, 65 frames"
    (vertical,) = [line for line in printed if "GRF vertical (N)" in line]
    # stance, first 100 ms RMS and max, after 100 ms RMS, max and when, limit, result
    assert vertical.split()[-2:] == ["10", "pass"] and vertical.split()[-3] == "<"
    (overall,) = [line for line in printed if line.startswith("overall: ")]
    assert " of 5 checks " in overall
    assert any(line.startswith("  weld: ") for line in printed)
    table = pd.read_csv(tmp_path / "validation.csv")
    assert table.columns.tolist() == [
        "time",
        "grf_x_measured",
        "grf_y_measured",
        "grf_x_model",
        "grf_y_model",
        "p_muscle",
        "p_segments",
    ]
    # The model's GRF is the measured one within the paper's 10 N where it is judged.
    judged = (table.time >= 0.11) & (table.time <= 0.65)
    assert_allclose(table.grf_y_model[judged], table.grf_y_measured[judged], atol=10.0)
    summary = pd.read_csv(tmp_path / "validation_summary.csv", keep_default_na=False)
    assert set(summary.contact) == {"cop", "ankle", "mtp", "weld", "rolling"}
    balance = pd.read_csv(tmp_path / "power_balance.csv")
    assert balance.columns.tolist() == ["time", "source", "p_source", "p_segments"]
    # the printed numbers are the CSV's, rounded to 0.1 N
    row = summary[(summary.contact == "cop") & (summary.check == "grf_y")]
    row = row[row.window == "after 100 ms"].iloc[0]
    assert vertical.split()[-6:-3] == [f"{row.rms:.1f}", f"{row['max']:.1f}", f"{row.max_at:.3f}"]


def test_validate_judges_no_stance_cut_by_the_record_and_says_so(trial_file, tmp_path, capsys):
    # The squat holds its foot down throughout: neither heel strike nor toe off is recorded.
    arguments = ["validate", str(trial_file), "--body-mass", "70", "--out", str(tmp_path)]
    assert main(arguments) == 0
    printed = capsys.readouterr().out.splitlines()
    assert not [line for line in printed if line.startswith("stance 1:")]
    assert (
        "note: stance 0.000–4.000 s spans the whole record (neither its heel strike nor its "
        "toe-off is in it): not judged (a partial stance is left out of the checks, work.csv "
        "and the counts of stances)"
    ) in printed
    assert any(line.startswith("overall: nothing to judge — ") for line in printed)


def test_a_contralateral_trial_with_other_frames_is_one_line(trial_file, tmp_path, capsys):
    other = edit(trial_file, tmp_path, lambda f: f.iloc[::2])  # 50 Hz against 100 Hz
    out = tmp_path / "out"
    arguments = ["analyze", str(trial_file), "--body-mass", "70", "--contralateral", str(other)]
    assert main([*arguments, "--out", str(out)]) == 2
    line = one_error_line(capsys)
    assert "bad.csv" in line and "time" in line
    assert not out.exists()


def test_normalise_without_a_gait_cycle_is_one_line(trial_file, tmp_path, capsys):
    out = tmp_path / "out"
    arguments = ["analyze", str(trial_file), "--body-mass", "70", "--normalise"]
    assert main([*arguments, "--out", str(out)]) == 2
    assert "gait cycle" in one_error_line(capsys)
    assert not out.exists()


def test_start_and_end_choose_the_frames(trial_file, tmp_path):
    arguments = ["analyze", str(trial_file), "--body-mass", "70", "--start", "1", "--end", "2"]
    assert main([*arguments, "--out", str(tmp_path)]) == 0
    power = pd.read_csv(tmp_path / "power.csv")
    assert (power.time.min(), power.time.max()) == (1.0, 2.0)


def test_muscles_become_sources_in_every_table(trial_file, tmp_path):
    arguments = [
        "analyze",
        str(trial_file),
        "--body-mass",
        "70",
        "--muscles",
        "soleus-gastrocnemius",
    ]
    assert main([*arguments, "--out", str(tmp_path)]) == 0
    for name in OUTPUTS:
        sources = set(pd.read_csv(tmp_path / name).source)
        assert {"soleus", "gastrocnemius", "ankle", "total"} <= sources


def test_a_bad_muscle_file_is_one_line(trial_file, tmp_path, capsys):
    muscles = write(tmp_path, "m.toml", "[muscles.a]\nmoment_arms = {elbow = 0.03}\nforce = 'f'\n")
    out = tmp_path / "out"
    arguments = ["analyze", str(trial_file), "--body-mass", "70", "--muscles", str(muscles)]
    assert main([*arguments, "--out", str(out)]) == 2
    assert "elbow" in one_error_line(capsys)
    assert not out.exists()


def test_a_c3d_with_both_legs_analyses_one_with_the_other_as_contralateral(tmp_path, capsys):
    from .test_io_c3d import write_walker

    path = tmp_path / "walk.c3d"
    write_walker(path)
    arguments = [
        "analyze",
        str(path),
        "--body-mass",
        "70",
        "--side",
        "left",
        "--contralateral",
        "other-side",
        "--max-gap",
        "10",
        "--out",
        str(tmp_path / "o"),
    ]
    assert main(arguments) == 0
    printed = capsys.readouterr().out
    assert "converted to m" in printed and "contralateral" in printed
    sources = set(pd.read_csv(tmp_path / "o" / "power.csv").source)
    assert "contralateral" in sources


def test_a_c3d_without_the_mapped_labels_lists_what_it_has(tmp_path, capsys):
    from .test_io_c3d import LABELS, write_walker

    path = tmp_path / "walk.c3d"
    write_walker(path, labels=tuple(f"M{i}" for i, _ in enumerate(LABELS)))
    out = tmp_path / "out"
    assert main(["analyze", str(path), "--body-mass", "70", "--out", str(out)]) == 2
    line = one_error_line(capsys)
    assert "walk.c3d" in line and "M0" in line
    assert not out.exists()


def test_other_side_needs_a_file_with_both_legs(trial_file, tmp_path, capsys):
    arguments = ["analyze", str(trial_file), "--body-mass", "70", "--contralateral", "other-side"]
    assert main([*arguments, "--out", str(tmp_path / "o")]) == 2
    assert "other-side" in one_error_line(capsys)


@pytest.mark.parametrize(
    ("words", "message"),
    [
        (["--side", "left"], "squat.csv: side applies to .c3d and .trc files only"),
        (["--marker-map", "map.toml"], "squat.csv: marker_map applies to .c3d and .trc files only"),
        (
            ["--joint-centres", "markers"],
            "squat.csv: joint_centres applies to .c3d and .trc files only",
        ),
        (["--forces", "grf.mot"], "squat.csv: forces applies to .trc files only"),
    ],
)
def test_lab_options_for_a_table_are_one_line(trial_file, tmp_path, capsys, words, message):
    out = tmp_path / "o"
    assert main(["analyze", str(trial_file), "--body-mass", "70", *words, "--out", str(out)]) == 2
    assert one_error_line(capsys).endswith(message)
    assert not out.exists()


def test_forces_for_a_c3d_are_one_line(tmp_path, capsys):
    from .test_io_c3d import write_walker

    path = tmp_path / "walk.c3d"
    write_walker(path)
    arguments = ["analyze", str(path), "--body-mass", "70", "--forces", str(tmp_path / "g.mot")]
    assert main([*arguments, "--out", str(tmp_path / "o")]) == 2
    assert one_error_line(capsys) == f"error: {path}: forces applies to .trc files only"


def truncated_c3d(tmp_path):
    from .test_io_c3d import write_walker

    path = tmp_path / "walk.c3d"
    write_walker(path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    return path


def bad_trc(tmp_path):
    path = tmp_path / "walk.trc"
    path.write_text("not a trc file\n1\t2\t3\n")
    return path


def inch_c3d(tmp_path):
    from .test_io_c3d import write_walker

    path = tmp_path / "walk.c3d"
    write_walker(path, units="inch")
    return path


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (truncated_c3d, ["walk.c3d", "truncated"]),
        (bad_trc, ["walk.trc", "PathFileType"]),
        (inch_c3d, ["walk.c3d", "inch"]),
    ],
)
def test_bad_lab_files_give_one_line(make, words, tmp_path, capsys):
    path = make(tmp_path)
    out = tmp_path / "out"
    assert main(["analyze", str(path), "--body-mass", "70", "--out", str(out)]) == 2
    line = one_error_line(capsys)
    for word in words:
        assert word in line
    assert not out.exists()


def _warn_then(outcome):
    """A command that warns as numpy does on an overflow, then fails or succeeds."""

    def run(arguments):
        warnings.warn("overflow encountered in square", RuntimeWarning, stacklevel=1)
        if outcome is None:
            raise InputError("a wild value", file="walk.csv", column="knee_x", frame=3)
        return outcome

    return run


def test_no_library_warning_comes_before_an_error_line(tmp_path, capsys, monkeypatch):
    import inducedgait.cli.analyze
    from inducedgait.cli.common import Outcome

    monkeypatch.setattr(inducedgait.cli.analyze, "run", _warn_then(None))
    # As a command line sees warnings (the tests make them errors), and what it shows of them.
    with warnings.catch_warnings(record=True) as shown:
        warnings.simplefilter("default")
        assert main(["analyze", "walk.csv", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err == "error: walk.csv: column knee_x, frame 3: a wild value\n"
    assert shown == []
    # After a success the warning is shown as Python would.
    monkeypatch.setattr(inducedgait.cli.analyze, "run", _warn_then(Outcome({}, [], ["done"])))
    with warnings.catch_warnings(record=True) as shown:
        warnings.simplefilter("default")
        assert main(["analyze", "walk.csv", "--out", str(tmp_path)]) == 0
    assert [str(warning.message) for warning in shown] == ["overflow encountered in square"]
    assert capsys.readouterr().out == "done\n"


def test_analyze_with_uncertainty_writes_bands_sensitivity_and_contact_models(
    trial_file, tmp_path, capsys
):
    out = tmp_path / "out"
    arguments = ["analyze", str(trial_file), "--body-mass", "70", "--uncertainty", "20"]
    assert main([*arguments, "--seed", "2", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "note: uncertainty: 20 versions of the inputs (seed 2)" in printed
    written = {path.name for path in out.iterdir()}
    assert written == {*ANALYZE_OUTPUTS, "sensitivity.csv", "contact_models.csv"}
    expected = tables(analyze(trial_file, body_mass=70.0, uncertainty=20, seed=2))
    for name in (*OUTPUTS, "sensitivity.csv"):
        table = pd.read_csv(out / name)
        assert list(table.columns) == list(expected[name].columns)
    accelerations = pd.read_csv(out / "induced_accelerations.csv")
    assert_allclose(accelerations["ax_q95"], expected["induced_accelerations.csv"]["ax_q95"])


def help_text(*command) -> str:
    """What ``inducedgait [COMMAND] --help`` prints."""
    import contextlib
    import io

    printed = io.StringIO()
    with contextlib.redirect_stdout(printed), pytest.raises(SystemExit):
        main([*command, "--help"])
    return printed.getvalue()


def test_version_says_which_inducedgait(capsys):
    from importlib import metadata

    with pytest.raises(SystemExit) as exit:
        main(["--version"])
    assert exit.value.code == 0
    assert capsys.readouterr().out.strip() == f"inducedgait {metadata.version('inducedgait')}"


@pytest.mark.parametrize("command", ["analyze", "inverse", "validate", "report", "batch"])
def test_every_options_help_stands_on_its_own_with_unit_and_default(command):
    import re

    from inducedgait.core.options import Options, flag, option_fields

    text = help_text(command)
    assert "DESIGN" not in text and "§" not in text
    # Each entry starts with its flag, indented by two spaces; its help may wrap below it.
    entries = {}
    for block in re.split(r"\n(?=  -)", text):
        words = " ".join(block.split())
        entries[words.split()[0].rstrip(",")] = words
    for option_field in option_fields(command):
        entry = entries[flag(option_field.name)]
        assert "default" in entry, entry
        unit = Options.option(option_field.name).unit
        if unit:
            assert f" {unit}" in entry, entry


def test_report_flags_take_several_sources_and_the_instants(tmp_path, capsys):
    from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials

    right, left = walking_trials()
    right.to_csv(tmp_path / "right.csv", index=False)
    left.to_csv(tmp_path / "left.csv", index=False)
    arguments = [
        "analyze",
        str(tmp_path / "right.csv"),
        "--body-mass",
        str(WALKING_BODY_MASS),
        "--contralateral",
        str(tmp_path / "left.csv"),
        "--report",
        "--source",
        "gravity,knee",
        "--instants=10,30,50",
        "--out",
        str(tmp_path / "out"),
    ]
    assert main(arguments) == 0
    page = (tmp_path / "out" / "report.html").read_text()
    assert "<th>stick figures</th><td>gravity, knee</td>" in page
    assert "instants at 10, 30, 50 % of the gait cycle" in page
    assert '<option value="gravity" selected>' in page  # the animation starts with the first
    bad = [*arguments[:-2], "--instants", "10,x", "--out", str(tmp_path / "bad")]
    assert run(bad) == 2
    assert "percentages" in one_error_line(capsys)
    assert not (tmp_path / "bad").exists()


@pytest.mark.parametrize(
    ("words", "name", "value"),
    [
        (["--belt-speed", "-1.1"], "belt_speed", -1.1),
        (["--belt-speed=-1.1"], "belt_speed", -1.1),
        (["--start", "-0.5"], "start", -0.5),
        (["--progression", "-x"], "progression", "-x"),
        (["--progression=-y"], "progression", "-y"),
        (["--cutoff=8"], "cutoff", 8.0),
    ],
)
def test_values_may_follow_a_space_or_an_equals_sign_and_start_with_a_minus(words, name, value):
    from inducedgait.cli import parse_arguments

    for command in ("analyze", "validate", "report"):
        assert getattr(parse_arguments([command, "walk.c3d", *words]), name) == value
    assert getattr(parse_arguments(["batch", "*.c3d", "--out", "o", *words]), name) == value


def test_a_missing_value_is_still_a_usage_error(capsys):
    assert run(["analyze", "walk.csv", "--body-mass", "--cutoff", "6"]) == 2
    assert "--body-mass: expected one argument" in one_error_line(capsys)


@pytest.mark.parametrize("report", [[], ["--report"]])
def test_an_unknown_source_is_one_line_with_or_without_the_report(
    trial_file, tmp_path, capsys, report
):
    out = tmp_path / "out"
    arguments = ["analyze", str(trial_file), "--body-mass", "70", "--source", "bogus"]
    assert main([*arguments, *report, "--out", str(out)]) == 2
    line = one_error_line(capsys)
    assert line.startswith("error: unknown source 'bogus'; this result has gravity, velocity,")
    assert not out.exists()


def test_the_reports_flags_without_a_report_say_they_change_nothing(trial_file, tmp_path, capsys):
    arguments = ["analyze", str(trial_file), "--body-mass", "70", "--source", "knee"]
    assert main([*arguments, "--out", str(tmp_path / "out")]) == 0
    printed = capsys.readouterr().out.splitlines()
    assert (
        "note: --source and --instants shape the report only: without --report they change nothing"
    ) in printed


@pytest.mark.parametrize(
    ("interval", "said"),
    [
        (["--start", "1.5", "--end", "0.5"], "--start 1.5 s is after --end 0.5 s"),
        (["--start", "5"], "the interval from 5 s to the end holds 0 frames"),
        (["--end", "-1"], "the interval from the start to -1 s holds 0 frames"),
    ],
)
def test_an_empty_interval_says_why_in_words(trial_file, tmp_path, capsys, interval, said):
    out = tmp_path / "out"
    arguments = ["analyze", str(trial_file), "--body-mass", "70", *interval, "--out", str(out)]
    assert main(arguments) == 2
    line = one_error_line(capsys)
    assert said in line and "inf" not in line
    assert not out.exists()


def test_the_bare_command_prints_its_usage_and_commands(capsys):
    assert main([]) == 2
    printed = capsys.readouterr().err
    assert printed.startswith("usage: inducedgait ")
    for command in ("analyze", "inverse", "validate", "report", "inspect", "batch", "demo"):
        assert f"    {command} " in printed
