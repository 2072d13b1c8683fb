"""analyze(): the seam between readers and core, on the synthetic example and on bad options."""

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from numpy.testing import assert_allclose, assert_array_equal

from inducedgait import InputError, analyze, example_trial, tables
from inducedgait.results.cycles import normalise_cycles
from inducedgait.synthetic.example import example_model
from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials

BODY_MASS = 70.0


@pytest.fixture(scope="module")
def trial():
    return example_trial()


@pytest.fixture(scope="module")
def result(trial):
    return analyze(trial, body_mass=BODY_MASS, cutoff=None)


def test_dataset_layout_and_units(result, trial):
    assert result.acceleration.dims == ("time", "source", "segment", "component")
    # The paper's soleus and gastrocnemius are default sources where the ankle moment is known.
    sources = ["gravity", "velocity", "ankle", "knee", "hip", "soleus", "gastrocnemius", "total"]
    assert result.source.values.tolist() == sources
    assert result.segment.values.tolist() == ["foot", "shank", "thigh", "hat"]
    assert result.joint.values.tolist() == ["ankle", "knee", "hip", "ground"]
    for name, units in (
        ("acceleration", "m/s^2"),
        ("angular_acceleration", "rad/s^2"),
        ("reaction_force", "N"),
        ("power_linear", "W"),
        ("power_angular", "W"),
    ):
        assert result[name].attrs["units"] == units
    assert_allclose(result.time, trial.time)


def test_total_reproduces_the_measured_motion_of_a_consistent_trial(result, trial):
    # The example is exactly consistent (foot at rest, moments from its exact accelerations), so
    # the total induced motion is the measured one, up to the O(h⁴) spline derivatives of the
    # analysis (h = 10 ms): ≤ 1e-3 m/s² and 1e-2 rad/s² against values of ~1 and ~10.
    total = result.sel(source="total")
    assert_allclose(total.acceleration, result.com_acceleration, atol=1e-3)
    assert_allclose(total.angular_acceleration, result.measured_angular_acceleration, atol=1e-2)
    # … and the induced ground reaction is the measured one: ~1e-3 of ~600 N.
    grf = trial[["grf_x", "grf_y"]].to_numpy()
    assert_allclose(total.reaction_force.sel(joint="ground"), grf, atol=0.5)


def test_passing_the_model_object_gives_the_same_numbers(result, trial):
    again = analyze(trial, example_model(), cutoff=None)
    # Winter's table from the trial's mean lengths equals the example's model to ~1e-16
    # relative; near-zero entries (~1e-13 m/s²) then differ by round-off only.
    assert_allclose(again.acceleration, result.acceleration, rtol=1e-10, atol=1e-10)


def test_without_moment_columns_the_moments_come_from_inverse_dynamics(trial):
    bare = trial.drop(columns=["m_ankle", "m_knee", "m_hip"])
    result = analyze(bare, body_mass=BODY_MASS, cutoff=None)
    assert any("inverse dynamics" in note for note in result.attrs["notes"])
    # The example's moments came from the exact accelerations; the analysis differentiates the
    # points (O(h⁴) splines): within 0.05 N m of moments up to ~120 N m.
    expected = trial[["m_ankle", "m_knee", "m_hip"]].to_numpy()
    assert_allclose(result.joint_moment.sel(joint=["ankle", "knee", "hip"]), expected, atol=0.05)


def test_without_moments_or_force_plate_only_gravity_and_velocity_and_a_note(trial):
    bare = trial.drop(columns=["m_ankle", "m_knee", "m_hip", "grf_x", "grf_y"])
    bare["contact"] = 1
    result = analyze(bare, body_mass=BODY_MASS)
    assert result.source.values.tolist() == ["gravity", "velocity", "total"]
    assert any("m_ankle" in note for note in result.attrs["notes"])


