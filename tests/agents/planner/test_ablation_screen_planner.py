"""The paper's ablations keep their meaning: only the full method screens placements by wrench."""

from dexgrasp_agents import make_planner
from dexgrasp_agents.planners.screening import ScreenConfig


def test_cvae_kinematics_is_unscreened_unless_asked():
    assert make_planner("cvae_kinematics").options.screen is None
    assert make_planner("cvae_kinematics", screen=ScreenConfig()).options.screen == ScreenConfig()
    assert make_planner("bilevel").options.screen == ScreenConfig()
