"""What DexGraspBench's two tests share: a floating object, the pre-grasp rejection, the grasp
formed stage-wise, and the pose error (see docs/protocols.md).

Under the ``dexgraspbench`` preset the grasp is formed as its evaluator does: the hand is reset to
the pre-grasp, its targets move to ``q`` in one piecewise-linear interpolation (10 stages of
``stage_time / 10``, all 22 targets together), then to the squeeze target ``q + k J^T f``
(Jacobians at the planned ``q``) in another, with no settle. Under ``default`` it is formed by
:func:`~dexgrasp_env.execution.approach.form_grasp` (approach, close, squeeze, settle).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import mujoco
import numpy as np

from dexgrasp_env.execution.approach import (
    GraspRecord,
    clip_to_limits,
    form_grasp,
    start_configuration,
    static_penetration,
)
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.phases import PhaseRunner
from dexgrasp_env.execution.squeeze import default_forces, grasp_pads, squeeze_targets
from dexgrasp_env.sim.physics import Physics


@contextmanager
def floating_object(physics: Physics, mass: float | None, table: bool) -> Iterator[float]:
    """Gravity off, the table's collisions off unless ``table``, the object's mass (kg) set to
    ``mass`` (inertia scaled with it; None keeps it); yields the mass in effect. All restored on
    exit."""
    m, body, geom = physics.model, physics.index.object_body, physics.index.table_geom
    saved = (m.opt.gravity.copy(), m.geom_contype[geom], m.geom_conaffinity[geom],
             m.body_mass[body], m.body_inertia[body].copy())
    scale = 1.0 if mass is None else mass / m.body_mass[body]
    m.opt.gravity[:] = 0.0
    if not table:
        m.geom_contype[geom] = m.geom_conaffinity[geom] = 0
    m.body_mass[body] *= scale
    m.body_inertia[body] *= scale
    try:
        yield float(m.body_mass[body])
    finally:
        m.opt.gravity[:], m.geom_contype[geom], m.geom_conaffinity[geom] = saved[:3]
        m.body_mass[body], m.body_inertia[body] = saved[3], saved[4]
        physics.data.xfrc_applied[body] = 0.0


def pregrasp_penetration(physics: Physics, pregrasp: np.ndarray, with_table: bool) -> float:
    """Deepest contact (m, >= 0) of the hand with the object (and the table if ``with_table``)
    or with itself, with the hand teleported to ``pregrasp`` (22,); the hand stays there."""
    physics.set_hand_q(pregrasp)
    others = "object_or_table" if with_table else "object"
    depth = 0.0
    for a, b in (("hand", others), ("hand", "hand")):
        for contact in physics.contacts_between(a, b):
            depth = max(depth, -contact.dist)
    return depth


def planned_squeeze(physics: Physics, q: np.ndarray, forces: np.ndarray,
                    config: ExecutionConfig) -> tuple[np.ndarray, np.ndarray]:
    """The squeeze target (22,) ``q + k J(q)^T f`` with the Jacobians at the planned ``q``
    (computed on a scratch copy of the state, as DexGraspBench's ``squeeze_qpos``), clipped to
    the joint limits, and the forces (3, 3) N used (the default squeeze when all zero)."""
    scratch = Physics(physics.model, mujoco.MjData(physics.model))
    scratch.data.qpos[:] = physics.data.qpos
    scratch.set_hand_q(q)
    if not np.any(forces):
        forces = default_forces(grasp_pads(scratch), config.default_force)
    target = squeeze_targets(scratch, q, forces, config.squeeze_gain_kp)
    return clip_to_limits(physics, target)[0], np.asarray(forces, float)


def form_bench_grasp(physics: Physics, q: np.ndarray, forces: np.ndarray,
                     config: ExecutionConfig, runner: PhaseRunner, record: GraspRecord,
                     pregrasp: np.ndarray | None, preset: str) -> np.ndarray:
    """Form the grasp for six_direction / tabletop as the preset says (module docstring), from
    the hand already reset to the pre-grasp; returns the final targets (22,)."""
    if preset != "dexgraspbench":
        return form_grasp(physics, q, forces, config, runner, record, pregrasp)
    q, record.clipped_joints = clip_to_limits(physics, q)
    record.planned_penetration = static_penetration(physics, q)
    pre = start_configuration(physics, q, pregrasp, config, record)
    squeezed, record.squeeze_forces = planned_squeeze(physics, q, forces, config)
    physics.set_hand_q(pre)
    runner.stages("grasp", pre, q, config.stage_time)
    runner.stages("squeeze", q, squeezed, config.stage_time)
    return squeezed


def pose_error(pos0: np.ndarray, quat0: np.ndarray, pos: np.ndarray,
               quat: np.ndarray) -> tuple[float, float]:
    """Distance (m) and rotation angle (rad, ``2 acos |<q0, q>|``) between two object poses
    (position (3,), quaternion (4,) w, x, y, z)."""
    moved = float(np.linalg.norm(np.asarray(pos) - np.asarray(pos0)))
    turned = float(2.0 * np.arccos(np.clip(abs(float(np.dot(quat0, quat))), 0.0, 1.0)))
    return moved, turned


__all__ = ["floating_object", "form_bench_grasp", "planned_squeeze", "pose_error",
           "pregrasp_penetration"]
