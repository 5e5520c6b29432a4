"""Benchmark: lift-protocol episodes per second and the controller's overhead over bare mj_step.

Run: ``python benchmarks/bench_env.py [--episodes N] [--object sugar_box] [--protocol lift]
[--physics default]``. For each episode the
hardcoded tripod is executed on a fresh placement; the same model then runs the same number of
bare steps (one ``mj_step(nstep=...)`` call, no Python in between) from the episode's final state
(the object held in the hand, so the contact load is comparable), and the ratio of the two wall times is the execution overhead.
"""

from __future__ import annotations

import argparse
import time

import dexgrasp_env  # noqa: F401 - first: its platform-aware MUJOCO_GL default precedes mujoco
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import trimesh  # noqa: E402
from tqdm import tqdm  # noqa: E402

from dexgrasp_agents.planners.hardcoded import HardcodedPlanner  # noqa: E402
from dexgrasp_env.execution import execute_plan, list_protocols  # noqa: E402
from dexgrasp_env.objects.loader import load_object  # noqa: E402
from dexgrasp_env.sim.physics import Physics  # noqa: E402
from dexgrasp_env.sim.presets import PHYSICS_PRESETS  # noqa: E402
from dexgrasp_env.sim.scene import SceneConfig, build_scene  # noqa: E402


def _episode(phys: Physics, asset, planner, rng, protocol: str) -> tuple[float, int, bool]:
    quat = np.asarray(asset.eval_quat, float)
    pos = asset.rest_position(quat, rng.uniform(-0.02, 0.02, 2))
    phys.set_object_pose(pos, quat)
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, quat)
    cloud = trimesh.sample.sample_surface(asset.mesh, 1024, seed=int(rng.integers(1 << 30)))[0]
    plan = planner.plan({"point_cloud": cloud @ rot.reshape(3, 3).T + pos}, rng)
    info = execute_plan(phys, plan.q, plan.forces, protocol=protocol)
    return info["wall_time"], info["sim_steps"], info["is_success"]


def _bare(phys: Physics, steps: int) -> float:
    start = time.perf_counter()
    mujoco.mj_step(phys.model, phys.data, nstep=steps)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--object", default="sugar_box")
    parser.add_argument("--protocol", default="lift", choices=list_protocols())
    parser.add_argument("--physics", default="default", choices=PHYSICS_PRESETS)
    args = parser.parse_args()
    asset = load_object(args.object)
    phys = Physics(build_scene(asset, SceneConfig(physics=args.physics)))
    planner, rng = HardcodedPlanner(), np.random.default_rng(0)
    walls, bares, wins = [], [], 0
    for _ in tqdm(range(args.episodes), desc=f"{args.protocol} episodes"):
        wall, steps, ok = _episode(phys, asset, planner, rng, args.protocol)
        start = mujoco.MjData(phys.model)  # replay from the held grasp: contact-heavy
        mujoco.mj_copyData(start, phys.model, phys.data)
        wins += ok
        walls.append(wall)
        bares.append(_bare(Physics(phys.model, start), steps))
    wall, bare = float(np.median(walls)), float(np.median(bares))
    print(f"\n| object | protocol | physics | episodes | success | sim steps | episode wall "
          f"(median) | bare mj_step | us/step | overhead | episodes/s |\n"
          f"|---|---|---|---|---|---|---|---|---|---|---|\n"
          f"| {args.object} | {args.protocol} | {args.physics} | {args.episodes} "
          f"| {wins}/{args.episodes} | {steps} | {wall * 1e3:.1f} ms | {bare * 1e3:.1f} ms "
          f"| {bare / steps * 1e6:.0f} | {wall / bare:.2f}x | {1 / wall:.1f} |")


if __name__ == "__main__":
    main()
