"""``dexgrasp-dataset``: generate, inspect and export the grasp dataset.

    dexgrasp-dataset generate --objects training --rest-poses 4 --points 256 --workers 2 \
        --seed 0 --out data/grasps
    dexgrasp-dataset stats data/grasps            # counts + data/grasps/stats.png
    dexgrasp-dataset export-dexgraspbench data/grasps data/dexgraspbench
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.run.pool import BACKENDS
from dexgrasp_env.errors import DexGraspError


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="dexgrasp-dataset", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    g = sub.add_parser("generate", help="generate (or resume) a dataset folder")
    d = GenerateConfig()
    g.add_argument("--objects", default="sugar_box",
                   help="comma-separated catalog names, ycb:<name>, mesh paths, or a set name "
                        "(training, seen, familiar, novel, all); default sugar_box")
    g.add_argument("--rest-poses", type=int, default=d.rest_poses)
    g.add_argument("--points", type=int, default=d.points)
    g.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    g.add_argument("--seed", type=int, default=d.seed)
    g.add_argument("--out", default="data/grasps", help="dataset folder (default data/grasps)")
    g.add_argument("--max-grasps-per-pose", type=int, default=None)
    g.add_argument("--mu", type=float, default=d.mu)
    g.add_argument("--backend", choices=BACKENDS, default="process")
    g.add_argument("--no-progress", action="store_true")
    s = sub.add_parser("stats", help="print record counts and write a summary PNG")
    s.add_argument("dir")
    s.add_argument("--png", default=None, help="default <dir>/stats.png")
    s.add_argument("--no-render", action="store_true")
    e = sub.add_parser("export-dexgraspbench", help="write DexGraspBench per-grasp .npy files")
    e.add_argument("dir")
    e.add_argument("out")
    return p


def _generate(a: argparse.Namespace) -> int:
    from dexgrasp_dataset.run.generation import generate

    cfg = GenerateConfig(rest_poses=a.rest_poses, points=a.points, seed=a.seed, mu=a.mu,
                         max_grasps_per_pose=a.max_grasps_per_pose)
    s = generate(a.objects, a.out, cfg, workers=a.workers, backend=a.backend,
                 progress=not a.no_progress)
    print(f"wrote {len(s.written)} shards ({s.records} grasps), skipped {len(s.skipped)} finished "
          f"shards, in {s.seconds:.1f} s")
    print(f"dataset: {Path(a.out).resolve()}  (meta/info.json, shard-*.parquet)")
    for f in s.failures:
        print(f"FAILED {f['object']} pose {f['pose_index']}: {f['error'].strip().splitlines()[-1]}",
              file=sys.stderr)
    return 1 if s.failures else 0


def _stats(a: argparse.Namespace) -> int:
    from dexgrasp_dataset.run.stats import counts, failures_text, format_counts, stats_png

    print(format_counts(counts(a.dir)))
    fails = failures_text(a.dir)
    if fails:
        print(fails)
    png = stats_png(a.dir, a.png or Path(a.dir) / "stats.png", render=not a.no_render)
    print(f"figure: {Path(png).resolve()}")
    return 0


def _export(a: argparse.Namespace) -> int:
    from dexgrasp_dataset.io.export import export_dexgraspbench

    n = export_dexgraspbench(a.dir, a.out)
    print(f"wrote {n} DexGraspBench grasp files under {Path(a.out).resolve()}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``dexgrasp-dataset`` console script; returns the exit code."""
    a = _parser().parse_args(argv)
    try:
        return {"generate": _generate, "stats": _stats, "export-dexgraspbench": _export}[a.command](a)
    except DexGraspError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
