"""Helpers of the simulation tests: object placement, surface clouds, pad IK (unique module
name so that test files can import it next to other test folders' conftest modules)."""

from __future__ import annotations

import mujoco
import numpy as np
import trimesh

from dexgrasp_env.hand.layout import FINGER_SLICES, FINGERS, GRASP_FINGERS
from dexgrasp_env.sim.physics import Physics


def yaw_quat(angle: float) -> np.ndarray:
    return np.array([np.cos(angle / 2), 0.0, 0.0, np.sin(angle / 2)])


def place(phys: Physics, asset, yaw: float = 0.0, xy=(0.0, 0.0)):
    """Put ``asset`` at rest on the table at (xy, yaw about z of its eval pose)."""
    quat = np.empty(4)
    mujoco.mju_mulQuat(quat, yaw_quat(yaw), np.asarray(asset.eval_quat, float))
    pos = asset.rest_position(quat, xy)
    phys.set_object_pose(pos, quat)
    return pos, quat


def surface_cloud(asset, pos, quat, n: int, seed: int) -> np.ndarray:
    """(n, 3) points sampled on the object surface at its world pose."""
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, quat)
    pts = trimesh.sample.sample_surface(asset.mesh, n, seed=seed)[0]
    return pts @ rot.reshape(3, 3).T + pos


def world_vertices(asset, pos, quat) -> np.ndarray:
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, quat)
    return asset.mesh.vertices @ rot.reshape(3, 3).T + pos


def pad_ik(phys: Physics, q0: np.ndarray, targets: np.ndarray, iters: int = 300) -> np.ndarray:
    """Damped least squares on wrist position + grasp-finger joints: pads (th, ff, mf) to
    ``targets`` (3, 3). Returns q (22,)."""
    q = q0.copy()
    cols = [0, 1, 2] + [c for f in GRASP_FINGERS for c in range(22)[FINGER_SLICES[f]]]
    lo, hi = phys.model.jnt_range[phys.index.hand_joints].T
    rows = [FINGERS.index(f) for f in GRASP_FINGERS]
    for _ in range(iters):
        phys.set_hand_q(q)
        err = (targets - phys.fingertip_positions()[rows]).reshape(9)
        if np.linalg.norm(err) < 1e-6:
            break
        jac = phys.pad_jacobians()[rows].reshape(9, 22)[:, cols]
        step = jac.T @ np.linalg.solve(jac @ jac.T + 1e-3 * np.eye(9), err)
        q[cols] = np.clip(q[cols] + 0.5 * step, lo[cols], hi[cols])
    return q
