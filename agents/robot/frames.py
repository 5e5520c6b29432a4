"""Rigid transforms between the robot's frames: 4 x 4 homogeneous matrices (m), one place.

Frames used by the pipeline (docs/robot.md):

- ``base``: the robot's base frame; observations and commands are expressed in it.
- ``world``: the planning frame of the planners and DexGrasp-v0 (z up, table top at z = 0).
  ``T_base_world`` (the world frame seen from the base) maps world points into the base frame.
- ``palm``: the Allegro palm frame of :mod:`dexgrasp_env.hand.pose` (the wrist pose of an action).
- ``flange``: the arm's end-effector flange; ``T_flange_palm`` is the hand-mount transform.
- ``camera``: a depth camera's optical frame (OpenCV: x right, y down, z forward).
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.rotations import mat_to_quat, quat_to_mat


def as_transform(name: str, value: object) -> np.ndarray:
    """``value`` as a (4, 4) float rigid transform (rotation orthonormal, det +1, last row 0 0 0 1).

    Raises:
        InvalidArgumentError: naming ``name`` and the bad shape or entries.
    """
    t = np.array(value, dtype=float)
    if t.shape != (4, 4) or not np.all(np.isfinite(t)):
        raise InvalidArgumentError(f"{name} must be a finite 4 x 4 matrix, got shape {t.shape}")
    rot = t[:3, :3]
    if (not np.allclose(t[3], [0, 0, 0, 1], atol=1e-9)
            or not np.allclose(rot @ rot.T, np.eye(3), atol=1e-6)
            or np.linalg.det(rot) < 0):
        raise InvalidArgumentError(f"{name} must be a rigid transform (orthonormal rotation with "
                                   f"det +1, last row 0 0 0 1), got {t.tolist()}")
    return t


def make_transform(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    """(4, 4) transform from a rotation (3, 3) and a translation (3,) m."""
    t = np.eye(4)
    t[:3, :3] = np.asarray(rotation, float)
    t[:3, 3] = np.asarray(translation, float).reshape(3)
    return t


def invert(t: np.ndarray) -> np.ndarray:
    """Inverse (4, 4) of a rigid transform ``t``."""
    rot = t[:3, :3]
    return make_transform(rot.T, -rot.T @ t[:3, 3])


def transform_points(t: np.ndarray, points: np.ndarray) -> np.ndarray:
    """``points`` (N, 3) mapped by ``t`` (4, 4): ``R p + t``."""
    p = np.asarray(points, float)
    return p @ t[:3, :3].T + t[:3, 3]


def pose_to_transform(position: np.ndarray, quat: np.ndarray) -> np.ndarray:
    """(4, 4) transform of a pose: position (3,) m, quaternion (4,) w, x, y, z (normalised here)."""
    q = np.asarray(quat, float)
    return make_transform(quat_to_mat(q / np.linalg.norm(q)), position)


def transform_to_pose(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position (3,) m and quaternion (4,) w, x, y, z (w >= 0) of a transform (4, 4)."""
    q = mat_to_quat(t[:3, :3])
    return t[:3, 3].copy(), (q if q[0] >= 0 else -q)


__all__ = ["as_transform", "invert", "make_transform", "pose_to_transform", "transform_points",
           "transform_to_pose"]
