"""Batched pad IK recovers reachable targets, respects limits, holds the ring and the wrist."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand import FINGER_SLICES, FINGERS, GRASP_FINGER_INDEX, RING_CLEAR
from dexgrasp_env.kinematics import HandKinematics

N = 256


def _reachable(kin, random_q, seed):
    q = random_q(N, seed, ring_clear=True)
    return q, kin.fingertips(q)[:, list(GRASP_FINGER_INDEX)]  # pads of th, ff, mf


def _perturbed(kin, q, seed):
    g = torch.Generator().manual_seed(seed)
    scale = torch.cat([torch.full((3,), 0.03), torch.full((3,), 0.3), torch.full((16,), 0.3)]).to(q.dtype)
    return kin.clamp(q + scale * torch.randn(q.shape, generator=g, dtype=q.dtype))


def _check(kin, res, targets, fingers=("th", "ff", "mf")):
    assert res.q.shape == (N, 22) and res.residuals.shape == (N, len(fingers))
    assert torch.all(res.q >= kin.lower) and torch.all(res.q <= kin.upper)
    ring = torch.as_tensor(RING_CLEAR, dtype=res.q.dtype)
    assert torch.all(res.q[:, FINGER_SLICES["rf"]] == ring)
    idx = [FINGERS.index(f) for f in fingers]
    err = (kin.fingertips(res.q)[:, idx] - targets).norm(dim=-1)  # recomputed, not trusted
    torch.testing.assert_close(err, res.residuals, atol=1e-12, rtol=0)
    assert torch.equal(res.converged, (err <= 1e-3).all(1))
    return (err <= 1e-3).all(1).double().mean().item()


@pytest.mark.parametrize("start", ["perturbed", "generic"])
def test_ik_recovers_reachable_targets(kin, random_q, start):
    q, targets = _reachable(kin, random_q, seed=21)
    q0 = _perturbed(kin, q, seed=22) if start == "perturbed" else None
    res = kin.solve_ik(targets, q0=q0)
    assert _check(kin, res, targets) >= 0.95


def test_fixed_wrist_moves_only_fingers(kin, random_q):
    q, targets = _reachable(kin, random_q, seed=23)
    q0 = _perturbed(kin, q, seed=24)
    q0[:, :6] = q[:, :6]
    res = kin.solve_ik(targets, q0=q0, fixed_wrist=True)
    assert torch.equal(res.q[:, :6], q0[:, :6])
    assert _check(kin, res, targets) >= 0.95


def test_unused_fingers_stay_at_q0_and_subset_order(kin, random_q):
    q, _ = _reachable(kin, random_q, seed=25)
    targets = kin.fingertips(q)[:, [1, 3]]  # mf, th
    q0 = _perturbed(kin, q, seed=26)
    res = kin.solve_ik(targets, fingers=("mf", "th"), q0=q0)
    assert torch.equal(res.q[:, FINGER_SLICES["ff"]], q0[:, FINGER_SLICES["ff"]])
    assert _check(kin, res, targets, fingers=("mf", "th")) >= 0.95


def test_unreachable_target_is_reported_not_converged(kin, random_q):
    q, targets = _reachable(kin, random_q, seed=27)
    far = targets[:8].clone()
    far[:, 0] += torch.tensor([0.0, 0.0, 0.5], dtype=far.dtype)  # thumb 0.5 m away from the others
    res = kin.solve_ik(far, max_iters=30)
    assert not res.converged.any() and torch.all(res.residuals.sum(1) > 0.05)
    assert res.iterations <= 30


def test_rest_weight_keeps_solution_near_q0(kin, random_q):
    q, targets = _reachable(kin, random_q, seed=28)
    q0 = _perturbed(kin, q, seed=29)
    near = kin.solve_ik(targets, q0=q0, rest_weight=1e-2, tol=1e-5, max_iters=200)
    free = kin.solve_ik(targets, q0=q0, rest_weight=0.0, tol=1e-5, max_iters=200)
    ok = near.converged & free.converged
    assert ok.double().mean() >= 0.9
    d_near = (near.q - q0)[ok].norm(dim=1)
    d_free = (free.q - q0)[ok].norm(dim=1)
    assert d_near.median() <= d_free.median()


def test_pad_normals_match_mujoco_capsule_geometry():
    """Pad normals point from the tip capsule's hemisphere centre through the pad site."""
    import mujoco

    from dexgrasp_env.hand import PAD_SITES, TIP_GEOMS, hand_mjspec, joint_limits

    kin = HandKinematics()
    model = hand_mjspec().compile()
    data = mujoco.MjData(model)
    rng = np.random.default_rng(3)
    for _ in range(10):
        q = rng.uniform(*joint_limits(model).T)
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        got = kin.pad_normals(torch.tensor(q))[0].numpy()
        for i, (site, geom) in enumerate(zip(PAD_SITES, TIP_GEOMS)):
            axis = data.geom(geom).xmat.reshape(3, 3)[:, 2]
            centre = data.geom(geom).xpos + axis * model.geom(geom).size[1]
            want = data.site(site).xpos - centre
            np.testing.assert_allclose(got[i], want / np.linalg.norm(want), atol=1e-7)


def test_normal_point_jacobian_matches_finite_differences():
    kin = HandKinematics()
    q = torch.tensor(np.random.default_rng(4).uniform(kin.lower, kin.upper))[None]
    _, _, _, jac = kin.pads_and_normal_points(q, 0.02)
    eps = 1e-6
    for j in range(22):
        e = torch.zeros(22, dtype=torch.float64)
        e[j] = eps
        num = (kin.pads_and_normal_points(q + e, 0.02)[2] - kin.pads_and_normal_points(q - e, 0.02)[2]) / (2 * eps)
        np.testing.assert_allclose(num[0].numpy(), jac[0, :, :, j].numpy(), atol=1e-8)


def test_ik_with_normals_turns_pads_against_the_surface():
    """Same reachable targets: with object normals the pads end up facing them far better."""
    kin = HandKinematics()
    rng = np.random.default_rng(5)
    q_true = torch.tensor(rng.uniform(kin.lower, kin.upper, size=(128, 22)))
    q_true[:, 14:18] = torch.tensor(RING_CLEAR)
    order = [3, 0, 1]  # th, ff, mf
    targets = kin.fingertips(q_true)[:, order]
    normals = -kin.pad_normals(q_true)[:, order]  # the surface the true pads face
    q0 = q_true + 0.3 * torch.randn(q_true.shape, generator=torch.Generator().manual_seed(0), dtype=torch.float64)
    plain = kin.solve_ik(targets, q0=q0, max_iters=60)
    turned = kin.solve_ik(targets, q0=q0, max_iters=60, normals=normals, normal_weight=0.3)
    assert turned.converged.float().mean() >= 0.9
    def misalignment(q):
        return (kin.pad_normals(q)[:, order] + normals).norm(dim=-1).mean().item()
    assert misalignment(turned.q) < 0.5 * misalignment(plain.q)
    with pytest.raises(InvalidArgumentError, match="normals must have shape"):
        kin.solve_ik(targets, q0=q0, normals=normals[:, :2])
