"""Wrench-closure benchmark: the exact triplet filter vs cvxpy + Clarabel, the lower-level paths,
signed distance (MeshDistance vs trimesh.proximity) and (if available) hand FK/IK.
Run: ``python benchmarks/bench_wrench.py`` (prints a table)."""

from __future__ import annotations

import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import cvxpy as cp  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402
import trimesh  # noqa: E402
from tqdm import tqdm  # noqa: E402

from dexgrasp_env.grasp import (MeshDistance, WrenchResidual, feasible_triplets,  # noqa: E402
                                friction_tangents, wrench_residual_envelope)
from dexgrasp_env.grasp.qp import default_length_scale, frame_matrix  # noqa: E402


def poissonish(rng: np.random.Generator, shape: str, n: int = 256):
    """n surface points with at least a minimum spacing (dart throwing) and exact normals."""
    cand = rng.normal(size=(20 * n, 3))
    if shape == "sphere":
        nrm = cand / np.linalg.norm(cand, axis=1, keepdims=True)
        pts = 0.04 * nrm
    elif shape == "box":
        half = np.array([0.04, 0.03, 0.08])
        ax = np.argmax(np.abs(cand) / half, axis=1)
        pts = rng.uniform(-half, half, size=cand.shape)
        sgn = np.sign(cand[np.arange(len(cand)), ax])
        pts[np.arange(len(cand)), ax] = sgn * half[ax]
        nrm = np.zeros_like(pts)
        nrm[np.arange(len(cand)), ax] = sgn
    else:  # cylinder r 3.5 cm, half height 6 cm
        phi = rng.uniform(0, 2 * np.pi, len(cand))
        side = rng.uniform(size=len(cand)) < 0.8
        r = np.where(side, 0.035, 0.035 * np.sqrt(rng.uniform(size=len(cand))))
        z = np.where(side, rng.uniform(-0.06, 0.06, len(cand)), np.sign(cand[:, 2]) * 0.06)
        pts = np.c_[r * np.cos(phi), r * np.sin(phi), z]
        nrm = np.where(side[:, None], np.c_[np.cos(phi), np.sin(phi), 0 * z],
                       np.c_[0 * z, 0 * z, np.sign(z)])
    keep: list[int] = []
    for i in range(len(pts)):
        if not keep or np.min(np.linalg.norm(pts[keep] - pts[i], axis=1)) > 0.006:
            keep.append(i)
        if len(keep) == n:
            break
    return pts[keep], nrm[keep]


def clarabel_seconds(p, n, mu, combos, sample: int = 300) -> float:
    """Seconds per triplet for cvxpy + Clarabel, one QP at a time, problem compiled once."""
    m = cp.Parameter((6, 9))
    y = cp.Variable(9)
    cons = [c for i in range(3) for c in (y[3 * i] >= 1, cp.abs(y[3 * i + 1]) <= mu * y[3 * i],
                                          cp.abs(y[3 * i + 2]) <= mu * y[3 * i])]
    prob = cp.Problem(cp.Minimize(cp.sum_squares(m @ y)), cons)
    idx = combos[np.random.default_rng(0).choice(len(combos), sample, replace=False)]
    pp, nn = p[idx], n[idx]
    ms = frame_matrix(pp, nn, friction_tangents(nn), default_length_scale(pp))
    m.value = ms[0]
    prob.solve(solver="CLARABEL")
    t0 = time.perf_counter()
    for k in range(sample):
        m.value = ms[k]
        prob.solve(solver="CLARABEL")
    return (time.perf_counter() - t0) / sample


def best_of(fn, reps: int = 3) -> float:
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def filter_rows(rows: list[tuple[str, str]]) -> None:
    rng = np.random.default_rng(0)
    from itertools import combinations
    combos = np.array(list(combinations(range(256), 3)))
    for shape in tqdm(("box", "cylinder", "sphere"), desc="triplet filter"):
        p, n = poissonish(rng, shape)
        for mu in (0.5, 1.0):
            feasible_triplets(p, n, mu)  # compile / warm
            exact = best_of(lambda: feasible_triplets(p, n, mu))
            frac = len(feasible_triplets(p, n, mu)) / len(combos)
            per = clarabel_seconds(p, n, mu, combos)
            rows.append((f"exact filter, {shape} mu={mu}: s for 2,763,520 triplets "
                         f"({100 * frac:.1f}% feasible)", f"{exact:.3f}"))
            rows.append((f"cvxpy+Clarabel, same (300 sampled, extrapolated) s", f"{per * len(combos):.0f}"))
            rows.append(("  ratio Clarabel / exact", f"{per * len(combos) / exact:.0f}x"))


