"""Golden shard: a tiny certified generation writes the recorded records bit for bit
(``golden_shard.py`` says what is pinned and why it covers the executor)."""

from __future__ import annotations

from golden_shard import load, shard_digests


def test_a_tiny_certified_generation_writes_the_recorded_shards(tmp_path):
    want = load()
    got = shard_digests(tmp_path / "grasps")
    assert {k: v["records"] for k, v in got.items()} == {k: v["records"] for k, v in want.items()}
    assert got == want
