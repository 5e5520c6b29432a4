"""Shared pieces of the robot pipeline tests: a recording robot over one simulated observation
of the sugar box (built once), and planners that wrap the hardcoded baseline."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pytest

from dexgrasp_agents.planners import HardcodedPlanner
from dexgrasp_agents.robot.config import RobotConfig
from dexgrasp_agents.robot.factory import sim_robot


@dataclass(frozen=True)
class OffsetPlanner:
    """The hardcoded plan with its wrist moved by ``offset`` (m, world)."""

    offset: tuple[float, float, float] = (0.2, 0.0, 0.0)
    name: str = "hardcoded_offset"

    def plan(self, observation, rng):
        plan = HardcodedPlanner().plan(observation, rng)
        q = plan.q.copy()
        q[:3] += np.asarray(self.offset)
        return replace(plan, q=q)


@pytest.fixture(scope="session")
def sugar_box_observation() -> dict:
    """One observation (raw fused cloud with table points, hand state) of the simulated sugar
    box scene, seed 0, no noise."""
    robot = sim_robot("sugar_box", RobotConfig(), seed=0)
    with robot:
        obs = robot.get_observation()
    robot.env.close()
    return obs


def decisions(path) -> list[dict]:
    from dexgrasp_agents.deploy.decisions import read_decisions

    return read_decisions(path / "decisions.jsonl")
