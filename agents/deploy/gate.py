"""The simulation gate: a plan reaches the robot only after it passed the gate's protocol
(``RobotConfig.protocol``: a registered protocol that runs on a robot, ``lift`` by default) on
the observed object model in DexGrasp-v0, twice:

1. **executor**: ``env.step(plan.action())``, the project's own evaluation (the hand starts at
   the pre-grasp); it leaves the hand-target schedule it ran (``env.last_schedule``);
2. **stream**: that schedule as the tick-by-tick trajectory the robot will receive
   (:func:`~dexgrasp_agents.deploy.trajectory.robot_trajectory`: a transfer from the robot's
   current hand pose, then the executor's segments at the robot's control rate), through a
   :class:`~dexgrasp_agents.robot.sim.SimRobot` with the robot's own safety limits, judged by
   the same protocol's success rule (:func:`~dexgrasp_agents.deploy.stream.stream_judged`).

The trajectory that passed is the one the pipeline sends: the gate validates exactly the motion
the robot receives. The scene holds the observed model (an
:class:`~dexgrasp_env.perception.ObjectModel`, written as a mesh file and placed at its
observed pose) with the assumed mass, on the env's table.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from dexgrasp_agents.robot.config import RobotConfig
from dexgrasp_agents.robot.sim import SimRobot
from dexgrasp_agents.deploy.stream import Tracking, stream_judged
from dexgrasp_agents.deploy.trajectory import Trajectory, robot_trajectory
from dexgrasp_env.errors import DexGraspError
from dexgrasp_env.execution import Schedule, get_protocol
from dexgrasp_env.plan import GraspPlan


@dataclass
class GateResult:
    """The two simulated runs of one plan and the trajectory the robot would get."""

    passed: bool
    executor: dict[str, Any]
    stream: dict[str, Any]
    trajectory: Trajectory | None = None
    reasons: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class ExecutorRun:
    """The executor's run: its main info terms, the schedule it ran, its squeeze (3, 3) N."""

    info: dict[str, Any]
    schedule: Schedule
    squeeze_forces: np.ndarray


def model_scene(mesh_path: str | Path, mass: float, config: RobotConfig) -> Any:
    """A DexGrasp-v0 env (the gate's protocol, surface-sampled clouds) on the observed model's
    mesh file."""
    from dexgrasp_env.env import DexGraspEnv

    return DexGraspEnv(object_path=str(mesh_path), object_mass=float(mass),
                       protocol=config.protocol, point_cloud_mode="surface",
                       execution_config=config.execution)


def run_executor(env: Any, plan: GraspPlan, pose: np.ndarray, seed: int) -> ExecutorRun:
    """``env.step(plan.action())`` from the model at ``pose`` (7,)."""
    env.reset(seed=seed, options={"object_pose": pose})
    info = env.step(plan.action())[4]
    keys = ("is_success", "lift_height", "finger_contact", "max_penetration",
            "approach_collision", "clipped_joints", "diverged")
    return ExecutorRun({k: info.get(k) for k in keys}, env.last_schedule,
                       np.asarray(info["squeeze_forces"], float))


def run_stream(env: Any, executed: ExecutorRun, pose: np.ndarray, start_q: np.ndarray,
               config: RobotConfig, seed: int) -> tuple[dict[str, Any], Trajectory]:
    """Stream the executor's schedule into ``env`` through a SimRobot (module docstring)."""
    robot = SimRobot(env, limits=config.limits, control_rate=config.control_rate, seed=seed,
                     reset_options={"object_pose": pose}, cameras=False, start_q=start_q)
    tracking = Tracking(config.tracking_tolerance, config.tracking_wrist_tolerance,
                        config.tracking_ticks)
    trajectory = robot_trajectory(executed.schedule, start_q, config.control_rate,
                                  executed.squeeze_forces, config.transfer_speed)
    with robot:
        _, outcome = stream_judged(robot, trajectory, np.eye(4), get_protocol(config.protocol),
                                   config.execution, tracking=tracking)
    return dict(outcome or {}), trajectory


def simulation_gate(plan: GraspPlan, mesh_path: str | Path, mass: float, pose: np.ndarray,
                    start_q: np.ndarray, config: RobotConfig, seed: int = 0) -> GateResult:
    """Run both simulated checks of ``plan`` on the model (``mesh_path``, ``mass`` kg, world
    ``pose`` (7,)) from the robot's hand at ``start_q`` (22,, world); see the module docstring.
    A simulation error (divergence, tracking) fails the gate with its message as the reason; a
    diverged executor leaves no whole schedule, so nothing is streamed."""
    env = model_scene(mesh_path, mass, config)
    try:
        executed = run_executor(env, plan, pose, seed)
        outcome: dict[str, Any]
        trajectory = None
        if executed.info["diverged"]:
            outcome = {"is_success": False, "error": "the executor diverged: no whole "
                       "schedule to stream"}
        else:
            try:
                outcome, trajectory = run_stream(env, executed, pose, start_q, config, seed)
            except DexGraspError as err:
                outcome = {"is_success": False, "error": f"{type(err).__name__}: {err}"}
    finally:
        env.close()
    reasons = [f"{name} run did not pass {config.protocol!r}" for name, r in
               (("executor", executed.info), ("stream", outcome)) if not r["is_success"]]
    return GateResult(not reasons, executed.info, outcome, trajectory, reasons)


__all__ = ["ExecutorRun", "GateResult", "model_scene", "run_executor", "run_stream",
           "simulation_gate"]
