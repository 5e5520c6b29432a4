"""The paper's planner (Sec. 3.3): CVAE -> projection -> IK seeds -> bilevel refinement -> certificate.

Per batch of latents (:mod:`dexgrasp_agents.planners.sampling`, screened by
:mod:`dexgrasp_agents.planners.screening`): six IK seeds per projected placement in one batch
(:mod:`dexgrasp_agents.planners.seeding`); the best ``seeds_per_latent`` seeds within
``seed_max_residual`` get the quick refinement pass latent by latent
(:func:`~dexgrasp_agents.planners.bilevel.refine.refine_batch`: the LM cascade and
``quick_sqp_iters`` SQP iterations), each success certified by the
:class:`~dexgrasp_env.certificate.Certifier` on the same model, then the full SQP on the
``probes`` seeds left infeasible nearest to feasible; once the latents (or ``quick_share`` of
the time) are spent, on all the rest, nearest first. The first certified plan is returned;
``InfeasibleError`` (with its rejection counts) when the budget runs out. ``plan.metadata``:
latents and IK seeds tried, stage times, the model source and mass, the before/after contacts
(Fig. 2c-d). With ``execute_rejected=True``, ``plan`` returns the first rejected plan instead:
where a refinement that failed stopped (``metadata["refined"]`` False: the paper's "reported
infeasible by BO") or a refined plan the certificate rejected (True).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from dexgrasp_agents.planners.bilevel.attempts import (Attempts, Pending, best_seeds, certify_refined,
                                                       take_nearest, unrefined)
from dexgrasp_agents.planners.bilevel.config import RefineConfig, planner_refine_config
from dexgrasp_agents.planners.bilevel.load_level import LoadCases
from dexgrasp_agents.planners.bilevel.refine import refine_batch
from dexgrasp_agents.planners.context import (Models, PlanningScene, SceneOptions, StageClock,
                                              scene_options, single_threaded)
from dexgrasp_agents.planners.sampling import LatentBudget, exhausted, latent_batches
from dexgrasp_agents.planners.seeding import SeedConfig
from dexgrasp_agents.planners.warm_up import warm_up_observation, warm_up_planner
from dexgrasp_env.errors import SolverError, unknown_name
from dexgrasp_env.plan import GraspPlan
from dexgrasp_env.validation import check_positive


LOAD_ROW = ("off", "always")
BILEVEL_SEEDS = SeedConfig(ik_iters=15)


class BilevelPlanner:
    """CVAE + IK + bilevel refinement + certificate, rejection sampling over latents.

    Args (the measurements behind each default: docs/planners.md, "The bilevel planner's
    defaults"):
        options: scene modelling; default ``SceneOptions(seeds=BILEVEL_SEEDS, **scene)``: IK
            seeds from 15 LM iterations (the refinement finishes what they leave).
        budget: latents per batch, latents and seconds at most.
        refine_config: the refinement's settings; default
            :func:`~dexgrasp_agents.planners.bilevel.config.planner_refine_config` of
            ``options.certificate``.
        seeds_per_latent: IK seeds refined per placement (best first).
        seed_max_residual: IK seeds farther than this (m) from their targets are not refined.
        keep_rejected: how many rejected plans :meth:`attempt` keeps (studies; a failed
            refinement kept is certified, and returned if the certificate holds).
        execute_rejected: ``plan`` returns the first rejected plan (by the refinement or by the
            certificate) instead of a certified one.
        quick_sqp_iters: SQP iterations of the quick first refinement pass after its LM pass
            (0: the LM pass alone; the final pass then starts from the IK seeds).
        quick_share: fraction of ``budget.max_seconds`` after which no new batch of latents
            starts and the full SQP pass begins (>= 1: every latent gets its quick pass first).
        probes: after each batch the quick pass certified nothing of, the full SQP on this many
            seeds left infeasible so far, nearest to feasible first (0: none before the end).
        load_row: ``"always"`` refines every seed with the ``load`` row at the certificate's
            analytic load cases (``LoadCases.from_certifier``: the design payload); ``"off"``
            (default) never (the simulated capacity decides, docs/planners.md).
        cvae_path: CVAE checkpoint (None: the shipped one).
        warm_up: plan once on a synthetic box before the first plan (untimed, discarded), so
            that compilation does not eat its budget (:mod:`~dexgrasp_agents.planners.warm_up`).
        refine: False skips the bilevel refinement (each IK seed goes straight to the
            certificate; the resampling stays): the ablation that measures what the refinement
            contributes (``make_planner("bilevel_unrefined")``).
        capacity_goal: with the object's mass unknown, a certified plan whose simulated
            capacity reaches this (kg; None: the certificate's top payload level) ends the
            search; weaker certified plans are kept, and the strongest is returned once
            ``capacity_patience`` s have passed since the first (or the budget ends). With a
            stated mass the first certified plan (it holds that mass) is returned. 3 s was
            chosen on the development set (docs/planners.md: 58/72 against 56/72 at 1 s, and
            52 of 68 certified plans reaching the true mass against 42 of 67).
    """

    name = "bilevel"

    def __init__(self, options: SceneOptions | None = None, budget: LatentBudget | None = None,
                 refine_config: RefineConfig | None = None, *, seeds_per_latent: int = 2,
                 seed_max_residual: float = 0.01, keep_rejected: int = 0,
                 execute_rejected: bool = False, quick_sqp_iters: int = 0, quick_share: float = 0.5,
                 load_row: str = "off", probes: int = 0,
                 cvae_path: str | None = None, warm_up: bool = True,
                 capacity_goal: float | None = None, capacity_patience: float = 3.0,
                 refine: bool = True, **scene: Any) -> None:
        self.options = scene_options(options, {"seeds": BILEVEL_SEEDS}, scene)
        self.budget = budget or LatentBudget()
        self.refine_config = refine_config or planner_refine_config(self.options.certificate,
                                                                    self.options.hand)
        check_positive("seeds_per_latent", seeds_per_latent, integer=True)
        check_positive("seed_max_residual", seed_max_residual)
        self.seeds_per_latent, self.seed_max_residual = int(seeds_per_latent), float(seed_max_residual)
        self.execute_rejected = bool(execute_rejected)
        self.quick_sqp_iters = int(check_positive("quick_sqp_iters", quick_sqp_iters, integer=True,
                                                  allow_zero=True))
        self.quick_share = float(check_positive("quick_share", quick_share))
        self.probes = int(check_positive("probes", probes, integer=True, allow_zero=True))
        if load_row not in LOAD_ROW:
            raise unknown_name("load_row", load_row, LOAD_ROW)
        self.load_row = load_row
        self.keep_rejected = max(int(keep_rejected), int(self.execute_rejected))
        self.models = Models(cvae_path, self.options.hand)
        self.capacity_goal = None if capacity_goal is None else float(check_positive("capacity_goal", capacity_goal))
        self.capacity_patience = float(check_positive("capacity_patience", capacity_patience, allow_zero=True))
        self._goal: float | None = None
        self.refine = bool(refine)
        if not self.refine:
            self.name = "bilevel_unrefined"
        self._spheres = None
        self.warm_up, self._warm = bool(warm_up), False

    def plan(self, observation: Mapping[str, np.ndarray], rng: np.random.Generator) -> GraspPlan:
        """The first certified plan for ``observation["point_cloud"]``; ``rng`` seeds the latents.

        Raises:
            InfeasibleError: no latent within the budget gave a certified plan.
        """
        out, clock = self.attempt(observation, rng)
        if self.execute_rejected and out.rejected:
            return out.rejected[0]
        if out.plan is None:
            raise exhausted(self.name, out.latents, out.seeds, clock.elapsed(), self.budget,
                            dict(out.reasons))
        return out.plan

    def attempt(self, observation: Mapping[str, np.ndarray],
                rng: np.random.Generator) -> tuple[Attempts, StageClock]:
        """Everything :meth:`plan` does, returning the certified plan (or None) and up to
        ``keep_rejected`` rejected plans (refined or not, each with its certificate).

        Breadth first: every batch of latents gets the quick pass (the LM cascade and
        ``quick_sqp_iters`` SQP iterations, certified latent by latent), then the full SQP on
        the ``probes`` seeds left infeasible so far that are nearest to feasible
        (``RefineResult.violation``); once the latents or ``quick_share`` of ``max_seconds``
        are spent, the full SQP on the rest, nearest first, until the time budget ends. A
        failing SQP solve costs seconds, a quick pass a tenth of one (docs/planners.md)."""
        out = Attempts()
        with single_threaded():
            kin, _ = self.models.kinematics, self.models.cvae  # loaded once per planner
            if self._spheres is None:
                from dexgrasp_agents.planners.bilevel.collision import hand_spheres

                self._spheres = hand_spheres(kin)
            if self.warm_up and not self._warm:
                self._warm_up()
            clock = StageClock()  # per-plan stages; the one-time loading above is not counted
            with clock("model"):
                scene = PlanningScene.from_observation(observation, self.options, kin, rng)
            self._goal = self._capacity_goal(scene)
            config = self.refine_config
            if self.load_row == "always":
                config = replace(config, load=LoadCases.from_certifier(scene.certifier))
            pending: list[Pending] = []
            found = False
            for batch in latent_batches(self.models.cvae, scene.cloud, scene.surface,
                                        self.budget, rng, clock, scene.screen):
                found = self._quick_batch(scene, batch, clock, out, pending, config)
                if not found and self.probes:
                    found = self._final_pass(scene, pending, clock, out, config, self.probes)
                if found or self._out_of_time(clock, out) or \
                        clock.elapsed() >= self.quick_share * self.budget.max_seconds:
                    break
            if not found and not self._out_of_time(clock, out):
                self._final_pass(scene, pending, clock, out, config)
        out.finish()
        out.record(clock)
        return out, clock

    def _capacity_goal(self, scene: PlanningScene) -> float | None:
        """The capacity (kg) that ends the search: None with a stated mass (every certified
        plan holds it), else ``capacity_goal`` or the certificate's top payload level."""
        if scene.certifier.mass is not None:
            return None
        levels = scene.certifier.config.payload_levels
        return float(levels[-1]) if self.capacity_goal is None else self.capacity_goal

    def _out_of_time(self, clock: StageClock, out: Attempts) -> bool:
        """The budget is spent, or the search for a stronger plan than ``out.best`` is over."""
        return clock.elapsed() >= min(self.budget.max_seconds, out.deadline)

    def _warm_up(self) -> None:
        self._warm = True
        warm_up_planner(self, lambda: self.attempt(warm_up_observation(), np.random.default_rng(0)),
                        keep_rejected=0)

    # --- the two passes -----------------------------------------------------------------------
    def _quick_batch(self, scene: PlanningScene, batch, clock: StageClock, out: Attempts,
                     pending: list[Pending], config: RefineConfig) -> bool:
        """IK seeds for the batch at once, then the quick pass latent by latent; True at the
        first certified plan. Seeds the quick pass left infeasible join ``pending``; latents the
        placement screen rejected before this batch count as tried (reason ``screened``)."""
        screened = batch.sampled - len(batch)
        out.latents += screened
        out.reasons["screened"] += screened
        with clock("ik"):
            seeds = scene.seeder.solve(batch.contacts, batch.normals)
        k_all = seeds.q.shape[1]
        pairs = best_seeds(seeds, self.seeds_per_latent, self.seed_max_residual)
        out.reasons["not_refined"] += len(batch) * k_all - len(pairs)
        quick = replace(config, max_iter=max(1, self.quick_sqp_iters))
        for b in range(len(batch)):
            items = [(k, seeds.q[b, k]) for bb, k in pairs if bb == b]
            if self._out_of_time(clock, out):
                self._count(out, b, k_all)
                return False
            if items:
                found, left = self._latent(scene, batch, seeds, b, items, quick, False, clock, out)
                pending.extend(Pending(res.violation, len(pending), batch, seeds, b, k,
                                       res.q if self.quick_sqp_iters else seeds.q[b, k])
                               for k, res in left)
                if found:
                    self._count(out, b + 1, k_all)
                    return True
        self._count(out, len(batch), k_all)
        return False

    def _final_pass(self, scene: PlanningScene, pending: list[Pending], clock: StageClock,
                    out: Attempts, config: RefineConfig, limit: int | None = None) -> bool:
        """The full SQP on ``limit`` (None: all) of the quick passes' infeasible seeds, nearest
        to feasible first, from where the quick pass ended (each leaves ``pending``), until one
        certifies (True) or the time budget ends."""
        for p in take_nearest(pending, limit):
            if self._out_of_time(clock, out):
                return False
            found, _ = self._latent(scene, p.batch, p.seeds, p.b, [(p.k, p.q)], config, True,
                                    clock, out)
            if found:
                return True
        return False

    def _count(self, out: Attempts, latents: int, k_all: int) -> None:
        out.latents, out.seeds = out.latents + latents, out.seeds + latents * k_all

    def _latent(self, scene: PlanningScene, batch, seeds, b: int, items: list, config: RefineConfig,
                final: bool, clock: StageClock, out: Attempts) -> tuple[bool, list]:
        """Refine (``config``) and certify the seeds ``items`` [(k, q0)] of placement ``b``:
        (True once one certifies (or, with ``execute_rejected``, once one is rejected), the
        [(k, RefineResult)] whose refinement failed in the quick pass, for the final pass)."""
        ks, q0s = [k for k, _ in items], np.stack([q for _, q in items])
        left: list = []
        with clock("refine"):
            try:
                results = refine_batch(q0s, scene.surface, scene.seeder.kin, config,
                                       table_height=self._table_height(), spheres=self._spheres,
                                       sqp=final or self.quick_sqp_iters > 0) if self.refine \
                    else [unrefined(q, batch, b) for q in q0s]
            except SolverError:  # a lower-level QP the solver could not finish: reject the seeds
                out.refined += len(ks)
                out.reasons["refine:solver_error"] += len(ks)
                return False, left
        for k, res in zip(ks, results):
            if self._out_of_time(clock, out):  # each certificate simulates: check between seeds
                break
            out.refined += 1
            if not res.success and not final:
                left.append((k, res))
                if len(out.rejected) >= self.keep_rejected:  # studies keep (or execute) it
                    continue
            if not res.success and len(out.rejected) >= self.keep_rejected:
                out.reasons["refine"] += 1  # a failed refinement is only certified for studies
                continue
            beat = out.best.certificate.capacity_kg if out.best is not None else None
            plan = self._certify(scene, batch, seeds, b, k, res, clock, beat)
            if plan.metadata.get("weaker"):
                out.reasons["weaker"] += 1
                continue
            if plan.certificate.certified:
                if out.offer(plan, self._goal, clock.elapsed(), self.capacity_patience):
                    return True, left
                continue
            out.reasons["refine" if not res.success else "certificate"] += 1
            out.reasons.update(f"certificate:{f}" for f in plan.certificate.failed)
            if len(out.rejected) < self.keep_rejected:
                out.rejected.append(plan)
                plan.metadata["timings"] = clock.report()
                if self.execute_rejected:
                    return True, left
        return False, left

    def _table_height(self) -> float:
        return 0.0 if self.options.table_height is None else float(self.options.table_height)

    def _certify(self, scene: PlanningScene, batch, seeds, b: int, k: int, res,
                 clock: StageClock, beat: float | None = None) -> GraspPlan:
        return certify_refined(scene, self.name, batch, seeds, b, k, res, clock, beat)


__all__ = ["BILEVEL_SEEDS", "LOAD_ROW", "Attempts", "BilevelPlanner"]
