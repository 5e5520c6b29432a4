"""Hands as data: :class:`HandSpec`, the registry (``list_hands``, ``get_hand``), model sources,
the Allegro ``q`` layout constants, and wrist pose conversions."""

from dexgrasp_env.hand.layout import *  # noqa: F401,F403
from dexgrasp_env.hand.layout import __all__ as _layout_all
from dexgrasp_env.hand.model import builtin_hand_xml_path, hand_mjspec, joint_limits
from dexgrasp_env.hand.pose import palm_pose_from_q, q_wrist_from_palm_pose
from dexgrasp_env.hand.catalog import HANDS, get_hand, hand_name, list_hands, resolve_hand
from dexgrasp_env.hand.registry import DEFAULT_HAND, HandRegistry
from dexgrasp_env.hand.spec import HandSpec, ServoSpec

__all__ = [
    *_layout_all,
    "DEFAULT_HAND",
    "HANDS",
    "HandRegistry",
    "HandSpec",
    "ServoSpec",
    "builtin_hand_xml_path",
    "get_hand",
    "hand_mjspec",
    "hand_name",
    "joint_limits",
    "list_hands",
    "palm_pose_from_q",
    "q_wrist_from_palm_pose",
    "resolve_hand",
]
