"""Grasp execution: physical outcomes of analytic, missed and open-hand plans; input errors."""

from __future__ import annotations

import numpy as np
import pytest

from sim_support import place
from dexgrasp_env.errors import InvalidArgumentError, UnknownNameError
from dexgrasp_env.execution import ExecutionConfig, execute_plan, list_protocols
from dexgrasp_env.hand.layout import JOINT_NAMES, OPEN_FINGERS

NO_FORCE = np.zeros((3, 3))
YAW90 = np.pi / 2  # the sugar box's 4.4 cm side along world x


@pytest.fixture
def pinched_box(make_physics, box_pinch):
    asset, phys = make_physics("sugar_box")
    pos, quat = place(phys, asset, yaw=YAW90)
    return asset, phys, box_pinch(phys, asset), (pos, quat)


def test_antipodal_pinch_lifts_the_box(pinched_box):
    asset, phys, q, (pos, _) = pinched_box
    info = execute_plan(phys, q, NO_FORCE)
    assert info["is_success"], info
    assert info["lift_height"] > 0.8 * info["wrist_rise"] > 0.1
    assert all(info["finger_contact"].values())
    assert not info["approach_collision"]
    assert 0.0 < info["max_penetration"] < 0.012  # compliant pads, a few mm
    assert info["clipped_joints"] == []
    assert info["sim_steps"] == round(sum(info["phase_times"].values()) / phys.model.opt.timestep)


def test_a_20cm_miss_never_succeeds(pinched_box):
    _, phys, q, _ = pinched_box
    missed = q.copy()
    missed[1] += 0.20
    info = execute_plan(phys, missed, NO_FORCE)
    assert not info["is_success"]
    assert info["lift_height"] < 0.01
    assert not any(info["finger_contact"].values())


def test_an_open_hand_lifts_nothing(pinched_box):
    _, phys, q, _ = pinched_box
    open_hand = q.copy()
    open_hand[6:] = OPEN_FINGERS
    info = execute_plan(phys, open_hand, NO_FORCE)
    assert not info["is_success"]
    assert info["lift_height"] < 0.01


def test_out_of_range_targets_are_clipped_and_named(pinched_box):
    _, phys, q, _ = pinched_box
    wild = q.copy()
    wild[JOINT_NAMES.index("ffj1")] = 5.0
    wild[JOINT_NAMES.index("thj0")] = -1.0
    info = execute_plan(phys, wild, NO_FORCE, config=ExecutionConfig(lift_time=0.2,
                                                                     hold_time=0.1))
    assert info["clipped_joints"] == ["ffj1", "thj0"]
    assert np.all(np.isfinite(phys.hand_q()))


@pytest.mark.parametrize("bad, match", [
    (np.zeros(21), r"shape \(22,\)"),
    (np.r_[np.zeros(7), np.nan, np.zeros(14)], r"ffj1"),
])
def test_bad_q_raises_naming_the_value(make_physics, bad, match):
    _, phys = make_physics("sugar_box")
    with pytest.raises(InvalidArgumentError, match=match):
        execute_plan(phys, bad, NO_FORCE)
    with pytest.raises(InvalidArgumentError, match=match):
        phys.set_hand_q(bad)


def test_bad_forces_and_protocol_raise(make_physics):
    _, phys = make_physics("sugar_box")
    q = np.zeros(22)
    with pytest.raises(InvalidArgumentError, match=r"contact_forces.*\(3, 3\)"):
        execute_plan(phys, q, np.zeros(9))
    with pytest.raises(UnknownNameError, match="valid choices: lift, six_direction, tabletop"):
        execute_plan(phys, q, NO_FORCE, protocol="shake")
    assert list_protocols() == ("lift", "six_direction", "tabletop")


def test_six_direction_reports_every_push_and_restores_the_model(pinched_box):
    _, phys, q, _ = pinched_box
    gravity = phys.model.opt.gravity.copy()
    mass = phys.model.body_mass[phys.index.object_body]
    info = execute_plan(phys, q, NO_FORCE, protocol="six_direction",
                        config=ExecutionConfig(push_mass=0.1))
    assert list(info["directions"]) == ["-x", "+x", "-y", "+y", "-z", "+z"]
    assert info["push_mass"] == pytest.approx(0.1)
    # the pinch holds against 1 N in every direction: measured 10-11.5 mm and 4-6 deg from the
    # pose before the grasp (most of it from forming the grasp), against the limits 5 cm and
    # 15 deg (the old check, is_success == all(successes), held for any verdict)
    assert info["is_success"] is True
    for name, d in info["directions"].items():
        assert d["success"] and d["displacement"] < 0.02 and d["rotation"] < np.deg2rad(10), name
    assert info["object_displacement"] == max(d["displacement"] for d in info["directions"].values())
    assert np.array_equal(phys.model.opt.gravity, gravity)
    assert phys.model.body_mass[phys.index.object_body] == mass


def test_six_direction_fails_an_open_hand_at_its_first_push(pinched_box):
    """The protocol stops at the first direction that moves the object 5 cm or turns it 15 deg:
    with no grip the first push (-x) carries the floating box away."""
    _, phys, q, _ = pinched_box
    open_hand = q.copy()
    open_hand[6:] = OPEN_FINGERS
    info = execute_plan(phys, open_hand, NO_FORCE, protocol="six_direction",
                        config=ExecutionConfig(push_mass=0.1))
    assert info["is_success"] is False
    assert list(info["directions"]) == ["-x"] and not info["directions"]["-x"]["success"]
    first = info["directions"]["-x"]
    assert first["displacement"] >= 0.05 or first["rotation"] >= np.deg2rad(15)
