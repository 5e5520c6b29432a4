"""The load QP: the squeeze to command, and proof that it carries the object's loads.

For contacts ``p_i`` with outward normals ``n_i`` (thumb, index, middle; world frame), find the
commanded contact forces ``f`` (3, 3) (applied by the hand on the object) such that

- ``G f = 0``: the squeeze alone is in equilibrium (the paper's lower level, residual 0), each
  normal force ``-n_i . f_i`` in ``[squeeze_min, squeeze_max]`` and ``f_i`` inside the friction
  pyramid (``pyramid_mu``);
- for every load case ``c`` with external wrench ``w_c`` on the object, the contacts' extra
  forces are the smallest that balance it, ``d_c = -G^+ w_c`` (no internal part: the squeeze is
  what the hand commands, the load adds only what equilibrium needs), and every total
  ``f + d_c`` is inside that case's pyramids with normal forces in ``[0, squeeze_max]``;
- every finger joint torque ``|J_i^T f_i|`` and ``|J_i^T (f_i + d_ci)|`` within its limit,

minimising ``|f|^2`` (the smallest squeeze that carries the loads; the classic internal-force
criterion of multi-fingered grasping). ``G`` maps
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


def solve_load(points: np.ndarray, normals: np.ndarray, wrenches: np.ndarray, *, pyramid_mu: float,
               case_mu: np.ndarray, squeeze_min: float, squeeze_max: float, length: float,
               jacobians: np.ndarray,
               finger_cols: list[np.ndarray], torque_limits: list[np.ndarray],
               fixed_forces: np.ndarray | None = None) -> LoadSolution:
    """Solve the load QP of the module docstring.

    Args:
        points, normals: (3, 3) contact points (m) and outward unit normals, world frame.
        wrenches: (C, 6) external wrenches of the load cases (:func:`load_wrench`, same length).
        pyramid_mu: pyramid friction coefficient of the squeeze; case_mu: (C,) that of each load
            case's totals; squeeze_min, squeeze_max: the squeeze's normal force bounds (N,
            pushing into the object).
        length: moment scaling (m). jacobians: (3, 3, 22) d contact point / d q.
        finger_cols: per contact, the q indices of its finger's joints; torque_limits: per
            contact, the matching joint torque limits (N m).
        fixed_forces: (3, 3) to verify a given squeeze instead of choosing one: the squeeze is
            pinned to it within ``PIN_TOL`` N per component (stored forces are float32); its own
            balance is the caller's check.
    """
    g = grasp_matrix(points, length)
    reactions = -(np.linalg.pinv(g) @ np.asarray(wrenches, float).reshape(-1, 6).T).T  # (C, 9)
    pyr, nrm = _force_rows(normals, pyramid_mu)
    tau = _torque_rows(jacobians, finger_cols)
    tau_lim = np.concatenate(torque_limits)
    rows, up, lo, sense = [], [], [], []

    def add(a: np.ndarray, upper, lower, kind: int = 0) -> None:
        rows.append(a)
        up.append(np.broadcast_to(upper, len(a)).astype(float))
        lo.append(np.broadcast_to(lower, len(a)).astype(float))
        sense.append(np.full(len(a), kind, np.int32))

    if fixed_forces is None:
        add(g, 0.0, 0.0, EQUALITY)
    else:
        pinned = np.asarray(fixed_forces, float).reshape(9)
        add(np.eye(9), pinned + PIN_TOL, pinned - PIN_TOL)
    add(pyr, 0.0, -1e30)  # the squeeze alone (object resting on the table)
    add(nrm, squeeze_max, squeeze_min)
    add(tau, tau_lim, -tau_lim)
    for d, m in zip(reactions, np.broadcast_to(case_mu, len(reactions))):
        case_pyr = _force_rows(normals, float(m))[0]  # totals f + d inside the case's pyramid
        add(case_pyr, -case_pyr @ d, -1e30)
        add(nrm, squeeze_max - nrm @ d, -nrm @ d)
        add(tau, tau_lim - tau @ d, -tau_lim - tau @ d)
    x, _, flag, _ = daqp.solve(np.eye(9) * 2.0, np.zeros(9), np.vstack(rows), np.concatenate(up),
                               np.concatenate(lo), np.concatenate(sense))
    c = len(reactions)
    if flag < 1:
        return LoadSolution(False, np.zeros((3, 3)), np.zeros((c, 3, 3)), float("nan"), float("nan"))
    totals = x[None] + reactions
    every = np.vstack([x[None], totals])
    max_n = float((every @ nrm.T).max())
    max_t = float(np.abs(every @ tau.T).max()) if len(tau) else 0.0
    return LoadSolution(True, x.reshape(3, 3), totals.reshape(c, 3, 3), max_n, max_t)


__all__ = ["LoadSolution", "grasp_matrix", "load_wrench", "solve_load"]
