"""The paper's protocol: after the grasp, lift the wrist to ``lift_height`` above the table and
hold. Success: the object rose with the hand (by at least ``lift_ratio`` of the wrist's rise),
it is off the table, and all three planned fingertips (th, ff, mf) still touch it."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.phases import PhaseRunner
from dexgrasp_env.sim.physics import Physics

MIN_RISE = 0.05
"""The wrist rises at least this much (m) even when planned above ``lift_height``."""


def run_lift(physics: Physics, targets: np.ndarray, config: ExecutionConfig,
             runner: PhaseRunner, object_start: np.ndarray,
             monitor: Callable[[], None] | None = None) -> dict:
    """Lift and hold from the formed grasp; ``targets`` (nq,) are the squeezed actuator targets,
    ``object_start`` (3,) the object position before execution (m); ``monitor`` is called after
    every control period of the lift and the hold (it may raise to abandon the episode).
    Returns the info terms."""
    wrist_z_axis = physics.index.hand_qpos[2]
    wrist_start = float(physics.data.qpos[wrist_z_axis])
    obj_before_lift = physics.object_pose()[0]
    lifted = np.array(targets, float)
    z_max = physics.model.jnt_range[physics.index.hand_joints[2], 1]
    lifted[2] = min(max(config.lift_height, targets[2] + MIN_RISE), z_max)
    runner.ramp("lift", targets, lifted, config.lift_time, monitor)
    runner.hold("hold", config.hold_time, monitor)
    obj_end = physics.object_pose()[0]
    wrist_rise = float(physics.data.qpos[wrist_z_axis]) - wrist_start
    rise = float(obj_end[2] - object_start[2])
    slip = (obj_end - obj_before_lift) - np.array([0.0, 0.0, wrist_rise])
    contacts = physics.finger_object_contacts()
    finger_contact = {f: contacts[f] for f in physics.hand.grasp_fingers}
    success = (wrist_rise > 0 and rise >= config.lift_ratio * wrist_rise
               and not physics.object_table_contact() and all(finger_contact.values()))
    return {"is_success": bool(success), "lift_height": rise, "wrist_rise": wrist_rise,
            "object_displacement": float(np.linalg.norm(slip)), "finger_contact": finger_contact}


__all__ = ["run_lift"]
