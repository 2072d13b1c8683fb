"""The plausibility and hostile-input checks (analysis/checks.py): each fires, each is quiet.

Every check is shown firing on a trial or model broken the way a lab's files break (a unit, a
sign, a swapped column, a wild cell), and quiet on the real trials of ../shared/data (the
OpenSim walk with its models, both legs; the Plug-in Gait C3D, both legs, 66.5 kg) and on the
package's own trials (the demo's walk, the squat). The broken inputs are made here from the
synthetic walk, whose numbers are known, so each refusal can be traced to its one change.
"""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from inducedgait import InputError, analyze, example_trial
from inducedgait.analysis.checks import NOISE_RATIO, check_trial, frame_list
from inducedgait.analysis.legs import load_trial
from inducedgait.analysis.pipeline import inverse
from inducedgait.cli import main
from inducedgait.core.options import Options
from inducedgait.errors import ModelError
from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_model, walking_trials

SHARED = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"
OPENSIM = SHARED / "opensim-walk"
PIG = SHARED / "pig-flatfoot" / "walk.c3d"


def warnings_of(result) -> list[str]:
    return [note for note in result.attrs["notes"] if note.startswith("warning:")]


@pytest.fixture(scope="module")
def walk() -> tuple[pd.DataFrame, pd.DataFrame]:
    """The synthetic walk's right and left leg (70 kg, 100 Hz, two cycles)."""
    return walking_trials()


def changed(frame: pd.DataFrame, **columns) -> pd.DataFrame:
    """A copy with columns replaced by functions of the frame."""
    copy = frame.copy()
    for name, make in columns.items():
        copy[name] = make(copy)
    return copy


# --- quiet on the real trials and the package's own ----------------------------------------------


@pytest.mark.parametrize(
    ("trial", "options"),
    [
        ("opensim-walk/right.csv", {"model": "opensim-walk/segments_opensim.toml"}),
        ("opensim-walk/left.csv", {"model": "opensim-walk/segments_opensim_left.toml"}),
        ("opensim-walk/right_markers.csv", {"model": "opensim-walk/segments_opensim.toml"}),
        (
            "opensim-walk/right.csv",
            {
                "model": "opensim-walk/segments_opensim.toml",
                "contralateral": "opensim-walk/left.csv",
            },
        ),
        ("pig-flatfoot/walk.c3d", {"body_mass": 66.5, "side": "right"}),
        ("pig-flatfoot/walk.c3d", {"body_mass": 66.5, "side": "left"}),
    ],
    ids=[
        "opensim-right",
        "opensim-left",
        "opensim-markers",
        "opensim-both",
        "pig-right",
        "pig-left",
    ],
)
def test_every_check_is_quiet_on_the_shared_trials(trial, options):
    if not (SHARED / trial).exists():
        pytest.skip(f"shared data not found at {SHARED / trial}")
    options = {
        name: str(SHARED / value) if name in ("model", "contralateral") else value
        for name, value in options.items()
    }
    result = analyze(SHARED / trial, **options)
    # The Plug-in Gait walk's plates weigh its subject at 55 ± 6 kg (plate 1 alone 61–63 kg,
    # plate 2 alone 48 kg), 21 % under the file's 66.5 kg: the one warning it draws (issue 18
    # item 3), a finding of the data, not of a check.
    weighed = ["the given body mass"] if trial.endswith(".c3d") else []
    assert [w for w in warnings_of(result) if "off what the plates weigh" not in w] == []
    assert [w[9:28] for w in warnings_of(result) if "off what the plates weigh" in w] == weighed
    options.pop("contralateral", None)  # inverse dynamics is of one leg
    assert [
        w for w in warnings_of(inverse(SHARED / trial, **options)) if "plates weigh" not in w
    ] == []


def test_every_check_is_quiet_on_the_demo_walk_and_the_squat(walk):
    right, left = walk
    demo = analyze(
        right, body_mass=WALKING_BODY_MASS, contralateral=left, muscles="soleus-gastrocnemius"
    )
    assert warnings_of(demo) == []
    assert warnings_of(analyze(example_trial(), body_mass=70.0)) == []


# --- implausible: refused, or analysed with a warning -----------------------------------------

