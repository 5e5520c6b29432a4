"""The env's reset poses (one source with the dataset, explicit poses) and its pre-grasp action."""

from __future__ import annotations

import numpy as np
import pytest
from envtools import fast_env

from dexgrasp_env.hand.approach import pregrasp_configuration
from dexgrasp_env.objects import eval_rest_index, rest_poses
from dexgrasp_env.rotations import quat_to_mat


@pytest.fixture(scope="module")
def env():
    env = fast_env("sugar_box", yaw_range=0.0, xy_range=0.0, settle_time=0.0)
    yield env
    env.close()


def test_rest_pose_k_is_rest_poses_k(env):
    """Without yaw or offset the placed orientation is exactly that of ``rest_poses``."""
    poses = rest_poses(env.asset)
    for k in range(len(poses)):
        _, info = env.reset(seed=0, options={"rest_pose": k})
        assert np.allclose(info["object_pose"][3:], poses[k].quat, atol=1e-12), k
        assert np.allclose(info["object_pose"][:3], poses[k].position, atol=1e-12), k
    k = eval_rest_index(env.asset)
    down = np.array([0.0, 0.0, -1.0])
    tilt = quat_to_mat(poses[k].quat).T @ down @ (quat_to_mat(env.asset.eval_quat).T @ down)
    assert abs(tilt) > np.cos(np.radians(5.0))  # the catalog pose, or the box upside down


def test_object_pose_places_the_object_exactly(env):
    pose = np.r_[0.05, -0.03, 0.3, np.cos(0.3), 0.0, np.sin(0.3), 0.0]
    _, info = env.reset(seed=0, options={"object_pose": pose})
    assert np.allclose(info["object_pose"], pose, atol=1e-12)
    assert info["yaw"] == 0.0 and np.array_equal(info["offset"], np.zeros(2))
    _, again = env.reset(seed=7, options={"object_pose": pose * 2})  # unnormalised quaternion
    assert np.allclose(again["object_pose"], np.r_[pose[:3] * 2, pose[3:]], atol=1e-12)


def test_the_pregrasp_action_reaches_the_executor(env):
    obs, _ = env.reset(seed=0)
    action = env.action_space.sample()
    action.pop("pregrasp_q")
    _, _, _, _, info = env.step(action)
    assert info["pregrasp_source"] == "default" and not info["diverged"]
    env.reset(seed=0)
    action["pregrasp_q"] = pregrasp_configuration(action["q"], 0.05).astype(np.float32)
    _, _, _, _, info = env.step(action)
    assert info["pregrasp_source"] == "plan" and info["warnings"] == []
    assert "pregrasp_q" in env.action_space.spaces
