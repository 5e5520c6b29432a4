"""The simulated grasp benchmark: run planners over the paper's object sets in ``DexGrasp-v0``
and write the paper's tables beside its hardware numbers (docs/benchmark.md)."""

from dexgrasp_agents.benchmark.object_spec import EVAL_SETS, ObjectSpec
from dexgrasp_agents.benchmark.objects import OBJECT_SETS, resolve_object_specs, resolve_objects
from dexgrasp_agents.benchmark.report.success import format_report
from dexgrasp_agents.benchmark.results import BenchmarkResult, TrialResult
from dexgrasp_agents.benchmark.runner import run_benchmark

__all__ = [
    "EVAL_SETS",
    "OBJECT_SETS",
    "BenchmarkResult",
    "ObjectSpec",
    "TrialResult",
    "format_report",
    "resolve_object_specs",
    "resolve_objects",
    "run_benchmark",
]
