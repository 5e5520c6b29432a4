"""dexgrasp_agents: grasp planners, the simulated benchmark and (next) the learned models and the
robot pipeline. Depends on :mod:`dexgrasp_env` and :mod:`dexgrasp_dataset`, never the reverse.

Layout: ``planners/`` (protocol, registry, planners), ``benchmark/`` (runner, tables, report,
CLI), ``robot/`` (reserved for the real-robot pipeline).
"""

from dexgrasp_agents.benchmark import BenchmarkResult, run_benchmark
from dexgrasp_agents.planners import (
    PLANNERS,
    GraspPlanner,
    HardcodedPlanner,
    PlannerRegistry,
    make_planner,
    register_planner,
)

__all__ = [
    "PLANNERS",
    "BenchmarkResult",
    "GraspPlanner",
    "HardcodedPlanner",
    "PlannerRegistry",
    "make_planner",
    "register_planner",
    "run_benchmark",
]
