"""``generate()``: the whole run - objects to rest poses to shards - on a worker pool, resumable.

1. ``meta/info.json`` is written (or checked against the stored parameters when resuming) and
   temporaries of a killed run are removed.
2. Objects without ``meta/object-<name>.json`` get their rest poses (one task per object); the
   mass each was simulated with (and its mesh file's hash) goes to ``info.json``'s
   ``object_models``, so that the records can be replayed faithfully.
3. Every (object, rest pose) without an intact published shard becomes one task (or
   ``config.parts_per_pose`` tasks, merged into its one shard: :mod:`dexgrasp_dataset.run.parts`;
   a pose's parts are published together; each finished part waits in ``meta/parts/`` until
   then, so a resumed run runs only the parts still missing:
   :mod:`dexgrasp_dataset.run.part_store`): a shard on disk
   is skipped only if its footer reads and its row count and content hash are those of
   ``meta/manifest.json`` (:mod:`dexgrasp_dataset.io.manifest`); a broken one is deleted and
   regenerated (``RunSummary.repaired``), an unlisted readable one adopted. Its records come back
   to this process, which publishes the shard atomically and lists it in the manifest. Failures
   are written to ``meta/failed-*.json`` and reported; the other tasks go on.
4. With ``config.camera_clouds`` K > 0: every published shard without a
   ``clouds-<object>-<pose>.parquet`` gets its K camera clouds
   (:mod:`dexgrasp_dataset.run.camera_clouds`), published atomically the same way.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from tqdm import tqdm

from dexgrasp_dataset.io import meta
from dexgrasp_dataset.caches import expand_objects, is_mesh_path
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.run.part_store import clear_parts, load_parts, save_part
from dexgrasp_dataset.run.parts import merge_parts
from dexgrasp_dataset.run.pool import make_pool
from dexgrasp_dataset.io.manifest import read_manifest, record_shard, shard_problem
from dexgrasp_dataset.io.schema import Q_SIZE, SCHEMA_VERSION, records_table
from dexgrasp_dataset.io.shards import publish_shard, remove_stale_temporaries, safe_name, shard_path
from dexgrasp_dataset.run.task import ObjectPlan, PoseResult, plan_object, run_pose
from dexgrasp_env.errors import InvalidArgumentError


@dataclass
class RunSummary:
    """What a run did: shards written and skipped, records, failures, per-task stage times."""

    out_dir: Path
    written: list[Path] = field(default_factory=list)
    skipped: list[Path] = field(default_factory=list)
    records: int = 0
    failures: list[dict[str, Any]] = field(default_factory=list)
    tasks: list[dict[str, Any]] = field(default_factory=list)
    seconds: float = 0.0
    clouds_written: list[Path] = field(default_factory=list)
    clouds_skipped: list[Path] = field(default_factory=list)
    repaired: dict[str, str] = field(default_factory=dict)  # shard name -> what was wrong


def _info(config: GenerateConfig, objects: list[str]) -> dict[str, Any]:
    hand = config.hand_spec
    model = hand.mjcf.name if hand.mjcf is not None else hand.source
    return {"schema_version": SCHEMA_VERSION, "format": "dexgrasp grasp dataset (parquet shards)",
            "hand": {"source": hand.name, "name": hand.name, "model": model},
            "objects": objects, "parameters": config.parameters(),
            "seeds": {"run": config.seed, "derivation": "numpy SeedSequence([seed, crc32(object), pose, stream])"},
            "pad_target": "contact - pad_depth * normal",
            "columns": "see dexgrasp_dataset.io.schema.SCHEMA"}


def _object_key(spec: str) -> str:
    return Path(spec).stem if is_mesh_path(spec) else spec


def _plans(pool: Any, specs: list[str], config: GenerateConfig, out: Path,
           summary: RunSummary) -> list[ObjectPlan]:
    """Rest poses of every object (stored ones reused)."""
    plans, todo = [], []
    for spec in specs:
        path = meta.object_meta_path(out, _object_key(spec))
        if path.exists():
            plans.append(ObjectPlan(**meta.read_json(path)))
        else:
            todo.append(spec)
    for plan in pool.imap_unordered(_plan_task, [(s, config) for s in todo]):
        key = _object_key(plan.spec)
        if plan.error is not None:
            _fail(out, summary, key, None, plan.spec, plan.error)
            continue
        meta.failure_path(out, key, None).unlink(missing_ok=True)
        meta.write_json(meta.object_meta_path(out, key), plan.__dict__)
        plans.append(plan)
    meta.record_object_models(out, {p.name: meta.object_model(p.spec, p.mass, p.mesh_sha256)
                                    for p in plans if p.mass is not None})
    return sorted(plans, key=lambda p: specs.index(p.spec) if p.spec in specs else len(specs))


def _plan_task(args: tuple[str, GenerateConfig]) -> ObjectPlan:
    return plan_object(*args)


def _pose_task(args: tuple[str, int, dict, GenerateConfig, int]) -> PoseResult:
    return run_pose(*args)


def _fail(out: Path, summary: RunSummary, key: str, pose: int | None, spec: str, error: str) -> None:
    record = {"object": spec, "pose_index": pose, "error": error}
    meta.write_json(meta.failure_path(out, key, pose), record)
    summary.failures.append(record)


def generate(objects: str | list[str], out_dir: str | Path, config: GenerateConfig = GenerateConfig(),
             *, workers: int = 1, backend: str = "process", address: str | None = None,
             progress: bool = True) -> RunSummary:
    """Generate (or resume) a dataset in ``out_dir``; see the module docstring.

    Args:
        objects: ``--objects`` text or a list of specs (names, ``ycb:<name>``, paths, set names).
        out_dir: dataset folder (created).
        config: generation parameters.
        workers: worker processes; backend: ``"process"`` or ``"ray"``; address: the Ray
            cluster's head (``host:port``; :func:`~dexgrasp_dataset.run.pool.make_pool`). The
            records do not depend on the backend, the address or the worker count.
        progress: show a tqdm bar over the pose tasks.

    Raises:
        InvalidArgumentError: a hand whose ``q`` the schema cannot store (``Q_SIZE`` entries).
    """
    if config.hand_spec.nq != Q_SIZE:
        raise InvalidArgumentError(f"hand {config.hand!r} has {config.hand_spec.nq} joints; the "
                                   f"dataset schema stores q with {Q_SIZE}")
    t0 = time.perf_counter()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    specs = expand_objects(objects)
    remove_stale_temporaries(out)
    meta.write_info(out, _info(config, specs))
    if config.camera_clouds > 0:  # other settings on this folder: refused before the slow part
        from dexgrasp_dataset.io.camera_clouds import write_settings

        write_settings(out, _cloud_settings(config).to_json())
    summary = RunSummary(out_dir=out)
    pool = make_pool(backend, workers, address)
    try:
        plans = _plans(pool, specs, config, out, summary)
        jobs, parts = _pose_jobs(plans, config, out, summary)
        stored = sum(len(v) for v in parts.values())
        for key in [k for k, v in parts.items() if len(v) == config.parts_per_pose]:
            _publish_pose(parts.pop(key), out, summary)  # killed after its last part was kept
        unit = "pose" if config.parts_per_pose == 1 else "part"
        bar = tqdm(total=len(jobs) + stored, initial=stored, desc="rest poses", unit=unit,
                   disable=not progress)
        for res in pool.imap_unordered(_pose_task, jobs):
            done = parts.setdefault((res.spec, res.pose_index), [])
            done.append(res)
            if len(done) == config.parts_per_pose:  # the pose's last part: one shard
                _publish_pose(parts.pop((res.spec, res.pose_index)), out, summary)
            else:
                save_part(out, res, config.parts_per_pose)
            bar.update(1)
            bar.set_postfix(records=summary.records)
        bar.close()
        if config.camera_clouds > 0:
            _camera_clouds(pool, out, config, summary, progress)
    finally:
        pool.close()
        pool.join()
    summary.seconds = time.perf_counter() - t0
    return summary


def _cloud_settings(config: GenerateConfig):
    from dexgrasp_dataset.run.camera_clouds import CloudSettings

    return CloudSettings(k=config.camera_clouds, seed=config.seed, hand=config.hand,
                         physics=config.physics, mesh_density=config.mesh_density)


def _camera_clouds(pool: Any, out: Path, config: GenerateConfig, summary: RunSummary,
                   progress: bool) -> None:
    from dexgrasp_dataset.run.camera_clouds import render_missing

    s = render_missing(pool, out, _cloud_settings(config), progress)
    summary.clouds_written += s.written
    summary.clouds_skipped += s.skipped
    summary.failures += s.failures


def _pose_jobs(plans: list[ObjectPlan], config: GenerateConfig, out: Path, summary: RunSummary
               ) -> tuple[list[tuple[str, int, dict, GenerateConfig, int]],
                          dict[tuple[str, int], list[PoseResult]]]:
    """One job per part of every pose without an intact shard, except the parts a killed run
    finished and kept (returned too, by (spec, pose index))."""
    jobs, stored = [], {}
    listed = read_manifest(out)
    for plan in plans:
        for k, pose in enumerate(plan.poses):
            i = int(pose.get("index", k))  # the pose's index in the object's shared rest-pose list
            path = shard_path(out, plan.name, i)
            if path.exists() and _intact(out, path, listed.get(path.name), summary):
                summary.skipped.append(path)
                clear_parts(out, plan.name, i)
                continue
            kept = load_parts(out, plan.name, i, config.parts_per_pose) if config.parts_per_pose > 1 else {}
            if kept:
                stored[(plan.spec, i)] = [replace(r, spec=plan.spec) for r in kept.values()]
            jobs += [(plan.spec, i, pose, config, part) for part in range(config.parts_per_pose)
                     if part not in kept]
    return jobs, stored


def _publish_pose(results: list[PoseResult], out: Path, summary: RunSummary) -> None:
    """Merge a pose's parts into its shard, then drop the parts kept for it; when a part failed,
    the pose's other parts are kept for the rerun."""
    merged = merge_parts(results)
    _publish(merged, out, summary)
    if merged.error is None and merged.columns is not None:
        clear_parts(out, merged.name, merged.pose_index)
    else:
        for res in results:
            save_part(out, res, len(results))


