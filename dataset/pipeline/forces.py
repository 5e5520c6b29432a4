"""Contact forces of the stored grasps: the paper's lower-level QP
(:func:`dexgrasp_env.grasp.solve_contact_forces`) with the moment rows divided by the object size,
and the stored residual (its objective evaluated at the stored float32 forces)."""

from __future__ import annotations

import numpy as np

from dexgrasp_env.grasp import solve_contact_forces
from dexgrasp_env.grasp.forces import wrench_objective


def contact_forces(points: np.ndarray, normals: np.ndarray, tangents: np.ndarray, mu: float,
                   f_min: float, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Forces (B, 3, 3) (N, applied by the hand) for contact triplets (B, 3, 3), world frame, and
    the (B,) mask of triplets the QP found wrench-feasible.

    Args:
        points, normals: (B, 3, 3) contacts (m) and outward unit normals.
        tangents: (B, 3, 2, 3) friction tangents; mu, f_min: friction and minimum normal force (N).
        length: moment scaling (m), the object size.
    """
    sol = solve_contact_forces(points, normals, mu, f_min=f_min, tangents=tangents,
                               length_scale=length)
    feasible = np.asarray(sol.feasible, bool)
    return np.where(feasible[:, None, None], np.asarray(sol.forces, float), 0.0), feasible


def wrench_residual(points: np.ndarray, forces: np.ndarray, length: float) -> np.ndarray:
    """(B,) QP objective ``|sum f|^2 + |sum (p - c) x f / L|^2`` (N^2) of forces (B, 3, 3)."""
    return wrench_objective(points, forces, np.full(len(points), float(length)))


__all__ = ["contact_forces", "wrench_residual"]
