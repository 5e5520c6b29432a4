"""The options of ``DexGraspEnv.reset``: which object, and where it is placed.

``rest_pose`` k places rest pose k of :func:`dexgrasp_env.objects.rest_poses` (the list the
dataset uses too), yawed and offset like the default placement; ``object_pose`` (7,) places the
object exactly there (position m of its centre of mass, quaternion w, x, y, z, world frame), no
yaw or offset; neither = the catalog evaluation pose, yawed and offset.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from dexgrasp_env.env.placement import Placement, base_orientation, sample_placement
from dexgrasp_env.errors import InvalidArgumentError, unknown_name

if TYPE_CHECKING:
    from dexgrasp_env.objects import ObjectAsset

RESET_OPTIONS = ("object_name", "object_pose", "rest_pose")


def check_options(options: Mapping[str, Any] | None) -> dict[str, Any]:
    """A copy of ``options``; raises UnknownNameError on an unknown key and
    InvalidArgumentError when both ``rest_pose`` and ``object_pose`` are given."""
    options = dict(options or {})
    unknown = sorted(set(options) - set(RESET_OPTIONS))
    if unknown:
        raise unknown_name("reset option", unknown[0], RESET_OPTIONS)
    if options.get("rest_pose") is not None and options.get("object_pose") is not None:
        raise InvalidArgumentError("reset options 'rest_pose' and 'object_pose' exclude each "
                                   "other; give one of them")
    return options


def explicit_pose(value: object) -> Placement:
    """The placement of ``options["object_pose"]``: (7,) position (m) + quaternion (w, x, y, z),
    finite, the quaternion non-zero (normalised here).

    Raises:
        InvalidArgumentError: naming the bad shape or value.
    """
    pose = np.array(value, dtype=np.float64)
    if pose.shape != (7,):
        raise InvalidArgumentError(f"reset option object_pose must have shape (7,) (x, y, z in "
                                   f"m, then qw, qx, qy, qz), got shape {pose.shape}")
    if not np.all(np.isfinite(pose)):
        raise InvalidArgumentError(f"reset option object_pose must be finite, got "
                                   f"{pose.tolist()}")
    norm = float(np.linalg.norm(pose[3:]))
    if norm < 1e-9:
        raise InvalidArgumentError(f"reset option object_pose has a zero quaternion: "
                                   f"{pose.tolist()}")
    return Placement(pose[:3].copy(), pose[3:] / norm, 0.0, np.zeros(2), None)


def rest_quats(asset: ObjectAsset, cache: dict[str, list[np.ndarray]]) -> list[np.ndarray]:
    """Orientations (4,) of ``rest_poses(asset)``, cached in ``cache`` by object name."""
    from dexgrasp_env.objects import rest_poses

    if asset.name not in cache:
        cache[asset.name] = [np.asarray(p.quat, float) for p in rest_poses(asset)]
    return cache[asset.name]


def placement_for(asset: ObjectAsset, options: Mapping[str, Any],
                  cache: dict[str, list[np.ndarray]], rng: np.random.Generator,
                  yaw_range: float, xy_range: float) -> Placement:
    """The episode's initial object pose from checked ``options`` (module docstring)."""
    if options.get("object_pose") is not None:
        return explicit_pose(options["object_pose"])
    rest_pose = options.get("rest_pose")
    quats = rest_quats(asset, cache) if rest_pose is not None else []
    base = base_orientation(asset, quats, rest_pose)
    return sample_placement(asset, base, rng, yaw_range, xy_range, rest_pose)


__all__ = ["RESET_OPTIONS", "check_options", "explicit_pose", "placement_for", "rest_quats"]
