"""The paper's checks: per stance and window, per joint moment and muscle, against its limits."""

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import inducedgait
from inducedgait.analysis.muscles import muscle_power
from inducedgait.results.validation import (
    AFTER_HEEL_STRIKE,
    GRF_LIMIT,
    LIMITS,
    POWER_LIMIT,
    SUMMARY_COLUMNS,
    VALIDATION_COLUMNS,
    VALIDATION_FIGURES,
    power_balance,
    stances,
    trial_figures,
    validation_summary,
    validation_table,
    verdict,
)

from .oracle import SEGMENTS, forward_dynamics, random_chain, random_state
from .test_induced import model_of

MUSCLES = "soleus-gastrocnemius"


@pytest.fixture(scope="module")
def result():
    """The squat with the paper's muscles, unfiltered: its foot is at rest, so it pivots about
    the CoP, the ground does no work and the model reproduces the measured force."""
    return inducedgait.analyze(
        inducedgait.example_trial(), body_mass=70.0, cutoff=None, muscles=MUSCLES
    )


def with_stance(result, strike, toe_off):
    """The same result with the foot on the ground only from ``strike`` to ``toe_off`` (s): a
    complete stance, its heel strike and toe-off in the record."""
    lifted = result.copy(deep=True)
    lifted["contact"] = lifted.contact & (lifted.time >= strike) & (lifted.time <= toe_off)
    return lifted


@pytest.fixture(scope="module")
def walked(result):
    """The squat with one complete stance, 1.0–3.9 s (frames 100–390 of 0–400)."""
    return with_stance(result, 1.0, 3.9)


def test_the_papers_limits_are_in_one_place():
    assert (GRF_LIMIT, POWER_LIMIT, AFTER_HEEL_STRIKE) == (10.0, 20.0, 0.1)
    assert LIMITS["grf_x"].value == LIMITS["grf_y"].value == GRF_LIMIT
    assert LIMITS["power"].value == POWER_LIMIT
    # "less than 10 N", "within 20 W"
    assert not LIMITS["grf_y"].passes(10.0) and LIMITS["grf_y"].passes(9.99)
    assert LIMITS["power"].passes(20.0) and not LIMITS["power"].passes(20.01)


def test_each_muscle_and_joint_moment_delivers_its_own_power_on_a_foot_at_rest(result):
    # The power identity, end to end: the engine's induced accelerations times the measured
    # velocities against each source's M Δω; spline accuracy (the example's moments come from
    # exact accelerations) keeps them within 1e-3 W of peaks of ~100 W.
    table = power_balance(result)
    assert sorted(set(table.source)) == ["ankle", "gastrocnemius", "hip", "knee", "soleus"]
    assert_allclose(table.p_segments, table.p_source, atol=1e-3)
    # Independent of the pipeline: the gastrocnemius's own power from its moments at the ankle
    # and knee (half the ankle moment; a knee moment of r_knee / r_ankle times that).
    gastrocnemius = table[table.source == "gastrocnemius"].p_source.to_numpy()
    omega = result.angular_velocity
    ankle = result.joint_moment.sel(joint="ankle").values * 0.5
    from inducedgait.core.muscles import MUSCLE_SETS

    muscle = {m.name: m for m in MUSCLE_SETS[MUSCLES]()}["gastrocnemius"]
    angle = result.angle
    knee_angle = (angle.sel(segment="shank") - angle.sel(segment="thigh")).values
    ankle_angle = (angle.sel(segment="foot") - angle.sel(segment="shank")).values
    force = ankle / muscle.moment_arm("ankle", ankle_angle)
    expected = ankle * (omega.sel(segment="foot") - omega.sel(segment="shank")).values
    knee = muscle.moment_arm("knee", knee_angle) * force
    expected += knee * (omega.sel(segment="shank") - omega.sel(segment="thigh")).values
    assert_allclose(gastrocnemius, expected, rtol=1e-12, atol=1e-9)


