"""From reader batches to model inputs: FPS resampling, jitter, the object-centred frame."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pyarrow.parquet as pq
import torch

from dexgrasp_agents.models.config import CVAEConfig
from dexgrasp_agents.models.cvae import resample
from dexgrasp_agents.models.frames import object_frame, to_local
from dexgrasp_agents.models.pointnet2 import farthest_point_sample, gather


class FPSCache:
    """FPS orders of training clouds, computed once per (distinct cloud, start point).

    A dataset stores one cloud per (object, rest pose) and augmentation moves it rigidly
    (yaw about world z, horizontal shift), which leaves FPS indices unchanged; so the orders are
    keyed by what augmentation leaves unchanged: the object, the point count, the rest height
    (pose z; the shift has no z part, so it is bit-identical) and the world-up axis seen from
    the object (row 2 of the pose's rotation; invariant under yaw). Batches with camera clouds
    (``cloud_index``: the K camera clouds of a pose share its up axis and height) add the cloud
    index to the key. The cache gives exactly the indices :func:`resample` would compute: an
    order is computed the first time its (cloud, start) is asked for (the missing ones of a
    batch together, per point count), so a 1,024-point camera cloud costs only the starts that
    training draws, not all 1,024. It holds at most ``max_clouds`` clouds (cleared when full)."""

    def __init__(self, n: int, max_clouds: int = 1024) -> None:
        self.n, self.max_clouds = n, max_clouds
        self._orders: dict[tuple, dict[int, torch.Tensor]] = {}

    @staticmethod
    def key(obj: str, count: int, rest_pose: torch.Tensor, cloud: int | None = None) -> tuple:
        w, x, y, z = (float(v) for v in rest_pose[3:7])
        up = (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y))
        key = (obj, count, round(float(rest_pose[2]), 6), *(round(u, 3) + 0.0 for u in up))
        return key if cloud is None else (*key, int(cloud))

    def indices(self, batch: dict, start: torch.Tensor) -> torch.Tensor:
        """(B, n) FPS indices of the batch's clouds from the (B,) start points."""
        clouds = batch.get("cloud_index")
        counts = batch["point_count"].tolist()
        keys = [self.key(obj, count, batch["rest_pose"][b], None if clouds is None else int(clouds[b]))
                for b, (obj, count) in enumerate(zip(batch["object"], counts))]
        if len(set(self._orders) | set(keys)) > self.max_clouds:
            self._orders.clear()
        missing: dict[int, dict[tuple, int]] = {}  # count -> {(key, start): row}
        for b, key in enumerate(keys):
            self._orders.setdefault(key, {})
            s = int(start[b])
            if s not in self._orders[key]:
                missing.setdefault(counts[b], {}).setdefault((key, s), b)
        for count, todo in missing.items():
            rows = list(todo.values())
            clouds_ = torch.stack([batch["point_cloud"][b, :count] for b in rows])
            orders = _fps_all(clouds_, self.n, torch.as_tensor([s for _, s in todo], dtype=torch.long))
            for ((key, s), _), order in zip(todo.items(), orders):
                self._orders[key][s] = order
        return torch.stack([self._orders[key][int(start[b])] for b, key in enumerate(keys)])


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


def data_fingerprint(data_dir: Path, shards: list[Path], clouds: list[Path] | None = None) -> str:
    """sha256 of meta/info.json and each shard's (name, rows, bytes): changes with the data.
    ``clouds``: camera-cloud files (a run trained on them) are hashed the same way, after
    ``meta/camera_clouds.json``; None (a run without them) gives the fingerprint of before."""
    h = hashlib.sha256()
    info = Path(data_dir) / "meta" / "info.json"
    h.update(info.read_bytes() if info.is_file() else b"")
    files = sorted(shards, key=lambda p: p.name)
    if clouds is not None:
        settings = Path(data_dir) / "meta" / "camera_clouds.json"
        h.update(settings.read_bytes() if settings.is_file() else b"")
        files += sorted(clouds, key=lambda p: p.name)
    for s in files:
        h.update(json.dumps([s.name, pq.ParquetFile(s).metadata.num_rows,
                             s.stat().st_size]).encode())
    return h.hexdigest()[:16]


__all__ = ["FPSCache", "data_fingerprint", "prepare", "shard_rows"]
