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
from dexgrasp_dataset.io.models import mesh_file_sha256
from dexgrasp_dataset.pipeline.reach import cached_reach
from dexgrasp_dataset.pipeline.candidates import candidate_assignments
from dexgrasp_dataset.pipeline.collision import CollisionChecker
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.pipeline.ik_filter import KinematicFilter, pad_targets
from dexgrasp_dataset.pipeline.order import reach_chunks
from dexgrasp_dataset.pipeline.sampling import PoseCloud, pose_cloud
from dexgrasp_dataset.seeding import stream_rng
from dexgrasp_dataset.pipeline.certify import RecordStage
from dexgrasp_dataset.run.parts import Limits, part_candidates, part_limits
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.certificate import Certifier


@dataclass
class ObjectPlan:
    """Result of :func:`plan_object`: the object's name and rest poses, or the error; ``mass``
    (kg) is what the generator simulated, ``mesh_sha256`` the hash of the mesh file's bytes (a
    mesh path or a ``ycb:`` object; None for catalog objects)."""

    spec: str
    name: str = ""
    poses: list[dict] = field(default_factory=list)
    error: str | None = None
    mass: float | None = None
    mesh_sha256: str | None = None


@dataclass
class PoseResult:
    """Result of :func:`run_pose`: the shard's columns (or the error), stage times and counts;
    ``part``: which part of the pose task (:mod:`dexgrasp_dataset.run.parts`)."""

    spec: str
    name: str
    pose_index: int
    part: int = 0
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
        return ObjectPlan(spec=spec, name=asset.name, poses=out, mass=float(asset.mass),
                          mesh_sha256=mesh_file_sha256(spec))
    except Exception:  # noqa: BLE001 - reported per object, the run continues
        return ObjectPlan(spec=spec, error=traceback.format_exc())


def run_pose(spec: str, pose_index: int, pose: dict, config: GenerateConfig,
             part: int = 0) -> PoseResult:
    """The verified records of one (object, rest pose), or of its part ``part`` of
    ``config.parts_per_pose`` (:mod:`dexgrasp_dataset.run.parts`); see the package docstring for
    the stages."""
    if not 0 <= part < config.parts_per_pose:
        raise InvalidArgumentError(f"part must be in [0, {config.parts_per_pose}), got {part}")
    result = PoseResult(spec=spec, name="", pose_index=pose_index, part=part)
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
    asg = part_candidates(asg[:cfg.max_candidates], cfg.reach_chunk, result.part, cfg.parts_per_pose)
    t2 = time.perf_counter()
    checker = CollisionChecker(cached_model(result.spec, cfg.mesh_density, cfg.hand, cfg.physics))
    checker.set_object(position, quat)
    kf = KinematicFilter(cached_kinematics(cfg.hand), checker, asset.sdf_mesh, cloud.rotation,
                         position, cfg)
    length = float(np.linalg.norm(asset.extents))
    certifier = (Certifier(asset, np.r_[position, quat], cfg.certificate,
                           mass=cfg.payload_kg(asset.mass), hand=cfg.hand)
                 if cfg.certify or cfg.certificates else None)
    stage = RecordStage(cloud, cfg, length, certifier)
    table = cached_reach(cfg.hand, cfg.reach_samples, cfg.reach_seed)
    t_reach = time.perf_counter()
    limits = part_limits(cfg.max_grasps_per_pose, cfg.max_ik_attempts, cfg.hopeless_attempts,
                         result.part, cfg.parts_per_pose)
    loop = _solve_in_batches(kf, cloud, asg, cfg, stage, table, limits)
    t3 = time.perf_counter()
    result.columns = {"object": np.array(asset.name), "rest_pose": np.r_[position, quat],
                      "rest_pose_index": np.array(result.pose_index), "point_cloud": cloud.points,
                      **stage.columns()}
    kin_time = kf.times.seeds + kf.times.ik + kf.times.checks + kf.times.collision
    result.times = {"sampling": t1 - t0, "triplets": t2 - t1, "reach": loop.pop("reach_seconds"),
                    "seeds": kf.times.seeds, "ik": kf.times.ik, "checks": kf.times.checks, "collision": kf.times.collision,
                    "task": time.perf_counter() - t0}
    result.times["forces_and_certificate"] = (t3 - t_reach) - kin_time - result.times["reach"]
    result.times["setup"] = t_reach - t2
    result.counts = {"points": len(cloud.points), "feasible_triplets": n_tri,
                     "candidates": len(asg), "ik_attempts": kf.times.attempts, **loop,
                     **kf.times.counts, "dropped_by_force_check": stage.force_rejects,
                     "dropped_by_certificate": dict(stage.failed),
                     "certificate_first_failure": dict(stage.first_failed),
                     "certificates_evaluated": stage.evaluated, "records": len(stage.rows)}


