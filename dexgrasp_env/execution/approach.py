"""Forming the grasp: pre-grasp, approach, close, squeeze, settle (shared by every protocol).

The pre-grasp is the plan's own (``GraspPlan.pregrasp``, the env action's ``pregrasp_q``) when
given, else the default :func:`dexgrasp_env.hand.approach.pregrasp_configuration` of ``q`` with
``config.pregrasp_backoff`` (wrist backed off along the palm normal, fingers open). The two
segments are those of :func:`dexgrasp_env.hand.approach.approach_path`: the wrist moves with the
fingers held at the pre-grasp's pre-shape, then the fingers close with the wrist at ``q``'s.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.phases import PhaseRunner
from dexgrasp_env.execution.squeeze import default_forces, grasp_pads, grip_scale, squeeze_targets
from dexgrasp_env.hand.approach import approach_path, pregrasp_configuration
from dexgrasp_env.sim.physics import Physics, validate_q


@dataclass
class GraspRecord:
    """What happened while the grasp was formed (filled in by :func:`form_grasp`).

    ``pregrasp_source`` is ``"plan"`` (the plan's pre-grasp) or ``"default"``; depths in m."""

    pregrasp_source: str = "default"
    approach_collision: bool = False
    max_penetration: float = 0.0
    planned_penetration: float = 0.0
    clipped_joints: list[str] = field(default_factory=list)
    squeeze_forces: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))


def clip_to_limits(physics: Physics, q: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """``q`` (nq,) clipped to the model's joint ranges, and the names of the clipped joints."""
    ranges = physics.model.jnt_range[physics.index.hand_joints]
    clipped = np.clip(q, ranges[:, 0], ranges[:, 1])
    names = [physics.hand.joint_names[i] for i in np.flatnonzero(np.abs(clipped - q) > 1e-12)]
    return clipped, names


def pregrasp_q(q: np.ndarray, backoff: float, hand=None) -> np.ndarray:
    """Open hand backed off by ``backoff`` m against the approach direction (palm normal, the
    palm frame's +x axis in the world): ``pregrasp_configuration(q, backoff, hand=hand)``."""
    return pregrasp_configuration(q, backoff, hand=hand)


def start_configuration(physics: Physics, q: np.ndarray, pregrasp: np.ndarray | None,
                        config: ExecutionConfig, record: GraspRecord) -> np.ndarray:
    """The pre-grasp (nq,) the execution starts from, clipped to the joint limits: the plan's
    ``pregrasp`` when given (``record.pregrasp_source = "plan"``), else the default of ``q``.

    Raises:
        InvalidArgumentError: ``pregrasp`` is not a finite (nq,) array.
    """
    if pregrasp is None:
        record.pregrasp_source = "default"
        pre = pregrasp_configuration(q, config.pregrasp_backoff, hand=physics.hand)
    else:
        record.pregrasp_source = "plan"
        pre = validate_q(pregrasp, physics.hand)
    return clip_to_limits(physics, pre)[0]


def form_grasp(physics: Physics, q: np.ndarray, forces: np.ndarray, config: ExecutionConfig,
               runner: PhaseRunner, record: GraspRecord,
               pregrasp: np.ndarray | None = None) -> np.ndarray:
    """Run approach, close, squeeze and settle from the pre-grasp (the plan's ``pregrasp`` (nq,)
    or the default, see the module docstring); returns the final actuator targets (nq,)."""
    q, record.clipped_joints = clip_to_limits(physics, q)
    record.planned_penetration = static_penetration(physics, q)
    pre = start_configuration(physics, q, pregrasp, config, record)
    physics.set_hand_q(pre)

    def watch_approach() -> None:
        record.approach_collision |= physics.hand_touches_scene()

    def watch_contact() -> None:
        record.max_penetration = max(record.max_penetration, physics.hand_object_penetration())

    watch_approach()
    approach_end = approach_path(pre, q, n_approach=1, n_close=1)[1]  # wrist at q, pre-shape
    runner.ramp("approach", pre, approach_end, config.approach_time, watch_approach)
    runner.ramp("close", approach_end, q, config.close_time, watch_contact)
    if not np.any(forces):
        forces = default_forces(grasp_pads(physics), config.default_force)
    else:  # the plan's squeeze, scaled up to ExecutionConfig.squeeze_torque_fraction of the range
        scale = grip_scale(physics, forces, config.squeeze_torque_fraction or 0.0)
        forces = scale * np.asarray(forces, float)
    record.squeeze_forces = np.asarray(forces, float)
    squeezed, _ = clip_to_limits(physics, squeeze_targets(physics, q, forces, config.squeeze_gain_kp))
    runner.ramp("squeeze", q, squeezed, config.squeeze_time, watch_contact)
    runner.hold("settle", config.settle_time, watch_contact)
    return squeezed


def static_penetration(physics: Physics, q: np.ndarray) -> float:
    """Hand-object penetration (m) with the hand teleported to ``q``; the state is restored."""
    saved_q, saved_ctrl = physics.hand_q(), physics.hand_ctrl()
    physics.set_hand_q(q)
    depth = physics.hand_object_penetration()
    physics.set_hand_q(saved_q)
    physics.set_hand_ctrl(saved_ctrl)
    return depth


__all__ = ["GraspRecord", "clip_to_limits", "form_grasp", "pregrasp_q", "start_configuration",
           "static_penetration"]
