"""Where the execution starts: the pre-grasp, the joint limits, and what forming the grasp
recorded (:class:`GraspRecord`).

The pre-grasp is the plan's own (``GraspPlan.pregrasp``, the env action's ``pregrasp_q``) when
given, else the default :func:`dexgrasp_env.hand.approach.pregrasp_configuration` of ``q`` with
``config.pregrasp_backoff`` (wrist backed off along the palm normal, fingers open). The grasp
itself is formed by :mod:`dexgrasp_env.execution.formation`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.hand.approach import pregrasp_configuration
from dexgrasp_env.sim.physics import Physics, validate_q


@dataclass
class GraspRecord:
    """What happened while the grasp was formed (filled in by
    :func:`dexgrasp_env.execution.formation.form`).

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


def static_penetration(physics: Physics, q: np.ndarray) -> float:
    """Hand-object penetration (m) with the hand teleported to ``q``; the state is restored."""
    saved_q, saved_ctrl = physics.hand_q(), physics.hand_ctrl()
    physics.set_hand_q(q)
    depth = physics.hand_object_penetration()
    physics.set_hand_q(saved_q)
    physics.set_hand_ctrl(saved_ctrl)
    return depth


__all__ = ["GraspRecord", "clip_to_limits", "pregrasp_q", "start_configuration",
           "static_penetration"]
