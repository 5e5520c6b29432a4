"""``subset``: seeded record subsets as datasets of their own (data-size ablations and a random
split of records), nothing lost and nothing duplicated."""

from __future__ import annotations

from pathlib import Path

import pyarrow.parquet as pq
import pytest

from dexgrasp_dataset.io.reader import load
from dexgrasp_dataset.io.shards import list_shards
from dexgrasp_dataset.run.subset import subset
from dexgrasp_env.errors import InvalidArgumentError


def _rows(folder: Path) -> list[tuple]:
    t = load(folder).table(["object", "rest_pose_index", "q"])
    return sorted(zip(t.column("object").to_pylist(), t.column("rest_pose_index").to_pylist(),
                      map(tuple, t.column("q").to_pylist())))


def test_a_random_split_keeps_every_record_once(tiny_dataset, tmp_path: Path) -> None:
    src, _ = tiny_dataset
    s = subset(src, tmp_path / "train", fraction=0.75, rest=tmp_path / "test", seed=1)
    train, test, whole = _rows(tmp_path / "train"), _rows(tmp_path / "test"), _rows(src)
    assert sorted(train + test) == whole and not set(train) & set(test)
    for shard in list_shards(src):  # each pose split in the fraction
        n = pq.ParquetFile(shard).metadata.num_rows
        assert s.kept[shard.name] == round(0.75 * n) and s.rest[shard.name] == n - round(0.75 * n)
    assert load(tmp_path / "train").info["parameters"] == load(src).info["parameters"]
    again = subset(src, tmp_path / "again", fraction=0.75, seed=1)
    assert _rows(tmp_path / "again") == train and again.kept == s.kept  # seeded
    other = subset(src, tmp_path / "other", fraction=0.75, seed=2)
    assert _rows(tmp_path / "other") != train and other.kept == s.kept


def test_a_record_count_is_spread_over_the_poses(tiny_dataset, tmp_path: Path) -> None:
    src, _ = tiny_dataset
    total = len(_rows(src))
    s = subset(src, tmp_path / "n", records=total - 3, seed=0)
    assert len(_rows(tmp_path / "n")) == sum(s.kept.values()) == total - 3
    assert set(_rows(tmp_path / "n")) <= set(_rows(src))
    assert max(s.rest.values()) - min(s.rest.values()) <= 2  # in proportion, not from one pose
    with pytest.raises(InvalidArgumentError, match=f"records must be in \\[1, {total}\\]"):
        subset(src, tmp_path / "big", records=total + 1)
    with pytest.raises(InvalidArgumentError, match="already holds shards"):
        subset(src, tmp_path / "n", records=2)
    with pytest.raises(InvalidArgumentError, match="exactly one of records"):
        subset(src, tmp_path / "both", records=2, fraction=0.5)
