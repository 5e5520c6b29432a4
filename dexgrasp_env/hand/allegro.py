"""The Allegro hand's :class:`HandSpec`: the built-in MJCF and the MuJoCo Menagerie variant.

The values are the project's original Allegro constants (:mod:`dexgrasp_env.hand.layout`): the
pad band of the paper's compliant rubber tips (Wu et al.: 3.2-6.8 mm deep), the 4 mm IK pad
depth, the certificate's 3-15 N squeeze bounds for the 0.7 N m servos, the candidate pruning's
reach bounds, and the ring finger's clear pose.
"""

from __future__ import annotations

from dataclasses import replace

from dexgrasp_env.hand.builtin import builtin_hand_xml_path
from dexgrasp_env.hand.layout import (FINGERS, GRASP_FINGERS, OPEN_FINGERS, PAD_BAND, PAD_SITES,
                                      RING_CLEAR, TIP_GEOMS, WRIST_JOINTS)
from dexgrasp_env.hand.spec import HandSpec, ServoSpec

PAD_DEPTH = 0.004
"""m: IK target depth of a pad site below its contact; 4 mm keeps the tilted pad capsule in the band."""
SQUEEZE_FORCE = (3.0, 15.0)
"""N: normal force bounds of the certificate's squeeze for the Allegro's 0.7 N m servos."""


def allegro_spec() -> HandSpec:
    """The built-in Allegro right hand on the 6-DoF wrist (``assets/hand/allegro_right.xml``)."""
    return HandSpec(
        name="allegro",
        mjcf=builtin_hand_xml_path(),
        wrist_joints=WRIST_JOINTS,
        fingers=FINGERS,
        finger_joints=tuple(tuple(f"{f}j{i}" for i in range(4)) for f in FINGERS),
        grasp_fingers=GRASP_FINGERS,
        pad_sites=PAD_SITES,
        tip_geoms=TIP_GEOMS,
        contact_geoms=tuple((f"{f}_tip", f"{f}_distal") for f in FINGERS),
        flexion=((1, 2, 3),) * 4,
        open_fingers=tuple(float(x) for x in OPEN_FINGERS),
        park_fingers=tuple(float(x) for x in OPEN_FINGERS),
        idle_fingers=(("rf", tuple(float(x) for x in RING_CLEAR)),),
        pad_band=PAD_BAND,
        pad_depth=PAD_DEPTH,
        squeeze_force=SQUEEZE_FORCE,
        max_finger_gap=0.24,
        max_thumb_reach=0.32,
        servo=ServoSpec(kp=10.0, torque_limit=0.7),
        source="builtin",
    )


def menagerie_spec() -> HandSpec:
    """MuJoCo Menagerie's ``wonik_allegro`` right hand on the same wrist (optional package,
    downloads on first use; :mod:`dexgrasp_env.hand.menagerie`)."""
    return replace(allegro_spec(), name="menagerie", mjcf=None, builder=_menagerie_mjspec,
                   source="mujoco-menagerie wonik_allegro")


def _menagerie_mjspec():
    from dexgrasp_env.hand import menagerie  # optional package, imported when the model is built

    return menagerie.menagerie_hand_spec()


__all__ = ["PAD_DEPTH", "SQUEEZE_FORCE", "allegro_spec", "menagerie_spec"]