def test_without_force_data_a_foot_on_the_ground_is_unmeasured_and_says_so(trial):
    # The squat's foot stands flat on the floor throughout: without a plate nothing can hold
    # it, and analysing it as swinging would be wrong (issue "Real lab trials"): every frame is
    # unmeasured, every output NaN, and the notes say so.
    alone = analyze(trial.drop(columns=["grf_x", "grf_y", "cop_x", "cop_y"]), body_mass=70.0)
    assert not alone.contact.any()
    assert (alone.contact_state.values == "unmeasured").all()
    assert not alone.analysed.any()
    assert np.isnan(alone.reaction_force.sel(joint="ground").values).all()
    assert any("unmeasured (not analysed)" in note for note in alone.attrs["notes"])
    assert any(
        note.startswith("not analysed (NaN in every output): 401 frames")
        for note in alone.attrs["notes"]
    )


def test_without_force_data_a_walking_foot_swings_where_it_is_off_the_ground():
    # The synthetic walk knows its stances: without its force columns the foot is analysed,
    # free, in swing, and the frames its kinematics put on the ground are the stances.
    right, _ = walking_trials()
    measured = analyze(right, body_mass=WALKING_BODY_MASS)
    stance = measured.contact.values
    alone = analyze(
        right.drop(columns=["grf_x", "grf_y", "cop_x", "cop_y"]), body_mass=WALKING_BODY_MASS
    )
    unmeasured = alone.contact_state.values == "unmeasured"
    # The kinematic detection is within a few frames of the force's at each heel strike and
    # toe off (8 of 221 frames differ; the synthetic stances are ~65 frames long).
    assert (unmeasured != stance).sum() <= 8
    swinging = alone.analysed.values
    assert_allclose(alone.reaction_force.sel(joint="ground").values[swinging], 0.0, atol=0)
    assert np.isnan(alone.reaction_force.values[~swinging]).all()


def test_contact_threshold_decides_stance(trial):
    # Above the squat's largest vertical force (608 N) no frame is in contact; forces present
    # without any contact are implausible (analysis/checks.py), so it takes allow_implausible.
    high = analyze(trial, body_mass=BODY_MASS, contact_threshold=700.0, allow_implausible=True)
    assert not high.contact.any()
    assert any(note.startswith("warning: column grf_y: no frame") for note in high.attrs["notes"])


def test_tables_are_tidy_one_row_per_frame_source_item(result):
    frames = tables(result)
    n = result.sizes["time"] * result.sizes["source"]
    accelerations = frames["induced_accelerations.csv"]
    assert accelerations.shape == (n * 4, 6)
    assert frames["reactions.csv"].shape == (n * 4, 5)
    assert frames["power.csv"].shape == (n * 4, 5)
    row = accelerations.iloc[4 * 3 + 2]  # frame 0, source ankle, segment thigh
    assert (row["source"], row["segment"]) == ("knee", "thigh")
    expected = result.acceleration.sel(source="knee", segment="thigh")[0]
    assert_allclose([row["ax"], row["ay"]], expected)


@pytest.mark.parametrize("normalised", [False, True])
def test_tables_are_xarrays_own_tidy_frames(normalised):
    # The walk has muscles, a contralateral leg and complete cycles (for the normalised tables).
    right, left = walking_trials()
    result = analyze(
        right, body_mass=WALKING_BODY_MASS, contralateral=left, muscles="soleus-gastrocnemius"
    )
    index = ["time"]
    if normalised:
        result, index = normalise_cycles(result), ["cycle", "cycle_percent"]
    frames = tables(result)
    pairs = {
        "induced_accelerations.csv": (
            "segment",
            {
                "ax": result.acceleration.sel(component="x", drop=True),
                "ay": result.acceleration.sel(component="y", drop=True),
                "alpha": result.angular_acceleration,
            },
        ),
        "reactions.csv": (
            "joint",
            {
                "fx": result.reaction_force.sel(component="x", drop=True),
                "fy": result.reaction_force.sel(component="y", drop=True),
            },
        ),
        "power.csv": (
            "segment",
            {"p_linear": result.power_linear, "p_angular": result.power_angular},
        ),
    }
    for name, (item, variables) in pairs.items():
        order = [*index, "source", item]
        expected = xr.Dataset(variables).to_dataframe(dim_order=order).reset_index()
        labels = {
            name: pd.CategoricalDtype(result[name].values.tolist()) for name in ("source", item)
        }
        expected = expected[[*order, *variables]].astype(labels)
        pd.testing.assert_frame_equal(frames[name], expected)


