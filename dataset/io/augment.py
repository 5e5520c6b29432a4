"""The paper's training augmentation: random table-plane translation and yaw of whole samples.

A sample (point cloud, hand configuration, contacts, normals, forces, rest pose) is rigidly moved
by ``x -> Rz(yaw) (x - c) + c + (dx, dy, 0)`` with ``c`` the object's rest position, so the grasp
stays physically identical relative to the object (and the table, which is invariant under it).
:func:`move_to_pose` moves a sample to another pose of its object (a camera cloud's pose).
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.hand.pose import palm_rotation_from_q, q_wrist_from_palm_pose
from dexgrasp_env.rotations import mat_to_quat, quat_to_mat, rot_z


def move_sample(sample: dict[str, np.ndarray], yaw: float, shift: np.ndarray) -> dict[str, np.ndarray]:
    """One sample's arrays (unbatched shapes of the reader) moved by ``yaw`` (rad) about the
    vertical through its rest position and by ``shift`` (2,) m in x, y."""
    rot = rot_z(yaw)
    c = sample["rest_pose"][:3]
    d = np.r_[shift, 0.0]
    move = lambda x: (x - c) @ rot.T + c + d  # noqa: E731
    out = dict(sample)
    out["point_cloud"] = move(sample["point_cloud"])
    out["contacts"] = move(sample["contacts"])
    out["normals"] = sample["normals"] @ rot.T
    out["forces"] = sample["forces"] @ rot.T
    pose = sample["rest_pose"].copy()
    pose[:3] = c + d
    pose[3:] = mat_to_quat(rot @ quat_to_mat(pose[3:]))
    out["rest_pose"] = pose
    q = sample["q"].copy()
    q[:6] = q_wrist_from_palm_pose(move(q[None, :3])[0], rot @ palm_rotation_from_q(q))
    out["q"] = q
    return out


def pose_transform(from_pose: np.ndarray, to_pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The rigid motion ``x -> R x + t`` that takes an object at ``from_pose`` (7,) to ``to_pose``
    (7,) (position m, quaternion w, x, y, z; world): ``R = R_to R_from^T`` (3, 3),
    ``t = p_to - R p_from`` (3,) m."""
    a, b = np.asarray(from_pose, float), np.asarray(to_pose, float)
    rot = quat_to_mat(b[3:7] / np.linalg.norm(b[3:7])) @ quat_to_mat(a[3:7] / np.linalg.norm(a[3:7])).T
    return rot, b[:3] - rot @ a[:3]


def move_to_pose(sample: dict[str, np.ndarray], pose: np.ndarray,
                 point_cloud: np.ndarray) -> dict[str, np.ndarray]:
    """One sample (unbatched shapes of the reader) moved rigidly with its object from its
    ``rest_pose`` to ``pose`` (7,): contacts and q's wrist move, normals and forces turn, and
    the point cloud becomes ``point_cloud`` (n, 3) m (the cloud observed at ``pose``)."""
    rot, t = pose_transform(sample["rest_pose"], pose)
    move = lambda x: x @ rot.T + t  # noqa: E731
    out = dict(sample)
    out["point_cloud"] = np.asarray(point_cloud, float)
    out["contacts"] = move(sample["contacts"])
    out["normals"] = sample["normals"] @ rot.T
    out["forces"] = sample["forces"] @ rot.T
    new = np.asarray(pose, float).copy()
    new[3:] /= np.linalg.norm(new[3:])
    out["rest_pose"] = new
    q = sample["q"].copy()
    q[:6] = q_wrist_from_palm_pose(move(q[None, :3])[0], rot @ palm_rotation_from_q(q))
    out["q"] = q
    return out


def augment_batch(arrays: dict[str, np.ndarray], rng: np.random.Generator,
                  max_translation: float) -> dict[str, np.ndarray]:
    """Batched :func:`move_sample` with yaw ~ U[-pi, pi) and shift ~ U[-t, t]^2 per sample."""
    b = len(arrays["q"])
    yaws = rng.uniform(-np.pi, np.pi, b)
    shifts = rng.uniform(-max_translation, max_translation, (b, 2))
    moved = [move_sample({k: v[i] for k, v in arrays.items()}, yaws[i], shifts[i]) for i in range(b)]
    return {k: np.stack([m[k] for m in moved]) for k in arrays}


__all__ = ["augment_batch", "move_sample", "move_to_pose", "pose_transform"]
