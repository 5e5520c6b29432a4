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
