"""Tables 2 and 4 (constraint statistics of the executed plans' certificates) and Table 3
(certificate versus outcome, including rejected plans executed anyway).

Terms come from ``GraspPlan.certificate`` (:class:`dexgrasp_env.Certificate`): ``signed_distances``
(3,) m of the pad sites (printed in cm, as the paper), ``force_ratio`` and ``torque_ratio`` (%).
Plans without certificate terms (NaN, e.g. the hardcoded baseline's) are counted but give no
statistic. The violation of a distance is how far it lies outside the paper's band
:data:`~..paper_data.DISTANCE_BAND_CM`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from dexgrasp_agents.benchmark.paper_data import (DISTANCE_BAND_CM, PAPER_METHODS, PAPER_TABLE2,
                                                  PAPER_TABLE3, PAPER_TABLE4_DISTANCE,
                                                  PAPER_TABLE4_RATIOS)
from dexgrasp_agents.benchmark.report.stats import finite, fmt_num, fmt_spread, frac, spread
from dexgrasp_agents.benchmark.report.table import Table
from dexgrasp_agents.benchmark.results import BenchmarkResult, TrialResult


def distances_cm(trials: Sequence[TrialResult]) -> np.ndarray:
    """Every finite pad signed distance (cm) of the trials' certificates, flattened."""
    return 100.0 * finite(d for t in trials for d in (t.certificate.get("signed_distances") or ()))


def distance_stats(trials: Sequence[TrialResult]) -> tuple[float, float, float, float] | None:
    """(median, min, max, max violation) of the pad signed distances (cm), or None."""
    d = distances_cm(trials)
    if not d.size:
        return None
    lo, hi = DISTANCE_BAND_CM
    violation = float(np.max(np.maximum(0.0, np.maximum(lo - d, d - hi))))
    return float(np.median(d)), float(d.min()), float(d.max()), violation


def ratio_spread(trials: Sequence[TrialResult], term: str):
    """(median, p25, p75) of a certificate ratio (``force_ratio`` / ``torque_ratio``, %)."""
    return spread(t.certificate.get(term) for t in trials)


def _certified(trials: Sequence[TrialResult]) -> str:
    return frac(sum(bool(t.certificate.get("certified")) for t in trials), len(trials))


def _dist_cells(stats) -> list[str]:
    return ["-"] * 4 if stats is None else [fmt_num(x) for x in stats]


def table2(result: BenchmarkResult) -> Table:
    """Per planner: plans, certified share, distance statistics (cm) and ratio spreads (%)."""
    header = ["Method", "Plans", "Certified", "Median D", "Min D", "Max D", "Max violation",
              "Force ratio", "Torque ratio"]
    rows = []
    for p in result.planners():
        trials = [t for t in result.select(p) if t.plan is not None]
        rows.append([f"{p} (sim, {result.protocol})", len(trials), _certified(trials),
                     *_dist_cells(distance_stats(trials)),
                     fmt_spread(ratio_spread(trials, "force_ratio")),
                     fmt_spread(ratio_spread(trials, "torque_ratio"))])
        paper = PAPER_TABLE2.get(p)
        if paper:
            rows.append([f"{PAPER_METHODS[p]} (paper, {paper['scope']})", "-", "-",
                         *_dist_cells(paper["distance"]), fmt_spread(paper["force_ratio"]),
                         fmt_spread(paper["torque_ratio"])])
    note = (f"D: pad signed distances (cm; band [{DISTANCE_BAND_CM[0]}, {DISTANCE_BAND_CM[1]}]); "
            "ratios: median (25th, 75th percentile), %. Over every executed plan of the run "
            "(mode 'plan') with certificate terms; 'Certified': plans whose certificate holds.")
    return Table("table2", "Table 2: physical constraints of the executed plans", header, rows, note)


