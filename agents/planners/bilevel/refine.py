"""The paper's bilevel refinement (Sec. 3.3, Eqs. 4-6): from a seed q0, find q with

* each grasping pad's signed distance in the band [d_min, d_max] (Eq. 5),
* no other hand geom in the object, no hand geom in the table, no two fingers overlapping
  (spheres, see :mod:`~dexgrasp_agents.planners.bilevel.collision`), q within the joint limits,
* the lower-level wrench residual J(q) <= tol (Eq. 6), J the QP at the pads' contact points
  (closest surface points) and the surface normals there, both following q,
* with ``RefineConfig.load``: the load capacity C(q) >= 1 + ``load_margin`` (the certificate's
  load cases carried inside the pyramids and the finger torque limits, see
  :mod:`~dexgrasp_agents.planners.bilevel.load_level`),

with exact gradients (FK Jacobians, the surface's closest-point and normal Jacobians, the
envelope theorem or cvxpylayers for J). :func:`refine` runs the SQP solver (SLSQP, or SNOPT with
the ``snopt`` extra) in two phases, the geometric rows first, then all rows, each on the rows of
the spheres near the hand's configuration (``RefineConfig.prune_reach``); the answer is judged on
every row. :func:`refine_batch` first runs a batched Levenberg-Marquardt pass over all seeds and
the SQP solve (from their seeds) only on the seeds it leaves infeasible.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.kinematics import HandKinematics
from dexgrasp_agents.planners.bilevel.collision import HandSpheres, cross_pairs, hand_spheres
from dexgrasp_agents.planners.bilevel.config import RefineConfig, RefineResult
from dexgrasp_agents.planners.bilevel.constraints import GEOM_SCALE, RowModel, Rows, RowSettings
from dexgrasp_agents.planners.bilevel.lm import levenberg_marquardt
from dexgrasp_agents.planners.bilevel.slsqp import SolveOutcome, solve_slsqp
from dexgrasp_agents.planners.bilevel.snopt import solve_snopt
from dexgrasp_agents.planners.bilevel.surface import MeshSurface


def row_models(surface: MeshSurface, kinematics: HandKinematics, config: RefineConfig,
               table_height: float, spheres: HandSpheres | None = None
               ) -> tuple[RowModel, RowModel]:
    """(the solver's rows, tightened by ``inner_margin``; the rows ``success`` is judged on,
    untightened and with the exact daqp lower level whichever ``lower_level`` the solver uses:
    cvxpylayers' conic solve leaves J ~ 1e-10 N^2 where it is 0)."""
    spheres = hand_spheres(kinematics) if spheres is None else spheres
    lo, hi = config.band
    m = config.inner_margin

    def settings(shrink: float, lower: str) -> RowSettings:
        return RowSettings(band=(lo + shrink, hi - shrink), clearance=config.clearance + shrink,
                           tol=config.tol, pyramid_mu=config.pyramid_mu, f_min=config.f_min,
                           lower_level=lower, table_height=float(table_height),
                           contact=config.contact,
                           self_clearance=config.self_clearance + shrink,
                           load=config.load, load_target=1.0 + config.load_margin)

    pairs = cross_pairs(spheres)
    return (RowModel(surface, kinematics, settings(m, config.lower_level), spheres, pairs),
            RowModel(surface, kinematics, settings(0.0, "envelope"), spheres, pairs))


def judge(rows: Rows, model: RowModel, config: RefineConfig) -> tuple[bool, str]:
    """Whether ``model``'s (untightened) rows of one configuration hold within
    ``feasibility_tol``, and what fails if not."""
    ftol, (lo, hi), g = config.feasibility_tol, config.band, rows.g[0] / GEOM_SCALE
    sl, pad = model.slices(), model.spheres.pad
    d = rows.pad_distance[0]
    fails = []
    if np.any(d < lo - ftol) or np.any(d > hi + ftol):
        fails.append(f"pad signed distances {np.round(d * 1e3, 2).tolist()} mm outside the band "
                     f"[{lo * 1e3:.1f}, {hi * 1e3:.1f}] mm")
    obj, tab = g[sl["object"]], g[sl["table"]]
    for what, values in (("a hand sphere is inside the object's clearance margin", obj[~pad]),
                         ("a pad capsule reaches deeper than d_min", obj[pad]),
                         ("a hand sphere is inside the table's clearance margin", tab),
                         ("two fingers' spheres overlap", g[sl["self"]])):
        if len(values) and values.min() < -ftol:
            fails.append(f"{what} by {-values.min() * 1e3:.2f} mm")
    if rows.j[0] > config.tol * (1.0 + ftol):
        fails.append(f"wrench residual J = {rows.j[0]:.3g} N^2 above tol {config.tol:.3g}")
    if model.settings.load is not None and model.settings.wrench:
        target = model.settings.load_target
        if not rows.load[0] >= target - ftol:  # NaN fails too
            fails.append(f"load capacity C = {rows.load[0]:.3f} below {target:.3f} of the load cases")
    return not fails, "; ".join(fails)


def result_of(q: np.ndarray, outcome: SolveOutcome, judge_model: RowModel, config: RefineConfig,
              seconds: float) -> RefineResult:
    """A :class:`RefineResult` for the final ``q`` (22,), judged on the untightened rows."""
    rows = judge_model(q[None], jacobian=False)
    ok, why = judge(rows, judge_model, config)
    message = outcome.message if ok else f"{outcome.message}; infeasible: {why}"
    return RefineResult(q=q.copy(), success=ok, residual=float(rows.j[0]),
                        signed_distances=rows.pad_distance[0].copy(),
                        min_clearance=float(rows.clearance[0]), iterations=outcome.iterations,
                        seconds=seconds, message=message, points=rows.points[0].copy(),
                        normals=rows.normals[0].copy(),
                        violation=float(max(0.0, -rows.g[0].min())), load=float(rows.load[0]))


def _solve(model: RowModel, q0: np.ndarray, lower: np.ndarray, upper: np.ndarray,
           config: RefineConfig) -> SolveOutcome:
    if config.solver == "snopt":
        return solve_snopt(model, q0, lower, upper, config.max_iter, config.objective_weight)
    return solve_slsqp(model, q0, lower, upper, config.max_iter, config.objective_weight)


def _limits(kinematics: HandKinematics) -> tuple[np.ndarray, np.ndarray]:
    return (kinematics.lower.detach().cpu().numpy().astype(np.float64),
            kinematics.upper.detach().cpu().numpy().astype(np.float64))


def _check_q(q: np.ndarray, name: str, nq: int) -> np.ndarray:
    q = np.asarray(q, dtype=np.float64)
    if q.ndim != 2 or q.shape[1] != nq or not np.all(np.isfinite(q)):
        raise InvalidArgumentError(f"{name} must be finite with shape (B, {nq}), got shape {q.shape}")
    return q


def pruned(model: RowModel, q: np.ndarray, reach: float | None) -> RowModel:
    """``model`` over the spheres within ``reach`` (m) of the object or the table at any of the
    (B, 22) configurations ``q`` plus the grasping pads', and the self pairs within
    ``reach / 3`` (``model`` itself if ``reach`` is None)."""
    if reach is None:
        return model
    sphere_gap, pair_gap = model.gaps(q)
    close = np.any(pair_gap < reach / 3, axis=0)
    pairs = model.pairs[close]
    keep = np.any(sphere_gap < reach, axis=0) | model.spheres.pad
    keep[pairs.ravel()] = True
    new_index = np.cumsum(keep) - 1
    return model.with_spheres(model.spheres.subset(keep), new_index[pairs])


def _solve_pruned(model: RowModel, q0: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                  config: RefineConfig, judge_model: RowModel) -> SolveOutcome:
    """Solve on the rows pruned around the seed; when the answer breaks a row that was pruned,
    solve once more on the rows pruned around both the seed and that answer."""
    small = pruned(model, q0[None], config.prune_reach)
    outcome = _solve(small, q0, lower, upper, config)
    if small is model or judge(judge_model(outcome.q[None], jacobian=False), judge_model,
                               config)[0]:
        return outcome
    if not judge(small(outcome.q[None], jacobian=False), small, config)[0]:
        return outcome  # it failed on the rows it had: more rows will not help
    wider = pruned(model, np.stack([q0, outcome.q]), config.prune_reach)
    again = _solve(wider, outcome.q, lower, upper, config)
    return replace(again, iterations=outcome.iterations + again.iterations,
                   message=f"{outcome.message}; broke a pruned row, re-solved with the rows near "
                           f"it too: {again.message}")


def _two_phase(model: RowModel, q0: np.ndarray, lower: np.ndarray, upper: np.ndarray,
               config: RefineConfig, judge_model: RowModel) -> SolveOutcome:
    """The geometric rows alone first (band, clearance, self), then every row from there: on
    seeds 2-4 cm off a box tripod this took SLSQP from 3 to 8 of 10 (a seed already
    geometrically feasible costs one evaluation more)."""
    geometric = RowModel(model.surface, model.kin, replace(model.settings, wrench=False),
                         model.spheres, model.pairs)
    first = _solve_pruned(geometric, q0, lower, upper, config, judge_model)
    second = _solve_pruned(model, first.q, lower, upper, config, judge_model)
    return replace(second, iterations=first.iterations + second.iterations,
                   message=f"geometric phase: {first.message}; all rows: {second.message}")


def refine(q0: np.ndarray, surface: MeshSurface, kinematics: HandKinematics,
           config: RefineConfig = RefineConfig(), *, table_height: float = 0.0,
           spheres: HandSpheres | None = None) -> RefineResult:
    """Refine one seed ``q0`` (22,) against ``surface`` (world frame) above a table at
    ``table_height`` (m, world z). ``spheres``: the hand's collision spheres, built once by
    :func:`~dexgrasp_agents.planners.bilevel.collision.hand_spheres` and reusable."""
    q0 = _check_q(np.atleast_2d(q0), "q0", kinematics.hand.nq)[0]
    start = time.perf_counter()
    solver_model, judge_model = row_models(surface, kinematics, config, table_height, spheres)
    lower, upper = _limits(kinematics)
    outcome = _two_phase(solver_model, q0, lower, upper, config, judge_model)
    return result_of(outcome.q, outcome, judge_model, config, time.perf_counter() - start)


def refine_batch(q0s: np.ndarray, surface: MeshSurface, kinematics: HandKinematics,
                 config: RefineConfig = RefineConfig(), *, table_height: float = 0.0,
                 spheres: HandSpheres | None = None, sqp: bool = True) -> list[RefineResult]:
    """Refine (B, 22) seeds: one batched Levenberg-Marquardt pass over all of them
    (``config.lm_iters`` iterations), then the two-phase SQP solve of :func:`refine`, from the
    seed itself, on each seed the pass left infeasible (from the LM's end point instead, 7 of 10
    seeds 2-4 cm off a box or a can tripod certified, against 9 and 10 of 10 from the seeds);
    ``sqp=False``: no SQP solve, a seed the pass left infeasible is returned at the pass's end
    point (failed, with its ``violation`` there). A result's ``seconds`` is its share of the LM
    pass plus its own SQP solve."""
    q0s = _check_q(np.atleast_2d(q0s), "q0s", kinematics.hand.nq)
    start = time.perf_counter()
    solver_model, judge_model = row_models(surface, kinematics, config, table_height, spheres)
    lower, upper = _limits(kinematics)
    lm = levenberg_marquardt(pruned(solver_model, q0s, config.prune_reach), q0s, lower, upper,
                             config.lm_iters)
    share = (time.perf_counter() - start) / len(q0s)
    results = []
    for b in range(len(q0s)):
        t0 = time.perf_counter()
        if lm.feasible[b]:
            outcome = SolveOutcome(lm.q[b], int(lm.iterations[b]), "LM: feasible", 0)
        elif not sqp:
            outcome = SolveOutcome(lm.q[b], int(lm.iterations[b]),
                                   f"LM: infeasible after {lm.iterations[b]} iterations", 0)
        else:
            sqp = _two_phase(solver_model, q0s[b], lower, upper, config, judge_model)
            outcome = replace(sqp, iterations=sqp.iterations + int(lm.iterations[b]),
                              message=f"LM: infeasible after {lm.iterations[b]} iterations; "
                                      f"from the seed: {sqp.message}")
        results.append(result_of(outcome.q, outcome, judge_model, config,
                                 share + time.perf_counter() - t0))
    return results


__all__ = ["RefineConfig", "RefineResult", "refine", "refine_batch", "row_models"]