#: (name, the break, words of the message). Each break is one thing a lab's file gets wrong.
IMPLAUSIBLE = [
    (
        "grf doubled",
        lambda t: changed(t, grf_x=lambda f: 2 * f.grf_x, grf_y=lambda f: 2 * f.grf_y),
        "2 × half the body weight",
    ),
    (
        "wrong body mass",
        lambda t: t,  # with 35 kg given below
        "2 × half the body weight",
    ),
    (
        "cop of another foot",
        lambda t: changed(t, cop_x=lambda f: f.cop_x + 0.5),
        "the centre of pressure lies more than 0.15 m from the foot (ankle to mtp)",
    ),
    (
        "force on the plate",
        lambda t: changed(t, grf_x=lambda f: -f.grf_x, grf_y=lambda f: -f.grf_y),
        "below -50 N",
    ),
    (
        "thigh too long",
        lambda t: changed(
            t, hip_y=lambda f: f.hip_y + 0.5, shoulder_y=lambda f: f.shoulder_y + 0.5
        ),
        ("segment thigh (hip → knee): median length 0.9", "a person's thigh is 0.2–0.7 m"),
    ),
    (
        "knee and ankle swapped",
        lambda t: t.rename(
            columns={
                "knee_x": "ankle_x",
                "knee_y": "ankle_y",
                "ankle_x": "knee_x",
                "ankle_y": "knee_y",
            }
        ),
        "segment foot (ankle → mtp): median length 0.49",
    ),
    (
        "time in ms",
        lambda t: changed(t, time=lambda f: 1000 * f.time),
        "time in ms? (divide it by 1000)",
    ),
    (
        "a cutoff of 0.5 Hz",
        lambda t: t,  # with the cutoff given below
        "cutoff 0.5 Hz: below 1 Hz the filter removes the gait itself",
    ),
    (
        "walking towards -x",
        lambda t: changed(t, **{c: (lambda f, c=c: -f[c]) for c in t.columns if c.endswith("_x")}),
        "the subject walks towards −x",
    ),
    (
        "y down",
        lambda t: changed(t, **{c: (lambda f, c=c: -f[c]) for c in t.columns if c.endswith("_y")}),
        "y points down",
    ),
    (
        "one marker in cm",
        lambda t: changed(t, mtp_y=lambda f: 100 * f.mtp_y),
        ("column mtp_y: median height 2.8", "in cm (divide by 100) or mm (divide by 1000)?"),
    ),
    (
        "grf in kN",
        lambda t: changed(t, grf_x=lambda f: f.grf_x / 1000, grf_y=lambda f: f.grf_y / 1000),
        "no frame has ground contact, yet the vertical force reaches 0.974",
    ),
    (
        "grf in body weights",
        lambda t: changed(t, grf_x=lambda f: f.grf_x / 686.7, grf_y=lambda f: f.grf_y / 686.7),
        "forces in kN or in body weights?",
    ),
]


@pytest.mark.parametrize(("name", "broken", "words"), IMPLAUSIBLE, ids=[i[0] for i in IMPLAUSIBLE])
def test_an_implausible_trial_is_refused_or_analysed_with_a_warning(walk, name, broken, words):
    words = (words,) if isinstance(words, str) else words
    trial = broken(walk[0])
    mass = 35.0 if name == "wrong body mass" else WALKING_BODY_MASS
    given = {"cutoff": 0.5} if name == "a cutoff of 0.5 Hz" else {}
    with pytest.raises(InputError) as caught:
        analyze(trial, body_mass=mass, **given)
    message = str(caught.value)
    assert all(word in message for word in words), message
    assert message.endswith(
        "(if the data are right, --allow-implausible analyses them with a warning)"
    )
    assert "\n" not in message
    # The same trial goes through with the flag, the finding a warning in the result's notes
    # (at 0.1 Hz without filtering: no cutoff lies below its Nyquist frequency).
    cutoff = {"time in ms": None, "a cutoff of 0.5 Hz": 0.5}.get(name, 6.0)
    result = analyze(trial, body_mass=mass, allow_implausible=True, cutoff=cutoff)
    found = [w for w in warnings_of(result) if words[0] in w]
    assert found and found[0].endswith("(analysed anyway: --allow-implausible)")


def test_a_finding_on_a_median_says_in_which_frames_it_holds(walk):
    # The mtp in cm: out of reach (above 2.5 m) except where it stands lowest, on the ground
    # (2-2.5 cm there): the finding names those frames' times, and --start/--end.
    broken = changed(walk[0], mtp_y=lambda f: 100 * f.mtp_y)
    height = broken.mtp_y.to_numpy()
    out = (height > 2.5) | (height < -0.3)
    assert 0 < out.sum() < out.size
    first = int(np.argmax(out))
    last = first + int(np.argmin(out[first:])) - 1  # the end of the first run
    trial = load_trial(broken)
    notes = check_trial(trial, Options(allow_implausible=True))[1]
    found = [n for n in notes if "column mtp_y: median height" in n]
    assert len(found) == 1, found
    span = f"{broken.time[first]:.3f}–{broken.time[last]:.3f} s"
    assert f"out of reach in {out.sum()} of {out.size} frames ({span}, " in found[0], found[0]
    assert "--start, --end leave them out)" in found[0]


def test_a_finding_names_its_instant_and_the_option_that_changes_it(walk):
    # Forces in kN: the largest force's instant and the contact threshold's option; a wrong body
    # mass: the option that gives another.
    in_kn = changed(walk[0], grf_x=lambda f: f.grf_x / 1000, grf_y=lambda f: f.grf_y / 1000)
    with pytest.raises(InputError) as caught:
        analyze(in_kn, body_mass=WALKING_BODY_MASS)
    peak = in_kn.time[in_kn.grf_y.idxmax()]
    assert f"reaches {in_kn.grf_y.max():.4g} at {peak:.3f} s (never above" in str(caught.value)
    assert "20 N, --contact-threshold)" in str(caught.value)
    with pytest.raises(InputError) as caught:
        analyze(walk[0], body_mass=35.0)
    assert "or the wrong body mass (--body-mass)?" in str(caught.value)


