"""``DexGrasp-v0`` with another hand: a hand registered in a test runs the env (its own poses
reach the scene), and an unknown hand is refused naming the registered ones."""

from __future__ import annotations

from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0
from dexgrasp_agents.planners.hardcoded import TRIPOD_FINGERS, HardcodedPlanner
from dexgrasp_env.errors import UnknownNameError
from dexgrasp_env.hand import HANDS
from dexgrasp_env.hand.allegro import allegro_spec

COPY = replace(allegro_spec(), name="allegro_test", park_wrist=(0.05, 0.0, 0.55))
"""The Allegro under another name, parked elsewhere: what the env does with it is seen."""


def test_a_hand_registered_in_a_test_runs_the_env() -> None:
    with HANDS.registered(COPY):
        env = gym.make("DexGrasp-v0", object_name="sugar_box", hand="allegro_test",
                       point_cloud_mode="surface", n_points=256)
        try:
            obs, _ = env.reset(seed=0)
            assert env.unwrapped.physics.hand is COPY and env.unwrapped.hand is COPY
            np.testing.assert_allclose(obs["hand_q"][:3], COPY.park_wrist, atol=3e-3)
            planner = HardcodedPlanner(hand="allegro_test", fingers=TRIPOD_FINGERS)
            info = env.step(planner.plan(obs, np.random.default_rng(0)).action())[4]
        finally:
            env.close()
    assert info["is_success"], info
    assert set(info["finger_contact"]) == set(COPY.grasp_fingers)


def test_unknown_hands_are_refused_by_the_env_naming_the_choices() -> None:
    with pytest.raises(UnknownNameError, match=r"unknown hand 'allegro_test'; valid choices: allegro, builtin"):
        gym.make("DexGrasp-v0", hand="allegro_test")


def test_the_hardcoded_tripod_refuses_a_hand_it_was_not_tuned_for() -> None:
    from dexgrasp_env.errors import InvalidArgumentError

    with HANDS.registered(COPY), pytest.raises(InvalidArgumentError, match="tuned for the hands allegro"):
        HardcodedPlanner(hand="allegro_test")


def test_the_leap_hand_resets_and_steps_a_lift() -> None:
    """``hand="leap"`` builds the LEAP scene: its joints, its park pose (ring j0, its MCP flexion,
    at -0.19; the Allegro's is j1), its servos; a plan (the parked hand lowered onto the box,
    fingers a quarter closed) runs through the lift protocol."""
    env = gym.make("DexGrasp-v0", object_name="sugar_box", hand="leap", point_cloud_mode="surface",
                   n_points=256)
    try:
        obs, _ = env.reset(seed=0)
        physics = env.unwrapped.physics
        assert physics.hand.name == "leap"
        assert np.allclose(physics.model.actuator("ffj0").forcerange, [-0.28, 0.28])
        np.testing.assert_allclose(obs["hand_q"][14:16], [-0.19, 0.0], atol=1e-2)
        q = np.array(obs["hand_q"], float)
        q[:3] = [obs["point_cloud"][:, 0].mean() - 0.05, obs["point_cloud"][:, 1].mean(), 0.3]
        q[6:] = 0.25 * env.unwrapped._hand_limits[6:, 1]  # a quarter of each closing range
        info = env.step({"q": q.astype(np.float32), "contact_forces": np.zeros((3, 3), np.float32)})[4]
    finally:
        env.close()
    assert not info["diverged"] and set(info["finger_contact"]) == {"th", "ff", "mf"}
    assert info["protocol"] == "lift" and info["sim_steps"] > 0 and not info["is_success"]
