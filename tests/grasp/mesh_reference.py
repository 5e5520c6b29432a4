"""Independent brute-force references for the mesh-distance tests (numpy, O(N F)).

Distance: for every triangle, the point's projection onto the plane if it falls inside (barycentric
coordinates from a least-squares solve), else the closest of the three segments. Sign: the
generalised winding number (sum of signed solid angles, Van Oosterom & Strackee), which is 1 inside
and 0 outside a closed, consistently oriented surface.
"""

from __future__ import annotations

import numpy as np


def _segment_dist2(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(N,1,3) points, (F,3) segment ends -> (N,F) squared distances."""
    d = b - a
    t = np.clip(np.sum((p - a) * d, axis=-1) / np.maximum(np.sum(d * d, axis=-1), 1e-300), 0, 1)
    return np.sum((p - (a + t[..., None] * d)) ** 2, axis=-1)


def brute_distance(points: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(N,) unsigned distance from points (N,3) to the triangles."""
    tri = vertices[faces]
    a, e1, e2 = tri[:, 0], tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    gram = np.stack([np.stack([np.sum(e1 * e1, -1), np.sum(e1 * e2, -1)], -1),
                     np.stack([np.sum(e1 * e2, -1), np.sum(e2 * e2, -1)], -1)], -2)  # (F,2,2)
    inv = np.linalg.pinv(gram)  # pinv: zero-area triangles project onto their line
    out = np.empty(len(points))
    for s in range(0, len(points), 64):
        p = points[s:s + 64, None, :]
        r = p - a
        rhs = np.stack([np.sum(r * e1, -1), np.sum(r * e2, -1)], -1)  # (n,F,2)
        uv = np.einsum("fij,nfj->nfi", inv, rhs)
        foot = a + uv[..., :1] * e1 + uv[..., 1:] * e2
        inside = (uv[..., 0] >= 0) & (uv[..., 1] >= 0) & (uv.sum(-1) <= 1)
        plane = np.sum((p - foot) ** 2, axis=-1)
        edges = np.minimum(np.minimum(_segment_dist2(p, tri[:, 0], tri[:, 1]),
                                      _segment_dist2(p, tri[:, 1], tri[:, 2])),
                           _segment_dist2(p, tri[:, 2], tri[:, 0]))
        out[s:s + 64] = np.sqrt(np.where(inside, np.minimum(plane, edges), edges).min(axis=1))
    return out


def winding_number(points: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(N,) generalised winding number of the closed surface around each point."""
    tri = vertices[faces]
    out = np.empty(len(points))
    for s in range(0, len(points), 64):
        r = tri[None] - points[s:s + 64, None, None, :]  # (n,F,3,3)
        ln = np.linalg.norm(r, axis=-1)
        a, b, c = r[:, :, 0], r[:, :, 1], r[:, :, 2]
        det = np.sum(a * np.cross(b, c), axis=-1)
        den = (ln[..., 0] * ln[..., 1] * ln[..., 2] + np.sum(a * b, -1) * ln[..., 2]
               + np.sum(b * c, -1) * ln[..., 0] + np.sum(c * a, -1) * ln[..., 1])
        out[s:s + 64] = np.arctan2(det, den).sum(axis=1) / (2 * np.pi)
    return out


def brute_signed_distance(points: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Brute-force signed distance (negative inside, winding number > 1/2)."""
    d = brute_distance(points, vertices, faces)
    return np.where(winding_number(points, vertices, faces) > 0.5, -d, d)
