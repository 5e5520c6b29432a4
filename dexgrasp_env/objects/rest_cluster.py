"""Grouping final drop orientations into distinct rest poses.

Two drops end in the same rest pose when the gravity direction in the object frame agrees within
``ANGLE_TOL``, or when the object looks the same on the table up to a turn about the vertical:
the (height, distance from the vertical through the COM) of surface samples, a yaw-invariant
description, match within ``SHAPE_TOL`` of the object size (mean symmetric nearest-neighbour
distance). The second test merges poses related by a symmetry of the object (opposite faces of a
box, a sphere in any orientation, a can rolled on its side).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from dexgrasp_env.rotations import quat_to_mat

ANGLE_TOL = np.deg2rad(5.0)
SHAPE_TOL = 0.01  # fraction of the bounding-box diagonal


def height_radius(points: np.ndarray, quat: np.ndarray) -> np.ndarray:
    """(height, horizontal distance) (n, 2) in m of object-frame ``points`` (n, 3) rotated by
    ``quat`` (4,); heights are measured from the lowest point."""
    world = points @ quat_to_mat(quat).T
    z = world[:, 2] - world[:, 2].min()
    return np.stack([z, np.linalg.norm(world[:, :2], axis=1)], axis=1)


def down_direction(quat: np.ndarray) -> np.ndarray:
    """The world's down direction (3,) in the object frame of orientation ``quat`` (w, x, y, z)."""
    return quat_to_mat(quat).T @ np.array([0.0, 0.0, -1.0])


def describe_pose(samples: np.ndarray, quat: np.ndarray) -> dict:
    """What :func:`same_pose` compares of one orientation ``quat`` (4,): its down direction and a
    tree of the (height, radius) of ``samples`` (m, 3) object-frame surface points."""
    return {"down": down_direction(quat), "tree": cKDTree(height_radius(samples, quat))}


def same_pose(a: dict, b: dict, tol: float) -> bool:
    """Whether two described drops (dicts with 'down' (3,) and 'tree' of height_radius) match."""
    if np.arccos(np.clip(a["down"] @ b["down"], -1.0, 1.0)) < ANGLE_TOL:
        return True
    d_ab = a["tree"].query(b["tree"].data, k=1)[0].mean()
    d_ba = b["tree"].query(a["tree"].data, k=1)[0].mean()
    return bool(0.5 * (d_ab + d_ba) < tol)


def cluster_poses(quats: np.ndarray, samples: np.ndarray, size: float) -> list[list[int]]:
    """Group drops by final orientation ``quats`` (n, 4); ``samples`` (m, 3) object-frame surface
    points; ``size`` m the bounding-box diagonal. Returns the member indices of each group, each
    led by its first member (greedy, in drop order)."""
    described = [describe_pose(samples, quat) for quat in quats]
    groups: list[list[int]] = []
    for i, item in enumerate(described):
        for group in groups:
            if same_pose(described[group[0]], item, SHAPE_TOL * size):
                group.append(i)
                break
        else:
            groups.append([i])
    return groups
