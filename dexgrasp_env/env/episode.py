"""Episode helpers of :class:`dexgrasp_env.env.DexGraspEnv`: parking, settling, reward and info."""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from dexgrasp_env.hand.park import PARK_WRIST, park_q

if TYPE_CHECKING:
    from dexgrasp_env.env.placement import Placement
    from dexgrasp_env.sim.physics import Physics

NONDETERMINISTIC_KEYS = ("wall_time",)
"""``execute_plan`` info keys that measure wall-clock time (kept out of the env's info)."""


def settle(
    physics: Physics, park: np.ndarray, placement: Placement, duration: float
) -> None:
    """Park the hand, place the object and simulate ``duration`` s so it comes to rest."""
    physics.set_hand_q(park)
    physics.set_object_pose(placement.position, placement.quat)
    steps = round(duration / physics.model.opt.timestep)
    if steps > 0:
        mujoco.mj_step(physics.model, physics.data, nstep=steps)
    mujoco.mj_forward(physics.model, physics.data)


def reward_terms(raw: Mapping[str, Any]) -> dict[str, float]:
    """The reward terms of one executed plan: ``{"success": 1.0 or 0.0}`` (sum = reward)."""
    return {"success": 1.0 if bool(raw["is_success"]) else 0.0}


def deterministic_info(raw: Mapping[str, Any]) -> dict[str, Any]:
    """A deep copy of ``execute_plan``'s info without its wall-clock entries."""
    return {
        k: copy.deepcopy(v) for k, v in raw.items() if k not in NONDETERMINISTIC_KEYS
    }


__all__ = [
    "NONDETERMINISTIC_KEYS",
    "PARK_WRIST",
    "deterministic_info",
    "park_q",
    "reward_terms",
    "settle",
]
