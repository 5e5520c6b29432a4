"""Closing the unseen underside of an object that rests on the table.

Cameras above the table see the object's top and sides but not where it stands, and the table
removal takes a few millimetres more (``plane_tol``), so the hull of the segmented cloud floats
above the table: in the simulation gate such a model drops by that gap when it settles, its top
ending lower than the planner saw it. Adding the cloud's projection onto the table plane makes
the hull reach the table, as the real object does (it rests there).

Measured on the simulated mustard bottle (seed 0, no noise; 2026-12): the segmented cloud
started 11.1 mm above the table; its hull dropped 11.9 mm when placed and the gate's executor
run failed (lift 0.0 m) though the same plan lifts the true bottle.
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError


def add_table_footprint(points: np.ndarray, normal: np.ndarray, offset: float) -> np.ndarray:
    """``points`` (N, 3) plus their projections (N, 3) onto the plane ``normal . x + offset =
    0`` (``normal`` (3,) unit, pointing up; m), stacked (2N, 3)."""
    p = np.asarray(points, float)
    n = np.asarray(normal, float)
    if p.ndim != 2 or p.shape[1] != 3 or n.shape != (3,):
        raise InvalidArgumentError(f"points must be (N, 3) and normal (3,), got {p.shape} and "
                                   f"{n.shape}")
    n = n / np.linalg.norm(n)
    height = p @ n + float(offset)
    return np.concatenate([p, p - height[:, None] * n])


def table_plane(cloud: np.ndarray, table_height: float | None, rng: np.random.Generator,
                tolerance: float = 0.004) -> tuple[np.ndarray, float] | None:
    """The table plane (normal (3,), offset m) of the raw cloud: ``z = table_height`` when
    known, else :func:`dexgrasp_agents.perception.fit_table_plane`'s with inlier ``tolerance``
    m (None when no plane qualifies)."""
    if table_height is not None:
        return np.array([0.0, 0.0, 1.0]), -float(table_height)
    from dexgrasp_agents.perception import fit_table_plane

    plane = fit_table_plane(cloud, rng, plane_tol=tolerance)
    return None if plane is None else (np.asarray(plane.normal, float), float(plane.offset))


__all__ = ["add_table_footprint", "table_plane"]