@pytest.mark.parametrize(
    ("options", "match"),
    [
        ({"body_mass": 70.0, "model": example_model()}, "not both"),
        ({}, "--body-mass"),
        ({"body_mass": -3.0}, "positive"),
        ({"body_mass": 70.0, "cutoff": 45.0}, "0.4"),
        ({"body_mass": 70.0, "contact_threshold": -1.0}, ">= 0"),
        ({"body_mass": 70.0, "cutoff": float("nan")}, "number"),
    ],
)
def test_bad_options(trial, options, match):
    with pytest.raises(InputError, match=match):
        analyze(trial, **options)


def test_a_dropped_frame_is_refused(trial):
    uneven = trial.drop(index=100).reset_index(drop=True)
    with pytest.raises(InputError) as info:
        analyze(uneven, body_mass=BODY_MASS)
    assert (info.value.column, info.value.frame) == ("time", 100)


def test_a_stance_frame_without_cop_names_the_frame(trial):
    holed = trial.copy()
    holed.loc[37, ["cop_x", "cop_y"]] = np.nan
    with pytest.raises(InputError) as info:
        analyze(holed, body_mass=BODY_MASS)
    assert (info.value.column, info.value.frame) == ("cop_x", 37)
    assert "<DataFrame>" in str(info.value)


def test_the_input_frame_is_not_modified(trial):
    before = trial.copy()
    analyze(trial, body_mass=BODY_MASS)
    pd.testing.assert_frame_equal(trial, before)


def test_joint_power_is_moment_times_relative_angular_velocity(result):
    # Independent of the engine: M_knee (omega_shank - omega_thigh) from the stored inputs.
    omega = result.angular_velocity
    expected = result.joint_moment.sel(joint="knee") * (
        omega.sel(segment="shank") - omega.sel(segment="thigh")
    )
    assert_allclose(result.joint_power.sel(joint="knee"), expected, rtol=1e-12)
    assert_allclose(result.joint_power.sel(joint="ground"), 0.0, atol=0)


def test_for_a_consistent_trial_muscle_power_equals_the_summed_segment_power(result):
    # The foot is at rest (no ground work), so the joint moments' power is the power they
    # deliver to the segments: the paper's check (b), here to the spline's accuracy.
    moments = ["ankle", "knee", "hip"]
    segments = (
        (result.power_linear + result.power_angular).sel(source=moments).sum(["source", "segment"])
    )
    muscles = result.joint_power.sel(joint=moments).sum("joint")
    assert_allclose(segments, muscles, atol=0.05)


def two_footed(trial):
    """The example's motion done on two identical feet side by side, each carrying half.

    The body is then the HAT plus two legs; its ground reaction Σ m (a − g) and CoP (from its
    moment balance) are computed here from the measured kinematics, independently of the
    package's inverse dynamics, and split equally between the feet.
    """
    model = example_model()
    kinematics = analyze(trial, model, cutoff=None)
    mass = kinematics.segment_mass.values
    weight = np.array([2.0, 2.0, 2.0, 1.0])  # foot, shank, thigh twice; the HAT once
    com = kinematics.com.values
    inertia = kinematics.segment_inertia.values
    pull = (weight * mass)[:, None] * (kinematics.com_acceleration.values - [0.0, -9.81])
    grf = pull.sum(axis=1)
    moment = (com[..., 0] * pull[..., 1] - com[..., 1] * pull[..., 0]).sum(axis=1)
    moment += (weight * inertia * kinematics.measured_angular_acceleration.values).sum(axis=1)
    half = trial.drop(columns=["m_ankle", "m_knee", "m_hip"]).copy()
    half["grf_x"], half["grf_y"] = grf[:, 0] / 2, grf[:, 1] / 2
    half["cop_x"], half["cop_y"] = moment / grf[:, 1], 0.0
    return half


