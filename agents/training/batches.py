"""From reader batches to model inputs: FPS resampling, jitter, the object-centred frame."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import torch

from dexgrasp_agents.models.config import CVAEConfig
from dexgrasp_agents.models.cvae import resample
from dexgrasp_agents.models.frames import object_frame, to_local
from dexgrasp_agents.models.pointnet2 import farthest_point_sample, gather


class FPSCache:
    """FPS orders of training clouds for every start point, computed once per distinct cloud.

    A dataset stores one cloud per (object, rest pose) and augmentation moves it rigidly
    (yaw about world z, horizontal shift), which leaves FPS indices unchanged; so the orders are
    keyed by what augmentation leaves unchanged: the object, the point count, the rest height
    (pose z; the shift has no z part, so it is bit-identical) and the world-up axis seen from
    the object (row 2 of the pose's rotation; invariant under yaw). The cache gives exactly the
    indices :func:`resample` would compute, at no per-batch cost; it holds at most
    ``max_clouds`` clouds (cleared when full)."""

    def __init__(self, n: int, max_clouds: int = 1024) -> None:
        self.n, self.max_clouds = n, max_clouds
        self._orders: dict[tuple, torch.Tensor] = {}

    @staticmethod
    def key(obj: str, count: int, rest_pose: torch.Tensor) -> tuple:
        w, x, y, z = (float(v) for v in rest_pose[3:7])
        up = (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y))
        return (obj, count, round(float(rest_pose[2]), 6), *(round(u, 3) + 0.0 for u in up))

    def indices(self, batch: dict, start: torch.Tensor) -> torch.Tensor:
        """(B, n) FPS indices of the batch's clouds from the (B,) start points."""
        rows = []
        for b, (obj, count) in enumerate(zip(batch["object"], batch["point_count"].tolist())):
            key = self.key(obj, count, batch["rest_pose"][b])
            if key not in self._orders:
                if len(self._orders) >= self.max_clouds:
                    self._orders.clear()
                cloud = batch["point_cloud"][b, :count]
                self._orders[key] = _fps_all(cloud.expand(count, -1, -1), self.n,
                                             torch.arange(count))
            rows.append(self._orders[key][start[b]])
        return torch.stack(rows)


def _fps_all(clouds: torch.Tensor, n: int, starts: torch.Tensor) -> torch.Tensor:
    m = min(n, clouds.shape[1])
    idx = torch.cat([farthest_point_sample(clouds[i:i + 64], m, starts[i:i + 64])
                     for i in range(0, len(clouds), 64)])
    return idx.repeat(1, -(-n // m))[:, :n] if m < n else idx


def prepare(batch: dict, cfg: CVAEConfig, gen: torch.Generator | None, jitter: float = 0.0,
            device: str | torch.device = "cpu", cache: FPSCache | None = None
            ) -> tuple[torch.Tensor, torch.Tensor]:
    """Reader batch -> (local clouds (B, num_points, 3), local contacts (B, 3, 3)).

    With ``gen`` (training) each cloud is resampled by FPS from a random start among its true
    points and jittered by N(0, jitter^2) per coordinate (m); without it (evaluation) FPS starts
    at point 0 and nothing is random. ``cache`` (same results, faster) reuses FPS orders."""
    cloud, count = batch["point_cloud"], batch["point_count"]
    start = None
    if gen is not None:
        start = (torch.rand(len(count), generator=gen, dtype=torch.float64) * count).long()
    if cache is not None:
        s = torch.zeros(len(count), dtype=torch.long) if start is None else start
        cloud = gather(cloud, cache.indices(batch, s))
    else:
        cloud = resample(cloud, cfg.num_points, start)
    if gen is not None and jitter > 0:
        cloud = cloud + jitter * torch.randn(cloud.shape, generator=gen, dtype=cloud.dtype)
    origin, rot = object_frame(cloud, cfg.canonical_yaw)
    local = to_local(cloud, origin, rot)
    contacts = to_local(batch["contacts"], origin, rot)
    return local.to(device), contacts.to(device)


def shard_rows(shards: list[Path]) -> int:
    """Rows in these shard files (Parquet footers only)."""
    return sum(pq.ParquetFile(s).metadata.num_rows for s in shards)


def data_fingerprint(data_dir: Path, shards: list[Path]) -> str:
    """sha256 of meta/info.json and each shard's (name, rows, bytes): changes with the data."""
    h = hashlib.sha256()
    info = Path(data_dir) / "meta" / "info.json"
    h.update(info.read_bytes() if info.is_file() else b"")
    for s in sorted(shards, key=lambda p: p.name):
        h.update(json.dumps([s.name, pq.ParquetFile(s).metadata.num_rows,
                             s.stat().st_size]).encode())
    return h.hexdigest()[:16]


__all__ = ["FPSCache", "data_fingerprint", "prepare", "shard_rows"]
