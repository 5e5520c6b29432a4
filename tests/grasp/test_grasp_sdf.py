"""signed_distance vs closed forms (negative inside), and the watertightness guard."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp import signed_distance


def box_sdf(p: np.ndarray, half: np.ndarray) -> np.ndarray:
    q = np.abs(p) - half
    return np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)


def test_box_closed_form() -> None:
    half = np.array([0.05, 0.03, 0.1])
    mesh = trimesh.creation.box(extents=2 * half)
    p = np.random.default_rng(0).uniform(-0.15, 0.15, size=(2000, 3))
    d = signed_distance(p, mesh)
    assert np.allclose(d, box_sdf(p, half), atol=1e-6)  # trimesh closest_point: ~3e-7 m
    assert (d < 0).any() and (d > 0).any()


def test_sphere_closed_form() -> None:
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.05)
    p = np.random.default_rng(1).uniform(-0.08, 0.08, size=(500, 3))
    d = signed_distance(p, mesh)
    exact = np.linalg.norm(p, axis=1) - 0.05
    # the icosphere's faces lie inside the true sphere by at most r (1 - cos(edge angle / 2))
    assert np.abs(d - exact).max() < 1e-3
    assert np.all(d[exact < -1e-3] < 0) and np.all(d[exact > 1e-3] > 0)


def test_non_watertight_guard() -> None:
    mesh = trimesh.creation.box(extents=(0.1, 0.1, 0.1))
    mesh.update_faces(np.arange(len(mesh.faces)) != 0)
    with pytest.raises(InvalidArgumentError, match="not watertight.*sdf_mesh"):
        signed_distance(np.zeros((1, 3)), mesh)
    with pytest.warns(RuntimeWarning, match="not watertight"):
        signed_distance(np.zeros((1, 3)), mesh, allow_non_watertight=True)
