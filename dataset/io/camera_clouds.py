"""Reading a dataset's camera clouds (``clouds-<object>-<pose>.parquet``) and their settings.

Each (object, rest pose) may carry K fused camera clouds rendered the way DexGrasp-v0 observes,
each at its own object pose (the rest pose turned by a yaw and shifted on the table; see
:mod:`dexgrasp_dataset.run.camera_clouds`). ``meta/camera_clouds.json`` holds the settings they
were rendered with (K, yaw and shift ranges, point count, cameras); a run asking for other
settings on the same folder is refused.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq

from dexgrasp_dataset.io.meta import meta_dir, read_json, write_json
from dexgrasp_env.errors import InvalidArgumentError

SETTINGS_FILE = "camera_clouds.json"


@dataclass(frozen=True)
class PoseClouds:
    """The K camera clouds of one (object, rest pose).

    Attributes:
        rest_pose: (7,) the dataset's rest pose (position m, quaternion w, x, y, z; world).
        object_poses: (K, 7) the pose each cloud was rendered at (same layout).
        clouds: K arrays (n_k, 3), world frame, m.
    """

    rest_pose: np.ndarray
    object_poses: np.ndarray
    clouds: list[np.ndarray]

    def __len__(self) -> int:
        return len(self.clouds)


def read_pose_clouds(path: str | Path) -> PoseClouds:
    """Read one ``clouds-*.parquet`` file (rows in cloud-index order)."""
    path = Path(path)
    if not path.is_file():
        raise InvalidArgumentError(
            f"no camera clouds at {path}; add them with `dexgrasp-dataset add-camera-clouds "
            f"{path.parent} --camera-clouds K` (or generate with --camera-clouds K)")
    t = pq.read_table(path)
    order = np.argsort(t.column("cloud_index").to_numpy())
    col = t.column("point_cloud").combine_chunks()
    offsets = col.offsets.to_numpy()
    pts = col.flatten().flatten().to_numpy(zero_copy_only=False).reshape(-1, 3).astype(np.float64)
    clouds = [pts[offsets[i]:offsets[i + 1]] for i in order]
    poses = np.array(t.column("object_pose").to_pylist(), float).reshape(-1, 7)[order]
    rest = np.array(t.column("rest_pose").to_pylist()[0], float) if t.num_rows else np.zeros(7)
    return PoseClouds(rest, poses, clouds)


def settings_path(out_dir: Path) -> Path:
    """``<out>/meta/camera_clouds.json``."""
    return meta_dir(out_dir) / SETTINGS_FILE


def read_settings(out_dir: Path) -> dict[str, Any] | None:
    """The stored camera-cloud settings of a dataset folder, or None if it has none."""
    path = Path(out_dir) / "meta" / SETTINGS_FILE
    return read_json(path) if path.is_file() else None


def write_settings(out_dir: Path, settings: dict[str, Any]) -> None:
    """Store the settings, or check them against the stored ones (InvalidArgumentError naming
    the differences: clouds rendered with other settings would be mixed in one folder)."""
    old = read_settings(out_dir)
    if old is not None:
        diff = sorted(k for k in set(old) | set(settings) if old.get(k) != settings.get(k))
        if diff:
            changes = ", ".join(f"{k}: {old.get(k)!r} -> {settings.get(k)!r}" for k in diff)
            raise InvalidArgumentError(
                f"{out_dir} holds camera clouds rendered with other settings ({changes}); use "
                f"the stored ones (--camera-clouds {old.get('k')}) or a copy of the folder")
        return
    write_json(settings_path(out_dir), settings)


__all__ = ["PoseClouds", "SETTINGS_FILE", "read_pose_clouds", "read_settings", "settings_path",
           "write_settings"]
