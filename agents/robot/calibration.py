"""The camera calibration file: which depth cameras, and where each one is in the base frame.

YAML (``.yaml``/``.yml``) or JSON, one mapping (docs/robot.md has an example)::

    frame: base                      # required: extrinsics are given in the robot base frame
    depth_range: [0.1, 1.5]          # optional, m: valid depth along the optical axis
    cameras:
      - name: front                  # required, unique
        serial: "123622270136"       # required: the RealSense serial number
        width: 640                   # optional (default 640 x 480 at 30 fps)
        height: 480
        fps: 30
        T_base_camera:               # required: the optical frame (x right, y down, z forward)
          - [0.0, -0.5, 0.866, 0.1]  #   in the base frame, 4 x 4, metres
          - [-1.0, 0.0, 0.0, 0.0]
          - [0.0, -0.866, -0.5, 0.6]
          - [0.0, 0.0, 0.0, 1.0]
        intrinsics: {fx: 615.0, fy: 615.0, cx: 320.0, cy: 240.0}   # optional: else the device's

``T_base_camera`` is what a hand-eye or a checkerboard calibration gives; its rotation must be
orthonormal (checked).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dexgrasp_agents.robot.cameras import Intrinsics
from dexgrasp_agents.robot.config import read_mapping
from dexgrasp_agents.robot.frames import as_transform
from dexgrasp_env.errors import InvalidArgumentError


@dataclass(frozen=True)
class CameraCalibration:
    """One calibrated depth camera (see the module docstring for the fields' meaning)."""

    name: str
    serial: str
    t_base_camera: np.ndarray
    width: int = 640
    height: int = 480
    fps: int = 30
    intrinsics: Intrinsics | None = None


@dataclass(frozen=True)
class Calibration:
    """The whole file: its cameras and the valid depth range (m)."""

    cameras: tuple[CameraCalibration, ...]
    depth_range: tuple[float, float] = (0.1, 1.5)


def _camera(entry: Any, i: int) -> CameraCalibration:
    if not isinstance(entry, dict):
        raise InvalidArgumentError(f"cameras[{i}] must be a mapping, got {type(entry).__name__}")
    for key in ("name", "serial", "T_base_camera"):
        if key not in entry:
            raise InvalidArgumentError(f"cameras[{i}] lacks the required key {key!r} (required: "
                                       "name, serial, T_base_camera)")
    width, height = int(entry.get("width", 640)), int(entry.get("height", 480))
    intr = entry.get("intrinsics")
    if intr is not None:
        intr = Intrinsics(float(intr["fx"]), float(intr["fy"]), float(intr["cx"]),
                          float(intr["cy"]), width, height)
    t = as_transform(f"cameras[{i}].T_base_camera", entry["T_base_camera"])
    return CameraCalibration(str(entry["name"]), str(entry["serial"]), t, width, height,
                             int(entry.get("fps", 30)), intr)


def load_calibration(path: str | Path) -> Calibration:
    """The calibration in ``path`` (see the module docstring).

    Raises:
        AssetError: the file is missing or does not parse.
        InvalidArgumentError: a missing key, a frame other than ``base``, no cameras, duplicate
            names, or a transform that is not rigid.
    """
    data = read_mapping(path, "camera calibration")
    if data.get("frame") != "base":
        raise InvalidArgumentError(f"calibration {str(path)!r}: 'frame' must be 'base' (the "
                                   f"extrinsics' frame), got {data.get('frame')!r}")
    entries = data.get("cameras")
    if not isinstance(entries, list) or not entries:
        raise InvalidArgumentError(f"calibration {str(path)!r}: 'cameras' must be a non-empty "
                                   "list")
    cameras = tuple(_camera(e, i) for i, e in enumerate(entries))
    names = [c.name for c in cameras]
    if len(set(names)) != len(names):
        raise InvalidArgumentError(f"calibration {str(path)!r}: camera names must be unique, "
                                   f"got {names}")
    lo, hi = (float(v) for v in data.get("depth_range", (0.1, 1.5)))
    if not 0 <= lo < hi:
        raise InvalidArgumentError(f"calibration {str(path)!r}: depth_range must be [min, max] "
                                   f"m with 0 <= min < max, got {[lo, hi]}")
    return Calibration(cameras, (lo, hi))


__all__ = ["Calibration", "CameraCalibration", "load_calibration"]
