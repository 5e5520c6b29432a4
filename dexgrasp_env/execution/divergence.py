"""Divergence: MuJoCo's own warnings, read after every control period of an execution.

When MuJoCo meets a non-finite or huge acceleration (``BADQACC``), velocity (``BADQVEL``),
position (``BADQPOS``) or control (``BADCTRL``) it resets ``MjData`` itself and counts a warning
in ``data.warning``; ``qpos`` then looks finite and the episode would otherwise be measured from
the reset state (a displacement of 4.83e5 m was once reported). An execution that raised any of
them, or whose ``qpos`` / ``qvel`` is no longer finite, is *diverged*: it ends early and is never
a measurement (``info["diverged"]``, ``info["warnings"]``).
"""

from __future__ import annotations

import mujoco
import numpy as np

from dexgrasp_env.errors import SimulationError

DIVERGENCE_WARNINGS = ("BADQACC", "BADQVEL", "BADQPOS", "BADCTRL")
"""The ``mjtWarning`` names (without ``mjWARN_``) that make an execution diverged."""
NONFINITE_STATE = "NONFINITE_STATE"
"""Reported in ``info["warnings"]`` when qpos or qvel holds NaN/inf without a MuJoCo warning."""
_IDS = tuple(int(getattr(mujoco.mjtWarning, f"mjWARN_{name}")) for name in DIVERGENCE_WARNINGS)


class Diverged(SimulationError):
    """The simulation diverged during phase ``phase``; ``warnings`` lists what fired."""

    def __init__(self, phase: str, warnings: list[str], step: int) -> None:
        super().__init__(f"simulation diverged in phase {phase!r} at step {step}: {warnings}")
        self.phase = phase
        self.warnings = warnings
        self.step = step


def clear_warnings(data: mujoco.MjData) -> None:
    """Zero the counters of :data:`DIVERGENCE_WARNINGS` (done at the start of an execution)."""
    for i in _IDS:
        data.warning[i].number = 0


def fired_warnings(data: mujoco.MjData) -> list[str]:
    """Names of the divergence warnings counted since :func:`clear_warnings`, plus
    :data:`NONFINITE_STATE` if qpos or qvel is not finite; empty when the state is sound."""
    fired = [name for name, i in zip(DIVERGENCE_WARNINGS, _IDS) if data.warning[i].number > 0]
    if not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
        fired.append(NONFINITE_STATE)
    return fired


__all__ = ["DIVERGENCE_WARNINGS", "NONFINITE_STATE", "Diverged", "clear_warnings", "fired_warnings"]
