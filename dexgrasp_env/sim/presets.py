"""Named physics presets: simulator options, contact parameters and finger servos of a scene.

``default`` is the project's own setting, measured to lift real masses with realistic pad friction
(docs/physics.md): 2 ms step, ``implicitfast``, elliptic cones, impratio 10, condim 4,
friction 1 / 0.01 / 1e-4, stiff contacts (solref 0.005 1, solimp 0.95 0.99 0.001 0.5 2), margin 0,
and compliant fingertip pads (solref -300 -400, solimp 0.9 0.95 0.001 0.5 2, priority 1; they sink
3-7 mm under a squeeze, as the paper's pad band). Finger servos as in the hand model (kp 10,
damping 0.3).

``dexgraspbench`` reproduces DexGraspBench's evaluator (main 1e7a5a6, ``src/util/hand_util.py``)
so the same grasps can be compared with its numbers: 4 ms step, ``implicitfast``, elliptic cones,
impratio 10, ``noslip_iterations`` 2, friction 0.6 / 0.02 with condim 4 on every geom; every
hand geom (pads included, no priority) solimp (0.5, 0.99, 1e-4, 0.5, 2) and solref (0.005, 1),
every other geom MuJoCo's defaults (solref 0.02 1, solimp 0.9 0.95 0.001 0.5 2); finger position
servos kp 5 N m / rad and finger joint damping 0.1 N m s / rad; the hand root welded to a mocap
body as DexGraspBench's (solimp 0.9 0.95 0.001 0.5 2, solref 0.02 1; the wrist joints become a
passive free root, :mod:`dexgrasp_env.sim.mocap_root`), so the hand follows its wrist targets
through that soft weld, not through the stiff wrist servos; finger armature 0, as its fingers
(our hand's 0.001 made the fingers slower than its, so they did not strike the floating object
where its fingers do: docs/certificate.md, "Agreement with DexGraspBench"). Kept from our hand:
the +-0.7 N m finger force range (removing it changes no verdict).

The preset's name is stored in the compiled model (custom text ``dexgrasp_physics``) and read
back with :func:`model_preset`, so execution can follow the preset's protocol conventions.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco

from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.hand import HandSpec, resolve_hand
from dexgrasp_env.hand.spec import N_WRIST
from dexgrasp_env.sim.mocap_root import weld_hand_root

PHYSICS_PRESETS = ("default", "dexgraspbench")
PRESET_TEXT = "dexgrasp_physics"
"""Name of the custom text element that records the preset in the compiled model."""

STIFF_SOLREF = (0.005, 1.0)
STIFF_SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
PAD_SOLREF = (-300.0, -400.0)
PAD_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
MUJOCO_SOLREF = (0.02, 1.0)
MUJOCO_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
DGB_HAND_SOLREF = (0.005, 1.0)
DGB_HAND_SOLIMP = (0.5, 0.99, 1e-4, 0.5, 2.0)
HAND_ROOT = "wrist_mount"


@dataclass(frozen=True)
class _Preset:
    timestep: float  # s
    friction: tuple[float, float, float]  # tangential, torsional (m), rolling (m)
    noslip_iterations: int
    compliant_pads: bool  # pads get PAD_* and priority 1 (else the hand's parameters)
    hand_contact: tuple[tuple[float, ...], tuple[float, ...]]  # solref, solimp of hand geoms
    other_contact: tuple[tuple[float, ...], tuple[float, ...]]  # object, table, floor
    finger_kp: float | None = None  # N m / rad; None = the hand model's
    finger_damping: float | None = None  # N m s / rad; None = the hand model's
    mocap_root: bool = False  # the hand root welded to a mocap body (else the wrist servos)
    finger_armature: float | None = None  # kg m^2; None = the hand model's


_PRESETS = {
    "default": _Preset(0.002, (1.0, 0.01, 1e-4), 0, True, (STIFF_SOLREF, STIFF_SOLIMP),
                       (STIFF_SOLREF, STIFF_SOLIMP)),
    "dexgraspbench": _Preset(0.004, (0.6, 0.02, 1e-4), 2, False,
                             (DGB_HAND_SOLREF, DGB_HAND_SOLIMP), (MUJOCO_SOLREF, MUJOCO_SOLIMP),
                             finger_kp=5.0, finger_damping=0.1, mocap_root=True,
                             finger_armature=0.0),
}


def apply_physics_preset(spec: mujoco.MjSpec, name: str, hand: str | HandSpec | None = None) -> None:
    """Set the options, every geom's contact parameters and the finger servos of ``spec`` for
    preset ``name`` (see the module docstring), and record ``name`` in the model. ``hand``
    (default: the default hand) names the pad geoms and the finger joints.

    Must be called after the hand, arena and object are in the spec (it visits all geoms).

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
    opt.noslip_iterations = preset.noslip_iterations
    hand_spec = resolve_hand(hand)
    bodies = hand_body_names(spec)
    pads = set(hand_spec.tip_geoms)
    for geom in spec.geoms:
        _set_contact(geom, preset, in_hand=geom.parent.name in bodies, is_pad=geom.name in pads)
    _set_finger_servos(spec, preset, hand_spec.joint_names[N_WRIST:])
    if preset.mocap_root:
        weld_hand_root(spec, hand_spec.wrist_joints)
    spec.add_text(name=PRESET_TEXT, data=name)


