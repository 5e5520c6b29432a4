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
(Fig. 2c-d). The method's settings are a :class:`~.settings.BilevelConfig`, the study knobs
(``quick_sqp_iters``, ``quick_share``, ``probes``, ``load_row``, rejected plans) a
:class:`~.settings.BilevelStudy`. With ``BilevelStudy(execute_rejected=True)``, ``plan`` returns
the first rejected plan instead:
where a refinement that failed stopped (``metadata["refined"]`` False: the paper's "reported
infeasible by BO") or a refined plan the certificate rejected (True).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from dexgrasp_agents.planners.bilevel.attempts import (Attempts, Pending, best_seeds, certify_refined,
                                                       take_nearest, unrefined)
from dexgrasp_agents.planners.bilevel.config import RefineConfig, planner_refine_config
from dexgrasp_agents.planners.bilevel.load_level import LoadCases
from dexgrasp_agents.planners.bilevel.refine import refine_batch
from dexgrasp_agents.planners.bilevel.settings import (CONFIG_FIELDS, LOAD_ROW, STUDY_FIELDS,
                                                       BilevelConfig, BilevelStudy)
from dexgrasp_agents.planners.context import (Models, PlanningScene, SceneOptions, StageClock,
                                              scene_options, single_threaded)
from dexgrasp_agents.planners.sampling import exhausted, latent_batches
from dexgrasp_agents.planners.seeding import SeedConfig
from dexgrasp_agents.planners.warm_up import WARM_UP_BUDGET, warm_up_observation, warm_up_planner
from dexgrasp_env.errors import InvalidArgumentError, SolverError
from dexgrasp_env.plan import GraspPlan

BILEVEL_SEEDS = SeedConfig(ik_iters=15)


