"""The three links of :class:`~dexgrasp_agents.robot.franka_allegro.FrankaAllegroRobot`: arm
(franky), hand (roslibpy to the Allegro ROS driver), cameras (pyrealsense2). Each is given its
already imported module, so nothing here imports an optional dependency."""

from __future__ import annotations

import threading
import time
from types import ModuleType
from typing import Any

import numpy as np

from dexgrasp_agents.robot.calibration import Calibration
from dexgrasp_agents.robot.cameras import DepthFrame, Intrinsics, fuse_depth_frames
from dexgrasp_agents.robot.config import FrankaAllegroConfig
from dexgrasp_agents.robot.errors import RobotConnectionError, RobotTimeoutError
from dexgrasp_agents.robot.frames import make_transform, transform_to_pose
from dexgrasp_agents.robot.links import call_with_timeout
from dexgrasp_env.rotations import quat_to_mat


class ArmLink:
    """The Franka through franky: connect, flange pose, joint positions, Cartesian targets."""

    def __init__(self, franky: ModuleType, config: FrankaAllegroConfig) -> None:
        self.franky, self.config, self.robot = franky, config, None

    @property
    def connected(self) -> bool:
        return self.robot is not None

    def connect(self) -> None:
        host = self.config.arm_host
        self.robot = call_with_timeout(lambda: self.franky.Robot(host),
                                       self.config.connect_timeout, f"the Franka arm at {host}")
        self.robot.relative_dynamics_factor = self.config.relative_dynamics_factor

    def flange_transform(self) -> np.ndarray:
        """(4, 4) T_base_flange from franky's end-effector pose (quaternion x, y, z, w)."""
        pose = self.robot.current_cartesian_state.pose.end_effector_pose
        x, y, z, w = np.asarray(pose.quaternion, float)
        return make_transform(quat_to_mat(np.array([w, x, y, z])), pose.translation)

    def joints(self) -> np.ndarray:
        return np.asarray(self.robot.current_joint_state.position, float)

    def move_to(self, t_base_flange: np.ndarray) -> None:
        pos, (w, x, y, z) = transform_to_pose(t_base_flange)
        target = self.franky.Affine(pos.tolist(), [x, y, z, w])
        motion = self.franky.CartesianMotion(target, self.franky.ReferenceType.Absolute)
        self.robot.move(motion, asynchronous=True)

    def close(self) -> None:
        self.robot = None


class HandLink:
    """The Allegro ROS driver through a rosbridge websocket (roslibpy)."""

    def __init__(self, roslibpy: ModuleType, config: FrankaAllegroConfig) -> None:
        self.roslibpy, self.config = roslibpy, config
        self.ros: Any = None
        self._cmd: Any = None
        self._latest: np.ndarray | None = None
        self._lock = threading.Lock()

    @property
    def connected(self) -> bool:
        return self.ros is not None and bool(self.ros.is_connected)

    def connect(self) -> None:
        cfg = self.config
        what = f"the ROS bridge at ws://{cfg.ros_host}:{cfg.ros_port}"
        self.ros = self.roslibpy.Ros(host=cfg.ros_host, port=int(cfg.ros_port))
        call_with_timeout(lambda: self.ros.run(timeout=cfg.connect_timeout),
                          cfg.connect_timeout + 0.5, what)
        self._cmd = self.roslibpy.Topic(self.ros, cfg.hand_command_topic, "sensor_msgs/JointState")
        state = self.roslibpy.Topic(self.ros, cfg.hand_state_topic, "sensor_msgs/JointState")
        state.subscribe(self._on_state)
        deadline = time.monotonic() + cfg.state_timeout
        while self.joints_or_none() is None:
            if time.monotonic() > deadline:
                raise RobotConnectionError(f"no Allegro joint state on {cfg.hand_state_topic!r} "
                                           f"within {cfg.state_timeout:g} s (is the driver up?)")
            time.sleep(0.01)

    def _on_state(self, message: dict) -> None:
        with self._lock:
            self._latest = np.asarray(message["position"], float)[:16]

    def joints_or_none(self) -> np.ndarray | None:
        with self._lock:
            return None if self._latest is None else self._latest.copy()

    def joints(self) -> np.ndarray:
        joints = self.joints_or_none()
        if joints is None:
            raise RobotTimeoutError("no Allegro joint state received yet")
        return joints

    def command(self, positions: np.ndarray) -> None:
        self._cmd.publish(self.roslibpy.Message({"name": [], "position":
                                                 [float(v) for v in positions]}))

    def close(self) -> None:
        if self.ros is not None:
            try:
                self.ros.terminate()
            finally:
                self.ros = None


class CameraLinks:
    """One pyrealsense2 pipeline per calibrated camera, fused into the base frame."""

    def __init__(self, rs: ModuleType, calibration: Calibration, config: FrankaAllegroConfig,
                 *, crop: Any, max_points: int | None, seed: int) -> None:
        self.rs, self.calibration, self.config = rs, calibration, config
        self.crop, self.max_points = crop, max_points
        self.rng = np.random.default_rng(seed)
        self.pipelines: list[tuple[Any, Intrinsics, float]] = []

    @property
    def connected(self) -> bool:
        return len(self.pipelines) == len(self.calibration.cameras)

    def connect(self) -> None:
        for cam in self.calibration.cameras:
            what = f"RealSense camera {cam.name!r} ({cam.serial})"
            self.pipelines.append(call_with_timeout(lambda c=cam: self._start(c),
                                                    self.config.connect_timeout, what))

    def _start(self, cam: Any) -> tuple[Any, Intrinsics, float]:
        rs = self.rs
        pipeline, cfg = rs.pipeline(), rs.config()
        cfg.enable_device(cam.serial)
        cfg.enable_stream(rs.stream.depth, cam.width, cam.height, rs.format.z16, cam.fps)
        profile = pipeline.start(cfg)
        scale = float(profile.get_device().first_depth_sensor().get_depth_scale())
        intr = cam.intrinsics
        if intr is None:
            i = profile.get_stream(rs.stream.depth).as_video_stream_profile().get_intrinsics()
            intr = Intrinsics(i.fx, i.fy, i.ppx, i.ppy, i.width, i.height)
        return pipeline, intr, scale

    def fused_cloud(self) -> np.ndarray:
        frames = []
        timeout_ms = int(1000 * self.config.state_timeout)
        for cam, (pipeline, intr, scale) in zip(self.calibration.cameras, self.pipelines):
            try:
                depth = pipeline.wait_for_frames(timeout_ms).get_depth_frame()
            except RuntimeError as err:
                raise RobotTimeoutError(f"camera {cam.name!r} delivered no frame within "
                                        f"{timeout_ms} ms: {err}") from err
            image = np.asanyarray(depth.get_data()).astype(float) * scale
            frames.append(DepthFrame(image, intr, cam.t_base_camera, cam.name))
        return fuse_depth_frames(frames, depth_range=self.calibration.depth_range,
                                 crop=self.crop, max_points=self.max_points, rng=self.rng)

    def close(self) -> None:
        for pipeline, _, _ in self.pipelines:
            pipeline.stop()
        self.pipelines = []


__all__ = ["ArmLink", "CameraLinks", "HandLink"]
