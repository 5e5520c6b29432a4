"""Benchmark the hand kinematics: FK, pad Jacobians and IK at batch 1, 64, 1024 (CPU, float64).

Baseline measured in the same run: pytorch-kinematics' own ``Chain.forward_kinematics_tensor``
(all frames) and four ``SerialChain.jacobian`` calls (one per pad). Each cell is the best of
several repeats (ms). IK targets are FK of random in-limit configurations (th, ff, mf pads),
solved from the default generic initial guess.

    python benchmarks/bench_kinematics.py [--threads 1]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import pytorch_kinematics as pk
import torch

from dexgrasp_env.hand import FINGER_SLICES, GRASP_FINGER_INDEX, PAD_SITES, RING_CLEAR
from dexgrasp_env.kinematics import HandKinematics
from dexgrasp_env.kinematics.chain import ROOT_BODY

BATCHES = (1, 64, 1024)


def best_ms(fn: Callable[[], object], repeats: int) -> float:
    """Best wall time (ms) of ``repeats`` calls after one warm-up."""
    fn()
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best * 1e3


def random_q(kin: HandKinematics, n: int, seed: int) -> torch.Tensor:
    g = torch.Generator().manual_seed(seed)
    q = kin.lower + (kin.upper - kin.lower) * torch.rand(n, 22, generator=g, dtype=kin.dtype)
    q[:, FINGER_SLICES["rf"]] = torch.as_tensor(RING_CLEAR, dtype=kin.dtype)
    return q


def pk_jacobians(kin: HandKinematics) -> Callable[[torch.Tensor], list[torch.Tensor]]:
    """The baseline: one pytorch-kinematics SerialChain per pad, each fed its own joints."""
    chains = []
    for site in PAD_SITES:
        serial = pk.SerialChain(kin.chain, site, ROOT_BODY, dtype=kin.dtype).to(dtype=kin.dtype)
        cols = [kin.joint_names.index(n) for n in serial.get_joint_parameter_names()]
        chains.append((serial, cols))
    return lambda q: [s.jacobian(q[:, c]) for s, c in chains]


def row(kin: HandKinematics, baseline_jac: Callable, batch: int, repeats: int) -> dict[str, float]:
    q = random_q(kin, batch, seed=batch)
    targets = kin.fingertips(q)[:, list(GRASP_FINGER_INDEX)]
    ik = kin.solve_ik(targets)
    return {
        "fk": best_ms(lambda: kin.tree.forward(q), repeats),
        "pk_fk": best_ms(lambda: kin.chain.forward_kinematics_tensor(q), repeats),
        "jac": best_ms(lambda: kin.fingertips_and_jacobians(q), repeats),
        "pk_jac": best_ms(lambda: baseline_jac(q), repeats),
        "ik": best_ms(lambda: kin.solve_ik(targets), max(1, repeats // 10)),
        "ik_iters": ik.iterations,
        "ik_conv": 100.0 * ik.converged.double().mean().item(),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=1, help="torch intra-op threads")
    parser.add_argument("--repeats", type=int, default=30)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    kin = HandKinematics(dtype=torch.float64)
    baseline_jac = pk_jacobians(kin)
    print(f"torch {torch.__version__}, {args.threads} thread(s), float64, CPU; times in ms (best of repeats)")
    head = ("batch", "FK all", "pk FK", "pk/ours", "pads+J", "pk 4xJ", "pk/ours", "IK", "IK iters", "IK conv %")
    print(" | ".join(f"{h:>9}" for h in head))
    for batch in BATCHES:
        r = row(kin, baseline_jac, batch, args.repeats)
        cells = (batch, r["fk"], r["pk_fk"], r["pk_fk"] / r["fk"], r["jac"], r["pk_jac"],
                 r["pk_jac"] / r["jac"], r["ik"], r["ik_iters"], r["ik_conv"])
        print(" | ".join(f"{c:>9}" if isinstance(c, int) else f"{c:>9.3f}" for c in cells))


if __name__ == "__main__":
    main()
