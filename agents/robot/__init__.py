"""The robot adapters: the robot protocol, its safety limits, the adapters and camera fusion (the
deployment pipeline that drives them is :mod:`dexgrasp_agents.deploy`).

- :class:`Robot` (LeRobot's conventions: connect / disconnect, ``with robot:``,
  ``is_connected``, ``observation_features`` / ``action_features``, ``get_observation()``,
  ``send_action()`` returning what was sent after the :class:`SafetyLimits`);
- adapters: :class:`SimRobot` (DexGrasp-v0 as a robot), :class:`RecordingRobot` (a fake for
  tests, with fault injection), ``FrankaAllegroRobot`` (``dexgrasp_agents.robot.franka_allegro``,
  the ``real`` extra);
- :func:`fuse_depth_frames` (calibrated depth cameras into the base frame), :class:`RobotConfig`.
  docs/robot.md.
"""

from dexgrasp_agents.robot.action import (
    ACTION_FEATURES,
    STATE_FEATURES,
    action_from_q,
    q_from_action,
)
from dexgrasp_agents.robot.base import Robot
from dexgrasp_agents.robot.cameras import DepthFrame, Intrinsics, fuse_depth_frames
from dexgrasp_agents.robot.config import FrankaAllegroConfig, RobotConfig, load_config
from dexgrasp_agents.robot.errors import (
    LimitViolationError,
    MissingExtraError,
    RobotConnectionError,
    RobotError,
    RobotNotConnectedError,
    RobotTimeoutError,
    TrackingError,
)
from dexgrasp_agents.robot.factory import ROBOTS, make_robot
from dexgrasp_agents.robot.recording import RecordingRobot
from dexgrasp_agents.robot.safety import SafetyLimits
from dexgrasp_agents.robot.sim import SimRobot

__all__ = ["ACTION_FEATURES", "ROBOTS", "STATE_FEATURES", "DepthFrame", "FrankaAllegroConfig",
           "Intrinsics", "LimitViolationError", "MissingExtraError",
           "RecordingRobot", "Robot", "RobotConfig", "RobotConnectionError",
           "RobotError", "RobotNotConnectedError", "RobotTimeoutError", "SafetyLimits",
           "SimRobot", "TrackingError", "action_from_q", "fuse_depth_frames",
           "load_config", "make_robot", "q_from_action"]
