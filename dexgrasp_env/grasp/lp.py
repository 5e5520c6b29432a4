"""Exact LP fallback of the wrench-feasibility problem (scipy ``linprog``, HiGHS).

Used only where the geometric test cannot decide (collinear or coincident contacts, ``rank A < 3``).
Scale-free form: maximise ``t`` subject to ``sum f_i = 0``, ``sum (p_i - c) x f_i / L = 0``,
``sum_i s_i = 1`` with ``s_i = -f_i . n_i``, ``s_i >= t`` and ``|f_i . t_ij| <= mu s_i``.
The triplet is feasible iff the optimum ``t* > LP_MARGIN``.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

LP_MARGIN = 1e-9  # t* is the smallest normal force when the normal forces sum to 1 (unitless)


def skew(v: np.ndarray) -> np.ndarray:
    """(..., 3) -> (..., 3, 3) matrices with ``skew(v) @ f = v x f``."""
    z = np.zeros_like(v[..., 0])
    return np.stack([np.stack([z, -v[..., 2], v[..., 1]], -1),
                     np.stack([v[..., 2], z, -v[..., 0]], -1),
                     np.stack([-v[..., 1], v[..., 0], z], -1)], -2)


def lp_feasible(points: np.ndarray, normals: np.ndarray, tangents: np.ndarray, mu: float
                ) -> tuple[bool, np.ndarray]:
    """One triplet (3,3), (3,3), (3,2,3) -> (feasible, forces (3,3) with sum of normal forces 1)."""
    cen = points.mean(axis=0)
    ell = float(np.max(np.linalg.norm(points - cen, axis=1))) or 1.0
    a_eq = np.zeros((7, 10))
    a_ub = np.zeros((15, 10))
    for i in range(3):
        sl = slice(3 * i, 3 * i + 3)
        a_eq[0:3, sl] = np.eye(3)
        a_eq[3:6, sl] = skew(points[i] - cen) / ell
        a_eq[6, sl] = -normals[i]
        a_ub[5 * i, sl], a_ub[5 * i, 9] = normals[i], 1.0  # t - s_i <= 0
        for j in range(2):
            for sgn in (1.0, -1.0):
                row = 5 * i + 1 + 2 * j + (sgn < 0)
                a_ub[row, sl] = sgn * tangents[i, j] + mu * normals[i]
    b_eq = np.zeros(7)
    b_eq[6] = 1.0
    res = linprog(np.r_[np.zeros(9), -1.0], A_ub=a_ub, b_ub=np.zeros(15), A_eq=a_eq, b_eq=b_eq,
                  bounds=[(None, None)] * 9 + [(-1.0, 1.0)], method="highs")
    if res.status != 0:
        return False, np.zeros((3, 3))
    return bool(-res.fun > LP_MARGIN), res.x[:9].reshape(3, 3)
