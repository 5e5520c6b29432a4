"""Worker pools: argument errors, and the Ray backend producing the same records."""

from __future__ import annotations

from pathlib import Path

import pyarrow.parquet as pq
import pytest

from conftest import TINY
from dexgrasp_dataset.run.generation import generate
from dexgrasp_dataset.run.pool import make_pool
from dexgrasp_env.errors import InvalidArgumentError, WorkerError
from pool_tasks import die_on_three, raise_on_two, square


def test_pool_arguments() -> None:
    with pytest.raises(InvalidArgumentError, match="workers must be >= 1, got 0"):
        make_pool("process", 0)
    with pytest.raises(InvalidArgumentError, match="unknown backend 'dask'; valid choices: process, ray"):
        make_pool("dask", 1)


@pytest.mark.timeout(300)
def test_a_dead_worker_ends_the_run_with_an_error_instead_of_a_hang() -> None:
    """Before: multiprocessing.Pool replaced the killed worker and waited forever for its task
    (a validate run hung 20 minutes with no message)."""
    pool = make_pool("process", 2)
    try:
        assert sorted(pool.imap_unordered(square, range(5))) == [0, 1, 4, 9, 16]
        with pytest.raises(ValueError, match="task 2 is bad"):  # a task's own error, as raised
            list(pool.imap_unordered(raise_on_two, range(4)))
    finally:
        pool.close()
        pool.join()
    pool = make_pool("process", 2)
    try:
        with pytest.raises(WorkerError, match="a worker process died while running die_on_three"):
            list(pool.imap_unordered(die_on_three, range(6)))
    finally:
        pool.close()
        pool.join()


def test_ray_backend_gives_the_process_backends_records(tiny_dataset, tmp_path: Path) -> None:
    """Ray is a dev dependency (CI runs this, it does not skip): a small local Ray instance with
    two workers writes the records the process backend wrote, byte for byte, and is shut down."""
    import ray

    out, _ = tiny_dataset
    s = generate("sugar_box", tmp_path / "ray", TINY, workers=2, backend="ray", progress=False)
    assert not s.failures and s.records > 0 and not ray.is_initialized()
    shards = sorted(out.glob("shard-*.parquet"))
    assert [p.name for p in sorted((tmp_path / "ray").glob("shard-*.parquet"))] == [p.name for p in shards]
    for shard in shards:
        assert (tmp_path / "ray" / shard.name).read_bytes() == shard.read_bytes(), shard.name
