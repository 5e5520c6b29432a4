"""What one bilevel ``plan`` call tried, and how a refined configuration becomes a certified plan."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from dexgrasp_agents.planners.bilevel.config import RefineResult
from dexgrasp_agents.planners.context import PlanningScene, StageClock
from dexgrasp_env.plan import GraspPlan


@dataclass(frozen=True)
class Pending:
    """A seed the quick pass left infeasible: its violation there (row units), its place in
    the order the quick passes met it, its batch / IK seeds / placement b / seed k, and the
    configuration (22,) the quick pass ended at."""

    violation: float
    order: int
    batch: Any
    seeds: Any
    b: int
    k: int
    q: np.ndarray


def best_seeds(seeds, per_latent: int, max_residual: float) -> list[tuple[int, int]]:
    """(placement b, seed k) pairs to refine: each placement's best ``per_latent`` IK seeds
    (``seeds.order(b)``) within ``max_residual`` (m) of their targets."""
    pairs = []
    for b in range(seeds.q.shape[0]):
        order = [int(k) for k in seeds.order(b) if seeds.residual[b, k] <= max_residual]
        pairs.extend((b, k) for k in order[:per_latent])
    return pairs


def take_nearest(pending: list[Pending], limit: int | None = None) -> list[Pending]:
    """Remove and return up to ``limit`` (None: all) of ``pending``, nearest to feasible first
    (then in the order the quick passes met them)."""
    chosen = sorted(pending, key=lambda p: (p.violation, p.order))[:limit]
    ids = {id(p) for p in chosen}
    pending[:] = [p for p in pending if id(p) not in ids]
    return chosen


@dataclass
class Attempts:
    """What one ``plan`` call tried: the plan chosen (or None) and the plans rejected.

    ``plan`` is set once a certified plan ends the search; ``best`` is the certified plan of the
    largest capacity met so far while the search goes on for a stronger one (mass unknown), and
    ``deadline`` the planning time (s) at which that search ends; ``history`` holds every
    certified plan with the planning time (s) it was certified at, and ``first_latents`` the
    latents drawn by the first certified plan (the proposals' quality, apart from the search
    for a stronger grasp that follows it when the mass is unknown)."""

    plan: GraspPlan | None = None
    rejected: list[GraspPlan] = field(default_factory=list)
    latents: int = 0
    seeds: int = 0
    refined: int = 0
    reasons: Counter = field(default_factory=Counter)
    best: GraspPlan | None = None
    deadline: float = float("inf")
    certified: int = 0
    history: list[tuple[float, GraspPlan]] = field(default_factory=list)
    first_latents: int | None = None

    def offer(self, plan: GraspPlan, goal: float | None, now: float, patience: float,
              latents: int | None = None) -> bool:
        """Take a certified ``plan``: True (the search ends) when ``goal`` is None (a stated
        mass: any certified plan holds it) or its capacity reaches ``goal`` kg; otherwise keep
        the strongest so far, the search ending ``patience`` s after the first. ``latents``:
        the latents drawn when it was certified (kept for the first certified plan)."""
        self.certified += 1
        self.history.append((now, plan))
        if self.first_latents is None:
            self.first_latents = latents
        capacity = plan.certificate.capacity_kg
        if goal is None or capacity >= goal:
            self.plan = plan
            return True
        if self.best is None or capacity > self.best.certificate.capacity_kg:
            self.best = plan
        if self.deadline == float("inf"):
            self.deadline = now + patience
        return False

    def finish(self) -> None:
        """The strongest certified plan becomes the plan when none reached the goal."""
        if self.plan is None and self.best is not None:
            self.plan = self.best

    def record(self, clock: StageClock) -> None:
        """Write the stage times and the counts into the chosen plan's metadata."""
        if self.plan is None:
            return
        self.plan.metadata["timings"] = clock.report()
        self.plan.metadata["repeats"] = {"cvae": self.latents, "ik": self.latents,
                                         "refine": self.refined}
        self.plan.metadata.update(latents_tried=self.latents, ik_seeds_tried=self.seeds,
                                  refinements=self.refined, certified_plans=self.certified,
                                  capacity_kg=self.plan.certificate.capacity_kg,
                                  first_certified_seconds=self.history[0][0],  # a plan is always one offered
                                  first_certified_latents=self.first_latents)


def unrefined(q: np.ndarray, batch, b: int) -> RefineResult:
    """An IK seed ``q`` (22,) of placement ``b`` taken as it is (the refinement switched off):
    a result that reports success, with the projected placement as its contacts."""
    nan3 = np.full(3, np.nan)
    return RefineResult(q=np.asarray(q, float), success=True, residual=float("nan"),
                        signed_distances=nan3, min_clearance=float("nan"), iterations=0,
                        seconds=0.0, message="not refined", points=np.asarray(batch.contacts[b], float),
                        normals=np.asarray(batch.normals[b], float))


def certify_refined(scene: PlanningScene, planner: str, batch, seeds, b: int, k: int, res,
                    clock: StageClock, beat: float | None = None) -> GraspPlan:
    """The refined plan of placement ``b``'s IK seed ``k`` (``res``: its refinement result),
    prepared and certified on the scene's model (a failed refinement too, so that rejected plans
    carry their certificate); ``certificate.signed_distances`` are the pads' signed distances to
    the model, and the metadata holds the refinement's outcome and the before / after contacts.

    ``beat`` (kg): the capacity of the strongest plan already found; a plan that passes every
    check before the capacity but cannot hold the next payload level above it is not simulated
    further (its certificate keeps ``capacity`` pending, ``metadata["weaker"]`` True)."""
    plan = GraspPlan(q=res.q, contacts=res.points, normals=res.normals, planner=planner)
    weaker = False
    with clock("certify"):
        plan = scene.certifier.prepare(plan, simulate=False)
        if plan.certificate.failed == ("capacity",):  # only the simulation is left
            start = None if beat is None else scene.certifier.stronger(plan, beat)
            weaker = beat is not None and start is None
            if not weaker:
                plan = replace(plan, certificate=scene.certifier.certify(plan, start=start))
    sd = scene.pad_signed_distances(plan.q)
    plan = replace(plan, certificate=replace(plan.certificate,
                                             signed_distances=tuple(float(d) for d in sd)))
    plan.metadata.update(scene.describe())
    plan.metadata.update(
        weaker=weaker, refined=bool(res.success), refine_message=res.message, refine_seconds=res.seconds,
        refine_residual=res.residual, refine_iterations=res.iterations,
        cvae_points=batch.raw[b].tolist(), projected_contacts=batch.contacts[b].tolist(),
        projected_normals=batch.normals[b].tolist(), seed_q=seeds.q[b, k].tolist(),
        seed_residual=float(seeds.residual[b, k]))
    return plan


__all__ = ["Attempts", "Pending", "best_seeds", "certify_refined", "take_nearest", "unrefined"]
