"""What two changes to the certificate would do, measured on the records ``bench_certificate.py``
already judged (its ``--out`` folder): each planner-mode record is certified again on the same
observation, never executed again; the simulator's stored outcomes are the reference.

    python benchmarks/certificate_probes.py ladder --out runs/cert --ratio 1.1
    python benchmarks/certificate_probes.py support --out runs/cert

- ``ladder``: the capacity bisected (``lift``) on a finer payload ladder, geometric with
  ``--ratio`` from the lowest level to the highest, the default levels kept. Printed per set:
  how often the fine capacity, floored to the default ladder, reproduces the stored one, and
  precision / recall against ``lift`` of "the gates pass and the capacity reaches margin x the
  real mass" on the default ladder, on the fine one, and on any coarser ladder (the fine
  capacity floored to it; :data:`LADDERS` names them), at each margin.
- ``support``: the pads' contact points and model normals, the observed cloud and the pads'
  signed distances to the object's true surface (the simulator's mesh at its true pose). Printed
  per set: precision / recall of the stored capacity prediction (margin 1.2) gated by other
  support rules (the wide radius alone, as before 2026-12-24; the lateral radius; the gap of the
  few points nearest the normal line; a quantile of the gaps instead of the least), and, for
  every record predicted to hold that dropped, its pads' support gaps and true-surface
  distances (mm): whether any support rule could have seen it.
"""

from __future__ import annotations

import argparse
import json
from functools import partial
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from bench_certificate import observed_certifier, row_key  # noqa: E402 - the sibling module

LADDERS = {"coarse (default)": None,
           "x1.2 (18 levels)": (0.05, 0.06, 0.07, 0.085, 0.1, 0.12, 0.14, 0.17, 0.2, 0.24, 0.29, 0.35,
                                0.42, 0.5, 0.6, 0.7, 0.85, 1.0)}
MARGINS = (1.0, 1.1, 1.2, 1.35)
SUPPORT_RULES = {"under the pad (5 mm), else 15 mm (default)": None,
                 "least gap, 15 mm (before 2026-12-24)": dict(lateral=0.015),
                 "least gap, 10 mm": dict(lateral=0.010), "least gap, 8 mm": dict(lateral=0.008),
                 "3 nearest the line, 15 mm": dict(lateral=0.015, nearest=3),
                 "25% quantile, 15 mm": dict(lateral=0.015, quantile=0.25)}
SUPPORT_GAPS = (0.003, 0.0035, 0.005, 0.008)


def fine_ladder(ratio: float) -> tuple[float, ...]:
    """The default payload levels and a geometric ladder of ``ratio`` between its ends (kg)."""
    from dexgrasp_env.certificate.config import DEFAULT_PAYLOADS

    if not ratio > 1.0:
        raise SystemExit(f"--ratio must be > 1, got {ratio}")
    levels, x = set(DEFAULT_PAYLOADS), DEFAULT_PAYLOADS[0]
    while x < DEFAULT_PAYLOADS[-1]:
        levels.add(round(x, 4))
        x *= ratio
    return tuple(sorted(levels))


def _each_record(shard: str, config, measure) -> list[dict]:
    import gymnasium as gym

    t = pq.read_table(shard).to_pydict()
    if not t.get("q"):
        return []
    env = gym.make("DexGrasp-v0", object_name=t["object"][0], protocol="lift")
    try:
        return [{**row_key(t, k), **measure(t, k, *observed_certifier(t, env, k, config))}
                for k in range(len(t["q"]))]
    finally:
        env.close()


def _ladder_task(shard: str, ratio: float) -> list[dict]:
    from dataclasses import replace

    from dexgrasp_env.certificate import CertificateConfig

    config = replace(CertificateConfig(), payload_levels=fine_ladder(ratio), capacity=("lift",))

    def measure(t, k, cert, plan, model):
        c = cert.prepare(plan, exhaustive=True).certificate
        return {"fine_kg": float(c.capacity_kg), "fine_failed": ",".join(c.failed)}

    return _each_record(shard, config, measure)


