"""Muscles as sources: splitting joint moments, moment arms, per-unit potentials."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from inducedgait import InputError, ModelError, analyze, example_trial
from inducedgait.core.model import WINTER_2009, one_leg_model, winter_segments
from inducedgait.core.muscles import Muscle, check_muscles, muscle_moments, soleus_gastrocnemius

MODEL = one_leg_model(winter_segments(70.0, dict.fromkeys(WINTER_2009, 0.4)))
VARIABLES = ("acceleration", "angular_acceleration", "reaction_force", "power_linear")


@pytest.fixture(scope="module")
def trial():
    return example_trial()


def test_muscles_that_split_a_joint_moment_add_up_to_that_joint_source(trial):
    # Two ankle muscles with different (angle-dependent) arms, 30 % and 70 % of the moment.
    muscles = (
        Muscle("a", {"ankle": (-0.05, 0.01)}, share=("ankle", 0.3)),
        Muscle("b", {"ankle": (-0.03,)}, share=("ankle", 0.7)),
    )
    result = analyze(trial, body_mass=70.0, muscles=muscles)
    for name in VARIABLES:
        values = result[name]
        parts = values.sel(source="a") + values.sel(source="b")
        # Round-off of sums of ~1e2-1e3.
        assert_allclose(parts, values.sel(source="ankle"), rtol=1e-10, atol=1e-9)


def test_a_one_joint_muscle_is_its_joint_source_times_its_share(trial):
    soleus, _ = soleus_gastrocnemius()
    result = analyze(trial, body_mass=70.0, muscles=(soleus,))
    for name in VARIABLES:
        values = result[name]
        assert_allclose(
            values.sel(source="soleus"), 0.5 * values.sel(source="ankle"), rtol=1e-10, atol=1e-9
        )


def test_the_gastrocnemius_adds_a_quarter_of_the_ankle_moment_at_the_knee():
    _, gastrocnemius = soleus_gastrocnemius()
    moments = muscle_moments(
        gastrocnemius,
        ("ankle", "knee", "hip"),
        np.zeros((2, 3)),
        np.array([[-80.0, 10.0, 5.0], [20.0, 0.0, 0.0]]),
    )
    # Arms 1:2 at knee and ankle: half the ankle moment at the ankle, a quarter at the knee.
    assert_allclose(moments, [[-40.0, -20.0, 0.0], [10.0, 5.0, 0.0]])


def test_per_unit_potentials_do_not_depend_on_the_force(trial):
    muscle = (Muscle("vasti", {"knee": (0.045, 0.0, -0.01)}, force="f_vasti"),)
    weak = trial.assign(f_vasti=100.0 + 50 * np.sin(trial.time))
    strong = weak.assign(f_vasti=3 * weak.f_vasti)
    per_unit = [analyze(t, body_mass=70.0, muscles=muscle, per_unit=True) for t in (weak, strong)]
    assert "total" not in per_unit[0].source.values
    assert_allclose(per_unit[0].acceleration, per_unit[1].acceleration, rtol=1e-12)
    absolute = [analyze(t, body_mass=70.0, muscles=muscle) for t in (weak, strong)]
    ratio = absolute[1].acceleration.sel(source="vasti") / absolute[0].acceleration.sel(
        source="vasti"
    )
    assert_allclose(
        ratio.where(abs(absolute[0].acceleration.sel(source="vasti")) > 1e-6), 3.0, rtol=1e-9
    )
    # Per unit force the muscle's induced acceleration is the absolute one divided by f.
    force = weak.f_vasti.to_numpy()[:, None, None]
    assert_allclose(
        per_unit[0].acceleration.sel(source="vasti"),
        absolute[0].acceleration.sel(source="vasti") / force,
        rtol=1e-9,
        atol=1e-12,
    )


def test_muscle_checks():
    with pytest.raises(ModelError, match="unknown joint"):
        check_muscles((Muscle("m", {"elbow": (0.03,)}, force="f"),), MODEL)
    with pytest.raises(ModelError, match="100 %"):
        check_muscles(
            (
                Muscle("a", {"ankle": (-0.05,)}, share=("ankle", 0.6)),
                Muscle("b", {"ankle": (-0.05,)}, share=("ankle", 0.6)),
            ),
            MODEL,
        )
    with pytest.raises(ModelError, match="within 0"):
        Muscle("a", {"ankle": (-0.05,)}, share=("ankle", 1.5))
    with pytest.raises(ModelError, match="give one of a force column, a share"):
        Muscle("a", {"ankle": (-0.05,)})
    with pytest.raises(ModelError, match="must be > 0 N"):
        Muscle("a", {"ankle": (-0.05,)}, max_force=0.0)
    with pytest.raises(ModelError, match="path must be one of"):
        Muscle("a", {}, max_force=100.0, path="deltoid")
    warnings = check_muscles((Muscle("Soleus", {"ankle": (0.05,)}, share=("ankle", 1.0)),), MODEL)
    assert warnings and "wrong sign" in warnings[0]


def test_a_dorsiflexing_soleus_is_a_warning_in_the_notes(trial):
    result = analyze(
        trial, body_mass=70.0, muscles=(Muscle("soleus", {"ankle": (0.05,)}, share=("ankle", 0.5)),)
    )
    assert any("wrong sign" in note for note in result.attrs["notes"])


def test_a_missing_force_column_names_it(trial):
    with pytest.raises(InputError) as info:
        analyze(trial, body_mass=70.0, muscles=(Muscle("vasti", {"knee": (0.04,)}, force="f"),))
    assert info.value.column == "f"


def test_muscles_are_not_counted_twice_in_the_total(trial):
    # They split the joint moments that are sources already: the total stays the motion.
    plain = analyze(trial, body_mass=70.0, muscles=None)
    with_muscles = analyze(trial, body_mass=70.0, muscles="soleus-gastrocnemius")
    for name in VARIABLES:
        assert_allclose(
            with_muscles[name].sel(source="total"),
            plain[name].sel(source="total"),
            rtol=1e-12,
            atol=1e-9,
        )


@pytest.fixture(scope="module")
def walking():
    from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials

    right, left = walking_trials()[:2]
    return right, left, WALKING_BODY_MASS


def test_the_paper_pair_is_a_default_source_where_the_ankle_moment_is_known(trial):
    result = analyze(trial, body_mass=70.0)
    assert {"soleus", "gastrocnemius"} <= set(result.source.values)
    assert any("--muscles none turns them off" in note for note in result.attrs["notes"])
    assert "soleus" not in analyze(trial, body_mass=70.0, muscles=None).source.values
    # Without a plate or moment columns the muscles' forces are unknown: none, said so.
    bare = trial.drop(columns=[c for c in trial.columns if c.startswith(("grf", "cop", "m_"))])
    result = analyze(bare, body_mass=70.0)
    assert "soleus" not in result.source.values
    assert any("no muscle sources" in note for note in result.attrs["notes"])


def test_an_unloaded_muscle_says_which_set_has_it(trial):
    from inducedgait.plots.style import check_sources

    with pytest.raises(InputError, match="vasti is a muscle of --muscles lower-limb"):
        check_sources(analyze(trial, body_mass=70.0), ["vasti"])


def test_lower_limb_muscles_make_the_joint_moments_but_for_the_reserves(walking):
    from inducedgait.analysis.legs import load_trial, prepare_leg
    from inducedgait.analysis.muscles import muscle_moments_of
    from inducedgait.core.options import Options

    right, _, mass = walking
    leg = prepare_leg(load_trial(right), Options(body_mass=mass))
    moments, _ = leg.joint_moments()
    notes = []
    sources = muscle_moments_of(leg, leg.body, leg.kinematics, moments, "lower-limb", False, notes)
    total = sum(sources.moments.values())
    # The identity the optimiser holds per frame (round-off of moments of ~1e2 N m).
    assert_allclose(total + sources.reserve, moments, rtol=0, atol=1e-9)
    assert np.all(sources.force >= 0) and np.all(sources.force <= sources.max_force)
    assert any(note.startswith("static optimisation") for note in notes)


def test_the_lower_limb_sources_add_up_to_the_joint_sources(walking):
    right, _, mass = walking
    result = analyze(right, body_mass=mass, muscles="lower-limb")
    muscles = [str(m) for m in result.muscle.values]
    assert len(muscles) == 9 and set(muscles) <= set(result.source.values)
    parts = result.acceleration.sel(source=muscles).sum("source")
    joints = result.acceleration.sel(source=["ankle", "knee", "hip"]).sum("source")
    # What the reserves induce: each joint's acceleration per N m times its reserve.
    per_newton_metre = analyze(right, body_mass=mass, muscles=None, per_unit=True)
    reserves = sum(
        result.reserve_moment.sel(joint=joint, drop=True)
        * per_newton_metre.acceleration.sel(source=joint, drop=True)
        for joint in ("ankle", "knee", "hip")
    )
    # Linear superposition of one solve: round-off of accelerations of ~1e1 m/s².
    assert_allclose(parts + reserves, joints, rtol=0, atol=1e-9)


def test_a_muscles_potential_is_its_per_unit_source(walking):
    right, _, mass = walking
    result = analyze(right, body_mass=mass, muscles="lower-limb")
    per_unit = analyze(right, body_mass=mass, muscles="lower-limb", per_unit=True)
    for muscle in ("soleus", "vasti", "hamstrings"):
        # Two paths to the same solve: the potentials beside the shared forces, and a run
        # whose every muscle pulls 1 N (round-off of the solve).
        assert_allclose(
            result.potential_acceleration.sel(muscle=muscle),
            per_unit.acceleration.sel(source=muscle),
            rtol=1e-9,
            atol=1e-12,
        )


def test_perrys_phases_follow_the_other_foot(walking):
    from inducedgait.results.muscles import muscles_table, stance_phases

    right, left, mass = walking
    result = analyze(right, body_mass=mass, contralateral=left, muscles="lower-limb")
    phases = stance_phases(result)
    assert phases and all(p["events"] == "measured" for p in phases)
    other = result.other_contact_state.values.astype(str) != "swing"
    for phase in phases:
        first, toe_off, middle, strike, last = phase["bounds"]
        # The other foot leaves the ground at toe_off and lands at strike, inside the stance.
        assert other[toe_off - 1] and not other[toe_off]
        assert not other[strike - 1] and other[strike]
        assert first < toe_off < middle < strike < last
    table = muscles_table(result)
    # The sources that add up to the total do so in every phase's means too.
    summed = table[~table.source.isin([*result.attrs["parts"], "total"])]
    summed = summed.groupby(["stance", "phase"])[["hat_upward", "com_forward"]].sum()
    total = table[table.source == "total"].set_index(["stance", "phase"])
    assert_allclose(summed.values, total.loc[summed.index, ["hat_upward", "com_forward"]].values,
                    atol=1e-9)  # fmt: skip


def test_the_cost_exponent_reaches_static_optimisation(walking):
    from inducedgait.analysis.legs import load_trial, prepare_leg
    from inducedgait.analysis.muscles import muscle_moments_of
    from inducedgait.core.options import Options

    right, _, mass = walking
    leg = prepare_leg(load_trial(right), Options(body_mass=mass))
    moments, _ = leg.joint_moments()
    shared = {}
    for exponent in (2.0, 3.0):
        notes = []
        shared[exponent] = muscle_moments_of(
            leg, leg.body, leg.kinematics, moments, "lower-limb", False, notes, 1.0, exponent
        )
        total = sum(shared[exponent].moments.values()) + shared[exponent].reserve
        # The identity the optimiser holds per frame (round-off of moments of ~1e2 N m).
        assert_allclose(total, moments, rtol=0, atol=1e-9)
        assert any(("(f/F_max)^3 +" in n) == (exponent == 3.0) for n in notes)
    # A higher exponent spreads the moment over more muscles: the largest activation of a
    # frame falls on most frames (not a theorem per frame, so the median).
    peak = {p: np.nanmax(s.force / s.max_force, axis=1) for p, s in shared.items()}
    loaded = peak[2.0] > 0.05
    assert loaded.sum() > 50
    assert np.median(peak[3.0][loaded] / peak[2.0][loaded]) < 0.97


@pytest.mark.parametrize("exponent", ["1", "0.5", "nan"])
def test_an_exponent_of_one_or_less_is_refused_in_one_line(exponent, capsys, tmp_path):
    from inducedgait.cli import main

    walk = tmp_path / "walk.csv"
    example_trial().to_csv(walk, index=False)
    with pytest.raises(SystemExit) as stop:
        main(
            [
                "analyze",
                str(walk),
                "--activation-exponent",
                exponent,
                "--out",
                str(tmp_path / "out"),
            ]
        )
    assert stop.value.code == 2
    (error,) = capsys.readouterr().err.strip().splitlines()
    assert error.startswith("error: ") and "--activation-exponent" in error
    assert "minimiser not unique" in error
    assert not (tmp_path / "out").exists()
    with pytest.raises(InputError, match="activation exponent must be a number > 1"):
        analyze(example_trial(), body_mass=70.0, activation_exponent=1.0)
