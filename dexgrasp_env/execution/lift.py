"""The paper's protocol, ``lift``: after the grasp, lift the wrist to ``lift_height`` above the
table and hold. Success: the object rose with the hand (by at least ``lift_ratio`` of the
wrist's rise during the lift and hold), it is off the table, and all three planned fingertips
(th, ff, mf) still touch it."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.episode import Episode, Phase, Snapshot
from dexgrasp_env.execution.protocol import Protocol
from dexgrasp_env.sim.physics import Physics

MIN_RISE = 0.05
"""The wrist rises at least this much (m) even when planned above the lift height."""


@dataclass(frozen=True)
class LiftProtocol(Protocol):
    """``lift`` (module docstring); a protocol of the same kind with another name and height
    (e.g. ``LiftProtocol("hold", height=0.25)``) is the recipe of docs/protocols.md.

    Attributes:
        name: the registry name.
        height: m, the wrist's (palm origin's) height above the table at the end of the lift;
            None = ``ExecutionConfig.lift_height`` (0.43 m).
    """

    name: str = "lift"
    height: float | None = None
    on_robot: ClassVar[bool] = True
    default_grasp_style: ClassVar[str | None] = "scripted"

    def __post_init__(self) -> None:
        if self.height is not None and not self.height > 0:
            raise InvalidArgumentError(f"lift height must be > 0 m or None, got {self.height!r}")

    def lift_target(self, physics: Physics, start: np.ndarray,
                    config: ExecutionConfig) -> np.ndarray:
        """The targets (22,) at the end of the lift from ``start`` (22,): the wrist at the
        lift height, at least :data:`MIN_RISE` above ``start``, within the wrist's z range."""
        lifted = np.array(start, float)
        z_max = physics.model.jnt_range[physics.index.hand_joints[2], 1]
        height = config.lift_height if self.height is None else self.height
        lifted[2] = min(max(height, start[2] + MIN_RISE), z_max)
        return lifted

    def _lifted(self, episode: Episode, start: np.ndarray) -> np.ndarray:
        return self.lift_target(episode.physics, start, episode.config)

    def phases(self, config: ExecutionConfig) -> tuple[Phase, ...]:
        """``lift`` (min-jerk, ``lift_time``) to :meth:`lift_target`, then ``hold``."""
        return (Phase("lift", "min_jerk", "lift_time", self._lifted),
                Phase("hold", "hold", "hold_time"))

    def judge(self, physics: Physics, marks: Mapping[str, Snapshot], config: ExecutionConfig,
              notes: Mapping[str, Any]) -> dict[str, Any]:
        """The lift rule (module docstring) on the state after the hold; ``marks`` needs
        ``"start"`` (before anything moved) and ``"lift"`` (the lift's start). Terms:
        ``lift_height`` (m, the object's rise since the start), ``wrist_rise`` (m, since the
        lift's start), ``object_displacement`` (m, the object's slip relative to the wrist
        during lift and hold), ``finger_contact``."""
        at_lift = marks["lift"]
        wrist_rise = float(physics.hand_q()[2]) - float(at_lift.hand_q[2])
        obj_end = physics.object_pose()[0]
        rise = float(obj_end[2] - marks["start"].object_pos[2])
        slip = (obj_end - at_lift.object_pos) - np.array([0.0, 0.0, wrist_rise])
        contacts = physics.finger_object_contacts()
        finger_contact = {f: contacts[f] for f in physics.hand.grasp_fingers}
        success = (wrist_rise > 0 and rise >= config.lift_ratio * wrist_rise
                   and not physics.object_table_contact() and all(finger_contact.values()))
        return {"is_success": bool(success), "lift_height": rise, "wrist_rise": wrist_rise,
                "object_displacement": float(np.linalg.norm(slip)),
                "finger_contact": finger_contact}


LIFT = LiftProtocol()
"""The registered ``lift`` protocol."""

__all__ = ["LIFT", "MIN_RISE", "LiftProtocol"]
