"""``inducedgait batch``: same numbers as ``analyze``, failure isolation, resuming, interrupting.

The cluster tests start real Dask clusters of two worker processes (one shared by the module,
given to the batch as an existing scheduler, and one that the batch starts itself).
"""

import argparse
import dataclasses
import faulthandler
import importlib.util
import json
import logging
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from inducedgait import InputError, analyze, example_trial, tables
from inducedgait.cli import main
from inducedgait.cli.batch import (
    HASH_FILE,
    REPORT_FILES,
    TrialSettings,
    add_batch_arguments,
    batch_command,
    expand,
    read_settings,
    run_batch,
    run_trial,
    trial_hash,
)
from inducedgait.io.writers import write_tables_atomic
from inducedgait.results.summary import work_table
from inducedgait.results.validation import trial_figures, validation_summary

from .test_io_c3d import LABELS, write_walker

HAS_DASK = importlib.util.find_spec("distributed") is not None
HAS_PYARROW = importlib.util.find_spec("pyarrow") is not None
needs_pyarrow = pytest.mark.skipif(
    not HAS_PYARROW, reason="pyarrow is not installed (pip install -e '.[batch]')"
)
needs_dask = pytest.mark.skipif(
    not (HAS_DASK and HAS_PYARROW),
    reason="dask[distributed] or pyarrow is not installed (pip install -e '.[batch]')",
)
#: What ``inducedgait analyze`` writes.
OUTPUTS = ("induced_accelerations.csv", "reactions.csv", "power.csv", "work.csv")


def write_trials(folder: Path, n: int, *, stem: str = "squat") -> list[Path]:
    """n short squats, each a little longer than the last (so every one differs).

    Two squats in 2 s or more at 50 Hz (about 100 frames): faster ones would put the centre of
    pressure off the foot (0.84 m at 1 s), which the plausibility checks refuse.
    """
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for i in range(n):
        path = folder / f"{stem}{i}.csv"
        example_trial(duration=2.0 * (1.0 + 0.1 * i), rate=50.0).to_csv(path, index=False)
        paths.append(path)
    return paths


def write_walk(folder: Path) -> Path:
    """A squat with a contact column: stance from frame 30 of every 80, swing (foot free) else.

    Heel strikes lie midway between frames 29|30, 109|110, 189|190: at 0.295, 1.095, 1.895 s.
    """
    table = example_trial(duration=2.0)
    table["contact"] = (np.arange(len(table)) % 80 >= 30).astype(int)
    path = folder / "walk.csv"
    table.to_csv(path, index=False)
    return path


def write_corrupt(folder: Path) -> Path:
    """A trial table with a word for a knee position: the reader refuses it, naming column and
    frame (a NaN would be a gap, filled)."""
    table = example_trial(duration=1.0)
    table["knee_x"] = table["knee_x"].astype(object)
    table.loc[12, "knee_x"] = "lost"
    path = folder / "corrupt.csv"
    table.to_csv(path, index=False)
    return path


def expected_files(trial: Path, folder: Path, **options) -> Path:
    """What ``inducedgait analyze`` writes for this trial, one trial at a time."""
    result = analyze(trial, **options)
    write_tables_atomic({**tables(result), "work.csv": work_table(result)}, folder)
    return folder


def leftovers(out: Path) -> list[str]:
    """Temporary files, and trial folders holding outputs without a hash file (incomplete)."""
    found = [str(path) for path in out.rglob("*.tmp")]
    for folder in (path for path in out.iterdir() if path.is_dir()):
        if not (folder / HASH_FILE).exists() and any(folder.iterdir()):
            found.append(f"{folder.name}/ has outputs but no hash")
    return found


@pytest.fixture(scope="module")
def cluster():
    """A local Dask cluster of two worker processes that the batch reaches by its address."""
    if not (HAS_DASK and HAS_PYARROW):
        pytest.skip("dask[distributed] or pyarrow is not installed (pip install -e '.[batch]')")
    from dask.distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",  # any free port: 8787 may be taken
            silence_logs=logging.CRITICAL,
        ) as local,
        Client(local) as client,
    ):
        yield local.scheduler_address, client


# --- finding trials and settings (no cluster) ---------------------------------------------------


def test_expand_sorts_each_pattern_skips_folders_and_repeats(tmp_path):
    for name in ("b.csv", "a.csv", "c.txt"):
        (tmp_path / name).write_text("")
    (tmp_path / "d.csv").mkdir()
    found = expand([str(tmp_path / "*.txt"), str(tmp_path / "*.csv"), str(tmp_path / "a.csv")])
    assert [path.name for path in found] == ["c.txt", "a.csv", "b.csv"]


def test_expand_refuses_a_pattern_that_matches_nothing(tmp_path):
    (tmp_path / "a.csv").write_text("")
    with pytest.raises(InputError, match=r"no trial file matches .*\*\.trc"):
        expand([str(tmp_path / "*.csv"), str(tmp_path / "*.trc")])


