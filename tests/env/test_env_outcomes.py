"""Physical outcomes through the env: a good grasp lifts (reward 1), a missed one does not (0);
user meshes and mass overrides reach the simulated body."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from dexgrasp_env.env import DexGraspEnv


@pytest.fixture(scope="module")
def env():
    env = DexGraspEnv(object_name="sugar_box", n_points=1024)
    yield env
    env.close()


def _hardcoded_action(obs):
    from dexgrasp_agents.planners.hardcoded import HardcodedPlanner

    return HardcodedPlanner().plan(obs, np.random.default_rng(0)).action()


def test_hardcoded_tripod_lifts_the_sugar_box(env):
    obs, _ = env.reset(seed=0)
    _, reward, _, _, info = env.step(_hardcoded_action(obs))
    assert info["is_success"] and reward == 1.0
    assert info["lift_height"] > 0.1  # the object rose with the hand
    assert all(info["finger_contact"][f] for f in ("th", "ff", "mf"))
    assert env.physics.object_pose()[0][2] > info["initial_object_pose"][2] + 0.1


def test_an_object_that_slips_in_the_hand_is_not_lifted():
    """At 1 kg the sugar box slides 7 cm down through the tripod but stays held, off the table:
    only the rule that the object rises with the wrist (``lift_ratio``) fails it. Measured
    2026-12: object 0.141 m up against the wrist's 0.208 m, all three pads in contact; at its
    real mass the same tripod lifts it (test above). Before, dropping that term passed every
    test (docs/testing.md)."""
    env = DexGraspEnv(object_name="sugar_box", n_points=1024, object_mass=1.0)
    try:
        obs, _ = env.reset(seed=0)
        _, reward, _, _, info = env.step(_hardcoded_action(obs))
        assert all(info["finger_contact"][f] for f in ("th", "ff", "mf"))
        assert not env.physics.object_table_contact() and info["lift_height"] > 0.05
        assert info["lift_height"] < 0.8 * info["wrist_rise"]
        assert not info["is_success"] and reward == 0.0
    finally:
        env.close()


def test_missed_grasp_lifts_nothing(env):
    obs, _ = env.reset(seed=0)
    action = _hardcoded_action(obs)
    action["q"][0] += 0.2  # 20 cm beside the object
    _, reward, _, _, info = env.step(action)
    assert not info["is_success"] and reward == 0.0
    assert abs(info["lift_height"]) < 0.01
    assert env.physics.object_table_contact()


def test_user_mesh_and_mass_override(tmp_path):
    path = tmp_path / "brick.obj"
    trimesh.creation.box(extents=(0.05, 0.08, 0.12)).export(path)
    env = DexGraspEnv(
        object_path=str(path),
        object_mass=0.25,
        point_cloud_mode="surface",
        n_points=128,
    )
    obs, info = env.reset(seed=0)
    body = env.model.body("object").id
    assert env.model.body_mass[body] == pytest.approx(0.25)
    assert info["object"] == "brick"
    assert obs["point_cloud"][:, 2].max() == pytest.approx(
        0.12, abs=2e-3
    )  # stands 12 cm tall
    env.close()
