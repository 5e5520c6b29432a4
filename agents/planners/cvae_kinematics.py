"""The paper's "CVAE + kinematics" ablation: the IK seed ``q'`` itself, no refinement, no wrench.

Latents are sampled in batches (:mod:`dexgrasp_agents.planners.sampling`) until one of a
placement's six IK seeds passes every kinematic check on the observed model (IK residual, joint
limits, MuJoCo collisions with the model and the table, pads in the signed-distance band); that
seed is returned with the certificate of the plan as given (zero forces: the executor's default
squeeze; the wrench and load checks are the ones this ablation leaves out).

Raises ``InfeasibleError`` when the budget runs out. Built with ``execute_rejected=True`` (the
benchmark's rejected trials), ``plan`` returns the best seed of the first placement whose seeds all
failed the checks.
"""

from __future__ import annotations

from collections import Counter
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from dexgrasp_agents.planners.context import (Models, PlanningScene, SceneOptions, StageClock,
                                              scene_options, single_threaded)
from dexgrasp_agents.planners.cvae_only import kinematic_plan
from dexgrasp_agents.planners.sampling import LatentBudget, exhausted, latent_batches
from dexgrasp_agents.planners.warm_up import WARM_UP_BUDGET, warm_up_observation, warm_up_planner
from dexgrasp_env.plan import GraspPlan


def seed_rejections(seeds) -> Counter[str]:
    """Counts of the first failed check of every seed (residual, limits, collision, band)."""
    out: Counter[str] = Counter()
    ik = seeds.residual <= seeds.ik_tol
    out["ik"] += int((~ik).sum())
    out["limits"] += int((ik & ~seeds.within_limits).sum())
    ok = ik & seeds.within_limits
    out["collision"] += int((ok & ~seeds.collision_free).sum())
    out["band"] += int((ok & seeds.collision_free & ~seeds.in_band).sum())
    return out


class CVAEKinematicsPlanner:
    """CVAE + projection + IK with the kinematic and collision checks, rejection over latents.

    Args:
        options: scene modelling (default: ``SceneOptions(screen=None)``, no placement screen);
            budget: latents per batch, latents and seconds at most;
        execute_rejected: return the first rejected placement's best seed instead.
        cvae_path: CVAE checkpoint (None: the shipped one).
        warm_up: plan once on a synthetic box before the first plan (untimed, result discarded;
            :mod:`dexgrasp_agents.planners.warm_up`).
        timer: the clock (s) each plan's stage times and ``budget.max_seconds`` read (wall time
            by default; :class:`~dexgrasp_agents.planners.context.StageClock`).
    """

    name = "cvae_kinematics"

    def __init__(self, options: SceneOptions | None = None, budget: LatentBudget | None = None, *,
                 execute_rejected: bool = False, cvae_path: str | None = None,
                 warm_up: bool = True, timer: Callable[[], float] = time.perf_counter,
                 **scene: Any) -> None:
        self.execute_rejected = bool(execute_rejected)
        self.warm_up, self._warm = bool(warm_up), False
        self.timer = timer
        # unscreened by default: the placement screen's wrench test is a dynamics check, the part
        # of the method this ablation leaves out (pass screen=ScreenConfig() to study it)
        self.options = scene_options(options, {"screen": None}, scene)
        self.budget = budget or LatentBudget()
        self.models = Models(cvae_path, self.options.hand)

    def plan(self, observation: Mapping[str, np.ndarray], rng: np.random.Generator) -> GraspPlan:
        """Plan from ``observation["point_cloud"]``; ``rng`` seeds the latents.

        Raises:
            InfeasibleError: no kinematically feasible seed within the budget.
        """
        if self.warm_up and not self._warm:
            self._warm_up()
        clock = StageClock(self.timer)
        latents = n_seeds = 0
        reasons: Counter[str] = Counter()
        with single_threaded():
            with clock("model"):
                scene = PlanningScene.from_observation(observation, self.options,
                                                       self.models.kinematics, rng)
            for batch in latent_batches(self.models.cvae, scene.cloud, scene.surface,
                                        self.budget, rng, clock, scene.screen):
                with clock("ik"):
                    seeds = scene.seeder.solve(batch.contacts, batch.normals)
                hits = np.flatnonzero(seeds.feasible.any(axis=1) != self.execute_rejected)
                if len(hits) == 0:
                    latents += len(batch)
                    n_seeds += seeds.q.shape[0] * seeds.q.shape[1]
                    reasons.update(seed_rejections(seeds))
                    continue
                b = int(hits[0])
                latents += b + 1
                n_seeds += (b + 1) * seeds.q.shape[1]
                extra = {"latents_tried": latents, "ik_seeds_tried": n_seeds,
                         "repeats": {"cvae": latents, "ik": latents}}
                with clock("certify"):
                    plan = kinematic_plan(scene, batch, seeds, b, int(seeds.order(b)[0]),
                                          self.name, extra)
                plan.metadata["timings"] = clock.report()
                return plan
        raise exhausted(self.name, latents, n_seeds, clock.elapsed(), self.budget, reasons)

    def _warm_up(self) -> None:
        """One small plan on a synthetic box, untimed (:mod:`dexgrasp_agents.planners.warm_up`)."""
        self._warm = True
        warm_up_planner(self, lambda: self.plan(warm_up_observation(), np.random.default_rng(0)),
                        budget=WARM_UP_BUDGET)

__all__ = ["CVAEKinematicsPlanner", "seed_rejections"]
