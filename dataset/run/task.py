"""The two worker functions: rest poses of an object, and the records of one (object, rest pose).

Both catch every exception and return it as text, so one broken object is reported without
stopping the pool. A pose task depends only on (config, object, pose index), never on the
worker that runs it: its random streams are seeded from (seed, object, pose).
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass, field

import numpy as np

from dexgrasp_dataset.caches import cached_asset, cached_kinematics, cached_model
from dexgrasp_dataset.pipeline.candidates import candidate_assignments
from dexgrasp_dataset.pipeline.collision import CollisionChecker
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.pipeline.ik_filter import KinematicFilter, pad_targets
from dexgrasp_dataset.pipeline.sampling import PoseCloud, pose_cloud
from dexgrasp_dataset.seeding import stream_int, stream_rng
from dexgrasp_dataset.pipeline.verify import mechanics_ok
from dexgrasp_env.grasp import friction_tangents, solve_contact_forces, wrench_objective


@dataclass
class ObjectPlan:
    """Result of :func:`plan_object`: the object's name and rest poses, or the error."""

    spec: str
    name: str = ""
    poses: list[dict] = field(default_factory=list)
    error: str | None = None


@dataclass
class PoseResult:
    """Result of :func:`run_pose`: the shard's columns (or the error), stage times and counts."""

    spec: str
    name: str
    pose_index: int
    columns: dict[str, np.ndarray] | None = None
    times: dict[str, float] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    error: str | None = None


def plan_object(spec: str, config: GenerateConfig) -> ObjectPlan:
    """Load ``spec`` and find its ``config.rest_poses`` most frequent rest poses (drop simulation)."""
    from dexgrasp_env.objects import find_rest_poses

    try:
        asset = cached_asset(spec, config.mesh_density)
        poses = find_rest_poses(asset, n_drops=config.n_drops, seed=stream_int(config.seed, asset.name))
        out = [{"quat": p.quat.tolist(), "position": p.position.tolist(), "frequency": p.frequency}
               for p in poses[: config.rest_poses]]
        return ObjectPlan(spec=spec, name=asset.name, poses=out)
    except Exception:  # noqa: BLE001 - reported per object, the run continues
        return ObjectPlan(spec=spec, error=traceback.format_exc())


def run_pose(spec: str, pose_index: int, pose: dict, config: GenerateConfig) -> PoseResult:
    """All verified records of one (object, rest pose); see the package docstring for the stages."""
    result = PoseResult(spec=spec, name="", pose_index=pose_index)
    try:
        _run_pose(result, pose, config)
    except Exception:  # noqa: BLE001 - reported per task, the run continues
        result.error = traceback.format_exc()
        result.columns = None
    return result


def _run_pose(result: PoseResult, pose: dict, cfg: GenerateConfig) -> None:
    t0 = time.perf_counter()
    asset = cached_asset(result.spec, cfg.mesh_density)
    result.name = asset.name
    quat, position = np.asarray(pose["quat"], float), np.asarray(pose["position"], float)
    cloud = pose_cloud(asset, quat, position, cfg.points, cfg.table_tol, cfg.seed)
    t1 = time.perf_counter()
    rng = stream_rng(cfg.seed, asset.name, result.pose_index, "order")
    asg, n_tri = candidate_assignments(cloud.points, cloud.normals, cloud.tangents, cfg, rng)
    t2 = time.perf_counter()
    checker = CollisionChecker(cached_model(result.spec, cfg.mesh_density, cfg.hand, cfg.physics))
    checker.set_object(position, quat)
    kf = KinematicFilter(cached_kinematics(cfg.hand), checker, asset.sdf_mesh, cloud.rotation,
                         position, cfg)
    kept, qs = _solve_in_batches(kf, cloud, asg, cfg)
    t3 = time.perf_counter()
    forces, residual, good = _forces(cloud, asg[kept], cfg, float(np.linalg.norm(asset.extents)))
    kept, qs, forces, residual = kept[good], qs[good], forces[good], residual[good]
    t4 = time.perf_counter()
    result.columns = _columns(asset.name, quat, position, result.pose_index, cloud, asg[kept], qs,
                              forces, residual)
    result.times = {"sampling": t1 - t0, "triplets": t2 - t1, "ik": kf.times.ik,
                    "checks": kf.times.checks, "collision": kf.times.collision,
                    "forces": t4 - t3, "task": time.perf_counter() - t0}
    result.counts = {"points": len(cloud.points), "feasible_triplets": n_tri,
                     "candidates": len(asg), "ik_attempts": kf.times.attempts,
                     "dropped_by_force_check": int((~good).sum()), "records": int(len(qs))}