def test_settings_tables_in_csv_and_toml_say_the_same(tmp_path):
    (tmp_path / "s.csv").write_text(
        "trial,body_mass,model,side,marker_map,forces,contralateral,belt_speed\n"
        "walk01.csv,72.5,,,,,left01.csv,1.2\n"
        "walk02.csv,,models/s2.toml,,,,half-cycle,\n"
        "walk03.trc,60,,left,maps/s3.toml,walk03_grf.mot,other-side,\n"
    )
    (tmp_path / "s.toml").write_text(
        '["walk01.csv"]\nbody_mass = 72.5\ncontralateral = "left01.csv"\nbelt_speed = 1.2\n'
        '["walk02.csv"]\nmodel = "models/s2.toml"\ncontralateral = "half-cycle"\n'
        '["walk03.trc"]\nbody_mass = 60\nside = "left"\nmarker_map = "maps/s3.toml"\n'
        'forces = "walk03_grf.mot"\ncontralateral = "other-side"\n'
    )
    expected = {
        "walk01.csv": {
            "body_mass": 72.5,
            "contralateral": tmp_path / "left01.csv",
            "belt_speed": 1.2,
        },
        "walk02.csv": {"model": tmp_path / "models" / "s2.toml", "contralateral": "half-cycle"},
        "walk03.trc": {
            "body_mass": 60.0,
            "side": "left",
            "marker_map": tmp_path / "maps" / "s3.toml",
            "forces": tmp_path / "walk03_grf.mot",
            "contralateral": "other-side",
        },
    }
    assert read_settings(tmp_path / "s.csv") == expected
    assert read_settings(tmp_path / "s.toml") == expected


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("s.csv", "trial,bodymass\nwalk01.csv,70\n", "unknown column 'bodymass'"),
        ("s.toml", '["walk01.csv"]\nleg = "left"\n', "key walk01.csv.leg: unknown setting"),
        ("s.toml", '["walk01.c3d"]\nside = "up"\n', "key walk01.c3d.side: expected right or left"),
        ("s.csv", "trial,side\nwalk01.c3d,Left\n", "key walk01.c3d.side: expected right or left"),
        ("s.toml", '["walk01.c3d"]\nmarker_map = 3\n', "key walk01.c3d.marker_map: expected a"),
        ("s.toml", '["a.csv"]\ncontralateral = ""\n', "a file path or one of other-side, half"),
        ("s.csv", "trial,belt_speed\nwalk01.csv,fast\n", "key walk01.csv.belt_speed: expected a"),
        ("s.toml", '["walk01.csv"]\nbody_mass = -3\n', "positive number of kg"),
        ("s.csv", "trial,body_mass\nwalk01.csv,heavy\n", "expected a number, got 'heavy'"),
        ("s.csv", "trial,body_mass\nwalk01.csv,70\nwalk01.csv,71\n", "listed twice"),
        ("s.csv", "trial,body_mass,model\nwalk01.csv,70,m.toml\n", "model or a body mass"),
        ("s.toml", "body_mass = 70\n", "expected a table per trial"),
        ("s.txt", "", "must be a .csv or .toml"),
    ],
)
def test_bad_settings_tables_are_refused_naming_the_key(tmp_path, name, text, message):
    (tmp_path / name).write_text(text)
    with pytest.raises(InputError, match=message) as caught:
        read_settings(tmp_path / name)
    assert str(tmp_path / name) in str(caught.value)


@pytest.mark.parametrize(
    ("column", "value", "message"),
    [
        ("side", "left", "side applies to .c3d and .trc files only"),
        ("marker_map", "map.toml", "marker_map applies to .c3d and .trc files only"),
        ("forces", "walk_grf.mot", "forces applies to .trc files only"),
        ("contralateral", "other-side", "other-side needs a .c3d or .trc file with both legs"),
    ],
)
def test_lab_settings_for_a_table_stop_before_any_work(tmp_path, column, value, message):
    trials = write_trials(tmp_path / "in", 2)
    table = tmp_path / "s.csv"
    table.write_text(f"trial,{column}\nsquat1.csv,{value}\n")
    with pytest.raises(InputError, match=message) as caught:
        run_batch(trials, tmp_path / "out", body_mass=70.0, settings=table)
    assert str(caught.value).startswith(f"{table}: key squat1.csv.{column}: ")
    assert not (tmp_path / "out").exists()


def test_forces_for_a_c3d_trial_are_refused(tmp_path):
    trial = tmp_path / "walk.c3d"
    trial.write_bytes(b"")
    table = tmp_path / "s.toml"
    table.write_text('["walk.c3d"]\nforces = "walk_grf.mot"\n')
    with pytest.raises(InputError, match=r"key walk\.c3d\.forces: forces applies to \.trc files"):
        run_batch([trial], tmp_path / "out", body_mass=70.0, settings=table)


def test_every_setting_and_the_bytes_of_every_file_enter_the_hash(tmp_path):
    trial = write_trials(tmp_path, 1)[0]
    files = {
        name: tmp_path / f"{name}.file" for name in ("model", "marker_map", "forces", "static")
    }
    files |= {"contralateral": tmp_path / "other.csv", "muscles": tmp_path / "muscles.toml"}
    for path in files.values():
        path.write_text("one")
    changed = {
        **files,
        "body_mass": 71.0,
        "side": "left",
        "belt_speed": 0.5,
        "cutoff": None,
        "contact_threshold": 30.0,
        "filter_forces": True,
        "max_gap": 5,
        "joint_centres": "markers",
        "progression": "+x",
        "contact": "ankle",
        "start": 0.5,
        "end": 2.5,
        "interval": "all",
        "model_kind": "bilateral",
        "per_unit": True,
        "repair_spikes": True,
        "allow_implausible": True,
        "uncertainty": 50,
        "seed": 3,
        "kinematics": "measured",
        "reserve_moment": 10.0,
        "activation_exponent": 3.0,
        "validate": True,
        "report": True,
    }
    assert set(changed) == {field.name for field in dataclasses.fields(TrialSettings)}
    default = trial_hash(trial, TrialSettings())
    digests = {default}
    for name, value in changed.items():
        settings = TrialSettings(**{name: value})
        digests.add(trial_hash(trial, settings))
        if name in files:
            before = trial_hash(trial, settings)
            value.write_text("two")  # same name, new content
            assert trial_hash(trial, settings) != before, name
    assert len(digests) == 1 + len(changed)
    keywords = [TrialSettings(contralateral=word) for word in ("other-side", "half-cycle")]
    keywords.append(TrialSettings(muscles="soleus-gastrocnemius"))
    assert len({default, *(trial_hash(trial, settings) for settings in keywords)}) == 4


@needs_pyarrow
def test_a_settings_entry_for_a_trial_not_given_stops_before_any_work(tmp_path):
    trials = write_trials(tmp_path / "in", 1)
    (tmp_path / "s.csv").write_text("trial,body_mass\nsquat0.csv,70\nsquat9.csv,80\n")
    with pytest.raises(InputError, match=r"lists trial 'squat9\.csv', which no pattern matched"):
        run_batch(trials, tmp_path / "out", body_mass=70.0, settings=tmp_path / "s.csv")
    assert not (tmp_path / "out").exists()


