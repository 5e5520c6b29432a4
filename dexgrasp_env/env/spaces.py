"""Observation and action spaces of :class:`dexgrasp_env.env.DexGraspEnv`, and action validation."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from gymnasium import spaces

from dexgrasp_env.errors import InvalidArgumentError

WORKSPACE_LOW = np.array([-1.0, -1.0, -0.1])
"""Lower corner (m, world) of the box every observed point is clipped into (table is |x|,|y| < 0.4)."""
WORKSPACE_HIGH = np.array([1.0, 1.0, 1.0])
MAX_CONTACT_FORCE = 50.0
"""Bound (N) of each component of the planned contact forces in the action."""


def observation_space(n_points: int, limits: np.ndarray) -> spaces.Dict:
    """``{"point_cloud": (n_points, 3) world m, "hand_q": (nq,) joint values}``, float32."""
    low = np.broadcast_to(WORKSPACE_LOW, (n_points, 3)).astype(np.float32)
    high = np.broadcast_to(WORKSPACE_HIGH, (n_points, 3)).astype(np.float32)
    return spaces.Dict(
        {
            "point_cloud": spaces.Box(low, high, dtype=np.float32),
            "hand_q": spaces.Box(
                limits[:, 0].astype(np.float32),
                limits[:, 1].astype(np.float32),
                dtype=np.float32,
            ),
        }
    )


def action_space(limits: np.ndarray) -> spaces.Dict:
    """``{"q": (nq,) and "pregrasp_q": (nq,) within the joint limits, "contact_forces": (3, 3)
    N in [-50, 50]}``, float32. ``pregrasp_q`` may be left out of an action (the default
    pre-grasp is used)."""
    def joints() -> spaces.Box:
        return spaces.Box(limits[:, 0].astype(np.float32), limits[:, 1].astype(np.float32),
                          dtype=np.float32)

    return spaces.Dict(
        {
            "q": joints(),
            "contact_forces": spaces.Box(
                -MAX_CONTACT_FORCE, MAX_CONTACT_FORCE, shape=(3, 3), dtype=np.float32
            ),
            "pregrasp_q": joints(),
        }
    )


def _field(
    action: Mapping[str, object], key: str, shape: tuple[int, ...]
) -> np.ndarray:
    if key not in action:
        raise InvalidArgumentError(
            f"action is missing {key!r}; expected keys 'q' (nq,), 'contact_forces' (3, 3) "
            f"and optionally 'pregrasp_q' (nq,)"
        )
    arr = np.array(action[key], dtype=np.float64)
    if arr.shape != shape:
        raise InvalidArgumentError(
            f"action[{key!r}] must have shape {shape}, got {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise InvalidArgumentError(
            f"action[{key!r}] must be finite, got {arr.tolist()}"
        )
    return arr


def parse_action(action: object, nq: int) -> tuple[np.ndarray, np.ndarray, bool, np.ndarray | None]:
    """Validate an env action of a hand with ``nq`` joints; returns ``q`` (nq,), forces (3, 3) N,
    whether forces were clipped, and ``pregrasp_q`` (nq,) or None when the action has no such key.

    Values outside the joint limits are accepted here for ``q`` and ``pregrasp_q`` (execution
    clips them); the contact forces are clipped to +-``MAX_CONTACT_FORCE`` per component.

    Raises:
        InvalidArgumentError: not a mapping, missing key, wrong shape, or a non-finite value.
    """
    if not isinstance(action, Mapping):
        raise InvalidArgumentError(
            f"action must be a dict with 'q' and 'contact_forces', got {type(action).__name__}"
        )
    q = _field(action, "q", (nq,))
    forces = _field(action, "contact_forces", (3, 3))
    pregrasp = _field(action, "pregrasp_q", (nq,)) if "pregrasp_q" in action else None
    clipped = np.clip(forces, -MAX_CONTACT_FORCE, MAX_CONTACT_FORCE)
    return q, clipped, bool(np.any(clipped != forces)), pregrasp


def clip_points(points: np.ndarray) -> np.ndarray:
    """(N, 3) float32 copy of ``points`` clipped into the observation workspace box."""
    return np.clip(points, WORKSPACE_LOW, WORKSPACE_HIGH).astype(np.float32)


__all__ = [
    "MAX_CONTACT_FORCE",
    "WORKSPACE_HIGH",
    "WORKSPACE_LOW",
    "action_space",
    "clip_points",
    "observation_space",
    "parse_action",
]
