"""The upper level solved by SNOPT through pydrake (the paper's solver; optional extra ``snopt``).

The same variables, scaling, objective and rows as :mod:`~dexgrasp_agents.planners.bilevel.slsqp`,
posed as a drake ``MathematicalProgram``: one vector constraint ``0 <= g(x)`` evaluated in numpy and
returned to drake as AutoDiff values carrying the exact Jacobian, the joint limits as bounds.
pydrake is not a dependency of the project: without it, ``solver="snopt"`` raises a
:class:`~dexgrasp_env.errors.SolverError` naming the extra.
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.errors import SolverError
from dexgrasp_agents.planners.bilevel.constraints import RowModel
from dexgrasp_agents.planners.bilevel.slsqp import VAR_SCALE, CachedRows, SolveOutcome

MISSING = ("solver='snopt' needs pydrake, which is not installed: install the optional extra "
           "'snopt' (pip install drake); or use solver='slsqp'")


def _pydrake():
    try:
        from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff
        from pydrake.solvers import MathematicalProgram, SnoptSolver
    except ImportError as exc:
        raise SolverError(MISSING) from exc
    return ExtractGradient, ExtractValue, InitializeAutoDiff, MathematicalProgram, SnoptSolver


def solve_snopt(model: RowModel, q0: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                max_iter: int, objective_weight: float) -> SolveOutcome:
    """SNOPT from ``q0`` (22,) within [lower, upper] (22,) on ``model``'s rows (major iterations
    limited to ``max_iter``)."""
    grad_of, value_of, autodiff, Program, Snopt = _pydrake()
    solver = Snopt()
    if not solver.available():
        raise SolverError("pydrake imports but SnoptSolver is not available in this build; "
                          + MISSING)
    rows = CachedRows(model)
    x0 = np.clip(q0, lower, upper) / VAR_SCALE
    prog = Program()
    x = prog.NewContinuousVariables(len(x0), "x")

    def constraint(x_ad):
        xv = np.asarray(value_of(x_ad), dtype=np.float64).ravel()
        r = rows(xv)
        if x_ad.dtype == float:
            return r.g[0]
        return autodiff(r.g[0], (r.jac[0] * VAR_SCALE) @ grad_of(x_ad))

    prog.AddConstraint(constraint, lb=np.zeros(model.n_rows), ub=np.full(model.n_rows, np.inf),
                       vars=x, description="refinement rows")
    prog.AddBoundingBoxConstraint(lower / VAR_SCALE, upper / VAR_SCALE, x)
    if objective_weight > 0:
        prog.AddQuadraticErrorCost(objective_weight * np.eye(len(x0)), x0, x)
    prog.SetInitialGuess(x, x0)
    prog.SetSolverOption(solver.solver_id(), "Major iterations limit", int(max_iter))
    prog.SetSolverOption(solver.solver_id(), "Major feasibility tolerance", 1e-6)
    result = solver.Solve(prog)
    info = result.get_solver_details().info
    q = VAR_SCALE * np.clip(result.GetSolution(x), lower / VAR_SCALE, upper / VAR_SCALE)
    return SolveOutcome(q, rows.count, f"SNOPT: info {info} ({result.get_solution_result()})",
                        rows.count)


__all__ = ["MISSING", "solve_snopt"]
