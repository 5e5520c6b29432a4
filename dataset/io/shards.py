"""Shard files: names, atomic publish (temporary file + ``os.replace``), resume, stale cleanup.

A shard is visible under its final name only once completely written and fsynced, so a reader (or
a resumed run) never sees half a shard. Temporary files start with ``.`` so ``pyarrow.dataset``
and the reader ignore them.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

_SAFE = re.compile(r"[^A-Za-z0-9_.]+")
SHARD_GLOB = "shard-*.parquet"
CLOUDS_GLOB = "clouds-*.parquet"


def safe_name(name: str) -> str:
    """A file-name-safe form of an object name (``ycb:sugar_box`` -> ``ycb_sugar_box``)."""
    return _SAFE.sub("_", name).strip("_") or "object"


def shard_path(out_dir: Path, object_name: str, pose_index: int) -> Path:
    """``<out>/shard-<object>-<pose:02d>.parquet``."""
    return Path(out_dir) / f"shard-{safe_name(object_name)}-{pose_index:02d}.parquet"


def clouds_path(out_dir: Path, object_name: str, pose_index: int) -> Path:
    """``<out>/clouds-<object>-<pose:02d>.parquet``: the camera clouds of that shard's rest pose."""
    return Path(out_dir) / f"clouds-{safe_name(object_name)}-{pose_index:02d}.parquet"


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temporary sibling, fsync, ``os.replace``)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    _fsync_dir(path.parent)


def publish_shard(table: pa.Table, path: Path) -> None:
    """Write ``table`` as Parquet (zstd) to ``path`` atomically."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    pq.write_table(table, tmp, compression="zstd")
    with open(tmp, "rb+") as fh:
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    _fsync_dir(path.parent)


def remove_stale_temporaries(out_dir: Path) -> list[Path]:
    """Delete temporaries left by a killed run (``.*.tmp-<pid>``); returns what was removed."""
    removed = []
    for root in (Path(out_dir), Path(out_dir) / "meta", Path(out_dir) / "meta" / "parts"):
        for tmp in root.glob(".*.tmp-*") if root.is_dir() else []:
            tmp.unlink(missing_ok=True)
            removed.append(tmp)
    return removed


def list_shards(out_dir: Path) -> list[Path]:
    """The published shards of a dataset folder, sorted by name."""
    return sorted(Path(out_dir).glob(SHARD_GLOB))


def list_clouds(out_dir: Path) -> list[Path]:
    """The published camera-cloud files of a dataset folder, sorted by name."""
    return sorted(Path(out_dir).glob(CLOUDS_GLOB))


__all__ = [
    "CLOUDS_GLOB",
    "SHARD_GLOB",
    "clouds_path",
    "list_clouds",
    "atomic_write_bytes",
    "list_shards",
    "publish_shard",
    "remove_stale_temporaries",
    "safe_name",
    "shard_path",
]
