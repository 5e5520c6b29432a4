"""Planners for the benchmark tests, importable by spawned workers as ``bench_testplanners:...``.

``TimedTripod`` plans the hardcoded tripod and attaches what the CVAE planners attach: a
certificate (terms drawn from the trial's generator, so they differ per trial but not per worker
count) and ``metadata["timings"]`` / ``["repeats"]`` measured around its two stages. Built with
``execute_rejected=True`` it returns the plan with ``certified=False`` (``failed=("load",)``), as
a refining planner returns the plan its refinement rejected.
"""

from __future__ import annotations

import time

import numpy as np

from dexgrasp_agents.planners.hardcoded import HardcodedPlanner
from dexgrasp_env.plan import Certificate, GraspPlan


class TimedTripod:
    name = "timed_tripod"

    def __init__(self, execute_rejected: bool = False) -> None:
        self.execute_rejected = execute_rejected
        self.inner = HardcodedPlanner()

    def plan(self, observation, rng: np.random.Generator) -> GraspPlan:
        t0 = time.perf_counter()
        base = self.inner.plan(observation, rng)
        t1 = time.perf_counter()
        d = tuple(float(x) for x in rng.uniform(-0.0068, -0.0032, 3))
        force, torque = (float(x) for x in rng.uniform(0.0, 5.0, 2))
        certified = not self.execute_rejected and bool(rng.random() < 0.7)
        cert = Certificate(certified=certified, failed=() if certified else ("load",),
                           signed_distances=d, force_ratio=force, torque_ratio=torque)
        t2 = time.perf_counter()
        meta = {"timings": {"ik": t1 - t0, "refine": t2 - t1, "total": t2 - t0},
                "repeats": {"ik": 1, "refine": int(rng.integers(1, 4))}}
        return GraspPlan(q=base.q, certificate=cert, planner=self.name, metadata=meta)


class Crashing:
    """A planner with a bug: every ``plan`` raises ``ZeroDivisionError`` (not a DexGraspError)."""

    name = "crashing"

    def plan(self, observation, rng: np.random.Generator) -> GraspPlan:
        return 1 / 0


class Refusing:
    """A planner that finds nothing: every ``plan`` raises ``InfeasibleError``."""

    name = "refusing"

    def plan(self, observation, rng: np.random.Generator) -> GraspPlan:
        from dexgrasp_env.errors import InfeasibleError

        raise InfeasibleError("no grasp certifies", {"certificate:load": 3})
