"""The Allegro hand: model source, the ``q`` layout, and wrist pose conversions."""

from dexgrasp_env.hand.layout import *  # noqa: F401,F403
from dexgrasp_env.hand.layout import __all__ as _layout_all
from dexgrasp_env.hand.model import HAND_SOURCES, builtin_hand_xml_path, hand_spec, joint_limits
from dexgrasp_env.hand.pose import palm_pose_from_q, q_wrist_from_palm_pose

__all__ = [
    *_layout_all,
    "HAND_SOURCES",
    "builtin_hand_xml_path",
    "hand_spec",
    "joint_limits",
    "palm_pose_from_q",
    "q_wrist_from_palm_pose",
]
