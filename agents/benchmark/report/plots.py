"""PNG plots: success per object (planners side by side, the paper's hardware rate marked) and
success per set (Table 1, ours against the paper's). The title is above each chart's axes, the
legend to their right: neither covers the other or the bars, whatever the number of objects."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dexgrasp_agents.benchmark.paper_data import PAPER_PER_OBJECT, PAPER_TOTALS
from dexgrasp_agents.benchmark.results import BenchmarkResult


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _rate(ok: int, n: int) -> float:
    return 100.0 * ok / n if n else np.nan


def _legend_right(ax) -> None:
    """The legend outside the axes, to their right, top-aligned with them."""
    ax.legend(fontsize=7, ncol=1, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False,
              borderaxespad=0.0)


def _save(fig, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, bbox_inches="tight")
    _plt().close(fig)


def success_per_object(result: BenchmarkResult, path: Path) -> None:
    """Grouped bars: success (%) per object and planner; black ticks: the paper's hardware rate."""
    _save(object_figure(result), path)


def object_figure(result: BenchmarkResult):
    """The matplotlib figure of :func:`success_per_object`."""
    plt = _plt()
    names, planners = result.objects(), result.planners()
    width = 0.8 / len(planners)
    fig, ax = plt.subplots(figsize=(max(5.0, 0.45 * len(names) * max(1, len(planners)) ** 0.5
                                        + 2), 4.0), dpi=120)
    for j, p in enumerate(planners):
        x = np.arange(len(names)) + (j - (len(planners) - 1) / 2) * width
        ax.bar(x, [_rate(*result.counts(p, o)) for o in names], width, label=f"{p} (sim)",
               color=f"C{j}")
        paper = [PAPER_PER_OBJECT.get(p, {}).get(o) for o in names]
        px = [xi for xi, v in zip(x, paper) if v]
        if px:
            ax.scatter(px, [_rate(*v) for v in paper if v], marker="_", s=160, color="k",
                       zorder=3, label="paper (hardware)" if j == 0 else None)
    ax.set_xticks(range(len(names)), names, rotation=60, ha="right", fontsize=7)
    ax.set_ylim(0, 105)
    ax.set_ylabel("success (%)")
    ax.set_title(f"Success per object ({result.protocol}, {result.physics})", fontsize=9,
                 loc="left")
    _legend_right(ax)
    return fig


def success_per_set(result: BenchmarkResult, path: Path) -> None:
    """Table 1 as bars: per set and overall, each planner's rate, hatched: the paper's."""
    _save(set_figure(result), path)


def set_figure(result: BenchmarkResult):
    """The matplotlib figure of :func:`success_per_set`."""
    plt = _plt()
    groups = [*result.categories(), "overall"]
    planners = result.planners()
    width = 0.8 / (2 * len(planners))
    fig, ax = plt.subplots(figsize=(1.6 * len(groups) + 2, 3.6), dpi=120)
    for j, p in enumerate(planners):
        sim = [_rate(*result.counts(p, category=None if g == "overall" else g)) for g in groups]
        paper = [_rate(*PAPER_TOTALS.get(p, {}).get(g, (0, 0))) for g in groups]
        x = np.arange(len(groups)) + (2 * j - len(planners) + 0.5) * width
        ax.bar(x, sim, width, color=f"C{j}", label=f"{p} (sim)")
        if np.isfinite(paper).any():
            ax.bar(x + width, paper, width, color=f"C{j}", alpha=0.4, hatch="//",
                   label=f"{p} (paper)")
    ax.set_xticks(range(len(groups)), groups)
    ax.set_ylim(0, 105)
    ax.set_ylabel("success (%)")
    ax.set_title("Table 1: success per set", fontsize=9, loc="left")
    _legend_right(ax)
    return fig


__all__ = ["object_figure", "set_figure", "success_per_object", "success_per_set"]
