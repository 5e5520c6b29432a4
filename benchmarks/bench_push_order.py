"""Which of the six pushes rejects a record, and what another push order would save.

The dataset certificate pushes a formed grasp along -x, +x, -y, +y, -z, +z (DexGraspBench's
order), each from the formed state, and stops at the first push that moves the object too far;
the verdict does not depend on the order, only the cost does. This benchmark generates records
as ``dexgrasp-dataset generate`` does (one worker, in this process) with the push wrapped so
that every direction runs and its outcome is logged, then prints for the records that reached
the pushes how many failed, how many directions each failure failed, and the pushes that the
fixed order, the best static order, an order adapted to the failures so far and an oracle
would have run.

    python benchmarks/bench_push_order.py --objects mustard_bottle --rest-poses 2 --max-grasps 40
"""

from __future__ import annotations

import argparse
import itertools
import tempfile
from collections import Counter

import dexgrasp_env.certificate.capacity as capacity
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.run.generation import generate
from dexgrasp_env.execution.six_direction import DIRECTIONS

ORDER = tuple(DIRECTIONS)


def pushes(order: tuple[str, ...], records: list[dict[str, bool]]) -> int:
    """Pushes run in ``order`` over ``records`` (direction -> held), stopping at a failure."""
    total = 0
    for held in records:
        for name in order:
            total += 1
            if not held[name]:
                break
    return total


def adaptive(records: list[dict[str, bool]]) -> int:
    """Pushes run when each record tries first the directions that failed most so far."""
    failures: Counter = Counter()
    total = 0
    for held in records:
        for name in sorted(ORDER, key=lambda n: (-failures[n], ORDER.index(n))):
            total += 1
            if not held[name]:
                failures[name] += 1
                break
    return total


def logged_records(objects: str, config: GenerateConfig) -> list[dict[str, bool]]:
    """Generate with every push run and logged; one dict (direction -> held) per pushed grasp."""
    log: list[tuple[str, bool]] = []
    real = capacity.push

    def run_all(physics, runner, cfg, name, force, reference):
        result = real(physics, runner, cfg, name, force, reference)
        log.append((name, bool(result["success"])))
        return {**result, "success": True}  # the caller goes on to the next direction

    capacity.push = run_all
    try:
        with tempfile.TemporaryDirectory() as out:
            generate(objects, out, config, workers=1, progress=True)
    finally:
        capacity.push = real
    records, current = [], {}
    for name, held in log:
        if name == ORDER[0] and current:
            records.append(current)
            current = {}
        current[name] = held
    if current:
        records.append(current)
    return [r for r in records if len(r) == len(ORDER)]  # a diverged formation pushes nothing


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--objects", default="mustard_bottle")
    p.add_argument("--rest-poses", type=int, default=2)
    p.add_argument("--max-grasps", type=int, default=40, help="records per rest pose (cap)")
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args()
    config = GenerateConfig(rest_poses=a.rest_poses, max_grasps_per_pose=a.max_grasps,
                            max_ik_attempts=1_000_000, seed=a.seed)
    records = logged_records(a.objects, config)
    failed = [r for r in records if not all(r.values())]
    best = min(itertools.permutations(ORDER), key=lambda o: pushes(o, records))
    print(f"records pushed {len(records)}, failed {len(failed)}; directions failed per failure: "
          f"{dict(sorted(Counter(sum(not v for v in r.values()) for r in failed).items()))}")
    print(f"failures per direction: {dict(Counter(n for r in failed for n, v in r.items() if not v))}")
    print("| order | pushes |\n|---|---|")
    print(f"| fixed {' '.join(ORDER)} | {pushes(ORDER, records)} |")
    print(f"| best static {' '.join(best)} | {pushes(best, records)} |")
    print(f"| adapted to the failures so far | {adaptive(records)} |")
    print(f"| oracle (1 per failure, 6 per pass) | {len(failed) + 6 * (len(records) - len(failed))} |")


if __name__ == "__main__":
    main()
