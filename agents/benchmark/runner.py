"""Run a planner over objects and trials in ``DexGrasp-v0`` and write every output file."""

from __future__ import annotations

import time
from functools import partial
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from dexgrasp_agents.benchmark.jsonable import jsonable
from dexgrasp_agents.benchmark.objects import category, resolve_objects
from dexgrasp_agents.benchmark.results import BenchmarkResult, TrialResult
from tqdm import tqdm

from dexgrasp_env.errors import DexGraspError, InvalidArgumentError


def _reason(stage: str, err: Exception) -> str:
    """The failure reason stored with a trial: the stage, the error type and its message."""
    kind = "" if isinstance(err, DexGraspError) else " (unexpected)"
    return f"{stage}: {type(err).__name__}{kind}: {err}"


def _plan_record(plan: Any) -> dict[str, Any] | None:
    try:
        return jsonable(plan)
    except Exception:  # noqa: BLE001 - a plan that cannot be serialised is recorded as missing
        return None


def _plan_and_execute(
    env: Any, planner: Any, name: str, trial: int, seed: int
) -> TrialResult:
    obs, _ = env.reset(seed=seed, options={"object_name": name})
    result = partial(TrialResult, name, category(tuple(env.unwrapped.asset.sets)), trial, seed)
    start = time.perf_counter()
    try:
        plan = planner.plan(obs, np.random.default_rng([seed, trial]))
    except Exception as err:  # noqa: BLE001 - any planner failure fails this trial, not the run
        return result(False, error=_reason("plan", err), plan_time=time.perf_counter() - start)
    plan_time = time.perf_counter() - start
    try:
        info = env.step(plan.action())[4]
    except Exception as err:  # noqa: BLE001 - a bad plan or a diverged simulation fails this trial only
        return result(False, plan=_plan_record(plan), error=_reason("execute", err),
                      plan_time=plan_time)
    diverged = bool(info.get("diverged", False))
    return result(bool(info["is_success"]) and not diverged, info=jsonable(info), plan=jsonable(plan),
                  plan_time=plan_time, exec_time=float(env.unwrapped.last_wall_time),
                  error=f"execute: diverged ({', '.join(info.get('warnings', []))})" if diverged else None,
                  diverged=diverged)


def run_benchmark(
    planner: Any,
    objects: str | Sequence[str],
    trials: int = 3,
    protocol: str = "lift",
    seed: int = 0,
    out_dir: str | Path | None = None,
    *,
    env_kwargs: dict[str, Any] | None = None,
    render: bool = True,
    progress: bool = True,
) -> BenchmarkResult:
    """Run ``trials`` grasp trials per object and (with ``out_dir``) write the report files.

    Trial ``t`` of every object resets the env with seed ``seed + t`` (the same placements for
    every planner) and gives the planner ``np.random.default_rng([seed + t, t])``.

    Args:
        planner: a :class:`dexgrasp_agents.planners.base.GraspPlanner` (``name``, ``plan(obs, rng)``).
        objects: a set name (``seen`` ...), comma-separated names, or a sequence of names.
        out_dir: folder for results.json, results.csv, success.png and ``grasp_<object>.png``
            (the first trial of each object, rendered at the end of its execution).
        env_kwargs: extra ``DexGraspEnv`` keyword arguments (e.g. ``point_cloud_mode``).
        render: write the per-object grasp images.
    """
    import gymnasium as gym

    import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0

    if int(trials) < 1:
        raise InvalidArgumentError(f"trials must be an integer >= 1, got {trials!r}")
    names = resolve_objects(objects)
    kwargs = {"render_mode": "rgb_array" if render else None, **(env_kwargs or {})}
    env = gym.make("DexGrasp-v0", object_name=names[0], protocol=protocol, **kwargs)
    images: dict[str, np.ndarray] = {}
    records: list[TrialResult] = []
    bar = tqdm(
        total=len(names) * int(trials),
        desc=f"{getattr(planner, 'name', 'planner')}",
        unit="trial",
        disable=not progress,
    )
    try:
        for name in names:
            for t in range(int(trials)):
                records.append(_plan_and_execute(env, planner, name, t, seed + t))
                if render and name not in images:
                    images[name] = env.unwrapped.render_object_view()
                bar.set_postfix(object=name, ok=sum(r.success for r in records))
                bar.update()
    finally:
        bar.close()
        env.close()
    result = BenchmarkResult(
        str(getattr(planner, "name", type(planner).__name__)),
        protocol,
        int(seed),
        records,
        Path(out_dir) if out_dir is not None else None,
    )
    if out_dir is not None:
        from dexgrasp_agents.benchmark.report import write_outputs

        write_outputs(result, images)
    return result


__all__ = ["run_benchmark"]
