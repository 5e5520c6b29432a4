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
import pyarrow as pa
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
        clouds: K arrays (n_k, 3), world frame, m: the fused camera clouds as observed.
        model_clouds: K arrays (m_k, 3), world frame, m: what the planners' perception
            (:func:`dexgrasp_env.perception.perceive`) kept of each, the cloud the planner's CVAE
            receives ((0, 3) where perception refused it); None for files written before the
            clouds carried the model.
        model_digests: K digests of the object models perception built (``""`` where it
            refused); None likewise.
    """

    rest_pose: np.ndarray
    object_poses: np.ndarray
    clouds: list[np.ndarray]
    model_clouds: list[np.ndarray] | None = None
    model_digests: list[str] | None = None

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
    poses = np.array(t.column("object_pose").to_pylist(), float).reshape(-1, 7)[order]
    rest = np.array(t.column("rest_pose").to_pylist()[0], float) if t.num_rows else np.zeros(7)
    if "model_cloud" not in t.column_names:  # written before the clouds carried the model
        return PoseClouds(rest, poses, _clouds(t, "point_cloud", order))
    digests = t.column("model_digest").to_pylist()
    return PoseClouds(rest, poses, _clouds(t, "point_cloud", order), _clouds(t, "model_cloud", order),
                      [str(digests[i]) for i in order])


def _clouds(t: pa.Table, column: str, order: np.ndarray) -> list[np.ndarray]:
    """The (n_i, 3) float64 clouds of a list-of-points column, in ``order``."""
    col = t.column(column).combine_chunks()
    offsets = col.offsets.to_numpy()
    pts = col.flatten().flatten().to_numpy(zero_copy_only=False).reshape(-1, 3).astype(np.float64)
    return [pts[offsets[i]:offsets[i + 1]] for i in order]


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
        if "perception" in diff and "perception" not in old:
            raise InvalidArgumentError(
                f"{out_dir} holds camera clouds rendered before the clouds carried the planners' "
                f"perceived model (its meta/{SETTINGS_FILE} has no 'perception'); they still read, "
                f"but to add clouds delete its clouds-*.parquet files and meta/{SETTINGS_FILE} "
                "(they are rendered again, with the model) or use a copy of the folder")
        if diff:
            changes = ", ".join(f"{k}: {old.get(k)!r} -> {settings.get(k)!r}" for k in diff)
            raise InvalidArgumentError(
                f"{out_dir} holds camera clouds rendered with other settings ({changes}); use "
                f"the stored ones (--camera-clouds {old.get('k')}) or a copy of the folder")
        return
    write_json(settings_path(out_dir), settings)


__all__ = ["PoseClouds", "SETTINGS_FILE", "read_pose_clouds", "read_settings", "settings_path",
           "write_settings"]
