"""dexgrasp_env: the simulated world of dexgrasp (Allegro hand, objects, physics, grasp mechanics).

Importing this package registers the Gymnasium environment ``DexGrasp-v0``
(``gym.make("DexGrasp-v0", object_name="sugar_box")``; see :class:`dexgrasp_env.env.DexGraspEnv`).
``DexGraspEnv``, ``list_objects``, ``load_object``, the hand registry's ``list_hands`` and
``get_hand`` (``gym.make("DexGrasp-v0", hand="leap")``) and the protocol registry's
``list_protocols``, ``get_protocol``, ``register_protocol`` and ``registered_protocol``
(:mod:`dexgrasp_env.execution.registry`) are imported on first use, so that
``import dexgrasp_env`` stays light.
"""

from __future__ import annotations

import os
import sys
from typing import Any


def _headless_gl_default() -> None:
    """On Linux without a display, default MuJoCo to EGL (headless) rendering.

    The choice must be made before ``mujoco`` is first imported. A user's own ``MUJOCO_GL`` is
    never overridden, and macOS and Windows (where MuJoCo rejects ``egl``) are left alone.
    """
    headless = not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    if sys.platform.startswith("linux") and headless and "MUJOCO_GL" not in os.environ:
        os.environ["MUJOCO_GL"] = "egl"


_headless_gl_default()

from gymnasium.envs.registration import register  # noqa: E402

from dexgrasp_env.errors import DexGraspError  # noqa: E402
from dexgrasp_env.plan import Certificate, GraspPlan  # noqa: E402

register(id="DexGrasp-v0", entry_point="dexgrasp_env.env:DexGraspEnv")

_LAZY = {
    "DexGraspEnv": ("dexgrasp_env.env", "DexGraspEnv"),
    "get_hand": ("dexgrasp_env.hand", "get_hand"),
    "list_hands": ("dexgrasp_env.hand", "list_hands"),
    "list_objects": ("dexgrasp_env.objects", "list_objects"),
    "load_object": ("dexgrasp_env.objects", "load_object"),
    "list_protocols": ("dexgrasp_env.execution", "list_protocols"),
    "get_protocol": ("dexgrasp_env.execution", "get_protocol"),
    "register_protocol": ("dexgrasp_env.execution", "register_protocol"),
    "registered_protocol": ("dexgrasp_env.execution", "registered_protocol"),
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        return getattr(importlib.import_module(module), attr)
    raise AttributeError(f"module 'dexgrasp_env' has no attribute {name!r}")


__all__ = ["Certificate", "DexGraspEnv", "DexGraspError", "GraspPlan", "get_hand", "get_protocol",
           "list_hands", "list_objects", "list_protocols", "load_object", "register_protocol",
           "registered_protocol"]
