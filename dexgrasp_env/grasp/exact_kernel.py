"""Compiled core of the exact wrench-feasibility test for contact triplets (numba).

Geometry (see :mod:`dexgrasp_env.grasp.feasibility` for the full argument):

1. Plane of ``p_i, p_j, p_k``; collinear (or coincident) points -> UNDECIDED (LP).
2. Moment about the axis through two contacts shows every force lies in the plane (``f . h = 0``).
3. Each pyramid ``{s(-n + mu(a t1 + b t2)), |a|, |b| <= 1, s >= 0}`` meets that plane in a 2-D
   wedge whose edge rays come from the segment ``mu(a t1.h + b t2.h) = n.h`` inside the square
   ``[-1, 1]^2`` (empty segment -> INFEASIBLE).
4. The six edge rays as planar wrenches ``(f.e1, f.e2, moment / L)`` are the columns of ``A``
   (3x6). Feasible iff some ``x >= 0, A x = 0`` has a nonzero entry in each contact's pair; the
   union of supports of the extreme rays of ``{x >= 0, A x = 0}`` decides it. When ``rank A = 3``
   each extreme ray is (up to scale) the cofactor vector of some 4-column subset (four signed 3x3
   minors); 15 subsets, 20 distinct minors. ``rank A < 3`` -> UNDECIDED (LP).

Speed (the exhaustive filter labels ~2.8M triplets per object and mu): what depends only on the
pair ``(i, j)`` is computed once per pair (:func:`pair_frame`): ``e1 = unit(p_j - p_i)``, a unit
basis ``u, v`` orthogonal to ``e1`` and the dot products of both contacts' ``n, t1, t2`` with
``e1, u, v``. For each ``k`` the plane is fixed by ``(b.u, b.v)``, ``b = p_k - p_i``:
``e2 = unit(b.u u + b.v v)``, ``h = e1 x e2``; the pyramid tests and wedges are scale-free and use
``h' = b.u v - b.v u``. Moments are about ``p_i`` (a row operation of determinant 1 on ``A``:
minors unchanged); the 20 minors come from the 15 2x2 force determinants. :func:`triplet_label`
is branch-free (every stage is computed, the label selected at the end), so the loop over ``k``
compiles to SIMD code; arrays are structure-of-arrays ``(3, N)`` / ``(6, N)`` for that reason.
No fast-math: every operation is IEEE-rounded in a fixed order, so the scalar path
(:func:`decide_batch`) and the SIMD path (:func:`label_rows`) give bit-identical labels.

Every function lives in this file on purpose: numba's on-disk cache is keyed by the source file of
each function only, so a driver in another file would keep a stale copy of the kernel.
"""

from __future__ import annotations

import math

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
PAIR_SIZE = 32  # pair frame: e1, u, v, |p_j - p_i|, valid, 2 contacts x 3 vectors x 3, p_i

# The unrolled indices, by name (numba keeps tuples and scalars in registers, so the kernel indexes
# them by number; this is the map):
# - pair frame ``f`` / ``pf`` (PAIR_SIZE,): f[0:3] e1, f[3:6] u, f[6:9] v, f[9] |p_j - p_i|,
#   f[10] valid (0 when p_i == p_j), f[11 + 9 s + 3 q + r] = X . (e1, u, v)[r] for the vector
#   X = (n, t1, t2)[q] of contact s = 0 (i) or 1 (j), f[29:32] p_i.
#   So f[12], f[13] are n_i . (u, v); f[15], f[16] t1_i . (u, v); f[18], f[19] t2_i . (u, v);
#   f[21], f[22], f[24], f[25], f[27], f[28] the same for contact j.
# - contact tuple ``kc`` (12,): kc[0:3] p_k, kc[3:6] n_k, kc[6:9] t1_k, kc[9:12] t2_k.
# - wedge ``w`` (4,): (alpha1, beta1, alpha2, beta2), the square coordinates of the two edge rays.
# - minors ``m`` (20,): m[t] is the 3x3 minor of A's columns _TRIPLES[t] (a < b < c, columns 2s and
#   2s + 1 are contact s's two edge rays); cover_label's 15 subset_bits calls are the 15 rows of
#   _SUBSETS with the cofactor indices of _COFACTOR and the contact bits (1, 2, 4) of each column.

