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
from dexgrasp_dataset.run.pool import InProcessPool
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


class _KilledAfter:
    """An in-process pool whose run is interrupted (as by Ctrl-C) after ``n`` pose parts (None:
    never); ``log`` gets the (pose, part) of each part it runs."""

    def __init__(self, n: int | None, log: list) -> None:
        self.n, self.log, self.pool = n, log, InProcessPool()

    def imap_unordered(self, func, jobs):
        for job in jobs:
            if len(job) == 5:  # a pose part (spec, pose, rest pose, config, part), not a plan
                if len(self.log) == self.n:
                    raise KeyboardInterrupt
                self.log.append((job[1], job[4]))
            yield func(job)

    def close(self) -> None:
        self.pool.close()

    def join(self) -> None:
        pass


@pytest.mark.timeout(600)
def test_a_killed_run_keeps_its_finished_parts_and_resumes_with_the_rest(tmp_path: Path,
                                                                          monkeypatch) -> None:
    import dexgrasp_dataset.run.generation as generation

    cfg = replace(TINY, rest_poses=1, parts_per_pose=3, reach_chunk=64, max_grasps_per_pose=7)
    reference = generate("sugar_box", tmp_path / "whole", cfg, workers=1, progress=False)
    names = sorted(p.name for p in reference.written)
    log: list = []
    monkeypatch.setattr(generation, "make_pool", lambda *a: _KilledAfter(2, log))
    with pytest.raises(KeyboardInterrupt):  # the first pose's parts 0 and 1 finished
        generate("sugar_box", tmp_path / "killed", cfg, workers=1, progress=False)
    first = log[0][0]
    kept = sorted(p.name for p in (tmp_path / "killed" / "meta" / "parts").iterdir())
    assert log == [(first, 0), (first, 1)] and len(kept) == 2, kept
    assert not list((tmp_path / "killed").glob("shard-*"))
    log.clear()
    monkeypatch.setattr(generation, "make_pool", lambda *a: _KilledAfter(None, log))
    resumed = generate("sugar_box", tmp_path / "killed", cfg, workers=1, progress=False)
    assert log[0] == (first, 2) and (first, 0) not in log and (first, 1) not in log
    assert len(log) == 3 * len(names) - 2  # only the parts still missing ran
    assert sorted(p.name for p in resumed.written) == names and len(names) == 2
    for name in names:
        assert (tmp_path / "killed" / name).read_bytes() == (tmp_path / "whole" / name).read_bytes()
    counts = {t["pose_index"]: t["counts"] for t in reference.tasks}
    assert all(t["counts"] == counts[t["pose_index"]] for t in resumed.tasks)  # kept parts' counts too
    assert not list((tmp_path / "killed" / "meta" / "parts").iterdir())  # dropped once published


def test_a_part_file_that_does_not_read_is_deleted_and_run_again(tmp_path: Path) -> None:
    from dexgrasp_dataset.run.part_store import load_parts, part_path

    path = part_path(tmp_path, "sugar_box", 1, 0, 3)
    path.parent.mkdir(parents=True)
    path.write_bytes(b"not an npz file")
    assert load_parts(tmp_path, "sugar_box", 1, 3) == {} and not path.exists()
