"""Poisson-disk surface sampling: exact count, minimum spacing, on the surface, outward normals."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from scipy.spatial.distance import pdist

from dexgrasp_dataset.pipeline.poisson import poisson_disk_sample
from dexgrasp_env.grasp import signed_distance
from dexgrasp_env.errors import InvalidArgumentError

MESHES = {
    "box": trimesh.creation.box((0.045, 0.092, 0.176)),
    "cylinder": trimesh.creation.cylinder(radius=0.034, height=0.102, sections=64),
    "sphere": trimesh.creation.icosphere(subdivisions=3, radius=0.04),
}


@pytest.mark.parametrize("name", sorted(MESHES))
def test_spacing_count_surface_and_normals(name: str) -> None:
    mesh = MESHES[name]
    s = poisson_disk_sample(mesh, 128, np.random.default_rng(0))
    assert s.points.shape == (128, 3) and s.normals.shape == (128, 3)
    assert pdist(s.points).min() > s.radius > 0
    # a true Poisson-disk sample is much more even than random points: nearest neighbours
    # are all at least the radius apart, and the radius is near the area-packing estimate
    assert s.radius > 0.5 * np.sqrt(mesh.area / 128)
    assert np.abs(signed_distance(s.points, mesh)).max() < 1e-6
    np.testing.assert_allclose(np.linalg.norm(s.normals, axis=1), 1.0, atol=1e-9)
    outside = signed_distance(s.points + 2e-3 * s.normals, mesh)
    inside = signed_distance(s.points - 2e-3 * s.normals, mesh)
    assert (outside > 0).mean() > 0.97 and (inside < 0).mean() > 0.97  # edges may be ambiguous


def test_random_points_are_not_poisson() -> None:
    """The test above can fail: uniform random points violate the spacing the sampler reaches."""
    mesh = MESHES["box"]
    s = poisson_disk_sample(mesh, 128, np.random.default_rng(0))
    rand, _ = trimesh.sample.sample_surface(mesh, 128, seed=0)
    assert pdist(rand).min() < 0.5 * s.radius


def test_seeded_and_deterministic() -> None:
    a = poisson_disk_sample(MESHES["box"], 64, np.random.default_rng(5))
    b = poisson_disk_sample(MESHES["box"], 64, np.random.default_rng(5))
    c = poisson_disk_sample(MESHES["box"], 64, np.random.default_rng(6))
    np.testing.assert_array_equal(a.points, b.points)
    assert not np.allclose(a.points, c.points)


def test_bad_count() -> None:
    with pytest.raises(InvalidArgumentError, match="n must be >= 3"):
        poisson_disk_sample(MESHES["box"], 2, np.random.default_rng(0))
