"""The official MuJoCo Menagerie Allegro right hand, mounted on the project's 6-DoF wrist.

Optional: needs ``pip install 'dexgrasp[menagerie]'`` and network access the first time (the
``mujoco-menagerie`` package downloads models at run time and raises ``DownloadError`` offline).
The result has the same joint names (``ffj0``..``thj3``), the same wrist joints, actuators named
after their joints and the same pad sites as the built-in model, so every other module works with
either source.
"""

from __future__ import annotations

import mujoco
import numpy as np

from dexgrasp_env.errors import AssetError
from dexgrasp_env.hand.builtin import builtin_hand_spec
from dexgrasp_env.hand.layout import FINGER_JOINTS, FINGERS, WRIST_JOINTS



def menagerie_hand_spec() -> mujoco.MjSpec:
    """The menagerie ``wonik_allegro/right_hand.xml`` on our wrist; raises AssetError if unavailable."""
    try:
        import mujoco_menagerie
    except ImportError as err:
        raise AssetError(
            "hand='menagerie' needs the optional package mujoco-menagerie "
            "(pip install 'dexgrasp[menagerie]'); valid hand sources without it: 'builtin'"
        ) from err
    try:
        hand = mujoco_menagerie.get("wonik_allegro").spec("right_hand")
    except mujoco_menagerie.MenagerieError as err:
        raise AssetError(
            f"could not load menagerie 'wonik_allegro/right_hand' ({type(err).__name__}: {err}); "
            "it is downloaded on first use and needs network; use hand='builtin' offline"
        ) from err
    return mount_on_wrist(hand)


def mount_on_wrist(hand: mujoco.MjSpec) -> mujoco.MjSpec:
    """Replace the built-in palm subtree by the palm of ``hand`` (an Allegro MjSpec with body ``palm``).

    The wrist, its actuators and the palm mount rotation come from the built-in model; the
    hand's own actuators are replaced by position servos named after their joints, with the
    built-in finger servos' stiffness and force range, and the pad sites are placed where the
    built-in model has them in the fingertip bodies (the two models share the link lengths).
    """
    if hand.body("palm") is None:
        names = [b.name for b in hand.bodies]
        raise AssetError(f"hand model has no body 'palm'; bodies: {names}")
    spec = builtin_hand_spec()
    mount_quat = np.array(spec.body("palm").quat)
    pads = {f: np.array(spec.site(f"{f}_pad").pos) for f in FINGERS}
    servos = {j: (float(spec.actuator(j).gainprm[0]), np.array(spec.actuator(j).forcerange))
              for j in FINGER_JOINTS}
    _strip_builtin_palm(spec)
    for actuator in list(hand.actuators):
        hand.delete(actuator)
    hand.body("palm").quat = [1.0, 0.0, 0.0, 0.0]
    frame = spec.body("wrist_roll_link").add_frame(quat=mount_quat)
    spec.attach(hand, frame=frame, prefix="")
    _add_pad_sites(spec, pads)
    _add_finger_actuators(spec, servos)
    return spec


def _strip_builtin_palm(spec: mujoco.MjSpec) -> None:
    for actuator in list(spec.actuators):
        if actuator.name not in WRIST_JOINTS:
            spec.delete(actuator)
    for exclude in list(spec.excludes):
        spec.delete(exclude)
    spec.delete(spec.body("palm"))


def _add_pad_sites(spec: mujoco.MjSpec, pads: dict[str, np.ndarray]) -> None:
    for finger in FINGERS:
        tip = spec.body(f"{finger}_tip")
        if tip is None:
            raise AssetError(f"hand model has no fingertip body '{finger}_tip'")
        if spec.site(f"{finger}_pad") is None:
            tip.add_site(name=f"{finger}_pad", pos=pads[finger], size=[0.002, 0, 0])


def _add_finger_actuators(spec: mujoco.MjSpec, servos: dict[str, tuple[float, np.ndarray]]) -> None:
    for name in FINGER_JOINTS:
        joint = spec.joint(name)
        if joint is None:
            raise AssetError(f"hand model has no joint {name!r}; expected {FINGER_JOINTS}")
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        kp, forcerange = servos[name]
        act.set_to_position(kp=kp)
        act.ctrlrange = joint.range
        act.forcerange = forcerange


__all__ = ["menagerie_hand_spec", "mount_on_wrist"]
