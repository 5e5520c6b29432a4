"""What one bilevel ``plan`` call tried, and how a refined configuration becomes a certified plan."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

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
    """What one ``plan`` call tried: the certified plan (or None) and the plans rejected."""

    plan: GraspPlan | None = None
    rejected: list[GraspPlan] = field(default_factory=list)
    latents: int = 0
    seeds: int = 0
    refined: int = 0
    reasons: Counter = field(default_factory=Counter)

    def record(self, clock: StageClock) -> None:
        """Write the stage times and the counts into the certified plan's metadata."""
        if self.plan is None:
            return
        self.plan.metadata["timings"] = clock.report()
        self.plan.metadata["repeats"] = {"cvae": self.latents, "ik": self.latents,
                                         "refine": self.refined}
        self.plan.metadata.update(latents_tried=self.latents, ik_seeds_tried=self.seeds,
                                  refinements=self.refined)


def certify_refined(scene: PlanningScene, planner: str, batch, seeds, b: int, k: int, res,
                    clock: StageClock) -> GraspPlan:
    """The refined plan of placement ``b``'s IK seed ``k`` (``res``: its refinement result),
    prepared and certified on the scene's model (a failed refinement too, so that rejected plans
    carry their certificate); ``certificate.signed_distances`` are the pads' signed distances to
    the model, and the metadata holds the refinement's outcome and the before / after contacts."""
    plan = GraspPlan(q=res.q, contacts=res.points, normals=res.normals, planner=planner)
    with clock("certify"):
        plan = scene.certifier.prepare(plan)
    sd = scene.pad_signed_distances(plan.q)
    plan = replace(plan, certificate=replace(plan.certificate,
                                             signed_distances=tuple(float(d) for d in sd)))
    plan.metadata.update(scene.describe())
    plan.metadata.update(
        refined=bool(res.success), refine_message=res.message, refine_seconds=res.seconds,
        refine_residual=res.residual, refine_iterations=res.iterations,
        cvae_points=batch.raw[b].tolist(), projected_contacts=batch.contacts[b].tolist(),
        projected_normals=batch.normals[b].tolist(), seed_q=seeds.q[b, k].tolist(),
        seed_residual=float(seeds.residual[b, k]))
    return plan


__all__ = ["Attempts", "Pending", "best_seeds", "certify_refined", "take_nearest"]