def test_the_other_leg_closes_the_equations_of_the_hat(trial):
    half = two_footed(trial)
    # Alone, the foot carries half the chain's weight: the checks call that implausible.
    alone = analyze(half, example_model(), cutoff=None, allow_implausible=True)
    assert any("then give --contralateral" in note for note in alone.attrs["notes"])
    both = analyze(half, example_model(), cutoff=None, contralateral=half.copy())
    assert "contralateral" in both.source.values
    # With the other leg's hip load the one-leg model reproduces the measured motion (spline
    # accuracy, as in the test above); without it the HAT falls short of half its support.
    total = both.acceleration.sel(source="total")
    assert_allclose(total, both.com_acceleration, atol=2e-3)
    assert_allclose(
        both.angular_acceleration.sel(source="total"), both.measured_angular_acceleration, atol=2e-2
    )
    missing = alone.acceleration.sel(source="total", segment="hat") - alone.com_acceleration.sel(
        segment="hat"
    )
    assert float(abs(missing).max()) > 1.0


def test_a_treadmill_is_detected_and_powers_are_in_the_belt_frame(trial, result):
    speed = 1.2
    moving = trial.copy()
    for name in ("mtp", "ankle", "knee", "hip", "shoulder", "cop"):
        moving[f"{name}_x"] -= speed * moving["time"]
    on_belt = analyze(moving, body_mass=BODY_MASS, cutoff=None)
    assert_allclose(on_belt.attrs["belt_speed"], speed, rtol=1e-6)
    assert any("treadmill" in note for note in on_belt.attrs["notes"])
    # Accelerations do not change with a uniform velocity; in the belt frame neither do powers.
    assert_allclose(on_belt.acceleration, result.acceleration, atol=1e-9)
    assert_allclose(on_belt.power_linear, result.power_linear, atol=1e-6)
    lab = analyze(moving, body_mass=BODY_MASS, cutoff=None, belt_speed=0.0)
    assert lab.attrs["belt_speed"] == 0.0
    assert float(abs(lab.power_linear - result.power_linear).max()) > 10.0


def test_contralateral_frames_must_be_on_this_legs_clock(trial):
    with pytest.raises(InputError, match=r"the other leg's rate differs from this leg's"):
        analyze(trial, body_mass=BODY_MASS, contralateral=trial.iloc[::2])
    late = trial.assign(time=trial.time + 0.004)  # 100 Hz, 4 ms after this leg's frames
    with pytest.raises(InputError, match=r"the other leg's frames fall between this leg's"):
        analyze(trial, body_mass=BODY_MASS, contralateral=late)


@pytest.mark.parametrize(
    ("side", "csv", "toml"),
    [("r", "right.csv", "segments_opensim.toml"), ("l", "left.csv", "segments_opensim_left.toml")],
)
def test_inverse_dynamics_agrees_with_opensim_on_the_shared_trial(shared_data, side, csv, toml):
    from inducedgait.analysis.pipeline import inverse

    result = inverse(shared_data / csv, shared_data / toml)
    reference = pd.read_csv(shared_data / "id_reference.csv")
    stance = reference[f"contact_{side}"].to_numpy() == 1
    # The bounds: RMS over stance ≤ 2 % of the peak moment at ankle and knee (the knee
    # against the moment about the knee centre, the 2-D hinge's), ≤ 5 % at the hip.
    for joint, column, bound in (
        ("ankle", f"ankle_{side}", 0.02),
        ("knee", f"knee_{side}_centre", 0.02),
        ("hip", f"hip_{side}", 0.05),
    ):
        ours = result.joint_moment.sel(joint=joint).to_numpy()[stance]
        theirs = reference[column].to_numpy()[stance]
        rms = np.sqrt(np.mean((ours - theirs) ** 2))
        assert rms <= bound * np.abs(theirs).max(), (joint, rms)


