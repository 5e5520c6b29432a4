"""What DexGraspBench's two tests share: a floating object, the pre-grasp rejection, the squeeze
target at the planned ``q``, and the pose error (see docs/protocols.md).

Its grasp style (``staged``: 10 piecewise-constant stages to ``q``, then 10 to the squeeze target,
:mod:`dexgrasp_env.execution.formation`) is chosen by ``ExecutionConfig.grasp_style``; under the
``dexgraspbench`` physics preset the hand root is welded to a mocap body
(:mod:`dexgrasp_env.sim.mocap_root`), so the wrist targets move that body, as DexGraspBench's
``control_hand_with_interp`` moves its mocap.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import mujoco
import numpy as np

from dexgrasp_env.execution.approach import clip_to_limits, start_configuration
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.episode import Episode
from dexgrasp_env.execution.squeeze import default_forces, grasp_pads, squeeze_targets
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


def admit_pregrasp(episode: Episode, with_table: bool) -> bool:
    """DexGraspBench's rule: a pre-grasp deeper than ``max_pregrasp_penetration`` in the object
    (and the table if ``with_table``) or the hand in itself is not simulated. Notes
    ``pregrasp_penetration`` (m) and ``pregrasp_rejected``; the hand is left at the pre-grasp."""
    physics = episode.physics
    pre = start_configuration(physics, clip_to_limits(physics, episode.q)[0], episode.pregrasp,
                              episode.config, episode.record)
    depth = pregrasp_penetration(physics, pre, with_table=with_table)
    rejected = depth > episode.config.max_pregrasp_penetration
    episode.notes.update(pregrasp_penetration=depth, pregrasp_rejected=bool(rejected))
    return not rejected


def planned_squeeze(physics: Physics, q: np.ndarray, forces: np.ndarray,
                    config: ExecutionConfig) -> tuple[np.ndarray, np.ndarray]:
    """The squeeze target (22,) ``q + k J(q)^T f`` with the Jacobians at the planned ``q``
    (computed on a scratch copy of the state, as DexGraspBench's ``squeeze_qpos``), clipped to
    the joint limits, and the forces (3, 3) N used (the default squeeze when all zero)."""
    scratch = Physics(physics.model, mujoco.MjData(physics.model), physics.hand)
    scratch.data.qpos[:] = physics.data.qpos
    scratch.set_hand_q(q)
    if not np.any(forces):
        forces = default_forces(grasp_pads(scratch), config.default_force)
    target = squeeze_targets(scratch, q, forces, config.squeeze_gain_kp)
    return clip_to_limits(physics, target)[0], np.asarray(forces, float)


def pose_error(pos0: np.ndarray, quat0: np.ndarray, pos: np.ndarray,
               quat: np.ndarray) -> tuple[float, float]:
    """Distance (m) and rotation angle (rad) between two object poses (position (3,),
    quaternion (4,) w, x, y, z), as DexGraspBench's ``np_get_delta_qpos``: ``2 acos w`` of
    ``q q0^-1`` (w = <q0, q>), with no sign folding, so a quaternion that went the long way
    round (w < 0, as a free joint integrates it) counts more than 180 degrees."""
    moved = float(np.linalg.norm(np.asarray(pos) - np.asarray(pos0)))
    turned = float(2.0 * np.arccos(np.clip(float(np.dot(quat0, quat)), -1.0, 1.0)))
    return moved, turned


__all__ = ["admit_pregrasp", "floating_object", "planned_squeeze", "pose_error", "pregrasp_penetration"]
