"""The Franka + Allegro adapter's frames against stand-ins of its three libraries: the wrist
pose becomes the flange target through the hand-mount transform, the hand targets go to the
driver's topic, and the RealSense depth lands in the base frame through the calibration."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest
from fake_real import fake_franky, fake_realsense, fake_roslibpy

from dexgrasp_agents.robot.config import FrankaAllegroConfig, RobotConfig
from dexgrasp_agents.robot.factory import make_robot
from dexgrasp_agents.robot.frames import make_transform, pose_to_transform
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.rotations import rot_x, rot_y, rot_z

T_FLANGE_PALM = make_transform(rot_z(0.3) @ rot_y(-np.pi / 2), [0.01, -0.02, 0.11])
T_BASE_CAMERA = make_transform(rot_x(np.pi), [0.1, 0.0, 0.5])  # looking straight down


@pytest.fixture
def franka(monkeypatch, tmp_path):
    joints = np.linspace(0.0, 0.6, 16)
    franky = fake_franky(([0.45, 0.05, 0.35], [1.0, 0.0, 0.0, 0.0]))  # x y z w: tool down
    ros = fake_roslibpy(joints)
    for name, mod in (("franky", franky), ("roslibpy", ros),
                      ("pyrealsense2", fake_realsense(0.4))):
        monkeypatch.setitem(sys.modules, name, mod)
    calib = tmp_path / "cameras.json"
    calib.write_text(json.dumps({"frame": "base", "cameras": [
        {"name": "top", "serial": "42", "T_base_camera": T_BASE_CAMERA.tolist()}]}))
    cfg = FrankaAllegroConfig(calibration=str(calib), t_flange_palm=T_FLANGE_PALM.tolist())
    robot = make_robot("franka_allegro", RobotConfig(franka_allegro=cfg))
    return robot, franky, ros, joints


def test_the_wrist_pose_goes_through_the_hand_mount_transform(franka):
    robot, franky, ros, joints = franka
    with robot:
        state = robot.read_state()
        arm = franky.instances[0]
        t_base_flange = make_transform(rot_x(np.pi), [0.45, 0.05, 0.35])
        np.testing.assert_allclose(pose_to_transform(state["wrist_position"],
                                                     state["wrist_quaternion"]),
                                   t_base_flange @ T_FLANGE_PALM, atol=1e-12)
        np.testing.assert_allclose(state["hand_joints"], joints)
        action = {k: np.array(v) for k, v in state.items() if k != "arm_joints"}
        action["wrist_position"] = action["wrist_position"] + [0.01, 0.0, -0.02]
        action["hand_joints"] = joints + 0.05
        sent = robot.send_action(action)
        assert sent["clipped"] == ()
        motion, asynchronous = arm.moves[-1]
        assert asynchronous and motion.reference == "absolute"
        x, y, z, w = motion.target.quaternion
        target = make_transform(np.eye(3), motion.target.translation)
        target[:3, :3] = pose_to_transform([0, 0, 0], [w, x, y, z])[:3, :3]
        # the flange target carries the palm exactly to the commanded pose
        np.testing.assert_allclose(target @ T_FLANGE_PALM,
                                   pose_to_transform(sent["wrist_position"],
                                                     sent["wrist_quaternion"]), atol=1e-9)
        topic, message = ros.published[-1]
        assert topic == "/allegroHand_0/joint_cmd"
        np.testing.assert_allclose(message["position"], joints + 0.05)
        assert robot.read_state()["wrist_position"] == pytest.approx(sent["wrist_position"])


def test_realsense_depth_lands_in_the_base_frame(franka):
    robot, *_ = franka
    with robot:
        cloud = robot.get_observation()["point_cloud"]
    assert len(cloud) == 64 * 48
    np.testing.assert_allclose(cloud[:, 2], 0.5 - 0.4, atol=1e-9)  # the wall is the table
    np.testing.assert_allclose(cloud[:, :2].mean(axis=0), [0.1, 0.0], atol=1e-9)


def test_dry_run_moves_nothing(franka, monkeypatch):
    robot, franky, ros, _ = franka
    robot.dry_run = True
    with robot:
        state = robot.read_state()
        robot.send_action({k: v for k, v in state.items() if k != "arm_joints"})
    assert franky.instances[0].moves == [] and ros.published == []


def test_the_adapter_needs_a_calibration_and_a_hand_mount(monkeypatch):
    for name, mod in (("franky", fake_franky(([0, 0, 0], [0, 0, 0, 1]))),
                      ("roslibpy", fake_roslibpy(np.zeros(16))),
                      ("pyrealsense2", fake_realsense(1.0))):
        monkeypatch.setitem(sys.modules, name, mod)
    with pytest.raises(InvalidArgumentError, match="calibration"):
        make_robot("franka_allegro", RobotConfig())
    cfg = FrankaAllegroConfig(calibration="cameras.yaml")
    with pytest.raises(InvalidArgumentError, match="t_flange_palm"):
        make_robot("franka_allegro", RobotConfig(franka_allegro=cfg))
