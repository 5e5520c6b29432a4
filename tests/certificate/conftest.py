"""The certificate tests' shared fixture: one small certified dataset (see certified_records.py)."""

from __future__ import annotations

import pyarrow.parquet as pq
import pytest
from certified_records import CONFIG

from dexgrasp_dataset.io.shards import list_shards
from dexgrasp_dataset.run.generation import generate


@pytest.fixture(scope="session")
def certified(tmp_path_factory):
    out = tmp_path_factory.mktemp("certified") / "grasps"
    summary = generate("gelatin_box", out, CONFIG, workers=1, progress=False)
    assert not summary.failures, summary.failures
    rows = pq.read_table(list_shards(out)[0]).to_pydict()
    assert len(rows["q"]) >= 3, "too few certified records to test"
    return rows, summary
