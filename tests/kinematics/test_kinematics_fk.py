"""FK of the pads and body frames agrees with MuJoCo and with pytorch-kinematics' own FK."""

from __future__ import annotations

import mujoco
import numpy as np
import torch

from dexgrasp_env.hand import JOINT_NAMES, PAD_SITES, joint_limits


def _mj_state(model: mujoco.MjModel, q: np.ndarray) -> mujoco.MjData:
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    return data


def test_joint_names_and_limits_follow_the_model(kin, mj_model):
    assert kin.joint_names == JOINT_NAMES
    limits = joint_limits(mj_model)
    np.testing.assert_allclose(kin.lower.numpy(), limits[:, 0], atol=1e-7)
    np.testing.assert_allclose(kin.upper.numpy(), limits[:, 1], atol=1e-7)


def test_pads_match_mujoco_site_xpos(kin, mj_model, random_q):
    q = random_q(200, seed=1)
    pads = kin.fingertips(q).numpy()
    assert pads.shape == (200, 4, 3)
    err = 0.0
    for b in range(len(q)):
        data = _mj_state(mj_model, q[b].numpy())
        want = np.stack([data.site(s).xpos for s in PAD_SITES])
        err = max(err, np.abs(pads[b] - want).max())
    assert err < 1e-6, err


def test_link_frames_match_mujoco_bodies(kin, mj_model, random_q):
    q = random_q(50, seed=2)
    frames = kin.link_frames(q)
    assert set(frames) == {mj_model.body(i).name for i in range(1, mj_model.nbody)}
    for b in range(len(q)):
        data = _mj_state(mj_model, q[b].numpy())
        for name, t in frames.items():
            np.testing.assert_allclose(t[b, :3, 3].numpy(), data.body(name).xpos, atol=1e-6)
            np.testing.assert_allclose(t[b, :3, :3].numpy().ravel(), data.body(name).xmat, atol=1e-6)
            np.testing.assert_array_equal(t[b, 3].numpy(), [0.0, 0.0, 0.0, 1.0])


def test_frame_tree_matches_pytorch_kinematics_fk(kin, random_q):
    q = random_q(64, seed=3)
    ours = kin.tree.forward(q)
    theirs = kin.chain.forward_kinematics(q)
    for i, name in enumerate(kin.tree.names):
        torch.testing.assert_close(ours[i], theirs[name].get_matrix(), atol=1e-7, rtol=0)


def test_single_configuration_gives_batch_of_one(kin, random_q):
    q = random_q(1, seed=4)
    torch.testing.assert_close(kin.fingertips(q[0]), kin.fingertips(q))
    assert kin.fingertips(q[0].numpy()).shape == (1, 4, 3)


def test_float32_follows_float64(kin, random_q):
    from dexgrasp_env.kinematics import HandKinematics

    kin32 = HandKinematics(dtype=torch.float32)
    q = random_q(16, seed=5)
    out = kin32.fingertips(q)
    assert out.dtype == torch.float32
    assert (out.double() - kin.fingertips(q)).abs().max() < 1e-5
