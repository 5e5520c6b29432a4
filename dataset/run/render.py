"""Render one stored grasp with MuJoCo (hand + object at its rest pose on the table)."""

from __future__ import annotations

import mujoco
import numpy as np

from dexgrasp_dataset.caches import cached_model
from dexgrasp_env.hand import DEFAULT_HAND
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.sim.arena import CAMERA_SIZE
from dexgrasp_env.objects.loader import MESH_DENSITY


def render_grasp(spec: str, q: np.ndarray, rest_pose: np.ndarray, *, mesh_density: float = MESH_DENSITY,
                 hand: str = DEFAULT_HAND, physics: str = "default",
                 size: tuple[int, int] = CAMERA_SIZE) -> np.ndarray:
    """RGB image (H, W, 3) uint8 of hand configuration ``q`` (22,) grasping object ``spec`` at
    ``rest_pose`` (7,) (position m, quaternion w, x, y, z), seen by the scene's ``overview``
    camera (a free camera aimed at the object if the scene has none). Hand collision geoms
    (group 3) are shown."""
    model = cached_model(spec, mesh_density, hand, physics)
    sim = Physics(model)
    sim.set_object_pose(rest_pose[:3], rest_pose[3:])
    sim.set_hand_q(np.asarray(q, float))
    opt = mujoco.MjvOption()
    opt.geomgroup[:] = 1
    opt.sitegroup[:] = 0
    width, height = min(size[0], model.vis.global_.offwidth), min(size[1], model.vis.global_.offheight)
    with mujoco.Renderer(model, height=height, width=width) as renderer:
        renderer.update_scene(sim.data, camera=_camera(model, rest_pose[:3]), scene_option=opt)
        return renderer.render().copy()


def _camera(model: mujoco.MjModel, target: np.ndarray) -> str | mujoco.MjvCamera:
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "overview") >= 0:
        return "overview"
    cam = mujoco.MjvCamera()
    cam.lookat[:] = target
    cam.distance, cam.azimuth, cam.elevation = 0.6, 135.0, -30.0
    return cam


__all__ = ["render_grasp"]
