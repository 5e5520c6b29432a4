"""Signed distance of points to an object (m, negative inside), in the object's own frame.

A thin alias of :func:`dexgrasp_env.grasp.signed_distance` (exact closest-point magnitude, sign
by ray parity on the watertight ``sdf_mesh``), so the generator and the verifier use one definition.
"""

from __future__ import annotations

import numpy as np
import trimesh

from dexgrasp_env.grasp import signed_distance as _signed_distance


def signed_distance(points: np.ndarray, mesh: trimesh.Trimesh) -> np.ndarray:
    """(n,) signed distances (m, negative inside ``mesh``) of ``points`` (n, 3), mesh frame."""
    return np.asarray(_signed_distance(np.asarray(points, float).reshape(-1, 3), mesh), float)


__all__ = ["signed_distance"]
