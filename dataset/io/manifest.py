"""``meta/manifest.json``: every published shard's row count and content hash.

A shard is listed when it is published (:func:`record_shard`, by the one process that publishes).
:func:`shard_problem` says what is wrong with a shard file against its entry: an unreadable
Parquet footer (a truncated or overwritten file), a row count or a SHA-256 of its bytes other than
the manifest's. ``generate`` checks every shard it would skip and regenerates a broken one;
``dexgrasp-dataset check`` reports them; the readers refuse them (:func:`require_intact`).

A shard on disk without an entry (written before manifests existed, or by a run killed between
publishing it and listing it) is *unlisted*: it was published atomically, so if its footer reads
it is complete, and ``generate`` adopts it into the manifest.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq

from dexgrasp_dataset.io.meta import meta_dir, read_json, write_json
from dexgrasp_env.errors import DatasetError

MANIFEST_VERSION = 1


def manifest_path(out_dir: Path) -> Path:
    """``<out>/meta/manifest.json``."""
    return Path(out_dir) / "meta" / "manifest.json"


def file_sha256(path: Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def read_manifest(out_dir: Path) -> dict[str, dict[str, Any]]:
    """Shard file name -> ``{"rows", "sha256", "bytes"}`` (empty without a manifest).

    Raises:
        DatasetError: the manifest is corrupt (naming it).
    """
    path = manifest_path(out_dir)
    if not path.is_file():
        return {}
    doc = read_json(path)
    shards = doc.get("shards")
    if not isinstance(shards, dict) or not all(
            isinstance(e, dict) and {"rows", "sha256"} <= set(e) for e in shards.values()):
        raise DatasetError(f"{path} must map each shard to its 'rows' and 'sha256'; delete it: "
                           "rerunning generate rebuilds it")
    return shards


def shard_entry(path: Path) -> dict[str, Any]:
    """The manifest entry of a readable shard file (its footer's row count, hash, size)."""
    return {"rows": int(pq.ParquetFile(path).metadata.num_rows), "sha256": file_sha256(path),
            "bytes": Path(path).stat().st_size}


def record_shard(out_dir: Path, path: Path) -> None:
    """List (or update) the published shard ``path`` in the manifest (atomic rewrite)."""
    shards = read_manifest(out_dir)
    shards[Path(path).name] = shard_entry(path)
    meta_dir(out_dir)
    write_json(manifest_path(out_dir), {"version": MANIFEST_VERSION, "shards": shards})


def footer_rows(path: Path) -> int:
    """Rows in a shard's Parquet footer.

    Raises:
        DatasetError: the footer does not read (naming the file).
    """
    try:
        return int(pq.ParquetFile(path).metadata.num_rows)
    except Exception as err:  # noqa: BLE001 - pyarrow raises ArrowInvalid, OSError, ...
        raise DatasetError(f"{path} is not a readable Parquet shard ({type(err).__name__}: "
                           f"{err})") from err


def shard_problem(path: Path, entry: dict[str, Any] | None, *, full: bool = True) -> str | None:
    """What is wrong with the shard file ``path`` given its manifest ``entry`` (None: unlisted,
    only the footer is checked), or None if nothing; ``full`` also compares the content hash."""
    try:
        rows = footer_rows(path)
    except DatasetError as err:
        return str(err).split(" is ", 1)[-1]  # "not a readable Parquet shard (...)"
    if entry is None:
        return None
    if rows != int(entry["rows"]):
        return f"holds {rows} rows, the manifest lists {entry['rows']}"
    if full:
        digest = file_sha256(path)
        if digest != entry["sha256"]:
            return f"content hash {digest[:12]}... differs from the manifest's {entry['sha256'][:12]}..."
    return None


def require_intact(out_dir: Path, shards: list[Path]) -> None:
    """Raise unless every shard's footer reads and its row count is the manifest's (a cheap check
    for readers; ``dexgrasp-dataset check`` compares the hashes too).

    Raises:
        DatasetError: naming every broken shard and what to do.
    """
    manifest = read_manifest(out_dir)
    bad = {p.name: why for p in shards
           if (why := shard_problem(p, manifest.get(p.name), full=False)) is not None}
    if bad:
        listed = "; ".join(f"{name}: {why}" for name, why in sorted(bad.items()))
        raise DatasetError(f"{out_dir} has {len(bad)} broken shard(s): {listed}. Rerun the same "
                           "'dexgrasp-dataset generate' command to regenerate them "
                           "('dexgrasp-dataset check DIR' lists every problem)")


__all__ = ["MANIFEST_VERSION", "file_sha256", "footer_rows", "manifest_path", "read_manifest",
           "record_shard", "require_intact", "shard_entry", "shard_problem"]
