"""Support: does the observed cloud show object surface where a pad rests on the model?

An observed model is the convex hull of the cloud; where the object is concave the hull bridges
the concavity with a face that no point of the cloud lies on, and a pad planned there closes on
air. The nearest observed point says little (a fused cloud of 1,024 points leaves real surface
up to 1-2 cm from its nearest point, where cameras see it at a grazing angle), so the test looks
along the pad's contact normal instead: of the observed points within ``lateral`` of the normal
line through the contact, the one least deep below the contact gives the gap

    gap = min_i (c - p_i) . n        over  |(p_i - c) - ((p_i - c) . n) n| <= lateral,

(m; ``c`` the contact point, ``n`` the model's outward normal there). On surface the cloud shows,
some point lies on it, at or above the contact (the contact sits half the pad's penetration
inside the model): the gap is about -2 mm. Over a bridged concavity every nearby point lies on
the real surface below the hull face: the gap is the concavity's depth. No point within
``lateral`` of the normal line: infinite gap (nothing observed there).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

REACH = 0.05
"""m: how deep below a contact observed points are looked for (a deeper gap is reported as
found, never beyond this)."""


def support_gaps(tree: cKDTree, points: np.ndarray, contacts: np.ndarray, normals: np.ndarray,
                 lateral: float) -> np.ndarray:
    """(K,) the gap (m) of each contact (K, 3) with outward unit normal (K, 3), world frame,
    against the observed ``points`` (N, 3) indexed by ``tree`` (module docstring); NaN for a
    contact that is not finite, ``inf`` where no observed point lies within ``lateral`` m of
    its normal line (down to :data:`REACH` below it)."""
    out = np.full(len(contacts), np.nan)
    for i, (c, n) in enumerate(zip(np.asarray(contacts, float), np.asarray(normals, float))):
        if not (np.isfinite(c).all() and np.isfinite(n).all()):
            continue
        near = tree.query_ball_point(c, float(np.hypot(lateral, REACH)))
        if not near:
            out[i] = np.inf
            continue
        rel = points[near] - c
        along = rel @ n  # (m,) positive: above the contact, outside the model
        side = np.linalg.norm(rel - along[:, None] * n, axis=1)
        keep = (side <= lateral) & (along >= -REACH)
        out[i] = float(np.min(-along[keep])) if keep.any() else np.inf
    return out


__all__ = ["REACH", "support_gaps"]
