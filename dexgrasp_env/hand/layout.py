"""The Allegro hand's configuration layout: the values of its :class:`~dexgrasp_env.hand.HandSpec`.

Code reads a hand's layout from its spec (:func:`dexgrasp_env.hand.get_hand`); these constants are
the Allegro spec's values (:mod:`dexgrasp_env.hand.allegro` builds it from them), kept for the
Allegro-only tools and for backward compatibility. The LEAP hand shares the names and the order
(22 joints, pads ``ff_pad`` ... ``th_pad``) but not the joint roles, poses or pad band.

For the Allegro ``q`` has 22 entries and is exactly the joint vector of the hand model (built-in
or menagerie):

===========  ==============================================================  =====
index        joints                                                          unit
===========  ==============================================================  =====
0:3          ``wrist_x, wrist_y, wrist_z``: palm frame origin, world frame   m
3:6          ``wrist_yaw, wrist_pitch, wrist_roll``: nested hinges about      rad
             world z, then the yawed y, then the resulting x (R = Rz Ry Rx)
6:10         index ``ffj0..ffj3``                                            rad
10:14        middle ``mfj0..mfj3``                                           rad
14:18        ring ``rfj0..rfj3`` (unused by three-finger grasps, kept clear)  rad
18:22        thumb ``thj0..thj3``                                            rad
===========  ==============================================================  =====

At ``q = 0`` the palm's grasping side faces world -z and the fingers point along world +x with
the thumb on the +y side (top-down). Side grasps sit near ``roll = +-pi/2``; the z-y-x order is
singular only at ``pitch = +-pi/2`` (fingers straight down or up), far from both.

A three-finger placement is ordered (thumb, index, middle).
"""

from __future__ import annotations

from typing import Final

import numpy as np

WRIST_JOINTS: Final = ("wrist_x", "wrist_y", "wrist_z", "wrist_yaw", "wrist_pitch", "wrist_roll")
FINGERS: Final = ("ff", "mf", "rf", "th")
"""Finger prefixes in model order: index (first finger), middle, ring, thumb."""
FINGER_JOINTS: Final = tuple(f"{f}j{i}" for f in FINGERS for i in range(4))
JOINT_NAMES: Final = WRIST_JOINTS + FINGER_JOINTS
NQ: Final = len(JOINT_NAMES)  # 22

WRIST_POS: Final = slice(0, 3)
WRIST_ROT: Final = slice(3, 6)
FINGER_SLICES: Final = {f: slice(6 + 4 * i, 10 + 4 * i) for i, f in enumerate(FINGERS)}

PAD_SITES: Final = tuple(f"{f}_pad" for f in FINGERS)
"""Fingertip pad contact sites, order ff, mf, rf, th."""
TIP_GEOMS: Final = tuple(f"{f}_tip" for f in FINGERS)
"""The compliant fingertip pad collision geoms, order ff, mf, rf, th."""

GRASP_FINGERS: Final = ("th", "ff", "mf")
"""The three grasping fingers in placement order (thumb, index, middle)."""
GRASP_FINGER_INDEX: Final = tuple(FINGERS.index(f) for f in GRASP_FINGERS)  # (3, 0, 1)

PAD_BAND: Final = (-0.0068, -0.0032)
"""[d_min, d_max] (m): a pad point is on the surface when its signed distance lies in this band."""

RING_CLEAR: Final = np.array([0.0, -0.19, 0.0, 0.0])
"""Ring-finger joints (rad) of the fixed pose that keeps it clear: straight, slightly extended."""

OPEN_FINGERS: Final = np.array(
    [0.0, 0.0, 0.0, 0.0] * 2 + list(RING_CLEAR) + [0.4, 0.0, 0.0, 0.0]
)
"""A fully open hand (16 finger joints, rad), used for the pre-grasp."""

__all__ = [
    "FINGERS",
    "FINGER_JOINTS",
    "FINGER_SLICES",
    "GRASP_FINGERS",
    "GRASP_FINGER_INDEX",
    "JOINT_NAMES",
    "NQ",
    "OPEN_FINGERS",
    "PAD_BAND",
    "PAD_SITES",
    "RING_CLEAR",
    "TIP_GEOMS",
    "WRIST_JOINTS",
    "WRIST_POS",
    "WRIST_ROT",
]
