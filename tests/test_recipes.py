"""The recipes of docs/architecture.md, "Extending dexgrasp", run as a user would follow them:
a planner of one's own (registered, then used by name by ``make_planner`` and ``dexgrasp-bench``)
and a robot of one's own (five hooks of ``Robot``, then driven by ``run_pipeline``). The protocol
recipe runs in tests/test_protocol_registry.py."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dexgrasp_agents.deploy import run_pipeline
from dexgrasp_agents.planners import HardcodedPlanner, make_planner, registered_planner
from dexgrasp_agents.robot import Robot, RobotConfig
from dexgrasp_agents.robot.factory import sim_robot
from dexgrasp_env.errors import UnknownNameError


class HigherPlanner:
    """Recipe "a planner": any object with ``name`` and ``plan(observation, rng) -> GraspPlan``;
    here the hardcoded tripod, its wrist lifted by ``offset`` m (so that it is not the baseline)."""

    name = "higher"

    def __init__(self, offset: float = 0.0) -> None:
        self.inner, self.offset = HardcodedPlanner(), float(offset)

    def plan(self, observation, rng):
        from dataclasses import replace

        plan = self.inner.plan(observation, rng)
        q = plan.q.copy()
        q[2] += self.offset
        return replace(plan, q=q, planner=self.name)


def test_recipe_a_planner_is_registered_then_used_by_name(tmp_path):
    from dexgrasp_agents.benchmark.cli import main

    with registered_planner("higher", HigherPlanner):
        assert isinstance(make_planner("higher", offset=0.001), HigherPlanner)
        code = main(["--planners", "higher", "--objects", "sugar_box", "--trials", "1",
                     "--point-cloud", "surface", "--no-render", "--no-progress",
                     "--out", str(tmp_path / "run")])
        assert code == 0
    trial = json.loads((tmp_path / "run" / "results.json").read_text())["trials"][0]
    assert trial["planner"] == "higher" and trial["success"]  # the tripod lifts the sugar box
    with pytest.raises(UnknownNameError, match="planner 'higher'"):
        make_planner("higher")  # gone after the block


class ReplayRobot(Robot):
    """Recipe "a robot": the five hooks of ``Robot`` (connect, disconnect, state, cloud, send);
    here a perfect servo around a fixed observation, keeping every command it is sent."""

    name = "replay"

    def __init__(self, observation: dict, **kwargs) -> None:
        super().__init__(**kwargs)
        self._cloud = observation["point_cloud"]
        self._state = {k: np.asarray(v, float) for k, v in observation.items() if k != "point_cloud"}
        self._connected = False
        self.sent: list[dict] = []

    @property
    def is_connected(self) -> bool:
        return self._connected

    def _connect(self) -> None:
        self._connected = True

    def _disconnect(self) -> None:
        self._connected = False

    def _read_state(self) -> dict:
        return {k: v.copy() for k, v in self._state.items()}

    def _read_cloud(self) -> np.ndarray:
        return self._cloud

    def _send(self, action: dict) -> None:
        self.sent.append(action)
        self._state.update({k: np.asarray(v, float) for k, v in action.items() if k in self._state})


def test_recipe_a_robot_is_driven_by_the_pipeline_only_after_the_gate(tmp_path):
    source = sim_robot("sugar_box", RobotConfig(), seed=0)
    with source:
        observation = source.get_observation()
    source.env.close()
    robot = ReplayRobot(observation)
    result = run_pipeline(robot, HardcodedPlanner(), RobotConfig(), tmp_path / "ok")
    assert result.executed and len(robot.sent) == result.ticks_sent > 100
    missed = ReplayRobot(observation)  # a plan 20 cm off the object fails the gate: nothing sent
    result = run_pipeline(missed, HigherPlanner(offset=0.2), RobotConfig(), tmp_path / "missed")
    assert not result.executed and missed.sent == []
