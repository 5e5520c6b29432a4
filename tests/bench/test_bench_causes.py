"""A planner's rejection counts travel with its InfeasibleError into the trial and its cause."""

from __future__ import annotations

from dexgrasp_agents import run_benchmark
from dexgrasp_agents.benchmark.report.causes import failure_cause, main_cause

from dexgrasp_env.errors import InfeasibleError


class _Rejecting:
    """Raises InfeasibleError with rejection counts, as the CVAE planners do."""

    name = "rejecting"

    def __init__(self, rejections: dict[str, int]) -> None:
        self.rejections = rejections

    def plan(self, observation, rng):
        raise InfeasibleError("rejecting: no plan within the budget", rejections=self.rejections)


def test_plan_failure_names_the_check_that_rejected_most():
    counts = {"not_refined": 40, "certificate": 12, "certificate:load": 9,
              "certificate:wrench": 3, "refine": 2}
    result = run_benchmark(_Rejecting(counts), "gelatin_box", trials=1, render=False,
                           progress=False, point_cloud="surface", n_points=256)
    (trial,) = result.trials
    assert not trial.success and trial.info["plan_rejections"] == counts
    assert failure_cause(trial) == "plan failed (InfeasibleError; most rejected by certificate load (9))"
    assert main_cause(result.trials).startswith("plan failed (InfeasibleError; most rejected by")


def test_refinement_failures_and_no_counts():
    result = run_benchmark(_Rejecting({"not_refined": 5, "refine": 7, "certificate:wrench": 2}),
                           "gelatin_box", trials=1, render=False, progress=False,
                           point_cloud="surface", n_points=256)
    assert failure_cause(result.trials[0]).endswith("most rejected by refine (7))")
    bare = run_benchmark(_Rejecting({}), "gelatin_box", trials=1, render=False, progress=False,
                         point_cloud="surface", n_points=256)
    assert failure_cause(bare.trials[0]) == "plan failed (InfeasibleError)"
