"""Denoising a segmented object cloud before it is planned on and modelled.

A convex hull takes the extremes of the cloud, so Gaussian depth noise inflates it by about two
to three standard deviations on every side, and the hardcoded planner's ``max z`` rises with the
noise too. Replacing every point by the mean of its ``k`` nearest neighbours (itself included)
shrinks the noise across a flat face and leaves the face where it was; it rounds edges and
corners by about the neighbourhood's radius. The neighbours are found among the noisy points, so
the gain is less than ``sqrt(k)``: on a face sampled every 1.6 mm with 2 mm noise, k = 16 took
the std across it to 0.94 mm and its spread (what a hull takes) from 14.8 to 5.8 mm.

Measured on the simulated sugar box (seed 0, 4 cameras at 320 x 240, the pipeline's crop,
80,000 fused points, 5,349 on the object; 2026-12): the hull of the clean cloud measured
0.0975 x 0.0577 x 0.1714 m (705 cm^3); with 2 mm noise 0.1062 x 0.0671 x 0.1795 m (985 cm^3),
and the gate rejected the hardcoded plan (the fat model fell out of the pinch); with 2 mm noise
and k = 16, 0.0976 x 0.0588 x 0.1710 m (753 cm^3), which the plan lifted.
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
