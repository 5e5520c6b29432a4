"""The robot pipeline: observe, plan, validate the plan in simulation, and only then execute it.

- :class:`Robot` (LeRobot's conventions: connect / disconnect, ``with robot:``,
  ``is_connected``, ``observation_features`` / ``action_features``, ``get_observation()``,
  ``send_action()`` returning what was sent after the :class:`SafetyLimits`);
- adapters: :class:`SimRobot` (DexGrasp-v0 as a robot), :class:`RecordingRobot` (a fake for
  tests, with fault injection), ``FrankaAllegroRobot`` (``dexgrasp_agents.robot.franka_allegro``,
  the ``real`` extra);
- :func:`fuse_depth_frames` (calibrated depth cameras into the base frame),
  :func:`robot_trajectory` (the hand-target schedule the simulation gate's executor ran, as a
  tick-by-tick stream), :func:`simulation_gate` and :func:`run_pipeline` (``dexgrasp-plan``).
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
from dexgrasp_agents.robot.gate import GateResult, simulation_gate
from dexgrasp_agents.robot.pipeline import PipelineResult, run_pipeline
from dexgrasp_agents.robot.recording import RecordingRobot
from dexgrasp_agents.robot.safety import SafetyLimits
from dexgrasp_agents.robot.sim import SimRobot
from dexgrasp_agents.robot.trajectory import Trajectory, robot_trajectory

__all__ = ["ACTION_FEATURES", "ROBOTS", "STATE_FEATURES", "DepthFrame", "FrankaAllegroConfig",
           "GateResult", "Intrinsics", "LimitViolationError", "MissingExtraError",
           "PipelineResult", "RecordingRobot", "Robot", "RobotConfig", "RobotConnectionError",
           "RobotError", "RobotNotConnectedError", "RobotTimeoutError", "SafetyLimits",
           "SimRobot", "TrackingError", "Trajectory", "action_from_q", "fuse_depth_frames",
           "load_config", "make_robot", "q_from_action", "robot_trajectory", "run_pipeline",
           "simulation_gate"]
