"""What a worker process does: run the trials of one (planner, object) job and store each.

A job carries names, not objects, so that it pickles to ``spawn`` and Ray workers: the worker
builds the planner with :func:`~dexgrasp_agents.planners.registry.make_planner` (``mode
"rejected"`` passes ``execute_rejected=True``) and the env from the object's spec, and keeps the
last of each (:class:`_WorkerCache`) so consecutive jobs of one object reuse its scene. A job run
in the calling process (one worker) may carry a planner instance instead.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from dexgrasp_agents.benchmark.jsonable import jsonable
from dexgrasp_agents.benchmark.object_spec import ObjectSpec
from dexgrasp_agents.benchmark.results import TrialResult
from dexgrasp_agents.benchmark.schedule import TrialKey
from dexgrasp_agents.benchmark.store import safe, save_trial
from dexgrasp_agents.benchmark.truth import truth_terms
from dexgrasp_env.errors import DexGraspError, InfeasibleError
from dexgrasp_env.hand import DEFAULT_HAND


@dataclass
class Job:
    """The pending trials of one planner on one object.

    Attributes:
        planner: the planner label; instance: a planner object (in-process runs only) or None.
        obj: the object; keys: the trials to run (all of ``planner`` and ``obj``).
        settings: run settings (:data:`~.store.RESULT_SETTINGS`, ``render``, ``render_all``
            (object names whose every successful trial is rendered), ``video`` (record trial 0
            of each planner and object next to its image, mp4 or gif), ``export_dir``, ``hand``).
        out_dir: the run folder (trial files, images) or None (results only returned).
    """

    planner: str
    obj: ObjectSpec
    keys: list[TrialKey]
    settings: dict[str, Any]
    out_dir: str | None = None
    instance: Any = None


@dataclass
class _WorkerCache:
    """The last env and the planners this process built (one per label and mode)."""

    env_key: tuple | None = None
    env: Any = None
    planners: dict[tuple[str, str, str], Any] = field(default_factory=dict)

    def environment(self, obj: ObjectSpec, settings: dict[str, Any]) -> Any:
        import gymnasium as gym

        import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0

        key = (obj, tuple(sorted((k, str(v)) for k, v in settings.items())))
        if key != self.env_key:
            self.release_env()
            self.env = gym.make(
                "DexGrasp-v0", protocol=settings["protocol"], physics=settings["physics"],
                point_cloud_mode=settings["point_cloud"], point_noise=settings["point_noise"],
                n_points=settings["n_points"], hand=settings.get("hand", DEFAULT_HAND),
                render_mode="rgb_array" if settings.get("render") else None,
                record_video=bool(settings.get("video")), **obj.env_kwargs())
            self.env_key = key
        return self.env

    def planner(self, label: str, mode: str, hand: str = DEFAULT_HAND) -> Any:
        from dexgrasp_agents.planners.registry import make_planner

        if (label, mode, hand) not in self.planners:
            kwargs: dict[str, Any] = {"execute_rejected": True} if mode == "rejected" else {}
            if hand != DEFAULT_HAND:
                kwargs["hand"] = hand
            self.planners[(label, mode, hand)] = make_planner(label, **kwargs)
        return self.planners[(label, mode, hand)]

    def release_env(self) -> None:
        if self.env is not None:
            self.env.close()
        self.env, self.env_key = None, None


_CACHE = _WorkerCache()
"""This process's cache (each spawned worker has its own)."""


def release() -> None:
    """Close this process's env and forget its planners (called by in-process runs when done)."""
    _CACHE.release_env()
    _CACHE.planners.clear()


def run_job(job: Job) -> list[dict[str, Any]]:
    """Run every trial of ``job`` (stored as each ends when ``job.out_dir`` is set); returns their
    :meth:`TrialResult.to_dict` in key order."""
    env = _CACHE.environment(job.obj, job.settings)
    out = []
    for key in job.keys:
        planner = job.instance if job.instance is not None and key.mode == "plan" else \
            _CACHE.planner(job.planner, key.mode, job.settings.get("hand", DEFAULT_HAND))
        result = run_trial(env, planner, job.obj, key, job.settings)
        result = _finish(env, job, key, result)
        if job.out_dir is not None:
            save_trial(Path(job.out_dir), key, result, job.settings)
        out.append(result.to_dict())
    return out


