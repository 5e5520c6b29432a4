"""Where the hand model comes from: the built-in MJCF in ``assets/`` (default) or MuJoCo Menagerie.

The built-in model (``assets/hand/allegro_right.xml``) already carries the 6-DoF wrist, so its joint
vector is the design's 22-entry ``q``. Both the simulator (:mod:`dexgrasp_env.sim.scene`) and the
kinematics (:mod:`dexgrasp_env.kinematics`) read the same file, so FK agrees with MuJoCo by
construction.
"""

from __future__ import annotations

import mujoco
import numpy as np

from dexgrasp_env.errors import unknown_name
from dexgrasp_env.hand.builtin import builtin_hand_spec, builtin_hand_xml_path
from dexgrasp_env.hand.layout import JOINT_NAMES, NQ
from dexgrasp_env.hand.menagerie import menagerie_hand_spec

HAND_SOURCES = ("builtin", "menagerie")


def hand_spec(source: str = "builtin") -> mujoco.MjSpec:
    """A fresh, editable ``MjSpec`` of the hand on its wrist (root body ``wrist_mount``).

    Args:
        source: ``"builtin"`` (the project's MJCF) or ``"menagerie"`` (the official
            ``wonik_allegro`` model, needs the optional ``mujoco-menagerie`` package and network
            on first use; see :mod:`dexgrasp_env.hand.menagerie`).
    """
    if source == "builtin":
        return builtin_hand_spec()
    if source == "menagerie":
        return menagerie_hand_spec()
    raise unknown_name("hand source", source, HAND_SOURCES)


def joint_limits(model: mujoco.MjModel | None = None) -> np.ndarray:
    """Joint limits (22, 2) [lower, upper] in ``q`` order (m for slides, rad for hinges)."""
    if model is None:
        model = hand_spec("builtin").compile()
    limits = np.empty((NQ, 2))
    for i, name in enumerate(JOINT_NAMES):
        limits[i] = model.joint(name).range
    return limits


__all__ = ["HAND_SOURCES", "builtin_hand_xml_path", "hand_spec", "joint_limits"]
