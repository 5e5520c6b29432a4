"""The CVAE planners in DexGrasp-v0: the paper's Tables 2, 4 and 5 and lift success, plus Fig. 2c-d.

Run: ``python benchmarks/bench_planner.py [--objects seen,familiar,novel] [--trials 1]
[--planners bilevel,cvae_kinematics,cvae_only] [--model-source convex_hull] [--object-mass assumed]
[--figure fig2cd.png]``.

Every trial resets the env with seed ``seed + t`` (camera observation, lift protocol, default
physics) and gives the planner ``np.random.default_rng([seed + t, t])``, as ``dexgrasp-bench``
does. For ``bilevel`` the first plan its refinement or certificate rejected is executed too, from
the same placement (the paper's "rejected plans executed anyway"). Printed, per object set:

- Table 2: pad signed distance to the planner's object model (cm): median, min, max, and the
  largest violation of the band [-0.68, -0.32] cm;
- Table 4: force and torque ratios (%) of the certified plans, median (p25, p75);
- Table 5: seconds per stage (cvae, projection + IK, refinement, certificate, total), median
  (p25, p75), and the median number of latents to the first plan;
- lift success of the executed plans, split by certified / not, and of the rejected plans.
"""

from __future__ import annotations

import argparse
import json
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

import dexgrasp_env  # noqa: F401 - first: its platform-aware MUJOCO_GL default precedes mujoco
from dexgrasp_env.errors import DexGraspError
from dexgrasp_env.hand.layout import PAD_BAND

SETS = ("seen", "familiar", "novel")
STAGES = ("cvae", "ik", "refine", "certify", "total")


def _planner(name: str, args: argparse.Namespace):
    from dexgrasp_agents.planners.registry import make_planner
    from dexgrasp_agents.planners.sampling import LatentBudget

    kw: dict = {"model_source": args.model_source}
    if name in ("bilevel", "cvae_kinematics"):
        kw["budget"] = LatentBudget(args.latents_per_batch, args.max_latents, args.max_seconds)
    if name == "bilevel":
        kw["keep_rejected"] = 1
        kw.update(json.loads(args.bilevel_kw))
    return make_planner(name, **kw)


def _observe(env, name: str, seed: int, privileged: bool, known_mass: bool = False) -> dict:
    obs, info = env.reset(seed=seed, options={"object_name": name})
    if privileged:
        obs = {**obs, "object": name, "object_pose": info["object_pose"]}
    if known_mass:  # the task states the payload (dexgrasp-bench --object-mass known)
        from dexgrasp_agents.benchmark.worker import with_known_mass

        obs = with_known_mass(obs, env)
    return obs


def _execute(env, plan) -> bool:
    info = env.step(plan.action())[4]
    return bool(info["is_success"]) and not bool(info.get("diverged", False))


def _record(planner: str, name: str, cat: str, trial: int, plan, ok: bool | None, seconds: float,
            rejected: bool = False) -> dict:
    cert = plan.certificate
    return {"planner": planner, "object": name, "set": cat, "trial": trial, "rejected": rejected,
            "certified": bool(cert.certified), "failed": list(cert.failed), "lift": ok,
            "signed_distances": [float(d) for d in cert.signed_distances],
            "force_ratio": float(cert.force_ratio), "torque_ratio": float(cert.torque_ratio),
            "timings": plan.metadata.get("timings", {}), "seconds": seconds,
            "latents": plan.metadata.get("latents_tried", np.nan)}