def _reason(stage: str, err: Exception) -> str:
    """The failure reason stored with a trial: the stage, the error type and its message."""
    kind = "" if isinstance(err, DexGraspError) else " (unexpected)"
    return f"{stage}: {type(err).__name__}{kind}: {err}"


def _crash(err: Exception) -> dict[str, Any]:
    """``crashed`` and ``traceback`` of a trial that raised ``err`` (inside its ``except``): a
    :class:`DexGraspError` is a verdict on the plan, anything else a crash."""
    if isinstance(err, DexGraspError):
        return {}
    return {"crashed": True, "traceback": traceback.format_exc()}


def run_trial(env: Any, planner: Any, obj: ObjectSpec, key: TrialKey,
              settings: dict[str, Any]) -> TrialResult:
    """Reset with the trial's placement seed, plan with its generator, execute; never raises for
    a failing planner or plan (the trial fails with the reason in ``error``)."""
    seed = int(settings["seed"])
    known = settings.get("object_mass", "assumed") == "known"
    return _plan_and_execute(env, planner, obj, key, key.env_seed(seed), seed, known)


def with_known_mass(observation: dict[str, Any], env: Any) -> dict[str, Any]:
    """``observation`` plus ``"object_mass"``: the simulator's mass (kg) of the object ``env``
    holds now, as a task that states its payload would (``--object-mass known``)."""
    return {**observation, "object_mass": float(env.unwrapped.asset.mass)}


def _plan_and_execute(env: Any, planner: Any, obj: ObjectSpec, key: TrialKey, env_seed: int,
                      seed: int, known_mass: bool = False) -> TrialResult:
    obs, reset_info = env.reset(seed=env_seed)
    if known_mass:
        obs = with_known_mass(obs, env)
    base = TrialResult(key.planner, obj.name, obj.category, key.index, env_seed, False, key.mode)
    start = time.perf_counter()
    try:
        plan = planner.plan(obs, key.planner_rng(seed))
    except Exception as err:  # noqa: BLE001 - any planner failure fails this trial, not the run
        info = {"plan_rejections": err.rejections} if isinstance(err, InfeasibleError) else {}
        return replace(base, error=_reason("plan", err), info=info,
                       plan_time=time.perf_counter() - start, **_crash(err))
    plan_time = time.perf_counter() - start
    record = _plan_record(plan)
    try:
        info = env.step(plan.action())[4]
    except Exception as err:  # noqa: BLE001 - a bad plan fails this trial only
        return replace(base, plan=record, error=_reason("execute", err), plan_time=plan_time,
                       **_crash(err))
    info = {**info, **truth_terms(env, plan, reset_info["object_pose"])}
    diverged = bool(info.get("diverged", False))
    error = f"execute: diverged ({', '.join(info.get('warnings', []))})" if diverged else None
    return replace(base, success=bool(info["is_success"]) and not diverged, info=jsonable(info),
                   plan=record, error=error, plan_time=plan_time,
                   exec_time=float(env.unwrapped.last_wall_time), diverged=diverged)


def _plan_record(plan: Any) -> dict[str, Any] | None:
    try:
        return jsonable(plan)
    except Exception:  # noqa: BLE001 - a plan that cannot be serialised is recorded as missing
        return None


def _finish(env: Any, job: Job, key: TrialKey, result: TrialResult) -> TrialResult:
    """Render the trial's frame where wanted and export its plan to DexGraspBench."""
    settings = job.settings
    if job.out_dir is not None and settings.get("render") and result.info and (
            (key.mode == "plan" and key.index == 0)
            or (result.success and job.obj.name in settings.get("render_all", ()))):
        import imageio.v3 as iio

        rel = Path("images") / safe(key.planner) / f"{safe(key.object)}-{key.mode}-{key.index:03d}.png"
        (Path(job.out_dir) / rel).parent.mkdir(parents=True, exist_ok=True)
        iio.imwrite(Path(job.out_dir) / rel, env.unwrapped.render_object_view())
        result = replace(result, image=str(rel))
        if settings.get("video") and key.mode == "plan" and key.index == 0:
            env.unwrapped.save_video(str(Path(job.out_dir) / rel.with_suffix(".mp4")))
    if settings.get("export_dir") and result.plan is not None and result.info:
        from dexgrasp_agents.benchmark.export import export_trial

        result = replace(result, **export_trial(Path(settings["export_dir"]), job.obj, key,
                                                result, settings))
    return result


__all__ = ["Job", "release", "run_job", "run_trial", "with_known_mass"]
