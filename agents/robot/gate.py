"""The simulation gate: a plan reaches the robot only after it lifted the observed object model
in DexGrasp-v0, twice:

1. **executor**: ``env.step(plan.action())``, the project's own ``lift`` evaluation (the hand
   starts at the pre-grasp);
2. **stream**: the exact tick-by-tick trajectory the robot would receive
   (:mod:`dexgrasp_agents.robot.trajectory`), from the robot's current hand pose, through a
   :class:`~dexgrasp_agents.robot.sim.SimRobot` with the robot's own safety limits and control
   rate, judged by the ``lift`` protocol's rule: the wrist rose, the object rose by at least
   ``lift_ratio`` of that, it is off the table, and thumb, index and middle still touch it.

The scene holds the observed model (an :class:`~dexgrasp_agents.perception.ObjectModel`, written
as a mesh file and placed at its observed pose) with the assumed mass, on the env's table.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from dexgrasp_agents.robot.config import RobotConfig
from dexgrasp_agents.robot.sim import SimRobot
from dexgrasp_agents.robot.stream import Tracking, stream
from dexgrasp_agents.robot.trajectory import Trajectory, grasp_trajectory
from dexgrasp_env.errors import DexGraspError
from dexgrasp_env.hand.layout import GRASP_FINGERS
from dexgrasp_env.plan import GraspPlan


@dataclass
class GateResult:
    """The two simulated runs of one plan and the trajectory the robot would get."""

    passed: bool
    executor: dict[str, Any]
    stream: dict[str, Any]
    trajectory: Trajectory | None = None
    reasons: list[str] = field(default_factory=list)


def model_scene(mesh_path: str | Path, mass: float, config: RobotConfig) -> Any:
    """A DexGrasp-v0 env (``lift``, surface-sampled clouds) on the observed model's mesh file."""
    from dexgrasp_env.env import DexGraspEnv

    return DexGraspEnv(object_path=str(mesh_path), object_mass=float(mass),
                       point_cloud_mode="surface", execution_config=config.execution)


def run_executor(env: Any, plan: GraspPlan, pose: np.ndarray, seed: int) -> dict[str, Any]:
    """``env.step(plan.action())`` from the model at ``pose`` (7,); the info's main terms."""
    env.reset(seed=seed, options={"object_pose": pose})
    info = env.step(plan.action())[4]
    keys = ("is_success", "lift_height", "finger_contact", "max_penetration",
            "approach_collision", "clipped_joints", "diverged")
    return {k: info.get(k) for k in keys}


def run_stream(env: Any, plan: GraspPlan, pose: np.ndarray, start_q: np.ndarray,
               config: RobotConfig, seed: int) -> tuple[dict[str, Any], Trajectory]:
    """Stream the plan's trajectory into ``env`` through a SimRobot (module docstring)."""
    robot = SimRobot(env, limits=config.limits, control_rate=config.control_rate, seed=seed,
                     reset_options={"object_pose": pose}, cameras=False, start_q=start_q)
    tracking = Tracking(config.tracking_tolerance, config.tracking_wrist_tolerance,
                        config.tracking_ticks)
    with robot:
        physics = robot.physics
        trajectory = grasp_trajectory(plan, start_q, physics, config.execution,
                                      config.control_rate, config.transfer_speed)
        object_z0 = float(physics.object_pose()[0][2])
        lift = trajectory.phase_slice("lift")
        eye = np.eye(4)
        stream(robot, trajectory, eye, tracking=tracking, ticks=slice(0, lift.start))
        wrist_z0 = float(physics.hand_q()[2])
        stream(robot, trajectory, eye, tracking=tracking, ticks=slice(lift.start, None))
        outcome = lift_outcome(physics, object_z0, wrist_z0, config.execution.lift_ratio)
    return outcome, trajectory


def lift_outcome(physics: Any, object_z0: float, wrist_z0: float, lift_ratio: float) -> dict:
    """The ``lift`` protocol's success rule (:func:`dexgrasp_env.execution.lift.run_lift`) on the
    state after the hold: object rise and wrist rise (m), table contact, finger contacts."""
    rise = float(physics.object_pose()[0][2]) - object_z0
    wrist_rise = float(physics.hand_q()[2]) - wrist_z0
    contacts = physics.finger_object_contacts()
    fingers = {f: bool(contacts[f]) for f in GRASP_FINGERS}
    on_table = bool(physics.object_table_contact())
    success = wrist_rise > 0 and rise >= lift_ratio * wrist_rise and not on_table and all(
        fingers.values())
    return {"is_success": bool(success), "lift_height": rise, "wrist_rise": wrist_rise,
            "object_on_table": on_table, "finger_contact": fingers}


def simulation_gate(plan: GraspPlan, mesh_path: str | Path, mass: float, pose: np.ndarray,
                    start_q: np.ndarray, config: RobotConfig, seed: int = 0) -> GateResult:
    """Run both simulated checks of ``plan`` on the model (``mesh_path``, ``mass`` kg, world
    ``pose`` (7,)) from the robot's hand at ``start_q`` (22,, world); see the module docstring.
    A simulation error (divergence, tracking) fails the gate with its message as the reason."""
    env = model_scene(mesh_path, mass, config)
    try:
        executor = run_executor(env, plan, pose, seed)
        try:
            outcome, trajectory = run_stream(env, plan, pose, start_q, config, seed)
        except DexGraspError as err:
            outcome, trajectory = {"is_success": False,
                                   "error": f"{type(err).__name__}: {err}"}, None
    finally:
        env.close()
    reasons = [f"{name} run did not lift the model" for name, r in
               (("executor", executor), ("stream", outcome)) if not r["is_success"]]
    return GateResult(not reasons, executor, outcome, trajectory, reasons)


__all__ = ["GateResult", "lift_outcome", "model_scene", "run_executor", "run_stream",
           "simulation_gate"]
