"""Does the certificate predict the simulator? Kinematic records certified, then executed.

    python benchmarks/bench_certificate.py --sets dev,eval --records 30 --workers 2 --out runs/cert
    python benchmarks/bench_certificate.py --out runs/cert --analyse-only     # tables again

For each set (``dev``: the development set; ``eval``: the 20 evaluation objects), the paper's
kinematic records (``generate`` with ``certify=False``: wrench-feasible triplets through IK, pad
band and collision; one rest pose per object, the evaluation pose) are produced with every
record's certificate on the true object (the dataset's certificate, the true mass stated). Each
record is then judged twice, in worker processes, one shard at a time (resumable: a shard's rows
are written once, atomically):

- ``dataset``: the stored plan (its squeeze and pre-grasp) executed in ``DexGrasp-v0`` at its rest
  pose, ``lift`` and ``six_direction``, default physics, real mass;
- ``planner``: what a planner sees: the env's fused camera cloud of the object at that pose, the
  planner's observed model (segmented, convex hull, underside completed), the certificate on that
  model and that cloud with the mass unknown (the planner's ``CertificateConfig()``, with the
  capacities through both protocols simulated on the model), and that prepared plan executed on
  the real object, both protocols.

A record is predicted to hold a protocol at its real mass ``m`` when its mode's gating checks
pass (``dataset_certificate().gates`` or ``CertificateConfig().gates``) and the capacity reaches
``margin x m``. Printed per set and mode:
the confusion matrix against ``lift`` and ``six_direction``, per object, the first failed check
against the outcome, and precision / recall / precision lower bound over each margin and over
the closure and support thresholds, with the lowest thresholds whose precision lower bound (95%
confidence) stays >= 95% (``dexgrasp_env.certificate.calibration``). The tables also go to
``OUT/report.md`` and ``OUT/summary.json``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

import dexgrasp_env  # noqa: E402,F401 - first: its platform-aware MUJOCO_GL default precedes mujoco

SETS = {"dev": "dev", "eval": "seen,familiar,novel"}
PROTOCOLS = ("lift", "six_direction")
CAPACITY = {"lift": "capacity_kg", "six_direction": "push_capacity_kg"}
MARGINS = (0.8, 1.0, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0)
CLOSURE = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 4.0)
SUPPORT = (0.0, 0.001, 0.002, 0.003, 0.005, 0.01, 1.0)
TERMS = ("critical_mu", "capacity_kg", "push_capacity_kg", "required_kg", "approach_clearance",
         "hand_clearance", "max_normal_force", "analytic_capacity_kg")


def _generate(set_name: str, out: Path, records: int, workers: int, seed: int) -> Path:
    from dexgrasp_dataset.config import GenerateConfig, dataset_certificate
    from dexgrasp_dataset.run.generation import generate

    root = out / set_name / "records"
    cfg = GenerateConfig(rest_poses=1, max_grasps_per_pose=records, seed=seed, certify=False,
                         certificate=dataset_certificate())
    generate(SETS[set_name], root, cfg, workers=workers, progress=True)
    return root


def _row_key(t: dict, k: int) -> dict:
    return {"object": t["object"][k], "pose": int(t["rest_pose_index"][k]), "row": k}


def _outcomes(env_lift, env_six, pose: np.ndarray, action: dict, seed: int) -> dict:
    out = {}
    for name, env in (("lift", env_lift), ("six_direction", env_six)):
        env.reset(seed=seed, options={"object_pose": pose})
        info = env.step(action)[4]
        out[name] = bool(info["is_success"]) and not info.get("diverged", False)
        if name == "lift":
            out["fingers_after_lift"] = int(sum(bool(v) for v in info["finger_contact"].values()))
    return out


def _dataset_rows(t: dict, envs, k: int) -> dict:
    from dexgrasp_dataset.run.replay_action import record_action

    pose = np.asarray(t["rest_pose"][k], float)
    action = record_action(t, k)  # the record as stored, as `validate` replays it
    row = {**_row_key(t, k), "mode": "dataset", "certified": bool(t["certified"][k]),
           "failed": t["failed"][k], **{n: float(t[n][k]) for n in TERMS},
           "support_max": float("nan")}
    return {**row, **_outcomes(*envs, pose, action, k)}


def _planner_row(t: dict, envs, k: int, config) -> dict:
    from dexgrasp_agents.perception import build_model, segment_object
    from dexgrasp_agents.planners.context import observed_cloud
    from dexgrasp_env.certificate import Certifier
    from dexgrasp_env.plan import GraspPlan

    pose = np.asarray(t["rest_pose"][k], float)
    obs, _ = envs[0].reset(seed=k, options={"object_pose": pose})
    cloud = segment_object(observed_cloud(obs), rng=np.random.default_rng(k))
    model = build_model("convex_hull", cloud)
    cert = Certifier(model.asset, model.pose, config, cloud=model.cloud)
    plan = GraspPlan(q=np.asarray(t["q"][k], float), contacts=np.asarray(t["contacts"][k]).reshape(3, 3),
                     normals=np.asarray(t["normals"][k]).reshape(3, 3))
    plan = cert.prepare(plan, exhaustive=True)
    c = plan.certificate
    row = {**_row_key(t, k), "mode": "planner", "certified": bool(c.certified),
           "failed": ",".join(c.failed), **{n: float(getattr(c, n)) for n in TERMS},
           "support_max": float(np.max(c.support_gaps))}
    return {**row, **_outcomes(*envs, pose, plan.action(), k)}


def planner_certificate():
    """The planner's certificate (``CertificateConfig()``) with both capacities simulated, so
    that ``six_direction`` is calibrated too (the planner itself simulates ``lift`` only)."""
    from dataclasses import replace

    from dexgrasp_env.certificate import CertificateConfig

    return replace(CertificateConfig(), capacity=("lift", "six_direction"))


def _gates() -> dict[str, frozenset[str]]:
    """The checks that gate before the capacity, per mode: the dataset's and the planner's."""
    from dexgrasp_dataset.config import dataset_certificate

    return {"dataset": frozenset(dataset_certificate().gates),
            "planner": frozenset(planner_certificate().gates)}


def _shard_task(args: tuple[str, str, str]) -> str:
    """Judge every record of one shard in both modes; writes (atomically) and returns its file."""
    import gymnasium as gym

    from dexgrasp_dataset.io.shards import atomic_write_bytes

    shard, name, target = args
    t = pq.read_table(shard).to_pydict()
    envs = [gym.make("DexGrasp-v0", object_name=name, protocol=p) for p in PROTOCOLS]
    config = planner_certificate()
    rows = []
    try:
        for k in range(len(t["q"])):
            rows.append(_dataset_rows(t, envs, k))
            rows.append(_planner_row(t, envs, k, config))
    finally:
        for env in envs:
            env.close()
    sink = pa.BufferOutputStream()
    pq.write_table(pa.Table.from_pylist(rows) if rows else pa.table({"object": []}), sink)
    atomic_write_bytes(Path(target), sink.getvalue().to_pybytes())
    return target


def _judge(records: Path, out: Path, workers: int) -> list[dict]:
    from tqdm import tqdm

    from dexgrasp_dataset.io.shards import list_shards
    from dexgrasp_dataset.run.pool import make_pool

    out.mkdir(parents=True, exist_ok=True)
    jobs = []
    for shard in list_shards(records):
        names = pq.read_table(shard, columns=["object"]).column(0)
        target = out / shard.name.replace("shard-", "judged-")
        if len(names) and not target.exists():
            jobs.append((str(shard), names[0].as_py(), str(target)))
    if jobs:
        pool = make_pool("process", max(1, workers))
        try:
            for _ in tqdm(pool.imap_unordered(_shard_task, jobs), total=len(jobs), desc="judge",
                          unit="shard"):
                pass
        finally:
            pool.close()
            pool.join()
    rows: list[dict] = []
    for path in sorted(out.glob("judged-*.parquet")):
        rows.extend(r for r in pq.read_table(path).to_pylist() if r.get("mode"))
    return rows


# --- analysis -----------------------------------------------------------------------------------
def _mass(rows: list[dict]) -> dict[str, float]:
    from dexgrasp_env.objects import load_object

    return {name: load_object(name).mass for name in sorted({r["object"] for r in rows})}


def _pre_ok(row: dict, closure: float | None = None, support: float | None = None) -> bool:
    """The mode's gating checks hold (optionally with force closure at another ratio of the
    pyramid mu, or another support gap, re-judged from the stored terms)."""
    failed = {f for f in row["failed"].split(",") if f} & _GATES[row["mode"]]
    if closure is not None:
        failed.discard("wrench")  # the squeeze part of the check rarely fails alone
        if not row["critical_mu"] <= closure * _MU:
            return False
    if support is not None:
        failed.discard("support")
        if row["mode"] == "planner" and not row["support_max"] <= support:
            return False
    return not failed


def _closure_mu() -> float:
    from dexgrasp_dataset.config import dataset_certificate

    return dataset_certificate().mu


_MU = _closure_mu()  # the pyramid coefficient the wrench screen's closure ratio multiplies
_GATES = _gates()


def _predict(rows, mass, protocol, margin=1.2, closure=None, support=None) -> np.ndarray:
    key = CAPACITY[protocol]
    return np.array([_pre_ok(r, closure, support) and r[key] >= margin * mass[r["object"]] - 1e-9
                     for r in rows], bool)


def _table(rows, mass, protocol) -> list[str]:
    from dexgrasp_env.certificate.calibration import Confusion

    actual = np.array([r[protocol] for r in rows], bool)
    lines = [f"| threshold | value | predicted | precision | precision LB | recall |",
             "|---|---|---|---|---|---|"]
    sweeps = [("margin", m, dict(margin=m)) for m in MARGINS]
    sweeps += [("closure x mu", c, dict(closure=c)) for c in CLOSURE]
    sweeps += [("support (m)", s, dict(support=s)) for s in SUPPORT]
    for label, value, kw in sweeps:
        c = Confusion.of(_predict(rows, mass, protocol, **kw), actual)
        lines.append(f"| {label} | {value} | {c.tp + c.fp} | {c.precision:.3f} | "
                     f"{c.precision_lower:.3f} | {c.recall:.3f} |")
    return lines


def _per_object(rows, mass, protocol) -> list[str]:
    lines = ["| object | records | held | predicted | predicted & held |", "|---|---|---|---|---|"]
    pred = _predict(rows, mass, protocol)
    for name in sorted(mass):
        idx = [i for i, r in enumerate(rows) if r["object"] == name]
        held = sum(rows[i][protocol] for i in idx)
        lines.append(f"| {name} | {len(idx)} | {held} | {int(pred[idx].sum())} | "
                     f"{int(sum(pred[i] and rows[i][protocol] for i in idx))} |")
    return lines


def _per_check(rows, mass, protocol) -> list[str]:
    from collections import Counter

    first, held = Counter(), Counter()
    pred = _predict(rows, mass, protocol)
    for r, p in zip(rows, pred):
        failed = [f for f in r["failed"].split(",") if f and f in _GATES[r["mode"]]]
        name = failed[0] if failed else ("certified" if p else "capacity")
        first[name] += 1
        held[name] += bool(r[protocol])
    lines = ["| first failed check | records | held anyway |", "|---|---|---|"]
    lines += [f"| {k} | {first[k]} | {held[k]} |" for k in sorted(first)]
    return lines


def analyse(rows: list[dict], out: Path) -> dict:
    """Print and write the tables of the module docstring; returns the summary."""
    from dexgrasp_env.certificate.calibration import Confusion, lowest_threshold

    mass = _mass(rows)
    report, summary = [], {}
    for set_name in sorted({r["set"] for r in rows}):
        for mode in ("dataset", "planner"):
            sel = [r for r in rows if r["set"] == set_name and r["mode"] == mode]
            for protocol in PROTOCOLS:
                actual = np.array([r[protocol] for r in sel], bool)
                c = Confusion.of(_predict(sel, mass, protocol), actual)
                ratio = np.array([r[CAPACITY[protocol]] / mass[r["object"]] if _pre_ok(r) else np.nan
                                  for r in sel])
                best = lowest_threshold(ratio, actual, MARGINS)
                key = f"{set_name}/{mode}/{protocol}"
                summary[key] = {"records": len(sel), "held": int(actual.sum()), **vars(c),
                                "precision": c.precision, "precision_lower": c.precision_lower,
                                "recall": c.recall, "lowest_margin": best,
                                "three_fingers": float(np.mean([r["fingers_after_lift"] == 3 for r, p in
                                                                zip(sel, _predict(sel, mass, protocol)) if p] or [np.nan]))}
                report += [f"\n## {key}: {len(sel)} records, {int(actual.sum())} held", "",
                           f"certified at margin 1.2: {c.tp + c.fp}; held {c.tp} (precision "
                           f"{c.precision:.3f}, lower bound {c.precision_lower:.3f}); recall "
                           f"{c.recall:.3f}; lowest margin with precision LB >= 0.95: {best}", "",
                           *_table(sel, mass, protocol), "", *_per_check(sel, mass, protocol), "",
                           *_per_object(sel, mass, protocol)]
    text = "\n".join(report)
    print(text)
    (out / "report.md").write_text(text + "\n")
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    return summary


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--sets", default="dev,eval", help="comma-separated: dev, eval")
    p.add_argument("--records", type=int, default=30, help="kinematic records per rest pose")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="runs/certificate")
    p.add_argument("--analyse-only", action="store_true", help="tables from the judged files only")
    args = p.parse_args()
    out = Path(args.out)
    rows: list[dict] = []
    start = time.perf_counter()
    for set_name in args.sets.split(","):
        if set_name not in SETS:
            raise SystemExit(f"unknown set {set_name!r}; valid choices: {', '.join(SETS)}")
        records = out / set_name / "records"
        if not args.analyse_only:
            records = _generate(set_name, out, args.records, args.workers, args.seed)
        found = _judge(records, out / set_name / "judged", 0 if args.analyse_only else args.workers)
        rows.extend({**r, "set": set_name} for r in found)
    print(f"judged {len(rows)} rows in {time.perf_counter() - start:.0f} s")
    analyse(rows, out)


if __name__ == "__main__":
    main()
