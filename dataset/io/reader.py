"""``load(DIR)``: read a dataset folder as torch-ready batches, with the paper's augmentation.

Augmentation (paper, supplementary "dataset generation" step 6): each sample is moved by a random
horizontal translation and a random rotation about the world z axis (yaw) through the object's
rest position; the point cloud, q's wrist, contacts, normals and forces move together, so an
augmented sample is the same physical grasp of the same object placed elsewhere on the table.

Camera clouds (``camera_clouds=True``; a folder with ``clouds-<object>-<pose>.parquet`` files,
see :mod:`dexgrasp_dataset.run.camera_clouds`): each row's cloud is drawn uniformly among its
rest pose's dataset cloud and its K camera clouds, and the row moves rigidly with its object to
the drawn cloud's object pose (:func:`~dexgrasp_dataset.io.augment.move_to_pose`), before the
augmentation. :meth:`DatasetReader.camera_batches` yields every row with every camera cloud
(evaluation).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.dataset as pads
import pyarrow.parquet as pq
import torch

from dexgrasp_dataset.io.augment import augment_batch, move_to_pose
from dexgrasp_dataset.io.camera_clouds import PoseClouds, read_pose_clouds
from dexgrasp_dataset.io.manifest import require_intact
from dexgrasp_dataset.io.schema import Q_SIZE
from dexgrasp_dataset.io.meta import read_info
from dexgrasp_dataset.io.shards import clouds_path, list_shards
from dexgrasp_env.errors import InvalidArgumentError

ARRAY_SHAPES = {"rest_pose": (7,), "q": (Q_SIZE,), "contacts": (3, 3), "normals": (3, 3),
                "forces": (3, 3), "assignment": (3,)}


def _column(table: pa.Table, name: str, shape: tuple[int, ...]) -> np.ndarray:
    flat = table.column(name).combine_chunks().flatten().to_numpy(zero_copy_only=False)
    return flat.reshape(table.num_rows, *shape)


def _clouds(table: pa.Table) -> list[np.ndarray]:
    col = table.column("point_cloud").combine_chunks()
    offsets = col.offsets.to_numpy()
    pts = col.flatten().flatten().to_numpy(zero_copy_only=False).reshape(-1, 3)
    return [pts[offsets[i]:offsets[i + 1]] for i in range(table.num_rows)]


class DatasetReader:
    """A dataset folder: ``len()``, ``.table()``, ``.info`` and :meth:`batches`.

    Args:
        path: the folder written by ``dexgrasp-dataset generate`` (published shards only).

    Raises:
        InvalidArgumentError: not a dataset folder; DatasetError: a corrupt ``meta/info.json``,
            or a shard whose footer does not read or whose row count is not the manifest's.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.info: dict[str, Any] = read_info(self.path)
        self.shards = list_shards(self.path)
        require_intact(self.path, self.shards)
        self._dataset = pads.dataset([str(s) for s in self.shards], format="parquet")
        self._pose_clouds: dict[tuple[str, int], PoseClouds] = {}

    def pose_clouds(self, object_name: str, pose_index: int) -> PoseClouds:
        """The camera clouds of one (object, rest pose) (read once, then cached)."""
        key = (object_name, int(pose_index))
        if key not in self._pose_clouds:
            self._pose_clouds[key] = read_pose_clouds(clouds_path(self.path, *key))
        return self._pose_clouds[key]

    def __len__(self) -> int:
        return int(self._dataset.count_rows()) if self.shards else 0

    def table(self, columns: list[str] | None = None) -> pa.Table:
        """All rows as one Arrow table (``columns`` to read a subset)."""
        return self._dataset.to_table(columns=columns)

    def batches(self, batch_size: int = 64, *, shuffle: bool = False, augment: bool = False,
                rng: np.random.Generator | None = None, max_translation: float = 0.1,
                dtype: torch.dtype = torch.float32, drop_last: bool = False,
                shards: Sequence[str | Path] | None = None,
                buffer_rows: int = 16384, camera_clouds: bool = False) -> Iterator[dict]:
        """Yield dicts of tensors: ``point_cloud`` (B, N, 3) (N = the batch's largest cloud, padded
        by repeating points; ``point_count`` (B,) has the true sizes), ``q`` (B, 22),
        ``contacts``/``normals``/``forces`` (B, 3, 3), ``assignment`` (B, 3) int64, ``rest_pose``
        (B, 7), ``residual`` (B,), and ``object`` (list of names).

        Streams: record batches are read shard by shard, so at most about ``buffer_rows`` rows
        (plus one record batch) are in memory. With ``shuffle`` the shard order is permuted and
        rows are shuffled within each buffer of ``buffer_rows`` rows (an exact global shuffle
        when the selection fits in one buffer); without it rows come in stored order.

        Args:
            batch_size: rows per batch; shuffle: random row order (needs ``rng``);
            augment: random translation (uniform in +-``max_translation`` m in x and y) and
                yaw (uniform in [-pi, pi)) per sample (needs ``rng``);
            dtype: float dtype of the tensors; drop_last: skip a final short batch;
            shards: read only these shard files (default: all of ``self.shards``);
            buffer_rows: rows held for shuffling (>= 1);
            camera_clouds: each row's cloud drawn uniformly (needs ``rng``) among its pose's
                dataset cloud and its K camera clouds, the row moved to the drawn cloud's object
                pose (module docstring); the batch then has ``cloud_index`` (B,) int64
                (0 = the dataset cloud, j = camera cloud j - 1). Every pose read needs its
                clouds file.
        """
        if batch_size < 1:
            raise InvalidArgumentError(f"batch_size must be >= 1, got {batch_size}")
        if buffer_rows < 1:
            raise InvalidArgumentError(f"buffer_rows must be >= 1, got {buffer_rows}")
        if (shuffle or augment or camera_clouds) and rng is None:
            raise InvalidArgumentError("shuffle, augment and camera_clouds need "
                                       "rng=np.random.Generator(...)")
        choice = "random" if camera_clouds else None
        for t in self._row_chunks(shards, batch_size, shuffle, rng, buffer_rows, drop_last):
            yield self._batch(t, augment, rng, max_translation, dtype, choice)

    def camera_batches(self, batch_size: int = 256, *, shards: Sequence[str | Path] | None = None,
                       dtype: torch.dtype = torch.float32) -> Iterator[dict]:
        """Every row with every camera cloud of its pose, in stored order (no randomness): for
        each shard and each cloud j, batches of :meth:`batches`' layout with the rows moved to
        cloud j's object pose (``cloud_index`` = j + 1)."""
        if batch_size < 1:
            raise InvalidArgumentError(f"batch_size must be >= 1, got {batch_size}")
        for f in [Path(s) for s in (self.shards if shards is None else shards)]:
            table = pq.read_table(f)
            if not table.num_rows:
                continue
            key = (table.column("object")[0].as_py(), int(table.column("rest_pose_index")[0].as_py()))
            for j in range(len(self.pose_clouds(*key))):
                for start in range(0, table.num_rows, batch_size):
                    yield self._batch(table.slice(start, batch_size), False, None, 0.0, dtype, j + 1)

    def _record_batches(self, shards: Sequence[str | Path] | None, shuffle: bool,
                        rng: np.random.Generator | None) -> Iterator[pa.RecordBatch]:
        files = [Path(s) for s in (self.shards if shards is None else shards)]
        if shuffle:
            files = [files[i] for i in rng.permutation(len(files))]
        for f in files:
            yield from pq.ParquetFile(f).iter_batches()

    def _row_chunks(self, shards: Sequence[str | Path] | None, batch_size: int, shuffle: bool,
                    rng: np.random.Generator | None, buffer_rows: int,
                    drop_last: bool) -> Iterator[pa.Table]:
        """Tables of exactly ``batch_size`` rows (the last one may be short unless drop_last)."""
        held: list[pa.RecordBatch] = []
        rows = 0
        limit = max(buffer_rows, batch_size) if shuffle else batch_size
        for rb in self._record_batches(shards, shuffle, rng):
            held.append(rb)
            rows += rb.num_rows
            if rows >= limit:
                table = pa.Table.from_batches(held)
                if shuffle:
                    table = table.take(pa.array(rng.permutation(table.num_rows)))
                full = table.num_rows // batch_size * batch_size
                for start in range(0, full, batch_size):
                    yield table.slice(start, batch_size)
                held, rows = table.slice(full).combine_chunks().to_batches(), table.num_rows - full
        if rows and not (drop_last and rows < batch_size):
            table = pa.Table.from_batches(held)
            if shuffle:
                table = table.take(pa.array(rng.permutation(table.num_rows)))
            for start in range(0, rows, batch_size):
                if not (drop_last and start + batch_size > rows):
                    yield table.slice(start, batch_size)

    def _batch(self, t: pa.Table, augment: bool, rng: np.random.Generator | None,
               max_translation: float, dtype: torch.dtype,
               choice: str | int | None = None) -> dict[str, Any]:
        arrays = {k: _column(t, k, s).astype(np.float64) for k, s in ARRAY_SHAPES.items()}
        clouds = _clouds(t)
        index = None
        if choice is not None:
            arrays, clouds, index = self._camera_rows(t, arrays, clouds, rng, choice)
        count = np.array([len(c) for c in clouds])
        n = int(count.max()) if len(count) else 0
        cloud = np.stack([np.resize(c, (n, 3)) for c in clouds]) if n else np.zeros((len(t), 0, 3))
        arrays["point_cloud"] = cloud
        if augment:
            arrays = augment_batch(arrays, rng, max_translation)
        out: dict[str, Any] = {k: torch.as_tensor(v, dtype=dtype) for k, v in arrays.items()
                               if k != "assignment"}
        out["assignment"] = torch.as_tensor(arrays["assignment"], dtype=torch.int64)
        out["point_count"] = torch.as_tensor(count, dtype=torch.int64)
        out["residual"] = torch.tensor(t.column("residual").to_numpy(), dtype=dtype)
        out["object"] = t.column("object").to_pylist()
        if index is not None:
            out["cloud_index"] = torch.as_tensor(index, dtype=torch.int64)
        return out

    def _camera_rows(self, t: pa.Table, arrays: dict[str, np.ndarray], clouds: list[np.ndarray],
                     rng: np.random.Generator | None, choice: str | int
                     ) -> tuple[dict[str, np.ndarray], list[np.ndarray], np.ndarray]:
        """Rows moved to their drawn (``choice="random"``) or given (int j) camera cloud."""
        names = t.column("object").to_pylist()
        poses = t.column("rest_pose_index").to_numpy()
        sets = [self.pose_clouds(n, p) for n, p in zip(names, poses)]
        for s, n, p, rest in zip(sets, names, poses, arrays["rest_pose"]):
            if not np.allclose(s.rest_pose, rest, atol=1e-5):
                raise InvalidArgumentError(
                    f"the camera clouds of {n} pose {p} were rendered for rest pose "
                    f"{np.round(s.rest_pose, 5).tolist()}, its shard stores "
                    f"{np.round(rest, 5).tolist()}: re-add them to this folder")
        if choice == "random":
            index = rng.integers(0, np.array([len(s) for s in sets]) + 1)
        else:
            index = np.full(len(sets), int(choice))
        moved = {k: v.copy() for k, v in arrays.items()}
        clouds = list(clouds)
        for i in np.flatnonzero(index):
            s, j = sets[i], int(index[i]) - 1
            row = move_to_pose({**{k: v[i] for k, v in arrays.items()},
                                "point_cloud": clouds[i]}, s.object_poses[j], s.clouds[j])
            for k in moved:
                moved[k][i] = row[k]
            clouds[i] = row["point_cloud"]
        return moved, clouds, index


def load(path: str | Path) -> DatasetReader:
    """Open a dataset folder (see :class:`DatasetReader`)."""
    return DatasetReader(path)


__all__ = ["DatasetReader", "load"]
