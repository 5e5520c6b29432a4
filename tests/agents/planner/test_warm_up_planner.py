"""The warm-up observation is a box on a table the planners' perception understands, and a
budgeted planner warms up once, untimed, before its first plan."""

import numpy as np
import pytest

from dexgrasp_agents.perception import segment_object
from dexgrasp_agents.planners.bilevel.planner import BilevelPlanner
from dexgrasp_agents.planners.warm_up import BOX_SIZE, warm_up_observation
from dexgrasp_env.errors import InvalidArgumentError


def test_warm_up_cloud_segments_to_the_box():
    obj = segment_object(warm_up_observation()["point_cloud"], rng=np.random.default_rng(0))
    extent = obj.max(axis=0) - obj.min(axis=0)
    assert np.allclose(extent, BOX_SIZE, atol=0.01), extent  # the table points are gone
    assert obj[:, 2].min() > 0.0


def test_bilevel_warms_up_once_before_the_first_plan(monkeypatch):
    planner = BilevelPlanner()
    seen = []
    real = BilevelPlanner.attempt

    def spy(self, observation, rng):
        seen.append((len(observation["point_cloud"]), self.config.budget.max_latents))
        return real(self, observation, rng)

    monkeypatch.setattr(BilevelPlanner, "attempt", spy)
    planner.attempt(warm_up_observation(seed=1), np.random.default_rng(0))
    planner.attempt(warm_up_observation(seed=1), np.random.default_rng(1))
    # the first call ran the warm-up (2 latents) inside it; the budget is restored after
    budget = planner.config.budget
    assert [m for _, m in seen] == [budget.max_latents, 2, budget.max_latents]
    assert budget.max_latents != 2


def test_a_privileged_planner_warms_up_on_the_hull(monkeypatch):
    # the synthetic box has no catalog name: warming up on the privileged model would raise
    planner = BilevelPlanner(model_source="privileged")
    sources = []
    real = BilevelPlanner.attempt

    def spy(self, observation, rng):
        sources.append(self.options.model_source)
        return real(self, observation, rng)

    monkeypatch.setattr(BilevelPlanner, "attempt", spy)
    with pytest.raises(InvalidArgumentError, match="privileged model needs"):
        planner.attempt(warm_up_observation(seed=1), np.random.default_rng(0))
    assert sources == ["privileged", "convex_hull"]  # the plan, then its warm-up on the hull
    assert planner.options.model_source == "privileged"  # restored
