"""The load QP: the squeeze to command, and proof that it carries the object's loads.

For contacts ``p_i`` with outward normals ``n_i`` (thumb, index, middle; world frame), find the
commanded contact forces ``f`` (3, 3) (applied by the hand on the object) and, for every load case
``c`` with external wrench ``w_c`` on the object, reaction forces ``d_c`` (3, 3) such that

- ``G f = 0``: the squeeze alone is in equilibrium (the paper's lower level, residual 0), each
  normal force ``-n_i . f_i`` in ``[f_min, f_max]`` and ``f_i`` inside the friction pyramid;
- ``G d_c = -w_c``: the extra contact forces balance the load, and every total ``f + d_c`` is
  inside the pyramids with normal forces in ``[0, f_max]``;
- every finger joint torque ``|J_i^T (f_i + d_ci)|`` (and ``|J_i^T f_i|``) within its limit,

minimising ``|f|^2 + eps sum_c |d_c|^2`` (the smallest squeeze that carries the loads). ``G`` maps
forces to the net force and the net moment about the centroid of the contacts divided by a length
``L`` (the object size), so both rows are in newtons. Solved exactly by daqp (a dense active-set
QP); infeasible when no such forces exist.
"""

from __future__ import annotations

from dataclasses import dataclass

import daqp
import numpy as np

from dexgrasp_env.grasp.lp import skew
from dexgrasp_env.grasp.tangents import friction_tangents

EQUALITY = 5  # daqp sense flags: active + immutable
REACTION_WEIGHT = 1e-3
PIN_TOL = 1e-5  # N: slack of a pinned squeeze (float32 storage rounds forces by ~1e-7 relative)


@dataclass(frozen=True)
class LoadSolution:
    """Result of :func:`solve_load`.

    Attributes:
        feasible: a squeeze carrying every load case exists.
        forces: (3, 3) the commanded squeeze (N, world), zeros when infeasible.
        totals: (C, 3, 3) squeeze + reaction in each load case (N).
        max_normal_force: largest normal force over the squeeze and all totals (N).
        max_joint_torque: largest |J^T f| over the fingers' joints and all cases (N m).
    """

    feasible: bool
    forces: np.ndarray
    totals: np.ndarray
    max_normal_force: float
    max_joint_torque: float


def grasp_matrix(points: np.ndarray, length: float) -> np.ndarray:
    """(6, 9) map from stacked forces (9,) to (net force, net moment about the contacts'
    centroid / ``length``) for contact points (3, 3) m."""
    r = (points - points.mean(axis=0)) / length
    return np.vstack([np.hstack([np.eye(3)] * 3), np.hstack([skew(ri) for ri in r])])


def load_wrench(force: np.ndarray, point: np.ndarray, centroid: np.ndarray, length: float) -> np.ndarray:
    """(6,) wrench of an external ``force`` (3,) N acting at ``point`` (3,), moments about
    ``centroid`` divided by ``length``."""
    return np.r_[force, np.cross(point - centroid, force) / length]


def _force_rows(normals: np.ndarray, mu: float) -> tuple[np.ndarray, np.ndarray]:
    """Pyramid rows (12, 9) (<= 0) and normal-force rows (3, 9) (``-n.f``) of stacked forces."""
    t = friction_tangents(normals)  # (3, 2, 3)
    pyr = np.zeros((12, 9))
    nrm = np.zeros((3, 9))
    for i in range(3):
        cols = slice(3 * i, 3 * i + 3)
        for j in range(2):
            pyr[4 * i + 2 * j, cols] = t[i, j] + mu * normals[i]
            pyr[4 * i + 2 * j + 1, cols] = -t[i, j] + mu * normals[i]
        nrm[i, cols] = -normals[i]
    return pyr, nrm


def _torque_rows(jacobians: np.ndarray, finger_cols: list[np.ndarray]) -> np.ndarray:
    """(k, 9) rows ``J_i[:, j] . f_i`` for each finger joint j of each contact i."""
    rows = []
    for i, cols in enumerate(finger_cols):
        for j in cols:
            row = np.zeros(9)
            row[3 * i:3 * i + 3] = jacobians[i][:, j]
            rows.append(row)
    return np.array(rows)


