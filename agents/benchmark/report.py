"""Write a benchmark's files: results.json, results.csv, success.png and grasp_<object>.png."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
from dexgrasp_agents.benchmark.jsonable import scalar_terms
from dexgrasp_agents.benchmark.results import BenchmarkResult
from dexgrasp_agents.benchmark.tables import format_report

CSV_FIXED = (
    "object",
    "category",
    "trial",
    "seed",
    "success",
    "error",
    "plan_time",
    "exec_time",
)


def write_json(result: BenchmarkResult, path: Path) -> None:
    """Every trial (object, seed, success, info terms, plan) plus per-object and overall counts."""
    per_object = {
        n: dict(zip(("successes", "trials"), result.counts(n)))
        for n in result.objects()
    }
    per_category = {
        c: dict(zip(("successes", "trials"), result.counts(category=c)))
        for c in result.categories()
    }
    ok, n = result.counts()
    doc = {
        "planner": result.planner,
        "protocol": result.protocol,
        "seed": result.seed,
        "summary": {
            "objects": per_object,
            "categories": per_category,
            "overall": {"successes": ok, "trials": n},
        },
        "trials": [_trial_dict(t) for t in result.trials],
    }
    path.write_text(json.dumps(doc, indent=1, allow_nan=False))


def _trial_dict(t) -> dict:
    return {
        "object": t.object,
        "category": t.category,
        "trial": t.trial,
        "seed": t.seed,
        "success": t.success,
        "error": t.error,
        "plan_time": _num(t.plan_time),
        "exec_time": _num(t.exec_time),
        "info": t.info,
        "plan": t.plan,
    }


def _num(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


def write_csv(result: BenchmarkResult, path: Path) -> None:
    """One row per trial: the fixed columns, then every scalar info term (``info.<key>``)."""
    rows = []
    for t in result.trials:
        row = dict(
            zip(
                CSV_FIXED,
                (
                    t.object,
                    t.category,
                    t.trial,
                    t.seed,
                    int(t.success),
                    t.error or "",
                    _num(t.plan_time),
                    _num(t.exec_time),
                ),
            )
        )
        row.update(scalar_terms(t.info, prefix="info."))
        rows.append(row)
    extra = sorted({k for r in rows for k in r} - set(CSV_FIXED))
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=[*CSV_FIXED, *extra])
        writer.writeheader()
        writer.writerows(rows)


def write_bar_chart(result: BenchmarkResult, path: Path) -> None:
    """PNG bar chart of the success rate (%) per object, coloured by category."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = result.objects()
    rates = [100.0 * ok / n for ok, n in (result.counts(o) for o in names)]
    cats = [next(t.category for t in result.trials if t.object == o) for o in names]
    palette = {c: f"C{i}" for i, c in enumerate(result.categories())}
    fig, ax = plt.subplots(figsize=(max(4.0, 0.55 * len(names) + 1.5), 3.6), dpi=120)
    ax.bar(range(len(names)), rates, color=[palette[c] for c in cats])
    for i, (ok, n) in enumerate(result.counts(o) for o in names):
        ax.text(i, 100.0 * ok / n + 1.5, f"{ok}/{n}", ha="center", fontsize=7)
    ax.set_xticks(range(len(names)), names, rotation=60, ha="right", fontsize=8)
    ax.set_ylim(0, 112)
    ax.set_ylabel("success (%)")
    ax.set_title(
        f"{result.planner} / {result.protocol}: {100 * result.success_rate():.1f}% overall"
    )
    from matplotlib.patches import Patch

    ax.legend(handles=[Patch(color=color, label=cat) for cat, color in palette.items()], fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def write_outputs(result: BenchmarkResult, images: dict[str, np.ndarray]) -> None:
    """Write every file into ``result.out_dir`` and record their paths in ``result.files``."""
    import imageio.v3 as iio

    out = Path(result.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = {
        "json": out / "results.json",
        "csv": out / "results.csv",
        "chart": out / "success.png",
        "table": out / "table.txt",
    }
    write_json(result, files["json"])
    write_csv(result, files["csv"])
    write_bar_chart(result, files["chart"])
    files["table"].write_text(format_report(result) + "\n")
    for name, image in images.items():
        files[f"image:{name}"] = out / f"grasp_{name}.png"
        iio.imwrite(files[f"image:{name}"], image)
    result.files = files


__all__ = ["write_bar_chart", "write_csv", "write_json", "write_outputs"]