def hand_body_names(spec: mujoco.MjSpec) -> set[str]:
    """Names of the hand root body and every body below it.

    Membership is decided by name, because spec elements have no identity before compiling:
    ``id()`` of the Python wrappers that ``find_all`` returns is reused once they are freed, and
    a set of them once matched the wrong geoms (the dexgraspbench preset gave the floor and the
    table the hand's stiff contact, and the thumb's distal link and pad MuJoCo's soft default).

    Raises:
        InvalidArgumentError: a body of the hand has no name (it could not be told apart).
    """
    bodies = spec.body(HAND_ROOT).find_all(mujoco.mjtObj.mjOBJ_BODY)
    names = {HAND_ROOT, *(b.name for b in bodies)}
    if "" in names:
        raise InvalidArgumentError(f"every body of the hand under {HAND_ROOT!r} needs a name "
                                   "(the physics preset finds the hand's geoms by body name)")
    return names


def _set_contact(geom: mujoco.MjsGeom, preset: _Preset, *, in_hand: bool, is_pad: bool) -> None:
    geom.condim = 4
    geom.friction = preset.friction
    geom.margin = 0.0
    geom.gap = 0.0
    compliant = is_pad and preset.compliant_pads
    if compliant:
        solref, solimp = PAD_SOLREF, PAD_SOLIMP
    else:
        solref, solimp = preset.hand_contact if in_hand else preset.other_contact
    geom.solref, geom.solimp = solref, solimp
    geom.priority = 1 if compliant else 0


def _set_finger_servos(spec: mujoco.MjSpec, preset: _Preset, finger_joints: tuple[str, ...]) -> None:
    if preset.finger_damping is not None:
        for joint in finger_joints:
            spec.joint(joint).damping = [preset.finger_damping, 0.0, 0.0]
    if preset.finger_armature is not None:  # set before compiling: mj_setConst's weights see it
        for joint in finger_joints:
            spec.joint(joint).armature = preset.finger_armature
    if preset.finger_kp is not None:
        for act in spec.actuators:
            if act.target in finger_joints:
                act.gainprm[0] = preset.finger_kp
                act.biasprm[1] = -preset.finger_kp


def preset_friction(name: str) -> float:
    """Tangential friction coefficient (of the elliptic cone) that preset ``name`` gives every geom."""
    if name not in _PRESETS:
        raise unknown_name("physics preset", name, PHYSICS_PRESETS)
    return float(_PRESETS[name].friction[0])


def preset_finger_kp(name: str) -> float | None:
    """Finger servo stiffness (N m / rad) that preset ``name`` sets, or None (the hand model's)."""
    if name not in _PRESETS:
        raise unknown_name("physics preset", name, PHYSICS_PRESETS)
    return _PRESETS[name].finger_kp


def model_preset(model: mujoco.MjModel) -> str:
    """The physics preset a scene was built with (``"default"`` if the model does not say)."""
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, PRESET_TEXT)
    if i < 0:
        return "default"
    start, size = int(model.text_adr[i]), int(model.text_size[i])
    return bytes(model.text_data[start:start + size]).rstrip(b"\x00").decode()


__all__ = ["PHYSICS_PRESETS", "PRESET_TEXT", "apply_physics_preset", "hand_body_names",
           "model_preset", "preset_finger_kp", "preset_friction"]