def test_validate_on_the_shared_trial_is_near_the_paper(shared_data):
    from inducedgait.results.validation import trial_figures, validation_summary

    result = analyze(
        shared_data / "right.csv",
        shared_data / "segments_opensim.toml",
        contralateral=shared_data / "left.csv",
    )
    summary = validation_summary(result)
    later = summary[(summary.window == "after 100 ms") & (summary.check == "grf_y")]
    # Measured here: vertical RMS 3.2–6.2 N after the first 100 ms of each stance (paper:
    # < 10 N), and the joint moments' power within 6.3 W RMS of their segment power in the
    # belt frame (paper: ≤ 20 W). Bounds leave a margin of ~1.5–3.
    assert (later["rms"] < 10.0).all()
    assert trial_figures(summary)["power_rms"] < 20.0


@pytest.mark.parametrize("contact", ["cop", "rolling", "weld"])
def test_on_a_foot_at_rest_the_cop_pin_and_the_weld_reproduce_the_motion(trial, contact):
    # The ground holds the foot with the measured force at the CoP: a pin there, or a weld
    # (force and moment), reproduces the measured motion (spline accuracy, as above). A foot
    # at rest does not roll (ω = 0), so the rolling model is the pin.
    result = analyze(trial, body_mass=BODY_MASS, cutoff=None, contact=contact)
    assert result.attrs["contact_model"] == contact
    total = result.sel(source="total")
    assert_allclose(total.acceleration, result.com_acceleration, atol=1e-3)
    assert_allclose(total.reaction_force.sel(joint="ground"), result.grf_measured, atol=0.5)
    if contact == "weld":
        # The weld's moment about the foot's CoM is that of the measured GRF at the CoP.
        lever = result.cop - result.com.sel(segment="foot")
        grf = result.grf_measured
        expected = lever.sel(component="x") * grf.sel(component="y") - lever.sel(
            component="y"
        ) * grf.sel(component="x")
        assert_allclose(total.reaction_moment.sel(joint="ground"), expected, atol=0.05)
    else:
        assert_allclose(total.reaction_moment, 0.0, atol=0)


@pytest.mark.parametrize("contact", ["ankle", "mtp"])
def test_a_pin_at_a_foot_point_holds_that_point_only(trial, contact):
    # A pin transmits no moment: away from the CoP it lets the foot turn about the pinned point,
    # whose induced acceleration is zero while the foot's CoM accelerates.
    result = analyze(trial, body_mass=BODY_MASS, cutoff=None, contact=contact)
    total = result.sel(source="total", segment="foot")
    lever = (result.point_position.sel(point=contact) - result.com.sel(segment="foot")).values
    alpha = total.angular_acceleration.values[:, None]
    omega = result.angular_velocity.sel(segment="foot").values[:, None]
    perp = np.stack([-lever[:, 1], lever[:, 0]], axis=1)
    point = total.acceleration.values + alpha * perp - omega**2 * lever
    assert_allclose(point, 0.0, atol=1e-9)
    assert float(abs(total.acceleration).max()) > 1.0


def test_without_contact_the_chain_falls(trial):
    free = analyze(trial, body_mass=BODY_MASS, contact="free")
    assert_allclose(free.reaction_force.sel(joint="ground"), 0.0, atol=0)
    gravity = free.acceleration.sel(source="gravity", component="y")
    assert_allclose(gravity, -9.81, atol=1e-9)


def test_an_unknown_contact_model_is_refused(trial):
    with pytest.raises(InputError, match="contact model"):
        analyze(trial, body_mass=BODY_MASS, contact="glue")


def test_half_cycle_needs_a_gait_cycle(trial):
    with pytest.raises(InputError, match="complete gait cycle"):
        analyze(trial, body_mass=BODY_MASS, contralateral="half-cycle")


