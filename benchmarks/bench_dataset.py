"""Dataset generation benchmark: records per minute with 1 and 2 workers (speedup measured in the
same run), seconds per stage, the fraction of candidates lost at each check, the slowest task, and
the certified records' normal forces and pad depths.

    python benchmarks/bench_dataset.py                      # six training objects, 1 pose each
    python benchmarks/bench_dataset.py --objects cracker_box,gelatin_box --max-grasps 150
    python benchmarks/bench_dataset.py --max-grasps 40 --variants before,kinematic

``--variants`` also runs, with one worker on the same tasks, ``before``: the dataset certificate as
it was before issue 22 (every capacity bisected over the payload ladder, the object's true mass
required; the same records' checks otherwise) and ``kinematic``: the paper's dataset without any
certificate (``--no-certify --no-certificates``); their rates print beside the default's, measured
in the same run (the machine is shared: compare ratios, not rates across runs).

Rest poses (the drop simulation, once per object) are computed in a warm-up run and reused, so
records/min measures the pose tasks. Each worker count generates the same dataset (same seed)
into its own temporary folder; the records must be identical, which the benchmark checks before
it reports the speedup. Keys a task does not report (an older generator) print as 0.
"""

from __future__ import annotations

import argparse
import resource
import shutil
import sys
import tempfile
import time
from collections import Counter
from dataclasses import replace
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.run.generation import RunSummary, generate

STAGES = ("sampling", "triplets", "setup", "reach", "seeds", "ik", "checks", "collision",
          "forces_and_certificate", "write")
KINEMATIC_LOSSES = ("lost_no_clear_seed", "lost_ik_residual", "lost_collision", "lost_pad_band")


def _cpu_seconds() -> float:
    """User + system CPU seconds of this process and its finished children."""
    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _variant(cfg: GenerateConfig, name: str) -> GenerateConfig:
    """The configuration of a ``--variants`` entry (module docstring)."""
    if name == "before":
        return replace(cfg, max_payload_kg=None,
                       certificate=replace(cfg.certificate, capacity_search="bisect"))
    if name == "kinematic":
        return replace(cfg, certify=False, certificates=False)
    raise SystemExit(f"unknown variant {name!r}; valid choices: before, kinematic")


def _run(objects: str, cfg: GenerateConfig, workers: int, root: Path,
         name: str | None = None) -> tuple[RunSummary, float]:
    """The run's summary and the CPU seconds it used (the machine is shared: wall time includes
    waiting for a core, CPU time does not)."""
    out = root / (name or f"w{workers}")
    (out / "meta").mkdir(parents=True)
    for f in (root / "warm" / "meta").glob("object-*.json"):  # reuse the rest poses
        shutil.copy(f, out / "meta" / f.name)
    cpu = _cpu_seconds()
    summary = generate(objects, out, cfg, workers=workers, progress=False)
    return summary, _cpu_seconds() - cpu


def _stage_table(summary: RunSummary) -> str:
    head = (f"{'object':<18}{'pose':>5}{'cand':>8}{'reach-':>8}{'to IK':>7}{'IK att':>8}{'kin':>6}"
            f"{'recs':>6}{'att@1st':>8}  {'stopped by':<20}")
    head += "".join(f"{s[:9]:>10}" for s in STAGES) + f"{'task s':>9}"
    lines = [head]
    for t in sorted(summary.tasks, key=lambda t: (t["object"], t["pose_index"])):
        c, tm = t["counts"], t["times"]
        row = (f"{t['object']:<18}{t['pose_index']:>5}{c['candidates']:>8}"
               f"{c.get('pruned_by_reach', 0):>8}{c.get('ik_candidates', 0):>7}{c['ik_attempts']:>8}"
               f"{c['kinematic_records']:>6}{c['records']:>6}{c.get('attempts_to_first_record', -1):>8}"
               f"  {c.get('stopped_by', '?'):<20}")
        row += "".join(f"{tm.get(s, 0.0):>10.3f}" for s in STAGES) + f"{tm['task']:>9.2f}"
        lines.append(row)
    mean = {s: np.mean([t["times"].get(s, 0.0) for t in summary.tasks]) for s in STAGES}
    total = sum(mean.values())
    lines.append("mean s/pose " + " ".join(f"{s}={mean[s]:.3f}" for s in STAGES))
    lines.append("share       " + " ".join(f"{s}={100 * mean[s] / total:.0f}%" for s in STAGES))
    slow = max(summary.tasks, key=lambda t: t["times"]["task"])
    lines.append(f"slowest task: {slow['object']} pose {slow['pose_index']} "
                 f"{slow['times']['task']:.1f} s, {slow['counts']['records']} records, "
                 f"stopped by {slow['counts'].get('stopped_by', '?')}")
    return "\n".join(lines)


