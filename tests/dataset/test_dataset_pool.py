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


def test_an_address_needs_the_ray_backend() -> None:
    with pytest.raises(InvalidArgumentError, match="address '10.0.0.1:6379' names a Ray cluster; "
                                                   "it needs backend 'ray', got 'process'"):
        make_pool("process", 2, address="10.0.0.1:6379")


@pytest.mark.timeout(600)
def test_a_ray_cluster_at_an_address_gives_the_process_backends_records(
        tiny_dataset, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A two-node cluster on this machine: a head that runs no task (0 CPUs) and one worker
    node with 2 CPUs, reached by its address as a user passes ``--address``. Every task must
    run on the worker node, and the shards are the process backend's, byte for byte. The address
    wins over ``RAY_ADDRESS`` (set here to a port nothing listens on)."""
    import ray
    from ray.cluster_utils import Cluster

    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 0},
                      enable_token_auth=False)
    try:
        cluster.add_node(num_cpus=2)
        cluster.wait_for_nodes()
        out, _ = tiny_dataset
        monkeypatch.setenv("RAY_ADDRESS", "127.0.0.1:9")
        s = generate("sugar_box", tmp_path / "cluster", TINY, workers=2, backend="ray",
                     address=cluster.address, progress=False)
        assert not s.failures and s.records > 0 and not ray.is_initialized()
        shards = sorted(out.glob("shard-*.parquet"))
        got = sorted((tmp_path / "cluster").glob("shard-*.parquet"))
        assert [p.name for p in got] == [p.name for p in shards]
        for shard in shards:
            assert (tmp_path / "cluster" / shard.name).read_bytes() == shard.read_bytes(), shard.name
        # the pool's two actors are in this cluster's actor table (the public state API needs
        # Ray's dashboard, which is not installed); the head has no CPU to run them
        monkeypatch.delenv("RAY_ADDRESS")
        ray.init(address=cluster.address, log_to_driver=False)
        actors = [a for a in ray._private.state.actors().values()
                  if "PoolActor" in a["ActorClassName"]]
        assert len(actors) == 2, actors
    finally:
        ray.shutdown()
        cluster.shutdown()
