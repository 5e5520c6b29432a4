"""What DexGraspBench's two tests share: a floating object, the pre-grasp rejection, the grasp
formed stage-wise, and the pose error (see docs/protocols.md).

Under the ``dexgraspbench`` preset the grasp is formed as its evaluator does: the hand is reset to
the pre-grasp, its targets move to ``q`` in one piecewise-constant interpolation
(:func:`bench_stages`: 10 stages of ``stage_time / 10``, all 22 targets together, the wrist's
orientation by slerp), then to the squeeze target ``q + k J^T f`` (Jacobians at the planned
``q``) in another, with no settle. The preset welds the hand root to a mocap body
(:mod:`dexgrasp_env.sim.mocap_root`), so the wrist targets move that body, as DexGraspBench's
``control_hand_with_interp`` moves its mocap. Under ``default`` it is formed by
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
from dexgrasp_env.hand.pose import palm_pose_from_q, q_wrist_from_palm_pose
from dexgrasp_env.rotations import quat_to_mat, slerp
from dexgrasp_env.sim.physics import Physics


@contextmanager
def floating_object(physics: Physics, mass: float | None, table: bool) -> Iterator[float]:
    """Gravity off, the table's collisions off unless ``table``, the object's mass (kg) set to
    ``mass`` (inertia scaled with it, and the model's derived constants recomputed, see
    :func:`_refresh_constants`; None keeps it); yields the mass in effect. All restored on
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
    if scale != 1.0:
        _refresh_constants(physics)
    try:
        yield float(m.body_mass[body])
    finally:
        m.opt.gravity[:], m.geom_contype[geom], m.geom_conaffinity[geom] = saved[:3]
        m.body_mass[body], m.body_inertia[body] = saved[3], saved[4]
        if scale != 1.0:
            _refresh_constants(physics)
        physics.data.xfrc_applied[body] = 0.0


def _refresh_constants(physics: Physics) -> None:
    """Recompute the model's derived constants (``mj_setConst``: the bodies' and dofs' inverse
    weights, from which MuJoCo scales every constraint's softness) after a mass change, keeping
    the simulation state: a mass changed alone leaves the contacts as soft as for the old mass."""
    m, d = physics.model, physics.data
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    state = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, state, spec)
    mujoco.mj_setConst(m, d)
    mujoco.mj_setState(m, d, state, spec)
    mujoco.mj_forward(m, d)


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
    bench_stages(physics, runner, "grasp", pre, q, config.stage_time)
    bench_stages(physics, runner, "squeeze", q, squeezed, config.stage_time)
    return squeezed


def stage_targets(start: np.ndarray, end: np.ndarray, n_stages: int = 10) -> np.ndarray:
    """DexGraspBench's interpolation targets (n_stages, 22) from ``start`` to ``end`` (22,),
    excluding ``start``: stage i (1..n) is ``i / n`` of the way, linear in the wrist position
    and the finger joints, slerp in the palm orientation. The wrist angles (rad) follow the
    slerp continuously from ``start``'s (each unwrapped to within pi of the stage before), so
    they may end 2 pi away from ``end``'s, at the same orientation."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    quat0, quat1 = palm_pose_from_q(start)[1], palm_pose_from_q(end)[1]
    out = np.empty((n_stages, len(start)))
    previous = start[3:6]
    for i in range(1, n_stages + 1):
        t = i / n_stages
        out[i - 1] = start + t * (end - start)
        angles = q_wrist_from_palm_pose(out[i - 1, :3], quat_to_mat(slerp(quat0, quat1, t)))[3:]
        previous = previous + (angles - previous + np.pi) % (2.0 * np.pi) - np.pi
        out[i - 1, 3:6] = previous
    return out


def bench_stages(physics: Physics, runner: PhaseRunner, name: str, start: np.ndarray,
                 end: np.ndarray, duration: float, n_stages: int = 10) -> None:
    """Run DexGraspBench's ``control_hand_with_interp``: each target of
    :func:`stage_targets` set at once (a welded root's mocap body with it) and held for
    ``duration / n_stages`` s (phase ``name``)."""
    for targets in stage_targets(start, end, n_stages):
        physics.set_hand_ctrl(targets)
        runner.hold(name, duration / n_stages)


def pose_error(pos0: np.ndarray, quat0: np.ndarray, pos: np.ndarray,
               quat: np.ndarray) -> tuple[float, float]:
    """Distance (m) and rotation angle (rad) between two object poses (position (3,),
    quaternion (4,) w, x, y, z), as DexGraspBench's ``np_get_delta_qpos``: ``2 acos w`` of
    ``q q0^-1`` (w = <q0, q>), with no sign folding, so a quaternion that went the long way
    round (w < 0, as a free joint integrates it) counts more than 180 degrees."""
    moved = float(np.linalg.norm(np.asarray(pos) - np.asarray(pos0)))
    turned = float(2.0 * np.arccos(np.clip(float(np.dot(quat0, quat)), -1.0, 1.0)))
    return moved, turned


__all__ = ["bench_stages", "floating_object", "form_bench_grasp", "planned_squeeze",
           "pose_error", "pregrasp_penetration", "stage_targets"]
