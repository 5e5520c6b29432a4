"""Stand-ins for franky, roslibpy and pyrealsense2 with the API surface the Franka adapter uses
(as their documentation describes it), recording what they are sent. For tests only."""

from __future__ import annotations

import types

import numpy as np


def fake_franky(flange_pose: tuple[list[float], list[float]]) -> types.ModuleType:
    """franky whose arm starts at ``flange_pose`` (translation, quaternion x, y, z, w) and goes
    wherever it is commanded at once."""
    mod = types.ModuleType("franky")

    class Affine:
        def __init__(self, translation, quaternion):
            self.translation = np.asarray(translation, float)
            self.quaternion = np.asarray(quaternion, float)

    class CartesianMotion:
        def __init__(self, target, reference):
            self.target, self.reference = target, reference

    class Robot:
        def __init__(self, host):
            self.host, self.moves = host, []
            pose = types.SimpleNamespace(end_effector_pose=Affine(*flange_pose))
            self.current_cartesian_state = types.SimpleNamespace(pose=pose)
            self.current_joint_state = types.SimpleNamespace(position=np.zeros(7))
            mod.instances.append(self)

        def move(self, motion, asynchronous=False):
            self.moves.append((motion, asynchronous))
            self.current_cartesian_state.pose.end_effector_pose = motion.target

    mod.Affine, mod.CartesianMotion, mod.Robot = Affine, CartesianMotion, Robot
    mod.ReferenceType = types.SimpleNamespace(Absolute="absolute", Relative="relative")
    mod.instances = []
    return mod


def fake_roslibpy(joints: np.ndarray) -> types.ModuleType:
    """roslibpy whose hand state topic publishes ``joints`` (16,) on subscription."""
    mod = types.ModuleType("roslibpy")
    mod.published = []

    class Ros:
        def __init__(self, host, port):
            self.is_connected = False

        def run(self, timeout=None):
            self.is_connected = True

        def terminate(self):
            self.is_connected = False

    class Topic:
        def __init__(self, ros, name, message_type):
            self.name, self.message_type = name, message_type

        def subscribe(self, callback):
            callback({"name": [], "position": list(joints)})

        def publish(self, message):
            mod.published.append((self.name, message))

    mod.Ros, mod.Topic, mod.Message = Ros, Topic, dict
    return mod


def fake_realsense(depth_m: float, width: int = 64, height: int = 48) -> types.ModuleType:
    """pyrealsense2 whose cameras see a wall ``depth_m`` m away (depth units of 1 mm)."""
    mod = types.ModuleType("pyrealsense2")
    intr = types.SimpleNamespace(fx=100.0, fy=100.0, ppx=(width - 1) / 2, ppy=(height - 1) / 2,
                                 width=width, height=height)
    image = np.full((height, width), round(depth_m * 1000), dtype=np.uint16)
    frame = types.SimpleNamespace(get_data=lambda: image)
    frames = types.SimpleNamespace(get_depth_frame=lambda: frame)
    sensor = types.SimpleNamespace(get_depth_scale=lambda: 0.001)
    stream = types.SimpleNamespace(
        as_video_stream_profile=lambda: types.SimpleNamespace(get_intrinsics=lambda: intr))
    profile = types.SimpleNamespace(
        get_device=lambda: types.SimpleNamespace(first_depth_sensor=lambda: sensor),
        get_stream=lambda kind: stream)

    class Config:
        def enable_device(self, serial):
            self.serial = serial

        def enable_stream(self, *args):
            self.stream = args

    class Pipeline:
        def start(self, config):
            return profile

        def wait_for_frames(self, timeout_ms):
            return frames

        def stop(self):
            pass

    mod.pipeline, mod.config = Pipeline, Config
    mod.stream = types.SimpleNamespace(depth="depth")
    mod.format = types.SimpleNamespace(z16="z16")
    return mod