def _solve_in_batches(kf: KinematicFilter, cloud: PoseCloud, asg: np.ndarray,
                      cfg: GenerateConfig) -> tuple[np.ndarray, np.ndarray]:
    """Indices into ``asg`` of the feasible assignments (candidate order) and their q (K, 22).

    Candidates go in blocks of ``cfg.batch`` (smaller while a cap is close: 16 per missing
    record, at least 64); block sizes depend only on the task's own progress, so the result
    does not depend on the worker count."""
    cap = cfg.max_grasps_per_pose
    kept, qs = [], []
    start = 0
    while start < len(asg):
        size = cfg.batch if cap is None else min(cfg.batch, max(64, 16 * (cap - len(kept))))
        block = asg[start:start + size]
        p, n = cloud.points[block], cloud.normals[block]
        ok, q = kf.solve(pad_targets(p, n, cfg.pad_depth), n, cloud.position)
        kept.extend((start + np.flatnonzero(ok)).tolist())
        qs.append(q[ok])
        start += size
        if cap is not None and len(kept) >= cap:
            break
    q_all = np.concatenate(qs) if qs else np.zeros((0, 22), np.float32)
    if cap is not None:
        kept, q_all = kept[:cap], q_all[:cap]
    return np.asarray(kept, dtype=np.int64), q_all


def stored_tangents(normals: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """Friction tangents (..., 3, 2, 3) of world normals (..., 3, 3): the object-fixed tangents of
    the normals brought back into the object frame, rotated into the world (what the verifier
    recomputes from a stored row)."""
    local = normals.reshape(-1, 3) @ rotation
    return (friction_tangents(local) @ rotation.T).reshape(*normals.shape[:-1], 2, 3)


def _forces(cloud: PoseCloud, asg: np.ndarray, cfg: GenerateConfig,
            length: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Forces (K, 3, 3), residuals (K,) and the (K,) mask of records whose forces verify."""
    if len(asg) == 0:
        return np.zeros((0, 3, 3)), np.zeros(0), np.zeros(0, bool)
    p = cloud.points[asg].astype(np.float32).astype(float)
    n = cloud.normals[asg].astype(np.float32).astype(float)
    n /= np.linalg.norm(n, axis=2, keepdims=True)
    sol = solve_contact_forces(p, n, cfg.mu, f_min=cfg.f_min,
                               tangents=stored_tangents(n, cloud.rotation), length_scale=length)
    ok = np.asarray(sol.feasible, bool)
    forces = np.where(ok[:, None, None], np.asarray(sol.forces, float), 0.0)
    f32 = forces.astype(np.float32).astype(float)
    ok &= mechanics_ok(p, n, f32, cloud.rotation, cfg, length)
    return forces, wrench_objective(p, f32, np.full(len(p), float(length))), ok


def _columns(name: str, quat: np.ndarray, position: np.ndarray, pose_index: int, cloud: PoseCloud,
             asg: np.ndarray, qs: np.ndarray, forces: np.ndarray,
             residual: np.ndarray) -> dict[str, np.ndarray]:
    b = len(asg)
    return {"object": np.array(name), "rest_pose": np.r_[position, quat],
            "rest_pose_index": np.array(pose_index), "point_cloud": cloud.points,
            "q": qs, "contacts": cloud.points[asg].reshape(b, 3, 3),
            "normals": cloud.normals[asg].reshape(b, 3, 3), "forces": forces,
            "assignment": asg.astype(np.int16), "residual": residual}


__all__ = ["ObjectPlan", "PoseResult", "plan_object", "run_pose"]