@pytest.mark.parametrize(
    ("factor", "refused"), [(2.0, True), (1.2, False), (1.0, False), (0.8, False), (0.5, True)]
)
def test_a_foot_always_on_the_ground_alone_carries_the_modelled_chain(factor, refused):
    # The squat stands on this foot alone: without another leg its GRF holds up the one-leg
    # chain, 58.73 kg of the 70 (Winter's shares: foot, shank, thigh, HAT); halved or doubled
    # it cannot (the HAT would fall or fly), within ±25 % it passes.
    squat = example_trial()
    squat[["grf_x", "grf_y"]] *= factor
    if not refused:
        assert warnings_of(analyze(squat, body_mass=70.0)) == []
        return
    with pytest.raises(InputError) as caught:
        analyze(squat, body_mass=70.0)
    chain = 70.0 * (0.0145 + 0.0465 + 0.100 + 0.678) * 9.80665
    assert (
        f"column grf_y: the foot has contact in every frame and its vertical force averages "
        f"{squat.grf_y.mean():.4g} N, {squat.grf_y.mean() / chain:.3g} × the weight of the "
        "modelled leg and HAT (58.73 kg"
    ) in str(caught.value)
    assert "give --contralateral" in str(caught.value)


@pytest.mark.parametrize(("factor", "refused"), [(3.0, True), (1.0, False), (0.5, False)])
def test_with_another_leg_a_grounded_foot_carries_half_to_all_of_the_body_weight(factor, refused):
    # With the other leg's load the foot may share the weight: half the body weight (both feet
    # down) to all of it passes, 0.75–2.5 × half of it.
    from inducedgait.analysis.checks import check_body_weight
    from inducedgait.analysis.legs import load_trial
    from inducedgait.core.options import Options
    from inducedgait.synthetic.example import example_model

    squat = example_trial()
    squat[["grf_x", "grf_y"]] *= factor
    trial = load_trial(squat)
    active = np.ones(trial.n_frames, dtype=bool)
    options = Options(body_mass=70.0, contralateral="half-cycle")
    if not refused:
        assert check_body_weight(trial, active, example_model(), options) == []
        return
    with pytest.raises(InputError, match=r"× half the body weight \(the given body mass, 70 kg"):
        check_body_weight(trial, active, example_model(), options)


def test_a_segment_whose_length_swings_is_refused():
    # The OpenSim walk's knee with x and y swapped: on the treadmill both lie near 0.5 m, so the
    # lengths stay plausible on average but swing over the stride.
    if not (OPENSIM / "right.csv").exists():
        pytest.skip(f"shared data not found at {OPENSIM}")
    trial = pd.read_csv(OPENSIM / "right.csv")
    trial["knee_x"], trial["knee_y"] = trial["knee_y"].copy(), trial["knee_x"].copy()
    with pytest.raises(InputError, match=r"segment shank \(knee → ankle\): its length varies"):
        analyze(trial, OPENSIM / "segments_opensim.toml")


def test_the_walk_is_refused_only_for_its_broken_part(walk):
    # The unbroken walk passes (so every refusal above comes from its one change).
    assert warnings_of(analyze(walk[0], body_mass=WALKING_BODY_MASS)) == []


def test_the_direction_is_checked_for_the_lab_readers_too():
    if not PIG.exists():
        pytest.skip(f"shared data not found at {PIG}")
    # The subject walks along lab +x; read as if along -x, the trial walks backwards.
    with pytest.raises(InputError, match=r"walks towards −x.* or give --progression"):
        analyze(PIG, body_mass=66.5, progression="-x")


def test_several_findings_come_in_one_message(walk):
    trial = changed(walk[0], time=lambda f: 1000 * f.time, grf_y=lambda f: -f.grf_y)
    # Every finding at once (issue 18 item 4), the cutoff that the rate makes impossible too,
    # with the frames judged.
    with pytest.raises(
        InputError,
        match=r"3 findings over the analysed frames 0–2200 s .*--interval all.*: \(1\) column "
        r"time.*\(2\) column grf_y.*\(3\) cutoff must be",
    ):
        analyze(trial, body_mass=WALKING_BODY_MASS)


def test_a_missing_body_mass_is_refused_with_the_other_findings(walk):
    trial = changed(walk[0], grf_y=lambda f: -f.grf_y)
    with pytest.raises(InputError) as caught:
        analyze(trial)
    message = str(caught.value)
    assert "2 findings over the analysed frames" in message
    assert "(1) column grf_y: below -50 N" in message
    assert "(2) no body model" in message and "--static" in message
    assert message.endswith("--allow-implausible analyses them with a warning)")


