"""The report's bar charts: the legend covers neither the title nor the bars (before: the
per-object legend sat above the axes, right-aligned, over the title of a narrow chart)."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.text import Text

from dexgrasp_agents.benchmark.objects import resolve_object_specs
from dexgrasp_agents.benchmark.report.plots import object_figure, set_figure
from dexgrasp_agents.benchmark.results import BenchmarkResult, TrialResult


def _result(objects: str, planners: list[str]) -> BenchmarkResult:
    rng = np.random.default_rng(0)
    return BenchmarkResult([TrialResult(p, s.name, s.category, t, t, bool(rng.random() < 0.6))
                            for p in planners for s in resolve_object_specs(objects)
                            for t in range(2)])


@pytest.mark.parametrize("objects, planners", [
    ("seen", ["hardcoded", "bilevel"]),
    ("seen", ["hardcoded", "cvae_only", "cvae_kinematics", "bilevel"]),
    ("seen,familiar,novel", ["hardcoded", "bilevel"]),
])
@pytest.mark.parametrize("figure", [object_figure, set_figure])
def test_the_legend_covers_neither_the_title_nor_the_bars(figure, objects, planners):
    import matplotlib.pyplot as plt

    fig = figure(_result(objects, planners))
    fig.tight_layout()
    fig.canvas.draw()
    ax = fig.axes[0]
    renderer = fig.canvas.get_renderer()
    title = [t for t in ax.get_children() if isinstance(t, Text) and t.get_text() == ax.get_title("left")]
    assert len(title) == 1 and title[0].get_text()
    legend = ax.get_legend().get_window_extent(renderer)
    assert not legend.overlaps(title[0].get_window_extent(renderer))
    assert not legend.overlaps(ax.get_window_extent(renderer))
    plt.close(fig)
