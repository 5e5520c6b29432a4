"""Benchmark results: one record per trial, and success counts per object, category and overall."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dexgrasp_agents.benchmark.objects import EVAL_SETS


@dataclass(frozen=True)
class TrialResult:
    """One grasp trial.

    Attributes:
        object: catalog name; category: its evaluation set (seen, familiar, novel, ...).
        trial: index within the object; seed: the env reset seed (planner rng: [seed, trial]).
        success: the env's ``is_success``; info: every (JSON-ready) info term of the step.
        plan: the executed plan (q, contacts, normals, forces, fingers, certificate) or None.
        error: message when planning or execution failed (counted as a failure), else None.
        plan_time, exec_time: wall-clock seconds of planning and of execution.
        diverged: MuJoCo reported a warning (the simulation blew up): the trial is no
            measurement, so :meth:`BenchmarkResult.counts` leaves it out (and reports it).
    """

    object: str
    category: str
    trial: int
    seed: int
    success: bool
    info: dict[str, Any] = field(default_factory=dict)
    plan: dict[str, Any] | None = None
    error: str | None = None
    plan_time: float = float("nan")
    exec_time: float = float("nan")
    diverged: bool = False


@dataclass
class BenchmarkResult:
    """All trials of a run plus where its files were written."""

    planner: str
    protocol: str
    seed: int
    trials: list[TrialResult]
    out_dir: Path | None = None
    files: dict[str, Path] = field(default_factory=dict)

    def objects(self) -> list[str]:
        """Object names in run order."""
        return list(dict.fromkeys(t.object for t in self.trials))

    def counts(
        self, object_name: str | None = None, category: str | None = None
    ) -> tuple[int, int]:
        """(successes, trials) for one object, one category, or everything (both None);
        diverged trials are not measurements and count in neither."""
        sel = [
            t
            for t in self.trials
            if (object_name is None or t.object == object_name)
            and (category is None or t.category == category)
            and not t.diverged
        ]
        return sum(t.success for t in sel), len(sel)

    def diverged(self) -> list[TrialResult]:
        """The trials whose simulation diverged (left out of every count)."""
        return [t for t in self.trials if t.diverged]

    def categories(self) -> list[str]:
        """Categories present, the paper's order first (seen, familiar, novel)."""
        present = list(dict.fromkeys(t.category for t in self.trials))
        return [c for c in EVAL_SETS if c in present] + [
            c for c in present if c not in EVAL_SETS
        ]

    def success_rate(self) -> float:
        """Overall success fraction in [0, 1] (NaN without trials)."""
        ok, n = self.counts()
        return ok / n if n else float("nan")


__all__ = ["BenchmarkResult", "TrialResult"]
