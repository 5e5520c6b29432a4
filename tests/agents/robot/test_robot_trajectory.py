"""The tick-by-tick grasp trajectory: the executor's schedule at the configured rate after a
transfer, the squeeze ``theta* + k J^T f`` (linear in k, doing positive work along f), within
the default limits."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_agents.planners import HardcodedPlanner
from dexgrasp_agents.robot.action import action_from_q
from dexgrasp_agents.robot.safety import SafetyLimits
from dexgrasp_agents.deploy.trajectory import robot_trajectory
from dexgrasp_env.env import DexGraspEnv
from dexgrasp_env.execution import ExecutionConfig, Schedule, execute_plan
from dexgrasp_env.hand.layout import FINGER_SLICES, FINGERS, GRASP_FINGERS

PHASES = ["transfer", "approach", "close", "squeeze", "settle", "lift", "hold"]


@pytest.fixture(scope="module")
def scene():
    env = DexGraspEnv("sugar_box", point_cloud_mode="surface")
    obs, _ = env.reset(seed=0)
    plan = HardcodedPlanner().plan(obs, np.random.default_rng(0))
    yield env, plan
    env.close()


def _traj(scene, rate=20.0, pregrasp=None, **cfg):
    """The trajectory of the schedule the executor runs for the plan from the reset scene."""
    env, plan = scene
    env.reset(seed=0)
    start = env.physics.hand_q()
    segments = []
    info = execute_plan(env.physics, plan.q, plan.forces, config=ExecutionConfig(**cfg),
                        pregrasp=pregrasp, schedule=segments)
    return robot_trajectory(Schedule(tuple(segments)), start, rate, info["squeeze_forces"])


def test_phases_in_order_with_the_configured_durations(scene):
    for rate in (20.0, 50.0):
        traj = _traj(scene, rate)
        assert list(dict.fromkeys(traj.phases)) == PHASES
        cfg = ExecutionConfig()
        for phase, seconds in (("approach", cfg.approach_time), ("close", cfg.close_time),
                               ("squeeze", cfg.squeeze_time), ("settle", cfg.settle_time),
                               ("lift", cfg.lift_time), ("hold", cfg.hold_time)):
            assert traj.phases.count(phase) == round(seconds * rate)
        env, plan = scene
        np.testing.assert_allclose(traj.targets[traj.phase_slice("close")][-1], plan.q,
                                   atol=1e-6)
        np.testing.assert_allclose(traj.targets[0][:3] - traj.schedule.segments[0].start[:3],
                                   traj.targets[1][:3] - traj.targets[0][:3], atol=0.02)


def test_squeeze_is_linear_in_the_gain_and_pushes_along_the_forces(scene):
    env, plan = scene
    deltas = {}
    for gain in (0.0, 1.5, 3.0):
        traj = _traj(scene, squeeze_gain_kp=gain)
        closed = traj.targets[traj.phase_slice("close")][-1]  # plan.q (as the env's float32)
        deltas[gain] = traj.targets[traj.phase_slice("squeeze")][-1] - closed
    assert np.abs(deltas[0.0]).max() == 0.0
    np.testing.assert_allclose(deltas[3.0], 2 * deltas[1.5], atol=1e-12)
    assert np.abs(deltas[1.5][:6]).max() == 0.0 and np.abs(deltas[1.5][6:]).max() > 0.01
    # virtual work f . (J dtheta) of each grasp finger is positive: the pads move along f
    physics = env.physics
    saved = physics.hand_q()
    physics.set_hand_q(plan.q)
    jac = physics.pad_jacobians()
    physics.set_hand_q(saved)
    forces = _traj(scene).forces
    for row, finger in enumerate(GRASP_FINGERS):
        cols = FINGER_SLICES[finger]
        motion = jac[FINGERS.index(finger)][:, cols] @ deltas[1.5][cols]
        assert float(forces[row] @ motion) > 0


def test_the_trajectory_fits_the_default_limits_at_20_hz(scene):
    traj = _traj(scene)
    limits = SafetyLimits()
    previous = action_from_q(traj.targets[0], np.eye(4))
    for q in traj.targets[1:]:
        action = action_from_q(q, np.eye(4))
        _, clipped = limits.apply(action, previous, traj.rate)
        assert clipped == ()
        previous = action


def test_a_pre_grasp_carried_by_the_plan_is_used(scene):
    env, plan = scene
    pre = plan.q.copy()
    pre[2] += 0.05
    pre[6:] = 0.3  # inside every finger joint range (thj0 >= 0.263)
    traj = _traj(scene, pregrasp=pre)
    np.testing.assert_allclose(traj.targets[traj.phase_slice("transfer")][-1], pre)
