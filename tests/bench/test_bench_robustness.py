"""The benchmark survives failing planners, registers planners, and counts honestly."""

from __future__ import annotations

import pytest
from dexgrasp_agents import PLANNERS, make_planner, register_planner, run_benchmark
from dexgrasp_agents.benchmark.report.success import format_report, summary_table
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
                           point_cloud="surface", n_points=256)
    first, second = result.trials
    assert planner.calls == 2 and len(result.trials) == 2
    assert not first.success and first.error.startswith("plan: RuntimeError (unexpected): solver blew up")
    assert second.error is None and second.info  # the run went on and executed the next plan
    with pytest.raises(InvalidArgumentError, match="runs in-process only"):
        run_benchmark(_Exploding(), "gelatin_box", workers=2, progress=False)


def test_register_planner_by_name_and_its_errors():
    registry = PlannerRegistry()
    registry.register("mine", HardcodedPlanner)
    assert list(registry) == ["mine"] and isinstance(registry["mine"](), HardcodedPlanner)
    with pytest.raises(InvalidArgumentError, match="planner 'mine' is already registered"):
        registry.register("mine", HardcodedPlanner)
    register_planner("test_exploding", _Exploding, replace=True)
    assert "test_exploding" in PLANNERS
    assert isinstance(make_planner("test_exploding"), _Exploding)
    result = run_benchmark("test_exploding", "gelatin_box", trials=2, render=False,
                           progress=False, point_cloud="surface", n_points=256)
    assert result.planners() == ["test_exploding"] and result.counts()[1] == 2


def _trial(planner, obj, cat, i, ok, **kw):
    return TrialResult(planner, obj, cat, i, i, ok, **kw)


def test_tables_count_per_planner_object_category_and_overall():
    trials = [_trial("hardcoded", "sugar_box", "seen", t, t < 2) for t in range(3)]
    trials += [_trial("hardcoded", "chips_can", "familiar", t, t == 0) for t in range(3)]
    trials += [_trial("mine", "sugar_box", "seen", t, True) for t in range(2)]
    trials += [_trial("mine", "sugar_box", "seen", 2, False, error="plan: InfeasibleError: none")]
    trials += [_trial("mine", "sugar_box", "seen", 0, False, mode="rejected")]
    result = BenchmarkResult(trials)
    assert result.counts("hardcoded") == (3, 6) and result.counts("mine") == (2, 3)
    assert result.counts("mine", mode="rejected") == (0, 1)
    text = format_report(result)
    assert "| sugar_box      | 2/3 (66.7%)     | 3/3 (100.0%)      | 2/3 (66.7%) | -" in text
    assert "Familiar objects grasp statistics" in text
    rows = {r[0]: r for r in summary_table(result).rows}
    # paper totals over the run's objects: sugar box 3/3 (seen), chips can 2/3 (familiar)
    assert rows["hardcoded (Hardcoded)"][1:] == ["2/3 (66.7%)", "3/3 (100.0%)", "1/3 (33.3%)",
                                                 "2/3 (66.7%)", "3/6 (50.0%)", "5/6 (83.3%)",
                                                 "0/6"]
    assert rows["mine"][1:3] == ["2/3 (66.7%)", "-"] and rows["mine"][-1] == "1/3"


def test_diverged_trials_are_no_measurement():
    trials = [_trial("p", "sugar_box", "seen", 0, True), _trial("p", "sugar_box", "seen", 1, False),
              _trial("p", "sugar_box", "seen", 2, False, diverged=True)]
    result = BenchmarkResult(trials)
    assert result.counts() == (1, 2) and result.counts("p", "sugar_box") == (1, 2)
    assert "1 diverged trial(s) left out of every count: p/sugar_box#2" in summary_table(result).note


def test_ray_backend_without_ray_says_how_to_get_it():
    try:
        import ray  # noqa: F401
    except ImportError:
        with pytest.raises(InvalidArgumentError, match=r"backend 'ray' needs the optional extra"):
            run_benchmark("hardcoded", "sugar_box", 1, backend="ray", progress=False)
    else:
        pytest.skip("ray is installed: the missing-extra error cannot occur")