@given(seed=st.integers(0, 2**32 - 1))
def test_a_biarticular_muscles_power_is_the_energy_it_gives_a_chain_pivoting_about_the_cop(seed):
    # Generalized-coordinate forward dynamics (Kane's method), driven by the muscle's moments
    # alone, gives the rate of kinetic energy its induced accelerations add; with the foot
    # hinged at the CoP the ground does no work, so that rate is the muscle's own power.
    rng = np.random.default_rng(seed)
    chain = random_chain(rng)
    q, qdot, pin = random_state(rng, "pinned")
    state = forward_dynamics(chain, "pinned", q, qdot, gravity=0.0, pin=pin)
    moments = np.array([rng.uniform(-80, 80), rng.uniform(-40, 40), 0.0])  # ankle, knee
    alone = forward_dynamics(chain, "pinned", q, 0 * qdot, moments=moments, gravity=0.0, pin=pin)
    mass = np.array([chain.mass[name] for name in SEGMENTS])
    inertia = np.array([chain.inertia[name] for name in SEGMENTS])
    linear = mass * np.sum(alone["com_acceleration"] * state["com_velocity"], axis=1)
    energy_rate = float(np.sum(linear + inertia * alone["alpha"] * state["omega"]))
    power = muscle_power(model_of(chain), state["omega"][None], moments[None])
    # 1e-8 relative to the segment powers summed (double-precision solves of both sides).
    scale = max(np.abs(linear).max(), np.abs(inertia * alone["alpha"] * state["omega"]).max(), 1)
    assert_allclose(power[0], energy_rate, rtol=1e-8, atol=1e-8 * scale)


def test_validation_table_holds_the_joint_moments_power_and_both_forces(result):
    table = validation_table(result)
    assert tuple(table.columns) == VALIDATION_COLUMNS
    # Independent: Σ M (ω_distal − ω_proximal) over ankle, knee, hip from the stored inputs.
    omega = result.angular_velocity
    moment = result.joint_moment
    expected = sum(
        (moment.sel(joint=joint) * (omega.sel(segment=d) - omega.sel(segment=p))).values
        for joint, d, p in (
            ("ankle", "foot", "shank"),
            ("knee", "shank", "thigh"),
            ("hip", "thigh", "hat"),
        )
    )
    assert_allclose(table.p_muscle, expected, rtol=1e-12, atol=1e-9)
    segments = (result.power_linear + result.power_angular).sel(source=["ankle", "knee", "hip"])
    assert_allclose(table.p_segments, segments.sum(["source", "segment"]).values, atol=1e-9)
    assert_allclose(table.grf_y_measured, result.grf_measured.sel(component="y").values)


def test_a_stance_is_split_at_100_ms_after_heel_strike(walked):
    lifted = walked
    (stance,) = stances(lifted)
    time = lifted.time.values
    assert (time[stance.first], time[stance.last]) == (1.0, 3.9)
    early, late = stance.windows["first 100 ms"], stance.windows["after 100 ms"]
    # 100 Hz: 1.00 … 1.09 s in the first 100 ms, 1.10 s (exactly 100 ms later) after it
    assert_allclose(time[early], np.arange(100, 110) / 100)
    assert time[late[0]] == pytest.approx(1.1)
    assert late[-1] == stance.last
    summary = validation_summary(lifted)
    rows = summary.set_index(["check", "source", "window"])
    later = rows.loc[("grf_y", "total", "after 100 ms")]
    assert later.window_start == pytest.approx(1.1) and later.start == 1.0
    assert later.window_frames == late.size and later.n_frames == early.size + late.size


@pytest.mark.parametrize(
    ("strike", "toe_off", "why"),
    [
        (-1.0, 3.9, "began before the record"),
        (1.0, 9.0, "ends after the record"),
        (-1.0, 9.0, "spans the whole record"),
    ],
)
def test_a_stance_cut_by_the_record_is_not_judged(result, strike, toe_off, why):
    # Its heel strike (so its first 100 ms) or its toe-off (so its push-off) is not in the
    # record: a fragment of a stance, left out of the checks and named in the notes.
    cut = with_stance(result, strike, toe_off)
    assert stances(cut) == []
    summary = validation_summary(cut)
    assert summary.empty and verdict(summary).status == "none"
    from inducedgait.results.stances import partial_stance_notes

    (note,) = partial_stance_notes(cut)
    assert why in note and note.endswith(
        "not judged (a partial stance is left out of the checks, work.csv and the counts of "
        "stances)"
    )


