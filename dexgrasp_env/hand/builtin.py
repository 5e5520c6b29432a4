"""The built-in hand model: the project's Allegro-on-wrist MJCF shipped in ``dexgrasp_env.assets``."""

from __future__ import annotations

import importlib.resources
from pathlib import Path

import mujoco

from dexgrasp_env.errors import AssetError


def builtin_hand_xml_path() -> Path:
    """Path of the built-in Allegro-on-wrist MJCF shipped in ``dexgrasp_env.assets``."""
    path = Path(str(importlib.resources.files("dexgrasp_env.assets") / "hand" / "allegro_right.xml"))
    if not path.is_file():
        raise AssetError(f"built-in hand model missing at {path}; reinstall dexgrasp")
    return path


def builtin_hand_spec() -> mujoco.MjSpec:
    """A fresh, editable ``MjSpec`` of the built-in hand on its wrist (root body ``wrist_mount``)."""
    return mujoco.MjSpec.from_file(str(builtin_hand_xml_path()))


__all__ = ["builtin_hand_spec", "builtin_hand_xml_path"]
