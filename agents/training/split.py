"""Train/test split by (object, rest pose): whole shards go to one side, never single rows, so
the test set holds rest poses the model never saw."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from dexgrasp_env.errors import InvalidArgumentError

Key = tuple[str, int]


def shard_key(path: str | Path) -> Key:
    """``shard-<object>-<pose>.parquet`` -> (object, pose index)."""
    stem = Path(path).name.removesuffix(".parquet")
    obj, _, pose = stem.removeprefix("shard-").rpartition("-")
    if not stem.startswith("shard-") or not obj or not pose.isdigit():
        raise InvalidArgumentError(f"shard file name {Path(path).name!r} is not "
                                   "'shard-<object>-<pose>.parquet'")
    return obj, int(pose)


def split_keys(keys: Sequence[Key], test_per_object: int = 1, min_poses: int = 3,
               seed: int = 0) -> tuple[list[Key], list[Key]]:
    """Hold out ``test_per_object`` seeded-random rest poses of every object that has at least
    ``min_poses`` poses (objects with fewer stay wholly in training). Returns sorted
    (train keys, test keys), disjoint, together equal to ``keys``."""
    if test_per_object < 0 or min_poses <= test_per_object:
        raise InvalidArgumentError(f"need 0 <= test_per_object < min_poses, got "
                                   f"test_per_object={test_per_object}, min_poses={min_poses}")
    rng = np.random.default_rng(seed)
    by_obj: dict[str, list[int]] = {}
    for obj, pose in sorted(set(keys)):
        by_obj.setdefault(obj, []).append(pose)
    test: list[Key] = []
    for obj, poses in by_obj.items():
        if len(poses) >= min_poses and test_per_object:
            test += [(obj, int(p)) for p in rng.choice(poses, test_per_object, replace=False)]
    train = [k for k in sorted(set(keys)) if k not in set(test)]
    return train, sorted(test)


def split_shards(shards: Sequence[Path], test_per_object: int = 1, min_poses: int = 3,
                 seed: int = 0) -> tuple[list[Path], list[Path]]:
    """:func:`split_keys` applied to the shard files that hold rows.

    A certified dataset can hold empty shards (a rest pose where no grasp certified: the
    cracker box's flat poses, every mustard bottle pose); such a pose is not a pose of the data,
    so it neither counts towards ``min_poses`` nor can be held out (holding one out would leave
    an empty test side for that object while its only populated pose might be held out too)."""
    keys = {shard_key(s): Path(s) for s in shards if pq.ParquetFile(s).metadata.num_rows > 0}
    train, test = split_keys(list(keys), test_per_object, min_poses, seed)
    return [keys[k] for k in train], [keys[k] for k in test]


__all__ = ["shard_key", "split_keys", "split_shards"]
