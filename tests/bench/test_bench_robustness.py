"""The benchmark survives failing planners, names planners it can register, and draws honest charts."""

from __future__ import annotations

import numpy as np
import pytest
from dexgrasp_agents import PLANNERS, make_planner, register_planner, run_benchmark
from dexgrasp_agents.benchmark.report import write_bar_chart
from dexgrasp_agents.benchmark.results import BenchmarkResult, TrialResult
from dexgrasp_agents.planners import HardcodedPlanner, PlannerRegistry

from dexgrasp_env.errors import InvalidArgumentError


class _Exploding:
    """Raises an unexpected error on every second call, plans with the hardcoded tripod otherwise."""

    name = "exploding"

    def __init__(self) -> None:
        self.calls, self.inner = 0, HardcodedPlanner()

    def plan(self, observation, rng):
        self.calls += 1
        if self.calls % 2:
            raise RuntimeError("solver blew up")
        return self.inner.plan(observation, rng)


def test_a_planner_crash_fails_that_trial_only():
    planner = _Exploding()
    result = run_benchmark(planner, "gelatin_box", trials=2, render=False, progress=False,
                           env_kwargs={"point_cloud_mode": "surface", "n_points": 256})
    first, second = result.trials
    assert planner.calls == 2 and len(result.trials) == 2
    assert not first.success and first.error.startswith("plan: RuntimeError (unexpected): solver blew up")
    assert second.error is None and second.info  # the run went on and executed the next plan


def test_register_planner_by_name_and_its_errors():
    registry = PlannerRegistry()
    registry.register("mine", HardcodedPlanner)
    assert list(registry) == ["mine"] and isinstance(registry["mine"](), HardcodedPlanner)
    with pytest.raises(InvalidArgumentError, match="planner 'mine' is already registered"):
        registry.register("mine", HardcodedPlanner)
    registry.register("mine", _Exploding, replace=True)
    assert isinstance(registry["mine"](), _Exploding)
    with pytest.raises(InvalidArgumentError, match="without ':'"):
        registry.register("a:b", HardcodedPlanner)
    with pytest.raises(InvalidArgumentError, match="must be callable"):
        registry.register("x", 3)
    register_planner("test_exploding", _Exploding, replace=True)
    assert "test_exploding" in PLANNERS
    assert isinstance(make_planner("test_exploding"), _Exploding)


def test_chart_legend_has_one_colour_per_category(tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    seen = {}

    def capture(fig, path, *args, **kwargs):
        legend = fig.axes[0].get_legend()
        seen["legend"] = {t.get_text(): tuple(np.round(h.get_facecolor(), 3))
                          for t, h in zip(legend.get_texts(), legend.legend_handles)}
        seen["bars"] = [tuple(np.round(p.get_facecolor(), 3)) for p in fig.axes[0].patches]

    monkeypatch.setattr(Figure, "savefig", capture)
    trials = [TrialResult("sugar_box", "seen", 0, 0, True), TrialResult("soda_can", "familiar", 0, 0, False),
              TrialResult("pear", "novel", 0, 0, True)]
    write_bar_chart(BenchmarkResult("p", "lift", 0, trials), tmp_path / "c.png")
    legend = seen["legend"]
    assert set(legend) == {"seen", "familiar", "novel"} and len(set(legend.values())) == 3
    assert seen["bars"][:3] == [legend["seen"], legend["familiar"], legend["novel"]]


def test_diverged_trials_are_no_measurement():
    from dexgrasp_agents.benchmark.tables import format_report

    trials = [TrialResult("sugar_box", "seen", 0, 0, True), TrialResult("sugar_box", "seen", 1, 1, False),
              TrialResult("sugar_box", "seen", 2, 2, False, diverged=True)]
    result = BenchmarkResult("p", "lift", 0, trials)
    assert result.counts() == (1, 2) and result.counts("sugar_box") == (1, 2)
    assert "1 diverged trial(s) left out of every count: sugar_box#2" in format_report(result)
