"""What the env observes after ``reset`` and ``step``, and the info ``reset`` returns."""

from __future__ import annotations

from typing import Any

import numpy as np

from dexgrasp_env.env.placement import Placement
from dexgrasp_env.env.spaces import clip_points
from dexgrasp_env.errors import SimulationError
from dexgrasp_env.objects import ObjectAsset
from dexgrasp_env.sim.perception import DepthCameraRig, add_noise, surface_points
from dexgrasp_env.sim.physics import Physics


def observe(physics: Physics, asset: ObjectAsset, rig: DepthCameraRig | None, limits: np.ndarray,
            n_points: int, noise: float, rng: np.random.Generator,
            terminal: bool = False) -> dict[str, np.ndarray]:
    """The observation dict: ``point_cloud`` (n_points, 3) world frame (m), from the depth
    cameras when ``rig`` is given, else sampled on the object's mesh, plus Gaussian ``noise``
    (std, m); ``hand_q`` (22,) clipped into ``limits`` (22, 2). Both float32.

    ``terminal`` (the observation ``step`` returns after the episode): when no camera sees the
    object any more (the hand threw it off the table), the cloud is sampled on its mesh instead
    of raising SimulationError."""
    points = None
    if rig is not None:
        try:
            points = rig.point_cloud(physics.data, n_points, rng, noise)
        except SimulationError:
            if not terminal:
                raise
    if points is None:
        pos, quat = physics.object_pose()
        points = add_noise(surface_points(asset.mesh, pos, quat, n_points, rng), rng, noise)
    hand_q = np.clip(physics.hand_q(), limits[:, 0], limits[:, 1]).astype(np.float32)
    return {"point_cloud": clip_points(points), "hand_q": hand_q}


def reset_info(object_name: str, placement: Placement, physics: Physics) -> dict[str, Any]:
    """``reset``'s info: object name, rest pose index, yaw (rad), offset (2,) m and the settled
    object pose (7,) (position m, quaternion w, x, y, z)."""
    return {
        "object": object_name,
        "rest_pose": placement.rest_pose,
        "yaw": placement.yaw,
        "offset": placement.offset.copy(),
        "object_pose": np.concatenate(physics.object_pose()),
    }


__all__ = ["observe", "reset_info"]
