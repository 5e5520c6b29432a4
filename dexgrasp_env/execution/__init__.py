"""Scripted grasp execution: approach, close, squeeze, then a protocol (lift, six_direction or
tabletop).

See :func:`execute_plan`; settings in :class:`ExecutionConfig`.
"""

from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.execute import PROTOCOLS, execute_plan
from dexgrasp_env.execution.approach import pregrasp_q
from dexgrasp_env.execution.squeeze import default_forces, squeeze_targets

__all__ = ["PROTOCOLS", "ExecutionConfig", "default_forces", "execute_plan",
           "pregrasp_q", "squeeze_targets"]
