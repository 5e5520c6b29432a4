"""The pipeline with the recording fake: nothing reaches the robot unless the simulated lift
succeeded; robot faults mid-trajectory raise named errors and leave the log complete."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import OffsetPlanner, decisions

from dexgrasp_agents.planners import HardcodedPlanner
from dexgrasp_agents.robot.config import RobotConfig
from dexgrasp_agents.deploy.pipeline import (
    EXIT_EXECUTED,
    EXIT_NOT_VALIDATED,
    EXIT_ROBOT_ERROR,
    run_pipeline,
)
from dexgrasp_agents.robot.recording import RecordingRobot


def _recording(obs: dict, **faults) -> RecordingRobot:
    state = {k: v for k, v in obs.items() if k != "point_cloud"}
    return RecordingRobot(obs["point_cloud"], state, **faults)


def test_a_plan_that_fails_in_simulation_sends_nothing(sugar_box_observation, tmp_path):
    robot = _recording(sugar_box_observation)
    result = run_pipeline(robot, OffsetPlanner((0.2, 0.0, 0.0)), RobotConfig(), tmp_path)
    assert result.exit_code == EXIT_NOT_VALIDATED and not result.executed
    assert robot.commands == []
    events = decisions(tmp_path)
    names = [e["event"] for e in events]
    assert "command" not in names and names[-1] == "abort"
    gate = [e for e in events if e["event"] == "sim_validation"]
    assert len(gate) == 1 and gate[0]["passed"] is False
    assert gate[0]["executor"]["is_success"] is False and gate[0]["stream"]["is_success"] is False


def test_a_plan_that_lifts_in_simulation_is_sent_tick_by_tick(sugar_box_observation, tmp_path):
    robot = _recording(sugar_box_observation)
    result = run_pipeline(robot, HardcodedPlanner(), RobotConfig(), tmp_path)
    assert result.exit_code == EXIT_EXECUTED and result.executed
    events = decisions(tmp_path)
    commands = [e for e in events if e["event"] == "command"]
    assert len(commands) == len(robot.commands) == result.ticks_sent > 100
    np.testing.assert_allclose(commands[-1]["hand_joints"], robot.commands[-1]["hand_joints"])
    phases = list(dict.fromkeys(c["phase"] for c in commands))
    assert phases == ["transfer", "approach", "close", "squeeze", "settle", "lift", "hold"]
    gate = next(e for e in events if e["event"] == "sim_validation")
    assert gate["passed"] and gate["stream"]["lift_height"] > 0.15
    # the lift phase raises the wrist in the base frame to the lift height
    assert commands[-1]["wrist_position"][2] == pytest.approx(0.43, abs=1e-6)


@pytest.mark.parametrize(("fault", "error"), [({"disconnect_at": 40}, "RobotNotConnectedError"),
                                              ({"timeout_at": 40}, "RobotTimeoutError")])
def test_a_fault_mid_trajectory_aborts_with_its_name_and_a_complete_log(
        sugar_box_observation, tmp_path, fault, error):
    robot = _recording(sugar_box_observation, **fault)
    result = run_pipeline(robot, HardcodedPlanner(), RobotConfig(), tmp_path)
    assert result.exit_code == EXIT_ROBOT_ERROR and not result.executed
    assert error in result.message
    lines = (tmp_path / "decisions.jsonl").read_text().splitlines()
    events = [json.loads(line) for line in lines]  # every line is one complete JSON object
    commands = [e for e in events if e["event"] == "command"]
    assert len(commands) == len(robot.commands) == 40
    assert [c["tick"] for c in commands] == list(range(40))
    assert events[-1]["event"] == "abort" and events[-1]["error"] == error
    assert "executed" not in [e["event"] for e in events]


def test_a_stuck_joint_is_caught_in_free_motion(sugar_box_observation, tmp_path):
    robot = _recording(sugar_box_observation, stuck_joint=("ffj1", 0.8))
    result = run_pipeline(robot, HardcodedPlanner(), RobotConfig(), tmp_path)
    assert result.exit_code == EXIT_ROBOT_ERROR
    events = decisions(tmp_path)
    abort = events[-1]
    assert abort["error"] == "TrackingError" and "ffj1" in abort["reason"]
    # the hand reads ffj1 = 0.8 from the start; the transfer opens it towards 0, and the stream
    # stops once the command is more than the tolerance away for 3 ticks, still in transfer
    commands = [e for e in events if e["event"] == "command"]
    assert commands[-1]["phase"] == "transfer" and len(robot.commands) == len(commands)
    lag = [abs(c["hand_joints"][1] - 0.8) > RobotConfig().tracking_tolerance for c in commands]
    assert lag[-3:] == [True] * 3 and not any(lag[:-3])


def test_dry_run_validates_and_transmits_nothing(sugar_box_observation, tmp_path):
    robot = _recording(sugar_box_observation, dry_run=True)
    result = run_pipeline(robot, HardcodedPlanner(), RobotConfig(), tmp_path)
    assert result.exit_code == EXIT_EXECUTED and not result.executed
    events = decisions(tmp_path)
    assert robot.commands == [] and events[-1]["event"] == "dry_run_complete"
    assert all(e["dry_run"] for e in events if e["event"] == "command")


class SequencePlanner:
    """Plans the hardcoded grasp with the wrist moved by each offset (m) in turn."""

    name = "sequence"

    def __init__(self, offsets):
        self.offsets = list(offsets)

    def plan(self, observation, rng):
        return OffsetPlanner(tuple(self.offsets.pop(0))).plan(observation, rng)


def test_the_next_plan_is_tried_after_a_rejection(sugar_box_observation, tmp_path):
    robot = _recording(sugar_box_observation)
    planner = SequencePlanner([(0.2, 0.0, 0.0), (0.0, 0.0, 0.0)])
    result = run_pipeline(robot, planner, RobotConfig(), tmp_path)
    assert result.exit_code == EXIT_EXECUTED and result.plans_tried == 2
    gates = [e["passed"] for e in decisions(tmp_path) if e["event"] == "sim_validation"]
    assert gates == [False, True] and len(robot.commands) == result.ticks_sent


def test_the_search_stops_at_the_plan_limit(sugar_box_observation, tmp_path):
    robot = _recording(sugar_box_observation)
    planner = SequencePlanner([(0.2, 0.0, 0.0), (-0.2, 0.0, 0.0), (0.0, 0.2, 0.0), (0, 0, 0)])
    config = RobotConfig(max_plans=3)
    result = run_pipeline(robot, planner, config, tmp_path)
    assert result.exit_code == EXIT_NOT_VALIDATED and robot.commands == []
    events = decisions(tmp_path)
    assert sum(e["event"] == "sim_validation" for e in events) == 3
    assert "limit of 3 plans" in events[-1]["reason"]


class _ModelSpy(HardcodedPlanner):
    """The hardcoded planner, remembering the model each observation handed it."""

    def __init__(self) -> None:
        super().__init__()
        self.digests: list[str] = []

    def plan(self, observation, rng):
        self.digests.append(observation["object_model"].digest)
        return super().plan(observation, rng)


def test_the_planner_and_the_gate_use_the_one_model_the_pipeline_perceived(sugar_box_observation,
                                                                          tmp_path):
    planner = _ModelSpy()
    result = run_pipeline(_recording(sugar_box_observation), planner, RobotConfig(), tmp_path)
    assert result.executed
    events = {e["event"]: e for e in decisions(tmp_path)}
    digest = events["object_model"]["model_digest"]
    assert planner.digests == [digest]
    assert events["plan"]["model_digest"] == events["sim_validation"]["model_digest"] == digest
