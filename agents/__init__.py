"""dexgrasp_agents"""

from dexgrasp_agents.benchmark import (
    PLANNERS,
    BenchmarkResult,
    make_planner,
    run_benchmark,
)
from dexgrasp_agents.hardcoded import HardcodedPlanner
from dexgrasp_agents.planner import GraspPlanner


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
    "load_cvae",
    "make_planner",
    "run_benchmark",
]
