"""The simulated grasp benchmark: run planners over the paper's object sets in ``DexGrasp-v0``."""

from dexgrasp_agents.benchmark.objects import EVAL_SETS, OBJECT_SETS, resolve_objects
from dexgrasp_agents.benchmark.results import BenchmarkResult, TrialResult
from dexgrasp_agents.benchmark.runner import run_benchmark
from dexgrasp_agents.benchmark.tables import format_report

__all__ = [
    "EVAL_SETS",
    "OBJECT_SETS",
    "BenchmarkResult",
    "TrialResult",
    "format_report",
    "resolve_objects",
    "run_benchmark",
]