def _intact(out: Path, path: Path, entry: dict | None, summary: RunSummary) -> bool:
    """Whether the shard on disk can be skipped: intact against its manifest entry (an unlisted
    readable shard is adopted into the manifest); a broken one is deleted, its problem kept."""
    problem = shard_problem(path, entry)
    if problem is None:
        if entry is None:
            record_shard(out, path)
        return True
    summary.repaired[path.name] = problem
    path.unlink()
    return False


def _publish(res: PoseResult, out: Path, summary: RunSummary) -> None:
    key = _object_key(res.spec)
    if res.error is not None or res.columns is None:
        _fail(out, summary, key, res.pose_index, res.spec, res.error or "no records returned")
        return
    t0 = time.perf_counter()
    c = res.columns
    table = records_table(str(c["object"]), c["rest_pose"], int(c["rest_pose_index"]),
                          c["point_cloud"], c["q"], c["contacts"], c["normals"], c["forces"],
                          c["assignment"], c["residual"], c.get("certificate"))
    path = shard_path(out, res.name, res.pose_index)
    report = {"object": res.name, "pose_index": res.pose_index, "times": dict(res.times),
              "counts": res.counts}
    # the report first: a run killed between the two regenerates the shard and rewrites it
    meta.write_json(meta.task_report_path(out, res.name, res.pose_index),
                    json.loads(json.dumps(report, default=meta.json_default)))
    publish_shard(table, path)
    record_shard(out, path)
    meta.failure_path(out, key, res.pose_index).unlink(missing_ok=True)
    summary.written.append(path)
    summary.records += table.num_rows
    report["times"]["write"] = time.perf_counter() - t0
    summary.tasks.append(report)

__all__ = ["RunSummary", "generate", "safe_name"]
