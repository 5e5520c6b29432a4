"""Signed distance to a triangle mesh (paper eq. signed_distance): negative inside the object."""

from __future__ import annotations

import warnings

import numpy as np
import trimesh
from numpy.typing import ArrayLike

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp.mesh_distance import MeshDistance
from dexgrasp_env.validation import as_array


def signed_distance(points: ArrayLike, mesh: trimesh.Trimesh,
                    allow_non_watertight: bool = False) -> np.ndarray:
    """``D(p, O)``: distance to the closest surface point, negated for points inside.

    Exact (float64): the magnitude is the distance to the closest point on the triangles and the
    sign comes from the angle-weighted pseudo-normal of the closest face / edge / vertex
    (:class:`MeshDistance`, a BVH built once per mesh and kept in the mesh's trimesh cache, which
    trimesh clears when the mesh changes). On a non-watertight mesh (only with
    ``allow_non_watertight``) the sign comes from ``mesh.contains`` (ray parity), as before.

    Args:
        points: (N, 3) query points, m, in the mesh's frame.
        mesh: the object surface. Must be watertight; for scanned meshes use the object's
            ``sdf_mesh`` proxy (a repaired / convex-decomposed watertight mesh).
        allow_non_watertight: evaluate anyway on a non-watertight mesh (warns; signs may be wrong).

    Returns:
        (N,) signed distances, m (negative inside, 0 on the surface).
    """
    p = as_array("points", points, (3,), lead=1)
    if not isinstance(mesh, trimesh.Trimesh):
        raise InvalidArgumentError(f"mesh must be a trimesh.Trimesh, got {type(mesh).__name__}")
    if not mesh.is_watertight:
        msg = (f"mesh with {len(mesh.faces)} faces is not watertight, so inside/outside is "
               "undefined; pass the object's sdf_mesh proxy")
        if not allow_non_watertight:
            raise InvalidArgumentError(msg + " (or allow_non_watertight=True to accept wrong signs)")
        warnings.warn(msg + "; signs may be wrong", RuntimeWarning, stacklevel=2)
    if len(p) == 0:
        return np.zeros(0)
    md = MeshDistance.of(mesh)
    if md.watertight:
        return md.signed_distance(p)
    dist, _ = md.distance_and_sign(p)
    return np.where(mesh.contains(p), -dist, dist)
