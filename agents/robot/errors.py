"""The robot pipeline's named errors, all under :class:`dexgrasp_env.errors.DexGraspError`.

Every message names what failed, the value seen, and what was expected, so that an operator can
act on it without reading the source.
"""

from __future__ import annotations

from dexgrasp_env.errors import EXIT_BAD_INPUT, EXIT_ROBOT, DexGraspError


class RobotError(DexGraspError, RuntimeError):
    """Base class of every error a :class:`~dexgrasp_agents.robot.base.Robot` raises (exit
    status :data:`~dexgrasp_env.errors.EXIT_ROBOT`, docs/cli.md)."""

    exit_code = EXIT_ROBOT


class RobotNotConnectedError(RobotError):
    """A command or a reading was asked of a robot that is not connected (never connected,
    disconnected, or the link dropped mid-trajectory)."""


class RobotConnectionError(RobotError, ConnectionError):
    """Connecting failed: the robot, the ROS bridge or a camera did not answer within the stated
    timeout, or refused the connection."""


class LimitViolationError(RobotError):
    """A command broke a safety limit and the limits are set to refuse (``on_violation="raise"``)
    instead of clipping."""


class RobotTimeoutError(RobotError, TimeoutError):
    """The robot did not acknowledge a command, or a sensor did not deliver, within its timeout."""


class TrackingError(RobotError):
    """A joint did not follow its commands (e.g. stuck): its measured position stayed farther
    than the tolerance from the command for several ticks in free motion."""


class MissingExtraError(RobotError, ImportError):
    """An optional dependency of a robot adapter is not installed; the message names the extra
    (``pip install -e ".[real]"``) and the missing module. A setup error, not the robot's: exit
    status :data:`~dexgrasp_env.errors.EXIT_BAD_INPUT`."""

    exit_code = EXIT_BAD_INPUT


__all__ = ["LimitViolationError", "MissingExtraError", "RobotConnectionError", "RobotError",
           "RobotNotConnectedError", "RobotTimeoutError", "TrackingError"]
