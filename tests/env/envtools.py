"""Helpers shared by the env tests (imported by file name; tests/ has no packages)."""

from __future__ import annotations

from dexgrasp_env.env import DexGraspEnv
from dexgrasp_env.execution import ExecutionConfig

FAST = ExecutionConfig(
    approach_time=0.1,
    close_time=0.1,
    squeeze_time=0.05,
    settle_time=0.05,
    lift_time=0.2,
    hold_time=0.05,
    push_time=0.1,
)
"""A short execution (about 0.6 s of sim time) for API checks that do not judge grasp quality."""


def fast_env(name: str = "sugar_box", **kwargs) -> DexGraspEnv:
    """A quick env: surface point cloud of 256 points, short settle and execution."""
    options = {
        "point_cloud_mode": "surface",
        "n_points": 256,
        "settle_time": 0.1,
        "execution_config": FAST,
    }
    options.update(kwargs)
    return DexGraspEnv(object_name=name, **options)
