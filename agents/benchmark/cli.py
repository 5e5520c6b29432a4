"""``dexgrasp-bench``: run a planner over objects in simulation and print the paper's tables.

Example::

    dexgrasp-bench --planner hardcoded --objects seen --trials 3 --protocol lift --seed 0 --out runs/hc
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from dexgrasp_env.errors import DexGraspError


def build_parser() -> argparse.ArgumentParser:
    """The command-line interface (see ``dexgrasp-bench --help``)."""
    from dexgrasp_agents.planners.registry import PLANNERS

    p = argparse.ArgumentParser(
        prog="dexgrasp-bench", description=__doc__.splitlines()[0]
    )
    p.add_argument(
        "--planner",
        default="hardcoded",
        help=f"planner name, one of: {', '.join(sorted(PLANNERS))}; or a user planner as 'package.module:Factory'",
    )
    p.add_argument(
        "--objects",
        default="seen",
        help="a set (all, training, seen, familiar, novel) or comma-separated names",
    )
    p.add_argument(
        "--trials", type=int, default=3, help="trials per object (paper: 3 hardcoded)"
    )
    p.add_argument(
        "--protocol", default="lift", help="evaluation protocol: lift, six_direction"
    )
    p.add_argument(
        "--physics", default="default", help="physics preset: default, dexgraspbench"
    )
    p.add_argument(
        "--seed", type=int, default=0, help="base seed; trial t resets with seed + t"
    )
    p.add_argument(
        "--point-cloud",
        default="cameras",
        choices=("cameras", "surface"),
        help="observation: fused 4-camera depth (paper) or mesh surface samples",
    )
    p.add_argument("--point-noise", type=float, default=0.0, help="point noise std (m)")
    p.add_argument(
        "--out", default=None, help="output folder (results.json, .csv, PNGs)"
    )
    p.add_argument(
        "--no-render", action="store_true", help="skip the per-object grasp images"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the process exit status (2 on bad arguments)."""
    from dexgrasp_agents.planners.registry import make_planner
    from dexgrasp_agents.benchmark.runner import run_benchmark
    from dexgrasp_agents.benchmark.tables import format_report

    args = build_parser().parse_args(argv)
    try:
        planner = make_planner(args.planner)
        result = run_benchmark(
            planner,
            args.objects,
            trials=args.trials,
            protocol=args.protocol,
            seed=args.seed,
            out_dir=args.out,
            render=not args.no_render,
            progress=not args.quiet,
            env_kwargs={
                "physics": args.physics,
                "point_cloud_mode": args.point_cloud,
                "point_noise": args.point_noise,
            },
        )
    except DexGraspError as err:
        print(f"dexgrasp-bench: error: {err}", file=sys.stderr)
        return 2
    print(format_report(result))
    if result.out_dir is not None:
        print(
            f"\nwrote {', '.join(p.name for p in result.files.values())} to {result.out_dir}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