def test_a_force_error_after_100_ms_fails_and_one_before_is_not_judged(walked):
    lifted = walked.copy(deep=True)
    measured = lifted.grf_measured.values.copy()
    i_early, i_late = 103, 250  # 1.03 s (within 100 ms of heel strike) and 2.5 s
    measured[i_early, 1] -= 50.0
    measured[i_late, 1] -= 12.0  # the model is then 12 N above the measured force
    lifted["grf_measured"] = (("time", "component"), measured)
    summary = validation_summary(lifted)
    assert tuple(summary.columns) == SUMMARY_COLUMNS
    rows = summary.set_index(["check", "source", "window"])
    late = rows.loc[("grf_y", "total", "after 100 ms")]
    # the example's own model − measured difference is below 0.5 N (spline accuracy)
    assert late["max"] == pytest.approx(12.0, abs=0.5)
    assert (late.max_at, late.result, late.limit, late.unit) == (2.5, "fail", GRF_LIMIT, "N")
    early = rows.loc[("grf_y", "total", "first 100 ms")]
    assert early["max"] == pytest.approx(50.0, abs=0.5)
    assert (early.max_at, early.result) == (1.03, "not judged") and np.isnan(early.limit)
    assert rows.loc[("grf_x", "total", "after 100 ms")].result == "pass"
    for source in ("ankle", "knee", "hip", "soleus", "gastrocnemius"):
        assert rows.loc[("power", source, "after 100 ms")].result == "pass"
    found = verdict(summary)
    assert (found.status, found.n_failed) == ("fail", 1)
    assert found.text.endswith("stance 1 vertical GRF 12.0 N at 2.500 s")


def test_a_power_error_of_one_muscle_fails_that_muscle_only(walked):
    broken = walked.copy(deep=True)
    own = broken.source_power.values.copy()
    i_soleus = list(broken.source.values).index("soleus")
    own[300, i_soleus] += 25.0  # 25 W off at 3.0 s: beyond the paper's 20 W
    broken["source_power"] = (("time", "source"), own)
    rows = validation_summary(broken).set_index(["check", "source", "window"])
    soleus = rows.loc[("power", "soleus", "after 100 ms")]
    assert (soleus.result, soleus.max_at, soleus.unit) == ("fail", 3.0, "W")
    assert soleus["max"] == pytest.approx(25.0, abs=1e-3)
    assert rows.loc[("power", "gastrocnemius", "after 100 ms")].result == "pass"


def test_frames_not_analysed_are_left_out_of_the_windows(walked):
    gap = walked.copy(deep=True)
    measured = gap.grf_measured.values.copy()
    measured[200:220] = np.nan  # e.g. frames no plate measures alone (NaN in every output)
    gap["grf_measured"] = (("time", "component"), measured)
    rows = validation_summary(gap).set_index(["check", "source", "window"])
    # frames 100–390 in stance, less its first 100 ms (10 frames) and the 20 without a force
    assert rows.loc[("grf_y", "total", "after 100 ms")].window_frames == 291 - 10 - 20
    assert rows.loc[("power", "ankle", "after 100 ms")].window_frames == 291 - 10


def test_the_batch_figures_pool_the_judged_frames(walked):
    lifted = walked
    summary = validation_summary(lifted)
    figures = trial_figures(summary)
    assert list(figures) == list(VALIDATION_FIGURES)
    table = validation_table(lifted)
    late = (lifted.time.values >= 1.1 - 1e-9) & lifted.contact.values
    difference = (table.grf_y_model - table.grf_y_measured).to_numpy()[late]
    assert_allclose(figures["grf_rms_y"], np.sqrt(np.mean(difference**2)), rtol=1e-12)
    assert_allclose(figures["grf_max_y"], np.abs(difference).max(), rtol=1e-12)
    balance = power_balance(lifted)
    balance = balance[(balance.time >= 1.1 - 1e-9) & (balance.time <= 3.9 + 1e-9)]
    power = (balance.p_segments - balance.p_source).to_numpy()
    assert_allclose(figures["power_rms"], np.sqrt(np.mean(power**2)), rtol=1e-9)
    assert figures["checks"] == "pass"


def test_without_stance_there_is_nothing_to_judge(result):
    swing = result.copy(deep=True)
    swing["contact"] = swing.contact & False
    summary = validation_summary(swing)
    assert summary.empty and tuple(summary.columns) == SUMMARY_COLUMNS
    assert verdict(summary).status == "none"
    assert np.isnan(trial_figures(summary)["grf_rms_y"])


def test_without_a_force_plate_only_the_power_is_checked(walked):
    no_plate = walked.copy(deep=True)
    no_plate["grf_measured"] = no_plate.grf_measured * np.nan
    summary = validation_summary(no_plate)
    assert set(summary.check) == {"power"}
    assert isinstance(summary, pd.DataFrame)


def test_the_commands_help_states_the_limits_of_the_one_place():
    # validate's --help is made without loading the checks (it must start at once), so its
    # sentence spells the limits out; it must say what LIMITS says.
    from inducedgait.cli.validate import DESCRIPTION

    assert f"({LIMITS['grf_y'].text} after the first 100 ms of each stance)" in DESCRIPTION
    assert f"({LIMITS['power'].text})" in DESCRIPTION
