"""Grasp planners: the :class:`GraspPlanner` protocol, the planner registry and the planners."""

from dexgrasp_agents.planners.base import GraspPlanner
from dexgrasp_agents.planners.hardcoded import HardcodedPlanner
from dexgrasp_agents.planners.registry import (PLANNERS, PlannerRegistry, make_planner, register_planner,
                                               registered_planner)

__all__ = ["PLANNERS", "GraspPlanner", "HardcodedPlanner", "PlannerRegistry", "make_planner",
           "register_planner", "registered_planner"]
