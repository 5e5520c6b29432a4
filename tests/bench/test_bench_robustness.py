"""The benchmark survives failing planners, registers planners, and counts honestly."""

from __future__ import annotations

import sys
from dataclasses import replace

import pytest
from dexgrasp_agents import PLANNERS, make_planner, register_planner, run_benchmark
from dexgrasp_agents.benchmark.report.success import format_report, summary_table
from dexgrasp_agents.benchmark.report.causes import failure_cause
from dexgrasp_agents.benchmark.results import BenchmarkResult, Tally, TrialResult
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
    assert first.crashed and "Traceback" in first.traceback and "solver blew up" in first.traceback
    assert second.error is None and second.info and not second.crashed  # the run went on
    assert result.crashed() == [first] and result.tally().crashed == 1
    with pytest.raises(InvalidArgumentError, match="runs in-process only"):
        run_benchmark(_Exploding(), "gelatin_box", workers=2, progress=False)


class _Missing:
    """Plans the hardcoded tripod with the wrist 15 cm higher: the hand closes on air."""

    name = "missing"

    def __init__(self) -> None:
        self.inner = HardcodedPlanner()

    def plan(self, observation, rng):
        plan = self.inner.plan(observation, rng)
        q = plan.q.copy()
        q[2] += 0.15
        return replace(plan, q=q, pregrasp=None)


def test_a_trial_counts_the_episodes_verdict():
    """An executed plan that does not lift is a failed trial, one that lifts a success. Before
    this test, a worker that marked every executed trial a success passed the whole suite."""
    kwargs = dict(trials=1, render=False, progress=False, point_cloud="surface", n_points=256)
    missed = run_benchmark(_Missing(), "sugar_box", **kwargs)
    (trial,) = missed.trials
    assert trial.error is None and not trial.crashed and trial.info["is_success"] is False
    assert not trial.success and missed.tally().successes == 0 and missed.tally().trials == 1
    held = run_benchmark(HardcodedPlanner(), "sugar_box", **kwargs)
    assert held.trials[0].info["is_success"] is True and held.trials[0].success
    assert held.tally().successes == 1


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
                                                 "0/6", "0/6", "0/6"]
    assert rows["mine"][1:3] == ["2/3 (66.7%)", "-"] and rows["mine"][-3:] == ["1/3", "0/3", "0/3"]


def test_diverged_and_crashed_trials_are_failed_trials_counted_beside_every_rate():
    """Before, a diverged trial left the numerator and the denominator (2 lifts in 3 trials
    printed 2/2, 100%), while 'No plan' in the same table divided by 3; a crash read as 'No plan'."""
    trials = [_trial("p", "sugar_box", "seen", 0, True), _trial("p", "sugar_box", "seen", 1, True),
              _trial("p", "sugar_box", "seen", 2, False, diverged=True,
                     error="execute: diverged (mjWARN_BADQACC)"),
              _trial("p", "pear", "novel", 0, False, crashed=True,
                     error="plan: ZeroDivisionError (unexpected): division by zero"),
              _trial("p", "pear", "novel", 1, False, error="plan: InfeasibleError: none")]
    result = BenchmarkResult(trials)
    assert result.counts() == (2, 5) and result.counts("p", "sugar_box") == (2, 3)
    assert result.tally("p", "sugar_box") == Tally(2, 3, 0, 1)
    assert result.tally("p", category="novel") == Tally(0, 2, 1, 0)
    row = summary_table(result).rows[0]
    assert row[1] == "2/3 (66.7%), 1 diverged" and row[3] == "0/2 (0.0%), 1 crashed"
    assert row[-5] == "2/5 (40.0%), 1 crashed, 1 diverged"
    assert row[-3:] == ["1/5", "1/5", "1/5"]  # no plan, crashed, diverged: apart
    assert summary_table(result).header[-3:] == ["No plan (sim)", "Crashed (sim)", "Diverged (sim)"]
    text = format_report(result)
    cells = {r.split("|")[1].strip(): r.split("|")[2].strip() for r in text.splitlines()
             if r.startswith("| ")}
    assert cells["sugar_box"] == "2/3 (66.7%), 1 diverged"  # the per-object tables
    assert cells["pear"] == "0/2 (0.0%), 1 crashed"
    assert "1 crashed trial(s): p/pear#0." in text and "1 diverged trial(s): p/sugar_box#2." in text
    assert failure_cause(trials[3]) == "crashed in plan (ZeroDivisionError)"
    old = {k: v for k, v in trials[3].to_dict().items() if k not in ("crashed", "traceback")}
    assert TrialResult.from_dict(old).crashed  # files written before: read from the error text


def test_ray_backend_without_ray_says_how_to_get_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # as if the extra were not installed
    with pytest.raises(InvalidArgumentError, match=r"backend 'ray' needs the optional extra"):
        run_benchmark("hardcoded", "sugar_box", 1, backend="ray", progress=False)
