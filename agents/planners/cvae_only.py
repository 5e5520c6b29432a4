"""The paper's "CVAE only" ablation: collision-free IK towards the CVAE's placement, no dynamics.

One CVAE sample per plan; its points are projected onto the observed model (for the pad normals
and targets) and solved by IK with six wrist orientations (:mod:`dexgrasp_agents.planners.seeding`);
the solution that is collision-free (MuJoCo, hand vs model and table) with the smallest IK
residual is returned, else the smallest residual. No band, wrench or load check, no rejection:
the certificate of the plan as returned (zero forces, so the executor's default squeeze) is
attached and ``certified`` is generally false. ``certificate.signed_distances`` are the pads'
signed distances to the observed model (the certifier leaves them unset).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from dexgrasp_agents.planners.context import (Models, PlanningScene, SceneOptions, StageClock,
                                              scene_options, single_threaded)
from dexgrasp_agents.planners.proposals import propose, torch_generator
from dexgrasp_env.plan import GraspPlan


def kinematic_plan(scene: PlanningScene, proposals, seeds, b: int, k: int, name: str,
                   extra: dict[str, Any]) -> GraspPlan:
    """The plan of placement ``b``, seed ``k``, with the certificate of the plan as given and
    metadata (pad signed distances on the model, the seed's checks, ``extra``)."""
    q = seeds.q[b, k]
    plan = GraspPlan(q=q, contacts=proposals.contacts[b], normals=proposals.normals[b], planner=name)
    sd = scene.pad_signed_distances(q)
    meta = {**scene.describe(), **extra,
            "ik_residual": float(seeds.residual[b, k]),
            "kinematic_feasible": bool(seeds.feasible[b, k]),
            "collision_free": bool(seeds.collision_free[b, k]),
            "cvae_points": proposals.raw[b].tolist()}
    cert = replace(scene.certifier.certify(plan, simulate=False),
                   signed_distances=tuple(float(d) for d in sd))
    return replace(plan, certificate=cert, metadata=meta)


class CVAEOnlyPlanner:
    """CVAE + projection + collision-free IK (the paper's "CVAE only").

    Args:
        options: scene modelling (model source, density, IK seeding, certificate).
        cvae_path: CVAE checkpoint (None: the shipped one).
        timer: the clock (s) each plan's stage times read (wall time by default;
            :class:`~dexgrasp_agents.planners.context.StageClock`).
    """

    name = "cvae_only"

    def __init__(self, options: SceneOptions | None = None, *, cvae_path: str | None = None,
                 timer: Callable[[], float] = time.perf_counter, **scene: Any) -> None:
        self.options = scene_options(options, {}, scene)
        self.models = Models(cvae_path, self.options.hand)
        self.timer = timer

    def plan(self, observation: Mapping[str, np.ndarray], rng: np.random.Generator) -> GraspPlan:
        """Plan from ``observation["point_cloud"]`` (N, 3) world (m); ``rng`` seeds the latent."""
        clock = StageClock(self.timer)
        with single_threaded():
            with clock("model"):
                scene = PlanningScene.from_observation(observation, self.options,
                                                       self.models.kinematics, rng)
            with clock("cvae"):
                proposals = propose(self.models.cvae, scene.cloud, scene.surface, 1,
                                    torch_generator(rng))
            with clock("ik"):
                seeds = scene.seeder.solve(proposals.contacts, proposals.normals)
            key = np.lexsort((seeds.residual[0], ~seeds.collision_free[0]))
            extra = {"latents_tried": 1, "ik_seeds_tried": int(seeds.q.shape[1]),
                     "repeats": {"cvae": 1, "ik": 1}}
            with clock("certify"):
                plan = kinematic_plan(scene, proposals, seeds, 0, int(key[0]), self.name, extra)
        plan.metadata["timings"] = clock.report()
        return plan


__all__ = ["CVAEOnlyPlanner", "kinematic_plan"]
