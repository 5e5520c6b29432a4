"""Exact wrench-closure feasibility of three frictional point contacts.

Problem (paper eq. dyn_feasible_prog, objective 0): do forces ``f_i`` (applied by the hand to the
object, N) exist with ``sum f_i = 0``, ``sum p_i x f_i = 0``, ``-f_i . n_i >= f_min > 0`` and
``|f_i . t_ij| <= mu (-f_i . n_i)``? The constraints are homogeneous except ``f_min``; scaling any
solution with all normal forces > 0 reaches ``f_min``, so the answer does not depend on ``f_min``
and is a linear-feasibility (LP) question. We decide it exactly:

* Non-collinear contacts, plane ``N = (p2 - p1) x (p3 - p1)``. With ``sum f = 0`` the moment is
  origin-free; its component along the line through ``p1, p2`` is ``((p3 - p1) x f3) . u12``,
  which vanishes only if ``f3 . N = 0``. Likewise for ``f1, f2``: every force lies in the plane.
* Pyramid ``i`` is ``{s (-n + mu (a t1 + b t2)) : |a|, |b| <= 1, s >= 0}``; its forces in the plane
  are those with ``mu (a t1.N + b t2.N) = n.N``, a segment of the square (or nothing: then the
  contact can carry no force and the triplet is infeasible). The segment's two ends give the edge
  rays of a 2-D wedge (pointed, since the pyramid is), so ``f_i = x_i1 r_i1 + x_i2 r_i2, x >= 0``.
* What remains is 3 planar equations (2 forces, 1 moment about N) on ``x in R^6``: ``A x = 0,
  x >= 0`` with ``(x_i1, x_i2) != 0`` for each contact. The solutions form a polyhedral cone
  whose elements are sums of its extreme rays, so the triplet is feasible iff the extreme rays'
  supports together meet all three contacts. If ``rank A = 3`` every extreme ray is, up to sign,
  the cofactor vector (signed 3x3 minors) of some 4-column subset; we test the 15 subsets for a
  nonzero one-signed vector. ``rank A < 3`` and collinear triplets go to an exact LP (HiGHS).

Tolerance band: columns are unit-normalised; kernel entries below ``1e-9`` of their vector's
largest entry count as zero and the pyramid/plane test has relative slack ``1e-12``, so contact
forces exactly at the friction limit count as feasible (the constraints are closed). Only triplets
whose critical friction coefficient lies within about ``1e-8 mu`` of ``mu`` (or whose third
contact can carry at most ~1e-9 of the others' load) may be labelled either way; the tests compare
against an independent LP and accept disagreement only where the LP itself flips between
``mu (1 - 1e-6)`` and ``mu (1 + 1e-6)``. Rigid motions of points, normals and tangents together
do not change the answer.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp.exact_kernel import FEASIBLE, UNDECIDED, decide_batch, soa
from dexgrasp_env.grasp.lp import lp_feasible
from dexgrasp_env.grasp.tangents import resolve_tangents
from dexgrasp_env.grasp.validate import check_mu, check_normals
from dexgrasp_env.validation import as_array


def check_triplets(points: ArrayLike, normals: ArrayLike, mu: float, tangents: ArrayLike | None
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Validated (B,3,3) points, (B,3,3) unit normals, (B,3,2,3) tangents and mu."""
    p = as_array("points", points, (3, 3), lead=1)
    n = check_normals("normals", as_array("normals", normals, (3, 3), lead=1))
    if n.shape != p.shape:
        raise InvalidArgumentError(f"normals must have the shape of points {p.shape}, got {n.shape}")
    return p, n, resolve_tangents(n, tangents), check_mu(mu)


def labels_and_witness(p: np.ndarray, n: np.ndarray, t: np.ndarray, mu: float
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Validated inputs -> (feasible (B,) bool, witness forces (B,3,3), zero where infeasible)."""
    witness = np.zeros(p.shape)
    lab = decide_batch(*soa(p.reshape(-1, 3), n.reshape(-1, 3), t.reshape(-1, 2, 3)), mu, witness)
    for b in np.flatnonzero(lab == UNDECIDED):
        ok, f = lp_feasible(p[b], n[b], t[b], mu)
        lab[b] = FEASIBLE if ok else 0
        witness[b] = f if ok else 0.0
    return lab == FEASIBLE, witness


def is_wrench_feasible(points: ArrayLike, normals: ArrayLike, mu: float,
                       tangents: ArrayLike | None = None) -> np.ndarray:
    """Exact wrench-closure feasibility of contact triplets (see the module docstring).

    Args:
        points: (B, 3, 3) contact points, m, any common frame.
        normals: (B, 3, 3) outward unit surface normals, same frame.
        mu: friction coefficient (> 0) of the square pyramid ``|f . t_j| <= mu (-f . n)``.
        tangents: (B, 3, 2, 3) orthonormal tangent pairs; default :func:`friction_tangents`.

    Returns:
        (B,) bool: True iff equilibrium forces with all normal forces > 0 exist.
    """
    p, n, t, mu = check_triplets(points, normals, mu, tangents)
    return labels_and_witness(p, n, t, mu)[0]