def test_half_cycle_stands_in_for_the_other_leg_on_the_shared_trial(shared_data):
    model = shared_data / "segments_opensim.toml"

    def hat_error(contralateral):
        result = analyze(shared_data / "right.csv", model, contralateral=contralateral)
        hat = result.sel(segment="hat")
        error = hat.acceleration.sel(source="total") - hat.com_acceleration
        return float(np.sqrt((error**2).mean()))

    # Measured: 0.45 m/s² RMS with the left leg's own data, 0.52 with half a cycle's shift,
    # 4.9 without either (the HAT then lacks the other leg's support in right swing).
    measured, shifted, neither = (
        hat_error(shared_data / "left.csv"),
        hat_error("half-cycle"),
        (hat_error(None)),
    )
    assert measured < 1.0 and shifted < 1.0 < 4.0 < neither


def test_normalise_cycles_on_the_shared_trial(shared_data):
    from inducedgait.results.cycles import normalise_cycles

    result = analyze(shared_data / "right.csv", shared_data / "segments_opensim.toml")
    cycles = normalise_cycles(result)
    assert cycles.acceleration.dims[:2] == ("cycle", "cycle_percent")
    assert cycles.sizes["cycle"] == 1 and cycles.sizes["cycle_percent"] == 101
    # The right heel strikes of stance_intervals.csv: 0.6182 s and 1.8522 s (600 Hz); ours
    # from the 60 Hz force lie within one frame.
    assert_allclose(cycles.attrs["cycles"], [0.6182, 1.8522], atol=1 / 60)
    # 0 % and 100 % are the values at the heel strikes themselves.
    start = cycles.attrs["cycles"][0]
    first = result.joint_moment.interp(time=start)
    assert_allclose(cycles.joint_moment.isel(cycle=0, cycle_percent=0), first, atol=1e-6)


def test_start_and_end_cut_the_trial(trial):
    cut = analyze(trial, body_mass=BODY_MASS, start=0.5, end=1.5)
    assert_allclose(cut.time[[0, -1]], [0.5, 1.5])
    assert cut.sizes["time"] == 101
    with pytest.raises(InputError, match="at least 4"):
        analyze(trial, body_mass=BODY_MASS, start=3.99, end=4.0)


def test_the_two_legged_model_on_the_shared_trial(shared_data):
    result = analyze(
        shared_data / "right.csv",
        shared_data / "segments_opensim.toml",
        contralateral=shared_data / "left.csv",
        model_kind="bilateral",
    )
    assert result.segment.values.tolist() == [
        "foot",
        "shank",
        "thigh",
        "hat",
        "foot_l",
        "shank_l",
        "thigh_l",
    ]
    assert "hip_l" in result.source.values and "ground_l" in result.joint.values
    # Measured: the total induced HAT acceleration misses the measured one by 0.37 m/s² RMS
    # (0.45 for one leg with the left leg's hip load); both feet's GRFs come out.
    error = result.acceleration.sel(source="total", segment="hat") - result.com_acceleration.sel(
        segment="hat"
    )
    assert float(np.sqrt((error**2).mean())) < 0.5
    left = pd.read_csv(shared_data / "left.csv")
    model = result.reaction_force.sel(source="total", joint="ground_l", component="y").values
    stance = left.grf_y.to_numpy() > 20
    assert np.sqrt(np.mean((model[stance] - left.grf_y.to_numpy()[stance]) ** 2)) < 30.0


def test_the_two_legged_model_needs_the_other_leg(trial):
    with pytest.raises(InputError, match="other leg"):
        analyze(trial, body_mass=BODY_MASS, model_kind="bilateral")


