"""Fixtures shared by the planner tests."""

from __future__ import annotations

import gymnasium as gym
import pytest

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0


@pytest.fixture(scope="module")
def observation():
    """DexGrasp-v0's camera observation of the sugar box at ``reset(seed=0)``."""
    env = gym.make("DexGrasp-v0", object_name="sugar_box")
    obs, _ = env.reset(seed=0)
    env.close()
    return obs
