"""Worker pools: argument errors, and the Ray backend producing the same records (if installed)."""

from __future__ import annotations

from pathlib import Path

import pyarrow.parquet as pq
import pytest

from conftest import TINY
from dexgrasp_dataset.run.generation import generate
from dexgrasp_dataset.run.pool import make_pool
from dexgrasp_env.errors import InvalidArgumentError


def test_pool_arguments() -> None:
    with pytest.raises(InvalidArgumentError, match="workers must be >= 1, got 0"):
        make_pool("process", 0)
    with pytest.raises(InvalidArgumentError, match="unknown backend 'dask'; valid choices: process, ray"):
        make_pool("dask", 1)


def test_ray_backend_same_records(tiny_dataset, tmp_path: Path) -> None:
    pytest.importorskip("ray")
    out, _ = tiny_dataset
    s = generate("sugar_box", tmp_path / "ray", TINY, workers=2, backend="ray", progress=False)
    assert not s.failures
    for shard in sorted(out.glob("shard-*.parquet")):
        assert repr(pq.read_table(tmp_path / "ray" / shard.name).to_pylist()) == repr(pq.read_table(shard).to_pylist())
