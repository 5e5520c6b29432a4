"""Whether an object model rests on the table as the object was seen resting.

The observed object was at rest when the cameras looked at it, so a model of it must rest too: a
model that rolls or turns over when simulated alone is a different object, and every grasp formed
on it in the certificate's simulation fails, however well it would hold the real one. The check
releases the model at its pose on the table of ``DexGrasp-v0``'s scene with the hand parked, as
the environment's reset and the certificate's capacity probe do, and measures how far it went.
The tolerances are the environment's own for "came to rest where it was put"
(:data:`~dexgrasp_env.env.resting.SETTLE_POSITION_TOLERANCE`, ``..._ROTATION_TOLERANCE``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import mujoco
import numpy as np

from dexgrasp_env.env.resting import SETTLE_POSITION_TOLERANCE, SETTLE_ROTATION_TOLERANCE
from dexgrasp_env.hand import joint_limits
from dexgrasp_env.hand.park import park_q
from dexgrasp_env.objects import ObjectAsset
from dexgrasp_env.rotations import quat_angle
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.sim.scene import build_scene

REST_TIME = 0.5
"""s simulated: the environment's default ``settle_time`` and the capacity probe's settle."""
REST_MASS = 0.1
"""kg the model has while it rests: a uniform solid's motion under gravity alone does not depend
on its mass, and a fixed one keeps the scene valid whatever mass was stated."""


@dataclass(frozen=True)
class RestMotion:
    """How a model moved when released at its pose on the table.

    Attributes:
        moved: displacement of its centre of mass (m).
        turned: rotation angle (rad).
    """

    moved: float
    turned: float

    @property
    def rests(self) -> bool:
        """True when it stayed where it was put (the environment's settle tolerances)."""
        return self.moved <= SETTLE_POSITION_TOLERANCE and self.turned <= SETTLE_ROTATION_TOLERANCE

    def worse_than(self, other: RestMotion) -> bool:
        """True when this motion is larger than ``other``'s, each term relative to its tolerance."""
        return self._score() > other._score()

    def _score(self) -> float:
        return max(self.moved / SETTLE_POSITION_TOLERANCE, self.turned / SETTLE_ROTATION_TOLERANCE)


def rest_motion(asset: ObjectAsset, pose: np.ndarray, duration: float = REST_TIME) -> RestMotion:
    """Release ``asset`` at ``pose`` (7,) (position m + quaternion w, x, y, z, world) on the table,
    hand parked, and return how it moved in ``duration`` s (a non-finite state counts as gone)."""
    scale = REST_MASS / float(asset.mass)
    model = build_scene(replace(asset, mass=REST_MASS, inertia=np.asarray(asset.inertia) * scale))
    physics = Physics(model)
    physics.set_hand_q(park_q(joint_limits(model)))
    physics.set_object_pose(pose[:3], pose[3:])
    mujoco.mj_step(model, physics.data, nstep=max(1, round(duration / model.opt.timestep)))
    position, quat = physics.object_pose()
    if not (np.all(np.isfinite(position)) and np.all(np.isfinite(quat))):
        return RestMotion(moved=float("inf"), turned=float("inf"))
    return RestMotion(moved=float(np.linalg.norm(np.asarray(position) - pose[:3])),
                      turned=float(quat_angle(np.asarray(pose[3:]), np.asarray(quat))))


__all__ = ["REST_MASS", "REST_TIME", "RestMotion", "rest_motion"]