def test_the_other_leg_is_named_by_its_side(shared_data, tmp_path):
    from inducedgait.io.opensim import read_trc_trial

    from .test_io_opensim import SHARED_MAP

    raw = shared_data / "raw"

    def read(side):
        return read_trc_trial(
            raw / "subject01_walk.trc",
            forces=raw / "subject01_walk_grf.mot",
            side=side,
            marker_map=SHARED_MAP,
        )

    left, right = read("left"), read("right")
    assert (left.side, right.side) == ("left", "right")
    model = shared_data / "segments_opensim.toml"
    result = analyze(left, model, contralateral=right, model_kind="bilateral")
    assert result.segment.values.tolist()[-3:] == ["foot_r", "shank_r", "thigh_r"]
    assert {"ankle_r", "knee_r", "hip_r"} <= set(result.source.values)
    assert "ground_r" in result.joint.values and "ground_l" not in result.joint.values
    assert any("(suffix _r)" in note for note in result.attrs["notes"])
    # The right leg analysed with the left as the other: _l, as for trial tables.
    names = analyze(right, model, contralateral=left, model_kind="bilateral").segment.values
    assert names.tolist()[-3:] == ["foot_l", "shank_l", "thigh_l"]
    with pytest.raises(InputError, match="left leg too") as info:
        analyze(left, model, contralateral=left, model_kind="bilateral")
    assert info.value.file == left.source
    # A model file that calls the other (right) leg _l contradicts the files' sides.
    wrong = tmp_path / "model.toml"
    wrong.write_text(model.read_text() + "\n[segments.thigh_l]\nmass = 8.0\n")
    with pytest.raises(InputError, match=r"suffix _r\), but the model file") as info:
        analyze(left, wrong, contralateral=right, model_kind="bilateral")
    assert info.value.file == str(wrong)


def rolling_trial(seed=3, rate=200.0, duration=0.3):
    """A chain whose foot rolls on a circular sole, integrated in generalized coordinates
    (tests/oracle.py) under constant joint moments, as a trial table: its points, the contact
    point as the CoP, the oracle's contact force as the GRF, the moments as m_* columns; and
    the oracle's own CoM accelerations at every frame."""
    from scipy.integrate import solve_ivp

    from inducedgait.core.model import one_leg_model

    from .oracle import SEGMENTS, forward_dynamics, random_chain, random_state

    rng = np.random.default_rng(seed)
    chain = random_chain(rng)
    q0, qdot0, pin = random_state(rng, "rolling")
    moments = rng.uniform(-30.0, 30.0, size=3)

    def state(y):
        return forward_dynamics(chain, "rolling", y[:4], y[4:], moments=moments, pin=pin)

    time = np.arange(int(duration * rate) + 1) / rate
    solution = solve_ivp(
        lambda _t, y: np.concatenate([y[4:], state(y)["qddot"]]),
        (0.0, time[-1]),
        np.concatenate([q0, qdot0]),
        method="DOP853",
        rtol=1e-11,
        atol=1e-11,
        t_eval=time,
    )
    frames = [state(y) for y in solution.y.T]
    table = {"time": time}
    for name in ("mtp", "ankle", "knee", "hip", "shoulder"):
        for axis, label in enumerate("xy"):
            table[f"{name}_{label}"] = [f["points"][name][axis] for f in frames]
    for axis, label in enumerate("xy"):
        table[f"grf_{label}"] = [f["pin_force"][axis] for f in frames]
        table[f"cop_{label}"] = [f["contact"][axis] for f in frames]
    table["contact"] = 1
    for joint, moment in zip(("ankle", "knee", "hip"), moments, strict=True):
        table[f"m_{joint}"] = moment
    model = one_leg_model(
        {
            name: (chain.mass[name], chain.com[name], chain.inertia[name], chain.com_offset[name])
            for name in SEGMENTS
        },
        gravity=9.81,
    )
    oracle = np.array([f["com_acceleration"] for f in frames])
    return pd.DataFrame(table), model, oracle


def test_a_foot_rolling_on_its_sole_is_reproduced_by_the_rolling_contact_only():
    # The CoP (the contact) moves along the foot at R ω; the rolling model holds it with the
    # foot point's acceleration ω × (v_m − v_C), the paper's pin with zero.
    trial, model, oracle = rolling_trial()
    inner = slice(5, -5)  # the splines' ends aside
    misses = {}
    for contact in ("rolling", "cop"):
        # A flailing chain, no person: the plate pulls its foot down (grf_y < 0).
        result = analyze(trial, model, cutoff=None, contact=contact, allow_implausible=True)
        total = result.acceleration.sel(source="total").to_numpy()
        misses[contact] = np.abs(total - oracle)[inner].max()
    # Rolling: the O(h⁴) spline derivatives at 200 Hz of a motion with ~10 rad/s² changes, both
    # in the measured kinematics and the CoP's velocity: observed ~1e-5 m/s²; the CoP pin
    # misses by its missing R ω² (this chain flails: tens of m/s²).
    assert misses["rolling"] < 1e-3, misses
    assert misses["cop"] > 100 * misses["rolling"], misses


