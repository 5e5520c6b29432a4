"""Shard files: schema exactly as docs/dataset.md, atomic publish, stale cleanup, info.json."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.dataset as pads
import pyarrow.parquet as pq
import pytest

from dexgrasp_dataset.io import meta
from dexgrasp_dataset.io.schema import CERTIFICATE_COLUMNS, SCHEMA, records_table
from dexgrasp_dataset.io.shards import list_shards, publish_shard, remove_stale_temporaries, shard_path
from dexgrasp_env.errors import InvalidArgumentError

DESIGN_COLUMNS = ["object", "rest_pose", "rest_pose_index", "point_cloud", "q", "contacts",
                  "normals", "forces", "assignment", "residual"]


def _table(rows: int) -> pa.Table:
    rng = np.random.default_rng(0)
    return records_table("box", rng.random(7), 1, rng.random((20, 3)), rng.random((rows, 22)),
                         rng.random((rows, 3, 3)), rng.random((rows, 3, 3)),
                         rng.random((rows, 3, 3)), rng.integers(0, 20, (rows, 3)), rng.random(rows))


def test_schema_is_the_design_table() -> None:
    assert SCHEMA.names == DESIGN_COLUMNS + list(CERTIFICATE_COLUMNS)
    assert SCHEMA.field("q").type == pa.list_(pa.float32(), 22)
    assert SCHEMA.field("assignment").type == pa.list_(pa.int16(), 3)
    assert SCHEMA.field("point_cloud").type == pa.list_(pa.list_(pa.float32(), 3))
    t = _table(3)
    assert t.schema == SCHEMA and t.num_rows == 3
    assert np.array(t.column("point_cloud")[2].as_py()).shape == (20, 3)
    assert _table(0).num_rows == 0


def test_atomic_publish_and_stale_cleanup(tmp_path: Path) -> None:
    path = shard_path(tmp_path, "ycb:sugar box", 3)
    assert path.name == "shard-ycb_sugar_box-03.parquet"
    publish_shard(_table(4), path)
    assert pq.read_table(path).num_rows == 4
    assert [p.name for p in tmp_path.iterdir()] == [path.name]  # no temporary left
    stale = tmp_path / f".{path.name}.tmp-99999"
    stale.write_bytes(b"PAR1 half a shard")
    assert list_shards(tmp_path) == [path]
    ds = pads.dataset(str(tmp_path), format="parquet", ignore_prefixes=[".", "_", "meta"])
    assert ds.count_rows() == 4  # readers skip it
    assert remove_stale_temporaries(tmp_path) == [stale] and not stale.exists()
    parts = tmp_path / "meta" / "parts"  # a finished part being written when the run was killed
    parts.mkdir(parents=True)
    half = parts / ".part-sugar_box-03-0of4.npz.tmp-99999"
    half.write_bytes(b"PK half a part")
    assert remove_stale_temporaries(tmp_path) == [half] and not half.exists()


def test_info_resume_requires_same_parameters(tmp_path: Path) -> None:
    meta.write_info(tmp_path, {"schema_version": 1, "objects": ["a"], "parameters": {"seed": 0}})
    meta.write_info(tmp_path, {"schema_version": 1, "objects": ["b"], "parameters": {"seed": 0}})
    assert meta.read_info(tmp_path)["objects"] == ["a", "b"]
    with pytest.raises(InvalidArgumentError, match="seed: 0 -> 1"):
        meta.write_info(tmp_path, {"schema_version": 1, "objects": ["a"], "parameters": {"seed": 1}})
    with pytest.raises(InvalidArgumentError, match="not a dataset folder"):
        meta.read_info(tmp_path / "nothing")
