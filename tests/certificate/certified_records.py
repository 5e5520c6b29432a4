"""The small certified dataset the certificate's tests share (made once per session by the
``certified`` fixture of ``conftest.py``), and its records as plans."""

from __future__ import annotations

import numpy as np

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_env import GraspPlan

CONFIG = GenerateConfig(rest_poses=1, points=64, max_grasps_per_pose=6, seed=0)
"""Gelatin box, one rest pose, 64 points, at most 6 certified records."""


def certified_plan(rows: dict, k: int) -> GraspPlan:
    """Record ``k`` of a shard's columns as a plan (its forces and pre-grasp)."""
    arr = lambda key, shape: np.asarray(rows[key][k], float).reshape(shape)  # noqa: E731
    return GraspPlan(q=arr("q", (22,)), contacts=arr("contacts", (3, 3)), normals=arr("normals", (3, 3)),
                     forces=arr("forces", (3, 3)), pregrasp=arr("pregrasp_q", (22,)))
