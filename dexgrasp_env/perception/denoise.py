"""Denoising a segmented object cloud before it is modelled: each point becomes the mean of its
``k`` nearest neighbours. A convex hull takes the extremes of the cloud, so depth noise inflates it
on every side; the neighbour mean shrinks the noise across a face and rounds edges by about the
neighbourhood's radius (measured on the sugar box with 2 mm noise: docs/robot.md, "Measurements
behind the pipeline's defaults").
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from dexgrasp_env.errors import InvalidArgumentError


def smooth_cloud(points: np.ndarray, k: int = 16) -> np.ndarray:
    """(N, 3) each point of ``points`` (N, 3) replaced by the mean of its ``k`` nearest
    neighbours, itself included (m, same frame); ``k <= 1`` returns a copy.

    Raises:
        InvalidArgumentError: ``points`` is not (N, 3).
    """
    p = np.asarray(points, float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise InvalidArgumentError(f"points must have shape (N, 3) in m, got {p.shape}")
    k = min(int(k), len(p))
    if k <= 1:
        return p.copy()
    _, idx = cKDTree(p).query(p, k=k)
    return p[idx].mean(axis=1)


__all__ = ["smooth_cloud"]