def table4(result: BenchmarkResult) -> Table:
    """Per planner and set (and overall): distance statistics and ratio spreads, paper beside."""
    header = ["Method", "Set", "Plans", "Median D", "Min D", "Max D", "Max violation",
              "Force ratio", "Torque ratio"]
    rows = []
    for p in result.planners():
        for cat in [*result.categories(), "overall"]:
            trials = [t for t in result.select(p, category=None if cat == "overall" else cat)
                      if t.plan is not None]
            rows.append([f"{p} (sim)", cat, len(trials), *_dist_cells(distance_stats(trials)),
                         fmt_spread(ratio_spread(trials, "force_ratio")),
                         fmt_spread(ratio_spread(trials, "torque_ratio"))])
            if p == "bilevel" and cat in PAPER_TABLE4_DISTANCE:
                fr, tr = PAPER_TABLE4_RATIOS[cat]
                rows.append(["Ours (paper)", cat, "-", *_dist_cells(PAPER_TABLE4_DISTANCE[cat]),
                             fmt_spread(fr), fmt_spread(tr)])
    return Table("table4", "Table 4: constraints per object set (supplement)", header, rows,
                 "Units as in Table 2; the paper reports these for its full method only.")


def _rejected_by(trial) -> str:
    """Which stage rejected an executed rejected plan: its ``metadata["refined"]`` False is the
    refinement (where it stopped: the paper's "reported infeasible by BO"), True the
    certificate; planners that record neither give ""."""
    refined = ((trial.plan or {}).get("metadata") or {}).get("refined")
    return "" if refined is None else ("the certificate" if refined else "the refinement")


def _table3_groups(result: BenchmarkResult, planner: str) -> list[tuple[str, list]]:
    """(row label, trials with a plan): the planner's plans, then its rejected plans executed,
    one row per stage that rejected them."""
    groups = []
    plans = [t for t in result.select(planner, mode="plan") if t.plan is not None]
    if plans:
        groups.append((f"{planner} (sim)", plans))
    rejected = [t for t in result.select(planner, mode="rejected") if t.plan is not None]
    for stage in sorted({_rejected_by(t) for t in rejected}, key=lambda s: (s != "the refinement", s)):
        by = f" by {stage}" if stage else ""
        groups.append((f"{planner} rejected{by}, executed (sim)",
                       [t for t in rejected if _rejected_by(t) == stage]))
    return groups


def table3(result: BenchmarkResult) -> Table:
    """Certificate versus outcome: per planner and mode, certified and uncertified plans'
    success counts and the ratio spreads of the successful and of the failed plans."""
    header = ["Failed", "Certified: success", "Not certified: success",
              "Successful: force ratio", "Successful: torque ratio", "Failed: force ratio",
              "Failed: torque ratio"]
    rows = []
    for p in result.planners():
        for label, trials in _table3_groups(result, p):
            cert = [t for t in trials if t.certificate.get("certified")]
            unc = [t for t in trials if not t.certificate.get("certified")]
            ok = [t for t in trials if t.success]
            bad = [t for t in trials if not t.success]
            rows.append([label, f"{len(bad)} of {len(trials)}",
                         frac(sum(t.success for t in cert), len(cert)),
                         frac(sum(t.success for t in unc), len(unc)),
                         *[fmt_spread(ratio_spread(s, r)) for s in (ok, bad)
                           for r in ("force_ratio", "torque_ratio")]])
    for entry in PAPER_TABLE3.values():
        succ = entry["successful"] or (None, None)
        rows.append([f"{entry['label']} (paper)", f"{entry['failed']} of {entry['trials']}", "-",
                     "-", fmt_spread(succ[0]), fmt_spread(succ[1]),
                     fmt_spread(entry["failed_ratios"][0]), fmt_spread(entry["failed_ratios"][1])])
    note = ("Rejected plans come from planners built with execute_rejected=True "
            "(--rejected-trials; docs/benchmark.md). Paper: ramen and mustard bottle on hardware.")
    skipped = result.settings.get("rejected_skipped") or []
    if skipped:
        note += " Planners without execute_rejected (no rejected trials): " + ", ".join(skipped) + "."
    return Table("table3", "Table 3: certificate versus outcome", ["Method", *header], rows, note)


__all__ = ["distance_stats", "distances_cm", "ratio_spread", "table2", "table3", "table4"]