def test_two_trials_with_one_stem_are_refused(tmp_path):
    first = write_trials(tmp_path / "a", 1)[0]
    second = write_trials(tmp_path / "b", 1)[0]
    with pytest.raises(InputError, match="would share the output folder squat0/"):
        run_batch([first, second], tmp_path / "out", body_mass=70.0)


# --- in this process (workers=1) ----------------------------------------------------------------


@needs_pyarrow
def test_per_trial_settings_override_the_defaults(tmp_path):
    trials = write_trials(tmp_path / "in", 2)
    (tmp_path / "s.toml").write_text('["squat1.csv"]\nbody_mass = 85.0\nbelt_speed = 0.5\n')
    out = tmp_path / "out"
    summary = run_batch(trials, out, body_mass=70.0, settings=tmp_path / "s.toml")
    assert summary["body_mass"].tolist() == [70.0, 85.0]
    for trial, options in zip(
        trials, ({"body_mass": 70.0}, {"body_mass": 85.0, "belt_speed": 0.5}), strict=True
    ):
        folder = expected_files(trial, tmp_path / "expected" / trial.stem, **options)
        for name in OUTPUTS:
            assert (out / trial.stem / name).read_bytes() == (folder / name).read_bytes()


@needs_pyarrow
def test_the_combined_dataset_is_normalised_to_each_gait_cycle(tmp_path):
    walk = write_walk(tmp_path)
    squat = write_trials(tmp_path, 1)[0]
    summary = run_batch([walk, squat], tmp_path / "out", body_mass=70.0)
    assert summary["normalised_over"].tolist() == ["gait cycle", "whole trial"]
    assert summary["n_cycles"].tolist() == [2, 0]
    combined = pd.read_parquet(tmp_path / "out" / "combined.parquet")
    assert list(combined.columns) == [
        "trial",
        "normalised_over",
        "cycle",
        "cycle_percent",
        "source",
        "quantity",
        "item",
        "value",
    ]
    for trial, (start, end), cycle in (
        ("walk", (0.295, 1.095), 0),
        ("walk", (1.095, 1.895), 1),
        ("squat0", (0.0, 2.0), 0),  # write_trials: two squats in 2 s
    ):
        result = analyze(tmp_path / f"{trial}.csv", body_mass=70.0)
        sample = start + np.arange(101) / 100 * (end - start)
        for quantity, item, values in (
            ("ay", "hat", result.acceleration.sel(source="hip", segment="hat", component="y")),
            (
                "fx",
                "ground",
                result.reaction_force.sel(source="gravity", joint="ground").sel(component="x"),
            ),
            ("p_angular", "thigh", result.power_angular.sel(source="knee", segment="thigh")),
        ):
            rows = combined[
                (combined.trial == trial)
                & (combined.cycle == cycle)
                & (combined.source == values.source.item())
                & (combined.quantity == quantity)
                & (combined["item"] == item)
            ]
            assert_allclose(rows.cycle_percent, np.arange(101.0), rtol=0, atol=1e-12)
            # Linear interpolation both ways; only the rounding of the sample times differs.
            assert_allclose(
                rows.value, np.interp(sample, result.time, values), rtol=1e-12, atol=1e-9
            )
    sources = {"walk": 8, "squat0": 8}  # with the paper's soleus and gastrocnemius by default
    cycles = {"walk": 2, "squat0": 1}
    for trial, n_sources in sources.items():
        # 101 samples × sources × (4 segments × 5 quantities + 4 joints × 2) per cycle.
        n_rows = (combined.trial == trial).sum()
        assert n_rows == 101 * n_sources * 28 * cycles[trial]


@needs_pyarrow
def test_validate_writes_the_checks_and_their_whole_trial_figures(tmp_path):
    trial = write_walk(tmp_path)
    summary = run_batch([trial], tmp_path / "out", body_mass=70.0, validate=True)
    result = analyze(trial, body_mass=70.0)
    expected = trial_figures(validation_summary(result))
    for name in ("grf_rms_x", "grf_max_x", "grf_rms_y", "grf_max_y", "power_rms", "power_max"):
        assert summary.loc[0, name] == expected[name]
    assert summary.loc[0, "checks"] == expected["checks"]
    for name in ("validation.csv", "power_balance.csv", "validation_summary.csv"):
        assert (tmp_path / "out" / trial.stem / name).is_file()


@needs_pyarrow
def test_a_rerun_redoes_only_what_changed_or_was_not_finished(tmp_path):
    trials = write_trials(tmp_path / "in", 5)
    out = tmp_path / "out"
    first = run_batch(trials, out, body_mass=70.0)
    assert first["reused"].tolist() == [False] * 5
    (out / "squat1" / HASH_FILE).unlink()  # as if killed before the hash was written
    example_trial(duration=3.0).to_csv(trials[2], index=False)  # new content, same name
    (out / "squat3" / "reactions.csv").unlink()  # an output lost since
    second = run_batch(trials, out, body_mass=70.0)
    assert second["reused"].tolist() == [True, False, False, False, True]
    assert second["n_frames"].tolist() == [101, 111, 301, 131, 141]
    # A trial that went bad is failed, and its old outputs are gone.
    write_corrupt(tmp_path).replace(trials[4])
    third = run_batch(trials, out, body_mass=70.0)
    assert third["status"].tolist() == ["ok"] * 4 + ["failed"]
    assert not (out / "squat4").exists()
    # A changed setting redoes them all, and outputs of the old settings go.
    run_batch(trials[:1], out, body_mass=71.0, validate=True)
    assert (out / "squat0" / "validation.csv").exists()
    fourth = run_batch(trials[:4], out, body_mass=71.0)
    assert fourth["reused"].tolist() == [False] * 4
    assert pd.read_csv(out / "summary.csv")["body_mass"].tolist() == [71.0] * 4
    assert not (out / "squat0" / "validation.csv").exists()