STOP_REASONS = ("cap", "no_record_in_budget", "ik_attempt_budget", "candidates_exhausted")
"""Why a task stopped: it reached ``max_grasps_per_pose``; it had kept no record after
``hopeless_attempts`` IK attempts (reported as such, not searched further); it spent
``max_ik_attempts``; or every candidate was tried."""


def _solve_in_batches(kf: KinematicFilter, cloud: PoseCloud, asg: np.ndarray,
                      cfg: GenerateConfig, stage: RecordStage, table, limits: Limits) -> dict:
    """Run the candidates through the reach order, IK and the record stage until the cap or the
    budget; returns the loop's counts (the kept records are in ``stage.rows``, in IK order).

    Candidates go in blocks of ``cfg.batch`` (smaller while a cap is close: 16 per missing
    record, at least 64); block sizes depend only on the task's own progress, so the result
    does not depend on the worker count."""
    cap, budget, hopeless = limits.cap, limits.budget, limits.hopeless
    out = {"reach_scored": 0, "pruned_by_reach": 0, "ik_candidates": 0, "kinematic_records": 0,
           "stopped_by": "candidates_exhausted", "attempts_to_first_record": -1,
           "reach_seconds": 0.0}
    t0 = time.perf_counter()
    for chunk, pruned in reach_chunks(asg, cloud, cfg, table):
        out["reach_seconds"] += time.perf_counter() - t0
        out["pruned_by_reach"] += pruned
        out["reach_scored"] += pruned + len(chunk)
        start = 0
        while start < len(chunk):
            if cap is not None and len(stage.rows) >= cap:
                out["stopped_by"] = "cap"
                break
            if hopeless is not None and not stage.rows and kf.times.attempts >= hopeless:
                out["stopped_by"] = "no_record_in_budget"
                break
            if budget is not None and kf.times.attempts >= budget:
                out["stopped_by"] = "ik_attempt_budget"
                break
            size = cfg.batch if cap is None else min(cfg.batch, max(64, 16 * (cap - len(stage.rows))))
            block = chunk[start:start + size]
            p, n = cloud.points[block], cloud.normals[block]
            ok, q = kf.solve(pad_targets(p, n, cfg.pad_depth), n, cloud.position)
            out["kinematic_records"] += int(ok.sum())
            out["ik_candidates"] += len(block)
            for k in np.flatnonzero(ok):  # one at a time, so the cap stops at exactly cap records
                if cap is not None and len(stage.rows) >= cap:
                    break
                stage.keep(block[k:k + 1], q[k:k + 1])
                if stage.rows and out["attempts_to_first_record"] < 0:
                    out["attempts_to_first_record"] = kf.times.attempts
            start += size
        if out["stopped_by"] != "candidates_exhausted":
            break
        t0 = time.perf_counter()
    if cap is not None and len(stage.rows) >= cap:
        out["stopped_by"] = "cap"
    return out


__all__ = ["STOP_REASONS", "ObjectPlan", "PoseResult", "plan_object", "run_pose"]
