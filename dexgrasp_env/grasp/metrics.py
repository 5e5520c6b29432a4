"""The paper's grasp metrics: force ratio and torque ratio (percent)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.validation import as_array

MOMENT_ORIGINS = ("world", "centroid")


def force_ratio(forces: ArrayLike) -> np.ndarray:
    """``||sum_i f_i|| / (mean_i ||f_i||) * 100`` (percent; 0 at equilibrium, 300 for one force).

    Args:
        forces: (..., 3, 3) contact forces (N), one row per finger.

    Returns:
        (...) ratios; raises InvalidArgumentError if all forces of a grasp are zero.
    """
    f = as_array("forces", forces, (3, 3))
    mean = np.linalg.norm(f, axis=-1).mean(axis=-1)
    _check_nonzero("forces", mean)
    return np.linalg.norm(f.sum(axis=-2), axis=-1) / mean * 100.0


def torque_ratio(points: ArrayLike, forces: ArrayLike, origin: str = "world") -> np.ndarray:
    """``||sum_i p_i x f_i|| / (mean_i ||p_i x f_i||) * 100`` (percent).

    Args:
        points: (..., 3, 3) contact points (m). forces: (..., 3, 3) contact forces (N).
        origin: moment origin: ``"world"`` (the paper: p_i in the world frame, table top z = 0)
            or ``"centroid"`` (p_i - mean p: translation-invariant, independent of the frame).

    Returns:
        (...) ratios.
    """
    p = as_array("points", points, (3, 3))
    f = as_array("forces", forces, (3, 3))
    if p.shape != f.shape:
        raise InvalidArgumentError(f"points {p.shape} and forces {f.shape} must have the same shape")
    if origin not in MOMENT_ORIGINS:
        raise unknown_name("moment origin", origin, MOMENT_ORIGINS)
    if origin == "centroid":
        p = p - p.mean(axis=-2, keepdims=True)
    tau = np.cross(p, f)
    mean = np.linalg.norm(tau, axis=-1).mean(axis=-1)
    _check_nonzero("moments p x f", mean)
    return np.linalg.norm(tau.sum(axis=-2), axis=-1) / mean * 100.0


def _check_nonzero(name: str, mean: np.ndarray) -> None:
    if np.any(mean == 0):
        idx = np.argwhere(np.asarray(mean) == 0)
        raise InvalidArgumentError(f"the ratio is undefined: all {name} are zero for grasp "
                                   f"{tuple(idx[0].tolist()) if idx.size else ()}")
