"""A batched Levenberg-Marquardt pass on the upper level's constraint violations (penalty form).

For every seed at once: the residual is the violation ``r = max(0, AIM - g(q))`` of the rows of
:class:`~dexgrasp_agents.planners.bilevel.constraints.RowModel` (mm and mN), its Jacobian the rows'
Jacobian where they are violated. Each iteration solves ``(Jr^T Jr + lam I) dx = -Jr^T r`` per
seed (x: q in the SQP's variable scaling; ``AIM`` = 0.02 mm or mN aims a little inside, so
that the steps land on ``g >= 0`` rather than creep towards it), clips to the joint limits and keeps the step where
``|r|^2`` decreased (lam / 3), else discards it (lam x 4). A seed stops as soon as every row
holds; the batch stops when all have, or after ``iters`` iterations. One evaluation of the rows
per iteration for all active seeds (one FK pass, one distance query, one QP per seed), which is
what makes it cheaper per seed than one SQP solve each.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dexgrasp_agents.planners.bilevel.constraints import RowModel
from dexgrasp_agents.planners.bilevel.slsqp import VAR_SCALE

LAM0, LAM_MIN, LAM_MAX = 1e-2, 1e-9, 1e9
AIM = 0.02  # row units (mm, mN)


@dataclass(frozen=True)
class LMOutcome:
    """q (B, 22) at the end, feasible (B,) bool (every row holds), iterations (B,) run."""

    q: np.ndarray
    feasible: np.ndarray
    iterations: np.ndarray


def _violation(g: np.ndarray, jac: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Residual (B, m), its Jacobian in x (B, m, 22) and the cost |r|^2 (B,)."""
    active = g < AIM
    r = np.where(active, AIM - g, 0.0)
    jr = np.where(active[..., None], -jac, 0.0) * VAR_SCALE
    return r, jr, np.sum(r * r, axis=1)


def levenberg_marquardt(model: RowModel, q0: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                        iters: int) -> LMOutcome:
    """Run the pass from (B, 22) seeds within [lower, upper] (22,)."""
    q = np.clip(np.asarray(q0, dtype=np.float64), lower, upper)
    b = len(q)
    rows = model(q)
    r, jr, cost = _violation(rows.g, rows.jac)
    feasible = np.all(rows.g >= 0.0, axis=1)
    lam = np.full(b, LAM0)
    count = np.zeros(b, dtype=np.int64)
    eye = np.eye(q.shape[1])
    for _ in range(iters):
        act = np.flatnonzero(~feasible)
        if len(act) == 0:
            break
        jtj = np.einsum("bmi,bmj->bij", jr[act], jr[act])
        rhs = -np.einsum("bmi,bm->bi", jr[act], r[act])
        dx = np.linalg.solve(jtj + lam[act, None, None] * eye, rhs[..., None])[..., 0]
        trial = np.clip(q[act] + VAR_SCALE * dx, lower, upper)
        t_rows = model(trial)
        t_r, t_jr, t_cost = _violation(t_rows.g, t_rows.jac)
        better = t_cost < cost[act]
        keep = act[better]
        q[keep], r[keep], jr[keep], cost[keep] = trial[better], t_r[better], t_jr[better], t_cost[better]
        feasible[keep] = np.all(t_rows.g[better] >= 0.0, axis=1)
        lam[act] = np.clip(np.where(better, lam[act] / 3.0, lam[act] * 4.0), LAM_MIN, LAM_MAX)
        count[act] += 1
    return LMOutcome(q, feasible, count)


__all__ = ["LMOutcome", "levenberg_marquardt"]
