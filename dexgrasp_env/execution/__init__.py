"""Scripted grasp execution: the grasp formed in a grasp style, then a registered protocol
(``lift``, ``six_direction``, ``tabletop``, or one registered at run time).

See :func:`execute_plan`; settings in :class:`ExecutionConfig`; protocols are :class:`Protocol`
objects in one registry (:func:`list_protocols`, :func:`register_protocol`,
:func:`registered_protocol`); the hand targets they run form a :class:`Schedule`.
"""

from dexgrasp_env.execution.approach import pregrasp_q
from dexgrasp_env.execution.config import GRASP_STYLES, ExecutionConfig
from dexgrasp_env.execution.episode import Episode, Phase, Snapshot, snapshot
from dexgrasp_env.execution.execute import execute_plan
from dexgrasp_env.execution.lift import LiftProtocol
from dexgrasp_env.execution.protocol import Protocol
from dexgrasp_env.execution.registry import (
    PROTOCOL_REGISTRY,
    ProtocolRegistry,
    get_protocol,
    list_protocols,
    register_protocol,
    registered_protocol,
    unregister_protocol,
)
from dexgrasp_env.execution.schedule import Schedule, Segment
from dexgrasp_env.execution.six_direction import SixDirectionProtocol
from dexgrasp_env.execution.squeeze import default_forces, squeeze_targets
from dexgrasp_env.execution.tabletop import TabletopProtocol

__all__ = ["GRASP_STYLES", "PROTOCOL_REGISTRY", "Episode", "ExecutionConfig", "LiftProtocol",
           "Phase", "Protocol", "ProtocolRegistry", "Schedule", "Segment", "SixDirectionProtocol",
           "Snapshot", "TabletopProtocol", "default_forces", "execute_plan", "get_protocol",
           "list_protocols", "pregrasp_q", "register_protocol", "registered_protocol",
           "snapshot", "squeeze_targets", "unregister_protocol"]