class BilevelPlanner:
    """CVAE + IK + bilevel refinement + certificate, rejection sampling over latents.

    Args:
        options: scene modelling; default ``SceneOptions(seeds=BILEVEL_SEEDS, **scene)``: IK
            seeds from 15 LM iterations (the refinement finishes what they leave).
        config: the method's settings (:class:`~.settings.BilevelConfig`: budget, refinement,
            seeds per latent, capacity goal, ...); default ``BilevelConfig()``.
        study: study and diagnostic knobs (:class:`~.settings.BilevelStudy`: rejected plans
            kept or executed, the quick pass's schedule, the load row, probes); default
            ``BilevelStudy()``, the method's.
        timer: the clock (s) each plan's :class:`~dexgrasp_agents.planners.context.StageClock`
            reads, so its stage times and ``config.budget.max_seconds``: wall time by default;
            e.g. ``time.thread_time`` (CPU seconds) for a benchmark on a shared machine.
        scene: ``SceneOptions`` fields, when ``options`` is None.

    ``make_planner("bilevel", **kwargs)`` also takes every field of the two dataclasses as a
    flat keyword (:func:`~.settings.planner_arguments`).
    """

    name = "bilevel"

    def __init__(self, options: SceneOptions | None = None, config: BilevelConfig | None = None,
                 study: BilevelStudy | None = None, *,
                 timer: Callable[[], float] = time.perf_counter, **scene: Any) -> None:
        misplaced = [k for k in scene if k in CONFIG_FIELDS or k in STUDY_FIELDS]
        if misplaced:
            raise InvalidArgumentError(
                f"{misplaced[0]!r} is a setting of BilevelConfig or BilevelStudy, not of the scene: "
                f"pass config=BilevelConfig(...) / study=BilevelStudy(...), or the flat keyword to "
                f"make_planner('bilevel', ...)")
        self.options = scene_options(options, {"seeds": BILEVEL_SEEDS}, scene)
        config = BilevelConfig() if config is None else config
        study = BilevelStudy() if study is None else study
        for key, value, cls in (("config", config, BilevelConfig), ("study", study, BilevelStudy)):
            if not isinstance(value, cls):
                raise InvalidArgumentError(f"{key} must be a {cls.__name__}, got {type(value).__name__}")
        if not callable(timer):
            raise InvalidArgumentError(f"timer must be a callable returning seconds, got {timer!r}")
        refine_config = config.refine_config or planner_refine_config(self.options.certificate,
                                                                      self.options.hand)
        self.config, self.study = replace(config, refine_config=refine_config), study
        self.timer = timer
        self.models = Models(config.cvae_path, self.options.hand)
        self._goal: float | None = None
        if not config.refine:
            self.name = "bilevel_unrefined"
        self._spheres = None
        self._warm = False

    @property
    def refine_config(self) -> RefineConfig:
        """The refinement's settings (``config.refine_config``, resolved)."""
        assert self.config.refine_config is not None
        return self.config.refine_config

    def plan(self, observation: Mapping[str, np.ndarray], rng: np.random.Generator) -> GraspPlan:
        """The first certified plan for ``observation["point_cloud"]``; ``rng`` seeds the latents.

        Raises:
            InfeasibleError: no latent within the budget gave a certified plan.
        """
        out, clock = self.attempt(observation, rng)
        if self.study.execute_rejected and out.rejected:
            return out.rejected[0]
        if out.plan is None:
            raise exhausted(self.name, out.latents, out.seeds, clock.elapsed(), self.config.budget,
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
            if self.config.warm_up and not self._warm:
                self._warm_up()
            clock = StageClock(self.timer)  # per-plan stages; the one-time loading above is not counted
            with clock("model"):
                scene = PlanningScene.from_observation(observation, self.options, kin, rng)
            self._goal = self._capacity_goal(scene)
            config = self.refine_config
            if self.study.load_row == "always":
                config = replace(config, load=LoadCases.from_certifier(scene.certifier))
            pending: list[Pending] = []
            found = False
            for batch in latent_batches(self.models.cvae, scene.cloud, scene.surface,
                                        self.config.budget, rng, clock, scene.screen):
                found = self._quick_batch(scene, batch, clock, out, pending, config)
                if not found and self.study.probes:
                    found = self._final_pass(scene, pending, clock, out, config, self.study.probes)
                if found or self._out_of_time(clock, out) or \
                        clock.elapsed() >= self.study.quick_share * self.config.budget.max_seconds:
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
        goal = self.config.capacity_goal
        return float(levels[-1]) if goal is None else float(goal)

    def _out_of_time(self, clock: StageClock, out: Attempts) -> bool:
        """The budget is spent, or the search for a stronger plan than ``out.best`` is over."""
        return clock.elapsed() >= min(self.config.budget.max_seconds, out.deadline)

    def _warm_up(self) -> None:
        self._warm = True
        warm_up_planner(self, lambda: self.attempt(warm_up_observation(), np.random.default_rng(0)),
                        config=replace(self.config, budget=WARM_UP_BUDGET),
                        study=replace(self.study, keep_rejected=0, execute_rejected=False))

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
        pairs = best_seeds(seeds, self.config.seeds_per_latent, self.config.seed_max_residual)
        out.reasons["not_refined"] += len(batch) * k_all - len(pairs)
        quick = replace(config, max_iter=max(1, self.study.quick_sqp_iters))
        for b in range(len(batch)):
            items = [(k, seeds.q[b, k]) for bb, k in pairs if bb == b]
            if self._out_of_time(clock, out):
                self._count(out, b, k_all)
                return False
            if items:
                found, left = self._latent(scene, batch, seeds, b, items, quick, False, clock, out)
                pending.extend(Pending(res.violation, len(pending), batch, seeds, b, k,
                                       res.q if self.study.quick_sqp_iters else seeds.q[b, k])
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
                                       sqp=final or self.study.quick_sqp_iters > 0) if self.config.refine \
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
                if len(out.rejected) >= self.study.kept:  # studies keep (or execute) it
                    continue
            if not res.success and len(out.rejected) >= self.study.kept:
                out.reasons["refine"] += 1  # a failed refinement is only certified for studies
                continue
            beat = out.best.certificate.capacity_kg if out.best is not None else None
            plan = self._certify(scene, batch, seeds, b, k, res, clock, beat)
            if plan.metadata.get("weaker"):
                out.reasons["weaker"] += 1
                continue
            if plan.certificate.certified:
                drawn = out.latents + (0 if final else b + 1)  # a quick batch counts its latents at its end
                if out.offer(plan, self._goal, clock.elapsed(), self.config.capacity_patience, drawn):
                    return True, left
                continue
            out.reasons["refine" if not res.success else "certificate"] += 1
            out.reasons.update(f"certificate:{f}" for f in plan.certificate.failed)
            if len(out.rejected) < self.study.kept:
                out.rejected.append(plan)
                plan.metadata["timings"] = clock.report()
                if self.study.execute_rejected:
                    return True, left
        return False, left

    def _table_height(self) -> float:
        return 0.0 if self.options.table_height is None else float(self.options.table_height)

    def _certify(self, scene: PlanningScene, batch, seeds, b: int, k: int, res,
                 clock: StageClock, beat: float | None = None) -> GraspPlan:
        return certify_refined(scene, self.name, batch, seeds, b, k, res, clock, beat)


__all__ = ["BILEVEL_SEEDS", "LOAD_ROW", "Attempts", "BilevelConfig", "BilevelPlanner", "BilevelStudy"]
