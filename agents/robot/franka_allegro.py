"""``FrankaAllegroRobot``: a Franka arm carrying an Allegro hand, with RealSense depth cameras.

Needs the ``real`` extra (``pip install -e ".[real]"``); the modules are imported when the
adapter is built, never at package import, and a missing one raises a one-line
:class:`MissingExtraError` naming the extra. Links (settings in
:class:`~dexgrasp_agents.robot.config.FrankaAllegroConfig`, docs/robot.md):

- **arm**: ``franky`` (franky-control, over libfranka/FCI): each tick's wrist pose becomes an
  absolute Cartesian target of the flange, ``T_base_flange = T_base_palm T_flange_palm^-1``
  (the hand-mount transform), sent as an asynchronous ``CartesianMotion`` that replaces the
  previous one (franky's own trajectory generator interpolates between ticks);
- **hand**: the Allegro ROS driver through a rosbridge websocket (``roslibpy``): each tick
  publishes a ``sensor_msgs/JointState`` with the 16 positions (index, middle, ring, thumb,
  joints 0..3 each: the driver's order and ours) on ``hand_command_topic``; the state comes
  from ``hand_state_topic``;
- **cameras**: ``pyrealsense2``, one pipeline per calibrated serial; depth frames are fused in
  the base frame with the calibration file's extrinsics (:mod:`dexgrasp_agents.robot.cameras`).

Every link must connect within ``connect_timeout`` s, else :class:`RobotConnectionError`
(names the link and the timeout). Quaternions: ours are (w, x, y, z); franky's ``Affine`` takes
(x, y, z, w).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dexgrasp_agents.robot.base import Robot
from dexgrasp_agents.robot.calibration import load_calibration
from dexgrasp_agents.robot.config import FrankaAllegroConfig
from dexgrasp_agents.robot.errors import RobotNotConnectedError, RobotTimeoutError
from dexgrasp_agents.robot.franka_links import ArmLink, CameraLinks, HandLink
from dexgrasp_agents.robot.frames import invert, pose_to_transform, transform_to_pose
from dexgrasp_agents.robot.links import require_extra
from dexgrasp_agents.robot.safety import SafetyLimits
from dexgrasp_env.errors import InvalidArgumentError


class FrankaAllegroRobot(Robot):
    """See the module docstring.

    Args:
        config: the adapter's links; ``calibration`` and ``t_flange_palm`` are required.
        crop, max_points, seed: fused-cloud crop box (base frame, m), subsampling and its seed.

    Raises:
        MissingExtraError: franky, roslibpy or pyrealsense2 is not installed.
        InvalidArgumentError: no calibration file or no hand-mount transform in ``config``.
    """

    name = "franka_allegro"

    def __init__(self, config: FrankaAllegroConfig, *, limits: SafetyLimits | None = None,
                 control_rate: float = 20.0, dry_run: bool = False, crop: Any = None,
                 max_points: int | None = 80000, seed: int = 0) -> None:
        super().__init__(limits, control_rate, dry_run)
        modules = {m: require_extra(m) for m in ("franky", "roslibpy", "pyrealsense2")}
        if config.calibration is None:
            raise InvalidArgumentError("franka_allegro.calibration (the camera calibration "
                                       "file, docs/robot.md) is required")
        if config.t_flange_palm is None:
            raise InvalidArgumentError("franka_allegro.t_flange_palm (the hand-mount "
                                       "transform, 4 x 4, docs/robot.md) is required")
        self.config = config
        self.t_flange_palm = np.array(config.t_flange_palm, float)
        self.calibration = load_calibration(config.calibration)
        self.arm = ArmLink(modules["franky"], config)
        self.hand = HandLink(modules["roslibpy"], config)
        self.cameras = CameraLinks(modules["pyrealsense2"], self.calibration, config,
                                   crop=crop, max_points=max_points, seed=seed)

    @property
    def is_connected(self) -> bool:
        return self.arm.connected and self.hand.connected and self.cameras.connected

    def _extra_state_features(self) -> dict[str, dict]:
        return {"arm_joints": {"shape": (7,), "unit": "rad", "meaning": "Franka joint positions"}}

    def _connect(self) -> None:
        try:
            self.arm.connect()
            self.hand.connect()
            self.cameras.connect()
        except BaseException:
            self._disconnect()
            raise

    def _disconnect(self) -> None:
        self.cameras.close()
        self.hand.close()
        self.arm.close()

    def _read_state(self) -> dict[str, np.ndarray]:
        t_base_palm = self.arm.flange_transform() @ self.t_flange_palm
        pos, quat = transform_to_pose(t_base_palm)
        return {"hand_joints": self.hand.joints(), "wrist_position": pos,
                "wrist_quaternion": quat, "arm_joints": self.arm.joints()}

    def _read_cloud(self) -> np.ndarray:
        return self.cameras.fused_cloud()

    def _send(self, action: dict[str, np.ndarray]) -> None:
        if not self.is_connected:
            raise RobotNotConnectedError("FrankaAllegroRobot: a link dropped (arm, ROS bridge "
                                         "or camera); the command was not sent")
        t_base_palm = pose_to_transform(action["wrist_position"], action["wrist_quaternion"])
        try:
            self.arm.move_to(t_base_palm @ invert(self.t_flange_palm))
            self.hand.command(action["hand_joints"])
        except TimeoutError as err:
            raise RobotTimeoutError(f"FrankaAllegroRobot: command not acknowledged: {err}") \
                from err


__all__ = ["FrankaAllegroRobot"]
