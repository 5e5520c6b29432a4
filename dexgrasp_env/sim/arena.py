"""The arena: table (its top at z = 0), floor, lights, skybox and the fixed cameras.

Four depth cameras ``depth_cam0..3`` stand on a ring around the table centre (radius 0.5 m,
height 0.45 m, azimuths 45, 135, 225, 315 degrees) looking at (0, 0, 0.05), as the paper's
four-camera rig; ``overview`` is a camera for human-facing renders.
"""

from __future__ import annotations

import mujoco
import numpy as np

TABLE_HALF_SIZE = (0.4, 0.4, 0.02)
"""Half extents (m) of the table box; its top face is the plane z = 0."""
DEPTH_CAMERAS = tuple(f"depth_cam{i}" for i in range(4))
CAMERA_RING = (0.5, 0.45)  # radius (m), height (m)
CAMERA_TARGET = (0.0, 0.0, 0.05)
CAMERA_FOVY = 60.0  # degrees
CAMERA_SIZE = (320, 240)  # width, height (px) of each depth camera's image (the one default)
OVERVIEW = ((0.42, -0.42, 0.36), (0.0, 0.0, 0.1))  # position, target (m)


def look_at_quat(position: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Quaternion (w, x, y, z) of a MuJoCo camera at ``position`` looking at ``target``, z up.

    A MuJoCo camera looks along its -z axis with +y up in the image.
    """
    forward = np.asarray(target, float) - np.asarray(position, float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(-forward, right)
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.column_stack([right, up, -forward]).reshape(9))
    return quat


def add_arena(spec: mujoco.MjSpec, offscreen_size: tuple[int, int]) -> None:
    """Add table, floor, lights, skybox and cameras to ``spec``'s world body.

    Args:
        spec: the scene spec (modified in place).
        offscreen_size: (width, height) in pixels the offscreen buffer must hold.
    """
    _add_materials(spec)
    world = spec.worldbody
    world.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[2, 2, 0.05],
                   pos=[0, 0, -0.75], material="floor_mat")
    world.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(TABLE_HALF_SIZE),
                   pos=[0, 0, -TABLE_HALF_SIZE[2]], material="table_mat")
    world.add_light(name="key", pos=[0.4, -0.6, 1.5], dir=[-0.25, 0.4, -1], diffuse=[0.7] * 3,
                    castshadow=True)
    world.add_light(name="fill", pos=[-0.6, 0.5, 1.2], dir=[0.4, -0.4, -1], diffuse=[0.35] * 3,
                    castshadow=False)
    _add_cameras(world)
    spec.visual.global_.offwidth = max(640, int(offscreen_size[0]))
    spec.visual.global_.offheight = max(480, int(offscreen_size[1]))
    spec.visual.headlight.ambient = [0.3, 0.3, 0.3]


def _add_cameras(world: mujoco.MjsBody) -> None:
    radius, height = CAMERA_RING
    for i, name in enumerate(DEPTH_CAMERAS):
        azimuth = np.deg2rad(45.0 + 90.0 * i)
        pos = np.array([radius * np.cos(azimuth), radius * np.sin(azimuth), height])
        world.add_camera(name=name, pos=pos, quat=look_at_quat(pos, CAMERA_TARGET),
                         fovy=CAMERA_FOVY)
    pos, target = OVERVIEW
    world.add_camera(name="overview", pos=list(pos), quat=look_at_quat(pos, target), fovy=45.0)


def _add_materials(spec: mujoco.MjSpec) -> None:
    spec.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, rgb1=[0.6, 0.7, 0.8],
                     rgb2=[0.1, 0.1, 0.15], width=64, height=64)
    spec.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER, rgb1=[0.25, 0.27, 0.3],
                     rgb2=[0.3, 0.32, 0.35], width=256, height=256)
    spec.add_material(name="floor_mat", textures=["", "grid"], texrepeat=[8, 8])
    spec.add_material(name="table_mat", rgba=[0.62, 0.5, 0.38, 1.0])


__all__ = ["CAMERA_RING", "DEPTH_CAMERAS", "TABLE_HALF_SIZE", "add_arena", "look_at_quat"]
