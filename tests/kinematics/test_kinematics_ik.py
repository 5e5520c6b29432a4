"""Batched pad IK recovers reachable targets, respects limits, holds the ring and the wrist."""

from __future__ import annotations

import pytest
import torch

from dexgrasp_env.hand import FINGER_SLICES, FINGERS, GRASP_FINGER_INDEX, RING_CLEAR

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
