"""Surface samples with exact outward normals for the grasp tests, and an independent exact LP."""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog


def box_surface(rng: np.random.Generator, n: int, half=(0.04, 0.03, 0.08)):
    """(n,3) points on a box of half-extents ``half`` (m) centred at 0, and their normals."""
    h = np.asarray(half)
    area = np.array([h[1] * h[2], h[0] * h[2], h[0] * h[1]])
    axis = rng.choice(3, size=n, p=area / area.sum())
    sign = rng.choice([-1.0, 1.0], size=n)
    p = rng.uniform(-h, h, size=(n, 3))
    nrm = np.zeros((n, 3))
    p[np.arange(n), axis] = sign * h[axis]
    nrm[np.arange(n), axis] = sign
    return p, nrm


def cylinder_surface(rng: np.random.Generator, n: int, radius=0.035, half_height=0.06):
    """(n,3) points on a z-axis cylinder with caps, and their normals."""
    side = rng.uniform(size=n) < half_height / (half_height + radius / 2)
    phi = rng.uniform(0, 2 * np.pi, n)
    z = rng.uniform(-half_height, half_height, n)
    rr = radius * np.sqrt(rng.uniform(size=n))
    cap = rng.choice([-1.0, 1.0], size=n)
    p = np.where(side[:, None], np.c_[radius * np.cos(phi), radius * np.sin(phi), z],
                 np.c_[rr * np.cos(phi), rr * np.sin(phi), cap * half_height])
    nrm = np.where(side[:, None], np.c_[np.cos(phi), np.sin(phi), 0 * z], np.c_[0 * z, 0 * z, cap])
    return p, nrm


def sphere_surface(rng: np.random.Generator, n: int, radius=0.04):
    """(n,3) points on a sphere and their normals."""
    v = rng.normal(size=(n, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    return radius * v, v


def random_normals(rng: np.random.Generator, n: int, scale=0.05):
    """(n,3) random points in a cube with unrelated random unit normals."""
    v = rng.normal(size=(n, 3))
    return rng.uniform(-scale, scale, size=(n, 3)), v / np.linalg.norm(v, axis=1, keepdims=True)


SAMPLERS = {"box": box_surface, "cylinder": cylinder_surface, "sphere": sphere_surface,
            "random": random_normals}


def random_triplets(rng: np.random.Generator, shape: str, b: int):
    """(b,3,3) points and normals: three distinct samples of the named surface per triplet."""
    p, n = SAMPLERS[shape](rng, 3 * b)
    return p.reshape(b, 3, 3), n.reshape(b, 3, 3)


def reference_lp_margin(points, normals, tangents, mu) -> float:
    """Independent LP in generator form: forces are nonnegative sums of the 4 pyramid edges.

    Maximises t with every contact's normal force >= t and all normal forces summing to 1, under
    sum f = 0 and sum p x f = 0 (moment about the world origin, scaled by 1 / max |p|).
    Returns t* (> 0 iff feasible), or -1 when even t = -inf is infeasible.
    """
    scale = max(float(np.abs(points).max()), 1e-9)
    cols = []
    for i in range(3):
        for s1 in (1, -1):
            for s2 in (1, -1):
                g = -normals[i] + mu * (s1 * tangents[i, 0] + s2 * tangents[i, 1])
                cols.append((i, g, np.cross(points[i] / scale, g)))
    a_eq = np.zeros((7, 13))
    a_ub = np.zeros((3, 13))
    for c, (i, g, m) in enumerate(cols):
        a_eq[0:3, c], a_eq[3:6, c], a_eq[6, c] = g, m, 1.0
        a_ub[i, c] = -1.0
    a_ub[:, 12] = 1.0
    res = linprog(np.r_[np.zeros(12), -1.0], A_ub=a_ub, b_ub=np.zeros(3), A_eq=a_eq,
                  b_eq=np.r_[np.zeros(6), 1.0], bounds=[(0, None)] * 12 + [(None, 1.0)],
                  method="highs")
    return -res.fun if res.status == 0 else -1.0
