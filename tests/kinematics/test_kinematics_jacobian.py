"""Pad Jacobians: MuJoCo's mj_jacSite, central differences, and autograd of fingertips()."""

from __future__ import annotations

import mujoco
import numpy as np
import torch

from dexgrasp_env.hand import PAD_SITES


def test_jacobians_match_mj_jacsite(kin, mj_model, random_q):
    q = random_q(40, seed=11)
    jac = kin.fingertip_jacobians(q).numpy()
    assert jac.shape == (40, 4, 3, 22)
    data = mujoco.MjData(mj_model)
    want = np.zeros((3, mj_model.nv))
    for b in range(len(q)):
        data.qpos[:] = q[b].numpy()
        mujoco.mj_forward(mj_model, data)
        for i, site in enumerate(PAD_SITES):
            mujoco.mj_jacSite(mj_model, data, want, None, mj_model.site(site).id)
            np.testing.assert_allclose(jac[b, i], want, atol=1e-7)


def test_jacobians_match_central_differences(kin, random_q):
    q = random_q(8, seed=12)
    jac = kin.fingertip_jacobians(q)
    h = 1e-6
    for j in range(22):
        dq = torch.zeros(22, dtype=q.dtype)
        dq[j] = h
        fd = (kin.fingertips(q + dq) - kin.fingertips(q - dq)) / (2 * h)
        torch.testing.assert_close(jac[..., j], fd, atol=1e-8, rtol=0)


def test_fingertips_are_differentiable(kin, random_q):
    q = random_q(3, seed=13).requires_grad_(True)
    auto = torch.autograd.functional.jacobian(lambda x: kin.fingertips(x).sum(0), q)  # (4, 3, 3, 22)
    auto = torch.stack([auto[:, :, b, :] for b in range(3)])  # (3, 4, 3, 22)
    torch.testing.assert_close(auto, kin.fingertip_jacobians(q.detach()), atol=1e-12, rtol=0)
    assert torch.autograd.gradcheck(lambda x: kin.fingertips(x), (q[:1],))


def test_fingers_do_not_move_each_other(kin, random_q):
    jac = kin.fingertip_jacobians(random_q(4, seed=14))
    for i, cols in enumerate([range(6, 10), range(10, 14), range(14, 18), range(18, 22)]):
        others = [c for c in range(6, 22) if c not in cols]
        assert torch.all(jac[:, i][..., others] == 0)
        assert torch.all(jac[:, i][..., list(cols)].abs().sum((1, 2)) > 0)
    eye = torch.eye(3, dtype=jac.dtype).expand(4, 4, 3, 3)
    torch.testing.assert_close(jac[..., :3], eye)  # the wrist slides translate every pad 1:1


def test_jacobians_match_pytorch_kinematics_serial_chains(kin, random_q):
    import pytorch_kinematics as pk

    q = random_q(6, seed=15)
    ours = kin.fingertip_jacobians(q)
    for i, site in enumerate(PAD_SITES):
        serial = pk.SerialChain(kin.chain, site, "wrist_mount", dtype=kin.dtype).to(dtype=kin.dtype)
        cols = [kin.joint_names.index(n) for n in serial.get_joint_parameter_names()]
        theirs = serial.jacobian(q[:, cols])[:, :3]  # linear rows (B, 3, n)
        torch.testing.assert_close(ours[:, i][..., cols], theirs, atol=1e-7, rtol=0)
