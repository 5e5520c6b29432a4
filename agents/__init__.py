"""dexgrasp_agents: grasp planners, the simulated benchmark and (next) the learned models and the
robot pipeline. Depends on :mod:`dexgrasp_env` and :mod:`dexgrasp_dataset`, never the reverse.

Layout: ``planners/`` (protocol, registry, planners), ``models/`` (the PointNet++ fingertip CVAE
and its shipped checkpoint), ``training/`` (``dexgrasp-train``), ``benchmark/`` (runner, tables,
report, CLI), ``robot/`` (reserved for the real-robot pipeline).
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


def load_cvae(path=None, **kwargs):
    """The trained fingertip-placement CVAE (the shipped checkpoint when ``path`` is None); see
    :func:`dexgrasp_agents.models.checkpoint.load_cvae`. Imported lazily: torch loads on call."""
    from dexgrasp_agents.models.checkpoint import load_cvae as _load

    return _load(path, **kwargs)


__all__ = [
    "PLANNERS",
    "BenchmarkResult",
    "GraspPlanner",
    "HardcodedPlanner",
    "PlannerRegistry",
    "load_cvae",
    "make_planner",
    "register_planner",
    "run_benchmark",
]