def test_outputs_a_crash_spoiled_are_found_by_their_checksums_and_redone(tmp_path):
    trials = write_trials(tmp_path / "in", 3)
    out = tmp_path / "out"
    run_batch(trials, out, body_mass=70.0)
    good = (out / "squat1" / "power.csv").read_bytes()
    # What a machine crash can leave without fsync: the name in place, the data not.
    (out / "squat1" / "power.csv").write_bytes(b"")
    spoiled = (out / "squat2" / "normalised.parquet").read_bytes()
    (out / "squat2" / "normalised.parquet").write_bytes(bytes(len(spoiled)))  # zeros, same size
    again = run_batch(trials, out, body_mass=70.0)
    assert again["reused"].tolist() == [True, False, False]
    assert (out / "squat1" / "power.csv").read_bytes() == good
    assert (out / "squat2" / "normalised.parquet").read_bytes() == spoiled


def test_batch_outputs_are_not_flushed_one_by_one(tmp_path, monkeypatch):
    import inducedgait.io.writers

    calls = []
    # Every file of the batch is written through io.writers, the one place that calls fsync.
    monkeypatch.setattr(inducedgait.io.writers.os, "fsync", calls.append)
    run_trial(write_trials(tmp_path, 1)[0], TrialSettings(body_mass=70.0), tmp_path / "out")
    assert calls == []


def interrupt_writing(monkeypatch, at: int, error: BaseException) -> None:
    """Make the at-th trial's parquet write raise, after its CSV files are in place.

    The writes are counted in a file: a batch runs each trial in a child process of its own,
    where a count kept in memory would start again at every trial.
    """
    import tempfile

    import inducedgait.cli.batch.run

    real = inducedgait.cli.batch.run.write_parquet
    counter = Path(tempfile.mkdtemp()) / "calls"
    counter.write_text("")

    def interrupted(table, target):
        with counter.open("a") as handle:
            handle.write("x")
        if len(counter.read_text()) == at:
            raise error
        real(table, target)

    monkeypatch.setattr(inducedgait.cli.batch.run, "write_parquet", interrupted)


@needs_pyarrow
@pytest.mark.parametrize("error", [KeyboardInterrupt(), OSError(28, "No space left on device")])
def test_a_trial_stopped_while_writing_leaves_nothing(tmp_path, monkeypatch, error):
    trial = write_trials(tmp_path, 1)[0]
    interrupt_writing(monkeypatch, 1, error)
    if isinstance(error, KeyboardInterrupt):
        with pytest.raises(KeyboardInterrupt):
            run_trial(trial, TrialSettings(body_mass=70.0), tmp_path / "out")
    else:
        paths, row = run_trial(trial, TrialSettings(body_mass=70.0), tmp_path / "out")
        assert (paths, row["status"]) == ([], "failed")
        assert "No space left on device" in row["error"]
    assert not (tmp_path / "out" / "squat0").exists()


@needs_pyarrow
def test_an_interrupted_batch_leaves_no_partial_trial_and_a_summary(tmp_path, monkeypatch):
    trials = write_trials(tmp_path / "in", 4)
    out = tmp_path / "out"
    run_batch(trials, out, body_mass=70.0)
    assert (out / "combined.parquet").exists()
    # Again with another body mass, stopped while the third trial is being written.
    interrupt_writing(monkeypatch, 3, KeyboardInterrupt())
    with pytest.raises(KeyboardInterrupt):
        run_batch(trials, out, body_mass=71.0)
    assert leftovers(out) == []
    assert not (out / "squat2").exists()
    assert pd.read_csv(out / "summary.csv")["trial"].tolist() == ["squat0", "squat1"]
    assert not (out / "combined.parquet").exists()  # it would mix the old and the new
    monkeypatch.undo()
    again = run_batch(trials, out, body_mass=71.0)
    assert again["reused"].tolist() == [True, True, False, False]
    assert (out / "combined.parquet").exists()


@needs_pyarrow
def test_an_interrupted_batch_removes_what_a_dead_worker_left(tmp_path, monkeypatch):
    import inducedgait.cli.batch.run

    trials = write_trials(tmp_path / "in", 2)
    out = tmp_path / "out"

    def killed_while_writing(trial, settings, out, key):
        # What a worker killed mid-write leaves: one table in place, one temporary file.
        folder = Path(out) / Path(trial).stem
        folder.mkdir(parents=True)
        (folder / "power.csv").write_text("time\n")
        (folder / ".reactions.csv.0123abcd.tmp").write_text("ti")
        raise KeyboardInterrupt

    monkeypatch.setattr(inducedgait.cli.batch.run, "run_trial", killed_while_writing)
    with pytest.raises(KeyboardInterrupt):
        run_batch(trials, out, body_mass=70.0)
    assert leftovers(out) == []
    assert not (out / "squat0").exists()


def crashing_trial(trial, settings, out, key):
    """run_trial, but squat1 kills its own process on the way, as a crashing library would."""
    if Path(trial).stem == "squat1":
        faulthandler.disable()  # pytest's would print the child's stack on the way out
        os.kill(os.getpid(), signal.SIGSEGV)
    return run_trial(trial, settings, out, key)


@needs_pyarrow
def test_a_trial_whose_process_dies_is_its_failed_row_on_one_worker_too(tmp_path, monkeypatch):
    import inducedgait.cli.batch.run

    trials = write_trials(tmp_path / "in", 3)
    out = tmp_path / "out"
    monkeypatch.setattr(inducedgait.cli.batch.run, "run_trial", crashing_trial)
    summary = run_batch(trials, out, body_mass=70.0)
    assert summary["status"].tolist() == ["ok", "failed", "ok"]
    assert summary["error"][1] == (
        "the trial could not finish: its process died of signal SIGSEGV (11)"
    )
    assert (out / "combined.parquet").exists()
    assert leftovers(out) == []
    monkeypatch.undo()
    again = run_batch(trials, out, body_mass=70.0)
    assert again["status"].tolist() == ["ok"] * 3
    assert again["reused"].tolist() == [True, False, True]


