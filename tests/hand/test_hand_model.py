"""The hand model: names and limits follow the design, pose conversions agree with MuJoCo."""

from __future__ import annotations

import sys
import types

import mujoco
import numpy as np
import pytest

from dexgrasp_env.errors import AssetError, DexGraspError
from dexgrasp_env.hand import JOINT_NAMES, NQ, PAD_SITES, hand_mjspec, joint_limits
from dexgrasp_env.hand.menagerie import mount_on_wrist
from dexgrasp_env.hand.pose import (
    palm_pose_from_q,
    palm_rotation_from_q,
    q_wrist_from_palm_pose,
)
from dexgrasp_env.rotations import quat_to_mat


def test_joint_vector_is_q() -> None:
    model = hand_mjspec().compile()
    assert model.nq == NQ == 22
    assert tuple(model.joint(i).name for i in range(model.njnt)) == JOINT_NAMES
    assert tuple(model.actuator(i).name for i in range(model.nu)) == JOINT_NAMES
    for site in PAD_SITES:
        assert model.site(site).id >= 0


def test_pose_conversion_matches_mujoco() -> None:
    model = hand_mjspec().compile()
    data = mujoco.MjData(model)
    limits = joint_limits(model)
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = rng.uniform(limits[:, 0], limits[:, 1])
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        rot = data.body("palm").xmat.reshape(3, 3)
        np.testing.assert_allclose(palm_rotation_from_q(q), rot, atol=1e-12)
        np.testing.assert_allclose(q_wrist_from_palm_pose(q[:3], rot), q[:6], atol=1e-9)
        pos, quat = palm_pose_from_q(q)
        np.testing.assert_allclose(quat_to_mat(quat), rot, atol=1e-12)


def test_top_down_at_zero() -> None:
    rot = palm_rotation_from_q(np.zeros(NQ))
    np.testing.assert_allclose(rot[:, 0], [0, 0, -1], atol=1e-12)  # grasping side faces down
    np.testing.assert_allclose(rot[:, 2], [1, 0, 0], atol=1e-12)  # fingers along +x


def test_unknown_source_lists_choices() -> None:
    with pytest.raises(DexGraspError, match="unknown hand .shadow.; valid choices: allegro, builtin"):
        hand_mjspec("shadow")


def _fake_menagerie_hand() -> mujoco.MjSpec:
    """A menagerie-shaped spec (palm at world, own actuators) made from the built-in palm."""
    builtin = hand_mjspec()
    hand = mujoco.MjSpec()
    frame = hand.worldbody.add_frame()
    frame.attach_body(builtin.body("palm"), "", "")
    hand.body("palm").quat = [0, 1, 0, 1]  # menagerie's own mount
    for site in PAD_SITES:
        hand.delete(hand.site(site))
    for i, name in enumerate(JOINT_NAMES[6:]):
        act = hand.add_actuator(name=f"a{i}", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=3.0)
    return hand


@pytest.mark.filterwarnings("ignore:Attaching a spec with an empty prefix")
def test_mount_on_wrist_gives_the_same_kinematics() -> None:
    model = mount_on_wrist(_fake_menagerie_hand()).compile()
    ref = hand_mjspec().compile()
    assert tuple(model.joint(i).name for i in range(model.njnt)) == JOINT_NAMES
    assert tuple(model.actuator(i).name for i in range(model.nu)) == JOINT_NAMES
    d, dref = mujoco.MjData(model), mujoco.MjData(ref)
    q = np.random.default_rng(1).uniform(*joint_limits(ref).T)
    d.qpos[:] = dref.qpos[:] = q
    mujoco.mj_kinematics(model, d)
    mujoco.mj_kinematics(ref, dref)
    for site in PAD_SITES:
        np.testing.assert_allclose(d.site(site).xpos, dref.site(site).xpos, atol=1e-9)


def test_menagerie_offline_is_a_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    class MenagerieError(Exception):
        pass

    def get(name: str) -> object:
        raise MenagerieError("DownloadError: no network")

    fake = types.SimpleNamespace(MenagerieError=MenagerieError, get=get)
    monkeypatch.setitem(sys.modules, "mujoco_menagerie", fake)
    with pytest.raises(AssetError, match="hand='builtin'"):
        hand_mjspec("menagerie")
