"""Gradients of the lower-level residual: cvxpylayers vs envelope vs finite differences."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from grasp_samplers import random_triplets

from dexgrasp_env.errors import UnknownNameError
from dexgrasp_env.grasp import (EnvelopeQP, WrenchResidual, is_wrench_feasible, residual_of_q,
                                wrench_residual_envelope)
from dexgrasp_env.grasp.qp import frame_matrix, default_length_scale
from dexgrasp_env.grasp.tangents import friction_tangents

MU = 0.5


def _infeasible_generic(count: int, seed: int):
    """Random-normal triplets that are clearly infeasible (unique QP minimiser in practice)."""
    p, n = random_triplets(np.random.default_rng(seed), "random", 4 * count)
    keep = ~is_wrench_feasible(p, n, MU)
    return p[keep][:count], n[keep][:count]


def _fd(points: np.ndarray, normals: np.ndarray, h: float = 1e-6) -> np.ndarray:
    g = np.zeros_like(points)
    for idx in np.ndindex(points.shape[1:]):
        e = np.zeros_like(points)
        e[(slice(None), *idx)] = h
        jp = wrench_residual_envelope(torch.tensor(points + e), normals, MU).numpy()
        jm = wrench_residual_envelope(torch.tensor(points - e), normals, MU).numpy()
        g[(slice(None), *idx)] = (jp - jm) / (2 * h)
    return g


def test_gradients_agree_three_ways() -> None:
    p, n = _infeasible_generic(8, seed=2)
    pt = torch.tensor(p, requires_grad=True)
    wrench_residual_envelope(pt, n, MU).sum().backward()
    g_env = pt.grad.numpy().copy()
    pt.grad = None
    j_layer = WrenchResidual(MU)(pt, n)
    j_layer.sum().backward()
    g_layer = pt.grad.numpy()
    g_fd = _fd(p, n)
    rel = lambda a, b: np.linalg.norm(a - b, axis=(1, 2)) / np.linalg.norm(b, axis=(1, 2))  # noqa: E731
    assert np.all(rel(g_env, g_fd) < 1e-5)
    assert np.all(rel(g_layer, g_env) < 1e-3)
    j_env = wrench_residual_envelope(torch.tensor(p), n, MU).numpy()
    assert np.allclose(j_layer.detach().numpy(), j_env, rtol=1e-5)


def test_envelope_gradcheck() -> None:
    p, n = _infeasible_generic(3, seed=4)
    t = friction_tangents(n)
    m = torch.tensor(frame_matrix(p, n, t, default_length_scale(p)), requires_grad=True)
    assert torch.autograd.gradcheck(lambda mm: EnvelopeQP.apply(mm, MU, 1.0), (m,), eps=1e-6,
                                    atol=1e-6, rtol=1e-4)


def test_closed_form_values() -> None:
    # all three contacts on one face: the optimum pushes f_min along -n at each, J = 9 f_min^2,
    # and the gradient w.r.t. the points is zero (moments of parallel equal forces about c cancel)
    p = torch.tensor([[[0.0, 0, 0.1], [0.02, 0, 0.1], [0, 0.03, 0.1]]], requires_grad=True)
    n = np.tile([0.0, 0, 1], (1, 3, 1))
    j = wrench_residual_envelope(p, n, MU, f_min=2.0)
    assert j.item() == pytest.approx(36.0, rel=1e-9)
    j.backward()
    assert p.grad.abs().max().item() < 1e-9
    # a feasible pinch: J = 0 and the gradient vanishes
    q = torch.tensor([[[0.05, 0, 0], [-0.05, 0, 0], [0, 0.05, 0.0]]], requires_grad=True)
    nq = np.array([[[1.0, 0, 0], [-1, 0, 0], [0, 1, 0]]])
    jq = wrench_residual_envelope(q, nq, MU)
    jq.backward()
    assert jq.item() < 1e-20 and q.grad.abs().max().item() < 1e-9


class _StandIn:
    """Differentiable stand-in with fingertips(q) -> (B,4,3): a fixed linear map of q."""

    def __init__(self) -> None:
        self.a = torch.tensor(np.random.default_rng(0).normal(size=(12, 22)) * 0.05)

    def fingertips(self, q: torch.Tensor) -> torch.Tensor:
        return (q @ self.a.T).reshape(-1, 4, 3)


@pytest.mark.parametrize("method", ["envelope", "cvxpylayers"])
def test_residual_of_q_chain_rule(method: str) -> None:
    kin = _StandIn()
    q = torch.tensor(np.random.default_rng(1).normal(size=(2, 22)), requires_grad=True)
    n = np.random.default_rng(2).normal(size=(2, 3, 3))
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    j = residual_of_q(kin, q, n, method=method, mu=MU)
    j.sum().backward()
    pts = kin.fingertips(q)[:, [3, 0, 1]]
    gp = torch.autograd.grad(wrench_residual_envelope(pts, n, MU).sum(), pts)[0]
    expect = torch.einsum("bfk,bfkq->bq", gp, kin.a.reshape(4, 3, 22)[[3, 0, 1]].expand(2, 3, 3, 22))
    assert torch.allclose(q.grad, expect, rtol=1e-3, atol=1e-8)
    with pytest.raises(UnknownNameError, match="unknown residual method 'lbfgs'"):
        residual_of_q(kin, q, n, method="lbfgs")
    with pytest.raises(UnknownNameError, match="unknown finger 'pinky'"):
        residual_of_q(kin, q, n, fingers=("th", "ff", "pinky"))


def test_residual_of_q_with_hand_kinematics() -> None:
    kinematics = pytest.importorskip("dexgrasp_env.kinematics")
    kin = kinematics.HandKinematics(dtype=torch.float64)
    q = torch.zeros(2, 22, dtype=torch.float64)
    q[:, 2] = 0.2
    q.requires_grad_(True)
    n = np.random.default_rng(3).normal(size=(2, 3, 3))
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    j = residual_of_q(kin, q, n, mu=MU)
    j.sum().backward()
    assert torch.isfinite(q.grad).all() and j.shape == (2,)
    # J is invariant to the wrist's translation (sum f = 0 makes the moment origin irrelevant),
    # so check the coordinates it does depend on: the three wrist rotations and finger joints of
    # thumb, index and middle; J must actually change along them.
    h = 1e-6
    for col in (3, 4, 5, 7, 8, 11, 12, 19, 20):
        e = torch.zeros_like(q)
        e[:, col] = h
        with torch.no_grad():
            fd = (residual_of_q(kin, q + e, n, mu=MU) - residual_of_q(kin, q - e, n, mu=MU)) / (2 * h)
        assert torch.allclose(q.grad[:, col], fd, rtol=1e-4, atol=1e-9), col
    assert q.grad[:, [3, 4, 5, 7, 8, 11, 12, 19, 20]].abs().max() > 1e-3  # not a vacuous check