# --- C3D and TRC trials, reports (workers=1) -------------------------------------------------


#: The shared walk's TRC has no ankle or knee markers: stand-ins (as in test_io_opensim.py).
SHARED_LEFT_MAP = """[left]
mtp = "L.Toe.Lat"
ankle = { mean = ["L.Heel", "L.Midfoot.Lat"] }
knee = "L.Shank.Upper"
shoulder = "L.Acromium"
heel = "L.Heel"
toe = "L.Toe.Tip"
"""


def analyzed(out: Path, trial: Path, *words: str) -> Path:
    """What ``inducedgait analyze TRIAL WORDS`` writes, in ``out``."""
    assert main(["analyze", str(trial), *words, "--out", str(out)]) == 0
    return out


def same_files(folder: Path, expected: Path, names=OUTPUTS) -> None:
    for name in names:
        assert (folder / name).read_bytes() == (expected / name).read_bytes(), name


@needs_pyarrow
def test_a_trc_trial_gets_its_side_marker_map_and_forces_from_a_settings_csv(tmp_path, shared_data):
    raw = shared_data / "raw"
    trial, forces = raw / "subject01_walk.trc", raw / "subject01_walk_grf.mot"
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "left.toml").write_text(SHARED_LEFT_MAP)
    table = tmp_path / "subjects.csv"
    table.write_text(
        "trial,body_mass,side,marker_map,forces\n"
        f"subject01_walk.trc,72.6,left,maps/left.toml,{forces}\n"
    )
    summary = run_batch([trial], tmp_path / "out", settings=table)
    assert summary.loc[0, "status"] == "ok", summary.loc[0, "error"]
    row = summary.iloc[0]
    assert (row.side, row.marker_map, row.forces) == (
        "left",
        str(tmp_path / "maps" / "left.toml"),
        str(forces),
    )
    words = ["--side", "left", "--marker-map", str(tmp_path / "maps" / "left.toml")]
    words += ["--forces", str(forces), "--body-mass", "72.6"]
    expected = analyzed(tmp_path / "expected", trial, *words)
    same_files(tmp_path / "out" / "subject01_walk", expected)
    assert (row.n_cycles, row.normalised_over) == (1, "gait cycle")  # left heel strikes: 2


@needs_pyarrow
def test_a_c3d_trial_gets_its_side_marker_map_and_other_side_from_a_settings_toml(tmp_path):
    trial = tmp_path / "in" / "walk.c3d"
    trial.parent.mkdir()
    # The left knee under a label that only the marker map names.
    write_walker(trial, labels=tuple(label.replace("LKNE", "L_KNEE") for label in LABELS))
    marker_map = tmp_path / "map.toml"
    marker_map.write_text('[left]\nknee = "L_KNEE"\n')
    table = tmp_path / "subjects.toml"
    table.write_text(
        '["walk.c3d"]\nside = "left"\nmarker_map = "map.toml"\ncontralateral = "other-side"\n'
    )
    out = tmp_path / "out"
    summary = run_batch([trial], out, body_mass=70.0, settings=table)
    assert summary.loc[0, "status"] == "ok", summary.loc[0, "error"]
    assert summary.loc[0, "contralateral"] == "other-side"
    words = ["--side", "left", "--marker-map", str(marker_map), "--contralateral", "other-side"]
    expected = analyzed(tmp_path / "expected", trial, *words, "--body-mass", "70")
    same_files(out / "walk", expected)
    assert "contralateral" in set(pd.read_csv(out / "walk" / "power.csv").source)
    # The marker map counts by its bytes: a new comment in it redoes the trial.
    assert run_batch([trial], out, body_mass=70.0, settings=table)["reused"].tolist() == [True]
    marker_map.write_text('# second session\n[left]\nknee = "L_KNEE"\n')
    assert run_batch([trial], out, body_mass=70.0, settings=table)["reused"].tolist() == [False]


@needs_pyarrow
def test_contralateral_other_side_for_every_trial_from_the_command_line(tmp_path):
    trial = tmp_path / "in" / "walk.c3d"
    trial.parent.mkdir()
    write_walker(trial)
    out = tmp_path / "out"
    words = [str(trial), "--out", str(out), "--body-mass", "70", "--contralateral", "other-side"]
    assert batch_command(parse(*words)) == 0
    # batch analyses one leg per trial (its side setting, default right), as --side does
    expected = analyzed(
        tmp_path / "expected",
        trial,
        *("--side", "right", "--contralateral", "other-side", "--body-mass", "70"),
    )
    same_files(out / "walk", expected)
    assert "contralateral" in set(pd.read_csv(out / "walk" / "power.csv").source)
    with pytest.raises(InputError, match="other-side or half-cycle for every trial"):
        run_batch([trial], out, body_mass=70.0, contralateral=str(trial))


@needs_pyarrow
def test_a_lab_option_for_a_table_is_a_failed_row_naming_file_and_option(tmp_path, capsys):
    trials = write_trials(tmp_path / "in", 1)
    out = tmp_path / "out"
    words = [str(trials[0]), "--out", str(out), "--body-mass", "70", "--side", "left"]
    assert batch_command(parse(*words)) == 1
    row = pd.read_csv(out / "summary.csv", keep_default_na=False).iloc[0]
    assert (row.status, row.side) == ("failed", "left")
    assert row.error == f"{trials[0].absolute()}: side applies to .c3d and .trc files only"
    assert "failed squat0: " in capsys.readouterr().out


@needs_pyarrow
def test_body_mass_from_is_the_settings_table(tmp_path):
    trials = write_trials(tmp_path / "in", 2)
    table = tmp_path / "masses.csv"
    table.write_text("trial,body_mass\nsquat1.csv,85\n")
    words = [str(tmp_path / "in" / "*.csv"), "--out", str(tmp_path / "out"), "--body-mass", "70"]
    arguments = parse(*words, "--body-mass-from", str(table))
    assert arguments == parse(*words, "--settings", str(table))
    assert arguments.settings == str(table)
    assert batch_command(arguments) == 0
    assert pd.read_csv(tmp_path / "out" / "summary.csv")["body_mass"].tolist() == [70.0, 85.0]
    expected = expected_files(trials[1], tmp_path / "expected", body_mass=85.0)
    same_files(tmp_path / "out" / "squat1", expected)


