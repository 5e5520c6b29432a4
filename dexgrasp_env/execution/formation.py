"""Forming the grasp, in one of the two grasp styles (:data:`~.config.GRASP_STYLES`).

Both start alike: the planned ``q`` is clipped to the joint limits (``record.clipped_joints``),
its static penetration measured (``record.planned_penetration``) and the hand teleported to the
pre-grasp (:func:`~.approach.start_configuration`: the plan's, or the default backed off along
the palm normal). Then the style's phases:

``scripted`` (ours)
    ``approach`` (``approach_time``, min-jerk): the wrist to ``q``'s, the fingers at the
    pre-grasp's pre-shape (the first segment of :func:`~dexgrasp_env.hand.approach.approach_path`);
    ``close`` (``close_time``): the fingers to ``q``; ``squeeze`` (``squeeze_time``): to
    ``q + k J^T f`` with the pad Jacobians at the state the close left, the plan's forces scaled
    by :func:`~.squeeze.grip_scale` (a plan without forces: the balanced
    :func:`~.squeeze.default_forces`); ``settle`` (``settle_time``): hold.
``staged`` (DexGraspBench's ``control_hand_with_interp``)
    ``grasp``: all 22 targets from the pre-grasp to ``q`` in 10 stages over ``stage_time``;
    ``squeeze``: to ``q + k J(q)^T f`` (Jacobians at the planned ``q``,
    :func:`~.bench.planned_squeeze`) in 10 more; no settle, nothing watched.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.execution.approach import (
    GraspRecord,
    clip_to_limits,
    start_configuration,
    static_penetration,
)
from dexgrasp_env.execution.bench import planned_squeeze
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.episode import Episode, Phase
from dexgrasp_env.execution.phases import PhaseRunner
from dexgrasp_env.execution.squeeze import default_forces, grasp_pads, grip_scale, squeeze_targets
from dexgrasp_env.hand.approach import approach_path
from dexgrasp_env.sim.physics import Physics


def _approach_end(ep: Episode, start: np.ndarray) -> np.ndarray:
    """The wrist at ``q``'s pose, the fingers at the pre-grasp's pre-shape."""
    return approach_path(start, ep.q, n_approach=1, n_close=1)[1]


def _planned(ep: Episode, start: np.ndarray) -> np.ndarray:
    return ep.q


def _squeeze_now(ep: Episode, start: np.ndarray) -> np.ndarray:
    """``q + k J^T f`` at the current state, the plan's forces scaled up to
    ``squeeze_torque_fraction`` of the finger actuators' range (the default squeeze when the
    plan has none); clipped to the joint limits."""
    physics, config = ep.physics, ep.config
    if not np.any(ep.forces):
        forces = default_forces(grasp_pads(physics), config.default_force)
    else:
        scale = grip_scale(physics, ep.forces, config.squeeze_torque_fraction or 0.0)
        forces = scale * np.asarray(ep.forces, float)
    ep.record.squeeze_forces = np.asarray(forces, float)
    target = squeeze_targets(physics, ep.q, forces, config.squeeze_gain_kp)
    return clip_to_limits(physics, target)[0]


def _squeeze_planned(ep: Episode, start: np.ndarray) -> np.ndarray:
    """``q + k J(q)^T f`` with the Jacobians at the planned ``q`` (DexGraspBench's)."""
    target, ep.record.squeeze_forces = planned_squeeze(ep.physics, ep.q, ep.forces, ep.config)
    return target


FORMATIONS: dict[str, tuple[Phase, ...]] = {
    "scripted": (
        Phase("approach", "min_jerk", "approach_time", _approach_end, "approach"),
        Phase("close", "min_jerk", "close_time", _planned, "contact"),
        Phase("squeeze", "min_jerk", "squeeze_time", _squeeze_now, "contact"),
        Phase("settle", "hold", "settle_time", None, "contact"),
    ),
    "staged": (
        Phase("grasp", "stages", "stage_time", _planned),
        Phase("squeeze", "stages", "stage_time", _squeeze_planned),
    ),
}
"""The phases of each grasp style (module docstring)."""


def place_hand(ep: Episode) -> None:
    """Clip ``ep.q``, measure its static penetration, teleport the hand to the pre-grasp."""
    ep.q, ep.record.clipped_joints = clip_to_limits(ep.physics, ep.q)
    ep.record.planned_penetration = static_penetration(ep.physics, ep.q)
    pre = start_configuration(ep.physics, ep.q, ep.pregrasp, ep.config, ep.record)
    ep.physics.set_hand_q(pre)
    ep.targets = pre


def form(ep: Episode) -> np.ndarray:
    """Form the grasp of ``ep`` in ``ep.config.grasp_style``; returns the final targets (22,).

    Raises:
        InvalidArgumentError: the grasp style is unresolved (None).
    """
    style = ep.config.grasp_style
    if style is None:
        raise InvalidArgumentError("the episode's grasp_style is None; resolve it with "
                                   "Protocol.configure before executing")
    place_hand(ep)
    if style == "scripted":
        ep.watch_approach()
    return ep.run(FORMATIONS[style])


def form_grasp(physics: Physics, q: np.ndarray, forces: np.ndarray, config: ExecutionConfig,
               runner: PhaseRunner, record: GraspRecord,
               pregrasp: np.ndarray | None = None) -> np.ndarray:
    """Form the grasp of ``q`` (22,) with ``forces`` (3, 3) N from ``pregrasp`` (22,) or the
    default, in ``config.grasp_style`` (None = ``"scripted"``), filling ``record``; returns the
    final actuator targets (22,). ``config`` must have its preset's defaults filled
    (:meth:`ExecutionConfig.for_preset`)."""
    config = config if config.grasp_style else replace(config, grasp_style="scripted")
    ep = Episode(physics, np.asarray(q, float), np.asarray(forces, float), pregrasp, config,
                 runner, record)
    return form(ep)


__all__ = ["FORMATIONS", "form", "form_grasp", "place_hand"]
