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
from dexgrasp_dataset.seeding import stream_rng
from dexgrasp_dataset.pipeline.certify import RecordStage
from dexgrasp_env.certificate import Certifier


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
    """Load ``spec`` and take its ``config.rest_poses`` most frequent rest poses, plus the catalog
    evaluation pose when it is not among them, from the rest-pose list the env shares
    (:func:`dexgrasp_env.objects.rest_poses`); each keeps its index in that list."""
    from dexgrasp_env.objects import eval_rest_index, rest_poses

    try:
        asset = cached_asset(spec, config.mesh_density)
        poses = rest_poses(asset, n_drops=config.n_drops)
        chosen = list(range(min(config.rest_poses, len(poses))))
        evaluated = eval_rest_index(asset, n_drops=config.n_drops)
        if evaluated is not None and evaluated not in chosen:
            chosen.append(int(evaluated))
        out = [{"index": k, "quat": poses[k].quat.tolist(), "position": poses[k].position.tolist(),
                "frequency": poses[k].frequency} for k in chosen]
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
    length = float(np.linalg.norm(asset.extents))
    certifier = (Certifier(asset, np.r_[position, quat], cfg.certificate, hand=cfg.hand)
                 if cfg.certify else None)
    stage = RecordStage(cloud, cfg, length, certifier)
    kinematic = _solve_in_batches(kf, cloud, asg, cfg, stage)
    t3 = time.perf_counter()
    result.columns = {"object": np.array(asset.name), "rest_pose": np.r_[position, quat],
                      "rest_pose_index": np.array(result.pose_index), "point_cloud": cloud.points,
                      **stage.columns()}
    kin_time = kf.times.ik + kf.times.checks + kf.times.collision
    result.times = {"sampling": t1 - t0, "triplets": t2 - t1, "ik": kf.times.ik,
                    "checks": kf.times.checks, "collision": kf.times.collision,
                    "forces_and_certificate": t3 - t2 - kin_time, "task": time.perf_counter() - t0}
    result.counts = {"points": len(cloud.points), "feasible_triplets": n_tri,
                     "candidates": len(asg), "ik_attempts": kf.times.attempts,
                     "kinematic_records": kinematic, "dropped_by_force_check": stage.force_rejects,
                     "dropped_by_certificate": dict(stage.failed), "records": len(stage.rows)}


def _solve_in_batches(kf: KinematicFilter, cloud: PoseCloud, asg: np.ndarray,
                      cfg: GenerateConfig, stage: RecordStage) -> int:
    """Run the candidates through IK and the record stage until the cap; returns how many were
    kinematically feasible (the kept records are in ``stage.rows``, in candidate order).

    Candidates go in blocks of ``cfg.batch`` (smaller while a cap is close: 16 per missing
    record, at least 64); block sizes depend only on the task's own progress, so the result
    does not depend on the worker count."""
    cap = cfg.max_grasps_per_pose
    feasible, start = 0, 0
    while start < len(asg) and (cap is None or len(stage.rows) < cap):
        size = cfg.batch if cap is None else min(cfg.batch, max(64, 16 * (cap - len(stage.rows))))
        block = asg[start:start + size]
        p, n = cloud.points[block], cloud.normals[block]
        ok, q = kf.solve(pad_targets(p, n, cfg.pad_depth), n, cloud.position)
        feasible += int(ok.sum())
        for k in np.flatnonzero(ok):  # one at a time, so the cap stops at exactly cap records
            if cap is not None and len(stage.rows) >= cap:
                break
            stage.keep(block[k:k + 1], q[k:k + 1])
        start += size
    return feasible


__all__ = ["ObjectPlan", "PoseResult", "plan_object", "run_pose"]
