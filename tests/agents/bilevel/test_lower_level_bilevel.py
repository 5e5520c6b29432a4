"""The refinement's lower level: envelope and cvxpylayers give the same J and the same gradients
in contact points and normals, both match central finite differences, and J agrees with the
project's lower level (normals held constant there)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from dexgrasp_env.errors import UnknownNameError
from dexgrasp_env.grasp import friction_tangents, wrench_residual_envelope
from dexgrasp_agents.planners.bilevel.lower_level import frames_of_normals, lower_level

MU, F_MIN = 0.38, 1.0
GRAD_RTOL = 1e-4  # cvxpylayers (diffcp + Clarabel) against the exact envelope gradient


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _triples(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Contact triples on a sphere of radius 4 cm with normals tilted from the radial direction:
    J ranges from 0 (a good grasp) to several N^2."""
    rng = np.random.default_rng(seed)
    radial = _unit(rng.normal(size=(n, 3, 3)))
    normals = _unit(radial + rng.normal(scale=0.4, size=(n, 3, 3)))
    return 0.04 * radial, normals


def _j(points: np.ndarray, normals: np.ndarray, method: str) -> np.ndarray:
    return lower_level(points, normals, MU, F_MIN, method).j


def test_frames_follow_the_project_tangent_rule():
    _, n = _triples(20, 0)
    e = frames_of_normals(torch.as_tensor(n)).numpy()
    np.testing.assert_allclose(e[..., 0, :], -n, atol=1e-15)
    np.testing.assert_allclose(e[..., 1:, :], friction_tangents(n), atol=1e-12)


def test_j_equals_the_project_lower_level():
    p, n = _triples(20, 1)
    ours = _j(p, n, "envelope")
    project = wrench_residual_envelope(torch.as_tensor(p), n, MU, F_MIN).numpy()
    np.testing.assert_allclose(ours, project, rtol=1e-10, atol=1e-14)
    assert ours.max() > 0.1 and ours.min() < 1e-8  # both regimes occur


def test_envelope_and_cvxpylayers_agree():
    p, n = _triples(12, 2)
    env = lower_level(p, n, MU, F_MIN, "envelope")
    cvx = lower_level(p, n, MU, F_MIN, "cvxpylayers")
    np.testing.assert_allclose(cvx.j, env.j, rtol=1e-5, atol=1e-8)
    big = env.j > 1e-3
    assert big.sum() >= 4
    for g_env, g_cvx in ((env.d_points, cvx.d_points), (env.d_normals, cvx.d_normals)):
        scale = np.abs(g_env[big]).max(axis=(1, 2))[:, None, None]
        np.testing.assert_allclose(g_cvx[big] / scale, g_env[big] / scale, atol=GRAD_RTOL)


@pytest.mark.parametrize("method", ["envelope", "cvxpylayers"])
def test_gradients_match_central_differences(method):
    p, n = _triples(12, 3)
    val = lower_level(p, n, MU, F_MIN, method)
    keep = np.flatnonzero(val.j > 1e-2)[:3]
    assert len(keep) == 3
    p, n = p[keep], n[keep]
    val = lower_level(p, n, MU, F_MIN, method)
    h = 1e-6
    for arr, grad in ((p, val.d_points), (n, val.d_normals)):
        fd = np.zeros_like(arr)
        for idx in np.ndindex(3, 3):
            plus, minus = arr.copy(), arr.copy()
            plus[(slice(None), *idx)] += h
            minus[(slice(None), *idx)] -= h
            args = [(plus, n), (minus, n)] if arr is p else [(p, plus), (p, minus)]
            fd[(slice(None), *idx)] = (_j(*args[0], method) - _j(*args[1], method)) / (2 * h)
        scale = np.abs(fd).max(axis=(1, 2))[:, None, None]
        tol = 1e-6 if method == "envelope" else 1e-3
        np.testing.assert_allclose(grad / scale, fd / scale, atol=tol)


def test_unknown_method_is_refused():
    p, n = _triples(1, 4)
    with pytest.raises(UnknownNameError, match="cvxpylayers"):
        lower_level(p, n, MU, F_MIN, "osqp")
