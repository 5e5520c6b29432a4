"""Rotations and quaternions: the one home of every conversion the project uses.

Quaternions are MuJoCo's (w, x, y, z); rotation matrices map body-frame vectors to the world
(``x_world = R x_body``); angles in rad. Batched functions say so in their shapes.
"""

from __future__ import annotations

import mujoco
import numpy as np

from dexgrasp_env.errors import InvalidArgumentError


def rot_x(angle: float) -> np.ndarray:
    """Rotation (3, 3) by ``angle`` about x."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(angle: float) -> np.ndarray:
    """Rotation (3, 3) by ``angle`` about y."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(angle: float) -> np.ndarray:
    """Rotation (3, 3) by ``angle`` about z (a yaw)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def quat_to_mat(quat: np.ndarray) -> np.ndarray:
    """Rotation matrix (3, 3) of a quaternion (4,) (w, x, y, z); normalised first.

    Raises:
        InvalidArgumentError: a zero-length or non-finite quaternion.
    """
    q = np.asarray(quat, dtype=float).reshape(4)
    norm = np.linalg.norm(q)
    if not np.isfinite(norm) or norm < 1e-12:
        raise InvalidArgumentError(f"quaternion must be finite and non-zero, got {q.tolist()}")
    out = np.zeros(9)
    mujoco.mju_quat2Mat(out, q / norm)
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


def yaw_quat(yaw: float) -> np.ndarray:
    """Quaternion (4,) of a rotation by ``yaw`` (rad) about world z."""
    return np.array([np.cos(yaw / 2.0), 0.0, 0.0, np.sin(yaw / 2.0)])


def axis_angle_matrices(axes: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues rotations (B, 3, 3) by ``angle`` about unit ``axes`` (B, 3)."""
    k = np.zeros((len(axes), 3, 3))
    k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -axes[:, 2], axes[:, 1], -axes[:, 0]
    k = k - np.swapaxes(k, 1, 2)
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def kabsch(local: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Rotations (B, 3, 3) minimising ``sum_i |R a_i + t - b_i|^2`` for points ``local`` (k, 3)
    and ``targets`` (B, k, 3) (least squares, proper rotations: det = +1)."""
    a = local - local.mean(0)
    b = targets - targets.mean(1, keepdims=True)
    u, _, vt = np.linalg.svd(np.einsum("ki,bkj->bij", a, b))
    v = np.swapaxes(vt, 1, 2)
    d = np.sign(np.linalg.det(v @ np.swapaxes(u, 1, 2)))
    d[d == 0] = 1.0
    fix = np.zeros((len(d), 3, 3))
    fix[:, 0, 0] = fix[:, 1, 1] = 1.0
    fix[:, 2, 2] = d
    return v @ fix @ np.swapaxes(u, 1, 2)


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
    return rot_z(-yaw) @ rotation


def slerp(quat0: np.ndarray, quat1: np.ndarray, t: float) -> np.ndarray:
    """Spherical linear interpolation (4,) between unit quaternions ``quat0`` (t = 0) and
    ``quat1`` (t = 1), along the shorter arc; normalised."""
    q0, q1 = np.asarray(quat0, float), np.asarray(quat1, float)
    dot = float(np.dot(q0, q1))
    if dot < 0.0:
        q1, dot = -q1, -dot
    if dot > 1.0 - 1e-9:
        out = q0 + t * (q1 - q0)
    else:
        angle = np.arccos(dot)
        out = (np.sin((1.0 - t) * angle) * q0 + np.sin(t * angle) * q1) / np.sin(angle)
    return out / np.linalg.norm(out)


def quat_angle(quat0: np.ndarray, quat1: np.ndarray) -> float:
    """Angle (rad, in [0, pi]) of the rotation between unit quaternions ``quat0`` and ``quat1``
    (4,), sign-folded (q and -q are the same rotation)."""
    return float(2.0 * np.arccos(min(1.0, abs(float(np.dot(quat0, quat1))))))


__all__ = ["axis_angle_matrices", "canonical_yaw", "kabsch", "mat_to_quat", "quat_about_axis",
           "quat_angle", "quat_pointing_down", "quat_to_mat", "random_quats", "rot_x", "rot_y",
           "rot_z", "slerp", "yaw_quat"]
