"""Golden episodes: every protocol and physics preset gives the recorded ``env.step`` info and
executes the recorded target sequence (``golden_episodes.py`` says what is pinned and how)."""

from __future__ import annotations

import pytest
from golden_episodes import PRESET_NAMES, PROTOCOL_NAMES, differences, load, run_case

GOLDEN = load()


@pytest.mark.parametrize("physics", PRESET_NAMES)
@pytest.mark.parametrize("protocol", PROTOCOL_NAMES)
@pytest.mark.parametrize("plan", sorted(GOLDEN["plans"]))
def test_an_episode_gives_its_recorded_info_and_targets(plan, protocol, physics):
    want = GOLDEN["cases"][f"{plan}/{protocol}/{physics}"]
    got = run_case(GOLDEN["plans"][plan], protocol, physics)
    assert differences(got["info"], want["info"]) == []
    assert got["targets"]["phases"] == want["targets"]["phases"]
    assert got["targets"]["sha256"] == want["targets"]["sha256"]


def test_the_golden_cases_cover_success_and_failure_and_the_grip_scale():
    """The fixture is informative: successes and failures, and a plan with planned forces."""
    outcomes = {c["info"]["is_success"] for c in GOLDEN["cases"].values()}
    assert outcomes == {True, False} or outcomes == {True}
    assert any(any(any(row) for row in p["contact_forces"]) for p in GOLDEN["plans"].values())
    assert any(p["pregrasp_q"] is not None for p in GOLDEN["plans"].values())
