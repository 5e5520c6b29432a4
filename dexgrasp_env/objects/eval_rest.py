"""The one source of an object's rest poses, shared by the env and the dataset.

:func:`rest_poses` drops the object ``n_drops`` times with a seed derived from its name alone
(:func:`rest_pose_seed`, ``zlib.crc32`` of the UTF-8 name: stable across processes and
machines, unlike Python's ``hash``), so the env's ``reset(options={"rest_pose": k})`` and the
dataset's pose ``k`` are the same pose. The catalog evaluation pose (``asset.eval_quat``) is
always one of them: when no drop ends in it (the mustard bottle never ends upright), it is
checked to be stable in simulation and appended with frequency 0 (yaw canonicalised like the
others). :func:`eval_rest_index` says which index it is.

Stable means that it settles in that pose alone *and* returns to it when released tilted by
:data:`TILT` about each horizontal axis. Settling alone is not enough: a capsule standing on its
round end is an equilibrium, unstable (its centre of mass lies above the end's centre of
curvature), and by symmetry it can stand still in the drop model through the whole settle, then
topple a second after the env placed it (``dev_capsule_01`` did, before the tilt test).
"""

from __future__ import annotations

import os
import zlib

import numpy as np

from dexgrasp_env.errors import SimulationError
from dexgrasp_env.objects.asset import ObjectAsset
from dexgrasp_env.objects.dropsim import simulate_drops
from dexgrasp_env.objects.rest import (
    DROP_HEIGHT,
    MAX_TIME,
    RestPose,
    _surface_samples,
    find_rest_poses,
)
from dexgrasp_env.objects.rest_cluster import ANGLE_TOL, SHAPE_TOL, describe_pose, down_direction, same_pose
from dexgrasp_env.rotations import canonical_yaw, mat_to_quat, quat_about_axis, quat_to_mat

DEFAULT_DROPS = 24
"""Drops per object (the env's and the dataset's default)."""
TILT = np.deg2rad(3.0)
"""rad: the tilt about +-x and +-y from which a stable evaluation pose must settle back (within
``ANGLE_TOL``). Small beside the tipping angle of any object the hand can grasp standing (a
standing can 4 cm wide with its centre 8.5 cm up tips at 13 degrees)."""


def rest_pose_seed(name: str) -> int:
    """The drop seed of an object: ``zlib.crc32(name.encode("utf-8"))`` (an int < 2**32)."""
    return zlib.crc32(name.encode("utf-8"))


def rest_poses(asset: ObjectAsset, n_drops: int = DEFAULT_DROPS,
               cache_dir: str | os.PathLike[str] | None = None) -> list[RestPose]:
    """The rest poses of ``asset`` (world frame, table top z = 0), most frequent first, the
    evaluation pose appended (frequency 0) if no drop found it; see the module docstring.

    Raises:
        InvalidArgumentError: ``n_drops`` is not an integer >= 1.
        SimulationError: the evaluation pose was not found by the drops and topples when
            settled alone (the catalog entry is wrong).
    """
    poses = find_rest_poses(asset, n_drops=n_drops, seed=rest_pose_seed(asset.name),
                            cache_dir=cache_dir)
    if _match(asset, poses) is None:
        poses.append(_settled_eval_pose(asset))
    return poses


def eval_rest_index(asset: ObjectAsset, n_drops: int = DEFAULT_DROPS,
                    cache_dir: str | os.PathLike[str] | None = None) -> int:
    """Index of the catalog evaluation pose in ``rest_poses(asset, n_drops)``."""
    index = _match(asset, rest_poses(asset, n_drops, cache_dir))
    assert index is not None  # rest_poses appends it when the drops miss it
    return index


def _match(asset: ObjectAsset, poses: list[RestPose]) -> int | None:
    """Index of the first pose that is the evaluation pose (same test as the drop clustering:
    the same down direction within ANGLE_TOL, or the same look up to a turn about z)."""
    samples = _surface_samples(asset, rest_pose_seed(asset.name))
    target = describe_pose(samples, np.asarray(asset.eval_quat, float))
    tol = SHAPE_TOL * float(np.linalg.norm(asset.extents))
    for i, pose in enumerate(poses):
        if same_pose(describe_pose(samples, pose.quat), target, tol):
            return i
    return None


def _settled_eval_pose(asset: ObjectAsset) -> RestPose:
    """The evaluation pose after settling it alone on the table (frequency 0). It must keep its
    down direction within ANGLE_TOL, and so must each of four copies released from it tilted by
    :data:`TILT` about +-x and +-y (module docstring)."""
    quat0 = np.asarray(asset.eval_quat, float)
    tilts = [mat_to_quat(quat_to_mat(quat_about_axis(np.asarray(axis, float), TILT)) @ quat_to_mat(quat0))
             for axis in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0))]
    final, settled = simulate_drops(asset, np.array([quat0, *tilts]), DROP_HEIGHT, MAX_TIME)
    down0 = down_direction(quat0)
    angles = [float(np.arccos(np.clip(down0 @ down_direction(q), -1.0, 1.0))) for q in final]
    if not settled.all() or max(angles) > ANGLE_TOL:
        raise SimulationError(
            f"the evaluation pose of {asset.name!r} is not stable: settled alone it tilted "
            f"{np.degrees(angles[0]):.1f} deg, released {np.degrees(TILT):.0f} deg off it up to "
            f"{np.degrees(max(angles[1:])):.1f} deg (within {np.degrees(ANGLE_TOL):.0f} deg "
            f"expected; settled={settled.tolist()})")
    quat = mat_to_quat(canonical_yaw(quat_to_mat(final[0])))
    return RestPose(quat=quat, position=asset.rest_position(quat), frequency=0.0)


__all__ = ["DEFAULT_DROPS", "TILT", "eval_rest_index", "rest_pose_seed", "rest_poses"]
