"""Table 5: time per planning stage and in total per grasp, median (25th, 75th percentile).

Stage times come from the plan's ``metadata["timings"]`` (``{"cvae": s, "ik": s, "refine": s,
"total": s}``, seconds, filled by the planner; other stage names are shown too) and stage
repeats from ``metadata["repeats"]`` (``{"cvae": n, "ik": n, "refine": n}``); the benchmark's own
wall-clock measurement of ``planner.plan`` is the last column for every planner. The paper's BO
stage is our ``refine``.
"""

from __future__ import annotations

from dexgrasp_agents.benchmark.paper_data import PAPER_TIMING
from dexgrasp_agents.benchmark.report.stats import fmt_spread, spread
from dexgrasp_agents.benchmark.report.table import Table
from dexgrasp_agents.benchmark.results import BenchmarkResult

STAGES = ("cvae", "ik", "refine")
"""The paper's stages, in its column order."""


def stage_names(result: BenchmarkResult) -> tuple[list[str], set[str]]:
    """The stages present in the run's timings (:data:`STAGES` first, then others, ``total``
    last) and the stages that have repeats."""
    timed = {k for t in result.trials for k in (t.metadata.get("timings") or {})}
    repeated = {k for t in result.trials for k in (t.metadata.get("repeats") or {})}
    seen = timed | repeated
    extra = sorted(seen - set(STAGES) - {"total"})
    order = [*[s for s in STAGES if s in seen], *extra, *(["total"] if "total" in seen else [])]
    return order, repeated - {"total"}


def _cells(stages: list[str], repeated: set[str], times, repeats) -> list[str]:
    """Per stage its time spread and, for stages with repeats, the repeats spread."""
    out = []
    for s in stages:
        out.append(fmt_spread(times(s)))
        if s in repeated:
            out.append(fmt_spread(repeats(s), 1))
    return out


def table5(result: BenchmarkResult) -> Table:
    """Per planner and set (and overall), each stage's time and repeats and the total."""
    stages, repeated = stage_names(result)
    header = ["Method", "Set"]
    for s in stages:
        header += [f"{s} time (s)"] + ([f"{s} repeats"] if s in repeated else [])
    first = any("first_certified_seconds" in t.metadata for t in result.trials)
    if first:
        header += ["first certified plan (s)", "first certified latents"]
    header.append("plan() wall time (s, measured)")
    rows = []
    for p in result.planners():
        for cat in [*result.categories(), "overall"]:
            trials = [t for t in result.select(p, category=None if cat == "overall" else cat)
                      if t.plan_time is not None]
            stage = lambda key, s: spread((t.metadata.get(key) or {}).get(s) for t in trials)  # noqa: E731
            firsts = [fmt_spread(spread(t.metadata.get("first_certified_seconds") for t in trials)),
                      fmt_spread(spread(t.metadata.get("first_certified_latents") for t in trials), 1)
                      ] if first else []
            rows.append([f"{p} (sim)", cat, *_cells(stages, repeated,
                                                    lambda s: stage("timings", s),
                                                    lambda s: stage("repeats", s)),
                         *firsts, fmt_spread(spread(t.plan_time for t in trials), 3)])
            if p == "bilevel" and cat in PAPER_TIMING:
                paper = PAPER_TIMING[cat]
                rows.append(["Ours (paper, hardware PC)", cat,
                             *_cells(stages, repeated, paper.get,
                                     lambda s: paper.get(f"{s}_repeats")),
                             *(["-", "-"] if first else []), "-"])
    note = ("Stage times and repeats from plan.metadata['timings'] / ['repeats'] (the planner's "
            "own clock; the paper's BO is 'refine'; 'first certified': when the first plan "
            "certified, after which, with the mass unknown, a stronger one is sought); the last "
            "column is the benchmark's clock "
            "around planner.plan, in the worker processes of this run "
            f"({result.settings.get('workers', 1)} worker(s) on a shared machine: compare ratios "
            "within a run). Failed plans count where they ran.")
    return Table("table5", "Table 5: timing per grasp", header, rows, note)


__all__ = ["STAGES", "stage_names", "table5"]
