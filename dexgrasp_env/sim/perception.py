"""Simulated perception: fused depth cameras (the paper's 4 RealSense D435) and surface sampling.

The paper captures the object with four calibrated, stationary depth cameras, fuses their point
clouds in the robot base frame and segments the object (table plane removal and a crop box). Here
MuJoCo renders each camera's depth image and a per-pixel geom segmentation; pixels whose geom
belongs to the object body are back-projected with the camera's pinhole intrinsics (from ``fovy``)
and extrinsics (``data.cam_xpos``, ``data.cam_xmat``; a MuJoCo camera looks along its local -z with
+y up), fused across cameras, and resampled to a fixed number of points. Segmentation by geom id
stands in for the paper's plane fit + crop (it is what a perfect segmenter returns).

Only the default visible geom groups (0, 1, 2) are rendered: the table, and the object's visual
mesh (group 2); the hand's geoms (group 3) are not, and the hand is parked away while observing.

``surface_points`` is the fast alternative (tests, training data): points sampled uniformly by
area from the object's mesh at its current world pose. All points are world frame, metres.
"""

from __future__ import annotations

import os

import mujoco
import numpy as np
import trimesh

from dexgrasp_env.errors import InvalidArgumentError, SimulationError, unknown_name
from dexgrasp_env.sim.arena import DEPTH_CAMERAS

DEFAULT_CAMERAS: tuple[str, ...] = DEPTH_CAMERAS
"""The arena's four depth cameras (:data:`dexgrasp_env.sim.arena.DEPTH_CAMERAS`)."""
OBJECT_BODY = "object"
_OFF_FLAGS = (
    mujoco.mjtRndFlag.mjRND_SHADOW,
    mujoco.mjtRndFlag.mjRND_REFLECTION,
    mujoco.mjtRndFlag.mjRND_SKYBOX,
)


def _pixel_rays(fovy_deg: float, width: int, height: int) -> np.ndarray:
    """(H, W, 3) camera-frame points at unit depth for every pixel centre (x right, y up, -z view)."""
    focal = 0.5 * height / np.tan(np.deg2rad(fovy_deg) / 2.0)  # pixels
    u = (np.arange(width) + 0.5 - 0.5 * width) / focal
    v = (
        -(np.arange(height) + 0.5 - 0.5 * height) / focal
    )  # image rows go down, camera y up
    uu, vv = np.meshgrid(u, v)
    return np.stack([uu, vv, -np.ones_like(uu)], axis=-1)


def add_noise(points: np.ndarray, rng: np.random.Generator, std: float) -> np.ndarray:
    """``points`` (N, 3) plus isotropic Gaussian noise of standard deviation ``std`` (m)."""
    if std <= 0.0:
        return points
    return points + rng.normal(0.0, std, size=points.shape)


def resample(
    points: np.ndarray, n: int, rng: np.random.Generator, noise: float
) -> np.ndarray:
    """Draw exactly ``n`` rows of ``points`` (M, 3) (with replacement only if M < n), add noise.

    Args:
        noise: standard deviation (m) of isotropic Gaussian noise added to each point.
    """
    if len(points) == 0:
        raise SimulationError("the object is not visible: the point cloud is empty")
    idx = rng.choice(len(points), size=n, replace=len(points) < n)
    return add_noise(points[idx].astype(np.float64), rng, noise)


def surface_points(
    mesh: trimesh.Trimesh,
    pos: np.ndarray,
    quat: np.ndarray,
    n: int,
    rng: np.random.Generator,
) -> np.ndarray:
    """(n, 3) points uniform by area on ``mesh`` (object frame) posed at ``pos`` (3,), ``quat`` (4,) wxyz."""
    tris = np.asarray(mesh.triangles)  # (F, 3, 3)
    area = np.asarray(mesh.area_faces)
    face = rng.choice(len(tris), size=n, p=area / area.sum())
    r1, r2 = rng.random(n), rng.random(n)
    s = np.sqrt(r1)
    bary = np.stack([1.0 - s, s * (1.0 - r2), s * r2], axis=1)  # (n, 3)
    local = np.einsum("nk,nkd->nd", bary, tris[face])
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, np.asarray(quat, dtype=np.float64))
    return local @ rot.reshape(3, 3).T + np.asarray(pos, dtype=np.float64)