def test_the_other_leg_must_share_the_rate(walk):
    right, left = walk
    with pytest.raises(InputError) as caught:
        analyze(right, body_mass=WALKING_BODY_MASS, contralateral=left.iloc[::2])
    assert str(caught.value) == (
        "<DataFrame>: column time: the other leg's rate differs from this leg's: it has 111 "
        "frames at 50 Hz over 0–2.2 s, this leg (<DataFrame>) 221 frames at 100 Hz over 0–2.2 s: "
        "both legs need the same rate and frames at the same instants (resample the other "
        "leg's trial onto this leg's frames)"
    )
    far = left.assign(time=left.time + 10.0)
    with pytest.raises(InputError, match=r"fewer than two frames within this leg's"):
        analyze(right, body_mass=WALKING_BODY_MASS, contralateral=far)


def test_the_other_leg_over_part_of_this_legs_frames_leaves_the_rest_unknown(walk):
    # Both legs on one clock, the other's record shorter (as each side of one C3D file is
    # kept over its own markers' frames): its load is unknown where it has no frames.
    right, left = walk
    whole = analyze(right, body_mass=WALKING_BODY_MASS, contralateral=left)
    short = analyze(right, body_mass=WALKING_BODY_MASS, contralateral=left.iloc[:200])
    time = short.time.values
    assert_allclose(time, whole.time.values)
    unknown = time > 1.99 + 1e-9
    assert not short.analysed.values[unknown].any()
    assert_array_equal(short.analysed.values[~unknown], whole.analysed.values[~unknown])
    (note,) = [n for n in short.attrs["notes"] if "has no frame of its own" in n]
    assert "in 21 frames of this leg's (frames 200–220; 2–2.2 s;" in note
    # Away from the cut (the low-pass of the other leg reaches ~0.2 s at 6 Hz) its load is
    # that of the whole record to 0.01 m/s² of the HAT's ~7 m/s²: its segments (Winter's table
    # scaled to its median lengths, its body mass) come from fewer frames.
    early = time < 1.5
    hat = {"source": "contralateral", "segment": "hat"}
    assert_allclose(
        short.acceleration.sel(**hat).values[early],
        whole.acceleration.sel(**hat).values[early],
        atol=0.01,
    )


# --- impossible: always refused -------------------------------------------------------------------

IMPOSSIBLE = [
    (
        "one cell of 1e20",
        lambda t: changed(t, knee_x=lambda f: np.where(f.index == 50, 1e20, f.knee_x)),
        "column knee_x, frame 50: 1e+20 m in frame 50, beyond ±50 m: no lab is that large",
    ),
    (
        "grf ×1e6",
        lambda t: changed(t, grf_y=lambda f: 1e6 * f.grf_y),
        "column grf_y, frame 1: 9.74e+08 N in frames 1–65, 111–175, beyond ±20000 N",
    ),
    (
        "cop in mm",
        lambda t: changed(t, cop_x=lambda f: 1000 * f.cop_x),
        "in mm (divide by 1000)? (the trial table is in m)",
    ),
    (
        "a joint moment of 1e300",
        lambda t: changed(
            t,
            m_ankle=lambda f: 0.0,
            m_knee=lambda f: np.where(f.index == 7, 1e300, 0.0),
            m_hip=lambda f: 0.0,
        ),
        "column m_knee, frame 7: 1e+300 N m in frame 7, beyond ±5000 N m: no joint makes that",
    ),
    (
        "a marker relabelled",
        lambda t: changed(t, hip_x=lambda f: np.where(f.index >= 100, f.hip_x + 1.0, f.hip_x)),
        "the hip moves 1.01 m between frames 99 and 100 (101 m/s; 1 such jump(s))",
    ),
    (
        "mtp = ankle",
        lambda t: changed(t, mtp_x=lambda f: f.ankle_x, mtp_y=lambda f: f.ankle_y),
        "column mtp_x, frame 0: segment foot (ankle → mtp) is 0 m long in frames 0–220",
    ),
    (
        "knee = hip in a few frames",
        lambda t: changed(
            t,
            knee_x=lambda f: np.where(f.index.isin([30, 31, 90]), f.hip_x, f.knee_x),
            knee_y=lambda f: np.where(f.index.isin([30, 31, 90]), f.hip_y, f.knee_y),
        ),
        "segment thigh (hip → knee) is 0 m long in frames 30–31, 90 (median 0.44 m)",
    ),
]


@pytest.mark.parametrize(("name", "broken", "words"), IMPOSSIBLE, ids=[i[0] for i in IMPOSSIBLE])
def test_an_impossible_trial_is_refused_even_when_implausible_ones_are_allowed(
    walk, name, broken, words
):
    trial = broken(walk[0])
    for allow in (False, True):
        with pytest.raises(InputError) as caught:
            analyze(trial, body_mass=WALKING_BODY_MASS, allow_implausible=allow)
        assert words in str(caught.value)
        with pytest.raises(InputError):
            inverse(trial, body_mass=WALKING_BODY_MASS, allow_implausible=allow)