def solve_load(points: np.ndarray, normals: np.ndarray, wrenches: np.ndarray, *, mu: float,
               case_mu: np.ndarray, f_min: float, f_max: float, length: float, jacobians: np.ndarray,
               finger_cols: list[np.ndarray], torque_limits: list[np.ndarray],
               fixed_forces: np.ndarray | None = None) -> LoadSolution:
    """Solve the load QP of the module docstring.

    Args:
        points, normals: (3, 3) contact points (m) and outward unit normals, world frame.
        wrenches: (C, 6) external wrenches of the load cases (:func:`load_wrench`, same length).
        mu: pyramid friction coefficient of the squeeze; case_mu: (C,) that of each load case's
            totals; f_min, f_max: normal force bounds (N).
        length: moment scaling (m). jacobians: (3, 3, 22) d contact point / d q.
        finger_cols: per contact, the q indices of its finger's joints; torque_limits: per
            contact, the matching joint torque limits (N m).
        fixed_forces: (3, 3) to verify a given squeeze instead of choosing one: the squeeze is
            pinned to it within ``PIN_TOL`` N per component (stored forces are float32) and only
            the reactions are solved for; its own balance is the caller's check.
    """
    c = len(wrenches)
    nv = 9 * (1 + c)
    g = grasp_matrix(points, length)
    pyr, nrm = _force_rows(normals, mu)
    case_pyr = [_force_rows(normals, float(m))[0] for m in np.broadcast_to(case_mu, c)]
    tau = _torque_rows(jacobians, finger_cols)
    tau_lim = np.concatenate(torque_limits)
    blocks, up, lo, sense = [], [], [], []

    def add(rows, upper, lower, kind=0):
        blocks.append(rows)
        up.append(np.broadcast_to(upper, len(rows)))
        lo.append(np.broadcast_to(lower, len(rows)))
        sense.append(np.full(len(rows), kind, np.int32))

    def on(cols_of, rows):  # place (k, 9) rows on the variables of the listed blocks
        out = np.zeros((len(rows), nv))
        for b in cols_of:
            out[:, 9 * b:9 * b + 9] += rows
        return out

    if fixed_forces is None:
        add(on([0], g), 0.0, 0.0, EQUALITY)
    else:
        pinned = np.asarray(fixed_forces, float).reshape(9)
        add(on([0], np.eye(9)), pinned + PIN_TOL, pinned - PIN_TOL)
    for k, w in enumerate(wrenches, start=1):
        add(on([k], g), -w, -w, EQUALITY)
    cases = [([0], f_min, pyr)] + [([0, k], 0.0, case_pyr[k - 1]) for k in range(1, c + 1)]
    for blocks_of, n_lo, rows in cases:
        add(on(blocks_of, rows), 0.0, -1e30)
        add(on(blocks_of, nrm), f_max, n_lo)
        add(on(blocks_of, tau), tau_lim, -tau_lim)
    a = np.vstack(blocks)
    h = np.diag(np.r_[np.full(9, 2.0), np.full(9 * c, 2.0 * REACTION_WEIGHT)])
    x, _, flag, _ = daqp.solve(h, np.zeros(nv), a, np.concatenate(up), np.concatenate(lo),
                               np.concatenate(sense))
    if flag < 1:
        return LoadSolution(False, np.zeros((3, 3)), np.zeros((c, 3, 3)), float("nan"), float("nan"))
    f = x[:9]
    totals = np.stack([f + x[9 * k:9 * k + 9] for k in range(1, c + 1)]) if c else np.zeros((0, 9))
    every = np.vstack([f[None], totals])
    max_n = float((every @ nrm.T).max())
    max_t = float(np.abs(every @ tau.T).max()) if len(tau) else 0.0
    return LoadSolution(True, f.reshape(3, 3), totals.reshape(c, 3, 3), max_n, max_t)


__all__ = ["LoadSolution", "grasp_matrix", "load_wrench", "solve_load"]
