"""Segment an object from a raw tabletop point cloud (the paper's hardware pipeline).

Supplement "Scene observation": table points removed by a plane fit, a crop to an axis-aligned box
near the table centre, then statistical outlier removal. Works on any (N, 3) world-frame cloud in
metres, with or without table points:

1. Table: with ``table_height`` given, every point within ``plane_tol`` of (or below) that height
   goes. Otherwise a seeded RANSAC fits planes and takes the one a table would be: normal within
   ``max_tilt`` of vertical, at least ``min_table_fraction`` of the points on it, and at most
   ``max_below`` of the rest under it (an object's top face has the object below it, so a cloud
   that holds no table keeps its points). Points on or under the accepted plane go.
2. Crop: points outside ``crop`` = ((x, y, z) min, (x, y, z) max) go.
3. Outliers: points whose mean distance to their ``k`` nearest neighbours exceeds the cloud's median
   of that by ``std_ratio`` robust standard deviations (1.4826 x the median absolute deviation) go
   (deterministic). The robust scale matters: 30 stray points among 1,000 inflate the plain
   standard deviation so much that a mean + 2 std rule keeps most of them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.validation import check_positive


@dataclass(frozen=True)
class TablePlane:
    """A fitted plane ``normal . x + offset = 0`` (world frame; ``normal`` (3,) unit, pointing
    up; ``offset`` m) and the fraction of the cloud within the inlier tolerance of it."""

    normal: np.ndarray
    offset: float
    inlier_fraction: float

    def height(self, points: np.ndarray) -> np.ndarray:
        """(N,) signed height (m) of ``points`` (N, 3) above the plane."""
        return points @ self.normal + self.offset


MAX_COORDINATE = 100.0
"""m: the largest coordinate a point of a tabletop scene may have (world or robot base frame).
A scene spans a few metres; a point beyond this is a units or frame error (or a sensor's
placeholder value), and a few such points, coinciding, would pass the outlier filter as each
other's neighbours and reach the hull."""


