"""signed_distance / MeshDistance vs closed forms and an independent brute force (negative inside),
points on the surface, sharp features, orientation, caching and the watertightness guard."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from mesh_reference import brute_distance, brute_signed_distance

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp import MeshDistance, signed_distance

HALF = np.array([0.05, 0.03, 0.1])


def box_sdf(p: np.ndarray, half: np.ndarray) -> np.ndarray:
    q = np.abs(p) - half
    return np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)


def test_box_closed_form() -> None:
    mesh = trimesh.creation.box(extents=2 * HALF)
    p = np.random.default_rng(0).uniform(-0.15, 0.15, size=(5000, 3))
    d = signed_distance(p, mesh)
    assert np.abs(d - box_sdf(p, HALF)).max() < 1e-9
    assert (d < 0).any() and (d > 0).any()


def test_box_sharp_features() -> None:
    """Points just off the corners and edges, where only the vertex / edge pseudo-normal is right."""
    mesh = trimesh.creation.box(extents=2 * HALF)
    rng = np.random.default_rng(1)
    corners = np.array(np.meshgrid(*[[-1, 1]] * 3)).reshape(3, -1).T * HALF
    mids = np.concatenate([corners * np.roll([0, 1, 1], s) for s in range(3)])
    base = np.repeat(np.concatenate([corners, mids]), 50, axis=0)
    p = base + rng.normal(size=base.shape) * 1e-4
    assert np.abs(signed_distance(p, mesh) - box_sdf(p, HALF)).max() < 1e-9


def test_icosphere_vs_brute_force() -> None:
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.05)
    p = np.random.default_rng(2).uniform(-0.08, 0.08, size=(600, 3))
    d = signed_distance(p, mesh)
    assert np.abs(d - brute_signed_distance(p, mesh.vertices, mesh.faces)).max() < 1e-9
    exact = np.linalg.norm(p, axis=1) - 0.05  # the polyhedron lies inside the true sphere
    assert np.all(d[exact < -1e-3] < 0) and np.all(d[exact > 1e-3] > 0)


def test_torus_vs_brute_force() -> None:
    """A non-convex watertight mesh: distance and winding-number sign from the brute force."""
    mesh = trimesh.creation.torus(major_radius=0.05, minor_radius=0.02)
    assert mesh.is_watertight
    rng = np.random.default_rng(3)
    p = rng.uniform([-0.08, -0.08, -0.03], [0.08, 0.08, 0.03], size=(800, 3))
    ref = brute_signed_distance(p, mesh.vertices, mesh.faces)
    d = signed_distance(p, mesh)
    assert np.abs(d - ref).max() < 1e-9
    assert (d < 0).sum() > 50 and (d > 0).sum() > 50
    near = mesh.vertices + rng.normal(size=mesh.vertices.shape) * 1e-5  # vertex / edge regions
    assert np.abs(signed_distance(near, mesh) - brute_signed_distance(
        near, mesh.vertices, mesh.faces)).max() < 1e-9


def test_points_on_surface() -> None:
    mesh = trimesh.creation.torus(major_radius=0.05, minor_radius=0.02)
    rng = np.random.default_rng(4)
    tri = mesh.vertices[mesh.faces]
    w = rng.dirichlet(np.ones(3), size=len(tri))
    on = np.concatenate([np.einsum("fk,fkd->fd", w, tri), mesh.vertices,
                         tri[:, :2].mean(axis=1)])  # faces, vertices, edge midpoints
    assert np.abs(signed_distance(on, mesh)).max() < 1e-12


def test_inward_winding_and_translation() -> None:
    mesh = trimesh.creation.box(extents=2 * HALF)
    flipped = trimesh.Trimesh(mesh.vertices, mesh.faces[:, ::-1], process=False)
    assert flipped.volume < 0
    p = np.random.default_rng(5).uniform(-0.15, 0.15, size=(1000, 3))
    assert np.abs(signed_distance(p, flipped) - box_sdf(p, HALF)).max() < 1e-9
    shift = np.array([0.01, -0.02, 0.03])
    md = MeshDistance.of(mesh)
    assert MeshDistance.of(mesh) is md  # cached on the mesh
    signed_distance(p, mesh)
    mesh.apply_translation(shift)  # trimesh clears its cache: no stale structure
    assert MeshDistance.of(mesh) is not md
    assert np.abs(signed_distance(p, mesh) - box_sdf(p - shift, HALF)).max() < 1e-9


def test_non_watertight_guard() -> None:
    mesh = trimesh.creation.box(extents=(0.1, 0.1, 0.1))
    mesh.update_faces(np.arange(len(mesh.faces)) != 0)
    with pytest.raises(InvalidArgumentError, match="not watertight.*sdf_mesh"):
        signed_distance(np.zeros((1, 3)), mesh)
    p = np.random.default_rng(6).uniform(-0.1, 0.1, size=(200, 3))
    with pytest.warns(RuntimeWarning, match="not watertight"):
        d = signed_distance(p, mesh, allow_non_watertight=True)
    assert np.abs(np.abs(d) - brute_distance(p, mesh.vertices, mesh.faces)).max() < 1e-12
    assert np.array_equal(d < 0, mesh.contains(p) & (np.abs(d) > 0))  # sign: ray parity, as before


def test_bad_input() -> None:
    mesh = trimesh.creation.box(extents=(0.1, 0.1, 0.1))
    with pytest.raises(InvalidArgumentError, match=r"points must have shape \(B, 3\)"):
        signed_distance(np.zeros((4, 2)), mesh)
    with pytest.raises(InvalidArgumentError, match="mesh must be a trimesh.Trimesh"):
        MeshDistance("box")  # type: ignore[arg-type]
    assert signed_distance(np.zeros((0, 3)), mesh).shape == (0,)


def test_closest_on_random_and_degenerate_triangles() -> None:
    """Every Voronoi region of random triangles, and zero-area triangles (segment fallback)."""
    from dexgrasp_env.grasp.sdf_kernel import closest_on_triangle
    rng = np.random.default_rng(7)
    for degenerate in (False, True):
        tri = rng.normal(size=(300, 3, 3))
        if degenerate:
            tri[:, 2] = tri[:, 0] + rng.uniform(-2, 2, size=(300, 1)) * (tri[:, 1] - tri[:, 0])
        p = rng.normal(size=(300, 3)) * 2
        got = np.array([np.linalg.norm(p[s] - closest_on_triangle(p[s], *tri[s])[:3])
                        for s in range(300)])
        ref = np.array([brute_distance(p[s:s + 1], tri[s], np.array([[0, 1, 2]]))[0]
                        for s in range(300)])
        assert np.abs(got - ref).max() < 1e-12
