"""DatasetReader.batches streams shard by shard: same rows as the table, bounded buffer,
shard subsets, and the FPS cache of the training batches gives the uncached result."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from cvae_testdata import TEST_CFG, make_tiny_dataset
from dexgrasp_agents.training.batches import FPSCache, prepare
from dexgrasp_dataset import load


@pytest.fixture(scope="module")
def data(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return make_tiny_dataset(tmp_path_factory.mktemp("stream") / "grasps")


def _rows(batches) -> list[tuple]:
    return [(o, tuple(np.round(c.numpy().ravel(), 6)), tuple(np.round(p[:int(n)].numpy().ravel()[:9], 6)))
            for b in batches for o, c, p, n in zip(b["object"], b["contacts"], b["point_cloud"],
                                                 b["point_count"])]


def test_streamed_rows_equal_the_table_in_order_and_shuffled(data: Path) -> None:
    reader = load(data)
    plain = _rows(reader.batches(7))
    assert len(plain) == len(reader) == reader.table().num_rows
    table_contacts = np.asarray(reader.table(["contacts"]).column("contacts").to_pylist())
    got = np.array([r[1] for r in plain])
    np.testing.assert_allclose(got, np.round(table_contacts.reshape(len(got), 9), 6), atol=1e-6)
    # shuffled with a buffer smaller than the data: still every row exactly once
    shuffled = _rows(reader.batches(5, shuffle=True, rng=np.random.default_rng(0), buffer_rows=30))
    assert sorted(shuffled) == sorted(plain) and shuffled != plain
    # clouds survive the buffer's slicing and taking
    b = next(reader.batches(3, shuffle=True, rng=np.random.default_rng(1), buffer_rows=50))
    first = next(reader.batches(len(reader)))
    keys = {tuple(np.round(c.numpy().ravel(), 6)): p[:int(n)] for c, p, n in
            zip(first["contacts"], first["point_cloud"], first["point_count"])}
    for c, p, n in zip(b["contacts"], b["point_cloud"], b["point_count"]):
        torch.testing.assert_close(p[:int(n)], keys[tuple(np.round(c.numpy().ravel(), 6))])


def test_shard_subset_and_drop_last(data: Path) -> None:
    reader = load(data)
    one = list(reader.batches(4, shards=reader.shards[:1], drop_last=True))
    assert one and all(len(b["q"]) == 4 for b in one)
    n0 = sum(len(b["q"]) for b in reader.batches(4, shards=reader.shards[:1]))
    assert len(one) == n0 // 4 and n0 < len(reader)  # a short last batch is dropped
    assert {o for b in one for o in b["object"]} == {"gelatin_box"}
    with pytest.raises(Exception, match="buffer_rows"):
        next(reader.batches(4, buffer_rows=0))


def test_fps_cache_gives_the_uncached_inputs(data: Path) -> None:
    reader = load(data)
    cache = FPSCache(TEST_CFG.num_points)
    for i, b in enumerate(reader.batches(16, shuffle=True, augment=True,
                                         rng=np.random.default_rng(0))):
        a = prepare(b, TEST_CFG, torch.Generator().manual_seed(i), 0.001)
        c = prepare(b, TEST_CFG, torch.Generator().manual_seed(i), 0.001, cache=cache)
        assert torch.equal(a[0], c[0]) and torch.equal(a[1], c[1])
    assert len(cache._orders) == len(reader.shards)  # one entry per stored cloud