def _support_task(shard: str) -> list[dict]:
    from dexgrasp_env.certificate import CertificateConfig
    from dexgrasp_env.perception import privileged_model

    def measure(t, k, cert, plan, model):
        plan = cert.prepare(plan, simulate=False)
        pads = cert.probe.probe(plan.q).pads  # the pad frames the certificate's checks use
        points, normals = np.stack([p.point for p in pads]), np.stack([p.normal for p in pads])
        truth = privileged_model(t["object"][k], np.asarray(t["rest_pose"][k], float))
        return {"points": points.tolist(), "normals": normals.tolist(), "cloud": model.cloud.tolist(),
                "true_mm": (1e3 * truth.signed_distance(points)).tolist(),
                "gaps_mm": (1e3 * np.asarray(plan.certificate.support_gaps)).tolist()}

    return _each_record(shard, CertificateConfig(), measure)


def _run(task, out: Path, name: str, workers: int) -> dict[str, list[dict]]:
    """Per set folder of ``out``: ``task(shard)``'s rows over its record shards (cached in
    ``OUT/SET/probe-NAME.json``)."""
    from tqdm import tqdm

    from dexgrasp_dataset.io.shards import atomic_write_bytes, list_shards
    from dexgrasp_dataset.run.pool import make_pool

    found = {}
    for set_dir in sorted(p for p in out.iterdir() if (p / "judged").is_dir()):
        cache = set_dir / f"probe-{name}.json"
        if not cache.exists():
            jobs = [str(s) for s in list_shards(set_dir / "records")]
            pool, rows = make_pool("process", max(1, workers)), []
            try:
                for part in tqdm(pool.imap_unordered(task, jobs), total=len(jobs), desc=f"{set_dir.name} {name}"):
                    rows.extend(part)
            finally:
                pool.close()
                pool.join()
            atomic_write_bytes(cache, json.dumps(rows).encode())
        found[set_dir.name] = json.loads(cache.read_text())
    return found


def _judged(set_dir: Path) -> dict[tuple, dict]:
    rows = [r for path in sorted(set_dir.glob("judged/judged-*.parquet"))
            for r in pq.read_table(path).to_pylist() if r.get("mode") == "planner"]
    return {(r["object"], r["pose"], r["row"]): r for r in rows}


def _gates() -> frozenset[str]:
    """The checks that gate the planner's certificate before its capacity."""
    from dexgrasp_env.certificate import CertificateConfig

    return frozenset(CertificateConfig().gates)


def _gated(failed: str, gates: frozenset[str]) -> bool:
    """None of ``gates`` is among the comma-separated ``failed`` checks."""
    return not ({f for f in failed.split(",") if f} & gates)


def _floor(kg: float, levels) -> float:
    below = [x for x in levels if x <= kg + 1e-9]
    return max(below) if below else 0.0


def _line(label: str, predicted: np.ndarray, held: np.ndarray) -> str:
    from dexgrasp_env.certificate.calibration import Confusion

    c = Confusion.of(predicted, held)
    return (f"| {label} | {c.tp + c.fp} | {c.precision:.3f} | {c.precision_lower:.3f} | "
            f"{c.recall:.3f} | {c.fp} |")


HEADER = ["| rule | predicted | precision | precision LB | recall | predicted, dropped |",
          "|---|---|---|---|---|---|"]


def _pairs(out: Path, set_name: str, rows: list[dict]) -> tuple[list[tuple[dict, dict]], dict, np.ndarray]:
    """The probe's ``rows`` of one set joined with its judged planner-mode rows: ``(judged,
    probe)`` pairs, each object's real mass (kg) and whether each record lifted."""
    from dexgrasp_env.objects import load_object

    judged = _judged(out / set_name)
    pairs = [(judged[(r["object"], r["pose"], r["row"])], r) for r in rows
             if (r["object"], r["pose"], r["row"]) in judged]
    mass = {n: load_object(n).mass for n in {j["object"] for j, _ in pairs}}
    return pairs, mass, np.array([j["lift"] for j, _ in pairs], bool)


def ladder_report(out: Path, found: dict[str, list[dict]], ratio: float) -> list[str]:
    from dexgrasp_env.certificate.config import DEFAULT_PAYLOADS

    lines = []
    for set_name, rows in found.items():
        pairs, mass, held = _pairs(out, set_name, rows)
        same = sum(abs(_floor(r["fine_kg"], DEFAULT_PAYLOADS) - (j["capacity_kg"] or 0.0)) < 1e-6 for j, r in pairs)
        lines += ["", f"## {set_name}: {len(pairs)} planner-mode records, {int(held.sum())} lifted; the fine "
                  f"capacity floored to the default ladder reproduces the stored one for {same}", ""] + HEADER
        ladders, gates = {**LADDERS, f"x{ratio} (the fine one)": fine_ladder(ratio)}, _gates()
        for name, levels in ladders.items():
            for margin in MARGINS:
                kg = [(j["capacity_kg"] or 0.0) if levels is None else _floor(r["fine_kg"], levels) for j, r in pairs]
                pred = np.array([_gated(j["failed"] if levels is None else r["fine_failed"], gates) and
                                 c >= margin * mass[j["object"]] - 1e-9 for (j, r), c in zip(pairs, kg)], bool)
                lines.append(_line(f"{name}, margin {margin}", pred, held))
    return lines


