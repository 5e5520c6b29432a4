"""Compiled core of the exact point-to-mesh distance (numba): a bounding-volume hierarchy over the
triangles and an exact float64 closest-point query.

* :func:`build_bvh`: median split on the longest centroid axis down to ``LEAF_SIZE`` triangles;
  node boxes are the triangles' exact bounds padded by ``BOX_PAD`` of the mesh size, so pruning
  by box distance can only keep too much, never drop the closest triangle.
* :func:`closest_on_triangle`: the closest point of a triangle and its feature (face interior,
  edge AB/BC/CA, vertex A/B/C) from the signs of the barycentric Voronoi-region tests.
* :func:`query`: per point (parallel), the closest triangle, point and feature; the caller turns
  the feature into a sign with the angle-weighted pseudo-normal (exact for watertight meshes).

Everything lives in this file: numba's on-disk cache is keyed by each function's own source file.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

LEAF_SIZE = 4
BOX_PAD = 1e-9  # node boxes grow by this fraction of the mesh diagonal (conservative pruning)
FLAT = 1e-16  # sin^2(angle at a) below this: the triangle is treated as its three edges
STACK = 128  # traversal stack (median splits: depth ~ log2(F / LEAF_SIZE))
FACE, EDGE_AB, EDGE_BC, EDGE_CA, VERT_A, VERT_B, VERT_C = 0, 1, 2, 3, 4, 5, 6

_JIT = {"cache": True, "error_model": "numpy"}


@njit(**_JIT)
def build_bvh(lo, hi, cen, pad):
    """Tree over boxes lo, hi (F, 3) with centroids cen (F, 3); pad (m) grows every node box.

    Returns (order (F,) triangle index per leaf slot, node_lo (M, 3), node_hi (M, 3),
    child (M,) first child (second = child + 1) or -1 for a leaf, start (M,), count (M,)).
    """
    f = lo.shape[0]
    order = np.arange(f)
    cap = 2 * f + 1
    node_lo, node_hi = np.empty((cap, 3)), np.empty((cap, 3))
    child, start, count = np.full(cap, -1), np.zeros(cap, np.int64), np.zeros(cap, np.int64)
    todo = np.empty((cap, 3), np.int64)
    todo[0, 0], todo[0, 1], todo[0, 2] = 0, 0, f
    top, nodes = 1, 1
    while top > 0:
        top -= 1
        node, s, e = todo[top, 0], todo[top, 1], todo[top, 2]
        sub = order[s:e]
        for a in range(3):
            node_lo[node, a] = lo[sub, a].min() - pad
            node_hi[node, a] = hi[sub, a].max() + pad
        start[node], count[node] = s, e - s
        spread = np.array([cen[sub, a].max() - cen[sub, a].min() for a in range(3)])
        if e - s <= LEAF_SIZE or spread.max() == 0.0:
            continue
        axis = int(np.argmax(spread))
        order[s:e] = sub[np.argsort(cen[sub, axis], kind="mergesort")]
        mid = (s + e) // 2
        child[node] = nodes
        todo[top, 0], todo[top, 1], todo[top, 2] = nodes, s, mid
        todo[top + 1, 0], todo[top + 1, 1], todo[top + 1, 2] = nodes + 1, mid, e
        top, nodes = top + 2, nodes + 2
    return order, node_lo[:nodes], node_hi[:nodes], child[:nodes], start[:nodes], count[:nodes]


@njit(inline="always", **_JIT)
def box_dist2(px, py, pz, lo, hi, node):
    """Squared distance from p to the box of a node (0 inside)."""
    dx = max(lo[node, 0] - px, 0.0, px - hi[node, 0])
    dy = max(lo[node, 1] - py, 0.0, py - hi[node, 1])
    dz = max(lo[node, 2] - pz, 0.0, pz - hi[node, 2])
    return dx * dx + dy * dy + dz * dz


@njit(inline="always", **_JIT)
def dot(ax, ay, az, bx, by, bz):
    return ax * bx + ay * by + az * bz


@njit(**_JIT)
def closest_on_triangle(p, a, b, c):
    """Closest point (x, y, z) of triangle abc to p (all (3,)) and its feature code.

    Voronoi regions of the vertices, then edges, from the barycentric sign tests ``d1..d6``; in the
    face region the point is projected onto the plane (error ~ eps |p - a| / sin(angle), better
    conditioned than barycentric weights on slivers). A triangle with sin^2 of its angle at a
    below ``FLAT`` is treated as its three edges (it is at most 1e-8 of its size thick).
    """
    abx, aby, abz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    acx, acy, acz = c[0] - a[0], c[1] - a[1], c[2] - a[2]
    nx, ny, nz = aby * acz - abz * acy, abz * acx - abx * acz, abx * acy - aby * acx
    nn = nx * nx + ny * ny + nz * nz
    if not nn > FLAT * dot(abx, aby, abz, abx, aby, abz) * dot(acx, acy, acz, acx, acy, acz):
        return closest_on_edges(p, a, b, c)
    apx, apy, apz = p[0] - a[0], p[1] - a[1], p[2] - a[2]
    d1, d2 = dot(abx, aby, abz, apx, apy, apz), dot(acx, acy, acz, apx, apy, apz)
    if d1 <= 0.0 and d2 <= 0.0:
        return a[0], a[1], a[2], VERT_A
    bpx, bpy, bpz = p[0] - b[0], p[1] - b[1], p[2] - b[2]
    d3, d4 = dot(abx, aby, abz, bpx, bpy, bpz), dot(acx, acy, acz, bpx, bpy, bpz)
    if d3 >= 0.0 and d4 <= d3:
        return b[0], b[1], b[2], VERT_B
    cpx, cpy, cpz = p[0] - c[0], p[1] - c[1], p[2] - c[2]
    d5, d6 = dot(abx, aby, abz, cpx, cpy, cpz), dot(acx, acy, acz, cpx, cpy, cpz)
    if d6 >= 0.0 and d5 <= d6:
        return c[0], c[1], c[2], VERT_C
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        t = d1 / (d1 - d3)
        return a[0] + t * abx, a[1] + t * aby, a[2] + t * abz, EDGE_AB
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        t = d2 / (d2 - d6)
        return a[0] + t * acx, a[1] + t * acy, a[2] + t * acz, EDGE_CA
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and d4 - d3 >= 0.0 and d5 - d6 >= 0.0:
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return b[0] + t * (c[0] - b[0]), b[1] + t * (c[1] - b[1]), b[2] + t * (c[2] - b[2]), EDGE_BC
    h = dot(apx, apy, apz, nx, ny, nz) / nn
    return p[0] - h * nx, p[1] - h * ny, p[2] - h * nz, FACE


@njit(**_JIT)
def closest_on_edges(p, a, b, c):
    """Closest point on the three edges of a (degenerate) triangle, with its edge code."""
    best, bx, by, bz, code = np.inf, 0.0, 0.0, 0.0, EDGE_AB
    for e in range(3):
        u, v = (a, b) if e == 0 else ((b, c) if e == 1 else (c, a))
        dx, dy, dz = v[0] - u[0], v[1] - u[1], v[2] - u[2]
        dd = dot(dx, dy, dz, dx, dy, dz)
        t = 0.0 if dd == 0.0 else min(1.0, max(0.0, dot(p[0] - u[0], p[1] - u[1], p[2] - u[2],
                                                        dx, dy, dz) / dd))
        qx, qy, qz = u[0] + t * dx, u[1] + t * dy, u[2] + t * dz
        d2 = (p[0] - qx) ** 2 + (p[1] - qy) ** 2 + (p[2] - qz) ** 2
        if d2 < best:
            best, bx, by, bz, code = d2, qx, qy, qz, (EDGE_AB, EDGE_BC, EDGE_CA)[e]
    return bx, by, bz, code


@njit(**_JIT)
def query_one(p, tri, node_lo, node_hi, child, start, count, stack, out_c):
    """Closest leaf slot and feature code for point p (3,); its closest point -> out_c (3,)."""
    best, slot, feat = np.inf, -1, -1
    stack[0], top = 0, 1
    while top > 0:
        top -= 1
        node = stack[top]
        if box_dist2(p[0], p[1], p[2], node_lo, node_hi, node) > best:
            continue
        if child[node] < 0:
            for s in range(start[node], start[node] + count[node]):
                x, y, z, code = closest_on_triangle(p, tri[s, 0], tri[s, 1], tri[s, 2])
                d2 = (p[0] - x) ** 2 + (p[1] - y) ** 2 + (p[2] - z) ** 2
                if d2 < best:
                    best, slot, feat = d2, s, code
                    out_c[0], out_c[1], out_c[2] = x, y, z
            continue
        l, r = child[node], child[node] + 1
        dl = box_dist2(p[0], p[1], p[2], node_lo, node_hi, l)
        dr = box_dist2(p[0], p[1], p[2], node_lo, node_hi, r)
        near, far = (l, r) if dl <= dr else (r, l)
        stack[top], stack[top + 1] = far, near  # near is popped first
        top += 2
    return slot, feat


@njit(parallel=True, **_JIT)
def query(points, tri, pseudo, node_lo, node_hi, child, start, count, dist, signs):
    """Unsigned distance dist (N,) and pseudo-normal sign signs (N,) (+1 outside, -1 inside, 0 on
    the surface) of points (N, 3) to triangles tri (F, 3, 3) in leaf order; pseudo (F, 7, 3) holds
    each slot's pseudo-normals by feature code."""
    n = points.shape[0]
    nblk = (n + 255) // 256
    for blk in prange(nblk):
        stack, c = np.empty(STACK, np.int64), np.empty(3)
        for q in range(blk * 256, min(n, blk * 256 + 256)):
            p = points[q]
            slot, feat = query_one(p, tri, node_lo, node_hi, child, start, count, stack, c)
            dx, dy, dz = p[0] - c[0], p[1] - c[1], p[2] - c[2]
            dist[q] = math.sqrt(dx * dx + dy * dy + dz * dz)
            s = dot(dx, dy, dz, pseudo[slot, feat, 0], pseudo[slot, feat, 1], pseudo[slot, feat, 2])
            signs[q] = 1.0 if s > 0.0 else (-1.0 if s < 0.0 else 0.0)


@njit(parallel=True, **_JIT)
def query_closest(points, tri, node_lo, node_hi, child, start, count, closest, slots, feats):
    """Closest points closest (N, 3), leaf slots slots (N,) and feature codes feats (N,) of points
    (N, 3) on triangles tri (F, 3, 3) in leaf order (the same traversal as :func:`query`)."""
    n = points.shape[0]
    nblk = (n + 255) // 256
    for blk in prange(nblk):
        stack = np.empty(STACK, np.int64)
        for q in range(blk * 256, min(n, blk * 256 + 256)):
            slots[q], feats[q] = query_one(points[q], tri, node_lo, node_hi, child, start, count,
                                           stack, closest[q])
