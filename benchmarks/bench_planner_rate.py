"""The placement screen of the CVAE planners: time to the first certified plan with and without
it, certified grasps per second when every latent of a budget is solved, and what it rejected.

Run: ``python benchmarks/bench_planner_rate.py [--objects seen,familiar,novel] [--mode compare]
[--max-seconds 20] [--json out.json]``.

- ``--mode compare``: per object and trial t (the camera observation of
  ``env.reset(seed=seed + t)``, the planner's rng ``default_rng([seed + t, 0])``), ``bilevel``
  plans once as variant "off" (``--off-kw``, default ``{"screen": null}``: the screen off) and
  once as "on" (``--on-kw``, default ``{}``: the default planner, screen on), alternating which
  goes first (the keywords' ``"seeds"`` and ``"refine"`` entries replace fields of the
  planner's IK seeding and refinement settings, e.g. ``--off-kw '{"quick_sqp_iters": 1,
  "refine": {"lm_iters": 20}, "seeds": {"ik_iters": 30}}'``); ``--object-mass known`` states
  the simulator's mass in each observation. ``--variants '{"name": {...}, ...}'`` compares any
  number of named variants instead (the first is the baseline of the ratios; the order rotates
  from trial to trial; a variant's ``"budget"`` and ``"certificate"`` entries replace fields of the
  run's ``LatentBudget`` and of ``CertificateConfig()``), and ``--execute`` runs each certified
  plan in ``DexGrasp-v0`` (lift) on the same observation and counts the lifts. Printed:
  certified counts, time to the certified plan (s, median / p25 / p75 over each variant's
  certified objects, and the per-object ratio on the objects both certified), latents drawn (in
  all, and up to the first certified plan) and the placements the screen rejected. ``--clock cpu``: the planners' stage times and their
  ``max_seconds`` budget in the planning thread's CPU seconds (``BilevelPlanner(timer=...)``), so that a
  machine shared with other jobs does not change which latents fit the budget.
- ``--mode rate``: per object, ``--rate-latents`` latents in batches of ``--latents-per-batch``,
  every placement solved as the bilevel planner would (its best ``seeds_per_latent`` IK seeds
  within ``seed_max_residual``, the quick refinement pass, the full SQP on what it left
  infeasible, the certificate's ``prepare``) without stopping at the first certified plan. Each
  placement is also screened; printed: certified placements per second of the whole pipeline
  unscreened and screened (the screened time = the screen + the kept placements' solves), and how
  many placements the screen rejected that certified (the screen's losses). With
  ``--audit-from COMPARE.json`` only the placements the screen rejected in the batches of each
  object's screened plan in that compare run are solved.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from dataclasses import replace
from unittest import mock

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

import dexgrasp_env  # noqa: F401 - first: its platform-aware MUJOCO_GL default precedes mujoco
from planner_rate_tables import print_compare, print_rate, write_records  # noqa: E402 - the sibling module


def _observe(env, name: str, seed: int) -> dict:
    return env.reset(seed=seed, options={"object_name": name})[0]


def compare(args, names: list[str]) -> list[dict]:
    """Screen off / on, one plan each per object."""
    from dexgrasp_agents.planners.registry import make_planner
    from dexgrasp_agents.planners.sampling import LatentBudget
    from dexgrasp_agents.benchmark.worker import with_known_mass
    from dexgrasp_agents.planners.screening import PlacementScreen

    budget = LatentBudget(args.latents_per_batch, args.max_latents, args.max_seconds)
    # the planners' clocks read this timer (BilevelPlanner(timer=...): each plan's StageClock)
    timer = time.thread_time if args.clock == "cpu" else time.perf_counter
    variants = json.loads(args.variants) if args.variants else {"off": json.loads(args.off_kw),
                                                                 "on": json.loads(args.on_kw)}
    planners = {v: make_planner("bilevel", timer=timer, **_variant(kw, budget)) for v, kw in variants.items()}
    names_v = list(planners)
    select = PlacementScreen.select
    stats = {"sampled": 0, "rejected": 0}

    def counting(self, batch, clock=None):
        out = select(self, batch, clock)
        stats["sampled"] += len(batch)
        stats["rejected"] += len(batch) - len(out)
        return out

    import gymnasium as gym

    env = gym.make("DexGrasp-v0", object_name=names[0], protocol="lift")
    records = []
    with mock.patch.object(PlacementScreen, "select", counting):
        for i, (name, seed) in enumerate((n, args.seed + t) for n in names for t in range(args.trials)):
            obs = _observe(env, name, seed)
            if args.object_mass == "known":
                obs = with_known_mass(obs, env)
            for variant in names_v[i % len(names_v):] + names_v[:i % len(names_v)]:  # rotate who goes first
                stats.update(sampled=0, rejected=0)
                t0 = time.perf_counter()
                out, clock = planners[variant].attempt(obs, np.random.default_rng([seed, 0]))
                wall = time.perf_counter() - t0
                plan = out.plan
                lifted = None
                if args.execute and plan is not None:  # the same observation's episode, executed
                    _observe(env, name, seed)
                    lifted = bool(env.step(plan.action())[4]["is_success"])
                rec = {"object": name, "seed": seed, "variant": variant, "certified": plan is not None,
                       "seconds": plan.metadata["timings"]["total"] if plan is not None else None,
                       "wall": wall, "timings": plan.metadata["timings"] if plan is not None else clock.report(),
                       "latents_yielded": out.latents, "refined": out.refined,
                       "screen_sampled": stats["sampled"], "screen_rejected": stats["rejected"],
                       "reasons": dict(out.reasons), "lifted": lifted,
                       "first_latents": plan.metadata.get("first_certified_latents") if plan is not None else None,
                       "capacity_kg": plan.certificate.capacity_kg if plan is not None else None}
                records.append(rec)
                print(json.dumps({k: rec[k] for k in ("object", "seed", "variant", "certified", "seconds",
                                                      "latents_yielded", "screen_sampled",
                                                      "screen_rejected", "lifted")}), flush=True)
                if args.json:
                    write_records(records, args.json)
    env.close()
    print_compare(records, names_v)
    return records


def _variant(kw: dict, budget) -> dict:
    """``make_planner("bilevel", ...)`` keywords from JSON (flat ``BilevelConfig`` /
    ``BilevelStudy`` / ``SceneOptions`` fields): ``"screen": {...}`` (or null) becomes a
    ScreenConfig, ``"seeds": {...}`` the planner's IK seeding (``BILEVEL_SEEDS``) with these
    fields replaced, ``"refine": {...}`` its refinement settings (``planner_refine_config``)
    likewise (``"refine": false`` is the method's switch, as in ``BilevelConfig``),
    ``"budget": {...}`` the run's ``budget`` (a LatentBudget) with these fields replaced,
    ``"certificate": {...}`` the planner's ``CertificateConfig()`` likewise."""
    from dataclasses import replace

    from dexgrasp_agents.planners.bilevel.config import planner_refine_config
    from dexgrasp_agents.planners.bilevel.planner import BILEVEL_SEEDS
    from dexgrasp_agents.planners.screening import ScreenConfig
    from dexgrasp_env.certificate.config import CertificateConfig

    if isinstance(kw.get("screen"), dict):
        kw = {**kw, "screen": ScreenConfig(**kw["screen"])}
    if isinstance(kw.get("seeds"), dict):
        kw = {**kw, "seeds": replace(BILEVEL_SEEDS, **kw["seeds"])}
    kw = {**kw, "budget": replace(budget, **kw.get("budget", {}))}
    if isinstance(kw.get("certificate"), dict):
        kw = {**kw, "certificate": replace(CertificateConfig(), **kw["certificate"])}
    if isinstance(kw.get("refine"), dict):
        kw = {**{k: v for k, v in kw.items() if k != "refine"},
              "refine_config": replace(planner_refine_config(CertificateConfig()), **kw["refine"])}
    return kw


def rate(args, names: list[str]) -> list[dict]:
    """Every latent of the budget solved; the screen's decisions alongside. With
    ``--audit-from`` (a ``--mode compare`` JSON): per object the batches its screened plan drew,
    and only the placements the screen rejected are solved (what the screen lost)."""
    audit = {}
    if args.audit_from:
        with open(args.audit_from) as f:
            audit = {r["object"]: int(r["screen_sampled"]) for r in json.load(f) if r["variant"] == "on"}
        names = [n for n in names if audit.get(n)]
    import gymnasium as gym

    from dexgrasp_agents.planners.bilevel.collision import hand_spheres
    from dexgrasp_agents.planners.bilevel.planner import BilevelPlanner
    from dexgrasp_agents.planners.bilevel.refine import refine_batch
    from dexgrasp_agents.planners.context import PlanningScene, StageClock, single_threaded
    from dexgrasp_agents.planners.proposals import propose, torch_generator
    from dexgrasp_env.errors import SolverError
    from dexgrasp_env.plan import GraspPlan

    planner = BilevelPlanner()  # its settings: refinement, seeds_per_latent, seed_max_residual
    now = time.thread_time if args.clock == "cpu" else time.perf_counter
    env = gym.make("DexGrasp-v0", object_name=names[0], protocol="lift")
    records = []
    with single_threaded():
        kin, cvae = planner.models.kinematics, planner.models.cvae
        spheres = hand_spheres(kin)
        for name in names:
            obs = _observe(env, name, args.seed)
            rng = np.random.default_rng([args.seed, 0])
            scene = PlanningScene.from_observation(obs, planner.options, kin, rng)
            generator = torch_generator(rng)
            config = planner.refine_config
            if planner.study.load_row == "always":  # the planner's load-aware refinement
                from dexgrasp_agents.planners.bilevel.load_level import LoadCases

                config = replace(config, load=LoadCases.from_certifier(scene.certifier))
            quick = replace(config, max_iter=max(1, planner.study.quick_sqp_iters))
            quick_sqp = planner.study.quick_sqp_iters > 0  # 0: the quick pass is the LM pass alone
            drawn = audit[name] if audit else args.rate_latents
            for bi in range(int(np.ceil(drawn / args.latents_per_batch))):
                t0 = now()
                batch = propose(cvae, scene.cloud, scene.surface, args.latents_per_batch, generator)
                t_cvae = now() - t0
                clock = StageClock(timer=now)
                t0 = now()
                result, _ = scene.screen.evaluate(batch, clock)
                t_screen = now() - t0  # its wrench tests, IK (kept rows) and load QPs
                t0 = now()
                seeds = scene.seeder.solve(batch.contacts, batch.normals)
                t_ik = now() - t0
                for b in range(len(batch)):
                    if audit and result.passed[b]:
                        continue
                    ks = [int(k) for k in seeds.order(b) if seeds.residual[b, k] <= planner.config.seed_max_residual]
                    todo = [seeds.q[b, k] for k in ks[: planner.config.seeds_per_latent]]
                    t0 = now()
                    certified = 0
                    # the full SQP from where the planner's starts it: where the quick pass
                    # ended after its SQP iterations, or the IK seed after the LM pass alone
                    for passing, sqp in ((quick, quick_sqp), (config, True)):
                        if not todo:
                            break
                        try:
                            res = refine_batch(np.stack(todo), scene.surface, kin, passing,
                                               table_height=0.0, spheres=spheres, sqp=sqp)
                        except SolverError:
                            break
                        starts, todo = todo, []
                        for q_start, r in zip(starts, res):
                            if not r.success:
                                todo.append(r.q if quick_sqp else q_start)
                                continue
                            plan = scene.certifier.prepare(
                                GraspPlan(q=r.q, contacts=r.points, normals=r.normals, planner="bilevel"))
                            certified += bool(plan.certificate.certified)
                    rec = {"object": name, "batch": bi, "b": b, "certified": certified,
                           "solve_seconds": now() - t0,
                           "passed": bool(result.passed[b]), "mu_ratio": float(result.mu_ratio[b]),
                           "kinematic": bool(result.kinematic[b]), "load": bool(result.load[b]),
                           "rank": int(np.flatnonzero(result.ranking() == b)[0]) if result.passed[b] else None,
                           "batch_cvae": t_cvae, "batch_ik": t_ik, "batch_screen": t_screen}
                    records.append(rec)
                    if args.json:
                        write_records(records, args.json)
                print(name, bi, sum(r["certified"] > 0 for r in records if r["object"] == name), flush=True)
    env.close()
    if audit:
        cert = [r for r in records if r["certified"]]
        print(f"\naudit: {len(records)} rejected placements solved, {len(cert)} certified "
              f"({sorted({r['object'] for r in cert})})")
    else:
        print_rate(records, args.latents_per_batch)
    return records


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--objects", default="seen,familiar,novel")
    p.add_argument("--mode", default="compare", choices=("compare", "rate"))
    p.add_argument("--latents-per-batch", type=int, default=8)
    p.add_argument("--max-latents", type=int, default=32)
    p.add_argument("--max-seconds", type=float, default=20.0)
    p.add_argument("--rate-latents", type=int, default=16, help="latents per object (--mode rate)")
    p.add_argument("--audit-from", default=None,
                   help="rate: solve only the placements the screen rejected in the batches each "
                        "object's screened plan drew in this --mode compare JSON")
    p.add_argument("--part", default="0/1", help="i/n: every n-th object from the i-th (split runs)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--trials", type=int, default=1, help="compare: trials (seeds) per object")
    p.add_argument("--off-kw", default='{"screen": null}',
                   help="compare: JSON of the 'off' variant's BilevelPlanner keywords")
    p.add_argument("--on-kw", default="{}", help="compare: JSON of the 'on' variant's keywords")
    p.add_argument("--variants", default=None,
                   help="compare: JSON {name: keywords} of any number of variants instead of "
                        "--off-kw / --on-kw; the first is the baseline of the ratios")
    p.add_argument("--object-mass", default="assumed", choices=("assumed", "known"),
                   help="compare: known states the simulator's mass in each observation")
    p.add_argument("--clock", default="wall", choices=("wall", "cpu"),
                   help="the planners' stage times and time budget in wall seconds, or in "
                        "the planning thread's CPU seconds (a loaded machine)")
    p.add_argument("--execute", action="store_true",
                   help="compare: also execute each certified plan in DexGrasp-v0 (lift) and count the lifts")
    p.add_argument("--json", default=None, help="write every record here")
    args = p.parse_args()
    from dexgrasp_agents.benchmark.objects import resolve_objects

    i, n = (int(x) for x in args.part.split("/"))
    names = resolve_objects(args.objects)[i::n]
    (compare if args.mode == "compare" else rate)(args, names)


if __name__ == "__main__":
    main()
