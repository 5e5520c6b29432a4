"""DexGraspBench's force-closure test (``fc``), step by step (its ``fc_mocap.py``).

Gravity and the table are off for the whole episode, so the object floats at its initial pose.
A pre-grasp deeper than ``max_pregrasp_penetration`` in the object (or the hand in itself) fails
outright. Otherwise the grasp is formed (:mod:`dexgrasp_env.execution.bench`), and for each of
-x, +x, -y, +y, -z, +z in turn, from that same formed state (DexGraspBench resets to the
pre-grasp and forms the grasp again; the simulation is deterministic, so restoring the formed
state is the same), a force ``push_mass x push_accel`` (1 N under ``dexgraspbench``) pushes the
object for ``push_time`` s, its pose checked ``push_checks`` times. The first check beyond
``max_push_displacement`` or ``max_push_rotation`` of the *initial* pose (before the grasp was
formed) fails the test and ends it. Success: all six directions held.
"""

from __future__ import annotations

import mujoco
import numpy as np

from dexgrasp_env.execution.approach import GraspRecord, clip_to_limits, start_configuration
from dexgrasp_env.execution.bench import (
    floating_object,
    form_bench_grasp,
    pose_error,
    pregrasp_penetration,
)
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.phases import PhaseRunner
from dexgrasp_env.sim.physics import Physics

DIRECTIONS = {"-x": (-1, 0, 0), "+x": (1, 0, 0), "-y": (0, -1, 0), "+y": (0, 1, 0),
              "-z": (0, 0, -1), "+z": (0, 0, 1)}
"""Push directions (world) in DexGraspBench's order."""


def push(physics: Physics, runner: PhaseRunner, config: ExecutionConfig, name: str,
         force: np.ndarray, reference: tuple[np.ndarray, np.ndarray]) -> dict:
    """Apply ``force`` (3,) N on the object for ``push_time`` s, checking its pose against
    ``reference`` (pos, quat) ``push_checks`` times; stops at the first failed check."""
    body = physics.index.object_body
    physics.data.xfrc_applied[body, :3] = force
    result = {"displacement": 0.0, "rotation": 0.0, "success": True}
    for _ in range(int(config.push_checks)):
        runner.hold(name, config.push_time / config.push_checks)
        moved, turned = pose_error(*reference, *physics.object_pose())
        result = {"displacement": moved, "rotation": turned,
                  "success": moved < config.max_push_displacement
                  and turned < config.max_push_rotation}
        if not result["success"]:
            break
    physics.data.xfrc_applied[body] = 0.0
    return result


def run_six_direction(physics: Physics, q: np.ndarray, forces: np.ndarray,
                      pregrasp: np.ndarray | None, config: ExecutionConfig,
                      runner: PhaseRunner, record: GraspRecord, preset: str) -> dict:
    """The whole test from the current object pose (see the module docstring); returns the
    info terms, with ``directions`` {name: {displacement m, rotation rad, success}} for the
    directions run (all six unless one failed)."""
    m, d = physics.model, physics.data
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    results: dict[str, dict] = {}
    with floating_object(physics, config.push_mass, table=False) as mass:
        reference = physics.object_pose()
        pre = start_configuration(physics, clip_to_limits(physics, q)[0], pregrasp, config,
                                  record)
        depth = pregrasp_penetration(physics, pre, with_table=False)
        rejected = depth > config.max_pregrasp_penetration
        if not rejected:
            form_bench_grasp(physics, q, forces, config, runner, record, pregrasp, preset)
            state = np.empty(mujoco.mj_stateSize(m, spec))
            mujoco.mj_getState(m, d, state, spec)
            for name, direction in DIRECTIONS.items():
                mujoco.mj_setState(m, d, state, spec)
                force = mass * config.push_accel * np.asarray(direction, float)
                results[name] = push(physics, runner, config, f"push{name}", force, reference)
                if not results[name]["success"]:
                    break
            mujoco.mj_setState(m, d, state, spec)
            mujoco.mj_forward(m, d)
    contacts = physics.finger_object_contacts()
    success = not rejected and len(results) == len(DIRECTIONS) and all(
        r["success"] for r in results.values())
    return {"is_success": bool(success), "lift_height": 0.0, "push_mass": mass,
            "object_displacement": max((r["displacement"] for r in results.values()),
                                       default=0.0),
            "finger_contact": {f: contacts[f] for f in physics.hand.grasp_fingers}, "directions": results,
            "pregrasp_penetration": depth, "pregrasp_rejected": bool(rejected)}


__all__ = ["DIRECTIONS", "push", "run_six_direction"]
