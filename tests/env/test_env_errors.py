"""Bad input to DexGrasp-v0 raises DexGraspError subclasses that name the value and the choices."""

from __future__ import annotations

import numpy as np
import pytest
from envtools import fast_env

from dexgrasp_env.env import DexGraspEnv
from dexgrasp_env.errors import AssetError, InvalidArgumentError, UnknownNameError


@pytest.fixture(scope="module")
def env():
    env = fast_env("gelatin_box")
    yield env
    env.close()


def test_unknown_object_lists_catalog():
    with pytest.raises(UnknownNameError, match=r"'no_such_thing'.*sugar_box"):
        DexGraspEnv(object_name="no_such_thing")


def test_unknown_protocol_lists_protocols():
    with pytest.raises(UnknownNameError, match=r"protocol 'fly'.*lift, six_direction"):
        DexGraspEnv(protocol="fly")


def test_unknown_point_cloud_mode_and_render_mode():
    with pytest.raises(
        UnknownNameError, match=r"point cloud mode 'lidar'.*cameras, surface"
    ):
        DexGraspEnv(point_cloud_mode="lidar")
    with pytest.raises(UnknownNameError, match=r"render mode 'human'.*rgb_array"):
        DexGraspEnv(render_mode="human")


def test_missing_mesh_path(tmp_path):
    with pytest.raises(AssetError, match="does not exist"):
        DexGraspEnv(object_path=str(tmp_path / "missing.obj"))


def test_bad_numbers():
    with pytest.raises(InvalidArgumentError, match="n_points must be an integer > 0"):
        DexGraspEnv(n_points=0)
    with pytest.raises(InvalidArgumentError, match="point_noise must be"):
        DexGraspEnv(point_noise=-1.0)
    with pytest.raises(InvalidArgumentError, match="object_mass must be"):
        DexGraspEnv(object_mass=-0.2, point_cloud_mode="surface")


def test_bad_actions(env):
    env.reset(seed=0)
    good = env.action_space.sample()
    with pytest.raises(InvalidArgumentError, match=r"action\['q'\] must be finite"):
        env.step({**good, "q": np.full(22, np.nan)})
    with pytest.raises(
        InvalidArgumentError, match=r"action\['q'\] must have shape \(22,\)"
    ):
        env.step({**good, "q": np.zeros(21)})
    with pytest.raises(InvalidArgumentError, match="missing 'contact_forces'"):
        env.step({"q": good["q"]})
    with pytest.raises(InvalidArgumentError, match="must be a dict"):
        env.step(np.zeros(22))


def test_step_needs_reset(env):
    env.reset(seed=0)
    env.step(env.action_space.sample())
    with pytest.raises(
        InvalidArgumentError, match=r"call reset\(\) before step\(\) \(once per episode"
    ):
        env.step(env.action_space.sample())


def test_bad_reset_options(env):
    with pytest.raises(InvalidArgumentError, match="rest_pose 99 out of range"):
        env.reset(seed=0, options={"rest_pose": 99})
    with pytest.raises(
        UnknownNameError, match=r"reset option 'colour'.*object_name, object_pose, rest_pose"
    ):
        env.reset(seed=0, options={"colour": "red"})


@pytest.mark.parametrize("pose, match", [
    (np.zeros(6), r"object_pose must have shape \(7,\)"),
    (np.r_[0.0, 0.0, np.nan, 1.0, 0.0, 0.0, 0.0], "object_pose must be finite"),
    (np.r_[0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0], "zero quaternion"),
])
def test_bad_object_pose_names_the_value(env, pose, match):
    with pytest.raises(InvalidArgumentError, match=match):
        env.reset(seed=0, options={"object_pose": pose})
    with pytest.raises(InvalidArgumentError, match="exclude each other"):
        env.reset(seed=0, options={"object_pose": np.r_[0, 0, 0.1, 1, 0, 0, 0],
                                   "rest_pose": 0})


def test_bad_pregrasp_q_names_the_key(env):
    env.reset(seed=0)
    good = env.action_space.sample()
    with pytest.raises(InvalidArgumentError, match=r"action\['pregrasp_q'\] must have shape"):
        env.step({**good, "pregrasp_q": np.zeros(21)})
    with pytest.raises(InvalidArgumentError, match=r"action\['pregrasp_q'\] must be finite"):
        env.step({**good, "pregrasp_q": np.full(22, np.inf)})


def test_unknown_hand_and_physics_preset():
    with pytest.raises(
        UnknownNameError, match=r"hand source 'shadow'.*builtin, menagerie"
    ):
        DexGraspEnv(hand="shadow")
    with pytest.raises(
        UnknownNameError, match=r"physics preset 'bullet'.*default, dexgraspbench"
    ):
        DexGraspEnv(physics="bullet")
