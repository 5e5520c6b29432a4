"""``MeshSurface``: the object surface of the refinement, with the first derivatives it needs.

The normal at a query point ``p`` is the gradient of the signed distance ``D`` there: the face
normal where the closest point ``c`` lies inside a face, and ``(p - c) / D`` where it lies on an
edge or a vertex (where ``D`` is ~0 it falls back to the feature's pseudo-normal). The contact
point of ``p`` is ``c = p - D(p) n(p)``. Their Jacobians in ``p`` are exact:

* face: ``dc/dp = I - n n^T``, ``dn/dp = 0``;
* edge with unit direction ``e``: ``dc/dp = e e^T``, ``dn/dp = (I - e e^T - n n^T) / D``;
* vertex: ``dc/dp = 0``, ``dn/dp = (I - n n^T) / D``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from numpy.typing import ArrayLike

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp.mesh_distance import MeshDistance, serial_queries
from dexgrasp_env.grasp.sdf_kernel import EDGE_AB, EDGE_BC, EDGE_CA, FACE
from dexgrasp_env.validation import as_array

_TINY = 1e-9  # m: below this |D| the normal is the feature's pseudo-normal
_EDGE_ENDS = {EDGE_AB: (0, 1), EDGE_BC: (1, 2), EDGE_CA: (2, 0)}


@dataclass(frozen=True)
class SurfaceQuery:
    """Everything the refinement reads from the surface at N points (world frame, m).

    Attributes:
        distance: (N,) signed distance, negative inside.
        closest: (N, 3) closest surface points. normals: (N, 3) outward unit normals (the
            gradient of ``distance``).
        d_closest: (N, 3, 3) d closest / d point. d_normals: (N, 3, 3) d normal / d point (1/m).
    """

    distance: np.ndarray
    closest: np.ndarray
    normals: np.ndarray
    d_closest: np.ndarray
    d_normals: np.ndarray


class MeshSurface:
    """A watertight triangle mesh in the WORLD frame (m), queried exactly (BVH, float64).

    Raises:
        InvalidArgumentError: ``mesh`` is not a watertight ``trimesh.Trimesh``.
    """

    def __init__(self, mesh: trimesh.Trimesh) -> None:
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
            raise InvalidArgumentError(f"mesh must be a trimesh.Trimesh with faces, got {mesh!r}")
        if not mesh.is_watertight:
            raise InvalidArgumentError(
                f"mesh with {len(mesh.faces)} faces is not watertight; the refinement needs an "
                "inside and an outside (pass a convex hull or a repaired mesh)")
        self.mesh = mesh
        self._distance = MeshDistance(mesh)

    def signed_distance(self, points: ArrayLike) -> np.ndarray:
        """(N, 3) points, m -> (N,) signed distance, m (negative inside)."""
        with serial_queries():
            return self._distance.signed_distance(points)

    def closest(self, points: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(N, 3) points, m -> closest surface points (N, 3), m, and outward unit normals (N, 3)."""
        q = self.query(points)
        return q.closest, q.normals

    def query(self, points: ArrayLike) -> SurfaceQuery:
        """Signed distance, closest points, normals and their Jacobians at (N, 3) points (m)."""
        p = as_array("points", points, (3,), lead=1)
        with serial_queries():
            closest, tri, feat, pseudo = self._distance.closest_features(p)
        # the sign of the closest feature's pseudo-normal, as MeshDistance.distance_and_sign
        # takes it (the same traversal finds the same feature): one pass over the tree, not two
        sign = np.sign(np.einsum("ij,ij->i", p - closest, pseudo))
        dist = sign * np.linalg.norm(p - closest, axis=1)
        on_face = feat == FACE
        safe = np.where(np.abs(dist) > _TINY, dist, 1.0)
        normals = np.where((on_face | (np.abs(dist) <= _TINY))[:, None], pseudo,
                           (p - closest) / safe[:, None])
        eye = np.broadcast_to(np.eye(3), (len(p), 3, 3))
        nn = normals[:, :, None] * normals[:, None, :]
        d_closest = np.where(on_face[:, None, None], eye - nn, 0.0)
        d_normals = np.where(on_face[:, None, None], 0.0, (eye - nn) / safe[:, None, None])
        for code, (i, j) in _EDGE_ENDS.items():
            rows = np.flatnonzero(feat == code)
            if len(rows):
                e = tri[rows, j] - tri[rows, i]
                e /= np.linalg.norm(e, axis=1, keepdims=True)
                ee = e[:, :, None] * e[:, None, :]
                d_closest[rows] = ee
                d_normals[rows] = (eye[rows] - ee - nn[rows]) / safe[rows, None, None]
        flat = np.abs(dist) <= _TINY
        d_normals[flat] = 0.0
        return SurfaceQuery(dist, closest, normals, d_closest, d_normals)


__all__ = ["MeshSurface", "SurfaceQuery"]
