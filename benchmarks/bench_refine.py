"""Bilevel refinement benchmark: success rate and time per seed of the upper-level solvers.

Scenes: a tripod on a box (6 x 8 x 8 cm) and on a can (r 3.3 cm), each found by IK with the pads
5 mm deep. Seeds: the tripod with the wrist moved ``near`` (3-5 mm) or ``far`` (2-4 cm) in a random
direction and every angle perturbed (N(0, 0.01) rad near, N(0, 0.05) far). Success = every
constraint met (pads in the band, clearance, J <= tol; ``RefineResult.success``). Rows:
SLSQP with the envelope lower level (the default), SLSQP with cvxpylayers, SNOPT (when pydrake
imports), and the cascade ``refine_batch`` (batched LM, then SLSQP from the seed on the rest; time
= its share of the LM pass plus its own SLSQP solve). ``cpu ms/seed`` is this process's CPU time per
seed (the wall times include waiting for the shared cores).

Run: ``python benchmarks/bench_refine.py [--n 10] [--seed 0]`` (N seeds per scene and distance).
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import torch  # noqa: E402
import trimesh  # noqa: E402
from tqdm import tqdm  # noqa: E402

from dexgrasp_env.kinematics import HandKinematics  # noqa: E402
from dexgrasp_agents.planners.bilevel import (MeshSurface, RefineConfig, hand_spheres,  # noqa: E402
                                              refine, refine_batch)

DEPTH = 0.005
DISTANCES = {"near": ((0.003, 0.005), 0.01), "far": ((0.02, 0.04), 0.05)}


def scenes() -> dict[str, tuple[trimesh.Trimesh, np.ndarray, np.ndarray]]:
    """name -> (mesh on the table z = 0, pad targets (3, 3) th/ff/mf, outward normals (3, 3))."""
    box = trimesh.creation.box(extents=(0.06, 0.08, 0.08))
    box.apply_translation((0, 0, 0.04))
    hx = 0.03 - DEPTH
    box_t = np.array([[-hx, 0.0, 0.06], [hx, 0.012, 0.06], [hx, -0.018, 0.06]])
    box_n = np.array([[-1.0, 0, 0], [1.0, 0, 0], [1.0, 0, 0]])
    can = trimesh.creation.cylinder(radius=0.033, height=0.12, sections=64)
    can.apply_translation((0, 0, 0.06))
    ang = np.array([np.pi, 0.3, -0.3])
    can_n = np.c_[np.cos(ang), np.sin(ang), np.zeros(3)]
    can_t = can_n * (0.033 - DEPTH) + np.array([0, 0, 0.08])
    return {"box": (box, box_t, box_n), "can": (can, can_t, can_n)}


def seeds(q: np.ndarray, rng: np.random.Generator, n: int, offset, noise: float) -> np.ndarray:
    out = np.repeat(q[None], n, axis=0)
    step = rng.normal(size=(n, 3))
    out[:, :3] += step * rng.uniform(*offset, size=(n, 1)) / np.linalg.norm(step, axis=1, keepdims=True)
    out[:, 3:] += rng.normal(scale=noise, size=(n, 19))
    return out


def snopt_available() -> bool:
    try:
        from pydrake.solvers import SnoptSolver
    except ImportError:
        return False
    return bool(SnoptSolver().available())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=10, help="seeds per scene and distance")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    torch.set_num_threads(1)
    kin = HandKinematics()
    spheres = hand_spheres(kin)
    cases = []  # (scene, distance, surface, seeds (n, 22))
    rng = np.random.default_rng(args.seed)
    for name, (mesh, targets, normals) in scenes().items():
        ik = kin.solve_ik(torch.as_tensor(targets[None]), normals=torch.as_tensor(normals[None]),
                          max_iters=300, tol=1e-4)
        surface = MeshSurface(mesh)
        for dist, (offset, noise) in DISTANCES.items():
            cases.append((name, dist, surface, seeds(ik.q[0].numpy(), rng, args.n, offset, noise)))
    methods = [("SLSQP + envelope", "single", RefineConfig()),
               ("SLSQP + cvxpylayers", "single", RefineConfig(lower_level="cvxpylayers"))]
    if snopt_available():
        methods.append(("SNOPT + envelope", "single", RefineConfig(solver="snopt")))
    methods.append(("LM batch + SLSQP (cascade)", "batch", RefineConfig()))
    rows = []
    for label, mode, config in methods:
        for scene, dist, surface, qs in tqdm(cases, desc=label, leave=False):
            t0, c0 = time.perf_counter(), time.process_time()
            if mode == "batch":
                results = refine_batch(qs, surface, kin, config, spheres=spheres)
            else:
                results = [refine(q, surface, kin, config, spheres=spheres) for q in qs]
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            ms = np.array([r.seconds for r in results]) * 1e3
            ok = np.array([r.success for r in results])
            rows.append((label, scene, dist, ok.mean(), np.median(ms), np.percentile(ms, 90),
                         wall / len(qs) * 1e3, cpu / len(qs) * 1e3))
    print(f"\nbilevel refinement, {args.n} seeds per scene and distance (seed {args.seed}), "
          f"{len(spheres.radius)} hand spheres, torch/OMP threads 1")
    if not snopt_available():
        print("SNOPT: pydrake not installed (extra 'snopt': pip install drake); row skipped")
    head = (f"{'method':28s} {'scene':5s} {'seeds':5s} {'success':>8s} {'median ms':>10s} "
            f"{'p90 ms':>8s} {'wall ms/seed':>13s} {'cpu ms/seed':>12s}")
    print(head + "\n" + "-" * len(head))
    for label, scene, dist, rate, med, p90, wall, cpu in rows:
        print(f"{label:28s} {scene:5s} {dist:5s} {rate:8.0%} {med:10.1f} {p90:8.1f} {wall:13.1f} "
              f"{cpu:12.1f}")
    for label, *_ in methods:
        mine = [r for r in rows if r[0] == label]
        print(f"{label:28s} all: success {np.mean([r[3] for r in mine]):.0%}, "
              f"cpu {np.mean([r[7] for r in mine]):.1f} ms/seed")


if __name__ == "__main__":
    main()
