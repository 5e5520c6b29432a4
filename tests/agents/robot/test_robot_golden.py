"""Golden robot run: the stream a recording robot receives for the hardcoded sugar-box plan and
the gate's verdicts are the recorded ones (``golden_robot.py`` says what is pinned)."""

from __future__ import annotations

import numpy as np
from golden_robot import load, robot_run


def _close(got, want, path=""):
    if isinstance(want, dict):
        assert sorted(got) == sorted(want), path
        for k in want:
            _close(got[k], want[k], f"{path}.{k}")
    elif isinstance(want, list):
        assert len(got) == len(want), path
        for i, (g, w) in enumerate(zip(got, want)):
            _close(g, w, f"{path}[{i}]")
    elif isinstance(want, float) and not isinstance(got, bool):
        assert np.isclose(got, want, rtol=0, atol=1e-6, equal_nan=True), (path, got, want)
    else:
        assert got == want, (path, got, want)


def test_the_robot_receives_the_recorded_stream(sugar_box_observation):
    want = load()
    got = robot_run(sugar_box_observation)
    _close(got["executor"], want["executor"], "executor")
    _close(got["stream"], want["stream"], "stream")
    _close(got["phases"], want["phases"], "phases")
    assert (got["ticks"], got["sha256"]) == (want["ticks"], want["sha256"])
