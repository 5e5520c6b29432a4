"""Whether an explicitly placed object came to rest where it was put.

``reset(options={"object_pose": pose})`` places the object exactly there and lets it settle. A
pose below the table top or in the air does not stay put (the object falls through the table or
drops onto it), and every later measurement would be taken from somewhere else; such a pose is
refused, naming it, instead of counting as an ordinary failed episode.
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.rotations import quat_angle

SETTLE_POSITION_TOLERANCE = 0.01
"""m: the largest drift of the object's centre of mass while settling that still counts as at rest
(dataset rest poses drift well under 1 mm)."""
SETTLE_ROTATION_TOLERANCE = np.deg2rad(10.0)
"""rad: the largest turn of the object while settling that still counts as at rest."""


def check_settled(placed: tuple[np.ndarray, np.ndarray], settled: tuple[np.ndarray, np.ndarray],
                  settle_time: float) -> None:
    """Raise unless the object settled at the pose it was placed at.

    Args:
        placed: position (3,) m and quaternion (4,) (w, x, y, z) given as ``object_pose``.
        settled: the same after ``settle_time`` s of simulation (world frame).

    Raises:
        InvalidArgumentError: naming the pose, how far it moved and the tolerances.
    """
    moved = float(np.linalg.norm(np.asarray(settled[0]) - np.asarray(placed[0])))
    turned = float(quat_angle(np.asarray(placed[1]), np.asarray(settled[1])))
    if moved <= SETTLE_POSITION_TOLERANCE and turned <= SETTLE_ROTATION_TOLERANCE:
        return
    pose = np.round(np.r_[placed[0], placed[1]], 5).tolist()
    raise InvalidArgumentError(
        f"reset option object_pose {pose} does not settle on the table: in {settle_time:g} s the "
        f"object moved {moved * 1000:.1f} mm and turned {np.rad2deg(turned):.1f} deg (at rest: "
        f"at most {SETTLE_POSITION_TOLERANCE * 1000:.0f} mm and "
        f"{np.rad2deg(SETTLE_ROTATION_TOLERANCE):.0f} deg); give a pose resting on the table top "
        "(z = 0), e.g. one of dexgrasp_env.objects.rest_poses(asset)")


__all__ = ["SETTLE_POSITION_TOLERANCE", "SETTLE_ROTATION_TOLERANCE", "check_settled"]
