"""The schedule's segments sampled at a period: tick counts and targets of each shape, and the
errors of a malformed segment."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_env.errors import InvalidArgumentError, UnknownNameError
from dexgrasp_env.execution import Schedule, Segment
from dexgrasp_env.execution.schedule import min_jerk, stage_targets

START = np.zeros(22)
END = np.linspace(0.0, 0.21, 22)


def test_a_min_jerk_segment_ends_on_its_end_target_at_every_rate():
    for period, ticks in ((0.02, 40), (0.05, 16), (0.03, 27)):
        targets = Segment("approach", START, END, 0.8).ticks(period)
        assert len(targets) == ticks
        np.testing.assert_array_equal(targets[-1], END)
        np.testing.assert_allclose(targets[0], min_jerk(1 / ticks) * END)


def test_a_hold_repeats_its_target_and_stages_keep_their_total_duration():
    hold = Segment("settle", END, END, 0.3, "hold")
    assert len(hold.ticks(0.02)) == 15 and len(hold.ticks(0.05)) == 6
    assert len(Segment("x", END, END, 0.01, "hold").ticks(0.05)) == 0
    staged = Segment("grasp", START, END, 0.4, "stages")
    at_50hz, at_20hz = staged.ticks(0.02), staged.ticks(0.05)
    assert len(at_50hz) == 20 and len(at_20hz) == 8  # 0.4 s at either rate
    np.testing.assert_array_equal(at_50hz[::2], stage_targets(START, END))
    np.testing.assert_array_equal(at_20hz[-1], stage_targets(START, END)[-1])


def test_a_schedule_names_every_tick_by_its_phase():
    schedule = Schedule((Segment("a", START, END, 0.1), Segment("b", END, END, 0.1, "hold")))
    targets, phases = schedule.ticks(0.05)
    assert phases == ("a", "a", "b", "b") and targets.shape == (4, 22)
    assert schedule.phases == ("a", "b")
    with pytest.raises(InvalidArgumentError, match="period must be > 0"):
        schedule.ticks(0.0)


def test_a_malformed_segment_is_refused_by_name():
    with pytest.raises(UnknownNameError, match="unknown segment shape 'jump'; valid choices: "
                                               "hold, min_jerk, stages"):
        Segment("a", START, END, 0.1, "jump")
    with pytest.raises(InvalidArgumentError, match="segment 'a': duration must be >= 0 s"):
        Segment("a", START, END, -1.0)