# --- spikes: a warning, repaired only when asked --------------------------------------------------


@pytest.mark.parametrize(
    ("column", "size", "columns", "unit"),
    [("knee_y", 0.5, "knee_x, knee_y", "0.5 m"), ("grf_y", 5000.0, "grf_x, grf_y", "5e+03 N")],
)
def test_an_isolated_spike_is_a_warning_and_repaired_only_when_asked(
    walk, column, size, columns, unit
):
    clean = walk[0]
    spiked = changed(
        clean, **{column: lambda f: np.where(f.index == 40, f[column] + size, f[column])}
    )
    left = analyze(spiked, body_mass=WALKING_BODY_MASS)
    # A knee spike left in also bends the thigh off the rigid chain: the fit says so.
    warning, *others = warnings_of(left)
    assert all(other.startswith("warning: the rigid fit moved the knee") for other in others)
    assert others or column != "knee_y"
    assert warning.startswith(f"warning: columns {columns}: isolated spike(s) of up to ")
    assert warning.endswith(
        "in frame 40, left as they are (--repair-spikes replaces them by straight lines)"
    )
    repaired, notes = check_trial(load_trial(spiked), Options(repair_spikes=True))
    assert "replaced by straight lines between their neighbours (--repair-spikes)" in notes[0]
    original = load_trial(clean)
    # A straight line across one frame of a smooth 100 Hz walk: off by (h²/2)·|x''| ≤ 1 mm, and
    # for the force by the curvature of its 10 ms neighbourhood (≤ 30 N of ~700 N).
    assert_allclose(repaired.points["knee"], original.points["knee"], atol=1e-3)
    assert_allclose(repaired.grf, original.grf, atol=30.0)
    assert float(np.abs(repaired.grf - original.grf).max()) > 0 or column == "knee_y"


def test_a_spike_of_three_frames_is_one_and_a_longer_excursion_is_none(walk):
    knee_y = walk[0].knee_y.to_numpy().copy()
    knee_y[40:43] += 0.3  # three frames off and back: a spike
    knee_y[100:105] += 0.1  # five frames off and back (10 m/s): no spike
    _, notes = check_trial(load_trial(changed(walk[0], knee_y=lambda f: knee_y)), Options())
    (note,) = notes
    assert "in frames 40–42, left as they are" in note


# --- unfiltered points: a warning with --cutoff none ------------------------------------------


def test_no_low_pass_on_noisy_markers_is_a_warning_and_on_smooth_points_none(walk):
    points = [
        c for c in walk[0].columns if c.endswith(("_x", "_y")) and not c.startswith(("grf", "cop"))
    ]
    rng = np.random.default_rng(3)
    # Marker noise of 1 mm (a motion-capture system's), at 100 Hz: its second derivative is
    # ~10 m/s², the walk's own accelerations a few m/s².
    noisy = walk[0].copy()
    noisy[points] += rng.normal(0.0, 0.001, (len(noisy), len(points)))
    (warning,) = check_trial(load_trial(noisy), Options(cutoff=None))[1]
    assert warning.startswith("warning: no low-pass (--cutoff none): the points' accelerations ")
    assert "the markers look unfiltered" in warning
    ratio = float(warning.split(" are ")[1].split(" × ")[0])
    assert ratio > NOISE_RATIO
    # Filtered, or smooth points without a filter: nothing to say.
    assert check_trial(load_trial(noisy), Options())[1] == []
    assert check_trial(load_trial(walk[0]), Options(cutoff=None))[1] == []


def test_the_running_median_is_scipys_median_filter_to_the_bit():
    """The selection network against scipy's filter: every 0/1 window (a comparison network
    that selects the median of all of them selects it of any values, the 0-1 principle), and
    random signals with ties, at the edges and as short as one window."""
    from numpy.lib.stride_tricks import sliding_window_view
    from scipy.ndimage import median_filter

    from inducedgait.analysis.checks import SPIKE_FRAMES, _median_of_7

    width = 2 * SPIKE_FRAMES + 1
    windows = np.array(np.meshgrid(*[[0.0, 1.0]] * width)).reshape(width, -1).T
    assert np.array_equal(_median_of_7(windows), np.median(windows, axis=1))
    rng = np.random.default_rng(7)
    for n_frames in (width, width + 1, 50, 2001):
        for values in (
            rng.integers(0, 4, size=(n_frames, 12)).astype(float),  # many ties
            rng.normal(size=(n_frames, 3)),
        ):
            padded = np.pad(values, ((SPIKE_FRAMES, SPIKE_FRAMES), (0, 0)), mode="edge")
            running = _median_of_7(sliding_window_view(padded, width, axis=0))
            expected = median_filter(values, size=(width, 1), mode="nearest")
            assert np.array_equal(running, expected)


