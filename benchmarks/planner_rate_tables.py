"""The printed tables and the results file of ``bench_planner_rate.py`` (its docstring says what
the two modes measure)."""

from __future__ import annotations

import json
import os

import numpy as np


def spread(values) -> str:
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], float)
    if len(v) == 0:
        return "-"
    p25, med, p75 = np.percentile(v, [25, 50, 75])
    return f"{med:.3g} (p25 {p25:.3g}, p75 {p75:.3g}; n={len(v)})"


def print_compare(records: list[dict], variants: list[str] | None = None) -> None:
    """Per variant: certified trials and time to the certified plan; against the first variant
    (the baseline), the per-trial time ratio on the trials both certified and what only one
    certified. With the default variants ("off", "on"), the screen's counts of "on"."""
    variants = variants or ["off", "on"]
    by = {v: {(r["object"], r.get("seed")): r for r in records if r["variant"] == v} for v in variants}
    base = variants[0]
    print("\nbilevel, time to the first certified plan (s; timings['total'])")
    for v in variants:
        rows = by[v].values()
        executed = any(r.get("lifted") is not None for r in rows)
        lifted = f"lifted {sum(bool(r.get('lifted')) for r in rows)}, " if executed else ""
        print(f"  variant {v:8s}: certified {sum(r['certified'] for r in rows)}/{len(rows)}, {lifted}"
              f"seconds {spread(r['seconds'] for r in rows if r['certified'])}, latents "
              f"{spread(r['latents_yielded'] for r in rows if r['certified'])}, latents to the first "
              f"certified plan {spread(r.get('first_latents') for r in rows if r['certified'])}, "
              f"wall s over all trials {sum(r['wall'] for r in rows):.1f}")
    for v in variants[1:]:
        both = [o for o in by[base] if o in by[v] and by[base][o]["certified"] and by[v][o]["certified"]]
        if both:
            ratio = [by[v][o]["seconds"] / by[base][o]["seconds"] for o in both]
            print(f"  {v} / {base} on the {len(both)} trials both certified: {spread(ratio)}")
        lost = [o for o in by[base] if by[base][o]["certified"] and not by[v].get(o, {}).get("certified")]
        gained = [o for o in by[v] if by[v][o]["certified"] and not by[base].get(o, {}).get("certified")]
        print(f"  certified only by {base} (not {v}): {lost}; only by {v}: {gained}")
    if "on" in by and variants == ["off", "on"]:
        on = list(by["on"].values())
        print(f"  variant on: placements screened {sum(r['screen_sampled'] for r in on)}, rejected "
              f"{sum(r['screen_rejected'] for r in on)}")


def print_rate(records: list[dict], per_batch: int) -> None:
    batches = {(r["object"], r["batch"]): r for r in records}
    base = sum(r["batch_cvae"] + r["batch_ik"] for r in batches.values())
    t_off = base + sum(r["solve_seconds"] for r in records)
    t_on = sum(r["batch_cvae"] + r["batch_screen"] for r in batches.values()) + sum(
        r["solve_seconds"] for r in records if r["passed"])
    c_off = sum(r["certified"] for r in records)
    c_on = sum(r["certified"] for r in records if r["passed"])
    lat_off = sum(r["certified"] > 0 for r in records)
    lat_on = sum(r["certified"] > 0 and r["passed"] for r in records)
    rej = [r for r in records if not r["passed"]]
    print(f"\n{len(records)} placements on {len({r['object'] for r in records})} objects, batches of {per_batch}")
    print(f"  unscreened: {c_off} certified grasps ({lat_off} latents) in {t_off:.1f} s = {c_off / t_off:.3f} /s")
    print(f"  screened:   {c_on} certified grasps ({lat_on} latents) in {t_on:.1f} s = {c_on / t_on:.3f} /s")
    print(f"  the screen rejected {len(rej)} placements, of which {sum(r['certified'] > 0 for r in rej)} "
          f"certified (objects {sorted({r['object'] for r in rej if r['certified']})})")
    firsts = [r for r in records if r["passed"] and r["rank"] == 0]
    print(f"  ranked-first placements that certified: {sum(r['certified'] > 0 for r in firsts)}/{len(firsts)}; "
          f"all kept: {lat_on}/{sum(r['passed'] for r in records)}")


def write_records(records: list[dict], path: str) -> None:
    tmp = f"{path}.tmp"
    with open(tmp, "w") as f:
        json.dump(records, f, indent=1, default=float)
    os.replace(tmp, path)
