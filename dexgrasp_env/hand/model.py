"""Where the hand model comes from: the built-in MJCF in ``assets/`` (default) or MuJoCo Menagerie.

The built-in model (``assets/hand/allegro_right.xml``) already carries the 6-DoF wrist, so its joint
vector is the design's 22-entry ``q``. Both the simulator (:mod:`dexgrasp_env.sim.scene`) and the
kinematics (:mod:`dexgrasp_env.kinematics`) read the same file, so FK agrees with MuJoCo by
construction.
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path

import mujoco
import numpy as np

from dexgrasp_env.errors import AssetError, unknown_name
from dexgrasp_env.hand.layout import JOINT_NAMES, NQ

HAND_SOURCES = ("builtin", "menagerie")


def builtin_hand_xml_path() -> Path:
    """Path of the built-in Allegro-on-wrist MJCF shipped in ``dexgrasp_env.assets``."""
    path = Path(str(importlib.resources.files("dexgrasp_env.assets") / "hand" / "allegro_right.xml"))
    if not path.is_file():
        raise AssetError(f"built-in hand model missing at {path}; reinstall dexgrasp")
    return path


def hand_spec(source: str = "builtin") -> mujoco.MjSpec:
    """A fresh, editable ``MjSpec`` of the hand on its wrist (root body ``wrist_mount``).

    Args:
        source: ``"builtin"`` (the project's MJCF) or ``"menagerie"`` (the official
            ``wonik_allegro`` model, needs the optional ``mujoco-menagerie`` package and network
            on first use; see :mod:`dexgrasp_env.hand.menagerie`).
    """
    if source == "builtin":
        return mujoco.MjSpec.from_file(str(builtin_hand_xml_path()))
    if source == "menagerie":
        from dexgrasp_env.hand.menagerie import menagerie_hand_spec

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