def run_trials(args: argparse.Namespace, names: list[str]) -> tuple[list[dict], dict | None]:
    """Every (planner, object, trial): records, and the first certified bilevel plan (figure)."""
    import gymnasium as gym
    from tqdm import tqdm

    from dexgrasp_agents.benchmark.objects import category

    env = gym.make("DexGrasp-v0", object_name=names[0], protocol="lift")
    records, figure = [], None
    planners = [(p, _planner(p, args)) for p in args.planners.split(",")]
    bar = tqdm(total=len(planners) * len(names) * args.trials, unit="trial")
    for label, planner in planners:
        for name in names:
            for t in range(args.trials):
                seed = args.seed + t
                obs = _observe(env, name, seed, args.model_source == "privileged",
                               args.object_mass == "known")
                cat = category(tuple(env.unwrapped.asset.sets))
                rng = np.random.default_rng([seed, t])
                t0 = time.perf_counter()
                error, diag = None, {}
                try:
                    if label == "bilevel":
                        out, _ = planner.attempt(obs, rng)
                        plan, rejected = out.plan, out.rejected
                        error = None if plan else f"no certified plan: {dict(out.reasons)}"
                        diag = {"reasons": dict(out.reasons), "latents_tried": out.latents,
                                "refinements": out.refined}
                    else:
                        plan, rejected = planner.plan(obs, rng), []
                except DexGraspError as err:  # InfeasibleError: the budget ran out
                    plan, rejected = None, []
                    error = f"{type(err).__name__}: {err}"
                seconds = time.perf_counter() - t0
                if plan is None:
                    records.append({"planner": label, "object": name, "set": cat, "trial": t,
                                    "rejected": False, "certified": False, "lift": None,
                                    "seconds": seconds, "infeasible": True, "error": error, **diag})
                else:
                    records.append({**_record(label, name, cat, t, plan, _execute(env, plan), seconds),
                                    **diag})
                    moved = _moved(plan)
                    if (label == "bilevel" and args.figure_object in (None, name)
                            and (figure is None or moved > figure["moved"])):
                        figure = {"object": name, "seed": seed, "plan": plan, "moved": moved,
                                  "cloud": np.asarray(obs["point_cloud"])}
                for rej in rejected[:1]:
                    _observe(env, name, seed, False)  # the same placement again
                    records.append(_record(label, name, cat, t, rej, _execute(env, rej), seconds,
                                           rejected=True))
                bar.update()
                if args.json:
                    _write_json(records, args.json)
    bar.close()
    env.close()
    return records, figure


def _moved(plan) -> float:
    """Largest distance (m) a contact moved from the projected CVAE placement to the plan."""
    before = plan.metadata.get("projected_contacts")
    if before is None:
        return -1.0
    return float(np.linalg.norm(np.asarray(before) - plan.contacts, axis=1).max())


def _write_json(records: list[dict], path: str) -> None:
    """All records so far, written atomically (a temporary file, then ``os.replace``)."""
    tmp = f"{path}.tmp"
    with open(tmp, "w") as f:
        json.dump(records, f, indent=1, default=float)
    os.replace(tmp, path)


def _spread(values) -> str:
    v = np.asarray([x for x in values if np.isfinite(x)], float)
    if len(v) == 0:
        return "-"
    p25, med, p75 = np.percentile(v, [25, 50, 75])
    return f"{med:.3g} ({p25:.3g}, {p75:.3g})"


def _groups(records: list[dict]):
    for planner in dict.fromkeys(r["planner"] for r in records):
        for cat in (*SETS, "overall"):
            rows = [r for r in records if r["planner"] == planner and (cat == "overall" or r["set"] == cat)]
            if rows:
                yield planner, cat, rows


