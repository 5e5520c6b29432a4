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
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

import dexgrasp_env  # noqa: E402,F401 - first: its platform-aware MUJOCO_GL default precedes mujoco
from certificate_tables import PROTOCOLS, analyse, planner_certificate  # noqa: E402 - the sibling module

SETS = {"dev": "dev", "eval": "seen,familiar,novel"}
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


def row_key(t: dict, k: int) -> dict:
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
    row = {**row_key(t, k), "mode": "dataset", "certified": bool(t["certified"][k]),
           "failed": t["failed"][k], **{n: float(t[n][k]) for n in TERMS},
           "support_max": float("nan")}
    return {**row, **_outcomes(*envs, pose, action, k)}


def observed_certifier(t: dict, env, k: int, config):
    """What a planner sees of record ``k`` of shard columns ``t``: ``env``'s fused camera cloud of
    the object at the record's rest pose (``reset(seed=k)``), the observed model (segmented,
    convex hull, underside completed), its ``Certifier`` under ``config`` (mass unknown) and the
    record as an unprepared ``GraspPlan``. Returns ``(certifier, plan, model)``."""
    from dexgrasp_env.perception import build_model, segment_object
    from dexgrasp_agents.planners.context import observed_cloud
    from dexgrasp_env.certificate import Certifier
    from dexgrasp_env.plan import GraspPlan

    pose = np.asarray(t["rest_pose"][k], float)
    obs, _ = env.reset(seed=k, options={"object_pose": pose})
    cloud = segment_object(observed_cloud(obs), rng=np.random.default_rng(k))
    model = build_model("convex_hull", cloud)
    cert = Certifier(model.asset, model.pose, config, cloud=model.cloud)
    plan = GraspPlan(q=np.asarray(t["q"][k], float), contacts=np.asarray(t["contacts"][k]).reshape(3, 3),
                     normals=np.asarray(t["normals"][k]).reshape(3, 3))
    return cert, plan, model


def _planner_row(t: dict, envs, k: int, config) -> dict:
    pose = np.asarray(t["rest_pose"][k], float)
    cert, plan, _ = observed_certifier(t, envs[0], k, config)
    plan = cert.prepare(plan, exhaustive=True)
    c = plan.certificate
    row = {**row_key(t, k), "mode": "planner", "certified": bool(c.certified),
           "failed": ",".join(c.failed), **{n: float(getattr(c, n)) for n in TERMS},
           "support_max": float(np.max(c.support_gaps))}
    return {**row, **_outcomes(*envs, pose, plan.action(), k)}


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
