"""The upper level's constraint rows: exact Jacobians against central finite differences of the
rows in q (all 22 joints: wrist translations, wrist rotations, fingers), for both lower levels,
on the box (face contacts) and on a coarse icosphere with the pads outside it (edge and vertex
contacts, where the surface normal turns with q)."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from dexgrasp_env.kinematics import HandKinematics
from dexgrasp_agents.planners.bilevel import MeshSurface, RefineConfig, hand_spheres
from dexgrasp_agents.planners.bilevel.refine import row_models

from bilevel_scenes import box_mesh, tripod_q

H = 1e-6  # rad or m


@pytest.fixture(scope="module")
def kin() -> HandKinematics:
    return HandKinematics()


@pytest.fixture(scope="module")
def q_star(kin) -> np.ndarray:
    return tripod_q(kin)


def _ball() -> trimesh.Trimesh:
    ball = trimesh.creation.icosphere(subdivisions=1, radius=0.022)
    ball.apply_translation((0.0, -0.003, 0.06))
    return ball


def _with_positive_j(model, q_star: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A perturbed tripod whose wrench residual is clearly positive (J > 0.01 N^2), so the
    wrench row is not flat there (near the tripod J = 0 on a whole neighbourhood)."""
    for _ in range(100):
        q = q_star + np.concatenate([rng.normal(scale=0.003, size=3), rng.normal(scale=0.15, size=19)])
        if model(q[None]).j[0] > 1e-2:
            return q
    raise AssertionError("no perturbation with J > 0.01 N^2")


def _fd(model, q: np.ndarray) -> np.ndarray:
    cols = [(model((q + H * e)[None]).g[0] - model((q - H * e)[None]).g[0]) / (2 * H)
            for e in np.eye(22)]
    return np.stack(cols, axis=1)


@pytest.mark.parametrize("scene", ["box", "ball"])
@pytest.mark.parametrize("lower", ["envelope", "cvxpylayers"])
def test_row_jacobians_match_central_differences(kin, q_star, scene, lower):
    surface = MeshSurface(box_mesh() if scene == "box" else _ball())
    model, _ = row_models(surface, kin, RefineConfig(lower_level=lower), 0.0, hand_spheres(kin))
    q = _with_positive_j(model, q_star, np.random.default_rng(5))
    rows = model(q[None])
    if scene == "ball":  # some pad's closest point lies on an edge or vertex: dn/dq != 0
        pads = kin.fingertips(q).numpy()[0, [3, 0, 1]]
        assert np.abs(surface.query(pads).d_normals).max() > 1.0
    fd = _fd(model, q)
    jac = rows.jac[0]
    scale = np.abs(fd).max(axis=1) + 1e-3
    tol = 1e-5 if lower == "envelope" else 1e-3
    worst = np.abs(jac - fd).max(axis=1) / scale
    assert worst.max() < tol, (np.argmax(worst), worst.max())
    wrench = jac[-1]
    assert np.abs(wrench[3:6]).max() > 1.0 and np.abs(wrench[6:10]).max() > 1.0  # rotations, ff


def test_both_lower_levels_give_the_same_rows(kin, q_star):
    surface = MeshSurface(box_mesh())
    spheres = hand_spheres(kin)
    env, _ = row_models(surface, kin, RefineConfig(lower_level="envelope"), 0.0, spheres)
    cvx, _ = row_models(surface, kin, RefineConfig(lower_level="cvxpylayers"), 0.0, spheres)
    rng = np.random.default_rng(6)
    q = np.stack([_with_positive_j(env, q_star, rng) for _ in range(3)])
    a, b = env(q), cvx(q)
    np.testing.assert_allclose(b.j, a.j, rtol=1e-5)
    np.testing.assert_allclose(b.g, a.g, rtol=1e-6, atol=1e-6)
    scale = np.abs(a.jac[:, -1]).max(axis=1, keepdims=True)
    np.testing.assert_allclose(b.jac[:, -1] / scale, a.jac[:, -1] / scale, atol=1e-4)
