"""The scene's simulated depth cameras as calibrated :class:`DepthFrame` sources.

Unlike :class:`dexgrasp_env.sim.perception.DepthCameraRig` (which keeps object pixels only, by
geom id), this renders the raw depth image of every camera: the cloud holds the table and
anything else in view, and the robot pipeline must segment it as it would a real camera's. The
intrinsics come from the camera's ``fovy``; the extrinsics from its pose, turned from MuJoCo's
camera frame (x right, y up, looking along -z) into the OpenCV optical frame (x right, y down,
z forward) that the calibration file uses.
"""

from __future__ import annotations

import mujoco
import numpy as np

from dexgrasp_agents.robot.cameras import DepthFrame, Intrinsics
from dexgrasp_agents.robot.frames import make_transform
from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.sim.perception import DEFAULT_CAMERAS, open_renderer

MJ_TO_CV = np.diag([1.0, -1.0, -1.0])
"""Rotation from the OpenCV optical frame to MuJoCo's camera frame (and back: it is its own
inverse)."""


class SimDepthCameras:
    """Raw depth frames of named cameras of a MuJoCo scene, in the scene's world frame.

    Args:
        model: the compiled scene; camera_names: the cameras (default the four ``depth_cam*``).
        width, height: image size (px), at most the model's offscreen buffer.
    """

    def __init__(self, model: mujoco.MjModel, camera_names: tuple[str, ...] = DEFAULT_CAMERAS,
                 width: int = 320, height: int = 240) -> None:
        names = [model.camera(i).name for i in range(model.ncam)]
        for name in camera_names:
            if name not in names:
                raise unknown_name("camera", name, names)
        if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
            raise InvalidArgumentError(f"camera size {width}x{height} exceeds the model's "
                                       f"offscreen buffer {model.vis.global_.offwidth}x"
                                       f"{model.vis.global_.offheight}")
        self.model = model
        self.camera_names = tuple(camera_names)
        self._ids = [model.camera(n).id for n in camera_names]
        self._intrinsics = [Intrinsics.from_fovy(float(model.cam_fovy[i]), width, height)
                            for i in self._ids]
        self._renderer: mujoco.Renderer | None = open_renderer(model, width, height)

    def extrinsics(self, data: mujoco.MjData) -> list[np.ndarray]:
        """(4, 4) ``T_world_camera`` of each camera (OpenCV optical frame)."""
        mujoco.mj_kinematics(self.model, data)
        mujoco.mj_camlight(self.model, data)
        return [make_transform(data.cam_xmat[i].reshape(3, 3) @ MJ_TO_CV, data.cam_xpos[i])
                for i in self._ids]

    def capture(self, data: mujoco.MjData) -> list[DepthFrame]:
        """One raw depth frame per camera of the scene state ``data``."""
        if self._renderer is None:
            raise InvalidArgumentError("the simulated cameras are closed")
        frames = []
        for cam, intr, t, name in zip(self._ids, self._intrinsics, self.extrinsics(data),
                                      self.camera_names):
            self._renderer.update_scene(data, camera=cam)
            self._renderer.enable_depth_rendering()
            depth = self._renderer.render().copy()
            self._renderer.disable_depth_rendering()
            frames.append(DepthFrame(depth, intr, t, name))
        return frames

    def close(self) -> None:
        """Free the renderer (idempotent)."""
        renderer, self._renderer = self._renderer, None
        if renderer is not None:
            renderer.close()


__all__ = ["MJ_TO_CV", "SimDepthCameras"]
