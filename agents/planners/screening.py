"""Screening CVAE placements before the refinement: reject the hopeless, refine the likeliest first.

The bilevel refinement costs 0.1-0.2 s a seed in its quick pass and seconds when its SQP fails,
and most latents it refines are rejected by the certificate afterwards. A
:class:`PlacementScreen` looks at every placement of a batch with cheap, exact checks on the
projected contacts ``P'`` (world frame, m) and outward normals ``n`` (ordered thumb, index,
middle), and on the batch's IK seeds:

- ``mu_ratio``: the smallest of ``ScreenConfig.mu_ratios`` at which ``(P', n)`` is
  wrench-feasible at ``ratio x closure_mu`` (the exact batched test
  :func:`~dexgrasp_env.grasp.feasibility.is_wrench_feasible`; ``closure_mu`` is the friction
  the certificate's ``wrench`` check grants, ``closure_margin x pyramid_mu``). A placement not
  feasible even at ``max_mu_ratio x closure_mu`` is rejected before its IK; the refinement moves contacts
  by millimetres to centimetres, so placements somewhat above ``closure_mu`` are kept;
- ``kinematic``: whether an IK seed of the placement passes every kinematic check of
  :class:`~dexgrasp_agents.planners.seeding.Seeds` (residual, limits, MuJoCo collisions, band),
  and its best residual; a placement whose best residual exceeds ``max_residual`` is rejected
  (the bilevel planner does not refine such seeds either);
- ``load``: the certificate's own load QP (every load case at the assumed mass, the friction
  pyramids and the finger torque limits at the best seed's pad Jacobians) on ``(P', n)``; used
  for the order only (the refinement often moves a placement into load feasibility).

The surviving placements are yielded best first (:meth:`ScreenResult.ranking`: load, kinematics,
friction), so a planner
that refines latent by latent and stops at the first certified plan refines the likeliest
first. The screen runs the batch's IK itself (one batched solve of the whole batch, skipped when
the wrench test rejects every placement) and primes the seeder with the survivors' seeds (:meth:`GraspSeeder.remember`), so
the planner's own ``seeder.solve`` of the yielded placements is not repeated.

:class:`~dexgrasp_agents.planners.context.PlanningScene` builds the screen when
``SceneOptions.screen`` is set, and a planner passes ``scene.screen`` to
:func:`~dexgrasp_agents.planners.sampling.latent_batches`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from dexgrasp_agents.planners.proposals import Proposals
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp.feasibility import is_wrench_feasible
from dexgrasp_env.validation import check_positive

@dataclass(frozen=True)
class ScreenConfig:
    """Thresholds of :class:`PlacementScreen` (SI units).

    Attributes:
        max_mu_ratio: reject a placement whose projected contacts are not wrench-feasible at
            this multiple (unitless) of the certificate's closure friction
            (``closure_margin x pyramid_mu``); how 3.0 was chosen: docs/planners.md, "Calibration
            notes".
        mu_ratios: the ratios ``mu_ratio`` is resolved to (ascending; the largest should be
            ``max_mu_ratio``).
        max_residual: reject a placement whose best IK seed ends farther than this (m) from its
            pad targets (the bilevel planner's default ``seed_max_residual``).
        load: run the load QP (a few ms a placement) for the order.
    """

    max_mu_ratio: float = 3.0
    mu_ratios: tuple[float, ...] = (0.5, 1.0, 1.5, 2.0, 3.0)
    max_residual: float = 0.01
    load: bool = True

    def __post_init__(self) -> None:
        check_positive("max_mu_ratio", self.max_mu_ratio)
        check_positive("max_residual", self.max_residual)
        r = tuple(float(x) for x in self.mu_ratios)
        if not r or list(r) != sorted(r) or r[0] <= 0 or r[-1] < self.max_mu_ratio:
            raise InvalidArgumentError(
                f"mu_ratios must be positive, ascending and reach max_mu_ratio={self.max_mu_ratio}; "
                f"got {self.mu_ratios}")


@dataclass(frozen=True)
class ScreenResult:
    """What the screen found for the B placements of one sampled batch.

    Attributes:
        mu_ratio: (B,) smallest ratio of ``mu_ratios`` at which the projected contacts are
            wrench-feasible at ``ratio x closure_mu`` (``inf``: not even at the largest).
        closure_mu: the certificate's closure friction (pyramid coefficient).
        kinematic: (B,) an IK seed passes every kinematic check (False where not solved).
        best_residual: (B,) the best seed's IK residual (m; ``inf`` where not solved).
        load: (B,) the load QP is feasible at the projected contacts (False where not run).
        passed: (B,) kept by the thresholds of :class:`ScreenConfig`.
    """

    mu_ratio: np.ndarray
    closure_mu: float
    kinematic: np.ndarray
    best_residual: np.ndarray
    load: np.ndarray
    passed: np.ndarray

    @property
    def closure(self) -> np.ndarray:
        """(B,) wrench-feasible at the certificate's closure friction."""
        return self.mu_ratio <= 1.0

    def ranking(self) -> np.ndarray:
        """Indices of the passed placements, likeliest to certify first: a feasible load QP,
        then a kinematically feasible seed, then the smallest ``mu_ratio`` (ties: the sampling
        order). Load first: the certificate's ``load`` check is what rejects most refined
        latents (docs/planners.md, "Calibration notes")."""
        idx = np.flatnonzero(self.passed)
        key = np.lexsort((idx, self.mu_ratio[idx], ~self.kinematic[idx], ~self.load[idx]))
        return idx[key]


def mu_ratio_batch(points: np.ndarray, normals: np.ndarray, closure_mu: float,
                   ratios: tuple[float, ...]) -> np.ndarray:
    """(B,) the smallest of ``ratios`` (ascending) at which each triplet of ``points`` (B, 3, 3)
    m with outward unit ``normals`` (B, 3, 3) is wrench-feasible at ``ratio x closure_mu``
    (exact test; feasibility only grows with friction); ``inf`` where not even at the largest.
    One batched exact test per ratio."""
    p, n = np.asarray(points, float), np.asarray(normals, float)
    if p.ndim != 3 or p.shape[1:] != (3, 3) or n.shape != p.shape:
        raise InvalidArgumentError(f"points and normals must be (B, 3, 3), got {p.shape}, {n.shape}")
    if list(ratios) != sorted(ratios) or not ratios or ratios[0] <= 0:
        raise InvalidArgumentError(f"ratios must be positive and ascending, got {ratios}")
    out = np.full(len(p), np.inf)
    todo = np.arange(len(p))
    for r in sorted(ratios, reverse=True):  # from the largest: what fails there is done
        if len(todo) == 0:
            break
        ok = is_wrench_feasible(p[todo], n[todo], float(r) * closure_mu)
        out[todo[ok]] = r
        todo = todo[ok]
    return out


class PlacementScreen:
    """The screen of one planning scene.

    Args:
        certifier: the scene's :class:`~dexgrasp_env.certificate.Certifier` (its closure
            friction, its load QP at the assumed mass).
        seeder: the scene's :class:`~dexgrasp_agents.planners.seeding.GraspSeeder`.
        config: the thresholds.
    """

    def __init__(self, certifier: Any, seeder: Any, config: ScreenConfig = ScreenConfig()) -> None:
        self.certifier, self.seeder, self.config = certifier, seeder, config
        cert = certifier.config
        self.closure_mu = float(cert.closure_margin * cert.pyramid_mu)
        self.rejected = 0  # placements rejected by this screen so far
        self.screened = 0  # placements screened so far

    def evaluate(self, batch: Proposals, clock: Any = None) -> tuple[ScreenResult, Any]:
        """The screen's findings on ``batch``, and (the rows the wrench test kept, the IK
        :class:`~dexgrasp_agents.planners.seeding.Seeds` of the whole batch; None when it kept none);
        ``clock`` (a :class:`~dexgrasp_agents.planners.context.StageClock`, optional) times the
        ``screen`` and ``ik`` stages."""
        cfg, b = self.config, len(batch)
        timed = clock if clock is not None else _no_clock
        with timed("screen"):
            ratio = mu_ratio_batch(batch.contacts, batch.normals, self.closure_mu, cfg.mu_ratios)
        rows = np.flatnonzero(ratio <= cfg.max_mu_ratio)
        kinematic, best = np.zeros(b, bool), np.full(b, np.inf)
        load = np.zeros(b, bool)
        seeds = None
        if len(rows):
            # the whole batch in one IK, as an unscreened planner solves it: the batched LM
            # couples its problems (a subset's solutions differ by up to 0.1 rad), and the
            # screen must not change the seeds it passes on
            with timed("ik"):
                seeds = self.seeder.solve(batch.contacts, batch.normals)
            kinematic[rows] = seeds.feasible[rows].any(axis=1)
            best[rows] = seeds.residual[rows].min(axis=1)
            if cfg.load:
                with timed("screen"):
                    for r in rows:
                        if best[r] <= cfg.max_residual:
                            q = seeds.q[r, int(seeds.order(int(r))[0])]
                            load[r] = self._load_feasible(q, batch.contacts[r], batch.normals[r])
        passed = (ratio <= cfg.max_mu_ratio) & (best <= cfg.max_residual)
        return ScreenResult(ratio, self.closure_mu, kinematic, best, load, passed), (rows, seeds)

    def select(self, batch: Proposals, clock: Any = None) -> Proposals:
        """The passed placements of ``batch``, best first, carrying the :class:`ScreenResult`
        (``Proposals.screen``), the number sampled and their indices in the sampled batch; the
        seeder is primed with their IK seeds. May be empty."""
        result, (rows, seeds) = self.evaluate(batch, clock)
        keep = result.ranking()
        self.screened += len(batch)
        self.rejected += len(batch) - len(keep)
        out = batch.subset(keep, screen=result)
        if len(keep) and seeds is not None:
            self.seeder.remember(out.contacts, out.normals, seeds.subset(keep))
        return out

    def _load_feasible(self, q: np.ndarray, points: np.ndarray, normals: np.ndarray) -> bool:
        # the certificate's own load QP (the call its ``prepare`` makes)
        return bool(self.certifier.load(q, points, normals).feasible)


class _NoClock:
    def __call__(self, stage: str):
        from contextlib import nullcontext

        return nullcontext()


_no_clock = _NoClock()
__all__ = ["PlacementScreen", "ScreenConfig", "ScreenResult", "mu_ratio_batch"]
