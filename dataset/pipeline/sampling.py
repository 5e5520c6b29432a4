"""Stage 1 of a pose task: the stored point cloud of an object at a rest pose.

The Poisson-disk sample is drawn once per (seed, object) in the object frame, so every rest pose
of an object uses the same surface points (and the same object-fixed friction tangents, which
makes wrench feasibility independent of the pose, docs/dataset.md); the points touching
the table at that pose are then removed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dexgrasp_dataset.pipeline.poisson import poisson_disk_sample
from dexgrasp_dataset.seeding import stream_rng
from dexgrasp_dataset.pipeline.table import off_table_mask
from dexgrasp_env.grasp import friction_tangents
from dexgrasp_env.rotations import quat_to_mat
from dexgrasp_env.objects import ObjectAsset


@dataclass(frozen=True)
class PoseCloud:
    """The stored point cloud of one rest pose (world frame, m).

    Attributes:
        points: (n, 3) positions; normals: (n, 3) outward unit normals;
        tangents: (n, 2, 3) friction tangents (object-fixed, rotated into the world);
        rotation: (3, 3) world <- object; position: (3,) object origin (m);
        spacing: Poisson-disk minimum spacing (m); sampled: points before table removal.
    """

    points: np.ndarray
    normals: np.ndarray
    tangents: np.ndarray
    rotation: np.ndarray
    position: np.ndarray
    spacing: float
    sampled: int


def pose_cloud(asset: ObjectAsset, quat: np.ndarray, position: np.ndarray, n_points: int,
               table_tol: float, seed: int) -> PoseCloud:
    """Sample ``n_points`` on ``asset.sdf_mesh``, place them at the pose, drop table points."""
    sample = poisson_disk_sample(asset.sdf_mesh, n_points, stream_rng(seed, asset.name, "points"))
    tangents = friction_tangents(sample.normals)  # (n, 2, 3) object frame
    rot = quat_to_mat(quat)
    pts = sample.points @ rot.T + np.asarray(position, float)
    keep = off_table_mask(pts, table_tol)
    return PoseCloud(points=pts[keep], normals=(sample.normals @ rot.T)[keep],
                     tangents=(tangents @ rot.T)[keep], rotation=rot,
                     position=np.asarray(position, float), spacing=sample.radius, sampled=n_points)


__all__ = ["PoseCloud", "pose_cloud"]
