"""Does the certificate predict physics? Certified records replayed in DexGrasp-v0.

    python benchmarks/bench_validity.py                           # six training objects, every pose
    python benchmarks/bench_validity.py --objects gelatin_box --max-grasps 10
    python benchmarks/bench_validity.py --data DIR                # replay an existing dataset
    python benchmarks/bench_validity.py --data DIR --dexgraspbench RESULTS.csv --export EXPORT_DIR

Generates a certified dataset (unless ``--data``), then replays every record at its own rest pose
with ``dexgrasp_dataset.run.validate`` under: ``lift`` (default physics), ``six_direction``
(default physics, real mass), and DexGraspBench's two tests mirrored (``six_direction`` and
``tabletop`` with ``physics="dexgraspbench"``, each record as ``export-dexgraspbench`` writes
it; ``benchmarks/bench_dexgraspbench.py`` compares those with its evaluator's result files). Prints, per object and overall, the success rate
of certified records and the number that diverged; the generation's certificate pass rate, the
checks that rejected candidates, records per minute and the slowest task; the normal forces and
pad depths of the records. With ``--dexgraspbench`` (the per-grasp CSV of DexGraspBench's own
evaluator run on this dataset's export, columns ``object, pose, row, fc_succ_flag,
tabletop_succ_flag``) it also prints the evaluator's pass rates and, with ``--export`` (the grasp
files that evaluator read), the agreement of our mirrored tests with its verdicts, record by
record, on exactly those grasps: each file's pre-grasp, contact pose and squeeze forces are run in
``DexGrasp-v0`` with ``physics="dexgraspbench"``.
"""

from __future__ import annotations

import argparse
import csv
import tempfile
import time
from collections import Counter
from pathlib import Path

import numpy as np

from dexgrasp_dataset import load
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.run.generation import generate
from dexgrasp_dataset.run.validate import validate

SETTINGS = (("lift", "default"), ("six_direction", "default"), ("six_direction", "dexgraspbench"),
            ("tabletop", "dexgraspbench"))


def _generate(args: argparse.Namespace, root: Path) -> tuple[Path, dict]:
    cfg = GenerateConfig(rest_poses=args.rest_poses, max_grasps_per_pose=args.max_grasps, seed=args.seed)
    start = time.perf_counter()
    s = generate(args.objects, root, cfg, workers=args.workers, progress=True)
    wall = time.perf_counter() - start
    kinematic = sum(t["counts"].get("kinematic_records", 0) for t in s.tasks)
    rejected = Counter()
    for t in s.tasks:
        rejected.update(t["counts"].get("dropped_by_certificate", {}))
    slowest = max(s.tasks, key=lambda t: t["times"]["task"]) if s.tasks else None
    return root, {"records": s.records, "kinematic": kinematic, "rejected": rejected,
                  "seconds": wall, "slowest": slowest, "failures": s.failures}


def _rate(values: list[bool]) -> str:
    return f"{sum(values)}/{len(values)} ({100.0 * sum(values) / max(len(values), 1):.1f}%)"


def _replays(data: Path, workers: int) -> dict[tuple[str, str], list[dict]]:
    out = {}
    for protocol, physics in SETTINGS:
        with tempfile.TemporaryDirectory() as tmp:
            table = validate(data, Path(tmp) / "v.parquet", protocol=protocol, physics=physics,
                             workers=workers, progress=False)
        out[(protocol, physics)] = table.to_pylist()
    return out


def _print_replays(replays: dict) -> None:
    objects = sorted({r["object"] for rows in replays.values() for r in rows})
    head = f"{'object':<18}" + "".join(f"{p + '/' + ph:>30}" for p, ph in SETTINGS)
    print(head)
    for name in objects + ["ALL"]:
        cells = []
        for key in SETTINGS:
            rows = [r for r in replays[key] if r["certified"] and name in (r["object"], "ALL")]
            cells.append(f"{_rate([bool(r['is_success']) for r in rows])}"
                         f" d{sum(bool(r.get('diverged')) for r in rows)}")
        print(f"{name:<18}" + "".join(f"{c:>30}" for c in cells))


def _print_records(data: Path) -> None:
    t = load(data).table(["forces", "normals", "pad_depths", "max_normal_force", "pad_normals"])
    forces = np.array(t.column("forces").to_pylist()).reshape(-1, 3, 3)
    normals = np.array(t.column("pad_normals").to_pylist()).reshape(-1, 3, 3)
    squeeze = -(forces * normals).sum(-1)
    depth = np.array(t.column("pad_depths").to_pylist()) * 1000
    peak = np.array(t.column("max_normal_force").to_pylist())
    print(f"squeeze normal force (N): median {np.median(squeeze):.2f}, max {squeeze.max():.2f}; "
          f"largest over the load cases: median {np.median(peak):.2f}, max {peak.max():.2f}")
    print(f"pad geom penetration (mm): median {np.median(depth):.2f}, max {depth.max():.2f}")


