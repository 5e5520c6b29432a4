"""Compiled core of the exact wrench-feasibility test for one contact triplet (numba).

Geometry (see :mod:`dexgrasp_env.grasp.feasibility` for the full argument):

1. Plane: ``N = (p2 - p1) x (p3 - p1)``; collinear (or coincident) points -> UNDECIDED (LP).
2. Moment about the axis through two contacts shows every force lies in the plane (``f_i . N = 0``).
3. Each pyramid ``{s(-n + mu(a t1 + b t2)), |a|, |b| <= 1, s >= 0}`` meets that plane in a 2-D
   wedge whose edge rays come from the segment ``mu(a t1.N + b t2.N) = n.N`` inside the square
   ``[-1, 1]^2`` (empty segment -> INFEASIBLE).
4. The six edge rays as planar wrenches ``(f.e1, f.e2, moment/L)`` are the columns of ``A`` (3x6). Feasible iff some ``x >= 0, A x = 0`` has a nonzero entry in each contact's
   pair; the union of supports of the extreme rays of ``{x >= 0, A x = 0}`` decides it. When
   ``rank A = 3`` each extreme ray is (up to scale) the cofactor vector of some 4-column subset
   (four signed 3x3 minors); 15 subsets, 20 distinct minors. ``rank A < 3`` -> UNDECIDED (LP).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

INFEASIBLE = 0
FEASIBLE = 1
UNDECIDED = 2

COLLINEAR_TOL = 1e-7  # sin(angle) between p2-p1 and p3-p1 below this -> LP fallback
RANK_TOL = 1e-9  # max |3x3 minor| of the O(1) columns below this -> rank A < 3 -> LP fallback
SUBSET_TOL = 1e-10  # cofactor vector of a 4-subset below this is treated as rank-deficient
ZERO_TOL = 1e-9  # kernel entries below ZERO_TOL * max entry count as 0 (the tolerance band)
CUT_TOL = 1e-12  # relative slack of the "pyramid meets the plane" test

# The 15 four-column subsets (columns 2m, 2m+1 belong to contact m) and the index of each
# 3-column minor in the list of the 20 ordered triples a < b < c.
_TRIPLES = np.array([(a, b, c) for a in range(6) for b in range(a + 1, 6) for c in range(b + 1, 6)],
                    dtype=np.int64)
_SUBSETS = np.array([(a, b, c, d) for a in range(6) for b in range(a + 1, 6)
                     for c in range(b + 1, 6) for d in range(c + 1, 6)], dtype=np.int64)


def _minor_index(a: int, b: int, c: int) -> int:
    return int(np.flatnonzero((_TRIPLES == (a, b, c)).all(axis=1))[0])


# For subset (a,b,c,d): kernel x_a = +M(bcd), x_b = -M(acd), x_c = +M(abd), x_d = -M(abc).
_COFACTOR = np.array([[_minor_index(s[1], s[2], s[3]), _minor_index(s[0], s[2], s[3]),
                       _minor_index(s[0], s[1], s[3]), _minor_index(s[0], s[1], s[2])]
                      for s in _SUBSETS], dtype=np.int64)
# Subsets that meet all three contacts first: their one-signed vector alone proves feasibility.
_ORDER = np.argsort([-len({int(c) // 2 for c in s}) for s in _SUBSETS], kind="stable")
_SUBSETS = np.ascontiguousarray(_SUBSETS[_ORDER])
_COFACTOR = np.ascontiguousarray(_COFACTOR[_ORDER])


def _schedule() -> np.ndarray:
    """(15, 4) minors first needed by each subset in _ORDER (-1 pads): computed just in time."""
    seen: set[int] = set()
    rows = []
    for cof in _COFACTOR:
        new = [int(q) for q in cof if int(q) not in seen]
        seen.update(new)
        rows.append(new + [-1] * (4 - len(new)))
    return np.array(rows, dtype=np.int64)


_NEW_MINORS = _schedule()


@njit(cache=True)
def meets_plane(Nn, T, m, hx, hy, hz, mu):
    """Whether pyramid m contains a nonzero force orthogonal to h (h need not be unit)."""
    a = T[m, 0, 0] * hx + T[m, 0, 1] * hy + T[m, 0, 2] * hz
    b = T[m, 1, 0] * hx + T[m, 1, 1] * hy + T[m, 1, 2] * hz
    c = Nn[m, 0] * hx + Nn[m, 1] * hy + Nn[m, 2] * hz
    return abs(c) <= mu * (abs(a) + abs(b)) * (1.0 + CUT_TOL)


@njit(cache=True)
def wedge_rays(Nn, T, m, hx, hy, hz, mu, out, col):
    """Edge rays of pyramid m (normal Nn[m], tangents T[m]) cut by the plane of unit normal h.

    Writes out[col], out[col + 1]; returns False when the cut is only the origin.
    """
    a = T[m, 0, 0] * hx + T[m, 0, 1] * hy + T[m, 0, 2] * hz
    b = T[m, 1, 0] * hx + T[m, 1, 1] * hy + T[m, 1, 2] * hz
    c = Nn[m, 0] * hx + Nn[m, 1] * hy + Nn[m, 2] * hz
    if abs(c) > mu * (abs(a) + abs(b)) * (1.0 + CUT_TOL):
        return False
    d = c / mu
    swap = abs(b) > abs(a)
    if swap:
        a, b = b, a
    for e in range(2):  # the segment a*u + b*w = d inside the square; its w = -1 and w = +1 ends
        w = -1.0 if e == 0 else 1.0
        u = (d - w * b) / a
        if u > 1.0 or u < -1.0:
            u = 1.0 if u > 1.0 else -1.0
            if b != 0.0:
                w = min(1.0, max(-1.0, (d - u * a) / b))
        al, be = (w, u) if swap else (u, w)
        for q in range(3):
            out[col + e, q] = -Nn[m, q] + mu * (al * T[m, 0, q] + be * T[m, 1, q])
    return True


@njit(cache=True)
def plane_columns(P, i, j, k, hx, hy, hz, rays, cols):
    """Planar-wrench columns (f.e1, f.e2, (r x f).h / L) of the six rays -> cols (6, 3).

    e1 = unit(p_j - p_i), e2 = h x e1; r is measured from the centroid and L = max |r|. Each ray
    has norm in [1, sqrt(1 + 2 mu^2)] and |moment / L| <= |f|, so the columns are O(1) and need no
    normalisation for the absolute tolerances below.
    """
    ax, ay, az = P[j, 0] - P[i, 0], P[j, 1] - P[i, 1], P[j, 2] - P[i, 2]
    la = np.sqrt(ax * ax + ay * ay + az * az)
    ax, ay, az = ax / la, ay / la, az / la
    bx, by, bz = hy * az - hz * ay, hz * ax - hx * az, hx * ay - hy * ax
    cx = (P[i, 0] + P[j, 0] + P[k, 0]) / 3.0
    cy = (P[i, 1] + P[j, 1] + P[k, 1]) / 3.0
    cz = (P[i, 2] + P[j, 2] + P[k, 2]) / 3.0
    ell2 = 0.0
    for m in range(3):
        v = i if m == 0 else (j if m == 1 else k)
        rx, ry, rz = P[v, 0] - cx, P[v, 1] - cy, P[v, 2] - cz
        x, y = rx * ax + ry * ay + rz * az, rx * bx + ry * by + rz * bz
        ell2 = max(ell2, x * x + y * y)
        for c in (2 * m, 2 * m + 1):
            fx = rays[c, 0] * ax + rays[c, 1] * ay + rays[c, 2] * az
            fy = rays[c, 0] * bx + rays[c, 1] * by + rays[c, 2] * bz
            cols[c, 0], cols[c, 1], cols[c, 2] = fx, fy, x * fy - y * fx
    inv = 1.0 / np.sqrt(ell2)
    for c in range(6):
        cols[c, 2] *= inv


@njit(cache=True)
def kernel_cover(cols, minors, weights):
    """Decide from the columns; ``weights`` (6,) receives a witness x >= 0 with A x = 0.

    Returns FEASIBLE when the one-signed cofactor vectors cover all three contacts, INFEASIBLE when
    they do not, UNDECIDED when rank A < 3 or a near-singular subset could have changed the answer.
    Minors are computed just in time (a feasible triplet usually stops after a few subsets).
    """
    weights[:] = 0.0
    covered = 0
    doubtful = False
    for s in range(15):
        for e in range(4):
            q = _NEW_MINORS[s, e]
            if q >= 0:
                a, b, c = _TRIPLES[q, 0], _TRIPLES[q, 1], _TRIPLES[q, 2]
                minors[q] = (cols[a, 0] * (cols[b, 1] * cols[c, 2] - cols[b, 2] * cols[c, 1])
                             + cols[a, 1] * (cols[b, 2] * cols[c, 0] - cols[b, 0] * cols[c, 2])
                             + cols[a, 2] * (cols[b, 0] * cols[c, 1] - cols[b, 1] * cols[c, 0]))
        k0, k1 = minors[_COFACTOR[s, 0]], -minors[_COFACTOR[s, 1]]
        k2, k3 = minors[_COFACTOR[s, 2]], -minors[_COFACTOR[s, 3]]
        hi = max(max(k0, k1), max(k2, k3))
        lo = min(min(k0, k1), min(k2, k3))
        km = max(hi, -lo)
        if km < SUBSET_TOL:
            doubtful = doubtful or km > 1e-3 * SUBSET_TOL
            continue
        tol = ZERO_TOL * km
        if lo < -tol and hi > tol:
            continue  # mixed signs: not in the nonnegative orthant
        sgn = 1.0 / hi if hi > tol else 1.0 / lo  # makes the entries >= 0, the largest 1
        for e in range(4):
            v = minors[_COFACTOR[s, e]] * (1.0 if e % 2 == 0 else -1.0)
            if abs(v) > tol:
                weights[_SUBSETS[s, e]] += v * sgn
                covered |= 1 << (_SUBSETS[s, e] // 2)
        if covered == 7:
            return FEASIBLE
    if np.max(np.abs(minors)) < RANK_TOL:  # all 20 minors are computed by now
        return UNDECIDED
    return UNDECIDED if doubtful else INFEASIBLE


@njit(cache=True)
def decide_triplet(P, Nn, T, i, j, k, mu, rays, cols, minors, weights):
    """Exact label of contacts (i, j, k): FEASIBLE, INFEASIBLE or UNDECIDED (needs the LP).

    P, Nn: (N, 3) points and unit normals; T: (N, 2, 3) tangents. Scratch: rays (6, 3), cols (6, 3),
    minors (20,), weights (6,). On FEASIBLE, f_m = sum_c weights[c] rays[c] over c // 2 = m is a witness.
    """
    ax, ay, az = P[j, 0] - P[i, 0], P[j, 1] - P[i, 1], P[j, 2] - P[i, 2]
    bx, by, bz = P[k, 0] - P[i, 0], P[k, 1] - P[i, 1], P[k, 2] - P[i, 2]
    hx, hy, hz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    la = ax * ax + ay * ay + az * az
    lb = bx * bx + by * by + bz * bz
    lh = np.sqrt(hx * hx + hy * hy + hz * hz)
    if la == 0.0 or lb == 0.0 or lh <= COLLINEAR_TOL * np.sqrt(la * lb):
        return UNDECIDED
    if not (meets_plane(Nn, T, i, hx, hy, hz, mu) and meets_plane(Nn, T, j, hx, hy, hz, mu)
            and meets_plane(Nn, T, k, hx, hy, hz, mu)):
        return INFEASIBLE  # cheap pruning: some pyramid touches the contact plane only at 0
    hx, hy, hz = hx / lh, hy / lh, hz / lh
    if not (wedge_rays(Nn, T, i, hx, hy, hz, mu, rays, 0)
            and wedge_rays(Nn, T, j, hx, hy, hz, mu, rays, 2)
            and wedge_rays(Nn, T, k, hx, hy, hz, mu, rays, 4)):
        return INFEASIBLE
    plane_columns(P, i, j, k, hx, hy, hz, rays, cols)
    return kernel_cover(cols, minors, weights)


# Parallel drivers live in this file on purpose: numba's on-disk cache is keyed by the source file
# of each function only, so drivers in another file would keep a stale copy of the kernel.


@njit(cache=True, parallel=True)
def decide_batch(P, Nn, T, mu, witness):
    """Labels (B,) int8 of triplets (3b, 3b+1, 3b+2) of P (3B, 3); witness (B, 3, 3) forces."""
    nb = P.shape[0] // 3
    out = np.empty(nb, dtype=np.int8)
    for b in prange(nb):
        rays, cols = np.empty((6, 3)), np.empty((6, 3))
        minors, weights = np.empty(20), np.empty(6)
        lab = decide_triplet(P, Nn, T, 3 * b, 3 * b + 1, 3 * b + 2, mu, rays, cols, minors, weights)
        out[b] = lab
        witness[b] = 0.0
        if lab == FEASIBLE:
            for c in range(6):
                witness[b, c // 2] += weights[c] * rays[c]
    return out


@njit(cache=True, parallel=True)
def decide_pairs(P, Nn, T, mu, pairs, offsets, out):
    """Labels of every triplet (i, j, k > j) for each pair row; out[offsets[p] + k - j - 1]."""
    n = P.shape[0]
    for p in prange(pairs.shape[0]):
        i, j = pairs[p, 0], pairs[p, 1]
        rays, cols = np.empty((6, 3)), np.empty((6, 3))
        minors, weights = np.empty(20), np.empty(6)
        for k in range(j + 1, n):
            out[offsets[p] + k - j - 1] = decide_triplet(P, Nn, T, i, j, k, mu, rays, cols, minors,
                                                         weights)
    return out
