"""dexgrasp_env: the simulated world of dexgrasp (Allegro hand, objects, physics, grasp mechanics).

Importing this package registers the Gymnasium environment ``DexGrasp-v0``.
"""

from __future__ import annotations

import os

# Headless rendering needs EGL, and the choice must be made before mujoco is first imported.
os.environ.setdefault("MUJOCO_GL", "egl")

from dexgrasp_env.errors import DexGraspError  # noqa: E402
from dexgrasp_env.plan import Certificate, GraspPlan  # noqa: E402

__all__ = ["Certificate", "DexGraspError", "GraspPlan"]
