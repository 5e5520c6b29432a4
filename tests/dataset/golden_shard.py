"""Golden shard: a tiny certified generation (sugar box, one rest pose, 48 points, at most 2
records per pose, seed 0) writes the recorded shards. The certificate's payload capacity runs
the executor (:mod:`dexgrasp_env.certificate.capacity`: the grasp formed as the env forms it,
then the ``lift`` protocol and the six pushes), so these digests pin the executor's use in the
dataset path.

Pinned in ``fixtures/golden_shard.json``: per shard the sha256 of ``repr(table.to_pylist())``
(floats exactly), its row count and each record's certified flag and capacities. Run
``python tests/dataset/golden_shard.py --write`` to record it again (say why in the commit).
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path
from typing import Any

FIXTURE = Path(__file__).with_name("fixtures") / "golden_shard.json"


def shard_digests(out: Path) -> dict[str, Any]:
    """Generate the tiny dataset into ``out``; the pinned terms of every shard."""
    import pyarrow.parquet as pq

    from dexgrasp_dataset.config import GenerateConfig
    from dexgrasp_dataset.io.shards import list_shards
    from dexgrasp_dataset.run.generation import generate

    config = GenerateConfig(rest_poses=1, points=48, max_grasps_per_pose=2, seed=0)
    summary = generate("sugar_box", out, config, workers=1, progress=False)
    assert not summary.failures, summary.failures
    found = {}
    for path in list_shards(out):
        rows = pq.read_table(path).to_pylist()
        found[path.name] = {
            "sha256": hashlib.sha256(repr(rows).encode()).hexdigest(), "rows": len(rows),
            "records": [{k: r[k] for k in ("certified", "capacity_kg", "push_capacity_kg")}
                        for r in rows]}
    return found


def load() -> dict:
    """The stored fixture."""
    return json.loads(FIXTURE.read_text())


if __name__ == "__main__":
    import tempfile

    if "--write" not in sys.argv:
        raise SystemExit("usage: python tests/dataset/golden_shard.py --write")
    with tempfile.TemporaryDirectory() as tmp:
        digests = shard_digests(Path(tmp) / "grasps")
    FIXTURE.parent.mkdir(exist_ok=True)
    FIXTURE.write_text(json.dumps(digests, indent=1) + "\n")
    print(f"wrote {FIXTURE}")
