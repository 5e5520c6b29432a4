"""Named physics presets: simulator options and contact parameters applied to a scene ``MjSpec``.

``default`` is the project's own setting, measured to lift real masses with realistic pad friction
(docs/physics.md): 2 ms step, ``implicitfast``, elliptic cones, impratio 10, condim 4,
friction 1 / 0.01 / 1e-4, stiff contacts (solref 0.005 1, solimp 0.95 0.99 0.001 0.5 2), margin 0,
and compliant fingertip pads (solref -300 -400, solimp 0.9 0.95 0.001 0.5 2, priority 1; they sink
3-7 mm under a squeeze, as the paper's pad band).

``dexgraspbench`` reproduces DexGraspBench's evaluator options so the same grasps can be compared
with its numbers: 4 ms step, ``implicitfast``, elliptic cones, impratio 10, friction 0.6 tangential
and 0.02 torsional on every geom (pads included). Contact softness stays as in ``default``.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco

from dexgrasp_env.errors import unknown_name
from dexgrasp_env.hand.layout import TIP_GEOMS

PHYSICS_PRESETS = ("default", "dexgraspbench")


@dataclass(frozen=True)
class _Preset:
    timestep: float  # s
    friction: tuple[float, float, float]  # tangential, torsional (m), rolling (m)


_PRESETS = {
    "default": _Preset(timestep=0.002, friction=(1.0, 0.01, 1e-4)),
    "dexgraspbench": _Preset(timestep=0.004, friction=(0.6, 0.02, 1e-4)),
}

STIFF_SOLREF = (0.005, 1.0)
STIFF_SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
PAD_SOLREF = (-300.0, -400.0)
PAD_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)


def apply_physics_preset(spec: mujoco.MjSpec, name: str) -> None:
    """Set the options and the contact parameters of every geom of ``spec`` for preset ``name``.

    Must be called after the hand, arena and object are in the spec (it visits all geoms).
    Pads (``TIP_GEOMS``) get the compliant parameters and priority 1 so that their friction
    and softness govern pad contacts; every other geom gets the stiff parameters.

    Raises:
        UnknownNameError: ``name`` is not in :data:`PHYSICS_PRESETS`.
    """
    if name not in _PRESETS:
        raise unknown_name("physics preset", name, PHYSICS_PRESETS)
    preset = _PRESETS[name]
    opt = spec.option
    opt.timestep = preset.timestep
    opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    opt.impratio = 10.0
    for geom in spec.geoms:
        _set_contact(geom, preset, is_pad=geom.name in TIP_GEOMS)


def _set_contact(geom: mujoco.MjsGeom, preset: _Preset, *, is_pad: bool) -> None:
    geom.condim = 4
    geom.friction = preset.friction
    geom.margin = 0.0
    geom.gap = 0.0
    geom.solref = PAD_SOLREF if is_pad else STIFF_SOLREF
    geom.solimp = PAD_SOLIMP if is_pad else STIFF_SOLIMP
    geom.priority = 1 if is_pad else 0


__all__ = ["PHYSICS_PRESETS", "apply_physics_preset"]
