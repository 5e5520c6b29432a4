"""The tables of ``bench_certificate.py`` (its docstring says what they hold): precision and recall
of the certificate against the simulator's verdicts, per set, mode, object and check, and over each
threshold; the judged rows come from ``bench_certificate.py``'s shard tasks."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

PROTOCOLS = ("lift", "six_direction")
CAPACITY = {"lift": "capacity_kg", "six_direction": "push_capacity_kg"}
MARGINS = (0.8, 1.0, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0)
CLOSURE = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 4.0)
SUPPORT = (0.0, 0.001, 0.002, 0.003, 0.005, 0.01, 1.0)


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

    return dataset_certificate().pyramid_mu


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
