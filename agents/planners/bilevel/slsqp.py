"""The upper level solved by scipy's SLSQP (and the scaling every solver shares).

Variables ``x = q / VAR_SCALE``: the wrist translation in decimetres, angles in radians, so that a
unit step moves a pad by a comparable distance whichever joint takes it. Objective: the light
``w |x - x0|^2 / 2``. Constraints: the rows of :class:`~dexgrasp_agents.planners.bilevel.
constraints.RowModel` (``g >= 0``), bounds: the joint limits. The solve stops at the first
iterate (or line-search trial) that meets every row: the objective only picks among feasible
points, and SQP solvers otherwise spend most of their iterations polishing it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from dexgrasp_agents.planners.bilevel.constraints import RowModel, Rows

VAR_SCALE = np.array([0.1] * 3 + [1.0] * 19)  # q = VAR_SCALE * x


@dataclass(frozen=True)
class SolveOutcome:
    """A solver's answer: q (22,), iterations, its message, evaluations of the rows."""

    q: np.ndarray
    iterations: int
    message: str
    evaluations: int


class _Feasible(Exception):
    def __init__(self, x: np.ndarray) -> None:
        super().__init__("feasible")
        self.x = x


class CachedRows:
    """The rows at the last x (SLSQP asks for values and Jacobians separately)."""

    def __init__(self, model: RowModel) -> None:
        self.model, self.x, self.rows, self.count = model, None, None, 0

    def __call__(self, x: np.ndarray) -> Rows:
        if self.x is None or not np.array_equal(x, self.x):
            self.x, self.rows = x.copy(), self.model((VAR_SCALE * x)[None])
            self.count += 1
        return self.rows


def solve_slsqp(model: RowModel, q0: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                max_iter: int, objective_weight: float) -> SolveOutcome:
    """SLSQP from ``q0`` (22,) within [lower, upper] (22,) on ``model``'s rows."""
    rows = CachedRows(model)
    x0 = np.clip(q0, lower, upper) / VAR_SCALE
    w = objective_weight

    def fun(x: np.ndarray) -> tuple[float, np.ndarray]:
        d = x - x0
        return 0.5 * w * float(d @ d), w * d

    def cons(x: np.ndarray) -> np.ndarray:
        g = rows(x).g[0]
        if bool(np.all(g >= 0.0)):
            raise _Feasible(x.copy())
        return g

    def cons_jac(x: np.ndarray) -> np.ndarray:
        return rows(x).jac[0] * VAR_SCALE

    bounds = list(zip(lower / VAR_SCALE, upper / VAR_SCALE))
    steps: list[int] = []
    try:
        res = minimize(fun, x0, jac=True, method="SLSQP", bounds=bounds,
                       constraints=[{"type": "ineq", "fun": cons, "jac": cons_jac}],
                       callback=lambda *_: steps.append(1),
                       options={"maxiter": max_iter, "ftol": 1e-10})
    except _Feasible as stop:
        return SolveOutcome(VAR_SCALE * stop.x, len(steps) + 1, "SLSQP: feasible iterate found",
                            rows.count)
    x = np.clip(res.x, lower / VAR_SCALE, upper / VAR_SCALE)
    return SolveOutcome(VAR_SCALE * x, int(res.nit), f"SLSQP: {res.message}", rows.count)


__all__ = ["VAR_SCALE", "CachedRows", "SolveOutcome", "solve_slsqp"]
