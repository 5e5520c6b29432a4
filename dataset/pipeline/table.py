"""Remove the sampled points that touch the table (world z near 0) at a rest pose."""

from __future__ import annotations

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.rotations import quat_to_mat


def to_world(
    points: np.ndarray, normals: np.ndarray, position: np.ndarray, quat: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Object-frame points/normals (n, 3) to the world frame of an object pose (m, (w, x, y, z))."""
    rot = quat_to_mat(quat)
    return points @ rot.T + np.asarray(position, float), normals @ rot.T


def off_table_mask(points_world: np.ndarray, contact_tol: float = 0.003) -> np.ndarray:
    """(n,) True for points that do not touch the table: world z > ``contact_tol`` (m).

    The table top is z = 0; a point within ``contact_tol`` of it is in contact with (or hidden
    by) the table and cannot be a fingertip contact.
    """
    if contact_tol < 0:
        raise InvalidArgumentError(f"contact_tol must be >= 0 m, got {contact_tol}")
    return np.asarray(points_world)[:, 2] > contact_tol


__all__ = ["off_table_mask", "to_world"]
