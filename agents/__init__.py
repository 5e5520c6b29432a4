"""dexgrasp_agents"""

from dexgrasp_agents.benchmark import (
    PLANNERS,
    BenchmarkResult,
    make_planner,
    run_benchmark,
)
from dexgrasp_agents.hardcoded import HardcodedPlanner
from dexgrasp_agents.planner import GraspPlanner

__all__ = [
    "PLANNERS",
    "BenchmarkResult",
    "GraspPlanner",
    "HardcodedPlanner",
    "make_planner",
    "run_benchmark",
]
