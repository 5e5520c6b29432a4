"""Success tables: Table 1 (per set and overall) and the supplement's per-object tables, with the
paper's hardware numbers beside ours for every object and method (:mod:`..paper_data`)."""

from __future__ import annotations

from dexgrasp_agents.benchmark.paper_data import PAPER_METHODS, PAPER_PER_OBJECT, PAPER_TOTALS
from dexgrasp_agents.benchmark.report.stats import frac, pct
from dexgrasp_agents.benchmark.report.table import Table
from dexgrasp_agents.benchmark.results import BenchmarkResult

SOURCE = ("Paper: hardware trials (6 per object for the CVAE methods, 3 for the hardcoded "
          "baseline; the ablations on the seen objects only), totals over this run's objects "
          "(the paper's printed totals when the run holds the whole set); '-': not in the paper.")


def _paper(planner: str, key: str, per_object: bool,
           objects: list[str] | None = None) -> tuple[int, int] | None:
    """The paper's counts for an object, or summed over ``objects`` (a set or ``overall``: the
    run's objects the paper tried; the printed total when the run holds all of them)."""
    if per_object:
        return PAPER_PER_OBJECT.get(planner, {}).get(key)
    cells = [PAPER_PER_OBJECT.get(planner, {}).get(o) for o in objects or ()]
    cells = [c for c in cells if c]
    if not cells:
        return None
    total = (sum(c[0] for c in cells), sum(c[1] for c in cells))
    printed = PAPER_TOTALS.get(planner, {}).get(key)
    return printed if printed and printed[1] == total[1] else total


def _paper_cell(value: tuple[int, int] | None) -> str:
    return "-" if value is None else f"{frac(*value)} ({pct(*value)})"


def _sim_cell(ok: int, n: int) -> str:
    return f"{frac(ok, n)} ({pct(ok, n)})" if n else "-"


def category_table(result: BenchmarkResult, category: str) -> Table:
    """Rows: the category's objects and its total; per planner ours and the paper's."""
    planners = result.planners()
    header = ["Object"] + [h for p in planners for h in (f"{p} (sim)", f"{p} (paper)")]
    rows = []
    for name in result.objects(category):
        rows.append([name] + [c for p in planners for c in (
            _sim_cell(*result.counts(p, name)), _paper_cell(_paper(p, name, True)))])
    rows.append([f"**{category} total**"] + [c for p in planners for c in (
        _sim_cell(*result.counts(p, category=category)),
        _paper_cell(_paper(p, category, False, result.objects(category))))])
    title = f"{category.capitalize()} objects grasp statistics ({result.protocol}, {result.physics})"
    return Table(f"objects_{category}", title, header, rows, SOURCE)


def summary_table(result: BenchmarkResult) -> Table:
    """Table 1: per planner, successes / trials and percent per set and overall, paper beside."""
    cats = result.categories()
    header = ["Planner"] + [f"{c.capitalize()} ({len(result.objects(c))}) {w}"
                            for c in cats for w in ("sim", "paper")]
    header += [f"Overall ({len(result.objects())}) {w}" for w in ("sim", "paper")]
    header.append("No plan (sim)")
    rows = []
    for p in result.planners():
        row: list[object] = [p if p not in PAPER_METHODS else f"{p} ({PAPER_METHODS[p]})"]
        for c in cats:
            row += [_sim_cell(*result.counts(p, category=c)),
                    _paper_cell(_paper(p, c, False, result.objects(c)))]
        row += [_sim_cell(*result.counts(p)),
                _paper_cell(_paper(p, "overall", False, result.objects()))]
        trials = result.select(p)
        row.append(frac(sum(bool(t.error and t.error.startswith("plan:")) for t in trials),
                        len(trials)))
        rows.append(row)
    note = SOURCE + " 'No plan': trials whose planner raised (e.g. InfeasibleError); they count as failures."
    bad = result.diverged()
    if bad:
        note += (f" {len(bad)} diverged trial(s) left out of every count: "
                 + ", ".join(f"{t.planner}/{t.object}#{t.trial}" for t in bad))
    return Table("table1", "Table 1: object grasping statistics", header, rows, note)


def per_object_rows(result: BenchmarkResult) -> Table:
    """Long form for CSV: one row per planner and object with ours and the paper's counts."""
    header = ["planner", "object", "category", "successes", "trials", "paper_successes",
              "paper_trials"]
    rows = []
    for p in result.planners():
        for name in result.objects():
            ok, n = result.counts(p, name)
            if not n:
                continue
            cat = result.select(p, name)[0].category
            paper = _paper(p, name, True) or (None, None)
            rows.append([p, name, cat, ok, n, *paper])
    return Table("per_object", "Successes per planner and object", header, rows)


def agreement_table(result: BenchmarkResult) -> Table:
    """Objects where our per-object success rate and the paper's differ by more than one trial
    in three (|difference| > 1/3), with each case's most frequent failure cause."""
    from dexgrasp_agents.benchmark.report.causes import main_cause

    header = ["Planner", "Object", "Sim", "Paper", "Most frequent failure (sim)"]
    rows = []
    for p in result.planners():
        for name in result.objects():
            paper = _paper(p, name, True)
            ok, n = result.counts(p, name)
            if paper is None or not n or abs(ok / n - paper[0] / paper[1]) <= 1 / 3 + 1e-9:
                continue
            rows.append([p, name, frac(ok, n), frac(*paper), main_cause(result.select(p, name))])
    agree = sum(1 for p in result.planners() for o in result.objects()
                if _paper(p, o, True) and result.counts(p, o)[1]) - len(rows)
    note = (f"{agree} (planner, object) pairs agree with the paper within one trial in three; "
            f"{len(rows)} differ (listed). Causes are read from each failed trial's info terms "
            "(docs/benchmark.md, 'Failure causes').")
    return Table("agreement", "Simulation versus hardware, per object", header, rows, note)


def format_report(result: BenchmarkResult) -> str:
    """Every per-category table and Table 1, as ``dexgrasp-bench`` prints them."""
    parts = [category_table(result, c).markdown() for c in result.categories()]
    return "\n\n".join([*parts, summary_table(result).markdown()])


__all__ = ["agreement_table", "category_table", "format_report", "per_object_rows",
           "summary_table"]
