"""The load QP against a tripod whose smallest squeeze is known in closed form."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_env.certificate.load import grasp_matrix, load_wrench, solve_load
from dexgrasp_env.grasp.lp import skew

A, B, L = 0.03, 0.02, 0.05  # half-width (m), finger half-spacing (m), moment scaling (m)
POINTS = np.array([[-A, 0.0, 0.0], [A, B, 0.0], [A, -B, 0.0]])  # thumb, index, middle
NORMALS = np.array([[-1.0, 0, 0], [1.0, 0, 0], [1.0, 0, 0]])  # outward
COLS = [np.arange(18, 22), np.arange(6, 10), np.arange(10, 14)]


def _solve(weight: float, mu: float = 0.5, squeeze_min: float = 1.0, squeeze_max: float = 15.0,
           torque: float = 100.0, jac: np.ndarray | None = None):
    w = load_wrench(np.array([0.0, 0.0, -weight]), POINTS.mean(0), POINTS.mean(0), L)
    jac = np.zeros((3, 3, 22)) if jac is None else jac
    return solve_load(POINTS, NORMALS, w[None], pyramid_mu=mu, case_mu=np.array([mu]), squeeze_min=squeeze_min,
                      squeeze_max=squeeze_max, length=L, jacobians=jac, finger_cols=COLS,
                      torque_limits=[np.full(4, torque)] * 3)


def test_grasp_matrix_is_net_force_and_scaled_moment():
    rng = np.random.default_rng(0)
    f = rng.normal(size=(3, 3))
    c = POINTS.mean(0)
    want = np.r_[f.sum(0), sum(np.cross(p - c, fi) for p, fi in zip(POINTS, f)) / L]
    assert np.allclose(grasp_matrix(POINTS, L) @ f.reshape(9), want)
    assert np.allclose(skew(np.array([1.0, 2, 3])) @ np.array([4.0, 5, 6]), np.cross([1, 2, 3], [4, 5, 6]))


@pytest.mark.parametrize("weight, mu", [(0.5, 0.5), (3.0, 0.5), (9.0, 0.5), (6.0, 0.8)])
def test_smallest_squeeze_matches_closed_form(weight, mu):
    """Each contact carries weight / 3 by friction, so each finger needs a normal force
    max(squeeze_min, weight / (3 mu)) and the thumb, balancing both, twice that."""
    sol = _solve(weight, mu)
    assert sol.feasible
    normal = -(sol.forces * NORMALS).sum(1)
    s = max(1.0, weight / (3 * mu))
    assert np.allclose(normal, [2 * s, s, s], rtol=1e-6, atol=1e-6)
    assert np.allclose(sol.forces.sum(0), 0, atol=1e-9)  # the squeeze is balanced
    tangential = np.linalg.norm(sol.totals[0] - (sol.totals[0] * NORMALS).sum(1, keepdims=True) * NORMALS, axis=1)
    assert np.allclose(tangential, weight / 3, rtol=1e-6)


def test_force_budget_and_torque_limits_make_it_infeasible():
    assert not _solve(12.0, 0.5).feasible  # thumb would need 16 N > squeeze_max = 15 N
    assert _solve(12.0, 0.5, squeeze_max=17.0).feasible
    jac = np.zeros((3, 3, 22))
    for i, cols in enumerate(COLS):
        jac[i][:, cols[1]] = [0.1, 0.0, 0.0]  # 0.1 m lever along the normal direction
    assert _solve(3.0, 0.5, torque=0.5, jac=jac).feasible  # thumb 4 N x 0.1 m = 0.4 N m
    assert not _solve(3.0, 0.5, torque=0.3, jac=jac).feasible


def test_a_pinned_squeeze_is_verified_not_replaced():
    sol = _solve(3.0)
    w = load_wrench(np.array([0.0, 0.0, -3.0]), POINTS.mean(0), POINTS.mean(0), L)
    kw = dict(pyramid_mu=0.5, case_mu=np.array([0.5]), squeeze_min=1.0, squeeze_max=15.0, length=L,
              jacobians=np.zeros((3, 3, 22)), finger_cols=COLS, torque_limits=[np.full(4, 100.0)] * 3)
    assert solve_load(POINTS, NORMALS, w[None], fixed_forces=sol.forces, **kw).feasible
    assert not solve_load(POINTS, NORMALS, w[None], fixed_forces=0.5 * sol.forces, **kw).feasible
