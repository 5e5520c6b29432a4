"""Run planners over objects and trials in ``DexGrasp-v0``, in parallel and resumably.

Every trial's outcome depends only on its key and the run's settings (:mod:`.schedule`), so the
results are the same for any worker count and backend; with ``out_dir`` each trial is stored as
it ends (:mod:`.store`) and a later run with the same folder and settings runs only the missing
ones and the crashed ones (a crash is a bug, not a result: after the fix they run again).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tqdm import tqdm

from dexgrasp_agents.benchmark.object_spec import ObjectSpec
from dexgrasp_agents.benchmark.objects import resolve_object_specs
from dexgrasp_agents.benchmark.results import BenchmarkResult, TrialResult
from dexgrasp_agents.benchmark.schedule import TrialKey, parse_trials, trial_keys
from dexgrasp_agents.benchmark.store import load_trial, write_json_atomic
from dexgrasp_agents.benchmark.worker import Job, release, run_job
from dexgrasp_env.env.config import POINT_CLOUD_MODES
from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.hand import DEFAULT_HAND, hand_name
from dexgrasp_env.execution import list_protocols
from dexgrasp_env.sim.presets import PHYSICS_PRESETS

OBJECT_MASS = ("assumed", "known")
DIVERSITY_OBJECT = "sugar_box"
"""The paper's Fig. 4 object (upright: its evaluation pose): every success on it is rendered."""


def run_benchmark(planners: Any, objects: str | Sequence[str], trials: int | str = 3, *,
                  protocol: str = "lift", physics: str = "default", seed: int = 0,
                  out_dir: str | Path | None = None, workers: int = 1, backend: str = "process",
                  point_cloud: str = "cameras", point_noise: float = 0.0, n_points: int = 1024,
                  rejected_trials: int = 0, export_dir: str | Path | None = None,
                  default_density: float | None = None, object_mass: str = "assumed",
                  hand: str = DEFAULT_HAND, render: bool = True,
                  video: bool = False, progress: bool = True,
                  report: bool = True) -> BenchmarkResult:
    """Run every trial of every planner on every object; write the report with ``out_dir``.

    Args:
        planners: a label (``"hardcoded"``, ``"a,b"``, ``"module:Factory"``), a planner object,
            or a sequence of them; planner objects need ``workers=1`` (they do not travel to
            worker processes).
        objects: sets, catalog names and mesh folders (:func:`resolve_object_specs`).
        trials: trials per object, an int or ``--trials`` text (``"cvae=6,hardcoded=3"``).
        protocol: a registered protocol (:func:`dexgrasp_env.list_protocols`: ``lift``,
            ``six_direction``, ``tabletop``, or one registered in this process; worker
            processes must import the module that registers it); physics: a physics preset
            (:data:`~dexgrasp_env.sim.presets.PHYSICS_PRESETS`); point_cloud: a point cloud
            mode (:data:`~dexgrasp_env.env.config.POINT_CLOUD_MODES`: ``cameras``, fused
            depth, the paper's, or ``surface``); point_noise: m; n_points: cloud size.
        seed: base seed of every trial seed (:class:`~.schedule.TrialKey`).
        out_dir: run folder: trial files, images, and (``report``) the report files.
        workers, backend: worker processes and ``"process"`` or ``"ray"``
            (:func:`dexgrasp_dataset.run.pool.make_pool`).
        rejected_trials: per object, extra trials of planners that accept
            ``execute_rejected=True``: the plan their refinement rejected is executed (Table 3).
        export_dir: also write every executed plan as a DexGraspBench grasp file there.
        default_density: kg/m^3 for mesh-folder objects without a ``masses.json`` entry.
        object_mass: ``"assumed"`` (default, the paper's setting: the planner knows no mass and
            assumes one) or ``"known"``: each observation also carries ``"object_mass"``, the
            simulator's mass (kg), as a task stating its payload would; the report says which.
        hand: the hand of the scene and of the planners (a registered name,
            ``dexgrasp_env.list_hands()``); labelled planners get ``hand=`` when it is not the
            default hand (a user factory must accept it then).
        render: render each (planner, object)'s first trial and every success on the diversity
            object (needs ``out_dir``); video: also record each (planner, object)'s first
            trial as a video next to its image (slower: every trial renders frames).

    Raises:
        UnknownNameError: an unknown planner, protocol, physics, point cloud, hand or object.
        InvalidArgumentError: a bad count, or planner objects with ``workers > 1``.
    """
    _check_choice("protocol", protocol, list_protocols())
    _check_choice("physics preset", physics, PHYSICS_PRESETS)
    _check_choice("point cloud mode", point_cloud, POINT_CLOUD_MODES)
    _check_choice("object mass", object_mass, OBJECT_MASS)
    if int(workers) < 1:
        raise InvalidArgumentError(f"--workers must be an integer >= 1, got {workers!r}")
    if int(rejected_trials) < 0:
        raise InvalidArgumentError(f"--rejected-trials must be >= 0, got {rejected_trials!r}")
    from dexgrasp_dataset.run.pool import BACKENDS

    _check_choice("backend", backend, BACKENDS)
    labels, instances = _planners(planners, int(workers))
    counts = parse_trials(trials, labels)
    rejected, skipped = _rejected_support(labels, int(rejected_trials))
    specs = resolve_object_specs(objects, default_density=default_density)
    settings = dict(protocol=protocol, physics=physics, seed=int(seed), point_cloud=point_cloud,
                    point_noise=float(point_noise), n_points=int(n_points), object_mass=object_mass,
                    hand=hand_name(hand),
                    render=bool(render and out_dir is not None), render_all=[DIVERSITY_OBJECT],
                    video=bool(video and render and out_dir is not None),
                    export_dir=str(Path(export_dir).resolve()) if export_dir else None)
    keys = trial_keys(labels, [s.name for s in specs], counts, rejected)
    root = Path(out_dir).resolve() if out_dir is not None else None
    done = _resume(root, keys, settings)
    if root is not None:
        write_json_atomic(root / "run.json", {
            "settings": settings, "planners": labels, "trials": counts, "rejected": rejected,
            "rejected_skipped": skipped, "objects": [vars(s) for s in specs]})
    jobs = _jobs(keys, done, specs, settings, root, instances, int(workers))
    if export_dir and jobs:
        from dexgrasp_agents.benchmark.export import write_object_folders

        write_object_folders(Path(settings["export_dir"]), specs)
    found = dict(done)
    found.update(_execute(jobs, int(workers), backend, progress, len(keys) - len(done)))
    result = BenchmarkResult([found[k] for k in keys], protocol, physics, int(seed), root,
                             settings={**settings, "trials": counts, "rejected": rejected,
                                       "rejected_skipped": skipped, "workers": int(workers),
                                       "backend": backend, "resumed": len(done),
                                       "objects": {s.name: vars(s) for s in specs}})
    if root is not None and report:
        from dexgrasp_agents.benchmark.report.write import write_report

        write_report(result)
    return result


