"""Where a hand's MuJoCo model comes from, by hand: its registered :class:`HandSpec`.

The built-in Allegro model (``assets/hand/allegro_right.xml``) and every hand folder carry the
6-DoF wrist, so a model's joint vector is the hand's ``q``. The simulator
(:mod:`dexgrasp_env.sim.scene`) and the kinematics (:mod:`dexgrasp_env.kinematics`) read the same
MJCF, so FK agrees with MuJoCo by construction.
"""

from __future__ import annotations

import mujoco
import numpy as np

from dexgrasp_env.hand.builtin import builtin_hand_xml_path
from dexgrasp_env.hand.catalog import resolve_hand
from dexgrasp_env.hand.spec import HandSpec


def hand_mjspec(hand: str | HandSpec | None = None) -> mujoco.MjSpec:
    """A fresh, editable ``MjSpec`` of ``hand`` (a registered name, alias or spec; None: the
    default hand) on its wrist (root body ``wrist_mount``).

    Raises:
        UnknownNameError: an unknown hand name (lists the registered ones).
        AssetError: an optional model (``menagerie``) that cannot be fetched.
    """
    return resolve_hand(hand).mjspec()


def joint_limits(model: mujoco.MjModel | None = None,
                 hand: str | HandSpec | None = None) -> np.ndarray:
    """Joint limits (nq, 2) [lower, upper] of ``hand``'s joints in ``q`` order (m for slides,
    rad for hinges), read from ``model`` (default: the hand's own model)."""
    spec = resolve_hand(hand)
    if model is None:
        model = spec.mjspec().compile()
    limits = np.empty((spec.nq, 2))
    for i, name in enumerate(spec.joint_names):
        limits[i] = model.joint(name).range
    return limits


__all__ = ["builtin_hand_xml_path", "hand_mjspec", "joint_limits"]