def test_a_median_is_compared_as_numpy_computes_it():
    """The checks' shortcuts (no median where every value decides) against np.median itself:
    ranges inside, across and outside the values, bounds on a value and on the middle two,
    ties, signed zeros and NaN."""
    from inducedgait.analysis.checks import _median_below, _median_within

    rng = np.random.default_rng(11)
    samples = [np.array([-0.0, 0.0, -0.0, 0.0]), np.array([1.0, 2.0, np.nan, 3.0])]
    samples += [rng.integers(-3, 4, size=n).astype(float) for n in (1, 2, 5, 6, 40)]
    samples += [rng.normal(size=n) for n in (1, 4, 101)]
    for values in samples:
        ordered = np.sort(values)
        bounds = [-np.inf, np.inf, 0.0, -0.0, *ordered, *(ordered[:-1] + np.diff(ordered) / 2)]
        median = float(np.median(values))
        for low in bounds:
            assert _median_below(values, low) == (median < low)
            for high in bounds:
                assert _median_within(values, low, high) == (low <= median <= high)


def test_spikes_are_the_frames_a_running_median_finds():
    """The spike frames against scipy's running median frame by frame: spikes at a trial's
    ends, runs too long to be spikes, and steps of exactly the threshold (the frames that need
    no median are told by their neighbours: a test to the bit)."""
    from scipy.ndimage import median_filter

    from inducedgait.analysis.checks import _short_runs, _spikes

    def expected(values, threshold):
        running = median_filter(np.nan_to_num(values), size=(7, 1), mode="nearest")
        return _short_runs((np.abs(np.nan_to_num(values) - running) > threshold).any(axis=1))

    rng = np.random.default_rng(3)
    signals = []
    for n_frames in (7, 8, 30, 500):
        steps = rng.integers(-2, 3, size=(n_frames, 2)).astype(float)  # steps of 0, ±1, ±2
        signals += [(steps, 1.0), (np.cumsum(steps, axis=0), 2.0), (0.05 * steps, 0.05)]
        signals.append(((1 + 1e-9) * np.cumsum(steps, axis=0), 1.0))  # just over it
        walk = np.cumsum(rng.normal(scale=0.02, size=(n_frames, 2)), axis=0)
        for frame in rng.integers(0, n_frames, size=4):
            walk[frame : frame + rng.integers(1, 6), rng.integers(2)] += 0.3
        walk[rng.integers(n_frames), 0] = np.nan
        signals += [(walk, 0.05), (walk, 0.2)]
    found = [_spikes(values, threshold) for values, threshold in signals]
    assert sum(int(frames.sum()) for frames in found) > 50
    for frames, (values, threshold) in zip(found, signals, strict=True):
        assert np.array_equal(frames, expected(values, threshold))


# --- the model and the options -----------------------------------------------------------------


def model_file(folder: Path, **changes) -> Path:
    """The synthetic walk's model as a TOML file, with keys changed (``hat_inertia=…``)."""
    body = walking_model()
    lines = [f"gravity = {changes.pop('gravity', body.gravity)}"]
    if "body_mass" in changes:
        lines.append(f"body_mass = {changes.pop('body_mass')}")
    for segment in body.segments:
        lines.append(f"[segments.{segment.name}]")
        for key in ("mass", "com", "inertia"):
            value = changes.pop(f"{segment.name}_{key}", getattr(segment, key))
            lines.append(f"{key} = {value}")
    assert not changes, changes
    path = folder / "model.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_the_walks_own_model_file_passes(walk, tmp_path):
    assert warnings_of(analyze(walk[0], model_file(tmp_path))) == []


@pytest.mark.parametrize(
    ("changes", "words"),
    [
        (  # a foot in each leg: 2e12 kg
            {"foot_mass": 1e12},
            "the model's segments (both legs) is 2e+12 kg; a person's is 5–400 kg",
        ),
        (
            {
                f"{name}_mass": 1000 * mass
                for name, mass in (
                    ("foot", 1.015),
                    ("shank", 3.255),
                    ("thigh", 7.0),
                    ("hat", 47.46),
                )
            },
            # The HAT and two legs: 1000 × (47.46 + 2 × 11.27) g = 70 kg.
            "is 7e+04 kg; a person's is 5–400 kg (masses in g?)",
        ),
        (
            {"body_mass": 70000},
            "the model's body_mass is 7e+04 kg; a person's is 5–400 kg (masses in g?)",
        ),
    ],
    ids=["a segment of 1e12 kg", "masses in grams", "body mass in grams"],
)
def test_a_model_outside_a_persons_mass_is_refused(walk, tmp_path, changes, words):
    path = model_file(tmp_path, **changes)
    for allow in (False, True):
        with pytest.raises(InputError) as caught:
            analyze(walk[0], path, allow_implausible=allow)
        assert words in str(caught.value)
        assert str(caught.value).startswith(f"{path}: ")