def _loss_table(summary: RunSummary) -> str:
    """Where the candidates that went to the pipeline ended, summed over the tasks."""
    tot: Counter[str] = Counter()
    first: Counter[str] = Counter()
    for t in summary.tasks:
        c = t["counts"]
        for k in ("reach_scored", "pruned_by_reach", "ik_candidates", "kinematic_records", "dropped_by_force_check",
                  "certificates_evaluated", "records", *KINEMATIC_LOSSES):
            tot[k] += int(c.get(k, 0))
        first.update(c.get("certificate_first_failure", {}))
    rows = [("reach table (before IK)", tot["pruned_by_reach"], tot["reach_scored"])]
    rows += [(k.replace("lost_", "kinematics: "), tot[k], tot["ik_candidates"]) for k in KINEMATIC_LOSSES]
    rows.append(("force QP re-verification", tot["dropped_by_force_check"], tot["kinematic_records"]))
    rows += [(f"certificate: {k} (first failed)", n, tot["certificates_evaluated"])
             for k, n in first.most_common()]
    lines = [f"candidates scored {tot['reach_scored']}, sent to IK {tot['ik_candidates']}, kinematic "
             f"records {tot['kinematic_records']}, certificates evaluated "
             f"{tot['certificates_evaluated']}, certified {tot['records']}",
             f"{'check':<38}{'lost':>9}{'of':>9}{'fraction':>10}"]
    lines += [f"{name:<38}{n:>9}{d:>9}{n / max(d, 1):>10.3f}" for name, n, d in rows]
    return "\n".join(lines)


def _record_terms(out: Path) -> str:
    shards = sorted(out.glob("shard-*.parquet"))
    tables = [pq.read_table(s) for s in shards]
    tables = [t for t in tables if t.num_rows and "max_normal_force" in t.column_names]
    if not tables:
        return "certified record terms: no certified records"
    force = np.concatenate([t.column("max_normal_force").to_numpy() for t in tables])
    depth = np.concatenate([np.stack(t.column("pad_depths").to_numpy(zero_copy_only=False))
                            for t in tables])
    return (f"certified record terms: max normal force median {np.median(force):.2f} N, max "
            f"{force.max():.2f} N; pad penetration max {1e3 * depth.max():.2f} mm")


def _certified_sets(out: Path) -> dict[tuple[str, int], set[tuple[int, int, int]]]:
    res = {}
    for shard in sorted(out.glob("shard-*.parquet")):
        t = pq.read_table(shard, columns=["object", "rest_pose_index", "assignment"])
        if t.num_rows:
            key = (t.column("object")[0].as_py(), t.column("rest_pose_index")[0].as_py())
            res[key] = {tuple(a) for a in t.column("assignment").to_pylist()}
    return res


def prune_audit(objects: str, base: GenerateConfig, n: int, root: Path) -> str:
    """Every one of the first ``n`` candidates of each task through the whole pipeline, once with
    the reach rule and once without (seeded order, no cap, no budgets): the certified records
    the rule loses and the records per IK attempt of both."""
    runs = {}
    for name, reach in (("all", None), ("reach", base.reach_max_distance)):
        cfg = replace(base, max_grasps_per_pose=None, max_candidates=n, hopeless_attempts=None,
                      max_ik_attempts=None, reach_max_distance=reach,
                      reach_bin=base.reach_bin if reach is not None else 1e9)
        out = root / f"audit-{name}"
        (out / "meta").mkdir(parents=True)
        for f in (root / "warm" / "meta").glob("object-*.json"):
            shutil.copy(f, out / "meta" / f.name)
        runs[name] = (generate(objects, out, cfg, workers=1, progress=False), _certified_sets(out))
    lines = [f"prune audit: first {n} candidates per task, no cap",
             f"{'object':<18}{'pose':>5}{'certified all':>14}{'with reach':>11}{'lost':>6}"
             f"{'gained':>7}{'IK att all':>11}{'IK att reach':>13}{'rec/att all':>12}{'rec/att reach':>14}"]
    att = {name: {(t["object"], t["pose_index"]): t["counts"]["ik_attempts"] for t in s.tasks}
           for name, (s, _) in runs.items()}
    for key in sorted(att["all"]):
        a, b = runs["all"][1].get(key, set()), runs["reach"][1].get(key, set())
        ta, tb = att["all"][key], att["reach"].get(key, 0)
        lines.append(f"{key[0]:<18}{key[1]:>5}{len(a):>14}{len(b):>11}{len(a - b):>6}{len(b - a):>7}"
                     f"{ta:>11}{tb:>13}{len(a) / max(ta, 1):>12.4f}{len(b) / max(tb, 1):>14.4f}")
    return "\n".join(lines)