@needs_pyarrow
def test_report_writes_each_trials_page_and_a_rerun_reuses_it(tmp_path, capsys):
    write_trials(tmp_path / "in", 1)
    walk = write_walk(tmp_path / "in")
    out = tmp_path / "out"
    words = [str(tmp_path / "in" / "*.csv"), "--out", str(out), "--body-mass", "70"]
    assert batch_command(parse(*words, "--report", "--validate")) == 0
    for stem in ("squat0", "walk"):
        record = json.loads((out / stem / HASH_FILE).read_text())
        assert {"report.html", "stick.png", "power.png", *OUTPUTS} <= set(record["outputs"])
        assert sorted(record["outputs"]) == sorted(
            path.name for path in (out / stem).iterdir() if path.name != HASH_FILE
        )
        page = (out / stem / "report.html").read_text()
        assert "data:image/png;base64" in page
    # The walk's report has every figure that REPORT_FILES lists (and so _clear removes), as
    # PNG (SVG only with --figure-format, which batch does not take).
    expected_files = {name for name in REPORT_FILES if not name.endswith(".svg")}
    assert expected_files <= {p.name for p in (out / "walk").iterdir()}
    expected = analyzed(tmp_path / "expected", walk, "--body-mass", "70", "--report")
    assert {p.name for p in expected.iterdir()} <= {p.name for p in (out / "walk").iterdir()}
    same_files(out / "walk", expected)
    capsys.readouterr()
    assert batch_command(parse(*words, "--report", "--validate")) == 0
    assert "2 trials: 2 ok (2 unchanged), 0 failed" in capsys.readouterr().out
    # Without --report the trials are redone, and the old pages go.
    assert batch_command(parse(*words)) == 0
    assert not list(out.glob("*/*.html")) and not list(out.glob("*/*.png"))


# --- on a Dask cluster --------------------------------------------------------------------------


@needs_dask
def test_a_local_cluster_gives_the_numbers_of_analyze_and_isolates_a_bad_trial(tmp_path):
    trials = write_trials(tmp_path / "in", 3)
    trials.insert(1, write_corrupt(tmp_path / "in"))
    out = tmp_path / "out"
    summary = run_batch(trials, out, body_mass=70.0, workers=2)
    assert summary["status"].tolist() == ["ok", "failed", "ok", "ok"]
    error = summary.loc[1, "error"]
    assert "corrupt.csv" in error
    assert "knee_x" in error
    assert summary.loc[[0, 2, 3], "error"].tolist() == ["", "", ""]
    assert not (out / "corrupt").exists()
    written = pd.read_csv(out / "summary.csv", keep_default_na=False)
    assert written["status"].tolist() == summary["status"].tolist()
    for trial in (t for t in trials if t.stem != "corrupt"):
        folder = expected_files(trial, tmp_path / "expected" / trial.stem, body_mass=70.0)
        for name in OUTPUTS:
            assert (out / trial.stem / name).read_bytes() == (folder / name).read_bytes()
    combined = pd.read_parquet(out / "combined.parquet")
    # In the order given, whichever worker finished first.
    assert list(dict.fromkeys(combined.trial)) == ["squat0", "squat1", "squat2"]


def test_the_combined_dataset_keeps_the_trials_order_not_the_finishing_order(tmp_path, monkeypatch):
    if not HAS_PYARROW:
        pytest.skip("pyarrow is not installed (pip install -e '.[batch]')")
    from inducedgait.cli.batch import run

    trials = write_trials(tmp_path / "in", 3)
    here = run._run_here
    # Workers finish in any order; the last given trial finishing first is the hard case.
    monkeypatch.setattr(run, "_run_here", lambda jobs, out, finish: here(jobs[::-1], out, finish))
    finished = []
    run_batch(
        trials,
        tmp_path / "out",
        body_mass=70.0,
        progress=lambda row, n_done, n_trials: finished.append(row["trial"]),
    )
    given = [trial.stem for trial in trials]
    assert finished == given[::-1]
    combined = pd.read_parquet(tmp_path / "out" / "combined.parquet")
    assert list(dict.fromkeys(combined.trial)) == given
    summary = pd.read_csv(tmp_path / "out" / "summary.csv", keep_default_na=False)
    assert summary.trial.tolist() == given


@needs_dask
def test_on_dask_the_combined_dataset_is_in_the_trials_order(tmp_path, cluster):
    address, _ = cluster
    folder = tmp_path / "in"
    folder.mkdir()
    trials = []
    # Short ones of 2 s at 50 Hz: faster squats put the CoP off the foot (see write_trials).
    for name, duration in (("long", 12.0), ("short1", 2.0), ("short2", 2.0), ("short3", 2.0)):
        rate = 100.0 if name == "long" else 50.0
        example_trial(duration=duration, rate=rate).to_csv(folder / f"{name}.csv", index=False)
        trials.append(folder / f"{name}.csv")
    run_batch(trials, tmp_path / "out", body_mass=70.0, scheduler=address)
    combined = pd.read_parquet(tmp_path / "out" / "combined.parquet")
    # Whichever worker finished first (timing decides; the test above fixes the order).
    assert list(dict.fromkeys(combined.trial)) == ["long", "short1", "short2", "short3"]


