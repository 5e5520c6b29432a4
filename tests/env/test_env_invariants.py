"""Invariants of DexGrasp-v0: seeding, spaces, memory, placement, rest poses, reward terms."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from envtools import fast_env

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0
from dexgrasp_env.hand.layout import JOINT_NAMES


@pytest.fixture(scope="module")
def env():
    env = fast_env("sugar_box")
    yield env
    env.close()


def _tilt_axis(quat: np.ndarray) -> np.ndarray:
    """World z expressed in the object frame (yaw-invariant description of a rest pose)."""
    w, x, y, z = quat
    return np.array([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)])


def test_gym_make_and_spaces_are_finite():
    env = gym.make(
        "DexGrasp-v0",
        object_name="gelatin_box",
        point_cloud_mode="surface",
        n_points=64,
    )
    obs, _info = env.reset(seed=0)
    for space in (*env.observation_space.values(), *env.action_space.values()):
        assert np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high))
    assert (
        obs["point_cloud"].shape == (64, 3) and obs["point_cloud"].dtype == np.float32
    )
    assert env.observation_space.contains(obs)
    assert env.unwrapped.physics.model is env.unwrapped.model
    env.close()


def test_same_seed_same_observation_and_outcome(env):
    from dexgrasp_agents.planners.hardcoded import HardcodedPlanner

    outcomes = []
    for _ in range(2):
        obs, info = env.reset(seed=7)
        action = HardcodedPlanner().plan(obs, np.random.default_rng(0)).action()
        outcomes.append((obs, info, *env.step(action)))
    (o1, i1, so1, r1, *_, f1), (o2, i2, so2, r2, *_, f2) = outcomes
    assert np.array_equal(o1["point_cloud"], o2["point_cloud"])
    assert np.array_equal(i1["object_pose"], i2["object_pose"])
    assert r1 == r2 and f1["sim_steps"] == f2["sim_steps"]
    assert f1["lift_height"] == f2["lift_height"] and np.array_equal(
        so1["hand_q"], so2["hand_q"]
    )


def test_different_seeds_different_initial_states(env):
    poses = [env.reset(seed=s)[1]["object_pose"] for s in range(4)]
    clouds = [env.reset(seed=s)[0]["point_cloud"] for s in range(4)]
    for a in range(4):
        for b in range(a + 1, 4):
            assert np.linalg.norm(poses[a][:2] - poses[b][:2]) > 1e-4
            assert not np.allclose(clouds[a], clouds[b])


def test_placement_within_documented_ranges_and_settled(env):
    for seed in range(5):
        _, info = env.reset(seed=seed)
        assert abs(info["yaw"]) <= np.deg2rad(30) and np.all(
            np.abs(info["offset"]) <= 0.02
        )
        pos = info["object_pose"][:3]
        assert np.all(np.abs(pos[:2] - info["offset"]) < 5e-3)  # rests where it was put
        assert env.physics.object_table_contact()
        assert np.abs(env.data.qvel[-6:]).max() < 0.05  # at rest after settling


def test_observations_in_space_finite_and_not_shared(env):
    obs_a, _info_a = env.reset(seed=1)
    obs_b, _info_b = env.reset(seed=1)
    for key in obs_a:
        assert np.all(np.isfinite(obs_a[key]))
        assert not np.shares_memory(obs_a[key], obs_b[key])
    assert env.observation_space.contains(obs_a)
    obs_a["point_cloud"][:] = 0.0
    assert not np.allclose(obs_b["point_cloud"], 0.0)


def test_reward_is_sum_of_terms_and_info_has_every_term(env):
    _obs, _ = env.reset(seed=2)
    action = env.action_space.sample()
    _, reward, terminated, truncated, info = env.step(action)
    assert terminated and not truncated
    assert reward == sum(info["reward_terms"].values())
    assert info["reward_terms"]["success"] == float(info["is_success"])
    for key in (
        "is_success",
        "sim_steps",
        "lift_height",
        "finger_contact",
        "max_penetration",
        "approach_collision",
        "clipped_joints",
        "phase_times",
        "initial_object_pose",
    ):
        assert key in info
    assert "wall_time" not in info and env.last_wall_time > 0


def test_out_of_limit_action_is_clipped_and_reported(env):
    env.reset(seed=0)
    action = env.action_space.sample()
    action["q"][2] = 2.0  # wrist_z far above its 0.8 m limit
    action["contact_forces"][0, 0] = 500.0
    _, _, _, _, info = env.step(action)
    assert JOINT_NAMES[2] in info["clipped_joints"] and info["forces_clipped"]
    assert env.physics.hand_q()[2] <= env.model.joint("wrist_z").range[1] + 1e-3


def test_rest_pose_option_places_different_poses(env):
    _, info0 = env.reset(seed=0, options={"rest_pose": 0})
    axis0 = _tilt_axis(info0["object_pose"][3:])
    _, info1 = env.reset(seed=0, options={"rest_pose": 1})
    axis1 = _tilt_axis(info1["object_pose"][3:])
    assert info0["rest_pose"] == 0 and info1["rest_pose"] == 1
    assert np.degrees(np.arccos(np.clip(axis0 @ axis1, -1, 1))) > 20.0
    assert env.physics.object_table_contact()


def test_object_name_option_rebuilds_the_scene(env):
    model = env.model
    obs, info = env.reset(seed=0, options={"object_name": "tomato_soup_can"})
    assert info["object"] == "tomato_soup_can" and env.model is not model
    assert env.observation_space.contains(obs)
    env.reset(seed=0, options={"object_name": "sugar_box"})
