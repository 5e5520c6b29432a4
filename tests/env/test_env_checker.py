"""Gymnasium's own checker on every catalog object, and one full camera-mode configuration."""

from __future__ import annotations

import pytest
from envtools import FAST, fast_env
from gymnasium.utils.env_checker import check_env

from dexgrasp_env.env import DexGraspEnv
from dexgrasp_env.objects import list_objects

# The action Box is the joint limits / +-50 N (physical units), not the [-1, 1] Gymnasium suggests.
pytestmark = pytest.mark.filterwarnings("ignore:.*symmetric and normalized space")


@pytest.mark.parametrize("name", list_objects())
def test_check_env_every_object(name):
    env = fast_env(name)
    try:
        check_env(env.unwrapped, skip_render_check=True)
    finally:
        env.close()


@pytest.mark.parametrize("protocol", ["lift", "six_direction", "tabletop"])
def test_check_env_cameras(protocol):
    env = DexGraspEnv(
        object_name="tomato_soup_can",
        protocol=protocol,
        execution_config=FAST,
        n_points=512,
        point_noise=0.002,
    )
    try:
        check_env(env.unwrapped, skip_render_check=True)
    finally:
        env.close()


def test_check_env_with_render_checks():
    """Only ``rgb_array`` is declared, so the full checker (it re-creates the env per declared
    render mode) is safe headless."""
    import gymnasium as gym

    import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0

    env = gym.make(
        "DexGrasp-v0",
        object_name="gelatin_box",
        render_mode="rgb_array",
        point_cloud_mode="surface",
        n_points=128,
        execution_config=FAST,
    )
    try:
        check_env(env.unwrapped)
    finally:
        env.close()


def test_check_env_dexgraspbench_preset():
    """DexGraspBench's evaluator setting: its physics preset and a 0.1 kg object."""
    env = fast_env(
        "soda_can", protocol="six_direction", physics="dexgraspbench", object_mass=0.1
    )
    try:
        check_env(env.unwrapped, skip_render_check=True)
        assert env.model.opt.timestep == 0.004
        assert env.model.body_mass[env.model.body("object").id] == 0.1
    finally:
        env.close()
