"""The wrench side of the certificate: force closure of the real contacts and the squeeze's balance."""

from __future__ import annotations

import numpy as np

from dexgrasp_env.grasp.feasibility import is_wrench_feasible
from dexgrasp_env.grasp.metrics import force_ratio, torque_ratio

BALANCE_TOL = 1e-5
"""The squeeze's net wrench (N, moments / L) may be this fraction of its total force (storage)."""


def force_terms(points: np.ndarray, normals: np.ndarray, forces: np.ndarray, failed: list[str],
                closure_mu: float, length: float) -> dict:
    """The ``wrench`` check on contacts (3, 3) m with outward normals (3, 3) and the squeeze
    ``forces`` (3, 3) N (th, ff, mf, world): appends ``wrench`` to ``failed`` unless the contacts
    are force-closed at ``closure_mu`` and the squeeze exists and is balanced (moments /
    ``length`` m); returns the certificate's terms ``residual``, ``critical_mu``,
    ``force_ratio`` and ``torque_ratio``."""
    if not np.isfinite(points).all():  # a pad without contact: nothing to balance
        if "wrench" not in failed:
            failed.append("wrench")
        return {"critical_mu": float("nan")}
    if not bool(is_wrench_feasible(points[None], normals[None], closure_mu)[0]):
        failed.append("wrench")
    r = points - points.mean(axis=0)
    res = float(np.sum(forces.sum(0) ** 2) + np.sum((np.cross(r, forces).sum(0) / length) ** 2))
    total = float(np.linalg.norm(forces, axis=1).sum())
    if total <= 0 or np.sqrt(res) > BALANCE_TOL * total:
        failed.append("wrench")  # the squeeze itself must exist and be in equilibrium
    out = {"residual": res, "critical_mu": critical_mu(points, normals)}
    if np.any(forces):
        out["force_ratio"] = float(force_ratio(forces))
        out["torque_ratio"] = float(torque_ratio(points, forces))
    return out


def critical_mu(points: np.ndarray, normals: np.ndarray, hi: float = 2.0, steps: int = 12) -> float:
    """The smallest friction coefficient (to ``hi / 2**steps``) at which the contacts (3, 3) with
    outward normals (3, 3) are wrench-feasible (exact test); ``inf`` when not even at ``hi``."""
    if not bool(is_wrench_feasible(points[None], normals[None], hi)[0]):
        return float("inf")
    lo = 0.0
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        if bool(is_wrench_feasible(points[None], normals[None], mid)[0]):
            hi = mid
        else:
            lo = mid
    return float(hi)


__all__ = ["BALANCE_TOL", "critical_mu", "force_terms"]
