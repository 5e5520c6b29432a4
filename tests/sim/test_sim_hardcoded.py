"""The hardcoded top-down tripod baseline, planned from a surface-sampled point cloud."""

from __future__ import annotations

import numpy as np
import pytest

from sim_support import place, surface_cloud
from dexgrasp_agents import GraspPlanner, HardcodedPlanner
from dexgrasp_agents.planners.hardcoded import short_axis_yaw
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.execution import execute_plan


def test_hardcoded_lifts_the_sugar_box_in_2_of_3_seeds(make_physics):
    asset, phys = make_physics("sugar_box")
    planner = HardcodedPlanner()
    assert isinstance(planner, GraspPlanner)
    wins = 0
    for seed in range(3):
        rng = np.random.default_rng(seed)
        pos, quat = place(phys, asset, yaw=rng.uniform(-np.pi / 6, np.pi / 6),
                          xy=rng.uniform(-0.02, 0.02, 2))
        cloud = surface_cloud(asset, pos, quat, 1024, seed)
        plan = planner.plan({"point_cloud": cloud}, rng)
        wins += execute_plan(phys, plan.q, plan.forces)["is_success"]
    assert wins >= 2


@pytest.mark.parametrize("angle", [-1.2, -0.3, 0.0, 0.4, 1.5])
def test_short_axis_yaw_recovers_a_rectangles_short_side(angle):
    rng = np.random.default_rng(1)
    pts = rng.uniform(-1, 1, (500, 2)) * [0.02, 0.05]  # short axis along x before rotation
    c, s = np.cos(angle), np.sin(angle)
    yaw = short_axis_yaw(pts @ np.array([[c, s], [-s, c]]))
    assert abs(np.sin(yaw - angle)) < 0.05


def test_hardcoded_rejects_bad_clouds():
    with pytest.raises(InvalidArgumentError, match="point_cloud"):
        HardcodedPlanner().plan({"depth": np.zeros((4, 4))}, np.random.default_rng(0))
    with pytest.raises(InvalidArgumentError, match=r"\(N >= 3, 3\)"):
        HardcodedPlanner().plan({"point_cloud": np.zeros((5, 2))}, np.random.default_rng(0))


def test_hardcoded_on_the_seen_set(make_physics):
    """The paper's hardware figure was 8/9; the simulated baseline must stay at least there."""
    planner, wins = HardcodedPlanner(), 0
    for name in ("sugar_box", "tomato_soup_can", "mustard_bottle"):
        asset, phys = make_physics(name)
        for seed in range(3):
            rng = np.random.default_rng(100 + seed)
            pos, quat = place(phys, asset, yaw=rng.uniform(-np.pi / 6, np.pi / 6),
                              xy=rng.uniform(-0.02, 0.02, 2))
            plan = planner.plan({"point_cloud": surface_cloud(asset, pos, quat, 1024, seed)}, rng)
            wins += execute_plan(phys, plan.q, plan.forces)["is_success"]
    assert wins >= 8
