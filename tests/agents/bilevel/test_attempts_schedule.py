"""The bilevel planner's schedule: which seeds the full SQP gets and when."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0
from dexgrasp_agents.planners.bilevel.attempts import Pending, take_nearest
from dexgrasp_agents.planners.bilevel.planner import BilevelConfig, BilevelPlanner, BilevelStudy
from dexgrasp_agents.planners.sampling import LatentBudget
from dexgrasp_env.errors import InvalidArgumentError


def _pending(violations):
    return [Pending(v, i, None, None, 0, 0, np.zeros(22)) for i, v in enumerate(violations)]


def test_take_nearest_removes_the_nearest_to_feasible_first():
    pending = _pending([0.3, 0.1, 0.2, 0.1])
    taken = take_nearest(pending, 2)
    assert [(p.violation, p.order) for p in taken] == [(0.1, 1), (0.1, 3)]  # ties: met first
    assert [p.order for p in pending] == [0, 2]  # the rest stay, in their order
    assert [p.order for p in take_nearest(pending)] == [2, 0] and pending == []


@pytest.mark.parametrize("probes, limits", [(1, [1, 1, None]), (0, [None])])
def test_probes_run_the_full_sqp_after_each_fruitless_batch(monkeypatch, probes, limits):
    env = gym.make("DexGrasp-v0", object_name="sugar_box")
    obs, _ = env.reset(seed=0)
    env.close()
    planner = BilevelPlanner(config=BilevelConfig(budget=LatentBudget(2, 4, 600.0), warm_up=False),
                             study=BilevelStudy(probes=probes))
    seen = []
    monkeypatch.setattr(BilevelPlanner, "_quick_batch", lambda self, *a: False)  # none certify

    def final_pass(self, scene, pending, clock, out, config, limit=None):
        seen.append(limit)
        return False

    monkeypatch.setattr(BilevelPlanner, "_final_pass", final_pass)
    out, _ = planner.attempt(obs, np.random.default_rng(0))
    # two batches of two latents: a probe after each, then the final pass on the rest (a long
    # budget: under load, quick_share of a short one ended the batches early)
    assert out.plan is None and seen == limits


def test_probes_must_be_a_count():
    with pytest.raises(InvalidArgumentError, match="probes"):
        BilevelStudy(probes=-1)
