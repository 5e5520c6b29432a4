"""A batched Levenberg-Marquardt pass on the upper level's constraint violations (penalty form).

For every seed at once: the residual is the violation ``r = max(0, AIM - g(q))`` of the rows of
:class:`~dexgrasp_agents.planners.bilevel.constraints.RowModel` (mm and mN), its Jacobian the rows'
Jacobian where they are violated. Each iteration solves ``(Jr^T Jr + lam I) dx = -Jr^T r`` per
seed (x: q in the SQP's variable scaling; ``AIM`` = 0.02 mm or mN aims a little inside, so
that the steps land on ``g >= 0`` rather than creep towards it), clips to the joint limits and
keeps the step where ``|r|^2`` decreased, else discards it. The damping is relative, ``lam = nu
max diag(Jr^T Jr)`` with ``nu`` from ``NU0`` (``nu / 3`` after a kept step, ``nu x 10`` after a
discarded one): the rows' scale changes by orders of magnitude between seeds (mm rows, the
wrench row in mN), and a fixed ``lam`` (0.01, x 4 on a discard) spent 6-11 discarded steps
on a third of the seeds it solved. Measured on 228 IK seeds of 10 objects' first batches:
63 -> 94 made feasible in 20 iterations, 37 -> 78 in 10, at the same cost per iteration. A seed stops as soon as every row
holds; the batch stops when all have, or after ``iters`` iterations. One evaluation of the rows
per iteration for all active seeds (one FK pass, one distance query, one QP per seed), which is
what makes it cheaper per seed than one SQP solve each.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dexgrasp_agents.planners.bilevel.constraints import RowModel
from dexgrasp_agents.planners.bilevel.slsqp import VAR_SCALE

NU0, NU_MIN, NU_MAX, NU_UP, NU_DOWN = 1e-3, 1e-12, 1e6, 10.0, 3.0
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
    nu = np.full(b, NU0)
    count = np.zeros(b, dtype=np.int64)
    eye = np.eye(q.shape[1])
    for _ in range(iters):
        act = np.flatnonzero(~feasible)
        if len(act) == 0:
            break
        jtj = np.einsum("bmi,bmj->bij", jr[act], jr[act])
        rhs = -np.einsum("bmi,bm->bi", jr[act], r[act])
        lam = nu[act] * np.maximum(jtj.diagonal(axis1=1, axis2=2).max(axis=1), 1e-12)
        dx = np.linalg.solve(jtj + lam[:, None, None] * eye, rhs[..., None])[..., 0]
        trial = np.clip(q[act] + VAR_SCALE * dx, lower, upper)
        t_rows = model(trial)
        t_r, t_jr, t_cost = _violation(t_rows.g, t_rows.jac)
        better = t_cost < cost[act]
        keep = act[better]
        q[keep], r[keep], jr[keep], cost[keep] = trial[better], t_r[better], t_jr[better], t_cost[better]
        feasible[keep] = np.all(t_rows.g[better] >= 0.0, axis=1)
        nu[act] = np.clip(np.where(better, nu[act] / NU_DOWN, nu[act] * NU_UP), NU_MIN, NU_MAX)
        count[act] += 1
    return LMOutcome(q, feasible, count)


__all__ = ["LMOutcome", "levenberg_marquardt"]
