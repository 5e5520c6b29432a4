"""``dexgrasp-dataset subset``: a seeded subset of a dataset's records, as a dataset of its own.

Two uses: the data-size ablation (train on N of the records: ``records=N``) and a random split of
records (``fraction=0.9`` into one folder, the other 10% into ``rest``: reconstruction on records
never trained on, from the same rest poses). Each shard keeps a seeded random selection of its
rows, in stored order; with ``records=N`` the shards keep ``N x rows / total`` rows each
(largest remainders first, so the counts add up to N), every pose in proportion. The output folders
get the source's ``meta/`` (parameters, objects, rest poses; so ``validate`` and training read
them as they read the source) plus ``meta/subset.json`` naming the source, its manifest digest,
the rule and the seed. Shards are published atomically; an output folder that already holds
shards is refused.
"""

from __future__ import annotations

import hashlib
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from dexgrasp_dataset.io import meta
from dexgrasp_dataset.io.manifest import manifest_path, record_shard
from dexgrasp_dataset.io.shards import list_shards, publish_shard
from dexgrasp_dataset.seeding import stream_rng
from dexgrasp_env.errors import InvalidArgumentError


@dataclass(frozen=True)
class SubsetSummary:
    """Rows kept (``kept``) and left (``rest``) per shard name, and the folders written."""

    kept: dict[str, int]
    rest: dict[str, int]
    out: Path
    rest_out: Path | None


def subset(source: str | Path, out: str | Path, *, records: int | None = None,
           fraction: float | None = None, rest: str | Path | None = None,
           seed: int = 0) -> SubsetSummary:
    """Write a seeded subset of ``source``'s records to ``out`` (and the others to ``rest``).

    Args:
        source: a dataset folder; out: the subset's folder (created, must hold no shard).
        records: keep this many records in all (spread over the shards in proportion), or
        fraction: keep this fraction (0, 1] of each shard's records; exactly one of the two.
        rest: also write the records not kept here (the test side of a random split).
        seed: the selection's seed (each shard's stream derives from it and the shard name).

    Raises:
        InvalidArgumentError: both or neither of ``records`` / ``fraction``, a value out of
            range, ``records`` above the source's total, or an output folder with shards.
    """
    src = Path(source)
    shards = list_shards(src)
    rows = {s.name: pq.ParquetFile(s).metadata.num_rows for s in shards}
    keep = _counts(rows, records, fraction)
    outs = [Path(out)] + ([Path(rest)] if rest is not None else [])
    for folder in outs:
        if list_shards(folder):
            raise InvalidArgumentError(f"{folder} already holds shards; subset writes a new folder")
    for folder in outs:
        _copy_meta(src, folder, {"source": str(src.resolve()), "manifest_sha256": _digest(src),
                                 "records": records, "fraction": fraction, "seed": seed,
                                 "side": "kept" if folder == outs[0] else "rest"})
    for shard in shards:
        table = pq.read_table(shard)
        order = stream_rng(seed, shard.name, 0, "subset").permutation(table.num_rows)
        chosen = np.sort(order[:keep[shard.name]])
        left = np.sort(order[keep[shard.name]:])
        for folder, idx in zip(outs, (chosen, left)):
            publish_shard(table.take(idx), folder / shard.name)
            record_shard(folder, folder / shard.name)
    return SubsetSummary(kept=keep, rest={k: rows[k] - keep[k] for k in rows}, out=outs[0],
                         rest_out=outs[1] if rest is not None else None)


def _counts(rows: dict[str, int], records: int | None, fraction: float | None) -> dict[str, int]:
    """Rows to keep per shard."""
    if (records is None) == (fraction is None):
        raise InvalidArgumentError("give exactly one of records (a count) or fraction (0, 1]")
    total = sum(rows.values())
    if fraction is not None:
        if not 0 < fraction <= 1:
            raise InvalidArgumentError(f"fraction must be in (0, 1], got {fraction}")
        return {k: int(round(fraction * n)) for k, n in rows.items()}
    if not 1 <= records <= total:
        raise InvalidArgumentError(f"records must be in [1, {total}] (the source's records), "
                                   f"got {records}")
    exact = {k: records * n / total for k, n in rows.items()}
    keep = {k: int(np.floor(v)) for k, v in exact.items()}
    for k in sorted(exact, key=lambda k: (keep[k] - exact[k], k))[:records - sum(keep.values())]:
        keep[k] += 1
    return keep


def _copy_meta(src: Path, out: Path, note: dict) -> None:
    """The source's meta/ (not its manifest, task reports or failures) and meta/subset.json."""
    folder = meta.meta_dir(out)
    for f in sorted((src / "meta").glob("*.json")):
        if f.name.startswith(("failed-", "task-")) or f == manifest_path(src):
            continue
        shutil.copyfile(f, folder / f.name)
    meta.write_json(folder / "subset.json", note)


def _digest(src: Path) -> str:
    path = manifest_path(src)
    return hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else ""


__all__ = ["SubsetSummary", "subset"]