def test_the_rolling_contact_changes_only_the_velocity_source_in_both_models():
    right, left = walking_trials()
    for kind in ("one-leg", "bilateral"):
        results = {
            contact: analyze(
                right,
                body_mass=WALKING_BODY_MASS,
                contralateral=left,
                model_kind=kind,
                contact=contact,
            )
            for contact in ("cop", "rolling")
        }
        cop, rolling = (results[c].acceleration for c in ("cop", "rolling"))
        others = [s for s in cop.source.values if s not in ("velocity", "total")]
        # The same arithmetic for every other source: equal to the bit.
        xr.testing.assert_equal(rolling.sel(source=others), cop.sel(source=others))
        # The demo's foot turns about its heel and forefoot while the CoP moves: the rolling
        # term is up to ~1 m/s² at the foot there (not zero).
        difference = np.abs(rolling.sel(source="velocity") - cop.sel(source="velocity")).max()
        assert float(difference) > 0.01, kind


def test_filter_forces_low_passes_the_grf_and_cop_like_the_points(trial):
    # The example's smooth GRF and CoP, with a 30 Hz ripple added (well above the 6 Hz cutoff:
    # the 4th-order filter passes ~0.1 % of it), and the CoP's moment kept.
    time = trial.time.to_numpy()
    ripple = np.sin(2 * np.pi * 30.0 * time)
    noisy = trial.assign(
        grf_x=trial.grf_x + 10.0 * ripple,
        grf_y=trial.grf_y + 20.0 * ripple,
        cop_x=trial.cop_x + 0.01 * ripple,
    )
    plain = analyze(noisy, body_mass=BODY_MASS)
    filtered = analyze(noisy, body_mass=BODY_MASS, filter_forces=True)
    assert any("low-passed at 6 Hz like the points" in note for note in filtered.attrs["notes"])
    assert_array_equal(filtered.contact, plain.contact)
    clean = trial[["grf_x", "grf_y"]].to_numpy()
    inner = slice(20, -20)  # the filter's ends aside (0.2 s)
    # Measured 20 N ripple -> ≤ 0.2 N left (the smooth GRF itself changes by < 0.1 N there).
    assert_allclose(filtered.grf_measured.to_numpy()[inner], clean[inner], atol=0.3)
    assert np.abs(plain.grf_measured.to_numpy()[inner] - clean[inner]).max() > 19.0
    assert_allclose(filtered.cop.sel(component="x")[inner], trial.cop_x[inner], atol=2e-4)
    # The force acts with the filtered moment about the origin (the CoP follows from it): the
    # example stands in one stance, so that is the whole record's moment low-passed.
    from inducedgait.core.kinematics import lowpass

    def moment_of(cop_x, cop_y, fx, fy):
        return np.asarray(cop_x) * np.asarray(fy) - np.asarray(cop_y) * np.asarray(fx)

    measured = moment_of(noisy.cop_x, noisy.cop_y, noisy.grf_x, noisy.grf_y)
    cop, grf = filtered.cop.to_numpy(), filtered.grf_measured.to_numpy()
    kept = moment_of(cop[:, 0], cop[:, 1], grf[:, 0], grf[:, 1])
    assert_allclose(kept, lowpass(measured, 100.0, 6.0), rtol=1e-9, atol=1e-9)
    # ... and the joint moments follow the clean force: ~0.1 N m of ~100 N m.
    reference = analyze(trial, body_mass=BODY_MASS)
    assert_allclose(filtered.joint_moment[inner], reference.joint_moment[inner], atol=0.3)