def _q_from_qpos(qpos: np.ndarray) -> np.ndarray:
    """Our ``q`` (22,) of a DexGraspBench ``qpos`` (23,) (root pose, then the 16 finger joints)."""
    from dexgrasp_dataset.io.dexgraspbench_hand import R_DELTA
    from dexgrasp_env.hand.pose import q_wrist_from_palm_pose
    from dexgrasp_env.rotations import quat_to_mat

    return np.r_[q_wrist_from_palm_pose(qpos[:3], quat_to_mat(qpos[3:7]) @ R_DELTA), qpos[7:]]


def _mirror_exported(export: Path, data: Path, force: float) -> dict[tuple, dict[str, bool]]:
    """Our mirrored fc and tabletop verdicts of every exported grasp file, by (object, pose, row)."""
    import gymnasium as gym

    import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0
    from dexgrasp_dataset.io.dexgraspbench_hand import scaled_forces

    table = load(data).table(["object", "rest_pose_index", "forces", "normals"]).to_pylist()
    rows, counter = {}, Counter()
    for r in table:  # the row index within its shard, as the exporter names files
        key = (r["object"], r["rest_pose_index"])
        rows[(*key, counter[key])] = r
        counter[key] += 1
    out: dict[tuple, dict[str, bool]] = {}
    for path in sorted(export.glob("*/*.npy")):
        g = np.load(path, allow_pickle=True).item()
        name, pose, row = path.stem.rsplit("-", 2)
        rec = rows[(name, int(pose), int(row))]
        forces = scaled_forces(np.reshape(rec["forces"], (3, 3)), np.reshape(rec["normals"], (3, 3)), force)
        action = {"q": _q_from_qpos(g["grasp_qpos"]).astype(np.float32),
                  "pregrasp_q": _q_from_qpos(g["pregrasp_qpos"]).astype(np.float32),
                  "contact_forces": forces.astype(np.float32)}
        verdicts = {}
        for protocol in ("six_direction", "tabletop"):
            env = gym.make("DexGrasp-v0", object_name=name, protocol=protocol, physics="dexgraspbench",
                           point_cloud_mode="surface", n_points=64)
            env.reset(seed=0, options={"object_pose": np.asarray(g["obj_pose"], float)})
            verdicts[protocol] = bool(env.step(action)[4]["is_success"])
            env.close()
        out[(name, int(pose), int(row))] = verdicts
    return out


def _agreement(csv_path: Path, mirrored: dict | None) -> None:
    with open(csv_path) as fh:
        theirs = {(r["object"], int(r["pose"]), int(r["row"])): r for r in csv.DictReader(fh)}
    for ours, col in (("six_direction", "fc_succ_flag"), ("tabletop", "tabletop_succ_flag")):
        verdicts = [theirs[k][col] == "True" for k in sorted(theirs)]
        line = f"DexGraspBench {col}: {_rate(verdicts)}"
        if mirrored:
            pairs = [(mirrored[k][ours], theirs[k][col] == "True") for k in sorted(theirs) if k in mirrored]
            agree = sum(a == b for a, b in pairs)
            line += (f"; our {ours} (physics dexgraspbench) on the same files: "
                     f"{_rate([a for a, _ in pairs])}, agreeing on {agree}/{len(pairs)}")
        print(line)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--objects", default="training")
    p.add_argument("--rest-poses", type=int, default=4)
    p.add_argument("--max-grasps", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--data", default=None, help="replay this dataset instead of generating one")
    p.add_argument("--dexgraspbench", default=None, help="DexGraspBench per-grasp results CSV")
    p.add_argument("--export", default=None, help="the grasp files DexGraspBench evaluated")
    p.add_argument("--squeeze-force", type=float, default=4.0, help="the export's mean normal force")
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(args.data) if args.data else Path(tmp) / "data"
        if not args.data:
            data, gen = _generate(args, data)
            print(f"generation: {gen['records']} certified of {gen['kinematic']} kinematically "
                  f"feasible records ({100.0 * gen['records'] / max(gen['kinematic'], 1):.1f}%), "
                  f"{60.0 * gen['records'] / gen['seconds']:.0f} records/min with {args.workers} "
                  f"workers; rejected by check: {dict(gen['rejected'])}")
            if gen["slowest"]:
                s = gen["slowest"]
                print(f"slowest task: {s['object']} pose {s['pose_index']}, {s['times']['task']:.1f} s")
        replays = _replays(data, args.workers)
        _print_replays(replays)
        _print_records(data)
        if args.dexgraspbench:
            mirrored = (_mirror_exported(Path(args.export), data, args.squeeze_force)
                        if args.export else None)
            _agreement(Path(args.dexgraspbench), mirrored)


if __name__ == "__main__":
    main()
