"""StageClock reads the timer it was given (an instance argument, no class-level state)."""

from __future__ import annotations

import itertools
import time

from dexgrasp_agents.planners.context import StageClock


def _ticks(step: float):
    counter = itertools.count()
    return lambda: step * next(counter)


def test_the_stages_and_the_total_read_the_injected_timer():
    clock = StageClock(timer=_ticks(1.0))  # made at 0
    with clock("ik"):  # 1 .. 2
        pass
    with clock("ik"):  # 3 .. 4
        pass
    assert clock.seconds == {"ik": 2.0}
    assert clock.elapsed() == 5.0
    assert clock.report() == {"ik": 2.0, "total": 6.0}


def test_each_clock_keeps_its_own_timer():
    slow, fast = StageClock(timer=_ticks(1.0)), StageClock(timer=_ticks(10.0))
    assert (slow.elapsed(), fast.elapsed()) == (1.0, 10.0)
    assert StageClock()._now is time.perf_counter  # the default: wall time
    assert not hasattr(StageClock, "timer")  # nothing a benchmark could patch for everyone


def test_the_bilevel_planner_plans_on_the_timer_it_was_given(observation):
    """A timer that advances 100 s per reading spends the 30 s budget at the first check: no
    latent is drawn and the budget error comes in seconds of real time. With the timer ignored
    (wall time) the planner would draw latents, and likely certify a plan."""
    import numpy as np
    import pytest

    from dexgrasp_agents.planners.bilevel.planner import BilevelConfig, BilevelPlanner
    from dexgrasp_agents.planners.sampling import LatentBudget
    from dexgrasp_env.errors import InfeasibleError

    planner = BilevelPlanner(config=BilevelConfig(budget=LatentBudget(8, 64, 30.0), warm_up=False),
                             timer=_ticks(100.0))
    t0 = time.perf_counter()
    with pytest.raises(InfeasibleError, match=r"\(0 latents of max_latents=64, 0 IK seeds, "
                                              r"[0-9]+00\.00 s of max_seconds=30\.0\)"):
        planner.plan(observation, np.random.default_rng(0))
    assert time.perf_counter() - t0 < 30.0  # well before the wall-time budget


def test_the_cvae_planners_time_their_stages_on_the_given_timer(observation):
    import numpy as np
    import pytest

    from dexgrasp_agents.planners import make_planner
    from dexgrasp_agents.planners.sampling import LatentBudget
    from dexgrasp_env.errors import InfeasibleError

    planner = make_planner("cvae_kinematics", budget=LatentBudget(8, 64, 30.0), warm_up=False,
                           timer=_ticks(100.0))
    with pytest.raises(InfeasibleError, match=r"\(0 latents of max_latents=64"):
        planner.plan(observation, np.random.default_rng(0))
    plan = make_planner("cvae_only", timer=_ticks(1.0)).plan(observation, np.random.default_rng(0))
    timings = plan.metadata["timings"]
    assert all(float(v).is_integer() for v in timings.values()), timings  # whole ticks
    assert timings["total"] >= len(timings) - 1
