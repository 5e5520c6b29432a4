"""What a robot observes and is commanded, in LeRobot's style: flat dicts of named arrays, with
``*_FEATURES`` tables that describe every key (shape, unit, frame).

An action is the hand's 16 finger joint targets and the wrist (palm frame) pose in the robot base
frame. :func:`action_from_q` and :func:`q_from_action` convert between an action and the design's
22-entry ``q`` (world frame), through ``T_base_world`` (:mod:`dexgrasp_agents.robot.frames`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from dexgrasp_agents.robot.frames import pose_to_transform, transform_to_pose
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand.layout import FINGER_JOINTS, NQ
from dexgrasp_env.hand.pose import palm_pose_from_q, q_wrist_from_palm_pose

ACTION_FEATURES: dict[str, dict] = {
    "hand_joints": {"shape": (16,), "unit": "rad",
                    "names": FINGER_JOINTS, "meaning": "finger joint position targets"},
    "wrist_position": {"shape": (3,), "unit": "m", "frame": "base",
                       "meaning": "palm frame origin target"},
    "wrist_quaternion": {"shape": (4,), "unit": "w, x, y, z", "frame": "base",
                         "meaning": "palm frame orientation target"},
}
"""The keys of an action (``Robot.send_action``) and what each holds."""

STATE_FEATURES: dict[str, dict] = {
    "hand_joints": {"shape": (16,), "unit": "rad", "names": FINGER_JOINTS,
                    "meaning": "measured finger joint positions"},
    "wrist_position": {"shape": (3,), "unit": "m", "frame": "base",
                       "meaning": "measured palm frame origin"},
    "wrist_quaternion": {"shape": (4,), "unit": "w, x, y, z", "frame": "base",
                         "meaning": "measured palm frame orientation"},
}
"""The keys of ``Robot.read_state`` (the proprioceptive part of an observation)."""

CLOUD_FEATURE: dict[str, dict] = {
    "point_cloud": {"shape": (None, 3), "unit": "m", "frame": "base",
                    "meaning": "fused depth-camera cloud (object, table, whatever the cameras "
                               "see inside their crop), before segmentation"},
}


def validate_action(action: Mapping[str, object]) -> dict[str, np.ndarray]:
    """A float copy of ``action`` with exactly the :data:`ACTION_FEATURES` keys, finite, the
    quaternion normalised.

    Raises:
        InvalidArgumentError: a missing or unknown key, a wrong shape, NaN/inf, a zero quaternion.
    """
    missing = sorted(set(ACTION_FEATURES) - set(action))
    extra = sorted(set(action) - set(ACTION_FEATURES))
    if missing or extra:
        raise InvalidArgumentError(f"action keys must be {sorted(ACTION_FEATURES)}; missing "
                                   f"{missing}, unknown {extra}")
    out = {}
    for key, spec in ACTION_FEATURES.items():
        arr = np.array(action[key], dtype=float)
        if arr.shape != spec["shape"] or not np.all(np.isfinite(arr)):
            raise InvalidArgumentError(f"action[{key!r}] must be a finite array of shape "
                                       f"{spec['shape']}, got {arr.shape}: {arr.tolist()}")
        out[key] = arr
    norm = float(np.linalg.norm(out["wrist_quaternion"]))
    if norm < 1e-9:
        raise InvalidArgumentError("action['wrist_quaternion'] is zero; expected a unit "
                                   "quaternion (w, x, y, z)")
    out["wrist_quaternion"] = out["wrist_quaternion"] / norm
    return out


def action_from_q(q: np.ndarray, t_base_world: np.ndarray) -> dict[str, np.ndarray]:
    """The action of a hand configuration ``q`` (22,) in the world: its finger joints and its
    palm pose mapped into the base frame by ``t_base_world`` (4, 4)."""
    q = np.asarray(q, float)
    if q.shape != (NQ,):
        raise InvalidArgumentError(f"q must have shape ({NQ},), got {q.shape}")
    pos, quat = palm_pose_from_q(q)
    pos_b, quat_b = transform_to_pose(t_base_world @ pose_to_transform(pos, quat))
    return {"hand_joints": q[6:].copy(), "wrist_position": pos_b, "wrist_quaternion": quat_b}


def q_from_action(action: Mapping[str, np.ndarray], t_world_base: np.ndarray,
                  reference: np.ndarray | None = None) -> np.ndarray:
    """The world-frame ``q`` (22,) of an action (or a state with the same keys); the inverse of
    :func:`action_from_q` given ``t_world_base`` = inverse of ``t_base_world``.

    A rotation has two (yaw, pitch, roll) triples (and their 2 pi shifts); with ``reference``
    (22,) given, the one nearest ``reference[3:6]`` is returned, so a streamed wrist never
    swings the long way round."""
    t = t_world_base @ pose_to_transform(action["wrist_position"], action["wrist_quaternion"])
    q = np.empty(NQ)
    q[:6] = q_wrist_from_palm_pose(t[:3, 3], t[:3, :3])
    if reference is not None:
        q[3:6] = nearest_wrist_angles(q[3:6], np.asarray(reference, float)[3:6])
    q[6:] = np.asarray(action["hand_joints"], float)
    return q


def nearest_wrist_angles(angles: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Of the equivalent triples of ``angles`` (yaw, pitch, roll) (3,) rad, i.e. itself and
    (yaw + pi, pi - pitch, roll + pi), each shifted by multiples of 2 pi, the one nearest
    ``reference`` (3,)."""
    y, p, r = np.asarray(angles, float)
    best, best_d = None, np.inf
    for cand in (np.array([y, p, r]), np.array([y + np.pi, np.pi - p, r + np.pi])):
        cand = reference + (cand - reference + np.pi) % (2 * np.pi) - np.pi
        d = float(np.abs(cand - reference).sum())
        if d < best_d:
            best, best_d = cand, d
    return best


__all__ = ["ACTION_FEATURES", "CLOUD_FEATURE", "STATE_FEATURES", "action_from_q",
           "nearest_wrist_angles", "q_from_action", "validate_action"]
