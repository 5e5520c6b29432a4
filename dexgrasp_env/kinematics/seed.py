"""The default IK initial guess: a mid-range hand whose wrist is fitted to the targets.

Fingers start at the middle of their joint ranges (the idle fingers, the Allegro's and the LEAP's
ring, at their clear pose :attr:`~dexgrasp_env.hand.HandSpec.idle_fingers`). The wrist
pose is the rigid motion that best maps those fingers' pad positions onto the targets (Kabsch, least
squares) when there are at least three targets; with one or two targets the palm stays top-down
(yaw = pitch = roll = 0) and only the wrist position is fitted (pad centroid onto target centroid).
Wrist angles come from :func:`dexgrasp_env.hand.pose.wrist_angles` and are clamped into the limits.
"""

from __future__ import annotations

import numpy as np
import torch

from dexgrasp_env.hand import WRIST_POS, WRIST_ROT
from dexgrasp_env.hand.pose import wrist_angles
from dexgrasp_env.rotations import kabsch
from dexgrasp_env.kinematics.protocol import KinematicModel


def mid_range_q(kin: KinematicModel) -> torch.Tensor:
    """(nq,) fingers at mid-range, idle fingers at their clear pose, wrist at the origin with
    zero angles."""
    q = 0.5 * (kin.lower + kin.upper)
    q[:6] = 0.0
    for finger, pose in kin.hand.idle.items():
        q[kin.hand.finger_slices[finger]] = torch.as_tensor(pose, dtype=q.dtype, device=q.device)
    return q


def default_q0(kin: KinematicModel, targets: torch.Tensor, fingers: list[int]) -> torch.Tensor:
    """Initial guesses (B, nq) for pads ``fingers`` (indices into the hand's fingers) at
    ``targets`` (B, k, 3) m."""
    q = mid_range_q(kin)
    local = kin.fingertips(q)[0, fingers]  # (k, 3) pads with the wrist at the origin, zero angles
    batch = targets.shape[0]
    if len(fingers) >= 3:
        rot = torch.as_tensor(kabsch(local.detach().cpu().numpy(), targets.detach().cpu().numpy()),
                              dtype=q.dtype, device=q.device)
        angles = np.stack([wrist_angles(r) for r in rot.detach().cpu().numpy()])
        angles_t = torch.as_tensor(angles, dtype=q.dtype, device=q.device)
    else:
        rot = torch.eye(3, dtype=q.dtype, device=q.device).expand(batch, 3, 3)
        angles_t = q.new_zeros(batch, 3)
    out = q.expand(batch, -1).clone()
    out[:, WRIST_ROT] = angles_t
    out[:, WRIST_POS] = targets.mean(1) - (rot @ local.mean(0)[:, None])[..., 0]
    return kin.clamp(out)


__all__ = ["default_q0", "mid_range_q"]
