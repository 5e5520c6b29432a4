"""Fusing calibrated depth cameras into one point cloud in the robot base frame.

Each camera gives a depth image (H, W) in metres along its optical axis; with its pinhole
intrinsics (OpenCV convention: pixel (u, v) of row v, column u sees the camera-frame point
``((u - cx) / fx, (v - cy) / fy, 1) * depth``, x right, y down, z forward) and its extrinsics
``T_base_camera`` (4, 4; the camera's optical frame in the base frame, from the calibration
file, docs/robot.md) every valid pixel becomes a base-frame point. The clouds of all cameras are
concatenated, cropped to a box, and optionally subsampled. The same code serves the RealSense
cameras of :class:`~dexgrasp_agents.robot.franka_allegro.FrankaAllegroRobot` and the simulated
cameras of :class:`~dexgrasp_agents.robot.sim.SimRobot`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from dexgrasp_agents.robot.frames import as_transform, transform_points
from dexgrasp_env.errors import InvalidArgumentError


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics: focal lengths ``fx``, ``fy`` and principal point ``cx``, ``cy`` in
    pixels, image ``width`` x ``height`` px (OpenCV convention, see the module docstring)."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    def __post_init__(self) -> None:
        if not (self.fx > 0 and self.fy > 0 and self.width > 0 and self.height > 0):
            raise InvalidArgumentError(f"intrinsics need fx, fy, width, height > 0, got {self}")

    @classmethod
    def from_fovy(cls, fovy_deg: float, width: int, height: int) -> Intrinsics:
        """Square pixels, vertical field of view ``fovy_deg``, principal point at the centre
        (a MuJoCo camera)."""
        f = 0.5 * height / np.tan(np.deg2rad(fovy_deg) / 2.0)
        return cls(f, f, 0.5 * width - 0.5, 0.5 * height - 0.5, int(width), int(height))


@dataclass(frozen=True)
class DepthFrame:
    """One camera's depth image and where it was taken from.

    Attributes:
        depth: (H, W) metres along the optical axis; 0, NaN or out-of-range pixels are invalid.
        intrinsics: the camera's :class:`Intrinsics` (H, W must match ``depth``).
        t_base_camera: (4, 4) the camera optical frame in the base frame.
        name: the camera's name (for messages and logs).
    """

    depth: np.ndarray
    intrinsics: Intrinsics
    t_base_camera: np.ndarray
    name: str = "camera"


def depth_to_points(depth: np.ndarray, intrinsics: Intrinsics,
                    depth_range: tuple[float, float] = (0.05, 3.0)) -> np.ndarray:
    """Camera-frame points (M, 3) m of the pixels of ``depth`` (H, W) whose depth lies in
    ``depth_range`` (m)."""
    depth = np.asarray(depth, float)
    if depth.shape != (intrinsics.height, intrinsics.width):
        raise InvalidArgumentError(f"depth image shape {depth.shape} does not match the "
                                   f"intrinsics ({intrinsics.height}, {intrinsics.width})")
    v, u = np.nonzero(np.isfinite(depth) & (depth >= depth_range[0]) & (depth <= depth_range[1]))
    z = depth[v, u]
    return np.stack([(u - intrinsics.cx) / intrinsics.fx * z,
                     (v - intrinsics.cy) / intrinsics.fy * z, z], axis=1)


def fuse_depth_frames(frames: Sequence[DepthFrame], *,
                      depth_range: tuple[float, float] = (0.05, 3.0),
                      crop: tuple[Sequence[float], Sequence[float]] | None = None,
                      max_points: int | None = None,
                      rng: np.random.Generator | None = None) -> np.ndarray:
    """The fused base-frame cloud (N, 3) m of several calibrated depth frames.

    Args:
        frames: one :class:`DepthFrame` per camera.
        depth_range: (min, max) m of valid depth.
        crop: ((x, y, z) min, (x, y, z) max) m, base frame; points outside are dropped.
        max_points: subsample (without replacement, by ``rng``) to at most this many points.

    Raises:
        InvalidArgumentError: no frames, a bad extrinsic, a bad crop, or ``max_points`` without
            ``rng``.
    """
    if not frames:
        raise InvalidArgumentError("fuse_depth_frames needs at least one depth frame")
    clouds = []
    for frame in frames:
        t = as_transform(f"T_base_camera of {frame.name!r}", frame.t_base_camera)
        clouds.append(transform_points(t, depth_to_points(frame.depth, frame.intrinsics,
                                                          depth_range)))
    points = np.concatenate(clouds)
    if crop is not None:
        lo, hi = (np.asarray(c, float) for c in crop)
        if lo.shape != (3,) or hi.shape != (3,) or np.any(lo >= hi):
            raise InvalidArgumentError(f"crop must be ((x, y, z) min, (x, y, z) max) with "
                                       f"min < max, got {crop}")
        points = points[np.all((points >= lo) & (points <= hi), axis=1)]
    if max_points is not None and len(points) > max_points:
        if rng is None:
            raise InvalidArgumentError("max_points needs rng= (an np.random.Generator)")
        points = points[rng.choice(len(points), size=int(max_points), replace=False)]
    return points


__all__ = ["DepthFrame", "Intrinsics", "depth_to_points", "fuse_depth_frames"]