def _finite_rows(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``points`` as (N, 3) float and the (N,) mask of its finite rows; raises for a bad shape or
    a finite point farther than :data:`MAX_COORDINATE` from the origin."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise InvalidArgumentError(f"points must have shape (N, 3) in m, got {p.shape}")
    finite = np.all(np.isfinite(p), axis=1)
    far = finite & (np.abs(np.where(finite[:, None], p, 0.0)).max(axis=1) > MAX_COORDINATE)
    if far.any():
        first = int(np.flatnonzero(far)[0])
        raise InvalidArgumentError(
            f"points must lie within {MAX_COORDINATE:g} m of the origin in every coordinate "
            f"(m, a tabletop scene); got {int(far.sum())} of {len(p)} farther, e.g. point "
            f"{first} = {p[first].tolist()}: check the units (m) and the frame")
    return p, finite


def _cloud(points: np.ndarray) -> np.ndarray:
    p, finite = _finite_rows(points)
    return p[finite]


def fit_table_plane(points: np.ndarray, rng: np.random.Generator, *, plane_tol: float = 0.004,
                    iterations: int = 200, max_tilt_deg: float = 15.0,
                    min_table_fraction: float = 0.1, max_below: float = 0.05) -> TablePlane | None:
    """The table plane of ``points`` (N, 3) world (m) by RANSAC (see the module docstring), or
    None when no plane qualifies (a cloud with no table in it)."""
    p = _cloud(points)
    if len(p) < 3:
        return None
    cos_tilt = np.cos(np.deg2rad(max_tilt_deg))
    best: TablePlane | None = None
    triples = rng.integers(0, len(p), size=(int(iterations), 3))
    a, b, c = p[triples[:, 0]], p[triples[:, 1]], p[triples[:, 2]]
    n = np.cross(b - a, c - a)  # every hypothesis at once, then judged in the order drawn
    norm = np.linalg.norm(n, axis=1)
    ok = norm >= 1e-12
    n = n / np.where(ok, norm, 1.0)[:, None]
    n = np.where(n[:, 2:3] < 0, -n, n)
    ok &= n[:, 2] >= cos_tilt
    n, a = n[ok], a[ok]
    h = p @ n.T - np.sum(n * a, axis=1)  # (N, K) heights above each hypothesis
    inliers = np.abs(h) <= plane_tol
    fractions = inliers.mean(axis=0)
    below = (h < -plane_tol).sum(axis=0)
    outliers = np.maximum((~inliers).sum(axis=0), 1)
    for i in range(len(n)):
        frac = float(fractions[i])
        if frac < min_table_fraction or (best is not None and frac <= best.inlier_fraction):
            continue
        if float(below[i]) > max_below * int(outliers[i]):
            continue  # points under it: an object face, not the table
        best = TablePlane(_refit(p[inliers[:, i]], n[i]), 0.0, frac)
        best = TablePlane(best.normal, -float(best.normal @ p[inliers[:, i]].mean(0)), frac)
    return best


def _refit(inliers: np.ndarray, guess: np.ndarray) -> np.ndarray:
    """Least-squares normal (3,) of ``inliers``, oriented like ``guess``."""
    centred = inliers - inliers.mean(0)
    n = np.linalg.svd(centred, full_matrices=False)[2][-1]
    return n if n @ guess >= 0 else -n


def remove_outliers(points: np.ndarray, k: int = 16, std_ratio: float = 3.0) -> np.ndarray:
    """(N,) bool mask over ``points`` (N, 3) m of the points kept by the statistical outlier
    filter (module docstring); rows with a NaN or inf entry are never kept.

    Raises:
        InvalidArgumentError: a bad shape, ``k``, or a point beyond :data:`MAX_COORDINATE`.
    """
    p, finite = _finite_rows(points)
    check_positive("k", k, integer=True)
    keep = finite.copy()
    q = p[finite]
    if len(q) <= k:
        return keep
    dist, _ = cKDTree(q).query(q, k=k + 1)
    mean = dist[:, 1:].mean(axis=1)
    centre = float(np.median(mean))
    scale = 1.4826 * float(np.median(np.abs(mean - centre)))
    keep[finite] = mean <= centre + std_ratio * max(scale, 1e-6)
    return keep


def segment_object(points: np.ndarray, *, table_height: float | None = None,
                   crop: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None,
                   rng: np.random.Generator | None = None, plane_tol: float = 0.004,
                   plane: TablePlane | None = None, fit_table: bool = True,
                   k: int = 16, std_ratio: float = 3.0, min_points: int = 16) -> np.ndarray:
    """The object's points (M, 3) of a raw world-frame cloud ``points`` (N, 3), m.

    Args:
        table_height: known table height (m); None fits the plane by RANSAC (seeded by ``rng``,
            default ``np.random.default_rng(0)``).
        crop: axis-aligned box ((x, y, z) min, (x, y, z) max), m, world; None = no crop.
        plane_tol: table inlier distance (m).
        plane: an already fitted table plane (used instead of a fit when ``table_height`` is None).
        fit_table: False: with neither ``table_height`` nor ``plane``, no table is removed (the
            caller's fit found none).
        k, std_ratio: neighbours and threshold of the outlier filter.
        min_points: fewest points the object may keep.

    Raises:
        InvalidArgumentError: a bad shape or crop, or fewer than ``min_points`` points left.
    """
    p = _cloud(points)
    check_positive("plane_tol", plane_tol)
    if table_height is not None:
        p = p[p[:, 2] > float(table_height) + plane_tol]
    else:
        if plane is None and fit_table:
            plane = fit_table_plane(p, rng if rng is not None else np.random.default_rng(0),
                                    plane_tol=plane_tol)
        if plane is not None:
            p = p[plane.height(p) > plane_tol]
    if crop is not None:
        lo, hi = (np.asarray(c, dtype=float) for c in crop)
        if lo.shape != (3,) or hi.shape != (3,) or np.any(lo >= hi):
            raise InvalidArgumentError(f"crop must be ((x, y, z) min, (x, y, z) max) with min < max, got {crop}")
        p = p[np.all((p >= lo) & (p <= hi), axis=1)]
    if len(p) > k:
        p = p[remove_outliers(p, k, std_ratio)]
    if len(p) < min_points:
        raise InvalidArgumentError(
            f"segmentation left {len(p)} points, fewer than min_points={min_points}; check the "
            "crop box and the table height")
    return p


__all__ = ["MAX_COORDINATE", "TablePlane", "fit_table_plane", "remove_outliers", "segment_object"]
