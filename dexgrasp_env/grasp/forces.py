"""Contact forces of three-finger grasps: the paper's QP, with exact equilibrium forces when feasible."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dexgrasp_env.grasp.feasibility import check_triplets, labels_and_witness
from dexgrasp_env.grasp.qp import default_length_scale, forces_from_y, frame_matrix, solve_qp
from dexgrasp_env.validation import check_positive


@dataclass(frozen=True)
class ContactForces:
    """Result of :func:`solve_contact_forces` for B triplets.

    Attributes:
        forces: (B, 3, 3) force each finger applies to the object (N, points' frame).
        objective: (B,) QP objective ``||sum f||^2 + ||sum (p - c) x f / L||^2`` (N^2) at ``forces``.
        feasible: (B,) bool, identical to :func:`is_wrench_feasible`.
    """

    forces: np.ndarray
    objective: np.ndarray
    feasible: np.ndarray


def solve_contact_forces(points: ArrayLike, normals: ArrayLike, mu: float, f_min: float = 1.0,
                         tangents: ArrayLike | None = None,
                         length_scale: float | None = None) -> ContactForces:
    """Solve the paper's contact-force QP for B triplets.

    Feasible triplets get exact equilibrium forces built from the geometric test's witness (a sum
    of extreme rays of the equilibrium cone, so every contact carries force), scaled so the
    smallest normal force is ``f_min``; their objective is ~0 (round-off). Infeasible triplets get
    the QP minimiser (daqp, an exact active-set solver) and its objective > 0.

    Args:
        points: (B, 3, 3) contact points, m. normals: (B, 3, 3) outward unit normals.
        mu: friction coefficient > 0. f_min: lower bound on each normal force ``-f . n`` (N).
        tangents: (B, 3, 2, 3) orthonormal tangents; default :func:`friction_tangents`.
        length_scale: L (m) dividing the moment rows (moments about the centroid c); default
            each triplet's largest distance from c.
    """
    p, n, t, mu = check_triplets(points, normals, mu, tangents)
    f_min = check_positive("f_min", f_min)
    ell = (default_length_scale(p) if length_scale is None
           else np.full(len(p), check_positive("length_scale", length_scale)))
    feasible, witness = labels_and_witness(p, n, t, mu)
    forces = np.zeros(p.shape)
    normal = -np.sum(witness * n, axis=-1)  # (B,3)
    if feasible.any():
        scale = f_min / normal[feasible].min(axis=-1)
        forces[feasible] = witness[feasible] * scale[:, None, None]
    if (~feasible).any():
        m = frame_matrix(p[~feasible], n[~feasible], t[~feasible], ell[~feasible])
        y, _ = solve_qp(m, mu, f_min)
        forces[~feasible] = forces_from_y(y, n[~feasible], t[~feasible])
    return ContactForces(forces, wrench_objective(p, forces, ell), feasible)


def wrench_objective(points: np.ndarray, forces: np.ndarray, length_scale: np.ndarray) -> np.ndarray:
    """(B,3,3), (B,3,3), (B,) -> (B,) ``||sum f||^2 + ||sum (p - c) x f / L||^2`` (N^2)."""
    r = points - points.mean(axis=1, keepdims=True)
    moment = np.cross(r, forces).sum(axis=1) / length_scale[:, None]
    return np.sum(forces.sum(axis=1) ** 2, axis=-1) + np.sum(moment ** 2, axis=-1)
