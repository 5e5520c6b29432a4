"""Bad input to DexGrasp-v0 raises DexGraspError subclasses that name the value and the choices."""

from __future__ import annotations

import re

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


@pytest.mark.parametrize("mass", [1e-12, 1e6, float("nan"), "heavy", True])
def test_object_mass_outside_the_range_names_value_and_range(mass):
    """A mass MuJoCo cannot simulate (1e-12 kg: 'inertia must have positive eigenvalues', a raw
    ValueError before) is refused up front, naming the value and the valid range."""
    with pytest.raises(InvalidArgumentError,
                       match=rf"object_mass must be a finite number of kg in \[0.001, 100\], got {re.escape(repr(mass))}"):
        DexGraspEnv(object_name="gelatin_box", object_mass=mass, point_cloud_mode="surface")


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
    for bad in ("a", 1.5, True):  # "a" raised Python's own ValueError from int() before
        with pytest.raises(InvalidArgumentError,
                           match=rf"rest_pose must be an integer index or None, got {re.escape(repr(bad))}"
                                 r".*valid choices: 0\.\.\d+ or None"):
            env.reset(seed=0, options={"rest_pose": bad})
    env.reset(seed=0, options={"rest_pose": np.int64(0)})  # numpy integers are indices too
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


@pytest.mark.parametrize("z, moved", [(-0.05, "through the table"), (0.3, "in the air")])
def test_object_pose_that_does_not_settle_is_refused_naming_it(env, z, moved):
    """Below the table the object fell through it (ended 0.7 m down), in the air it dropped
    onto the table: both were ordinary failed episodes before, with no word of the pose."""
    pose = np.r_[0.0, 0.0, z, 1.0, 0.0, 0.0, 0.0]
    with pytest.raises(InvalidArgumentError,
                       match=rf"object_pose \[0.0, 0.0, {z}, 1.0, 0.0, 0.0, 0.0\] does not settle "
                             r"on the table: in [\d.]+ s the object moved \d+"):
        env.reset(seed=0, options={"object_pose": pose})
    with pytest.raises(InvalidArgumentError, match="call reset"):  # no episode was started
        env.step(env.action_space.sample())
    _, info = env.reset(seed=0)  # the env stays usable
    _, again = env.reset(seed=0, options={"object_pose": info["object_pose"]})  # a resting pose
    assert np.allclose(again["object_pose"][:3], info["object_pose"][:3], atol=2e-3), moved


def test_bad_pregrasp_q_names_the_key(env):
    env.reset(seed=0)
    good = env.action_space.sample()
    with pytest.raises(InvalidArgumentError, match=r"action\['pregrasp_q'\] must have shape"):
        env.step({**good, "pregrasp_q": np.zeros(21)})
    with pytest.raises(InvalidArgumentError, match=r"action\['pregrasp_q'\] must be finite"):
        env.step({**good, "pregrasp_q": np.full(22, np.inf)})


def test_unknown_hand_and_physics_preset():
    with pytest.raises(
        UnknownNameError, match=r"hand 'shadow'.*allegro, builtin, .*menagerie"
    ):
        DexGraspEnv(hand="shadow")
    with pytest.raises(
        UnknownNameError, match=r"physics preset 'bullet'.*default, dexgraspbench"
    ):
        DexGraspEnv(physics="bullet")


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_plan_with_partly_non_finite_contacts_is_refused(bad):
    """One non-finite contact entry (the pad_offset check once skipped it and the plan certified)
    is refused by name; all-NaN contacts stay the documented 'unknown'."""
    from dexgrasp_env import GraspPlan

    contacts = np.zeros((3, 3))
    contacts[1, 2] = bad
    for name in ("contacts", "normals"):
        with pytest.raises(InvalidArgumentError, match=rf"{name} must be finite, or all NaN"):
            GraspPlan(q=np.zeros(22), **{name: contacts})
    assert np.isnan(GraspPlan(q=np.zeros(22)).contacts).all()
