"""Dataset generation benchmark: stage times per rest pose, records per minute, peak memory, and
the speedup of 2 workers over 1 measured in the same run.

    python benchmarks/bench_dataset.py                      # six training objects, 1 pose each
    python benchmarks/bench_dataset.py --objects sugar_box --max-grasps 200

Each worker count generates the same dataset (same seed) into its own temporary folder; the
records must be identical, which the benchmark checks before it reports the speedup.
"""

from __future__ import annotations

import argparse
import resource
import sys
import tempfile
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.run.generation import RunSummary, generate

STAGES = ("sampling", "triplets", "ik", "checks", "collision", "forces_and_certificate", "write")


def _run(objects: str, cfg: GenerateConfig, workers: int, root: Path) -> RunSummary:
    return generate(objects, root / f"w{workers}", cfg, workers=workers, progress=False)


def _stage_table(summary: RunSummary) -> str:
    head = f"{'object':<18}{'pose':>5}{'points':>7}{'triplets':>10}{'cand':>9}{'IK':>8}{'recs':>6}"
    head += "".join(f"{s:>10}" for s in STAGES) + f"{'task s':>9}"
    lines = [head]
    for t in sorted(summary.tasks, key=lambda t: (t["object"], t["pose_index"])):
        c, tm = t["counts"], t["times"]
        row = f"{t['object']:<18}{t['pose_index']:>5}{c['points']:>7}{c['feasible_triplets']:>10}"
        row += f"{c['candidates']:>9}{c['ik_attempts']:>8}{c['records']:>6}"
        row += "".join(f"{tm[s]:>10.3f}" for s in STAGES) + f"{tm['task']:>9.2f}"
        lines.append(row)
    mean = {s: np.mean([t["times"][s] for t in summary.tasks]) for s in STAGES}
    total = sum(mean.values())
    lines.append("mean s/pose " + " ".join(f"{s}={mean[s]:.3f}" for s in STAGES))
    lines.append("share       " + " ".join(f"{s}={100 * mean[s] / total:.0f}%" for s in STAGES))
    return "\n".join(lines)


def _same_records(a: Path, b: Path) -> bool:
    sa, sb = sorted(a.glob("shard-*.parquet")), sorted(b.glob("shard-*.parquet"))
    return [p.name for p in sa] == [p.name for p in sb] and all(
        pq.read_table(x).equals(pq.read_table(y)) for x, y in zip(sa, sb))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--objects", default="training")
    p.add_argument("--rest-poses", type=int, default=1)
    p.add_argument("--points", type=int, default=256)
    p.add_argument("--max-grasps", type=int, default=400, help="records per rest pose (cap)")
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args(argv)
    cfg = GenerateConfig(rest_poses=a.rest_poses, points=a.points, seed=a.seed,
                         max_grasps_per_pose=a.max_grasps)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        generate(a.objects, root / "warm", GenerateConfig(rest_poses=a.rest_poses, points=16,
                 seed=a.seed, max_grasps_per_pose=1), workers=1, progress=False)  # caches
        runs = {w: _run(a.objects, cfg, w, root) for w in (1, 2)}
        same = _same_records(root / "w1", root / "w2")
    print(f"dataset benchmark: objects={a.objects} rest_poses={a.rest_poses} points={a.points} "
          f"max_grasps_per_pose={a.max_grasps} seed={a.seed}")
    print("\nper rest pose, 1 worker (seconds per stage; 'collision' includes the seed screen):")
    print(_stage_table(runs[1]))
    print(f"\n{'workers':>8}{'records':>9}{'wall s':>9}{'records/min':>13}")
    for w, s in runs.items():
        print(f"{w:>8}{s.records:>9}{s.seconds:>9.1f}{60 * s.records / s.seconds:>13.0f}")
    speedup = runs[1].seconds / runs[2].seconds
    print(f"speedup 2 workers / 1 worker: {speedup:.2f}x (goal >= 1.7x); identical records: {same}")
    peak_self = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    peak_child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"peak memory: parent {peak_self:.0f} MiB, largest worker {peak_child:.0f} MiB")
    failures = [f for s in runs.values() for f in s.failures]
    for f in failures:
        print(f"FAILED {f['object']} pose {f['pose_index']}: {f['error'].strip().splitlines()[-1]}")
    return 1 if failures or not same else 0


if __name__ == "__main__":
    sys.exit(main())
