"""One schedule for simulation and robot: the executor runs the hand-target schedule it reports,
the robot trajectory is that schedule (after a transfer), and the stream the simulation gate
validates is exactly the stream the robot receives."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_agents.planners import HardcodedPlanner
from dexgrasp_agents.robot.action import ACTION_FEATURES
from dexgrasp_agents.robot.config import RobotConfig
from dexgrasp_agents.deploy.pipeline import run_pipeline
from dexgrasp_agents.robot.recording import RecordingRobot
from dexgrasp_agents.robot.sim import SimRobot
from dexgrasp_agents.deploy.trajectory import robot_trajectory
from dexgrasp_env.env import DexGraspEnv
from dexgrasp_env.execution import ExecutionConfig, Schedule, execute_plan
from dexgrasp_env.execution.phases import PhaseRunner


@pytest.fixture(scope="module")
def executed():
    """The hardcoded sugar-box plan executed (``lift``) with every control period's targets
    recorded, the schedule the executor reported, the hand's pose before it, the executor's
    info and its control period (s)."""
    env = DexGraspEnv("sugar_box", point_cloud_mode="surface")
    obs, _ = env.reset(seed=0)
    plan = HardcodedPlanner().plan(obs, np.random.default_rng(0))
    start = env.physics.hand_q()
    period = PhaseRunner(env.physics, ExecutionConfig().control_period).period
    rows, segments = [], []
    info = execute_plan(env.physics, plan.q, plan.forces, schedule=segments, callback_every=1,
                        frame_callback=lambda ph, phase: rows.append((phase, ph.hand_ctrl())))
    env.close()
    return Schedule(tuple(segments)), rows, start, info, period


def test_the_executor_runs_the_schedule_it_reports(executed):
    schedule, rows, _, info, period = executed
    assert info["is_success"]
    targets, phases = schedule.ticks(period)
    assert [phase for phase, _ in rows] == list(phases)
    np.testing.assert_array_equal(np.array([t for _, t in rows]), targets)


def test_the_robot_trajectory_is_the_executors_schedule(executed):
    schedule, _, start, info, _ = executed
    traj = robot_trajectory(schedule, start, 20.0, info["squeeze_forces"])
    assert traj.schedule.phases == ("transfer", *schedule.phases)
    for mine, theirs in zip(traj.schedule.segments[1:], schedule.segments):
        assert (mine.phase, mine.duration, mine.shape) == (theirs.phase, theirs.duration,
                                                           theirs.shape)
        np.testing.assert_array_equal(mine.start, theirs.start)
        np.testing.assert_array_equal(mine.end, theirs.end)
    after_transfer = traj.phase_slice("transfer").stop
    np.testing.assert_array_equal(traj.targets[after_transfer:], schedule.ticks(1 / 20.0)[0])
    np.testing.assert_array_equal(traj.forces, info["squeeze_forces"])


def test_the_gate_simulates_exactly_the_stream_the_robot_receives(sugar_box_observation,
                                                                   tmp_path, monkeypatch):
    simulated: list[dict] = []
    send = SimRobot._send

    def spy(self, action):
        simulated.append({k: np.array(v) for k, v in action.items()})
        return send(self, action)

    monkeypatch.setattr(SimRobot, "_send", spy)
    state = {k: v for k, v in sugar_box_observation.items() if k != "point_cloud"}
    robot = RecordingRobot(sugar_box_observation["point_cloud"], state)
    result = run_pipeline(robot, HardcodedPlanner(), RobotConfig(), tmp_path)
    assert result.executed and len(robot.commands) == result.ticks_sent > 100
    assert len(simulated) == len(robot.commands)
    for gate_tick, sent in zip(simulated, robot.commands):
        for key in ACTION_FEATURES:
            np.testing.assert_array_equal(gate_tick[key], sent[key])