def _check_choice(kind: str, value: str, choices: Sequence[str]) -> None:
    if value not in choices:
        raise unknown_name(kind, value, choices)


def _planners(spec: Any, workers: int) -> tuple[list[str], dict[str, Any]]:
    """Labels in order, and the planner object of each (built here to fail early on bad names)."""
    from dexgrasp_agents.planners.registry import make_planner

    items = spec.split(",") if isinstance(spec, str) else \
        list(spec) if isinstance(spec, (list, tuple)) else [spec]
    labels, instances = [], {}
    for item in items:
        if isinstance(item, str):
            label = item.strip()
            if not label:
                continue
            planner = make_planner(label)
        else:
            if workers > 1:
                raise InvalidArgumentError(
                    f"planner object {item!r} runs in-process only (workers=1); name it "
                    "(registered name or 'package.module:Factory') to use worker processes")
            planner, label = item, str(getattr(item, "name", type(item).__name__))
        if label in instances:
            raise InvalidArgumentError(f"planner {label!r} is listed twice")
        labels.append(label)
        instances[label] = planner
    if not labels:
        raise InvalidArgumentError(f"no planner selected by {spec!r}")
    return labels, instances


def _rejected_support(labels: list[str], n: int) -> tuple[dict[str, int], list[str]]:
    """Rejected-plan trial counts for the planners whose factory accepts ``execute_rejected``."""
    from dexgrasp_agents.planners.registry import make_planner

    if n == 0:
        return {}, []
    ok, skipped = {}, []
    for label in labels:
        try:
            make_planner(label, execute_rejected=True)
            ok[label] = n
        except TypeError:
            skipped.append(label)
    return ok, skipped


def _resume(root: Path | None, keys: list[TrialKey], settings: dict) -> dict[TrialKey, TrialResult]:
    if root is None:
        return {}
    found = {k: load_trial(root, k, settings) for k in keys}
    return {k: r for k, r in found.items() if r is not None and not r.crashed}  # crashes rerun


def _jobs(keys: list[TrialKey], done: dict, specs: list[ObjectSpec], settings: dict,
          root: Path | None, instances: dict[str, Any], workers: int) -> list[Job]:
    """The pending trials as jobs of one planner and object each; a (planner, object) with many
    trials is split so that every worker gets work (about two jobs per worker at least)."""
    by_name = {s.name: s for s in specs}
    groups: dict[tuple[str, str], list[TrialKey]] = {}
    for k in keys:
        if k not in done:
            groups.setdefault((k.object, k.planner), []).append(k)
    pending = sum(map(len, groups.values()))
    size = max(1, -(-pending // (2 * workers))) if workers > 1 else max(1, pending)
    return [Job(p, by_name[o], ks[i:i + size], settings, str(root) if root else None,
                instances.get(p))
            for (o, p), ks in groups.items() for i in range(0, len(ks), size)]


def _execute(jobs: list[Job], workers: int, backend: str, progress: bool,
             total: int) -> dict[TrialKey, TrialResult]:
    from dexgrasp_dataset.run.pool import make_pool

    if not jobs:
        return {}
    n = min(workers, len(jobs)) if backend == "process" else workers
    in_process = backend == "process" and n == 1
    if not in_process:  # planners travel by name; each worker builds its own
        jobs = [Job(j.planner, j.obj, j.keys, j.settings, j.out_dir) for j in jobs]
    pool = make_pool(backend, n)
    out: dict[TrialKey, TrialResult] = {}
    bar = tqdm(total=total, desc="trials", unit="trial", disable=not progress)
    try:
        for docs in pool.imap_unordered(run_job, jobs):
            for doc in docs:
                r = TrialResult.from_dict(doc)
                out[TrialKey(r.planner, r.object, r.mode, r.trial)] = r
            bar.update(len(docs))
            bar.set_postfix(ok=sum(r.success for r in out.values()))
    except BaseException:  # interrupted: stop the workers now (finished trials are on disk)
        if hasattr(pool, "terminate"):
            pool.terminate()
        raise
    finally:
        bar.close()
        pool.close()
        pool.join()
        if in_process:
            release()
    return out


__all__ = ["DIVERSITY_OBJECT", "OBJECT_MASS", "run_benchmark"]
