"""Conversions between the wrist part of ``q`` and a palm pose: the one place they live.

The wrist joints are three world-frame slides followed by hinges about z, y, x (nested, intrinsic),
so the orientation of the last wrist link is ``R_w = Rz(yaw) Ry(pitch) Rx(roll)``. The palm body is
mounted on it with the fixed rotation ``R_mount = Ry(pi/2)`` (palm +z, the finger direction, maps
to the link's +x; palm +x, the grasping side, maps to the link's -z). Palm frame orientation in the
world: ``R_palm = R_w R_mount``; palm origin (the middle finger's base, as in menagerie): ``q[0:3]``.
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.rotations import mat_to_quat, rot_x, rot_y, rot_z

R_MOUNT = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
"""Palm frame in the last wrist link's frame (a rotation of +90 degrees about y)."""


def wrist_rotation(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """Rotation (3, 3) of the last wrist link: ``Rz(yaw) Ry(pitch) Rx(roll)`` (angles in rad)."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def wrist_angles(rotation: np.ndarray) -> np.ndarray:
    """Inverse of :func:`wrist_rotation`: (yaw, pitch, roll) in rad with pitch in [-pi/2, pi/2]."""
    r = np.asarray(rotation, dtype=float)
    if r.shape != (3, 3) or not np.all(np.isfinite(r)):
        raise InvalidArgumentError(f"rotation must be a finite (3, 3) matrix, got shape {r.shape}")
    pitch = np.arcsin(np.clip(-r[2, 0], -1.0, 1.0))
    if abs(r[2, 0]) < 1.0 - 1e-9:
        yaw = np.arctan2(r[1, 0], r[0, 0])
        roll = np.arctan2(r[2, 1], r[2, 2])
    else:  # gimbal lock: fingers straight up or down; put everything into yaw
        yaw = np.arctan2(-r[0, 1], r[1, 1])
        roll = 0.0
    return np.array([yaw, pitch, roll])


def palm_rotation_from_q(q: np.ndarray) -> np.ndarray:
    """World rotation (3, 3) of the palm frame for a hand configuration ``q`` (22,)."""
    q = np.asarray(q, dtype=float)
    return wrist_rotation(q[3], q[4], q[5]) @ R_MOUNT


def q_wrist_from_palm_pose(position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """The six wrist entries of ``q`` (3 m + 3 rad) that put the palm frame at this world pose."""
    position = np.asarray(position, dtype=float).reshape(3)
    r_w = np.asarray(rotation, dtype=float) @ R_MOUNT.T
    return np.concatenate([position, wrist_angles(r_w)])


def palm_pose_from_q(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Palm frame pose in the world: position (3,) m and quaternion (4,) (w, x, y, z)."""
    q = np.asarray(q, dtype=float)
    return q[0:3].copy(), mat_to_quat(palm_rotation_from_q(q))


__all__ = [
    "R_MOUNT",
    "palm_pose_from_q",
    "palm_rotation_from_q",
    "q_wrist_from_palm_pose",
    "wrist_angles",
    "wrist_rotation",
]
