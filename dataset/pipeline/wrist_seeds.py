"""Wrist seeds for the grasp IK: the palm faces the contacts, each pad faces its surface normal.

For a finger assignment with pad targets ``T`` (thumb, index, middle) and outward normals ``n``,
a nominal tripod posture of the fingers is fitted rigidly (weighted Kabsch) so that its pads land
on ``T`` and each pad's outward direction ``u_i`` lines up with ``-n_i`` (six correspondences:
``L_i -> T_i`` and ``L_i + w u_i -> T_i - w n_i``), then swung about the thumb-to-fingers axis by a
few angles. Several postures (mid-range, more open, more closed) give different apertures. Seeds
whose palm centre is low over the table or whose palm faces away from the object centre rank
last; the best ``count`` per assignment are returned, best first.
"""

from __future__ import annotations

import numpy as np
import torch

from dexgrasp_env.hand.layout import WRIST_POS, WRIST_ROT
from dexgrasp_env.hand.pose import wrist_angles
from dexgrasp_env.kinematics import HandKinematics
from dexgrasp_env.kinematics.seed import mid_range_q
from dexgrasp_env.rotations import axis_angle_matrices, kabsch

PALM_NORMAL_WRIST = np.array([0.0, 0.0, -1.0])
"""The palm's grasping-side normal at zero wrist angles (world), rotated by the wrist: the palm
frame's +x (grasping side) through the mount rotation ``R_MOUNT`` (see :mod:`dexgrasp_env.hand.pose`)."""


def nominal_postures(kin: HandKinematics, curl: tuple[float, ...]) -> np.ndarray:
    """(K, nq) tripod postures with the wrist at the origin: the grasping fingers' mid-range
    flexion (the hand's :attr:`~dexgrasp_env.hand.HandSpec.flexion` joints: the Allegro's j1-j3,
    the LEAP's j0, j2, j3 and thumb j2, j3) scaled by each entry of ``curl``."""
    hand = kin.hand
    mid = mid_range_q(kin).numpy().copy()
    out = []
    for scale in curl:
        q = mid.copy()
        for f in hand.grasp_fingers:
            s = hand.finger_slices[f]
            factor = np.ones(s.stop - s.start)
            factor[list(hand.flexion[hand.fingers.index(f)])] = scale
            q[s] *= factor
        out.append(np.clip(q, kin.lower.numpy(), kin.upper.numpy()))
    return np.stack(out)


def nominal_pads(kin: HandKinematics, posture: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pad positions (3, 3) m and outward pad normals (3, 3) (thumb, index, middle), and the
    palm centre (3,) m, for a posture with the wrist at the origin (all from the model's FK)."""
    q = torch.as_tensor(posture, dtype=kin.dtype)
    order = list(kin.hand.grasp_finger_index)
    tips = kin.fingertips(q)[0, order].numpy()
    dirs = kin.pad_normals(q)[0, order].numpy()
    return tips, dirs, kin.frame_positions(q, ["palm_center"])[0, 0].numpy()


def _fit(pads: np.ndarray, dirs: np.ndarray, targets: np.ndarray, normals: np.ndarray,
         w: float) -> tuple[np.ndarray, np.ndarray]:
    """Rotations (B, 3, 3) and translations (B, 3) of the weighted pad + direction fit; the
    direction correspondences sit ``w`` (m) along the pad and inward contact normals."""
    local = np.concatenate([pads, pads + w * dirs])
    world = np.concatenate([targets, targets - w * normals], axis=1)
    rot = kabsch(local, world)
    return rot, world.mean(1) - np.einsum("bij,j->bi", rot, local.mean(0))


def _seed_batch(nominal: tuple[np.ndarray, np.ndarray, np.ndarray], posture: np.ndarray,
                targets: np.ndarray, normals: np.ndarray, angle: float, centre: np.ndarray,
                weight: float) -> tuple[np.ndarray, np.ndarray]:
    """Seeds (B, 22) for one posture and swing angle, and their scores (B,) (higher = better)."""
    pads, dirs, palm_local = nominal
    rot, pos = _fit(pads, dirs, targets, normals, weight)
    axis = targets[:, 1:].mean(1) - targets[:, 0]
    axis /= np.linalg.norm(axis, axis=1, keepdims=True) + 1e-12
    swing = axis_angle_matrices(axis, angle)
    c = targets.mean(1)
    rot = swing @ rot
    pos = c + np.einsum("bij,bj->bi", swing, pos - c)
    q = np.tile(posture, (len(targets), 1))
    q[:, WRIST_POS] = pos
    q[:, WRIST_ROT] = np.stack([wrist_angles(r) for r in rot])
    palm = pos + np.einsum("bij,j->bi", rot, palm_local)
    facing = np.einsum("bij,j->bi", rot, PALM_NORMAL_WRIST)
    to_obj = centre - palm
    to_obj /= np.linalg.norm(to_obj, axis=1, keepdims=True) + 1e-12
    score = np.einsum("bi,bi->b", facing, to_obj) - 10.0 * (palm[:, 2] < 0.03)
    return q, score - 0.2 * abs(angle)


def wrist_seeds(kin: HandKinematics, targets: np.ndarray, normals: np.ndarray, centre: np.ndarray,
                count: int, *, swing_deg: tuple[float, ...] = (0.0, -25.0, 25.0),
                curl: tuple[float, ...] = (1.0, 0.7, 1.25), direction_weight: float = 0.3) -> np.ndarray:
    """IK initial guesses (B, count, 22) for pad targets (B, 3, 3) (thumb, index, middle; m).

    Args:
        kin: the hand kinematics (for the nominal pad positions and directions).
        targets: pad targets, world frame (m).
        normals: (B, 3, 3) outward unit normals at the contacts, world frame.
        centre: (3,) object centre (m), world frame; the palm should face it.
        count: seeds per assignment, best first.
        swing_deg: rotations (deg) of each fitted hand about the thumb-to-fingers axis.
        curl: scales of the mid-range finger flexion of the nominal postures.
        direction_weight: lever (m) of the pad-normal correspondences in the weighted fit.
    """
    qs, scores = [], []
    for posture in nominal_postures(kin, curl):
        nominal = nominal_pads(kin, posture)
        for angle in np.deg2rad(swing_deg):
            q, s = _seed_batch(nominal, posture, targets, normals, float(angle),
                               np.asarray(centre, float), direction_weight)
            qs.append(q)
            scores.append(s)
    q_all, s_all = np.stack(qs, 1), np.stack(scores, 1)  # (B, K*J, 22), (B, K*J)
    order = np.argsort(-s_all, axis=1, kind="stable")[:, :count]
    lo, hi = kin.lower.numpy(), kin.upper.numpy()
    return np.clip(np.take_along_axis(q_all, order[..., None], 1), lo, hi)


__all__ = ["nominal_postures", "nominal_pads", "wrist_seeds"]
