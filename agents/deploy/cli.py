"""``dexgrasp-plan``: observe, plan, validate in simulation, then execute on a robot.

    dexgrasp-plan --robot sim|recording|franka_allegro --planner NAME [--object NAME|MESH]
                  [--mass-kg KG] [--config robot.yaml] [--protocol NAME] [--dry-run] [--seed N]
                  [--point-noise M] [--max-plans N] --out DIR

Writes ``DIR/decisions.jsonl`` (every decision) and ``DIR/observed_object.obj`` (the model).
Exit status (docs/cli.md): 0 executed (or a complete dry run); 1 no plan passed the simulation
gate (the planner found none or raised: its message on stderr; perception failed; the gate
failed); 2 a bad argument, config file or setup (e.g. the ``real`` extra missing: the one-line
message names it); 3 a robot error while connecting or executing. docs/robot.md.
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import replace

from dexgrasp_env.cli import ArgumentParser, protocol_choices, run_command  # first: dexgrasp_env sets MUJOCO_GL


def build_parser() -> ArgumentParser:
    """The command-line interface (``--help``; docs/cli.md)."""
    from dexgrasp_agents.planners.registry import PLANNERS
    from dexgrasp_agents.robot.factory import ROBOTS

    p = ArgumentParser(prog="dexgrasp-plan", description=__doc__.split("\n")[0])
    p.add_argument("--robot", required=True, choices=ROBOTS,
                   help="sim (the simulated scene as the robot), recording (observes the scene "
                        "once, then records every command and moves nothing) or franka_allegro "
                        "(the real robot, the 'real' extra)")
    p.add_argument("--planner", required=True,
                   help=f"a registered planner ({', '.join(sorted(PLANNERS))}) or "
                        "'package.module:Factory'")
    p.add_argument("--object", default="sugar_box",
                   help="sim / recording: the catalog object or mesh file placed in the scene")
    p.add_argument("--mass-kg", type=float, default=None,
                   help="sim / recording: mass (kg) of the scene's object, required for a mesh "
                        "file; default: the catalog's mass")
    p.add_argument("--config", default=None,
                   help="robot config file (YAML or JSON); default: the built-in RobotConfig")
    p.add_argument("--protocol", default=None, choices=protocol_choices(),
                   help="the simulation gate's protocol (default: the config's, lift); it must "
                        "be one that runs on a robot (RobotConfig refuses the others)")
    p.add_argument("--dry-run", action="store_true",
                   help="check and log every command, transmit none")
    p.add_argument("--seed", type=int, default=0, help="seed of the planner and the simulated scene")
    p.add_argument("--point-noise", type=float, default=0.0,
                   help="sim / recording: std (m) of Gaussian noise on every observed point")
    p.add_argument("--max-plans", type=int, default=None,
                   help="plans tried before giving up; default: the config's max_plans")
    p.add_argument("--out", required=True, help="output folder (decisions.jsonl, observed_object.obj)")
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (see the module docstring)."""
    return run_command("dexgrasp-plan", lambda: _run(build_parser().parse_args(argv)))


def _run(args: argparse.Namespace) -> int:
    from dexgrasp_agents.planners import make_planner
    from dexgrasp_agents.robot.config import load_config
    from dexgrasp_agents.robot.factory import make_robot
    from dexgrasp_agents.deploy.pipeline import run_pipeline

    config = load_config(args.config)
    if args.max_plans is not None:
        config = replace(config, max_plans=args.max_plans)
    if args.protocol is not None:
        config = replace(config, protocol=args.protocol)
    planner = make_planner(args.planner)
    robot = make_robot(args.robot, config, object_spec=args.object,
                       object_mass=args.mass_kg, seed=args.seed,
                       point_noise=args.point_noise, dry_run=args.dry_run)
    result = run_pipeline(robot, planner, config, args.out, seed=args.seed)
    stream = sys.stdout if result.exit_code == 0 else sys.stderr
    print(f"dexgrasp-plan: {result.message} (log: {os.path.join(args.out, 'decisions.jsonl')})",
          file=stream)
    return result.exit_code


if __name__ == "__main__":
    sys.exit(main())
