"""Poisson-disk sampling of a mesh surface: exactly ``n`` points, no two closer than a radius.

Method (sample elimination by dart throwing, cf. Cook 1986 / Bridson 2007 on surfaces):
1. draw a dense, area-uniform candidate set on the surface (``oversample * n`` points);
2. visit the candidates in a random order and accept one when no accepted point lies within ``r``
   (Euclidean distance), which guarantees a minimum spacing ``> r``;
3. bisect ``r`` for the largest radius that still accepts at least ``n`` points and keep the first
   ``n`` accepted (they keep the spacing).
Normals are the outward face normals of the faces the points lie on (object frame).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from scipy.spatial import cKDTree

from dexgrasp_env.errors import InvalidArgumentError


@dataclass(frozen=True)
class SurfaceSample:
    """Points on a surface.

    Attributes:
        points: (n, 3) positions (m), mesh frame.
        normals: (n, 3) outward unit normals, mesh frame.
        radius: the minimum spacing (m): every pair is farther apart than this.
    """

    points: np.ndarray
    normals: np.ndarray
    radius: float


def uniform_surface_points(
    mesh: trimesh.Trimesh, count: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Area-uniform random points (count, 3) and their face normals (count, 3) on ``mesh``."""
    areas = np.asarray(mesh.area_faces, dtype=float)
    faces = rng.choice(len(areas), size=count, p=areas / areas.sum())
    u, v = rng.random(count), rng.random(count)
    flip = u + v > 1.0
    u[flip], v[flip] = 1.0 - u[flip], 1.0 - v[flip]
    tri = np.asarray(mesh.triangles)[faces]  # (count, 3, 3)
    points = tri[:, 0] + u[:, None] * (tri[:, 1] - tri[:, 0]) + v[:, None] * (tri[:, 2] - tri[:, 0])
    return points, np.asarray(mesh.face_normals)[faces]


def _dart_throw(tree: cKDTree, points: np.ndarray, radius: float, need: int) -> np.ndarray:
    """Indices accepted (in visiting order) at this radius; stops early after ``need`` accepts."""
    blocked = np.zeros(len(points), dtype=bool)
    accepted: list[int] = []
    for i in range(len(points)):
        if blocked[i]:
            continue
        accepted.append(i)
        if len(accepted) >= need:
            break
        blocked[tree.query_ball_point(points[i], radius)] = True
    return np.asarray(accepted, dtype=np.int64)


def poisson_disk_sample(
    mesh: trimesh.Trimesh,
    n: int,
    rng: np.random.Generator,
    oversample: int = 30,
    iterations: int = 18,
) -> SurfaceSample:
    """Exactly ``n`` Poisson-disk points on ``mesh`` with the largest spacing bisection finds.

    Args:
        mesh: a triangle mesh (m), any frame; normals follow its face winding (outward for a
            watertight, consistently wound mesh).
        n: number of points (>= 3).
        rng: random generator (candidate positions and visiting order).
        oversample: candidates per requested point.
        iterations: bisection steps on the radius.
    """
    if n < 3:
        raise InvalidArgumentError(f"n must be >= 3 points, got {n}")
    if oversample < 4:
        raise InvalidArgumentError(f"oversample must be >= 4, got {oversample}")
    points, normals = uniform_surface_points(mesh, oversample * n, rng)
    tree = cKDTree(points)
    lo, hi = 0.0, 2.0 * np.sqrt(mesh.area / n)
    best = np.arange(n)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        picked = _dart_throw(tree, points, mid, n)
        if len(picked) >= n:
            lo, best = mid, picked
        else:
            hi = mid
    return SurfaceSample(points[best], normals[best], float(lo))


__all__ = ["SurfaceSample", "poisson_disk_sample", "uniform_surface_points"]
