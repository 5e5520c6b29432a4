"""Success tables: Table 1 (per set and overall) and the supplement's per-object tables, with the
paper's hardware numbers beside ours for every object and method (:mod:`..paper_data`)."""

from __future__ import annotations

from dexgrasp_agents.benchmark.paper_data import PAPER_METHODS, PAPER_PER_OBJECT, PAPER_TOTALS
from dexgrasp_agents.benchmark.report.stats import frac, pct
from dexgrasp_agents.benchmark.report.table import Table
from dexgrasp_agents.benchmark.results import BenchmarkResult, Tally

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


def _sim_cell(tally: Tally) -> str:
    """``"ok/n (pct)"``, then the failed trials that crashed or diverged, when there are any."""
    if not tally.trials:
        return "-"
    extra = [f"{k} {name}" for k, name in ((tally.crashed, "crashed"),
                                           (tally.diverged, "diverged")) if k]
    cell = f"{frac(tally.successes, tally.trials)} ({pct(tally.successes, tally.trials)})"
    return cell + (f", {', '.join(extra)}" if extra else "")


def category_table(result: BenchmarkResult, category: str) -> Table:
    """Rows: the category's objects and its total; per planner ours and the paper's."""
    planners = result.planners()
    header = ["Object"] + [h for p in planners for h in (f"{p} (sim)", f"{p} (paper)")]
    rows = []
    for name in result.objects(category):
        rows.append([name] + [c for p in planners for c in (
            _sim_cell(result.tally(p, name)), _paper_cell(_paper(p, name, True)))])
    rows.append([f"**{category} total**"] + [c for p in planners for c in (
        _sim_cell(result.tally(p, category=category)),
        _paper_cell(_paper(p, category, False, result.objects(category))))])
    title = f"{category.capitalize()} objects grasp statistics ({result.protocol}, {result.physics})"
    return Table(f"objects_{category}", title, header, rows, SOURCE)


def summary_table(result: BenchmarkResult) -> Table:
    """Table 1: per planner, successes / trials and percent per set and overall, paper beside."""
    cats = result.categories()
    header = ["Planner"] + [f"{c.capitalize()} ({len(result.objects(c))}) {w}"
                            for c in cats for w in ("sim", "paper")]
    header += [f"Overall ({len(result.objects())}) {w}" for w in ("sim", "paper")]
    header += ["No plan (sim)", "Crashed (sim)", "Diverged (sim)"]
    rows = []
    for p in result.planners():
        row: list[object] = [p if p not in PAPER_METHODS else f"{p} ({PAPER_METHODS[p]})"]
        for c in cats:
            row += [_sim_cell(result.tally(p, category=c)),
                    _paper_cell(_paper(p, c, False, result.objects(c)))]
        row += [_sim_cell(result.tally(p)),
                _paper_cell(_paper(p, "overall", False, result.objects()))]
        trials = result.select(p)
        row += [frac(sum(t.no_plan for t in trials), len(trials)),
                frac(sum(t.crashed for t in trials), len(trials)),
                frac(sum(t.diverged for t in trials), len(trials))]
        rows.append(row)
    note = SOURCE + (" 'No plan': trials whose planner found none (it raised a DexGraspError, e.g. "
                     "InfeasibleError). 'Crashed': trials whose planner or execution raised any "
                     "other exception (a bug; its traceback is in trials.csv and results.json). "
                     "'Diverged': trials whose simulation blew up. All three count as failures, "
                     "and every rate names its crashed and diverged trials beside it.")
    for kind, bad in (("crashed", result.crashed()), ("diverged", result.diverged())):
        if bad:
            note += (f" {len(bad)} {kind} trial(s): "
                     + ", ".join(f"{t.planner}/{t.object}#{t.trial}" for t in bad) + ".")
    return Table("table1", "Table 1: object grasping statistics", header, rows, note)


def per_object_rows(result: BenchmarkResult) -> Table:
    """Long form for CSV: one row per planner and object with ours and the paper's counts."""
    header = ["planner", "object", "category", "successes", "trials", "crashed", "diverged",
              "paper_successes", "paper_trials"]
    rows = []
    for p in result.planners():
        for name in result.objects():
            tally = result.tally(p, name)
            if not tally.trials:
                continue
            cat = result.select(p, name)[0].category
            paper = _paper(p, name, True) or (None, None)
            rows.append([p, name, cat, tally.successes, tally.trials, tally.crashed,
                         tally.diverged, *paper])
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
            rows.append([p, name, _sim_cell(result.tally(p, name)), frac(*paper),
                         main_cause(result.select(p, name))])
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
