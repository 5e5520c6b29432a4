"""Exact signed distance to a triangle mesh, preprocessed once per mesh (BVH + pseudo-normals).

The magnitude is the distance to the closest point on the triangles (float64, exact up to
round-off). The sign is that of ``(p - c) . N`` where ``c`` is the closest point and ``N`` the
angle-weighted pseudo-normal of the feature ``c`` lies on (face normal; sum of the two face normals
of an edge; for a vertex, the incident face normals weighted by their corner angles). For a
watertight, consistently wound mesh this sign is exact (Baerentzen & Aanaes 2005); inward-wound
meshes (negative volume) are handled by flipping the pseudo-normals.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numba
import numpy as np
import trimesh
from numpy.typing import ArrayLike

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp.sdf_kernel import BOX_PAD, build_bvh, query, query_closest
from dexgrasp_env.validation import as_array

CACHE_KEY = "dexgrasp_mesh_distance"
"""Key of the :class:`MeshDistance` in a mesh's trimesh cache (cleared when the mesh changes)."""


def pseudo_normals(vertices: np.ndarray, faces: np.ndarray, face_edges: np.ndarray, n_edges: int
                   ) -> np.ndarray:
    """(F, 7, 3) pseudo-normals per face: face, edges AB/BC/CA, vertices A/B/C (not normalised)."""
    tri = vertices[faces]  # (F, 3, 3)
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    norm = np.linalg.norm(cross, axis=1, keepdims=True)
    fn = np.divide(cross, norm, out=np.zeros_like(cross), where=norm > 0)
    edge_n = np.zeros((n_edges, 3))
    np.add.at(edge_n, face_edges.ravel(), np.repeat(fn, 3, axis=0))
    u = np.roll(tri, -1, axis=1) - tri  # corner k: edges to the next and previous vertex
    w = np.roll(tri, 1, axis=1) - tri
    angle = np.arctan2(np.linalg.norm(np.cross(u, w), axis=2), np.sum(u * w, axis=2))  # (F, 3)
    vert_n = np.zeros((len(vertices), 3))
    np.add.at(vert_n, faces.ravel(), (angle[:, :, None] * fn[:, None, :]).reshape(-1, 3))
    return np.concatenate([fn[:, None], edge_n[face_edges], vert_n[faces]], axis=1)


@contextmanager
def serial_queries() -> Iterator[None]:
    """Run the distance kernels on one numba thread inside the block (numba's setting is per
    calling thread; restored on exit). For small queries (a few hundred points), where waking
    numba's thread pool costs more than the query and its spinning workers slow torch in the
    same process (docs/planners.md, "Calibration notes")."""
    previous = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        yield
    finally:
        numba.set_num_threads(previous)


class MeshDistance:
    """Distance queries against one triangle mesh (build once, query many times; thread-safe).

    Args:
        mesh: the surface (m). The structure copies the geometry: later edits of ``mesh`` are not
            seen; use :meth:`of` to get an instance that is rebuilt whenever the mesh changes.
    """

    def __init__(self, mesh: trimesh.Trimesh) -> None:
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
            raise InvalidArgumentError(f"mesh must be a trimesh.Trimesh with faces, got {mesh!r}")
        v = np.asarray(mesh.vertices, dtype=np.float64)
        f = np.asarray(mesh.faces, dtype=np.int64)
        tri = v[f]
        pad = BOX_PAD * max(float(np.linalg.norm(np.ptp(v, axis=0))), 1e-12)
        order, *self._tree = build_bvh(tri.min(axis=1), tri.max(axis=1), tri.mean(axis=1), pad)
        self._tri = np.ascontiguousarray(tri[order])
        pseudo = pseudo_normals(v, f, np.asarray(mesh.faces_unique_edges), len(mesh.edges_unique))
        orient = -1.0 if mesh.is_watertight and mesh.volume < 0 else 1.0
        self._pseudo = np.ascontiguousarray(orient * pseudo[order])
        self.watertight = bool(mesh.is_watertight)

    @classmethod
    def of(cls, mesh: trimesh.Trimesh) -> MeshDistance:
        """The instance stored in ``mesh``'s trimesh cache, built on first use (trimesh clears its
        cache when vertices or faces change, so it never goes stale)."""
        md = mesh._cache[CACHE_KEY]
        if md is None:
            md = cls(mesh)
            mesh._cache[CACHE_KEY] = md
        return md

    def distance_and_sign(self, points: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(N, 3) points, m -> (unsigned distance (N,), m; pseudo-normal sign (N,) in {-1, 0, 1})."""
        p = np.ascontiguousarray(as_array("points", points, (3,), lead=1))
        dist, sign = np.empty(len(p)), np.empty(len(p))
        if len(p):
            query(p, self._tri, self._pseudo, *self._tree, dist, sign)
        return dist, sign

    def signed_distance(self, points: ArrayLike) -> np.ndarray:
        """(N, 3) points, m -> (N,) signed distance, m: negative inside, 0 on the surface.

        Exact for watertight meshes; on others the sign is that of the nearest feature's
        pseudo-normal, which is meaningless where the surface has holes.
        """
        dist, sign = self.distance_and_sign(points)
        return np.where(sign < 0, -dist, dist)

    def closest_features(self, points: ArrayLike
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(N, 3) points, m -> closest surface points (N, 3) m, the triangles they lie on
        (N, 3, 3) m, feature codes (N,) (``sdf_kernel.FACE``, ``EDGE_AB`` .. ``VERT_C``) and the
        features' unit pseudo-normals (N, 3), oriented outward."""
        p = np.ascontiguousarray(as_array("points", points, (3,), lead=1))
        closest, slot, feat = np.empty((len(p), 3)), np.empty(len(p), np.int64), np.empty(len(p), np.int64)
        if len(p):
            query_closest(p, self._tri, *self._tree, closest, slot, feat)
        pseudo = self._pseudo[slot, feat]
        norm = np.linalg.norm(pseudo, axis=1, keepdims=True)
        return closest, self._tri[slot], feat, np.divide(pseudo, norm, out=np.zeros_like(pseudo),
                                                          where=norm > 0)