def _same_records(a: Path, b: Path) -> bool:
    """The two runs wrote the same shards, byte for byte (``Table.equals`` would not do: it
    takes the NaN of a term that does not apply, e.g. a pad's support gap, as unequal to
    itself)."""
    sa, sb = sorted(a.glob("shard-*.parquet")), sorted(b.glob("shard-*.parquet"))
    return [p.name for p in sa] == [p.name for p in sb] and all(
        x.read_bytes() == y.read_bytes() for x, y in zip(sa, sb))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--objects", default="training")
    p.add_argument("--rest-poses", type=int, default=1)
    p.add_argument("--points", type=int, default=256)
    p.add_argument("--max-grasps", type=int, default=150, help="records per rest pose (cap)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    p.add_argument("--parts-per-pose", type=int, default=1,
                   help="GenerateConfig.parts_per_pose of every run (the records depend on it)")
    p.add_argument("--variants", default="", help="comma-separated: before, kinematic (one "
                   "worker each, same tasks; see the module docstring); default: none")
    p.add_argument("--prune-audit", type=int, default=0, metavar="N",
                   help="also run the first N candidates of each task with and without the reach rule")
    a = p.parse_args(argv)
    cfg = GenerateConfig(rest_poses=a.rest_poses, points=a.points, seed=a.seed,
                         max_grasps_per_pose=a.max_grasps, parts_per_pose=a.parts_per_pose)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        t0 = time.perf_counter()
        generate(a.objects, root / "warm", GenerateConfig(rest_poses=a.rest_poses, points=16,
                 seed=a.seed, max_grasps_per_pose=1), workers=1, progress=False)  # caches, poses
        warm = time.perf_counter() - t0
        timed = {w: _run(a.objects, cfg, w, root) for w in a.workers}
        variants = {name: _run(a.objects, _variant(cfg, name), 1, root, name)
                    for name in filter(None, a.variants.split(","))}
        runs = {w: s for w, (s, _) in timed.items()}
        same = len(runs) < 2 or all(_same_records(root / f"w{a.workers[0]}", root / f"w{w}")
                                    for w in a.workers[1:])
        terms = _record_terms(root / f"w{a.workers[0]}")
        audit = prune_audit(a.objects, cfg, a.prune_audit, root) if a.prune_audit else ""
    print(f"dataset benchmark: objects={a.objects} rest_poses={a.rest_poses} points={a.points} "
          f"max_grasps_per_pose={a.max_grasps} parts_per_pose={a.parts_per_pose} seed={a.seed}")
    print(f"warm-up (rest poses, caches): {warm:.1f} s, not counted below")
    first = runs[a.workers[0]]
    print(f"\nper rest pose, {a.workers[0]} worker(s) (seconds per stage; 'collision' includes the "
          "seed screen):")
    print(_stage_table(first))
    print("\nfraction lost at each check (summed over the tasks):")
    print(_loss_table(first))
    print(terms)
    print(f"\n{'workers':>8}{'records':>9}{'wall s':>9}{'records/min':>13}{'CPU s':>9}"
          f"{'records/CPU-min':>17}")
    for w, (s, cpu) in timed.items():
        print(f"{w:>8}{s.records:>9}{s.seconds:>9.1f}{60 * s.records / s.seconds:>13.1f}{cpu:>9.1f}"
              f"{60 * s.records / max(cpu, 1e-9):>17.1f}")
    if 1 in runs and 2 in runs:
        print(f"speedup 2 workers / 1 worker: {runs[1].seconds / runs[2].seconds:.2f}x "
              f"(goal >= 1.8x); identical records: {same}")
    for name, (s, cpu) in variants.items():
        base = runs.get(1)
        ratio = f"; default / {name}: {(base.records / base.seconds) / (s.records / s.seconds):.2f}x" \
            if base is not None and s.records else ""
        print(f"variant {name:<10} 1 worker: {s.records} records in {s.seconds:.1f} s = "
              f"{60 * s.records / s.seconds:.1f} records/min, {60 * s.records / max(cpu, 1e-9):.1f} "
              f"per CPU-min{ratio}")
    if audit:
        print("\n" + audit)
    peak_self = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    peak_child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"peak memory: parent {peak_self:.0f} MiB, largest worker {peak_child:.0f} MiB")
    failures = [f for s in runs.values() for f in s.failures]
    for f in failures:
        print(f"FAILED {f['object']} pose {f['pose_index']}: {f['error'].strip().splitlines()[-1]}")
    return 1 if failures or not same else 0


if __name__ == "__main__":
    sys.exit(main())
