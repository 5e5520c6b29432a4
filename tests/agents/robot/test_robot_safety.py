"""The Robot protocol's guards: safety limits applied to every command (and reported), dry run,
the connection guard, LeRobot-style features; the action <-> q conversion."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_agents.robot.action import action_from_q, q_from_action
from dexgrasp_agents.robot.errors import LimitViolationError, RobotNotConnectedError
from dexgrasp_agents.robot.recording import RecordingRobot
from dexgrasp_agents.robot.safety import SafetyLimits
from dexgrasp_env.errors import InvalidArgumentError, UnknownNameError
from dexgrasp_env.hand.layout import OPEN_FINGERS

START_Q = np.r_[0.0, 0.0, 0.4, 0.3, 0.1, -0.2, OPEN_FINGERS]


def _robot(**kw) -> RecordingRobot:
    state = action_from_q(START_Q, np.eye(4))
    return RecordingRobot(np.zeros((10, 3)), state, **kw)


def _inside(limits: SafetyLimits, sent: dict) -> bool:
    j, p = sent["hand_joints"], sent["wrist_position"]
    return bool(np.all(j >= np.array(limits.joint_lower) - 1e-12)
                and np.all(j <= np.array(limits.joint_upper) + 1e-12)
                and np.all(p >= np.array(limits.workspace_lower) - 1e-12)
                and np.all(p <= np.array(limits.workspace_upper) + 1e-12))


def test_out_of_limit_command_is_clipped_and_the_returned_action_says_so():
    robot = _robot()
    with robot:
        action = action_from_q(START_Q, np.eye(4))
        action["hand_joints"][1] = 5.0                # ffj1 far above its limit (1.61 rad)
        action["wrist_position"] = np.array([0.0, 0.0, 2.0])  # above the workspace (0.75 m)
        sent = robot.send_action(action)
    assert "joint_limit:ffj1" in sent["clipped"] and "workspace:z" in sent["clipped"]
    assert "joint_step:ffj1" in sent["clipped"] and "wrist_step" in sent["clipped"]
    step, wrist_step, _ = robot.limits.step_limits(robot.control_rate)
    assert sent["hand_joints"][1] == pytest.approx(OPEN_FINGERS[1] + step)
    assert sent["wrist_position"][2] == pytest.approx(0.4 + wrist_step)
    np.testing.assert_allclose(robot.commands[-1]["hand_joints"], sent["hand_joints"])
    assert _inside(robot.limits, sent)


def test_a_command_within_limits_is_sent_unchanged():
    robot = _robot()
    with robot:
        q = START_Q.copy()
        q[6] += 0.05
        q[2] += 0.01
        sent = robot.send_action(action_from_q(q, np.eye(4)))
    assert sent["clipped"] == ()
    np.testing.assert_allclose(q_from_action(sent, np.eye(4), START_Q), q, atol=1e-9)


def test_random_commands_never_leave_the_limits():
    rng = np.random.default_rng(3)
    robot = _robot()
    limits = robot.limits
    step, wrist_step, rot_step = limits.step_limits(robot.control_rate)
    with robot:
        previous = robot.read_state()
        for _ in range(200):
            q = START_Q + rng.normal(0, 1.0, 22)
            sent = robot.send_action(action_from_q(q, np.eye(4)))
            assert _inside(limits, sent)
            assert np.abs(sent["hand_joints"] - previous["hand_joints"]).max() <= step + 1e-9
            assert np.linalg.norm(sent["wrist_position"] - previous["wrist_position"]) <= \
                wrist_step + 1e-9
            dot = abs(float(sent["wrist_quaternion"] @ previous["wrist_quaternion"]))
            assert 2 * np.arccos(min(1.0, dot)) <= rot_step + 1e-6
            previous = sent


def test_raise_mode_refuses_and_sends_nothing():
    robot = _robot(limits=SafetyLimits(on_violation="raise"))
    with robot:
        action = action_from_q(START_Q, np.eye(4))
        action["hand_joints"][0] = -2.0
        with pytest.raises(LimitViolationError, match="joint_limit:ffj0"):
            robot.send_action(action)
    assert robot.commands == []


def test_dry_run_checks_and_returns_but_transmits_nothing():
    robot = _robot(dry_run=True)
    with robot:
        action = action_from_q(START_Q, np.eye(4))
        action["hand_joints"][1] = 5.0
        sent = robot.send_action(action)
    assert sent["dry_run"] is True and "joint_limit:ffj1" in sent["clipped"]
    assert robot.commands == []


def test_commands_and_readings_need_a_connection():
    robot = _robot()
    with pytest.raises(RobotNotConnectedError, match="connect"):
        robot.send_action(action_from_q(START_Q, np.eye(4)))
    with pytest.raises(RobotNotConnectedError):
        robot.get_observation()
    with robot:
        assert robot.is_connected
    assert not robot.is_connected


def test_features_describe_every_key():
    robot = _robot()
    with robot:
        obs = robot.get_observation()
    assert set(obs) == set(robot.observation_features)
    for key, spec in robot.action_features.items():
        assert spec["shape"] == np.shape(action_from_q(START_Q, np.eye(4))[key])


def test_malformed_actions_and_limits_are_refused():
    robot = _robot()
    with robot:
        with pytest.raises(InvalidArgumentError, match="missing"):
            robot.send_action({"hand_joints": np.zeros(16)})
        bad = action_from_q(START_Q, np.eye(4))
        bad["wrist_position"] = np.array([np.nan, 0, 0])
        with pytest.raises(InvalidArgumentError, match="finite"):
            robot.send_action(bad)
    with pytest.raises(InvalidArgumentError, match="workspace"):
        SafetyLimits(workspace_lower=(0, 0, 1), workspace_upper=(1, 1, 0.5))
    with pytest.raises(UnknownNameError, match="clip"):
        SafetyLimits(on_violation="ignore")


def test_action_round_trip_through_a_base_frame():
    rng = np.random.default_rng(0)
    from dexgrasp_agents.robot.frames import make_transform
    from dexgrasp_env.rotations import rot_z

    t_base_world = make_transform(rot_z(0.7), [0.5, -0.2, 0.1])
    for _ in range(20):
        q = START_Q.copy()
        q[3:6] = rng.uniform([-3, -1.4, -3], [3, 1.4, 3])
        action = action_from_q(q, t_base_world)
        back = q_from_action(action, np.linalg.inv(t_base_world), reference=q)
        np.testing.assert_allclose(back, q, atol=1e-9)
