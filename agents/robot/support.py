"""The table plane of a raw robot cloud (known height, or a RANSAC fit): the plane the observed
object's model is completed down to (:mod:`dexgrasp_agents.perception.complete`).
"""

from __future__ import annotations

import numpy as np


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


__all__ = ["table_plane"]
