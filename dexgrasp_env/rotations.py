"""Quaternion helpers for object poses (MuJoCo's w, x, y, z; rotations object -> world)."""

from __future__ import annotations

import mujoco
import numpy as np


def quat_to_mat(quat: np.ndarray) -> np.ndarray:
    """Rotation matrix (3, 3) of a quaternion (4,) (w, x, y, z); normalised first."""
    q = np.asarray(quat, dtype=float)
    out = np.zeros(9)
    mujoco.mju_quat2Mat(out, q / np.linalg.norm(q))
    return out.reshape(3, 3)


def mat_to_quat(mat: np.ndarray) -> np.ndarray:
    """Quaternion (4,) (w, x, y, z) with w >= 0 of a rotation matrix (3, 3)."""
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(mat, dtype=float).ravel())
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def quat_about_axis(axis: np.ndarray, angle: float) -> np.ndarray:
    """Quaternion (4,) of a rotation by ``angle`` (rad) about ``axis`` (3,)."""
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * a])


def quat_pointing_down(direction: np.ndarray) -> np.ndarray:
    """Quaternion (4,) of the smallest rotation turning object-frame ``direction`` (3,) to -z."""
    d = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    down = np.array([0.0, 0.0, -1.0])
    axis = np.cross(d, down)
    sin, cos = np.linalg.norm(axis), float(d @ down)
    if sin < 1e-12:
        if cos > 0:
            return np.array([1.0, 0.0, 0.0, 0.0])
        return quat_about_axis(np.array([1.0, 0.0, 0.0]), np.pi)
    return quat_about_axis(axis, float(np.arctan2(sin, cos)))


def random_quats(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` uniformly distributed unit quaternions (n, 4), w >= 0."""
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q * np.where(q[:, :1] < 0, -1.0, 1.0)


def canonical_yaw(rotation: np.ndarray) -> np.ndarray:
    """Rotate ``rotation`` (3, 3) about world z so its reference axis points along world +x.

    The reference axis is the object-frame axis (x, y or z, first on ties) whose world image has
    the largest horizontal component; the result keeps the gravity direction in the object frame.
    """
    horizontal = np.linalg.norm(rotation[:2, :], axis=0)  # (3,) per object axis
    k = int(np.argmax(np.round(horizontal, 6)))
    yaw = np.arctan2(rotation[1, k], rotation[0, k])
    c, s = np.cos(-yaw), np.sin(-yaw)
    rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return rz @ rotation
