"""The train/test split ignores empty shards (rest poses where nothing certified)."""

from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from dexgrasp_agents.training.split import shard_key, split_shards


def _shard(folder: Path, obj: str, pose: int, rows: int) -> Path:
    path = folder / f"shard-{obj}-{pose:02d}.parquet"
    pq.write_table(pa.table({"x": list(range(rows))}, schema=pa.schema([("x", pa.int64())])), path)
    return path


def test_empty_shards_are_neither_held_out_nor_counted(tmp_path):
    # box: three poses, only pose 2 populated -> one pose of data: train only, never held out.
    # can: three populated poses -> one held out.
    shards = [_shard(tmp_path, "box", p, r) for p, r in ((0, 0), (1, 0), (2, 10))]
    shards += [_shard(tmp_path, "can", p, 5) for p in range(3)]
    for seed in range(8):
        train, test = split_shards(shards, test_per_object=1, min_poses=3, seed=seed)
        train_keys = {shard_key(s) for s in train}
        test_keys = {shard_key(s) for s in test}
        assert ("box", 2) in train_keys
        assert not {("box", 0), ("box", 1)} & (train_keys | test_keys)
        assert [k[0] for k in test_keys] == ["can"]
        assert not train_keys & test_keys
