"""Benchmark results: one record per trial, and success counts per planner, object and category."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dexgrasp_agents.benchmark.object_spec import EVAL_SETS


@dataclass(frozen=True)
class TrialResult:
    """One grasp trial.

    Attributes:
        planner: the planner's label in the run (``--planners`` entry).
        object: object name; category: its evaluation set (seen, familiar, novel, a folder ...).
        trial: index within (planner, object, mode); env_seed: the env reset seed.
        success: the env's ``is_success`` (False when planning or execution failed).
        mode: ``"plan"`` (counted in the success tables) or ``"rejected"`` (a plan the
            planner's refinement rejected, executed anyway: Table 3 only).
        info: every JSON-ready info term of the env step; plan: the executed plan or None.
        error: message when planning or execution failed, else None.
        plan_time, exec_time: wall-clock seconds of planning and of execution (None: not run).
        diverged: MuJoCo reported a divergence warning: a failed trial, counted beside every
            rate.
        crashed: planning or execution raised an exception that is not a
            :class:`~dexgrasp_env.errors.DexGraspError` (a bug, not a verdict): a failed trial,
            counted apart from "no plan" in every table; traceback: its traceback text.
        image: the trial's rendered frame, relative to the run folder (None: not rendered).
        export: the DexGraspBench grasp file written for it, relative to the export folder;
            export_error: why it could not be written (None when written or not asked for).
    """

    planner: str
    object: str
    category: str
    trial: int
    env_seed: int
    success: bool
    mode: str = "plan"
    info: dict[str, Any] = field(default_factory=dict)
    plan: dict[str, Any] | None = None
    error: str | None = None
    plan_time: float | None = None
    exec_time: float | None = None
    diverged: bool = False
    image: str | None = None
    export: str | None = None
    export_error: str | None = None
    crashed: bool = False
    traceback: str | None = None

    @property
    def no_plan(self) -> bool:
        """The planner raised a :class:`~dexgrasp_env.errors.DexGraspError` (e.g.
        ``InfeasibleError``): no plan to execute, and no crash."""
        return bool(self.error and self.error.startswith("plan:")) and not self.crashed

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict of every field (the per-trial file's ``"result"``)."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, doc: dict[str, Any]) -> TrialResult:
        """The inverse of :meth:`to_dict` (unknown keys are ignored)."""
        names = {f.name for f in dataclasses.fields(cls)}
        fields = {k: v for k, v in doc.items() if k in names}
        if "crashed" not in doc:  # written before crashes were counted apart
            fields["crashed"] = " (unexpected): " in str(doc.get("error") or "")
        return cls(**fields)

    @property
    def certificate(self) -> dict[str, Any]:
        """The executed plan's certificate dict (empty without a plan), under today's names
        (a trial file written before issue 21 says ``mu`` and ``pad_depths``:
        :func:`~dexgrasp_env.certificate.current_terms`)."""
        from dexgrasp_env.certificate.config import current_terms

        return current_terms((self.plan or {}).get("certificate") or {})

    @property
    def metadata(self) -> dict[str, Any]:
        """The executed plan's ``metadata`` dict (empty without a plan)."""
        return dict((self.plan or {}).get("metadata") or {})


@dataclass(frozen=True)
class Tally:
    """Counts of a selection of trials: ``successes`` of ``trials``; of the failed ones,
    ``crashed`` (an unexpected exception) and ``diverged`` (MuJoCo blew up)."""

    successes: int
    trials: int
    crashed: int = 0
    diverged: int = 0


@dataclass
class BenchmarkResult:
    """All trials of a run, its settings, and where its files were written."""

    trials: list[TrialResult]
    protocol: str = "lift"
    physics: str = "default"
    seed: int = 0
    out_dir: Path | None = None
    files: dict[str, Path] = field(default_factory=dict)
    settings: dict[str, Any] = field(default_factory=dict)

    def planners(self) -> list[str]:
        """Planner labels in run order."""
        return list(dict.fromkeys(t.planner for t in self.trials))

    def objects(self, category: str | None = None) -> list[str]:
        """Object names in run order (of one category)."""
        return list(dict.fromkeys(t.object for t in self.trials
                                  if category is None or t.category == category))

    def select(self, planner: str | None = None, object_name: str | None = None,
               category: str | None = None, mode: str | None = "plan") -> list[TrialResult]:
        """The trials matching every filter that is not None (default: mode ``"plan"``)."""
        return [t for t in self.trials
                if (planner is None or t.planner == planner)
                and (object_name is None or t.object == object_name)
                and (category is None or t.category == category)
                and (mode is None or t.mode == mode)]

    def counts(self, planner: str | None = None, object_name: str | None = None,
               category: str | None = None, mode: str = "plan") -> tuple[int, int]:
        """(successes, trials) of the matching trials; a crashed or diverged trial is a trial
        that failed (:meth:`tally` says how many of each)."""
        sel = self.select(planner, object_name, category, mode)
        return sum(t.success and not (t.diverged or t.crashed) for t in sel), len(sel)

    def tally(self, planner: str | None = None, object_name: str | None = None,
              category: str | None = None, mode: str = "plan") -> Tally:
        """Successes, trials, crashed and diverged trials of the matching trials."""
        sel = self.select(planner, object_name, category, mode)
        ok, n = self.counts(planner, object_name, category, mode)
        return Tally(ok, n, sum(t.crashed for t in sel), sum(t.diverged for t in sel))

    def diverged(self) -> list[TrialResult]:
        """The trials whose simulation diverged (failed trials)."""
        return [t for t in self.trials if t.diverged]

    def crashed(self) -> list[TrialResult]:
        """The trials whose planner or execution raised an unexpected exception (failed)."""
        return [t for t in self.trials if t.crashed]

    def categories(self) -> list[str]:
        """Categories present, the paper's order first (seen, familiar, novel)."""
        present = list(dict.fromkeys(t.category for t in self.trials))
        return [c for c in EVAL_SETS if c in present] + [c for c in present if c not in EVAL_SETS]


__all__ = ["BenchmarkResult", "Tally", "TrialResult"]
