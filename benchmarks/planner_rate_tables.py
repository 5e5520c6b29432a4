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


def print_compare(records: list[dict]) -> None:
    by = {v: {(r["object"], r.get("seed")): r for r in records if r["variant"] == v}
          for v in ("off", "on")}
    print("\nbilevel, time to the first certified plan (s; timings['total'])")
    for v in ("off", "on"):
        rows = by[v].values()
        print(f"  variant {v:3s}: certified {sum(r['certified'] for r in rows)}/{len(rows)}, "
              f"seconds {spread(r['seconds'] for r in rows if r['certified'])}")
    both = [o for o in by["off"] if o in by["on"] and by["off"][o]["certified"] and by["on"][o]["certified"]]
    if both:
        ratio = [by["on"][o]["seconds"] / by["off"][o]["seconds"] for o in both]
        print(f"  on / off on the {len(both)} trials both certified: {spread(ratio)}")
        for v in ("off", "on"):
            print(f"    variant {v}: {spread(by[v][o]['seconds'] for o in both)}")
    on = list(by["on"].values())
    print(f"  variant on: placements screened {sum(r['screen_sampled'] for r in on)}, rejected "
          f"{sum(r['screen_rejected'] for r in on)}; wall s over all trials: off "
          f"{sum(r['wall'] for r in by['off'].values()):.1f}, on {sum(r['wall'] for r in on):.1f}")
    lost = [o for o in by["off"] if by["off"][o]["certified"] and not by["on"].get(o, {}).get("certified")]
    gained = [o for o in by["on"] if by["on"][o]["certified"] and not by["off"].get(o, {}).get("certified")]
    print(f"  certified only by variant off: {lost}; only by on: {gained}")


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