def print_tables(records: list[dict], model_source: str) -> None:
    lo, hi = (100 * b for b in PAD_BAND)
    print(f"\nObject model: {model_source}. Table 2: pad signed distance (cm) of the executed plans "
          f"(bilevel: certified only); band [{lo:.2f}, {hi:.2f}]")
    print(f"{'planner':16s} {'set':9s} {'n':>3s} {'median':>7s} {'min':>7s} {'max':>7s} {'max viol':>8s}")
    for planner, cat, rows in _groups(records):
        keep = [r for r in rows if not r["rejected"] and "signed_distances" in r
                and (planner != "bilevel" or r["certified"])]
        d = 100 * np.array([x for r in keep for x in r["signed_distances"]])
        if len(d) == 0:
            continue
        viol = max(0.0, float(np.max(np.maximum(lo - d, d - hi))))
        print(f"{planner:16s} {cat:9s} {len(keep):3d} {np.median(d):7.3f} {d.min():7.3f} {d.max():7.3f} {viol:8.3f}")
    print("\nTable 4: force / torque ratio (%) of certified plans, median (p25, p75)")
    for planner, cat, rows in _groups(records):
        cert = [r for r in rows if r["certified"] and not r["rejected"]]
        if cert:
            print(f"{planner:16s} {cat:9s} n={len(cert):3d} force {_spread(r['force_ratio'] for r in cert):24s} "
                  f"torque {_spread(r['torque_ratio'] for r in cert)}")
    print("\nTable 5: seconds per stage of the returned plans, median (p25, p75); latents to the plan")
    for planner, cat, rows in _groups(records):
        done = [r for r in rows if not r["rejected"] and "timings" in r]
        if done:
            cells = " ".join(f"{s}={_spread(r['timings'].get(s, np.nan) for r in done)}" for s in STAGES)
            print(f"{planner:16s} {cat:9s} n={len(done):3d} {cells} latents={_spread(r['latents'] for r in done)}")
    print("\nLift success (executed plans; 'no plan' = InfeasibleError within the budget)")
    for planner, cat, rows in _groups(records):
        plans = [r for r in rows if not r["rejected"]]
        cert = [r for r in plans if r["certified"]]
        unc = [r for r in plans if not r["certified"] and r["lift"] is not None]
        rej = [r for r in rows if r["rejected"]]
        none = sum(r.get("infeasible", False) for r in plans)
        lifted = sum(bool(r["lift"]) for r in plans)
        print(f"{planner:16s} {cat:9s} trials {len(plans):3d}: lifted {lifted:3d}, no plan {none:3d}; "
              f"certified {sum(bool(r['lift']) for r in cert)}/{len(cert)} lifted, "
              f"uncertified {sum(bool(r['lift']) for r in unc)}/{len(unc)}, "
              f"rejected-executed {sum(bool(r['lift']) for r in rej)}/{len(rej)}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--objects", default="seen,familiar,novel")
    p.add_argument("--trials", type=int, default=1)
    p.add_argument("--planners", default="bilevel,cvae_kinematics,cvae_only")
    p.add_argument("--model-source", default="convex_hull", help="convex_hull or privileged")
    p.add_argument("--object-mass", default="assumed", choices=("assumed", "known"),
                   help="known: each observation states the simulator's mass ('object_mass')")
    p.add_argument("--latents-per-batch", type=int, default=8)
    p.add_argument("--max-latents", type=int, default=32)
    p.add_argument("--max-seconds", type=float, default=20.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--figure", default=None, help="write the Fig. 2c-d PNG here")
    p.add_argument("--figure-object", default=None,
                   help="object of the figure (default: the certified plan whose contacts moved most)")
    p.add_argument("--json", default=None, help="write every record here")
    p.add_argument("--bilevel-kw", default="{}",
                   help='JSON of extra bilevel keywords for make_planner (BilevelConfig / BilevelStudy '
                        'fields), e.g. \'{"load_row": "always", "probes": 1}\'')
    args = p.parse_args()
    from dexgrasp_agents.benchmark.objects import resolve_objects

    records, figure = run_trials(args, resolve_objects(args.objects))
    print_tables(records, args.model_source)
    if args.figure and figure is not None:
        from plot_refinement import plot_before_after

        plot_before_after(figure["plan"], figure["cloud"], figure["object"], args.figure)
        print(f"\nwrote {args.figure} ({figure['object']}, seed {figure['seed']})")


if __name__ == "__main__":
    main()