@needs_dask
def test_a_restarted_batch_redoes_only_the_unfinished_and_the_fixed(tmp_path, cluster):
    address, _ = cluster
    trials = write_trials(tmp_path / "in", 3)
    corrupt = write_corrupt(tmp_path / "in")
    trials.append(corrupt)
    out = tmp_path / "out"
    first = run_batch(trials, out, body_mass=70.0, scheduler=address)
    assert first["status"].tolist() == ["ok", "ok", "ok", "failed"]
    (out / "squat0" / HASH_FILE).unlink()
    example_trial(duration=2.0, rate=50.0).to_csv(corrupt, index=False)  # fixed
    second = run_batch(trials, out, body_mass=70.0, scheduler=address)
    assert second["status"].tolist() == ["ok"] * 4
    assert second["reused"].tolist() == [False, True, True, False]
    folder = expected_files(corrupt, tmp_path / "expected", body_mass=70.0)
    assert (out / "corrupt" / "power.csv").read_bytes() == (folder / "power.csv").read_bytes()


@needs_dask
@pytest.mark.parametrize("finished", [True, False])
def test_a_result_lost_on_the_way_is_the_trials_folder_if_complete(
    tmp_path, monkeypatch, cluster, finished
):
    from distributed import Future

    address, _ = cluster
    trials = write_trials(tmp_path / "in", 2)
    out = tmp_path / "out"
    real = Future.result

    def lost(self, *args, **kwargs):
        _, row = real(self, *args, **kwargs)
        if not finished:  # as if the worker died before it wrote the hash file
            (out / row["trial"] / HASH_FILE).unlink()
        raise RuntimeError("lost on the way")

    monkeypatch.setattr(Future, "result", lost)
    summary = run_batch(trials, out, body_mass=70.0, scheduler=address)
    if finished:
        assert summary["status"].tolist() == ["ok", "ok"]
        assert not summary["reused"].any()
        for trial in trials:
            folder = expected_files(trial, tmp_path / "expected" / trial.stem, body_mass=70.0)
            for name in OUTPUTS:
                assert (out / trial.stem / name).read_bytes() == (folder / name).read_bytes()
    else:
        assert summary["status"].tolist() == ["failed", "failed"]
        assert (summary["error"] == "unexpected RuntimeError: lost on the way").all()
        assert leftovers(out) == []
        assert not any((out / trial.stem).exists() for trial in trials)


RUN_BATCH = """
import argparse, signal, sys
from inducedgait.cli.batch import add_batch_arguments, batch_command
if __name__ == "__main__":
    # As in a terminal's foreground job: a job started in the background by a shell without job
    # control (a CI runner's) inherits SIGINT ignored, and Python then leaves it ignored.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    parser = argparse.ArgumentParser()
    add_batch_arguments(parser)
    sys.exit(batch_command(parser.parse_args(sys.argv[1:])))
"""


@needs_dask
def test_ctrl_c_stops_a_local_cluster_batch_with_one_line_and_nothing_partial(tmp_path):
    # Enough trials that many are still to run when the signal comes, however loaded the
    # machine (one takes 0.1-0.3 s; all 80 take 5 s or more on two workers, after the wait
    # below of at most 2 s).
    n_trials = 80
    write_trials(tmp_path / "in", n_trials)
    out = tmp_path / "out"
    (tmp_path / "run.py").write_text(RUN_BATCH)
    words = [str(tmp_path / "in" / "*.csv"), "--out", str(out), "--body-mass", "70"]
    process = subprocess.Popen(
        [sys.executable, str(tmp_path / "run.py"), *words, "--workers", "2"],
        start_new_session=True,  # its own process group, as a terminal's foreground job
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + 60.0
        while len(list(out.glob(f"*/{HASH_FILE}"))) < 2 and time.monotonic() < deadline:
            time.sleep(0.01)
        # Press Ctrl-C while a trial is being written, if one is caught at it within 2 s.
        deadline = time.monotonic() + 2.0
        while not list(out.rglob("*.tmp")) and time.monotonic() < deadline:
            time.sleep(0.0005)
        os.killpg(process.pid, signal.SIGINT)  # what Ctrl-C sends: to every process in the group
        stdout, stderr = process.communicate(timeout=60)
    finally:
        process.kill()
    assert process.returncode == 130, (process.returncode, stdout[-1000:], stderr[-1000:])
    lines = stderr.splitlines()
    assert len(lines) == 1, stderr  # no worker died with a traceback
    assert lines[0].startswith("interrupted after "), stderr
    assert all(line.startswith("[") for line in stdout.splitlines()), stdout
    assert leftovers(out) == []
    done = pd.read_csv(out / "summary.csv")["trial"].tolist()
    assert 1 <= len(done) < n_trials
    # The finished ones are reused; the rest run or, if a worker completed their folder after
    # the summary was written, are reused too (a few of them: all would take long here).
    given = sorted((tmp_path / "in").glob("*.csv"))
    rest = [trial for trial in given if trial.stem not in done][:4]
    again = run_batch([*(t for t in given if t.stem in done), *rest], out, body_mass=70.0)
    assert again["status"].tolist() == ["ok"] * (len(done) + len(rest))
    assert again.set_index("trial").loc[done, "reused"].all()


@needs_dask
def test_a_trial_whose_worker_dies_is_one_failed_row_and_redone_next_time(tmp_path):
    import dask
    from dask.distributed import Client, LocalCluster

    # Enough trials that some are still to run when the first has finished, however loaded the
    # machine (one takes 0.1-0.3 s; the other 23 take over 1 s on two workers).
    n_trials = 24
    trials = write_trials(tmp_path / "in", n_trials)
    out = tmp_path / "out"
    # No second chance on another worker: the trials that the killed worker held fail.
    with (
        dask.config.set({"distributed.scheduler.allowed-failures": 0}),
        LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            dashboard_address=":0",
            silence_logs=logging.CRITICAL,
        ) as local,
    ):
        # One client at a time in this process: run_batch makes its own.
        with Client(local) as client:
            pids = list(client.run(os.getpid).values())

        def kill_workers(row, n_done, n_trials):
            if n_done != 1:
                return
            # Kill both while a trial is being written, if one is caught at it within 1 s.
            deadline = time.monotonic() + 1.0
            while not list(out.rglob("*.tmp")) and time.monotonic() < deadline:
                time.sleep(0.0005)
            for pid in pids:
                os.kill(pid, signal.SIGKILL)

        summary = run_batch(
            trials, out, body_mass=70.0, scheduler=local.scheduler_address, progress=kill_workers
        )
    failed = summary[summary.status == "failed"]
    assert len(failed) >= 1
    assert failed["error"].str.contains("KilledWorker").all(), failed["error"].tolist()
    assert leftovers(out) == []
    again = run_batch(trials, out, body_mass=70.0)
    assert again["status"].tolist() == ["ok"] * n_trials
    assert (~again["reused"]).sum() == len(failed)


