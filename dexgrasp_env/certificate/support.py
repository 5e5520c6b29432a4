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

Where the cloud has points within ``near`` of the normal line and at most :data:`NEAR_DEPTH`
below the contact (under the pad itself), only those count. A hull face that bridges a
concavity meets the real surface at its rim, and rim points within ``lateral`` sit at the
contact's level: the wide test alone then finds a gap of -2 mm over a concavity the cloud shows
5 mm deep under the pad (a bottle's shoulder below its
neck, a dumbbell's bar between its bells; docs/certificate.md, "Support under the pad"). The
wide radius is the fallback where the cloud is too sparse to have a point that close. Deeper
points near the line are left to it: they are as often the far wall of a part whose near side
the cameras did not see (a can's back, 40 mm down) as the floor of a concavity.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

REACH = 0.05
"""m: how deep below a contact observed points are looked for (a deeper gap is reported as
found, never beyond this)."""

NEAR_DEPTH = 0.010
"""m: how deep below a contact a point within ``near`` of its normal line may lie and still count
as the surface under the pad (dev-set clouds: true-surface pads pass 98.2% at 10 mm, 97.6% at
20 mm, 95.1% with no limit; docs/certificate.md, "Support under the pad")."""


def support_gaps(tree: cKDTree, points: np.ndarray, contacts: np.ndarray, normals: np.ndarray,
                 lateral: float, near: float = 0.0) -> np.ndarray:
    """(K,) the gap (m) of each contact (K, 3) with outward unit normal (K, 3), world frame,
    against the observed ``points`` (N, 3) indexed by ``tree`` (module docstring): the least
    depth of the points within ``near`` m of the normal line and :data:`NEAR_DEPTH` below the
    contact where there are any (``near`` = 0: none are looked for), else of those within
    ``lateral`` m; NaN for a contact that is not finite, ``inf`` where no observed point lies
    within ``lateral`` m of its normal line (down to :data:`REACH` below it)."""
    out = np.full(len(contacts), np.nan)
    for i, (c, n) in enumerate(zip(np.asarray(contacts, float), np.asarray(normals, float))):
        if not (np.isfinite(c).all() and np.isfinite(n).all()):
            continue
        found = tree.query_ball_point(c, float(np.hypot(lateral, REACH)))
        if not found:
            out[i] = np.inf
            continue
        rel = points[found] - c
        along = rel @ n  # (m,) positive: above the contact, outside the model
        side = np.linalg.norm(rel - along[:, None] * n, axis=1)
        under = (side <= near) & (along >= -NEAR_DEPTH) if near > 0 else np.zeros(len(side), bool)
        keep = under if under.any() else (side <= lateral) & (along >= -REACH)
        out[i] = float(np.min(-along[keep])) if keep.any() else np.inf
    return out


__all__ = ["NEAR_DEPTH", "REACH", "support_gaps"]