def lower_level_rows(rows: list[tuple[str, str]]) -> None:
    rng = np.random.default_rng(1)
    layer = WrenchResidual(0.5)
    for b in (1, 64):
        v = rng.normal(size=(b, 3, 3))
        n = v / np.linalg.norm(v, axis=-1, keepdims=True)
        p = rng.uniform(-0.05, 0.05, size=(b, 3, 3))

        def run(fn):
            pt = torch.tensor(p, requires_grad=True)
            fn(pt).sum().backward()

        run(lambda pt: layer(pt, n))
        t_layer = best_of(lambda: run(lambda pt: layer(pt, n)))
        t_env = best_of(lambda: run(lambda pt: wrench_residual_envelope(pt, n, 0.5)))
        rows.append((f"cvxpylayers (diffcp+Clarabel) forward+backward, batch {b}: ms",
                     f"{1e3 * t_layer:.1f}"))
        rows.append((f"envelope (daqp) forward+backward, batch {b}: ms", f"{1e3 * t_env:.2f}"))
        rows.append(("  ratio cvxpylayers / envelope", f"{t_layer / t_env:.0f}x"))


def trimesh_signed_distance(points: np.ndarray, mesh: trimesh.Trimesh) -> np.ndarray:
    """The previous path: trimesh.proximity.closest_point magnitude, mesh.contains sign."""
    _, dist, _ = trimesh.proximity.closest_point(mesh, points)
    return np.where(mesh.contains(points), -dist, dist)


def sdf_rows(rows: list[tuple[str, str]]) -> None:
    mesh = trimesh.creation.icosphere(subdivisions=4, radius=0.05)  # 5,120 faces
    rng = np.random.default_rng(2)
    pts = rng.uniform(-0.08, 0.08, size=(100_000, 3))
    MeshDistance(mesh).signed_distance(pts[:10])  # compile / warm
    t0 = time.perf_counter()
    md = MeshDistance(mesh)
    build = time.perf_counter() - t0
    new = best_of(lambda: md.signed_distance(pts))
    few = pts[:1000]
    old = best_of(lambda: trimesh_signed_distance(few, mesh), reps=1)
    err = np.abs(trimesh_signed_distance(few, mesh) - md.signed_distance(few)).max()
    name = f"signed distance, icosphere {len(mesh.faces)} faces"
    rows.append((f"{name}: MeshDistance build s", f"{build:.3f}"))
    rows.append((f"{name}: MeshDistance points/s (1e5 points)", f"{len(pts) / new:,.0f}"))
    rows.append((f"{name}: trimesh closest_point+contains points/s (1e3)", f"{len(few) / old:,.0f}"))
    rows.append(("  ratio MeshDistance / trimesh", f"{(len(pts) / new) / (len(few) / old):.0f}x"))
    rows.append(("  max |trimesh - MeshDistance| on those 1e3 points, m", f"{err:.1e}"))


def kinematics_rows(rows: list[tuple[str, str]]) -> None:
    try:
        from dexgrasp_env.kinematics import HandKinematics
    except ImportError as exc:
        rows.append(("FK / IK", f"skipped: dexgrasp_env.kinematics not importable ({exc})"))
        return
    kin = HandKinematics(dtype=torch.float64)
    for b in (1, 64, 1024):
        q = (kin.lower + kin.upper) / 2 + 0.0 * torch.zeros(b, 22, dtype=torch.float64)
        q = torch.nan_to_num(q, posinf=0.0, neginf=0.0)
        kin.fingertips(q)
        rows.append((f"HandKinematics.fingertips, batch {b}: ms",
                     f"{1e3 * best_of(lambda: kin.fingertips(q)):.2f}"))
        targets = kin.fingertips(q)[:, [3, 0, 1]].detach()
        rows.append((f"HandKinematics.solve_ik (reachable targets), batch {b}: ms",
                     f"{1e3 * best_of(lambda: kin.solve_ik(targets), reps=1):.1f}"))


def main() -> None:
    import numba
    rows: list[tuple[str, str]] = [("numba threads", str(numba.get_num_threads()))]
    filter_rows(rows)
    sdf_rows(rows)
    lower_level_rows(rows)
    kinematics_rows(rows)
    width = max(len(r[0]) for r in rows)
    print(f"{'measurement':<{width}} | value")
    print("-" * (width + 10))
    for name, value in rows:
        print(f"{name:<{width}} | {value}")


if __name__ == "__main__":
    main()