# --- the command ----------------------------------------------------------------------------------


def parse(*words: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="inducedgait batch")
    add_batch_arguments(parser)
    return parser.parse_args(list(words))


def test_on_a_terminal_a_bar_shows_done_failed_rate_and_time_left(monkeypatch):
    import io
    import types

    import inducedgait.cli.batch.command

    clock = iter([100.0, 102.0, 104.0, 105.0, 106.0])
    monkeypatch.setattr(
        inducedgait.cli.batch.command, "time", types.SimpleNamespace(monotonic=lambda: next(clock))
    )
    terminal, lines = io.StringIO(), io.StringIO()
    printer = inducedgait.cli.batch.command._Printer(terminal, lines)  # starts at 100 s
    row = {"status": "ok", "reused": False, "trial": "a", "elapsed_total": 0.5, "error": ""}
    printer(row, 1, 4)  # at 102 s: 1 run in 2 s, 3 to go
    printer({**row, "trial": "b", "status": "failed", "error": "b.csv: bad"}, 2, 4)  # 104 s
    printer({**row, "trial": "c", "reused": True}, 3, 4)  # 105 s: reused, not a run
    printer.close()
    shown = [part.rstrip() for part in terminal.getvalue().replace("\n", "\r").split("\r") if part]
    assert shown == [
        "[#####...............] 1/4 done, 0 failed, 0.5 trials/s, 00:06 left",
        "[2/4] failed b: b.csv: bad",  # above the bar, which stays
        "[##########..........] 2/4 done, 1 failed, 0.5 trials/s, 00:04 left",
        "[###############.....] 3/4 done, 1 failed, 0.4 trials/s, 00:02 left",
    ]
    assert lines.getvalue() == ""
    # Not a terminal: one plain line per trial.
    plain = inducedgait.cli.batch.command._Printer(None, lines)
    plain(row, 1, 12)
    assert lines.getvalue() == "[ 1/12] ok a (0.50 s)\n"


@needs_pyarrow
def test_the_command_prints_a_line_per_trial_and_exits_1_on_a_failed_trial(tmp_path, capsys):
    write_trials(tmp_path / "in", 2)
    write_corrupt(tmp_path / "in")
    status = batch_command(
        parse(str(tmp_path / "in" / "*.csv"), "--out", str(tmp_path / "out"), "--body-mass", "70")
    )
    output = capsys.readouterr()
    assert status == 1
    assert output.err == ""
    lines = output.out.splitlines()
    assert lines[0].startswith("[1/3] failed corrupt: ")
    assert lines[1].startswith("[2/3] ok squat0 (")
    assert lines[3] == "3 trials: 2 ok (0 unchanged), 1 failed"


@needs_pyarrow
def test_the_command_exits_0_when_all_are_ok(tmp_path, capsys):
    write_trials(tmp_path / "in", 2)
    words = (str(tmp_path / "in" / "*.csv"), "--out", str(tmp_path / "out"), "--body-mass", "70")
    assert batch_command(parse(*words)) == 0
    assert batch_command(parse(*words)) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "[2/2] unchanged squat1" in lines
    assert "2 trials: 2 ok (2 unchanged), 0 failed" in lines


@pytest.mark.parametrize(
    ("words", "message"),
    [
        (("nothing-*.csv", "--body-mass", "70"), "error: no trial file matches 'nothing-*.csv'"),
        (("{trial}", "--settings", "{folder}/s.csv"), "error: {folder}/s.csv: cannot read"),
    ],
)
def test_bad_input_to_the_command_is_one_line_and_exit_2(tmp_path, capsys, words, message):
    trial = write_trials(tmp_path, 1)[0]
    fill = {"trial": str(trial), "folder": str(tmp_path)}
    arguments = parse(*(word.format(**fill) for word in words), "--out", str(tmp_path / "out"))
    assert batch_command(arguments) == 2
    output = capsys.readouterr()
    assert output.out == ""
    assert len(output.err.splitlines()) == 1
    assert output.err.startswith(message.format(**fill))
    assert not (tmp_path / "out").exists()


def test_one_worker_runs_without_pyarrow_and_says_what_it_leaves_out(tmp_path, monkeypatch, capsys):
    # The README's install is `pip install .`, without the batch extra: a batch of one worker
    # must still analyse every trial, leaving out only what needs pyarrow (combined.parquet).
    # `import pyarrow.parquet` raises ImportError (pyarrow itself stays: pandas, imported
    # already, uses it where it is installed).
    monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    trials = write_trials(tmp_path / "in", 2)
    out = tmp_path / "out"
    assert (
        main(["batch", str(tmp_path / "in" / "squat*.csv"), "--body-mass", "70", "--out", str(out)])
        == 0
    )
    printed = capsys.readouterr().out.splitlines()
    assert printed[-1] == (
        "note: combined.parquet not written: the combined dataset needs pyarrow (pip install "
        "'inducedgait[batch]'); each trial's tables are in its folder"
    )
    summary = pd.read_csv(out / "summary.csv")
    assert summary.status.tolist() == ["ok", "ok"]
    assert summary.normalised_over.tolist() == ["whole trial", "whole trial"]
    assert not (out / "combined.parquet").exists()
    for trial in trials:
        assert (out / trial.stem / "power.csv").is_file()
        assert not (out / trial.stem / "normalised.parquet").exists()
    # With pyarrow back, the folders made without it are redone for their combined part.
    monkeypatch.undo()
    if HAS_PYARROW:
        again = run_batch(trials, out, body_mass=70.0)
        assert again.reused.tolist() == [False, False]
        assert (out / "combined.parquet").is_file()
