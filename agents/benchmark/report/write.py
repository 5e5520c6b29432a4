"""Write a run's report into its folder: ``report.md``, ``tables/*.csv``, ``results.json``,
``trials.csv``, the plots, the diversity grids and ``index.html``."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from dexgrasp_agents.benchmark.jsonable import jsonable, scalar_terms
from dexgrasp_agents.benchmark.report.certified import certified_table
from dexgrasp_agents.benchmark.report.constraints import table2, table3, table4
from dexgrasp_agents.benchmark.report.diversity import write_grid
from dexgrasp_agents.benchmark.report.html import write_index
from dexgrasp_agents.benchmark.report.plots import success_per_object, success_per_set
from dexgrasp_agents.benchmark.report.success import (agreement_table, category_table,
                                                      per_object_rows, summary_table)
from dexgrasp_agents.benchmark.report.table import Table
from dexgrasp_agents.benchmark.report.timing import table5
from dexgrasp_agents.benchmark.results import BenchmarkResult
from dexgrasp_agents.benchmark.store import safe

TRIAL_COLUMNS = ("planner", "object", "category", "mode", "trial", "env_seed", "success",
                 "error", "plan_time", "exec_time", "diverged", "crashed", "image", "export",
                 "traceback")


def report_tables(result: BenchmarkResult) -> list[Table]:
    """Every table of the report, in page order."""
    return [summary_table(result), *[category_table(result, c) for c in result.categories()],
            certified_table(result), agreement_table(result), table2(result), table3(result),
            table4(result), table5(result)]


def write_trials_csv(result: BenchmarkResult, path: Path) -> None:
    """One row per trial: the fixed columns, then the certificate's and the info's scalar terms."""
    rows = []
    for t in result.trials:
        row = {c: getattr(t, c) for c in TRIAL_COLUMNS}
        row.update(scalar_terms(t.certificate, prefix="certificate."))
        row.update(scalar_terms(t.info, prefix="info."))
        rows.append(row)
    extra = sorted({k for r in rows for k in r} - set(TRIAL_COLUMNS))
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=[*TRIAL_COLUMNS, *extra])
        writer.writeheader()
        writer.writerows(rows)


def write_report(result: BenchmarkResult) -> dict[str, Path]:
    """Write every report file into ``result.out_dir``; returns (and stores in
    ``result.files``) name -> path."""
    out = Path(result.out_dir)
    (out / "tables").mkdir(parents=True, exist_ok=True)
    tables = report_tables(result)
    files: dict[str, Path] = {}
    for t in [*tables, per_object_rows(result)]:
        files[f"table:{t.key}"] = out / "tables" / f"{t.key}.csv"
        t.write_csv(files[f"table:{t.key}"])
    diversity = [write_grid(result, p, o, out / f"diversity_{safe(p)}_{safe(o)}.png")
                 for o in (result.settings.get("render_all") or [])
                 if o in result.objects() for p in result.planners()]
    md = ["# dexgrasp-bench report", _settings_line(result), *crash_lines(result),
          *[t.markdown() for t in tables],
          "### Diversity (Fig. 4)", *[_diversity_line(d) for d in diversity]]
    files["markdown"] = out / "report.md"
    files["markdown"].write_text("\n\n".join(md) + "\n")
    files["json"] = out / "results.json"
    files["json"].write_text(json.dumps(jsonable({
        "settings": result.settings, "tables": [t.to_dict() for t in tables],
        "diversity": diversity, "trials": [t.to_dict() for t in result.trials]}),
        allow_nan=False))
    files["trials_csv"] = out / "trials.csv"
    write_trials_csv(result, files["trials_csv"])
    files["plot:objects"] = out / "success_per_object.png"
    success_per_object(result, files["plot:objects"])
    files["plot:sets"] = out / "success_per_set.png"
    success_per_set(result, files["plot:sets"])
    files["html"] = out / "index.html"
    write_index(result, tables, diversity, files["html"])
    result.files = files
    return files


_MASS = {"assumed": "assumed by each planner (none stated)",
         "known": "known (the simulator's, stated in each observation)"}


def _settings_line(result: BenchmarkResult) -> str:
    s = result.settings
    return (f"Planners {', '.join(result.planners())}; protocol {result.protocol}, physics "
            f"{result.physics}, seed {result.seed}, point cloud {s.get('point_cloud')}, object mass "
            f"{_MASS.get(s.get('object_mass', 'assumed'), s.get('object_mass'))}, trials "
            f"{s.get('trials')}, rejected trials {s.get('rejected') or 0}; {len(result.trials)} "
            f"trials, {s.get('resumed', 0)} resumed from files.")


def crash_lines(result: BenchmarkResult) -> list[str]:
    """A warning paragraph when trials crashed (empty list otherwise): how many, and the first
    one's traceback, so a bug in a planner cannot pass for an infeasible grasp."""
    crashed = result.crashed()
    if not crashed:
        return []
    first = crashed[0]
    return [f"**Warning: {len(crashed)} trial(s) crashed** (an exception that is not a "
            f"DexGraspError: a bug, counted as failed and listed as 'crashed' in every table). "
            f"First: {first.planner}/{first.object}#{first.trial} ({first.mode}): {first.error}",
            "```text\n" + (first.traceback or first.error or "").rstrip() + "\n```"]


def _diversity_line(d: dict) -> str:
    img = f" ![grid]({d['image']})" if d.get("image") else ""
    plural = "" if d["distinct"] == 1 else "s"
    return (f"{d['planner']} on {d['object']}: **{d['distinct']} distinct grasp{plural}** (contacts "
            f"clustered at {d['radius_m'] * 100:.0f} cm) among {d['successes']} successes.{img}")


__all__ = ["TRIAL_COLUMNS", "crash_lines", "report_tables", "write_report", "write_trials_csv"]
