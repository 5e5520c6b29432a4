"""DexGraspBench's force-closure test: with gravity and the table off, push the grasped object
with ``mass x push_accel`` along +-x, +-y, +-z for ``push_time`` s each, restoring the grasped
state between directions. Success only if in every direction the object moves less than
``max_push_displacement`` and rotates less than ``max_push_rotation``. ``push_mass`` overrides
the object's mass (and scales its inertia) during the test, as DexGraspBench's 0.1 kg."""

from __future__ import annotations

from contextlib import contextmanager

import mujoco
import numpy as np

from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.phases import PhaseRunner
from dexgrasp_env.hand.layout import GRASP_FINGERS
from dexgrasp_env.sim.physics import Physics

DIRECTIONS = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0),
              "+z": (0, 0, 1), "-z": (0, 0, -1)}


@contextmanager
def _zero_g_no_table(physics: Physics, mass: float | None):
    """Gravity off, table collisions off, object mass overridden; all restored on exit."""
    m, body, table = physics.model, physics.index.object_body, physics.index.table_geom
    saved = (m.opt.gravity.copy(), m.geom_contype[table], m.geom_conaffinity[table],
             m.body_mass[body], m.body_inertia[body].copy())
    scale = 1.0 if mass is None else mass / m.body_mass[body]
    m.opt.gravity[:] = 0.0
    m.geom_contype[table] = m.geom_conaffinity[table] = 0
    m.body_mass[body] *= scale
    m.body_inertia[body] *= scale
    try:
        yield float(m.body_mass[body])
    finally:
        m.opt.gravity[:], m.geom_contype[table], m.geom_conaffinity[table] = saved[:3]
        m.body_mass[body], m.body_inertia[body] = saved[3], saved[4]


def _rotation_angle(q0: np.ndarray, q1: np.ndarray) -> float:
    """Angle (rad) of the rotation between two unit quaternions (w, x, y, z)."""
    return float(2.0 * np.arccos(np.clip(abs(np.dot(q0, q1)), 0.0, 1.0)))


def run_six_direction(physics: Physics, config: ExecutionConfig, runner: PhaseRunner) -> dict:
    """Push test from the formed grasp; returns the info terms with per-direction results."""
    m, d, body = physics.model, physics.data, physics.index.object_body
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    state = np.empty(mujoco.mj_stateSize(m, spec))
    results: dict[str, dict] = {}
    with _zero_g_no_table(physics, config.push_mass) as mass:
        mujoco.mj_getState(m, d, state, spec)
        pos0, quat0 = physics.object_pose()
        for name, direction in DIRECTIONS.items():
            mujoco.mj_setState(m, d, state, spec)
            d.xfrc_applied[body, :3] = mass * config.push_accel * np.asarray(direction, float)
            runner.hold(f"push{name}", config.push_time)
            pos, quat = physics.object_pose()
            moved, turned = float(np.linalg.norm(pos - pos0)), _rotation_angle(quat0, quat)
            results[name] = {"displacement": moved, "rotation": turned,
                             "success": moved < config.max_push_displacement
                             and turned < config.max_push_rotation}
        d.xfrc_applied[body] = 0.0
        mujoco.mj_setState(m, d, state, spec)
        mujoco.mj_forward(m, d)
    contacts = physics.finger_object_contacts()
    return {"is_success": all(r["success"] for r in results.values()),
            "lift_height": 0.0, "push_mass": mass,
            "object_displacement": max(r["displacement"] for r in results.values()),
            "finger_contact": {f: contacts[f] for f in GRASP_FINGERS}, "directions": results}


__all__ = ["DIRECTIONS", "run_six_direction"]
