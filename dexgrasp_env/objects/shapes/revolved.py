"""Solids of revolution about z from a profile, split exactly into convex pieces.

A profile is a polyline of (r, z) points (metres) from the bottom point on the axis (r = 0) up the
outside to the top point on the axis. The solid is convex wherever the polyline turns left
(counter-clockwise in the (r, z) half-plane), so the profile is cut into maximal left-turning runs;
each run revolved is a convex piece and the pieces tile the solid (they meet on flat discs).
"""

from __future__ import annotations

import numpy as np
import trimesh

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.objects.shapes.basic import Shape

SECTIONS = 48  # polygon sides of every revolved surface


def revolve(
    profile: list[tuple[float, float]], scale_xy: tuple[float, float] = (1.0, 1.0)
) -> Shape:
    """Revolve ``profile`` ((r, z) points, m) about z; ``scale_xy`` stretches x and y afterwards.

    Stretching keeps every piece convex, which builds elliptic cross-sections (a flat bottle).
    """
    prof = _validated(profile)
    mesh = trimesh.creation.revolve(prof, sections=SECTIONS)
    stretch = np.array([scale_xy[0], scale_xy[1], 1.0])
    mesh.apply_scale(stretch)
    parts = tuple(_ring_points(run) * stretch for run in convex_runs(prof))
    return Shape(mesh, parts)


def convex_runs(profile: np.ndarray) -> list[np.ndarray]:
    """Cut a profile (n, 2) into maximal runs that turn left only (each (k, 2), k >= 2)."""
    runs: list[list[np.ndarray]] = [[profile[0], profile[1]]]
    for point in profile[2:]:
        run = runs[-1]
        a, b = run[-1] - run[-2], point - run[-1]
        if a[0] * b[1] - a[1] * b[0] >= -1e-12 * (np.linalg.norm(a) * np.linalg.norm(b) + 1e-30):
            run.append(point)
        else:
            runs.append([run[-1], point])
    return [np.array(run) for run in runs]


def _ring_points(run: np.ndarray) -> np.ndarray:
    ang = np.linspace(0.0, 2 * np.pi, SECTIONS, endpoint=False)
    rings = [
        np.stack([r * np.cos(ang), r * np.sin(ang), np.full_like(ang, z)], axis=1)
        for r, z in run
    ]
    # A run's closing edges lie on the axis: add those axis points so the hull is the run solid.
    axis = np.array([[0.0, 0.0, run[0, 1]], [0.0, 0.0, run[-1, 1]]])
    return np.unique(np.round(np.concatenate(rings + [axis]), 12), axis=0)


def _validated(profile: list[tuple[float, float]]) -> np.ndarray:
    prof = np.asarray(profile, dtype=float)
    ok = prof.ndim == 2 and prof.shape[1] == 2 and len(prof) >= 3
    if not ok or prof[0, 0] != 0.0 or prof[-1, 0] != 0.0 or np.any(prof[:, 0] < 0):
        raise InvalidArgumentError(
            f"profile {profile!r}: expected (r, z) points with r >= 0, starting and ending on the "
            "axis (r = 0)"
        )
    if np.any(np.diff(prof[:, 1]) < 0):
        raise InvalidArgumentError(f"profile {profile!r}: z must be non-decreasing")
    return prof
