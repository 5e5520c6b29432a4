"""``dexgrasp-bench``: run planners over objects in simulation and write the paper's tables.

Example (the paper's evaluation: 20 objects, 6 trials per CVAE method, 3 for the baseline)::

    dexgrasp-bench --planners hardcoded,cvae_only,cvae_kinematics,bilevel \\
        --objects seen,familiar,novel --trials cvae=6,hardcoded=3 --workers 2 --out runs/paper
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import Any

from dexgrasp_env.cli import (ArgumentParser, add_no_progress, hand_choices, object_set_choices,
                              protocol_choices, run_command)
from dexgrasp_env.errors import EXIT_DONE, EXIT_FAILED
from dexgrasp_env.hand import DEFAULT_HAND


def build_parser() -> argparse.ArgumentParser:
    """The command-line interface (see ``dexgrasp-bench --help`` and docs/benchmark.md)."""
    from dexgrasp_agents.benchmark.runner import OBJECT_MASS
    from dexgrasp_agents.planners.registry import PLANNERS
    from dexgrasp_dataset.run.pool import BACKENDS
    from dexgrasp_env.env.config import POINT_CLOUD_MODES
    from dexgrasp_env.sim.presets import PHYSICS_PRESETS

    p = ArgumentParser(prog="dexgrasp-bench", description=__doc__.splitlines()[0])
    p.add_argument("--planners", "--planner", dest="planners", default="hardcoded",
                   help=f"comma-separated planners: {', '.join(sorted(PLANNERS))}, or "
                        "'package.module:Factory'")
    p.add_argument("--objects", default="seen",
                   help=f"comma-separated object sets ({', '.join(object_set_choices())}), catalog "
                        "names, or mesh folders (one object per file, masses.json optional)")
    p.add_argument("--trials", default="3",
                   help="trials per object: '6', or per planner 'cvae=6,hardcoded=3' "
                        "(cvae: cvae_only, cvae_kinematics, bilevel; a bare count: the default)")
    p.add_argument("--protocol", default="lift", choices=protocol_choices(),
                   help="evaluation protocol (docs/protocols.md)")
    p.add_argument("--physics", default="default", choices=PHYSICS_PRESETS,
                   help="physics preset (docs/physics.md)")
    p.add_argument("--workers", type=int, default=1, help="worker processes (results do not "
                   "depend on it)")
    p.add_argument("--backend", default="process", choices=BACKENDS,
                   help="worker pool: process (multiprocessing) or ray")
    p.add_argument("--seed", type=int, default=0, help="base seed of every trial's seeds")
    p.add_argument("--out", default=None, help="run folder: per-trial files (a rerun resumes), "
                   "report.md, tables/*.csv, results.json, plots, images, index.html; default: "
                   "none (the tables are printed only)")
    p.add_argument("--point-cloud", default="cameras", choices=POINT_CLOUD_MODES,
                   help="observed cloud: cameras (fused 4-camera depth, the paper's) or surface "
                        "(mesh samples)")
    p.add_argument("--point-noise", type=float, default=0.0, help="point noise std (m)")
    p.add_argument("--points", type=int, default=1024, help="points per observed cloud")
    p.add_argument("--rejected-trials", type=int, default=0,
                   help="per object, extra trials executing a plan the planner's refinement "
                        "rejected (planners accepting execute_rejected; Table 3)")
    p.add_argument("--export-dexgraspbench", default=None, metavar="DIR",
                   help="also write every executed plan as a DexGraspBench grasp file in DIR; "
                        "default: no export")
    p.add_argument("--default-density", type=float, default=None,
                   help="kg/m^3 for mesh-folder objects missing from masses.json; default: 500")
    p.add_argument("--object-mass", default="assumed", choices=OBJECT_MASS,
                   help="assumed (the planner is told no mass: it certifies a payload capacity, "
                         "kg, and prefers the grasp with the larger one; the paper's setting) or "
                         "known (each observation states the simulator's mass as 'object_mass', "
                         "kg, as a task giving its payload would)")
    p.add_argument("--hand", default=DEFAULT_HAND, choices=hand_choices(),
                   help="the hand of the scene and the planners (the registry's, "
                        "dexgrasp_env.list_hands(); builtin is allegro's former name)")
    p.add_argument("--no-render", action="store_true", help="skip the rendered images")
    p.add_argument("--video", action="store_true",
                   help="also record each planner's first trial per object as a short video")
    add_no_progress(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (docs/cli.md): 0 done, 1 a trial crashed, 2 bad
    input (a flag, a planner, an object) or bad data (a trial file of another run)."""
    return run_command("dexgrasp-bench", lambda: _run(build_parser().parse_args(argv)))


def _run(args: argparse.Namespace) -> int:
    from dexgrasp_agents.benchmark.report.success import format_report
    from dexgrasp_agents.benchmark.runner import run_benchmark

    result = run_benchmark(
        args.planners, args.objects, args.trials, protocol=args.protocol,
        physics=args.physics, seed=args.seed, out_dir=args.out, workers=args.workers,
        backend=args.backend, point_cloud=args.point_cloud, point_noise=args.point_noise,
        n_points=args.points, rejected_trials=args.rejected_trials,
        export_dir=args.export_dexgraspbench, default_density=args.default_density,
        object_mass=args.object_mass, hand=args.hand,
        render=not args.no_render, video=args.video, progress=not args.no_progress)
    print(format_report(result))
    if result.out_dir is not None:
        print(f"\nwrote the report to {result.out_dir / 'index.html'} (and report.md, tables/, "
              "results.json)")
    return _crash_status(result)


def _crash_status(result: Any) -> int:
    """1 (with a warning and the first traceback on stderr) when any trial crashed, else 0."""
    crashed = result.crashed()
    if not crashed:
        return EXIT_DONE
    first = crashed[0]
    print(f"dexgrasp-bench: warning: {len(crashed)} of {len(result.trials)} trial(s) crashed (an "
          "exception that is not a DexGraspError; counted as failed, 'crashed' in every table). "
          f"First: {first.planner}/{first.object}#{first.trial}: {first.error}\n"
          f"{(first.traceback or '').rstrip()}", file=sys.stderr)
    return EXIT_FAILED


if __name__ == "__main__":
    raise SystemExit(main())