def _gap(cloud: np.ndarray, c: np.ndarray, n: np.ndarray, lateral: float, nearest: int | None = None,
         quantile: float | None = None) -> float:
    """One contact's gap (m) under a support rule: the certificate's own least gap over
    ``lateral`` alone, or the deepest of the ``nearest`` points nearest the normal line, or a
    ``quantile`` of the depths."""
    from scipy.spatial import cKDTree

    from dexgrasp_env.certificate.support import REACH, support_gaps

    if nearest is None and quantile is None:
        return float(support_gaps(cKDTree(cloud), cloud, c[None], n[None], lateral)[0])

    rel = cloud - c
    along = rel @ n
    side = np.linalg.norm(rel - along[:, None] * n, axis=1)
    keep = (side <= lateral) & (np.abs(along) <= REACH)
    if not keep.any():
        return np.inf
    depth = -along[keep]
    if nearest is not None:
        return float(np.max(depth[np.argsort(side[keep])[:nearest]]))
    return float(np.quantile(depth, quantile)) if quantile is not None else float(depth.min())


def support_report(out: Path, found: dict[str, list[dict]]) -> list[str]:
    from dexgrasp_env.certificate import CertificateConfig

    lines, others = [], _gates() - {"support"}  # the gates but the one each rule replaces
    for set_name, rows in found.items():
        pairs, mass, held = _pairs(out, set_name, rows)
        strong = [_gated(j["failed"], others) and
                  (j["capacity_kg"] or 0.0) >= 1.2 * mass[j["object"]] - 1e-9 for j, _ in pairs]
        lines += ["", f"## {set_name}: {len(pairs)} planner-mode records, {int(held.sum())} lifted "
                  "(the stored capacity at margin 1.2, gated by each support rule)", ""] + HEADER
        for name, kw in SUPPORT_RULES.items():
            gaps = [1e-3 * max(r["gaps_mm"]) if kw is None else  # the certificate's own
                    max(_gap(np.asarray(r["cloud"]), np.asarray(c), np.asarray(n), **kw)
                        for c, n in zip(r["points"], r["normals"])) for _, r in pairs]
            for limit in SUPPORT_GAPS:
                pred = np.array([s and g <= limit for s, g in zip(strong, gaps)], bool)
                lines.append(_line(f"{name}, gap <= {1e3 * limit:g} mm", pred, held))
        lines += ["", "| predicted to hold (default support), dropped | pads' support gaps (mm) | "
                  "pads' distance to the true surface (mm) |", "|---|---|---|"]
        for (j, r), s in zip(pairs, strong):
            if s and max(r["gaps_mm"]) <= 1e3 * CertificateConfig().support_gap and not j["lift"]:
                lines.append(f"| {j['object']} pose {j['pose']} row {j['row']} | "
                             f"{', '.join(f'{g:.1f}' for g in r['gaps_mm'])} | "
                             f"{', '.join(f'{d:.1f}' for d in r['true_mm'])} |")
    return lines


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("probe", choices=("ladder", "support"))
    p.add_argument("--out", default="runs/certificate", help="bench_certificate.py's --out folder")
    p.add_argument("--ratio", type=float, default=1.1, help="ladder: the fine ladder's step ratio")
    p.add_argument("--workers", type=int, default=2)
    args = p.parse_args()
    out = Path(args.out)
    if not out.is_dir():
        raise SystemExit(f"--out {out} is not a folder; run bench_certificate.py --out {out} first")
    if args.probe == "ladder":
        task = partial(_ladder_task, ratio=args.ratio)
        lines = ladder_report(out, _run(task, out, f"ladder-{args.ratio}", args.workers), args.ratio)
    else:
        lines = support_report(out, _run(_support_task, out, "support", args.workers))
    text = "\n".join(lines)
    print(text)
    (out / f"probe-{args.probe}.md").write_text(text + "\n")


if __name__ == "__main__":
    main()