_JIT = {"cache": True, "error_model": "numpy"}  # numpy error model: x / 0 gives inf, no branch
_INLINE = {**_JIT, "inline": "always"}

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
# Subsets that meet all three contacts first (the order :func:`cover_label` spells out).
_ORDER = np.argsort([-len({int(c) // 2 for c in s}) for s in _SUBSETS], kind="stable")
_SUBSETS = np.ascontiguousarray(_SUBSETS[_ORDER])
_COFACTOR = np.ascontiguousarray(_COFACTOR[_ORDER])


def soa(points: np.ndarray, normals: np.ndarray, tangents: np.ndarray):
    """(N,3), (N,3), (N,2,3) -> contiguous (3,N), (3,N), (6,N) arrays for the kernels."""
    return (np.ascontiguousarray(points.T), np.ascontiguousarray(normals.T),
            np.ascontiguousarray(tangents.reshape(-1, 6).T))


@njit(**_JIT)
def pair_frame(PS, NS, TS, i, j, pf):
    """Per-pair constants of contacts i, j -> pf (PAIR_SIZE,); pf[10] = 0 marks p_i == p_j.

    pf[0:3] e1 = unit(p_j - p_i), pf[3:6] u, pf[6:9] v (e1, u, v right-handed orthonormal),
    pf[9] |p_j - p_i|; pf[11 + 9 s + 3 q + r] = X.(e1, u, v)[r] for X = (n, t1, t2)[q] of contact
    (i, j)[s]; pf[29:32] = p_i.
    """
    ax, ay, az = PS[0, j] - PS[0, i], PS[1, j] - PS[1, i], PS[2, j] - PS[2, i]
    la2 = ax * ax + ay * ay + az * az
    pf[:] = 0.0
    pf[29], pf[30], pf[31] = PS[0, i], PS[1, i], PS[2, i]
    if la2 == 0.0:
        return
    la = math.sqrt(la2)
    ex, ey, ez = ax / la, ay / la, az / la
    gx, gy, gz = 0.0, 0.0, 0.0  # the world axis least aligned with e1
    if abs(ex) <= abs(ey) and abs(ex) <= abs(ez):
        gx = 1.0
    elif abs(ey) <= abs(ez):
        gy = 1.0
    else:
        gz = 1.0
    d = gx * ex + gy * ey + gz * ez
    ux, uy, uz = gx - d * ex, gy - d * ey, gz - d * ez
    lu = math.sqrt(ux * ux + uy * uy + uz * uz)
    ux, uy, uz = ux / lu, uy / lu, uz / lu
    vx, vy, vz = ey * uz - ez * uy, ez * ux - ex * uz, ex * uy - ey * ux
    pf[0], pf[1], pf[2], pf[3], pf[4], pf[5] = ex, ey, ez, ux, uy, uz
    pf[6], pf[7], pf[8], pf[9], pf[10] = vx, vy, vz, la, 1.0
    for s in range(2):
        m = i if s == 0 else j
        for q in range(3):
            x0, x1, x2 = (NS[0, m], NS[1, m], NS[2, m]) if q == 0 else \
                (TS[3 * q - 3, m], TS[3 * q - 2, m], TS[3 * q - 1, m])
            base = 11 + 9 * s + 3 * q
            pf[base] = x0 * ex + x1 * ey + x2 * ez
            pf[base + 1] = x0 * ux + x1 * uy + x2 * uz
            pf[base + 2] = x0 * vx + x1 * vy + x2 * vz


@njit(**_INLINE)
def meets(c, a, b, mu):
    """Whether the pyramid contains a nonzero force orthogonal to h: c = n.h, a, b = t1.h, t2.h."""
    return abs(c) <= mu * (abs(a) + abs(b)) * (1.0 + CUT_TOL)


@njit(**_INLINE)
def wedge_end(d, a, b, w):
    """End (u, w) of the segment a u + b w = d in the square [-1, 1]^2 starting from side w."""
    u = (d - w * b) / a
    uc = min(1.0, max(-1.0, u))
    w2 = min(1.0, max(-1.0, (d - uc * a) / b))
    return uc, (w2 if (uc != u) & (b != 0.0) else w)


@njit(**_INLINE)
def wedge(c, a, b, mu):
    """Edge rays of a pyramid cut by the plane (c, a, b = n.h, t1.h, t2.h, any positive scale).

    Returns (alpha1, beta1, alpha2, beta2): the rays are ``-n + mu (alpha t1 + beta t2)``.
    Meaningful only where :func:`meets` holds (then max(|a|, |b|) > 0).
    """
    d = c / mu
    sw = abs(b) > abs(a)
    big, small = (b if sw else a), (a if sw else b)
    u1, w1 = wedge_end(d, big, small, -1.0)
    u2, w2 = wedge_end(d, big, small, 1.0)
    return (w1 if sw else u1), (u1 if sw else w1), (w2 if sw else u2), (u2 if sw else w2)


@njit(**_INLINE)
def ray_xy(al, be, mu, ne1, ne2, t1e1, t1e2, t2e1, t2e2):
    """In-plane coordinates (f.e1, f.e2) of the ray -n + mu (al t1 + be t2)."""
    return -ne1 + mu * (al * t1e1 + be * t2e1), -ne2 + mu * (al * t1e2 + be * t2e2)


@njit(**_INLINE)
def pair_rays(x, cu, cv, mu, w):
    """In-plane (x, y) of the two rays of a pair contact; x = its 9 frame dots
    (n.e1, n.u, n.v, t1.e1, t1.u, t1.v, t2.e1, t2.u, t2.v), w its wedge coefficients."""
    ne2, t1e2, t2e2 = cu * x[1] + cv * x[2], cu * x[4] + cv * x[5], cu * x[7] + cv * x[8]
    x1, y1 = ray_xy(w[0], w[1], mu, x[0], ne2, x[3], t1e2, x[6], t2e2)
    x2, y2 = ray_xy(w[2], w[3], mu, x[0], ne2, x[3], t1e2, x[6], t2e2)
    return x1, y1, x2, y2


@njit(**_INLINE)
def k_rays(kc, f, cu, cv, mu, w):
    """In-plane (x, y) of the two rays of contact k (kc = p, n, t1, t2); e2 = cu u + cv v."""
    ex, ey, ez = f[0], f[1], f[2]
    fx, fy, fz = cu * f[3] + cv * f[6], cu * f[4] + cv * f[7], cu * f[5] + cv * f[8]
    ne1 = kc[3] * ex + kc[4] * ey + kc[5] * ez
    ne2 = kc[3] * fx + kc[4] * fy + kc[5] * fz
    t1e1 = kc[6] * ex + kc[7] * ey + kc[8] * ez
    t1e2 = kc[6] * fx + kc[7] * fy + kc[8] * fz
    t2e1 = kc[9] * ex + kc[10] * ey + kc[11] * ez
    t2e2 = kc[9] * fx + kc[10] * fy + kc[11] * fz
    x1, y1 = ray_xy(w[0], w[1], mu, ne1, ne2, t1e1, t1e2, t2e1, t2e2)
    x2, y2 = ray_xy(w[2], w[3], mu, ne1, ne2, t1e1, t1e2, t2e1, t2e2)
    return x1, y1, x2, y2


@njit(**_INLINE)
def plane_minors(kc, f, mu, qx, bu, bv, s2, wi, wj, wk):
    """The 20 3x3 minors of A (lexicographic column triples) as a tuple.

    Columns are the planar wrenches (f.e1, f.e2, (q x f) / L) of the six rays, moments about p_i
    (q_i = 0, q_j = (|p_j - p_i|, 0), q_k = (b.e1, |b x e1|)), L the largest distance of a contact
    from the centroid. Each ray has norm in [1, sqrt(1 + 2 mu^2)] and |moment / L| <= 2 |f|, so
    the columns are O(1) for the absolute tolerances. Minors from the 2x2 force determinants.
    """
    sb = math.sqrt(s2)
    cu, cv = bu / sb, bv / sb  # e2 = cu u + cv v
    x0, y0, x1, y1 = pair_rays(f[11:20], cu, cv, mu, wi)
    x2, y2, x3, y3 = pair_rays(f[20:29], cu, cv, mu, wj)
    x4, y4, x5, y5 = k_rays(kc, f, cu, cv, mu, wk)
    la = f[9]
    cx, cy = (la + qx) / 3.0, sb / 3.0
    ell2 = max(cx * cx + cy * cy, max((la - cx) * (la - cx) + cy * cy,
                                      (qx - cx) * (qx - cx) + (sb - cy) * (sb - cy)))
    il = 1.0 / math.sqrt(ell2)
    z2, z3 = la * y2 * il, la * y3 * il
    z4, z5 = (qx * y4 - sb * x4) * il, (qx * y5 - sb * x5) * il
    d01, d02, d03, d04, d05 = x0 * y1 - y0 * x1, x0 * y2 - y0 * x2, x0 * y3 - y0 * x3, \
        x0 * y4 - y0 * x4, x0 * y5 - y0 * x5
    d12, d13, d14, d15 = x1 * y2 - y1 * x2, x1 * y3 - y1 * x3, x1 * y4 - y1 * x4, x1 * y5 - y1 * x5
    d23, d24, d25 = x2 * y3 - y2 * x3, x2 * y4 - y2 * x4, x2 * y5 - y2 * x5
    d34, d35, d45 = x3 * y4 - y3 * x4, x3 * y5 - y3 * x5, x4 * y5 - y4 * x5
    return (z2 * d01, z3 * d01, z4 * d01, z5 * d01,
            - z2 * d03 + z3 * d02, - z2 * d04 + z4 * d02, - z2 * d05 + z5 * d02,
            - z3 * d04 + z4 * d03, - z3 * d05 + z5 * d03, - z4 * d05 + z5 * d04,
            - z2 * d13 + z3 * d12, - z2 * d14 + z4 * d12, - z2 * d15 + z5 * d12,
            - z3 * d14 + z4 * d13, - z3 * d15 + z5 * d13, - z4 * d15 + z5 * d14,
            z2 * d34 - z3 * d24 + z4 * d23, z2 * d35 - z3 * d25 + z5 * d23,
            z2 * d45 - z4 * d25 + z5 * d24, z3 * d45 - z4 * d35 + z5 * d34)


@njit(**_INLINE)
def subset_bits(k0, k1, k2, k3, b0, b1, b2, b3):
    """(contacts covered (bit mask), doubtful) for one 4-subset's cofactor vector k0..k3 whose
    entries belong to contacts with bits b0..b3. Branch-free form of one pass of
    :func:`kernel_cover`."""
    hi = max(max(k0, k1), max(k2, k3))
    lo = min(min(k0, k1), min(k2, k3))
    km = max(hi, -lo)
    tol = ZERO_TOL * km
    dead = (km < SUBSET_TOL) | ((lo < -tol) & (hi > tol))  # rank-deficient or mixed signs
    bits = ((b0 if abs(k0) > tol else 0) | (b1 if abs(k1) > tol else 0)
            | (b2 if abs(k2) > tol else 0) | (b3 if abs(k3) > tol else 0))
    return (0 if dead else bits), (km < SUBSET_TOL) & (km > 1e-3 * SUBSET_TOL)


@njit(**_INLINE)
def cover_label(m):
    """Label from the 20 minors: FEASIBLE when the one-signed cofactor vectors of the 15 subsets
    cover all three contacts, INFEASIBLE when they do not, UNDECIDED when rank A < 3 or a
    near-singular subset could have changed the answer. Same decision as :func:`kernel_cover`."""
    c0, q0 = subset_bits(m[11], -m[5], m[2], -m[0], 1, 1, 2, 4)
    c1, q1 = subset_bits(m[12], -m[6], m[3], -m[0], 1, 1, 2, 4)
    c2, q2 = subset_bits(m[13], -m[7], m[2], -m[1], 1, 1, 2, 4)
    c3, q3 = subset_bits(m[14], -m[8], m[3], -m[1], 1, 1, 2, 4)
    c4, q4 = subset_bits(m[16], -m[7], m[5], -m[4], 1, 2, 2, 4)
    c5, q5 = subset_bits(m[17], -m[8], m[6], -m[4], 1, 2, 2, 4)
    c6, q6 = subset_bits(m[18], -m[9], m[6], -m[5], 1, 2, 4, 4)
    c7, q7 = subset_bits(m[19], -m[9], m[8], -m[7], 1, 2, 4, 4)
    c8, q8 = subset_bits(m[16], -m[13], m[11], -m[10], 1, 2, 2, 4)
    c9, q9 = subset_bits(m[17], -m[14], m[12], -m[10], 1, 2, 2, 4)
    c10, q10 = subset_bits(m[18], -m[15], m[12], -m[11], 1, 2, 4, 4)
    c11, q11 = subset_bits(m[19], -m[15], m[14], -m[13], 1, 2, 4, 4)
    c12, q12 = subset_bits(m[10], -m[4], m[1], -m[0], 1, 1, 2, 2)
    c13, q13 = subset_bits(m[15], -m[9], m[3], -m[2], 1, 1, 4, 4)
    c14, q14 = subset_bits(m[19], -m[18], m[17], -m[16], 2, 2, 4, 4)
    covered = c0 | c1 | c2 | c3 | c4 | c5 | c6 | c7 | c8 | c9 | c10 | c11 | c12 | c13 | c14
    doubtful = q0 | q1 | q2 | q3 | q4 | q5 | q6 | q7 | q8 | q9 | q10 | q11 | q12 | q13 | q14
    big = max(max(max(abs(m[0]), abs(m[1])), max(abs(m[2]), abs(m[3]))),
              max(max(abs(m[4]), abs(m[5])), max(abs(m[6]), abs(m[7]))),
              max(max(abs(m[8]), abs(m[9])), max(abs(m[10]), abs(m[11]))),
              max(max(abs(m[12]), abs(m[13])), max(abs(m[14]), abs(m[15]))),
              max(max(abs(m[16]), abs(m[17])), max(abs(m[18]), abs(m[19]))))
    rest = UNDECIDED if (big < RANK_TOL) | doubtful else INFEASIBLE
    return FEASIBLE if covered == 7 else rest


@njit(**_INLINE)
def frame_tuple(pf):
    """The pair frame array (PAIR_SIZE,) as a tuple (keeps the compiled k loop free of arrays)."""
    return (pf[0], pf[1], pf[2], pf[3], pf[4], pf[5], pf[6], pf[7], pf[8], pf[9], pf[10],
            pf[11], pf[12], pf[13], pf[14], pf[15], pf[16], pf[17], pf[18], pf[19], pf[20],
            pf[21], pf[22], pf[23], pf[24], pf[25], pf[26], pf[27], pf[28], pf[29], pf[30], pf[31])


@njit(**_INLINE)
def contact(PS, NS, TS, k):
    """Contact k as a 12-tuple (p, n, t1, t2) from the (3, N), (3, N), (6, N) arrays."""
    return (PS[0, k], PS[1, k], PS[2, k], NS[0, k], NS[1, k], NS[2, k],
            TS[0, k], TS[1, k], TS[2, k], TS[3, k], TS[4, k], TS[5, k])


@njit(**_INLINE)
def triplet_evidence(f, kc, mu):
    """Everything the label of contacts (i, j, k) rests on: f = frame_tuple of (i, j), kc = contact k.

    Returns (undecided: collinear or coincident, cut: all three pyramids meet the plane, minors
    (20-tuple), wedges of i, j, k (4-tuples alpha1, beta1, alpha2, beta2)). Branch-free: minors and
    wedges are garbage (possibly NaN) unless cut and not undecided.
    """
    bx, by, bz = kc[0] - f[29], kc[1] - f[30], kc[2] - f[31]
    lb2 = bx * bx + by * by + bz * bz
    bu = bx * f[3] + by * f[4] + bz * f[5]
    bv = bx * f[6] + by * f[7] + bz * f[8]
    s2 = bu * bu + bv * bv  # |b x e1|^2
    undecided = (f[10] == 0.0) | (lb2 == 0.0) | (s2 <= (COLLINEAR_TOL * COLLINEAR_TOL) * lb2)
    # X.h' = bu X.v - bv X.u for the pair's contacts
    ci, ai, bi = bu * f[13] - bv * f[12], bu * f[16] - bv * f[15], bu * f[19] - bv * f[18]
    cj, aj, bj = bu * f[22] - bv * f[21], bu * f[25] - bv * f[24], bu * f[28] - bv * f[27]
    hx, hy, hz = bu * f[6] - bv * f[3], bu * f[7] - bv * f[4], bu * f[8] - bv * f[5]
    ck = kc[3] * hx + kc[4] * hy + kc[5] * hz
    ak = kc[6] * hx + kc[7] * hy + kc[8] * hz
    bk = kc[9] * hx + kc[10] * hy + kc[11] * hz
    cut = meets(ci, ai, bi, mu) & meets(cj, aj, bj, mu) & meets(ck, ak, bk, mu)
    wi, wj, wk = wedge(ci, ai, bi, mu), wedge(cj, aj, bj, mu), wedge(ck, ak, bk, mu)
    qx = bx * f[0] + by * f[1] + bz * f[2]
    m = plane_minors(kc, f, mu, qx, bu, bv, s2, wi, wj, wk)
    return undecided, cut, m, wi, wj, wk


@njit(**_INLINE)
def final_label(undecided, cut, m):
    """UNDECIDED for collinear triplets, INFEASIBLE when a pyramid misses the plane, else
    :func:`cover_label` of the minors."""
    lab = cover_label(m)
    lab = lab if cut else INFEASIBLE
    return UNDECIDED if undecided else lab


@njit(**_INLINE)
def triplet_label(f, kc, mu):
    """Exact label (FEASIBLE, INFEASIBLE, UNDECIDED) of (i, j, k): see :func:`triplet_evidence`."""
    undecided, cut, m, _, _, _ = triplet_evidence(f, kc, mu)
    return final_label(undecided, cut, m)


@njit(**_JIT)
def kernel_cover(minors, weights):
    """The loop form of :func:`cover_label` that also builds the witness: ``weights`` (6,)
    receives x >= 0 with A x = 0 (sum of the one-signed cofactor vectors, each scaled to max 1).
    """
    weights[:] = 0.0
    covered = 0
    doubtful = False
    for s in range(15):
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
    if np.max(np.abs(minors)) < RANK_TOL:
        return UNDECIDED
    return UNDECIDED if doubtful else INFEASIBLE


@njit(**_JIT)
def decide_one(PS, NS, TS, mu, b, pf, minors, weights, witness):
    """Label of triplet (3b, 3b+1, 3b+2); a FEASIBLE one's witness forces -> witness[b] (3, 3).

    The witness is f_m = sum_c x_c (-n_m + mu (alpha_c t1_m + beta_c t2_m)) over the two rays c of
    contact m, with x from :func:`kernel_cover`: exact equilibrium, every contact loaded.
    """
    pair_frame(PS, NS, TS, 3 * b, 3 * b + 1, pf)
    undecided, cut, m, wi, wj, wk = triplet_evidence(frame_tuple(pf), contact(PS, NS, TS, 3 * b + 2),
                                                     mu)
    lab = final_label(undecided, cut, m)
    witness[b] = 0.0
    if lab == FEASIBLE:
        w = wi + wj + wk
        for q in range(20):
            minors[q] = m[q]
        kernel_cover(minors, weights)
        for c in range(6):
            v = 3 * b + c // 2
            al, be = w[2 * c], w[2 * c + 1]
            for q in range(3):
                ray = -NS[q, v] + mu * (al * TS[q, v] + be * TS[3 + q, v])
                witness[b, c // 2, q] += weights[c] * ray
    return lab


@njit(parallel=True, **_JIT)
def decide_batch(PS, NS, TS, mu, witness):
    """Labels (B,) int8 of triplets (3b, 3b+1, 3b+2) of PS (3, 3B); witness (B, 3, 3) forces."""
    nb = PS.shape[1] // 3
    out = np.empty(nb, dtype=np.int8)
    for b in prange(nb):
        pf, minors, weights = np.empty(PAIR_SIZE), np.empty(20), np.empty(6)
        out[b] = decide_one(PS, NS, TS, mu, b, pf, minors, weights, witness)
    return out


@njit(**_JIT)
def task_rows(task, ntask, nrows):
    """Rows of one task, dealt like a snake (task t gets rows t and 2 ntask - 1 - t of every block
    of 2 ntask rows), so any contiguous range of tasks gets a balanced share of a triangular loop."""
    rows = []
    for blk in range(0, nrows, 2 * ntask):
        for r in (blk + task, blk + 2 * ntask - 1 - task):
            if r < nrows:
                rows.append(r)
    return rows


@njit(**_JIT)
def label_pair(PS, NS, TS, mu, i, j, pf, labels, pos):
    """Labels of (i, j, k) for all k > j -> labels[pos:]; returns (FEASIBLE, UNDECIDED) counts."""
    pair_frame(PS, NS, TS, i, j, pf)
    f = frame_tuple(pf)
    nf, nu = 0, 0
    for k in range(j + 1, PS.shape[1]):
        lab = triplet_label(f, contact(PS, NS, TS, k), mu)
        labels[pos + k - j - 1] = lab
        nf += lab == FEASIBLE
        nu += lab == UNDECIDED
    return nf, nu


@njit(parallel=True, **_JIT)
def label_rows(PS, NS, TS, mu, i0, row_start, labels, counts):
    """Labels of every triplet (i, j > i, k > j) for rows i = i0 + r, r < len(row_start).

    PS, NS (3, N), TS (6, N). The label of (i, j, k) goes to labels[row_start[r] + its rank among
    row i's triplets in lexicographic order]; counts[r] = (FEASIBLE, UNDECIDED) counts of row r.
    """
    n = PS.shape[1]
    nrows = row_start.shape[0]
    ntask = min(nrows, 64)
    for task in prange(ntask):
        pf = np.empty(PAIR_SIZE)
        for r in task_rows(task, ntask, nrows):
            i = i0 + r
            pos, nf, nu = row_start[r], 0, 0
            for j in range(i + 1, n):
                f, u = label_pair(PS, NS, TS, mu, i, j, pf, labels, pos)
                nf, nu, pos = nf + f, nu + u, pos + n - 1 - j
            counts[r, 0], counts[r, 1] = nf, nu


@njit(parallel=True, **_JIT)
def emit_rows(labels, n, i0, row_start, value, out_start, out, flat):
    """Write (i, j, k) of every triplet labelled ``value`` to out[out_start[r]:] in order.

    flat (same length as out, or empty) receives each triplet's index into labels.
    """
    nrows = row_start.shape[0]
    ntask = min(nrows, 64)
    for task in prange(ntask):
        for r in task_rows(task, ntask, nrows):
            i = i0 + r
            pos, w = row_start[r], out_start[r]
            for j in range(i + 1, n):
                for k in range(j + 1, n):
                    if labels[pos] == value:
                        out[w, 0], out[w, 1], out[w, 2] = i, j, k
                        if flat.shape[0] > 0:
                            flat[w] = pos
                        w += 1
                    pos += 1
