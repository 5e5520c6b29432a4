"""The paper's contact-force QP in contact-frame coordinates, solved exactly with daqp.

Unknowns per contact i: ``y_i = (s_i, u_i, v_i)`` with ``f_i = -s_i n_i + u_i t_i1 + v_i t_i2``
(N). The objective is ``J = ||sum f_i||^2 + ||sum (p_i - c) x f_i / L||^2 = ||M y||^2`` with the
(6, 9) contact-frame matrix ``M = G E``: ``G = [I I I; [r_i]x / L]`` (r_i = p_i - c, c the
centroid) and ``E = blockdiag([-n_i, t_i1, t_i2])``. The constraints ``s_i >= f_min``,
``|u_i|, |v_i| <= mu s_i`` do not depend on the geometry, which makes the problem DPP in ``M`` and
gives the envelope gradient ``dJ/dM = 2 (M y*) y*^T``.

Length scale L (m): by default the triplet's largest distance from its centroid, so the moment rows
are forces (N) like the force rows; pass ``length_scale`` to fix it (e.g. the object size).
"""

from __future__ import annotations

import daqp
import numpy as np

from dexgrasp_env.errors import SolverError
from dexgrasp_env.grasp.lp import skew

_BIG = 1e30


def default_length_scale(points: np.ndarray) -> np.ndarray:
    """(B,3,3) -> (B,) largest distance of a triplet's points from their centroid (m; 1 if 0)."""
    ell = np.linalg.norm(points - points.mean(axis=1, keepdims=True), axis=-1).max(axis=-1)
    return np.where(ell > 0, ell, 1.0)


def frame_matrix(points: np.ndarray, normals: np.ndarray, tangents: np.ndarray,
                 length_scale: np.ndarray) -> np.ndarray:
    """(B,3,3), (B,3,3), (B,3,2,3), (B,) -> contact-frame matrices M (B, 6, 9)."""
    e = np.concatenate([-normals[..., None, :], tangents], axis=-2)  # (B,3,3,3): rows -n, t1, t2
    r = (points - points.mean(axis=1, keepdims=True)) / length_scale[:, None, None]
    top = np.swapaxes(e, -1, -2)  # (B,3 contacts,3 xyz,3 local)
    bottom = skew(r) @ top
    m = np.concatenate([top, bottom], axis=-2)  # (B,3,6,3)
    return np.concatenate([m[:, 0], m[:, 1], m[:, 2]], axis=-1)


def constraint_rows(mu: float, f_min: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(15, 9) A, upper, lower of the fixed contact-frame constraints (5 rows per contact)."""
    a = np.zeros((15, 9))
    up = np.full(15, _BIG)
    lo = np.full(15, -_BIG)
    for i in range(3):
        s, u, v = 3 * i, 3 * i + 1, 3 * i + 2
        a[5 * i, s], lo[5 * i] = 1.0, f_min
        for r, (col, sign) in enumerate([(u, 1), (u, -1), (v, 1), (v, -1)], start=5 * i + 1):
            a[r, col], a[r, s], up[r] = sign, -mu, 0.0
    return a, up, lo


def solve_qp(m: np.ndarray, mu: float, f_min: float) -> tuple[np.ndarray, np.ndarray]:
    """min ||M y||^2 over the fixed polyhedron, for each M (B,6,9) -> (y* (B,9), J* (B,))."""
    a, up, lo = constraint_rows(mu, f_min)
    ys = np.zeros((m.shape[0], 9))
    for b in range(m.shape[0]):
        h = 2.0 * m[b].T @ m[b]
        y, _, flag, _ = daqp.solve(h, np.zeros(9), a, up, lo, np.zeros(15, dtype=np.int32),
                                   primal_tol=1e-12)
        if flag < 1:
            raise SolverError(f"daqp failed on QP {b} of {m.shape[0]} with exit flag {flag} "
                              "(expected >= 1: the contact-frame polyhedron is never empty)")
        ys[b] = y
    j = np.sum(np.einsum("bij,bj->bi", m, ys) ** 2, axis=-1)
    return ys, j


def forces_from_y(y: np.ndarray, normals: np.ndarray, tangents: np.ndarray) -> np.ndarray:
    """(B,9) contact-frame forces -> (B,3,3) world forces f_i = -s n + u t1 + v t2 (N)."""
    yy = y.reshape(-1, 3, 3)
    return (-yy[..., 0:1] * normals + yy[..., 1:2] * tangents[..., 0, :]
            + yy[..., 2:3] * tangents[..., 1, :])
