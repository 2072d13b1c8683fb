"""The power split and work per phase."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from inducedgait import analyze, example_trial
from inducedgait.results.summary import power_split, work_table


@pytest.fixture(scope="module")
def result():
    return analyze(example_trial(), body_mass=70.0, cutoff=None)


#: A stance within the squat's record (its foot never leaves the ground, so the whole-record
#: stance is partial and has no work): heel strike at 0.5 s, toe off at 3.5 s.
STRIKE, TOE_OFF = 0.5, 3.5


@pytest.fixture(scope="module")
def stood(result):
    held = (result.time >= STRIKE) & (result.time <= TOE_OFF)
    return result.assign(contact=result.contact & held)


def test_the_parts_add_up_to_the_power_to_hat_and_leg(result):
    split = power_split(result)
    total = (result.power_linear + result.power_angular).sum("segment")
    assert_allclose(split.sum("part"), total, rtol=1e-12, atol=1e-9)
    # The HAT's horizontal part by hand from the stored numbers.
    hat = result.sel(segment="hat")
    by_hand = (
        hat.segment_mass * hat.acceleration.sel(component="x") * hat.com_velocity.sel(component="x")
    )
    assert_allclose(split.sel(part="hat_horizontal"), by_hand, rtol=1e-12)


def test_the_total_sources_work_over_stance_is_the_change_of_kinetic_energy(stood):
    # The example is consistent: the total induced motion is the measured one, so its power is
    # dT/dt and its work over the stance is T(toe off) - T(heel strike).
    speed = stood.com_velocity
    kinetic = 0.5 * (stood.segment_mass * (speed**2).sum("component")) + 0.5 * (
        stood.segment_inertia * stood.angular_velocity**2
    )
    kinetic = kinetic.sum("segment").values
    work = work_table(stood)
    stance = work[(work.phase == "stance") & (work.source == "total") & (work.part == "total")]
    first, last = np.flatnonzero(stood.contact.values)[[0, -1]]
    # Trapezoid over 3 s at 100 Hz of a smooth power: ~1e-4 J against ΔT ~ 1 J.
    assert_allclose(stance.work.item(), kinetic[last] - kinetic[first], atol=2e-3)


def test_muscle_work_is_the_integral_of_joint_power(stood):
    work = work_table(stood)
    muscles = work[(work.phase == "stance") & (work.source == "muscles")].work.item()
    held = stood.contact.values
    power = stood.joint_power.sel(joint=["ankle", "knee", "hip"]).sum("joint").values[held]
    time = stood.time.values[held]
    # The bound is round-off of the integral of |power|.
    scale = np.trapezoid(np.abs(power), time)
    assert_allclose(muscles, np.trapezoid(power, time), rtol=0, atol=1e-12 * scale)


def test_a_stance_cut_by_the_record_has_no_work(result):
    # The squat's foot never leaves the ground: neither its heel strike nor its toe off is in
    # the record, so the numbers would be a fragment of a stance (and its push-off not one).
    assert work_table(result).empty


def test_a_stance_cut_by_frames_not_analysed_stays_out_of_the_work_and_the_checks():
    from inducedgait.results.validation import validation_summary
    from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials

    walk = analyze(walking_trials()[0], body_mass=WALKING_BODY_MASS)
    whole = work_table(walk)
    stances = sorted(set(whole[whole.phase == "stance"].start))
    assert len(stances) == 2
    # The frame just after the first stance's toe off becomes unmeasured: NaN everywhere.
    contact = walk.contact.values
    after = int(np.flatnonzero(contact[:-1] & ~contact[1:])[0]) + 1
    analysed = np.ones(contact.size, dtype=bool)
    analysed[after] = False
    cut = walk.assign(analysed=("time", analysed))
    for name in ("power_linear", "power_angular", "joint_power"):
        cut[name] = cut[name].where(cut.analysed)
    work = work_table(cut)
    assert sorted(set(work[work.phase == "stance"].start)) == stances[1:]
    assert np.isfinite(work.work).all()
    checks = validation_summary(cut)
    assert set(checks.start.round(6)) == {round(stances[1], 6)}
    assert np.isfinite(checks[checks.check == "power"].rms).all()
