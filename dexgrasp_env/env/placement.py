"""Where an episode puts the object: a base orientation, a seeded yaw and a small table offset."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.rotations import yaw_quat

if TYPE_CHECKING:
    from dexgrasp_env.objects import ObjectAsset

DEFAULT_YAW_RANGE = np.deg2rad(30.0)
"""Half-width (rad) of the uniform yaw about world z applied to the base orientation."""
DEFAULT_XY_RANGE = 0.02
"""Half-width (m) of the uniform x and y offset of the object on the table."""


@dataclass(frozen=True)
class Placement:
    """An initial object pose: ``position`` (3,) m of the object frame (its COM), ``quat`` (4,) wxyz.

    ``yaw`` (rad) and ``offset`` (2,) m are the random parts; ``rest_pose`` the index of the
    dropped rest pose used as base orientation, or ``None`` for the catalog evaluation pose.
    """

    position: np.ndarray
    quat: np.ndarray
    yaw: float
    offset: np.ndarray
    rest_pose: int | None


def base_orientation(
    asset: ObjectAsset, rest_quats: list[np.ndarray], rest_pose: int | None
) -> np.ndarray:
    """The un-yawed orientation: the catalog eval pose, or rest pose ``rest_pose`` of ``rest_quats``."""
    if rest_pose is None:
        return np.asarray(asset.eval_quat, dtype=np.float64)
    if isinstance(rest_pose, (bool, np.bool_)) or not isinstance(rest_pose, (int, np.integer)):
        raise InvalidArgumentError(
            f"rest_pose must be an integer index or None, got {rest_pose!r} "
            f"({type(rest_pose).__name__}); {asset.name!r} has {len(rest_quats)} rest poses, "
            f"valid choices: 0..{len(rest_quats) - 1} or None (catalog pose)"
        )
    if not 0 <= int(rest_pose) < len(rest_quats):
        raise InvalidArgumentError(
            f"rest_pose {rest_pose!r} out of range; {asset.name!r} has {len(rest_quats)} rest "
            f"poses, valid choices: 0..{len(rest_quats) - 1} or None (catalog pose)"
        )
    return np.asarray(rest_quats[int(rest_pose)], dtype=np.float64)


def sample_placement(
    asset: ObjectAsset,
    base_quat: np.ndarray,
    rng: np.random.Generator,
    yaw_range: float,
    xy_range: float,
    rest_pose: int | None,
) -> Placement:
    """Yaw ``base_quat`` by U(-yaw_range, yaw_range), offset by U(-xy_range, xy_range)^2, rest on z=0."""
    yaw = float(rng.uniform(-yaw_range, yaw_range))
    offset = rng.uniform(-xy_range, xy_range, size=2)
    quat = np.empty(4)
    mujoco.mju_mulQuat(quat, yaw_quat(yaw), base_quat)
    quat /= np.linalg.norm(quat)
    position = np.asarray(asset.rest_position(quat, xy=tuple(offset)), dtype=np.float64)
    return Placement(position, quat, yaw, offset, rest_pose)


__all__ = [
    "DEFAULT_XY_RANGE",
    "DEFAULT_YAW_RANGE",
    "Placement",
    "base_orientation",
    "sample_placement",
]