@pytest.mark.parametrize(
    ("changes", "words"),
    [
        (
            {"gravity": 0.0},
            "key gravity: 0 m/s²; on Earth it is 9.7–9.9 m/s² (leave the key out for 9.81)",
        ),
        ({"gravity": 9810.0}, "key gravity: 9810 m/s²"),
        (
            {"body_mass": 70.0, "thigh_mass": 70.0},
            "key segments.thigh.mass: 70 kg is 1 of the model's body_mass (70 kg); a person's "
            "thigh is 0.05–0.2 of it",
        ),
        (
            {"hat_inertia": 1000 * 1.8681},
            "key segments.hat.inertia: 1868 kg m² gives a radius of gyration of 12",
        ),
        (
            {"foot_inertia": 1e-9},
            "key segments.foot.inertia: 1e-09 kg m² gives a radius of gyration of 0.000",
        ),
    ],
    ids=[
        "gravity 0",
        "gravity in mm/s²",
        "a thigh of the whole body",
        "inertia ×1000",
        "inertia ~0",
    ],
)
def test_an_implausible_model_is_refused_naming_key_value_and_range(walk, tmp_path, changes, words):
    path = model_file(tmp_path, **changes)
    with pytest.raises(InputError) as caught:
        analyze(walk[0], path)
    assert words in str(caught.value)
    assert str(caught.value).startswith(f"{path}: ")
    assert warnings_of(analyze(walk[0], path, allow_implausible=True))


@pytest.mark.parametrize(("factor", "refused"), [(0.899, False), (0.901, True), (0.151, False)])
def test_a_radius_of_gyration_is_judged_against_the_median_length(walk, factor, refused):
    """Just inside and just outside the range: the shortcut over the shortest and the longest
    frame decides nothing the median would not."""
    from inducedgait.analysis.checks import check_model

    trial = load_trial(walk[0])
    hat = next(s for s in walking_model().segments if s.name == "hat")
    median = float(np.median(trial.segment_lengths["hat"]))
    inertia = hat.mass * (factor * median) ** 2
    body = replace(
        walking_model(),
        segments=tuple(
            replace(s, inertia=inertia) if s.name == "hat" else s for s in walking_model().segments
        ),
    )
    notes = check_model(body, trial, Options(body_mass=WALKING_BODY_MASS, allow_implausible=True))
    assert bool(notes) == refused
    if refused:
        assert f"radius of gyration of {factor:.3g} × the segment's length" in notes[0]


def test_a_segment_shorter_than_a_tenth_of_its_median_is_refused(walk):
    """Above the 1 cm floor but below a tenth of the median length (0.44 m): refused at 3 cm,
    not at 5 cm (the shortcut uses the longest frame in place of the median)."""
    from inducedgait.analysis.checks import _check_geometry

    trial = load_trial(walk[0])
    for short, refused in ((0.03, True), (0.05, False)):
        lengths = dict(trial.segment_lengths)
        lengths["thigh"] = lengths["thigh"].copy()
        lengths["thigh"][[30, 31]] = short
        if refused:
            with pytest.raises(InputError, match=r"thigh \(hip → knee\) is 0.03 m long in frames"):
                _check_geometry(trial, lengths)
        else:
            _check_geometry(trial, lengths)


def test_a_centre_of_mass_outside_its_segment_is_refused(walk, tmp_path):
    with pytest.raises(ModelError, match=r"key segments.hat.com: must be a fraction within 0 … 1"):
        analyze(walk[0], model_file(tmp_path, hat_com=1.5))


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"body_mass": 1e9}, "body mass must be within 5–400 kg (a person's), got 1e+09 kg"),
        ({"body_mass": 0.001}, "body mass must be within 5–400 kg (a person's), got 0.001 kg"),
        ({"body_mass": 70000.0}, "got 70000 kg (in g?)"),
        ({"contact_threshold": 1e4}, "contact threshold must be at most 1000 N (a walking foot's"),
        ({"belt_speed": 100.0}, "belt speed must be within -10 … 10 m/s (a treadmill's), got 100"),
        ({"allow_implausible": "yes"}, "allow implausible must be True or False"),
        ({"repair_spikes": 1}, "repair spikes must be True or False"),
    ],
)
def test_option_ranges_say_value_range_and_why(options, message):
    with pytest.raises(InputError) as caught:
        Options(**options)
    assert message in str(caught.value)


# --- the command line: one line, exit 2, nothing written ---------------------------------------


@pytest.mark.parametrize(
    ("name", "broken", "words"),
    [IMPLAUSIBLE[0], IMPLAUSIBLE[6], IMPOSSIBLE[0], IMPOSSIBLE[5]],
    ids=["grf doubled", "time in ms", "one cell of 1e20", "mtp = ankle"],
)
def test_the_command_line_refuses_in_one_line_and_writes_nothing(
    walk, tmp_path, capsys, name, broken, words
):
    path = tmp_path / "walk.csv"
    broken(walk[0]).to_csv(path, index=False)
    out = tmp_path / "out"
    for command in ("analyze", "validate", "inverse"):
        assert main([command, str(path), "--body-mass", "70", "--out", str(out)]) == 2
        captured = capsys.readouterr()
        assert captured.out == ""
        (line,) = captured.err.splitlines()
        assert line.startswith(f"error: {path}: ") and words in line
        assert not out.exists()


