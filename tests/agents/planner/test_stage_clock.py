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
