"""Projection of CVAE placements onto the object model."""

from __future__ import annotations

import numpy as np
import trimesh

from dexgrasp_agents.perception import convex_hull_model
from dexgrasp_agents.planners.bilevel.surface import MeshSurface
from dexgrasp_agents.planners.proposals import project_placements


def test_projection_lands_on_the_surface_at_the_nearest_point():
    rng = np.random.default_rng(0)
    box = trimesh.creation.box((0.06, 0.1, 0.18))
    box.apply_translation([0.01, -0.02, 0.09])
    model = convex_hull_model(np.asarray(box.vertices))
    points = rng.uniform([-0.06, -0.1, 0.0], [0.08, 0.06, 0.2], (20, 3, 3))
    contacts, normals = project_placements(points, MeshSurface(model.mesh))
    assert contacts.shape == normals.shape == (20, 3, 3)
    flat_c, flat_n = contacts.reshape(-1, 3), normals.reshape(-1, 3)
    assert np.abs(model.signed_distance(flat_c)).max() < 1e-9
    assert np.allclose(np.linalg.norm(flat_n, axis=1), 1.0)
    # outward: a step along the normal leaves the object, a step against it enters
    assert np.all(model.signed_distance(flat_c + 1e-3 * flat_n) > 0)
    assert np.all(model.signed_distance(flat_c - 1e-3 * flat_n) < 0)
    # nearest: no sample of the surface is closer to the query than its projection
    samples = box.sample(20000, seed=1)
    q = points.reshape(-1, 3)
    dense = np.linalg.norm(q[:, None] - samples[None], axis=2).min(1)
    assert np.all(np.linalg.norm(q - flat_c, axis=1) <= dense + 1e-9)
    # trimesh's own closest point agrees
    ref, _, _ = trimesh.proximity.closest_point(box, q)
    assert np.allclose(flat_c, ref, atol=1e-7)