def test_frame_lists_are_short():
    assert frame_list(np.array([True, True, False, True])) == "frames 0–1, 3"
    assert frame_list(np.array([5])) == "frame 5"
    assert frame_list(np.zeros(3, dtype=bool)) == "no frame"
    assert frame_list(np.arange(0, 100, 3), limit=3) == "frames 0, 3, 6, … (34 frames)"


def test_a_repair_leaves_the_trial_it_was_given_as_it_was(walk):
    trial = load_trial(walk[0])
    knee = trial.points["knee"].copy()
    knee[40, 1] += 0.5
    spiked = replace(trial, points={**trial.points, "knee": knee})
    repaired, _ = check_trial(spiked, Options(repair_spikes=True))
    assert knee[40, 1] == trial.points["knee"][40, 1] + 0.5
    assert repaired.points["knee"] is not knee


@pytest.mark.parametrize(("rate", "refused"), [(19.9, True), (20.1, False), (10_010.0, True)])
def test_a_rate_is_judged_at_the_edges_of_its_range(walk, rate, refused):
    """The sampling rate from the median step, just inside and outside 20 Hz – 10 kHz."""
    trial = load_trial(walk[0])
    slowed = replace(trial, time=trial.time[0] + np.arange(trial.n_frames) / rate)
    notes = check_trial(slowed, Options(allow_implausible=True, cutoff=None))[1]
    assert any("a gait trial is sampled at 20 Hz – 10 kHz" in note for note in notes) == refused


def _foot_turning_out_of_the_plane():
    """The squat with its foot's projection shortened to 60 % and back (as a foot turns)."""
    trial = load_trial(example_trial())
    ankle, mtp = trial.points["ankle"], trial.points["mtp"]
    length = np.hypot(*(mtp - ankle).T)
    shrink = 1.0 - 0.4 * np.sin(np.linspace(0.0, np.pi, trial.n_frames)) ** 2
    turned = replace(trial, points={**trial.points, "mtp": ankle + (mtp - ankle) * shrink[:, None]})
    return turned, length, length * shrink


def test_a_segment_turning_out_of_the_plane_is_a_note_where_its_3d_length_holds():
    turned, length, projected = _foot_turning_out_of_the_plane()
    # The plane alone cannot tell a turn from a wrong marker: refused, as before.
    with pytest.raises(InputError, match=r"segment foot \(ankle → mtp\): its length varies"):
        check_trial(turned, Options())
    # Its 3-D length steady: the segment turns, nothing is wrong with the markers.
    steady = {name: np.full(turned.n_frames, 0.3) for name in ("shank", "thigh", "hat")}
    _, notes = check_trial(replace(turned, lengths_3d={**steady, "foot": length}), Options())
    assert any("foot (ankle → mtp): its length in the sagittal plane varies" in n for n in notes)
    assert any("turns out of the plane" in note for note in notes)
    # Its 3-D length swinging as much: the markers are at fault, refused.
    with pytest.raises(InputError, match=r"in the plane and in 3-D alike") as refused:
        check_trial(replace(turned, lengths_3d={**steady, "foot": projected}), Options())
    # ... saying when: the projection is shortest mid-trial, longest at an end.
    shortest = turned.time[np.argmin(projected)]
    assert f"(shortest at {shortest:.3f} s, longest at {turned.time[0]:.3f} s)" in str(
        refused.value
    )


def test_a_lab_trial_carries_its_segments_3d_lengths():
    # A Plug-in Gait foot from its segment origins is rigid in 3-D; its projection is not.
    path = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "btk-samples"
    path = path / "c3d.org" / "sample04" / "sub_labels.c3d"
    if not path.exists():
        pytest.skip(f"shared data not found at {path}")
    trial = load_trial(path, Options(side="right"))
    assert set(trial.lengths_3d) == {"foot", "shank", "thigh", "hat"}
    for name, spatial in trial.lengths_3d.items():
        assert spatial.shape == (trial.n_frames,)
        assert np.all(spatial + 1e-9 >= trial.segment_lengths[name])  # a projection is shorter


@pytest.mark.parametrize("point", ["shoulder", "knee"])
def test_one_segment_standing_on_its_head_is_refused(point):
    # One point in mm read as m lies near the floor: y still points up (two of three segments
    # rise), the heights and lengths stay in range for the shoulder, yet the trunk hangs down.
    trial = load_trial(example_trial())
    assert check_trial(trial, Options())[1] == []
    lowered = replace(trial, points={**trial.points, point: trial.points[point] * 0.001})
    with pytest.raises(InputError, match="stands on its head"):
        check_trial(lowered, Options())