def open_renderer(model: mujoco.MjModel, width: int, height: int) -> mujoco.Renderer:
    """An offscreen ``mujoco.Renderer``; a missing GL context becomes an actionable error."""
    try:
        return mujoco.Renderer(model, height, width)
    except mujoco.FatalError as err:
        gl = os.environ.get("MUJOCO_GL", "<unset>")
        raise SimulationError(
            f"cannot create an offscreen OpenGL context (MUJOCO_GL={gl}): {err}. Headless "
            "machines need MUJOCO_GL=egl set before mujoco is first imported (import "
            "dexgrasp_env before mujoco, or export MUJOCO_GL=egl)"
        ) from err


class DepthCameraRig:
    """Fixed depth cameras over the table, fused into a segmented object point cloud (world, m).

    One ``mujoco.Renderer`` of size ``width`` x ``height`` serves every camera; call
    :meth:`close` (or use the rig as a context manager) to free its GL context.

    Args:
        model: compiled scene with the named cameras and a body named ``object``.
        camera_names: cameras to fuse (default: the scene's four ``depth_cam*``).
        width, height: image size in pixels; the model's offscreen buffer must be at least as big.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        camera_names: tuple[str, ...] = DEFAULT_CAMERAS,
        width: int = 320,
        height: int = 240,
    ) -> None:
        cams = [model.camera(i).name for i in range(model.ncam)]
        for name in camera_names:
            if name not in cams:
                raise unknown_name("camera", name, cams)
        if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
            raise InvalidArgumentError(
                f"camera size {width}x{height} exceeds the model's offscreen buffer "
                f"{model.vis.global_.offwidth}x{model.vis.global_.offheight}"
            )
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, OBJECT_BODY)
        if body < 0:
            raise InvalidArgumentError(f"model has no body named {OBJECT_BODY!r}")
        self.camera_names = tuple(camera_names)
        self.width, self.height = int(width), int(height)
        self._cam_ids = [model.camera(n).id for n in camera_names]
        self._rays = [
            _pixel_rays(float(model.cam_fovy[i]), width, height) for i in self._cam_ids
        ]
        self._object_geom = np.zeros(model.ngeom + 1, dtype=bool)
        self._object_geom[:-1] = model.geom_bodyid == body
        self._renderer: mujoco.Renderer | None = open_renderer(model, width, height)

    def _render(self, data: mujoco.MjData, cam: int) -> tuple[np.ndarray, np.ndarray]:
        """Depth (H, W) in m along the optical axis, and the (H, W) object mask, of one camera."""
        r = self._renderer
        if r is None:
            raise InvalidArgumentError("the camera rig is closed")
        r.update_scene(data, camera=cam)
        for (
            flag
        ) in _OFF_FLAGS:  # no effect on depth or ids; shadows alone cost ~4x here
            r.scene.flags[flag] = False
        r.enable_depth_rendering()
        depth = r.render().copy()
        r.disable_depth_rendering()
        r.enable_segmentation_rendering()
        seg = r.render()
        r.disable_segmentation_rendering()
        is_geom = seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM)
        ids = np.where(is_geom, seg[..., 0], -1)  # -1 indexes the trailing False
        return depth, self._object_geom[ids]

    def camera_points(self, data: mujoco.MjData) -> list[np.ndarray]:
        """Per camera, the (M_c, 3) world points of every object pixel (no resampling, no noise)."""
        out = []
        for cam, rays in zip(self._cam_ids, self._rays):
            depth, mask = self._render(data, cam)
            local = rays[mask] * depth[mask][:, None]  # (M, 3) camera frame
            rot = data.cam_xmat[cam].reshape(3, 3)
            out.append(local @ rot.T + data.cam_xpos[cam])
        return out

    def point_cloud(
        self, data: mujoco.MjData, n: int, rng: np.random.Generator, noise: float = 0.0
    ) -> np.ndarray:
        """(n, 3) fused object point cloud, world frame (m); ``noise`` is a Gaussian std (m)."""
        return resample(np.concatenate(self.camera_points(data)), n, rng, noise)

    def close(self) -> None:
        """Free the renderer (idempotent)."""
        renderer, self._renderer = getattr(self, "_renderer", None), None
        if renderer is not None:
            renderer.close()

    def __enter__(self) -> DepthCameraRig:  # noqa: PYI034 - not subclassed
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


__all__ = [
    "DEFAULT_CAMERAS",
    "DepthCameraRig",
    "add_noise",
    "open_renderer",
    "resample",
    "surface_points",
]
