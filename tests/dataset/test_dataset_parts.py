"""A pose task in parts: the parts split the candidate order, the cap and the budgets, and merge
into one shard whose records do not depend on the worker count."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from conftest import TINY
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.run.generation import generate
from dexgrasp_dataset.run.parts import part_candidates, share
from dexgrasp_env.errors import InvalidArgumentError


def test_parts_take_disjoint_chunks_and_shares_that_add_up() -> None:
    asg = np.arange(23 * 3).reshape(23, 3)
    pieces = [part_candidates(asg, 4, j, 3) for j in range(3)]
    rows = np.concatenate(pieces)
    assert sorted(map(tuple, rows)) == sorted(map(tuple, asg))  # every candidate once
    assert [len(p) for p in pieces] == [8, 8, 7]
    np.testing.assert_array_equal(pieces[1][:4], asg[4:8])  # part 1 starts at the 2nd chunk
    np.testing.assert_array_equal(pieces[1][4:], asg[16:20])
    assert [share(10, j, 3) for j in range(3)] == [4, 3, 3] and share(None, 0, 3) is None
    with pytest.raises(InvalidArgumentError, match="parts_per_pose must be >= 1, got 0"):
        GenerateConfig(parts_per_pose=0)


@pytest.mark.timeout(600)
def test_a_pose_in_parts_gives_one_shard_whatever_the_workers(tmp_path: Path) -> None:
    cfg = replace(TINY, rest_poses=1, parts_per_pose=3, reach_chunk=64, max_grasps_per_pose=7)
    one = generate("sugar_box", tmp_path / "w1", cfg, workers=1, progress=False)
    two = generate("sugar_box", tmp_path / "w2", cfg, workers=2, progress=False)
    assert not one.failures and not two.failures
    names = sorted(p.name for p in one.written)
    assert names == sorted(p.name for p in two.written) and names
    for name in names:
        assert (tmp_path / "w1" / name).read_bytes() == (tmp_path / "w2" / name).read_bytes(), name
        a = pq.read_table(tmp_path / "w1" / name)
        assert 0 < a.num_rows <= 7
        assignments = [tuple(x) for x in a.column("assignment").to_pylist()]
        assert len(set(assignments)) == len(assignments)  # no candidate twice
    for task in one.tasks:  # one merged report per pose: its parts' counts summed
        shard = tmp_path / "w1" / f"shard-sugar_box-{task['pose_index']:02d}.parquet"
        assert task["counts"]["records"] == pq.read_table(shard).num_rows
    assert len(one.tasks) == len(names)
    whole = generate("sugar_box", tmp_path / "p1", replace(cfg, parts_per_pose=1), workers=1,
                     progress=False)
    assert whole.records > 0  # the same pose in one part is a different (valid) selection
